"""OMPL's wall time to 10,000 nodes next to ours at 100 MHz (issue 16): prints table.md.

    python3 bench/results/ompl/compare.py [OMPL_DIR] [RUNS_DIR ...] > bench/results/ompl/table.md

OMPL_DIR holds the ``ompl-MAP-ROBOT-SPACE.json`` files of ``bench/run_ompl.sh``; each RUNS_DIR a
sweep's ``summary.json`` (its table's rows, every architecture over the same seeds; default:
``bench/results/paper-table``, which has every N since 2026-12-24). Ours per map and robot:
the mean cycle count over the seeds (every roadmap checked against the model) of T(1) and of
the fastest measured architecture at each N, at 100 MHz
(:func:`hybrid_rrt.bench.ompl_baseline.compare`).
"""

import glob
import json
import os
import sys

from hybrid_rrt.bench.ompl_baseline import compare

HERE = os.path.dirname(os.path.abspath(__file__))
CLOCK_HZ = 100e6
ROBOTS = ("differential", "quadcopter", "fixedwing")


def ompl_results(folder):
    out = {}
    for path in sorted(glob.glob(os.path.join(folder, "ompl-*.json"))):
        with open(path) as f:
            r = json.load(f)
        base = r["map"].removesuffix("-3d")
        out.setdefault((base, r["kinematics"]), []).append(r)
    return out


def ours(run_dirs):
    """``{(map, robot): {n: (cycles_mean, arch, reps)}}``: T(1), and the fastest arch per N."""
    best = {}
    for d in run_dirs:
        with open(os.path.join(d, "summary.json")) as f:
            rows = json.load(f)["rows"]
        for row in rows:
            if not row["all_match"]:
                continue
            key = (row["map"], row["kinematics"])
            n = row["n"]
            cur = best.setdefault(key, {}).get(n)
            reps = row["reps"]
            if n == 1:  # one row per seed, from the first folder that has T(1)
                if cur is not None and cur[1] != d:
                    continue
                c, a, k = cur or (0.0, d, 0)
                best[key][n] = ((c * k + row["cycles_mean"]) / (k + 1), a, k + 1)
            elif cur is None or row["cycles_mean"] < cur[0]:
                best[key][n] = (row["cycles_mean"], row["arch"], reps)
    return best


def main(argv):
    ompl_dir = argv[0] if argv else HERE
    run_dirs = argv[1:] or [os.path.join(HERE, "..", "paper-table")]
    om, us = ompl_results(ompl_dir), ours(run_dirs)
    print("# OMPL's RRT against ours: wall time to a 10,000-node roadmap\n")
    print(
        "OMPL: `ompl.geometric.RRT` 2.0.1, one thread, Python validity callbacks "
        "(`bench/run_ompl.sh`); mean over its reps. Ours: cycles from `start` to the 10,000th "
        "record at 100 MHz, mean over seeds (T(1) one core; N cores: the fastest architecture "
        "measured). `x` = OMPL's time / ours.\n"
    )
    ns = sorted({n for v in us.values() for n in v if n > 1})
    head = ["map", "robot", "OMPL space", "OMPL s (reps)"]
    head += ["ours T(1) us (x)"] + [f"ours N={n} us (x)" for n in ns]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for mp in ("map1", "map2", "map3"):
        for kin in ROBOTS:
            mine = us.get((mp, kin), {})
            for r in om.get((mp, kin), []):
                cells = [mp, kin, r["settings"]["space"], f"{r['mean_seconds']:.3f} ({r['reps']})"]
                for n in [1, *ns]:
                    if n not in mine:
                        cells.append("-")
                        continue
                    cyc, arch, reps = mine[n]
                    c = compare(cyc, r["mean_seconds"], CLOCK_HZ)
                    what = "" if n == 1 else f", {arch[:4]}."  # arch: the folder for T(1)
                    cells.append(f"{c['ours_seconds'] * 1e6:,.0f} ({c['speedup']:,.0f}x{what})")
                print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
