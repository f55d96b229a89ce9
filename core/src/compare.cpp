#include "derail/compare.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace derail {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

double number(const std::string& text, const std::string& where) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw CompareError(where + ": '" + text + "' is not a number");
  return v;
}

}  // namespace

Trajectory read_trajectory(const std::string& run_dir, const std::string& body) {
  const std::string path = run_dir + "/timeseries.csv";
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw CompareError(path + ": cannot read");
  const std::vector<std::string> header = split(line);
  long ix = -1, iy = -1;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == body + ".x") ix = long(i);
    if (header[i] == body + ".y") iy = long(i);
  }
  if (header.empty() || header[0] != "time" || ix < 0 || iy < 0)
    throw CompareError(path + ": no columns time, " + body + ".x, " + body + ".y");
  Trajectory t;
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> cells = split(line);
    const std::string where = path + ":" + std::to_string(row);
    if (cells.size() != header.size())
      throw CompareError(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                         std::to_string(header.size()));
    t.t.push_back(number(cells[0], where));
    t.x.push_back(number(cells[size_t(ix)], where));
    t.y.push_back(number(cells[size_t(iy)], where));
  }
  return t;
}

double read_wall_time(const std::string& run_dir) {
  const std::string path = run_dir + "/summary.json";
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const std::string key = "\"wall_time\"";
  size_t p = text.find(key);
  if (!in || p == std::string::npos) throw CompareError(path + ": no wall_time");
  p = text.find_first_not_of(" :\t\n", p + key.size());
  const size_t end = text.find_first_of(",}\n ", p);
  return number(text.substr(p, end - p), path);
}

RunComparison compare_trajectories(const Trajectory& a, const Trajectory& b) {
  RunComparison c;
  const size_t n = std::min(a.t.size(), b.t.size());
  for (size_t i = 0; i < n; ++i) {
    // Sample times are written in shortest round-trip form: equal rates give equal times.
    if (std::abs(a.t[i] - b.t[i]) > 1e-9)
      throw CompareError("sample " + std::to_string(i) + " is at t = " + std::to_string(a.t[i]) +
                         " s in one run and " + std::to_string(b.t[i]) +
                         " s in the other (expected the same output.timeseries_rate)");
    const double dx = std::abs(a.x[i] - b.x[i]), dy = std::abs(a.y[i] - b.y[i]);
    if (dx > c.max_dx) c.max_dx = dx, c.t_dx = a.t[i];
    if (dy > c.max_dy) c.max_dy = dy, c.t_dy = a.t[i];
  }
  return c;
}

RunComparison compare_runs(const std::string& dir_a, const std::string& dir_b,
                           const std::string& body) {
  RunComparison c =
      compare_trajectories(read_trajectory(dir_a, body), read_trajectory(dir_b, body));
  c.wall_time_a = read_wall_time(dir_a);
  c.wall_time_b = read_wall_time(dir_b);
  return c;
}

}  // namespace derail
