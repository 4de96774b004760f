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
* **Ordering** (:func:`ordering`): per map, robot, N and seed, whether T is combinatorial <=
  hybrid <= hierarchical (the paper's order of speed-ups), and by how much the hierarchy is
  slower than the combinatorial network.
* **Prediction** (:func:`predictions`): T(N) of the hierarchical and hybrid systems predicted by
  :func:`hybrid_rrt.planning.throughput.predict_cycles` from the combinatorial run of the same
  cell and seed, whose network grants every request in its cycle, so each of its cores runs as
  it would alone (at the N-core tree size, with the shared CORDIC): core k's records, spread
  evenly over that run's T, are its stamps. The combinatorial prediction is its input, not a
  test, and is not listed.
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
    "predictions",
    "predictions_markdown",
    "cells_markdown",
    "ordering",
    "ordering_markdown",
    "usable",
    "mismatched",
    "design_id",
]

_MAP_INDEX = {"map1": 1, "map2": 2, "map3": 3}


def usable(r):
    """Whether run ``r`` counts in a summary: it finished (no ``error``), reached its target
    (not ``incomplete``) and its roadmap did not fail the model check (a run with
    ``--no-check`` has no ``match`` and counts; a mismatching one does not). The one rule for
    :func:`summarize`, :func:`ordering` and :func:`predictions`."""
    return "error" not in r and not r.get("incomplete") and r.get("match") is not False


def mismatched(r):
    """Whether run ``r`` finished and its roadmap failed the model check (``match`` False):
    counted apart (:func:`summarize`'s ``mismatched``), never in a mean."""
    return "error" not in r and r.get("match") is False


def design_id(d):
    """``(map, kinematics, arch, n, m)``: which design a summary row (:func:`summarize`), a
    ``designs.json`` entry (:func:`hybrid_rrt.bench.figures.design_resources`) or a power
    table's entry is; the one key that joins them (a sweep's selection has one target and one
    starts seed, so these fields name its designs)."""
    return (d["map"], d["kinematics"], d["arch"], d["n"], d["m"])


def _cell(r):
    """The summary row a run belongs to: ``(map, kinematics, arch, n, m)``, as :func:`design_id`
    names a row."""
    spec = r["spec"]
    return (spec["map"], spec["kinematics"], spec["arch"], spec["n"], r.get("m"))


def _group_key(r):
    spec = r["spec"]
    return (spec["map"], spec["kinematics"], spec["nodes"], spec["starts_seed"], spec["unroll"])


def _m_order(m):
    """Rows of one cell in order of M: none (not a hybrid) first, then 0, 1, 2, ..., 64."""
    return (m is not None, m or 0)


