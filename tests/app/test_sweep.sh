#!/usr/bin/env bash
# `derail sweep` and `sweep-merge` (docs/sweeps.md): results identical
# whatever --jobs, sharded + merged identical to unsharded, a stopped sweep
# resumes with only its missing cases, a directory of another sweep is
# refused, bad sweep files exit 2 with file:line:col and write nothing.
#   usage: test_sweep.sh DERAIL_BINARY SOURCE_DIR
set -u
derail=$1
src=$2
. "$(dirname "$0")/../testlib.sh"
tiny=$src/tests/data/sweeps/tiny.yaml
same() { cmp -s "$1" "$2"; }
outputs_same() {  # outputs_same DIR_A DIR_B: the compared outputs are byte-identical
  local f
  for f in cases.csv envelope.csv sweep.json; do cmp "$1/$f" "$2/$f" || return 1; done
}
ran() { grep -c "^  case [0-9]* ran:" "$1"; }

# --jobs 1 and --jobs 2.
"$derail" sweep "$tiny" --out "$tmp/j1" --jobs 1 > "$tmp/j1.log" 2>&1
check "jobs 1 exits 0" test $? -eq 0
"$derail" sweep "$tiny" --out "$tmp/j2" --jobs 2 --no-plot > "$tmp/j2.log" 2>&1
check "jobs 2 exits 0" test $? -eq 0
check "jobs 1 and 2: identical cases.csv, envelope.csv, sweep.json" outputs_same "$tmp/j1" "$tmp/j2"
check "jobs 1 and 2: identical case time series" \
  bash -c "for k in 0000 0001 0002 0003; do cmp '$tmp/j1/cases/'\$k/timeseries.csv '$tmp/j2/cases/'\$k/timeseries.csv || exit 1; done"
check "4 cases ran" test "$(ran "$tmp/j1.log")" -eq 4
check "cases.csv: a header and 4 rows" test "$(wc -l < "$tmp/j1/cases.csv")" -eq 5
check "cases.csv header" grep -q "^case,vehicle.speed,track.friction,weight,status,contained,max_lateral_deviation,max_lateral_deviation.wheelset_1," "$tmp/j1/cases.csv"
check "case 3: 27 km/h in SI, friction 0.35, weight 0.75, completed" grep -Eq "^3,7.5,0.35,0.75,completed,yes,.*,cases/0003$" "$tmp/j1/cases.csv"
check "envelope.csv header" grep -q "^time,cases,wheelset_1.y.max,wheelset_1.y.min,wheelset_1.y.mean,wheelset_2.y.max" "$tmp/j1/envelope.csv"
check "envelope: every row over 4 cases" bash -c "tail -n +2 '$tmp/j1/envelope.csv' | cut -d, -f2 | sort -u | grep -qx 4"
check "wall times only in timing.csv" bash -c "! grep -q wall '$tmp/j1/cases.csv' '$tmp/j1/sweep.json' && grep -q '^case,wall_time' '$tmp/j1/timing.csv'"
if command -v gnuplot > /dev/null; then
  check "the heat maps" test -s "$tmp/j1/plots/max_lateral_deviation.png"
  check "their data" test -s "$tmp/j1/plots/sweep.csv"
fi

# Shards 1/2 and 2/2, merged.
"$derail" sweep "$tiny" --out "$tmp/s1" --shard 1/2 --quiet && "$derail" sweep "$tiny" --out "$tmp/s2" --shard 2/2 --quiet
check "shards exit 0" test $? -eq 0
check "shard 1/2 ran cases 0 and 2" bash -c "test -d '$tmp/s1/cases/0000' -a -d '$tmp/s1/cases/0002' -a ! -e '$tmp/s1/cases/0001'"
"$derail" sweep-merge "$tmp/merged" "$tmp/s1" "$tmp/s2" --no-plot > "$tmp/merge.log" 2>&1
check "merge exits 0" test $? -eq 0
check "merged identical to unsharded" outputs_same "$tmp/j1" "$tmp/merged"
"$derail" sweep-merge "$tmp/half" "$tmp/s1" > /dev/null 2> "$tmp/half.err"
check "a missing shard: exit 2" test $? -eq 2
check "names the missing cases" grep -q "cases missing or incomplete in every shard: 1 3" "$tmp/half.err"
check "and writes nothing" test ! -e "$tmp/half"

# Stopped after one run (--stop-after), then resumed: only the 3 missing cases run.
"$derail" sweep "$tiny" --out "$tmp/r" --jobs 2 --stop-after 1 --no-plot > "$tmp/r1.log" 2>&1
check "stop-after: exit 0" test $? -eq 0
check "stop-after: one case ran" test "$(ran "$tmp/r1.log")" -eq 1
check "stop-after: no cases.csv yet" test ! -e "$tmp/r/cases.csv"
"$derail" sweep "$tiny" --out "$tmp/r" --jobs 2 --no-plot > "$tmp/r2.log" 2>&1
check "resume: exit 0" test $? -eq 0
check "resume: 1 skipped" test "$(grep -c "skipped: completed (already complete)" "$tmp/r2.log")" -eq 1
check "resume: 3 ran" test "$(ran "$tmp/r2.log")" -eq 3
check "resumed identical to uninterrupted" outputs_same "$tmp/j1" "$tmp/r"
"$derail" sweep "$tiny" --out "$tmp/r" --no-plot > "$tmp/r3.log" 2>&1
check "a complete sweep re-run runs nothing" test "$(ran "$tmp/r3.log")" -eq 0

