#include "collision_cull.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <typeinfo>
#include <unordered_map>
#include <utility>
#include <vector>

#include "derail/cylinder_contact.hpp"
#include "seam_filter.hpp"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionDispatch/btCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <LinearMath/btPoolAllocator.h>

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

// A convex hull that is a prism along its x, as world_build.cpp makes a
// rail head (the same points at both ends): the convex polygon of its
// points across x, counter-clockwise in (y, z), and its half length.
struct Prism {
  ConvexPolygon polygon;
  double half_length = 0;
};

std::optional<Prism> prism_of(const btConvexHullShape& hull) {
  const int n = hull.getNumPoints();
  if (n < 6) return std::nullopt;
  const double half_length = std::abs(double(hull.getScaledPoint(0).x()));
  std::vector<Eigen::Vector2d> ends[2];
  for (int i = 0; i < n; ++i) {
    const btVector3 p = hull.getScaledPoint(i);
    if (double(p.x()) != -half_length && double(p.x()) != half_length) return std::nullopt;
    ends[p.x() > 0 ? 1 : 0].push_back({p.y(), p.z()});
  }
  auto before = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  for (auto& end : ends) std::sort(end.begin(), end.end(), before);
  if (!(half_length > 0) || ends[0] != ends[1]) return std::nullopt;
  // Andrew's monotone chain: the lower chain, then the upper, strict turns.
  const std::vector<Eigen::Vector2d>& pts = ends[0];
  auto turn = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t floor = h.size();
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector2d& p = pass == 0 ? pts[k] : pts[pts.size() - 1 - k];
      while (h.size() >= floor + 2 && turn(h[h.size() - 2], h.back(), p) <= 0) h.pop_back();
      h.push_back(p);
    }
    h.pop_back();  // the chain's last point starts the other chain
  }
  if (h.size() < 3) return std::nullopt;
  return Prism{ConvexPolygon(std::move(h)), half_length};
}

// A cylinder shape's core posed in the other shape's frame, as the closed
// forms take it.
struct CylinderCore {
  Eigen::Vector3d centre, axis;
  double radius, half_height, margin;
};
CylinderCore cylinder_in(const btCollisionObjectWrapper* cyl, const btCollisionObjectWrapper* other) {
  const auto* cs = static_cast<const btCylinderShape*>(cyl->getCollisionShape());
  const int up = cs->getUpAxis();
  const btVector3& core = cs->getHalfExtentsWithoutMargin();
  const btTransform rel = other->getWorldTransform().inverseTimes(cyl->getWorldTransform());
  const btVector3 axis = rel.getBasis().getColumn(up);
  return {Eigen::Vector3d(rel.getOrigin().x(), rel.getOrigin().y(), rel.getOrigin().z()),
          Eigen::Vector3d(axis.x(), axis.y(), axis.z()), core[(up + 1) % 3], core[up], cs->getMargin()};
}

