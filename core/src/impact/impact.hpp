// Impact laws (issue 14): what a derailed vehicle's steel parts feel when
// they strike the track's concrete (sleepers, slab, side barriers, DCP
// walls) or its fastenings, and what holds a DCP segment in place. Plain
// functions and small state structs, no Bullet: the world finds the
// contacts with Bullet's narrow phase and applies these forces itself
// (core/src/world_impact.cpp), so that an impact's peak is set by the
// materials and the structure, not by the solver and the time step.
//
// Owns:
//  - the crushing contact law (crushing.cpp): elastic stiffness from the
//    moduli and the contact's width, a pressure limit (the weaker
//    material's strength, confined on a face) over a contact area that
//    grows with the indentation (an edge, or a curved steel face) or is
//    the faces' overlap (a flat face pressed flat onto a face),
//    permanent indentation, elastic unloading, the elastic branch damped
//    to a coefficient of restitution;
//  - the anchorage law of a DCP segment (anchorage.cpp): elastic up to its
//    strength, then softening to a residual, unloading elastically.
// docs/model.md ("Impacts") gives the equations and the defaults' sources.
#pragma once

namespace derail::impact {

// Effective modulus of two elastic bodies in contact, E* [Pa]:
// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
double effective_modulus(double e1, double nu1, double e2, double nu2);

// What the struck surface and the striking part look like at the contact.
struct ContactShape {
  enum class Kind {
    edge,         // an edge (of the concrete, or of a steel box part) crushed flat: A = 2 b d
    curved_face,  // a curved steel face (a wheel's rim) pressed into a face: A = 2 b sqrt(2 R d)
    flat,         // a flat steel face pressed flat onto a face: their overlap A bears it
  };
  Kind kind = Kind::edge;
  double width = 0;   // [m] b, the contact's length across the motion (the steel part's width)
  double radius = 0;  // [m] R, the curved face's radius (curved_face only)
  double area = 0;    // [m^2] the faces' overlap (flat only; 0: unbounded)
};

// Contact area at indentation depth d [m^2].
double contact_area(const ContactShape& shape, double depth);

// Elastic normal stiffness of a line contact of width b: k = (pi/4) E* b
// [N/m] (the elastic half-space under a rigid line load, to the order that
// matters: the crushing limit takes over within hundredths of a millimetre).
double elastic_stiffness(double effective_modulus, double width);

// The state of one contact between a steel part and a struck object.
struct CrushingState {
  double permanent = 0;   // [m] permanent indentation (crushed depth) under the part
  double dissipated = 0;  // [J] work done in crushing so far
};

// Normal force [N] at total depth `depth` (> 0: into the surface) for a
// contact of `shape`, elastic stiffness `stiffness` and pressure limit
// `pressure` [Pa]. Loading beyond the crushing limit F = pressure * A(depth)
// adds permanent indentation; unloading is elastic from it, so the force
// falls to zero at depth = permanent (stiffer than loading: energy is lost).
double crushing_force(const ContactShape& shape, double depth, double stiffness, double pressure,
                      CrushingState& state);

// One contact's motion along its normal over a step: a single degree of
// freedom, the indentation, driven by the contact's own force and by every
// other force on the two bodies (held constant over the step).
struct NormalMotion {
  double depth = 0;         // [m] at the step's start (< 0: a gap still to close)
  double rate = 0;          // [m/s] d depth / dt (> 0: approaching)
  double inverse_mass = 0;  // [1/kg] of the two bodies along the normal at the point
  double external = 0;      // [m/s^2] d2 depth / dt2 from the other forces
};

struct NormalStep {
  double impulse = 0;     // [N s] the contact's over the step
  double peak_force = 0;  // [N]
  double depth = 0;       // [m] at the step's end
  double rate = 0;        // [m/s] at the step's end
  double elastic = 0;     // [m] elastic indentation at the step's end
};

// Resolves a contact over a step of dt: the indentation under the crushing
// law (crushing_force, plus viscous damping on the elastic branch, the
// total within [0, pressure * A]) integrated in substeps short against the
// contact's own period sqrt(m / k), so that an impact's impulse, rebound
// and crushed depth do not depend on dt (a steel part on concrete rings at
// kilohertz, which no vehicle step resolves).
NormalStep resolve_normal(const ContactShape& shape, const NormalMotion& motion, double stiffness, double damping,
                          double pressure, double dt, CrushingState& state);

// Damping ratio of a linear spring-damper contact that rebounds with the
// coefficient of restitution e: zeta = -ln e / sqrt(pi^2 + ln^2 e).
double damping_ratio(double restitution);

// Bilinear anchorage with a residual: F = k (u - u_p) up to the capacity,
// which starts at `strength` and, as plastic displacement accumulates, falls
// linearly to `residual` over `softening` of plastic travel.
struct AnchorageLaw {
  double stiffness = 0;  // [N/m]
  double damping = 0;    // [N*s/m]
  double strength = 0;   // [N]
  double residual = 0;   // [N]
  double softening = 0;  // [m] plastic travel from strength to residual
};

struct AnchorageState {
  double plastic = 0;  // [m] u_p, the permanent displacement
  double travel = 0;   // [m] accumulated |plastic displacement|
  bool yielded() const { return travel > 0; }
};

// Force of the anchorage on the segment's displacement u and rate v,
// opposing them [N] (positive: pushes towards -u). Updates the state.
double anchorage_force(const AnchorageLaw& law, double u, double v, AnchorageState& state);

// Current capacity of the anchorage [N].
double anchorage_capacity(const AnchorageLaw& law, const AnchorageState& state);

}  // namespace derail::impact
