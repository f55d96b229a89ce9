// The cylinder-box and cylinder-prism contacts in closed form (derail/cylinder_contact.hpp).
#include "derail/cylinder_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

namespace derail {

namespace {

// A box edge parallel to axis k: the other axes i, j, the signs of its two
// faces along them, and the edge's middle.
struct Edge {
  int k, i, j;
  Eigen::Vector3d side, mid;
};

// The edge parallel to axis k on the faces whose signs `towards` gives.
Edge edge_along(int k, const Eigen::Vector3d& box_core, const Eigen::Vector3d& towards) {
  Edge e{k, (k + 1) % 3, (k + 2) % 3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int a : {e.i, e.j}) {
    e.side[a] = towards[a] >= 0 ? 1.0 : -1.0;
    e.mid[a] = e.side[a] * box_core[a];
  }
  return e;
}

// The contact of the cylinder's side on a box edge, when it certainly is
// that contact: the common perpendicular of the edge and
// the cylinder's axis meets the edge within its length, points out of the
// box between the edge's two faces, and meets the side (not an end disk)
// of the cylinder, which the edge's rounded point enters no deeper than
// its distance to the ends. The distance along it is then exact: its plane
// through the edge supports the box and touches the cylinder's side (apart),
// and a point of the box lies that deep inside the cylinder (penetrating).
std::optional<CylinderBoxContact> edge_contact(const Edge& edge, const Eigen::Vector3d& box_core, double box_margin,
                                               const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                               double radius, double half_height, double cylinder_margin) {
  const int k = edge.k, i = edge.i, j = edge.j;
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

// The box's twelve edges, each handed to `each`: along x, y, z in turn,
// each axis's four by the signs of the two faces that meet there.
template <class Each>
void each_edge(const Eigen::Vector3d& box_core, Each&& each) {
  for (int k = 0; k < 3; ++k)
    for (int signs = 0; signs < 4; ++signs) {
      Eigen::Vector3d sides = Eigen::Vector3d::Zero();
      sides[(k + 1) % 3] = (signs & 1) ? 1.0 : -1.0;
      sides[(k + 2) % 3] = (signs & 2) ? 1.0 : -1.0;
      each(edge_along(k, box_core, sides));
    }
}

// The end disk (+1: the +axis end) towards an edge's middle.
double end_towards(const Edge& edge, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis) {
  return (edge.mid - centre).dot(axis) >= 0 ? 1.0 : -1.0;
}

// An orthonormal pair across the unit axis.
std::array<Eigen::Vector3d, 2> across_axis(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d u = (std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY())
                                .cross(axis)
                                .normalized();
  return {u, axis.cross(u)};
}

// A rim seen across an edge's line: its point at angle x, rim_centre +
// r (cos x u + sin x v), lies a0 + cos x pu + sin x pv from the line,
// across it: in the edge's two axes across (i, j); along the edge (k) it
// is nothing. (Kept in the plane, not as 3-vectors with a zero: the sums
// are the same to the bit, since adding an exact zero changes nothing.)
struct RimAcrossLine {
  int k, i, j;
  Eigen::Vector2d a0, pu, pv;
  Eigen::Vector2d offset(const Eigen::Vector2d& cs) const { return a0 + cs.x() * pu + cs.y() * pv; }
  // The offset as a direction in the box's frame.
  Eigen::Vector3d offset_3d(const Eigen::Vector2d& cs) const {
    const Eigen::Vector2d o = offset(cs);
    Eigen::Vector3d v;
    v[k] = 0, v[i] = o.x(), v[j] = o.y();
    return v;
  }
};

RimAcrossLine rim_across_line(const Edge& edge, const Eigen::Vector3d& rim_centre, double radius,
                              const std::array<Eigen::Vector3d, 2>& uv) {
  auto across = [&edge](const Eigen::Vector3d& x) { return Eigen::Vector2d(x[edge.i], x[edge.j]); };
  return {edge.k, edge.i, edge.j, across(rim_centre - edge.mid), across(radius * uv[0]), across(radius * uv[1])};
}

// The rim's point nearest the line, as (cos x, sin x): the squared distance
// is a trigonometric polynomial of degree 2 (at most two minima); from the
// least of 16 angles, Newton, the angle held as a unit (c, s) turned by
// each step and put back on the circle. Nothing where Newton leaves a
// minimum.
std::optional<Eigen::Vector2d> rim_nearest_line(const RimAcrossLine& rim) {
  static const std::array<Eigen::Vector2d, 16> kStarts = [] {
    std::array<Eigen::Vector2d, 16> a;
    for (int n = 0; n < 16; ++n) a[size_t(n)] = {std::cos(M_PI * n / 8), std::sin(M_PI * n / 8)};
    return a;
  }();
  Eigen::Vector2d angle(1, 0);
  double least = INFINITY;
  for (const Eigen::Vector2d& cs : kStarts)
    if (const double f = rim.offset(cs).squaredNorm(); f < least) least = f, angle = cs;
  for (int iteration = 0; iteration < 12; ++iteration) {
    const Eigen::Vector2d w = rim.offset(angle);
    const Eigen::Vector2d dw = -angle.y() * rim.pu + angle.x() * rim.pv;
    const double g = w.dot(dw);
    const double dg = dw.dot(dw) - w.dot(angle.x() * rim.pu + angle.y() * rim.pv);
    if (!(dg > 0)) return std::nullopt;
    const double turn = -g / dg;
    angle = (angle + turn * Eigen::Vector2d(-angle.y(), angle.x())).normalized();
    if (std::abs(turn) < 1e-13) break;
  }
  return angle;
}

// The contact of the rim of the end disk `end` (+1: the +axis end) on a box
// edge, when the two cores are apart and it certainly is that contact: the
// rim's point nearest the edge's line and its foot on the edge, inside the
// edge's length, are joined by a direction that points out of the box
// between the edge's two faces and out of the cylinder between its end
// face and its side at that point. The plane across that
// direction then supports both cores, so their distance is exact, and the
// rounded shapes' distance is that less both margins.
std::optional<Eigen::Vector2d> rim_point_nearest_line(const RimAcrossLine& rim);

std::optional<CylinderBoxContact> rim_edge_contact(const Edge& edge, double end, const Eigen::Vector3d& box_core,
                                                   double box_margin, const Eigen::Vector3d& centre,
                                                   const Eigen::Vector3d& axis, double radius, double half_height,
                                                   double cylinder_margin, bool* core_inside = nullptr,
                                                   bool bracketed = false) {
  const int k = edge.k, i = edge.i, j = edge.j;
  const Eigen::Vector3d& side = edge.side;
  const Eigen::Vector3d& mid = edge.mid;
  const Eigen::Vector3d rim_centre = centre + end * half_height * axis;
  // The rim's extent along the edge: where it lies wholly beyond the
  // edge's ends (by more than round-off), so does its point nearest the
  // line, and nothing below holds (no contact, no point in the box).
  const double along_edge = radius * std::sqrt(std::max(0.0, 1 - axis[k] * axis[k])) + 1e-12;
  if (rim_centre[k] - along_edge > box_core[k] || rim_centre[k] + along_edge < -box_core[k]) return std::nullopt;
  const auto uv = across_axis(axis);
  const Eigen::Vector3d &u = uv[0], &v = uv[1];
  // (bracketed: where Newton from the 16 starts leaves the minimum, as on a
  // rim seen edge-on, the bracketed search finds it.)
  const RimAcrossLine rim = rim_across_line(edge, rim_centre, radius, uv);
  const std::optional<Eigen::Vector2d> nearest = bracketed ? rim_point_nearest_line(rim) : rim_nearest_line(rim);
  if (!nearest) return std::nullopt;
  const Eigen::Vector2d& angle = *nearest;
  const Eigen::Vector3d radial = angle.x() * u + angle.y() * v;
  const Eigen::Vector3d p = rim_centre + radius * radial;
  if (core_inside && (p.cwiseAbs() - box_core).maxCoeff() < 0) *core_inside = true;
  const double t = (p - mid)[k];
  if (!(std::abs(t) <= box_core[k])) return std::nullopt;
  Eigen::Vector3d on_edge = mid;
  on_edge[k] += t;
  const Eigen::Vector3d between = p - on_edge;
  const double gap = between.norm();
  if (!(gap > 1e-9)) return std::nullopt;
  const Eigen::Vector3d n = between / gap;
  const Eigen::Vector3d tangent = -angle.y() * u + angle.x() * v;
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

// The least of n.x over the cylinder's core, and the greatest over the box's.
double cylinder_lowest(const Eigen::Vector3d& n, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                       double radius, double half_height) {
  // The part across the axis as the norm of n's own component, not as
  // sqrt(1 - along^2), whose round-off near the axis costs ~1e-8 m.
  const double along = n.dot(axis);
  return n.dot(centre) - half_height * std::abs(along) - radius * (n - along * axis).norm();
}

double box_highest(const Eigen::Vector3d& n, const Eigen::Vector3d& box_core) { return n.cwiseAbs().dot(box_core); }

// The cylinder core's point nearest to p (p itself when p is inside): the
// core is a disk times a segment, so the nearest point clamps each.
Eigen::Vector3d nearest_on_cylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& centre,
                                    const Eigen::Vector3d& axis, double radius, double half_height) {
  const Eigen::Vector3d d = p - centre;
  const double s = d.dot(axis);
  const Eigen::Vector3d across = d - s * axis;
  const double out = across.norm();
  return centre + std::clamp(s, -half_height, half_height) * axis + (out > radius ? radius / out : 1.0) * across;
}

// The box vertex `corner` (0-7: the bits pick +x, +y, +z).
Eigen::Vector3d vertex_of(int corner, const Eigen::Vector3d& box_core) {
  return {(corner & 1) ? box_core.x() : -box_core.x(), (corner & 2) ? box_core.y() : -box_core.y(),
          (corner & 4) ? box_core.z() : -box_core.z()};
}

// [m] How far a vertex's distance may lie above the cores' and still be
// taken (the two support planes bound the error).
constexpr double kCertified = 1e-10;

// A box vertex nearest the cylinder's core, when the cores are apart: the
// vertex's nearest point on the cylinder is the closest pair if, across the
// direction that joins them, the box lies wholly behind the plane through
// the vertex and the cylinder wholly beyond the plane through its point
// (the planes' distance is a lower bound of the cores' distance, the
// points' an upper bound).
std::optional<CylinderBoxContact> vertex_contact(const Eigen::Vector3d& vertex, const Eigen::Vector3d& box_core,
                                                 double box_margin, const Eigen::Vector3d& centre,
                                                 const Eigen::Vector3d& axis, double radius, double half_height,
                                                 double cylinder_margin) {
  const Eigen::Vector3d between = nearest_on_cylinder(vertex, centre, axis, radius, half_height) - vertex;
  const double gap = between.norm();
  if (!(gap > 1e-9)) return std::nullopt;
  const Eigen::Vector3d n = -between / gap;  // from the cylinder towards the vertex: out of the box is -n
  const double lower = cylinder_lowest(-n, centre, axis, radius, half_height) - box_highest(-n, box_core);
  if (!(gap - lower <= kCertified)) return std::nullopt;
  CylinderBoxContact c;
  c.feature = CylinderBoxContact::Feature::vertex;
  c.distance = gap - cylinder_margin - box_margin;
  c.normal = -n;
  c.on_box = vertex - box_margin * n;
  return c;
}

// The ends of an edge.
std::array<Eigen::Vector3d, 2> ends_of(const Edge& edge, const Eigen::Vector3d& box_core) {
  std::array<Eigen::Vector3d, 2> e{edge.mid, edge.mid};
  e[0][edge.k] = -box_core[edge.k];
  e[1][edge.k] = box_core[edge.k];
  return e;
}

// Whether an edge can come within `reach` of a rim (its centre, the unit
// axis, its radius): it must come that near the rim's plane, and the
// edge's point nearest the centre within radius + reach of it.
bool edge_near_rim(const Edge& edge, const Eigen::Vector3d& box_core, const Eigen::Vector3d& rim_centre,
                   const Eigen::Vector3d& axis, double radius, double reach) {
  const auto [from, to] = ends_of(edge, box_core);
  const double d_from = (from - rim_centre).dot(axis), d_to = (to - rim_centre).dot(axis);
  if (std::min(d_from, d_to) > reach || std::max(d_from, d_to) < -reach) return false;
  const Eigen::Vector3d dir = to - from;
  const double t = std::clamp((rim_centre - from).dot(dir) / dir.squaredNorm(), 0.0, 1.0);
  return (from + t * dir - rim_centre).norm() <= radius + reach;
}

// The cores apart (as far as a vertex shows): the box vertex nearest the
// cylinder, certified as above; the side or a rim on one of its three
// edges. The vertex's distance bounds the cores' distance, so a rim that
// cannot come that near an edge is not tried.
std::optional<CylinderBoxContact> apart_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                double radius, double half_height, double cylinder_margin) {
  Eigen::Vector3d vertex = Eigen::Vector3d::Zero();
  double nearest = INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d v = vertex_of(corner, box_core);
    const double d = (v - nearest_on_cylinder(v, centre, axis, radius, half_height)).squaredNorm();
    if (d < nearest) nearest = d, vertex = v;
  }
  if (!(nearest > 0)) return std::nullopt;  // a vertex inside: the cores overlap
  if (auto c = vertex_contact(vertex, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
    return c;
  const double reach = std::sqrt(nearest);
  auto rim = [&](const Edge& edge, double end) -> std::optional<CylinderBoxContact> {
    if (!edge_near_rim(edge, box_core, centre + end * half_height * axis, axis, radius, reach)) return std::nullopt;
    return rim_edge_contact(edge, end, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin);
  };
  for (int k = 0; k < 3; ++k) {
    const Edge edge = edge_along(k, box_core, vertex);
    if (auto c = edge_contact(edge, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
      return c;
    for (double end : {1.0, -1.0})
      if (auto c = rim(edge, end)) return c;
  }
  return std::nullopt;
}

// --- cores overlapping: the least overlap over every direction where it can be least ---

// 32 points evenly round the unit circle, as (cos x, sin x).
const std::array<Eigen::Vector2d, 32>& ring_of_32() {
  static const std::array<Eigen::Vector2d, 32> ring = [] {
    std::array<Eigen::Vector2d, 32> a;
    for (int n = 0; n < 32; ++n) a[size_t(n)] = {std::cos(2 * M_PI * n / 32), std::sin(2 * M_PI * n / 32)};
    return a;
  }();
  return ring;
}

// Half the slope of a rim point's squared distance from a line, at
// (cos x, sin x): g = w . dw/dx = a1 cos x + b1 sin x + a2 cos 2x + b2 sin 2x,
// with w = rim.offset(x); and its derivative.
struct RimSlope {
  double a1, b1, a2, b2;
  explicit RimSlope(const RimAcrossLine& rim)
      : a1(rim.a0.dot(rim.pv)), b1(-rim.a0.dot(rim.pu)), a2(rim.pu.dot(rim.pv)),
        b2(0.5 * (rim.pv.squaredNorm() - rim.pu.squaredNorm())) {}
  double g(const Eigen::Vector2d& cs) const {
    return a1 * cs.x() + b1 * cs.y() + a2 * (cs.x() * cs.x() - cs.y() * cs.y()) + 2 * b2 * cs.x() * cs.y();
  }
  double dg(const Eigen::Vector2d& cs) const {
    return -a1 * cs.y() + b1 * cs.x() - 4 * a2 * cs.x() * cs.y() + 2 * b2 * (cs.x() * cs.x() - cs.y() * cs.y());
  }
};

// The rim points whose distance to the line is stationary, on the parts of
// the rim within `reach` of the line: `each` is called with (cos x, sin x)
// of each. Across the line the rim point is w = rim.offset(x); the
// stationary points are the roots of
// g = w . dw/dx = a1 cos x + b1 sin x + a2 cos 2x + b2 sin 2x. The rim is
// cut into 32 arcs; an arc is skipped where the distance (whose slope is at
// most |pu| + |pv|) cannot come within reach, or where |g| is too large to
// fall to zero within it, and split until g is monotone on it (|g'| exceeds
// the bound of |g''| times its width), where it has at most one root, found
// by regula falsi (Illinois) when g changes sign.
template <class Each>
void rim_line_stationary(const RimAcrossLine& rim, double reach, Each&& each) {
  constexpr int kArcs = 32;
  const std::array<Eigen::Vector2d, kArcs>& kRing = ring_of_32();
  const RimSlope rs(rim);
  const double curvature = std::hypot(rs.a1, rs.b1) + 4 * std::hypot(rs.a2, rs.b2);  // bounds |g''|
  const double slope = rim.pu.norm() + rim.pv.norm();                                // bounds the distance's slope
  auto g = [&](const Eigen::Vector2d& cs) { return rs.g(cs); };
  auto dg = [&](const Eigen::Vector2d& cs) { return rs.dg(cs); };
  auto distance = [&](const Eigen::Vector2d& cs) { return rim.offset(cs).norm(); };
  struct Arc {
    Eigen::Vector2d from, to;
    double width;  // [rad]
  };
  std::array<Arc, 64> stack;
  std::array<double, kArcs + 1> ring_distance;  // each ring point's, once
  for (int n = 0; n < kArcs; ++n) ring_distance[size_t(n)] = distance(kRing[size_t(n)]);
  ring_distance[kArcs] = ring_distance[0];
  for (int n = 0; n < kArcs; ++n) {
    const Eigen::Vector2d& from = kRing[size_t(n)];
    const Eigen::Vector2d& to = kRing[size_t((n + 1) % kArcs)];
    const double width = 2 * M_PI / kArcs;
    if (0.5 * (ring_distance[size_t(n)] + ring_distance[size_t(n + 1)]) - 0.5 * slope * width > reach) continue;
    int top = 0;
    stack[size_t(top++)] = {from, to, width};
    while (top > 0) {
      const Arc arc = stack[size_t(--top)];
      double g_from = g(arc.from), g_to = g(arc.to);
      const double dg_from = dg(arc.from);
      if (std::abs(dg_from) > curvature * arc.width) {
        if (g_from * g_to > 0) continue;
        // One root: regula falsi on the chord's parameter (the point
        // normalize((1 - l) from + l to) runs monotonically over the arc).
        double lo = 0, hi = 1;
        int kept = 0;
        Eigen::Vector2d at = arc.from;
        for (int iteration = 0; iteration < 60 && hi - lo > 1e-10; ++iteration) {
          const double l = g_from == g_to ? 0.5 * (lo + hi) : (lo * g_to - hi * g_from) / (g_to - g_from);
          at = ((1 - l) * arc.from + l * arc.to).normalized();
          const double gl = g(at);
          if (gl == 0) break;
          if ((gl < 0) == (g_from < 0)) {
            lo = l, g_from = gl;
            if (kept == -1) g_to *= 0.5;
            kept = -1;
          } else {
            hi = l, g_to = gl;
            if (kept == 1) g_from *= 0.5;
            kept = 1;
          }
        }
        each(at);
      } else if (std::abs(g_from) > (std::abs(dg_from) + 0.5 * curvature * arc.width) * arc.width + 1e-12 * curvature) {
        // No root: |g| cannot fall from its value at `from` to zero within
        // the arc (Taylor's bound, round-off spared). Without this, an
        // extremum of g away from zero was split down to a point.
        continue;
      } else if (arc.width < 1e-9 || top + 2 > int(stack.size())) {
        each(arc.from);  // a double root, or as good as one: the arc is a point
      } else {
        const Eigen::Vector2d mid = (arc.from + arc.to).normalized();
        stack[size_t(top++)] = {arc.from, mid, 0.5 * arc.width};
        stack[size_t(top++)] = {mid, arc.to, 0.5 * arc.width};
      }
    }
  }
}

// The contact when the cores overlap, by the least overlap over all
// directions. The depth is the distance from the origin to the boundary of
// the shapes' difference (box minus cylinder), reached where that boundary
// is smooth: a ball inside a convex body cannot touch it at a crease. The
// smooth parts are a box face against any point of the cylinder (the
// face's normal), an edge against a line of the side (the edge's direction
// crossed with the axis), a vertex against the end face (the axis) or the
// side (radially from the axis), and an edge against a rim (where the rim
// point's distance to the edge's line is stationary: rim_line_stationary);
// a vertex against a rim is a crease. Every candidate's overlap is an upper
// bound of the depth; their least is the depth. A vertex or an edge can
// only be the deepest feature within the best depth so far of the
// cylinder's surface, which spares most of them. Taken only when a point
// of the cylinder is seen inside the box (the cores do overlap, so the
// depth bounds how far the deepest features lie apart and the sparing is
// sound).
std::optional<CylinderBoxContact> deepest_overlap(const Eigen::Vector3d& box_core, double box_margin,
                                                  const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                  double radius, double half_height, double cylinder_margin) {
  double depth = INFINITY;
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  CylinderBoxContact::Feature feature = CylinderBoxContact::Feature::face;
  auto consider = [&](const Eigen::Vector3d& direction, CylinderBoxContact::Feature f) {
    const double length = direction.norm();
    if (!(length > 1e-12)) return;
    // The overlap along u (unit, out of the box): how far the cylinder's
    // core must move along it to part it from the box's core, negative when
    // they are that far apart across u; box_highest(u) -
    // cylinder_lowest(u), for u and -u at once (every term but u . centre
    // is the same, and negating is exact, so each is the same to the bit).
    const Eigen::Vector3d u = direction / length;
    const double along = u.dot(axis);
    const double high = box_highest(u, box_core), across = radius * (u - along * axis).norm();
    const double towards = u.dot(centre);
    for (double sign : {1.0, -1.0}) {
      const double d = high - (sign * towards - half_height * std::abs(along) - across);
      if (d < depth) depth = d, best = sign * u, feature = f;
    }
  };
  for (int i = 0; i < 3; ++i) consider(Eigen::Vector3d::Unit(i), CylinderBoxContact::Feature::face);
  consider(axis, CylinderBoxContact::Feature::end_face);
  for (int k = 0; k < 3; ++k) consider(Eigen::Vector3d::Unit(k).cross(axis), CylinderBoxContact::Feature::edge);
  if (!(depth > 0)) return std::nullopt;
  // Vertices within the depth of the cylinder's surface.
  bool vertex_inside = false;  // a box vertex in the cylinder's core: a common point
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d v = vertex_of(corner, box_core);
    const Eigen::Vector3d w = v - centre;
    const double along = w.dot(axis);
    const Eigen::Vector3d across = w - along * axis;
    const double out = across.norm();
    const bool inside = out <= radius && std::abs(along) <= half_height;
    vertex_inside = vertex_inside || inside;
    const double to_surface = inside
                                  ? std::min(radius - out, half_height - std::abs(along))
                                  : (v - nearest_on_cylinder(v, centre, axis, radius, half_height)).norm();
    if (to_surface > depth) continue;
    consider(across, CylinderBoxContact::Feature::vertex);
  }
  // Edges within the depth of a rim; first the rims nearest the edges
  // where the faces turned towards the cylinder meet (the end towards the
  // edge's middle), which mostly give the depth at once and so spare the
  // rest.
  const auto uv = across_axis(axis);
  for (int k = 0; k < 3; ++k) {
    const Edge edge = edge_along(k, box_core, centre);
    const double end = end_towards(edge, centre, axis);
    const RimAcrossLine rim = rim_across_line(edge, centre + end * half_height * axis, radius, uv);
    if (const std::optional<Eigen::Vector2d> cs = rim_nearest_line(rim))
      consider(-rim.offset_3d(*cs), CylinderBoxContact::Feature::rim_on_edge);
  }
  // The vertices' heights along the axis, once: an edge whose ends both
  // lie beyond a rim's plane by more than the depth (and round-off) is one
  // edge_near_rim turns away, spared its test.
  std::array<double, 8> height;
  for (int corner = 0; corner < 8; ++corner) height[size_t(corner)] = (vertex_of(corner, box_core) - centre).dot(axis);
  each_edge(box_core, [&](const Edge& edge) {
    const int from = (edge.side[edge.i] > 0 ? 1 << edge.i : 0) | (edge.side[edge.j] > 0 ? 1 << edge.j : 0);
    const double h_from = height[size_t(from)], h_to = height[size_t(from | 1 << edge.k)];
    for (double end : {1.0, -1.0}) {
      const double beyond = std::min(h_from, h_to) - end * half_height;
      const double short_of = std::max(h_from, h_to) - end * half_height;
      if (beyond > depth + 1e-9 || short_of < -depth - 1e-9) continue;
      const Eigen::Vector3d rim_centre = centre + end * half_height * axis;
      if (!edge_near_rim(edge, box_core, rim_centre, axis, radius, depth)) continue;
      const RimAcrossLine rim = rim_across_line(edge, rim_centre, radius, uv);
      rim_line_stationary(rim, depth, [&](const Eigen::Vector2d& cs) {
        consider(-rim.offset_3d(cs), CylinderBoxContact::Feature::rim_on_edge);
      });
    }
  });
  // The cylinder's deepest point along the best direction (Bullet's support
  // mapping, as the face's above), and the box's furthest point (on the
  // faces the direction leans on; across a face or an edge, the one nearest
  // the cylinder's point moved out by the depth). One of them must lie
  // inside the other shape: then the cores overlap and the least overlap
  // is the depth.
  const Eigen::Vector3d towards = -best;
  const double along = towards.dot(axis);
  const Eigen::Vector3d radial = towards - along * axis;
  Eigen::Vector3d deepest = centre + (along >= 0 ? half_height : -half_height) * axis;
  if (radial.norm() > 1e-12) deepest += radius * radial.normalized();
  const Eigen::Vector3d moved_out = deepest + depth * best;
  Eigen::Vector3d furthest;
  for (int i = 0; i < 3; ++i)
    furthest[i] = std::abs(best[i]) > 1e-12 ? (best[i] > 0 ? box_core[i] : -box_core[i])
                                           : std::clamp(moved_out[i], -box_core[i], box_core[i]);
  const bool cylinder_point_in_box = (deepest.cwiseAbs() - box_core).maxCoeff() < 0;
  const bool box_point_in_cylinder =
      (furthest - nearest_on_cylinder(furthest, centre, axis, radius, half_height)).squaredNorm() == 0;
  if (!cylinder_point_in_box && !box_point_in_cylinder) {
    // Other common points, tried only here (a wheel's side face pressed
    // on a wall's or a clamp's arris, whose deepest point lies beyond the
    // box): a box vertex in the cylinder's core; the box's point nearest
    // the cylinder's centre in it; the box's centre in it, or the
    // cylinder's point nearest that centre, or its own centre, in the box.
    const Eigen::Vector3d clamped = centre.cwiseMax(-box_core).cwiseMin(box_core);
    const Eigen::Vector3d nearest_origin =
        nearest_on_cylinder(Eigen::Vector3d::Zero(), centre, axis, radius, half_height);
    const bool common =
        vertex_inside ||
        (clamped - nearest_on_cylinder(clamped, centre, axis, radius, half_height)).squaredNorm() == 0 ||
        nearest_origin.squaredNorm() == 0 || (nearest_origin.cwiseAbs() - box_core).maxCoeff() < 0 ||
        (centre.cwiseAbs() - box_core).maxCoeff() < 0;
    if (!common) return std::nullopt;
  }
  CylinderBoxContact c;
  c.feature = feature;
  c.distance = -depth - cylinder_margin - box_margin;
  c.normal = best;
  c.on_box = furthest + box_margin * best;
  return c;
}

// Last, where the features above give nothing: the cylinder's side on each
// of the twelve edges, each vertex, and each rim on each edge, each
// certified as above, so that any one found is exact. An axle lying
// across a wall's top meets it here: Bullet's support point (an end of
// the axle) lies beyond the face, the arris it crosses need not be one
// turned towards its centre, nor the nearest vertex's.
std::optional<CylinderBoxContact> any_feature_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                      const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                      double radius, double half_height, double cylinder_margin) {
  std::optional<CylinderBoxContact> found;
  each_edge(box_core, [&](const Edge& edge) {
    if (!found) found = edge_contact(edge, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin);
  });
  for (int corner = 0; corner < 8 && !found; ++corner)
    found = vertex_contact(vertex_of(corner, box_core), box_core, box_margin, centre, axis, radius, half_height,
                           cylinder_margin);
  each_edge(box_core, [&](const Edge& edge) {
    for (double end : {1.0, -1.0})
      if (!found)
        found = rim_edge_contact(edge, end, box_core, box_margin, centre, axis, radius, half_height,
                                 cylinder_margin, nullptr, true);
  });
  return found;
}

// --- a cylinder on a prism along x ---

Eigen::Vector3d across_x(const Eigen::Vector2d& d) { return {0, d.x(), d.y()}; }
Eigen::Vector2d seen_along_x(const Eigen::Vector3d& p) { return {p.y(), p.z()}; }

// The cylinder core's point furthest along `towards` (an end disk's rim;
// the +axis end on a tie). deepest_overlap's own, normalised otherwise, is
// kept apart: each keeps its rounding, so each path keeps its bytes.
Eigen::Vector3d cylinder_support(const Eigen::Vector3d& towards, const Eigen::Vector3d& centre,
                                 const Eigen::Vector3d& axis, double radius, double half_height) {
  const double along = towards.dot(axis);
  const Eigen::Vector3d radial = towards - along * axis;
  const double norm = radial.norm();
  Eigen::Vector3d p = centre + (along >= 0 ? half_height : -half_height) * axis;
  if (norm > 1e-12) p += radius * radial / norm;
  return p;
}

// The greatest of d.p over the polygon's vertices, and at which.
double polygon_highest(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& d, int* at) {
  double best = -INFINITY;
  for (std::size_t i = 0; i < polygon.size(); ++i)
    if (const double v = d.dot(polygon[i]); v > best) best = v, *at = int(i);
  return best;
}

// The rim's point nearest the line: Newton's (rim_nearest_line), or where
// Newton leaves the minimum (the rim seen along a head is a thin ellipse,
// and near its tip the distance's curvature turns within one of the 16
// start arcs) Newton kept within a bracket: the distance's slope g (as in
// rim_line_stationary) changes sign about the nearest of 32 rim points,
// and a step leaving the bracket, or uphill, is a bisection.
std::optional<Eigen::Vector2d> rim_point_nearest_line(const RimAcrossLine& rim) {
  if (std::optional<Eigen::Vector2d> cs = rim_nearest_line(rim)) return cs;
  const std::array<Eigen::Vector2d, 32>& ring = ring_of_32();
  constexpr double kArc = 2 * M_PI / 32;
  int nearest = 0;
  double least = INFINITY;
  for (int n = 0; n < 32; ++n)
    if (const double f = rim.offset(ring[size_t(n)]).squaredNorm(); f < least) least = f, nearest = n;
  // RimSlope's g and g', written in the angle itself: the bracket and the
  // steps are angles.
  const RimSlope rs(rim);
  auto g = [&](double x) {
    return rs.a1 * std::cos(x) + rs.b1 * std::sin(x) + rs.a2 * std::cos(2 * x) + rs.b2 * std::sin(2 * x);
  };
  auto dg = [&](double x) {
    return -rs.a1 * std::sin(x) + rs.b1 * std::cos(x) - 2 * rs.a2 * std::sin(2 * x) + 2 * rs.b2 * std::cos(2 * x);
  };
  double lo = kArc * (nearest - 1), hi = kArc * (nearest + 1), x = kArc * nearest;
  if (!(g(lo) <= 0 && g(hi) >= 0)) return std::nullopt;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double slope = g(x);
    if (slope == 0) break;
    (slope < 0 ? lo : hi) = x;
    const double curve = dg(x);
    double next = curve > 0 ? x - slope / curve : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - x) < 1e-13;
    x = next;
    if (done) break;
  }
  return Eigen::Vector2d(std::cos(x), std::sin(x));
}

}  // namespace

