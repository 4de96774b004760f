"""Tree memory with a linear nearest search, for small trees (the same operations as
:class:`~.boxtree.BoxTreeUnit`, no box lists).

The model's nearest node is exact (:mod:`hybrid_rrt.model.nearest`: the least squared distance,
ties to the lowest index), so any exact search gives the same records; the box method's lists
pay off only when a tree is large. A tree of the N = 64 system holds at most 256 nodes (about
160 at 10,000 nodes in all), and reading every node costs fewer LUTs than the box iterator,
the bound pipeline and the lists (measured in ``bench/results/core/scan/``).

Memories (``amaranth.lib.memory``):

* ``lanes`` position banks: node ``i`` in bank ``i % lanes`` at ``i // lanes``, ``coord_bits``
  per axis, in LUT RAM up to 256 nodes (a 2-D bank of 64 nodes on Map 1 is 64 x 30 bits, 40
  LUTs), else block RAM;
* the angles (a RAMB18), read as a node enters the distance pipeline and carried along with it.

A query reads one word of every bank per cycle, node 0 first, through two stages:

* **s1, the filter** (LUTs, on the top :data:`COARSE_BITS` of each coordinate): a node whose
  coarse distance on some axis exceeds ``R``, or whose sum over the axes exceeds ``R`` times
  3/2 (2-D) or 7/4 (3-D), is strictly farther than some node already read and cannot win, not
  even a tie; the others are kept. ``R`` is the least upper bound (the coarse sum of the axis
  distances, which is at least the distance) over the nodes read so far, updated a cycle later
  through a tree of compares (larger than it could be, which only keeps more);
* **s2, the pick**: the kept nodes of a word enter, one per cycle and lowest lane first (a word
  with k kept nodes holds the scan for k - 1 cycles), a 3-stage distance pipeline: differences,
  squares (DSP48E1), sum. Nodes enter in index order, so the first of least distance is the
  best: a strict compare.

So a query takes ``ceil(count / lanes)`` read cycles, one more for each extra kept node of a
word, plus 2 to 5 (5 when a node of the last read is kept).

* **insert** a state as node ``count``: 1 cycle (``done`` in it; a query may start in the next);
* **query**: as above; ``q.ready`` is high while ``ready`` is;
* **consider** a candidate (``c.index``, the highest, position from ``c.state``): during a
  query it is taken (``c.taken``) in a cycle when no kept node enters the pipeline, and the
  query ends after it; when idle it takes 4 cycles and changes only ``r.index`` and ``r.d2``
  (inserts may come between). It wins only if strictly closer; a tree node that ties a
  candidate that is the best so far wins (its index is lower);
* **clear**: 1 cycle.

``r.state`` is the state of node ``r.index`` when that node is in the tree (from the end of a
query until the next insert; a consider leaves it alone). When the candidate is the result the
caller holds its state (:class:`~hybrid_rrt.gateware.core.RrtCore` picks it when
``r.index == c.index``).
"""

from amaranth import Cat, Const, Module, Mux, Signal, signed, unsigned
from amaranth.lib import data, wiring
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..model.core import MAX_CAPACITY
from .boxtree import (
    LUTRAM_DEPTH,
    ConsiderPort,
    InsertPort,
    QueryPort,
    ResultPort,
    _check_kinematics,
    d2_bits_for,
)
from .records import bits_for
from .splitmem import BLOCK, DISTRIBUTED

__all__ = [
    "ScanTreeUnit",
    "SCAN_LANES",
    "COARSE_BITS",
    "SEARCHES",
    "SCAN_MAX_CAPACITY",
    "default_search",
]

#: Nodes read per query cycle (one position bank each).
SCAN_LANES = (1, 2, 4)
#: A core's nearest searches (:class:`~hybrid_rrt.gateware.core.RrtCore`'s ``search``).
SEARCHES = ("box", "scan")
#: Bits of a coordinate in the filter (the top bits of a position's ``coord_bits``).
COARSE_BITS = 11
#: The largest tree that :func:`default_search` scans.
SCAN_MAX_CAPACITY = 256


def default_search(capacity: int) -> str:
    """A core's nearest search for a tree of ``capacity`` nodes: "scan" up to
    :data:`SCAN_MAX_CAPACITY` (the N = 64 system's trees: about 460 fewer LUTs, one DSP48E1
    and two RAMB18 less per core, for about 8 % more cycles per node;
    ``bench/results/core/scan/``), else "box" (a scan's cycles grow with the tree)."""
    return "scan" if capacity <= SCAN_MAX_CAPACITY else "box"


