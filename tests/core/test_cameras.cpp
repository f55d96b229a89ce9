// Cameras in the scenario (issue 4): keys, defaults, units, frame counts,
// every error with its file:line:col, the frame and pixel limits, and the
// shipped scenarios' side and front cameras.
#include <gtest/gtest.h>

#include <cmath>

#include "derail/scenario_load.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

const std::string kScenarioDir = std::string(DERAIL_SOURCE_DIR) + "/scenarios";

// A single bogie (bodies: bogie_1, wheelset_1, wheelset_2); the cameras
// start on line 21.
const std::string kBase = R"(name: cameras
simulation:
  duration: 1 s
track:
  rail:
    profile: ../assets/profiles/60E1_1in40.prr
vehicle:
  speed: 10 m/s
  bogie:
    wheelbase: 1.8 m
    frame:
      mass: 1900 kg
      inertia: {ixx: 1500 kg*m^2, iyy: 1100 kg*m^2, izz: 2500 kg*m^2}
    primary:
      coils:
        - {stiffness: 1 MN/m}
  wheelset:
    mass: 1200 kg
    inertia: {ixx: 700 kg*m^2, iyy: 120 kg*m^2, izz: 700 kg*m^2}
    profile: ../assets/profiles/S1002.prw
cameras:
)";

const std::string kSide =
    "  - {name: side, position: {x: 10 m, y: -8 m, z: 3 m}, look_at: {x: 10 m, y: 0 m, z: 0.5 m}}\n";

Scenario Load(const std::string& cameras, const ScenarioLimits& limits = {}) {
  return load_scenario_text(kBase + cameras, "cams.yaml", kScenarioDir, {}, limits);
}

