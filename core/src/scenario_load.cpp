// Scenario compiler: YAML text -> validated, immutable Scenario in SI units.
//
// Pipeline:
//   1. yaml-cpp parses the text; the result is copied into a small Tree that
//      keeps every node's file:line:col (1-based) and rejects duplicate keys.
//   2. Overrides ("key.path=value") edit the Tree; their nodes carry
//      "--set:1:col" locations.
//   3. A Reader walks the Tree along the schema, converting quantities to SI
//      and rejecting unknown keys, missing keys and wrong types.
//   4. validate() checks ranges and cross-field rules.
//
// The schema exists once: one serialize(archive, struct) per struct below,
// shared by the KeyCollector (which keys exist / are required), the Reader and
// the Writer (resolved_scenario_yaml).
#include "derail/scenario_load.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <utility>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "alignment/alignment.hpp"
#include "derail/filter.hpp"
#include "derail/units.hpp"
#include "derail/vehicle_layout.hpp"
#include "derail/vehicle_outline.hpp"
#include "derail/wheel_rail.hpp"

namespace derail {

namespace {

std::string format_error(const std::string& file, int line, int column,
                         const std::string& key_path, const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!key_path.empty()) out += key_path + ": ";
  out += message;
  return out;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, int column, std::string key_path,
                             std::string message)
    : std::runtime_error(format_error(file, line, column, key_path, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_path_(std::move(key_path)),
      message_(std::move(message)) {}

namespace {

namespace fs = std::filesystem;

constexpr const char* kOverrideFile = "--set";

// ---------------------------------------------------------------------------
// Locations and the located tree
// ---------------------------------------------------------------------------

// A 1-based position in a scenario file or in an override's text.
struct Loc {
  std::string file;
  int line = 0;
  int column = 0;
};

[[noreturn]] void fail(const Loc& at, const std::string& path, const std::string& message) {
  throw ScenarioError(at.file, at.line, at.column, path, message);
}

struct Entry;

// A YAML node with its location. Mappings keep their entries in file order.
struct Tree {
  enum class Kind { null, scalar, sequence, mapping };
  Kind kind = Kind::null;
  std::string text;            // scalar only
  Loc loc;
  std::vector<Entry> entries;  // mapping only
  std::vector<Tree> items;     // sequence only
};

struct Entry {
  std::string key;
  Loc key_loc;
  Tree value;
};

const Entry* find_entry(const Tree& map, std::string_view key) {
  for (const auto& e : map.entries) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

Entry* find_entry(Tree& map, std::string_view key) {
  for (auto& e : map.entries) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

const char* kind_name(Tree::Kind k) {
  switch (k) {
    case Tree::Kind::null: return "null";
    case Tree::Kind::scalar: return "a scalar";
    case Tree::Kind::sequence: return "a sequence";
    case Tree::Kind::mapping: return "a mapping";
  }
  return "?";
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string item_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// Where yaml-cpp's 0-based marks land: a file, or an override's value text
// that starts `column_offset` characters into "key.path=value".
struct Source {
  std::string file;
  int column_offset = 0;
};

Loc to_loc(const YAML::Mark& m, const Source& src, const Loc& fallback) {
  if (m.line < 0 || m.column < 0) return fallback;
  return Loc{src.file, m.line + 1, m.column + 1 + (m.line == 0 ? src.column_offset : 0)};
}

// A scenario is a few hundred nodes. Aliases are copied at each use, so
// nested aliases ("billion laughs") would expand without bound: the copy
// stops at this many nodes.
constexpr std::size_t kMaxYamlNodes = 100'000;

// The collections being copied, innermost first: an alias used inside the
// node it names (`a: &x [*x]`) makes yaml-cpp's graph a cycle, which the
// copy would follow until the stack overflows.
struct OpenNode {
  const YAML::Node& node;
  const OpenNode* outer;
};

// Copies a yaml-cpp node into a Tree; rejects duplicate and non-scalar keys,
// aliases inside their own anchor, and more than `nodes_left` nodes in all.
Tree convert(const YAML::Node& node, const Source& src, const std::string& path,
             const Loc& fallback, std::size_t& nodes_left, const OpenNode* outer = nullptr) {
  Tree t;
  t.loc = to_loc(node.Mark(), src, fallback);
  if (nodes_left == 0) {
    fail(t.loc, path,
         "the YAML expands to more than " + std::to_string(kMaxYamlNodes) +
             " nodes (expected a scenario of ordinary size; aliases are copied at each use)");
  }
  --nodes_left;
  if (node.IsSequence() || node.IsMap()) {
    for (const OpenNode* o = outer; o != nullptr; o = o->outer) {
      if (o->node.is(node)) {
        fail(fallback, path,
             "an alias is used inside the node it names, which would contain itself "
             "(expected an alias after the end of its anchored node)");
      }
    }
  }
  const OpenNode open{node, outer};
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      t.kind = Tree::Kind::null;
      break;
    case YAML::NodeType::Scalar:
      t.kind = Tree::Kind::scalar;
      t.text = node.Scalar();
      break;
    case YAML::NodeType::Sequence: {
      t.kind = Tree::Kind::sequence;
      std::size_t i = 0;
      for (const auto& item : node) {
        t.items.push_back(convert(item, src, item_path(path, i), t.loc, nodes_left, &open));
        ++i;
      }
      break;
    }
    case YAML::NodeType::Map: {
      t.kind = Tree::Kind::mapping;
      for (const auto& kv : node) {
        const Loc key_loc = to_loc(kv.first.Mark(), src, t.loc);
        if (!kv.first.IsScalar()) {
          fail(key_loc, path,
               std::string("a key is ") +
                   (kv.first.IsMap() ? "a mapping" : kv.first.IsSequence() ? "a sequence" : "null") +
                   " (expected a key name)");
        }
        const std::string key = kv.first.Scalar();
        const std::string p = child_path(path, key);
        if (const Entry* first = find_entry(t, key)) {
          fail(key_loc, p,
               "duplicate key, already given at line " + std::to_string(first->key_loc.line) +
                   ", column " + std::to_string(first->key_loc.column) +
                   " (expected each key at most once)");
        }
        Entry e{key, key_loc, convert(kv.second, src, p, key_loc, nodes_left, &open)};
        // An empty value has no position of its own: point at its key.
        if (e.value.kind == Tree::Kind::null) e.value.loc = key_loc;
        t.entries.push_back(std::move(e));
      }
      break;
    }
  }
  return t;
}

// Records where the current document's first node starts.
class FirstNodeMark : public YAML::EventHandler {
 public:
  std::optional<YAML::Mark> mark;

  void OnDocumentStart(const YAML::Mark&) override { mark.reset(); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (!mark) mark = m;
  }
};

// Parses YAML text into a Tree (a single document; empty text -> null).
// The documents are first walked one at a time, not with YAML::LoadAll:
// yaml-cpp 0.7's LoadAll never returns on a stray ',' outside a flow
// collection (jbeder/yaml-cpp#1040), because the parser reports an empty
// document at the token it cannot consume, again and again, allocating each
// time. A document that starts where the previous one did is that token.
Tree parse_yaml(const std::string& text, const Source& src, const std::string& path,
                const Loc& start) {
  YAML::Node doc;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    FirstNodeMark first;
    std::vector<YAML::Mark> starts;  // of the documents, at most three
    while (starts.size() < 3 && parser.HandleNextDocument(first)) {
      const YAML::Mark m = first.mark.value_or(YAML::Mark::null_mark());
      if (!starts.empty() && m.pos == starts.back().pos) {
        std::string what = "invalid YAML: unexpected '";
        if (m.pos >= 0 && static_cast<std::size_t>(m.pos) < text.size()) what += text[static_cast<std::size_t>(m.pos)];
        what += "' (expected valid YAML syntax)";
        fail(to_loc(m, src, start), path, what);
      }
      starts.push_back(m);
    }
    if (starts.size() > 1) {
      fail(to_loc(starts[1], src, start), path,
           "a second YAML document (expected a single document)");
    }
    if (starts.empty()) {
      Tree t;
      t.loc = start;
      return t;
    }
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(to_loc(e.mark, src, start), path, "invalid YAML: " + e.msg + " (expected valid YAML syntax)");
  }
  std::size_t nodes_left = kMaxYamlNodes;
  return convert(doc, src, path, start, nodes_left);
}

// ---------------------------------------------------------------------------
// Number formatting (shortest round-trip, locale independent)
// ---------------------------------------------------------------------------

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general);
  return std::string(buf, r.ptr);
}

std::string format_quantity(double v, const Dimension& d) {
  const std::string unit = si_unit(d);
  return unit.empty() ? format_number(v) : format_number(v) + " " + unit;
}

// A bound derived by arithmetic, for messages: 12 significant digits, so that
// 1.36 + 0.02 reads 1.38 and not 1.3800000000000001.
std::string format_bound(double v, const Dimension& d) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12);
  const std::string unit = si_unit(d);
  const std::string number(buf, r.ptr);
  return unit.empty() ? number : number + " " + unit;
}

// ---------------------------------------------------------------------------
// The schema: one field list per struct
// ---------------------------------------------------------------------------

enum class Need { optional, required };
constexpr Need kRequired = Need::required;

class Writer;  // the archive that writes resolved_scenario_yaml

template <class A>
void serialize(A& a, Inertia& x) {
  a.quantity("ixx", x.ixx, dim::inertia, kRequired);
  a.quantity("iyy", x.iyy, dim::inertia, kRequired);
  a.quantity("izz", x.izz, dim::inertia, kRequired);
}

template <class A>
void serialize(A& a, SimulationSpec& x) {
  a.quantity("duration", x.duration, dim::time, kRequired);
  a.quantity("time_step", x.time_step, dim::time);
  a.quantity("gravity", x.gravity, dim::acceleration);
  a.integer("solver_iterations", x.solver_iterations);
  a.string("impact_law", x.impact_law);
  a.string("narrow_phase", x.narrow_phase);
  a.string("track_pairs", x.track_pairs);
}

template <class A>
void serialize(A& a, OutputSpec& x) {
  a.quantity("timeseries_rate", x.timeseries_rate, dim::frequency);
}

template <class A>
void serialize(A& a, RailSpec& x) {
  a.file_path("profile", x.profile.path, kRequired);
  a.quantity("height", x.height, dim::length);
  a.quantity("foot_width", x.foot_width, dim::length);
  a.quantity("head_width", x.head_width, dim::length);
  a.quantity("web_thickness", x.web_thickness, dim::length);
  a.quantity("pad_thickness", x.pad_thickness, dim::length);
}

template <class A>
void serialize(A& a, SlabSpec& x) {
  a.quantity("width", x.width, dim::length);
  a.quantity("thickness", x.thickness, dim::length);
}

template <class A>
void serialize(A& a, SleeperSpec& x) {
  a.quantity("spacing", x.spacing, dim::length);
  a.quantity("length", x.length, dim::length);
  a.quantity("width", x.width, dim::length);
  a.quantity("height", x.height, dim::length);
  a.quantity("first_position", x.first_position, dim::length);
  a.boolean("breakable", x.breakable);
  a.quantity("break_impulse", x.break_impulse, dim::impulse);
  a.quantity("break_force", x.break_force, dim::force);
  a.quantity("mass", x.mass, dim::mass);
}

template <class A>
void serialize(A& a, FastenerSpec& x) {
  a.boolean("enabled", x.enabled);
  a.quantity("distance_from_rail", x.distance_from_rail, dim::length);
  a.quantity("length", x.length, dim::length);
  a.quantity("width", x.width, dim::length);
  a.quantity("height", x.height, dim::length);
}

template <class A>
void serialize(A& a, SideBarrierSpec& x) {
  a.quantity("offset", x.offset, dim::length);
  a.quantity("height", x.height, dim::length);
  a.quantity("thickness", x.thickness, dim::length);
}

template <class A>
void serialize(A& a, AlignmentSegmentSpec& x) {
  a.string("type", x.type, kRequired);
  a.quantity("length", x.length, dim::length, kRequired);
  a.quantity("radius", x.radius, dim::length);
  a.string("direction", x.direction);
  a.quantity("cant", x.cant, dim::length);
}

template <class A>
void serialize(A& a, TrackSpec& x) {
  a.quantity("length", x.length, dim::length);
  a.sequence("alignment", x.alignment, Need::optional);
  a.quantity("gauge", x.gauge, dim::length);
  a.quantity("friction", x.friction, dim::none);
  a.mapping("rail", x.rail);
  a.mapping("slab", x.slab);
  a.mapping("sleepers", x.sleepers);
  a.mapping("fasteners", x.fasteners);
  a.mapping("side_barriers", x.side_barriers);
}

template <class A>
void serialize(A& a, ContactSpec& x) {
  a.quantity("youngs_modulus", x.youngs_modulus, dim::pressure);
  a.quantity("poisson_ratio", x.poisson_ratio, dim::none);
  a.quantity("damping", x.damping, dim::hc_damping);
  a.quantity("rail_crown_radius", x.rail_crown_radius, dim::length);
  a.string("method", x.method);
}

template <class A>
void serialize(A& a, WheelsetSpec& x) {
  a.quantity("mass", x.mass, dim::mass, kRequired);
  a.mapping("inertia", x.inertia);
  a.quantity("wheel_radius", x.wheel_radius, dim::length);
  a.quantity("back_to_back", x.back_to_back, dim::length);
  a.quantity("axle_box_spacing", x.axle_box_spacing, dim::length);
  a.file_path("profile", x.profile.path, kRequired);
}

template <class A>
void serialize(A& a, CoilSpec& x) {
  a.quantity("stiffness", x.stiffness, dim::stiffness, kRequired);
  a.optional_quantity("free_length", x.free_length, dim::length);
  a.optional_quantity("solid_height", x.solid_height, dim::length);
}

template <class A>
void serialize(A& a, PrimarySuspensionSpec& x) {
  a.sequence("coils", x.coils, kRequired);
  a.quantity("solid_stiffness", x.solid_stiffness, dim::stiffness);
  a.quantity("vertical_damping", x.vertical_damping, dim::damping);
  a.quantity("longitudinal_stiffness", x.longitudinal_stiffness, dim::stiffness);
  a.quantity("lateral_stiffness", x.lateral_stiffness, dim::stiffness);
  a.quantity("longitudinal_damping", x.longitudinal_damping, dim::damping);
  a.quantity("lateral_damping", x.lateral_damping, dim::damping);
  a.quantity("lift_stop", x.lift_stop, dim::length);
  a.quantity("longitudinal_stop", x.longitudinal_stop, dim::length);
  a.quantity("lateral_stop", x.lateral_stop, dim::length);
}

template <class A>
void serialize(A& a, FrameSpec& x) {
  a.quantity("mass", x.mass, dim::mass, kRequired);
  a.mapping("inertia", x.inertia);
  a.quantity("cg_height", x.cg_height, dim::length);
  a.quantity("length", x.length, dim::length);
  a.quantity("width", x.width, dim::length);
  a.quantity("height", x.height, dim::length);
}

template <class A>
void serialize(A& a, DetailedFrameSpec& x) {
  a.quantity("side_frame_mass", x.side_frame_mass, dim::mass);
  a.quantity("side_frame_length", x.side_frame_length, dim::length);
  a.quantity("side_frame_height", x.side_frame_height, dim::length);
  a.quantity("vertical_stiffness", x.vertical_stiffness, dim::stiffness);
  a.quantity("lateral_stiffness", x.lateral_stiffness, dim::stiffness);
  a.quantity("longitudinal_stiffness", x.longitudinal_stiffness, dim::stiffness);
  a.quantity("vertical_damping", x.vertical_damping, dim::damping);
  a.quantity("lateral_damping", x.lateral_damping, dim::damping);
  a.quantity("longitudinal_damping", x.longitudinal_damping, dim::damping);
  a.quantity("tilt_stiffness", x.tilt_stiffness, dim::rotational_stiffness);
  a.quantity("warp_stiffness", x.warp_stiffness, dim::rotational_stiffness);
  a.quantity("tilt_damping", x.tilt_damping, dim::rotational_damping);
  a.quantity("warp_damping", x.warp_damping, dim::rotational_damping);
  a.quantity("lateral_stop", x.lateral_stop, dim::length);
  a.quantity("lift_stop", x.lift_stop, dim::length);
  a.quantity("stop_stiffness", x.stop_stiffness, dim::stiffness);
  a.quantity("tilt_stop", x.tilt_stop, dim::angle);
  a.quantity("warp_stop", x.warp_stop, dim::angle);
  a.quantity("rotation_stop_stiffness", x.rotation_stop_stiffness, dim::rotational_stiffness);
}

template <class A>
void serialize(A& a, BogieSpec& x) {
  a.string("kind", x.kind);
  a.quantity("wheelbase", x.wheelbase, dim::length, kRequired);
  a.string("frame_model", x.frame_model);
  a.mapping("frame", x.frame);
  a.mapping("primary", x.primary);
  a.mapping("detailed", x.detailed);
}

template <class A>
void serialize(A& a, BodyBogieLinkSpec& x) {
  a.quantity("pivot_height", x.pivot_height, dim::length);
  a.quantity("side_bearer_spacing", x.side_bearer_spacing, dim::length);
  a.quantity("side_bearer_stiffness", x.side_bearer_stiffness, dim::stiffness);
  a.quantity("side_bearer_damping", x.side_bearer_damping, dim::damping);
  a.quantity("side_bearer_gap", x.side_bearer_gap, dim::length);
  a.quantity("pivot_yaw_damping", x.pivot_yaw_damping, dim::rotational_damping);
}

template <class A>
void serialize(A& a, AirSpringSpec& x) {
  a.quantity("spacing", x.spacing, dim::length);
  a.quantity("height", x.height, dim::length);
  a.quantity("vertical_stiffness", x.vertical_stiffness, dim::stiffness);
  a.quantity("lateral_stiffness", x.lateral_stiffness, dim::stiffness);
  a.quantity("longitudinal_stiffness", x.longitudinal_stiffness, dim::stiffness);
  a.quantity("vertical_damping", x.vertical_damping, dim::damping);
  a.quantity("lateral_damping", x.lateral_damping, dim::damping);
  a.quantity("longitudinal_damping", x.longitudinal_damping, dim::damping);
  a.quantity("vertical_travel", x.vertical_travel, dim::length);
  a.quantity("lateral_clearance", x.lateral_clearance, dim::length);
  a.quantity("stop_stiffness", x.stop_stiffness, dim::stiffness);
}

template <class A>
void serialize(A& a, DamperSpec& x) {
  a.quantity("damping", x.damping, dim::damping, kRequired);
  a.quantity("series_stiffness", x.series_stiffness, dim::stiffness);
  a.quantity("blow_off_force", x.blow_off_force, dim::force);
  a.quantity("blow_off_damping", x.blow_off_damping, dim::damping);
  a.quantity("spacing", x.spacing, dim::length);
  a.quantity("height", x.height, dim::length);
}

template <class A>
void serialize(A& a, SecondarySuspensionSpec& x) {
  a.mapping("air_springs", x.air_springs);
  a.quantity("traction_stiffness", x.traction_stiffness, dim::stiffness);
  a.quantity("anti_roll_stiffness", x.anti_roll_stiffness, dim::rotational_stiffness);
  a.optional_mapping("lateral_damper", x.lateral_damper);
  a.optional_mapping("yaw_dampers", x.yaw_dampers);
}

template <class A>
void serialize(A& a, BodySpec& x) {
  a.quantity("mass", x.mass, dim::mass, kRequired);
  a.mapping("inertia", x.inertia);
  a.quantity("cg_height", x.cg_height, dim::length);
  a.quantity("bogie_centres", x.bogie_centres, dim::length);
  a.quantity("length", x.length, dim::length);
  a.quantity("width", x.width, dim::length);
  a.quantity("height", x.height, dim::length);
  // A body on a secondary suspension has no pivot link: it is not written.
  if (!(std::is_same_v<A, Writer> && x.secondary)) a.mapping("link", x.link);
  a.optional_mapping("secondary", x.secondary);
}

template <class A>
void serialize(A& a, VehicleSpec& x) {
  a.string("name", x.name);
  a.quantity("speed", x.speed, dim::velocity, kRequired);
  a.quantity("start_position", x.start_position, dim::length);
  a.optional_mapping("body", x.body);
  a.mapping("bogie", x.bogie);
  a.mapping("wheelset", x.wheelset);
  a.quantity("initial_lateral_offset", x.initial_lateral_offset, dim::length);
  a.quantity("initial_lateral_velocity", x.initial_lateral_velocity, dim::velocity);
  a.quantity("deceleration", x.deceleration, dim::acceleration);
  a.quantity("deceleration_start", x.deceleration_start, dim::time);
}

template <class A>
void serialize(A& a, BufferSpec& x) {
  a.quantity("spacing", x.spacing, dim::length);
  a.quantity("stiffness", x.stiffness, dim::stiffness);
  a.quantity("damping", x.damping, dim::damping);
}

template <class A>
void serialize(A& a, CouplerSpec& x) {
  a.quantity("gap", x.gap, dim::length);
  a.quantity("height", x.height, dim::length);
  a.quantity("slack", x.slack, dim::length);
  a.quantity("stiffness", x.stiffness, dim::stiffness);
  a.quantity("damping", x.damping, dim::damping);
  a.quantity("max_angle", x.max_angle, dim::angle);
  a.quantity("swing_stop_stiffness", x.swing_stop_stiffness, dim::stiffness);
  a.optional_mapping("buffers", x.buffers);
}

template <class A>
void serialize(A& a, CarSpec& x) {
  a.string("name", x.name);
  a.integer("count", x.count);
  a.optional_mapping("body", x.body);
  a.optional_mapping("bogie", x.bogie);
  a.boolean("articulated", x.articulated);
}

template <class A>
void serialize(A& a, TrainSpec& x) {
  a.sequence("cars", x.cars, kRequired);
  a.mapping("coupler", x.coupler);
}

template <class A>
void serialize(A& a, MaterialSpec& x) {
  a.quantity("stiffness", x.stiffness, dim::stiffness);
  a.quantity("damping", x.damping, dim::damping);
  a.quantity("friction", x.friction, dim::none);
  a.quantity("youngs_modulus", x.youngs_modulus, dim::pressure);
  a.quantity("poisson_ratio", x.poisson_ratio, dim::none);
  a.quantity("strength", x.strength, dim::pressure);
  a.quantity("confinement", x.confinement, dim::none);
  a.quantity("density", x.density, dim::density);
  a.quantity("restitution", x.restitution, dim::none);
}

template <class A>
void serialize(A& a, MaterialsSpec& x) {
  a.mapping("concrete", x.concrete);
  a.mapping("slab_concrete", x.slab_concrete);
  a.mapping("steel", x.steel);
}

template <class A>
void serialize(A& a, DerailmentDeviceSpec& x) {
  a.quantity("position", x.position, dim::length, kRequired);
  a.string("side", x.side);
  a.quantity("height", x.height, dim::length);
  a.quantity("ramp_length", x.ramp_length, dim::length);
  a.quantity("plateau_length", x.plateau_length, dim::length);
  a.quantity("width", x.width, dim::length);
  a.quantity("guide_angle", x.guide_angle, dim::angle);
  a.quantity("guide_length", x.guide_length, dim::length);
  a.quantity("guide_height", x.guide_height, dim::length);
  a.quantity("guide_offset", x.guide_offset, dim::length);
  a.quantity("guide_friction", x.guide_friction, dim::none);
  a.quantity("guide_stiffness", x.guide_stiffness, dim::stiffness);
  a.quantity("guide_damping", x.guide_damping, dim::damping);
  a.optional_quantity("guide_max_force", x.guide_max_force, dim::force);
}

template <class A>
void serialize(A& a, FlareSpec& x) {
  a.quantity("length", x.length, dim::length);
  a.quantity("offset", x.offset, dim::length);
}

template <class A>
void serialize(A& a, AnchorageSpec& x) {
  a.quantity("stiffness", x.stiffness, dim::stiffness);
  a.quantity("damping", x.damping, dim::damping);
  a.quantity("strength", x.strength, dim::force);
  a.quantity("residual", x.residual, dim::force);
  a.quantity("softening", x.softening, dim::length);
}

template <class A>
void serialize(A& a, ContainmentSpec& x) {
  a.integer("type", x.type, kRequired);
  a.string("side", x.side);
  a.quantity("start", x.start, dim::length, kRequired);
  a.quantity("end", x.end, dim::length, kRequired);
  a.quantity("offset", x.offset, dim::length);
  a.quantity("height", x.height, dim::length);
  a.quantity("width", x.width, dim::length);
  a.quantity("load_cell_length", x.load_cell_length, dim::length);
  a.optional_quantity("stiffness", x.stiffness, dim::stiffness);
  a.mapping("anchorage", x.anchorage);
  a.optional_quantity("joint_stiffness", x.joint_stiffness, dim::stiffness);
  a.optional_mapping("entry_flare", x.entry_flare);
  a.optional_mapping("exit_flare", x.exit_flare);
}

template <class A>
void serialize(A& a, PointSpec& x) {
  a.quantity("x", x.x, dim::length, kRequired);
  a.quantity("y", x.y, dim::length, kRequired);
  a.quantity("z", x.z, dim::length, kRequired);
}

template <class A>
void serialize(A& a, CameraSpec& x) {
  a.string("name", x.name, kRequired);
  a.string("follow", x.follow);
  a.string("coordinates", x.coordinates);
  a.mapping("position", x.position);
  a.mapping("look_at", x.look_at);
  a.quantity("field_of_view", x.field_of_view, dim::angle);
  a.integer("width", x.width);
  a.integer("height", x.height);
  a.quantity("frame_rate", x.frame_rate, dim::frequency);
  a.quantity("start", x.start, dim::time);
  a.optional_quantity("end", x.end, dim::time);
}

template <class A>
void serialize(A& a, BodyPointSpec& x) {
  a.quantity("x", x.x, dim::length);
  a.quantity("y", x.y, dim::length);
  a.quantity("z", x.z, dim::length);
}

template <class A>
void serialize(A& a, InstrumentSpec& x) {
  a.string("name", x.name, kRequired);
  a.string("type", x.type, kRequired);
  a.string("body", x.body, kRequired);
  a.mapping("point", x.point);
}

template <class A>
void serialize(A& a, FilterSpec& x) {
  a.string("name", x.name);
  a.optional_quantity("butterworth", x.butterworth, dim::frequency);
  a.optional_quantity("cfc", x.cfc, dim::none);
  a.integer("order", x.order);
  a.boolean("zero_phase", x.zero_phase);
}

template <class A>
void serialize(A& a, Bounds& x) {
  // The dimension is the caller's: dcp_peak_force is the only Bounds (a force).
  a.optional_quantity("min", x.min, dim::force);
  a.optional_quantity("max", x.max, dim::force);
}

template <class A>
void serialize(A& a, LateralDeviationLimit& x) {
  a.string("point", x.point, kRequired);
  a.optional_quantity("min", x.min, dim::length);
  a.optional_quantity("max", x.max, dim::length);
}

template <class A>
void serialize(A& a, AccelerationLimit& x) {
  a.string("sensor", x.sensor, kRequired);
  a.string("filter", x.filter, kRequired);
  a.string("axis", x.axis, kRequired);
  a.optional_quantity("min", x.min, dim::acceleration);
  a.optional_quantity("max", x.max, dim::acceleration);
}

template <class A>
void serialize(A& a, ExpectSpec& x) {
  a.sequence("max_lateral_deviation", x.max_lateral_deviation, Need::optional);
  a.sequence("peak_acceleration", x.peak_acceleration, Need::optional);
  a.optional_mapping("dcp_peak_force", x.dcp_peak_force);
  a.optional_boolean("contained", x.contained);
}

template <class A>
void serialize(A& a, Scenario& x) {
  a.string("name", x.name, kRequired);
  a.string("description", x.description);
  a.mapping("simulation", x.simulation);
  a.mapping("output", x.output);
  a.mapping("track", x.track);
  a.mapping("contact", x.contact);
  a.mapping("vehicle", x.vehicle);
  a.optional_mapping("train", x.train);
  a.mapping("materials", x.materials);
  a.optional_mapping("derailment_device", x.derailment_device);
  a.sequence("containment", x.containment, Need::optional);
  a.sequence("cameras", x.cameras, Need::optional);
  a.sequence("instruments", x.instruments, Need::optional);
  a.optional_quantity("instrument_rate", x.instrument_rate, dim::frequency);
  a.sequence("filters", x.filters, Need::optional);
  a.optional_mapping("expect", x.expect);
}

// ---------------------------------------------------------------------------
// KeyCollector: the keys of a struct and whether each is required
// ---------------------------------------------------------------------------

struct KeyInfo {
  std::string name;
  bool required = false;
};

template <class T>
std::vector<KeyInfo> schema_keys();

template <class T>
bool has_required_key() {
  const auto keys = schema_keys<T>();
  return std::any_of(keys.begin(), keys.end(), [](const KeyInfo& k) { return k.required; });
}

class KeyCollector {
 public:
  std::vector<KeyInfo> keys;

