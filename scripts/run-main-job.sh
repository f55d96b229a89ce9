#!/usr/bin/env bash
# The main job: install, build, and run the study's wagon test (s. 4.4): the
# wagon at 52 km/h derailed by the device onto a DCP Type 1 between the rails,
# with the side and front high-speed-camera frames. The one-screen summary at
# the end says whether the wagon was contained, the DCP design load (the
# anchorage's peak), the sleepers broken and the peak accelerations.
# Outputs go to runs/wagon-52kmh-dcp1/ (replaced if present); add --video for
# mp4 files beside the frames. Then the same scenario at half and a quarter
# of its time step (`derail step-check`, no frames, runs/wagon-52kmh-dcp1-step-check/):
# whether the answer (contained, derailed, the DCP struck) holds at each.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/app/derail run scenarios/wagon-52kmh-dcp1.yaml --out runs/wagon-52kmh-dcp1 --force "$@"
./build/app/derail step-check scenarios/wagon-52kmh-dcp1.yaml --out runs/wagon-52kmh-dcp1-step-check \
  --force --jobs "$(nproc)" --quiet || status=$?
if [ "${status:-0}" -eq 0 ]; then
  echo "time-step check: the same answer at 0.5, 0.25 and 0.125 ms (runs/wagon-52kmh-dcp1-step-check/step-check.csv)"
elif [ "${status}" -eq 4 ]; then
  echo "time-step check: THE ANSWER DIFFERS between 0.5, 0.25 and 0.125 ms (runs/wagon-52kmh-dcp1-step-check/step-check.csv)"
  exit 4
else
  exit "$status"
fi
