"""Planning a hybrid: how many modules are combinatorial (M), and which ones.

* :mod:`.models`: the speed-up and power polynomials of both architectures (:class:`ModelSet`,
  :data:`PAPER_MODELS`), the cost function ``J(M) = S_total(M) + 1 / P_total(M)``
  (:func:`objective`, :func:`total_speedup`, :func:`total_power`).
* :mod:`.measurements`: measured rows (:class:`Measurement`, :func:`read_measurements`, the
  paper's Table as :func:`paper_measurements`); :mod:`.fitting`: the models fitted to them
  (:func:`fit_models`).
* :mod:`.solver`: the M maximising J under a power budget, by branch and bound
  (:func:`solve_m`), and the exhaustive reference (:func:`exhaustive_m`); the best of measured
  designs under the same budget (:func:`best_measured`, on :func:`read_design_points`).
* :mod:`.tagging`: the paper's BFS area estimate ``A_comb`` and the choice of the M
  combinatorial cores (:func:`tag_cores`).

:func:`plan` does both steps.
"""

from ..maps.starts import Decomposition, decompose
from .fitting import FitReport, SeriesFit, fit_models
from .measurements import Measurement, paper_measurements, read_design_points, read_measurements
from .models import (
    SERIES,
    ModelSet,
    PAPER_MODELS,
    cost,
    objective,
    paper_models,
    total_power,
    total_speedup,
)
from .solver import (
    DEFAULT_POWER_BUDGET,
    InfeasibleBudget,
    MAX_N,
    best_measured,
    Solution,
    exhaustive_m,
    midpoint_budget,
    resolve_m,
    smallest_power,
    solve_m,
)
from .tagging import Tagging, bfs_distances, combinatorial_cores, tag_cores

__all__ = [
    "SERIES",
    "ModelSet",
    "PAPER_MODELS",
    "paper_models",
    "Measurement",
    "read_measurements",
    "read_design_points",
    "paper_measurements",
    "SeriesFit",
    "FitReport",
    "fit_models",
    "objective",
    "cost",
    "total_speedup",
    "total_power",
    "InfeasibleBudget",
    "MAX_N",
    "Solution",
    "solve_m",
    "exhaustive_m",
    "best_measured",
    "smallest_power",
    "DEFAULT_POWER_BUDGET",
    "midpoint_budget",
    "resolve_m",
    "Tagging",
    "bfs_distances",
    "tag_cores",
    "combinatorial_cores",
    "Plan",
    "plan",
]


class Plan:
    """The result of :func:`plan`: :attr:`solution` (a :class:`Solution`) and :attr:`tagging`
    (a :class:`Tagging`, or None when no map was given)."""

    def __init__(self, solution, tagging):
        self._solution = solution
        self._tagging = tagging

    solution = property(lambda self: self._solution)
    tagging = property(lambda self: self._tagging)

    @property
    def m(self):
        return self._solution.m

    def as_dict(self):
        out = self._solution.as_dict()
        if self._tagging is not None:
            out.update({k: v for k, v in self._tagging.as_dict().items() if k not in ("n", "m")})
        return out

    def __repr__(self):
        return f"Plan({self._solution!r}, {self._tagging!r})"


def plan(n, power_budget, *, models=None, grid=None, starts=None, alpha=None, seed=1):
    """Solve for M (:func:`solve_m`), then, given a map, tag the M combinatorial cores.

    ``starts`` is ``"kmeans"`` (the default with a map), ``"random"``, a list of N cells or a
    :class:`~hybrid_rrt.maps.starts.Decomposition`; ``seed`` seeds the first two. ``starts``
    and ``alpha`` need ``grid``.
    """
    solution = solve_m(n, power_budget, models=models)
    if grid is None:
        if starts is not None:
            raise ValueError("Starts need a map (grid) to be placed on")
        if alpha is not None:
            raise ValueError("Alpha needs a map (grid) to tag cores on")
        return Plan(solution, None)
    if starts is None:
        starts = "kmeans"
    if isinstance(starts, Decomposition):
        cells = starts.starts
        if len(cells) != solution.n:
            raise ValueError(f"{len(cells)} starts given for {solution.n} cores")
    else:
        cells = decompose(grid, solution.n, seed=seed, starts=starts).starts
    return Plan(solution, tag_cores(grid, cells, solution.m, alpha=alpha))
