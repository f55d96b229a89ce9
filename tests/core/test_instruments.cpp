// Virtual instruments (core/src/instruments.cpp): accelerometer kinematics
// against independent references, trackers against the body's own state,
// filtered peaks of known signals, instruments.csv determinism, and the
// scenario's instrument and filter validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "derail/filter.hpp"
#include "derail/instruments.hpp"
#include "derail/run.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

BodyId Find(const World& w, const std::string& name) {
  for (std::size_t i = 0; i < w.bodies().size(); ++i)
    if (w.bodies()[i].name == name) return {int(i)};
  ADD_FAILURE() << "no body " << name;
  return {};
}

TEST(Instruments, PointAccelerationOfASpinningPointIsCentripetal) {
  // omega = 3 rad/s about z, r = 2 m along x: omega^2 r = 18 m/s^2 towards the axis.
  const Vec3 a = point_acceleration(Vec3::Zero(), Vec3(0, 0, 3), Vec3::Zero(), Vec3(2, 0, 0));
  EXPECT_NEAR(a.x(), -18, 1e-12);
  EXPECT_NEAR(a.y(), 0, 1e-12);
  // Angular acceleration 5 rad/s^2 about z adds alpha x r = 10 m/s^2 along y.
  const Vec3 b = point_acceleration(Vec3(1, 0, 0), Vec3::Zero(), Vec3(0, 0, 5), Vec3(2, 0, 0));
  EXPECT_NEAR(b.x(), 1, 1e-12);
  EXPECT_NEAR(b.y(), 10, 1e-12);
}

// A point on the rolling wheelset's tread circle: its acceleration relative
// to the axle is the centripetal v^2/R of rolling, and the accelerometer
// agrees with the second difference of the tracker at the same point.
TEST(Instruments, AccelerometerOnARollingWheelMatchesTheTrackerAndRolling) {
  const Scenario sc = test::load(
      "bogie-27kmh-straight.yaml",
      {{"instruments", "[{name: a, type: accelerometer, body: wheelset_1, point: {x: 0.43 m}},"
                       " {name: p, type: tracker, body: wheelset_1, point: {x: 0.43 m}},"
                       " {name: hub, type: accelerometer, body: wheelset_1}]"}});
  World w(sc);
  InstrumentRecorder rec(sc, w, nullptr);
  rec.observe(w);
  const BodyId ws = Find(w, "wheelset_1");
  std::vector<double> vx;
  // The tracker keeps no channels: its samples as they come.
  std::array<std::vector<double>, 3> tracked;
  for (int k = 0; k < 3; ++k) tracked[size_t(k)].push_back(rec.last_sample()[4 + size_t(k)]);
  double tracked_max = std::abs(tracked[1].back());
  while (w.time() < 0.5 - 1e-9) {
    w.step();
    rec.observe(w);
    vx.push_back(w.state(ws).velocity.x());
    // Tracker = the body point, to rounding.
    const BodyState s = w.state(ws);
    const Vec3 p = s.position + s.orientation * Vec3(0.43, 0, 0);
    ASSERT_EQ(rec.last_sample()[0], w.time());
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(rec.last_sample()[4 + size_t(k)], p[k], 1e-12);
      tracked[size_t(k)].push_back(rec.last_sample()[4 + size_t(k)]);
    }
    tracked_max = std::max(tracked_max, std::abs(p.y()));
  }
  EXPECT_THROW(rec.channel(1, 0), std::logic_error);
  // Its metric: the largest |y| it saw.
  int tracker_metrics = 0;
  for (const InstrumentMetric& m : rec.metrics()) {
    if (m.instrument != "p") continue;
    EXPECT_NEAR(m.value, tracked_max, 1e-12);
    ++tracker_metrics;
  }
  EXPECT_EQ(tracker_metrics, 1);
  const double dt = sc.simulation.time_step;
  const std::size_t n = rec.times().size();
  ASSERT_EQ(n, 1001u);  // every step, from t = 0
  double worst_rolling = 0, worst_fd = 0;
  const std::vector<double> ax = rec.channel(0, 0), az = rec.channel(0, 2);
  const std::vector<double> hub_x = rec.channel(2, 0), hub_z = rec.channel(2, 2);
  for (std::size_t i = 200; i + 1 < n; ++i) {  // after 0.1 s
    // Relative to the hub: the rotation alone.
    const double rx = ax[i] - hub_x[i];
    const double rz = az[i] - hub_z[i];
    const double v = vx[i - 1];
    const double expected = v * v / sc.vehicle.wheelset.wheel_radius;
    worst_rolling = std::max(worst_rolling, std::abs(std::hypot(rx, rz) - expected) / expected);
    // Second difference of the tracked point, centred on sample i.
    for (int k : {0, 2}) {
      const std::vector<double>& x = tracked[size_t(k)];
      const double fd = (x[i + 1] - 2 * x[i] + x[i - 1]) / (dt * dt);
      worst_fd = std::max(worst_fd, std::abs(fd - (k == 0 ? ax : az)[i]) / expected);
    }
  }
  EXPECT_GT(sc.vehicle.speed * sc.vehicle.speed / sc.vehicle.wheelset.wheel_radius, 100.0);
  EXPECT_LT(worst_rolling, 0.03) << "|a - a_hub| vs v^2/R";
  EXPECT_LT(worst_fd, 0.05) << "accelerometer vs second difference of the tracker";
}

