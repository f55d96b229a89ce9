// Secondary suspension and running stability (issue 16): each element's
// force law against its formula, the trainset's statics with air springs,
// its decay at 300 km/h, the ramp-down's critical speed against the yaw
// damping, and bad secondary input.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "derail/stability.hpp"
#include "derail/suspension.hpp"
#include "derail/vehicle_layout.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

constexpr const char* kHst = "ktx-like-300kmh-straight.yaml";

DamperSpec yaw_damper() {
  DamperSpec d;
  d.damping = 400e3;
  d.series_stiffness = 8e6;
  d.blow_off_force = 12e3;
  d.blow_off_damping = 20e3;
  return d;
}

// The valve's characteristic: c v up to the blow-off force, then c_b beyond,
// odd in v.
TEST(SeriesDamper, ValveIsBilinearWithBlowOff) {
  const DamperSpec spec = yaw_damper();
  const SeriesDamper d(spec);
  const double v_blow = spec.blow_off_force / spec.damping;  // 0.03 m/s
  EXPECT_DOUBLE_EQ(d.valve_force(0.01), 4e3);
  EXPECT_DOUBLE_EQ(d.valve_force(v_blow), 12e3);
  EXPECT_NEAR(d.valve_force(0.1), 12e3 + 20e3 * (0.1 - v_blow), 1e-9);
  EXPECT_DOUBLE_EQ(d.valve_force(-0.1), -d.valve_force(0.1));
  DamperSpec plain;
  plain.damping = 30e3;
  EXPECT_DOUBLE_EQ(SeriesDamper(plain).valve_force(2.0), 60e3);  // no blow-off: linear at any speed
}

// Rigid bushes: the force is the valve's at the elongation rate, and the
// stroke follows the elongation.
TEST(SeriesDamper, RigidBushesGiveTheValveForce) {
  DamperSpec spec = yaw_damper();
  spec.series_stiffness = 0;
  const SeriesDamper d(spec);
  const SeriesDamper::Step s = d.step(0.004, 0.05, 0.0, 5e-4);
  EXPECT_DOUBLE_EQ(s.force, d.valve_force(0.05));
  EXPECT_DOUBLE_EQ(s.stroke, 0.004);
  EXPECT_EQ(d.energy(0.004, s.stroke), 0.0);
}

// A Maxwell element held at a fixed elongation relaxes: each backward-Euler
// step multiplies the force by c / (c + k dt) exactly, which tends to
// exp(-k t / c) as dt shrinks. Below blow-off (small elongation).
TEST(SeriesDamper, HeldElongationRelaxesWithTheBushTimeConstant) {
  DamperSpec spec = yaw_damper();
  spec.blow_off_force = 0;  // linear valve
  const SeriesDamper d(spec);
  const double e = 1e-3, dt = 1e-5, c = spec.damping, k = spec.series_stiffness;
  double stroke = 0, force = 0;
  const int n = 5000;  // 50 ms = one time constant c / k
  for (int i = 0; i < n; ++i) {
    const SeriesDamper::Step s = d.step(e, 0.0, stroke, dt);
    stroke = s.stroke;
    force = s.force;
  }
  EXPECT_NEAR(force, k * e * std::pow(c / (c + k * dt), n), 1e-9 * k * e);
  EXPECT_NEAR(force, k * e * std::exp(-k * n * dt / c), 0.001 * k * e);
  EXPECT_NEAR(d.energy(e, stroke), force * force / (2 * k), 1e-12);
}

// Driven at a constant elongation rate, the element settles to the valve's
// force at that rate, below and above blow-off, and the bushes then carry
// it: elongation - stroke = F / k.
TEST(SeriesDamper, SteadyRateGivesTheValveForce) {
  const DamperSpec spec = yaw_damper();
  const SeriesDamper d(spec);
  for (const double v : {0.01, 0.2, -0.2}) {
    double e = 0, stroke = 0, force = 0;
    const double dt = 1e-4;
    for (int i = 0; i < 20000; ++i) {  // 2 s, 40 time constants
      e += v * dt;
      const SeriesDamper::Step s = d.step(e, v, stroke, dt);
      stroke = s.stroke;
      force = s.force;
    }
    EXPECT_NEAR(force, d.valve_force(v), 1e-6 * std::abs(d.valve_force(v))) << v;
    EXPECT_NEAR(e - stroke, force / spec.series_stiffness, 1e-12) << v;
  }
}

