"""cocotb testbench of a whole system: run to the target, read the roadmap, check it.

Arguments: ``scenario`` (a Scenario dict), ``arch``, ``m``, ``comb_cores``, ``target``,
``check`` (compare the roadmap with the golden model), ``unroll``. Output: ``cycles`` (the
system's counter from start to done), ``nodes``, ``nodes_per_core``, ``incomplete`` and, with
``check``, ``match`` and the first ``errors``.
"""

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge, with_timeout

from ..gateware.records import record_from_int
from ..model import check_roadmap
from ..scenario import Scenario
from . import read_roadmap, tb_args, tb_output


@cocotb.test()
async def system(dut):
    args = tb_args()
    plan = Scenario.from_dict(args["scenario"]).plan()
    kin = plan.kinematics
    target = args["target"]
    index_bits, core_bits = args["index_bits"], args["core_bits"]
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.rst.value = 1
    dut.start.value = 0
    dut.r_addr.value = 0
    dut.target.value = target
    for k, cfg in enumerate(plan.configs):
        getattr(dut, f"seeds__{k}").value = cfg.seed
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    await ClockCycles(dut.clk, args.get("settle", 20000))   # cores clear their box tables
    dut.start.value = 1
    await RisingEdge(dut.clk)
    dut.start.value = 0
    timeout_ns = 10 * args.get("max_cycles", 50_000_000)
    await with_timeout(RisingEdge(dut.done), timeout_ns, "ns")
    await ReadOnly()
    cycles = int(dut.cycles.value)
    count = int(dut.count.value)
    incomplete = bool(int(dut.incomplete.value))
    records = [record_from_int(w, kin, index_bits=index_bits, core_bits=core_bits)
               for w in await read_roadmap(dut, count)]
    per_core = [0] * plan.n
    for r in records:
        if 0 <= r.core < plan.n:
            per_core[r.core] += 1
    out = {"cycles": cycles, "nodes": count, "nodes_per_core": per_core,
           "incomplete": incomplete}
    if args.get("check", True):
        res = check_roadmap(records, plan)
        out["match"] = res.ok
        out["errors"] = res.errors[:5]
    tb_output(**out)
    if args.get("check", True) and args.get("assert_match", True):
        assert out["match"], f"roadmap differs from the model: {out['errors']}"
    if args.get("assert_complete", True):
        assert not incomplete and count == target, f"{count} of {target} nodes"
