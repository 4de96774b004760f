"""A radix-4 serial multiplier: an unsigned product in ``ceil(a_width / 2)`` cycles, no DSP.

Used where a product is needed rarely and a DSP48E1 would be wasted (the sampler's region
mapping, the step length's gain prescale). Two bits of ``a`` per cycle, least significant
first: the accumulator adds 0, b, 2b or 3b (3b precomputed at start) and shifts right by two,
the two bits it drops shifting into the top of ``a`` (they are final: later additions land
higher). So the adder is only ``b_width + 2`` bits wide and ``{acc, a}`` ends as the product.
"""

from __future__ import annotations

from amaranth import Cat, Module, Mux, Signal
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .handshake import Handshake

__all__ = ["SerialMultiplier"]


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
