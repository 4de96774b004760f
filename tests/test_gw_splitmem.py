"""SplitMemory: one logical memory over block RAM and LUT RAM (amaranth.sim, Yosys)."""

import pytest
from amaranth import signed, unsigned
from amaranth.back import rtlil
from amaranth.lib import data

from hybrid_rrt.gateware.splitmem import SplitMemory
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate
from hybrid_rrt.synth import synthesize

#: The 2-D differential node word of an N = 64 core on Map 1.
NODE = data.StructLayout({"x": unsigned(15), "y": unsigned(15), "theta": signed(16)})


@pytest.mark.parametrize("distributed", [(), ("theta",), ("x", "theta")])
def test_reads_what_was_written(distributed):
    """Random writes and reads (reads of the address being written see the old word), the
    word the cycle after ``en``, held while ``en`` is low; every field from its half."""
    depth = 37
    dut = SplitMemory(NODE, depth, distributed=distributed)
    rng = stimulus_rng(len(distributed), "split memory")
    ref = {}

    def word():
        return {
            "x": rng.getrandbits(15),
            "y": rng.getrandbits(15),
            "theta": rng.randrange(-1 << 15, 1 << 15),
        }

    async def tb(ctx):
        for a in (0, depth - 1, 5):  # named edges first
            ctx.set(dut.write.addr, a)
            ctx.set(dut.write.data, ref.setdefault(a, word()))
            ctx.set(dut.write.en, 1)
            await ctx.tick()
        ctx.set(dut.write.en, 0)
        expect = None
        for _ in range(400):
            wr = rng.random() < 0.5
            ra = rng.choice(sorted(ref)) if ref and rng.random() < 0.9 else None
            ctx.set(dut.read.en, ra is not None)
            if ra is not None:
                ctx.set(dut.read.addr, ra)
            wa, wv = rng.randrange(depth), word()
            ctx.set(dut.write.en, wr)
            ctx.set(dut.write.addr, wa)
            ctx.set(dut.write.data, wv)
            read_now = dict(ref[ra]) if ra is not None else None
            await ctx.tick()
            if wr:
                ref[wa] = wv
            expect = read_now if read_now is not None else expect
            if expect is not None:
                got = ctx.get(dut.read.data)
                assert {f: int(getattr(got, f)) for f in expect} == expect

    simulate(dut, tb)


def test_lut_half_carries_the_distributed_attribute():
    text = rtlil.convert(SplitMemory(NODE, 256, distributed=("theta",)))
    assert text.count('attribute \\ram_style "distributed"') == 1
    assert "attribute \\ram_style" not in rtlil.convert(SplitMemory(NODE, 256))


def test_yosys_maps_the_positions_to_one_ramb18():
    """The point of the split: 46 bits x 256 need a RAMB36, the 30 position bits one RAMB18 and
    the angle LUT RAM."""
    split = synthesize(SplitMemory(NODE, 256, distributed=("theta",)), "split_node_mem")
    assert (split.bram18, split.bram36) == (1, 0) and split.lutram > 0
    whole = synthesize(SplitMemory(NODE, 256), "whole_node_mem")
    assert (whole.bram18, whole.bram36, whole.lutram) == (0, 1, 0)


def test_errors():
    with pytest.raises(TypeError, match=r"^Layout must be a StructLayout, not 46$"):
        SplitMemory(46, 256)
    with pytest.raises(TypeError, match=r"^Depth must be an integer, not 2\.5$"):
        SplitMemory(NODE, 2.5)
    with pytest.raises(ValueError, match=r"^Depth must be a positive integer, not 0$"):
        SplitMemory(NODE, 0)
    with pytest.raises(
        ValueError,
        match=r"^Distributed field 'z' is not a field of the layout "
        r"\(x, y, theta\)$",
    ):
        SplitMemory(NODE, 8, distributed=("z",))
    with pytest.raises(ValueError, match=r"^At least one field must stay out of LUT RAM$"):
        SplitMemory(NODE, 8, distributed=("x", "y", "theta"))
