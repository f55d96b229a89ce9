// The time-step check (derail step-check): how the runs of one scenario at
// successive steps are compared, on runs made up to show each verdict, and
// on a real scenario at two steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "derail/step_check.hpp"
#include "test_support.hpp"

namespace {

using derail::RunResult;
using derail::StepCheck;
using derail::StepFigure;

RunResult made_up(bool contained, double off_time, double design_load, double peak_g) {
  RunResult r;
  r.status = "completed";
  if (!contained) r.maxima.breaches.push_back("dcp_1: wheelset_1 crossed it");
  if (off_time >= 0) r.events.push_back({off_time, "derailment", "wheelset_1.left", "first wheel off its rail", 0});
  derail::LoadCell c;
  c.wall = "dcp_1";
  c.peak = design_load;
  r.load_cells.push_back(c);
  derail::InstrumentMetric m;
  m.instrument = "body";
  m.kind = "peak_acceleration";
  m.filter = "butterworth-40Hz";
  m.axis = "y";
  m.value = peak_g;
  m.unit = "g";
  r.instrument_metrics.push_back(m);
  return r;
}

const StepFigure& figure(const StepCheck& c, const std::string& name) {
  for (const StepFigure& f : c.figures)
    if (f.name == name) return f;
  throw std::runtime_error("no figure " + name);
}

TEST(StepCheck, HalvesTheStep) {
  EXPECT_EQ(derail::halved_steps(5e-4, 2), (std::vector<double>{5e-4, 2.5e-4, 1.25e-4}));
}

TEST(StepCheck, AnOutcomeThatFlipsIsNotConverged) {
  const std::vector<double> steps = derail::halved_steps(5e-4, 2);
  // Contained at the two smaller steps only; a wheel off at the largest only.
  const StepCheck c = derail::compare_steps(
      steps, {made_up(false, 3.3, 300e3, 90), made_up(true, -1, 70e3, 1.3), made_up(true, -1, 72e3, 1.31)});
  EXPECT_FALSE(c.outcomes_agree());
  EXPECT_EQ(figure(c, "contained").verdict, "differs");
  EXPECT_EQ(figure(c, "derailed").verdict, "differs");
  EXPECT_EQ(figure(c, "dcp_struck").verdict, "same");
  EXPECT_TRUE(figure(c, "contained").answer);
  EXPECT_FALSE(figure(c, "sleeper_broken").answer);
  // A figure some runs lack differs; one with a value at every step is
  // judged by its changes: 70 -> 72 kN is +2.9 %, within 5 %, but the first
  // halving's -77 % is not.
  EXPECT_EQ(figure(c, "first_wheel_off").verdict, "differs");
  EXPECT_TRUE(std::isnan(figure(c, "first_wheel_off").values[1]));
  const StepFigure& load = figure(c, "dcp_design_load");
  ASSERT_EQ(load.changes.size(), 2u);
  EXPECT_NEAR(load.changes[0], -230.0 / 300.0, 1e-12);
  EXPECT_NEAR(load.changes[1], 2.0 / 70.0, 1e-12);
  EXPECT_EQ(load.verdict, "moves");
  EXPECT_EQ(figure(c, "body.butterworth-40Hz.y").unit, "g");
  // 1.3 -> 1.31 g is +0.8 %; 90 -> 1.3 g is -98.6 %.
  EXPECT_NEAR(figure(c, "body.butterworth-40Hz.y").changes[1], 0.01 / 1.3, 1e-12);
}

TEST(StepCheck, ANegligibleFigureDoesNotMove) {
  // 0.0001 g doubling, against the 0.1 g below which a peak is negligible.
  const StepCheck c = derail::compare_steps(derail::halved_steps(5e-4, 1),
                                            {made_up(true, -1, 0, 1e-4), made_up(true, -1, 0, 2e-4)});
  const StepFigure& peak = figure(c, "body.butterworth-40Hz.y");
  EXPECT_NEAR(peak.changes[0], 1e-4 / 0.1, 1e-12);
  EXPECT_EQ(peak.verdict, "converged");
  EXPECT_EQ(figure(c, "dcp_design_load").changes[0], 0.0);
}

TEST(StepCheck, FiguresWithinTheBoundsAreConverged) {
  const std::vector<double> steps = derail::halved_steps(5e-4, 2);
  // +9 % at the first halving (bound 10 %), +4 % at the second (bound 5 %).
  const StepCheck c = derail::compare_steps(
      steps, {made_up(true, 0.24, 100e3, 5.0), made_up(true, 0.24, 109e3, 5.0), made_up(true, 0.24, 109e3 * 1.04, 5.0)});
  EXPECT_TRUE(c.outcomes_agree());
  EXPECT_EQ(figure(c, "dcp_design_load").verdict, "converged");
  EXPECT_EQ(figure(c, "first_wheel_off").verdict, "converged");
  // ... and +6 % at the second is not.
  const StepCheck d = derail::compare_steps(
      steps, {made_up(true, 0.24, 100e3, 5.0), made_up(true, 0.24, 109e3, 5.0), made_up(true, 0.24, 109e3 * 1.06, 5.0)});
  EXPECT_EQ(figure(d, "dcp_design_load").verdict, "moves");
  // A sleeper broken at one step only: the answer agrees, the thresholds not.
  std::vector<RunResult> broken = {made_up(true, 0.24, 100e3, 5.0), made_up(true, 0.24, 100e3, 5.0)};
  broken[1].sleepers_broken = 1;
  const StepCheck b = derail::compare_steps(derail::halved_steps(5e-4, 1), broken);
  EXPECT_TRUE(b.outcomes_agree());
  EXPECT_FALSE(b.thresholds_agree());
  EXPECT_EQ(figure(b, "sleeper_broken").verdict, "differs");
  // An unstable run is no agreement, whatever its figures.
  std::vector<RunResult> runs = {made_up(true, 0.24, 100e3, 5.0), made_up(true, 0.24, 100e3, 5.0)};
  runs[1].status = "unstable";
  EXPECT_FALSE(derail::compare_steps(derail::halved_steps(5e-4, 1), runs).outcomes_agree());
}

TEST(StepCheck, CsvHasAColumnPerStepAndPerHalving) {
  const StepCheck c = derail::compare_steps(derail::halved_steps(5e-4, 1),
                                            {made_up(true, -1, 100e3, 5.0), made_up(true, -1, 112e3, 5.5)});
  const std::string csv = derail::step_check_csv(c);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "figure,unit,dt_0.5ms,dt_0.25ms,change_1,verdict");
  EXPECT_NE(csv.find("\ncontained,,1,1,,same\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nfirst_wheel_off,s,,,,-\n"), std::string::npos) << csv;
  // Shortest round-trip numbers; +12 % at the first halving is past 10 %.
  EXPECT_NE(csv.find("\ndcp_design_load,N,1e+05,112000,0.12,moves\n"), std::string::npos) << csv;
}