// A standing bogie: once settled, the frame's filtered vertical acceleration is ~0.
TEST(Instruments, StandingBogieReadsNoVerticalAcceleration) {
  const Scenario sc = test::load(
      "bogie-27kmh-straight.yaml",
      {{"vehicle.speed", "0 m/s"},
       {"simulation.duration", "1 s"},
       {"instruments", "[{name: frame, type: accelerometer, body: bogie_1, point: {x: 1 m, y: 0.5 m}}]"}});
  World w(sc);
  InstrumentRecorder rec(sc, w, nullptr);
  rec.observe(w);
  while (w.time() < 1.0 - 1e-9) {
    w.step();
    rec.observe(w);
  }
  const auto metrics = rec.metrics();
  ASSERT_EQ(metrics.size(), 6u);  // 2 default filters x 3 axes
  // The last 0.5 s only: filter the whole channel, look at its second half.
  const LowPassFilter lp = butterworth_lowpass(4, 40, rec.sample_rate());
  const std::vector<double> z = filtfilt(lp, rec.channel(0, 2));
  double worst = 0;
  for (std::size_t i = z.size() / 2; i < z.size(); ++i) worst = std::max(worst, std::abs(z[i]));
  EXPECT_LT(worst, 0.01 * kStandardGravity) << "filtered az after settling [m/s^2]";
}

TEST(Instruments, PeaksOfAFilteredConstantAreTheConstant) {
  const std::vector<double> t = [] {
    std::vector<double> v(4000);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = double(i) * 5e-4;
    return v;
  }();
  const std::vector<double> x(t.size(), 0.5 * kStandardGravity), y(t.size(), -2 * kStandardGravity),
      z(t.size(), 0.0);
  std::vector<FilterSpec> filters = default_filters();
  filters.push_back({"cfc-180", std::nullopt, 180.0, 2, true});
  const auto m = acceleration_peaks("c", t, {&x, &y, &z}, filters, 2000);
  ASSERT_EQ(m.size(), 9u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(m[3 * f].filter, filters[f].name);
    EXPECT_EQ(m[3 * f].axis, "x");
    EXPECT_EQ(m[3 * f].unit, "g");
    EXPECT_NEAR(m[3 * f].value, 0.5, 1e-12);
    EXPECT_NEAR(m[3 * f + 1].value, 2.0, 1e-12);
    EXPECT_EQ(m[3 * f + 2].value, 0.0);
  }
  // A causal filter from rest overshoots a step: order 4 Butterworth by ~11 %.
  const auto c = acceleration_peaks("c", t, {&x, &y, &z}, {{"c40", 40.0, std::nullopt, 4, false}}, 2000);
  EXPECT_GT(c[0].value, 0.52);
  EXPECT_LT(c[0].value, 0.6);
  // A pulse: the 40 Hz peak is lower than the 180 Hz one, both at the pulse.
  std::vector<double> pulse(t.size(), 0.0);
  for (std::size_t i = 0; i < pulse.size(); ++i)
    pulse[i] = 10 * kStandardGravity * std::exp(-std::pow((t[i] - 1.0) / 2e-3, 2));
  const auto p = acceleration_peaks("p", t, {&pulse, &z, &z}, default_filters(), 2000);
  EXPECT_LT(p[0].value, p[3].value);
  EXPECT_LT(p[3].value, 10.0);
  EXPECT_NEAR(p[0].time, 1.0, 1e-9);
  EXPECT_NEAR(p[3].time, 1.0, 1e-9);
}

