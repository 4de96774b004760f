"""Reading and writing maps: ROS map_server YAML + image, plain images, NumPy arrays.

ROS map_server semantics (wiki.ros.org/map_server, "Value Interpretation"): a pixel's colour ``x``
(0-255, the mean of its colour channels) becomes ``p = (255 - x) / 255`` (or ``p = x / 255`` when
``negate`` is 1); then

* ``trinary`` (default): ``p > occupied_thresh`` occupied, ``p < free_thresh`` free, else unknown;
* ``scale``: as trinary for the two ends, in-between values are graded occupancy, and a pixel
  with alpha < 255 is unknown;
* ``raw``: ``x`` itself is the occupancy in percent (0-100); values above 100 are unknown.
  Here ``p = x / 100`` is then compared with the thresholds like trinary.

A binary grid for collision checking can only say free or blocked, so **only free cells are free**:
occupied, unknown and graded (neither free nor occupied) cells are all blocked. That is the
conservative choice for a planner. The image's top row is the map's top (largest y).
"""

from __future__ import annotations

import math
import os

import numpy as np

from .grid import MapError, OccupancyGrid

__all__ = ["load_ros_map", "load_image", "load_array", "save_map", "interpret_pixels"]

_MODES = ("trinary", "scale", "raw")


def _read_image(path):
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as img:
            img.load()
            mode = img.mode
            if mode in ("1", "L", "P", "I", "I;16", "F"):
                if mode == "P":
                    img = img.convert("RGBA")
                    mode = "RGBA"
                else:
                    arr = np.asarray(img, dtype=np.float64)
                    if mode in ("I", "I;16", "F"):
                        if arr.size and arr.max() > 255:
                            raise MapError(
                                f"Image {path} has {mode} pixels above 255; map images are 8-bit"
                            )
                    if mode == "1":
                        arr = arr * 255.0
                    return arr, None
            if mode in ("LA", "RGBA"):
                arr = np.asarray(img, dtype=np.float64)
                return arr[..., :-1].mean(axis=-1), arr[..., -1]
            arr = np.asarray(img.convert("RGB"), dtype=np.float64)
            return arr.mean(axis=-1), None
    except FileNotFoundError:
        raise MapError(f"Map image {path} does not exist") from None
    except IsADirectoryError:
        raise MapError(f"Map image {path} is a directory") from None
    except UnidentifiedImageError:
        raise MapError(f"Map image {path} is not a readable image") from None
    except OSError as exc:
        raise MapError(f"Map image {path} cannot be read: {exc}") from None


def interpret_pixels(
    colour, alpha=None, *, mode="trinary", negate=False, occupied_thresh=0.65, free_thresh=0.196
):
    """Blocked mask (True = blocked) of map_server pixels, image row order kept."""
    if mode not in _MODES:
        raise MapError(f"Map mode must be one of {', '.join(_MODES)}, not {mode!r}")
    occ = _as_thresh(occupied_thresh, "occupied_thresh")
    free = _as_thresh(free_thresh, "free_thresh")
    if free > occ:
        raise MapError(f"free_thresh ({free}) must not exceed occupied_thresh ({occ})")
    x = np.asarray(colour, dtype=np.float64)
    if mode == "raw":
        p = x / 100.0
        unknown = x > 100
    else:
        p = x / 255.0 if negate else (255.0 - x) / 255.0
        unknown = np.zeros(x.shape, dtype=bool)
        if mode == "scale" and alpha is not None:
            unknown = np.asarray(alpha) < 255
    is_free = (p < free) & ~unknown
    return ~is_free


def _as_thresh(value, what):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise MapError(f"{what} must be a number, not {value!r}") from None
    if not (math.isfinite(v) and 0.0 <= v <= 1.0):
        raise MapError(f"{what} must be between 0 and 1, not {value!r}")
    return v


def load_ros_map(path: str | os.PathLike) -> OccupancyGrid:
    """Load a map_server map from its YAML file."""
    import yaml

    try:
        with open(path, encoding="utf-8") as f:
            meta = yaml.safe_load(f)
    except FileNotFoundError:
        raise MapError(f"Map file {path} does not exist") from None
    except IsADirectoryError:
        raise MapError(f"Map file {path} is a directory") from None
    except UnicodeDecodeError:
        raise MapError(f"Map file {path} is not a text YAML file") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise MapError(f"Map file {path} is not valid YAML{where}") from None
    if not isinstance(meta, dict):
        raise MapError(f"Map file {path} must be a YAML mapping with image, resolution and origin")
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise MapError(f"Map file {path} lacks the required key {key!r}")
    image = meta["image"]
    if not isinstance(image, str) or not image:
        raise MapError(f"Map file {path}: image must be a file name, not {image!r}")
    origin = meta["origin"]
    if not isinstance(origin, (list, tuple)) or len(origin) not in (2, 3):
        raise MapError(f"Map file {path}: origin must be [x, y, yaw], not {origin!r}")
    negate = meta.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise MapError(f"Map file {path}: negate must be 0 or 1, not {negate!r}")
    mode = meta.get("mode", "trinary")
    if isinstance(mode, str):
        mode = mode.lower()
    image_path = image if os.path.isabs(image) else os.path.join(os.path.dirname(path), image)
    colour, alpha = _read_image(image_path)
    try:
        blocked = interpret_pixels(
            colour,
            alpha,
            mode=mode,
            negate=bool(negate),
            occupied_thresh=meta.get("occupied_thresh", 0.65),
            free_thresh=meta.get("free_thresh", 0.196),
        )
    except MapError as exc:
        raise MapError(f"Map file {path}: {exc}") from None
    name = os.path.splitext(os.path.basename(path))[0]
    try:
        return OccupancyGrid(
            blocked[::-1], resolution=meta["resolution"], origin=tuple(origin[:2]), name=name
        )
    except MapError as exc:
        raise MapError(f"Map file {path}: {exc}") from None


def load_image(
    path: str | os.PathLike,
    *,
    resolution: float = 1.0,
    origin: tuple[float, float] = (0.0, 0.0),
    **interpretation,
) -> OccupancyGrid:
    """Load a PNG/PGM/... image with map_server's trinary interpretation (or as given)."""
    colour, alpha = _read_image(path)
    blocked = interpret_pixels(colour, alpha, **interpretation)
    name = os.path.splitext(os.path.basename(path))[0]
    return OccupancyGrid(blocked[::-1], resolution=resolution, origin=origin, name=name)


def load_array(
    path_or_array, *, resolution: float = 1.0, origin=None, name: str | None = None
) -> OccupancyGrid:
    """Load a NumPy ``.npy`` file or array: nonzero/True = blocked, row 0 at the bottom."""
    if isinstance(path_or_array, (str, os.PathLike)):
        path = os.fspath(path_or_array)
        try:
            arr = np.load(path, allow_pickle=False)
        except FileNotFoundError:
            raise MapError(f"Map array {path} does not exist") from None
        except (ValueError, OSError, EOFError) as exc:  # EOFError: an empty file
            raise MapError(
                f"Map array {path} is not a readable .npy file ({exc or 'it is empty'})"
            ) from None
        name = name or os.path.splitext(os.path.basename(path))[0]
    else:
        arr = np.asarray(path_or_array)
        name = name or "array"
    return OccupancyGrid(arr, resolution=resolution, origin=origin, name=name)


def save_map(grid: OccupancyGrid, path: str | os.PathLike) -> str:
    """Write a 2-D map as map_server ``.yaml`` + ``.pgm`` (or a 3-D map as ``.npy``)."""
    return grid.save(path)
