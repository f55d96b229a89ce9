#!/usr/bin/env bash
# Command-line behaviour of `derail`: exit codes, error format, nothing
# written on bad input, no overwrite without --force, progress on a terminal.
#   usage: test_cli.sh DERAIL_BINARY SOURCE_DIR
set -u
derail=$1
src=$2
. "$(dirname "$0")/../testlib.sh"

# A scenario with an unknown key on line 3: exit 2, file:line:col message, no output dir.
cat > "$tmp/bad.yaml" <<'YAML'
name: bad
simulation:
  durration: 1 s
YAML
"$derail" run "$tmp/bad.yaml" --out "$tmp/out-bad" 2> "$tmp/err"
check "bad scenario exits 2" test $? -eq 2
check "error names file, line 3 and the key" grep -q "^$tmp/bad.yaml:3:3: simulation.durration: " "$tmp/err"
check "bad scenario writes nothing" test ! -e "$tmp/out-bad"

# A bare number where a unit is required.
# (The copy sits beside a link to assets/ so that its profile paths resolve.)
mkdir "$tmp/scenarios" && ln -s "$src/assets" "$tmp/assets"
sed "s/speed: 52 km\/h /speed: 52 /" "$src/scenarios/wagon-52kmh-straight.yaml" > "$tmp/scenarios/bare.yaml"
line=$(grep -n "  speed: 52 " "$tmp/scenarios/bare.yaml" | cut -d: -f1)
"$derail" run "$tmp/scenarios/bare.yaml" --out "$tmp/out-bare" 2> "$tmp/err"
check "bare number exits 2" test $? -eq 2
check "bare number message has line and key" grep -q "^$tmp/scenarios/bare.yaml:$line:[0-9]*: vehicle.speed: a bare number needs a unit" "$tmp/err"
check "bare number writes nothing" test ! -e "$tmp/out-bare"

# A good run (shortened) writes its three files.
scenario="$src/scenarios/bogie-27kmh-straight.yaml"
"$derail" run "$scenario" --out "$tmp/run" --set "simulation.duration=0.1 s" > "$tmp/stdout"
check "run exits 0" test $? -eq 0
for f in timeseries.csv summary.json scenario.resolved.yaml; do
  check "run writes $f" test -s "$tmp/run/$f"
done
check "no partial files left" test -z "$(find "$tmp/run" -name '*.partial')"
check "summary says completed" grep -q '"status": "completed"' "$tmp/run/summary.json"
check "one-screen summary printed" grep -q "max wheel normal force" "$tmp/stdout"
check "timeseries has 101 rows + header" test "$(wc -l < "$tmp/run/timeseries.csv")" -eq 102

# A derailment onto a DCP (the main job's, shortened): the summary gives the
# design load as summary.json has it, the sleepers broken, each accelerometer's
# filtered peaks and whether the wagon was contained.
"$derail" run "$src/scenarios/wagon-52kmh-dcp1.yaml" --out "$tmp/dcp" --no-render \
  --set "simulation.duration=1.0 s" > "$tmp/dcp.txt"
check "dcp run exits 0" test $? -eq 0
peak=$(python3 -c "import json; print('%.3f' % (max(c['peak_force'] for c in json.load(open('$tmp/dcp/summary.json'))['dcp_load_cells']) / 1e3))")
check "design load line is the anchorage peak ($peak kN)" grep -qE "^  dcp_1 design load \(anchorage\) +$peak kN" "$tmp/dcp.txt"
check "sleepers broken line" grep -qE "^  sleepers broken +[0-9]+$" "$tmp/dcp.txt"
check "bolster 40 Hz peaks line" grep -qE "^  peak bolster_1, butterworth-40Hz +x [0-9.]+ y [0-9.]+ z [0-9.]+ g$" "$tmp/dcp.txt"
contained=$(python3 -c "import json; print('contained' if json.load(open('$tmp/dcp/summary.json'))['containment']['contained'] else 'NOT CONTAINED')")
check "containment line ($contained)" grep -q "^  $contained" "$tmp/dcp.txt"

# The resolved scenario is itself a valid scenario.
"$derail" resolve "$tmp/run/scenario.resolved.yaml" > /dev/null
check "resolved scenario loads again" test $? -eq 0

# An existing directory is not overwritten without --force.
cp "$tmp/run/timeseries.csv" "$tmp/before.csv"
echo keep > "$tmp/run/notes.txt"
"$derail" run "$scenario" --out "$tmp/run" --set "simulation.duration=0.05 s" 2> "$tmp/err"
check "existing dir exits 2" test $? -eq 2
check "existing dir message" grep -q "use --force" "$tmp/err"
check "existing outputs untouched" cmp -s "$tmp/before.csv" "$tmp/run/timeseries.csv"
"$derail" run "$scenario" --out "$tmp/run" --set "simulation.duration=0.05 s" --force > /dev/null
check "--force exits 0" test $? -eq 0
check "--force replaced the run" test "$(wc -l < "$tmp/run/timeseries.csv")" -eq 52
check "--force keeps the user's other files" test -f "$tmp/run/notes.txt"

