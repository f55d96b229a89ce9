// The detailed frame model of a three-piece bogie (docs/model.md, "Detailed
// frame model"): a bolster and two side frames as separate rigid bodies.
// Each side frame rests on its two axle boxes through the primary seats
// (world_step.cpp, unchanged); the bolster rests on the side frames'
// spring plates through one spring nest each, a force element applied by
// the loop like the seats (Bullet's springs soften stiff ones and have no
// compression-only law, DESIGN.md fact 3).
#include "world_impl.hpp"

namespace derail {
namespace {


// Where the bolster's end stands on its nest, in the side frame's axes.
struct NestDeflection {
  Mat3 side_rotation;
  Vec3 top;         // the nest top on the bolster, world [m]
  Vec3 d, dv;       // bolster point from the spring plate and its rate, side frame axes
  Vec3 tilt, spin;  // rotation of the bolster against the side frame (small angles) and its rate
};

NestDeflection deflection(const Nest& n, const BodyState& b, const BodyState& s) {
  NestDeflection x;
  x.side_rotation = rotation_of(s);
  const Mat3& rs = x.side_rotation;
  const Vec3 arm_b = rotation_of(b) * n.bolster_local;
  const Vec3 arm_s = rs * n.side_local;
  x.top = b.position + arm_b;
  x.d = rs.transpose() * (x.top - s.position - arm_s);
  x.dv = rs.transpose() * (b.velocity + b.angular_velocity.cross(arm_b) - s.velocity -
                           s.angular_velocity.cross(arm_s));
  // Relative rotation as twice the quaternion's vector part: the rotation
  // vector for the small angles the nest sees.
  Eigen::Quaterniond q = s.orientation.conjugate() * b.orientation;
  if (q.w() < 0) q.coeffs() *= -1;
  x.tilt = 2 * q.vec();
  x.spin = rs.transpose() * (b.angular_velocity - s.angular_velocity);
  return x;
}

}  // namespace

int World::Impl::build_detailed_frame(const BogieLayout& bogie, std::vector<int>& seat_bodies) {
  const VehicleSpec& v = scenario.vehicle;
  const BogieSpec& bg = *bogie.spec;
  const std::string& name = bogie.name;
  const Vec3 cg(bogie.x, 0, bg.frame.cg_height);
  // Bolster first: it keeps the frame's name, so instruments on bogie_1
  // (the study's bolster accelerometers) stay where they were.
  const std::vector<FrameBodyPart> parts = detailed_frame_parts(bg, v.wheelset);
  std::vector<int> ids;
  for (const FrameBodyPart& p : parts) {
    const BodyRole role = p.suffix.empty() ? BodyRole::BogieFrame : BodyRole::SideFrame;
    const int id = add_body(name + p.suffix, role, p.mass, p.inertia, shape_from(p.parts),
                            cg + p.offset, group::vehicle, group::vehicle_mask);
    describe_body(id, "frame", "", p.parts, colour_of("frame"));  // no mesh: drawn from its parts
    ids.push_back(id);
  }
  // The bolster (and its share of a car body) on the two nests, at rest.
  const double nest_load = (bogie.carried_mass + parts[0].mass) * scenario.simulation.gravity / 2;
  seat_bodies.clear();
  for (size_t i = 1; i < ids.size(); ++i) {
    side_frames.push_back({ids[i]});
    seat_bodies.push_back(ids[i]);
    nests.push_back({ids[0], ids[i], parts[i].offset, Vec3::Zero(),
                     nest_load / bg.detailed.vertical_stiffness});
  }
  return ids[0];
}

void World::Impl::apply_nests() {
  const DetailedFrameSpec& p = scenario.vehicle.bogie.detailed;
  for (const Nest& n : nests) {
    const BodyState& b = states[size_t(n.bolster)];
    const BodyState& s = states[size_t(n.side_frame)];
    const NestDeflection x = deflection(n, b, s);
    // On the bolster, side frame axes. Vertical: the coils push only
    // (friction-wedge damping with them); lifted beyond lift_stop the
    // wedges hold the bolster down. Across: coil shear, then the gibs.
    const double compression = n.static_compression - x.d.z();
    double fz =
        compression > 0
            ? std::max(0.0, p.vertical_stiffness * compression - p.vertical_damping * x.dv.z())
            : 0.0;
    fz -= stop_force(std::min(0.0, compression), p.lift_stop, p.stop_stiffness);
    const Vec3 f(-p.longitudinal_stiffness * x.d.x() - p.longitudinal_damping * x.dv.x(),
                 -p.lateral_stiffness * x.d.y() - p.lateral_damping * x.dv.y() +
                     stop_force(x.d.y(), p.lateral_stop, p.stop_stiffness),
                 fz);
    // Tilt and warp: the nest's springs, then the window's columns.
    const double ks = p.rotation_stop_stiffness;
    const Vec3 torque(-p.tilt_stiffness * x.tilt.x() - p.tilt_damping * x.spin.x() +
                          stop_force(x.tilt.x(), p.tilt_stop, ks),
                      -p.tilt_stiffness * x.tilt.y() - p.tilt_damping * x.spin.y() +
                          stop_force(x.tilt.y(), p.tilt_stop, ks),
                      -p.warp_stiffness * x.tilt.z() - p.warp_damping * x.spin.z() +
                          stop_force(x.tilt.z(), p.warp_stop, ks));
    const Vec3 force = x.side_rotation * f;
    const Vec3 moment = x.side_rotation * torque;
    // Both at the bolster's point (as the seats act at the axle box): the
    // stiffness acts in side frame axes, and only this point makes the
    // torque the gradient of the stored energy.
    rigid[size_t(n.bolster)]->applyForce(to_bt(force), to_bt(x.top - b.position));
    rigid[size_t(n.side_frame)]->applyForce(to_bt(-force), to_bt(x.top - s.position));
    rigid[size_t(n.bolster)]->applyTorque(to_bt(moment));
    rigid[size_t(n.side_frame)]->applyTorque(to_bt(-moment));
  }
}

double World::Impl::nest_energy() const {
  const DetailedFrameSpec& p = scenario.vehicle.bogie.detailed;
  double e = 0;
  for (const Nest& n : nests) {
    const NestDeflection x = deflection(n, states[size_t(n.bolster)], states[size_t(n.side_frame)]);
    const double compression = n.static_compression - x.d.z();
    const double c = std::max(0.0, compression);
    e += 0.5 * p.vertical_stiffness * c * c +
         stop_energy(std::min(0.0, compression), p.lift_stop, p.stop_stiffness);
    e += 0.5 * (p.longitudinal_stiffness * x.d.x() * x.d.x() +
                p.lateral_stiffness * x.d.y() * x.d.y()) +
         stop_energy(x.d.y(), p.lateral_stop, p.stop_stiffness);
    e += 0.5 * (p.tilt_stiffness * (x.tilt.x() * x.tilt.x() + x.tilt.y() * x.tilt.y()) +
                p.warp_stiffness * x.tilt.z() * x.tilt.z());
    const double ks = p.rotation_stop_stiffness;
    e += stop_energy(x.tilt.x(), p.tilt_stop, ks) + stop_energy(x.tilt.y(), p.tilt_stop, ks) +
         stop_energy(x.tilt.z(), p.warp_stop, ks);
  }
  return e;
}

}  // namespace derail
