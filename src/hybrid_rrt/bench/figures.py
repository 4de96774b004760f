"""Benchmark outputs: resources and power per design, the table, figures like the paper's.

* ``designs.json``: per distinct design (map, robot, architecture, N, M) the summed per-block
  Yosys resources (:func:`~.report.resources_system`), whether it fits the xc7z020, and the power
  estimate (:func:`hybrid_rrt.power.estimate_power`) when that module is present.
* ``table.md``: the paper's table layout with our speed-ups beside the paper's, and power.
* ``grid.png``: the paper's 3 x 3 grid (rows: robots, columns: maps): efficiency E = S / P
  against N for each architecture, points labelled (speed-up, power); speed-up alone when no
  power figures exist.
* ``roadmap.png``: the roadmap of a hybrid run, combinatorial cores' nodes and hierarchical
  cores' nodes in two colours (the records are the golden model's prefixes of the per-core
  counts the hardware produced, which :func:`~hybrid_rrt.model.check_roadmap` proved equal).
"""

import json
import os

from ..gateware import CLOCK_HZ
from .report import design_id

__all__ = ["design_resources", "recorded_designs", "write_report", "power_of"]


def _design_key(r):
    spec = r["spec"]
    return (
        spec["map"],
        spec["kinematics"],
        spec["arch"],
        spec["n"],
        r.get("m"),
        tuple(r.get("combinatorial_cores") or ()),
        spec["nodes"],
        spec["starts_seed"],
    )


def power_of(resources_total, clock_hz=CLOCK_HZ):
    """Total watts of a resource dict from :mod:`hybrid_rrt.power`, or None without it."""
    try:
        from ..power import estimate_power
        from ..synth import Resources
    except ImportError:
        return None
    fields = {
        k: resources_total[k]
        for k in ("lut", "ff", "carry4", "dsp", "bram18", "bram36", "lutram")
        if k in resources_total
    }
    est = estimate_power(Resources(**fields), clock_hz=clock_hz)
    for key in ("total_w", "total"):
        if isinstance(est, dict) and key in est:
            return float(est[key])
    return float(getattr(est, "total_w", est.total))


def design_resources(runs, out_dir, *, timeout=3600, progress=None, jobs=1):
    """Synthesise every distinct design of ``runs`` with N > 1 (cached); returns and writes
    the list. The one-core T(1) designs are the speed-up's baseline: their power enters no
    efficiency and no fit, so they are not synthesised.

    A design whose synthesis (of one block) takes over ``timeout`` seconds, or fails, is listed
    with an ``error`` and no resources or power, and the others go on. ``progress``: a
    context-manager factory taking a message (:func:`hybrid_rrt.cli.common.progress`), entered
    once per design ("design 3/108: ...") and, inside it, once per block. ``jobs``: designs
    synthesised at once, one process each (Yosys runs one block per process; a block two
    designs share is synthesised once, the other waits for it); the list is in the same order
    whatever ``jobs`` is."""
    todo = {}
    for r in runs:
        if "error" not in r and r["spec"]["n"] > 1:
            todo.setdefault(_design_key(r), r)
    calls = [
        (key, _entry_of(r), f"design {i}/{len(todo)}", timeout, progress)
        for i, (key, r) in enumerate(todo.items(), 1)
    ]
    if jobs > 1 and len(calls) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=jobs) as pool:
            out = list(pool.map(_design_entry, *zip(*calls)))
    else:
        out = [_design_entry(*c) for c in calls]
    with open(os.path.join(out_dir, "designs.json"), "w") as f:
        json.dump(out, f, indent=1)
    return out


def _design_entry(key, entry, label, timeout, progress):
    """The ``designs.json`` entry of one design (in a worker process when ``jobs`` > 1)."""
    import subprocess
    from ..synth import no_progress
    from .report import resources_system

    mp, kin, arch, n, m, comb, nodes, starts_seed = key
    what = f"{mp} {kin} {arch} N = {n}" + (f" M = {m}" if arch == "hybrid" else "")
    step = progress or no_progress

    def blocks(message):  # parallel designs interleave their lines: each names its design
        return step(f"{label}, {message}")

    try:
        with step(f"{label}: {what}"):
            res = resources_system(
                mp,
                kin,
                arch,
                n,
                m if arch == "hybrid" else None,
                nodes=nodes,
                starts_seed=starts_seed,
                comb_cores=comb if arch == "hybrid" else None,
                timeout=timeout,
                progress=blocks,
            )
    except (subprocess.TimeoutExpired, RuntimeError) as exc:
        why = (
            f"Yosys did not finish within {timeout:g} s"
            if isinstance(exc, subprocess.TimeoutExpired)
            else str(exc).splitlines()[0]
        )  # e.g. out of WebAssembly memory
        return {
            **entry,
            "error": why,
            "resources": None,
            "blocks": None,
            "fits_xc7z020": None,
            "power_w": None,
        }
    total = res["total"]
    return {
        **entry,
        "resources": total,
        "blocks": res["blocks"],
        "fits_xc7z020": total["fits_xc7z020"],
        "power_w": power_of(total),
    }


def _entry_of(r):
    """How a ``designs.json`` entry names the design of run ``r``."""
    mp, kin, arch, n, m, comb = _design_key(r)[:6]
    return {"map": mp, "kinematics": kin, "arch": arch, "n": n, "m": m, "comb_cores": list(comb)}


def _entry_key(d):
    """The identity of an entry (of :func:`_entry_of` or of ``designs.json``)."""
    return (d["map"], d["kinematics"], d["arch"], d["n"], d["m"], tuple(d["comb_cores"]))


