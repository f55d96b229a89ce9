// Scenario compiler (core/src/scenario_load.cpp): the shipped scenarios with
// their tabulated values, every error class with its whole message (file,
// line, column, key path), overrides, and the resolved-YAML round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "derail/scenario_load.hpp"
#include "derail/vehicle_layout.hpp"
#include "test_support.hpp"

namespace derail {
namespace {

namespace fs = std::filesystem;

const std::string kSource = DERAIL_SOURCE_DIR;
const std::string kScenarioDir = kSource + "/scenarios";

std::string Profile(const std::string& file) {
  return (fs::path(kSource) / "assets" / "profiles" / file).lexically_normal().string();
}

// The smallest valid scenario: only the required keys. Line numbers matter
// to the error tests below.
const std::string kMinimal = R"(name: minimal
simulation:
  duration: 1 s
track:
  rail:
    profile: ../assets/profiles/60E1_1in40.prr
vehicle:
  speed: 10 m/s
  bogie:
    wheelbase: 1.8 m
    frame:
      mass: 1900 kg
      inertia: {ixx: 1500 kg*m^2, iyy: 1100 kg*m^2, izz: 2500 kg*m^2}
    primary:
      coils:
        - {stiffness: 1 MN/m}
  wheelset:
    mass: 1200 kg
    inertia: {ixx: 700 kg*m^2, iyy: 120 kg*m^2, izz: 700 kg*m^2}
    profile: ../assets/profiles/S1002.prw
)";

// kMinimal with a car body (lines 8 to 10 are the body).
const std::string kWithBody = R"(name: with body
simulation:
  duration: 1 s
track:
  rail:
    profile: ../assets/profiles/60E1_1in40.prr
vehicle:
  body:
    mass: 5 t
    inertia: {ixx: 4166 kg*m^2, iyy: 58835 kg*m^2, izz: 62610 kg*m^2}
  speed: 10 m/s
  bogie:
    wheelbase: 1.8 m
    frame:
      mass: 1900 kg
      inertia: {ixx: 1500 kg*m^2, iyy: 1100 kg*m^2, izz: 2500 kg*m^2}
    primary:
      coils:
        - {stiffness: 1 MN/m}
  wheelset:
    mass: 1200 kg
    inertia: {ixx: 700 kg*m^2, iyy: 120 kg*m^2, izz: 700 kg*m^2}
    profile: ../assets/profiles/S1002.prw
)";

// Replaces the one occurrence of `from` in `text`.
std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the test scenario";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' is not unique";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

Scenario Load(const std::string& text, const std::vector<Override>& overrides = {}) {
  return load_scenario_text(text, "bad.yaml", kScenarioDir, overrides);
}

