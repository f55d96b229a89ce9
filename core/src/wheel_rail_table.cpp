// Contact tables for WheelRailContact (see wheel_rail.hpp, use_table()).
//
// A wheel's contact with its rail depends on the wheelset's pose only
// through four numbers, in the wheel's own side convention (sigma = +1 on
// the left, -1 on the right, so that both wheels share one table):
//   y    its lateral shift towards its flange (from the centred position),
//   t    sigma * axle.z, the sine of its roll towards it,
//   c    axle.y, the cosine of yaw and roll together,
//   z    the height of its tape circle's centre.
// The grid is over u = y + t r0 / sqrt(1 - t^2) (where the rolled tape
// circle's lowest point lies) and t, at c = 1, so that roll mostly moves
// along the grid instead of across it. Heights enter the gaps additively
// (gap = z - H), so a node holds the height H of the wheel's lowest line's
// top over the rail head (refined between samples, as the scan refines
// its overlaps) with its slopes in u and t, the offsets that give the
// scan's min_gap and flange_gap, and, on a ladder of overlaps p = H - z
// from touch, the scan's own patch there: its wheel coordinate s, contact
// angle, normal and vertical overlap. A step interpolates H as a cubic
// Hermite in u and in t (in flange contact it climbs 3 mm per mm of
// shift), and the patch linearly in (u, t, p).
// The table keeps single-patch contact only. Where a node of a state's
// cell has more patches (tread and flange, two-point contact) or none, or
// the patch jumps between the nodes (its point by more than kMaxJump and
// its angle by more than kMaxJumpAngle), or the state is outside the grid,
// the wheel is scanned instead: the table never blends two contact
// topologies. Yaw (c < 1) shortens the lateral reach of the wheel
// coordinate s: the state is read at the shift that puts the top's point
// where the yawed wheel's is (first order in 1 - c).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

#include "derail/wheel_rail.hpp"

namespace derail {

namespace {
// The grid: the running envelope with room for flange contact and the
// first millimetres of a climb; anything beyond is scanned.
constexpr double kShiftMin = -0.015, kShiftMax = 0.020, kShiftStep = 0.125e-3;  // [m]
constexpr double kRollMax = 0.01, kRollStep = 1e-3;                            // sine of the roll
// The ladder of the top's overlap from touch: rung l at
// kMaxOverlap (l / (kOverlaps - 1))^2, fine where wheels run (a light
// wagon's static overlap is 0.03 mm: rungs 12 um apart there).
constexpr double kMaxOverlap = 0.75e-3;  // [m]
constexpr int kOverlaps = 24;
constexpr double rung_overlap(int l) {
  const double q = double(l) / (kOverlaps - 1);
  return kMaxOverlap * q * q;
}
// A patch is blended over a cell's nodes unless both its point and its
// angle spread over them by more than these (a jump of the contact, not
// the fast but continuous travel of a conformal tread patch, whose point
// moves by 5 mm per mrad of roll near the centre).
constexpr double kMaxJump = 2e-3;        // [m]
constexpr double kMaxJumpAngle = 0.02;   // [rad]
// Beyond this yaw-and-roll (1 - axle.y, ~ 5 deg) the first-order yaw
// correction is not enough: the wheel is scanned.
constexpr double kMaxTilt = 4e-3;
constexpr int kTablePatches = 1;
}  // namespace

struct WheelRailContact::Table {
  // Plain data without initialisers: the storage is allocated untouched
  // (the kernel maps its pages only when a block is filled) and
  // fill_table writes every node of its block before anyone reads it.
  struct Plane {  // per (u, t)
    double height;         // of the lowest line's top, refined between samples
    double slope;          // d height / d u
    double slope_t;        // d height / d t
    double sample_top;     // height minus that of the highest sample (>= 0)
    double flange_height;  // of the flange region's highest sample
    double s_top;          // wheel coordinate of the top
    bool valid, flange_over;
  };
  struct Patch {
    double s, angle, overlap, vertical;
  };
  struct Level {  // per (u, t, p)
    int count;  // patches; -1: more than the table keeps
    Patch patch[kTablePatches];
  };
  int ny = 0, nt = 0;
  // Mutable: filled lazily (below), each block once under its call_once.
  std::unique_ptr<Plane[]> plane;   // [it * ny + iy]
  std::unique_ptr<Level[]> levels;  // [(it * ny + iy) * kOverlaps + ip]
  // Filled lazily, kBlock nodes of a roll row at a time, the first time a
  // state needs them: a run pays only for the part of the envelope it
  // visits. Each block is filled once (call_once: worlds on several
  // threads share the table) from a copy of the element that made it.
  static constexpr int kBlock = 8;
  std::unique_ptr<WheelRailContact> maker;
  std::unique_ptr<std::once_flag[]> filled;
  std::unique_ptr<std::atomic<bool>[]> ready;  // set after a block's call_once: the common path is one load
  int blocks_per_row = 0;
  void ensure(int it, int iy) const {
    const std::size_t b = std::size_t(it * blocks_per_row + iy / kBlock);
    if (ready[b].load(std::memory_order_acquire)) return;
    std::call_once(filled[b], [&] { maker->fill_table(*this, it, iy / kBlock * kBlock); });
    ready[b].store(true, std::memory_order_release);
  }

