// A wheel's cylinder on a rail head in closed form (cylinder_prism_contact,
// derail/cylinder_contact.hpp): where it answers it must be the exact
// distance (apart) or penetration depth (pressed in) of the two rounded
// shapes, shown by brute force over every direction across the head, and
// Bullet's own GJK and EPA on the same shapes must never find them nearer
// or deeper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include "../../core/src/collision_cull.hpp"
#include "derail/cylinder_contact.hpp"
#include "test_bullet_gjk.hpp"
#include "test_support.hpp"

namespace {

constexpr double kCylinderMargin = 0.002;  // the world's (world_build.cpp)
constexpr double kHeadMargin = 0.001;      // a rail head hull's
constexpr double kHalfLength = 2.5;        // a 5 m rail piece

using Rng = derail::test::Uniform;
using Feature = derail::CylinderBoxContact::Feature;

// A 72 mm head (test_face_contact's): a 13 mm high crown over a 300 mm
// radius-like top, 50 mm deep sides; counter-clockwise in (y, z) from the
// bottom field-side corner.
std::vector<Eigen::Vector2d> head_polygon() {
  std::vector<Eigen::Vector2d> p{{-0.036, -0.05}, {0.036, -0.05}};
  for (int i = 16; i >= 0; --i) {
    const double phi = M_PI * i / 16;
    p.push_back({-0.036 * std::cos(phi), 0.013 * std::sin(phi) + 0.001 * std::sin(phi) * std::sin(phi)});
  }
  return p;
}

// The head's hull as world_build.cpp makes one: the polygon at both ends
// of the piece.
void build_head(btConvexHullShape& head, const std::vector<Eigen::Vector2d>& polygon) {
  for (double x : {-kHalfLength, kHalfLength})
    for (const Eigen::Vector2d& p : polygon) head.addPoint(btVector3(x, p.x(), p.y()), false);
  head.recalcLocalAabb();
  head.setMargin(kHeadMargin);
}

// A wheel part (outer radius and half height, axis y) posed in the head's frame.
struct Case {
  double radius, half_height;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d origin;
  Eigen::Vector3d axis() const { return rotation.col(1); }
};

// Bullet's signed distance and normal (on the head, towards the wheel).
bool bullet_contact(const std::vector<Eigen::Vector2d>& polygon, const Case& c, double* distance,
                    Eigen::Vector3d* normal) {
  btCylinderShape cylinder(btVector3(c.radius, c.half_height, c.radius));
  cylinder.setMargin(kCylinderMargin);
  btConvexHullShape head;
  build_head(head, polygon);
  return derail::test::bullet_signed_distance(cylinder, c.rotation, c.origin, head, distance, normal);
}

std::optional<derail::CylinderBoxContact> closed_form(const std::vector<Eigen::Vector2d>& polygon, const Case& c) {
  return derail::cylinder_prism_contact(derail::ConvexPolygon(polygon), kHalfLength, {false, false}, kHeadMargin,
                                        c.origin, c.axis(), c.radius - kCylinderMargin,
                                        c.half_height - kCylinderMargin, kCylinderMargin);
}

// The cores' separation across the unit direction u = (0, d): the least of
// u.x over the cylinder's core less the greatest over the polygon
// (negative: they overlap along u), from the textbook support functions.
double separation_across(const std::vector<Eigen::Vector2d>& polygon, const Case& c, const Eigen::Vector2d& d) {
  const Eigen::Vector3d u(0, d.x(), d.y()), a = c.axis();
  const double along = u.dot(a);
  const double lowest = u.dot(c.origin) - (c.half_height - kCylinderMargin) * std::abs(along) -
                        (c.radius - kCylinderMargin) * (u - along * a).norm();
  double highest = -INFINITY;
  for (const Eigen::Vector2d& p : polygon) highest = std::max(highest, d.dot(p));
  return lowest - highest;
}

// The cores' signed distance by brute force: the greatest separation over
// 4 000 directions across the head, the best three refined by golden
// section to 1e-13 rad. Never above the true value (each is a separation
// along a direction), and for convex shapes their signed distance is the
// greatest separation over all directions: within the prism's length,
// those across it.
double brute_signed_distance(const std::vector<Eigen::Vector2d>& polygon, const Case& c) {
  auto f = [&](double phi) { return separation_across(polygon, c, {std::cos(phi), std::sin(phi)}); };
  const int n = 4000;
  std::vector<std::pair<double, double>> samples;
  for (int i = 0; i < n; ++i) samples.push_back({f(2 * M_PI * i / n), 2 * M_PI * i / n});
  std::partial_sort(samples.begin(), samples.begin() + 3, samples.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double best = -INFINITY;
  for (int s = 0; s < 3; ++s) {
    double lo = samples[size_t(s)].second - 2 * M_PI / n, hi = samples[size_t(s)].second + 2 * M_PI / n;
    while (hi - lo > 1e-13) {
      const double m1 = hi - (hi - lo) * 0.618, m2 = lo + (hi - lo) * 0.618;
      if (f(m1) > f(m2)) hi = m2;
      else lo = m1;
    }
    best = std::max({best, f(0.5 * (lo + hi)), samples[size_t(s)].first});
  }
  return best;
}

// How far p lies from the polygon's prism (infinite along x) and from the
// cylinder's core.
double from_head_core(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector3d& p) {
  const Eigen::Vector2d q(p.y(), p.z());
  bool inside = true;
  double nearest = INFINITY;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector2d t = b - a;
    if (t.x() * (q - a).y() - t.y() * (q - a).x() < 0) inside = false;
    const double s = std::clamp((q - a).dot(t) / t.squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (a + s * t - q).norm());
  }
  return inside ? 0.0 : nearest;
}

double from_cylinder_core(const Case& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - c.origin;
  const double s = d.dot(c.axis());
  const Eigen::Vector3d across = d - s * c.axis();
  const double radial = std::max(0.0, across.norm() - (c.radius - kCylinderMargin));
  const double axial = std::max(0.0, std::abs(s) - (c.half_height - kCylinderMargin));
  return std::hypot(radial, axial);
}

Eigen::Matrix3d rotation(double yaw, double roll, double pitch) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// Derailed wheels as the runs meet a rail head: a tread, a flange or an
// axle, its axis across the track (yawed and rolled a little) or tumbling,
// its point furthest along a direction near a face's normal placed from
// 10 mm off a point of the head's top or sides to 5 mm into it.
Case random_case(const std::vector<Eigen::Vector2d>& polygon, Rng& rng) {
  Case c;
  const int part = int(rng(0, 3));
  c.radius = part == 0 ? 0.43 : part == 1 ? 0.458 : 0.08;
  c.half_height = part == 0 ? 0.055 : part == 1 ? 0.0125 : 1.1;
  const bool tumbling = rng(0, 1) < 0.2;
  c.rotation = tumbling ? rotation(rng(-3.2, 3.2), rng(-1.6, 1.6), rng(-3.2, 3.2))
                        : rotation(rng(-0.05, 0.05), rng(-0.05, 0.05), rng(-3.2, 3.2));
  // An edge of the top or the sides (not the bottom, edge 0), a point on it.
  const std::size_t e = 1 + std::size_t(rng(0, double(polygon.size() - 1)));
  const Eigen::Vector2d a = polygon[e], b = polygon[(e + 1) % polygon.size()];
  const Eigen::Vector2d on = a + rng(0, 1) * (b - a);
  const Eigen::Vector2d t = (b - a).normalized();
  const double turn = rng(-0.6, 0.6);
  const Eigen::Vector2d out = std::cos(turn) * Eigen::Vector2d(t.y(), -t.x()) + std::sin(turn) * t;
  const Eigen::Vector3d dir = Eigen::Vector3d(rng(-0.3, 0.3), out.x(), out.y()).normalized();
  const Eigen::Vector3d target(rng(-2, 2), on.x(), on.y());
  const double depth = rng(-0.010, 0.005);
  const Eigen::Vector3d axis = c.axis();
  const Eigen::Vector3d radial = -dir - (-dir).dot(axis) * axis;
  Eigen::Vector3d support = ((-dir).dot(axis) >= 0 ? c.half_height : -c.half_height) * axis;
  if (radial.norm() > 1e-9) support += c.radius * radial.normalized();
  c.origin = target - depth * dir - support;
  return c;
}

}  // namespace

