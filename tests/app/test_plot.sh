#!/usr/bin/env bash
# `derail plot`: non-empty PNGs from a short run, the DCP force plot from a
# run with a wall, exit 2 on a directory that is not a run, exit 1 with a
# clear message when gnuplot is missing.
#   usage: test_plot.sh DERAIL_BINARY SOURCE_DIR
set -u
derail=$1
src=$2
. "$(dirname "$0")/../testlib.sh"
is_png() { test -s "$1" && test "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a"; }

# Not a run directory: bad input, whether or not gnuplot is there.
"$derail" plot "$tmp/nothing" 2> "$tmp/err"
check "plot of a missing directory exits 2" test $? -eq 2
check "message names the directory" grep -q "nothing: not a directory" "$tmp/err"

"$derail" run "$src/scenarios/wagon-52kmh-dcp1.yaml" --out "$tmp/run" --no-render --quiet \
  --set "simulation.duration=0.4 s"
check "run for the plots exits 0" test $? -eq 0

# gnuplot missing: a PATH without it.
mkdir "$tmp/bin"
PATH="$tmp/bin" "$derail" plot "$tmp/run" --out "$tmp/none" 2> "$tmp/err"
check "plot without gnuplot exits 1" test $? -eq 1
check "plot without gnuplot says so" grep -q "gnuplot is not installed" "$tmp/err"

if ! command -v gnuplot > /dev/null; then
  echo "SKIP: gnuplot is not installed (apt-get install gnuplot-nox); the PNGs are not checked"
  echo "$passes passed, $failures failed"
  test "$failures" -eq 0
  exit
fi

"$derail" plot "$tmp/run" > "$tmp/out"
check "plot exits 0" test $? -eq 0
check "plot reports its plots" grep -q "plots in $tmp/run/plots" "$tmp/out"
for p in lateral_displacement_wheelsets lateral_displacement_trackers x_velocity x_displacement \
         acceleration_bolster_1 acceleration_body dcp_force; do
  check "$p.png is a non-empty PNG" is_png "$tmp/run/plots/$p.png"
  check "$p.csv has data rows" test "$(wc -l < "$tmp/run/plots/$p.csv")" -gt 100
done
# --out elsewhere; a run without DCP walls has no force plot.
"$derail" run "$src/scenarios/bogie-27kmh-straight.yaml" --out "$tmp/bogie" --no-render --quiet \
  --set "simulation.duration=0.1 s"
"$derail" plot "$tmp/bogie" --out "$tmp/bogie-plots" --quiet
check "plot --out exits 0" test $? -eq 0
check "x_velocity.png in --out" is_png "$tmp/bogie-plots/x_velocity.png"
check "no dcp_force.png without walls" test ! -e "$tmp/bogie-plots/dcp_force.png"
check "no acceleration plot without accelerometers" test -z "$(ls "$tmp/bogie-plots" | grep acceleration_)"
check "no coupler_force.png without a train" test ! -e "$tmp/bogie-plots/coupler_force.png"

check "no alignment plots on a straight track" test ! -e "$tmp/bogie-plots/alignment_plan.png"

# A curved track: the offsets from the alignment, the alignment in plan and
# its curvature and cant along the stations.
"$derail" run "$src/scenarios/wagon-R400-curving.yaml" --out "$tmp/curve" --no-render --quiet \
  --set "simulation.duration=0.3 s" --set "expect=null"
"$derail" plot "$tmp/curve" --quiet
check "curved plot exits 0" test $? -eq 0
check "curved wheelsets plotted by offset" grep -q "wheelset_1.offset" "$tmp/curve/plots/lateral_displacement_wheelsets.csv"
for p in alignment_plan alignment_profile; do
  check "$p.png is a non-empty PNG" is_png "$tmp/curve/plots/$p.png"
done
check "alignment.csv has every metre of the 350 m line" test "$(wc -l < "$tmp/curve/plots/alignment.csv")" -eq 352
check "alignment.csv ends in the curve" grep -q "^350.000,.*,2.500000,160.00$" "$tmp/curve/plots/alignment.csv"

# A train: its wheelsets (car_k.wheelset_j) are plotted, and its couplers.
"$derail" run "$src/scenarios/freight-10car-52kmh-dcp1.yaml" --out "$tmp/train" --no-render --quiet \
  --set "simulation.duration=0.3 s" --set "train.cars[0].count=2" --set "expect=null" --set "instruments=[]"
"$derail" plot "$tmp/train" --quiet
check "train plot exits 0" test $? -eq 0
check "train wheelsets plotted" grep -q "car_2.wheelset_4.y" "$tmp/train/plots/lateral_displacement_wheelsets.csv"
check "coupler_force.png is a non-empty PNG" is_png "$tmp/train/plots/coupler_force.png"
check "coupler_force.csv has the coupler" grep -q "car_1-car_2.coupler_force" "$tmp/train/plots/coupler_force.csv"

echo "$passes passed, $failures failed"
test "$failures" -eq 0
