"""Which M of the N cores are combinatorial: the paper's area estimate ``A_comb``.

For core i with start cell ``node_i`` (paper, Eqs. "A_Comb" and "d_r")::

    d_r       = BFS distance from node_i to grid cell r
    A_comb(i) = A_map / sum_r d_r

* **Distances** are breadth-first (unit steps) over the map's free cells, between face
  neighbours: **4-connectivity in 2-D, 6-connectivity in 3-D** (the connectivity
  :func:`hybrid_rrt.maps.starts.reachable_free` uses). Blocked cells are never entered and have
  no distance. They are computed by :func:`scipy.sparse.csgraph.shortest_path` (unweighted) on
  the graph of free cells, for all starts at once.
* **A_map** is the number of free cells of the map (all of them, reachable or not), so
  ``A_comb(i)`` is ``A_map`` over the total BFS distance: large for a central start, small for
  one in a corner or at the end of a corridor. It has units of 1 / cell: with 16 K-means
  starts (seed 1) it ranges over 0.006-0.015 on the built-in 2-D maps (128 x 128) and
  0.014-0.028 on the 3-D ones (64 x 64 x 8), and ``alpha`` is on that scale.
* **Unreachable cells**: free cells that no path of free cells joins to a start (pockets sealed
  off from the main free area) are left out of that start's sum, and counted in
  :attr:`Tagging.unreachable`. Starts must lie in the main free component (as
  :func:`hybrid_rrt.maps.starts.decompose` places them), so every start has the same
  unreachable cells and the sums compare like with like. A start whose component has no other
  free cell (sum 0) is refused: its ``A_comb`` would be infinite.

The M cores with the largest ``A_comb`` are combinatorial; ties go to the lower core index. The
paper's condition ``mean(A_comb of those M) >= alpha`` is then checked: the top M have the
largest possible mean, so when they miss alpha no choice of M cores meets it. The result says so
(:attr:`Tagging.alpha_met` False) rather than raising, and gives :attr:`Tagging.alpha_max_m`,
the largest number of top cores whose mean still meets alpha (0 if not even the best core does).
"""

from __future__ import annotations

import math
import numbers

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import shortest_path

from ..checks import check_int
from ..maps.grid import MapError, OccupancyGrid
from ..maps.starts import Decomposition, explicit_starts

__all__ = ["bfs_distances", "Tagging", "tag_cores", "combinatorial_cores"]

# Starts per shortest_path call: bounds the float64 distance block to 64 * free cells.
_CHUNK = 64


def _check_grid(grid):
    if not isinstance(grid, OccupancyGrid):
        raise ValueError(f"Map must be an OccupancyGrid, not {grid!r}")
    return grid


def _start_cells(grid, starts):
    if isinstance(starts, Decomposition):
        starts = starts.starts
    if isinstance(starts, (str, bytes)) or not hasattr(starts, "__iter__"):
        raise ValueError(f"Starts must be a sequence of cells, not {starts!r}")
    cells = explicit_starts(grid, list(starts))
    if not cells:
        raise ValueError("Starts must name at least one cell")
    return cells


def _free_graph(grid):
    """``(index, graph)``: array-order map of free cells to node numbers (-1 for blocked) and
    the symmetric CSR adjacency of face-neighbouring free cells."""
    free = ~grid.blocked
    index = np.full(free.shape, -1, dtype=np.int64)
    count = int(free.sum())
    index[free] = np.arange(count)
    rows, cols = [], []
    for ax in range(free.ndim):
        lo = [slice(None)] * free.ndim
        hi = [slice(None)] * free.ndim
        lo[ax] = slice(0, -1)
        hi[ax] = slice(1, None)
        both = free[tuple(lo)] & free[tuple(hi)]
        rows.append(index[tuple(lo)][both])
        cols.append(index[tuple(hi)][both])
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    data = np.ones(r.size, dtype=np.int8)
    graph = sparse.coo_matrix((data, (r, c)), shape=(count, count)).tocsr()
    return index, graph


