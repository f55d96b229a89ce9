// The validated, immutable description of one run, in SI units.
//
// A Scenario is produced only by load_scenario() (scenario_load.cpp), which
// parses the YAML file, converts every quantity to SI, fills documented
// defaults and validates ranges. Nothing here knows about Bullet.
//
// Coordinates: x along the track (direction of travel), y lateral (left
// positive), z up; z = 0 is the top of the rails, x = 0 the start of the track.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace derail {

// Principal moments of inertia about a body's centre of gravity [kg*m^2],
// body axes aligned with the world axes in the initial state.
struct Inertia {
  double ixx = 0;  // roll
  double iyy = 0;  // pitch
  double izz = 0;  // yaw
};

struct SimulationSpec {
  double duration = 0;             // [s] simulated time
  double time_step = 0.5e-3;       // [s] fixed step
  double gravity = 9.80665;        // [m/s^2]
  int solver_iterations = 20;      // Bullet sequential-impulse iterations
  // How the vehicle's steel parts meet the track's concrete and fastenings
  // once derailed: "bullet", Bullet's solver against rigid walls through a
  // compliant contact (materials.*.stiffness); "crushing", the impact law of
  // docs/model.md "Impacts" (concrete that crushes, DCP segments on
  // anchorages, sleepers breaking out by force), the default (issue 14).
  std::string impact_law = "crushing";
  // How Bullet's narrow phase finds the contacts of the wheelsets'
  // cylinders on boxes (sleepers, walls, clamps, the device): "gjk", its
  // GJK and EPA for every pair; "closed_form", a contact on a box's face,
  // of a cylinder's side or (cores apart) rim on a box's edge, in closed
  // form where that is provably the exact distance or depth, GJK for the
  // rest (docs/model.md "The narrow phase").
  std::string narrow_phase = "gjk";
  // How the pairs of the wheelsets (and the vehicle's other compound
  // bodies) with the held track (slab, sleepers, clamps, rails, DCP walls,
  // the device) are found: "broadphase", Bullet's broadphase and pair
  // cache, as every other pair; "station", from the body's place along the
  // track, without them (core/src/track_pairs.hpp, docs/model.md "The
  // wheelsets' track pairs"). The same contacts, not the same bytes.
  std::string track_pairs = "broadphase";
};

struct OutputSpec {
  double timeseries_rate = 1000;   // [Hz] rows per simulated second in timeseries.csv
};

// A wheel or rail profile point list (SIMPACK .prw/.prr), path resolved
// relative to the scenario file.
struct ProfileSpec {
  std::string path;                // absolute path after loading
};

struct RailSpec {
  ProfileSpec profile;             // 60E1 head contour (inclined 1:40 as laid)
  double height = 0.172;           // [m] rail height (60E1)
  double foot_width = 0.150;       // [m]
  double head_width = 0.072;       // [m]
  double web_thickness = 0.0165;   // [m]
  double pad_thickness = 0.010;    // [m] rail pad between rail foot and sleeper
};

struct SlabSpec {
  double width = 2.8;              // [m]
  double thickness = 0.30;         // [m]
};

struct SleeperSpec {
  double spacing = 0.650;          // [m] centre to centre (Rheda 2000)
  double length = 2.60;            // [m] across the track
  double width = 0.28;             // [m] along the track
  double height = 0.22;            // [m]
  double first_position = 0.325;   // [m] x of the first sleeper centre
  // Each sleeper is held to the slab (cast into it, Rheda 2000) until the
  // horizontal force on it from the vehicle's parts exceeds break_force;
  // then it becomes a loose rigid body of this mass.
  bool breakable = true;
  // impact_law bullet: the horizontal impulse of one strike that breaks it.
  double break_impulse = 1500;     // [N*s] assumption: order of a derailed wheelset's momentum change at a strike
  // impact_law crushing: [N] EN 1992-1-1 6.2.5 interface shear,
  // c f_ctk,0.05 over the sleeper's base: 0.40 (rough interface) x 2.0 MPa
  // (C30/37 slab) x 2.60 m x 0.28 m.
  double break_force = 580e3;
  double mass = 250;               // [kg] loose sleeper (Rheda 2000 bi-block pair with girders)
};

