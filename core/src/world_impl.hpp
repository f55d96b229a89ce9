// Internals of World, shared by world_build.cpp (Scenario -> Bullet objects)
// and world_step.cpp (the fixed-step loop), world_detailed.cpp (the
// detailed frame model). The only core files that include Bullet are these.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <tuple>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>

#include "alignment/alignment.hpp"
#include "collision_cull.hpp"
#include "impact/impact.hpp"
#include "seam_filter.hpp"
#include "track_pairs.hpp"
#include "derail/suspension.hpp"
#include "derail/vehicle_layout.hpp"
#include "derail/vehicle_outline.hpp"
#include "derail/world.hpp"

namespace derail {

inline btVector3 to_bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline Mat3 rotation_of(const BodyState& s) { return s.orientation.toRotationMatrix(); }

// Position and velocity of a point fixed in a body, at `world_offset` from
// its centre of gravity.
struct PointMotion {
  Vec3 position;
  Vec3 velocity;
};
inline PointMotion point_on(const BodyState& s, const Vec3& world_offset) {
  return {s.position + world_offset, s.velocity + s.angular_velocity.cross(world_offset)};
}
inline Mat3 to_eigen(const btMatrix3x3& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}

// Collision groups. A wheelset collides with a rail only once that wheel
// has been handed over from the wheel-rail force element (derailed); vehicle
// parts never collide with each other (their joints and springs model that);
// loose sleepers ignore rails, fasteners and DCP walls, which they may
// overlap where they were laid.
namespace group {
inline constexpr int slab = 1 << 0;        // slab and side barriers
inline constexpr int sleeper = 1 << 1;     // sleepers held to the slab
inline constexpr int fastener = 1 << 2;
inline constexpr int rail_left = 1 << 3;
inline constexpr int rail_right = 1 << 4;
inline constexpr int dcp = 1 << 5;
inline constexpr int device = 1 << 6;
inline constexpr int vehicle = 1 << 7;     // car body, bogie frames
inline constexpr int wheelset = 1 << 8;
inline constexpr int loose = 1 << 9;       // broken sleepers
// What each group collides with.
inline constexpr int wheelset_mask = slab | sleeper | fastener | dcp | device | loose;
inline constexpr int vehicle_mask = slab | sleeper | fastener | dcp | loose;
inline constexpr int loose_mask = slab | sleeper | vehicle | wheelset | loose;
inline int mask_of(int g) {
  if (g == slab || g == sleeper) return vehicle | wheelset | loose;
  if (g == fastener || g == dcp) return vehicle | wheelset;
  return wheelset;  // rails, device
}
}  // namespace group

// What a Bullet collision object is, for contact bookkeeping
// (btCollisionObject user index = kind, user index 2 = index of that kind).
enum class ObjectKind { none = 0, slab, barrier, sleeper, fastener, rail, dcp, device, body, frame, wheelset };

struct Sleeper {
  int object = -1;             // index into track_objects while held; -1 once loose
  int loose_body = -1;         // index into loose_sleepers once broken
  int scene_object = -1;
  double x = 0;
  double strike_impulse = 0;   // impact_law bullet: horizontal impulse of the current strike [N s]
  int quiet_steps = 0;         // steps since the last wheel contact
  ScenePose laid;              // its pose as laid (held sleepers never move)
  int dynamic_source = -1;     // its place in dynamic_sources (breakable sleepers)
};

// A track object the vehicle's steel parts strike through the impact law
// (world_impact.cpp): what it is made of, and what the strikes left in it.
// Its collision object's user pointer points here.
struct ImpactTarget {
  const MaterialSpec* material = nullptr;
  ObjectKind kind = ObjectKind::none;
  int index = 0;               // sleeper index, or wall index for a DCP box
  int cell = -1;               // a DCP box's load cell
  int id = 0;                  // index in impact_targets
  double deepest_dent = 0;     // [m] largest permanent indentation left in it
  double crushing_energy = 0;  // [J] work of crushing done on it
  double peak_force = 0;       // [N] largest normal force of one contact on it (a step's mean)
  std::string name;            // the track object's
};

// One steel part's contact with one target (impact law state).
struct ContactState {
  impact::CrushingState crush;
  Vec3 dent_local = Vec3::Zero();  // where the dent is, in the target's frame
  impact::ContactShape shape;      // as the contact began
  double pressure = 0;             // [Pa] its crushing limit
  // The resolution's indentation less the geometry's (resolve_normal
  // follows the velocity through a step, the bodies move by its end value).
  double offset = 0;                                     // [m]
  Vec3 point = Vec3::Zero(), normal = Vec3::Zero();      // where and which way it pressed last
  bool joined = false;                                   // on a box laid end to end with the next
  double elastic = 0, stiffness = 0;                     // at the last step's end [m], [N/m]
  long last_step = -1;
};

// One contact's force this step, for the bookkeeping (process_contacts).
struct ImpactRecord {
  int body;                    // the steel part's body index
  const ImpactTarget* target;
  Vec3 force;                  // on the target, world frame [N]
  Vec3 point;
  double normal_force;         // [N]
};

// The steel part's collision shapes, per child of its compound, for the
// impact law: a cylinder (wheel, flange, axle) or a box.
struct PartShape {
  bool cylinder = false;
  double radius = 0;           // [m] cylinder
  double width = 0;            // [m] cylinder: along its axis; box: its smallest dimension
  Vec3 offset = Vec3::Zero();  // in the body's frame
  Vec3 half = Vec3::Zero();    // [m] box: half extents in the body's frame
};

// A load-cell segment of a DCP wall: a block on its anchorage that moves
// across the track only (its boxes follow it), pushed by the contact
// forces of this step.
struct Segment {
  std::vector<int> objects;         // its track objects
  std::vector<btTransform> laid;    // their poses as laid (u = 0)
  double mass = 0;                  // [kg]
  impact::AnchorageLaw law;
  impact::AnchorageState state;
  // Across and along the track at the cell's middle (world; on a straight
  // track y and x): the anchorage acts across.
  Vec3 across = Vec3::UnitY(), along = Vec3::UnitX();
  double u = 0, v = 0;              // displacement [m] and velocity [m/s] across
  double contact_force = 0;         // on the segment this step, across [N]
  double anchor_force = 0;          // in the anchorage this step [N], restoring
  double joint_stiffness = 0;       // [N/m] to the next segment of the wall (0: the last)
  // Vector w (world) along the track, across it and up its wall.
  Vec3 in_track(const Vec3& w) const { return {w.dot(along), w.dot(across), w.dot(along.cross(across))}; }
};

// A DCP wall and its load cells.
struct Wall {
  int spec = 0;                // index into scenario.containment
  std::string name;            // "dcp_1", "dcp_2.left"
  std::vector<double> cell_x;  // load cell boundaries, start ... end (a flare is one cell)
  double cell_middle(int cell) const { return (cell_x[size_t(cell)] + cell_x[size_t(cell) + 1]) / 2; }
  std::vector<Segment> segments;        // one per load cell
  std::vector<double> anchor_peak;      // [N] largest |anchorage force| per cell: the design load
  std::vector<double> anchor_peak_time;
  std::vector<double> displacement_peak;  // [m] largest |u| per cell
  std::vector<double> segment_force;    // this step, lateral contact |Fy| per load cell [N]
  // The peak load is that of the force averaged over the last 1 ms (a load
  // cell's bandwidth): a single step's contact force depends on the step.
  std::vector<std::vector<double>> window;  // per cell, the last steps' forces (ring)
  std::vector<double> window_sum;
  std::size_t window_pos = 0;
  std::vector<double> segment_peak;     // [N] of the 1 ms mean
  std::vector<double> segment_peak_time;
  std::vector<double> segment_peak_step;  // [N] of single steps
  std::vector<double> segment_impulse;  // integral of |Fy| over time [N s]
  double force = 0;                     // this step, whole wall [N]
  bool touched = false;
  // Vehicle parts in a contact episode with the wall: an episode ends after
  // 10 ms without contact.
  struct Episode {
    std::string part;
    int quiet_steps = 0;     // since the part last touched the wall
    int end_strike = -1;     // index of its dcp_end_strike event, once it struck end-on
  };
  std::vector<Episode> in_contact;
};

// Primary suspension seat: frame point and axle box coincide at rest.
struct Seat {
  int frame;                 // body index
  int wheelset;              // body index
  const PrimarySuspensionSpec* spec;  // its bogie's
  const ProgressiveSpring* spring;    // its bogie's coils
  Vec3 frame_local;          // seat point in the frame's body coordinates
  double axle_y;             // axle box position along the axle [m]
  double static_compression; // [m] at rest; the nest's free state lies this far above
};

// Spring nest of the detailed frame model between a side frame's spring
// plate and the bolster end above it, coincident at rest
// (world_detailed.cpp).
struct Nest {
  int bolster;               // body index
  int side_frame;            // body index
  Vec3 bolster_local;        // nest top in the bolster's body coordinates
  Vec3 side_local;           // spring plate in the side frame's body coordinates
  double static_compression; // [m] at rest
};

// Side bearer: body pad above frame pad, coincident at rest.
struct SideBearer {
  int car_body;
  int frame;
  const BodyBogieLinkSpec* link;  // the car body's
  Vec3 body_local;
  Vec3 frame_local;
};

// Centre pivot of a car body on a bogie frame (a ball joint in Bullet),
// with its yaw damping (the centre bowl's friction stand-in).
struct Pivot {
  int car_body;
  int frame;
  double yaw_damping;        // [N*m*s/rad]
};

// Secondary suspension of a car body on one bogie (world_secondary.cpp):
// air springs, traction rod, bump stop, dampers and anti-roll bar between
// body points and frame points that coincide at rest.
struct SecondaryMount {
  int car_body;
  int frame;
  const SecondarySuspensionSpec* spec;   // the body's
  SeriesDamper lateral_damper, yaw_damper;
  // Where each element meets, in body and frame coordinates: the bogie
  // centre at the air springs' height, the springs (left, right), the yaw
  // dampers (left, right) and the lateral damper.
  Vec3 centre_body, centre_frame;
  std::array<Vec3, 2> spring_body, spring_frame, yaw_body, yaw_frame;
  Vec3 lateral_body, lateral_frame;
  double static_compression;             // [m] each air spring's at rest
  // State of the dampers' strokes (the Maxwell elements).
  std::array<double, 2> yaw_stroke{};
  double lateral_stroke = 0;
};

// Coupler bar between two cars' body ends (CouplerSpec): a force along the
// line between its two heads, free within the slack.
struct Coupler {
  int front_car;             // body index of the car ahead
  int rear_car;
  Vec3 front_local;          // its head on the front car's rear end, body coordinates
  Vec3 rear_local;           // on the rear car's front end
};

// The derailment device's guide face: y = y0 + slope (x - x0) for x0 <= x <= x1,
// pushing the outer face of the wheel on `side` (+1 left, -1 right) inwards.
struct Guide {
  bool active = false;
  double side = 0;
  double x0 = 0, x1 = 0, y0 = 0, slope = 0, height = 0, friction = 0, stiffness = 0, damping = 0;
  double max_force = 0;  // [N] infinite: no limit
};

// A static track object and whether it is in Bullet's world now
// (track_window.cpp: only those near a moving body are).
// A static track object (every collision object that is not a rigid
// body): on a curved track it knows its top.
struct TrackObject : public btCollisionObject {
  // [m] on a curved track: its highest point above the rail-top plane in
  // the track frame there, its contact threshold included (as Bullet widens
  // a bounding box); infinite: it may reach any height.
  double top = INFINITY;
};

struct TrackSlot {
  double x0 = 0, x1 = 0;   // its extent along the track [m]
  int group = 0;           // collision group (group::...)
  bool in_world = false;
  bool retired = false;    // a broken sleeper's held object: never again
};

// Force of a stop on a deflection x: nothing within +-clearance, then
// `stiffness` beyond it, against the deflection (pedestal stops, nest stops).
inline double stop_force(double x, double clearance, double stiffness) {
  const double over = std::abs(x) - clearance;
  return over > 0 ? -std::copysign(stiffness * over, x) : 0.0;
}

// Elastic energy of that stop [J].
inline double stop_energy(double x, double clearance, double stiffness) {
  const double over = std::max(0.0, std::abs(x) - clearance);
  return 0.5 * stiffness * over * over;
}

// Colours for drawing, linear RGB, by category ("slab", "frame", ...).
std::array<float, 3> colour_of(const std::string& category);

// Bullet's world, stepped as derail steps it: once per call, no sub-steps,
// its collision detection run by the step itself before the force elements
// (so that the impact law sees this step's contacts), not again in
// stepSimulation. Skipped, because they compute nothing any later part
// reads: the kinematic state (no body is kinematic), predictive contacts
// (no body has a CCD motion threshold), the activation update (every body
// has DISABLE_DEACTIVATION), the motion states (no body has one), a
// damping of zero, and the islands' walks over the static track objects.
// So a step is Bullet's own, bit for bit.
class DerailDynamicsWorld : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  int stepSimulation(btScalar time_step, int = 0, btScalar = 0) override {
    // Bullet's variable-step branch (maxSubSteps 0) with one sub-step
    m_fixedTimeStep = 0;
    m_localTime = m_latencyMotionStateInterpolation ? 0 : time_step;
    applyGravity();
    internalSingleStepSimulation(time_step);
    clearForces();
    return 1;
  }
  // Bullet walks every object in the world for the active ones, which are
  // only the bodies: every track object is static and ISLAND_SLEEPING, so
  // its AABB is never updated (setForceUpdateAllAabbs(false)). The bodies
  // are updated in the world's own order, which shapes the broadphase tree.
  void updateAabbs() override {
    if (getForceUpdateAllAabbs()) return btDiscreteDynamicsWorld::updateAabbs();
    in_world_order(moving_);
    for (btRigidBody* b : moving_)
      if (b->isActive() && b->getBroadphaseHandle()) updateSingleAabb(b);
  }
  // Takes a body out of the broadphase, as removing it from the world does,
  // but leaves it in the world (track_pairs: station: its pairs with the
  // track are derail's own). Bullet then has no pair of it, and so no
  // island union.
  void drop_from_broadphase(btCollisionObject& o) {
    if (btBroadphaseProxy* h = o.getBroadphaseHandle()) {
      getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(h, getDispatcher());
      getBroadphase()->destroyProxy(h, getDispatcher());
      o.setBroadphaseHandle(nullptr);
    }
  }
  // Pairs of bodies outside the broadphase that share an island this step
  // (a station body and a loose sleeper whose boxes meet), as Bullet's
  // broadphase pairs unite theirs.
  std::vector<std::pair<const btCollisionObject*, const btCollisionObject*>> united;
  void detect_collisions() {
    btDiscreteDynamicsWorld::performDiscreteCollisionDetection();
    detected_ = true;
  }
  void performDiscreteCollisionDetection() override {
    if (!detected_) btDiscreteDynamicsWorld::performDiscreteCollisionDetection();
    detected_ = false;
  }

