// The cylinder-box contacts in closed form (derail/cylinder_contact.hpp).
#include "derail/cylinder_contact.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace derail {

namespace {

// The box edge parallel to axis k where the two faces turned towards the
// cylinder's centre meet: the other axes i, j, the faces' signs along them,
// and the edge's middle.
struct FacingEdge {
  int i, j;
  Eigen::Vector3d side, mid;
};

FacingEdge facing_edge(int k, const Eigen::Vector3d& box_core, const Eigen::Vector3d& centre) {
  FacingEdge e{(k + 1) % 3, (k + 2) % 3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int a : {e.i, e.j}) {
    e.side[a] = centre[a] >= 0 ? 1.0 : -1.0;
    e.mid[a] = e.side[a] * box_core[a];
  }
  return e;
}

// The contact of the cylinder's side on the box's edge `k` (parallel to
// axis k, where the faces turned towards the cylinder's centre meet), when
// it certainly is that contact: the common perpendicular of the edge and
// the cylinder's axis meets the edge within its length, points out of the
// box between the edge's two faces, and meets the side (not an end disk)
// of the cylinder, which the edge's rounded point enters no deeper than
// its distance to the ends. The distance along it is then exact: its plane
// through the edge supports the box and touches the cylinder's side (apart),
// and a point of the box lies that deep inside the cylinder (penetrating).
std::optional<CylinderBoxContact> edge_contact(int k, const Eigen::Vector3d& box_core, double box_margin,
                                               const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                               double radius, double half_height, double cylinder_margin) {
  const FacingEdge edge = facing_edge(k, box_core, centre);
  const int i = edge.i, j = edge.j;
  const Eigen::Vector3d& side = edge.side;
  const Eigen::Vector3d& mid = edge.mid;
  // Closest points of the edge's line (mid + t e_k) and the axis (centre + s axis).
  const Eigen::Vector3d r = mid - centre;
  const double b = axis[k], d = r[k], e = axis.dot(r);
  const double denom = 1 - b * b;
  double t = denom > 1e-12 ? (b * e - d) / denom : -d;  // parallel: across from the centre
  if (!(std::abs(t) <= box_core[k])) {
    if (denom > 1e-12) return std::nullopt;
    t = std::clamp(t, -box_core[k], box_core[k]);
  }
  const double s = e + t * b;
  Eigen::Vector3d on_edge = mid;
  on_edge[k] += t;
  const Eigen::Vector3d to_axis = centre + s * axis - on_edge;
  const double gap = to_axis.norm();
  if (!(gap > 1e-9)) return std::nullopt;
  const Eigen::Vector3d n = to_axis / gap;
  if (n[i] * side[i] < 0 || n[j] * side[j] < 0) return std::nullopt;
  const double distance = gap - radius - cylinder_margin - box_margin;
  if (distance >= 0) {
    if (std::abs(s) > half_height) return std::nullopt;
  } else {
    const double radial = gap - box_margin;  // the rounded edge's point from the axis
    if (radial < 0) return std::nullopt;
    const double axial = (on_edge + box_margin * n - centre).dot(axis);
    if (std::abs(axial) > half_height - std::max(0.0, radius - radial)) return std::nullopt;
  }
  CylinderBoxContact c;
  c.feature = CylinderBoxContact::Feature::edge;
  c.distance = distance;
  c.normal = n;
  c.on_box = on_edge + box_margin * n;
  return c;
}

// The contact of an end disk's rim on the box's edge `k` (as above), when
// the two cores are apart and it certainly is that contact: the rim's
// point nearest the edge's line (Newton on the rim angle) and its foot on
// the edge, inside the edge's length, are joined by a direction that points
// out of the box between the edge's two faces and out of the cylinder
// between its end face and its side at that point. The plane across that
// direction then supports both cores, so their distance is exact, and the
// rounded shapes' distance is that less both margins.
std::optional<CylinderBoxContact> rim_edge_contact(int k, const Eigen::Vector3d& box_core, double box_margin,
                                                   const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                   double radius, double half_height, double cylinder_margin) {
  const FacingEdge edge = facing_edge(k, box_core, centre);
  const int i = edge.i, j = edge.j;
  const Eigen::Vector3d& side = edge.side;
  const Eigen::Vector3d& mid = edge.mid;
  const double end = (mid - centre).dot(axis) >= 0 ? 1.0 : -1.0;  // the end disk towards the edge
  const Eigen::Vector3d rim_centre = centre + end * half_height * axis;
  // An orthonormal pair across the axis.
  const Eigen::Vector3d u = (std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY())
                                .cross(axis)
                                .normalized();
  const Eigen::Vector3d v = axis.cross(u);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[k] = 1;
  // Start from the rim's point towards the line's nearest point.
  Eigen::Vector3d to_line = mid + e * (rim_centre - mid)[k] - rim_centre;
  to_line -= to_line.dot(axis) * axis;
  if (!(to_line.norm() > 1e-9)) return std::nullopt;
  double theta = std::atan2(to_line.dot(v), to_line.dot(u));
  Eigen::Vector3d p, w;
  double g = 0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    const Eigen::Vector3d radial = std::cos(theta) * u + std::sin(theta) * v;
    const Eigen::Vector3d tangent = -std::sin(theta) * u + std::cos(theta) * v;
    p = rim_centre + radius * radial;
    w = p - mid;
    const Eigen::Vector3d dp = radius * tangent, ddp = -radius * radial;
    g = w.dot(dp) - w[k] * dp[k];
    const double dg = dp.dot(dp) + w.dot(ddp) - dp[k] * dp[k] - w[k] * ddp[k];
    if (!(dg > 0)) return std::nullopt;  // not at a minimum of the distance
    theta -= g / dg;
  }
  const Eigen::Vector3d radial = std::cos(theta) * u + std::sin(theta) * v;
  p = rim_centre + radius * radial;
  const double t = (p - mid)[k];
  if (!(std::abs(t) <= box_core[k])) return std::nullopt;
  Eigen::Vector3d on_edge = mid;
  on_edge[k] += t;
  const Eigen::Vector3d between = p - on_edge;
  const double gap = between.norm();
  if (!(gap > 1e-9)) return std::nullopt;
  const Eigen::Vector3d n = between / gap;
  const Eigen::Vector3d tangent = -std::sin(theta) * u + std::cos(theta) * v;
  // Stationary on the rim, out of the box's edge, and -n in the rim point's
  // normal cone (the end face's normal and the side's, both outward).
  if (std::abs(n.dot(tangent)) > 1e-9 || n[i] * side[i] < 0 || n[j] * side[j] < 0) return std::nullopt;
  if (-n.dot(end * axis) < 0 || -n.dot(radial) < 0) return std::nullopt;
  CylinderBoxContact c;
  c.feature = CylinderBoxContact::Feature::rim_on_edge;
  c.distance = gap - cylinder_margin - box_margin;
  c.normal = n;
  c.on_box = on_edge + box_margin * n;
  return c;
}

}  // namespace

