"""One RRT core: the exact sequence of nodes it produces, and what it costs in memory reads.

The core's loop, which the gateware implements and this module defines::

    node 0 = start state (the root; its parent is itself, index 0)
    repeat:
        s   = sampler.next()                        # 1 + dims LFSR draws
        n   = tree.nearest(s)                       # box method: box reads + node reads
        new = kinematics.extend(state[n], s)        # 2 or 4 CORDIC operations
        if check_edge(map, pos(n), pos(new)) fails: # map reads, stops at the first hit
            rejections += 1; continue
        append new with parent n                    # 1 box read, 1 box write, 1 node write
    until the tree holds `capacity` nodes: the core is *full* and stops; it never wraps.

Every accepted node is emitted as a :class:`NodeRecord` ``(core, index, parent, state)``, the
root first. The order of records is the order of indices.
"""

from collections import namedtuple
from dataclasses import dataclass

from ..checks import check_int
from ..fixed import COORD
from ..maps.grid import MapError, OccupancyGrid
from .collision import check_edge
from .kinematics import Kinematics
from .lfsr import check_seed
from .nearest import BoxGrid, BoxTree
from .sampler import Region, Sampler

__all__ = [
    "NodeRecord",
    "CoreConfig",
    "CoreStats",
    "RrtCore",
    "default_box_dims",
    "default_boxes",
    "MAX_CAPACITY",
]

NodeRecord = namedtuple("NodeRecord", "core index parent state")

#: Largest tree the gateware indexes (index width 16 bits).
MAX_CAPACITY = 1 << 16


def default_box_dims(capacity, span, *, max_boxes=1 << 14):
    """Finest boxes per axis for a tree of ``capacity`` nodes over a region of ``span`` (raw).

    At most ``capacity`` boxes in all (the tree refines its grid to about one node per box as it
    grows, see :mod:`.nearest`), powers of two, made by repeatedly doubling the axis whose boxes
    are longest (lowest axis on ties) so boxes stay close to square.
    """
    target = max(1, min(max_boxes, capacity))
    dims = [1] * len(span)
    while _prod(dims) * 2 <= target:
        edges = [s / g for s, g in zip(span, dims)]
        a = max(range(len(dims)), key=lambda i: (edges[i], -i))
        if dims[a] >= 1024:
            break
        dims[a] *= 2
    return tuple(dims)


def default_boxes(capacity, region):
    """The finest box grid of a tree of ``capacity`` nodes sampling ``region``: the grid of
    :func:`default_box_dims` boxes covering it, one level coarser when it has ``capacity``
    boxes. A tree uses the finest level with at most as many boxes as nodes
    (:meth:`~.nearest.BoxGrid.level_for`), so a grid of ``capacity`` boxes is reached only by
    the insert that fills the tree, after its last search: starting one level coarser gives
    the same searches with a quarter (2-D) or an eighth (3-D) of the box table."""
    dims = default_box_dims(capacity, region.span)
    grid = BoxGrid.covering(region.lo, region.hi, dims)
    if _prod(dims) >= capacity and grid.max_level > 0:
        grid = grid.level(1)
    return grid


def _prod(v):
    out = 1
    for x in v:
        out *= x
    return out


@dataclass(frozen=True)
class CoreConfig:
    """Everything that determines one core's node sequence.

    ``start`` is a raw state of ``kinematics``; ``region`` where it samples; ``boxes`` the box
    grid of its nearest search (by default :func:`default_boxes`).
    """

    kinematics: Kinematics
    grid: OccupancyGrid
    seed: int
    start: tuple
    region: Region
    capacity: int
    boxes: BoxGrid | None = None
    goal: tuple | None = None
    goal_bias: int = 0
    core_id: int = 0

    def __post_init__(self):
        k = self.kinematics
        if not isinstance(k, Kinematics):
            raise TypeError(f"Kinematics must be a Kinematics, not {k!r}")
        if not isinstance(self.grid, OccupancyGrid):
            raise TypeError(f"Map must be an OccupancyGrid, not {self.grid!r}")
        if self.grid.ndim != k.dims:
            raise MapError(
                f"{k.name} kinematics needs a {k.dims}-D map; "
                f"{self.grid.name!r} is {self.grid.ndim}-D"
            )
        self.grid.check_on_chip()
        object.__setattr__(self, "seed", check_seed(self.seed))
        object.__setattr__(
            self, "capacity", check_int(self.capacity, "Capacity", lo=1, hi=MAX_CAPACITY)
        )
        object.__setattr__(self, "core_id", check_int(self.core_id, "Core id", lo=0, hi=255))
        start = k.check_state(tuple(self.start), "start state")
        object.__setattr__(self, "start", start)
        cell = tuple(v >> 8 for v in k.position(start))
        if self.grid.is_blocked(cell):
            where = ", ".join(f"{COORD.to_float(v):g}" for v in k.position(start))
            raise MapError(
                f"Start ({where}) of core {self.core_id} lies in a blocked cell "
                f"of {self.grid.name!r} or outside it"
            )
        if not isinstance(self.region, Region) or self.region.ndim != k.dims:
            raise ValueError(f"Region must be a {k.dims}-D Region, not {self.region!r}")
        extent = tuple(n << 8 for n in self.grid.shape)
        for a, (lo, hi, e) in enumerate(zip(self.region.lo, self.region.hi, extent)):
            if lo < 0 or hi > e:
                raise MapError(
                    f"Region of core {self.core_id} on axis {'xyz'[a]} "
                    f"({COORD.to_float(lo):g} to {COORD.to_float(hi):g} cells) "
                    f"leaves the map (0 to {COORD.to_float(e):g})"
                )
        if self.boxes is None:
            object.__setattr__(self, "boxes", default_boxes(self.capacity, self.region))
        elif not isinstance(self.boxes, BoxGrid) or self.boxes.ndim != k.dims:
            raise ValueError(f"Boxes must be a {k.dims}-D BoxGrid, not {self.boxes!r}")
        # The sampler validates goal and bias.
        Sampler(self.seed, self.region, goal=self.goal, goal_bias=self.goal_bias)

    def replace(self, **changes):
        from dataclasses import replace

        return replace(self, **changes)