  void quantity(const char* key, double&, const Dimension&, Need need = Need::optional) {
    add(key, need);
  }
  void optional_quantity(const char* key, std::optional<double>&, const Dimension&) {
    add(key, Need::optional);
  }
  void integer(const char* key, int&, Need need = Need::optional) { add(key, need); }
  void boolean(const char* key, bool&) { add(key, Need::optional); }
  void optional_boolean(const char* key, std::optional<bool>&) { add(key, Need::optional); }
  void string(const char* key, std::string&, Need need = Need::optional) { add(key, need); }
  void file_path(const char* key, std::string&, Need need) { add(key, need); }
  template <class T>
  void mapping(const char* key, T&) {
    keys.push_back({key, has_required_key<T>()});
  }
  template <class T>
  void optional_mapping(const char* key, std::optional<T>&) {
    add(key, Need::optional);
  }
  template <class T>
  void sequence(const char* key, std::vector<T>&, Need need) {
    add(key, need);
  }

 private:
  void add(const char* key, Need need) { keys.push_back({key, need == Need::required}); }
};

template <class T>
std::vector<KeyInfo> schema_keys() {
  T dummy{};
  KeyCollector c;
  serialize(c, dummy);
  return c.keys;
}

template <class T>
std::string join_keys(bool required_only) {
  std::string out;
  for (const auto& k : schema_keys<T>()) {
    if (required_only && !k.required) continue;
    if (!out.empty()) out += ", ";
    out += k.name;
  }
  return out;
}

template <class T>
std::string mapping_expectation() {
  const std::string required = join_keys<T>(true);
  if (required.empty()) return "a mapping";
  return "a mapping with required keys " + required;
}

// ---------------------------------------------------------------------------
// Reader: Tree -> struct, strict
// ---------------------------------------------------------------------------

// Shared state of one load: where relative paths start, and the location of
// every node read (for validation errors).
struct ReadContext {
  fs::path base_dir;
  std::map<std::string, Loc> locations;  // key path -> location of its value
};

class Reader {
 public:
  Reader(const Tree& map, std::string path, ReadContext& ctx)
      : map_(map), path_(std::move(path)), ctx_(ctx) {}

