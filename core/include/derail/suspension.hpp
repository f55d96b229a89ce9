// Force laws of the suspension elements, applied by the fixed-step loop
// itself (not Bullet springs: Bullet has no progressive spring and softens
// stiff ones, DESIGN.md fact 3).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "derail/scenario.hpp"

namespace derail {

using Vec3 = Eigen::Vector3d;

// A nest of coils that engage one after another as the seat compresses,
// then go solid: the study's progressive primary spring (Table 8).
//   force(x) = sum over engaged coils k_i (x - e_i) + solid stop
// with e_i = (longest free length - free length of coil i), the compression
// at which coil i starts to carry load, and the stop at the compression where
// the first coil reaches its solid height.
class ProgressiveSpring {
 public:
  explicit ProgressiveSpring(const PrimarySuspensionSpec& spec);

  // Spring force [N] (positive = pushing apart) at compression x [m];
  // zero for x <= 0 (the seat lifts off, a coil spring does not pull).
  double force(double compression) const;
  // Elastic energy stored at compression x [J] (the integral of force()).
  double energy(double compression) const;
  // Compression [m] at which the nest carries `force` [N] >= 0.
  double compression_for(double force) const;
  // Compression [m] at which the nest goes solid (infinity if none given).
  double solid_compression() const { return solid_compression_; }

  struct Stage {
    double engage_at;   // [m] compression at which the coil starts to work
    double stiffness;   // [N/m]
  };
  const std::vector<Stage>& stages() const { return stages_; }

 private:
  std::vector<Stage> stages_;  // sorted by engage_at
  double solid_compression_;
  double solid_stiffness_;
};

// An air spring of a secondary suspension: the force it puts on the body
// [N], in the frame's axes, at the body point's deflection d from its frame
// point (frame axes, z up) and its rate dv, `static_compression` [m] being
// the spring's at rest:
//   vertical:  F_z = max(0, k_z c + c_z dc/dt + k_stop (c - c_static - travel)+),  c = c_static - d_z
//   lateral:   F_y = -k_y d_y - c_y dd_y/dt,  longitudinal alike.
// A bellows does not pull: F_z >= 0.
Vec3 air_spring_force(const AirSpringSpec& spring, double static_compression, const Vec3& d, const Vec3& dv);

// Elastic energy of that spring [J] (its damping and the sign limit aside).
double air_spring_energy(const AirSpringSpec& spring, double static_compression, const Vec3& d);

// A hydraulic damper in series with its end bushes (a Maxwell element),
// with a blow-off valve: the yaw and lateral dampers of a secondary
// suspension. The valve's force against the stroke rate v is
//   f(v) = c v                                  for |c v| <= F_b
//   f(v) = sign(v) (F_b + c_b (|v| - F_b / c))   above the blow-off force,
// and the bushes (stiffness k_s) carry the same force: k_s (e - s) = f(ds/dt)
// for an elongation e and a stroke s. The stroke is the element's state; one
// backward-Euler step solves it exactly, since f is piecewise linear, so a
// stiff bush stays stable at any time step.
class SeriesDamper {
 public:
  explicit SeriesDamper(const DamperSpec& spec);

  struct Step {
    double force;   // [N] in tension (resisting elongation), at the step's end
    double stroke;  // [m] the damper's own stroke at the step's end
  };
  // One step of `dt` at elongation `e` [m] and elongation rate `rate` [m/s]
  // from stroke `stroke`. With rigid bushes the stroke is the elongation and
  // the force f(rate).
  Step step(double e, double rate, double stroke, double dt) const;
  // The valve's force [N] at stroke rate v [m/s].
  double valve_force(double v) const;
  // Elastic energy in the bushes [J].
  double energy(double e, double stroke) const;

 private:
  double c_, k_, f_blow_, c_blow_;
};

}  // namespace derail
