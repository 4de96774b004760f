"""Estimated power of the N = 64 write networks alone (docs/power.md method), from the
measured resources in bench/results/networks-v2/read-*-n64-*.json (synth_network.py, the
current design: read side v2). Run from the repository root:

    python3 bench/results/networks-v2/power_n64.py [--json]

Every figure is hybrid_rrt.power.estimate_power(resources) with its defaults: 100 MHz, toggle
rate 0.125 (Vivado's vector-less default), block-RAM enable 0.5 (an assumption), programmable
logic only (include_ps=False). "dynamic" is what the network block adds; "total" adds the
model's device static power (0.108 W, the whole xc7z020 die, not the network's own), as
hybrid-rrt's benchmarks do for whole systems. Read it as +-50 % (docs/power.md)."""

import glob
import json
import os
import sys

from hybrid_rrt.power import estimate_power

HERE = os.path.dirname(os.path.abspath(__file__))
# the issue's three networks first (hybrid at the planner's M, "auto" = 20 at 25 W), then
# any other N = 64 hybrid measured
FIRST = ["read-combinatorial-n64-r4", "read-hierarchical-n64-r4", "read-hybrid-n64-mauto-r4"]
COUNTS = ("lut", "ff", "carry4", "dsp", "bram18", "bram36", "lutram")


def rows():
    names = list(FIRST)

    def m_of(path):
        tag = os.path.basename(path).split("-m")[-1].split("-r")[0]
        return int(tag) if tag.isdigit() else -1

    for path in sorted(glob.glob(os.path.join(HERE, "read-hybrid-n64-m*-r4.json")), key=m_of):
        name = os.path.basename(path)[: -len(".json")]
        if name not in names:
            names.append(name)
    out = []
    for name in names:
        path = os.path.join(HERE, name + ".json")
        try:
            with open(path) as f:
                d = json.load(f)
        except (OSError, ValueError):
            continue
        res = {k: d["network"][k] for k in COUNTS}
        p = estimate_power(res)
        label = d["arch"] + (f" M={d['m']}" if d["arch"] == "hybrid" else "")
        if name == "read-hybrid-n64-mauto-r4":
            label += " (planner's M)"
        out.append({"file": name + ".json", "design": label, "resources": res, "power": p})
    return out


def main():
    rs = rows()
    if "--json" in sys.argv[1:]:
        print(
            json.dumps(
                [
                    {
                        "file": r["file"],
                        "design": r["design"],
                        "resources": r["resources"],
                        "dynamic_w": r["power"]["dynamic_w"],
                        "dynamic_total_w": r["power"]["dynamic_total_w"],
                        "static_w": r["power"]["static_w"],
                        "total_w": r["power"]["total_w"],
                    }
                    for r in rs
                ],
                indent=1,
            )
        )
        return
    print(
        "| design (N = 64) | LUT | LUT RAM | FF | CARRY4 | BRAM36 / BRAM18 | logic | LUT RAM | "
        "registers | carry | signals | clock tree | BRAM | dynamic (W) | "
        "total with die static (W) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rs:
        c = r["resources"]
        mw = {k: f"{1000 * v:.1f}" for k, v in r["power"]["dynamic_w"].items()}
        print(
            f"| {r['design']} | {c['lut']:,} | {c['lutram']:,} | {c['ff']:,} | {c['carry4']:,} | "
            f"{c['bram36']} / {c['bram18']} | {mw['logic']} | {mw['lutram']} | {mw['registers']} | "
            f"{mw['carry4']} | {mw['signals']} | {mw['clocks']} | {mw['bram']} | "
            f"{r['power']['dynamic_total_w']:.4f} | {r['power']['total_w']:.4f} |"
        )
    print(
        "\nPer-class columns in mW. estimate_power defaults: 100 MHz, toggle 0.125, BRAM enable "
        "0.5, PL only; static = the model's 0.108 W for the whole die (not the network's)."
    )


if __name__ == "__main__":
    main()
