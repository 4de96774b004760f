"""Multipliers with the serial multiplier's handshake and timing.

:class:`SerialMultiplier`: a radix-4 serial multiplier, an unsigned product in
``ceil(a_width / 2)`` cycles, no DSP. Used where a product is needed rarely and a DSP48E1 would
be wasted (the step length's gain prescale, once per run). Two bits of ``a`` per cycle, least
significant first: the accumulator adds 0, b, 2b or 3b (3b precomputed at start) and shifts
right by two, the two bits it drops shifting into the top of ``a`` (they are final: later
additions land higher). So the adder is only ``b_width + 2`` bits wide and ``{acc, a}`` ends as
the product.

:class:`PacedMultiplier`: the same component on one DSP48E1 (operands up to 25 x 18 bits): the
operands and the product are registered (in Yosys' per-block synthesis as fabric flip-flops,
not packed into the DSP48E1's A, B and P registers), and ``done`` rises after the serial
multiplier's :attr:`~SerialMultiplier.cycles` all the same, so a user sees the same cycles.
For a product needed often where LUTs are scarcer than DSPs (the sampler's region mapping:
about 90 LUT of the serial multiplier's logic per core, measured in
``bench/results/core/paced-mul/``).
"""

from __future__ import annotations

from amaranth import Cat, Module, Mux, Signal
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .handshake import Handshake

__all__ = ["SerialMultiplier", "PacedMultiplier"]


class SerialMultiplier(wiring.Component):
    """``p = a * b`` (unsigned), ``op.done`` rises ``ceil(a_width / 2) + 1`` cycles after
    ``op.start``.

    Parameters
    ----------
    a_width, b_width : int
        Operand widths (positive).

    Members
    -------
    op : In(Handshake.Signature())
        ``start`` latches ``a`` and ``b`` and begins (ignored while ``busy``); ``done`` is high
        from the cycle the product is ready until the next ``start`` (:mod:`.handshake`).
    a, b : In
        Operands (latched at ``start``).
    p : Out(a_width + b_width)
        The product, valid while ``done``.
    """

    def __init__(self, a_width: int, b_width: int) -> None:
        a_width = check_int(a_width, "A width", lo=1)
        b_width = check_int(b_width, "B width", lo=1)
        self._a_width = a_width
        self._b_width = b_width
        super().__init__(
            {
                "op": In(Handshake.Signature()),
                "a": In(a_width),
                "b": In(b_width),
                "p": Out(a_width + b_width),
            }
        )

    @property
    def a_width(self):
        return self._a_width

    @property
    def b_width(self):
        return self._b_width

    @property
    def cycles(self):
        """Cycles from ``op.start`` to ``op.done``."""
        return (self._a_width + 1) // 2 + 1

    def elaborate(self, platform):
        m = Module()
        steps = (self._a_width + 1) // 2
        a = Signal(2 * steps)  # multiplier bits, then the product's low bits
        b1 = Signal(self._b_width)
        b3 = Signal(self._b_width + 2)
        acc = Signal(self._b_width + 2)  # the product's high part
        count = Signal(range(steps + 1))
        digit = a[:2]
        addend = Mux(digit[1], Mux(digit[0], b3, b1 << 1), Mux(digit[0], b1, 0))
        total = Signal(self._b_width + 3)
        m.d.comb += [total.eq(acc + addend), self.p.eq(Cat(a, acc)[: len(self.p)])]
        with m.FSM():
            with m.State("IDLE"):
                with m.If(self.op.start):
                    m.d.sync += [
                        a.eq(self.a),
                        b1.eq(self.b),
                        b3.eq(self.b + (self.b << 1)),
                        acc.eq(0),
                        count.eq(0),
                        self.op.done.eq(0),
                    ]
                    m.next = "RUN"
            with m.State("RUN"):
                m.d.comb += self.op.busy.eq(1)
                m.d.sync += [acc.eq(total >> 2), a.eq(Cat(a[2:], total[:2])), count.eq(count + 1)]
                with m.If(count == steps - 1):
                    m.d.sync += self.op.done.eq(1)
                    m.next = "IDLE"
        return m


#: the widest operands :class:`PacedMultiplier` takes: a DSP48E1's 25 x 18 multiplier
DSP_A_BITS, DSP_B_BITS = 25, 18


class PacedMultiplier(SerialMultiplier):
    """:class:`SerialMultiplier`'s ports and timing (``done`` :attr:`cycles` after
    ``op.start``, ``p`` held from then until the next ``start``) with the product on one
    DSP48E1: ``a`` at most 25 bits and ``b`` at most 18, or the other way round."""

    def __init__(self, a_width: int, b_width: int) -> None:
        a_width = check_int(a_width, "A width", lo=1)
        b_width = check_int(b_width, "B width", lo=1)
        wide, narrow = max(a_width, b_width), min(a_width, b_width)
        if wide > DSP_A_BITS or narrow > DSP_B_BITS:
            raise ValueError(
                f"A {a_width} x {b_width}-bit product does not fit one DSP48E1 "
                f"({DSP_A_BITS} x {DSP_B_BITS} bits)"
            )
        super().__init__(a_width, b_width)

    def elaborate(self, platform):
        m = Module()
        a = Signal(self.a_width)  # operand and product registers
        b = Signal(self.b_width)
        p = Signal(len(self.p))
        count = Signal(range(self.cycles))
        m.d.comb += self.p.eq(p)
        with m.FSM():
            with m.State("IDLE"):
                with m.If(self.op.start):
                    m.d.sync += [
                        a.eq(self.a),
                        b.eq(self.b),
                        count.eq(self.cycles - 2),
                        self.op.done.eq(0),
                    ]
                    m.next = "RUN"
            with m.State("RUN"):
                m.d.comb += self.op.busy.eq(1)
                m.d.sync += [p.eq(a * b), count.eq(count - 1)]
                with m.If(count == 0):
                    m.d.sync += self.op.done.eq(1)
                    m.next = "IDLE"
        return m
