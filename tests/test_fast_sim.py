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
