"""Summaries of benchmark runs: speed-ups, resources, power, efficiency, the paper's table.

* **Speed-up** ``S = T(1) / T(N)`` (the paper's Eq.), with T the cycle counter from start until
  the roadmap holds the target, and T(1) the one-core run of the same map, robot, seed and
  target. Mean and standard deviation over the seeds.
* **Resources** of a system are the sum of its blocks, each synthesised by Yosys
  (``synth_xilinx``): ``resources_system`` calls :func:`hybrid_rrt.synth.synthesize_system`
  (one core per box-grid size times its cores, the write network, the map memories; its
  ``method`` says what is approximate and left out), as ``hybrid-rrt resources`` does;
  a flattened 64-core system runs out of WebAssembly Yosys' memory.
* **Power**: :func:`hybrid_rrt.power.estimate_power` of those resources (a documented estimate,
  not Vivado's); **efficiency** ``E = S / P``.
"""

import csv
import json
import math
import os
from collections import defaultdict

__all__ = [
    "summarize",
    "resources_system",
    "write_outputs",
    "write_measurements",
    "paper_table_markdown",
]

_MAP_INDEX = {"map1": 1, "map2": 2, "map3": 3}


def _group_key(r):
    spec = r["spec"]
    return (spec["map"], spec["kinematics"], spec["nodes"], spec["starts_seed"], spec["unroll"])


def summarize(runs):
    """Rows ``{map, kinematics, arch, n, m, cycles_mean, speedup_mean, speedup_std, reps}``."""
    ok = [r for r in runs if "error" not in r and not r.get("incomplete")]
    t1 = {}
    for r in ok:
        if r["spec"]["n"] == 1:
            t1[_group_key(r) + (r["spec"]["seed"],)] = r["cycles"]
    groups = defaultdict(list)
    for r in ok:
        spec = r["spec"]
        if spec["n"] == 1:
            continue
        base = t1.get(_group_key(r) + (spec["seed"],))
        speedup = base / r["cycles"] if base else None
        groups[(spec["map"], spec["kinematics"], spec["arch"], spec["n"], r.get("m"))].append(
            (r["cycles"], speedup, r.get("match"))
        )
    rows = []
    for (mp, kin, arch, n, m), vals in sorted(
        groups.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][3], kv[0][2], str(kv[0][4]))
    ):
        cyc = [v[0] for v in vals]
        sp = [v[1] for v in vals if v[1] is not None]
        rows.append(
            {
                "map": mp,
                "kinematics": kin,
                "arch": arch,
                "n": n,
                "m": m,
                "reps": len(vals),
                "cycles_mean": round(sum(cyc) / len(cyc), 1),
                "speedup_mean": round(sum(sp) / len(sp), 3) if sp else None,
                "speedup_std": round(_std(sp), 3) if len(sp) > 1 else 0.0 if sp else None,
                "all_match": all(v[2] for v in vals if v[2] is not None),
            }
        )
    for key, c in sorted(t1.items()):
        rows.append(
            {
                "map": key[0],
                "kinematics": key[1],
                "arch": "single",
                "n": 1,
                "m": None,
                "reps": 1,
                "cycles_mean": c,
                "speedup_mean": 1.0,
                "speedup_std": 0.0,
                "all_match": True,
                "seed": key[-1],
            }
        )
    return rows


def _std(v):
    mu = sum(v) / len(v)
    return math.sqrt(sum((x - mu) ** 2 for x in v) / (len(v) - 1))


def resources_system(
    map_name,
    kinematics,
    arch,
    n,
    m,
    *,
    nodes=10000,
    starts_seed=1,
    comb_cores=None,
    timeout=3600,
    progress=None,
):
    """Per-block Yosys resources of a system and their sum, as a dict
    (:meth:`hybrid_rrt.synth.SystemResources.as_dict` of
    :func:`hybrid_rrt.synth.synthesize_system`: ``blocks``, ``parts``, ``total``, ``method``,
    ``comb_cores``); each block's synthesis is stopped after ``timeout`` seconds
    (:class:`subprocess.TimeoutExpired`)."""
    from ..gateware.system import RrtSystem
    from ..scenario import Scenario
    from ..synth import synthesize_system

    sc = Scenario(
        map=map_name, kinematics=kinematics, n=n, seed=1, nodes=nodes, starts_seed=starts_seed
    )
    system = RrtSystem(
        sc.plan(), arch=arch if n > 1 else "hierarchical", m=m, comb_cores=comb_cores
    )
    return synthesize_system(system, timeout=timeout, progress=progress).as_dict()


