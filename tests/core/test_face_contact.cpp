// The cylinder-box contact in closed form (derail/cylinder_contact.hpp): where
// it answers, it must be what Bullet's own GJK and EPA find for the same two
// rounded shapes, the distance of separated shapes and the penetration depth
// of overlapping ones alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include "../../core/src/collision_cull.hpp"
#include "derail/cylinder_contact.hpp"
#include "derail/world.hpp"
#include "test_bullet_gjk.hpp"
#include "test_manifolds.hpp"
#include "test_support.hpp"

namespace {

constexpr double kMargin = 0.002;  // the world's (world_build.cpp)

using Rng = derail::test::Uniform;

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

struct Pose {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d origin;
};

// A cylinder (axis y, outer radius and half height) and a box (outer half
// extents) as the world builds them, posed in the box's frame.
struct Case {
  double radius, half_height;
  Eigen::Vector3d box_half;
  Pose cylinder;
};

// Bullet's answer: signed distance and the normal on the box (towards the
// cylinder), in the box's frame.
bool bullet_contact(const Case& c, double* distance, Eigen::Vector3d* normal) {
  btCylinderShape cylinder(btVector3(c.radius, c.half_height, c.radius));
  cylinder.setMargin(kMargin);
  btBoxShape box(bt(c.box_half));
  box.setMargin(kMargin);
  return derail::test::bullet_signed_distance(cylinder, c.cylinder.rotation, c.cylinder.origin, box, distance, normal);
}

std::optional<derail::CylinderBoxContact> closed_form(const Case& c) {
  return derail::cylinder_box_contact(c.box_half - Eigen::Vector3d::Constant(kMargin), kMargin,
                                           c.cylinder.origin, c.cylinder.rotation.col(1),
                                           c.radius - kMargin, c.half_height - kMargin, kMargin);
}

Eigen::Matrix3d rotation(double yaw, double roll, double pitch) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// Derailed wheels as the runs meet them: a tread, a flange or an axle
// (axis across the track, yawed and rolled a little, or tumbling) on a
// sleeper's top or arris, on a wall's face or across its top, from 5 mm
// apart to 25 mm deep.
Case random_case(Rng& rng) {
  Case c;
  const int part = int(rng(0, 3));
  c.radius = part == 0 ? 0.43 : part == 1 ? 0.458 : 0.08;
  c.half_height = part == 0 ? 0.055 : part == 1 ? 0.0125 : 1.1;
  const bool wall = rng(0, 1) < 0.5;
  c.box_half = wall ? Eigen::Vector3d(2.5, 0.15, 0.2) : Eigen::Vector3d(0.14, 1.3, 0.11);
  const bool tumbling = rng(0, 1) < 0.2;
  const Eigen::Matrix3d r = tumbling ? rotation(rng(-3.2, 3.2), rng(-1.6, 1.6), rng(-3.2, 3.2))
                                     : rotation(rng(-0.05, 0.05), rng(-0.05, 0.05), rng(-3.2, 3.2));
  c.cylinder.rotation = r;
  // Put the cylinder's point lowest along a random direction near the
  // box's top or side at the wanted depth.
  const double depth = rng(-0.005, 0.025);
  Eigen::Vector3d target(rng(-1, 1) * c.box_half.x(), rng(-1, 1) * c.box_half.y(), c.box_half.z());
  Eigen::Vector3d dir(rng(-0.4, 0.4), rng(-0.4, 0.4), 1.0);
  if (rng(0, 1) < 0.3) target.y() = (rng(0, 1) < 0.5 ? 1 : -1) * c.box_half.y(), dir = {rng(-0.4, 0.4), 1, rng(-0.4, 0.4)};
  if (target.y() < 0 && dir.y() > 0) dir.y() = -dir.y();
  dir.normalize();
  // The cylinder's support point towards -dir, from its centre.
  const Eigen::Vector3d a = r.col(1);
  const Eigen::Vector3d radial = -dir - (-dir).dot(a) * a;
  Eigen::Vector3d support = ((-dir).dot(a) >= 0 ? c.half_height : -c.half_height) * a;
  if (radial.norm() > 1e-9) support += c.radius * radial.normalized();
  c.cylinder.origin = target - depth * dir - support;
  return c;
}

// Where the closed form answers: apart, GJK's distance is the same (or
// longer, where it stops short of converging on the round rim); in
// contact, moving the cylinder out along the normal by the depth (and 1 µm)
// parts the shapes, and EPA's depth is the same, or shallower where EPA
// stops before it has converged on the round rim (its polytope lies inside
// the shapes' difference, so it can only underestimate).
// The cores' distance of a rim and a box edge (both without margins) by
// brute force: the rim sampled at 20 000 angles, refined by golden section
// around the best, each point's distance to the edge segment.
double rim_edge_distance(const Case& c, const derail::CylinderBoxContact& found) {
  const Eigen::Vector3d a = c.cylinder.rotation.col(1);
  const Eigen::Vector3d half = c.box_half - Eigen::Vector3d::Constant(kMargin);
  const double r = c.radius - kMargin, h = c.half_height - kMargin;
  // The edge nearest the found point, and the rim on its side.
  const Eigen::Vector3d q = found.on_box - kMargin * found.normal;
  int k = 0;
  for (int i = 0; i < 3; ++i)
    if (half[i] - std::abs(q[i]) > half[k] - std::abs(q[k])) k = i;
  const double end = (q - c.cylinder.origin).dot(a) >= 0 ? 1 : -1;
  const Eigen::Vector3d centre = c.cylinder.origin + end * h * a;
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  auto distance = [&](double theta) {
    const Eigen::Vector3d p = centre + r * (std::cos(theta) * u + std::sin(theta) * v);
    Eigen::Vector3d foot = q;
    foot[k] = std::clamp(p[k], -half[k], half[k]);
    return (p - foot).norm();
  };
  double best = 0, best_d = INFINITY;
  for (int n = 0; n < 20000; ++n) {
    const double theta = 2 * M_PI * n / 20000;
    if (distance(theta) < best_d) best_d = distance(theta), best = theta;
  }
  double lo = best - 2 * M_PI / 20000, hi = best + 2 * M_PI / 20000;
  for (int n = 0; n < 100; ++n) {
    const double m1 = hi - (hi - lo) * 0.618, m2 = lo + (hi - lo) * 0.618;
    (distance(m1) < distance(m2) ? hi : lo) = distance(m1) < distance(m2) ? m2 : m1;
  }
  return distance(0.5 * (lo + hi)) - 2 * kMargin;
}

// The two cores (the shapes shrunk by their margins) in the box's frame.
struct Cores {
  Eigen::Vector3d half, centre, axis;
  double r, h;
};

Cores cores_of(const Case& c) {
  return {c.box_half - Eigen::Vector3d::Constant(kMargin), c.cylinder.origin, c.cylinder.rotation.col(1),
          c.radius - kMargin, c.half_height - kMargin};
}

// How far apart the planes across u (unit) hold the cores: the least of u.y
// over the cylinder less the greatest of u.x over the box (negative: they
// overlap along u by that much), from the textbook support functions.
double separation_along(const Cores& k, const Eigen::Vector3d& u) {
  const double along = u.dot(k.axis);
  const double cylinder = u.dot(k.centre) - k.h * std::abs(along) - k.r * (u - along * k.axis).norm();
  return cylinder - u.cwiseAbs().dot(k.half);
}

// The same with the cylinder's rims sampled at 20 000 angles each (its
// extreme points lie on them), for the closed form's own lower bounds.
double sampled_separation(const Cores& k, const Eigen::Vector3d& u) {
  const Eigen::Vector3d p = k.axis.unitOrthogonal(), q = k.axis.cross(p);
  double lowest = INFINITY;
  for (double end : {1.0, -1.0})
    for (int n = 0; n < 20000; ++n) {
      const double x = 2 * M_PI * n / 20000;
      lowest = std::min(lowest, u.dot(k.centre + end * k.h * k.axis + k.r * (std::cos(x) * p + std::sin(x) * q)));
    }
  return lowest - u.cwiseAbs().dot(k.half);
}

// The cores' least overlap over all directions by brute force: 10 000
// directions spread evenly over the sphere, the best five then refined by a
// pattern search down to 1e-10 rad. Never below the true depth (each value
// is an overlap along a direction), and close above it.
double least_overlap(const Cores& k) {
  auto overlap = [&](const Eigen::Vector3d& u) { return -separation_along(k, u.normalized()); };
  std::vector<std::pair<double, Eigen::Vector3d>> samples;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, rho = std::sqrt(1 - z * z), phi = i * M_PI * (3 - std::sqrt(5.0));
    const Eigen::Vector3d u(rho * std::cos(phi), rho * std::sin(phi), z);
    samples.push_back({overlap(u), u});
  }
  std::partial_sort(samples.begin(), samples.begin() + 5, samples.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  double least = INFINITY;
  for (int s = 0; s < 5; ++s) {
    Eigen::Vector3d u = samples[size_t(s)].second;
    double f = samples[size_t(s)].first;
    for (double step = 0.01; step > 1e-10;) {
      const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
      bool moved = false;
      for (const Eigen::Vector3d& d : {t1, Eigen::Vector3d(-t1), t2, Eigen::Vector3d(-t2), Eigen::Vector3d(t1 + t2),
                                       Eigen::Vector3d(t1 - t2), Eigen::Vector3d(-t1 + t2), Eigen::Vector3d(-t1 - t2)}) {
        const Eigen::Vector3d trial = (u + step * d).normalized();
        if (const double ft = overlap(trial); ft < f) f = ft, u = trial, moved = true;
      }
      if (!moved) step *= 0.5;
    }
    least = std::min(least, f);
  }
  return least;
}

// How far p lies from the box's core and from the cylinder's.
double from_box_core(const Cores& k, const Eigen::Vector3d& p) {
  return (p - p.cwiseMax(-k.half).cwiseMin(k.half)).norm();
}

double from_cylinder_core(const Cores& k, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - k.centre;
  const double s = d.dot(k.axis);
  const Eigen::Vector3d across = d - s * k.axis;
  const double radial = std::max(0.0, across.norm() - k.r), axial = std::max(0.0, std::abs(s) - k.h);
  return std::hypot(radial, axial);
}

// Where the closed form answers, it is the rounded shapes' distance or
// depth, shown independently of how it was found:
//  - apart: its two points lie on the two rounded surfaces (so the shapes
//    are no further apart), and the planes across its normal through the
//    cores' extreme points (the rims sampled) are as far apart less the
//    margins (so they are no nearer); GJK, which converges from above on a
//    round rim, is never nearer;
//  - in contact: moving the cylinder out along the normal by the depth and
//    1 um parts the shapes (so it is no shallower), and the cores' least
//    overlap over all directions by brute force is no less (so it is no
//    deeper); EPA, whose polytope lies inside the shapes' difference and so
//    can only underestimate, is never deeper.
// A rim apart from an edge, where GJK converges slowest, is checked against
// the rim's distance to the edge by brute force too.
TEST(FaceContact, IsTheDistanceOrDepthWhereItAnswers) {
  Rng rng{2024};
  int answered = 0, apart = 0, penetrating = 0, epa_short = 0, rims = 0, vertices = 0, deep_rims = 0, brute = 0;
  const int trials = 20000;
  double worst_apart = 0, worst_angle = 0, worst_epa = 0, worst_rim = 0, worst_bound = 0, worst_brute = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Case c = random_case(rng);
    const std::optional<derail::CylinderBoxContact> mine = closed_form(c);
    if (!mine) continue;
    const Cores k = cores_of(c);
    double distance = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    ASSERT_TRUE(bullet_contact(c, &distance, &normal)) << "trial " << trial;
    ++answered;
    EXPECT_GT(distance, mine->distance - 1e-9) << "trial " << trial << ": Bullet nearer or deeper";
    using Feature = derail::CylinderBoxContact::Feature;
    if (mine->distance >= 0) {
      ++apart;
      vertices += mine->feature == Feature::vertex;
      const Eigen::Vector3d on_cylinder = mine->on_box + mine->distance * mine->normal;
      EXPECT_NEAR(from_box_core(k, mine->on_box), kMargin, 1e-9) << "trial " << trial;
      EXPECT_NEAR(from_cylinder_core(k, on_cylinder), kMargin, 1e-9) << "trial " << trial;
      const double bound = sampled_separation(k, mine->normal) - 2 * kMargin;
      worst_bound = std::max(worst_bound, std::abs(bound - mine->distance));
      EXPECT_NEAR(bound, mine->distance, 1e-8) << "trial " << trial;
      worst_apart = std::max(worst_apart, distance - mine->distance);
      if (mine->feature == Feature::rim_on_edge) {
        ++rims;
        const double reference = rim_edge_distance(c, *mine);
        worst_rim = std::max(worst_rim, std::abs(mine->distance - reference));
        EXPECT_NEAR(mine->distance, reference, 1e-9) << "trial " << trial;
      }
    } else {
      ++penetrating;
      deep_rims += mine->feature == Feature::rim_on_edge;
      if (distance - mine->distance > 1e-6) ++epa_short;
      worst_epa = std::max(worst_epa, distance - mine->distance);
      Case moved = c;
      moved.cylinder.origin += (-mine->distance + 1e-6) * mine->normal;
      double parted = 0;
      Eigen::Vector3d ignored;
      ASSERT_TRUE(bullet_contact(moved, &parted, &ignored));
      EXPECT_GT(parted, 0.5e-6) << "trial " << trial;
      if (brute < 500) {
        ++brute;
        const double least = least_overlap(k);
        const double depth = -mine->distance - 2 * kMargin;
        worst_brute = std::max(worst_brute, depth - least);
        EXPECT_LT(depth, least + 1e-9) << "trial " << trial << ": deeper than the least overlap by " << depth - least << " m";
      }
    }
    const double angle = std::acos(std::clamp(mine->normal.dot(normal.normalized()), -1.0, 1.0));
    if ((mine->feature == Feature::face || mine->feature == Feature::edge) && std::abs(distance - mine->distance) < 1e-6 &&
        std::abs(distance) > 1e-5)
      worst_angle = std::max(worst_angle, angle);
  }
  std::printf("answered %d of %d: %d apart (%d vertices, %d rims on edges; planes within %.2g m, rims within %.2g m "
              "of brute force, GJK up to %.2g m further), %d in contact (%d rims in edges; EPA shallower by > 1 um in "
              "%d, by %.2g m at most; of %d, deeper than the brute-force least overlap by %.2g m at most), normal "
              "within %.2g rad of GJK's on faces and edges\n",
              answered, trials, apart, vertices, rims, worst_bound, worst_rim, worst_apart, penetrating, deep_rims,
              epa_short, worst_epa, brute, worst_brute, worst_angle);
  EXPECT_LT(worst_angle, 1e-4);
  // Every kind is exercised, and the closed form answers nearly every case.
  EXPECT_GT(answered, trials * 9 / 10);
  EXPECT_GT(vertices, 20);
  EXPECT_GT(rims, 200);
  EXPECT_GT(deep_rims, 500);
  EXPECT_GT(penetrating, 5000);
}

