// Benchmark (not a test): the wagon running straight and the wagon
// derailing onto DCP Type 1 (wagon-52kmh-dcp1), 5 s simulated each at the
// scenario's time step (the default 0.5 ms), no output. Prints the
// real-time factor, steps per second and the time per pipeline stage, and
// the ratio of the two in the same run (this machine is shared: compare
// ratios, not absolute figures across runs). Single-threaded: one core.
// --track-scale instead runs the straight wagon for 2 s on tracks of 100 m
// to 2 km and prints build time and real-time factor per length (the track
// window keeps the per-step cost independent of the track's length).
// --train-scale runs trains of 1, 2, 5, 10 and 20 of the study's wagons
// (freight-10car-52kmh-dcp1 without device and DCP) for 2 s on a 320 m
// track and prints the wall time per simulated second against the cars.
// --duration sets the simulated time of the SCENARIO runs (default 5 s).
// --contact table|scan overrides the scenarios' contact.method, --set
// KEY=VALUE any key (as derail run --set: simulation.time_step=0.25 ms).
//   usage: derail_bench [SCENARIO...] [--repeat N] [--duration D] [--contact M] [--set K=V]... [--track-scale] [--train-scale]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "derail/scenario_load.hpp"
#include "derail/world.hpp"

namespace {

// Steps the world `steps` times; returns the time spent in each stage and
// (in `total`) the wall time of the whole loop [s].
derail::StepProfile run_steps(derail::World& world, long steps) {
  derail::StepProfile sum;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    world.step();
    const derail::StepProfile& p = world.last_step_profile();
    sum.wheel_rail += p.wheel_rail;
    sum.suspension += p.suspension;
    sum.impacts += p.impacts;
    sum.bullet += p.bullet;
    sum.read_state += p.read_state;
  }
  sum.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

// Runs the scenario `repeat` times; returns the median real-time factor.
double bench(const std::string& path, int repeat, const std::string& duration, const std::string& contact,
             const std::vector<derail::Override>& sets) {
  std::vector<derail::Override> overrides{{"simulation.duration", duration}};
  if (!contact.empty()) overrides.push_back({"contact.method", contact});
  overrides.insert(overrides.end(), sets.begin(), sets.end());
  const derail::Scenario sc = derail::load_scenario(path, overrides);
  std::printf("scenario %s, dt %.3f ms, %.1f s simulated, %d repeats, contact %s\n", sc.name.c_str(),
              sc.simulation.time_step * 1e3, sc.simulation.duration, repeat, sc.contact.method.c_str());
  std::vector<double> rtfs;
  for (int r = 0; r < repeat; ++r) {
    derail::World world(sc);
    const long steps = std::lround(sc.simulation.duration / sc.simulation.time_step);
    const derail::StepProfile sum = run_steps(world, steps);
    const double wall = sum.total;
    rtfs.push_back(world.time() / wall);
    if (r == 0 && sc.contact.method == "table")
      std::printf("wheel-rail contacts answered by the table: %.1f %%\n", 100 * world.contact_table_share());
    std::printf("run %d: wall %.3f s, real-time factor %.1f, %.0f steps/s, %.1f us/step "
                "(wheel-rail %.1f, suspension %.1f, impacts %.1f, bullet %.1f, state %.1f)\n",
                r + 1, wall, world.time() / wall, double(steps) / wall, 1e6 * wall / double(steps),
                1e6 * sum.wheel_rail / double(steps), 1e6 * sum.suspension / double(steps),
                1e6 * sum.impacts / double(steps), 1e6 * sum.bullet / double(steps),
                1e6 * sum.read_state / double(steps));
  }
  std::sort(rtfs.begin(), rtfs.end());
  std::printf("median real-time factor: %.1f\n", rtfs[rtfs.size() / 2]);
  return rtfs[rtfs.size() / 2];
}

// Build time and stepping real-time factor of the straight wagon (2 s) on
// tracks of several lengths, the median of `repeat` runs each.
void track_scale(int repeat) {
  const std::string path = DERAIL_SOURCE_DIR "/scenarios/wagon-52kmh-straight.yaml";
  derail::ScenarioLimits limits;
  double base = 0;
  std::printf("track length, build [s], real-time factor, vs 100 m\n");
  for (const char* length : {"100 m", "500 m", "1 km", "2 km"}) {
    const derail::Scenario sc = derail::load_scenario(
        path, {{"simulation.duration", "2 s"}, {"track.length", length}}, limits);
    std::vector<double> builds, rtfs;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      derail::World world(sc);
      const auto t1 = std::chrono::steady_clock::now();
      const long steps = std::lround(sc.simulation.duration / sc.simulation.time_step);
      for (long i = 0; i < steps; ++i) world.step();
      const auto t2 = std::chrono::steady_clock::now();
      builds.push_back(std::chrono::duration<double>(t1 - t0).count());
      rtfs.push_back(world.time() / std::chrono::duration<double>(t2 - t1).count());
    }
    std::sort(builds.begin(), builds.end());
    std::sort(rtfs.begin(), rtfs.end());
    const double rtf = rtfs[rtfs.size() / 2];
    if (base == 0) base = rtf;
    std::printf("%s, %.3f, %.1f, %.2f\n", length, builds[builds.size() / 2], rtf, rtf / base);
  }
}

