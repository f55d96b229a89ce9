// Trains (issue 6): layout, static loads, the coupler's law, a 10-car
// train through a derailment, and bad train input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "derail/sweep.hpp"
#include "derail/vehicle_layout.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

constexpr const char* kFreight = "freight-10car-52kmh-dcp1.yaml";
constexpr const char* kKtx = "ktx-like-150kmh-dcp1.yaml";

// A train standing still on straight track without device or DCP.
const std::vector<Override> kAtRest = {parse_override("vehicle.speed=0.001 m/s"),
                                       parse_override("derailment_device=null"),
                                       parse_override("containment=[]"), parse_override("instruments=[]"),
                                       parse_override("expect=null")};

TEST(Train, FreightLayoutNamesAndSpacesTheCars) {
  const Scenario s = test::load(kFreight);
  const VehicleLayout l = layout_vehicle(s);
  ASSERT_EQ(l.cars.size(), 10u);
  ASSERT_EQ(l.bogies.size(), 20u);
  EXPECT_EQ(l.body_names().size(), 70u);  // 10 x (body + 2 frames + 4 wheelsets)
  EXPECT_EQ(l.body_names().front(), "car_1.body");
  EXPECT_EQ(l.body_names().back(), "car_10.wheelset_4");
  // 12 m bodies, 1 m coupler gap: a car every 13 m behind the first.
  for (size_t i = 0; i < l.cars.size(); ++i) {
    EXPECT_NEAR(l.cars[i].x, 140.0 - 13.0 * double(i), 1e-9);
    EXPECT_EQ(l.cars[i].coupled, i > 0);
  }
  EXPECT_NEAR(l.front, 146.0, 1e-9);
  EXPECT_NEAR(l.rear, 140.0 - 13.0 * 9 - 6.0, 1e-9);
  for (const BogieLayout& b : l.bogies) EXPECT_DOUBLE_EQ(b.carried_mass, 2500.0);
}

TEST(Train, ArticulatedTrailersShareTheirBogies) {
  const Scenario s = test::load(kKtx);
  const VehicleLayout l = layout_vehicle(s);
  ASSERT_EQ(l.cars.size(), 5u);
  // Power car 2 bogies, end trailer 2, three articulated trailers 1 each.
  ASSERT_EQ(l.bogies.size(), 7u);
  EXPECT_FALSE(l.cars[1].articulated);
  EXPECT_TRUE(l.cars[1].coupled);
  for (int i = 2; i < 5; ++i) {
    EXPECT_TRUE(l.cars[size_t(i)].articulated);
    EXPECT_FALSE(l.cars[size_t(i)].coupled);
    EXPECT_EQ(l.cars[size_t(i)].front_bogie, l.cars[size_t(i - 1)].rear_bogie);
    EXPECT_EQ(l.bogies[size_t(l.cars[size_t(i)].rear_bogie)].name, "car_" + std::to_string(i + 1) + ".bogie_2");
  }
  // A Jacobs bogie carries half of each of its two bodies, an end bogie half of one.
  const double trailer = s.vehicle.body->mass;
  EXPECT_DOUBLE_EQ(l.bogies[size_t(l.cars[2].front_bogie)].carried_mass, trailer);
  EXPECT_DOUBLE_EQ(l.bogies[size_t(l.cars[1].front_bogie)].carried_mass, trailer / 2);
  EXPECT_DOUBLE_EQ(l.bogies.back().carried_mass, trailer / 2);
  EXPECT_DOUBLE_EQ(l.bogies.front().carried_mass, s.train->cars[0].body->mass / 2);
}

// Each bogie's four wheels carry what rests on it, and all wheels the
// train's weight: the static loads the builder placed it with hold.
TEST(Train, ArticulatedTrainStandsOnItsWheels) {
  const Scenario s = test::load(kKtx, kAtRest);
  World w(s);
  for (int i = 0; i < 600; ++i) w.step();
  test::expect_wheels_carry_the_weight(s, w);
}

