// Static track objects in Bullet's world only near a moving body.
//
// Bullet visits every collision object in its world on every step (bounding
// boxes, simulation islands, activation), static or not: on the 100 m test
// track the ~4000 sleepers, clamps and rail pieces cost the straight-running
// wagon some 15 % of its step, and a 2 km track would cost twenty times
// that. So a track object is in the world only while it lies within a
// margin of some moving body (vehicle bodies and broken sleepers); the
// window is updated every kTrackWindowEvery steps, with the margin covering
// what a body can travel meanwhile. An object far from every body has no
// contact to lose: leaving the world changes nothing but the cost.
#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace derail {
namespace {

constexpr long kTrackWindowEvery = 20;     // steps between updates
constexpr double kTrackWindowMargin = 3.0; // [m] beyond a body's bounding box, plus its travel

struct Span {
  double lo, hi;
};

}  // namespace

void World::Impl::add_track_object(std::unique_ptr<TrackObject> obj, int grp,
                                   std::optional<std::array<double, 2>> stations, std::optional<double> top) {
  if (top) obj->top = *top + gContactBreakingThreshold;
  btVector3 lo, hi;
  obj->getCollisionShape()->getAabb(obj->getWorldTransform(), lo, hi);
  if (stations) track_slots.push_back({(*stations)[0], (*stations)[1], grp, false, false});
  else track_slots.push_back({lo.x(), hi.x(), grp, false, false});
  track_objects.push_back(std::move(obj));
}

void World::Impl::index_track_objects() {
  track_by_x0.resize(track_objects.size());
  for (std::size_t i = 0; i < track_by_x0.size(); ++i) track_by_x0[i] = int(i);
  std::sort(track_by_x0.begin(), track_by_x0.end(), [this](int a, int b) {
    const double xa = track_slots[size_t(a)].x0, xb = track_slots[size_t(b)].x0;
    return xa < xb || (xa == xb && a < b);
  });
  longest_track_piece = 0;
  for (const TrackSlot& t : track_slots) longest_track_piece = std::max(longest_track_piece, t.x1 - t.x0);
  // track_pairs: station: held track objects never move, so their boxes
  // once, and the short and the long pieces each by x0.
  track_boxes.resize(track_objects.size());
  for (std::size_t i = 0; i < track_objects.size(); ++i) {
    const btCollisionObject& o = *track_objects[i];
    o.getCollisionShape()->getAabb(o.getWorldTransform(), track_boxes[i][0], track_boxes[i][1]);
  }
  for (int k : track_by_x0) {
    const TrackSlot& t = track_slots[size_t(k)];
    PieceIndex& index = pieces[t.x1 - t.x0 <= kShortPiece ? 0 : 1];
    index.by_x0.push_back(k);
    index.longest = std::max(index.longest, t.x1 - t.x0);
  }
}

void World::Impl::update_track_window() {
  if (steps % kTrackWindowEvery != 0) return;
  // Where the moving bodies are, each widened by the margin and by twice
  // what it can travel before the next update.
  const double interval = double(kTrackWindowEvery) * dt;
  std::vector<Span> spans;
  auto cover = [&](const btRigidBody& b, double* station) {
    btVector3 lo, hi;
    b.getCollisionShape()->getAabb(b.getWorldTransform(), lo, hi);
    if (!curved) {
      const double m = kTrackWindowMargin + 2 * std::abs(b.getLinearVelocity().x()) * interval;
      spans.push_back({lo.x() - m, hi.x() + m});
      return;
    }
    // On a curve: the station of the box's centre, widened by its plan
    // half-diagonal (a bound of its extent along the track).
    const btVector3 mid = (lo + hi) / 2, half = (hi - lo) / 2;
    double s = station ? *station : -1.0;
    s = alignment.project(to_eigen(mid), s).s;
    if (station) *station = s;
    const double m = kTrackWindowMargin + 2 * b.getLinearVelocity().length() * interval +
                     std::hypot(half.x(), half.y());
    spans.push_back({s - m, s + m});
  };
  if (curved) body_station.resize(rigid.size(), -1.0);
  for (size_t i = 0; i < rigid.size(); ++i) cover(*rigid[i], curved ? &body_station[i] : nullptr);
  for (const auto& b : loose_sleepers) cover(*b, nullptr);
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.lo < b.lo; });

  // The objects those spans reach, as positions in track_by_x0, ascending.
  std::vector<int> wanted;
  for (std::size_t i = 0; i < spans.size();) {
    Span s = spans[i++];
    while (i < spans.size() && spans[i].lo <= s.hi) s.hi = std::max(s.hi, spans[i++].hi);
    const auto first = std::lower_bound(track_by_x0.begin(), track_by_x0.end(), s.lo - longest_track_piece,
                                        [this](int k, double x) { return track_slots[size_t(k)].x0 < x; });
    for (auto it = first; it != track_by_x0.end() && track_slots[size_t(*it)].x0 <= s.hi; ++it) {
      const TrackSlot& t = track_slots[size_t(*it)];
      if (t.x1 >= s.lo && !t.retired) wanted.push_back(int(it - track_by_x0.begin()));
    }
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());

  // Out with what is no longer wanted, in with what is new, both in order.
  std::vector<int> leaving, entering;
  std::set_difference(track_in_world.begin(), track_in_world.end(), wanted.begin(), wanted.end(),
                      std::back_inserter(leaving));
  std::set_difference(wanted.begin(), wanted.end(), track_in_world.begin(), track_in_world.end(),
                      std::back_inserter(entering));
  for (int pos : leaving) {
    const int k = track_by_x0[size_t(pos)];
    dynamics->removeCollisionObject(track_objects[size_t(k)].get());
    track_slots[size_t(k)].in_world = false;
  }
  for (int pos : entering) {
    const int k = track_by_x0[size_t(pos)];
    TrackSlot& t = track_slots[size_t(k)];
    dynamics->addCollisionObject(track_objects[size_t(k)].get(), t.group, group::mask_of(t.group));
    t.in_world = true;
  }
  if (!leaving.empty() || !entering.empty()) ++track_epoch;
  track_in_world = std::move(wanted);
}

}  // namespace derail
