// The dispatcher's idle pairs (core/src/seam_filter.cpp): a pair the world
// says cannot touch while Bullet keeps it is skipped without being asked
// again, and is processed anew once its body has been taken out of the
// world and put back (as World::Impl::set_wheelset_mask does when a wheel
// leaves its rail); a compound pair that processing would not change
// (CollisionCull::compound_idle) is skipped with no contact changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include "../../core/src/collision_cull.hpp"
#include "../../core/src/seam_filter.hpp"
#include "test_manifolds.hpp"
#include "test_wheelset_scene.hpp"
#include "test_support.hpp"

namespace {

using Reach = derail::SeamlessDispatcher::Reach;

// A wheel (a cylinder across x) over a sleeper (a static box), in a
// collision world whose dispatcher asks `reach` of every idle candidate.
struct Scene {
  btDefaultCollisionConfiguration config;
  derail::SeamlessDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  btCylinderShape tread{btVector3(0.43, 0.07, 0.43)};
  btBoxShape block{btVector3(0.13, 1.3, 0.1)};
  btCollisionObject wheel, sleeper;
  Reach answer = Reach::cannot_touch_while_paired;
  int asked = 0;

  Scene() {
    dispatcher.idle_when_empty = true;
    dispatcher.reach = [this](const btCollisionObject*, const btCollisionObject*) {
      ++asked;
      return answer;
    };
    wheel.setCollisionShape(&tread);
    wheel.setCollisionFlags(0);  // a moving body's object, not a static one
    sleeper.setCollisionShape(&block);
    place_wheel(0.05);
    world.addCollisionObject(&sleeper);
    world.addCollisionObject(&wheel);
  }
  ~Scene() {
    world.removeCollisionObject(&wheel);
    world.removeCollisionObject(&sleeper);
  }
  // The tread's lowest point `gap` above the sleeper's top (< 0: pressed in).
  void place_wheel(double gap) {
    btMatrix3x3 across;
    across.setEulerZYX(0, 0, 0);
    wheel.setWorldTransform(btTransform(across, btVector3(0, 0.5, 0.1 + 0.43 + gap)));
    if (wheel.getBroadphaseHandle()) world.updateSingleAabb(&wheel);
  }
  int points() const {
    int n = 0;
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) n += dispatcher.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }
};

}  // namespace

TEST(SeamFilter, APairThatCannotTouchWhilePairedIsSkippedUntilItsBodyComesBack) {
  Scene s;
  s.world.performDiscreteCollisionDetection();  // a new pair is processed once, not asked
  EXPECT_EQ(s.asked, 0);
  s.world.performDiscreteCollisionDetection();  // asked once, found idle and marked
  EXPECT_EQ(s.asked, 1);
  s.place_wheel(-0.004);  // pressed in: it would touch, but the world said it cannot
  for (int step = 0; step < 3; ++step) s.world.performDiscreteCollisionDetection();
  EXPECT_EQ(s.asked, 1);
  EXPECT_EQ(s.points(), 0);
  // The wheel off its rail: the world takes its body out and puts it back
  // (its new pair processed once, clear of the sleeper), and the pair is
  // looked at again: the wheel coming down on the sleeper touches it.
  s.answer = Reach::may_touch;
  s.place_wheel(0.05);
  s.world.removeCollisionObject(&s.wheel);
  s.world.addCollisionObject(&s.wheel);
  s.world.performDiscreteCollisionDetection();
  s.world.performDiscreteCollisionDetection();
  EXPECT_EQ(s.points(), 0);
  s.place_wheel(-0.004);
  s.world.performDiscreteCollisionDetection();
  EXPECT_GT(s.points(), 0);
}

// A pair that cannot touch now but may later (the answer holds only for
// the present state) is asked every step, and one holding points is never
// skipped, whatever the world answers.
TEST(SeamFilter, APairThatCannotTouchOnlyNowIsAskedEveryStep) {
  Scene s;
  s.answer = Reach::cannot_touch;
  for (int step = 0; step < 4; ++step) s.world.performDiscreteCollisionDetection();
  EXPECT_EQ(s.asked, 3);
  s.answer = Reach::may_touch;
  s.place_wheel(-0.004);
  s.world.performDiscreteCollisionDetection();
  ASSERT_GT(s.points(), 0);
  s.answer = Reach::cannot_touch_while_paired;
  s.place_wheel(-0.003);
  s.world.performDiscreteCollisionDetection();  // asked, not idle: processed, not marked
  s.world.performDiscreteCollisionDetection();
  EXPECT_EQ(s.asked, 6);
  EXPECT_GT(s.points(), 0);
}

namespace {

int compound_skips = 0;
bool counted_compound_idle(const btBroadphasePair& pair) {
  const bool idle = derail::CollisionCull::compound_idle(pair);
  compound_skips += idle ? 1 : 0;
  return idle;
}

}  // namespace

// A wheelset wandering and tumbling over the sleepers and the clamp for
// 4000 steps gives the same manifolds, bit for bit, with the compound skip
// as without it, with either narrow phase; the skip took most of its pairs
// (its compound's box meets a sleeper's while no wheel's box does), and the
// wheels met the track often, their child algorithms made and freed.
TEST(SeamFilter, SkippingCompoundPairsThatProcessingWouldNotChangeChangesNoContact) {
  for (bool closed_form : {false, true}) {
    derail::test::WheelsetScene plain(closed_form, nullptr), skipping(closed_form, &counted_compound_idle);
    derail::test::TumblingWheelset path{closed_form ? 13ull : 12ull};
    compound_skips = 0;
    int points = 0, changes = 0, previous = -1;
    for (int step = 0; step < 4000; ++step) {
      const btTransform pose = path.next(step);
      for (derail::test::WheelsetScene* scene : {&plain, &skipping}) {
        scene->body.setWorldTransform(pose);
        scene->world.performDiscreteCollisionDetection();
      }
      ASSERT_TRUE(derail::test::same_manifolds(plain.dispatcher, skipping.dispatcher, &points))
          << (closed_form ? "closed form" : "gjk") << ", step " << step;
      changes += plain.dispatcher.getNumManifolds() != previous;
      previous = plain.dispatcher.getNumManifolds();
    }
    EXPECT_GT(compound_skips, 1000) << (closed_form ? "closed form" : "gjk");
    EXPECT_GT(points, 2000);  // the wheels met the track often
    EXPECT_GT(changes, 100);  // and child algorithms came and went
  }
}
