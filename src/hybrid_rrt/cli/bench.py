"""``hybrid-rrt bench``: benchmarks (cycle-accurate sweeps, the paper's table, one core)."""

import contextlib
import json
import os
import sys
import time

from ..bench.sweep import DEFAULT_BATCH
from ..gateware.cordic import DEFAULT_UNROLL
from ..model.explore import tree_share
from ..planning.models import ARCHS
from ..planning.solver import DEFAULT_POWER_BUDGET
from ..sim.cache import OPT_LEVELS
from . import CliError
from .common import (
    add_search_arg,
    search_of,
    CORES,
    KINEMATICS_NAME,
    MAX_CAPACITY,
    NONNEG,
    OUTPUT_FOLDER,
    POSITIVE,
    SYSTEM_NODES,
    _int_between,
    _type,
    add_kinematics_args,
    add_map_args,
    check_cores_fit,
    check_simulator,
    check_tree_share,
    core_count,
    kinematics_name,
    list_of,
    m_value,
    print_json,
    progress,
    resolve_kinematics,
    resolve_map,
)

#: The bench commands, in help order, with their one-line help.
BENCH_COMMANDS = {
    "core": "one core growing a tree: cycles per accepted node",
    "ompl": "OMPL's software RRT on the same map: wall time to N nodes",
    "sweep": "a user's scenario: archs x N x M x seeds",
    "networks": "each architecture at N = 1, 4, 16, 32, 64 on one map",
    "paper-table": "the paper's table: 3 maps x 3 robots x N x archs",
    "soak": "10^6 records through each write network: 0 lost, duplicated, reordered",
    "soak-axi": "10^5 random AXI4-Lite accesses, every response checked against the model",
    "throughput": "T(N) of each architecture predicted from the cores alone (and measured)",
}


def _arch(text):
    if text not in ARCHS:
        raise CliError(f"unknown architecture {text!r}; choose from {', '.join(ARCHS)}")
    return text


def _map_name(text):
    return text  # loaded, for its robot, when the runs are checked (check_specs)


def _core_nodes(text):
    return _int_between(
        text,
        2,
        MAX_CAPACITY,
        f" (a root and at least one node; a tree holds at most {MAX_CAPACITY})",
    )


ARCH_LIST = list_of(_arch, "architectures")
CORES_LIST = list_of(core_count, "core counts")
M_LIST = list_of(m_value, "M values")
M_VALUE = _type(m_value, "M")
MAP_LIST = list_of(_map_name, "maps")
KINEMATICS_LIST = list_of(kinematics_name, "robots")
CORE_NODES = _type(_core_nodes, "tree size")


def _scheduler_address(text):
    text = text.strip()
    if not text or any(c.isspace() for c in text):
        raise CliError(f"expected a Dask scheduler address such as tcp://host:8786, not {text!r}")
    return text


SCHEDULER_ADDRESS = _type(_scheduler_address, "scheduler address")


def _soak_network(text):
    from ..bench.soak import NETWORKS

    if text not in NETWORKS:
        raise CliError(f"unknown network {text!r}; choose from {', '.join(NETWORKS)}")
    return text


def _soak_inputs(text):
    return _int_between(text, 2, 63, " (the soak's records carry a 6-bit core number)")


def _soak_records(text):
    return _int_between(text, 1, 100_000_000, " (a core numbers its records in 26 bits)")


def _soak_stall(text):
    return _int_between(text, 0, 255, " (cycles in 256 that start a stall)")


def _soak_depth(text):
    return _int_between(text, 16, 65535, " (records the roadmap holds before it restarts)")


SOAK_NETWORKS = list_of(_soak_network, "networks")
SOAK_INPUTS = _type(_soak_inputs, "input count")
SOAK_RECORDS = _type(_soak_records, "record count")
SOAK_STALL = _type(_soak_stall, "stall rate")
SOAK_DEPTH = _type(_soak_depth, "roadmap depth")


def _axi_transactions(text):
    return _int_between(text, 1, 100_000_000, " (bus accesses)")


def _axi_pause(text):
    return _int_between(text, 0, 255, " (cycles in 256 that start a pause on each channel)")


AXI_TRANSACTIONS = _type(_axi_transactions, "transaction count")
AXI_PAUSE = _type(_axi_pause, "pause rate")


