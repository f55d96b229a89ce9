#include "sweep_cmd.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "derail/run.hpp"
#include "derail/sweep.hpp"
#include "plot.hpp"
#include "signals.hpp"

namespace derail_app {
namespace {

constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kSignalBase = 128;

struct SweepArgs {
  std::vector<std::string> positional;
  std::string out;
  int jobs = 1;
  derail::Shard shard;
  bool force = false, quiet = false, no_plot = false;
  long stop_after = 0;
};

class SweepUsage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

long positive(const std::string& opt, const std::string& v) {
  std::size_t used = 0;
  long n = 0;
  try {
    n = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || n < 1) throw SweepUsage(opt + " needs a positive integer, got '" + v + "'");
  return n;
}

SweepArgs parse(int argc, char** argv) {
  SweepArgs a;
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw SweepUsage(s + " needs a value");
      return argv[++i];
    };
    if (s == "--out") a.out = next();
    else if (s == "--jobs") a.jobs = int(std::min(positive(s, next()), 1024L));
    else if (s == "--stop-after") a.stop_after = positive(s, next());
    else if (s == "--shard") {
      // I/N with 1 <= I <= N: 1-based, as Slurm's arrays usually are (--array=1-N).
      const std::string v = next();
      const auto slash = v.find('/');
      if (slash == std::string::npos) throw SweepUsage("--shard needs I/N (1-based, e.g. 1/4), got '" + v + "'");
      if (v.substr(0, slash) == "0")
        throw SweepUsage("--shard " + v + ": I is 1-based (expected 1 <= I <= N; a 0-based Slurm array "
                         "task I runs as --shard $((I+1))/N)");
      a.shard.index = int(positive("--shard", v.substr(0, slash)));
      a.shard.count = int(positive("--shard", v.substr(slash + 1)));
      if (a.shard.index > a.shard.count)
        throw SweepUsage("--shard " + v + ": I is above N (expected 1 <= I <= N, 1-based)");
    } else if (s == "--force") a.force = true;
    else if (s == "--quiet") a.quiet = true;
    else if (s == "--no-plot") a.no_plot = true;
    else if (s.rfind("--", 0) == 0) throw SweepUsage("unknown option " + s);
    else a.positional.push_back(s);
  }
  return a;
}

