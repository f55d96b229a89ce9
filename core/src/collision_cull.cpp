#include "collision_cull.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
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

// The contact of the cylinder's side on the box's edge `k` (parallel to
// axis k, where the faces turned towards the cylinder's centre meet), when
// it certainly is that contact: the common perpendicular of the edge and
// the cylinder's axis meets the edge within its length, points out of the
// box between the edge's two faces, and meets the side (not an end disk)
// of the cylinder, which the edge's rounded point enters no deeper than
// its distance to the ends. The distance along it is then exact: its plane
// through the edge supports the box and touches the cylinder's side (apart),
// and a point of the box lies that deep inside the cylinder (penetrating).
std::optional<FaceContact> edge_contact(int k, const Eigen::Vector3d& box_core, double box_margin,
                                        const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double radius,
                                        double half_height, double cylinder_margin) {
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  Eigen::Vector3d side = Eigen::Vector3d::Zero();
  side[i] = centre[i] >= 0 ? 1.0 : -1.0;
  side[j] = centre[j] >= 0 ? 1.0 : -1.0;
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();  // the edge's middle
  mid[i] = side[i] * box_core[i];
  mid[j] = side[j] * box_core[j];
  // Closest points of the edge's line (mid + t e_k) and the axis (centre + s axis).
  const Eigen::Vector3d r = mid - centre;
  const double b = axis[k], d = r[k], e = axis.dot(r);
  const double denom = 1 - b * b;
  double t = denom > 1e-12 ? (b * e - d) / denom : -d;  // parallel: across from the centre
  if (!(std::abs(t) <= box_core[k])) {
    if (denom > 1e-12) return std::nullopt;
    t = std::clamp(t, -box_core[k], box_core[k]);
  }
  const double s = e + t * b;
  Eigen::Vector3d on_edge = mid;
  on_edge[k] += t;
  const Eigen::Vector3d to_axis = centre + s * axis - on_edge;
  const double gap = to_axis.norm();
  if (!(gap > 1e-9)) return std::nullopt;
  const Eigen::Vector3d n = to_axis / gap;
  if (n[i] * side[i] < 0 || n[j] * side[j] < 0) return std::nullopt;
  const double distance = gap - radius - cylinder_margin - box_margin;
  if (distance >= 0) {
    if (std::abs(s) > half_height) return std::nullopt;
  } else {
    const double radial = gap - box_margin;  // the rounded edge's point from the axis
    if (radial < 0) return std::nullopt;
    const double axial = (on_edge + box_margin * n - centre).dot(axis);
    if (std::abs(axial) > half_height - std::max(0.0, radius - radial)) return std::nullopt;
  }
  FaceContact c;
  c.feature = FaceContact::Feature::edge;
  c.distance = distance;
  c.normal = n;
  c.on_box = on_edge + box_margin * n;
  return c;
}

