"""A throughput model of the three architectures: T(N) predicted from what the cores do alone.

Input: for every core of an N-core plan, the cycles (after ``start``) at which it emits each of
its records when nothing holds it back (``stamps``; :func:`hybrid_rrt.bench.core.core_stamps`
measures them on the free-running core, at the N-core tree size). The write networks then
decide when the records reach the roadmap:

* **combinatorial**: every request is granted in its cycle (M + 1 records per cycle: the
  arbiter's roomy mode), so a record reaches the roadmap when its core emits it;
* **hierarchical**: every record passes the hierarchy's root, which moves one record per cycle;
* **hybrid**: the M combinatorial cores as in the first case, the other N - M through the root.

The root is modelled as a fluid queue: ``served(t) = min(served(t - 1) + 1, arrived(t))``,
where ``arrived`` counts the records the hierarchy's cores have emitted by cycle ``t``. This
ignores the pipeline latency of the tree (a few cycles per level) and the way backpressure
shifts a stalled core's later records (it stalls while its record waits; the fluid queue lets
it run ahead), so it is an estimate with stated limits, not a cycle-exact model. The predicted
T is the first cycle at which the roadmap holds ``target`` records.

:func:`predict_cycles` is the model; :func:`bounds` gives the two simple limits it lies
between: the cores' own pace (the combinatorial prediction) and the root's one record per
cycle for the records the hierarchy carries.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .models import ARCHS

__all__ = ["predict_cycles", "bounds"]


def _arrivals(stamps: Iterable[Sequence[int]], horizon: int) -> np.ndarray:
    """Records emitted by cycle t (inclusive) for t = 0 .. horizon - 1, summed over cores."""
    counts = np.zeros(horizon + 1, dtype=np.int64)
    for core in stamps:
        cycles = np.asarray(core, dtype=np.int64)
        if cycles.size and cycles.min() < 0:
            raise ValueError("Stamps must be cycles after start (>= 0)")
        np.add.at(counts, np.minimum(cycles, horizon), 1)
    return np.cumsum(counts)[:horizon]


def _check(stamps, target, arch, comb_cores):
    stamps = [list(s) for s in stamps]
    if not stamps:
        raise ValueError("At least one core's stamps are needed")
    if arch not in ARCHS:
        raise ValueError(f"Architecture must be one of {', '.join(ARCHS)}, not {arch!r}")
    n = len(stamps)
    if arch == "combinatorial":
        comb = set(range(n))
    elif arch == "hierarchical":
        comb = set()
    else:
        if comb_cores is None:
            raise ValueError("A hybrid needs its combinatorial cores")
        comb = {int(c) for c in comb_cores}
        if any(not 0 <= c < n for c in comb):
            raise ValueError(f"Combinatorial cores must be indices below {n}, not {comb_cores!r}")
    total = sum(len(s) for s in stamps)
    if not 1 <= target <= total:
        raise ValueError(f"Target must be 1 to the {total} records the stamps hold, not {target}")
    return stamps, comb


def predict_cycles(
    stamps: Sequence[Sequence[int]],
    target: int,
    arch: str,
    *,
    comb_cores: Iterable[int] | None = None,
) -> int:
    """Predicted cycles from ``start`` until the roadmap holds ``target`` records.

    ``stamps[k]``: the cycles at which core k emits its records when unhindered, in order (its
    root first). ``arch``: ``"combinatorial"``, ``"hierarchical"`` or ``"hybrid"`` (then
    ``comb_cores``: the combinatorial cores' indices). The stamps must hold at least
    ``target`` records in all."""
    stamps, comb = _check(stamps, target, arch, comb_cores)
    horizon = max(max(s) for s in stamps if s) + target + 2
    direct = _arrivals((s for k, s in enumerate(stamps) if k in comb), horizon)
    queued = _arrivals((s for k, s in enumerate(stamps) if k not in comb), horizon)
    # the root, one record per cycle: served(t) = min(served(t - 1) + 1, queued(t)) from
    # served(-1) = 0, unrolled: t + min(1, min over s <= t of queued(s) - s)
    t = np.arange(horizon)
    served = t + np.minimum(np.minimum.accumulate(queued - t), 1)
    reached = np.nonzero(direct + served >= target)[0]
    return int(reached[0]) + 1  # cycle t's records are in the roadmap after its edge


def bounds(
    stamps: Sequence[Sequence[int]],
    target: int,
    arch: str,
    *,
    comb_cores: Iterable[int] | None = None,
) -> dict[str, int]:
    """The two limits of :func:`predict_cycles`: ``cores`` (the cycle at which the cores
    together have emitted ``target`` records: no network waits) and ``root`` (the records that
    must pass the root, one per cycle, when the combinatorial cores deliver all they can)."""
    stamps, comb = _check(stamps, target, arch, comb_cores)
    all_stamps = np.sort(np.concatenate([np.asarray(s, dtype=np.int64) for s in stamps]))
    cores = int(all_stamps[target - 1]) + 1
    direct = sum(len(s) for k, s in enumerate(stamps) if k in comb)
    through_root = max(0, target - direct) if len(comb) < len(stamps) else 0
    return {"cores": cores, "root": through_root}
