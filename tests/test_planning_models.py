"""Model sets: the paper's polynomials, validation, JSON, the cost function, fitting."""

import json
import re

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from numpy.polynomial import Polynomial

from hybrid_rrt.planning import (
    PAPER_MODELS,
    ModelSet,
    fit_models,
    objective,
    paper_measurements,
    paper_models,
    read_measurements,
    total_power,
    total_speedup,
)


def models(sh, ph, sc, pc, **kw):
    return ModelSet(Polynomial(sh), Polynomial(ph), Polynomial(sc), Polynomial(pc), **kw)


# -- the paper's models ----------------------------------------------------------------------
def test_paper_coefficients():
    assert PAPER_MODELS.coefficients("S_hier") == (2.8, 0.41, 0.0019)
    assert PAPER_MODELS.coefficients("P_hier") == (1.8, 0.17)
    assert PAPER_MODELS.coefficients("S_comb") == (3.3, 5.7, 0.0, 0.021)
    assert PAPER_MODELS.coefficients("P_comb") == (1.0, 0.79, -0.0048, 1.6e-5)
    assert paper_models() is PAPER_MODELS
    assert PAPER_MODELS.source == "paper"


def test_paper_values_at_64_against_table():
    # Eq. 3 at N = 64 against the Table's combinatorial speed-up, Map 1, differential.
    table = {(r.arch, r.n): r for r in paper_measurements(1, "differential")}
    assert table["combinatorial", 64].speedup == 424.1
    assert PAPER_MODELS.s_comb(64) == pytest.approx(0.021 * 64**3 + 5.7 * 64 + 3.3)
    assert PAPER_MODELS.s_comb(64) == pytest.approx(5873.124)
    assert PAPER_MODELS.s_comb(64) / 424.1 == pytest.approx(13.848, abs=1e-3)
    assert PAPER_MODELS.s_hier(64) == pytest.approx(36.8224)
    assert PAPER_MODELS.p_hier(64) == pytest.approx(12.68)
    assert PAPER_MODELS.p_comb(64) == pytest.approx(36.093504)
    assert table["hierarchical", 64].power == 4.4
    assert table["combinatorial", 64].power == 34.3


def test_paper_measurements_shape_and_errors():
    rows = paper_measurements(2, "quadcopter")
    assert len(rows) == 12
    assert {r.arch for r in rows} == {"combinatorial", "hierarchical", "hybrid"}
    hyb = [r for r in rows if r.arch == "hybrid" and r.n == 64][0]
    assert (hyb.speedup, hyb.power) == (322.8, 17.4)
    with pytest.raises(ValueError, match=re.escape("Map index must be 1, 2 or 3, not 4")):
        paper_measurements(4)
    with pytest.raises(
        ValueError,
        match=re.escape("Kinematics must be one of differential, quadcopter, fixedwing, not 'car'"),
    ):
        paper_measurements(1, "car")


# -- ModelSet ---------------------------------------------------------------------------------
def test_properties_are_read_only_copies():
    m = models([1, 2], [3, 4], [5, 6], [7, 8])
    p = m.s_hier
    p.coef[0] = 100.0
    assert m.s_hier(0) == 1.0
    with pytest.raises(AttributeError):
        m.s_hier = Polynomial([0])
    with pytest.raises(AttributeError):
        m.source = "x"


def test_domain_converted_and_zeros_trimmed():
    p = Polynomial([1.0, 2.0, 0.5], domain=[0, 10], window=[-1, 1])
    m = ModelSet(p, Polynomial([1, 0, 0]), p, Polynomial([2.0]))
    x = np.array([0.0, 3.0, 7.5, 10.0])
    np.testing.assert_allclose(m.s_hier(x), p(x), rtol=1e-12)
    assert m.coefficients("P_hier") == (1.0,)
    assert np.array_equal(m.s_hier.domain, [-1, 1])


