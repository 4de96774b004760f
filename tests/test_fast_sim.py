"""Issue 16, the fast co-simulation path (``hybrid-rrt simulate --fast``,
:mod:`hybrid_rrt.sim.tb_system_fast`): the same roadmap and cycle count as the per-cycle
testbench on a small system in Verilator, and a wrong roadmap reported as one.

The design is test_cocotb_networks' N = 4 hybrid system at M = 1 (the same Verilog and build
options), so its Verilator build is the cached one.
"""

import pytest

from hybrid_rrt import sim
from hybrid_rrt.cli import main
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.system_run import simulate

TARGET = 200


def _scenario(seed=4):
    return Scenario(
        map="map1", kinematics="differential", n=4, seed=seed, nodes=TARGET, capacity=128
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