// The whole what() of the error that loading `text` raises.
std::string Error(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    Load(text, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the scenario loaded without an error";
  return "";
}

std::string OverrideError(const std::string& text) {
  try {
    parse_override(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "'" << text << "' parsed without an error";
  return "";
}

// ---------------------------------------------------------------------------
// Every number and every string of a Scenario, by key path (the test's own
// list; absent optional values are NaN).
// ---------------------------------------------------------------------------

using Numbers = std::vector<std::pair<std::string, double>>;

void Add(Numbers& out, const std::string& path, const Inertia& in) {
  out.emplace_back(path + ".ixx", in.ixx);
  out.emplace_back(path + ".iyy", in.iyy);
  out.emplace_back(path + ".izz", in.izz);
}

Numbers AllNumbers(const Scenario& s) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  Numbers n;
  const auto& sim = s.simulation;
  n.emplace_back("simulation.duration", sim.duration);
  n.emplace_back("simulation.time_step", sim.time_step);
  n.emplace_back("simulation.gravity", sim.gravity);
  n.emplace_back("simulation.solver_iterations", sim.solver_iterations);
  n.emplace_back("output.timeseries_rate", s.output.timeseries_rate);
  const auto& t = s.track;
  n.emplace_back("track.length", t.length);
  n.emplace_back("track.gauge", t.gauge);
  n.emplace_back("track.friction", t.friction);
  n.emplace_back("track.rail.height", t.rail.height);
  n.emplace_back("track.rail.foot_width", t.rail.foot_width);
  n.emplace_back("track.rail.head_width", t.rail.head_width);
  n.emplace_back("track.rail.web_thickness", t.rail.web_thickness);
  n.emplace_back("track.rail.pad_thickness", t.rail.pad_thickness);
  n.emplace_back("track.slab.width", t.slab.width);
  n.emplace_back("track.slab.thickness", t.slab.thickness);
  n.emplace_back("track.sleepers.spacing", t.sleepers.spacing);
  n.emplace_back("track.sleepers.length", t.sleepers.length);
  n.emplace_back("track.sleepers.width", t.sleepers.width);
  n.emplace_back("track.sleepers.height", t.sleepers.height);
  n.emplace_back("track.sleepers.first_position", t.sleepers.first_position);
  n.emplace_back("track.sleepers.breakable", t.sleepers.breakable);
  n.emplace_back("track.sleepers.break_impulse", t.sleepers.break_impulse);
  n.emplace_back("track.sleepers.break_force", t.sleepers.break_force);
  n.emplace_back("track.sleepers.mass", t.sleepers.mass);
  n.emplace_back("track.fasteners.enabled", t.fasteners.enabled);
  n.emplace_back("track.fasteners.distance_from_rail", t.fasteners.distance_from_rail);
  n.emplace_back("track.fasteners.length", t.fasteners.length);
  n.emplace_back("track.fasteners.width", t.fasteners.width);
  n.emplace_back("track.fasteners.height", t.fasteners.height);
  n.emplace_back("track.side_barriers.offset", t.side_barriers.offset);
  n.emplace_back("track.side_barriers.height", t.side_barriers.height);
  n.emplace_back("track.side_barriers.thickness", t.side_barriers.thickness);
  const auto& c = s.contact;
  n.emplace_back("contact.youngs_modulus", c.youngs_modulus);
  n.emplace_back("contact.poisson_ratio", c.poisson_ratio);
  n.emplace_back("contact.damping", c.damping);
  n.emplace_back("contact.rail_crown_radius", c.rail_crown_radius);
  const auto& v = s.vehicle;
  n.emplace_back("vehicle.speed", v.speed);
  n.emplace_back("vehicle.start_position", v.start_position);
  if (v.body) {
    const auto& b = *v.body;
    n.emplace_back("vehicle.body.mass", b.mass);
    Add(n, "vehicle.body.inertia", b.inertia);
    n.emplace_back("vehicle.body.cg_height", b.cg_height);
    n.emplace_back("vehicle.body.bogie_centres", b.bogie_centres);
    n.emplace_back("vehicle.body.length", b.length);
    n.emplace_back("vehicle.body.width", b.width);
    n.emplace_back("vehicle.body.height", b.height);
    const auto& l = b.link;
    n.emplace_back("vehicle.body.link.pivot_height", l.pivot_height);
    n.emplace_back("vehicle.body.link.side_bearer_spacing", l.side_bearer_spacing);
    n.emplace_back("vehicle.body.link.side_bearer_stiffness", l.side_bearer_stiffness);
    n.emplace_back("vehicle.body.link.side_bearer_damping", l.side_bearer_damping);
    n.emplace_back("vehicle.body.link.side_bearer_gap", l.side_bearer_gap);
    n.emplace_back("vehicle.body.link.pivot_yaw_damping", l.pivot_yaw_damping);
    if (b.secondary) {
      const SecondarySuspensionSpec& sec = *b.secondary;
      const AirSpringSpec& a = sec.air_springs;
      const std::string k = "vehicle.body.secondary.";
      for (const auto& [key, value] :
           {std::pair{"air_springs.spacing", a.spacing}, {"air_springs.height", a.height},
            {"air_springs.vertical_stiffness", a.vertical_stiffness}, {"air_springs.lateral_stiffness", a.lateral_stiffness},
            {"air_springs.longitudinal_stiffness", a.longitudinal_stiffness},
            {"air_springs.vertical_damping", a.vertical_damping}, {"air_springs.lateral_damping", a.lateral_damping},
            {"air_springs.longitudinal_damping", a.longitudinal_damping}, {"air_springs.vertical_travel", a.vertical_travel},
            {"air_springs.lateral_clearance", a.lateral_clearance}, {"air_springs.stop_stiffness", a.stop_stiffness},
            {"traction_stiffness", sec.traction_stiffness}, {"anti_roll_stiffness", sec.anti_roll_stiffness}})
        n.emplace_back(k + key, value);
      for (const auto& [key, d] : {std::pair{"lateral_damper", &sec.lateral_damper}, {"yaw_dampers", &sec.yaw_dampers}})
        if (*d)
          for (const auto& [field, value] :
               {std::pair{".damping", (*d)->damping}, {".series_stiffness", (*d)->series_stiffness},
                {".blow_off_force", (*d)->blow_off_force}, {".blow_off_damping", (*d)->blow_off_damping},
                {".spacing", (*d)->spacing}, {".height", (*d)->height}})
            n.emplace_back(k + key + field, value);
    }
  }
  const auto& bg = v.bogie;
  n.emplace_back("vehicle.bogie.wheelbase", bg.wheelbase);
  n.emplace_back("vehicle.bogie.frame.mass", bg.frame.mass);
  Add(n, "vehicle.bogie.frame.inertia", bg.frame.inertia);
  n.emplace_back("vehicle.bogie.frame.cg_height", bg.frame.cg_height);
  n.emplace_back("vehicle.bogie.frame.length", bg.frame.length);
  n.emplace_back("vehicle.bogie.frame.width", bg.frame.width);
  n.emplace_back("vehicle.bogie.frame.height", bg.frame.height);
  const auto& p = bg.primary;
  for (std::size_t i = 0; i < p.coils.size(); ++i) {
    const std::string coil = "vehicle.bogie.primary.coils[" + std::to_string(i) + "]";
    n.emplace_back(coil + ".stiffness", p.coils[i].stiffness);
    n.emplace_back(coil + ".free_length", p.coils[i].free_length.value_or(none));
    n.emplace_back(coil + ".solid_height", p.coils[i].solid_height.value_or(none));
  }
  n.emplace_back("vehicle.bogie.primary.solid_stiffness", p.solid_stiffness);
  n.emplace_back("vehicle.bogie.primary.vertical_damping", p.vertical_damping);
  n.emplace_back("vehicle.bogie.primary.longitudinal_stiffness", p.longitudinal_stiffness);
  n.emplace_back("vehicle.bogie.primary.lateral_stiffness", p.lateral_stiffness);
  n.emplace_back("vehicle.bogie.primary.longitudinal_damping", p.longitudinal_damping);
  n.emplace_back("vehicle.bogie.primary.lateral_damping", p.lateral_damping);
  n.emplace_back("vehicle.bogie.primary.lift_stop", p.lift_stop);
  n.emplace_back("vehicle.bogie.primary.longitudinal_stop", p.longitudinal_stop);
  n.emplace_back("vehicle.bogie.primary.lateral_stop", p.lateral_stop);
  const DetailedFrameSpec& dm = v.bogie.detailed;
  n.emplace_back("vehicle.bogie.detailed.side_frame_mass", dm.side_frame_mass);
  n.emplace_back("vehicle.bogie.detailed.side_frame_length", dm.side_frame_length);
  n.emplace_back("vehicle.bogie.detailed.side_frame_height", dm.side_frame_height);
  n.emplace_back("vehicle.bogie.detailed.vertical_stiffness", dm.vertical_stiffness);
  n.emplace_back("vehicle.bogie.detailed.lateral_stiffness", dm.lateral_stiffness);
  n.emplace_back("vehicle.bogie.detailed.longitudinal_stiffness", dm.longitudinal_stiffness);
  n.emplace_back("vehicle.bogie.detailed.vertical_damping", dm.vertical_damping);
  n.emplace_back("vehicle.bogie.detailed.lateral_damping", dm.lateral_damping);
  n.emplace_back("vehicle.bogie.detailed.longitudinal_damping", dm.longitudinal_damping);
  n.emplace_back("vehicle.bogie.detailed.tilt_stiffness", dm.tilt_stiffness);
  n.emplace_back("vehicle.bogie.detailed.warp_stiffness", dm.warp_stiffness);
  n.emplace_back("vehicle.bogie.detailed.tilt_damping", dm.tilt_damping);
  n.emplace_back("vehicle.bogie.detailed.warp_damping", dm.warp_damping);
  n.emplace_back("vehicle.bogie.detailed.lateral_stop", dm.lateral_stop);
  n.emplace_back("vehicle.bogie.detailed.lift_stop", dm.lift_stop);
  n.emplace_back("vehicle.bogie.detailed.stop_stiffness", dm.stop_stiffness);
  n.emplace_back("vehicle.bogie.detailed.tilt_stop", dm.tilt_stop);
  n.emplace_back("vehicle.bogie.detailed.warp_stop", dm.warp_stop);
  n.emplace_back("vehicle.bogie.detailed.rotation_stop_stiffness", dm.rotation_stop_stiffness);
  const auto& w = v.wheelset;
  n.emplace_back("vehicle.wheelset.mass", w.mass);
  Add(n, "vehicle.wheelset.inertia", w.inertia);
  n.emplace_back("vehicle.wheelset.wheel_radius", w.wheel_radius);
  n.emplace_back("vehicle.wheelset.back_to_back", w.back_to_back);
  n.emplace_back("vehicle.wheelset.axle_box_spacing", w.axle_box_spacing);
  n.emplace_back("vehicle.initial_lateral_offset", v.initial_lateral_offset);
  n.emplace_back("vehicle.initial_lateral_velocity", v.initial_lateral_velocity);
  n.emplace_back("vehicle.deceleration", v.deceleration);
  n.emplace_back("vehicle.deceleration_start", v.deceleration_start);
  for (const auto& [m, ms] : {std::pair{"concrete", &s.materials.concrete},
                               std::pair{"slab_concrete", &s.materials.slab_concrete},
                               std::pair{"steel", &s.materials.steel}}) {
    const std::string key = std::string("materials.") + m;
    n.emplace_back(key + ".stiffness", ms->stiffness);
    n.emplace_back(key + ".damping", ms->damping);
    n.emplace_back(key + ".friction", ms->friction);
    n.emplace_back(key + ".youngs_modulus", ms->youngs_modulus);
    n.emplace_back(key + ".poisson_ratio", ms->poisson_ratio);
    n.emplace_back(key + ".strength", ms->strength);
    n.emplace_back(key + ".confinement", ms->confinement);
    n.emplace_back(key + ".restitution", ms->restitution);
    n.emplace_back(key + ".density", ms->density);
  }
  if (const auto& d = s.derailment_device) {
    n.emplace_back("derailment_device.position", d->position);
    n.emplace_back("derailment_device.height", d->height);
    n.emplace_back("derailment_device.ramp_length", d->ramp_length);
    n.emplace_back("derailment_device.plateau_length", d->plateau_length);
    n.emplace_back("derailment_device.width", d->width);
    n.emplace_back("derailment_device.guide_angle", d->guide_angle);
    n.emplace_back("derailment_device.guide_length", d->guide_length);
    n.emplace_back("derailment_device.guide_height", d->guide_height);
    n.emplace_back("derailment_device.guide_offset", d->guide_offset);
    n.emplace_back("derailment_device.guide_friction", d->guide_friction);
    n.emplace_back("derailment_device.guide_stiffness", d->guide_stiffness);
    n.emplace_back("derailment_device.guide_damping", d->guide_damping);
    n.emplace_back("derailment_device.guide_max_force", d->guide_max_force.value_or(none));
  }
  for (std::size_t i = 0; i < s.containment.size(); ++i) {
    const ContainmentSpec& dcp = s.containment[i];
    const std::string key = "containment[" + std::to_string(i) + "]";
    n.emplace_back(key + ".type", dcp.type);
    n.emplace_back(key + ".start", dcp.start);
    n.emplace_back(key + ".end", dcp.end);
    n.emplace_back(key + ".offset", dcp.offset);
    n.emplace_back(key + ".height", dcp.height);
    n.emplace_back(key + ".width", dcp.width);
    n.emplace_back(key + ".load_cell_length", dcp.load_cell_length);
    n.emplace_back(key + ".stiffness", dcp.stiffness.value_or(none));
    n.emplace_back(key + ".joint_stiffness", dcp.joint_stiffness.value_or(none));
    n.emplace_back(key + ".anchorage.stiffness", dcp.anchorage.stiffness);
    n.emplace_back(key + ".anchorage.damping", dcp.anchorage.damping);
    n.emplace_back(key + ".anchorage.strength", dcp.anchorage.strength);
    n.emplace_back(key + ".anchorage.residual", dcp.anchorage.residual);
    n.emplace_back(key + ".anchorage.softening", dcp.anchorage.softening);
  }
  for (std::size_t i = 0; i < s.instruments.size(); ++i) {
    const std::string key = "instruments[" + std::to_string(i) + "].point";
    n.emplace_back(key + ".x", s.instruments[i].point.x);
    n.emplace_back(key + ".y", s.instruments[i].point.y);
    n.emplace_back(key + ".z", s.instruments[i].point.z);
  }
  n.emplace_back("instrument_rate", s.instrument_rate.value_or(none));
  // A filter is a Butterworth or a CFC channel: one of the two is absent.
  for (std::size_t i = 0; i < s.filters.size(); ++i) {
    const FilterSpec& f = s.filters[i];
    const std::string key = "filters[" + std::to_string(i) + "]";
    n.emplace_back(key + ".butterworth", f.butterworth.value_or(none));
    n.emplace_back(key + ".cfc", f.cfc.value_or(none));
    n.emplace_back(key + ".order", f.order);
    n.emplace_back(key + ".zero_phase", f.zero_phase);
  }
  if (s.expect) {
    const ExpectSpec& e = *s.expect;
    for (std::size_t i = 0; i < e.max_lateral_deviation.size(); ++i) {
      const std::string key = "expect.max_lateral_deviation[" + std::to_string(i) + "]";
      n.emplace_back(key + ".min", e.max_lateral_deviation[i].min.value_or(none));
      n.emplace_back(key + ".max", e.max_lateral_deviation[i].max.value_or(none));
    }
    n.emplace_back("expect.dcp_peak_force.min", e.dcp_peak_force ? e.dcp_peak_force->min.value_or(none) : none);
    n.emplace_back("expect.dcp_peak_force.max", e.dcp_peak_force ? e.dcp_peak_force->max.value_or(none) : none);
    n.emplace_back("expect.contained", e.contained ? double(*e.contained) : none);
  }
  return n;
}

// Keys of which one or the other is absent by design.
bool IsOneOf(const std::string& key) {
  return key.starts_with("filters[") && (key.ends_with(".butterworth") || key.ends_with(".cfc"));
}

std::vector<std::pair<std::string, std::string>> AllStrings(const Scenario& s) {
  std::vector<std::pair<std::string, std::string>> out = {
      {"name", s.name},
      {"description", s.description},
      {"simulation.impact_law", s.simulation.impact_law},
      {"simulation.narrow_phase", s.simulation.narrow_phase},
      {"simulation.track_pairs", s.simulation.track_pairs},
      {"contact.method", s.contact.method},
      {"track.rail.profile", s.track.rail.profile.path},
      {"vehicle.name", s.vehicle.name},
      {"vehicle.bogie.kind", s.vehicle.bogie.kind},
      {"vehicle.bogie.frame_model", s.vehicle.bogie.frame_model},
      {"vehicle.wheelset.profile", s.vehicle.wheelset.profile.path}};
  if (s.derailment_device) out.push_back({"derailment_device.side", s.derailment_device->side});
  for (std::size_t i = 0; i < s.containment.size(); ++i)
    out.push_back({"containment[" + std::to_string(i) + "].side", s.containment[i].side});
  for (std::size_t i = 0; i < s.instruments.size(); ++i) {
    const std::string key = "instruments[" + std::to_string(i) + "]";
    out.push_back({key + ".name", s.instruments[i].name});
    out.push_back({key + ".type", s.instruments[i].type});
    out.push_back({key + ".body", s.instruments[i].body});
  }
  for (std::size_t i = 0; i < s.filters.size(); ++i)
    out.push_back({"filters[" + std::to_string(i) + "].name", s.filters[i].name});
  if (s.expect)
    for (std::size_t i = 0; i < s.expect->max_lateral_deviation.size(); ++i)
      out.push_back({"expect.max_lateral_deviation[" + std::to_string(i) + "].point",
                     s.expect->max_lateral_deviation[i].point});
  return out;
}

// Bit-identical numbers (NaN marks an absent optional on both sides).
void ExpectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.vehicle.body.has_value(), b.vehicle.body.has_value());
  EXPECT_EQ(a.vehicle.bogie.primary.coils.size(), b.vehicle.bogie.primary.coils.size());
  const Numbers na = AllNumbers(a);
  const Numbers nb = AllNumbers(b);
  ASSERT_EQ(na.size(), nb.size());
  for (std::size_t i = 0; i < na.size(); ++i) {
    ASSERT_EQ(na[i].first, nb[i].first);
    if (std::isnan(na[i].second)) {
      EXPECT_TRUE(std::isnan(nb[i].second)) << na[i].first;
    } else {
      EXPECT_EQ(na[i].second, nb[i].second) << na[i].first;
    }
  }
  EXPECT_EQ(AllStrings(a), AllStrings(b));
}

