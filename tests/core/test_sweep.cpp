// core/sweep: the sweep file (parsing, expansion, errors), the random
// numbers, the plan, and case validation against the base scenario.
#include <gtest/gtest.h>

#include "derail/sweep.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

const std::string kScenarios = std::string(DERAIL_SOURCE_DIR) + "/scenarios";

SweepDefinition sweep(const std::string& body) {
  return load_sweep_text("base: bogie-27kmh-straight.yaml\n" + body, "s.yaml", kScenarios);
}

// The whole what() of the error that loading the sweep raises.
std::string sweep_error(const std::string& text) {
  try {
    load_sweep_text(text, "s.yaml", kScenarios);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

// A case's overrides as "key=value" texts.
std::vector<std::string> texts(const SweepCase& c) {
  std::vector<std::string> out;
  for (const Override& o : c.overrides) out.push_back(o.key_path + "=" + o.value);
  return out;
}

std::string prepare_error(const std::string& text) {
  try {
    prepare_sweep(load_sweep_text(text, "s.yaml", kScenarios));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Sweep, SplitMix64IsTheReferenceSequence) {
  // splitmix64 from seed 0 (Vigna's reference implementation).
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(r.next(), 0x06c45d188009454fULL);
  SplitMix64 u(42);
  for (int i = 0; i < 1000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
}

TEST(Sweep, FnvHashIsTheReference) {
  EXPECT_EQ(fnv1a_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a_hex("a"), "af63dc4c8601ec8c");
}

TEST(Sweep, GridIsTheCartesianProductFirstParameterSlowest) {
  const SweepDefinition d = sweep(
      "set: {simulation.duration: 0.1 s}\n"
      "parameters:\n"
      "  vehicle.speed: {values: [20 km/h, 27 km/h], weights: [0.25, 0.75]}\n"
      "  track.friction: {from: 0.25, to: 0.45, step: 0.1}\n");
  ASSERT_EQ(d.cases.size(), 6u);
  ASSERT_EQ(d.parameters[1].values, (std::vector<std::string>{"0.25", "0.35", "0.45"}));
  const SweepCase& c = d.cases[4];  // speed[1], friction[1]
  ASSERT_EQ(c.overrides.size(), 3u);
  EXPECT_EQ(c.overrides[0].key_path, "simulation.duration");
  EXPECT_EQ(c.overrides[1].key_path, "vehicle.speed");
  EXPECT_EQ(c.overrides[1].value, "27 km/h");
  EXPECT_EQ(c.overrides[2].value, "0.35");
  EXPECT_EQ(c.weight, 0.75);
  EXPECT_EQ(d.cases[0].weight, 0.25);
  EXPECT_EQ(d.cases[2].overrides[2].value, "0.45");
}

TEST(Sweep, RangeValuesAreInSi) {
  const SweepDefinition d = sweep("parameters:\n  vehicle.speed: {from: 36 km/h, to: 54 km/h, step: 9 km/h}\n");
  EXPECT_EQ(d.parameters[0].values, (std::vector<std::string>{"10 m/s", "12.5 m/s", "15 m/s"}));
}

TEST(Sweep, PerCaseWeightsMultiply) {
  const SweepDefinition d = sweep("parameters:\n  vehicle.speed: [20 km/h, 27 km/h]\nweights: [2, 3]\n");
  EXPECT_EQ(d.cases[0].weight, 2);
  EXPECT_EQ(d.cases[1].weight, 3);
}

TEST(Sweep, MonteCarloSamplesAreSeededAndDeterministic) {
  const std::string text =
      "parameters:\n  track.friction: {uniform: [0.25, 0.35]}\n  vehicle.speed: {normal: [27 km/h, 1 km/h]}\n"
      "samples: 50\nseed: 7\n";
  const SweepDefinition a = sweep(text), b = sweep(text);
  ASSERT_EQ(a.cases.size(), 50u);
  double lo = 1, hi = 0;
  for (std::size_t k = 0; k < a.cases.size(); ++k) {
    EXPECT_EQ(texts(a.cases[k]), texts(b.cases[k])) << k;
    const double f = std::stod(a.cases[k].overrides[0].value);
    lo = std::min(lo, f), hi = std::max(hi, f);
    EXPECT_TRUE(a.cases[k].overrides[1].value.ends_with(" m/s"));
  }
  EXPECT_GE(lo, 0.25);
  EXPECT_LT(hi, 0.35);
  EXPECT_GT(hi - lo, 0.05);  // spread over the interval, not one value
  const SweepDefinition c = sweep("parameters:\n  track.friction: {uniform: [0.25, 0.35]}\n"
                                  "  vehicle.speed: {normal: [27 km/h, 1 km/h]}\nsamples: 50\nseed: 8\n");
  EXPECT_NE(texts(a.cases[0]), texts(c.cases[0]));
}

TEST(Sweep, GridTimesSamplesSharesTheSamples) {
  const SweepDefinition d =
      sweep("parameters:\n  vehicle.speed: [20 km/h, 27 km/h]\n  track.friction: {uniform: [0.2, 0.4]}\nsamples: 3\n");
  ASSERT_EQ(d.cases.size(), 6u);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(d.cases[s].overrides[0].value, "20 km/h");
    EXPECT_EQ(d.cases[3 + s].overrides[1].value, d.cases[s].overrides[1].value);
  }
}

TEST(Sweep, ErrorsNameTheLineColumnAndKey) {
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: [1 m/s]\nsampels: 3\n"),
            "s.yaml:4:1: sampels: unknown key (expected one of: name, base, set, parameters, samples, seed, "
            "weights, envelopes)");
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: {from: 1 m/s, to: 2 m, step: 1 m/s}\n"),
            "s.yaml:3:36: parameters.vehicle.speed.to: is a length (expected a velocity, as from)");
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle..speed: [1 m/s]\n"),
            "s.yaml:3:3: parameters.vehicle..speed: empty key name (expected key names joined by '.', with [i] "
            "for sequence items)");
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: [1 m/s, 2 m/s]\nweights: [1]\n"),
            "s.yaml:4:10: weights: is not a list of 2 weights (expected one per case)");
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: [1 m/s]\nsamples: 4\n"),
            "s.yaml:4:10: samples: is given but no parameter is random (expected uniform: or normal: parameters)");
  EXPECT_EQ(sweep_error("base: nowhere.yaml\nparameters:\n  vehicle.speed: [1 m/s]\n"),
            "s.yaml:1:7: base: '" + kScenarios + "/nowhere.yaml' is not a file (expected a scenario, relative to "
            "the sweep file)");
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: [1 m/s]\n  vehicle.speed: [2 m/s]\n"),
            "s.yaml:4:3: parameters.vehicle.speed: duplicate key");
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\nparameters:\n  track.friction: {uniform: [0.3, 0.2]}\nsamples: 2\n"),
            "s.yaml:3:29: parameters.track.friction.uniform: is empty (expected [lo, hi] with lo < hi)");
}

