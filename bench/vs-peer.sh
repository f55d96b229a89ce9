#!/usr/bin/env bash
# derail against the MuJoCo peer (shared/peers/mujoco: the same wagon into a
# derailer, MuJoCo 2.2.2 defaults), alternated round by round on one pinned
# CPU, so that both see the same machine state. Prints every raw real-time
# factor, the medians, and derail's medians as multiples of the peer's.
#   usage: bench/vs-peer.sh [CPU] [ROUNDS] [CONTACT] [NARROW] [PAIRS]
#     CPU      core to pin to (default 1)
#     ROUNDS   alternations (default 5)
#     CONTACT  derail's contact.method: scan or table (default: the scenarios')
#     NARROW   derail's simulation.narrow_phase: gjk or closed_form (default: the scenarios')
#     PAIRS    derail's simulation.track_pairs: broadphase or station (default: the scenarios')
#   REPEAT=n (environment, default 1): each derail case runs n times in its
#   process (derail_bench --repeat n) and gives its median, so that a
#   contact table filled in the first run serves the others, as in a sweep.
# Needs a Release build (scripts/build.sh) and Debian's libmujoco-dev; the
# peer's sources are found in $PEER_DIR (default ../shared/peers/mujoco).
set -euo pipefail
cd "$(dirname "$0")/.."
CPU=${1:-1}
ROUNDS=${2:-5}
CONTACT=${3:-}
NARROW=${4:-}
PAIRS=${5:-}
REPEAT=${REPEAT:-1}
PEER_DIR=${PEER_DIR:-$(realpath ../shared/peers/mujoco 2>/dev/null || true)}
BENCH=build/bench/derail_bench
[ -x "$BENCH" ] || { echo "vs-peer: $BENCH missing: run scripts/build.sh" >&2; exit 1; }
[ -f "$PEER_DIR/run.sh" ] || { echo "vs-peer: no peer at '$PEER_DIR' (set PEER_DIR)" >&2; exit 1; }
[ -f /usr/include/mujoco/mujoco.h ] || { echo "vs-peer: needs libmujoco-dev (apt-get install libmujoco-dev)" >&2; exit 1; }
peer_build=$(mktemp -d)
trap 'rm -rf "$peer_build"' EXIT
contact_arg=()
[ -n "$CONTACT" ] && contact_arg=(--contact "$CONTACT")
[ -n "$NARROW" ] && contact_arg+=(--set "simulation.narrow_phase=$NARROW")
[ -n "$PAIRS" ] && contact_arg+=(--set "simulation.track_pairs=$PAIRS")

# name, scenario, simulated duration (the freight train's track ends at 3 s)
cases=("straight scenarios/wagon-52kmh-straight.yaml 5s"
       "dcp1 scenarios/wagon-52kmh-dcp1.yaml 5s"
       "freight scenarios/freight-10car-52kmh-dcp1.yaml 3s")
declare -A rtf
for r in $(seq "$ROUNDS"); do
  p=$(PEER_BUILD=$peer_build bash "$PEER_DIR/run.sh" "$CPU" 1 | sed -n 's/.*RTF=\([0-9.]*\).*/\1/p')
  rtf[peer]+="$p "
  for c in "${cases[@]}"; do
    read -r name path duration <<<"$c"
    x=$(taskset -c "$CPU" "$BENCH" "$path" --repeat "$REPEAT" --duration "${duration%s} s" "${contact_arg[@]}" |
        sed -n 's/^median real-time factor: \([0-9.]*\).*/\1/p')
    rtf[$name]+="$x "
  done
  echo "round $r: peer ${p}x, straight $(echo ${rtf[straight]} | awk '{print $NF}')x," \
       "dcp1 $(echo ${rtf[dcp1]} | awk '{print $NF}')x, freight $(echo ${rtf[freight]} | awk '{print $NF}')x"
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
peer=$(echo "${rtf[peer]}" | median)
echo "median real-time factors (CPU $CPU, $ROUNDS rounds, contact ${CONTACT:-as in the scenarios}, narrow phase ${NARROW:-as in the scenarios}, track pairs ${PAIRS:-as in the scenarios}, $REPEAT run(s) a case):"
echo "  peer     ${peer}x   (raw: ${rtf[peer]})"
for name in straight dcp1 freight; do
  m=$(echo "${rtf[$name]}" | median)
  echo "  $name $(printf '%*s' $((8 - ${#name})) '')${m}x   = $(awk -v a="$m" -v b="$peer" 'BEGIN {printf "%.1f", a / b}') x the peer   (raw: ${rtf[$name]})"
done
