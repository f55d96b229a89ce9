// core/build: Scenario -> World. Creates every Bullet object in a fixed
// order (determinism), places the vehicle at rest on its springs and wheels,
// and sets the explicit world defaults DESIGN.md asks for.
#include <algorithm>
#include <cmath>
#include <limits>

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include "world_impl.hpp"

namespace derail {
namespace {

constexpr double kShapeMargin = 0.002;  // [m] Bullet's 0.04 m default is wider than a rail head

// 60E1 section split into three boxes for collision and drawing.
constexpr double kRailHeadHeight = 0.051;
constexpr double kRailFootThickness = 0.020;

// The guide face starts this far outside the guided wheel's outer face, so
// that a wheelset already displaced by the ramp meets the face, not its end.
constexpr double kGuideClearance = 0.030;

// Long track objects are built of pieces this long (see add_track_run).
constexpr double kSegment = 5.0;
constexpr double kRailHullTolerance = 2e-4;  // [m] rail-head hull vs the profile table (hull margin 1 mm)


ScenePart box_part(const Vec3& half, const Vec3& offset = Vec3::Zero()) {
  return {ScenePart::Kind::Box, half, offset};
}

}  // namespace

std::array<float, 3> colour_of(const std::string& category) {
  if (category == "slab") return {0.62f, 0.62f, 0.60f};
  if (category == "sleeper") return {0.50f, 0.50f, 0.47f};
  if (category == "rail") return {0.42f, 0.42f, 0.46f};
  if (category == "fastener") return {0.18f, 0.18f, 0.20f};
  if (category == "barrier") return {0.70f, 0.67f, 0.60f};
  if (category == "body") return {0.12f, 0.28f, 0.55f};
  if (category == "frame") return {0.10f, 0.10f, 0.11f};
  if (category == "wheelset") return {0.32f, 0.28f, 0.24f};
  return {0.6f, 0.6f, 0.6f};
}

btCollisionShape* World::Impl::shape_from(const std::vector<ScenePart>& parts) {
  auto child = [this](const ScenePart& p) -> btCollisionShape* {
    if (p.kind == ScenePart::Kind::Box) return keep(std::make_unique<btBoxShape>(to_bt(p.half_extents)));
    return keep(std::make_unique<btCylinderShape>(to_bt(p.half_extents)));
  };
  if (parts.size() == 1 && parts[0].offset.isZero()) return child(parts[0]);
  auto compound = std::make_unique<btCompoundShape>();
  for (const ScenePart& p : parts) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(to_bt(p.offset));
    compound->addChildShape(t, child(p));
  }
  return keep(std::move(compound));
}

btCollisionShape* World::Impl::keep(std::unique_ptr<btCollisionShape> shape) {
  shape->setMargin(kShapeMargin);
  shapes.push_back(std::move(shape));
  return shapes.back().get();
}

int World::Impl::add_body(const std::string& name, BodyRole role, double mass,
                          const Inertia& inertia, btCollisionShape* shape, const Vec3& position,
                          int grp, int mask) {
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape,
                                                btVector3(inertia.ixx, inertia.iyy, inertia.izz));
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(to_bt(position));
  info.m_linearDamping = 0;   // no hidden damping: losses come from the force elements
  info.m_angularDamping = 0;
  auto body = std::make_unique<btRigidBody>(info);
  body->setActivationState(DISABLE_DEACTIVATION);  // a derailing wagon must never sleep
  dynamics->addRigidBody(body.get(), grp, mask);
  body->setFriction(1.0);  // Bullet multiplies frictions: the track material's friction governs
  body->setUserIndex(int(role == BodyRole::Wheelset ? ObjectKind::wheelset
                         : role == BodyRole::CarBody ? ObjectKind::body : ObjectKind::frame));
  rigid.push_back(std::move(body));
  infos.push_back({name, role, mass});
  part_shapes.emplace_back();
  return int(rigid.size()) - 1;
}

void World::Impl::describe_body(int body, const std::string& category, const std::string& mesh,
                                std::vector<ScenePart> parts, std::array<float, 3> colour) {
  SceneObject o;
  o.name = infos[size_t(body)].name;
  o.category = category;
  o.mesh = mesh;
  o.dynamic = true;
  o.pose.position = to_eigen(rigid[size_t(body)]->getWorldTransform().getOrigin());
  o.parts = std::move(parts);
  o.colour = colour;
  describe_contact_parts(body, o.parts);
  moving_sources.push_back(int(dynamic_sources.size()));
  dynamic_sources.push_back({body, -1});
  scene.dynamic_objects.push_back(int(scene.objects.size()));
  scene.objects.push_back(std::move(o));
}

double World::Impl::segment_length() const {
  if (!curved) return kSegment;
  // Chords of the sharpest curve within 0.5 mm of it: sagitta L^2 / (8 R).
  double r = INFINITY;
  for (const AlignmentSegmentSpec& a : scenario.track.alignment)
    if (a.type == "curve") r = std::min(r, a.radius);
  return std::clamp(std::sqrt(8 * r * 5e-4), 0.25, kSegment);
}

Vec3 World::Impl::to_world(const Vec3& track) const {
  if (!curved) return track;
  const alignment::Frame f = alignment.at(track.x());
  return f.origin + f.axes * Vec3(0, track.y(), track.z());
}

Eigen::Quaterniond World::Impl::track_rotation(double station) const {
  if (!curved) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(alignment.at(station).axes);
}