// Wall time per simulated second of trains of several lengths running
// straight (2 s), the median of `repeat` runs each.
void train_scale(int repeat) {
  const std::string path = DERAIL_SOURCE_DIR "/scenarios/freight-10car-52kmh-dcp1.yaml";
  double base = 0;
  std::printf("cars, bodies, wall per simulated s [s], real-time factor, wall per car vs 1 car, "
              "per car and step [us]: wheel-rail, suspension, bullet\n");
  for (const int cars : {1, 2, 5, 10, 20}) {
    const derail::Scenario sc = derail::load_scenario(
        path, {{"simulation.duration", "2 s"}, {"train.cars[0].count", std::to_string(cars)},
               {"track.length", "320 m"}, {"vehicle.start_position", "270 m"},
               {"derailment_device", "null"}, {"containment", "[]"}, {"instruments", "[]"},
               {"expect", "null"}});
    std::vector<double> walls;
    size_t bodies = 0;
    derail::StepProfile sum;  // of the last repeat
    long steps = 0;
    for (int r = 0; r < repeat; ++r) {
      derail::World world(sc);
      bodies = world.bodies().size();
      steps = std::lround(sc.simulation.duration / sc.simulation.time_step);
      sum = run_steps(world, steps);
      walls.push_back(sum.total / world.time());
    }
    std::sort(walls.begin(), walls.end());
    const double wall = walls[walls.size() / 2];
    if (base == 0) base = wall;
    const double per = 1e6 / double(steps) / cars;
    std::printf("%d, %zu, %.3f, %.2f, %.2f, %.1f, %.1f, %.1f\n", cars, bodies, wall, 1 / wall,
                wall / (base * cars), sum.wheel_rail * per, sum.suspension * per, sum.bullet * per);
  }
}


int run(int argc, char** argv) {
  std::vector<std::string> paths;
  int repeat = 3;
  bool scale = false, trains = false;
  std::string duration = "5 s";
  std::string contact;  // the scenario's contact.method unless given
  std::vector<derail::Override> sets;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--duration") && i + 1 < argc) duration = argv[++i];
    else if (!std::strcmp(argv[i], "--contact") && i + 1 < argc) contact = argv[++i];
    else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) sets.push_back(derail::parse_override(argv[++i]));
    else if (!std::strcmp(argv[i], "--track-scale")) scale = true;
    else if (!std::strcmp(argv[i], "--train-scale")) trains = true;
    else paths.push_back(argv[i]);
  }
  if (scale || trains) {
    if (scale) track_scale(repeat);
    if (trains) train_scale(repeat);
    return 0;
  }
  if (paths.empty())
    paths = {DERAIL_SOURCE_DIR "/scenarios/wagon-52kmh-straight.yaml",
             DERAIL_SOURCE_DIR "/scenarios/wagon-52kmh-dcp1.yaml"};
  std::vector<double> rtf;
  for (const std::string& p : paths) rtf.push_back(bench(p, repeat, duration, contact, sets));
  for (size_t i = 1; i < rtf.size(); ++i)
    std::printf("real-time factor of %s / %s: %.2f\n", paths[i].c_str(), paths[0].c_str(), rtf[i] / rtf[0]);
  return 0;
}

}  // namespace

// Exit codes as derail's: 2 bad input, 3 the simulation became unstable (a
// run that did not complete has no real-time factor to give).
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const derail::ScenarioError& e) {
    std::fprintf(stderr, "derail_bench: %s\n", e.what());
    return 2;
  } catch (const derail::InstabilityError& e) {
    std::fprintf(stderr, "derail_bench: simulation became unstable: %s (shorten --duration)\n", e.what());
    return 3;
  }
}
