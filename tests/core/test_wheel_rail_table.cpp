// The table method of the wheel-rail element (contact.method: table) held
// against the scan it is built from, over random states of the running
// envelope: shift, yaw, roll, height and the motion that makes creep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "derail/scenario_load.hpp"
#include "derail/wheel_rail.hpp"
#include "derail/world.hpp"

namespace {

using derail::Mat3;
using derail::Vec3;
using derail::WheelRailContact;
using derail::WheelsetContact;
using derail::WheelsetState;

struct Setup {
  derail::Scenario sc;
  double wheel_load = 0;  // the study wagon's static wheel load [N]
};

const Setup& setup() {
  static const Setup s = [] {
    Setup r;
    r.sc = derail::load_scenario(DERAIL_SOURCE_DIR "/scenarios/wagon-52kmh-straight.yaml");
    const derail::VehicleSpec& v = r.sc.vehicle;
    const double mass = v.body->mass + 2 * (v.bogie.frame.mass + 2 * v.wheelset.mass);
    r.wheel_load = mass * r.sc.simulation.gravity / 8;
    return r;
  }();
  return s;
}

WheelRailContact make_contact(double sample_step = WheelRailContact::kSampleStep) {
  const Setup& s = setup();
  return WheelRailContact(derail::read_wheel_profile(s.sc.vehicle.wheelset.profile.path),
                          derail::read_rail_profile(s.sc.track.rail.profile.path), s.sc.track,
                          s.sc.vehicle.wheelset, s.sc.contact, sample_step);
}

Mat3 pose(double yaw, double roll) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
}

struct Sweep {
  // |difference| / static wheel load, per wheel in contact: of the normal
  // force and of the total force, table against scan; and of the scan
  // against a scan five times finer (its own discretisation).
  std::vector<double> normal, total, scan_normal, scan_total;
  int scanned = 0;  // wheels the table handed to the scan
  int wheels = 0;
};

// Random states: shift within the flangeway clearance plus 2 mm (flange
// contact included), yaw within 10 mrad, the roll that levels the two
// wheels' gaps plus up to 0.2 mrad, the deeper wheel's overlap from a
// quarter to three times the static one's, and the motion of a wheelset
// rolling at 52 km/h with lateral, yaw and spin creep.
Sweep sweep(int states, double max_shift) {
  const Setup& s = setup();
  WheelRailContact scan = make_contact();
  WheelRailContact table = make_contact();
  table.use_table();
  const WheelRailContact fine = make_contact(WheelRailContact::kSampleStep / 5);
  const double q0 = s.wheel_load;
  const double z0 = scan.equilibrium_height(2 * q0);
  const double r0 = s.sc.vehicle.wheelset.wheel_radius;
  const double v = 52 / 3.6;
  // Hertz: the static overlap of one wheel, as a vertical one on the tread.
  WheelsetState rest;
  rest.position = Vec3(0, 0, z0);
  rest.rotation = Mat3::Identity();
  rest.velocity = rest.angular_velocity = Vec3::Zero();
  rest.mass = 0;
  rest.inv_inertia = Mat3::Zero();
  const double static_overlap = -scan.compute(rest, 0).wheel[0].min_gap;
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> u(-1, 1);
  Sweep out;
  for (int i = 0; i < states; ++i) {
    WheelsetState st;
    const double y = max_shift * u(rng), yaw = 0.01 * u(rng);
    st.position = Vec3(0, y, z0);
    st.rotation = pose(yaw, 0);
    st.velocity = Vec3(v, 0.1 * u(rng), 0.01 * u(rng));
    st.angular_velocity = Vec3::Zero();
    st.mass = s.sc.vehicle.wheelset.mass;
    st.inv_inertia = Mat3::Identity() / 600.0;
    WheelsetContact c = scan.compute(st, 0);
    const double roll = (c.wheel[0].min_gap - c.wheel[1].min_gap) / 1.5 + 2e-4 * u(rng);
    st.rotation = pose(yaw, roll);
    c = scan.compute(st, 0);
    const double gap = std::min(c.wheel[0].min_gap, c.wheel[1].min_gap);
    st.position.z() -= gap + static_overlap * (0.25 + 2.75 * 0.5 * (1 + u(rng)));
    st.angular_velocity = st.rotation * Vec3(0, v / r0 * (1 + 0.003 * u(rng)), 0) +
                          Vec3(0.01 * u(rng), 0, 0.1 * u(rng));
    const WheelsetContact a = scan.compute(st, 5e-4), b = table.compute(st, 5e-4), f = fine.compute(st, 5e-4);
    for (int w = 0; w < 2; ++w) {
      ++out.wheels;
      derail::WheelContact g;
      if (!table.table_geometry(w, st.position, st.rotation, g)) ++out.scanned;
      if (a.wheel[w].normal_force == 0 && b.wheel[w].normal_force == 0) continue;
      out.normal.push_back(std::abs(a.wheel[w].normal_force - b.wheel[w].normal_force) / q0);
      out.total.push_back((a.wheel[w].force - b.wheel[w].force).norm() / q0);
      out.scan_normal.push_back(std::abs(a.wheel[w].normal_force - f.wheel[w].normal_force) / q0);
      out.scan_total.push_back((a.wheel[w].force - f.wheel[w].force).norm() / q0);
    }
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::size_t(p * double(v.size() - 1))];
}

