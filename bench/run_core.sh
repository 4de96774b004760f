#!/usr/bin/env bash
# The single-core benchmark (issues 3 and 12): cycles per accepted node in Verilator.
# One core growing a 10,000-node tree, per map and robot; then cores 0-7 of the N = 64 plan at
# their system tree size (157 nodes, the issue-12 figure), at both CORDIC unroll factors on
# Map 1; simulator speed at -O3 and in Icarus (1,000 nodes).
set -euo pipefail
out=${1:-bench/results/core}
for map in map1 map2 map3; do
  for kin in differential quadcopter fixedwing; do
    hybrid-rrt bench core --map "$map" --kinematics "$kin" --nodes 10000 --out "$out"
  done
done
hybrid-rrt bench core --map map1 --kinematics differential --nodes 10000 --unroll 1 --out "$out"
# the same core with its C++ at -O3 (simulator speed; the cycles are the same)
hybrid-rrt bench core --map map1 --kinematics differential --nodes 10000 --opt fastest-run \
  --out "$out"
for kin in differential quadcopter fixedwing; do
  hybrid-rrt bench core --map map1 --kinematics "$kin" --n 64 --resources --out "$out"
done
hybrid-rrt bench core --map map1 --kinematics differential --n 64 --unroll 1 --resources --out "$out"
hybrid-rrt bench core --map map1 --kinematics differential --nodes 1000 --sim icarus --out "$out"