// "[#########-----------] 12/40 cases  ETA 35 s" on a terminal, rewritten in place.
class Bar {
 public:
  explicit Bar(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  void clear() {
    if (shown_) std::fprintf(stderr, "\r%78s\r", "");
  }
  void show(const derail::SweepCaseEvent& e) {
    if (!on_) return;
    if (!e.skipped) ++ran_;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int width = 30, filled = int(double(width) * double(e.done) / double(std::max<std::size_t>(e.total, 1)));
    std::string bar(std::size_t(filled), '#');
    bar += std::string(std::size_t(width - filled), '-');
    std::fprintf(stderr, "\r  [%s] %zu/%zu cases", bar.c_str(), e.done, e.total);
    if (ran_ > 0) std::fprintf(stderr, "  ETA %.0f s   ", t / double(ran_) * double(e.total - e.done));
    shown_ = true;
  }

 private:
  bool on_, shown_ = false;
  std::size_t ran_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// The plots, unless --no-plot: a missing gnuplot is exit 1, outputs kept.
int plots(const SweepArgs& a, const std::string& dir, const derail::SweepPlan& plan,
          const std::vector<derail::SweepRow>& rows) {
  if (a.no_plot) return kOk;
  try {
    const auto pngs = plot_sweep(dir, plan.parameters, rows);
    if (!a.quiet) {
      std::cout << "  plots/:";
      for (const auto& p : pngs) std::cout << " " << p;
      std::cout << (pngs.empty() ? " none (a plotted parameter is not a number)\n" : "\n");
    }
  } catch (const PlotError& e) {
    std::cerr << "derail: plot: " << e.what() << " (the sweep's outputs are written)\n";
    return kFailure;
  }
  return kOk;
}

int cmd_sweep(const SweepArgs& a) {
  if (a.positional.size() != 1) throw SweepUsage("sweep takes one SWEEP file");
  if (a.out.empty()) throw SweepUsage("sweep needs --out DIR");
  // Every case validated before anything is written or run.
  const derail::PreparedSweep sw = derail::prepare_sweep(derail::load_sweep(a.positional[0]), {}, a.jobs);
  const std::size_t n = sw.scenarios.size();
  if (!a.quiet)
    std::cout << "derail sweep: " << sw.plan.name << ": " << n << " cases"
              << (a.shard.count > 1 ? ", shard " + std::to_string(a.shard.index) + "/" + std::to_string(a.shard.count) : "")
              << ", " << a.jobs << " job(s), into " << a.out << "\n";
  Bar bar(!a.quiet && isatty(STDERR_FILENO));
  derail::SweepRunOptions o;
  o.out_dir = a.out;
  o.jobs = a.jobs;
  o.shard = a.shard;
  o.force = a.force;
  o.stop = &g_stop;
  o.stop_after = a.stop_after;
  o.on_case = [&](const derail::SweepCaseEvent& e) {
    if (!a.quiet) {
      bar.clear();
      std::printf("  case %zu %s: %s", e.index, e.skipped ? "skipped" : "ran", e.status.c_str());
      if (e.skipped) std::printf(" (already complete)\n");
      else std::printf(" (%.2f s)\n", e.wall_time);
      std::fflush(stdout);
    }
    bar.show(e);
  };
  install_stop_handlers();
  const derail::SweepRunResult r = derail::run_sweep(sw, o);
  bar.clear();
  if (!r.complete() && g_stop.load() != 0) {
    std::cerr << "derail: sweep interrupted: " << r.remaining
              << " case(s) not complete; run the same command again to resume\n";
    return kSignalBase + g_stop.load();
  }
  if (!r.complete()) {
    if (!a.quiet)
      std::cout << "derail sweep: stopped after " << r.ran << " run(s) (--stop-after); " << r.remaining
                << " case(s) not complete; run again to resume\n";
    return kOk;
  }
  if (!a.quiet)
    std::cout << "derail sweep: " << r.ran << " ran, " << r.skipped << " skipped; wrote cases.csv, envelope.csv, "
              << "timing.csv, sweep.json in " << a.out << "\n";
  // A shard plots nothing: its merge does.
  if (a.shard.count > 1) return kOk;
  return plots(a, a.out, sw.plan, r.rows);
}

int cmd_merge(const SweepArgs& a) {
  if (a.positional.size() < 2) throw SweepUsage("sweep-merge takes OUT and one or more SHARD_DIRs");
  if (!a.out.empty() || a.jobs != 1 || a.shard.count != 1 || a.force || a.stop_after)
    throw SweepUsage("sweep-merge takes only OUT SHARD_DIR... [--no-plot] [--quiet]");
  const std::vector<std::string> shards(a.positional.begin() + 1, a.positional.end());
  derail::SweepPlan plan;
  std::vector<derail::SweepRow> rows;
  try {
    rows = derail::merge_sweep(a.positional[0], shards, &plan, nullptr);
  } catch (const std::invalid_argument& e) {
    std::cerr << "derail: sweep-merge: " << e.what() << "\n";
    return kBadInput;
  }
  if (!a.quiet)
    std::cout << "derail sweep-merge: " << plan.name << ": " << rows.size() << " cases from " << shards.size()
              << " shard(s) into " << a.positional[0] << "\n";
  return plots(a, a.positional[0], plan, rows);
}

}  // namespace

int sweep_main(int argc, char** argv, const std::string& usage) {
  try {
    const SweepArgs a = parse(argc, argv);
    return std::strcmp(argv[1], "sweep") == 0 ? cmd_sweep(a) : cmd_merge(a);
  } catch (const SweepUsage& e) {
    std::cerr << "derail: " << e.what() << "\n" << usage;
    return kBadInput;
  }
}

}  // namespace derail_app
