#include "derail/step_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace derail {

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// Below these a figure is negligible for a design, and its change is taken
// relative to them, not to noise: 0.1 g, 1 mm, 1 kN, 1 ms, one sleeper.
double negligible(const std::string& unit) {
  if (unit == "g") return 0.1;
  if (unit == "m") return 1e-3;
  if (unit == "N") return 1e3;
  if (unit == "s") return 1e-3;
  return 1;
}

bool has_event(const RunResult& r, const char* type) {
  return std::any_of(r.events.begin(), r.events.end(), [type](const Event& e) { return e.type == type; });
}

// The figures of one run, in a fixed order, by name.
std::vector<StepFigure> figures_of(const RunResult& r) {
  std::vector<StepFigure> out;
  auto outcome = [&out](const char* name, bool answer, bool yes) {
    out.push_back({name, "", true, answer, {yes ? 1.0 : 0.0}, {}, ""});
  };
  auto figure = [&out](std::string name, const char* unit, double v) {
    out.push_back({std::move(name), unit, false, false, {v}, {}, ""});
  };
  const auto off = std::find_if(r.events.begin(), r.events.end(), [](const Event& e) { return e.type == "derailment"; });
  outcome("contained", true, r.maxima.contained());
  outcome("derailed", true, off != r.events.end());
  outcome("dcp_struck", true, has_event(r, "dcp_contact"));
  outcome("anchorage_yielded", false,
          std::any_of(r.load_cells.begin(), r.load_cells.end(), [](const LoadCell& c) { return c.yielded; }));
  outcome("sleeper_broken", false, r.sleepers_broken > 0);
  figure("first_wheel_off", "s", off != r.events.end() ? off->time : kNone);
  if (!r.load_cells.empty()) {
    double design = 0;
    for (const LoadCell& c : r.load_cells) design = std::max(design, c.peak);
    figure("dcp_design_load", "N", design);
  }
  double deviation = 0;
  for (const Deviation& d : r.maxima.lateral_deviation) deviation = std::max(deviation, d.peak.value);
  figure("max_lateral_deviation", "m", deviation);
  figure("wheel_lift", "m", r.maxima.wheel_lift.value);
  figure("sleepers_broken", "", double(r.sleepers_broken));
  for (const InstrumentMetric& m : r.instrument_metrics) {
    std::string name = m.instrument;
    if (!m.filter.empty()) name += "." + m.filter;
    name += m.kind == "peak_acceleration" ? "." + m.axis : "." + m.kind;
    figure(name, m.unit.c_str(), m.value);
  }
  return out;
}

// The verdict, and the changes per halving of a numeric figure.
const char* judge(StepFigure& f) {
  const auto& v = f.values;
  if (f.outcome) return std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); }) ? "same" : "differs";
  const auto n_missing = std::count_if(v.begin(), v.end(), [](double x) { return std::isnan(x); });
  if (n_missing == std::ptrdiff_t(v.size())) return "-";
  if (n_missing > 0) return "differs";
  bool converged = true;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    // Relative to the coarser step's value, or to the negligible level.
    const double c = (v[i + 1] - v[i]) / std::max(std::abs(v[i]), negligible(f.unit));
    f.changes.push_back(c);
    converged = converged && std::abs(c) <= (i == 0 ? kFirstHalvingBound : kNextHalvingBound);
  }
  return converged ? "converged" : "moves";
}

}  // namespace

bool StepCheck::outcomes_agree() const {
  for (const std::string& s : statuses)
    if (s != "completed") return false;
  for (const StepFigure& f : figures)
    if (f.answer && f.verdict != "same") return false;
  return true;
}

bool StepCheck::thresholds_agree() const {
  for (const StepFigure& f : figures)
    if (f.outcome && f.verdict != "same") return false;
  return outcomes_agree();
}

std::string step_label(double step) {
  std::string s;
  append_number(s, step * 1e3);
  return s + "ms";
}

std::vector<double> halved_steps(double step, int halvings) {
  std::vector<double> out{step};
  for (int i = 0; i < halvings; ++i) out.push_back(out.back() / 2);
  return out;
}

StepCheck compare_steps(const std::vector<double>& steps, const std::vector<RunResult>& runs) {
  StepCheck check;
  check.steps = steps;
  std::vector<std::vector<StepFigure>> per_run;
  for (const RunResult& r : runs) {
    check.statuses.push_back(r.status);
    per_run.push_back(figures_of(r));
  }
  // Every name any run has, in the first appearance's order.
  for (const auto& figs : per_run)
    for (const StepFigure& f : figs)
      if (std::none_of(check.figures.begin(), check.figures.end(), [&](const StepFigure& g) { return g.name == f.name; }))
        check.figures.push_back({f.name, f.unit, f.outcome, f.answer, {}, {}, ""});
  for (StepFigure& f : check.figures) {
    for (const auto& figs : per_run) {
      const auto it = std::find_if(figs.begin(), figs.end(), [&](const StepFigure& g) { return g.name == f.name; });
      f.values.push_back(it == figs.end() ? kNone : it->values.front());
    }
    f.verdict.assign(judge(f));
  }
  return check;
}

std::string step_check_csv(const StepCheck& check) {
  std::string out = "figure,unit";
  for (const double dt : check.steps) out += ",dt_" + step_label(dt);
  for (std::size_t i = 0; i + 1 < check.steps.size(); ++i) out += ",change_" + std::to_string(i + 1);
  out += ",verdict\n";
  for (const StepFigure& f : check.figures) {
    out += f.name + "," + f.unit;
    for (const double v : f.values) {
      out += ',';
      if (!std::isnan(v)) append_number(out, v);
    }
    for (std::size_t i = 0; i + 1 < check.steps.size(); ++i) {
      out += ',';
      if (i < f.changes.size()) append_number(out, f.changes[i]);
    }
    out += "," + f.verdict + "\n";
  }
  return out;
}

}  // namespace derail
