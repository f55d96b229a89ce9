// core/sim: impacts of the vehicle's steel parts on the track's concrete
// and fastenings (issue 14). Bullet finds the contacts (its narrow phase,
// run at the start of the step); the solver never sees these pairs
// (SeamlessDispatcher::solver_ignores). Their forces come from the crushing
// law (impact/impact.hpp) and are applied like any other force element,
// and the DCP segments move on their anchorages. Then the bookkeeping:
// sleeper strikes and breaks, wall contact episodes, load cells.
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <tuple>
#include <cmath>
#include <cstdio>

#include "world_impl.hpp"

namespace derail {
namespace {

// Manifold points up to this far apart are contacts still to close: the
// step resolves the approach from the gap (resolve_normal), so an impact
// begins when the surfaces meet, not a step after.
constexpr double kSpeculativeGap = 0.005;  // [m]

// A gap's normal within ~25 degrees of one of the target's face normals
// (cosine).
constexpr double kFaceNormal = 0.9;

// Points within this of a contact's deepest one count towards its centre.
constexpr double kClusterDepth = 0.002;  // [m]

// A dent is where the part pressed: contact further than this from it
// meets fresh material.
constexpr double kDentRadius = 0.02;  // [m]

// A contact on the next box of a run carries the groove of the part's
// contact on the box it leaves when their points are this close.
constexpr double kGrooveCarry = 0.05;  // [m]

// Contact states not touched for this long are forgotten.
constexpr long kForgetSteps = 200;

// Inverse effective mass of a rigid body at `arm` from its centre of mass
// along the unit direction `dir`.
double inverse_mass_along(const btRigidBody& b, const Vec3& arm, const Vec3& dir) {
  const Vec3 rn = arm.cross(dir);
  return b.getInvMass() + rn.dot(to_eigen(b.getInvInertiaTensorWorld()) * rn);
}

// Acceleration of the point at `arm` from a body's centre of mass, from the
// forces applied to it so far this step and gravity (Bullet adds gravity
// in the step), without the centripetal term.
Vec3 applied_acceleration(const btRigidBody& b, const Vec3& arm) {
  if (b.getInvMass() == 0) return Vec3::Zero();
  const Vec3 linear = to_eigen(b.getTotalForce()) * b.getInvMass() + to_eigen(b.getGravity());
  const Vec3 angular = to_eigen(b.getInvInertiaTensorWorld()) * to_eigen(b.getTotalTorque());
  return linear + angular.cross(arm);
}

bool is_vehicle(const btCollisionObject* o) {
  const ObjectKind k = ObjectKind(o->getUserIndex());
  return k == ObjectKind::wheelset || k == ObjectKind::frame || k == ObjectKind::body;
}

// Area [m^2] of a disk of radius r lying in a vertical plane between two
// heights, given as the disk centre's height above each (`above_top`
// above the upper one, `above_bottom` above the lower one).
double disk_between(double r, double above_top, double above_bottom) {
  // The part of the disk beyond a chord at signed distance h from the centre.
  auto beyond = [r](double h) {
    h = std::clamp(h, -r, r);
    return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
  };
  return std::max(0.0, beyond(above_top) - beyond(above_bottom));
}

// Area [m^2] over which a box part's face pressed flat on a face of the
// target box (world pose `target`, half extents `target_half`) bears: the
// overlap, in the face's plane, of the target's face and the part's
// extent there (the part's box, centre `centre`, axes `axes`, half extents
// `half`, bounded along the target's axes: exact for aligned boxes, larger
// when the part is turned about the normal).
double face_overlap(const Vec3& centre, const Mat3& axes, const Vec3& half, const btTransform& target,
                    const Vec3& target_half, const Vec3& normal) {
  const Mat3 to_target = to_eigen(target.getBasis()).transpose();
  const Vec3 c = to_eigen(target.invXform(to_bt(centre)));
  const Mat3 a = to_target * axes;
  const Vec3 n = to_target * normal;
  int face = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) > std::abs(n[face])) face = k;
  double area = 1;
  for (int i = 0; i < 3; ++i) {
    if (i == face) continue;
    const double reach = a.row(i).cwiseAbs().dot(half);
    area *= std::max(0.0, std::min(c[i] + reach, target_half[i]) - std::max(c[i] - reach, -target_half[i]));
  }
  return area;
}

}  // namespace

