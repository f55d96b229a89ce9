// The detailed frame model of the three-piece bogie (docs/model.md,
// "Detailed frame model"): loading, the mass split, standing still, the
// derailment, determinism; and the run comparison (core/compare).
#include <gtest/gtest.h>

#include <fstream>

#include "derail/compare.hpp"
#include "derail/run.hpp"
#include "derail/vehicle_outline.hpp"
#include "derail/world.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

const Override kDetailed{"vehicle.bogie.frame_model", "detailed"};

std::string load_error(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    load_scenario_text(text, "bad.yaml", std::string(DERAIL_SOURCE_DIR) + "/scenarios", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the scenario loaded without an error";
  return "";
}

TEST(DetailedFrame, LoaderAcceptsTheTwoModelsAndRejectsOthers) {
  EXPECT_EQ(test::load("bogie-27kmh-derail.yaml").vehicle.bogie.frame_model,
            "simplified");  // default
  EXPECT_TRUE(test::load("bogie-27kmh-derail.yaml", {kDetailed}).vehicle.bogie.is_detailed());
  // The side frames are bodies instruments and cameras can name.
  EXPECT_NO_THROW(
      test::load("bogie-27kmh-derail.yaml", {kDetailed,
                                             {"instruments[0].body", "bogie_1.side_frame_left"},
                                             {"cameras[0].follow", "bogie_1.side_frame_right"}}));
  const std::string text = test::read_file(test::scenario_path("bogie-27kmh-derail.yaml"));
  const std::string anchor = "    kind: three-piece\n";
  const size_t at = text.find(anchor);
  ASSERT_NE(at, std::string::npos);
  // The line of the bad value: the anchor's line + 1, its value at column 18.
  const int line = 1 + int(std::count(text.begin(), text.begin() + long(at), '\n')) + 1;
  std::string bad = text;
  bad.insert(at + anchor.size(), "    frame_model: exact\n");
  EXPECT_EQ(load_error(bad), "bad.yaml:" + std::to_string(line) +
                                 ":18: vehicle.bogie.frame_model: 'exact' is not a frame model "
                                 "(expected simplified or detailed)");
  // Bolster and side frames are a three-piece bogie's parts.
  const std::string welded = load_error(text, {kDetailed, {"vehicle.bogie.kind", "welded"}});
  EXPECT_NE(welded.find("vehicle.bogie.frame_model: detailed is a three-piece bogie's model"),
            std::string::npos)
      << welded;
  // Side frames heavier than the frame allows leave the bolster nothing.
  const std::string heavy =
      load_error(text, {kDetailed, {"vehicle.bogie.detailed.side_frame_mass", "800 kg"}});
  EXPECT_NE(heavy.find("vehicle.bogie.detailed.side_frame_mass: 800 kg is out of range"),
            std::string::npos)
      << heavy;
  const std::string long_frames =
      load_error(text, {kDetailed, {"vehicle.bogie.detailed.side_frame_length", "3.5 m"}});
  EXPECT_NE(long_frames.find("leave the bolster no rigid body's inertia"), std::string::npos)
      << long_frames;
}

TEST(DetailedFrame, PartsHaveTheSimplifiedFramesMassCentreAndInertia) {
  const Scenario sc = test::load("bogie-27kmh-derail.yaml", {kDetailed});
  const FrameSpec& fr = sc.vehicle.bogie.frame;
  const std::vector<FrameBodyPart> parts =
      detailed_frame_parts(sc.vehicle.bogie, sc.vehicle.wheelset);
  ASSERT_EQ(parts.size(), 3u);
  // Sum of the parts about the common centre of gravity (parallel axes).
  double mass = 0;
  Vec3 moment = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
  for (const FrameBodyPart& p : parts) {
    EXPECT_GT(p.mass, 0);
    EXPECT_GT(std::min({p.inertia.ixx, p.inertia.iyy, p.inertia.izz}), 0) << p.suffix;
    mass += p.mass;
    moment += p.mass * p.offset;
    inertia += Vec3(p.inertia.ixx, p.inertia.iyy, p.inertia.izz).asDiagonal();
    inertia +=
        p.mass * (p.offset.squaredNorm() * Mat3::Identity() - p.offset * p.offset.transpose());
  }
  EXPECT_NEAR(mass, 1585, 1585 * 1e-6);  // study Table 1
  EXPECT_LT(moment.norm(), 1e-9);
  EXPECT_NEAR(inertia(0, 0), 1420.6, 1420.6 * 1e-6);
  EXPECT_NEAR(inertia(1, 1), 493.6, 493.6 * 1e-6);
  EXPECT_NEAR(inertia(2, 2), 1812.2, 1812.2 * 1e-6);
  EXPECT_LT((inertia - inertia.diagonal().asDiagonal().toDenseMatrix()).norm(), 1e-9)
      << "principal axes";
  // The side frames' own inertia is that of their box, not the remainder.
  const DetailedFrameSpec& d = sc.vehicle.bogie.detailed;
  EXPECT_NEAR(parts[1].inertia.iyy,
              d.side_frame_mass *
                  (std::pow(d.side_frame_length, 2) + std::pow(d.side_frame_height, 2)) / 12,
              1e-9);

  // The world builds them where the split says, under the frame's names.
  World w(sc);
  const std::vector<std::string> names = {"bogie_1", "bogie_1.side_frame_left",
                                          "bogie_1.side_frame_right"};
  const Vec3 cg(sc.vehicle.start_position, 0, fr.cg_height);
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& info = w.bodies();
    const auto it = std::find_if(info.begin(), info.end(),
                                 [&](const BodyInfo& b) { return b.name == names[i]; });
    ASSERT_NE(it, info.end()) << names[i];
    EXPECT_EQ(it->mass, parts[i].mass);
    EXPECT_LT((w.state({int(it - info.begin())}).position - cg - parts[i].offset).norm(), 1e-12)
        << names[i];
  }
  EXPECT_EQ(w.bodies_with_role(BodyRole::BogieFrame).size(), 1u);
  EXPECT_EQ(w.bodies_with_role(BodyRole::SideFrame).size(), 2u);
  EXPECT_NEAR(w.vehicle_weight(), 3800 * sc.simulation.gravity, 1e-6);  // Table 1 bogie weight
}

