import re

import numpy as np
import pytest

from hybrid_rrt.maps import MapError, builtin_map
from hybrid_rrt.maps.starts import decompose, kmeans_starts, random_starts, reachable_free


@pytest.mark.parametrize("mp,dims", [("map1", 2), ("map3", 2), ("map2", 3)])
@pytest.mark.parametrize("n", [1, 4, 16, 64])
def test_kmeans_starts_are_distinct_reachable_and_deterministic(mp, dims, n):
    g = builtin_map(mp, dims=dims)
    a = kmeans_starts(g, n, 7)
    assert a == kmeans_starts(g, n, 7)
    assert len(set(a)) == n
    reach = reachable_free(g)
    assert all(reach[c[::-1]] for c in a)


def test_kmeans_spreads_starts_better_than_chance():
    g = builtin_map("map1")

    def spread(starts):
        p = np.asarray(starts, float)
        d = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
        return np.min(d + np.eye(len(p)) * 1e9)

    assert spread(kmeans_starts(g, 16, 1)) > spread(random_starts(g, 16, 1))


def test_regions_are_voronoi_bounding_boxes():
    g = builtin_map("map1")
    dec = decompose(g, 9, seed=2)
    for (lo, hi), s in zip(dec.regions, dec.starts):
        assert all(a <= c < b for a, c, b in zip(lo, s, hi))
        assert all(0 <= a < b <= n for a, b, n in zip(lo, hi, g.shape))
    covered = np.zeros(g.blocked.shape, bool)
    for lo, hi in dec.regions:
        covered[lo[1] : hi[1], lo[0] : hi[0]] = True
    assert covered[reachable_free(g)].all()


def test_explicit_starts_errors():
    g = builtin_map("map1")
    y, x = np.argwhere(g.blocked)[0]
    with pytest.raises(
        MapError,
        match=re.escape(f"Start 0 ({x + 0.5}, {y + 0.5}) lies inside an obstacle of map 'map1'"),
    ):
        decompose(g, 1, starts=[(x + 0.5, y + 0.5)])
    with pytest.raises(MapError, match="lies outside map 'map1' \\(128x128 cells\\)"):
        decompose(g, 1, starts=[(130, 5)])
    with pytest.raises(MapError, match="2 starts given for 3 cores"):
        decompose(g, 3, starts=[(2, 2), (3, 3)])
    with pytest.raises(MapError, match="Number of cores must be a positive integer, not 0"):
        kmeans_starts(g, 0, 1)
