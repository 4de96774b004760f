"""cocotb testbench of a whole system, the fast path: the design runs free between start and
``done``, then the roadmap is read back and checked.

Python wakes up only a handful of times while the system plans: the design is the
:func:`~hybrid_rrt.sim.verilog.free_running` wrapper (``system_build(..., free_running=True)``),
whose clock runs inside the simulator (no Python and no VPI call per edge; cocotb's GPI clock,
used before, drives each edge through VPI and was half as fast on one core), the settling time
after reset is one :class:`~cocotb.triggers.Timer` (not a count of clock edges), and the run
itself is one ``First(RisingEdge(dut.done), Timer(max_cycles))``. After ``done`` the testbench
reads the cycle counter, the node count and ``incomplete``, then the whole roadmap through the
system's read port (``r_addr`` / ``r_data``, the port the AXI slave uses; one cycle of read
latency), pipelined: one address per cycle, where :mod:`~hybrid_rrt.sim.tb_system` takes two.
The records are checked bit for bit with :func:`~hybrid_rrt.model.check_roadmap` exactly as the
per-cycle testbench does.

Limits -- what this path does *not* check (the per-cycle :mod:`~hybrid_rrt.sim.tb_system`, the
core and network testbenches do):

* nothing between start and ``done``: no stream rules, no per-cycle monitor, no record seen in
  flight; only the final roadmap, the counter and the status;
* no backpressure, no reset in the middle of a run;
* the pipelined read drives the next address in the same time step as it samples ``r_data``,
  so it needs ``r_data`` to be registered (no combinational path from ``r_addr``); the check
  fails if it is not. It has been run in Verilator only (``hybrid-rrt simulate --fast``
  refuses Icarus).

Arguments (:func:`~hybrid_rrt.sim.tb_args`; an unknown key is an error): those of
:mod:`~hybrid_rrt.sim.tb_system`, and ``check_scenario`` (a Scenario dict the checker uses
instead of ``scenario``, default none: the run's own; a test gives it a wrong seed to see a
mismatch reported). Output: that of :mod:`~hybrid_rrt.sim.tb_system`, and ``wall_seconds`` with
the wall-clock time of each phase (``settle``, ``run``: start to ``done``, ``read``, ``check``)
and ``run_cycles_per_second`` (the counter's cycles over the ``run`` phase's wall time).
"""

import time

import cocotb
from cocotb.triggers import ClockCycles, First, ReadOnly, RisingEdge, Timer

from ..gateware.records import record_from_int
from ..model import check_roadmap
from ..scenario import Scenario
from . import tb_args, tb_output
from .tb_system import OPTIONAL as _SYSTEM_OPTIONAL

OPTIONAL = {**_SYSTEM_OPTIONAL, "check_scenario": None}
PERIOD_NS = 10


async def read_roadmap_pipelined(dut, count: int) -> list[int]:
    """The first ``count`` words of the roadmap, one address per cycle: after each rising edge
    the next address is driven (the port registers it at the following edge) and, in the
    read-only phase of the same edge, ``r_data`` holds the word of the address registered at
    this edge (one cycle of read latency)."""
    await RisingEdge(dut.clk)
    dut.r_addr.value = 0
    words = []
    for a in range(1, count + 1):
        await RisingEdge(dut.clk)  # the port registers address a - 1 here
        if a < count:
            dut.r_addr.value = a
        await ReadOnly()
        words.append(int(dut.r_data.value))
    return words


@cocotb.test()
async def system_fast(dut):
    args = tb_args(required=("scenario", "target", "record_widths"), optional=OPTIONAL)
    dut._log.info(
        f"design: arch {args['arch']}, M {args['m']}, comb_cores "
        f"{args['comb_cores']}, unroll {args['unroll']} (fast path)"
    )
    plan = Scenario.from_dict(args["scenario"]).plan()
    check_plan = (
        plan
        if args["check_scenario"] is None
        else Scenario.from_dict(args["check_scenario"]).plan()
    )
    kin = plan.kinematics
    target = args["target"]
    widths = args["record_widths"]
    wall = {}
    t0 = time.perf_counter()
    dut.rst.value = 1
    dut.start.value = 0
    dut.r_addr.value = 0
    dut.target.value = target
    for k, cfg in enumerate(plan.configs):
        getattr(dut, f"seeds__{k}").value = cfg.seed
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    # the settle-th edge from here, as tb_system's ClockCycles(settle), without a wake-up per edge
    await Timer(args["settle"] * PERIOD_NS - 1, "ns")  # cores clear their box tables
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
    records = [record_from_int(w, kin, **widths) for w in await read_roadmap_pipelined(dut, count)]
    t3 = time.perf_counter()
    wall["read"] = t3 - t2
    per_core = [0] * plan.n
    for r in records:
        if 0 <= r.core < plan.n:
            per_core[r.core] += 1
    out = {"cycles": cycles, "nodes": count, "nodes_per_core": per_core, "incomplete": incomplete}
    if args["check"]:
        res = check_roadmap(records, check_plan)
        out["match"] = res.ok
        out["errors"] = res.errors[:5]
    wall["check"] = time.perf_counter() - t3
    out["wall_seconds"] = {k: round(v, 3) for k, v in wall.items()}
    out["run_cycles_per_second"] = round(cycles / wall["run"]) if wall["run"] > 0 else None
    tb_output(**out)
    if args["check"] and args["assert_match"]:
        assert out["match"], f"roadmap differs from the model: {out['errors']}"
    if args["assert_complete"]:
        assert not incomplete and count == target, f"{count} of {target} nodes"
