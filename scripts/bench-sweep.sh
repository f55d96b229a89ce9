#!/usr/bin/env bash
# Sweep throughput (docs/sweeps.md#throughput): the shipped sweep with
# --jobs 1, then --jobs 2, each from an empty directory, no plots; prints
# wall and CPU time, cases per minute, the scaling ratio and the load
# average before and after each, and checks that both gave the same bytes.
#   usage: bench-sweep.sh [DERAIL_BINARY] [SWEEP]
set -euo pipefail
cd "$(dirname "$0")/.."
derail=${1:-./build/app/derail}
sweep=${2:-scenarios/sweeps/speed-x-dcp1-offset.yaml}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
load() { cut -d' ' -f1 /proc/loadavg; }
declare -A wall
TIMEFORMAT='%R %U %S'
for jobs in 1 2; do
  before=$(load)
  { time "$derail" sweep "$sweep" --out "$out/j$jobs" --jobs "$jobs" --quiet --no-plot; } 2> "$out/time$jobs"
  read -r real user sys < "$out/time$jobs"
  wall[$jobs]=$real
  cases=$(( $(wc -l < "$out/j$jobs/cases.csv") - 1 ))
  awk -v j="$jobs" -v n="$cases" -v w="$real" -v u="$user" -v s="$sys" -v a="$before" -v b="$(load)" 'BEGIN {
    printf "--jobs %d: %d cases in %.2f s = %.0f cases/min, CPU %.2f s (load average %s -> %s)\n",
           j, n, w, n * 60 / w, u + s, a, b }'
done
awk -v a="${wall[1]}" -v b="${wall[2]}" 'BEGIN { printf "scaling: %.2fx\n", a / b }'
for f in cases.csv envelope.csv sweep.json; do cmp "$out/j1/$f" "$out/j2/$f"; done
echo "identical cases.csv, envelope.csv, sweep.json"
