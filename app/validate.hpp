// `derail validate --out DIR [--scenarios DIR] [--force]`: runs the study's
// single-bogie test (and its variants) and writes DIR/validation.md beside
// the runs and plots (docs/validation/README.md).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace derail_app {

struct ValidateOptions {
  std::string out;            // the report's directory
  std::string scenarios_dir;  // where bogie-27kmh-derail.yaml ... are
  bool force = false;         // replace an earlier report in `out`
  bool quiet = false;
  const std::atomic<int>* stop = nullptr;  // as RunOptions::stop
};

struct ValidateResult {
  bool interrupted = false;
  bool plots_failed = false;  // gnuplot missing or failed: the report has no plots
  std::string message;
};

// Throws derail::ScenarioError (a bad scenario) and derail::OutputError
// (`out` exists without force) before anything runs.
ValidateResult validate(const ValidateOptions& options);

}  // namespace derail_app