@dataclass
class CoreStats:
    """Counters of one core's run (reads are memory reads; each costs the gateware a cycle)."""

    samples: int = 0
    rejections: int = 0
    boxes_considered: int = 0
    box_reads: int = 0
    node_reads: int = 0
    rings: int = 0
    map_reads: int = 0
    inserts: int = 0
    rebuilds: int = 0
    rebuild_reads: int = 0
    cordic_ops: int = 0

    def as_dict(self):
        return dict(self.__dict__)


class RrtCore:
    """The golden model of one core. ``grow(n)`` runs until the tree holds ``n`` nodes."""

    def __init__(self, config):
        if not isinstance(config, CoreConfig):
            raise TypeError(f"Config must be a CoreConfig, not {config!r}")
        self._cfg = config
        k = config.kinematics
        self._kin = k
        self._sampler = Sampler(
            config.seed, config.region, goal=config.goal, goal_bias=config.goal_bias
        )
        self._tree = BoxTree(config.boxes, config.capacity)
        self._blocked = config.grid.blocked
        self._shape = config.grid.shape
        self._states = []
        self._records = []
        self.stats = CoreStats()
        self._trace = None
        #: (SearchCost, map reads) of the last sample, None before the first.
        self.last_cost = None
        self._append(config.start, 0)

    @property
    def config(self):
        return self._cfg

    @property
    def records(self):
        """Accepted nodes so far, in index order (a list; do not modify)."""
        return self._records

    def __len__(self):
        return len(self._records)

    @property
    def full(self):
        return self._tree.full

    @property
    def tree(self):
        return self._tree

    def enable_trace(self):
        """Record one tuple per sample: ``(tree size, accepted, SearchCost, map_reads)``."""
        self._trace = []
        return self._trace

    def _append(self, state, parent):
        i = self._tree.insert(self._kin.position(state))
        self._states.append(state)
        rec = NodeRecord(self._cfg.core_id, i, parent, state)
        self._records.append(rec)
        return rec

    def step(self):
        """One sample: returns the new :class:`NodeRecord`, or None when it was rejected."""
        if self._tree.full:
            raise OverflowError(f"Core {self._cfg.core_id} is full ({self._cfg.capacity} nodes)")
        st = self.stats
        k = self._kin
        s = self._sampler.next()
        st.samples += 1
        size = len(self._records)
        n, _, cost = self._tree.nearest(s)
        st.boxes_considered += cost.considered
        st.box_reads += cost.box_reads
        st.node_reads += cost.node_reads
        st.rings += cost.rings
        node = self._states[n]
        new = k.extend(node, s)
        st.cordic_ops += k.cordic_ops
        ok, map_reads = check_edge(self._blocked, self._shape, k.position(node), k.position(new))
        st.map_reads += map_reads
        self.last_cost = (cost, map_reads)
        if self._trace is not None:
            self._trace.append((size, ok, cost, map_reads))
        if not ok:
            st.rejections += 1
            return None
        st.inserts += 1
        rec = self._append(new, n)
        st.rebuilds = self._tree.rebuilds
        st.rebuild_reads = self._tree.rebuild_reads
        return rec

    def grow(self, count, *, max_samples=None):
        """Step until ``count`` nodes (root included) or full; returns the records."""
        limit = None if max_samples is None else self.stats.samples + max_samples
        while len(self._records) < count and not self._tree.full:
            if limit is not None and self.stats.samples >= limit:
                break
            self.step()
        return self._records
