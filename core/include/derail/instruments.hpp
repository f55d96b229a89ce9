// core/instruments: the scenario's virtual instruments (docs/outputs.md).
// Accelerometers give the kinematic acceleration of a point of a body in
// track axes, gravity excluded (what an accelerometer reads minus 1 g up at
// rest): a_cg + alpha x r + omega x (omega x r), with a_cg the body's
// acceleration over the last step (BodyState) and alpha the change of its
// angular velocity over the last step. Trackers give the point's position.
// Sampled every Scenario::instrument_every() steps into instruments.csv;
// after the run, each accelerometer channel is filtered with each of the
// scenario's filters (filter.hpp) for the peaks of metrics.csv.
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "derail/scenario.hpp"
#include "derail/csv_rows.hpp"
#include "derail/signal_table.hpp"
#include "derail/world.hpp"

namespace derail {

// Standard gravity [m/s^2]: peaks are reported in g of this size.
inline constexpr double kStandardGravity = 9.80665;

// One row of metrics.csv.
struct InstrumentMetric {
  std::string instrument;  // the instrument's name
  std::string kind;        // "peak_acceleration" (accelerometer) or "max_lateral_deviation" (tracker)
  std::string filter;      // the filter's name; "" for a tracker
  std::string axis;        // "x", "y", "z"
  double value = 0;        // [g] peak |a| of the filtered channel, or [m] max |y|
  std::string unit;        // "g" or "m"
  double time = 0;         // [s] when
};

// The kinematics of a point r (track axes, from the centre of gravity) of a
// body with angular velocity omega and angular acceleration alpha.
Vec3 point_acceleration(const Vec3& a_cg, const Vec3& omega, const Vec3& alpha, const Vec3& r);

class InstrumentRecorder {
 public:
  // `out` receives instruments.csv (header now), its rows formatted by
  // `thread`, which also gives the samples' memory (null: the recorder's
  // own); null `out`: keep the samples only.
  InstrumentRecorder(const Scenario& scenario, const World& world, std::ostream* out, OutputThread* thread = nullptr);
  // Call once at t = 0 and after every step: tracks the angular velocities
  // and appends a row every instrument_every() steps (from step 0); does
  // nothing without instruments.
  void observe(const World& world);
  // The rows are formatted and written by a thread of their own
  // (CsvRows); flush() writes every row given so far.
  void flush();

  double sample_rate() const { return rate_; }
  // The samples' times, and channel k (ax, ay, az) of instrument i, an
  // accelerometer, as copies. A tracker keeps only its largest |y|.
  std::vector<double> times() const { return samples_.column(0); }
  std::vector<double> channel(std::size_t instrument, int k) const;
  // The last sample: its time, then each instrument's three values.
  const std::vector<double>& last_sample() const { return last_; }
  // Filters the accelerometers and finds the trackers' maxima.
  std::vector<InstrumentMetric> metrics() const;

 private:
  struct Probe {
    BodyId body;
    int slot;        // index into omega_/alpha_
    Vec3 point;      // body axes
    bool accelerometer;
    int column;      // an accelerometer's place among them in samples_; -1 for a tracker
  };
  struct TrackerPeak {
    double value = 0;  // [m] largest |y|
    double time = 0;   // [s]
    bool seen = false;
  };
  const Scenario& scenario_;
  std::ostream* out_;
  std::vector<Probe> probes_;
  std::vector<BodyId> bodies_;     // distinct bodies the probes sit on
  std::vector<Vec3> omega_, alpha_;
  bool first_ = true;
  long every_ = 1;
  double rate_ = 0;
  int accelerometers_ = 0;
  SignalTable samples_;  // a row a sample: the time, then each accelerometer's 3 channels
  std::vector<double> last_;                // the last sample of every instrument
  std::vector<TrackerPeak> tracker_peaks_;  // per instrument (trackers only)
  CsvRows rows_;  // after out_: the header is written first
};

// Per filter and axis, the peak |a| [g] of the filtered channels (x, y, z
// [m/s^2], sampled at `rate` [Hz] at `times`) and its time.
std::vector<InstrumentMetric> acceleration_peaks(const std::string& name, const std::vector<double>& times,
                                                 const std::array<const std::vector<double>*, 3>& axes,
                                                 const std::vector<FilterSpec>& filters, double rate);

std::string metrics_csv(const std::vector<InstrumentMetric>& metrics);

}  // namespace derail
