"""Tables for bench/results/networks-v2 (run from the repository root):
python3 bench/results/networks-v2/summarise.py > bench/results/networks-v2/table.md"""

import contextlib
import glob
import io
import json
import os
import re
import runpy

HERE = os.path.dirname(os.path.abspath(__file__))
OLD = os.path.join(HERE, "..", "networks")
TARGET = {"combinatorial": 5320, "hierarchical": 4000, "hybrid-auto": 2700}


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def timing(name):
    try:
        log = open(os.path.join(HERE, name + ".log")).read()
    except OSError:
        return None, None
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", log)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", log)
    secs = None
    if wall:
        parts = [float(p) for p in wall.group(1).split(":")]
        secs = sum(p * 60**i for i, p in enumerate(reversed(parts)))
    return secs, (int(rss.group(1)) / 1024 if rss else None)


def rc(name):
    try:
        return open(os.path.join(HERE, name + ".rc")).read().strip()
    except OSError:
        return None


old = {}
for e in load(os.path.join(OLD, "designs.json")) or []:
    old[(e["arch"], e["n"], e["m"])] = e
old_runs = {}
for line in open(os.path.join(OLD, "runs.jsonl")):
    r = json.loads(line)
    old_runs[(r["arch"], r["n"], r["m"])] = r
old_auto = {}  # the old planner's M per N: the hybrid design whose M is not 2 or 8
for a, n, m in old:
    if a == "hybrid" and m not in (2, 8):
        old_auto[n] = m


def f(v):
    return "-" if v is None else f"{v:,}"


def row(*cells):
    """One Markdown table row (an empty cell is "| |")."""
    print("|" + "|".join(f" {c} " if str(c) else " " for c in cells) + "|")


def header(*names):
    """A Markdown table's header and rule."""
    row(*names)
    print("|" + "---|" * len(names))


def why_not(name, seconds):
    """Why a run has no result: not run, stopped by its timeout, or failed."""
    status = rc(name)
    if status is None:
        return "not run"
    if status == "124":
        return f"not finished (stopped after {seconds} s)"
    return f"failed (rc {status})"


designs = []
for n in (4, 16, 32, 64):
    designs += [
        ("combinatorial", n, None),
        ("hierarchical", n, None),
        ("hybrid", n, "auto"),
        ("hybrid", n, 2),
    ]
    if n >= 8:
        designs.append(("hybrid", n, 8))
    if n == 64:
        designs.append(("hybrid", n, 32))

print("## Network resources (Yosys synth_xilinx per block, map1 differential, 10,000 nodes)\n")
header(
    "N",
    "design",
    "M",
    "network LUT",
    "FF",
    "BRAM36 / BRAM18",
    "longest path (cells)",
    "cores LUT (total)",
    "system LUT",
    "fits xc7z020",
    "old network LUT (M)",
    "old path",
    "old system LUT",
    "Yosys wall (s)",
)
for arch, n, m in designs:
    name = f"res-{arch}-n{n}" + (f"-m{m}" if m is not None else "")
    d = load(os.path.join(HERE, name + ".json"))
    label = arch if m is None else f"hybrid M={m}"
    wall, _ = timing(name)
    om = old_auto.get(n) if m == "auto" else m
    o = old.get((arch, n, om))
    ob = ((o or {}).get("blocks") or {}).get("network") or {}
    orr = (o or {}).get("resources") or {}
    oldcol = f"{f(ob.get('lut'))}" + (f" (M={om})" if arch == "hybrid" and ob else "")
    if o and o.get("error"):
        oldcol = "not finished (" + o["error"] + ")"
    if not d:
        why = why_not(name, 900)
        row(
            n,
            label,
            "-",
            why,
            "",
            "",
            "",
            "",
            "",
            "",
            oldcol,
            f(ob.get("logic_levels")),
            f(orr.get("lut")),
            f(round(wall)) if wall else "-",
        )
        continue
    net, cores = d["network"], d["cores"]
    mm = d.get("m") if arch == "hybrid" else "-"
    row(
        n,
        label,
        mm,
        f(net["lut"]),
        f(net["ff"]),
        f"{net['bram36']} / {net['bram18']}",
        net["logic_levels"],
        f(cores["lut"]),
        f(d["lut"]),
        "yes" if d["fits_xc7z020"] else "no",
        oldcol,
        f(ob.get("logic_levels")),
        f(orr.get("lut")),
        f(round(wall)) if wall else "-",
    )

