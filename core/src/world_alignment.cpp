// The world on a curved track (docs/alignment.md): the vehicle set on the
// alignment at t = 0, and each wheelset's track frame for the wheel-rail
// element. Track objects are laid through to_world() (world_build.cpp). A
// straight track uses none of this: its world coordinates are the track's.
#include "world_impl.hpp"

namespace derail {
namespace {

// A rigid placement of straight-track coordinates q in the world: R q + t.
struct Placement {
  Mat3 r = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

}  // namespace

void World::Impl::place_on_alignment() {
  // Every body was built on the straight track, in track coordinates, with
  // its axes along the track's. Each bogie (frame, side frames and
  // wheelsets, rigidly) goes to the track frame at its centre's station; a
  // car body onto the chord between its two bogies' centres, so that its
  // pivots stay over them; every joint and spring between them keeps the
  // points it was built with.
  std::map<std::string, int> index_of;
  for (size_t i = 0; i < infos.size(); ++i) index_of[infos[i].name] = int(i);
  std::vector<Placement> placement(rigid.size());
  std::vector<Placement> of_bogie(layout.bogies.size());
  for (size_t b = 0; b < layout.bogies.size(); ++b) {
    const BogieLayout& bl = layout.bogies[b];
    const alignment::Frame f = alignment.at(bl.x);
    of_bogie[b] = {f.axes, f.origin - f.axes * Vec3(bl.x, 0, 0)};
    for (const std::string& name : {bl.name, bl.name + ".side_frame_left", bl.name + ".side_frame_right",
                                    bl.wheelsets[0], bl.wheelsets[1]})
      if (const auto it = index_of.find(name); it != index_of.end()) placement[size_t(it->second)] = of_bogie[b];
  }
  for (const CarLayout& car : layout.cars) {
    if (!car.body) continue;
    const BogieLayout& front = layout.bogies[size_t(car.front_bogie)];
    const BogieLayout& rear = layout.bogies[size_t(car.rear_bogie)];
    const alignment::Frame ff = alignment.at(front.x), fr = alignment.at(rear.x);
    const Vec3 x = (ff.origin - fr.origin).normalized();
    const Vec3 up = ff.axes.col(2) + fr.axes.col(2);
    const Vec3 z = (up - up.dot(x) * x).normalized();
    Placement p;
    p.r.col(0) = x;
    p.r.col(1) = z.cross(x);
    p.r.col(2) = z;
    p.t = (ff.origin + fr.origin) / 2 - p.r * Vec3((front.x + rear.x) / 2, 0, 0);
    placement[size_t(index_of.at(car.body_name()))] = p;
  }

  for (size_t i = 0; i < rigid.size(); ++i) {
    btRigidBody& b = *rigid[i];
    const Placement& p = placement[i];
    const Vec3 straight = to_eigen(b.getWorldTransform().getOrigin());
    btTransform t;
    t.setIdentity();
    t.setOrigin(to_bt(p.r * straight + p.t));
    const Eigen::Quaterniond q(p.r);
    t.setRotation(btQuaternion(q.x(), q.y(), q.z(), q.w()));
    b.setWorldTransform(t);
    b.setInterpolationWorldTransform(t);
    // Running along the curve: its velocity turned with it, and turning
    // about the vertical at speed x curvature.
    const double yaw_rate = scenario.vehicle.speed * alignment.at(straight.x()).curvature;
    b.setLinearVelocity(to_bt(p.r * to_eigen(b.getLinearVelocity())));
    b.setAngularVelocity(to_bt(p.r * to_eigen(b.getAngularVelocity()) + Vec3(0, 0, yaw_rate)));
    b.setInterpolationLinearVelocity(b.getLinearVelocity());
    b.setInterpolationAngularVelocity(b.getAngularVelocity());
  }
  dynamics->updateAabbs();
  for (size_t k = 0; k < dynamic_sources.size(); ++k) {
    const auto [body, sleeper] = dynamic_sources[k];
    if (body < 0) continue;
    SceneObject& o = scene.objects[size_t(scene.dynamic_objects[k])];
    const btTransform& t = rigid[size_t(body)]->getWorldTransform();
    const btQuaternion q = t.getRotation();
    o.pose.position = to_eigen(t.getOrigin());
    o.pose.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  }
}

BodyState World::Impl::wheelset_in_track(size_t k) const {
  const BodyState& s = states[size_t(wheelsets[k].index)];
  if (!curved) return s;
  const alignment::Frame& f = wheelset_frame[k];
  const Mat3 a = f.axes.transpose();
  BodyState l = s;
  l.position = a * (s.position - f.origin);
  l.orientation = Eigen::Quaterniond(a * rotation_of(s));
  l.velocity = a * s.velocity;
  l.angular_velocity = a * s.angular_velocity;
  l.acceleration = a * s.acceleration;
  return l;
}

alignment::Frame World::Impl::track_frame_at(const Vec3& p, double& station) const {
  station = alignment.project(p, station).s;
  return alignment.at(station);
}

double World::Impl::station_of(const Vec3& p, double hint) const {
  return curved ? alignment.project(p, hint).s : p.x();
}

TrackPoint World::track_point(const Vec3& p) const {
  const Impl& w = *impl_;
  if (!w.curved) return {p.x(), p.y(), p.z(), Mat3::Identity(), 0.0, 0.0};
  // Start from the station of the nearest wheelset (found this step), not
  // from a search of the whole line: the recorders ask this every step.
  double hint = -1, nearest = 20.0;  // [m] farther than this: search
  for (size_t k = 0; k < w.wheelset_station.size(); ++k)
    if (w.wheelset_station[k] >= 0)
      if (const double d = (w.wheelset_frame[k].origin - p).norm(); d < nearest) nearest = d, hint = w.wheelset_station[k];
  const alignment::Station st = w.alignment.project(p, hint);
  const alignment::Frame f = w.alignment.at(st.s);
  return {st.s, st.offset, st.height, f.axes, f.curvature, f.cant};
}

bool World::curved_track() const { return impl_->curved; }

}  // namespace derail
