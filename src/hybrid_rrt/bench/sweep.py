"""The benchmark engine: independent cycle-accurate runs, resumable, on any Executor.

A :class:`RunSpec` fixes one run: map, robot, architecture, N, M, seed, target. :func:`sweep`
sends the runs that are not already in ``out_dir/runs.jsonl`` to a
:class:`concurrent.futures.Executor` (a local process pool by default; a Dask distributed
client's executor works as well: :func:`hybrid_rrt.bench.cluster.scheduler_executor`, ``bench
--scheduler``) and appends one JSON line per finished run, so an interrupted
sweep resumes where it stopped and never loses a finished run (runs that failed are run again).
Runs that differ only in their
seed share one Verilog build: the cores' LFSR seeds are inputs of the design, and starts and
regions come from ``starts_seed`` (fixed per sweep). In Verilator they also share a simulator
process: a sweep sends the runs of one design in batches of up to ``batch``
(:data:`DEFAULT_BATCH`; :func:`run_batch`, the fast path's
:func:`~hybrid_rrt.sim.system_run.simulate_batch`), so the simulator's start (about 9 s) is paid
once per batch; each run is still recorded on its own line, when its batch ends (a batch that
fails records each of its runs as failed, and the next sweep runs them again).

M for the hybrid: an integer, or ``"auto"``: the planner's M for the power budget, which by
default is the *midpoint rule* ``(P_total(0) + P_total(N)) / 2`` of the model set (an interior
M: with one fixed budget the paper's models give M = N for small N and no feasible M for large N).
"""

import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass

from ..gateware.cordic import DEFAULT_UNROLL

#: Runs of one design per simulator process in a sweep (:func:`batches`).
DEFAULT_BATCH = 10

__all__ = [
    "RunSpec",
    "sweep",
    "load_runs",
    "recorded",
    "run_one",
    "run_batch",
    "batches",
    "DEFAULT_BATCH",
    "resolve_run_m",
    "check_specs",
    "build_order",
]


@dataclass(frozen=True)
class RunSpec:
    map: str
    kinematics: str
    arch: str
    n: int
    m: object = None  # int, "auto" or None
    seed: int = 1
    nodes: int = 10000
    starts_seed: int = 1
    unroll: int = DEFAULT_UNROLL
    power_budget: object = "mid"
    simulator: str = "verilator"
    check: bool = True
    opt: str = "fast-run"  # Verilator's C++ optimisation (hybrid_rrt.sim.OPT_LEVELS)

    @property
    def key(self):
        """The run's name in runs.jsonl: its fields but ``check`` (``opt`` only when it is
        not the default, so runs recorded before it existed keep their keys)."""
        fields = (
            self.map,
            self.kinematics,
            self.arch,
            self.n,
            self.m,
            self.seed,
            self.nodes,
            self.starts_seed,
            self.unroll,
            self.power_budget,
            self.simulator,
        )
        return "|".join(str(v) for v in fields + (() if self.opt == "fast-run" else (self.opt,)))

    def to_dict(self):
        return asdict(self)

    @property
    def design(self):
        """What the run's build depends on: every field but the seed (an input of the design)
        and ``check`` (what is done with the result)."""
        return tuple(v for k, v in asdict(self).items() if k not in ("seed", "check"))


def build_order(specs):
    """``specs`` in the order a sweep submits them: the first run of every design, then the
    second of each, and so on; designs in the order N, architecture, M, map, robot.

    A design is built once and its runs wait for that build (a file lock per design), so runs
    of one design side by side would keep all but one worker waiting: two workers on the two
    seeds of one design build one design at a time. In this order the workers take different
    designs while there are designs to build, and the later seeds find their builds done."""
    designs = {}
    for s in sorted(specs, key=lambda s: (s.n, s.arch, str(s.m), s.map, s.kinematics, s.seed)):
        designs.setdefault(s.design, []).append(s)
    rank = {s: i for runs in designs.values() for i, s in enumerate(runs)}
    order = {d: j for j, d in enumerate(designs)}
    return sorted(specs, key=lambda s: (rank[s], order[s.design]))


def resolve_run_m(spec, plan):
    """``(arch, m, comb_cores)`` of a spec (tagging picks the hybrid's combinatorial cores)."""
    if spec.arch != "hybrid":
        return spec.arch, None, None
    from ..planning import combinatorial_cores, resolve_m

    m = resolve_m(spec.n, spec.m, spec.power_budget)
    return spec.arch, m, combinatorial_cores(plan, m)


