// core/curving: what a run on a curved track tells a track engineer
// (docs/alignment.md, "Curving outputs"): per wheel the lateral force Y
// and vertical force Q (track frame), Y/Q against Nadal's limit, the
// unloading dQ/Q, each wheelset's sum of Y, and the cant deficiency at the
// vehicle's speed. Quasi-static values are the means over the run's last
// second (a steady curve); dynamic ones the extremes over the run.
#pragma once

#include <string>
#include <vector>

#include "derail/scenario.hpp"
#include "derail/world.hpp"

namespace derail {

// Nadal's limit is evaluated at this flange angle (S1002's, 70 deg, as
// published; the scenario's wheel-rail friction).
inline constexpr double kNadalFlangeAngle = 1.2217304763960306;  // [rad] 70 deg

struct WheelCurving {
  std::string wheel;            // "wheelset_1.left"
  double y_mean = 0, q_mean = 0;  // [N] quasi-static
  double y_max = 0;             // [N] largest |Y|
  double yq_max = 0;            // largest |Y| / Q with Q > 0
  double yq_time = 0;           // [s]
  double unloading_max = 0;     // largest dQ/Q = 1 - Q / Q0
  double static_load = 0;       // [N] Q0
};

struct WheelsetCurving {
  std::string wheelset;
  double sum_y_mean = 0;        // [N] quasi-static, Y left + Y right
  double sum_y_max = 0;         // [N] largest |sum|
  double offset_mean = 0;       // [m] from the centre line, > 0 left
};

struct CurvingResult {
  bool curved = false;
  double nadal_limit = 0;                   // at kNadalFlangeAngle and the track's friction
  double cant_deficiency_mean = 0;          // [m] over the last second, at the leading wheelset
  double cant_deficiency_max = 0;           // [m]
  double cant_deficiency_station = 0;       // [m] where it was largest
  std::vector<WheelCurving> wheels;
  std::vector<WheelsetCurving> wheelsets;
};

class CurvingRecorder {
 public:
  CurvingRecorder(const Scenario& scenario, const World& world);
  // Once per step; nothing on a straight track.
  void observe(const World& world);
  CurvingResult result() const;

 private:
  CurvingResult r_;
  std::vector<BodyId> wheelsets_;
  double last_second_from_ = 0;  // [s]
  double gravity_ = 0;
  // The last second's sums and counts.
  std::vector<double> y_sum_, q_sum_, sum_y_sum_, offset_sum_;
  double deficiency_sum_ = 0;
  long samples_ = 0;
};

}  // namespace derail
