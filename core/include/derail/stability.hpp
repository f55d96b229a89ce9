// core/stability: the running stability of a run (docs/stability.md).
// Sampled every step, evaluated at the end:
//   - EN 14363's stability quantities: the rms of each wheelset's sum of
//     guiding forces, Sigma Y, over sliding windows of track, and the bogie
//     frames' lateral acceleration, each against the standard's limit;
//   - hunting: each wheelset's lateral excursion against the speed; on a
//     ramp-down (vehicle.deceleration > 0) the speed at which the limit
//     cycle dies out, the nonlinear critical speed.
#pragma once

#include <string>
#include <vector>

#include "derail/scenario.hpp"
#include "derail/scenario_load.hpp"
#include "derail/signal_table.hpp"
#include "derail/world.hpp"

namespace derail {

// A hunting amplitude above this [m] counts as a limit cycle: the
// must-hold of a decaying run is |y| < 0.5 mm.
inline constexpr double kHuntingThreshold = 0.5e-3;
// Sigma Y's rms windows [m]: 2 m (issue 16's) and EN 14363's 100 m.
inline constexpr double kShortWindow = 2.0;
inline constexpr double kLongWindow = 100.0;
// A ramp-down holds its start speed this long [s] (vehicle.deceleration_start)
// before it decelerates, so that a limit cycle can settle; its last two
// seconds judge whether one did.
inline constexpr double kRampHold = 3.0;

// The worst value of a stability quantity against its limit: of all
// wheelsets (or frames), the one nearest its own limit, where and when.
struct WindowPeak {
  double value = 0;        // SI
  double limit = 0;        // SI, that wheelset's or frame's
  double time = 0;         // [s] at the window's end
  double speed = 0;        // [m/s] there
  std::string subject;     // the wheelset or frame
  bool valid = false;      // false: the run is shorter than the window
  double ratio() const { return value / limit; }
};

// Maximum wheelset |y| over one speed bin of a run.
struct AmplitudeBin {
  double speed = 0;        // [m/s] bin centre
  double amplitude = 0;    // [m] largest |y| of any wheelset
  double leading = 0;      // [m] largest |y| of the leading wheelset
};

struct RunningStability {
  // Sigma Y's rms [N] against (10 kN + 2 Q0 / 3) / 2, Q0 the wheelset's
  // static wheel load (2 Q0 its axle load).
  WindowPeak sum_y_rms_short, sum_y_rms_long;
  // The bogie frames' lateral acceleration [m/s^2], 10 Hz low-pass: its rms
  // over 100 m against (12 - m+/5) / 2 and its largest |value| against
  // 12 - m+/5, m+ the bogie's mass (frame and wheelsets) in t.
  WindowPeak frame_acceleration_rms, frame_acceleration_peak;
  // The ramp-down: "none" (constant speed), "found" (the limit cycle died
  // out at critical_speed), "stable" (no hunting in the last second of the
  // hold: the critical speed lies above the start speed), "unsettled" (the
  // hunting was still dying out at the end of the hold: no limit cycle
  // yet, start higher or hold longer) or "hunting" (still hunting at the
  // end: the critical speed lies below the final speed).
  double deceleration = 0;              // [m/s^2]
  double hold = 0;                      // [s] at the start speed first
  std::string ramp = "none";
  double critical_speed = 0;            // [m/s] when "found"
  double critical_time = 0;             // [s] of the last excursion above the threshold
  std::string critical_wheelset;        // the wheelset that hunted last
  double start_speed = 0, end_speed = 0;  // [m/s]
  std::vector<AmplitudeBin> amplitude;  // 1 km/h bins, slowest first
};

// A ramp-down (docs/stability.md): every wheelset started `offset` off
// centre at `from`, the vehicle decelerated uniformly to `to`.
struct RampDown {
  double from = 0;           // [m/s]
  double to = 0;             // [m/s]
  double deceleration = 1;   // [m/s^2]
  double offset = 5e-3;      // [m]
  double hold = kRampHold;   // [s] at `from` before the deceleration
};
// The --set overrides that make `base` that ramp-down: its speed, offset,
// deceleration, hold and duration, a track long enough for the run, and a
// timeseries rate of 50 Hz. Load the scenario again with them so that the
// result is validated as any scenario is. Throws std::invalid_argument
// when to >= from, to <= 0, deceleration <= 0 or hold < 2 s.
std::vector<Override> ramp_down_overrides(const Scenario& base, const RampDown& ramp);

class StabilityRecorder {
 public:
  // The signals' memory from `thread` (null: the recorder's own).
  StabilityRecorder(const Scenario& scenario, const World& world, OutputThread* thread = nullptr);
  // Once per step (and once at t = 0).
  void observe(const World& world);
  RunningStability result() const;

 private:
  const Scenario& scenario_;
  std::vector<BodyId> wheelsets_, frames_;
  std::vector<std::string> wheelset_names_, frame_names_;
  std::vector<double> sum_y_limit_, frame_peak_limit_;  // per wheelset [N], per frame [m/s^2]
  // A row a step: time, the leading wheelset's distance run and speed; per
  // wheelset Sigma Y and y; per frame lateral acceleration.
  SignalTable samples_;
  double x0_ = 0;
};

}  // namespace derail
