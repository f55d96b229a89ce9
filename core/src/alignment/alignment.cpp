#include "alignment.hpp"

#include <algorithm>
#include <cmath>

#include "derail/alignment_plan.hpp"

namespace derail::alignment {
namespace {

// The centre line is integrated from node to node by 5-point Gauss-Legendre
// on the heading (a quadratic in s on a transition): over 2 m of a curve of
// 100 m radius its error is below 1e-15 m.
constexpr double kNodeSpacing = 2.0;  // [m]
constexpr double kGaussX[5] = {-0.906179845938664, -0.5384693101056831, 0.0, 0.5384693101056831, 0.906179845938664};
constexpr double kGaussW[5] = {0.23692688505618908, 0.47862867049936647, 0.5688888888888889, 0.47862867049936647,
                               0.23692688505618908};

std::string segment_name(int i) { return "segment " + std::to_string(i + 1); }

}  // namespace

Alignment::Alignment(const std::vector<SegmentSpec>& segments) {
  using Kind = SegmentSpec::Kind;
  const int n = int(segments.size());
  // The curvature and (signed) cant each segment holds, transitions aside.
  auto held = [&](int i, double& k, double& cant) {
    k = 0, cant = 0;
    if (i < 0 || i >= n || segments[size_t(i)].kind != Kind::curve) return;
    const SegmentSpec& c = segments[size_t(i)];
    const double side = c.left ? 1.0 : -1.0;
    k = side / c.radius;
    cant = side * c.cant;  // a left curve raises the right rail: roll > 0
  };
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const SegmentSpec& g = segments[size_t(i)];
    if (!(g.length > 0)) throw AlignmentError(i, segment_name(i) + ": length must be > 0");
    Piece p{s, g.length, 0, 0, 0, 0, 0};
    if (g.kind == Kind::curve) {
      if (!(g.radius > 0)) throw AlignmentError(i, segment_name(i) + ": radius must be > 0");
      if (!(g.cant >= 0 && g.cant <= kMaxCant))
        throw AlignmentError(i, segment_name(i) + ": cant must lie within 0 .. 200 mm");
      held(i, p.k0, p.cant0);
      p.k1 = p.k0, p.cant1 = p.cant0;
    } else if (g.kind == Kind::transition) {
      const bool before_transition = i > 0 && segments[size_t(i - 1)].kind == Kind::transition;
      const bool after_transition = i + 1 < n && segments[size_t(i + 1)].kind == Kind::transition;
      if (before_transition || after_transition)
        throw AlignmentError(i, segment_name(i) + ": a transition must lie between two other segments (or an end)");
      held(i - 1, p.k0, p.cant0);
      held(i + 1, p.k1, p.cant1);
    }
    // Without a transition the curvature may jump (as on low-speed
    // track), the cant may not: a rail cannot step up.
    if (!pieces_.empty() && g.kind != Kind::transition && pieces_.back().cant1 != p.cant0)
      throw AlignmentError(i, segment_name(i) + ": its cant differs from the segment before it (expected a transition between them)");
    if (!pieces_.empty()) {
      const Piece& b = pieces_.back();
      p.heading0 = b.heading0 + b.k0 * b.length + (b.k1 - b.k0) * b.length / 2;
    }
    pieces_.push_back(p);
    s += g.length;
  }
  length_ = s;

  // Nodes every kNodeSpacing (and at every segment's start and end).
  nodes_.push_back({0, 0, 0, 0});
  for (Piece& p : pieces_) {
    p.start = Eigen::Vector2d(nodes_.back().x, nodes_.back().y);
    p.tangent0 = Eigen::Vector2d(std::cos(p.heading0), std::sin(p.heading0));
    if (p.constant() && p.k0 != 0) p.centre = p.start + Eigen::Vector2d(-p.tangent0.y(), p.tangent0.x()) / p.k0;
    if (p.cant0 == p.cant1) {
      const double roll = std::asin(p.cant0 / kCantBase);
      p.cos_roll = std::cos(roll), p.sin_roll = std::sin(roll);
    }
    const int steps = std::max(1, int(std::ceil(p.length / kNodeSpacing)));
    for (int k = 1; k <= steps; ++k) {
      const Node& a = nodes_.back();
      const double b = p.s0 + p.length * k / steps;
      const Eigen::Vector2d d = advance(p, a.s, b);
      nodes_.push_back({b, a.x + d.x(), a.y + d.y(), heading_at(p, b)});
    }
  }
}

