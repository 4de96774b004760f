"""Occupancy grids: the maps RRT cores check collisions against.

A map is a 2-D or 3-D grid of square (cubic) cells, each *free* or *blocked*. The accelerator's
coordinate unit is one cell: a Q24.8 coordinate's integer part is the cell index, so cell
``(i, j)`` covers ``[i, i+1) x [j, j+1)``. ``resolution`` (metres per cell) and ``origin`` (metres,
the lower-left corner of cell (0, 0)) only relate cells to the world; the hardware never sees them.

Arrays are indexed ``[y, x]`` (2-D) or ``[z, y, x]`` (3-D) with row ``y = 0`` at the *bottom* (the
ROS convention: the YAML ``origin`` is the pose of the lower-left pixel). ``shape`` is given in
``(x, y[, z])`` order.

In block RAM a map is stored one bit per cell (1 = blocked), at address ``x + X * (y + Y * z)``
where ``X, Y, Z`` are the dimensions rounded up to powers of two; padding cells are blocked, and
anything outside the grid is a collision. :attr:`OccupancyGrid.bram` gives the cost.
"""

import math
import numbers
import os

import numpy as np

from ..checks import check_int
from ..util import pow2_ceil

__all__ = ["MapError", "OccupancyGrid", "pow2_ceil"]

#: Largest grid edge the gateware addresses (cells). Coordinates stay below 2**17 raw, so
#: coordinate differences fit the 18-bit DSP48E1 port. Larger maps load, but must be resampled
#: before they go on chip (:meth:`OccupancyGrid.check_on_chip`).
MAX_EDGE = 512
#: Largest grid edge accepted at all (a loaded file); bigger inputs are refused as malformed.
MAX_FILE_EDGE = 16384
RAMB18_BITS = 16 * 1024
RAMB36_BITS = 32 * 1024


class MapError(ValueError):
    """A map, map file or map-related argument is invalid. The message is one line."""


def _as_float(value, what):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise MapError(f"{what} must be a number, not {value!r}") from None
    if not math.isfinite(v):
        raise MapError(f"{what} must be finite, not {value!r}")
    return v