// Tension clamps / screw spikes: solid obstacles beside each rail, on both
// sides of the rail foot, on every sleeper.
struct FastenerSpec {
  bool enabled = true;                // false: no clamps (the study's simulation without them)
  double distance_from_rail = 0.155;  // [m] rail centre line to clamp centre (study 4.1)
  double length = 0.12;               // [m] along the track
  double width = 0.06;                // [m] across the track
  double height = 0.08;               // [m] above the sleeper top
};

struct SideBarrierSpec {
  double offset = 2.0;             // [m] track centre line to barrier inner face
  double height = 0.5;             // [m] above the rail top
  double thickness = 0.3;          // [m]
};

// A material of the track or the vehicle.
// - youngs_modulus, poisson_ratio, strength, confinement: the crushing
//   contact law (docs/model.md "Impacts") of the vehicle's steel parts on
//   concrete and fastenings: the contact pressure stays at or below
//   confinement x strength on a face, strength at an edge.
// - stiffness, damping: Bullet's compliant contact, for the contacts Bullet
//   still solves (steel on steel: rails, derailment device; concrete on
//   concrete: broken sleepers on the slab).
// - friction: Coulomb friction with steel.
struct MaterialSpec {
  double stiffness = 0;            // [N/m] contact stiffness (Bullet-solved contacts)
  double damping = 0;              // [N*s/m]
  double friction = 0;             // Coulomb friction with steel
  double youngs_modulus = 0;       // [Pa]
  double poisson_ratio = 0;
  double strength = 0;             // [Pa] concrete: f_ck; steel: yield strength
  double confinement = 1;          // limit pressure on a face / strength
  double density = 0;              // [kg/m^3]
  double restitution = 1;          // impact law: of an elastic impact (the elastic branch's damping)
};

// Defaults (docs/model.md "Impacts" gives the sources):
// concrete C50/60 and C30/37, EN 1992-1-1 Table 3.1 (f_ck, E_cm), nu = 0.2
// (3.1.3(4)), confinement 3.0 (6.7, the bound of a partially loaded area),
// 2500 kg/m^3 reinforced (EN 1991-1-1 Table A.1); steel 210 GPa, nu 0.3,
// yield 500 MPa (the low end for rail and wheel steels), confinement 3.0
// (Tabor: indentation hardness of a metal ~ 3 x yield). Restitution 0.8 of
// an elastic impact, as in the train-into-wall model of DZSF Report 53
// (sflabbe/railway-impact-simulator; assumption for both materials).
// Friction of steel on concrete 0.4: one grid step inside the upper bound
// that the study's wagon test sets (docs/validation/friction-identification.md,
// scripts/identify-friction.py).
struct MaterialsSpec {
  // Sleepers and DCP blocks: C50/60.
  MaterialSpec concrete{5e8, 4e5, 0.4, 37e9, 0.2, 50e6, 3.0, 2500, 0.8};
  // Slab and side barriers: C30/37.
  MaterialSpec slab_concrete{5e8, 4e5, 0.4, 33e9, 0.2, 30e6, 3.0, 2500, 0.8};
  // Vehicle parts, rails, fasteners, derailment device.
  MaterialSpec steel{2e9, 5e5, 0.3, 210e9, 0.3, 500e6, 3.0, 7850, 0.8};
};