// Found by fuzz_sweep: a base name longer than the file system allows made
// std::filesystem throw (derail exited as on an internal error).
TEST(Sweep, BaseNameTooLongIsNotAFile) {
  const std::string name = "bog" + std::string(300, 'D') + ".yaml";
  EXPECT_EQ(sweep_error("base: " + name + "\nparameters:\n  vehicle.speed: [1 m/s]\n"),
            "s.yaml:1:7: base: '" + kScenarios + "/" + name +
                "' is not a file (expected a scenario, relative to the sweep file)");
}

// Counts are refused before any value is made, whatever their size: an
// absurd one is named, not overflowed into a negative integer.
TEST(Sweep, AbsurdRangesAreRefusedWithTheirCount) {
  const std::string base = "base: bogie-27kmh-straight.yaml\nparameters:\n";
  EXPECT_EQ(sweep_error(base + "  vehicle.speed: {from: 0 m/s, to: 1 m/s, step: 1e-5 m/s}\n"),
            "s.yaml:3:49: parameters.vehicle.speed.step: gives 100001 values (expected at most 100000)");
  EXPECT_EQ(sweep_error(base + "  vehicle.speed: {from: 0 m/s, to: 1 m/s, step: 1e-300 m/s}\n"),
            "s.yaml:3:49: parameters.vehicle.speed.step: gives 1e+300 values (expected at most 100000)");
  EXPECT_EQ(sweep_error(base + "  vehicle.speed: {from: -1e308 m/s, to: 1e308 m/s, step: 1 m/s}\n"),
            "s.yaml:3:58: parameters.vehicle.speed.step: gives more than 1e308 values (expected at most 100000)");
  // Each range within the limit, their grid not: refused at the parameter
  // that makes it too large, before the next one is read.
  EXPECT_EQ(sweep_error(base + "  vehicle.speed: {from: 0 m/s, to: 1 m/s, step: 1e-3 m/s}\n"
                               "  track.friction: {from: 0, to: 1, step: 1e-3}\n"
                               "  vehicle.start_position: {from: 0 m, to: 1 m, step: 1e-5 m}\n"),
            "s.yaml:4:3: parameters.track.friction: makes 1002001 cases with the parameters before it (expected "
            "at most 100000)");
  EXPECT_EQ(sweep_error(base + "  vehicle.speed: [1 m/s, 2 m/s]\n  track.friction: {uniform: [0.2, 0.3]}\n"
                               "samples: 60000\n"),
            "s.yaml:3:3: parameters: gives 120000 cases (expected at most 100000)");
}

