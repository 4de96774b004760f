"""The RRT core in Verilator and Icarus through cocotb: records bit for bit with the model.

The testbench (hybrid_rrt.sim.tb_core) also checks the ``nodes`` stream against the stream rule
and reports the transfers and the stalled cycles it saw; its backpressure seeds are fixed here.
"""

import pytest

from hybrid_rrt import sim
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim import scale
from hybrid_rrt.sim.hdl import core_build

SCENARIOS = {
    "differential": Scenario(map="map1", kinematics="differential", n=4, seed=3, capacity=64),
    "quadcopter": Scenario(map="map2", kinematics="quadcopter", n=4, seed=5, capacity=64),
    "fixedwing": Scenario(map="map3", kinematics="fixedwing", n=4, seed=7, capacity=64),
}


def _run(simulator, name, core=1, search=None, **args):
    sim.require(simulator)
    sc = SCENARIOS[name]
    cfg = sc.plan().configs[core]
    b, dut = core_build(cfg, sim=simulator, core_bits=2, search=search)
    assert dut.search == (search or "scan")  # 64-node trees: a scan unless told
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_core",
        args={"scenario": sc.to_dict(), "core": core, "core_bits": 2, **args},
    )
    return res


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_core_records_with_backpressure(simulator, name):
    res = _run(simulator, name, mode="records", nodes=40, ready_prob=0.35, seed=11)
    assert res.output["nodes"] == 40
    assert res.output["transfers"] == 40 and res.output["stalls"] > 0


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
@pytest.mark.parametrize("name", ["differential", "quadcopter"])
def test_core_box_search_records_with_backpressure(simulator, name):
    """The box search on the same small trees (which the default scans): the same records."""
    res = _run(simulator, name, search="box", mode="records", nodes=40, ready_prob=0.35, seed=11)
    assert res.output["nodes"] == 40
    assert res.output["transfers"] == 40 and res.output["stalls"] > 0


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_core_other_seed_and_core(simulator):
    res = _run(simulator, "differential", core=3, mode="records", nodes=50)
    stamps = res.output["stamps"]
    assert len(stamps) == 50 and stamps == sorted(stamps)


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
@pytest.mark.parametrize("search", ["box", "scan"])
def test_core_until_full(simulator, search):
    res = _run(
        simulator, "differential", core=0, search=search, mode="full", ready_prob=0.7, seed=12
    )
    assert res.output["nodes"] == 64
    assert res.output["transfers"] == 64 and res.output["stalls"] > 0


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_core_reset_mid_run(simulator):
    res = _run(simulator, "quadcopter", core=2, mode="reset", nodes=30, ready_prob=0.5, seed=13)
    assert res.output["nodes"] == 30


@pytest.mark.sim
@pytest.mark.slow
@pytest.mark.parametrize("mp,free", [("map1", False), ("map3", True)])
def test_core_2000_nodes_on_a_128_grid(mp, free):
    """A 2,000-node tree (times HYBRID_RRT_SCALE) on a 128 x 128 map in Verilator (Icarus
    would take minutes), every record bit for bit with the model: on map1 per cycle with
    backpressure and the stream-rule monitor; on map3, whose clutter costs about 260 cycles per
    node, free-running (the clock in the simulator, every record captured by the Verilog
    wrapper and scored afterwards), which takes seconds instead of minutes."""
    sim.require("verilator")
    nodes = 2000 * scale()
    capacity = 1 << (nodes - 1).bit_length()
    sc = Scenario(map=mp, kinematics="differential", n=1, seed=3, nodes=nodes, capacity=capacity)
    cfg = sc.plan().configs[0]
    assert cfg.grid.shape == (128, 128) and cfg.capacity == capacity
    b, _ = core_build(cfg, sim="verilator", core_bits=1, free_running=free)
    mode = {"mode": "free"} if free else {"mode": "records", "ready_prob": 0.6, "seed": 2000}
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_core",
        args={"scenario": sc.to_dict(), "core": 0, "core_bits": 1, "nodes": nodes, **mode},
    )
    assert res.output["nodes"] == nodes
    stamps = res.output["stamps"]
    assert len(stamps) == nodes and all(a < b for a, b in zip(stamps, stamps[1:]))
    if not free:
        assert res.output["transfers"] == nodes and res.output["stalls"] > 0