// The air spring: linear in each axis about its static compression, the
// emergency spring beyond its travel, and no tension.
TEST(AirSpring, ForceLawByHand) {
  AirSpringSpec a;
  a.vertical_stiffness = 0.6e6;
  a.lateral_stiffness = 0.15e6;
  a.longitudinal_stiffness = 0.2e6;
  a.vertical_damping = 20e3;
  a.lateral_damping = 5e3;
  a.longitudinal_damping = 1e3;
  a.vertical_travel = 0.06;
  a.stop_stiffness = 5e6;
  const double c0 = 0.2;  // 120 kN at rest
  const Vec3 rest = air_spring_force(a, c0, Vec3::Zero(), Vec3::Zero());
  EXPECT_DOUBLE_EQ(rest.z(), 120e3);
  EXPECT_EQ(rest.x(), 0.0);
  EXPECT_EQ(rest.y(), 0.0);
  // Body 10 mm down, 5 mm left and 3 mm ahead, moving down at 0.1 m/s.
  const Vec3 f = air_spring_force(a, c0, {0.003, 0.005, -0.010}, {0.02, 0.01, -0.1});
  EXPECT_NEAR(f.z(), 0.6e6 * 0.21 + 20e3 * 0.1, 1e-6);
  EXPECT_NEAR(f.y(), -0.15e6 * 0.005 - 5e3 * 0.01, 1e-9);
  EXPECT_NEAR(f.x(), -0.2e6 * 0.003 - 1e3 * 0.02, 1e-9);
  // 70 mm down: 10 mm onto the emergency spring.
  EXPECT_NEAR(air_spring_force(a, c0, {0, 0, -0.070}, Vec3::Zero()).z(), 0.6e6 * 0.27 + 5e6 * 0.010, 1e-6);
  // Lifted beyond its free height: it does not pull.
  EXPECT_EQ(air_spring_force(a, c0, {0, 0, 0.25}, Vec3::Zero()).z(), 0.0);
  // The energy is the force's integral: a central difference of it.
  const double h = 1e-7;
  const Vec3 d(0.003, 0.005, -0.07);
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 up = d, down = d;
    up[axis] += h;
    down[axis] -= h;
    const double slope = (air_spring_energy(a, c0, up) - air_spring_energy(a, c0, down)) / (2 * h);
    EXPECT_NEAR(-slope, air_spring_force(a, c0, d, Vec3::Zero())[axis], 1e-3) << axis;
  }
}

// The trainset with air springs at rest: every wheel load carries the
// weight, each bogie its share, and each air spring is compressed by its
// share of the bodies over its stiffness (a Jacobs bogie's springs carry
// half of each of its two bodies).
TEST(Secondary, TrainsetStandsOnItsAirSprings) {
  const Scenario s = test::load(kHst, {parse_override("vehicle.speed=0.001 m/s"),
                                       parse_override("vehicle.initial_lateral_offset=0 m")});
  World w(s);
  for (int i = 0; i < 2000; ++i) w.step();  // 1 s
  test::expect_wheels_carry_the_weight(s, w);
  const double g = s.simulation.gravity;

  // By hand: the power car's 53 t on two bogies, two springs each; a Jacobs
  // bogie carries 2 x 24 t / 2; an end bogie 24 t / 2.
  const double power = 53e3 / 2 / 2 * g / 0.9e6, end = 24e3 / 2 / 2 * g / 0.6e6, jacobs = 24e3 / 2 * g / 0.6e6;
  const std::map<std::string, double> hand = {{"car_1.bogie_1", power}, {"car_1.bogie_2", power},
                                              {"car_2.bogie_1", end},   {"car_2.bogie_2", jacobs},
                                              {"car_3.bogie_2", jacobs}, {"car_4.bogie_2", jacobs},
                                              {"car_5.bogie_2", end}};
  ASSERT_EQ(w.secondaries().size(), hand.size());
  for (const SecondaryState& st : w.secondaries())
    for (int side = 0; side < 2; ++side)
      EXPECT_NEAR(st.air_spring_compression[size_t(side)], hand.at(st.name), 0.01 * hand.at(st.name))
          << st.name << " side " << side;
}

