// core/sim: the fixed-step loop. Each step is a pipeline:
//   wheel-rail contact -> suspension and side bearers -> Bullet step
//   (gravity, joints, collisions, integration) -> read states -> check.
// Forces are applied once per step and Bullet is stepped with
// stepSimulation(dt, 0): exactly one internal step, forces cleared after it
// (DESIGN.md fact 4), no time dropped or interpolated.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "world_impl.hpp"

namespace derail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

void World::Impl::read_states(bool first) {
  states.resize(rigid.size());
  for (size_t i = 0; i < rigid.size(); ++i) {
    const btRigidBody& rb = *rigid[i];
    BodyState& s = states[i];
    const Vec3 v = to_eigen(rb.getLinearVelocity());
    s.acceleration = first ? Vec3::Zero() : Vec3((v - s.velocity) / dt);
    s.velocity = v;
    s.position = to_eigen(rb.getWorldTransform().getOrigin());
    const btQuaternion q = rb.getWorldTransform().getRotation();
    s.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
    s.angular_velocity = to_eigen(rb.getAngularVelocity());
  }
}

// Overlap in one step from clear beyond which a wheel has come over its rail
// head from the side (see apply_wheel_rail).
constexpr double kSideEntryDepth = 0.001;

// Largest yaw and roll (as the axle's x and z components, ~ radians) at
// which a wheel comes back to the wheel-rail element: 3 deg, ten times what
// running reaches and more than the device's 40 mm lift or a flange climb
// tilts a wheelset. The element's lowest-line scan assumes the wheel's plane
// across the rail; a tumbling wheelset (20 deg of yaw) handed back to it was
// seen to get 800 MN from a rail it had come over sideways.
constexpr double kElementMaxTilt = 0.05;

bool World::Impl::could_hand_back(const BodyState& s, const Vec3& axle, int side) const {
  // The element's geometry (a wheel's lowest line over an extruded rail
  // profile) holds for small yaw and roll only (kElementMaxTilt).
  const bool upright = std::abs(axle.x()) < kElementMaxTilt && std::abs(axle.z()) < kElementMaxTilt;
  const double y_tape = s.position.y() + axle.y() * contact->tape_circle_y(side);
  const auto [head_lo, head_hi] = rail_head[size_t(side)];
  return upright && y_tape > head_lo && y_tape < head_hi;
}

void World::Impl::apply_wheel_rail() {
  for (size_t k = 0; k < wheelsets.size(); ++k) {
    const int id = wheelsets[k].index;
    btRigidBody& rb = *rigid[size_t(id)];
    // On a curve the element works in the track frame at the wheelset's
    // station (its rails straight there), and its force is turned back.
    if (curved) wheelset_frame[k] = track_frame_at(states[size_t(id)].position, wheelset_station[k]);
    const BodyState s = wheelset_in_track(k);
    const Mat3 to_track = curved ? Mat3(wheelset_frame[k].axes.transpose()) : Mat3::Identity();
    WheelsetState ws;
    ws.position = s.position;
    ws.rotation = rotation_of(s);
    ws.velocity = s.velocity;
    ws.angular_velocity = s.angular_velocity;
    ws.mass = infos[size_t(id)].mass;
    ws.inv_inertia = to_eigen(rb.getInvInertiaTensorWorld());
    if (curved) ws.inv_inertia = to_track * ws.inv_inertia * to_track.transpose();
    // A wheel off its rail is looked at only where it could come back
    // (its gaps decide that); elsewhere it is Bullet's alone.
    const Vec3 axle = ws.rotation.col(1);
    const std::array<bool, 2> looked_at{on_rail[k][0] || could_hand_back(s, axle, 0),
                                        on_rail[k][1] || could_hand_back(s, axle, 1)};
    contacts[k] = contact->compute(ws, dt, on_rail[k], looked_at);
    // A wheel clear of its rail head last step (beside it or above it) that
    // is now deep in it came in from the side: its flange back or outer edge
    // sweeps over the head's side, where the element's vertical overlap of
    // profiles jumps by millimetres per step (landing from above at 2 m/s
    // overlaps 1 mm in a step). Bullet takes the wheel from this step.
    std::array<bool, 2> active = on_rail[k];
    for (size_t side = 0; side < 2; ++side) {
      const double gap = contacts[k].wheel[side].min_gap;
      side_entry[k][side] = active[side] && previous_gap[k][side] > 0 && gap < -kSideEntryDepth;
      if (side_entry[k][side]) active[side] = false;
    }
    if (active != on_rail[k]) contacts[k] = contact->compute(ws, dt, active, looked_at);
    for (size_t side = 0; side < 2; ++side) previous_gap[k][side] = contacts[k].wheel[side].min_gap;
    rb.applyCentralForce(to_bt(to_track.transpose() * contacts[k].force));
    rb.applyTorque(to_bt(to_track.transpose() * contacts[k].torque));
  }
}

std::pair<Vec3, Vec3> World::Impl::seat_deflection(const Seat& seat) const {
  const Mat3 rf = rotation_of(states[size_t(seat.frame)]);
  // The axle box lies on the axle, so the wheel's spin does not move it.
  return seat_deflection(seat, rf, rf * seat.frame_local,
                         rotation_of(states[size_t(seat.wheelset)]).col(1) * seat.axle_y);
}

