"""Single-core benchmark: cycles per accepted node as a tree grows, and simulator speed.

One core explores the whole map (a one-core decomposition) until its tree holds ``nodes``
nodes; the cocotb testbench stamps the cycle of every record. Reported: mean cycles per accepted
node, the mean in windows of the tree's size (how the cost grows), the core's sample and
rejection counts, and the simulator's speed in simulated cycles per wall-clock second.

By default the core runs free (:mod:`~hybrid_rrt.sim.tb_core`'s ``"free"`` mode: the clock in
the simulator, the records captured by the Verilog wrapper with their cycles and scored against
the model after the run); ``per_cycle=True`` uses the per-cycle harness (``"cycles"`` mode,
Python at every edge). Both give the same stamps (tests/test_bench_core.py compares them).
``simulated_cycles_per_second`` is the cycles over the wall time of the run phase (start to the
last record); ``process_cycles_per_second`` over the whole simulator process (start-up, reset,
the model's scoring).
"""

import time

import numpy as np

from .. import sim
from ..gateware.cordic import DEFAULT_UNROLL
from ..model.explore import tree_share
from ..sim.hdl import core_build

__all__ = ["core_cycles", "system_core_cycles", "core_resources", "core_stamps", "throughput"]


def core_cycles(
    scenario,
    *,
    simulator="verilator",
    nodes=None,
    unroll=DEFAULT_UNROLL,
    window=1000,
    core=0,
    per_cycle=False,
    keep_stamps=False,
    opt="fast-run",
    search=None,
):
    """Measure one core of ``scenario``. Returns a dict.

    With ``scenario.n == 1`` the core explores the whole map; otherwise core ``core`` of the
    ``n``-core plan grows its share of the roadmap (``ceil(nodes / n)`` nodes by default) in its
    own region: the tree size of a system of ``n`` cores. ``keep_stamps``: the result's
    ``stamps`` lists the cycle after start of every record (the root first). ``opt``: Verilator's
    C++ optimisation (:data:`hybrid_rrt.sim.OPT_LEVELS`); ``search``: the core's nearest
    search (:class:`~hybrid_rrt.gateware.core.RrtCore`'s).
    """
    sc = scenario
    cfg = sc.plan().configs[core]
    if nodes is None:
        nodes = tree_share(sc.nodes, sc.n)
    if nodes > cfg.capacity:
        raise ValueError(f"{nodes} nodes exceed the tree capacity {cfg.capacity}")
    t0 = time.perf_counter()
    b, built = core_build(
        cfg, sim=simulator, unroll=unroll, opt=opt, free_running=not per_cycle, search=search
    )
    build_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_core",
        args={
            "scenario": sc.to_dict(),
            "core": core,
            "mode": "cycles" if per_cycle else "free",
            "nodes": nodes,
            "unroll": unroll,
        },
    )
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
        windows.append(
            {
                "tree_size_from": lo,
                "tree_size_to": hi,
                "mean_cycles_per_node": round(float(seg.mean()), 2),
            }
        )
    total_cycles = int(stamps[-1] - start)
    return {
        "map": cfg.grid.name,
        "kinematics": cfg.kinematics.name,
        "simulator": simulator,
        "unroll": unroll,
        "search": built.search,  # resolved: by the capacity when ``search`` is None
        "system_cores": sc.n,
        "core": core,
        "nodes": nodes,
        "capacity": cfg.capacity,
        "cycles": total_cycles,
        "cycles_per_accepted_node": round(float(grow.mean()), 2),
        "median_cycles_per_node": float(np.median(grow)),
        "samples": out["samples"],
        "rejections": out["rejections"],
        "cycles_per_sample": round(total_cycles / max(1, out["samples"]), 2),
        "growth": windows,
        "harness": "per-cycle" if per_cycle else "free-running",
        "opt": opt if simulator == "verilator" else None,
        "build_seconds": round(build_s, 1),
        "run_seconds": round(run_s, 1),
        "run_phase_seconds": out["run_wall_seconds"],
        "simulated_cycles_per_second": _rate(total_cycles, out["run_wall_seconds"]),
        "process_cycles_per_second": _rate(total_cycles, run_s),
        **({"stamps": [int(t) - start for t in stamps]} if keep_stamps else {}),
    }


def _rate(cycles, seconds):
    return round(cycles / seconds) if seconds > 0 else None