// The contact of a cylinder on a box, or on a rail head's prism, in closed
// form (cylinder_box_contact, cylinder_prism_contact), given to the pair's
// manifold as GJK's would be: the point within Bullet's distance threshold
// is added, then the manifold's points refreshed. False when GJK must
// decide. `last_normal` keeps the contact's normal in the other shape's
// frame (plane_apart's next direction), `last_step` which step of the box's
// closed form gave it (tried first next time).
bool add_closed_form_contact(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b, bool a_is_cylinder,
                             const Prism* prism, btPersistentManifold* manifold, btManifoldResult* result,
                             std::optional<Eigen::Vector3d>& last_normal, CylinderBoxStep& last_step) {
  const btCollisionObjectWrapper* cyl = a_is_cylinder ? a : b;
  const btCollisionObjectWrapper* other = a_is_cylinder ? b : a;
  const int type = other->getCollisionShape()->getShapeType();
  if (type != BOX_SHAPE_PROXYTYPE && !(type == CONVEX_HULL_SHAPE_PROXYTYPE && prism)) return false;
  const double other_margin = other->getCollisionShape()->getMargin();
  const CylinderCore k = cylinder_in(cyl, other);
  std::optional<CylinderBoxContact> c;
  if (type == BOX_SHAPE_PROXYTYPE) {
    const btVector3& box_core = static_cast<const btBoxShape*>(other->getCollisionShape())->getHalfExtentsWithoutMargin();
    c = cylinder_box_contact(Eigen::Vector3d(box_core.x(), box_core.y(), box_core.z()), other_margin, k.centre, k.axis,
                             k.radius, k.half_height, k.margin, &last_step);
  } else {
    c = cylinder_prism_contact(prism->polygon, prism->half_length, ends_joined(*other->getCollisionObject()),
                               other_margin, k.centre, k.axis, k.radius, k.half_height, k.margin);
  }
  if (c && std::isfinite(c->distance)) last_normal = c->normal;
  if (!c) return false;
  result->setPersistentManifold(manifold);
  const double threshold = k.margin + other_margin + manifold->getContactBreakingThreshold() +
                           result->m_closestPointDistanceThreshold;
  if (c->distance < threshold) {  // (a rail head's point beyond a joined end is +infinity away: the next piece's)
    const btTransform& to_world = other->getWorldTransform();
    const btVector3 n = to_world.getBasis() * btVector3(c->normal.x(), c->normal.y(), c->normal.z());
    const btVector3 on_other = to_world * btVector3(c->on_box.x(), c->on_box.y(), c->on_box.z());
    // Bullet's convention: the normal on B points towards A, the point is B's.
    const btVector3 normal_on_b = a_is_cylinder ? n : -n;
    const btVector3 point_on_b = a_is_cylinder ? on_other : on_other + n * c->distance;
    result->addContactPoint(normal_on_b, point_on_b, c->distance);
  }
  result->refreshContactPoints();
  return true;
}

// Whether a cylinder stands more than `gap` off a box or a rail head's
// prism (margins included) across `u`, a direction in the other shape's
// frame: the closed form's last normal for the pair, which stays a
// separating direction while a wheel runs beside a head or clear over a
// sleeper.
bool plane_apart(const btCollisionObjectWrapper* cyl, const btCollisionObjectWrapper* other, const Prism* prism,
                 const Eigen::Vector3d& u, double gap) {
  const CylinderCore k = cylinder_in(cyl, other);
  const double margin = other->getCollisionShape()->getMargin();
  if (prism)
    return cylinder_prism_separation(prism->polygon, margin, {u.y(), u.z()}, k.centre, k.axis, k.radius,
                                     k.half_height, k.margin) > gap;
  const btVector3& box = static_cast<const btBoxShape*>(other->getCollisionShape())->getHalfExtentsWithoutMargin();
  return cylinder_box_separation(Eigen::Vector3d(box.x(), box.y(), box.z()), margin, u, k.centre, k.axis, k.radius,
                                 k.half_height, k.margin) > gap;
}

