#include "derail/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "derail/json.hpp"
#include "derail/parallel_for.hpp"
#include "derail/record.hpp"
#include "derail/run.hpp"
#include "derail/units.hpp"
#include "derail/world.hpp"

namespace derail {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Random numbers and hashes
// ---------------------------------------------------------------------------

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return double(next() >> 11) * 0x1.0p-53; }

double SplitMix64::normal() {
  // 1 - u lies in (0, 1]: the log is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

// ---------------------------------------------------------------------------
// The sweep file
// ---------------------------------------------------------------------------

// Cases beyond this are surely a typo (a step of 1 mm/h).
constexpr std::size_t kMaxCases = 100'000;
// Overrides over all cases (cases x (set: keys + parameters)): each case holds
// its own, some 400 bytes each with their sources, so this bounds the
// expansion at ~400 MB (measured: 990 000 take 385 MB).
constexpr std::size_t kMaxCaseOverrides = 1'000'000;

// A count for a message. Counts are computed in floating point, so that an
// absurd one (a step of 1e-300 m) is refused, not overflowed.
std::string count_text(double n) {
  if (!std::isfinite(n)) return "more than 1e308";
  char buf[32];
  std::snprintf(buf, sizeof buf, n < 1e15 ? "%.0f" : "%.3g", std::floor(n));
  return buf;
}

struct SweepReader {
  std::string file;

  SweepSource at(const YAML::Node& n, const std::string& key) const {
    return {file, n.Mark().line + 1, n.Mark().column + 1, key};
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    throw ScenarioError(file, n.Mark().line + 1, n.Mark().column + 1, key, what);
  }
  // A mapping whose keys are all in `allowed`, each at most once.
  void keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) const {
    std::vector<std::string> seen;
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      const std::string p = path.empty() ? k : path + "." + k;
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, p, "unknown key (expected one of: " + list + ")");
      }
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) fail(kv.first, p, "duplicate key");
      seen.push_back(k);
    }
  }
  std::string scalar(const YAML::Node& n, const std::string& key, const std::string& expected) const {
    if (!n.IsScalar()) fail(n, key, "is not a scalar (expected " + expected + ")");
    return n.Scalar();
  }
  // A range or random value, converted to SI here, without knowing the key.
  Quantity quantity(const YAML::Node& n, const std::string& key) const {
    const std::string s = scalar(n, key, "a number with its unit");
    std::string error;
    const auto q = parse_quantity(s, &error);
    if (!q) fail(n, key, error);
    // "g" alone is the gram, or standard gravity where an acceleration is
    // expected (units.hpp); not knowing the key, refuse it rather than guess.
    if (q->dimension == dim::mass && unit_of(s) == "g")
      fail(n, key, "'" + s + "': unit 'g' is the gram or standard gravity, ambiguous in a range or random "
                   "value (expected kg for a mass, m/s^2 for an acceleration)");
    return *q;
  }
  // The unit part of "<number> <unit>" ("2.5e3 g" -> "g").
  static std::string unit_of(const std::string& s) {
    std::size_t i = s.find_first_not_of(" \t+-");
    if (i == std::string::npos) return "";
    double v = 0;
    const char* end = std::from_chars(s.data() + i, s.data() + s.size(), v).ptr;
    const std::size_t u = s.find_first_not_of(" \t", std::size_t(end - s.data()));
    const std::size_t last = s.find_last_not_of(" \t");
    return u == std::string::npos ? "" : s.substr(u, last + 1 - u);
  }
  double number(const YAML::Node& n, const std::string& key, const std::string& expected) const {
    const std::string s = scalar(n, key, expected);
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
      fail(n, key, "'" + s + "' is not a number (expected " + expected + ")");
    return v;
  }
  long integer(const YAML::Node& n, const std::string& key, long lo, long hi) const {
    const std::string s = scalar(n, key, "an integer");
    long v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
      fail(n, key, "'" + s + "' is not an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
    return v;
  }
  // A weight: finite and >= 0.
  double weight(const YAML::Node& n, const std::string& key) const {
    const double w = number(n, key, "a weight >= 0");
    if (w < 0) fail(n, key, "is negative (expected a weight >= 0)");
    return w;
  }
};

std::string si_text(double v, const std::string& unit) {
  std::string s;
  append_number(s, v);
  return unit.empty() ? s : s + " " + unit;
}

// An override key path, checked as --set would, its errors at the key.
void check_key_path(const SweepReader& r, const YAML::Node& key_node, const std::string& path) {
  try {
    parse_override(key_node.Scalar() + "=");
  } catch (const ScenarioError& e) {
    r.fail(key_node, path, e.message());
  }
}

// The two values of uniform: [lo, hi] or normal: [mean, sd], in SI and of one dimension.
void read_pair(const SweepReader& r, const YAML::Node& n, const std::string& path, SweepParameter& p) {
  if (!n.IsSequence() || n.size() != 2) r.fail(n, path, "is not a pair (expected [a, b])");
  const Quantity a = r.quantity(n[0], path + "[0]");
  const Quantity b = r.quantity(n[1], path + "[1]");
  if (!(a.dimension == b.dimension))
    r.fail(n[1], path + "[1]", "is " + dimension_noun(b.dimension) + " (expected " +
                                   dimension_noun(a.dimension) + ", as [0])");
  p.a = a.value, p.b = b.value, p.unit = si_unit(a.dimension);
  if (p.kind == "uniform" && !(a.value < b.value))
    r.fail(n, path, "is empty (expected [lo, hi] with lo < hi)");
  if (p.kind == "normal" && !(b.value > 0)) r.fail(n[1], path + "[1]", "is not positive (expected a standard deviation > 0)");
}

