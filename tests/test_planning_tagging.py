"""BFS area estimate A_comb and the tagging of the M combinatorial cores."""

import re
from collections import deque

import numpy as np
import pytest

from hybrid_rrt.maps import MapError, OccupancyGrid, builtin_map
from hybrid_rrt.maps.starts import decompose, reachable_free
from hybrid_rrt.planning import bfs_distances, plan, solve_m, tag_cores


def grid(rows, name="m"):
    """A 2-D map from text rows, row y = 0 first; '#' is blocked."""
    return OccupancyGrid(np.array([[c == "#" for c in r] for r in rows]), name=name)


# 5 x 3 cells: a ring of 10 free cells around two blocked ones, and a spur (4, 0).
SPUR = grid([".....", ".##.#", "....#"])


def brute_bfs(blocked, start_xyz):
    """Reference BFS with face neighbours over a [z,] y, x bool array; -1 = not reached."""
    shape = blocked.shape
    dist = np.full(shape, -1, dtype=np.int64)
    s = tuple(start_xyz[::-1])
    dist[s] = 0
    queue = deque([s])
    steps = []
    for ax in range(len(shape)):
        for d in (-1, 1):
            v = [0] * len(shape)
            v[ax] = d
            steps.append(tuple(v))
    while queue:
        c = queue.popleft()
        for v in steps:
            nb = tuple(a + b for a, b in zip(c, v))
            if all(0 <= q < n for q, n in zip(nb, shape)) and not blocked[nb] and dist[nb] < 0:
                dist[nb] = dist[c] + 1
                queue.append(nb)
    return dist


# -- distances --------------------------------------------------------------------------------
def test_hand_checked_distances():
    d = bfs_distances(SPUR, [(4, 0), (0, 0)])
    assert d.shape == (2, 3, 5)
    assert d[0].tolist() == [[4, 3, 2, 1, 0], [5, -1, -1, 2, -1], [6, 5, 4, 3, -1]]
    assert d[1].tolist() == [[0, 1, 2, 3, 4], [1, -1, -1, 4, -1], [2, 3, 4, 5, -1]]


def test_hand_checked_a_comb():
    t = tag_cores(SPUR, [(4, 0), (0, 0), (3, 1)], 2)
    assert t.a_map == 11 and t.connectivity == 4
    assert t.distance_sums == (35, 29, 27)
    assert t.a_comb == (11 / 35, 11 / 29, 11 / 27)
    assert t.reachable == (11, 11, 11) and t.unreachable == (0, 0, 0)
    assert t.ranking == (2, 1, 0)
    assert t.combinatorial == (1, 2) and t.hierarchical == (0,)
    assert t.mean_area == pytest.approx((11 / 29 + 11 / 27) / 2)


def random_map(rng, shape, density):
    blocked = rng.random(shape) < density
    g = OccupancyGrid(blocked, name="r")
    return g


@pytest.mark.parametrize(
    "shape, density", [((7, 9), 0.3), ((6, 6), 0.45), ((3, 4, 5), 0.3), ((4, 4, 4), 0.4)]
)
def test_against_brute_force_on_random_maps(shape, density):
    rng = np.random.default_rng(sum(shape))
    checked = 0
    for _ in range(12):
        g = random_map(rng, shape, density)
        try:
            reach = reachable_free(g)
        except MapError:
            continue
        cells = np.argwhere(reach)[:, ::-1]
        if len(cells) < 2:
            continue
        k = min(3, len(cells))
        starts = [tuple(int(v) for v in cells[i]) for i in rng.choice(len(cells), k, False)]
        d = bfs_distances(g, starts)
        t = tag_cores(g, starts, 1)
        free = int((~g.blocked).sum())
        for i, s in enumerate(starts):
            ref = brute_bfs(g.blocked, s)
            assert np.array_equal(d[i], ref)
            assert t.distance_sums[i] == int(ref[ref > 0].sum())
            assert t.reachable[i] == int((ref >= 0).sum())
            assert t.unreachable[i] == free - int((ref >= 0).sum())
            assert t.a_comb[i] == free / int(ref[ref > 0].sum())
        assert t.connectivity == (4 if g.ndim == 2 else 6)
        checked += 1
    assert checked >= 6


def test_3d_face_connectivity_on_extruded_map():
    # In a map extruded from 2-D, a 6-connected BFS distance is the 2-D distance plus the
    # height difference (diagonal steps would make it smaller).
    vol = SPUR.extrude(3)
    d3 = bfs_distances(vol, [(4, 0, 1)])[0]
    d2 = bfs_distances(SPUR, [(4, 0)])[0]
    for z in range(3):
        want = np.where(d2 >= 0, d2 + abs(z - 1), -1)
        assert np.array_equal(d3[z], want)


def test_unreachable_cells_excluded_and_counted():
    g = grid(["..#.", "..##", "..#."])
    t = tag_cores(g, [(0, 0), (1, 2)], 1)
    assert t.a_map == 8
    assert t.reachable == (6, 6) and t.unreachable == (2, 2)
    assert t.distance_sums == (9, 9)
    assert t.a_comb == (8 / 9, 8 / 9)
    assert t.combinatorial == (0,)  # tie: the lower index
    with pytest.raises(
        MapError,
        match=re.escape("Start 1 (3, 0) is free but cut off from the map's main free area"),
    ):
        tag_cores(g, [(0, 0), (3, 0)], 1)


