#!/usr/bin/env bash
# The paper's table (issue 16): 3 maps x 3 robots x N = 4, 16, 32, 64 x (combinatorial,
# hierarchical, hybrid at the planner's M) x REPS seeds, plus T(1), every roadmap checked against
# the model. Measured here (2 cores, 2 jobs, bench/results/paper-table/README.md, 2026-12-25):
# a design's first run builds it (median 57 s at N = 16, 107 s at 32, 160 s at 64); the table's
# runs took 3 h 36 min in three parts beside other work. The sweep is resumable: stop it and
# run it again (N=4,16 REPS=4 ... for a part). RESOURCES=--resources also synthesises every
# design (Yosys per block, cached; JOBS designs at once; without the memories' zero
# initialisers a core takes 35 to 41 s, an N = 4 write network 61 to 126 s: the 108 designs in
# about 2 h from cold).
set -euo pipefail
out=${1:-bench/results/paper-table}
hybrid-rrt bench paper-table --maps map1,map2,map3 --kinematics differential,quadcopter,fixedwing \
  --n "${N:-4,16,32,64}" --reps "${REPS:-10}" --nodes 10000 --jobs "${JOBS:-2}" ${RESOURCES:-} \
  --out "$out"
