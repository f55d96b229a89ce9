// The pose log (core/src/pose_log.cpp): written and read back bit for bit,
// compact (unchanged poses cost nothing), fed to an observer as written,
// faults named, written by a real run at the cameras' rate; and the cleanup
// of frame outputs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "derail/pose_log.hpp"
#include "derail/run.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

namespace fs = std::filesystem;

SceneDescription small_scene() {
  SceneDescription s;
  auto add = [&s](const std::string& name, const std::string& category, bool dynamic, Eigen::Vector3d at) {
    SceneObject o;
    o.name = name;
    o.category = category;
    o.mesh = category == "wheelset" ? "wheelset" : "";
    o.dynamic = dynamic;
    o.pose.position = at;
    o.colour = {0.1f, 0.25f, 0.3333f};
    o.parts = {{ScenePart::Kind::Box, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0)},
               {ScenePart::Kind::CylinderY, Eigen::Vector3d(0.43, 0.07, 0.43), Eigen::Vector3d(0, 0.7475, 0)}};
    if (dynamic) s.dynamic_objects.push_back(int(s.objects.size()));
    s.objects.push_back(o);
  };
  add("slab \"quoted\"", "slab", false, {50, 0, -0.5});
  add("wheelset_1", "wheelset", true, {20.9, 0, 0.43});
  add("sleeper_3", "sleeper", true, {2.275, 0, -0.29});  // dynamic, never moves
  add("wheelset_2", "wheelset", true, {19.1, 0, 0.43});
  return s;
}

std::vector<ScenePose> poses_at(const SceneDescription& s, double t) {
  std::vector<ScenePose> out;
  for (const int i : s.dynamic_objects) {
    ScenePose p = s.objects[std::size_t(i)].pose;
    if (s.objects[std::size_t(i)].category == "wheelset") {
      p.position.x() += 14.4 * t;
      p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(14.4 * t / 0.43, Eigen::Vector3d::UnitY()));
    }
    out.push_back(p);
  }
  return out;
}

PoseLogInfo info() {
  PoseLogInfo i;
  i.scenario = "pose-log-test";
  i.time_step = 0.5e-3;
  i.steps_per_sample = 4;
  i.sample_interval = 2e-3;
  return i;
}

// Records what an observer is given.
struct Recorder : PoseObserver {
  int begins = 0, ends = 0;
  std::size_t objects = 0;
  std::vector<PoseSample> samples;
  void begin(const PoseLogInfo&, const SceneDescription& s) override {
    ++begins;
    objects = s.objects.size();
  }
  void sample(const PoseSample& s) override { samples.push_back(s); }
  void end() override { ++ends; }
};

void write(const fs::path& dir, const SceneDescription& s, int n, PoseObserver* observer = nullptr) {
  PoseLogWriter w(dir, s, info(), observer);
  for (int k = 0; k < n; ++k) w.sample(0.002 * k, 14.4, poses_at(s, 0.002 * k));
  w.finish();
}

TEST(PoseLog, ReadsBackWhatWasWrittenBitForBit) {
  test::TempDir tmp;
  const SceneDescription s = small_scene();
  Recorder seen;
  write(tmp.path(), s, 5, &seen);
  EXPECT_FALSE(fs::exists(tmp.path() / "poses.bin.partial"));
  const PoseLog log = read_pose_log(tmp.path());
  EXPECT_EQ(log.info.scenario, "pose-log-test");
  EXPECT_EQ(log.info.time_step, 0.5e-3);
  EXPECT_EQ(log.info.steps_per_sample, 4);
  EXPECT_EQ(log.info.sample_interval, 2e-3);
  ASSERT_EQ(log.scene.objects.size(), s.objects.size());
  EXPECT_EQ(log.scene.dynamic_objects, s.dynamic_objects);
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject &a = s.objects[i], &b = log.scene.objects[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.category, b.category);
    EXPECT_EQ(a.mesh, b.mesh);
    EXPECT_EQ(a.dynamic, b.dynamic);
    EXPECT_EQ(a.colour, b.colour);
    EXPECT_EQ(a.pose.position, b.pose.position);
    EXPECT_EQ(a.pose.orientation.coeffs(), b.pose.orientation.coeffs());
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (std::size_t k = 0; k < a.parts.size(); ++k) {
      EXPECT_EQ(a.parts[k].kind, b.parts[k].kind);
      EXPECT_EQ(a.parts[k].half_extents, b.parts[k].half_extents);
      EXPECT_EQ(a.parts[k].offset, b.parts[k].offset);
    }
  }
  ASSERT_EQ(log.samples.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const PoseSample& p = log.samples[std::size_t(k)];
    EXPECT_EQ(p.time, 0.002 * k);
    EXPECT_EQ(p.speed, 14.4f);
    const auto want = poses_at(s, 0.002 * k);
    ASSERT_EQ(p.poses.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(p.poses[i], to_logged(want[i]));
  }
  // The observer saw exactly the samples the file holds.
  EXPECT_EQ(seen.begins, 1);
  EXPECT_EQ(seen.ends, 1);
  EXPECT_EQ(seen.objects, s.objects.size());
  EXPECT_EQ(seen.samples, log.samples);
}

