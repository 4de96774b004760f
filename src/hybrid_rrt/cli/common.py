"""Argument helpers shared by the subcommands.

Every check of what a user typed lives here (or in :mod:`.design_args` for the design options),
one function per decision, and runs before any work starts: argparse types (``POSITIVE``,
``CORES``, :func:`list_of`, ``OUTPUT_FOLDER``, ``PICTURE``, ...) for single values, and
``check_*`` functions for decisions that need several options or the map.
"""

import argparse
import contextlib
import json
import math
import os
import sys
import time

from ..maps import MapError, load_map
from ..model.core import MAX_CAPACITY
from ..model.explore import tree_share
from ..model.kinematics import KINEMATICS, make_kinematics
from ..scenario import MAX_CORES, MAX_SYSTEM_NODES
from . import CliError

__all__ = [
    "add_map_args",
    "add_kinematics_args",
    "resolve_map",
    "resolve_kinematics",
    "print_json",
    "positive_int",
    "nonneg_int",
    "core_count",
    "list_of",
    "output_folder",
    "output_file",
    "picture_file",
    "positive_float",
    "watts",
    "kinematics_name",
    "m_value",
    "system_nodes",
    "tree_capacity",
    "check_cores_fit",
    "check_tree_share",
    "check_system_nodes",
    "progress",
    "read_map",
    "MAX_CORES",
    "MAX_SYSTEM_NODES",
    "MAX_CAPACITY",
    "PICTURE_SUFFIXES",
]

#: Picture formats ``--out``/``--plot`` write (matplotlib picks the format by the suffix).
PICTURE_SUFFIXES = (".png", ".pdf", ".svg")


def _int_at_least(text, lowest, what):
    try:
        v = int(text)
    except ValueError:
        raise CliError(f"expected a {what}, not {text!r}") from None
    if v < lowest:
        raise CliError(f"expected a {what}, not {text!r}")
    return v


def positive_int(text):
    return _int_at_least(text, 1, "positive integer")


def nonneg_int(text):
    return _int_at_least(text, 0, "non-negative integer")


def _int_between(text, lowest, highest, why=""):
    what = {0: "non-negative integer", 1: "positive integer"}.get(
        lowest, f"integer of at least {lowest}"
    )
    v = _int_at_least(text, lowest, what)
    if v > highest:
        raise CliError(f"expected an integer from {lowest} to {highest}{why}, not {text!r}")
    return v


def core_count(text):
    """A number of cores: 1 to :data:`MAX_CORES` (core ids are 8 bits)."""
    return _int_between(text, 1, MAX_CORES, " (core ids are 8 bits)")


def cordic_share(text):
    """Cores per shared CORDIC: 1 to 64 (:class:`~hybrid_rrt.gateware.cordic_pipe.PipelinedCordic`
    ports)."""
    return _int_between(text, 1, 64, "")


def collision_share(text):
    """Cores per shared collision checker: 1 to 8
    (:class:`~hybrid_rrt.gateware.collision_port.CollisionServer` ports)."""
    from ..gateware.collision_port import MAX_COLLISION_SHARE

    return _int_between(text, 1, MAX_COLLISION_SHARE, "")


def tree_capacity(text):
    """A tree capacity: 1 to :data:`MAX_CAPACITY` (node indices are 16 bits)."""
    return _int_between(text, 1, MAX_CAPACITY, " (node indices are 16 bits)")


def system_nodes(text):
    """A system's roadmap target: 1 to :data:`MAX_SYSTEM_NODES` (a 16-bit count)."""
    return _int_between(text, 1, MAX_SYSTEM_NODES, " (a system counts nodes in 16 bits)")


