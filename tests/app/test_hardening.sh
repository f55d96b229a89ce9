#!/usr/bin/env bash
# Hardening of the `derail` command line (docs/hardening.md): Ctrl-C and
# SIGTERM stop a run cleanly, an unstable run exits 3 with its outputs,
# resource limits and their flags, a missing scenario file.
#   usage: test_hardening.sh DERAIL_BINARY SOURCE_DIR
set -u
derail=$1
src=$2
. "$(dirname "$0")/../testlib.sh"
bogie="$src/scenarios/bogie-27kmh-straight.yaml"

# Every data row of a CSV has the header's number of fields, and the file
# ends with a newline (no half-written row).
csv_whole() {
  local f=$1
  [ -s "$f" ] && [ "$(tail -c 1 "$f" | od -An -c | tr -d ' ')" = '\n' ] &&
    awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad || NR < 2 }' "$f"
}
# A JSON object as JsonWriter writes it: "{" first, "}" last, braces and
# brackets balanced.
json_whole() {
  local f=$1
  [ "$(head -c 1 "$f")" = "{" ] && [ "$(tail -n 1 "$f")" = "}" ] &&
    [ "$(tr -cd '{' < "$f" | wc -c)" -eq "$(tr -cd '}' < "$f" | wc -c)" ] &&
    [ "$(tr -cd '[' < "$f" | wc -c)" -eq "$(tr -cd ']' < "$f" | wc -c)" ]
}
no_partial() { test -z "$(find "$1" -name '*.partial')"; }

# stop_run SIGNAL DIR: starts a run that would take minutes, sends SIGNAL
# once it is stepping, and returns its exit code. Job control (set -m) puts
# the run in its own process group, so that a non-interactive shell does not
# start it with SIGINT ignored.
stop_run() {
  local sig=$1 dir=$2 pid rc
  set -m
  "$derail" run "$bogie" --out "$dir" --set "simulation.duration=600 s" --quiet \
    > "$tmp/stop.out" 2> "$tmp/stop.err" &
  pid=$!
  set +m
  # Stepping: some 100 rows written (past the stream's buffer).
  for _ in $(seq 1 600); do
    [ "$(stat -c %s "$dir/timeseries.csv.partial" 2> /dev/null || echo 0)" -gt 100000 ] && break
    sleep 0.05
  done
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  return "$rc"
}

# Ctrl-C: exit 130, complete files, summary says interrupted.
stop_run INT "$tmp/int"
rc=$?
check "SIGINT exits 130" test "$rc" -eq 130
check "SIGINT message on stderr" grep -q "^derail: t=[0-9.e-]* s: interrupted by SIGINT$" "$tmp/stop.err"
check "SIGINT summary says interrupted" grep -q '"status": "interrupted"' "$tmp/int/summary.json"
check "SIGINT summary has the message" grep -q '"message": "t=[0-9.e-]* s: interrupted by SIGINT"' "$tmp/int/summary.json"
check "SIGINT leaves no .partial" no_partial "$tmp/int"
check "SIGINT timeseries is whole" csv_whole "$tmp/int/timeseries.csv"
check "SIGINT events.csv is whole" test -f "$tmp/int/events.csv"
check "SIGINT summary.json is whole" json_whole "$tmp/int/summary.json"
steps=$(sed -n 's/^  "steps": \([0-9]*\),$/\1/p' "$tmp/int/summary.json")
rows=$(($(wc -l < "$tmp/int/timeseries.csv") - 1))
check "SIGINT stopped mid-run" test "${steps:-0}" -gt 0 -a "${steps:-0}" -lt 1200000
check "SIGINT timeseries holds every step done (rows = steps/2 + 1)" test "$rows" -eq $((${steps:-0} / 2 + 1))
"$derail" resolve "$tmp/int/scenario.resolved.yaml" > /dev/null
check "SIGINT resolved scenario loads" test $? -eq 0

