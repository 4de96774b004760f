"""The golden model's trees of a plan, grown once for every roadmap checked against them.

A sweep runs the three architectures of a cell (map, robot, N) at the same seeds, and each run
checks its roadmap against the model (:func:`~hybrid_rrt.model.check_roadmap`). The model's
trees of a plan are the same for all three (the write network decides only the order in which
records reach the roadmap), so growing them again for every architecture was two thirds of the
checks' time (2,134 of the 2026-12-24 sweep's CPU-seconds went to checks).

:func:`check_roadmap_cached` checks a roadmap exactly as :func:`~hybrid_rrt.model.check_roadmap`
does, with the plan's model cores kept, as far as they have been grown, in a file under
:func:`~.env.build_root` ``/model``. The file is named by the plan (every configuration and
seed, the map's cells included) and :func:`~.verilog.source_digest` (an edit to any source file
of the package grows the trees anew). A check that needs a tree further than the file has it
grows the loaded model on (the model cores keep their LFSR and search state) and writes the
file again; parallel checks of one plan each write a whole file
(:func:`~hybrid_rrt.util.write_atomic`), and any one of them is a valid state of the same
deterministic models.

What the cache cannot do: make a roadmap pass. Every record is still compared with the model's
record for its core and index; only the model's own work is shared.
"""

from __future__ import annotations

import hashlib
import pickle
from pathlib import Path

from ..model import check_roadmap
from ..util import write_atomic
from .env import build_root
from .verilog import source_digest

__all__ = ["check_roadmap_cached", "model_path"]


def model_path(plan) -> Path:
    """The file that keeps ``plan``'s grown model cores."""
    h = hashlib.sha256(source_digest())
    h.update(pickle.dumps(tuple(plan.configs), protocol=4))
    return build_root() / "model" / f"{h.hexdigest()[:32]}.pickle"


def _load(path: Path, n: int) -> list:
    try:
        models = pickle.loads(path.read_bytes())
    except (OSError, EOFError, pickle.UnpicklingError):
        return [None] * n
    if not isinstance(models, list) or len(models) != n:
        return [None] * n
    return models


def _grown(models) -> tuple[int, ...]:
    return tuple(-1 if m is None else len(m.records) for m in models)


def check_roadmap_cached(records, plan, *, max_errors: int = 10):
    """:func:`~hybrid_rrt.model.check_roadmap` of ``records`` against ``plan`` (an
    :class:`~hybrid_rrt.model.ExplorationPlan`), its model cores loaded from and kept in
    :func:`model_path` (see the module docstring)."""
    path = model_path(plan)
    models = _load(path, len(plan.configs))
    before = _grown(models)
    result = check_roadmap(records, plan, max_errors=max_errors, models=models)
    if _grown(models) != before:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, pickle.dumps(models, protocol=pickle.HIGHEST_PROTOCOL))
    return result
