// Wheel and rail profiles: SIMPACK point lists -> single-valued tables.
//
// File conventions (assets/profiles/README.md, checked against the data):
//   wheel (.prw): column 1 = lateral distance from the tape circle, positive
//     towards the flange (flange back near +70 mm); column 2 = radius
//     increase over the nominal rolling radius (flange tip at +28 mm).
//   rail (60E1_1in40.prr): column 1 = lateral position, positive towards the
//     FIELD side (gauge face near -43 mm); column 2 = depth below the top.
// Table conventions (wheel_rail.hpp):
//   wheel: s as in the file, value = radius increase [m].
//   rail:  y = -column 1 (positive towards the GAUGE side), value = -depth,
//          shifted so that the highest point of the head is exactly 0.
// Both are stored as the upper envelope of the polyline on a uniform 0.1 mm
// grid: for the rail that is the head contour a wheel can touch (undercut
// parts of a near-vertical gauge face are hidden below it), for the wheel the
// outermost radius at each s (the part that can touch the rail).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "derail/wheel_rail.hpp"

namespace derail {

namespace {

constexpr double kMm = 1e-3;          // file unit -> m
constexpr double kGridStep = 0.1e-3;  // table resolution [m]
constexpr double kMaxWidth = 0.5;     // [m] widest profile accepted

struct Point {
  double y;
  double z;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("profile '" + path + "': " + what);
}

// Reads a number at `at` after any whitespace, as `std::istream >> double`
// does for the decimal numbers of a profile (from_chars rounds as strtod
// does), and moves `at` past it; false if there is none or it overflows.
bool read_number(const char*& at, const char* end, double& v) {
  while (at < end && std::isspace(static_cast<unsigned char>(*at))) ++at;
  if (at + 1 < end && *at == '+' && *(at + 1) != '-' && *(at + 1) != '+') ++at;
  const auto r = std::from_chars(at, end, v);
  if (r.ec != std::errc()) return false;
  at = r.ptr;
  return true;
}

// Points in file units (mm) between point.begin and point.end.
std::vector<Point> read_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open file");
  std::vector<Point> pts;
  std::string line;
  int line_no = 0;
  bool inside = false;
  bool seen_end = false;
  while (std::getline(in, line)) {
    ++line_no;
    std::string t = trim(line);
    if (t.empty() || t[0] == '!') continue;  // comment (also commented-out points)
    const auto bang = t.find('!');
    if (bang != std::string::npos) t = trim(t.substr(0, bang));  // trailing comment
    if (t == "point.begin") {
      if (inside || !pts.empty()) fail(path, "line " + std::to_string(line_no) + ": second point.begin");
      inside = true;
      continue;
    }
    if (t == "point.end") {
      if (!inside) fail(path, "line " + std::to_string(line_no) + ": point.end without point.begin");
      inside = false;
      seen_end = true;
      continue;
    }
    if (!inside) continue;
    // "y z [weight]": as an istream reads them (a leading '+', any
    // whitespace between), the weight ignored.
    double y = 0, z = 0;
    const char* at = t.data();
    const char* const end = t.data() + t.size();
    const bool read = read_number(at, end, y) && read_number(at, end, z);
    if (!read || !std::isfinite(y) || !std::isfinite(z))
      fail(path, "line " + std::to_string(line_no) + ": expected 'y z' numbers, got '" + t + "'");
    pts.push_back({y, z});
  }
  if (!seen_end) fail(path, inside ? "point.begin without point.end" : "no point.begin/point.end block");
  if (pts.size() < 2) fail(path, "fewer than 2 profile points");
  return pts;
}

// Upper envelope of the polyline through `pts` (metres), sampled on a
// uniform grid from the smallest to the largest y. With `zero_top` the
// values are shifted so that the highest sample is exactly 0.
ProfileTable envelope(const std::string& path, const std::vector<Point>& pts, bool zero_top) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Point& p : pts) {
    lo = std::min(lo, p.y);
    hi = std::max(hi, p.y);
  }
  if (!(hi - lo > 2 * kGridStep)) fail(path, "profile is narrower than the table grid");
  // Wheel and rail profiles span some 150 mm; a wider one is a unit mistake
  // and would ask for an absurd table.
  if (!(hi - lo <= kMaxWidth)) fail(path, "profile is wider than 500 mm");
  // The grid ends exactly on the largest y (the flange back of a wheel, the
  // gauge face of a rail: the ends that matter); it may start up to one
  // step inside the smallest y.
  const std::size_t n = std::size_t(std::floor((hi - lo) / kGridStep + 1e-9)) + 1;
  lo = hi - kGridStep * double(n - 1);
  std::vector<double> v(n, -std::numeric_limits<double>::infinity());
  auto grid_y = [&](std::size_t i) { return lo + kGridStep * double(i); };
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    Point a = pts[k];
    Point b = pts[k + 1];
    if (a.y > b.y) std::swap(a, b);
    if (b.y < lo) continue;  // before the grid's first point
    const double i0 = std::ceil((a.y - lo) / kGridStep - 1e-9);
    const double i1 = std::floor((b.y - lo) / kGridStep + 1e-9);
    for (double fi = std::max(0.0, i0); fi <= i1 && fi < double(n); fi += 1) {
      const std::size_t i = std::size_t(fi);
      const double y = std::clamp(grid_y(i), a.y, b.y);
      const double z = b.y > a.y ? a.z + (b.z - a.z) * (y - a.y) / (b.y - a.y) : std::max(a.z, b.z);
      v[i] = std::max(v[i], z);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) fail(path, "profile polyline has a gap near y = " + std::to_string(grid_y(i) / kMm) + " mm");
  if (zero_top) {
    const double top = *std::max_element(v.begin(), v.end());
    for (double& x : v) x -= top;
  }
  return ProfileTable(std::move(v), lo, kGridStep);
}

}  // namespace

ProfileTable::ProfileTable(std::vector<double> samples, double min_y, double step)
    : samples_(std::move(samples)), min_y_(min_y), step_(step) {
  if (samples_.size() < 2 || !(step_ > 0)) throw std::invalid_argument("ProfileTable: need >= 2 samples and step > 0");
  inv_step_ = 1.0 / step_;
}

ProfileTable read_wheel_profile(const std::string& path) {
  std::vector<Point> pts = read_points(path);
  for (Point& p : pts) p = {p.y * kMm, p.z * kMm};
  return envelope(path, pts, false);
}

ProfileTable read_rail_profile(const std::string& path) {
  std::vector<Point> pts = read_points(path);
  // Flip to "positive towards the gauge side" and "height" (see top); the
  // rail top (highest table sample) is then put exactly at 0.
  for (Point& p : pts) p = {-p.y * kMm, -p.z * kMm};
  return envelope(path, pts, true);
}

}  // namespace derail
