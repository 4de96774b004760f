"""A what-if data set for `hybrid-rrt plan --fit`: the measured rows of
bench/results/networks/measurements.csv (old network; speed-up from its Verilator runs, power =
hybrid_rrt.power.estimate_power of the summed per-block Yosys resources) with the write-network
block replaced by the current network alone (../read-<arch>-n<N>-r4.json, synth_network.py), so
the power column reflects the cheaper v2 networks. Speed-ups are the old runs' (the v2
network's N = 64 cycles are within 0.4 % of them, table.md). Only the combinatorial and
hierarchical rows are written: `plan --fit` skips hybrid rows. The combinatorial N = 64 row,
missing from measurements.csv (its old network never finished in Yosys), is added with the
old run's speed-up (74.621, summary.csv) and the hierarchical N = 64 design's core and map
blocks (the cores are the same block in every architecture: same LUT count at N = 4, 16, 32).

Not a new measurement: cores, map memories and speed-ups are the old design's (df5a79c-era
`bench/results/networks`), only the network block is current. Run from the repository root:

    cd bench/results/networks-v2/plan && python3 make_netv2_rows.py > measurements-netv2.csv

With --no-comb64 the added combinatorial N = 64 row is left out (the same rows as
measurements.csv, only the power changed), to tell the two changes apart.
"""

import csv
import json
import os
import sys

from hybrid_rrt.power import estimate_power

HERE = os.path.dirname(os.path.abspath(__file__))
V2 = os.path.dirname(HERE)
OLD = os.path.join(V2, "..", "networks")
K = ("lut", "ff", "carry4", "dsp", "bram18", "bram36", "lutram")

designs = {
    (e["arch"], e["n"], e["m"]): e for e in json.load(open(os.path.join(OLD, "designs.json")))
}
speedup = {}
for r in csv.DictReader(open(os.path.join(OLD, "summary.csv"))):
    speedup[(r["arch"], int(r["n"]), r["m"] or None)] = float(r["speedup_mean"])

w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(
    [
        "arch",
        "n",
        "m",
        "map",
        "kinematics",
        "speedup",
        "power",
        "old_power",
        "network_lut_old",
        "network_lut_v2",
        "note",
    ]
)
for arch in ("combinatorial", "hierarchical"):
    for n in (4, 16, 32, 64):
        try:
            net = json.load(open(os.path.join(V2, f"read-{arch}-n{n}-r4.json")))["network"]
        except (OSError, ValueError):
            print(f"skipped {arch} N={n}: no read-{arch}-n{n}-r4.json", file=sys.stderr)
            continue
        e = designs.get((arch, n, None))
        note = ""
        if (not e or not e.get("blocks")) and "--no-comb64" in sys.argv[1:]:
            continue
        if not e or not e.get("blocks"):
            e = designs[("hierarchical", n, None)]  # cores and map of the same N
            note = "cores+map of hierarchical design (old combinatorial did not synthesise)"
        blocks = dict(e["blocks"])
        old_net = blocks.pop("network")
        total = {k: sum(b[k] * b.get("count", 1) for b in blocks.values()) + net[k] for k in K}
        p = estimate_power(total)["total_w"]
        w.writerow(
            [
                arch,
                n,
                "",
                "map1",
                "differential",
                speedup[(arch, n, None)],
                round(p, 4),
                round(e["power_w"], 4) if not note else "",
                old_net["lut"] if not note else "",
                net["lut"],
                note,
            ]
        )
