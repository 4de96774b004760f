"""Build and run-phase seconds of two sweeps of the same designs, per N:
``python3 compare.py BEFORE/runs.jsonl AFTER/runs.jsonl``.

For each N: the designs' build seconds (each design's first run), and the runs' phases summed
(``phase_seconds``: settle, run, read, check) and their process time (``run_seconds``); then
each design's mean cycles in both and whether every roadmap matched the model.
"""

import collections
import json
import sys

PHASES = ("settle", "run", "read", "check")


def load(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def per_n(runs):
    out = collections.defaultdict(collections.Counter)
    built = set()
    for r in runs:
        s = r["spec"]
        design = (s["n"], s["arch"], s.get("m"))
        if design not in built:
            built.add(design)
            out[s["n"]]["build"] += r.get("build_seconds", 0)
        for k, v in (r.get("phase_seconds") or {}).items():
            out[s["n"]][k] += v
        out[s["n"]]["process"] += r["run_seconds"]
        out[s["n"]]["runs"] += 1
    return out


def main(before_path, after_path):
    before, after = load(before_path), load(after_path)
    cols = ("runs", "build", *PHASES, "process")
    print("| N | sweep | " + " | ".join(cols) + " | build + process |")
    print("|---" * (len(cols) + 3) + "|")
    tb, ta = per_n(before), per_n(after)
    totals = {"before": collections.Counter(), "after": collections.Counter()}
    for n in sorted(set(tb) | set(ta)):
        for label, table in (("before", tb), ("after", ta)):
            row = table[n]
            totals[label].update(row)
            cells = " | ".join(f"{row[c]:.0f}" if c == "runs" else f"{row[c]:.1f}" for c in cols)
            print(f"| {n} | {label} | {cells} | {row['build'] + row['process']:.0f} |")
    for label, row in totals.items():
        cells = " | ".join(f"{row[c]:.0f}" for c in cols)
        print(f"| all | {label} | {cells} | {row['build'] + row['process']:.0f} |")
    print()
    cycles = {label: collections.defaultdict(list) for label in ("before", "after")}
    matched = {"before": True, "after": True}
    for label, runs in (("before", before), ("after", after)):
        for r in runs:
            cycles[label][(r["spec"]["n"], r["spec"]["arch"])].append(r["cycles"])
            matched[label] &= bool(r.get("match"))
    for key in sorted(cycles["after"]):
        b, a = cycles["before"].get(key, []), cycles["after"][key]
        print(key, "mean cycles", round(sum(b) / len(b)) if b else None, round(sum(a) / len(a)))
    print("every roadmap matched:", matched)


if __name__ == "__main__":
    main(*sys.argv[1:3])
