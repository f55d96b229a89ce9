// The world on a curved track (issue 17, docs/alignment.md): a straight
// alignment gives the straight track's run, and the study's wagon curves
// steadily at its balancing speed in a 400 m curve with 160 mm of cant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "derail/curving.hpp"
#include "derail/sweep.hpp"
#include "derail/world.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

// A one-segment straight alignment runs the straight track's physics: the
// track laid and the wheel-rail element run through the alignment's frames
// instead of world coordinates (identity up to rounding).
TEST(CurvedTrack, StraightAlignmentRunsAsTheStraightTrack) {
  const Scenario plain = test::load("wagon-52kmh-straight.yaml", {parse_override("expect=null")});
  const Scenario aligned = test::load("wagon-52kmh-straight.yaml",
                                      {parse_override("expect=null"),
                                       parse_override("track.alignment=[{type: straight, length: 100 m}]")});
  World a(plain), b(aligned);
  ASSERT_FALSE(a.curved_track());
  ASSERT_TRUE(b.curved_track());
  for (int i = 0; i < 2000; ++i) a.step(), b.step();  // 1 s
  for (size_t i = 0; i < a.bodies().size(); ++i) {
    const BodyState sa = a.state({int(i)}), sb = b.state({int(i)});
    EXPECT_NEAR((sa.position - sb.position).norm(), 0, 1e-9) << a.bodies()[i].name;
    EXPECT_NEAR((sa.velocity - sb.velocity).norm(), 0, 1e-9) << a.bodies()[i].name;
  }
  for (size_t k = 0; k < a.wheel_contacts().size(); ++k)
    for (int side = 0; side < 2; ++side)
      EXPECT_NEAR(a.wheel_contacts()[k].wheel[size_t(side)].vertical_force,
                  b.wheel_contacts()[k].wheel[size_t(side)].vertical_force, 1e-6 * 20e3)
          << k << " " << side;
}

// Steady curving at the balancing speed (must-hold 1 of issue 17, in part):
// once in the curve the wheelsets hold steady offsets (no hunting), the
// wheels carry the track-normal load m (g cos(phi) + v^2/R sin(phi)), and
// the body turns at v / R.
TEST(CurvedTrack, WagonCurvesSteadilyAtItsBalancingSpeed) {
  const Scenario s = test::load("wagon-R400-curving.yaml");
  World w(s);
  const auto ws = w.bodies_with_role(BodyRole::Wheelset);
  const BodyId body = w.bodies_with_role(BodyRole::CarBody).front();
  std::vector<double> lo(ws.size(), INFINITY), hi(ws.size(), -INFINITY);
  double load = 0, yaw_rate = 0, speed = 0;
  int samples = 0;
  while (w.time() < s.simulation.duration - 1e-9) {
    w.step();
    if (w.time() < 8.0) continue;
    for (size_t k = 0; k < ws.size(); ++k) {
      const double y = w.track_point(w.state(ws[k]).position).offset;
      lo[k] = std::min(lo[k], y);
      hi[k] = std::max(hi[k], y);
    }
    double q = 0;
    for (const WheelsetContact& c : w.wheel_contacts())
      for (const WheelContact& wc : c.wheel) q += wc.vertical_force;
    load += q;
    yaw_rate += w.state(body).angular_velocity.z();
    speed += w.state(body).velocity.norm();
    ++samples;
  }
  load /= samples, yaw_rate /= samples, speed /= samples;
  for (size_t k = 0; k < ws.size(); ++k) {
    EXPECT_LT(hi[k] - lo[k], 0.1e-3) << w.bodies()[size_t(ws[k].index)].name;
    EXPECT_LT(hi[k], 0.0) << w.bodies()[size_t(ws[k].index)].name;  // towards the outer (right) rail
  }
  const double r = 400, phi = std::asin(0.16 / 1.5), g = s.simulation.gravity;
  double mass = 0;
  for (const BodyInfo& b : w.bodies()) mass += b.mass;
  EXPECT_NEAR(load, mass * (g * std::cos(phi) + speed * speed / r * std::sin(phi)), 0.01 * mass * g);
  EXPECT_NEAR(yaw_rate, speed / r, 0.01 * speed / r);
}

