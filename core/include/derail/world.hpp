// The simulated world of one run: every Bullet object, the force elements
// (wheel-rail contact, primary suspension, side bearers) and the fixed-step
// loop. Bullet stays behind this interface (pimpl); callers see ids and
// plain states.
//
// One World per run, created fresh from a validated Scenario: Bullet is only
// deterministic from a fresh world.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "derail/scenario.hpp"
#include "derail/scene.hpp"
#include "derail/wheel_rail.hpp"

namespace derail {

// BogieFrame: the frame of the simplified model, the bolster of the
// detailed one (docs/model.md, "Detailed frame model"); SideFrame: its side frames.
enum class BodyRole { CarBody, BogieFrame, Wheelset, SideFrame };

// Index into World::bodies(); stable for the life of the world.
struct BodyId {
  int index = -1;
  friend bool operator==(const BodyId&, const BodyId&) = default;
};

struct BodyInfo {
  std::string name;     // "body", "bogie_1", "wheelset_3" (front to back),
                        // "bogie_1.side_frame_left" (detailed frame model)
  BodyRole role;
  double mass;          // [kg]
};

struct BodyState {
  Vec3 position = Vec3::Zero();               // centre of gravity [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Vec3 velocity = Vec3::Zero();               // [m/s]
  Vec3 angular_velocity = Vec3::Zero();       // [rad/s], world frame
  Vec3 acceleration = Vec3::Zero();           // [m/s^2] over the last step
};

// Primary suspension seat (one per axle box).
struct SeatState {
  std::string name;          // "wheelset_1.left"
  double compression = 0;    // [m] of the coil nest, from its free state
  double force = 0;          // [N] vertical spring + damper force
};

// Where a world point lies along the track: its station, its lateral
// offset and height in the track frame there, and that frame's axes
// (tangent, left, up). On a straight track: x, y, z and the identity.
struct TrackPoint {
  double station = 0;   // [m]
  double offset = 0;    // [m] > 0 left of the centre line
  double height = 0;    // [m] above the rail-top plane
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  double curvature = 0; // [1/m] of the centre line there, > 0 turning left
  double cant = 0;      // [m] of the outer rail there
};

// Secondary suspension of a car body on one bogie as it acted in the last
// step (vehicles with `body.secondary`).
struct SecondaryState {
  std::string name;                            // the bogie's: "car_2.bogie_1"
  std::array<double, 2> air_spring_compression{};  // [m] left, right, from the free state
  std::array<double, 2> air_spring_force{};    // [N] vertical, spring + damper + stop
  std::array<double, 2> yaw_damper_force{};    // [N] left, right, in tension; 0 without
  double lateral_damper_force = 0;             // [N] in tension (body moving left of the bogie)
  double lateral_stop_force = 0;               // [N] bump stop, on the body
};

// A coupling between two cars of a train as it acted in the last step.
struct CouplerState {
  std::string name;          // "car_1-car_2"
  double force = 0;          // [N] along the cars: > 0 draws them together (tension), < 0 buffs
};

// Something that happened during the run, in order of time.
struct Event {
  double time = 0;       // [s]
  std::string type;      // derailment, wheel_off_rail, wheel_on_rail, sleeper_strike,
                         // sleeper_broken, dcp_contact, dcp_end_strike
  std::string subject;   // wheel ("wheelset_1.left"), sleeper ("sleeper_42") or wall ("dcp_1")
  std::string detail;    // e.g. "sleeper 3 after the device", "segment 2"
  double value = 0;      // impulse [N s] of a strike or break; the largest longitudinal
                         // force [N] of an end strike; 0 where meaningless
};

// Averaging time of a load cell's reported peak force [s].
inline constexpr double kLoadCellWindow = 1e-3;

// One load cell of a DCP wall: a segment of the wall along the track.
// A load-cell segment of a DCP wall: a block on its anchorage. The design
// load is the force in the anchorage; the contact force of the vehicle's
// parts on the block is reported beside it.
struct LoadCell {
  std::string wall;      // "dcp_1" or "dcp_2.left"
  int segment = 0;       // 0 at the wall's start
  double x0 = 0, x1 = 0; // [m]
  double force = 0;      // |anchorage force| in the last step [N]
  double peak = 0;       // [N] largest |anchorage force|: the DCP design load
  double peak_time = 0;  // [s]
  double contact_force = 0;      // lateral contact force on the segment in the last step [N]
  double contact_peak = 0;       // [N] of the contact force averaged over 1 ms (kLoadCellWindow)
  double contact_peak_time = 0;  // [s] end of that 1 ms
  double contact_peak_step = 0;  // [N] of a single step's contact force
  double impulse = 0;    // time integral of the lateral contact force [N s]
  double displacement = 0;       // [m] lateral, in the last step
  double peak_displacement = 0;  // [m] largest |displacement|
  bool yielded = false;  // the anchorage passed its strength
};

// What the vehicle's strikes left in one struck object (impact law
// crushing): its deepest permanent dent, the work of crushing done on it
// and the largest normal force of one contact on it.
struct Damage {
  std::string object;          // "sleeper_12", "dcp_1 segment 3", "sleeper_12.left_field_clamp", a slab piece's name
  std::string kind;            // "sleeper", "dcp", "slab", "barrier", "fastener"
  double deepest_dent = 0;     // [m]
  double crushing_energy = 0;  // [J]
  double peak_force = 0;       // [N] one step's mean
};

// Wall time spent in each stage of the last step [s].
struct StepProfile {
  double read_state = 0;
  double wheel_rail = 0;
  double suspension = 0;  // and the other force elements
  double impacts = 0;     // impact law crushing: the narrow phase and the contacts' resolution
  double bullet = 0;
  double total = 0;
};

// A run stopped because the state is no longer physical.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class World {
 public:
  explicit World(const Scenario& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Advances one fixed step: force elements -> Bullet step -> state check.
  // Throws InstabilityError naming the body, the quantity and the time.
  void step();

  double time() const;       // [s] simulated
  long step_count() const;
  double time_step() const;  // [s]

  const std::vector<BodyInfo>& bodies() const;
  BodyState state(BodyId id) const;
  // Every body's state, in bodies() order (for the recorders, which read
  // them all every sample).
  const std::vector<BodyState>& states() const;
  std::vector<BodyId> bodies_with_role(BodyRole role) const;

  // Wheel-rail contact of each wheelset (bodies_with_role(Wheelset) order)
  // as applied in the last step.
  const std::vector<WheelsetContact>& wheel_contacts() const;

  // A load applied every step from now on, world frame [N] (tests,
  // quasi-static pushes), at `arm` from the body's centre of gravity (world
  // frame [m]; zero: at the centre). A zero force removes it.
  void set_external_force(BodyId id, const Vec3& force, const Vec3& arm = Vec3::Zero());
  const std::vector<SeatState>& seats() const;
  // `p` in track coordinates (docs/alignment.md); whether the track curves.
  TrackPoint track_point(const Vec3& p) const;
  bool curved_track() const;
  // Secondary suspensions, bogie by bogie (empty without).
  const std::vector<SecondaryState>& secondaries() const;
  // Couplers of a train, front to back (empty for a vehicle alone).
  const std::vector<CouplerState>& couplers() const;

  // Events so far, in order of time.
  const std::vector<Event>& events() const;
  // Every DCP load cell, wall by wall.
  std::vector<LoadCell> load_cells() const;
  // Whether wheel `side` (0 left, 1 right) of wheelset k is on its rail
  // (carried by the wheel-rail force element) or handed over to Bullet.
  bool wheel_on_rail(int wheelset, int side) const;
  // With contact.method: table, the share of wheel-rail evaluations the
  // table answered (the rest were scanned); NaN without a table.
  double contact_table_share() const;
  int sleepers_broken() const;
  // Every object struck so far under the crushing law, in build order.
  std::vector<Damage> damage() const;
  // Kinetic + gravitational + elastic energy of the force elements [J]
  // (Bullet's compliant contacts, small, are not counted).
  double mechanical_energy() const;
  const StepProfile& last_step_profile() const;
  // Collision objects in Bullet's world now: the moving bodies and the
  // track objects near them (track_window.cpp), not the whole track.
  int collision_object_count() const;

  // What there is to see, for the renderer and the pose log (built once).
  const SceneDescription& scene() const;
  // Current poses of scene().dynamic_objects, in that order.
  std::vector<ScenePose> dynamic_poses() const;
  // The current poses of the dynamic objects that can move, in that order
  // (into `out`, whose storage is reused): every body, and every sleeper
  // broken loose. The others, sleepers where they were laid, keep the pose
  // dynamic_poses() gave them.
  void moving_poses(std::vector<IndexedPose>& out) const;

  // Total weight of the vehicle [N] and the static load of each wheel [N]
  // the builder used to place it at rest.
  double vehicle_weight() const;
  double static_wheel_load() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace derail
