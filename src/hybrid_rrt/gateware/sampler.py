"""The LFSR sampler (gateware of :mod:`hybrid_rrt.model.sampler`).

The 32-bit Galois LFSR advances 16 steps per clock (the 16 steps unrolled into XOR logic), so
each 16-bit draw takes one cycle. The region mapping ``lo + ((r * span) >> 16)`` uses a
:class:`~.serial_mul.PacedMultiplier` (one DSP48E1 paced as the radix-4 serial multiplier it
replaced, to save its LUTs without moving a cycle): a sample takes ``1 + dims * 11`` cycles
and is computed ahead, while the core works on the previous one. The output is a stream with one
sample held until it is taken.
"""

from __future__ import annotations

from amaranth.hdl import Value

from amaranth import Cat, Module, Mux, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..model.lfsr import TAPS, WIDTH
from ..model.sampler import DRAW_BITS
from .records import position_layout
from .serial_mul import PacedMultiplier

__all__ = ["Sampler", "lfsr_draw"]

SPAN_BITS = 18


def lfsr_draw(m: Module, state: Value, bits: int = DRAW_BITS) -> tuple[Value, Value]:
    """``(new_state, value)``: ``bits`` Galois steps of ``state`` unrolled into logic.

    Each step is its own signal so the logic is a chain, not a tree that duplicates the shared
    ``state`` references (Yosys would merge them, Amaranth's simulator would not).
    """
    outs = []
    for k in range(bits):
        bit = state[0]
        nxt = Signal(WIDTH, name=f"lfsr_step{k}")
        m.d.comb += nxt.eq((state >> 1) ^ Mux(bit, TAPS, 0))
        outs.append(bit)
        state = nxt
    return state, Cat(*outs)


class Sampler(wiring.Component):
    """Samples of one core's region, bit-exact with :class:`hybrid_rrt.model.Sampler`.

    Parameters
    ----------
    dims : int
        2 or 3 spatial axes.
    coord_bits : int
        Region, goal and samples lie in ``[0, 2**coord_bits)`` (inside the map); the datapath
        is that wide.

    Members
    -------
    load : In(1)
        Take ``seed`` and start a new sample sequence (drops any pending sample).
    seed : In(32)
        Non-zero LFSR seed (the core checks it).
    lo, hi : In(position_layout(dims))
        The region ``[lo, hi)`` (raw Q24.8), held stable while sampling.
    goal : In(position_layout(dims)), goal_bias : In(16)
        With probability ``goal_bias / 65536`` a sample is ``goal``.
    sample : Out(stream.Signature(position_layout(dims)))
        One sample per transfer.
    """

    def __init__(self, dims: int, *, coord_bits: int = SPAN_BITS - 1) -> None:
        dims = check_int(dims, "Dims")
        if dims not in (2, 3):
            raise ValueError(f"Dims must be 2 or 3, not {dims!r}")
        coord_bits = check_int(coord_bits, "Coordinate bits", lo=8, hi=SPAN_BITS - 1)
        self._dims = dims
        self._cb = coord_bits
        pos = position_layout(dims)
        super().__init__(
            {
                "load": In(1),
                "seed": In(WIDTH),
                "lo": In(pos),
                "hi": In(pos),
                "goal": In(pos),
                "goal_bias": In(DRAW_BITS),
                "sample": Out(stream.Signature(pos)),
            }
        )

    @property
    def dims(self):
        return self._dims

    def elaborate(self, platform):
        m = Module()
        dims = self._dims
        m.submodules.mul = mul = PacedMultiplier(DRAW_BITS, SPAN_BITS)
        state = Signal(WIDTH)
        new_state, value = lfsr_draw(m, state)
        u = Signal(DRAW_BITS)
        axis = Signal(range(dims))
        cb = self._cb
        coords = [Signal(cb, name=f"coord{a}") for a in range(dims)]
        lo = Signal(cb)
        hi = Signal(cb + 1)
        with m.Switch(axis):
            for a in range(dims):
                with m.Case(a):
                    m.d.comb += [lo.eq(self.lo[a][:cb]), hi.eq(self.hi[a][: cb + 1])]
        span = Signal(SPAN_BITS)
        m.d.comb += [span.eq(hi - lo), mul.a.eq(value), mul.b.eq(span)]
        use_goal = Signal()
        m.d.comb += use_goal.eq(u < self.goal_bias)
        for a in range(dims):
            m.d.comb += self.sample.payload[a].eq(Mux(use_goal, self.goal[a][:cb], coords[a]))

        def restart():
            m.d.sync += state.eq(self.seed)
            m.next = "BIAS"

        with m.FSM():
            with m.State("IDLE"):
                with m.If(self.load):
                    restart()
            with m.State("BIAS"):
                with m.If(self.load):
                    restart()
                with m.Else():
                    m.d.sync += [u.eq(value), state.eq(new_state), axis.eq(0)]
                    m.next = "AXIS"
            with m.State("AXIS"):
                with m.If(self.load):
                    restart()
                with m.Else():
                    m.d.comb += mul.op.start.eq(1)
                    m.d.sync += state.eq(new_state)
                    m.next = "MUL"
            with m.State("MUL"):
                with m.If(self.load):
                    restart()
                with m.Elif(mul.op.done):
                    with m.Switch(axis):
                        for a in range(dims):
                            with m.Case(a):
                                m.d.sync += coords[a].eq(lo + (mul.p >> DRAW_BITS))
                    with m.If(axis == dims - 1):
                        m.next = "OUT"
                    with m.Else():
                        m.d.sync += axis.eq(axis + 1)
                        m.next = "AXIS"
            with m.State("OUT"):
                with m.If(self.load):
                    restart()
                with m.Else():
                    m.d.comb += self.sample.valid.eq(1)
                    with m.If(self.sample.ready):
                        m.next = "BIAS"
        return m
