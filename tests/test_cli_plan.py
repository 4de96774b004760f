"""``hybrid-rrt plan``: exit codes, text and JSON output, fitting."""

import json

import pytest

from hybrid_rrt.cli import main
from hybrid_rrt.planning import ModelSet, fit_models, paper_measurements, solve_m, tag_cores
from hybrid_rrt.maps import builtin_map
from hybrid_rrt.maps.starts import decompose


def run(capsys, *argv):
    try:
        code = main(list(argv))
    except SystemExit as exc:  # argparse usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    assert out.count("\n") == 1  # exactly one JSON object
    return json.loads(out)


def test_text_output(capsys):
    code, out, err = run(capsys, "plan", "--n", "64", "--power-budget", "25")
    assert code == 0 and err == ""
    assert "M=20 combinatorial, 44 hierarchical" in out
    assert "13 nodes explored, 5 pruned" in out


def test_json_keys_without_map(capsys):
    d = run_json(capsys, "plan", "--n", "64", "--power-budget", "25")
    assert {"n", "m", "objective", "speedup", "power", "explored", "pruned"} <= set(d)
    assert (d["n"], d["m"], d["explored"], d["pruned"]) == (64, 20, 13, 5)
    assert d["power"] <= 25 and d["models"] == "paper"
    assert "combinatorial_cores" not in d


def test_json_with_map_matches_library(capsys):
    d = run_json(
        capsys,
        "plan",
        "--n",
        "16",
        "--power-budget",
        "12",
        "--map",
        "map1",
        "--starts",
        "random",
        "--seed",
        "4",
        "--alpha",
        "0.011",
    )
    g = builtin_map("map1")
    starts = decompose(g, 16, seed=4, starts="random").starts
    t = tag_cores(g, starts, solve_m(16, 12).m, alpha=0.011)
    assert d["m"] == 10
    assert d["combinatorial_cores"] == list(t.combinatorial)
    assert d["a_comb"] == list(t.a_comb)
    assert d["starts"] == [list(s) for s in starts]
    assert (d["alpha_met"], d["alpha_max_m"]) == (t.alpha_met, t.alpha_max_m)
    assert d["connectivity"] == 4 and d["map"] == "map1"


def test_3d_map_by_name(capsys):
    d = run_json(capsys, "plan", "--n", "8", "--power-budget", "25", "--map", "map3-3d")
    assert d["connectivity"] == 6 and d["map"] == "map3-3d"
    assert len(d["starts"][0]) == 3 and len(d["combinatorial_cores"]) == d["m"] == 8


def test_text_with_map_and_unmet_alpha(capsys):
    code, out, _ = run(
        capsys, "plan", "--n", "8", "--power-budget", "25", "--map", "map2", "--alpha", "0.5"
    )
    assert code == 0
    assert "4-connected BFS" in out and "combinatorial cores: 0 1 2 3 4 5 6 7" in out
    assert "alpha 0.5: NOT met; at most 0 cores reach a mean A_comb of 0.5" in out


def test_infeasible_budget_exit_2(capsys):
    code, out, err = run(capsys, "plan", "--n", "64", "--power-budget", "10")
    assert code == 2 and out == ""
    assert err == (
        "hybrid-rrt: error: No M from 1 to 64 meets the power budget of 10 W: the "
        "smallest achievable P_total is 15.0709 W, at M=1\n"
    )


@pytest.mark.parametrize(
    "argv, message",
    [
        (["plan", "--n", "8"], "plan needs --n and --power-budget (or --fit DATA)"),
        (["plan", "--n", "8", "--power-budget", "9", "--alpha", "0.1"], "--alpha needs --map"),
        (["plan", "--n", "8", "--power-budget", "9", "--starts", "random"], "--starts needs --map"),
        (
            ["plan", "--n", "8", "--power-budget", "9", "--out", "x.json"],
            "--out applies to --fit only",
        ),
        (
            ["plan", "--fit", "r.csv", "--n", "8"],
            "--fit does not take --n; fit first, then plan with --models FILE.json",
        ),
    ],
)
def test_bad_input_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err == f"hybrid-rrt: error: {message}\n"


def test_unknown_map_exit_2(capsys):
    # The message itself belongs to hybrid_rrt.maps; here: one line naming the map.
    code, out, err = run(capsys, "plan", "--n", "8", "--power-budget", "9", "--map", "nowhere")
    assert code == 2 and out == ""
    assert err.startswith("hybrid-rrt: error: ") and "nowhere" in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--n", "0", "--power-budget", "5"], "argument --n: expected a positive integer, not '0'"),
        (
            ["--n", "4", "--power-budget", "-5"],
            "argument --power-budget: expected a positive number of watts, not '-5'",
        ),
        (
            ["--n", "4", "--power-budget", "nan"],
            "argument --power-budget: expected a positive number of watts, not 'nan'",
        ),
        (
            ["--n", "4", "--power-budget", "many"],
            "argument --power-budget: expected a number of watts, not 'many'",
        ),
        (
            ["--fit", "x", "--degree", "two"],
            "argument --degree: expected auto or a non-negative integer, not 'two'",
        ),
    ],
)
def test_argparse_errors_exit_2(capsys, argv, message):
    code, out, err = run(capsys, "plan", *argv)
    assert code == 2 and out == ""
    assert err == f"hybrid-rrt: error: {message}\n"