TEST(Instruments, ARunEndingInAnImpactHasNoPeakAtItsEnd) {
  // The same pulse at 1 s, and the run stops at the crest of a second,
  // larger one: zero-phase filtering reflects the signal about its last
  // sample, so near the end the filtered value follows that sample (here
  // 30 g). The peak is the first pulse's, found inside the signal.
  std::vector<double> t(2401), a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = double(i) * 5e-4;
    a[i] = 10 * kStandardGravity * std::exp(-std::pow((t[i] - 1.0) / 2e-3, 2)) +
           30 * kStandardGravity * std::exp(-std::pow((t[i] - 1.2) / 2e-3, 2));
  }
  const std::vector<double> zero(t.size(), 0.0);
  const auto p = acceleration_peaks("p", t, {&a, &zero, &zero}, default_filters(), 2000);
  for (std::size_t f : {0u, 3u}) {
    EXPECT_NEAR(p[f].time, 1.0, 1e-9) << p[f].filter;
    EXPECT_LT(p[f].value, 10.0) << p[f].filter;
  }
  // The same with the run going on past the second pulse: it is the peak.
  std::vector<double> t2(t.size() + 400), a2(t2.size(), 0.0);
  for (std::size_t i = 0; i < t2.size(); ++i) t2[i] = double(i) * 5e-4;
  std::copy(a.begin(), a.end(), a2.begin());
  for (std::size_t i = t.size(); i < t2.size(); ++i)
    a2[i] = 30 * kStandardGravity * std::exp(-std::pow((t2[i] - 1.2) / 2e-3, 2));
  const std::vector<double> zero2(t2.size(), 0.0);
  const auto q = acceleration_peaks("q", t2, {&a2, &zero2, &zero2}, default_filters(), 2000);
  EXPECT_NEAR(q[3].time, 1.2, 1e-9);
  EXPECT_GT(q[3].value, 10.0);
}

TEST(Instruments, RunWritesByteIdenticalInstrumentsAndMetrics) {
  const Scenario sc = test::load("bogie-27kmh-derail.yaml", {{"simulation.duration", "0.6 s"}, {"cameras", "[]"}});
  test::TempDir tmp;
  RunOptions o;
  o.out_dir = (tmp.path() / "a").string();
  const RunResult r = run_scenario(sc, o);
  o.out_dir = (tmp.path() / "b").string();
  run_scenario(sc, o);
  for (const char* f : {"instruments.csv", "metrics.csv"}) {
    const std::string a = test::read_file(tmp.path() / "a" / f);
    const std::string b = test::read_file(tmp.path() / "b" / f);
    ASSERT_GT(a.size(), 100u) << f;
    EXPECT_TRUE(a == b) << f << " differs between two runs";
  }
  const std::string csv = test::read_file(tmp.path() / "a" / "instruments.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time,bolster.ax,bolster.ay,bolster.az,front.x,front.y,front.z,centre.x,centre.y,centre.z");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1201);  // every step of 0.5 ms, from t = 0
  // The centre tracker is the frame's centre of gravity: same numbers as timeseries.csv.
  std::istringstream ts(test::read_file(tmp.path() / "a" / "timeseries.csv"));
  std::string header, row;
  std::getline(ts, header);
  std::getline(ts, row);
  std::getline(ts, row);  // t = 1 ms, the 3rd row of instruments.csv
  std::istringstream in(csv);
  std::string irow;
  for (int i = 0; i < 4; ++i) std::getline(in, irow);
  auto field = [](const std::string& line, int k) {
    std::size_t at = 0;
    for (int i = 0; i < k; ++i) at = line.find(',', at) + 1;
    return line.substr(at, line.find(',', at) - at);
  };
  EXPECT_EQ(field(row, 0), field(irow, 0));
  EXPECT_EQ(field(row, 1), field(irow, 7)) << "bogie_1.x vs centre.x";
  const std::string summary = test::read_file(tmp.path() / "a" / "summary.json");
  EXPECT_NE(summary.find("\"instruments\": {"), std::string::npos);
  EXPECT_EQ(r.instrument_metrics.size(), 8u);  // 2 filters x 3 axes + 2 trackers
  EXPECT_EQ(r.instrument_rate, 2000.0);
  EXPECT_EQ(std::find(r.files.begin(), r.files.end(), "metrics.csv") == r.files.end(), false);
}

// timeseries.csv carries each DCP wall's lateral force, its load cells summed.
TEST(Instruments, TimeseriesHasAForceColumnPerWall) {
  const Scenario sc = test::load("wagon-52kmh-dcp2.yaml", {{"simulation.duration", "0.01 s"}, {"cameras", "[]"}});
  test::TempDir tmp;
  RunOptions o;
  o.out_dir = (tmp.path() / "run").string();
  const RunResult r = run_scenario(sc, o);
  const std::string ts = test::read_file(tmp.path() / "run" / "timeseries.csv");
  const std::string header = ts.substr(0, ts.find('\n'));
  EXPECT_TRUE(header.ends_with(",dcp_1.left.force,dcp_1.right.force")) << header.substr(header.size() - 80);
  // Before the derailment no wheel touches a wall: the last row ends in two zeros.
  const std::string body = ts.substr(0, ts.size() - 1);
  EXPECT_TRUE(body.substr(body.rfind('\n') + 1).ends_with(",0,0"));
  EXPECT_EQ(r.status, "completed");
}