std::string Error(const std::string& cameras, const ScenarioLimits& limits = {}) {
  try {
    Load(cameras, limits);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without an error:\n" << cameras;
  return "";
}

TEST(Cameras, DefaultsAndUnits) {
  const Scenario s = Load(kSide +
                          "  - name: front\n"
                          "    follow: wheelset_1\n"
                          "    position: {x: 12 m, y: 0 m, z: 1500 mm}\n"
                          "    look_at: {x: -1 m, y: 0 m, z: 0 m}\n"
                          "    field_of_view: 30 deg\n"
                          "    width: 640\n"
                          "    height: 360\n"
                          "    frame_rate: 1 kHz\n"
                          "    start: 100 ms\n"
                          "    end: 0.5 s\n");
  ASSERT_EQ(s.cameras.size(), 2u);
  const CameraSpec& a = s.cameras[0];
  EXPECT_EQ(a.name, "side");
  EXPECT_EQ(a.follow, "");
  EXPECT_EQ(a.position.y, -8.0);
  EXPECT_EQ(a.look_at.z, 0.5);
  EXPECT_NEAR(a.field_of_view, 40 * M_PI / 180, 1e-15);  // default 40 deg
  EXPECT_EQ(a.width, 1280);
  EXPECT_EQ(a.height, 720);
  EXPECT_EQ(a.frame_rate, 500.0);
  EXPECT_EQ(a.start, 0.0);
  EXPECT_FALSE(a.end.has_value());
  EXPECT_EQ(a.frame_count(s.simulation.duration), 501);  // 0, 2 ms, ..., 1 s
  const CameraSpec& b = s.cameras[1];
  EXPECT_EQ(b.follow, "wheelset_1");
  EXPECT_EQ(b.position.z, 1.5);
  EXPECT_NEAR(b.field_of_view, 30 * M_PI / 180, 1e-15);
  EXPECT_EQ(b.frame_rate, 1000.0);
  EXPECT_EQ(b.start, 0.1);
  EXPECT_EQ(*b.end, 0.5);
  EXPECT_EQ(b.frame_count(s.simulation.duration), 401);
  EXPECT_DOUBLE_EQ(b.frame_time(400), 0.5);
}

TEST(Cameras, FrameCount) {
  CameraSpec c;
  c.frame_rate = 300;
  c.start = 0.01;
  c.end = 0.06;
  EXPECT_EQ(c.frame_count(1.0), 16);   // 0.05 s x 300 Hz = 15 intervals (rounding-proof)
  EXPECT_EQ(c.frame_count(0.03), 7);   // cut at the end of the run
  EXPECT_EQ(c.frame_count(0.01), 1);   // the frame at start only
  EXPECT_EQ(c.frame_count(0.005), 0);  // starts after the run
  c.end.reset();
  EXPECT_EQ(c.frame_count(2.0), 598);
}

TEST(Cameras, NoneAndEmptyList) {
  EXPECT_TRUE(load_scenario_text(kBase.substr(0, kBase.size() - 9), "cams.yaml", kScenarioDir).cameras.empty());
  EXPECT_TRUE(Load(" []\n").cameras.empty());  // "cameras: []": none
}

TEST(Cameras, ResolvedRoundTrip) {
  const Scenario first = Load(kSide + "  - {name: b, follow: bogie_1, position: {x: 1 m, y: 2 m, z: 3 m}, "
                                      "look_at: {x: 0 m, y: 0 m, z: 0 m}, end: 0.25 s}\n");
  const std::string y = resolved_scenario_yaml(first);
  EXPECT_NE(y.find("cameras:\n  - name: \"side\"\n    follow: \"\"\n    coordinates: \"world\"\n    position:\n      x: 10 m\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("    field_of_view: 0.6981317007977318 rad\n"), std::string::npos) << y;
  const Scenario second = load_scenario_text(y, "resolved.yaml", "/");
  ASSERT_EQ(second.cameras.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const CameraSpec &a = first.cameras[i], &b = second.cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.follow, b.follow);
    EXPECT_EQ(a.position.x, b.position.x);
    EXPECT_EQ(a.look_at.y, b.look_at.y);
    EXPECT_EQ(a.field_of_view, b.field_of_view);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.frame_rate, b.frame_rate);
    EXPECT_EQ(a.start, b.start);
    EXPECT_EQ(a.end, b.end);
  }
  EXPECT_EQ(resolved_scenario_yaml(second), y);
}

TEST(CameraErrors, EachWithItsPlace) {
  EXPECT_EQ(Error("  - {name: my cam, position: {x: 1 m, y: -8 m, z: 3 m}, look_at: {x: 1 m, y: 0 m, z: 0 m}}\n"),
            "cams.yaml:22:12: cameras[0].name: 'my cam' is not a camera name (expected letters, digits, "
            "'_' and '-': it names the directory frames/<name>/)");
  EXPECT_EQ(Error(kSide + kSide),
            "cams.yaml:23:12: cameras[1].name: 'side' is already the name of cameras[0] (expected each "
            "camera name once)");
  EXPECT_EQ(Error("  - name: c\n    follow: body\n    position: {x: 1 m, y: -8 m, z: 3 m}\n"
                  "    look_at: {x: 1 m, y: 0 m, z: 0 m}\n"),
            "cams.yaml:23:13: cameras[0].follow: 'body' is not a body of this vehicle (expected one of: "
            "bogie_1, wheelset_1, wheelset_2)");
  EXPECT_EQ(Error("  - name: c\n    look_at: {x: 1 m, y: 0 m, z: 0 m}\n"),
            "cams.yaml:22:5: cameras[0].position: missing required key (expected a mapping with required "
            "keys x, y, z)");
  EXPECT_EQ(Error("  - name: c\n    position: {x: 1 m, y: -8 m}\n    look_at: {x: 1 m, y: 0 m, z: 0 m}\n"),
            "cams.yaml:23:15: cameras[0].position.z: missing required key (expected a length [m])");
  const std::string at = "  - name: c\n    position: {x: 1 m, y: -8 m, z: 3 m}\n    look_at: {x: 1 m, y: 0 m, z: 0 m}\n";
  EXPECT_EQ(Error(at + "    field_of_view: 180 deg\n"),
            "cams.yaml:25:20: cameras[0].field_of_view: 3.141592653589793 rad is out of range (expected "
            "0 rad < field_of_view <= 2.96705972839 rad (170 deg))");
  EXPECT_EQ(Error(at + "    width: 10\n"),
            "cams.yaml:25:12: cameras[0].width: 10 is out of range (expected 16 <= width <= 8192 pixels)");
  EXPECT_EQ(Error(at + "    height: 10000\n"),
            "cams.yaml:25:13: cameras[0].height: 10000 is out of range (expected 16 <= height <= 8192 "
            "pixels)");
  EXPECT_EQ(Error(at + "    frame_rate: 5 kHz\n"),
            "cams.yaml:25:17: cameras[0].frame_rate: 5000 Hz is out of range (expected 0 Hz < frame_rate "
            "<= 1/simulation.time_step = 2000 Hz)");
  EXPECT_EQ(Error(at + "    start: 0.5 s\n    end: 0.2 s\n"),
            "cams.yaml:26:10: cameras[0].end: 0.2 s is out of range (expected end >= 0.5 s)");
  EXPECT_EQ(Error(at + "    start: -1 s\n"),
            "cams.yaml:25:12: cameras[0].start: -1 s is out of range (expected start >= 0 s)");
  EXPECT_EQ(Error("  - name: c\n    position: {x: 1 m, y: -8 m, z: 3 m}\n    look_at: {x: 1 m, y: -8 m, z: 3 m}\n"),
            "cams.yaml:24:14: cameras[0].look_at: is the camera position (expected a point at least 1 mm "
            "away from it)");
  EXPECT_EQ(Error("  - name: c\n    position: {x: 1 m, y: -8 m, z: 3 m}\n    look_at: {x: 1 m, y: -8 m, z: 0 m}\n"),
            "cams.yaml:24:14: cameras[0].look_at: is straight above or below the camera (expected a view "
            "that is not vertical: z is up in the image)");
  EXPECT_EQ(Error("  - {name: c, position: {x: 1 m, y: -8 m, z: 3 m}, look_at: {x: 1 m, y: 0 m, z: 0 m}, "
                  "zoom: 2}\n"),
            "cams.yaml:22:87: cameras[0].zoom: unknown key (expected one of: name, follow, coordinates, position, "
            "look_at, field_of_view, width, height, frame_rate, start, end)");
}

TEST(CameraErrors, FrameAndPixelLimits) {
  ScenarioLimits lim;
  lim.max_frames = 1000;
  const std::string two = kSide + "  - {name: front, position: {x: 20 m, y: 0 m, z: 2 m}, "
                                  "look_at: {x: 10 m, y: 0 m, z: 0.5 m}, frame_rate: 1 kHz}\n";
  EXPECT_EQ(Error(two, lim),
            "cams.yaml:22:3: cameras: 1502 frames (side 501, front 1001) is more than the limit of 1000 "
            "(expected fewer frames: shorter start..end windows or lower frame_rate, or a higher limit: "
            "--max-frames)");
  lim.max_frames = 2000;
  EXPECT_NO_THROW(Load(two, lim));
  lim.max_pixels = 1'000'000'000;  // 1502 frames of 1280x720 are 1.38e9
  EXPECT_EQ(Error(two, lim),
            "cams.yaml:22:3: cameras: 1384243200 pixels in 1502 frames (side 501, front 1001) is more "
            "than the limit of 1000000000 (expected fewer or smaller frames, or a higher limit: "
            "--max-pixels)");
  // The default limits take the shipped scenarios.
  EXPECT_NO_THROW(test::load("wagon-52kmh-straight.yaml"));
}

// The study scenarios' cameras, as the footage shows them: a side view from
// beside the track at the derailment site (x = 30 m), a front view from
// ahead of it looking back along -x at the oncoming vehicle; few enough
// frames for the main job.
TEST(Cameras, ShippedScenariosHaveSideAndFrontViews) {
  for (const char* file : {"wagon-52kmh-straight.yaml", "bogie-27kmh-straight.yaml"}) {
    SCOPED_TRACE(file);
    const Scenario s = test::load(file);
    ASSERT_EQ(s.cameras.size(), 2u);
    const CameraSpec& side = s.cameras[0];
    const CameraSpec& front = s.cameras[1];
    EXPECT_EQ(side.name, "side");
    EXPECT_EQ(front.name, "front");
    // Side: beside the track, looking across it at x = 30 m.
    EXPECT_EQ(side.look_at.x, 30.0);
    EXPECT_EQ(side.position.x, 30.0);
    EXPECT_LT(side.position.y, -s.track.side_barriers.offset);
    EXPECT_GT(side.look_at.y - side.position.y, 5.0);
    // Front: ahead of the site and of the vehicle, looking back along -x.
    EXPECT_GT(front.position.x, 40.0);
    EXPECT_LT(front.look_at.x - front.position.x, -10.0);
    EXPECT_NEAR(front.position.y, 0.0, 0.5);
    // The vehicle moves +x from x = 20 m.
    EXPECT_EQ(s.vehicle.start_position, 20.0);
    EXPECT_GT(s.vehicle.speed, 0.0);
    long frames = 0;
    for (const CameraSpec& c : s.cameras) frames += c.frame_count(s.simulation.duration);
    EXPECT_LE(frames, 1300);
    EXPECT_GT(frames, 100);
  }
}

}  // namespace
}  // namespace derail