def recorded_designs(runs, out_dir):
    """The entries of ``out_dir/designs.json`` (as :func:`design_resources` wrote them) for the
    designs of ``runs`` with N > 1, synthesising nothing; ``[]`` when there is no such file.
    An entry names its design by map, robot, architecture, N, M and combinatorial cores, so it
    holds for the gateware it was synthesised on: a gateware change needs ``--resources``."""
    path = os.path.join(out_dir, "designs.json")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        entries = {_entry_key(d): d for d in json.load(f)}
    out = {}
    for r in runs:
        if "error" in r or r["spec"]["n"] == 1:
            continue
        key = _entry_key(_entry_of(r))
        if key in entries:
            out[key] = entries[key]
    return list(out.values())


def write_report(runs, rows, out_dir, *, preset="sweep", extra=None):
    from .report import (
        cells_markdown,
        ordering,
        ordering_markdown,
        paper_table_markdown,
        predictions,
        predictions_markdown,
    )

    designs = (extra or {}).get("designs") or []
    power = {design_id(d): d["power_w"] for d in designs if d["power_w"] is not None}
    maps = sorted({r["map"] for r in rows})
    ns = sorted({r["n"] for r in rows if r["n"] > 1})
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write(
            f"# Benchmark: {preset}\n\nT = cycles from start until the roadmap holds the "
            f'target; speed-up T(1)/T(N); "ours / paper" (the paper\'s Table).\n'
        )
        f.write(paper_table_markdown(rows, maps=maps, ns=ns, power=power or None))
        f.write(cells_markdown(rows, designs))
        f.write(ordering_markdown(ordering(runs)))
        f.write(predictions_markdown(predictions(runs)))
        if extra:
            f.write(f"\n{extra.get('runs')} runs, {extra.get('failed')} failed, ")
            if extra.get("mismatched"):
                f.write(
                    f"{extra['mismatched']} whose roadmap differs from the model (in no mean: "
                    "`mismatched` per cell in summary.csv), "
                )
            if extra.get("sweep_seconds") is None:  # --report-only
                f.write(
                    f"reported from runs.jsonl ({extra.get('missing', 0)} runs of the "
                    "selection not there).\n"
                )
            else:
                f.write(f"sweep time {extra.get('sweep_seconds')} s.\n")
    _grid_figure(rows, power, os.path.join(out_dir, "grid.png"))
    _roadmap_figure(runs, os.path.join(out_dir, "roadmap.png"))


def _grid_figure(rows, power, path):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    maps = sorted({r["map"] for r in rows})
    kins = [
        k
        for k in ("differential", "quadcopter", "fixedwing")
        if any(r["kinematics"] == k for r in rows)
    ]
    if not maps or not kins:
        return
    fig, axes = plt.subplots(
        len(kins), len(maps), figsize=(4.2 * len(maps), 3.3 * len(kins)), squeeze=False
    )
    colours = {"combinatorial": "tab:blue", "hierarchical": "tab:orange", "hybrid": "tab:green"}
    for i, kin in enumerate(kins):
        for j, mp in enumerate(maps):
            ax = axes[i][j]
            for arch, colour in colours.items():
                pts = sorted(
                    (
                        (r["n"], r["speedup_mean"], design_id(r))
                        for r in rows
                        if r["map"] == mp
                        and r["kinematics"] == kin
                        and r["arch"] == arch
                        and r["speedup_mean"] is not None
                    ),
                    key=lambda pt: pt[:2],
                )
                if not pts:
                    continue
                xs = [p[0] for p in pts]
                if power:
                    ys, labels = [], []
                    for _, s, design in pts:
                        p = power.get(design)
                        ys.append(s / p if p else float("nan"))
                        labels.append(f"({s:.0f}, {p:.1f})" if p else f"({s:.0f}, -)")
                else:
                    ys = [p[1] for p in pts]
                    labels = [f"{p[1]:.1f}" for p in pts]
                ax.plot(xs, ys, "o-", color=colour, label=arch)
                for x, y, lab in zip(xs, ys, labels):
                    ax.annotate(lab, (x, y), fontsize=6, textcoords="offset points", xytext=(2, 3))
            ax.set_title(f"{mp}, {kin}", fontsize=9)
            ax.set_xlabel("N (RRT cores)")
            ax.set_ylabel("efficiency S/P (1/W)" if power else "speed-up T(1)/T(N)")
            ax.set_xscale("log", base=2)
            ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _roadmap_figure(runs, path):
    hybrid = [
        r
        for r in runs
        if "error" not in r
        and r["spec"]["arch"] == "hybrid"
        and r.get("match")
        and r["spec"]["n"] > 1
    ]
    if not hybrid:
        return
    r = max(hybrid, key=lambda x: (x["spec"]["map"] == "map1", x["spec"]["n"]))
    from ..model import RrtCore
    from ..plot import draw_roadmap
    from ..scenario import Scenario

    spec = r["spec"]
    plan = Scenario(
        map=spec["map"],
        kinematics=spec["kinematics"],
        n=spec["n"],
        seed=spec["seed"],
        nodes=spec["nodes"],
        starts_seed=spec["starts_seed"],
    ).plan()
    records = []
    for cfg, count in zip(plan.configs, r["nodes_per_core"]):
        records += RrtCore(cfg).grow(count)[:count]
    comb = set(r.get("combinatorial_cores") or ())
    green, pink = "#2a9d3f", "#d6337f"
    draw_roadmap(
        plan.grid,
        records,
        path,
        n_cores=plan.n,
        colours=lambda core: green if core in comb else pink,
        labels={
            green: f"combinatorial ({len(comb)} cores)",
            pink: f"hierarchical ({plan.n - len(comb)} cores)",
        },
        title=f"hybrid N={plan.n}, M={len(comb)}: {sum(r['nodes_per_core'])} nodes",
    )
