"""``hybrid-rrt bench``: benchmarks (cycle-accurate sweeps, the paper's table, one core)."""

import json
import os
import time

from . import CliError
from .common import NONNEG, POSITIVE, add_kinematics_args, add_map_args, print_json


def _int_list(text):
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise CliError(f"expected a comma-separated list of integers, not {text!r}") from None
    if not vals or min(vals) < 1:
        raise CliError(f"expected positive integers, not {text!r}")
    return vals


def _m_list(text):
    if text == "auto":
        return ["auto"]
    out = []
    for v in text.split(","):
        v = v.strip()
        if v == "auto":
            out.append("auto")
            continue
        try:
            out.append(int(v))
        except ValueError:
            raise CliError(f"--m must be integers or 'auto', not {text!r}") from None
    return out


def register(sub):
    p = sub.add_parser("bench", help="benchmarks: sweeps, the paper's table, one core")
    bsub = p.add_subparsers(dest="bench", metavar="BENCH")
    bsub.required = True

    c = bsub.add_parser("core", help="one core growing a tree: cycles per accepted node")
    add_map_args(c)
    add_kinematics_args(c)
    c.add_argument("--nodes", type=POSITIVE, default=10000)
    c.add_argument("--sim", choices=("verilator", "icarus"), default="verilator")
    c.add_argument("--unroll", type=int, choices=(1, 2), default=1)
    c.add_argument("--out", metavar="DIR", help="write core.json here")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=run_core)

    o = bsub.add_parser("ompl", help="OMPL's software RRT on the same map: wall time to N nodes",
                        description="Wall time of OMPL's geometric RRT to grow a tree of N "
                                    "nodes on a hybrid_rrt map (needs the optional 'ompl' "
                                    "package: pip install -e '.[baseline]'); with --cycles, "
                                    "next to our cycle count at the accelerator clock.")
    from ..bench.ompl_baseline import add_arguments as add_ompl_arguments
    add_ompl_arguments(o)
    o.set_defaults(func=run_ompl)

    for name, helptext in (("sweep", "a user's scenario: archs x N x M x seeds"),
                           ("networks", "each architecture at N = 1, 4, 16, 32, 64 on one map"),
                           ("paper-table", "the paper's table: 3 maps x 3 robots x N x archs")):
        s = bsub.add_parser(name, help=helptext)
        if name == "sweep":
            s.add_argument("--map", required=True, help="map (built-in name or file)")
            s.add_argument("--kinematics", default="differential")
            s.add_argument("--arch", default="hierarchical,combinatorial,hybrid")
            s.add_argument("--n", type=_int_list, default=[4, 16])
            s.add_argument("--m", type=_m_list, default=["auto"])
        elif name == "networks":
            s.add_argument("--map", default="map1", help="map (default: map1)")
            s.add_argument("--kinematics", default="differential",
                           help="robot (default: differential)")
            s.add_argument("--n", type=_int_list, default=[4, 16, 32, 64],
                           help="core counts, comma-separated (default: 4,16,32,64)")
            s.add_argument("--m", type=_m_list, default=["auto"],
                           help="hybrid M values (besides 'auto')")
        else:
            s.add_argument("--maps", default="map1,map2,map3",
                           help="maps, comma-separated (default: %(default)s)")
            s.add_argument("--kinematics", default="differential,quadcopter,fixedwing",
                           help="robots, comma-separated (default: %(default)s)")
            s.add_argument("--n", type=_int_list, default=[4, 16, 32, 64],
                           help="core counts, comma-separated (default: 4,16,32,64)")
        s.add_argument("--nodes", type=POSITIVE, default=10000,
                       help="roadmap target K of every run (default: 10000)")
        s.add_argument("--reps", type=POSITIVE, default=1,
                       help="seeds per design: seed, seed+1, ... (default: 1)")
        s.add_argument("--seed", type=NONNEG, default=1, help="first seed (default: 1)")
        s.add_argument("--starts-seed", type=NONNEG, default=1,
                       help="seed of the K-means start placement (default: 1)")
        s.add_argument("--jobs", type=POSITIVE, default=1,
                       help="runs in parallel, one process each (default: 1)")
        s.add_argument("--no-check", action="store_true",
                       help="skip comparing each roadmap with the golden model")
        s.add_argument("--resources", action="store_true",
                       help="also synthesise each design (Yosys) and estimate power")
        s.add_argument("--synth-timeout", type=POSITIVE, default=3600, metavar="SECONDS",
                       help="give up a design whose synthesis takes longer; it is listed "
                            "with an error (default: 3600)")
        s.add_argument("--out", required=True, metavar="DIR")
        s.add_argument("--json", action="store_true")
        s.set_defaults(func=run_sweep, preset=name)


