// The pairs of the wheelsets (and of the vehicle's other bodies: compounds
// of up to 8 shapes, or single convex shapes) with the held track, found
// from their stations instead of by Bullet's broadphase
// (simulation.track_pairs: station).
//
// The held track is a fixed array of static boxes and prisms sorted along
// the track (World::Impl::pieces), so the objects a body may meet follow
// from where it is: no broadphase tree to update, no pair cache to walk, no
// pair to skip. The world lists a body's candidates each step
// (world_track_pairs.cpp); each is processed as Bullet's compound algorithm
// processes a compound's pair (LeanCompoundAlgorithm in collision_cull.cpp):
// the points of every child manifold refreshed first, then each child whose
// box meets the object's (in the world, and in the body's frame) through the
// dispatcher's own algorithm for the two shapes (the cull and, with
// narrow_phase: closed_form, the closed forms), a child algorithm made when
// its box first meets and freed when it no longer does. The manifolds are
// the dispatcher's, so the solver, the impact law and the seam filter see
// them as any other. A body of one convex shape is processed as Bullet's
// convex pair: its one algorithm, made when the boxes first meet and freed
// once they part and its manifold holds no point (Bullet's broadphase pair
// lives while the boxes fattened by 5 cm meet, and its points go as the
// shapes part by the breaking threshold). Its bodies are numbered 0 … n-1
// by the world.
#pragma once

#include <array>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>  // btManifoldArray
#include <LinearMath/btTransform.h>

class btCollisionDispatcher;
class btCollisionObject;
struct btCollisionObjectWrapper;
struct btDispatcherInfo;

namespace derail {

// Whether two boxes meet: Bullet's TestAabbAgainstAabb2, the same answer
// for every input (NaN included), without a branch (whether boxes meet is
// too often a toss-up for the branch predictor).
inline bool boxes_meet(const btVector3& a_lo, const btVector3& a_hi, const btVector3& b_lo, const btVector3& b_hi) {
  return !((a_lo.x() > b_hi.x()) | (a_hi.x() < b_lo.x()) | (a_lo.y() > b_hi.y()) | (a_hi.y() < b_lo.y()) |
           (a_lo.z() > b_hi.z()) | (a_hi.z() < b_lo.z()));
}

class TrackPairs {
 public:
  // A track object that may meet a body this step: its box (the
  // shape's, margin included, as Bullet's compound algorithm tests it) and
  // whether the world says it can touch now (World::Impl::reach).
  struct Candidate {
    const btCollisionObject* object = nullptr;
    btVector3 lo, hi;
    bool may_touch = true;
  };

  // The most child shapes a body may have (a wheelset has five; the world
  // leaves a body of more to Bullet's broadphase).
  static constexpr int kMaxChildren = 8;

  TrackPairs(btCollisionDispatcher& dispatcher, int bodies);
  ~TrackPairs();  // frees every child algorithm, and so its manifold
  TrackPairs(const TrackPairs&) = delete;
  TrackPairs& operator=(const TrackPairs&) = delete;

  // Body `k`'s pairs this step, a compound of at most kMaxChildren convex
  // shapes or one convex shape, with the box [lo, hi] (its shape's),
  // `candidates` in a fixed order (the same objects in the same order from
  // step to step). A pair with no
  // candidate this step ends. A candidate that cannot touch is not
  // processed while its pair holds no point.
  void process(int k, const btCollisionObject& body, const btVector3& lo, const btVector3& hi,
               const std::vector<Candidate>& candidates, const btDispatcherInfo& info);

  // Body k's broadphase id before it left Bullet's broadphase: Bullet's
  // pair of a single shape puts the object of the lower id first (by
  // default, the body).
  void remember_id(int k, int id) { ids_[std::size_t(k)] = id; }

  // Ends every pair with `object` (a sleeper broken loose, out of the world).
  void forget(const btCollisionObject* object);

  // Whether body k and `object` have a pair (it holds a child algorithm).
  bool paired(int k, const btCollisionObject* object) const {
    for (const Pair& p : pairs_[std::size_t(k)])
      if (p.object == object) return true;
    return false;
  }
  int live_pairs() const;  // pairs holding a child algorithm (for tests)

 private:
  struct Pair {
    const btCollisionObject* object = nullptr;
    std::array<btCollisionAlgorithm*, kMaxChildren> child{};  // per child shape of the body
    int live = 0;
  };
  struct Child {  // a body's child shape this step
    btTransform world;
    btVector3 lo, hi;  // its box in the world
  };
  bool holds_points(const Pair& pair);
  // A single convex shape's pair this step, as Bullet's convex pair.
  void process_single(int k, Pair& pair, const btCollisionObjectWrapper& body_wrap,
                      const btCollisionObjectWrapper& object_wrap, bool boxes_meet_now, const btDispatcherInfo& info);
  void free(btCollisionAlgorithm*& algorithm);  // destroyed, its memory back to the dispatcher, null
  void end(Pair& pair);

  btCollisionDispatcher& dispatcher_;
  std::vector<std::vector<Pair>> pairs_;  // per body, in its candidates' order
  std::vector<int> ids_;                  // per body (remember_id)
  // Per body, its children's boxes in its own frame (found once).
  std::vector<std::vector<std::array<btVector3, 2>>> local_boxes_;
  // Per call, kept to spare allocations: the children's poses and boxes,
  // the pairs carried over, and a pair's manifolds.
  std::vector<Child> children_;
  std::vector<Pair> next_;
  std::vector<char> taken_;
  btManifoldArray manifolds_;
};

}  // namespace derail
