// Secondary suspension of a car body on its bogies (docs/model.md,
// "Secondary suspension"): two air springs per bogie, a traction rod, a
// lateral bump stop, lateral and yaw dampers (SeriesDamper) and an anti-roll
// bar, force elements applied by the loop like the primary seats (Bullet's
// springs soften stiff ones, DESIGN.md fact 3). Every element acts between a
// point of the body and the frame point that coincides with it at rest,
// in the frame's axes, and pushes the frame at the body's point, so that the
// torques are the gradients of the stored energy.
#include "world_impl.hpp"

namespace derail {
namespace {

// Where a body point stands from its frame point, in the frame's axes.
struct Relative {
  Mat3 frame_rotation;
  Vec3 at;      // the body point, world [m]
  Vec3 d, dv;   // body point from frame point and its rate, frame axes
};

Relative relative(const BodyState& b, const BodyState& f, const Vec3& body_local, const Vec3& frame_local) {
  Relative r;
  r.frame_rotation = rotation_of(f);
  const PointMotion top = point_on(b, rotation_of(b) * body_local);
  const PointMotion bottom = point_on(f, r.frame_rotation * frame_local);
  r.at = top.position;
  r.d = r.frame_rotation.transpose() * (top.position - bottom.position);
  r.dv = r.frame_rotation.transpose() * (top.velocity - bottom.velocity);
  return r;
}

// Body-bogie roll [rad] about the frame's x (small angles: twice the
// relative quaternion's vector part, as the detailed frame's nests).
double relative_roll(const BodyState& b, const BodyState& f) {
  Eigen::Quaterniond q = f.orientation.conjugate() * b.orientation;
  if (q.w() < 0) q.coeffs() *= -1;
  return 2 * q.x();
}

}  // namespace

void World::Impl::build_secondary(int body, const BodySpec& spec, const Vec3& body_cg, const BogieLayout& bogie,
                                  int frame, double load) {
  const SecondarySuspensionSpec& s = *spec.secondary;
  const Vec3 frame_cg(bogie.x, 0, bogie.spec->frame.cg_height);
  const DamperSpec none{};
  SecondaryMount m{body, frame, &s, SeriesDamper(s.lateral_damper ? *s.lateral_damper : none),
                   SeriesDamper(s.yaw_dampers ? *s.yaw_dampers : none), {}, {}, {}, {}, {}, {}, {}, {}, 0.0, {}, 0.0};
  auto place = [&](const Vec3& at, Vec3& on_body, Vec3& on_frame) {
    on_body = at - body_cg;
    on_frame = at - frame_cg;
  };
  const double h = s.air_springs.height;
  place({bogie.x, 0, h}, m.centre_body, m.centre_frame);
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 0.5 : -0.5;
    place({bogie.x, side * s.air_springs.spacing, h}, m.spring_body[size_t(i)], m.spring_frame[size_t(i)]);
    if (s.yaw_dampers)
      place({bogie.x, side * s.yaw_dampers->spacing, s.yaw_dampers->height}, m.yaw_body[size_t(i)],
            m.yaw_frame[size_t(i)]);
  }
  if (s.lateral_damper) place({bogie.x, 0, s.lateral_damper->height}, m.lateral_body, m.lateral_frame);
  m.static_compression = load / 2 / s.air_springs.vertical_stiffness;
  mounts.push_back(m);
  secondary_states.push_back({bogie.name, {m.static_compression, m.static_compression}, {load / 2, load / 2}});
}

