// On-rail wheel-rail contact element (see wheel_rail.hpp for the API).
//
// Method (virtual penetration, per wheel):
//  1. Sample the wheel profile on a ~0.5 mm lateral grid. Each sample is a
//     circle of the wheel (a body of revolution about the axle); its lowest
//     point is centre - r * u, with u the unit vector perpendicular to the
//     axle in the vertical plane that contains the axle. Rails are straight
//     along x, so only the (y, z) of that point matters: the vertical gap to
//     the rail head contour at that y.
//  2. Every contiguous run of negative gaps is a contact patch (tread,
//     flange), split again where the gap inside a run rises between two
//     minima by half the shallower overlap (tread and flange pressed so hard
//     that their overlaps meet are still two contacts). Per patch: the
//     local normal of each overlapping sample from the average of the wheel
//     and rail surface angles there; the patch normal, point and rolling
//     radius as the mean over the samples weighted like the Hertz load
//     (see compute()); normal overlap delta = the largest local vertical
//     overlap * cos(local angle), refined by a parabola between samples.
//  3. Hertz normal force with Hunt-Crossley damping, Kalker linear creep
//     forces, backward Euler on the creep damping for the whole wheelset,
//     saturated (Shen-Hedrick-Elkins) to mu N.
// Track frame: x along the rails, y left, z up, rail tops at z = 0.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "derail/wheel_rail.hpp"
#include "small_lu.hpp"

namespace derail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Wheel 0 is the left wheel (+y), wheel 1 the right (-y).
constexpr double side_sign(int wheel) { return wheel == 0 ? 1.0 : -1.0; }

// Flange back (the wheel's inner face) from the profile: the data ends on
// the rounded corner between the flange and the vertical back face (S1002:
// R 20.5 mm, the point on the face itself is commented out in the file), so
// the face lies where that arc is vertical: fit a circle through three
// points of the last 6 mm and take its extreme s. Falls back to the last
// point when the end is not an arc (e.g. a profile that ends on the face).
double find_flange_back(const ProfileTable& w) {
  const double s0 = w.max_y();
  const double s1 = s0 - 3e-3;
  const double s2 = s0 - 6e-3;
  const double z0 = w.value(s0), z1 = w.value(s1), z2 = w.value(s2);
  const double d = 2 * (s0 * (z1 - z2) + s1 * (z2 - z0) + s2 * (z0 - z1));
  if (std::abs(d) < 1e-15) return s0;
  const double q0 = s0 * s0 + z0 * z0, q1 = s1 * s1 + z1 * z1, q2 = s2 * s2 + z2 * z2;
  const double cs = (q0 * (z1 - z2) + q1 * (z2 - z0) + q2 * (z0 - z1)) / d;
  const double cz = (q0 * (s2 - s1) + q1 * (s0 - s2) + q2 * (s1 - s0)) / d;
  const double r = std::hypot(s0 - cs, z0 - cz);
  const double back = cs + r;
  // Accept only a convex corner that ends within a few mm of the data.
  if (!(back >= s0) || back > s0 + 2e-3 || cz > z0) return s0;
  return back;
}

// Lateral position (rail table coordinate, gauge side positive) of the gauge
// point: the outermost point of the head contour `depth` below the top.
double find_gauge_point(const ProfileTable& rail, double depth) {
  const double step = rail.step();
  double y = rail.max_y();
  double prev_y = y, prev_v = rail.value(y);
  if (prev_v >= -depth) throw std::invalid_argument("rail profile: the gauge face does not reach the gauge-point depth");
  for (y = rail.max_y() - step; y >= rail.min_y(); y -= step) {
    const double v = rail.value(y);
    if (v >= -depth) {  // crossed the gauge depth between y and prev_y
      return y + (prev_y - y) * (v + depth) / (v - prev_v);
    }
    prev_y = y;
    prev_v = v;
  }
  throw std::invalid_argument("rail profile: no gauge point at the gauge-point depth");
}

// Offset (in samples, within [-1, 1]) of the vertex of the parabola through
// the gap at k-1, k, k+1; 0 when it is not a finite convex minimum.
double vertex_offset(const double* gap, int n, int k) {
  if (k <= 0 || k + 1 >= n) return 0;
  const double g0 = gap[k - 1], g1 = gap[k], g2 = gap[k + 1];
  const double curv = g0 - 2 * g1 + g2;
  if (!std::isfinite(g0) || !std::isfinite(g2) || !(curv > 0)) return 0;
  return std::clamp(0.5 * (g0 - g2) / curv, -1.0, 1.0);
}

// Contact patches from the sampled gap: each contiguous run of negative
// gaps, split further where the gap inside a run rises between two minima
// by at least kSplitRatio of the shallower overlap (a tread and a flange
// contact pressed hard enough to overlap in between are still two
// contacts, with their own normals); the split is at the highest sample
// between them. Writes the patches in s order (at most kMaxPatches: the
// deepest are kept) and returns the count.
constexpr double kSplitRatio = 0.5;
constexpr int kMaxMinima = 64;

