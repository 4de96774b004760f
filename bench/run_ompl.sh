#!/usr/bin/env bash
# OMPL side by side (issue 16): OMPL's geometric RRT growing a 10,000-node tree on each map, per
# robot, in every state space hybrid_rrt.bench.ompl_baseline offers for it (the straight-line
# spaces with the exact cell-walk motion check, the curved Dubins / Vana-Owen spaces with OMPL's
# discrete one). One JSON file per run in OUT; bench/results/ompl/compare.py puts them next to
# our cycle counts at 100 MHz. Run it on an idle machine: the times are wall times.
set -euo pipefail
out=${1:-bench/results/ompl}
reps=${REPS:-10}
mkdir -p "$out"
run() {  # map robot space motion reps
  hybrid-rrt bench ompl --map "$1" --kinematics "$2" --space "$3" --motion "$4" --reps "$5" \
    --nodes 10000 --json > "$out/ompl-$1-$2-$3.json"
}
for map in map1 map2 map3; do
  run "$map" differential realvector exact "$reps"
  run "$map" differential se2 exact "$reps"
  run "$map" differential dubins discrete "$reps"
  run "$map" quadcopter realvector exact "$reps"
  run "$map" fixedwing realvector exact "$reps"
  # the Dubins airplane takes about a minute a run on this machine
  run "$map" fixedwing vanaowen discrete "${VANAOWEN_REPS:-3}"
done