void World::Impl::apply_secondaries() {
  for (size_t i = 0; i < mounts.size(); ++i) {
    SecondaryMount& m = mounts[i];
    const SecondarySuspensionSpec& s = *m.spec;
    const AirSpringSpec& a = s.air_springs;
    const BodyState& b = states[size_t(m.car_body)];
    const BodyState& f = states[size_t(m.frame)];
    btRigidBody& body = *rigid[size_t(m.car_body)];
    btRigidBody& frame = *rigid[size_t(m.frame)];
    SecondaryState& out = secondary_states[i];
    // A force on the body, in frame axes, at the body point `r.at`; the
    // frame takes the opposite at the same point.
    auto push = [&](const Relative& r, const Vec3& local) {
      const Vec3 on_body = r.frame_rotation * local;
      body.applyForce(to_bt(on_body), to_bt(r.at - b.position));
      frame.applyForce(to_bt(-on_body), to_bt(r.at - f.position));
    };

    for (size_t k = 0; k < 2; ++k) {
      const Relative r = relative(b, f, m.spring_body[k], m.spring_frame[k]);
      const Vec3 force = air_spring_force(a, m.static_compression, r.d, r.dv);
      push(r, force);
      out.air_spring_compression[k] = m.static_compression - r.d.z();
      out.air_spring_force[k] = force.z();
    }

    // Traction rod (longitudinal) and lateral bump stop, at the bogie centre.
    const Relative centre = relative(b, f, m.centre_body, m.centre_frame);
    out.lateral_stop_force = stop_force(centre.d.y(), a.lateral_clearance, a.stop_stiffness);
    push(centre, {-s.traction_stiffness * centre.d.x(), out.lateral_stop_force, 0});

    if (s.lateral_damper) {
      const Relative r = relative(b, f, m.lateral_body, m.lateral_frame);
      const SeriesDamper::Step st = m.lateral_damper.step(r.d.y(), r.dv.y(), m.lateral_stroke, dt);
      m.lateral_stroke = st.stroke;
      out.lateral_damper_force = st.force;
      push(r, {0, -st.force, 0});
    }
    if (s.yaw_dampers) {
      for (size_t k = 0; k < 2; ++k) {
        const Relative r = relative(b, f, m.yaw_body[k], m.yaw_frame[k]);
        const SeriesDamper::Step st = m.yaw_damper.step(r.d.x(), r.dv.x(), m.yaw_stroke[k], dt);
        m.yaw_stroke[k] = st.stroke;
        out.yaw_damper_force[k] = st.force;
        push(r, {-st.force, 0, 0});
      }
    }
    if (s.anti_roll_stiffness > 0) {
      const Vec3 torque = rotation_of(f) * Vec3(-s.anti_roll_stiffness * relative_roll(b, f), 0, 0);
      body.applyTorque(to_bt(torque));
      frame.applyTorque(to_bt(-torque));
    }
  }
}

double World::Impl::secondary_energy() const {
  double e = 0;
  for (const SecondaryMount& m : mounts) {
    const SecondarySuspensionSpec& s = *m.spec;
    const AirSpringSpec& a = s.air_springs;
    const BodyState& b = states[size_t(m.car_body)];
    const BodyState& f = states[size_t(m.frame)];
    for (size_t k = 0; k < 2; ++k)
      e += air_spring_energy(a, m.static_compression, relative(b, f, m.spring_body[k], m.spring_frame[k]).d);
    const Vec3 d = relative(b, f, m.centre_body, m.centre_frame).d;
    e += 0.5 * s.traction_stiffness * d.x() * d.x() + stop_energy(d.y(), a.lateral_clearance, a.stop_stiffness);
    if (s.lateral_damper)
      e += m.lateral_damper.energy(relative(b, f, m.lateral_body, m.lateral_frame).d.y(), m.lateral_stroke);
    if (s.yaw_dampers)
      for (size_t k = 0; k < 2; ++k)
        e += m.yaw_damper.energy(relative(b, f, m.yaw_body[k], m.yaw_frame[k]).d.x(), m.yaw_stroke[k]);
    const double roll = relative_roll(b, f);
    e += 0.5 * s.anti_roll_stiffness * roll * roll;
  }
  return e;
}

const std::vector<SecondaryState>& World::secondaries() const { return impl_->secondary_states; }

}  // namespace derail