// The derailment device of the study's field tests (DESIGN.md): a ramp on
// the gauge side of one rail lifts that wheel's flange onto a plateau above
// the rail head, while a guide block yawed outside the other rail pushes
// the wheelset sideways: the other wheel drops inside the gauge and the
// lifted flange crosses its rail head.
struct DerailmentDeviceSpec {
  double position = 0;             // [m] x where the ramp starts
  std::string side = "left";       // rail whose wheel is lifted: left or right
  double height = 0.040;           // [m] plateau above the rail top
  double ramp_length = 0.8;        // [m]
  double plateau_length = 1.5;     // [m]
  double width = 0.10;             // [m] of ramp and plateau, inwards from the gauge face
  double guide_angle = 0.122173;   // [rad] yaw of the guide block (7 deg)
  double guide_length = 1.6;       // [m] (its face starts 30 mm outside the wheel)
  double guide_height = 0.10;      // [m] above the rail top
  double guide_offset = 0.0;       // [m] x of the guide start after the plateau start
  double guide_friction = 0.1;     // guide face on the wheel rim (assumption: greased)
  double guide_stiffness = 2e8;    // [N/m] guide face on the rim (assumption: padded face)
  double guide_damping = 6.6e5;    // [N*s/m] damping ratio ~0.7 on a wheelset (assumption)
  // [N] the most the guide face pushes: its anchorage yields beyond this, so
  // a wheelset that something else holds (a DCP wall) is not forced through
  // an unyielding face. Absent: no limit.
  std::optional<double> guide_max_force;
};

// A derailment containment provision: a concrete wall along the track.
//   Type 1: between the rails, guides the wheels; one wall centred at
//           `offset` (y of its centre line), `width` wide.
//   Type 2: outside the rails, guides the wheels;
//   Type 3: outside the rails, guides the axles (higher, further out);
//           for 2 and 3, `offset` is the distance from the track centre line
//           to the wall's guiding (inner) face, `width` its thickness, and
//           `side` left, right or both.
// A flared end sets the guiding face(s) back by `offset` at the wall's end,
// returning to the face's line over `length` (a straight taper): a wheel
// already displaced when it reaches the wall is led onto the face instead of
// striking the wall's end head-on.
struct FlareSpec {
  double length = 3.0;             // [m] along the track
  double offset = 0.1;             // [m] set-back of the guiding face at the end
};

// What holds each load-cell segment of a DCP wall to the slab: its anchors,
// as a lateral spring-damper that yields. Per segment. Defaults: the
// quasi-static tests of shared/reference/dcp-structures.md (docs/model.md).
struct AnchorageSpec {
  double stiffness = 23.2e6;       // [N/m] 207 kN at 8.93 mm (Buildings 2024, 14(1), 171)
  double damping = 26e3;           // [N*s/m] assumption: ~5 % of critical for a 5 m type 1 segment
  double strength = 259e3;         // [N] 1.25 x 207 kN (capacity 125-168 % of design, Buildings 2024, 14(10), 3252)
  double residual = 50e3;          // [N] assumption: friction and dowel action after the anchors fail
  double softening = 0.020;        // [m] assumption: plastic travel from strength to residual
};

struct ContainmentSpec {
  int type = 1;
  std::string side = "both";
  double start = 0;                // [m] x
  double end = 0;                  // [m] x
  double offset = 0;               // [m]
  double height = 0.10;            // [m] top above the rail top
  double width = 0.8;              // [m]
  double load_cell_length = 5.0;   // [m] the wall is instrumented in segments this long
  std::optional<double> stiffness; // [N/m] impact_law bullet: contact stiffness; default materials.concrete
  AnchorageSpec anchorage;         // impact_law crushing
  // [N/m] impact_law crushing: shear stiffness between neighbouring load
  // cells (the wall is one beam); absent: 12 E I / L^3 of the wall's section
  // (E of materials.concrete, I = height x width^3 / 12, L the cells' pitch).
  std::optional<double> joint_stiffness;
  std::optional<FlareSpec> entry_flare;  // at `start`; absent: a blunt end
  std::optional<FlareSpec> exit_flare;   // at `end`

  // How far the guiding face lies back from its line at x (the flares; 0 on
  // the straight part).
  double face_setback(double x) const {
    if (entry_flare && x < start + entry_flare->length)
      return entry_flare->offset * (1 - std::max(0.0, x - start) / entry_flare->length);
    if (exit_flare && x > end - exit_flare->length)
      return exit_flare->offset * (1 - std::max(0.0, end - x) / exit_flare->length);
    return 0;
  }
};