// Must-hold 1: at 300 km/h, every wheelset started 3 mm off centre, the
// hunting decays: in the last third of 3 s every |y| < 0.5 mm. And the
// secondary suspension adds no energy (1 % per 1 ms sample at most).
TEST(Secondary, TrainsetAt300KmhDecaysFrom3mm) {
  const Scenario s = test::load(kHst);
  World w(s);
  const auto wheelsets = w.bodies_with_role(BodyRole::Wheelset);
  std::vector<double> largest(wheelsets.size(), 0.0);
  const long steps = std::lround(s.simulation.duration / s.simulation.time_step);
  double e_prev = w.mechanical_energy(), worst_rise = 0;
  for (long i = 1; i <= steps; ++i) {
    w.step();
    if (i % 2 == 0) {
      const double e = w.mechanical_energy();
      worst_rise = std::max(worst_rise, (e - e_prev) / std::abs(e_prev));
      e_prev = e;
    }
    if (w.time() < 2.0) continue;
    for (size_t k = 0; k < wheelsets.size(); ++k)
      largest[k] = std::max(largest[k], std::abs(w.state(wheelsets[k]).position.y()));
  }
  for (size_t k = 0; k < wheelsets.size(); ++k)
    EXPECT_LT(largest[k], 0.5e-3) << w.bodies()[size_t(wheelsets[k].index)].name;
  EXPECT_LT(worst_rise, 0.01);
}

// The running stability of scenario `s`, run to its end.
RunningStability run_stability(const Scenario& s) {
  World w(s);
  StabilityRecorder rec(s, w);
  rec.observe(w);  // t = 0, as a run samples it
  const long steps = std::lround(s.simulation.duration / s.simulation.time_step);
  for (long i = 0; i < steps; ++i) {
    w.step();
    rec.observe(w);
  }
  return rec.result();
}

// Must-hold 1: at 330 km/h (1.1 x the line speed) the rms of every
// wheelset's Sigma Y over 2 m windows stays within EN 14363's limit,
// (10 kN + 2 Q0 / 3) / 2, through the release of the 3 mm offsets.
TEST(Stability, SumYWithinItsLimitAt330Kmh) {
  const Scenario s = test::load(kHst, {parse_override("vehicle.speed=330 km/h"), parse_override("expect=null")});
  const RunningStability r = run_stability(s);
  ASSERT_TRUE(r.sum_y_rms_short.valid);
  // Each wheelset's own limit, from its axle load by hand: a power car's
  // ((53 t / 2 + 3.7 t) / 2 + 1.9 t) g = 166.7 kN, a Jacobs bogie's
  // ((24 t + 3 t) / 2 + 1.9 t) g, an end trailer bogie's ((12 t + 3 t) / 2 + 1.9 t) g.
  const double g = s.simulation.gravity;
  std::map<std::string, double> axle_load;
  for (const BogieLayout& b : layout_vehicle(s).bogies)
    for (const std::string& w : b.wheelsets)
      axle_load[w] = (b.name.starts_with("car_1.") ? (53e3 / 2 + 3.7e3) / 2 + 1.9e3
                      : b.carried_mass > 20e3     ? (24e3 + 3e3) / 2 + 1.9e3
                                                  : (12e3 + 3e3) / 2 + 1.9e3) * g;
  ASSERT_EQ(axle_load.size(), 14u);
  EXPECT_NEAR(r.sum_y_rms_short.limit, (10e3 + axle_load.at(r.sum_y_rms_short.subject) / 3) / 2, 1e-6);
  EXPECT_GT(r.sum_y_rms_short.value, 0.0);
  EXPECT_LT(r.sum_y_rms_short.ratio(), 1.0) << r.sum_y_rms_short.subject;
  ASSERT_TRUE(r.sum_y_rms_long.valid);  // 3 s at 92 m/s: 275 m
  EXPECT_LT(r.sum_y_rms_long.ratio(), r.sum_y_rms_short.ratio());
  EXPECT_LT(r.frame_acceleration_rms.ratio(), 1.0) << r.frame_acceleration_rms.subject;
  EXPECT_LT(r.frame_acceleration_peak.ratio(), 1.0) << r.frame_acceleration_peak.subject;
  // A frame's limits from its bogie's mass: 3.7 t + 2 x 1.9 t = 7.5 t on
  // the power car, 3 t + 3.8 t on a trailer.
  const double bogie_t = r.frame_acceleration_peak.subject.starts_with("car_1.") ? 7.5 : 6.8;
  EXPECT_NEAR(r.frame_acceleration_peak.limit, 12 - bogie_t / 5, 1e-12);
  EXPECT_NEAR(r.frame_acceleration_rms.limit * 2, 12 - (r.frame_acceleration_rms.subject.starts_with("car_1.") ? 7.5 : 6.8) / 5, 1e-12);
}

