"""Run files: everything the PS writes to a design with a map window for one run (issue 17).

``hybrid-rrt configure`` computes a run on the host with the code ``explore`` and ``plan`` use
(:class:`~hybrid_rrt.scenario.Scenario`: the map read, resampled with ``--grid``, the K-means
starts, the Voronoi regions, the seeds, the goal) and writes it as a run file; the C driver's
``rrt_load_run`` checks it against the design (``rrt_axi.h``) and writes the map window, every
core's configuration and TARGET.

The map is placed in the design's grid (:func:`runtime_plan`): a map smaller than the grid is
padded with blocked cells (to the right and top, so cell coordinates are kept), one larger is an
error (:class:`~hybrid_rrt.maps.MapError`; resample it with ``--grid``). The plan is made on the
padded map, so the golden model and the hardware see the same map.

Format (``.bin``): little-endian 32-bit words.

=========  ==========================================================================
word       value
=========  ==========================================================================
0          magic 0x4E555252 (the bytes ``RRUN``)
1          format version 1
2          header words H (16)
3          total words T, the checksum included
4          N cores
5          C configuration words per core
6          W map words
7          TARGET (roadmap records to stop at)
8          kinematics code (INFO[31:24]: 0 differential, 1 quadcopter, 2 fixedwing)
9, 10, 11  the design grid's cells x, y, z (z = 1 for 2-D)
12         tree capacity per core (the design's)
13         the register map's ID value the file is for
14, 15     0
H ..       W map words: bit j of word w is cell 32 w + j in storage order x + X (y + Y z)
           (X, Y the powers of two at or above x, y), 1 blocked; the MAP window's words
H + W ..   N x C configuration words, core 0 first, each core's in word order
           (``RRT_CFG_OFFSETS``), 32-bit two's complement
T - 1      checksum: the wrap-around 32-bit sum of words 0 .. T - 2
=========  ==========================================================================

``.h``: the same words as a C array (``static const uint32_t rrt_run[RRT_RUN_WORDS]``), for a
bare-metal program without a file system (``rrt_example.c`` includes it with
``-DRRT_EXAMPLE_RUN='"run.h"'``).
"""

import numpy as np

from ..gateware.core import config_value
from ..gateware.regmap import ID_VALUE, KINEMATICS_CODES, config_fields, config_words, pack_map
from ..maps.grid import MapError, OccupancyGrid
from ..model.explore import plan_exploration

__all__ = [
    "MAGIC",
    "VERSION",
    "HEADER_WORDS",
    "runtime_plan",
    "run_words",
    "parse_run",
    "write_run",
    "c_array",
    "fit_to_grid",
]

MAGIC = int.from_bytes(b"RRUN", "little")
VERSION = 1
HEADER_WORDS = 16


def fit_to_grid(grid, shape):
    """``grid`` padded with blocked cells to ``shape`` (the design's cells per axis); a map
    larger than ``shape`` on any axis is a :class:`MapError`."""
    shape = tuple(int(s) for s in shape)
    if grid.ndim != len(shape):
        raise MapError(
            f"Map {grid.name!r} is {grid.ndim}-D; the design's grid "
            f"{'x'.join(map(str, shape))} is {len(shape)}-D"
        )
    if any(g > s for g, s in zip(grid.shape, shape)):
        raise MapError(
            f"Map {grid.name!r} is {'x'.join(map(str, grid.shape))} cells, larger "
            f"than the design's {'x'.join(map(str, shape))} grid (resample it with "
            f"--grid {min(shape[:2])})"
        )
    if tuple(grid.shape) == shape:
        return grid
    blocked = np.ones(shape[::-1], dtype=bool)
    blocked[tuple(slice(0, n) for n in grid.blocked.shape)] = grid.blocked
    return OccupancyGrid(blocked, resolution=grid.resolution, origin=grid.origin, name=grid.name)


