"""J(M), S_total(M), P_total(M) at N = 64 for each model set, and the planner's M per budget,
with the library's own functions (hybrid_rrt.planning: total_speedup, total_power, objective,
solve_m). Run from the repository root:

    python3 bench/results/networks-v2/plan/jm.py

Writes bench/results/networks-v2/plan/jm-n64.csv (every M) and prints a markdown summary."""

import csv
import os

import numpy as np

from hybrid_rrt.planning import (
    PAPER_MODELS,
    ModelSet,
    objective,
    solve_m,
    total_power,
    total_speedup,
)
from hybrid_rrt.planning.solver import InfeasibleBudget

HERE = os.path.dirname(os.path.abspath(__file__))
N = 64
BUDGETS = (2.2, 2.5, 3.0, 17.0, 25.0, 40.0)
SETS = [("paper", PAPER_MODELS)]
for label, name in (
    ("fitted, old network (networks/measurements.csv)", "fitted-networks-v1.json"),
    (
        "fitted, network block v2, no comb. N=64 row (measurements-netv2-no-comb64.csv)",
        "fitted-netv2-no-comb64.json",
    ),
    ("fitted, network block v2 + comb. N=64 row (measurements-netv2.csv)", "fitted-netv2.json"),
    ("fitted, paper's Table map1 differential", "fitted-paper-table.json"),
):
    path = os.path.join(HERE, name)
    if os.path.exists(path):
        SETS.append((label, ModelSet.load(path)))

m = np.arange(1, N + 1)
with open(os.path.join(HERE, "jm-n64.csv"), "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["models", "M", "S_total", "P_total_W", "J"])
    for label, ms in SETS:
        s, p, j = (
            total_speedup(N, m, models=ms),
            total_power(N, m, models=ms),
            objective(N, m, models=ms),
        )
        for row in zip(m, s, p, j):
            w.writerow([label, int(row[0])] + [f"{v:.6g}" for v in row[1:]])

print(f"N = {N}: J(M) = S_total(M) + 1/P_total(M) over M = 1..{N}\n")
print(
    "| models | argmax J (no budget) | J(1) | J(20) | J(64) | "
    "P_total(1) W | P_total(20) W | P_total(64) W | "
    + " | ".join(f"M at {b:g} W" for b in BUDGETS)
    + " |"
)
print("|---|---|---|---|---|---|---|---|" + "---|" * len(BUDGETS))
for label, ms in SETS:
    j = objective(N, m, models=ms)
    p = total_power(N, m, models=ms)
    best = int(m[int(np.argmax(j))])
    picks = []
    for b in BUDGETS:
        try:
            picks.append(str(solve_m(N, b, models=ms).m))
        except InfeasibleBudget:
            picks.append("infeasible")
    print(
        f"| {label} | {best} | {j[0]:.2f} | {j[19]:.2f} | {j[63]:.2f} | "
        f"{p[0]:.3f} | {p[19]:.3f} | {p[63]:.3f} | " + " | ".join(picks) + " |"
    )
