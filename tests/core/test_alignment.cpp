// The track alignment (core/src/alignment/alignment.hpp): straights, arcs
// and clothoids against their closed forms, the cant's frame, the inverse
// projection, bad segment lists, and the curving formulas by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "../../core/src/alignment/alignment.hpp"

namespace derail::alignment {
namespace {

using Kind = SegmentSpec::Kind;

SegmentSpec straight(double length) { return {Kind::straight, length, 0, true, 0}; }
SegmentSpec transition(double length) { return {Kind::transition, length, 0, true, 0}; }
SegmentSpec curve(double length, double radius, bool left, double cant) {
  return {Kind::curve, length, radius, left, cant};
}

TEST(Alignment, StraightIsTheXAxis) {
  const Alignment a = Alignment::straight(100);
  const Frame f = a.at(37.5);
  EXPECT_NEAR((f.origin - Eigen::Vector3d(37.5, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.axes - Eigen::Matrix3d::Identity()).norm(), 0, 1e-15);
  EXPECT_EQ(f.curvature, 0.0);
  EXPECT_EQ(a.length(), 100.0);
  // Beyond the end: the tangent extended.
  EXPECT_NEAR(a.at(120).origin.x(), 120, 1e-12);
}

// A circular curve of radius R turning left from the origin: the centre
// line is (R sin(s/R), R (1 - cos(s/R))).
TEST(Alignment, CurveIsACircle) {
  const double r = 400;
  for (const bool left : {true, false}) {
    const Alignment a({curve(300, r, left, 0)});
    const double side = left ? 1 : -1;
    for (const double s : {0.0, 12.3, 150.0, 299.0}) {
      const Frame f = a.at(s);
      EXPECT_NEAR(f.origin.x(), r * std::sin(s / r), 1e-9) << s;
      EXPECT_NEAR(f.origin.y(), side * r * (1 - std::cos(s / r)), 1e-9) << s;
      EXPECT_NEAR(f.heading, side * s / r, 1e-14) << s;
      EXPECT_DOUBLE_EQ(f.curvature, side / r);
    }
  }
}

// A clothoid from a straight into a curve of radius R over L: with
// A^2 = R L, x = s - s^5/(40 A^4) + s^9/(3456 A^8) - s^13/(599040 A^12),
// y = s^3/(6 A^2) - s^7/(336 A^6) + s^11/(42240 A^10) - s^15/(9676800 A^14)
// (the Fresnel series; the next terms are below 1e-11 m here).
TEST(Alignment, TransitionIsAClothoid) {
  const double r = 400, l = 120, a2 = r * l;
  const Alignment a({straight(50), transition(l), curve(100, r, true, 0.16)});
  for (const double u : {30.0, 77.7, 120.0}) {
    const Frame f = a.at(50 + u);
    const double x = u - std::pow(u, 5) / (40 * a2 * a2) + std::pow(u, 9) / (3456 * std::pow(a2, 4)) -
                     std::pow(u, 13) / (599040 * std::pow(a2, 6));
    const double y = std::pow(u, 3) / (6 * a2) - std::pow(u, 7) / (336 * std::pow(a2, 3)) +
                     std::pow(u, 11) / (42240 * std::pow(a2, 5)) - std::pow(u, 15) / (9676800 * std::pow(a2, 7));
    EXPECT_NEAR(f.origin.x(), 50 + x, 1e-8) << u;
    EXPECT_NEAR(f.origin.y(), y, 1e-8) << u;
    EXPECT_NEAR(f.heading, u * u / (2 * a2), 1e-14) << u;
    EXPECT_NEAR(f.curvature, u / a2, 1e-15) << u;
    EXPECT_NEAR(f.cant, 0.16 * u / l, 1e-15) << u;  // ramped linearly with the curvature
  }
  // The curve goes on from the clothoid's end with its heading and position.
  const Frame end = a.at(170), next = a.at(170 + 1e-6);
  EXPECT_NEAR((next.origin - end.origin).norm(), 1e-6, 1e-12);
  EXPECT_NEAR(next.heading - end.heading, 1e-6 / r, 1e-12);
}

// The cant rolls the frame about the tangent, raising the outer rail: for
// a left curve the right rail, roll = asin(h / 1.5 m) > 0; the frame stays
// orthonormal.
TEST(Alignment, CantRaisesTheOuterRail) {
  for (const bool left : {true, false}) {
    const Alignment a({curve(200, 400, left, 0.15)});
    const Frame f = a.at(80);
    EXPECT_NEAR((f.axes.transpose() * f.axes - Eigen::Matrix3d::Identity()).norm(), 0, 1e-14);
    EXPECT_NEAR(f.axes.determinant(), 1, 1e-14);
    const double roll = std::asin(0.15 / kCantBase);
    EXPECT_NEAR(f.roll, left ? roll : -roll, 1e-15);
    // The rail heads at +-0.75 m: the outer one 75 mm up, the inner one 75 mm down.
    const Eigen::Vector3d left_rail = f.origin + f.axes.col(1) * 0.75, right_rail = f.origin - f.axes.col(1) * 0.75;
    EXPECT_NEAR(left_rail.z(), left ? -0.075 : 0.075, 1e-12);
    EXPECT_NEAR(right_rail.z(), left ? 0.075 : -0.075, 1e-12);
  }
}

// A point placed in the frame at station s comes back with its station,
// offset and height, from a hint or from nowhere.
TEST(Alignment, ProjectionInvertsTheFrame) {
  const Alignment a({straight(40), transition(80), curve(150, 300, false, 0.12), transition(60), straight(50)});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> along(0, a.length()), side(-3, 3), up(-0.5, 4);
  for (int i = 0; i < 200; ++i) {
    const double s = along(rng), y = side(rng), z = up(rng);
    const Frame f = a.at(s);
    const Eigen::Vector3d p = f.origin + f.axes * Eigen::Vector3d(0, y, z);
    for (const double hint : {-1.0, std::max(0.0, s - 1.5)}) {
      const Station st = a.project(p, hint);
      EXPECT_NEAR(st.s, s, 1e-8) << i;
      EXPECT_NEAR(st.offset, y, 1e-8) << i;
      EXPECT_NEAR(st.height, z, 1e-8) << i;
    }
  }
}

TEST(Alignment, BadSegmentsAreRefused) {
  auto index_of = [](const std::vector<SegmentSpec>& s) {
    try {
      Alignment a(s);
    } catch (const AlignmentError& e) {
      return e.index;
    }
    return -1;
  };
  EXPECT_EQ(index_of({straight(10), curve(50, 0, true, 0)}), 1);       // radius zero
  EXPECT_EQ(index_of({straight(10), curve(50, -300, true, 0)}), 1);    // negative
  EXPECT_EQ(index_of({transition(30), curve(50, 300, true, 0.21)}), 1);  // cant beyond 200 mm
  EXPECT_EQ(index_of({straight(10), curve(50, 300, true, 0.1)}), 1);   // cant steps up without a transition
  EXPECT_EQ(index_of({curve(50, 300, true, 0.1), curve(50, 300, false, 0.1)}), 1);  // reverse curve, cant flips
  EXPECT_EQ(index_of({straight(10), transition(20), transition(20)}), 1);  // two transitions in a row
  EXPECT_EQ(index_of({straight(0)}), 0);
  EXPECT_EQ(index_of({straight(10), curve(50, 300, true, 0)}), -1);    // a curvature jump without cant: allowed
}

// The curving formulas by hand, for R = 400 m, h = 160 mm, s = 1.5 m.
TEST(Alignment, CurvingFormulasByHand) {
  const double g = 9.81;
  const double v = balancing_speed(400, 0.16, g);
  EXPECT_NEAR(v * v, g * 400 * 0.16 / 1.5, 1e-9);  // v^2 = g R h / s: 20.46 m/s, 73.7 km/h
  EXPECT_NEAR(cant_deficiency(400, 0.16, v, g), 0, 1e-12);
  EXPECT_NEAR(cant_deficiency(400, 0.16, 1.5 * v, g), 0.16 * 1.25, 1e-12);  // 1.5 v: 2.25 h needed
  // In the track plane, a = v^2/R cos(phi) - g sin(phi): ~0 at balance (sin vs tan: 0.6 %).
  EXPECT_NEAR(unbalanced_acceleration(400, 0.16, v, g), v * v / 400 * (std::cos(std::asin(0.16 / 1.5)) - 1), 1e-12);
  // Overturning of a rigid vehicle with its CG 2 m up: v^2 = g R (0.75 + 2 tan phi) / (2 - 0.75 tan phi).
  const double t = std::tan(std::asin(0.16 / 1.5));
  EXPECT_NEAR(std::pow(overturning_speed(400, 0.16, 2.0, g), 2), g * 400 * (0.75 + 2 * t) / (2 - 0.75 * t), 1e-9);
  // Nadal: 70 deg flange, mu 0.3: (tan 70 - 0.3) / (1 + 0.3 tan 70) = 1.342.
  EXPECT_NEAR(nadal_limit(70 * M_PI / 180, 0.3), (std::tan(70 * M_PI / 180) - 0.3) / (1 + 0.3 * std::tan(70 * M_PI / 180)), 1e-15);
  EXPECT_NEAR(nadal_limit(70 * M_PI / 180, 0.3), 1.3416, 1e-4);
}

}  // namespace
}  // namespace derail::alignment