// The cull in front of the closed form (collision_cull.cpp's plane_apart)
// drops a pair when the plane across the pair's last normal holds the
// shapes more than a gap apart; sound only if the separation along a
// direction never exceeds the shapes' signed distance. Against Bullet's
// (never below the true one: GJK stops above it, EPA short of the depth)
// over random directions it never does, it is the textbook separation of
// the cores less the margins, and along the closed form's own normal of
// shapes apart it is their distance.
TEST(FaceContact, ASeparationAcrossAnyDirectionBoundsTheDistance) {
  Rng rng{41};
  int apart = 0;
  double worst_over = -INFINITY, worst_own = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Case c = random_case(rng);
    const Cores k = cores_of(c);
    double distance = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    ASSERT_TRUE(bullet_contact(c, &distance, &normal)) << "trial " << trial;
    auto separation = [&](const Eigen::Vector3d& u) {
      return derail::cylinder_box_separation(k.half, kMargin, u, k.centre, k.axis, k.r, k.h, kMargin);
    };
    for (int n = 0; n < 8; ++n) {
      const Eigen::Vector3d u = Eigen::Vector3d(rng(-1, 1), rng(-1, 1), rng(-1, 1)).normalized();
      const double s = separation(u);
      EXPECT_NEAR(s, separation_along(k, u) - 2 * kMargin, 1e-12) << "trial " << trial;
      EXPECT_LE(s, distance + 1e-12) << "trial " << trial;
      worst_over = std::max(worst_over, s - distance);
    }
    const std::optional<derail::CylinderBoxContact> mine = closed_form(c);
    if (!mine || !(mine->distance > 0)) continue;
    ++apart;
    EXPECT_NEAR(separation(mine->normal), mine->distance, 1e-9) << "trial " << trial;
    worst_own = std::max(worst_own, std::abs(separation(mine->normal) - mine->distance));
  }
  std::printf("separation at most %.2g m above Bullet's distance over 32 000 directions; along the closed form's "
              "own normal within %.2g m of its distance in %d cases apart\n",
              worst_over, worst_own, apart);
  EXPECT_GT(apart, 200);
}