// One segment of the track's alignment (docs/alignment.md): a straight, a
// transition (clothoid, ramping curvature and cant between its
// neighbours) or a circular curve.
struct AlignmentSegmentSpec {
  std::string type;                // straight, transition or curve
  double length = 0;               // [m]
  double radius = 0;               // [m] curve only
  std::string direction = "left";  // curve only: left or right
  double cant = 0;                 // [m] curve only: the outer rail's superelevation
};

struct TrackSpec {
  double length = 100;             // [m] with an alignment: its length
  // Absent or empty: straight along x. Present: the segments end to end.
  std::vector<AlignmentSegmentSpec> alignment;
  double gauge = 1.435;            // [m] between gauge points, 14 mm below the rail top
  double friction = 0.3;           // wheel-rail friction coefficient (study section 2)
  RailSpec rail;
  SlabSpec slab;
  SleeperSpec sleepers;
  FastenerSpec fasteners;
  SideBarrierSpec side_barriers;
};

// Wheel-rail contact element parameters (on-rail contact).
struct ContactSpec {
  double youngs_modulus = 210e9;   // [Pa] steel
  double poisson_ratio = 0.28;
  double damping = 15;             // [s/m] Hunt-Crossley coefficient alpha (stands in for pad/track damping)
  double rail_crown_radius = 0.30; // [m] used for the Hertz contact stiffness and patch size
  // scan: the profiles scanned every step (the reference); table: the
  // patches' geometry interpolated from tables over each wheel's shift,
  // roll and overlap (built once per profile pair; docs/model.md).
  std::string method = "scan";
};

struct WheelsetSpec {
  double mass = 0;                 // [kg] wheelset with axle boxes
  Inertia inertia;                 // [kg*m^2]; iyy is about the axle
  double wheel_radius = 0.43;      // [m] nominal rolling radius at the tape circle
  double back_to_back = 1.360;     // [m] distance between the flange backs
  double axle_box_spacing = 2.0;   // [m] lateral distance between the axle box seats
  ProfileSpec profile;             // wheel profile (S1002)
};

// One coil of a primary spring nest. Coils with different free lengths
// engage one after the other (the study's progressive spring).
struct CoilSpec {
  double stiffness = 0;                  // [N/m]
  std::optional<double> free_length;     // [m] needed when the nest has more than one coil
  std::optional<double> solid_height;    // [m] coil goes solid here (stop)
};

// Primary suspension per axle box seat.
struct PrimarySuspensionSpec {
  std::vector<CoilSpec> coils;           // at least one
  double solid_stiffness = 200e6;        // [N/m] stop once any coil is solid
  double vertical_damping = 10e3;        // [N*s/m]
  double longitudinal_stiffness = 5e6;   // [N/m] axle box guidance
  double lateral_stiffness = 2e6;        // [N/m]
  double longitudinal_damping = 2e3;     // [N*s/m]
  double lateral_damping = 2e3;          // [N*s/m]
  // Pedestal stops: how far the axle box may move in its guide, relative to
  // its seat at rest, before the frame catches it (solid_stiffness beyond).
  // A derailed wheelset stays in its bogie instead of leaving it.
  double lift_stop = 0.040;              // [m] downwards out of the seat
  double longitudinal_stop = 0.010;      // [m] either way
  double lateral_stop = 0.025;           // [m] either way
};

struct FrameSpec {
  double mass = 0;                 // [kg]
  Inertia inertia;
  double cg_height = 0.55;         // [m] above the rail top, standing at rest
  double length = 3.0;             // [m] envelope, for collision and drawing
  double width = 2.2;              // [m]
  double height = 0.5;             // [m]
};

