"""The global roadmap: a banked multi-port memory written through the combinatorial arbiter.

:class:`BankedMemory` spreads a global address space over ``banks`` single-port block RAMs,
interleaved: address ``a`` lives in bank ``a mod banks`` at local address ``a div banks``
(``banks`` a power of two). Requesters granted in one cycle write consecutive addresses
(write pointer + offset), so with at least as many banks as write ports no two of them meet in a
bank. Each bank's write multiplexer takes the port whose address falls in it; the read
multiplexer picks the bank of a global read address.

:class:`Roadmap` is the writer: ``ports`` node streams, a :class:`~.arbiter.WriteArbiter`, the
memory, the write pointer (the node counter) and the target: ``full`` once ``target`` records
are stored (it then grants nothing more).

The paper sizes the memory as M banks of ``(400 * F) / M`` KB: 1.2 MB for F = 3, about 9.8 Mbit,
twice the xc7z020's 4.9 Mbit of block RAM, so it does not fit; here the depth is the target
roadmap size rounded up to a multiple of the banks.
"""

from amaranth import Cat, Module, Mux, Signal, Value, unsigned
from amaranth.hdl import Shape
from amaranth.lib import data, stream, wiring
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from ..maps.grid import pow2_ceil
from .arbiter import WriteArbiter
from .records import bits_for

__all__ = ["BankedMemory", "Roadmap", "paper_memory_bits"]


def paper_memory_bits(dof):
    """The paper's multi-port memory size, 400 * F KB, in bits."""
    return 400 * dof * 1024 * 8


class BankedMemory(wiring.Component):
    """``depth`` records of ``shape`` over ``banks`` interleaved banks, ``ports`` write ports.

    Members
    -------
    w_en : In(ports), w_addr : In(ArrayLayout(addr, ports)), w_data : In(ArrayLayout(shape, ports))
        One write per port per cycle; ports must hit distinct banks.
    r_addr : In(addr), r_data : Out(shape)
        Synchronous read (data one cycle after the address).
    """

    def __init__(self, shape, *, depth, ports, banks=None):
        banks = pow2_ceil(ports) if banks is None else banks
        if banks < ports or banks & (banks - 1):
            raise ValueError(f"Banks must be a power of two of at least {ports} (the write "
                             f"ports), not {banks!r}")
        self._shape = shape
        self._banks = banks
        self._ports = ports
        self._bank_depth = max(1, -(-depth // banks))
        self._depth = self._bank_depth * banks
        self._addr_bits = bits_for(self._depth)
        super().__init__({
            "w_en": In(ports),
            "w_addr": In(data.ArrayLayout(unsigned(self._addr_bits), ports)),
            "w_data": In(data.ArrayLayout(shape, ports)),
            "r_addr": In(self._addr_bits), "r_data": Out(shape),
        })

    @property
    def depth(self):
        return self._depth

    @property
    def banks(self):
        return self._banks

    def elaborate(self, platform):
        m = Module()
        bb = (self._banks - 1).bit_length()
        width = Shape.cast(self._shape).width
        rd_sel = Signal(max(1, bb))
        m.d.sync += rd_sel.eq(self.r_addr[:bb] if bb else 0)
        datas = []
        for b in range(self._banks):
            mem = Memory(shape=width, depth=self._bank_depth, init=[])
            m.submodules[f"bank{b}"] = mem
            wr = mem.write_port()
            rd = mem.read_port()
            hit = [self.w_en[p] & ((self.w_addr[p][:bb] == b) if bb else 1)
                   for p in range(self._ports)]
            data_b = 0
            addr_b = 0
            for p in range(self._ports):        # at most one port hits a bank: AND-OR mux
                data_b = data_b | Mux(hit[p], Value.cast(self.w_data[p]), 0)
                addr_b = addr_b | Mux(hit[p], self.w_addr[p] >> bb, 0)
            m.d.comb += [wr.en.eq(Cat(*hit).any()), wr.addr.eq(addr_b), wr.data.eq(data_b),
                         rd.addr.eq(self.r_addr >> bb)]
            datas.append(rd.data)
        out = datas[0]
        for b in range(1, self._banks):
            out = Mux(rd_sel == b, datas[b], out)
        m.d.comb += self.r_data.eq(out)
        return m


class Roadmap(wiring.Component):
    """The roadmap writer: ``ports`` node streams into a banked memory of ``depth`` records.

    Members
    -------
    i : In(stream.Signature(shape)).array(ports)
    target : In(count_bits)
        Stop after this many records (at most ``depth``).
    clear : In(1)
        Empty the roadmap (count to 0).
    count : Out(count_bits), full : Out(1)
    r_addr : In, r_data : Out(shape)
        Read port (synchronous).
    """

    def __init__(self, shape, *, ports, depth, banks=None, count_bits=16):
        self._shape = shape
        self._ports = ports
        self._mem = BankedMemory(shape, depth=depth, ports=ports, banks=banks)
        if depth >= 1 << count_bits:
            raise ValueError(f"Depth {depth} does not fit {count_bits} counter bits")
        self._count_bits = count_bits
        self._arbiter = WriteArbiter(ports, count_bits=count_bits)
        super().__init__({
            "i": In(stream.Signature(shape)).array(ports),
            "target": In(count_bits), "clear": In(1),
            "count": Out(count_bits), "full": Out(1),
            "r_addr": In(self._mem._addr_bits), "r_data": Out(shape),
        })

    @property
    def memory(self):
        return self._mem

    @property
    def arbiter(self):
        return self._arbiter

    def elaborate(self, platform):
        m = Module()
        m.submodules.mem = mem = self._mem
        m.submodules.arbiter = arb = self._arbiter
        limit = Signal(self._count_bits)
        m.d.comb += limit.eq(Mux(self.target > mem.depth, mem.depth, self.target))
        remaining = Signal(self._count_bits)
        m.d.comb += [remaining.eq(Mux(self.count < limit, limit - self.count, 0)),
                     arb.remaining.eq(remaining), self.full.eq(self.count >= limit)]
        for p in range(self._ports):
            s = self.i[p]
            m.d.comb += [arb.request[p].eq(s.valid), s.ready.eq(arb.grant[p]),
                         mem.w_en[p].eq(arb.grant[p]),
                         mem.w_addr[p].eq(self.count + arb.offset[p]),
                         mem.w_data[p].eq(s.payload)]
        with m.If(self.clear):
            m.d.sync += self.count.eq(0)
        with m.Else():
            m.d.sync += self.count.eq(self.count + arb.count)
        m.d.comb += [mem.r_addr.eq(self.r_addr), self.r_data.eq(mem.r_data)]
        return m
