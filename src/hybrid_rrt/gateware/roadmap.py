"""The global roadmap: a heap of single-channel banks written through the combinatorial arbiter.

The paper's multi-port memory is "a heap of M distributed, single channel memories", with
auxiliary multiplexers on the read channel apportioning the global address space to the local
ones, and the 2^M-case table (:class:`~.arbiter.WriteArbiter`) driving the write controls. Here:

* **Writes.** Each write port owns one bank (:class:`BankedMemory`): a granted record is
  appended to its own bank at that bank's fill pointer, in the cycle of the grant. No record
  crosses to another port's bank, so there is no write crossbar and the cost grows linearly with
  the ports (the earlier design wrote consecutive addresses of interleaved banks, an M x M
  crossbar of records). The arbiter decides which requests are granted (all of them, clipped to
  the room left before the target: requester i is granted if fewer than ``remaining`` requests
  are below it) and by how much the global node count advances. A bank that is full refuses
  its port (never reached when the banks are sized to what their cores can emit).
* **Reads.** The roadmap is read as one compact global address space 0 .. COUNT - 1: bank 0's
  records in write order, then bank 1's, and so on. ``base[q]``, the records in the banks below
  ``q``, is kept by a *walker* that visits one bank per cycle and adds its fill
  (``base[q + 1] = base[q] + fill[q]``); a read of global address ``a`` selects the last bank
  with ``base[q] <= a`` (empty banks are skipped by that rule), reads its local address
  ``a - base[q]`` (synchronous, data one cycle after the address); the other banks' output
  latches are reset to 0 (the block RAM's output reset), so the read multiplexer is an OR of
  the banks' data, which costs fewer LUTs than a multiplexer. ``settled`` is high once the
  walker has completed a full sweep with no write: from then on until the next write every
  address below COUNT reads its record. Reading while records are still arriving is not
  supported (the host reads after ``done``, which waits for ``settled``).

Per core the order of records is kept (a combinatorial core owns its bank; the tree's root
delivers each core's records in order), and the roadmap holds exactly ``target`` records (at
most ``depth``) once ``full`` rises; :func:`hybrid_rrt.model.check_roadmap` checks per-core
order, so the bank-major global order is a valid roadmap.

The paper sizes the memory as M banks of ``(400 * F) / M`` KB: 1.2 MB for F = 3, about 9.8 Mbit,
twice the xc7z020's 4.9 Mbit of block RAM, so it does not fit; here a bank holds what its port
can deliver (a combinatorial core's tree capacity, the tree's sum), at most ``depth``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from amaranth.hdl import ShapeLike

from amaranth import Module, Mux, Signal, Value, unsigned
from amaranth.hdl import Shape
from amaranth.lib import data, stream, wiring
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .arbiter import WriteArbiter
from .records import bits_for

__all__ = ["BankedMemory", "Roadmap", "paper_memory_bits", "bank_rows", "MemoryRow"]

#: the deepest row of a bank: at up to 72 bits a row of 4,096 records is RAMB36s in 4K x 9 side
#: by side, the deepest configuration that uses every bit (8K x 4 loses the parity bits)
MAX_ROW_BITS = 12
#: the shallowest row worth its own output: one RAMB36 in 512 x 72
MIN_ROW_BITS = 9


def bank_rows(depth: int) -> list[tuple[int, int]]:
    """A bank of ``depth`` records as rows ``(first record, records)``: rows of
    ``2 ** MAX_ROW_BITS``, then the rest in descending powers of two down to
    ``2 ** MIN_ROW_BITS``; a rest below that joins the last of those rows when it is not a full
    one (so no row is too shallow for a block RAM). A bank of whole rows of
    ``2 ** MAX_ROW_BITS`` stays one memory. Each row starts at a multiple of its size
    rounded up to a power of two, so its local address is the low bits of the bank's."""
    depth = check_int(depth, "Bank depth", lo=1)
    if depth % (1 << MAX_ROW_BITS) == 0:
        # whole rows of the deepest kind: Yosys' multiplexer of its block RAM rows costs what
        # the OR of separate rows would (N = 64 hierarchical: 2,083 LUT whole, 2,089 in rows)
        return [(0, depth)]
    rows, lo = [], 0
    while depth - lo >= 1 << MAX_ROW_BITS:
        rows.append((lo, 1 << MAX_ROW_BITS))
        lo += 1 << MAX_ROW_BITS
    for b in range(MAX_ROW_BITS - 1, MIN_ROW_BITS - 1, -1):
        if depth - lo >= 1 << b:
            rows.append((lo, 1 << b))
            lo += 1 << b
    if lo < depth:
        if rows and rows[-1][1] < 1 << MAX_ROW_BITS:
            start, _ = rows.pop()
            rows.append((start, depth - start))
        else:
            rows.append((lo, depth - lo))
    return rows