bool World::Impl::impact_pair(const btCollisionObject* a, const btCollisionObject* b) {
  return (is_vehicle(a) && b->getUserPointer() != nullptr) || (is_vehicle(b) && a->getUserPointer() != nullptr);
}

ImpactTarget& World::Impl::add_impact_target(btCollisionObject& obj, const MaterialSpec& material, ObjectKind kind,
                                             int index, const std::string& name) {
  impact_targets.push_back({&material, kind, index, -1, int(impact_targets.size()), 0, 0, 0, name});
  obj.setUserPointer(&impact_targets.back());
  return impact_targets.back();
}

void World::Impl::describe_contact_parts(int body, const std::vector<ScenePart>& parts) {
  std::vector<PartShape>& out = part_shapes[size_t(body)];
  out.clear();
  for (const ScenePart& p : parts) {
    PartShape s;
    s.cylinder = p.kind == ScenePart::Kind::CylinderY;
    s.offset = p.offset;
    if (s.cylinder) {
      s.radius = p.half_extents.x();
      s.width = 2 * p.half_extents.y();  // along the axle (body y)
    } else {
      s.width = 2 * p.half_extents.minCoeff();
      s.half = p.half_extents;
    }
    out.push_back(s);
  }
}

void World::Impl::apply_impacts() {
  impact_records.clear();
  for (Wall& w : walls)
    for (Segment& seg : w.segments) seg.contact_force = 0;

  // Gather: one contact per child shape of a part and per face of the
  // target it presses (points whose normals lie within ~25 degrees of the
  // deepest one's), at its deepest point's depth and normal, acting at the
  // depth-weighted centre of its points.
  struct Gathered {
    const btCollisionObject* part_obj;
    const btCollisionObject* target_obj;
    int child, cluster;
    double depth;
    Vec3 normal, point, on_target;
  };
  static thread_local std::vector<Gathered> found;  // kept: no allocation per step
  found.clear();
  const int n = dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    if (m->getNumContacts() == 0) continue;
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    if (!impact_pair(a, b)) continue;
    const bool part_is_a = is_vehicle(a);
    const std::size_t first = found.size();
    std::array<bool, 4> taken{};
    for (int pass = 0; pass < 4; ++pass) {
      // The deepest point not yet taken starts a contact (a gap, < 0, when
      // the surfaces are still apart).
      int seed = -1;
      double deepest = -kSpeculativeGap;
      for (int c = 0; c < m->getNumContacts(); ++c)
        if (!taken[size_t(c)] && -double(m->getContactPoint(c).getDistance()) > deepest)
          deepest = -double(m->getContactPoint(c).getDistance()), seed = c;
      if (seed < 0) break;
      const btManifoldPoint& sp = m->getContactPoint(seed);
      const int child = part_is_a ? sp.m_index0 : sp.m_index1;
      // Bullet's normal on B points towards A; ours from the target into the part.
      const Vec3 normal = (part_is_a ? 1.0 : -1.0) * to_eigen(sp.m_normalWorldOnB);
      if (deepest < 0) {
        // A gap is resolved along a fixed normal through the step: only a
        // target's face gives one. A gap to an edge or a corner (whose
        // normal turns as the part slides past it, as a wheel passes the
        // flush joint of two load cells) waits until it closes.
        const Mat3 basis = to_eigen((part_is_a ? b : a)->getWorldTransform().getBasis());
        if ((basis.transpose() * normal).cwiseAbs().maxCoeff() < kFaceNormal) {
          taken[size_t(seed)] = true;
          continue;
        }
      }
      Gathered g{part_is_a ? a : b, part_is_a ? b : a, child, 0, deepest, normal, Vec3::Zero(),
                 to_eigen(part_is_a ? sp.getPositionWorldOnB() : sp.getPositionWorldOnA())};
      for (std::size_t j = first; j < found.size(); ++j) g.cluster += found[j].child == child ? 1 : 0;
      double total = 0;
      for (int c = 0; c < m->getNumContacts(); ++c) {
        const btManifoldPoint& p = m->getContactPoint(c);
        const double d = -double(p.getDistance());
        const Vec3 nc = (part_is_a ? 1.0 : -1.0) * to_eigen(p.m_normalWorldOnB);
        if (taken[size_t(c)] || (part_is_a ? p.m_index0 : p.m_index1) != child || nc.dot(normal) < 0.9) continue;
        taken[size_t(c)] = true;
        const double share = d - (deepest - kClusterDepth);
        if (share <= 0) continue;
        g.point += share * (to_eigen(p.getPositionWorldOnA()) + to_eigen(p.getPositionWorldOnB())) / 2;
        total += share;
      }
      g.point /= total;
      found.push_back(g);
    }
  }
  // Each contact is resolved on its own (resolve_normal); a body's
  // simultaneous contacts pressing the same way (normals within 45 degrees)
  // share its mass, so that together they do not stop it more than once.
  // Its explicit friction is shared among all its contacts.
  static thread_local std::vector<double> sharing, per_body;
  sharing.assign(found.size(), 0.0), per_body.assign(found.size(), 0.0);
  for (size_t i = 0; i < found.size(); ++i)
    for (const Gathered& o : found)
      if (o.part_obj == found[i].part_obj) {
        per_body[i] += 1;
        sharing[i] += o.normal.dot(found[i].normal) > 0.7 ? 1 : 0;
      }

  for (size_t gi = 0; gi < found.size(); ++gi) {
    const Gathered& g = found[gi];
    const btCollisionObject* part_obj = g.part_obj;
    const btCollisionObject* target_obj = g.target_obj;
    ImpactTarget& target = *static_cast<ImpactTarget*>(target_obj->getUserPointer());
    const int child = g.child;
    const double depth = g.depth;
    const Vec3& normal = g.normal;
    const Vec3& point = g.point;
    const Vec3& on_target = g.on_target;
    const int body = rigid_index(part_obj);
    btRigidBody& part = *rigid[size_t(body)];
    const BodyState& ps = states[size_t(body)];
    const std::vector<PartShape>& shapes_of_part = part_shapes[size_t(body)];
    const PartShape& shape = shapes_of_part[size_t(std::clamp(child, 0, int(shapes_of_part.size()) - 1))];

    // The target: a box, by its local coordinates; an edge where the point
    // lies near two of its faces.
    const btTransform& tt = target_obj->getWorldTransform();
    const auto* box = static_cast<const btBoxShape*>(target_obj->getCollisionShape());
    const Vec3 half = to_eigen(box->getHalfExtentsWithMargin());
    const Vec3 local = to_eigen(tt.invXform(to_bt(on_target)));
    const double tol = std::max(0.005, 2 * std::max(0.0, depth));
    int near_faces = 0;
    for (int k = 0; k < 3; ++k) near_faces += std::abs(local[k]) > half[k] - tol ? 1 : 0;

    // The contact's shape (docs/model.md "Impacts"):
    //  - a flat steel face pressed flat onto a face of the target (a box
    //    part's face, a wheel's side face) bears on their whole overlap and
    //    does not crush: elastic;
    //  - a wheel's side face on the target's top arris crushes the arris
    //    along the disk's chord at that height (edge);
    //  - a wheel's rim crushes what it strikes under the curved rim (curved
    //    face), on a face or on an edge;
    //  - a box part's edge or corner crushes what it strikes (edge).
    // The struck material is confined under a face, not at its edges.
    const Mat3 rp = rotation_of(ps);
    const bool at_edge = near_faces >= 2;
    // A cylinder bears over no more of its length than the target spans along its axis.
    impact::ContactShape cs{impact::ContactShape::Kind::edge, shape.width, 0};
    bool flat = false;
    if (shape.cylinder) {
      btVector3 lo, hi;
      target_obj->getCollisionShape()->getAabb(tt, lo, hi);
      cs.width = std::min(shape.width, to_eigen(hi - lo).dot(rp.col(1).cwiseAbs()));
      if (std::abs(normal.dot(rp.col(1))) > 0.7) {
        const Vec3 centre = ps.position + rp * shape.offset;
        const double below = centre.z() - hi.z();
        const double chord = below > 0 ? 2 * std::sqrt(std::max(0.0, shape.radius * shape.radius - below * below))
                                       : 2 * shape.radius;
        cs.width = std::min(chord, double(hi.x() - lo.x()));  // no longer than the target along the disk
        // Flat on the face, the disk bears where it overlaps the face:
        // between the target's top and bottom, no longer than the target.
        cs.area = std::min(disk_between(shape.radius, centre.z() - hi.z(), centre.z() - lo.z()),
                           double(hi.x() - lo.x()) * double(hi.z() - lo.z()));
        flat = !at_edge && cs.area > 0;
      } else {
        // On an edge too: a rim pressed into an arris bears on the faces
        // beside it as the round rim sinks, as it does on a face.
        cs = {impact::ContactShape::Kind::curved_face, cs.width, shape.radius};
      }
    } else {
      for (int k = 0; k < 3; ++k) flat = flat || std::abs(normal.dot(rp.col(k))) > 0.97;
      if (flat && !at_edge) cs.area = face_overlap(ps.position + rp * shape.offset, rp, shape.half, tt, half, normal);
      flat = flat && !at_edge && cs.area > 0;
    }
    if (flat) cs.kind = impact::ContactShape::Kind::flat;
    const MaterialSpec& tm = *target.material;
    const MaterialSpec& steel = scenario.materials.steel;
    double pressure = tm.strength * (at_edge ? 1.0 : tm.confinement);

    // Effective mass along the normal, both sides.
    const Vec3 arm = point - ps.position;
    double inv_m = inverse_mass_along(part, arm, normal);
    const btRigidBody* loose = target.kind == ObjectKind::sleeper ? btRigidBody::upcast(target_obj) : nullptr;
    Segment* seg = target.cell >= 0 ? &walls[size_t(target.index)].segments[size_t(target.cell)] : nullptr;
    if (loose) inv_m += inverse_mass_along(*loose, point - to_eigen(loose->getCenterOfMassPosition()), normal);
    if (seg) inv_m += normal.dot(seg->across) * normal.dot(seg->across) / seg->mass;
    const double k = impact::elastic_stiffness(
        impact::effective_modulus(steel.youngs_modulus, steel.poisson_ratio, tm.youngs_modulus, tm.poisson_ratio),
        cs.width);

    // The sliding velocity of the part on the target at the point.
    Vec3 v_rel = ps.velocity + ps.angular_velocity.cross(arm);
    if (loose)
      v_rel -= to_eigen(loose->getVelocityInLocalPoint(to_bt(point) - loose->getCenterOfMassPosition()));
    if (seg) v_rel -= seg->v * seg->across;
    // The other forces' share in the approach (the segments' are slow).
    Vec3 a_rel = applied_acceleration(part, arm);
    if (loose) a_rel -= applied_acceleration(*loose, point - to_eigen(loose->getCenterOfMassPosition()));

    // This part's contact state on this target. A contact keeps the shape
    // it began with while it lasts (a part sliding on carries its groove
    // along); a new one near an old dent finds it, elsewhere fresh material.
    const int part_key = 4 * child + g.cluster;
    ContactState& st = contact_states[{body, part_key, target.id}];
    // Untouched for kForgetSteps, it is forgotten: found again, it is new
    // (the map itself is swept of such states now and then, below).
    if (steps - 1 - st.last_step > kForgetSteps) st = ContactState{};
    const bool joined = target_obj->getUserIndex3() > 0;  // a box laid end to end with the next (seam_filter)
    bool carried = false;
    if (st.last_step == steps - 1) {
      cs = st.shape;
      pressure = st.pressure;
    } else {
      if ((local - st.dent_local).norm() > kDentRadius) st.crush = {}, st.offset = 0;
      st.dent_local = local;
      st.shape = cs;
      st.pressure = pressure;
      // A groove runs on across the joint of two boxes laid end to end (a
      // wall's load cells, the slab's pieces): the part's contact on the
      // box it leaves (with any of its shapes: the tread, then the flange)
      // carries its indentation to the next, which is the same concrete.
      // Without this the next box's fresh face stood a groove's depth
      // proud, and a wheel rolling in the groove struck it head-on.
      if (joined)
        for (auto it = contact_states.lower_bound({body, std::numeric_limits<int>::min(), 0});
             it != contact_states.end() && std::get<0>(it->first) == body; ++it) {
          const ContactState& o = it->second;
          if (&o == &st || o.last_step != steps - 1 || !o.joined || (o.point - point).norm() > kGrooveCarry ||
              o.normal.dot(normal) < kFaceNormal)
            continue;
          st.crush.permanent = o.crush.permanent;
          st.offset = o.offset;
          carried = true;
          break;
        }
    }
    st.point = point;
    st.normal = normal;
    st.joined = joined;
    // The contact's own indentation: the geometry's, plus what the last
    // steps' resolution ran ahead of the bodies' step (offset).
    impact::NormalMotion motion{depth + st.offset, -v_rel.dot(normal), inv_m * sharing[gi], -a_rel.dot(normal)};
    if (st.last_step != steps - 1 && !carried && motion.depth > st.crush.permanent) {
      // A contact found already inside the surface (its gap closed within
      // the last step, faster than the speculative margin, or the part was
      // carried into the object sideways: a DCP segment pushed back past
      // its neighbour's face, a feature switch in the narrow phase) is
      // resolved from the moment of touch: its overlap becomes its offset,
      // so that no elastic energy appears from nothing.
      st.offset += st.crush.permanent - motion.depth;
      motion.depth = st.crush.permanent;
    }
    st.last_step = steps;
    const double dissipated_before = st.crush.dissipated;
    // The elastic branch is damped to the material's restitution.
    const double damping = 2 * impact::damping_ratio(tm.restitution) * std::sqrt(k / motion.inverse_mass);
    const impact::NormalStep resolved = impact::resolve_normal(cs, motion, k, damping, pressure, dt, st.crush);
    // The bodies move by the step's end velocity times dt; the resolution
    // followed the velocity through the step. Its lead is kept. The end
    // velocity is the bodies' own response to the impulse (inv_m), not the
    // shared mass the resolution used.
    const double end_rate = motion.rate + motion.external * dt - resolved.impulse * inv_m;
    st.offset += resolved.depth - motion.depth - end_rate * dt;
    st.stiffness = k;
    st.elastic = resolved.elastic;
    target.deepest_dent = std::max(target.deepest_dent, st.crush.permanent);
    target.crushing_energy += st.crush.dissipated - dissipated_before;
    const double fn = resolved.impulse / dt;
    target.peak_force = std::max(target.peak_force, fn);
    if (!(fn > 0)) continue;

    // Coulomb friction against the sliding at the point, no more than what
    // stops the sliding within this step (explicit friction stays stable).
    const Vec3 vt = v_rel - v_rel.dot(normal) * normal;
    Vec3 force = fn * normal;
    if (const double speed = vt.norm(); speed > 1e-9) {
      const Vec3 dir = vt / speed;
      double inv_t = inverse_mass_along(part, arm, dir);
      if (loose) inv_t += inverse_mass_along(*loose, point - to_eigen(loose->getCenterOfMassPosition()), dir);
      if (seg) inv_t += dir.dot(seg->across) * dir.dot(seg->across) / seg->mass;
      force -= std::min(tm.friction * fn, speed / (inv_t * dt * per_body[gi])) * dir;
    }
    part.applyForce(to_bt(force), to_bt(arm));
    if (loose)
      const_cast<btRigidBody*>(loose)->applyForce(to_bt(-force), to_bt(point) - loose->getCenterOfMassPosition());
    if (seg) seg->contact_force -= force.dot(seg->across);
    impact_records.push_back({body, &target, -force, point, fn});
  }
  if (steps % kForgetSteps == 0)
    std::erase_if(contact_states, [this](const auto& kv) { return steps - kv.second.last_step > kForgetSteps; });
  move_segments();
}