int World::Impl::add_track_box(const std::string& name, const std::string& category,
                               const Vec3& half, const Vec3& track_centre, int grp, ObjectKind kind,
                               int index, const Eigen::Quaterniond& track_orientation) {
  // Boxes of one size share a shape (looked up by the size asked for: the
  // shape's own half extents come back through its margin, rounded).
  btCollisionShape*& shape = box_shapes[{half.x(), half.y(), half.z()}];
  if (!shape) shape = keep(std::make_unique<btBoxShape>(to_bt(half)));
  auto obj = std::make_unique<TrackObject>();
  obj->setCollisionShape(shape);
  // Laid in track coordinates, turned with the track frame at its station.
  const Vec3 centre = to_world(track_centre);
  const Eigen::Quaterniond rotation = track_rotation(track_centre.x()) * track_orientation;
  std::optional<std::array<double, 2>> stations;
  std::optional<double> top;
  if (curved) {
    btVector3 lo, hi;
    btTransform local;
    local.setIdentity();
    local.setOrigin(to_bt(track_centre));
    local.setRotation(btQuaternion(track_orientation.x(), track_orientation.y(), track_orientation.z(),
                                   track_orientation.w()));
    shape->getAabb(local, lo, hi);
    stations = std::array<double, 2>{lo.x(), hi.x()};
    top = hi.z();
  }
  btTransform t;
  t.setIdentity();
  t.setOrigin(to_bt(centre));
  t.setRotation(btQuaternion(rotation.x(), rotation.y(), rotation.z(), rotation.w()));
  obj->setWorldTransform(t);
  obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
  obj->setActivationState(ISLAND_SLEEPING);  // static: its AABB is never updated
  // Materials by category; Bullet's compliant contact for what it still
  // solves (DESIGN.md fact 6), the impact law for the vehicle's strikes on
  // concrete and fastenings (world_impact.cpp).
  const bool steel = category == "rail" || category == "fastener" || category == "device";
  const bool slab_concrete = category == "slab" || category == "barrier";
  const MaterialSpec& m = steel ? scenario.materials.steel
                          : slab_concrete ? scenario.materials.slab_concrete
                                          : scenario.materials.concrete;
  obj->setFriction(m.friction);
  obj->setContactStiffnessAndDamping(m.stiffness, m.damping);
  obj->setUserIndex(int(kind));
  obj->setUserIndex2(index);
  if (category != "rail" && category != "device") add_impact_target(*obj, m, kind, index, name);
  add_track_object(std::move(obj), grp, stations, top);

  SceneObject o;
  o.name = name;
  o.category = category;
  o.pose.position = centre;
  o.pose.orientation = rotation;
  o.parts.push_back(box_part(half));
  o.colour = colour_of(category);
  scene.objects.push_back(std::move(o));
  return int(track_objects.size()) - 1;
}

namespace {

// Douglas-Peucker: the fewest points of the polyline `pts` (y, z) that keep
// every dropped point within `tolerance` of the simplified line.
std::vector<Eigen::Vector2d> simplify_polyline(const std::vector<Eigen::Vector2d>& pts,
                                               double tolerance) {
  if (pts.size() < 3) return pts;
  std::vector<bool> keep_point(pts.size(), false);
  keep_point.front() = keep_point.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, pts.size() - 1}};
  while (!spans.empty()) {
    const auto [a, b] = spans.back();
    spans.pop_back();
    const Eigen::Vector2d ab = pts[b] - pts[a];
    double worst = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const Eigen::Vector2d ai = pts[i] - pts[a];
      const double d = std::abs(ab.x() * ai.y() - ab.y() * ai.x()) / ab.norm();
      if (d > worst) worst = d, at = i;
    }
    if (worst > tolerance) {
      keep_point[at] = true;
      spans.push_back({a, at});
      spans.push_back({at, b});
    }
  }
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (keep_point[i]) out.push_back(pts[i]);
  return out;
}

}  // namespace

// The rail head as Bullet sees it once a wheel is handed over: the 60E1
// contour of the contact element extruded along the track, in 5 m convex
// segments, so that a wheel leaving the element meets the same rounded
// gauge corner it has just slid off (a square box corner stood 13 mm
// proud of it and threw the wheel off when it was handed over). The contour
// is sampled every 0.5 mm and thinned to within kRailHullTolerance (17
// points instead of 39 for 60E1): a convex hull's support function visits
// every point, and with 2 mm sampling it was a fifth of a derailed run's time.
void World::Impl::add_rail_head(const std::string& name, double side, int grp, int index) {
  const TrackSpec& tr = scenario.track;
  const ProfileTable& table = contact->rail_profile();  // the file, read once
  const double origin = contact->rail_origin_y(side > 0 ? 0 : 1);
  const int segments = std::max(1, int(std::ceil(tr.length / segment_length() - 1e-9)));
  const double seg_len = tr.length / segments;
  std::vector<Eigen::Vector2d> contour;
  const int samples = int(std::ceil((table.max_y() - table.min_y()) / 0.0005));
  for (int i = 0; i <= samples; ++i) {
    const double y = table.min_y() + (table.max_y() - table.min_y()) * i / samples;
    contour.push_back({y, table.value(y)});
  }
  contour = simplify_polyline(contour, kRailHullTolerance);
  auto hull = std::make_unique<btConvexHullShape>();
  for (double x : {-seg_len / 2, seg_len / 2}) {
    for (const Eigen::Vector2d& p : contour)
      hull->addPoint(btVector3(x, -side * p.x(), p.y()), false);  // track y = origin - side * y
    for (double y : {table.min_y(), table.max_y()})
      hull->addPoint(btVector3(x, -side * y, -kRailHeadHeight), false);
  }
  hull->recalcLocalAabb();
  btCollisionShape* shape = keep(std::move(hull));
  shape->setMargin(0.001);
  const MaterialSpec& steel = scenario.materials.steel;
  // Drawn as the head box it approximates.
  const double head_centre = origin - side * (table.min_y() + table.max_y()) / 2;
  const double head_width = table.max_y() - table.min_y();
  rail_head[side > 0 ? 0 : 1] = {head_centre - head_width / 2, head_centre + head_width / 2};
  for (int i = 0; i < segments; ++i) {
    auto obj = std::make_unique<TrackObject>();
    obj->setCollisionShape(shape);
    const double station = (i + 0.5) * seg_len;
    const Eigen::Quaterniond q = track_rotation(station);
    btTransform t;
    t.setIdentity();
    t.setOrigin(to_bt(to_world(Vec3(station, origin, 0))));
    t.setRotation(btQuaternion(q.x(), q.y(), q.z(), q.w()));
    obj->setWorldTransform(t);
    obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    obj->setActivationState(ISLAND_SLEEPING);
    obj->setFriction(steel.friction);
    obj->setContactStiffnessAndDamping(steel.stiffness, steel.damping);
    obj->setUserIndex(int(ObjectKind::rail));
    obj->setUserIndex2(index);
    mark_joined_ends(*obj, i > 0, i < segments - 1);
    std::optional<std::array<double, 2>> stations;
    if (curved) stations = std::array<double, 2>{station - seg_len / 2, station + seg_len / 2};
    add_track_object(std::move(obj), grp, stations);
  }
  // One box for a straight rail, one per segment along a curve.
  const int drawn = curved ? segments : 1;
  for (int i = 0; i < drawn; ++i) {
    const double piece = tr.length / drawn, station = (i + 0.5) * piece;
    SceneObject o;
    o.name = drawn == 1 ? name : name + "." + std::to_string(i);
    o.category = "rail";
    o.pose.position = to_world(Vec3(station, head_centre, -kRailHeadHeight / 2));
    o.pose.orientation = track_rotation(station);
    o.parts.push_back(box_part(Vec3(piece / 2, head_width / 2, kRailHeadHeight / 2)));
    o.colour = colour_of("rail");
    scene.objects.push_back(std::move(o));
  }
}