def paper_memory_bits(dof: int) -> int:
    """The paper's multi-port memory size, 400 * F KB, in bits."""
    return 400 * dof * 1024 * 8


def _check_depths(depths):
    if isinstance(depths, (str, bytes)) or not hasattr(depths, "__iter__"):
        raise TypeError(f"Bank depths must be a sequence of integers, not {depths!r}")
    depths = tuple(check_int(d, "Bank depth", lo=1) for d in depths)
    if not depths:
        raise ValueError("Bank depths must name at least one bank, not ()")
    return depths


@dataclass(frozen=True)
class MemoryRow:
    """Where one row of a bank (:func:`bank_rows`) is in the Verilog of a design, for a
    simulation that reads the roadmap's memories directly (the fast path's read-out,
    :func:`hybrid_rrt.sim.verilog.free_running`): ``memory`` and ``fill`` are hierarchical
    names below the design's top (the row's memory array and its bank's fill counter),
    ``first`` the row's first record in its bank and ``depth`` its records. The rows of a
    :meth:`BankedMemory.rows` list, read in order up to their fills, give the compact read
    space's records 0, 1, 2, ..."""

    memory: str
    fill: str
    first: int
    depth: int

    def below(self, name: str) -> MemoryRow:
        """The same row seen from the parent that has this design as submodule ``name``."""
        return replace(self, memory=f"{name}.{self.memory}", fill=f"{name}.{self.fill}")