std::pair<Vec3, Vec3> World::Impl::seat_deflection(const Seat& seat, const Mat3& rf, const Vec3& seat_offset,
                                                   const Vec3& box_offset) const {
  const PointMotion seat_pt = point_on(states[size_t(seat.frame)], seat_offset);
  const PointMotion box_pt = point_on(states[size_t(seat.wheelset)], box_offset);
  return {rf.transpose() * (box_pt.position - seat_pt.position),
          rf.transpose() * (box_pt.velocity - seat_pt.velocity)};
}

void World::Impl::apply_suspension() {
  for (size_t i = 0; i < seat_defs.size(); ++i) {
    const Seat& seat = seat_defs[i];
    const PrimarySuspensionSpec& ps = *seat.spec;
    const BodyState& f = states[size_t(seat.frame)];
    const Mat3 rf = rotation_of(f);
    const Vec3 box_offset = rotation_of(states[size_t(seat.wheelset)]).col(1) * seat.axle_y;
    const Vec3 seat_offset = rf * seat.frame_local;
    const auto [d, dv] = seat_deflection(seat, rf, seat_offset, box_offset);

    // Frame coordinates: the nest is compressed when the box rises towards
    // the seat; a seat that has lifted off carries nothing.
    const double compression = seat.static_compression + d.z();
    const double k_stop = ps.solid_stiffness;
    double fz = compression > 0 ? seat.spring->force(compression) + ps.vertical_damping * dv.z() : 0.0;
    if (compression < -ps.lift_stop)  // the pedestal holds the box: the wheelset stays in its bogie
      fz += k_stop * (compression + ps.lift_stop) + ps.vertical_damping * dv.z();
    const Vec3 local(ps.longitudinal_stiffness * d.x() + ps.longitudinal_damping * dv.x() +
                         -stop_force(d.x(), ps.longitudinal_stop, k_stop),
                     ps.lateral_stiffness * d.y() + ps.lateral_damping * dv.y() +
                         -stop_force(d.y(), ps.lateral_stop, k_stop),
                     fz);
    const Vec3 on_frame = rf * local;
    // On the frame at the axle box, not at the seat: the stiffness acts in
    // frame axes, so turning the frame turns the force too, and only this
    // point makes the torque the gradient of the stored energy.
    rigid[size_t(seat.frame)]->applyForce(to_bt(on_frame), to_bt(seat_offset + rf * d));
    rigid[size_t(seat.wheelset)]->applyForce(to_bt(-on_frame), to_bt(box_offset));
    seats[i].compression = compression;
    seats[i].force = fz;
  }

  for (const SideBearer& sb : bearers) {
    const BodyBogieLinkSpec& link = *sb.link;
    const BodyState& b = states[size_t(sb.car_body)];
    const BodyState& f = states[size_t(sb.frame)];
    const Mat3 rf = rotation_of(f);
    const PointMotion top = point_on(b, rotation_of(b) * sb.body_local);
    const PointMotion bottom = point_on(f, rf * sb.frame_local);
    const Vec3 d = rf.transpose() * (top.position - bottom.position);
    const Vec3 dv = rf.transpose() * (top.velocity - bottom.velocity);
    // Compression-only pad: it pushes the body up, never pulls it down.
    const double compression = -d.z() - link.side_bearer_gap;
    if (compression <= 0) continue;
    const double fz = std::max(0.0, link.side_bearer_stiffness * compression -
                                        link.side_bearer_damping * dv.z());
    const Vec3 on_body = rf * Vec3(0, 0, fz);
    rigid[size_t(sb.car_body)]->applyForce(to_bt(on_body), to_bt(top.position - b.position));
    // On the frame at the body's pad (see the seats above).
    rigid[size_t(sb.frame)]->applyForce(to_bt(-on_body), to_bt(top.position - f.position));
  }

  for (const Pivot& p : pivots) {
    if (!(p.yaw_damping > 0)) continue;
    // Centre bowl friction stand-in: damps body-bogie yaw about the frame's z.
    const BodyState& b = states[size_t(p.car_body)];
    const BodyState& f = states[size_t(p.frame)];
    const Vec3 z = rotation_of(f).col(2);
    const Vec3 torque = -p.yaw_damping * (b.angular_velocity - f.angular_velocity).dot(z) * z;
    rigid[size_t(p.car_body)]->applyTorque(to_bt(torque));
    rigid[size_t(p.frame)]->applyTorque(to_bt(-torque));
  }
}

