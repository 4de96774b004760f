"""``hybrid-rrt simulate``: run a system to K roadmap nodes in Verilator or Icarus.

The arguments and the printing; the run itself is the library's
:func:`hybrid_rrt.sim.system_run.simulate` (and :func:`~hybrid_rrt.sim.system_run.simulate_via_axi`
for ``--via-axi``)."""

from .. import sim
from ..gateware import CLOCK_HZ
from ..gateware.collision_port import DEFAULT_COLLISION_SHARE
from ..gateware.cordic_pipe import default_cordic_share
from ..sim.system_run import simulate, simulate_via_axi
from . import CliError
from .common import check_simulator, print_json, search_of
from .common import progress as cli_progress
from .design_args import add_design_args, resolve_hybrid, scenario_from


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
        "from start to done, then the roadmap is read from the banks' memories "
        "in one clock edge (not through the read port) and checked; no stream "
        "rules or in-flight checks (see "
        "hybrid_rrt.sim.tb_system_fast)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    sc = scenario_from(args, system=True)  # even --arch core runs as a one-core system
    if args.via_axi and args.arch == "core":
        raise CliError(
            "--via-axi needs a system (--arch hierarchical, combinatorial or "
            "hybrid); a single core has no AXI slave"
        )
    fixed_share = default_cordic_share(sc.make_kinematics())
    if args.via_axi and args.cordic_share not in (None, fixed_share):
        raise CliError(
            f"--cordic-share is fixed at {fixed_share} with --via-axi (the "
            f"Zedboard design's for {sc.kinematics} kinematics)"
        )
    if args.via_axi and args.collision_share != DEFAULT_COLLISION_SHARE:
        raise CliError(
            f"--collision-share is fixed at {DEFAULT_COLLISION_SHARE} with --via-axi (the "
            f"Zedboard design's)"
        )
    if args.via_axi and args.search != "auto":
        raise CliError("--search is auto with --via-axi (the Zedboard design's)")
    if args.via_axi and args.waves:
        raise CliError("--waves is not available with --via-axi")
    if args.fast and args.via_axi:
        raise CliError("--fast and --via-axi are two different harnesses; give one")
    if args.fast and args.sim != "verilator":
        raise CliError("--fast runs in Verilator only (--sim verilator)")
    if args.fast and args.waves:
        raise CliError("--waves is for the per-cycle path; the fast path writes no waveforms")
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
        collision_share=args.collision_share,
        search=search_of(args),
        fast=args.fast,
    )
    if args.json:
        print_json(out)
    else:
        print(
            f"{out['arch']} N={out['n']} M={out['m']} ({out['kinematics']} on {out['map']}, "
            f"{out['sim']}): {out['nodes']} of {out['target']} nodes in {out['cycles']} cycles "
            f"({1e3 * out['seconds_at_100mhz']:.3f} ms at {CLOCK_HZ / 1e6:g} MHz)"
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