// Why the inner and outer wheels do not carry equal loads at the balancing
// speed (issue 17's must-hold 1 asks within 2 %; docs/alignment.md): each
// wheelset's spin precesses at the curve's yaw rate, which takes a couple
// I_y w Omega from the rails, Q_out - Q_in = 2 I_y (v / r0)(v / R) / s per
// wheelset; and without it, each bogie's wheel loads balance the weight
// it carries about their own contact points, which lie nearer the centre
// line on the outer rail than on the inner. Both checked here, the last
// 2 s of the run, in the track frame.
TEST(CurvedTrack, WheelLoadsAtTheBalancingSpeedFollowGyroscopeAndContactPoints) {
  struct Loads {
    std::vector<double> q_in, q_out, y_in, y_out;  // per wheelset: means of Q [N] and contact offsets [m]
    std::vector<double> frame_offset;             // per bogie [m]
    std::vector<double> wheelset_offset;          // [m]
  };
  auto run = [](double iyy) {
    const Scenario s = test::load("wagon-R400-curving.yaml",
                                  {parse_override("expect=null"), parse_override("vehicle.wheelset.inertia.iyy=" +
                                                                                 std::to_string(iyy) + " kg*m^2")});
    World w(s);
    const auto frames = w.bodies_with_role(BodyRole::BogieFrame);
    const auto ws = w.bodies_with_role(BodyRole::Wheelset);
    Loads l;
    for (auto* v : {&l.q_in, &l.q_out, &l.y_in, &l.y_out, &l.wheelset_offset}) v->assign(ws.size(), 0.0);
    l.frame_offset.assign(frames.size(), 0.0);
    int n = 0;
    while (w.time() < s.simulation.duration - 1e-9) {
      w.step();
      if (w.time() < s.simulation.duration - 2) continue;
      const auto& c = w.wheel_contacts();
      for (size_t k = 0; k < ws.size(); ++k) {
        l.q_in[k] += c[k].wheel[0].vertical_force;  // left: the inner rail of this left-hand curve
        l.q_out[k] += c[k].wheel[1].vertical_force;
        l.y_in[k] += c[k].wheel[0].point.y();
        l.y_out[k] += c[k].wheel[1].point.y();
        l.wheelset_offset[k] += w.track_point(w.state(ws[k]).position).offset;
      }
      for (size_t b = 0; b < frames.size(); ++b) l.frame_offset[b] += w.track_point(w.state(frames[b]).position).offset;
      ++n;
    }
    for (auto* v : {&l.q_in, &l.q_out, &l.y_in, &l.y_out, &l.wheelset_offset, &l.frame_offset})
      for (double& x : *v) x /= n;
    return l;
  };
  const Scenario s = test::load("wagon-R400-curving.yaml");
  const WheelsetSpec& ws = s.vehicle.wheelset;
  const Loads spinning = run(ws.inertia.iyy), still = run(1.0);
  const double v = s.vehicle.speed, omega = v / ws.wheel_radius, yaw_rate = v / 400.0;
  for (size_t k = 0; k < spinning.q_in.size(); ++k) {
    const double spacing = still.y_in[k] - still.y_out[k];
    const double gyroscopic = 2 * (ws.inertia.iyy - 1.0) * omega * yaw_rate / spacing;
    const double measured = (spinning.q_out[k] - spinning.q_in[k]) - (still.q_out[k] - still.q_in[k]);
    EXPECT_NEAR(measured, gyroscopic, 0.05 * gyroscopic) << "wheelset " << k;
    EXPECT_GT(spinning.q_out[k], spinning.q_in[k]);
  }
  // Without the couple: each bogie's load centre, sum Q y / sum Q over its
  // four wheels, lies under what it carries: its frame with half the car
  // body over the frame's centre (the centre pivot), and its wheelsets.
  const double body = s.vehicle.body->mass / 2, frame = s.vehicle.bogie.frame.mass, wheelset = ws.mass;
  for (size_t b = 0; b < still.frame_offset.size(); ++b) {
    double moment = 0, load = 0;
    for (size_t k = 2 * b; k < 2 * b + 2; ++k) {
      moment += still.q_in[k] * still.y_in[k] + still.q_out[k] * still.y_out[k];
      load += still.q_in[k] + still.q_out[k];
    }
    const double carried = ((body + frame) * still.frame_offset[b] +
                            wheelset * (still.wheelset_offset[2 * b] + still.wheelset_offset[2 * b + 1])) /
                           (body + frame + 2 * wheelset);
    EXPECT_NEAR(moment / load, carried, 0.5e-3) << "bogie " << b;
    // The contacts: the outer one nearer the centre line than the inner.
    for (size_t k = 2 * b; k < 2 * b + 2; ++k) EXPECT_LT(-still.y_out[k], still.y_in[k] - 0.01) << "wheelset " << k;
  }
}

