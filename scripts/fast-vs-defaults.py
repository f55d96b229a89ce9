#!/usr/bin/env python3
"""The fast configuration against the defaults on a chaotic derailment
(issue 15, must-hold 3): how far does the path move, and is it further
than the defaults' own path moves?

For a scenario it runs `derail check` N times in each configuration, the
derailment device moved by k x 0.05 mm (k = 0 .. N-1), a shift no test
could see, so that each run is one sample of the chaotic path. It prints,
per configuration, how many runs keep `contained` and how many `expect:`
limits (one-run bands) each run misses; and for every lateral deviation
and the DCP design load, the two configurations' means and spreads and
Welch's t of their difference.

Usage (from the repository, after scripts/build.sh):

    python3 scripts/fast-vs-defaults.py SCENARIO [--runs 30] [--jobs 2]

The wagon onto DCP 1 with 30 runs takes some 20 s on 2 cores, the freight
train with 16 some 30 s.
"""
import argparse
import concurrent.futures
import math
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DERAIL = os.path.join(ROOT, "build", "app", "derail")
FAST = ["--set", "contact.method=table", "--set", "simulation.narrow_phase=closed_form",
        "--set", "simulation.track_pairs=station"]
SHIFT = 0.05e-3  # [m] the device's shift from run to run
VALUE = re.compile(r"\.\.\.\s+\S+\s+(?:m|kN)\s+(\S+)\s+(?:m|kN)")


def device_position(path):
    """The device's position [m], as `derail resolve` gives it (SI units)."""
    out = subprocess.run([DERAIL, "resolve", path], capture_output=True, text=True, check=True).stdout
    block = out.split("\nderailment_device:\n", 1)[1]
    return float(re.search(r"^  position: (\S+) m$", block, re.M).group(1))


def check(scenario, position, fast):
    args = [DERAIL, "check", scenario, "--set", f"derailment_device.position={position:.6f} m"]
    out = subprocess.run(args + (FAST if fast else []), capture_output=True, text=True).stdout
    missed, contained, values = 0, None, {}
    for line in out.splitlines():
        fields = line.split()
        if line.rstrip().endswith("FAILED"):
            missed += 1
        if len(fields) > 2 and fields[1] == "contained":
            contained = line.rstrip().endswith("ok")
        m = VALUE.search(line)
        if m and fields[1] == "dcp_peak_force":
            values["dcp_peak_force"] = float(m.group(1))
        elif m and fields[1] == "max_lateral_deviation":
            values["max_lateral_deviation " + fields[2]] = float(m.group(1))
    return missed, contained, values


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scenario")
    p.add_argument("--runs", type=int, default=30)
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    if not os.access(DERAIL, os.X_OK):
        sys.exit(f"fast-vs-defaults: {DERAIL} missing: run scripts/build.sh")
    base = device_position(a.scenario)
    jobs = [(k, fast) for k in range(a.runs) for fast in (False, True)]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = dict(zip(jobs, pool.map(lambda j: check(a.scenario, base + j[0] * SHIFT, j[1]), jobs)))
    names = {False: "defaults", True: "fast"}
    print(f"{os.path.basename(a.scenario)}: {a.runs} runs a configuration, the device at "
          f"{base:.3f} m + k x {SHIFT * 1e3:.2f} mm")
    for fast in (False, True):
        runs = [results[(k, fast)] for k in range(a.runs)]
        kept = sum(1 for r in runs if r[1])
        missed = [r[0] for r in runs]
        print(f"  {names[fast]:8s}: contained in {kept} of {a.runs}; limits missed a run: "
              f"mean {statistics.mean(missed):.1f}, {min(missed)}-{max(missed)} (k = 0: {runs[0][0]})")
    rows = []
    for key in results[(0, False)][2]:
        d = [results[(k, False)][2][key] for k in range(a.runs)]
        f = [results[(k, True)][2][key] for k in range(a.runs)]
        se = math.sqrt(statistics.variance(d) / len(d) + statistics.variance(f) / len(f))
        t = (statistics.mean(f) - statistics.mean(d)) / se if se > 0 else 0.0
        rows.append((abs(t), key, d, f, t))
    rows.sort(reverse=True)
    print(f"  {len(rows)} quantities; |t| > 2 at {sum(1 for r in rows if r[0] > 2)} "
          f"(by chance some {0.046 * len(rows):.1f}), |t| > 3 at {sum(1 for r in rows if r[0] > 3)}:")
    for _, key, d, f, t in rows[:8]:
        print(f"    {key:42s} defaults {statistics.mean(d):9.4g} ± {statistics.stdev(d):8.3g}   "
              f"fast {statistics.mean(f):9.4g} ± {statistics.stdev(f):8.3g}   t {t:+.2f}")


if __name__ == "__main__":
    main()
