// simulation.track_pairs: station: each station body's candidates (the
// wheelsets', the frames', the car bodies') among the held track, from its
// place along the track, and the loose sleepers, handed to TrackPairs
// (track_pairs.hpp) from the narrow phase.
#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace derail {

void World::Impl::process_track_pairs(const btDispatcherInfo& info) {
  using Reach = SeamlessDispatcher::Reach;
  dynamics->united.clear();
  // Loose sleepers move: their boxes of this step, once for every body.
  loose_boxes.resize(loose_sleepers.size());
  for (std::size_t i = 0; i < loose_sleepers.size(); ++i) {
    TrackPairs::Candidate& c = loose_boxes[i];
    c.object = loose_sleepers[i].get();
    c.object->getCollisionShape()->getAabb(c.object->getWorldTransform(), c.lo, c.hi);
  }
  for (std::size_t k = 0; k < station_bodies.size(); ++k) {
    const bool wheelset = k < wheelsets.size();
    const btRigidBody& body = *rigid[size_t(station_bodies[k].body)];
    btVector3 lo, hi;
    body.getCollisionShape()->getAabb(body.getWorldTransform(), lo, hi);
    // Its extent in the slots' coordinate: x on a straight track; on a
    // curve, its station (a wheelset's is this step's; another body's is
    // found from its last) widened by its box's plan half-diagonal and the
    // box centre's offset from the body (a bound of its extent along the
    // track, as the track window takes it).
    double s_lo = lo.x(), s_hi = hi.x();
    if (curved) {
      const btVector3& origin = body.getWorldTransform().getOrigin();
      const btVector3 half = (hi - lo) / 2, off = (hi + lo) / 2 - origin;
      const double reach_along = std::hypot(half.x(), half.y()) + std::hypot(off.x(), off.y());
      double& station = station_body_hint[k];
      station = wheelset ? wheelset_station[k] : station_of(to_eigen(origin), station);
      s_lo = station - reach_along;
      s_hi = station + reach_along;
    }
    const int mask = wheelset ? wheelset_track_mask(int(k)) : station_bodies[k].mask;

    // The pieces near it, found again when it has left their fattened box:
    // in each list, by binary search, those whose extent along the track
    // meets the fattened one (reaching back by the list's longest piece),
    // in the world, of the groups it may meet, whose boxes meet it; and
    // whether each can touch it, which holds while the mask does.
    NearTrack& near = near_track[k];
    const bool inside = near.lo.x() <= lo.x() && near.lo.y() <= lo.y() && near.lo.z() <= lo.z() &&
                        hi.x() <= near.hi.x() && hi.y() <= near.hi.y() && hi.z() <= near.hi.z() &&
                        near.s_lo <= s_lo && s_hi <= near.s_hi;
    if (!inside || near.mask != mask || near.epoch != track_epoch) {
      const btVector3 margin(kNearMargin, kNearMargin, kNearMargin);
      near.lo = lo - margin, near.hi = hi + margin;
      near.s_lo = s_lo - kNearMargin, near.s_hi = s_hi + kNearMargin;
      near.mask = mask, near.epoch = track_epoch;
      near.pieces.clear();
      for (const PieceIndex& index : pieces) {
        const auto first = std::lower_bound(index.by_x0.begin(), index.by_x0.end(), near.s_lo - index.longest,
                                            [this](int i, double x) { return track_slots[size_t(i)].x0 < x; });
        for (auto it = first; it != index.by_x0.end() && track_slots[size_t(*it)].x0 <= near.s_hi; ++it) {
          const TrackSlot& t = track_slots[size_t(*it)];
          const std::array<btVector3, 2>& box = track_boxes[size_t(*it)];
          if (t.in_world && t.x1 >= near.s_lo && (t.group & mask) &&
              boxes_meet(near.lo, near.hi, box[0], box[1]))
            near.pieces.push_back({*it, reach(&body, track_objects[size_t(*it)].get()) == Reach::may_touch});
        }
      }
    }

    // Of those, only what can change: each it is paired with (processed
    // even where the boxes part, to free its algorithms), and each whose
    // box meets its own and that can touch it. (A pair lives while the
    // boxes meet, so its object is near; a single shape's pair that still
    // holds points beyond that ends when its object is no longer near.)
    track_candidates.clear();
    for (const NearTrack::Piece& piece : near.pieces) {
      const TrackSlot& t = track_slots[size_t(piece.object)];
      if (t.x1 < s_lo || t.x0 > s_hi) continue;
      const btCollisionObject* o = track_objects[size_t(piece.object)].get();
      const std::array<btVector3, 2>& box = track_boxes[size_t(piece.object)];
      const bool meets = boxes_meet(lo, hi, box[0], box[1]);
      // (Whether they are paired is asked only where it decides.)
      if ((meets && piece.may_touch) || track_pairs->paired(int(k), o))
        track_candidates.push_back({o, box[0], box[1], !meets || piece.may_touch});
    }
    // The loose sleepers whose boxes meet its own, or that it is paired
    // with (TrackPairs passes over the others). A body and one whose boxes
    // meet share an island, as a broadphase pair of theirs would.
    for (const TrackPairs::Candidate& c : loose_boxes) {
      const bool meets = boxes_meet(lo, hi, c.lo, c.hi);
      if (meets) dynamics->united.push_back({&body, c.object});
      if (meets || track_pairs->paired(int(k), c.object)) track_candidates.push_back(c);
    }
    track_pairs->process(int(k), body, lo, hi, track_candidates, info);
  }
}

}  // namespace derail