def system_core_cycles(
    scenario,
    *,
    cores=8,
    simulator="verilator",
    unroll=DEFAULT_UNROLL,
    per_cycle=False,
    opt="fast-run",
    search=None,
):
    """Cores ``0 .. cores-1`` of ``scenario``'s plan, each at its system tree size: the per-core
    results and their mean cycles per accepted node and per sample."""
    runs = [
        core_cycles(
            scenario,
            simulator=simulator,
            unroll=unroll,
            core=k,
            window=1 << 16,
            per_cycle=per_cycle,
            opt=opt,
            search=search,
        )
        for k in range(min(cores, scenario.n))
    ]
    nodes = sum(r["nodes"] - 1 for r in runs)
    samples = sum(r["samples"] for r in runs)
    cycles = sum(r["cycles"] for r in runs)
    return {
        "map": runs[0]["map"],
        "kinematics": runs[0]["kinematics"],
        "simulator": simulator,
        "unroll": unroll,
        "search": runs[0]["search"],
        "system_cores": scenario.n,
        "cores_measured": len(runs),
        "nodes_per_core": runs[0]["nodes"],
        "cycles_per_accepted_node": round(cycles / nodes, 2),
        "cycles_per_sample": round(cycles / samples, 2),
        "harness": runs[0]["harness"],
        "opt": runs[0]["opt"],
        "runs": [
            {
                k: r[k]
                for k in (
                    "core",
                    "nodes",
                    "capacity",
                    "cycles",
                    "samples",
                    "rejections",
                    "cycles_per_accepted_node",
                    "simulated_cycles_per_second",
                )
            }
            for r in runs
        ],
    }


def core_resources(scenario, *, unroll=DEFAULT_UNROLL, core=0, progress=None, search=None):
    """Yosys resources (a dict) of core ``core`` of ``scenario``'s plan as a system builds it
    (configuration built in but the seed; :func:`hybrid_rrt.synth.core_as_built`), with its own
    iterative CORDIC and collision checker (``cordic_share=1``, ``collision_share=1``), as the
    cores whose cycles :func:`core_cycles` and :func:`system_core_cycles` measure; a system's
    cores that share a pipelined CORDIC and collision checkers are measured by ``hybrid-rrt
    resources`` (their ``cores``, ``cordic`` and ``collision`` parts)."""
    from ..design import make_design
    from ..gateware.unused import mark_used
    from ..synth import core_as_built, synthesize

    system, _, _ = make_design(
        "hierarchical", scenario, unroll=unroll, cordic_share=1, collision_share=1, search=search
    )
    res = synthesize(core_as_built(system, core), "rrt_core_as_built", progress=progress)
    mark_used(system)  # the other cores are measured through core 0
    return res.as_dict()


def core_stamps(scenario, *, simulator="verilator", unroll=DEFAULT_UNROLL, progress=None):
    """Every core of ``scenario``'s plan run alone on the free-running harness: a list (one per
    core) of the cycles at which it emits its records, up to twice its share of the target
    (``ceil(nodes / n)``) or its capacity: what :mod:`hybrid_rrt.planning.throughput` predicts
    from. One build per core (a core's box grid and id are built in).

    The cycles count from the core's root record, which is cycle 0: alone, a core clears its
    box table after ``start`` (one cycle per head entry) and only then emits its root, whereas
    a system clears the tables while it settles, before ``start``."""
    plan = scenario.plan()
    share = tree_share(scenario.nodes, scenario.n)
    out = []
    for k, cfg in enumerate(plan.configs):
        nodes = min(cfg.capacity, 2 * share)
        if progress is not None:
            progress(f"core {k} of {plan.n}: {nodes} records")
        r = core_cycles(
            scenario,
            simulator=simulator,
            unroll=unroll,
            core=k,
            nodes=nodes,
            window=1 << 20,
            keep_stamps=True,
        )
        out.append([t - r["stamps"][0] for t in r["stamps"]])
    return out


def throughput(scenario, stamps, *, measured=None, m=None, comb_cores=None):
    """Predictions of :func:`hybrid_rrt.planning.throughput.predict_cycles` for the three
    architectures (the hybrid at ``comb_cores``, i.e. the planner's M) from ``stamps``
    (:func:`core_stamps`), with their bounds; ``measured`` (``{arch: cycles}``, optional)
    adds the measured T and the prediction's error in per cent."""
    from ..planning.throughput import bounds, predict_cycles

    rows = []
    for arch in ("combinatorial", "hybrid", "hierarchical"):
        comb = list(comb_cores) if arch == "hybrid" else None
        row = {
            "arch": arch,
            "m": {"combinatorial": scenario.n, "hierarchical": 0}.get(arch, m),
            "predicted_cycles": predict_cycles(stamps, scenario.nodes, arch, comb_cores=comb),
            **{
                f"bound_{k}": v
                for k, v in bounds(stamps, scenario.nodes, arch, comb_cores=comb).items()
            },
        }
        if measured and arch in measured:
            row["measured_cycles"] = measured[arch]
            row["error_percent"] = round(
                100.0 * (row["predicted_cycles"] - measured[arch]) / measured[arch], 1
            )
        rows.append(row)
    return rows