// A long object along the track (slab, barrier, DCP wall) as boxes of at
// most `segment` length: Bullet's box contacts lose precision on boxes tens
// of metres long. Returns the first and last track object index.
std::pair<int, int> World::Impl::add_track_run(const std::string& name, const std::string& category,
                                               double x0, double x1, const Eigen::Vector2d& half_yz,
                                               const Eigen::Vector2d& centre_yz, int grp,
                                               ObjectKind kind, int index, double segment) {
  if (curved) segment = std::min(segment, segment_length());
  const int n = std::max(1, int(std::ceil((x1 - x0) / segment - 1e-9)));
  const double len = (x1 - x0) / n;
  int first = -1, last = -1;
  for (int i = 0; i < n; ++i) {
    // Off the centre line of a curve a piece spans its stations' arc there,
    // (1 - kappa y) times theirs: the pieces meet on their own centre line
    // instead of leaving a gap (outside the curve) or overlapping (inside).
    const double station = x0 + (i + 0.5) * len;
    const double arc = curved ? 1 - alignment.at(station).curvature * centre_yz.x() : 1.0;
    last = add_track_box(n == 1 ? name : name + "." + std::to_string(i), category,
                         {arc * len / 2, half_yz.x(), half_yz.y()},
                         {station, centre_yz.x(), centre_yz.y()}, grp, kind, index);
    mark_joined_ends(*track_objects[size_t(last)], i > 0, i < n - 1);
    if (first < 0) first = last;
  }
  return {first, last};
}

void World::Impl::build_track() {
  const TrackSpec& tr = scenario.track;
  const double len = tr.length;
  const double sleeper_top = -(tr.rail.height + tr.rail.pad_thickness);
  const double slab_top = sleeper_top - tr.sleepers.height;
  const double rail_y = tr.gauge / 2 + tr.rail.head_width / 2;  // rail centre line

  add_track_run("slab", "slab", 0, len, {tr.slab.width / 2, tr.slab.thickness / 2},
                {0, slab_top - tr.slab.thickness / 2}, group::slab, ObjectKind::slab, 0, kSegment);

  for (double side : {1.0, -1.0}) {
    const double y = side * rail_y;
    const std::string rail = side > 0 ? "rail_left" : "rail_right";
    const int grp = side > 0 ? group::rail_left : group::rail_right;
    const int idx = side > 0 ? 0 : 1;
    const double web_h = tr.rail.height - kRailHeadHeight - kRailFootThickness;
    add_rail_head(rail + ".head", side, grp, idx);
    add_track_run(rail + ".web", "rail", 0, len, {tr.rail.web_thickness / 2, web_h / 2},
                  {y, -kRailHeadHeight - web_h / 2}, grp, ObjectKind::rail, idx, kSegment);
    add_track_run(rail + ".foot", "rail", 0, len, {tr.rail.foot_width / 2, kRailFootThickness / 2},
                  {y, -tr.rail.height + kRailFootThickness / 2}, grp, ObjectKind::rail, idx, kSegment);
  }

  const SleeperSpec& sl = tr.sleepers;
  const FastenerSpec& fa = tr.fasteners;
  // Room for every sleeper and clamp at once, and for the walls and bodies
  // to come (room not used is never touched): regrowing the scene's
  // objects, hundreds of them, copied them to fresh pages at every doubling.
  std::size_t sleeper_count = 0;
  for (double x = sl.first_position; x + sl.width / 2 <= len; x += sl.spacing) ++sleeper_count;
  scene.objects.reserve(scene.objects.size() + sleeper_count * (fa.enabled ? 5 : 1) + 512);
  sleepers.reserve(sleeper_count);
  int index = 0;
  for (double x = sl.first_position; x + sl.width / 2 <= len; x += sl.spacing, ++index) {
    const std::string sleeper = "sleeper_" + std::to_string(index);
    Sleeper s;
    s.x = x;
    s.object = add_track_box(sleeper, "sleeper", {sl.width / 2, sl.length / 2, sl.height / 2},
                             {x, 0, sleeper_top - sl.height / 2}, group::sleeper,
                             ObjectKind::sleeper, index);
    s.scene_object = int(scene.objects.size()) - 1;
    {
      const btTransform& t = track_objects[size_t(s.object)]->getWorldTransform();
      const btQuaternion q = t.getRotation();
      s.laid = {to_eigen(t.getOrigin()), Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())};
    }
    if (sl.breakable) {
      // A breakable sleeper's pose may change: it is in the pose log.
      scene.objects.back().dynamic = true;
      scene.dynamic_objects.push_back(s.scene_object);
      s.dynamic_source = int(dynamic_sources.size());
      dynamic_sources.push_back({-1, index});
    }
    sleepers.push_back(s);
    if (!fa.enabled) continue;
    // Tension clamps on both sides of each rail foot.
    for (double rail_side : {1.0, -1.0})
      for (double clamp_side : {1.0, -1.0})
        add_track_box(sleeper + (rail_side > 0 ? ".left" : ".right") +
                          (clamp_side * rail_side > 0 ? "_field_clamp" : "_gauge_clamp"),
                      "fastener", {fa.length / 2, fa.width / 2, fa.height / 2},
                      {x, rail_side * rail_y + clamp_side * fa.distance_from_rail,
                       sleeper_top + fa.height / 2},
                      group::fastener, ObjectKind::fastener, index);
  }

  const SideBarrierSpec& sb = tr.side_barriers;
  const double barrier_h = sb.height - slab_top;
  for (double side : {1.0, -1.0})
    add_track_run(side > 0 ? "barrier_left" : "barrier_right", "barrier", 0, len,
                  {sb.thickness / 2, barrier_h / 2},
                  {side * (sb.offset + sb.thickness / 2), slab_top + barrier_h / 2}, group::slab,
                  ObjectKind::barrier, 0, kSegment);
}

