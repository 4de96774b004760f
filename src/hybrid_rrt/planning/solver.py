"""The number M of combinatorial modules: branch and bound on the paper's cost function.

Problem (the paper's "Set Of Constraints")::

    maximise  J(M) = S_total(M) + 1 / P_total(M)       (see :mod:`.models`)
    over      integers 0 < M <= N
    subject   P_total(M) <= omega

Ties (several M with the same float J) go to the **smallest** M.

Branch and bound (:func:`solve_m`). A node is an integer interval ``[a, b]``. ``S_total`` and
``P_total`` are polynomials in M (``S_hier`` composed with ``N - M``, ``P_comb`` with ``M + 1``,
expanded once per solve), so their exact ranges over the real interval ``[a, b]`` are the
extremes of their values at ``a``, ``b`` and the real roots of their derivatives inside
``(a, b)`` (the roots are found once per solve; real parts of complex roots are added too, which
can only widen the candidate set). The bounds of a node are

* ``P_lo = min P_total - e_P`` and ``S_hi = max S_total + e_S``,
* ``J_hi = S_hi + 1 / P_lo`` (``+inf`` when ``P_lo <= 0``),

where ``e_S = 1e-9 * (sum |s_k| (N + b)^k + sum |c_k| b^k)`` (``s_k``, ``c_k`` the coefficients
of ``S_hier`` and ``S_comb``; ``e_P`` likewise with ``P_hier`` and ``P_comb`` at ``b + 1``)
bounds, with a wide margin, the rounding of the expansion and of every float evaluation. A node
of one integer is evaluated exactly, with the same evaluation exhaustive search uses
(:meth:`.ModelSet.evaluate`). A node is **pruned** when ``P_lo > omega`` or when ``J_hi`` cannot
beat the incumbent ``(J*, M*)`` (``J_hi < J*``, or ``J_hi == J*`` and ``a > M*``); a singleton is
also pruned when it is infeasible or not better than the incumbent. Nodes are expanded
best-first (largest ``J_hi``, then smallest ``a``) and split at ``(a + b) // 2``. ``explored``
counts every node whose bounds were computed (the root ``[1, N]`` included); each explored node
is split, pruned, or a singleton accepted as incumbent. The result equals exhaustive search
(:func:`exhaustive_m`), ties included.

An interval with ``P_lo <= 0`` is never pruned, so every M with a non-positive ``P_total`` is
reached as a singleton: the models are then not physical and :class:`ValueError` says so. If
the search ends without an incumbent no M is feasible, and :class:`InfeasibleBudget` says so.
Both messages name the smallest ``P_total`` over 1..N and the smallest M giving it, found by
the same kind of branch and bound minimising ``P_lo`` (:func:`smallest_power`), so they equal
exhaustive search's messages too. Models whose values could overflow float64
(``sum |c_k| (2N + 1)^k >= 1e300`` over the four series) are refused.

What the paper's own fits imply (computed by this module; ``tests/test_planning_solver.py``
checks every figure):

* The fits do not reproduce the paper's Table: Eq. 3 gives ``S_comb(64) = 5873.1``, against
  the measured 424.1 (Map 1, differential), 13.8 times more; ``S_hier(64) = 36.8`` against
  17.0 and ``P_hier(64) = 12.68 W`` against 4.4 W, while ``P_comb(64) = 36.09 W`` is close to
  the measured 34.3 W.
* With the paper's models, N = 64 and omega = 25 W give **M = 20** (S_total = 309.82,
  P_total = 24.90 W, J = 309.86); branch and bound explores 13 nodes and prunes 5. At 17 W
  (the hybrid's measured power at N = 64) they give M = 4 (S_total = 61.7), far from the
  measured hybrid speed-up of 323.6; at 40 W every module is combinatorial (M = 64,
  P_total = 38.26 W).
* ``J`` is dominated by ``S_total`` (``1 / P_total < 1``), which grows with M; so the optimum is
  the largest M within the budget, and the search is in effect a bisection for the budget's
  boundary. For N = 256 the smallest ``P_total`` is 47.71 W (M = 1), so smaller budgets are
  infeasible; at 60, 100 and 150 W the optimum is M = 25, 187 and 247, each found after
  exploring 17 nodes (8 pruned), where exhaustive search evaluates all 256.
* A model set fitted to the paper's Table for Map 1, differential (:func:`.paper_measurements`
  and the automatic degree rule: S_hier, P_hier and S_comb linear, P_comb quadratic) has a far
  flatter ``S_comb(N) = 6.64 N - 8.02`` and a cheaper hierarchical side
  (``P_hier(N) = 0.036 N + 2.19``). It moves the choice for N = 64 at 25 W from M = 20 to
  **M = 29** (S_total = 196.16, P_total = 24.92 W), and at 17 W from M = 4 to M = 13
  (S_total = 93.4): more combinatorial modules fit the budget, but each is worth far less. Neither
  model set reaches the measured hybrid point (S = 323.6 at 17.0 W).
"""