SweepParameter read_parameter(const SweepReader& r, const YAML::Node& key_node, const YAML::Node& n) {
  SweepParameter p;
  p.key = key_node.Scalar();
  const std::string path = "parameters." + p.key;
  p.source = r.at(key_node, path);
  check_key_path(r, key_node, path);
  auto read_values = [&](const YAML::Node& list, const std::string& lp) {
    if (!list.IsSequence() || list.size() == 0) r.fail(list, lp, "is not a list of values (expected [v1, v2, ...])");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string ip = lp + "[" + std::to_string(i) + "]";
      p.values.push_back(r.scalar(list[i], ip, "a value, e.g. 40 km/h"));
      p.value_sources.push_back(r.at(list[i], ip));
    }
  };
  const std::string expected =
      " (expected a list [v1, v2], {values: [...], weights: [...]}, {from: a, to: b, step: s}, "
      "{uniform: [lo, hi]} or {normal: [mean, sd]})";
  if (n.IsSequence()) {
    p.kind = "values";
    read_values(n, path);
    return p;
  }
  if (!n.IsMap()) r.fail(n, path, "is not a list or a mapping" + expected);
  r.keys(n, path, {"values", "weights", "from", "to", "step", "uniform", "normal"});
  if (n["values"]) {
    r.keys(n, path, {"values", "weights"});
    p.kind = "values";
    read_values(n["values"], path + ".values");
    if (const YAML::Node w = n["weights"]) {
      if (!w.IsSequence() || w.size() != p.values.size())
        r.fail(w, path + ".weights", "is not a list of " + std::to_string(p.values.size()) +
                                         " weights (expected one per value)");
      for (std::size_t i = 0; i < w.size(); ++i)
        p.weights.push_back(r.weight(w[i], path + ".weights[" + std::to_string(i) + "]"));
    }
  } else if (n["from"] || n["to"] || n["step"]) {
    r.keys(n, path, {"from", "to", "step"});
    for (const char* k : {"from", "to", "step"})
      if (!n[k]) r.fail(n, path, std::string("missing key '") + k + "' (expected {from: a, to: b, step: s})");
    const Quantity from = r.quantity(n["from"], path + ".from");
    const Quantity to = r.quantity(n["to"], path + ".to");
    const Quantity step = r.quantity(n["step"], path + ".step");
    for (const auto& [q, k] : {std::pair{to, "to"}, std::pair{step, "step"}})
      if (!(q.dimension == from.dimension))
        r.fail(n[k], path + "." + k, "is " + dimension_noun(q.dimension) + " (expected " +
                                         dimension_noun(from.dimension) + ", as from)");
    if (!(step.value > 0)) r.fail(n["step"], path + ".step", "is not positive (expected a step > 0)");
    if (to.value < from.value) r.fail(n["to"], path + ".to", "is below from (expected to >= from)");
    // The last value is `to` itself when the steps reach it (to rounding).
    const double count = std::floor((to.value - from.value) / step.value * (1 + 1e-12) + 1e-9) + 1;
    if (!(count <= double(kMaxCases)))
      r.fail(n["step"], path + ".step", "gives " + count_text(count) + " values (expected at most " +
                                           std::to_string(kMaxCases) + ")");
    p.kind = "range";
    p.unit = si_unit(from.dimension);
    for (long i = 0; i < long(count); ++i) {
      p.values.push_back(si_text(from.value + double(i) * step.value, p.unit));
      p.value_sources.push_back(r.at(n, path));
    }
  } else if (n["uniform"] || n["normal"]) {
    r.keys(n, path, {n["uniform"] ? "uniform" : "normal"});
    p.kind = n["uniform"] ? "uniform" : "normal";
    read_pair(r, n[p.kind], path + "." + p.kind, p);
  } else {
    r.fail(n, path, "has no values" + expected);
  }
  return p;
}

}  // namespace