// ---------------------------------------------------------------------------
// The shipped scenarios
// ---------------------------------------------------------------------------

TEST(ScenarioLoad, WagonHasTheTabulatedValues) {
  const Scenario s = test::load("wagon-52kmh-straight.yaml");
  EXPECT_EQ(s.name, "wagon-52kmh-straight");
  EXPECT_EQ(s.source_path, (fs::path(kScenarioDir) / "wagon-52kmh-straight.yaml").string());
  EXPECT_EQ(layout_vehicle(s).bogies.size(), 2u);
  EXPECT_EQ(layout_vehicle(s).body_names().size(), 7u);  // body, 2 x (frame + 2 wheelsets)
  EXPECT_EQ(s.simulation.duration, 5.0);
  EXPECT_EQ(s.simulation.time_step, 0.5e-3);
  EXPECT_EQ(s.output.timeseries_rate, 1000.0);
  EXPECT_EQ(s.track.length, 100.0);
  EXPECT_EQ(s.track.gauge, 1.435);
  EXPECT_EQ(s.track.friction, 0.3);
  EXPECT_EQ(s.track.rail.profile.path, Profile("60E1_1in40.prr"));
  EXPECT_EQ(s.track.sleepers.spacing, 0.65);
  EXPECT_EQ(s.track.fasteners.distance_from_rail, 0.155);
  EXPECT_EQ(s.vehicle.name, "study wagon");
  EXPECT_EQ(s.vehicle.speed, 52.0 * 1000 / 3600);
  EXPECT_EQ(s.vehicle.start_position, 20.0);
  ASSERT_TRUE(s.vehicle.body.has_value());
  const BodySpec& body = *s.vehicle.body;
  EXPECT_EQ(body.mass, 5000.0);
  EXPECT_EQ(body.inertia.ixx, 4166.0);
  EXPECT_EQ(body.inertia.iyy, 58835.0);
  EXPECT_EQ(body.inertia.izz, 62610.0);
  EXPECT_EQ(body.cg_height, 1.2);
  EXPECT_EQ(body.bogie_centres, 8.0);
  EXPECT_EQ(body.length, 12.0);
  EXPECT_EQ(body.width, 2.8);
  EXPECT_EQ(body.height, 0.6);  // default
  EXPECT_EQ(body.link.pivot_height, 0.75);
  EXPECT_EQ(body.link.side_bearer_spacing, 1.7);
  EXPECT_EQ(body.link.side_bearer_stiffness, 5e6);
  EXPECT_EQ(body.link.side_bearer_damping, 20e3);
  EXPECT_EQ(body.link.side_bearer_gap, 0.0);
  const BogieSpec& bogie = s.vehicle.bogie;
  EXPECT_EQ(bogie.kind, "welded");
  EXPECT_EQ(bogie.wheelbase, 1.8);
  EXPECT_EQ(bogie.frame.mass, 1961.0);
  EXPECT_EQ(bogie.frame.inertia.ixx, 1563.0);
  EXPECT_EQ(bogie.frame.inertia.iyy, 1114.0);
  EXPECT_EQ(bogie.frame.inertia.izz, 2574.0);
  EXPECT_EQ(bogie.frame.cg_height, 0.55);
  EXPECT_EQ(bogie.frame.length, 3.183);
  EXPECT_EQ(bogie.frame.width, 2.256);
  ASSERT_EQ(bogie.primary.coils.size(), 2u);
  const CoilSpec& outer = bogie.primary.coils[0];
  const CoilSpec& inner = bogie.primary.coils[1];
  EXPECT_EQ(outer.stiffness, 42.35 * 9.80665 / 1e-3);
  EXPECT_EQ(outer.free_length, 0.270);
  EXPECT_EQ(outer.solid_height, 0.155);
  EXPECT_EQ(inner.stiffness, 76.36 * 9.80665 / 1e-3);
  EXPECT_EQ(inner.free_length, 0.228);
  EXPECT_EQ(inner.solid_height, 0.138);
  EXPECT_EQ(bogie.primary.solid_stiffness, 200e6);
  EXPECT_EQ(bogie.primary.vertical_damping, 10e3);
  EXPECT_EQ(bogie.primary.longitudinal_stiffness, 5e6);
  EXPECT_EQ(bogie.primary.lateral_stiffness, 2e6);
  const WheelsetSpec& ws = s.vehicle.wheelset;
  EXPECT_EQ(ws.mass, 1269.5);
  EXPECT_EQ(ws.inertia.ixx, 700.0);
  EXPECT_EQ(ws.inertia.iyy, 120.0);
  EXPECT_EQ(ws.inertia.izz, 700.0);
  EXPECT_EQ(ws.wheel_radius, 0.43);
  EXPECT_EQ(ws.back_to_back, 1.36);
  EXPECT_EQ(ws.axle_box_spacing, 2.0);
  EXPECT_EQ(ws.profile.path, Profile("S1002.prw"));
}

TEST(ScenarioLoad, BogieHasTheTabulatedValues) {
  const Scenario s = test::load("bogie-27kmh-straight.yaml");
  EXPECT_EQ(s.name, "bogie-27kmh-straight");
  EXPECT_FALSE(s.vehicle.body.has_value());
  EXPECT_EQ(layout_vehicle(s).bogies.size(), 1u);
  EXPECT_EQ(s.simulation.duration, 3.0);
  EXPECT_EQ(s.simulation.time_step, 0.5e-3);
  EXPECT_EQ(s.output.timeseries_rate, 1000.0);  // default
  EXPECT_EQ(s.track.gauge, 1.435);
  EXPECT_EQ(s.vehicle.speed, 7.5);  // 27 km/h
  EXPECT_EQ(s.vehicle.start_position, 20.0);
  const BogieSpec& bogie = s.vehicle.bogie;
  EXPECT_EQ(bogie.kind, "three-piece");
  EXPECT_EQ(bogie.wheelbase, 1.676);
  EXPECT_EQ(bogie.frame.mass, 1585.0);
  EXPECT_EQ(bogie.frame.inertia.ixx, 1420.6);
  EXPECT_EQ(bogie.frame.inertia.iyy, 493.6);
  EXPECT_EQ(bogie.frame.inertia.izz, 1812.2);
  EXPECT_EQ(bogie.frame.cg_height, 0.5);
  EXPECT_EQ(bogie.frame.length, 2.6);
  EXPECT_EQ(bogie.frame.width, 2.35);
  ASSERT_EQ(bogie.primary.coils.size(), 1u);
  EXPECT_EQ(bogie.primary.coils[0].stiffness, 160e6);
  EXPECT_FALSE(bogie.primary.coils[0].free_length.has_value());
  EXPECT_FALSE(bogie.primary.coils[0].solid_height.has_value());
  EXPECT_EQ(bogie.primary.vertical_damping, 10e3);
  EXPECT_EQ(bogie.primary.longitudinal_stiffness, 10e6);
  EXPECT_EQ(bogie.primary.lateral_stiffness, 5e6);
  EXPECT_EQ(s.vehicle.wheelset.mass, 1107.5);
  EXPECT_EQ(s.vehicle.wheelset.inertia.ixx, 650.0);
  EXPECT_EQ(s.vehicle.wheelset.inertia.iyy, 110.0);
  EXPECT_EQ(s.vehicle.wheelset.profile.path, Profile("S1002.prw"));
}

// Absent keys take the defaults written in scenario.hpp.
TEST(ScenarioLoad, OmittedKeysTakeTheDocumentedDefaults) {
  const Scenario s = Load(kMinimal);
  Scenario expected;
  expected.name = "minimal";
  expected.simulation.duration = 1;
  expected.track.rail.profile.path = Profile("60E1_1in40.prr");
  expected.vehicle.speed = 10;
  expected.vehicle.bogie.wheelbase = 1.8;
  expected.vehicle.bogie.frame.mass = 1900;
  expected.vehicle.bogie.frame.inertia = {1500, 1100, 2500};
  expected.vehicle.bogie.primary.coils = {CoilSpec{1e6, std::nullopt, std::nullopt}};
  expected.vehicle.wheelset.mass = 1200;
  expected.vehicle.wheelset.inertia = {700, 120, 700};
  expected.vehicle.wheelset.profile.path = Profile("S1002.prw");
  ExpectSameScenario(s, expected);
  EXPECT_EQ(s.source_path, "bad.yaml");
  // Spot checks against the literal defaults.
  EXPECT_EQ(s.simulation.time_step, 0.5e-3);
  EXPECT_EQ(s.simulation.gravity, 9.80665);
  EXPECT_EQ(s.simulation.solver_iterations, 20);
  EXPECT_EQ(s.contact.youngs_modulus, 210e9);
  EXPECT_EQ(s.vehicle.bogie.kind, "");
  EXPECT_EQ(s.vehicle.start_position, 10.0);
}

TEST(ScenarioLoad, BodyDefaults) {
  const Scenario s = Load(kWithBody);
  ASSERT_TRUE(s.vehicle.body.has_value());
  EXPECT_EQ(s.vehicle.body->mass, 5000.0);
  EXPECT_EQ(s.vehicle.body->bogie_centres, 8.0);
  EXPECT_EQ(s.vehicle.body->link.side_bearer_stiffness, 5e6);
  EXPECT_EQ(s.vehicle.body->link.pivot_yaw_damping, 0.0);
}

TEST(ScenarioLoad, OptionalMappingsMayBeEmptyOrNull) {
  const Scenario s = Load(kMinimal + "output:\ncontact: ~\n");
  EXPECT_EQ(s.output.timeseries_rate, 1000.0);
  EXPECT_EQ(s.contact.damping, 15.0);
  // A null body is no body.
  EXPECT_FALSE(Load(Edit(kMinimal, "vehicle:\n", "vehicle:\n  body: ~\n")).vehicle.body.has_value());
}

TEST(ScenarioLoad, GravityInG) {
  const Scenario s = Load(Edit(kMinimal, "  duration: 1 s\n", "  duration: 1 s\n  gravity: 1 g\n"));
  EXPECT_EQ(s.simulation.gravity, 9.80665);
}

