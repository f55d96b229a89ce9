#include "derail/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

#include "derail/json.hpp"
#include "derail/pose_log.hpp"
#include "derail/scenario_load.hpp"
#include "derail/world.hpp"

namespace derail {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPartial = ".partial";

void write_whole_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + kPartial;
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

// Progress on a terminal: one line, rewritten in place.
class Progress {
 public:
  Progress(bool enabled, double duration) : enabled_(enabled), duration_(duration) {}
  void update(double sim_time, double wall) {
    if (!enabled_ || wall < 1.0 || wall - last_ < 0.25) return;
    last_ = wall;
    const double rtf = sim_time / wall;
    std::fprintf(stderr, "\r  %5.1f%%  t = %.3f / %.3f s  %.1fx real time  ETA %.0f s   ",
                 100 * sim_time / duration_, sim_time, duration_, rtf,
                 (duration_ - sim_time) / std::max(rtf, 1e-9));
    shown_ = true;
  }
  ~Progress() {
    if (shown_) std::fprintf(stderr, "\r%70s\r", "");
  }

 private:
  bool enabled_;
  double duration_;
  double last_ = 0;
  bool shown_ = false;
};

// Forwards the pose log to the renderer and keeps the time it takes, so
// that the run's wall time and real-time factor are the simulation's own.
class TimedObserver final : public PoseObserver {
 public:
  explicit TimedObserver(PoseObserver* inner) : inner_(inner) {}
  void begin(const PoseLogInfo& info, const SceneDescription& scene) override {
    timed([&] { inner_->begin(info, scene); });
  }
  void sample(const PoseSample& sample) override {
    timed([&] { inner_->sample(sample); });
  }
  void end() override {
    timed([&] { inner_->end(); });
  }
  double seconds() const { return seconds_; }

 private:
  template <class F>
  void timed(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  PoseObserver* inner_;
  double seconds_ = 0;
};

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  std::string name = "signal ";
  name += std::to_string(sig);
  return name;
}

void peak_json(JsonWriter& j, const std::string& name, const Peak& p) {
  j.begin_object(name).value("value", p.value).value("time", p.time).value("where", p.where).end_object();
}

// The "instruments" block: the sample rate, the filters, then per
// accelerometer and filter the peak |a| per axis [g], per tracker the
// largest |y| [m] (the rows of metrics.csv).
void instruments_json(JsonWriter& j, const Scenario& sc, const RunResult& r) {
  j.begin_object("instruments");
  j.value("sample_rate", r.instrument_rate);
  j.begin_array("filters");
  for (const FilterSpec& f : sc.filters) {
    j.begin_object().value("name", f.name);
    if (f.cfc) j.value("type", "cfc").value("cfc", *f.cfc);
    else j.value("type", "butterworth").value("cutoff", *f.butterworth);
    j.value("order", f.order).value("zero_phase", f.zero_phase).end_object();
  }
  j.end_array();
  for (const char* type : {"accelerometer", "tracker"}) {
    j.begin_object(std::string(type) + "s");
    for (const InstrumentSpec& in : sc.instruments) {
      if (in.type != type) continue;
      j.begin_object(in.name).value("body", in.body);
      j.begin_object("point").value("x", in.point.x).value("y", in.point.y).value("z", in.point.z).end_object();
      if (in.type == "tracker") {
        for (const InstrumentMetric& m : r.instrument_metrics)
          if (m.instrument == in.name)
            j.begin_object("max_lateral_deviation").value("value", m.value).value("time", m.time).end_object();
      } else {
        j.begin_object("peak_acceleration");  // [g] per filter and axis
        for (const FilterSpec& f : sc.filters) {
          j.begin_object(f.name);
          for (const InstrumentMetric& m : r.instrument_metrics)
            if (m.instrument == in.name && m.filter == f.name)
              j.begin_object(m.axis).value("value", m.value).value("time", m.time).end_object();
          j.end_object();
        }
        j.end_object();
      }
      j.end_object();
    }
    j.end_object();
  }
  j.end_object();
}

}  // namespace

