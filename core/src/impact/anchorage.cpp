// The anchorage law of a DCP segment (impact.hpp).
#include <algorithm>
#include <cmath>

#include "impact.hpp"

namespace derail::impact {

double anchorage_capacity(const AnchorageLaw& law, const AnchorageState& state) {
  const double lost = law.softening > 0 ? std::min(1.0, state.travel / law.softening) : 1.0;
  return law.strength - (law.strength - law.residual) * (state.travel > 0 ? lost : 0.0);
}

double anchorage_force(const AnchorageLaw& law, double u, double v, AnchorageState& state) {
  double spring = law.stiffness * (u - state.plastic);
  const double capacity = anchorage_capacity(law, state);
  if (std::abs(spring) > capacity) {
    // Yielding: the anchors slip or the concrete around them cracks; the
    // capacity falls as the plastic travel grows (return to the new capacity).
    const double sign = spring > 0 ? 1.0 : -1.0;
    double plastic = u - sign * capacity / law.stiffness;
    state.travel += std::abs(plastic - state.plastic);
    const double reduced = anchorage_capacity(law, state);
    plastic = u - sign * reduced / law.stiffness;
    state.plastic = plastic;
    spring = sign * reduced;
  }
  // Viscous damping of the anchorage acts on both branches.
  return spring + law.damping * v;
}

}  // namespace derail::impact