def test_fit_then_plan_with_models(capsys, tmp_path):
    data = tmp_path / "results.csv"
    data.write_text(
        "arch,n,speedup,power,map\n"
        + "".join(f"{r.arch},{r.n},{r.speedup},{r.power},map1\n" for r in paper_measurements())
    )
    out_file = tmp_path / "models.json"
    code, out, err = run(capsys, "plan", "--fit", str(data), "--out", str(out_file))
    assert code == 0, err
    assert "fitted 8 rows" in out and "4 hybrid rows skipped" in out
    assert f"written: {out_file}" in out
    saved = ModelSet.load(out_file)
    assert saved == fit_models(paper_measurements()).models
    d = run_json(capsys, "plan", "--n", "64", "--power-budget", "25", "--models", str(out_file))
    assert d["m"] == 29 and d["models"] == "results.csv"


def test_fit_json_and_degree(capsys, tmp_path):
    data = tmp_path / "r.json"
    data.write_text(
        json.dumps(
            [
                {"arch": r.arch, "n": r.n, "speedup": r.speedup, "power": r.power}
                for r in paper_measurements()
            ]
        )
    )
    d = run_json(capsys, "plan", "--fit", str(data), "--degree", "2")
    assert [len(d[k]) for k in ("S_hier", "P_hier", "S_comb", "P_comb")] == [3, 3, 3, 3]
    assert all(d["fit"][k]["degree"] == 2 for k in ("S_hier", "P_hier", "S_comb", "P_comb"))
    assert d["out"] is None and d["rows_used"] == 8


def test_fit_bad_file_exit_2(capsys, tmp_path):
    data = tmp_path / "bad.csv"
    data.write_text("arch,n,speed\nhybrid,1,2\n")
    code, out, err = run(capsys, "plan", "--fit", str(data))
    assert code == 2
    assert err == (
        f"hybrid-rrt: error: {data}: CSV header has no 'speedup' column "
        f"(needs arch, n, speedup, power)\n"
    )


def test_bad_models_file_exit_2(capsys, tmp_path):
    f = tmp_path / "m.json"
    f.write_text('{"S_hier": [1]}')
    code, _, err = run(capsys, "plan", "--n", "4", "--power-budget", "9", "--models", str(f))
    assert code == 2
    assert err == f"hybrid-rrt: error: Model file {str(f)!r} has no P_hier coefficients\n"


MEASURED = """arch,n,m,map,kinematics,speedup,power
hierarchical,64,,map1,differential,51.0,2.0
hybrid,64,16,map1,differential,68.0,2.5
combinatorial,64,,map1,differential,74.0,30.0
"""


def test_measured_designs_beside_the_plan(capsys, tmp_path):
    f = tmp_path / "measurements.csv"
    f.write_text(MEASURED)
    # the paper's models at 25 W pick M = 20 (not measured); measured best is M = 16
    code, out, err = run(capsys, "plan", "--n", "64", "--power-budget", "25", "--measured", str(f))
    assert code == 0, err
    assert out.splitlines()[4:] == [
        f"measured designs ({f}) at M = 0, 16, 64:",
        "  M=0    S=51  P=2.0000 W  J=51.5",
        "  M=16   S=68  P=2.5000 W  J=68.4",
        "  M=64   S=74  P=30.0000 W  J=74.0333  (over the budget)",
        "best measured within the budget: M=16 (J=68.4)",
        "the planner's M=20 was not measured",
    ]
    # at 40 W the paper's models pick M = 64: measured and the best
    d = run_json(capsys, "plan", "--n", "64", "--power-budget", "40", "--measured", str(f))
    meas = d["measured"]
    assert d["m"] == 64 and meas["planner_m"] == 64 and meas["planner_is_best"] is True
    assert meas["best"] == {
        "m": 64,
        "speedup": 74.0,
        "power": 30.0,
        "objective": 74.0 + 1 / 30.0,
        "within_budget": True,
    }
    assert [p["within_budget"] for p in meas["points"]] == [True, True, True]


def test_measured_planner_choice_over_budget_or_not_best(capsys, tmp_path):
    f = tmp_path / "measurements.csv"
    f.write_text(MEASURED.replace("74.0,30.0", "74.0,39.0").replace("68.0,2.5", "75.0,2.5"))
    code, out, err = run(capsys, "plan", "--n", "64", "--power-budget", "40", "--measured", str(f))
    assert code == 0, err
    assert out.splitlines()[-2:] == [
        "best measured within the budget: M=16 (J=75.4)",
        "the planner's M=64 is not the best measured design (measured J=74.0256)",
    ]
    f.write_text(MEASURED.replace("74.0,30.0", "74.0,41.0"))
    code, out, err = run(capsys, "plan", "--n", "64", "--power-budget", "40", "--measured", str(f))
    assert out.splitlines()[-1] == "the planner's M=64 measures over the budget (P=41.0000 W)"


def test_measured_errors_exit_2_before_planning(capsys, tmp_path):
    f = tmp_path / "measurements.csv"
    f.write_text(MEASURED)
    code, out, err = run(capsys, "plan", "--n", "32", "--power-budget", "25", "--measured", str(f))
    assert (code, out) == (2, "")
    assert err == f"hybrid-rrt: error: {f}: no measured design of N = 32 modules\n"
    code, out, err = run(capsys, "plan", "--fit", str(f), "--measured", str(f))
    assert (code, out) == (2, "")
    assert err == (
        "hybrid-rrt: error: --fit does not take --measured; fit first, then plan with "
        "--models FILE.json\n"
    )
    missing = tmp_path / "none.csv"
    code, out, err = run(
        capsys, "plan", "--n", "64", "--power-budget", "25", "--measured", str(missing)
    )
    assert (code, out) == (2, "")
    assert err == f"hybrid-rrt: error: No such file or directory: {missing}\n"
