// derail: the command line. Each subcommand is a thin layer over core/:
// load (validate) the scenario first, then act, so bad input writes nothing.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include <filesystem>
#include <memory>

#include "plot.hpp"
#include "validate.hpp"
#include "signals.hpp"
#include "sweep_cmd.hpp"
#include "derail/expect.hpp"
#include "derail/pose_log.hpp"
#include "derail/render.hpp"
#include "derail/parallel_for.hpp"
#include "derail/run.hpp"
#include "derail/scenario_load.hpp"
#include "derail/stability.hpp"
#include "derail/step_check.hpp"
#include "derail/units.hpp"

namespace {

// Exit codes (README): 0 ok, 1 internal/IO failure, 2 bad input, 3 unstable
// run, 128 + signal number for a run stopped by SIGINT (130) or SIGTERM (143).
constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kUnstable = 3, kExpectFailed = 4, kSignalBase = 128;

const char* kUsage = R"(usage: derail <command> [options]

commands:
  run SCENARIO --out DIR [--force] [--set KEY=VALUE]... [--quiet] [LIMITS] [RENDER]
        simulate the scenario; writes DIR/timeseries.csv, summary.json,
        scenario.resolved.yaml, the pose log (scene.json, poses.bin) and the
        scenario's camera frames DIR/frames/<camera>/NNNNNN.png.
        DIR must not exist unless --force is given.
        Ctrl-C (SIGINT) or SIGTERM stops at the next step and keeps the
        outputs so far (summary status "interrupted").
  render RUN_DIR [--camera NAME]... [--cameras FILE] [--set KEY=VALUE]... [RENDER]
        render a run's frames again from its pose log, without simulating:
        the cameras of RUN_DIR/scenario.resolved.yaml, or of the scenario
        FILE (--set edits them); writes RUN_DIR/frames/<camera>/.
  plot RUN_DIR [--out DIR]
        PNG time histories of a run with gnuplot (lateral displacement,
        X velocity and displacement, filtered accelerations, DCP force,
        coupler forces; on a curved track the alignment in plan and its
        curvature and cant);
        writes DIR (default RUN_DIR/plots)/<plot>.png, .csv and plots.gp.
  resolve SCENARIO [--set KEY=VALUE]... [LIMITS]
        validate the scenario and print it with every value in SI units.
  check SCENARIO... [--out DIR] [--set KEY=VALUE]... [LIMITS]
        run each scenario (no frames) and check its expect: limits; prints
        a table and exits 4 if any limit is not met. Outputs go to
        DIR/<scenario name>/ with --out, else to a temporary directory.
  validate --out DIR [--scenarios DIR] [--force]
        run the study's single-bogie test (as shipped, at half the time
        step, without clamps) and write DIR/validation.md comparing it with
        the study's figures, the runs in DIR/runs/ and plots in DIR/plots/.
        --scenarios: where bogie-27kmh-derail.yaml is (default: this
        source tree's scenarios/).
  stability SCENARIO --out DIR --from V --to V [--deceleration A] [--offset Y] [--force] [--set KEY=VALUE]... [--quiet]
        the nonlinear critical speed by a ramp-down (docs/stability.md):
        every wheelset started Y (default 5 mm) off centre at speed V, held
        there 3 s, then decelerated by A (default 1 m/s^2) to the --to speed;
        the critical speed is where the hunting dies out. Writes the run into
        DIR (no frames) with DIR/stability.csv and DIR/stability.png.
  step-check SCENARIO --out DIR [--halvings N] [--jobs J] [--force] [--set KEY=VALUE]... [--quiet] [LIMITS]
        run the scenario (no frames) at its time step and at N (default 2)
        successive halvings (J runs at once, default 1), into DIR/dt-<step>/,
        and compare what a design
        reads (contained, derailed, DCP struck, first wheel off, DCP design
        load, lateral deviation, every instrument peak): prints a table,
        writes DIR/step-check.csv, and exits 4 if the answer (contained,
        derailed, a DCP struck) differs between steps (docs/outputs.md,
        "Time-step check").
  sweep SWEEP --out DIR [--jobs N] [--shard I/N] [--force] [--no-plot] [--stop-after K] [--quiet]
        run every case of a parameter sweep (docs/sweeps.md), each in its own
        world, on N threads: DIR/cases/NNNN/ (a run each, no frames),
        cases.csv, envelope.csv, timing.csv, sweep.json and plots/. Re-running
        into the same DIR resumes (complete cases are skipped); --shard I/N
        (1-based) runs the cases with index % N == I - 1; --stop-after K
        starts at most K runs.
  sweep-merge OUT SHARD_DIR... [--no-plot] [--quiet]
        combine the shards of one sweep into OUT, as the unsharded sweep.
  help  this text
  version

--set KEY=VALUE overrides one scenario value, e.g. --set vehicle.speed="40 km/h".
LIMITS raise (or lower) the resource bounds of validation:
  --max-bodies N  bodies and track objects (default %BODIES%)
  --max-steps N   duration / time_step (default %STEPS%)
  --max-rows N    rows of timeseries.csv (default %ROWS%)
  --max-frames N  camera frames, all cameras (default %FRAMES%)
  --max-pixels N  camera pixels, all frames (default %PIXELS%)
RENDER options:
  --no-render     (run) write the pose log but no frames
  --camera NAME   only this camera (repeatable)
  --video         also an mp4 per camera, DIR/frames/<camera>.mp4 (ffmpeg, H.264)
  --video-rate F  playback frames per second of the videos (default 30)
  --msaa N        N samples per pixel of anti-aliasing (default 1: none)
  --gl osmesa|egl the OpenGL backend (default $DERAIL_GL, else %GL%)
exit codes: 0 ok, 1 failure, 2 bad input, 3 simulation became unstable,
  4 (check) an expect: limit not met, (step-check) the answer differs between
  steps, 130 stopped by SIGINT, 143 by SIGTERM.
)";

