// The crushing contact law (impact.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "impact.hpp"

namespace derail::impact {
namespace {
constexpr double kSubstepPhase = 0.1;  // [rad] omega * h
constexpr int kMaxSubsteps = 1000;
}  // namespace

double effective_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

double contact_area(const ContactShape& shape, double depth) {
  const double d = std::max(0.0, depth);
  if (shape.kind == ContactShape::Kind::flat)
    return shape.area > 0 ? shape.area : std::numeric_limits<double>::infinity();
  if (shape.kind == ContactShape::Kind::curved_face)
    return 2 * shape.width * std::sqrt(2 * shape.radius * d);  // the chord at depth d, times the width
  return 2 * shape.width * d;  // a right-angled edge crushed to a flat 2 d wide
}

double elastic_stiffness(double effective_modulus, double width) {
  return std::numbers::pi / 4 * effective_modulus * width;
}

double damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double crushing_force(const ContactShape& shape, double depth, double stiffness, double pressure,
                      CrushingState& state) {
  const double elastic = stiffness * (depth - state.permanent);
  if (elastic <= 0) return 0.0;  // clear of the dent
  const double limit = pressure * contact_area(shape, depth);
  if (elastic <= limit) return elastic;
  // On the crushing branch: the part sinks further, the material gives way.
  const double permanent = depth - limit / stiffness;
  state.dissipated += limit * (permanent - state.permanent);
  state.permanent = permanent;
  return limit;
}

NormalStep resolve_normal(const ContactShape& shape, const NormalMotion& motion, double stiffness, double damping,
                          double pressure, double dt, CrushingState& state) {
  NormalStep out{0, 0, motion.depth, motion.rate, 0};
  // Still clear of the surface at the step's end, at the most: no contact.
  const double reach = motion.depth + std::max(0.0, motion.rate) * dt + 0.5 * std::max(0.0, motion.external) * dt * dt;
  if (reach <= state.permanent) {
    out.depth = motion.depth + motion.rate * dt + 0.5 * motion.external * dt * dt;
    out.rate = motion.rate + motion.external * dt;
    return out;
  }
  // Substeps of a tenth of a radian of the contact's undamped frequency
  // (symplectic Euler's error in the rebound is then well under 1 %).
  const double omega = std::sqrt(stiffness * motion.inverse_mass);
  const double wanted = std::ceil(omega * dt / kSubstepPhase);  // clamped before the conversion (and NaN to 1)
  const int n = wanted >= kMaxSubsteps ? kMaxSubsteps : wanted > 1 ? int(wanted) : 1;
  const double h = dt / n;
  double depth = motion.depth, rate = motion.rate;
  for (int i = 0; i < n; ++i) {
    double f = crushing_force(shape, depth, stiffness, pressure, state);
    if (f > 0) f = std::clamp(f + damping * rate, 0.0, pressure * contact_area(shape, depth));
    rate += (motion.external - f * motion.inverse_mass) * h;
    depth += rate * h;
    out.impulse += f * h;
    out.peak_force = std::max(out.peak_force, f);
  }
  out.depth = depth;
  out.rate = rate;
  out.elastic = std::clamp(depth - state.permanent, 0.0, pressure * contact_area(shape, depth) / stiffness);
  return out;
}

}  // namespace derail::impact
