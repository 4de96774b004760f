"""Start nodes and sampling regions of N cores (the paper's exploratory decomposition).

* **Reachable free space**: the largest connected component of free cells, 4-connected in 2-D
  and 6-connected in 3-D (face neighbours: a robot moves between cells through a shared face).
  Starts are always placed in it, so every core can reach every other core's start.
* **K-means starts** (the paper's seeding): K-means with N clusters over the centres of the
  reachable free cells (``scipy.cluster.vq.kmeans2``, k-means++ initialisation, seeded), each
  centre snapped to the nearest reachable free cell not already taken. Deterministic for a seed.
* **Random starts**: N distinct reachable free cells drawn uniformly with the seed.
* **Regions**: each free cell of the reachable space belongs to its nearest start (a Voronoi
  partition, ties to the lower core index); a core samples in the bounding box of its cells
  (``"voronoi"``, the default), or everywhere (``"map"``).

Starts are returned as integer cells; :func:`start_states` turns them into raw states at the
cell centres with all angles 0.
"""

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.cluster.vq import kmeans2
from scipy.spatial import cKDTree

from ..checks import check_int
from .grid import MapError

__all__ = [
    "Decomposition",
    "reachable_free",
    "kmeans_starts",
    "random_starts",
    "decompose",
    "explicit_starts",
]


@dataclass(frozen=True)
class Decomposition:
    """Start cells and sampling regions (cell bounds ``[lo, hi)``) of N cores."""

    starts: tuple  # N tuples of ints (x, y[, z])
    regions: tuple  # N pairs (lo, hi) of int tuples
    method: str

    @property
    def n(self):
        return len(self.starts)


def reachable_free(grid):
    """Bool mask (array order) of the largest connected free component."""
    free = ~grid.blocked
    structure = ndimage.generate_binary_structure(free.ndim, 1)
    labels, count = ndimage.label(free, structure=structure)
    if count == 0:
        raise MapError(f"Map {grid.name!r} has no free cell")
    sizes = ndimage.sum_labels(free, labels, index=np.arange(1, count + 1))
    return labels == 1 + int(np.argmax(sizes))


def _cells_xyz(mask):
    """(n, dims) int array of cell coordinates in (x, y[, z]) order of a mask's True cells."""
    return np.argwhere(mask)[:, ::-1].astype(np.int64)


def _check_n(n, available, grid):
    n = check_int(n, "Number of cores", lo=1, error=MapError)
    if n > available:
        raise MapError(
            f"Map {grid.name!r} has {available} reachable free cells, fewer than {n} cores"
        )
    return n


def _snap_unique(points, cells):
    """For each point, the nearest cell of ``cells`` not already taken (in point order)."""
    tree = cKDTree(cells)
    taken = set()
    out = []
    for p in points:
        k = min(len(cells), 8)
        while True:
            _, idx = tree.query(p, k=k)
            idx = np.atleast_1d(idx)
            free = [int(i) for i in idx if int(i) not in taken]
            if free:
                out.append(free[0])
                taken.add(free[0])
                break
            if k >= len(cells):
                raise MapError("Not enough free cells for distinct starts")
            k = min(len(cells), k * 4)
    return cells[out]


def kmeans_starts(grid, n, seed):
    """N start cells by K-means over the reachable free cells (see the module docstring)."""
    cells = _cells_xyz(reachable_free(grid))
    n = _check_n(n, len(cells), grid)
    data = cells.astype(np.float64) + 0.5
    rng = np.random.default_rng(seed)
    if n == 1:
        centres = data.mean(axis=0, keepdims=True)
    else:
        centres, _ = kmeans2(data, n, iter=20, minit="++", seed=rng, missing="warn")
    return [tuple(int(v) for v in c) for c in _snap_unique(centres, cells)]


def random_starts(grid, n, seed):
    """N distinct reachable free cells, uniformly at random."""
    cells = _cells_xyz(reachable_free(grid))
    n = _check_n(n, len(cells), grid)
    rng = np.random.default_rng(seed)
    pick = rng.choice(len(cells), size=n, replace=False)
    return [tuple(int(v) for v in cells[i]) for i in pick]


def explicit_starts(grid, starts):
    """Validate user-given start cells (ints or floats, in cells)."""
    out = []
    reach = reachable_free(grid)
    for i, s in enumerate(starts):
        s = tuple(float(v) if isinstance(v, (float, np.floating)) else v for v in s)
        if len(s) != grid.ndim:
            raise MapError(f"Start {i} needs {grid.ndim} coordinates, not {len(s)}")
        try:
            cell = tuple(int(np.floor(float(v))) for v in s)
        except (TypeError, ValueError):
            raise MapError(f"Start {i} must be numbers, not {s!r}") from None
        if not grid.in_bounds(cell):
            raise MapError(
                f"Start {i} {s} lies outside map {grid.name!r} "
                f"({'x'.join(map(str, grid.shape))} cells)"
            )
        if grid.is_blocked(cell):
            raise MapError(f"Start {i} {s} lies inside an obstacle of map {grid.name!r}")
        if not reach[cell[::-1]]:
            raise MapError(f"Start {i} {s} is free but cut off from the map's main free area")
        out.append(cell)
    if len(set(out)) != len(out):
        raise MapError("Two starts share a cell")
    return out


def voronoi_regions(grid, starts):
    """Bounding box ``(lo, hi)`` (cells) of each start's Voronoi cells in the reachable space."""
    cells = _cells_xyz(reachable_free(grid))
    centres = np.asarray(starts, dtype=np.float64) + 0.5
    _, owner = cKDTree(centres).query(cells.astype(np.float64) + 0.5, k=1)
    regions = []
    for i, s in enumerate(starts):
        mine = cells[owner == i]
        if len(mine) == 0:  # cannot happen (a start owns its own cell); guard
            mine = np.asarray([s])
        lo = tuple(int(v) for v in mine.min(axis=0))
        hi = tuple(int(v) + 1 for v in mine.max(axis=0))
        regions.append((lo, hi))
    return regions


def decompose(grid, n, *, seed=1, starts="kmeans", regions="voronoi"):
    """Starts and regions of ``n`` cores. ``starts``: "kmeans", "random" or a list of cells."""
    if isinstance(starts, str):
        if starts == "kmeans":
            cells = kmeans_starts(grid, n, seed)
        elif starts == "random":
            cells = random_starts(grid, n, seed)
        else:
            raise MapError(f"Starts must be kmeans, random or a list of cells, not {starts!r}")
        method = starts
    else:
        cells = explicit_starts(grid, starts)
        if len(cells) != n:
            raise MapError(f"{len(cells)} starts given for {n} cores")
        method = "explicit"
    if regions == "voronoi":
        regs = voronoi_regions(grid, cells)
    elif regions == "map":
        regs = [((0,) * grid.ndim, tuple(grid.shape))] * len(cells)
    else:
        raise MapError(f"Regions must be voronoi or map, not {regions!r}")
    return Decomposition(tuple(cells), tuple(regs), method)