@pytest.mark.parametrize(
    "args, message",
    [
        (
            (Polynomial([1]), Polynomial([1]), Polynomial([1]), [1, 2]),
            "Power model P_comb must be a polynomial, not [1, 2]",
        ),
        (
            ("x", Polynomial([1]), Polynomial([1]), Polynomial([1])),
            "Speed-up model S_hier must be a polynomial, not 'x'",
        ),
        (
            (Polynomial([1]), Polynomial([1, np.inf]), Polynomial([1]), Polynomial([1])),
            "Power model P_hier must have finite coefficients, not [1.0, inf]",
        ),
        (
            (Polynomial([1]), Polynomial([1]), Polynomial([1 + 2j]), Polynomial([1])),
            "Speed-up model S_comb must have real coefficients, not [(1+2j)]",
        ),
    ],
)
def test_validation_messages(args, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        ModelSet(*args)


def test_source_must_be_string():
    with pytest.raises(ValueError, match=re.escape("Model source must be a string or None, not 3")):
        models([1], [1], [1], [1], source=3)


def test_series_lookup():
    with pytest.raises(
        ValueError, match=re.escape("Series must be one of S_hier, P_hier, S_comb, P_comb, not 'S'")
    ):
        PAPER_MODELS.series("S")
    assert PAPER_MODELS.series("P_hier")(10) == pytest.approx(3.5)


def test_equality_and_hash():
    a = models([1, 2], [3], [4], [5], source="a")
    b = models([1, 2], [3], [4], [5], source="b")
    c = models([1, 2.5], [3], [4], [5])
    assert a == b and hash(a) == hash(b)
    assert a != c


# -- JSON -------------------------------------------------------------------------------------
def test_json_round_trip(tmp_path):
    text = PAPER_MODELS.to_json()
    obj = json.loads(text)
    assert obj == {
        "format": "hybrid_rrt.planning.models/1",
        "source": "paper",
        "S_hier": [2.8, 0.41, 0.0019],
        "P_hier": [1.8, 0.17],
        "S_comb": [3.3, 5.7, 0.0, 0.021],
        "P_comb": [1.0, 0.79, -0.0048, 1.6e-5],
    }
    back = ModelSet.from_json(text)
    assert back == PAPER_MODELS and back.source == "paper"
    path = tmp_path / "m.json"
    fitted = fit_models(paper_measurements()).models
    fitted.save(path)
    loaded = ModelSet.load(path)
    assert loaded == fitted
    for k in ("S_hier", "P_hier", "S_comb", "P_comb"):
        assert loaded.coefficients(k) == fitted.coefficients(k)  # bit-exact


@pytest.mark.parametrize(
    "obj, message",
    [
        ([1, 2], "Model set must be a JSON object, not list"),
        ({"S_hier": [1], "P_hier": [1], "S_comb": [1]}, "Model set has no P_comb coefficients"),
        (
            {"S_hier": [1], "P_hier": [1], "S_comb": [1], "P_comb": [1], "extra": 1},
            "Model set has unknown key 'extra'",
        ),
        (
            {"format": "v2", "S_hier": [1], "P_hier": [1], "S_comb": [1], "P_comb": [1]},
            "Model set has format 'v2', expected 'hybrid_rrt.planning.models/1'",
        ),
        (
            {"S_hier": [], "P_hier": [1], "S_comb": [1], "P_comb": [1]},
            "Model set: S_hier must be a non-empty list of numbers, not []",
        ),
        (
            {"S_hier": [1, "2"], "P_hier": [1], "S_comb": [1], "P_comb": [1]},
            "Model set: S_hier must be a non-empty list of numbers, not [1, '2']",
        ),
    ],
)
def test_from_dict_errors(obj, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        ModelSet.from_dict(obj)


def test_load_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(
        ValueError,
        match=re.escape(
            f"Model file {str(bad)!r} is not valid JSON: Expecting property name enclosed in "
            f"double quotes at line 1"
        ),
    ):
        ModelSet.load(bad)


# -- the cost function ------------------------------------------------------------------------
def test_total_speedup_power_objective_definitions():
    n, m = 64, 20
    s = PAPER_MODELS.s_hier(n - m) + PAPER_MODELS.s_comb(m)
    p = PAPER_MODELS.p_hier(n - m) + PAPER_MODELS.p_comb(m + 1)  # M + 1 combinatorial blocks
    assert total_speedup(n, m) == pytest.approx(s, rel=1e-15)
    assert total_power(n, m) == pytest.approx(p, rel=1e-15)
    assert total_power(n, m) != pytest.approx(
        PAPER_MODELS.p_hier(n - m) + PAPER_MODELS.p_comb(m), rel=1e-6
    )
    assert objective(n, m) == pytest.approx(s + 1 / p, rel=1e-15)
    assert objective(n, m) == pytest.approx(309.8585584, rel=1e-9)


def test_objective_arrays_and_extremes():
    m = np.arange(0, 9)
    j = objective(8, m)
    assert j.shape == (9,)
    s = PAPER_MODELS.s_hier(8 - m) + PAPER_MODELS.s_comb(m)
    p = PAPER_MODELS.p_hier(8 - m) + PAPER_MODELS.p_comb(m + 1)
    np.testing.assert_allclose(j, s + 1 / p, rtol=1e-15)
    # M = 0 is pure hierarchical plus the merging block, M = N pure combinatorial.
    assert total_speedup(8, 0) == pytest.approx(PAPER_MODELS.s_hier(8) + 3.3)
    assert total_speedup(8, 8) == pytest.approx(PAPER_MODELS.s_comb(8) + 2.8)


def test_objective_errors():
    with pytest.raises(ValueError, match=re.escape("M must be between 0 and N=8, not 9")):
        objective(8, 9)
    with pytest.raises(ValueError, match=re.escape("M must be between 0 and N=8, not -1")):
        total_power(8, np.array([0, -1]))
    with pytest.raises(
        TypeError, match=re.escape("M must be an integer or an array of integers, not 2.5")
    ):
        total_speedup(8, 2.5)
    with pytest.raises(
        ValueError, match=re.escape("Number of modules must be a positive integer, not 0")
    ):
        objective(0, 0)
    neg = models([1], [-5.0], [1], [1.0, 1.0])  # P_total(M) = -5 + M + 2 = M - 3
    assert objective(8, 5, models=neg) == pytest.approx(1 + 1 + 1 / 2)
    with pytest.raises(
        ValueError,
        match=re.escape(
            "Total power P_total(3) = 0 W is not positive; the models are not physical there"
        ),
    ):
        objective(8, np.array([4, 3, 2]), models=neg)
    with pytest.raises(ValueError, match=re.escape("Models must be a ModelSet, not 'paper'")):
        objective(8, 3, models="paper")


# -- measurements -----------------------------------------------------------------------------
def test_read_csv_with_extra_columns_and_any_order(tmp_path):
    f = tmp_path / "r.csv"
    f.write_text(
        "map,Power,n,arch,speedup\nmap1,6.2,4,combinatorial,27\n\n"
        "map1,2.1, 4 ,Hierarchical,2.2\nmap1,2.8,4,hybrid,20\n"
    )
    rows = read_measurements(f)
    assert rows == [
        ("combinatorial", 4, 27.0, 6.2),
        ("hierarchical", 4, 2.2, 2.1),
        ("hybrid", 4, 20.0, 2.8),
    ]
    assert rows[1].arch == "hierarchical" and rows[1].power == 2.1


def test_read_json_list_and_lines(tmp_path):
    recs = [
        {"arch": "combinatorial", "n": 4, "speedup": 27, "power": 6.2, "note": "x"},
        {"arch": "hierarchical", "n": 16, "speedup": 9.7, "power": 3.0},
    ]
    a = tmp_path / "a.json"
    a.write_text(json.dumps(recs))
    b = tmp_path / "b.jsonl"
    b.write_text("\n".join(json.dumps(r) for r in recs) + "\n")
    assert (
        read_measurements(a)
        == read_measurements(b)
        == [("combinatorial", 4, 27.0, 6.2), ("hierarchical", 16, 9.7, 3.0)]
    )


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "{f}: empty file, expected a CSV header with columns arch, n, speedup, power"),
        (
            "arch,n,power\n",
            "{f}: CSV header has no 'speedup' column (needs arch, n, speedup, power)",
        ),
        ("arch,n,speedup,power\nhybrid,4,1\n", "{f} line 2: 3 fields, the header has 4"),
        (
            "arch,n,speedup,power\nmixed,4,1,1\n",
            "{f} line 2: architecture must be hierarchical, combinatorial or hybrid, not 'mixed'",
        ),
        (
            "arch,n,speedup,power\ncombinatorial,4.5,1,1\n",
            "{f} line 2: n must be a positive integer, not '4.5'",
        ),
        (
            "arch,n,speedup,power\ncombinatorial,4,1,-2\n",
            "{f} line 2: power must be a positive number, not '-2'",
        ),
        (
            "arch,n,speedup,power\ncombinatorial,4,nan,2\n",
            "{f} line 2: speedup must be a positive number, not 'nan'",
        ),
        ("arch,n,speedup,power\n", "{f}: no measurements"),
        ("[1, 2]", "{f} item 0: a measurement must be an object, not 1"),
        ('[{"arch": "hybrid", "n": 4, "speedup": 1}]', "{f} item 0: missing field 'power'"),
        ("[1, ", "{f}: not valid JSON: Expecting value at line 1"),
        (
            '{"arch": "hybrid", "n": 4, "speedup": 1, "power": 1}\n{oops\n',
            "{f} line 2: not valid JSON: Expecting property name enclosed in double quotes",
        ),
    ],
)
def test_read_errors(tmp_path, text, message):
    f = tmp_path / "data.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match="^" + re.escape(message.format(f=f)) + "$"):
        read_measurements(f)


