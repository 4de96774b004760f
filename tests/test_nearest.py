"""The box method returns exactly the brute-force nearest node (ties to the lowest index)."""

import numpy as np
import pytest

from hybrid_rrt.model.nearest import BoxGrid, BoxTree


def brute(points, s):
    best = None
    for i, p in enumerate(points):
        d2 = sum((a - b) ** 2 for a, b in zip(s, p))
        if best is None or d2 < best[1]:
            best = (i, d2)
    return best


def _tree(grid, points, capacity=None):
    t = BoxTree(grid, capacity or max(1, len(points)))
    for p in points:
        t.insert(p)
    return t


@pytest.mark.parametrize("n", [1, 2, 3, 10, 100, 1000, 10000])
def test_random_trees_2d(n):
    rng = np.random.default_rng(n)
    grid = BoxGrid((0, 0), 9, (64, 64))  # 64 x 64 boxes of 2 cells
    pts = [tuple(int(v) for v in p) for p in rng.integers(0, 128 * 256, size=(n, 2))]
    t = _tree(grid, pts, capacity=16384)
    for _ in range(200 if n < 10000 else 60):
        s = tuple(int(v) for v in rng.integers(-2000, 128 * 256 + 2000, size=2))
        i, d2, cost = t.nearest(s)
        assert (i, d2) == brute(pts, s)
        assert cost.box_reads <= cost.considered and cost.rings >= 1


def test_sparse_clustered_tree_and_empty_boxes():
    """All nodes in one corner, samples everywhere: most boxes are empty."""
    rng = np.random.default_rng(5)
    grid = BoxGrid((0, 0), 8, (128, 128))
    pts = [tuple(int(v) for v in p) for p in rng.integers(0, 3 * 256, size=(40, 2))]
    t = _tree(grid, pts, capacity=16384)
    assert t.grid.count <= 40  # the tree uses a coarse level
    for _ in range(300):
        s = tuple(int(v) for v in rng.integers(0, 128 * 256, size=2))
        i, d2, _ = t.nearest(s)
        assert (i, d2) == brute(pts, s)


def test_ties_go_to_the_lowest_index():
    grid = BoxGrid((0, 0), 8, (16, 16))
    pts = [(1000, 1000), (1200, 1000), (1000, 1000), (800, 1000), (1000, 800)]
    t = _tree(grid, pts)
    assert t.nearest((1000, 1000))[:2] == (0, 0)  # nodes 0 and 2 coincide
    assert t.nearest((1100, 1000))[:2] == (0, 10000)  # nodes 0, 1 and 2 at 100
    assert t.nearest((1100, 1000))[:2] == brute(pts, (1100, 1000))


def test_ties_across_boxes():
    """Equidistant nodes in different boxes: the box visited later must not win."""
    grid = BoxGrid((0, 0), 8, (8, 8))
    pts = [(3 * 256 + 10, 256), (256 + 10, 256), (2 * 256 + 10, 5 * 256)]
    t = _tree(grid, pts, capacity=64)
    for s in [(2 * 256 + 10, 256), (2 * 256 + 10, 3 * 256 + 128)]:
        assert t.nearest(s)[:2] == brute(pts, s)


@pytest.mark.parametrize("n", [1, 5, 50, 500, 5000])
def test_random_trees_3d_with_offset_origin(n):
    rng = np.random.default_rng(100 + n)
    grid = BoxGrid((4096, 2048, 0), 8, (16, 16, 4))
    pts = [tuple(int(v) for v in p) for p in rng.integers(0, 40 * 256, size=(n, 3))]
    t = _tree(grid, pts, capacity=8192)
    for _ in range(150):
        s = tuple(int(v) for v in rng.integers(0, 40 * 256, size=3))
        assert t.nearest(s)[:2] == brute(pts, s)


def test_duplicate_positions_and_nodes_outside_the_grid():
    rng = np.random.default_rng(9)
    grid = BoxGrid((8192, 8192), 8, (8, 8))  # covers cells 32..40 only
    pts = [tuple(int(v) for v in rng.integers(0, 80 * 256, size=2)) for _ in range(300)]
    pts += pts[:50]  # duplicates with higher indices
    t = _tree(grid, pts)
    for _ in range(300):
        s = tuple(int(v) for v in rng.integers(0, 80 * 256, size=2))
        assert t.nearest(s)[:2] == brute(pts, s)


def test_levels_refine_with_tree_size_and_rebuild():
    grid = BoxGrid((0, 0), 8, (64, 64))
    t = BoxTree(grid, 10000)
    levels = []
    rng = np.random.default_rng(1)
    for _ in range(5000):
        t.insert(tuple(int(v) for v in rng.integers(0, 64 * 256, size=2)))
        levels.append(t.grid.count)
    assert levels[0] == 1 and levels[-1] == 4096
    assert all(c <= n + 1 for n, c in enumerate(levels))  # at most one box per node
    assert t.rebuilds == 6  # 4, 16, ..., 4096 boxes
    assert t.rebuild_reads == 4 + 16 + 64 + 256 + 1024 + 4096
    for a in range(0, t.grid.count, 97):  # lists are by current box
        for i in t.box_list(a):
            assert t.grid.address(t.grid.box_of(t.position(i))) == a


def test_read_counts_of_a_small_case():
    """16 nodes, one at the centre of each box of a 4 x 4 grid; sample (300, 130) in box (1, 0).

    Ring 0 reads box (1, 0): node 1 at (384, 128), d2 = 84**2 + 2**2 = 7060. The bound is 44
    (to x = 256), 44**2 < 7060, so ring 1 runs: boxes (0,0), (2,0), (0,1), (1,1), (2,1). Only
    (0, 0) has a lower bound (max gap 45, 45**2 = 2025) not above 7060; it is read (node 0, no
    better); the others have max gaps 212, 126, 126 and 212, squares above 7060: skipped. The
    bound after ring 1 is 382 (to y = 512): 382**2 > 7060, stop.
    """
    grid = BoxGrid((0, 0), 8, (4, 4))
    t = BoxTree(grid, 16)
    for j in range(4):
        for i in range(4):
            t.insert((128 + 256 * i, 128 + 256 * j))
    assert t.grid.count == 16
    i, d2, cost = t.nearest((300, 130))
    assert (i, d2) == (1, 7060)
    assert (cost.considered, cost.box_reads, cost.node_reads, cost.rings) == (6, 2, 2, 2)


def test_validation():
    with pytest.raises(ValueError, match="Boxes per axis must be a power of two up to 1024, not 3"):
        BoxGrid((0, 0), 8, (3, 4))
    with pytest.raises(ValueError, match="Capacity must be a positive integer, not 0"):
        BoxTree(BoxGrid((0, 0), 8, (4, 4)), 0)
    t = BoxTree(BoxGrid((0, 0), 8, (4, 4)), 1)
    t.insert((0, 0))
    with pytest.raises(OverflowError, match=r"Tree is full \(1 nodes\)"):
        t.insert((1, 1))