print("\n## Targets at N = 64 (issue)\n")
# the network block of the per-block system run (res-*), then the network alone (synth_network.py)
# with tree v2 (net-*) and with read side v2 (read-*: the read OR and bank rows); met/not met
# for the newest of them
header(
    "design",
    "target",
    "measured network LUT",
    "network alone, tree v2: LUT / path",
    "network alone, read side v2: LUT / path",
    "LUT met",
    "longest path (<= 12)",
    "path met",
)
for arch, name, key in (
    ("combinatorial", "res-combinatorial-n64", "combinatorial"),
    ("hierarchical", "res-hierarchical-n64", "hierarchical"),
    ("hybrid (planner's M)", "res-hybrid-n64-mauto", "hybrid-auto"),
):
    d = load(os.path.join(HERE, name + ".json"))
    base = name[len("res-") :]
    alone = [
        (load(os.path.join(HERE, f"{kind}-{base}-r4.json")) or {}).get("network")
        for kind in ("net", "read")
    ]
    cols = [f"{f(a['lut'])} / {a['logic_levels']}" if a else "-" for a in alone]
    if not d:
        row(arch, f"<= {f(TARGET[key])}", "not measured", cols[0], cols[1], "-", "-", "-")
        continue
    newest = next((a for a in reversed(alone) if a), d["network"])
    lut, lv = newest["lut"], newest["logic_levels"]
    lab = arch + (f", M = {d['m']}" if key == "hybrid-auto" else "")
    row(
        lab,
        f"<= {f(TARGET[key])}",
        f(d["network"]["lut"]),
        cols[0],
        cols[1],
        "met" if lut <= TARGET[key] else "not met",
        lv,
        "met" if lv <= 12 else "not met",
    )
others = []
for arch, n, m in designs:
    name = f"res-{arch}-n{n}" + (f"-m{m}" if m is not None else "")
    d = load(os.path.join(HERE, name + ".json"))
    if d and d["network"]["logic_levels"] > 12:
        others.append(f"{name}: {d['network']['logic_levels']}")
print(
    "\nNetworks over 12 cells of longest path (all N): "
    + (", ".join(others) if others else "none")
    + "."
)

print("\n## Bit-exact Verilator runs at N = 64\n")
header(
    "design",
    "M",
    "cycles",
    "match",
    "nodes",
    "build (s)",
    "run (s)",
    "wall (s)",
    "max RSS (MiB)",
    "old cycles",
    "old build (s)",
    "old wall (s)",
)
for arch, name, m in (
    ("combinatorial", "sim-combinatorial-n64", None),
    ("hierarchical", "sim-hierarchical-n64", None),
    ("hybrid", "sim-hybrid-n64-mauto", "auto"),
):
    d = load(os.path.join(HERE, name + ".json"))
    wall, rss = timing(name)
    om = old_auto.get(64) if m == "auto" else None
    o = old_runs.get((arch, 64, om)) or {}
    if not d:
        why = why_not(name, 1500)
        row(
            arch,
            "-",
            why,
            "",
            "",
            "",
            "",
            f(round(wall)) if wall else "-",
            "",
            f(o.get("cycles")),
            o.get("build_seconds", "-"),
            o.get("wall_seconds", "-"),
        )
        continue
    mm = d.get("m") if arch == "hybrid" else "-"
    oc = f(o.get("cycles")) + (f" (M={om})" if om else "")
    row(
        arch,
        mm,
        f(d["cycles"]),
        d["match"],
        f(d["nodes"]),
        d.get("build_seconds", "-"),
        d.get("run_seconds", "-"),
        f(round(wall)) if wall else "-",
        f(round(rss)) if rss else "-",
        oc,
        o.get("build_seconds", "-"),
        o.get("wall_seconds", "-"),
    )

