// Scenario compiler: YAML file -> validated, immutable Scenario in SI units.
//
// Loading is strict (like Drake's YAML loader): an unknown key, a missing
// required key, a wrong type, a bad unit, a bare number where a unit is
// required, and every out-of-range value is a ScenarioError whose what() is
//   file:line:col: path.to.key: what is wrong (what was expected)
// with 1-based line and column. No Bullet object exists before this returns.
// Errors about the file as a whole (cannot open it) have line 0 and read
// "file: what is wrong (...)"; errors not under any key omit "path: ".
// The schema, units and error positions: docs/scenario-format.md.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "derail/scenario.hpp"

namespace derail {

class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, int column, std::string key_path,
                std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_path_;
  std::string message_;
};

// An override "key.path=value", e.g. "vehicle.speed=40 km/h", applied to the
// parsed YAML before compilation (tests, `derail run --set`, sweeps).
// Errors in an override name the override as the file ("--set:1:col"), the
// column counted in key_path + "=" + value.
//   key_path: names joined by '.', "[i]" for a sequence item
//             ("vehicle.bogie.primary.coils[1].stiffness"); missing mappings
//             are created, an index equal to the length appends an item.
//   value:    YAML text (scalar or flow node) that replaces the node; empty
//             or "null" removes it (e.g. "vehicle.body=" drops the body).
// Overrides apply in order; a later one wins.
struct Override {
  std::string key_path;
  std::string value;
};
// Parses "key.path=value" (split at the first '='); throws ScenarioError on a
// missing '=' or a malformed key path.
Override parse_override(const std::string& text);

// Resource bounds, checked after validation so that a typo ("duration:
// 50000 s") is refused before it costs hours or gigabytes. Each refusal is a
// ScenarioError at the key that drives the count, with the computed number
// and the limit in the message. `derail run/resolve` override them with
// --max-bodies, --max-steps and --max-rows (docs/hardening.md).
struct ScenarioLimits {
  // Bodies and track objects the world creates: the vehicle's bodies, and
  // each sleeper with its fasteners (about 780 on the 100 m test track, some
  // 7700 per km). Only those near the vehicle are in Bullet's world at a
  // time, so the limit is one of memory and building time: ~13 km.
  long max_bodies = 100'000;
  // simulation.duration / simulation.time_step (the wagon steps at about
  // 17 000 steps/s on one core: some 10 min of wall time).
  long max_steps = 10'000'000;
  // Rows of timeseries.csv (about 2.6 GB for the wagon).
  long max_output_rows = 1'000'000;
  // Load cells of one containment wall ((end - start) / load_cell_length);
  // no flag: a cell shorter than a few centimetres measures nothing.
  long max_load_cells = 10'000;
  // Rendering: frames over all cameras, and their pixels (frames x width x
  // height, all cameras; 5e10 is some 54 000 frames of 1280x720). Checked
  // with the cameras (--max-frames, --max-pixels; docs/rendering.md).
  long max_frames = 100'000;
  long max_pixels = 50'000'000'000;
};

// Loads and validates a scenario file. Relative paths inside it (profiles,
// meshes) are resolved against the file's directory.
Scenario load_scenario(const std::string& path,
                       const std::vector<Override>& overrides = {},
                       const ScenarioLimits& limits = {});

// Same, from text; `display_name` is used as the file in error messages and
// `base_dir` resolves relative paths.
Scenario load_scenario_text(const std::string& text, const std::string& display_name,
                            const std::string& base_dir,
                            const std::vector<Override>& overrides = {},
                            const ScenarioLimits& limits = {});

// The scenario written back as YAML with every quantity in SI units
// (e.g. "speed: 14.444444444444445 m/s"); loading it gives the same Scenario.
std::string resolved_scenario_yaml(const Scenario& scenario);

}  // namespace derail