TEST(ScenarioLoad, AbsoluteProfilePathIsKept) {
  const Scenario s =
      Load(Edit(kMinimal, "../assets/profiles/S1002.prw", Profile("S1002.prw")));
  EXPECT_EQ(s.vehicle.wheelset.profile.path, Profile("S1002.prw"));
}

TEST(ScenarioLoad, LoadScenarioFileErrorsNameTheFileAsGiven) {
  test::TempDir dir;
  const fs::path file = dir.path() / "s.yaml";
  {
    std::ofstream out(file);
    out << "name: x\nsimulation: {duration: 1 s}\ntrack:\n  rail:\n    profile: p.prr\n";
  }
  try {
    load_scenario(file.string());
    FAIL() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":5:14: track.rail.profile: file '" + (dir.path() / "p.prr").string() +
                  "' does not exist (expected a path relative to the scenario's directory " +
                  dir.path().string() + ")");
  }
  const std::string missing = (dir.path() / "nope.yaml").string();
  try {
    load_scenario(missing);
    FAIL() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing + ": cannot open the file (expected a readable YAML file)");
    EXPECT_EQ(e.line(), 0);
  }
}

// ---------------------------------------------------------------------------
// Errors: the whole message, with line and column
// ---------------------------------------------------------------------------

TEST(ScenarioErrors, ErrorPartsAreAvailable) {
  try {
    Load(Edit(kMinimal, "speed: 10 m/s", "speed: 10"));
    FAIL() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), 8);
    EXPECT_EQ(e.column(), 10);
    EXPECT_EQ(e.key_path(), "vehicle.speed");
    EXPECT_EQ(e.message(), "a bare number needs a unit (expected a velocity [m/s])");
    EXPECT_EQ(std::string(e.what()),
              "bad.yaml:8:10: vehicle.speed: a bare number needs a unit (expected a velocity "
              "[m/s])");
  }
}

TEST(ScenarioErrors, YamlSyntax) {
  EXPECT_EQ(Error(Edit(kMinimal, "izz: 700 kg*m^2}", "izz: 700 kg*m^2")),
            "bad.yaml:20:12: invalid YAML: end of map flow not found (expected valid YAML syntax)");
  EXPECT_EQ(Error("name: a\n  b: c\n"),
            "bad.yaml:2:4: invalid YAML: illegal map value (expected valid YAML syntax)");
  EXPECT_EQ(Error("name: *nothing\n"),
            "bad.yaml:1:7: invalid YAML: the referenced anchor is not defined (expected valid "
            "YAML syntax)");
}

TEST(ScenarioErrors, DocumentShape) {
  EXPECT_EQ(Error(""),
            "bad.yaml:1:1: the scenario is empty (expected a mapping with required keys name, "
            "simulation, track, vehicle)");
  EXPECT_EQ(Error("# only a comment\n"),
            "bad.yaml:1:1: the scenario is empty (expected a mapping with required keys name, "
            "simulation, track, vehicle)");
  EXPECT_EQ(Error("- a\n- b\n"),
            "bad.yaml:1:1: is a sequence (expected a mapping with required keys name, "
            "simulation, track, vehicle)");
  EXPECT_EQ(Error(kMinimal + "---\nname: second\n"),
            "bad.yaml:22:1: a second YAML document (expected a single document)");
}

TEST(ScenarioErrors, UnknownKey) {
  EXPECT_EQ(Error(kMinimal + "vehicles: 2\n"),
            "bad.yaml:21:1: vehicles: unknown key (expected one of: name, description, "
            "simulation, output, track, contact, vehicle, train, materials, derailment_device, "
            "containment, cameras, instruments, instrument_rate, filters, expect)");
  EXPECT_EQ(Error(Edit(kMinimal, "    wheelbase: 1.8 m", "    wheelbse: 1.8 m")),
            "bad.yaml:10:5: vehicle.bogie.wheelbse: unknown key (expected one of: kind, "
            "wheelbase, frame_model, frame, primary, detailed)");
  EXPECT_EQ(Error(Edit(kMinimal, "{stiffness: 1 MN/m}", "{stiffness: 1 MN/m, free: 1 m}")),
            "bad.yaml:16:31: vehicle.bogie.primary.coils[0].free: unknown key (expected one "
            "of: stiffness, free_length, solid_height)");
  EXPECT_EQ(Error(Edit(kMinimal, "izz: 700 kg*m^2}", "izz: 700 kg*m^2, ixy: 0 kg*m^2}")),
            "bad.yaml:19:66: vehicle.wheelset.inertia.ixy: unknown key (expected one of: ixx, "
            "iyy, izz)");
}

TEST(ScenarioErrors, MissingRequiredKey) {
  // Reported at the parent mapping, with the full path of the missing key.
  EXPECT_EQ(Error(Edit(kMinimal, "name: minimal\n", "")),
            "bad.yaml:1:1: name: missing required key (expected a string)");
  EXPECT_EQ(Error(Edit(kMinimal, "  speed: 10 m/s\n", "")),
            "bad.yaml:8:3: vehicle.speed: missing required key (expected a velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "  duration: 1 s\n", "  time_step: 1 ms\n")),
            "bad.yaml:3:3: simulation.duration: missing required key (expected a time [s])");
  EXPECT_EQ(Error(Edit(kMinimal, "iyy: 120 kg*m^2, ", "")),
            "bad.yaml:19:14: vehicle.wheelset.inertia.iyy: missing required key (expected a "
            "moment of inertia [kg*m^2])");
  EXPECT_EQ(Error(Edit(kMinimal, "    profile: ../assets/profiles/S1002.prw\n", "")),
            "bad.yaml:18:5: vehicle.wheelset.profile: missing required key (expected a file "
            "path)");
  EXPECT_EQ(Error(Edit(kMinimal, "        - {stiffness: 1 MN/m}",
                       "        - {stiffness: 1 MN/m, free_length: 200 mm}\n"
                       "        - {free_length: 200 mm}")),
            "bad.yaml:17:11: vehicle.bogie.primary.coils[1].stiffness: missing required key "
            "(expected a stiffness [N/m])");
  EXPECT_EQ(Error(Edit(kMinimal, "      coils:\n        - {stiffness: 1 MN/m}\n",
                       "      vertical_damping: 1 kN*s/m\n")),
            "bad.yaml:15:7: vehicle.bogie.primary.coils: missing required key (expected a "
            "sequence of mappings)");
  EXPECT_EQ(Error(Edit(kWithBody, "    mass: 5 t\n", "")),
            "bad.yaml:9:5: vehicle.body.mass: missing required key (expected a mass [kg])");
}

TEST(ScenarioErrors, MissingRequiredMapping) {
  EXPECT_EQ(Error(Edit(kMinimal, "simulation:\n  duration: 1 s\n", "")),
            "bad.yaml:1:1: simulation: missing required key (expected a mapping with required "
            "keys duration)");
  EXPECT_EQ(Error(Edit(kMinimal,
                       "      inertia: {ixx: 1500 kg*m^2, iyy: 1100 kg*m^2, izz: 2500 kg*m^2}\n",
                       "")),
            "bad.yaml:12:7: vehicle.bogie.frame.inertia: missing required key (expected a "
            "mapping with required keys ixx, iyy, izz)");
  EXPECT_EQ(Error(Edit(kMinimal, "simulation:\n  duration: 1 s\n", "simulation:\n")),
            "bad.yaml:2:1: simulation: has no value (expected a mapping with required keys "
            "duration)");
}

TEST(ScenarioErrors, DuplicateKey) {
  EXPECT_EQ(Error(Edit(kMinimal, "  speed: 10 m/s\n", "  speed: 10 m/s\n  speed: 20 m/s\n")),
            "bad.yaml:9:3: vehicle.speed: duplicate key, already given at line 8, column 3 "
            "(expected each key at most once)");
  EXPECT_EQ(Error(Edit(kMinimal, "{ixx: 700 kg*m^2,", "{ixx: 700 kg*m^2, ixx: 1 kg*m^2,")),
            "bad.yaml:19:32: vehicle.wheelset.inertia.ixx: duplicate key, already given at "
            "line 19, column 15 (expected each key at most once)");
}

TEST(ScenarioErrors, NonScalarKey) {
  EXPECT_EQ(Error(kMinimal + "? [a, b]\n: c\n"),
            "bad.yaml:21:3: a key is a sequence (expected a key name)");
  // yaml-cpp reads ",," in a flow mapping as an entry with a null key.
  EXPECT_EQ(Error(Edit(kMinimal, "{ixx: 700 kg*m^2,", "{ixx: 700 kg*m^2,,")),
            "bad.yaml:19:31: vehicle.wheelset.inertia: a key is null (expected a key name)");
}

TEST(ScenarioErrors, WrongYamlType) {
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: {value: 10 m/s}")),
            "bad.yaml:8:10: vehicle.speed: is a mapping (expected a velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: [10 m/s]")),
            "bad.yaml:8:10: vehicle.speed: is a sequence (expected a velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed:")),
            "bad.yaml:8:3: vehicle.speed: has no value (expected a velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "name: minimal", "name: [a, b]")),
            "bad.yaml:1:7: name: is a sequence (expected a string)");
  EXPECT_EQ(Error(Edit(kMinimal, "simulation:\n  duration: 1 s\n", "simulation: 1 s\n")),
            "bad.yaml:2:13: simulation: is a scalar (expected a mapping with required keys "
            "duration)");
  EXPECT_EQ(Error(kMinimal + "output: [1000 Hz]\n"),
            "bad.yaml:21:9: output: is a sequence (expected a mapping)");
  EXPECT_EQ(Error(Edit(kMinimal, "      coils:\n        - {stiffness: 1 MN/m}\n",
                       "      coils: {stiffness: 1 MN/m}\n")),
            "bad.yaml:15:14: vehicle.bogie.primary.coils: is a mapping (expected a sequence of "
            "mappings)");
  EXPECT_EQ(Error(Edit(kMinimal, "        - {stiffness: 1 MN/m}", "        - 1 MN/m")),
            "bad.yaml:16:11: vehicle.bogie.primary.coils[0]: is a scalar (expected a mapping "
            "with required keys stiffness)");
  EXPECT_EQ(Error(Edit(kMinimal, "      coils:\n        - {stiffness: 1 MN/m}\n",
                       "      coils: []\n")),
            "bad.yaml:15:14: vehicle.bogie.primary.coils: is empty (expected at least one item)");
  EXPECT_EQ(Error(Edit(kMinimal, "  duration: 1 s\n", "  duration: 1 s\n  solver_iterations: 20.5\n")),
            "bad.yaml:4:22: simulation.solver_iterations: '20.5' is not an integer (expected an "
            "integer, e.g. 20)");
  EXPECT_EQ(Error(Edit(kMinimal, "  duration: 1 s\n", "  duration: 1 s\n  solver_iterations: 2e1\n")),
            "bad.yaml:4:22: simulation.solver_iterations: '2e1' is not an integer (expected an "
            "integer, e.g. 20)");
}