# -- fitting ----------------------------------------------------------------------------------
TRUE = {
    "S_hier": [2.0, 0.5, 0.01],
    "P_hier": [1.5, 0.2],
    "S_comb": [3.0, 4.0, 0.0, 0.02],
    "P_comb": [1.0, 0.8, -0.004],
}


def synthetic_rows(ns, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for arch, (s, p) in (
        ("hierarchical", ("S_hier", "P_hier")),
        ("combinatorial", ("S_comb", "P_comb")),
    ):
        for n in ns:
            sv = Polynomial(TRUE[s])(n) * (1 + noise * rng.standard_normal())
            pv = Polynomial(TRUE[p])(n) * (1 + noise * rng.standard_normal())
            rows.append((arch, n, sv, pv))
    return rows


def test_fit_recovers_exact_polynomials():
    report = fit_models(synthetic_rows(range(1, 41)))
    assert {k: f.degree for k, f in report.series.items()} == {
        "S_hier": 2,
        "P_hier": 1,
        "S_comb": 3,
        "P_comb": 2,
    }
    for k, coef in TRUE.items():
        got = np.zeros(4)
        got[: len(report.models.coefficients(k))] = report.models.coefficients(k)
        want = np.zeros(4)
        want[: len(coef)] = coef
        np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-9)
        assert report.series[k].rms < 1e-9
    assert report.models.source == "fit"
    assert report.used == 80 and report.skipped == 0


