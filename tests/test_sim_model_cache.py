"""sim.model_cache: a plan's model trees are grown once and shared, and a check through the
cache gives check_roadmap's result whatever the cache holds."""

import dataclasses
import pickle

import pytest

from hybrid_rrt.maps import builtin_map
from hybrid_rrt.model import NodeRecord, check_roadmap, explore, make_kinematics, plan_exploration
from hybrid_rrt.sim.model_cache import check_roadmap_cached, model_path


def _plan(seed, nodes=900):
    return plan_exploration(
        builtin_map("map1"), make_kinematics("differential"), 4, seed=seed, nodes=nodes
    )


@pytest.fixture(scope="module")
def run():
    plan = _plan(5)
    return plan, explore(plan, 900)


@pytest.fixture(autouse=True)
def build_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("HYBRID_RRT_BUILD_DIR", str(tmp_path))
    return tmp_path


def _grown(plan):
    return [len(m.records) for m in pickle.loads(model_path(plan).read_bytes())]


def _bad_state(roadmap, at):
    rm = list(roadmap)
    r = rm[at]
    rm[at] = NodeRecord(r.core, r.index, r.parent, (r.state[0] ^ 1,) + tuple(r.state[1:]))
    return rm


def test_cold_and_warm_checks_equal_the_model_check(run):
    plan, ex = run
    cold = check_roadmap_cached(ex.roadmap, plan)
    assert model_path(plan).exists()
    stamp = model_path(plan).stat().st_mtime_ns
    warm = check_roadmap_cached(ex.roadmap, plan)
    want = check_roadmap(ex.roadmap, plan)
    assert cold == warm == want and want.ok and sum(want.nodes_per_core) == 900
    # the warm check grew nothing, so it wrote nothing
    assert model_path(plan).stat().st_mtime_ns == stamp
    assert _grown(plan) == ex.nodes_per_core


def test_a_warm_cache_still_rejects_a_wrong_record(run):
    plan, ex = run
    assert check_roadmap_cached(ex.roadmap, plan).ok
    bad = _bad_state(ex.roadmap, 300)
    got = check_roadmap_cached(bad, plan)
    assert not got.ok and got == check_roadmap(bad, plan)
    assert "the model says" in got.errors[0]
    # a record out of its core's order too, with the trees already grown past it
    swapped = list(ex.roadmap)
    i = next(k for k in range(50, 899) if swapped[k].core == swapped[k + 1].core)
    swapped[i], swapped[i + 1] = swapped[i + 1], swapped[i]
    assert "arrives before node" in check_roadmap_cached(swapped, plan).errors[0]


def test_a_longer_roadmap_grows_the_kept_trees_on():
    plan = _plan(7, nodes=1500)
    ex = explore(plan, 1500)
    short = [r for r in ex.roadmap if r.index < 100]
    assert check_roadmap_cached(short, plan).ok
    assert _grown(plan) == [100] * 4
    res = check_roadmap_cached(ex.roadmap, plan)
    assert res.ok and res.nodes_per_core == ex.nodes_per_core
    assert _grown(plan) == ex.nodes_per_core
    # the grown-on trees are the model's: a wrong record beyond the first 100 is caught
    late = next(k for k, r in enumerate(ex.roadmap) if r.index > 200)
    assert "the model says" in check_roadmap_cached(_bad_state(ex.roadmap, late), plan).errors[0]


def test_each_seed_has_its_own_trees(run):
    plan, ex = run
    other = _plan(6)
    assert model_path(other) != model_path(plan)
    assert check_roadmap_cached(ex.roadmap, plan).ok
    # seed 5's roadmap against seed 6's plan: seed 5's kept trees are not used
    res = check_roadmap_cached(ex.roadmap, other)
    assert not res.ok and res == check_roadmap(ex.roadmap, other)
    # a configuration that differs in one core's seed only is another plan too
    configs = list(plan.configs)
    configs[2] = dataclasses.replace(configs[2], seed=configs[2].seed + 1)
    assert model_path(dataclasses.replace(plan, configs=tuple(configs))) != model_path(plan)


@pytest.mark.parametrize(
    "content", [b"not a pickle", pickle.dumps([None]), pickle.dumps("models")], ids=str
)
def test_an_unreadable_or_foreign_file_is_grown_anew(run, content):
    plan, ex = run
    path = model_path(plan)
    path.parent.mkdir(parents=True)
    path.write_bytes(content)
    assert check_roadmap_cached(ex.roadmap, plan).ok
    assert _grown(plan) == ex.nodes_per_core
    assert not check_roadmap_cached(_bad_state(ex.roadmap, 500), plan).ok


def test_check_roadmap_models_must_be_one_list_per_core(run):
    plan, ex = run
    with pytest.raises(
        ValueError, match=r"^Models must be a list of 4 cores or None, not \[None\]$"
    ):
        check_roadmap(ex.roadmap, plan, models=[None])
    with pytest.raises(ValueError, match=r"^Models must be a list of 4 cores or None, not \(\)$"):
        check_roadmap(ex.roadmap, plan, models=())
    models = [None] * 4
    assert check_roadmap(ex.roadmap, plan, models=models).ok
    assert [len(m.records) for m in models] == ex.nodes_per_core
