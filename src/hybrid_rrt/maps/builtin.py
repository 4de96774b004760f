"""The built-in maps: Map 1 (scattered obstacles), Map 2 (narrow passages), Map 3 (rooms).

Each comes as a 2-D map (128 x 128 cells, one RAMB18) for the differential-drive robot and a
3-D map (64 x 64 x 8 cells, one RAMB36) for the quad-copter and the fixed-wing aircraft. ``map1``
names the family; ``map1-2d`` and ``map1-3d`` name one member. The files under ``data/`` are made
by :mod:`hybrid_rrt.maps.generate`.
"""

from __future__ import annotations

import functools
import os

from .grid import MapError, OccupancyGrid
from .io import load_array, load_ros_map

__all__ = ["BUILTIN_NAMES", "BUILTIN_FAMILIES", "builtin_map", "describe_builtin"]

_DATA = os.path.join(os.path.dirname(__file__), "data")
BUILTIN_FAMILIES = ("map1", "map2", "map3")
_DESCRIPTIONS = {
    "map1": "scattered obstacles",
    "map2": "narrow passages",
    "map3": "rooms joined by doors",
}
BUILTIN_NAMES = BUILTIN_FAMILIES + tuple(f"{f}-{d}" for f in BUILTIN_FAMILIES for d in ("2d", "3d"))


@functools.cache
def _load(family, dims):
    if dims == 2:
        grid = load_ros_map(os.path.join(_DATA, family + ".yaml"))
        return grid.with_name(family)
    grid = load_array(os.path.join(_DATA, family + "-3d.npy"), resolution=0.1, name=family + "-3d")
    return grid


def builtin_map(name: str, *, dims: int | None = None) -> OccupancyGrid:
    """The built-in map ``name``; for a family name, ``dims`` (2 or 3) picks the member (2)."""
    name = name.lower()
    if name not in BUILTIN_NAMES:
        raise MapError(f"Unknown built-in map {name!r}; choose from {', '.join(BUILTIN_NAMES)}")
    family, _, suffix = name.partition("-")
    if suffix:
        want = 2 if suffix == "2d" else 3
        if dims is not None and dims != want:
            raise MapError(f"Map {name!r} is {want}-D, but a {dims}-D map is needed")
        dims = want
    if dims is None:
        dims = 2
    if dims not in (2, 3):
        raise MapError(f"Map dimensions must be 2 or 3, not {dims!r}")
    return _load(family, dims)


def describe_builtin() -> list[tuple]:
    """Rows ``(name, dims, shape, description, bram)`` of every built-in map."""
    rows = []
    for family in BUILTIN_FAMILIES:
        for dims in (2, 3):
            g = builtin_map(family, dims=dims)
            rows.append((g.name, dims, g.shape, _DESCRIPTIONS[family], g.bram))
    return rows
