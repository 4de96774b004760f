"""generate, resources and simulate: files, JSON keys, exit codes."""

import json

import pytest

from hybrid_rrt import sim
from hybrid_rrt.cli import main


def _json(capsys, argv, code=0):
    assert main(argv) == code
    return json.loads(capsys.readouterr().out)


def test_generate_core_writes_verilog_and_manifest(tmp_path, capsys):
    out = _json(
        capsys,
        [
            "generate",
            "--arch",
            "core",
            "--kinematics",
            "differential",
            "--map",
            "map1",
            "--n",
            "64",
            "--out",
            str(tmp_path),
            "--json",
        ],
    )
    text = (tmp_path / "rrt_core.v").read_text()
    assert "module rrt_core(" in text and out["top"] == "rrt_core"
    man = json.loads((tmp_path / "rrt_core.json").read_text())
    names = {p["name"]: p for p in man["ports"]}
    assert {
        "clk",
        "rst",
        "config",
        "start",
        "stop",
        "nodes__payload",
        "nodes__valid",
        "nodes__ready",
    } <= set(names)
    rec = {f["name"]: f for f in man["record_layout"]}
    # Map 1 is 128 cells wide: a stored position is unsigned 15-bit Q24.8, an angle 16-bit
    assert (rec["state.x"]["width"], rec["state.x"]["signed"]) == (15, False)
    assert (rec["state.theta"]["width"], rec["state.theta"]["signed"]) == (16, True)
    assert names["nodes__payload"]["width"] == sum(f["width"] for f in man["record_layout"])
    cfg = {f["name"] for f in man["config_layout"]}
    assert {"seed", "start.x", "lo[0]", "hi[1]", "step", "max_turn"} <= cfg
    assert man["kinematics"]["dof"] == 3 and man["cores"][0]["capacity"] == 256


def test_generate_hybrid_auto_uses_the_planner(tmp_path, capsys):
    out = _json(
        capsys,
        [
            "generate",
            "--arch",
            "hybrid",
            "--n",
            "16",
            "--m",
            "auto",
            "--power-budget",
            "10",
            "--nodes",
            "800",
            "--out",
            str(tmp_path),
            "--json",
        ],
    )
    man = json.loads((tmp_path / "rrt_hybrid.json").read_text())
    from hybrid_rrt.planning import solve_m

    assert out["m"] == man["m"] == solve_m(16, 10).m
    assert len(man["combinatorial_cores"]) == out["m"]


@pytest.mark.parametrize(
    "argv,message",
    [
        (
            ["generate", "--arch", "hybrid", "--n", "4", "--out", "x"],
            "--arch hybrid needs --m M or --m auto",
        ),
        (
            ["generate", "--arch", "hybrid", "--n", "4", "--m", "9", "--out", "x"],
            "--m must be between 0 and --n (4), not 9",
        ),
        (
            ["generate", "--arch", "combinatorial", "--m", "2", "--out", "x"],
            "--m applies to --arch hybrid only",
        ),
        (
            ["simulate", "--arch", "hybrid", "--n", "64", "--m", "auto", "--power-budget", "1"],
            "No M from 1 to 64 meets the power budget of 1 W",
        ),
    ],
)
def test_design_errors_exit_2(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_resources_json_of_the_n64_core(capsys):
    out = _json(
        capsys,
        ["resources", "--arch", "core", "--kinematics", "differential", "--n", "64", "--json"],
    )
    assert {"lut", "ff", "dsp", "bram18", "bram36", "fits_xc7z020"} <= set(out)
    # the N = 64 tree scans (gateware.scantree.default_search): 2-D, two distance squares;
    # the sampler's region mapping one (serial_mul.PacedMultiplier); the collision checker
    # has no DSP48E1
    assert out["dsp"] == 3 and out["lut"] > 500 and out["fits_xc7z020"] is True
    assert out["logic_levels"] > out["path_luts"] > 0


@pytest.mark.sim
def test_simulate_checks_the_roadmap(capsys):
    sim.require("icarus")
    assert (
        main(
            [
                "simulate",
                "--arch",
                "hybrid",
                "--n",
                "4",
                "--m",
                "1",
                "--map",
                "map1",
                "--kinematics",
                "differential",
                "--nodes",
                "150",
                "--seed",
                "3",
                "--sim",
                "icarus",
                "--check",
                "--json",
            ]
        )
        == 0
    )
    stdout, stderr = capsys.readouterr()
    assert stdout.count("\n") == 1  # one JSON object; progress is on stderr
    out = json.loads(stdout)
    progress = [line for line in stderr.splitlines() if line.startswith("hybrid-rrt: ")]
    assert progress[0].startswith("hybrid-rrt: building the hybrid system (N=4) in Icarus")
    assert progress[2] == "hybrid-rrt: simulating the hybrid system (N=4) to 150 roadmap nodes..."
    assert progress[1].startswith("hybrid-rrt: done in ") and progress[3].startswith(
        "hybrid-rrt: done in "
    )
    assert out["match"] is True and out["nodes"] == 150 and out["cycles"] > 0
    assert sum(out["nodes_per_core"]) == 150 and len(out["combinatorial_cores"]) == 1


def test_simulate_exit_1_on_mismatch(monkeypatch, capsys):
    import hybrid_rrt.cli.simulate as s

    monkeypatch.setattr(
        s,
        "simulate",
        lambda *a, **k: {
            "cycles": 10,
            "nodes": 5,
            "nodes_per_core": [5],
            "match": False,
            "errors": ["record 3: ..."],
            "arch": "hierarchical",
            "n": 1,
            "m": 0,
            "map": "map1",
            "kinematics": "differential",
            "sim": "icarus",
            "target": 5,
            "seconds_at_100mhz": 1e-7,
            "incomplete": False,
        },
    )
    assert main(["simulate", "--arch", "hierarchical", "--n", "1", "--nodes", "5", "--check"]) == 1
    assert "DIFFERS" in capsys.readouterr().out


@pytest.mark.sim
def test_simulate_waves_dump_switching_activity(capsys):
    """--waves leaves a VCD of the run that the power module reads (the SAIF/VCD export)."""
    sim.require("verilator")
    from pathlib import Path
    from hybrid_rrt.power import activity_from_vcd

    out = _json(
        capsys,
        [
            "simulate",
            "--arch",
            "core",
            "--map",
            "map1",
            "--kinematics",
            "differential",
            "--nodes",
            "40",
            "--seed",
            "2",
            "--sim",
            "verilator",
            "--waves",
            "--json",
        ],
    )
    waves = Path(out["waves"])
    assert waves.suffix == ".vcd" and waves.stat().st_size > 0
    act = activity_from_vcd(waves)
    assert act["cycles"] >= out["cycles"] and act["bits"] > 100
    assert 0 < act["toggle_rate"] < 1