# Progress: a line on a terminal for a run of more than a second of wall
# time (here the frames make it one), none when stderr is not a terminal.
# `script` (util-linux, essential in Debian) gives the run a terminal.
long=(run "$scenario" --set "simulation.duration=1.2 s" --force)
script -qec "$(printf '%q ' "$derail" "${long[@]}" --out "$tmp/tty")" /dev/null > "$tmp/tty.txt"
check "run on a terminal exits 0" test $? -eq 0
check "progress line on a terminal" grep -q "x real time  ETA" "$tmp/tty.txt"
check "summary after the progress line" grep -q "max wheel normal force" "$tmp/tty.txt"
"$derail" "${long[@]}" --out "$tmp/notty" > /dev/null 2> "$tmp/notty.err"
check "no progress without a terminal" bash -c "! grep -q ETA '$tmp/notty.err'"
check "no terminal, same outputs" cmp -s "$tmp/tty/timeseries.csv" "$tmp/notty/timeseries.csv"

# Usage errors.
"$derail" frobnicate 2> /dev/null
check "unknown command exits 2" test $? -eq 2
"$derail" run "$scenario" 2> /dev/null
check "run without --out exits 2" test $? -eq 2
"$derail" help > /dev/null
check "help exits 0" test $? -eq 0

# stability: a short ramp-down of one high-speed trailer, stable at 300 km/h
# (its critical speed is far above): the run, the amplitude table and plot.
hst="$src/scenarios/ktx-like-300kmh-straight.yaml"
"$derail" stability "$hst" --out "$tmp/stab" --from "300 km/h" --to "290 km/h" --deceleration "5 m/s^2" \
  --set train=null --set expect=null > "$tmp/stdout" 2> "$tmp/err"
check "stability exits 0" test $? -eq 0
check "stability says the critical speed lies above the start" grep -q "critical speed lies above 300.0 km/h" "$tmp/stdout"
check "stability summary has the ramp-down" grep -q '"result": "stable"' "$tmp/stab/summary.json"
check "stability writes stability.csv" grep -q "^speed_kmh,amplitude_mm,leading_mm$" "$tmp/stab/stability.csv"
check "stability plots stability.png" test -s "$tmp/stab/stability.png"
"$derail" stability "$hst" --out "$tmp/stab-bad" --from "300 km/h" --to "310 km/h" 2> "$tmp/err"
check "stability refuses a ramp up (exit 2)" test $? -eq 2
check "stability ramp-up message" grep -q "^derail: --to must be below --from" "$tmp/err"
check "stability ramp-up writes nothing" test ! -e "$tmp/stab-bad"
"$derail" stability "$hst" --out "$tmp/stab-bad" --from "300 kg" --to "290 km/h" 2> "$tmp/err"
check "stability refuses a speed in kg (exit 2)" test $? -eq 2
check "stability names the option" grep -q "^derail: --from '300 kg': " "$tmp/err"

# step-check: the derailing wagon's first 0.5 s at 0.5 and 0.25 ms (one
# halving): a run per step, the comparison, and the same outcomes (exit 0).
dcp1="$src/scenarios/wagon-52kmh-dcp1.yaml"
"$derail" step-check "$dcp1" --out "$tmp/steps" --halvings 1 --set "simulation.duration=0.5 s" > "$tmp/stdout" 2> "$tmp/err"
check "step-check exits 0 when the outcomes agree" test $? -eq 0
check "step-check runs each step" test -s "$tmp/steps/dt-0.5ms/summary.json" -a -s "$tmp/steps/dt-0.25ms/summary.json"
check "step-check renders no frames" test ! -e "$tmp/steps/dt-0.5ms/frames"
check "step-check writes step-check.csv" grep -q "^figure,unit,dt_0.5ms,dt_0.25ms,change_1,verdict$" "$tmp/steps/step-check.csv"
check "step-check compares the derailment" grep -q "^derailed,,1,1,,same$" "$tmp/steps/step-check.csv"
check "step-check says the outcomes agree" grep -q "every outcome the same at every step" "$tmp/stdout"
"$derail" step-check "$dcp1" --out "$tmp/steps" --halvings 1 --set "simulation.duration=0.5 s" 2> "$tmp/err"
check "step-check refuses an existing DIR without --force (exit 2)" test $? -eq 2
"$derail" step-check "$dcp1" --out "$tmp/steps-2" --halvings 1 --jobs 2 --set "simulation.duration=0.5 s" --quiet
check "step-check --jobs 2 exits 0" test $? -eq 0
check "step-check --jobs 2 gives the same bytes" cmp -s "$tmp/steps/step-check.csv" "$tmp/steps-2/step-check.csv"
"$derail" step-check "$dcp1" --out "$tmp/steps-bad" --halvings 7 2> "$tmp/err"
check "step-check refuses 7 halvings (exit 2)" test $? -eq 2
check "step-check names --halvings" grep -q "^derail: --halvings: at most 6" "$tmp/err"
"$derail" step-check "$dcp1" --out "$tmp/steps-bad" --halvings 3 --max-steps 5000 --set "simulation.duration=0.5 s" 2> "$tmp/err"
check "step-check validates every step's run first (exit 2)" test $? -eq 2
check "step-check's refused run writes nothing" test ! -e "$tmp/steps-bad"

echo "$passes passed, $failures failed"
test "$failures" -eq 0