// The derailment device (scenario.hpp): ramp and plateau under the lifted
// wheel's flange on the gauge side of its rail, a yawed guide block outside
// the other rail. Each piece starts 1 mm below the end of the one before,
// so that no seam catches the flange.
void World::Impl::build_device() {
  if (!scenario.derailment_device) return;
  const DerailmentDeviceSpec& d = *scenario.derailment_device;
  const TrackSpec& tr = scenario.track;
  const WheelsetSpec& ws = scenario.vehicle.wheelset;
  const double side = d.side == "left" ? 1.0 : -1.0;  // lifted rail's side
  const double thickness = 0.05;
  const double flange_tip = -kFlangeHeight - 0.005;   // the ramp starts under the flange tip
  // Inner edge 2 mm clear of the gauge face, `width` towards the track centre.
  const double y_outer = side * (tr.gauge / 2 - 0.002);
  const double y_centre = y_outer - side * d.width / 2;

  const double rise = d.height - flange_tip;
  const double slope = std::atan2(rise, d.ramp_length);
  const Eigen::Quaterniond pitch(Eigen::AngleAxisd(-slope, Vec3::UnitY()));
  const Vec3 top_mid(d.position + d.ramp_length / 2, y_centre, (flange_tip + d.height) / 2);
  const Vec3 normal = pitch * Vec3::UnitZ();
  add_track_box("device.ramp", "device",
                {std::hypot(d.ramp_length, rise) / 2, d.width / 2, thickness / 2},
                top_mid - normal * thickness / 2, group::device, ObjectKind::device, 0, pitch);
  const double plateau_top = d.height - 0.001;
  const double plateau_x = d.position + d.ramp_length;
  add_track_box("device.plateau", "device", {d.plateau_length / 2, d.width / 2, thickness / 2},
                {plateau_x + d.plateau_length / 2, y_centre, plateau_top - thickness / 2},
                group::device, ObjectKind::device, 1);

  // Guide block: its inner face starts kGuideClearance outside the other wheel's outer
  // face and turns towards the lifted side by guide_angle. Drawn as a box;
  // its contact with the wheel rim is a force element (world_step.cpp,
  // apply_guide): a yawed face against a Bullet cylinder's end disk meets
  // the rim edge-on, and the edge contact's slanted normal made the wheel
  // climb onto the block instead of being pushed sideways.
  const double other = -side;
  guide.active = true;
  guide.side = other;
  guide.x0 = plateau_x + d.guide_offset;
  guide.x1 = guide.x0 + d.guide_length * std::cos(d.guide_angle);
  guide.y0 = other * (ws.back_to_back / 2 + kWheelWidth + kGuideClearance);
  guide.slope = side * std::tan(d.guide_angle);
  guide.height = d.guide_height;
  guide.friction = d.guide_friction;
  guide.stiffness = d.guide_stiffness;
  guide.damping = d.guide_damping;
  guide.max_force = d.guide_max_force.value_or(std::numeric_limits<double>::infinity());
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(side * d.guide_angle, Vec3::UnitZ()));
  const double block = 0.10;  // thickness
  const double z_bottom = -0.03;
  Vec3 centre(guide.x0 + (guide.x1 - guide.x0) / 2,
              guide.y0 + guide.slope * (guide.x1 - guide.x0) / 2, (z_bottom + d.guide_height) / 2);
  centre += turn * Vec3(0, other * block / 2, 0);
  SceneObject o;
  o.name = "device.guide";
  o.category = "device";
  o.pose.position = to_world(centre);
  o.pose.orientation = track_rotation(centre.x()) * turn;
  o.parts.push_back(box_part(Vec3(d.guide_length / 2, block / 2, (d.guide_height - z_bottom) / 2)));
  o.colour = colour_of("device");
  scene.objects.push_back(std::move(o));
  device_end = plateau_x + std::max(d.plateau_length, d.guide_offset + d.guide_length);
}

