// core/record: what a run keeps. The time series (one CSV row per output
// sample) and the running maxima that go into summary.json.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "derail/csv_rows.hpp"
#include "derail/world.hpp"

namespace derail {

// A maximum and when/where it occurred.
struct Peak {
  double value = 0;
  double time = 0;
  std::string where;  // body, wheel or seat name
  bool seen = false;
  void offer(double v, double t, const std::string& w) {
    if (!seen || v > value) value = v, time = t, where = w, seen = true;
  }
  void offer(double v, double t) {  // where it is known otherwise (Deviation)
    if (!seen || v > value) value = v, time = t, seen = true;
  }
};

// A lateral deviation (|y| from the track centre line) and when it was largest.
struct Deviation {
  std::string point;  // "wheelset_1", "body.front", "body.centre", "body.rear"
  Peak peak;          // [m]
};

// The closest a guided part came to a DCP wall's guiding face: the lateral
// gap between them while the part was alongside the wall; negative once the
// part has crossed the face (over or through the wall).
struct WallClearance {
  std::string wall;   // "dcp_1", "dcp_2.left"
  double min = 0;     // [m]
  double time = 0;    // [s]
  std::string part;   // "wheelset_2.right" (wheel, types 1 and 2) or "wheelset_2.right axle end" (type 3)
  bool seen = false;  // some part was alongside the wall
  double width = 0;   // [m] the wall's thickness: a part past its far face has breached it
};

struct RunMaxima {
  Peak wheelset_lateral_displacement;   // [m] |y| from the track centre line
  Peak wheel_normal_force;              // [N]
  Peak wheel_lateral_force;             // [N] |force.y| on one wheel
  Peak derailment_quotient;             // L/V = |Fy|/Fz of one wheel with Fz > 0
  // [m] a wheel's height above its rail head while over it (the smallest
  // vertical gap; beyond the flange height the rail no longer guides it)
  Peak wheel_lift;
  Peak primary_compression;             // [m]
  Peak body_vertical_acceleration;      // [m/s^2] |a_z| of the car body (or frame of a lone bogie)
  Peak body_lateral_acceleration;       // [m/s^2] |a_y|
  Peak coupler_tension;                 // [N] largest draw force of a train's coupler
  Peak coupler_compression;             // [N] largest buff force (positive)
  // Each wheelset, then the front, centre and rear of the car body (of the
  // frame for a lone bogie) at its ends along its own x axis.
  std::vector<Deviation> lateral_deviation;
  std::vector<WallClearance> dcp_clearance;  // one per wall (a "both" DCP has two)
  // Whether the derailed vehicle stayed within the track's containment: no
  // guided part went past a DCP wall's far face, no wheel past a side
  // barrier's inner face. `breaches` says what did, first time each.
  std::vector<std::string> breaches;
  bool contained() const { return breaches.empty(); }
  double initial_speed = 0;             // [m/s] mean forward speed of the vehicle
  double final_speed = 0;
  double min_speed = 0;
};

// Writes timeseries.csv: the header names every column, SI units
// (docs/outputs.md), numbers in shortest round-trip form so that the same
// run gives the same bytes.
class TimeSeriesRecorder {
 public:
  // The rows are formatted and written by `thread` (null: one of the
  // recorder's own; CsvRows).
  TimeSeriesRecorder(const Scenario& scenario, const World& world, std::ostream& out, OutputThread* thread = nullptr);
  // Appends one row for the world's current state and updates the maxima.
  // flush() writes every row given so far.
  void sample(const World& world);
  void flush();
  const RunMaxima& maxima() const { return maxima_; }

 private:
  // A DCP wall's guiding face as the recorder measures clearance to it.
  struct Face {
    double x0, x1;   // along the track [m]
    double y;        // the face [m]
    double facing;   // +1: the guided part must stay on its +y side, -1: on its -y side
    int side;        // the guided wheel or axle end: 0 left, 1 right
    bool axle;       // guides the axle ends (type 3), else the wheels
    const ContainmentSpec* wall;  // its flares set the face back near the ends
  };
  void measure_clearance(const World& world, double t);
  void breach(const std::string& what, double t);

  const Scenario& scenario_;
  std::ostream& out_;
  RunMaxima maxima_;
  std::vector<std::vector<Face>> faces_;  // per entry of maxima_.dcp_clearance
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> wheelset_track_;  // centre, axle; this step
  // Each car body (or a lone bogie's frame) and its half length, for the
  // lateral deviation of its front, centre and rear.
  std::vector<std::pair<BodyId, double>> car_points_;
  std::vector<BodyId> bodies_;
  std::vector<BodyId> wheelsets_;         // in wheel_contacts() order
  bool curved_ = false;                   // the track has an alignment: offsets from it
  std::vector<std::string> wheel_names_;  // "wheelset_1.left", ... (two per wheelset)
  std::vector<std::string> walls_;  // DCP walls with a force column, in load_cells() order
  BodyId reference_;  // body whose acceleration is "the body's" (car body or lone frame)
  CsvRows rows_;  // after out_: the header is written first
};

// Roll, pitch and yaw of an orientation [rad] (z-y'-x'' convention, yaw
// applied first): the time series' angles.
Vec3 roll_pitch_yaw(const Eigen::Quaterniond& orientation);

// Mean forward speed of all bodies weighted by mass [m/s].
double vehicle_speed(const World& world);

// Appends the shortest decimal form that reads back as the same double.
void append_number(std::string& out, double v);

}  // namespace derail
