"""cocotb test of the smoke design (tests/test_sim_smoke.py)."""

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ReadOnly, RisingEdge, Timer

from hybrid_rrt.sim import tb_args, tb_output


@cocotb.test()
async def comb_defined_after_reset(dut):
    """`y` (combinational) is defined right after reset with no input change; `count` counts."""
    expect_defined = tb_args(optional={"expect_defined": True})["expect_defined"]
    await Timer(1, unit="ns")
    await ReadOnly()
    defined_at_start = dut.y.value.is_resolvable
    tb_output(defined_at_start=defined_at_start, y_at_start=str(dut.y.value))
    if expect_defined:
        assert defined_at_start, f"y is {dut.y.value} at 1 ns"
        assert int(dut.y.value) == 7, f"y is {int(dut.y.value)}, not 7 (state resets to 1)"
    else:
        assert not defined_at_start, f"y is already defined ({dut.y.value}) without the fix"
        return
    await Timer(1, unit="ns")
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.rst.value = 1
    await RisingEdge(dut.clk)
    await RisingEdge(dut.clk)
    dut.rst.value = 0
    for i in range(5):
        await RisingEdge(dut.clk)
        await ReadOnly()
        assert int(dut.count.value) == i + 1, f"count {int(dut.count.value)} at cycle {i}"
    tb_output(count=int(dut.count.value))


@cocotb.test()
async def stream_monitor(dut):
    """The stream-rule monitor on the StreamSmoke design (test_sim_smoke.py): with ``obey`` the
    design holds valid and payload until ready and the monitor must stay quiet; without it the
    monitor must catch the violation. Output: ``caught`` (the error or None), ``transfers``."""
    import random

    from hybrid_rrt.sim.streams import StreamRuleError, StreamRules, cocotb_monitor

    args = tb_args(required=("obey", "seed"))
    rng = random.Random(args["seed"])
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    dut.rst.value = 1
    dut.obey.value = int(args["obey"])
    dut.ready.value = 0
    rules = StreamRules("smoke")
    caught = []

    async def guarded():
        try:
            await cocotb_monitor(
                dut.clk, dut.valid, dut.ready, dut.payload, "smoke", rst=dut.rst, rules=rules
            )
        except StreamRuleError as exc:
            caught.append(str(exc))

    cocotb.start_soon(guarded())
    for _ in range(3):
        await RisingEdge(dut.clk)
    dut.rst.value = 0
    for _ in range(200):
        await RisingEdge(dut.clk)
        dut.ready.value = int(rng.random() < 0.3)
    await RisingEdge(dut.clk)
    tb_output(caught=caught[0] if caught else None, transfers=rules.transfers, stalls=rules.stalls)


@cocotb.test()
async def hang(dut):
    """Never ends (wall-clock timeout test in test_sim_smoke.py)."""
    tb_args()
    cocotb.start_soon(Clock(dut.clk, 10, unit="ns").start())
    while True:
        await RisingEdge(dut.clk)