def _add_result_args(p):
    """``--out DIR`` (the result as JSON into a folder) and ``--json`` (print it)."""
    p.add_argument(
        "--out",
        metavar="DIR",
        type=OUTPUT_FOLDER,
        help="also write the result as JSON into this folder",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")


def register(sub):
    p = sub.add_parser(
        "bench",
        help="benchmarks: " + ", ".join(BENCH_COMMANDS),
        description="Benchmarks: "
        + "; ".join(f"{k}: {v}" for k, v in BENCH_COMMANDS.items())
        + ".",
    )
    bsub = p.add_subparsers(dest="bench", metavar="BENCH")
    bsub.required = True

    c = bsub.add_parser("core", help=BENCH_COMMANDS["core"])
    add_map_args(c)
    add_kinematics_args(c)
    c.add_argument(
        "--nodes",
        type=CORE_NODES,
        default=10000,
        help="tree size to grow, root included, 2 to 65536 (default: %(default)s)",
    )
    c.add_argument(
        "--sim",
        choices=("verilator", "icarus"),
        default="verilator",
        help="simulator (default: %(default)s)",
    )
    c.add_argument(
        "--unroll",
        type=int,
        choices=(1, 2),
        default=DEFAULT_UNROLL,
        help="CORDIC micro-rotations per cycle (default: %(default)s)",
    )
    add_search_arg(c)
    c.add_argument(
        "--n",
        type=CORES,
        default=1,
        help="plan N cores and measure the first --cores of them, each growing its "
        "share ceil(nodes / N) in its region: the tree size of an N-core "
        "system (default: 1, one core exploring the whole map)",
    )
    c.add_argument(
        "--cores",
        type=POSITIVE,
        default=8,
        help="with --n: how many of the plan's cores to measure (default: 8)",
    )
    c.add_argument(
        "--resources",
        action="store_true",
        help="also synthesise core 0 as the N-core system builds it (Yosys) and "
        "report LUT x cycles per node",
    )
    c.add_argument(
        "--per-cycle",
        action="store_true",
        help="the per-cycle cocotb harness (Python at every clock edge) instead of the "
        "free-running core (clock in the simulator, records captured by the Verilog "
        "wrapper); both give the same cycles",
    )
    _add_opt_argument(c, "; the result file's name ends in -fastest-run")
    _add_result_args(c)
    c.set_defaults(func=run_core)

    o = bsub.add_parser(
        "ompl",
        help=BENCH_COMMANDS["ompl"],
        description="Wall time of OMPL's geometric RRT to grow a tree of N "
        "nodes on a hybrid_rrt map (needs the optional 'ompl' "
        "package: pip install 'hybrid_rrt[baseline]'); with "
        "--cycles, next to our cycle count at the accelerator "
        "clock.",
    )
    from ..bench.ompl_cli import add_arguments as add_ompl_arguments

    add_ompl_arguments(o)
    o.set_defaults(func=run_ompl)

    k = bsub.add_parser(
        "soak",
        help=BENCH_COMMANDS["soak"],
        description="Push records through each write network in the simulator, with "
        "stream-rule producers (random idle gaps and bursts), random backpressure "
        "from the roadmap's target, a roadmap that restarts (clear) at every fill, "
        "and a scoreboard per core in the simulated design; reports lost, "
        "duplicated and reordered records and the records per second simulated. "
        "Exit status 1 if any count is not zero.",
    )
    k.add_argument(
        "--network",
        type=SOAK_NETWORKS,
        default=["hierarchical", "combinatorial", "hybrid"],
        help="networks, comma-separated (default: hierarchical,combinatorial,hybrid)",
    )
    k.add_argument(
        "--n", type=SOAK_INPUTS, default=16, help="inputs (cores), 2 to 63 (default: %(default)s)"
    )
    k.add_argument(
        "--m",
        type=POSITIVE,
        default=None,
        help="the hybrid's combinatorial inputs, 1 to N - 1, spread evenly (default: N / 4)",
    )
    k.add_argument(
        "--records",
        type=SOAK_RECORDS,
        default=1_000_000,
        help="records per network, split evenly over the cores (default: %(default)s)",
    )
    k.add_argument(
        "--stall",
        type=SOAK_STALL,
        default=16,
        help="backpressure: in how many cycles of 256 a stall of 1-16 cycles "
        "starts, 0 to 255 (default: %(default)s)",
    )
    k.add_argument(
        "--saturate",
        action="store_true",
        help="every producer offers a record in every cycle (no idle gaps); with --stall 0 "
        "the records per cycle while all cores send are the network's saturation throughput",
    )
    k.add_argument(
        "--depth",
        type=SOAK_DEPTH,
        default=1024,
        help="roadmap depth: records per fill (default: %(default)s)",
    )
    k.add_argument("--seed", type=NONNEG, default=1, help="stimulus seed (default: 1)")
    k.add_argument(
        "--sim",
        choices=("verilator", "icarus"),
        default="verilator",
        help="simulator (default: %(default)s)",
    )
    _add_result_args(k)
    k.set_defaults(func=run_soak)

    a = bsub.add_parser(
        "soak-axi",
        help=BENCH_COMMANDS["soak-axi"],
        description="Random AXI4-Lite traffic from cocotbext-axi's AxiLiteMaster against the "
        "accelerator's slave (the tests' design: 4 cores, depth 200) in the "
        "simulator: reads and writes mixed, unmapped, misaligned and partial "
        "accesses, runs started and soft resets so configuration writes are "
        "refused, pause generators (idle and backpressure) on all five channels; "
        "every response and read value checked against a register model, a "
        "watchdog on every access. Exit status 1 on any mismatch.",
    )
    a.add_argument(
        "--transactions",
        type=AXI_TRANSACTIONS,
        default=100_000,
        help="bus accesses (default: %(default)s)",
    )
    a.add_argument(
        "--pause",
        type=AXI_PAUSE,
        default=48,
        help="in how many cycles of 256 a pause of 1-8 cycles starts on each "
        "channel, 0 to 255 (default: %(default)s)",
    )
    a.add_argument("--seed", type=NONNEG, default=1, help="stimulus seed (default: 1)")
    a.add_argument(
        "--sim",
        choices=("verilator", "icarus"),
        default="verilator",
        help="simulator (default: %(default)s)",
    )
    _add_result_args(a)
    a.set_defaults(func=run_soak_axi)

    t = bsub.add_parser(
        "throughput",
        help=BENCH_COMMANDS["throughput"],
        description="Run every core of an N-core plan alone (free-running, Verilator; one "
        "build per core) and predict the cycles to the target for the combinatorial, hybrid "
        "and hierarchical systems from when the cores emit their records and what each "
        "network carries per cycle (hybrid_rrt.planning.throughput); with --measure, also "
        "simulate the three systems (simulate --fast --check) and give the error.",
    )
    add_map_args(t)
    add_kinematics_args(t)
    t.add_argument("--n", type=CORES, default=4, help="cores (default: %(default)s)")
    t.add_argument(
        "--nodes",
        type=SYSTEM_NODES,
        default=10000,
        help="roadmap target (default: %(default)s)",
    )
    t.add_argument(
        "--m",
        type=M_VALUE,
        default="auto",
        help="the hybrid's M: an integer or auto (the planner's at the default "
        f"{DEFAULT_POWER_BUDGET:g} W budget; default)",
    )
    t.add_argument(
        "--measure",
        action="store_true",
        help="also simulate the three systems and compare",
    )
    _add_result_args(t)
    t.set_defaults(func=run_throughput)

    for name in ("sweep", "networks", "paper-table"):
        s = bsub.add_parser(name, help=BENCH_COMMANDS[name])
        if name == "sweep":
            s.add_argument("--map", required=True, help="map (built-in name or file)")
            s.add_argument(
                "--kinematics",
                type=KINEMATICS_NAME,
                default="differential",
                help="robot (default: %(default)s)",
            )
            s.add_argument(
                "--arch",
                type=ARCH_LIST,
                default=list(ARCHS),
                help=f"architectures, comma-separated (default: {','.join(ARCHS)})",
            )
            s.add_argument(
                "--n",
                type=CORES_LIST,
                default=[4, 16],
                help="core counts, comma-separated, each 1 to 256 (default: 4,16)",
            )
            s.add_argument(
                "--m",
                type=M_LIST,
                default=["auto"],
                help="hybrid M values, comma-separated: integers from 0 to every "
                "N, or 'auto': the planner's M at the midpoint power budget of each N "
                "(planning.midpoint_budget; default: auto)",
            )
        elif name == "networks":
            s.add_argument("--map", default="map1", help="map (default: map1)")
            s.add_argument(
                "--kinematics",
                type=KINEMATICS_NAME,
                default="differential",
                help="robot (default: differential)",
            )
            s.add_argument(
                "--n",
                type=CORES_LIST,
                default=[4, 16, 32, 64],
                help="core counts, comma-separated (default: 4,16,32,64)",
            )
            s.add_argument(
                "--m",
                type=M_LIST,
                default=["auto"],
                help="hybrid M values, comma-separated: integers from 0 to every "
                "N, or 'auto': the planner's M at the midpoint power budget of each N "
                "(planning.midpoint_budget; default: auto)",
            )
        else:
            s.add_argument(
                "--maps",
                type=MAP_LIST,
                default=["map1", "map2", "map3"],
                help="maps, comma-separated (default: map1,map2,map3)",
            )
            s.add_argument(
                "--kinematics",
                type=KINEMATICS_LIST,
                default=["differential", "quadcopter", "fixedwing"],
                help="robots, comma-separated (default: differential,quadcopter,fixedwing)",
            )
            s.add_argument(
                "--n",
                type=CORES_LIST,
                default=[4, 16, 32, 64],
                help="core counts, comma-separated (default: 4,16,32,64)",
            )
        s.add_argument(
            "--nodes",
            type=SYSTEM_NODES,
            default=10000,
            help="roadmap target K of every run, at most 65535 (default: 10000)",
        )
        s.add_argument(
            "--reps",
            type=POSITIVE,
            default=1,
            help="seeds per design: seed, seed+1, ... (default: 1)",
        )
        s.add_argument("--seed", type=NONNEG, default=1, help="first seed (default: 1)")
        s.add_argument(
            "--starts-seed",
            type=NONNEG,
            default=1,
            help="seed of the K-means start placement (default: 1)",
        )
        s.add_argument(
            "--jobs",
            type=POSITIVE,
            default=1,
            help="runs in parallel, one process each, and with --resources designs "
            "synthesised in parallel (default: 1)",
        )
        s.add_argument(
            "--batch",
            type=POSITIVE,
            default=DEFAULT_BATCH,
            help="runs of one design (its seeds) per simulator process, Verilator only: the "
            f"simulator starts once per batch (default: {DEFAULT_BATCH})",
        )
        s.add_argument(
            "--scheduler",
            type=SCHEDULER_ADDRESS,
            metavar="ADDRESS",
            help="run on the Dask distributed cluster of this scheduler (tcp://host:8786; "
            "needs pip install 'hybrid_rrt[cluster]'; not with --jobs): the runs go to its "
            "workers, this process records them in --out and resumes as without it; "
            "workers build into their own $HYBRID_RRT_BUILD_DIR (a shared folder builds "
            "each design once)",
        )
        s.add_argument(
            "--no-check",
            action="store_true",
            help="skip comparing each roadmap with the golden model",
        )
        s.add_argument(
            "--resources",
            action="store_true",
            help="also synthesise each design (Yosys) and estimate power (without it, the "
            "resources and power of --out's designs.json, if any, are reported)",
        )
        s.add_argument(
            "--report-only",
            action="store_true",
            help="run nothing: write the outputs from the runs of the selection already in "
            "--out's runs.jsonl (a stopped sweep's report)",
        )
        s.add_argument(
            "--synth-timeout",
            type=POSITIVE,
            default=3600,
            metavar="SECONDS",
            help="give up a design whose synthesis takes longer; it is listed "
            "with an error (default: 3600)",
        )
        s.add_argument(
            "--out",
            required=True,
            metavar="DIR",
            type=OUTPUT_FOLDER,
            help="results folder (created; an existing one is resumed: runs "
            "already in its runs.jsonl are not run again)",
        )
        _add_opt_argument(
            s, "; a run's key in runs.jsonl ends in |fastest-run, and the cycles are the same"
        )
        s.add_argument("--json", action="store_true", help="print one JSON object")
        s.set_defaults(func=run_sweep, preset=name)


def run_ompl(args):
    from ..bench import ompl_cli

    ompl_cli.check_arguments(args)  # before OMPL is imported or anything runs
    try:
        ompl_cli.run(args)
    except ImportError as exc:
        raise CliError(
            f"the OMPL baseline needs the 'ompl' package (pip install "
            f"'hybrid_rrt[baseline]'): {exc}"
        ) from None
    except TypeError as exc:
        raise CliError(str(exc)) from None
    return 0


def _scenario(args):
    """The Scenario of a bench command's map, kinematics, --n and --nodes arguments."""
    from ..scenario import Scenario

    params = {
        k: getattr(args, k)
        for k in ("step", "max_turn", "max_climb", "max_gamma")
        if getattr(args, k, None) is not None
    }
    return Scenario(
        map=args.map,
        kinematics=args.kinematics,
        nodes=args.nodes,
        grid=args.grid,
        levels=args.levels,
        kinematics_params=params,
        n=args.n,
    )


def run_core(args):
    from ..bench.core import core_cycles, core_resources, system_core_cycles

    kin = resolve_kinematics(args)  # every option is checked before the build
    resolve_map(args, kin.dims)
    if args.n > 1 and args.cores > args.n:
        raise CliError(f"--cores {args.cores} exceeds --n {args.n}")
    if args.opt != "fast-run" and args.sim != "verilator":
        raise CliError(
            f"--opt {args.opt} is Verilator's C++ optimisation; --sim {args.sim} has none"
        )
    check_simulator(args.sim)
    sc = _scenario(args)
    if args.n > 1:
        per_core = tree_share(args.nodes, args.n)
        if per_core < 2:
            raise CliError(
                f"--nodes {args.nodes} over --n {args.n} cores leaves "
                f"{per_core} node per core; a core needs a root and one node"
            )
        with progress(
            f"building {args.cores} {kin.name} cores of a {args.n}-core plan in "
            f"{args.sim}, each growing {per_core} nodes"
        ):
            out = system_core_cycles(
                sc,
                cores=args.cores,
                simulator=args.sim,
                unroll=args.unroll,
                per_cycle=args.per_cycle,
                opt=args.opt,
                search=search_of(args),
            )
        name = f"core-{out['map']}-{out['kinematics']}-{out['simulator']}-u{args.unroll}-n{args.n}"
    else:
        with progress(
            f"building one {kin.name} core in {args.sim} and growing {args.nodes} "
            f"nodes (a first build takes a minute or more)"
        ):
            out = core_cycles(
                sc,
                simulator=args.sim,
                unroll=args.unroll,
                per_cycle=args.per_cycle,
                opt=args.opt,
                search=search_of(args),
            )
        name = f"core-{out['map']}-{out['kinematics']}-{out['simulator']}-u{args.unroll}"
    name += "" if args.search == "auto" else f"-{args.search}"
    name += ("" if args.opt == "fast-run" else f"-{args.opt}") + ".json"
    if args.resources:
        res = core_resources(sc, unroll=args.unroll, progress=progress, search=search_of(args))
        out["resources"] = res
        out["lut_x_cycles_per_node"] = round(res["lut"] * out["cycles_per_accepted_node"])
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, name), "w") as f:
            json.dump(out, f, indent=1)
    if args.json:
        print_json(out)
    elif args.n > 1:
        print(
            f"{out['kinematics']} on {out['map']} ({out['simulator']}, unroll {args.unroll}): "
            f"{out['cycles_per_accepted_node']} cycles per accepted node per core at the "
            f"{args.n}-core tree size ({out['nodes_per_core']} nodes; "
            f"{out['cycles_per_sample']} per sample; cores 0-{out['cores_measured'] - 1})"
        )
    else:
        print(
            f"{out['kinematics']} on {out['map']} ({out['simulator']}, unroll {args.unroll}): "
            f"{out['cycles_per_accepted_node']} cycles per accepted node over {out['nodes']} "
            f"nodes ({out['cycles_per_sample']} per sample, {out['rejections']} rejections)"
        )
        print(
            "by tree size: "
            + ", ".join(
                f"{w['tree_size_from']}-{w['tree_size_to']}: {w['mean_cycles_per_node']}"
                for w in out["growth"]
            )
        )
        print(
            f"simulator ({out['harness']}): {out['simulated_cycles_per_second']} cycles/s "
            f"while the core ran, {out['process_cycles_per_second']} over the whole process"
        )
    if args.resources and not args.json:
        r = out["resources"]
        print(
            f"core 0 as built: {r['lut']} LUT, {r['ff']} FF, {r['dsp']} DSP48E1, "
            f"{r['bram18']} RAMB18 + {r['bram36']} RAMB36, longest path {r['logic_levels']} "
            f"cells; LUT x cycles per node {out['lut_x_cycles_per_node']}"
        )
    return 0


