"""The contract of a stream network: :class:`~hybrid_rrt.gateware.stream_fifo.StreamFifo` (one
input) and :class:`~hybrid_rrt.gateware.hierarchy.HierarchicalNetwork` (N inputs), for BMC.

Each input ``k`` is a :func:`~.streams.producer` with tag ``k`` that obeys the stream rules and
offers records at will; the output's ``ready`` is free. Asserted in every cycle:

1. *exactly once, in order, data kept*: :class:`~.streams.Scoreboard` (every output record is
   the next one of its input, the watched record comes out with its data);
2. *nothing invented, bounded storage*: each input's records in flight (taken, not delivered)
   are at most ``capacity``; for a FIFO (``level`` given) they are exactly its ``level``;
3. *stream rule* on the output;
4. *bounded latency*: the watched record (any input, any sequence number) comes out by the
   ``latency``-th cycle, after it went in, in which the output is ready; so no record is lost;
5. *no starvation*: an input with a record is acknowledged by the ``wait``-th cycle in which
   the output is ready.

Covers: every input's records delivered, the output stalled with a record, and each bound named
in ``tight`` (``capacity``: the network holds that many records of input 0, a full FIFO;
``storage``, if given: all inputs' records in flight together ``storage``, the network full,
every register and FIFO slot holding a record; ``latency``, ``wait``) reached exactly, so that
bound is tight: one less is refuted.
"""

from amaranth import Cat, Elaboratable, Module, Signal
from amaranth.asserts import AnySeq
from amaranth.hdl import Assert, Cover

from .streams import Scoreboard, Watch, producer, stream_rule

__all__ = ["NetworkSpec"]


class NetworkSpec(Elaboratable):
    """``dut`` with input streams ``inputs(dut)`` (a list) and output ``dut.o``, records of
    ``layout`` (:func:`~.streams.tagged_layout`, enough ``seq`` bits that no input wraps within
    the proof's depth)."""

    def __init__(
        self,
        dut,
        *,
        layout,
        inputs,
        capacity,
        latency,
        wait,
        level=None,
        storage=None,
        tight=("capacity", "storage", "latency", "wait"),
    ):
        self.dut = dut
        self.layout = layout
        self.inputs = inputs
        self.capacity = capacity
        self.latency = latency
        self.wait = wait
        self.level = level
        self.storage = storage
        self.tight = tight

    def elaborate(self, platform):
        m = Module()
        m.submodules.dut = dut = self.dut
        ins = self.inputs(dut)
        n = len(ins)
        watch = Watch(self.layout)
        sent = [producer(m, s, tag=k, watch=watch, name=f"in{k}") for k, s in enumerate(ins)]
        ready = Signal()
        m.d.comb += [ready.eq(AnySeq(1)), dut.o.ready.eq(ready)]
        board = Scoreboard(m, dut.o, tags=n, watch=watch)
        stalled = stream_rule(m, dut.o, name="o")
        seq_bits = len(sent[0])

        # 2. in flight
        flights = []
        for k in range(n):
            flight = Signal(seq_bits, name=f"flight{k}")
            m.d.comb += flight.eq(sent[k] - board.got[k])
            m.d.comb += Assert(flight <= self.capacity, "records in flight fit the network")
            if self.level is not None:
                m.d.comb += Assert(flight == self.level(dut), "records in flight: the level")
            flights.append(flight)
        if self.storage is not None:
            held = Signal(range(n << seq_bits))
            m.d.comb += held.eq(sum(flights))

        # 4. latency of the watched record, in ready cycles
        p = dut.o.payload
        inside = Signal()
        age = Signal(range(self.latency + 2))
        for k, s in enumerate(ins):
            with m.If(s.valid & s.ready & (watch.tag == k) & (s.payload.seq == watch.seq)):
                m.d.sync += inside.eq(1)
        with m.If(board.fire & (p.tag == watch.tag) & (p.seq == watch.seq)):
            m.d.sync += [inside.eq(0), age.eq(0)]
        with m.Elif(inside & ready & (age <= self.latency)):
            m.d.sync += age.eq(age + 1)
        m.d.comb += Assert(age <= self.latency, "a record comes out within the latency")

        # 5. no starvation, in ready cycles
        waits = []
        for k, s in enumerate(ins):
            w = Signal(range(self.wait + 2), name=f"wait{k}")
            with m.If(~s.valid | s.ready):
                m.d.sync += w.eq(0)
            with m.Elif(ready & (w <= self.wait)):
                m.d.sync += w.eq(w + 1)
            m.d.comb += Assert(w <= self.wait, "an input is served within the wait")
            waits.append(w)

        for k in range(n):
            m.d.comb += Cover(board.fire & (p.tag == k))
        m.d.comb += Cover(stalled & board.fire)
        # the bounds are reached (one less would be refuted), those the depth allows
        if "capacity" in self.tight:
            m.d.comb += Cover(flights[0] == self.capacity)
        if "storage" in self.tight and self.storage is not None:
            m.d.comb += Cover(held == self.storage)
        if "latency" in self.tight:
            m.d.comb += Cover(
                board.fire & (p.tag == watch.tag) & (p.seq == watch.seq) & (age == self.latency)
            )
        if "wait" in self.tight:
            m.d.comb += Cover(Cat(*(w == self.wait for w in waits)).any())
        return m