 protected:
  // Bullet's, less the damping: every body here has none (nor Bullet's
  // additional damping, which derail never sets), and Bullet's factor
  // pow(1 - 0, dt) is exactly 1 (two pow calls a body and step).
  void predictUnconstraintMotion(btScalar time_step) override {
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* body = m_nonStaticRigidBodies[i];
      if (body->isStaticOrKinematicObject()) continue;
      if (body->getLinearDamping() != 0 || body->getAngularDamping() != 0) body->applyDamping(time_step);
      body->predictIntegratedTransform(time_step, body->getInterpolationWorldTransform());
    }
  }
  void saveKinematicState(btScalar) override {}
  void createPredictiveContacts(btScalar) override {}
  void updateActivationState(btScalar) override {}

  // Bullet's (btDiscreteDynamicsWorld::calculateSimulationIslands and its
  // island manager's updateActivationState and storeIslandActivationState,
  // 3.24, as built with STATIC_SIMULATION_ISLAND_OPTIMIZATION): the same
  // union-find over the same bodies in the world's order, the same unions,
  // less two walks over every object in the world (hundreds of track
  // objects, every step) that only find them static. A static object's
  // island tag stays -1 and its companion id negative, as Bullet leaves
  // them (it sets -1 then -2); what reads them asks only for the sign.
  void calculateSimulationIslands() override {
    btSimulationIslandManager& islands = *getSimulationIslandManager();
    btUnionFind& union_find = islands.getUnionFind();
    // Not moving_: a loose sleeper may have joined the world since the AABBs were updated.
    in_world_order(dynamic_);
    std::erase_if(dynamic_, [](const btRigidBody* b) { return b->isStaticOrKinematicObject(); });
    for (std::size_t k = 0; k < dynamic_.size(); ++k) {
      dynamic_[k]->setIslandTag(int(k));
      dynamic_[k]->setCompanionId(-1);
      dynamic_[k]->setHitFraction(1);
    }
    union_find.reset(int(dynamic_.size()));
    islands.findUnions(getDispatcher(), this);
    auto unite = [&](const btCollisionObject* a, const btCollisionObject* b) {
      if (a && !a->isStaticOrKinematicObject() && b && !b->isStaticOrKinematicObject())
        union_find.unite(a->getIslandTag(), b->getIslandTag());
    };
    for (const auto& [p, q] : united) unite(p, q);
    for (int i = 0; i < m_predictiveManifolds.size(); ++i)
      unite(m_predictiveManifolds[i]->getBody0(), m_predictiveManifolds[i]->getBody1());
    for (int i = 0; i < m_constraints.size(); ++i)
      if (m_constraints[i]->isEnabled()) unite(&m_constraints[i]->getRigidBodyA(), &m_constraints[i]->getRigidBodyB());
    for (std::size_t k = 0; k < dynamic_.size(); ++k) {
      dynamic_[k]->setIslandTag(union_find.find(int(k)));
      union_find.getElement(int(k)).m_sz = dynamic_[k]->getWorldArrayIndex();
      dynamic_[k]->setCompanionId(-1);
    }
  }

 private:
  // The bodies in the world's order (m_nonStaticRigidBodies holds them in
  // the order they were added, or added again).
  void in_world_order(std::vector<btRigidBody*>& out) const {
    out.clear();
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) out.push_back(m_nonStaticRigidBodies[i]);
    std::sort(out.begin(), out.end(), [](const btRigidBody* a, const btRigidBody* b) {
      return a->getWorldArrayIndex() < b->getWorldArrayIndex();
    });
  }

  bool detected_ = false;
  std::vector<btRigidBody*> moving_;   // this step's bodies, in world order
  std::vector<btRigidBody*> dynamic_;  // the islands' bodies, in world order
};

