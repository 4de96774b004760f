"""cocotb testbench of a whole system: run to the target, read the roadmap, check it.

Arguments (:func:`~hybrid_rrt.sim.tb_args`; an unknown key is an error): required
``scenario`` (a Scenario dict), ``target``, ``record_widths`` (the system's); optional ``settle``
(cycles after reset before start, default :func:`~hybrid_rrt.gateware.system.settle_cycles` of
the plan), ``max_cycles`` (simulated-time limit of the run, default 50,000,000), ``check``
(compare the roadmap with the golden model, default true), ``assert_match`` /
``assert_complete`` (fail the cocotb test on a mismatch / an incomplete roadmap, default true),
``runs`` (how many runs one after the other, each started by a ``start`` pulse once the last is
done, without a reset between them: default 1), and ``arch``, ``m``, ``comb_cores``,
``unroll`` (the design's parameters, logged only: the Verilog fixes them). Output: ``cycles``
(the system's counter from start to done), ``nodes``, ``nodes_per_core``, ``incomplete`` and,
with ``check``, ``match`` and the first ``errors``, of the first run; with ``runs`` above 1
also ``later``, the same keys for each later run.
"""

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge, with_timeout

from ..gateware import CLOCK_PERIOD_NS
from ..gateware.records import record_from_int
from ..gateware.system import settle_cycles
from ..scenario import Scenario
from . import read_roadmap, tb_args, tb_output
from .model_cache import check_roadmap_cached

OPTIONAL = {
    "settle": None,
    "max_cycles": 50_000_000,
    "check": True,
    "assert_match": True,
    "assert_complete": True,
    "arch": None,
    "m": None,
    "comb_cores": None,
    "unroll": None,
    "runs": 1,
}


@cocotb.test()
async def system(dut):
    args = tb_args(required=("scenario", "target", "record_widths"), optional=OPTIONAL)
    dut._log.info(
        f"design: arch {args['arch']}, M {args['m']}, comb_cores "
        f"{args['comb_cores']}, unroll {args['unroll']}"
    )
    plan = Scenario.from_dict(args["scenario"]).plan()
    target = args["target"]
    cocotb.start_soon(Clock(dut.clk, CLOCK_PERIOD_NS, unit="ns").start())
    dut.rst.value = 1
    dut.start.value = 0
    dut.r_addr.value = 0
    dut.target.value = target
    for k, cfg in enumerate(plan.configs):
        getattr(dut, f"seeds__{k}").value = cfg.seed
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    settle = args["settle"] if args["settle"] is not None else settle_cycles(plan)
    await ClockCycles(dut.clk, settle)  # cores clear their box tables
    outs = []
    for _run in range(args["runs"]):
        outs.append(await _one_run(dut, args, plan))
        await RisingEdge(dut.clk)  # out of ReadOnly: the next run's start pulse
    out = {**outs[0], "later": outs[1:]} if len(outs) > 1 else outs[0]
    tb_output(**out)
    for k, run in enumerate(outs):
        if args["check"] and args["assert_match"]:
            assert run["match"], f"run {k + 1}: roadmap differs from the model: {run['errors']}"
        if args["assert_complete"]:
            assert not run["incomplete"] and run["nodes"] == target, (
                f"run {k + 1}: {run['nodes']} of {target} nodes"
            )


async def _one_run(dut, args, plan):
    """Start a run (``start`` for one cycle), wait for ``done``, read and check the roadmap."""
    dut.start.value = 1
    await RisingEdge(dut.clk)
    dut.start.value = 0
    timeout_ns = CLOCK_PERIOD_NS * args["max_cycles"]
    await with_timeout(RisingEdge(dut.done), timeout_ns, "ns")
    await ReadOnly()
    cycles = int(dut.cycles.value)
    count = int(dut.count.value)
    incomplete = bool(int(dut.incomplete.value))
    kin = plan.kinematics
    widths = args["record_widths"]
    records = [record_from_int(w, kin, **widths) for w in await read_roadmap(dut, count)]
    per_core = [0] * plan.n
    for r in records:
        if 0 <= r.core < plan.n:
            per_core[r.core] += 1
    out = {"cycles": cycles, "nodes": count, "nodes_per_core": per_core, "incomplete": incomplete}
    if args["check"]:
        res = check_roadmap_cached(records, plan)
        out["match"] = res.ok
        out["errors"] = res.errors[:5]
    return out