const std::vector<std::string>& run_output_files() {
  static const std::vector<std::string> files = {"scenario.resolved.yaml", "timeseries.csv",
                                                 "summary.json", "scene.json", "poses.bin",
                                                 "events.csv", "instruments.csv", "metrics.csv"};
  return files;
}

void prepare_output_dir(const RunOptions& o) {
  const fs::path dir(o.out_dir);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir)) throw OutputError(o.out_dir + ": exists and is not a directory");
    if (!o.force)
      throw OutputError(o.out_dir + ": output directory exists (use --force to overwrite)");
    // Only derail's own files are removed; anything else the user keeps there stays.
    for (const std::string& f : run_output_files()) {
      fs::remove(dir / f, ec);
      fs::remove(dir / (f + kPartial), ec);
    }
    remove_frame_outputs(dir);  // frames/<camera>/NNNNNN.png and videos of an earlier run
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(o.out_dir + ": cannot create directory: " + ec.message());
}

RunResult run_scenario(const Scenario& sc, const RunOptions& o) {
  prepare_output_dir(o);
  const fs::path dir(o.out_dir);
  write_whole_file(dir / "scenario.resolved.yaml", resolved_scenario_yaml(sc));

  RunResult r;
  r.files.push_back("scenario.resolved.yaml");
  const auto start = std::chrono::steady_clock::now();
  // Started first: it makes memory ready for the recorders while the world is built.
  OutputThread output;
  World world(sc);
  r.vehicle_weight = world.vehicle_weight();
  r.static_wheel_load = world.static_wheel_load();

  const fs::path ts_path = dir / "timeseries.csv";
  const fs::path ts_tmp = ts_path.string() + kPartial;
  std::ofstream ts(ts_tmp, std::ios::binary);
  if (!ts) throw std::runtime_error("cannot write " + ts_tmp.string());
  TimeSeriesRecorder recorder(sc, world, ts, &output);
  // The instruments (without any, instruments.csv holds only its header
  // and no rows, metrics.csv only its header).
  const fs::path in_path = dir / "instruments.csv";
  const fs::path in_tmp = in_path.string() + kPartial;
  std::ofstream in_csv(in_tmp, std::ios::binary);
  if (!in_csv) throw std::runtime_error("cannot write " + in_tmp.string());
  InstrumentRecorder instruments(sc, world, &in_csv, &output);
  StabilityRecorder stability(sc, world, &output);
  CurvingRecorder curving(sc, world);
  // The pose log for the renderer, at the cameras' frame rate in whole steps.
  std::optional<TimedObserver> renderer;
  if (o.pose_observer != nullptr) renderer.emplace(o.pose_observer);
  PoseLogWriter poses(dir, world.scene(), pose_log_info(sc), renderer ? &*renderer : nullptr);
  const long pose_every = pose_log_every(sc);

  // The output rate is honoured as a whole number of steps per row.
  const double dt = sc.simulation.time_step;
  // (Both counts are bounded by validation, ScenarioLimits; the row interval
  // is clamped so that a tiny rate cannot overflow it.)
  const long total = std::lround(sc.simulation.duration / dt);
  const long every = std::max(
      1L, std::lround(std::min(1.0 / (sc.output.timeseries_rate * dt), double(total) + 1)));
  Progress progress(o.progress, double(total) * dt);
  recorder.sample(world);
  instruments.observe(world);
  stability.observe(world);
  curving.observe(world);
  poses.sample(world);
  r.status = "completed";
  try {
    while (world.step_count() < total) {
      if (o.stop != nullptr) {
        if (const int sig = o.stop->load(std::memory_order_relaxed); sig != 0) {
          std::ostringstream msg;
          msg << "t=" << world.time() << " s: interrupted by " << signal_name(sig);
          r.status = "interrupted";
          r.message = msg.str();
          break;
        }
      }
      const auto step_start = std::chrono::steady_clock::now();
      world.step();
      r.step_wall_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
      if (world.step_count() % every == 0) recorder.sample(world);
      instruments.observe(world);
      stability.observe(world);
      curving.observe(world);
      if (world.step_count() % pose_every == 0) poses.sample(world);
      if ((world.step_count() & 255) == 0)
        progress.update(world.time(), std::chrono::duration<double>(
                                          std::chrono::steady_clock::now() - start).count());
    }
  } catch (const InstabilityError& e) {
    r.status = "unstable";
    r.message = e.what();
  }
  r.render_wall_time = renderer ? renderer->seconds() : 0;
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
                r.render_wall_time;
  r.steps = world.step_count();
  r.simulated_time = world.time();
  r.real_time_factor = r.wall_time > 0 ? r.simulated_time / r.wall_time : 0;
  recorder.flush();
  instruments.flush();
  r.maxima = recorder.maxima();
  r.stability = stability.result();
  r.curving = curving.result();
  r.events = world.events();
  r.load_cells = world.load_cells();
  r.damage = world.damage();
  r.sleepers_broken = world.sleepers_broken();

  if (!ts.flush()) throw std::runtime_error("cannot write " + ts_tmp.string());
  ts.close();
  fs::rename(ts_tmp, ts_path);
  r.files.push_back("timeseries.csv");
  if (!in_csv.flush()) throw std::runtime_error("cannot write " + in_tmp.string());
  in_csv.close();
  fs::rename(in_tmp, in_path);
  r.files.push_back("instruments.csv");
  r.instrument_rate = instruments.sample_rate();
  r.instrument_metrics = instruments.metrics();
  write_whole_file(dir / "metrics.csv", metrics_csv(r.instrument_metrics));
  r.files.push_back("metrics.csv");
  poses.finish(world);
  if (renderer) r.render_wall_time = renderer->seconds();  // with the renderer's end()
  r.files.push_back("scene.json");
  r.files.push_back("poses.bin");
  write_whole_file(dir / "events.csv", events_csv(r.events));
  r.files.push_back("events.csv");
  r.files.push_back("summary.json");
  write_whole_file(dir / "summary.json", summary_json(sc, r));
  return r;
}

