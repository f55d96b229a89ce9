// Physics of the study's vehicles on straight track (issue 2, "what must
// hold" 1-4): static equilibrium, spring deflections by hand, steady running,
// flange contact under a lateral push.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "derail/wheel_rail.hpp"
#include "derail/world.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

constexpr double g = 9.80665;
constexpr double kgf = g;  // [N]

void run_for(World& w, double seconds) {
  const long n = std::lround(seconds / w.time_step());
  for (long i = 0; i < n; ++i) w.step();
}

// The measured figure beside each assertion, for the test log (closing
// notes and docs quote these).
void report(const std::string& what) { std::cout << "[ measured ] " << what << "\n"; }
std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(3) << v;
  return o.str();
}

double total_vertical_wheel_force(const World& w) {
  double sum = 0;
  for (const WheelsetContact& c : w.wheel_contacts()) sum += c.force.z();
  return sum;
}

// The core's must-holds are held to the fast configuration too (issue 15).
std::vector<Override> configured(std::vector<Override> overrides, bool fast) {
  return fast ? test::fast_configuration(std::move(overrides)) : overrides;
}

// 1. Static equilibrium: weight from the study's tables, not from the model.
void expect_wagon_carries_its_weight(bool fast) {
  World w(test::load("wagon-52kmh-straight.yaml", configured({{"vehicle.speed", "0 m/s"}}, fast)));
  // Body 5.0 t (Table 7) + 2 bogies of 4500 kg (Table 6).
  const double weight = (5000 + 2 * 4500) * g;
  run_for(w, 1.5);
  // Average over the last 0.5 s, wheel by wheel.
  const int wheels = 8;
  std::vector<double> mean(wheels, 0.0);
  const long n = std::lround(0.5 / w.time_step());
  double total = 0;
  for (long i = 0; i < n; ++i) {
    w.step();
    total += total_vertical_wheel_force(w) / double(n);
    for (size_t k = 0; k < w.wheel_contacts().size(); ++k)
      for (int s = 0; s < 2; ++s) mean[2 * k + s] += w.wheel_contacts()[k].wheel[size_t(s)].vertical_force / double(n);
  }
  EXPECT_NEAR(total, weight, 0.005 * weight);
  double worst = 0;
  for (int i = 0; i < wheels; ++i) {
    EXPECT_NEAR(mean[size_t(i)], weight / 8, 0.02 * weight / 8) << "wheel " << i;
    worst = std::max(worst, std::abs(mean[size_t(i)] / (weight / 8) - 1));
  }
  report("wagon: wheel forces sum to " + num(100 * (total / weight - 1)) +
         " % of the weight; worst wheel " + num(100 * worst) + " % off its share");
}
TEST(VehicleStatic, WagonWheelForcesCarryTheWeight) { expect_wagon_carries_its_weight(false); }
TEST(VehicleStatic, WagonWheelForcesCarryTheWeightInTheFastConfiguration) { expect_wagon_carries_its_weight(true); }