// The wagon derailed by the device onto DCP Type 1, its first 0.6 s at
// 0.5 and 0.25 ms: the same outcomes, and the first wheel off within 1 ms.
TEST(StepCheck, TheDerailmentAtTheDeviceIsConvergedInTheStep) {
  const std::vector<double> steps = derail::halved_steps(5e-4, 1);
  std::vector<RunResult> runs;
  for (const double dt : steps) {
    const derail::Scenario sc = derail::test::load("wagon-52kmh-dcp1.yaml", {{"simulation.duration", "0.6 s"},
                                                                      {"simulation.time_step", std::to_string(dt) + " s"},
                                                                      {"cameras", "[]"}});
    derail::test::TempDir tmp;
    derail::RunOptions o;
    o.out_dir = (tmp.path() / "run").string();
    runs.push_back(derail::run_scenario(sc, o));
  }
  const StepCheck c = derail::compare_steps(steps, runs);
  EXPECT_TRUE(c.outcomes_agree());
  EXPECT_EQ(figure(c, "derailed").values, (std::vector<double>{1, 1}));
  const StepFigure& off = figure(c, "first_wheel_off");
  EXPECT_EQ(off.verdict, "converged");
  EXPECT_NEAR(off.values[0], off.values[1], 1e-3);
}

}  // namespace