// The usage text with the default limits filled in.
std::string usage() {
  std::string text = kUsage;
  const derail::ScenarioLimits defaults;
  auto fill = [&text](const std::string& name, long value) {
    text.replace(text.find(name), name.size(), std::to_string(value));
  };
  fill("%BODIES%", defaults.max_bodies);
  fill("%STEPS%", defaults.max_steps);
  fill("%ROWS%", defaults.max_output_rows);
  fill("%FRAMES%", defaults.max_frames);
  fill("%PIXELS%", defaults.max_pixels);
  const std::string gl = derail::render::backend_name(derail::render::available_backends().front());
  text.replace(text.find("%GL%"), 4, gl);
  return text;
}

struct Args {
  std::string command;
  std::vector<std::string> positional;
  std::string out;
  std::string scenarios_dir = DERAIL_SCENARIO_DIR;  // --scenarios (validate)
  bool force = false;
  bool quiet = false;
  std::vector<derail::Override> overrides;
  derail::ScenarioLimits limits;
  // Rendering.
  bool no_render = false;
  bool video = false;
  double video_rate = 30;
  std::vector<std::string> cameras;  // --camera: only these
  std::string cameras_file;          // --cameras: a scenario whose cameras to use
  std::string gl;                    // --gl
  int msaa = 1;                      // --msaa
  // Stability: the ramp-down's quantities, as written.
  std::string from, to, deceleration, offset;
  int halvings = 2;  // step-check
  int jobs = 1;      // step-check: runs at once
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Args parse_args(int argc, char** argv) {
  Args a;
  if (argc < 2) throw UsageError("missing command");
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(s + " needs a value");
      return argv[++i];
    };
    // A limit: a positive integer.
    auto count = [&]() -> long {
      const std::string v = next();
      long n = 0;
      const auto r = std::from_chars(v.data(), v.data() + v.size(), n);
      if (r.ec != std::errc() || r.ptr != v.data() + v.size() || n < 1)
        throw UsageError(s + " needs a positive integer, got '" + v + "'");
      return n;
    };
    if (s == "--out") a.out = next();
    else if (s == "--scenarios") a.scenarios_dir = next();
    else if (s == "--max-bodies") a.limits.max_bodies = count();
    else if (s == "--max-steps") a.limits.max_steps = count();
    else if (s == "--max-rows") a.limits.max_output_rows = count();
    else if (s == "--max-frames") a.limits.max_frames = count();
    else if (s == "--max-pixels") a.limits.max_pixels = count();
    else if (s == "--no-render") a.no_render = true;
    else if (s == "--video") a.video = true;
    else if (s == "--video-rate") a.video_rate = double(count());
    else if (s == "--msaa") a.msaa = int(std::min(count(), 16L));
    else if (s == "--camera") a.cameras.push_back(next());
    else if (s == "--cameras") a.cameras_file = next();
    else if (s == "--gl") {
      a.gl = next();
      try {
        derail::render::parse_backend(a.gl);
      } catch (const derail::render::RenderError& e) {
        throw UsageError(std::string("--gl: ") + e.what());
      }
    }
    else if (s == "--from") a.from = next();
    else if (s == "--to") a.to = next();
    else if (s == "--deceleration") a.deceleration = next();
    else if (s == "--offset") a.offset = next();
    else if (s == "--jobs") a.jobs = int(std::min(count(), 64L));
    else if (s == "--halvings") {
      a.halvings = int(count());
      if (a.halvings > 6) throw UsageError("--halvings: at most 6 (the last run's step is 1/64 of the scenario's)");
    }
    else if (s == "--force") a.force = true;
    else if (s == "--quiet") a.quiet = true;
    else if (s == "--set") a.overrides.push_back(derail::parse_override(next()));
    else if (s.rfind("--", 0) == 0) throw UsageError("unknown option " + s);
    else a.positional.push_back(s);
  }
  return a;
}