def run_throughput(args):
    from ..bench.core import core_stamps, throughput
    from ..planning import combinatorial_cores, resolve_m

    kin = resolve_kinematics(args)  # every option is checked before the first build
    grid = resolve_map(args, kin.dims)
    check_cores_fit(grid, args.n)
    check_tree_share(args.nodes, args.n)
    check_simulator("verilator")
    try:
        m = resolve_m(args.n, args.m)
    except ValueError as exc:
        raise CliError(f"--m: {exc}") from None
    sc = _scenario(args)
    plan = sc.plan()
    comb = combinatorial_cores(plan, m)
    t0 = time.perf_counter()
    with progress(f"running each of the {args.n} cores alone in Verilator"):
        stamps = core_stamps(sc, progress=lambda msg: print(f"hybrid-rrt: {msg}", file=sys.stderr))
    measured, mismatched = None, []
    if args.measure:
        from ..sim.system_run import simulate

        measured = {}
        for arch in ("combinatorial", "hybrid", "hierarchical"):
            with progress(f"simulating the {arch} system (N={args.n}, fast path)"):
                out = simulate(
                    sc,
                    arch,
                    m=m if arch == "hybrid" else None,
                    comb_cores=comb if arch == "hybrid" else None,
                    simulator="verilator",
                    check=True,
                    fast=True,
                )
            if not out["match"]:  # a failed check: exit 1 after the figures (not bad input)
                mismatched.append(arch)
            measured[arch] = out["cycles"]
    result = {
        "map": plan.grid.name,
        "kinematics": plan.kinematics.name,
        "n": args.n,
        "target": args.nodes,
        "m": m,
        "combinatorial_cores": list(comb),
        "records_per_core": [len(st) for st in stamps],
        "rows": throughput(sc, stamps, measured=measured, m=m, comb_cores=comb),
        "mismatched": mismatched,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    name = f"throughput-{result['map']}-{result['kinematics']}-n{args.n}.json"
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, name), "w") as f:
            json.dump(result, f, indent=1)
    if args.json:
        print_json(result)
    else:
        for r in result["rows"]:
            line = (
                f"{r['arch']:13s} M={r['m']:<3d} predicted {r['predicted_cycles']} cycles "
                f"(cores alone {r['bound_cores']}, {r['bound_root']} records through the root)"
            )
            if "measured_cycles" in r:
                line += f"; measured {r['measured_cycles']} ({r['error_percent']:+.1f} %)"
            print(line)
    for arch in mismatched:
        print(f"hybrid-rrt: the {arch} system's roadmap differs from the model", file=sys.stderr)
    return 1 if mismatched else 0


