// Track alignment (issue 17): the track's centre line in plan and its cant,
// as a design tool lays it out: straights, transitions (clothoids) and
// circular curves, one after the other, each starting where the last one
// ends with the same heading. Plain geometry, no Bullet: the
// world will place the track and measure the vehicle in the frame this
// gives at each station.
//
// Owns:
//  - the segments' plan geometry: heading and curvature along the station
//    s (a transition's curvature and cant ramp linearly from the segment
//    before it to the one after it), the centre line's position by exact
//    integration of the heading (alignment.cpp);
//  - the track frame at a station: origin on the centre line at rail-top
//    height, x the tangent, y to the left and z up, rolled about x by the
//    cant (the outer rail raised, the track turned about its centre line);
//  - the inverse: a world point's station, and its lateral offset and
//    height in that station's frame;
//  - the scenario's track.alignment read into segments;
//  - the textbook curving formulas the scenarios are checked against.
// docs/alignment.md gives the conventions and the formulas.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "derail/scenario.hpp"

namespace derail::alignment {

// The distance over which cant is measured, between the rails' centres
// for standard gauge (EN 13803: 1500 mm): roll = asin(cant / kCantBase).
inline constexpr double kCantBase = 1.5;  // [m]

struct SegmentSpec {
  enum class Kind { straight, transition, curve };
  Kind kind = Kind::straight;
  double length = 0;     // [m] > 0
  double radius = 0;     // [m] curve only, > 0
  bool left = true;      // curve only: it turns to the left (+y)
  double cant = 0;       // [m] curve only, 0 .. kMaxCant: the outer rail's superelevation
};

inline constexpr double kMaxCant = 0.2;  // [m]

// A segment list that cannot be laid out: `index` is the offending segment.
class AlignmentError : public std::invalid_argument {
 public:
  AlignmentError(int segment, const std::string& what) : std::invalid_argument(what), index(segment) {}
  int index;
};

// The track frame at a station.
struct Frame {
  Eigen::Vector3d origin;   // on the centre line at rail-top height [m]
  Eigen::Matrix3d axes;     // columns: tangent, left, up (rolled by the cant)
  double heading = 0;       // [rad] of the tangent from +x, anticlockwise
  double curvature = 0;     // [1/m] > 0 turning left
  double cant = 0;          // [m] of the outer rail
  double roll = 0;          // [rad] about the tangent, > 0 raising the right rail
};

// Where a world point lies: its station and its position in the frame there.
struct Station {
  double s = 0;             // [m] along the centre line
  double offset = 0;        // [m] along the frame's y (left)
  double height = 0;        // [m] along the frame's z
};

class Alignment {
 public:
  // Lays the segments out from the origin, heading along +x. A transition
  // joins the segments on either side of it (a straight at the ends);
  // throws AlignmentError when a length or radius is not positive, a cant
  // is beyond kMaxCant, a curve's cant differs from its neighbour's
  // without a transition between them, or a transition has nothing to
  // join (two transitions in a row).
  explicit Alignment(const std::vector<SegmentSpec>& segments);
  // A straight of `length`.
  static Alignment straight(double length);

  double length() const { return length_; }
  // The frame at station s; beyond either end, the end's tangent extended.
  Frame at(double s) const;
  // The station of the centre-line point nearest to `p` in plan, and `p`
  // in that station's frame. `hint`: a station near the answer (the last
  // step's), or negative to search the whole line.
  Station project(const Eigen::Vector3d& p, double hint = -1) const;

 private:
  struct Piece {                   // a segment with its start state
    double s0, length;
    double k0, k1;                 // curvature at its start and end
    double cant0, cant1;           // signed: > 0 raises the right rail
    double heading0;               // [rad] at its start
    // Set once the line is laid: its start point and tangent; a curve's
    // centre; the roll's cosine and sine where the cant is constant.
    Eigen::Vector2d start = Eigen::Vector2d::Zero(), tangent0 = Eigen::Vector2d::UnitX();
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double cos_roll = 1, sin_roll = 0;
    bool constant() const { return k0 == k1; }  // a straight or a curve: in closed form
  };
  struct Node {                    // the centre line every kNodeSpacing
    double s, x, y, heading;
  };
  // The centre line in plan at station s (within [0, length]): its point,
  // tangent, heading and curvature, and the piece it lies on; in closed
  // form on a straight or a curve, from the nodes on a transition.
  struct Plan {
    Eigen::Vector2d point, tangent;
    double heading, curvature;
    int piece;
  };
  Plan plan_at(double s) const;
  int piece_at(double s) const;
  static double heading_at(const Piece& p, double s);
  // The centre line's plan displacement from station `from` to `to` within
  // piece p: in closed form on a straight or a curve, by 5-point
  // Gauss-Legendre on the heading on a transition.
  static Eigen::Vector2d advance(const Piece& p, double from, double to);
  std::vector<Piece> pieces_;
  std::vector<Node> nodes_;
  double length_ = 0;
};

// The scenario's track.alignment as segments (the loader has checked the
// fields; Alignment's constructor checks how they join).
std::vector<SegmentSpec> segments_of(const std::vector<AlignmentSegmentSpec>& spec);

// --- Curving formulas (docs/alignment.md) ------------------------------

// The balancing (equilibrium) speed of a curve [m/s]: the lateral
// acceleration in the track plane is zero, v^2 = g R h / s with s = kCantBase.
double balancing_speed(double radius, double cant, double g = 9.81);
// The cant deficiency at speed v [m]: the cant that would balance v less
// the cant there is.
double cant_deficiency(double radius, double cant, double v, double g = 9.81);
// The unbalanced lateral acceleration in the track plane [m/s^2].
double unbalanced_acceleration(double radius, double cant, double v, double g = 9.81);
// The overturning speed of a rigid vehicle [m/s]: the inner wheels unload
// when the resultant passes the outer rail, v^2 = g R (s/2 + h_cg tan(phi))
// / (h_cg - (s/2) tan(phi)) with phi the cant's roll, s = kCantBase.
double overturning_speed(double radius, double cant, double cg_height, double g = 9.81);
// Nadal's limit of Y/Q for flange climb: (tan(delta) - mu) / (1 + mu tan(delta)).
double nadal_limit(double flange_angle, double friction);

}  // namespace derail::alignment
