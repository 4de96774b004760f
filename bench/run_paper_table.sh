#!/usr/bin/env bash
# The paper's table (issue 16): 3 maps x 3 robots x N = 4, 16, 32, 64 x (combinatorial,
# hierarchical, hybrid at the planner's M) x REPS seeds, plus T(1), every roadmap checked against
# the model. Measured here (2 cores, bench/results/paper-table/README.md): a design's first run
# builds it (N = 32: 1 to 1.7 minutes, N = 64: 2.3 to 4), a run with its build cached takes 12
# to 42 s (median 20 s at N = 4 and 16). The sweep is resumable: stop it and run it again
# (N=4,16 REPS=4 ... for a part). RESOURCES=--resources also synthesises every design (Yosys
# per block: 1 to 5 minutes per new block, cached; JOBS designs at once).
set -euo pipefail
out=${1:-bench/results/paper-table}
hybrid-rrt bench paper-table --maps map1,map2,map3 --kinematics differential,quadcopter,fixedwing \
  --n "${N:-4,16,32,64}" --reps "${REPS:-10}" --nodes 10000 --jobs "${JOBS:-2}" ${RESOURCES:-} \
  --out "$out"