def run_soak(args):
    from ..bench.soak import soak

    m = args.m if args.m is not None else max(1, args.n // 4)
    if "hybrid" in args.network and not 0 < m < args.n:
        raise CliError(f"--m {m} must be between 1 and --n {args.n} - 1 for the hybrid")
    if args.records < args.n:
        raise CliError(
            f"--records {args.records} is fewer than --n {args.n}: every core needs a record"
        )
    check_simulator(args.sim)
    t0 = time.perf_counter()
    runs = []
    for arch in args.network:
        with progress(
            f"soak: {args.records} records through the {arch} network, "
            f"N = {args.n}{f', M = {m}' if arch == 'hybrid' else ''}, in "
            f"{args.sim}"
        ):
            runs.append(
                soak(
                    arch,
                    n=args.n,
                    m=m if arch == "hybrid" else None,
                    records=args.records,
                    seed=args.seed,
                    stall=args.stall,
                    sim=args.sim,
                    saturate=args.saturate,
                    depth=args.depth,
                )
            )
    out = {
        "runs": runs,
        "ok": all(r["ok"] for r in runs),
        "wall_seconds": round(time.perf_counter() - t0, 1),
    }
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        name = f"soak-n{args.n}-{args.sim}{'-saturate' if args.saturate else ''}.json"
        with open(os.path.join(args.out, name), "w") as f:
            json.dump(out, f, indent=1)
    if args.json:
        print_json(out)
    else:
        for r in runs:
            print(
                f"{r['network']:13s} N={r['n']} M={r['m']:<2d} {r['records']} records in "
                f"{r['cycles']} cycles ({r['fills']} fills): lost {r['lost']}, duplicated "
                f"{r['duplicated']}, reordered {r['reordered']}, misrouted "
                f"{r['misrouted']}, stream-rule errors {r['stream_rule_errors']}; "
                f"{r['busy_records_per_cycle']} records/cycle while all cores send, "
                f"{r['records_per_second']} records/s in {r['run_seconds']} s "
                f"(build {r['build_seconds']} s)"
            )
        print(f"{'all exact' if out['ok'] else 'FAILED'} in {out['wall_seconds']} s")
    return 0 if out["ok"] else 1


def run_soak_axi(args):
    from ..bench.soak_axi import soak_axi

    check_simulator(args.sim)
    t0 = time.perf_counter()
    with progress(f"soak-axi: {args.transactions} AXI4-Lite accesses in {args.sim}"):
        out = soak_axi(
            transactions=args.transactions, seed=args.seed, sim=args.sim, pause=args.pause
        )
    out["wall_seconds"] = round(time.perf_counter() - t0, 1)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, f"soak-axi-{args.sim}.json"), "w") as f:
            json.dump(out, f, indent=1)
    if args.json:
        print_json(out)
    else:
        print(
            f"{out['transactions']} accesses ({out['reads']} reads, {out['writes']} writes; "
            f"{out['slverr']} SLVERR, {out['refused']} refused while busy, "
            f"{out['unmapped']} unmapped, {out['misaligned']} misaligned; {out['runs']} runs, "
            f"{out['soft_resets']} soft resets) in {out['cycles']} cycles: "
            f"{out['mismatches']} mismatches; {out['transactions_per_second']} accesses/s "
            f"in {out['run_seconds']} s (build {out['build_seconds']} s)"
        )
        for e in out["examples"]:
            print(f"  {e}")
        print(f"{'all as modelled' if out['ok'] else 'FAILED'} in {out['wall_seconds']} s")
    return 0 if out["ok"] else 1


