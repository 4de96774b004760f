"""Box-method nearest-node search (Svenstrup, Bak & Andersen 2011), exact, as the gateware does it.

**Boxes.** A :class:`BoxGrid` divides space into ``dims`` boxes per axis (powers of two) of edge
``2**shift`` raw Q24.8 units, starting at ``origin`` (raw). The box of a point is, per axis,
``clamp((p - origin) >> shift, 0, dims - 1)``: points outside the grid go to its edge boxes, whose
extent is taken as unbounded outwards, which keeps the search exact. A box's address is
``bx + gx * (by + gy * bz)``.

**Levels.** A tree is built on a *finest* grid (``dims``, ``shift``). Level ``j`` has
``max(1, dims >> j)`` boxes per axis of edge ``2**(shift + j)`` (same origin). A tree of ``n`` nodes
uses the finest level with at most ``n`` boxes (about one node per box): as the tree grows its
boxes get finer. When an insert makes the tree reach a new level's size, the box lists are
rebuilt at that level (every node re-inserted in index order: one node read and one box read per
node, counted as ``rebuild_reads``). Only one level's lists exist at a time. (A tree's default
finest grid, :func:`~.core.default_boxes`, has fewer boxes than the tree has room for nodes, so
every level of it is searched.)

**Tree memory.** Node ``i`` stores its position and ``next[i]``, the next node in the same box; the
box table stores ``head[box]`` (NULL when empty). Inserting node ``i`` at ``p``::

    box = address(box_of(p)); next[i] = head[box]; head[box] = i     # 1 box read, 1 box write

so a box's list runs from its newest node to its oldest.

**Search** for sample ``s`` at the current level (``b = box_of(s)``, ``best`` starts empty)::

    for r = 0, 1, 2, ...:
        ring_best = best_d2                           # fixed for the whole ring
        for every in-grid box at Chebyshev distance r from b (z, then y, then x order):
            considered += 1
            if ring_best is not None and ring_best < lower_bound(box): skip it
            read head[box]                            # one box read
            for each node i in the box's list:        # one node read each
                d2 = sum((s_a - p_a)**2)              # exact integers
                if (d2, i) < (best_d2, best_i): best = (d2, i)       # ties: lowest index
        bound = min over axes a of
                  (s_a - o_a) - ((b_a - r) << shift)      if b_a - r > 0        (low side)
                  ((b_a + r + 1) << shift) - (s_a - o_a)  if b_a + r < g_a - 1  (high side)
        if no side is bounded: stop                   # every box has been considered
        if best_d2 < bound**2: stop                   # no unconsidered node can win

``lower_bound(box)`` is ``max_a(gap_a)**2``, where ``gap_a`` is the gap from ``s_a`` to the box's
extent ``[lo_a, hi_a]`` on axis ``a`` (``lo_a = o_a + (b_a << shift)``,
``hi_a = o_a + ((b_a + 1) << shift) - 1``; edge boxes are unbounded outwards; 0 inside). Any
node in the box is at least the largest gap away, so a skipped box can hold no node closer than
``ring_best``; the strict ``<`` in both tests keeps ties exact. (The sum of squared gaps is a
tighter bound that saves about 10 % of the reads on Map 1, but needs a multiplier per axis; one
square of the largest gap needs one DSP48E1.) Using the best *at the start of the ring* (not the
running best) lets the gateware compute every box's bound ahead of the list walks, so its reads
equal the model's. The result is the exact nearest
node by squared Euclidean distance in raw units, ties to the lowest index.
"""

from dataclasses import dataclass

from ..checks import check_int

__all__ = ["BoxGrid", "BoxTree", "SearchCost", "NULL"]

NULL = -1
_INF = float("inf")