def runtime_plan(scenario, shape):
    """The exploration plan of ``scenario`` (a :class:`~hybrid_rrt.scenario.Scenario`) with its
    map fitted to a design grid of ``shape`` cells (:func:`fit_to_grid`); otherwise exactly
    ``scenario.plan()``."""
    kin = scenario.make_kinematics()
    grid = fit_to_grid(scenario.make_grid(kin.dims), shape)
    return plan_exploration(
        grid,
        kin,
        scenario.n,
        seed=scenario.seed,
        starts=scenario.starts,
        regions=scenario.regions,
        capacity=scenario.capacity,
        nodes=scenario.nodes,
        starts_seed=scenario.starts_seed,
    )


def run_words(plan, target):
    """The run file's words (ints) for ``plan`` (from :func:`runtime_plan`) and ``target``."""
    kin = plan.kinematics
    fields = config_fields(kin)
    grid = plan.grid
    map_words = pack_map(grid.storage_words())
    x, y, z = (tuple(grid.shape) + (1,))[:3]
    cfg = []
    for c in plan.configs:
        cfg += config_words(fields, config_value(c))
    total = HEADER_WORDS + len(map_words) + len(cfg) + 1
    header = [
        MAGIC,
        VERSION,
        HEADER_WORDS,
        total,
        plan.n,
        len(fields),
        len(map_words),
        int(target),
        KINEMATICS_CODES.index(kin.name),
        x,
        y,
        z,
        plan.configs[0].capacity,
        ID_VALUE,
        0,
        0,
    ]
    words = header + map_words + cfg
    return words + [sum(words) & 0xFFFFFFFF]


def parse_run(words):
    """A run file's words as a dict (``n``, ``cfg_words``, ``target``, ``kinematics``,
    ``shape``, ``capacity``, ``id``, ``map`` words, ``configs``: one word list per core);
    a malformed file is a ValueError."""
    words = [int(w) & 0xFFFFFFFF for w in words]
    if len(words) < HEADER_WORDS + 1 or words[0] != MAGIC:
        raise ValueError("Not a run file (no RRUN magic)")
    if words[1] != VERSION or words[2] != HEADER_WORDS:
        raise ValueError(
            f"Run file version {words[1]} with {words[2]} header words; "
            f"this reads version {VERSION}"
        )
    if words[3] != len(words):
        raise ValueError(f"Run file has {len(words)} words; its header says {words[3]}")
    if sum(words[:-1]) & 0xFFFFFFFF != words[-1]:
        raise ValueError("Run file checksum does not match")
    n, c, w = words[4], words[5], words[6]
    if HEADER_WORDS + w + n * c + 1 != len(words):
        raise ValueError("Run file sizes do not add up")
    body = words[HEADER_WORDS:-1]
    cfg = body[w:]
    return {
        "n": n,
        "cfg_words": c,
        "map_words": w,
        "target": words[7],
        "kinematics": KINEMATICS_CODES[words[8]],
        "shape": tuple(words[9:12]),
        "capacity": words[12],
        "id": words[13],
        "map": body[:w],
        "configs": [cfg[k * c : (k + 1) * c] for k in range(n)],
    }


def c_array(words, comment=""):
    """The words as a C header: ``RRT_RUN_WORDS`` and ``static const uint32_t rrt_run[]``."""
    lines = [
        "/* Generated by hybrid-rrt configure. Do not edit. A run file for rrt_load_run.",
        f" * {comment}" if comment else " *",
        " */",
        "#ifndef RRT_RUN_H",
        "#define RRT_RUN_H",
        "",
        "#include <stdint.h>",
        "",
        f"#define RRT_RUN_WORDS {len(words)}u",
        "",
        "static const uint32_t rrt_run[RRT_RUN_WORDS] = {",
    ]
    for j in range(0, len(words), 6):
        row = ", ".join(f"0x{v:08X}u" for v in words[j : j + 6])
        lines.append(f"    {row}{',' if j + 6 < len(words) else ''}")
    lines += ["};", "", "#endif /* RRT_RUN_H */", ""]
    return "\n".join(lines)


def write_run(path, words, comment=""):
    """Write ``words`` to ``path``: a C header if it ends in ``.h``, else the binary format."""
    path = str(path)
    if path.endswith(".h"):
        with open(path, "w", encoding="utf-8") as f:
            f.write(c_array(words, comment))
    else:
        with open(path, "wb") as f:
            f.write(b"".join(int(v).to_bytes(4, "little") for v in words))