// A sleeper's corner in a flange's rim, the cores overlapping 3 mm along
// the corner's diagonal, the rim's normal there halfway between its end
// face's and its side's: the vertex against the rim is a crease of the
// shapes' difference, never the way out; the rim comes out over an edge,
// less deep, by the brute-force least overlap.
TEST(FaceContact, ASleepersCornerInAFlangesRimComesOutOverAnEdge) {
  const Eigen::Vector3d sleeper(0.14 - kMargin, 1.3 - kMargin, 0.11 - kMargin);
  const double r = 0.458 - kMargin, h = 0.0125 - kMargin, diagonal = 0.003;
  const Eigen::Vector3d s = -Eigen::Vector3d::Ones().normalized(), w = Eigen::Vector3d(1, -1, 0).normalized();
  const Eigen::Vector3d axis = (s + w).normalized(), radial = (s - w).normalized();
  const Eigen::Vector3d rim_point = sleeper + diagonal * s;
  const Eigen::Vector3d centre = rim_point - r * radial - h * axis;
  auto c = derail::cylinder_box_contact(sleeper, kMargin, centre, axis, r, h, kMargin);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->feature, derail::CylinderBoxContact::Feature::rim_on_edge);
  const double least = least_overlap({sleeper, centre, axis, r, h});
  EXPECT_NEAR(-c->distance - 2 * kMargin, least, 1e-9);
  EXPECT_LT(least, diagonal - 1e-4);
}