# the write network alone (phase net: synth_network.py, tree v2), against the same network
# before tree v2 (before-*.json: synth_network.py run on a worktree of 4cca2f5, the commit
# before it; see README.md), else at N = 64 the network block of res-*.json (df5a79c: the network's
# gateware did not change from there to 4cca2f5, and the combinatorial networks, which tree v2
# does not touch, came out the same; the N = 4 res-*.json are older, 102-bit records)
nets = sorted(glob.glob(os.path.join(HERE, "net-*.json")))
if nets:
    print("\n## Write network alone, tree v2 (phase `net`, synth_network.py)\n")
    header(
        "N",
        "design",
        "M",
        "tree radix",
        "tree POLLs / FIFOs",
        "network LUT",
        "FF",
        "LUT RAM",
        "BRAM36 / BRAM18",
        "longest path (cells)",
        "before tree v2: LUT / FF / path",
        "read side v2: LUT / FF / BRAM36 / path",
    )
    for path in nets:
        d = load(path)
        if not d:
            continue
        r = d["network"]
        arch, n = d["arch"], d["n"]
        base = os.path.basename(path)[len("net-") : -len(".json")].rsplit("-r", 1)[0]
        o = (load(os.path.join(HERE, f"before-{base}.json")) or {}).get("network")
        if not o and n == 64:  # the per-block run of df5a79c (network code unchanged to 4cca2f5)
            o = (load(os.path.join(HERE, f"res-{base}.json")) or {}).get("network")
        before = (
            f"{f(o['lut'])} / {f(o['ff'])} / {o['logic_levels']}" if o and d["radix"] == 4 else "-"
        )
        mm = d["m"] if arch == "hybrid" else "-"
        # read side v2 (read-*.json: the same command after the read OR and bank rows)
        a = (load(path.replace(os.sep + "net-", os.sep + "read-")) or {}).get("network")
        after = (
            f"{f(a['lut'])} / {f(a['ff'])} / {a['bram36']} / {a['logic_levels']}"
            if a
            else "not run"
        )
        row(
            n,
            arch,
            mm,
            d["radix"],
            f"{d['tree_polls']} / {d['tree_fifos']}",
            f(r["lut"]),
            f(r["ff"]),
            f(r["lutram"]),
            f"{r['bram36']} / {r['bram18']}",
            r["logic_levels"],
            before,
            after,
        )

# the write network alone on the current design (read side v2: read-*.json, run_read.sh), every
# N and M of the issue; cache_hits.txt lists the runs served from hybrid-rrt's synthesis cache
# (no Yosys run: their seconds are the Verilog emission and the look-up)
try:
    hits = set(open(os.path.join(HERE, "cache_hits.txt")).read().split())
except OSError:
    hits = set()
print("\n## Write network alone, current design (read side v2)\n")
print(
    "`synth_network.py ARCH N M 4` (`run_read.sh`), radix-4 tree, map1 differential, "
    "10,000 nodes. "
    '"Longest path N cells" is Yosys\' `ltp` count of cells (unit delay per cell: a CARRY4 counts '
    "as much as a LUT) on the longest path between registers and block RAMs (`logic_levels`), "
    "not a "
    "timing result. LUT includes LUT RAM. Yosys wall = the "
    "`seconds` of the JSON (emitting the Verilog and synthesising it).\n"
)
header(
    "N",
    "design",
    "M",
    "tree POLLs / FIFOs",
    "LUT",
    "FF",
    "LUT RAM",
    "BRAM36 / BRAM18",
    "longest path N cells",
    "Yosys wall (s)",
)
over = []
for n in (4, 16, 32, 64):
    for arch, m in (
        ("combinatorial", None),
        ("hierarchical", None),
        ("hybrid", "auto"),
        ("hybrid", 2),
        ("hybrid", 8),
        ("hybrid", 32),
    ):
        if m not in (None, "auto") and m > n:
            continue
        name = f"read-{arch}-n{n}" + (f"-m{m}" if m is not None else "") + "-r4"
        d = load(os.path.join(HERE, name + ".json"))
        label = arch if m is None else f"hybrid M={m}"
        if not d:
            why = why_not(name, 900)
            row(n, label, "-", "", why, "", "", "", "", "")
            continue
        r = d["network"]
        mm = d["m"] if arch == "hybrid" else "-"
        secs = f"{d['seconds']:,}" + (" (cache hit)" if name in hits else "")
        lv = r["logic_levels"]
        if lv > 12:
            over.append(f"N = {n} {label}: {lv}")
        row(
            n,
            label,
            mm,
            f"{d['tree_polls']} / {d['tree_fifos']}",
            f(r["lut"]),
            f(r["ff"]),
            f(r["lutram"]),
            f"{r['bram36']} / {r['bram18']}",
            lv,
            secs,
        )
print(
    "\nNetworks with a longest path over 12 cells: " + ("; ".join(over) if over else "none") + "."
)

# power of the three N = 64 networks (power_n64.py: hybrid_rrt.power.estimate_power)
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    runpy.run_path(os.path.join(HERE, "power_n64.py"), run_name="__main__")
print("\n## Estimated power of the write networks at N = 64 (docs/power.md, `power_n64.py`)\n")
print(buf.getvalue().rstrip())