def summarize(runs):
    """Rows ``{map, kinematics, arch, n, m, cycles_mean, speedup_mean, speedup_std, reps,
    mismatched, all_match}``: the means of the :func:`usable` runs, and how many of the cell's
    runs failed the model check (:func:`mismatched`; a cell whose every run failed it is a row
    of 0 reps with no means)."""
    ok = [r for r in runs if usable(r)]
    bad = defaultdict(int)
    for r in runs:
        if mismatched(r):
            bad[_cell(r)] += 1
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
        groups[_cell(r)].append((r["cycles"], speedup))
    for key in bad:
        if key[3] > 1:  # a system's cell (T(1) runs are the baseline, not a row of their own)
            groups.setdefault(key, [])
    rows = []
    for (mp, kin, arch, n, m), vals in sorted(
        groups.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][3], kv[0][2], _m_order(kv[0][4]))
    ):
        cyc = [v[0] for v in vals]
        sp = [v[1] for v in vals if v[1] is not None]
        wrong = bad.get((mp, kin, arch, n, m), 0)
        rows.append(
            {
                "map": mp,
                "kinematics": kin,
                "arch": arch,
                "n": n,
                "m": m,
                "reps": len(vals),
                "cycles_mean": round(sum(cyc) / len(cyc), 1) if cyc else None,
                "speedup_mean": round(sum(sp) / len(sp), 3) if sp else None,
                "speedup_std": round(_std(sp), 3) if len(sp) > 1 else 0.0 if sp else None,
                "mismatched": wrong,
                "all_match": wrong == 0,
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
                "mismatched": 0,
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
    the paper's ("ours / paper"), and when ``power`` (watts by :func:`design_id`) is
    given a power row per map (the paper's powers are its Map 1 designs'). A cell whose rows
    have several M (a sweep over M) reads "M sweep": the per-cell table lists them."""
    from ..planning.measurements import paper_measurements
    from ..planning.models import ARCHS

    kins = ("differential", "quadcopter", "fixedwing")
    ours, swept = {}, set()
    for r in rows:
        key = (r["map"], r["kinematics"], r["arch"], r["n"])
        if key in ours and ours[key]["m"] != r["m"]:
            swept.add(key)
        ours[key] = r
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
                    if (mp, kin, arch, n) in swept:
                        ov = "M sweep"
                    pv = "-"
                    if mp in _MAP_INDEX:
                        for meas in paper_measurements(_MAP_INDEX[mp], kin):
                            if meas.arch == arch and meas.n == n:
                                pv = f"{meas.speedup:g}"
                    parts.append(f"{ov}/{pv}")
                cells.append(", ".join(parts))
            lines.append(f"| {mp} | " + " | ".join(cells) + " |")
        for mp in maps if power else ():
            cells = []
            for n in ns:
                parts = []
                for kin in kins:
                    o = ours.get((mp, kin, arch, n))
                    p = (
                        None
                        if o is None or (mp, kin, arch, n) in swept
                        else power.get(design_id(o))
                    )
                    pv = "-"
                    for meas in paper_measurements(1, kin):
                        if meas.arch == arch and meas.n == n:
                            pv = f"{meas.power:g}"
                    parts.append(f"{p:.2f}/{pv}" if p is not None else f"-/{pv}")
                cells.append(", ".join(parts))
            lines.append(f"| power (W), {mp} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_measurements(rows, designs, out_dir):
    """Write ``measurements.csv``: ``arch, n, m, map, kinematics, speedup, power`` of every
    summary row whose design has a power estimate (``designs`` as
    :func:`hybrid_rrt.bench.figures.design_resources` returns), the file ``hybrid-rrt plan
    --fit`` reads. Returns the rows written."""
    power = {design_id(d): d["power_w"] for d in designs if d.get("power_w") is not None}
    out = []
    for r in rows:
        p = power.get(design_id(r))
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
        json.dump(
            {
                "rows": rows,
                "predictions": predictions(runs),
                "ordering": ordering(runs),
                **(extra or {}),
            },
            f,
            indent=1,
        )
    if rows:
        keys = sorted({k for r in rows for k in r})
        with open(os.path.join(out_dir, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            for r in rows:
                w.writerow(r)
    return rows


def _even_stamps(records, cycles):
    """A core's stamps when it emits ``records`` records evenly by cycle ``cycles`` (the last
    at ``cycles - 1``), and as many again at the same pace after it."""
    return [(i + 1) * cycles // records - 1 for i in range(2 * records)]


def predictions(runs):
    """Per cell (map, robot, N, architecture, M): the measured and the predicted T, means over
    the seeds that have a combinatorial run of the same cell, and the error of the means in
    per cent (see the module docstring). Rows ``{map, kinematics, n, arch, m, seeds,
    measured_mean, predicted_mean, error_percent}``."""
    from ..planning.throughput import predict_cycles

    ok = [r for r in runs if usable(r)]
    comb = {}
    for r in ok:
        if r["spec"]["arch"] == "combinatorial" and r["spec"]["n"] > 1:
            comb[_group_key(r) + (r["spec"]["n"], r["spec"]["seed"])] = r
    cells = defaultdict(list)
    for r in ok:
        spec = r["spec"]
        if spec["arch"] not in ("hierarchical", "hybrid") or spec["n"] < 2:
            continue
        base = comb.get(_group_key(r) + (spec["n"], spec["seed"]))
        if base is None:
            continue
        stamps = [_even_stamps(k, base["cycles"]) if k else [] for k in base["nodes_per_core"]]
        predicted = predict_cycles(
            stamps,
            spec["nodes"],
            spec["arch"],
            comb_cores=r.get("combinatorial_cores") if spec["arch"] == "hybrid" else None,
        )
        key = (spec["map"], spec["kinematics"], spec["n"], spec["arch"], r.get("m"))
        cells[key].append((r["cycles"], predicted))
    out = []
    for (mp, kin, n, arch, m), vals in sorted(
        cells.items(), key=lambda kv: (*kv[0][:4], _m_order(kv[0][4]))
    ):
        meas = sum(v[0] for v in vals) / len(vals)
        pred = sum(v[1] for v in vals) / len(vals)
        out.append(
            {
                "map": mp,
                "kinematics": kin,
                "n": n,
                "arch": arch,
                "m": m,
                "seeds": len(vals),
                "measured_mean": round(meas, 1),
                "predicted_mean": round(pred, 1),
                "error_percent": round(100.0 * (pred - meas) / meas, 2),
            }
        )
    return out


def predictions_markdown(preds, tolerance=10.0):
    """:func:`predictions` as a Markdown table, cells outside ``tolerance`` per cent marked."""
    if not preds:
        return ""
    lines = [
        "\n**Predicted against measured T** (hierarchical and hybrid, from the combinatorial "
        "run of the same cell and seed: `hybrid_rrt.bench.report.predictions`; mean over the "
        f"seeds; ** = outside {tolerance:g} %)\n",
        "| map | robot | N | architecture | M | seeds | measured | predicted | error |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for p in preds:
        mark = " **" if abs(p["error_percent"]) > tolerance else ""
        lines.append(
            f"| {p['map']} | {p['kinematics']} | {p['n']} | {p['arch']} | "
            f"{'-' if p['m'] is None else p['m']} | {p['seeds']} | {p['measured_mean']:,.0f} | "
            f"{p['predicted_mean']:,.0f} | {p['error_percent']:+.1f} %{mark} |"
        )
    return "\n".join(lines) + "\n"


def ordering(runs):
    """Per N: how many (map, robot, seed, hybrid M) pairs have a combinatorial, a hybrid and a
    hierarchical run, in how many T is combinatorial <= hybrid <= hierarchical, the largest
    T(hierarchical) / T(combinatorial) - 1 in per cent, and the pairs where the order fails.
    Returns ``{n: {pairs, held, hier_over_comb_max_percent, exceptions}}``, exceptions as
    ``{map, kinematics, seed, m, combinatorial, hybrid, hierarchical}`` (cycles), of the
    :func:`usable` runs."""
    ok = [r for r in runs if usable(r)]
    t = {}
    for r in ok:
        spec = r["spec"]
        if spec["n"] > 1:
            t[(_group_key(r), spec["n"], spec["seed"], spec["arch"], r.get("m"))] = r["cycles"]
    out = {}
    for (group, n, seed, arch, m), hyb in sorted(t.items(), key=lambda kv: repr(kv[0])):
        if arch != "hybrid":
            continue
        comb = t.get((group, n, seed, "combinatorial", None))
        hier = t.get((group, n, seed, "hierarchical", None))
        if comb is None or hier is None:
            continue
        o = out.setdefault(
            n, {"pairs": 0, "held": 0, "hier_over_comb_max_percent": None, "exceptions": []}
        )
        o["pairs"] += 1
        gap = round(100 * (hier / comb - 1), 2)
        if o["hier_over_comb_max_percent"] is None or gap > o["hier_over_comb_max_percent"]:
            o["hier_over_comb_max_percent"] = gap
        if comb <= hyb <= hier:
            o["held"] += 1
        else:
            o["exceptions"].append(
                {
                    "map": group[0],
                    "kinematics": group[1],
                    "seed": seed,
                    "m": m,
                    "combinatorial": comb,
                    "hybrid": hyb,
                    "hierarchical": hier,
                }
            )
    return dict(sorted(out.items()))


def ordering_markdown(order):
    """:func:`ordering` as Markdown: a line per N and the pairs out of order."""
    if not order:
        return ""
    lines = [
        "\n**Order of T** (combinatorial <= hybrid <= hierarchical per map, robot and seed: "
        "`hybrid_rrt.bench.report.ordering`)\n",
        "| N | pairs | order held | hierarchical over combinatorial, at most |",
        "|---|---|---|---|",
    ]
    for n, o in order.items():
        lines.append(
            f"| {n} | {o['pairs']} | {o['held']} | {o['hier_over_comb_max_percent']:+.2f} % |"
        )
    bad = [(n, e) for n, o in order.items() for e in o["exceptions"]]
    if bad:
        lines += [
            "\nOut of order (T in cycles):\n",
            "| map | robot | N | seed | M | combinatorial | hybrid | hierarchical |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for n, e in bad:
            lines.append(
                f"| {e['map']} | {e['kinematics']} | {n} | {e['seed']} | {e['m']} | "
                f"{e['combinatorial']:,} | {e['hybrid']:,} | {e['hierarchical']:,} |"
            )
    return "\n".join(lines) + "\n"


def cells_markdown(rows, designs=()):
    """Every measured cell of ``rows`` (:func:`summarize`) as a Markdown table: seeds, mean T,
    speed-up mean +- standard deviation over the seeds, and from ``designs``
    (:func:`hybrid_rrt.bench.figures.design_resources`) LUT, power, efficiency S / P and
    whether the design fits the xc7z020."""
    by = {design_id(d): d for d in designs}
    lines = [
        "\n**Every cell** (mean over the seeds; power and efficiency need the design's "
        "synthesis: `-` where it did not run)\n",
        "| map | robot | architecture | N | M | seeds | T (cycles) | speed-up | LUT | power (W) "
        "| S / P (1/W) | fits |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r["arch"] == "single":
            continue
        d = by.get(design_id(r)) or {}
        res, p, s = d.get("resources"), d.get("power_w"), r["speedup_mean"]
        fits = d.get("fits_xc7z020")
        cells = [
            r["map"],
            r["kinematics"],
            r["arch"],
            str(r["n"]),
            "-" if r["m"] is None else str(r["m"]),
            str(r["reps"]),
            "-" if r["cycles_mean"] is None else f"{r['cycles_mean']:,.0f}",
            "-" if s is None else f"{s:.2f} +- {r['speedup_std']:.2f}",
            f"{res['lut']:,}" if res else "-",
            f"{p:.3f}" if p else "-",
            f"{s / p:.1f}" if p and s else "-",
            "-" if fits is None else "yes" if fits else "no",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
