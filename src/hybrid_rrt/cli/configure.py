"""``hybrid-rrt configure``: a run file for a design with a map window (issue 17).

Everything the PS writes for one run, computed with the code of ``explore``/``plan`` (the map
read and resampled with ``--grid``, K-means starts, Voronoi regions, seeds, goal): the map
window's words, every core's configuration words and TARGET, in the format of
:mod:`hybrid_rrt.zedboard.runfile` (``.bin``) or as a C array (``--out FILE.h``).
"""

from ..scenario import Scenario
from . import CliError
from .common import (
    CAPACITY,
    CORES,
    NONNEG,
    OUTPUT_FILE,
    POSITIVE,
    SYSTEM_NODES,
    add_kinematics_args,
    add_map_args,
    check_cores_fit,
    check_tree_share,
    print_json,
    progress,
    resolve_kinematics,
    resolve_map,
)


def register(sub):
    p = sub.add_parser(
        "configure",
        help="write a run file (map, configuration, target) for a design with a map window",
    )
    add_map_args(p)
    add_kinematics_args(p)
    p.add_argument(
        "--cells",
        type=POSITIVE,
        default=None,
        metavar="CELLS",
        help="the design's grid: CELLS x CELLS (x --levels for 3-D robots) cells "
        "(default: 128, 64 for 3-D, as the built-in maps)",
    )
    p.add_argument("--n", type=CORES, default=4, help="cores of the design (default: %(default)s)")
    p.add_argument(
        "--nodes",
        type=SYSTEM_NODES,
        default=1000,
        help="TARGET, the roadmap size of the run; sets the tree capacity as the "
        "design's --nodes does (default: %(default)s)",
    )
    p.add_argument(
        "--capacity",
        type=CAPACITY,
        default=None,
        help="tree capacity per core, as the design was built (default: from --nodes and --n)",
    )
    p.add_argument("--seed", type=NONNEG, default=1, help="run seed (default: %(default)s)")
    p.add_argument(
        "--starts",
        choices=("kmeans", "random"),
        default="kmeans",
        help="how the N start nodes are placed (default: %(default)s)",
    )
    p.add_argument(
        "--out",
        required=True,
        type=OUTPUT_FILE,
        metavar="FILE",
        help="run file to write: FILE.h a C array, any other name the binary format",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def design_shape(args, dims):
    cells = args.cells if args.cells is not None else (128 if dims == 2 else 64)
    return (cells, cells) if dims == 2 else (cells, cells, args.levels)


def run(args):
    from ..zedboard.runfile import fit_to_grid, run_words, runtime_plan, write_run

    kin = resolve_kinematics(args)
    shape = design_shape(args, kin.dims)
    grid = resolve_map(args, kin.dims)
    fit_to_grid(grid, shape)  # too large for the design: one error line, exit 2
    check_cores_fit(grid, args.n)
    check_tree_share(args.nodes, args.n, args.capacity)
    params = {
        k: getattr(args, k)
        for k in ("step", "max_turn", "max_climb", "max_gamma")
        if getattr(args, k, None) is not None
    }
    sc = Scenario(
        map=args.map,
        kinematics=args.kinematics,
        n=args.n,
        seed=args.seed,
        nodes=args.nodes,
        capacity=args.capacity,
        starts=args.starts,
        grid=args.grid,
        levels=args.levels,
        kinematics_params=params,
    )
    with progress(f"planning {args.n} cores on {grid.name}"):
        plan = runtime_plan(sc, shape)
    words = run_words(plan, args.nodes)
    if len(words) > (1 << 24):
        raise CliError(f"the run file would have {len(words)} words")
    dims = "x".join(map(str, shape))
    write_run(
        args.out,
        words,
        comment=f"{args.n} cores, {kin.name} on {grid.name} in a "
        f"{dims} grid, target {args.nodes}, seed {args.seed}",
    )
    out = {
        "out": str(args.out),
        "format": "c" if str(args.out).endswith(".h") else "bin",
        "words": len(words),
        "bytes": 4 * len(words),
        "n": args.n,
        "target": args.nodes,
        "grid": list(shape),
        "map": grid.name,
        "map_shape": list(grid.shape),
        "map_words": words[6],
        "config_words": args.n * words[5],
        "capacity": plan.configs[0].capacity,
        "kinematics": kin.name,
        "seed": args.seed,
    }
    if args.json:
        print_json(out)
    else:
        print(
            f"{args.out}: {out['words']} words ({out['map_words']} map, "
            f"{out['config_words']} configuration), {args.n} cores on {grid.name} "
            f"({'x'.join(map(str, grid.shape))} cells in the {dims} grid), target "
            f"{args.nodes}"
        )
    return 0