// A pair's last step tried first (cylinder_box_contact's `last`: a rim on
// an edge, the features about the nearest vertex, or the least overlap)
// gives the distance the whole sequence gives, wherever it answers: each
// step is exact on its own, so only ties between features could tell them
// apart.
TEST(FaceContact, TheLastStepTriedFirstGivesTheSameDistance) {
  Rng rng{2024};
  using Step = derail::CylinderBoxStep;
  int first = 0, compared = 0;
  double worst = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Case c = random_case(rng);
    const std::optional<derail::CylinderBoxContact> plain = closed_form(c);
    for (Step hint : {Step::rim_x, Step::rim_y, Step::rim_z, Step::apart, Step::overlap}) {
      Step step = hint;
      const auto hinted = derail::cylinder_box_contact(c.box_half - Eigen::Vector3d::Constant(kMargin), kMargin,
                                                       c.cylinder.origin, c.cylinder.rotation.col(1),
                                                       c.radius - kMargin, c.half_height - kMargin, kMargin, &step);
      ASSERT_EQ(bool(hinted), bool(plain)) << "trial " << trial;
      if (!plain) continue;
      ++compared;
      first += step == hint;
      worst = std::max(worst, std::abs(hinted->distance - plain->distance));
      EXPECT_NEAR(hinted->distance, plain->distance, 1e-9) << "trial " << trial;
    }
  }
  std::printf("%d answers compared, %d by the step tried first, within %.2g m\n", compared, first, worst);
  EXPECT_GT(first, 20000);
}

