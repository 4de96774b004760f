"""The OMPL baseline's command line: ``hybrid-rrt bench ompl`` and
``python -m hybrid_rrt.bench.ompl_cli``.

:func:`add_arguments` puts the options on a parser (each value checked as it is parsed),
:func:`check_arguments` checks their combinations before OMPL is imported, :func:`run` runs
:func:`~hybrid_rrt.bench.ompl_baseline.ompl_time_to_nodes` and prints the result.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING

from ..gateware import CLOCK_HZ
from .ompl_baseline import MOTIONS, SPACES, check_problem, compare, robot_name, ompl_time_to_nodes

if TYPE_CHECKING:
    from ..maps.grid import OccupancyGrid

__all__ = ["add_arguments", "check_arguments", "run", "main"]


def _grid_for(map_name, kin_name, grid_cells=None, levels=8):
    from ..model.kinematics import make_kinematics
    from ..scenario import Scenario

    sc = Scenario(map=map_name, kinematics=kin_name, grid=grid_cells, levels=levels)
    return sc.make_grid(make_kinematics(kin_name).dims)


def _arg_type(check, what):
    """An argparse type: ``check(value)`` raises :class:`ValueError` on a bad value."""

    def conv(text):
        try:
            return check(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, not {text!r}") from None

    conv.__name__ = what
    return conv


def _int_from(lo):
    def check(text):
        v = int(text)
        if v < lo:
            raise ValueError(text)
        return v

    return check


def _positive_float(text):
    v = float(text)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(text)
    return v


def _resolution(text):
    v = float(text)
    if not 0 < v <= 1:
        raise ValueError(text)
    return v


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The baseline's options on parser ``p`` (``hybrid-rrt bench ompl`` and ``python -m``).
    Each value is checked as it is parsed; :func:`check_arguments` checks the combinations."""
    p.add_argument("--map", default="map1", help="built-in map or map file (default: map1)")
    p.add_argument(
        "--kinematics",
        type=_arg_type(robot_name, "a robot: differential, quadcopter or fixedwing"),
        default="differential",
        help="differential, quadcopter or fixedwing (default: differential)",
    )
    p.add_argument(
        "--nodes",
        type=_arg_type(_int_from(2), "an integer of at least 2"),
        default=10000,
        help="tree size (default: 10000)",
    )
    p.add_argument(
        "--step",
        type=_arg_type(_positive_float, "a positive number of cells"),
        default=1.0,
        help="RRT range in cells (default: 1)",
    )
    p.add_argument(
        "--seed",
        type=_arg_type(_int_from(0), "a non-negative integer"),
        default=1,
        help="OMPL's RNG seed (default: 1)",
    )
    p.add_argument(
        "--reps",
        type=_arg_type(_int_from(1), "a positive integer"),
        default=3,
        help="timed runs (default: 3)",
    )
    p.add_argument(
        "--space",
        default=None,
        help="OMPL state space (default: the robot's first): "
        + "; ".join(f"{k}: {', '.join(v)}" for k, v in SPACES.items()),
    )
    p.add_argument(
        "--motion", choices=MOTIONS, default="exact", help="motion validity check (default: exact)"
    )
    p.add_argument(
        "--resolution",
        type=_arg_type(_resolution, "a number of cells in (0, 1]"),
        default=0.5,
        help="discrete motion check spacing in cells (default: 0.5)",
    )
    p.add_argument(
        "--grid",
        type=_arg_type(_int_from(1), "a positive integer"),
        default=None,
        help="resample the map to this edge",
    )
    p.add_argument(
        "--cycles",
        type=_arg_type(_positive_float, "a positive number"),
        default=None,
        help="our cycle count to the same node count, for the ratio",
    )
    p.add_argument(
        "--clock-hz",
        type=_arg_type(_positive_float, "a positive number of Hz"),
        default=float(CLOCK_HZ),
        help=f"accelerator clock for --cycles, in Hz (default: {CLOCK_HZ:_})",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")


def check_arguments(args: argparse.Namespace) -> OccupancyGrid:
    """Check parsed ``args`` before any work: the map loads for the robot, and the state
    space and motion check fit it. Returns the grid. Raises :class:`ValueError`."""
    from ..maps.grid import MapError
    from ..model.kinematics import make_kinematics

    kin_name = robot_name(args.kinematics)
    grid = _grid_for(args.map, kin_name, args.grid)
    dims = make_kinematics(kin_name).dims
    if grid.ndim != dims:
        raise MapError(
            f"{kin_name} kinematics needs a {dims}-D map; {grid.name!r} is {grid.ndim}-D"
        )
    grid.check_on_chip()
    check_problem(
        grid,
        kin_name,
        args.nodes,
        args.step,
        args.seed,
        args.reps,
        args.space,
        args.motion,
        args.resolution,
    )
    return grid


def run(args: argparse.Namespace) -> dict:
    """Run the baseline for parsed ``args`` and print it; returns the result dict.

    Raises :class:`ValueError`/:class:`TypeError` on bad input and :class:`ImportError`
    without ``ompl``."""
    kin_name = robot_name(args.kinematics)
    grid = _grid_for(args.map, kin_name, args.grid)
    res = ompl_time_to_nodes(
        grid,
        kin_name,
        nodes=args.nodes,
        step=args.step,
        seed=args.seed,
        reps=args.reps,
        space=args.space,
        motion=args.motion,
        resolution=args.resolution,
    )
    if args.cycles is not None:
        res["compare"] = compare(args.cycles, res["mean_seconds"], args.clock_hz)
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        print(
            f"OMPL {res['ompl_version']} {res['planner']} on {res['map']} "
            f"({res['kinematics']}, {res['settings']['state_space']}, "
            f"{res['settings']['motion']} motion check): {res['nodes']} nodes in "
            f"{res['mean_seconds']:.4f} s mean, {res['min_seconds']:.4f} s min over "
            f"{res['reps']} reps (vertices {res['vertices']})"
        )
        if "compare" in res:
            c = res["compare"]
            print(
                f"ours: {c['ours_cycles']:.0f} cycles at {c['clock_hz'] / 1e6:g} MHz = "
                f"{c['ours_seconds']:.6f} s; speed-up {c['speedup']:.1f}x"
            )
    return res


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m hybrid_rrt.bench.ompl_cli",
        description="Wall time of OMPL's geometric RRT to N tree nodes on a hybrid_rrt map.",
    )
    add_arguments(p)
    args = p.parse_args(argv)
    try:
        run(args)
    except (ValueError, TypeError, ImportError) as exc:
        p.exit(2, f"{p.prog}: error: {exc}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