TEST(DetailedFrame, StandingBogieCarriesItsWeightOnEveryWheelAndStaysPut) {
  World w(test::load("bogie-27kmh-straight.yaml", {kDetailed, {"vehicle.speed", "0 m/s"}}));
  const double weight = 3800 * 9.80665;  // Table 1
  std::vector<BodyState> start;
  for (size_t i = 0; i < w.bodies().size(); ++i) start.push_back(w.state({int(i)}));
  // 1 s, then the mean wheel loads over a further 0.2 s.
  while (w.time() < 1.0 - 1e-9) w.step();
  std::vector<double> mean(4, 0.0);
  const long n = std::lround(0.2 / w.time_step());
  for (long i = 0; i < n; ++i) {
    w.step();
    for (size_t k = 0; k < 2; ++k)
      for (size_t s = 0; s < 2; ++s)
        mean[2 * k + s] += w.wheel_contacts()[k].wheel[s].vertical_force / double(n);
  }
  for (size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(mean[i], weight / 4, 0.02 * weight / 4) << "wheel " << i;
  // Built at rest on its springs: nothing moves by more than 0.01 mm or 0.01 mrad
  // (a nest compresses 1.1 mm under the bolster).
  for (size_t i = 0; i < w.bodies().size(); ++i) {
    const BodyState s = w.state({int(i)});
    ASSERT_TRUE(s.position.allFinite() && s.velocity.allFinite()) << w.bodies()[i].name;
    EXPECT_LT((s.position - start[i].position).norm(), 1e-5) << w.bodies()[i].name;
    EXPECT_LT(s.orientation.angularDistance(start[i].orientation), 1e-5) << w.bodies()[i].name;
    EXPECT_LT(s.velocity.norm(), 1e-4) << w.bodies()[i].name;
  }
}

TEST(DetailedFrame, WagonOnDetailedBogiesStandsStillOnItsNests) {
  // The car body's share rests on each bolster's pivot and goes through the
  // nests: built at rest, nothing moves, and every wheel carries 1/8.
  World w(test::load("wagon-52kmh-straight.yaml", {{"vehicle.bogie.kind", "three-piece"},
                                                    kDetailed,
                                                    {"vehicle.speed", "0 m/s"}}));
  ASSERT_EQ(w.bodies_with_role(BodyRole::SideFrame).size(), 4u);
  const double weight = (5000 + 2 * 4500) * 9.80665;  // Tables 6 and 7
  std::vector<BodyState> start;
  for (size_t i = 0; i < w.bodies().size(); ++i) start.push_back(w.state({int(i)}));
  while (w.time() < 1.0 - 1e-9) w.step();
  for (const WheelsetContact& c : w.wheel_contacts())
    for (const WheelContact& wc : c.wheel) EXPECT_NEAR(wc.vertical_force, weight / 8, 0.02 * weight / 8);
  for (size_t i = 0; i < w.bodies().size(); ++i)
    EXPECT_LT((w.state({int(i)}).position - start[i].position).norm(), 1e-4) << w.bodies()[i].name;
}

TEST(DetailedFrame, SpringNestsDeflectAsByHand) {
  // A load on the standing bolster: the two nests share it, so the bolster
  // moves against the side frames by F / (2 k), down under a vertical load
  // and sideways (within the gibs) under a lateral one.
  for (const Vec3& load : {Vec3(0, 0, -10e3), Vec3(0, 5e3, 0)}) {
    const Scenario sc =
        test::load("bogie-27kmh-straight.yaml", {kDetailed, {"vehicle.speed", "0 m/s"}});
    World w(sc);
    const BodyId bolster = w.bodies_with_role(BodyRole::BogieFrame).front();
    const auto side = w.bodies_with_role(BodyRole::SideFrame);
    auto relative = [&] {
      return Vec3(w.state(bolster).position -
                  (w.state(side[0]).position + w.state(side[1]).position) / 2);
    };
    const Vec3 before = relative();
    w.set_external_force(bolster, load);
    while (w.time() < 0.5) w.step();
    const DetailedFrameSpec& d = sc.vehicle.bogie.detailed;
    const double k = load.z() != 0 ? d.vertical_stiffness : d.lateral_stiffness;
    const Vec3 expected = load / (2 * k);
    const Vec3 moved = relative() - before;
    EXPECT_NEAR(moved.norm(), expected.norm(), 0.02 * expected.norm()) << load.transpose();
    EXPECT_GT(moved.dot(expected), 0.99 * moved.norm() * expected.norm())
        << "direction " << moved.transpose();
  }
}

TEST(DetailedFrame, EnergyNeverRisesInFreeRunningOrThroughTheDerailment) {
  {
    World w(test::load("bogie-27kmh-straight.yaml",
                       {kDetailed, {"vehicle.initial_lateral_velocity", "0.3 m/s"}}));
    const test::EnergyRise rise = test::worst_energy_rise(w, 2.0);
    EXPECT_LT(rise.worst, 0.01) << "free running, at t = " << rise.time << " s";
  }
  World w(test::load("bogie-27kmh-derail.yaml", {kDetailed}));
  const test::EnergyRise rise = test::worst_energy_rise(w, 1.5);
  EXPECT_LT(rise.worst, 0.01) << "derailment, at t = " << rise.time << " s";
  const auto derailed = std::find_if(w.events().begin(), w.events().end(),
                                     [](const Event& e) { return e.type == "derailment"; });
  ASSERT_NE(derailed, w.events().end()) << "the detailed bogie did not derail";
  EXPECT_EQ(derailed->subject.rfind("wheelset_1", 0), 0u) << "the front wheelset derails first";
  // Still one bogie: the bolster within the side frames' gibs and the side frames on their boxes.
  const auto side = w.bodies_with_role(BodyRole::SideFrame);
  const BodyState b = w.state(w.bodies_with_role(BodyRole::BogieFrame).front());
  for (const BodyId s : side) EXPECT_LT((w.state(s).position - b.position).norm(), 1.2);
}

TEST(DetailedFrame, TheWindowKeepsTheSideFramesWithTheDerailedBolster) {
  // The bolster tilts and warps against a side frame freely within the
  // window's stops (2 deg), then 5 MN*m/rad holds it: through the whole
  // derailment the parts stay within a few degrees of each other (without
  // the stops the bolster rolled 0.15 rad against an upright side frame).
  const Scenario sc = test::load("bogie-27kmh-derail.yaml", {kDetailed});
  World w(sc);
  const BodyId bolster = w.bodies_with_role(BodyRole::BogieFrame).front();
  double worst = 0;
  while (w.time() < sc.simulation.duration - 1e-9) {
    w.step();
    for (const BodyId s : w.bodies_with_role(BodyRole::SideFrame))
      worst = std::max(worst, w.state(s).orientation.angularDistance(w.state(bolster).orientation));
  }
  EXPECT_GT(worst, sc.vehicle.bogie.detailed.tilt_stop) << "the stops were never reached";
  EXPECT_LT(worst, 0.08);
}

TEST(DetailedFrame, TwoRunsAreByteIdenticalAndDifferFromTheSimplifiedModel) {
  const std::vector<Override> o1s = {{"simulation.duration", "1.0 s"}};
  std::vector<Override> detailed = o1s;
  detailed.push_back(kDetailed);
  test::TempDir tmp;
  RunOptions o;
  for (const char* dir : {"a", "b"}) {
    o.out_dir = (tmp.path() / dir).string();
    run_scenario(test::load("bogie-27kmh-derail.yaml", detailed), o);
  }
  o.out_dir = (tmp.path() / "simplified").string();
  run_scenario(test::load("bogie-27kmh-derail.yaml", o1s), o);
  const std::string a = test::read_file(tmp.path() / "a" / "timeseries.csv");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == test::read_file(tmp.path() / "b" / "timeseries.csv"));
  EXPECT_TRUE(test::read_file(tmp.path() / "a" / "events.csv") ==
              test::read_file(tmp.path() / "b" / "events.csv"));
  EXPECT_TRUE(test::read_file(tmp.path() / "a" / "poses.bin") ==
              test::read_file(tmp.path() / "b" / "poses.bin"));

  // The comparison of a run with itself is zero; with the simplified model it is not.
  const RunComparison same = compare_runs((tmp.path() / "a").string(), (tmp.path() / "b").string());
  EXPECT_EQ(same.max_dx, 0.0);
  EXPECT_EQ(same.max_dy, 0.0);
  EXPECT_GT(same.wall_time_a, 0.0);
  const RunComparison diff =
      compare_runs((tmp.path() / "a").string(), (tmp.path() / "simplified").string());
  EXPECT_GT(diff.max_dy, 1e-3);
  EXPECT_GT(diff.t_dy, 0.2) << "both start in the same place";
}

