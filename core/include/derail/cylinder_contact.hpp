// A wheelset's cylinder on a box or a rail head in closed form: the contacts
// (simulation.narrow_phase: closed_form) that core/src/collision_cull.cpp
// takes instead of Bullet's GJK and EPA where they are provably exact
// (docs/model.md "The narrow phase"). Bullet-free, so that it can be
// tested against Bullet on its own.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace derail {

// A cylinder's contact on a box (a face, an edge), both rounded by their
// margins as Bullet's convex shapes are: each is its core (the shape shrunk
// by its margin) swept by a ball of the margin's radius.
struct CylinderBoxContact {
  // The features that meet: a box face; the cylinder's side on a box edge;
  // an end disk's rim on (or in) an edge; a box vertex; the cylinder's end
  // face (pressed flat on a box vertex or edge).
  enum class Feature { face, edge, rim_on_edge, vertex, end_face };
  Feature feature = Feature::face;
  double distance = 0;       // [m] signed; < 0: the penetration depth
  Eigen::Vector3d normal;    // out of the box, towards the cylinder
  Eigen::Vector3d on_box;    // the point on the box's surface
};

// In the box's frame (centre at the origin, core half extents `box_core`,
// margin `box_margin`): a cylinder with centre `centre`, unit axis `axis`,
// core radius `radius`, core half height `half_height` and margin
// `cylinder_margin`. Gives the contact when it is proven to be the shapes'
// exact distance or penetration depth:
//  - a face's: the cylinder's point nearest to (or deepest into) one face
//    lies over the face's flat part, inside by at least its depth beyond
//    the rounding (no shorter way out of the box exists from that point);
//  - the side of the cylinder on a box edge, by the common perpendicular;
//  - cores apart: a pair of points whose joining direction has the box
//    wholly behind the plane through one and the cylinder wholly beyond
//    the plane through the other (the nearest vertex, the rims and the
//    side on the edges about it);
//  - cores overlapping: the least overlap over a set of directions that
//    holds every place where the overlap can be least (docs/model.md "The
//    narrow phase"), once a point common to both is seen.
// Otherwise nullopt: GJK decides.
//
// `last`, when given, keeps which of those gave a pair's answer: where the
// last was a rim on an edge (along x, y or z), the cores apart about the
// nearest vertex, or overlapping, that is tried first next time (a wheel
// stays on the features it met). Every one of them is exact where it
// answers, so the order changes no distance, only which of two equal
// answers (features tied) is given.
enum class CylinderBoxStep : unsigned char { none, face, edge, rim_x, rim_y, rim_z, apart, overlap, any };
std::optional<CylinderBoxContact> cylinder_box_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                       const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                       double radius, double half_height, double cylinder_margin,
                                                       CylinderBoxStep* last = nullptr);

// A convex polygon in a plane, counter-clockwise, with each edge's outward
// unit normal (normals[e]: of the edge from points[e] to points[e + 1]),
// found once per shape for the closed form below.
struct ConvexPolygon {
  std::vector<Eigen::Vector2d> points, normals;
  ConvexPolygon() = default;
  explicit ConvexPolygon(std::vector<Eigen::Vector2d> counter_clockwise);
};

// A cylinder's contact on a prism: a convex polygon across x (a rail head's
// contour, in (y, z), counter-clockwise, its core: the hull's points)
// extruded over |x| <= half_length, rounded by `prism_margin`; the
// cylinder as above, in the prism's frame. Along x the prism is uniform,
// so its distance to the cylinder is that of the cylinder's outline seen
// along x (its projection onto the (y, z) plane: the axis's shadow swept
// by the end disk's ellipse) to the polygon: a plane problem. Given when a
// pair of points, one on each core, is certified the closest (apart) or a
// point of one core lies as deep in the other as the least overlap found
// (pressed in), the cylinder's point within the prism's length:
//  - an edge of the polygon (a face of the head) against the cylinder's
//    point furthest towards it;
//  - the cylinder's side against the polygon's vertex furthest towards it
//    (a line of the head along the track), by the side's normal across x;
//  - apart, a rim's point nearest to a vertex's line, by the planes across
//    the direction that joins them.
// An end that continues into the next piece of a run (`joined`: the -x
// end, the +x end) is no end: no way out through it, and a closest point
// beyond it is the next piece's (given as a distance of +infinity: this
// piece has no contact). Otherwise nullopt: GJK decides. Feature: face (a
// polygon edge), edge (the side on a vertex's line), rim_on_edge (a rim on
// a vertex's line).
std::optional<CylinderBoxContact> cylinder_prism_contact(const ConvexPolygon& polygon, double half_length,
                                                         std::array<bool, 2> joined,
                                                         double prism_margin, const Eigen::Vector3d& centre,
                                                         const Eigen::Vector3d& axis, double radius,
                                                         double half_height, double cylinder_margin);

// How far a plane across `u` (a unit direction out of the box) holds the
// cylinder beyond it and the box behind it, both rounded by their margins:
// the cylinder's lowest point along u less the box's highest. Greater than
// a gap, it proves the shapes at least that far apart.
double cylinder_box_separation(const Eigen::Vector3d& box_core, double box_margin, const Eigen::Vector3d& u,
                               const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double radius,
                               double half_height, double cylinder_margin);

// How far a plane across `u` (a unit direction across x, out of the
// prism) holds the cylinder beyond it and the prism behind it, both
// rounded by their margins: the cylinder's lowest point along u less the
// polygon's highest. Greater than a gap, it proves the shapes at least that
// far apart; the prism's length does not matter (the plane bounds it
// whole).
double cylinder_prism_separation(const ConvexPolygon& polygon, double prism_margin,
                                 const Eigen::Vector2d& u, const Eigen::Vector3d& centre,
                                 const Eigen::Vector3d& axis, double radius, double half_height,
                                 double cylinder_margin);

}  // namespace derail