struct Segment {
  int lo = 0, hi = 0;  // sample range, inclusive
  int deepest = 0;     // sample with the most negative gap
};

void add_segment(const double* gap, Segment* out, int& np, const Segment& sg) {
  if (np < WheelContact::kMaxPatches) {
    out[np++] = sg;
    return;
  }
  int shallow = 0;
  for (int j = 1; j < np; ++j)
    if (gap[out[j].deepest] > gap[out[shallow].deepest]) shallow = j;
  if (gap[sg.deepest] < gap[out[shallow].deepest]) {
    for (int j = shallow; j + 1 < np; ++j) out[j] = out[j + 1];  // keep s order
    out[np - 1] = sg;
  }
}

int find_patches(const double* gap, int begin, int n, Segment* out) {
  int np = 0;
  for (int k = begin; k < n;) {
    if (!(gap[k] < 0)) {
      ++k;
      continue;
    }
    const int a = k;
    while (k < n && gap[k] < 0) ++k;
    const int b = k - 1;  // run [a, b]
    // Local minima of the run, and the highest sample between neighbours.
    int mins[kMaxMinima];
    int hump[kMaxMinima];  // hump[j]: highest sample between mins[j] and mins[j + 1]
    int m = 0;
    int deepest = a;
    bool overflow = false;
    int since = -1;  // highest sample since the last minimum
    for (int j = a; j <= b; ++j) {
      if (gap[j] < gap[deepest]) deepest = j;
      const bool lower_left = j == a || gap[j] < gap[j - 1];
      const bool lower_right = j == b || gap[j] <= gap[j + 1];
      if (lower_left && lower_right) {
        if (m == kMaxMinima) {
          overflow = true;
        } else {
          if (m > 0) hump[m - 1] = since;
          mins[m++] = j;
        }
        since = -1;
      } else if (since < 0 || gap[j] > gap[since]) {
        since = j;
      }
    }
    if (overflow || m <= 1) {
      add_segment(gap, out, np, {a, b, deepest});
      continue;
    }
    // Merge the least prominent neighbours until every separation counts.
    while (m > 1) {
      int worst = -1;
      double worst_rel = kInf;
      for (int j = 0; j + 1 < m; ++j) {
        const double shallow = std::max(gap[mins[j]], gap[mins[j + 1]]);  // < 0
        const double rel = (gap[hump[j]] - shallow) / -shallow;
        if (rel < worst_rel) {
          worst_rel = rel;
          worst = j;
        }
      }
      if (worst_rel >= kSplitRatio) break;
      // Keep the deeper of the pair; the humps around it combine.
      const int j = worst;
      auto higher = [&](int x, int y) { return gap[x] >= gap[y] ? x : y; };
      if (gap[mins[j + 1]] < gap[mins[j]]) {
        if (j > 0) hump[j - 1] = higher(hump[j - 1], hump[j]);
        for (int t = j; t + 1 < m; ++t) mins[t] = mins[t + 1];
        for (int t = j; t + 1 < m - 1; ++t) hump[t] = hump[t + 1];
      } else {
        if (j + 1 < m - 1) hump[j] = higher(hump[j], hump[j + 1]);
        for (int t = j + 1; t + 1 < m; ++t) mins[t] = mins[t + 1];
        for (int t = j + 1; t + 1 < m - 1; ++t) hump[t] = hump[t + 1];
      }
      --m;
    }
    for (int j = 0; j < m; ++j) {
      const int lo = j == 0 ? a : hump[j - 1] + 1;
      const int hi = j + 1 == m ? b : hump[j];
      add_segment(gap, out, np, {lo, hi, mins[j]});
    }
  }
  return np;
}

}  // namespace

// Gap function of one wheel on the sample grid.
struct WheelRailContact::Scan {
  int n = 0;
  double gap[kMaxSamples];
  double rail_y[kMaxSamples];  // rail table coordinate of each lowest point
  // Scratch for the patches: local normal overlap and the normal's angle.
  double depth[kMaxSamples];
  double cos_t[kMaxSamples];
  double sin_t[kMaxSamples];
  bool angles_ready = false;  // cos_t, sin_t hold every sample over the head (the table's ladder)
  Vec3 base;      // tape circle centre, track frame
  Vec3 ds;        // d(circle centre)/ds: the axle direction times -sigma
  Vec3 up;        // u: lowest point = centre - r u
  int k0 = 0, k1 = -1;  // samples over the rail head (outside: gap = +inf)
  double min_gap = kInf;
  double flange_gap = kInf;
  bool valid = false;
};

