"""``hybrid-rrt plan``: choose M for a hybrid of N modules, tag the cores, or fit models.

* ``plan --n N --power-budget W [--models paper|FILE.json]``: the M maximising the paper's
  ``J(M) = S_total(M) + 1 / P_total(M)`` with ``P_total(M) <= W`` (branch and bound,
  :func:`hybrid_rrt.planning.solve_m`). With ``--map`` the N start nodes are placed
  (``--starts kmeans|random``, ``--seed``) and the M cores with the largest BFS area estimate
  ``A_comb`` are tagged combinatorial (:func:`hybrid_rrt.planning.tag_cores`); ``--alpha`` checks
  the paper's condition on their mean ``A_comb``.
* ``plan --n N --power-budget W --measured DATA``: also the measured designs of N modules in
  DATA (a ``measurements.csv`` of ``bench sweep --resources``, one map and robot: hybrids by
  their ``m``, hierarchical as M = 0, combinatorial as M = N), their ``J = S + 1 / P`` and the
  best one within the budget (:func:`hybrid_rrt.planning.best_measured`), beside the planner's M.
* ``plan --fit DATA [--degree auto|D] [--out FILE.json]``: fit a model set to benchmark rows
  (CSV or JSON, :func:`hybrid_rrt.planning.read_measurements`) and write it for ``--models``.
"""

import argparse
import math

from . import CliError
from .common import (
    NONNEG,
    OUTPUT_FILE,
    add_map_args,
    check_cores_fit,
    positive_int,
    print_json,
    resolve_map,
)


def _modules(text):
    """N for the planner: 1 to its MAX_N."""
    from ..planning import MAX_N

    try:
        v = positive_int(text)
    except CliError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if v > MAX_N:
        raise argparse.ArgumentTypeError(
            f"expected an integer from 1 to {MAX_N} (the planner's largest N), not {text!r}"
        )
    return v