SweepDefinition load_sweep_text(const std::string& text, const std::string& display_name,
                                const std::string& base_dir) {
  const SweepReader r{display_name};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(display_name, e.mark.line + 1, e.mark.column + 1, "", e.msg + " (expected YAML)");
  }
  SweepDefinition d;
  d.file = display_name;
  if (!root.IsMap())
    throw ScenarioError(display_name, 1, 1, "", "is not a mapping (expected a sweep: base:, parameters:, ...)");
  r.keys(root, "", {"name", "base", "set", "parameters", "samples", "seed", "weights", "envelopes"});
  for (const char* k : {"base", "parameters"})
    if (!root[k])
      throw ScenarioError(display_name, 1, 1, "", std::string("missing key '") + k +
                                                      "' (expected base: SCENARIO and parameters:)");
  d.name = root["name"] ? r.scalar(root["name"], "name", "a name") : fs::path(display_name).stem().string();
  d.base = r.scalar(root["base"], "base", "a scenario file, relative to the sweep file");
  d.base_source = r.at(root["base"], "base");
  d.base_path = (fs::path(base_dir) / d.base).lexically_normal().string();
  std::error_code ec;  // a name too long for the file system is "not a file", not an exception
  if (!fs::is_regular_file(d.base_path, ec))
    r.fail(root["base"], "base", "'" + d.base_path + "' is not a file (expected a scenario, relative to the sweep file)");

  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) r.fail(set, "set", "is not a mapping (expected key.path: value)");
    r.keys(set, "set", [&] {
      std::vector<std::string> all;
      for (const auto& kv : set) all.push_back(kv.first.Scalar());
      return all;
    }());
    for (const auto& kv : set) {
      const std::string path = "set." + kv.first.Scalar();
      check_key_path(r, kv.first, path);
      d.set.push_back({kv.first.Scalar(), r.scalar(kv.second, path, "a value, e.g. 2.5 s")});
      d.set_sources.push_back(r.at(kv.second, path));
      d.set_key_sources.push_back(r.at(kv.first, path));
    }
  }

  const YAML::Node params = root["parameters"];
  if (!params.IsMap() || params.size() == 0)
    r.fail(params, "parameters", "is not a mapping of key paths to values (expected e.g. vehicle.speed: [40 km/h, 52 km/h])");
  std::vector<std::string> names;
  double points = 1;  // of the grid so far: checked as it grows, before the values pile up
  for (const auto& kv : params) {
    const std::string path = "parameters." + kv.first.Scalar();
    if (std::find(names.begin(), names.end(), kv.first.Scalar()) != names.end()) r.fail(kv.first, path, "duplicate key");
    names.push_back(kv.first.Scalar());
    d.parameters.push_back(read_parameter(r, kv.first, kv.second));
    points *= double(std::max<std::size_t>(1, d.parameters.back().values.size()));
    if (points > double(kMaxCases))
      r.fail(kv.first, path, "makes " + count_text(points) + " cases with the parameters before it (expected at most " +
                                 std::to_string(kMaxCases) + ")");
  }
  const bool random = std::any_of(d.parameters.begin(), d.parameters.end(),
                                  [](const auto& p) { return p.kind == "uniform" || p.kind == "normal"; });
  if (const YAML::Node s = root["samples"]) {
    if (!random) r.fail(s, "samples", "is given but no parameter is random (expected uniform: or normal: parameters)");
    d.samples = r.integer(s, "samples", 1, long(kMaxCases));
  } else if (random) {
    r.fail(params, "parameters", "has random parameters but the sweep has no samples: (expected samples: N)");
  }
  if (const YAML::Node s = root["seed"]) {
    const std::string t = r.scalar(s, "seed", "an integer >= 0");
    const auto res = std::from_chars(t.data(), t.data() + t.size(), d.seed);
    if (res.ec != std::errc() || res.ptr != t.data() + t.size()) r.fail(s, "seed", "'" + t + "' is not an integer >= 0");
  }
  if (const YAML::Node e = root["envelopes"]) {
    if (!e.IsSequence() || e.size() == 0)
      r.fail(e, "envelopes", "is not a list of timeseries.csv columns (expected e.g. [wheelset_1.y])");
    for (std::size_t i = 0; i < e.size(); ++i) {
      const std::string path = "envelopes[" + std::to_string(i) + "]";
      d.envelopes.push_back(r.scalar(e[i], path, "a column name"));
      d.envelope_sources.push_back(r.at(e[i], path));
    }
  }

  // Expansion: the grid parameters in file order, the first slowest; the
  // Monte Carlo sample innermost. Every grid point sees the same samples.
  const std::size_t samples = d.samples > 0 ? std::size_t(d.samples) : 1;
  const double total = double(samples) * points;
  if (total > double(kMaxCases))
    r.fail(params, "parameters", "gives " + count_text(total) + " cases (expected at most " +
                                     std::to_string(kMaxCases) + ")");
  const double overrides = total * double(d.set.size() + d.parameters.size());
  if (overrides > double(kMaxCaseOverrides))
    r.fail(params, "parameters", "gives " + count_text(total) + " cases of " +
                                     std::to_string(d.set.size() + d.parameters.size()) + " overrides, " +
                                     count_text(overrides) + " in all (expected at most " +
                                     std::to_string(kMaxCaseOverrides) + ": fewer cases, set: keys or parameters)");
  // The draws, sample by sample, parameter by parameter in file order.
  SplitMix64 rng(d.seed);
  std::vector<std::vector<std::string>> draws(samples);
  for (std::size_t s = 0; s < samples && random; ++s)
    for (const auto& p : d.parameters) {
      if (p.kind == "uniform") draws[s].push_back(si_text(p.a + (p.b - p.a) * rng.uniform(), p.unit));
      if (p.kind == "normal") draws[s].push_back(si_text(p.a + p.b * rng.normal(), p.unit));
    }
  for (std::size_t k = 0; k < std::size_t(total); ++k) {
    SweepCase c;
    c.overrides = d.set;
    c.sources = d.set_sources;
    c.key_sources = d.set_key_sources;
    std::size_t grid = k / samples;
    c.value_of.assign(d.parameters.size(), -1);
    for (std::size_t i = d.parameters.size(); i-- > 0;) {
      const auto& p = d.parameters[i];
      if (p.values.empty()) continue;
      c.value_of[i] = int(grid % p.values.size());
      grid /= p.values.size();
    }
    std::size_t draw = 0;
    for (std::size_t i = 0; i < d.parameters.size(); ++i) {
      const auto& p = d.parameters[i];
      if (c.value_of[i] >= 0) {
        c.overrides.push_back({p.key, p.values[size_t(c.value_of[i])]});
        c.sources.push_back(p.value_sources[size_t(c.value_of[i])]);
        c.key_sources.push_back(p.source);
        if (!p.weights.empty()) c.weight *= p.weights[size_t(c.value_of[i])];
      } else {
        c.overrides.push_back({p.key, draws[k % samples][draw++]});
        c.sources.push_back(p.source);
        c.key_sources.push_back(p.source);
      }
    }
    d.cases.push_back(std::move(c));
  }
  if (const YAML::Node w = root["weights"]) {
    if (!w.IsSequence() || w.size() != d.cases.size())
      r.fail(w, "weights", "is not a list of " + std::to_string(d.cases.size()) +
                               " weights (expected one per case)");
    for (std::size_t k = 0; k < w.size(); ++k) d.cases[k].weight *= r.weight(w[k], "weights[" + std::to_string(k) + "]");
  }
  double sum = 0;
  for (const auto& c : d.cases) sum += c.weight;
  if (!(sum > 0)) r.fail(root["weights"] ? root["weights"] : params, root["weights"] ? "weights" : "parameters",
                         "every case has weight 0 (expected some weight > 0)");
  return d;
}