TEST(PoseLog, UnchangedPosesCostNothing) {
  test::TempDir tmp;
  write(tmp.path(), small_scene(), 10, nullptr);
  // Header 16 bytes; a sample: 8 time + 4 speed + 1 mask byte + 28 per pose
  // given: all 3 in the first, the 2 moving wheelsets after.
  EXPECT_EQ(fs::file_size(tmp.path() / "poses.bin"), 16u + (13 + 3 * 28) + 9 * (13 + 2 * 28));
}

TEST(PoseLog, SameInputSameBytes) {
  test::TempDir a, b;
  write(a.path(), small_scene(), 6);
  write(b.path(), small_scene(), 6);
  for (const char* f : {"scene.json", "poses.bin"})
    EXPECT_EQ(test::read_file(a.path() / f), test::read_file(b.path() / f)) << f;
}

TEST(PoseLog, FaultsAreNamed) {
  test::TempDir tmp;
  write(tmp.path(), small_scene(), 3);
  const fs::path bin = tmp.path() / "poses.bin";
  const std::string good = test::read_file(bin);
  auto error = [&]() -> std::string {
    try {
      read_pose_log(tmp.path());
    } catch (const PoseLogError& e) {
      return e.what();
    }
    return "no error";
  };
  auto put = [&](const std::string& data) { std::ofstream(bin, std::ios::binary) << data; };
  put(good.substr(0, good.size() - 3));
  EXPECT_EQ(error(), bin.string() + ": truncated at byte " + std::to_string(good.size() - 4) +
                         " (expected a whole record)");
  put("XXXXXXXX" + good.substr(8));
  EXPECT_EQ(error(), bin.string() + ": not a derail pose log (no DRLPOSES header)");
  put(good.substr(0, good.size() - (13 + 2 * 28)));
  EXPECT_EQ(error(), bin.string() + ": 2 samples, " + (tmp.path() / "scene.json").string() + " says 3");
  put(good);
  EXPECT_EQ(error(), "no error");
  fs::remove(bin);
  EXPECT_EQ(error(), bin.string() + ": cannot open (expected the pose log of a derail run)");
  put(good);
  const fs::path json = tmp.path() / "scene.json";
  std::string text = test::read_file(json);
  text.replace(text.find("\"mesh\""), 6, "\"mash\"");
  std::ofstream(json, std::ios::binary) << text;
  const std::string e = error();
  EXPECT_TRUE(e.starts_with(json.string() + ":")) << e;
  EXPECT_NE(e.find(": mesh: missing"), std::string::npos) << e;
}

TEST(PoseLog, SampleIntervalFollowsTheFastestCamera) {
  Scenario s = test::load("bogie-27kmh-straight.yaml");
  EXPECT_EQ(pose_log_every(s), 4);  // 500 Hz cameras, 0.5 ms steps
  s.cameras[1].frame_rate = 1000;
  EXPECT_EQ(pose_log_every(s), 2);
  s.cameras.clear();
  EXPECT_EQ(pose_log_every(s), 4);  // 500 Hz without cameras
  s.simulation.time_step = 0.3e-3;
  EXPECT_EQ(pose_log_every(s), 7);  // 2 ms in whole steps: 6.67 -> 7
  EXPECT_EQ(pose_log_info(s).sample_interval, 7 * 0.3e-3);
}