// At +50 % cant deficiency (1.5 x the cant the speed needs: 90.2 km/h) the
// curving outputs give the deficiency, 80 mm, and the track's guiding
// forces, summed over the wheelsets, carry the vehicle's unbalanced
// lateral acceleration in the track plane: sum Y = m (v^2/R cos(phi) -
// g sin(phi)).
TEST(CurvedTrack, CantDeficiencyIsCarriedByTheGuidingForces) {
  const Scenario s = test::load("wagon-R400-curving.yaml", {parse_override("vehicle.speed=90.21 km/h"),
                                                          parse_override("expect=null")});
  World w(s);
  CurvingRecorder rec(s, w);
  while (w.time() < s.simulation.duration - 1e-9) {
    w.step();
    rec.observe(w);
  }
  const CurvingResult c = rec.result();
  ASSERT_TRUE(c.curved);
  const double v = 90.21 / 3.6, r = 400, phi = std::asin(0.16 / 1.5), g = s.simulation.gravity;
  EXPECT_NEAR(c.cant_deficiency_mean, 1.5 * v * v / (g * r) - 0.16, 1e-3);
  EXPECT_NEAR(c.cant_deficiency_mean, 0.08, 1e-3);
  double mass = 0, sum_y = 0;
  for (const BodyInfo& b : w.bodies()) mass += b.mass;
  for (const WheelsetCurving& ws : c.wheelsets) sum_y += ws.sum_y_mean;
  const double hand = mass * (v * v / r * std::cos(phi) - g * std::sin(phi));
  EXPECT_NEAR(sum_y, hand, 0.02 * hand);
  // Every wheel carries its share: Q0 from its bogie, the inner (left)
  // wheels unloaded, the outer loaded.
  ASSERT_EQ(c.wheels.size(), 8u);
  for (size_t i = 0; i < c.wheels.size(); i += 2) {
    EXPECT_LT(c.wheels[i].q_mean, c.wheels[i].static_load) << c.wheels[i].wheel;
    EXPECT_GT(c.wheels[i + 1].q_mean, c.wheels[i + 1].static_load) << c.wheels[i + 1].wheel;
  }
  EXPECT_NEAR(c.nadal_limit, (std::tan(kNadalFlangeAngle) - 0.3) / (1 + 0.3 * std::tan(kNadalFlangeAngle)), 1e-12);
}

// Over-speed (issue 17, must-hold 3 in part): on a 300 m curve with
// 160 mm of cant the wagon, with no device, stays on at 170 km/h and
// leaves its rails at 230 km/h (the rigid-vehicle overturning speed is
// 219 km/h); the shipped sweep maps it over radius and speed.
TEST(CurvedTrack, WagonLeavesATightCurveAtOverSpeed) {
  auto derails = [](const char* speed) {
    const Scenario s = test::load("wagon-R400-curving.yaml", {parse_override("expect=null"),
                                                            parse_override("simulation.duration=4 s"),
                                                            parse_override("track.alignment[2].radius=300 m"),
                                                            parse_override(std::string("vehicle.speed=") + speed)});
    World w(s);
    while (w.time() < s.simulation.duration - 1e-9) w.step();
    for (const Event& e : w.events())
      if (e.type == "derailment") return true;
    return false;
  };
  EXPECT_FALSE(derails("170 km/h"));
  EXPECT_TRUE(derails("230 km/h"));
}

