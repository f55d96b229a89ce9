// simulation.track_pairs: station: each wheelset's candidates among the held
// track, from its place along the track, and the loose sleepers, handed to
// TrackPairs (track_pairs.hpp) from the narrow phase.
#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace derail {

void World::Impl::process_track_pairs(const btDispatcherInfo& info) {
  using Reach = SeamlessDispatcher::Reach;
  dynamics->united.clear();
  for (std::size_t k = 0; k < wheelsets.size(); ++k) {
    const btRigidBody& body = *rigid[size_t(wheelsets[k].index)];
    btVector3 lo, hi;
    body.getCollisionShape()->getAabb(body.getWorldTransform(), lo, hi);
    // Its extent in the slots' coordinate: x on a straight track; on a
    // curve, its station widened by its box's plan half-diagonal and the
    // box centre's offset from the body (a bound of its extent along the
    // track, as the track window takes it).
    double s_lo = lo.x(), s_hi = hi.x();
    if (curved) {
      const btVector3 half = (hi - lo) / 2, off = (hi + lo) / 2 - body.getWorldTransform().getOrigin();
      const double reach_along = std::hypot(half.x(), half.y()) + std::hypot(off.x(), off.y());
      s_lo = wheelset_station[k] - reach_along;
      s_hi = wheelset_station[k] + reach_along;
    }
    const int mask = wheelset_track_mask(int(k));
    track_candidates.clear();
    for (const PieceIndex& index : pieces) {
      const auto first = std::lower_bound(index.by_x0.begin(), index.by_x0.end(), s_lo - index.longest,
                                          [this](int i, double x) { return track_slots[size_t(i)].x0 < x; });
      for (auto it = first; it != index.by_x0.end() && track_slots[size_t(*it)].x0 <= s_hi; ++it) {
        const TrackSlot& t = track_slots[size_t(*it)];
        if (!t.in_world || t.x1 < s_lo || !(t.group & mask)) continue;
        const btCollisionObject* o = track_objects[size_t(*it)].get();
        const std::array<btVector3, 2>& box = track_boxes[size_t(*it)];
        // Only what can change: a pair that lives (processed even where
        // the boxes part, to free its child algorithms), and an object
        // whose box meets the wheelset's and that can touch it.
        const bool paired = track_pairs->paired(int(k), o);
        if (!TestAabbAgainstAabb2(lo, hi, box[0], box[1])) {
          if (paired) track_candidates.push_back({o, box[0], box[1], true});
          continue;
        }
        const bool may_touch = reach(&body, o) == Reach::may_touch;
        if (may_touch || paired) track_candidates.push_back({o, box[0], box[1], may_touch});
      }
    }
    // Loose sleepers move: their boxes now. A wheelset and one whose boxes
    // meet share an island, as a broadphase pair of theirs would.
    for (const auto& sleeper : loose_sleepers) {
      TrackPairs::Candidate c;
      c.object = sleeper.get();
      sleeper->getCollisionShape()->getAabb(sleeper->getWorldTransform(), c.lo, c.hi);
      if (TestAabbAgainstAabb2(lo, hi, c.lo, c.hi)) dynamics->united.push_back({&body, sleeper.get()});
      track_candidates.push_back(c);
    }
    track_pairs->process(int(k), body, lo, hi, track_candidates, info);
  }
}

}  // namespace derail
