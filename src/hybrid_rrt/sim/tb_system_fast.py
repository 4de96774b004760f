"""cocotb testbench of a whole system, the fast path: the design runs free between start and
``done``, then the roadmap is read back and checked; one simulator process runs a batch of
scenarios that differ only in their seeds, one after the other.

Python wakes up only a handful of times while the system plans: the design is the
:func:`~hybrid_rrt.sim.verilog.free_running` wrapper (``system_build(..., free_running=True)``),
whose clock runs inside the simulator (no Python and no VPI call per edge; cocotb's GPI clock,
used before, drives each edge through VPI and was half as fast on one core), the settling time
after reset is one :class:`~cocotb.triggers.Timer` (not a count of clock edges), and the run
itself is one ``First(RisingEdge(dut.done), Timer(max_cycles))``. After ``done`` the testbench
reads the cycle counter, the node count and ``incomplete``; the wrapper's read-out (its
``readout_rows``: :meth:`~hybrid_rrt.gateware.system.RrtSystem.roadmap_rows`, the roadmap's
memory arrays by their hierarchical names) then writes the whole roadmap to a file in the
order of the read port's addresses, in one clock edge: no cycle of the design is simulated
for it (read in Python one word per cycle, the read-out took 2 to 8 s of a run; through the
read port inside the simulator, one cycle of the whole design per word, as long as an N = 64
system's run). The
records are checked bit for bit with :func:`~hybrid_rrt.model.check_roadmap` exactly as the
per-cycle testbench does (both through :mod:`~hybrid_rrt.sim.model_cache`, which keeps a plan's
grown model trees for the other architectures of the plan).

A batch: each scenario after the first starts with a reset (3 cycles) and the same settling
time as the first, its seeds on the design's seed inputs; the design and its memories are
what the previous run left, as on the board, where runs follow each other without a
reconfiguration. The simulator's start (about 9 s with the imports) is paid once per batch.

Limits -- what this path does *not* check (the per-cycle :mod:`~hybrid_rrt.sim.tb_system`, the
core and network testbenches do):

* nothing between start and ``done``: no stream rules, no per-cycle monitor, no record seen in
  flight; only the final roadmap, the counter and the status;
* no backpressure, no reset in the middle of a run;
* the read-out takes the records from the banks' memories, not through ``r_addr`` /
  ``r_data``: the read port's address walker and multiplexer are not exercised here (the
  per-cycle testbench, the AXI testbenches and the roadmap's own tests read through them).
  It has been run in Verilator only (``hybrid-rrt simulate --fast`` refuses Icarus).

Arguments (:func:`~hybrid_rrt.sim.tb_args`; an unknown key is an error): those of
:mod:`~hybrid_rrt.sim.tb_system` with ``scenarios`` (a list of Scenario dicts, run in order:
the design must be built for their common :func:`~hybrid_rrt.sim.hdl.design_key`) in place of
``scenario``, and ``check_scenarios`` (a list of Scenario dicts, one per run, that the checker
uses instead of the run's own, default none; a test gives a wrong seed to see a mismatch
reported). Output: ``runs``, one dict per scenario with the output of
:mod:`~hybrid_rrt.sim.tb_system`, ``wall_seconds`` with the wall-clock time of each phase
(``settle``: reset to start, ``run``: start to ``done``, ``read``, ``check``) and
``run_cycles_per_second`` (the counter's cycles over the ``run`` phase's wall time).
"""

import time
from pathlib import Path

import cocotb
from cocotb.triggers import ClockCycles, First, ReadOnly, RisingEdge, Timer

from ..gateware import CLOCK_PERIOD_NS
from ..gateware.records import record_from_int
from ..gateware.system import settle_cycles
from ..scenario import Scenario
from . import tb_args, tb_output
from .model_cache import check_roadmap_cached
from .tb_system import OPTIONAL as _SYSTEM_OPTIONAL
from .verilog import READOUT_FILE

OPTIONAL = {**_SYSTEM_OPTIONAL, "check_scenarios": None}
PERIOD_NS = CLOCK_PERIOD_NS  # the design's clock (gateware.CLOCK_HZ)


