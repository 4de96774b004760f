#!/usr/bin/env bash
# Write network v2 benchmark (one bank per write port, 2^M-case arbiter): Yosys synth_xilinx
# resources of the write network per design on Map 1, differential drive, 10,000 nodes, and
# bit-exact Verilator runs of the N = 64 systems of every architecture.
#
# Usage: bench/run_networks_v2.sh [OUT] [PHASE...]
#   PHASE is one of res4 res16 res32 res64a res64b sim64 (default: all, in that order);
#   sim64-comb, sim64-hier, sim64-hybrid run one of sim64's three;
#   net (not in the default) synthesises the write network alone (synth_network.py, no
#   cores) at N = 4 and 64: every architecture, and the paper's binary tree (radix 2) beside
#   the default 4-way one, into OUT/net-*.
#   res64a = combinatorial, hierarchical, hybrid --m auto at N = 64; res64b = hybrid --m 2, 8, 32.
# One job at a time (2 cores). Each run writes OUT/<name>.json (stdout), OUT/<name>.log
# (stderr, with /usr/bin/time -v's report at its end) and OUT/<name>.rc (exit status;
# 124 = stopped by timeout). Yosys runs are stopped after 900 s, Verilator runs after 1500 s.
# Per-block synthesis results are cached by hybrid-rrt (~/.cache/hybrid_rrt), so a rerun
# is quicker than the first run; delete the cache to time from scratch. With SKIP_DONE=1, runs
# whose OUT/<name>.rc is 0 are skipped (to resume).
set -uo pipefail
out=${1:-bench/results/networks-v2}
shift || true
phases=("$@")
[ ${#phases[@]} -eq 0 ] && phases=(res4 res16 res32 res64a res64b sim64)
mkdir -p "$out"
common=(--map map1 --kinematics differential --nodes 10000)

run() {  # run NAME TIMEOUT_S CMD...
  local name=$1 limit=$2; shift 2
  if [ -n "${SKIP_DONE:-}" ] && [ "$(cat "$out/$name.rc" 2>/dev/null)" = 0 ]; then
    echo "== $name: done before, skipped (SKIP_DONE)" >&2; return
  fi
  echo "== $name: $*" >&2
  echo "$*" > "$out/$name.cmd"
  /usr/bin/time -v timeout --kill-after=30 "$limit" "$@" > "$out/$name.json" 2> "$out/$name.log"
  local rc=$?
  echo "$rc" > "$out/$name.rc"
  echo "   rc=$rc" >&2
}

res() {  # res N ARCH [M]
  local n=$1 arch=$2 m=${3:-}
  if [ -n "$m" ]; then
    run "res-$arch-n$n-m$m" 900 hybrid-rrt resources --arch "$arch" --n "$n" --m "$m" "${common[@]}" --json
  else
    run "res-$arch-n$n" 900 hybrid-rrt resources --arch "$arch" --n "$n" "${common[@]}" --json
  fi
}

net() {  # net N ARCH M RADIX (M: - for none)
  local n=$1 arch=$2 m=$3 radix=$4 name="net-$2-n$1"
  [ "$m" != - ] && name="$name-m$m"
  name="$name-r$radix"
  run "$name" 900 python3 "$(dirname "$0")/results/networks-v2/synth_network.py" "$arch" "$n" "$m" "$radix"
}

for phase in "${phases[@]}"; do
  case $phase in
    net)
      for n in 4 64; do
        net "$n" combinatorial - 4; net "$n" hierarchical - 4; net "$n" hybrid auto 4
        net "$n" hybrid 2 4
      done
      net 4 hierarchical - 2; net 4 hybrid 2 2; net 64 hierarchical - 2; net 64 hybrid auto 2 ;;
    res4)   res 4 combinatorial; res 4 hierarchical; res 4 hybrid auto; res 4 hybrid 2 ;;
    res16|res32)
      n=${phase#res}
      res "$n" combinatorial; res "$n" hierarchical; res "$n" hybrid auto
      res "$n" hybrid 2; res "$n" hybrid 8 ;;
    res64a) res 64 combinatorial; res 64 hierarchical; res 64 hybrid auto ;;
    res64b) res 64 hybrid 2; res 64 hybrid 8; res 64 hybrid 32 ;;
    sim64) sims=(comb hier hybrid) ;;&
    sim64-comb) sims=(comb) ;;&
    sim64-hier) sims=(hier) ;;&
    sim64-hybrid) sims=(hybrid) ;;&
    sim64*)
      for s in "${sims[@]}"; do case $s in
        comb) run sim-combinatorial-n64 1500 hybrid-rrt simulate --arch combinatorial --n 64 "${common[@]}" --sim verilator --check --json ;;
        hier) run sim-hierarchical-n64 1500 hybrid-rrt simulate --arch hierarchical --n 64 "${common[@]}" --sim verilator --check --json ;;
        hybrid) run sim-hybrid-n64-mauto 1500 hybrid-rrt simulate --arch hybrid --n 64 --m auto "${common[@]}" --sim verilator --check --json ;;
      esac; done ;;
    *) echo "unknown phase $phase" >&2; exit 2 ;;
  esac
done