  void quantity(const char* key, double& value, const Dimension& d, Need need = Need::optional) {
    const std::string expectation = dimension_expectation(d);
    const Tree* t = scalar(key, need, expectation);
    if (t == nullptr) return;
    value = parse(*t, key, d);
  }

  void optional_quantity(const char* key, std::optional<double>& value, const Dimension& d) {
    const Tree* t = scalar(key, Need::optional, dimension_expectation(d));
    if (t == nullptr) return;
    value = parse(*t, key, d);
  }

  void boolean(const char* key, bool& value) {
    const Tree* t = scalar(key, Need::optional, "true or false");
    if (t == nullptr) return;
    if (t->text == "true") value = true;
    else if (t->text == "false") value = false;
    else fail(t->loc, child_path(path_, key), "'" + t->text + "' is not a boolean (expected true or false)");
  }
  void optional_boolean(const char* key, std::optional<bool>& value) {
    const Entry* e = find_entry(map_, key);
    if (e == nullptr || e->value.kind == Tree::Kind::null) return;  // absent: no limit
    bool b = false;
    boolean(key, b);
    value = b;
  }

  void integer(const char* key, int& value, Need need = Need::optional) {
    const Tree* t = scalar(key, need, "an integer");
    if (t == nullptr) return;
    std::string_view s = t->text;
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    int v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
      fail(t->loc, child_path(path_, key),
           "'" + t->text + "' is not an integer (expected an integer, e.g. 20)");
    }
    value = v;
  }

  void string(const char* key, std::string& value, Need need = Need::optional) {
    const Tree* t = scalar(key, need, "a string");
    if (t == nullptr) return;
    value = t->text;
  }

  // A file name relative to the scenario's directory; stored absolute.
  void file_path(const char* key, std::string& value, Need need) {
    const Tree* t = scalar(key, need, "a file path");
    if (t == nullptr) return;
    const std::string p = child_path(path_, key);
    if (t->text.empty()) fail(t->loc, p, "is empty (expected a file path)");
    fs::path file(t->text);
    if (file.is_relative()) file = ctx_.base_dir / file;
    file = file.lexically_normal();
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (ec || !fs::exists(status)) {
      fail(t->loc, p,
           "file '" + file.string() +
               "' does not exist (expected a path relative to the scenario's directory " +
               ctx_.base_dir.string() + ")");
    }
    if (!fs::is_regular_file(status)) {
      fail(t->loc, p, "'" + file.string() + "' is not a regular file (expected a profile file)");
    }
    value = file.string();
  }

  template <class T>
  void mapping(const char* key, T& value) {
    const std::string p = child_path(path_, key);
    const Entry* e = find_entry(map_, key);
    if (e == nullptr || e->value.kind == Tree::Kind::null) {
      // Absent or empty: defaults, unless the mapping holds a required key.
      if (has_required_key<T>()) {
        fail(e ? e->value.loc : map_.loc, p,
             std::string(e ? "has no value" : "missing required key") + " (expected " +
                 mapping_expectation<T>() + ")");
      }
      return;
    }
    read_mapping(e->value, p, value);
  }

  template <class T>
  void optional_mapping(const char* key, std::optional<T>& value) {
    const Entry* e = find_entry(map_, key);
    if (e == nullptr || e->value.kind == Tree::Kind::null) {
      value.reset();  // absent or null: no such part
      return;
    }
    value.emplace();
    read_mapping(e->value, child_path(path_, key), *value);
  }

  template <class T>
  void sequence(const char* key, std::vector<T>& value, Need need) {
    const std::string p = child_path(path_, key);
    const Entry* e = find_entry(map_, key);
    const std::string expectation = "a sequence of mappings";
    if (e == nullptr) {
      if (need == Need::required) {
        fail(map_.loc, p, "missing required key (expected " + expectation + ")");
      }
      return;
    }
    const Tree& t = e->value;
    ctx_.locations[p] = t.loc;
    if (t.kind == Tree::Kind::null) fail(t.loc, p, "has no value (expected " + expectation + ")");
    if (t.kind != Tree::Kind::sequence) {
      fail(t.loc, p, std::string("is ") + kind_name(t.kind) + " (expected " + expectation + ")");
    }
    // An optional sequence may be empty ("cameras: []": none).
    if (t.items.empty() && need == Need::required)
      fail(t.loc, p, "is empty (expected at least one item)");
    value.clear();
    for (std::size_t i = 0; i < t.items.size(); ++i) {
      T item{};
      read_mapping(t.items[i], item_path(p, i), item);
      value.push_back(std::move(item));
    }
  }

  // Reads one mapping node into `value` (also used for the root).
  template <class T>
  static void read_mapping(const Tree& t, const std::string& path, T& value, ReadContext& ctx) {
    ctx.locations[path] = t.loc;
    if (t.kind != Tree::Kind::mapping) {
      fail(t.loc, path,
           std::string(t.kind == Tree::Kind::null ? "has no value" : std::string("is ") +
                                                                          kind_name(t.kind)) +
               " (expected " + mapping_expectation<T>() + ")");
    }
    // Unknown keys first: a misspelt key is reported as such, not as the
    // required key it was meant to be.
    const auto keys = schema_keys<T>();
    for (const auto& e : t.entries) {
      const bool known = std::any_of(keys.begin(), keys.end(),
                                     [&](const KeyInfo& k) { return k.name == e.key; });
      if (!known) {
        fail(e.key_loc, child_path(path, e.key),
             "unknown key (expected one of: " + join_keys<T>(false) + ")");
      }
    }
    Reader r(t, path, ctx);
    serialize(r, value);
  }

 private:
  template <class T>
  void read_mapping(const Tree& t, const std::string& path, T& value) {
    read_mapping(t, path, value, ctx_);
  }

  // The scalar node under `key`, or nullptr when absent (and optional).
  const Tree* scalar(const char* key, Need need, const std::string& expectation) {
    const std::string p = child_path(path_, key);
    const Entry* e = find_entry(map_, key);
    if (e == nullptr) {
      if (need == Need::required) {
        fail(map_.loc, p, "missing required key (expected " + expectation + ")");
      }
      return nullptr;
    }
    const Tree& t = e->value;
    ctx_.locations[p] = t.loc;
    if (t.kind == Tree::Kind::null) fail(t.loc, p, "has no value (expected " + expectation + ")");
    if (t.kind != Tree::Kind::scalar) {
      fail(t.loc, p, std::string("is ") + kind_name(t.kind) + " (expected " + expectation + ")");
    }
    return &t;
  }

  double parse(const Tree& t, const char* key, const Dimension& d) {
    std::string error;
    const auto v = parse_quantity_as(t.text, d, &error);
    if (!v) fail(t.loc, child_path(path_, key), error);
    return *v;
  }

  const Tree& map_;
  std::string path_;
  ReadContext& ctx_;
};

// ---------------------------------------------------------------------------
// Writer: struct -> resolved YAML (SI units, every field, fixed order)
// ---------------------------------------------------------------------------

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

class Writer {
 public:
  std::string out;

  void quantity(const char* key, double& value, const Dimension& d, Need = Need::optional) {
    line(key, format_quantity(value, d));
  }
  void optional_quantity(const char* key, std::optional<double>& value, const Dimension& d) {
    if (value) line(key, format_quantity(*value, d));
  }
  void integer(const char* key, int& value, Need = Need::optional) { line(key, std::to_string(value)); }
  void boolean(const char* key, bool& value) { line(key, value ? "true" : "false"); }
  void optional_boolean(const char* key, std::optional<bool>& value) {
    if (value) boolean(key, *value);
  }
  void string(const char* key, std::string& value, Need = Need::optional) {
    line(key, quote(value));
  }
  void file_path(const char* key, std::string& value, Need) { line(key, quote(value)); }
  template <class T>
  void mapping(const char* key, T& value) {
    line(key, "");
    ++indent_;
    serialize(*this, value);
    --indent_;
  }
  template <class T>
  void optional_mapping(const char* key, std::optional<T>& value) {
    if (value) mapping(key, *value);
  }
  template <class T>
  void sequence(const char* key, std::vector<T>& value, Need) {
    if (value.empty()) {
      line(key, "[]");
      return;
    }
    line(key, "");
    indent_ += 2;
    for (auto& item : value) {
      dash_ = true;
      serialize(*this, item);
      dash_ = false;
    }
    indent_ -= 2;
  }

 private:
  void line(const char* key, const std::string& value) {
    if (dash_) {
      out.append(static_cast<std::size_t>(2 * (indent_ - 1)), ' ');
      out += "- ";
      dash_ = false;
    } else {
      out.append(static_cast<std::size_t>(2 * indent_), ' ');
    }
    out += key;
    out += ':';
    if (!value.empty()) {
      out += ' ';
      out += value;
    }
    out += '\n';
  }

  int indent_ = 0;
  bool dash_ = false;
};

// ---------------------------------------------------------------------------
// Overrides
// ---------------------------------------------------------------------------

