#!/usr/bin/env bash
# Sweep throughput (docs/sweeps.md#throughput): the shipped sweep with
# --jobs 1, then --jobs 2, each from an empty directory, no plots; prints
# wall time, cases per minute, the scaling ratio and the load average
# before and after each, and checks that both gave the same bytes.
#   usage: bench-sweep.sh [DERAIL_BINARY] [SWEEP]
set -euo pipefail
cd "$(dirname "$0")/.."
derail=${1:-./build/app/derail}
sweep=${2:-scenarios/sweeps/speed-x-dcp1-offset.yaml}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
load() { cut -d' ' -f1 /proc/loadavg; }
declare -A wall
for jobs in 1 2; do
  before=$(load)
  start=$(date +%s.%N)
  "$derail" sweep "$sweep" --out "$out/j$jobs" --jobs "$jobs" --quiet --no-plot
  wall[$jobs]=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  cases=$(( $(wc -l < "$out/j$jobs/cases.csv") - 1 ))
  printf -- "--jobs %d: %d cases in %.2f s = %.0f cases/min (load average %s -> %s)\n" "$jobs" "$cases" \
    "${wall[$jobs]}" "$(awk -v n="$cases" -v w="${wall[$jobs]}" 'BEGIN { print n * 60 / w }')" "$before" "$(load)"
done
printf "scaling: %.2fx\n" "$(awk -v a="${wall[1]}" -v b="${wall[2]}" 'BEGIN { print a / b }')"
for f in cases.csv envelope.csv sweep.json; do cmp "$out/j1/$f" "$out/j2/$f"; done
echo "identical cases.csv, envelope.csv, sweep.json"