namespace {

// One spring of a coupling: the bar (y = 0) or a side buffer (y = +-spacing/2),
// from a head on the front car's rear end to one on the rear car's front end.
struct CouplingSpring {
  Vec3 on_front, on_rear;  // world points
  Vec3 front_velocity, rear_velocity;
  double stiffness, damping;
  double travel;           // > 0 drawn beyond the slack, < 0 buffed; 0: free
};

// The bar and, with buffers, the two buffers of coupler `c`, with the
// travel each works on: the bar both ways without buffers, only drawn with
// them; a buffer only buffed, from where the bar's slack is taken up.
struct CouplingSprings {
  std::array<CouplingSpring, 3> spring;
  int count = 0;
  const CouplingSpring* begin() const { return spring.data(); }
  const CouplingSpring* end() const { return spring.data() + count; }
};
CouplingSprings coupling_springs(const Coupler& c, const CouplerSpec& k, const BodyState& a, const BodyState& b) {
  CouplingSprings out;
  auto add = [&](double y, double stiffness, double damping, bool draws, bool buffs) {
    const Vec3 side(0, y, 0);
    const PointMotion pa = point_on(a, rotation_of(a) * (c.front_local + side));
    const PointMotion pb = point_on(b, rotation_of(b) * (c.rear_local + side));
    const double over = -stop_force((pa.position - pb.position).norm() - k.gap, k.slack / 2, 1.0);
    const double travel = (over > 0 && draws) || (over < 0 && buffs) ? over : 0.0;
    out.spring[size_t(out.count++)] = {pa.position, pb.position, pa.velocity, pb.velocity, stiffness, damping, travel};
  };
  add(0, k.stiffness, k.damping, true, !k.buffers);
  if (k.buffers)
    for (const double side : {0.5, -0.5}) add(side * k.buffers->spacing, k.buffers->stiffness, k.buffers->damping, false, true);
  return out;
}

// How far the bar's far head lies beside the cone of free swing of the car
// `own` (in its plan view), and the car's lateral axis in world axes:
// positive beyond the cone on its left side, negative on its right.
struct Swing {
  double over = 0;
  Vec3 lateral;
};
Swing swing_over(const CouplerSpec& k, const BodyState& own, const Vec3& own_head, const Vec3& far_head) {
  const Mat3 r = rotation_of(own);
  const Vec3 d = r.transpose() * (far_head - own_head);
  const double free = std::tan(k.max_angle) * std::abs(d.x());
  return {-stop_force(d.y(), free, 1.0), r.col(1)};
}

}  // namespace

// Couplers: each spring (bar or buffer) pushes or pulls along the line
// between its two heads only (pinned bar, flat buffer plates); beyond the
// slack it pushes back with stiffness and damping, never pulling the cars
// together while buffing nor pushing them apart while drawn.
void World::Impl::apply_couplers() {
  if (couplers.empty()) return;
  const CouplerSpec& k = scenario.train->coupler;
  for (size_t i = 0; i < couplers.size(); ++i) {
    const Coupler& c = couplers[i];
    const BodyState& a = states[size_t(c.front_car)];
    const BodyState& b = states[size_t(c.rear_car)];
    double& force = coupler_states[i].force;
    force = 0;
    for (const CouplingSpring& sp : coupling_springs(c, k, a, b)) {
      const Vec3 d = sp.on_front - sp.on_rear;
      const double length = d.norm();
      if (sp.travel == 0 || !(length > 0)) continue;
      const Vec3 u = d / length;
      const double rate = u.dot(sp.front_velocity - sp.rear_velocity);
      double tension = sp.stiffness * sp.travel + sp.damping * rate;
      tension = sp.travel > 0 ? std::max(0.0, tension) : std::min(0.0, tension);
      force += tension;
      rigid[size_t(c.front_car)]->applyForce(to_bt(-tension * u), to_bt(sp.on_front - a.position));
      rigid[size_t(c.rear_car)]->applyForce(to_bt(tension * u), to_bt(sp.on_rear - b.position));
    }
    // Swing stops, against each car in its own axes: a bar folded beyond
    // max_angle pushes the far head back into the cone, the own head the
    // other way.
    const Vec3 ha = point_on(a, rotation_of(a) * c.front_local).position;
    const Vec3 hb = point_on(b, rotation_of(b) * c.rear_local).position;
    auto stop = [&](int own_car, const BodyState& own, const Vec3& own_head, int far_car,
                    const BodyState& far, const Vec3& far_head) {
      const Swing sw = swing_over(k, own, own_head, far_head);
      if (sw.over == 0) return;
      const Vec3 f = -k.swing_stop_stiffness * sw.over * sw.lateral;
      rigid[size_t(far_car)]->applyForce(to_bt(f), to_bt(far_head - far.position));
      rigid[size_t(own_car)]->applyForce(to_bt(-f), to_bt(own_head - own.position));
    };
    stop(c.front_car, a, ha, c.rear_car, b, hb);
    stop(c.rear_car, b, hb, c.front_car, a, ha);
  }
}

double World::Impl::coupler_energy() const {
  double e = 0;
  for (const Coupler& c : couplers) {
    const CouplerSpec& k = scenario.train->coupler;
    const BodyState& a = states[size_t(c.front_car)];
    const BodyState& b = states[size_t(c.rear_car)];
    for (const CouplingSpring& sp : coupling_springs(c, k, a, b)) e += 0.5 * sp.stiffness * sp.travel * sp.travel;
    const Vec3 ha = a.position + rotation_of(a) * c.front_local;
    const Vec3 hb = b.position + rotation_of(b) * c.rear_local;
    for (const double over : {swing_over(k, a, ha, hb).over, swing_over(k, b, hb, ha).over})
      e += 0.5 * k.swing_stop_stiffness * over * over;
  }
  return e;
}