using derail_app::g_stop;
using derail_app::install_stop_handlers;

// Bad input found by the app itself (a camera name, a run directory): exit 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --- rendering (docs/rendering.md) -------------------------------------------

// Every camera of the scenario, or only those --camera names.
std::vector<derail::CameraSpec> pick_cameras(const std::vector<derail::CameraSpec>& all,
                                             const std::vector<std::string>& names,
                                             const std::string& source) {
  if (names.empty()) return all;
  std::vector<derail::CameraSpec> out;
  for (const std::string& n : names) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const auto& c) { return c.name == n; });
    if (it == all.end()) {
      std::string m = "--camera ";
      m += n;
      m += ": ";
      m += source;
      m += " has no such camera (expected one of:";
      for (const auto& c : all) {
        m += ' ';
        m += c.name;
      }
      if (all.empty()) m += " none";
      m += ")";
      throw InputError(m);
    }
    out.push_back(*it);
  }
  return out;
}

// A GL context and the recorder of the cameras' frames into out_dir.
struct Rendering {
  std::unique_ptr<derail::render::GlContext> gl;
  std::unique_ptr<derail::render::FrameRecorder> recorder;
};

std::unique_ptr<Rendering> start_rendering(const Args& a, std::vector<derail::CameraSpec> cameras,
                                           const std::string& out_dir, double duration) {
  namespace dr = derail::render;
  auto r = std::make_unique<Rendering>();
  r->gl = dr::create_gl_context(a.gl.empty() ? dr::default_backend() : dr::parse_backend(a.gl));
  dr::RecorderOptions ro;
  ro.out_dir = out_dir;
  ro.duration = duration;
  ro.video = a.video;
  ro.video_rate = a.video_rate;
  ro.render.mesh_dir = dr::default_mesh_dir();
  ro.render.samples = a.msaa;
  r->recorder = std::make_unique<dr::FrameRecorder>(*r->gl, std::move(cameras), ro);
  return r;
}

// One line per camera. A failed video is a failure (exit 1); its frames
// are written all the same.
int report_rendering(const Rendering& r, bool quiet) {
  const double wall = r.recorder->busy_seconds();
  int status = kOk;
  for (const auto& c : r.recorder->results()) {
    if (!quiet) {
      std::cout << "  frames/" << c.name << "/: " << c.frames << " frames " << c.width << "x"
                << c.height;
      if (!c.video.empty()) std::cout << ", video " << c.video;
      if (!c.note.empty()) std::cout << " (" << c.note << ")";
      std::cout << "\n";
    }
    if (!c.video_error.empty()) {
      std::cerr << "derail: --video: camera '" << c.name << "': " << c.video_error
                << "; its frames are written\n";
      status = kFailure;
    }
  }
  if (!quiet) {
    const long n = r.recorder->frames_written();
    std::cout << "  rendered " << n << " frames in " << std::fixed << std::setprecision(1) << wall
              << " s (" << (wall > 0 ? double(n) / wall : 0.0) << " frames/s)\n";
    std::cout.unsetf(std::ios::floatfield);
  }
  return status;
}

