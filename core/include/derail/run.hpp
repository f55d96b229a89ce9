// One run from a validated Scenario to its output directory:
//   World (fresh) -> fixed steps -> TimeSeriesRecorder -> files.
// Files are written under a ".partial" name and renamed when complete, so a
// file with its final name is always whole. A run stopped by a signal
// (RunOptions::stop) keeps the steps done so far as complete files whose
// summary says "interrupted".
#pragma once

#include <atomic>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "derail/curving.hpp"
#include "derail/instruments.hpp"
#include "derail/pose_log.hpp"
#include "derail/record.hpp"
#include "derail/stability.hpp"
#include "derail/world.hpp"
#include "derail/scenario.hpp"

namespace derail {

struct RunOptions {
  std::string out_dir;
  bool force = false;     // replace derail's files in an existing directory
  bool progress = false;  // progress line on stderr (the app enables it on a terminal)
  // Polled before every step; non-zero (the number of the signal that asked,
  // e.g. SIGINT) stops the run there with status "interrupted". Set from a
  // signal handler (the app) or another thread; null: never stops.
  const std::atomic<int>* stop = nullptr;
  // Receives the pose log as it is written (the renderer during `derail
  // run`), on the calling thread; null: none.
  PoseObserver* pose_observer = nullptr;
};

struct RunResult {
  std::string status;     // "completed", "unstable" or "interrupted"
  std::string message;    // why a run stopped early
  long steps = 0;
  double simulated_time = 0;  // [s]
  double wall_time = 0;         // [s] building the world, stepping and recording
  double real_time_factor = 0;  // simulated_time / wall_time
  double render_wall_time = 0;  // [s] the pose observer's (renderer's) share, not in wall_time
  double step_wall_time = 0;    // [s] of wall_time, inside World::step (the rest: build and recording)
  double vehicle_weight = 0;     // [N]
  double static_wheel_load = 0;  // [N]
  RunMaxima maxima;
  RunningStability stability;      // summary.json running_stability
  CurvingResult curving;           // summary.json curving (curved tracks)
  std::vector<Event> events;       // as in events.csv
  std::vector<LoadCell> load_cells;
  std::vector<Damage> damage;      // struck objects (impact law crushing)
  int sleepers_broken = 0;
  std::vector<InstrumentMetric> instrument_metrics;  // as in metrics.csv
  double instrument_rate = 0;  // [Hz] the instruments' sample rate
  std::vector<std::string> files;  // written, final names
};

// The output directory exists and --force was not given, or cannot be made.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The files derail writes into a run directory.
const std::vector<std::string>& run_output_files();

// Checks (and with force, clears derail's own files from) the output
// directory. Call before any work so that a refused run writes nothing.
void prepare_output_dir(const RunOptions& options);

RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

// The one-screen summary printed at the end of `derail run`.
void print_summary(std::ostream& out, const Scenario& scenario, const RunResult& result);

std::string summary_json(const Scenario& scenario, const RunResult& result);
std::string events_csv(const std::vector<Event>& events);

}  // namespace derail