// Each DCP segment moves across the track on its anchorage, carrying its
// boxes, and pulls its neighbours through the wall's joint stiffness. The
// anchorage (soft, and the one that yields) is explicit; the joints, as
// stiff as the concrete beam, are implicit: a tridiagonal solve per wall
// (backward Euler on them, stable at any step).
void World::Impl::move_segments() {
  const double t = double(steps) * dt;
  for (Wall& w : walls) {
    const size_t n = w.segments.size();
    bool moving = false;
    for (const Segment& s : w.segments) moving = moving || s.contact_force != 0 || s.u != 0 || s.v != 0;
    if (!moving) {
      for (Segment& s : w.segments) s.anchor_force = 0;
      continue;
    }
    // (m/dt + dt K) v' = m/dt v + F_contact - F_anchorage - K u, K the joints.
    std::vector<double> diag(n), upper(n, 0.0), rhs(n);
    for (size_t c = 0; c < n; ++c) {
      Segment& seg = w.segments[c];
      const bool was_yielded = seg.state.yielded();
      const double anchorage = impact::anchorage_force(seg.law, seg.u, seg.v, seg.state);
      if (!was_yielded && seg.state.yielded())
        events.push_back({t, "dcp_anchor_yield", w.name,
                          "segment " + std::to_string(c) + " anchorage past its strength", seg.law.strength});
      diag[c] = seg.mass / dt;
      rhs[c] = seg.mass / dt * seg.v + seg.contact_force - anchorage;
    }
    for (size_t c = 0; c + 1 < n; ++c) {
      const double k = w.segments[c].joint_stiffness;
      const double stretch = w.segments[c].u - w.segments[c + 1].u;
      diag[c] += dt * k, diag[c + 1] += dt * k, upper[c] = -dt * k;
      rhs[c] -= k * stretch, rhs[c + 1] += k * stretch;
    }
    // Thomas algorithm (the matrix is symmetric and diagonally dominant).
    for (size_t c = 1; c < n; ++c) {
      const double f = upper[c - 1] / diag[c - 1];
      diag[c] -= f * upper[c - 1];
      rhs[c] -= f * rhs[c - 1];
    }
    for (size_t c = n; c-- > 0;)
      w.segments[c].v = (rhs[c] - (c + 1 < n ? upper[c] * w.segments[c + 1].v : 0.0)) / diag[c];
    for (Segment& seg : w.segments) {
      seg.u += seg.v * dt;
      impact::AnchorageState probe = seg.state;
      seg.anchor_force = impact::anchorage_force(seg.law, seg.u, seg.v, probe);
      for (size_t o = 0; o < seg.objects.size(); ++o) {
        btCollisionObject* obj = track_objects[size_t(seg.objects[o])].get();
        btTransform tr = seg.laid[o];
        tr.setOrigin(tr.getOrigin() + to_bt(seg.u * seg.across));
        obj->setWorldTransform(tr);
        if (obj->getBroadphaseHandle()) dynamics->updateSingleAabb(obj);
      }
    }
  }
}