std::string events_csv(const std::vector<Event>& events) {
  // Commas never occur in names; details are quoted.
  std::string out = "time,type,subject,detail,value\n";
  for (const Event& e : events) {
    append_number(out, e.time);
    out += "," + e.type + "," + e.subject + ",\"" + e.detail + "\",";
    append_number(out, e.value);
    out += '\n';
  }
  return out;
}

// The "curving" block (docs/alignment.md), curved tracks only.
void curving_json(JsonWriter& j, const CurvingResult& c) {
  j.begin_object("curving");
  j.value("nadal_limit", c.nadal_limit).value("nadal_flange_angle", kNadalFlangeAngle);
  j.value("cant_deficiency_mean", c.cant_deficiency_mean).value("cant_deficiency_max", c.cant_deficiency_max);
  j.value("cant_deficiency_max_station", c.cant_deficiency_station);
  j.begin_object("wheelsets");
  for (const WheelsetCurving& w : c.wheelsets)
    j.begin_object(w.wheelset).value("sum_y_mean", w.sum_y_mean).value("sum_y_max", w.sum_y_max)
        .value("offset_mean", w.offset_mean).end_object();
  j.end_object();
  j.begin_object("wheels");
  for (const WheelCurving& w : c.wheels)
    j.begin_object(w.wheel).value("y_mean", w.y_mean).value("q_mean", w.q_mean).value("y_max", w.y_max)
        .value("yq_max", w.yq_max).value("yq_time", w.yq_time).value("unloading_max", w.unloading_max)
        .value("static_load", w.static_load).end_object();
  j.end_object();
  j.end_object();
}