def batches(specs, size):
    """``specs`` in batches of up to ``size`` runs of one design (:attr:`RunSpec.design`), in the
    order a sweep submits them: the first batch of every design, then the second of each, and
    so on (designs and their seeds in :func:`build_order`'s order), so the workers take
    different designs while there are designs to build."""
    size = int(size)
    if size < 1:
        raise ValueError(f"Batch size must be at least 1, not {size!r}")
    designs = {}
    for s in build_order(specs):
        designs.setdefault(s.design, []).append(s)
    chunks = [
        (j, i, runs[k : k + size])
        for i, runs in enumerate(designs.values())
        for j, k in enumerate(range(0, len(runs), size))
    ]
    return [chunk for _, _, chunk in sorted(chunks, key=lambda c: (c[0], c[1]))]


def _scenario(spec):
    from ..scenario import Scenario

    return Scenario(
        map=spec.map,
        kinematics=spec.kinematics,
        n=spec.n,
        seed=spec.seed,
        nodes=spec.nodes,
        starts_seed=spec.starts_seed,
    )


def run_batch(specs):
    """Run ``specs``, runs of one design (in a worker process); returns their result dicts in
    order. In Verilator one simulator process runs them all (the fast path); Icarus runs each
    in its own."""
    from ..sim.system_run import simulate, simulate_batch

    specs = list(specs)
    if len({s.design for s in specs}) != 1:
        raise ValueError("A batch's runs must be of one design")
    spec = specs[0]
    scenarios = [_scenario(s) for s in specs]
    plan = scenarios[0].plan()
    arch, m, comb = resolve_run_m(spec, plan)
    t0 = time.perf_counter()
    # Verilator compiles a system's core once (sim.share), so an N = 64 build at -Os takes
    # about two minutes; in Verilator every run takes the fast path (the design runs free until
    # done; the roadmap is checked bit for bit as on the per-cycle path)
    kw = {"m": m, "comb_cores": comb, "check": spec.check, "unroll": spec.unroll, "opt": spec.opt}
    what = "core" if spec.n == 1 else arch
    if spec.simulator == "verilator":
        outs = simulate_batch(scenarios, what, **kw)
    else:
        outs = [simulate(sc, what, simulator=spec.simulator, **kw) for sc in scenarios]
    wall = (time.perf_counter() - t0) / len(specs)
    results = []
    for s, out in zip(specs, outs):
        out.pop("log", None)
        out["spec"] = s.to_dict()
        out["key"] = s.key
        out["arch"] = s.arch
        out["m"] = m if s.n > 1 else None
        phases = out.pop("wall_seconds", None)  # the fast path's settle, run, read and check
        # the batch's wall time (its build included) over its runs
        out["wall_seconds"] = round(wall, 1)
        if phases:
            out["phase_seconds"] = phases
        results.append(out)
    return results


def run_one(spec):
    """Run one spec (in a worker process); returns its result dict (a batch of one)."""
    return run_batch([spec])[0]


def load_runs(out_dir):
    """Finished runs recorded in ``out_dir/runs.jsonl`` (a torn last line is ignored)."""
    path = os.path.join(out_dir, "runs.jsonl")
    runs = []
    if not os.path.exists(path):
        return runs
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                runs.append(json.loads(line))
            except json.JSONDecodeError:
                continue
    return runs


def sweep(specs, out_dir, *, executor=None, jobs=1, progress=True, batch=DEFAULT_BATCH):
    """Run every spec not yet in ``out_dir``, runs of one design in batches of up to ``batch``
    (:func:`batches`); returns all results (old and new) and the failures."""
    os.makedirs(out_dir, exist_ok=True)
    done = _finished(out_dir)
    todo = [s for s in dict.fromkeys(specs) if s.key not in done]
    chunks = batches(todo, batch)
    path = os.path.join(out_dir, "runs.jsonl")
    own = executor is None
    if own:
        executor = ProcessPoolExecutor(max_workers=max(1, jobs))
    bar = None
    if progress and todo:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), unit="run", desc="sweep", dynamic_ncols=True)
    failures = []
    futures = {}
    finished = False
    try:
        futures = {executor.submit(run_batch, chunk): chunk for chunk in chunks}
        with open(path, "a") as f:
            for fut in as_completed(futures):
                chunk = futures[fut]
                try:
                    results = fut.result()
                except Exception as exc:  # a failed batch is recorded, not fatal
                    failures.extend((spec, exc) for spec in chunk)
                    results = [
                        {"key": spec.key, "spec": spec.to_dict(), "error": str(exc)[:500]}
                        for spec in chunk
                    ]
                for spec, result in zip(chunk, results):
                    f.write(json.dumps(result) + "\n")
                    done[spec.key] = result
                f.flush()
                os.fsync(f.fileno())
                if bar is not None:
                    bar.update(len(chunk))
        finished = True
    finally:
        if bar is not None:
            bar.close()
        if not finished:  # interrupted: runs not started are dropped (the next sweep has them)
            for fut in futures:
                fut.cancel()
        if own:
            executor.shutdown(cancel_futures=not finished)
    return [done[s.key] for s in dict.fromkeys(specs) if s.key in done], failures