// One step of an override's key path: a key name or a sequence index.
struct PathStep {
  std::string name;          // empty for an index
  std::size_t index = 0;
  int column = 0;            // 1-based position in the override text
};

[[noreturn]] void override_fail(int column, const std::string& key_path, const std::string& what) {
  throw ScenarioError(kOverrideFile, 1, column, key_path, what);
}

bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

std::vector<PathStep> parse_key_path(const std::string& key) {
  const std::string expected = " (expected key names joined by '.', with [i] for sequence items)";
  std::vector<PathStep> steps;
  std::size_t i = 0;
  const std::size_t n = key.size();
  if (n == 0) override_fail(1, "", "empty key path (expected key.path=value)");
  while (true) {
    const int column = static_cast<int>(i) + 1;
    if (i < n && key[i] == '[') {
      if (steps.empty()) override_fail(column, key, "a key path cannot start with an index" + expected);
      const std::size_t start = ++i;
      while (i < n && key[i] >= '0' && key[i] <= '9') ++i;
      std::size_t index = 0;
      const auto r = std::from_chars(key.data() + start, key.data() + i, index);
      if (i == start || i >= n || key[i] != ']' || r.ec != std::errc()) {
        override_fail(column, key, "bad sequence index" + expected);
      }
      ++i;
      steps.push_back({"", index, column});
    } else {
      const std::size_t start = i;
      while (i < n && is_key_char(key[i])) ++i;
      if (i == start) {
        override_fail(column, key,
                      i < n ? "unexpected '" + std::string(1, key[i]) + "'" + expected
                            : "empty key name" + expected);
      }
      steps.push_back({key.substr(start, i - start), 0, column});
    }
    if (i == n) break;
    if (key[i] == '.') {
      ++i;
      if (i == n || key[i] == '.' || key[i] == '[') {
        override_fail(static_cast<int>(i) + 1, key, "empty key name" + expected);
      }
    } else if (key[i] != '[') {
      override_fail(static_cast<int>(i) + 1, key,
                    "unexpected '" + std::string(1, key[i]) + "'" + expected);
    }
  }
  return steps;
}

// Applies one override to the tree: walks (creating mappings as needed) and
// replaces the addressed node with the parsed value.
void apply_override(Tree& root, const Override& o) {
  const auto steps = parse_key_path(o.key_path);
  const Source src{kOverrideFile, static_cast<int>(o.key_path.size()) + 1};
  const Loc value_start{kOverrideFile, 1, src.column_offset + 1};
  Tree value = parse_yaml(o.value, src, o.key_path, value_start);

  Tree* node = &root;
  std::string path;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const PathStep& step = steps[k];
    const Loc step_loc{kOverrideFile, 1, step.column};
    const bool last = k + 1 == steps.size();
    Tree* next = nullptr;
    if (!step.name.empty()) {
      if (node->kind == Tree::Kind::null) {
        node->kind = Tree::Kind::mapping;
        node->entries.clear();
      }
      if (node->kind != Tree::Kind::mapping) {
        override_fail(step.column, path.empty() ? o.key_path : path,
                      std::string("is ") + kind_name(node->kind) + ", cannot hold key '" +
                          step.name + "' (expected a mapping)");
      }
      path = child_path(path, step.name);
      Entry* e = find_entry(*node, step.name);
      if (e == nullptr) {
        Tree created;
        created.loc = step_loc;
        node->entries.push_back(Entry{step.name, step_loc, std::move(created)});
        e = &node->entries.back();
      }
      next = &e->value;
    } else {
      if (node->kind == Tree::Kind::null) {
        node->kind = Tree::Kind::sequence;
        node->items.clear();
      }
      if (node->kind != Tree::Kind::sequence) {
        override_fail(step.column, path,
                      std::string("is ") + kind_name(node->kind) + ", cannot be indexed (expected a sequence)");
      }
      const std::size_t size = node->items.size();
      if (step.index > size) {
        override_fail(step.column, path,
                      "index " + std::to_string(step.index) + " is out of range (expected 0 to " +
                          std::to_string(size) + "; " + std::to_string(size) +
                          " appends an item)");
      }
      path = item_path(path, step.index);
      if (step.index == size) {
        Tree created;
        created.loc = step_loc;
        node->items.push_back(std::move(created));
      }
      next = &node->items[step.index];
    }
    if (last) {
      *next = value;
    } else if (next->kind == Tree::Kind::null) {
      next->loc = step_loc;  // created (or emptied) here by the override
    }
    node = next;
  }
}

// ---------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------

class Validator {
 public:
  explicit Validator(const ReadContext& ctx) : ctx_(ctx) {}

  // The location of `path`, or of its nearest ancestor present in the file.
  Loc at(std::string path) const {
    while (true) {
      const auto it = ctx_.locations.find(path);
      if (it != ctx_.locations.end()) return it->second;
      if (path.empty()) return Loc{};
      const auto cut = path.find_last_of(".[");
      path = cut == std::string::npos ? std::string() : path.substr(0, cut);
    }
  }

  // Whether the scenario text (or an override) gave `path`.
  bool present(const std::string& path) const { return ctx_.locations.count(path) != 0; }

  [[noreturn]] void fail_at(const std::string& path, const std::string& message) const {
    fail(at(path), path, message);
  }

  // lo/hi: bounds; open: strict inequality.
  void range(const std::string& path, double v, const Dimension& d, std::optional<double> lo,
             bool lo_open, std::optional<double> hi, bool hi_open) const {
    const bool ok = (!lo || (lo_open ? v > *lo : v >= *lo)) && (!hi || (hi_open ? v < *hi : v <= *hi));
    if (ok) return;
    const std::string name = leaf(path);
    std::string expected;
    if (lo && hi) {
      expected = format_quantity(*lo, d) + (lo_open ? " < " : " <= ") + name +
                 (hi_open ? " < " : " <= ") + format_quantity(*hi, d);
    } else if (lo) {
      expected = name + (lo_open ? " > " : " >= ") + format_quantity(*lo, d);
    } else if (hi) {
      expected = name + (hi_open ? " < " : " <= ") + format_quantity(*hi, d);
    }
    out_of_range(path, v, d, expected);
  }

  void positive(const std::string& path, double v, const Dimension& d) const {
    range(path, v, d, 0.0, true, std::nullopt, false);
  }
  void non_negative(const std::string& path, double v, const Dimension& d) const {
    range(path, v, d, 0.0, false, std::nullopt, false);
  }

  [[noreturn]] void out_of_range(const std::string& path, double v, const Dimension& d,
                                 const std::string& expected) const {
    fail_at(path, format_quantity(v, d) + " is out of range (expected " + expected + ")");
  }

  static std::string leaf(const std::string& path) {
    const auto cut = path.find_last_of('.');
    return cut == std::string::npos ? path : path.substr(cut + 1);
  }

 private:
  const ReadContext& ctx_;
};

void validate_inertia(const Validator& v, const std::string& path, const Inertia& in) {
  v.positive(path + ".ixx", in.ixx, dim::inertia);
  v.positive(path + ".iyy", in.iyy, dim::inertia);
  v.positive(path + ".izz", in.izz, dim::inertia);
  // Triangle inequality: each principal moment is at most the sum of the others.
  const struct {
    const char* name;
    double value;
    const char* others;
    double sum;
  } checks[] = {{"ixx", in.ixx, "iyy + izz", in.iyy + in.izz},
                {"iyy", in.iyy, "ixx + izz", in.ixx + in.izz},
                {"izz", in.izz, "ixx + iyy", in.ixx + in.iyy}};
  for (const auto& c : checks) {
    if (c.value > c.sum) {
      v.out_of_range(path + "." + c.name, c.value, dim::inertia,
                     std::string(c.name) + " <= " + c.others + " = " +
                         format_bound(c.sum, dim::inertia) + ", the triangle inequality");
    }
  }
}

// A wall along the track must pass under every part of the running vehicle
// whose width it shares (the wheels, axle boxes, frames and body of a
// vehicle standing centred on the track), by at least this much.
constexpr double kWallClearance = 0.010;

void check_clear_of_vehicle(const Validator& v, const std::string& p, const ContainmentSpec& c,
                            const VehicleSpec& vehicle) {
  std::vector<std::pair<double, double>> spans;  // y ranges of the wall's boxes
  if (c.type == 1) spans.push_back({c.offset - c.width / 2, c.offset + c.width / 2});
  if (c.type != 1 && c.side != "right") spans.push_back({c.offset, c.offset + c.width});
  if (c.type != 1 && c.side != "left") spans.push_back({-c.offset - c.width, -c.offset});
  for (const OutlinePart& part : running_outline(vehicle)) {
    for (const auto& [lo, hi] : spans) {
      if (!(lo < part.y_max && hi > part.y_min)) continue;
      if (c.height <= part.z_bottom - kWallClearance) continue;
      v.out_of_range(p + ".height", c.height, dim::length,
                     "height <= " + format_bound(part.z_bottom - kWallClearance, dim::length) +
                         ": the wall lies under the vehicle's " + part.name + " (y " +
                         format_bound(part.y_min, dim::length) + " to " +
                         format_bound(part.y_max, dim::length) + ", " +
                         format_bound(part.z_bottom, dim::length) +
                         " above the rail top), which must pass over it");
    }
  }
}

// Sleepers, materials, the derailment device and containment walls.
void validate_derailment(const Scenario& s, const Validator& v, double vehicle_front) {
  using dim::length;
  const TrackSpec& tr = s.track;
  v.positive("track.sleepers.break_impulse", tr.sleepers.break_impulse, dim::impulse);
  v.positive("track.sleepers.break_force", tr.sleepers.break_force, dim::force);
  if (s.simulation.impact_law != "bullet" && s.simulation.impact_law != "crushing")
    v.fail_at("simulation.impact_law", "'" + s.simulation.impact_law + "' is not an impact law (expected bullet or crushing)");
  if (s.simulation.narrow_phase != "gjk" && s.simulation.narrow_phase != "closed_form")
    v.fail_at("simulation.narrow_phase",
              "'" + s.simulation.narrow_phase + "' is not a narrow phase (expected gjk or closed_form)");
  if (s.simulation.track_pairs != "broadphase" && s.simulation.track_pairs != "station")
    v.fail_at("simulation.track_pairs",
              "'" + s.simulation.track_pairs + "' is not a way to find track pairs (expected broadphase or station)");
  v.positive("track.sleepers.mass", tr.sleepers.mass, dim::mass);
  for (const auto& [m, ms] : {std::pair{"concrete", &s.materials.concrete},
                               std::pair{"slab_concrete", &s.materials.slab_concrete},
                               std::pair{"steel", &s.materials.steel}}) {
    const std::string p = std::string("materials.") + m;
    v.positive(p + ".stiffness", ms->stiffness, dim::stiffness);
    v.non_negative(p + ".damping", ms->damping, dim::damping);
    v.range(p + ".friction", ms->friction, dim::none, 0.0, false, 1.5, false);
    v.range(p + ".youngs_modulus", ms->youngs_modulus, dim::pressure, 1e8, true, 1e12, true);
    v.range(p + ".poisson_ratio", ms->poisson_ratio, dim::none, 0.0, true, 0.5, false);
    v.range(p + ".strength", ms->strength, dim::pressure, 1e5, true, 1e10, true);
    v.range(p + ".confinement", ms->confinement, dim::none, 1.0, false, 10.0, false);
    v.range(p + ".density", ms->density, dim::density, 100.0, true, 30000.0, true);
    v.range(p + ".restitution", ms->restitution, dim::none, 0.0, true, 1.0, false);
  }

  if (const auto& d = s.derailment_device) {
    const std::string p = "derailment_device";
    if (d->side != "left" && d->side != "right")
      v.fail_at(p + ".side", "'" + d->side + "' is not a side (expected left or right)");
    v.range(p + ".height", d->height, length, 0.0, true, 0.2, false);
    v.positive(p + ".ramp_length", d->ramp_length, length);
    v.positive(p + ".plateau_length", d->plateau_length, length);
    v.positive(p + ".width", d->width, length);
    v.range(p + ".guide_angle", d->guide_angle, dim::angle, 0.0, true, 0.5236, false);
    v.positive(p + ".guide_length", d->guide_length, length);
    v.positive(p + ".guide_height", d->guide_height, length);
    v.non_negative(p + ".guide_offset", d->guide_offset, length);
    v.range(p + ".guide_friction", d->guide_friction, dim::none, 0.0, false, 1.0, false);
    v.positive(p + ".guide_stiffness", d->guide_stiffness, dim::stiffness);
    v.non_negative(p + ".guide_damping", d->guide_damping, dim::damping);
    if (d->guide_max_force) v.positive(p + ".guide_max_force", *d->guide_max_force, dim::force);
    // Ahead of the vehicle's front at the start, and on the track.
    const double front = vehicle_front;
    const double device_end = d->position + d->ramp_length +
                              std::max(d->plateau_length, d->guide_offset + d->guide_length);
    if (!(d->position > front))
      v.out_of_range(p + ".position", d->position, length,
                     "position > " + format_bound(front, length) +
                         ", ahead of the vehicle's front at the start");
    if (!(device_end <= tr.length - 1.0))
      v.out_of_range(p + ".position", d->position, length,
                     "the device (" + format_bound(device_end - d->position, length) +
                         " long) ends 1 m before the track end, position <= " +
                         format_bound(tr.length - 1.0 - (device_end - d->position), length));
  }

  for (std::size_t i = 0; i < s.containment.size(); ++i) {
    const ContainmentSpec& c = s.containment[i];
    const std::string p = item_path("containment", i);
    if (c.type < 1 || c.type > 3)
      v.fail_at(p + ".type", std::to_string(c.type) + " is not a DCP type (expected 1, 2 or 3)");
    if (c.type == 1 && c.side != "both")
      v.fail_at(p + ".side", "a type 1 DCP lies between the rails (expected side: both or no side)");
    if (c.side != "left" && c.side != "right" && c.side != "both")
      v.fail_at(p + ".side", "'" + c.side + "' is not a side (expected left, right or both)");
    v.range(p + ".start", c.start, length, 0.0, false, tr.length, false);
    v.range(p + ".end", c.end, length, c.start, true, tr.length, false);
    v.range(p + ".height", c.height, length, -tr.rail.height, true, 2.0, false);
    v.positive(p + ".width", c.width, length);
    v.positive(p + ".load_cell_length", c.load_cell_length, length);
    if (c.stiffness) v.positive(p + ".stiffness", *c.stiffness, dim::stiffness);
    const AnchorageSpec& an = c.anchorage;
    v.positive(p + ".anchorage.stiffness", an.stiffness, dim::stiffness);
    v.non_negative(p + ".anchorage.damping", an.damping, dim::damping);
    v.positive(p + ".anchorage.strength", an.strength, dim::force);
    v.range(p + ".anchorage.residual", an.residual, dim::force, 0.0, false, an.strength, false);
    v.positive(p + ".anchorage.softening", an.softening, dim::length);
    if (c.joint_stiffness) v.non_negative(p + ".joint_stiffness", *c.joint_stiffness, dim::stiffness);
    // Flares: within the wall, and the wall at least 0.1 m thick at its tip
    // (a type 1 wall is set back on both faces).
    const double flared =
        (c.entry_flare ? c.entry_flare->length : 0.0) + (c.exit_flare ? c.exit_flare->length : 0.0);
    for (const auto& [key, flare] :
         {std::pair{".entry_flare", &c.entry_flare}, std::pair{".exit_flare", &c.exit_flare}}) {
      if (!*flare) continue;
      const FlareSpec& f = **flare;
      v.positive(p + key + ".length", f.length, length);
      if (f.length > 0 && !(flared <= c.end - c.start))
        v.out_of_range(p + key + ".length", f.length, length,
                       "the flares together no longer than the wall (" +
                           format_quantity(c.end - c.start, length) + ")");
      const double faces = c.type == 1 ? 2.0 : 1.0;
      const double deepest = std::round((c.width - 0.1) / faces * 1e9) / 1e9;  // [m], printed without noise
      v.range(p + key + ".offset", f.offset, length, 0.0, true, deepest, false);
    }
    const double inner_rail_face = tr.gauge / 2 - 0.05;  // clear of the flangeway
    const double outer_rail_face = tr.gauge / 2 + tr.rail.head_width + 0.02;
    if (c.type == 1 && !(std::abs(c.offset) + c.width / 2 <= inner_rail_face))
      v.out_of_range(p + ".width", c.width, length,
                     "|offset| + width/2 <= " + format_bound(inner_rail_face, length) +
                         ": a type 1 wall stays between the rails, clear of the flangeways");
    if (c.type != 1) {
      v.range(p + ".offset", c.offset, length, outer_rail_face, false,
              tr.side_barriers.offset - c.width, false);
    }
    // Every kind of car in the vehicle or train must pass over the wall.
    for (const CarLayout& car : layout_vehicle(s).cars) {
      VehicleSpec kind = s.vehicle;
      kind.body = car.body ? std::optional<BodySpec>(*car.body) : std::nullopt;
      kind.bogie = *car.bogie;
      check_clear_of_vehicle(v, p, c, kind);
    }
  }
}

