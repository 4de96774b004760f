"""POLL: the paper's sequential polling FSM that merges child streams.

"Isochronal cyclic polling of child RRT modules germinated by rising edge of clock leads to
capture of data bus by one of the children, which then transfers its generated nodes via
write-acknowledge mechanism." Each cycle the POLL looks at one child, in turn 0, 1, ...,
``ways`` - 1, 0, ... on every clock edge whether or not that child had a record; if the polled
child is valid and the output can take a record, the record is acknowledged (``ready``) and
passed on. So a child is served at most every ``ways``-th cycle, and a record may wait
``ways`` - 1 cycles for its turn: that scheduling is what the hierarchical architecture pays for
its small size. The paper's POLL has two children (``ways`` = 2, members ``a`` and ``b``).

The turn passes only on edges where the output can take a record: while the output is blocked
the polled child keeps its turn. (Passing it on every edge lets backpressure that is free on
every other cycle, as a full FIFO read by a parent POLL is, serve one child for ever and starve
the other; the formal contract, :mod:`hybrid_rrt.formal.poll`, found that.) So a child with a
record is acknowledged by the ``ways``-th cycle in which the output is free.

Two forms:

* ``registered=True`` (the paper's P blocks): the record is latched into an output register
  (the "capture of data bus"); the output is free when the register is empty or being emptied.
* ``registered=False`` (the polling side of the paper's F blocks, "F00 polls P0, P1"): the
  polled child's record is offered combinationally (``o.valid`` is the polled child's
  ``valid``, ``o.payload`` its payload) to a FIFO's write port, which is the storage; the
  output is free when ``o.ready``. No register sits between the POLL and its FIFO.

The payload multiplexer is ``ways``:1 on a binary turn counter: at ``ways`` = 4 one LUT6 per
record bit (four data and two select inputs), the same as a 2:1 multiplexer, so a 4-way POLL
merges four streams for the LUTs of one 2-way POLL.
"""

from __future__ import annotations

from amaranth.hdl import ShapeLike

from amaranth import Array, Module, Mux, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int

__all__ = ["Poll"]


class Poll(wiring.Component):
    """Merge ``ways`` children into ``o`` by cyclic polling; each child's order is kept.

    Parameters
    ----------
    shape : ShapeLike
        Record shape.
    ways : int
        Children (2 to 16; default 2, the paper's POLL).
    registered : bool
        Latch the record into an output register (default) or offer it combinationally.

    Members
    -------
    i : In(stream.Signature(shape)).array(ways)
        The children (``a`` and ``b`` are ``i[0]`` and ``i[1]``).
    o : Out(stream.Signature(shape))
        One record per cycle at most: registered, or the polled child's (``registered=False``).
    """

    def __init__(self, shape: ShapeLike, ways: int = 2, *, registered: bool = True) -> None:
        ways = check_int(ways, "POLL ways", lo=2, hi=16)
        if not isinstance(registered, bool):
            raise TypeError(f"Registered must be a bool, not {registered!r}")
        self._shape = shape
        self._ways = ways
        self._registered = registered
        super().__init__(
            {
                "i": In(stream.Signature(shape)).array(ways),
                "o": Out(stream.Signature(shape)),
            }
        )

    @property
    def ways(self):
        return self._ways

    @property
    def registered(self):
        return self._registered

    @property
    def a(self):
        return self.i[0]

    @property
    def b(self):
        return self.i[1]

    def elaborate(self, platform):
        m = Module()
        ways = self._ways
        turn = Signal(range(ways))  # the polled child
        if self._registered:
            free = ~self.o.valid | self.o.ready  # the output register can take a record
        else:
            free = self.o.ready
        valids = Array(c.valid for c in self.i)
        payloads = Array(c.payload for c in self.i)
        for k, c in enumerate(self.i):
            m.d.comb += c.ready.eq(free & (turn == k))
        if self._registered:
            with m.If(self.o.valid & self.o.ready):
                m.d.sync += self.o.valid.eq(0)
            with m.If(free & valids[turn]):
                m.d.sync += [self.o.valid.eq(1), self.o.payload.eq(payloads[turn])]
        else:
            m.d.comb += [self.o.valid.eq(valids[turn]), self.o.payload.eq(payloads[turn])]
        with m.If(free):  # a blocked output keeps the turn (no starvation)
            if ways & (ways - 1) == 0:
                m.d.sync += turn.eq(turn + 1)
            else:
                m.d.sync += turn.eq(Mux(turn == ways - 1, 0, turn + 1))
        return m