TEST(CurvedTrack, ShippedOverSpeedSweepsPrepare) {
  const std::string dir = std::string(DERAIL_SOURCE_DIR) + "/scenarios/sweeps/";
  const PreparedSweep map = prepare_sweep(load_sweep(dir + "wagon-curve-overspeed.yaml"));
  ASSERT_EQ(map.plan.cases.size(), 24u);
  EXPECT_EQ(map.plan.parameters, (std::vector<std::string>{"track.alignment[2].radius", "vehicle.speed"}));
  // 200 ... 240 km/h in 5 km/h steps, the end included.
  EXPECT_EQ(prepare_sweep(load_sweep(dir + "wagon-R400-derailment-speed.yaml")).plan.cases.size(), 9u);
  // Two wall types x 10 random speeds, every case a valid scenario.
  const PreparedSweep dcp = prepare_sweep(load_sweep(dir + "wagon-R400-overspeed-containment.yaml"));
  ASSERT_EQ(dcp.plan.cases.size(), 20u);
  EXPECT_EQ(dcp.plan.parameters, (std::vector<std::string>{"containment", "vehicle.speed"}));
  // Its time-step check: the same cases at four steps; those at the base's
  // 0.0625 ms are the containment sweep's own, scenario for scenario.
  const PreparedSweep steps = prepare_sweep(load_sweep(dir + "wagon-R400-overspeed-time-step.yaml"));
  ASSERT_EQ(steps.plan.cases.size(), 80u);
  EXPECT_EQ(steps.plan.parameters,
            (std::vector<std::string>{"containment", "simulation.time_step", "vehicle.speed"}));
  std::vector<std::string> same, own;
  for (const auto& c : dcp.plan.cases) own.push_back(c.scenario_hash);
  for (std::size_t k = 0; k < steps.plan.cases.size(); ++k)
    if (steps.scenarios[k].simulation.time_step == dcp.scenarios[0].simulation.time_step)
      same.push_back(steps.plan.cases[k].scenario_hash);
  std::sort(same.begin(), same.end());
  std::sort(own.begin(), own.end());
  EXPECT_EQ(same, own);
}

// DCP walls follow the alignment (issue 17): every box of the outer Type 3
// wall lies along the curve at its offset, within the chords' 0.5 mm.
TEST(CurvedTrack, DcpWallsAreLaidAlongTheCurve) {
  const Scenario s = test::load("wagon-R400-overspeed-dcp3.yaml", {parse_override("expect=null")});
  const World w(s);
  const ContainmentSpec& c = s.containment[0];
  int boxes = 0;
  for (const SceneObject& o : w.scene().objects) {
    if (o.name.rfind("dcp_1.right", 0) != 0) continue;
    const TrackPoint p = w.track_point(o.pose.position);
    EXPECT_NEAR(p.offset, -(c.offset + c.width / 2), 5e-4) << o.name;
    EXPECT_GE(p.station, c.start - 1e-6);
    EXPECT_LE(p.station, c.end + 1e-6);
    // Turned with the track: its length along the tangent there.
    const Vec3 along = o.pose.orientation * Vec3::UnitX();
    EXPECT_GT(along.dot(p.axes.col(0)), 1 - 1e-6) << o.name;
    ++boxes;
  }
  EXPECT_GE(boxes, int((c.end - c.start) / c.load_cell_length));
}

// Must-hold 4: the wagon derailing by over-speed in the 400 m curve onto
// each DCP type runs through with every state finite and no mechanical
// energy gained above 1 % in any 1 ms sample; the walls it strikes carry
// an anchorage load (the design load) on the side it left by: outwards,
// to the right of a left-hand curve. At the step where the outcome is
// converged (0.0625 ms, docs/alignment.md) the Type 1 wall between the
// rails is left behind by the lifted inner wheels, and the Type 3 wall
// outside holds the car by its bogie frames: its wheels stay on the rails.
TEST(CurvedTrack, OverSpeedDerailmentsOntoDcpsStayBounded) {
  for (const char* file : {"wagon-R400-overspeed-dcp1.yaml", "wagon-R400-overspeed-dcp3.yaml"}) {
    SCOPED_TRACE(file);
    const Scenario s = test::load(file);
    World w(s);
    test::expect_bounded_run(w, s.simulation.duration);
    double left = 0, right = 0;
    for (const LoadCell& cell : w.load_cells()) {
      EXPECT_GE(cell.x0, s.containment[0].start - 1e-9);
      (cell.wall == "dcp_1.left" ? left : right) = std::max(cell.wall == "dcp_1.left" ? left : right, cell.peak);
    }
    EXPECT_GT(right, 10e3);  // [N]
    EXPECT_EQ(test::derailed(w), s.containment[0].type == 1);
    if (s.containment[0].type == 3) {
      EXPECT_LT(left, right);
      // Held: every wheelset within 0.15 m of the centre line at the end,
      // its inner (left) wheel over its rail and lifted higher than its
      // 28 mm flange: an overturning held by the wall.
      for (const BodyId ws : w.bodies_with_role(BodyRole::Wheelset))
        EXPECT_LT(std::abs(w.track_point(w.state(ws).position).offset), 0.15);
      for (const WheelsetContact& c : w.wheel_contacts()) {
        EXPECT_TRUE(std::isfinite(c.wheel[0].min_gap));
        EXPECT_GT(c.wheel[0].min_gap, 0.028);
      }
    }
  }
}