// Bullet's ball joint less its legacy Jacobian: buildJacobian fills, every
// step, entries only the obsolete solver path reads (1 400 instructions a
// step for a wagon's two centre pivots).
class PivotJoint : public btPoint2PointConstraint {
 public:
  using btPoint2PointConstraint::btPoint2PointConstraint;
  void buildJacobian() override { m_appliedImpulse = 0; }
};

struct World::Impl {
  explicit Impl(const Scenario& s);
  ~Impl();

  // --- built once (world_build.cpp) ---
  Scenario scenario;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  CollisionCull cull;  // before the dispatcher that uses it
  std::unique_ptr<SeamlessDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<DerailDynamicsWorld> dynamics;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::map<std::array<double, 3>, btCollisionShape*> box_shapes;  // track boxes by half extents
  std::vector<std::unique_ptr<btCollisionObject>> track_objects;
  std::vector<TrackSlot> track_slots;     // one per track object
  std::vector<int> track_by_x0;           // track object indices by x0 (then index)
  double longest_track_piece = 0;         // [m] largest x1 - x0
  std::vector<int> track_in_world;        // indices now in the world, in track_by_x0 order
  // simulation.track_pairs: station: the station bodies' pairs with the
  // held track (freed before the dispatcher), each object's box, and one
  // body's candidates of the step (world_track_pairs.cpp).
  std::unique_ptr<TrackPairs> track_pairs;
  // The bodies whose track pairs are TrackPairs': the wheelsets (their
  // index k first, in order: mask -1, wheelset_track_mask(k)), then the
  // vehicle's other bodies (compounds, single convex shapes) with their
  // fixed masks.
  struct StationBody {
    int body;  // index in rigid
    int mask;
  };
  std::vector<StationBody> station_bodies;
  std::vector<std::array<btVector3, 2>> track_boxes;  // per track object
  std::vector<TrackPairs::Candidate> track_candidates;
  std::vector<TrackPairs::Candidate> loose_boxes;  // the loose sleepers' of the step
  // The track objects by x0 in two lists, pieces up to kShortPiece long
  // (sleepers, clamps) and longer (slab, rails, walls), each with its
  // longest: a body's search reaches back only as far as its list's
  // pieces are long.
  static constexpr double kShortPiece = 1.0;  // [m]
  struct PieceIndex {
    std::vector<int> by_x0;
    double longest = 0;
  };
  std::array<PieceIndex, 2> pieces;
  // Per station body, the held pieces near it: those whose boxes meet its box
  // fattened by kNearMargin, in the lists' order, and whether each can
  // touch it, found again only when its box leaves the fattened one, its
  // mask changes, or the track in the world does (track_epoch), as a
  // broadphase keeps fattened boxes.
  static constexpr double kNearMargin = 0.1;  // [m]
  struct NearTrack {
    btVector3 lo, hi;       // the fattened box
    double s_lo = 0, s_hi = 0;  // and its extent along the track
    int mask = -1;
    long epoch = -1;
    struct Piece {
      int object;
      bool may_touch;  // World::Impl::reach, which rests on the mask (the wheels on their rails) and the piece
    };
    std::vector<Piece> pieces;
  };
  std::vector<NearTrack> near_track;      // per station body
  std::vector<double> station_body_hint;  // per station body on a curve: its last station
  long track_epoch = 0;  // counts the changes of the held track in the world
  std::vector<std::unique_ptr<btRigidBody>> rigid;  // index = BodyId.index
  std::vector<std::unique_ptr<btTypedConstraint>> joints;
  std::vector<std::unique_ptr<btRigidBody>> loose_sleepers;