KalkerCoefficients WheelRailContact::kalker_coefficients(double nu) {
  // Kalker's linear-theory coefficients for a circular contact (a/b = 1),
  // tabulated for nu = 0, 0.25, 0.5 in J. J. Kalker, "Three-dimensional
  // elastic bodies in rolling contact" (Kluwer 1990), Table E3 (also in
  // Iwnicki (ed.), Handbook of Railway Vehicle Dynamics, ch. "Tribology of
  // the wheel-rail contact"):
  //   C11: 3.40  4.12  5.20     C22: 3.40  3.67  3.98     C23: 1.33  1.47  1.63
  // Linear interpolation in nu; nu = 0.28 gives C11 = 4.25, C22 = 3.71, C23 = 1.49.
  static constexpr double nus[3] = {0.0, 0.25, 0.5};
  static constexpr double c11[3] = {3.40, 4.12, 5.20};
  static constexpr double c22[3] = {3.40, 3.67, 3.98};
  static constexpr double c23[3] = {1.33, 1.47, 1.63};
  const double x = std::clamp(nu, 0.0, 0.5);
  const int i = x < nus[1] ? 0 : 1;
  const double f = (x - nus[i]) / (nus[i + 1] - nus[i]);
  auto lerp = [&](const double* c) { return c[i] + (c[i + 1] - c[i]) * f; };
  return {lerp(c11), lerp(c22), lerp(c23)};
}

WheelRailContact::WheelRailContact(const ProfileTable& wheel_profile, const ProfileTable& rail_profile,
                                   const TrackSpec& track, const WheelsetSpec& wheelset,
                                   const ContactSpec& contact, double sample_step)
    : wheel_(wheel_profile),
      rail_(rail_profile),
      nominal_radius_(wheelset.wheel_radius),
      friction_(track.friction),
      contact_(contact) {
  if (wheel_.size() < 2 || rail_.size() < 2) throw std::invalid_argument("WheelRailContact: empty profile");
  if (!(track.gauge > 0) || !(wheelset.wheel_radius > 0) || !(wheelset.back_to_back > 0) ||
      !(contact.youngs_modulus > 0) || !(contact.rail_crown_radius > 0) || !(track.friction >= 0) ||
      !(contact.poisson_ratio >= 0 && contact.poisson_ratio < 0.5) || !(contact.damping >= 0) || !(sample_step > 0))
    throw std::invalid_argument("WheelRailContact: invalid track, wheelset or contact parameters");

  // Rails: gauge points (on the gauge face, 14 mm below the top) `gauge`
  // apart. Rail table y is positive towards the gauge side, i.e. towards
  // the track centre: track y = origin - sigma * y_table.
  const double g = find_gauge_point(rail_, kGaugePointDepth);
  rail_origin_y_[0] = track.gauge / 2 + g;
  rail_origin_y_[1] = -(track.gauge / 2 + g);

  // Wheels: tape circles at +-(back_to_back/2 + flange back to tape circle),
  // flanges towards the track centre: axle y = tape_y - sigma * s.
  flange_back_ = find_flange_back(wheel_);
  wheel_origin_y_[0] = wheelset.back_to_back / 2 + flange_back_;
  wheel_origin_y_[1] = -wheel_origin_y_[0];

  // Wheel samples: the whole profile width at ~sample_step (at most kMaxSamples).
  const double width = wheel_.max_y() - wheel_.min_y();
  int n = int(std::floor(width / sample_step)) + 1;
  n = std::clamp(n, 3, kMaxSamples);
  const double h = width / double(n - 1);
  sample_step_ = h;
  sample_s_.resize(std::size_t(n));
  sample_w_.resize(std::size_t(n));
  sample_dw_.resize(std::size_t(n));
  flange_first_ = n;
  for (int k = 0; k < n; ++k) {
    const double s = std::min(wheel_.min_y() + h * double(k), wheel_.max_y());
    sample_s_[std::size_t(k)] = s;
    sample_w_[std::size_t(k)] = wheel_.value(s);
    sample_dw_[std::size_t(k)] = wheel_.slope(s);
    wheel_min_ = std::min(wheel_min_, sample_w_[std::size_t(k)]);
    wheel_max_ = std::max(wheel_max_, sample_w_[std::size_t(k)]);
  }
  // Flange region: from the first s > 0 where the radius increase reaches
  // kFlangeRegionHeight (found on the 0.1 mm table, then on the samples).
  flange_start_ = kInf;
  for (std::size_t j = 0; j < wheel_.size(); ++j) {
    const double s = wheel_.min_y() + wheel_.step() * double(j);
    if (s > 0 && wheel_.value(s) >= kFlangeRegionHeight) {
      flange_start_ = s;
      break;
    }
  }
  if (!std::isfinite(flange_start_)) throw std::invalid_argument("wheel profile: no flange (radius increase never reaches 10 mm)");
  for (int k = 0; k < n; ++k)
    if (sample_s_[std::size_t(k)] >= flange_start_) {
      flange_first_ = k;
      break;
    }

  // Two steel bodies: E* = E / (2 (1 - nu^2)) (Hertz, identical materials),
  // G = E / (2 (1 + nu)).
  const double nu = contact.poisson_ratio;
  e_star_ = contact.youngs_modulus / (2 * (1 - nu * nu));
  shear_modulus_ = contact.youngs_modulus / (2 * (1 + nu));
  kalker_ = kalker_coefficients(nu);
}