// The detailed frame model of a three-piece bogie (docs/model.md, "Detailed
// frame model"): the frame of FrameSpec split into a bolster and two side
// frames; each side frame rests on its two axle boxes through the primary
// seats, the bolster on the side frames' spring plates through one spring
// nest each (the secondary suspension, with friction-wedge damping). The
// study gives none of these values: all are assumptions.
struct DetailedFrameSpec {
  double side_frame_mass = 450;          // [kg] each; the bolster gets the rest of frame.mass
  double side_frame_length = 2.4;        // [m] of the box its own inertia is computed from
  double side_frame_height = 0.35;       // [m] (its width: the H outline's side frame, 0.25 m)
  // Spring nest (per side frame), in the side frame's axes.
  double vertical_stiffness = 3e6;       // [N/m] compression only
  double lateral_stiffness = 1.5e6;      // [N/m] coil shear
  double longitudinal_stiffness = 20e6;  // [N/m] bolster held in the side frame window by the wedges
  double vertical_damping = 20e3;        // [N*s/m] friction wedges, equivalent viscous
  double lateral_damping = 10e3;         // [N*s/m]
  double longitudinal_damping = 10e3;    // [N*s/m]
  double tilt_stiffness = 50e3;          // [N*m/rad] roll and pitch, from the nest's footprint
  double warp_stiffness = 1e6;           // [N*m/rad] yaw of bolster against side frame
  double tilt_damping = 500;             // [N*m*s/rad]
  double warp_damping = 5e3;             // [N*m*s/rad]
  double lateral_stop = 0.020;           // [m] gib clearance either way
  double lift_stop = 0.040;              // [m] bolster lift off the nest before the wedges hold it
  double stop_stiffness = 200e6;         // [N/m] gibs and lift stop
  // The side frame window's columns limit the bolster's tilt and warp
  // against the side frame: free within these angles, then stiff.
  double tilt_stop = 0.03490658503988659;  // [rad] 2 deg, roll and pitch
  double warp_stop = 0.03490658503988659;  // [rad] 2 deg, yaw
  double rotation_stop_stiffness = 5e6;  // [N*m/rad] beyond tilt_stop / warp_stop
};

struct BogieSpec {
  std::string kind;                // "welded" or "three-piece" (informational)
  double wheelbase = 0;            // [m]
  // "simplified": one rigid body per frame (the study's simplified frame
  // model); "detailed": bolster and two side frames (three-piece only).
  std::string frame_model = "simplified";
  FrameSpec frame;
  PrimarySuspensionSpec primary;
  DetailedFrameSpec detailed;      // used with frame_model "detailed"
  bool is_detailed() const { return frame_model == "detailed"; }
};

// Car body to bogie: centre pivot (ball joint) plus two side bearers.
struct BodyBogieLinkSpec {
  double pivot_height = 0.75;            // [m] above the rail top
  double side_bearer_spacing = 1.7;      // [m] lateral distance between the bearers
  double side_bearer_stiffness = 5e6;    // [N/m] vertical, compression only
  double side_bearer_damping = 20e3;     // [N*s/m]
  double side_bearer_gap = 0.0;          // [m] clearance at rest (0 = constant contact)
  double pivot_yaw_damping = 0.0;        // [N*m*s/rad] centre bowl friction stand-in
};

// Secondary suspension of a car body on each of its bogies (docs/model.md,
// "Secondary suspension"). Present, it replaces the centre pivot and side
// bearers: the body floats on two air springs per bogie, held by a traction
// rod, with lateral and yaw dampers and an anti-roll bar. Every element acts
// between a body point and the frame point that coincides with it at rest,
// in the frame's axes. Defaults are assumptions of the order of a
// high-speed trailer's (docs/model.md gives the sources).
struct AirSpringSpec {
  double spacing = 2.0;                  // [m] lateral, between the bogie's two springs
  double height = 0.9;                   // [m] above the rail top: where body and bogie meet
  double vertical_stiffness = 0.4e6;     // [N/m] each
  double lateral_stiffness = 0.15e6;     // [N/m] each (bellows shear)
  double longitudinal_stiffness = 0.15e6;// [N/m] each
  double vertical_damping = 20e3;        // [N*s/m] each (orifice, equivalent viscous)
  double lateral_damping = 0;            // [N*s/m] each
  double longitudinal_damping = 0;       // [N*s/m] each
  double vertical_travel = 0.06;         // [m] compression beyond the static one before the emergency spring
  double lateral_clearance = 0.04;       // [m] body-bogie lateral free play before the bump stop
  double stop_stiffness = 5e6;           // [N/m] bump stops and emergency spring
};