class CulledConvexAlgorithm : public btConvexConvexAlgorithm {
 public:
  using btConvexConvexAlgorithm::btConvexConvexAlgorithm;
  // The pair's manifold when this algorithm made it (closed_form: at once,
  // so that the first contact too is found in closed form; Bullet's own
  // algorithm makes its manifold at its first GJK and owns it).
  btPersistentManifold* own_manifold_ = nullptr;
  const Prism* prism_ = nullptr;  // closed_form: the rail head's prism, when the other shape is one
  ~CulledConvexAlgorithm() override {
    if (own_manifold_) m_dispatcher->releaseManifold(own_manifold_);
  }
  // Bullet's lists only the manifold it owns.
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (own_manifold_)
      manifolds.push_back(own_manifold_);
    else
      btConvexConvexAlgorithm::getAllContactManifolds(manifolds);
  }

  void processCollision(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    // 1 mm more than Bullet's own threshold: a pair it skips has no point
    // that GJK would have kept.
    if (gap_ < 0) gap_ = breaking_threshold(a, b) + 0.001;
    const double gap = gap_ + result->m_closestPointDistanceThreshold;
    const bool a_is_cylinder = a->getCollisionShape()->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
    const btCollisionObjectWrapper* cyl = a_is_cylinder ? a : b;
    const btCollisionObjectWrapper* other = a_is_cylinder ? b : a;
    // First the plane across the closed form's last normal, the cheapest
    // proof. A rail head's prism in closed form needs no hull test: its
    // own answer there is as exact, and cheaper.
    if ((last_normal_ && plane_apart(cyl, other, prism_, *last_normal_, gap)) || apart(cyl, other, gap) ||
        (getManifold() && !prism_ && hull_apart(cyl, other, gap, separating_axis_))) {
      // What Bullet does when GJK finds the shapes apart: drop the old points.
      static thread_local btManifoldArray manifolds;  // kept: no allocation per call
      manifolds.resize(0);
      getAllContactManifolds(manifolds);
      for (int i = 0; i < manifolds.size(); ++i) {
        if (manifolds[i]->getNumContacts() == 0) continue;
        result->setPersistentManifold(manifolds[i]);
        result->refreshContactPoints();
      }
      return;
    }
    // A cylinder's contact on a box or a rail head in closed form
    // (narrow_phase: closed_form, whose algorithms make their manifold).
    if (own_manifold_ &&
        add_closed_form_contact(a, b, a_is_cylinder, prism_, own_manifold_, result, last_normal_, last_step_))
      return;
    btConvexConvexAlgorithm::processCollision(a, b, info, result);
  }

 private:
  double gap_ = -1;  // the pair's breaking threshold + 1 mm, once known
  btVector3 separating_axis_{0, 0, 0};  // the direction that last proved a hull apart
  std::optional<Eigen::Vector3d> last_normal_;  // the closed form's last normal, in the other shape's frame
  CylinderBoxStep last_step_ = CylinderBoxStep::none;  // which of its steps gave it (cylinder_box_contact)
};

// An algorithm's memory: from the dispatcher's pool when it fits the pool's
// elements (the pool does not check), else from the heap; the dispatcher
// frees either (freeCollisionAlgorithm tells them apart).
void* algorithm_memory(btDispatcher* d, std::size_t size, int pool_element) {
  return int(size) <= pool_element ? d->allocateCollisionAlgorithm(int(size)) : btAlignedAlloc(size, 16);
}

struct CulledCreateFunc : public btCollisionAlgorithmCreateFunc {
  btConvexPenetrationDepthSolver* solver = nullptr;
  bool closed_form = false;
  int pool_element = 0;
  // Each convex hull's prism (or none), found once; a map's nodes stay put.
  std::map<const btCollisionShape*, std::optional<Prism>> prisms;
  const Prism* prism_for(const btCollisionShape* shape) {
    if (shape->getShapeType() != CONVEX_HULL_SHAPE_PROXYTYPE) return nullptr;
    auto [at, added] = prisms.try_emplace(shape);
    if (added) at->second = prism_of(*static_cast<const btConvexHullShape*>(shape));
    return at->second ? &*at->second : nullptr;
  }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* a,
                                                 const btCollisionObjectWrapper* b) override {
    // Bullet's defaults for convex pairs: no perturbation.
    void* mem = algorithm_memory(ci.m_dispatcher1, sizeof(CulledConvexAlgorithm), pool_element);
    btPersistentManifold* own = nullptr;
    if (closed_form && !ci.m_manifold)
      own = ci.m_dispatcher1->getNewManifold(a->getCollisionObject(), b->getCollisionObject());
    auto* algorithm = new (mem) CulledConvexAlgorithm(own ? own : ci.m_manifold, ci, a, b, solver, 0, 3);
    algorithm->own_manifold_ = own;
    if (closed_form) {
      const bool a_is_cylinder = a->getCollisionShape()->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
      algorithm->prism_ = prism_for((a_is_cylinder ? b : a)->getCollisionShape());
    }
    return algorithm;
  }
};

// A transform's twelve numbers, compared exactly: a cached box is valid
// while the transform it was computed for is bit for bit the present one.
bool same_transform(const btTransform& a, const btTransform& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (a.getBasis()[r][c] != b.getBasis()[r][c]) return false;
  return a.getOrigin().x() == b.getOrigin().x() && a.getOrigin().y() == b.getOrigin().y() &&
         a.getOrigin().z() == b.getOrigin().z();
}

