"""``bench core``: cycles per node of one core, alone or at an N-core system's tree size."""

import json

import pytest

from hybrid_rrt import sim
from hybrid_rrt.bench.core import system_core_cycles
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
