"""The RRT core model: determinism, capacity, collision-free edges, goal bias."""

import numpy as np
import pytest

from hybrid_rrt.maps import MapError, builtin_map
from hybrid_rrt.model import RrtCore, Region, make_kinematics, plan_exploration
from test_collision import supersampled_cells


def _config(kin="differential", mp="map1", **kw):
    k = make_kinematics(kin)
    g = builtin_map(mp, dims=k.dims)
    plan = plan_exploration(g, k, 1, seed=kw.pop("seed", 3), nodes=kw.pop("nodes", 400))
    return plan.configs[0].replace(**kw) if kw else plan.configs[0]


@pytest.mark.parametrize(
    "kin,mp",
    [
        ("differential", "map1"),
        ("differential", "map3"),
        ("quadcopter", "map2"),
        ("fixedwing", "map1"),
    ],
)
def test_edges_are_collision_free_and_parents_older(kin, mp):
    cfg = _config(kin, mp)
    core = RrtCore(cfg)
    recs = core.grow(400)
    assert len(recs) == 400 and [r.index for r in recs] == list(range(400))
    grid = cfg.grid
    k = cfg.kinematics
    for r in recs[1:]:
        assert 0 <= r.parent < r.index
        p0 = k.position(recs[r.parent].state)
        p1 = k.position(r.state)
        for c in supersampled_cells(p0, p1, 401):
            assert grid.in_bounds(c) and not grid.is_blocked(c), (r, c)
    st = core.stats
    assert st.samples == st.inserts + st.rejections and st.inserts == 399
    assert st.cordic_ops == k.cordic_ops * st.samples


def test_deterministic_and_seed_dependent():
    a = RrtCore(_config()).grow(200)
    b = RrtCore(_config()).grow(200)
    c = RrtCore(_config(seed=4)).grow(200)
    assert a == b and a != c


def test_capacity_is_reported_never_wraps():
    cfg = _config(capacity=32)
    core = RrtCore(cfg)
    recs = core.grow(1000)
    assert len(recs) == 32 and core.full
    with pytest.raises(OverflowError, match="Core 0 is full \\(32 nodes\\)"):
        core.step()


def test_goal_bias_samples_the_goal():
    from hybrid_rrt.model import Sampler

    cfg = _config(nodes=50)
    goal = tuple(v + 3 * 256 for v in cfg.start[:2])
    sampler = Sampler(cfg.seed, cfg.region, goal=goal, goal_bias=16384)  # p = 1/4
    hits = sum(sampler.next() == goal for _ in range(4000))
    assert 900 < hits < 1100
    free_goal = next(
        (int(x) * 256 + 128, int(y) * 256 + 128)
        for y, x in np.argwhere(~cfg.grid.blocked)
        if 8 * 256 < np.hypot(x * 256 - cfg.start[0], y * 256 - cfg.start[1]) < 12 * 256
    )
    biased = RrtCore(cfg.replace(goal=free_goal, goal_bias=32768))
    biased.grow(600)
    closest = min(
        np.hypot(r.state[0] - free_goal[0], r.state[1] - free_goal[1]) for r in biased.records
    )
    assert closest <= 256


def test_config_validation():
    cfg = _config()
    with pytest.raises(MapError, match="lies in a blocked cell"):
        blocked = np.argwhere(cfg.grid.blocked)[0]
        cfg.replace(start=(int(blocked[1]) * 256 + 1, int(blocked[0]) * 256 + 1, 0))
    with pytest.raises(MapError, match="leaves the map"):
        cfg.replace(region=Region.cells((0, 0), (200, 10)))
    with pytest.raises(ValueError, match="Capacity must be an integer from 1 to 65536, not 0"):
        cfg.replace(capacity=0)
    with pytest.raises(MapError, match="quadcopter kinematics needs a 3-D map"):
        cfg.replace(kinematics=make_kinematics("quadcopter"))
    with pytest.raises(ValueError, match="A goal bias needs a goal"):
        cfg.replace(goal_bias=10)
    with pytest.raises(ValueError, match="Seed must be non-zero"):
        cfg.replace(seed=0)


def test_default_boxes_start_one_level_coarser_when_only_a_full_tree_reaches_it(monkeypatch):
    # A grid of `capacity` boxes is used from `capacity` nodes on (about one node per box):
    # only the insert that fills the tree gets there, after the last search. So the default
    # grid starts one level coarser, and every search is the same: result and reads.
    from hybrid_rrt.model import nearest
    from hybrid_rrt.model.core import default_box_dims, default_boxes
    from hybrid_rrt.scenario import Scenario

    searches = {}
    model_nearest = nearest.BoxTree.nearest

    def logged(tree, s):
        out = model_nearest(tree, s)
        searches.setdefault(id(tree), []).append((out[0], out[1], out[2]))
        return out

    monkeypatch.setattr(nearest.BoxTree, "nearest", logged)
    for kin, mp in (("differential", "map1"), ("quadcopter", "map1-3d")):
        cfg = Scenario(map=mp, kinematics=kin, n=64).plan().configs[3]
        dims = default_box_dims(cfg.capacity, cfg.region.span)
        finer = nearest.BoxGrid.covering(cfg.region.lo, cfg.region.hi, dims)
        assert cfg.capacity == 256 and len(dims) == cfg.boxes.ndim
        assert cfg.boxes == finer.level(1) == default_boxes(cfg.capacity, cfg.region)
        ours, theirs = RrtCore(cfg), RrtCore(cfg.replace(boxes=finer))
        ours.grow(cfg.capacity)
        theirs.grow(cfg.capacity)
        assert len(ours.records) == cfg.capacity  # grown until full
        assert ours.records == theirs.records
        assert searches[id(ours.tree)] == searches[id(theirs.tree)]
        assert len(searches[id(ours.tree)]) >= cfg.capacity - 1
        # only the rebuild of the full tree is left out
        assert theirs.tree.rebuild_reads - ours.tree.rebuild_reads == cfg.capacity
    # a capacity the grid does not reach exactly keeps its finest level
    region = Region((0, 0), (100 << 8, 100 << 8))
    assert default_boxes(300, region) == nearest.BoxGrid.covering(
        region.lo, region.hi, default_box_dims(300, region.span)
    )