TEST(Compare, LargestDifferencesAndTheirTimes) {
  Trajectory a, b;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.01;
    a.t.push_back(t), b.t.push_back(t);
    a.x.push_back(2 * t), b.x.push_back(2 * t + 0.186 * t * t);  // grows to 186 mm at the end
    a.y.push_back(0.0),
        b.y.push_back(0.103 * std::exp(-std::pow((t - 0.5) / 0.1, 2)));  // 103 mm at 0.5 s
  }
  const RunComparison c = compare_trajectories(a, b);
  EXPECT_NEAR(c.max_dx, 0.186, 1e-12);
  EXPECT_DOUBLE_EQ(c.t_dx, 1.0);
  EXPECT_NEAR(c.max_dy, 0.103, 1e-12);
  EXPECT_DOUBLE_EQ(c.t_dy, 0.5);
  // A shorter run: compared over the samples both have.
  b.t.resize(51), b.x.resize(51), b.y.resize(51);
  EXPECT_DOUBLE_EQ(compare_trajectories(a, b).t_dx, 0.5);
  b.t[3] += 0.001;
  EXPECT_THROW(compare_trajectories(a, b), CompareError);
}

TEST(Compare, ReadsRunDirectories) {
  test::TempDir tmp;
  for (const char* dir : {"a", "b"}) {
    std::filesystem::create_directory(tmp.path() / dir);
    const bool is_a = std::string(dir) == "a";
    std::ofstream(tmp.path() / dir / "timeseries.csv")
        << "time,bogie_1.x,bogie_1.y,wheelset_1.x\n0,1,0,9\n0.001,1.5," << (is_a ? "0.25" : "-0.5")
        << ",9\n";
    std::ofstream(tmp.path() / dir / "summary.json")
        << "{\"status\": \"completed\", \"wall_time\": " << (is_a ? "2.5" : "1.25")
        << ", \"x\": 1}\n";
  }
  const RunComparison c = compare_runs((tmp.path() / "a").string(), (tmp.path() / "b").string());
  EXPECT_EQ(c.max_dx, 0.0);
  EXPECT_EQ(c.max_dy, 0.75);
  EXPECT_EQ(c.t_dy, 0.001);
  EXPECT_EQ(c.wall_time_a, 2.5);
  EXPECT_EQ(c.wall_time_b, 1.25);
  EXPECT_THROW(compare_runs((tmp.path() / "a").string(), (tmp.path() / "b").string(), "bogie_2"),
               CompareError);
  EXPECT_THROW(read_trajectory((tmp.path() / "none").string()), CompareError);
}

}  // namespace
}  // namespace derail