def positive_float(text):
    """A positive finite number."""
    try:
        v = float(text)
    except ValueError:
        raise CliError(f"expected a number, not {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise CliError(f"expected a positive number, not {text!r}")
    return v


def watts(text):
    """A power budget: a positive finite number of watts."""
    try:
        return positive_float(text)
    except CliError:
        raise CliError(f"expected a positive number of watts, not {text!r}") from None


def kinematics_name(text):
    """A robot's canonical name (aliases such as ``quad`` allowed)."""
    try:
        return make_kinematics(text).name
    except ValueError as exc:
        raise CliError(str(exc)) from None


def m_value(text):
    """A hybrid's M: ``auto`` or a non-negative integer (checked against N later)."""
    if text == "auto":
        return "auto"
    try:
        return nonneg_int(text)
    except CliError:
        raise CliError(f"expected 'auto' or a non-negative integer, not {text!r}") from None


def list_of(item, what):
    """An argparse type for a comma-separated list whose items ``item`` converts (raising
    :class:`CliError` or :class:`ValueError` on a bad one); empty items and repeats are errors."""

    def conv(text):
        parts = [p.strip() for p in text.split(",")]
        if not any(parts):
            raise argparse.ArgumentTypeError(
                f"expected a comma-separated list of {what}, not {text!r}"
            )
        out = []
        for p in parts:
            if not p:
                raise argparse.ArgumentTypeError(f"empty item in the list {text!r}")
            try:
                v = item(p)
            except (CliError, ValueError) as exc:
                raise argparse.ArgumentTypeError(f"{exc} (in the list {text!r})") from None
            if v in out:
                raise argparse.ArgumentTypeError(f"{p!r} is repeated in the list {text!r}")
            out.append(v)
        return out

    conv.__name__ = f"list of {what}"
    return conv


def _existing_ancestor(path):
    head = os.path.abspath(path)
    while not os.path.exists(head):
        parent = os.path.dirname(head)
        if parent == head:
            break
        head = parent
    return head


def output_folder(text):
    """A folder to write into: an existing folder, or a path whose first existing ancestor is a
    folder (it is created when the command writes)."""
    if not text:
        raise CliError("expected a folder, not ''")
    if os.path.exists(text) and not os.path.isdir(text):
        raise CliError(f"{text!r} exists and is not a folder")
    anc = _existing_ancestor(text)
    if not os.path.isdir(anc):
        raise CliError(f"{text!r} cannot be created: {anc!r} is not a folder")
    return text


def output_file(text):
    """A file to write: not an existing folder, in an existing folder."""
    if not text:
        raise CliError("expected a file name, not ''")
    if os.path.isdir(text) or text.endswith(("/", os.sep)):
        raise CliError(f"{text!r} is a folder, not a file name")
    parent = os.path.dirname(text) or "."
    if not os.path.isdir(parent):
        raise CliError(f"the folder of {text!r} does not exist")
    return text


def picture_file(text):
    """A picture to write: :func:`output_file` with a suffix of :data:`PICTURE_SUFFIXES`
    (``.png`` is added when there is none, so the path printed is the file written)."""
    text = output_file(text)
    suffix = os.path.splitext(text)[1].lower()
    if not suffix:
        return output_file(text + ".png")
    if suffix not in PICTURE_SUFFIXES:
        raise CliError(f"a picture must end with {', '.join(PICTURE_SUFFIXES)}, not {text!r}")
    return text


def check_cores_fit(grid, n):
    """Each of ``n`` cores needs its own reachable free cell of ``grid`` as its start."""
    from ..maps.starts import reachable_free

    free = int(reachable_free(grid).sum())
    if n > free:
        raise CliError(
            f"--n {n} is more cores than map {grid.name!r} has reachable free cells "
            f"for their starts ({free})"
        )


def check_tree_share(nodes, n, capacity=None):
    """With the default capacity, every core's share of ``nodes`` must fit a tree of at most
    :data:`MAX_CAPACITY` nodes (it would be clamped)."""
    if capacity is None and tree_share(nodes, n) > MAX_CAPACITY:
        raise CliError(
            f"--nodes {nodes} over {n} cores needs more than {MAX_CAPACITY} nodes "
            f"per tree, the most a core can index; use more cores or fewer nodes"
        )


def check_system_nodes(nodes):
    """A system counts roadmap nodes in 16 bits."""
    if nodes > MAX_SYSTEM_NODES:
        raise CliError(
            f"--nodes {nodes} is more than a system can count (its target and "
            f"count are 16 bits: at most {MAX_SYSTEM_NODES})"
        )


def check_simulator(name, *, what=None):
    """The simulator a command runs must be installed (checked before any work starts).
    ``what`` names it in the message (default ``--sim NAME``, the option that chose it)."""
    from .. import sim

    ok, reason = sim.available(name)
    if not ok:
        raise CliError(f"{what or f'--sim {name}'} cannot run here: {reason}")


@contextlib.contextmanager
def progress(message):
    """Tell stderr a long step starts (``hybrid-rrt: <message>...``) and, when it ends, how long
    it took; stdout (and so ``--json``) is untouched."""
    print(f"hybrid-rrt: {message}...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    yield
    print(f"hybrid-rrt: done in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)


def _type(fn, what):
    """An argparse type that turns CliError into argparse's own usage error (exit 2)."""
    import argparse

    def conv(text):
        try:
            return fn(text)
        except CliError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    conv.__name__ = what
    return conv


POSITIVE = _type(positive_int, "positive integer")
NONNEG = _type(nonneg_int, "non-negative integer")
CORES = _type(core_count, "number of cores")
CAPACITY = _type(tree_capacity, "tree capacity")
CORDIC_SHARE = _type(cordic_share, "cores per CORDIC")
COLLISION_SHARE = _type(collision_share, "cores per collision checker")
SYSTEM_NODES = _type(system_nodes, "roadmap size")
POSITIVE_FLOAT = _type(positive_float, "positive number")
WATTS = _type(watts, "watts")
KINEMATICS_NAME = _type(kinematics_name, "kinematics")
OUTPUT_FOLDER = _type(output_folder, "folder")
OUTPUT_FILE = _type(output_file, "file")
PICTURE = _type(picture_file, "picture")


def add_map_args(p, *, default="map1"):
    p.add_argument(
        "--map",
        default=default,
        help="built-in map (map1, map2, map3; -2d/-3d picks one) or a map_server "
        ".yaml, .png/.pgm or .npy file (default: %(default)s)",
    )
    p.add_argument(
        "--grid",
        type=POSITIVE,
        default=None,
        metavar="CELLS",
        help="resample the map conservatively to at most CELLS cells per axis",
    )
    p.add_argument(
        "--levels",
        type=POSITIVE,
        default=8,
        help="height in cells when a 2-D map is extruded for a 3-D robot (default: %(default)s)",
    )


def add_search_arg(p):
    """``--search``: a core's nearest search, "auto" (the default: by the tree's capacity,
    :func:`hybrid_rrt.gateware.scantree.default_search`), "box" or "scan"; read it with
    :func:`search_of`."""
    from ..gateware.scantree import SCAN_MAX_CAPACITY, SEARCHES

    p.add_argument(
        "--search",
        choices=("auto", *SEARCHES),
        default="auto",
        help="the cores' nearest search: the box method, or a scan of every node (four per "
        "cycle; the same records); auto: a scan for trees of up to "
        f"{SCAN_MAX_CAPACITY} nodes, else the box method (default: %(default)s)",
    )


def search_of(args):
    """The ``search`` argument of the gateware for ``--search`` (None for "auto")."""
    return None if args.search == "auto" else args.search


def add_kinematics_args(p, *, default="differential"):
    p.add_argument(
        "--kinematics",
        default=default,
        choices=sorted(KINEMATICS),
        help="robot model (default: %(default)s)",
    )
    p.add_argument("--step", type=float, default=None, help="step length in cells")
    p.add_argument("--max-turn", type=float, default=None, help="turn bound per step (rad)")
    p.add_argument(
        "--max-climb",
        type=float,
        default=None,
        help="fixed-wing flight-path change bound per step (rad)",
    )
    p.add_argument(
        "--max-gamma", type=float, default=None, help="fixed-wing flight-path angle bound (rad)"
    )


def resolve_kinematics(args):
    name = args.kinematics
    over = {"step": args.step}
    if name in ("differential", "fixedwing"):
        over["max_turn"] = args.max_turn
    elif args.max_turn is not None:
        raise CliError(f"--max-turn does not apply to {name} kinematics")
    if name == "fixedwing":
        over["max_climb"] = args.max_climb
        over["max_gamma"] = args.max_gamma
    elif args.max_climb is not None or args.max_gamma is not None:
        raise CliError("--max-climb/--max-gamma apply to fixedwing kinematics only")
    return make_kinematics(name, **over)


def read_map(spec, dims=None):
    """The map ``spec`` names: a built-in (the family member with ``dims`` dimensions) or a
    file; a file that cannot be read (e.g. an empty ``.npy``) is a :class:`MapError`."""
    from ..maps.builtin import BUILTIN_NAMES, builtin_map

    if spec.lower() in BUILTIN_NAMES:
        return builtin_map(spec, dims=dims) if dims else builtin_map(spec)
    return load_map(spec)


def resolve_map(args, dims):
    """The map of ``args`` with ``dims`` dimensions (built-in family member, resampled and/or
    extruded as asked)."""
    grid = read_map(args.map, dims)
    if args.grid is not None:
        cells = args.grid if grid.ndim == 2 else (args.grid, args.grid, grid.shape[2])
        grid = grid.resample(cells)
    if grid.ndim == 2 and dims == 3:
        grid = grid.extrude(args.levels)
    elif grid.ndim != dims:
        raise MapError(f"{dims}-D robots need a {dims}-D map; {grid.name!r} is {grid.ndim}-D")
    grid.check_on_chip()
    return grid


def print_json(obj):
    json.dump(obj, sys.stdout, sort_keys=False)
    sys.stdout.write("\n")
