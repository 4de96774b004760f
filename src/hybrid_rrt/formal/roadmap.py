"""The contract of :class:`~hybrid_rrt.gateware.roadmap.Roadmap` (the arbiter and the banked
multi-port memory), for BMC.

Every port is a :func:`~.streams.producer` (stream rules, records at will); ``target`` is any
constant, ``clear`` comes at will, ``r_addr`` is free. "Stored" counts each port's transfers
since the last clear. Asserted in every cycle:

1. *every transfer is stored once, in its port's bank*: bank ``p``'s fill is port ``p``'s
   stored count (a bank takes one write a cycle, from its own port only: no two writes meet);
2. *never past the target*: ``count`` never exceeds ``min(target, depth)``, nor do the
   stored records; ``full`` is ``count >= min(target, depth)``; once ``settled``, ``count`` is
   the number of records stored;
3. *each record at its address*: the watched record (any port, any position in its bank) is
   read back, once the roadmap is settled, at global address ``(records of the banks below) +
   position`` with the payload it was written with.

Covers: the target reached with every port having written, the watched record read back.
"""

from amaranth import Cat, Elaboratable, Module, Mux, Signal
from amaranth.asserts import AnyConst, AnySeq
from amaranth.hdl import Assert, Cover

from ..gateware.roadmap import Roadmap
from .streams import Watch, producer, tagged_layout

__all__ = ["RoadmapSpec", "roadmap_layout"]


def roadmap_layout(ports):
    return tagged_layout(max(1, (ports - 1).bit_length()), 4, 2)


class RoadmapSpec(Elaboratable):
    """``dut``: a :class:`Roadmap` of :func:`roadmap_layout` records (default: ``ports``
    ports, ``depth`` records)."""

    def __init__(self, dut=None, *, ports=2, depth=6):
        if dut is None:
            dut = Roadmap(roadmap_layout(ports), ports=ports, depth=depth, count_bits=4)
        self.dut = dut
        self.layout = dut.i[0].payload.shape()

    def elaborate(self, platform):
        m = Module()
        m.submodules.dut = dut = self.dut
        ports = len(dut.i)
        mem = dut.memory
        cb = len(dut.count)
        watch = Watch(self.layout)  # only its data is used: positions are below
        for p in range(ports):
            producer(m, dut.i[p], tag=p, watch=watch, name=f"port{p}")
        target = AnyConst(cb)
        clear = Signal()
        m.d.comb += [
            dut.target.eq(target),
            clear.eq(AnySeq(1)),
            dut.clear.eq(clear),
            dut.r_addr.eq(AnySeq(len(dut.r_addr))),
        ]
        limit = Mux(target > mem.depth, mem.depth, target)

        # 1. stored once, in its bank
        stored = []
        for p in range(ports):
            s = Signal(range(mem.depth + 2), name=f"stored{p}")
            fire = dut.i[p].valid & dut.i[p].ready
            with m.If(clear):
                m.d.sync += s.eq(0)
            with m.Elif(fire):
                m.d.sync += s.eq(s + 1)
            m.d.comb += Assert(mem.fill[p] == s, "a bank holds its port's transfers")
            stored.append(s)
        total = Signal(range(ports * (mem.depth + 1) + 1))
        m.d.comb += total.eq(sum(stored))

        # 2. the target
        m.d.comb += [
            Assert(dut.count <= limit, "count never exceeds the target"),
            Assert(total <= limit, "records stored never exceed the target"),
            Assert(dut.full == (dut.count >= limit), "full exactly at the target"),
        ]
        with m.If(dut.settled):
            m.d.comb += Assert(dut.count == total, "settled: count is the records stored")

        # 3. the watched record at its address
        w_port = AnyConst(range(ports)) if ports > 1 else 0
        w_pos = AnyConst(range(mem.depth))
        have = Signal()
        w_data = Signal.like(dut.i[0].payload)
        for p in range(ports):
            with m.If(dut.i[p].valid & dut.i[p].ready & (w_port == p) & (stored[p] == w_pos)):
                m.d.sync += [have.eq(1), w_data.eq(dut.i[p].payload)]
        with m.If(clear):
            m.d.sync += have.eq(0)
        below = sum(Mux(w_port > q, stored[q], 0) for q in range(ports))
        asked = Signal()
        m.d.sync += asked.eq(have & dut.settled & ~clear & (dut.r_addr == below + w_pos))
        with m.If(asked):
            m.d.comb += Assert(
                dut.r_data.as_value() == w_data.as_value(), "a record is read back at its address"
            )

        m.d.comb += [
            Cover(
                dut.full & dut.settled & (limit == mem.depth) & Cat(*(s != 0 for s in stored)).all()
            ),
            Cover(asked & (w_port == ports - 1) & (w_pos == 1)),
        ]
        return m
