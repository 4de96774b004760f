"""The RRT core in Verilator and Icarus through cocotb: records bit for bit with the model."""

import pytest

from hybrid_rrt import sim
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.hdl import core_build

SCENARIOS = {
    "differential": Scenario(map="map1", kinematics="differential", n=4, seed=3, capacity=64),
    "quadcopter": Scenario(map="map2", kinematics="quadcopter", n=4, seed=5, capacity=64),
    "fixedwing": Scenario(map="map3", kinematics="fixedwing", n=4, seed=7, capacity=64),
}


def _run(simulator, name, core=1, **args):
    sim.require(simulator)
    sc = SCENARIOS[name]
    cfg = sc.plan().configs[core]
    b, dut = core_build(cfg, sim=simulator, core_bits=2)
    res = sim.run(b, "hybrid_rrt.sim.tb_core",
                  args={"scenario": sc.to_dict(), "core": core, "core_bits": 2, **args})
    return res


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_core_records_with_backpressure(simulator, name):
    res = _run(simulator, name, mode="records", nodes=40, ready_prob=0.35, seed=11)
    assert res.output["nodes"] == 40


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_core_other_seed_and_core(simulator):
    res = _run(simulator, "differential", core=3, mode="records", nodes=50)
    stamps = res.output["stamps"]
    assert len(stamps) == 50 and stamps == sorted(stamps)


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_core_until_full(simulator):
    res = _run(simulator, "differential", core=0, mode="full", ready_prob=0.7)
    assert res.output["nodes"] == 64


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_core_reset_mid_run(simulator):
    res = _run(simulator, "quadcopter", core=2, mode="reset", nodes=30)
    assert res.output["nodes"] == 30
