"""``hybrid-rrt explore``: run the golden model of N cores on a map."""

import time

from ..model.explore import explore, plan_exploration
from .common import (
    CAPACITY,
    CORES,
    NONNEG,
    PICTURE,
    POSITIVE,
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
    p = sub.add_parser("explore", help="grow N trees with the golden model and report them")
    add_map_args(p)
    add_kinematics_args(p)
    p.add_argument(
        "--n", type=CORES, default=4, help="number of cores, at most 256 (default: %(default)s)"
    )
    p.add_argument(
        "--nodes",
        type=POSITIVE,
        default=1000,
        help="roadmap size to reach, roots included (default: %(default)s)",
    )
    p.add_argument("--seed", type=NONNEG, default=1, help="run seed (default: %(default)s)")
    p.add_argument(
        "--starts",
        choices=("kmeans", "random"),
        default="kmeans",
        help="start nodes (default: %(default)s)",
    )
    p.add_argument(
        "--regions",
        choices=("voronoi", "map"),
        default="voronoi",
        help="sampling regions (default: %(default)s)",
    )
    p.add_argument(
        "--capacity",
        type=CAPACITY,
        default=None,
        help="tree capacity per core, at most 65536 (default: a power of two >= 1.5*nodes/n)",
    )
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        type=PICTURE,
        help="draw the trees on the map (.png, .pdf or .svg)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    kin = resolve_kinematics(args)
    grid = resolve_map(args, kin.dims)
    check_cores_fit(grid, args.n)
    check_tree_share(args.nodes, args.n, args.capacity)
    plan = plan_exploration(
        grid,
        kin,
        args.n,
        seed=args.seed,
        starts=args.starts,
        regions=args.regions,
        capacity=args.capacity,
        nodes=args.nodes,
    )
    t0 = time.perf_counter()
    with progress(f"growing {args.n} trees to {args.nodes} nodes with the golden model"):
        ex = explore(plan, args.nodes)
    seconds = time.perf_counter() - t0
    per_core = ex.nodes_per_core
    totals = {}
    for core in ex.cores:
        for k, v in core.stats.as_dict().items():
            totals[k] = totals.get(k, 0) + v
    full = [c.config.core_id for c in ex.cores if c.full]
    out = {
        "map": grid.name,
        "kinematics": kin.name,
        "n": args.n,
        "seed": args.seed,
        "nodes": len(ex.roadmap),
        "target": args.nodes,
        "nodes_per_core": per_core,
        "samples": totals["samples"],
        "rejections": totals["rejections"],
        "memory_reads": {
            "boxes_considered": totals["boxes_considered"],
            "box": totals["box_reads"],
            "node": totals["node_reads"],
            "map": totals["map_reads"],
            "rebuild": totals["rebuild_reads"],
        },
        "capacity": plan.configs[0].capacity,
        "full_cores": full,
        "starts": [list(c.start) for c in plan.configs],
        "model_seconds": round(seconds, 3),
    }
    if args.plot:
        from ..plot import draw_roadmap

        draw_roadmap(grid, ex.roadmap, args.plot, n_cores=args.n)
        out["plot"] = args.plot
    if args.json:
        print_json(out)
        return 0
    print(
        f"{kin.name} on {grid.name} ({'x'.join(map(str, grid.shape))} cells), "
        f"{args.n} cores, seed {args.seed}: {len(ex.roadmap)} of {args.nodes} nodes"
    )
    print("nodes per core: " + " ".join(str(c) for c in per_core))
    s = out["memory_reads"]
    print(
        f"samples {out['samples']}, rejections {out['rejections']} "
        f"({100 * out['rejections'] / max(1, out['samples']):.1f}%)"
    )
    print(
        f"memory reads: {s['box']} box, {s['node']} node, {s['map']} map, "
        f"{s['rebuild']} rebuild ({s['boxes_considered']} boxes considered)"
    )
    if full:
        print(f"full cores (capacity {out['capacity']}): {full}")
    if args.plot:
        print(f"plot: {args.plot}")
    return 0