from __future__ import annotations

import heapq
import math
import numbers

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial import polynomial as _poly

from ..checks import check_int
from .models import _check_models, _check_n as _check_modules
from .models import ModelSet, cost

__all__ = [
    "best_measured",
    "MAX_N",
    "DEFAULT_POWER_BUDGET",
    "InfeasibleBudget",
    "Solution",
    "solve_m",
    "exhaustive_m",
    "smallest_power",
    "midpoint_budget",
    "resolve_m",
]

#: Largest number of modules accepted.
MAX_N = 1 << 20
#: omega, in watts, when a hybrid's M is ``"auto"`` and no budget is given (the CLI's default).
DEFAULT_POWER_BUDGET = 25.0
#: Relative margin of the bounds (see the module docstring).
_MARGIN = 1e-9


class InfeasibleBudget(ValueError):
    """No M from 1 to N meets the power budget.

    Attributes ``n``, ``power_budget``, ``min_power`` (the smallest achievable ``P_total``, W)
    and ``min_m`` (the smallest M that gives it).
    """

    def __init__(self, n, power_budget, min_power, min_m):
        self.n = n
        self.power_budget = power_budget
        self.min_power = min_power
        self.min_m = min_m
        super().__init__(
            f"No M from 1 to {n} meets the power budget of {power_budget:g} W: "
            f"the smallest achievable P_total is {min_power:.4f} W, at M={min_m}"
        )


class Solution:
    """The chosen M and its figures.

    Properties: ``n``, ``power_budget`` (W), ``m``, ``objective`` (J), ``speedup`` (S_total),
    ``power`` (P_total, W), ``explored`` and ``pruned`` (node counts; for exhaustive search
    ``explored`` is N and ``pruned`` 0), ``method`` (``"branch-and-bound"`` or
    ``"exhaustive"``) and ``models``.
    """

    def __init__(
        self, *, n, power_budget, m, objective, speedup, power, explored, pruned, method, models
    ):
        self._n = n
        self._power_budget = power_budget
        self._m = m
        self._objective = objective
        self._speedup = speedup
        self._power = power
        self._explored = explored
        self._pruned = pruned
        self._method = method
        self._models = models

    n = property(lambda self: self._n)
    power_budget = property(lambda self: self._power_budget)
    m = property(lambda self: self._m)
    objective = property(lambda self: self._objective)
    speedup = property(lambda self: self._speedup)
    power = property(lambda self: self._power)
    explored = property(lambda self: self._explored)
    pruned = property(lambda self: self._pruned)
    method = property(lambda self: self._method)
    models = property(lambda self: self._models)

    @property
    def hierarchical(self):
        """Number of hierarchical modules, ``N - M``."""
        return self._n - self._m

    def as_dict(self):
        return {
            "n": self._n,
            "power_budget": self._power_budget,
            "m": self._m,
            "hierarchical": self.hierarchical,
            "objective": self._objective,
            "speedup": self._speedup,
            "power": self._power,
            "explored": self._explored,
            "pruned": self._pruned,
            "method": self._method,
            "models": self._models.source,
        }

    def __repr__(self):
        return (
            f"Solution(N={self._n}, M={self._m}, J={self._objective:.6g}, "
            f"S_total={self._speedup:.6g}, P_total={self._power:.6g} W, {self._method}, "
            f"{self._explored} explored, {self._pruned} pruned)"
        )