double World::Impl::impact_energy() const {
  double e = 0;
  // The elastic energy of the impact contacts at the last step's end.
  for (const auto& [key, st] : contact_states)
    if (st.last_step == steps - 1) e += 0.5 * st.stiffness * st.elastic * st.elastic;
  for (const Wall& w : walls)
    for (const Segment& s : w.segments) {
      const double elastic = s.u - s.state.plastic;
      e += 0.5 * s.mass * s.v * s.v + 0.5 * s.law.stiffness * elastic * elastic;
    }
  for (const Wall& w : walls)
    for (size_t c = 0; c + 1 < w.segments.size(); ++c) {
      const double stretch = w.segments[c].u - w.segments[c + 1].u;
      e += 0.5 * w.segments[c].joint_stiffness * stretch * stretch;
    }
  return e;
}

std::vector<Damage> World::damage() const {
  std::vector<Damage> out;
  for (const ImpactTarget& t : impl_->impact_targets) {
    if (!(t.peak_force > 0)) continue;
    const std::string what = t.kind == ObjectKind::dcp
                                 ? impl_->walls[size_t(t.index)].name + " segment " + std::to_string(t.cell)
                                 : t.name;
    const char* kind = t.kind == ObjectKind::sleeper  ? "sleeper"
                       : t.kind == ObjectKind::dcp    ? "dcp"
                       : t.kind == ObjectKind::slab   ? "slab"
                       : t.kind == ObjectKind::barrier ? "barrier"
                       : t.kind == ObjectKind::fastener ? "fastener"
                                                        : "track";
    out.push_back({what, kind, t.deepest_dent, t.crushing_energy, t.peak_force});
  }
  return out;
}