  std::vector<BodyInfo> infos;
  SceneDescription scene;
  // Source of each of scene.dynamic_objects' pose: (body index, -1) for a
  // vehicle body, (-1, sleeper index) for a breakable sleeper.
  std::vector<std::pair<int, int>> dynamic_sources;
  // Those that can move, in order: every body, and the sleepers broken
  // loose (break_sleeper adds them).
  std::vector<int> moving_sources;
  // The pose of a dynamic source that moves: a body, or a sleeper broken loose.
  ScenePose moving_pose(int body, int sleeper) const;
  std::vector<BodyId> wheelsets, frames, car_bodies, side_frames;
  std::vector<Nest> nests;   // detailed frame model: two per bogie
  std::unique_ptr<WheelRailContact> contact;
  VehicleLayout layout;       // of `scenario` (vehicle_layout.hpp)
  std::vector<std::unique_ptr<ProgressiveSpring>> primaries;  // one per bogie
  std::vector<Seat> seat_defs;
  std::vector<SideBearer> bearers;
  std::vector<Pivot> pivots;
  // The track's alignment (docs/alignment.md): `curved` when the scenario
  // gives one; a straight track is laid and run in world coordinates.
  alignment::Alignment alignment = alignment::Alignment::straight(1.0);
  bool curved = false;
  // Per wheelset on a curved track: its station (the next projection's
  // hint) and the track frame there this step (world_alignment.cpp).
  std::vector<double> wheelset_station;
  std::vector<alignment::Frame> wheelset_frame;
  std::vector<double> body_station;      // per body, the track window's hint
  // Where a body may go before the run is called unstable: the track's plan
  // extent and 50 m beyond (world x, y).
  double bounds_lo[2] = {-50, -50}, bounds_hi[2] = {50, 50};
  std::vector<SecondaryMount> mounts;  // secondary suspensions, one per body on a bogie
  std::vector<SecondaryState> secondary_states;
  std::vector<Coupler> couplers;
  double weight = 0;
  double wheel_load = 0;
  double speed_limit = 0;    // instability guard [m/s]