// The guide face against the outer face of the guided wheel, a disk of the
// wheel's radius: penetration at the disk point furthest into the face
// within the block's height, a penalty contact (stiffness and damping of the
// device's spec) with Coulomb friction.
void World::Impl::apply_guide() {
  if (!guide.active) return;
  const WheelsetSpec& wsp = scenario.vehicle.wheelset;
  const double r = wsp.wheel_radius;
  for (size_t k = 0; k < wheelsets.size(); ++k) {
    // In the track frame at the wheelset's station (x the station): the
    // block is laid in track coordinates (world_build.cpp build_device).
    BodyState s = wheelset_in_track(k);
    if (curved) s.position.x() += wheelset_station[k];
    const Mat3 rot = rotation_of(s);
    const Vec3 centre = s.position + rot.col(1) * (guide.side * (wsp.back_to_back / 2 + kWheelWidth));
    // The highest disk point the block reaches, at the front of the rim.
    const double dz = std::clamp((guide.height - centre.z()) / r, -1.0, 1.0);
    const double reach = r * std::sqrt(1 - dz * dz);
    const double x = centre.x() + reach;
    if (x < guide.x0 || centre.x() - reach > guide.x1) continue;
    const double xc = std::min(x, guide.x1);
    const double face = guide.y0 + guide.slope * (xc - guide.x0);
    const double pen = guide.side * (centre.y() - face);  // > 0: the face is inside the wheel
    if (pen <= 0) continue;
    const Vec3 point(xc, centre.y(), centre.z() + r * dz);
    const Vec3 arm = point - s.position;
    const Vec3 v = s.velocity + s.angular_velocity.cross(arm);
    const Vec3 n(0, -guide.side, 0);  // pushes the wheel inwards
    // The penetration grows as the wheel runs along the yawed face.
    const double pen_rate = guide.side * (v.y() - guide.slope * v.x());
    const double fn = std::clamp(guide.stiffness * pen + guide.damping * pen_rate, 0.0, guide.max_force);
    Vec3 f = fn * n;
    // Friction against the sliding of the rim along the face.
    Vec3 vt = v - v.dot(n) * n;
    if (vt.norm() > 1e-6) f -= guide.friction * fn * vt.normalized();
    const Mat3 to_world = curved ? wheelset_frame[k].axes : Mat3::Identity();
    rigid[size_t(wheelsets[k].index)]->applyForce(to_bt(to_world * f), to_bt(to_world * arm));
  }
}

void World::Impl::apply_external_forces() {
  for (size_t i = 0; i < rigid.size(); ++i)
    if (const ExternalForce& e = external_forces[i]; !e.force.isZero())
      rigid[i]->applyForce(to_bt(e.force), to_bt(e.arm));
  // The speed ramp: every vehicle body decelerates alike, so no suspension
  // element carries it (the wheels' spin follows through their creep).
  if (const double a = scenario.vehicle.deceleration; a > 0 && double(steps) * dt >= scenario.vehicle.deceleration_start)
    for (size_t i = 0; i < rigid.size(); ++i) rigid[i]->applyCentralForce(btVector3(-a * infos[i].mass, 0, 0));
}

void World::Impl::check_state() const {
  const double t = double(steps) * dt;
  const double length = scenario.track.length;
  // No part of the vehicle spins faster than a wheel rolling at the speed limit.
  const double spin_limit = speed_limit / scenario.vehicle.wheelset.wheel_radius;
  for (size_t i = 0; i < states.size(); ++i) {
    const BodyState& s = states[i];
    const char* what = nullptr;
    if (!finite(s.position)) what = "position is not finite";
    else if (!s.orientation.coeffs().allFinite()) what = "orientation is not finite";
    else if (!finite(s.velocity)) what = "velocity is not finite";
    else if (!finite(s.angular_velocity)) what = "angular velocity is not finite";
    else if (s.velocity.norm() > speed_limit) what = "speed exceeds 10x the initial speed";
    else if (s.angular_velocity.norm() > spin_limit)
      what = "angular speed exceeds that of a wheel rolling at 10x the initial speed";
    else if (!curved && (s.position.x() < -50 || s.position.x() > length + 50 || std::abs(s.position.y()) > 50 ||
                         s.position.z() < -10 || s.position.z() > 50))
      what = "position left the world bounds";
    else if (curved && (s.position.x() < bounds_lo[0] || s.position.x() > bounds_hi[0] ||
                        s.position.y() < bounds_lo[1] || s.position.y() > bounds_hi[1] || s.position.z() < -10 ||
                        s.position.z() > 50))
      what = "position left the world bounds";
    if (what) {
      std::ostringstream msg;
      msg << "t=" << t << " s: " << infos[i].name << ": " << what;
      throw InstabilityError(msg.str());
    }
  }
}


// --- hand-over between the wheel-rail force element and Bullet collision ---

// A wheel that the element carries stands on its rail head, so its lowest
// point, the flange tip, lies no further below the rail top than the
// profile's depth (flange tip over the lowest tread point, 31 mm for
// S1002), plus what tilt (3 deg over the 40 mm from the contact to the
// tip: 2 mm) and overlap add: this margin covers both with room to spare.
// Clamps (top 100 mm below the rail top), sleepers and slab lie below it.
constexpr double kRunningReach = 0.02;  // [m] below the flange tip's lowest running position

