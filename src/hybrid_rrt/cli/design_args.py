"""Arguments shared by generate, simulate and resources: which design, for which scenario."""

from ..design import ARCHITECTURES
from ..scenario import Scenario
from . import CliError
from .common import NONNEG, POSITIVE, add_kinematics_args, add_map_args


def add_design_args(p, *, default_arch="core", default_n=1):
    p.add_argument("--arch", choices=ARCHITECTURES, default=default_arch,
                   help="design: one RRT core, or a system of N cores with a write network "
                        "(default: %(default)s)")
    p.add_argument("--n", type=POSITIVE, default=default_n,
                   help="number of cores the design is for (default: %(default)s)")
    p.add_argument("--m", default=None,
                   help="hybrid: combinatorial cores, an integer or 'auto' (planner)")
    p.add_argument("--power-budget", type=float, default=25.0,
                   help="watts, for --m auto (default: %(default)s)")
    add_map_args(p)
    add_kinematics_args(p)
    p.add_argument("--nodes", type=POSITIVE, default=10000,
                   help="roadmap size the design targets; sets the tree capacity "
                        "(default: %(default)s)")
    p.add_argument("--capacity", type=POSITIVE, default=None,
                   help="tree capacity per core (default: from --nodes and --n)")
    p.add_argument("--seed", type=NONNEG, default=1, help="run seed (default: %(default)s)")
    p.add_argument("--starts", choices=("kmeans", "random"), default="kmeans")
    p.add_argument("--unroll", type=int, choices=(1, 2), default=1,
                   help="CORDIC micro-rotations per cycle (default: %(default)s)")


def scenario_from(args):
    params = {}
    for k in ("step", "max_turn", "max_climb", "max_gamma"):
        v = getattr(args, k, None)
        if v is not None:
            params[k] = v
    sc = Scenario(map=args.map, kinematics=args.kinematics, n=args.n, seed=args.seed,
                  nodes=args.nodes, capacity=args.capacity, starts=args.starts,
                  grid=args.grid, levels=args.levels, kinematics_params=params)
    # resolve_kinematics validates combinations (e.g. --max-turn for a quad-copter)
    from .common import resolve_kinematics
    resolve_kinematics(args)
    return sc


def design_from_args(args):
    """``(scenario, m, comb_cores, component, module_name, plan)`` of the design options."""
    from ..design import make_design
    sc = scenario_from(args)
    m, comb = resolve_hybrid(args, sc.plan())
    comp, name, plan = make_design(args.arch, sc, m=m, comb_cores=comb, unroll=args.unroll)
    return sc, m, comb, comp, name, plan


def resolve_hybrid(args, plan):
    """``(m, comb_cores)``: M from ``--m`` (or the planner for ``auto``), and the cores the
    BFS-area tagging makes combinatorial. ``(None, None)`` for other architectures."""
    m = resolve_m(args, None)
    if m is None:
        return None, None
    if m in (0, plan.n):
        return m, tuple(range(m))
    from ..planning import tag_cores
    cells = tuple(tuple(v >> 8 for v in c.kinematics.position(c.start)) for c in plan.configs)
    return m, tag_cores(plan.grid, cells, m).combinatorial


def resolve_m(args, scenario):
    """The hybrid's M: an integer, or 'auto' through the planner. None for other archs."""
    if args.arch != "hybrid":
        if args.m is not None:
            raise CliError(f"--m applies to --arch hybrid only")
        return None
    if args.m is None:
        raise CliError("--arch hybrid needs --m M or --m auto")
    if args.m == "auto":
        from ..planning import solve_m
        return solve_m(args.n, args.power_budget).m
    try:
        m = int(args.m)
    except ValueError:
        raise CliError(f"--m must be an integer or 'auto', not {args.m!r}") from None
    if not 0 <= m <= args.n:
        raise CliError(f"--m must be between 0 and --n ({args.n}), not {m}")
    return m