class BankedMemory(wiring.Component):
    """Append-only banks (one per write port) read as one compact address space.

    Parameters
    ----------
    shape : shape-castable
        A record.
    depths : sequence of int
        Records each bank holds (one bank per write port).
    depth : int
        The compact read space: addresses 0 .. ``depth`` - 1 (default: the sum of ``depths``).

    Members
    -------
    w_en : In(ports), w_data : In(ArrayLayout(shape, ports))
        Append ``w_data[p]`` to bank ``p``; ignored while bank ``p`` is full.
    clear : In(1)
        Empty every bank.
    fill : Out(ArrayLayout(unsigned, ports)), full : Out(ports)
        Records in each bank; bank ``p`` holds ``depths[p]`` records.
    r_addr : In(addr), r_data : Out(shape)
        Synchronous read of global address ``r_addr`` (data one cycle later), valid below the
        number of records while ``settled``.
    settled : Out(1)
        The read view matches the banks (a full walker sweep without a write).
    """

    def __init__(
        self, shape: ShapeLike, *, depths: Sequence[int], depth: int | None = None
    ) -> None:
        depths = _check_depths(depths)
        total = sum(depths)
        depth = total if depth is None else check_int(depth, "Depth", lo=1)
        self._shape = shape
        self._depths = depths
        self._depth = depth
        self._addr_bits = bits_for(depth)
        self._fill_bits = bits_for(max(depths) + 1)
        ports = len(depths)
        super().__init__(
            {
                "w_en": In(ports),
                "w_data": In(data.ArrayLayout(shape, ports)),
                "clear": In(1),
                "fill": Out(data.ArrayLayout(unsigned(self._fill_bits), ports)),
                "full": Out(ports),
                "r_addr": In(self._addr_bits),
                "r_data": Out(shape),
                "settled": Out(1),
            }
        )

    @property
    def depth(self):
        """The compact address space (records the roadmap can hold)."""
        return self._depth

    @property
    def depths(self):
        return self._depths

    @property
    def ports(self):
        return len(self._depths)

    @property
    def storage(self):
        """Record slots over all banks (at least ``depth`` when the banks are well sized)."""
        return sum(self._depths)

    @staticmethod
    def _row_name(bank, row, rows):
        return f"bank{bank}" if rows == 1 else f"bank{bank}_row{row}"

    @staticmethod
    def _fill_name(bank):
        return f"fill{bank}"

    def rows(self) -> tuple[MemoryRow, ...]:
        """Every bank's rows (:class:`MemoryRow`, names as elaborated here) in the order of the
        compact read space: bank 0's rows, then bank 1's, ..."""
        out = []
        for p, d in enumerate(self._depths):
            layout = bank_rows(d)
            for k, (lo, rd) in enumerate(layout):
                out.append(MemoryRow(self._row_name(p, k, len(layout)), self._fill_name(p), lo, rd))
        return tuple(out)

    def elaborate(self, platform):
        m = Module()
        ports = len(self._depths)
        width = Shape.cast(self._shape).width
        ab = self._addr_bits
        wrote = Signal()
        m.d.comb += wrote.eq(self.w_en.any() | self.clear)

        # -- writes: every bank appends at its own fill pointer (a counter as wide as its bank
        # needs; ``fill`` is the same value at the common width). A bank deeper than a block
        # RAM row is built of rows (:func:`bank_rows`, each one or more block RAMs side by
        # side): the row of an address is selected like a bank, so the read OR below covers
        # the rows too, instead of a multiplexer of the rows' data before the OR.
        rows = []  # per bank: [(read port, row's first local address, row depth)]
        fills = []
        for p, d in enumerate(self._depths):
            fill = Signal(bits_for(d + 1), name=self._fill_name(p))
            m.d.comb += self.fill[p].eq(fill)
            en = Signal(name=f"w_en{p}")
            m.d.comb += en.eq(self.w_en[p] & ~self.full[p])
            layout = bank_rows(d)
            these = []
            for k, (lo, rd_) in enumerate(layout):
                mem = Memory(shape=width, depth=rd_, init=[])
                m.submodules[self._row_name(p, k, len(layout))] = mem
                wr = mem.write_port()
                rd = mem.read_port(domain="comb")
                lb = bits_for(rd_)
                if len(layout) == 1:
                    row_en = en
                else:
                    row_en = en & (fill[lb:] == lo >> lb)
                m.d.comb += [
                    wr.en.eq(row_en),
                    wr.addr.eq(fill[:lb]),
                    wr.data.eq(Value.cast(self.w_data[p])),
                ]
                these.append((rd, lo, rd_))
            # full is a register (fill == d next cycle), so it starts no long path
            with m.If(self.clear):
                m.d.sync += [fill.eq(0), self.full[p].eq(0)]
            with m.Elif(en):
                m.d.sync += [fill.eq(fill + 1), self.full[p].eq(fill == d - 1)]
            rows.append(these)
            fills.append(fill)

        # -- the walker: base[q] = records in banks below q, one bank per cycle (each base as
        # wide as the records below its bank can be)
        if ports == 1:
            bases = [None]
            m.d.sync += self.settled.eq(~wrote)
        else:
            below = [min(sum(self._depths[:q]), self._depth) for q in range(ports)]
            bases = [None] + [Signal(range(below[q] + 1), name=f"base{q}") for q in range(1, ports)]
            q = Signal(range(ports))
            acc = Signal(range(sum(self._depths) + 1))
            dirty = Signal()
            fill_q = Signal(max(len(f) for f in fills))
            with m.Switch(q):
                for k in range(ports):
                    with m.Case(k):
                        m.d.comb += fill_q.eq(fills[k])
                        if k + 1 < ports:
                            m.d.sync += bases[k + 1].eq(acc + fill_q)
            with m.If(q == ports - 1):
                m.d.sync += [q.eq(0), acc.eq(0), dirty.eq(0), self.settled.eq(~dirty & ~wrote)]
            with m.Else():
                m.d.sync += [q.eq(q + 1), acc.eq(acc + fill_q), dirty.eq(dirty | wrote)]
                with m.If(wrote):
                    m.d.sync += self.settled.eq(0)

        # -- reads: the last bank with base <= address, at address - base (one subtractor per
        # bank: its borrow says base > address, its difference is the bank's read address)
        ge = [Signal(name=f"ge{q}") for q in range(ports)] + [Value.cast(0)]
        outs = []
        for q in range(ports):
            if bases[q] is None:
                local = self.r_addr
                m.d.comb += ge[q].eq(1)
            else:
                local = Signal(ab + 1, name=f"local{q}")
                m.d.comb += [local.eq(self.r_addr - bases[q]), ge[q].eq(~local[ab])]
            # ge is a thermometer code (bases grow with q): the bank is the last one set
            sel = ge[q] & ~ge[q + 1]
            for k, (rd, lo, d) in enumerate(these := rows[q]):
                lb = bits_for(d)
                if len(these) > 1:
                    # the row of the local address (none for an address past the bank)
                    sel_row = sel & (local[lb:ab] == lo >> lb)
                else:
                    sel_row = sel
                if d < 1 << lb:
                    # an address past the row (the last bank's for any address at or above
                    # COUNT, any bank's while the view settles) reads inside it: defined data
                    m.d.comb += rd.addr.eq(Mux(local[:lb] < d, local[:lb], 0))
                else:
                    m.d.comb += rd.addr.eq(local[:lb])
                # each row's data register (the block RAM's output latch: Yosys folds it into
                # the read port) takes the row's word when it is the one selected and is reset
                # to 0 otherwise (the RAM's output reset), so the read multiplexer is an OR
                out = Signal(width, name=f"out{q}" if len(these) == 1 else f"out{q}_{k}")
                with m.If(sel_row):
                    m.d.sync += out.eq(rd.data)
                with m.Else():
                    m.d.sync += out.eq(0)
                outs.append(out)
        acc_or = outs[0]
        for out in outs[1:]:
            acc_or = acc_or | out
        m.d.comb += self.r_data.eq(acc_or)
        return m