double WheelRailContact::hertz_stiffness(double wheel_radius) const {
  // Equivalent radius of the wheel's rolling radius (longitudinal curvature
  // A = 1/(2 r)) and the rail crown (lateral, B = 1/(2 R)): the circular
  // patch with the same sqrt(AB), Re = 1/(2 sqrt(AB)) = sqrt(r R).
  // Simplification: the wheel's lateral curvature, the ellipse's a/b and the
  // smaller radius of the gauge corner in flange contact are ignored.
  const double re = std::sqrt(wheel_radius * contact_.rail_crown_radius);
  return 4.0 / 3.0 * e_star_ * std::sqrt(re);
}

double WheelRailContact::contact_radius(double normal_force, double wheel_radius) const {
  const double re = std::sqrt(wheel_radius * contact_.rail_crown_radius);
  return std::cbrt(3 * std::max(normal_force, 0.0) * re / (4 * e_star_));
}

void WheelRailContact::scan_wheel(int wheel, const Vec3& position, const Mat3& rotation, Scan& sc) const {
  const double sigma = side_sign(wheel);
  const Vec3 a = rotation.col(1);  // axle direction, track frame
  Vec3 u = Vec3::UnitZ() - a.z() * a;
  const double un = u.norm();
  sc.n = int(sample_s_.size());
  sc.valid = un > 1e-6;  // an upright axle has no lowest line
  sc.k0 = 0;
  sc.k1 = -1;
  sc.min_gap = sc.flange_gap = kInf;
  if (!sc.valid) {
    for (int k = 0; k < sc.n; ++k) sc.gap[k] = kInf;
    return;
  }
  u /= un;
  sc.up = u;
  sc.base = position + a * wheel_origin_y_[wheel];
  sc.ds = -sigma * a;
  const double r0 = nominal_radius_;
  const double origin = rail_origin_y_[wheel];
  // Only y and z of the lowest points are needed for the gap.
  const double by = sc.base.y(), bz = sc.base.z();
  const double dy = sc.ds.y(), dz = sc.ds.z();
  const double uy = u.y(), uz = u.z();
  const double* s = sample_s_.data();
  const double* w = sample_w_.data();
  // Only samples whose lowest point can lie over the rail head need the
  // rail table: qy(s) = by + dy s - (r0 + w(s)) uy, with w within its range.
  int k0 = 0, k1 = sc.n - 1;
  if (std::abs(dy) > 0.1) {
    const double ylo = sigma > 0 ? origin - rail_.max_y() : origin + rail_.min_y();
    const double yhi = sigma > 0 ? origin - rail_.min_y() : origin + rail_.max_y();
    const double rmid = r0 + 0.5 * (wheel_min_ + wheel_max_);
    const double margin = std::abs(uy) * 0.5 * (wheel_max_ - wheel_min_) + 2 * sample_step_;
    double sa = (ylo - margin - by + rmid * uy) / dy;
    double sb = (yhi + margin - by + rmid * uy) / dy;
    if (sa > sb) std::swap(sa, sb);
    const double kf0 = std::floor((sa - s[0]) / sample_step_);
    const double kf1 = std::ceil((sb - s[0]) / sample_step_);
    k0 = int(std::clamp(kf0, 0.0, double(sc.n)));
    k1 = int(std::clamp(kf1, -1.0, double(sc.n - 1)));
  }
  for (int k = 0; k < k0; ++k) sc.gap[k] = kInf;
  for (int k = std::max(k1 + 1, 0); k < sc.n; ++k) sc.gap[k] = kInf;
  sc.k0 = k0;
  sc.k1 = k1;
  double min_gap = kInf, flange_gap = kInf;
  for (int k = k0; k <= k1; ++k) {
    const double r = r0 + w[k];
    const double qy = by + dy * s[k] - r * uy;
    const double qz = bz + dz * s[k] - r * uz;
    const double yr = sigma * (origin - qy);
    sc.rail_y[k] = yr;
    const double g = qz - rail_.value(yr);  // +inf off the rail head
    sc.gap[k] = g;
    min_gap = std::min(min_gap, g);
    if (k >= flange_first_) flange_gap = std::min(flange_gap, g);
  }
  sc.min_gap = min_gap;
  sc.flange_gap = flange_gap;
}

void WheelRailContact::scan_patches(int i, const Vec3& p, const Mat3& rotation, bool want_patches,
                                    WheelContact& wc) const {
  Scan sc;
  scan_wheel(i, p, rotation, sc);
  wc.flange_gap = sc.flange_gap;
  wc.min_gap = sc.min_gap;
  wc.patches = 0;
  if (!want_patches || !(sc.min_gap < 0)) return;  // off the rail: no force, Bullet's business
  patches_from_scan(i, sc, wc);
}

