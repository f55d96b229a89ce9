// core/sweep: parameter sweeps (docs/sweeps.md). A sweep file names a base
// scenario and the values to give some of its keys; it expands into cases,
// each one scenario with its overrides, run in its own fresh World:
//   sweep.yaml -> SweepDefinition (parse + expand) -> PreparedSweep (every
//   case validated) -> run_sweep (thread pool, resumable, shardable)
//   -> cases.csv, envelope.csv, sweep.json, timing.csv.
// Everything the outputs depend on is in the SweepPlan, written to
// DIR/sweep.plan.yaml: resuming compares it, sweep-merge reads it back, so a
// merged directory is assembled by the same code from the same plan.
// Sweep-file errors are ScenarioErrors ("file:line:col: key: what is wrong").
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "derail/scenario.hpp"
#include "derail/scenario_load.hpp"

namespace derail {

// A self-contained random number generator (splitmix64), so that the same
// seed gives the same samples with every compiler and standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1), 53 random bits
  double normal();   // standard normal (Box-Muller, one of the pair)

 private:
  std::uint64_t state_;
};

// FNV-1a 64 of the text, as 16 hex digits (identity of a case's scenario).
std::string fnv1a_hex(const std::string& text);

// Where a value came from in the sweep file, for errors.
struct SweepSource {
  std::string file;
  int line = 0, column = 0;
  std::string key;  // "parameters.vehicle.speed[1]"
};

// One case: the overrides applied to the base scenario (the sweep's set:
// first, then one per parameter) and its weight.
struct SweepCase {
  std::vector<Override> overrides;
  std::vector<SweepSource> sources;      // per override, where its value is written
  std::vector<SweepSource> key_sources;  // per override, where its key is written
  std::vector<int> value_of;  // per parameter: index into its values, -1 for a random one
  double weight = 1;
};

struct SweepParameter {
  std::string key;                  // an override key path, "vehicle.speed"
  std::string kind;                 // "values", "range", "uniform", "normal"
  std::vector<std::string> values;  // override texts (values, range)
  std::vector<double> weights;      // per value (values only; empty: all 1)
  double a = 0, b = 0;              // uniform: lo, hi; normal: mean, sd [SI]
  std::string unit;                 // SI unit of a, b ("" plain)
  SweepSource source;               // the parameter's key in the sweep file
  std::vector<SweepSource> value_sources;  // per value (values, range: the range)
};

struct SweepDefinition {
  std::string file;       // the sweep file as given
  std::string name;       // name: (default: the file's stem)
  std::string base;       // base: as written
  std::string base_path;  // resolved against the sweep file's directory
  SweepSource base_source;
  std::vector<Override> set;
  std::vector<SweepSource> set_sources, set_key_sources;
  std::vector<SweepParameter> parameters;
  long samples = 0;  // Monte Carlo samples (random parameters), 0: none
  std::uint64_t seed = 0;
  std::vector<std::string> envelopes;  // timeseries.csv columns; empty: the default
  std::vector<SweepSource> envelope_sources;
  std::vector<SweepCase> cases;
};

// Parses and expands a sweep file (the base scenario is not read here).
SweepDefinition load_sweep(const std::string& path);
SweepDefinition load_sweep_text(const std::string& text, const std::string& display_name,
                                const std::string& base_dir);

// What the outputs of a sweep depend on, written to DIR/sweep.plan.yaml.
struct SweepPlan {
  struct Case {
    std::vector<std::string> values;  // per parameter, SI number (or text) as resolved
    double weight = 1;
    std::string scenario_hash;  // fnv1a_hex of the case's resolved scenario
  };
  std::string name;
  std::string base;
  std::vector<std::string> parameters;
  std::vector<std::string> envelopes;  // timeseries.csv columns
  std::vector<Case> cases;
};
std::string plan_yaml(const SweepPlan& plan);
// Throws std::invalid_argument naming the file for a plan that is not one.
SweepPlan parse_plan(const std::string& text, const std::string& file);

// Every case validated (load_scenario with its overrides) and the plan.
struct PreparedSweep {
  SweepDefinition definition;
  std::vector<Scenario> scenarios;  // per case
  SweepPlan plan;
};
// Throws ScenarioError: an override's own error points at its value in the
// sweep file, any other at the base scenario, naming the case (the first
// failing case, whatever `jobs`: the cases are loaded on `jobs` threads).
PreparedSweep prepare_sweep(const SweepDefinition& def, const ScenarioLimits& limits = {}, int jobs = 1);

// "cases/0007": the directory of case k of n (at least 4 digits).
std::string case_dir_name(std::size_t k, std::size_t n);
// The case's run finished — summary.json says completed or unstable (a
// rerun would give the same bytes) — and its scenario.resolved.yaml hashes
// to `scenario_hash` (the plan's): a resumed sweep skips it, a merge takes it.
bool case_is_complete(const std::string& case_dir, const std::string& scenario_hash);

// Which cases of the sweep this process runs: index % count == index_1 - 1.
struct Shard {
  int index = 1;  // 1-based
  int count = 1;
  bool has(std::size_t k) const { return int(k % std::size_t(count)) == index - 1; }
};

struct SweepCaseEvent {
  std::size_t index = 0;
  bool skipped = false;   // already complete in DIR
  std::string status;     // the run's status
  double wall_time = 0;   // [s]
  std::size_t done = 0;   // cases of this shard finished so far (ran or skipped)
  std::size_t total = 0;  // cases of this shard
};

struct SweepRunOptions {
  std::string out_dir;
  int jobs = 1;
  Shard shard;
  bool force = false;  // replace an existing DIR's sweep files and cases
  // Polled by every run (see RunOptions::stop): a signal stops the running
  // cases (status "interrupted") and starts no new one.
  const std::atomic<int>* stop = nullptr;
  long stop_after = 0;  // start no more than this many runs (0: no bound)
  // Called (under a lock, on a worker thread) as each case finishes or is skipped.
  std::function<void(const SweepCaseEvent&)> on_case;
};

// One row of cases.csv, as the plots need it.
struct SweepRow {
  std::size_t index = 0;
  std::vector<std::string> values;
  std::string status;
  bool contained = true;
  double max_lateral_deviation = 0;  // [m]
  bool has_dcp = false;
  double dcp_peak_force = 0;  // [N]
};

struct SweepRunResult {
  std::size_t ran = 0, skipped = 0;
  std::size_t remaining = 0;  // cases of the shard not complete (interrupted, not started)
  bool complete() const { return remaining == 0; }
  std::vector<std::string> files;  // outputs written (when complete)
  std::vector<SweepRow> rows;      // of cases.csv (when complete)
};

// Checks DIR (new, or made by the same plan: resume; else OutputError,
// before anything is written), runs the shard's missing cases on `jobs`
// threads and, when all are complete, writes the outputs.
SweepRunResult run_sweep(const PreparedSweep& sweep, const SweepRunOptions& options);

// Writes cases.csv, envelope.csv, timing.csv and sweep.json into dir from
// its case directories (those of the shard); returns the rows.
std::vector<SweepRow> write_sweep_outputs(const SweepPlan& plan, const std::string& dir,
                                          const Shard& shard, std::vector<std::string>* files);

// sweep-merge: checks that the shard directories hold one plan and every
// case complete (std::invalid_argument otherwise, OutputError for an
// existing out_dir, before writing), copies the cases into out_dir and
// writes the outputs; returns the rows and the plan.
std::vector<SweepRow> merge_sweep(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                                  SweepPlan* plan, std::vector<std::string>* files);

}  // namespace derail
