// The time-step check (`derail step-check`): one scenario run at its time
// step and at successive halvings, and whether what a designer reads from
// it (containment, derailment, the DCP design load, the peaks) stays the
// same. Fixed-step integration carries an error that shrinks with the
// step; near a tipping point, or where a wall just holds a vehicle, it can
// decide the outcome (docs/alignment.md, "Over-speed onto DCPs"): this is
// how a user finds that out for a scenario of their own.
#pragma once

#include <string>
#include <vector>

#include "derail/run.hpp"

namespace derail {

// The bounds on a numeric figure's relative change per halving (issue 14's
// convergence bounds): 10 % for the first halving, 5 % for each next one.
constexpr double kFirstHalvingBound = 0.10;
constexpr double kNextHalvingBound = 0.05;

struct StepFigure {
  std::string name;   // "contained", "dcp_design_load", "body.butterworth-40Hz.y", ...
  std::string unit;   // "" (a yes/no or a count), "s", "N", "m", "g"
  bool outcome = false;        // a yes (1) / no (0) figure
  // An outcome that is the scenario's answer (contained, derailed, a DCP
  // struck): it must be the same at every step. The others (an anchorage
  // yielded, a sleeper broken) are a peak past a strength, and flip with
  // the sample when the peak is near it.
  bool answer = false;
  std::vector<double> values;  // per step; NaN where the run has none (no wheel came off)
  // Per halving (numeric figures with a value at every step): the change
  // relative to the coarser step's value, or to a level below which the
  // figure is negligible (0.1 g, 1 mm, 1 kN, 1 ms, 1), whichever is larger.
  std::vector<double> changes;
  // "same" / "differs" (outcomes); "converged" (every change within its
  // bound), "moves" (not), "differs" (a value at some steps only), "-"
  // (none at any step).
  std::string verdict;
};

struct StepCheck {
  std::vector<double> steps;          // [s] the scenario's first, then halved
  std::vector<std::string> statuses;  // per step: the run's status
  std::vector<StepFigure> figures;
  // Every run completed and every answer outcome is the same at every step.
  bool outcomes_agree() const;
  // ... and so is every other outcome.
  bool thresholds_agree() const;
};

// The steps of a check: `step`, step / 2, ... (`halvings` + 1 of them).
std::vector<double> halved_steps(double step, int halvings);

// A step as the check names it (its run's directory dt-<label>, its CSV
// column dt_<label>): "0.25ms".
std::string step_label(double step);

// Compares the runs of one scenario at `steps` (runs[i] at steps[i]): the
// outcomes (contained, derailed, a DCP struck, an anchorage yielded, a
// sleeper broken) and the figures (first wheel off, DCP design load,
// largest lateral deviation, wheel lift, sleepers broken, every instrument
// metric). A figure one run lacks (an instrument) is NaN there.
StepCheck compare_steps(const std::vector<double>& steps, const std::vector<RunResult>& runs);

// step-check.csv: figure, unit, a value per step (dt_<step in ms>), a
// change per halving, verdict; numbers in shortest round-trip form.
std::string step_check_csv(const StepCheck& check);

}  // namespace derail
