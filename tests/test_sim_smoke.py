"""hybrid_rrt.sim runs an Amaranth design through cocotb in Verilator and Icarus."""

import pytest
from amaranth import Module, Mux, Signal
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from hybrid_rrt import sim


class Smoke(wiring.Component):
    """`y` is a pure function of a register whose reset value is 1: y = 7 when state else 2."""
    a: In(1)
    y: Out(8)
    count: Out(8)

    def elaborate(self, platform):
        m = Module()
        state = Signal(init=1)
        with m.If(self.a):
            m.d.sync += state.eq(~state)
        with m.If(state):
            m.d.comb += self.y.eq(7)
        with m.Else():
            m.d.comb += self.y.eq(2)
        m.d.sync += self.count.eq(self.count + 1)
        return m


@pytest.fixture(scope="module")
def smoke_verilog():
    return sim.emit_verilog(Smoke(), "smoke")


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_smoke_runs(simulator, smoke_verilog):
    sim.require(simulator)
    b = sim.build(smoke_verilog, "smoke", sim=simulator)
    res = sim.run(b, "tb_smoke")
    assert res.ok
    assert res.output["defined_at_start"] is True
    assert res.output["count"] == 5


def test_fix_rewrites_every_kick(smoke_verilog):
    kicks = [l for l in smoke_verilog.splitlines() if "reg \\$auto$verilog_backend" in l]
    assert kicks and all(l.rstrip().endswith("= 0;") for l in kicks)
    fixed = sim.fix_time0(smoke_verilog)
    assert fixed.count("initial #0 \\$auto$verilog_backend") == len(kicks)
    assert not [l for l in fixed.splitlines() if "reg \\$auto$" in l and "= 0" in l]
    uses = smoke_verilog.count("dump_module$")
    assert fixed.count("dump_module$") == uses + len(kicks)


@pytest.mark.sim
def test_icarus_needs_the_fix():
    """Without the rewrite Icarus leaves the combinational output X (amaranth issue 1629)."""
    sim.require("icarus")
    raw = sim.emit_verilog(Smoke(), "smoke")
    b = sim.build(raw, "smoke", sim="icarus", tag="unfixed", time0_fix=False)
    res = sim.run(b, "tb_smoke", args={"expect_defined": False})
    assert res.output["defined_at_start"] is False
