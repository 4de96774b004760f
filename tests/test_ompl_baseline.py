"""OMPL baseline: the tree reaches the node count, vertices are free, edges avoid blocked cells.

Needs the optional ``ompl`` package (``pip install 'hybrid_rrt[baseline]'``); skipped without
it, except under CI (``CI=true``), where its absence fails the tests. ``compare`` needs no OMPL.
"""

import json
import math

import numpy as np
import pytest

from hybrid_rrt import sim
from hybrid_rrt.bench.ompl_baseline import compare
from hybrid_rrt.maps import builtin_map


def _require_ompl():
    """Return if OMPL imports; else skip, or fail under CI (:func:`hybrid_rrt.sim.unavailable`)."""
    try:
        import ompl  # noqa: F401
    except ImportError as exc:
        sim.unavailable("ompl", f"{exc} (pip install 'hybrid_rrt[baseline]')")


def test_compare_ratio():
    c = compare(1_000_000, 0.1, clock_hz=100e6)
    assert c["ours_seconds"] == pytest.approx(0.01)
    assert c["time_ratio"] == pytest.approx(0.1)
    assert c["speedup"] == pytest.approx(10.0)
    for args, message in [
        ((0, 0.1), "ours_cycles must be a positive finite number, not 0"),
        ((10, -1.0), "ompl_seconds must be a positive finite number, not -1.0"),
        ((10, 1.0, math.nan), "clock_hz must be a positive finite number, not nan"),
    ]:
        with pytest.raises(ValueError) as exc:
            compare(*args)
        assert str(exc.value) == message


def _cells_of_edges(grid, verts, edges, samples=201):
    """Cells (N, dims) of ``samples`` points along each edge, and whether each is inside."""
    t = np.linspace(0.0, 1.0, samples)[:, None, None]
    pts = verts[edges[:, 0]][None] * (1 - t) + verts[edges[:, 1]][None] * t
    cells = np.floor(pts).astype(np.int64)
    shape = np.asarray(grid.shape)
    inside = np.all((cells >= 0) & (cells < shape), axis=-1)
    return np.clip(cells, 0, shape - 1), inside


def _blocked(grid, cells):
    b = grid.blocked
    if grid.ndim == 2:
        return b[cells[..., 1], cells[..., 0]]
    return b[cells[..., 2], cells[..., 1], cells[..., 0]]


@pytest.mark.parametrize(
    "mapname, kin, dims", [("map1", "differential", 2), ("map2", "quadcopter", 3)]
)
def test_tree_reaches_count_in_free_space(mapname, kin, dims):
    _require_ompl()
    from hybrid_rrt.bench.ompl_baseline import ompl_tree

    grid = builtin_map(mapname, dims=dims)
    tree = ompl_tree(grid, kin, nodes=500, seed=3)
    verts, edges = tree["vertices"], tree["edges"]
    assert verts.shape == (500, dims)
    assert edges.shape == (499, 2)  # a tree: one parent edge per non-root vertex
    assert sorted(set(edges[:, 1].tolist()) | {tree["start_index"]}) == list(range(500))
    # every vertex in a free cell inside the map
    cells = np.floor(verts).astype(np.int64)
    assert np.all((cells >= 0) & (cells < np.asarray(grid.shape)))
    assert not _blocked(grid, cells).any()
    # every edge is one step (range 1 cell) and, supersampled, never enters a blocked cell
    lengths = np.linalg.norm(verts[edges[:, 1]] - verts[edges[:, 0]], axis=1)
    assert lengths.max() <= 1.0 + 1e-9
    rng = np.random.default_rng(0)
    sample = edges[rng.choice(len(edges), size=200, replace=False)]
    ecells, inside = _cells_of_edges(grid, verts, sample)
    assert inside.all()
    assert not _blocked(grid, ecells).any()


def test_time_to_nodes_result():
    _require_ompl()
    from hybrid_rrt.bench.ompl_baseline import ompl_time_to_nodes

    grid = builtin_map("map1", dims=2)
    r = ompl_time_to_nodes(grid, "differential", nodes=300, reps=2, seed=5)
    assert r["vertices"] == [300, 300] and r["reached"]
    assert len(r["seconds"]) == 2 and r["min_seconds"] <= r["mean_seconds"]
    assert r["ompl_version"] == "2.0.1"
    assert r["planner"] == "ompl.geometric.RRT"
    s = r["settings"]
    assert s["range"] == 1.0 and s["goal_bias"] == 0.0
    assert s["state_space"] == "RealVectorStateSpace" and s["motion"] == "exact"
    assert [run["seed"] for run in r["runs"]] == [5, 6]
    json.dumps(r)  # serialisable
    # the same seed gives the same tree
    again = ompl_time_to_nodes(grid, "differential", nodes=300, reps=1, seed=5)
    assert again["runs"][0]["iterations"] == r["runs"][0]["iterations"]
    # OMPL's discrete validator and the SE2 space reach the count too
    d = ompl_time_to_nodes(grid, "differential", nodes=300, reps=1, motion="discrete")
    assert d["vertices"] == [300]
    assert d["settings"]["check_spacing_cells"] == 0.5
    se2 = ompl_time_to_nodes(grid, "differential", nodes=300, reps=1, space="se2")
    assert se2["vertices"] == [300] and se2["settings"]["state_space"] == "SE2StateSpace"


def test_bad_arguments():
    _require_ompl()
    from hybrid_rrt.bench.ompl_baseline import ompl_time_to_nodes

    grid = builtin_map("map1", dims=2)
    with pytest.raises(ValueError) as exc:
        ompl_time_to_nodes(grid, "differential", space="vanaowen")
    assert str(exc.value) == (
        "space 'vanaowen' does not fit differential kinematics; choose from realvector, se2, dubins"
    )
    with pytest.raises(ValueError) as exc:
        ompl_time_to_nodes(grid, "differential", nodes=1)
    assert str(exc.value) == "nodes must be an integer of at least 2, not 1"
    with pytest.raises(ValueError) as exc:
        ompl_time_to_nodes(grid, "quadcopter", nodes=10)
    assert str(exc.value) == "quadcopter kinematics needs a 3-D map; 'map1' is 2-D"


def test_main_prints_json(capsys):
    _require_ompl()
    from hybrid_rrt.bench.ompl_cli import main

    assert (
        main(
            [
                "--map",
                "map1",
                "--kinematics",
                "quadcopter",
                "--nodes",
                "200",
                "--reps",
                "1",
                "--cycles",
                "20000",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["vertices"] == [200] and out["kinematics"] == "quadcopter"
    assert out["map"] == "map1-3d"
    assert out["compare"]["ours_seconds"] == pytest.approx(2e-4)


def test_cli_bench_ompl(capsys):
    _require_ompl()
    import json
    from hybrid_rrt.cli import main

    assert (
        main(["bench", "ompl", "--nodes", "300", "--reps", "1", "--cycles", "30000", "--json"]) == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["vertices"] == [300] and out["kinematics"] == "differential"
    c = out["compare"]
    assert c["ours_seconds"] == pytest.approx(3e-4)
    assert c["speedup"] == pytest.approx(out["mean_seconds"] / 3e-4)


def test_cli_bench_ompl_bad_input(capsys):
    from hybrid_rrt.cli import main

    assert main(["bench", "ompl", "--nodes", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hybrid-rrt: error: ") and err.count("\n") == 1
