"""Edge collision checker (gateware of :mod:`hybrid_rrt.model.collision`).

The traversal of the model, cell by cell: after a setup cycle, the initial cross products
``E_ab = b_a * d_b - b_b * d_a`` are formed without a multiplier, two bits of ``b`` per cycle,
most significant first (``E = 4 E + b_a[k:k+2] d_b - b_b[k:k+2] d_a`` with ``3 d`` formed once:
two adders per axis pair, 5 cycles for the 9 bits of ``b``, every pair at once; a DSP48E1 here
would be one of five per core, and the N = 64 system has 220 for 64 cores); then each
cycle steps to the next cell, checks it against the grid bounds and issues its map read, while
the previous cell's map bit comes back. The walk stops at the first
blocked or out-of-grid cell. ``reads`` counts the map reads whose data was examined, which is the
model's count.

The map is read through ``map`` (a :class:`~.mapmem.MapPort.Signature`): a synchronous read port
of the core's map memory (one bit per cell at ``x + X * (y + Y * z)``, ``X, Y`` powers of two).
"""

from __future__ import annotations

from amaranth import Cat, Const, Module, Mux, Signal, signed
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..model.collision import CELL_SHIFT
from .handshake import Handshake
from .mapmem import MapPort
from .records import position_layout

__all__ = ["CollisionChecker"]

_CELL = 1 << CELL_SHIFT


