"""Argument helpers shared by the subcommands."""

import json
import sys

from ..maps import MapError, load_map
from ..model.kinematics import KINEMATICS, make_kinematics
from . import CliError

__all__ = ["add_map_args", "add_kinematics_args", "resolve_map", "resolve_kinematics",
           "print_json", "positive_int", "nonneg_int"]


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


def add_map_args(p, *, default="map1"):
    p.add_argument("--map", default=default,
                   help="built-in map (map1, map2, map3; -2d/-3d picks one) or a map_server "
                        ".yaml, .png/.pgm or .npy file (default: %(default)s)")
    p.add_argument("--grid", type=POSITIVE, default=None, metavar="CELLS",
                   help="resample the map conservatively to at most CELLS cells per axis")
    p.add_argument("--levels", type=POSITIVE, default=8,
                   help="height in cells when a 2-D map is extruded for a 3-D robot "
                        "(default: %(default)s)")


def add_kinematics_args(p, *, default="differential"):
    p.add_argument("--kinematics", default=default, choices=sorted(KINEMATICS),
                   help="robot model (default: %(default)s)")
    p.add_argument("--step", type=float, default=None, help="step length in cells")
    p.add_argument("--max-turn", type=float, default=None, help="turn bound per step (rad)")
    p.add_argument("--max-climb", type=float, default=None,
                   help="fixed-wing flight-path change bound per step (rad)")
    p.add_argument("--max-gamma", type=float, default=None,
                   help="fixed-wing flight-path angle bound (rad)")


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
        raise CliError(f"--max-climb/--max-gamma apply to fixedwing kinematics only")
    return make_kinematics(name, **over)


def resolve_map(args, dims):
    """The map of ``args`` with ``dims`` dimensions (built-in family member, resampled and/or
    extruded as asked)."""
    spec = args.map
    from ..maps.builtin import BUILTIN_NAMES, builtin_map
    if spec.lower() in BUILTIN_NAMES:
        grid = builtin_map(spec, dims=dims)
    else:
        grid = load_map(spec)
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