ConvexPolygon::ConvexPolygon(std::vector<Eigen::Vector2d> counter_clockwise) : points(std::move(counter_clockwise)) {
  const std::size_t n = points.size();
  normals.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const Eigen::Vector2d t = points[(e + 1) % n] - points[e];
    normals[e] = Eigen::Vector2d(t.y(), -t.x()).normalized();  // outward: the polygon runs counter-clockwise
  }
}

std::optional<CylinderBoxContact> cylinder_prism_contact(const ConvexPolygon& shape, double half_length,
                                                         std::array<bool, 2> joined,
                                                         double prism_margin, const Eigen::Vector3d& centre,
                                                         const Eigen::Vector3d& axis, double radius,
                                                         double half_height, double cylinder_margin) {
  using Feature = CylinderBoxContact::Feature;
  const std::vector<Eigen::Vector2d>& polygon = shape.points;
  const int n = int(polygon.size());
  if (n < 3) return std::nullopt;
  // The contact from the cylinder core's point `k`, the cores' signed
  // distance and the normal across x: none beyond a free end (GJK
  // decides), +infinity beyond a joined one (the next piece's).
  auto contact = [&](Feature feature, double core_distance, const Eigen::Vector2d& normal,
                     const Eigen::Vector3d& k) -> std::optional<CylinderBoxContact> {
    const int end = k.x() > 0 ? 1 : 0;
    if (!(std::abs(k.x()) <= half_length) && !joined[size_t(end)]) return std::nullopt;
    CylinderBoxContact c;
    c.feature = feature;
    c.distance = std::abs(k.x()) <= half_length ? core_distance - prism_margin - cylinder_margin : INFINITY;
    c.normal = across_x(normal);
    c.on_box = k + (prism_margin - core_distance) * c.normal;
    return c;
  };
  const Eigen::Vector2d centre2 = seen_along_x(centre);

  // The polygon's edges: the one whose plane holds the cylinder furthest
  // beyond it (or least deep) is the only face that can be the contact.
  int best = -1;
  double beyond = -INFINITY;
  Eigen::Vector2d best_normal = Eigen::Vector2d::Zero();
  auto edge_normal = [&](int e) -> const Eigen::Vector2d& { return shape.normals[size_t(e)]; };
  for (int e = 0; e < n; ++e) {
    const Eigen::Vector2d& u = edge_normal(e);
    const double s = cylinder_lowest(across_x(u), centre, axis, radius, half_height) - u.dot(polygon[size_t(e)]);
    if (s > beyond) beyond = s, best = e, best_normal = u;
  }
  {
    // Apart: the cylinder's point furthest towards the face, over the
    // edge. Pressed in: that point is nearer this edge's line than any
    // other's and than the prism's free end (the way out of a convex
    // polygon from a point inside is to its nearest edge line).
    const Eigen::Vector2d& p = polygon[size_t(best)];
    const Eigen::Vector2d t = polygon[size_t((best + 1) % n)] - p;
    const Eigen::Vector3d k = cylinder_support(-across_x(best_normal), centre, axis, radius, half_height);
    const Eigen::Vector2d k2 = seen_along_x(k);
    const double s = best_normal.dot(k2 - p);
    bool taken;
    if (s >= 0) {
      const double along = (k2 - p).dot(t) / t.squaredNorm();
      taken = along >= 0 && along <= 1;
    } else {
      taken = joined[k.x() > 0 ? 1 : 0] || half_length - std::abs(k.x()) >= -s;
      for (int e = 0; e < n && taken; ++e)
        if (e != best && edge_normal(e).dot(polygon[size_t(e)] - k2) < -s) taken = false;
    }
    if (taken)
      if (auto c = contact(Feature::face, s, best_normal, k)) return c;
  }

  // The cylinder's side against the vertex furthest across it: the side's
  // normal across x is x crossed with the axis. Apart, the side's line
  // meets the vertex's foot within the cylinder's length; pressed in, the
  // vertex's line lies inside the core as deep from its ends as from the
  // side.
  int side_vertex = -1;
  double side_beyond = -INFINITY;
  const Eigen::Vector2d axis2 = seen_along_x(axis);
  const double axis2_length = axis2.norm();
  if (axis2_length > 1e-9) {
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector2d u = sign * Eigen::Vector2d(-axis2.y(), axis2.x()) / axis2_length;
      int j = 0;
      const double top = polygon_highest(polygon, u, &j);
      const double t = (polygon[size_t(j)] - centre2).dot(axis2) / (axis2_length * axis2_length);
      const Eigen::Vector3d k = centre - radius * across_x(u) + t * axis;
      const double s = u.dot(seen_along_x(k)) - top;
      if (s > side_beyond) side_beyond = s, side_vertex = j;
      if (!(std::abs(t) <= half_height)) continue;
      if (s >= 0 || (-s <= radius && half_height - std::abs(t) >= -s))
        if (auto c = contact(Feature::edge, s, u, k)) return c;
    }
  }

  // Apart: a rim's point nearest the line of a vertex, certified when the
  // planes across the direction that joins them hold the cores as far
  // apart as the points are. First the vertices of the best face and the
  // side's; where one is not certified, the vertex furthest along its
  // direction is tried next (the closest pair's vertex is the polygon's
  // furthest along the pair's direction); each with the rim of the end
  // towards it first.
  if (std::max(beyond, side_beyond) <= 0) return std::nullopt;  // no plane found between the cores
  const auto uv = across_axis(axis);
  std::array<int, 6> queue{};
  int queued = 0;
  auto enqueue = [&](int j) {
    if (j >= 0 && queued < int(queue.size()) && std::find(queue.begin(), queue.begin() + queued, j) == queue.begin() + queued)
      queue[size_t(queued++)] = j;
  };
  enqueue(best);
  enqueue((best + 1) % n);
  enqueue(side_vertex);
  for (int q = 0; q < queued; ++q) {
    const int j = queue[size_t(q)];
    const Eigen::Vector2d& p = polygon[size_t(j)];
    const Edge line{0, 1, 2, Eigen::Vector3d::Zero(), across_x(p)};
    const double towards = (across_x(p) - centre).dot(axis) >= 0 ? 1.0 : -1.0;
    for (double end : {towards, -towards}) {
      const Eigen::Vector3d rim_centre = centre + end * half_height * axis;
      const std::optional<Eigen::Vector2d> cs = rim_point_nearest_line(rim_across_line(line, rim_centre, radius, uv));
      if (!cs) continue;
      const Eigen::Vector3d k = rim_centre + radius * (cs->x() * uv[0] + cs->y() * uv[1]);
      const Eigen::Vector2d w = seen_along_x(k) - p;
      const double gap = w.norm();
      if (!(gap > 1e-9)) continue;
      const Eigen::Vector2d u = w / gap;
      int top = 0;
      const double lower = cylinder_lowest(across_x(u), centre, axis, radius, half_height) -
                           polygon_highest(polygon, u, &top);
      if (gap - lower <= kCertified) {
        if (auto c = contact(Feature::rim_on_edge, gap, u, k)) return c;
        return std::nullopt;  // the closest pair, beyond the prism's length
      }
      if (end == towards) enqueue(top);
    }
  }
  return std::nullopt;
}

