// Bullet side of derail/cylinder_cull.hpp: a cheap rejection test in front of Bullet's GJK for pairs of a cylinder
// (the wheels' treads and flanges, the axles) and a box or convex hull
// (sleepers, clamps, rails, DCP walls). A derailed wheelset's compound shape
// overlaps a dozen track objects' bounding boxes every step, and most of its
// cylinders are far from most of them (a wheel's bounding box reaches 0.46 m
// fore and aft, where the round wheel does not): GJK on those pairs, at some
// 15 000 instructions each, was half of a derailed run's time.
//
// The test proves separation with two necessary conditions of overlap, in
// the cylinder's frame: the other shape's oriented bounding box must reach
// the cylinder's slab along its axis, and its outline projected onto the
// plane across the axis must come within the radius of the axis. A pair it
// cannot prove apart goes to Bullet's own convex-convex algorithm, unchanged,
// unless (simulation.narrow_phase: closed_form) it is a cylinder on a box
// or on a rail head's prism whose contact the closed form of
// derail/cylinder_contact.hpp proves exact (docs/model.md "The narrow phase"). It also installs a compound
// algorithm that is Bullet's, step for step, without its repeated work.
#pragma once

#include <memory>

#include "derail/cylinder_cull.hpp"

class btCollisionAlgorithm;
class btCollisionDispatcher;
class btManifoldResult;
struct btBroadphasePair;

namespace derail {

// Owns the create functions and the penetration solver they share; must
// outlive the dispatcher's use of them (keep it beside the dispatcher).
class CollisionCull {
 public:
  CollisionCull();
  ~CollisionCull();
  CollisionCull(const CollisionCull&) = delete;
  CollisionCull& operator=(const CollisionCull&) = delete;

  // Routes cylinder-box and cylinder-convex-hull pairs (both orders) of the
  // dispatcher through the test; with `closed_form`, a cylinder's contact
  // on a box or on a convex hull that is a prism (a rail head) is then
  // found in closed form where that is exact (cylinder_box_contact,
  // cylinder_prism_contact), GJK finding the rest, and each pair's manifold
  // is made with its algorithm. Compound-box and compound-hull pairs go
  // through Bullet's compound algorithm less its repeated bookkeeping, the
  // same bit for bit (`lean_compound`; false only to test that). Call
  // before any collision object exists.
  void install(btCollisionDispatcher& dispatcher, bool closed_form, bool lean_compound = true);

  // Whether processing a pair would do nothing: its algorithm is the lean
  // compound one, with no child algorithm alive and no child's box at the
  // compound's pose meeting the other object's broadphase box. Processing
  // such a pair creates, refreshes and frees nothing, so skipping it
  // changes no contact (SeamlessDispatcher::nothing_to_do).
  static bool compound_idle(const btBroadphasePair& pair);

  // A compound pair's first step, as Bullet's compound algorithm takes it:
  // the points of every manifold of a child algorithm refreshed through
  // `result` (derail's compound algorithm and TrackPairs share it).
  static void refresh_child_points(btCollisionAlgorithm& child, btManifoldResult& result);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace derail
