// Shared helpers for the core tests.
#pragma once

#include <stdlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "derail/scenario_load.hpp"
#include "derail/vehicle_layout.hpp"
#include "derail/world.hpp"

namespace derail::test {

inline std::string scenario_path(const std::string& file) {
  return std::string(DERAIL_SOURCE_DIR) + "/scenarios/" + file;
}

inline Scenario load(const std::string& file, const std::vector<Override>& overrides = {}) {
  return load_scenario(scenario_path(file), overrides);
}

// `overrides` and the configuration of the speed figures (README
// "Benchmark"): the contact table, the closed form and the station pairs.
inline std::vector<Override> fast_configuration(std::vector<Override> overrides = {}) {
  overrides.insert(overrides.end(), {{"contact.method", "table"},
                                     {"simulation.narrow_phase", "closed_form"},
                                     {"simulation.track_pairs", "station"}});
  return overrides;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Uniform draws from a seed (splitmix64): the same on every machine.
struct Uniform {
  std::uint64_t state;
  double operator()(double lo, double hi) {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * double(z >> 11) / double(1ull << 53);
  }
};

// A fresh directory under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "derail-test-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The largest relative gain of mechanical energy between 1 ms samples while
// stepping the world to `until`, and when it happened.
struct EnergyRise {
  double worst = 0;
  double time = 0;
};
inline EnergyRise worst_energy_rise(World& w, double until) {
  EnergyRise r;
  double previous = w.mechanical_energy();
  const long every = std::lround(1e-3 / w.time_step());
  while (w.time() < until - 1e-9) {
    w.step();
    if (w.step_count() % every) continue;
    const double e = w.mechanical_energy();
    if ((e - previous) / previous > r.worst) r.worst = (e - previous) / previous, r.time = w.time();
    previous = e;
  }
  return r;
}

// A run to its end (must-holds of the derailment scenarios): no 1 ms
// sample gains more than 1 % of the mechanical energy, and every body's
// state stays finite.
inline void expect_bounded_run(World& w, double until) {
  const EnergyRise rise = worst_energy_rise(w, until);
  EXPECT_LT(rise.worst, 0.01) << "at t = " << rise.time << " s";
  for (const BodyInfo& b : w.bodies()) {
    const BodyState st = w.state({int(&b - w.bodies().data())});
    EXPECT_TRUE(std::isfinite(st.position.norm()) && std::isfinite(st.velocity.norm())) << b.name;
  }
}

// Whether a wheel left its rail (a "derailment" event).
inline bool derailed(const World& w) {
  for (const Event& e : w.events())
    if (e.type == "derailment") return true;
  return false;
}

// ... and a wheel leaves its rail.
inline void expect_bounded_derailment(World& w, double until) {
  expect_bounded_run(w, until);
  EXPECT_TRUE(derailed(w));
}

// Each bogie's four wheels carry what rests on it within 2 %, and all
// wheels the vehicle's weight within 0.5 % (a train standing at rest).
inline void expect_wheels_carry_the_weight(const Scenario& s, const World& w) {
  const VehicleLayout l = layout_vehicle(s);
  double total = 0;
  const auto& contacts = w.wheel_contacts();
  const double g = s.simulation.gravity;
  for (size_t b = 0; b < l.bogies.size(); ++b) {
    const BogieLayout& bl = l.bogies[b];
    double bogie = 0;
    for (size_t k = 2 * b; k < 2 * b + 2; ++k)
      for (const WheelContact& c : contacts[k].wheel) bogie += c.vertical_force;
    const double expected = (bl.carried_mass + bl.spec->frame.mass + 2 * s.vehicle.wheelset.mass) * g;
    EXPECT_NEAR(bogie, expected, 0.02 * expected) << bl.name;
    total += bogie;
  }
  EXPECT_NEAR(total, w.vehicle_weight(), 0.005 * w.vehicle_weight());
}

}  // namespace derail::test
