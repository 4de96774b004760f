"""Run-time maps and configuration through the AXI4-Lite slave (issue 17): the map window of
RrtAxiLite(map_load=True), run files (hybrid_rrt.zedboard.runfile, ``hybrid-rrt configure``),
and two different maps loaded in a row into one build in Verilator and Icarus
(hybrid_rrt.sim.tb_axi_load), checked against the golden model."""

from pathlib import Path

import pytest

from hybrid_rrt import sim
from hybrid_rrt.cli import main
from hybrid_rrt.gateware.axi import RrtAxiLite
from hybrid_rrt.gateware.regmap import REGISTERS, RegisterMap, pack_map
from hybrid_rrt.maps import MapError
from hybrid_rrt.model.kinematics import make_kinematics
from hybrid_rrt.gateware.cordic import DEFAULT_UNROLL
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.hdl import axi_build
from hybrid_rrt.zedboard import runfile

SHARED = Path(__file__).resolve().parents[2] / "shared" / "maps"
TB3 = SHARED / "turtlebot3_world" / "map.yaml"

# Small, so both simulators load and run all of it in seconds: a 32 x 32 grid (32 map words).
BUILD = Scenario(map="map3", n=4, nodes=60, grid=32, seed=1)


def _ros_map():
    if not TB3.exists():
        if sim.in_ci():
            pytest.fail(f"{TB3} is missing (CI needs the shared maps)")
        pytest.skip(f"{TB3} is missing")
    return str(TB3)


def test_map_window_geometry():
    kin = make_kinematics("differential")
    regs = RegisterMap(
        kin, n=4, depth=2048, index_bits=9, core_bits=2, coord_bits=15, map_shape=(128, 128)
    )
    assert (regs.map_base, regs.map_words, regs.rm_base) == (0x2000, 512, 0x10000)
    assert regs.map_address(511) == 0x27FC and regs.map_shape_word == 128 | 128 << 10 | 1 << 20
    n64 = RegisterMap(
        kin, n=64, depth=4096, index_bits=6, core_bits=6, coord_bits=15, map_shape=(128, 128)
    )
    assert (n64.map_base, n64.rm_base) == (0x2000, 0x20000)  # configuration ends at 0x2000
    three = RegisterMap(
        make_kinematics("quadcopter"),
        n=4,
        depth=256,
        index_bits=6,
        core_bits=2,
        coord_bits=14,
        map_shape=(64, 64, 8),
    )
    assert (three.map_words, three.map_base, three.map_shape_word) == (
        1024,
        0x2000,
        64 | 64 << 10 | 8 << 20,
    )
    assert three.map_base % (4 * three.map_words) == 0
    none = RegisterMap(kin, n=4, depth=200, index_bits=6, core_bits=2, coord_bits=15)
    assert (none.map_words, none.map_base, none.map_shape_word, none.rm_base) == (0, 0, 0, 0x2000)
    with pytest.raises(ValueError, match=r"^This design has no map window$"):
        none.map_address(0)
    with pytest.raises(ValueError, match=r"^Map word must be from 0 to 511, not 512$"):
        regs.map_address(512)
    with pytest.raises(
        ValueError,
        match=r"^Map shape must be 2 or 3 powers of two, not "
        r"\(128, 96\)$",
    ):
        RegisterMap(kin, n=4, depth=1, index_bits=1, core_bits=1, coord_bits=8, map_shape=(128, 96))
    assert REGISTERS["MAP_BASE"] == 0x38 and REGISTERS["MAP_SHAPE"] == 0x40
    assert pack_map([1, 0, 1] + [0] * 28 + [1, 1]) == [0x80000005, 1]


def test_accelerator_map_load_parameter():
    plan = BUILD.plan()
    acc = RrtAxiLite(plan, arch="hierarchical", map_load=True)
    assert acc.map_load and acc.regs.map_words == 32
    info = acc.info_words()
    assert (info["MAP_WORDS"], info["MAP_SHAPE"]) == (32, 32 | 32 << 10 | 1 << 20)
    assert RrtAxiLite(plan, arch="hierarchical").info_words()["MAP_WORDS"] == 0
    with pytest.raises(TypeError, match=r"^Map load must be a bool, not 1$"):
        RrtAxiLite(plan, arch="hierarchical", map_load=1)


def test_run_file_round_trip_and_damage(tmp_path):
    plan = runfile.runtime_plan(BUILD, (32, 32))
    words = runfile.run_words(plan, 60)
    run = runfile.parse_run(words)
    assert (run["n"], run["cfg_words"], run["map_words"], run["target"]) == (4, 15, 32, 60)
    assert run["shape"] == (32, 32, 1) and run["capacity"] == plan.configs[0].capacity
    assert run["map"] == pack_map(plan.grid.storage_words())
    runfile.write_run(tmp_path / "run.bin", words)
    data = (tmp_path / "run.bin").read_bytes()
    assert len(data) == 4 * len(words) and data[:4] == b"RRUN"
    runfile.write_run(tmp_path / "run.h", words)
    text = (tmp_path / "run.h").read_text()
    assert f"#define RRT_RUN_WORDS {len(words)}u" in text and "0x4E555252u" in text
    damaged = list(words)
    damaged[runfile.HEADER_WORDS] ^= 1
    with pytest.raises(ValueError, match=r"^Run file checksum does not match$"):
        runfile.parse_run(damaged)
    with pytest.raises(ValueError, match=r"^Run file has 108 words; its header says 109$"):
        runfile.parse_run(words[:-2] + [words[-1]])
    with pytest.raises(ValueError, match=r"^Not a run file \(no RRUN magic\)$"):
        runfile.parse_run([0] * 20)


