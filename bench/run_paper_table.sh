#!/usr/bin/env bash
# Issue 6's paper table, reduced to fit one session on a 2-core machine: 3 maps x 3 robots x
# N = 4, 16 x (combinatorial, hierarchical, hybrid at the planner's M) x 2 seeds, plus T(1).
# N = 32 and 64 come from bench/run_networks.sh (Map 1, differential), which also synthesises
# every design for resources and power (add --resources here for all 54 designs: hours of Yosys).
set -euo pipefail
out=${1:-bench/results/paper-table}
hybrid-rrt bench paper-table --maps map1,map2,map3 --kinematics differential,quadcopter,fixedwing \
  --n 4,16 --reps 2 --nodes 10000 --jobs "${JOBS:-2}" --out "$out"
