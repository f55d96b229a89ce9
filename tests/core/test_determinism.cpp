// Determinism: same scenario, same bytes (issue 2, "what must hold" 5).
#include <gtest/gtest.h>

#include <cstring>

#include "derail/run.hpp"
#include "derail/world.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

// FNV-1a over the raw bytes of every body state: bit equality, not closeness.
uint64_t hash_states(const World& w) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const double* p, size_t n) {
    const auto* b = reinterpret_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n * sizeof(double); ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (size_t i = 0; i < w.bodies().size(); ++i) {
    const BodyState s = w.state({int(i)});
    mix(s.position.data(), 3);
    mix(s.orientation.coeffs().data(), 4);
    mix(s.velocity.data(), 3);
    mix(s.angular_velocity.data(), 3);
  }
  return h;
}

TEST(Determinism, TwoFreshWorldsGiveBitIdenticalStates) {
  const Scenario sc = test::load("wagon-52kmh-straight.yaml",
                                 {{"vehicle.initial_lateral_velocity", "0.05 m/s"}});
  World a(sc), b(sc);
  for (int i = 0; i < 2000; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(hash_states(a), hash_states(b));
  // The run moved: the hash is not that of the initial state.
  World fresh(sc);
  EXPECT_NE(hash_states(a), hash_states(fresh));
}

TEST(Determinism, ADerailmentGivesBitIdenticalStatesWithEitherNarrowPhaseAndEitherTrackPairs) {
  // Through the wheels' strikes on the sleepers and the wall (derailment at
  // about 0.24 s), where the narrow phase finds contacts every step.
  for (const auto& [narrow_phase, track_pairs] : {std::pair{"gjk", "broadphase"}, std::pair{"closed_form", "broadphase"},
                                                  std::pair{"closed_form", "station"}}) {
    SCOPED_TRACE(std::string(narrow_phase) + ", " + track_pairs);
    const Scenario sc = test::load("wagon-52kmh-dcp1.yaml", {{"simulation.narrow_phase", narrow_phase},
                                                             {"simulation.track_pairs", track_pairs}});
    World a(sc), b(sc);
    for (int i = 0; i < 2000; ++i) {
      a.step();
      b.step();
    }
    ASSERT_TRUE(test::derailed(a));
    EXPECT_EQ(hash_states(a), hash_states(b));
  }
}

TEST(Determinism, TwoRunsWriteByteIdenticalTimeseries) {
  const Scenario sc = test::load("bogie-27kmh-straight.yaml",
                                 {{"simulation.duration", "0.5 s"},
                                  {"vehicle.initial_lateral_velocity", "0.1 m/s"}});
  test::TempDir tmp;
  RunOptions o;
  o.out_dir = (tmp.path() / "a").string();
  run_scenario(sc, o);
  o.out_dir = (tmp.path() / "b").string();
  run_scenario(sc, o);
  const std::string a = test::read_file(tmp.path() / "a" / "timeseries.csv");
  const std::string b = test::read_file(tmp.path() / "b" / "timeseries.csv");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "timeseries.csv differs between two runs";
}

}  // namespace
}  // namespace derail