std::optional<CylinderBoxContact> cylinder_box_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                       const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                       double radius, double half_height, double cylinder_margin) {
  for (int i = 0; i < 3; ++i) {
    // The face turned towards the cylinder's centre, and the cylinder's
    // point furthest towards it (Bullet's support mapping: an end disk's
    // rim, the +axis end on a tie; the disk's centre when the face is
    // parallel to it, where every point of the disk is as deep).
    const double side = centre[i] >= 0 ? 1.0 : -1.0;
    Eigen::Vector3d towards = Eigen::Vector3d::Zero();
    towards[i] = -side;
    const double along = towards.dot(axis);
    const Eigen::Vector3d radial = towards - along * axis;
    const double radial_norm = radial.norm();
    Eigen::Vector3d p = centre + (along >= 0 ? half_height : -half_height) * axis + cylinder_margin * towards;
    if (radial_norm > 1e-12) p += radius * radial / radial_norm;
    // Beyond the box's mid-plane the face is not the way out.
    if (!(side * p[i] > 0)) continue;
    const double face = box_core[i] + box_margin;
    const double distance = side * p[i] - face;
    // Inside the box by d (d > the margin: inside the core by d - margin),
    // p is at least d from every other face when it lies that far within
    // the flat part's edges: every way out is at least d long, and the one
    // along the normal is d. Apart by g, the face's plane separates the
    // shapes and p's foot on the flat part is g away.
    const double inset = std::max(0.0, -distance - box_margin);
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (std::abs(p[j]) > box_core[j] - inset || std::abs(p[k]) > box_core[k] - inset) continue;
    CylinderBoxContact c;
    c.distance = distance;
    c.normal = Eigen::Vector3d::Zero();
    c.normal[i] = side;
    c.on_box = p;
    c.on_box[i] = side * face;
    return c;
  }
  for (int k = 0; k < 3; ++k)
    if (auto c = edge_contact(k, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin)) return c;
  for (int k = 0; k < 3; ++k)
    if (auto c = rim_edge_contact(k, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
      return c;
  return std::nullopt;
}

}  // namespace derail