// A compound's children in the world, computed once per pose of the
// compound and shared by all its pairs (a derailed wheelset meets a dozen
// track objects a step): each child's world transform and box, as Bullet
// computes them.
struct CompoundChildren {
  struct Child {
    btTransform world;
    btVector3 lo, hi;
  };
  btTransform pose;
  bool known = false;
  std::vector<Child> children;
  const std::vector<Child>& of(const btCompoundShape& compound, const btTransform& compound_world) {
    if (known && same_transform(pose, compound_world) && int(children.size()) == compound.getNumChildShapes())
      return children;
    children.resize(size_t(compound.getNumChildShapes()));
    for (int i = 0; i < compound.getNumChildShapes(); ++i) {
      Child& c = children[size_t(i)];
      c.world = compound_world * compound.getChildTransform(i);
      compound.getChildShape(i)->getAabb(c.world, c.lo, c.hi);
    }
    pose = compound_world;
    known = true;
    return children;
  }
};
using ChildrenCache = std::unordered_map<const btCollisionObject*, CompoundChildren>;

// Bullet's compound algorithm (btCompoundCollisionAlgorithm, 3.24), the
// same steps in the same order on the same numbers, less its repeated
// bookkeeping: per pair it computed the other shape's bounding box once per
// child and once more per child algorithm, and each child's world transform
// and box twice, and walked the compound's AABB tree with a node stack. Here
// the tree's leaves are listed once in the order its walk visits them (a
// leaf's box meeting the query's implies its parents' do: they contain it);
// the children's transforms and boxes are computed once per pose of the
// compound for all its pairs (ChildrenCache), the other shape's box once
// per pose of it, and the query's box in the compound's frame only when a
// child's box meets the other's (a child is processed when both tests
// pass, in the leaves' order, as in Bullet; most pairs of a derailed
// wheelset have no child near the other object). Any case it does not
// repeat (no tree, a closest-point query, a child pair callback) goes to
// Bullet's own.
class LeanCompoundAlgorithm : public btCompoundCollisionAlgorithm {
 public:
  LeanCompoundAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* a,
                        const btCollisionObjectWrapper* b, bool swapped, ChildrenCache* cache)
      : btCompoundCollisionAlgorithm(ci, a, b, swapped), cache_(cache) {
    count_live();
  }

  // Whether processing the pair now would do nothing: no child algorithm
  // alive (so no manifold to refresh or free), and no child's box at the
  // compound's pose meets the other object's broadphase box (its shape's
  // box and the contact threshold, so it holds the box processing tests).
  // Most of a derailed wheelset's pairs are so: its compound's box meets a
  // sleeper's or a clamp's while none of its wheels' boxes does.
  bool idle(const btBroadphasePair& pair) const {
    if (live_ != 0 || !compound_object_ || gCompoundChildShapePairCallback) return false;
    const auto* compound = static_cast<const btCompoundShape*>(compound_object_->getCollisionShape());
    if (compound->getUpdateRevision() != m_compoundShapeRevision || leaves_revision_ != m_compoundShapeRevision)
      return false;
    const btBroadphaseProxy* other =
        pair.m_pProxy0->m_clientObject == compound_object_ ? pair.m_pProxy1 : pair.m_pProxy0;
    for (const CompoundChildren::Child& c : children_->of(*compound, compound_object_->getWorldTransform()))
      if (TestAabbAgainstAabb2(c.lo, c.hi, other->m_aabbMin, other->m_aabbMax)) return false;
    return true;
  }

  void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                        const btDispatcherInfo& info, btManifoldResult* result) override {
    const btCollisionObjectWrapper* compound_wrap = m_isSwapped ? body1 : body0;
    const btCollisionObjectWrapper* other_wrap = m_isSwapped ? body0 : body1;
    const auto* compound = static_cast<const btCompoundShape*>(compound_wrap->getCollisionShape());
    const btDbvt* tree = compound->getDynamicAabbTree();
    if (!tree || result->m_closestPointDistanceThreshold != 0 || gCompoundChildShapePairCallback ||
        compound->getUpdateRevision() != m_compoundShapeRevision || leaves_revision_ != m_compoundShapeRevision)
      return bullets_own(body0, body1, info, result, compound);
    const int n = m_childCollisionAlgorithms.size();
    if (n == 0) return;

    // Every child manifold's points refreshed first, as Bullet does.
    for (int i = 0; i < n; ++i)
      if (m_childCollisionAlgorithms[i]) CollisionCull::refresh_child_points(*m_childCollisionAlgorithms[i], *result);

    const btTransform& compound_world = compound_wrap->getWorldTransform();
    const std::vector<CompoundChildren::Child>& children = children_->of(*compound, compound_world);
    const btTransform& other_world = other_wrap->getWorldTransform();
    if (!other_known_ || !same_transform(other_pose_, other_world)) {
      other_wrap->getCollisionShape()->getAabb(other_world, other_lo_, other_hi_);
      other_pose_ = other_world;
      other_known_ = true;
    }
    std::optional<btDbvtVolume> bounds;  // the other's box in the compound's frame, once needed

    for (const btDbvtNode* leaf : leaves_) {
      const int i = leaf->dataAsInt;
      const CompoundChildren::Child& c = children[size_t(i)];
      if (!TestAabbAgainstAabb2(c.lo, c.hi, other_lo_, other_hi_)) continue;
      if (!bounds) {
        const btTransform other_in_compound = compound_world.inverse() * other_world;
        btVector3 local_lo, local_hi;
        other_wrap->getCollisionShape()->getAabb(other_in_compound, local_lo, local_hi);
        bounds = btDbvtVolume::FromMM(local_lo, local_hi);
      }
      if (!Intersect(leaf->volume, *bounds)) continue;
      const btCollisionShape* shape = compound->getChildShape(i);
      btTransform pre = compound->getChildTransform(i);
      if (compound_wrap->m_preTransform) pre = pre * (*compound_wrap->m_preTransform);
      const btCollisionObjectWrapper child_wrap(compound_wrap, shape, compound_wrap->getCollisionObject(), c.world, pre,
                                                -1, i);
      if (!m_childCollisionAlgorithms[i]) {
        m_childCollisionAlgorithms[i] =
            m_dispatcher->findAlgorithm(&child_wrap, other_wrap, m_sharedManifold, BT_CONTACT_POINT_ALGORITHMS);
        ++live_;
      }
      const bool first = result->getBody0Internal() == compound_wrap->getCollisionObject();
      const btCollisionObjectWrapper* kept = first ? result->getBody0Wrap() : result->getBody1Wrap();
      if (first) {
        result->setBody0Wrap(&child_wrap);
        result->setShapeIdentifiersA(-1, i);
      } else {
        result->setBody1Wrap(&child_wrap);
        result->setShapeIdentifiersB(-1, i);
      }
      m_childCollisionAlgorithms[i]->processCollision(&child_wrap, other_wrap, info, result);
      if (first) result->setBody0Wrap(kept);
      else result->setBody1Wrap(kept);
    }

    // A child whose box no longer meets the other's loses its algorithm.
    for (int i = 0; i < n; ++i) {
      if (!m_childCollisionAlgorithms[i]) continue;
      const CompoundChildren::Child& c = children[size_t(i)];
      if (TestAabbAgainstAabb2(c.lo, c.hi, other_lo_, other_hi_)) continue;
      m_childCollisionAlgorithms[i]->~btCollisionAlgorithm();
      m_dispatcher->freeCollisionAlgorithm(m_childCollisionAlgorithms[i]);
      m_childCollisionAlgorithms[i] = nullptr;
      --live_;
    }
  }

 private:
  // Bullet's own processing, then the tree's leaves in its walk's order
  // (a stack: the second child is popped first) for the next calls.
  void bullets_own(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                   const btDispatcherInfo& info, btManifoldResult* result, const btCompoundShape* compound) {
    btCompoundCollisionAlgorithm::processCollision(body0, body1, info, result);
    count_live();
    compound_object_ = (m_isSwapped ? body1 : body0)->getCollisionObject();
    children_ = &(*cache_)[compound_object_];  // a map's elements stay put
    leaves_.clear();
    if (const btDbvt* tree = compound->getDynamicAabbTree(); tree && tree->m_root) {
      std::vector<const btDbvtNode*> stack{tree->m_root};
      while (!stack.empty()) {
        const btDbvtNode* node = stack.back();
        stack.pop_back();
        if (node->isinternal()) {
          stack.push_back(node->childs[0]);
          stack.push_back(node->childs[1]);
        } else {
          leaves_.push_back(node);
        }
      }
    }
    leaves_revision_ = m_compoundShapeRevision;
  }

  void count_live() {
    live_ = 0;
    for (int i = 0; i < m_childCollisionAlgorithms.size(); ++i) live_ += m_childCollisionAlgorithms[i] ? 1 : 0;
  }

  ChildrenCache* cache_;
  const btCollisionObject* compound_object_ = nullptr;  // known from the first call (Bullet's own)
  CompoundChildren* children_ = nullptr;                // its entry in cache_
  int live_ = 0;                                        // child algorithms alive
  std::vector<const btDbvtNode*> leaves_;
  int leaves_revision_ = -1;
  btTransform other_pose_;  // the other object's pose its box was computed for
  btVector3 other_lo_, other_hi_;
  bool other_known_ = false;
};