def _distances(graph, ids):
    """Float distances (inf when unreachable) from nodes ``ids``, in chunks."""
    for k in range(0, len(ids), _CHUNK):
        yield shortest_path(graph, directed=False, unweighted=True, indices=ids[k : k + _CHUNK])


def bfs_distances(grid: OccupancyGrid, starts):
    """BFS distances from each start to every cell: an int64 array of shape
    ``(N,) + grid.blocked.shape`` (array order ``[y, x]`` / ``[z, y, x]``), -1 for blocked and
    unreachable cells. Starts are cells ``(x, y[, z])`` in the main free component, or a
    :class:`~hybrid_rrt.maps.starts.Decomposition`."""
    grid = _check_grid(grid)
    cells = _start_cells(grid, starts)
    index, graph = _free_graph(grid)
    ids = np.array([index[c[::-1]] for c in cells], dtype=np.int64)
    out = np.full((len(cells),) + grid.blocked.shape, -1, dtype=np.int64)
    free = index >= 0
    row = 0
    for block in _distances(graph, ids):
        d = np.where(np.isinf(block), -1, block).astype(np.int64)
        for k in range(block.shape[0]):
            out[row][free] = d[k]
            row += 1
    return out


class Tagging:
    """The result of :func:`tag_cores`.

    Per core (tuples indexed by core): ``starts``, ``distance_sums`` (``sum_r d_r``),
    ``reachable`` (free cells reached, the start included), ``unreachable`` (free cells not
    reached) and ``a_comb``. Overall: ``n``, ``m``, ``connectivity`` (4 or 6), ``a_map``
    (free cells), ``ranking`` (all cores by decreasing ``A_comb``, ties to the lower index),
    ``combinatorial`` and ``hierarchical`` (core indices, ascending), ``mean_area`` (mean
    ``A_comb`` of the combinatorial cores), ``alpha`` (None when not given), ``alpha_met``
    (None without alpha) and ``alpha_max_m`` (None without alpha).
    """

    def __init__(
        self, *, starts, distance_sums, reachable, unreachable, a_map, connectivity, m, alpha
    ):
        self._starts = tuple(tuple(s) for s in starts)
        self._sums = tuple(int(v) for v in distance_sums)
        self._reachable = tuple(int(v) for v in reachable)
        self._unreachable = tuple(int(v) for v in unreachable)
        self._a_map = int(a_map)
        self._connectivity = connectivity
        a = self._a_map / np.asarray(self._sums, dtype=np.float64)
        self._a_comb = tuple(float(v) for v in a)
        order = np.argsort(-a, kind="stable")
        self._ranking = tuple(int(i) for i in order)
        self._m = m
        self._combinatorial = tuple(sorted(self._ranking[:m]))
        self._hierarchical = tuple(sorted(self._ranking[m:]))
        top_means = np.cumsum(a[order]) / np.arange(1, len(a) + 1)
        self._mean_area = float(top_means[m - 1])
        self._alpha = alpha
        if alpha is None:
            self._alpha_met = None
            self._alpha_max_m = None
        else:
            self._alpha_met = bool(self._mean_area >= alpha)
            ok = np.flatnonzero(top_means >= alpha)
            self._alpha_max_m = int(ok[-1] + 1) if ok.size else 0

    starts = property(lambda self: self._starts)
    distance_sums = property(lambda self: self._sums)
    reachable = property(lambda self: self._reachable)
    unreachable = property(lambda self: self._unreachable)
    a_comb = property(lambda self: self._a_comb)
    a_map = property(lambda self: self._a_map)
    connectivity = property(lambda self: self._connectivity)
    ranking = property(lambda self: self._ranking)
    m = property(lambda self: self._m)
    combinatorial = property(lambda self: self._combinatorial)
    hierarchical = property(lambda self: self._hierarchical)
    mean_area = property(lambda self: self._mean_area)
    alpha = property(lambda self: self._alpha)
    alpha_met = property(lambda self: self._alpha_met)
    alpha_max_m = property(lambda self: self._alpha_max_m)

    @property
    def n(self):
        return len(self._starts)

    def as_dict(self):
        return {
            "n": self.n,
            "m": self._m,
            "connectivity": self._connectivity,
            "a_map": self._a_map,
            "starts": [list(s) for s in self._starts],
            "a_comb": list(self._a_comb),
            "distance_sums": list(self._sums),
            "unreachable": list(self._unreachable),
            "combinatorial_cores": list(self._combinatorial),
            "hierarchical_cores": list(self._hierarchical),
            "mean_a_comb": self._mean_area,
            "alpha": self._alpha,
            "alpha_met": self._alpha_met,
            "alpha_max_m": self._alpha_max_m,
        }

    def __repr__(self):
        return (
            f"Tagging(N={self.n}, M={self._m}, combinatorial={list(self._combinatorial)}, "
            f"mean A_comb {self._mean_area:.4g})"
        )