// Every case holds its own overrides (set: and one per parameter): their
// number over all cases is bounded too.
TEST(Sweep, OverridesOverAllCasesAreBounded) {
  std::string body = "set:\n";
  for (int i = 0; i < 9; ++i) body += "  k" + std::to_string(i) + ": 1\n";
  body += "parameters:\n  track.friction: {uniform: [0.2, 0.3]}\n  vehicle.speed: {uniform: [1 m/s, 2 m/s]}\n";
  EXPECT_EQ(sweep_error("base: bogie-27kmh-straight.yaml\n" + body + "samples: 100000\n"),
            "s.yaml:13:3: parameters: gives 100000 cases of 11 overrides, 1100000 in all (expected at most "
            "1000000: fewer cases, set: keys or parameters)");
  EXPECT_EQ(sweep(body + "samples: 90000\n").cases.size(), 90000u);
}

// Range and random values are converted to SI without knowing their key,
// where "g" would be the gram even for an acceleration: refused at the value.
// (A list value goes to the scenario as written: there "1 g" is gravity.)
TEST(Sweep, GramOrGravityIsRefusedInRangesAndRandomValues) {
  const std::string base = "base: bogie-27kmh-straight.yaml\nparameters:\n";
  const std::string why = "unit 'g' is the gram or standard gravity, ambiguous in a range or random value (expected "
                          "kg for a mass, m/s^2 for an acceleration)";
  EXPECT_EQ(sweep_error(base + "  simulation.gravity: {from: 1 g, to: 2 g, step: 0.5 g}\n"),
            "s.yaml:3:30: parameters.simulation.gravity.from: '1 g': " + why);
  EXPECT_EQ(sweep_error(base + "  simulation.gravity: {from: 9 m/s^2, to: 2e1g, step: 1 m/s^2}\n"),
            "s.yaml:3:43: parameters.simulation.gravity.to: '2e1g': " + why);
  EXPECT_EQ(sweep_error(base + "  simulation.gravity: {normal: [1 g, 0.1 g]}\nsamples: 2\n"),
            "s.yaml:3:33: parameters.simulation.gravity.normal[0]: '1 g': " + why);
  EXPECT_EQ(sweep_error(base + "  vehicle.bogie.frame.mass: {from: 1 kg, to: 2 kg, step: 500 g}\n"),
            "s.yaml:3:58: parameters.vehicle.bogie.frame.mass.step: '500 g': " + why);
  // Units that merely contain a g are not affected.
  const SweepDefinition d = sweep("parameters:\n  vehicle.bogie.frame.mass: {from: 1 kg, to: 2 kg, step: 0.5 kg}\n");
  EXPECT_EQ(d.parameters[0].values, (std::vector<std::string>{"1 kg", "1.5 kg", "2 kg"}));
  const PreparedSweep p = prepare_sweep(sweep("set: {simulation.duration: 0.1 s}\nparameters:\n"
                                              "  simulation.gravity: [1 g, 2 g]\n"));
  EXPECT_EQ(p.plan.cases[0].values, (std::vector<std::string>{"9.80665"}));
  EXPECT_EQ(p.plan.cases[1].values, (std::vector<std::string>{"19.6133"}));
}

