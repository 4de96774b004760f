"""cocotb testbench of :class:`hybrid_rrt.sim.soak.SoakHarness`: start, wait, read the scoreboard.

The harness generates the stimulus and checks every record itself; this testbench resets it,
sets ``seed``, ``quota`` (records per core), ``stall`` (backpressure, in 1/256 per cycle),
``saturate`` (producers offer every cycle) and
``mutant``, then waits in chunks of ``chunk`` cycles (one ``Timer`` each, so Python does not run
per cycle) until every producer has sent its quota, and then until the scoreboard has seen as
many records as were sent or ``drain`` cycles pass without a new one.

Arguments (all required): ``n``, ``quota``, ``seed``, ``stall``, ``saturate``, ``mutant``,
``chunk``, ``drain``. Output: ``cycles``, ``last_store``, ``fills``, ``stall_cycles``,
``busy_cycles``, ``busy_stores``, ``misrouted``, ``rule_errors`` and per core lists ``sent``,
``issued``, ``received``, ``in_order``, ``ahead``, ``behind``.
"""

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge, Timer

from ..gateware import CLOCK_PERIOD_NS
from . import tb_args, tb_output

PERIOD_NS = CLOCK_PERIOD_NS  # the design's clock (gateware.CLOCK_HZ)
PER_CORE = ("sent", "issued", "received", "in_order", "ahead", "behind")


def _read(dut, n):
    out = {what: [int(getattr(dut, f"{what}_{k}").value) for k in range(n)] for what in PER_CORE}
    for what in (
        "cycles",
        "last_store",
        "fills",
        "stall_cycles",
        "busy_cycles",
        "busy_stores",
        "misrouted",
        "rule_errors",
    ):
        out[what] = int(getattr(dut, what).value)
    return out


@cocotb.test()
async def soak(dut):
    a = tb_args(required=("n", "quota", "seed", "stall", "saturate", "mutant", "chunk", "drain"))
    n = a["n"]
    dut._log.info(f"soak seed: {a['seed']}")
    cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
    dut.rst.value = 1
    dut.start.value = 0
    dut.seed.value = a["seed"]
    dut.quota.value = a["quota"]
    dut.stall.value = a["stall"]
    dut.saturate.value = a["saturate"]
    dut.mutant.value = a["mutant"]
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    await RisingEdge(dut.clk)
    dut.start.value = 1
    await RisingEdge(dut.clk)
    # a watchdog, not a bound: 64 cycles per record and core (the slowest producer mode
    # offers a record in 1 of 16 idle cycles, and modes change every 256 cycles) plus 100,000
    # of slack, so a hang ends the test instead of the run
    limit = 64 * a["quota"] + 100_000
    while True:
        await Timer(a["chunk"] * PERIOD_NS, unit="ns")
        await ReadOnly()
        if int(dut.finished.value):
            break
        assert int(dut.cycles.value) < limit, f"producers not finished after {limit} cycles"
    await RisingEdge(dut.clk)
    quiet, last = 0, -1
    while quiet < a["drain"]:
        await ClockCycles(dut.clk, 64)
        await ReadOnly()
        got = sum(int(getattr(dut, f"received_{k}").value) for k in range(n))
        sent = sum(int(getattr(dut, f"sent_{k}").value) for k in range(n))
        if got >= sent:
            break
        quiet = 0 if got != last else quiet + 64
        last = got
        await RisingEdge(dut.clk)
    await ClockCycles(dut.clk, 8)
    await ReadOnly()
    tb_output(**_read(dut, n))