// `expect:` (docs/expect.md): each limit names a point the run reports and
// has a min, a max or both, min <= max.
void validate_expect(const Scenario& s, const Validator& v) {
  const std::vector<std::string> points = layout_vehicle(s).deviation_points();
  std::string names;
  for (const std::string& p : points) names += (names.empty() ? "" : ", ") + p;
  auto bounds = [&v](const std::string& p, const std::optional<double>& lo, const std::optional<double>& hi,
                     const Dimension& d) {
    if (!lo && !hi) v.fail_at(p, "has neither min nor max (expected at least one limit)");
    if (lo) v.non_negative(p + ".min", *lo, d);
    if (hi) v.non_negative(p + ".max", *hi, d);
    if (lo && hi && !(*lo <= *hi))
      v.out_of_range(p + ".max", *hi, d, "max >= min = " + format_bound(*lo, d));
  };
  const ExpectSpec& e = *s.expect;
  for (std::size_t i = 0; i < e.max_lateral_deviation.size(); ++i) {
    const LateralDeviationLimit& l = e.max_lateral_deviation[i];
    const std::string p = item_path("expect.max_lateral_deviation", i);
    if (std::find(points.begin(), points.end(), l.point) == points.end())
      v.fail_at(p + ".point", "'" + l.point + "' is not a point this vehicle reports (expected one of " + names + ")");
    bounds(p, l.min, l.max, dim::length);
  }
  for (std::size_t i = 0; i < e.peak_acceleration.size(); ++i) {
    const AccelerationLimit& l = e.peak_acceleration[i];
    const std::string p = item_path("expect.peak_acceleration", i);
    std::string sensors;
    bool known = false;
    for (const InstrumentSpec& in : s.instruments)
      if (in.type == "accelerometer") {
        sensors += (sensors.empty() ? "" : ", ") + in.name;
        known = known || in.name == l.sensor;
      }
    if (!known)
      v.fail_at(p + ".sensor", "'" + l.sensor + "' is not an accelerometer of this scenario (expected " +
                                   (sensors.empty() ? std::string("an accelerometer in instruments") : "one of " + sensors) + ")");
    std::string filters;
    bool filtered = false;
    for (const FilterSpec& f : s.filters) {
      filters += (filters.empty() ? "" : ", ") + f.name;
      filtered = filtered || f.name == l.filter;
    }
    if (!filtered)
      v.fail_at(p + ".filter", "'" + l.filter + "' is not a filter of this scenario (expected one of " + filters + ")");
    if (l.axis != "x" && l.axis != "y" && l.axis != "z")
      v.fail_at(p + ".axis", "'" + l.axis + "' is not an axis (expected x, y or z)");
    bounds(p, l.min, l.max, dim::acceleration);
  }
  if (e.dcp_peak_force) {
    if (s.containment.empty())
      v.fail_at("expect.dcp_peak_force", "the scenario has no DCP walls (expected containment to check a wall load)");
    bounds("expect.dcp_peak_force", e.dcp_peak_force->min, e.dcp_peak_force->max, dim::force);
  }
}

// A scenario on an alignment (docs/alignment.md): every transition at
// least as long as the vehicle (its cant would twist the vehicle between
// two segments at once).
void validate_curved(const Scenario& s, const Validator& v, double vehicle_length) {
  const TrackSpec& tr = s.track;
  // A train's: its longest car, from its first to its last wheelset.
  if (s.train) {
    vehicle_length = 0;
    for (const CarLayout& c : layout_vehicle(s).cars)
      if (c.body) vehicle_length = std::max(vehicle_length, c.body->bogie_centres + c.bogie->wheelbase);
  }
  const std::string what = s.train ? " longest car" : " vehicle";
  for (std::size_t i = 0; i < tr.alignment.size(); ++i) {
    const AlignmentSegmentSpec& a = tr.alignment[i];
    if (a.type == "transition" && a.length < vehicle_length)
      v.out_of_range(item_path("track.alignment", i) + ".length", a.length, dim::length,
                     "length >= " + format_bound(vehicle_length, dim::length) + ", the" + what + "'s length");
  }
}

// A damper at key path `p`; `yaw`: a pair that needs its spacing.
void validate_damper(const Validator& v, const std::string& p, const DamperSpec& d, bool yaw) {
  v.positive(p + ".damping", d.damping, dim::damping);
  v.non_negative(p + ".series_stiffness", d.series_stiffness, dim::stiffness);
  v.non_negative(p + ".blow_off_force", d.blow_off_force, dim::force);
  v.non_negative(p + ".blow_off_damping", d.blow_off_damping, dim::damping);
  if (d.blow_off_damping > 0 && !(d.blow_off_force > 0))
    v.fail_at(p + ".blow_off_damping", "needs blow_off_force > 0 (the damping above the blow-off force)");
  if (d.blow_off_force > 0 && d.blow_off_damping > d.damping)
    v.out_of_range(p + ".blow_off_damping", d.blow_off_damping, dim::damping,
                   "blow_off_damping <= damping = " + format_bound(d.damping, dim::damping));
  if (yaw) v.positive(p + ".spacing", d.spacing, dim::length);
  else if (d.spacing != 0)
    v.fail_at(p + ".spacing", "a lateral damper acts at the bogie centre and has no spacing");
  v.positive(p + ".height", d.height, dim::length);
}

// A car body's secondary suspension at key path `p` (its bogies' spec at `gp`).
void validate_secondary(const Validator& v, const std::string& p, const SecondarySuspensionSpec& s,
                        const std::string& gp, const BogieSpec& bg) {
  using dim::length;
  const AirSpringSpec& a = s.air_springs;
  const std::string ap = p + ".air_springs";
  v.positive(ap + ".spacing", a.spacing, length);
  // The springs stand above the frame's top: a spring inside the frame's
  // box would act where no real spring can be.
  const double frame_top = bg.frame.cg_height + bg.frame.height / 2;
  if (!(a.height >= frame_top))
    v.out_of_range(ap + ".height", a.height, length,
                   "height >= the top of the bogie frame, " + gp + ".frame.cg_height + height / 2 = " +
                       format_bound(frame_top, length));
  v.positive(ap + ".vertical_stiffness", a.vertical_stiffness, dim::stiffness);
  v.non_negative(ap + ".lateral_stiffness", a.lateral_stiffness, dim::stiffness);
  v.non_negative(ap + ".longitudinal_stiffness", a.longitudinal_stiffness, dim::stiffness);
  v.non_negative(ap + ".vertical_damping", a.vertical_damping, dim::damping);
  v.non_negative(ap + ".lateral_damping", a.lateral_damping, dim::damping);
  v.non_negative(ap + ".longitudinal_damping", a.longitudinal_damping, dim::damping);
  v.positive(ap + ".vertical_travel", a.vertical_travel, length);
  v.positive(ap + ".lateral_clearance", a.lateral_clearance, length);
  v.positive(ap + ".stop_stiffness", a.stop_stiffness, dim::stiffness);
  v.positive(p + ".traction_stiffness", s.traction_stiffness, dim::stiffness);
  v.non_negative(p + ".anti_roll_stiffness", s.anti_roll_stiffness, dim::rotational_stiffness);
  if (s.lateral_damper) validate_damper(v, p + ".lateral_damper", *s.lateral_damper, false);
  if (s.yaw_dampers) validate_damper(v, p + ".yaw_dampers", *s.yaw_dampers, true);
}

// A car body at key path `bp` (its bogies' spec at `gp`).
void validate_body(const Validator& v, const std::string& bp, const BodySpec& b,
                   const std::string& gp, const BogieSpec& bg) {
  using dim::length;
  v.positive(bp + ".mass", b.mass, dim::mass);
  validate_inertia(v, bp + ".inertia", b.inertia);
  v.positive(bp + ".cg_height", b.cg_height, length);
  if (!(b.bogie_centres > bg.wheelbase)) {
    if (v.present(bp + ".bogie_centres")) {
      v.out_of_range(bp + ".bogie_centres", b.bogie_centres, length,
                     "bogie_centres > " + gp + ".wheelbase = " +
                         format_bound(bg.wheelbase, length));
    }
    v.out_of_range(gp + ".wheelbase", bg.wheelbase, length,
                   "wheelbase < " + bp + ".bogie_centres = " +
                       format_bound(b.bogie_centres, length));
  }
  v.positive(bp + ".length", b.length, length);
  v.positive(bp + ".width", b.width, length);
  v.positive(bp + ".height", b.height, length);
  const BodyBogieLinkSpec& l = b.link;
  v.positive(bp + ".link.pivot_height", l.pivot_height, length);
  v.positive(bp + ".link.side_bearer_spacing", l.side_bearer_spacing, length);
  v.non_negative(bp + ".link.side_bearer_stiffness", l.side_bearer_stiffness,
                 dim::stiffness);
  v.non_negative(bp + ".link.side_bearer_damping", l.side_bearer_damping, dim::damping);
  v.non_negative(bp + ".link.side_bearer_gap", l.side_bearer_gap, length);
  v.non_negative(bp + ".link.pivot_yaw_damping", l.pivot_yaw_damping,
                 dim::rotational_damping);
  if (b.secondary) {
    if (v.present(bp + ".link"))
      v.fail_at(bp + ".link", "a body with a secondary suspension has no centre pivot or side bearers (expected link or secondary, not both)");
    validate_secondary(v, bp + ".secondary", *b.secondary, gp, bg);
  }
}

