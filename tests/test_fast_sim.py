"""Issue 16, the fast co-simulation path (``hybrid-rrt simulate --fast``,
:mod:`hybrid_rrt.sim.tb_system_fast`): the same roadmap and cycle count as the per-cycle
testbench on a small system in Verilator, the same again for each run of a batch in one
process, and a wrong roadmap reported as one.

The design is test_cocotb_networks' N = 4 hybrid system at M = 1 (the same Verilog and build
options), so its Verilator build is the cached one.
"""

import pytest

from hybrid_rrt import sim
from hybrid_rrt.cli import main
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.system_run import simulate, simulate_batch

TARGET = 200


def _scenario(seed=4):
    """Starts and regions from seed 4 (one design), the cores' LFSRs from ``seed``."""
    return Scenario(
        map="map1",
        kinematics="differential",
        n=4,
        seed=seed,
        nodes=TARGET,
        capacity=128,
        starts_seed=4,
    )


def _run(sc, fast, **kw):
    return simulate(
        sc, "hybrid", m=1, simulator="verilator", check=True, opt="fast-build", fast=fast, **kw
    )


@pytest.mark.sim
def test_fast_path_gives_the_per_cycle_paths_roadmap_and_cycles():
    sim.require("verilator")
    sc = _scenario()
    slow = _run(sc, fast=False)
    fast = _run(sc, fast=True)
    for out in (slow, fast):
        assert out["match"] and out["errors"] == [], out
        assert out["nodes"] == TARGET and not out["incomplete"]
        assert out["simulated_cycles_per_second"] > 0
    assert fast["fast"] and not slow["fast"]
    assert fast["cycles"] == slow["cycles"] > 0
    assert fast["nodes_per_core"] == slow["nodes_per_core"]
    assert set(fast["wall_seconds"]) == {"settle", "run", "read", "check"}
    described = ("arch", "n", "m", "combinatorial_cores", "map", "kinematics", "seed", "sim")
    assert [fast[k] for k in described] == [slow[k] for k in described]
    assert (fast["target"], fast["capacity"], fast["n"], fast["m"]) == (TARGET, 128, 4, 1)


def test_the_via_axi_result_is_described_like_the_other_harnesses(monkeypatch):
    """``simulate_via_axi`` (``simulate --via-axi``) describes its run with the keys the other
    harnesses use (:func:`~hybrid_rrt.sim.system_run._describe`), taken from the scenario and
    the accelerator it built. The AXI bench itself is replaced here (its own tests simulate it):
    this checks what the wrapper makes of its result."""
    from types import SimpleNamespace

    from hybrid_rrt.sim import system_run, tb_axi_load

    sc = _scenario(seed=7)
    run = {
        "match": True,
        "errors": [],
        "cycles": 1234,
        "load_cycles": 99,
        "map_cycles": 64,
        "config_cycles": 20,
        "map_words": 32,
        "config_words": 15,
        "count": TARGET,
        "nodes_per_core": [50, 50, 50, 50],
    }
    calls = []

    def fake(scenario, runs, **kw):
        calls.append((scenario, runs, kw))
        return {"runs": [run], "log": "log.txt"}, SimpleNamespace(comb_cores=(2,))

    monkeypatch.setattr(tb_axi_load, "simulate_via_axi", fake)
    out = system_run.simulate_via_axi(sc, "hybrid", m=1)
    assert calls == [
        (
            sc,
            [sc],
            {
                "arch": "hybrid",
                "m": 1,
                "comb_cores": None,
                "simulator": "verilator",
                "unroll": system_run.DEFAULT_UNROLL,
            },
        )
    ]
    plan = sc.plan()
    assert {k: out[k] for k in ("arch", "n", "m", "combinatorial_cores", "map", "kinematics")} == {
        "arch": "hybrid",
        "n": 4,
        "m": 1,
        "combinatorial_cores": [2],
        "map": plan.grid.name,
        "kinematics": "differential",
    }
    assert (out["seed"], out["sim"], out["target"], out["capacity"]) == (
        7,
        "verilator",
        TARGET,
        128,
    )
    assert (out["cycles"], out["load_cycles"], out["nodes"], out["incomplete"]) == (
        1234,
        99,
        TARGET,
        False,
    )
    assert out["via_axi"] is True and "fast" not in out and "cordic_share" not in out