// DCP walls (scenario.hpp ContainmentSpec), from the slab up to `height`
// above the rail top, each instrumented with load cells along its length.
void World::Impl::build_containment() {
  const TrackSpec& tr = scenario.track;
  const double slab_top = -(tr.rail.height + tr.rail.pad_thickness + tr.sleepers.height);
  for (size_t i = 0; i < scenario.containment.size(); ++i) {
    const ContainmentSpec& c = scenario.containment[i];
    const std::string name = "dcp_" + std::to_string(i + 1);
    const double h = c.height - slab_top;
    std::vector<std::pair<std::string, double>> faces;  // name, y of the wall centre line
    if (c.type == 1) {
      faces.push_back({name, c.offset});
    } else {
      if (c.side != "right") faces.push_back({c.side == "both" ? name + ".left" : name, c.offset + c.width / 2});
      if (c.side != "left") faces.push_back({c.side == "both" ? name + ".right" : name, -(c.offset + c.width / 2)});
    }
    // The straight part between the flares, in cells of load_cell_length.
    const double x0 = c.start + (c.entry_flare ? c.entry_flare->length : 0.0);
    const double x1 = c.end - (c.exit_flare ? c.exit_flare->length : 0.0);
    const int straight_cells =
        x1 > x0 ? std::max(1, int(std::ceil((x1 - x0) / c.load_cell_length - 1e-9))) : 0;
    for (const auto& [wall_name, y] : faces) {
      Wall w;
      w.spec = int(i);
      w.name = wall_name;
      w.cell_x = {c.start};
      if (c.entry_flare) w.cell_x.push_back(x0);
      for (int k = 1; k <= straight_cells; ++k) w.cell_x.push_back(x0 + (x1 - x0) * k / straight_cells);
      if (c.exit_flare) w.cell_x.push_back(c.end);
      const size_t cells = w.cell_x.size() - 1;
      w.segment_force.assign(cells, 0.0);
      w.segment_peak.assign(cells, 0.0);
      w.segment_peak_time.assign(cells, 0.0);
      w.segment_peak_step.assign(cells, 0.0);
      w.window.assign(cells, std::vector<double>(size_t(std::max(1L, std::lround(kLoadCellWindow / dt))), 0.0));
      w.window_sum.assign(cells, 0.0);
      w.segment_impulse.assign(cells, 0.0);
      // One box per load cell; a flare is a yawed box for each guiding face,
      // narrower by the set-back so that its back stays inside the wall's line.
      const int index = int(walls.size());
      std::vector<int> objects;
      if (straight_cells > 0) {
        const auto [first, last] = add_track_run(wall_name, "dcp", x0, x1, {c.width / 2, h / 2},
                                                 {y, slab_top + h / 2}, group::dcp, ObjectKind::dcp,
                                                 index, (x1 - x0) / straight_cells + 1e-9);
        for (int obj = first; obj <= last; ++obj) objects.push_back(obj);
        mark_joined_ends(*track_objects[size_t(first)], c.entry_flare.has_value(), false);
        mark_joined_ends(*track_objects[size_t(last)], false, c.exit_flare.has_value());
      }
      for (const auto& [flare, at_start] : {std::pair{&c.entry_flare, true}, std::pair{&c.exit_flare, false}}) {
        if (!*flare) continue;
        const FlareSpec& f = **flare;
        // Guiding faces of this wall: type 1 both sides (+y face guides the
        // left wheels), an outside wall its inner face.
        std::vector<double> face_normals;  // +1: the face looks towards +y
        if (c.type == 1) face_normals = {+1.0, -1.0};
        else face_normals = {y > 0 ? -1.0 : +1.0};
        const double piece = c.type == 1 ? c.width / 2 : c.width;  // across, before the set-back
        for (double n : face_normals) {
          const double thick = piece - f.offset;
          const double angle = std::atan2(f.offset, f.length);
          // The face runs from (tip, face - n * offset) to (joint, face).
          const double face = y + n * c.width / 2;
          const double tip_x = at_start ? c.start : c.end, joint_x = at_start ? x0 : x1;
          const double mid_face = face - n * f.offset / 2;
          // Yaw that turns the face from its line at the joint towards the
          // wall's centre at the tip.
          const double yaw = (at_start ? 1.0 : -1.0) * n * angle;
          const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
          // From the face's middle, half the thickness back across the box.
          const Vec3 across(-std::sin(yaw), std::cos(yaw), 0);
          const Vec3 centre = Vec3((tip_x + joint_x) / 2, mid_face, slab_top + h / 2) - n * thick / 2 * across;
          const std::string part = wall_name + (at_start ? ".entry_flare" : ".exit_flare") +
                                   (c.type == 1 ? (n > 0 ? ".left" : ".right") : "");
          const int obj = add_track_box(part, "dcp", {std::hypot(f.length, f.offset) / 2, thick / 2, h / 2},
                                        centre, group::dcp, ObjectKind::dcp, index, q);
          // Its end at the joint continues into the straight part (or into
          // the other flare, when the two make up the whole wall).
          const bool joined = straight_cells > 0 || (at_start ? c.exit_flare : c.entry_flare).has_value();
          mark_joined_ends(*track_objects[size_t(obj)], !at_start && joined, at_start && joined);
          objects.push_back(obj);
        }
      }
      if (c.stiffness)  // impact_law bullet: the wall's own contact stiffness
        for (int obj : objects)
          track_objects[size_t(obj)]->setContactStiffnessAndDamping(*c.stiffness,
                                                                    scenario.materials.concrete.damping);
      // The load cells as blocks on their anchorages: each box belongs to
      // the cell its centre lies in (a flare is one cell).
      w.segments.assign(cells, Segment{});
      if (curved)  // each cell moves across the track at its middle
        for (size_t cell = 0; cell < cells; ++cell) {
          const alignment::Frame f = alignment.at(w.cell_middle(int(cell)));
          w.segments[cell].along = f.axes.col(0);
          w.segments[cell].across = f.axes.col(1);
        }
      for (int obj : objects) {
        btCollisionObject& o = *track_objects[size_t(obj)];
        const double cx = station_of(to_eigen(o.getWorldTransform().getOrigin()), -1);
        const int cell = std::clamp(int(std::upper_bound(w.cell_x.begin(), w.cell_x.end(), cx) - w.cell_x.begin()) - 1,
                                    0, int(cells) - 1);
        static_cast<ImpactTarget*>(o.getUserPointer())->cell = cell;
        Segment& seg = w.segments[size_t(cell)];
        seg.objects.push_back(obj);
        seg.laid.push_back(o.getWorldTransform());
        const btVector3 he = static_cast<btBoxShape*>(o.getCollisionShape())->getHalfExtentsWithMargin();
        seg.mass += 8 * he.x() * he.y() * he.z() * scenario.materials.concrete.density;
      }
      const AnchorageSpec& an = c.anchorage;
      for (Segment& seg : w.segments) seg.law = {an.stiffness, an.damping, an.strength, an.residual, an.softening};
      // Neighbouring cells are one concrete beam: the shear stiffness of a
      // fixed-guided span between their centres, bending across the track.
      for (size_t k = 0; k + 1 < w.segments.size(); ++k) {
        const double pitch = (w.cell_x[k + 2] - w.cell_x[k]) / 2;
        const double inertia = h * c.width * c.width * c.width / 12;
        w.segments[k].joint_stiffness = c.joint_stiffness.value_or(
            12 * scenario.materials.concrete.youngs_modulus * inertia / (pitch * pitch * pitch));
      }
      w.anchor_peak.assign(cells, 0.0);
      w.anchor_peak_time.assign(cells, 0.0);
      w.displacement_peak.assign(cells, 0.0);
      walls.push_back(std::move(w));
    }
  }
}