int cmd_run(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("run takes one SCENARIO");
  if (a.out.empty()) throw UsageError("run needs --out DIR");
  const derail::Scenario sc = derail::load_scenario(a.positional[0], a.overrides, a.limits);
  derail::RunOptions o;
  o.out_dir = a.out;
  o.force = a.force;
  o.progress = !a.quiet && isatty(STDERR_FILENO);
  o.stop = &g_stop;
  // The cameras render during the run; the GL context is made before
  // anything is written, so that a machine without one fails cleanly.
  // (No context at all when no camera has a frame in the run.)
  std::unique_ptr<Rendering> rendering;
  const std::vector<derail::CameraSpec> cameras =
      a.no_render ? std::vector<derail::CameraSpec>{}
                  : pick_cameras(sc.cameras, a.cameras, a.positional[0]);
  const bool any_frame = std::any_of(cameras.begin(), cameras.end(), [&](const auto& c) {
    return c.frame_count(sc.simulation.duration) > 0;
  });
  if (any_frame) {
    rendering = start_rendering(a, cameras, a.out, sc.simulation.duration);
    o.pose_observer = rendering->recorder.get();
  }
  install_stop_handlers();
  const derail::RunResult r = derail::run_scenario(sc, o);
  if (!a.quiet) derail::print_summary(std::cout, sc, r);
  const int render_status = rendering ? report_rendering(*rendering, a.quiet) : kOk;
  if (!rendering && !a.quiet)
    for (const auto& c : cameras)
      std::cout << "  frames/" << c.name << "/: no frames (the camera starts at " << c.start
                << " s, after the end of the run)\n";
  if (r.status == "unstable") {
    std::cerr << "derail: " << r.message << "\n";
    return kUnstable;
  }
  if (r.status == "interrupted") {
    std::cerr << "derail: " << r.message << "\n";
    return kSignalBase + g_stop.load();
  }
  return render_status;
}

// --from "450 km/h": a quantity of an option, or a usage error naming it.
double option_quantity(const std::string& option, const std::string& text, const derail::Dimension& d) {
  std::string error;
  const std::optional<double> v = derail::parse_quantity_as(text, d, &error);
  if (!v) throw UsageError(option + " '" + text + "': " + error);
  return *v;
}

