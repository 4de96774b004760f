"""The Verilog an N-core hybrid system's Verilator build compiles (Map 1, differential, the
planner's M), for a C++ harness without cocotb (``main.cpp``): memory initialisers compacted
into ``$readmemh`` files and the core copies shared into hierarchical blocks, as
:func:`hybrid_rrt.sim.cache.build` does, plus ``seeds.h`` with each core's LFSR seed.

    python3 bench/results/sim-profile/gen.py N OUTDIR          # then build.sh (README)
"""

import sys
from pathlib import Path

from hybrid_rrt.gateware.system import RrtSystem
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.share import share_modules
from hybrid_rrt.sim.verilog import compact_inits
from hybrid_rrt.verilog import emit_verilog


def main(n: int, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    plan = Scenario(map="map1", kinematics="differential", n=n, nodes=10000).plan()
    text = emit_verilog(RrtSystem(plan, arch="hybrid", m="auto"), "rrt_hybrid")
    (out / "shared.v").write_text(share_modules(compact_inits(text, out)))
    seeds = " ".join(f"t->seeds___05F{k} = {c.seed}u;" for k, c in enumerate(plan.configs))
    (out / "seeds.h").write_text(f"#define NCORES {n}\n#define SET_SEEDS(t) {seeds}\n")


if __name__ == "__main__":
    main(int(sys.argv[1]), Path(sys.argv[2]))
