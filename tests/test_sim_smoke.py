"""hybrid_rrt.sim runs an Amaranth design through cocotb in Verilator and Icarus; its testbench
arguments, timeouts, CI detection, test scale and the stream-rule checker."""

import json
import os

import pytest
from amaranth import Module, Signal, unsigned
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from hybrid_rrt import sim
from hybrid_rrt.gateware.stream_fifo import StreamFifo
from hybrid_rrt.sim.amsim import simulate
from hybrid_rrt.sim.streams import StreamRuleError, StreamRules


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


class StreamSmoke(wiring.Component):
    """Offers a counter on a stream; with ``obey`` it holds valid and payload until ready,
    without it it redraws them every cycle (what a producer must not do)."""

    obey: In(1)
    ready: In(1)
    valid: Out(1)
    payload: Out(8)

    def elaborate(self, platform):
        m = Module()
        count = Signal(8)
        m.d.sync += count.eq(count + 1)
        with m.If(~self.valid | self.ready | ~self.obey):
            m.d.sync += [self.valid.eq(count[0] | count[1]), self.payload.eq(count)]
        return m


@pytest.fixture(scope="module")
def smoke_verilog():
    return sim.emit_verilog(Smoke(), "smoke")


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_smoke_runs(simulator, smoke_verilog):
    sim.require(simulator)
    b = sim.build(smoke_verilog, "smoke", sim=simulator)
    res = sim.run(b, "tb_smoke", testcase="comb_defined_after_reset")
    assert res.ok and res.tests == 1
    assert res.output["defined_at_start"] is True
    assert res.output["count"] == 5


@pytest.mark.sim
def test_a_build_belongs_to_the_cocotb_install_that_made_it(smoke_verilog, monkeypatch, tmp_path):
    """A model links to cocotb's libraries where they were when it was built (a Verilator
    executable by rpath), and the build cache is shared by every environment: the same Verilog
    under another cocotb installation must get its own build, never the other one's."""
    import cocotb_tools.config

    sim.require("icarus")
    here = sim.build(smoke_verilog, "smoke", sim="icarus")
    assert sim.build(smoke_verilog, "smoke", sim="icarus").directory == here.directory
    monkeypatch.setattr(
        cocotb_tools.config, "libs_dir", tmp_path / "other-venv" / "cocotb" / "libs"
    )
    there = sim.build(smoke_verilog, "smoke", sim="icarus")
    assert there.directory != here.directory


@pytest.mark.sim
def test_each_optimisation_level_reaches_the_cxx_compiler(smoke_verilog):
    """``opt`` picks the C++ optimisation Verilator's makefile compiles the model with (its
    build log shows the compiler's command lines), each level is a build of its own, and each
    build runs."""
    sim.require("verilator")
    flags = {"fast-build": "-O0", "fast-run": "-Os", "fastest-run": "-O3"}
    assert set(flags) == set(sim.OPT_LEVELS)
    dirs = set()
    for opt, flag in flags.items():
        b = sim.build(smoke_verilog, "smoke", sim="verilator", opt=opt)
        log = (b.directory / "build.log").read_text()
        seen = {f for f in flags.values() if f" {f} " in log}
        assert seen == {flag}, (opt, seen)
        assert sim.run(b, "tb_smoke", testcase="comb_defined_after_reset").ok
        dirs.add(b.directory)
    assert len(dirs) == 3


def test_an_unknown_optimisation_level_is_refused(smoke_verilog):
    with pytest.raises(ValueError) as e:
        sim.build(smoke_verilog, "smoke", sim="verilator", opt="-O2")
    assert str(e.value) == (
        "Optimisation must be one of fast-build, fast-run, fastest-run, not '-O2'"
    )


def test_fix_rewrites_every_kick(smoke_verilog):
    kicks = [line for line in smoke_verilog.splitlines() if "reg \\$auto$verilog_backend" in line]
    assert kicks and all(line.rstrip().endswith("= 0;") for line in kicks)
    fixed = sim.fix_time0(smoke_verilog)
    assert fixed.count("initial #0 \\$auto$verilog_backend") == len(kicks)
    assert not [line for line in fixed.splitlines() if "reg \\$auto$" in line and "= 0" in line]
    uses = smoke_verilog.count("dump_module$")
    assert fixed.count("dump_module$") == uses + len(kicks)


@pytest.mark.sim
def test_icarus_needs_the_fix():
    """Without the rewrite Icarus leaves the combinational output X (amaranth issue 1629)."""
    sim.require("icarus")
    raw = sim.emit_verilog(Smoke(), "smoke")
    b = sim.build(raw, "smoke", sim="icarus", tag="unfixed", time0_fix=False)
    res = sim.run(
        b, "tb_smoke", testcase="comb_defined_after_reset", args={"expect_defined": False}
    )
    assert res.output["defined_at_start"] is False


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_cocotb_stream_monitor(simulator):
    """The cocotb stream-rule monitor stays quiet on a design that holds valid and payload, and
    catches one that redraws them."""
    sim.require(simulator)
    b = sim.build(sim.emit_verilog(StreamSmoke(), "stream_smoke"), "stream_smoke", sim=simulator)
    good = sim.run(b, "tb_smoke", testcase="stream_monitor", args={"obey": True, "seed": 5})
    assert good.output["caught"] is None
    assert good.output["transfers"] > 20 and good.output["stalls"] > 20
    bad = sim.run(b, "tb_smoke", testcase="stream_monitor", args={"obey": False, "seed": 5})
    assert "smoke: " in bad.output["caught"]
    assert "valid fell" in bad.output["caught"] or "payload changed" in bad.output["caught"]