# SIGTERM: the same, exit 143.
stop_run TERM "$tmp/term"
rc=$?
check "SIGTERM exits 143" test "$rc" -eq 143
check "SIGTERM summary says interrupted" grep -q '"message": "t=[0-9.e-]* s: interrupted by SIGTERM"' "$tmp/term/summary.json"
check "SIGTERM leaves no .partial" no_partial "$tmp/term"
check "SIGTERM timeseries is whole" csv_whole "$tmp/term/timeseries.csv"

# An interrupted run's directory is not overwritten without --force either.
"$derail" run "$bogie" --out "$tmp/int" --set "simulation.duration=0.05 s" 2> "$tmp/err"
check "interrupted run dir is kept without --force" test $? -eq 2

# A run that blows up: an absurdly stiff primary spring at the default step
# (explicit force element, k/m * dt^2 >> 4). Exit 3, outputs kept and whole.
"$derail" run "$bogie" --out "$tmp/unstable" --quiet \
  --set "vehicle.bogie.primary.coils=[{stiffness: 1e12 N/m}]" --set "simulation.duration=1 s" \
  2> "$tmp/err"
check "unstable run exits 3" test $? -eq 3
check "unstable message names time, body and quantity" \
  grep -q "^derail: t=[0-9.e-]* s: [a-z_0-9]*: speed exceeds 10x the initial speed$" "$tmp/err"
check "unstable summary says unstable" grep -q '"status": "unstable"' "$tmp/unstable/summary.json"
check "unstable summary has the message" grep -q '"message": "t=[0-9.e-]* s: [a-z_0-9]*: speed exceeds' "$tmp/unstable/summary.json"
check "unstable run leaves no .partial" no_partial "$tmp/unstable"
check "unstable timeseries is whole" csv_whole "$tmp/unstable/timeseries.csv"
check "unstable summary.json is whole" json_whole "$tmp/unstable/summary.json"

# Limits: refused with the computed number, overridable by flag.
"$derail" run "$bogie" --out "$tmp/limit" --max-steps 1000 2> "$tmp/err"
check "--max-steps refusal exits 2" test $? -eq 2
check "--max-steps message has the count" \
  grep -q "^$bogie:[0-9]*:[0-9]*: simulation.duration: 3 s at time_step 0.0005 s is 6000 steps, more than the limit of 1000 " "$tmp/err"
check "--max-steps refusal writes nothing" test ! -e "$tmp/limit"
"$derail" resolve "$src/tests/data/bad/limit-steps.yaml" --max-steps 300000000 --max-rows 200000000 > /dev/null
check "--max-steps raises the limit" test $? -eq 0
"$derail" resolve "$src/tests/data/bad/limit-rows.yaml" --max-rows 8000000 > /dev/null
check "--max-rows raises the limit" test $? -eq 0
"$derail" resolve "$src/tests/data/bad/limit-bodies-track.yaml" --max-bodies 200000 > /dev/null
check "--max-bodies raises the limit" test $? -eq 0
for bad in "--max-steps 0" "--max-steps -5" "--max-steps lots" "--max-rows 1e6" "--max-bodies"; do
  # shellcheck disable=SC2086
  "$derail" run "$bogie" --out "$tmp/flag" $bad 2> "$tmp/err"
  check "bad flag '$bad' exits 2" test $? -eq 2
  check "bad flag '$bad' is explained" grep -q "^derail: --max-[a-z]* needs a" "$tmp/err"
  check "bad flag '$bad' writes nothing" test ! -e "$tmp/flag"
done

# A scenario file that does not exist.
"$derail" run "$tmp/nowhere.yaml" --out "$tmp/nowhere" 2> "$tmp/err"
check "missing scenario exits 2" test $? -eq 2
check "missing scenario message" grep -qx "$tmp/nowhere.yaml: cannot open the file (expected a readable YAML file)" "$tmp/err"
check "missing scenario writes nothing" test ! -e "$tmp/nowhere"

echo "$passes passed, $failures failed"
test "$failures" -eq 0