SeamlessDispatcher::Reach World::Impl::reach(const btCollisionObject* a, const btCollisionObject* b) const {
  using Reach = SeamlessDispatcher::Reach;
  if (ObjectKind(a->getUserIndex()) != ObjectKind::wheelset) std::swap(a, b);
  if (ObjectKind(a->getUserIndex()) != ObjectKind::wheelset) return Reach::may_touch;
  const std::array<bool, 2>& on = on_rail[size_t(a->getUserIndex2())];
  if (!on[0] || !on[1]) return Reach::may_touch;
  // The other object's bounding box (the contact threshold included) lies
  // wholly below where a wheel standing on its rail head can reach: in
  // world z on a straight track, in the track frame's on a curve (its cant
  // lifts the outer clamps above the world's reach).
  const double lowest_reach = -contact->profile_depth() - kRunningReach;
  const bool below = curved ? b->getInternalType() == btCollisionObject::CO_COLLISION_OBJECT &&
                                  static_cast<const TrackObject*>(b)->top < lowest_reach
                            : double(b->getBroadphaseHandle()->m_aabbMax.z()) < lowest_reach;
  if (!below) return Reach::may_touch;
  // Held track objects never move, and a wheel leaving its rail is taken
  // out of the world and put back (set_wheelset_mask), which ends its pairs.
  const ObjectKind kind = ObjectKind(b->getUserIndex());
  const bool fixed = b->isStaticObject() &&
                     (kind == ObjectKind::slab || kind == ObjectKind::sleeper || kind == ObjectKind::fastener);
  return fixed ? Reach::cannot_touch_while_paired : Reach::cannot_touch;
}

int World::Impl::wheelset_track_mask(int k) const {
  int mask = group::wheelset_mask;
  if (!on_rail[size_t(k)][0]) mask |= group::rail_left;
  if (!on_rail[size_t(k)][1]) mask |= group::rail_right;
  return mask;
}

void World::Impl::set_wheelset_mask(int k) {
  // track_pairs: station finds the track's pairs by the mask each step,
  // and Bullet's broadphase holds no wheelset.
  if (track_pairs) return;
  // Bullet only re-filters pairs when an object enters the broadphase again.
  btRigidBody* body = rigid[size_t(wheelsets[size_t(k)].index)].get();
  dynamics->removeRigidBody(body);
  dynamics->addRigidBody(body, group::wheelset, wheelset_track_mask(k));
}

double World::Impl::rail_overlap(int k, int side) const {
  struct Deepest : btCollisionWorld::ContactResultCallback {
    double depth = 0;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      depth = std::max(depth, -double(cp.getDistance()));
      return 0;
    }
  };
  btRigidBody* body = rigid[size_t(wheelsets[size_t(k)].index)].get();
  btVector3 lo, hi;
  body->getCollisionShape()->getAabb(body->getWorldTransform(), lo, hi);
  double deepest = 0;
  for (const auto& obj : track_objects) {
    if (ObjectKind(obj->getUserIndex()) != ObjectKind::rail || obj->getUserIndex2() != side) continue;
    btVector3 olo, ohi;
    obj->getCollisionShape()->getAabb(obj->getWorldTransform(), olo, ohi);
    if (!TestAabbAgainstAabb2(lo, hi, olo, ohi)) continue;
    Deepest result;
    dynamics->contactPairTest(body, obj.get(), result);
    deepest = std::max(deepest, result.depth);
  }
  return deepest;
}

// A wheel handed to Bullet while its collision shape overlaps its rail (its
// flange cylinder is square where the profile's flange is tapered, so the
// two geometries disagree by millimetres at the gauge corner) would be
// pushed out by the compliant steel contact with k d^2 / 2 of energy: 44 kJ,
// 2.4 % of the wagon's, for 6.6 mm. Its contacts with that rail count only
// the penetration beyond that overlap, and the overlap shrinks to whatever
// remains, so the wheel works itself free without being thrown.
void World::Impl::absorb_handover_overlaps() {
  bool any = false;
  for (const auto& w : handover_overlap) any = any || w[0] > 0 || w[1] > 0;
  if (!any) return;
  auto wheel_rail = [this](btPersistentManifold* m, int* k, int* side) {
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    if (ObjectKind(a->getUserIndex()) == ObjectKind::rail) std::swap(a, b);
    if (ObjectKind(a->getUserIndex()) != ObjectKind::wheelset ||
        ObjectKind(b->getUserIndex()) != ObjectKind::rail)
      return false;
    *k = a->getUserIndex2();
    *side = b->getUserIndex2();
    return handover_overlap[size_t(*k)][size_t(*side)] > 0;
  };
  std::vector<std::array<double, 2>> deepest(wheelsets.size(), {0.0, 0.0});
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    int k, side;
    if (!wheel_rail(m, &k, &side)) continue;
    double& d = deepest[size_t(k)][size_t(side)];
    for (int c = 0; c < m->getNumContacts(); ++c) d = std::max(d, -double(m->getContactPoint(c).getDistance()));
  }
  for (size_t k = 0; k < wheelsets.size(); ++k)
    for (int side = 0; side < 2; ++side)
      handover_overlap[k][size_t(side)] = std::min(handover_overlap[k][size_t(side)], deepest[k][size_t(side)]);
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    int k, side;
    if (!wheel_rail(m, &k, &side)) continue;
    for (int c = 0; c < m->getNumContacts(); ++c) {
      btManifoldPoint& p = m->getContactPoint(c);
      p.m_distance1 += btScalar(handover_overlap[size_t(k)][size_t(side)]);
    }
  }
}