// Range and random values are checked against their key's dimension by the
// scenario loader when the cases are prepared (before anything is written
// or run), the error at the value in the sweep file.
TEST(Sweep, RangeAndRandomValuesMustFitTheirKey) {
  const std::string base = "base: bogie-27kmh-straight.yaml\nparameters:\n";
  EXPECT_EQ(prepare_error(base + "  track.friction: {from: 1 m/s, to: 2 m/s, step: 1 m/s}\n"),
            "s.yaml:3:19: parameters.track.friction: unit 'm/s' is a velocity (expected a plain number) (sweep "
            "case 0)");
  EXPECT_EQ(prepare_error(base + "  vehicle.speed: {from: 10, to: 20, step: 5}\n"),
            "s.yaml:3:18: parameters.vehicle.speed: a bare number needs a unit (expected a velocity [m/s]) (sweep "
            "case 0)");
  EXPECT_EQ(prepare_error(base + "  vehicle.speed: {uniform: [1 kg, 2 kg]}\nsamples: 2\n"),
            "s.yaml:3:3: parameters.vehicle.speed: unit 'kg' is a mass (expected a velocity [m/s]) (sweep case 0)");
}

TEST(Sweep, CaseErrorsPointAtTheValueInTheSweepFile) {
  // The loader's message about the value, at the value's place in the sweep file.
  EXPECT_EQ(prepare_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: [20 km/h, 27 kg]\n"),
            "s.yaml:3:28: parameters.vehicle.speed[1]: unit 'kg' is a mass (expected a velocity [m/s]) (sweep case 1)");
  // A key the scenario does not have: at the parameter's key.
  EXPECT_EQ(prepare_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.sped: [20 km/h]\n"),
            "s.yaml:3:3: parameters.vehicle.sped: unknown key (expected one of: name, speed, start_position, body, "
            "bogie, wheelset, initial_lateral_offset, initial_lateral_velocity, deceleration, deceleration_start) (sweep case 0)");
}

TEST(Sweep, PlanRoundTripsAndHoldsTheSiValues) {
  const PreparedSweep p = prepare_sweep(
      sweep("set: {simulation.duration: 0.1 s}\nparameters:\n  vehicle.speed: [36 km/h, 27 km/h]\n"));
  ASSERT_EQ(p.plan.cases.size(), 2u);
  EXPECT_EQ(p.plan.cases[0].values, (std::vector<std::string>{"10"}));
  EXPECT_EQ(p.plan.cases[1].values, (std::vector<std::string>{"7.5"}));
  EXPECT_NE(p.plan.cases[0].scenario_hash, p.plan.cases[1].scenario_hash);
  EXPECT_EQ(p.plan.cases[0].scenario_hash, fnv1a_hex(resolved_scenario_yaml(p.scenarios[0])));
  // Default envelopes: every wheelset's y.
  EXPECT_EQ(p.plan.envelopes, (std::vector<std::string>{"wheelset_1.y", "wheelset_2.y"}));
  const std::string text = plan_yaml(p.plan);
  EXPECT_EQ(plan_yaml(parse_plan(text, "plan")), text);
  EXPECT_THROW(parse_plan("format: 2\n", "plan"), std::invalid_argument);
}