def _budget(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of watts, not {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number of watts, not {text!r}")
    return v


def _alpha(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, not {text!r}") from None
    if not (math.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"expected a non-negative number, not {text!r}")
    return v


def _degree(text):
    if text == "auto":
        return None
    try:
        v = int(text)
    except ValueError:
        v = -1
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected auto or a non-negative integer, not {text!r}")
    return v


_modules.__name__ = "number of modules"
_budget.__name__ = "watts"
_alpha.__name__ = "alpha"
_degree.__name__ = "degree"


def register(sub):
    p = sub.add_parser(
        "plan",
        help="choose M (branch and bound), tag the cores, fit models",
        description="Choose the number M of combinatorial modules of an N-module "
        "hybrid under a power budget, optionally tag which cores "
        "of a map are combinatorial, or fit speed-up/power models "
        "to benchmark data.",
    )
    p.add_argument(
        "--n",
        type=_modules,
        default=None,
        help="number of RRT modules N (with --map, at most its free cells)",
    )
    p.add_argument(
        "--power-budget",
        type=_budget,
        default=None,
        metavar="WATTS",
        help="power budget omega in watts",
    )
    p.add_argument(
        "--models",
        default="paper",
        metavar="paper|FILE.json",
        help="model set: the paper's polynomials or a file written by --fit (default: %(default)s)",
    )
    add_map_args(p, default=None)
    p.add_argument(
        "--starts",
        choices=("kmeans", "random"),
        default=None,
        help="start nodes on the map (default: kmeans)",
    )
    p.add_argument("--seed", type=NONNEG, default=1, help="start-node seed (default: %(default)s)")
    p.add_argument(
        "--alpha",
        type=_alpha,
        default=None,
        help="required mean A_comb of the combinatorial cores (reported, not enforced)",
    )
    p.add_argument(
        "--fit",
        metavar="DATA",
        default=None,
        help="fit models to benchmark rows (CSV with arch,n,speedup,power columns, or JSON)",
    )
    p.add_argument(
        "--degree",
        type=_degree,
        default=None,
        metavar="auto|D",
        help="polynomial degree for --fit (default: auto, by leave-one-out error)",
    )
    p.add_argument(
        "--out",
        metavar="FILE.json",
        type=OUTPUT_FILE,
        default=None,
        help="where --fit writes the model set (in an existing folder)",
    )
    p.add_argument(
        "--measured",
        metavar="DATA",
        default=None,
        help="compare with measured designs of N modules (CSV or JSON with arch, n, m, "
        "speedup, power; one map and robot): their J and the best within the budget",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    if args.fit is not None:
        return _run_fit(args)
    for flag, value in (("--out", args.out), ("--degree", args.degree)):
        if value is not None:
            raise CliError(f"{flag} applies to --fit only")
    if args.n is None or args.power_budget is None:
        raise CliError("plan needs --n and --power-budget (or --fit DATA)")
    if args.map is None:
        for flag, value in (
            ("--starts", args.starts),
            ("--alpha", args.alpha),
            ("--grid", args.grid),
        ):
            if value is not None:
                raise CliError(f"{flag} needs --map")
    from ..planning import ModelSet, PAPER_MODELS, plan

    points = None
    if args.measured is not None:
        from ..planning import read_design_points

        points = read_design_points(args.measured, args.n)  # before any work
    models = PAPER_MODELS if args.models == "paper" else ModelSet.load(args.models)
    grid = None
    if args.map is not None:
        spec = args.map.lower()
        dims = 3 if spec.endswith(("-3d", ".npy")) else 2
        grid = resolve_map(args, dims)
        check_cores_fit(grid, args.n)
    result = plan(
        args.n,
        args.power_budget,
        models=models,
        grid=grid,
        starts=(args.starts or "kmeans") if grid is not None else None,
        alpha=args.alpha,
        seed=args.seed,
    )
    sol, tag = result.solution, result.tagging
    if args.json:
        out = result.as_dict()
        if tag is not None:
            out["map"] = grid.name
            out["starts_method"] = args.starts or "kmeans"
            out["seed"] = args.seed
        if points is not None:
            out["measured"] = _measured(args.measured, points, sol)
        print_json(out)
        return 0
    print(
        f"N={sol.n} modules, power budget {sol.power_budget:g} W, models: "
        f"{models.source or args.models}"
    )
    print(f"M={sol.m} combinatorial, {sol.hierarchical} hierarchical")
    print(f"J={sol.objective:.6g}  S_total={sol.speedup:.6g}  P_total={sol.power:.4f} W")
    print(
        f"branch and bound: {sol.explored} nodes explored, {sol.pruned} pruned "
        f"(exhaustive search evaluates {sol.n})"
    )
    if tag is not None:
        print(
            f"map {grid.name} ({'x'.join(map(str, grid.shape))} cells, "
            f"{tag.connectivity}-connected BFS, {tag.a_map} free cells), "
            f"{args.starts or 'kmeans'} starts, seed {args.seed}"
        )
        print("combinatorial cores: " + " ".join(str(i) for i in tag.combinatorial))
        print("A_comb by core: " + " ".join(f"{i}:{a:.5f}" for i, a in enumerate(tag.a_comb)))
        print(f"mean A_comb of the combinatorial cores: {tag.mean_area:.5f}")
        if any(tag.unreachable):
            print(f"free cells unreachable from the starts: {max(tag.unreachable)}")
        if tag.alpha is not None:
            if tag.alpha_met:
                print(f"alpha {tag.alpha:g}: met")
            else:
                print(
                    f"alpha {tag.alpha:g}: NOT met; at most {tag.alpha_max_m} cores reach a "
                    f"mean A_comb of {tag.alpha:g}"
                )
    if points is not None:
        _print_measured(_measured(args.measured, points, sol))
    return 0


def _measured(path, points, sol):
    """The measured designs beside the planner's solution ``sol``: each point's J, the best
    within the budget, and the planner's M among them (None when not measured)."""
    from ..planning import best_measured, cost

    def point(m, speedup, power):
        return {
            "m": m,
            "speedup": speedup,
            "power": power,
            "objective": float(cost(speedup, power)),
            "within_budget": power <= sol.power_budget,
        }

    best = best_measured(points, sol.power_budget)
    rows = [point(*p) for p in points]
    planner = next((r for r in rows if r["m"] == sol.m), None)
    return {
        "file": path,
        "points": rows,
        "best": None if best is None else point(*best[:3]),
        "planner_m": sol.m,
        "planner_point": planner,
        "planner_is_best": best is not None and best[0] == sol.m,
    }


def _print_measured(d):
    ms = ", ".join(str(r["m"]) for r in d["points"])
    print(f"measured designs ({d['file']}) at M = {ms}:")
    for r in d["points"]:
        over = "" if r["within_budget"] else "  (over the budget)"
        print(
            f"  M={r['m']:<4d} S={r['speedup']:.6g}  P={r['power']:.4f} W  "
            f"J={r['objective']:.6g}{over}"
        )
    best = d["best"]
    if best is None:
        print("no measured design is within the budget")
    else:
        print(f"best measured within the budget: M={best['m']} (J={best['objective']:.6g})")
    m = d["planner_m"]
    if d["planner_point"] is None:
        print(f"the planner's M={m} was not measured")
    elif not d["planner_point"]["within_budget"]:
        print(
            f"the planner's M={m} measures over the budget (P={d['planner_point']['power']:.4f} W)"
        )
    elif d["planner_is_best"]:
        print(f"the planner's M={m} is the best measured design")
    else:
        print(
            f"the planner's M={m} is not the best measured design "
            f"(measured J={d['planner_point']['objective']:.6g})"
        )


def _run_fit(args):
    for flag, given in (
        ("--n", args.n is not None),
        ("--power-budget", args.power_budget is not None),
        ("--map", args.map is not None),
        ("--alpha", args.alpha is not None),
        ("--starts", args.starts is not None),
        ("--models", args.models != "paper"),
        ("--measured", args.measured is not None),
    ):
        if given:
            raise CliError(
                f"--fit does not take {flag}; fit first, then plan with --models FILE.json"
            )
    from ..planning import SERIES, fit_models

    report = fit_models(args.fit, degree=args.degree)
    if args.out is not None:
        report.models.save(args.out)
    if args.json:
        out = report.as_dict()
        out["out"] = args.out
        print_json(out)
        return 0
    skipped = f", {report.skipped} hybrid rows skipped" if report.skipped else ""
    print(f"fitted {report.used} rows of {args.fit}{skipped}")
    how = "auto" if args.degree is None else "given"
    for name in SERIES:
        f = report.series[name]
        print(
            f"{name}(N) = {_poly_text(report.models.coefficients(name))}   "
            f"[degree {f.degree} ({how}), {f.points} points, rms {f.rms:.4g}]"
        )
    if args.out is not None:
        print(f"written: {args.out}")
    return 0


def _poly_text(coef):
    terms = []
    for k in range(len(coef) - 1, -1, -1):
        c = coef[k]
        if c == 0 and len(coef) > 1:
            continue
        mono = "" if k == 0 else (" N" if k == 1 else f" N^{k}")
        if not terms:
            terms.append(f"{c:.6g}{mono}")
        else:
            terms.append(f"{'-' if c < 0 else '+'} {abs(c):.6g}{mono}")
    return " ".join(terms)