def test_fit_with_noise_recovers_degrees_and_values():
    report = fit_models(synthetic_rows([2, 4, 8, 12, 16, 24, 32, 48, 64], noise=0.002, seed=3))
    assert report.series["S_comb"].degree == 3
    assert report.series["P_hier"].degree == 1
    for k, coef in TRUE.items():
        x = np.array([4.0, 32.0, 64.0])
        np.testing.assert_allclose(report.models.series(k)(x), Polynomial(coef)(x), rtol=0.02)


def test_fit_from_csv_file_and_hybrid_rows_skipped(tmp_path):
    f = tmp_path / "results.csv"
    lines = ["arch,n,speedup,power,seed"]
    for arch, n, s, p in synthetic_rows(range(1, 13)) + [("hybrid", 8, 50.0, 9.0)]:
        lines.append(f"{arch},{n},{float(s)!r},{float(p)!r},1")
    f.write_text("\n".join(lines) + "\n")
    report = fit_models(f)
    assert report.skipped == 1 and report.used == 24
    assert report.models.source == "results.csv"
    assert ModelSet.fit(f) == report.models
    np.testing.assert_allclose(report.models.s_comb(10), Polynomial(TRUE["S_comb"])(10), rtol=1e-9)


def test_fit_given_degree_and_degree_errors():
    rows = synthetic_rows([4, 16, 32, 64])
    rep = fit_models(rows, degree=1)
    assert all(f.degree == 1 and f.loo == {} for f in rep.series.values())
    rep = fit_models(rows, degree={"S_comb": 3})
    assert rep.series["S_comb"].degree == 3 and rep.series["S_comb"].rms < 1e-9
    with pytest.raises(
        ValueError,
        match=re.escape("Degree 4 of S_hier needs at least 5 distinct N values, the data has 4"),
    ):
        fit_models(rows, degree=4)
    with pytest.raises(
        ValueError, match=re.escape("Degree of P_comb must be a non-negative integer, not -1")
    ):
        fit_models(rows, degree={"P_comb": -1})
    with pytest.raises(ValueError, match=re.escape("Degree given for unknown series 'S'")):
        fit_models(rows, degree={"S": 1})


