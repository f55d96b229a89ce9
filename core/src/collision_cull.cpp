#include "collision_cull.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>

namespace derail {

namespace {

// Whether the parallelogram-sum (zonotope) c + sum t_j a_j, |t_j| <= 1, the
// outline of a box projected onto a plane, stays further than `reach` from
// the origin. Separating-axis test of a disk against a convex polygon: the
// polygon's edge normals (those of the a_j) and the axis towards its vertex
// nearest the disk's centre; exact.
bool zonotope_apart(const Eigen::Vector2d& c, const std::array<Eigen::Vector2d, 3>& a, double reach) {
  auto separated_along = [&](const Eigen::Vector2d& u) {
    const double spread = std::abs(a[0].dot(u)) + std::abs(a[1].dot(u)) + std::abs(a[2].dot(u));
    return std::abs(c.dot(u)) - spread > reach;
  };
  for (const Eigen::Vector2d& aj : a) {
    const double len = aj.norm();
    if (len > 1e-12 && separated_along(Eigen::Vector2d(-aj.y(), aj.x()) / len)) return true;
  }
  Eigen::Vector2d nearest = c;
  double best = INFINITY;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2d v = c + ((i & 1) ? a[0] : -a[0]) + ((i & 2) ? a[1] : -a[1]) +
                              ((i & 4) ? a[2] : -a[2]);
    if (v.squaredNorm() < best) best = v.squaredNorm(), nearest = v;
  }
  const double d = nearest.norm();
  return d > 1e-12 && separated_along(nearest / d);
}

}  // namespace

bool cylinder_box_apart(double r, double h, const Eigen::Vector3d& centre,
                        const Eigen::Matrix3d& axes, double gap) {
  const double along = axes.row(1).cwiseAbs().sum();
  if (centre.y() - along > h + gap || centre.y() + along < -h - gap) return true;
  // The projected box within its bounding circle, then its outline.
  const Eigen::Vector2d c2(centre.x(), centre.z());
  const double spread = axes.row(0).norm() + axes.row(2).norm();
  const double reach = r + gap;
  if (c2.norm() - spread > reach) return true;
  if (c2.norm() + spread <= reach) return false;
  return zonotope_apart(c2, {Eigen::Vector2d(axes(0, 0), axes(2, 0)), Eigen::Vector2d(axes(0, 1), axes(2, 1)),
                             Eigen::Vector2d(axes(0, 2), axes(2, 2))},
                        reach);
}

namespace {

// Bullet keeps a contact point while the shapes (margins included) are
// closer than the manifold's breaking threshold: the smaller of the two
// objects' shapes' (btCollisionDispatcher::getNewManifold).
double breaking_threshold(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b) {
  const btCollisionShape* sa = a->getCollisionObject()->getCollisionShape();
  const btCollisionShape* sb = b->getCollisionObject()->getCollisionShape();
  return std::min(sa->getContactBreakingThreshold(gContactBreakingThreshold),
                  sb->getContactBreakingThreshold(gContactBreakingThreshold));
}

// Whether the cylinder of `cyl` and the other shape (its local bounding box,
// margins included) are more than `gap` apart.
bool apart(const btCollisionObjectWrapper* cyl, const btCollisionObjectWrapper* other, double gap) {
  const auto* c = static_cast<const btCylinderShape*>(cyl->getCollisionShape());
  const int up = c->getUpAxis();
  const btVector3 he = c->getHalfExtentsWithMargin();
  const double h = he[up];
  const double r = he[(up + 1) % 3];
  btVector3 lo, hi;
  btTransform identity;
  identity.setIdentity();
  other->getCollisionShape()->getAabb(identity, lo, hi);
  // The other shape's box in the cylinder's frame, axes permuted so that the
  // cylinder's axis is y.
  const btTransform rel = cyl->getWorldTransform().inverseTimes(other->getWorldTransform());
  const btVector3 mid = rel * ((lo + hi) * 0.5);
  const btVector3 half = (hi - lo) * 0.5;
  const int perm[3] = {(up + 2) % 3, up, (up + 1) % 3};  // x, y (axis), z of the test
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;
  for (int row = 0; row < 3; ++row) {
    centre[row] = mid[perm[row]];
    for (int col = 0; col < 3; ++col) axes(row, col) = rel.getBasis()[perm[row]][col] * half[col];
  }
  return cylinder_box_apart(r, h, centre, axes, gap);
}

class CulledConvexAlgorithm : public btConvexConvexAlgorithm {
 public:
  using btConvexConvexAlgorithm::btConvexConvexAlgorithm;

  void processCollision(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    // 1 mm more than Bullet's own threshold: a pair it skips has no point
    // that GJK would have kept.
    if (gap_ < 0) gap_ = breaking_threshold(a, b) + 0.001;
    const double gap = gap_ + result->m_closestPointDistanceThreshold;
    const bool a_is_cylinder = a->getCollisionShape()->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
    if (a_is_cylinder ? apart(a, b, gap) : apart(b, a, gap)) {
      // What Bullet does when GJK finds the shapes apart: drop the old points.
      btManifoldArray manifolds;
      getAllContactManifolds(manifolds);
      for (int i = 0; i < manifolds.size(); ++i) {
        if (manifolds[i]->getNumContacts() == 0) continue;
        result->setPersistentManifold(manifolds[i]);
        result->refreshContactPoints();
      }
      return;
    }
    btConvexConvexAlgorithm::processCollision(a, b, info, result);
  }

 private:
  double gap_ = -1;  // the pair's breaking threshold + 1 mm, once known
};

struct CulledCreateFunc : public btCollisionAlgorithmCreateFunc {
  btConvexPenetrationDepthSolver* solver = nullptr;
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* a,
                                                 const btCollisionObjectWrapper* b) override {
    // Bullet's defaults for convex pairs: no perturbation.
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CulledConvexAlgorithm));
    return new (mem) CulledConvexAlgorithm(ci.m_manifold, ci, a, b, solver, 0, 3);
  }
};

}  // namespace

struct CollisionCull::Impl {
  btGjkEpaPenetrationDepthSolver solver;  // as btDefaultCollisionConfiguration's
  CulledCreateFunc create;
};

CollisionCull::CollisionCull() : impl_(std::make_unique<Impl>()) {
  impl_->create.solver = &impl_->solver;
}

CollisionCull::~CollisionCull() = default;

void CollisionCull::install(btCollisionDispatcher& dispatcher) {
  for (int other : {BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE}) {
    dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, other, &impl_->create);
    dispatcher.registerCollisionCreateFunc(other, CYLINDER_SHAPE_PROXYTYPE, &impl_->create);
  }
}

}  // namespace derail