def _check_n(n):
    n = _check_modules(n)
    if n > MAX_N:
        raise ValueError(f"Number of modules must be at most {MAX_N}, not {n}")
    return int(n)


def _check_budget(power_budget):
    if isinstance(power_budget, bool) or not isinstance(power_budget, numbers.Real):
        raise ValueError(
            f"Power budget must be a positive finite number of watts, not {power_budget!r}"
        )
    w = float(power_budget)
    if not (math.isfinite(w) and w > 0):
        raise ValueError(
            f"Power budget must be a positive finite number of watts, not {power_budget!r}"
        )
    return w


def _critical_points(poly):
    """Sorted real parts of the roots of ``poly``'s derivative (empty below degree 2)."""
    if poly.degree() < 2:
        return np.empty(0)
    return np.sort(np.real(poly.deriv().roots()))


class _NonPositivePower(Exception):
    """Internal: a singleton with ``P_total <= 0`` was reached."""


class _Problem:
    """``S_total`` and ``P_total`` of one (N, models) as polynomials in M, with their
    critical points and the coefficients of the rounding margins."""

    def __init__(self, n, models):
        self.n = n
        self.models = models
        h = Polynomial([float(n), -1.0])
        s_tot = (models.s_hier(h) + models.s_comb).trim()
        p_tot = (models.p_hier(h) + models.p_comb(Polynomial([1.0, 1.0]))).trim()
        self.s_coef = s_tot.coef
        self.p_coef = p_tot.coef
        self.s_crit = _critical_points(s_tot)
        self.p_crit = _critical_points(p_tot)
        self.abs = {
            k: np.abs(np.asarray(models.coefficients(k)))
            for k in ("S_hier", "S_comb", "P_hier", "P_comb")
        }

    def exact(self, m):
        """``(S_total, P_total, J)`` of one integer M, as exhaustive search computes them."""
        s, p, j = self.models.evaluate(self.n, np.array([m], dtype=np.float64))
        return float(s[0]), float(p[0]), float(j[0])

    @staticmethod
    def _range(coef, crit, a, b):
        lo = np.searchsorted(crit, a, side="right")
        hi = np.searchsorted(crit, b, side="left")
        pts = np.concatenate((np.array([a, b], dtype=np.float64), crit[lo:hi]))
        v = _poly.polyval(pts, coef)
        return float(v.min()), float(v.max())

    def power_low(self, a, b):
        """``P_lo`` of the integer interval ``[a, b]``: at most every float ``P_total(M)``."""
        e_p = _MARGIN * (
            _poly.polyval(self.n + float(b), self.abs["P_hier"])
            + _poly.polyval(b + 1.0, self.abs["P_comb"])
        )
        return self._range(self.p_coef, self.p_crit, a, b)[0] - e_p

    def bounds(self, a, b):
        """``(J_hi, P_lo)`` of the integer interval ``[a, b]`` (see the module docstring)."""
        e_s = _MARGIN * (
            _poly.polyval(self.n + float(b), self.abs["S_hier"])
            + _poly.polyval(float(b), self.abs["S_comb"])
        )
        s_hi = self._range(self.s_coef, self.s_crit, a, b)[1] + e_s
        p_lo = self.power_low(a, b)
        j_hi = s_hi + 1.0 / p_lo if p_lo > 0 else math.inf
        return j_hi, p_lo

    def smallest_power(self):
        """``(P_min, M)``: the smallest float ``P_total`` over M = 1..N, ties to the smallest
        M, by branch and bound on ``P_lo``.

        The incumbent is seeded with the exact values at 1, N and the integers around each
        critical point of ``P_total`` (where the integer minimum lies, up to rounding).
        """
        cand = {1, self.n}
        for r in self.p_crit:
            if 0 <= r <= self.n + 1:
                base = math.floor(r)
                cand.update(k for k in range(base - 1, base + 3) if 1 <= k <= self.n)
        ms = sorted(cand)
        _, p, _ = self.models.evaluate(self.n, np.array(ms, dtype=np.float64))
        k = int(np.argmin(p))  # first minimum: the smallest M
        best = (float(p[k]), ms[k])

        def beaten(p_lo, a):
            return p_lo > best[0] or (p_lo == best[0] and a > best[1])

        heap = [(self.power_low(1, self.n), 1, self.n)]
        while heap:
            p_lo, a, b = heapq.heappop(heap)
            if beaten(p_lo, a):
                continue
            if a == b:
                pa = self.exact(a)[1]
                if pa < best[0] or (pa == best[0] and a < best[1]):
                    best = (pa, a)
                continue
            mid = (a + b) // 2
            for lo, hi in ((a, mid), (mid + 1, b)):
                bound = self.exact(lo)[1] if lo == hi else self.power_low(lo, hi)
                if not beaten(bound, lo):
                    heapq.heappush(heap, (bound, lo, hi))
        return best