def _add_opt_argument(parser, note):
    """``--opt``: Verilator's C++ optimisation of the builds a benchmark makes."""
    parser.add_argument(
        "--opt",
        choices=[o for o in OPT_LEVELS if o != "fast-build"],
        default="fast-run",
        help="Verilator's C++ optimisation: fast-run (-Os) or fastest-run (-O3: about the "
        f"same build time, 1.6 to 2x the simulation speed{note}) (default: fast-run)",
    )


def _specs(args):
    """Every run of a bench preset, checked (:func:`hybrid_rrt.bench.sweep.check_specs`)."""
    from ..bench.sweep import RunSpec, check_specs

    seeds = range(args.seed, args.seed + args.reps)
    check = not args.no_check
    specs = []
    if args.preset == "paper-table":
        maps, kins, archs, ms = args.maps, args.kinematics, list(ARCHS), ["auto"]
    else:
        maps, kins = [args.map], [args.kinematics]
        archs = args.arch if args.preset == "sweep" else list(ARCHS)
        ms = args.m
    if "hybrid" in archs:
        for m in ms:
            for n in args.n:
                if m != "auto" and m > n:
                    raise CliError(
                        f"--m {m} is larger than --n {n}: every M must be at most "
                        f"every N (run other Ns separately)"
                    )
    for mp in maps:
        for kin in kins:
            for seed in seeds:
                specs.append(
                    RunSpec(
                        mp,
                        kin,
                        "core",
                        1,
                        None,
                        seed,
                        args.nodes,
                        args.starts_seed,
                        check=check,
                        opt=args.opt,
                    )
                )
                for n in args.n:
                    for arch in archs:
                        for m in ms if arch == "hybrid" else [None]:
                            specs.append(
                                RunSpec(
                                    mp,
                                    kin,
                                    arch,
                                    n,
                                    m,
                                    seed,
                                    args.nodes,
                                    args.starts_seed,
                                    check=check,
                                    opt=args.opt,
                                )
                            )
    check_specs(specs)
    return specs


