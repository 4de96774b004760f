"""Two paper-table sweeps run by run: ``python3 against.py BEFORE/runs.jsonl AFTER/runs.jsonl``.

Pairs the runs of the two files by their design and seed (map, robot, architecture, N, M,
seed, target, starts seed) and prints, per robot, N and architecture, how many pairs there
are, the mean and the range of the change in T (cycles, per cent, after against before), and
whether every roadmap of both matched the model. Runs in only one file are counted apart.
"""

import json
import sys
from collections import defaultdict


def load(path):
    runs = {}
    with open(path) as f:
        for line in f:
            try:
                r = json.loads(line)
            except json.JSONDecodeError:  # a torn last line of a stopped sweep
                continue
            if "error" in r or "cycles" not in r:
                continue
            s = r["spec"]
            m = r.get("m") if s["arch"] == "hybrid" else None
            key = (s["map"], s["kinematics"], s["arch"], s["n"], m, s["seed"], s["nodes"])
            runs[key + (s.get("starts_seed", 1),)] = r
    return runs


def main(before_path, after_path):
    before, after = load(before_path), load(after_path)
    cells = defaultdict(list)
    for key in before.keys() & after.keys():
        b, a = before[key], after[key]
        _, kin, arch, n = key[:4]
        change = 100.0 * (a["cycles"] - b["cycles"]) / b["cycles"]
        cells[(kin, n, arch)].append((change, bool(a.get("match")) and bool(b.get("match"))))
    print("| robot | N | architecture | pairs | mean change of T | range | all matched |")
    print("|---|---|---|---|---|---|---|")
    for (kin, n, arch), vals in sorted(cells.items()):
        ch = [v[0] for v in vals]
        print(
            f"| {kin} | {n} | {arch} | {len(vals)} | {sum(ch) / len(ch):+.2f} % | "
            f"{min(ch):+.2f} to {max(ch):+.2f} % | {'yes' if all(v[1] for v in vals) else 'no'} |"
        )
    print(
        f"\n{len(before.keys() & after.keys())} pairs; {len(before.keys() - after.keys())} runs "
        f"only before, {len(after.keys() - before.keys())} only after."
    )


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: against.py BEFORE/runs.jsonl AFTER/runs.jsonl")
    main(sys.argv[1], sys.argv[2])