// What the checks above hold the closed form's answer to, once it is
// given: apart, its points on both rounded surfaces and the planes across
// its normal as far apart; pressed in, moving out by its depth parts the
// shapes (Bullet's GJK) and, where `brute` asks, it is no deeper than the
// brute-force least overlap. Returns how far it is from the bound it meets.
double expect_exact(const Case& c, const derail::CylinderBoxContact& mine, bool brute, int trial) {
  const Cores k = cores_of(c);
  if (mine.distance >= 0) {
    const Eigen::Vector3d on_cylinder = mine.on_box + mine.distance * mine.normal;
    EXPECT_NEAR(from_box_core(k, mine.on_box), kMargin, 1e-9) << "trial " << trial;
    EXPECT_NEAR(from_cylinder_core(k, on_cylinder), kMargin, 1e-9) << "trial " << trial;
    const double bound = sampled_separation(k, mine.normal) - 2 * kMargin;
    EXPECT_NEAR(bound, mine.distance, 1e-8) << "trial " << trial;
    return std::abs(bound - mine.distance);
  }
  Case moved = c;
  moved.cylinder.origin += (-mine.distance + 1e-6) * mine.normal;
  double parted = 0;
  Eigen::Vector3d ignored;
  EXPECT_TRUE(bullet_contact(moved, &parted, &ignored));
  EXPECT_GT(parted, 0.5e-6) << "trial " << trial;
  if (!brute) return 0;
  const double least = least_overlap(k), found = -mine.distance - 2 * kMargin;
  EXPECT_LT(found, least + 1e-9) << "trial " << trial;
  return std::max(0.0, found - least);
}

// An axle lying across a wall's top, rolled and yawed a little (its ends
// 11 mm higher or lower at most), its middle from 5 mm above to 20 mm
// pressed in. Bullet's support point towards the top (an end of the axle)
// lies beyond the face, and the arris the axle crosses is not always one
// turned towards its centre: the closed form's last resort (every edge,
// vertex and rim, each certified) answers each, as exactly as the general
// cases above.
TEST(FaceContact, AnAxleAcrossAWallsTopIsAnsweredExactly) {
  Rng rng{77};
  int apart = 0, pressed = 0;
  double worst = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    Case c;
    c.radius = 0.085, c.half_height = 1.1;
    c.box_half = Eigen::Vector3d(2.5, 0.4, 0.3);
    c.cylinder.rotation = rotation(rng(-0.05, 0.05), rng(-0.01, 0.01), rng(-3.2, 3.2));
    const double depth = rng(-0.005, 0.02);
    c.cylinder.origin = Eigen::Vector3d(rng(-2, 2), rng(-0.3, 0.3), c.box_half.z() + c.radius - depth);
    const std::optional<derail::CylinderBoxContact> mine = closed_form(c);
    ASSERT_TRUE(mine) << "trial " << trial;
    (mine->distance >= 0 ? apart : pressed) += 1;
    worst = std::max(worst, expect_exact(c, *mine, mine->distance < 0 && pressed <= 20, trial));
  }
  std::printf("an axle across a wall's top: all %d answered (%d apart, %d pressed in), within %.2g m\n", trials,
              apart, pressed, worst);
  EXPECT_GT(apart, 20);
  EXPECT_GT(pressed, 100);
}

