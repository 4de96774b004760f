#!/usr/bin/env bash
# The paper's table (issue 16) at N = 4 and 16: 3 maps x 3 robots x (combinatorial, hierarchical,
# hybrid at the planner's M) x REPS seeds, plus T(1), every roadmap checked against the model.
# N = 64 for Map 1 is in bench/results/paper-table-n64 (add 32,64 to --n for all maps: an N = 64
# design takes 3 to 4 minutes to build here). The sweep is resumable: stop it and run it again.
# RESOURCES=--resources also synthesises every design (Yosys per block, minutes per design).
set -euo pipefail
out=${1:-bench/results/paper-table}
hybrid-rrt bench paper-table --maps map1,map2,map3 --kinematics differential,quadcopter,fixedwing \
  --n 4,16 --reps "${REPS:-10}" --nodes 10000 --jobs "${JOBS:-2}" ${RESOURCES:-} --out "$out"