std::string LoadError(const std::vector<Override>& overrides) {
  try {
    test::load("bogie-27kmh-straight.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e.key_path() + ": " + e.message();
  }
  return "no error";
}

TEST(Instruments, ValidationNamesTheKey) {
  const Override acc{"instruments", "[{name: a, type: accelerometer, body: bogie_1}]"};
  EXPECT_EQ(LoadError({{"instruments", "[{name: a, type: tracker, body: body}]"}}),
            "instruments[0].body: 'body' is not a body of this vehicle (expected one of: bogie_1, "
            "wheelset_1, wheelset_2)");
  EXPECT_EQ(LoadError({{"instruments", "[{name: 'a b', type: tracker, body: bogie_1}]"}}).substr(0, 38),
            "instruments[0].name: 'a b' is not an i");
  EXPECT_EQ(LoadError({acc, {"instrument_rate", "0 Hz"}}),
            "instrument_rate: 0 Hz is out of range (expected 0 Hz < instrument_rate <= "
            "1/simulation.time_step = 2000 Hz)");
  // The cutoff is checked against the rate as rounded to whole steps: 300 Hz
  // -> every 7 steps, 285.7 Hz, Nyquist 142.9 Hz: the default 180 Hz filter fails.
  EXPECT_EQ(LoadError({acc, {"instrument_rate", "300 Hz"}}).substr(0, 60),
            "filters[1].butterworth: 180 Hz is out of range (expected 0 H");
  // Without accelerometers, nothing is filtered and the rate may be low.
  EXPECT_EQ(LoadError({{"instruments", "[{name: a, type: tracker, body: bogie_1}]"},
                       {"instrument_rate", "100 Hz"}}),
            "no error");
  EXPECT_EQ(LoadError({acc, {"filters", "[{butterworth: 40 Hz, order: 9}]"}}),
            "filters[0].order: 9 is out of range (expected 1 <= order <= 8)");
  EXPECT_EQ(LoadError({acc, {"filters", "[{cfc: 60, order: 4}]"}}),
            "filters[0].order: 4 is not the order of a CFC filter (expected 2 or no order: SAE J211-1 "
            "defines it as 2 poles per pass)");
  EXPECT_EQ(LoadError({acc, {"filters", "[{order: 4}]"}}),
            "filters[0]: gives neither butterworth nor cfc (expected one of them: butterworth: 40 Hz, "
            "or cfc: 180)");
  EXPECT_EQ(LoadError({acc, {"filters", "[{cfc: 60}, {name: cfc-60, butterworth: 40 Hz}]"}}),
            "filters[1].name: 'cfc-60' is already the name of filters[0] (expected each filter name once)");
}

TEST(Instruments, FiltersGetNamesAndDefaults) {
  const Scenario none = test::load("bogie-27kmh-straight.yaml");
  EXPECT_TRUE(none.instruments.empty());
  ASSERT_EQ(none.filters.size(), 2u);
  EXPECT_EQ(none.filters[0].name, "butterworth-40Hz");
  EXPECT_EQ(none.filters[1].name, "butterworth-180Hz");
  EXPECT_EQ(none.instrument_every(), 1);
  const Scenario s = test::load(
      "bogie-27kmh-straight.yaml",
      {{"filters", "[{cfc: 180}, {butterworth: 60 Hz, zero_phase: false}]"}, {"instrument_rate", "1 kHz"}});
  EXPECT_EQ(s.filters[0].name, "cfc-180");
  EXPECT_EQ(s.filters[0].order, 2);
  EXPECT_EQ(s.filters[1].name, "butterworth-60Hz-causal");
  EXPECT_EQ(s.instrument_every(), 2);
  EXPECT_EQ(s.instrument_sample_rate(), 1000.0);
  // The shipped study scenarios carry their instruments.
  const Scenario bogie = test::load("bogie-27kmh-derail.yaml");
  ASSERT_EQ(bogie.instruments.size(), 3u);
  EXPECT_EQ(bogie.instruments[0].body, "bogie_1");
  for (const char* f : {"wagon-52kmh-straight.yaml", "wagon-52kmh-nodcp.yaml", "wagon-52kmh-dcp1.yaml",
                        "wagon-52kmh-dcp2.yaml", "wagon-52kmh-dcp3.yaml"}) {
    const Scenario w = test::load(f);
    ASSERT_EQ(w.instruments.size(), 5u) << f;
    EXPECT_EQ(w.instruments[2].point.x, 6.0) << f;
    EXPECT_EQ(w.instruments[4].point.x, -6.0) << f;
  }
}

}  // namespace
}  // namespace derail
