"""``hybrid-rrt simulate``: run a system to K roadmap nodes in Verilator or Icarus."""

import contextlib
import time

from .. import sim
from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.cordic_pipe import DEFAULT_CORDIC_SHARE
from ..sim.hdl import system_build
from . import CliError
from .common import check_simulator, print_json, progress as cli_progress
from .design_args import add_design_args, resolve_hybrid, scenario_from

_SIM_NAMES = {"verilator": "Verilator", "icarus": "Icarus Verilog"}


def register(sub):
    p = sub.add_parser("simulate", help="run a system cycle-accurately to K roadmap nodes")
    add_design_args(p, default_arch="hybrid", default_n=4)
    p.add_argument(
        "--sim",
        choices=sim.SIMULATORS,
        default="verilator",
        help="simulator (default: %(default)s)",
    )
    p.add_argument(
        "--check",
        action="store_true",
        help="compare the roadmap with the golden model (exit 1 if it differs)",
    )
    p.add_argument(
        "--waves",
        action="store_true",
        help="dump the run's switching activity: a VCD with Verilator (Vivado's "
        "read_vcd takes it for vector-based power analysis), an FST with Icarus",
    )
    p.add_argument(
        "--via-axi",
        action="store_true",
        help="as on the board: build the system behind the AXI4-Lite slave with a "
        "map window and a blank map, write the map, the configuration and "
        "TARGET through the bus (cocotbext-axi), start, wait for the interrupt, "
        "read the roadmap through the window",
    )
    p.add_argument(
        "--fast",
        action="store_true",
        help="the fast co-simulation path (Verilator only): the system runs free "
        "from start to done, then the roadmap is read through the read port "
        "and checked; no stream rules or in-flight checks (see "
        "hybrid_rrt.sim.tb_system_fast)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def simulate(
    scenario,
    arch,
    *,
    m=None,
    comb_cores=None,
    simulator="verilator",
    check=False,
    unroll=DEFAULT_UNROLL,
    waves=False,
    opt="fast-run",
    progress=None,
    cordic_share=DEFAULT_CORDIC_SHARE,
    fast=False,
    check_scenario=None,
):
    """Run ``scenario`` (its ``nodes`` is the target) on architecture ``arch``; returns a dict.

    ``fast``: the fast path (:mod:`hybrid_rrt.sim.tb_system_fast`, Verilator only) instead of
    :mod:`hybrid_rrt.sim.tb_system`; ``check_scenario`` (fast path only, default the run's
    own): the scenario the checker compares with. ``simulated_cycles_per_second`` in the result
    is the counter's cycles over the simulator run's wall time (``run_seconds``: the process,
    reset, the run, the read-back and the check).

    ``progress``: a context-manager factory taking a message (e.g.
    :func:`hybrid_rrt.cli.common.progress`) wrapped around the build and the run."""
    if fast and simulator != "verilator":
        raise ValueError("The fast path runs in Verilator only")
    if check_scenario is not None and not fast:
        raise ValueError("check_scenario is for the fast path")
    plan = scenario.plan()
    if arch == "core":
        arch, m, comb_cores = "hierarchical", None, None  # one core into the roadmap
    step = progress or (lambda message: contextlib.nullcontext())
    what = f"the {arch} system (N={plan.n})"
    t0 = time.perf_counter()
    with step(
        f"building {what} in {_SIM_NAMES.get(simulator, simulator)} (a first build takes a "
        f"minute or more; later ones are cached)"
    ):
        b, system = system_build(
            plan,
            arch,
            sim=simulator,
            m=m,
            comb_cores=comb_cores,
            unroll=unroll,
            opt=opt,
            waves=waves,
            cordic_share=cordic_share,
        )
    build_s = time.perf_counter() - t0
    settle = max(c.boxes.count for c in plan.configs) + 16
    t0 = time.perf_counter()
    with step(f"simulating {what} to {scenario.nodes} roadmap nodes"):
        tb_args = {
            "scenario": scenario.to_dict(),
            "arch": arch,
            "m": m,
            "target": scenario.nodes,
            "record_widths": system.record_widths,
            "settle": settle,
            "check": check,
            "assert_match": False,
            "assert_complete": False,
        }
        if check_scenario is not None:
            tb_args["check_scenario"] = check_scenario.to_dict()
        res = sim.run(
            b,
            "hybrid_rrt.sim.tb_system_fast" if fast else "hybrid_rrt.sim.tb_system",
            check=False,
            args=tb_args,
        )
    run_s = time.perf_counter() - t0
    out = dict(res.output)
    if not out:
        raise sim.SimulationFailed(f"the simulation produced no result; log {res.log}")
    if waves:
        found = [
            p
            for p in (
                list(res.directory.glob("*.vcd"))
                + list(res.directory.glob("*.fst"))
                + list((b.directory / "sim_build").glob("*.fst"))
            )
        ]
        out["waves"] = str(found[0]) if found else None
    out.update(
        {
            "arch": arch,
            "n": plan.n,
            "m": len(system.comb_cores),
            "cordic_share": cordic_share,
            "combinatorial_cores": list(system.comb_cores),
            "map": plan.grid.name,
            "kinematics": plan.kinematics.name,
            "seed": scenario.seed,
            "sim": simulator,
            "target": scenario.nodes,
            "capacity": plan.configs[0].capacity,
            "seconds_at_100mhz": out["cycles"] / 100e6,
            "build_seconds": round(build_s, 1),
            "run_seconds": round(run_s, 1),
            "fast": fast,
            "simulated_cycles_per_second": round(out["cycles"] / run_s) if run_s > 0 else None,
            "log": str(res.log),
        }
    )
    return out


