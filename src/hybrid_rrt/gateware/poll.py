"""POLL: the paper's sequential polling FSM that merges two child streams.

"Isochronal cyclic polling of child RRT modules germinated by rising edge of clock leads to
capture of data bus by one of the children, which then transfers its generated nodes via
write-acknowledge mechanism." Each cycle the POLL looks at one child, alternating A, B, A, ...
on every clock edge whether or not that child had a record; if the polled child is valid and the
output register is free (or being emptied), the record is acknowledged (``ready``) and latched.
So a child is served at most every other cycle, and a record may wait a cycle for its turn:
that scheduling is what the hierarchical architecture pays for its small size.

The turn passes only on edges where the output register is free: while the output is blocked
the polled child keeps its turn. (Passing it on every edge lets backpressure that is free on
every other cycle, as a full FIFO read by a parent POLL is, serve one child for ever and starve
the other; the formal contract, :mod:`hybrid_rrt.formal.poll`, found that.) So a child with a
record is acknowledged by the second cycle in which the output is free.
"""

from amaranth import Module, Mux, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

__all__ = ["Poll"]


class Poll(wiring.Component):
    """Merge children ``a`` and ``b`` into ``o`` by cyclic polling; each child's order is kept.

    Members
    -------
    a, b : In(stream.Signature(shape))
    o : Out(stream.Signature(shape))
        Registered output (one record per cycle at most).
    """

    def __init__(self, shape):
        self._shape = shape
        super().__init__(
            {
                "a": In(stream.Signature(shape)),
                "b": In(stream.Signature(shape)),
                "o": Out(stream.Signature(shape)),
            }
        )

    def elaborate(self, platform):
        m = Module()
        turn = Signal()  # 0: poll a, 1: poll b
        free = ~self.o.valid | self.o.ready  # the output register can take a record
        sel_valid = Mux(turn, self.b.valid, self.a.valid)
        take = free & sel_valid
        m.d.comb += [self.a.ready.eq(take & ~turn), self.b.ready.eq(take & turn)]
        with m.If(self.o.valid & self.o.ready):
            m.d.sync += self.o.valid.eq(0)
        with m.If(take):
            m.d.sync += [
                self.o.valid.eq(1),
                self.o.payload.eq(Mux(turn, self.b.payload, self.a.payload)),
            ]
        with m.If(free):  # a blocked output keeps the turn (no starvation)
            m.d.sync += turn.eq(~turn)
        return m