// A hydraulic damper with its end bushes: the damper in series with a
// spring; above the blow-off force the valve opens and the damping drops.
struct DamperSpec {
  double damping = 0;                    // [N*s/m] below blow-off
  double series_stiffness = 0;           // [N/m] end bushes; 0: rigid
  double blow_off_force = 0;             // [N]; 0: none
  double blow_off_damping = 0;           // [N*s/m] above blow-off
  double spacing = 0;                    // [m] yaw dampers: lateral, between the two
  double height = 0.9;                   // [m] above the rail top
};

struct SecondarySuspensionSpec {
  AirSpringSpec air_springs;
  double traction_stiffness = 5e6;       // [N/m] traction rod, longitudinal, at the bogie centre
  double anti_roll_stiffness = 0;        // [N*m/rad] body-bogie roll; 0: no bar
  std::optional<DamperSpec> lateral_damper;  // one per bogie, at its centre
  std::optional<DamperSpec> yaw_dampers;     // two per bogie, longitudinal, at +-spacing/2
};

struct BodySpec {
  double mass = 0;                 // [kg]
  Inertia inertia;
  double cg_height = 1.2;          // [m] above the rail top
  double bogie_centres = 8.0;      // [m] distance between the bogie pivots
  double length = 12.0;            // [m] envelope
  double width = 2.8;              // [m]
  double height = 0.6;             // [m]
  BodyBogieLinkSpec link;          // without a secondary suspension
  std::optional<SecondarySuspensionSpec> secondary;
};

struct VehicleSpec {
  std::string name;                // e.g. "study wagon"
  double speed = 0;                // [m/s] initial forward speed
  double start_position = 10;      // [m] x of the vehicle centre at t = 0
  std::optional<BodySpec> body;    // absent: a single bogie runs alone
  BogieSpec bogie;                 // used for every bogie of the vehicle
  WheelsetSpec wheelset;
  // Initial lateral offset and lateral velocity of every wheelset relative
  // to the track centre line (tests and what-if studies).
  double initial_lateral_offset = 0;    // [m]
  double initial_lateral_velocity = 0;  // [m/s]
  // A uniform deceleration of every vehicle body, -m a along the track, as
  // a climb would give: the speed ramp of a stability ramp-down
  // (docs/stability.md). 0: none.
  double deceleration = 0;              // [m/s^2]
  double deceleration_start = 0;        // [s] it acts from then on (a ramp-down first holds its speed)
};

// The coupling between two cars that are not articulated: a coupler bar
// pinned at each body end (it pushes and pulls only along itself), its
// draft gear and buffers as one force element: free within the slack, then
// `stiffness` and `damping` (docs/model.md, "Trains"). Defaults are
// assumptions of the order of a freight car's draft gear.
// Side buffers (UIC): two compression-only springs at each coupled body end,
// side by side; they take the buffing load instead of the bar and resist
// the cars' folding against each other.
struct BufferSpec {
  double spacing = 1.75;           // [m] between the buffer centres (UIC 527)
  double stiffness = 10e6;         // [N/m] each (assumption: ~1 MN over a 105 mm stroke)
  double damping = 150e3;          // [N*s/m] each (assumption)
};

