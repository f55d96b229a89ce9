#include "plot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <tuple>

#include "derail/alignment_plan.hpp"
#include "derail/filter.hpp"
#include "derail/instruments.hpp"
#include "derail/record.hpp"
#include "derail/scenario_load.hpp"

extern char** environ;

namespace derail_app {
namespace fs = std::filesystem;
namespace {

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  int find(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return int(i);
    return -1;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

Table read_csv(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path.string() + ": cannot read (expected the output of derail run)");
  Table t;
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(path.string() + ": empty (expected a header row)");
  t.names = split(line);
  t.columns.resize(t.names.size());
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    const auto cells = split(line);
    if (cells.size() != t.names.size())
      throw std::invalid_argument(path.string() + ":" + std::to_string(row) + ": " +
                                  std::to_string(cells.size()) + " cells (expected " +
                                  std::to_string(t.names.size()) + ")");
    for (std::size_t i = 0; i < cells.size(); ++i) {
      double v = 0;
      const auto r = std::from_chars(cells[i].data(), cells[i].data() + cells[i].size(), v);
      if (r.ec != std::errc()) throw std::invalid_argument(path.string() + ":" + std::to_string(row) + ": not a number");
      t.columns[i].push_back(v);
    }
  }
  return t;
}

// One plot: a data file (time + series) and its gnuplot commands.
struct Series {
  std::string title;
  const std::vector<double>* values;
  std::vector<double> own;  // when derived
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f.flush()) throw PlotError("cannot write " + path.string());
}

void write_data(const fs::path& path, const std::vector<double>& time, const std::vector<Series>& series) {
  std::string out = "time";
  for (const Series& s : series) out += "," + s.title;
  out += '\n';
  for (std::size_t i = 0; i < time.size(); ++i) {
    derail::append_number(out, time[i]);
    for (const Series& s : series) {
      out += ',';
      derail::append_number(out, (s.values ? *s.values : s.own)[i]);
    }
    out += '\n';
  }
  write_text(path, out);
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// gnuplot: one panel per entry of `panels` (columns of the data file).
void add_plot(std::string& gp, const fs::path& out, const std::string& name, const std::string& title,
              const std::vector<std::pair<std::string, std::vector<int>>>& panels) {
  const int h = 300 + 260 * int(panels.size());
  gp += "set terminal pngcairo size 1200," + std::to_string(h) + " noenhanced\n";
  gp += "set output " + quote((out / (name + ".png")).string()) + "\n";
  gp += "set multiplot layout " + std::to_string(panels.size()) + ",1 title " + quote(title) + "\n";
  for (const auto& [ylabel, cols] : panels) {
    gp += "set xlabel 'time [s]'\nset ylabel " + quote(ylabel) + "\n";
    gp += "plot ";
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k) gp += ", ";
      gp += quote((out / (name + ".csv")).string()) + " using 1:" + std::to_string(cols[k]) +
            " with lines title columnheader(" + std::to_string(cols[k]) + ")";
    }
    gp += "\n";
  }
  gp += "unset multiplot\nset output\n";
}

std::vector<int> range(int from, int n, int step = 1) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i) v.push_back(from + i * step);
  return v;
}

void run_gnuplot(const fs::path& script) {
  const std::string path = script.string();
  char* argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(path.c_str()), nullptr};
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ);
  if (err == ENOENT)
    throw PlotError("gnuplot is not installed (expected the gnuplot program on PATH: apt-get install "
                    "gnuplot-nox, or scripts/install-deps.sh)");
  if (err != 0) throw PlotError(std::string("cannot start gnuplot: ") + std::strerror(err));
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw PlotError("waiting for gnuplot failed");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw PlotError("gnuplot failed on " + path + " (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
}

}  // namespace

