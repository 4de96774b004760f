#!/usr/bin/env bash
# Issue 3's single-core benchmark: cycles per accepted node growing a 10,000-node tree, per map
# and robot, in Verilator; CORDIC unroll 2 on Map 1; simulator speed in Icarus (1,000 nodes).
set -euo pipefail
out=${1:-bench/results/core}
for map in map1 map2 map3; do
  for kin in differential quadcopter fixedwing; do
    hybrid-rrt bench core --map "$map" --kinematics "$kin" --nodes 10000 --out "$out"
  done
done
hybrid-rrt bench core --map map1 --kinematics differential --nodes 10000 --unroll 2 --out "$out"
hybrid-rrt bench core --map map1 --kinematics differential --nodes 1000 --sim icarus --out "$out"