// The contact of an end disk's rim on the box's edge `k` (as above), when
// the two cores are apart and it certainly is that contact: the rim's
// point nearest the edge's line (Newton on the rim angle) and its foot on
// the edge, inside the edge's length, are joined by a direction that points
// out of the box between the edge's two faces and out of the cylinder
// between its end face and its side at that point. The plane across that
// direction then supports both cores, so their distance is exact, and the
// rounded shapes' distance is that less both margins.
std::optional<FaceContact> rim_edge_contact(int k, const Eigen::Vector3d& box_core, double box_margin,
                                            const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                            double radius, double half_height, double cylinder_margin) {
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  Eigen::Vector3d side = Eigen::Vector3d::Zero(), mid = Eigen::Vector3d::Zero();
  side[i] = centre[i] >= 0 ? 1.0 : -1.0;
  side[j] = centre[j] >= 0 ? 1.0 : -1.0;
  mid[i] = side[i] * box_core[i];
  mid[j] = side[j] * box_core[j];
  const double end = (mid - centre).dot(axis) >= 0 ? 1.0 : -1.0;  // the end disk towards the edge
  const Eigen::Vector3d rim_centre = centre + end * half_height * axis;
  // An orthonormal pair across the axis.
  const Eigen::Vector3d u = (std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY())
                                .cross(axis)
                                .normalized();
  const Eigen::Vector3d v = axis.cross(u);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[k] = 1;
  // Start from the rim's point towards the line's nearest point.
  Eigen::Vector3d to_line = mid + e * (rim_centre - mid)[k] - rim_centre;
  to_line -= to_line.dot(axis) * axis;
  if (!(to_line.norm() > 1e-9)) return std::nullopt;
  double theta = std::atan2(to_line.dot(v), to_line.dot(u));
  Eigen::Vector3d p, w;
  double g = 0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    const Eigen::Vector3d radial = std::cos(theta) * u + std::sin(theta) * v;
    const Eigen::Vector3d tangent = -std::sin(theta) * u + std::cos(theta) * v;
    p = rim_centre + radius * radial;
    w = p - mid;
    const Eigen::Vector3d dp = radius * tangent, ddp = -radius * radial;
    g = w.dot(dp) - w[k] * dp[k];
    const double dg = dp.dot(dp) + w.dot(ddp) - dp[k] * dp[k] - w[k] * ddp[k];
    if (!(dg > 0)) return std::nullopt;  // not at a minimum of the distance
    theta -= g / dg;
  }
  const Eigen::Vector3d radial = std::cos(theta) * u + std::sin(theta) * v;
  p = rim_centre + radius * radial;
  const double t = (p - mid)[k];
  if (!(std::abs(t) <= box_core[k])) return std::nullopt;
  Eigen::Vector3d on_edge = mid;
  on_edge[k] += t;
  const Eigen::Vector3d between = p - on_edge;
  const double gap = between.norm();
  if (!(gap > 1e-9)) return std::nullopt;
  const Eigen::Vector3d n = between / gap;
  const Eigen::Vector3d tangent = -std::sin(theta) * u + std::cos(theta) * v;
  // Stationary on the rim, out of the box's edge, and -n in the rim point's
  // normal cone (the end face's normal and the side's, both outward).
  if (std::abs(n.dot(tangent)) > 1e-9 || n[i] * side[i] < 0 || n[j] * side[j] < 0) return std::nullopt;
  if (-n.dot(end * axis) < 0 || -n.dot(radial) < 0) return std::nullopt;
  FaceContact c;
  c.feature = FaceContact::Feature::rim_on_edge;
  c.distance = gap - cylinder_margin - box_margin;
  c.normal = n;
  c.on_box = on_edge + box_margin * n;
  return c;
}

}  // namespace

