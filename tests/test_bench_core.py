"""``bench core``: cycles per node of one core, alone or at an N-core system's tree size."""

import json

import pytest

from hybrid_rrt import sim
from hybrid_rrt.bench.core import core_cycles, system_core_cycles
from hybrid_rrt.cli import main
from hybrid_rrt.model import RrtCore as ModelCore
from hybrid_rrt.scenario import Scenario


@pytest.mark.sim
def test_system_core_cycles_measures_each_core_at_its_share():
    sim.require("verilator")
    sc = Scenario(map="map1", kinematics="differential", n=4, nodes=80)
    out = system_core_cycles(sc, cores=2)
    plan = sc.plan()
    assert [r["core"] for r in out["runs"]] == [0, 1]
    for r in out["runs"]:
        assert r["nodes"] == 20  # ceil(80 / 4), root included
        model = ModelCore(plan.configs[r["core"]])  # the testbench scored every record
        model.grow(20)
        assert (r["samples"], r["rejections"]) == (model.stats.samples, model.stats.rejections)
    cycles = sum(r["cycles"] for r in out["runs"])
    assert out["cycles_per_accepted_node"] == round(cycles / (2 * 19), 2)
    assert out["cycles_per_sample"] == round(cycles / sum(r["samples"] for r in out["runs"]), 2)
    # the search the cores were built with, resolved from their capacity (small trees scan)
    assert plan.configs[0].capacity <= 256 and out["search"] == "scan"


@pytest.mark.sim
def test_bench_core_cli_writes_the_system_size_result(tmp_path, capsys):
    sim.require("verilator")
    assert (
        main(
            [
                "bench",
                "core",
                "--n",
                "4",
                "--cores",
                "1",
                "--nodes",
                "40",
                "--json",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads((tmp_path / "core-map1-differential-verilator-u2-n4.json").read_text())
    assert printed == saved
    assert saved["system_cores"] == 4 and saved["cores_measured"] == 1
    assert saved["nodes_per_core"] == 10 and saved["runs"][0]["cycles"] > 0


@pytest.mark.sim
@pytest.mark.parametrize("simulator", ["verilator", "icarus"])
def test_free_running_core_gives_the_per_cycle_harness_cycles(simulator):
    """The free-running core (clock in the simulator, records captured by the Verilog wrapper)
    against the per-cycle harness: the same cycle for every record (window 1: per node), the
    same sample and rejection counts; both scored every record against the model."""
    sim.require(simulator)
    sc = Scenario(map="map1", kinematics="differential", nodes=120)
    free, slow = (
        core_cycles(sc, simulator=simulator, window=1, per_cycle=p) for p in (False, True)
    )
    assert free["harness"] == "free-running" and slow["harness"] == "per-cycle"
    for k in ("cycles", "samples", "rejections", "growth", "cycles_per_accepted_node"):
        assert free[k] == slow[k], k
    assert len(free["growth"]) == 119 and free["cycles"] > 119
    assert free["simulated_cycles_per_second"] > 0 and free["process_cycles_per_second"] > 0