TEST(ScenarioErrors, BadQuantity) {
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: 10 kmh")),
            "bad.yaml:8:10: vehicle.speed: unknown unit symbol 'kmh' (known symbols: m mm cm km "
            "kg g t s ms min h N kN MN kgf Pa kPa MPa GPa Hz kHz rad mrad deg J kJ W kW)");
  EXPECT_EQ(Error(Edit(kMinimal, "wheelbase: 1.8 m", "wheelbase: 1.8 kg")),
            "bad.yaml:10:16: vehicle.bogie.wheelbase: unit 'kg' is a mass (expected a length "
            "[m])");
  EXPECT_EQ(Error(Edit(kMinimal, "mass: 1200 kg", "mass: 1200")),
            "bad.yaml:18:11: vehicle.wheelset.mass: a bare number needs a unit (expected a mass "
            "[kg])");
  EXPECT_EQ(Error(Edit(kMinimal, "{stiffness: 1 MN/m}", "{stiffness: 1 MN}")),
            "bad.yaml:16:23: vehicle.bogie.primary.coils[0].stiffness: unit 'MN' is a force "
            "(expected a stiffness [N/m])");
  EXPECT_EQ(Error(kMinimal + "contact:\n  damping: 15\n"),
            "bad.yaml:22:12: contact.damping: a bare number needs a unit (expected an inverse "
            "velocity [s/m])");
  EXPECT_EQ(Error(kMinimal + "contact:\n  poisson_ratio: 0.3 m\n"),
            "bad.yaml:22:18: contact.poisson_ratio: unit 'm' is a length (expected a plain "
            "number)");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: fast")),
            "bad.yaml:8:10: vehicle.speed: 'fast' does not start with a number (expected a "
            "velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: .nan m/s")),
            "bad.yaml:8:10: vehicle.speed: '.nan m/s' does not start with a number (expected a "
            "velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: nan m/s")),
            "bad.yaml:8:10: vehicle.speed: 'nan m/s' is not a finite number (expected a "
            "velocity [m/s])");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: \"\"")),
            "bad.yaml:8:10: vehicle.speed: empty value (expected a velocity [m/s])");
}

TEST(ScenarioErrors, ProfileFile) {
  const std::string missing = kSource + "/assets/profiles/S1003.prw";
  EXPECT_EQ(Error(Edit(kMinimal, "S1002.prw", "S1003.prw")),
            "bad.yaml:20:14: vehicle.wheelset.profile: file '" + missing +
                "' does not exist (expected a path relative to the scenario's directory " +
                kScenarioDir + ")");
  EXPECT_EQ(Error(Edit(kMinimal, "../assets/profiles/S1002.prw", "../assets/profiles")),
            "bad.yaml:20:14: vehicle.wheelset.profile: '" + kSource +
                "/assets/profiles' is not a regular file (expected a profile file)");
  EXPECT_EQ(Error(Edit(kMinimal, "../assets/profiles/S1002.prw", "''")),
            "bad.yaml:20:14: vehicle.wheelset.profile: is empty (expected a file path)");
}

// ---------------------------------------------------------------------------
// Validation: each range at the offending key, naming the allowed range
// ---------------------------------------------------------------------------

// kMinimal with `line` inserted after `after`; the error is expected on the
// inserted line.
std::string Insert(const std::string& after, const std::string& line) {
  return Edit(kMinimal, after, after + line);
}

TEST(ScenarioValidation, Masses) {
  EXPECT_EQ(Error(Edit(kMinimal, "mass: 1900 kg", "mass: 0 kg")),
            "bad.yaml:12:13: vehicle.bogie.frame.mass: 0 kg is out of range (expected mass > 0 "
            "kg)");
  EXPECT_EQ(Error(Edit(kMinimal, "mass: 1200 kg", "mass: -1 t")),
            "bad.yaml:18:11: vehicle.wheelset.mass: -1000 kg is out of range (expected mass > 0 "
            "kg)");
  EXPECT_EQ(Error(Edit(kWithBody, "mass: 5 t", "mass: 0 t")),
            "bad.yaml:9:11: vehicle.body.mass: 0 kg is out of range (expected mass > 0 kg)");
}

TEST(ScenarioValidation, Inertia) {
  EXPECT_EQ(Error(Edit(kMinimal, "{ixx: 700 kg*m^2,", "{ixx: 0 kg*m^2,")),
            "bad.yaml:19:20: vehicle.wheelset.inertia.ixx: 0 kg*m^2 is out of range (expected "
            "ixx > 0 kg*m^2)");
  EXPECT_EQ(Error(Edit(kMinimal, "{ixx: 1500 kg*m^2,", "{ixx: 3700 kg*m^2,")),
            "bad.yaml:13:22: vehicle.bogie.frame.inertia.ixx: 3700 kg*m^2 is out of range "
            "(expected ixx <= iyy + izz = 3600 kg*m^2, the triangle inequality)");
  EXPECT_EQ(Error(Edit(kMinimal, "iyy: 120 kg*m^2", "iyy: 1500 kg*m^2")),
            "bad.yaml:19:37: vehicle.wheelset.inertia.iyy: 1500 kg*m^2 is out of range "
            "(expected iyy <= ixx + izz = 1400 kg*m^2, the triangle inequality)");
  EXPECT_EQ(Error(Edit(kWithBody, "izz: 62610 kg*m^2", "izz: 63002 kg*m^2")),
            "bad.yaml:10:57: vehicle.body.inertia.izz: 63002 kg*m^2 is out of range (expected "
            "izz <= ixx + iyy = 63001 kg*m^2, the triangle inequality)");
  // Equality is allowed (a flat body).
  EXPECT_NO_THROW(Load(Edit(kWithBody, "izz: 62610 kg*m^2", "izz: 63001 kg*m^2")));
}

TEST(ScenarioValidation, TrackGeometry) {
  EXPECT_EQ(Error(Insert("track:\n", "  gauge: 1435 m\n")),
            "bad.yaml:5:10: track.gauge: 1435 m is out of range (expected 0.6 m <= gauge <= 1.7 "
            "m)");
  EXPECT_EQ(Error(Insert("track:\n", "  gauge: 599 mm\n")),
            "bad.yaml:5:10: track.gauge: 0.599 m is out of range (expected 0.6 m <= gauge <= 1.7 "
            "m)");
  EXPECT_NO_THROW(Load(Insert("track:\n", "  gauge: 1700 mm\n")));
  EXPECT_EQ(Error(Insert("track:\n", "  friction: 1.6\n")),
            "bad.yaml:5:13: track.friction: 1.6 is out of range (expected 0 <= friction <= 1.5)");
  EXPECT_EQ(Error(Insert("track:\n", "  friction: -0.1\n")),
            "bad.yaml:5:13: track.friction: -0.1 is out of range (expected 0 <= friction <= 1.5)");
  EXPECT_EQ(Error(Insert("track:\n", "  sleepers: {spacing: 250 mm}\n")),
            "bad.yaml:5:23: track.sleepers.spacing: 0.25 m is out of range (expected spacing > "
            "width = 0.28 m)");
  EXPECT_EQ(Error(Insert("track:\n", "  slab: {thickness: 0 m}\n")),
            "bad.yaml:5:21: track.slab.thickness: 0 m is out of range (expected thickness > 0 "
            "m)");
  EXPECT_EQ(Error(Insert("track:\n", "  side_barriers: {height: -1 m}\n")),
            "bad.yaml:5:27: track.side_barriers.height: -1 m is out of range (expected height > "
            "0 m)");
  EXPECT_EQ(Error(Insert("track:\n", "  length: 0 m\n")),
            "bad.yaml:5:11: track.length: 0 m is out of range (expected length > 0 m)");
}

TEST(ScenarioValidation, VehicleMustFitOnTheTrack) {
  // Single bogie: frame length 3 m (default), start_position 10 m (default).
  // The default start position does not fit the given track: reported at
  // the track length.
  EXPECT_EQ(Error(Insert("track:\n", "  length: 11 m\n")),
            "bad.yaml:5:11: track.length: 11 m is out of range (expected length >= 12.5 m, so "
            "that the 3 m long vehicle at vehicle.start_position = 10 m is 1 m clear of the track "
            "end)");
  EXPECT_EQ(Error(Edit(Insert("vehicle:\n", "  start_position: 10.5 m\n"), "track:\n",
                       "track:\n  length: 12 m\n")),
            "bad.yaml:9:19: vehicle.start_position: 10.5 m is out of range (expected 2.5 m <= "
            "start_position <= 9.5 m, so that the 3 m long vehicle is 1 m clear of both track "
            "ends)");
  EXPECT_EQ(Error(Insert("track:\n", "  length: 4.5 m\n")),
            "bad.yaml:5:11: track.length: 4.5 m is out of range (expected length >= 5 m: the 3 m "
            "long vehicle plus 1 m at each end)");
  EXPECT_NO_THROW(Load(Insert("vehicle:\n", "  start_position: 2.5 m\n")));
  EXPECT_EQ(Error(Insert("vehicle:\n", "  start_position: 2.4 m\n")),
            "bad.yaml:8:19: vehicle.start_position: 2.4 m is out of range (expected 2.5 m <= "
            "start_position <= 97.5 m, so that the 3 m long vehicle is 1 m clear of both track "
            "ends)");
  // With a body, the body's 12 m (default) sets the length.
  EXPECT_EQ(Error(Edit(kWithBody, "  speed: 10 m/s\n", "  speed: 10 m/s\n  start_position: 6 m\n")),
            "bad.yaml:12:19: vehicle.start_position: 6 m is out of range (expected 7 m <= "
            "start_position <= 93 m, so that the 12 m long vehicle is 1 m clear of both track "
            "ends)");
}