async def read_roadmap_out(dut, count: int) -> list[int]:
    """The first ``count`` words of the roadmap through the wrapper's read-out: the simulator
    writes them from the roadmap's memory arrays to :data:`~hybrid_rrt.sim.verilog.READOUT_FILE`
    in the one clock edge that starts it (no cycle of the design runs for it)."""
    dut.tb_read_n.value = count
    dut.tb_read_go.value = 1
    await RisingEdge(dut.tb_read_done)  # the file is closed at this edge
    dut.tb_read_go.value = 0
    words = [int(w, 16) for w in Path(READOUT_FILE).read_text().split()]
    if len(words) != count:
        raise AssertionError(f"read-out gave {len(words)} words, not {count}")
    return words


async def _run(dut, args, plan, check_plan):
    """One scenario: reset, settle, start, run to ``done``, read out, check; its output."""
    kin = plan.kinematics
    widths = args["record_widths"]
    wall = {}
    t0 = time.perf_counter()
    dut.rst.value = 1
    dut.start.value = 0
    for k, cfg in enumerate(plan.configs):
        getattr(dut, f"seeds__{k}").value = cfg.seed
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    # the settle-th edge from here, as tb_system's ClockCycles(settle), without a wake-up per edge
    settle = args["settle"] if args["settle"] is not None else settle_cycles(plan)
    await Timer(settle * PERIOD_NS - 1, "ns")  # cores clear their box tables
    await RisingEdge(dut.clk)
    dut.start.value = 1
    await RisingEdge(dut.clk)
    dut.start.value = 0
    t1 = time.perf_counter()
    wall["settle"] = t1 - t0
    await First(RisingEdge(dut.done), Timer(PERIOD_NS * args["max_cycles"], "ns"))
    await ReadOnly()
    wall["run"] = time.perf_counter() - t1
    if not int(dut.done.value):
        raise AssertionError(f"no done within {args['max_cycles']} cycles")
    cycles = int(dut.cycles.value)
    count = int(dut.count.value)
    incomplete = bool(int(dut.incomplete.value))
    t2 = time.perf_counter()
    await RisingEdge(dut.clk)  # out of the read-only phase
    words = await read_roadmap_out(dut, count)
    records = [record_from_int(w, kin, **widths) for w in words]
    t3 = time.perf_counter()
    wall["read"] = t3 - t2
    per_core = [0] * plan.n
    for r in records:
        if 0 <= r.core < plan.n:
            per_core[r.core] += 1
    out = {"cycles": cycles, "nodes": count, "nodes_per_core": per_core, "incomplete": incomplete}
    if args["check"]:
        res = check_roadmap_cached(records, check_plan)
        out["match"] = res.ok
        out["errors"] = res.errors[:5]
    wall["check"] = time.perf_counter() - t3
    out["wall_seconds"] = {k: round(v, 3) for k, v in wall.items()}
    out["run_cycles_per_second"] = round(cycles / wall["run"]) if wall["run"] > 0 else None
    return out


@cocotb.test()
async def system_fast(dut):
    args = tb_args(required=("scenarios", "target", "record_widths"), optional=OPTIONAL)
    dut._log.info(
        f"design: arch {args['arch']}, M {args['m']}, comb_cores "
        f"{args['comb_cores']}, unroll {args['unroll']} (fast path, "
        f"{len(args['scenarios'])} scenarios)"
    )
    plans = [Scenario.from_dict(sc).plan() for sc in args["scenarios"]]
    checks = args["check_scenarios"]
    check_plans = plans if checks is None else [Scenario.from_dict(sc).plan() for sc in checks]
    if len(check_plans) != len(plans):
        raise ValueError(f"{len(check_plans)} check scenarios for {len(plans)} scenarios")
    dut.rst.value = 1
    dut.start.value = 0
    dut.r_addr.value = 0
    dut.tb_read_go.value = 0
    dut.tb_read_n.value = 0
    dut.target.value = args["target"]
    runs = []
    for plan, check_plan in zip(plans, check_plans):
        runs.append(await _run(dut, args, plan, check_plan))
    tb_output(runs=runs)
    for out in runs:
        if args["check"] and args["assert_match"]:
            assert out["match"], f"roadmap differs from the model: {out['errors']}"
        if args["assert_complete"]:
            assert not out["incomplete"] and out["nodes"] == args["target"], (
                f"{out['nodes']} of {args['target']} nodes"
            )
