"""``hybrid-rrt bench soak-axi``: random AXI4-Lite traffic against the accelerator's slave, every
response checked against a register model (:mod:`hybrid_rrt.sim.tb_axi_traffic`).

The design is the one the cocotb tests of the slave use (:data:`BUILTIN`: differential drive,
4 cores, hybrid M = 1, a roadmap of 200 records, so window slots 200-255 are unmapped, and a
built-in TARGET of 100), so the soak and the tests exercise the same decoder.
"""

import time

from ..scenario import Scenario

__all__ = ["BUILTIN", "DEPTH", "TARGET", "AXI_PARAMS", "axi_design", "soak_axi"]

BUILTIN = Scenario(map="map1", kinematics="differential", n=4, seed=3, nodes=100, capacity=64)
DEPTH = 200
TARGET = 100


AXI_PARAMS = {"arch": "hybrid", "m": 1, "depth": DEPTH, "target": TARGET}


def axi_design():
    """The slave under test: an :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` of
    :data:`BUILTIN` with :data:`AXI_PARAMS`."""
    from ..gateware.axi import RrtAxiLite

    return RrtAxiLite(BUILTIN.plan(), **AXI_PARAMS)


def soak_axi(
    *,
    transactions,
    seed,
    sim,
    pause=48,
    mutant="",
    opt="fast-run",
    timeout_s=None,
    tx_timeout_cycles=5_000,
):
    """Run ``transactions`` random accesses in ``sim``; returns the testbench's counts plus
    ``ok`` (no mismatch), wall times and ``transactions_per_second`` (over the run's wall time,
    simulator start-up included). ``tx_timeout_cycles``: the watchdog's limit per access (a
    hang fails the cocotb test: :class:`~hybrid_rrt.sim.SimulationFailed`)."""
    from .. import sim as simmod
    from ..sim.hdl import axi_build

    t0 = time.perf_counter()
    b, dut = axi_build(BUILTIN.plan(), sim=sim, opt=opt, **AXI_PARAMS)
    t1 = time.perf_counter()
    res = simmod.run(
        b,
        "hybrid_rrt.sim.tb_axi_traffic",
        timeout_s=timeout_s,
        args={
            "regs": dut.regs.as_dict(),
            "info": dut.info_words(),
            "builtin": BUILTIN.to_dict(),
            "target_builtin": TARGET,
            "transactions": transactions,
            "seed": seed,
            "pause": pause,
            "mutant": mutant,
            "tx_timeout_cycles": tx_timeout_cycles,
        },
    )
    t2 = time.perf_counter()
    out = dict(res.output)
    out.update(
        ok=out["mismatches"] == 0 and out["transactions"] == transactions,
        simulator=sim,
        seed=seed,
        pause_per_256=pause,
        mutant=mutant,
        build_seconds=round(t1 - t0, 1),
        run_seconds=round(t2 - t1, 1),
        transactions_per_second=round(out["transactions"] / (t2 - t1)),
        cycles_per_transaction=round(out["cycles"] / max(1, out["transactions"]), 2),
    )
    return out