struct CouplerSpec {
  double gap = 1.0;                // [m] body end to body end at rest, slack centred
  double height = 0.88;            // [m] of the bar above the rail top (AAR/UIC coupler height ~0.88-1.06 m)
  double slack = 0.025;            // [m] total free play
  double stiffness = 20e6;         // [N/m] draft gear beyond the slack (and buffing, without buffers)
  double damping = 300e3;          // [N*s/m] draft gear friction, equivalent viscous (damping ratio ~0.2)
  // The bar swings freely up to max_angle from either car's axis (in plan
  // view); beyond it the shank bears on the striker, laterally with
  // swing_stop_stiffness, so two cars cannot fold further.
  double max_angle = 0.22689280275926285;  // [rad] 13 deg (assumption: of the order of an AAR coupler's angling)
  double swing_stop_stiffness = 20e6;      // [N/m] (assumption)
  // Absent: a centre-buffer coupler (AAR, Scharfenberg), the bar pushes too.
  // Present: the bar only pulls and the buffers push, engaging where the
  // bar's slack would be taken up in compression.
  std::optional<BufferSpec> buffers;
};

// One entry of train.cars: `count` identical cars, front to back.
struct CarSpec {
  std::string name;                // "power car", "trailer": informational
  int count = 1;
  std::optional<BodySpec> body;    // absent: vehicle.body
  std::optional<BogieSpec> bogie;  // absent: vehicle.bogie
  // true: the car's front end rests on the previous car's rear bogie (a
  // Jacobs bogie shared by both bodies, no coupler between them).
  bool articulated = false;
};

// A train: vehicle.body, vehicle.bogie and vehicle.wheelset are the default
// car; vehicle.speed, start_position and the initial offsets apply to all
// (start_position is the centre of the first car).
struct TrainSpec {
  std::vector<CarSpec> cars;       // front to back, at least one
  CouplerSpec coupler;
};

// A point, or an offset from a body's centre of gravity, in track axes [m].
struct PointSpec {
  double x = 0;
  double y = 0;
  double z = 0;
};

// A "high-speed camera" (docs/rendering.md): fixed, or following a body.
// Frame k is taken at simulated time start + k / frame_rate, for every k
// with that time <= end (or the end of the simulation).
struct CameraSpec {
  std::string name;                // frames go to OUT/frames/<name>/: letters, digits, '_', '-'
  std::string follow;              // "": fixed; else a body ("body", "bogie_1", "wheelset_2"),
                                   // and position, look_at are offsets from its centre of gravity
  // "world"; or "track": position and look_at are x the station, y the
  // offset (> 0 left) and z the height above the rail top, in the track
  // frame there, and the loader resolves them to world points.
  std::string coordinates = "world";
  PointSpec position;              // [m] the eye
  PointSpec look_at;               // [m] the point at the image centre (z is up in the image)
  double field_of_view = 0.6981317007977318;  // [rad] vertical (40 deg)
  int width = 1280;                // [px]
  int height = 720;                // [px]
  double frame_rate = 500;         // [Hz] frames per simulated second
  double start = 0;                // [s] time of frame 0
  std::optional<double> end;       // [s] last frame at or before; absent: the simulation's end

  double frame_time(long k) const { return start + double(k) / frame_rate; }
  // Frames taken in a run of `duration` seconds.
  long frame_count(double duration) const {
    const double last = end && *end < duration ? *end : duration;
    if (!(last >= start)) return 0;
    const double intervals = (last - start) * frame_rate + 1e-6;  // rounding-proof
    if (!(intervals >= 0)) return 1;
    if (!(intervals < 1e18)) return 1'000'000'000'000'000'000;    // never overflows
    return static_cast<long>(intervals) + 1;
  }
};

// A point on a body, from its centre of gravity in the body's own axes [m]
// (each coordinate defaults to 0).
struct BodyPointSpec {
  double x = 0;
  double y = 0;
  double z = 0;
};

// A virtual instrument (docs/outputs.md, instruments.csv):
//   accelerometer: kinematic acceleration of the point in track axes, gravity
//                  excluded, a_cg + alpha x r + omega x (omega x r);
//   tracker:       the point's position in track axes.
struct InstrumentSpec {
  std::string name;                // letters, digits, '_', '-'; unique
  std::string type;                // "accelerometer" or "tracker"
  std::string body;                // "body", "bogie_1", "wheelset_2" (World::bodies() names)
  BodyPointSpec point;             // [m] in the body's axes from its centre of gravity
};

