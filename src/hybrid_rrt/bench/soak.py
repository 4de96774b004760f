"""``hybrid-rrt bench soak``: records through each write network, with a scoreboard per core.

:func:`soak` builds a :class:`hybrid_rrt.sim.soak.SoakHarness` for one network and runs
``hybrid_rrt.sim.tb_soak`` on it; :func:`summary` turns the counters into the figures the
command reports: per core, ``lost`` (sequence numbers the producer issued that never arrived
in order or ahead of order), ``duplicated`` (arrivals below the expected number: a repeat or a
late record) and ``reordered`` (arrivals above it). All three zero, with ``in_order == sent ==
issued`` for every core and no misrouted record or stream-rule error, means every record
arrived exactly once and in order.
"""

import time

__all__ = ["NETWORKS", "network_inputs", "soak", "summary"]

NETWORKS = ("hierarchical", "combinatorial", "hybrid")


def network_inputs(arch, n, m):
    """The combinatorial inputs of ``arch`` at ``n`` inputs; a hybrid's ``m`` are spread evenly
    (0, n/m, 2n/m, ...), the rest share the tree."""
    if arch == "hierarchical":
        return ()
    if arch == "combinatorial":
        return tuple(range(n))
    if not 0 < m < n:
        raise ValueError(f"A hybrid soak needs 0 < M < N = {n}, not {m!r}")
    return tuple(sorted({(i * n) // m for i in range(m)}))


def soak(
    arch,
    *,
    n,
    m=None,
    records,
    seed,
    stall,
    sim,
    saturate=False,
    depth=1024,
    fifo_depth=16,
    mutant=0,
    chunk=20_000,
    opt="fast-run",
    timeout_s=None,
):
    """Push about ``records`` records (``ceil(records / n)`` per core) through one network in
    ``sim``; returns :func:`summary` of the run plus its wall times. ``records_per_second``
    is the records over the run's wall time (simulator start-up included); ``cycles`` the
    cycles until the last record was stored, ``cycles_simulated`` all the cycles run (the
    testbench looks every ``chunk`` cycles), ``busy_records_per_cycle`` the rate while every
    core still had records to send. ``saturate``: every producer offers a record in every
    cycle (with ``stall=0``, ``busy_records_per_cycle`` is the saturation throughput: at
    most the roadmap's ports, M + 1 for a hybrid, 1 for the tree alone, N combinatorial)."""
    from .. import sim as simmod
    from ..sim.soak import soak_build

    comb = network_inputs(arch, n, m)
    quota = -(-records // n)
    t0 = time.perf_counter()
    b, _ = soak_build(n, comb, sim=sim, depth=depth, fifo_depth=fifo_depth, opt=opt)
    t1 = time.perf_counter()
    res = simmod.run(
        b,
        "hybrid_rrt.sim.tb_soak",
        timeout_s=timeout_s,
        args={
            "n": n,
            "quota": quota,
            "seed": seed,
            "stall": stall,
            "saturate": int(bool(saturate)),
            "mutant": mutant,
            "chunk": chunk,
            "drain": 20_000,
        },
    )
    t2 = time.perf_counter()
    out = summary(res.output)
    out.update(
        network=arch,
        n=n,
        m=len(comb),
        comb_inputs=list(comb),
        simulator=sim,
        seed=seed,
        stall_per_256=stall,
        saturate=bool(saturate),
        depth=depth,
        fifo_depth=fifo_depth,
        mutant=mutant,
        build_seconds=round(t1 - t0, 1),
        run_seconds=round(t2 - t1, 1),
        records_per_second=round(out["records"] / (t2 - t1)),
        records_per_cycle=round(out["records"] / max(1, out["cycles"]), 3),
        cycles_per_second=round(out["cycles_simulated"] / (t2 - t1)),
    )
    return out


def summary(raw):
    """Scoreboard figures from the testbench's counters (see the module docstring)."""
    n = len(raw["sent"])
    lost = [max(0, raw["issued"][k] - raw["in_order"][k] - raw["ahead"][k]) for k in range(n)]
    per_core = [
        {
            "core": k,
            "sent": raw["sent"][k],
            "received": raw["received"][k],
            "in_order": raw["in_order"][k],
            "lost": lost[k],
            "duplicated": raw["behind"][k],
            "reordered": raw["ahead"][k],
        }
        for k in range(n)
    ]
    exact = all(
        raw["in_order"][k] == raw["sent"][k] == raw["issued"][k] == raw["received"][k]
        for k in range(n)
    )
    out = {
        "records": sum(raw["received"]),
        "sent": sum(raw["sent"]),
        "lost": sum(lost),
        "duplicated": sum(raw["behind"]),
        "reordered": sum(raw["ahead"]),
        "misrouted": raw["misrouted"],
        "stream_rule_errors": raw["rule_errors"],
        "cycles": raw["last_store"],
        "cycles_simulated": raw["cycles"],
        "fills": raw["fills"],
        "stall_cycles": raw["stall_cycles"],
        "busy_cycles": raw["busy_cycles"],
        "busy_records_per_cycle": round(raw["busy_stores"] / max(1, raw["busy_cycles"]), 3),
        "per_core": per_core,
    }
    out["ok"] = bool(
        exact
        and out["lost"]
        == out["duplicated"]
        == out["reordered"]
        == out["misrouted"]
        == out["stream_rule_errors"]
        == 0
    )
    return out
