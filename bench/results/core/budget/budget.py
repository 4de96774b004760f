"""What sharing can buy: each unit of the N = 64 plan's core 0 (Map 1, differential) at its
measured LUTs and busy fraction, and the LUT x cycles per node a logical core would cost if
every unit were shared among trees at full use with no cost for sharing -- a lower bound for
any time-multiplexed design built from these units.

Inputs (committed beside this script, regenerate with):

    python3 bench/results/core/trace/trace.py 0          # -> trace/counts.json (copy it here)
    python3 bench/results/core/breakdown.py differential 64 map1 > breakdown-...json

    python3 bench/results/core/budget/budget.py          # prints the table as Markdown

The system's shared units are the ones a system places (a collision checker per
``DEFAULT_COLLISION_SHARE`` cores, a pipelined CORDIC per ``DEFAULT_CORDIC_SHARE``); their
LUTs per instance come from ``hybrid-rrt resources --arch hybrid --n 64 --m auto --json``
(``bench/results/core/resources-hybrid-n64-mauto-qcuts.json``).
"""

import json
import math
from pathlib import Path

from hybrid_rrt.gateware.collision_port import DEFAULT_COLLISION_SHARE
from hybrid_rrt.gateware.cordic_pipe import DEFAULT_CORDIC_SHARE
from hybrid_rrt.gateware.serial_mul import SerialMultiplier
from hybrid_rrt.model.sampler import DRAW_BITS

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
#: The budget of issue 12: cores <= 44,000 LUT at N = 64 and <= 7,000 cycles for 10,000 nodes.
BUDGET = 44_000 * 7_000 / 10_000


def busy(states):
    return 1 - states.get("IDLE", 0) / sum(states.values())


def system_unit_lut(res, kind):
    """LUTs of one instance of a shared unit of ``kind`` in the N = 64 system's blocks."""
    return res[kind]["lut"] / res[kind]["count"]


def main():
    t = json.loads((HERE / "trace-counts-core0.json").read_text())["core0"]
    u = json.loads((HERE / "breakdown-map1-differential-n64.json").read_text())["units"]
    res = json.loads((ROOT / "resources-hybrid-n64-mauto-qcuts.json").read_text())
    cycles = t["cycles"] - t["root_cycle"]
    per_node = cycles / t["nodes"]
    samples = t["samples"]
    q = t["query_per_query"]
    reads = (q["node_reads"] + q["head_reads"] - q["read_head+node"]) * t["queries"]
    sample_cycles = 1 + 2 * (SerialMultiplier(DRAW_BITS, 18).cycles + 2)
    checker = system_unit_lut(res, "collision")
    cordic = system_unit_lut(res, "cordic")
    rows = [
        (
            "box tree (one operation at a time)",
            sum(u[k]["lut"] for k in u if k.startswith("core.tree")),
            busy(t["tree_states_after_root"]),
        ),
        ("box tree, counting memory-read cycles only", None, reads / cycles),
        (
            "sampler",
            u["core.sampler"]["lut"] + u["core.sampler.mul"]["lut"],
            min(1.0, samples * sample_cycles / cycles),
        ),
        ("extender", u["core.ext"]["lut"], busy(t["ext_states_after_root"])),
        ("run control and registers (per tree)", u["core"]["lut"], 1.0),
        (
            f"collision checker / {DEFAULT_COLLISION_SHARE}",
            checker / DEFAULT_COLLISION_SHARE,
            min(1.0, DEFAULT_COLLISION_SHARE * busy(t["col_fsm_states_after_root"])),
        ),
        (
            f"pipelined CORDIC / {DEFAULT_CORDIC_SHARE} (issue slots)",
            cordic / DEFAULT_CORDIC_SHARE,
            min(1.0, DEFAULT_CORDIC_SHARE * 2 * samples / cycles),
        ),
    ]
    print(
        f"core 0: {t['nodes']} nodes, {samples} samples, {cycles} cycles after the root "
        f"({per_node:.2f} per node); {t['queries']} queries, {reads / t['queries']:.2f} "
        "memory-read cycles each\n"
    )
    print("| unit | LUT per logical core | busy | LUT if shared at full use |")
    print("|---|---|---|---|")
    tree_lut = rows[0][1]
    total = {"op": 0.0, "reads": 0.0}
    now = 0.0
    for name, lut, b in rows:
        lut_ = tree_lut if lut is None else lut
        if lut is not None:
            now += lut_
        shared = lut_ * b
        if lut is None:
            total["reads"] += shared
        elif name.startswith("box tree"):
            total["op"] += shared
        else:
            total["op"] += shared
            total["reads"] += shared
        print(f"| {name} | {lut_:,.0f} | {b:.0%} | {shared:,.0f} |")
    print()
    print(f"now: {now:,.0f} LUT x {per_node:.2f} = {now * per_node:,.0f} LUT x cycles per node")
    for k, label in (("op", "box tree shared by operation"), ("reads", "box tree by read cycle")):
        print(
            f"shared at full use ({label}): {total[k]:,.0f} LUT x {per_node:.2f} = "
            f"{total[k] * per_node:,.0f}, {total[k] * per_node / BUDGET:.1f} x the budget "
            f"({BUDGET:,.0f}); N = 64: {64 * total[k]:,.0f} LUT"
        )
    floor(t, u, res)


def floor(t, u, res):
    """The other way round: the work a 64-tree system does per cycle at the target's 45 cycles
    per node (this trace's work per node), the fewest shared units that carry it at full use,
    and the LUTs left per tree under the 44,000 of the cores."""
    rate = 64 / 45  # nodes per cycle, all trees
    per_node = t["samples"] / t["nodes"]  # samples (each a query, two CORDIC ops, a check)
    q = t["query_per_query"]
    demand = {
        "CORDIC operations (one issue each)": 2 * per_node * rate,
        "collision-checker cycles": t["col_busy_cycles"] / t["samples"] * per_node * rate,
        "node reads": q["node_reads"] * per_node * rate,
        "box-head reads": q["head_reads"] * per_node * rate,
    }
    print(
        f"\n64 trees at 45 cycles per node: {rate:.3f} nodes per cycle, "
        f"{per_node:.3f} samples each\n"
    )
    print("| work | per cycle | units at full use | LUT each | LUT |")
    print("|---|---|---|---|---|")
    shared = 0
    for name, lut in (
        ("CORDIC operations (one issue each)", system_unit_lut(res, "cordic")),
        ("collision-checker cycles", system_unit_lut(res, "collision")),
    ):
        units = math.ceil(demand[name])
        shared += units * lut
        print(f"| {name} | {demand[name]:.2f} | {units} | {lut:,.0f} | {units * lut:,.0f} |")
    for name in ("node reads", "box-head reads"):
        print(f"| {name} | {demand[name]:.2f} | {math.ceil(demand[name])} read ports | | |")
    tree = sum(u[k]["lut"] for k in u if k.startswith("core"))
    left = (44_000 - shared) / 64
    print(
        f"\nshared units {shared:,.0f} LUT; left for each tree's search, sampling, steering and "
        f"control: {left:,.0f} LUT (today's core block, units summed: {tree:,.0f}, "
        f"{tree / left:.1f} x); node reads per tree {demand['node reads'] / 64:.3f} per cycle"
    )


if __name__ == "__main__":
    main()
