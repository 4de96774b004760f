"""Arguments shared by generate, simulate, resources and build: which design, for which
scenario. :func:`scenario_from` checks all of them (map, robot, N, nodes, M) before any work."""

from ..design import ARCHITECTURES
from ..gateware.collision_port import DEFAULT_COLLISION_SHARE
from ..gateware.cordic import DEFAULT_UNROLL
from ..scenario import Scenario
from . import CliError
from .common import (
    add_search_arg,
    search_of,
    CAPACITY,
    COLLISION_SHARE,
    CORDIC_SHARE,
    CORES,
    NONNEG,
    POSITIVE,
    WATTS,
    add_kinematics_args,
    add_map_args,
    check_cores_fit,
    check_system_nodes,
    check_tree_share,
    resolve_kinematics,
    resolve_map,
)


def add_design_args(p, *, default_arch="core", default_n=1):
    p.add_argument(
        "--arch",
        choices=ARCHITECTURES,
        default=default_arch,
        help="design: one RRT core, or a system of N cores with a write network "
        "(default: %(default)s)",
    )
    p.add_argument(
        "--n",
        type=CORES,
        default=default_n,
        help="number of cores the design is for, at most 256 (default: %(default)s)",
    )
    p.add_argument(
        "--m",
        default=None,
        help="hybrid: combinatorial cores, an integer from 0 to N or 'auto' "
        "(the planner's M under --power-budget)",
    )
    p.add_argument(
        "--power-budget",
        type=WATTS,
        default=None,
        metavar="WATTS",
        help="power budget for --m auto, in watts (default: 25)",
    )
    add_map_args(p)
    add_kinematics_args(p)
    p.add_argument(
        "--nodes",
        type=POSITIVE,
        default=10000,
        help="roadmap size the design targets, at most 65535 for a system; sets "
        "the tree capacity (default: %(default)s)",
    )
    p.add_argument(
        "--capacity",
        type=CAPACITY,
        default=None,
        help="tree capacity per core, at most 65536 (default: from --nodes and --n)",
    )
    p.add_argument("--seed", type=NONNEG, default=1, help="run seed (default: %(default)s)")
    p.add_argument(
        "--starts",
        choices=("kmeans", "random"),
        default="kmeans",
        help="how the N start nodes are placed (default: %(default)s)",
    )
    p.add_argument(
        "--unroll",
        type=int,
        choices=(1, 2),
        default=DEFAULT_UNROLL,
        help="CORDIC micro-rotations per cycle of a core's own CORDIC (default: %(default)s)",
    )
    p.add_argument(
        "--cordic-share",
        type=CORDIC_SHARE,
        default=None,
        metavar="K",
        help="a system's cores per shared pipelined CORDIC, 1 to 64; 1: every core "
        "its own iterative CORDIC (default: 32 over the robot's CORDIC operations per "
        "extension: 16 for differential drive, 8 for the 3-D robots)",
    )
    p.add_argument(
        "--collision-share",
        type=COLLISION_SHARE,
        default=DEFAULT_COLLISION_SHARE,
        metavar="K",
        help="a system's cores per shared collision checker, 1 to 8; 1: every core its own "
        "(default: %(default)s)",
    )
    add_search_arg(p)


def scenario_from(args, *, system=None):
    """The :class:`Scenario` of the design options, after checking every one of them: the
    robot and its parameters, the map (for the robot), N against the map's free cells, the
    node count against what the design can count (``system``: whether the design is a system
    with a 16-bit roadmap counter; default: unless ``--arch core``) and the hybrid's M."""
    kin = resolve_kinematics(args)  # validates combinations (--max-turn for a quad...)
    grid = resolve_map(args, kin.dims)
    check_cores_fit(grid, args.n)
    if system is None:
        system = args.arch != "core"
    if system:
        check_system_nodes(args.nodes)
    check_tree_share(args.nodes, args.n, args.capacity)
    resolve_m(args)
    params = {}
    for k in ("step", "max_turn", "max_climb", "max_gamma"):
        v = getattr(args, k, None)
        if v is not None:
            params[k] = v
    return Scenario(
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


def design_from_args(args):
    """``(scenario, m, comb_cores, component, module_name, plan)`` of the design options."""
    from ..design import make_design

    sc = scenario_from(args)
    m, comb = resolve_hybrid(args, sc.plan())
    comp, name, plan = make_design(
        args.arch,
        sc,
        m=m,
        comb_cores=comb,
        unroll=args.unroll,
        cordic_share=args.cordic_share,
        collision_share=args.collision_share,
        search=search_of(args),
    )
    return sc, m, comb, comp, name, plan


def resolve_hybrid(args, plan):
    """``(m, comb_cores)``: M from ``--m`` (or the planner for ``auto``), and the cores the
    BFS-area tagging makes combinatorial. ``(None, None)`` for other architectures."""
    m = resolve_m(args)
    if m is None:
        return None, None
    from ..planning import combinatorial_cores

    return m, combinatorial_cores(plan, m)


def resolve_m(args, scenario=None):
    """The hybrid's M: an integer, or 'auto' through the planner. None for other archs."""
    from ..planning import DEFAULT_POWER_BUDGET
    from ..planning import resolve_m as planning_resolve_m

    if args.arch != "hybrid":
        if args.m is not None:
            raise CliError("--m applies to --arch hybrid only")
        if args.power_budget is not None:
            raise CliError("--power-budget applies to --arch hybrid --m auto only")
        return None
    if args.m is None:
        raise CliError("--arch hybrid needs --m M or --m auto")
    m = args.m
    if m != "auto":
        if args.power_budget is not None:
            raise CliError(f"--power-budget applies to --m auto only, not --m {m}")
        try:
            m = int(m)
        except ValueError:
            raise CliError(f"--m must be an integer or 'auto', not {args.m!r}") from None
        if not 0 <= m <= args.n:
            raise CliError(f"--m must be between 0 and --n ({args.n}), not {m}")
    budget = DEFAULT_POWER_BUDGET if args.power_budget is None else args.power_budget
    return planning_resolve_m(args.n, m, budget)