class CollisionChecker(wiring.Component):
    """Checks the edge ``p0 -> p1``.

    Parameters
    ----------
    shape : tuple of int
        Map cells per axis ``(x, y[, z])`` (bounds of the grid).
    step_bits : int
        ``|p1 - p0| < 2**step_bits`` per axis (the step length bound, 14 for steps < 64 cells).

    Members
    -------
    op : In(Handshake.Signature())
        One check (:mod:`.handshake`): ``done`` is high from the end of a check until the next
        ``start``.
    p0, p1 : In(position_layout(dims))
        Raw Q24.8 positions, read at ``op.start`` (latched); ``p0`` lies in a free cell.
    free : Out(1)
        The edge passes through free cells only (valid while ``op.done``).
    map : Out(MapPort.Signature(addr_bits))
        The map read port (data one cycle after the address).
    reads : Out(32)
        Map reads examined since reset.
    """

    def __init__(self, shape: tuple[int, ...], *, step_bits: int = 14) -> None:
        step_bits = check_int(step_bits, "Step bits", lo=1)
        shape = tuple(check_int(s, "Map size") for s in shape)
        if len(shape) not in (2, 3) or min(shape) < 1:
            raise ValueError(f"Shape must be 2 or 3 positive sizes, not {shape!r}")
        self._shape = shape
        self._storage = tuple(1 << max(0, (s - 1).bit_length()) for s in shape)
        self._step_bits = step_bits
        dims = len(shape)
        addr_bits = self.map_addr_bits_for(shape)
        super().__init__(
            {
                "op": In(Handshake.Signature()),
                "p0": In(position_layout(dims)),
                "p1": In(position_layout(dims)),
                "free": Out(1),
                "map": Out(MapPort.Signature(addr_bits)),
                "reads": Out(32),
            }
        )

    @staticmethod
    def map_addr_bits_for(shape):
        """Bits of the map address of ``shape`` (cells per axis, each axis stored at a power of
        two): the checker's ``map`` port width."""
        return sum(max(0, (s - 1).bit_length()) for s in shape) or 1

    @property
    def storage_shape(self):
        return self._storage

    def elaborate(self, platform):
        m = Module()
        dims = len(self._shape)
        sb = self._step_bits
        # p0 lies in the map and |p1 - p0| < 2**sb, so every cell index of the walk lies in
        # (-2**(sb-8), max(shape) + 2**(sb-8)): that, signed, is the datapath width.
        reach = max(self._shape) + (1 << (sb - CELL_SHIFT)) + 1
        cell_bits = reach.bit_length() + 1
        c = [Signal(signed(cell_bits), name=f"c{a}") for a in range(dims)]
        n = [Signal(sb - CELL_SHIFT + 2, name=f"n{a}") for a in range(dims)]
        d = [Signal(sb + 1, name=f"d{a}") for a in range(dims)]
        up = [Signal(name=f"up{a}") for a in range(dims)]
        b = [Signal(CELL_SHIFT + 2, name=f"b{a}") for a in range(dims)]  # <= 256, 10 bits
        pairs = [(a, q) for a in range(dims) for q in range(a + 1, dims)]
        e_bits = CELL_SHIFT + sb + 4
        E = {pq: Signal(signed(e_bits), name=f"E{pq[0]}{pq[1]}") for pq in pairs}

        # Setup values from the operands.
        for a in range(dims):
            p0, p1 = self.p0[a], self.p1[a]
            c0 = Signal(signed(cell_bits), name=f"c0_{a}")
            e0 = Signal(signed(cell_bits), name=f"e0_{a}")
            frac = p0[:CELL_SHIFT]
            diff = Signal(signed(sb + 2), name=f"diff{a}")  # exact modulo 2**(sb+2)
            cdiff = Signal(signed(cell_bits + 1), name=f"cdiff{a}")
            m.d.comb += [
                c0.eq(p0 >> CELL_SHIFT),
                e0.eq(p1 >> CELL_SHIFT),
                diff.eq(p1[: sb + 2] - p0[: sb + 2]),
                cdiff.eq(e0 - c0),
            ]
            with m.If(self.op.start & ~self.op.busy):
                m.d.sync += [
                    c[a].eq(c0),
                    n[a].eq(Mux(cdiff < 0, -cdiff, cdiff)),
                    d[a].eq(Mux(diff < 0, -diff, diff)),
                    up[a].eq(cdiff > 0),
                    b[a].eq(Mux(cdiff > 0, _CELL - frac, frac)),
                ]

        # Radix-4 shift-and-add, most significant digit first:
        # E_aq = 4 E_aq + digit(b_a) d_q - digit(b_q) d_a over the 5 digits of the 10-bit b;
        # b shifts left two bits per cycle (it is not needed after the products).
        digits = (CELL_SHIFT + 2) // 2
        bw = 2 * digits
        step = Signal(range(digits + 1))
        top = [b[a][bw - 2 : bw] for a in range(dims)]
        d3 = [Signal(sb + 3, name=f"d3_{a}") for a in range(dims)]
        for a in range(dims):
            m.d.comb += d3[a].eq(d[a] + (d[a] << 1))

        def times(digit, v, v3):
            return Mux(digit[1], Mux(digit[0], v3, v << 1), Mux(digit[0], v, 0))

        # Axis choice: the earliest boundary among axes with steps left, ties to the lowest.
        def earliest(a):
            ok = n[a] != 0
            for q in range(dims):
                if q == a:
                    continue
                if q > a:
                    ok = ok & ((n[q] == 0) | (E[(a, q)] <= 0))
                else:
                    ok = ok & ((n[q] == 0) | (E[(q, a)] > 0))
            return ok

        pick = [Signal(name=f"pick{a}") for a in range(dims)]
        taken = Const(0)
        for a in range(dims):
            m.d.comb += pick[a].eq(earliest(a) & ~taken)
            taken = taken | pick[a]
        any_step = Signal()
        m.d.comb += any_step.eq(taken)

        # The cell after this step.
        nc = [Signal(signed(cell_bits), name=f"nc{a}") for a in range(dims)]
        for a in range(dims):
            m.d.comb += nc[a].eq(Mux(pick[a], Mux(up[a], c[a] + 1, c[a] - 1), c[a]))
        inside = Const(1)
        for a in range(dims):
            inside = inside & (nc[a] >= 0) & (nc[a] < self._shape[a])
        addr_parts = []
        for a in range(dims):
            w = max(0, (self._storage[a] - 1).bit_length())
            if w:
                addr_parts.append(nc[a][:w])
        m.d.comb += self.map.addr.eq(Cat(*addr_parts) if addr_parts else 0)

        pending = Signal()  # a read was issued last cycle
        with m.FSM():
            with m.State("IDLE"):
                with m.If(self.op.start):
                    m.d.sync += [step.eq(0), self.op.done.eq(0), pending.eq(0)]
                    m.d.sync += [E[pq].eq(0) for pq in pairs]
                    m.next = "PRODUCTS" if pairs else "WALK"
            if pairs:
                with m.State("PRODUCTS"):
                    m.d.comb += self.op.busy.eq(1)
                    for a, q in pairs:
                        m.d.sync += E[(a, q)].eq(
                            (E[(a, q)] << 2)
                            + times(top[a], d[q], d3[q])
                            - times(top[q], d[a], d3[a])
                        )
                    m.d.sync += [b[a].eq(b[a] << 2) for a in range(dims)]
                    m.d.sync += step.eq(step + 1)
                    with m.If(step == digits - 1):
                        m.next = "WALK"
            with m.State("WALK"):
                m.d.comb += self.op.busy.eq(1)
                blocked = pending & self.map.data
                with m.If(pending):
                    m.d.sync += self.reads.eq(self.reads + 1)
                with m.If(blocked):
                    m.d.sync += [self.free.eq(0), self.op.done.eq(1), pending.eq(0)]
                    m.next = "IDLE"
                with m.Elif(~any_step):
                    m.d.sync += [self.free.eq(1), self.op.done.eq(1), pending.eq(0)]
                    m.next = "IDLE"
                with m.Elif(~inside):
                    m.d.sync += [self.free.eq(0), self.op.done.eq(1), pending.eq(0)]
                    m.next = "IDLE"
                with m.Else():
                    m.d.comb += self.map.en.eq(1)
                    m.d.sync += pending.eq(1)
                    for a in range(dims):
                        m.d.sync += [c[a].eq(nc[a]), n[a].eq(n[a] - pick[a])]
                    for a, q in pairs:
                        with m.If(pick[a]):
                            m.d.sync += E[(a, q)].eq(E[(a, q)] + (d[q] << CELL_SHIFT))
                        with m.If(pick[q]):
                            m.d.sync += E[(a, q)].eq(E[(a, q)] - (d[a] << CELL_SHIFT))
        return m