Alignment Alignment::straight(double length) {
  SegmentSpec s;
  s.length = length;
  return Alignment({s});
}

int Alignment::piece_at(double s) const {
  // The last piece starting at or before s.
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                                   [](double v, const Piece& p) { return v < p.s0; });
  return std::max(0, int(it - pieces_.begin()) - 1);
}

Eigen::Vector2d Alignment::advance(const Piece& p, double from, double to) {
  const double h = (to - from) / 2, mid = (to + from) / 2;
  if (p.k0 == p.k1) {
    // A chord of constant curvature k: 2 sin(k h) / k along the mid heading.
    const double th = heading_at(p, mid), k = p.k0;
    const double chord = k == 0 ? 2 * h : 2 * std::sin(k * h) / k;
    return chord * Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  Eigen::Vector2d d(0, 0);
  for (int q = 0; q < 5; ++q) {
    const double th = heading_at(p, mid + h * kGaussX[q]);
    d += kGaussW[q] * Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  return h * d;
}

double Alignment::heading_at(const Piece& p, double s) {
  const double u = std::clamp(s - p.s0, 0.0, p.length);
  return p.heading0 + p.k0 * u + (p.k1 - p.k0) * u * u / (2 * p.length);
}

Alignment::Plan Alignment::plan_at(double s) const {
  const int i = piece_at(s);
  const Piece& p = pieces_[size_t(i)];
  if (p.constant()) {
    if (p.k0 == 0) return {p.start + (s - p.s0) * p.tangent0, p.tangent0, p.heading0, 0.0, i};
    // On the circle about its centre.
    const double h = heading_at(p, s);
    const Eigen::Vector2d t(std::cos(h), std::sin(h));
    return {p.centre + Eigen::Vector2d(t.y(), -t.x()) / p.k0, t, h, p.k0, i};
  }
  // Integrate from the node at or before s.
  auto it = std::upper_bound(nodes_.begin(), nodes_.end(), s, [](double v, const Node& n) { return v < n.s; });
  const Node& a = *(it == nodes_.begin() ? it : it - 1);
  const Eigen::Vector2d d = advance(p, a.s, s);
  const double u = (s - p.s0) / p.length;
  const double h = heading_at(p, s);
  return {Eigen::Vector2d(a.x + d.x(), a.y + d.y()), Eigen::Vector2d(std::cos(h), std::sin(h)), h,
          p.k0 + (p.k1 - p.k0) * u, i};
}

Frame Alignment::at(double s) const {
  Frame f;
  if (pieces_.empty()) {
    f.origin = Eigen::Vector3d(s, 0, 0);
    f.axes.setIdentity();
    return f;
  }
  const double sc = std::clamp(s, 0.0, length_);
  const Plan plan = plan_at(sc);
  const Piece& p = pieces_[size_t(plan.piece)];
  const double u = (sc - p.s0) / p.length;
  f.heading = plan.heading;
  f.curvature = plan.curvature;
  const double cant = p.cant0 + (p.cant1 - p.cant0) * u;
  f.cant = std::abs(cant);
  f.roll = std::asin(cant / kCantBase);
  const Eigen::Vector3d t(plan.tangent.x(), plan.tangent.y(), 0);
  const Eigen::Vector3d n(-t.y(), t.x(), 0);  // left, in plan
  const Eigen::Vector3d up(0, 0, 1);
  const bool ramped = p.cant0 != p.cant1;
  const double cr = ramped ? std::cos(f.roll) : p.cos_roll, sr = ramped ? std::sin(f.roll) : p.sin_roll;
  f.axes.col(0) = t;
  // Turned about the tangent by -roll: the right rail (at -y) rises.
  f.axes.col(1) = cr * n - sr * up;
  f.axes.col(2) = sr * n + cr * up;
  f.origin = Eigen::Vector3d(plan.point.x(), plan.point.y(), 0) + (s - sc) * t;  // beyond an end: along its tangent
  return f;
}

Station Alignment::project(const Eigen::Vector3d& p, double hint) const {
  double s = hint;
  if (!(s >= 0)) {
    // The nearest node in plan.
    double best = INFINITY;
    for (const Node& n : nodes_) {
      const double d = (p.x() - n.x) * (p.x() - n.x) + (p.y() - n.y) * (p.y() - n.y);
      if (d < best) best = d, s = n.s;
    }
  }
  // On a straight or a curve, in closed form when the foot lies on the
  // same piece as the start.
  bool solved = pieces_.empty();
  if (!solved) {
    const Piece& q = pieces_[size_t(piece_at(std::clamp(s, 0.0, length_)))];
    if (q.constant()) {
      const Eigen::Vector2d d = p.head<2>() - (q.k0 == 0 ? q.start : q.centre);
      double foot = q.s0 + d.dot(q.tangent0);
      if (q.k0 != 0) {
        // The heading whose radius points at p: (p - centre) is (sin h, -cos h) / k.
        const double towards = std::atan2(d.y(), d.x()) + (q.k0 > 0 ? M_PI / 2 : -M_PI / 2);
        const double near = heading_at(q, std::clamp(s, q.s0, q.s0 + q.length));
        const double h = near + std::remainder(towards - near, 2 * M_PI);
        foot = q.s0 + (h - q.heading0) / q.k0;
      }
      if (foot >= q.s0 && foot <= q.s0 + q.length) s = foot, solved = true;
    }
  }
  // Else Newton on (p - c(s)) . t(s) = 0 in plan; its derivative is
  // -(1 - kappa (p - c) . n). In plan only: the frame once, at the end.
  for (int i = 0; i < 20 && !solved; ++i) {
    const double sc = std::clamp(s, 0.0, length_);
    const Plan plan = plan_at(sc);
    const Eigen::Vector2d t = plan.tangent, n(-t.y(), t.x());
    const Eigen::Vector2d c = plan.point + (s - sc) * t;  // beyond an end: along its tangent
    const Eigen::Vector2d d(p.x() - c.x(), p.y() - c.y());
    const double step = d.dot(t) / std::max(0.1, 1 - (s == sc ? plan.curvature : 0.0) * d.dot(n));
    s += step;
    if (std::abs(step) < 1e-12) break;
  }
  if (pieces_.empty()) s = p.x();
  const Frame f = at(s);
  const Eigen::Vector3d local = f.axes.transpose() * (p - f.origin);
  return {s, local.y(), local.z()};
}

std::vector<SegmentSpec> segments_of(const std::vector<AlignmentSegmentSpec>& spec) {
  std::vector<SegmentSpec> out;
  for (const AlignmentSegmentSpec& a : spec) {
    SegmentSpec g;
    g.kind = a.type == "curve" ? SegmentSpec::Kind::curve
             : a.type == "transition" ? SegmentSpec::Kind::transition
                                      : SegmentSpec::Kind::straight;
    g.length = a.length;
    g.radius = a.radius;
    g.left = a.direction == "left";
    g.cant = a.cant;
    out.push_back(g);
  }
  return out;
}

double balancing_speed(double radius, double cant, double g) { return std::sqrt(g * radius * cant / kCantBase); }

double cant_deficiency(double radius, double cant, double v, double g) {
  return kCantBase * v * v / (g * radius) - cant;
}

double unbalanced_acceleration(double radius, double cant, double v, double g) {
  const double phi = std::asin(cant / kCantBase);
  return v * v / radius * std::cos(phi) - g * std::sin(phi);
}

double overturning_speed(double radius, double cant, double cg_height, double g) {
  const double t = std::tan(std::asin(cant / kCantBase)), half = kCantBase / 2;
  return std::sqrt(g * radius * (half + cg_height * t) / (cg_height - half * t));
}

double nadal_limit(double flange_angle, double friction) {
  const double t = std::tan(flange_angle);
  return (t - friction) / (1 + friction * t);
}

}  // namespace derail::alignment

namespace derail {

std::vector<AlignmentSample> sample_alignment(const std::vector<AlignmentSegmentSpec>& segments, double spacing) {
  std::vector<AlignmentSample> out;
  if (segments.empty() || !(spacing > 0)) return out;
  const alignment::Alignment line(alignment::segments_of(segments));
  const long n = std::max(1L, long(std::ceil(line.length() / spacing - 1e-9)));
  for (long i = 0; i <= n; ++i) {
    const double s = std::min(line.length(), double(i) * spacing);
    const alignment::Frame f = line.at(s);
    out.push_back({s, f.origin.x(), f.origin.y(), f.curvature, f.cant});
  }
  return out;
}

}  // namespace derail
