"""check_roadmap accepts what the model produced and rejects every kind of corruption."""

import pytest

from hybrid_rrt.maps import builtin_map
from hybrid_rrt.model import NodeRecord, check_roadmap, explore, make_kinematics, plan_exploration


@pytest.fixture(scope="module")
def run():
    plan = plan_exploration(
        builtin_map("map1"), make_kinematics("differential"), 4, seed=5, nodes=600
    )
    return plan, explore(plan, 600)


def test_model_roadmap_passes(run):
    plan, ex = run
    res = check_roadmap(ex.roadmap, plan)
    assert res.ok and res.errors == [] and sum(res.nodes_per_core) == 600
    assert res.nodes_per_core == ex.nodes_per_core


def test_any_interleaving_that_keeps_core_order_passes(run):
    plan, ex = run
    by_core = sorted(ex.roadmap, key=lambda r: (r.core, r.index))
    assert check_roadmap(by_core, plan).ok


def test_corruptions_are_caught(run):
    plan, ex = run
    rm = list(ex.roadmap)
    swapped = rm[:]
    i = next(k for k in range(len(rm) - 1) if rm[k].core == rm[k + 1].core)
    swapped[i], swapped[i + 1] = swapped[i + 1], swapped[i]
    r = check_roadmap(swapped, plan)
    assert not r.ok and "arrives before node" in r.errors[0]
    dup = rm[:100] + [rm[50]] + rm[100:]
    assert "appears again" in check_roadmap(dup, plan).errors[0]
    missing = rm[:40] + rm[41:]
    assert not check_roadmap(missing, plan).ok
    bad = rm[:]
    rec = bad[200]
    bad[200] = NodeRecord(
        rec.core, rec.index, rec.parent, (rec.state[0] + 1,) + tuple(rec.state[1:])
    )
    assert "the model says" in check_roadmap(bad, plan).errors[0]
    wrong_core = rm[:10] + [NodeRecord(9, 0, 0, rm[0].state)]
    assert "core 9 does not exist" in check_roadmap(wrong_core, plan).errors[0]