def test_map_fitted_to_the_grid_or_rejected():
    small = Scenario(map="map3", grid=20, n=4).make_grid(2)
    fitted = runfile.fit_to_grid(small, (32, 32))
    assert fitted.shape == (32, 32)
    assert fitted.blocked[20:, :].all() and fitted.blocked[:, 20:].all()
    assert (fitted.blocked[:20, :20] == small.blocked).all()
    with pytest.raises(
        MapError,
        match=r"^Map 'map3' is 128x128 cells, larger than the "
        r"design's 32x32 grid \(resample it with --grid 32\)$",
    ):
        runfile.fit_to_grid(Scenario(map="map3").make_grid(2), (32, 32))


def test_configure_cli(tmp_path, capsys):
    ros = _ros_map()
    out = tmp_path / "run.bin"
    # too large for the default 128 x 128 grid without --grid: one line, exit 2, nothing written
    assert main(["configure", "--map", ros, "--n", "4", "--out", str(out)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[-1] == (
        "hybrid-rrt: error: Map 'map' is 384x384 cells, larger than the "
        "design's 128x128 grid (resample it with --grid 128)"
    )
    assert [line for line in err if line.startswith("hybrid-rrt: error")] == err[-1:]
    assert not out.exists()
    assert (
        main(["configure", "--map", ros, "--grid", "128", "--n", "64", "--out", str(out), "--json"])
        == 0
    )
    words = [
        int.from_bytes(out.read_bytes()[i : i + 4], "little")
        for i in range(0, len(out.read_bytes()), 4)
    ]
    run = runfile.parse_run(words)
    assert (run["n"], run["map_words"], run["cfg_words"], run["target"]) == (64, 512, 15, 1000)
    sc = Scenario(map=ros, grid=128, n=64, nodes=1000)
    assert words == runfile.run_words(runfile.runtime_plan(sc, (128, 128)), 1000)
    assert main(["configure", "--map", "map3", "--n", "4", "--nodes", "0", "--out", str(out)]) == 2


@pytest.mark.sim
def test_two_maps_in_a_row_in_both_simulators():
    """map3 and a real ROS map (turtlebot3_world, resampled to 32 x 32) loaded one after the
    other into one build whose map block RAMs start blank (every cell blocked), in Verilator
    and Icarus: both roadmaps equal the golden model's, both simulators count the same cycles,
    and map3 takes the cycles the ROM design (map3 built in) takes."""
    from hybrid_rrt.sim.tb_axi_load import simulate_via_axi

    for simulator in sim.SIMULATORS:
        sim.require(simulator)
    ros = Scenario(map=_ros_map(), grid=32, n=4, nodes=60, seed=2)
    runs = [BUILD, ros]
    results = {}
    for simulator in sim.SIMULATORS:
        out, acc = simulate_via_axi(
            BUILD,
            runs,
            arch="hybrid",
            m=1,
            simulator=simulator,
            opt="fast-build",
            assert_match=False,
        )
        assert out["via_axi"] is True and out["refused_map_write_ok"] is True
        got = out["runs"]
        assert [r["match"] for r in got] == [True, True], (simulator, got)
        assert [r["count"] for r in got] == [60, 60]
        assert got[0]["map"] == "map3" and got[1]["map"] == "map"
        assert all(min(r["nodes_per_core"]) > 0 for r in got)
        assert all(r["map_words"] == 32 and r["map_cycles"] >= 32 * 32 for r in got)
        results[simulator] = [(r["cycles"], r["load_cycles"]) for r in got]
    assert results["verilator"] == results["icarus"], results
    # the ROM design (the same plan, map3 built in, no map window) behind the same slave: the
    # same run, configured through the bus, takes exactly the same cycles
    plan = BUILD.plan()
    b, rom = axi_build(plan, sim="verilator", arch="hybrid", m=1, comb_cores=acc.comb_cores)
    words = runfile.run_words(runfile.runtime_plan(BUILD, plan.grid.shape), BUILD.nodes)
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_axi_load",
        args={
            "regs": rom.regs.as_dict(),
            "runs": [{"words": words, "scenario": BUILD.to_dict(), "shape": list(plan.grid.shape)}],
        },
    )
    (rom_run,) = res.output["runs"]
    assert rom_run["match"] is True and rom_run["map_cycles"] == 0
    assert rom_run["cycles"] == results["verilator"][0][0], (rom_run, results)


@pytest.mark.sim
def test_a_wrong_run_is_reported():
    """The bench's comparison can fail: a run file whose seeds differ from the plan the
    model checks against (Verilator; the build of the test above, so it is cached)."""
    from hybrid_rrt.planning import combinatorial_cores
    from hybrid_rrt.sim import tb_axi_load

    sim.require("verilator")
    plan = BUILD.plan()
    b, acc = axi_build(
        tb_axi_load.blank_plan(plan),
        sim="verilator",
        opt="fast-build",
        arch="hybrid",
        m=1,
        comb_cores=combinatorial_cores(plan, 1),
        unroll=DEFAULT_UNROLL,
        map_load=True,
    )
    words = runfile.run_words(runfile.runtime_plan(BUILD, plan.grid.shape), BUILD.nodes)
    h, w = runfile.HEADER_WORDS, words[6]
    for k in range(4):  # seed is each core's word 0
        words[h + w + 15 * k] ^= 0x5EED
    words[-1] = sum(words[:-1]) & 0xFFFFFFFF
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_axi_load",
        check=False,
        args={
            "regs": acc.regs.as_dict(),
            "assert_match": False,
            "runs": [{"words": words, "scenario": BUILD.to_dict(), "shape": list(plan.grid.shape)}],
        },
    )
    (run,) = res.output["runs"]
    assert run["match"] is False and run["errors"], run