def test_fit_needs_both_architectures():
    rows = [r for r in synthetic_rows([1, 2, 3]) if r[0] == "combinatorial"]
    with pytest.raises(ValueError, match=re.escape("No hierarchical measurements to fit")):
        fit_models(rows)
    with pytest.raises(
        ValueError,
        match=re.escape("Measurement 0 must be (arch, n, speedup, power), not ('hybrid', 1)"),
    ):
        fit_models([("hybrid", 1)])


def test_fit_few_points_rule():
    # 1 distinct N: constant; 2 distinct N: the line through them; 3: LOO among degrees 0, 1.
    one = fit_models(
        [
            ("hierarchical", 4, 2.0, 1.0),
            ("hierarchical", 4, 4.0, 3.0),
            ("combinatorial", 4, 5.0, 2.0),
        ]
    )
    assert one.series["S_hier"].degree == 0
    assert one.models.coefficients("S_hier") == (3.0,)
    two = fit_models(
        [
            ("hierarchical", 2, 2.0, 1.0),
            ("hierarchical", 4, 6.0, 3.0),
            ("combinatorial", 4, 5.0, 2.0),
        ]
    )
    assert two.series["S_hier"].degree == 1
    np.testing.assert_allclose(two.models.coefficients("S_hier"), (-2.0, 2.0), atol=1e-12)
    three = fit_models(
        [("hierarchical", n, 1 + 2 * n, 1.0 + n) for n in (1, 2, 3)]
        + [("combinatorial", 4, 5.0, 2.0)]
    )
    assert three.series["S_hier"].degree == 1
    assert set(three.series["S_hier"].loo) == {0, 1}


def test_fit_of_paper_table():
    rep = fit_models(paper_measurements(1, "differential"))
    assert rep.skipped == 4
    assert {k: f.degree for k, f in rep.series.items()} == {
        "S_hier": 1,
        "P_hier": 1,
        "S_comb": 1,
        "P_comb": 2,
    }
    np.testing.assert_allclose(rep.models.coefficients("S_comb"), (-8.021893, 6.641272), rtol=1e-6)
    np.testing.assert_allclose(rep.models.coefficients("P_hier"), (2.185404, 0.035848), rtol=1e-5)


@settings(max_examples=40, deadline=None, database=None)
@given(
    coef=st.lists(st.integers(-20, 20), min_size=1, max_size=4),
    scale=st.sampled_from([1.0, 0.1, 0.001]),
)
def test_fit_reproduces_random_polynomials(coef, scale):
    # Shifted so that every value is a positive speed-up or power.
    shift = 1.0 + Polynomial(np.abs(coef) * scale)(14.0)
    true = Polynomial(np.array(coef, dtype=float) * scale) + shift
    ns = range(1, 15)
    rows = [("hierarchical", n, true(n), true(n)) for n in ns]
    rows += [("combinatorial", n, 1.0 + n, 2.0 + n) for n in ns]
    rep = fit_models(rows)
    assert rep.series["S_hier"].degree <= len(coef) - 1
    x = np.arange(1, 15, dtype=float)
    np.testing.assert_allclose(rep.models.s_hier(x), true(x), rtol=1e-8)
    np.testing.assert_allclose(rep.models.p_hier(x), true(x), rtol=1e-8)