// Pulling the front car of two: the train accelerates as one, and the
// coupler stretches by half its slack plus the rear car's inertial load over
// the draft gear's stiffness.
TEST(Train, CouplerStretchesBySlackPlusLoadOverStiffness) {
  std::vector<Override> o = kAtRest;
  o.push_back(parse_override("train.cars[0].count=2"));
  o.push_back(parse_override("train.coupler.stiffness=2 MN/m"));  // the load's share ~ the slack's
  const Scenario s = test::load(kFreight, o);
  World w(s);
  const auto cars = w.bodies_with_role(BodyRole::CarBody);
  ASSERT_EQ(cars.size(), 2u);
  const double rest = w.state(cars[0]).position.x() - w.state(cars[1]).position.x();
  const double pull = 40e3;  // [N]
  w.set_external_force(cars[0], Vec3(pull, 0, 0));
  for (int i = 0; i < 4000; ++i) w.step();  // 2 s: the draft gear's oscillation has died out
  const double stretch = w.state(cars[0]).position.x() - w.state(cars[1]).position.x() - rest;
  const double half = w.vehicle_weight() / s.simulation.gravity / 2;  // each car with its bogies
  const double tension = pull * half / (2 * half);
  const CouplerSpec& k = s.train->coupler;
  EXPECT_NEAR(stretch, k.slack / 2 + tension / k.stiffness, 0.05 * (k.slack / 2 + tension / k.stiffness));
  ASSERT_EQ(w.couplers().size(), 1u);
  EXPECT_EQ(w.couplers()[0].name, "car_1-car_2");
  EXPECT_NEAR(w.couplers()[0].force, tension, 0.05 * tension);  // reported as it acts
  EXPECT_GT(w.state(cars[1]).velocity.x(), 0.5);  // both cars were pulled along
}

// With side buffers, a train pushed from behind is held apart by the
// buffers (the bar only pulls): they compress by half the slack plus the
// load over their two stiffnesses.
TEST(Train, BuffersTakeTheBuffingLoad) {
  std::vector<Override> o = kAtRest;
  o.push_back(parse_override("train.cars[0].count=2"));
  o.push_back(parse_override("train.coupler.buffers={spacing: 1.75 m, stiffness: 2 MN/m}"));
  const Scenario s = test::load(kFreight, o);
  World w(s);
  const auto cars = w.bodies_with_role(BodyRole::CarBody);
  const double rest = w.state(cars[0]).position.x() - w.state(cars[1]).position.x();
  const double push = 40e3;  // [N] on the rear car, forwards
  w.set_external_force(cars[1], Vec3(push, 0, 0));
  for (int i = 0; i < 4000; ++i) w.step();
  const double squeeze = rest - (w.state(cars[0]).position.x() - w.state(cars[1]).position.x());
  const double load = push / 2;  // the front car's share
  const CouplerSpec& k = s.train->coupler;
  const double expected = k.slack / 2 + load / (2 * k.buffers->stiffness);
  EXPECT_NEAR(squeeze, expected, 0.05 * expected);
  EXPECT_NEAR(w.couplers()[0].force, -load, 0.05 * load);  // buffing: negative
}

// A pinned bar passes no side load until it has swung to max_angle: a car
// pushed sideways drags the car ahead along only through the swing stop.
TEST(Train, SwingStopPassesSideLoadBeyondMaxAngle) {
  auto front_car_shift = [](const char* max_angle) {
    std::vector<Override> o = kAtRest;
    o.push_back(parse_override("train.cars[0].count=2"));
    o.push_back(parse_override(std::string("train.coupler.max_angle=") + max_angle));
    World w(test::load(kFreight, o));
    const auto cars = w.bodies_with_role(BodyRole::CarBody);
    w.set_external_force(cars[1], Vec3(0, 30e3, 0));
    for (int i = 0; i < 1000; ++i) w.step();
    return w.state(cars[0]).position.y();
  };
  const double free = front_car_shift("13 deg");
  const double stopped = front_car_shift("0.01 deg");
  EXPECT_GT(stopped, 1e-4);
  EXPECT_GT(stopped, 5 * std::abs(free)) << "free " << free << " m, stopped " << stopped << " m";
}

// A 10-car train through the derailment (must-hold 3): no NaN, no instability,
// and its mechanical energy never rises by more than 1 % between samples.
TEST(Train, TenCarTrainRunsStablyThroughTheDerailment) {
  const Scenario s = test::load(kFreight);
  World w(s);
  test::expect_bounded_derailment(w, s.simulation.duration);
}