SweepDefinition load_sweep(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, 0, "", "cannot open the file (expected a readable sweep file)");
  std::ostringstream text;
  text << in.rdbuf();
  return load_sweep_text(text.str(), path, fs::path(path).parent_path().string());
}

// ---------------------------------------------------------------------------
// The plan
// ---------------------------------------------------------------------------

namespace {

// A YAML double-quoted scalar that reads back as s: control characters
// escaped too (a raw line break would be read back as a space).
std::string yaml_quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", unsigned(u));
      out += buf;
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number_text(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

double parse_double(const std::string& s, const std::string& where) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw std::invalid_argument(where + ": '" + s + "' is not a number");
  return v;
}

// The value at an override key path in a resolved scenario: its SI number
// ("14.4 m/s" -> "14.4"), the text of a non-numeric scalar, a mapping or
// sequence in YAML flow style ("{length: 3 m, offset: 0.35 m}"), or "" when
// the key is absent.
std::string resolved_value(const YAML::Node& root, const std::string& key_path) {
  // (Node::reset rebinds; yaml-cpp's operator= would overwrite the node.)
  YAML::Node n;
  n.reset(root);
  std::size_t i = 0;
  while (i < key_path.size() && n) {
    if (key_path[i] == '.') ++i;
    if (key_path[i] == '[') {
      const std::size_t end = key_path.find(']', i);
      const std::size_t index = std::stoul(key_path.substr(i + 1, end - i - 1));
      if (!n.IsSequence() || index >= n.size()) return "";
      n.reset(n[index]);
      i = end + 1;
    } else {
      const std::size_t end = key_path.find_first_of(".[", i);
      const std::string name = key_path.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (!n.IsMap()) return "";
      n.reset(n[name]);
      i = end == std::string::npos ? key_path.size() : end;
    }
  }
  if (!n) return "";
  if (n.IsMap() || n.IsSequence()) {
    YAML::Emitter e;
    e.SetMapFormat(YAML::Flow);
    e.SetSeqFormat(YAML::Flow);
    e << n;
    return e.c_str();
  }
  if (!n.IsScalar()) return "";
  const std::string s = n.Scalar();
  const std::string first = s.substr(0, s.find(' '));
  double v = 0;
  const auto r = std::from_chars(first.data(), first.data() + first.size(), v);
  return r.ec == std::errc() && r.ptr == first.data() + first.size() ? first : s;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Case k's scenario: the base with the case's overrides. An override's own
// error is reported at its value in the sweep file (or at its key, for an
// error in the key path: "--set" columns count in key=value); any other at
// the base scenario, with the case's overrides.
Scenario load_scenario_for_case(const SweepDefinition& def, std::size_t k, const ScenarioLimits& limits) {
  const SweepCase& c = def.cases[k];
  try {
    return load_scenario(def.base_path, c.overrides, limits);
  } catch (const ScenarioError& e) {
    if (e.file() == "--set")
      for (std::size_t i = 0; i < c.overrides.size(); ++i) {
        const std::string& key = c.overrides[i].key_path;
        const std::string& at = e.key_path();
        if (at == key || at.starts_with(key + ".") || at.starts_with(key + "[")) {
          const SweepSource& s = e.column() <= int(key.size()) ? c.key_sources[i] : c.sources[i];
          throw ScenarioError(s.file, s.line, s.column, s.key,
                              e.message() + " (sweep case " + std::to_string(k) + ")");
        }
      }
    std::string sets;
    for (const auto& o : c.overrides) sets += " " + o.key_path + "=" + o.value;
    throw ScenarioError(e.file(), e.line(), e.column(), e.key_path(),
                        e.message() + " (sweep case " + std::to_string(k) + ":" + sets + ")");
  }
}

// The columns of timeseries.csv for a scenario (built, not run).
std::vector<std::string> timeseries_columns(const Scenario& sc) {
  World world(sc);
  std::ostringstream out;
  TimeSeriesRecorder recorder(sc, world, out);
  const std::string h = out.str();
  return split_csv(h.substr(0, h.find('\n')));
}

}  // namespace

std::string plan_yaml(const SweepPlan& plan) {
  std::string out = "# derail sweep plan: what this directory's outputs depend on (docs/sweeps.md).\n";
  out += "# Written by derail sweep; resuming compares it, sweep-merge reads it.\n";
  out += "format: 1\nname: " + yaml_quote(plan.name) + "\nbase: " + yaml_quote(plan.base) + "\n";
  auto list = [&out](const char* key, const std::vector<std::string>& v) {
    out += std::string(key) + ": [";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + yaml_quote(v[i]);
    out += "]\n";
  };
  list("parameters", plan.parameters);
  list("envelopes", plan.envelopes);
  out += "cases:\n";
  for (const auto& c : plan.cases) {
    out += "  - {weight: " + number_text(c.weight) + ", scenario: " + c.scenario_hash + ", values: [";
    for (std::size_t i = 0; i < c.values.size(); ++i) out += (i ? ", " : "") + yaml_quote(c.values[i]);
    out += "]}\n";
  }
  return out;
}

SweepPlan parse_plan(const std::string& text, const std::string& file) {
  SweepPlan p;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap() || !root["format"] || root["format"].as<int>() != 1)
      throw std::invalid_argument(file + ": not a derail sweep plan (expected format: 1)");
    p.name = root["name"].as<std::string>();
    p.base = root["base"].as<std::string>();
    p.parameters = root["parameters"].as<std::vector<std::string>>();
    p.envelopes = root["envelopes"].as<std::vector<std::string>>();
    for (const auto& c : root["cases"]) {
      SweepPlan::Case pc;
      pc.weight = parse_double(c["weight"].Scalar(), file);
      pc.scenario_hash = c["scenario"].as<std::string>();
      pc.values = c["values"].as<std::vector<std::string>>();
      if (pc.values.size() != p.parameters.size())
        throw std::invalid_argument(file + ": a case with " + std::to_string(pc.values.size()) +
                                    " values (expected one per parameter)");
      p.cases.push_back(std::move(pc));
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file + ": not a derail sweep plan (" + e.msg + ")");
  }
  if (p.cases.empty()) throw std::invalid_argument(file + ": a sweep plan without cases");
  return p;
}