struct LeanCompoundCreateFunc : public btCollisionAlgorithmCreateFunc {
  bool swapped = false;
  int pool_element = 0;
  ChildrenCache* cache = nullptr;
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* a,
                                                 const btCollisionObjectWrapper* b) override {
    void* mem = algorithm_memory(ci.m_dispatcher1, sizeof(LeanCompoundAlgorithm), pool_element);
    return new (mem) LeanCompoundAlgorithm(ci, a, b, swapped, cache);
  }
};

}  // namespace

struct CollisionCull::Impl {
  btGjkEpaPenetrationDepthSolver solver;  // as btDefaultCollisionConfiguration's
  CulledCreateFunc create;
  LeanCompoundCreateFunc compound, compound_swapped;
  ChildrenCache children;  // shared by both compound create functions' algorithms
};

CollisionCull::CollisionCull() : impl_(std::make_unique<Impl>()) {
  impl_->create.solver = &impl_->solver;
}

CollisionCull::~CollisionCull() = default;

void CollisionCull::refresh_child_points(btCollisionAlgorithm& child, btManifoldResult& result) {
  static thread_local btManifoldArray manifolds;  // kept: no allocation per call
  manifolds.resize(0);
  child.getAllContactManifolds(manifolds);
  for (int m = 0; m < manifolds.size(); ++m)
    if (manifolds[m]->getNumContacts()) {
      result.setPersistentManifold(manifolds[m]);
      result.refreshContactPoints();
      result.setPersistentManifold(nullptr);
    }
}