int cmd_stability(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("stability takes one SCENARIO");
  if (a.out.empty()) throw UsageError("stability needs --out DIR");
  if (a.from.empty() || a.to.empty()) throw UsageError("stability needs --from V and --to V");
  derail::RampDown ramp;
  ramp.from = option_quantity("--from", a.from, derail::dim::velocity);
  ramp.to = option_quantity("--to", a.to, derail::dim::velocity);
  if (!a.deceleration.empty()) ramp.deceleration = option_quantity("--deceleration", a.deceleration, derail::dim::acceleration);
  if (!a.offset.empty()) ramp.offset = option_quantity("--offset", a.offset, derail::dim::length);
  if (!(ramp.to < ramp.from)) throw UsageError("--to must be below --from");
  if (!(ramp.to > 0)) throw UsageError("--to must be above 0 km/h");
  if (!(ramp.deceleration > 0)) throw UsageError("--deceleration must be above 0 m/s^2");
  const derail::Scenario base = derail::load_scenario(a.positional[0], a.overrides, a.limits);
  std::vector<derail::Override> overrides = a.overrides;
  for (const derail::Override& o : derail::ramp_down_overrides(base, ramp)) overrides.push_back(o);
  const derail::Scenario sc = derail::load_scenario(a.positional[0], overrides, a.limits);
  derail::RunOptions o;
  o.out_dir = a.out;
  o.force = a.force;
  o.progress = !a.quiet && isatty(STDERR_FILENO);
  o.stop = &g_stop;
  install_stop_handlers();
  const derail::RunResult r = derail::run_scenario(sc, o);
  if (r.status != "completed") {
    std::cerr << "derail: " << r.message << "\n";
    return r.status == "unstable" ? kUnstable : kSignalBase + g_stop.load();
  }
  const derail::RunningStability& st = r.stability;
  std::string csv = "speed_kmh,amplitude_mm,leading_mm\n";
  for (const derail::AmplitudeBin& b : st.amplitude) {
    derail::append_number(csv, b.speed * 3.6);
    csv += ',';
    derail::append_number(csv, b.amplitude * 1e3);
    csv += ',';
    derail::append_number(csv, b.leading * 1e3);
    csv += '\n';
  }
  const std::filesystem::path dir(a.out);
  {
    std::ofstream f(dir / "stability.csv", std::ios::binary);
    f << csv;
    if (!f.flush()) throw std::runtime_error("cannot write " + (dir / "stability.csv").string());
  }
  const double critical_kmh = st.ramp == "found" ? st.critical_speed * 3.6 : 0.0;
  derail_app::plot_stability(a.out, critical_kmh);
  if (!a.quiet) {
    std::cout << std::fixed << std::setprecision(1) << "derail stability: " << sc.name << ", ramp-down from "
              << st.start_speed * 3.6 << " to " << st.end_speed * 3.6 << " km/h at " << ramp.deceleration
              << " m/s^2, every wheelset started " << ramp.offset * 1e3 << " mm off centre\n";
    if (st.ramp == "found")
      std::cout << "  critical speed " << critical_kmh << " km/h: the hunting of " << st.critical_wheelset
                << " died out at t = " << std::setprecision(2) << st.critical_time << " s\n";
    else if (st.ramp == "unsettled")
      std::cout << "  the hunting was still dying out at the end of the " << ramp.hold
                << " s hold: no limit cycle at the start speed yet (start higher, or with a larger --offset)\n";
    else if (st.ramp == "stable")
      std::cout << "  no hunting at the start speed: the critical speed lies above " << st.start_speed * 3.6
                << " km/h (start higher, or with a larger --offset)\n";
    else
      std::cout << "  still hunting at the end: the critical speed lies below " << st.end_speed * 3.6
                << " km/h (end lower)\n";
    std::cout << "  " << (dir / "stability.csv").string() << ", " << (dir / "stability.png").string() << "\n";
    std::cout.unsetf(std::ios::floatfield);
  }
  return kOk;
}