WheelRailContact::ScanTop WheelRailContact::scan_levels(const Vec3& p, const Mat3& rotation, const double* overlaps,
                                                        int count, WheelContact* out) const {
  Scan sc;
  scan_wheel(0, p, rotation, sc);
  if (!std::isfinite(sc.min_gap)) return {sc.min_gap, sc.min_gap, sc.flange_gap};
  // The smallest gap refined between its samples (as the patches refine
  // their overlaps): the vertex of the parabola through the deepest sample
  // and its neighbours.
  int kd = sc.k0;
  for (int k = sc.k0; k <= sc.k1; ++k)
    if (sc.gap[k] < sc.gap[kd]) kd = k;
  double refined = sc.gap[kd];
  if (const double t = vertex_offset(sc.gap, sc.n, kd); t != 0)
    refined -= 0.25 * (sc.gap[kd - 1] - sc.gap[kd + 1]) * t;
  if (count == 0) return {refined, sc.min_gap, sc.flange_gap};
  // The local normals do not depend on the height: once for every rung.
  local_normals(1.0, sc.k0, sc.k1, sc);
  sc.angles_ready = true;
  double shift = 0;  // added to every gap so far
  for (int l = 0; l < count; ++l) {
    WheelContact& wc = out[l];
    wc = WheelContact{};
    // Heights enter the gaps additively: the wheel lowered until its
    // refined smallest gap is -overlaps[l].
    const double d = -overlaps[l] - refined - shift;
    for (int k = sc.k0; k <= sc.k1; ++k) sc.gap[k] += d;
    shift += d;
    wc.min_gap = sc.min_gap + shift;
    wc.flange_gap = sc.flange_gap + shift;
    if (wc.min_gap < 0) patches_from_scan(0, sc, wc);
  }
  return {refined, sc.min_gap, sc.flange_gap};
}

// Normal of each sample in [lo, hi]: the bisector of the wheel's and the
// rail's surface directions there (the mean of the two angles; at a smooth
// minimum of the gap they agree).
void WheelRailContact::local_normals(double sigma, int lo, int hi, Scan& sc) const {
  for (int k = lo; k <= hi; ++k) {
    // Wheel: tangent of its lowest line, d q / d s = ds - w'(s) u,
    // oriented towards +y.
    double ty = sc.ds.y() - sample_dw_[std::size_t(k)] * sc.up.y();
    double tz = sc.ds.z() - sample_dw_[std::size_t(k)] * sc.up.z();
    if (ty < 0) {
      ty = -ty;
      tz = -tz;
    }
    const double iw = 1 / std::sqrt(ty * ty + tz * tz);
    // Rail: dz/dy in track y = table slope * d y_rail / d y = -sigma h'.
    const double m = -sigma * rail_.slope(sc.rail_y[k]);
    const double ir = 1 / std::sqrt(1 + m * m);
    const double by = ty * iw + ir, bz = tz * iw + m * ir;
    const double ib = 1 / std::sqrt(by * by + bz * bz);
    sc.cos_t[k] = by * ib;
    sc.sin_t[k] = bz * ib;
  }
}