def run_ompl(args):
    from ..bench import ompl_baseline
    try:
        ompl_baseline.run(args)
    except ImportError as exc:
        raise CliError(f"the OMPL baseline needs the 'ompl' package (pip install -e "
                       f"'.[baseline]'): {exc}") from None
    except TypeError as exc:
        raise CliError(str(exc)) from None
    return 0


def run_core(args):
    from ..bench.core import core_cycles
    from ..scenario import Scenario
    params = {k: getattr(args, k) for k in ("step", "max_turn", "max_climb", "max_gamma")
              if getattr(args, k, None) is not None}
    sc = Scenario(map=args.map, kinematics=args.kinematics, nodes=args.nodes, grid=args.grid,
                  levels=args.levels, kinematics_params=params)
    out = core_cycles(sc, simulator=args.sim, unroll=args.unroll)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, f"core-{out['map']}-{out['kinematics']}-"
                                         f"{out['simulator']}-u{args.unroll}.json"), "w") as f:
            json.dump(out, f, indent=1)
    if args.json:
        print_json(out)
    else:
        print(f"{out['kinematics']} on {out['map']} ({out['simulator']}, unroll {args.unroll}): "
              f"{out['cycles_per_accepted_node']} cycles per accepted node over {out['nodes']} "
              f"nodes ({out['cycles_per_sample']} per sample, {out['rejections']} rejections)")
        print("by tree size: " + ", ".join(
            f"{w['tree_size_from']}-{w['tree_size_to']}: {w['mean_cycles_per_node']}"
            for w in out["growth"]))
        print(f"simulator: {out['simulated_cycles_per_second']} cycles/s")
    return 0


def _specs(args):
    from ..bench.sweep import RunSpec
    seeds = range(args.seed, args.seed + args.reps)
    check = not args.no_check
    specs = []
    if args.preset == "paper-table":
        maps = [m for m in args.maps.split(",") if m]
        kins = [k for k in args.kinematics.split(",") if k]
        archs = ["combinatorial", "hierarchical", "hybrid"]
        ms = ["auto"]
    else:
        maps = [args.map]
        kins = [args.kinematics]
        archs = ([a for a in args.arch.split(",") if a] if args.preset == "sweep"
                 else ["combinatorial", "hierarchical", "hybrid"])
        ms = args.m
    for mp in maps:
        for kin in kins:
            for seed in seeds:
                specs.append(RunSpec(mp, kin, "core", 1, None, seed, args.nodes,
                                     args.starts_seed, check=check))
                for n in args.n:
                    for arch in archs:
                        for m in (ms if arch == "hybrid" else [None]):
                            if isinstance(m, int) and not 0 < m < n:
                                continue
                            specs.append(RunSpec(mp, kin, arch, n, m, seed, args.nodes,
                                                 args.starts_seed, check=check))
    return specs


def run_sweep(args):
    from ..bench.report import summarize, write_outputs
    from ..bench.sweep import sweep
    specs = _specs(args)
    t0 = time.perf_counter()
    runs, failures = sweep(specs, args.out, jobs=args.jobs, progress=not args.json)
    seconds = time.perf_counter() - t0
    rows = summarize(runs)
    extra = {"sweep_seconds": round(seconds, 1), "runs": len(runs), "failed": len(failures)}
    if args.resources:
        from ..bench.figures import design_resources
        from ..bench.report import write_measurements
        extra["designs"] = design_resources(runs, args.out, timeout=args.synth_timeout)
        write_measurements(rows, extra["designs"], args.out)     # for plan --fit
    write_outputs(runs, args.out, rows=rows, extra=extra)
    from ..bench.figures import write_report
    write_report(runs, rows, args.out, preset=args.preset, extra=extra)
    if args.json:
        print_json({"out": args.out, **extra, "rows": rows})
    else:
        for r in rows:
            if r["arch"] == "single":
                continue
            print(f"{r['map']:6s} {r['kinematics']:12s} {r['arch']:13s} N={r['n']:<3d} "
                  f"M={str(r['m']):4s} cycles {r['cycles_mean']:>10} speed-up "
                  f"{r['speedup_mean']} (+-{r['speedup_std']}, {r['reps']} reps)")
        print(f"{len(runs)} runs in {args.out} ({len(failures)} failed), {seconds:.0f} s")
    return 1 if failures else 0