void World::Impl::build_vehicle() {
  const VehicleSpec& v = scenario.vehicle;
  const double g = scenario.simulation.gravity;
  const WheelsetSpec& ws = v.wheelset;
  layout = layout_vehicle(scenario);

  // Parts: one list per kind of body, for both collision and drawing.
  const std::vector<ScenePart> ws_parts = wheelset_parts(ws);
  btCollisionShape* ws_shape = shape_from(ws_parts);
  std::map<const void*, btCollisionShape*> shape_of;  // per body or frame spec
  auto shape_for = [&](const void* spec, const std::vector<ScenePart>& parts) {
    btCollisionShape*& shape = shape_of[spec];
    if (shape == nullptr) shape = shape_from(parts);
    return shape;
  };

  // Static loads that place the vehicle at rest: each car body rests on its
  // centre pivots (side bearers in contact without preload), each frame on
  // its four seats, each wheelset on its two wheels.
  weight = 0;
  std::vector<int> frame_of(layout.bogies.size(), -1);
  int previous_body = -1;  // the car ahead's body, for its coupler
  for (size_t ci = 0; ci < layout.cars.size(); ++ci) {
    const CarLayout& car = layout.cars[ci];
    int body = -1;
    if (car.body) {
      const BodySpec& b = *car.body;
      const std::vector<ScenePart> parts = {box_part(Vec3(b.length, b.width, b.height) / 2)};
      body = add_body(car.body_name(), BodyRole::CarBody, b.mass, b.inertia, shape_for(&b, parts),
                      {car.x, 0, b.cg_height}, group::vehicle, group::vehicle_mask);
      describe_body(body, "body", "wagon_body", parts, colour_of("body"));
      car_bodies.push_back({body});
      weight += b.mass * g;
    }

    for (const int bi : car.own_bogies) {
      const BogieLayout& bl = layout.bogies[size_t(bi)];
      const BogieSpec& bg = *bl.spec;
      const FrameSpec& fr = bg.frame;
      const double seat_load = (bl.carried_mass + fr.mass) * g / 4;
      const double wheelset_load = 2 * seat_load + ws.mass * g;
      if (bi == 0) wheel_load = wheelset_load / 2;
      weight += (fr.mass + 2 * ws.mass) * g;
      primaries.push_back(std::make_unique<ProgressiveSpring>(bg.primary));
      const ProgressiveSpring* spring = primaries.back().get();
      const double seat_compression = spring->compression_for(seat_load);
      const double ws_z = contact->equilibrium_height(wheelset_load);

      // The seats' upper bodies, left and right: the frame, or the side
      // frames of the detailed model.
      std::vector<int> seat_bodies;
      int frame = -1;
      if (bg.is_detailed()) {
        frame = build_detailed_frame(bl, seat_bodies);
      } else {
        const std::vector<ScenePart> frame_parts = bogie_frame_parts(fr, ws);
        frame = add_body(bl.name, BodyRole::BogieFrame, fr.mass, fr.inertia, shape_for(&fr, frame_parts),
                         {bl.x, 0, fr.cg_height}, group::vehicle, group::vehicle_mask);
        describe_body(frame, "frame", bg.kind == "three-piece" ? "bogie_three_piece" : "bogie_welded",
                      frame_parts, colour_of("frame"));
        seat_bodies = {frame, frame};
      }
      frames.push_back({frame});
      frame_of[size_t(bi)] = frame;

      for (int j = 0; j < 2; ++j) {
        const double wx = bl.x + (j == 0 ? 0.5 : -0.5) * bg.wheelbase;
        const std::string& name = bl.wheelsets[size_t(j)];
        const int w = add_body(name, BodyRole::Wheelset, ws.mass, ws.inertia, ws_shape,
                               {wx, v.initial_lateral_offset, ws_z}, group::wheelset,
                               group::wheelset_mask);
        rigid[size_t(w)]->setUserIndex(int(ObjectKind::wheelset));
        rigid[size_t(w)]->setUserIndex2(int(wheelsets.size()));
        describe_body(w, "wheelset", "wheelset", ws_parts, colour_of("wheelset"));
        wheelsets.push_back({w});
        for (double side : {1.0, -1.0}) {
          const double ay = side * ws.axle_box_spacing / 2;
          const int upper = seat_bodies[side > 0 ? 0 : 1];
          const Vec3 upper_cg = to_eigen(rigid[size_t(upper)]->getWorldTransform().getOrigin());
          seat_defs.push_back({upper, w, &bg.primary, spring, Vec3(wx, ay, ws_z) - upper_cg, ay,
                               seat_compression});
          seats.push_back({name + (side > 0 ? ".left" : ".right"), seat_compression, seat_load});
        }
      }
    }

    if (body < 0) continue;
    // Centre pivots: ball joints (yaw, roll and pitch free); roll and yaw
    // are then resisted by the side bearers and the bogies' own springs. A
    // shared (Jacobs) bogie carries the pivots of both its car bodies.
    const BodySpec& b = *car.body;
    const Vec3 cg(car.x, 0, b.cg_height);
    for (const int bi : {car.front_bogie, car.rear_bogie}) {
      const BogieLayout& bl = layout.bogies[size_t(bi)];
      const int frame = frame_of[size_t(bi)];
      if (b.secondary) {
        // A Jacobs bogie's air springs carry the car behind it, and the car
        // in front hangs on that car by the articulation, a ball joint
        // between the bodies at the springs' height (as on TGV trailers).
        const bool shared_behind = bi == car.rear_bogie && ci + 1 < layout.cars.size() && layout.cars[ci + 1].articulated;
        if (shared_behind) continue;  // built with the car behind
        if (bi == car.front_bogie && car.articulated) {
          const CarLayout& prev = layout.cars[ci - 1];
          const Vec3 joint_at(bl.x, 0, b.secondary->air_springs.height);
          auto joint = std::make_unique<PivotJoint>(
              *rigid[size_t(previous_body)], *rigid[size_t(body)],
              to_bt(joint_at - Vec3(prev.x, 0, prev.body->cg_height)), to_bt(joint_at - cg));
          dynamics->addConstraint(joint.get(), true);
          joints.push_back(std::move(joint));
        }
        build_secondary(body, b, cg, bl, frame, bl.carried_mass * g);
        continue;
      }
      const Vec3 frame_cg(bl.x, 0, bl.spec->frame.cg_height);
      const Vec3 pivot(bl.x, 0, b.link.pivot_height);
      auto joint = std::make_unique<PivotJoint>(*rigid[size_t(body)], *rigid[size_t(frame)], to_bt(pivot - cg),
                                                to_bt(pivot - frame_cg));
      dynamics->addConstraint(joint.get(), true);
      joints.push_back(std::move(joint));
      pivots.push_back({body, frame, b.link.pivot_yaw_damping});
      for (double side : {1.0, -1.0}) {
        const Vec3 pad(bl.x, side * b.link.side_bearer_spacing / 2, b.link.pivot_height);
        bearers.push_back({body, frame, &b.link, pad - cg, pad - frame_cg});
      }
    }
    if (car.coupled) {
      // The coupler bar from the previous car's rear end to this car's front end.
      const CouplerSpec& k = scenario.train->coupler;
      const CarLayout& prev = layout.cars[ci - 1];
      const Vec3 front_cg(prev.x, 0, prev.body->cg_height);
      const Vec3 front_head(prev.x - prev.body->length / 2, 0, k.height);
      const Vec3 rear_head(car.x + b.length / 2, 0, k.height);
      couplers.push_back({previous_body, body, front_head - front_cg, rear_head - cg});
      coupler_states.push_back({prev.prefix.substr(0, prev.prefix.size() - 1) + "-" +
                                    car.prefix.substr(0, car.prefix.size() - 1),
                                0.0});
    }
    previous_body = body;
  }

  // Initial motion: everything runs forward at the scenario speed, wheels
  // rolling without slip at their centred rolling radius.
  const double spin = v.speed / contact->rolling_radius(0, 0.0);
  for (size_t i = 0; i < rigid.size(); ++i) {
    rigid[i]->setLinearVelocity(btVector3(v.speed, 0, 0));
    if (infos[i].role == BodyRole::Wheelset) {
      rigid[i]->setLinearVelocity(btVector3(v.speed, v.initial_lateral_velocity, 0));
      rigid[i]->setAngularVelocity(btVector3(0, spin, 0));
    }
  }
  speed_limit = 10 * std::max(v.speed, 1.0) + 10;
}

