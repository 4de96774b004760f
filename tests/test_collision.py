"""Cell traversal of edges against a dense float supersampling reference."""

import numpy as np
import pytest

from hybrid_rrt.model.collision import check_edge, edge_cells


def supersampled_cells(p0, p1, samples=20001):
    """Cells whose interior the segment meets, from dense float sampling (boundaries skipped)."""
    a = np.asarray(p0, dtype=np.float64) / 256.0
    b = np.asarray(p1, dtype=np.float64) / 256.0
    t = np.linspace(0.0, 1.0, samples)[:, None]
    pts = a + t * (b - a)
    on_boundary = np.any(np.abs(pts - np.round(pts)) < 1e-7, axis=1)
    cells = np.floor(pts[~on_boundary]).astype(np.int64)
    return {tuple(c) for c in cells}


def touches(p0, p1, cell):
    """Whether the closed segment meets the closed unit cell (distance <= 1e-9), by sampling the
    parameter interval where the segment is inside the cell's slab on every axis."""
    a = np.asarray(p0, dtype=np.float64) / 256.0
    b = np.asarray(p1, dtype=np.float64) / 256.0
    lo, hi = 0.0, 1.0
    for ax in range(len(cell)):
        d = b[ax] - a[ax]
        c0, c1 = cell[ax], cell[ax] + 1
        if abs(d) < 1e-15:
            if not c0 - 1e-9 <= a[ax] <= c1 + 1e-9:
                return False
            continue
        t0, t1 = (c0 - a[ax]) / d, (c1 - a[ax]) / d
        lo, hi = max(lo, min(t0, t1)), min(hi, max(t0, t1))
    return lo <= hi + 1e-9


def _random_segment(rng, dims, max_len=16):
    p0 = rng.integers(256, 30 * 256, size=dims)
    d = rng.integers(-max_len * 256, max_len * 256 + 1, size=dims)
    return tuple(int(v) for v in p0), tuple(int(v) for v in p0 + d)


NAMED_2D = [
    ((128, 128), (640, 640)),  # diagonal through corners (1, 1) and (2, 2)
    ((256, 256), (1024, 256)),  # along a cell boundary line
    ((300, 300), (300, 1300)),  # vertical
    ((1000, 1000), (1000, 1000)),  # zero length
    ((512, 700), (100, 700)),  # starts on a boundary moving down in x
    ((100, 100), (512, 100)),  # ends exactly on a boundary
    ((257, 511), (1279, 1535)),  # near-corner grazing
    ((0, 0), (-300, -300)),  # leaves the grid
]


@pytest.mark.parametrize("p0,p1", NAMED_2D)
def test_named_edges_visit_every_crossed_cell(p0, p1):
    visited = set(edge_cells(p0, p1)) | {tuple(v >> 8 for v in p0)}
    assert supersampled_cells(p0, p1) <= visited
    for c in visited:
        assert touches(p0, p1, c), f"{c} is not touched by {p0}->{p1}"


@pytest.mark.parametrize("dims", [2, 3])
def test_random_edges_exact_supercover(dims):
    rng = np.random.default_rng(dims)
    for _ in range(400):
        p0, p1 = _random_segment(rng, dims)
        cells = edge_cells(p0, p1)
        start = tuple(v >> 8 for v in p0)
        assert cells[-1:] in ([], [tuple(v >> 8 for v in p1)])  # ends in the end cell
        assert len(cells) == sum(abs((b >> 8) - (a >> 8)) for a, b in zip(p0, p1))
        for prev, cur in zip([start] + cells, cells):  # one face at a time
            assert sum(abs(x - y) for x, y in zip(prev, cur)) == 1
        assert supersampled_cells(p0, p1, 4001) <= set(cells) | {start}
        for c in cells:
            assert touches(p0, p1, c)


@pytest.mark.parametrize("dims", [2, 3])
def test_check_edge_never_passes_through_a_blocked_cell(dims):
    rng = np.random.default_rng(10 + dims)
    shape = (32, 32) if dims == 2 else (32, 32, 8)
    blocked = rng.random(shape[::-1]) < 0.15
    rejected = 0
    for _ in range(1500):
        p0, p1 = _random_segment(rng, dims, max_len=6)
        start = tuple(v >> 8 for v in p0)
        if not all(0 <= c < n for c, n in zip(start, shape)) or blocked[start[::-1]]:
            continue
        free, reads = check_edge(blocked, shape, p0, p1)
        ref = supersampled_cells(p0, p1, 2001)
        ref_bad = [
            c for c in ref if not all(0 <= v < n for v, n in zip(c, shape)) or blocked[c[::-1]]
        ]
        if free:
            assert not ref_bad, f"{p0}->{p1} passes {ref_bad[0]}"
            assert reads == len(edge_cells(p0, p1))
        else:
            rejected += 1
            cells = edge_cells(p0, p1)
            k = next(
                k
                for k, c in enumerate(cells)
                if not all(0 <= v < n for v, n in zip(c, shape)) or blocked[c[::-1]]
            )
            inside = all(0 <= v < n for v, n in zip(cells[k], shape))
            assert reads == k + (1 if inside else 0)  # out-of-grid costs no read
            assert touches(p0, p1, cells[k])
    assert rejected > 50


def test_parent_cell_costs_no_read():
    blocked = np.zeros((4, 4), dtype=bool)
    assert check_edge(blocked, (4, 4), (300, 300), (400, 400)) == (True, 0)
    assert check_edge(blocked, (4, 4), (300, 300), (600, 300)) == (True, 1)
    blocked[1, 2] = True
    assert check_edge(blocked, (4, 4), (300, 300), (700, 300)) == (False, 1)
    # (0,1) read, then out
    assert check_edge(blocked, (4, 4), (300, 300), (-10, 300)) == (False, 1)
    assert check_edge(blocked, (4, 4), (100, 300), (-10, 300)) == (False, 0)  # straight out