  // --- per step (world_step.cpp) ---
  double dt = 0;
  long steps = 0;
  std::vector<BodyState> states;
  std::vector<WheelsetContact> contacts;
  std::vector<SeatState> seats;
  std::vector<CouplerState> coupler_states;  // one per coupler
  struct ExternalForce {
    Vec3 force = Vec3::Zero();  // world frame [N]
    Vec3 arm = Vec3::Zero();    // from the centre of gravity, world frame [m]
  };
  std::vector<ExternalForce> external_forces;  // per body
  // Hand-over: whether each wheel (wheelset k, 0 left / 1 right) is carried
  // by the wheel-rail force element (true) or by Bullet collision.
  std::vector<std::array<bool, 2>> on_rail;
  // Each wheel's min_gap in the previous step, and whether this step its
  // profile came over the rail head from beside it (see apply_wheel_rail).
  std::vector<std::array<double, 2>> previous_gap;
  std::vector<std::array<bool, 2>> side_entry;
  // Per wheel, the overlap with its rail at the last step it waited beside
  // the head (update_hand_over); infinite when it was not waiting.
  std::vector<std::array<double, 2>> beside_overlap;
  // Per wheel, the overlap with its rail that Bullet was handed with it and
  // must not push out (absorb_handover_overlaps); 0 once resolved.
  std::vector<std::array<double, 2>> handover_overlap;
  std::array<std::pair<double, double>, 2> rail_head{};  // track y range of each rail head
  std::vector<Sleeper> sleepers;
  double device_end = -1;            // sleepers past this x are counted 1, 2, ... for strikes
  std::vector<Wall> walls;
  Guide guide;
  std::vector<Event> events;
  // Strikes in progress: (wheel key = 2 k + side, sleeper) pairs in contact last step.
  std::vector<std::pair<int, int>> strikes_active;
  std::vector<int> pending;          // impact_law bullet: sleepers whose strike impulse is not zero
  bool crushing = false;             // simulation.impact_law is crushing
  // Impact law (world_impact.cpp).
  std::deque<ImpactTarget> impact_targets;  // stable: objects point at them
  std::map<std::tuple<int, int, int>, ContactState> contact_states;  // (body, child, target id)
  std::vector<ImpactRecord> impact_records;  // this step's
  std::vector<std::vector<PartShape>> part_shapes;  // per body
  StepProfile profile;