// Contacts that ktx-like-300kmh-dcp1 (closed_form) met and that, before the
// last resort and the further common points, went to GJK and EPA: a flange's
// rim just off a narrow strip's arris (seen edge-on, where Newton from 16
// starts leaves the minimum), a wheel's side face leaning on a wall's arris,
// a tread or a flange pressed on a rail clamp. Each recorded state (box core
// half extents; cylinder centre, axis, core radius and half height, in the
// box's frame; margins 2 mm) and 20 others about it (the centre moved by up
// to 2 mm, the axis turned by up to 5 mrad) are answered, exactly.
TEST(FaceContact, ContactsADerailmentMetAreAnsweredExactly) {
  struct Recorded {
    double box[3], centre[3], axis[3], r, h;
  };
  const Recorded recorded[] = {
      {{4.348, 0.048, 0.023}, {0.49860891381737815, 0.051924088037682004, 0.50885786217680073},
       {-0.0055771191334434162, 0.99902262631106553, 0.043848464747496638}, 0.486, 0.0105},
      {{4.348, 0.048, 0.023}, {-0.66846450443179606, 0.055086249802699938, 0.5072331831876874},
       {-0.023018345953939898, 0.99881892264396599, 0.042789198612405613}, 0.486, 0.0105},
      {{0.058, 0.028, 0.038}, {0.13076785683483649, 0.068402453084434267, 0.41873311589865569},
       {-0.019527181882198243, 0.99712199237380794, 0.073255863193517096}, 0.458, 0.0655},
      {{0.058, 0.028, 0.038}, {0.026511336845487676, 0.013626215492240079, 0.52010834056960131},
       {-0.016842884630880198, 0.99802271870130721, 0.060555513319287005}, 0.486, 0.0105},
      {{0.058, 0.028, 0.038}, {0.17712366706970784, 0.022695356200332251, 0.45513783032877264},
       {0.0070061302152500619, 0.99976605614002023, 0.020463311795425525}, 0.486, 0.0105},
      {{2.4867640449438206, 0.398, 0.299}, {-2.9617023508774878, -0.41042299733769433, 0.38363682024232854},
       {0.0028158329240640092, 0.9999812536721715, 0.0054372225608160657}, 0.486, 0.0105},
      {{2.4867640449438206, 0.398, 0.299}, {2.929003072252641, -0.47176634931937306, 0.38536790960344924},
       {0.0028724044398629241, 0.99994783309065083, 0.0098020605000057881}, 0.458, 0.0655},
      {{2.4867640449438206, 0.398, 0.299}, {2.2907704094033932, -0.42822796474454305, 0.57512296446411704},
       {-0.00019804641048502131, 0.99313832810275338, -0.11694538054530892}, 0.458, 0.0655},
  };
  Rng rng{5};
  int cases = 0, answered = 0, apart = 0;
  double worst = 0;
  for (const Recorded& rec : recorded)
    for (int j = 0; j <= 20; ++j, ++cases) {
      Case c;
      c.box_half = Eigen::Vector3d(rec.box[0], rec.box[1], rec.box[2]) + Eigen::Vector3d::Constant(kMargin);
      c.radius = rec.r + kMargin, c.half_height = rec.h + kMargin;
      const double jitter = j == 0 ? 0 : 1;
      c.cylinder.origin = Eigen::Vector3d(rec.centre[0], rec.centre[1], rec.centre[2]) +
                          jitter * 0.002 * Eigen::Vector3d(rng(-1, 1), rng(-1, 1), rng(-1, 1));
      const Eigen::Vector3d turn = jitter * 0.005 * Eigen::Vector3d(rng(-1, 1), rng(-1, 1), rng(-1, 1));
      const Eigen::Vector3d axis =
          (Eigen::Vector3d(rec.axis[0], rec.axis[1], rec.axis[2]) + turn).normalized();
      const Eigen::Vector3d u = axis.unitOrthogonal();
      c.cylinder.rotation.col(0) = u, c.cylinder.rotation.col(1) = axis, c.cylinder.rotation.col(2) = u.cross(axis);
      const std::optional<derail::CylinderBoxContact> mine = closed_form(c);
      if (!mine) continue;
      ++answered;
      apart += mine->distance >= 0;
      worst = std::max(worst, expect_exact(c, *mine, j % 4 == 0, cases));
    }
  std::printf("recorded contacts and their neighbours: %d of %d answered (%d apart), within %.2g m\n", answered,
              cases, apart, worst);
  EXPECT_GE(answered, cases * 95 / 100);
  EXPECT_GT(apart, 20);
}

// A sleeper's corner pressed 2 mm into a wheel's side face, square to it
// and away from its rim: the way out is along the axis, by 2 mm.
TEST(FaceContact, ASleepersCornerInAWheelsSideFace) {
  const Eigen::Vector3d sleeper(0.14 - kMargin, 1.3 - kMargin, 0.11 - kMargin);
  const double r = 0.43 - kMargin, h = 0.055 - kMargin, depth = 0.002;
  const Eigen::Vector3d axis = Eigen::Vector3d::Ones().normalized();  // away from the box, out of its corner
  const Eigen::Vector3d centre = sleeper + (h - depth) * axis + 0.1 * Eigen::Vector3d(1, -1, 0).normalized();
  auto c = derail::cylinder_box_contact(sleeper, kMargin, centre, axis, r, h, kMargin);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->feature, derail::CylinderBoxContact::Feature::end_face);
  EXPECT_NEAR(-c->distance - 2 * kMargin, depth, 1e-12);
  EXPECT_NEAR(c->normal.dot(axis), 1.0, 1e-12);
  EXPECT_NEAR(least_overlap({sleeper, centre, axis, r, h}), depth, 1e-9);
}

TEST(FaceContact, TreadOnASleeperTopAndOnItsArris) {
  const Eigen::Vector3d sleeper(0.14 - kMargin, 1.3 - kMargin, 0.11 - kMargin);
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  const double r = 0.43 - kMargin, h = 0.055 - kMargin;
  // Over the top, 3 mm deep: the top face, 3 mm.
  auto top = derail::cylinder_box_contact(sleeper, kMargin, {0.05, 0.6, 0.11 + 0.43 - 0.003}, axis, r, h,
                                               kMargin);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->distance, -0.003, 1e-12);
  EXPECT_NEAR(top->normal.z(), 1.0, 1e-12);
  // Between two sleepers, resting on this one's arris (the edge along y at
  // x = +0.14): the normal from the rounded arris to the axle's axis.
  const Eigen::Vector3d edge(0.14 - kMargin, 0.6, 0.11 - kMargin);
  const Eigen::Vector3d centre = edge + Eigen::Vector3d(0.3, 0, 0.3).normalized() * (0.43 + kMargin - 0.004);
  auto arris = derail::cylinder_box_contact(sleeper, kMargin, centre, axis, r, h, kMargin);
  ASSERT_TRUE(arris);
  EXPECT_NEAR(arris->distance, -0.004, 1e-12);
  EXPECT_NEAR(arris->normal.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(arris->normal.z(), std::sqrt(0.5), 1e-12);
  // A yawed wheel's rim pressed as deep into the arris (the cores overlap):
  // the least overlap over all directions, a rim in an edge.
  const Eigen::Vector3d yawed = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) * axis;
  auto rim = derail::cylinder_box_contact(sleeper, kMargin, centre, yawed, r, h, kMargin);
  ASSERT_TRUE(rim);
  EXPECT_EQ(rim->feature, derail::CylinderBoxContact::Feature::rim_on_edge);
  const double least = least_overlap({sleeper, centre, yawed, r, h});
  EXPECT_NEAR(-rim->distance - 2 * kMargin, least, 1e-9);
  EXPECT_GT(least, 0.0);
}