def run_sweep(args):
    from ..bench.sweep import sweep

    scheduler = getattr(args, "scheduler", None)
    if scheduler is not None and args.jobs > 1:
        raise CliError(
            f"--jobs {args.jobs} and --scheduler are exclusive: a cluster's parallelism is "
            "its workers (dask worker --nworkers K)"
        )
    if args.report_only and scheduler is not None:
        raise CliError("--report-only runs nothing: --scheduler has no use with it")
    specs = _specs(args)
    if args.report_only:
        return _report(args, *_recorded_runs(args, specs), seconds=None)
    if scheduler is None:  # a cluster's workers run the simulators, not this machine
        for name in sorted({s.simulator for s in specs}):
            check_simulator(name, what=f"the sweep's simulator {name}")
    with contextlib.ExitStack() as stack:
        executor = None
        if scheduler is not None:
            from ..bench.cluster import ClusterError, scheduler_executor

            def warn(msg):
                print(f"hybrid-rrt: warning: {msg}", file=sys.stderr, flush=True)

            try:  # connected (or failed) before any run starts
                with progress(f"connecting to the Dask scheduler at {scheduler}"):
                    executor = stack.enter_context(scheduler_executor(scheduler, warn=warn))
            except ClusterError as exc:
                raise CliError(str(exc)) from None
        t0 = time.perf_counter()
        runs, failures = sweep(  # progress on stderr
            specs, args.out, executor=executor, jobs=args.jobs, progress=True, batch=args.batch
        )
        seconds = time.perf_counter() - t0
    return _report(args, runs, len(failures), 0, seconds=seconds)