// Must-hold 4: the trainset derailed at 300 km/h onto each DCP type runs
// through with every state finite and no mechanical energy gained above
// 1 % in any 1 ms sample.
TEST(Secondary, DerailmentsAt300KmhStayBounded) {
  for (const char* file : {"ktx-like-300kmh-dcp1.yaml", "ktx-like-300kmh-dcp2.yaml", "ktx-like-300kmh-dcp3.yaml"}) {
    const Scenario s = test::load(file);
    World w(s);
    SCOPED_TRACE(file);
    test::expect_bounded_derailment(w, s.simulation.duration);
    ASSERT_FALSE(w.events().empty());
    EXPECT_EQ(w.events().front().type, "derailment");  // the first event
  }
}

// The ramp-down of one trailer (the trainset's default car alone): its
// critical speed.
RunningStability ramp_down(double yaw_damping) {
  const std::vector<Override> car = {parse_override("train=null"), parse_override("expect=null"),
                                     parse_override("vehicle.body.secondary.yaw_dampers.damping=" +
                                                    std::to_string(yaw_damping) + " N*s/m")};
  const Scenario base = test::load(kHst, car);
  RampDown ramp;
  ramp.from = 500 / 3.6;
  ramp.to = 200 / 3.6;
  ramp.deceleration = 4;
  std::vector<Override> o = car;
  for (const Override& x : ramp_down_overrides(base, ramp)) o.push_back(x);
  return run_stability(test::load(kHst, o));
}

// Must-hold 2: the critical speed rises with the yaw damping, over three
// values; each ramp finds it within its range.
TEST(Stability, CriticalSpeedRisesWithYawDamping) {
  double previous = 0;
  for (const double c : {100e3, 200e3, 400e3}) {
    const RunningStability r = ramp_down(c);
    ASSERT_EQ(r.ramp, "found") << c;
    EXPECT_GT(r.critical_speed, previous + 10 / 3.6) << c;  // at least 10 km/h higher
    previous = r.critical_speed;
  }
}

TEST(Stability, RampDownOverridesRefuseABadRamp) {
  const Scenario base = test::load(kHst);
  RampDown up;
  up.from = 50;
  up.to = 60;
  EXPECT_THROW(ramp_down_overrides(base, up), std::invalid_argument);
  RampDown brief;
  brief.from = 80;
  brief.to = 50;
  brief.hold = 1;
  EXPECT_THROW(ramp_down_overrides(base, brief), std::invalid_argument);
}

// Bad secondary input: an error at the key, with its line and column.
std::string error_of(const std::vector<Override>& o) {
  try {
    test::load(kHst, o);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Secondary, BadInputIsRefusedAtItsKey) {
  EXPECT_NE(error_of({parse_override("vehicle.body.secondary.air_springs.vertical_stiffness=0 N/m")})
                .find("vehicle.body.secondary.air_springs.vertical_stiffness: 0 N/m is out of range"),
            std::string::npos);
  EXPECT_NE(error_of({parse_override("vehicle.body.secondary.air_springs.height=0.5 m")})
                .find("air_springs.height: 0.5 m is out of range (expected height >= the top of the bogie frame, vehicle.bogie.frame.cg_height + height / 2 = 0.8 m)"),
            std::string::npos);
  EXPECT_NE(error_of({parse_override("vehicle.body.secondary.yaw_dampers.blow_off_damping=900 kN*s/m")})
                .find("blow_off_damping <= damping"),
            std::string::npos);
  EXPECT_NE(error_of({parse_override("vehicle.body.link={pivot_height: 0.9 m}")}).find("expected link or secondary"),
            std::string::npos);
  EXPECT_NE(error_of({parse_override("train.cars[2].body={mass: 24 t, inertia: {ixx: 35e3 kg*m^2, iyy: 717e3 kg*m^2, izz: 716e3 kg*m^2}, bogie_centres: 18.7 m, length: 18.7 m}")})
                .find("train.cars[2].articulated: shares a Jacobs bogie with a car with a secondary suspension"),
            std::string::npos);
  EXPECT_NE(error_of({parse_override("vehicle.speed=10 km/h"), parse_override("vehicle.deceleration=5 m/s^2")})
                .find("within simulation.duration"),
            std::string::npos);
}

}  // namespace
}  // namespace derail
