"""One entry point for every kind of map: :func:`load_map`.

It sits above :mod:`~hybrid_rrt.maps.io` (files) and :mod:`~hybrid_rrt.maps.builtin` (the
built-in maps, which are files read through :mod:`~hybrid_rrt.maps.io`), so the map modules
import each other in one direction only: ``grid`` < ``io`` < ``builtin`` < ``load``.
"""

from __future__ import annotations

import os

import numpy as np

from .builtin import BUILTIN_NAMES, builtin_map
from .grid import MapError, OccupancyGrid
from .io import load_array, load_image, load_ros_map

__all__ = ["load_map"]


def load_map(spec: str | os.PathLike | np.ndarray | OccupancyGrid, **kwargs) -> OccupancyGrid:
    """A map from a built-in name, a map_server ``.yaml``, an image or a ``.npy`` file.

    An :class:`OccupancyGrid` or a NumPy array is accepted as it is.
    """
    if isinstance(spec, OccupancyGrid):
        return spec
    if isinstance(spec, np.ndarray):
        return load_array(spec, **kwargs)
    if not isinstance(spec, (str, os.PathLike)):
        raise MapError(f"Map must be a name, a path or an array, not {spec!r}")
    spec = os.fspath(spec)
    base = spec.lower()
    if base in BUILTIN_NAMES:
        return builtin_map(base, **kwargs)
    ext = os.path.splitext(spec)[1].lower()
    if ext in (".yaml", ".yml"):
        return load_ros_map(spec)
    if ext == ".npy":
        return load_array(spec, **kwargs)
    if ext in (".png", ".pgm", ".ppm", ".bmp", ".gif", ".tif", ".tiff"):
        return load_image(spec, **kwargs)
    if not os.path.exists(spec):
        raise MapError(
            f"Map {spec!r} is neither a built-in map ({', '.join(BUILTIN_NAMES)}) "
            f"nor an existing file"
        )
    raise MapError(
        f"Map file {spec} has an unknown type; use .yaml (map_server), .png/.pgm or .npy"
    )