@pytest.mark.sim
def test_testbench_arguments_are_checked(smoke_verilog):
    """A misspelt argument fails the cocotb run instead of falling back to a default."""
    sim.require("icarus")
    b = sim.build(smoke_verilog, "smoke", sim="icarus")
    with pytest.raises(sim.SimulationFailed, match="unknown expect_defind"):
        sim.run(b, "tb_smoke", testcase="comb_defined_after_reset", args={"expect_defind": False})


@pytest.mark.sim
def test_run_timeout(smoke_verilog):
    """``timeout_s`` ends a run that does not finish."""
    sim.require("icarus")
    b = sim.build(smoke_verilog, "smoke", sim="icarus")
    with pytest.raises(sim.SimulationFailed, match=r"timed out after 3 s"):
        sim.run(b, "tb_smoke", testcase="hang", timeout_s=3)
    with pytest.raises(ValueError, match="Timeout must be a positive number of seconds, not 0"):
        sim.run(b, "tb_smoke", testcase="hang", timeout_s=0)


def test_tb_args(tmp_path, monkeypatch):
    path = tmp_path / "args.json"
    monkeypatch.setenv("HYBRID_RRT_TB_ARGS", str(path))
    path.write_text(json.dumps({"a": 1, "c": 3}))
    assert sim.tb_args(required=("a",), optional={"b": 2, "c": 0}) == {"a": 1, "b": 2, "c": 3}
    with pytest.raises(sim.TestbenchArgumentError, match=r"unknown c \(accepted: a, b\)"):
        sim.tb_args(required=("a",), optional={"b": 2})
    with pytest.raises(sim.TestbenchArgumentError, match=r"missing d; unknown c"):
        sim.tb_args(required=("a", "d"), optional={"b": 2})
    monkeypatch.delenv("HYBRID_RRT_TB_ARGS")
    with pytest.raises(sim.TestbenchArgumentError, match="HYBRID_RRT_TB_ARGS is unset"):
        sim.tb_args()


@pytest.mark.parametrize(
    "value,expected",
    [
        ("true", True),
        ("TRUE", True),
        ("1", True),
        ("yes", True),
        ("", False),
        ("false", False),
        ("0", False),
    ],
)
def test_in_ci(monkeypatch, value, expected):
    monkeypatch.setenv("CI", value)
    assert sim.in_ci() is expected


def test_unavailable_fails_in_ci_and_skips_elsewhere(monkeypatch):
    monkeypatch.setenv("CI", "true")
    with pytest.raises(sim.ToolMissing, match="^thing is required in CI: gone$"):
        sim.unavailable("thing", "gone")
    monkeypatch.setenv("CI", "")
    with pytest.raises(pytest.skip.Exception, match="thing not available: gone"):
        sim.unavailable("thing", "gone")


def test_unavailable_skips_without_pytest():
    """Outside pytest the library raises unittest's SkipTest and never imports pytest."""
    import subprocess
    import sys

    code = (
        "import sys, unittest\n"
        "from hybrid_rrt import sim\n"
        "try:\n"
        "    sim.unavailable('thing', 'gone')\n"
        "except unittest.SkipTest as exc:\n"
        "    print(exc, 'pytest' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, "CI": ""},
        check=True,
    )
    assert out.stdout == "thing not available: gone False\n"


def test_scale(monkeypatch):
    monkeypatch.delenv("HYBRID_RRT_SCALE", raising=False)
    assert sim.scale() == 1
    monkeypatch.setenv("HYBRID_RRT_SCALE", "4")
    assert sim.scale() == 4
    for bad in ("0", "-2", "x", "1.5"):
        monkeypatch.setenv("HYBRID_RRT_SCALE", bad)
        with pytest.raises(ValueError, match="HYBRID_RRT_SCALE must be a positive integer"):
            sim.scale()


def test_stream_rules():
    r = StreamRules("s")
    for valid, ready, payload in [
        (0, 0, 1),
        (1, 0, 7),
        (1, 0, 7),
        (1, 1, 7),
        (1, 1, 8),
        (0, 0, 9),
        (1, 0, 9),
        (1, 1, 9),
    ]:
        r.step(valid, ready, payload)
    assert (r.transfers, r.stalls) == (3, 3)
    r.step(1, 0, 4)
    with pytest.raises(
        StreamRuleError,
        match=r"^s: valid fell in cycle 9 before the transfer "
        r"of the payload 0x4 offered since cycle 8$",
    ):
        r.step(0, 0, 4)
    r = StreamRules("s")
    r.step(1, 0, 4)
    with pytest.raises(StreamRuleError, match=r"^s: payload changed from 0x4 to 0x5 in cycle 1"):
        r.step(1, 0, 5)
    r = StreamRules("s")
    r.step(1, 0, 4)
    r.reset()  # a reset abandons the offer
    r.step(0, 0, 0)


def test_amaranth_monitor_catches_a_producer_that_drops_valid():
    dut = StreamFifo(unsigned(8), 2)

    async def tb(ctx):  # fill the FIFO, then break the rule
        ctx.set(dut.o.ready, 0)
        ctx.set(dut.i.valid, 1)
        for value in range(1, 10):
            ctx.set(dut.i.payload, value)
            await ctx.delay(1e-10)
            if not ctx.get(dut.i.ready):  # full: this one waits for ready ...
                await ctx.tick()
                break
            await ctx.tick()
        ctx.set(dut.i.valid, 0)  # ... and the producer drops it
        await ctx.tick()
        await ctx.tick()

    with pytest.raises(
        StreamRuleError,
        match=r"^i: valid fell in cycle \d+ before the "
        r"transfer of the payload 0x\d offered since",
    ):
        simulate(dut, tb, watch=[(dut.i, "i")])