// A bogie spec at key path `gp`.
void validate_bogie(const Validator& v, const std::string& gp, const BogieSpec& bg,
                    const WheelsetSpec& ws) {
  using dim::length;
  if (!bg.kind.empty() && bg.kind != "welded" && bg.kind != "three-piece") {
    v.fail_at(gp + ".kind",
              "'" + bg.kind + "' is not a bogie kind (expected welded or three-piece)");
  }
  v.range(gp + ".wheelbase", bg.wheelbase, length, 1.0, false, 4.0, false);
  v.positive(gp + ".frame.mass", bg.frame.mass, dim::mass);
  validate_inertia(v, gp + ".frame.inertia", bg.frame.inertia);
  v.positive(gp + ".frame.cg_height", bg.frame.cg_height, length);
  v.positive(gp + ".frame.length", bg.frame.length, length);
  v.positive(gp + ".frame.width", bg.frame.width, length);
  v.positive(gp + ".frame.height", bg.frame.height, length);

  const PrimarySuspensionSpec& ps = bg.primary;
  const std::string coils = gp + ".primary.coils";
  for (std::size_t i = 0; i < ps.coils.size(); ++i) {
    const CoilSpec& coil = ps.coils[i];
    const std::string p = item_path(coils, i);
    v.positive(p + ".stiffness", coil.stiffness, dim::stiffness);
    if (ps.coils.size() > 1 && !coil.free_length) {
      v.fail_at(p + ".free_length",
                "missing required key (expected a length [m]: every coil needs free_length "
                "when the nest has more than one coil)");
    }
    if (coil.free_length) v.positive(p + ".free_length", *coil.free_length, length);
    if (coil.solid_height) v.positive(p + ".solid_height", *coil.solid_height, length);
    if (coil.free_length && coil.solid_height && !(*coil.solid_height < *coil.free_length)) {
      v.out_of_range(p + ".solid_height", *coil.solid_height, length,
                     "solid_height < free_length = " + format_bound(*coil.free_length, length));
    }
  }
  v.positive(gp + ".primary.solid_stiffness", ps.solid_stiffness, dim::stiffness);
  v.non_negative(gp + ".primary.vertical_damping", ps.vertical_damping, dim::damping);
  v.positive(gp + ".primary.longitudinal_stiffness", ps.longitudinal_stiffness,
             dim::stiffness);
  v.positive(gp + ".primary.lateral_stiffness", ps.lateral_stiffness, dim::stiffness);
  v.non_negative(gp + ".primary.longitudinal_damping", ps.longitudinal_damping,
                 dim::damping);
  v.non_negative(gp + ".primary.lateral_damping", ps.lateral_damping, dim::damping);
  v.positive(gp + ".primary.lift_stop", ps.lift_stop, length);
  v.positive(gp + ".primary.longitudinal_stop", ps.longitudinal_stop, length);
  v.positive(gp + ".primary.lateral_stop", ps.lateral_stop, length);

  if (bg.frame_model != "simplified" && bg.frame_model != "detailed") {
    v.fail_at(gp + ".frame_model",
              "'" + bg.frame_model + "' is not a frame model (expected simplified or detailed)");
  }
  if (bg.is_detailed()) {
    if (bg.kind != "three-piece") {
      v.fail_at(gp + ".frame_model",
                "detailed is a three-piece bogie's model (expected " + gp + ".kind: three-piece)");
    }
    const DetailedFrameSpec& d = bg.detailed;
    const std::string p = gp + ".detailed.";
    if (!(d.side_frame_mass > 0 && 2 * d.side_frame_mass < bg.frame.mass)) {
      v.out_of_range(p + "side_frame_mass", d.side_frame_mass, dim::mass,
                     "0 kg < side_frame_mass < frame.mass / 2 = " +
                         format_bound(bg.frame.mass / 2, dim::mass) + ", the bolster gets the rest");
    }
    v.positive(p + "side_frame_length", d.side_frame_length, length);
    v.positive(p + "side_frame_height", d.side_frame_height, length);
    v.positive(p + "vertical_stiffness", d.vertical_stiffness, dim::stiffness);
    v.positive(p + "lateral_stiffness", d.lateral_stiffness, dim::stiffness);
    v.positive(p + "longitudinal_stiffness", d.longitudinal_stiffness, dim::stiffness);
    v.non_negative(p + "vertical_damping", d.vertical_damping, dim::damping);
    v.non_negative(p + "lateral_damping", d.lateral_damping, dim::damping);
    v.non_negative(p + "longitudinal_damping", d.longitudinal_damping, dim::damping);
    v.positive(p + "tilt_stiffness", d.tilt_stiffness, dim::rotational_stiffness);
    v.positive(p + "warp_stiffness", d.warp_stiffness, dim::rotational_stiffness);
    v.non_negative(p + "tilt_damping", d.tilt_damping, dim::rotational_damping);
    v.non_negative(p + "warp_damping", d.warp_damping, dim::rotational_damping);
    v.positive(p + "lateral_stop", d.lateral_stop, length);
    v.positive(p + "lift_stop", d.lift_stop, length);
    v.positive(p + "stop_stiffness", d.stop_stiffness, dim::stiffness);
    v.range(p + "tilt_stop", d.tilt_stop, dim::angle, 0.0, false, 0.5, false);
    v.range(p + "warp_stop", d.warp_stop, dim::angle, 0.0, false, 0.5, false);
    v.positive(p + "rotation_stop_stiffness", d.rotation_stop_stiffness, dim::rotational_stiffness);
    // The bolster takes the frame's inertia less the side frames': it must
    // still be a rigid body's.
    const Inertia rest = detailed_frame_parts(bg, ws).front().inertia;
    const double lo = std::min({rest.ixx, rest.iyy, rest.izz});
    const bool triangle = rest.ixx <= rest.iyy + rest.izz && rest.iyy <= rest.ixx + rest.izz &&
                          rest.izz <= rest.ixx + rest.iyy;
    if (!(lo > 0) || !triangle) {
      v.fail_at(p + "side_frame_length",
                "side frames of " + format_quantity(d.side_frame_mass, dim::mass) + ", " +
                    format_quantity(d.side_frame_length, length) + " x " +
                    format_quantity(d.side_frame_height, length) +
                    " leave the bolster no rigid body's inertia (ixx, iyy, izz = " +
                    format_quantity(rest.ixx, dim::inertia) + ", " +
                    format_quantity(rest.iyy, dim::inertia) + ", " +
                    format_quantity(rest.izz, dim::inertia) +
                    ") (expected lighter or shorter side frames, or a larger frame.inertia)");
    }
  }

}

// train: (docs/scenario-format.md, "Trains"): every car has a body and a
// simplified bogie, the first car is not articulated, the coupler is sound.
constexpr int kMaxTrainCars = 200;  // docs/hardening.md

void validate_train(const Scenario& s, const Validator& v) {
  using dim::length;
  const VehicleSpec& veh = s.vehicle;
  const TrainSpec& t = *s.train;
  int total = 0;
  for (std::size_t i = 0; i < t.cars.size(); ++i) {
    const CarSpec& c = t.cars[i];
    const std::string p = item_path("train.cars", i);
    if (c.count < 1 || c.count > kMaxTrainCars)
      v.fail_at(p + ".count", std::to_string(c.count) + " is out of range (expected 1 <= count <= " +
                                  std::to_string(kMaxTrainCars) + ")");
    total += c.count;
    if (!(total <= kMaxTrainCars))
      v.fail_at(p + ".count", "makes the train " + std::to_string(total) + " cars long (expected at most " +
                                  std::to_string(kMaxTrainCars) + " cars in all)");
    if (i == 0 && c.articulated)
      v.fail_at(p + ".articulated", "the first car has no car in front to rest on (expected false)");
    const std::string gp = c.bogie ? p + ".bogie" : "vehicle.bogie";
    const BogieSpec& bg = c.bogie ? *c.bogie : veh.bogie;
    if (c.bogie) validate_bogie(v, gp, bg, veh.wheelset);
    if (bg.is_detailed())
      v.fail_at(gp + ".frame_model",
                "the detailed frame model runs with a vehicle alone (expected simplified in a train)");
    if (!c.body && !veh.body)
      v.fail_at(p + ".body", "missing (expected a car body here or in vehicle.body)");
    if (c.body) validate_body(v, p + ".body", *c.body, gp, bg);
    else if (c.bogie) validate_body(v, "vehicle.body", *veh.body, gp, bg);
    // A Jacobs bogie's air springs carry both bodies, hung one on the
    // other: either both have a secondary suspension or neither.
    const auto secondary_of = [&](const CarSpec& car) { return (car.body ? *car.body : *veh.body).secondary.has_value(); };
    if (i > 0 && c.articulated && secondary_of(c) != secondary_of(t.cars[i - 1]))
      v.fail_at(p + ".articulated", std::string("shares a Jacobs bogie with a car ") +
                                        (secondary_of(c) ? "without" : "with") +
                                        " a secondary suspension (expected both cars with one, or neither)");
  }
  const CouplerSpec& k = t.coupler;
  v.positive("train.coupler.gap", k.gap, length);
  v.positive("train.coupler.height", k.height, length);
  v.range("train.coupler.slack", k.slack, length, 0.0, false, k.gap, true);
  v.positive("train.coupler.stiffness", k.stiffness, dim::stiffness);
  v.non_negative("train.coupler.damping", k.damping, dim::damping);
  v.range("train.coupler.max_angle", k.max_angle, dim::angle, 0.0, true, 1.0, false);
  v.positive("train.coupler.swing_stop_stiffness", k.swing_stop_stiffness, dim::stiffness);
  if (k.buffers) {
    v.range("train.coupler.buffers.spacing", k.buffers->spacing, length, 0.0, true, 4.0, false);
    v.positive("train.coupler.buffers.stiffness", k.buffers->stiffness, dim::stiffness);
    v.non_negative("train.coupler.buffers.damping", k.buffers->damping, dim::damping);
  }
}
void validate(const Scenario& s, const ReadContext& ctx) {
  const Validator v(ctx);
  using dim::length;

  if (s.name.empty()) v.fail_at("name", "is empty (expected a scenario name)");

  // Simulation and output.
  const SimulationSpec& sim = s.simulation;
  v.positive("simulation.duration", sim.duration, dim::time);
  v.range("simulation.time_step", sim.time_step, dim::time, 0.0, true, 2e-3, false);
  v.non_negative("simulation.gravity", sim.gravity, dim::acceleration);
  if (sim.solver_iterations < 1 || sim.solver_iterations > 1000) {
    v.fail_at("simulation.solver_iterations",
              std::to_string(sim.solver_iterations) +
                  " is out of range (expected 1 <= solver_iterations <= 1000)");
  }
  // Cross-field rules are reported at the key the scenario gives: when only
  // the other key of the pair is given, the rule is stated from its side.
  v.positive("output.timeseries_rate", s.output.timeseries_rate, dim::frequency);
  const double max_rate = 1.0 / sim.time_step;
  if (!(s.output.timeseries_rate <= max_rate)) {
    if (v.present("output.timeseries_rate") || !v.present("simulation.time_step")) {
      v.out_of_range("output.timeseries_rate", s.output.timeseries_rate, dim::frequency,
                     "0 Hz < timeseries_rate <= 1/simulation.time_step = " +
                         format_bound(max_rate, dim::frequency));
    }
    v.out_of_range("simulation.time_step", sim.time_step, dim::time,
                   "time_step <= 1/output.timeseries_rate = " +
                       format_bound(1.0 / s.output.timeseries_rate, dim::time));
  }

  // Track.
  const TrackSpec& tr = s.track;
  v.positive("track.length", tr.length, length);
  v.range("track.gauge", tr.gauge, length, 0.6, false, 1.7, false);
  v.range("track.friction", tr.friction, dim::none, 0.0, false, 1.5, false);
  v.positive("track.rail.height", tr.rail.height, length);
  v.positive("track.rail.foot_width", tr.rail.foot_width, length);
  v.positive("track.rail.head_width", tr.rail.head_width, length);
  v.positive("track.rail.web_thickness", tr.rail.web_thickness, length);
  v.non_negative("track.rail.pad_thickness", tr.rail.pad_thickness, length);
  v.positive("track.slab.width", tr.slab.width, length);
  v.positive("track.slab.thickness", tr.slab.thickness, length);
  v.positive("track.sleepers.length", tr.sleepers.length, length);
  v.positive("track.sleepers.width", tr.sleepers.width, length);
  v.positive("track.sleepers.height", tr.sleepers.height, length);
  if (!(tr.sleepers.spacing > tr.sleepers.width)) {
    if (v.present("track.sleepers.spacing") || !v.present("track.sleepers.width")) {
      v.out_of_range("track.sleepers.spacing", tr.sleepers.spacing, length,
                     "spacing > width = " + format_bound(tr.sleepers.width, length));
    }
    v.out_of_range("track.sleepers.width", tr.sleepers.width, length,
                   "width < spacing = " + format_bound(tr.sleepers.spacing, length));
  }
  v.range("track.sleepers.first_position", tr.sleepers.first_position, length, 0.0, false,
          tr.length, false);
  v.positive("track.fasteners.distance_from_rail", tr.fasteners.distance_from_rail, length);
  v.positive("track.fasteners.length", tr.fasteners.length, length);
  v.positive("track.fasteners.width", tr.fasteners.width, length);
  v.positive("track.fasteners.height", tr.fasteners.height, length);
  v.positive("track.side_barriers.offset", tr.side_barriers.offset, length);
  v.positive("track.side_barriers.height", tr.side_barriers.height, length);
  v.positive("track.side_barriers.thickness", tr.side_barriers.thickness, length);

  // Contact.
  const ContactSpec& c = s.contact;
  v.positive("contact.youngs_modulus", c.youngs_modulus, dim::pressure);
  v.range("contact.poisson_ratio", c.poisson_ratio, dim::none, 0.0, false, 0.5, true);
  v.non_negative("contact.damping", c.damping, dim::hc_damping);
  v.positive("contact.rail_crown_radius", c.rail_crown_radius, length);
  if (c.method != "table" && c.method != "scan")
    v.fail_at("contact.method", "'" + c.method + "' is not a contact method (expected table or scan)");

  // Vehicle.
  const VehicleSpec& veh = s.vehicle;
  v.range("vehicle.speed", veh.speed, dim::velocity, 0.0, false, 150.0, false);
  v.range("vehicle.deceleration", veh.deceleration, dim::acceleration, 0.0, false, 5.0, false);
  v.range("vehicle.deceleration_start", veh.deceleration_start, dim::time, 0.0, false, s.simulation.duration, true);
  if (veh.deceleration > 0 && veh.speed - veh.deceleration * (s.simulation.duration - veh.deceleration_start) < 0)
    v.fail_at("vehicle.deceleration", "stops the vehicle " + format_bound(veh.speed / veh.deceleration, dim::time) +
                                          " after it starts, within simulation.duration (expected a speed > 0 throughout)");
  // A kick, not a teleport: beyond ~50 mm the wheels no longer stand on the rails.
  v.range("vehicle.initial_lateral_offset", veh.initial_lateral_offset, length, -0.05, false,
          0.05, false);
  v.range("vehicle.initial_lateral_velocity", veh.initial_lateral_velocity, dim::velocity, -5.0,
          false, 5.0, false);

  if (veh.body) validate_body(v, "vehicle.body", *veh.body, "vehicle.bogie", veh.bogie);
  validate_bogie(v, "vehicle.bogie", veh.bogie, veh.wheelset);
  if (s.train) validate_train(s, v);

  const WheelsetSpec& ws = veh.wheelset;
  v.positive("vehicle.wheelset.mass", ws.mass, dim::mass);
  validate_inertia(v, "vehicle.wheelset.inertia", ws.inertia);
  v.range("vehicle.wheelset.wheel_radius", ws.wheel_radius, length, 0.2, false, 0.7, false);
  v.positive("vehicle.wheelset.back_to_back", ws.back_to_back, length);
  const double max_back_to_back = tr.gauge - 0.020;
  if (!(ws.back_to_back < max_back_to_back)) {
    if (v.present("vehicle.wheelset.back_to_back") || !v.present("track.gauge")) {
      v.out_of_range("vehicle.wheelset.back_to_back", ws.back_to_back, length,
                     "back_to_back < track.gauge - 0.02 m = " +
                         format_bound(max_back_to_back, length));
    }
    v.out_of_range("track.gauge", tr.gauge, length,
                   "gauge > vehicle.wheelset.back_to_back + 0.02 m = " +
                       format_bound(ws.back_to_back + 0.020, length));
  }
  if (!(ws.axle_box_spacing > ws.back_to_back)) {
    if (v.present("vehicle.wheelset.axle_box_spacing") ||
        !v.present("vehicle.wheelset.back_to_back")) {
      v.out_of_range("vehicle.wheelset.axle_box_spacing", ws.axle_box_spacing, length,
                     "axle_box_spacing > back_to_back = " +
                         format_bound(ws.back_to_back, length));
    }
    v.out_of_range("vehicle.wheelset.back_to_back", ws.back_to_back, length,
                   "back_to_back < axle_box_spacing = " +
                       format_bound(ws.axle_box_spacing, length));
  }

  // The vehicle must stand on the track with 1 m to spare at both ends. Its
  // extent: the bogie frames or wheels, and the car bodies.
  const VehicleLayout layout = layout_vehicle(s);
  const double ahead = layout.front - veh.start_position;
  const double behind = veh.start_position - layout.rear;
  const std::string what = layout.is_train ? " long train" : " long vehicle";
  const double margin = 1.0;
  const double vehicle_length = ahead + behind;
  if (!(tr.length >= vehicle_length + 2 * margin)) {
    v.out_of_range("track.length", tr.length, length,
                   "length >= " + format_bound(vehicle_length + 2 * margin, length) +
                       ": the " + format_bound(vehicle_length, length) + what +
                       " plus 1 m at each end");
  }
  const double lo = margin + behind;
  const double hi = tr.length - margin - ahead;
  if (!(veh.start_position >= lo && veh.start_position <= hi)) {
    if (veh.start_position <= hi || v.present("vehicle.start_position") ||
        !v.present("track.length")) {
      v.out_of_range("vehicle.start_position", veh.start_position, length,
                     format_bound(lo, length) + " <= start_position <= " +
                         format_bound(hi, length) + ", so that the " +
                         format_bound(vehicle_length, length) + what +
                         " is 1 m clear of both track ends");
    }
    // The default start position is beyond the given track's end.
    v.out_of_range("track.length", tr.length, length,
                   "length >= " + format_bound(veh.start_position + ahead + margin, length) +
                       ", so that the " + format_bound(vehicle_length, length) + what +
                       " at vehicle.start_position = " +
                       format_bound(veh.start_position, length) +
                       " is 1 m clear of the track end");
  }

  if (!tr.alignment.empty()) validate_curved(s, v, vehicle_length);
  validate_derailment(s, v, layout.front);
  if (s.expect) validate_expect(s, v);
}

