// expect: limits against run results (core/src/expect.cpp): what passes,
// what fails, and that a run that did not complete fails every limit.
#include <gtest/gtest.h>

#include "derail/expect.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

RunResult result(double front, double peak, bool contained, const std::string& status = "completed") {
  RunResult r;
  r.status = status;
  r.maxima.lateral_deviation = {{"wheelset_1", {front, 0.5, "", true}}, {"body.front", {0.2, 0.6, "", true}}};
  r.load_cells = {{"dcp_1", 0, 0, 5, 0, peak, 0.4, peak, 100}};
  if (!contained) r.maxima.breaches = {"dcp_1: wheelset_1 crossed it at t = 1 s"};
  return r;
}

Scenario with_expect(const std::string& block) {
  std::string text = test::read_file(test::scenario_path("wagon-52kmh-dcp1.yaml"));
  text = text.substr(0, text.find("# Regression limits")) + block;
  return load_scenario_text(text, "x.yaml", std::string(DERAIL_SOURCE_DIR) + "/scenarios");
}

TEST(Expect, LimitsPassAndFailOnTheRunsValues) {
  const Scenario sc = with_expect(
      "expect:\n  max_lateral_deviation:\n    - {point: wheelset_1, min: 0.3 m, max: 0.4 m}\n"
      "  dcp_peak_force: {max: 3 MN}\n  contained: true\n");
  auto pass = [&](const RunResult& r) {
    std::vector<bool> p;
    for (const CheckOutcome& c : check_expectations(sc, r)) p.push_back(c.pass);
    return p;
  };
  EXPECT_EQ(pass(result(0.35, 2e6, true)), (std::vector<bool>{true, true, true, true}));
  EXPECT_EQ(pass(result(0.45, 2e6, true)), (std::vector<bool>{true, false, true, true}));   // above max
  EXPECT_EQ(pass(result(0.25, 2e6, true)), (std::vector<bool>{true, false, true, true}));   // below min
  EXPECT_EQ(pass(result(0.35, 3.5e6, true)), (std::vector<bool>{true, true, false, true}));  // wall load
  EXPECT_EQ(pass(result(0.35, 2e6, false)), (std::vector<bool>{true, true, true, false}));   // breached
  // An unstable run fails its status and every limit, whatever its values.
  EXPECT_EQ(pass(result(0.35, 2e6, true, "unstable")), (std::vector<bool>{false, false, false, false}));
  const auto rows = check_expectations(sc, result(0.45, 2e6, false));
  EXPECT_EQ(rows[1].check, "max_lateral_deviation wheelset_1");
  EXPECT_EQ(rows[1].limit, "0.3 m ... 0.4 m");
  EXPECT_EQ(rows[1].value, "0.45 m");
  EXPECT_EQ(rows[3].value, "false (dcp_1: wheelset_1 crossed it at t = 1 s)");
}

TEST(Expect, PeakAccelerationLimitsReadTheFilteredChannel) {
  // The dcp1 scenario's accelerometers (bolster_1, ...) and filters.
  const Scenario sc = with_expect(
      "expect:\n  peak_acceleration:\n"
      "    - {sensor: bolster_1, filter: butterworth-40Hz, axis: y, min: 2 g, max: 6 g}\n");
  RunResult r = result(0.35, 2e6, true);
  auto metric = [](const std::string& filter, const std::string& axis, double g) {
    return InstrumentMetric{"bolster_1", "peak_acceleration", filter, axis, g, "g", 0.5};
  };
  // Other filters and axes of the same sensor carry larger peaks: only the
  // named channel counts.
  r.instrument_metrics = {metric("butterworth-180Hz", "y", 20), metric("butterworth-40Hz", "z", 9),
                          metric("butterworth-40Hz", "y", 4.5)};
  auto rows = check_expectations(sc, r);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].check, "peak_acceleration bolster_1 butterworth-40Hz y");
  EXPECT_EQ(rows[1].limit, "2 g ... 6 g");
  EXPECT_EQ(rows[1].value, "4.5 g");
  EXPECT_TRUE(rows[1].pass);
  r.instrument_metrics.back().value = 6.5;
  EXPECT_FALSE(check_expectations(sc, r)[1].pass);
  r.instrument_metrics.back().value = 1.5;
  EXPECT_FALSE(check_expectations(sc, r)[1].pass);
  // A run without that channel fails the limit.
  r.instrument_metrics.pop_back();
  rows = check_expectations(sc, r);
  EXPECT_FALSE(rows[1].pass);
  EXPECT_EQ(rows[1].value, "-");
}

TEST(Expect, NoBlockNoChecks) {
  EXPECT_TRUE(check_expectations(with_expect(""), result(0.35, 2e6, true)).empty());
}

}  // namespace
}  // namespace derail
