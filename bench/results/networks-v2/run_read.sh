#!/usr/bin/env bash
# The write network alone on the current design (read side v2): synth_network.py for
# N = 4, 16, 32, 64 x (combinatorial, hierarchical, hybrid M = auto, 2, 8, 32 where M <= N),
# radix 4, one Yosys job at a time, into bench/results/networks-v2/read-*.{cmd,json,log,rc}
# (as run_networks_v2.sh's run(); 900 s limit per run). With SKIP_DONE=1, runs whose .rc is 0
# are skipped. Usage (from the repository root): bench/results/networks-v2/run_read.sh [N...]
set -uo pipefail
out=bench/results/networks-v2
ns=("$@"); [ ${#ns[@]} -eq 0 ] && ns=(4 16 32 64)
run() {  # run NAME CMD...
  local name=$1; shift
  if [ -n "${SKIP_DONE:-}" ] && [ "$(cat "$out/$name.rc" 2>/dev/null)" = 0 ]; then
    echo "== $name: done before, skipped" >&2; return
  fi
  echo "== $name: $* ($(date -u +%H:%M:%S))" >&2
  echo "$*" > "$out/$name.cmd"
  /usr/bin/time -v timeout --kill-after=30 900 "$@" > "$out/$name.json" 2> "$out/$name.log"
  local rc=$?
  echo "$rc" > "$out/$name.rc"
  echo "   rc=$rc ($(date -u +%H:%M:%S))" >&2
}
net() {  # net N ARCH M (M: - for none)
  local n=$1 arch=$2 m=$3 name="read-$2-n$1"
  [ "$m" != - ] && name="$name-m$m"
  run "$name-r4" python3 "$out/synth_network.py" "$arch" "$n" "$m" 4
}
for n in "${ns[@]}"; do
  net "$n" combinatorial -; net "$n" hierarchical -; net "$n" hybrid auto; net "$n" hybrid 2
  for m in 8 32; do [ "$m" -le "$n" ] && net "$n" hybrid "$m"; done
done