def _check_alpha(alpha):
    if alpha is None:
        return None
    if (
        isinstance(alpha, bool)
        or not isinstance(alpha, numbers.Real)
        or not math.isfinite(float(alpha))
        or alpha < 0
    ):
        raise ValueError(f"Alpha must be a non-negative finite number, not {alpha!r}")
    return float(alpha)


def tag_cores(grid: OccupancyGrid, starts, m: int, alpha: float | None = None) -> Tagging:
    """Tag the M cores with the largest ``A_comb`` as combinatorial (module docstring).

    Parameters
    ----------
    grid : OccupancyGrid
        2-D or 3-D map.
    starts : sequence of cells or Decomposition
        One start cell ``(x, y[, z])`` per core, in the main free component, all distinct (as
        :func:`hybrid_rrt.maps.starts.explicit_starts` checks them).
    m : int
        Number of combinatorial cores, from 1 to N.
    alpha : float or None
        The paper's threshold on the mean ``A_comb`` of the combinatorial cores; checked and
        reported, never raised.

    Returns
    -------
    Tagging
        The combinatorial cores and every core's ``A_comb``.
    """
    grid = _check_grid(grid)
    cells = _start_cells(grid, starts)
    n = len(cells)
    m = check_int(m, "Number of combinatorial cores", lo=1, hi=n)
    alpha = _check_alpha(alpha)
    index, graph = _free_graph(grid)
    a_map = graph.shape[0]
    ids = np.array([index[c[::-1]] for c in cells], dtype=np.int64)
    sums, reach = [], []
    for block in _distances(graph, ids):
        ok = np.isfinite(block)
        sums.extend(np.where(ok, block, 0).sum(axis=1).astype(np.int64).tolist())
        reach.extend(ok.sum(axis=1).tolist())
    for i, s in enumerate(sums):
        if s == 0:
            raise MapError(
                f"Start {i} {cells[i]} reaches no other free cell of map "
                f"{grid.name!r}, so its A_comb is undefined"
            )
    return Tagging(
        starts=cells,
        distance_sums=sums,
        reachable=reach,
        unreachable=[a_map - r for r in reach],
        a_map=a_map,
        connectivity=4 if grid.ndim == 2 else 6,
        m=int(m),
        alpha=alpha,
    )


def combinatorial_cores(plan, m: int) -> tuple[int, ...]:
    """The hybrid's M combinatorial cores of exploration plan ``plan``: the one place that
    decides it, for the library (:class:`~hybrid_rrt.gateware.system.RrtSystem`'s default), the
    command line, the benchmarks and the Zedboard build.

    ``range(m)`` when M is 0 or N (no choice to make), else the M cores whose starts have the
    largest BFS area ``A_comb`` (:func:`tag_cores` on the plan's grid and start cells). Returns a
    sorted tuple of core indices.
    """
    n = plan.n
    m = check_int(m, "Number of combinatorial cores", lo=0, hi=n)
    if m in (0, n):
        return tuple(range(m))
    cells = tuple(tuple(v >> 8 for v in c.kinematics.position(c.start)) for c in plan.configs)
    return tuple(sorted(tag_cores(plan.grid, cells, int(m)).combinatorial))