// A run writes the log: t = 0, every 4 steps, and the final state.
TEST(PoseLog, WrittenByARun) {
  test::TempDir tmp;
  const Scenario sc = test::load("bogie-27kmh-straight.yaml", {{"simulation.duration", "0.051 s"}});
  RunOptions o;
  o.out_dir = (tmp.path() / "run").string();
  Recorder seen;
  o.pose_observer = &seen;
  const RunResult r = run_scenario(sc, o);
  ASSERT_EQ(r.status, "completed") << r.message;
  const PoseLog log = read_pose_log(o.out_dir);
  ASSERT_EQ(log.samples.size(), 27u);  // 0, 2, ..., 50 ms, and 51 ms
  EXPECT_EQ(log.samples.front().time, 0.0);
  EXPECT_DOUBLE_EQ(log.samples[25].time, 0.05);
  EXPECT_DOUBLE_EQ(log.samples.back().time, 0.051);
  EXPECT_EQ(seen.samples, log.samples);
  // The wheelsets roll forward at the scenario's speed.
  std::size_t ws = 0;
  for (std::size_t i = 0; i < log.scene.dynamic_objects.size(); ++i)
    if (log.scene.objects[std::size_t(log.scene.dynamic_objects[i])].name == "wheelset_1") ws = i;
  const double dx = log.samples.back().poses[ws].position[0] - log.samples.front().poses[ws].position[0];
  EXPECT_NEAR(dx, sc.vehicle.speed * 0.051, 0.01);
  EXPECT_NEAR(log.samples.back().speed, sc.vehicle.speed, 0.05);
}

// A slow renderer (here 5 ms a frame) is timed apart: the run's wall time
// and real-time factor are the simulation's alone.
struct SlowObserver : Recorder {
  void sample(const PoseSample& s) override {
    Recorder::sample(s);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(5);
    while (std::chrono::steady_clock::now() < until) {
    }
  }
};

TEST(PoseLog, TheRenderersTimeIsKeptOutOfTheRunsWallTime) {
  test::TempDir tmp;
  const Scenario sc = test::load("bogie-27kmh-straight.yaml", {{"simulation.duration", "0.1 s"}});
  RunOptions o;
  o.out_dir = (tmp.path() / "run").string();
  SlowObserver slow;
  o.pose_observer = &slow;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_scenario(sc, o);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(slow.samples.size(), 51u);
  const double rendering = 51 * 5e-3;
  EXPECT_GE(r.render_wall_time, rendering);
  EXPECT_LT(r.wall_time, total - rendering);
  EXPECT_DOUBLE_EQ(r.real_time_factor, r.simulated_time / r.wall_time);
  // The stepping is part of the wall time, and so is not the rendering.
  EXPECT_GT(r.step_wall_time, 0.0);
  EXPECT_LT(r.step_wall_time, r.wall_time);
  const std::string summary = test::read_file(tmp.path() / "run" / "summary.json");
  EXPECT_NE(summary.find("\"render_wall_time\": "), std::string::npos);
  EXPECT_NE(summary.find("\"step_wall_time\": "), std::string::npos);
}

TEST(FrameOutputs, RemovesOnlyTheRenderersFiles) {
  test::TempDir tmp;
  const fs::path f = tmp.path() / "frames";
  fs::create_directories(f / "side");
  fs::create_directories(f / "front");
  for (const char* p : {"side/000000.png", "side/000001.png.partial", "side/1234567.png", "side/notes.txt",
                        "side/12.png", "side.mp4", "front/000000.png", "front.mp4.partial"})
    std::ofstream(f / p) << "x";
  remove_frame_outputs(tmp.path(), "side");
  EXPECT_FALSE(fs::exists(f / "side/000000.png"));
  EXPECT_FALSE(fs::exists(f / "side/000001.png.partial"));
  EXPECT_FALSE(fs::exists(f / "side/1234567.png"));
  EXPECT_FALSE(fs::exists(f / "side.mp4"));
  EXPECT_TRUE(fs::exists(f / "side/notes.txt"));  // the user's
  EXPECT_TRUE(fs::exists(f / "side/12.png"));     // not a frame name
  EXPECT_TRUE(fs::exists(f / "front/000000.png"));
  remove_frame_outputs(tmp.path());
  EXPECT_FALSE(fs::exists(f / "front"));
  EXPECT_FALSE(fs::exists(f / "front.mp4.partial"));
  EXPECT_TRUE(fs::exists(f / "side/notes.txt"));
}

}  // namespace
}  // namespace derail