// Overlap with its rail up to which a wheel beside the head is handed to
// Bullet at once; deeper, it waits while the overlap does not grow. What
// overlap it is handed with is absorbed, not pushed out.
constexpr double kHandOverOverlap = 0.0005;  // [m]

void World::Impl::update_hand_over() {
  const double t = double(steps) * dt;
  for (size_t k = 0; k < wheelsets.size(); ++k) {
    bool changed = false;
    const BodyState s = wheelset_in_track(k);
    const Vec3 axle = rotation_of(s).col(1);
    auto wheel = [&](int side) { return infos[size_t(wheelsets[k].index)].name + (side == 0 ? ".left" : ".right"); };
    for (int side = 0; side < 2; ++side) {
      const WheelContact& w = contacts[k].wheel[size_t(side)];
      bool& on = on_rail[k][size_t(side)];
      // Off: the wheel's profile no longer lies over its rail head, and
      // its collision shape (flange back to outer face) is clear of the
      // head too, so that Bullet does not start inside the rail. Back on:
      // its tape circle is over the head again and it came down on it from
      // above. The gap between the two rules keeps a wheel at the edge from
      // flickering between them.
      const double sigma = side == 0 ? 1.0 : -1.0;
      const double b2b = scenario.vehicle.wheelset.back_to_back;
      const double y_back = s.position.y() + axle.y() * sigma * b2b / 2;
      const double y_outer = s.position.y() + axle.y() * sigma * (b2b / 2 + kWheelWidth);
      const auto [head_lo, head_hi] = rail_head[size_t(side)];
      const double wheel_lo = std::min(y_back, y_outer), wheel_hi = std::max(y_back, y_outer);
      // A yawed wheel's rim near the rail top reaches sideways by about
      // sin(yaw) times its half-chord there (~0.15 m for 0.43 m wheels); a
      // rolled wheel's lowest point by sin(roll) times the flange radius.
      const double flange_radius = scenario.vehicle.wheelset.wheel_radius + kFlangeHeight;
      const double margin = 0.001 + std::abs(axle.x()) * 0.15 + std::abs(axle.z()) * flange_radius;
      const bool clear = wheel_hi < head_lo - margin || wheel_lo > head_hi + margin;
      const bool over = std::isfinite(w.min_gap);
      // A wheel beside the head but not clear of it by the margins above
      // gets no side contact from the element: Bullet's own overlap test
      // decides when it can take it. Meanwhile nothing holds the wheel out
      // of the rail, so if the overlap grows it is handed over at once (a
      // wheel left waiting drifted 18 mm into the head). An overlap handed
      // to Bullet is not pushed out (absorb_handover_overlaps).
      const bool beside = on && !over && !clear;
      const double overlap = beside ? rail_overlap(int(k), side) : 0.0;
      double& last_overlap = beside_overlap[k][size_t(side)];
      const bool deepening = beside && overlap > last_overlap;
      last_overlap = beside ? overlap : INFINITY;
      const bool leaves = on && ((!over && (clear || overlap <= kHandOverOverlap || deepening)) ||
                                 side_entry[k][size_t(side)]);
      if (leaves) {
        changed = true;
        on = false;
        last_overlap = INFINITY;
        handover_overlap[k][size_t(side)] = beside ? overlap : rail_overlap(int(k), side);
        const bool first = std::none_of(events.begin(), events.end(),
                                        [](const Event& e) { return e.type == "derailment"; });
        if (first) events.push_back({t, "derailment", wheel(side), "first wheel off its rail", 0});
        events.push_back({t, "wheel_off_rail", wheel(side), "handed over to Bullet collision", 0});
      } else if (!on && over && could_hand_back(s, axle, side) && w.min_gap > -0.002) {
        changed = true;
        on = true;
        events.push_back({t, "wheel_on_rail", wheel(side), "handed back to the wheel-rail element", 0});
      }
    }
    if (changed) set_wheelset_mask(int(k));
  }
}

// --- sleepers and DCP walls: contact bookkeeping after the Bullet step ---

