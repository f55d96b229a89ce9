// Bullet's own GJK and EPA on two convex shapes: the reference the
// closed-form contacts are tested against (test_face_contact.cpp,
// test_prism_contact.cpp).
#pragma once

#include <Eigen/Core>

#include <BulletCollision/CollisionShapes/btConvexShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

namespace derail::test {

// The signed distance of shape `a`, posed by (rotation, origin) in b's
// frame, from shape `b` at the identity, and the normal on b (towards a);
// false when GJK gives no result.
inline bool bullet_signed_distance(const btConvexShape& a, const Eigen::Matrix3d& rotation,
                                   const Eigen::Vector3d& origin, const btConvexShape& b, double* distance,
                                   Eigen::Vector3d* normal) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(&a, &b, &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  btMatrix3x3 basis;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) basis[r][k] = rotation(r, k);
  input.m_transformA = btTransform(basis, btVector3(origin.x(), origin.y(), origin.z()));
  input.m_transformB.setIdentity();
  input.m_maximumDistanceSquared = 1e6;
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  if (!out.m_hasResult) return false;
  *distance = out.m_distance;
  const btVector3& n = out.m_normalOnBInWorld;
  *normal = Eigen::Vector3d(n.x(), n.y(), n.z());
  return true;
}

}  // namespace derail::test