@pytest.mark.sim
def test_a_batch_gives_each_seed_the_cycles_and_roadmap_of_its_own_process():
    """Seeds 5, 4, 5 in one process: each run starts from what the last one left in the
    design's memories and must still give what a fresh process gives (the roadmap checked bit
    for bit, the cycles and the records per core equal)."""
    sim.require("verilator")
    alone = {seed: _run(_scenario(seed), fast=True) for seed in (4, 5)}
    assert alone[4]["cycles"] != alone[5]["cycles"]  # the seeds give different runs
    batch = simulate_batch(
        [_scenario(5), _scenario(4), _scenario(5)],
        "hybrid",
        m=1,
        check=True,
        opt="fast-build",
    )
    assert [out["seed"] for out in batch] == [5, 4, 5]
    for out in batch:
        single = alone[out["seed"]]
        assert out["match"] and out["errors"] == [], out
        assert out["batch"] == 3 and out["nodes"] == TARGET and not out["incomplete"]
        assert out["cycles"] == single["cycles"]
        assert out["nodes_per_core"] == single["nodes_per_core"]


@pytest.mark.sim
def test_a_batch_checks_each_run_against_its_own_check_scenario():
    sim.require("verilator")
    batch = simulate_batch(
        [_scenario(4), _scenario(5)],
        "hybrid",
        m=1,
        check=True,
        opt="fast-build",
        check_scenarios=[_scenario(4), _scenario(4)],
    )
    assert batch[0]["match"] is True
    assert batch[1]["match"] is False and batch[1]["errors"]


def test_a_batch_refuses_scenarios_of_two_designs():
    other = Scenario(map="map1", kinematics="differential", n=4, seed=5, nodes=TARGET, capacity=128)
    with pytest.raises(ValueError) as exc:
        simulate_batch([_scenario(), other], "hybrid", m=1)
    assert str(exc.value) == (
        "A batch's scenarios may differ only in their seeds: seed 5 needs another design or "
        "target than the first"
    )
    with pytest.raises(ValueError, match="^1 check scenarios given for 2 scenarios$"):
        simulate_batch([_scenario(), _scenario(5)], "hybrid", m=1, check_scenarios=[_scenario()])
    with pytest.raises(ValueError, match="^A batch needs at least one scenario$"):
        simulate_batch([], "hybrid", m=1)


@pytest.mark.sim
def test_fast_path_reports_a_wrong_roadmap():
    """The checker given another seed than the design ran with: a mismatch, so the check can
    fail (the command exits 1 on it)."""
    sim.require("verilator")
    out = _run(_scenario(), fast=True, check_scenario=_scenario(seed=5))
    assert out["nodes"] == TARGET
    assert out["match"] is False and out["errors"], out


@pytest.mark.parametrize(
    "argv,message",
    [
        (["--sim", "icarus"], "--fast runs in Verilator only"),
        (["--via-axi"], "--fast and --via-axi are two different harnesses"),
        (["--waves"], "--waves is for the per-cycle path; the fast path writes no waveforms"),
    ],
)
def test_fast_flag_bad_combinations_exit_2(capsys, argv, message):
    code = main(["simulate", "--m", "1", "--fast", *argv])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.startswith("hybrid-rrt: error: ") and message in err and err.count("\n") == 1


def test_simulate_refuses_the_fast_path_outside_verilator():
    with pytest.raises(ValueError, match="Verilator only"):
        simulate(_scenario(), "hybrid", m=1, simulator="icarus", fast=True)
    with pytest.raises(ValueError, match="for the fast path"):
        simulate(_scenario(), "hybrid", m=1, check_scenario=_scenario(seed=5))
    with pytest.raises(ValueError, match="^The fast path writes no waveforms$"):
        simulate(_scenario(), "hybrid", m=1, fast=True, waves=True)