std::vector<std::string> plot_run(const std::string& run_dir, const std::string& out_dir) {
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(run_dir + ": not a directory (expected the --out DIR of a derail run)");
  if (!fs::exists(dir / "timeseries.csv"))
    throw std::invalid_argument(run_dir + ": no timeseries.csv (expected the --out DIR of a derail run)");
  const derail::Scenario sc = derail::load_scenario((dir / "scenario.resolved.yaml").string());
  const Table ts = read_csv(dir / "timeseries.csv");
  const fs::path out = out_dir.empty() ? dir / "plots" : fs::path(out_dir);
  fs::create_directories(out, ec);
  if (ec) throw PlotError(out.string() + ": cannot create directory: " + ec.message());

  std::vector<std::string> pngs;
  std::string gp = "set datafile separator ','\nset key outside right\nset grid\n";
  const auto& time = ts.columns[0];
  auto plot = [&](const std::string& name, const std::string& title, const std::vector<double>& t,
                  const std::vector<Series>& series, const std::vector<std::pair<std::string, std::vector<int>>>& panels) {
    write_data(out / (name + ".csv"), t, series);
    add_plot(gp, out, name, title, panels);
    pngs.push_back(name + ".png");
  };
  // Bodies, in timeseries order: "wheelset_1", or in a train "car_2.wheelset_1"
  // (not the detailed model's side frames, "bogie_1.side_frame_left").
  std::vector<std::string> bodies;
  for (const std::string& n : ts.names) {
    if (n.size() <= 2 || !n.ends_with(".x")) continue;
    std::string_view name(n.data(), n.size() - 2);
    if (name.starts_with("car_") && name.find('.') != std::string_view::npos) name.remove_prefix(name.find('.') + 1);
    if (name.find('.') == std::string_view::npos) bodies.push_back(n.substr(0, n.size() - 2));
  }
  auto is_wheelset = [](const std::string& b) {
    return b.starts_with("wheelset_") || b.find(".wheelset_") != std::string::npos;
  };

  // Lateral displacement: the trackers and every wheelset; on a curved
  // track each wheelset's offset from the alignment.
  const bool curved = !sc.track.alignment.empty();
  Table in;
  if (fs::exists(dir / "instruments.csv")) in = read_csv(dir / "instruments.csv");
  {
    std::vector<Series> s;
    const std::string lateral = curved ? ".offset" : ".y";
    for (const std::string& b : bodies)
      if (is_wheelset(b)) s.push_back({b + lateral, &ts.columns[size_t(ts.find(b + lateral))], {}});
    plot("lateral_displacement_wheelsets",
         sc.name + ": lateral displacement of the wheelsets" + (curved ? " from the alignment" : ""), time, s,
         {{curved ? "offset [m]" : "y [m]", range(2, int(s.size()))}});
    std::vector<Series> tr;
    for (const derail::InstrumentSpec& i : sc.instruments)
      if (i.type == "tracker" && in.find(i.name + ".y") >= 0)
        tr.push_back({i.name + ".y", &in.columns[size_t(in.find(i.name + ".y"))], {}});
    if (!tr.empty())
      plot("lateral_displacement_trackers", sc.name + ": lateral displacement of the trackers", in.columns[0],
           tr, {{"y [m]", range(2, int(tr.size()))}});
  }
  // X velocity and X displacement of the bodies.
  {
    std::vector<Series> s;
    for (const std::string& b : bodies) s.push_back({b + ".vx", &ts.columns[size_t(ts.find(b + ".vx"))], {}});
    for (const std::string& b : bodies) {
      const auto& x = ts.columns[size_t(ts.find(b + ".x"))];
      Series d{b + ".x - x0", nullptr, x};
      for (double& v : d.own) v -= x.front();
      s.push_back(d);
    }
    const int n = int(bodies.size());
    plot("x_velocity", sc.name + ": X velocity", time, {s.begin(), s.begin() + n}, {{"vx [m/s]", range(2, n)}});
    plot("x_displacement", sc.name + ": X displacement from t = 0", time, {s.begin() + n, s.end()},
         {{"x - x(0) [m]", range(2, n)}});
  }
  // Accelerations: per accelerometer, X, Y, Z through each filter [g].
  for (const derail::InstrumentSpec& i : sc.instruments) {
    if (i.type != "accelerometer" || in.names.empty() || sc.filters.empty()) continue;
    std::vector<Series> s;
    const char* axes[] = {"ax", "ay", "az"};
    for (int k = 0; k < 3; ++k)
      for (const derail::FilterSpec& f : sc.filters) {
        const auto& x = in.columns[size_t(in.find(i.name + "." + axes[k]))];
        const derail::LowPassFilter lp = f.cfc ? derail::cfc_filter(*f.cfc, sc.instrument_sample_rate())
                                               : derail::butterworth_lowpass(f.order, *f.butterworth,
                                                                             sc.instrument_sample_rate());
        Series ser{std::string(axes[k] + 1) + " " + f.name, nullptr,
                   f.zero_phase ? derail::filtfilt(lp, x) : derail::filter_causal(lp, x)};
        for (double& v : ser.own) v /= derail::kStandardGravity;
        s.push_back(std::move(ser));
      }
    const int nf = int(sc.filters.size());
    plot("acceleration_" + i.name, sc.name + ": acceleration of " + i.name + " (" + i.body + "), filtered",
         in.columns[0], s,
         {{"X [g]", range(2, nf)}, {"Y [g]", range(2 + nf, nf)}, {"Z [g]", range(2 + 2 * nf, nf)}});
  }
  // DCP wall forces.
  {
    std::vector<Series> s;
    for (std::size_t k = 0; k < ts.names.size(); ++k)
      if (ts.names[k].ends_with(".force") && ts.names[k].starts_with("dcp_")) {
        Series ser{ts.names[k] + " [kN]", nullptr, ts.columns[k]};
        for (double& v : ser.own) v /= 1e3;
        s.push_back(std::move(ser));
      }
    if (!s.empty())
      plot("dcp_force", sc.name + ": lateral force on the DCP walls", time, s, {{"force [kN]", range(2, int(s.size()))}});
  }
  // A train's coupler forces (+ drawing, - buffing).
  {
    std::vector<Series> s;
    for (std::size_t k = 0; k < ts.names.size(); ++k)
      if (ts.names[k].ends_with(".coupler_force")) {
        Series ser{ts.names[k] + " [kN]", nullptr, ts.columns[k]};
        for (double& v : ser.own) v /= 1e3;
        s.push_back(std::move(ser));
      }
    if (!s.empty())
      plot("coupler_force", sc.name + ": coupler forces (+ drawing, - buffing)", time, s,
           {{"force [kN]", range(2, int(s.size()))}});
  }
  // The alignment: in plan with the leading wheelset's path, and its
  // curvature and cant along the stations with the stations the leading
  // wheelset covered.
  if (curved) {
    const std::vector<derail::AlignmentSample> line = derail::sample_alignment(sc.track.alignment, 1.0);
    std::string text = "station,x,y,curvature [1/km],cant [mm]\n";
    for (const derail::AlignmentSample& a : line) {
      char row[160];
      std::snprintf(row, sizeof row, "%.3f,%.4f,%.4f,%.6f,%.2f\n", a.station, a.x, a.y, 1e3 * a.curvature, 1e3 * a.cant);
      text += row;
    }
    write_text(out / "alignment.csv", text);
    std::string first;  // the leading wheelset
    for (const std::string& b : bodies)
      if (is_wheelset(b)) { first = b; break; }
    const std::vector<Series> path = {{first + ".x", &ts.columns[size_t(ts.find(first + ".x"))], {}},
                                      {first + ".y", &ts.columns[size_t(ts.find(first + ".y"))], {}},
                                      {first + ".station", &ts.columns[size_t(ts.find(first + ".station"))], {}}};
    write_data(out / "alignment_path.csv", time, path);
    const std::string a = quote((out / "alignment.csv").string()), v = quote((out / "alignment_path.csv").string());
    gp += "set terminal pngcairo size 1200,900 noenhanced\n";
    gp += "set output " + quote((out / "alignment_plan.png").string()) + "\n";
    gp += "set title " + quote(sc.name + ": the alignment in plan and " + first + "'s path") + "\n";
    gp += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\n";
    gp += "plot " + a + " using 2:3 with lines lw 3 title 'centre line', " + v + " using 2:3 with lines title " +
          quote(first) + "\n";
    gp += "unset title\nset size noratio\nset output\n";
    pngs.push_back("alignment_plan.png");
    gp += "set terminal pngcairo size 1200,820 noenhanced\n";
    gp += "set output " + quote((out / "alignment_profile.png").string()) + "\n";
    gp += "set multiplot layout 2,1 title " + quote(sc.name + ": curvature and cant along the stations") + "\n";
    gp += "set xlabel 'station [m]'\n";
    // The stations the leading wheelset ran over, shaded.
    const auto& st = ts.columns[size_t(ts.find(first + ".station"))];
    char span[200];
    std::snprintf(span, sizeof span, "set obj 1 rect from %.3f, graph 0 to %.3f, graph 1 fc rgb '#dddddd' fs solid 0.5 behind\n",
                  st.front(), st.back());
    for (const auto& [label, col] : {std::pair{"curvature [1/km]", 4}, std::pair{"cant [mm]", 5}}) {
      gp += span;
      gp += std::string("set ylabel ") + quote(label) + "\nplot " + a + " using 1:" + std::to_string(col) +
            " with lines lw 2 title " + quote(label) + "\n";
    }
    gp += "unset obj 1\nunset multiplot\nset output\n";
    pngs.push_back("alignment_profile.png");
  }
  write_text(out / "plots.gp", gp);
  run_gnuplot(out / "plots.gp");
  return pngs;
}