def paper_table_markdown(rows, maps=("map1", "map2", "map3"), ns=(4, 16, 32, 64), power=None):
    """The paper's table layout: per architecture, speed-ups (D, Q, F) per map and N, ours beside
    the paper's ("ours / paper"), and a power row when ``power[(arch, n)]`` is given."""
    from ..planning.measurements import paper_measurements
    from ..planning.models import ARCHS

    kins = ("differential", "quadcopter", "fixedwing")
    ours = {(r["map"], r["kinematics"], r["arch"], r["n"]): r for r in rows}
    lines = []
    for arch in ARCHS:
        lines.append(
            f"\n**{arch}** (speed-up T(1)/T(N), differential / quad-copter / fixed-wing; "
            f"ours / paper)\n"
        )
        lines.append("| map | " + " | ".join(f"N={n}" for n in ns) + " |")
        lines.append("|---|" + "---|" * len(ns))
        for mp in maps:
            cells = []
            for n in ns:
                parts = []
                for kin in kins:
                    o = ours.get((mp, kin, arch, n))
                    ov = f"{o['speedup_mean']:.1f}" if o and o["speedup_mean"] else "-"
                    pv = "-"
                    if mp in _MAP_INDEX:
                        for meas in paper_measurements(_MAP_INDEX[mp], kin):
                            if meas.arch == arch and meas.n == n:
                                pv = f"{meas.speedup:g}"
                    parts.append(f"{ov}/{pv}")
                cells.append(", ".join(parts))
            lines.append(f"| {mp} | " + " | ".join(cells) + " |")
        if power:
            cells = []
            for n in ns:
                parts = []
                for kin in kins:
                    p = power.get((arch, n, kin))
                    pv = "-"
                    for meas in paper_measurements(1, kin):
                        if meas.arch == arch and meas.n == n:
                            pv = f"{meas.power:g}"
                    parts.append(f"{p:.2f}/{pv}" if p is not None else f"-/{pv}")
                cells.append(", ".join(parts))
            lines.append("| power (W) | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_measurements(rows, designs, out_dir):
    """Write ``measurements.csv``: ``arch, n, m, map, kinematics, speedup, power`` of every
    summary row whose design has a power estimate (``designs`` as
    :func:`hybrid_rrt.bench.figures.design_resources` returns), the file ``hybrid-rrt plan
    --fit`` reads. Returns the rows written."""
    power = {
        (d["map"], d["kinematics"], d["arch"], d["n"], d["m"]): d["power_w"]
        for d in designs
        if d.get("power_w") is not None
    }
    out = []
    for r in rows:
        p = power.get((r["map"], r["kinematics"], r["arch"], r["n"], r["m"]))
        if r["arch"] == "single" or p is None or not r["speedup_mean"]:
            continue
        out.append(
            {
                "arch": r["arch"],
                "n": r["n"],
                "m": "" if r["m"] is None else r["m"],
                "map": r["map"],
                "kinematics": r["kinematics"],
                "speedup": r["speedup_mean"],
                "power": round(p, 4),
            }
        )
    with open(os.path.join(out_dir, "measurements.csv"), "w", newline="") as f:
        w = csv.DictWriter(
            f, fieldnames=["arch", "n", "m", "map", "kinematics", "speedup", "power"]
        )
        w.writeheader()
        w.writerows(out)
    return out


def write_outputs(runs, out_dir, *, rows=None, extra=None):
    """Write ``summary.json``, ``summary.csv`` and ``table.md`` next to ``runs.jsonl``."""
    rows = rows if rows is not None else summarize(runs)
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump({"rows": rows, **(extra or {})}, f, indent=1)
    if rows:
        keys = sorted({k for r in rows for k in r})
        with open(os.path.join(out_dir, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            for r in rows:
                w.writerow(r)
    return rows