TEST(ScenarioValidation, BogieAndBody) {
  EXPECT_EQ(Error(Edit(kMinimal, "wheelbase: 1.8 m", "wheelbase: 4.5 m")),
            "bad.yaml:10:16: vehicle.bogie.wheelbase: 4.5 m is out of range (expected 1 m <= "
            "wheelbase <= 4 m)");
  EXPECT_EQ(Error(Edit(kMinimal, "wheelbase: 1.8 m", "wheelbase: 999 mm")),
            "bad.yaml:10:16: vehicle.bogie.wheelbase: 0.999 m is out of range (expected 1 m <= "
            "wheelbase <= 4 m)");
  EXPECT_EQ(Error(Edit(kMinimal, "    wheelbase: 1.8 m\n", "    wheelbase: 1.8 m\n    kind: freight\n")),
            "bad.yaml:11:11: vehicle.bogie.kind: 'freight' is not a bogie kind (expected welded "
            "or three-piece)");
  EXPECT_EQ(Error(Edit(kWithBody, "    mass: 5 t\n", "    mass: 5 t\n    bogie_centres: 1.8 m\n")),
            "bad.yaml:10:20: vehicle.body.bogie_centres: 1.8 m is out of range (expected "
            "bogie_centres > vehicle.bogie.wheelbase = 1.8 m)");
  EXPECT_EQ(Error(Edit(kWithBody, "    mass: 5 t\n", "    mass: 5 t\n    link: {side_bearer_gap: -1 mm}\n")),
            "bad.yaml:10:29: vehicle.body.link.side_bearer_gap: -0.001 m is out of range "
            "(expected side_bearer_gap >= 0 m)");
  EXPECT_EQ(Error(Edit(kMinimal, "      mass: 1900 kg\n", "      mass: 1900 kg\n      height: 0 m\n")),
            "bad.yaml:13:15: vehicle.bogie.frame.height: 0 m is out of range (expected height > "
            "0 m)");
}

TEST(ScenarioValidation, Coils) {
  EXPECT_EQ(Error(Edit(kMinimal, "{stiffness: 1 MN/m}", "{stiffness: 0 N/m}")),
            "bad.yaml:16:23: vehicle.bogie.primary.coils[0].stiffness: 0 N/m is out of range "
            "(expected stiffness > 0 N/m)");
  // More than one coil: each needs free_length; reported at the coil.
  EXPECT_EQ(Error(Edit(kMinimal, "        - {stiffness: 1 MN/m}",
                       "        - {stiffness: 1 MN/m, free_length: 270 mm}\n"
                       "        - {stiffness: 2 MN/m}")),
            "bad.yaml:17:11: vehicle.bogie.primary.coils[1].free_length: missing required key "
            "(expected a length [m]: every coil needs free_length when the nest has more than "
            "one coil)");
  EXPECT_EQ(Error(Edit(kMinimal, "{stiffness: 1 MN/m}",
                       "{stiffness: 1 MN/m, free_length: 270 mm, solid_height: 270 mm}")),
            "bad.yaml:16:66: vehicle.bogie.primary.coils[0].solid_height: 0.27 m is out of "
            "range (expected solid_height < free_length = 0.27 m)");
  EXPECT_EQ(Error(Edit(kMinimal, "{stiffness: 1 MN/m}", "{stiffness: 1 MN/m, free_length: 0 mm}")),
            "bad.yaml:16:44: vehicle.bogie.primary.coils[0].free_length: 0 m is out of range "
            "(expected free_length > 0 m)");
  // A single coil needs no free length, and a solid height alone is fine.
  EXPECT_NO_THROW(Load(Edit(kMinimal, "{stiffness: 1 MN/m}", "{stiffness: 1 MN/m, solid_height: 1 m}")));
}

TEST(ScenarioValidation, Wheelset) {
  EXPECT_EQ(Error(Insert("    mass: 1200 kg\n", "    wheel_radius: 0.75 m\n")),
            "bad.yaml:19:19: vehicle.wheelset.wheel_radius: 0.75 m is out of range (expected 0.2 "
            "m <= wheel_radius <= 0.7 m)");
  EXPECT_EQ(Error(Insert("    mass: 1200 kg\n", "    back_to_back: 1420 mm\n")),
            "bad.yaml:19:19: vehicle.wheelset.back_to_back: 1.42 m is out of range (expected "
            "back_to_back < track.gauge - 0.02 m = 1.415 m)");
  EXPECT_EQ(Error(Insert("    mass: 1200 kg\n", "    back_to_back: 0 m\n")),
            "bad.yaml:19:19: vehicle.wheelset.back_to_back: 0 m is out of range (expected "
            "back_to_back > 0 m)");
  // A narrower gauge makes the default back-to-back (1.36 m) too wide: as
  // back_to_back is not given, the rule is reported at the gauge.
  EXPECT_EQ(Error(Insert("track:\n", "  gauge: 1000 mm\n")),
            "bad.yaml:5:10: track.gauge: 1 m is out of range (expected gauge > "
            "vehicle.wheelset.back_to_back + 0.02 m = 1.38 m)");
  EXPECT_EQ(Error(Insert("    mass: 1200 kg\n", "    axle_box_spacing: 1.36 m\n")),
            "bad.yaml:19:23: vehicle.wheelset.axle_box_spacing: 1.36 m is out of range (expected "
            "axle_box_spacing > back_to_back = 1.36 m)");
}

TEST(ScenarioValidation, SimulationAndOutput) {
  EXPECT_EQ(Error(Edit(kMinimal, "duration: 1 s", "duration: 0 s")),
            "bad.yaml:3:13: simulation.duration: 0 s is out of range (expected duration > 0 s)");
  EXPECT_EQ(Error(Insert("  duration: 1 s\n", "  time_step: 2.5 ms\n")),
            "bad.yaml:4:14: simulation.time_step: 0.0025 s is out of range (expected 0 s < "
            "time_step <= 0.002 s)");
  EXPECT_EQ(Error(Insert("  duration: 1 s\n", "  time_step: 0 ms\n")),
            "bad.yaml:4:14: simulation.time_step: 0 s is out of range (expected 0 s < time_step "
            "<= 0.002 s)");
  EXPECT_NO_THROW(Load(Insert("  duration: 1 s\n", "  time_step: 2 ms\n") +
                       "output: {timeseries_rate: 500 Hz}\n"));
  EXPECT_EQ(Error(Insert("  duration: 1 s\n", "  solver_iterations: 0\n")),
            "bad.yaml:4:22: simulation.solver_iterations: 0 is out of range (expected 1 <= "
            "solver_iterations <= 1000)");
  EXPECT_EQ(Error(Insert("  duration: 1 s\n", "  solver_iterations: 1001\n")),
            "bad.yaml:4:22: simulation.solver_iterations: 1001 is out of range (expected 1 <= "
            "solver_iterations <= 1000)");
  EXPECT_EQ(Error(Insert("  duration: 1 s\n", "  gravity: -1 g\n")),
            "bad.yaml:4:12: simulation.gravity: -9.80665 m/s^2 is out of range (expected gravity "
            ">= 0 m/s^2)");
  EXPECT_EQ(Error(kMinimal + "output: {timeseries_rate: 2.5 kHz}\n"),
            "bad.yaml:21:27: output.timeseries_rate: 2500 Hz is out of range (expected 0 Hz < "
            "timeseries_rate <= 1/simulation.time_step = 2000 Hz)");
  EXPECT_EQ(Error(kMinimal + "output: {timeseries_rate: 0 Hz}\n"),
            "bad.yaml:21:27: output.timeseries_rate: 0 Hz is out of range (expected "
            "timeseries_rate > 0 Hz)");
  EXPECT_NO_THROW(Load(kMinimal + "output: {timeseries_rate: 2 kHz}\n"));
  // The default rate (1000 Hz) with a coarse step: reported at the step.
  EXPECT_EQ(Error(Insert("  duration: 1 s\n", "  time_step: 1.5 ms\n")),
            "bad.yaml:4:14: simulation.time_step: 0.0015 s is out of range (expected time_step "
            "<= 1/output.timeseries_rate = 0.001 s)");
}

TEST(ScenarioValidation, ContactSpeedName) {
  EXPECT_EQ(Error(kMinimal + "contact: {poisson_ratio: 0.5}\n"),
            "bad.yaml:21:26: contact.poisson_ratio: 0.5 is out of range (expected 0 <= "
            "poisson_ratio < 0.5)");
  EXPECT_EQ(Error(kMinimal + "contact: {youngs_modulus: 0 GPa}\n"),
            "bad.yaml:21:27: contact.youngs_modulus: 0 Pa is out of range (expected "
            "youngs_modulus > 0 Pa)");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: 541 km/h")),
            "bad.yaml:8:10: vehicle.speed: 150.27777777777777 m/s is out of range (expected 0 m/s "
            "<= speed <= 150 m/s)");
  EXPECT_EQ(Error(Edit(kMinimal, "speed: 10 m/s", "speed: -1 m/s")),
            "bad.yaml:8:10: vehicle.speed: -1 m/s is out of range (expected 0 m/s <= speed <= 150 "
            "m/s)");
  EXPECT_EQ(Error(Edit(kMinimal, "name: minimal", "name: ''")),
            "bad.yaml:1:7: name: is empty (expected a scenario name)");
}

// ---------------------------------------------------------------------------
// Overrides
// ---------------------------------------------------------------------------

TEST(ScenarioOverrides, ParseOverride) {
  const Override o = parse_override("vehicle.speed=40 km/h");
  EXPECT_EQ(o.key_path, "vehicle.speed");
  EXPECT_EQ(o.value, "40 km/h");
  const Override eq = parse_override("name=a=b");
  EXPECT_EQ(eq.key_path, "name");
  EXPECT_EQ(eq.value, "a=b");
  EXPECT_EQ(parse_override("vehicle.bogie.primary.coils[1].stiffness=1 kN/mm").key_path,
            "vehicle.bogie.primary.coils[1].stiffness");
}

TEST(ScenarioOverrides, ParseOverrideErrors) {
  EXPECT_EQ(OverrideError("vehicle.speed"),
            "--set:1:14: vehicle.speed: missing '=' (expected key.path=value, e.g. "
            "vehicle.speed=40 km/h)");
  EXPECT_EQ(OverrideError("=5"), "--set:1:1: empty key path (expected key.path=value)");
  EXPECT_EQ(OverrideError("vehicle..speed=1 m/s"),
            "--set:1:9: vehicle..speed: empty key name (expected key names joined by '.', with "
            "[i] for sequence items)");
  EXPECT_EQ(OverrideError("vehicle.speed =1 m/s"),
            "--set:1:14: vehicle.speed : unexpected ' ' (expected key names joined by '.', with "
            "[i] for sequence items)");
  EXPECT_EQ(OverrideError("vehicle.bogie.primary.coils[x].stiffness=1 N/m"),
            "--set:1:28: vehicle.bogie.primary.coils[x].stiffness: bad sequence index (expected "
            "key names joined by '.', with [i] for sequence items)");
  EXPECT_EQ(OverrideError("[0]=1"),
            "--set:1:1: [0]: a key path cannot start with an index (expected key names joined "
            "by '.', with [i] for sequence items)");
  EXPECT_EQ(OverrideError("vehicle.=1"),
            "--set:1:9: vehicle.: empty key name (expected key names joined by '.', with [i] for "
            "sequence items)");
}

