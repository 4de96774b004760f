"""The contract of :class:`~hybrid_rrt.gateware.poll.Poll`, for k-induction.

The children ``i[k]`` (tag ``k``; ``a`` and ``b`` of a 2-way POLL) are
:func:`~.streams.producer` s that obey the stream rules and offer records at will; the output's
``ready`` is free. Asserted in every cycle:

1. *exactly once, in order*: every output record carries the next sequence number of its child
   (:class:`~.streams.Scoreboard`), and each child's records in flight (offered and taken, not
   yet delivered) are exactly the output register's: ``sent - got`` is 1 for the child whose
   record the register holds, else 0 (an unregistered POLL: always 0, a record taken is
   delivered in its cycle). Together: nothing lost, duplicated or reordered.
2. *data kept*: the watched record (any child, any sequence number) comes out with its data.
3. *cyclic polling, no starvation*: the turn passes to the next child (0, 1, ..., ways - 1, 0)
   on every cycle in which the output is free (registered: ``~o.valid | o.ready``; else
   ``o.ready``); the polled child is acknowledged then if it has a record, the others never; so
   a child with a record is acknowledged by its ``ways``-th free cycle, however busy the others
   are and whatever the backpressure.
4. *stream rule* on ``o``: a record offered and not taken is held, unchanged.

Covers: each child's record delivered, two records delivered on consecutive cycles from
different children, a child waiting the longest (``ways`` - 1 free cycles) for its turn, and an
output stall.
"""

from amaranth import Elaboratable, Module, Mux, Signal
from amaranth.asserts import AnySeq
from amaranth.hdl import Assert, Cover

from ..gateware.poll import Poll
from .probe import elaborate
from .streams import Scoreboard, Watch, producer, stream_rule, tagged_layout

__all__ = ["PollSpec", "poll_layout"]


def poll_layout(seq_bits=3, data_bits=2, ways=2):
    return tagged_layout(max(1, (ways - 1).bit_length()), seq_bits, data_bits)


class PollSpec(Elaboratable):
    """``dut``: a :class:`Poll` of :func:`poll_layout` records (default: a new 2-way one, or
    one of ``ways`` children, ``registered`` or not)."""

    def __init__(self, dut=None, *, layout=None, ways=2, registered=True):
        if dut is not None:
            ways = dut.ways
        self.layout = layout if layout is not None else poll_layout(ways=ways)
        self.dut = dut if dut is not None else Poll(self.layout, ways, registered=registered)
        self.ways = ways

    def elaborate(self, platform):
        m = Module()
        dut = self.dut
        probed = elaborate(dut, platform)
        m.submodules.dut = probed.fragment
        watch = Watch(self.layout)
        ways = self.ways
        registered = dut.registered
        children = list(dut.i)
        sent = [producer(m, c, tag=t, watch=watch, name=f"c{t}") for t, c in enumerate(children)]
        m.d.comb += dut.o.ready.eq(AnySeq(1))
        board = Scoreboard(m, dut.o, tags=ways, watch=watch)
        stalled = stream_rule(m, dut.o, name="o")

        # 1. in flight: exactly the output register's record (none without a register)
        for t in range(ways):
            holds = dut.o.valid & (dut.o.payload.tag == t) if registered else 0
            m.d.comb += Assert(
                (sent[t] - board.got[t])[: len(sent[t])] == holds,
                "a child's records in flight are the output register's",
            )
            if registered:
                with m.If(holds):
                    m.d.comb += Assert(
                        dut.o.payload.seq == board.got[t],
                        "invariant: the register holds the next record",
                    )
        # the watched record, while in the register, still has its data
        with m.If(
            dut.o.valid & (dut.o.payload.tag == watch.tag) & (dut.o.payload.seq == watch.seq)
        ):
            m.d.comb += Assert(
                dut.o.payload.data == watch.data, "invariant: the register keeps the watched data"
            )

        # 3. the schedule: the polled child (the turn passes to the next on every cycle the
        # output is free) is acknowledged if it has a record and the output is free, the
        # others are not; so a child waits at most ways - 1 free cycles
        free = (~dut.o.valid | dut.o.ready) if registered else dut.o.ready
        turn = Signal(range(ways))
        with m.If(free):
            m.d.sync += turn.eq(Mux(turn == ways - 1, 0, turn + 1))
        waits = []
        for t, child in enumerate(children):
            m.d.comb += Assert(
                (child.valid & child.ready) == (child.valid & free & (turn == t)),
                "the polled child is acknowledged when the output is free",
            )
            missed = Signal(range(ways + 1), name=f"missed{t}")
            with m.If(child.valid & child.ready):
                m.d.sync += missed.eq(0)
            with m.Elif(child.valid & free):
                m.d.sync += missed.eq(missed + 1)
            m.d.comb += Assert(missed <= ways - 1, "a child is served by its ways-th free cycle")
            # invariant: a child that missed j free cycles has its turn within ways - 1 - j
            ahead = Signal(range(ways), name=f"ahead{t}")  # free cycles until its turn
            m.d.comb += ahead.eq(Mux(turn <= t, t - turn, t + ways - turn))
            with m.If(missed != 0):
                m.d.comb += Assert(
                    child.valid & (ahead + missed <= ways - 1),
                    "invariant: a missed child's turn comes round",
                )
            waits.append(missed)
        # proof invariants: the design's turn is the schedule's, one of the children
        m.d.comb += Assert(probed.signal("turn") == turn, "invariant: the design's turn")
        if ways & (ways - 1):
            m.d.comb += Assert(turn < ways, "invariant: the turn is a child's")

        # covers: reachability of every case the properties speak of
        fire = board.fire
        fired = Signal()
        last_tag = Signal(range(ways))
        m.d.sync += [fired.eq(fire), last_tag.eq(dut.o.payload.tag)]
        for t, child in enumerate(children):
            m.d.comb += [
                Cover(fire & (dut.o.payload.tag == t) & (board.got[t] == 2)),
                Cover((waits[t] == ways - 1) & child.valid & child.ready),
            ]
        m.d.comb += [
            Cover(fired & fire & (last_tag != dut.o.payload.tag)),
            Cover(stalled & fire),
        ]
        return m
