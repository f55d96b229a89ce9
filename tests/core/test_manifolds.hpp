// Two collision worlds' contacts compared bit for bit: the check of the
// tests that hold a cheaper path to Bullet's own (test_face_contact.cpp,
// test_seam_filter.cpp).
#pragma once

#include <gtest/gtest.h>

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace derail::test {

// Whether two dispatchers hold the same manifolds in the same order, with
// the same points bit for bit (distance, point on B, normal, the child
// indices of a compound); counts their points into `points`.
inline ::testing::AssertionResult same_manifolds(const btCollisionDispatcher& a, const btCollisionDispatcher& b,
                                                 int* points) {
  if (a.getNumManifolds() != b.getNumManifolds())
    return ::testing::AssertionFailure() << a.getNumManifolds() << " against " << b.getNumManifolds() << " manifolds";
  for (int m = 0; m < a.getNumManifolds(); ++m) {
    const btPersistentManifold* p = a.getManifoldByIndexInternal(m);
    const btPersistentManifold* c = b.getManifoldByIndexInternal(m);
    if (p->getNumContacts() != c->getNumContacts())
      return ::testing::AssertionFailure() << "manifold " << m << ": " << p->getNumContacts() << " against "
                                           << c->getNumContacts() << " points";
    *points += p->getNumContacts();
    for (int k = 0; k < p->getNumContacts(); ++k) {
      const btManifoldPoint &x = p->getContactPoint(k), &y = c->getContactPoint(k);
      if (x.getDistance() != y.getDistance() || x.m_positionWorldOnB != y.m_positionWorldOnB ||
          x.m_normalWorldOnB != y.m_normalWorldOnB || x.m_index0 != y.m_index0 || x.m_index1 != y.m_index1)
        return ::testing::AssertionFailure() << "manifold " << m << ", point " << k << " differs";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace derail::test
