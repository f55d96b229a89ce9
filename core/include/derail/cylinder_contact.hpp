// A wheelset's cylinder on a box in closed form: the contacts
// (simulation.narrow_phase: closed_form) that core/src/collision_cull.cpp
// takes instead of Bullet's GJK and EPA where they are provably exact
// (docs/model.md "The narrow phase"). Bullet-free, so that it can be
// tested against Bullet on its own.
#pragma once

#include <optional>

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
std::optional<CylinderBoxContact> cylinder_box_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                       const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                       double radius, double half_height, double cylinder_margin);

}  // namespace derail