// Where the closed form answers, it is the rounded shapes' signed distance,
// shown independently of how it was found: the brute-force greatest
// separation across the head (less the margins) is the same, apart and
// pressed in alike; apart, its two points lie on the two rounded surfaces;
// Bullet's GJK (which stops above the distance on a round rim) is never
// nearer, and its EPA (whose polytope lies inside the shapes' difference)
// never deeper.
TEST(PrismContact, IsTheDistanceOrDepthWhereItAnswers) {
  const std::vector<Eigen::Vector2d> polygon = head_polygon();
  Rng rng{2026};
  const int trials = 5000;
  int answered = 0, apart = 0, pressed = 0, faces = 0, sides = 0, rims = 0, apart_cases = 0;
  double worst_brute = 0, worst_points = 0, worst_gjk = 0, worst_angle = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Case c = random_case(polygon, rng);
    double distance = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    ASSERT_TRUE(bullet_contact(polygon, c, &distance, &normal)) << "trial " << trial;
    apart_cases += distance > 0;
    const std::optional<derail::CylinderBoxContact> mine = closed_form(polygon, c);
    if (!mine) continue;
    ++answered;
    faces += mine->feature == Feature::face;
    sides += mine->feature == Feature::edge;
    rims += mine->feature == Feature::rim_on_edge;
    const double brute = brute_signed_distance(polygon, c) - kCylinderMargin - kHeadMargin;
    worst_brute = std::max(worst_brute, std::abs(brute - mine->distance));
    EXPECT_NEAR(mine->distance, brute, 1e-9) << "trial " << trial;
    EXPECT_GT(distance, mine->distance - 1e-9) << "trial " << trial << ": Bullet nearer or deeper";
    worst_gjk = std::max(worst_gjk, distance - mine->distance);
    EXPECT_NEAR(mine->normal.x(), 0, 1e-15) << "trial " << trial;
    if (mine->distance >= 0) {
      ++apart;
      const Eigen::Vector3d on_head = mine->on_box - kHeadMargin * mine->normal;
      const Eigen::Vector3d on_cylinder = mine->on_box + (mine->distance + kCylinderMargin) * mine->normal;
      worst_points = std::max({worst_points, from_head_core(polygon, on_head), from_cylinder_core(c, on_cylinder)});
      EXPECT_LT(from_head_core(polygon, on_head), 1e-9) << "trial " << trial;
      EXPECT_LT(from_cylinder_core(c, on_cylinder), 1e-9) << "trial " << trial;
      if (mine->feature != Feature::rim_on_edge && distance - mine->distance < 1e-6 && mine->distance > 1e-4)
        worst_angle = std::max(worst_angle, std::acos(std::clamp(mine->normal.dot(normal.normalized()), -1.0, 1.0)));
    } else {
      ++pressed;
    }
  }
  std::printf("answered %d of %d (%d apart of %d apart by GJK, %d pressed in): %d faces, %d sides on a vertex's "
              "line, %d rims; within %.2g m of brute force, points within %.2g m of the surfaces, GJK up to %.2g m "
              "further, normal within %.2g rad of GJK's on faces and sides 0.1 mm apart or more\n",
              answered, trials, apart, apart_cases, pressed, faces, sides, rims, worst_brute, worst_points, worst_gjk,
              worst_angle);
  EXPECT_LT(worst_angle, 1e-3);
  EXPECT_GT(answered, 0);
}

