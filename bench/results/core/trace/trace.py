"""Cycle trace of one RRT core of the N = 64 plan (map1, differential), as `hybrid-rrt bench
core --n 64` builds it: RrtCore.from_config(cfg, unroll=2) -- own iterative CORDIC
(cordic="internal"), internal map memory, instrument=False -- run in Amaranth's Python
simulator with nodes.ready high, until 157 records (ceil(10000 / 64)).

Every cycle it samples the three FSM state signals (core "search", core "extend", box tree
"fsm") and internal strobes, found by name in the simulator's Design (no source edited).

    PYTHONPATH=src python bench/results/core/trace/trace.py [core ...]   (default: 0 5)
"""

import json
import sys
from collections import Counter, defaultdict
from pathlib import Path

from amaranth.sim import Simulator

from hybrid_rrt.gateware.core import RrtCore, config_value
from hybrid_rrt.scenario import Scenario

OUT = Path(__file__).resolve().parent


def names(sim):
    """{'path/signal': Signal} of every named signal of the simulator's design."""
    out = {}
    for info in sim._design.fragments.values():
        path = "/".join(info.name[1:])
        for sig, nm in info.signal_names.items():
            out.setdefault(f"{path}/{nm}" if path else nm, sig)
    return out


def decode(sig, v):
    return sig.decoder(v).split("/")[0] if sig.decoder else v


