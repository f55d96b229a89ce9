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
  enum class Feature { face, edge, rim_on_edge, vertex, end_face };
  Feature feature = Feature::face;  // the box's face, the cylinder's side on an edge, an end disk's rim on an edge
  double distance = 0;       // [m] signed; < 0: the penetration depth
  Eigen::Vector3d normal;    // out of the box, towards the cylinder
  Eigen::Vector3d on_box;    // the point on the box's surface
};

// In the box's frame (centre at the origin, core half extents `box_core`,
// margin `box_margin`): a cylinder with centre `centre`, unit axis `axis`,
// core radius `radius`, core half height `half_height` and margin
// `cylinder_margin`. Gives the contact when it is certainly a face's: the
// cylinder's point nearest to (or deepest into) one face lies over the
// face's flat part, inside by at least its depth beyond the rounding.
// Then the distance along the face normal is the shapes' exact distance
// or penetration depth (no shorter way out of the box exists from that
// point), and no iteration is needed. Likewise, when proven, the side of
// the cylinder on a box edge, and (cores apart) an end disk's rim on an
// edge. Otherwise nullopt: GJK decides.
std::optional<CylinderBoxContact> cylinder_box_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                       const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                       double radius, double half_height, double cylinder_margin);

}  // namespace derail
