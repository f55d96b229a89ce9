#include "derail/record.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "derail/vehicle_layout.hpp"
#include "derail/vehicle_outline.hpp"

namespace derail {

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

Vec3 roll_pitch_yaw(const Eigen::Quaterniond& orientation) {
  const Mat3 r = orientation.toRotationMatrix();
  return {std::atan2(r(2, 1), r(2, 2)), -std::asin(std::clamp(r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0))};
}

double vehicle_speed(const World& world) {
  const std::vector<BodyInfo>& bodies = world.bodies();
  const std::vector<BodyState>& states = world.states();
  double mv = 0, m = 0;
  for (size_t i = 0; i < bodies.size(); ++i) {
    mv += bodies[i].mass * states[i].velocity.x();
    m += bodies[i].mass;
  }
  return mv / m;
}

TimeSeriesRecorder::TimeSeriesRecorder(const Scenario& scenario, const World& world, std::ostream& out,
                                       OutputThread* thread)
    : scenario_(scenario), out_(out), rows_(&out, thread) {
  for (size_t i = 0; i < world.bodies().size(); ++i) bodies_.push_back({int(i)});
  wheelsets_ = world.bodies_with_role(BodyRole::Wheelset);
  curved_ = world.curved_track();
  for (const BodyId id : wheelsets_)
    for (const char* side : {".left", ".right"}) wheel_names_.push_back(world.bodies()[size_t(id.index)].name + side);
  const auto cars = world.bodies_with_role(BodyRole::CarBody);
  reference_ = cars.empty() ? world.bodies_with_role(BodyRole::BogieFrame).front() : cars.front();
  const VehicleLayout layout = layout_vehicle(scenario);
  for (size_t i = 0; i < layout.cars.size(); ++i) {
    const CarLayout& car = layout.cars[i];
    const double half = (car.body ? car.body->length : car.bogie->frame.length) / 2;
    car_points_.push_back({car.body ? cars.at(i) : reference_, half});
  }
  for (const std::string& p : layout.deviation_points()) maxima_.lateral_deviation.push_back({p, {}});

  // DCP walls as world_build.cpp lays them out: a type 1 wall has a face on
  // each side (left wheels stay left of it, right wheels right); an outside
  // wall's face is its inner side.
  for (size_t i = 0; i < scenario.containment.size(); ++i) {
    const ContainmentSpec& c = scenario.containment[i];
    const std::string name = "dcp_" + std::to_string(i + 1);
    const bool axle = c.type == 3;
    if (c.type == 1) {
      maxima_.dcp_clearance.push_back({name, 0, 0, "", false, c.width});
      faces_.push_back({{c.start, c.end, c.offset + c.width / 2, +1, 0, axle, &c},
                        {c.start, c.end, c.offset - c.width / 2, -1, 1, axle, &c}});
      continue;
    }
    if (c.side != "right") {
      maxima_.dcp_clearance.push_back({c.side == "both" ? name + ".left" : name, 0, 0, "", false, c.width});
      faces_.push_back({{c.start, c.end, c.offset, -1, 0, axle, &c}});
    }
    if (c.side != "left") {
      maxima_.dcp_clearance.push_back({c.side == "both" ? name + ".right" : name, 0, 0, "", false, c.width});
      faces_.push_back({{c.start, c.end, -c.offset, +1, 1, axle, &c}});
    }
  }

  std::string h = "time";
  for (const BodyId id : bodies_) {
    const std::string& n = world.bodies()[size_t(id.index)].name;
    for (const char* q : {"x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "ax", "ay", "az"})
      h += "," + n + "." + q;
    if (curved_)
      for (const char* q : {"station", "offset"}) h += "," + n + "." + q;
  }
  for (const BodyId id : world.bodies_with_role(BodyRole::Wheelset)) {
    const std::string& n = world.bodies()[size_t(id.index)].name;
    for (const char* side : {"left", "right"})
      for (const char* q : {"normal_force", "vertical_force", "lateral_force", "contact_angle"})
        h += "," + n + "." + side + "." + q;
  }
  for (const SeatState& s : world.seats()) h += "," + s.name + ".primary_compression";
  // Per DCP wall, the lateral force of all its load cells in the last step.
  for (const LoadCell& c : world.load_cells())
    if (walls_.empty() || walls_.back() != c.wall) walls_.push_back(c.wall);
  for (const std::string& w : walls_) h += "," + w + ".force";
  for (const CouplerState& c : world.couplers()) h += "," + c.name + ".coupler_force";
  for (const SecondaryState& s : world.secondaries())
    for (const char* q : {"air_spring_left_compression", "air_spring_right_compression", "yaw_damper_left_force",
                          "yaw_damper_right_force", "lateral_damper_force"})
      h += "," + s.name + "." + q;
  out_ << h << '\n';
  // Each body's orientation follows its x, y, z: after the time and the
  // bodies before it (4 values for its 3 angles, 6 more, the track's 2).
  std::vector<std::uint32_t> orientations;
  const std::uint32_t per_body = 13 + (curved_ ? 2 : 0);
  for (std::uint32_t b = 0; b < bodies_.size(); ++b) orientations.push_back(1 + b * per_body + 3);
  rows_.orientations_at(std::move(orientations));
  maxima_.initial_speed = maxima_.final_speed = maxima_.min_speed = vehicle_speed(world);
}

void TimeSeriesRecorder::sample(const World& world) {
  const std::vector<BodyState>& states = world.states();
  auto state = [&states](BodyId id) -> const BodyState& { return states[size_t(id.index)]; };
  const double t = world.time();
  rows_.put(t);
  auto put = [this](double v) { rows_.put(v); };
  for (const BodyId id : bodies_) {
    const BodyState& s = state(id);
    for (int k = 0; k < 3; ++k) put(s.position[k]);
    rows_.put_orientation(s.orientation);  // roll, pitch, yaw found on the output thread
    for (int k = 0; k < 3; ++k) put(s.velocity[k]);
    for (int k = 0; k < 3; ++k) put(s.acceleration[k]);
    if (curved_) {
      const TrackPoint tp = world.track_point(s.position);
      put(tp.station);
      put(tp.offset);
    }
  }

  const std::vector<BodyId>& ws = wheelsets_;
  for (size_t k = 0; k < ws.size(); ++k) {
    const std::string& name = world.bodies()[size_t(ws[k].index)].name;
    const Vec3 p = state(ws[k]).position;
    maxima_.wheelset_lateral_displacement.offer(std::abs(curved_ ? world.track_point(p).offset : p.y()), t, name);
    const WheelsetContact& c = world.wheel_contacts()[k];
    for (int side = 0; side < 2; ++side) {
      const WheelContact& w = c.wheel[size_t(side)];
      put(w.normal_force);
      put(w.vertical_force);
      put(w.lateral_force);
      put(w.contact_angle);
      const std::string& wheel = wheel_names_[2 * k + size_t(side)];
      maxima_.wheel_normal_force.offer(w.normal_force, t, wheel);
      maxima_.wheel_lateral_force.offer(std::abs(w.lateral_force), t, wheel);
      if (w.vertical_force > 0)
        maxima_.derailment_quotient.offer(std::abs(w.lateral_force) / w.vertical_force, t, wheel);
      // Over its rail and on it: a wheel handed over to Bullet is not measured (docs/outputs.md).
      if (world.wheel_on_rail(int(k), side) && std::isfinite(w.min_gap))
        maxima_.wheel_lift.offer(std::max(0.0, w.min_gap), t, wheel);
    }
  }
  for (const SeatState& s : world.seats()) {
    put(s.compression);
    maxima_.primary_compression.offer(s.compression, t, s.name);
  }
  if (!walls_.empty()) {
    std::vector<double> force(walls_.size(), 0.0);
    std::size_t w = 0;
    for (const LoadCell& c : world.load_cells()) {
      while (walls_[w] != c.wall) ++w;  // cells come wall by wall, as in the header
      force[w] += c.force;
    }
    for (const double f : force) put(f);
  }
  for (const CouplerState& c : world.couplers()) {
    put(c.force);
    maxima_.coupler_tension.offer(c.force, t, c.name);
    maxima_.coupler_compression.offer(-c.force, t, c.name);
  }
  for (const SecondaryState& s : world.secondaries())
    for (const double v : {s.air_spring_compression[0], s.air_spring_compression[1], s.yaw_damper_force[0],
                           s.yaw_damper_force[1], s.lateral_damper_force})
      put(v);
  const BodyState& ref = state(reference_);
  const std::string& ref_name = world.bodies()[size_t(reference_.index)].name;
  // Lateral deviation: wheelsets, then the body's front, centre and rear.
  // Lateral deviation (normal to the alignment on a curved track).
  std::vector<Deviation>& dev = maxima_.lateral_deviation;
  auto offset = [&](const Vec3& p) { return curved_ ? world.track_point(p).offset : p.y(); };
  for (size_t k = 0; k < ws.size(); ++k) dev[k].peak.offer(std::abs(offset(state(ws[k]).position)), t);
  for (size_t i = 0; i < car_points_.size(); ++i) {
    const BodyState& car = state(car_points_[i].first);
    const Vec3 along = car.orientation * Vec3(car_points_[i].second, 0, 0);
    const size_t k = ws.size() + 3 * i;
    dev[k].peak.offer(std::abs(offset(car.position + along)), t);
    dev[k + 1].peak.offer(std::abs(offset(car.position)), t);
    dev[k + 2].peak.offer(std::abs(offset(car.position - along)), t);
  }
  measure_clearance(world, t);
  // A wheel's outer face past a side barrier's inner face is over the barrier.
  const double reach = scenario_.vehicle.wheelset.back_to_back / 2 + kWheelWidth;
  for (const BodyId id : ws)
    if (std::abs(offset(state(id).position)) + reach > scenario_.track.side_barriers.offset)
      breach("side barrier: " + world.bodies()[size_t(id.index)].name + " went over it", t);
  const Vec3 ref_a = curved_ ? Vec3(world.track_point(ref.position).axes.transpose() * ref.acceleration) : ref.acceleration;
  maxima_.body_vertical_acceleration.offer(std::abs(ref_a.z()), t, ref_name);
  maxima_.body_lateral_acceleration.offer(std::abs(ref_a.y()), t, ref_name);
  const double v = vehicle_speed(world);
  maxima_.final_speed = v;
  maxima_.min_speed = std::min(maxima_.min_speed, v);

  rows_.end_row();
}

void TimeSeriesRecorder::flush() { rows_.finish(); }

void TimeSeriesRecorder::breach(const std::string& what, double t) {
  for (const std::string& b : maxima_.breaches)
    if (b.rfind(what, 0) == 0) return;
  std::string text = what + " at t = ";
  append_number(text, t);
  text += " s";
  maxima_.breaches.push_back(text);
}

void TimeSeriesRecorder::measure_clearance(const World& world, double t) {
  const WheelsetSpec& spec = scenario_.vehicle.wheelset;
  const std::vector<BodyId>& ws = wheelsets_;
  if (faces_.empty()) return;
  // Each wheelset's centre and axle in track coordinates (station, offset,
  // height: the world's on a straight track).
  std::vector<std::pair<Vec3, Vec3>>& at = wheelset_track_;
  at.resize(ws.size());
  for (size_t k = 0; k < ws.size(); ++k) {
    const BodyState& s = world.states()[size_t(ws[k].index)];
    at[k] = {s.position, s.orientation * Vec3::UnitY()};
    if (!curved_) continue;
    const TrackPoint p = world.track_point(s.position);
    at[k] = {Vec3(p.station, p.offset, p.height), p.axes.transpose() * at[k].second};
  }
  for (size_t w = 0; w < faces_.size(); ++w) {
    WallClearance& c = maxima_.dcp_clearance[w];
    for (const Face& f : faces_[w]) {
      const int side = f.side;
      for (size_t k = 0; k < ws.size(); ++k) {
        const BodyId id = ws[k];
        const auto& [position, axle] = at[k];
        if (position.x() < f.x0 || position.x() > f.x1) continue;
        // The wheel on `side` spans its flange back to its outer face; the
        // axle end is where the axle box's outer face is.
        const double wheel_sign = side == 0 ? 1.0 : -1.0;
        double lo, hi;
        if (f.axle) {
          lo = hi = position.y() + axle.y() * wheel_sign * (spec.axle_box_spacing / 2 + kAxleOverhang);
        } else {
          const double a = position.y() + axle.y() * wheel_sign * spec.back_to_back / 2;
          const double b = position.y() + axle.y() * wheel_sign * (spec.back_to_back / 2 + kWheelWidth);
          lo = std::min(a, b), hi = std::max(a, b);
        }
        // Type 1: the left wheel's inner face must stay left of the wall's
        // left face (+y side); an outside wall on the left: the left
        // wheel's outer face must stay right of it (-y side).
        const double face = f.y - f.facing * f.wall->face_setback(position.x());
        const double gap = f.facing > 0 ? lo - face : face - hi;
        // Past the wall's middle the part is on top of it, no longer guided
        // by the face; past its far face it has crossed it.
        const std::string& part = world.bodies()[size_t(id.index)].name;
        if (gap < -c.width / 2) breach(c.wall + ": " + part + " rode onto it", t);
        if (gap < -c.width) breach(c.wall + ": " + part + " crossed it", t);
        if (!c.seen || gap < c.min) {
          c.min = gap, c.time = t, c.seen = true;
          c.part = part + (side == 0 ? ".left" : ".right") + (f.axle ? " axle end" : "");
        }
      }
    }
  }
}

}  // namespace derail
