"""Tree memory with per-box lists and the box-method nearest search (gateware of
:mod:`hybrid_rrt.model.nearest`).

Memories (``amaranth.lib.memory``):

* ``node_mem`` (``capacity`` words): a node's position (``coord_bits`` per axis, unsigned: nodes
  always lie inside the map) in block RAM and its angles in LUT RAM (a
  :class:`~.splitmem.SplitMemory`: a 2-D differential core at the N = 64 tree size keeps its
  positions in one RAMB18);
* ``next_mem`` (``capacity`` words, LUT RAM): the next node in the same box (a valid bit and an
  index);
* ``head_mem`` (one word per box of the finest grid): the newest node of each box, tagged with
  the grid level it was written at, so a rebuild at a finer level needs no clearing (entries of
  other levels read as empty). Coarser levels address a subset of the finest layout.

Operations (one at a time; ``ready`` is high between them):

* **insert** a state as node ``count``: 2 cycles, then a *rebuild* when the tree reaches the
  next level's size (3 cycles per node, as the model's ``rebuild_reads`` count). ``q.ready``
  is high when a query may start: between operations, and in an insert's second cycle when it
  needs no rebuild (the query then sees the new node);
* **query** a sample: the search of the model, ring by ring. Within a ring a bound pipeline
  (box iterator, gaps, one DSP48E1 squaring the largest gap, compare with the best at ring start)
  feeds the addresses of boxes not skipped through a small FIFO to the list walker, which reads
  one head or one node per cycle; a 3-stage pipeline (differences, DSP48E1 squares, sum) updates
  the best. The centre box's head is read as the query starts; the iterator starts on ring 1 at
  once and runs a ring ahead, and the ring bounds are squared on the bound pipeline's DSP as
  the iterator starts a ring, so the stop test at a ring's end waits only for the distance
  pipeline. Boxes of the next ring whose bound already exceeds the best are discarded while
  the walker finishes its ring (the best only decreases). Reads equal the model's exactly
  (tests compare them);
* **consider** a candidate node (``c.index``, position from ``c.state``; no memory read) for
  the query's sample through the distance pipeline with the same tie rule: a core that searched
  for the next sample while the previous one was still being extended adds the node that
  extension produced, which makes the result exactly the search over the grown tree. When idle
  after a query it takes 4 cycles (inserts may come between: they leave the result alone).
  During a query (``c.taken`` answers ``c.start`` in the cycle it is accepted) the candidate
  enters the distance pipeline in the first cycle no list node does, and the query ends only
  after it: the result is the minimum over the query's nodes and the candidate, the skip and
  stop tests stay exact (a better best only prunes boxes that cannot win), only the read
  counts then differ from a search without the candidate. ``c.index`` and ``c.state`` must be
  held until the query ends. ``r.index`` and ``r.d2`` then include the candidate; ``r.state``
  is the state of the best node *in the tree* (the caller holds the candidate's state and
  picks it when ``r.index == c.index``);
* **clear**: empties the tree (one cycle per head entry).
"""

from amaranth import Array, Cat, Const, Module, Mux, ResetInserter, Signal, signed, unsigned
from amaranth.lib import data, wiring
from amaranth.lib.fifo import SyncFIFO
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..model.core import MAX_CAPACITY
from ..model.kinematics import Kinematics
from ..model.nearest import BoxGrid
from .records import bits_for, position_layout, state_layout
from .splitmem import DISTRIBUTED, SplitMemory

__all__ = ["BoxTreeUnit", "InsertPort", "QueryPort", "ConsiderPort", "ResultPort"]

_FIFO_DEPTH = 8
#: The deepest tree whose angles and list links live in LUT RAM (deeper ones: block RAM).
LUTRAM_DEPTH = 256
_FIFO_SLACK = 4  # boxes that can be in flight in the bound pipeline


def _log2(n):
    return n.bit_length() - 1


def d2_bits_for(ndim, coord_bits, samples_inside):
    """Width of a squared distance between a node and a sample: exact when the samples lie in
    ``[0, 2**coord_bits)`` as the nodes do, else ``2 * coord_bits + 4`` (a sample up to
    ``2**coord_bits`` outside on either side)."""
    if samples_inside:
        return (ndim * ((1 << coord_bits) - 1) ** 2).bit_length()
    return 2 * (coord_bits + 1) + 2


def _check_kinematics(kinematics):
    if not isinstance(kinematics, Kinematics):
        raise TypeError(f"Kinematics must be a Kinematics, not {kinematics!r}")
    return kinematics


class _TreeSignature(wiring.Signature):
    """A port group of :class:`BoxTreeUnit`: equal when of the same class and parameters."""

    _kind = ""

    def __init__(self, params, members):
        self._params = params
        super().__init__(members)

    def __eq__(self, other):
        return type(other) is type(self) and other._params == self._params

    def __hash__(self):
        return hash((type(self), tuple(self._params.values())))

    def __repr__(self):
        args = ", ".join(f"{k}={v!r}" for k, v in self._params.items())
        return f"{self._kind}.Signature({args})"


class InsertPort:
    """The insert operation of a :class:`BoxTreeUnit` (see :class:`InsertPort.Signature`)."""

    class Signature(_TreeSignature):
        """Insert a state as the next node, seen from the requester: ``start`` (a pulse while
        the tree is ``ready``) and ``state`` (held until the tree's ``done``) out.

        Parameters
        ----------
        kinematics : Kinematics
            The state layout (:func:`~.records.state_layout`).
        """

        _kind = "InsertPort"

        def __init__(self, kinematics):
            kinematics = _check_kinematics(kinematics)
            super().__init__(
                {"kinematics": kinematics},
                {"start": Out(1), "state": Out(state_layout(kinematics))},
            )

        @property
        def kinematics(self):
            return self._params["kinematics"]


class QueryPort:
    """The query operation of a :class:`BoxTreeUnit` (see :class:`QueryPort.Signature`)."""

    class Signature(_TreeSignature):
        """Query the nearest node to a sample, seen from the requester: ``start`` and
        ``sample`` (taken at ``start``) out, ``ready`` in: a query may start (between
        operations, and in an insert's last cycle when it needs no rebuild).

        Parameters
        ----------
        dims : int
            2 or 3 (:func:`~.records.position_layout`).
        """

        _kind = "QueryPort"

        def __init__(self, dims):
            dims = check_int(dims, "Dims")
            if dims not in (2, 3):
                raise ValueError(f"Dims must be 2 or 3, not {dims!r}")
            super().__init__(
                {"dims": dims},
                {"start": Out(1), "sample": Out(position_layout(dims)), "ready": In(1)},
            )

        @property
        def dims(self):
            return self._params["dims"]


class ConsiderPort:
    """The consider operation of a :class:`BoxTreeUnit` (see :class:`ConsiderPort.Signature`)."""

    class Signature(_TreeSignature):
        """Consider a candidate node for the query's sample, seen from the requester:
        ``start``, the candidate's ``index`` and ``state`` (held until the query or the
        consider ends) out, ``taken`` in (high in the cycle the ``start`` is accepted).

        Parameters
        ----------
        kinematics : Kinematics
            The state layout.
        index_bits : int
            Width of a node index (positive).
        """

        _kind = "ConsiderPort"

        def __init__(self, kinematics, index_bits):
            kinematics = _check_kinematics(kinematics)
            index_bits = check_int(index_bits, "Index bits", lo=1)
            super().__init__(
                {"kinematics": kinematics, "index_bits": index_bits},
                {
                    "start": Out(1),
                    "index": Out(index_bits),
                    "state": Out(state_layout(kinematics)),
                    "taken": In(1),
                },
            )

        @property
        def kinematics(self):
            return self._params["kinematics"]

        @property
        def index_bits(self):
            return self._params["index_bits"]


class ResultPort:
    """The result of a :class:`BoxTreeUnit`'s query (see :class:`ResultPort.Signature`)."""

    class Signature(_TreeSignature):
        """The nearest node, seen from the tree (all members out): its ``index``, its squared
        distance ``d2`` and its ``state`` (the state of the best node *in the tree*: a
        considered candidate's state is the requester's).

        Parameters
        ----------
        kinematics : Kinematics
            The state layout.
        index_bits, d2_bits : int
            Widths of the index and the squared distance (positive).
        """

        _kind = "ResultPort"

        def __init__(self, kinematics, index_bits, d2_bits):
            kinematics = _check_kinematics(kinematics)
            index_bits = check_int(index_bits, "Index bits", lo=1)
            d2_bits = check_int(d2_bits, "Distance bits", lo=1)
            super().__init__(
                {"kinematics": kinematics, "index_bits": index_bits, "d2_bits": d2_bits},
                {
                    "index": Out(index_bits),
                    "state": Out(state_layout(kinematics)),
                    "d2": Out(d2_bits),
                },
            )

        @property
        def kinematics(self):
            return self._params["kinematics"]

        @property
        def index_bits(self):
            return self._params["index_bits"]

        @property
        def d2_bits(self):
            return self._params["d2_bits"]


