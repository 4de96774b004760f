#!/usr/bin/env bash
# Build gen.py's Verilog with main.cpp as the harness (one job, -O3, GCC), as measured in README.md
# (CFG_CXXFLAGS_PCH_I: see hybrid_rrt.sim.cache._pch_flags, for --hierarchical):
#   bash bench/results/sim-profile/build.sh OUTDIR [extra verilator arguments, e.g. --hierarchical]
set -euo pipefail
out=$(cd "$1" && pwd); shift
here=$(cd "$(dirname "$0")" && pwd)
verilator --cc --exe --build --build-jobs 1 -j 1 --top-module rrt_hybrid --prefix Vtop \
  -Mdir "$out/obj" -Wno-fatal -Wno-lint -Wno-style -O3 --x-assign fast --x-initial fast \
  -MAKEFLAGS "OPT_FAST=-O3 OPT_GLOBAL=-O3 CFG_CXXFLAGS_PCH_I=-include" -CFLAGS "-DSEEDS_H='\"$out/seeds.h\"'" "$@" \
  "$out/shared.v" "$here/main.cpp" > "$out/build.log" 2>&1
echo "built $out/obj/Vtop: run it from $out (it reads the \$readmemh files there)"
