"""Build time of one cell's three systems (issue 16): ``python3 trio.py N``.

Builds the combinatorial, hierarchical and hybrid systems of Map 1, differential drive, N
cores (the hybrid at M = 23 for N = 64, else 2; its combinatorial cores by BFS area) for the
fast path, one after the other, as a sweep's first run of each design does
(``sim.hdl.system_build``: Verilog conversion, then the Verilator build at -Os), and prints the
seconds of each. Run it with a fresh ``HYBRID_RRT_BUILD_DIR`` and ``CCACHE_DIR`` to measure from
cold; with ``PYTHONPATH`` at another checkout's ``src`` to measure that one.
"""

import sys
import time
import warnings

from hybrid_rrt.planning import combinatorial_cores
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.hdl import system_build

warnings.simplefilter("ignore")
n = int(sys.argv[1])
plan = Scenario(map="map1", kinematics="differential", n=n, nodes=10000).plan()
total = 0.0
for arch in ["combinatorial", "hierarchical", "hybrid"]:
    kw = {}
    if arch == "hybrid":
        m = 23 if n == 64 else 2
        kw = {"m": m, "comb_cores": tuple(combinatorial_cores(plan, m))}
    t = time.perf_counter()
    system_build(plan, arch, sim="verilator", opt="fast-run", free_running=True, **kw)
    dt = time.perf_counter() - t
    total += dt
    print(f"{arch}: {dt:.1f} s", flush=True)
print(f"total {total:.1f} s")