// Found by fuzz_sweep's round trip: a line break in a name (or a key, or a
// text value) was written raw into sweep.plan.yaml and read back as a space,
// so a merged sweep's outputs differed from the unsharded one's.
TEST(Sweep, PlanRoundTripsAnyText) {
  SweepPlan plan;
  plan.name = "a\nb\tc\x01d\x7f\"e\\";
  plan.base = "b\r.yaml";
  plan.parameters = {"name"};
  plan.envelopes = {"wheelset_1.y"};
  plan.cases.push_back({{"x\ny"}, 1, "0123456789abcdef"});
  const SweepPlan back = parse_plan(plan_yaml(plan), "plan");
  EXPECT_EQ(back.name, plan.name);
  EXPECT_EQ(back.base, plan.base);
  EXPECT_EQ(back.cases[0].values, plan.cases[0].values);
  EXPECT_EQ(plan_yaml(plan).find("a\nb"), std::string::npos);  // no raw line break in the name
}

TEST(Sweep, EnvelopeColumnsMustExist) {
  EXPECT_EQ(prepare_error("base: bogie-27kmh-straight.yaml\nparameters:\n  vehicle.speed: [20 km/h]\n"
                          "envelopes: [wheelset_9.y]\n"),
            "s.yaml:4:13: envelopes[0]: 'wheelset_9.y' is not a column of the base scenario's timeseries.csv "
            "(expected e.g. bogie_1.x, docs/outputs.md)");
}

// Loading on threads: the same plan, and the first failing case's error.
TEST(Sweep, PreparedOnThreadsAsSerially) {
  const SweepDefinition d = sweep("parameters:\n  vehicle.speed: [20 km/h, 22 km/h, 24 km/h, 26 km/h, 28 km/h]\n");
  EXPECT_EQ(plan_yaml(prepare_sweep(d, {}, 3).plan), plan_yaml(prepare_sweep(d, {}, 1).plan));
  const SweepDefinition bad = sweep("parameters:\n  vehicle.speed: [20 km/h, 2 kg, 24 km/h, 2 s, 28 km/h]\n");
  for (const int jobs : {1, 2, 4}) {
    try {
      prepare_sweep(bad, {}, jobs);
      ADD_FAILURE() << "no error";
    } catch (const ScenarioError& e) {
      EXPECT_TRUE(std::string(e.what()).ends_with("(sweep case 1)")) << jobs << ": " << e.what();
    }
  }
}