TEST(ScenarioOverrides, ReplaceValues) {
  const Scenario s = test::load("wagon-52kmh-straight.yaml",
                                {parse_override("vehicle.speed=40 km/h"),
                                 parse_override("track.friction=0.4"),
                                 parse_override("vehicle.bogie.primary.coils[1].stiffness=80 kgf/mm"),
                                 parse_override("vehicle.speed=45 km/h")});
  EXPECT_EQ(s.vehicle.speed, 45.0 * 1000 / 3600);  // the later override wins
  EXPECT_EQ(s.track.friction, 0.4);
  EXPECT_EQ(s.vehicle.bogie.primary.coils[1].stiffness, 80 * 9.80665 * 1000);
  EXPECT_EQ(s.vehicle.bogie.primary.coils[1].free_length, 0.228);  // untouched
  EXPECT_EQ(s.vehicle.bogie.primary.coils[0].stiffness, 42.35 * 9.80665 * 1000);
}

TEST(ScenarioOverrides, CreateMappingsAndItems) {
  // `output` is absent in kMinimal; `vehicle.body` too.
  const Scenario s =
      Load(kMinimal, {parse_override("output.timeseries_rate=500 Hz"),
                      parse_override("vehicle.body.mass=4 t"),
                      parse_override("vehicle.body.inertia={ixx: 4000 kg*m^2, iyy: 50000 kg*m^2, "
                                     "izz: 50000 kg*m^2}"),
                      parse_override("vehicle.body.link.side_bearer_gap=2 mm"),
                      parse_override("vehicle.bogie.primary.coils[0].free_length=250 mm"),
                      parse_override("vehicle.bogie.primary.coils[1]={stiffness: 2 MN/m, "
                                     "free_length: 230 mm}")});
  EXPECT_EQ(s.output.timeseries_rate, 500.0);
  ASSERT_TRUE(s.vehicle.body.has_value());
  EXPECT_EQ(s.vehicle.body->mass, 4000.0);
  EXPECT_EQ(s.vehicle.body->inertia.iyy, 50000.0);
  EXPECT_EQ(s.vehicle.body->link.side_bearer_gap, 0.002);
  EXPECT_EQ(s.vehicle.body->bogie_centres, 8.0);
  ASSERT_EQ(s.vehicle.bogie.primary.coils.size(), 2u);
  EXPECT_EQ(s.vehicle.bogie.primary.coils[0].free_length, 0.25);
  EXPECT_EQ(s.vehicle.bogie.primary.coils[1].stiffness, 2e6);
  EXPECT_EQ(s.vehicle.bogie.primary.coils[1].free_length, 0.23);
  EXPECT_EQ(layout_vehicle(s).bogies.size(), 2u);
}

TEST(ScenarioOverrides, ReplaceAndRemoveWholeNodes) {
  const Scenario one_coil = test::load(
      "wagon-52kmh-straight.yaml", {parse_override("vehicle.bogie.primary.coils=[{stiffness: 1 MN/m}]")});
  ASSERT_EQ(one_coil.vehicle.bogie.primary.coils.size(), 1u);
  EXPECT_EQ(one_coil.vehicle.bogie.primary.coils[0].stiffness, 1e6);
  EXPECT_FALSE(one_coil.vehicle.bogie.primary.coils[0].free_length.has_value());

  // null (or an empty value) removes the optional body: the wagon's bogie
  // alone (without the instruments on the body and the expect: limits on
  // its four wheelsets, which would then be refused).
  for (const char* text : {"vehicle.body=null", "vehicle.body=", "vehicle.body=~"}) {
    const Scenario s = test::load("wagon-52kmh-straight.yaml", {parse_override(text), parse_override("instruments=[]"),
                                                                parse_override("expect=null")});
    EXPECT_FALSE(s.vehicle.body.has_value()) << text;
    EXPECT_EQ(layout_vehicle(s).bogies.size(), 1u) << text;
  }
}

TEST(ScenarioOverrides, ErrorsPointIntoTheOverride) {
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.speed=40")}),
            "--set:1:15: vehicle.speed: a bare number needs a unit (expected a velocity [m/s])");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.speed=  40 kg")}),
            "--set:1:17: vehicle.speed: unit 'kg' is a mass (expected a velocity [m/s])");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.speed=200 m/s")}),
            "--set:1:15: vehicle.speed: 200 m/s is out of range (expected 0 m/s <= speed <= 150 "
            "m/s)");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.bogie.frmae.mass=3 t")}),
            "--set:1:15: vehicle.bogie.frmae: unknown key (expected one of: kind, wheelbase, "
            "frame_model, frame, primary, detailed)");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.body.mass=5 t")}),
            "--set:1:9: vehicle.body.inertia: missing required key (expected a mapping with "
            "required keys ixx, iyy, izz)");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.speed=[1, 2")}),
            "--set:1:15: vehicle.speed: invalid YAML: end of sequence flow not found (expected "
            "valid YAML syntax)");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.bogie.frame.inertia={ixx: 1 kg*m^2, iyy: 1 "
                                            "kg*m^2, izz: 1 kg}")}),
            "--set:1:65: vehicle.bogie.frame.inertia.izz: unit 'kg' is a mass (expected a moment "
            "of inertia [kg*m^2])");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.bogie.primary.coils[2].stiffness=1 MN/m")}),
            "--set:1:28: vehicle.bogie.primary.coils: index 2 is out of range (expected 0 to 1; "
            "1 appends an item)");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle.bogie.primary.coils[0].free_length=1 m"),
                             parse_override("vehicle.bogie.primary.coils[1].stiffness=1 MN/m")}),
            "--set:1:28: vehicle.bogie.primary.coils[1].free_length: missing required key "
            "(expected a length [m]: every coil needs free_length when the nest has more than one "
            "coil)");
  EXPECT_EQ(Error(kMinimal, {parse_override("name.first=x")}),
            "--set:1:6: name: is a scalar, cannot hold key 'first' (expected a mapping)");
  EXPECT_EQ(Error(kMinimal, {parse_override("vehicle[0]=x")}),
            "--set:1:8: vehicle: is a mapping, cannot be indexed (expected a sequence)");
  // Overrides built without parse_override are checked when applied.
  EXPECT_EQ(Error(kMinimal, {{"vehicle.", "1"}}),
            "--set:1:9: vehicle.: empty key name (expected key names joined by '.', with [i] for "
            "sequence items)");
}

// ---------------------------------------------------------------------------
// Resolved YAML
// ---------------------------------------------------------------------------

// Every key set to a value that differs from its default.
const std::string kFull = R"(name: full
description: "Every key set: \"quoted\", back\\slash, tab\tand unicode \u00e9."
simulation: {duration: 2.5 s, time_step: 0.25 ms, gravity: 9.81 m/s^2, solver_iterations: 37, impact_law: bullet,
            narrow_phase: closed_form, track_pairs: station}
output: {timeseries_rate: 333 Hz}
track:
  length: 120 m
  gauge: 1524 mm
  friction: 0.35
  rail:
    profile: ../assets/profiles/60E1_upright.prr
    height: 171 mm
    foot_width: 149 mm
    head_width: 71 mm
    web_thickness: 16 mm
    pad_thickness: 9 mm
  slab: {width: 2.9 m, thickness: 0.31 m}
  sleepers: {spacing: 0.6 m, length: 2.5 m, width: 0.27 m, height: 0.21 m, first_position: 0.3 m,
             breakable: false, break_impulse: 2 kN*s, break_force: 600 kN, mass: 260 kg}
  fasteners: {enabled: false, distance_from_rail: 0.16 m, length: 0.11 m, width: 0.05 m, height: 0.07 m}
  side_barriers: {offset: 2.1 m, height: 0.6 m, thickness: 0.25 m}
contact: {youngs_modulus: 200 GPa, poisson_ratio: 0.29, damping: 0.1 s/m, rail_crown_radius: 0.3001 m, method: table}
vehicle:
  name: every key
  speed: 52 km/h
  start_position: 30 m
  body:
    mass: 5.5 t
    inertia: {ixx: 4100 kg*m^2, iyy: 58000 kg*m^2, izz: 61000 kg*m^2}
    cg_height: 1.3 m
    bogie_centres: 8.5 m
    length: 13 m
    width: 2.9 m
    height: 0.7 m
    link:
      pivot_height: 0.8 m
      side_bearer_spacing: 1.6 m
      side_bearer_stiffness: 4 kN/mm
      side_bearer_damping: 15 kN*s/m
      side_bearer_gap: 1 mm
      pivot_yaw_damping: 100 N*m*s/rad
  bogie:
    kind: three-piece
    wheelbase: 1.9 m
    frame_model: detailed
    frame:
      mass: 2 t
      inertia: {ixx: 1600 kg*m^2, iyy: 1200 kg*m^2, izz: 2600 kg*m^2}
      cg_height: 0.6 m
      length: 3.2 m
      width: 2.3 m
      height: 0.45 m
    primary:
      coils:
        - {stiffness: 42.35 kgf/mm, free_length: 270 mm, solid_height: 155 mm}
        - {stiffness: 76.36 kgf/mm, free_length: 228 mm, solid_height: 138 mm}
      solid_stiffness: 150 kN/mm
      vertical_damping: 12 kN*s/m
      longitudinal_stiffness: 6 kN/mm
      lateral_stiffness: 3 kN/mm
      longitudinal_damping: 2.5 kN*s/m
      lateral_damping: 2.6 kN*s/m
      lift_stop: 45 mm
      longitudinal_stop: 12 mm
      lateral_stop: 30 mm
    detailed:
      side_frame_mass: 400 kg
      side_frame_length: 2.3 m
      side_frame_height: 0.3 m
      vertical_stiffness: 2.5 MN/m
      lateral_stiffness: 1.2 MN/m
      longitudinal_stiffness: 15 MN/m
      vertical_damping: 18 kN*s/m
      lateral_damping: 9 kN*s/m
      longitudinal_damping: 8 kN*s/m
      tilt_stiffness: 40 kN*m/rad
      warp_stiffness: 0.8 MN*m/rad
      tilt_damping: 400 N*m*s/rad
      warp_damping: 4 kN*m*s/rad
      lateral_stop: 15 mm
      lift_stop: 30 mm
      stop_stiffness: 150 kN/mm
      tilt_stop: 3 deg
      warp_stop: 2.5 deg
      rotation_stop_stiffness: 4 MN*m/rad
  wheelset:
    mass: 1269.5 kg
    inertia: {ixx: 710 kg*m^2, iyy: 121 kg*m^2, izz: 711 kg*m^2}
    wheel_radius: 0.46 m
    back_to_back: 1.4 m
    axle_box_spacing: 2.05 m
    profile: ../assets/profiles/S1002.prw
  initial_lateral_offset: 3 mm
  initial_lateral_velocity: -0.1 m/s
  deceleration: 0.2 m/s^2
  deceleration_start: 0.25 s