int World::Impl::rigid_index(const btCollisionObject* o) const {
  for (size_t r = 0; r < rigid.size(); ++r)
    if (rigid[r].get() == o) return int(r);
  return -1;
}

// --- sleepers and DCP walls: contact bookkeeping of this step's impacts ---

void World::Impl::break_sleeper(int index, double force) {
  Sleeper& s = sleepers[size_t(index)];
  btCollisionObject* held = track_objects[size_t(s.object)].get();
  const SleeperSpec& spec = scenario.track.sleepers;
  btCollisionShape* shape = held->getCollisionShape();
  const btTransform pose = held->getWorldTransform();
  // Struck, so in the track window: out of it for good.
  dynamics->removeCollisionObject(held);
  if (track_pairs) track_pairs->forget(held);
  ++track_epoch;
  track_slots[size_t(s.object)].retired = true;
  track_slots[size_t(s.object)].in_world = false;
  const auto pos = std::find(track_by_x0.begin(), track_by_x0.end(), s.object) - track_by_x0.begin();
  track_in_world.erase(std::remove(track_in_world.begin(), track_in_world.end(), int(pos)), track_in_world.end());
  // A box's principal inertia.
  const double m = spec.mass, a = spec.width, b = spec.length, c = spec.height;
  const btVector3 inertia(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12);
  btRigidBody::btRigidBodyConstructionInfo info(m, nullptr, shape, inertia);
  info.m_startWorldTransform = pose;
  auto body = std::make_unique<btRigidBody>(info);
  const MaterialSpec& concrete = scenario.materials.concrete;
  body->setFriction(concrete.friction);
  body->setContactStiffnessAndDamping(concrete.stiffness, concrete.damping);
  body->setUserIndex(int(ObjectKind::sleeper));
  body->setUserIndex2(index);
  // Its contacts with the vehicle stay with the impact law, its dents with it.
  body->setUserPointer(held->getUserPointer());
  body->setActivationState(DISABLE_DEACTIVATION);
  dynamics->addRigidBody(body.get(), group::loose, group::loose_mask);
  s.loose_body = int(loose_sleepers.size());
  loose_sleepers.push_back(std::move(body));
  if (s.dynamic_source >= 0)  // in the pose log: it moves from now on
    moving_sources.insert(std::lower_bound(moving_sources.begin(), moving_sources.end(), s.dynamic_source),
                          s.dynamic_source);
  events.push_back({double(steps) * dt, "sleeper_broken", "sleeper_" + std::to_string(index),
                    "loose body from now on", force});
}

