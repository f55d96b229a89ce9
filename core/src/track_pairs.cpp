#include "track_pairs.hpp"

#include "collision_cull.hpp"

#include <stdexcept>
#include <utility>

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>

namespace derail {

TrackPairs::TrackPairs(btCollisionDispatcher& dispatcher, int bodies)
    : dispatcher_(dispatcher), pairs_(std::size_t(bodies)), ids_(std::size_t(bodies), -1),
      local_boxes_(std::size_t(bodies)) {}

TrackPairs::~TrackPairs() {
  for (std::vector<Pair>& pairs : pairs_)
    for (Pair& p : pairs) end(p);
}

void TrackPairs::free(btCollisionAlgorithm*& a) {
  a->~btCollisionAlgorithm();
  dispatcher_.freeCollisionAlgorithm(a);
  a = nullptr;
}

void TrackPairs::end(Pair& pair) {
  for (btCollisionAlgorithm*& a : pair.child)
    if (a) free(a);
  pair.live = 0;
}

bool TrackPairs::holds_points(const Pair& pair) {
  for (btCollisionAlgorithm* a : pair.child) {
    if (!a) continue;
    manifolds_.resize(0);
    a->getAllContactManifolds(manifolds_);
    for (int m = 0; m < manifolds_.size(); ++m)
      if (manifolds_[m]->getNumContacts() > 0) return true;
  }
  return false;
}

void TrackPairs::process(int k, const btCollisionObject& body, const btVector3& lo, const btVector3& hi,
                         const std::vector<Candidate>& candidates, const btDispatcherInfo& info) {
  // A single convex shape is processed as Bullet's convex pair: its one
  // "child" is the body itself, its box the body's, with no refresh first
  // and no second test in its own frame (its algorithm refreshes its own
  // manifold).
  const btCollisionShape* shape = body.getCollisionShape();
  const bool single = !shape->isCompound();
  const auto* compound = single ? nullptr : static_cast<const btCompoundShape*>(shape);
  const btTransform& world = body.getWorldTransform();
  const int n = single ? 1 : compound->getNumChildShapes();
  if (n > kMaxChildren) throw std::length_error("TrackPairs: a body of more than 8 child shapes");
  // The children's poses and boxes, once a pair needs them (a wheelset on
  // its rails mostly has none to process).
  bool children_known = false;
  auto know_children = [&] {
    if (children_known) return;
    children_.resize(std::size_t(n));
    if (single) children_[0] = {world, lo, hi};
    for (int i = 0; i < n && !single; ++i) {
      Child& c = children_[std::size_t(i)];
      c.world = world * compound->getChildTransform(i);
      compound->getChildShape(i)->getAabb(c.world, c.lo, c.hi);
    }
    children_known = true;
  };

  // The children's boxes in the body's frame (its compound tree's
  // leaves) never change: found once.
  std::vector<std::array<btVector3, 2>>& local = local_boxes_[std::size_t(k)];
  if (!single && int(local.size()) != n) {
    local.resize(std::size_t(n));
    for (int i = 0; i < n; ++i)
      compound->getChildShape(i)->getAabb(compound->getChildTransform(i), local[std::size_t(i)][0],
                                          local[std::size_t(i)][1]);
  }
  std::vector<Pair>& pairs = pairs_[std::size_t(k)];
  taken_.assign(pairs.size(), 0);
  next_.clear();
  const btCollisionObjectWrapper body_wrap(nullptr, shape, &body, world, -1, -1);
  for (const Candidate& c : candidates) {
    // Its pair, if one lives (a handful per body: a linear search).
    std::size_t at = 0;
    while (at < pairs.size() && (taken_[at] || pairs[at].object != c.object)) ++at;
    const bool paired = at < pairs.size();
    if (!paired && !boxes_meet(lo, hi, c.lo, c.hi)) continue;  // no child can meet it
    // As Bullet's skip of an idle pair (seam_filter.cpp): what cannot touch
    // and holds no point has nothing to refresh, make or free.
    const bool idle = !c.may_touch && (!paired || !holds_points(pairs[at]));
    if (paired) taken_[at] = 1;
    if (idle) {
      if (paired) next_.push_back(std::move(pairs[at]));
      continue;
    }
    know_children();
    if (!paired) {  // a new pair only where a child's box meets the object's
      bool meets = false;
      for (int i = 0; i < n && !meets; ++i)
        meets = boxes_meet(children_[std::size_t(i)].lo, children_[std::size_t(i)].hi, c.lo, c.hi);
      if (!meets) continue;
    }
    Pair pair = paired ? std::move(pairs[at]) : Pair{c.object, {}, 0};

    const btCollisionObjectWrapper object_wrap(nullptr, c.object->getCollisionShape(), c.object,
                                               c.object->getWorldTransform(), -1, -1);
    if (single) {
      process_single(k, pair, body_wrap, object_wrap, boxes_meet(lo, hi, c.lo, c.hi), info);
      if (pair.live > 0) next_.push_back(std::move(pair));
      continue;
    }
    bool local_known = false;
    btVector3 local_lo, local_hi;
    btManifoldResult result(&body_wrap, &object_wrap);
    // Every child manifold's points refreshed first, as Bullet's compound
    // algorithm does.
    for (btCollisionAlgorithm* a : pair.child)
      if (a) CollisionCull::refresh_child_points(*a, result);
    for (int i = 0; i < n; ++i) {
      const Child& child = children_[std::size_t(i)];
      btCollisionAlgorithm*& a = pair.child[std::size_t(i)];
      if (!boxes_meet(child.lo, child.hi, c.lo, c.hi)) {
        // A child whose box no longer meets the object's loses its algorithm.
        if (a) {
          free(a);
          --pair.live;
        }
        continue;
      }
      // Bullet's second test: the object's box in the body's frame
      // against the child's there (its compound tree's leaf), once needed.
      if (!local_known) {
        c.object->getCollisionShape()->getAabb(world.inverse() * c.object->getWorldTransform(), local_lo, local_hi);
        local_known = true;
      }
      if (!boxes_meet(local_lo, local_hi, local[std::size_t(i)][0], local[std::size_t(i)][1])) continue;
      const btCollisionObjectWrapper child_wrap(&body_wrap, compound->getChildShape(i), &body, child.world, -1, i);
      if (!a) {
        a = dispatcher_.findAlgorithm(&child_wrap, &object_wrap, nullptr, BT_CONTACT_POINT_ALGORITHMS);
        ++pair.live;
      }
      result.setBody0Wrap(&child_wrap);
      result.setShapeIdentifiersA(-1, i);
      a->processCollision(&child_wrap, &object_wrap, info, &result);
      result.setBody0Wrap(&body_wrap);
    }
    if (pair.live > 0) next_.push_back(std::move(pair));
  }
  // Pairs with no candidate this step end (their objects left its reach or
  // its mask: a wheel back on its rail).
  for (std::size_t at = 0; at < pairs.size(); ++at)
    if (!taken_[at]) end(pairs[at]);
  pairs.swap(next_);
}

void TrackPairs::process_single(int k, Pair& pair, const btCollisionObjectWrapper& body_wrap,
                                const btCollisionObjectWrapper& object_wrap, bool boxes_meet_now,
                                const btDispatcherInfo& info) {
  btCollisionAlgorithm*& a = pair.child[0];
  // Kept while its manifold holds points after the boxes part (Bullet's
  // broadphase pair outlives their meeting, and its algorithm refreshes
  // the points away as the shapes part).
  if (!boxes_meet_now && !(a && holds_points(pair))) {
    if (a) {
      free(a);
      --pair.live;
    }
    return;
  }
  const btBroadphaseProxy* handle = object_wrap.getCollisionObject()->getBroadphaseHandle();
  const bool object_first = handle && handle->m_uniqueId < ids_[std::size_t(k)];
  const btCollisionObjectWrapper* first = object_first ? &object_wrap : &body_wrap;
  const btCollisionObjectWrapper* second = object_first ? &body_wrap : &object_wrap;
  if (!a) {
    a = dispatcher_.findAlgorithm(first, second, nullptr, BT_CONTACT_POINT_ALGORITHMS);
    ++pair.live;
  }
  btManifoldResult result(first, second);
  a->processCollision(first, second, info, &result);
}

void TrackPairs::forget(const btCollisionObject* object) {
  for (std::vector<Pair>& pairs : pairs_)
    for (std::size_t at = 0; at < pairs.size();) {
      if (pairs[at].object != object) {
        ++at;
        continue;
      }
      end(pairs[at]);
      pairs.erase(pairs.begin() + std::ptrdiff_t(at));
    }
}

int TrackPairs::live_pairs() const {
  int count = 0;
  for (const std::vector<Pair>& pairs : pairs_) count += int(pairs.size());
  return count;
}

}  // namespace derail
