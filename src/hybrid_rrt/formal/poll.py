"""The contract of :class:`~hybrid_rrt.gateware.poll.Poll`, for k-induction.

Children ``a`` (tag 0) and ``b`` (tag 1) are :func:`~.streams.producer` s that obey the stream
rules and offer records at will; the output's ``ready`` is free. Asserted in every cycle:

1. *exactly once, in order*: every output record carries the next sequence number of its child
   (:class:`~.streams.Scoreboard`), and each child's records in flight (offered and taken, not
   yet delivered) are exactly the output register's: ``sent - got`` is 1 for the child whose
   record the register holds, else 0. Together: nothing lost, duplicated or reordered.
2. *data kept*: the watched record (any child, any sequence number) comes out with its data.
3. *cyclic polling, no starvation*: the turn passes on every cycle in which the output register
   is free (``~o.valid | o.ready``); the polled child is acknowledged then if it has a record,
   the other never; so a child with a record is acknowledged by its second free cycle, however
   busy the other child is and whatever the backpressure.
4. *stream rule* on ``o``: a record offered and not taken is held, unchanged.

Covers: each child's record delivered, two records delivered on consecutive cycles from
different children, a child waiting a free cycle for its turn, and an output stall.
"""

from amaranth import Elaboratable, Module, Signal
from amaranth.asserts import AnySeq
from amaranth.hdl import Assert, Cover

from ..gateware.poll import Poll
from .probe import elaborate
from .streams import Scoreboard, Watch, producer, stream_rule, tagged_layout

__all__ = ["PollSpec", "poll_layout"]


def poll_layout(seq_bits=3, data_bits=2):
    return tagged_layout(1, seq_bits, data_bits)


class PollSpec(Elaboratable):
    """``dut``: a :class:`Poll` of :func:`poll_layout` records (default: a new one)."""

    def __init__(self, dut=None, *, layout=None):
        self.layout = layout if layout is not None else poll_layout()
        self.dut = dut if dut is not None else Poll(self.layout)

    def elaborate(self, platform):
        m = Module()
        dut = self.dut
        probed = elaborate(dut, platform)
        m.submodules.dut = probed.fragment
        watch = Watch(self.layout)
        sent = [
            producer(m, dut.a, tag=0, watch=watch, name="a"),
            producer(m, dut.b, tag=1, watch=watch, name="b"),
        ]
        m.d.comb += dut.o.ready.eq(AnySeq(1))
        board = Scoreboard(m, dut.o, tags=2, watch=watch)
        stalled = stream_rule(m, dut.o, name="o")

        # 1. in flight: exactly the output register's record
        for t in range(2):
            holds = dut.o.valid & (dut.o.payload.tag == t)
            m.d.comb += Assert(
                (sent[t] - board.got[t])[: len(sent[t])] == holds,
                "a child's records in flight are the output register's",
            )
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

        # 3. the schedule: the polled child (the turn passes on every cycle the output
        # register is free) is acknowledged if it has a record and the register is free, the
        # other one is not; so a child waits at most one free cycle
        free = ~dut.o.valid | dut.o.ready
        turn = Signal()
        with m.If(free):
            m.d.sync += turn.eq(~turn)
        waits = []
        for t, child in enumerate((dut.a, dut.b)):
            m.d.comb += Assert(
                (child.valid & child.ready) == (child.valid & free & (turn == t)),
                "the polled child is acknowledged when the output is free",
            )
            missed = Signal(2, name=f"missed{t}")
            with m.If(child.valid & child.ready):
                m.d.sync += missed.eq(0)
            with m.Elif(child.valid & free):
                m.d.sync += missed.eq(missed + 1)
            m.d.comb += Assert(missed <= 1, "a child is served by its second free cycle")
            with m.If(missed == 1):
                m.d.comb += Assert(child.valid & (turn == t), "invariant: a missed child is next")
            waits.append(missed)
        # proof invariant: the design's turn is the schedule's
        m.d.comb += Assert(probed.signal("turn") == turn, "invariant: the design's turn")

        # covers: reachability of every case the properties speak of
        fire = board.fire
        last_tag = Signal()
        fired = Signal()
        m.d.sync += [fired.eq(fire), last_tag.eq(dut.o.payload.tag)]
        m.d.comb += [
            Cover(fire & (dut.o.payload.tag == 0) & (board.got[0] == 2)),
            Cover(fire & (dut.o.payload.tag == 1) & (board.got[1] == 2)),
            Cover(fired & fire & (last_tag != dut.o.payload.tag)),
            Cover((waits[0] == 1) & dut.a.valid & dut.a.ready),
            Cover((waits[1] == 1) & dut.b.valid & dut.b.ready),
            Cover(stalled & fire),
        ]
        return m