// Two pieces of one rail (the same head, end to end, their ends at the
// joint marked joined): a wheel about the joint gets its contact from
// exactly one of them, the piece its closest point lies on, and that is
// the continuous rail's (by brute force); the other has none (+infinity).
// Where the ends are free, the piece leaves a closest point beyond its end
// to GJK (nullopt): a free end is an end face.
TEST(PrismContact, AJoinedEndPassesTheContactToTheNextPiece) {
  const std::vector<Eigen::Vector2d> polygon = head_polygon();
  Rng rng{77};
  int both = 0, first = 0, second = 0, left_to_gjk = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Case c = random_case(polygon, rng);
    c.origin.x() = kHalfLength + rng(-0.6, 0.6);  // about the joint of piece A (centre 0) and B (centre 2L)
    Case in_b = c;
    in_b.origin.x() -= 2 * kHalfLength;
    auto on = [&](const Case& k, std::array<bool, 2> joined) {
      return derail::cylinder_prism_contact(derail::ConvexPolygon(polygon), kHalfLength, joined, kHeadMargin,
                                            k.origin, k.axis(), k.radius - kCylinderMargin,
                                            k.half_height - kCylinderMargin, kCylinderMargin);
    };
    const auto a = on(c, {false, true}), b = on(in_b, {true, false});
    if (!a || !b) continue;
    ++both;
    ASSERT_NE(std::isinf(a->distance), std::isinf(b->distance)) << "trial " << trial;
    const derail::CylinderBoxContact& found = std::isinf(a->distance) ? *b : *a;
    (std::isinf(a->distance) ? second : first) += 1;
    EXPECT_NEAR(found.distance, brute_signed_distance(polygon, c) - kCylinderMargin - kHeadMargin, 1e-9)
        << "trial " << trial;
    const auto a_free = on(c, {false, false}), b_free = on(in_b, {false, false});
    if (std::isinf(a->distance)) {
      EXPECT_FALSE(a_free) << "trial " << trial;
    }
    if (std::isinf(b->distance)) {
      EXPECT_FALSE(b_free) << "trial " << trial;
    }
    left_to_gjk += !a_free || !b_free;
  }
  std::printf("%d wheels about the joint: %d on the first piece, %d on the second; free ends left %d to GJK\n", both,
              first, second, left_to_gjk);
  EXPECT_GT(first, 300);
  EXPECT_GT(second, 300);
}