def test_isolated_start_refused():
    g = grid(["#.#", "###"])
    with pytest.raises(
        MapError,
        match=re.escape(
            "Start 0 (1, 0) reaches no other free cell of map 'm', so its A_comb is undefined"
        ),
    ):
        tag_cores(g, [(1, 0)], 1)


# -- selection and alpha ----------------------------------------------------------------------
def test_ties_go_to_lower_index():
    ring = grid(["....", ".##.", "...."])
    t = tag_cores(ring, [(3, 2), (0, 0), (1, 0), (2, 2)], 2)
    assert len(set(t.a_comb)) == 1 and t.distance_sums == (25,) * 4
    assert t.ranking == (0, 1, 2, 3)
    assert t.combinatorial == (0, 1) and t.hierarchical == (2, 3)


@pytest.mark.parametrize(
    "alpha, met, max_m",
    [(None, None, None), (0.39, True, 2), (0.40, False, 1), (0.5, False, 0), (0.0, True, 3)],
)
def test_alpha_reporting(alpha, met, max_m):
    t = tag_cores(SPUR, [(4, 0), (0, 0), (3, 1)], 2, alpha=alpha)
    assert t.mean_area == pytest.approx(0.39336, abs=1e-5)
    assert (t.alpha_met, t.alpha_max_m) == (met, max_m)
    assert t.combinatorial == (1, 2)
    d = t.as_dict()
    assert (d["alpha_met"], d["alpha_max_m"], d["combinatorial_cores"]) == (met, max_m, [1, 2])


@pytest.mark.parametrize(
    "m, alpha, message",
    [
        (0, None, "Number of combinatorial cores must be an integer from 1 to 3, not 0"),
        (4, None, "Number of combinatorial cores must be an integer from 1 to 3, not 4"),
        (1, -0.1, "Alpha must be a non-negative finite number, not -0.1"),
        (1, float("nan"), "Alpha must be a non-negative finite number, not nan"),
        (1, "0.3", "Alpha must be a non-negative finite number, not '0.3'"),
    ],
)
def test_argument_errors(m, alpha, message):
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        tag_cores(SPUR, [(4, 0), (0, 0), (3, 1)], m, alpha=alpha)


def test_start_errors():
    with pytest.raises(
        MapError, match=re.escape("Start 1 (1, 1) lies inside an obstacle of map 'm'")
    ):
        tag_cores(SPUR, [(0, 0), (1, 1)], 1)
    with pytest.raises(MapError, match=re.escape("Two starts share a cell")):
        tag_cores(SPUR, [(0, 0), (0, 0)], 1)
    with pytest.raises(
        ValueError, match=re.escape("Starts must be a sequence of cells, not 'kmeans'")
    ):
        tag_cores(SPUR, "kmeans", 1)
    with pytest.raises(ValueError, match=re.escape("Map must be an OccupancyGrid, not None")):
        tag_cores(None, [(0, 0)], 1)


# -- built-in maps and plan() -------------------------------------------------------------------
@pytest.mark.parametrize("dims", [2, 3])
def test_builtin_maps_with_kmeans_starts(dims):
    g = builtin_map("map2", dims=dims)
    dec = decompose(g, 12, seed=3)
    t = tag_cores(g, dec, 5, alpha=0.0)
    assert t.starts == dec.starts and t.n == 12
    assert t.connectivity == (4 if dims == 2 else 6)
    assert t.a_map == int((~g.blocked).sum())
    assert np.allclose(t.a_comb, t.a_map / np.array(t.distance_sums))
    order = np.argsort(-np.array(t.a_comb), kind="stable")
    assert t.combinatorial == tuple(sorted(int(i) for i in order[:5]))
    assert min(t.a_comb[i] for i in t.combinatorial) >= max(t.a_comb[i] for i in t.hierarchical)
    d = bfs_distances(g, dec.starts[:2])
    assert d.shape == (2,) + g.blocked.shape
    assert t.distance_sums[:2] == tuple(int(x[x > 0].sum()) for x in d)


def test_plan_with_and_without_map():
    g = builtin_map("map1")
    p = plan(16, 12, grid=g, starts="random", seed=5, alpha=0.01)
    assert p.solution.m == solve_m(16, 12).m == p.m == 10
    assert p.tagging.m == 10 and len(p.tagging.combinatorial) == 10
    assert p.tagging.starts == decompose(g, 16, seed=5, starts="random").starts
    d = p.as_dict()
    assert d["m"] == 10 and len(d["combinatorial_cores"]) == 10 and d["n"] == 16
    bare = plan(16, 12)
    assert bare.tagging is None and bare.m == 10
    with pytest.raises(ValueError, match=re.escape("Alpha needs a map (grid) to tag cores on")):
        plan(16, 12, alpha=0.1)
    with pytest.raises(ValueError, match=re.escape("Starts need a map (grid) to be placed on")):
        plan(16, 12, starts="random")
    with pytest.raises(ValueError, match=re.escape("3 starts given for 16 cores")):
        plan(16, 12, grid=SPUR, starts=decompose(SPUR, 3))


def test_a_comb_scale_on_builtin_maps():
    # The scale tagging.py's docstring (and docs/planning.md) gives for alpha: 16 K-means starts.
    for name in ("map1", "map2", "map3"):
        for dims, (lo, hi) in ((2, (0.005, 0.016)), (3, (0.013, 0.029))):
            g = builtin_map(name, dims=dims)
            a = tag_cores(g, decompose(g, 16, seed=1), 1).a_comb
            assert lo <= min(a) and max(a) <= hi, (name, dims, min(a), max(a))