// The bound: the table may depart from the scan it is built from by no
// more than the scan departs from the same profiles sampled five times
// finer (0.1 mm), at the 99th percentile; a difference below the scan's own
// discretisation is not a difference of the model. And at the median
// within 0.1 % of the static wheel load.
TEST(WheelRailTable, AgreesWithTheScanOnTheTread) {
  // Tread contact (shift within 3 mm): 10 000 states, both wheels.
  const Sweep s = sweep(10000, 0.003);
  ASSERT_GT(s.normal.size(), 10000u);
  // Most states are interpolated, not handed back to the scan (those
  // between nodes of different patches: two-point contact).
  EXPECT_LT(s.scanned, s.wheels / 4);
  EXPECT_LT(percentile(s.normal, 0.99), percentile(s.scan_normal, 0.99));
  EXPECT_LT(percentile(s.total, 0.99), percentile(s.scan_total, 0.99));
  EXPECT_LT(percentile(s.normal, 0.5), 0.001);
  EXPECT_LT(percentile(s.total, 0.5), 0.001);
}

// With flange contact (shift up to 8.6 mm) the table's total force departs
// from the scan slightly more than the scan's own discretisation (99th
// percentile 5.7 % of Q0 against 5.5 %; docs/model.md, "Contact tables"),
// so no test claims that bound there, and contact.method defaults to scan.

TEST(WheelRailTable, IsBuiltOncePerProfilePair) {
  WheelRailContact a = make_contact(), b = make_contact();
  a.use_table();
  b.use_table();
  WheelsetState st;
  st.position = Vec3(0, 0.001, a.equilibrium_height(2 * setup().wheel_load));
  st.rotation = Mat3::Identity();
  st.velocity = Vec3(10, 0, 0);
  st.angular_velocity = Vec3(0, 10 / 0.43, 0);
  st.mass = 0;
  st.inv_inertia = Mat3::Zero();
  // Same table, same bits.
  const WheelsetContact x = a.compute(st, 0), y = b.compute(st, 0);
  EXPECT_EQ(x.force.x(), y.force.x());
  EXPECT_EQ(x.force.y(), y.force.y());
  EXPECT_EQ(x.force.z(), y.force.z());
  EXPECT_TRUE(a.has_table());
  // Outside the table (a wheelset shifted 30 mm) the scan answers.
  derail::WheelContact g;
  EXPECT_FALSE(a.table_geometry(0, Vec3(0, 0.030, st.position.z()), st.rotation, g));
}

TEST(WheelRailTable, AnswersTheStraightRun) {
  // The wagon running straight with contact.method: table: every wheel of
  // every step from the table, and the same run as the scan's within the
  // table's error (the wheels' loads after 1 s).
  auto run = [](const char* method) {
    derail::World w(derail::load_scenario(DERAIL_SOURCE_DIR "/scenarios/wagon-52kmh-straight.yaml",
                                          {{"simulation.duration", "1 s"}, {"contact.method", method}}));
    while (w.step_count() < 2000) w.step();
    return std::make_pair(w.contact_table_share(), w.wheel_contacts());
  };
  const auto [share, table] = run("table");
  const auto [none, scan] = run("scan");
  EXPECT_GT(share, 0.99);
  EXPECT_TRUE(std::isnan(none));
  const double q0 = setup().wheel_load;
  for (std::size_t k = 0; k < scan.size(); ++k)
    for (int w = 0; w < 2; ++w)
      EXPECT_NEAR(table[k].wheel[w].normal_force, scan[k].wheel[w].normal_force, 0.01 * q0) << k << " " << w;
}

}  // namespace
