// core/record: the pose log, what the renderer draws from (during the run,
// or afterwards with `derail render` without simulating again). Two files in
// the run directory (docs/outputs.md):
//   scene.json  every object of the scene (parts, mesh, colour, pose at
//               t = 0) and the layout of poses.bin;
//   poses.bin   one fixed-size record per sample: time, vehicle speed and
//               the pose of every dynamic object, little-endian.
// Samples are taken every pose_log_every() steps (the fastest camera's frame
// interval), from t = 0, plus the last state of the run. Same run, same
// bytes; reading gives back exactly what was written.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "derail/scenario.hpp"
#include "derail/scene.hpp"

namespace derail {

class World;

// A pose as the log keeps it. Single precision is ~8 µm at x = 100 m, far
// below a pixel; orientation is a unit quaternion (w, x, y, z).
struct LoggedPose {
  std::array<float, 3> position{0, 0, 0};        // [m]
  std::array<float, 4> orientation{1, 0, 0, 0};  // w, x, y, z
  friend bool operator==(const LoggedPose&, const LoggedPose&) = default;
};

LoggedPose to_logged(const ScenePose& pose);

struct PoseSample {
  double time = 0;                // [s] simulated
  float speed = 0;                // [m/s] vehicle speed (record.hpp vehicle_speed)
  std::vector<LoggedPose> poses;  // SceneDescription::dynamic_objects order
  friend bool operator==(const PoseSample&, const PoseSample&) = default;
};

struct PoseLogInfo {
  std::string scenario;           // scenario name
  double time_step = 0;           // [s] of the simulation
  long steps_per_sample = 1;      // nominal sample interval in steps
  double sample_interval = 0;     // [s] = steps_per_sample * time_step
};

// Receives the log as it is written (the renderer during `derail run`).
// Called on the simulating thread: begin() once, sample() for every sample
// in time order, end() when the log is complete.
class PoseObserver {
 public:
  virtual ~PoseObserver() = default;
  virtual void begin(const PoseLogInfo& info, const SceneDescription& scene) = 0;
  virtual void sample(const PoseSample& sample) = 0;
  virtual void end() = 0;
};

// Steps between samples: the fastest camera's frame interval in whole steps
// (500 Hz without cameras, so that `derail render --cameras` has poses).
long pose_log_every(const Scenario& scenario);
PoseLogInfo pose_log_info(const Scenario& scenario);

// A pose log that cannot be written, or read (names the file and the fault).
class PoseLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes DIR/poses.bin (as poses.bin.partial until finish()) and, at
// finish(), DIR/scene.json. An unfinished log keeps its .partial name.
class PoseLogWriter {
 public:
  PoseLogWriter(const std::filesystem::path& dir, const SceneDescription& scene, PoseLogInfo info,
                PoseObserver* observer = nullptr);
  PoseLogWriter(const PoseLogWriter&) = delete;
  PoseLogWriter& operator=(const PoseLogWriter&) = delete;

  // Appends the world's current state.
  void sample(const World& world);
  // Appends one sample; poses in scene.dynamic_objects order, times increasing.
  void sample(double time, double speed, const std::vector<ScenePose>& poses);
  // Samples the world's final state unless it is the last sample already,
  // then writes scene.json and renames poses.bin.
  void finish(const World& world);
  void finish();

  long samples() const { return count_; }
  double last_time() const { return last_time_; }

 private:
  std::filesystem::path dir_;
  const SceneDescription& scene_;
  PoseLogInfo info_;
  PoseObserver* observer_;
  std::ofstream out_;
  // Appends a sample in which only `candidates` (in increasing order of
  // their objects) can differ from the last; the first lists every object.
  void append(double time, double speed, const std::vector<IndexedPose>& candidates);

  PoseSample current_;
  std::vector<IndexedPose> candidates_;  // reused from sample to sample
  std::string record_;
  long count_ = 0;
  double last_time_ = -1;
};

struct PoseLog {
  PoseLogInfo info;
  SceneDescription scene;
  std::vector<PoseSample> samples;
};

// Reads DIR/scene.json and DIR/poses.bin; throws PoseLogError.
PoseLog read_pose_log(const std::filesystem::path& dir);

// Feeds a read log to an observer as the run did (begin, samples, end).
void replay(const PoseLog& log, PoseObserver& observer);

// The renderer's outputs in a run directory: DIR/frames/<camera>/NNNNNN.png
// and DIR/frames/<camera>.mp4. Removes them (with their .partial names) for
// one camera, or for every camera when `camera` is empty; other files stay.
void remove_frame_outputs(const std::filesystem::path& run_dir, const std::string& camera = "");

}  // namespace derail