// The outputs assembled from hand-made case directories: the row of each
// case, the envelope's max, min and weighted mean, the worst cases.
TEST(Sweep, OutputsFromTheCaseDirectories) {
  test::TempDir tmp;
  SweepPlan plan;
  plan.name = "t";
  plan.base = "b.yaml";
  plan.parameters = {"vehicle.speed"};
  plan.envelopes = {"w.y"};
  const std::string ld[2] = {R"({"a": {"value": 0.5}, "b": {"value": 0.25}})", R"({"a": {"value": 0.125}, "b": {"value": 2}})"};
  const std::string cells[2] = {R"([{"peak_force": 1000}, {"peak_force": 3000}])", "[]"};
  const std::string ts[2] = {"time,w.y\n0,0\n0.5,4\n", "time,w.y\n0,2\n0.5,0\n"};
  for (int k = 0; k < 2; ++k) {
    const auto dir = tmp.path() / case_dir_name(std::size_t(k), 2);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "summary.json") << R"({"status": "completed", "wall_time": 1.5, "steps": 10, )"
                                        << R"("real_time_factor": 2, "lateral_deviation": )" << ld[k]
                                        << R"(, "dcp_load_cells": )" << cells[k]
                                        << R"(, "containment": {"contained": )" << (k ? "false" : "true") << "}}";
    std::ofstream(dir / "metrics.csv") << "instrument,kind,filter,axis,value,unit,time\n"
                                       << "acc,peak_acceleration,f40,x,1.5,g,0.1\ntr,max_lateral_deviation,,y,0.75,m,0.2\n";
    std::ofstream(dir / "timeseries.csv") << ts[k];
    plan.cases.push_back({{k ? "10" : "5"}, k ? 3.0 : 1.0, ""});
  }
  std::vector<std::string> files;
  const auto rows = write_sweep_outputs(plan, tmp.path().string(), Shard{}, &files);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[1].contained);
  EXPECT_EQ(rows[1].max_lateral_deviation, 2);
  EXPECT_EQ(test::read_file(tmp.path() / "cases.csv"),
            "case,vehicle.speed,weight,status,contained,max_lateral_deviation,max_lateral_deviation.a,"
            "max_lateral_deviation.b,dcp_peak_force,acc.f40.ax,tr.max_y,dir\n"
            "0,5,1,completed,yes,0.5,0.5,0.25,3000,1.5,0.75,cases/0000\n"
            "1,10,3,completed,no,2,0.125,2,,1.5,0.75,cases/0001\n");
  // Mean at t = 0: (1*0 + 3*2) / 4; at 0.5: (1*4 + 3*0) / 4.
  EXPECT_EQ(test::read_file(tmp.path() / "envelope.csv"),
            "time,cases,w.y.max,w.y.min,w.y.mean\n0,2,2,0,1.5\n0.5,2,4,0,1\n");
  const std::string json = test::read_file(tmp.path() / "sweep.json");
  EXPECT_NE(json.find(R"("not_contained": [
    1
  ])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("max_lateral_deviation": {
    "value": 2,
    "case": 1,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("dcp_peak_force": {
    "value": 3000,
    "case": 0,)"), std::string::npos) << json;
  EXPECT_EQ(test::read_file(tmp.path() / "timing.csv"), "case,wall_time,steps,real_time_factor\n0,1.5,10,2\n1,1.5,10,2\n");
}

// The shipped sweeps: every case validates, the grid is as documented.
TEST(Sweep, ShippedSweepsPrepare) {
  const PreparedSweep p = prepare_sweep(load_sweep(kScenarios + "/sweeps/speed-x-dcp1-offset.yaml"));
  ASSERT_EQ(p.plan.cases.size(), 25u);
  EXPECT_EQ(p.plan.parameters, (std::vector<std::string>{"vehicle.speed", "containment[0].offset"}));
  EXPECT_EQ(p.plan.cases[24].values, (std::vector<std::string>{"16.666666666666668", "0.1"}));
  EXPECT_EQ(p.plan.cases[12].weight, 0.4);
  EXPECT_EQ(p.plan.envelopes, (std::vector<std::string>{"wheelset_1.y", "wheelset_2.y", "dcp_1.force"}));
  EXPECT_EQ(prepare_sweep(load_sweep(std::string(DERAIL_TEST_DATA) + "/sweeps/tiny.yaml")).plan.cases.size(), 4u);
  // A mapping-valued parameter (a wall's entry flare, or none) is told apart
  // in the plan and cases.csv by its resolved text.
  const PreparedSweep e = prepare_sweep(load_sweep(kScenarios + "/sweeps/dcp1-entry.yaml"));
  ASSERT_EQ(e.plan.cases.size(), 60u);  // 5 starts x 2 ends x 6 device positions
  EXPECT_EQ(e.plan.cases[0].values[1], "");
  EXPECT_EQ(e.plan.cases[6].values[1], "{length: 3 m, offset: 0.35 m}");
  EXPECT_EQ(e.plan.cases[6].values[2], e.plan.cases[0].values[2]);  // the same draws per grid point
  EXPECT_NE(e.plan.cases[6].scenario_hash, e.plan.cases[0].scenario_hash);
}

TEST(Sweep, CaseDirectoriesAndShards) {
  EXPECT_EQ(case_dir_name(7, 9), "cases/0007");
  EXPECT_EQ(case_dir_name(12345, 20000), "cases/12345");
  const Shard s{2, 3};
  EXPECT_FALSE(s.has(0));
  EXPECT_TRUE(s.has(1));
  EXPECT_TRUE(s.has(4));
}

}  // namespace
}  // namespace derail