class Roadmap(wiring.Component):
    """The roadmap writer: ``ports`` node streams into banks, at most ``depth`` records.

    Parameters
    ----------
    shape : shape-castable
    ports : int
    depth : int
        The roadmap's capacity (``target`` above it acts as ``depth``).
    port_depths : sequence of int
        Records each port can deliver, so its bank's size (default: ``depth`` each).
    count_bits : int

    Members
    -------
    i : In(stream.Signature(shape)).array(ports)
    target : In(count_bits)
        Stop after this many records (at most ``depth``).
    clear : In(1)
        Empty the roadmap (count to 0).
    count : Out(count_bits), full : Out(1)
    r_addr : In, r_data : Out(shape)
        Read port (synchronous; see :class:`BankedMemory`).
    settled : Out(1)
        Reads see every record written.
    """

    def __init__(
        self,
        shape: ShapeLike,
        *,
        ports: int,
        depth: int,
        port_depths: Sequence[int] | None = None,
        count_bits: int = 16,
    ) -> None:
        ports = check_int(ports, "Ports", lo=1)
        depth = check_int(depth, "Depth", lo=1)
        count_bits = check_int(count_bits, "Counter bits", lo=1)
        if depth >= 1 << count_bits:
            raise ValueError(f"Depth {depth} does not fit {count_bits} counter bits")
        if port_depths is None:
            port_depths = (depth,) * ports
        port_depths = tuple(min(d, depth) for d in _check_depths(port_depths))
        if len(port_depths) != ports:
            raise ValueError(f"{len(port_depths)} port depths given for {ports} ports")
        self._shape = shape
        self._ports = ports
        self._mem = BankedMemory(shape, depths=port_depths, depth=depth)
        self._count_bits = count_bits
        self._arbiter = WriteArbiter(ports, count_bits=count_bits)
        super().__init__(
            {
                "i": In(stream.Signature(shape)).array(ports),
                "target": In(count_bits),
                "clear": In(1),
                "count": Out(count_bits),
                "full": Out(1),
                "r_addr": In(self._mem._addr_bits),
                "r_data": Out(shape),
                "settled": Out(1),
            }
        )

    _MEMORY = "mem"  # the banked memory's submodule name

    @property
    def memory(self):
        return self._mem

    @property
    def arbiter(self):
        return self._arbiter

    def rows(self) -> tuple[MemoryRow, ...]:
        """The banked memory's :meth:`BankedMemory.rows`, named from here."""
        return tuple(r.below(self._MEMORY) for r in self._mem.rows())

    def elaborate(self, platform):
        m = Module()
        m.submodules[self._MEMORY] = mem = self._mem
        m.submodules.arbiter = arb = self._arbiter
        limit = Signal(self._count_bits)
        m.d.comb += limit.eq(Mux(self.target > mem.depth, mem.depth, self.target))
        m.d.comb += [
            arb.limit.eq(limit),
            arb.clear.eq(self.clear),
            mem.clear.eq(self.clear),
            self.count.eq(arb.count),
            self.full.eq(arb.full),
        ]
        for p in range(self._ports):
            s = self.i[p]
            m.d.comb += [
                arb.request[p].eq(s.valid & ~mem.full[p]),
                s.ready.eq(arb.grant[p]),
                mem.w_en[p].eq(arb.grant[p]),
                mem.w_data[p].eq(s.payload),
            ]
        m.d.comb += [
            mem.r_addr.eq(self.r_addr),
            self.r_data.eq(mem.r_data),
            self.settled.eq(mem.settled & (arb.writes == 0)),
        ]
        return m