def _check_range(n, models):
    """Refuse models whose values could overflow float64 for M in 0..N: every evaluation is
    bounded by ``sum |c_k| (2N + 1)^k`` summed over the four series."""
    with np.errstate(over="ignore"):
        bound = sum(
            float(_poly.polyval(2.0 * n + 1.0, np.abs(models.coefficients(k))))
            for k in ("S_hier", "S_comb", "P_hier", "P_comb")
        )
    if not bound < 1e300:
        raise ValueError(f"The models overflow float64 for N={n}")


def _non_physical(n, p_min, m_min):
    return ValueError(
        f"The models give a non-positive total power, P_total({m_min}) = "
        f"{p_min:.6g} W (the smallest for M from 1 to {n})"
    )


def smallest_power(n: int, *, models: ModelSet | None = None):
    """``(P_min, M)``: the smallest ``P_total(M)`` over M = 1..N (W) and the smallest M
    giving it."""
    n = _check_n(n)
    models = _check_models(models)
    _check_range(n, models)
    return _Problem(n, models).smallest_power()


def solve_m(n: int, power_budget: float, models: ModelSet | None = None) -> Solution:
    """The M maximising ``J`` under the power budget, by branch and bound.

    Parameters
    ----------
    n : int
        Number of RRT modules N, from 1 to :data:`MAX_N`.
    power_budget : float
        omega, in watts (positive, finite).
    models : ModelSet or None
        Default: :data:`.PAPER_MODELS`.

    Returns
    -------
    Solution
        The best M and its figures.

    Raises
    ------
    InfeasibleBudget
        When no M meets the budget.
    ValueError
        When the models give a non-positive ``P_total`` for some M (both errors name the
        smallest ``P_total`` and its M, found by :func:`smallest_power`).
    """
    n = _check_n(n)
    omega = _check_budget(power_budget)
    models = _check_models(models)
    _check_range(n, models)
    prob = _Problem(n, models)

    best = None  # (J, M, S, P)
    explored = pruned = 0

    def beaten(j_hi, a):
        return best is not None and (j_hi < best[0] or (j_hi == best[0] and a > best[1]))

    heap: list[tuple] = []

    def visit(a, b):
        nonlocal best, explored, pruned
        explored += 1
        if a == b:
            s, p, j = prob.exact(a)
            if not p > 0:
                raise _NonPositivePower
            if p > omega or beaten(j, a):
                pruned += 1
            else:
                best = (j, a, s, p)
            return
        j_hi, p_lo = prob.bounds(a, b)
        if p_lo > omega or beaten(j_hi, a):
            pruned += 1
        else:
            heapq.heappush(heap, (-j_hi, a, b))

    try:
        visit(1, n)
        while heap:
            neg_j, a, b = heapq.heappop(heap)
            if beaten(-neg_j, a):
                pruned += 1
                continue
            mid = (a + b) // 2
            visit(a, mid)
            visit(mid + 1, b)
    except _NonPositivePower:
        raise _non_physical(n, *prob.smallest_power()) from None
    # An interval is only discarded when it holds no M with P_total <= omega, or none better
    # than an incumbent; an interval with P_lo <= 0 is never discarded, so every M with a
    # non-positive P_total is reached as a singleton. No incumbent therefore means infeasible.
    if best is None:
        raise InfeasibleBudget(n, omega, *prob.smallest_power())
    j, m, s, p = best
    return Solution(
        n=n,
        power_budget=omega,
        m=m,
        objective=j,
        speedup=s,
        power=p,
        explored=explored,
        pruned=pruned,
        method="branch-and-bound",
        models=models,
    )