// ---------------------------------------------------------------------------
// Profiles and resource bounds (docs/hardening.md)
// ---------------------------------------------------------------------------

// The profiles are read here as the World will read them, so that a
// malformed profile file is bad input reported at its key (nothing written),
// not a failure in the middle of a run.
void check_profiles(const Scenario& s, const Validator& v) {
  const struct {
    const char* key;
    const std::string& file;
    ProfileTable (*read)(const std::string&);
  } profiles[] = {{"track.rail.profile", s.track.rail.profile.path, read_rail_profile},
                  {"vehicle.wheelset.profile", s.vehicle.wheelset.profile.path, read_wheel_profile}};
  for (const auto& p : profiles) {
    try {
      p.read(p.file);
    } catch (const std::exception& e) {
      std::string message = e.what();
      message += " (expected a SIMPACK profile: 'y z' points in mm between point.begin and point.end)";
      v.fail_at(p.key, message);
    }
  }
}

// A count for messages: exact while it fits a long long.
std::string format_count(double n) {
  if (n < 9e18) return std::to_string(static_cast<long long>(n));
  return format_number(n);
}

// Bodies, steps and output rows against the limits. Counts are computed in
// doubles first, so that an absurd duration cannot overflow an integer.
void check_limits(const Scenario& s, const Validator& v, const ScenarioLimits& lim) {
  // Every Bullet object the world creates that scales with the input: the
  // vehicle's bodies, and each sleeper with its four fasteners (sleepers can
  // come loose as rigid bodies). Counted as world_build.cpp lays them.
  const TrackSpec& tr = s.track;
  const double vehicle_bodies = double(layout_vehicle(s).body_names().size());
  const double span = tr.length - tr.sleepers.width / 2 - tr.sleepers.first_position;
  const double sleepers = span >= 0 ? std::floor(span / tr.sleepers.spacing) + 1 : 0;
  const double per_sleeper = tr.fasteners.enabled ? 5 : 1;
  const double bodies = vehicle_bodies + sleepers * per_sleeper;
  if (!(bodies <= double(lim.max_bodies))) {
    std::string m = format_count(bodies);
    m += " bodies and track objects (";
    m += format_count(vehicle_bodies);
    m += " vehicle bodies, ";
    m += format_count(sleepers);
    m += tr.fasteners.enabled ? " sleepers with 4 fasteners each" : " sleepers";
    m += ") is more than the limit of ";
    m += std::to_string(lim.max_bodies);
    m += " (expected a shorter track or wider sleeper spacing, or a higher limit: --max-bodies)";
    v.fail_at("track.length", m);
  }

  const SimulationSpec& sim = s.simulation;
  const double steps = std::round(sim.duration / sim.time_step);
  if (!(steps <= double(lim.max_steps))) {
    std::string m = format_quantity(sim.duration, dim::time);
    m += " at time_step ";
    m += format_quantity(sim.time_step, dim::time);
    m += " is ";
    m += format_count(steps);
    m += " steps, more than the limit of ";
    m += std::to_string(lim.max_steps);
    m += " (expected duration <= ";
    m += format_bound(double(lim.max_steps) * sim.time_step, dim::time);
    m += ", or a higher limit: --max-steps)";
    v.fail_at("simulation.duration", m);
  }

  // As run.cpp samples: a row at t = 0 and one every `every` steps.
  const double every = std::max(1.0, std::round(1.0 / (s.output.timeseries_rate * sim.time_step)));
  const double rows = std::floor(steps / every) + 1;
  if (!(rows <= double(lim.max_output_rows))) {
    const bool rate_given = v.present("output.timeseries_rate");
    std::string m = rate_given ? format_quantity(s.output.timeseries_rate, dim::frequency) + " for " +
                                     format_quantity(sim.duration, dim::time)
                               : format_quantity(sim.duration, dim::time) + " at " +
                                     format_quantity(s.output.timeseries_rate, dim::frequency);
    m += " is ";
    m += format_count(rows);
    m += " rows of timeseries.csv, more than the limit of ";
    m += std::to_string(lim.max_output_rows);
    m += " (expected a lower output.timeseries_rate or a shorter duration, or a higher limit: "
         "--max-rows)";
    v.fail_at(rate_given ? "output.timeseries_rate" : "simulation.duration", m);
  }

  // Load cells per containment wall, counted as world_build.cpp divides it.
  for (std::size_t i = 0; i < s.containment.size(); ++i) {
    const ContainmentSpec& c = s.containment[i];
    const double cells = std::ceil((c.end - c.start) / c.load_cell_length - 1e-9);
    if (!(cells <= double(lim.max_load_cells))) {
      std::string m = format_quantity(c.load_cell_length, dim::length);
      m += " over the ";
      m += format_quantity(c.end - c.start, dim::length);
      m += " long wall is ";
      m += format_count(cells);
      m += " load cells, more than the limit of ";
      m += std::to_string(lim.max_load_cells);
      m += " (expected load_cell_length >= ";
      m += format_bound((c.end - c.start) / double(lim.max_load_cells), dim::length);
      m += ")";
      v.fail_at(item_path("containment", i) + ".load_cell_length", m);
    }
  }
}

// ---------------------------------------------------------------------------
// Cameras (docs/rendering.md)
// ---------------------------------------------------------------------------

// The bodies a camera can follow, named as world_build.cpp names them.
std::vector<std::string> followable_bodies(const Scenario& s) {
  return layout_vehicle(s).body_names();
}

// Each camera's settings, then the frames and pixels of all cameras against
// the limits (counted as the renderer takes them: CameraSpec::frame_count).
void check_cameras(const Scenario& s, const Validator& v, const ScenarioLimits& lim) {
  constexpr int kMinPixels = 16, kMaxPixels = 8192;
  constexpr double kMaxFov = 170.0 * 3.14159265358979323846 / 180.0;
  const std::vector<std::string> bodies = followable_bodies(s);
  const double max_rate = 1.0 / s.simulation.time_step;
  double frames = 0;
  double pixels = 0;
  std::string per_camera;  // "side 751, front 501"
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    const CameraSpec& c = s.cameras[i];
    const std::string p = item_path("cameras", i);
    // The name is a directory name and unique.
    const bool name_ok = !c.name.empty() && std::all_of(c.name.begin(), c.name.end(), [](char ch) {
      return is_key_char(ch) || ch == '-';
    });
    if (!name_ok) {
      v.fail_at(p + ".name", "'" + c.name +
                                 "' is not a camera name (expected letters, digits, '_' and '-': "
                                 "it names the directory frames/<name>/)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.cameras[j].name == c.name) {
        v.fail_at(p + ".name", "'" + c.name + "' is already the name of " + item_path("cameras", j) +
                                   " (expected each camera name once)");
      }
    }
    if (!c.follow.empty() && std::find(bodies.begin(), bodies.end(), c.follow) == bodies.end()) {
      std::string known;
      for (const std::string& b : bodies) {
        if (!known.empty()) known += ", ";
        known += b;
      }
      v.fail_at(p + ".follow", "'" + c.follow + "' is not a body of this vehicle (expected one of: " +
                                   known + ")");
    }
    if (!(c.field_of_view > 0 && c.field_of_view <= kMaxFov)) {
      v.out_of_range(p + ".field_of_view", c.field_of_view, dim::angle,
                     "0 rad < field_of_view <= " + format_bound(kMaxFov, dim::angle) + " (170 deg)");
    }
    for (const auto& [key, n] : {std::pair<const char*, int>{"width", c.width}, {"height", c.height}}) {
      if (n < kMinPixels || n > kMaxPixels) {
        v.fail_at(p + "." + key, std::to_string(n) + " is out of range (expected " +
                                     std::to_string(kMinPixels) + " <= " + key +
                                     " <= " + std::to_string(kMaxPixels) + " pixels)");
      }
    }
    if (!(c.frame_rate > 0 && c.frame_rate <= max_rate)) {
      v.out_of_range(p + ".frame_rate", c.frame_rate, dim::frequency,
                     "0 Hz < frame_rate <= 1/simulation.time_step = " +
                         format_bound(max_rate, dim::frequency));
    }
    v.non_negative(p + ".start", c.start, dim::time);
    if (c.end) v.range(p + ".end", *c.end, dim::time, c.start, false, std::nullopt, false);
    // A view direction the renderer can use: away from the eye, not vertical.
    const double dx = c.look_at.x - c.position.x;
    const double dy = c.look_at.y - c.position.y;
    const double dz = c.look_at.z - c.position.z;
    const double horizontal = std::sqrt(dx * dx + dy * dy);
    const double distance = std::sqrt(horizontal * horizontal + dz * dz);
    if (!(distance >= 1e-3)) {
      v.fail_at(p + ".look_at", "is the camera position (expected a point at least 1 mm away from it)");
    }
    if (!(horizontal >= 1e-3 * distance)) {
      v.fail_at(p + ".look_at", "is straight above or below the camera (expected a view that is not "
                                "vertical: z is up in the image)");
    }
    const double n = double(c.frame_count(s.simulation.duration));
    frames += n;
    pixels += n * c.width * c.height;
    if (!per_camera.empty()) per_camera += ", ";
    per_camera += c.name;
    per_camera += ' ';
    per_camera += format_count(n);
  }
  if (!(frames <= double(lim.max_frames))) {
    std::string m = format_count(frames);
    m += " frames (";
    m += per_camera;
    m += ") is more than the limit of ";
    m += std::to_string(lim.max_frames);
    m += " (expected fewer frames: shorter start..end windows or lower frame_rate, or a higher "
         "limit: --max-frames)";
    v.fail_at("cameras", m);
  }
  if (!(pixels <= double(lim.max_pixels))) {
    std::string m = format_count(pixels);
    m += " pixels in ";
    m += format_count(frames);
    m += " frames (";
    m += per_camera;
    m += ") is more than the limit of ";
    m += std::to_string(lim.max_pixels);
    m += " (expected fewer or smaller frames, or a higher limit: --max-pixels)";
    v.fail_at("cameras", m);
  }
}