// The load path: a payload 2 m ahead of the body's centre reaches the
// bogies by the lever rule between the centre pivots, and each bogie's
// four wheels share its load equally (the pivot is at the bogie's centre).
// The symmetric wagon above cannot tell a misplaced pivot; this can.
TEST(VehicleStatic, OffCentrePayloadFollowsTheLeverRule) {
  World w(test::load("wagon-52kmh-straight.yaml", {{"vehicle.speed", "0 m/s"}}));
  const BodyId body = w.bodies_with_role(BodyRole::CarBody)[0];
  const auto bogies = w.bodies_with_role(BodyRole::BogieFrame);
  ASSERT_EQ(bogies.size(), 2u);
  const double payload = 20e3, ahead = 2.0;  // [N], [m]
  w.set_external_force(body, Vec3(0, 0, -payload), Vec3(ahead, 0, 0));
  run_for(w, 1.5);
  std::vector<double> mean(8, 0.0);
  const long n = std::lround(0.5 / w.time_step());
  for (long i = 0; i < n; ++i) {
    w.step();
    for (size_t k = 0; k < 4; ++k)
      for (int s = 0; s < 2; ++s) mean[2 * k + s] += w.wheel_contacts()[k].wheel[size_t(s)].vertical_force / double(n);
  }
  // By hand, from the pivots' places (the bogies' x) and the tables' masses.
  const double x_body = w.state(body).position.x();
  const double x_front = w.state(bogies[0]).position.x(), x_rear = w.state(bogies[1]).position.x();
  ASSERT_GT(x_front, x_rear);
  const double span = x_front - x_rear;
  const double body_weight = 5000 * g, bogie_weight = 4500 * g;  // Tables 7 and 6
  const double front = body_weight * (x_body - x_rear) / span + payload * (x_body + ahead - x_rear) / span;
  const double rear = body_weight + payload - front;
  double worst = 0;
  for (size_t i = 0; i < 8; ++i) {
    const double expected = ((i < 4 ? front : rear) + bogie_weight) / 4;
    EXPECT_NEAR(mean[i], expected, 0.02 * expected) << "wheel " << i;
    worst = std::max(worst, std::abs(mean[i] / expected - 1));
  }
  report("payload 20 kN 2 m ahead: wheels by hand " + num((front + bogie_weight) / 4e3) + " / " +
         num((rear + bogie_weight) / 4e3) + " kN (front / rear bogie), worst wheel " + num(100 * worst) +
         " % off");
}

TEST(VehicleStatic, LoneBogieWheelForcesCarryItsWeight) {
  World w(test::load("bogie-27kmh-straight.yaml", {{"vehicle.speed", "0 m/s"}}));
  const double weight = 3800 * g;  // Table 1
  run_for(w, 1.0);
  EXPECT_NEAR(total_vertical_wheel_force(w), weight, 0.005 * weight);
  for (const WheelsetContact& c : w.wheel_contacts())
    for (const WheelContact& wc : c.wheel) EXPECT_NEAR(wc.vertical_force, weight / 4, 0.02 * weight / 4);
}

// 2. Each seat's static deflection against Table 8 by hand.
double hand_deflection_mm(double seat_load_kgf) {
  const double k1 = 42.35, k2 = 76.36;  // kgf/mm, outer and inner
  const double engage = 270 - 228;      // mm, free lengths
  if (seat_load_kgf <= k1 * engage) return seat_load_kgf / k1;
  return engage + (seat_load_kgf - k1 * engage) / (k1 + k2);
}

void expect_seat_deflections(double body_mass_kg) {
  World w(test::load("wagon-52kmh-straight.yaml",
                     {{"vehicle.speed", "0 m/s"},
                      {"vehicle.body.mass", std::to_string(body_mass_kg) + " kg"}}));
  run_for(w, 2.0);
  // Half the body and one frame (Table 6: 1961 kg) on four seats per bogie.
  const double seat_kgf = (body_mass_kg / 2 + 1961) / 4;
  const double expected = hand_deflection_mm(seat_kgf) / 1e3;
  double worst = 0;
  for (const SeatState& s : w.seats()) {
    EXPECT_NEAR(s.compression, expected, 0.01 * expected) << s.name;
    worst = std::max(worst, std::abs(s.compression / expected - 1));
  }
  report("body " + std::to_string(std::lround(body_mass_kg)) + " kg: seat deflection by hand " +
         num(expected * 1e3) + " mm, worst seat " + num(100 * worst) + " % off");
}

TEST(VehicleStatic, PrimaryDeflectionOuterCoilOnly) { expect_seat_deflections(5000); }
TEST(VehicleStatic, PrimaryDeflectionBothCoilsLoadedWagon) {
  // A 30 t body loads the seats past 42 mm, where the inner coil works too.
  const double seat_kgf = (30000.0 / 2 + 1961) / 4;
  ASSERT_GT(hand_deflection_mm(seat_kgf), 42.0);
  expect_seat_deflections(30000);
}