// Bookkeeping of the contacts Bullet's solver resolved (impact_law: bullet):
// the impulses it applied to sleepers and walls.
void World::Impl::process_solver_contacts() {
  const double t = double(steps) * dt;
  begin_wall_step();
  std::vector<std::pair<int, int>> strikes_now;
  std::vector<int> struck;  // sleepers touched this step
  const int n = dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    if (m->getNumContacts() == 0) continue;
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    auto kind = [](const btCollisionObject* o) { return ObjectKind(o->getUserIndex()); };
    const bool vehicle_a = kind(a) == ObjectKind::wheelset || kind(a) == ObjectKind::frame || kind(a) == ObjectKind::body;
    const bool vehicle_b = kind(b) == ObjectKind::wheelset || kind(b) == ObjectKind::frame || kind(b) == ObjectKind::body;
    if (vehicle_a == vehicle_b) continue;
    const btCollisionObject* part = vehicle_a ? a : b;
    const btCollisionObject* track = vehicle_a ? b : a;
    const ObjectKind tk = kind(track);
    if (tk != ObjectKind::sleeper && tk != ObjectKind::dcp) continue;

    // Impulse on the track object over this step, and where it acted.
    Vec3 impulse = Vec3::Zero();
    Vec3 normal_impulse = Vec3::Zero();  // the normal part alone
    Vec3 point = Vec3::Zero();
    double point_weight = 0, normal = 0;
    for (int c = 0; c < m->getNumContacts(); ++c) {
      const btManifoldPoint& p = m->getContactPoint(c);
      const btVector3 j = p.m_normalWorldOnB * p.m_appliedImpulse +
                          p.m_lateralFrictionDir1 * p.m_appliedImpulseLateral1 +
                          p.m_lateralFrictionDir2 * p.m_appliedImpulseLateral2;
      // Bullet pushes body A along the normal on B: B receives -j.
      impulse += (track == b ? -1.0 : 1.0) * to_eigen(j);
      normal_impulse += (track == b ? -1.0 : 1.0) * to_eigen(p.m_normalWorldOnB * p.m_appliedImpulse);
      normal += p.m_appliedImpulse;
      const double wgt = std::max(p.m_appliedImpulse, 1e-12);
      point += wgt * to_eigen(track == b ? p.getPositionWorldOnB() : p.getPositionWorldOnA());
      point_weight += wgt;
    }
    if (!(normal > 0)) continue;  // kept points that did not push this step
    point /= point_weight;

    // Which wheel: the side of the wheelset's centre the contact lies on.
    std::string who;
    int wheel_key = -1;
    if (kind(part) == ObjectKind::wheelset) {
      const int k = part->getUserIndex2();
      const btTransform& tr = part->getWorldTransform();
      const Vec3 axle = to_eigen(tr.getBasis().getColumn(1));
      const int side = (point - to_eigen(tr.getOrigin())).dot(axle) > 0 ? 0 : 1;
      wheel_key = 2 * k + side;
      who = infos[size_t(wheelsets[size_t(k)].index)].name + (side == 0 ? ".left" : ".right");
    } else {
      for (size_t r = 0; r < rigid.size(); ++r)
        if (rigid[r].get() == part) who = infos[r].name;
    }

    if (tk == ObjectKind::sleeper) {
      const int si = track->getUserIndex2();
      Sleeper& s = sleepers[size_t(si)];
      if (s.loose_body >= 0) continue;  // already broken
      struck.push_back(si);
      if (s.strike_impulse == 0) pending.push_back(si);
      s.strike_impulse += std::hypot(impulse.x(), impulse.y());
      if (wheel_key >= 0) note_sleeper_strike(t, wheel_key, si, who, strikes_now);
      if (scenario.track.sleepers.breakable && s.strike_impulse > scenario.track.sleepers.break_impulse)
        break_sleeper(si, s.strike_impulse);
    } else {
      Wall& w = walls[size_t(track->getUserIndex2())];
      const double station = station_of(point, w.cell_middle(static_cast<const ImpactTarget*>(track->getUserPointer())->cell));
      const int cell = std::clamp(int(std::upper_bound(w.cell_x.begin(), w.cell_x.end(), station) -
                                      w.cell_x.begin()) - 1,
                                  0, int(w.segment_force.size()) - 1);
      const Segment& seg = w.segments[size_t(cell)];
      // Pushed more along the track than across it or down: head-on.
      const Vec3 n_abs = seg.in_track(normal_impulse).cwiseAbs();
      const Vec3 j = seg.in_track(impulse);
      note_wall_contact(t, w, cell, who, std::abs(j.y()) / dt, std::abs(j.x()) / dt,
                        n_abs.x() > n_abs.y() && n_abs.x() > n_abs.z(), station);
    }
  }
  // A strike ends when the wheel leaves the sleeper; its impulse is kept
  // until the sleeper has been quiet for 10 ms.
  strikes_active = std::move(strikes_now);
  const int quiet_limit = std::max(1, int(std::lround(0.010 / dt)));
  std::erase_if(pending, [&](int i) {
    Sleeper& s = sleepers[size_t(i)];
    if (s.loose_body >= 0) return true;
    if (std::find(struck.begin(), struck.end(), i) != struck.end()) s.quiet_steps = 0;
    else if (++s.quiet_steps > quiet_limit) s.strike_impulse = 0, s.quiet_steps = 0;
    return s.strike_impulse == 0;
  });
  end_wall_step(t);
}

// --- energy and accessors ---

