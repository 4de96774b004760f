#!/usr/bin/env bash
# Issue 4's benchmark: cycles until the roadmap holds 10,000 nodes on Map 1, differential drive,
# for N = 1, 4, 16, 32, 64 and each architecture (hybrid at the planner's M and M = 2, 8), in
# Verilator, every roadmap checked against the golden model; resources of each design.
set -euo pipefail
out=${1:-bench/results/networks}
hybrid-rrt bench networks --map map1 --kinematics differential --n 4,16,32,64 --m auto,2,8 \
  --nodes 10000 --reps 1 --jobs "${JOBS:-2}" --resources --synth-timeout 300 --out "$out"