// 3. Steady running on straight track. The wheelsets start 1 mm off the
// centre line: a stable vehicle must not drift and the kinematic
// oscillation must die out (no hunting at this speed).
void expect_steady_running(const std::string& file, double duration, bool fast = false) {
  const Scenario sc = test::load(file, configured({{"simulation.duration", std::to_string(duration) + " s"},
                                                   {"vehicle.initial_lateral_offset", "1 mm"}},
                                                  fast));
  World w(sc);
  const auto ws = w.bodies_with_role(BodyRole::Wheelset);
  const double settle = 1.0;
  std::vector<double> zmin(ws.size(), 1e9), zmax(ws.size(), -1e9), ymax(ws.size(), 0),
      ylast(ws.size(), 0);
  while (w.time() < duration - 1e-9) {
    w.step();
    for (size_t k = 0; k < ws.size(); ++k) {
      const Vec3 p = w.state(ws[k]).position;
      ymax[k] = std::max(ymax[k], std::abs(p.y()));
      if (w.time() < settle) continue;
      zmin[k] = std::min(zmin[k], p.z());
      zmax[k] = std::max(zmax[k], p.z());
      if (w.time() > duration - 1.0) ylast[k] = std::max(ylast[k], std::abs(p.y()));
    }
  }
  for (size_t k = 0; k < ws.size(); ++k) {
    report(file + ": wheelset " + std::to_string(k + 1) + " vertical p-p " +
           num((zmax[k] - zmin[k]) * 1e3) + " mm, max |y| " + num(ymax[k] * 1e3) +
           " mm, last second " + num(ylast[k] * 1e3) + " mm");
    SCOPED_TRACE("wheelset " + std::to_string(k + 1));
    EXPECT_LT(zmax[k] - zmin[k], 0.06e-3) << "vertical peak-to-peak (study's fine-mesh criterion)";
    EXPECT_LT(ymax[k], 2e-3) << "lateral drift";
    EXPECT_LT(ylast[k], 0.1e-3) << "lateral oscillation has not decayed";
  }
  // No rolling resistance is modelled (no bearing friction, no air drag):
  // the only loss is creep dissipation, negligible on straight track.
  double mv = 0, m = 0;
  for (size_t i = 0; i < w.bodies().size(); ++i) {
    mv += w.bodies()[i].mass * w.state({int(i)}).velocity.x();
    m += w.bodies()[i].mass;
  }
  report(file + ": mean speed after " + num(duration) + " s is " +
         num(100 * (mv / m / sc.vehicle.speed - 1)) + " % off the start's");
  EXPECT_NEAR(mv / m, sc.vehicle.speed, 1e-4 * sc.vehicle.speed);
}

TEST(VehicleRunning, WagonAt52kmhRunsStraightAndSmooth) {
  expect_steady_running("wagon-52kmh-straight.yaml", 5.0);
}
TEST(VehicleRunning, WagonAt52kmhRunsStraightAndSmoothInTheFastConfiguration) {
  expect_steady_running("wagon-52kmh-straight.yaml", 5.0, true);
}
TEST(VehicleRunning, BogieAt27kmhRunsStraightAndSmooth) {
  expect_steady_running("bogie-27kmh-straight.yaml", 5.0);
}

// 4. A lateral push meets the flange. The flangeway clearance is the
// contact element's own geometry (S1002 on 60E1 1:40 at the scenario gauge).
double flangeway_clearance(const Scenario& sc) {
  const WheelRailContact c(read_wheel_profile(sc.vehicle.wheelset.profile.path),
                           read_rail_profile(sc.track.rail.profile.path), sc.track,
                           sc.vehicle.wheelset, sc.contact);
  return c.flangeway_clearance();
}

// Flange contact: the dominant patch has moved from the tread (a few
// degrees) up the flange (S1002's flange flank is ~70 degrees).
bool on_flange(const WheelContact& w) { return w.in_contact && w.contact_angle > 0.6; }