  struct Cell {
    int index[4];  // plane nodes
    double w[4];
    double fu, ft;
  };
  // The cell around the grid point (u, t); false outside the grid or where
  // a node is not over the rail head.
  bool cell(double u, double t, Cell& c) const {
    const double gu = (u - kShiftMin) / kShiftStep;
    const double gt = (t + kRollMax) / kRollStep;
    if (!(gu >= 0 && gu < double(ny - 1) && gt >= 0 && gt < double(nt - 1))) return false;
    const int iy = int(gu), it = int(gt);
    const double fy = gu - iy, ft = gt - it;
    ensure(it, iy);
    ensure(it, iy + 1);
    ensure(it + 1, iy);
    ensure(it + 1, iy + 1);
    const int base = it * ny + iy;
    c.index[0] = base;
    c.index[1] = base + 1;
    c.index[2] = base + ny;
    c.index[3] = base + ny + 1;
    for (const int k : c.index)
      if (!plane[std::size_t(k)].valid) return false;
    c.fu = fy;
    c.ft = ft;
    c.w[0] = (1 - fy) * (1 - ft);
    c.w[1] = fy * (1 - ft);
    c.w[2] = (1 - fy) * ft;
    c.w[3] = fy * ft;
    return true;
  }
  // The top's height: a cubic Hermite in u on each roll row, then one in
  // t between the rows (with d/dt blended linearly in u).
  static void hermite(double f, double h[4]) {
    const double f2 = f * f, f3 = f2 * f;
    h[0] = 2 * f3 - 3 * f2 + 1;
    h[1] = f3 - 2 * f2 + f;
    h[2] = -2 * f3 + 3 * f2;
    h[3] = f3 - f2;
  }
  double height(const Cell& c) const {
    double hu[4], ht[4];
    hermite(c.fu, hu);
    hermite(c.ft, ht);
    auto row = [&](int a, int b, double& slope_t) {
      const Plane& pa = plane[std::size_t(a)];
      const Plane& pb = plane[std::size_t(b)];
      slope_t = (1 - c.fu) * pa.slope_t + c.fu * pb.slope_t;
      return hu[0] * pa.height + hu[1] * kShiftStep * pa.slope + hu[2] * pb.height + hu[3] * kShiftStep * pb.slope;
    };
    double d0, d1;
    const double h0 = row(c.index[0], c.index[1], d0);
    const double h1 = row(c.index[2], c.index[3], d1);
    return ht[0] * h0 + ht[1] * kRollStep * d0 + ht[2] * h1 + ht[3] * kRollStep * d1;
  }
  double blend(const Cell& c, double Plane::*f) const {
    double out = 0;
    for (int k = 0; k < 4; ++k) out += c.w[k] * (plane[std::size_t(c.index[k])].*f);
    return out;
  }
};

std::shared_ptr<const WheelRailContact::Table> WheelRailContact::build_table() const {
  auto t = std::make_shared<Table>();
  t->ny = int(std::lround((kShiftMax - kShiftMin) / kShiftStep)) + 1;
  t->nt = int(std::lround(2 * kRollMax / kRollStep)) + 1;
  const std::size_t nodes = std::size_t(t->ny * t->nt);
  t->plane = std::make_unique_for_overwrite<Table::Plane[]>(nodes);
  t->levels = std::make_unique_for_overwrite<Table::Level[]>(nodes * kOverlaps);
  t->blocks_per_row = (t->ny + Table::kBlock - 1) / Table::kBlock;
  t->filled = std::make_unique<std::once_flag[]>(std::size_t(t->blocks_per_row * t->nt));
  t->ready = std::make_unique<std::atomic<bool>[]>(std::size_t(t->blocks_per_row * t->nt));
  t->maker = std::make_unique<WheelRailContact>(*this);
  t->maker->table_.reset();
  return t;
}

void WheelRailContact::fill_table(const Table& t, int it, int first) const {
  // Only this block's nodes are written, once, before any reader of them
  // passes its call_once.
  double overlaps[kOverlaps];
  for (int l = 0; l < kOverlaps; ++l) overlaps[l] = rung_overlap(l);
  const double w = wheel_origin_y_[0];
  WheelContact wc[kOverlaps];
  for (int iy = first; iy < std::min(first + Table::kBlock, t.ny); ++iy) {
    // The left wheel rolled so that axle.z = tr and shifted towards its
    // flange (to +y) so that its tape circle's lowest point is u from the
    // centred one's (u = y + tr r0 / root), its centre at height 0.
    const double u = kShiftMin + kShiftStep * iy, tr = -kRollMax + kRollStep * it;
    auto pose = [&](double du, double dt, Vec3& p, Mat3& r) {
      const double ti = tr + dt, c = std::sqrt(1 - ti * ti);
      r << 1, 0, 0, 0, c, -ti, 0, ti, c;
      p = Vec3(0, w + u + du - ti * nominal_radius_ / c - c * w, -ti * w);
    };
    Vec3 p;
    Mat3 r;
    pose(0, 0, p, r);
    Table::Plane& pl = t.plane[std::size_t(it * t.ny + iy)];
    Table::Level* lv = &t.levels[std::size_t((it * t.ny + iy) * kOverlaps)];
    pl = Table::Plane{};  // not valid until its fields are in
    for (int l = 0; l < kOverlaps; ++l) lv[l].count = -1;
    const ScanTop top = scan_levels(p, r, overlaps, kOverlaps, wc);
    const double refined = top.refined_gap;
    if (!std::isfinite(refined)) continue;
    // The slopes of the top's height by central differences (it is
    // interpolated as a cubic in u and in t: in flange contact it climbs
    // by up to 3 mm per mm of shift).
    auto height_at = [&](double du, double dt) {
      Vec3 q;
      Mat3 rq;
      pose(du, dt, q, rq);
      return -scan_levels(q, rq, overlaps, 0, nullptr).refined_gap;
    };
    const double hu = kShiftStep * 1e-2, ht = kRollStep * 1e-2;
    const double slope_u = (height_at(hu, 0) - height_at(-hu, 0)) / (2 * hu);
    const double slope_t = (height_at(0, ht) - height_at(0, -ht)) / (2 * ht);
    if (!std::isfinite(slope_u) || !std::isfinite(slope_t)) continue;
    pl.valid = true;
    pl.height = -refined;
    pl.slope = slope_u;
    pl.slope_t = slope_t;
    pl.sample_top = top.min_gap - refined;
    pl.flange_over = std::isfinite(top.flange_gap);
    pl.flange_height = pl.flange_over ? -top.flange_gap : 0.0;
    pl.s_top = wc[0].patches > 0 ? wc[0].patch[0].wheel_s : 0.0;
    for (int l = 1; l < kOverlaps; ++l) {
      if (wc[l].patches > kTablePatches) continue;
      lv[l].count = wc[l].patches;
      for (int j = 0; j < lv[l].count; ++j) {
        const ContactPatch& cp = wc[l].patch[std::size_t(j)];
        lv[l].patch[j] = {cp.wheel_s, cp.contact_angle, cp.overlap, cp.vertical_overlap};
      }
    }
    // The touch rung: the first rung's single patch with its overlaps at
    // zero (a patch's overlaps grow in proportion to the wheel's, its
    // point and angle as at the first rung). A second patch there may
    // have begun anywhere below it: those states are scanned.
    if (lv[1].count == 1) {
      lv[0] = lv[1];
      lv[0].patch[0].overlap = lv[0].patch[0].vertical = 0;
    }
  }
}

void WheelRailContact::use_table() {
  // One table per profile pair and wheelset and track geometry, shared by
  // every element of the process that has them (a sweep builds it once).
  using Key = std::tuple<std::vector<double>, std::vector<double>, double, double, double, double, double>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const Table>> cache;  // kept: a few MB each
  std::vector<double> rail{rail_.min_y(), rail_.step()};
  for (std::size_t j = 0; j < rail_.size(); ++j) rail.push_back(rail_.value(rail_.min_y() + rail_.step() * double(j)));
  const Key key{sample_w_, rail, sample_s_.front(), sample_step_, rail_origin_y_[0], wheel_origin_y_[0],
                nominal_radius_};
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<const Table>& entry = cache[key];
  if (!entry) entry = build_table();
  table_ = entry;
}

bool WheelRailContact::table_patches(int i, const Vec3& p, const Mat3& rotation, bool want_patches,
                                     WheelContact& wc) const {
  const Table& tb = *table_;
  const double sigma = i == 0 ? 1.0 : -1.0;
  const Vec3 a = rotation.col(1);
  const double c = a.y();
  if (!(1 - c < kMaxTilt)) return false;
  const double tr = sigma * a.z();
  const double root = std::sqrt(1 - tr * tr);
  const double wy = wheel_origin_y_[i];
  const Vec3 base = p + a * wy;
  double y = sigma * (base.y() - wy);  // towards the flange: the left wheel's is at +y
  const double roll_reach = tr * nominal_radius_ / root;
  Table::Cell cell;
  if (!tb.cell(y + roll_reach, tr, cell)) return false;
  if (c != 1) {
    // Yaw: a point of the lowest line lies at rail coordinate
    // e + c (s - t r / root), e the tape circle's, so the level table is
    // read where (s - t r / root) ends at the same place for the top point.
    const double s = tb.blend(cell, &Table::Plane::s_top);
    y += (1 - c) * (s - tr * (nominal_radius_ + wheel_.value(s)) / root);
    if (!tb.cell(y + roll_reach, tr, cell)) return false;
  }
  double over_w = 0, flange = 0;
  for (int k = 0; k < 4; ++k) {
    const Table::Plane& pl = tb.plane[std::size_t(cell.index[k])];
    if (!pl.flange_over) continue;
    over_w += cell.w[k];
    flange += cell.w[k] * pl.flange_height;
  }
  const double z = base.z();
  const double top = tb.height(cell);
  wc.min_gap = z - top + tb.blend(cell, &Table::Plane::sample_top);
  // Where the flange region's edge crosses the head's between the nodes,
  // its gap is blended over the nodes where it lies over the head.
  wc.flange_gap = over_w > 0 ? z - flange / over_w : std::numeric_limits<double>::infinity();
  wc.patches = 0;
  if (!want_patches || !(wc.min_gap < 0)) return true;

  // The overlap ladder: between rungs l and l + 1.
  const double rung = (kOverlaps - 1) * std::sqrt((top - z) / kMaxOverlap);
  const int l = int(rung);
  const double lo_p = rung_overlap(l), hi_p = rung_overlap(l + 1);
  const double fp = (top - z - lo_p) / (hi_p - lo_p);  // linear in the overlap between the rungs
  if (l + 1 >= kOverlaps) return false;
  const Table::Level* lv[8];
  double w8[8];
  for (int k = 0; k < 4; ++k) {
    const std::size_t at = std::size_t(cell.index[k]) * kOverlaps + std::size_t(l);
    lv[2 * k] = &tb.levels[at];
    lv[2 * k + 1] = &tb.levels[at + 1];
    w8[2 * k] = cell.w[k] * (1 - fp);
    w8[2 * k + 1] = cell.w[k] * fp;
  }
  const int count = lv[0]->count;
  if (count <= 0) return false;
  for (const Table::Level* x : lv)
    if (x->count != count) return false;  // a patch appears or goes between the nodes
  const Vec3 ds = -sigma * a;
  const Vec3 up = (Vec3::UnitZ() - a.z() * a) / root;
  const double origin = rail_origin_y_[i];
  for (int j = 0; j < count; ++j) {
    Table::Patch m{0, 0, 0, 0};
    double lo = lv[0]->patch[j].s, hi = lo, alo = lv[0]->patch[j].angle, ahi = alo;
    for (int k = 0; k < 8; ++k) {
      const Table::Patch& q = lv[k]->patch[j];
      lo = std::min(lo, q.s);
      hi = std::max(hi, q.s);
      alo = std::min(alo, q.angle);
      ahi = std::max(ahi, q.angle);
      m.s += w8[k] * q.s;
      m.angle += w8[k] * q.angle;
      m.overlap += w8[k] * q.overlap;
      m.vertical += w8[k] * q.vertical;
    }
    if (hi - lo > kMaxJump && ahi - alo > kMaxJumpAngle) return false;  // the patch jumps between the nodes
    ContactPatch& cp = wc.patch[std::size_t(j)];
    const double s = std::clamp(m.s, sample_s_.front(), sample_s_.back());
    const double r = nominal_radius_ + wheel_.value(s);
    const double sn = sigma * std::sin(m.angle), cs = std::cos(m.angle);
    cp.point = base + ds * s - r * up;
    cp.normal = Vec3(0, -sn, cs);
    cp.tangent_long = Vec3::UnitX();
    cp.tangent_lat = Vec3(0, cs, sn);
    cp.wheel_s = s;
    cp.rail_y = sigma * (origin - cp.point.y());
    cp.contact_angle = m.angle;
    cp.vertical_overlap = m.vertical;
    cp.overlap = m.overlap;
    cp.rolling_radius = r;
  }
  wc.patches = count;
  return true;
}

bool WheelRailContact::table_geometry(int wheel, const Vec3& position, const Mat3& rotation,
                                      WheelContact& out) const {
  out = WheelContact{};
  return table_ && table_patches(wheel, position, rotation, true, out);
}

}  // namespace derail