@dataclass(frozen=True)
class BoxGrid:
    """Geometry of one box grid (all raw Q24.8 integers)."""

    origin: tuple
    shift: int
    dims: tuple

    def __post_init__(self):
        if len(self.origin) != len(self.dims) or len(self.dims) not in (2, 3):
            raise ValueError(
                f"Box grid needs 2 or 3 axes with one origin each, not origin "
                f"{self.origin!r} and dims {self.dims!r}"
            )
        for g in self.dims:
            g = check_int(g, "Boxes per axis")
            if g < 1 or g & (g - 1) or g > 1024:
                raise ValueError(f"Boxes per axis must be a power of two up to 1024, not {g!r}")
        object.__setattr__(self, "shift", check_int(self.shift, "Box shift", lo=0, hi=24))
        object.__setattr__(self, "origin", tuple(int(o) for o in self.origin))
        object.__setattr__(self, "dims", tuple(int(g) for g in self.dims))

    @property
    def ndim(self):
        return len(self.dims)

    @property
    def count(self):
        n = 1
        for g in self.dims:
            n *= g
        return n

    @property
    def box_size(self):
        """Box edge in raw units."""
        return 1 << self.shift

    @property
    def max_level(self):
        """The coarsest level (a single box)."""
        return max(g.bit_length() - 1 for g in self.dims)

    def level(self, j):
        """The grid of level ``j`` (0 is this grid)."""
        return BoxGrid(self.origin, self.shift + j, tuple(max(1, g >> j) for g in self.dims))

    def level_for(self, n):
        """The finest level with at most ``max(n, 1)`` boxes."""
        n = max(n, 1)
        for j in range(self.max_level + 1):
            c = 1
            for g in self.dims:
                c *= max(1, g >> j)
            if c <= n:
                return j
        return self.max_level

    @classmethod
    def covering(cls, lo, hi, dims):
        """The grid with the smallest boxes whose ``dims`` boxes span ``[lo, hi)`` per axis."""
        shift = 0
        while any((g << shift) < (top - bottom) for bottom, top, g in zip(lo, hi, dims)):
            shift += 1
        return cls(tuple(lo), shift, tuple(dims))

    def box_of(self, p):
        out = []
        for v, o, g in zip(p, self.origin, self.dims):
            b = (v - o) >> self.shift
            out.append(0 if b < 0 else g - 1 if b >= g else b)
        return tuple(out)

    def address(self, box):
        addr = 0
        for b, g in zip(reversed(box), reversed(self.dims)):
            addr = addr * g + b
        return addr

    def ring(self, centre, r):
        """In-grid boxes at Chebyshev distance ``r`` from ``centre``: z, then y, then x order."""
        if self.ndim == 2:
            cx, cy = centre
            gx, gy = self.dims
            for y in range(max(0, cy - r), min(gy, cy + r + 1)):
                if abs(y - cy) == r:
                    xs = range(max(0, cx - r), min(gx, cx + r + 1))
                else:
                    xs = [x for x in ((cx - r, cx + r) if r else (cx,)) if 0 <= x < gx]
                for x in xs:
                    yield (x, y)
        else:
            cx, cy, cz = centre
            gx, gy, gz = self.dims
            for z in range(max(0, cz - r), min(gz, cz + r + 1)):
                for y in range(max(0, cy - r), min(gy, cy + r + 1)):
                    if abs(z - cz) == r or abs(y - cy) == r:
                        xs = range(max(0, cx - r), min(gx, cx + r + 1))
                    else:
                        xs = [x for x in ((cx - r, cx + r) if r else (cx,)) if 0 <= x < gx]
                    for x in xs:
                        yield (x, y, z)

    def bound(self, s, centre, r):
        """Lower bound on the distance from ``s`` to any box outside rings 0..r, or None."""
        best = None
        for v, o, b, g in zip(s, self.origin, centre, self.dims):
            rel = v - o
            if b - r > 0:
                m = rel - ((b - r) << self.shift)
                best = m if best is None or m < best else best
            if b + r < g - 1:
                m = ((b + r + 1) << self.shift) - rel
                best = m if best is None or m < best else best
        return best

    def lower_bound(self, s, box):
        """``max(gap)**2``: a lower bound on the squared distance from ``s`` to any node in
        ``box`` (edge boxes unbounded outwards)."""
        worst = 0
        for v, o, b, g in zip(s, self.origin, box, self.dims):
            rel = v - o
            if b > 0 and rel < (b << self.shift):
                gap = (b << self.shift) - rel
            elif b < g - 1 and rel > ((b + 1) << self.shift) - 1:
                gap = rel - (((b + 1) << self.shift) - 1)
            else:
                continue
            if gap > worst:
                worst = gap
        return worst * worst


