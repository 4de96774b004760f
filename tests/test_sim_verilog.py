"""The free-running wrapper (:func:`hybrid_rrt.sim.verilog.free_running`) as text: its ports,
its clock and capture, and the errors it raises. Simulated in tests/test_bench_core.py and
tests/test_fast_sim.py."""

import pytest

from hybrid_rrt.gateware.roadmap import MemoryRow
from hybrid_rrt.sim.verilog import CAPTURE_FILE, READOUT_FILE, free_running, ports

TOP = """module inner(clk, rst, \\config , s__valid, s__ready, s__payload, n);
  input clk;
  wire clk;
  input rst;
  wire rst;
  input [3:0] \\config ;
  wire [3:0] \\config ;
  output s__valid;
  wire s__valid;
  input s__ready;
  wire s__ready;
  output [7:0] s__payload;
  wire [7:0] s__payload;
  output [15:0] n;
  wire [15:0] n;
endmodule
"""


def test_ports_in_declaration_order_with_ranges():
    assert ports(TOP, "inner") == [
        ("input", "", "clk"),
        ("input", "", "rst"),
        ("input", "[3:0]", "\\config"),
        ("output", "", "s__valid"),
        ("input", "", "s__ready"),
        ("output", "[7:0]", "s__payload"),
        ("output", "[15:0]", "n"),
    ]


def test_wrapper_drives_clk_and_connects_every_port():
    text = free_running(TOP, "inner", name="outer", half_period_ns=7)
    assert text.startswith(TOP)
    wrapper = text[len(TOP) :]
    assert "module outer (" in wrapper and "always #7 clk = ~clk;" in wrapper
    assert "output reg clk" in wrapper and "input clk" not in wrapper
    assert "input [3:0] \\config ," in wrapper  # an escaped name keeps its ending space
    for name in ("clk", "rst", "s__valid", "s__ready", "s__payload", "n"):
        assert f".{name}({name})" in wrapper
    assert ".\\config (\\config )" in wrapper
    assert "$fwrite" not in wrapper and "tb_want" not in wrapper


def test_wrapper_captures_a_stream():
    wrapper = free_running(TOP, "inner", name="outer", capture="s")
    assert f'$fopen("{CAPTURE_FILE}", "w")' in wrapper
    assert "if (s__valid && s__ready) begin" in wrapper
    assert '$fwrite(tb_fd, "%0d %h\\n", tb_cycle + 32\'d1, s__payload);' in wrapper
    assert "input [31:0] tb_want" in wrapper and "output tb_enough" in wrapper


ROWS = (
    MemoryRow("a.bank0_row0", "a.fill0", 0, 4096),
    MemoryRow("a.bank0_row1", "a.fill0", 4096, 4),
)


def test_wrapper_reads_out_the_memory_rows():
    """The read-out reads each row's array through its hierarchical name, in order, up to its
    bank's fill and the words asked for, in one edge; simulated by
    tests/test_roadmap_readout.py and tests/test_fast_sim.py (the roadmaps of the fast path)."""
    wrapper = free_running(TOP, "inner", name="outer", readout_rows=ROWS)
    assert "input [31:0] tb_read_n" in wrapper and "input tb_read_go" in wrapper
    assert "output reg tb_read_done" in wrapper
    assert f'$fopen("{READOUT_FILE}", "w")' in wrapper
    first = wrapper.index("tb_i < 4096 && tb_left > 0 && 0 + tb_i < dut.a.fill0;")
    second = wrapper.index("tb_i < 4 && tb_left > 0 && 4096 + tb_i < dut.a.fill0;")
    assert first < second
    assert '$fwrite(tb_rfd, "%h\\n", dut.a.bank0_row0[tb_i]);' in wrapper
    assert '$fwrite(tb_rfd, "%h\\n", dut.a.bank0_row1[tb_i]);' in wrapper
    assert ".\\config (\\config )" in wrapper  # every port passes through
    assert "tb_enough" not in wrapper and "tb_want" not in wrapper


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"readout_rows": ()}, "Read-out rows must be hierarchical names, not ()"),
        (
            {"readout_rows": (MemoryRow("a.b[0]", "a.fill0", 0, 4),)},
            "Read-out rows must be hierarchical names, not [MemoryRow(memory='a.b[0]', ",
        ),
        (
            {"readout_rows": (MemoryRow("bank0", "fill 0", 0, 4),)},
            "Read-out rows must be hierarchical names, not [MemoryRow(memory='bank0', ",
        ),
        ({"top": "nothere"}, "No module 'nothere' in the Verilog"),
        ({"capture": "q"}, "Module 'inner' has no stream 'q' (missing ['q__valid', "),
        ({"half_period_ns": 0}, "Half period must be at least 1 ns, not 0"),
    ],
)
def test_wrapper_errors(kwargs, message):
    kw = {"top": "inner", **kwargs}
    with pytest.raises(ValueError) as info:
        free_running(TOP, kw.pop("top"), name="outer", **kw)
    assert str(info.value).startswith(message)


