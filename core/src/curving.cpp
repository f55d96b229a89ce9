#include "derail/curving.hpp"

#include <algorithm>
#include <cmath>

#include "alignment/alignment.hpp"
#include "derail/vehicle_layout.hpp"

namespace derail {

CurvingRecorder::CurvingRecorder(const Scenario& scenario, const World& world) {
  r_.curved = world.curved_track();
  if (!r_.curved) return;
  wheelsets_ = world.bodies_with_role(BodyRole::Wheelset);
  gravity_ = scenario.simulation.gravity;
  last_second_from_ = scenario.simulation.duration - 1.0;
  r_.nadal_limit = alignment::nadal_limit(kNadalFlangeAngle, scenario.track.friction);
  // Each wheel's static load from what its bogie carries (bogie by bogie, front to back).
  const double ws_mass = scenario.vehicle.wheelset.mass;
  size_t k = 0;
  for (const BogieLayout& b : layout_vehicle(scenario).bogies)
    for (const std::string& name : b.wheelsets) {
      if (k++ >= wheelsets_.size()) break;
      const double q0 = ((b.carried_mass + b.spec->frame.mass) / 2 + ws_mass) * gravity_ / 2;
      r_.wheelsets.push_back({name, 0, 0, 0});
      for (const char* side : {".left", ".right"}) r_.wheels.push_back({name + side, 0, 0, 0, 0, 0, 0, q0});
    }
  y_sum_.assign(r_.wheels.size(), 0.0);
  q_sum_.assign(r_.wheels.size(), 0.0);
  sum_y_sum_.assign(r_.wheelsets.size(), 0.0);
  offset_sum_.assign(r_.wheelsets.size(), 0.0);
}

void CurvingRecorder::observe(const World& world) {
  // Not at t = 0: the wheel-rail forces are those of the first step on.
  if (!r_.curved || wheelsets_.empty() || world.step_count() == 0) return;
  const double t = world.time();
  const BodyState lead = world.state(wheelsets_.front());
  const TrackPoint at = world.track_point(lead.position);
  const double v = lead.velocity.norm();
  const double deficiency = alignment::kCantBase * v * v * std::abs(at.curvature) / gravity_ - at.cant;
  if (deficiency > r_.cant_deficiency_max || world.step_count() == 1)
    r_.cant_deficiency_max = deficiency, r_.cant_deficiency_station = at.station;
  const bool last_second = t >= last_second_from_;
  for (size_t k = 0; k < wheelsets_.size() && k < r_.wheelsets.size(); ++k) {
    const WheelsetContact& c = world.wheel_contacts()[k];
    double sum_y = 0;
    for (size_t side = 0; side < 2; ++side) {
      WheelCurving& w = r_.wheels[2 * k + side];
      const double y = c.wheel[side].lateral_force, q = c.wheel[side].vertical_force;
      sum_y += y;
      w.y_max = std::max(w.y_max, std::abs(y));
      if (q > 0 && std::abs(y) / q > w.yq_max) w.yq_max = std::abs(y) / q, w.yq_time = t;
      w.unloading_max = std::max(w.unloading_max, 1 - q / w.static_load);
      if (last_second) y_sum_[2 * k + side] += y, q_sum_[2 * k + side] += q;
    }
    r_.wheelsets[k].sum_y_max = std::max(r_.wheelsets[k].sum_y_max, std::abs(sum_y));
    if (last_second) {
      sum_y_sum_[k] += sum_y;
      offset_sum_[k] += world.track_point(world.state(wheelsets_[k]).position).offset;
    }
  }
  if (last_second) deficiency_sum_ += deficiency, ++samples_;
}

CurvingResult CurvingRecorder::result() const {
  CurvingResult r = r_;
  if (samples_ == 0) return r;
  const double n = double(samples_);
  for (size_t i = 0; i < r.wheels.size(); ++i) r.wheels[i].y_mean = y_sum_[i] / n, r.wheels[i].q_mean = q_sum_[i] / n;
  for (size_t k = 0; k < r.wheelsets.size(); ++k)
    r.wheelsets[k].sum_y_mean = sum_y_sum_[k] / n, r.wheelsets[k].offset_mean = offset_sum_[k] / n;
  r.cant_deficiency_mean = deficiency_sum_ / n;
  return r;
}

}  // namespace derail