def exhaustive_m(n: int, power_budget: float, models: ModelSet | None = None) -> Solution:
    """Reference search: evaluate every M from 1 to N; same result and errors as
    :func:`solve_m` (``explored`` is N, ``pruned`` 0)."""
    n = _check_n(n)
    omega = _check_budget(power_budget)
    models = _check_models(models)
    _check_range(n, models)
    m = np.arange(1, n + 1, dtype=np.float64)
    s, p, j = models.evaluate(n, m)
    k = int(np.argmin(p))  # first minimum: smallest M
    if not p[k] > 0:
        raise _non_physical(n, float(p[k]), k + 1)
    feasible = p <= omega
    if not feasible.any():
        raise InfeasibleBudget(n, omega, float(p[k]), k + 1)
    i = int(np.argmax(np.where(feasible, j, -np.inf)))  # first maximum: smallest M
    return Solution(
        n=n,
        power_budget=omega,
        m=i + 1,
        objective=float(j[i]),
        speedup=float(s[i]),
        power=float(p[i]),
        explored=n,
        pruned=0,
        method="exhaustive",
        models=models,
    )


def best_measured(points, power_budget: float):
    """The measured design the planner's problem picks: of ``(m, speedup, power)`` points
    (:func:`~.measurements.read_design_points`), the one with the largest
    ``J = speedup + 1 / power`` (:func:`~.models.cost`) among those with ``power <=
    power_budget``, ties to the smallest M. Returns ``(m, speedup, power, J)``, or None when no
    point is within the budget."""
    power_budget = _check_budget(power_budget)
    best = None
    for m, speedup, power in sorted(points):
        if power > power_budget:
            continue
        j = float(cost(speedup, power))
        if best is None or j > best[3]:
            best = (m, speedup, power, j)
    return best


def midpoint_budget(n: int, models: ModelSet | None = None) -> float:
    """``(P_total(0) + P_total(N)) / 2`` of the model set (the paper's by default): a budget
    that gives an interior M (with one fixed budget the paper's models give M = N for small N
    and no feasible M for large N). The benchmarks' ``"mid"`` budget."""
    from .models import total_power

    return 0.5 * (total_power(n, 0, models=models) + total_power(n, n, models=models))


def resolve_m(n: int, m, power_budget=DEFAULT_POWER_BUDGET, models: ModelSet | None = None) -> int:
    """The hybrid's M for N modules: the one place that turns what a user gives into M.

    ``m`` is an integer from 0 to N, or ``"auto"``: :func:`solve_m` under ``power_budget``
    (watts, or ``"mid"`` for :func:`midpoint_budget`). Raises :class:`ValueError` (or
    :class:`InfeasibleBudget`) for anything else.
    """
    n = _check_n(n)
    if isinstance(m, str):
        if m != "auto":
            raise ValueError(f"M must be an integer from 0 to {n} or 'auto', not {m!r}")
        if power_budget == "mid":
            power_budget = midpoint_budget(n, models=models)
        return solve_m(n, power_budget, models=models).m
    return check_int(m, "M", lo=0, hi=n)