class OccupancyGrid:
    """A binary occupancy grid (True = blocked).

    Parameters
    ----------
    blocked : array-like of bool, shape (Y, X) or (Z, Y, X)
        Blocked cells, row 0 at the bottom.
    resolution : float
        Metres per cell, between 1e-4 and 1e3.
    origin : sequence of float
        World position (metres) of the lower-left corner of cell (0, 0); 2 or 3 numbers (a ROS
        yaw, if given as a third number of a 2-D map, is ignored as map_server users do).
    name : str
        A label for messages and plots.
    """

    def __init__(self, blocked, *, resolution=1.0, origin=None, name="map"):
        arr = np.asarray(blocked)
        if arr.dtype != np.bool_:
            if not np.issubdtype(arr.dtype, np.integer) and not np.issubdtype(
                arr.dtype, np.floating
            ):
                raise MapError(f"Map {name!r} must be a boolean or numeric array, not {arr.dtype}")
            if np.issubdtype(arr.dtype, np.floating) and not np.all(np.isfinite(arr)):
                raise MapError(f"Map {name!r} contains non-finite values")
            arr = arr != 0
        if arr.ndim not in (2, 3):
            raise MapError(
                f"Map {name!r} must be a 2-D or 3-D array, not {arr.ndim}-D with shape {arr.shape}"
            )
        if min(arr.shape) < 1:
            raise MapError(f"Map {name!r} must not be empty (shape {arr.shape})")
        if max(arr.shape) > MAX_FILE_EDGE:
            raise MapError(
                f"Map {name!r} has shape {arr.shape[::-1]} cells, more than "
                f"{MAX_FILE_EDGE} per axis"
            )
        res = _as_float(resolution, "Resolution")
        if not 1e-4 <= res <= 1e3:
            raise MapError(
                f"Resolution must be between 0.0001 and 1000 metres per cell, not {res!r}"
            )
        if origin is None:
            origin = (0.0,) * arr.ndim
        origin = tuple(_as_float(o, "Origin coordinate") for o in origin)
        if arr.ndim == 2 and len(origin) == 3:
            origin = origin[:2]
        if len(origin) != arr.ndim:
            raise MapError(
                f"Origin of a {arr.ndim}-D map needs {arr.ndim} numbers, not {len(origin)}"
            )
        self._blocked = np.ascontiguousarray(arr, dtype=np.bool_)
        self._blocked.setflags(write=False)
        self._resolution = res
        self._origin = origin
        self._name = str(name)

    # -- properties -----------------------------------------------------------------------------
    @property
    def blocked(self):
        """Read-only bool array, ``[y, x]`` or ``[z, y, x]``."""
        return self._blocked

    @property
    def free(self):
        return ~self._blocked

    @property
    def ndim(self):
        return self._blocked.ndim

    @property
    def shape(self):
        """Cells per axis in ``(x, y[, z])`` order."""
        return tuple(self._blocked.shape[::-1])

    @property
    def resolution(self):
        return self._resolution

    @property
    def origin(self):
        return self._origin

    @property
    def name(self):
        return self._name

    @property
    def storage_shape(self):
        """Power-of-two dimensions ``(x, y[, z])`` of the block-RAM image."""
        return tuple(pow2_ceil(n) for n in self.shape)

    @property
    def storage_bits(self):
        return int(np.prod(self.storage_shape))

    @property
    def bram(self):
        """Block-RAM cost of one copy of this map (1-bit-wide BRAM configurations)."""
        bits = self.storage_bits
        return {
            "bits": bits,
            "ramb18": -(-bits // RAMB18_BITS),
            "ramb36": -(-bits // RAMB36_BITS),
            "fits_ramb18": bits <= RAMB18_BITS,
            "fits_ramb36": bits <= RAMB36_BITS,
        }

    def check_on_chip(self):
        """Raise :class:`MapError` unless the gateware can address this grid."""
        if max(self.shape) > MAX_EDGE:
            dims = "x".join(str(n) for n in self.shape)
            raise MapError(
                f"Map {self._name!r} is {dims} cells; the gateware addresses at most "
                f"{MAX_EDGE} cells per axis (resample it, e.g. --grid 128)"
            )
        return self

    @property
    def free_fraction(self):
        return float(np.mean(~self._blocked))

    def __repr__(self):
        dims = "x".join(str(n) for n in self.shape)
        return (
            f"OccupancyGrid({self._name!r}, {dims} cells, {self._resolution:g} m/cell, "
            f"{100 * self.free_fraction:.1f}% free)"
        )

    def __eq__(self, other):
        return (
            isinstance(other, OccupancyGrid)
            and other.shape == self.shape
            and bool(np.array_equal(other.blocked, self._blocked))
            and other.resolution == self.resolution
            and other.origin == self.origin
        )

    __hash__ = None  # type: ignore[assignment]  # equal grids compare by value: unhashable

    # -- queries --------------------------------------------------------------------------------
    def in_bounds(self, cell):
        """Whether integer cell ``(x, y[, z])`` lies inside the grid."""
        return all(0 <= int(c) < n for c, n in zip(cell, self.shape))

    def is_blocked(self, cell):
        """Blocked test of one integer cell; outside the grid counts as blocked."""
        if len(cell) != self.ndim:
            raise MapError(
                f"A cell of a {self.ndim}-D map has {self.ndim} coordinates, not {len(cell)}"
            )
        if not self.in_bounds(cell):
            return True
        return bool(self._blocked[tuple(int(c) for c in cell[::-1])])

    def storage_image(self):
        """Bool array ``[Z][Y][X]`` (or ``[Y][X]``) of the padded BRAM image, padding blocked."""
        out = np.ones(self.storage_shape[::-1], dtype=np.bool_)
        out[tuple(slice(0, n) for n in self._blocked.shape)] = self._blocked
        return out

    def storage_words(self):
        """The BRAM image as a flat list of bits in address order ``x + X*(y + Y*z)``."""
        return self.storage_image().ravel().astype(np.uint8).tolist()

    def cell_to_world(self, cell):
        """World coordinates (metres) of a point given in cells (floats allowed)."""
        return tuple(o + self._resolution * float(c) for o, c in zip(self._origin, cell))

    def world_to_cell(self, point):
        """Cell coordinates (floats) of a world point in metres."""
        if len(point) != self.ndim:
            raise MapError(
                f"A point of a {self.ndim}-D map has {self.ndim} coordinates, not {len(point)}"
            )
        return tuple(
            (_as_float(p, "Point coordinate") - o) / self._resolution
            for p, o in zip(point, self._origin)
        )

    # -- transformations ------------------------------------------------------------------------
    def resample(self, cells):
        """Conservatively coarsen the grid to at most ``cells`` cells per axis.

        Cells stay square: the coarse cell edge is ``s = max(n_i / cells_i)`` fine cells (s >= 1,
        not necessarily an integer). A coarse cell is blocked if *any* fine cell it overlaps,
        even partly, is blocked (unknown is already blocked), or if it reaches past the fine map.
        The result keeps the origin and has resolution ``resolution * s``; its shape is
        ``ceil(n_i / s)`` per axis.
        """
        if isinstance(cells, numbers.Integral):
            cells = (cells,) * self.ndim
        cells = tuple(cells)
        if len(cells) != self.ndim:
            raise MapError(
                f"Resampling a {self.ndim}-D map needs {self.ndim} sizes, not {len(cells)}"
            )
        cells = tuple(check_int(c, "Grid size", lo=1, error=MapError) for c in cells)
        for c in cells:
            if c > MAX_EDGE:
                raise MapError(f"Grid size must be at most {MAX_EDGE} cells per axis, not {c}")
        # The scale s = p / q exactly (integers): the largest n_i / c_i.
        p, q = self.shape[0], cells[0]
        for n, c in zip(self.shape[1:], cells[1:]):
            if n * q > p * c:
                p, q = n, c
        if p <= q:
            return self
        scale = p / q
        new_shape = tuple(-(-n * q // p) for n in self.shape)
        # Integral image of blocked cells, with one leading zero per axis.
        integral = self._blocked.astype(np.int64)
        for ax in range(integral.ndim):
            integral = np.cumsum(integral, axis=ax)
        integral = np.pad(integral, [(1, 0)] * integral.ndim)
        # Per array axis ([z,] y, x): for every coarse index, the fine range [lo, hi) it overlaps
        # and whether it reaches past the fine map.
        rs = []
        for n_fine, n_coarse in zip(self.shape[::-1], new_shape[::-1]):
            i = np.arange(n_coarse, dtype=np.int64)
            lo = (i * p) // q  # floor(i * s)
            hi = -((-(i + 1) * p) // q)  # ceil((i + 1) * s)
            rs.append((np.minimum(lo, n_fine), np.minimum(hi, n_fine), hi > n_fine))
        grids = np.meshgrid(*[np.arange(len(r[0])) for r in rs], indexing="ij")
        total = np.zeros(grids[0].shape, dtype=np.int64)
        for corner in range(1 << self.ndim):  # inclusion-exclusion over box corners
            idx, sign = [], 1
            for ax, (lo, hi, _) in enumerate(rs):
                if corner >> ax & 1:
                    idx.append(hi[grids[ax]])
                else:
                    idx.append(lo[grids[ax]])
                    sign = -sign
            total += sign * integral[tuple(idx)]
        coarse = total > 0
        for ax in range(self.ndim):
            outside = rs[ax][2]
            sl = [np.newaxis] * self.ndim
            sl[ax] = slice(None)
            coarse |= outside[tuple(sl)]
        return OccupancyGrid(
            coarse, resolution=self._resolution * scale, origin=self._origin, name=self._name
        )

    def extrude(self, levels):
        """A 3-D map from a 2-D one: obstacles become full-height columns over ``levels`` cells.

        The grid's vertical bounds act as floor and ceiling (outside the grid is a collision).
        """
        if self.ndim != 2:
            raise MapError(f"Only a 2-D map can be extruded, {self._name!r} is {self.ndim}-D")
        levels = check_int(levels, "Levels", lo=1, hi=MAX_EDGE, error=MapError)
        vol = np.broadcast_to(self._blocked, (levels,) + self._blocked.shape).copy()
        return OccupancyGrid(
            vol, resolution=self._resolution, origin=self._origin + (0.0,), name=self._name
        )

    def with_name(self, name):
        return OccupancyGrid(
            self._blocked, resolution=self._resolution, origin=self._origin, name=name
        )

    # -- persistence ----------------------------------------------------------------------------
    def save(self, path):
        """Save as a map_server pair (``.yaml`` + ``.pgm``, 2-D) or a ``.npy`` array (3-D);
        returns the path written (the ``.yaml`` of a pair)."""
        path = os.fspath(path)
        if self.ndim == 3 or path.endswith(".npy"):
            if not path.endswith(".npy"):
                raise MapError("A 3-D map is saved as .npy")
            np.save(path, self.blocked)
            return path
        if not path.endswith((".yaml", ".yml")):
            raise MapError("A 2-D map is saved as a map_server .yaml (with a .pgm beside it)")
        from PIL import Image

        pgm = os.path.splitext(path)[0] + ".pgm"
        img = np.where(self.blocked[::-1], 0, 254).astype(np.uint8)
        Image.fromarray(img, mode="L").save(pgm)
        ox, oy = self.origin
        with open(path, "w", encoding="utf-8") as f:
            f.write(
                f"image: {os.path.basename(pgm)}\nmode: trinary\n"
                f"resolution: {self.resolution!r}\norigin: [{ox!r}, {oy!r}, 0.0]\n"
                f"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
            )
        return path

    def __getstate__(self):
        return {
            "blocked": np.array(self._blocked),
            "resolution": self._resolution,
            "origin": self._origin,
            "name": self._name,
        }

    def __setstate__(self, state):
        self.__init__(
            state["blocked"],
            resolution=state["resolution"],
            origin=state["origin"],
            name=state["name"],
        )