# SIGTERM after the first case: cases of 8 s (some 0.5 s of wall time each), one job.
# (Sweep files made here name their base by its absolute path.)
rebase() { sed "s|base: .*|base: $src/scenarios/bogie-27kmh-straight.yaml|" "$@"; }
slow=$tmp/slow.yaml
sed 's/duration: 0.1 s/duration: 8 s/' "$tiny" | rebase > "$slow"
"$derail" sweep "$slow" --out "$tmp/t" --jobs 1 --no-plot > "$tmp/t1.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -e "$tmp/t/cases/0000/summary.json" ] && break; sleep 0.05; done
kill -TERM $pid
wait $pid
status=$?
check "SIGTERM: exit 143" test $status -eq 143
check "SIGTERM: case 0 complete" grep -Eq '"status": *"completed"' "$tmp/t/cases/0000/summary.json"
# The next case was running (its summary then says interrupted) or not yet started.
check "SIGTERM: no other case complete" \
  bash -c "! grep -Eqs '\"status\": *\"completed\"' '$tmp/t'/cases/000[123]/summary.json"
check "SIGTERM: no cases.csv" test ! -e "$tmp/t/cases.csv"
"$derail" sweep "$slow" --out "$tmp/t" --jobs 2 --no-plot > "$tmp/t2.log" 2>&1
check "after SIGTERM: resume exits 0" test $? -eq 0
check "after SIGTERM: case 0 skipped, 1-3 ran" \
  bash -c "grep -q '^  case 0 skipped' '$tmp/t2.log' && test \$(grep -c '^  case [123] ran:' '$tmp/t2.log') -eq 3"
[ $status -eq 143 ] || cat "$tmp/t1.log"

# A directory of another sweep is refused, untouched.
cp "$tmp/j1/cases.csv" "$tmp/before.csv"
sed 's/0.25, 0.75/0.5, 0.5/' "$tiny" | rebase > "$tmp/other.yaml"
"$derail" sweep "$tmp/other.yaml" --out "$tmp/j1" > /dev/null 2> "$tmp/other.err"
check "another sweep's directory: exit 2" test $? -eq 2
check "says so" grep -q "made by a different sweep" "$tmp/other.err"
check "and leaves it alone" same "$tmp/before.csv" "$tmp/j1/cases.csv"
"$derail" sweep-merge "$tmp/mixed" "$tmp/s1" "$tmp/j1" > /dev/null 2>&1
check "a whole sweep's directory merges as a shard of it" test $? -eq 0
mkdir "$tmp/o2" && "$derail" sweep "$tmp/other.yaml" --out "$tmp/o2" --shard 2/2 --quiet
"$derail" sweep-merge "$tmp/mixed2" "$tmp/s1" "$tmp/o2" > /dev/null 2> "$tmp/mixed.err"
check "merge of shards of different sweeps: exit 2" test $? -eq 2
check "says so" grep -q "from a different sweep" "$tmp/mixed.err"

# Bad sweep files: exit 2, file:line:col, nothing written.
bad() {  # bad NAME FILE EXPECTED_ERROR_REGEX
  "$derail" sweep "$2" --out "$tmp/bad-$1" > /dev/null 2> "$tmp/bad-$1.err"
  check "$1: exit 2" test $? -eq 2
  check "$1: the error" grep -Eq "$3" "$tmp/bad-$1.err"
  check "$1: nothing written" test ! -e "$tmp/bad-$1"
}
bad value "$src/tests/data/sweeps/bad-value.yaml" \
  "bad-value.yaml:4:28: parameters.vehicle.speed\[1\]: unit 'kg' is a mass \(expected a velocity \[m/s\]\) \(sweep case 1\)$"
bad range "$src/tests/data/sweeps/bad-range.yaml" \
  "bad-range.yaml:4:53: parameters.vehicle.speed.step: is a time \(expected a velocity, as from\)$"
"$derail" sweep "$tiny" --out "$tmp/bad-shard" --shard 3/2 > /dev/null 2> "$tmp/bad-shard.err"
check "--shard 3/2: exit 2" test $? -eq 2
check "--shard 3/2: nothing written" test ! -e "$tmp/bad-shard"
"$derail" sweep "$tiny" --out "$tmp/bad-shard" --shard 0/2 > /dev/null 2> "$tmp/bad-shard0.err"
check "--shard 0/2: exit 2, I is 1-based" bash -c "test $? -eq 2 && grep -q 'I is 1-based' '$tmp/bad-shard0.err'"
check "--shard 0/2: nothing written" test ! -e "$tmp/bad-shard"

echo "$passes passed, $failures failed"
[ $failures -eq 0 ]