def test_wrapper_refuses_a_design_without_clk_or_with_its_ports():
    no_clk = TOP.replace("clk, ", "").replace("  input clk;\n  wire clk;\n", "")
    with pytest.raises(ValueError, match="^Module 'inner' has no clk port$"):
        free_running(no_clk, "inner", name="outer")
    taken = TOP.replace("n);", "tb_cycle);").replace(" n;", " tb_cycle;")
    with pytest.raises(ValueError, match="^Module 'inner' already has a port 'tb_cycle'$"):
        free_running(taken, "inner", name="outer")


class _Counter:
    """A component factory that counts how often it is called (a fresh Amaranth component,
    with a sub-component held in a list, each time)."""

    def __init__(self, width):
        self.width, self.calls = width, 0

    def __call__(self):
        from amaranth import Module, Signal
        from amaranth.lib import wiring
        from amaranth.lib.wiring import Out

        self.calls += 1
        width = self.width

        class Inner(wiring.Component):
            y: Out(width)

            def elaborate(self, platform):
                m = Module()
                count = Signal(width)
                m.d.sync += count.eq(count + 1)
                m.d.comb += self.y.eq(count)
                return m

        class Outer(wiring.Component):
            y: Out(width)

            def __init__(self):
                super().__init__()
                self.parts = [Inner()]

            def elaborate(self, platform):
                m = Module()
                m.submodules.inner = self.parts[0]
                m.d.comb += self.y.eq(self.parts[0].y)
                return m

        return Outer()


def test_cached_verilog_converts_a_design_once_per_key(tmp_path, monkeypatch):
    import gc
    import warnings

    from hybrid_rrt.sim import verilog as sv

    monkeypatch.setenv("HYBRID_RRT_BUILD_DIR", str(tmp_path))
    conversions = []
    real = sv.emit_verilog
    monkeypatch.setattr(
        sv, "emit_verilog", lambda top, name: conversions.append(name) or real(top, name)
    )
    make = _Counter(4)
    text, comp = sv.cached_verilog(make, "counter", ("counter", 4))
    assert "module counter" in text and "[3:0]" in text and conversions == ["counter"]
    gc.collect()  # what earlier tests in this process left, before the warnings are recorded
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")  # also inside __del__, where Amaranth warns
        again, comp2 = sv.cached_verilog(make, "counter", ("counter", 4))
        del comp2
        gc.collect()
    # only this file's components (Amaranth names where each was created)
    unused = [w for w in seen if "never used" in str(w.message) and w.filename == __file__]
    assert unused == [], "a cache hit must not leave 'created but never used' warnings"
    assert again == text and conversions == ["counter"] and make.calls == 2
    assert list((tmp_path / "verilog").glob("counter-*.v")) != []
    # another key, or another module name, is another design
    wide, _ = sv.cached_verilog(_Counter(6), "counter", ("counter", 6))
    assert "[5:0]" in wide and conversions == ["counter", "counter"]
    sv.cached_verilog(make, "other", ("counter", 4))
    assert conversions == ["counter", "counter", "other"]
    # an edit to the package's sources (its digest) converts again
    monkeypatch.setattr(sv, "_generator_digest", lambda: b"edited sources")
    sv.cached_verilog(make, "counter", ("counter", 4))
    assert conversions == ["counter", "counter", "other", "counter"]


def test_a_systems_verilog_does_not_depend_on_its_seeds():
    """The conversion cache keys a system by its plan without the LFSR seeds (inputs of the
    design): the Verilog of two plans that differ only in their seeds must be the same."""
    from hybrid_rrt.gateware.system import RrtSystem
    from hybrid_rrt.scenario import Scenario
    from hybrid_rrt.sim.hdl import design_key
    from hybrid_rrt.verilog import emit_verilog

    plans = [Scenario(map="map1", n=2, nodes=64, seed=s, starts_seed=1).plan() for s in (1, 2)]
    assert plans[0].configs[0].seed != plans[1].configs[0].seed
    assert design_key(plans[0]) == design_key(plans[1])
    assert design_key(plans[0]) != design_key(
        Scenario(map="map1", n=2, nodes=64, seed=1, starts_seed=2).plan()
    )
    texts = [emit_verilog(RrtSystem(p, arch="hybrid", m=1), "rrt_hybrid") for p in plans]
    assert texts[0] == texts[1]


def test_the_clock_is_a_whole_even_number_of_nanoseconds_and_megahertz():
    """gateware.CLOCK_HZ is divided into the simulators' period, the free-running wrapper's
    half period and the PS's FCLK in MHz: each must be exact, not rounded."""
    from hybrid_rrt.gateware import CLOCK_HZ, CLOCK_PERIOD_NS

    assert CLOCK_PERIOD_NS * CLOCK_HZ == 1_000_000_000
    assert CLOCK_PERIOD_NS % 2 == 0
    assert CLOCK_HZ % 1_000_000 == 0