// The derailments onto DCP Type 1 with the closed form (simulation.
// narrow_phase: closed_form): bounded as with GJK (no 1 ms sample gains 1 %
// of the energy), the wall struck, and the wagon's wheelsets held within
// the wall's free travel plus 0.1 m (test_containment's bound).
TEST(FaceContact, DerailmentsOntoTheDcpStayBoundedAndContained) {
  for (const char* file : {"wagon-52kmh-dcp1.yaml", "ktx-like-300kmh-dcp1.yaml"}) {
    SCOPED_TRACE(file);
    derail::World w(derail::test::load(file, {{"simulation.narrow_phase", "closed_form"}}));
    derail::test::expect_bounded_derailment(w, 2.0);
    bool struck = false;
    for (const derail::Event& e : w.events()) struck = struck || e.type == "dcp_contact";
    EXPECT_TRUE(struck);
    if (std::string(file) != "wagon-52kmh-dcp1.yaml") continue;
    for (const derail::BodyInfo& b : w.bodies()) {
      if (b.name.rfind("wheelset", 0) != 0) continue;
      EXPECT_LT(std::abs(w.state({int(&b - w.bodies().data())}).position.y()), 0.68 - 0.40 + 0.1) << b.name;
    }
  }
}

// A collision world of its own with derail's algorithms installed: a scene
// for the bit-for-bit tests below to add shapes to. A scene's destructor
// calls leave() while its objects still exist.
struct CollisionScene {
  btDefaultCollisionConfiguration config;
  derail::CollisionCull cull;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  void leave() {
    while (world.getNumCollisionObjects() > 0) world.removeCollisionObject(world.getCollisionObjectArray()[0]);
  }
};

// Bullet's basis of a rotation.
btMatrix3x3 basis_of(const Eigen::Matrix3d& r) {
  btMatrix3x3 basis;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) basis[i][k] = r(i, k);
  return basis;
}

// The rejection test in front of GJK changes nothing: a flange wandering
// about a rail head's hull (5 m of a rounded head, as world_build.cpp
// makes it) for 4000 steps gives the same manifold points, step by step
// and bit for bit, with the test (CollisionCull, narrow_phase gjk) as with
// Bullet's own algorithm. Its hull test proves pairs apart by planes across
// a few directions that GJK would have found apart.
TEST(FaceContact, TheCullChangesNoContactOnARailHead) {
  struct Scene : CollisionScene {
    btConvexHullShape head;
    btCylinderShape flange{btVector3(0.458, 0.0125, 0.458)};
    btCollisionObject rail, wheel;
    explicit Scene(bool culled) {
      if (culled) cull.install(dispatcher, false);
      // A 72 mm head, its top a 300 mm crown, its corners 13 mm radii.
      for (double x : {-2.5, 2.5}) {
        for (int i = 0; i <= 16; ++i) {
          const double phi = M_PI * i / 16;  // around the head, field side to gauge side
          const double y = -0.036 * std::cos(phi), z = 0.013 * std::sin(phi) + 0.001 * std::sin(phi) * std::sin(phi);
          head.addPoint(btVector3(x, y, z), false);
        }
        head.addPoint(btVector3(x, -0.036, -0.05), false);
        head.addPoint(btVector3(x, 0.036, -0.05), false);
      }
      head.recalcLocalAabb();
      head.setMargin(0.001);
      flange.setMargin(kMargin);
      rail.setCollisionShape(&head);
      wheel.setCollisionShape(&flange);
      world.addCollisionObject(&rail);
      world.addCollisionObject(&wheel);
    }
    ~Scene() { leave(); }
  };
  Scene plain(false), culled(true);
  Rng rng{7};
  Eigen::Vector3d at(0.3, 0.08, 0.458 + 0.02);
  double yaw = 0, roll = 0;
  int touching = 0;
  for (int step = 0; step < 4000; ++step) {
    at += Eigen::Vector3d(rng(-0.004, 0.004), rng(-0.003, 0.003), rng(-0.003, 0.003));
    at.y() = std::clamp(at.y(), -0.12, 0.12);
    at.z() = std::clamp(at.z(), 0.458 - 0.015, 0.458 + 0.06);
    yaw = std::clamp(yaw + rng(-0.005, 0.005), -0.05, 0.05);
    roll = std::clamp(roll + rng(-0.005, 0.005), -0.05, 0.05);
    for (Scene* scene : {&plain, &culled}) {
      scene->wheel.setWorldTransform(btTransform(basis_of(rotation(yaw, roll, 0)), bt(at)));
      scene->world.performDiscreteCollisionDetection();
    }
    int points = 0;
    ASSERT_TRUE(derail::test::same_manifolds(plain.dispatcher, culled.dispatcher, &points)) << "step " << step;
    touching += points > 0;
  }
  // The flange met the head often, and left it often.
  EXPECT_GT(touching, 400);
  EXPECT_LT(touching, 3600);
}