double cylinder_box_separation(const Eigen::Vector3d& box_core, double box_margin, const Eigen::Vector3d& u,
                               const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double radius,
                               double half_height, double cylinder_margin) {
  return cylinder_lowest(u, centre, axis, radius, half_height) - cylinder_margin -
         (box_highest(u, box_core) + box_margin);
}

double cylinder_prism_separation(const ConvexPolygon& polygon, double prism_margin,
                                 const Eigen::Vector2d& u, const Eigen::Vector3d& centre,
                                 const Eigen::Vector3d& axis, double radius, double half_height,
                                 double cylinder_margin) {
  int at = 0;
  return cylinder_lowest(across_x(u), centre, axis, radius, half_height) - cylinder_margin -
         (polygon_highest(polygon.points, u, &at) + prism_margin);
}

std::optional<CylinderBoxContact> cylinder_box_contact(const Eigen::Vector3d& box_core, double box_margin,
                                                       const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                                       double radius, double half_height, double cylinder_margin,
                                                       CylinderBoxStep* last) {
  using Step = CylinderBoxStep;
  auto from = [last](Step step, std::optional<CylinderBoxContact> c) {
    if (last && c) *last = step;
    return c;
  };
  if (last && (*last == Step::rim_x || *last == Step::rim_y || *last == Step::rim_z)) {
    const Edge edge = edge_along(int(*last) - int(Step::rim_x), box_core, centre);
    const double end = end_towards(edge, centre, axis);
    if (auto c = rim_edge_contact(edge, end, box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
      return c;
  }
  if (last && *last == Step::apart)
    if (auto c = apart_contact(box_core, box_margin, centre, axis, radius, half_height, cylinder_margin)) return c;
  if (last && *last == Step::overlap)
    if (auto c = deepest_overlap(box_core, box_margin, centre, axis, radius, half_height, cylinder_margin)) return c;
  bool overlapping = false;  // a point of the cylinder's core seen inside the box's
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
    overlapping = overlapping || ((p - cylinder_margin * towards).cwiseAbs() - box_core).maxCoeff() < 0;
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
    return from(Step::face, c);
  }
  // The edges where the faces turned towards the cylinder's centre meet.
  for (int k = 0; k < 3; ++k)
    if (auto c = edge_contact(edge_along(k, box_core, centre), box_core, box_margin, centre, axis, radius,
                              half_height, cylinder_margin))
      return from(Step::edge, c);
  // Apart: a rim on those edges (the end disk towards the edge's middle;
  // its point nearest the edge inside the box shows the cores overlap),
  // then the features about the nearest vertex.
  for (int k = 0; k < 3 && !overlapping; ++k) {
    const Edge edge = edge_along(k, box_core, centre);
    const double end = end_towards(edge, centre, axis);
    if (auto c = rim_edge_contact(edge, end, box_core, box_margin, centre, axis, radius, half_height,
                                  cylinder_margin, &overlapping))
      return from(Step(int(Step::rim_x) + k), c);
  }
  if (!overlapping)
    if (auto c = apart_contact(box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
      return from(Step::apart, c);
  if (auto c = deepest_overlap(box_core, box_margin, centre, axis, radius, half_height, cylinder_margin))
    return from(Step::overlap, c);
  return from(Step::any, any_feature_contact(box_core, box_margin, centre, axis, radius, half_height, cylinder_margin));
}

}  // namespace derail
