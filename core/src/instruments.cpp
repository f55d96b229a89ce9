#include "derail/instruments.hpp"

#include <cmath>
#include <stdexcept>

#include "derail/filter.hpp"
#include "derail/record.hpp"

namespace derail {

Vec3 point_acceleration(const Vec3& a_cg, const Vec3& omega, const Vec3& alpha, const Vec3& r) {
  return a_cg + alpha.cross(r) + omega.cross(omega.cross(r));
}

InstrumentRecorder::InstrumentRecorder(const Scenario& scenario, const World& world, std::ostream* out,
                                       OutputThread* thread)
    : scenario_(scenario), out_(out), rows_(out, thread) {
  every_ = scenario.instrument_every();
  rate_ = scenario.instrument_sample_rate();
  const auto& infos = world.bodies();
  for (const InstrumentSpec& in : scenario.instruments) {
    BodyId id;
    for (std::size_t i = 0; i < infos.size(); ++i)
      if (infos[i].name == in.body) id = {int(i)};
    if (id.index < 0) throw std::runtime_error("instrument " + in.name + ": no body " + in.body);
    int slot = -1;
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      if (bodies_[k] == id) slot = int(k);
    if (slot < 0) {
      slot = int(bodies_.size());
      bodies_.push_back(id);
    }
    const bool accelerometer = in.type == "accelerometer";
    probes_.push_back({id, slot, Vec3(in.point.x, in.point.y, in.point.z), accelerometer,
                       accelerometer ? accelerometers_++ : -1});
  }
  omega_.assign(bodies_.size(), Vec3::Zero());
  alpha_.assign(bodies_.size(), Vec3::Zero());
  last_.assign(1 + 3 * probes_.size(), 0.0);
  tracker_peaks_.assign(probes_.size(), {});
  // The accelerometers' samples; a tracker keeps only its largest |y|.
  samples_ = SignalTable(1 + 3 * std::size_t(accelerometers_), thread);
  if (out_ != nullptr) {
    std::string h = "time";
    for (const InstrumentSpec& in : scenario.instruments)
      for (const char* q : {"x", "y", "z"})
        h += "," + in.name + "." + (in.type == "accelerometer" ? "a" : "") + q;
    *out_ << h << '\n';
  }
}

void InstrumentRecorder::observe(const World& world) {
  if (probes_.empty()) return;
  // Angular acceleration over the last step, as BodyState's acceleration
  // is the change of velocity over it (zero before the first step).
  const double dt = world.time_step();
  const std::vector<BodyState>& states = world.states();
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Vec3 w = states[size_t(bodies_[k].index)].angular_velocity;
    alpha_[k] = first_ ? Vec3::Zero() : Vec3((w - omega_[k]) / dt);
    omega_[k] = w;
  }
  first_ = false;
  if (world.step_count() % every_ != 0) return;
  const double t = world.time();
  last_[0] = t;
  samples_.put(t);
  rows_.put(t);
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const Probe& p = probes_[i];
    const BodyState& s = states[size_t(p.body.index)];
    const Vec3 r = s.orientation * p.point;
    const Vec3 v = p.accelerometer
                       ? point_acceleration(s.acceleration, s.angular_velocity, alpha_[size_t(p.slot)], r)
                       : Vec3(s.position + r);
    for (int k = 0; k < 3; ++k) {
      last_[1 + 3 * i + size_t(k)] = v[k];
      if (p.accelerometer) samples_.put(v[k]);
      rows_.put(v[k]);
    }
    // The largest |y|, and the first sample of it on ties.
    TrackerPeak& peak = tracker_peaks_[i];
    if (!p.accelerometer && (!peak.seen || std::abs(v.y()) > peak.value)) peak = {std::abs(v.y()), t, true};
  }
  rows_.end_row();
}

void InstrumentRecorder::flush() { rows_.finish(); }

std::vector<double> InstrumentRecorder::channel(std::size_t instrument, int k) const {
  const Probe& p = probes_.at(instrument);
  if (!p.accelerometer) throw std::logic_error("instrument " + std::to_string(instrument) + ": a tracker keeps no channels");
  return samples_.column(1 + 3 * std::size_t(p.column) + std::size_t(k));
}

namespace {

// Largest |x| and its index (the first one on ties), leaving out `skip`
// samples at each end when the signal is longer than both.
std::pair<double, std::size_t> abs_peak(const std::vector<double>& x, std::size_t skip = 0) {
  if (x.size() <= 2 * skip) skip = 0;
  double best = 0;
  std::size_t at = skip;
  for (std::size_t i = skip; i + skip < x.size(); ++i)
    if (std::abs(x[i]) > best) best = std::abs(x[i]), at = i;
  return {best, at};
}

LowPassFilter make_filter(const FilterSpec& f, double fs) {
  return f.cfc ? cfc_filter(*f.cfc, fs) : butterworth_lowpass(f.order, *f.butterworth, fs);
}

}  // namespace

std::vector<InstrumentMetric> InstrumentRecorder::metrics() const {
  std::vector<InstrumentMetric> out;
  if (samples_.rows() == 0) return out;
  const std::vector<double> t = times();
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const InstrumentSpec& in = scenario_.instruments[i];
    if (!probes_[i].accelerometer) {
      const TrackerPeak& peak = tracker_peaks_[i];
      out.push_back({in.name, "max_lateral_deviation", "", "y", peak.value, "m", peak.time});
      continue;
    }
    const std::vector<double> x = channel(i, 0), y = channel(i, 1), z = channel(i, 2);
    const std::vector<InstrumentMetric> peaks =
        acceleration_peaks(in.name, t, {&x, &y, &z}, scenario_.filters, rate_);
    out.insert(out.end(), peaks.begin(), peaks.end());
  }
  return out;
}

std::vector<InstrumentMetric> acceleration_peaks(const std::string& name, const std::vector<double>& times,
                                                 const std::array<const std::vector<double>*, 3>& axes,
                                                 const std::vector<FilterSpec>& filters, double rate) {
  static const char* kAxes[] = {"x", "y", "z"};
  std::vector<InstrumentMetric> out;
  if (times.empty()) return out;
  for (const FilterSpec& f : filters) {
    const LowPassFilter filter = make_filter(f, rate);
    for (int k = 0; k < 3; ++k) {
      const std::vector<double>& x = *axes[size_t(k)];
      const std::vector<double> y = f.zero_phase ? filtfilt(filter, x) : filter_causal(filter, x);
      // Within the padding's length of either end a zero-phase result
      // follows the end sample, not the signal (the run may stop in the
      // middle of an impact: its last raw sample became a 31 g "peak").
      const auto [value, at] = abs_peak(y, f.zero_phase ? filter.edge_pad : 0);
      out.push_back({name, "peak_acceleration", f.name, kAxes[k], value / kStandardGravity, "g", times[at]});
    }
  }
  return out;
}

std::string metrics_csv(const std::vector<InstrumentMetric>& metrics) {
  std::string out = "instrument,kind,filter,axis,value,unit,time\n";
  for (const InstrumentMetric& m : metrics) {
    out += m.instrument + "," + m.kind + "," + m.filter + "," + m.axis + ",";
    append_number(out, m.value);
    out += "," + m.unit + ",";
    append_number(out, m.time);
    out += '\n';
  }
  return out;
}

}  // namespace derail