// The "running_stability" block (docs/stability.md).
void running_stability_json(JsonWriter& j, const RunningStability& st) {
  auto peak = [&j](const char* key, const WindowPeak& p) {
    j.begin_object(key);
    if (p.valid)
      j.value("value", p.value).value("limit", p.limit).value("time", p.time).value("speed", p.speed).value("where", p.subject);
    else j.value("value", std::nan(""));  // null: the run is shorter than the window
    j.end_object();
  };
  j.begin_object("running_stability");
  peak("sum_y_rms_2m", st.sum_y_rms_short);
  peak("sum_y_rms_100m", st.sum_y_rms_long);
  peak("frame_lateral_acceleration_rms_100m", st.frame_acceleration_rms);
  peak("frame_lateral_acceleration_peak", st.frame_acceleration_peak);
  j.begin_object("ramp_down");
  j.value("deceleration", st.deceleration).value("result", st.ramp);
  if (st.ramp != "none") {
    j.value("hold", st.hold).value("start_speed", st.start_speed).value("end_speed", st.end_speed);
    j.value("hunting_threshold", kHuntingThreshold);
  }
  if (st.ramp == "found")
    j.value("critical_speed", st.critical_speed).value("time", st.critical_time).value("wheelset", st.critical_wheelset);
  j.end_object();
  j.end_object();
}

std::string summary_json(const Scenario& sc, const RunResult& r) {
  JsonWriter j;
  j.begin_object();
  j.value("status", r.status);
  if (!r.message.empty()) j.value("message", r.message);
  j.value("scenario", sc.name).value("source", sc.source_path);
  j.value("units", "SI: m, s, kg, N, rad");
  j.value("steps", r.steps).value("time_step", sc.simulation.time_step);
  j.value("simulated_time", r.simulated_time);
  j.value("wall_time", r.wall_time).value("real_time_factor", r.real_time_factor);
  j.value("render_wall_time", r.render_wall_time).value("step_wall_time", r.step_wall_time);
  j.begin_object("vehicle");
  j.value("weight", r.vehicle_weight).value("static_wheel_load", r.static_wheel_load);
  j.value("initial_speed", r.maxima.initial_speed).value("final_speed", r.maxima.final_speed);
  j.value("min_speed", r.maxima.min_speed);
  j.end_object();
  j.begin_object("maxima");
  const RunMaxima& m = r.maxima;
  peak_json(j, "wheelset_lateral_displacement", m.wheelset_lateral_displacement);
  peak_json(j, "wheel_normal_force", m.wheel_normal_force);
  peak_json(j, "wheel_lateral_force", m.wheel_lateral_force);
  peak_json(j, "derailment_quotient", m.derailment_quotient);
  peak_json(j, "wheel_lift", m.wheel_lift);
  peak_json(j, "primary_compression", m.primary_compression);
  peak_json(j, "body_vertical_acceleration", m.body_vertical_acceleration);
  peak_json(j, "body_lateral_acceleration", m.body_lateral_acceleration);
  if (m.coupler_tension.seen) {  // trains only
    peak_json(j, "coupler_tension", m.coupler_tension);
    peak_json(j, "coupler_compression", m.coupler_compression);
  }
  j.end_object();
  // Derailment and containment (issue 3).
  const auto first = [&r](const std::string& type) -> const Event* {
    for (const Event& e : r.events)
      if (e.type == type) return &e;
    return nullptr;
  };
  j.begin_object("derailment");
  if (const Event* e = first("derailment")) {
    j.value("derailed", true).value("time", e->time).value("wheel", e->subject);
  } else {
    j.value("derailed", false);
  }
  j.end_object();
  j.begin_array("sleeper_strikes");
  for (const Event& e : r.events)
    if (e.type == "sleeper_strike")
      j.begin_object().value("time", e.time).value("wheel", e.subject).value("sleeper", e.detail).end_object();
  j.end_array();
  j.value("sleepers_broken", r.sleepers_broken);
  j.begin_array("dcp_contacts");
  for (const Event& e : r.events)
    if (e.type == "dcp_contact")
      j.begin_object().value("time", e.time).value("wall", e.subject).value("detail", e.detail).end_object();
  j.end_array();
  // Head-on strikes of a wall's end: a blunt end's hazard (docs/derailment.md).
  j.begin_array("dcp_end_strikes");
  for (const Event& e : r.events)
    if (e.type == "dcp_end_strike")
      j.begin_object()
          .value("time", e.time)
          .value("wall", e.subject)
          .value("detail", e.detail)
          .value("peak_longitudinal_force", e.value)
          .end_object();
  j.end_array();
  j.begin_array("dcp_load_cells");
  for (const LoadCell& c : r.load_cells) {
    j.begin_object()
        .value("wall", c.wall)
        .value("segment", c.segment)
        .value("x0", c.x0)
        .value("x1", c.x1)
        .value("peak_force", c.peak)  // the design load (LoadCell)
        .value("peak_time", c.peak_time)
        .value("peak_force_step", c.contact_peak_step)
        .value("impulse", c.impulse);
    if (sc.simulation.impact_law == "crushing")
      j.value("yielded", c.yielded)
          .value("peak_displacement", c.peak_displacement)
          .value("contact_peak_force", c.contact_peak)
          .value("contact_peak_time", c.contact_peak_time);
    j.end_object();
  }
  j.end_array();
  // What the strikes left in the concrete: each struck object's deepest
  // dent, the crushing work and the largest contact force on it.
  j.begin_array("impact_damage");
  for (const Damage& d : r.damage)
    j.begin_object()
        .value("object", d.object)
        .value("kind", d.kind)
        .value("deepest_dent", d.deepest_dent)
        .value("crushing_energy", d.crushing_energy)
        .value("peak_force", d.peak_force)
        .end_object();
  j.end_array();
  j.begin_object("lateral_deviation");  // max |y| of each wheelset and the body's front, centre, rear
  for (const Deviation& d : r.maxima.lateral_deviation)
    j.begin_object(d.point).value("value", d.peak.value).value("time", d.peak.time).end_object();
  j.end_object();
  j.begin_array("dcp_clearance");  // closest approach of a guided part to each wall's face
  for (const WallClearance& c : r.maxima.dcp_clearance) {
    j.begin_object().value("wall", c.wall).value("vehicle_alongside", c.seen);
    if (c.seen) j.value("min", c.min).value("time", c.time).value("part", c.part);
    j.end_object();
  }
  j.end_array();
  if (!sc.instruments.empty()) instruments_json(j, sc, r);
  running_stability_json(j, r.stability);
  if (r.curving.curved) curving_json(j, r.curving);
  j.begin_object("containment");
  j.value("contained", r.maxima.contained());
  j.begin_array("breaches");
  for (const std::string& b : r.maxima.breaches) j.value("", b);
  j.end_array();
  j.end_object();
  j.begin_array("files");
  for (const std::string& f : r.files) j.value("", f);
  j.end_array();
  j.end_object();
  return j.str();
}