PreparedSweep prepare_sweep(const SweepDefinition& def, const ScenarioLimits& limits, int jobs) {
  PreparedSweep out;
  out.definition = def;
  out.plan.name = def.name;
  out.plan.base = def.base;
  for (const auto& p : def.parameters) out.plan.parameters.push_back(p.key);
  // Each case loaded on the pool (loading is some 20 ms for the wagon); the
  // error reported is the first case's, as a serial loop would give.
  const std::size_t n = def.cases.size();
  std::vector<std::optional<Scenario>> scenarios(n);
  std::vector<std::exception_ptr> errors(n);
  out.plan.cases.resize(n);
  parallel_for(n, jobs, [&](std::size_t k) {
    const SweepCase& c = def.cases[k];
    try {
      scenarios[k] = load_scenario_for_case(def, k, limits);
    } catch (const ScenarioError&) {
      errors[k] = std::current_exception();
      return;
    }
    const std::string resolved = resolved_scenario_yaml(*scenarios[k]);
    SweepPlan::Case& pc = out.plan.cases[k];
    pc.weight = c.weight;
    pc.scenario_hash = fnv1a_hex(resolved);
    const YAML::Node root = YAML::Load(resolved);
    for (const auto& p : def.parameters) pc.values.push_back(resolved_value(root, p.key));
  }, [] { return true; });
  for (std::size_t k = 0; k < n; ++k) {
    if (errors[k]) std::rethrow_exception(errors[k]);
    out.scenarios.push_back(std::move(*scenarios[k]));
  }
  // The envelope columns must exist; by default every wheelset's y and every DCP wall's force.
  const std::vector<std::string> cols = timeseries_columns(out.scenarios.front());
  if (def.envelopes.empty()) {
    for (const std::string& c : cols)
      if ((c.starts_with("wheelset_") && c.ends_with(".y") && std::count(c.begin(), c.end(), '.') == 1) ||
          (c.starts_with("dcp_") && c.ends_with(".force")))
        out.plan.envelopes.push_back(c);
  } else {
    for (std::size_t i = 0; i < def.envelopes.size(); ++i) {
      const std::string& e = def.envelopes[i];
      if (e == "time" || std::find(cols.begin(), cols.end(), e) == cols.end()) {
        const SweepSource& s = def.envelope_sources[i];
        throw ScenarioError(s.file, s.line, s.column, s.key,
                            "'" + e + "' is not a column of the base scenario's timeseries.csv (expected e.g. " +
                                cols[1] + ", docs/outputs.md)");
      }
      out.plan.envelopes.push_back(e);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------
// Case directories
// ---------------------------------------------------------------------------

std::string case_dir_name(std::size_t k, std::size_t n) {
  const int width = std::max<int>(4, int(std::to_string(n > 0 ? n - 1 : 0).size()));
  std::string s = std::to_string(k);
  return "cases/" + std::string(std::size_t(std::max(0, width - int(s.size()))), '0') + s;
}

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_whole(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

// The status of a finished run's summary.json, "" when there is none.
std::string case_status(const fs::path& dir) {
  const std::string text = read_text(dir / "summary.json");
  if (text.empty()) return "";
  try {
    return YAML::Load(text)["status"].as<std::string>();
  } catch (const YAML::Exception&) {
    return "";
  }
}

// The sweep's own files in DIR (besides cases/ and plots/).
const std::vector<std::string>& sweep_files() {
  static const std::vector<std::string> f = {"sweep.plan.yaml", "cases.csv", "envelope.csv", "timing.csv",
                                             "sweep.json"};
  return f;
}

}  // namespace

bool case_is_complete(const std::string& case_dir, const std::string& scenario_hash) {
  const fs::path dir(case_dir);
  const std::string s = case_status(dir);
  return (s == "completed" || s == "unstable") &&
         fnv1a_hex(read_text(dir / "scenario.resolved.yaml")) == scenario_hash;
}

// ---------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------

SweepRunResult run_sweep(const PreparedSweep& sw, const SweepRunOptions& o) {
  const fs::path dir(o.out_dir);
  const std::string plan = plan_yaml(sw.plan);
  std::error_code ec;
  // The directory: new, the same plan's (resume), or refused.
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir)) throw OutputError(o.out_dir + ": exists and is not a directory");
    const bool ours = fs::exists(dir / "sweep.plan.yaml");
    if (o.force) {
      for (const std::string& f : sweep_files()) fs::remove(dir / f, ec), fs::remove(dir / (f + ".partial"), ec);
      fs::remove_all(dir / "cases", ec);
      fs::remove_all(dir / "plots", ec);
    } else if (ours && read_text(dir / "sweep.plan.yaml") != plan) {
      throw OutputError(o.out_dir + ": made by a different sweep (its sweep.plan.yaml differs from this "
                        "sweep's; use another --out, or --force to start it over)");
    } else if (!ours && !fs::is_empty(dir)) {
      throw OutputError(o.out_dir + ": exists and is not a sweep directory (use --force to write into it)");
    }
  }
  fs::create_directories(dir / "cases", ec);
  if (ec) throw OutputError(o.out_dir + ": cannot create directory: " + ec.message());
  if (read_text(dir / "sweep.plan.yaml") != plan) write_whole(dir / "sweep.plan.yaml", plan);
  // Outputs of an earlier, complete run are replaced when this one completes.
  for (const std::string& f : sweep_files())
    if (f != "sweep.plan.yaml") fs::remove(dir / f, ec);

  const std::size_t n = sw.scenarios.size();
  SweepRunResult res;
  std::vector<std::size_t> todo;
  std::mutex mu;
  SweepCaseEvent ev;
  for (std::size_t k = 0; k < n; ++k)
    if (o.shard.has(k)) ++ev.total;
  for (std::size_t k = 0; k < n; ++k) {
    if (!o.shard.has(k)) continue;
    if (case_is_complete((dir / case_dir_name(k, n)).string(), sw.plan.cases[k].scenario_hash)) {
      ++res.skipped;
      ev.index = k, ev.skipped = true, ev.status = case_status(dir / case_dir_name(k, n)), ++ev.done;
      if (o.on_case) o.on_case(ev);
    } else {
      todo.push_back(k);
    }
  }

  // The pool: each worker takes the next case; every case has its own World.
  std::atomic<bool> failed{false};
  std::string error;
  const std::size_t runs = o.stop_after > 0 ? std::min(todo.size(), std::size_t(o.stop_after)) : todo.size();
  parallel_for(runs, o.jobs, [&](std::size_t i) {
    const std::size_t k = todo[i];
    RunOptions ro;
    ro.out_dir = (dir / case_dir_name(k, n)).string();
    ro.force = true;  // an interrupted earlier attempt's files are replaced
    ro.stop = o.stop;
    try {
      const RunResult r = run_scenario(sw.scenarios[k], ro);
      const std::lock_guard<std::mutex> lock(mu);
      if (r.status != "interrupted") {
        ++res.ran;
        ev.index = k, ev.skipped = false, ev.status = r.status, ev.wall_time = r.wall_time, ++ev.done;
        if (o.on_case) o.on_case(ev);
      }
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mu);
      if (!failed.exchange(true)) error = "case " + std::to_string(k) + ": " + e.what();
    }
  }, [&] { return !failed.load() && (o.stop == nullptr || o.stop->load() == 0); });
  if (failed) throw std::runtime_error(error);

  for (std::size_t k = 0; k < n; ++k)
    if (o.shard.has(k) && !case_is_complete((dir / case_dir_name(k, n)).string(), sw.plan.cases[k].scenario_hash)) ++res.remaining;
  if (res.complete()) res.rows = write_sweep_outputs(sw.plan, o.out_dir, o.shard, &res.files);
  return res;
}