std::vector<std::string> plot_sweep(const std::string& sweep_dir, const std::vector<std::string>& parameters,
                                    const std::vector<derail::SweepRow>& rows) {
  const fs::path out = fs::path(sweep_dir) / "plots";
  // The plotted parameters must be numbers (a swept name has no axis).
  const std::size_t axes = std::min<std::size_t>(parameters.size(), 2);
  for (const derail::SweepRow& r : rows)
    for (std::size_t i = 0; i < axes; ++i) {
      double v = 0;
      const std::string& t = r.values[i];
      if (std::from_chars(t.data(), t.data() + t.size(), v).ec != std::errc()) return {};
    }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw PlotError(out.string() + ": cannot create directory: " + ec.message());
  // The data: parameters, max lateral deviation [m], DCP peak [kN] (NaN
  // without walls), contained 1/0; a '#' header so gnuplot reads numbers only.
  // Over one parameter, in its order (a line through Monte Carlo samples).
  std::vector<derail::SweepRow> sorted = rows;
  if (axes == 1)
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
      return std::stod(a.values[0]) < std::stod(b.values[0]);
    });
  const fs::path data = out / "sweep.csv";
  {
    std::string text = "#";
    for (std::size_t i = 0; i < axes; ++i) text += parameters[i] + ",";
    text += "max_lateral_deviation,dcp_peak_force_kN,contained\n";
    for (const derail::SweepRow& r : sorted) {
      for (std::size_t i = 0; i < axes; ++i) text += r.values[i] + ",";
      derail::append_number(text, r.max_lateral_deviation);
      text += ",";
      if (r.has_dcp) derail::append_number(text, r.dcp_peak_force / 1e3);
      else text += "NaN";
      text += r.contained ? ",1\n" : ",0\n";
    }
    write_text(data, text);
  }
  std::string gp = "set datafile separator ','\nset grid\nset key outside bottom center horizontal\nset bmargin 6\n"
                   "set offsets graph 0.08, graph 0.08, graph 0.08, graph 0.08\n";
  std::vector<std::string> pngs;
  const bool any_dcp = std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.has_dcp; });
  const std::string d = quote(data.string());
  for (const auto& [name, col, label] :
       {std::tuple{std::string("max_lateral_deviation"), int(axes) + 1, std::string("max lateral deviation [m]")},
        std::tuple{std::string("dcp_peak_force"), int(axes) + 2, std::string("DCP peak force [kN]")}}) {
    if (col == int(axes) + 2 && !any_dcp) continue;
    const std::string c = std::to_string(col), flag = "$" + std::to_string(axes + 3);
    gp += "set terminal pngcairo size 1000,750 noenhanced\n";
    gp += "set output " + quote((out / (name + ".png")).string()) + "\n";
    gp += "set xlabel " + quote(parameters[0] + " [SI]") + "\n";
    if (axes == 2) {
      // A map: one filled square per case, its colour the value; an X on each case not contained.
      gp += "set ylabel " + quote(parameters[1] + " [SI]") + "\nset cblabel " + quote(label) + "\n";
      gp += "set palette rgbformulae 33,13,10\nset title " + quote(label + " over the sweep; X: not contained") + "\n";
      gp += "plot " + d + " using 1:2:" + c + " with points pointtype 5 pointsize 5 palette notitle, \\\n  " + d +
            " using 1:(" + flag + " == 0 ? $2 : NaN) with points pointtype 2 pointsize 3 linewidth 3 lc rgb 'black'"
            " title 'not contained'\n";
      gp += "unset cblabel\n";
    } else {
      gp += "set ylabel " + quote(label) + "\nset title " + quote(label + " over the sweep") + "\n";
      gp += "plot " + d + " using 1:" + c + " with linespoints pointtype 7 title " + quote(label) + ", \\\n  " + d +
            " using 1:(" + flag + " == 0 ? $" + c + " : NaN) with points pointtype 2 pointsize 3 linewidth 3"
            " lc rgb 'red' title 'not contained'\n";
    }
    gp += "set output\n";
    pngs.push_back(name + ".png");
  }
  write_text(out / "sweep.gp", gp);
  run_gnuplot(out / "sweep.gp");
  return pngs;
}

