// The on-rail wheel-rail contact element (core/src/wheel_rail.cpp): contact
// geometry, Hertz normal force, creep forces, flange contact, on the real
// S1002 / 60E1 1:40 pair and on synthetic profiles with known answers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "derail/wheel_rail.hpp"

namespace {

using derail::ContactPatch;
using derail::ContactSpec;
using derail::Mat3;
using derail::TrackSpec;
using derail::Vec3;
using derail::WheelContact;
using derail::WheelRailContact;
using derail::WheelsetContact;
using derail::WheelsetSpec;
using derail::WheelsetState;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
constexpr double kLoad = 120e3;  // [N] per wheelset (12.2 t axle)

std::string asset(const std::string& name) { return std::string(DERAIL_SOURCE_DIR) + "/assets/profiles/" + name; }

const WheelRailContact& real_contact() {
  static const WheelRailContact c(derail::read_wheel_profile(asset("S1002.prw")),
                                  derail::read_rail_profile(asset("60E1_1in40.prr")), TrackSpec{},
                                  WheelsetSpec{}, ContactSpec{});
  return c;
}

// --- synthetic profiles with known geometry ---------------------------------
// Wheel: a tread of conicity `cone` up to s = 10 mm, a straight 70 degree
// flank up to 28 mm, a flat flange top to s = 45 mm.
// Rail (upright): crown of radius 300 mm over |y| <= 20 mm, then on the gauge
// side a 20 mm corner radius down to 75 degrees and a straight 75 degree
// face; on the field side a 75 degree face. The corner touches the 70
// degree flank tangentially, so flange contact is one point at 70 degrees.
constexpr double kCrown = 0.300;
constexpr double kRootS = 10.0;  // [mm] end of the synthetic tread

std::string write_file(const std::string& name, const std::string& body) {
  static const derail::test::TempDir dir;  // per process: ctest runs tests in parallel
  const auto p = dir.path() / name;
  std::ofstream(p) << "! synthetic profile for test_wheel_rail.cpp\n  point.begin\n" << body << "  point.end\n";
  return p.string();
}

derail::ProfileTable synthetic_wheel(double cone) {
  std::string body;
  const double t70 = std::tan(70 * kDeg);
  for (double s = -60.0; s <= 45.0 + 1e-9; s += 0.25) {  // mm
    const double root = cone * kRootS;
    double w = s <= kRootS ? cone * s : std::min(28.0, root + (s - kRootS) * t70);
    body += std::to_string(s) + " " + std::to_string(w) + "\n";
  }
  const std::string path = write_file("wheel.prw", body);
  auto t = derail::read_wheel_profile(path);
  std::filesystem::remove(path);
  return t;
}

derail::ProfileTable synthetic_rail() {
  // Table convention: y towards the gauge side, height; written to the file
  // as (-y, depth) like 60E1_1in40.prr.
  const double R = kCrown * 1e3, rho = 20.0, t75 = std::tan(75 * kDeg);
  const double ya = 20.0, ha = -ya * ya / (2 * R), beta = std::atan(ya / R);
  const double cy = ya - rho * std::sin(beta), cz = ha - rho * std::cos(beta);
  std::string body;
  auto add = [&](double y, double h) { body += std::to_string(-y) + " " + std::to_string(-h) + "\n"; };
  // field face, crown, corner, gauge face (in increasing table y)
  const double hf = -ya * ya / (2 * R);
  for (double h = -40.0; h < hf; h += 0.5) add(-ya - (hf - h) / t75, h);
  for (double y = -ya; y <= ya + 1e-9; y += 0.25) add(y, -y * y / (2 * R));
  for (double phi = beta + 0.5 * kDeg; phi <= 75 * kDeg + 1e-9; phi += 0.5 * kDeg)
    add(cy + rho * std::sin(phi), cz + rho * std::cos(phi));
  const double ye = cy + rho * std::sin(75 * kDeg), he = cz + rho * std::cos(75 * kDeg);
  for (double h = he - 0.5; h >= -40.0; h -= 0.5) add(ye + (he - h) / t75, h);
  const std::string path = write_file("rail.prr", body);
  auto t = derail::read_rail_profile(path);
  std::filesystem::remove(path);
  return t;
}

const WheelRailContact& cylinder_contact() {  // contact angle 0 on the crown: no spin
  static const WheelRailContact c(synthetic_wheel(0.0), synthetic_rail(), TrackSpec{}, WheelsetSpec{}, ContactSpec{});
  return c;
}

const WheelRailContact& cone_contact() {  // 1:40 tread and a 70 degree flange
  static const WheelRailContact c(synthetic_wheel(1.0 / 40), synthetic_rail(), TrackSpec{}, WheelsetSpec{},
                                  ContactSpec{});
  return c;
}

// --- helpers ------------------------------------------------------------------
WheelsetState resting(double y, double z, double roll = 0) {
  WheelsetState s;
  s.position = Vec3(0, y, z);
  s.rotation = Eigen::AngleAxisd(roll, Vec3::UnitX()).toRotationMatrix();
  s.velocity = Vec3::Zero();
  s.angular_velocity = Vec3::Zero();
  s.mass = 0;
  s.inv_inertia = Mat3::Zero();
  return s;
}

// A wheelset like the study's (1270 kg, inertia in the track frame).
void give_mass(WheelsetState& s) {
  s.mass = 1270;
  s.inv_inertia = Vec3(1 / 700.0, 1 / 110.0, 1 / 700.0).asDiagonal();
}

// Height at which `wheel` of a level (or rolled) wheelset shifted by y
// carries `load` vertically (bisection; the force falls with height).
double height_for_wheel_load(const WheelRailContact& c, int wheel, double y, double load, double roll = 0) {
  double lo = c.nominal_radius() - 0.02, hi = c.nominal_radius() + 0.05;
  for (int i = 0; i < 200 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f = c.compute(resting(y, mid, roll), 0).wheel[std::size_t(wheel)].vertical_force;
    (f < load ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

const ContactPatch& dominant(const WheelContact& w) {
  int best = 0;
  for (int j = 1; j < w.patches; ++j)
    if (w.patch[std::size_t(j)].normal_force > w.patch[std::size_t(best)].normal_force) best = j;
  return w.patch[std::size_t(best)];
}

// Independent closed forms (ContactSpec defaults: E = 210 GPa, nu = 0.28).
double e_star() { return 210e9 / (2 * (1 - 0.28 * 0.28)); }
double shear() { return 210e9 / (2 * (1 + 0.28)); }
double hertz_k(double r) { return 4.0 / 3.0 * e_star() * std::sqrt(std::sqrt(r * kCrown)); }
double hertz_c(double n, double r) { return std::cbrt(3 * n * std::sqrt(r * kCrown) / (4 * e_star())); }
// Kalker's table (a/b = 1) at nu = 0.25 and 0.5, linearly to nu = 0.28.
double c11() { return 4.12 + (5.20 - 4.12) * 0.12; }
double c22() { return 3.67 + (3.98 - 3.67) * 0.12; }
double c23() { return 1.47 + (1.63 - 1.47) * 0.12; }

// --- geometry -------------------------------------------------------------------
TEST(WheelRailGeometry, RailsAndWheelsPlacedFromProfiles) {
  const WheelRailContact& c = real_contact();
  // Flange back to tape circle from the S1002 data (the corner arc ends on
  // the back face at 70 mm).
  EXPECT_NEAR(c.flange_back(), 0.070, 0.01e-3);
  EXPECT_NEAR(c.tape_circle_y(0), 1.360 / 2 + c.flange_back(), 1e-15);
  EXPECT_DOUBLE_EQ(c.tape_circle_y(1), -c.tape_circle_y(0));
  // Gauge points 14 mm below the top, 1435 mm apart: find the gauge face
  // point of the rail table independently and place it.
  const auto rail = derail::read_rail_profile(asset("60E1_1in40.prr"));
  double g = 0;
  for (double y = rail.max_y(); y > 0; y -= 1e-7)
    if (rail.value(y) >= -0.014) {
      g = y;
      break;
    }
  EXPECT_NEAR(c.rail_origin_y(0) - g, 1.435 / 2, 1e-6);   // left rail: gauge side towards -y
  EXPECT_NEAR(c.rail_origin_y(1) + g, -1.435 / 2, 1e-6);  // right rail: gauge side towards +y
  // Flange region from the EN 13715 reference height (10 mm).
  EXPECT_NEAR(c.flange_region_start(), 0.0375, 0.5e-3);
}

TEST(WheelRailGeometry, RollingRadiusFollowsConing) {
  const WheelRailContact& c = real_contact();
  const double r0 = c.rolling_radius(0, 0);
  EXPECT_NEAR(r0, 0.430, 0.5e-3);
  EXPECT_DOUBLE_EQ(c.rolling_radius(1, 0), r0);
  std::printf("[ conicity ] S1002 / 60E1 1:40, gauge 1435, b2b 1360:\n");
  for (double y : {1e-3, 2e-3, 3e-3, 4e-3}) {
    const double left_out = c.rolling_radius(0, y), left_in = c.rolling_radius(0, -y);
    // Shifted towards its flange a wheel rolls on a larger radius.
    EXPECT_GT(left_out, r0) << y;
    EXPECT_LT(left_in, r0) << y;
    // Mirror symmetry of the two wheels.
    EXPECT_NEAR(c.rolling_radius(1, -y), left_out, 1e-12);
    EXPECT_NEAR(c.rolling_radius(1, y), left_in, 1e-12);
    const double lambda = (left_out - c.rolling_radius(1, y)) / (2 * y);
    std::printf("[ conicity ]   y = %.0f mm: r_L - r_R = %.3f mm, lambda = %.3f\n", y * 1e3,
                (left_out - c.rolling_radius(1, y)) * 1e3, lambda);
    if (y >= 2e-3) {
      EXPECT_GT(lambda, 0.05) << y;
      EXPECT_LT(lambda, 0.3) << y;
    }
  }
  // The synthetic 1:40 cone on a crown has exactly 1/40.
  const WheelRailContact& k = cone_contact();
  const double lam = (k.rolling_radius(0, 2e-3) - k.rolling_radius(1, 2e-3)) / 4e-3;
  EXPECT_NEAR(lam, 1.0 / 40, 1e-4);
}

// --- static normal contact --------------------------------------------------------
TEST(WheelRailStatic, CentredWheelsetIsSymmetricAndCarriesTheLoad) {
  const WheelRailContact& c = real_contact();
  for (double load : {40e3, kLoad, 200e3}) {
    const double z = c.equilibrium_height(load);
    const WheelsetContact r = c.compute(resting(0, z), 0);
    ASSERT_TRUE(r.wheel[0].in_contact && r.wheel[1].in_contact);
    EXPECT_NEAR(r.wheel[0].normal_force, r.wheel[1].normal_force, 1e-9 * load);
    EXPECT_NEAR(r.wheel[0].lateral_force, -r.wheel[1].lateral_force, 1e-9 * load);
    // Each wheel's lateral force is the gravitational (contact angle) part,
    // towards the track centre.
    EXPECT_LT(r.wheel[0].lateral_force, 0);
    EXPECT_NEAR(r.force.z(), load, 1e-3 * load);
    EXPECT_NEAR(r.force.y(), 0, 1e-9 * load);
    EXPECT_NEAR(r.torque.norm(), 0, 1e-9 * load);
    EXPECT_EQ(r.wheel[0].patches, 1);
    EXPECT_LT(r.wheel[0].contact_angle, 5 * kDeg);
    EXPECT_GT(r.wheel[0].contact_angle, 0.5 * kDeg);
  }
}

TEST(WheelRailStatic, OverlapMatchesHertzClosedForm) {
  for (const WheelRailContact* c : {&real_contact(), &cylinder_contact()}) {
    const double touch = c->equilibrium_height(0);
    const double z = c->equilibrium_height(kLoad);
    const WheelsetContact r = c->compute(resting(0, z), 0);
    const ContactPatch& p = r.wheel[0].patch[0];
    // Closed form: N cos(gamma) = W/2, delta = (N / K)^(2/3), and the
    // wheelset sinks by delta / cos(gamma) from first touch.
    const double gamma = p.contact_angle;
    const double n = kLoad / 2 / std::cos(gamma);
    const double delta = std::pow(n / hertz_k(p.rolling_radius), 2.0 / 3.0);
    const double sink = touch - z;
    std::printf("[ hertz    ] gamma %.2f deg, N %.0f N, delta %.2f um, sink %.2f um\n", gamma / kDeg, n,
                delta * 1e6, sink * 1e6);
    EXPECT_NEAR(sink * std::cos(gamma), delta, 0.01 * delta);
    EXPECT_NEAR(p.overlap, delta, 0.01 * delta);
    EXPECT_NEAR(p.normal_force, n, 2e-3 * n);
    EXPECT_NEAR(p.stiffness, hertz_k(p.rolling_radius), 1e-9 * p.stiffness);
    EXPECT_NEAR(r.wheel[0].penetration, p.overlap, 1e-15);
  }
}

TEST(WheelRailStatic, HuntCrossleyDamping) {
  const WheelRailContact& c = real_contact();
  const double z = c.equilibrium_height(kLoad);
  WheelsetState s = resting(0, z);
  const double n0 = c.compute(s, 0).wheel[0].normal_force;
  s.velocity = Vec3(0, 0, -0.01);  // approaching the rails at 10 mm/s
  const WheelsetContact a = c.compute(s, 0);
  const ContactPatch& p = a.wheel[0].patch[0];
  EXPECT_NEAR(p.overlap_rate, 0.01 * std::cos(p.contact_angle), 1e-12);
  EXPECT_NEAR(p.normal_force, n0 * (1 + 1.5 * 15 * p.overlap_rate), 1e-9 * n0);
  s.velocity = Vec3(0, 0, 0.1);  // separating fast: the contact does not pull
  const WheelsetContact b = c.compute(s, 0);
  EXPECT_TRUE(b.wheel[0].in_contact);
  EXPECT_EQ(b.wheel[0].normal_force, 0.0);
  EXPECT_EQ(b.force.norm(), 0.0);
}

TEST(WheelRailStatic, LiftedOrDisplacedWheelsHaveNoContact) {
  const WheelRailContact& c = real_contact();
  const double touch = c.equilibrium_height(0);
  // Lifted 1 mm: no force, but the gap is known (the hand-over needs it).
  WheelsetContact r = c.compute(resting(0, touch + 1e-3), 0);
  for (const WheelContact& w : r.wheel) {
    EXPECT_FALSE(w.in_contact);
    EXPECT_EQ(w.patches, 0);
    EXPECT_EQ(w.force.norm(), 0.0);
    EXPECT_NEAR(w.min_gap, 1e-3, 1e-9);
    EXPECT_GT(w.flange_gap, 1e-3);
  }
  EXPECT_EQ(r.force.norm(), 0.0);
  EXPECT_EQ(r.torque.norm(), 0.0);
  // Lifted on one side by roll: only the other wheel carries.
  r = c.compute(resting(0, touch + 1.4e-3, -0.002), 0);
  EXPECT_TRUE(r.wheel[0].in_contact);
  EXPECT_FALSE(r.wheel[1].in_contact);
  // Displaced 0.3 m sideways: nothing under either wheel.
  r = c.compute(resting(0.3, touch - 1e-3), 0);
  EXPECT_FALSE(r.wheel[0].in_contact);
  EXPECT_FALSE(r.wheel[1].in_contact);
  EXPECT_EQ(r.force.norm(), 0.0);
}

// --- flange contact ----------------------------------------------------------------
TEST(WheelRailFlange, S1002ClimbsOntoTheFlangeBeyondTheClearance) {
  // Left wheel of a level wheelset carrying 60 kN, pushed towards its flange.
  const WheelRailContact& c = real_contact();
  const double clearance = c.flangeway_clearance();
  const double v = kLoad / 2;
  auto at = [&](double y) { return c.compute(resting(y, height_for_wheel_load(c, 0, y, v)), 0).wheel[0]; };
  EXPECT_GT(clearance, 4e-3);
  EXPECT_LT(clearance, 10e-3);

  const WheelContact before = at(clearance - 0.1e-3);
  EXPECT_GT(before.flange_gap, 0);
  EXPECT_LT(before.contact_angle, 45 * kDeg);
  const WheelContact after = at(clearance + 0.4e-3);
  EXPECT_LE(after.flange_gap, 0);
  const ContactPatch& f = dominant(after);
  EXPECT_GE(f.wheel_s, c.flange_region_start());
  EXPECT_GT(f.contact_angle, 60 * kDeg);
  EXPECT_LT(f.contact_angle, 75 * kDeg);
  // No creep at rest: L/V is the tangent of the contact angle (Nadal with mu = 0).
  EXPECT_NEAR(-after.lateral_force / after.vertical_force, std::tan(after.contact_angle), 0.02 * 2.7);

  // Lateral stiffness on the tread vs. across the flange contact.
  const double k_tread = std::abs(at(clearance - 3e-3).lateral_force - at(clearance - 4e-3).lateral_force) / 1e-3;
  const double k_flange = std::abs(after.lateral_force - at(clearance).lateral_force) / 0.4e-3;
  std::printf("[ flange   ] clearance %.3f mm; angle %.1f deg at +0.4 mm; k_tread %.3g N/m, k_flange %.3g N/m\n",
              clearance * 1e3, f.contact_angle / kDeg, k_tread, k_flange);
  EXPECT_GT(k_flange, 10 * k_tread);
}

TEST(WheelRailFlange, TreadAndFlangeAreTwoPatches) {
  // Synthetic 1:40 tread and 70 degree flank: with the tread held down, a
  // shift past the clearance presses the flange as a second contact.
  const WheelRailContact& c = cone_contact();
  const double clearance = c.flangeway_clearance();
  EXPECT_GT(clearance, 1e-3);
  const double z = height_for_wheel_load(c, 0, clearance - 0.5e-3, kLoad / 2);
  auto at = [&](double y) { return c.compute(resting(y, z), 0).wheel[0]; };
  const WheelContact near = at(clearance - 0.05e-3);
  EXPECT_EQ(near.patches, 1);
  EXPECT_GT(near.flange_gap, 0);
  const WheelContact pressed = at(clearance + 0.1e-3);
  ASSERT_EQ(pressed.patches, 2);
  EXPECT_LE(pressed.flange_gap, 0);
  EXPECT_NEAR(pressed.patch[0].contact_angle, std::atan(1.0 / 40), 0.1 * kDeg);
  EXPECT_NEAR(pressed.patch[1].contact_angle, 70 * kDeg, 1.0 * kDeg);
  EXPECT_LT(pressed.patch[0].wheel_s, kRootS * 1e-3);
  EXPECT_GT(pressed.patch[1].wheel_s, c.flange_region_start());
  std::printf("[ flange   ] synthetic 1:40 + 70 deg: clearance %.3f mm, patches at %.2f and %.2f deg\n",
              clearance * 1e3, pressed.patch[0].contact_angle / kDeg, pressed.patch[1].contact_angle / kDeg);
  // The flange force is along its normal: mostly lateral, towards the centre.
  EXPECT_LT(pressed.patch[1].force.y(), -2.5 * pressed.patch[1].force.z());
  const double k_tread = std::abs(at(clearance - 0.5e-3).lateral_force - at(clearance - 1.0e-3).lateral_force) / 0.5e-3;
  const double k_flange = std::abs(at(clearance + 0.1e-3).lateral_force - at(clearance + 0.05e-3).lateral_force) / 0.05e-3;
  EXPECT_GT(k_flange, 10 * k_tread);
}

// --- creep ----------------------------------------------------------------------------
struct Rolling {
  WheelsetState state;
  double rc = 0;  // depth of the contact point below the axle
};

// Centred wheelset at the equilibrium height rolling at `speed` without slip.
Rolling rolling(const WheelRailContact& c, double speed) {
  Rolling r;
  r.state = resting(0, c.equilibrium_height(kLoad));
  const WheelsetContact w = c.compute(r.state, 0);
  r.rc = r.state.position.z() - w.wheel[0].patch[0].point.z();
  r.state.velocity = Vec3(speed, 0, 0);
  r.state.angular_velocity = Vec3(0, speed / r.rc, 0);
  return r;
}

TEST(WheelRailCreep, LongitudinalLinearAndSaturated) {
  const WheelRailContact& c = cylinder_contact();
  const double speed = 10;
  Rolling r = rolling(c, speed);
  const double xi = 1e-5;  // wheel surface slower than the track: braking creep
  r.state.angular_velocity.y() = speed * (1 - xi) / r.rc;
  const WheelsetContact w = c.compute(r.state, 0);
  for (const WheelContact& wc : w.wheel) {
    const ContactPatch& p = wc.patch[0];
    EXPECT_NEAR(p.creepage_long, xi, 1e-9);
    const double f11 = shear() * std::pow(hertz_c(p.normal_force, p.rolling_radius), 2) * c11();
    EXPECT_NEAR(p.f11, f11, 1e-6 * f11);
    EXPECT_NEAR(p.creep_long, -f11 * xi, 0.01 * f11 * xi);
    EXPECT_NEAR(wc.force.x(), -f11 * xi, 0.01 * f11 * xi);
  }
  // The creep torque spins the wheelset up (towards pure rolling).
  EXPECT_GT(w.torque.y(), 0);

  r.state.angular_velocity.y() = speed * (1 - 0.02) / r.rc;  // 2 % slip: full sliding
  const WheelsetContact s = c.compute(r.state, 0);
  for (const WheelContact& wc : s.wheel) {
    const ContactPatch& p = wc.patch[0];
    EXPECT_NEAR(std::hypot(p.creep_long, p.creep_lat), 0.3 * p.normal_force, 0.01 * 0.3 * p.normal_force);
    EXPECT_LT(p.creep_long, 0);
  }
  // Same on the real profiles (where spin adds a lateral component).
  Rolling q = rolling(real_contact(), speed);
  q.state.angular_velocity.y() = speed * (1 - 0.02) / q.rc;
  for (const WheelContact& wc : real_contact().compute(q.state, 0).wheel) {
    const ContactPatch& p = wc.patch[0];
    EXPECT_NEAR(std::hypot(p.creep_long, p.creep_lat), 0.3 * p.normal_force, 0.01 * 0.3 * p.normal_force);
  }
}

TEST(WheelRailCreep, LateralLinearAndSaturated) {
  const WheelRailContact& c = cylinder_contact();
  const double speed = 10;
  Rolling r = rolling(c, speed);
  const double xi = 1e-5;
  r.state.velocity.y() = xi * speed;  // sliding sideways to the left
  const WheelsetContact w = c.compute(r.state, 0);
  for (const WheelContact& wc : w.wheel) {
    const ContactPatch& p = wc.patch[0];
    EXPECT_NEAR(p.creepage_lat, xi, 1e-3 * xi);
    const double f22 = shear() * std::pow(hertz_c(p.normal_force, p.rolling_radius), 2) * c22();
    EXPECT_NEAR(p.f22, f22, 1e-6 * f22);
    // (the grid leaves a residual contact angle of ~1e-5 rad: its spin term is tiny but counted)
    EXPECT_LT(std::abs(p.f23 * p.spin), 0.05 * f22 * xi);
    EXPECT_NEAR(p.creep_lat, -f22 * xi - p.f23 * p.spin, 0.01 * f22 * xi);
    EXPECT_NEAR(p.f23, shear() * std::pow(hertz_c(p.normal_force, p.rolling_radius), 3) * c23(), 1e-6 * p.f23);
  }
  r.state.velocity.y() = 0.03 * speed;
  for (const WheelContact& wc : c.compute(r.state, 0).wheel) {
    EXPECT_NEAR(wc.force.y(), -0.3 * wc.normal_force, 0.01 * 0.3 * wc.normal_force);
  }
}

TEST(WheelRailCreep, SpinOfTheConedTreadOpposesGravitationalStiffness) {
  // Rolling on a coned contact the wheel spins about the contact normal;
  // Kalker's f23 term pushes each wheel outwards, against the inward
  // component of its normal force, whichever way it rolls.
  const WheelRailContact& c = real_contact();
  Rolling r = rolling(c, 10);
  const WheelsetContact still = c.compute(resting(0, r.state.position.z()), 0);
  const WheelsetContact fwd = c.compute(r.state, 0);
  const ContactPatch& p = fwd.wheel[0].patch[0];
  EXPECT_NEAR(p.spin, -std::sin(p.contact_angle) / r.rc, 1e-9);
  EXPECT_GT(p.creep_lat, 0);
  // Linear value, reduced by the saturation curve (u = F / mu N).
  const double lin = p.f23 * std::sin(p.contact_angle) / r.rc;
  const double u = lin / (0.3 * p.normal_force);
  EXPECT_NEAR(p.creep_lat, 0.3 * p.normal_force * (u - u * u / 3 + u * u * u / 27), 0.01 * lin);
  EXPECT_GT(fwd.wheel[0].lateral_force, still.wheel[0].lateral_force);
  EXPECT_LT(fwd.wheel[1].lateral_force, still.wheel[1].lateral_force);
  r.state.velocity.x() = -10;
  r.state.angular_velocity.y() = -10 / r.rc;
  const WheelsetContact back = c.compute(r.state, 0);
  EXPECT_NEAR(back.wheel[0].patch[0].creep_lat, p.creep_lat, 1e-9 * lin);
}

TEST(WheelRailCreep, BackwardEulerLimitAndSingleContactForm) {
  const WheelRailContact& c = cylinder_contact();
  Rolling r = rolling(c, 0.5);
  give_mass(r.state);
  r.state.angular_velocity.y() *= 1 - 1e-4;
  r.state.velocity.y() = 1e-4 * 0.5;
  // dt -> 0: Kalker exactly; c dt / m_eff << 1 here.
  const WheelsetContact k = c.compute(r.state, 0);
  const WheelsetContact e = c.compute(r.state, 1e-10);
  for (int i = 0; i < 2; ++i) {
    const ContactPatch& pk = k.wheel[std::size_t(i)].patch[0];
    const ContactPatch& pe = e.wheel[std::size_t(i)].patch[0];
    EXPECT_NEAR(pe.creep_long, pk.creep_long, 1e-5 * std::abs(pk.creep_long));
    EXPECT_NEAR(pe.creep_lat, pk.creep_lat, 1e-5 * std::abs(pk.creep_lat));
  }
  // One wheel in contact (the other lifted by roll): F = F_lin / (1 + c dt / m_eff),
  // 1 / m_eff = 1/m + (r x t) . I^-1 (r x t).
  const double dt = 0.5e-3;
  WheelsetState s = resting(0, height_for_wheel_load(c, 0, 0, kLoad / 2, -0.003), -0.003);
  give_mass(s);
  const WheelsetContact g = c.compute(s, 0);
  const double rc = s.position.z() - g.wheel[0].patch[0].point.z();
  s.velocity = Vec3(0.5, 1e-5, 0);
  s.angular_velocity = Vec3(0, 0.5 * (1 - 1e-4) / rc, 0);
  const WheelsetContact one = c.compute(s, dt);
  ASSERT_FALSE(one.wheel[1].in_contact);
  const ContactPatch& p = one.wheel[0].patch[0];
  const Vec3 arm = p.point - s.position;
  double be[2];
  for (int dir = 0; dir < 2; ++dir) {
    const Vec3 t = dir == 0 ? p.tangent_long : p.tangent_lat;
    const Vec3 rt = arm.cross(t);
    const double inv_m = 1 / s.mass + rt.dot(s.inv_inertia * rt);
    const double damper = (dir == 0 ? p.f11 : p.f22) / 0.5;
    EXPECT_GT(damper * dt * inv_m, 1.0);  // the regime where it matters
    be[dir] = (dir == 0 ? p.linear_long : p.linear_lat) / (1 + damper * dt * inv_m);
  }
  // ... then saturated (here barely: u << 1).
  const double u = std::hypot(be[0], be[1]) / (0.3 * p.normal_force);
  const double sat = 1 - u / 3 + u * u / 27;
  EXPECT_NEAR(p.creep_long, be[0] * sat, 1e-9 * std::abs(be[0]));
  EXPECT_NEAR(p.creep_lat, be[1] * sat, 1e-9 * std::abs(be[1]));
  EXPECT_LT(std::abs(p.creep_long), 0.1 * std::abs(p.linear_long));
}

TEST(WheelRailCreep, BackwardEulerGivesTheEndOfStepSlip) {
  // Both wheels in contact at low speed (c dt / m_eff >> 1): the creep
  // forces equal the linear law applied to the slip after the step, with the
  // wheelset moved by these forces alone.
  const WheelRailContact& c = cylinder_contact();
  const double dt = 0.5e-3, speed = 0.2;
  Rolling r = rolling(c, speed);
  give_mass(r.state);
  r.state.angular_velocity.y() *= 1 - 5e-6;
  r.state.angular_velocity.z() = 2e-6;
  r.state.velocity.y() = 1e-6;
  const WheelsetContact w = c.compute(r.state, dt);
  Vec3 f = Vec3::Zero(), tau = Vec3::Zero();
  for (const WheelContact& wc : w.wheel)
    for (int j = 0; j < wc.patches; ++j) {
      const ContactPatch& p = wc.patch[std::size_t(j)];
      const Vec3 ft = p.creep_long * p.tangent_long + p.creep_lat * p.tangent_lat;
      f += ft;
      tau += (p.point - r.state.position).cross(ft);
    }
  const Vec3 v1 = r.state.velocity + dt * f / r.state.mass;
  const Vec3 w1 = r.state.angular_velocity + dt * (r.state.inv_inertia * tau);
  for (const WheelContact& wc : w.wheel) {
    const ContactPatch& p = wc.patch[0];
    const Vec3 slip = v1 + w1.cross(p.point - r.state.position);
    const double want_long = -p.f11 / speed * slip.dot(p.tangent_long);
    // (the spin term is taken at the start of the step)
    const double want_lat =
        -p.f22 / speed * slip.dot(p.tangent_lat) - p.f23 * r.state.angular_velocity.dot(p.normal) / speed;
    EXPECT_NEAR(p.creep_long, want_long, 1e-3 * std::abs(p.linear_long) + 1e-3 * std::abs(want_long));
    EXPECT_NEAR(p.creep_lat, want_lat, 1e-3 * std::abs(p.linear_lat) + 1e-3 * std::abs(want_lat));
    EXPECT_LT(std::abs(p.creep_long), 0.2 * std::abs(p.linear_long));  // strongly reduced here
  }
}

TEST(WheelRailCreep, BackwardEulerKeepsLowSpeedCreepStable) {
  // Integrate the wheelset's spin alone with the 0.5 ms step at 0.2 m/s:
  // with the backward-Euler form the slip decays without overshoot growth;
  // the plain (explicit) Kalker force makes it blow up to a sliding cycle.
  const WheelRailContact& c = cylinder_contact();
  const double dt = 0.5e-3, speed = 0.2;
  for (bool implicit : {true, false}) {
    Rolling r = rolling(c, speed);
    give_mass(r.state);
    const double omega0 = r.state.angular_velocity.y();
    r.state.angular_velocity.y() = omega0 * (1 - 1e-3);
    if (!implicit) r.state.mass = 0;  // disables the backward-Euler form
    const double slip0 = std::abs(r.state.angular_velocity.y() - omega0);
    double peak = 0, last = 0;
    for (int step = 0; step < 200; ++step) {
      const WheelsetContact w = c.compute(r.state, dt);
      r.state.angular_velocity.y() += dt * w.torque.y() / 110.0;
      last = std::abs(r.state.angular_velocity.y() - omega0);
      peak = std::max(peak, last);
    }
    if (implicit) {
      EXPECT_LE(peak, slip0);
      EXPECT_LT(last, 1e-6 * slip0);
    } else {
      EXPECT_GT(peak, 10 * slip0);
    }
  }
}

// --- symmetry, determinism, cost -----------------------------------------------------
WheelsetState busy_state(const WheelRailContact& c) {
  WheelsetState s = resting(3e-3, c.equilibrium_height(kLoad) + 0.1e-3);
  s.rotation = (Eigen::AngleAxisd(2e-3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.5e-3, Vec3::UnitX())).toRotationMatrix();
  s.velocity = Vec3(8, 0.02, -0.003);
  s.angular_velocity = Vec3(0.01, 8 / 0.4301, 0.02);
  give_mass(s);
  return s;
}

TEST(WheelRailContactState, MirrorSymmetry) {
  // Mirroring the state in the track's x-z plane mirrors the forces and
  // swaps the wheels.
  const WheelRailContact& c = real_contact();
  const WheelsetState s = busy_state(c);
  const Mat3 m = Vec3(1, -1, 1).asDiagonal();
  WheelsetState t = s;
  t.position = m * s.position;
  t.rotation = m * s.rotation * m;
  t.velocity = m * s.velocity;
  t.angular_velocity = -(m * s.angular_velocity);
  t.inv_inertia = m * s.inv_inertia * m;
  const WheelsetContact a = c.compute(s, 0.5e-3), b = c.compute(t, 0.5e-3);
  for (int i = 0; i < 2; ++i) {
    const WheelContact& wa = a.wheel[std::size_t(i)];
    const WheelContact& wb = b.wheel[std::size_t(1 - i)];
    ASSERT_EQ(wa.patches, wb.patches);
    EXPECT_NEAR((m * wa.force - wb.force).norm(), 0, 1e-6 * wa.force.norm());
    EXPECT_NEAR(wa.contact_angle, wb.contact_angle, 1e-9);
  }
  EXPECT_NEAR((-(m * a.torque) - b.torque).norm(), 0, 1e-6 * a.torque.norm() + 1e-6);
}

TEST(WheelRailContactState, OverlappingRunsSplitAtAProminentHump) {
  // A rail with two crowns (R 300 mm at y = +-10 mm, the dip between them
  // 1/6 mm deep) under a cylindrical tread: two contacts, still two when
  // pressed so far that the overlap runs through the dip, one once the dip
  // is shallow compared with the overlap.
  std::vector<double> h;
  const double step = 0.1e-3, y0 = -0.035;
  for (int i = 0; i <= 700; ++i) {
    const double y = y0 + step * i;
    const double crown = -std::min((y - 0.01) * (y - 0.01), (y + 0.01) * (y + 0.01)) / (2 * kCrown);
    const double face = std::abs(y) > 0.025 ? -(std::abs(y) - 0.025) * 4.0 : 0.0;
    h.push_back(crown + face);
  }
  const WheelRailContact c(synthetic_wheel(0.0), derail::ProfileTable(h, y0, step), TrackSpec{}, WheelsetSpec{},
                           ContactSpec{});
  const double touch = c.equilibrium_height(0);
  const double dip = 0.01 * 0.01 / (2 * kCrown);
  auto patches = [&](double overlap) { return c.compute(resting(0, touch - overlap), 0).wheel[0]; };
  const WheelContact apart = patches(0.5 * dip);  // two separate runs
  const WheelContact merged = patches(1.5 * dip);  // one run, prominent hump
  const WheelContact flat = patches(2.5 * dip);    // one run, hump < half the overlap
  EXPECT_EQ(apart.patches, 2);
  ASSERT_EQ(merged.patches, 2);
  EXPECT_EQ(flat.patches, 1);
  // The two patches sit on the two crowns (rail y = -+10 mm, in s order:
  // field side first) and share the load.
  EXPECT_NEAR(merged.patch[0].rail_y, -0.010, 1e-3);
  EXPECT_NEAR(merged.patch[1].rail_y, 0.010, 1e-3);
  EXPECT_NEAR(merged.patch[0].normal_force, merged.patch[1].normal_force, 0.02 * merged.patch[0].normal_force);
  EXPECT_NEAR(merged.patch[0].overlap, 1.5 * dip, 0.01 * dip);
}

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }
bool same_bits(const Vec3& x, const Vec3& y) {
  return same_bits(x.x(), y.x()) && same_bits(x.y(), y.y()) && same_bits(x.z(), y.z());
}

TEST(WheelRailDeterminism, SameStateSameBits) {
  const WheelRailContact& c = real_contact();
  const WheelsetState s = busy_state(c);
  const WheelRailContact copy = c;
  const WheelsetContact a = c.compute(s, 0.5e-3);
  c.compute(resting(0, 0.4), 0.5e-3);  // no hidden state between calls
  const WheelsetContact b = copy.compute(s, 0.5e-3);
  EXPECT_TRUE(same_bits(a.force, b.force));
  EXPECT_TRUE(same_bits(a.torque, b.torque));
  for (int i = 0; i < 2; ++i) {
    const WheelContact& wa = a.wheel[std::size_t(i)];
    const WheelContact& wb = b.wheel[std::size_t(i)];
    ASSERT_EQ(wa.patches, wb.patches);
    EXPECT_TRUE(same_bits(wa.point, wb.point) && same_bits(wa.normal_force, wb.normal_force) &&
                same_bits(wa.contact_angle, wb.contact_angle) && same_bits(wa.flange_gap, wb.flange_gap) &&
                same_bits(wa.penetration, wb.penetration));
    for (int j = 0; j < wa.patches; ++j) {
      const ContactPatch& pa = wa.patch[std::size_t(j)];
      const ContactPatch& pb = wb.patch[std::size_t(j)];
      EXPECT_TRUE(same_bits(pa.force, pb.force) && same_bits(pa.normal, pb.normal) &&
                  same_bits(pa.creep_long, pb.creep_long) && same_bits(pa.creep_lat, pb.creep_lat));
    }
  }
  EXPECT_GT(a.force.z(), 0.5 * kLoad);
}

TEST(WheelRailContactState, ForceIsContinuousAlongALateralSweep) {
  // Conformal parts of S1002 / 60E1 make the deepest point jump along the
  // patch; the patch force must not (steps of 10 um, loaded wheelset).
  const WheelRailContact& c = real_contact();
  const double z = c.equilibrium_height(kLoad);
  WheelsetContact prev = c.compute(resting(0, z), 0);
  double worst = 0;
  for (double y = 10e-6; y <= 1e-3; y += 10e-6) {
    const WheelsetContact cur = c.compute(resting(y, z), 0);
    worst = std::max(worst, std::abs(cur.wheel[0].lateral_force - prev.wheel[0].lateral_force));
    prev = cur;
  }
  // ~ lateral stiffness * 10 um plus a little: far below a jump in contact angle.
  EXPECT_LT(worst, 500.0);
}

}  // namespace

// A wheel off its rail that cannot come back is not looked at (the world
// passes looked_at false): no force, its gaps +infinity as for a wheel
// beside its rail; the other wheel's result is the same bit for bit.
TEST(WheelRail, AWheelNotLookedAtHasNoGapsAndLeavesTheOtherAlone) {
  const WheelRailContact& c = real_contact();
  WheelsetState st = resting(0.004, c.equilibrium_height(kLoad) - 0.001);
  give_mass(st);
  st.velocity = Vec3(14, 0.1, 0);
  for (const std::array<bool, 2> active : {std::array<bool, 2>{false, false}, std::array<bool, 2>{false, true}}) {
    const WheelsetContact all = c.compute(st, 5e-4, active);
    const WheelsetContact one = c.compute(st, 5e-4, active, {false, true});
    EXPECT_TRUE(std::isfinite(all.wheel[0].min_gap));
    EXPECT_TRUE(std::isinf(one.wheel[0].min_gap));
    EXPECT_TRUE(std::isinf(one.wheel[0].flange_gap));
    EXPECT_EQ(one.wheel[0].normal_force, 0.0);
    EXPECT_EQ(one.wheel[1].min_gap, all.wheel[1].min_gap);
    EXPECT_EQ(one.wheel[1].flange_gap, all.wheel[1].flange_gap);
    EXPECT_EQ(one.wheel[1].normal_force, all.wheel[1].normal_force);
    EXPECT_EQ(one.force, all.force);
  }
}