def _recorded_runs(args, specs):
    """--report-only: the selection's finished runs in --out, how many of it failed there and
    how many are missing; refused when none is there."""
    from ..bench.sweep import recorded

    runs, failed, missing = recorded(specs, args.out)
    if not runs:
        raise CliError(
            f"--report-only: none of the {len(specs)} runs of the selection is in "
            f"{os.path.join(args.out, 'runs.jsonl')} (run the sweep first)"
        )
    return runs, len(failed), len(missing)


def _report(args, runs, failed, missing, *, seconds):
    """Write a sweep's outputs from its runs (``seconds`` None: reported, not run): resources
    and power synthesised with --resources, else those of --out's designs.json."""
    from ..bench.figures import design_resources, recorded_designs, write_report
    from ..bench.report import mismatched, summarize, write_measurements, write_outputs

    rows = summarize(runs)
    wrong = sum(1 for r in runs if mismatched(r))
    extra = {"runs": len(runs), "failed": failed, "mismatched": wrong}
    if seconds is None:
        extra["missing"] = missing
    else:
        extra["sweep_seconds"] = round(seconds, 1)
    if args.resources:
        designs = design_resources(
            runs, args.out, timeout=args.synth_timeout, progress=progress, jobs=args.jobs
        )
    else:
        designs = recorded_designs(runs, args.out)
    if designs:
        extra["designs"] = designs
        write_measurements(rows, designs, args.out)  # for plan --fit
    write_outputs(runs, args.out, rows=rows, extra=extra)
    write_report(runs, rows, args.out, preset=args.preset, extra=extra)
    if args.json:
        print_json({"out": args.out, **extra, "rows": rows})
    else:
        for r in rows:
            if r["arch"] == "single":
                continue
            print(
                f"{r['map']:6s} {r['kinematics']:12s} {r['arch']:13s} N={r['n']:<3d} "
                f"M={str(r['m']):4s} cycles {r['cycles_mean']:>10} speed-up "
                f"{r['speedup_mean']} (+-{r['speedup_std']}, {r['reps']} reps)"
            )
        how = f"{seconds:.0f} s" if seconds is not None else f"reported, {missing} not run"
        print(
            f"{len(runs)} runs in {args.out} ({failed} failed, {wrong} whose roadmap differs "
            f"from the model), {how}"
        )
    return 1 if failed or wrong else 0