// In a collision world with derail's algorithms (closed_form), a flange's
// rim just apart from a rail head's hull (the head's points at both ends,
// as world_build.cpp makes it) gets its contact point from the closed
// form, not from GJK: the manifold's distance is the closed form's (to
// the round-off of the manifold's refresh, which recomputes it from the
// stored points), where GJK's lies more than 0.1 um above. So the hull is
// recognised as a prism.
TEST(PrismContact, ARailHeadsHullGoesThroughTheClosedForm) {
  const std::vector<Eigen::Vector2d> polygon = head_polygon();
  // A rim apart by under 1 mm, where GJK stops short by more than 0.1 um.
  Rng rng{5};
  std::optional<Case> rim;
  for (int trial = 0; trial < 20000 && !rim; ++trial) {
    const Case c = random_case(polygon, rng);
    const auto mine = closed_form(polygon, c);
    double distance = 0;
    Eigen::Vector3d normal;
    if (mine && mine->feature == Feature::rim_on_edge && mine->distance > 0 && mine->distance < 0.001 &&
        bullet_contact(polygon, c, &distance, &normal) && distance - mine->distance > 1e-7)
      rim = c;
  }
  ASSERT_TRUE(rim);
  btDefaultCollisionConfiguration config;
  derail::CollisionCull cull;
  btCollisionDispatcher dispatcher(&config);
  cull.install(dispatcher, true);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &config);
  btConvexHullShape head;
  build_head(head, polygon);
  btCylinderShape wheel(btVector3(rim->radius, rim->half_height, rim->radius));
  wheel.setMargin(kCylinderMargin);
  btCollisionObject rail, part;
  rail.setCollisionShape(&head);
  part.setCollisionShape(&wheel);
  btMatrix3x3 basis;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) basis[r][k] = rim->rotation(r, k);
  part.setWorldTransform(btTransform(basis, btVector3(rim->origin.x(), rim->origin.y(), rim->origin.z())));
  world.addCollisionObject(&rail);
  world.addCollisionObject(&part);
  world.performDiscreteCollisionDetection();
  ASSERT_EQ(dispatcher.getNumManifolds(), 1);
  const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(0);
  ASSERT_EQ(m->getNumContacts(), 1);
  // The closed form on the shape's own core (setMargin rounds the core's
  // extents), the hull's points as its polygon.
  const btVector3 core = wheel.getHalfExtentsWithoutMargin();
  const auto expected = derail::cylinder_prism_contact(derail::ConvexPolygon(polygon), kHalfLength, {false, false},
                                                       kHeadMargin, rim->origin, rim->axis(), core.x(), core.y(),
                                                       kCylinderMargin);
  ASSERT_TRUE(expected);
  EXPECT_NEAR(m->getContactPoint(0).getDistance(), expected->distance, 1e-12);  // the refresh recomputes it
  double gjk = 0;
  Eigen::Vector3d normal;
  ASSERT_TRUE(bullet_contact(polygon, *rim, &gjk, &normal));
  EXPECT_GT(gjk - m->getContactPoint(0).getDistance(), 1e-7);
  world.removeCollisionObject(&part);
  world.removeCollisionObject(&rail);
}