void WheelRailContact::patches_from_scan(int i, Scan& sc, WheelContact& wc) const {
  const double sigma = side_sign(i);
  const double origin = rail_origin_y_[i];
  const double r0 = nominal_radius_;
  Segment seg[WheelContact::kMaxPatches];
  const int np = find_patches(sc.gap, sc.k0, sc.k1 + 1, seg);
  wc.patches = np;
  for (int j = 0; j < np; ++j) {
    ContactPatch& cp = wc.patch[std::size_t(j)];
    // The local normal of each overlapping sample, and its local normal
    // overlap d = vertical overlap * cos.
    const int lo = seg[j].lo, hi = seg[j].hi;
    int kmax = seg[j].deepest;
    double dmax = 0, vmax = 0;
    if (!sc.angles_ready) local_normals(sigma, lo, hi, sc);
    for (int k = lo; k <= hi; ++k) {
      const double g = sc.gap[k];
      const double d = g < 0 ? -g * sc.cos_t[k] : 0.0;
      sc.depth[k] = d;
      vmax = std::max(vmax, -g);
      if (d > dmax) {
        dmax = d;
        kmax = k;
      }
    }
    // Patch normal and point: the mean over the samples weighted by
    // d - dmax/2. For a parabolic gap that is exactly the lateral
    // distribution of the Hertz load (the Hertz patch is where the rigid
    // overlap exceeds half its maximum, and the line load is linear in the
    // overlap there), and it is continuous where wheel and rail are nearly
    // conformal (the tread at rest, the flange root against the gauge
    // corner) and the deepest sample jumps along the patch.
    double wsum = 0, ny = 0, nz = 0, ssum = 0;
    for (int k = lo; k <= hi; ++k) {
      const double wgt = sc.depth[k] - 0.5 * dmax;
      if (!(wgt > 0)) continue;
      wsum += wgt;
      ny -= wgt * sc.sin_t[k];  // normal (-sin, cos) in (y, z)
      nz += wgt * sc.cos_t[k];
      ssum += wgt * sample_s_[std::size_t(k)];
    }
    if (!(wsum > 0)) {  // a single touching sample: its own normal
      wsum = 1;
      ny = -sc.sin_t[kmax];
      nz = sc.cos_t[kmax];
      ssum = sample_s_[std::size_t(kmax)];
    }
    // Parabolic refinement of the largest overlap between its neighbours
    // (inside the patch), so it does not ripple with the sample grid.
    if (kmax > lo && kmax < hi) {
      const double d0 = sc.depth[kmax - 1], d1 = sc.depth[kmax], d2 = sc.depth[kmax + 1];
      const double curv = d0 - 2 * d1 + d2;
      if (curv < 0) {
        const double t = std::clamp(0.5 * (d0 - d2) / curv, -1.0, 1.0);
        dmax = std::max(dmax, d1 - 0.25 * (d0 - d2) * t);
      }
    }
    const double nn = std::sqrt(ny * ny + nz * nz);
    const double sn = -ny / nn, cs = nz / nn;  // sin, cos of the tangent angle theta
    // (Clamped: the weighted mean of one edge sample can round past it.)
    const double s = std::clamp(ssum / wsum, sample_s_.front(), sample_s_.back());
    const double w = wheel_.value(s);
    const Vec3 q = sc.base + sc.ds * s - (r0 + w) * sc.up;
    cp.point = q;
    cp.normal = Vec3(0, -sn, cs);           // from the rail into the wheel
    cp.tangent_long = Vec3::UnitX();        // x has no component along n
    cp.tangent_lat = Vec3(0, cs, sn);       // t1 x t2 = n
    cp.wheel_s = s;
    cp.rail_y = sigma * (origin - q.y());
    cp.contact_angle = sigma * std::atan2(sn, cs);  // > 0 when n leans towards the track centre
    cp.vertical_overlap = vmax;
    cp.overlap = dmax;
    cp.rolling_radius = r0 + w;
  }
}

void WheelRailContact::patch_forces(const WheelsetState& st, double speed, double dir, double dt,
                                    ContactPatch& cp) const {
  const Vec3& p = st.position;
  const Vec3& v = st.velocity;
  const Vec3& omega = st.angular_velocity;
  const Vec3& q = cp.point;
  const Vec3& n = cp.normal;
  // Wheel material velocity at the contact, relative to the static rail.
  const Vec3 r = q - p;
  const Vec3 vc = v + omega.cross(r);
  // The overlap changes only with the motion of the wheel's shape: its
  // spin about its own axle moves the surface within itself. (vc would
  // count the rolling of a yawed wheel, about -V psi in y, as approach
  // along the steep flange normal: -V psi sin(angle).)
  const Vec3 axle = st.rotation.col(1);
  cp.overlap_rate = -n.dot(v + (omega - omega.dot(axle) * axle).cross(r));

  // Hertz with Hunt-Crossley damping; a contact cannot pull.
  cp.stiffness = hertz_stiffness(cp.rolling_radius);
  const double delta = std::max(cp.overlap, 0.0);
  // The damper c = 1.5 alpha K delta^1.5 is integrated backward-Euler
  // like the creep (c v / (1 + 2 c dt / m_eff), the 2 for the other
  // wheel landing at the same time): explicit, a wheel landing on its
  // rail after a jump was thrown back up faster than it came down.
  const double elastic = cp.stiffness * delta * std::sqrt(delta);
  const double c_hc = 1.5 * contact_.damping * elastic;
  double damper = c_hc * cp.overlap_rate;
  if (dt > 0 && st.mass > 0 && damper > 0) {
    const Vec3 rn = r.cross(n);
    const double inv_m = 1 / st.mass + rn.dot(st.inv_inertia * rn);
    damper /= 1 + 2 * c_hc * dt * inv_m;
  }
  const double n_force = std::max(0.0, elastic + damper);
  cp.normal_force = n_force;

  // Kalker linear creep (G c^2 C11, G c^2 C22, G c^3 C23) on the Hertz
  // patch radius c = sqrt(ab) of the current normal force.
  cp.creepage_long = vc.dot(cp.tangent_long) / speed;
  cp.creepage_lat = vc.dot(cp.tangent_lat) / speed;
  cp.spin = omega.dot(n) / speed;
  if (n_force > 0) {
    const double c = contact_radius(n_force, cp.rolling_radius);
    const double gc2 = shear_modulus_ * c * c;
    cp.contact_radius = c;
    cp.f11 = gc2 * kalker_.c11;
    cp.f22 = gc2 * kalker_.c22;
    cp.f23 = gc2 * c * kalker_.c23;
    // Force on the wheel opposes its slip; spin about the upward normal
    // (relative to the rail) pushes the wheel to -t2 when rolling to +x
    // (material enters the patch at its front).
    cp.linear_long = -cp.f11 * cp.creepage_long;
    cp.linear_lat = -cp.f22 * cp.creepage_lat - dir * cp.f23 * cp.spin;
    cp.creep_long = cp.linear_long;
    cp.creep_lat = cp.linear_lat;
  }
}

