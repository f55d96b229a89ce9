// Joints between the pieces of one track run. The long track objects (slab,
// rail heads, webs and feet, side barriers, DCP walls) are chains of boxes
// (or, for the rail heads, convex hulls) laid end to end (world_build.cpp). A body pressed into one box's face
// near a joint, by more than its distance to the joint, also overlaps the
// next box through that box's end face, and Bullet's contact there pushes it
// along the track: a wheel pressed into a DCP wall was thrown back by 1 MN at
// a joint of two load cells. There is no end face inside a continuous run,
// so the dispatcher below drops such contact points after the narrow phase;
// the face of the box the body is pressed into carries it. It then calls
// `after_narrow_phase`, where the world adjusts the contacts of wheels just
// handed over to Bullet (world_step.cpp), before the solver sees them.
// It also skips the pairs that cannot change anything (see
// skip_idle_pair in seam_filter.cpp).
#pragma once

#include <array>
#include <functional>

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>

class btCollisionObject;

namespace derail {

// Marks ends of a piece (along its local x) that continue into the next piece of its run (adds
// to those marked before).
void mark_joined_ends(btCollisionObject& piece, bool low_x_end, bool high_x_end);
// Whether a piece's low-x and high-x ends continue into the next piece.
std::array<bool, 2> ends_joined(const btCollisionObject& piece);

class SeamlessDispatcher : public btCollisionDispatcher {
 public:
  explicit SeamlessDispatcher(btCollisionConfiguration* config);
  void dispatchAllCollisionPairs(btOverlappingPairCache* pairs, const btDispatcherInfo& info,
                                 btDispatcher* dispatcher) override;

  bool needsResponse(const btCollisionObject* body0, const btCollisionObject* body1) override {
    return !(solver_ignores && solver_ignores(body0, body1)) && btCollisionDispatcher::needsResponse(body0, body1);
  }

  std::function<void()> after_narrow_phase;
  // Pairs the world processes itself, after Bullet's and before the seams
  // are filtered (simulation.track_pairs: station; track_pairs.hpp).
  std::function<void(const btDispatcherInfo&)> own_pairs;
  // Pairs whose contacts a force element of the world carries instead of
  // the solver (the impact law): their manifolds are kept, not solved.
  std::function<bool(const btCollisionObject*, const btCollisionObject*)> solver_ignores;
  // Pairs that cannot touch in the world's present state (a wheelset on
  // its rails and the track under the rail heads): skipped while they hold
  // no manifold (skip_idle_pair in seam_filter.cpp). With
  // `cannot_touch_while_paired` the answer holds for as long as Bullet
  // keeps the pair (the state it rests on changes only by taking a body out
  // of the world and back, which makes its pairs anew), so the pair is not
  // asked again.
  enum class Reach { may_touch, cannot_touch, cannot_touch_while_paired };
  std::function<Reach(const btCollisionObject*, const btCollisionObject*)> reach;
  // A pair that the world's algorithms say processing would not change
  // (CollisionCull::compound_idle): skipped after the idle test above.
  bool (*nothing_to_do)(const btBroadphasePair&) = nullptr;
  // A pair idles while its manifolds hold no points, not only while it has
  // none (narrow_phase: closed_form, whose pairs hold a manifold from the
  // start; skipping an empty one changes no contact).
  bool idle_when_empty = false;
  // The idle test's list of a pair's manifolds, kept to spare an
  // allocation per pair and step.
  mutable btManifoldArray idle_manifolds;
};

}  // namespace derail