int cmd_step_check(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("step-check takes one SCENARIO");
  if (a.out.empty()) throw UsageError("step-check needs --out DIR");
  const derail::Scenario base = derail::load_scenario(a.positional[0], a.overrides, a.limits);
  const std::vector<double> steps = derail::halved_steps(base.simulation.time_step, a.halvings);
  // Every step's scenario validated (the step count against --max-steps)
  // before anything runs or is written.
  std::vector<derail::Scenario> scenarios;
  for (const double dt : steps) {
    std::vector<derail::Override> o = a.overrides;
    std::string step;
    derail::append_number(step, dt);
    o.push_back({"simulation.time_step", step + " s"});
    o.push_back({"cameras", "[]"});
    scenarios.push_back(derail::load_scenario(a.positional[0], o, a.limits));
  }
  derail::RunOptions top;
  top.out_dir = a.out;
  top.force = a.force;
  derail::prepare_output_dir(top);
  const std::filesystem::path dir(a.out);
  install_stop_handlers();
  // Each step's run in its own World, the smallest step (the longest run)
  // first, on --jobs threads; the results do not depend on the threads.
  std::vector<derail::RunResult> runs(steps.size());
  std::vector<std::exception_ptr> errors(steps.size());  // a run's failure, rethrown here
  derail::parallel_for(
      steps.size(), a.jobs,
      [&](std::size_t k) {
        const std::size_t i = steps.size() - 1 - k;
        derail::RunOptions o;
        o.out_dir = (dir / ("dt-" + derail::step_label(steps[i]))).string();
        o.force = true;
        o.progress = a.jobs == 1 && !a.quiet && isatty(STDERR_FILENO);
        o.stop = &g_stop;
        try {
          runs[i] = derail::run_scenario(scenarios[i], o);
        } catch (...) {
          errors[i] = std::current_exception();
        }
      },
      [] { return true; });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  for (const derail::RunResult& r : runs)
    if (r.status == "interrupted") {
      std::cerr << "derail: " << r.message << " (no step-check.csv written)\n";
      return kSignalBase + g_stop.load();
    }
  const derail::StepCheck check = derail::compare_steps(steps, runs);
  {
    std::ofstream f(dir / "step-check.csv", std::ios::binary);
    f << derail::step_check_csv(check);
    if (!f.flush()) throw std::runtime_error("cannot write " + (dir / "step-check.csv").string());
  }
  if (!a.quiet) {
    std::cout << "derail step-check: " << base.name << "\n";
    std::printf("  %-34s", "time step");
    for (const double dt : steps) std::printf(" %12s", derail::step_label(dt).c_str());
    std::printf("  %-22s %s\n", "change per halving", "verdict");
    std::printf("  %-34s", "status");
    for (const std::string& s : check.statuses) std::printf(" %12s", s.c_str());
    std::printf("\n");
    for (const derail::StepFigure& f : check.figures) {
      const std::string label = f.unit.empty() ? f.name : f.name + " [" + (f.unit == "N" ? "kN" : f.unit) + "]";
      std::printf("  %-34s", label.c_str());
      for (const double v : f.values) {
        if (f.outcome) std::printf(" %12s", v != 0 ? "yes" : "no");
        else if (std::isnan(v)) std::printf(" %12s", "-");
        else std::printf(" %12.4g", f.unit == "N" ? v / 1e3 : v);
      }
      std::string changes;
      for (const double c : f.changes) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%+.1f %%", changes.empty() ? "" : " / ", 100 * c);
        changes += buf;
      }
      std::printf("  %-22s %s\n", changes.c_str(), f.verdict.c_str());
    }
    if (!check.outcomes_agree())
      std::cout << "  OUTCOME DIFFERS between steps: the scenario's answer is not converged in the step\n";
    else if (!check.thresholds_agree())
      std::cout << "  the answer (contained, derailed, a DCP struck) is the same at every step; an anchorage's\n"
                   "  yield or a sleeper's break is not: a peak near its strength, which one run samples\n";
    else
      std::cout << "  every outcome the same at every step\n";
    std::cout << "  " << (dir / "step-check.csv").string() << "\n";
  }
  return check.outcomes_agree() ? kOk : kExpectFailed;
}

int cmd_render(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("render takes one RUN_DIR");
  if (!a.out.empty()) throw UsageError("render writes into RUN_DIR/frames (no --out)");
  const std::filesystem::path dir = a.positional[0];
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string() + ": not a directory (expected the --out DIR of a derail run)");
  // The cameras: of the run's own scenario, or of another scenario file.
  const std::string source =
      a.cameras_file.empty() ? (dir / "scenario.resolved.yaml").string() : a.cameras_file;
  const derail::Scenario sc = derail::load_scenario(source, a.overrides, a.limits);
  std::vector<derail::CameraSpec> cameras = pick_cameras(sc.cameras, a.cameras, source);
  if (cameras.empty())
    throw InputError(source + " has no cameras (expected a scenario with cameras: --cameras FILE)");
  const derail::PoseLog log = derail::read_pose_log(dir);
  const auto r = start_rendering(a, std::move(cameras), dir.string(), sc.simulation.duration);
  if (!a.quiet)
    std::cout << "derail render: " << dir.string() << " (" << log.info.scenario << ", "
              << log.samples.size() << " pose samples)\n";
  derail::replay(log, *r->recorder);
  return report_rendering(*r, a.quiet);
}

int cmd_plot(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("plot takes one RUN_DIR");
  std::vector<std::string> pngs;
  try {
    pngs = derail_app::plot_run(a.positional[0], a.out);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!a.quiet) {
    const std::string dir = a.out.empty() ? (std::filesystem::path(a.positional[0]) / "plots").string() : a.out;
    std::cout << "derail plot: " << pngs.size() << " plots in " << dir << ":";
    for (const std::string& p : pngs) std::cout << " " << p;
    std::cout << "\n";
  }
  return kOk;
}

