// The crushing contact law (impact.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "impact.hpp"

namespace derail::impact {

double effective_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

double contact_area(const ContactShape& shape, double depth) {
  const double d = std::max(0.0, depth);
  if (shape.kind == ContactShape::Kind::flat) return std::numeric_limits<double>::infinity();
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

}  // namespace derail::impact