void print_summary(std::ostream& out, const Scenario& sc, const RunResult& r) {
  const RunMaxima& m = r.maxima;
  auto line = [&out](const char* label, const Peak& p, double scale, const char* unit) {
    out << "  " << std::left << std::setw(34) << label << std::right << std::setw(10)
        << std::fixed << std::setprecision(3) << p.value * scale << " " << std::setw(5) << std::left
        << unit << std::right << " at " << std::setprecision(3) << p.time << " s  " << p.where << "\n";
  };
  // A summary line's label column, as line()'s.
  auto label = [&out](const std::string& text) { out << "  " << std::left << std::setw(34) << text << std::right; };
  out << "derail run: " << sc.name << " — " << r.status << "\n";
  if (!r.message.empty()) out << "  " << r.message << "\n";
  out << std::fixed << std::setprecision(3);
  out << "  simulated " << r.simulated_time << " s in " << r.steps << " steps of "
      << sc.simulation.time_step * 1e3 << " ms, wall " << r.wall_time << " s ("
      << std::setprecision(1) << r.real_time_factor << "x real time; stepping "
      << std::setprecision(3) << r.step_wall_time << " s)";
  if (r.render_wall_time > 0) out << std::setprecision(1) << ", rendering " << r.render_wall_time << " s";
  out << "\n";
  out << std::setprecision(2) << "  speed " << m.initial_speed * 3.6 << " -> " << m.final_speed * 3.6
      << " km/h (min " << m.min_speed * 3.6 << "), weight " << r.vehicle_weight / 1e3
      << " kN, static wheel load " << r.static_wheel_load / 1e3 << " kN\n";
  line("max wheelset lateral displacement", m.wheelset_lateral_displacement, 1e3, "mm");
  line("max wheel normal force", m.wheel_normal_force, 1e-3, "kN");
  line("max wheel lateral force", m.wheel_lateral_force, 1e-3, "kN");
  line("max derailment quotient L/V", m.derailment_quotient, 1, "");
  line("max wheel lift over its rail", m.wheel_lift, 1e3, "mm");
  line("max primary compression", m.primary_compression, 1e3, "mm");
  line("max body vertical acceleration", m.body_vertical_acceleration, 1 / 9.80665, "g");
  line("max body lateral acceleration", m.body_lateral_acceleration, 1 / 9.80665, "g");
  if (m.coupler_tension.seen) {
    line("max coupler tension", m.coupler_tension, 1e-3, "kN");
    line("max coupler compression", m.coupler_compression, 1e-3, "kN");
  }
  // What a DCP designer reads first: the walls' design load (the
  // anchorage's peak with the crushing law), sleepers broken, containment.
  const bool crushing = sc.simulation.impact_law == "crushing";
  std::vector<std::string> walls;
  for (const LoadCell& c : r.load_cells)
    if (std::find(walls.begin(), walls.end(), c.wall) == walls.end()) walls.push_back(c.wall);
  for (const std::string& wall : walls) {
    const LoadCell* top = nullptr;
    int yielded = 0;
    for (const LoadCell& c : r.load_cells) {
      if (c.wall != wall) continue;
      if (!top || c.peak > top->peak) top = &c;
      yielded += c.yielded ? 1 : 0;
    }
    label(wall + (crushing ? " design load (anchorage)" : " load (contact, 1 ms)"));
    out << std::setw(10) << std::setprecision(3)
        << top->peak * 1e-3 << " kN    at " << top->peak_time << " s  segment " << top->segment << " ("
        << std::setprecision(1) << top->x0 << "-" << top->x1 << " m)";
    if (crushing)
      out << std::setprecision(0) << ", contact " << top->contact_peak * 1e-3 << " kN, "
          << std::setprecision(1) << top->peak_displacement * 1e3 << " mm"
          << (yielded ? ", " + std::to_string(yielded) + " segment(s) yielded" : std::string());
    out << "\n";
  }
  if (sc.track.sleepers.breakable) label("sleepers broken"), out << std::setw(10) << r.sleepers_broken << "\n";
  if (crushing) {
    int dented = 0;
    const Damage* deepest = nullptr;
    for (const Damage& d : r.damage)
      if (d.kind == "sleeper" && d.deepest_dent > 0) {
        ++dented;
        if (!deepest || d.deepest_dent > deepest->deepest_dent) deepest = &d;
      }
    label("sleepers dented");
    out << std::setw(10) << dented;
    if (deepest)
      out << "    deepest " << std::setprecision(1) << deepest->deepest_dent * 1e3 << " mm (" << deepest->object << ")";
    out << "\n";
  }
  for (const InstrumentMetric& im : r.instrument_metrics)
    if (im.kind == "peak_acceleration" && im.axis == "x") {
      // One line per accelerometer and filter: its three axes' peaks.
      label("peak " + im.instrument + ", " + im.filter);
      for (const InstrumentMetric& a : r.instrument_metrics)
        if (a.kind == im.kind && a.instrument == im.instrument && a.filter == im.filter)
          out << " " << a.axis << " " << std::setprecision(2) << a.value;
      out << " g\n";
    }
  if (!walls.empty() || sc.derailment_device) {
    out << "  " << (m.contained() ? "contained" : "NOT CONTAINED");
    if (!m.contained()) {
      out << ": " << m.breaches.front();
      if (m.breaches.size() > 1) out << " (and " << m.breaches.size() - 1 << " more)";
    }
    out << "\n";
  }
  out.unsetf(std::ios::floatfield);
}

}  // namespace derail
