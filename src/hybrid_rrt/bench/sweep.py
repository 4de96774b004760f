"""The benchmark engine: independent cycle-accurate runs, resumable, on any Executor.

A :class:`RunSpec` fixes one run: map, robot, architecture, N, M, seed, target. :func:`sweep`
sends the runs that are not already in ``out_dir/runs.jsonl`` to a
:class:`concurrent.futures.Executor` (a local process pool by default; a Dask distributed
client's executor works as well) and appends one JSON line per finished run, so an interrupted
sweep resumes where it stopped and never loses a finished run (runs that failed are run again).
Runs that differ only in their
seed share one Verilog build: the cores' LFSR seeds are inputs of the design, and starts and
regions come from ``starts_seed`` (fixed per sweep).

M for the hybrid: an integer, or ``"auto"``: the planner's M for the power budget, which by
default is the *midpoint rule* ``(P_total(0) + P_total(N)) / 2`` of the model set (an interior
M: with one fixed budget the paper's models give M = N for small N and no feasible M for large N).
"""

import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass

__all__ = ["RunSpec", "sweep", "load_runs", "run_one", "midpoint_budget", "resolve_run_m"]


@dataclass(frozen=True)
class RunSpec:
    map: str
    kinematics: str
    arch: str
    n: int
    m: object = None            # int, "auto" or None
    seed: int = 1
    nodes: int = 10000
    starts_seed: int = 1
    unroll: int = 1
    power_budget: object = "mid"
    simulator: str = "verilator"
    check: bool = True

    @property
    def key(self):
        return "|".join(str(v) for v in (self.map, self.kinematics, self.arch, self.n, self.m,
                                         self.seed, self.nodes, self.starts_seed, self.unroll,
                                         self.power_budget, self.simulator))

    def to_dict(self):
        return asdict(self)


def midpoint_budget(n, models=None):
    """``(P_total(0) + P_total(N)) / 2`` of the model set (the paper's by default)."""
    from ..planning import total_power
    return 0.5 * (total_power(n, 0, models=models) + total_power(n, n, models=models))


def resolve_run_m(spec, plan):
    """``(arch, m, comb_cores)`` of a spec (tagging picks the hybrid's combinatorial cores)."""
    if spec.arch != "hybrid":
        return spec.arch, None, None
    m = spec.m
    budget = None
    if m == "auto":
        from ..planning import solve_m
        budget = midpoint_budget(spec.n) if spec.power_budget == "mid" else \
            float(spec.power_budget)
        m = solve_m(spec.n, budget).m
    m = int(m)
    if m in (0, spec.n):
        return spec.arch, m, tuple(range(m))
    from ..planning import tag_cores
    cells = tuple(tuple(v >> 8 for v in c.kinematics.position(c.start)) for c in plan.configs)
    return spec.arch, m, tag_cores(plan.grid, cells, m).combinatorial


def run_one(spec):
    """Run one spec (in a worker process); returns its result dict."""
    from ..cli.simulate import simulate
    from ..scenario import Scenario
    sc = Scenario(map=spec.map, kinematics=spec.kinematics, n=spec.n, seed=spec.seed,
                  nodes=spec.nodes, starts_seed=spec.starts_seed)
    plan = sc.plan()
    arch, m, comb = resolve_run_m(spec, plan)
    t0 = time.perf_counter()
    # Large systems build for minutes at -Os; their runs are short, so favour the build.
    opt = "fast-run" if spec.n <= 4 else "fast-build"
    out = simulate(sc, "core" if spec.n == 1 else arch, m=m, comb_cores=comb,
                   simulator=spec.simulator, check=spec.check, unroll=spec.unroll, opt=opt)
    out.pop("log", None)
    out["spec"] = spec.to_dict()
    out["key"] = spec.key
    out["arch"] = spec.arch
    out["m"] = m if spec.n > 1 else None
    out["wall_seconds"] = round(time.perf_counter() - t0, 1)
    return out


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


def sweep(specs, out_dir, *, executor=None, jobs=1, progress=True):
    """Run every spec not yet in ``out_dir``; returns all results (old and new)."""
    os.makedirs(out_dir, exist_ok=True)
    # a failed run is recorded (with its error) but run again by the next sweep
    done = {r["key"]: r for r in load_runs(out_dir) if "error" not in r}
    todo = [s for s in dict.fromkeys(specs) if s.key not in done]
    path = os.path.join(out_dir, "runs.jsonl")
    own = executor is None
    if own:
        executor = ProcessPoolExecutor(max_workers=max(1, jobs))
    bar = None
    if progress and todo:
        from tqdm import tqdm
        bar = tqdm(total=len(todo), unit="run", desc="sweep", dynamic_ncols=True)
    failures = []
    try:
        # Build-sharing order: runs of one design next to each other.
        todo.sort(key=lambda s: (s.n, s.arch, str(s.m), s.map, s.kinematics, s.seed))
        futures = {executor.submit(run_one, s): s for s in todo}
        with open(path, "a") as f:
            for fut in as_completed(futures):
                spec = futures[fut]
                try:
                    result = fut.result()
                except Exception as exc:            # a failed run is recorded, not fatal
                    failures.append((spec, exc))
                    result = {"key": spec.key, "spec": spec.to_dict(), "error": str(exc)[:500]}
                f.write(json.dumps(result) + "\n")
                f.flush()
                os.fsync(f.fileno())
                done[spec.key] = result
                if bar is not None:
                    bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        if own:
            executor.shutdown()
    return [done[s.key] for s in dict.fromkeys(specs) if s.key in done], failures