WheelsetContact WheelRailContact::compute(const WheelsetState& st, double dt, std::array<bool, 2> active,
                                          std::array<bool, 2> looked_at) const {
  WheelsetContact out;
  const Vec3& p = st.position;
  // Creepages are normalised by the rolling speed; the floor keeps them
  // finite at standstill (the backward-Euler form below keeps the forces
  // stable there). The spin-induced lateral force depends on the direction
  // in which material passes through the patch, hence `dir`.
  const double speed = std::max(std::abs(st.velocity.x()), kMinRollingSpeed);
  const double dir = st.velocity.x() >= 0 ? 1.0 : -1.0;
  const bool implicit = dt > 0 && st.mass > 0;
  const double mu = friction_;

  for (int i = 0; i < 2; ++i) {
    WheelContact& wc = out.wheel[std::size_t(i)];
    // A wheel handed over to Bullet collision keeps its gaps (for the
    // hand-back decision) but gets no force from this element.
    const bool want = active[std::size_t(i)];
    if (!want && !looked_at[std::size_t(i)]) {
      wc.min_gap = wc.flange_gap = kInf;
      continue;
    }
    if (table_ && table_patches(i, p, st.rotation, want, wc)) {
      ++table_hits_;
    } else {
      if (table_) ++table_misses_;
      scan_patches(i, p, st.rotation, want, wc);
    }
    if (wc.patches == 0) continue;
    wc.in_contact = true;
    double best_n = -1;
    double best_overlap = -1;
    for (int j = 0; j < wc.patches; ++j) {
      ContactPatch& cp = wc.patch[std::size_t(j)];
      patch_forces(st, speed, dir, dt, cp);
      if (cp.normal_force > best_n) {
        best_n = cp.normal_force;
        wc.contact_angle = cp.contact_angle;
      }
      if (cp.overlap > best_overlap) {
        best_overlap = cp.overlap;
        wc.penetration = cp.overlap;
        wc.point = cp.point;
      }
    }
  }

  if (implicit) implicit_creep(st, speed, dt, out);

  for (WheelContact& wc : out.wheel) {
    for (int j = 0; j < wc.patches; ++j) {
      ContactPatch& cp = wc.patch[std::size_t(j)];
      const double n_force = cp.normal_force;
      double f1 = cp.creep_long, f2 = cp.creep_lat;
      // Shen-Hedrick-Elkins saturation of the resultant to mu N:
      // F = mu N (u - u^2/3 + u^3/27), u = |F_lin| / (mu N) < 3, else mu N.
      const double lin = std::hypot(f1, f2);
      if (lin > 0) {
        const double limit = mu * n_force;
        double res = limit;
        const double x = lin / limit;
        if (x < 3) res = limit * (x - x * x / 3 + x * x * x / 27);
        const double scale = limit > 0 ? res / lin : 0.0;
        f1 *= scale;
        f2 *= scale;
      }
      cp.creep_long = f1;
      cp.creep_lat = f2;
      cp.force = n_force * cp.normal + f1 * cp.tangent_long + f2 * cp.tangent_lat;
      wc.force += cp.force;
      wc.normal_force += n_force;
      out.torque += (cp.point - p).cross(cp.force);
    }
    wc.vertical_force = wc.force.z();
    wc.lateral_force = wc.force.y();
    out.force += wc.force;
  }
  return out;
}

