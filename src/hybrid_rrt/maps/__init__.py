"""Maps: occupancy grids, loaders (ROS map_server, images, NumPy), built-in maps, start nodes."""

from .grid import MapError, OccupancyGrid
from .io import load_ros_map, load_image, load_array, save_map
from .builtin import BUILTIN_NAMES, BUILTIN_FAMILIES, builtin_map
from .load import load_map

__all__ = [
    "MapError",
    "OccupancyGrid",
    "load_map",
    "load_ros_map",
    "load_image",
    "load_array",
    "save_map",
    "BUILTIN_NAMES",
    "BUILTIN_FAMILIES",
    "builtin_map",
]