World::Impl::Impl(const Scenario& s) : scenario(s), dt(s.simulation.time_step) {
  // Bullet's pools are for 4096 manifolds and algorithms, set up (and so
  // touched, some 4 MB) in every world: a few ms of each run's build; 64
  // of each are 100 pages fewer to fault in than 256. A pool that runs out
  // falls back to the heap, so smaller ones change nothing but where the
  // objects live.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 64;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  collision_config = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher = std::make_unique<SeamlessDispatcher>(collision_config.get());
  cull.install(*dispatcher, s.simulation.narrow_phase == "closed_form");
  dispatcher->nothing_to_do = &CollisionCull::compound_idle;
  dispatcher->idle_when_empty = s.simulation.narrow_phase == "closed_form";
  dispatcher->after_narrow_phase = [this] { absorb_handover_overlaps(); };
  if (s.simulation.track_pairs == "station")
    dispatcher->own_pairs = [this](const btDispatcherInfo& info) { process_track_pairs(info); };
  crushing = s.simulation.impact_law == "crushing";
  if (crushing) dispatcher->solver_ignores = &World::Impl::impact_pair;
  dispatcher->reach = [this](const btCollisionObject* a, const btCollisionObject* b) { return reach(a, b); };
  broadphase = std::make_unique<btDbvtBroadphase>();
  // With station pairs Bullet's broadphase keeps the track for the few
  // bodies it still pairs. Each piece the track window adds restarts its
  // rebalancing of the static tree (m_fupdates: 1 % of the leaves a step),
  // so the window kept it rebalancing always; one pass a step finds the
  // same overlapping pairs (the tree's shape orders them only).
  if (s.simulation.track_pairs == "station") broadphase->m_fupdates = 0;
  solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  dynamics = std::make_unique<DerailDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                   solver.get(), collision_config.get());
  dynamics->setGravity(btVector3(0, 0, -s.simulation.gravity));
  dynamics->setForceUpdateAllAabbs(false);  // static track objects never move
  btContactSolverInfo& info = dynamics->getSolverInfo();
  info.m_numIterations = s.simulation.solver_iterations;
  info.m_splitImpulse = 1;  // penetration recovery without adding energy

  if (!s.track.alignment.empty()) {
    alignment = alignment::Alignment(alignment::segments_of(s.track.alignment));
    curved = true;
  }
  contact = std::make_unique<WheelRailContact>(read_wheel_profile(s.vehicle.wheelset.profile.path),
                                               read_rail_profile(s.track.rail.profile.path),
                                               s.track, s.vehicle.wheelset, s.contact);
  build_track();
  build_device();
  build_containment();
  build_vehicle();
  if (curved) {
    place_on_alignment();
    wheelset_station.assign(wheelsets.size(), -1.0);  // found from scratch at the first step
    for (double st = 0; st <= s.track.length; st += 1.0) {
      const Vec3 o = alignment.at(st).origin;
      for (int a = 0; a < 2; ++a) {
        bounds_lo[a] = std::min(bounds_lo[a], o[a] - 50);
        bounds_hi[a] = std::max(bounds_hi[a], o[a] + 50);
      }
    }
    wheelset_frame.resize(wheelsets.size());
  }
  if (s.contact.method == "table") contact->use_table();
  index_track_objects();
  if (s.simulation.track_pairs == "station") {
    // The pairs of the wheelsets, and of the vehicle's other bodies
    // (frames, car bodies: compounds of up to 8 shapes, or one convex
    // shape), with the track are derail's own: none of them in Bullet's
    // broadphase, which keeps what pairs with loose sleepers only.
    for (const BodyId& w : wheelsets) station_bodies.push_back({w.index, -1});
    for (std::size_t i = 0; i < rigid.size(); ++i) {
      btRigidBody& b = *rigid[i];
      const auto* shape = b.getCollisionShape();
      const int children = shape->isCompound() ? static_cast<const btCompoundShape*>(shape)->getNumChildShapes() : 1;
      const bool fits = shape->isCompound() ? children <= TrackPairs::kMaxChildren : shape->isConvex();
      if (b.getBroadphaseHandle()->m_collisionFilterGroup == group::vehicle && fits)
        station_bodies.push_back({int(i), group::vehicle_mask & ~group::loose});
    }
    track_pairs = std::make_unique<TrackPairs>(*dispatcher, int(station_bodies.size()));
    near_track.resize(station_bodies.size());
    station_body_hint.assign(station_bodies.size(), -1.0);
    for (std::size_t k = 0; k < station_bodies.size(); ++k) {
      btRigidBody& b = *rigid[size_t(station_bodies[k].body)];
      track_pairs->remember_id(int(k), b.getBroadphaseHandle()->m_uniqueId);
      dynamics->drop_from_broadphase(b);
    }
  }
  update_track_window();
  contacts.resize(wheelsets.size());
  on_rail.assign(wheelsets.size(), {true, true});
  previous_gap.assign(wheelsets.size(), {0.0, 0.0});
  side_entry.assign(wheelsets.size(), {false, false});
  beside_overlap.assign(wheelsets.size(), {INFINITY, INFINITY});
  handover_overlap.assign(wheelsets.size(), {0.0, 0.0});
  external_forces.assign(rigid.size(), {});
  read_states(true);
}

