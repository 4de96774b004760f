"""Branch and bound for M against exhaustive search, node counts, errors, the docstring's
figures."""

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from numpy.polynomial import Polynomial

from hybrid_rrt.planning import (
    PAPER_MODELS,
    InfeasibleBudget,
    ModelSet,
    exhaustive_m,
    fit_models,
    objective,
    paper_measurements,
    smallest_power,
    solve_m,
    total_power,
)
from hybrid_rrt.planning.solver import MAX_N


def outcome(fn, *args, **kw):
    """Comparable result of a search: its figures, or its error's type and message."""
    try:
        s = fn(*args, **kw)
    except ValueError as exc:
        return type(exc).__name__, str(exc)
    return s.m, s.objective, s.speedup, s.power


# -- the figures stated in solver.py's docstring ----------------------------------------------
def test_paper_n64_at_25w():
    s = solve_m(64, 25)
    assert (s.m, s.hierarchical) == (20, 44)
    assert s.speedup == pytest.approx(309.8184)
    assert s.power == pytest.approx(24.901376)
    assert s.objective == pytest.approx(309.8184 + 1 / 24.901376)
    assert (s.explored, s.pruned) == (13, 5)
    assert s.method == "branch-and-bound" and s.models is PAPER_MODELS
    # M = 21 is the first M over budget: the optimum sits on the budget's boundary.
    assert total_power(64, 21) > 25


@pytest.mark.parametrize(
    "omega, m, speedup, power", [(17, 4, 61.684, 16.832), (40, 64, 5875.924, 38.264)]
)
def test_paper_n64_other_budgets(omega, m, speedup, power):
    s = solve_m(64, omega)
    assert s.m == m
    assert s.speedup == pytest.approx(speedup)
    assert s.power == pytest.approx(power)


def test_paper_n256_figures():
    assert smallest_power(256) == (pytest.approx(47.710928), 1)
    for omega, m in ((60, 25), (100, 187), (150, 247)):
        s = solve_m(256, omega)
        assert s.m == m
        assert (s.explored, s.pruned) == (17, 8)


def test_fitted_table_models_move_m():
    fitted = fit_models(paper_measurements(1, "differential")).models
    s = solve_m(64, 25, models=fitted)
    assert s.m == 29
    assert s.speedup == pytest.approx(196.157, abs=1e-3)
    assert s.power == pytest.approx(24.9183, abs=1e-4)
    s17 = solve_m(64, 17, models=fitted)
    assert s17.m == 13 and s17.speedup == pytest.approx(93.4485, abs=1e-4)


# -- equality with exhaustive search ----------------------------------------------------------
@pytest.mark.parametrize("omega", [5, 16, 25, 48, 100, 1e6])
def test_equals_exhaustive_paper_models_n1_to_256(omega):
    for n in range(1, 257):
        assert outcome(solve_m, n, omega) == outcome(exhaustive_m, n, omega), n


def test_exhaustive_is_argmax_of_objective():
    n, omega = 40, 20
    m = np.arange(1, n + 1)
    j = np.where(total_power(n, m) <= omega, objective(n, m), -np.inf)
    assert exhaustive_m(n, omega).m == int(m[np.argmax(j)])
    e = exhaustive_m(n, omega)
    assert (e.explored, e.pruned, e.method) == (n, 0, "exhaustive")


coefficient = st.one_of(
    st.integers(-6, 6).map(float),
    st.floats(-10, 10, allow_nan=False, allow_infinity=False, width=32).map(float),
)


def poly(max_degree):
    return st.lists(coefficient, min_size=1, max_size=max_degree + 1).map(Polynomial)


@settings(
    max_examples=250, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    sh=poly(3),
    ph=poly(2),
    sc=poly(3),
    pc=poly(3),
    n=st.integers(1, 300),
    omega=st.sampled_from([0.5, 3.0, 20.0, 150.0, 1e5, 1e9]),
)
def test_equals_exhaustive_random_models(sh, ph, sc, pc, n, omega):
    models = ModelSet(sh, ph, sc, pc)
    assert outcome(solve_m, n, omega, models=models) == outcome(
        exhaustive_m, n, omega, models=models
    )


@settings(max_examples=150, deadline=None, database=None)
@given(
    c=st.integers(0, 3),
    k=st.integers(1, 4),
    n=st.integers(1, 120),
    omega=st.sampled_from([5.0, 50.0, 500.0]),
)
def test_ties_go_to_smallest_m(c, k, n, omega):
    # S_total constant and P_total constant too: every feasible M ties, M = 1 must win.
    models = ModelSet(
        Polynomial([c]), Polynomial([k, 1.0]), Polynomial([0.0]), Polynomial([0.0, 1.0])
    )
    got = outcome(solve_m, n, omega, models=models)
    assert got == outcome(exhaustive_m, n, omega, models=models)
    if n + 1 + k <= omega:  # P_total(M) = k + N + 1 for every M
        assert got[0] == 1
    else:
        assert got[0] == "InfeasibleBudget"


def test_plateau_tie_inside_range():
    # S_total(M) = -110 + 21 M - M^2 is symmetric about M = 10.5, P_total is constant: M = 10
    # and M = 11 tie for the maximum and the smaller wins.
    n = 30
    models = ModelSet(
        Polynomial([0.0]), Polynomial([1.0]), Polynomial([-110.0, 21.0, -1.0]), Polynomial([0.0])
    )
    s = solve_m(n, 100, models=models)
    assert objective(n, 10, models=models) == objective(n, 11, models=models)
    assert s.m == 10 == exhaustive_m(n, 100, models=models).m