class ScanTreeUnit(wiring.Component):
    """The tree memory and a linear nearest search of one core (see the module docstring).

    Parameters
    ----------
    kinematics : Kinematics
        The robot (state layout: positions and angles).
    capacity : int
        Maximum nodes.
    coord_bits : int
        Bits of a stored coordinate: every position lies in ``[0, 2**coord_bits)``.
    lanes : int
        Nodes read per cycle, 1 or 2 (one position bank each).
    samples_inside : bool
        Every query's sample lies in ``[0, 2**coord_bits)`` too, so the distances are carried
        at their exact width (as :class:`~.boxtree.BoxTreeUnit`'s). Without it a sample may lie
        up to ``2**coord_bits`` outside the nodes' range on either side.

    Members
    -------
    clear : In(1)
        Empty the tree (while ``ready``).
    ready : Out(1)
        Between operations.
    done : Out(1)
        An operation's last cycle (a pulse).
    count : Out, full : Out(1)
        Nodes in the tree, ``count == capacity``.
    ins, q, c, r
        The operations and the result, with :class:`~.boxtree.BoxTreeUnit`'s signatures.
    """

    def __init__(
        self,
        kinematics,
        *,
        capacity: int,
        coord_bits: int,
        lanes: int = 4,
        samples_inside: bool = False,
    ) -> None:
        kinematics = _check_kinematics(kinematics)
        capacity = check_int(capacity, "Capacity", lo=1, hi=MAX_CAPACITY)
        coord_bits = check_int(coord_bits, "Coordinate bits", lo=8, hi=17)
        lanes = check_int(lanes, "Lanes")
        if lanes not in SCAN_LANES:
            raise ValueError(f"Lanes must be 1, 2 or 4, not {lanes!r}")
        self._kin = kinematics
        self._capacity = capacity
        self._coord_bits = coord_bits
        self._lanes = lanes
        self._inside = bool(samples_inside)
        self._dims = kinematics.dims
        self._idx_bits = bits_for(capacity)
        d2_bits = d2_bits_for(self._dims, coord_bits, self._inside)
        super().__init__(
            {
                "clear": In(1),
                "ready": Out(1),
                "done": Out(1),
                "count": Out(self._idx_bits + 1),
                "full": Out(1),
                "ins": In(InsertPort.Signature(kinematics)),
                "q": In(QueryPort.Signature(self._dims)),
                "c": In(ConsiderPort.Signature(kinematics, self._idx_bits)),
                "r": Out(ResultPort.Signature(kinematics, self._idx_bits, d2_bits)),
            }
        )

    @property
    def capacity(self):
        return self._capacity

    @property
    def index_bits(self):
        return self._idx_bits

    @property
    def lanes(self):
        return self._lanes

    def elaborate(self, platform):
        m = Module()
        kin, ndim, L, cb = self._kin, self._dims, self._lanes, self._coord_bits
        idx_bits = self._idx_bits
        pos_fields = kin.fields[:ndim]
        angle_fields = list(kin.angle_fields)
        # a difference sample - node: both in [0, 2**cb) with samples_inside, else the sample
        # within 2**cb outside on either side
        dw = cb + 1 if self._inside else cb + 2
        mw = dw - 1  # |difference|
        # the filter's coarse coordinates: the top COARSE_BITS of a position's cb bits
        sh = max(0, cb - COARSE_BITS)
        cw = dw - sh  # a coarse difference, signed
        rw = (ndim * ((1 << (cw - 1)) + 1)).bit_length()  # a coarse bound
        r_max = (1 << rw) - 1
        d2w = len(self.r.d2)
        d2_max = (1 << d2w) - 1

        # -- memories ----------------------------------------------------------------------------
        pos_layout = data.StructLayout({f: unsigned(cb) for f in pos_fields})
        depth = -(-self._capacity // L)
        banks = []
        # small banks in LUT RAM (a 64 x 30-bit bank is 40 LUTs), larger ones in block RAM
        bank_attrs = DISTRIBUTED if self._capacity <= LUTRAM_DEPTH else {}
        for j in range(L):
            mem = Memory(shape=pos_layout, depth=depth, init=[], attrs=bank_attrs)
            m.submodules[f"pos{j}"] = mem
            banks.append((mem.read_port(), mem.write_port()))
        ang_rd = ang_wr = None
        if angle_fields:
            ang_layout = data.StructLayout({f: signed(16) for f in angle_fields})
            # read as a node enters the distance pipeline, its angles ride along with it
            m.submodules.ang = ang = Memory(
                shape=ang_layout, depth=self._capacity, init=[], attrs=BLOCK
            )
            ang_rd = ang.read_port()
            ang_wr = ang.write_port()

        lb = L.bit_length() - 1

        def bank_of(index):
            return index[:lb] if L > 1 else Const(0)

        def addr_of(index):
            return index[lb:]

        # -- tree state and insert -------------------------------------------------------------
        count = Signal(idx_bits + 1)
        m.d.comb += [self.count.eq(count), self.full.eq(count == self._capacity)]

        # -- query state ---------------------------------------------------------------------
        sample = [Signal(signed(dw), name=f"sample{a}") for a in range(ndim)]
        scan_addr = Signal(range(depth + 1))
        scanning = Signal()  # reads are being issued
        s1_valid = Signal(L)  # the banks' outputs hold nodes of this query
        s1_base = Signal(idx_bits + 1)  # the index of lane 0's node in them
        s2_keep = Signal(L)  # s2: the nodes of s1 the filter kept, one cycle later
        s2_base = Signal(idx_bits + 1)
        s2_words = [Signal(pos_layout, name=f"s2_word{j}") for j in range(L)]
        sent = Signal(L)  # lanes of s2 already passed on
        R = Signal(rw, init=r_max)  # the least coarse bound of the nodes read (see below)
        R_sum = Signal(rw + 1, init=(1 << (rw + 1)) - 1)  # the bound of a node's sum(m)
        best_d2 = Signal(d2w, init=d2_max)
        best_idx = Signal(idx_bits)
        best_cand = Signal()  # the best so far is the candidate
        best_pos = Signal(pos_layout)
        cand_sent = Signal()  # the query's candidate has been taken

        # -- the filter of each lane, on coarse coordinates ------------------------------------
        # With D = (sample >> sh) - (node >> sh) on an axis, the node's distance on it lies
        # strictly between (|D| - 1) << sh and (|D| + 1) << sh. The filter takes |D| as
        # m = D XOR its sign (|D|, or |D| - 1 when D < 0), so sum(m + 2) << sh bounds a node's
        # distance from above and R, the least such sum so far, the best's; a node with an
        # m above R on some axis is at least (m - 1) << sh >= R << sh away: strictly farther
        # than the best, it cannot win, not even a tie. The others are kept.
        def coarse(value, width, name):
            sig = Signal(signed(width), name=name)
            m.d.comb += sig.eq(value[sh:])
            return sig

        s_c = [coarse(sample[a], cw, f"s_c{a}") for a in range(ndim)]
        keeps, msums = [], []
        for j, (rd, _) in enumerate(banks):
            mags = []
            for a, f in enumerate(pos_fields):
                d = Signal(signed(cw), name=f"dc{j}_{a}")
                mag = Signal(cw - 1, name=f"mc{j}_{a}")
                m.d.comb += [
                    d.eq(s_c[a] - getattr(rd.data, f)[sh:]),
                    mag.eq(d[: cw - 1] ^ d[-1].replicate(cw - 1)),
                ]
                mags.append(mag)
            keep = Signal(name=f"keep{j}")
            msum = Signal(rw, name=f"msum{j}")
            m.d.comb += [
                msum.eq(sum(mags)),
                keep.eq(s1_valid[j] & Cat(*(x <= R for x in mags), msum <= R_sum).all()),
            ]
            keeps.append(keep)
            msums.append(msum)
        # R, pipelined (a step behind only makes it larger than it could be, which keeps more):
        # the lanes' bounds go to s2 with their nodes, and a tree of compares takes the least
        # of them and R. R_sum is R's bound on sum(m), a cycle later: a node whose sum(m - 1)
        # reaches R times 3/2 (2-D) or 7/4 (3-D), rounded up, is farther than R << sh too (the
        # sum of the axis distances is at most sqrt(ndim) times the distance)
        s2_l1 = [Signal(rw, name=f"s2_l1_{j}") for j in range(L)]
        s2_valid = Signal(L)
        level = [Mux(s2_valid[j], s2_l1[j], r_max) for j in range(L)] + [R]
        while len(level) > 1:
            pairs = [level[i : i + 2] for i in range(0, len(level), 2)]
            level = [p[0] if len(p) == 1 else Mux(p[1] < p[0], p[1], p[0]) for p in pairs]
        log = 1 if ndim == 2 else 2
        times = (R << 1) + R if ndim == 2 else (R << 3) - R
        m.d.sync += [
            R.eq(level[0]),
            R_sum.eq((times + (1 << log) - 1)[log:] + ndim - 1),
        ]

        # -- s2: pick one kept node (lowest lane first) or the candidate ---------------------
        fire = Signal()
        pick = Signal(range(max(2, L)))
        kept = Signal(L)
        m.d.comb += [kept.eq(s2_keep & ~sent), fire.eq(kept.any())]
        for j in reversed(range(L)):  # the lowest kept lane
            with m.If(kept[j]):
                m.d.comb += pick.eq(j)
        hold = Signal()  # more than one kept node: the others (and s1, and the reads) wait
        m.d.comb += hold.eq((kept & (kept - 1)).any())
        with m.If(~hold):
            m.d.sync += [
                s2_keep.eq(Cat(*keeps)),
                s2_valid.eq(s1_valid),
                s2_base.eq(s1_base),
                sent.eq(0),
            ]
            m.d.sync += [s2_l1[j].eq(msums[j] + 2 * ndim) for j in range(L)]
            m.d.sync += [s2_words[j].eq(rd.data) for j, (rd, _) in enumerate(banks)]
        with m.Else():
            m.d.sync += sent.eq(sent | Cat(*((pick == j) for j in range(L))))

        cand_go = Signal()  # the candidate enters the pipeline this cycle
        issue = Signal()  # a read of every bank at issue_addr
        issue_addr = Signal(range(depth + 1))
        m.d.comb += issue_addr.eq(Mux(scanning, scan_addr, 0))

        # E0: the picked node (or the candidate) and its differences, the squarers' inputs
        e_pos = Signal(pos_layout)
        e_idx = Signal(idx_bits)
        m.d.comb += [e_pos.eq(s2_words[0]), e_idx.eq(s2_base)]
        for j in range(1, L):
            with m.If(pick == j):
                m.d.comb += [e_pos.eq(s2_words[j]), e_idx.eq(s2_base + j)]
        with m.If(~fire):
            m.d.comb += e_idx.eq(self.c.index)
            m.d.comb += [e_pos[f].eq(getattr(self.c.state, f)) for f in pos_fields]
        e0_valid, e0_cand = Signal(), Signal()
        e0_idx = Signal(idx_bits)
        e0_d = [Signal(signed(dw), name=f"e0_d{a}") for a in range(ndim)]
        e0_pos = Signal(pos_layout)
        m.d.sync += [
            e0_valid.eq(fire | cand_go),
            e0_cand.eq(~fire & cand_go),
            e0_idx.eq(e_idx),
            e0_pos.eq(e_pos),
        ]
        m.d.sync += [e0_d[a].eq(sample[a] - e_pos[f]) for a, f in enumerate(pos_fields)]

        # E1: squares (DSP48E1) and the sum of the axis distances
        e1_valid, e1_cand = Signal(), Signal()
        e1_idx = Signal(idx_bits)
        e1_sq = [Signal(2 * mw, name=f"e1_sq{a}") for a in range(ndim)]
        e1_pos = Signal(pos_layout)
        if ang_rd is not None:
            e1_ang, e2_ang, best_ang = (
                Signal(ang_layout, name=n) for n in ("e1_ang", "e2_ang", "best_ang")
            )
            m.d.comb += ang_rd.addr.eq(e_idx)
            m.d.sync += [e1_ang.eq(ang_rd.data), e2_ang.eq(e1_ang)]
        m.d.sync += [
            e1_valid.eq(e0_valid),
            e1_cand.eq(e0_cand),
            e1_idx.eq(e0_idx),
            e1_pos.eq(e0_pos),
        ]
        m.d.sync += [e1_sq[a].eq(e0_d[a] * e0_d[a]) for a in range(ndim)]

        # E2: the squared distance
        e2_valid, e2_cand = Signal(), Signal()
        e2_idx = Signal(idx_bits)
        e2_d2 = Signal(d2w)
        e2_pos = Signal(pos_layout)
        m.d.sync += [
            e2_valid.eq(e1_valid),
            e2_cand.eq(e1_cand),
            e2_idx.eq(e1_idx),
            e2_pos.eq(e1_pos),
            e2_d2.eq(sum(e1_sq)),
        ]
        # the compare: strict, but a tree node that ties the candidate wins
        better = Signal()
        m.d.comb += better.eq(
            e2_valid & ((e2_d2 < best_d2) | ((e2_d2 == best_d2) & best_cand & ~e2_cand))
        )
        behind = Signal()  # nodes behind the pipeline's last stage (which updates as it ends)
        m.d.comb += behind.eq(e0_valid | e1_valid)

        # -- the result ------------------------------------------------------------------------
        m.d.comb += [self.r.index.eq(best_idx), self.r.d2.eq(best_d2)]
        m.d.comb += [getattr(self.r.state, f).eq(best_pos[f]) for f in pos_fields]
        if ang_rd is not None:
            m.d.comb += [getattr(self.r.state, f).eq(best_ang[f]) for f in angle_fields]

        # -- memory ports ------------------------------------------------------------------------
        ins_bank = bank_of(count)
        for rd, wr in banks:
            m.d.comb += [
                rd.addr.eq(issue_addr),
                rd.en.eq(issue),
                wr.addr.eq(addr_of(count)),
                wr.data.eq(Cat(*(getattr(self.ins.state, f)[:cb] for f in pos_fields))),
            ]
        if ang_wr is not None:
            m.d.comb += [
                ang_wr.addr.eq(count),
                ang_wr.data.eq(Cat(*(getattr(self.ins.state, f) for f in angle_fields))),
            ]

        # -- control -----------------------------------------------------------------------------
        with m.FSM(name="scan"):
            with m.State("IDLE"):
                m.d.comb += [self.ready.eq(1), self.q.ready.eq(1)]
                with m.If(self.clear):
                    m.d.sync += count.eq(0)
                    m.d.comb += self.done.eq(1)
                with m.Elif(self.ins.start):
                    for j, (_, wr) in enumerate(banks):
                        m.d.comb += wr.en.eq(ins_bank == j)
                    if ang_wr is not None:
                        m.d.comb += ang_wr.en.eq(1)
                    m.d.sync += count.eq(count + 1)
                    m.d.comb += self.done.eq(1)
                with m.Elif(self.q.start):
                    m.d.sync += [sample[a].eq(self.q.sample[a][:dw]) for a in range(ndim)]
                    m.d.sync += [
                        R.eq(r_max),
                        R_sum.eq(R_sum.init),
                        best_d2.eq(d2_max),
                        best_idx.eq(0),
                        best_cand.eq(0),
                        cand_sent.eq(0),
                    ]
                    m.d.comb += issue.eq(count != 0)
                    m.next = "QUERY"
                with m.Elif(self.c.start):
                    m.d.comb += [cand_go.eq(1), self.c.taken.eq(1)]
                    m.next = "CONSIDER"
            with m.State("QUERY"):
                # the candidate: in a cycle without a kept node
                with m.If(self.c.start & ~cand_sent & ~fire):
                    m.d.comb += [cand_go.eq(1), self.c.taken.eq(1)]
                    m.d.sync += cand_sent.eq(1)
                with m.If(~scanning & ~s1_valid.any() & ~fire & ~behind & ~cand_go):  # all used up
                    m.d.comb += self.done.eq(1)
                    m.next = "IDLE"
            with m.State("CONSIDER"):
                with m.If(e2_valid):
                    m.d.comb += self.done.eq(1)
                    m.next = "IDLE"

        # the scan: reads issued (the first in the query's start cycle), the banks' outputs
        # are s1 one cycle later; s1 holds while two of its nodes are kept
        with m.If(scanning & ~hold):
            m.d.comb += issue.eq(1)
        with m.If(issue):
            base = issue_addr * L
            m.d.sync += [
                scan_addr.eq(issue_addr + 1),
                scanning.eq(base + L < count),
                s1_base.eq(base),
                s1_valid.eq(Cat(*((base + j) < count for j in range(L)))),
            ]
        with m.Elif(~hold):
            m.d.sync += s1_valid.eq(0)

        with m.If(better):
            m.d.sync += [best_d2.eq(e2_d2), best_idx.eq(e2_idx), best_cand.eq(e2_cand)]
            with m.If(~e2_cand):
                m.d.sync += best_pos.eq(e2_pos)
                if ang_rd is not None:
                    m.d.sync += best_ang.eq(e2_ang)
        return m