void expect_flange_met(bool fast) {
  const Scenario sc = test::load("bogie-27kmh-straight.yaml", configured({{"vehicle.initial_lateral_velocity", "0.8 m/s"}}, fast));
  const double clearance = flangeway_clearance(sc);
  World w(sc);
  const BodyId ws = w.bodies_with_role(BodyRole::Wheelset)[0];
  double before = 0, after = 0, ratio_before = 0, y_contact = -1;
  while (w.time() < 0.1) {
    w.step();
    const WheelContact& left = w.wheel_contacts()[0].wheel[0];  // the +y wheel leads
    const double lateral = std::abs(left.lateral_force);
    if (y_contact < 0 && on_flange(left)) y_contact = w.state(ws).position.y();
    if (y_contact < 0) {
      before = std::max(before, lateral);
      // On the tread proper (below the flange root's steeper slope).
      if (left.normal_force > 1e3 && left.contact_angle < 0.15)
        ratio_before = std::max(ratio_before, lateral / left.normal_force);
    } else {
      after = std::max(after, lateral);
    }
  }
  ASSERT_GT(y_contact, 0) << "the flange was never reached";
  EXPECT_NEAR(y_contact, clearance, 0.5e-3);
  // On the tread the lateral force is creep, bounded by friction (mu = 0.3)
  // plus the small lateral share of the normal force on the coned tread.
  EXPECT_LT(ratio_before, 0.3 + 0.15);
  report("flange reached at y = " + num(y_contact * 1e3) + " mm (clearance " +
         num(clearance * 1e3) + " mm); lateral force " + num(before / 1e3) +
         " kN before, " + num(after / 1e3) + " kN on the flange");
  // On the flange it is an order of magnitude larger.
  EXPECT_GT(after, 5 * before);
}
TEST(VehicleFlange, LateralImpactMeetsTheFlange) { expect_flange_met(false); }
TEST(VehicleFlange, LateralImpactMeetsTheFlangeInTheFastConfiguration) { expect_flange_met(true); }

TEST(VehicleFlange, QuasiStaticPushRisesSteeplyPastTheClearance) {
  const Scenario sc = test::load("wagon-52kmh-straight.yaml");
  const double clearance = flangeway_clearance(sc);
  World w(sc);
  const BodyId ws = w.bodies_with_role(BodyRole::Wheelset)[0];
  // Ramp a lateral load on the leading wheelset slowly (10 kN/s) to 25 kN,
  // below flange climb (L/V stays near 1 on the ~17 kN wheel, Nadal ~1.3).
  const double f_max = 25e3;
  double f_engage = -1, y_engage = 0;
  while (w.time() < 3.0) {
    const double f = std::min(10e3 * w.time(), f_max);
    w.set_external_force(ws, Vec3(0, f, 0));
    w.step();
    if (f_engage < 0 && on_flange(w.wheel_contacts()[0].wheel[0]))
      f_engage = f, y_engage = w.state(ws).position.y();
  }
  ASSERT_GT(f_engage, 0) << "the flange was never reached";
  const double y_end = w.state(ws).position.y();
  // Up to the flange the wheelset gave way (creep, flange root) ...
  EXPECT_NEAR(y_engage, clearance, 0.5e-3);
  ASSERT_LT(f_engage, f_max - 5e3);
  const double soft = f_engage / y_engage;
  // ... past it, the rest of the load hardly moved it.
  const double stiff = (f_max - f_engage) / std::max(y_end - y_engage, 1e-9);
  report("quasi-static push: flange at " + num(f_engage / 1e3) + " kN, y = " +
         num(y_engage * 1e3) + " mm; lateral stiffness " + num(soft / 1e6) +
         " MN/m before, " + num(stiff / 1e6) + " MN/m after");
  EXPECT_GT(stiff, 10 * soft) << "soft " << soft << " N/m, stiff " << stiff << " N/m";
}

}  // namespace
}  // namespace derail