std::string World::Impl::part_name(const ImpactRecord& r, int* wheel_key) const {
  *wheel_key = -1;
  const BodyInfo& info = infos[size_t(r.body)];
  if (info.role != BodyRole::Wheelset) return info.name;
  // Which wheel: the side of the wheelset's centre the contact lies on.
  const int k = rigid[size_t(r.body)]->getUserIndex2();
  const BodyState& s = states[size_t(r.body)];
  const int side = (r.point - s.position).dot(s.orientation * Vec3::UnitY()) > 0 ? 0 : 1;
  *wheel_key = 2 * k + side;
  return info.name + (side == 0 ? ".left" : ".right");
}

// A wheel on a held sleeper this step: a sleeper_strike event when it was
// not on it the step before (either contact bookkeeping).
void World::Impl::note_sleeper_strike(double t, int wheel_key, int si, const std::string& who,
                                      std::vector<std::pair<int, int>>& strikes_now) {
  strikes_now.push_back({wheel_key, si});
  if (std::find(strikes_active.begin(), strikes_active.end(), std::make_pair(wheel_key, si)) != strikes_active.end())
    return;
  const Sleeper& s = sleepers[size_t(si)];
  std::string detail = "sleeper " + std::to_string(si) + " from the track start";
  if (device_end >= 0 && s.x > device_end) {
    int count = 0;
    for (const Sleeper& o : sleepers) count += (o.x > device_end && o.x <= s.x) ? 1 : 0;
    detail = "sleeper " + std::to_string(count) + " after the device";
  }
  events.push_back({t, "sleeper_strike", who, detail, 0});
}

