// Wheel-rail contact force element for a wheel that is on its rail.
//
// Pure geometry and contact mechanics (Eigen only, no Bullet): given the
// state of a wheelset, it returns the contact forces on each wheel from the
// wheel profile (S1002) against the rail profile (60E1 as laid, 1:40), by the
// virtual-penetration method: the wheel's lowest profile line against the
// rail head contour, each overlapping region a Hertzian contact patch with
// Hunt-Crossley damping and saturated Kalker creep forces (friction mu).
//
// Track frame: rails straight along +x, left rail at +y, right rail at -y,
// rail tops at z = 0, gauge points (14 mm below the top) `gauge` apart.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "derail/scenario.hpp"

namespace derail {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A profile as a single-valued function sampled on a uniform grid (0.1 mm
// from read_*_profile: the upper envelope of the file's polyline).
//   wheel: s = lateral distance from the tape circle, positive towards the
//          flange; value = radius increase over the nominal radius [m]
//          (the file's columns as they are, in metres).
//   rail:  y = lateral distance from the profile origin, positive towards
//          the gauge side (the NEGATED first column of 60E1_1in40.prr, whose
//          positive side is the field side); value = height relative to the
//          rail top [m] (the negated depth, shifted so the highest point of
//          the head is exactly 0).
// Outside [min_y, max_y] there is no material (value() returns -infinity).
class ProfileTable {
 public:
  ProfileTable() = default;
  ProfileTable(std::vector<double> samples, double min_y, double step);
  double value(double y) const;   // linear interpolation (inline below: hot path)
  double slope(double y) const;   // d value / d y (central difference; 0 outside)
  double min_y() const { return min_y_; }
  double max_y() const { return min_y_ + step_ * double(samples_.size() - 1); }
  double step() const { return step_; }
  std::size_t size() const { return samples_.size(); }

 private:
  std::vector<double> samples_;
  double min_y_ = 0;
  double step_ = 1;
  double inv_step_ = 1;
};

inline double ProfileTable::value(double y) const {
  const double u = (y - min_y_) * inv_step_;
  const double last = double(samples_.size() - 1);
  if (!(u >= 0.0) || u > last) return -std::numeric_limits<double>::infinity();
  std::size_t i = std::size_t(u);
  if (i >= samples_.size() - 1) i = samples_.size() - 2;
  const double f = u - double(i);
  return samples_[i] + (samples_[i + 1] - samples_[i]) * f;
}

inline double ProfileTable::slope(double y) const {
  // Central difference over one grid step each side (one-sided at the ends):
  // the data is piecewise linear, so this is the data's own slope, slightly
  // smoothed across its corners.
  const double u = (y - min_y_) * inv_step_;
  const double last = double(samples_.size() - 1);
  if (!(u >= 0.0) || u > last) return 0.0;
  std::size_t i = std::size_t(u + 0.5);  // nearest grid point
  if (i > samples_.size() - 1) i = samples_.size() - 1;
  const std::size_t a = i == 0 ? 0 : i - 1;
  const std::size_t b = i + 1 < samples_.size() ? i + 1 : i;
  return (samples_[b] - samples_[a]) * inv_step_ / double(b - a);
}

// Reads a SIMPACK profile (.prw wheel / .prr rail, points in mm between
// point.begin and point.end, '!' comments). Throws std::runtime_error with
// the file name on a malformed or missing file.
ProfileTable read_wheel_profile(const std::string& path);
ProfileTable read_rail_profile(const std::string& path);

struct WheelsetState {
  Vec3 position;          // centre of the axle [m], track frame
  Mat3 rotation;          // body to track frame; body y is the axle
  Vec3 velocity;          // [m/s]
  Vec3 angular_velocity;  // [rad/s], track frame
  double mass = 0;        // [kg]; <= 0: no backward-Euler creep (plain Kalker)
  Mat3 inv_inertia;       // inverse inertia tensor in the track frame [1/(kg m^2)]
};

// One contact patch: a contiguous run of profile samples where the wheel's
// lowest line is below the rail head contour (split at a prominent hump).
// Normal, point and rolling radius are means over the run weighted like the
// Hertz load (local normal overlap minus half its maximum), so they stay
// continuous where the profiles are nearly conformal.
struct ContactPatch {
  Vec3 point = Vec3::Zero();         // contact point on the wheel's lowest line, track frame [m]
  Vec3 normal = Vec3::UnitZ();       // unit, from the rail into the wheel (in the track y-z plane)
  Vec3 tangent_long = Vec3::UnitX(); // track x projected into the tangent plane
  Vec3 tangent_lat = Vec3::UnitY();  // tangent_long x tangent_lat = normal
  double wheel_s = 0;                // wheel profile coordinate of the contact point [m]
  double rail_y = 0;                 // rail profile coordinate (gauge side positive) [m]
  double contact_angle = 0;          // [rad], > 0 when the normal leans towards the track centre (flange side)
  double vertical_overlap = 0;       // largest vertical overlap [m] (> 0)
  double overlap = 0;                // normal overlap delta: largest vertical overlap * cos(local angle) [m]
  double overlap_rate = 0;           // d delta / dt from the contact point velocity [m/s]
  double rolling_radius = 0;         // wheel radius at the patch [m]
  double stiffness = 0;              // Hertz K, N = K delta^1.5 (before damping) [N/m^1.5]
  double normal_force = 0;           // [N] (>= 0)
  double contact_radius = 0;         // Hertz c = sqrt(ab) [m]
  double f11 = 0, f22 = 0, f23 = 0;  // Kalker linear coefficients [N], [N], [N m]
  double creepage_long = 0;          // xi_x = slip velocity . tangent_long / V
  double creepage_lat = 0;           // xi_y = slip velocity . tangent_lat / V
  double spin = 0;                   // phi = omega . normal / V [1/m]
  double linear_long = 0;            // Kalker's linear force along tangent_long, -f11 xi_x [N]
  double linear_lat = 0;             // along tangent_lat, -f22 xi_y -+ f23 phi [N]
  double creep_long = 0;             // creep force on the wheel along tangent_long (backward Euler,
                                     // then saturated to mu N) [N]
  double creep_lat = 0;              // along tangent_lat [N]
  Vec3 force = Vec3::Zero();         // total patch force on the wheel, track frame [N]
};

// Contact on one wheel. Index 0 is the left wheel (+y), 1 the right (-y).
struct WheelContact {
  static constexpr int kMaxPatches = 4;
  bool in_contact = false;      // some profile sample overlaps the rail (force may still be 0 when separating)
  int patches = 0;              // 1 = tread, 2 = tread and flange (ordered from the field side to the flange;
                                // a run of overlap is split where the gap rises half-way back between minima)
  std::array<ContactPatch, kMaxPatches> patch{};
  Vec3 point = Vec3::Zero();    // contact point of the patch with the largest overlap
  Vec3 force = Vec3::Zero();    // total force on the wheel, track frame [N]
  double normal_force = 0;      // sum of patch normal forces [N]
  double vertical_force = 0;    // force.z (V) [N]
  double lateral_force = 0;     // force.y (track frame, +y = left) [N]
  double contact_angle = 0;     // of the patch with the largest normal force [rad]
  double penetration = 0;       // largest normal overlap [m]
  double flange_gap = 0;        // smallest vertical gap of the flange region [m] (<= 0 in flange contact;
                                // +infinity when no flange sample is above the rail head)
  double min_gap = 0;           // smallest vertical gap of the whole wheel [m] (< 0 in contact;
                                // +infinity when the wheel is beside its rail)
};

struct WheelsetContact {
  std::array<WheelContact, 2> wheel;
  Vec3 force = Vec3::Zero();    // sum over both wheels [N]
  Vec3 torque = Vec3::Zero();   // about the wheelset centre [N m]
};

// Kalker's linear creep coefficients (dimensionless) for a circular patch.
struct KalkerCoefficients {
  double c11 = 0, c22 = 0, c23 = 0;
};

class WheelRailContact {
 public:
  // The flange region of the wheel profile (for flange_gap and
  // flangeway_clearance) starts where, going from the tape circle towards
  // the flange, the radius increase first reaches this height: the EN 13715
  // reference height of the flange thickness (S1002: s = 37.5 mm, 60 deg).
  // Not a fixed s: at rest the conformal tread patch already reaches s = +10 mm.
  static constexpr double kFlangeRegionHeight = 0.010;  // [m]
  // Gauge points lie on the gauge face this far below the rail top (EN 13848-1).
  static constexpr double kGaugePointDepth = 0.014;    // [m]
  // Floor of the rolling speed that normalises the creepages.
  static constexpr double kMinRollingSpeed = 0.1;      // [m/s]

  // Builds the contact geometry for one wheelset on the track.
  // `sample_step` is the lateral spacing of the wheel profile's samples
  // (the scan's resolution; finer only to measure its discretisation).
  static constexpr double kSampleStep = 0.5e-3;  // [m]
  WheelRailContact(const ProfileTable& wheel_profile, const ProfileTable& rail_profile,
                   const TrackSpec& track, const WheelsetSpec& wheelset,
                   const ContactSpec& contact, double sample_step = kSampleStep);

  // Contact forces for the current state. `dt` is the fixed step, used for a
  // backward-Euler treatment of the creep damping (the creep force is the
  // one that a linear creep law would give at the end of the step, solved
  // for all patches of the wheelset together, then saturated), so that
  // creep stays stable at low speed without changing it when dt -> 0.
  // state.mass <= 0 or dt <= 0 disables that treatment (plain Kalker).
  // Allocation-free, no state between calls. A wheel with active[i] false
  // (handed over to Bullet collision) gets its gaps computed but no force;
  // one with looked_at[i] false too is not looked at (no force, its gaps
  // +infinity, as for a wheel beside its rail).
  WheelsetContact compute(const WheelsetState& state, double dt, std::array<bool, 2> active = {true, true},
                          std::array<bool, 2> looked_at = {true, true}) const;

  // The rail's profile as given (read_rail_profile).
  const ProfileTable& rail_profile() const { return rail_; }

  // Height of the wheelset centre above the rail top at which a centred,
  // level, resting wheelset carries `load` [N] in total (bisection).
  double equilibrium_height(double load) const;

  // Lateral shift of a centred, level wheelset at nominal height at which the
  // flange of the wheel on that side first touches its rail [m] (> 0).
  // "At nominal height" = the wheel resting on its tread (its deepest tread
  // point just touching); vertical gaps do not depend on the height.
  double flangeway_clearance() const;

  // Rolling radius of each wheel for a level wheelset shifted laterally by y
  // (radius at the wheel's first point of contact with its rail).
  double rolling_radius(int wheel, double lateral_shift) const;

  // --- geometry and constants (for tests, logging and the hand-over) ---
  double nominal_radius() const { return nominal_radius_; }
  double tape_circle_y(int wheel) const { return wheel_origin_y_[wheel]; }  // axle frame
  double rail_origin_y(int wheel) const { return rail_origin_y_[wheel]; }   // track frame
  double flange_back() const { return flange_back_; }  // flange back to tape circle, from the profile [m]
  double flange_region_start() const { return flange_start_; }  // wheel s of kFlangeRegionHeight [m]
  double profile_depth() const { return wheel_max_ - wheel_min_; }  // flange tip over the lowest tread point [m]
  double effective_modulus() const { return e_star_; }  // E* = E / (2 (1 - nu^2))
  double shear_modulus() const { return shear_modulus_; }
  const KalkerCoefficients& kalker() const { return kalker_; }
  // Hertz K = 4/3 E* sqrt(Re) for a wheel of rolling radius r on the rail crown.
  double hertz_stiffness(double wheel_radius) const;
  // Hertz contact radius c = (3 N Re / (4 E*))^(1/3).
  double contact_radius(double normal_force, double wheel_radius) const;
  // Kalker's C11, C22, C23 for a/b = 1 interpolated linearly in Poisson's ratio.
  static KalkerCoefficients kalker_coefficients(double poisson_ratio);

  // Contact tables (wheel_rail_table.cpp): the patches' geometry tabulated
  // once over each wheel's lateral shift, roll and overlap, and
  // interpolated in compute() instead of scanning the profiles. States
  // outside the table, or between nodes whose patches differ, are scanned,
  // as are all states before this is called (contact.method: scan).
  // Tables are shared between elements of the same profiles and geometry.
  void use_table();
  bool has_table() const { return table_ != nullptr; }
  // Wheels answered by the table and by the scan since construction (with
  // a table); for the benchmark.
  long table_hits() const { return table_hits_; }
  long table_misses() const { return table_misses_; }
  // The geometry the table gives for a wheel (false: outside the table, or
  // no table); exposed for the tests that hold it against the scan.
  bool table_geometry(int wheel, const Vec3& position, const Mat3& rotation, WheelContact& out) const;

 private:
  struct Scan;   // per-wheel sampling of the gap function (wheel_rail.cpp)
  struct Table;  // wheel_rail_table.cpp
  std::shared_ptr<const Table> table_;
  mutable long table_hits_ = 0, table_misses_ = 0;
  std::shared_ptr<const Table> build_table() const;
  void fill_table(const Table& table, int roll_row, int first_shift) const;  // one block of nodes
  // Patch geometry of one wheel (contact point, normal, overlap, radius),
  // and its gaps: by scanning the profiles, or from the table.
  void scan_patches(int wheel, const Vec3& position, const Mat3& rotation, bool want_patches,
                    WheelContact& out) const;
  void patches_from_scan(int wheel, Scan& scan, WheelContact& out) const;
  void local_normals(double sigma, int lo, int hi, Scan& scan) const;
  // The left wheel at a pose lowered until its smallest gap, refined
  // between samples, is -overlaps[l] [m] for each l in turn: out[l] gets
  // the scan's patches (one scan for all). Returns the pose's own gaps: that
  // refined one and the scan's min_gap and flange_gap (+infinity when the
  // wheel is not over its rail head).
  struct ScanTop {
    double refined_gap, min_gap, flange_gap;
  };
  ScanTop scan_levels(const Vec3& position, const Mat3& rotation, const double* overlaps, int count,
                      WheelContact* out) const;
  bool table_patches(int wheel, const Vec3& position, const Mat3& rotation, bool want_patches,
                     WheelContact& out) const;
  // Normal and creep forces of a patch from its geometry and the motion.
  void patch_forces(const WheelsetState& st, double speed, double dir, double dt, ContactPatch& cp) const;
  static constexpr int kMaxSamples = 2048;  // a 135 mm profile at 0.07 mm
  void scan_wheel(int wheel, const Vec3& position, const Mat3& rotation, Scan& out) const;
  // Total vertical force of a centred, level, resting wheelset at height z.
  double level_vertical_force(double z) const;
  void implicit_creep(const WheelsetState& st, double speed, double dt, WheelsetContact& out) const;

  ProfileTable wheel_;
  ProfileTable rail_;
  std::vector<double> sample_s_;   // wheel profile samples (~0.5 mm): s [m]
  std::vector<double> sample_w_;   // radius increase [m]
  std::vector<double> sample_dw_;  // its slope d w / d s
  double sample_step_ = 0;         // uniform spacing of the samples [m]
  double wheel_min_ = std::numeric_limits<double>::infinity();   // range of the radius increase [m]
  double wheel_max_ = -std::numeric_limits<double>::infinity();
  double flange_start_ = 0;        // wheel s where the flange region begins [m]
  int flange_first_ = 0;           // first sample index with s >= flange_start_
  double rail_origin_y_[2];        // track y of each rail profile's origin
  double wheel_origin_y_[2];       // axle-frame y of each wheel's tape circle
  double flange_back_ = 0.070;
  double nominal_radius_;
  double friction_;
  ContactSpec contact_;
  double e_star_ = 0;
  double shear_modulus_ = 0;
  KalkerCoefficients kalker_;
};

}  // namespace derail