void WheelRailContact::implicit_creep(const WheelsetState& st, double speed, double dt,
                                      WheelsetContact& out) const {
  // Linear creep is a damper of coefficient c = f / V on the slip velocity
  // J x (J = [t, r x t], x = (v, omega)). Backward Euler takes the slip at
  // the end of the step, v_slip + dt A F with the wheelset's mobility
  // A = J M^-1 J^T, so F = F_lin - C dt A F, i.e.
  //   (I + dt C A) F = F_lin.
  // For a single contact direction this is F = F_lin / (1 + c dt / m_eff),
  // 1 / m_eff = 1/m + (r x t) . I^-1 (r x t). Solving all patches of the
  // wheelset together matters: two or more contacts pulling the same way
  // (both treads laterally, tread + flange longitudinally) would each cancel
  // the slip on their own and together overshoot it, which at c dt / m_eff
  // >> 1 (low speed) is marginally stable for two and unstable for three.
  // The spin term is kept in F_lin (scaled by the same system). dt -> 0
  // gives Kalker's forces exactly.
  constexpr int kMax = 2 * 2 * WheelContact::kMaxPatches;
  Vec3 dirs[kMax];
  Vec3 arms[kMax];  // r x t
  double damp[kMax];
  double* target[kMax];
  int m = 0;
  for (WheelContact& wc : out.wheel)
    for (int j = 0; j < wc.patches; ++j) {
      ContactPatch& cp = wc.patch[std::size_t(j)];
      if (!(cp.normal_force > 0)) continue;
      const Vec3 r = cp.point - st.position;
      dirs[m] = cp.tangent_long;
      arms[m] = r.cross(cp.tangent_long);
      damp[m] = cp.f11 / speed;
      target[m++] = &cp.creep_long;
      dirs[m] = cp.tangent_lat;
      arms[m] = r.cross(cp.tangent_lat);
      damp[m] = cp.f22 / speed;
      target[m++] = &cp.creep_lat;
    }
  if (m == 0) return;
  const double inv_mass = 1.0 / st.mass;
  double sys[kMax * kMax];  // column-major, leading dimension m
  double f[kMax];
  for (int a = 0; a < m; ++a) {
    const Vec3 ia = st.inv_inertia * arms[a];
    for (int b = 0; b < m; ++b) {
      const double mobility = inv_mass * dirs[a].dot(dirs[b]) + ia.dot(arms[b]);
      sys[a + b * m] = (a == b ? 1.0 : 0.0) + dt * damp[a] * mobility;
    }
    f[a] = *target[a];
  }
  if (m <= kSmallLuMax) {
    small_lu_solve(sys, m, m, f);  // Eigen's PartialPivLU, bit for bit (small_lu.hpp)
  } else {
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMax, kMax>;
    using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMax, 1>;
    const Vec x = Eigen::PartialPivLU<Mat>(Eigen::Map<const Mat>(sys, m, m)).solve(Eigen::Map<const Vec>(f, m));
    for (int a = 0; a < m; ++a) f[a] = x(a);
  }
  for (int a = 0; a < m; ++a) *target[a] = f[a];
}

double WheelRailContact::level_vertical_force(double z) const {
  WheelsetState st;
  st.position = Vec3(0, 0, z);
  st.rotation = Mat3::Identity();
  st.velocity = Vec3::Zero();
  st.angular_velocity = Vec3::Zero();
  st.mass = 0;
  st.inv_inertia = Mat3::Zero();
  return compute(st, 0).force.z();
}

double WheelRailContact::equilibrium_height(double load) const {
  // Vertical gaps of a level wheelset shift one-to-one with its height, so
  // the height at first touch is exact; below it the force rises
  // monotonically (Hertz), so bisection is safe.
  Scan sc;
  double min_gap = kInf;
  for (int i = 0; i < 2; ++i) {
    scan_wheel(i, Vec3(0, 0, nominal_radius_), Mat3::Identity(), sc);
    min_gap = std::min(min_gap, sc.min_gap);
  }
  if (!std::isfinite(min_gap)) throw std::logic_error("equilibrium_height: wheels are not above the rails");
  const double touch = nominal_radius_ - min_gap;
  if (!(load > 0)) return touch;
  double hi = touch;          // force 0 <= load
  double lo = touch - 1e-3;   // deeper until the force exceeds the load
  while (level_vertical_force(lo) < load) {
    lo -= (touch - lo);
    if (touch - lo > 0.05) throw std::logic_error("equilibrium_height: load not reached");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (level_vertical_force(mid) < load ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double WheelRailContact::flangeway_clearance() const {
  // Left wheel, wheelset shifted to the left by y: the flange touches when
  // the smallest gap of the flange region reaches the smallest gap of the
  // tread (the wheel resting on its tread). Coarse steps find the first
  // touch, bisection refines it.
  Scan sc;
  auto margin = [&](double y) {
    scan_wheel(0, Vec3(0, y, nominal_radius_), Mat3::Identity(), sc);
    double tread = kInf;
    for (int k = 0; k < flange_first_; ++k) tread = std::min(tread, sc.gap[k]);
    return sc.flange_gap - tread;
  };
  double lo = 0, hi = 0;
  if (!(margin(0) > 0)) return 0;
  for (double y = 0.5e-3; y <= 0.05; y += 0.5e-3) {
    if (!(margin(y) > 0)) {
      hi = y;
      break;
    }
    lo = y;
  }
  if (hi == 0) throw std::logic_error("flangeway_clearance: flange never touches");
  for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (margin(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double WheelRailContact::rolling_radius(int wheel, double lateral_shift) const {
  if (wheel != 0 && wheel != 1) throw std::out_of_range("rolling_radius: wheel must be 0 or 1");
  Scan sc;
  scan_wheel(wheel, Vec3(0, lateral_shift, nominal_radius_), Mat3::Identity(), sc);
  int kd = -1;
  for (int k = 0; k < sc.n; ++k)
    if (std::isfinite(sc.gap[k]) && (kd < 0 || sc.gap[k] < sc.gap[kd])) kd = k;
  if (kd < 0) throw std::logic_error("rolling_radius: wheel is not above its rail");
  const double s = sample_s_[std::size_t(kd)] + vertex_offset(sc.gap, sc.n, kd) * sample_step_;
  return nominal_radius_ + wheel_.value(s);
}

}  // namespace derail