materials:
  concrete: {stiffness: 400 kN/mm, damping: 300 kN*s/m, friction: 0.55, youngs_modulus: 36 GPa,
             poisson_ratio: 0.18, strength: 45 MPa, confinement: 2.5, density: 2400 kg/m^3,
             restitution: 0.7}
  slab_concrete: {stiffness: 450 kN/mm, damping: 350 kN*s/m, friction: 0.5, youngs_modulus: 31 GPa,
                  poisson_ratio: 0.21, strength: 25 MPa, confinement: 2, density: 2350 kg/m^3, restitution: 0.6}
  steel: {stiffness: 1500 kN/mm, damping: 400 kN*s/m, friction: 0.25, youngs_modulus: 205 GPa,
          poisson_ratio: 0.29, strength: 600 MPa, confinement: 2.8, density: 7800 kg/m^3, restitution: 0.5}
derailment_device:
  position: 40 m
  side: right
  height: 45 mm
  ramp_length: 0.9 m
  plateau_length: 1.4 m
  width: 90 mm
  guide_angle: 8 deg
  guide_length: 1.2 m
  guide_height: 0.12 m
  guide_offset: 0.1 m
  guide_friction: 0.2
  guide_stiffness: 150 kN/mm
  guide_damping: 500 kN*s/m
  guide_max_force: 250 kN
containment:
  - {type: 2, side: left, start: 45 m, end: 90 m, offset: 1.1 m, height: 0.3 m, width: 0.35 m,
     load_cell_length: 4 m, stiffness: 300 kN/mm, joint_stiffness: 80 kN/mm,
     anchorage: {stiffness: 30 kN/mm, damping: 20 kN*s/m, strength: 300 kN, residual: 60 kN, softening: 25 mm}}
instruments:
  - {name: probe, type: tracker, body: bogie_2, point: {x: 1 m, y: -0.5 m, z: 0.25 m}}
instrument_rate: 1 kHz
filters:
  - {name: lp50, butterworth: 50 Hz, order: 2, zero_phase: false}
  - {name: c60, cfc: 60, order: 2, zero_phase: false}
expect:
  max_lateral_deviation:
    - {point: body.front, min: 10 mm, max: 0.5 m}
  dcp_peak_force: {min: 1 kN, max: 2 MN}
  contained: true
)";

TEST(ScenarioResolved, FullScenarioSetsEveryKeyToANonDefault) {
  // Guards the round-trip test below: a field the writer forgot would come
  // back with its default, so every field here must differ from it.
  const Scenario s = Load(kFull);
  Scenario defaults;
  defaults.vehicle.body.emplace();
  defaults.vehicle.bogie.primary.coils.resize(2);
  defaults.derailment_device.emplace();
  defaults.containment.resize(1);
  defaults.instruments.resize(1);
  defaults.instrument_rate = 0;
  defaults.filters = {FilterSpec{}, FilterSpec{}};
  defaults.expect.emplace();
  defaults.expect->max_lateral_deviation.resize(1);
  defaults.expect->dcp_peak_force.emplace();
  const Numbers n = AllNumbers(s);
  const Numbers d = AllNumbers(defaults);
  ASSERT_EQ(n.size(), d.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!IsOneOf(n[i].first)) {
      EXPECT_FALSE(std::isnan(n[i].second)) << n[i].first << " is absent";
    }
    EXPECT_NE(n[i].second, d[i].second) << n[i].first;
  }
  const auto strings = AllStrings(s);
  const auto default_strings = AllStrings(defaults);
  for (std::size_t i = 0; i < strings.size(); ++i) {
    EXPECT_NE(strings[i].second, default_strings[i].second) << strings[i].first;
  }
  EXPECT_EQ(s.description, "Every key set: \"quoted\", back\\slash, tab\tand unicode \xc3\xa9.");
}

TEST(ScenarioResolved, RoundTripGivesTheSameScenario) {
  const std::string with_secondary =
      Edit(kWithBody, "  speed: 10 m/s\n",
           "    secondary:\n"
           "      air_springs: {vertical_stiffness: 0.5 MN/m, lateral_damping: 1 kN*s/m}\n"
           "      anti_roll_stiffness: 1 MN*m/rad\n"
           "      lateral_damper: {damping: 20 kN*s/m}\n"
           "      yaw_dampers: {damping: 200 kN*s/m, spacing: 2.5 m, series_stiffness: 5 MN/m,\n"
           "                    blow_off_force: 10 kN, blow_off_damping: 10 kN*s/m}\n"
           "  speed: 10 m/s\n");
  for (const std::string& text : {kFull, kMinimal, kWithBody, with_secondary}) {
    const Scenario first = Load(text);
    const std::string resolved = resolved_scenario_yaml(first);
    // Loaded from elsewhere: the profile paths are absolute now.
    const Scenario second = load_scenario_text(resolved, "resolved.yaml", "/");
    ExpectSameScenario(first, second);
    // Deterministic: writing the reloaded scenario gives the same text.
    EXPECT_EQ(resolved_scenario_yaml(second), resolved);
  }
  for (const char* file : {"wagon-52kmh-straight.yaml", "bogie-27kmh-straight.yaml"}) {
    const Scenario first = test::load(file);
    const Scenario second =
        load_scenario_text(resolved_scenario_yaml(first), "resolved.yaml", "/");
    ExpectSameScenario(first, second);
  }
}

TEST(ScenarioResolved, WritesEveryKeyInSiUnits) {
  const std::string y = resolved_scenario_yaml(Load(kFull));
  // The test's field list covers every line the writer writes: one line per
  // number, one per string, one per mapping/sequence header.
  const auto lines = [&] {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < y.size()) {
      const auto end = y.find('\n', start);
      out.push_back(y.substr(start, end - start));
      start = end + 1;
    }
    return out;
  }();
  std::size_t values = 0;
  for (const auto& l : lines) {
    if (l.empty() || l[0] == '#' || l.back() == ':' || l.ends_with(": []")) continue;
    ++values;
  }
  const Scenario s = Load(kFull);
  const Numbers numbers = AllNumbers(s);
  const auto given = std::count_if(numbers.begin(), numbers.end(),
                                   [](const auto& n) { return !std::isnan(n.second); });
  EXPECT_EQ(values, std::size_t(given) + AllStrings(s).size());
  // SI values, shortest round-trip form, fixed layout.
  EXPECT_NE(y.find("\nname: \"full\"\n"), std::string::npos);
  EXPECT_NE(y.find("\n  speed: 14.444444444444445 m/s\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n  gauge: 1.524 m\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n  youngs_modulus: 2e+11 Pa\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n  poisson_ratio: 0.29\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n  solver_iterations: 37\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n      pivot_yaw_damping: 100 N*m*s/rad\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\n        - stiffness: 415311.6275 N/m\n"
                   "          free_length: 0.27 m\n"
                   "          solid_height: 0.155 m\n"
                   "        - stiffness: 748835.794 N/m\n"
                   "          free_length: 0.228 m\n"
                   "          solid_height: 0.138 m\n"
                   "      solid_stiffness: 1.5e+08 N/m\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("\n    profile: \"" + Profile("S1002.prw") + "\"\n"), std::string::npos) << y;
  EXPECT_NE(y.find("\ndescription: \"Every key set: \\\"quoted\\\", back\\\\slash, tab\\x09and "
                   "unicode \xc3\xa9.\"\n"),
            std::string::npos)
      << y;
}

TEST(ScenarioResolved, WagonResolvedTextIsFixed) {
  const std::string y = resolved_scenario_yaml(test::load("wagon-52kmh-straight.yaml"));
  const std::string head =
      "# Resolved scenario: every key, defaults included, in SI units.\n"
      "# Written by derail; loading it gives the same Scenario.\n"
      "name: \"wagon-52kmh-straight\"\n"
      "description: \"Study wagon (welded bogies, simplified frame model) at 52 km/h on straight "
      "slab track.\"\n"
      "simulation:\n"
      "  duration: 5 s\n"
      "  time_step: 0.0005 s\n"
      "  gravity: 9.80665 m/s^2\n"
      "  solver_iterations: 20\n"
      "  impact_law: \"crushing\"\n"
      "  narrow_phase: \"gjk\"\n"
      "  track_pairs: \"broadphase\"\n"
      "output:\n"
      "  timeseries_rate: 1000 Hz\n"
      "track:\n"
      "  length: 100 m\n"
      "  alignment: []\n"
      "  gauge: 1.435 m\n"
      "  friction: 0.3\n"
      "  rail:\n"
      "    profile: \"" + Profile("60E1_1in40.prr") + "\"\n";
  EXPECT_EQ(y.substr(0, head.size()), head);
  EXPECT_NE(y.find("    profile: \"" + Profile("S1002.prw") +
                   "\"\n  initial_lateral_offset: 0 m\n  initial_lateral_velocity: 0 m/s\n  deceleration: 0 m/s^2\n  deceleration_start: 0 s\nmaterials:\n"),
            std::string::npos)
      << y;
}

}  // namespace
}  // namespace derail

namespace derail {
namespace {

TEST(ScenarioValidation, InitialKickIsBounded) {
  const std::string path = std::string(DERAIL_SOURCE_DIR) + "/scenarios/bogie-27kmh-straight.yaml";
  try {
    load_scenario(path, {{"vehicle.initial_lateral_offset", "60 mm"}});
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "--set");
    EXPECT_EQ(e.key_path(), "vehicle.initial_lateral_offset");
    EXPECT_NE(e.message().find("out of range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scenario(path, {{"vehicle.initial_lateral_velocity", "-6 m/s"}}), ScenarioError);
  EXPECT_NO_THROW(load_scenario(path, {{"vehicle.initial_lateral_velocity", "-4 m/s"}}));
}

}  // namespace
}  // namespace derail
