#include "derail/suspension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace derail {

ProgressiveSpring::ProgressiveSpring(const PrimarySuspensionSpec& spec)
    : solid_compression_(std::numeric_limits<double>::infinity()),
      solid_stiffness_(spec.solid_stiffness) {
  // The longest coil touches first; a shorter one engages once the nest has
  // been compressed by the difference of free lengths.
  double longest = 0;
  for (const CoilSpec& c : spec.coils) longest = std::max(longest, c.free_length.value_or(0.0));
  for (const CoilSpec& c : spec.coils) {
    const double engage = c.free_length ? longest - *c.free_length : 0.0;
    stages_.push_back({engage, c.stiffness});
    // Coil i is solid when its own compression (x - engage) reaches free - solid.
    if (c.free_length && c.solid_height)
      solid_compression_ = std::min(solid_compression_, engage + *c.free_length - *c.solid_height);
  }
  std::stable_sort(stages_.begin(), stages_.end(),
                   [](const Stage& a, const Stage& b) { return a.engage_at < b.engage_at; });
}

double ProgressiveSpring::force(double x) const {
  if (x <= 0) return 0;
  const double coil_x = std::min(x, solid_compression_);
  double f = 0;
  for (const Stage& s : stages_)
    if (coil_x > s.engage_at) f += s.stiffness * (coil_x - s.engage_at);
  if (x > solid_compression_) f += solid_stiffness_ * (x - solid_compression_);
  return f;
}

double ProgressiveSpring::energy(double x) const {
  if (x <= 0) return 0;
  const double coil_x = std::min(x, solid_compression_);
  double e = 0;
  for (const Stage& s : stages_)
    if (coil_x > s.engage_at) e += 0.5 * s.stiffness * (coil_x - s.engage_at) * (coil_x - s.engage_at);
  if (x > solid_compression_) {
    const double over = x - solid_compression_;
    e += force(solid_compression_) * over + 0.5 * solid_stiffness_ * over * over;
  }
  return e;
}

double ProgressiveSpring::compression_for(double target) const {
  if (target <= 0) return 0;
  // Walk the piecewise-linear law from one engagement point to the next.
  double x = 0, f = 0, k = 0;
  for (const Stage& s : stages_) {
    const double next = std::min(s.engage_at, solid_compression_);
    if (k > 0 && f + k * (next - x) >= target) return x + (target - f) / k;
    f += k * (next - x);
    x = next;
    if (x >= solid_compression_) break;
    k += s.stiffness;
  }
  if (x < solid_compression_) {
    if (std::isinf(solid_compression_) || f + k * (solid_compression_ - x) >= target)
      return x + (target - f) / k;
    f += k * (solid_compression_ - x);
    x = solid_compression_;
  }
  // Past the solid point the coils are blocks: only the stop deflects.
  return x + (target - f) / solid_stiffness_;
}

Vec3 air_spring_force(const AirSpringSpec& a, double static_compression, const Vec3& d, const Vec3& dv) {
  const double c = static_compression - d.z();
  const double over = c - (static_compression + a.vertical_travel);  // onto the emergency spring
  const double fz = a.vertical_stiffness * c - a.vertical_damping * dv.z() + (over > 0 ? a.stop_stiffness * over : 0.0);
  return {-a.longitudinal_stiffness * d.x() - a.longitudinal_damping * dv.x(),
          -a.lateral_stiffness * d.y() - a.lateral_damping * dv.y(), std::max(0.0, fz)};
}

double air_spring_energy(const AirSpringSpec& a, double static_compression, const Vec3& d) {
  const double c = std::max(0.0, static_compression - d.z());
  const double over = std::max(0.0, c - static_compression - a.vertical_travel);
  return 0.5 * (a.vertical_stiffness * c * c + a.stop_stiffness * over * over +
                a.longitudinal_stiffness * d.x() * d.x() + a.lateral_stiffness * d.y() * d.y());
}

SeriesDamper::SeriesDamper(const DamperSpec& spec)
    : c_(spec.damping), k_(spec.series_stiffness), f_blow_(spec.blow_off_force), c_blow_(spec.blow_off_damping) {}

double SeriesDamper::valve_force(double v) const {
  const double f = c_ * v;
  if (!(f_blow_ > 0) || std::abs(f) <= f_blow_) return f;
  return std::copysign(f_blow_ + c_blow_ * (std::abs(v) - f_blow_ / c_), v);
}

SeriesDamper::Step SeriesDamper::step(double e, double rate, double stroke, double dt) const {
  if (!(k_ > 0)) return {valve_force(rate), e};
  // k (e - stroke - dt v) = f(v): g(v) = f(v) + k dt v is increasing and
  // piecewise linear, so solve it on the branch that holds A = k (e - stroke).
  const double a = k_ * (e - stroke);
  double v = a / (c_ + k_ * dt);
  if (f_blow_ > 0 && std::abs(c_ * v) > f_blow_) {
    const double v_blow = f_blow_ / c_;
    const double g_blow = f_blow_ + k_ * dt * v_blow;
    v = std::copysign(v_blow + (std::abs(a) - g_blow) / (c_blow_ + k_ * dt), a);
  }
  const double new_stroke = stroke + dt * v;
  return {k_ * (e - new_stroke), new_stroke};
}

double SeriesDamper::energy(double e, double stroke) const {
  return k_ > 0 ? 0.5 * k_ * (e - stroke) * (e - stroke) : 0.0;
}

}  // namespace derail