std::optional<FaceContact> cylinder_box_face_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                     const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                     double radius, double half_height, double cylinder_margin) {
  for (int i = 0; i < 3; ++i) {
    // The face turned towards the cylinder's centre, and the cylinder's
    // point furthest towards it (Bullet's support mapping: an end disk's
    // rim, the +axis end on a tie; the disk's centre when the face is
    // parallel to it, where every point of the disk is as deep).
    const double side = centre[i] >= 0 ? 1.0 : -1.0;
    Eigen::Vector3d towards = Eigen::Vector3d::Zero();
    towards[i] = -side;
    const double along = towards.dot(axis);
    const Eigen::Vector3d radial = towards - along * axis;
    const double radial_norm = radial.norm();
    Eigen::Vector3d p = centre + (along >= 0 ? half_height : -half_height) * axis + cylinder_margin * towards;
    if (radial_norm > 1e-12) p += radius * radial / radial_norm;
    // Beyond the box's mid-plane the face is not the way out.
    if (!(side * p[i] > 0)) continue;
    const double face = box_core[i] + box_margin;
    const double distance = side * p[i] - face;
    // Inside the box by d (d > the margin: inside the core by d - margin),
    // p is at least d from every other face when it lies that far within
    // the flat part's edges: every way out is at least d long, and the one
    // along the normal is d. Apart by g, the face's plane separates the
    // shapes and p's foot on the flat part is g away.
    const double inset = std::max(0.0, -distance - box_margin);
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (std::abs(p[j]) > box_core[j] - inset || std::abs(p[k]) > box_core[k] - inset) continue;
    FaceContact c;
    c.distance = distance;
    c.normal = Eigen::Vector3d::Zero();
    c.normal[i] = side;
    c.on_box = p;
    c.on_box[i] = side * face;
    return c;
  }
  for (int k = 0; k < 3; ++k)
    if (auto c = edge_contact(k, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin)) return c;
  for (int k = 0; k < 3; ++k)
    if (auto c = rim_edge_contact(k, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
      return c;
  return std::nullopt;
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

// How far apart a plane across the world direction `u` holds the cylinder
// (beyond it) and the convex hull (behind it), margins included: the
// cylinder's lowest point along u less the hull's highest. Greater than a
// gap, it proves the shapes at least that far apart.
double separation_along(const btVector3& u, const btCollisionObjectWrapper* cyl,
                        const btCollisionObjectWrapper* hull) {
  const auto* c = static_cast<const btCylinderShape*>(cyl->getCollisionShape());
  const int up = c->getUpAxis();
  const btVector3& core = c->getHalfExtentsWithoutMargin();
  const btTransform& tc = cyl->getWorldTransform();
  const double along = u.dot(tc.getBasis().getColumn(up));
  const double lowest = u.dot(tc.getOrigin()) - core[(up + 1) % 3] * std::sqrt(std::max(0.0, 1 - along * along)) -
                        core[up] * std::abs(along) - c->getMargin();
  const auto* h = static_cast<const btConvexHullShape*>(hull->getCollisionShape());
  const btTransform& th = hull->getWorldTransform();
  const btVector3 local = u * th.getBasis();  // the direction in the hull's frame
  double highest = -INFINITY;
  for (int i = 0; i < h->getNumPoints(); ++i) highest = std::max(highest, double(local.dot(h->getScaledPoint(i))));
  return lowest - (highest + u.dot(th.getOrigin()) + h->getMargin());
}

// Whether a cylinder and a convex hull (a rail head, 5 m of 60E1 extruded)
// are more than `gap` apart, by a plane across one of a few directions: the
// one that proved it last time for this pair (`last`, updated), the
// cylinder's radial direction from the hull's middle, and the hull's own
// vertical and lateral. The hull's bounding box, which apart() tests,
// stands off its rounded gauge corner; a wheel near the corner is not apart
// from the box, but is from the hull.
bool hull_apart(const btCollisionObjectWrapper* cyl, const btCollisionObjectWrapper* hull, double gap,
                btVector3& last) {
  if (hull->getCollisionShape()->getShapeType() != CONVEX_HULL_SHAPE_PROXYTYPE) return false;
  if (!last.fuzzyZero() && separation_along(last, cyl, hull) > gap) return true;
  const auto* c = static_cast<const btCylinderShape*>(cyl->getCollisionShape());
  const btVector3 axis = cyl->getWorldTransform().getBasis().getColumn(c->getUpAxis());
  btVector3 lo, hi;
  hull->getCollisionShape()->getAabb(hull->getWorldTransform(), lo, hi);
  btVector3 radial = cyl->getWorldTransform().getOrigin() - (lo + hi) * 0.5;
  radial -= axis * radial.dot(axis);
  const btMatrix3x3& basis = hull->getWorldTransform().getBasis();
  const btVector3 towards = cyl->getWorldTransform().getOrigin() - hull->getWorldTransform().getOrigin();
  btVector3 candidates[3] = {radial, basis.getColumn(2), basis.getColumn(1)};
  for (btVector3& u : candidates) {
    if (u.length2() < 1e-24) continue;
    u.normalize();
    if (u.dot(towards) < 0) u = -u;
    if (separation_along(u, cyl, hull) > gap) {
      last = u;
      return true;
    }
  }
  return false;
}

// The contact of a cylinder on a box's face or edge in closed form
// (cylinder_box_face_contact), given to the pair's manifold as GJK's would
// be: the point within Bullet's distance threshold is added, then the
// manifold's points refreshed. False when GJK must decide.
bool add_face_contact(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b, bool a_is_cylinder,
                      btPersistentManifold* manifold, btManifoldResult* result) {
  const btCollisionObjectWrapper* cyl = a_is_cylinder ? a : b;
  const btCollisionObjectWrapper* box = a_is_cylinder ? b : a;
  if (box->getCollisionShape()->getShapeType() != BOX_SHAPE_PROXYTYPE) return false;
  const auto* cs = static_cast<const btCylinderShape*>(cyl->getCollisionShape());
  const auto* bs = static_cast<const btBoxShape*>(box->getCollisionShape());
  const int up = cs->getUpAxis();
  const btVector3& core = cs->getHalfExtentsWithoutMargin();
  const btTransform rel = box->getWorldTransform().inverseTimes(cyl->getWorldTransform());
  const btVector3 axis = rel.getBasis().getColumn(up);
  const btVector3& box_core = bs->getHalfExtentsWithoutMargin();
  const std::optional<FaceContact> c = cylinder_box_face_contact(
      Eigen::Vector3d(box_core.x(), box_core.y(), box_core.z()), bs->getMargin(),
      Eigen::Vector3d(rel.getOrigin().x(), rel.getOrigin().y(), rel.getOrigin().z()),
      Eigen::Vector3d(axis.x(), axis.y(), axis.z()), core[(up + 1) % 3], core[up], cs->getMargin());
  if (!c) return false;
  const btTransform& to_world = box->getWorldTransform();
  const btVector3 n = to_world.getBasis() * btVector3(c->normal.x(), c->normal.y(), c->normal.z());
  const btVector3 on_box = to_world * btVector3(c->on_box.x(), c->on_box.y(), c->on_box.z());
  // Bullet's convention: the normal on B points towards A, the point is B's.
  const btVector3 normal_on_b = a_is_cylinder ? n : -n;
  const btVector3 point_on_b = a_is_cylinder ? on_box : on_box + n * c->distance;
  result->setPersistentManifold(manifold);
  const double threshold = cs->getMargin() + bs->getMargin() + manifold->getContactBreakingThreshold() +
                           result->m_closestPointDistanceThreshold;
  if (c->distance < threshold) result->addContactPoint(normal_on_b, point_on_b, c->distance);
  result->refreshContactPoints();
  return true;
}

class CulledConvexAlgorithm : public btConvexConvexAlgorithm {
 public:
  using btConvexConvexAlgorithm::btConvexConvexAlgorithm;
  bool face_contacts_ = false;  // simulation.narrow_phase: closed_form

  void processCollision(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    // 1 mm more than Bullet's own threshold: a pair it skips has no point
    // that GJK would have kept.
    if (gap_ < 0) gap_ = breaking_threshold(a, b) + 0.001;
    const double gap = gap_ + result->m_closestPointDistanceThreshold;
    const bool a_is_cylinder = a->getCollisionShape()->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
    const btCollisionObjectWrapper* cyl = a_is_cylinder ? a : b;
    const btCollisionObjectWrapper* other = a_is_cylinder ? b : a;
    if (apart(cyl, other, gap) || (getManifold() && hull_apart(cyl, other, gap, separating_axis_))) {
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
    // A face's or an edge's contact in closed form once the pair has its
    // manifold (the first contact goes through GJK, which makes it).
    if (face_contacts_) {
      btManifoldArray manifolds;
      getAllContactManifolds(manifolds);
      if (manifolds.size() == 1 && add_face_contact(a, b, a_is_cylinder, manifolds[0], result)) return;
    }
    btConvexConvexAlgorithm::processCollision(a, b, info, result);
  }

 private:
  double gap_ = -1;  // the pair's breaking threshold + 1 mm, once known
  btVector3 separating_axis_{0, 0, 0};  // the direction that last proved a hull apart
};

struct CulledCreateFunc : public btCollisionAlgorithmCreateFunc {
  btConvexPenetrationDepthSolver* solver = nullptr;
  bool face_contacts = false;
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* a,
                                                 const btCollisionObjectWrapper* b) override {
    // Bullet's defaults for convex pairs: no perturbation.
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(CulledConvexAlgorithm));
    auto* algorithm = new (mem) CulledConvexAlgorithm(ci.m_manifold, ci, a, b, solver, 0, 3);
    algorithm->face_contacts_ = face_contacts;
    return algorithm;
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

void CollisionCull::install(btCollisionDispatcher& dispatcher, bool closed_form) {
  impl_->create.face_contacts = closed_form;
  for (int other : {BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE}) {
    dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, other, &impl_->create);
    dispatcher.registerCollisionCreateFunc(other, CYLINDER_SHAPE_PROXYTYPE, &impl_->create);
  }
}

}  // namespace derail