// ---------------------------------------------------------------------------
// Outputs
// ---------------------------------------------------------------------------

namespace {


// A CSV cell: quoted when it holds a comma or a quote.
std::string cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Columns in the order first met, each row a map from column to text.
struct Columns {
  std::vector<std::string> names;
  void add(const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
};

// The running pointwise statistics of the envelope columns.
struct Envelope {
  std::vector<std::string> time;  // the grid, as written in timeseries.csv
  struct Point {
    double max = 0, min = 0, wsum = 0, wxsum = 0;
    long n = 0;
  };
  std::vector<std::vector<Point>> rows;  // [row][column]

  void add_case(const fs::path& ts_path, const std::vector<std::string>& cols, double w) {
    std::ifstream in(ts_path, std::ios::binary);
    std::string line;
    if (!in || !std::getline(in, line)) throw std::runtime_error(ts_path.string() + ": cannot read");
    const auto header = split_csv(line);
    std::vector<std::size_t> idx;
    for (const std::string& c : cols) {
      const auto it = std::find(header.begin(), header.end(), c);
      if (it == header.end()) throw std::runtime_error(ts_path.string() + ": no column " + c + " (an envelope)");
      idx.push_back(std::size_t(it - header.begin()));
    }
    // Only the cells wanted are cut out of each row (a wagon row has some 250).
    const std::size_t last = idx.empty() ? 0 : *std::max_element(idx.begin(), idx.end());
    std::vector<std::string> cells(last + 1);
    for (std::size_t r = 0; std::getline(in, line); ++r) {
      std::size_t start = 0;
      for (std::size_t c = 0; c <= last; ++c) {
        const std::size_t comma = line.find(',', start);
        if (comma == std::string::npos && c < last)
          throw std::runtime_error(ts_path.string() + ": row " + std::to_string(r + 2) + " is short");
        if (c == 0 || std::find(idx.begin(), idx.end(), c) != idx.end()) cells[c] = line.substr(start, comma - start);
        start = comma + 1;
      }
      if (r == time.size()) {
        time.push_back(cells[0]);
        rows.emplace_back(cols.size());
      } else if (time[r] != cells[0]) {
        throw std::runtime_error(ts_path.string() + ": row " + std::to_string(r + 2) + " at t = " + cells[0] +
                                 " (expected " + time[r] + ", the time grid of the other cases)");
      }
      for (std::size_t j = 0; j < idx.size(); ++j) {
        const double v = parse_double(cells[idx[j]], ts_path.string());
        Point& p = rows[r][j];
        p.max = p.n ? std::max(p.max, v) : v;
        p.min = p.n ? std::min(p.min, v) : v;
        p.wsum += w, p.wxsum += w * v, ++p.n;
      }
    }
  }

