#include "derail/stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "derail/filter.hpp"
#include "derail/vehicle_layout.hpp"

namespace derail {
namespace {

// The largest rms of `v` over windows of `window` metres of `distance`
// (sample-weighted: the speed hardly changes within a window), over the
// samples from `first` on, whose window is full.
WindowPeak sliding_rms_peak(const std::vector<double>& v, const std::vector<double>& distance,
                            const std::vector<double>& time, const std::vector<double>& speed, double window,
                            const std::string& subject, double limit) {
  WindowPeak p;
  p.subject = subject;
  p.limit = limit;
  double sum2 = 0;
  size_t j = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    sum2 += v[i] * v[i];
    while (distance[i] - distance[j] > window) sum2 -= v[j] * v[j], ++j;
    if (distance[i] - distance.front() < window) continue;
    const double rms = std::sqrt(std::max(0.0, sum2) / double(i - j + 1));
    if (!p.valid || rms > p.value) p = {rms, limit, time[i], speed[i], subject, true};
  }
  return p;
}

void keep_worse(WindowPeak& worst, const WindowPeak& p) {
  if (p.valid && (!worst.valid || p.ratio() > worst.ratio())) worst = p;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::vector<Override> ramp_down_overrides(const Scenario& base, const RampDown& ramp) {
  if (!(ramp.deceleration > 0)) throw std::invalid_argument("the deceleration must be > 0");
  if (!(ramp.to < ramp.from)) throw std::invalid_argument("the ramp must end below its start speed");
  if (!(ramp.to > 0)) throw std::invalid_argument("the ramp must end above 0 m/s");
  if (!(ramp.hold >= 2)) throw std::invalid_argument("the hold must be at least 2 s");
  const double ramp_time = (ramp.from - ramp.to) / ramp.deceleration;
  const double duration = ramp.hold + ramp_time;
  // The wheels' spin makes the train decelerate a little less than the
  // force on its masses asks (their rotational inertia): the track allows
  // for 20 % less.
  const double travel = ramp.from * duration - 0.4 * ramp.deceleration * ramp_time * ramp_time;
  const VehicleLayout layout = layout_vehicle(base);
  const double length = layout.front + travel + 50;
  return {{"vehicle.speed", number(ramp.from) + " m/s"},
          {"vehicle.deceleration", number(ramp.deceleration) + " m/s^2"},
          {"vehicle.deceleration_start", number(ramp.hold) + " s"},
          {"vehicle.initial_lateral_offset", number(ramp.offset) + " m"},
          {"simulation.duration", number(duration) + " s"},
          {"track.length", number(std::max(length, base.track.length)) + " m"},
          {"output.timeseries_rate", "50 Hz"}};
}

StabilityRecorder::StabilityRecorder(const Scenario& scenario, const World& world, OutputThread* thread)
    : scenario_(scenario) {
  wheelsets_ = world.bodies_with_role(BodyRole::Wheelset);
  frames_ = world.bodies_with_role(BodyRole::BogieFrame);
  for (const BodyId id : wheelsets_) wheelset_names_.push_back(world.bodies()[size_t(id.index)].name);
  for (const BodyId id : frames_) frame_names_.push_back(world.bodies()[size_t(id.index)].name);
  // The limits from each bogie's static load (layout order: the frames and
  // wheelsets are built bogie by bogie, front to back).
  const VehicleLayout layout = layout_vehicle(scenario);
  const double g = scenario.simulation.gravity, wheelset_mass = scenario.vehicle.wheelset.mass;
  for (const BogieLayout& b : layout.bogies) {
    const double axle_load = ((b.carried_mass + b.spec->frame.mass) / 2 + wheelset_mass) * g;  // 2 Q0
    const double bogie_tonnes = (b.spec->frame.mass + 2 * wheelset_mass) / 1000;
    for (int k = 0; k < 2; ++k) sum_y_limit_.push_back((10e3 + axle_load / 3) / 2);
    frame_peak_limit_.push_back(12 - bogie_tonnes / 5);
  }
  samples_ = SignalTable(3 + 2 * wheelsets_.size() + frames_.size(), thread);
  if (!wheelsets_.empty()) {
    const Vec3 p = world.state(wheelsets_.front()).position;
    x0_ = world.curved_track() ? world.track_point(p).station : p.x();
  }
}

void StabilityRecorder::observe(const World& world) {
  // Along the track: on a curve the stations and offsets of the alignment.
  const bool curved = world.curved_track();
  const std::vector<BodyState>& states = world.states();
  auto state = [&states](BodyId id) -> const BodyState& { return states[size_t(id.index)]; };
  auto along = [&](const Vec3& p) { return curved ? world.track_point(p).station : p.x(); };
  auto offset = [&](const Vec3& p) { return curved ? world.track_point(p).offset : p.y(); };
  samples_.put(world.time());
  samples_.put(wheelsets_.empty() ? 0.0 : along(state(wheelsets_.front()).position) - x0_);
  const Vec3 v = wheelsets_.empty() ? Vec3::Zero() : state(wheelsets_.front()).velocity;
  samples_.put(curved ? v.norm() : v.x());
  for (size_t k = 0; k < wheelsets_.size(); ++k) {
    samples_.put(world.wheel_contacts()[k].force.y());
    samples_.put(offset(state(wheelsets_[k]).position));
  }
  for (size_t k = 0; k < frames_.size(); ++k) samples_.put(state(frames_[k]).acceleration.y());
}

RunningStability StabilityRecorder::result() const {
  RunningStability r;
  r.deceleration = scenario_.vehicle.deceleration;
  if (samples_.rows() == 0) return r;
  const std::vector<double> time = samples_.column(0), distance = samples_.column(1), speed = samples_.column(2);
  std::vector<std::vector<double>> sum_y, offsets, frame_ay;
  for (size_t k = 0; k < wheelsets_.size(); ++k) {
    sum_y.push_back(samples_.column(3 + 2 * k));
    offsets.push_back(samples_.column(4 + 2 * k));
  }
  for (size_t k = 0; k < frames_.size(); ++k) frame_ay.push_back(samples_.column(3 + 2 * wheelsets_.size() + k));
  r.start_speed = speed.front();
  r.end_speed = speed.back();

  for (size_t k = 0; k < wheelsets_.size(); ++k) {
    const double limit = sum_y_limit_[k];
    keep_worse(r.sum_y_rms_short, sliding_rms_peak(sum_y[k], distance, time, speed, kShortWindow, wheelset_names_[k], limit));
    keep_worse(r.sum_y_rms_long, sliding_rms_peak(sum_y[k], distance, time, speed, kLongWindow, wheelset_names_[k], limit));
  }
  // EN 14363 filters the frame's acceleration; a 10 Hz 4-pole Butterworth,
  // zero-phase, keeps the hunting (2-8 Hz) and drops the wheel-rail
  // contact's vibration.
  const double rate = 1 / scenario_.simulation.time_step;
  if (time.size() > 16) {
    const LowPassFilter lp = butterworth_lowpass(4, 10.0, rate);
    for (size_t k = 0; k < frames_.size(); ++k) {
      const std::vector<double> a = filtfilt(lp, frame_ay[k]);
      const double peak_limit = frame_peak_limit_[k];
      keep_worse(r.frame_acceleration_rms,
                 sliding_rms_peak(a, distance, time, speed, kLongWindow, frame_names_[k], peak_limit / 2));
      for (size_t i = 0; i < a.size(); ++i)
        keep_worse(r.frame_acceleration_peak, {std::abs(a[i]), peak_limit, time[i], speed[i], frame_names_[k], true});
    }
  }

  if (!(r.deceleration > 0)) return r;
  r.hold = scenario_.vehicle.deceleration_start;
  // The ramp-down: the last excursion of any wheelset beyond the threshold,
  // and the hunting's amplitude over the hold's last two seconds.
  long last = -1;
  size_t who = 0;
  double second_last = 0, last_second = 0;  // largest |y| in [hold - 2, hold - 1) and [hold - 1, hold)
  for (size_t i = 0; i < time.size(); ++i)
    for (size_t k = 0; k < offsets.size(); ++k) {
      const double y = std::abs(offsets[k][i]);
      if (y >= kHuntingThreshold) last = long(i), who = k;
      if (time[i] >= r.hold - 2 && time[i] < r.hold - 1) second_last = std::max(second_last, y);
      if (time[i] >= r.hold - 1 && time[i] < r.hold) last_second = std::max(last_second, y);
    }
  std::map<long, AmplitudeBin> bins;
  for (size_t i = 0; i < time.size(); ++i) {
    if (time[i] < r.hold) continue;
    const long key = std::lround(std::floor(speed[i] * 3.6));
    AmplitudeBin& b = bins[key];
    b.speed = (double(key) + 0.5) / 3.6;
    for (size_t k = 0; k < offsets.size(); ++k) b.amplitude = std::max(b.amplitude, std::abs(offsets[k][i]));
    if (!offsets.empty()) b.leading = std::max(b.leading, std::abs(offsets[0][i]));
  }
  for (const auto& [key, b] : bins) r.amplitude.push_back(b);
  if (last_second < kHuntingThreshold) {
    r.ramp = "stable";
  } else if (r.hold >= 2 && last_second < 0.8 * second_last) {
    r.ramp = "unsettled";  // still dying out by more than 20 % a second
  } else if (time[size_t(last)] > time.back() - 1.0) {
    r.ramp = "hunting";
  } else {
    r.ramp = "found";
    r.critical_speed = speed[size_t(last)];
    r.critical_time = time[size_t(last)];
    r.critical_wheelset = wheelset_names_[who];
  }
  return r;
}

}  // namespace derail