// ---------------------------------------------------------------------------
// Instruments and filters (docs/outputs.md, docs/filters.md)
// ---------------------------------------------------------------------------

bool is_output_name(const std::string& name) {
  return !name.empty() &&
         std::all_of(name.begin(), name.end(), [](char ch) { return is_key_char(ch) || ch == '-'; });
}

// The alignment's segments (docs/alignment.md), and the track's length
// from them. Runs before validate(), which checks the rest against that
// length.
void complete_alignment(Scenario& s, const Validator& v) {
  TrackSpec& tr = s.track;
  if (tr.alignment.empty()) return;
  using dim::length;
  double total = 0;
  for (std::size_t i = 0; i < tr.alignment.size(); ++i) {
    const AlignmentSegmentSpec& a = tr.alignment[i];
    const std::string p = item_path("track.alignment", i);
    if (a.type != "straight" && a.type != "transition" && a.type != "curve")
      v.fail_at(p + ".type", "'" + a.type + "' is not a segment type (expected straight, transition or curve)");
    v.positive(p + ".length", a.length, length);
    if (a.type == "curve") {
      v.positive(p + ".radius", a.radius, length);
      if (a.direction != "left" && a.direction != "right")
        v.fail_at(p + ".direction", "'" + a.direction + "' is not a direction (expected left or right)");
      v.range(p + ".cant", a.cant, length, 0.0, false, alignment::kMaxCant, false);
    } else {
      if (a.radius != 0) v.fail_at(p + ".radius", "a " + a.type + " has no radius (only a curve has)");
      if (a.cant != 0)
        v.fail_at(p + ".cant", "a " + a.type + " has no cant of its own (a transition ramps its neighbours')");
    }
    total += a.length;
  }
  try {
    alignment::Alignment check(alignment::segments_of(tr.alignment));
  } catch (const alignment::AlignmentError& e) {
    const std::string p = item_path("track.alignment", std::size_t(e.index));
    const std::string what = e.what();
    v.fail_at(p, what.substr(what.find(": ") + 2));
  }
  if (v.present("track.length") && std::abs(tr.length - total) > 1e-9 * total)
    v.out_of_range("track.length", tr.length, length,
                   "length = " + format_bound(total, length) + ", the alignment's, or no length");
  tr.length = total;
}

// Cameras placed by station (coordinates: track) become world points:
// the resolved scenario gives the eye and target the renderer uses.
void complete_cameras(Scenario& s, const Validator& v) {
  std::optional<alignment::Alignment> line;  // laid once, for the first camera that needs it
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    CameraSpec& c = s.cameras[i];
    const std::string p = item_path("cameras", i);
    if (c.coordinates == "world") continue;
    if (c.coordinates != "track") {
      v.fail_at(p + ".coordinates", "'" + c.coordinates + "' is not a coordinate system (expected world or track)");
      continue;
    }
    if (!c.follow.empty()) {
      v.fail_at(p + ".coordinates", "track coordinates place a fixed camera (expected world with follow: "
                                    "the points are offsets from the body)");
      continue;
    }
    // A straight track's frame is the world's.
    if (!line)
      line = s.track.alignment.empty() ? alignment::Alignment::straight(std::max(s.track.length, 1.0))
                                       : alignment::Alignment(alignment::segments_of(s.track.alignment));
    for (PointSpec* q : {&c.position, &c.look_at}) {
      const alignment::Frame f = line->at(q->x);
      const Eigen::Vector3d w = f.origin + f.axes * Eigen::Vector3d(0, q->y, q->z);
      *q = {w.x(), w.y(), w.z()};
    }
    c.coordinates = "world";
  }
}

// Fills what the loader derives: filter names, the CFC order. Runs before
// validate() so that the resolved scenario names every filter.
void complete_filters(Scenario& s, const Validator& v) {
  for (std::size_t i = 0; i < s.filters.size(); ++i) {
    FilterSpec& f = s.filters[i];
    const std::string p = item_path("filters", i);
    if (f.butterworth.has_value() == f.cfc.has_value()) {
      v.fail_at(p, std::string(f.cfc ? "gives both butterworth and cfc" : "gives neither butterworth nor cfc") +
                       " (expected one of them: butterworth: 40 Hz, or cfc: 180)");
    }
    if (f.cfc) {
      if (!v.present(p + ".order")) f.order = 2;
      if (f.order != 2) {
        v.fail_at(p + ".order", std::to_string(f.order) +
                                    " is not the order of a CFC filter (expected 2 or no order: SAE "
                                    "J211-1 defines it as 2 poles per pass)");
      }
    }
    if (f.name.empty()) {
      f.name = f.butterworth ? "butterworth-" + format_number(*f.butterworth) + "Hz"
                             : "cfc-" + format_number(*f.cfc);
      if (!f.zero_phase) f.name += "-causal";
    }
  }
}

void check_instruments(const Scenario& s, const Validator& v, const ScenarioLimits& lim) {
  const SimulationSpec& sim = s.simulation;
  const double max_rate = 1.0 / sim.time_step;
  if (s.instrument_rate && !(*s.instrument_rate > 0 && *s.instrument_rate <= max_rate)) {
    v.out_of_range("instrument_rate", *s.instrument_rate, dim::frequency,
                   "0 Hz < instrument_rate <= 1/simulation.time_step = " +
                       format_bound(max_rate, dim::frequency));
  }
  const std::vector<std::string> bodies = followable_bodies(s);
  bool accelerometers = false;
  for (std::size_t i = 0; i < s.instruments.size(); ++i) {
    const InstrumentSpec& in = s.instruments[i];
    const std::string p = item_path("instruments", i);
    if (!is_output_name(in.name)) {
      v.fail_at(p + ".name", "'" + in.name +
                                 "' is not an instrument name (expected letters, digits, '_' and "
                                 "'-': it names columns of instruments.csv)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.instruments[j].name == in.name) {
        v.fail_at(p + ".name", "'" + in.name + "' is already the name of " +
                                   item_path("instruments", j) + " (expected each instrument name once)");
      }
    }
    if (in.type != "accelerometer" && in.type != "tracker") {
      v.fail_at(p + ".type", "'" + in.type + "' is not an instrument type (expected accelerometer or tracker)");
    }
    accelerometers = accelerometers || in.type == "accelerometer";
    if (std::find(bodies.begin(), bodies.end(), in.body) == bodies.end()) {
      std::string known;
      for (const std::string& b : bodies) {
        if (!known.empty()) known += ", ";
        known += b;
      }
      v.fail_at(p + ".body", "'" + in.body + "' is not a body of this vehicle (expected one of: " +
                                 known + ")");
    }
    for (const auto& [key, value] : {std::pair<const char*, double>{"x", in.point.x}, {"y", in.point.y},
                                     {"z", in.point.z}}) {
      v.range(p + ".point." + key, value, dim::length, -50.0, false, 50.0, false);
    }
  }

  const double fs = s.instrument_sample_rate();
  for (std::size_t i = 0; i < s.filters.size(); ++i) {
    const FilterSpec& f = s.filters[i];
    const std::string p = item_path("filters", i);
    if (!is_output_name(f.name)) {
      v.fail_at(p + ".name", "'" + f.name +
                                 "' is not a filter name (expected letters, digits, '_' and '-')");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.filters[j].name == f.name) {
        v.fail_at(p + ".name", "'" + f.name + "' is already the name of " + item_path("filters", j) +
                                   " (expected each filter name once)");
      }
    }
    if (f.butterworth) {
      if (f.order < 1 || f.order > 8) {
        v.fail_at(p + ".order", std::to_string(f.order) + " is out of range (expected 1 <= order <= 8)");
      }
      // Against the instruments' sample rate only where there is a signal to filter.
      if (accelerometers) {
        v.range(p + ".butterworth", *f.butterworth, dim::frequency, 0.0, true, fs / 2, true);
      } else {
        v.positive(p + ".butterworth", *f.butterworth, dim::frequency);
      }
    } else {
      v.positive(p + ".cfc", *f.cfc, dim::none);
      const double max_cfc = fs / (2 * kCfcDesignFactor);
      if (accelerometers && !(*f.cfc < max_cfc)) {
        v.out_of_range(p + ".cfc", *f.cfc, dim::none,
                       "cfc < instrument sample rate / (2 * 2.0775) = " +
                           format_bound(max_cfc, dim::none) + ": the SAE J211-1 design frequency "
                           "2.0775 cfc below the Nyquist frequency " + format_bound(fs / 2, dim::frequency));
      }
    }
  }

  if (!s.instruments.empty()) {
    const double steps = std::round(sim.duration / sim.time_step);
    const double rows = std::floor(steps / double(s.instrument_every())) + 1;
    if (!(rows <= double(lim.max_output_rows))) {
      std::string m = format_count(rows);
      m += " rows of instruments.csv, more than the limit of ";
      m += std::to_string(lim.max_output_rows);
      m += " (expected a lower instrument_rate or a shorter duration, or a higher limit: --max-rows)";
      v.fail_at(v.present("instrument_rate") ? "instrument_rate" : "simulation.duration", m);
    }
  }
}

// ---------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------

Scenario compile(const std::string& text, const std::string& display_name,
                 const std::string& base_dir, const std::string& source_path,
                 const std::vector<Override>& overrides, const ScenarioLimits& limits) {
  const Loc start{display_name, 1, 1};
  Tree root = parse_yaml(text, Source{display_name, 0}, "", start);
  for (const auto& o : overrides) apply_override(root, o);

  ReadContext ctx;
  std::error_code ec;
  ctx.base_dir = fs::absolute(fs::path(base_dir.empty() ? "." : base_dir), ec).lexically_normal();
  if (ec) ctx.base_dir = fs::path(base_dir);

  Scenario s;
  if (root.kind == Tree::Kind::null) {
    fail(root.loc, "", "the scenario is empty (expected " + mapping_expectation<Scenario>() + ")");
  }
  Reader::read_mapping(root, "", s, ctx);
  s.source_path = source_path;
  complete_filters(s, Validator(ctx));
  complete_alignment(s, Validator(ctx));
  complete_cameras(s, Validator(ctx));
  validate(s, ctx);
  check_profiles(s, Validator(ctx));
  check_limits(s, Validator(ctx), limits);
  check_cameras(s, Validator(ctx), limits);
  check_instruments(s, Validator(ctx), limits);
  return s;
}

}  // namespace

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw ScenarioError(kOverrideFile, 1, static_cast<int>(text.size()) + 1, text,
                        "missing '=' (expected key.path=value, e.g. vehicle.speed=40 km/h)");
  }
  Override o{text.substr(0, eq), text.substr(eq + 1)};
  parse_key_path(o.key_path);  // reports a bad key path now, with its column
  return o;
}

Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides,
                       const ScenarioLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, 0, "", "cannot open the file (expected a readable YAML file)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, 0, 0, "", "cannot read the file (expected a readable YAML file)");
  std::error_code ec;
  fs::path absolute = fs::absolute(fs::path(path), ec);
  if (ec) absolute = fs::path(path);
  absolute = absolute.lexically_normal();
  return compile(text.str(), path, absolute.parent_path().string(), absolute.string(), overrides,
                 limits);
}

Scenario load_scenario_text(const std::string& text, const std::string& display_name,
                            const std::string& base_dir, const std::vector<Override>& overrides,
                            const ScenarioLimits& limits) {
  return compile(text, display_name, base_dir, display_name, overrides, limits);
}

std::string resolved_scenario_yaml(const Scenario& scenario) {
  Writer w;
  w.out =
      "# Resolved scenario: every key, defaults included, in SI units.\n"
      "# Written by derail; loading it gives the same Scenario.\n";
  Scenario copy = scenario;
  serialize(w, copy);
  return w.out;
}

}  // namespace derail