// A low-pass filter applied to every accelerometer channel after the run
// (docs/filters.md): a Butterworth (cutoff = -3 dB point of one pass) or an
// SAE J211-1 CFC channel. Exactly one of butterworth / cfc is given.
struct FilterSpec {
  std::string name;                // "" -> "butterworth-40Hz", "cfc-180" (filled by the loader)
  std::optional<double> butterworth;  // [Hz] cutoff
  std::optional<double> cfc;       // channel frequency class (60, 180, ...)
  int order = 4;                   // Butterworth poles per pass (assumption: the study gives none);
                                   // a CFC filter is 2 by definition
  bool zero_phase = true;          // forward-backward (filtfilt); false: one causal pass
};

// The study's "Butterworth low-pass at 40 Hz and 180 Hz" (s. 4.2); order 4
// and zero phase are assumptions (the study states neither).
inline std::vector<FilterSpec> default_filters() {
  return {FilterSpec{"butterworth-40Hz", 40.0, std::nullopt, 4, true},
          FilterSpec{"butterworth-180Hz", 180.0, std::nullopt, 4, true}};
}

// Regression limits on a run's results, checked by `derail check`
// (docs/expect.md). Each limit has a `min`, a `max` or both.
struct Bounds {
  std::optional<double> min;
  std::optional<double> max;
};

// A limit on the largest |y| of one point (summary.json lateral_deviation):
// "wheelset_1" ... "wheelset_4", "body.front", "body.centre", "body.rear".
struct LateralDeviationLimit {
  std::string point;
  std::optional<double> min;       // [m]
  std::optional<double> max;       // [m]
};

// A limit on the peak |a| of one accelerometer's channel through one of the
// scenario's filters (summary.json / metrics.csv peak_acceleration).
struct AccelerationLimit {
  std::string sensor;              // an accelerometer's name
  std::string filter;              // a filter's name, e.g. "butterworth-40Hz"
  std::string axis;                // "x", "y" or "z"
  std::optional<double> min;       // [m/s^2]
  std::optional<double> max;       // [m/s^2]
};

struct ExpectSpec {
  std::vector<LateralDeviationLimit> max_lateral_deviation;
  std::vector<AccelerationLimit> peak_acceleration;
  std::optional<Bounds> dcp_peak_force;  // [N] the largest load cell peak (1 ms mean)
  std::optional<bool> contained;         // summary.json containment.contained
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_path;         // the YAML file it was loaded from
                                   // (absolute for load_scenario(); the display
                                   // name for load_scenario_text())
  SimulationSpec simulation;
  OutputSpec output;
  TrackSpec track;
  ContactSpec contact;
  VehicleSpec vehicle;
  std::optional<TrainSpec> train;  // absent: the vehicle runs alone
  MaterialsSpec materials;
  std::optional<DerailmentDeviceSpec> derailment_device;
  std::vector<ContainmentSpec> containment;
  std::vector<CameraSpec> cameras;  // rendered by `derail run` (docs/rendering.md)
  std::vector<InstrumentSpec> instruments;  // instruments.csv, metrics.csv (docs/outputs.md)
  std::optional<double> instrument_rate;    // [Hz]; absent: every step (1/time_step)
  std::vector<FilterSpec> filters = default_filters();  // applied to accelerometers

  // Steps between instrument samples (instrument_rate rounded to whole steps).
  long instrument_every() const {
    if (!instrument_rate || !(*instrument_rate > 0)) return 1;
    const double steps = 1.0 / (*instrument_rate * simulation.time_step);
    if (!(steps < 1e12)) return 1'000'000'000'000;
    return std::max(1L, std::lround(steps));
  }
  // The instruments' actual sample rate [Hz]: 1 / (instrument_every() * time_step).
  double instrument_sample_rate() const { return 1.0 / (double(instrument_every()) * simulation.time_step); }
  std::optional<ExpectSpec> expect;  // checked by `derail check`
};

}  // namespace derail