World::Impl::~Impl() {
  track_pairs.reset();  // its manifolds name the bodies below
  // Bullet objects must leave the world before they are destroyed.
  for (auto& j : joints) dynamics->removeConstraint(j.get());
  for (auto& b : rigid) dynamics->removeRigidBody(b.get());
  for (auto& o : track_objects)
    if (o->getBroadphaseHandle()) dynamics->removeCollisionObject(o.get());
  for (auto& b : loose_sleepers) dynamics->removeRigidBody(b.get());
}

World::World(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
World::~World() = default;

double World::time() const { return double(impl_->steps) * impl_->dt; }
long World::step_count() const { return impl_->steps; }
double World::time_step() const { return impl_->dt; }
const std::vector<BodyInfo>& World::bodies() const { return impl_->infos; }
BodyState World::state(BodyId id) const { return impl_->states.at(size_t(id.index)); }
const std::vector<BodyState>& World::states() const { return impl_->states; }
std::vector<BodyId> World::bodies_with_role(BodyRole role) const {
  switch (role) {
    case BodyRole::CarBody: return impl_->car_bodies;
    case BodyRole::BogieFrame: return impl_->frames;
    case BodyRole::Wheelset: return impl_->wheelsets;
    case BodyRole::SideFrame: return impl_->side_frames;
  }
  return {};
}
const std::vector<WheelsetContact>& World::wheel_contacts() const { return impl_->contacts; }
void World::set_external_force(BodyId id, const Vec3& force, const Vec3& arm) {
  impl_->external_forces.at(size_t(id.index)) = {force, arm};
}
const SceneDescription& World::scene() const { return impl_->scene; }
std::vector<ScenePose> World::dynamic_poses() const {
  std::vector<ScenePose> poses;
  poses.reserve(impl_->scene.dynamic_objects.size());
  const Impl& w = *impl_;
  for (const auto& [body, sleeper] : w.dynamic_sources) {
    // A sleeper: where it was laid until it breaks, then its loose body.
    if (body < 0 && w.sleepers[size_t(sleeper)].loose_body < 0) poses.push_back(w.sleepers[size_t(sleeper)].laid);
    else poses.push_back(w.moving_pose(body, sleeper));
  }
  return poses;
}
void World::moving_poses(std::vector<IndexedPose>& out) const {
  out.clear();
  const Impl& w = *impl_;
  for (const int i : w.moving_sources) {
    const auto [body, sleeper] = w.dynamic_sources[size_t(i)];
    out.push_back({i, w.moving_pose(body, sleeper)});
  }
}
ScenePose World::Impl::moving_pose(int body, int sleeper) const {
  if (body >= 0) return {states[size_t(body)].position, states[size_t(body)].orientation};
  const btTransform& t = loose_sleepers[size_t(sleepers[size_t(sleeper)].loose_body)]->getWorldTransform();
  const btQuaternion q = t.getRotation();
  return {to_eigen(t.getOrigin()), Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())};
}
const std::vector<SeatState>& World::seats() const { return impl_->seats; }
const std::vector<CouplerState>& World::couplers() const { return impl_->coupler_states; }
const StepProfile& World::last_step_profile() const { return impl_->profile; }
double World::vehicle_weight() const { return impl_->weight; }
double World::static_wheel_load() const { return impl_->wheel_load; }

}  // namespace derail
