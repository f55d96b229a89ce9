// The cylinder-box rejection test in front of Bullet's GJK
// (derail/cylinder_cull.hpp): it may only say "apart" when the shapes are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "derail/cylinder_cull.hpp"
#include "test_support.hpp"

namespace {

// A wheel tread as the world builds it: radius 0.43 m, 0.11 m wide.
constexpr double kR = 0.43;
constexpr double kH = 0.055;

Eigen::Matrix3d box_axes(const Eigen::Vector3d& half, const Eigen::Matrix3d& rotation) {
  return rotation * half.asDiagonal();
}

// Distance from a point to the solid cylinder (axis y).
double point_cylinder_distance(const Eigen::Vector3d& p) {
  const double radial = std::max(std::hypot(p.x(), p.z()) - kR, 0.0);
  const double axial = std::max(std::abs(p.y()) - kH, 0.0);
  return std::hypot(radial, axial);
}

// The box's distance to the cylinder from a dense grid through its volume:
// every point of the box is within half a cell diagonal of a grid point, so
// the true distance is at least this minus half of `cell`.
double sampled_distance(const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes, int n,
                        double* cell) {
  double best = INFINITY;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector3d t(2.0 * i / n - 1, 2.0 * j / n - 1, 2.0 * k / n - 1);
        best = std::min(best, point_cylinder_distance(centre + axes * t));
      }
  // A grid cell's diagonal is at most the sum of its edges.
  *cell = 2.0 / n * (axes.col(0).norm() + axes.col(1).norm() + axes.col(2).norm());
  return best;
}

TEST(CylinderCull, BoxUnderTheWheelIsNotApart) {
  // A sleeper top 1 mm below the tread.
  const Eigen::Vector3d half(0.14, 1.3, 0.11);
  EXPECT_FALSE(derail::cylinder_box_apart(kR, kH, {0, 0, -kR - 0.001 - 0.11},
                                          box_axes(half, Eigen::Matrix3d::Identity()), 0.02));
}

TEST(CylinderCull, BoxInTheBoundingBoxCornerIsApart) {
  // A clamp ahead of and below the wheel: inside its axis-aligned bounding
  // box (which Bullet's broadphase tests), but 0.1 m from the round rim.
  const Eigen::Vector3d half(0.06, 0.03, 0.04);
  const Eigen::Vector3d centre(0.40, 0.0, -0.40);
  EXPECT_TRUE(std::abs(centre.x()) - half.x() < kR && std::abs(centre.z()) - half.z() < kR);
  EXPECT_TRUE(derail::cylinder_box_apart(kR, kH, centre, box_axes(half, Eigen::Matrix3d::Identity()),
                                         0.02));
}

TEST(CylinderCull, BoxBesideTheWheelFaceIsApartOnlyBeyondTheGap) {
  const Eigen::Vector3d half(0.06, 0.03, 0.04);
  const Eigen::Matrix3d axes = box_axes(half, Eigen::Matrix3d::Identity());
  // Face of the box 25 mm and 15 mm from the wheel's side face, rim height.
  EXPECT_TRUE(derail::cylinder_box_apart(kR, kH, {0, kH + 0.025 + half.y(), -0.3}, axes, 0.02));
  EXPECT_FALSE(derail::cylinder_box_apart(kR, kH, {0, kH + 0.015 + half.y(), -0.3}, axes, 0.02));
}

// Random boxes of all sizes and orientations around the wheel: whenever the
// test says apart, the sampled distance says so too.
TEST(CylinderCull, NeverCallsTouchingShapesApart) {
  derail::test::Uniform uniform{12345};
  const double gap = 0.02;
  int apart = 0, close = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Vector3d half(uniform(0.01, 0.3), uniform(0.01, 0.3), uniform(0.01, 0.3));
    const Eigen::Vector3d centre(uniform(-0.8, 0.8), uniform(-0.5, 0.5), uniform(-0.8, 0.8));
    const Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const Eigen::Matrix3d axes = box_axes(half, q.normalized().toRotationMatrix());
    double cell = 0;
    const double d = sampled_distance(centre, axes, 24, &cell);
    if (derail::cylinder_box_apart(kR, kH, centre, axes, gap)) {
      ++apart;
      EXPECT_GT(d + cell / 2, gap) << "trial " << trial << ": sampled distance " << d;
    } else if (d < gap) {
      ++close;
    }
  }
  // Both outcomes occur: the trials test the rejection, not just one branch.
  EXPECT_GT(apart, 300);
  EXPECT_GT(close, 300);
}

}  // namespace