int cmd_check(const Args& a) {
  if (a.positional.empty()) throw UsageError("check takes one or more SCENARIO files");
  // Every scenario is loaded (validated) before any runs: bad input fails fast.
  std::vector<derail::Scenario> scenarios;
  for (const std::string& path : a.positional)
    scenarios.push_back(derail::load_scenario(path, a.overrides, a.limits));
  std::filesystem::path tmp;
  if (a.out.empty()) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "derail-check-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory");
    tmp = tmpl;
  }
  install_stop_handlers();
  int failed = 0;
  std::printf("%-28s %-34s %-22s %-30s %s\n", "scenario", "check", "limit", "value", "result");
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const derail::Scenario& sc = scenarios[i];
    derail::RunOptions o;
    o.out_dir = ((a.out.empty() ? tmp : std::filesystem::path(a.out)) / sc.name).string();
    o.force = a.force || a.out.empty();
    o.stop = &g_stop;
    const derail::RunResult r = derail::run_scenario(sc, o);
    if (r.status == "interrupted") {
      std::filesystem::remove_all(tmp);
      std::cerr << "derail: " << r.message << "\n";
      return kSignalBase + g_stop.load();
    }
    const auto outcomes = derail::check_expectations(sc, r);
    if (outcomes.empty())
      std::printf("%-28s %-34s %-22s %-30s %s\n", sc.name.c_str(), "(no expect: block)", "-", "-", "-");
    for (const derail::CheckOutcome& c : outcomes) {
      std::printf("%-28s %-34s %-22s %-30s %s\n", sc.name.c_str(), c.check.c_str(), c.limit.c_str(),
                  c.value.c_str(), c.pass ? "ok" : "FAILED");
      failed += c.pass ? 0 : 1;
    }
  }
  if (!tmp.empty()) std::filesystem::remove_all(tmp);
  std::printf("%d limit(s) not met\n", failed);
  return failed > 0 ? kExpectFailed : kOk;
}

int cmd_validate(const Args& a) {
  if (!a.positional.empty() || a.out.empty()) throw UsageError("validate takes --out DIR and no other arguments");
  install_stop_handlers();
  derail_app::ValidateOptions o{a.out, a.scenarios_dir, a.force, a.quiet, &g_stop};
  const derail_app::ValidateResult r = derail_app::validate(o);
  if (r.interrupted) {
    std::cerr << "derail: " << r.message << " (no report written)\n";
    return kSignalBase + g_stop.load();
  }
  if (r.plots_failed) {
    std::cerr << "derail: plot: " << r.message << " (the report has no plots)\n";
    return kFailure;
  }
  return kOk;
}

int cmd_resolve(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("resolve takes one SCENARIO");
  std::cout << derail::resolved_scenario_yaml(
      derail::load_scenario(a.positional[0], a.overrides, a.limits));
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // sweep and sweep-merge have options of their own (app/sweep_cmd.cpp).
    if (argc >= 2 && (std::strcmp(argv[1], "sweep") == 0 || std::strcmp(argv[1], "sweep-merge") == 0))
      return derail_app::sweep_main(argc, argv, usage());
    const Args a = parse_args(argc, argv);
    if (a.command == "run") return cmd_run(a);
    if (a.command == "resolve") return cmd_resolve(a);
    if (a.command == "check") return cmd_check(a);
    if (a.command == "render") return cmd_render(a);
    if (a.command == "plot") return cmd_plot(a);
    if (a.command == "validate") return cmd_validate(a);
    if (a.command == "stability") return cmd_stability(a);
    if (a.command == "step-check") return cmd_step_check(a);
    if (a.command == "help" || a.command == "--help" || a.command == "-h") {
      std::cout << usage();
      return kOk;
    }
    if (a.command == "version" || a.command == "--version") {
      std::cout << "derail 0.1.0\n";
      return kOk;
    }
    throw UsageError("unknown command '" + a.command + "'");
  } catch (const derail::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kBadInput;
  } catch (const derail::OutputError& e) {
    std::cerr << "derail: " << e.what() << "\n";
    return kBadInput;
  } catch (const InputError& e) {
    std::cerr << "derail: " << e.what() << "\n";
    return kBadInput;
  } catch (const derail::PoseLogError& e) {
    std::cerr << "derail: " << e.what() << "\n";
    return kBadInput;
  } catch (const derail_app::PlotError& e) {
    std::cerr << "derail: plot: " << e.what() << "\n";
    return kFailure;
  } catch (const UsageError& e) {
    std::cerr << "derail: " << e.what() << "\n" << usage();
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "derail: error: " << e.what() << "\n";
    return kFailure;
  }
}
