// A derailed wheelset among sleepers and a clamp, as derail's world makes
// them, for the tests of the paths that find its contacts
// (test_seam_filter.cpp, test_track_pairs.cpp).
#pragma once

#include <algorithm>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include "../../core/src/collision_cull.hpp"
#include "../../core/src/seam_filter.hpp"
#include "test_support.hpp"

namespace derail::test {

// A wheelset (two treads, two flanges and an axle, as world_build.cpp
// makes it) among three sleepers and a clamp, with derail's algorithms
// installed (closed form or GJK), with or without the compound skip
// (`skip`, the dispatcher's nothing_to_do).
struct WheelsetScene {
  btDefaultCollisionConfiguration config;
  derail::CollisionCull cull;
  derail::SeamlessDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  btCylinderShape tread{btVector3(0.43, 0.0625, 0.43)}, flange{btVector3(0.458, 0.0125, 0.458)},
      axle{btVector3(0.09, 0.75, 0.09)};
  btBoxShape side_beam{btVector3(0.6, 0.05, 0.3)}, transom{btVector3(0.1, 0.75, 0.2)};
  btCompoundShape wheelset;
  btBoxShape underframe{btVector3(0.6, 0.9, 0.15)};
  btBoxShape sleeper{btVector3(0.13, 1.3, 0.1)}, clamp{btVector3(0.05, 0.04, 0.04)};
  std::vector<btCollisionObject> track = std::vector<btCollisionObject>(4);
  btCollisionObject body;
  // The body: the wheelset; a bogie frame's boxes (two side beams and a
  // transom, as low as the wheelset's cylinders); or a single box (a car
  // body's underframe, no compound).
  enum class Body { wheelset, frame, box };
  WheelsetScene(bool closed_form, bool (*skip)(const btBroadphasePair&), Body kind = Body::wheelset) {
    const bool frame = kind == Body::frame;
    cull.install(dispatcher, closed_form);
    dispatcher.idle_when_empty = closed_form;
    dispatcher.nothing_to_do = skip;
    for (btConvexInternalShape* shape : {static_cast<btConvexInternalShape*>(&tread), static_cast<btConvexInternalShape*>(&flange),
                                         static_cast<btConvexInternalShape*>(&axle), static_cast<btConvexInternalShape*>(&sleeper),
                                         static_cast<btConvexInternalShape*>(&clamp)})
      shape->setMargin(0.002);
    side_beam.setMargin(0.002);
    underframe.setMargin(0.002);
    transom.setMargin(0.002);
    if (frame) {
      for (double side : {1.0, -1.0})
        wheelset.addChildShape(btTransform(btMatrix3x3::getIdentity(), btVector3(0, side * 0.8, -0.1)), &side_beam);
      wheelset.addChildShape(btTransform(btMatrix3x3::getIdentity(), btVector3(0, 0, -0.2)), &transom);
    } else {
      for (double side : {1.0, -1.0}) {
        wheelset.addChildShape(btTransform(btMatrix3x3::getIdentity(), btVector3(0, side * 0.78, 0)), &tread);
        wheelset.addChildShape(btTransform(btMatrix3x3::getIdentity(), btVector3(0, side * 0.71, 0)), &flange);
      }
      wheelset.addChildShape(btTransform::getIdentity(), &axle);
    }
    const std::pair<btCollisionShape*, btVector3> placed[4] = {{&sleeper, btVector3(-0.6, 0, -0.27)},
                                                               {&sleeper, btVector3(0, 0, -0.27)},
                                                               {&sleeper, btVector3(0.6, 0, -0.27)},
                                                               {&clamp, btVector3(0, 0.62, -0.13)}};
    for (int i = 0; i < 4; ++i) {
      track[size_t(i)].setCollisionShape(placed[i].first);
      track[size_t(i)].setWorldTransform(btTransform(btMatrix3x3::getIdentity(), placed[i].second));
      world.addCollisionObject(&track[size_t(i)]);
    }
    body.setCollisionShape(kind == Body::box ? static_cast<btCollisionShape*>(&underframe) : &wheelset);
    body.setCollisionFlags(0);
    world.addCollisionObject(&body);
  }
  ~WheelsetScene() {
    while (world.getNumCollisionObjects() > 0) world.removeCollisionObject(world.getCollisionObjectArray()[0]);
  }
};


// A wheelset wandering and tumbling over that track: creeping along x,
// drifting across and up and down, yawing, rolling and spinning, and put
// back somewhere above the sleepers every 100 steps.
struct TumblingWheelset {
  derail::test::Uniform rng;
  btVector3 at{-0.9, 0.0, 0.5};
  double yaw = 0, roll = 0, pitch = 0;
  btTransform next(int step) {
    at += btVector3(rng(-0.004, 0.008), rng(-0.006, 0.006), rng(-0.006, 0.006));
    if (at.x() > 0.9) at.setX(-0.9);
    if (step % 100 == 0) at = btVector3(rng(-0.7, 0.7), rng(-0.1, 0.1), 0.3);
    at.setY(std::clamp(double(at.y()), -0.2, 0.2));
    at.setZ(std::clamp(double(at.z()), 0.3, 0.75));
    yaw = std::clamp(yaw + rng(-0.01, 0.01), -0.2, 0.2);
    roll = std::clamp(roll + rng(-0.01, 0.01), -0.05, 0.05);
    pitch += rng(0.0, 0.05);
    btQuaternion q;
    q.setEulerZYX(yaw, pitch, roll);
    return btTransform(q, at);
  }
};

}  // namespace derail::test