// The high-speed trainset at 150 km/h through its derailment onto the DCP:
// the same energy bound, and the trailers stay between the DCP and the
// side barriers (the wall guides them; nothing leaves the track).
TEST(Train, HighSpeedTrainsetStaysBoundedThroughTheDerailment) {
  const Scenario s = test::load(kKtx);
  World w(s);
  const test::EnergyRise rise = test::worst_energy_rise(w, s.simulation.duration);
  EXPECT_LT(rise.worst, 0.01) << "at t = " << rise.time << " s";
  for (const BodyId id : w.bodies_with_role(BodyRole::Wheelset)) {
    const BodyState st = w.state(id);
    EXPECT_TRUE(std::isfinite(st.position.norm())) << w.bodies()[size_t(id.index)].name;
    EXPECT_LT(std::abs(st.position.y()), s.track.side_barriers.offset) << w.bodies()[size_t(id.index)].name;
  }
}

// The shipped train sweep: 3 train lengths x 8 device positions, every case
// a valid scenario (prepare_sweep compiles each), the device within one
// sleeper spacing ahead of the train.
TEST(Train, ShippedTrainSweepPrepares) {
  const PreparedSweep p =
      prepare_sweep(load_sweep(std::string(DERAIL_SOURCE_DIR) + "/scenarios/sweeps/freight-cars-x-device.yaml"));
  ASSERT_EQ(p.plan.cases.size(), 24u);
  EXPECT_EQ(p.plan.parameters, (std::vector<std::string>{"train.cars[0].count", "derailment_device.position"}));
  for (const auto& c : p.plan.cases) {
    const double x = std::stod(c.values[1]);
    EXPECT_GE(x, 147.0);
    EXPECT_LT(x, 147.65);
  }
  EXPECT_EQ(p.plan.cases[0].values[1], p.plan.cases[8].values[1]);  // the same draws for each length
}

// Bad train input: an error at the offending key, with its line.
// `line_offset`: lines from the start of `to` to the offending key.
std::string TrainError(const std::string& from, const std::string& to, int line_offset = 0) {
  std::string text = test::read_file(test::scenario_path(kFreight));
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    load_scenario_text(text, "bad.yaml", std::string(DERAIL_SOURCE_DIR) + "/scenarios");
  } catch (const ScenarioError& e) {
    const int line = 1 + line_offset + int(std::count(text.begin(), text.begin() + long(at), '\n'));
    EXPECT_EQ(e.line(), line) << e.what();
    return e.key_path() + ": " + e.message();
  }
  ADD_FAILURE() << "loaded";
  return "";
}

TEST(Train, BadInputIsReportedAtItsKey) {
  EXPECT_EQ(TrainError("count: 10}", "count: 10, articulated: true}"),
            "train.cars[0].articulated: the first car has no car in front to rest on (expected false)");
  EXPECT_EQ(TrainError("count: 10}", "count: 0}"),
            "train.cars[0].count: 0 is out of range (expected 1 <= count <= 200)");
  EXPECT_EQ(TrainError("    slack: 25 mm", "    slack: -1 mm"),
            "train.coupler.slack: -0.001 m is out of range (expected 0 m <= slack < 1 m)");
  EXPECT_EQ(TrainError("    stiffness: 20 MN/m", "    stiffnes: 20 MN/m"),
            "train.coupler.stiffnes: unknown key (expected one of: gap, height, slack, stiffness, damping, max_angle, "
            "swing_stop_stiffness, buffers)");
  EXPECT_EQ(TrainError("    kind: welded", "    kind: three-piece\n    frame_model: detailed", 1),
            "vehicle.bogie.frame_model: the detailed frame model runs with a vehicle alone (expected simplified in a train)");
  EXPECT_EQ(TrainError("    - {name: study wagon, count: 10}",
                       "    - {name: study wagon, count: 10}\n    - {count: 1, body: {mass: 0 kg, inertia: {ixx: 1 kg*m^2, "
                       "iyy: 1 kg*m^2, izz: 1 kg*m^2}}}", 1),
            "train.cars[1].body.mass: 0 kg is out of range (expected mass > 0 kg)");
}

}  // namespace
}  // namespace derail
