// The wheelsets' pairs with the track found from their stations
// (core/src/track_pairs.cpp, simulation.track_pairs: station) instead of by
// Bullet's broadphase and pair cache: the same contacts, and pairs that
// end when their object leaves the candidates or the world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include "../../core/src/track_pairs.hpp"
#include "derail/world.hpp"
#include "test_wheelset_scene.hpp"

namespace {

using derail::TrackPairs;
using derail::test::WheelsetScene;

// Every contact point of the wheelset a dispatcher holds, as (track object, wheelset
// child, distance, point on the track, normal), sorted: the two paths make
// and list their manifolds in different orders.
using Point = std::tuple<int, int, double, double, double, double, double, double, double>;
std::vector<Point> points_of(const btCollisionDispatcher& d, const WheelsetScene& s) {
  std::vector<Point> out;
  for (int m = 0; m < d.getNumManifolds(); ++m) {
    const btPersistentManifold* p = d.getManifoldByIndexInternal(m);
    const bool body_first = p->getBody0() == &s.body;
    if (!body_first && p->getBody1() != &s.body) continue;  // the clamp on its sleeper
    const btCollisionObject* track = body_first ? p->getBody1() : p->getBody0();
    const int object = int(static_cast<const btCollisionObject*>(track) - s.track.data());
    for (int k = 0; k < p->getNumContacts(); ++k) {
      const btManifoldPoint& c = p->getContactPoint(k);
      const btVector3& at = c.m_positionWorldOnB;
      const btVector3& n = c.m_normalWorldOnB;
      out.emplace_back(object, body_first ? c.m_index0 : c.m_index1, c.getDistance(), at.x(), at.y(), at.z(), n.x(),
                       n.y(), n.z());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A scene whose wheelset is out of its world: its pairs are TrackPairs'.
struct StationScene : WheelsetScene {
  TrackPairs pairs{dispatcher, 1};
  std::vector<TrackPairs::Candidate> candidates;
  btDispatcherInfo info;
  explicit StationScene(bool closed_form, Body kind = Body::wheelset) : WheelsetScene(closed_form, nullptr, kind) {
    pairs.remember_id(0, body.getBroadphaseHandle()->m_uniqueId);
    world.removeCollisionObject(&body);
    for (const btCollisionObject& o : track) {
      TrackPairs::Candidate c;
      c.object = &o;
      o.getCollisionShape()->getAabb(o.getWorldTransform(), c.lo, c.hi);
      candidates.push_back(c);
    }
  }
  ~StationScene() {
    // Its algorithms go before the scene's dispatcher and objects.
    for (TrackPairs::Candidate& c : candidates) pairs.forget(c.object);
  }
  void process(const std::vector<TrackPairs::Candidate>& these) {
    btVector3 lo, hi;
    body.getCollisionShape()->getAabb(body.getWorldTransform(), lo, hi);
    pairs.process(0, body, lo, hi, these, info);
  }
};

}  // namespace

// A wheelset, a bogie frame's boxes, and a single box wandering and
// tumbling over sleepers and a clamp for 4000 steps have the same contact
// points, bit for bit, with their pairs found from the candidates as with
// Bullet's broadphase, pair cache and derail's compound algorithm (with its
// skip of idle pairs) or Bullet's box-box algorithm, with either narrow
// phase; the bodies met the track often, and pairs came and went.
TEST(TrackPairs, FindTheContactsOfBulletsBroadphase) {
  using Body = WheelsetScene::Body;
  for (const auto& [closed_form, kind] : {std::pair{false, Body::wheelset}, std::pair{true, Body::wheelset},
                                          std::pair{true, Body::frame}, std::pair{true, Body::box}}) {
    SCOPED_TRACE(std::string(closed_form ? "closed form" : "gjk") +
                 (kind == Body::frame ? ", frame" : kind == Body::box ? ", single box" : ", wheelset"));
    WheelsetScene bullet(closed_form, &derail::CollisionCull::compound_idle, kind);
    StationScene station(closed_form, kind);
    derail::test::TumblingWheelset path{closed_form ? 23ull : 22ull};
    std::size_t points = 0;
    int changes = 0, previous = -1;
    for (int step = 0; step < 4000; ++step) {
      const btTransform pose = path.next(step);
      bullet.body.setWorldTransform(pose);
      bullet.world.performDiscreteCollisionDetection();
      station.body.setWorldTransform(pose);
      station.process(station.candidates);
      const std::vector<Point> expected = points_of(bullet.dispatcher, bullet);
      ASSERT_EQ(points_of(station.dispatcher, station), expected) << "step " << step;
      points += expected.size();
      changes += station.pairs.live_pairs() != previous;
      previous = station.pairs.live_pairs();
    }
    EXPECT_GT(points, 2000u);  // the wheels met the track often
    EXPECT_GT(changes, 100);   // and pairs came and went
  }
}

// A pair ends, its manifolds freed, when its object is no candidate any
// more (a wheel back on its rail masks the rail out) or leaves the world
// (forget: a sleeper broken loose); a candidate that cannot touch is not
// processed while its pair holds no point, and is while it holds some.
TEST(TrackPairs, APairEndsWithItsCandidateAndIdlesOnlyWithoutPoints) {
  StationScene s(true);
  // The left tread resting 1 mm into the middle sleeper's top.
  s.body.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.17 + 0.43 - 0.001)));
  s.process(s.candidates);
  ASSERT_EQ(s.pairs.live_pairs(), 1);
  ASSERT_TRUE(s.pairs.paired(0, &s.track[1]));
  const int held = int(points_of(s.dispatcher, s).size());
  ASSERT_GT(held, 0);

