// core/compare: two runs of one case side by side, as the study compares its
// real (detailed) and simplified frame models (Song et al., s. 3: largest
// differences 186 mm along the track at 5000 ms, 103 mm across at ~916 ms):
// the largest difference of one body's centre-of-gravity position along (x)
// and across (y) the track, and both runs' wall times.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace derail {

// One body's centre of gravity over time [s, m], as timeseries.csv has it.
struct Trajectory {
  std::vector<double> t, x, y;
};

struct RunComparison {
  double max_dx = 0;       // [m] largest |x_a - x_b| at one sample time
  double t_dx = 0;         // [s] first time it occurred
  double max_dy = 0;       // [m] largest |y_a - y_b|
  double t_dy = 0;         // [s]
  double wall_time_a = 0;  // [s] summary.json wall_time (0 for trajectories alone)
  double wall_time_b = 0;
};

// A run directory that cannot be read, or two runs that cannot be compared.
class CompareError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Columns BODY.x and BODY.y of RUN_DIR/timeseries.csv.
Trajectory read_trajectory(const std::string& run_dir, const std::string& body = "bogie_1");
// wall_time of RUN_DIR/summary.json [s].
double read_wall_time(const std::string& run_dir);

// Over the samples both have (the shorter run's length); both must be
// sampled at the same times.
RunComparison compare_trajectories(const Trajectory& a, const Trajectory& b);
// Both runs' `body` (default the bogie or, detailed, its bolster) and wall times.
RunComparison compare_runs(const std::string& dir_a, const std::string& dir_b,
                           const std::string& body = "bogie_1");

}  // namespace derail