bool CollisionCull::compound_idle(const btBroadphasePair& pair) {
  const btCollisionAlgorithm* a = pair.m_algorithm;
  return a && typeid(*a) == typeid(LeanCompoundAlgorithm) && static_cast<const LeanCompoundAlgorithm*>(a)->idle(pair);
}

void CollisionCull::install(btCollisionDispatcher& dispatcher, bool closed_form, bool lean_compound) {
  const int pool_element = dispatcher.getCollisionConfiguration()->getCollisionAlgorithmPool()->getElementSize();
  impl_->create.closed_form = closed_form;
  impl_->create.pool_element = impl_->compound.pool_element = impl_->compound_swapped.pool_element = pool_element;
  impl_->compound_swapped.swapped = true;
  impl_->compound.cache = impl_->compound_swapped.cache = &impl_->children;
  for (int other : {BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE}) {
    dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, other, &impl_->create);
    dispatcher.registerCollisionCreateFunc(other, CYLINDER_SHAPE_PROXYTYPE, &impl_->create);
    if (!lean_compound) continue;
    dispatcher.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, other, &impl_->compound);
    dispatcher.registerCollisionCreateFunc(other, COMPOUND_SHAPE_PROXYTYPE, &impl_->compound_swapped);
  }
}

}  // namespace derail