// The compound algorithm CollisionCull installs (Bullet's own, less its
// repeated bookkeeping) changes nothing either (the cull in place in both
// worlds): a wheelset (two treads, two
// flanges and an axle, as world_build.cpp makes it) tumbling over three
// sleepers, a clamp and a rail head for 4000 steps gives the same manifolds,
// in the same order, with the same points bit for bit, as Bullet's; its
// children meet the track objects and leave them (child algorithms made
// and freed) many times.
TEST(FaceContact, TheLeanCompoundAlgorithmIsBulletsBitForBit) {
  struct Scene : CollisionScene {
    btCylinderShape tread{btVector3(0.43, 0.0625, 0.43)}, flange{btVector3(0.458, 0.0125, 0.458)},
        axle{btVector3(0.09, 0.75, 0.09)};
    btCompoundShape wheelset;
    btBoxShape sleeper{btVector3(0.13, 1.3, 0.1)}, clamp{btVector3(0.05, 0.04, 0.04)};
    btConvexHullShape head;
    std::vector<btCollisionObject> track = std::vector<btCollisionObject>(5);
    btCollisionObject body;
    explicit Scene(bool lean) {
      cull.install(dispatcher, false, lean);
      for (btConvexInternalShape* shape : {static_cast<btConvexInternalShape*>(&tread), static_cast<btConvexInternalShape*>(&flange),
                                           static_cast<btConvexInternalShape*>(&axle), static_cast<btConvexInternalShape*>(&sleeper),
                                           static_cast<btConvexInternalShape*>(&clamp)})
        shape->setMargin(kMargin);
      auto child = [&](btCollisionShape* shape, double y) {
        btTransform t;
        t.setIdentity();
        t.setOrigin(btVector3(0, y, 0));
        wheelset.addChildShape(t, shape);
      };
      for (double side : {1.0, -1.0}) {
        child(&tread, side * 0.78);
        child(&flange, side * 0.71);
      }
      child(&axle, 0);
      for (double x : {-2.5, 2.5}) {
        for (int i = 0; i <= 16; ++i) {
          const double phi = M_PI * i / 16;
          head.addPoint(btVector3(x, -0.036 * std::cos(phi), 0.013 * std::sin(phi)), false);
        }
        head.addPoint(btVector3(x, -0.036, -0.05), false);
        head.addPoint(btVector3(x, 0.036, -0.05), false);
      }
      head.recalcLocalAabb();
      head.setMargin(0.001);
      const std::pair<btCollisionShape*, btVector3> placed[5] = {
          {&sleeper, btVector3(-0.6, 0, -0.27)}, {&sleeper, btVector3(0, 0, -0.27)}, {&sleeper, btVector3(0.6, 0, -0.27)},
          {&clamp, btVector3(0, 0.62, -0.13)}, {&head, btVector3(0, 0.75, 0)}};
      for (int i = 0; i < 5; ++i) {
        track[size_t(i)].setCollisionShape(placed[i].first);
        track[size_t(i)].setWorldTransform(btTransform(btMatrix3x3::getIdentity(), placed[i].second));
        world.addCollisionObject(&track[size_t(i)]);
      }
      body.setCollisionShape(&wheelset);
      world.addCollisionObject(&body);
    }
    ~Scene() { leave(); }
  };
  Scene plain(false), lean(true);
  Rng rng{11};
  Eigen::Vector3d at(-0.9, 0.0, 0.5);
  double yaw = 0, roll = 0, pitch = 0;
  int points = 0, changes = 0, previous = -1;
  for (int step = 0; step < 4000; ++step) {
    at += Eigen::Vector3d(rng(-0.004, 0.008), rng(-0.006, 0.006), rng(-0.006, 0.006));
    if (at.x() > 0.9) at.x() = -0.9;
    // Now and then dropped onto a sleeper, so that several children meet
    // it in the same step (the order they are processed in then shows).
    if (step % 100 == 0) at = Eigen::Vector3d(rng(-0.7, 0.7), rng(-0.1, 0.1), 0.27);
    at.y() = std::clamp(at.y(), -0.2, 0.2);
    at.z() = std::clamp(at.z(), 0.3, 0.55);
    yaw = std::clamp(yaw + rng(-0.01, 0.01), -0.2, 0.2);
    roll = std::clamp(roll + rng(-0.01, 0.01), -0.1, 0.1);
    pitch += rng(0.0, 0.05);
    for (Scene* scene : {&plain, &lean}) {
      scene->body.setWorldTransform(btTransform(basis_of(rotation(yaw, roll, pitch)), bt(at)));
      scene->world.performDiscreteCollisionDetection();
    }
    ASSERT_TRUE(derail::test::same_manifolds(plain.dispatcher, lean.dispatcher, &points)) << "step " << step;
    changes += plain.dispatcher.getNumManifolds() != previous;
    previous = plain.dispatcher.getNumManifolds();
  }
  EXPECT_GT(points, 2000);   // its children met the track often
  EXPECT_GT(changes, 100);   // and child algorithms came and went
}

}  // namespace
