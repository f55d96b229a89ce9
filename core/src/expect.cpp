#include "derail/expect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace derail {
namespace {

// "0.383 m", "2.58 MN": three significant figures are enough to read a limit.
std::string show(double v, double scale, const char* unit) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g %s", v / scale, unit);
  return buf;
}

std::string range(const std::optional<double>& lo, const std::optional<double>& hi, double scale,
                  const char* unit) {
  if (lo && hi) return show(*lo, scale, unit) + " ... " + show(*hi, scale, unit);
  if (hi) return "<= " + show(*hi, scale, unit);
  return ">= " + show(*lo, scale, unit);
}

bool within(double v, const std::optional<double>& lo, const std::optional<double>& hi) {
  return (!lo || v >= *lo) && (!hi || v <= *hi);
}

}  // namespace

std::vector<CheckOutcome> check_expectations(const Scenario& sc, const RunResult& r) {
  std::vector<CheckOutcome> out;
  if (!sc.expect) return out;
  const ExpectSpec& e = *sc.expect;
  out.push_back({"status", "completed", r.status, r.status == "completed"});
  const bool ran = out.back().pass;

  for (const LateralDeviationLimit& l : e.max_lateral_deviation) {
    CheckOutcome c{"max_lateral_deviation " + l.point, range(l.min, l.max, 1.0, "m"), "-", false};
    for (const Deviation& d : r.maxima.lateral_deviation)
      if (d.point == l.point) {
        c.value = show(d.peak.value, 1.0, "m");
        c.pass = ran && within(d.peak.value, l.min, l.max);
      }
    out.push_back(c);
  }
  for (const AccelerationLimit& l : e.peak_acceleration) {
    CheckOutcome c{"peak_acceleration " + l.sensor + " " + l.filter + " " + l.axis,
                   range(l.min, l.max, kStandardGravity, "g"), "-", false};
    for (const InstrumentMetric& m : r.instrument_metrics)
      if (m.kind == "peak_acceleration" && m.instrument == l.sensor && m.filter == l.filter && m.axis == l.axis) {
        const double a = m.value * kStandardGravity;  // metrics are in g
        c.value = show(a, kStandardGravity, "g");
        c.pass = ran && within(a, l.min, l.max);
      }
    out.push_back(c);
  }
  if (e.dcp_peak_force) {
    double peak = 0;
    for (const LoadCell& cell : r.load_cells) peak = std::max(peak, cell.peak);
    out.push_back({"dcp_peak_force", range(e.dcp_peak_force->min, e.dcp_peak_force->max, 1e3, "kN"),
                   show(peak, 1e3, "kN"), ran && within(peak, e.dcp_peak_force->min, e.dcp_peak_force->max)});
  }
  if (e.contained) {
    const bool contained = r.maxima.contained();
    out.push_back({"contained", *e.contained ? "true" : "false",
                   contained ? "true" : "false (" + r.maxima.breaches.front() + ")",
                   ran && contained == *e.contained});
  }
  return out;
}

}  // namespace derail