void plot_stability(const std::string& dir, double critical_speed_kmh) {
  const fs::path d(dir);
  const std::string csv = quote((d / "stability.csv").string());
  std::string gp = "set datafile separator ','\nset grid\nset key top left\n";
  gp += "set terminal pngcairo size 1200,600 noenhanced\n";
  gp += "set output " + quote((d / "stability.png").string()) + "\n";
  gp += "set title 'Ramp-down: hunting amplitude against speed'\n";
  gp += "set xlabel 'speed [km/h]'\nset ylabel 'largest wheelset |y| in 1 km/h [mm]'\n";
  if (critical_speed_kmh > 0) {
    char at[64];
    std::snprintf(at, sizeof at, "%.1f", critical_speed_kmh);
    gp += std::string("set arrow from ") + at + ", graph 0 to " + at + ", graph 1 nohead dashtype 2\n";
    gp += std::string("set label 'critical speed ") + at + " km/h' at " + at + ", graph 0.95 left offset 1,0\n";
  }
  gp += "plot " + csv + " using 1:2 with lines title 'any wheelset', " + csv +
        " using 1:3 with lines title 'leading wheelset'\nset output\n";
  write_text(d / "stability.gp", gp);
  run_gnuplot(d / "stability.gp");
}

}  // namespace derail_app
