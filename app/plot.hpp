// `derail plot RUN_DIR [--out DIR]`: PNG time histories of a finished run,
// drawn by gnuplot (Debian's gnuplot-nox) from a generated script.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "derail/sweep.hpp"

namespace derail_app {

// gnuplot could not be started or failed (exit 1).
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes OUT/<plot>.png, the data each one shows as OUT/<plot>.csv and the
// script OUT/plots.gp; returns the PNG names. Throws std::invalid_argument
// for a directory that is not a run's (bad input), PlotError when gnuplot
// is missing or fails.
std::vector<std::string> plot_run(const std::string& run_dir, const std::string& out_dir);

// A sweep's plots into SWEEP_DIR/plots/ (docs/sweeps.md): over the first two
// parameters, maps of the max lateral deviation and of the DCP peak force
// with the cases not contained marked; over one parameter, line plots.
// Each <plot>.png beside its data, sweep.csv, and the script sweep.gp.
// Returns the PNG names; none when a plotted parameter is not numeric.
std::vector<std::string> plot_sweep(const std::string& sweep_dir, const std::vector<std::string>& parameters,
                                    const std::vector<derail::SweepRow>& rows);

// The ramp-down's hunting amplitude against speed (docs/stability.md):
// DIR/stability.png from DIR/stability.csv (speed [km/h], largest |y| of any
// wheelset and of the leading one [mm]), the critical speed marked when one
// was found; the script DIR/stability.gp.
void plot_stability(const std::string& dir, double critical_speed_kmh);

}  // namespace derail_app
