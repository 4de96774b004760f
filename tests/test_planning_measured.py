"""Measured designs of one N beside the planner: ``read_design_points`` and ``best_measured``."""

import re

import pytest

from hybrid_rrt.planning import best_measured, cost, read_design_points

CSV = """arch,n,m,map,kinematics,speedup,power
hybrid,64,16,map1,differential,68.0,2.5
hierarchical,64,,map1,differential,51.0,2.0
combinatorial,64,,map1,differential,74.0,3.0
hybrid,64,32,map1,differential,70.0,2.5
combinatorial,16,,map1,differential,17.0,0.6
"""


def test_points_sorted_by_m_with_the_two_ends(tmp_path):
    f = tmp_path / "measurements.csv"
    f.write_text(CSV)
    assert read_design_points(f, 64) == [
        (0, 51.0, 2.0),
        (16, 68.0, 2.5),
        (32, 70.0, 2.5),
        (64, 74.0, 3.0),
    ]
    assert read_design_points(f, 16) == [(16, 17.0, 0.6)]


@pytest.mark.parametrize(
    "rows, message",
    [
        (
            "hybrid,64,,map1,differential,68.0,2.5\n",
            "{f} line 2: a hybrid row needs m, an integer from 0 to 64, not ''",
        ),
        (
            "hybrid,64,65,map1,differential,68.0,2.5\n",
            "{f} line 2: a hybrid row needs m, an integer from 0 to 64, not '65'",
        ),
        (
            "hybrid,64,0,map1,differential,68.0,2.5\nhierarchical,64,,map2,differential,9,2\n",
            "{f} line 3: a second design of N = 64 at M = 0 (filter the file to one map and robot)",
        ),
        (
            "combinatorial,16,,map1,differential,17.0,0.6\n",
            "{f}: no measured design of N = 64 modules",
        ),
        (
            "hybrid,64,1,map1,differential,68.0,-2\n",
            "{f} line 2: power must be a positive number, not '-2'",
        ),
    ],
)
def test_errors(tmp_path, rows, message):
    f = tmp_path / "m.csv"
    f.write_text("arch,n,m,map,kinematics,speedup,power\n" + rows)
    with pytest.raises(ValueError, match="^" + re.escape(message.format(f=f)) + "$"):
        read_design_points(f, 64)


def test_json_lines_points(tmp_path):
    f = tmp_path / "m.jsonl"
    f.write_text(
        '{"arch": "hybrid", "n": 8, "m": 3, "speedup": 7.5, "power": 1.25}\n'
        '{"arch": "hierarchical", "n": 8, "speedup": 6, "power": 1}\n'
    )
    assert read_design_points(f, 8) == [(0, 6.0, 1.0), (3, 7.5, 1.25)]


def test_best_is_the_largest_j_within_the_budget():
    points = [(0, 51.0, 2.0), (16, 68.0, 2.5), (32, 70.0, 2.5), (64, 74.0, 3.0)]
    assert best_measured(points, 3.0) == (64, 74.0, 3.0, 74.0 + 1 / 3.0)
    # M = 64 is over 2.9 W: the best of the others
    assert best_measured(points, 2.9) == (32, 70.0, 2.5, 70.4)
    assert best_measured(points, 2.0) == (0, 51.0, 2.0, 51.5)  # the budget is inclusive
    assert best_measured(points, 1.9) is None


def test_j_counts_power_and_ties_go_to_the_smallest_m():
    # equal speed-up: the lower power has the larger J
    assert best_measured([(4, 10.0, 2.0), (8, 10.0, 1.0)], 5)[0] == 8
    # equal J: the smaller M
    assert best_measured([(8, 10.0, 1.0), (4, 10.0, 1.0)], 5)[0] == 4
    assert cost(10.0, 4.0) == 10.25


def test_budget_validated():
    with pytest.raises(
        ValueError, match="^Power budget must be a positive finite number of watts, not 0$"
    ):
        best_measured([(0, 1.0, 1.0)], 0)
