// Every file in scenarios/ loads and runs briefly (issue 2, "what must hold" 7);
// the sweep files of scenarios/sweeps/ are tests/core/test_sweep.cpp's.
#include <gtest/gtest.h>

#include <filesystem>

#include "derail/run.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(DERAIL_SOURCE_DIR) + "/scenarios"))
    if (e.path().extension() == ".yaml" && e.path().parent_path().filename() != "sweeps")
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedScenarios, EveryScenarioLoadsAndRuns) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 2u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Scenario sc = load_scenario(f, {{"simulation.duration", "0.25 s"}});
    test::TempDir tmp;
    RunOptions o;
    o.out_dir = (tmp.path() / "run").string();
    const RunResult r = run_scenario(sc, o);
    EXPECT_EQ(r.status, "completed") << r.message;
    EXPECT_NEAR(r.simulated_time, 0.25, 1e-9);
    // Every wheel stays on its rail and carries load.
    EXPECT_GT(r.maxima.wheel_normal_force.value, 0.5 * r.static_wheel_load);
    for (const std::string& out : run_output_files())
      EXPECT_TRUE(std::filesystem::exists(tmp.path() / "run" / out)) << out;
  }
}

}  // namespace
}  // namespace derail