def simulate_via_axi(
    scenario,
    arch,
    *,
    m=None,
    comb_cores=None,
    simulator="verilator",
    unroll=DEFAULT_UNROLL,
    progress=None,
):
    """``scenario`` through the AXI slave (``--via-axi``); returns a dict with ``via_axi``,
    ``match``, ``cycles``, ``load_cycles`` (bus cycles to write the map, the configuration and
    TARGET), ``map_cycles``, ``config_cycles`` and the run's counts."""
    from ..sim.tb_axi_load import simulate_via_axi as via_axi

    step = progress or (lambda message: contextlib.nullcontext())
    plan = scenario.plan()
    t0 = time.perf_counter()
    with step(
        f"building the {arch} system (N={plan.n}) behind the AXI slave in "
        f"{_SIM_NAMES.get(simulator, simulator)}, loading {plan.grid.name} and running it "
        f"to {scenario.nodes} nodes through the bus"
    ):
        res, acc = via_axi(
            scenario,
            [scenario],
            arch=arch,
            m=m,
            comb_cores=comb_cores,
            simulator=simulator,
            unroll=unroll,
        )
    r = res["runs"][0]
    return {
        "via_axi": True,
        "match": r["match"],
        "errors": r["errors"],
        "cycles": r["cycles"],
        "load_cycles": r["load_cycles"],
        "map_cycles": r["map_cycles"],
        "config_cycles": r["config_cycles"],
        "map_words": r["map_words"],
        "config_words": r["config_words"],
        "nodes": r["count"],
        "nodes_per_core": r["nodes_per_core"],
        "incomplete": r["count"] < scenario.nodes,
        "arch": arch,
        "n": plan.n,
        "m": len(acc.comb_cores),
        "combinatorial_cores": list(acc.comb_cores),
        "map": plan.grid.name,
        "kinematics": plan.kinematics.name,
        "seed": scenario.seed,
        "sim": simulator,
        "target": scenario.nodes,
        "capacity": plan.configs[0].capacity,
        "seconds_at_100mhz": r["cycles"] / 100e6,
        "load_seconds_at_100mhz": r["load_cycles"] / 100e6,
        "wall_seconds": round(time.perf_counter() - t0, 1),
        "log": res["log"],
    }


def run(args):
    sc = scenario_from(args, system=True)  # even --arch core runs as a one-core system
    if args.via_axi and args.arch == "core":
        raise CliError(
            "--via-axi needs a system (--arch hierarchical, combinatorial or "
            "hybrid); a single core has no AXI slave"
        )
    if args.via_axi and args.cordic_share != DEFAULT_CORDIC_SHARE:
        raise CliError(
            f"--cordic-share is fixed at {DEFAULT_CORDIC_SHARE} with --via-axi (the "
            f"Zedboard design's)"
        )
    if args.via_axi and args.waves:
        raise CliError("--waves is not available with --via-axi")
    if args.fast and args.via_axi:
        raise CliError("--fast and --via-axi are two different harnesses; give one")
    if args.fast and args.sim != "verilator":
        raise CliError("--fast runs in Verilator only (--sim verilator)")
    m, comb = resolve_hybrid(args, sc.plan())
    check_simulator(args.sim)
    if args.via_axi:
        out = simulate_via_axi(
            sc,
            args.arch,
            m=m,
            comb_cores=comb,
            simulator=args.sim,
            unroll=args.unroll,
            progress=cli_progress,
        )
        if args.json:
            print_json(out)
        else:
            print(
                f"{out['arch']} N={out['n']} M={out['m']} via AXI ({out['kinematics']} on "
                f"{out['map']}, {out['sim']}): {out['nodes']} of {out['target']} nodes in "
                f"{out['cycles']} cycles; load {out['load_cycles']} bus cycles "
                f"({out['map_cycles']} map, {out['config_cycles']} configuration)"
            )
            print(
                "roadmap matches the golden model"
                if out["match"]
                else "roadmap DIFFERS from the golden model: " + "; ".join(out["errors"])
            )
        return 1 if args.check and not out["match"] else 0
    out = simulate(
        sc,
        args.arch,
        m=m,
        comb_cores=comb,
        simulator=args.sim,
        check=args.check,
        unroll=args.unroll,
        waves=args.waves,
        progress=cli_progress,
        cordic_share=args.cordic_share,
        fast=args.fast,
    )
    if args.json:
        print_json(out)
    else:
        print(
            f"{out['arch']} N={out['n']} M={out['m']} ({out['kinematics']} on {out['map']}, "
            f"{out['sim']}): {out['nodes']} of {out['target']} nodes in {out['cycles']} cycles "
            f"({1e3 * out['seconds_at_100mhz']:.3f} ms at 100 MHz)"
        )
        if out.get("simulated_cycles_per_second"):
            print(
                f"{out['simulated_cycles_per_second']} simulated cycles/s"
                f"{' (fast path)' if out.get('fast') else ''}"
            )
        print("nodes per core: " + " ".join(map(str, out["nodes_per_core"])))
        if out.get("waves"):
            print(f"waves: {out['waves']}")
        if out.get("incomplete"):
            print("every core filled its tree before the target was reached")
        if args.check:
            print(
                "roadmap matches the golden model"
                if out["match"]
                else "roadmap DIFFERS from the golden model: " + "; ".join(out["errors"])
            )
    if args.check and not out["match"]:
        return 1
    return 0
