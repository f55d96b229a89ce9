#!/usr/bin/env bash
# `derail check` (docs/expect.md): the shipped scenarios meet their own
# expect: limits; a deliberately tight limit fails with exit 4 and a table
# row naming it; bad input is exit 2 before anything runs.
#   usage: test_check.sh DERAIL_BINARY SOURCE_DIR
set -u
derail=$1
src=$2
. "$(dirname "$0")/../testlib.sh"

# Every shipped scenario against its generated golden limits.
"$derail" check "$src"/scenarios/*.yaml > "$tmp/shipped.txt" 2> "$tmp/shipped.err"
status=$?
check "shipped scenarios meet their expect: limits (exit 0)" test $status -eq 0
check "every shipped scenario has an expect: block" bash -c "! grep -q 'no expect: block' '$tmp/shipped.txt'"
check "the table ends with the count" grep -q "^0 limit(s) not met$" "$tmp/shipped.txt"
[ $status -eq 0 ] || { cat "$tmp/shipped.txt" "$tmp/shipped.err"; }

# Tight limits on the DCP Type 1 run: the front wheelset goes ~0.34 m, the
# bolster's 40 Hz vertical peak is some 9 g.
mkdir "$tmp/scenarios" && ln -s "$src/assets" "$tmp/assets"
sed '/^# Regression limits/,$d' "$src/scenarios/wagon-52kmh-dcp1.yaml" > "$tmp/scenarios/tight.yaml"
cat >> "$tmp/scenarios/tight.yaml" <<'YAML'
expect:
  max_lateral_deviation:
    - {point: wheelset_1, max: 100 mm}
    - {point: wheelset_2, max: 2 m}
  peak_acceleration:
    - {sensor: bolster_1, filter: butterworth-40Hz, axis: z, max: 0.5 g}
  contained: true
YAML
"$derail" check "$tmp/scenarios/tight.yaml" --out "$tmp/kept" > "$tmp/tight.txt" 2>&1
check "a limit not met exits 4" test $? -eq 4
check "its row says FAILED" grep -Eq "^wagon-52kmh-dcp1 +max_lateral_deviation wheelset_1 +<= 0\.1 m +0\.[0-9]+ m +FAILED$" "$tmp/tight.txt"
check "the other limits pass" grep -Eq "max_lateral_deviation wheelset_2 .* ok$" "$tmp/tight.txt"
check "a peak acceleration over its limit says FAILED" grep -Eq "^wagon-52kmh-dcp1 +peak_acceleration bolster_1 butterworth-40Hz z +<= 0\.5 g +[0-9.]+ g +FAILED$" "$tmp/tight.txt"
check "the count" grep -q "^2 limit(s) not met$" "$tmp/tight.txt"
check "--out keeps the run" test -f "$tmp/kept/wagon-52kmh-dcp1/summary.json"

# Bad input: a point the vehicle does not have; exit 2, nothing run.
sed 's/point: wheelset_2/point: wheelset_9/' "$tmp/scenarios/tight.yaml" > "$tmp/scenarios/bad.yaml"
"$derail" check "$tmp/scenarios/bad.yaml" --out "$tmp/bad-out" > "$tmp/bad.txt" 2> "$tmp/bad.err"
check "bad expect: exits 2" test $? -eq 2
check "names the key" grep -q "expect.max_lateral_deviation\[1\].point: 'wheelset_9' is not a point" "$tmp/bad.err"
check "bad input runs nothing" test ! -e "$tmp/bad-out"

echo "$passes passed, $failures failed"
[ $failures -eq 0 ]