  std::string csv(const std::vector<std::string>& cols) const {
    std::string out = "time,cases";
    // (Appended piece by piece: GCC 12 warns falsely on chained + here, -Wrestrict.)
    for (const std::string& c : cols)
      for (const char* stat : {".max", ".min", ".mean"}) {
        out += ',';
        out += c;
        out += stat;
      }
    out += '\n';
    for (std::size_t r = 0; r < time.size(); ++r) {
      out += time[r] + "," + std::to_string(rows[r].empty() ? 0 : rows[r][0].n);
      for (const Point& p : rows[r]) {
        out += ',';
        append_number(out, p.max);
        out += ',';
        append_number(out, p.min);
        out += ',';
        if (p.wsum > 0) append_number(out, p.wxsum / p.wsum);
      }
      out += '\n';
    }
    return out;
  }
};

}  // namespace

std::vector<SweepRow> write_sweep_outputs(const SweepPlan& plan, const std::string& dir_name,
                                          const Shard& shard, std::vector<std::string>* files) {
  const fs::path dir(dir_name);
  const std::size_t n = plan.cases.size();
  Columns cols;  // the result columns after "contained"
  std::vector<std::map<std::string, std::string>> cells;
  std::vector<SweepRow> rows;
  Envelope env;
  std::string timing = "case,wall_time,steps,real_time_factor\n";
  for (std::size_t k = 0; k < n; ++k) {
    if (!shard.has(k)) continue;
    const std::string name = case_dir_name(k, n);
    const fs::path cd = dir / name;
    const YAML::Node s = YAML::Load(read_text(cd / "summary.json"));
    SweepRow row;
    row.index = k;
    row.values = plan.cases[k].values;
    row.status = s["status"].as<std::string>();
    row.contained = s["containment"]["contained"].as<bool>();
    std::map<std::string, std::string> c;
    // Lateral deviation: the largest over all points, then per point.
    cols.add("max_lateral_deviation");
    double best = -1;
    for (const auto& kv : s["lateral_deviation"]) {
      const std::string v = kv.second["value"].Scalar();
      cols.add("max_lateral_deviation." + kv.first.Scalar());
      c["max_lateral_deviation." + kv.first.Scalar()] = v;
      if (parse_double(v, name) > best) best = parse_double(v, name), c["max_lateral_deviation"] = v;
    }
    row.max_lateral_deviation = std::max(best, 0.0);
    // The DCP peak: the largest load cell's (empty without walls).
    cols.add("dcp_peak_force");
    for (const auto& cellnode : s["dcp_load_cells"]) {
      const std::string v = cellnode["peak_force"].Scalar();
      if (!row.has_dcp || parse_double(v, name) > row.dcp_peak_force) {
        row.dcp_peak_force = parse_double(v, name), row.has_dcp = true;
        c["dcp_peak_force"] = v;
      }
    }
    // The instruments' metrics: peak acceleration [g] per filter and axis, tracker max |y| [m].
    std::istringstream metrics(read_text(cd / "metrics.csv"));
    std::string line;
    std::getline(metrics, line);
    while (std::getline(metrics, line)) {
      const auto m = split_csv(line);  // instrument,kind,filter,axis,value,unit,time
      if (m.size() < 7) continue;
      const std::string col = m[1] == "peak_acceleration" ? m[0] + "." + m[2] + ".a" + m[3] : m[0] + ".max_y";
      cols.add(col);
      c[col] = m[4];
    }
    cells.push_back(std::move(c));
    rows.push_back(row);
    timing += std::to_string(k) + "," + s["wall_time"].Scalar() + "," + s["steps"].Scalar() + "," +
              s["real_time_factor"].Scalar() + "\n";
    // The envelope: completed runs only (an unstable one ends in nonsense).
    if (row.status == "completed") env.add_case(cd / "timeseries.csv", plan.envelopes, plan.cases[k].weight);
  }

  // cases.csv, sorted by case index (the loop's order). Cells are appended
  // one by one (GCC 12 warns falsely on "," + std::string temporaries, -Wrestrict).
  std::string csv = "case";
  const auto put = [&csv](const std::string& v) {
    csv += ',';
    csv += v;
  };
  for (const std::string& p : plan.parameters) put(p);
  for (const char* c : {"weight", "status", "contained"}) put(c);
  for (const std::string& c : cols.names) put(c);
  csv += ",dir\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    csv += std::to_string(rows[r].index);
    for (const std::string& v : rows[r].values) put(cell(v));
    put(number_text(plan.cases[rows[r].index].weight));
    put(rows[r].status);
    put(rows[r].contained ? "yes" : "no");
    for (const std::string& c : cols.names) {
      const auto it = cells[r].find(c);
      put(it == cells[r].end() ? std::string() : it->second);
    }
    put(case_dir_name(rows[r].index, n));
    csv += '\n';
  }