// The cull in front of a rail head's closed form (collision_cull.cpp's
// prism_apart) drops a pair when the plane across the pair's last normal
// holds the shapes more than a gap apart; that is sound only if the
// separation along any direction never exceeds the rounded shapes' signed
// distance. It never does (against brute force, over random directions
// and the closed form's own normals), and along the closed form's normal
// of shapes apart it is that distance: the direction keeps proving a
// wheel apart while it stays beside the head.
TEST(PrismContact, ASeparationAcrossAnyDirectionBoundsTheDistance) {
  const std::vector<Eigen::Vector2d> polygon = head_polygon();
  Rng rng{31};
  int apart = 0;
  double worst_over = -INFINITY, worst_own = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Case c = random_case(polygon, rng);
    const double brute = brute_signed_distance(polygon, c) - kCylinderMargin - kHeadMargin;
    auto separation = [&](const Eigen::Vector2d& u) {
      return derail::cylinder_prism_separation(derail::ConvexPolygon(polygon), kHeadMargin, u, c.origin, c.axis(),
                                               c.radius - kCylinderMargin, c.half_height - kCylinderMargin,
                                               kCylinderMargin);
    };
    for (int k = 0; k < 8; ++k) {
      const double phi = rng(-M_PI, M_PI);
      const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
      const double s = separation(u);
      EXPECT_NEAR(s, separation_across(polygon, c, u) - kCylinderMargin - kHeadMargin, 1e-12) << "trial " << trial;
      EXPECT_LE(s, brute + 1e-12) << "trial " << trial;
      worst_over = std::max(worst_over, s - brute);
    }
    const auto mine = closed_form(polygon, c);
    if (!mine || !(mine->distance > 0) || !std::isfinite(mine->distance)) continue;
    ++apart;
    const double own = separation({mine->normal.y(), mine->normal.z()});
    EXPECT_NEAR(own, mine->distance, 1e-9) << "trial " << trial;
    worst_own = std::max(worst_own, std::abs(own - mine->distance));
  }
  std::printf("separation at most %.2g m above the distance over 4800 directions; along the closed form's own "
              "normal within %.2g m of its distance in %d cases apart\n",
              worst_over, worst_own, apart);
  EXPECT_GT(apart, 100);
}
