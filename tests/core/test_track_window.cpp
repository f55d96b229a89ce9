// Track objects are in Bullet's world only near a moving body
// (core/src/track_window.cpp): a longer track costs nothing per step.
#include <gtest/gtest.h>

#include <iostream>

#include "derail/world.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

struct Trace {
  std::vector<double> values;  // every body's position and velocity, every 10 ms
  int max_objects = 0;         // the most collision objects Bullet held at once
};

Trace run(const Scenario& sc, double seconds) {
  World w(sc);
  Trace t;
  const long steps = std::lround(seconds / sc.simulation.time_step);
  for (long i = 1; i <= steps; ++i) {
    w.step();
    t.max_objects = std::max(t.max_objects, w.collision_object_count());
    if (i % 20) continue;
    for (std::size_t b = 0; b < w.bodies().size(); ++b) {
      const BodyState s = w.state(BodyId{int(b)});
      for (int k = 0; k < 3; ++k) t.values.insert(t.values.end(), {s.position[k], s.velocity[k]});
    }
  }
  return t;
}

// The wagon runs 1 s (14 m) on the 100 m test track and on a 2 km one:
// Bullet holds the same objects near it, so the same numbers come out, and
// far fewer objects than the track has.
TEST(TrackWindow, ALongerTrackChangesNothingNearTheVehicle) {
  const Scenario short_track = test::load("wagon-52kmh-straight.yaml");
  const Scenario long_track = test::load("wagon-52kmh-straight.yaml", {{"track.length", "2 km"}});
  const Trace a = run(short_track, 1.0);
  const Trace b = run(long_track, 1.0);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.max_objects, b.max_objects);
  // ~154 sleepers with 4 clamps each and 20 pieces of each long object on
  // 100 m; the window around a 12 m wagon holds a fraction of it.
  EXPECT_LT(a.max_objects, 400);
  std::cout << "collision objects at most: " << a.max_objects << "\n";
}

// A derailing wagon breaks sleepers and strikes the DCP wall: the window
// follows the vehicle and the loose sleepers, and the run stays as
// deterministic as before.
TEST(TrackWindow, FollowsADerailmentDeterministically) {
  const Scenario sc = test::load("wagon-52kmh-dcp1.yaml", {{"simulation.duration", "1.2 s"}});
  const Trace a = run(sc, 1.2);
  const Trace b = run(sc, 1.2);
  EXPECT_EQ(a.values, b.values);
  EXPECT_LT(a.max_objects, 600);
}

}  // namespace
}  // namespace derail
