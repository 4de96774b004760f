#!/usr/bin/env bash
# The write-network soak (issue 14): 10^6 records through each network at N = 16
# (hierarchical, combinatorial, hybrid M = 4) in Verilator with stream-rule producers, random
# idle gaps, target stalls and a roadmap restarted at every fill; exit 1 unless every core's
# scoreboard reads 0 lost, 0 duplicated, 0 reordered. About 2 minutes here.
set -euo pipefail
out=${1:-bench/results/soak}
hybrid-rrt bench soak --n 16 --m 4 --records 1000000 --seed 1 --out "$out"