  // sweep.json: the summary (no wall times: equal sweeps give equal bytes).
  JsonWriter j;
  j.begin_object();
  j.value("sweep", plan.name).value("base", plan.base);
  j.value("cases", long(rows.size())).value("cases_in_sweep", long(n));
  if (shard.count > 1) j.value("shard", std::to_string(shard.index) + "/" + std::to_string(shard.count));
  j.begin_array("parameters");
  for (const std::string& p : plan.parameters) j.value("", p);
  j.end_array();
  long completed = 0, unstable = 0;
  j.begin_array("not_contained");
  for (const SweepRow& r : rows) {
    completed += r.status == "completed";
    unstable += r.status == "unstable";
    if (!r.contained) j.value("", long(r.index));
  }
  j.end_array();
  j.value("completed", completed).value("unstable", unstable);
  const auto worst = [&](const char* key, auto value, auto has) {
    const SweepRow* w = nullptr;
    for (const SweepRow& r : rows)
      if (has(r) && (w == nullptr || value(r) > value(*w))) w = &r;
    if (w == nullptr) return;
    j.begin_object(key).value("value", value(*w)).value("case", long(w->index));
    j.begin_object("at");
    for (std::size_t i = 0; i < plan.parameters.size(); ++i) j.value(plan.parameters[i], w->values[i]);
    j.end_object().end_object();
  };
  worst("max_lateral_deviation", [](const SweepRow& r) { return r.max_lateral_deviation; },
        [](const SweepRow&) { return true; });
  worst("dcp_peak_force", [](const SweepRow& r) { return r.dcp_peak_force; },
        [](const SweepRow& r) { return r.has_dcp; });
  j.begin_array("envelopes");
  for (const std::string& e : plan.envelopes) j.value("", e);
  j.end_array();
  j.value("plan", fnv1a_hex(plan_yaml(plan)));
  j.begin_array("files");
  for (const char* f : {"sweep.plan.yaml", "cases.csv", "envelope.csv", "timing.csv", "sweep.json"}) j.value("", f);
  j.end_array();
  j.end_object();

  write_whole(dir / "cases.csv", csv);
  write_whole(dir / "envelope.csv", env.csv(plan.envelopes));
  write_whole(dir / "timing.csv", timing);
  write_whole(dir / "sweep.json", j.str() + "\n");
  if (files) *files = {"sweep.plan.yaml", "cases.csv", "envelope.csv", "timing.csv", "sweep.json"};
  return rows;
}

// ---------------------------------------------------------------------------
// Merging shards
// ---------------------------------------------------------------------------

std::vector<SweepRow> merge_sweep(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                                  SweepPlan* plan_out, std::vector<std::string>* files) {
  if (shard_dirs.empty()) throw std::invalid_argument("sweep-merge needs one or more SHARD_DIRs");
  std::error_code ec;
  if (fs::exists(out_dir, ec)) throw OutputError(out_dir + ": output directory exists (expected a new directory)");
  // One plan, read from every shard.
  std::string text;
  for (const std::string& s : shard_dirs) {
    const std::string t = read_text(fs::path(s) / "sweep.plan.yaml");
    if (t.empty()) throw std::invalid_argument(s + ": no sweep.plan.yaml (expected the --out DIR of a derail sweep)");
    if (!text.empty() && t != text)
      throw std::invalid_argument(s + ": from a different sweep than " + shard_dirs.front() +
                                  " (their sweep.plan.yaml differ)");
    text = t;
  }
  const SweepPlan plan = parse_plan(text, shard_dirs.front() + "/sweep.plan.yaml");
  // Every case complete in some shard (the first that has it).
  const std::size_t n = plan.cases.size();
  std::vector<fs::path> from(n);
  std::string missing;
  for (std::size_t k = 0; k < n; ++k) {
    for (const std::string& s : shard_dirs)
      if (case_is_complete((fs::path(s) / case_dir_name(k, n)).string(), plan.cases[k].scenario_hash)) {
        from[k] = fs::path(s) / case_dir_name(k, n);
        break;
      }
    if (from[k].empty()) missing += (missing.empty() ? "" : " ") + std::to_string(k);
  }
  if (!missing.empty())
    throw std::invalid_argument("cases missing or incomplete in every shard: " + missing +
                                " (expected each case complete in one SHARD_DIR)");
  fs::create_directories(fs::path(out_dir) / "cases", ec);
  if (ec) throw OutputError(out_dir + ": cannot create directory: " + ec.message());
  write_whole(fs::path(out_dir) / "sweep.plan.yaml", text);
  for (std::size_t k = 0; k < n; ++k)
    fs::copy(from[k], fs::path(out_dir) / case_dir_name(k, n), fs::copy_options::recursive);
  if (plan_out) *plan_out = plan;
  return write_sweep_outputs(plan, out_dir, Shard{}, files);
}

}  // namespace derail