  s.process({});  // no candidate: the pair ends
  EXPECT_EQ(s.pairs.live_pairs(), 0);
  EXPECT_EQ(s.dispatcher.getNumManifolds(), 0);

  std::vector<TrackPairs::Candidate> cannot = s.candidates;
  for (TrackPairs::Candidate& c : cannot) c.may_touch = false;
  s.process(cannot);  // cannot touch and no pair: nothing made
  EXPECT_EQ(s.pairs.live_pairs(), 0);
  EXPECT_EQ(s.dispatcher.getNumManifolds(), 0);

  s.process(s.candidates);
  ASSERT_EQ(int(points_of(s.dispatcher, s).size()), held);
  // Lifted 10 cm: a pair that cannot touch but holds points is processed,
  // and its points, now beyond the breaking threshold, are dropped.
  s.body.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.17 + 0.43 + 0.10)));
  s.process(cannot);
  EXPECT_EQ(points_of(s.dispatcher, s).size(), 0u);

  s.body.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.17 + 0.43 - 0.001)));
  s.process(s.candidates);
  ASSERT_TRUE(s.pairs.paired(0, &s.track[1]));
  s.pairs.forget(&s.track[1]);
  EXPECT_FALSE(s.pairs.paired(0, &s.track[1]));
  EXPECT_EQ(s.dispatcher.getNumManifolds(), 0);
}

// The wagon onto DCP Type 1 with its pairs found from the stations (and the
// table and the closed form, the fast path of docs/performance.md): bounded
// (no 1 ms sample gains 1 % of the energy), the wall struck, and the
// wheelsets held within the wall's free travel plus 0.1 m, as with Bullet's
// broadphase (test_face_contact.cpp).
TEST(TrackPairs, TheWagonOntoTheDcpStaysBoundedAndContained) {
  derail::World w(derail::test::load("wagon-52kmh-dcp1.yaml", derail::test::fast_configuration()));
  derail::test::expect_bounded_derailment(w, 2.0);
  bool struck = false;
  for (const derail::Event& e : w.events()) struck = struck || e.type == "dcp_contact";
  EXPECT_TRUE(struck);
  for (const derail::BodyInfo& b : w.bodies()) {
    if (b.name.rfind("wheelset", 0) != 0) continue;
    EXPECT_LT(std::abs(w.state({int(&b - w.bodies().data())}).position.y()), 0.68 - 0.40 + 0.1) << b.name;
  }
}

// The KTX-like train derailed at 300 km/h without a DCP, its pairs found
// from the stations: its wheels break sleepers out (loose bodies, whose
// pairs with the wheelsets and frames are the station pairs' too, sharing
// their islands), and the run stays bounded (no 1 ms sample gains 1 % of
// the energy) through them.
TEST(TrackPairs, LooseSleepersStruckByTheStationPairsStayBounded) {
  derail::World w(derail::test::load("ktx-like-300kmh-nodcp.yaml", derail::test::fast_configuration()));
  derail::test::expect_bounded_derailment(w, 1.6);
  EXPECT_GT(w.sleepers_broken(), 0);
}

// Issue 16's must-hold 4 in the configuration of its speed figure (the
// table, the closed form and the station pairs): the trainset derailed at
// 300 km/h onto each DCP type runs through with every state finite, no
// 1 ms sample gaining 1 % of the energy, and its wall struck.
TEST(TrackPairs, TheDerailmentsAt300KmhStayBoundedInTheFastConfiguration) {
  for (const char* file : {"ktx-like-300kmh-dcp1.yaml", "ktx-like-300kmh-dcp2.yaml", "ktx-like-300kmh-dcp3.yaml"}) {
    SCOPED_TRACE(file);
    const derail::Scenario s = derail::test::load(file, derail::test::fast_configuration());
    derail::World w(s);
    derail::test::expect_bounded_derailment(w, s.simulation.duration);
    bool struck = false;
    for (const derail::Event& e : w.events()) struck = struck || e.type == "dcp_contact";
    EXPECT_TRUE(struck);
  }
}