double World::mechanical_energy() const {
  const Impl& w = *impl_;
  const double g = w.scenario.simulation.gravity;
  double e = 0;
  auto body_energy = [g](const btRigidBody& b) {
    const double m = 1 / b.getInvMass();
    const btVector3 v = b.getLinearVelocity();
    const btMatrix3x3& r = b.getWorldTransform().getBasis();
    const btVector3 wl = r.transpose() * b.getAngularVelocity();
    const btVector3 inv = b.getInvInertiaDiagLocal();
    double rot = 0;
    for (int i = 0; i < 3; ++i) rot += inv[i] > 0 ? wl[i] * wl[i] / inv[i] : 0.0;
    return 0.5 * m * v.length2() + 0.5 * rot + m * g * b.getWorldTransform().getOrigin().z();
  };
  for (const auto& b : w.rigid) e += body_energy(*b);
  for (const auto& b : w.loose_sleepers) e += body_energy(*b);
  for (const Seat& seat : w.seat_defs) {
    const PrimarySuspensionSpec& ps = *seat.spec;
    const Vec3 d = w.seat_deflection(seat).first;
    const double lift = std::max(0.0, -(seat.static_compression + d.z()) - ps.lift_stop);
    const double gap_x = std::max(0.0, std::abs(d.x()) - ps.longitudinal_stop);
    const double gap_y = std::max(0.0, std::abs(d.y()) - ps.lateral_stop);
    e += seat.spring->energy(seat.static_compression + d.z()) +
         0.5 * (ps.longitudinal_stiffness * d.x() * d.x() + ps.lateral_stiffness * d.y() * d.y()) +
         0.5 * ps.solid_stiffness * (lift * lift + gap_x * gap_x + gap_y * gap_y);
  }
  for (const SideBearer& sb : w.bearers) {
    const BodyState& b = w.states[size_t(sb.car_body)];
    const BodyState& f = w.states[size_t(sb.frame)];
    const Mat3 rf = rotation_of(f);
    const Vec3 d = rf.transpose() * (b.position + rotation_of(b) * sb.body_local -
                                     f.position - rf * sb.frame_local);
    const double c = -d.z() - sb.link->side_bearer_gap;
    if (c > 0) e += 0.5 * sb.link->side_bearer_stiffness * c * c;
  }
  e += w.nest_energy();  // detailed frame model's spring nests
  e += w.secondary_energy();
  e += w.coupler_energy();
  e += w.impact_energy();  // the impact law's contacts, DCP segments and wall joints
  // Hertz wheel-rail and Bullet's compliant contacts store < 0.1 kJ: not counted.
  return e;
}

const std::vector<Event>& World::events() const { return impl_->events; }
int World::collision_object_count() const { return impl_->dynamics->getNumCollisionObjects(); }

bool World::wheel_on_rail(int wheelset, int side) const {
  return impl_->on_rail.at(size_t(wheelset))[size_t(side)];
}
double World::contact_table_share() const {
  const WheelRailContact& c = *impl_->contact;
  const double n = double(c.table_hits() + c.table_misses());
  return c.has_table() && n > 0 ? double(c.table_hits()) / n : std::nan("");
}
int World::sleepers_broken() const { return int(impl_->loose_sleepers.size()); }
std::vector<LoadCell> World::load_cells() const {
  std::vector<LoadCell> cells;
  for (const Wall& w : impl_->walls)
    for (size_t c = 0; c < w.segment_force.size(); ++c)
      // The design load: the anchorage's force, or with the solver's rigid
      // walls (impact_law: bullet) the contact force's 1 ms mean.
      cells.push_back({w.name, int(c), w.cell_x[c],  w.cell_x[c + 1],
                       impl_->crushing ? std::abs(w.segments[c].anchor_force) : w.segment_force[c],
                       impl_->crushing ? w.anchor_peak[c] : w.segment_peak[c],
                       impl_->crushing ? w.anchor_peak_time[c] : w.segment_peak_time[c], w.segment_force[c], w.segment_peak[c],
                       w.segment_peak_time[c], w.segment_peak_step[c], w.segment_impulse[c],
                       w.segments[c].u, w.displacement_peak[c], w.segments[c].state.yielded()});
  return cells;
}

void World::step() {
  Impl& w = *impl_;
  const auto t0 = Clock::now();
  w.update_track_window();
  w.apply_wheel_rail();
  w.update_hand_over();
  const auto t1 = Clock::now();
  w.apply_suspension();
  w.apply_secondaries();  // vehicles with a secondary suspension (world_secondary.cpp)
  w.apply_nests();  // detailed frame model only (world_detailed.cpp)
  w.apply_couplers();  // trains only
  w.apply_external_forces();
  w.apply_guide();
  const auto t_forces = Clock::now();
  if (w.crushing) {
    w.dynamics->detect_collisions();  // this step's contacts, for the impact law and the solver
    w.apply_impacts();  // last: each contact is resolved against the other forces
  }
  const auto t2 = Clock::now();
  w.dynamics->stepSimulation(w.dt, 0);
  ++w.steps;
  if (w.crushing) w.process_contacts();
  else w.process_solver_contacts();
  const auto t3 = Clock::now();
  w.read_states(false);
  w.check_state();
  const auto t4 = Clock::now();
  w.profile = {seconds(t3, t4), seconds(t0, t1), seconds(t1, t_forces), seconds(t_forces, t2), seconds(t2, t3),
               seconds(t0, t4)};
}

}  // namespace derail