// A part pressing on load cell `cell` of wall `w` this step with lateral
// force fy and longitudinal fx (either contact bookkeeping): the cell's
// force, the part's contact episode (a dcp_contact event when it begins)
// and, when it pushes the wall more along the track than across it or down
// (`head_on`: it struck the wall's end or a flare's nose), a dcp_end_strike
// event that keeps the episode's largest longitudinal force.
void World::Impl::note_wall_contact(double t, Wall& w, int cell, const std::string& who, double fy, double fx,
                                    bool head_on, double x) {
  w.segment_force[size_t(cell)] += fy;
  w.force += fy;
  auto episode = std::find_if(w.in_contact.begin(), w.in_contact.end(),
                              [&who](const Wall::Episode& e) { return e.part == who; });
  if (episode == w.in_contact.end()) {
    events.push_back({t, "dcp_contact", w.name,
                      (w.touched ? "contact: " : "first contact: ") + who + ", segment " + std::to_string(cell), 0});
    w.touched = true;
    w.in_contact.push_back({who, 0, -1});
    episode = w.in_contact.end() - 1;
  } else {
    episode->quiet_steps = -1;  // touched this step (counted up to 0 in end_wall_step)
  }
  if (head_on && episode->end_strike < 0) {
    episode->end_strike = int(events.size());
    char at[40];
    std::snprintf(at, sizeof at, ", x = %.2f m", x);
    events.push_back({t, "dcp_end_strike", w.name, who + ", segment " + std::to_string(cell) + at, fx});
  }
  if (episode->end_strike >= 0)
    events[size_t(episode->end_strike)].value = std::max(events[size_t(episode->end_strike)].value, fx);
}