@dataclass
class SearchCost:
    """What one nearest query (or a sum of them) cost."""

    considered: int = 0  # boxes whose bound was tested
    box_reads: int = 0  # box-table reads (heads of boxes not skipped)
    node_reads: int = 0  # tree-memory reads while walking lists
    rings: int = 0  # rings searched

    def __iadd__(self, other):
        self.considered += other.considered
        self.box_reads += other.box_reads
        self.node_reads += other.node_reads
        self.rings += other.rings
        return self


class BoxTree:
    """Node positions in per-box linked lists on a refining box grid, with exact nearest search.

    Parameters
    ----------
    grid : BoxGrid
        The finest grid.
    capacity : int
        Maximum number of nodes.
    """

    def __init__(self, grid, capacity):
        if not isinstance(grid, BoxGrid):
            raise TypeError(f"Grid must be a BoxGrid, not {grid!r}")
        capacity = check_int(capacity, "Capacity", lo=1)
        self._finest = grid
        self._capacity = capacity
        self._level = grid.max_level
        self._grid = grid.level(self._level)
        self._head = [NULL] * self._grid.count
        self._next = []
        self._pos = []
        self.rebuilds = 0
        self.rebuild_reads = 0

    @property
    def finest(self):
        return self._finest

    @property
    def grid(self):
        """The grid of the current level."""
        return self._grid

    @property
    def level(self):
        return self._level

    @property
    def capacity(self):
        return self._capacity

    def __len__(self):
        return len(self._pos)

    @property
    def full(self):
        return len(self._pos) >= self._capacity

    def position(self, i):
        return self._pos[i]

    def box_list(self, address):
        """Node indices in one box of the current level, newest first."""
        out, i = [], self._head[address]
        while i != NULL:
            out.append(i)
            i = self._next[i]
        return out

    def _link(self, i):
        addr = self._grid.address(self._grid.box_of(self._pos[i]))
        self._next[i] = self._head[addr]
        self._head[addr] = i

    def insert(self, p):
        """Append a node at ``p``; returns its index. May rebuild the lists at a finer level."""
        if self.full:
            raise OverflowError(f"Tree is full ({self._capacity} nodes)")
        i = len(self._pos)
        self._pos.append(tuple(p))
        self._next.append(NULL)
        self._link(i)
        level = self._finest.level_for(len(self._pos))
        if level < self._level:
            self._level = level
            self._grid = self._finest.level(level)
            self._head = [NULL] * self._grid.count
            for j in range(len(self._pos)):
                self._link(j)
            self.rebuilds += 1
            self.rebuild_reads += len(self._pos)
        return i

    def nearest(self, s):
        """``(index, d2, SearchCost)`` of the nearest node to sample ``s``."""
        if not self._pos:
            raise ValueError("Nearest search in an empty tree")
        grid = self._grid
        head, nxt, pos = self._head, self._next, self._pos
        centre = grid.box_of(s)
        best_i, best_d2 = NULL, None
        cost = SearchCost()
        address, lower_bound = grid.address, grid.lower_bound
        r = 0
        while True:
            ring_best = best_d2
            for box in grid.ring(centre, r):
                cost.considered += 1
                if ring_best is not None and ring_best < lower_bound(s, box):
                    continue
                cost.box_reads += 1
                i = head[address(box)]
                while i != NULL:
                    cost.node_reads += 1
                    d2 = 0
                    for a, b in zip(s, pos[i]):
                        d2 += (a - b) * (a - b)
                    if best_d2 is None or d2 < best_d2 or (d2 == best_d2 and i < best_i):
                        best_i, best_d2 = i, d2
                    i = nxt[i]
            cost.rings += 1
            bound = grid.bound(s, centre, r)
            if bound is None or (best_d2 is not None and best_d2 < bound * bound):
                break
            r += 1
        return best_i, best_d2, cost
