#include "seam_filter.hpp"

#include <algorithm>
#include <cmath>

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <LinearMath/btAabbUtil2.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace derail {

namespace {

// The joined ends, as bits of the object's third user index (Bullet's
// default -1 means none).
constexpr int kLowEnd = 1, kHighEnd = 2;

int joined_ends(const btCollisionObject* o) { return std::max(0, o->getUserIndex3()); }

// A contact point on the piece `piece` (a box or a rail head's hull, laid
// along its local x) whose normal lies along the piece's length and whose
// point is on an end that joins the next piece.
bool on_joined_end(const btCollisionObject* piece, const btVector3& local_point, const btVector3& normal_world,
                   double depth) {
  const int ends = joined_ends(piece);
  btTransform identity;
  identity.setIdentity();
  btVector3 lo, hi;  // the piece's own bounds, margin included
  piece->getCollisionShape()->getAabb(identity, lo, hi);
  const btVector3 n = piece->getWorldTransform().getBasis().transpose() * normal_world;
  if (!(std::abs(n.x()) > std::abs(n.y()) && std::abs(n.x()) > std::abs(n.z()))) return false;
  // [m] the point lies on the end face, within the margins and the
  // overlap: a part sunk d into the pieces' face (a wheel in the groove it
  // crushed) overlaps the next piece through its end face by up to d along
  // the length before Bullet's normal turns to the face.
  const double tolerance = 0.01 + 1.5 * std::max(0.0, depth);
  return ((ends & kLowEnd) && local_point.x() < lo.x() + tolerance) ||
         ((ends & kHighEnd) && local_point.x() > hi.x() - tolerance);
}

// Bullet's broadphase keeps a pair while the pair's fattened bounding boxes
// overlap (a 5 cm margin and more), and the bounding boxes of the wheels'
// cylinders reach 7 cm below their flanges: a wheelset running on its
// rails stays paired with every clamp and sleeper under it, and its
// compound algorithm walks its children against them every step only to
// find them apart (36 pairs a step for the wagon, 450 for the freight
// train). A pair that holds no manifold and that either has tight bounding
// boxes (the proxies' own, the contact threshold included) apart, or that
// the world says cannot touch, is skipped: processing it would create no
// manifold (a child's convex test that found the shapes apart keeps
// none) and destroy none, so it would change nothing. A pair is processed
// once before it is ever skipped, as before. A pair skipped because it
// cannot touch while it lasts is marked (in the pair's own spare field,
// which Bullet's hashed pair cache carries along and never reads) and
// skipped from then on without a look at its objects: left unprocessed,
// its manifolds stay as empty as they were.
constexpr int kIdleWhilePaired = 1;  // btBroadphasePair::m_internalTmpValue

bool skip_idle_pair(btBroadphasePair& pair, const SeamlessDispatcher& d) {
  if (!pair.m_algorithm) return false;
  if (pair.m_internalTmpValue == kIdleWhilePaired) return true;
  const btBroadphaseProxy* a = pair.m_pProxy0;
  const btBroadphaseProxy* b = pair.m_pProxy1;
  const auto* oa = static_cast<const btCollisionObject*>(a->m_clientObject);
  const auto* ob = static_cast<const btCollisionObject*>(b->m_clientObject);
  using Reach = SeamlessDispatcher::Reach;
  const bool apart = !TestAabbAgainstAabb2(a->m_aabbMin, a->m_aabbMax, b->m_aabbMin, b->m_aabbMax);
  const Reach reach = d.reach ? d.reach(oa, ob) : Reach::may_touch;
  if (!apart && reach == Reach::may_touch) return false;
  btManifoldArray& manifolds = d.idle_manifolds;
  manifolds.resize(0);
  pair.m_algorithm->getAllContactManifolds(manifolds);
  bool idle = manifolds.size() == 0;
  if (d.idle_when_empty) {
    idle = true;
    for (int i = 0; i < manifolds.size() && idle; ++i) idle = manifolds[i]->getNumContacts() == 0;
  }
  if (idle && reach == Reach::cannot_touch_while_paired) pair.m_internalTmpValue = kIdleWhilePaired;
  return idle;
}

void near_callback(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info) {
  const auto& d = static_cast<const SeamlessDispatcher&>(dispatcher);
  if (skip_idle_pair(pair, d) || (d.nothing_to_do && d.nothing_to_do(pair))) return;
  btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
}

}  // namespace

SeamlessDispatcher::SeamlessDispatcher(btCollisionConfiguration* config) : btCollisionDispatcher(config) {
  setNearCallback(near_callback);
}

void mark_joined_ends(btCollisionObject& piece, bool low_x_end, bool high_x_end) {
  piece.setUserIndex3(joined_ends(&piece) | (low_x_end ? kLowEnd : 0) | (high_x_end ? kHighEnd : 0));
}

std::array<bool, 2> ends_joined(const btCollisionObject& piece) {
  return {(joined_ends(&piece) & kLowEnd) != 0, (joined_ends(&piece) & kHighEnd) != 0};
}

void SeamlessDispatcher::dispatchAllCollisionPairs(btOverlappingPairCache* pairs, const btDispatcherInfo& info,
                                                   btDispatcher* dispatcher) {
  btCollisionDispatcher::dispatchAllCollisionPairs(pairs, info, dispatcher);
  if (own_pairs) own_pairs(info);
  for (int i = 0; i < getNumManifolds(); ++i) {
    btPersistentManifold* m = getManifoldByIndexInternal(i);
    const bool box0 = joined_ends(m->getBody0()) != 0, box1 = joined_ends(m->getBody1()) != 0;
    if (!box0 && !box1) continue;
    for (int c = m->getNumContacts() - 1; c >= 0; --c) {
      const btManifoldPoint& p = m->getContactPoint(c);
      const double depth = -double(p.getDistance());
      if ((box0 && on_joined_end(m->getBody0(), p.m_localPointA, p.m_normalWorldOnB, depth)) ||
          (box1 && on_joined_end(m->getBody1(), p.m_localPointB, p.m_normalWorldOnB, depth)))
        m->removeContactPoint(c);
    }
  }
  if (after_narrow_phase) after_narrow_phase();
}

}  // namespace derail