void World::Impl::begin_wall_step() {
  for (Wall& w : walls) {
    std::fill(w.segment_force.begin(), w.segment_force.end(), 0.0);
    w.force = 0;
  }
}

void World::Impl::process_contacts() {
  const double t = double(steps) * dt;
  begin_wall_step();
  std::vector<std::pair<int, int>> strikes_now;
  std::vector<std::pair<int, double>> sleeper_force;  // held sleeper, horizontal force this step
  for (const ImpactRecord& r : impact_records) {
    const ImpactTarget& target = *r.target;
    if (target.kind != ObjectKind::sleeper && target.kind != ObjectKind::dcp) continue;
    int wheel_key = -1;
    const std::string who = part_name(r, &wheel_key);

    if (target.kind == ObjectKind::sleeper) {
      const int si = target.index;
      if (sleepers[size_t(si)].loose_body >= 0) continue;  // already broken
      auto f = std::find_if(sleeper_force.begin(), sleeper_force.end(), [si](const auto& p) { return p.first == si; });
      if (f == sleeper_force.end()) sleeper_force.push_back({si, 0.0}), f = sleeper_force.end() - 1;
      f->second = std::hypot(f->second, std::hypot(r.force.x(), r.force.y()));
      if (wheel_key >= 0) note_sleeper_strike(t, wheel_key, si, who, strikes_now);
      continue;
    }
    Wall& w = walls[size_t(target.index)];
    const Segment& seg = w.segments[size_t(target.cell)];
    const Vec3 n_abs = seg.in_track(r.force).cwiseAbs();
    note_wall_contact(t, w, target.cell, who, n_abs.y(), n_abs.x(), n_abs.x() > n_abs.y() && n_abs.x() > n_abs.z(),
                      station_of(r.point, w.cell_middle(target.cell)));
  }
  strikes_active = std::move(strikes_now);
  // A held sleeper breaks out of the slab when the horizontal force on it
  // passes the interface's shear resistance.
  if (scenario.track.sleepers.breakable)
    for (const auto& [si, f] : sleeper_force)
      if (f > scenario.track.sleepers.break_force) break_sleeper(si, f);

  end_wall_step(t);
}

// After either contact bookkeeping: wall contact episodes age (one ends
// after 10 ms without contact), and each load cell's impulse, peaks and
// 1 ms window take this step's forces.
void World::Impl::end_wall_step(double t) {
  const int quiet_limit = std::max(1, int(std::lround(0.010 / dt)));
  for (Wall& w : walls) {
    for (Wall::Episode& e : w.in_contact) ++e.quiet_steps;
    std::erase_if(w.in_contact, [&](const Wall::Episode& e) { return e.quiet_steps > quiet_limit; });
  }
  for (Wall& w : walls) {
    for (size_t c = 0; c < w.segment_force.size(); ++c) {
      const double f = w.segment_force[c];
      w.segment_impulse[c] += f * dt;
      w.segment_peak_step[c] = std::max(w.segment_peak_step[c], f);
      std::vector<double>& ring = w.window[c];
      w.window_sum[c] += f - ring[w.window_pos];
      ring[w.window_pos] = f;
      const double mean = std::max(0.0, w.window_sum[c]) / double(ring.size());
      if (mean > w.segment_peak[c]) w.segment_peak[c] = mean, w.segment_peak_time[c] = t;
      const Segment& seg = w.segments[c];
      if (std::abs(seg.anchor_force) > w.anchor_peak[c]) w.anchor_peak[c] = std::abs(seg.anchor_force), w.anchor_peak_time[c] = t;
      w.displacement_peak[c] = std::max(w.displacement_peak[c], std::abs(seg.u));
    }
    if (!w.window.empty()) w.window_pos = (w.window_pos + 1) % w.window.front().size();
  }
}

}  // namespace derail