def test_interior_local_maximum_is_found():
    # S_total(M) = M^3/3 - 32.5 M^2 + 900 M: local maximum at M = 20 (7666.7), local minimum
    # at 45, and S_total(57) = 7438.5. Bounds from interval endpoints alone would find 57 first
    # and prune [1, 29] (endpoint values 867.8 and 6897.2); the critical point keeps it.
    models = ModelSet(
        Polynomial([0.0]),
        Polynomial([1.0]),
        Polynomial([0.0, 900.0, -32.5, 1 / 3]),
        Polynomial([0.0]),
    )
    s = solve_m(57, 10, models=models)
    assert s.m == 20 == exhaustive_m(57, 10, models=models).m
    assert s.speedup == pytest.approx(8000 / 3 - 13000 + 18000)
    assert objective(57, 57, models=models) < s.objective


# -- node counts -------------------------------------------------------------------------------
@pytest.mark.parametrize("omega", [48, 60, 100, 150, 1e6])
def test_n256_explores_under_a_quarter(omega):
    s = solve_m(256, omega)
    assert s.explored < 256 // 4
    assert 0 < s.pruned < s.explored
    # Every split makes two nodes; every node is split, pruned or accepted as incumbent.
    splits, rest = divmod(s.explored - 1, 2)
    assert rest == 0
    assert 1 <= s.explored - s.pruned - splits <= 9  # incumbents accepted: a handful


def test_nodes_grow_logarithmically():
    counts = [solve_m(n, 1e15).explored for n in (1 << 10, 1 << 14, MAX_N)]
    assert counts == sorted(counts)
    assert counts[-1] <= 4 * 20 + 1  # N = 2^20 modules


# -- errors ------------------------------------------------------------------------------------
def test_infeasible_budget_message():
    msg = (
        "No M from 1 to 64 meets the power budget of 10 W: the smallest achievable P_total "
        "is 15.0709 W, at M=1"
    )
    with pytest.raises(InfeasibleBudget, match=re.escape(msg)) as info:
        solve_m(64, 10)
    assert isinstance(info.value, ValueError)
    assert (info.value.min_m, info.value.n, info.value.power_budget) == (1, 64, 10)
    assert info.value.min_power == pytest.approx(15.070928)
    with pytest.raises(InfeasibleBudget, match=re.escape(msg)):
        exhaustive_m(64, 10)


def test_infeasible_minimum_inside_range():
    # P_total(M) = (M - 7)^2 + 3: smallest at M = 7.
    models = ModelSet(
        Polynomial([1.0]), Polynomial([0.0]), Polynomial([1.0]), Polynomial([67.0, -16.0, 1.0])
    )  # P_comb(M + 1) = (M-7)^2 + 3
    assert smallest_power(20, models=models) == (3.0, 7)
    with pytest.raises(
        InfeasibleBudget,
        match=re.escape(
            "No M from 1 to 20 meets the power budget of 2.5 W: the smallest achievable "
            "P_total is 3.0000 W, at M=7"
        ),
    ):
        solve_m(20, 2.5, models=models)


def test_non_positive_power():
    models = ModelSet(
        Polynomial([1.0]), Polynomial([-5.0]), Polynomial([1.0]), Polynomial([0.0, 1.0])
    )  # P_total(M) = M - 4
    msg = (
        "The models give a non-positive total power, P_total(1) = -3 W (the smallest for "
        "M from 1 to 10)"
    )
    for fn in (solve_m, exhaustive_m):
        with pytest.raises(ValueError, match=re.escape(msg)):
            fn(10, 100, models=models)


@pytest.mark.parametrize(
    "n, omega, message",
    [
        (0, 25, "Number of modules must be a positive integer, not 0"),
        (-3, 25, "Number of modules must be a positive integer, not -3"),
        (MAX_N + 1, 25, f"Number of modules must be at most {MAX_N}, not {MAX_N + 1}"),
        (8, 0, "Power budget must be a positive finite number of watts, not 0"),
        (8, -1.5, "Power budget must be a positive finite number of watts, not -1.5"),
        (8, float("inf"), "Power budget must be a positive finite number of watts, not inf"),
        (8, float("nan"), "Power budget must be a positive finite number of watts, not nan"),
        (8, "25", "Power budget must be a positive finite number of watts, not '25'"),
    ],
)
def test_argument_errors(n, omega, message):
    for fn in (solve_m, exhaustive_m):
        with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
            fn(n, omega)


def test_model_errors():
    with pytest.raises(ValueError, match=re.escape("Models must be a ModelSet, not 'paper'")):
        solve_m(8, 25, models="paper")
    huge = ModelSet(
        Polynomial([1.0]), Polynomial([1.0]), Polynomial([0.0] * 60 + [1e10]), Polynomial([1.0])
    )
    with pytest.raises(ValueError, match=re.escape("The models overflow float64 for N=100000")):
        solve_m(100000, 25, models=huge)


def test_solution_as_dict():
    d = solve_m(64, 25).as_dict()
    assert d["m"] == 20 and d["n"] == 64 and d["hierarchical"] == 44
    assert d["models"] == "paper" and d["explored"] == 13 and d["pruned"] == 5
    assert set(d) >= {"n", "m", "objective", "speedup", "power", "explored", "pruned"}
