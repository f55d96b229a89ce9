// Containment (issue 3): the wagon derailed by the device at 52 km/h, with no
// DCP and with each DCP type (scenarios/wagon-52kmh-{nodcp,dcp1,dcp2,dcp3}).
// What a DCP must do: keep the derailed wagon closer to the track than no
// DCP does, carry a load that does not depend on the time step, and never
// pump energy into the vehicle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "derail/record.hpp"
#include "derail/run.hpp"
#include "derail/world.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

struct Outcome {
  double max_wheelset_y = 0;   // [m] largest |y| of any wheelset
  double max_body_y = 0;       // [m] largest |y| of the body's front, centre or rear
  double peak_cell_force = 0;  // [N] over every load cell
  double wheel_lift = 0;       // [m] largest height of a wheel over its rail
  int dcp_contacts = 0;
};

// Runs a wagon scenario for `duration` through run_scenario's recorder
// (what summary.json reports).
Outcome run_wagon(const std::string& file, const std::string& duration, const std::string& dt = "0.5 ms") {
  const Scenario sc = test::load(file, {{"simulation.duration", duration}, {"simulation.time_step", dt}});
  test::TempDir tmp;
  RunOptions o;
  o.out_dir = (tmp.path() / "run").string();
  const RunResult r = run_scenario(sc, o);
  EXPECT_EQ(r.status, "completed") << file << ": " << r.message;
  Outcome out;
  for (const Deviation& d : r.maxima.lateral_deviation) {
    if (d.point.rfind("wheelset_", 0) == 0) out.max_wheelset_y = std::max(out.max_wheelset_y, d.peak.value);
    if (d.point.rfind("body.", 0) == 0) out.max_body_y = std::max(out.max_body_y, d.peak.value);
  }
  for (const LoadCell& c : r.load_cells) out.peak_cell_force = std::max(out.peak_cell_force, c.peak);
  for (const Event& e : r.events) out.dcp_contacts += e.type == "dcp_contact";
  out.wheel_lift = r.maxima.wheel_lift.value;
  return out;
}

TEST(Containment, EachDcpTypeKeepsTheDerailedWagonCloserToTheTrack) {
  const Outcome none = run_wagon("wagon-52kmh-nodcp.yaml", "1.5 s");
  // Without a DCP the wheelsets end up beyond the rails: the right wheel of
  // a wheelset displaced 0.815 - 0.7175 = 0.1 m has left its rail.
  EXPECT_GT(none.max_wheelset_y, 0.5);
  EXPECT_EQ(none.dcp_contacts, 0);
  // On its way off, a wheel rolls up over its rail higher than its 28 mm
  // flange (summary.json wheel_lift); running on the rails, none lifts.
  EXPECT_GT(none.wheel_lift, 0.028);
  EXPECT_EQ(run_wagon("wagon-52kmh-straight.yaml", "1 s").wheel_lift, 0.0);
  // With one, every wheelset stays at less than half that. The wheel-
  // guiding walls (types 1, 2) hold the wheelsets where their geometry says
  // (scenario comments): the wall's face minus the guided part's reach,
  // plus 0.1 m for the roll and yaw of a derailed wheelset. The type 3 wall
  // holds the front bogie's axles at 0.1 m, but a rear axle end rides up
  // onto it (docs/derailment.md), so it has no such bound.
  const std::map<std::string, double> travel = {
      {"wagon-52kmh-dcp1.yaml", 0.68 - 0.40},   // flange back 0.68 m, wall face 0.40 m
      {"wagon-52kmh-dcp2.yaml", 1.15 - 0.815},  // outer face 0.815 m, wall face 1.15 m
      {"wagon-52kmh-dcp3.yaml", 1.0}};
  for (const auto& [file, free_travel] : travel) {
    SCOPED_TRACE(file);
    const Outcome dcp = run_wagon(file, "1.5 s");
    EXPECT_LT(dcp.max_wheelset_y, 0.5 * none.max_wheelset_y);
    EXPECT_LT(dcp.max_wheelset_y, free_travel + 0.1);
    EXPECT_LT(dcp.max_body_y, none.max_body_y);
    EXPECT_GT(dcp.dcp_contacts, 0);
    EXPECT_GT(dcp.peak_cell_force, 0.0);
  }
}

TEST(Containment, DcpPeakForceDoesNotDependOnTheTimeStep) {
  // Compliant concrete contact: the load cells' peak force (1 ms mean) over
  // the first impacts changes by less than 15 % when the time step is
  // halved from 0.25 ms, the step docs/derailment.md recommends for design
  // loads. (From the default 0.5 ms the type 1 peak rises by 16 %: Bullet's
  // implicit contact spring loses amplitude at 500 kN/mm and 0.5 ms.)
  for (const char* file : {"wagon-52kmh-dcp1.yaml", "wagon-52kmh-dcp2.yaml", "wagon-52kmh-dcp3.yaml"}) {
    SCOPED_TRACE(file);
    const double coarse = run_wagon(file, "0.8 s", "0.25 ms").peak_cell_force;
    const double fine = run_wagon(file, "0.8 s", "0.125 ms").peak_cell_force;
    ASSERT_GT(coarse, 0.0);
    EXPECT_LT(std::abs(fine - coarse) / coarse, 0.15) << coarse << " N at 0.25 ms, " << fine << " N at 0.125 ms";
  }
}

TEST(Containment, EnergyNeverRisesWhileTheDcpGuidesTheWagon) {
  // Wheels, axles and frames against the wall and the slab, sleepers
  // breaking: no 1 ms sample gains more than 1 % of the mechanical energy.
  for (const char* file : {"wagon-52kmh-dcp1.yaml", "wagon-52kmh-dcp2.yaml", "wagon-52kmh-dcp3.yaml"}) {
    SCOPED_TRACE(file);
    World w(test::load(file));
    const test::EnergyRise rise = test::worst_energy_rise(w, 2.5);
    EXPECT_LT(rise.worst, 0.01) << "at t = " << rise.time << " s";
  }
}

}  // namespace
}  // namespace derail

namespace derail {
namespace {

// summary.json's wheel_lift is a wheel's height over its rail while it is
// on it (docs/outputs.md): in the Type 3 derailment, where a derailed
// wheel passing over a rail head had been measured (202 mm), the wheel and
// time it reports have no wheel_off_rail event that a wheel_on_rail has not
// undone.
TEST(Containment, WheelLiftIsMeasuredOnTheRailOnly) {
  const Scenario sc = test::load("wagon-52kmh-dcp3.yaml", {{"simulation.duration", "1.5 s"}});
  test::TempDir tmp;
  RunOptions o;
  o.out_dir = (tmp.path() / "run").string();
  const RunResult r = run_scenario(sc, o);
  ASSERT_EQ(r.status, "completed") << r.message;
  const Peak& lift = r.maxima.wheel_lift;
  EXPECT_GT(lift.value, 0.028);
  bool on = true;
  for (const Event& e : r.events) {
    if (e.time > lift.time || e.subject != lift.where) continue;
    if (e.type == "wheel_off_rail") on = false;
    if (e.type == "wheel_on_rail") on = true;
  }
  EXPECT_TRUE(on) << lift.where << " at " << lift.time << " s";
}

}  // namespace
}  // namespace derail