class BoxTreeUnit(wiring.Component):
    """The tree memory and nearest search of one core.

    Parameters
    ----------
    kinematics : Kinematics
        The robot (state layout: positions and angles).
    boxes : BoxGrid
        The finest box grid (elaboration constant).
    capacity : int
        Maximum nodes.
    coord_bits : int
        Bits of a stored coordinate: every position lies in ``[0, 2**coord_bits)``.
    instrument : bool
        Count boxes considered, box reads, node reads, rings and rebuilt nodes (the counter
        outputs read 0 without it). The tests compare them with the model.
    samples_inside : bool
        Every query's sample lies in ``[0, 2**coord_bits)`` too (the core's sampler), so a
        node's squared distance is below ``ndim * 2**(2 * coord_bits)``: the distances, the
        best and ``r.d2`` are carried at that exact width and the squared bounds saturated
        just above it (every compare and result as at the full width). Without it a sample may
        lie up to ``2**coord_bits`` outside the nodes' range on either side (the results stay
        exact) and ``r.d2`` is ``2 * coord_bits + 4`` bits wide.
    origin : str
        ``"built-in"`` (default): ``boxes.origin`` is a constant of the logic. ``"port"``: it
        is the ``origin`` input instead (``boxes.origin`` is ignored), so that the trees of
        cores in other regions are one design (a simulation converts and compiles it once,
        :mod:`hybrid_rrt.sim.hdl`).

    Members
    -------
    origin : In(origin_layout) (only with ``origin="port"``)
        The box grid's origin, raw, per axis; held while the tree holds nodes.
    clear : In(1)
        Empty the tree (while ``ready``).
    ready : Out(1)
        Between operations: an operation may start.
    done : Out(1)
        The operation's last cycle (a pulse).
    count : Out, full : Out(1), level : Out
        Nodes in the tree, ``count == capacity``, the grid level of the box lists.
    ins : In(InsertPort.Signature(kinematics))
    q : In(QueryPort.Signature(dims))
    c : In(ConsiderPort.Signature(kinematics, index_bits))
    r : Out(ResultPort.Signature(kinematics, index_bits, d2_bits))
        The operations (one at a time, see the module docstring) and the result.
        ``r.state`` holds the nearest node's state from the end of a query until the next
        insert (a consider leaves it alone).
    considered, box_reads, node_reads, rings, rebuild_nodes : Out(32)
        The instrumented counters.
    """

    def __init__(
        self,
        kinematics: Kinematics,
        *,
        boxes: BoxGrid,
        capacity: int,
        coord_bits: int,
        instrument: bool = True,
        samples_inside: bool = False,
        origin: str = "built-in",
    ) -> None:
        if not isinstance(boxes, BoxGrid) or boxes.ndim != kinematics.dims:
            raise ValueError(f"Boxes must be a {kinematics.dims}-D BoxGrid, not {boxes!r}")
        if origin not in ("built-in", "port"):
            raise ValueError(f"Origin must be built-in or port, not {origin!r}")
        capacity = check_int(capacity, "Capacity", lo=1, hi=MAX_CAPACITY)
        coord_bits = check_int(coord_bits, "Coordinate bits", lo=8, hi=17)
        self._kin = kinematics
        self._boxes = boxes
        self._capacity = capacity
        self._coord_bits = coord_bits
        self._instrument = bool(instrument)
        self._inside = bool(samples_inside)
        self._dims = kinematics.dims
        self._idx_bits = bits_for(capacity)
        self._levels = boxes.max_level + 1
        self._tag_bits = bits_for(self._levels)
        ndim = self._dims
        # the largest squared distance between two points of [0, 2**cb) per axis
        self._d2_max = ndim * ((1 << coord_bits) - 1) ** 2
        d2_bits = d2_bits_for(ndim, coord_bits, self._inside)
        self._origin_port = origin == "port"
        origin_member = {"origin": In(self.origin_layout)} if self._origin_port else {}
        super().__init__(
            {
                **origin_member,
                "clear": In(1),
                "ready": Out(1),
                "done": Out(1),
                "count": Out(self._idx_bits + 1),
                "full": Out(1),
                "level": Out(self._tag_bits),
                "ins": In(InsertPort.Signature(kinematics)),
                "q": In(QueryPort.Signature(ndim)),
                "c": In(ConsiderPort.Signature(kinematics, self._idx_bits)),
                "r": Out(ResultPort.Signature(kinematics, self._idx_bits, d2_bits)),
                "considered": Out(32),
                "box_reads": Out(32),
                "node_reads": Out(32),
                "rings": Out(32),
                "rebuild_nodes": Out(32),
            }
        )

    @property
    def capacity(self):
        return self._capacity

    @property
    def index_bits(self):
        return self._idx_bits

    @property
    def origin_layout(self):
        """The ``origin`` port's layout (``origin="port"``): the box grid's origin per axis,
        at the width of the relative coordinates it is subtracted from."""
        return data.ArrayLayout(signed(self._coord_bits + 3), self._dims)

    @property
    def word_layout(self):
        fields = {}
        for f in self._kin.fields:
            fields[f] = signed(16) if f in self._kin.angle_fields else unsigned(self._coord_bits)
        return data.StructLayout(fields)

    def elaborate(self, platform):
        m = Module()
        s = _Parts()
        self._constants(s)
        self._memories(m, s)
        self._tree_state(m, s)
        self._level_constants(m, s)
        self._box_of(m, s)
        self._query_state(m, s)
        self._ring_iterator(m, s)
        self._bound_pipeline(m, s)
        self._list_walker(m, s)
        self._distance_pipeline(m, s)
        self._result(m, s)
        self._counters(m, s)
        self._memory_ports(m, s)
        self._consider_during_query(m, s)
        self._ring_done(m, s)
        self._stop_test(m, s)
        self._control(m, s)
        return m

    # The parts of the elaboration, in the order they add their statements (the order fixes
    # the emitted Verilog). Each part reads what earlier parts put into `s` and adds its own
    # signals there; the control FSM (:meth:`_control`) drives them.

    def _constants(self, s):
        """Elaboration constants: widths, the finest box grid's shape and address layout."""
        kin = self._kin
        ndim = self._dims
        grid = self._boxes
        g0 = grid.dims
        addr_shift = [0]
        for gd in g0[:-1]:
            addr_shift.append(addr_shift[-1] + _log2(gd))
        # Box coordinates are sized to the finest grid: axis a has g0[a] boxes, and the ring
        # radius never exceeds the largest axis' last box (the search stops when no side of
        # the ring is bounded).
        bw = [max(1, _log2(gd)) for gd in g0]
        cb_bits = self._coord_bits
        s.add(
            kin=kin,
            ndim=ndim,
            grid=grid,
            cb_bits=cb_bits,
            idx_bits=self._idx_bits,
            tag_bits=self._tag_bits,
            L=self._levels - 1,
            pos_fields=kin.fields[:ndim],
            g0=g0,
            addr_shift=addr_shift,
            n_boxes=grid.count,
            bw=bw,
            rw=max(bw),
            # Relative coordinates (p - origin) and box edges stay within +-2**(cb+1): the
            # map, and a power-of-two box grid over a region of it.
            pw=cb_bits + 3,  # origin_layout's width
            ew=cb_bits + 2,
            sq_bits=self._sq_bits(cb_bits),
        )

    def _sq_bits(self, cb_bits):
        """Width of a gap or ring bound at the squaring DSP (larger ones saturate): without
        ``samples_inside`` every gap and bound below 2**(cb+2); with it the least ``k`` whose
        saturated square ``(2**k - 1)**2`` still exceeds every node distance, so a bound that
        saturates compares as its exact square does (above every best)."""
        if not self._inside:
            return cb_bits + 2
        k = 1
        while ((1 << k) - 1) ** 2 <= self._d2_max:
            k += 1
        return k

    def _memories(self, m, s):
        """``node_mem``, ``next_mem`` and ``head_mem`` and their ports."""
        idx_bits, tag_bits, kin, n_boxes = s.idx_bits, s.tag_bits, s.kin, s.n_boxes
        word = self.word_layout
        ptr = data.StructLayout({"idx": unsigned(idx_bits), "valid": unsigned(1)})
        head = data.StructLayout({"ptr": ptr, "tag": unsigned(tag_bits)})
        # Up to LUTRAM_DEPTH nodes: positions in block RAM, angles and links in LUT RAM. The
        # 2-D node word's 30 position bits fit one RAMB18 (positions and angle together, 46
        # bits, needed a RAMB36), the heads take the core's second RAMB18. Measured on the
        # N = 64 core (Yosys): 1 RAMB18 + 1 RAMB36 and 3,158 LUT before, 2 RAMB18 and 3,289
        # LUT with the split; heads in LUT RAM as well would be 1 RAMB18 and 3,403 LUT, and
        # LUTs are the scarcer resource. Deeper trees keep the whole word and the links in
        # block RAM: LUT RAM costs a LUT per bit and 64 words, so the angles and links of 1,024
        # nodes (the N = 16 tree) would take about 430 LUT for one RAMB18 saved.
        lutram = self._capacity <= LUTRAM_DEPTH
        m.submodules.node_mem = node_mem = SplitMemory(
            word, self._capacity, distributed=kin.angle_fields if lutram else ()
        )
        m.submodules.next_mem = next_mem = Memory(
            shape=ptr, depth=self._capacity, init=[], attrs=DISTRIBUTED if lutram else {}
        )
        m.submodules.head_mem = head_mem = Memory(shape=head, depth=n_boxes, init=[])
        # The ports' signals are named after the variables they are assigned to.
        next_rd = next_mem.read_port()
        head_rd = head_mem.read_port()
        next_wr = next_mem.write_port()
        head_wr = head_mem.write_port()
        s.add(
            word=word,
            ptr=ptr,
            head=head,
            node_rd=node_mem.read,
            next_rd=next_rd,
            head_rd=head_rd,
            node_wr=node_mem.write,
            next_wr=next_wr,
            head_wr=head_wr,
        )

    def _tree_state(self, m, s):
        """The node count and the grid level, and the outputs that show them."""
        count = Signal(s.idx_bits + 1)
        level = Signal(s.tag_bits, init=s.L)
        m.d.comb += [
            self.count.eq(count),
            self.level.eq(level),
            self.full.eq(count == self._capacity),
        ]
        s.add(count=count, level=level)

    def _level_constants(self, m, s):
        """Per-level constants, indexed by ``level``: the last box of each axis (``dim_max``)
        and its lo edge (``max_lo``), the box size ``B`` and the mask of a box's lo edge."""
        ndim, g0, bw, ew, grid, level = s.ndim, s.g0, s.bw, s.ew, s.grid, s.level

        def level_table(fn, shape):
            return Array(Const(fn(j), shape) for j in range(s.L + 1))

        dim_max = []
        max_lo = []
        for a in range(ndim):
            dmax = Signal(bw[a], name=f"dim_max{a}")
            mlo = Signal(ew, name=f"max_lo{a}")
            m.d.comb += [
                dmax.eq(level_table(lambda j, a=a: max(1, g0[a] >> j) - 1, unsigned(bw[a]))[level]),
                mlo.eq(
                    level_table(
                        lambda j, a=a: (max(1, g0[a] >> j) - 1) << (grid.shift + j), unsigned(ew)
                    )[level]
                ),
            ]
            dim_max.append(dmax)
            max_lo.append(mlo)
        B = Signal(ew)
        lo_mask = Signal(ew)
        m.d.comb += [
            B.eq(level_table(lambda j: 1 << (grid.shift + j), unsigned(ew))[level]),
            lo_mask.eq(
                level_table(
                    lambda j: ~((1 << (grid.shift + j)) - 1) & ((1 << ew) - 1), unsigned(ew)
                )[level]
            ),
        ]
        s.add(dim_max=dim_max, max_lo=max_lo, B=B, lo_mask=lo_mask)

    def _box_of(self, m, s):
        """box_of, one shared combinational unit: rel = p - origin; box = clamp(rel >> shift_j);
        lo edge = box << shift_j; the box's head address. Its input ``bo_in`` is chosen by
        :meth:`_memory_ports`."""
        ndim, pw, bw, ew, grid, level = s.ndim, s.pw, s.bw, s.ew, s.grid, s.level
        dim_max, max_lo, lo_mask, n_boxes = s.dim_max, s.max_lo, s.lo_mask, s.n_boxes
        bo_in = Signal(position_layout(ndim))
        bo_rel = [Signal(signed(pw), name=f"bo_rel{a}") for a in range(ndim)]
        bo_box = [Signal(bw[a], name=f"bo_box{a}") for a in range(ndim)]
        bo_lo = [Signal(ew, name=f"bo_lo{a}") for a in range(ndim)]
        bo_addr = Signal(range(n_boxes) if n_boxes > 1 else 1)
        shifted = []
        bo_left, bo_right = [], []
        for a in range(ndim):
            # q = rel >> (shift + level) needs only rel's bits above shift; q > dim_max is
            # tested (for q >= 0) as "a bit above the box bits, or the box bits > dim_max"
            # (no compare as wide as q).
            q = Signal(signed(max(1, pw - grid.shift)), name=f"bo_q{a}")
            m.d.comb += [
                bo_rel[a].eq(
                    bo_in[a][:pw].as_signed()
                    - (self.origin[a] if self._origin_port else grid.origin[a])
                ),
                q.eq(bo_rel[a][grid.shift :].as_signed() >> level),
            ]
            left_of = Signal(name=f"bo_left{a}")
            right_of = Signal(name=f"bo_right{a}")
            m.d.comb += [
                left_of.eq(q < 0),
                right_of.eq(~left_of & ((q[bw[a] : -1] != 0) | (q[: bw[a]] > dim_max[a]))),
            ]
            m.d.comb += [
                bo_box[a].eq(Mux(left_of, 0, Mux(right_of, dim_max[a], q))),
                bo_lo[a].eq(Mux(left_of, 0, Mux(right_of, max_lo[a], bo_rel[a] & lo_mask))),
            ]
            bo_left.append(left_of)
            bo_right.append(right_of)
            shifted.append(bo_box[a] << s.addr_shift[a])
        addr_sum = shifted[0]
        for sh in shifted[1:]:
            addr_sum = addr_sum | sh
        m.d.comb += bo_addr.eq(addr_sum)
        s.add(
            bo_in=bo_in,
            bo_rel=bo_rel,
            bo_box=bo_box,
            bo_lo=bo_lo,
            bo_addr=bo_addr,
            bo_left=bo_left,
            bo_right=bo_right,
        )

    @staticmethod
    def _level_for(s, n):
        """The finest level with at most max(n, 1) boxes (a priority over constants)."""
        lvl = Const(s.L, s.tag_bits)
        for j in range(s.L, -1, -1):
            c = 1
            for gd in s.g0:
                c *= max(1, gd >> j)
            lvl = Mux(n >= c, j, lvl)
        return lvl

    def _query_state(self, m, s):
        """A query's registers: the sample, its box and offset, the ring radius ``r`` (and
        ``r * B``), the best so far and at the ring's start, the ring's extent per axis."""
        ndim, pw, bw, ew, rw = s.ndim, s.pw, s.bw, s.ew, s.rw
        sample = Signal(position_layout(ndim))
        rel = [Signal(signed(pw), name=f"rel{a}") for a in range(ndim)]
        cbox = [Signal(bw[a], name=f"cbox{a}") for a in range(ndim)]
        clo = [Signal(ew, name=f"clo{a}") for a in range(ndim)]
        r = Signal(rw)
        rB = Signal(ew + 1)  # r * B
        best_valid = Signal()
        best_d2 = Signal(len(self.r.d2))
        best_idx = Signal(s.idx_bits)
        ring_best_valid = Signal()
        ring_best = Signal(len(self.r.d2))

        # Ring extent per axis (in-grid box range and the lo edge of its first box).
        rlo = [Signal(signed(rw + 1), name=f"rlo{a}") for a in range(ndim)]  # cbox - r
        rhi = [Signal(signed(rw + 2), name=f"rhi{a}") for a in range(ndim)]  # cbox + r
        # registers, stepped with r (set at a query's start, moved at each r + 1): the stop
        # test's bound starts from them, not from a subtraction
        # and whether the ring has a box below / above it in the grid (rlo > 0, rhi < max)
        lo_open = [Signal(name=f"lo_open{a}") for a in range(ndim)]
        hi_open = [Signal(name=f"hi_open{a}") for a in range(ndim)]
        s.add(
            sample=sample,
            rel=rel,
            cbox=cbox,
            clo=clo,
            r=r,
            rB=rB,
            best_valid=best_valid,
            best_d2=best_d2,
            best_idx=best_idx,
            ring_best_valid=ring_best_valid,
            ring_best=ring_best,
            rlo=rlo,
            rhi=rhi,
            lo_open=lo_open,
            hi_open=hi_open,
        )

    @staticmethod
    def _next_ring(m, s):
        """Step the query to ring r + 1 and ask the iterator to start it."""
        m.d.sync += [s.r.eq(s.r + 1), s.rB.eq(s.rB + s.B), s.init_req.eq(1)]
        for a in range(s.ndim):
            m.d.sync += [
                s.rlo[a].eq(s.rlo[a] - 1),
                s.rhi[a].eq(s.rhi[a] + 1),
                s.lo_open[a].eq(s.rlo[a] > 1),
                s.hi_open[a].eq(s.rhi[a] + 1 < s.dim_max[a]),
            ]

    def _ring_iterator(self, m, s):
        """The box iterator: the boxes of ring r, row by row, one per cycle (``it_emit``)."""
        ndim, pw, bw, B, rB, r = s.ndim, s.pw, s.bw, s.B, s.rB, s.r
        rlo, rhi, clo, dim_max = s.rlo, s.rhi, s.clo, s.dim_max
        it_run = Signal()  # iterating the current ring
        it_box = [Signal(bw[a], name=f"it_box{a}") for a in range(ndim)]
        it_lo = [Signal(signed(pw), name=f"it_lo{a}") for a in range(ndim)]
        it_emit = Signal()
        it_stall = Signal()

        # Per ring and axis, computed once: the first in-grid box and its lo edge, the last
        # in-grid box, and the lo edge of box cbox + r.
        ring_first = [Signal(bw[a], name=f"ring_first{a}") for a in range(ndim)]
        ring_first_lo = [Signal(signed(pw), name=f"ring_first_lo{a}") for a in range(ndim)]
        ring_last = [Signal(bw[a], name=f"ring_last{a}") for a in range(ndim)]
        ring_hi_lo = [Signal(signed(pw), name=f"ring_hi_lo{a}") for a in range(ndim)]
        for a in range(ndim):
            m.d.comb += [
                ring_first[a].eq(Mux(rlo[a] < 0, 0, rlo[a])),
                ring_first_lo[a].eq(Mux(rlo[a] < 0, 0, clo[a] - rB)),
                ring_last[a].eq(Mux(rhi[a] > dim_max[a], dim_max[a], rhi[a])),
                ring_hi_lo[a].eq(clo[a] + rB),
            ]

        def first_full(a):
            """First in-grid box of the ring on axis a, and its lo edge."""
            return ring_first[a], ring_first_lo[a]

        def last_full(a):
            return ring_last[a]

        # Whether the row (given its outer coordinates) is a full row of the ring shell.
        def row_full(outer):
            full = Const(0)
            for a in range(1, ndim):
                full = full | (outer[a] == rlo[a]) | (outer[a] == rhi[a])
            return full | (r == 0)

        x_lo_ok = rlo[0] >= 0
        x_hi_ok = rhi[0] <= dim_max[0]

        def row_start(outer):
            """(exists, x, lo_x) of the first box of a row."""
            fx, flo = first_full(0)
            full = row_full(outer)
            exists = full | x_lo_ok | x_hi_ok
            x = Mux(full | x_lo_ok, fx, rhi[0])
            lox = Mux(full | x_lo_ok, flo, ring_hi_lo[0])
            return exists, x, lox

        # Row sequencing over the outer axes (y, then z), clamped to the grid.
        outer_first = [None] + [first_full(a) for a in range(1, ndim)]
        outer_last = [None] + [last_full(a) for a in range(1, ndim)]

        it_init = Signal()  # load the iterator for ring r
        # Candidate next position within the row.
        full_now = row_full([None] + it_box[1:])
        in_row_next_x = Signal(bw[0])
        in_row_next_lo = Signal(signed(pw))
        in_row_has_next = Signal()
        m.d.comb += [
            in_row_has_next.eq(
                Mux(
                    full_now,
                    it_box[0] < last_full(0),
                    (it_box[0] == rlo[0]) & x_lo_ok & x_hi_ok & (r != 0),
                )
            ),
            in_row_next_x.eq(Mux(full_now, it_box[0] + 1, rhi[0])),
            in_row_next_lo.eq(it_lo[0] + Mux(full_now, B, rB << 1)),
        ]
        # Next row (outer coordinates) after the current one.
        next_outer = [None] * ndim
        next_outer_lo = [None] * ndim
        outer_done = Signal()
        if ndim == 2:
            next_outer[1] = it_box[1] + 1
            next_outer_lo[1] = it_lo[1] + B
            m.d.comb += outer_done.eq(it_box[1] >= outer_last[1])
        else:
            y_wrap = it_box[1] >= outer_last[1]
            fy, fylo = outer_first[1]
            next_outer[1] = Mux(y_wrap, fy, it_box[1] + 1)
            next_outer_lo[1] = Mux(y_wrap, fylo, it_lo[1] + B)
            next_outer[2] = Mux(y_wrap, it_box[2] + 1, it_box[2])
            next_outer_lo[2] = Mux(y_wrap, it_lo[2] + B, it_lo[2])
            m.d.comb += outer_done.eq(y_wrap & (it_box[2] >= outer_last[2]))

        # A row may have no in-grid box (a middle row whose two x extremes are both outside):
        # the iterator then spends one cycle on it without emitting.
        it_valid = Signal()  # it_box holds a box to emit
        with m.If(it_init):
            starts = [first_full(a) for a in range(ndim)]
            outer = [None] + [st[0] for st in starts[1:]]
            exists, x, lox = row_start(outer)
            m.d.sync += [it_run.eq(1), it_valid.eq(exists), it_box[0].eq(x), it_lo[0].eq(lox)]
            for a in range(1, ndim):
                m.d.sync += [it_box[a].eq(starts[a][0]), it_lo[a].eq(starts[a][1])]
        with m.Elif(it_run & ~it_stall):
            with m.If(it_valid & in_row_has_next):
                m.d.sync += [it_box[0].eq(in_row_next_x), it_lo[0].eq(in_row_next_lo)]
            with m.Elif(outer_done):
                m.d.sync += [it_run.eq(0), it_valid.eq(0)]
            with m.Else():
                outer = [None] + [next_outer[a] for a in range(1, ndim)]
                exists, x, lox = row_start(outer)
                m.d.sync += [it_valid.eq(exists), it_box[0].eq(x), it_lo[0].eq(lox)]
                for a in range(1, ndim):
                    m.d.sync += [it_box[a].eq(next_outer[a]), it_lo[a].eq(next_outer_lo[a])]
        m.d.comb += it_emit.eq(it_run & it_valid & ~it_stall)
        s.add(
            it_run=it_run,
            it_box=it_box,
            it_lo=it_lo,
            it_emit=it_emit,
            it_stall=it_stall,
            it_init=it_init,
        )

    def _bound_pipeline(self, m, s):
        """The bound pipeline: A (gaps), B (square on a DSP), C (into the FIFO, with the
        squared gap and the ring's parity; the skip test is made when the walker takes the
        box, so the next ring can be iterated ahead)."""
        ndim, pw, ew, B, r = s.ndim, s.pw, s.ew, s.B, s.r
        rel, it_box, it_lo, dim_max = s.rel, s.it_box, s.it_lo, s.dim_max
        addr_shift, bo_addr = s.addr_shift, s.bo_addr
        sq_bits = s.sq_bits
        a_valid = Signal()
        a_gap = Signal(ew)
        a_addr = Signal.like(bo_addr)
        b_valid = Signal()
        b_sq = Signal(2 * sq_bits)
        b_addr = Signal.like(bo_addr)
        sq_in = Signal(sq_bits)
        sq_sel_bound = Signal()
        bound = Signal(pw + 1)
        # Boxes wait for the walker with their squared gap and ring parity: the skip test is
        # made when the walker takes a box, so the next ring can be iterated ahead.
        entry = data.StructLayout(
            {"addr": unsigned(len(bo_addr)), "sq": unsigned(2 * sq_bits), "par": unsigned(1)}
        )
        flush = Signal()
        m.submodules.fifo = fifo = ResetInserter(flush)(
            SyncFIFO(width=entry.size, depth=_FIFO_DEPTH)
        )
        m.d.comb += s.it_stall.eq(fifo.level >= _FIFO_DEPTH - _FIFO_SLACK)
        a_par = Signal()
        b_par = Signal()
        w_par = Signal()  # parity of the ring the walker is on
        ahead = Signal()  # the iterator is on the walker's next ring
        m.d.comb += ahead.eq(r[0] != w_par)

        # gap to a box right of the sample: lo - rel; left of it: rel - (lo + B - 1), with
        # rel + 1 - B a per-query constant. A positive difference is the comparison itself.
        rel_m = [Signal(signed(pw + 1), name=f"rel_m{a}") for a in range(ndim)]
        gaps = []
        for a in range(ndim):
            m.d.comb += rel_m[a].eq(rel[a] + 1 - B)
            right = Signal(signed(pw + 1), name=f"right{a}")
            left = Signal(signed(pw + 1), name=f"left{a}")
            m.d.comb += [right.eq(it_lo[a] - rel[a]), left.eq(rel_m[a] - it_lo[a])]
            gap = Signal(ew, name=f"gap{a}")
            m.d.comb += gap.eq(
                Mux(
                    (it_box[a] > 0) & (right > 0),
                    right,
                    Mux((it_box[a] < dim_max[a]) & (left > 0), left, 0),
                )
            )
            gaps.append(gap)
        mgap = gaps[0]
        for gp in gaps[1:]:
            mgap = Mux(gp > mgap, gp, mgap)
        box_addr = it_box[0] << addr_shift[0]
        for a in range(1, ndim):
            box_addr = box_addr | (it_box[a] << addr_shift[a])
        m.d.sync += [
            a_valid.eq(s.it_emit & ~flush),
            a_gap.eq(mgap),
            a_addr.eq(box_addr),
            a_par.eq(r[0]),
        ]
        sq_src = Mux(sq_sel_bound, bound, a_gap)
        m.d.comb += sq_in.eq(Mux(sq_src >> sq_bits != 0, (1 << sq_bits) - 1, sq_src))
        m.d.sync += [
            b_valid.eq(a_valid & ~flush),
            b_sq.eq(sq_in * sq_in),
            b_addr.eq(a_addr),
            b_par.eq(a_par),
        ]
        # The centre box (ring 0) is never skipped: its head is read as the query starts
        # (:meth:`_start_query`), without the FIFO.
        w_entry = Signal(entry)
        r_entry = Signal(entry)
        m.d.comb += [
            w_entry.addr.eq(b_addr),
            w_entry.sq.eq(b_sq),
            w_entry.par.eq(b_par),
            fifo.w_data.eq(w_entry),
            fifo.w_en.eq(b_valid),
            r_entry.eq(fifo.r_data),
        ]
        skip = s.ring_best_valid & (s.ring_best < r_entry.sq)
        f_mine = fifo.r_rdy & (r_entry.par == w_par)  # a box of the walker's ring waits
        # A box of the next ring (the iterator runs ahead) at the FIFO's head: the best only
        # decreases, so the next ring's best at its start is at most the best now, and a box
        # whose bound already exceeds the best now is skipped in the next ring for sure. It is
        # discarded at once (while the walker finishes its ring), not after the stop test.
        f_next = fifo.r_rdy & (r_entry.par != w_par)
        skip_next = s.best_valid & (s.best_d2 < r_entry.sq)
        s.add(
            a_valid=a_valid,
            a_par=a_par,
            b_valid=b_valid,
            b_par=b_par,
            b_sq=b_sq,
            sq_sel_bound=sq_sel_bound,
            bound=bound,
            flush=flush,
            fifo=fifo,
            w_par=w_par,
            ahead=ahead,
            r_entry=r_entry,
            skip=skip,
            f_mine=f_mine,
            f_next=f_next,
            skip_next=skip_next,
        )

    def _list_walker(self, m, s):
        """The list walker: reads one head or one node per cycle.

        Heads are read ahead of the list walk: a non-empty head waits in ``hq`` while the
        walker follows the current list, so consecutive lists are walked with one node read
        per cycle (a box costs a cycle of its own only when the walker has nothing else)."""
        idx_bits, head_rd, next_rd = s.idx_bits, s.head_rd, s.next_rd
        h_pend = Signal()  # a head read was issued last cycle
        hq_valid = Signal()  # a non-empty head waits for the walker
        hq_idx = Signal(idx_bits)
        w_node = Signal()  # node data (and its next pointer) is here
        walk_idx = Signal(idx_bits)
        c_data = Signal()  # consider: the candidate enters the pipeline
        c_pending = Signal()  # a candidate taken during a query waits
        d1_valid = Signal()
        head_entry = Signal(s.head)
        m.d.comb += head_entry.eq(head_rd.data)
        head_ok = head_entry.ptr.valid & (head_entry.tag == s.level)
        # A query started in an insert's last cycle reads its centre head as the insert writes
        # it: when it is the same box, the written head (the new node) is forwarded.
        fwd_q = Signal()
        fwd_idx = Signal(idx_bits)
        m.d.sync += fwd_q.eq(0)
        w_head_ok = Mux(fwd_q, 1, head_ok)
        w_head_idx = Mux(fwd_q, fwd_idx, head_entry.ptr.idx)
        next_ok = next_rd.data.valid
        pop = Signal()
        pop_skip = Signal()
        pop_skip_next = Signal()  # a box of the next ring discarded early (see f_next)
        m.d.comb += [
            s.fifo.r_en.eq(pop | pop_skip | pop_skip_next),
            head_rd.addr.eq(s.r_entry.addr),
            head_rd.en.eq(pop),
        ]
        node_issue = Signal()
        node_addr = Signal(idx_bits)
        # the node/next read ports are shared with insert's and rebuild's reads
        q_node_addr = Signal(idx_bits)
        q_node_en = Signal()
        searching = Signal()
        h_arrive = Signal()  # a non-empty head arrives this cycle
        list_end = Signal()  # the walker may start a list this cycle
        hq_take = Signal()
        bypass = Signal()  # the arriving head starts its list at once
        hq_next = Signal()
        with m.If(searching):
            m.d.comb += [
                h_arrive.eq(h_pend & w_head_ok),
                d1_valid.eq(w_node),
                list_end.eq(~w_node | ~next_ok),
                hq_take.eq(list_end & hq_valid),
                bypass.eq(list_end & ~hq_valid & h_arrive),
                node_issue.eq((w_node & next_ok) | hq_take | bypass),
                node_addr.eq(
                    Mux(
                        w_node & next_ok,
                        next_rd.data.idx,
                        Mux(hq_valid, hq_idx, w_head_idx),
                    )
                ),
                hq_next.eq((hq_valid & ~hq_take) | (h_arrive & ~bypass)),
                pop.eq(s.f_mine & ~s.skip & ~hq_next),
                pop_skip.eq(s.f_mine & s.skip),
                pop_skip_next.eq(s.f_next & s.skip_next),
            ]
            m.d.sync += [h_pend.eq(pop), w_node.eq(node_issue), hq_valid.eq(hq_next)]
            with m.If(h_arrive & ~bypass):
                m.d.sync += hq_idx.eq(w_head_idx)
        m.d.comb += [q_node_addr.eq(node_addr), q_node_en.eq(node_issue)]
        with m.If(node_issue):
            m.d.sync += walk_idx.eq(node_addr)
        s.add(
            h_pend=h_pend,
            hq_valid=hq_valid,
            w_node=w_node,
            walk_idx=walk_idx,
            c_data=c_data,
            c_pending=c_pending,
            d1_valid=d1_valid,
            head_entry=head_entry,
            head_ok=head_ok,
            fwd_q=fwd_q,
            fwd_idx=fwd_idx,
            pop=pop,
            pop_skip=pop_skip,
            pop_skip_next=pop_skip_next,
            node_issue=node_issue,
            q_node_addr=q_node_addr,
            q_node_en=q_node_en,
            searching=searching,
        )

    def _distance_pipeline(self, m, s):
        """The distance pipeline: D1 differences, D2 squares (DSP), D3 sum, then the compare
        with the best under the (d2, index) order; ``nb_*`` is the best including the distance
        leaving the pipeline this cycle."""
        ndim, cb_bits, idx_bits, sample = s.ndim, s.cb_bits, s.idx_bits, s.sample
        best_valid, best_d2, best_idx, c_data = s.best_valid, s.best_d2, s.best_idx, s.c_data
        d_word = Signal(s.word)
        m.d.comb += d_word.eq(s.node_rd.data)
        e1_valid, e2_valid, e3_valid = Signal(), Signal(), Signal()
        e1_idx, e2_idx, e3_idx = Signal(idx_bits), Signal(idx_bits), Signal(idx_bits)
        # Samples inside [0, 2**cb): differences within +-(2**cb - 1), squares below 2**(2cb).
        db = cb_bits + 1 if self._inside else cb_bits + 2
        diffs = [Signal(signed(db), name=f"diff{a}") for a in range(ndim)]
        squares = [
            Signal(2 * (db - 1) if self._inside else 2 * db, name=f"sq{a}") for a in range(ndim)
        ]
        d2 = Signal(len(self.r.d2))
        m.d.sync += [
            e1_valid.eq(s.d1_valid | c_data),
            e1_idx.eq(Mux(c_data, self.c.index, s.walk_idx)),
        ]
        for a, f in enumerate(s.pos_fields):
            smp_a = sample[a].as_unsigned()[:cb_bits] if self._inside else sample[a]
            m.d.sync += diffs[a].eq(
                smp_a - Mux(c_data, getattr(self.c.state, f), getattr(d_word, f))
            )
        m.d.sync += [e2_valid.eq(e1_valid), e2_idx.eq(e1_idx)]
        for a in range(ndim):
            m.d.sync += squares[a].eq(diffs[a] * diffs[a])
        total = squares[0]
        for sq in squares[1:]:
            total = total + sq
        m.d.sync += [e3_valid.eq(e2_valid), e3_idx.eq(e2_idx), d2.eq(total)]
        better = ~best_valid | (Cat(e3_idx, d2) < Cat(best_idx, best_d2))  # (d2, index) order
        with m.If(e3_valid & better):
            m.d.sync += [best_valid.eq(1), best_d2.eq(d2), best_idx.eq(e3_idx)]
        # The best including the distance leaving the pipeline this cycle: the ring's stop test
        # is decided in the same cycle as its last distance.
        nb_valid = Signal()
        nb_d2 = Signal.like(best_d2)
        m.d.comb += [
            nb_valid.eq(best_valid | e3_valid),
            nb_d2.eq(Mux(e3_valid & better, d2, best_d2)),
        ]
        s.add(d_word=d_word, e1_valid=e1_valid, e2_valid=e2_valid, nb_valid=nb_valid, nb_d2=nb_d2)

    def _result(self, m, s):
        """The outputs: the best node's word is read back from node_mem after the search."""
        m.d.comb += [self.r.index.eq(s.best_idx), self.r.d2.eq(s.best_d2)]
        for f in s.kin.fields:
            m.d.comb += getattr(self.r.state, f).eq(getattr(s.d_word, f))

    def _counters(self, m, s):
        """The boxes considered, box and node reads (instrumented builds only; the rings and
        the rebuilt nodes are counted by :meth:`_control`)."""
        # Boxes of the next ring discarded early count when the walker starts that ring (the
        # stop test may end the query first: then they were never considered).
        skipped_next = Signal(range(s.n_boxes + 1))
        s.add(skipped_next=skipped_next)
        if self._instrument:
            with m.If(s.pop | s.pop_skip):
                m.d.sync += self.considered.eq(self.considered + 1)
            with m.If(s.pop_skip_next):
                m.d.sync += skipped_next.eq(skipped_next + 1)
            with m.If(s.pop):
                m.d.sync += self.box_reads.eq(self.box_reads + 1)
            with m.If(s.node_issue):
                m.d.sync += self.node_reads.eq(self.node_reads + 1)

    def _memory_ports(self, m, s):
        """The insert and rebuild datapath: the node word to write, the read addresses of the
        node, next and head memories (shared by the search, the rebuild and the read-back of
        the result), the position box_of looks at and the next pointer to store."""
        idx_bits, bo_addr, d_word = s.idx_bits, s.bo_addr, s.d_word
        node_rd, next_rd, head_rd = s.node_rd, s.next_rd, s.head_rd
        q_node_addr, q_node_en, bo_in = s.q_node_addr, s.q_node_en, s.bo_in
        ins_word = Signal(s.word)
        for f in s.kin.fields:
            m.d.comb += getattr(ins_word, f).eq(getattr(self.ins.state, f))
        sel_addr = Signal.like(bo_addr)
        rb_i = Signal(idx_bits + 1)
        rb_node_en = Signal()
        ctl_head_addr = Signal.like(bo_addr)
        ctl_head_en = Signal()
        fetch = Signal()  # read the best node back after a query
        m.d.comb += [
            node_rd.addr.eq(Mux(rb_node_en, rb_i, Mux(fetch, s.best_idx, q_node_addr))),
            node_rd.en.eq(rb_node_en | q_node_en | fetch),
            next_rd.addr.eq(q_node_addr),
            next_rd.en.eq(q_node_en),
        ]
        with m.If(ctl_head_en):
            m.d.comb += [head_rd.addr.eq(ctl_head_addr), head_rd.en.eq(1)]

        # The position box_of looks at: the sample (query setup), the new node (insert) or the
        # node being re-inserted (rebuild, from node_mem).
        bo_src = Signal(2)
        rb_pos = Signal(position_layout(s.ndim))
        for a, f in enumerate(s.pos_fields):
            m.d.comb += rb_pos[a].eq(getattr(d_word, f))
        with m.Switch(bo_src):
            with m.Case(0):
                m.d.comb += bo_in.eq(self.q.sample)
            with m.Case(1):
                for a, f in enumerate(s.pos_fields):
                    m.d.comb += bo_in[a].eq(getattr(self.ins.state, f))
            with m.Case(2):
                m.d.comb += bo_in.eq(rb_pos)

        stored = Signal(s.ptr)  # the next pointer to store for the node being linked
        m.d.comb += [stored.valid.eq(s.head_ok), stored.idx.eq(s.head_entry.ptr.idx)]
        s.add(
            ins_word=ins_word,
            sel_addr=sel_addr,
            rb_i=rb_i,
            rb_node_en=rb_node_en,
            ctl_head_addr=ctl_head_addr,
            ctl_head_en=ctl_head_en,
            fetch=fetch,
            bo_src=bo_src,
            stored=stored,
        )

    def _consider_during_query(self, m, s):
        """A candidate offered during a query (``querying``: Q_RING) is taken at
        once and enters the distance pipeline in the first cycle no list node does."""
        querying = Signal()  # Q_RING
        with m.If(querying & self.c.start):
            m.d.comb += self.c.taken.eq(1)
            m.d.sync += s.c_pending.eq(1)
        with m.Elif(querying & s.c_pending & ~s.d1_valid):
            m.d.comb += s.c_data.eq(1)
            m.d.sync += s.c_pending.eq(0)
        s.add(querying=querying)

    def _ring_done(self, m, s):
        """No box of the walker's ring is left anywhere (the iterator may be on the next
        ring)."""
        w_par = s.w_par
        ring_done = Signal()
        m.d.comb += ring_done.eq(
            (~s.it_run | s.ahead)
            & ~(s.a_valid & (s.a_par == w_par))
            & ~(s.b_valid & (s.b_par == w_par))
            & ~s.f_mine
            & ~s.h_pend
            & ~s.hq_valid
            & ~s.w_node
            & ~s.d1_valid
            & ~s.e1_valid
            & ~s.e2_valid
        )
        s.add(ring_done=ring_done)

    def _stop_test(self, m, s):
        """The stop test's operands: the ring bound ``bnd`` (the distance from the sample to
        the nearest bounded side of ring r) and whether any side is bounded; the registers the
        bound's square (on the bound pipeline's DSP) lands in."""
        ndim, pw, ew, grid, level, B = s.ndim, s.pw, s.ew, s.grid, s.level, s.B
        bo_rel, max_lo, lo_mask = s.bo_rel, s.max_lo, s.lo_mask
        bnd = Signal(pw + 1)
        any_bounded = Signal()
        cand = []
        # The low side of ring r is u + rB away and the high side (B - u) + rB, with
        # u = rel - clo the sample's offset in its box: the minimum of the bounded sides' per-query
        # offsets, plus rB.
        # u and B - u are per-query constants: registered when the query starts, from the
        # box_of unit's outputs (u = rel - lo edge, without the subtraction: rel itself left of
        # the grid, rel - max_lo right of it, else rel's offset bits in its box), so the stop
        # test's bound is a minimum of registers plus rB (its path was 25 cells through the two
        # subtractions).
        u_q = [Signal(signed(pw + 1), name=f"u{a}") for a in range(ndim)]
        hi_u_q = [Signal(signed(pw + 2), name=f"hi_u{a}") for a in range(ndim)]
        u_small_q = [Signal(name=f"u_small{a}") for a in range(ndim)]
        u_next, hi_u_next, u_small_next = [], [], []
        for a in range(ndim):
            left_of, right_of = s.bo_left[a], s.bo_right[a]
            off = Signal(signed(pw + 1), name=f"bo_off{a}")
            m.d.comb += off.eq(bo_rel[a] & ~lo_mask)
            b_max = Signal(ew + 1, name=f"b_max_lo{a}")  # B + max_lo: from the level only
            m.d.comb += b_max.eq(B + max_lo[a])
            un = Signal(signed(pw + 1), name=f"u_next{a}")
            hn = Signal(signed(pw + 2), name=f"hi_u_next{a}")
            # each case's B - u computed beside its u, the compares only select
            m.d.comb += [
                un.eq(Mux(left_of, bo_rel[a], Mux(right_of, bo_rel[a] - max_lo[a], off))),
                hn.eq(Mux(left_of, B - bo_rel[a], Mux(right_of, b_max - bo_rel[a], B - off))),
            ]
            u_next.append(un)
            hi_u_next.append(hn)
            # Both sides of an axis are open only while the sample's box is inside the grid
            # (0 < box < last), so u is its offset in a box of size B = 2**k and the nearer
            # side is the low one iff u < B / 2: bit k - 1 of rel, a bit select by level (no
            # comparator). Registered with u at the query's start.
            bits = []
            for j in range(s.L + 1):
                k = grid.shift + j - 1
                bits.append(bo_rel[a][k] if 0 <= k < len(bo_rel[a]) else Const(0))
            small = Signal(name=f"u_small_next{a}")
            m.d.comb += small.eq(~Array(bits)[level])
            u_small_next.append(small)
        none = Const((1 << (pw + 1)) - 1, signed(pw + 3))
        # One candidate per axis (the nearer open side), so the minimum is over ndim values.
        vals = []
        for a in range(ndim):
            lo_ok, hi_ok = s.lo_open[a], s.hi_open[a]
            cand.append(lo_ok)
            cand.append(hi_ok)
            val = Signal(signed(pw + 3), name=f"bcand{a}")
            m.d.comb += val.eq(
                Mux(lo_ok & (u_small_q[a] | ~hi_ok), u_q[a], Mux(hi_ok, hi_u_q[a], none))
            )
            vals.append(val)
        while len(vals) > 1:  # a tree of minima, not a chain
            nxt = []
            for i in range(0, len(vals) - 1, 2):
                lo_v = Signal(signed(pw + 3), name=f"bmin{len(vals)}_{i}")
                m.d.comb += lo_v.eq(Mux(vals[i + 1] < vals[i], vals[i + 1], vals[i]))
                nxt.append(lo_v)
            if len(vals) % 2:
                nxt.append(vals[-1])
            vals = nxt
        anyb = Const(0)
        for ok in cand:
            anyb = anyb | ok
        m.d.comb += [bnd.eq(vals[0] + s.rB), any_bounded.eq(anyb)]
        # Stop-test operands of the walker's ring (cur) and of the iterator's ring when it is
        # ahead (next).
        bsq_cur = Signal.like(s.b_sq)
        bsq_next = Signal.like(s.b_sq)
        bounded_cur = Signal()
        bounded_next = Signal()
        sq_bound_pending = Signal()  # capture the bound's square next cycle
        sq_dest = Signal()  # ... into bsq_next (of the square requested with sq_sel_bound)
        sq_dest_p = Signal()  # ... of the square captured with sq_bound_pending
        init_req = Signal()  # start the iterator on ring r
        q_first = Signal()  # the query's first cycle in Q_RING
        s.add(
            bnd=bnd,
            any_bounded=any_bounded,
            u_q=u_q,
            hi_u_q=hi_u_q,
            u_next=u_next,
            hi_u_next=hi_u_next,
            u_small_q=u_small_q,
            u_small_next=u_small_next,
            bsq_cur=bsq_cur,
            bsq_next=bsq_next,
            bounded_cur=bounded_cur,
            bounded_next=bounded_next,
            sq_bound_pending=sq_bound_pending,
            sq_dest=sq_dest,
            sq_dest_p=sq_dest_p,
            init_req=init_req,
            q_first=q_first,
        )

    def _start_query(self, m, s, *, inserted=False):
        """Register the sample, its box and offsets from box_of, read the centre box's head
        (ring 0: never skipped) and go to Q_RING. ``inserted``: in an insert's last cycle,
        which writes the head of the new node's box (forwarded when it is the centre box)."""
        m.d.comb += [s.bo_src.eq(0), s.ctl_head_addr.eq(s.bo_addr), s.ctl_head_en.eq(1)]
        m.d.sync += [s.h_pend.eq(1), s.q_first.eq(1)]
        if inserted:
            m.d.sync += [
                s.fwd_q.eq(s.bo_addr == s.sel_addr),
                s.fwd_idx.eq(s.count[: s.idx_bits]),
            ]
        if self._instrument:
            m.d.sync += [
                self.considered.eq(self.considered + 1),
                self.box_reads.eq(self.box_reads + 1),
            ]
        m.d.sync += [
            s.sample.eq(self.q.sample),
            s.r.eq(0),
            s.rB.eq(0),
            s.w_par.eq(0),
            s.best_valid.eq(0),
            s.ring_best_valid.eq(0),
        ]
        for a in range(s.ndim):
            m.d.sync += [
                s.rel[a].eq(s.bo_rel[a]),
                s.cbox[a].eq(s.bo_box[a]),
                s.clo[a].eq(s.bo_lo[a]),
                s.rlo[a].eq(s.bo_box[a]),
                s.rhi[a].eq(s.bo_box[a]),
                s.lo_open[a].eq(s.bo_box[a] > 0),
                s.hi_open[a].eq(s.bo_box[a] < s.dim_max[a]),
                s.u_q[a].eq(s.u_next[a]),
                s.hi_u_q[a].eq(s.hi_u_next[a]),
                s.u_small_q[a].eq(s.u_small_next[a]),
            ]
        m.next = "Q_RING"

    def _control(self, m, s):
        """The control FSM: one operation at a time (clear, insert and rebuild, consider,
        query)."""
        with m.FSM():
            self._clear_states(m, s)
            self._idle_state(m, s)
            self._insert_states(m, s)
            self._consider_states(m, s)
            self._query_states(m, s)

    def _clear_states(self, m, s):
        """Write every head entry empty, one a cycle (IDLE starts it at address 0)."""
        clear_addr = Signal.like(s.bo_addr)
        s.add(clear_addr=clear_addr)
        with m.State("CLEAR"):
            m.d.comb += [
                s.head_wr.addr.eq(clear_addr),
                s.head_wr.en.eq(1),
                s.head_wr.data.eq(0),
            ]
            m.d.sync += clear_addr.eq(clear_addr + 1)
            with m.If(clear_addr == s.n_boxes - 1):
                m.d.sync += [s.count.eq(0), s.level.eq(s.L), clear_addr.eq(0)]
                m.next = "IDLE"

    def _idle_state(self, m, s):
        with m.State("IDLE"):
            m.d.comb += [self.ready.eq(1), self.q.ready.eq(1)]
            with m.If(self.clear):
                m.d.sync += [
                    s.clear_addr.eq(0),
                    self.considered.eq(0),
                    self.box_reads.eq(0),
                    self.node_reads.eq(0),
                    self.rings.eq(0),
                    self.rebuild_nodes.eq(0),
                ]
                m.next = "CLEAR"
            with m.Elif(self.ins.start):
                m.d.comb += [
                    s.bo_src.eq(1),
                    s.node_wr.addr.eq(s.count),
                    s.node_wr.en.eq(1),
                    s.node_wr.data.eq(s.ins_word),
                    s.ctl_head_addr.eq(s.bo_addr),
                    s.ctl_head_en.eq(1),
                ]
                m.d.sync += s.sel_addr.eq(s.bo_addr)
                m.next = "INS_LINK"
            with m.Elif(self.c.start):
                m.d.comb += self.c.taken.eq(1)
                m.next = "C_DATA"
            with m.Elif(self.q.start):
                self._start_query(m, s)

    def _insert_states(self, m, s):
        """Link a new node into its box's list; rebuild the lists at a finer level when the
        tree reaches the next level's size (3 cycles per node)."""
        count, level, rb_i, idx_bits = s.count, s.level, s.rb_i, s.idx_bits
        next_wr, head_wr = s.next_wr, s.head_wr
        with m.State("INS_LINK"):
            m.d.comb += [
                next_wr.addr.eq(count),
                next_wr.en.eq(1),
                next_wr.data.eq(s.stored),
                head_wr.addr.eq(s.sel_addr),
                head_wr.en.eq(1),
                head_wr.data.eq(Cat(count[:idx_bits], Const(1, 1), level)),
            ]
            new_level = self._level_for(s, count + 1)
            m.d.sync += count.eq(count + 1)
            with m.If(new_level < level):
                m.d.sync += [level.eq(new_level), rb_i.eq(0)]
                m.next = "RB_READ"
            with m.Else():
                # No rebuild: a query may start now (its first head read comes after the
                # head write of this cycle).
                m.d.comb += [self.done.eq(1), self.q.ready.eq(1)]
                with m.If(self.q.start):
                    self._start_query(m, s, inserted=True)
                with m.Else():
                    m.next = "IDLE"
        with m.State("RB_READ"):
            m.d.comb += s.rb_node_en.eq(1)
            m.next = "RB_HEAD"
        with m.State("RB_HEAD"):
            m.d.comb += [s.bo_src.eq(2), s.ctl_head_addr.eq(s.bo_addr), s.ctl_head_en.eq(1)]
            m.d.sync += s.sel_addr.eq(s.bo_addr)
            m.next = "RB_LINK"
        with m.State("RB_LINK"):
            m.d.comb += [
                next_wr.addr.eq(rb_i),
                next_wr.en.eq(1),
                next_wr.data.eq(s.stored),
                head_wr.addr.eq(s.sel_addr),
                head_wr.en.eq(1),
                head_wr.data.eq(Cat(rb_i[:idx_bits], Const(1, 1), level)),
            ]
            m.d.sync += rb_i.eq(rb_i + 1)
            if self._instrument:
                m.d.sync += self.rebuild_nodes.eq(self.rebuild_nodes + 1)
            with m.If(rb_i == count - 1):
                m.d.comb += self.done.eq(1)
                m.next = "IDLE"
            with m.Else():
                m.next = "RB_READ"

    def _consider_states(self, m, s):
        """A consider between operations: the candidate through the distance pipeline."""
        with m.State("C_DATA"):  # a cycle apart from c.start: no control path into the DSPs
            m.d.comb += s.c_data.eq(1)
            m.next = "C_DRAIN"
        with m.State("C_DRAIN"):  # done as the candidate's distance is compared
            with m.If(~s.e1_valid & ~s.e2_valid):
                m.d.comb += self.done.eq(1)
                m.next = "IDLE"

    def _query_states(self, m, s):
        """The query: ring by ring until the stop test holds, then the best node's read-back."""
        with m.State("Q_FETCH"):
            m.d.comb += [s.fetch.eq(1), self.done.eq(1)]
            m.next = "IDLE"
        with m.State("Q_RING"):
            self._ring_step(m, s)

    def _ring_step(self, m, s):
        """A cycle of Q_RING: capture the ring bound's square, start the iterator on a new
        ring, or decide the stop test once the walker's ring is done."""
        sq_sel_bound, sq_bound_pending, ahead = s.sq_sel_bound, s.sq_bound_pending, s.ahead
        bsq_cur, bsq_next, init_req = s.bsq_cur, s.bsq_next, s.init_req
        m.d.comb += [s.searching.eq(1), s.querying.eq(1)]
        # Squares may follow each other (ring 0's and ring 1's): the destination travels with
        # the square.
        m.d.sync += [
            sq_sel_bound.eq(0),
            sq_bound_pending.eq(sq_sel_bound),
            s.sq_dest_p.eq(s.sq_dest),
        ]
        with m.If(sq_bound_pending):
            with m.If(s.sq_dest_p):
                m.d.sync += bsq_next.eq(s.b_sq)
            with m.Else():
                m.d.sync += bsq_cur.eq(s.b_sq)
        # The stop test waits only for the square of its own ring's bound: a square of the
        # next ring's bound still in the DSP is redirected to bsq_cur when the walker moves on.
        decide = Signal()
        m.d.comb += decide.eq(
            s.ring_done
            & ~init_req
            & ~s.c_pending
            & ~self.c.start
            & ~(sq_sel_bound & ~s.sq_dest & s.nb_valid)
            & ~(sq_bound_pending & ~s.sq_dest_p & s.nb_valid)
        )
        with m.If(s.q_first):
            # The query's first cycle (the centre head is being read): ring 0's bound, from
            # the registers set as the query started, is squared in stage B's free slot and
            # kept; with a ring 1 the iterator starts on it at once (it runs ahead).
            m.d.sync += [
                s.q_first.eq(0),
                s.bound.eq(s.bnd),
                sq_sel_bound.eq(1),
                s.sq_dest.eq(0),
                s.bounded_cur.eq(s.any_bounded),
            ]
            with m.If(s.any_bounded):
                self._next_ring(m, s)
        with m.Elif(init_req):
            # The iterator starts ring r (the walker's next one when it runs ahead); the
            # iterator's first box reaches stage B two cycles later.
            m.d.comb += s.it_init.eq(1)
            m.d.sync += [
                init_req.eq(0),
                s.bound.eq(s.bnd),
                sq_sel_bound.eq(1),
                s.sq_dest.eq(ahead),
            ]
            with m.If(ahead):
                m.d.sync += s.bounded_next.eq(s.any_bounded)
            with m.Else():
                m.d.sync += s.bounded_cur.eq(s.any_bounded)
        with m.Elif(decide):
            if self._instrument:
                m.d.sync += [self.rings.eq(self.rings + 1), s.skipped_next.eq(0)]
            with m.If(~s.bounded_cur | (s.nb_valid & (s.nb_d2 < bsq_cur))):
                m.d.comb += s.flush.eq(1)
                # a square of the next ring's bound may be in flight: drop it
                m.d.sync += [s.it_run.eq(0), sq_bound_pending.eq(0)]
                m.next = "Q_FETCH"
            with m.Else():
                m.d.sync += [
                    s.w_par.eq(~s.w_par),
                    s.ring_best.eq(s.nb_d2),
                    s.ring_best_valid.eq(s.nb_valid),
                ]
                if self._instrument:
                    m.d.sync += self.considered.eq(
                        self.considered + s.skipped_next + s.pop_skip_next
                    )
                with m.If(sq_sel_bound & ~s.sq_dest):
                    # this ring's square, not needed (no best yet): drop it
                    m.d.sync += sq_bound_pending.eq(0)
                with m.If(ahead):
                    m.d.sync += s.bounded_cur.eq(s.bounded_next)
                    with m.If(sq_bound_pending & s.sq_dest_p):  # the next ring's square lands
                        m.d.sync += bsq_cur.eq(s.b_sq)
                    with m.Else():
                        m.d.sync += bsq_cur.eq(bsq_next)
                    with m.If(sq_sel_bound & s.sq_dest):  # ... or next cycle: into bsq_cur
                        m.d.sync += s.sq_dest_p.eq(0)
                with m.Else():
                    self._next_ring(m, s)
        with m.Elif(~s.it_run & ~ahead & s.bounded_cur):
            # The iterator has finished the walker's ring and there is a next one:
            # iterate it while the walker finishes (its boxes wait in the FIFO).
            self._next_ring(m, s)


class _Parts:
    """The signals and constants one elaboration of a :class:`BoxTreeUnit` shares between its
    parts: each part adds what it makes (:meth:`add` refuses a name already taken)."""

    def add(self, **parts):
        for name, value in parts.items():
            if name in self.__dict__:
                raise AssertionError(f"{name} is already a part")
            setattr(self, name, value)