def _finished(out_dir):
    """The finished runs of ``out_dir`` by key: a failed run is recorded (with its error) but
    run again by the next sweep, so it is not finished."""
    return {r["key"]: r for r in load_runs(out_dir) if "error" not in r}


def recorded(specs, out_dir):
    """``(runs, failed, missing)`` of ``specs`` in ``out_dir``, running nothing: the runs
    finished there (in the order of ``specs``, as :func:`sweep` returns them), the unfinished
    specs that failed there, and the specs with no record there."""
    lines = load_runs(out_dir)
    done = {r["key"]: r for r in lines if "error" not in r}
    errors = {r["key"] for r in lines if "error" in r}
    specs = list(dict.fromkeys(specs))
    rest = [s for s in specs if s.key not in done]
    return (
        [done[s.key] for s in specs if s.key in done],
        [s for s in rest if s.key in errors],
        [s for s in rest if s.key not in errors],
    )


def check_specs(specs):
    """Check that every spec can run, before any does: its architecture is known, its map
    loads for its robot and fits the gateware, N is within the core ids and the map's
    reachable free cells (one start each), the node target fits a system's 16-bit count, and
    the hybrid's M resolves (an integer from 0 to N, or ``"auto"`` under the budget).
    Raises :class:`ValueError` (a :class:`~hybrid_rrt.maps.MapError` for maps) naming the
    spec."""
    from ..maps.grid import MapError
    from ..maps.starts import reachable_free
    from ..planning import resolve_m
    from ..planning.models import ARCHS
    from ..scenario import MAX_CORES, MAX_SYSTEM_NODES, Scenario
    from ..sim.cache import OPT_LEVELS

    free = {}
    for s in specs:
        what = f"{s.arch} N={s.n} on {s.map} ({s.kinematics})"
        if s.arch not in ("core",) + ARCHS:
            raise ValueError(
                f"Unknown architecture {s.arch!r} in {what}; choose from {', '.join(ARCHS)}"
            )
        if s.opt not in OPT_LEVELS:
            raise ValueError(
                f"Unknown optimisation {s.opt!r} in {what}; choose from {', '.join(OPT_LEVELS)}"
            )
        key = (s.map, s.kinematics)
        if key not in free:
            sc = Scenario(map=s.map, kinematics=s.kinematics)
            kin = sc.make_kinematics()
            grid = sc.make_grid(kin.dims)
            if grid.ndim != kin.dims:
                raise MapError(
                    f"{kin.name} kinematics needs a {kin.dims}-D map; {s.map!r} is {grid.ndim}-D"
                )
            grid.check_on_chip()
            free[key] = (grid.name, int(reachable_free(grid).sum()))
        name, cells = free[key]
        if isinstance(s.n, bool) or not isinstance(s.n, int) or not 1 <= s.n <= MAX_CORES:
            raise ValueError(
                f"N must be an integer from 1 to {MAX_CORES} (core ids are 8 "
                f"bits), not {s.n!r}, in {what}"
            )
        if s.n > cells:
            raise ValueError(
                f"Map {name!r} has {cells} reachable free cells, fewer than the "
                f"{s.n} cores of {what}"
            )
        if (
            isinstance(s.nodes, bool)
            or not isinstance(s.nodes, int)
            or not 1 <= s.nodes <= MAX_SYSTEM_NODES
        ):
            raise ValueError(
                f"Nodes must be an integer from 1 to {MAX_SYSTEM_NODES} (a "
                f"system's 16-bit count), not {s.nodes!r}, in {what}"
            )
        if s.arch == "hybrid":
            try:
                resolve_m(s.n, s.m, s.power_budget)
            except ValueError as exc:
                raise ValueError(f"{str(exc).splitlines()[0]}, in {what}") from None