def trace(core_k):
    sc = Scenario(map="map1", kinematics="differential", n=64)
    cfg = sc.plan().configs[core_k]
    nodes = -(-sc.nodes // sc.n)
    dut = RrtCore.from_config(cfg, unroll=2)
    sim = Simulator(dut)
    sim.add_clock(1e-8)
    N = names(sim)

    def g(n):
        if n not in N:
            cands = [k for k in N if k.endswith(n.split("/")[-1])]
            raise KeyError(f"{n}; similar: {cands[:20]}")
        return N[n]

    probe = {
        "search": g("search_state"),
        "extend": g("extend_state"),
        "tree": g("tree/fsm_state"),
        "ext": g("ext/fsm_state"),
        "s_hold": g("s_hold"),
        "take": g("take"),
        "stale": g("stale"),
        "pend": g("pend"),
        "probe_go": g("probe_go"),
        "c_start": g("tree/c__start"),
        # box tree strobes
        "pop": g("tree/pop"),
        "pop_skip": g("tree/pop_skip"),
        "node_issue": g("tree/node_issue"),
        "fetch": g("tree/fetch"),
        "rb_node_en": g("tree/rb_node_en"),
        "decide": g("tree/decide"),
        "flush": g("tree/flush"),
        "ring_done": g("tree/ring_done"),
        "init_req": g("tree/init_req"),
        "sq_sel_bound": g("tree/sq_sel_bound"),
        "sq_bound_pending": g("tree/sq_bound_pending"),
        "c_pending": g("tree/c_pending"),
        "c_data": g("tree/c_data"),
        "fifo_rdy": g("tree/fifo/r_rdy"),
        "r_par": g("tree/r_entry")[-1],
        "it_run": g("tree/it_run"),
        "ahead": g("tree/ahead"),
        "a_valid": g("tree/a_valid"),
        "b_valid": g("tree/b_valid"),
        "a_par": g("tree/a_par"),
        "b_par": g("tree/b_par"),
        "w_par": g("tree/w_par"),
        "h_pend": g("tree/h_pend"),
        "hq_valid": g("tree/hq_valid"),
        "w_node": g("tree/w_node"),
        "d1_valid": g("tree/d1_valid"),
        # CORDIC (internal iterative) and collision checker
        "cu_busy": g("ext/cordic/unit/op__busy") if "ext/cordic/unit/op__busy" in N else None,
        "col_busy": g("col/checker/op__busy"),
        "col_fsm": g("col/checker/fsm_state"),
        "cu_fsm": g("ext/cordic/unit/fsm_state"),
        "smp_valid": g("sampler/sample__valid"),
        "col_start": g("col/checker/op__start"),
    }
    probe = {k: v for k, v in probe.items() if v is not None}
    rows = []
    res = {}

    async def tb(ctx):
        ctx.set(dut.nodes.ready, 1)
        ctx.set(dut.config, config_value(cfg))
        await ctx.tick()  # as tb_core: one edge after reset before start
        ctx.set(dut.start, 1)
        await ctx.tick()  # edge 0: start taken
        ctx.set(dut.start, 0)
        cyc = 0
        stamps = []
        while len(stamps) < nodes:
            row = {k: ctx.get(v) for k, v in probe.items()}
            transfer = ctx.get(dut.nodes.valid) and ctx.get(dut.nodes.ready)
            row["transfer"] = int(bool(transfer))
            rows.append(row)
            await ctx.tick()
            cyc += 1
            if transfer:
                stamps.append(cyc)
            if cyc > 200_000:
                raise RuntimeError("timeout")
        res["stamps"] = stamps
        res["samples"] = ctx.get(dut.samples)
        res["rejections"] = ctx.get(dut.rejections)

    sim.add_testbench(tb)
    sim.run()
    e1 = e2 = 0
    for r in rows:  # e1/e2_valid are unnamed registers: rebuilt from d1_valid and c_data
        r["e1_valid"], r["e2_valid"] = e1, e2
        e2, e1 = e1, int(r["d1_valid"] or r["c_data"])
        r["f_mine"] = int(r["fifo_rdy"] and r["r_par"] == r["w_par"])
    dec = {k: probe[k] for k in ("search", "extend", "tree", "ext", "col_fsm", "cu_fsm")}
    for r in rows:
        for k, s in dec.items():
            r[k] = decode(s, r[k])
    return cfg, res, rows


def analyse(core_k, res, rows):
    stamps = res["stamps"]
    total = stamps[-1]  # cycles from the start edge to the last record's edge
    root = stamps[0]
    samples = res["samples"]
    run = rows[:total]
    out = {
        "core": core_k,
        "cycles": total,
        "root_cycle": root,
        "nodes": len(stamps),
        "samples": samples,
        "rejections": res["rejections"],
    }
    # 1. states per FSM (whole run) and after the root (the growth phase)
    for fsm in ("search", "extend", "tree", "ext", "col_fsm", "cu_fsm"):
        out[f"{fsm}_states"] = dict(Counter(r[fsm] for r in run).most_common())
        out[f"{fsm}_states_after_root"] = dict(Counter(r[fsm] for r in run[root:]).most_common())
    # 2. who waits on whom (after the root)
    g = run[root:]
    wait = [r for r in g if r["extend"] == "WAIT"]
    held_unt = [
        r
        for r in g
        if r["search"] in ("S_HOLD", "S_HOLD_LINK") and r["s_hold"] and r["extend"] != "WAIT"
    ]
    out["who_waits"] = {
        "extend_WAIT_cycles": len(wait),
        "extend_WAIT_take_cycles": sum(r["take"] for r in wait),
        "extend_WAIT_no_result_cycles": sum(1 - r["take"] for r in wait),
        "extend_WAIT_by_search_state": dict(
            Counter(r["search"] for r in wait if not r["take"]).most_common()
        ),
        "extend_WAIT_by_tree_state": dict(
            Counter(r["tree"] for r in wait if not r["take"]).most_common()
        ),
        "result_held_untaken_cycles": len(held_unt),
        "result_held_untaken_by_extend_state": dict(
            Counter(r["extend"] for r in held_unt).most_common()
        ),
        "search_S_HOLD_stale_cycles": sum(
            1 for r in g if r["search"] == "S_HOLD" and not r["s_hold"]
        ),
    }
    # 3. inside queries: Q_RING (entered from another state: a query starts) .. Q_FETCH
    # (Q_START, the query's first state, was folded into Q_RING's first cycle)
    cats = Counter()
    queries = []
    cur = None
    prev = None
    for r in run:
        st = r["tree"]
        if st in ("Q_START", "Q_RING") and prev not in ("Q_START", "Q_RING"):
            cur = Counter()
            queries.append(cur)
        prev = st
        if st in ("Q_START", "Q_RING", "Q_FETCH") and cur is not None:
            cur["cycles"] += 1
            cur["rings"] += r["decide"]
            cur["head_reads"] += r["pop"]
            cur["node_reads"] += r["node_issue"]
            cur["skips"] += r["pop_skip"]
            if st == "Q_FETCH":
                c = "fetch_state"
            elif st == "Q_START":
                c = "q_start"
            elif r["pop"] and r["node_issue"]:
                c = "read_head+node"
            elif r["node_issue"]:
                c = "read_node"
            elif r["pop"]:
                c = "read_head"
            elif r["decide"]:
                c = "stop_test_decide"
            elif r["ring_done"]:
                c = (
                    "ring_done_blocked("
                    + (
                        "init_req"
                        if r["init_req"]
                        else "sq_bound"
                        if (r["sq_sel_bound"] or r["sq_bound_pending"])
                        else "consider"
                        if (r["c_pending"] or r["c_start"])
                        else "other"
                    )
                    + ")"
                )
            else:
                wp = r["w_par"]
                feed = (
                    r["f_mine"]
                    or (r["a_valid"] and r["a_par"] == wp)
                    or (r["b_valid"] and r["b_par"] == wp)
                    or (r["it_run"] and not r["ahead"])
                )
                if r["pop_skip"]:
                    c = "bubble_skip_box"
                elif r["h_pend"] or r["w_node"] or r["hq_valid"]:
                    c = "bubble_list_latency"
                elif r["d1_valid"] or r["e1_valid"] or r["e2_valid"]:
                    c = "drain_distance_pipe"
                elif feed:
                    c = "bubble_wait_iterator"
                else:
                    c = "bubble_other"
            if r["c_data"]:
                cur["consider_slots"] += 1
            cur[c] += 1
            cats[c] += 1
            if st == "Q_FETCH":
                cur = None
    nq = len(queries)
    tot = Counter()
    for q in queries:
        tot.update(q)
    out["queries"] = nq
    out["query_totals"] = dict(tot.most_common())
    out["query_per_query"] = {k: round(v / nq, 2) for k, v in tot.most_common()}
    out["rings_hist"] = dict(sorted(Counter(q["rings"] for q in queries).items()))
    # per query: reads vs cycles
    pairs = defaultdict(list)
    for q in queries:
        pairs[q["head_reads"] + q["node_reads"]].append(q["cycles"])
    out["query_reads_vs_cycles"] = {
        k: {"queries": len(v), "mean_cycles": round(sum(v) / len(v), 2)}
        for k, v in sorted(pairs.items())
    }
    # 4. extend side: (core extend state, extender state) pairs
    pair = Counter((r["extend"], r["ext"]) for r in g)
    out["extend_x_extender"] = {f"{a}/{b}": v for (a, b), v in pair.most_common()}
    if "cu_busy" in run[0]:
        out["cordic_busy_cycles"] = sum(r["cu_busy"] for r in g)
    out["collide_cycles"] = sum(1 for r in g if r["extend"] == "COLLIDE")
    out["col_busy_cycles"] = sum(r["col_busy"] for r in g)
    out["col_starts"] = sum(r["col_start"] for r in g)
    # tree ops while extending
    out["tree_state_during_extend_WAIT"] = dict(Counter(r["tree"] for r in wait).most_common())
    out["ring_end_split"] = ring_end_split(run)
    out["stale_paths"] = stale_paths(run)
    return out


def ring_end_split(rows):
    """Q_RING cycles without a read, by whether the ring they end is the query's last."""
    out = Counter()
    pend = Counter()
    for r in rows:
        if r["tree"] != "Q_RING":
            continue
        if r["decide"]:
            suf = "final" if r["flush"] else "next"
            out[f"decide_{suf}"] += 1
            for x, v in pend.items():
                out[f"{x}_{suf}"] += v
            pend = Counter()
        elif r["pop"] or r["node_issue"]:
            continue
        elif r["ring_done"]:
            pend["ring_done_blocked"] += 1
        elif r["pop_skip"]:
            pend["skip"] += 1
        elif r["h_pend"] or r["w_node"] or r["hq_valid"]:
            pend["list_latency"] += 1
        elif r["d1_valid"] or r["e1_valid"] or r["e2_valid"]:
            pend["drain"] += 1
        else:
            pend["wait_iterator"] += 1
    return dict(sorted(out.items()))


def stale_paths(rows):
    """Each node accepted while a query ran or its result was held (``stale``): the box tree
    state as it was accepted and the search states until it was considered."""
    c = Counter()
    for i in range(1, len(rows)):
        if rows[i]["stale"] and not rows[i - 1]["stale"]:
            path = []
            j = i
            while j < len(rows) and rows[j]["stale"]:
                if not path or path[-1] != rows[j]["search"]:
                    path.append(rows[j]["search"])
                j += 1
            c[f"{rows[i - 1]['tree']}: {'->'.join(path)}"] += 1
    return dict(c.most_common())


def main():
    ks = [int(a) for a in sys.argv[1:]] or [0, 5]
    allres = {}  # written to counts.json
    for k in ks:
        cfg, res, rows = trace(k)
        a = analyse(k, res, rows)
        allres[f"core{k}"] = a
        print(json.dumps({x: a[x] for x in ("core", "cycles", "nodes", "samples", "rejections")}))
        with open(OUT / f"trace-core{k}.json", "w") as f:
            json.dump(a, f, indent=1)
        # compact per-cycle trace (states only) for later inspection
        with open(OUT / f"cycles-core{k}.tsv", "w") as f:
            keys = list(rows[0])
            f.write("\t".join(["cycle", *keys]) + "\n")
            for i, r in enumerate(rows):
                f.write("\t".join([str(i), *(str(r[x]) for x in keys)]) + "\n")
    with open(OUT / "counts.json", "w") as f:
        json.dump(allres, f, indent=1)


if __name__ == "__main__":
    main()