  btCollisionShape* keep(std::unique_ptr<btCollisionShape> shape);
  btCollisionShape* shape_from(const std::vector<ScenePart>& parts);
  int add_body(const std::string& name, BodyRole role, double mass, const Inertia& inertia,
               btCollisionShape* shape, const Vec3& position, int group, int mask);
  int add_track_box(const std::string& name, const std::string& category, const Vec3& half_extents,
                    const Vec3& centre, int group, ObjectKind kind = ObjectKind::none, int index = 0,
                    const Eigen::Quaterniond& rotation = Eigen::Quaterniond::Identity());
  std::pair<int, int> add_track_run(const std::string& name, const std::string& category, double x0,
                                    double x1, const Eigen::Vector2d& half_yz,
                                    const Eigen::Vector2d& centre_yz, int group, ObjectKind kind,
                                    int index, double segment);
  void add_rail_head(const std::string& name, double side, int group, int index);
  void build_device();
  void build_containment();
  void update_hand_over();
  // Whether a wheel off its rail could be handed back to the element now:
  // its geometry holds (the wheelset near upright) and its tape circle is
  // over its rail head. Only then does the element look at it.
  bool could_hand_back(const BodyState& s, const Vec3& axle, int side) const;
  void process_contacts();         // impact_law crushing (world_impact.cpp)
  void process_solver_contacts();  // impact_law bullet
  void begin_wall_step();          // before either: the load cells' forces of this step start at 0
  void end_wall_step(double t);    // after either
  // Track objects (track_window.cpp).
  // `stations`: its extent along the track; absent, its world x extent
  // (the same on a straight track). `top`: on a curved track, its highest
  // point above the rail-top plane in the track frame there (for
  // reach; absent: it may reach any height).
  void add_track_object(std::unique_ptr<TrackObject> obj, int grp,
                        std::optional<std::array<double, 2>> stations = std::nullopt,
                        std::optional<double> top = std::nullopt);
  // Track coordinates (station, offset, height) to the world's, and the
  // track frame's rotation at a station (identity on a straight track).
  Vec3 to_world(const Vec3& track) const;
  // Pieces of long track objects: 5 m, or chords within 0.5 mm of a curve.
  double segment_length() const;
  Eigen::Quaterniond track_rotation(double station) const;
  // world_alignment.cpp: the vehicle set on the alignment (after
  // build_vehicle), and the track frame at the station of world point p
  // (`station`: the hint in, the station out).
  void place_on_alignment();
  alignment::Frame track_frame_at(const Vec3& p, double& station) const;
  // The station of world point p (its x on a straight track), searched from
  // `hint`, a station near it.
  double station_of(const Vec3& p, double hint) const;
  // Wheelset k's state in the track frame at its station (the world's on a
  // straight track).
  BodyState wheelset_in_track(size_t k) const;
  void index_track_objects();  // after the track is built
  void update_track_window();  // every kTrackWindowEvery steps
  void break_sleeper(int index, double force);
  void note_sleeper_strike(double t, int wheel_key, int si, const std::string& who,
                           std::vector<std::pair<int, int>>& strikes_now);
  void note_wall_contact(double t, Wall& w, int cell, const std::string& who, double fy, double fx, bool head_on,
                         double x);
  // Impacts (world_impact.cpp).
  static bool impact_pair(const btCollisionObject* a, const btCollisionObject* b);
  // A wheelset on its rails and an object wholly below its wheels' reach
  // cannot touch (world_step.cpp; SeamlessDispatcher::reach).
  SeamlessDispatcher::Reach reach(const btCollisionObject* a, const btCollisionObject* b) const;
  ImpactTarget& add_impact_target(btCollisionObject& obj, const MaterialSpec& material, ObjectKind kind, int index,
                                  const std::string& name);
  void describe_contact_parts(int body, const std::vector<ScenePart>& parts);
  void apply_impacts();
  void move_segments();
  double impact_energy() const;  // stored by the impact law: contacts, segments, joints
  int rigid_index(const btCollisionObject* o) const;
  std::string part_name(const ImpactRecord& r, int* wheel_key) const;
  void set_wheelset_mask(int k);
  // The collision groups of the track wheelset k may meet now: the rails of
  // its wheels off them too.
  int wheelset_track_mask(int k) const;
  // simulation.track_pairs: station: every station body's pairs with the
  // held track, from the narrow phase (world_track_pairs.cpp).
  void process_track_pairs(const btDispatcherInfo& info);
  // Whether wheelset k's collision shape overlaps its rail on `side` (0
  // left) by more than a resting contact, as Bullet sees it.
  // Deepest penetration of wheelset k's collision shape into its rail on
  // `side` [m] (0: none), by Bullet's contact test.
  double rail_overlap(int k, int side) const;
  // After the narrow phase: the contacts of a wheel handed over inside its
  // rail count only their penetration beyond that overlap.
  void absorb_handover_overlaps();
  // Deflection of seat i in the frame's coordinates, and its rate.
  std::pair<Vec3, Vec3> seat_deflection(const Seat& seat) const;
  // The same, with the frame's rotation and the seat's and the axle box's
  // offsets (frame_local and the axle's y, in world axes) already known.
  std::pair<Vec3, Vec3> seat_deflection(const Seat& seat, const Mat3& rf, const Vec3& seat_offset,
                                        const Vec3& box_offset) const;
  // Registers a dynamic body in the scene with its parts.
  void describe_body(int body, const std::string& category, const std::string& mesh,
                     std::vector<ScenePart> parts, std::array<float, 3> colour);
  void build_track();
  void build_vehicle();
  void read_states(bool first);
  void apply_wheel_rail();
  void apply_suspension();
  void apply_external_forces();
  void apply_guide();
  // Detailed frame model (world_detailed.cpp): the side frames and the
  // bolster's spring nests of the bogie at x = bx; returns the bolster.
  int build_detailed_frame(const BogieLayout& bogie, std::vector<int>& seat_bodies);
  void apply_nests();
  // Secondary suspension (world_secondary.cpp): the mount of car body
  // `body` on bogie `bogie` (built as `frame`), carrying `load` [N].
  void build_secondary(int body, const BodySpec& spec, const Vec3& body_cg, const BogieLayout& bogie,
                       int frame, double load);
  void apply_secondaries();
  double secondary_energy() const;
  void apply_couplers();
  double coupler_energy() const;
  double nest_energy() const;
  void check_state() const;
};

}  // namespace derail
