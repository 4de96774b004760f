"""Single-core benchmark: cycles per accepted node as a tree grows, and simulator speed.

One core explores the whole map (a one-core decomposition) until its tree holds ``nodes``
nodes; the cocotb testbench stamps the cycle of every record. Reported: mean cycles per accepted
node, the mean in windows of the tree's size (how the cost grows), the core's sample and
rejection counts, and the simulator's speed in simulated cycles per wall-clock second.
"""

import time

import numpy as np

from .. import sim
from ..scenario import Scenario
from ..sim.hdl import core_build

__all__ = ["core_cycles"]


def core_cycles(scenario, *, simulator="verilator", nodes=None, unroll=1, window=1000):
    """Measure one core of ``scenario`` (its ``n`` is forced to 1). Returns a dict."""
    sc = Scenario.from_dict({**scenario.to_dict(), "n": 1})
    nodes = nodes or sc.nodes
    cfg = sc.plan().configs[0]
    if nodes > cfg.capacity:
        raise ValueError(f"{nodes} nodes exceed the tree capacity {cfg.capacity}")
    t0 = time.perf_counter()
    b, core = core_build(cfg, sim=simulator, unroll=unroll, opt="fast-run")
    build_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = sim.run(b, "hybrid_rrt.sim.tb_core",
                  args={"scenario": sc.to_dict(), "core": 0, "mode": "cycles",
                        "nodes": nodes, "unroll": unroll})
    run_s = time.perf_counter() - t0
    out = res.output
    stamps = np.asarray(out["stamps"], dtype=np.int64)
    start = out["start_cycle"]
    per_node = np.diff(np.concatenate([[start], stamps]))
    # record 0 is the root: the cost of a node is the gap to the previous record
    grow = per_node[1:]
    windows = []
    for lo in range(1, nodes, window):
        hi = min(nodes, lo + window)
        seg = per_node[lo:hi]
        windows.append({"tree_size_from": lo, "tree_size_to": hi,
                        "mean_cycles_per_node": round(float(seg.mean()), 2)})
    total_cycles = int(stamps[-1] - start)
    return {
        "map": cfg.grid.name, "kinematics": cfg.kinematics.name, "simulator": simulator,
        "unroll": unroll, "nodes": nodes, "capacity": cfg.capacity,
        "cycles": total_cycles,
        "cycles_per_accepted_node": round(float(grow.mean()), 2),
        "median_cycles_per_node": float(np.median(grow)),
        "samples": out["samples"], "rejections": out["rejections"],
        "cycles_per_sample": round(total_cycles / max(1, out["samples"]), 2),
        "growth": windows,
        "build_seconds": round(build_s, 1), "run_seconds": round(run_s, 1),
        "simulated_cycles_per_second": round(total_cycles / run_s) if run_s else None,
    }