// The derailment device follows the alignment (issue 17): on a 5 km curve
// it lifts and pushes the leading wheelset as on the straight track, the
// wheelset's offset and height from the centre line within 1.5 mm of the
// straight run's until it is well off its rail (0.3 s), and the wheel
// leaves the rail at the same step.
TEST(CurvedTrack, DeviceOnACurveDerailsAsOnTheStraight) {
  const std::vector<Override> base = {parse_override("expect=null"), parse_override("containment=[]"),
                                      parse_override("simulation.duration=0.3 s")};
  std::vector<Override> curve = base;
  curve.push_back(parse_override(
      "track.alignment=[{type: straight, length: 10 m}, {type: curve, length: 90 m, radius: 5000 m, direction: left}]"));
  World straight(test::load("wagon-52kmh-dcp1.yaml", base)), curved(test::load("wagon-52kmh-dcp1.yaml", curve));
  ASSERT_TRUE(curved.curved_track());
  const BodyId ws = straight.bodies_with_role(BodyRole::Wheelset).front();
  double worst = 0;
  while (straight.time() < 0.3 - 1e-9) {
    straight.step();
    curved.step();
    const TrackPoint a = straight.track_point(straight.state(ws).position);
    const TrackPoint b = curved.track_point(curved.state(ws).position);
    worst = std::max({worst, std::abs(a.offset - b.offset), std::abs(a.height - b.height)});
  }
  EXPECT_LT(worst, 1.5e-3);
  auto derailed_at = [](const World& w) {
    for (const Event& e : w.events())
      if (e.type == "derailment") return e.time;
    return -1.0;
  };
  EXPECT_GT(derailed_at(straight), 0.0);
  EXPECT_NEAR(derailed_at(curved), derailed_at(straight), 1e-9);
}

// A camera placed by station and offset (coordinates: track) is resolved
// at load to the world point of the track frame there.
TEST(CurvedTrack, CamerasPlacedByStationFollowTheCurve) {
  const Scenario s = test::load("wagon-R400-overspeed-dcp1.yaml", {parse_override("expect=null")});
  ASSERT_FALSE(s.cameras.empty());
  const CameraSpec& c = s.cameras[0];
  EXPECT_EQ(c.coordinates, "world");
  const World w(s);
  const TrackPoint eye = w.track_point(Vec3(c.position.x, c.position.y, c.position.z));
  const TrackPoint target = w.track_point(Vec3(c.look_at.x, c.look_at.y, c.look_at.z));
  EXPECT_NEAR(eye.station, 245, 1e-6);
  EXPECT_NEAR(eye.offset, -12, 1e-6);
  EXPECT_NEAR(eye.height, 7, 1e-6);
  EXPECT_NEAR(target.station, 245, 1e-6);
  EXPECT_NEAR(target.offset, 0, 1e-6);
  // Far into the curve: the world point is not (station, offset).
  EXPECT_GT(std::abs(c.position.y + 12), 1.0);
  // On a straight track the track frame is the world's.
  const Scenario straight = test::load("wagon-52kmh-dcp1.yaml", {parse_override("expect=null"),
                                                                parse_override("cameras[0].coordinates=track")});
  const Scenario world = test::load("wagon-52kmh-dcp1.yaml", {parse_override("expect=null")});
  EXPECT_EQ(straight.cameras[0].position.x, world.cameras[0].position.x);
  EXPECT_EQ(straight.cameras[0].position.y, world.cameras[0].position.y);
  EXPECT_EQ(straight.cameras[0].look_at.z, world.cameras[0].look_at.z);
}

}  // namespace
}  // namespace derail
