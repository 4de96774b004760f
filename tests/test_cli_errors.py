"""Issue 11, the command line: every bad input of every subcommand exits 2 with one
``hybrid-rrt: error: ...`` line, before any work; progress on stderr; outputs where the
message says; help text for every option."""

import argparse
import json
import os
import time

import numpy as np
import pytest

from hybrid_rrt import cli
from hybrid_rrt.cli import common, main

# (id, argv, text the one error line must contain). "{tmp}" is the test's folder, which holds
# afile (a file), adir/ (a folder), empty.npy (0 bytes), tiny.npy (4x4 free cells) and
# tiny3.npy (4x4x2 free cells); every case runs with the folder as cwd.
CATALOGUE = [
    # top level
    ("no-command", [], "required: COMMAND"),
    ("unknown-command", ["fly"], "invalid choice: 'fly'"),
    ("bench-without-subcommand", ["bench"], "required: BENCH"),
    # maps
    ("maps-out-without-show", ["maps", "--out", "m.png"], "--out needs --show MAP"),
    ("maps-grid-without-show", ["maps", "--grid", "64"], "--grid needs --show MAP"),
    ("maps-unknown-map", ["maps", "--show", "nosuch"], "'nosuch'"),
    (
        "maps-empty-npy",
        ["maps", "--show", "{tmp}/empty.npy", "--out", "m.png"],
        "is not a readable .npy file",
    ),
    ("maps-out-is-folder", ["maps", "--show", "map1", "--out", "{tmp}/adir"], "is a folder"),
    ("maps-out-bad-suffix", ["maps", "--show", "map1", "--out", "m.txt"], "'m.txt'"),
    (
        "maps-out-missing-folder",
        ["maps", "--show", "map1", "--out", "nodir/m.png"],
        "does not exist",
    ),
    ("maps-grid-zero", ["maps", "--show", "map1", "--grid", "0"], "argument --grid"),
    # explore
    ("explore-unknown-map", ["explore", "--map", "nosuch"], "'nosuch'"),
    ("explore-empty-npy", ["explore", "--map", "{tmp}/empty.npy"], "is not a readable .npy file"),
    ("explore-n-zero", ["explore", "--n", "0"], "argument --n: expected a positive integer"),
    ("explore-n-beyond-core-ids", ["explore", "--n", "257"], "'257'"),
    (
        "explore-n-beyond-free-cells",
        ["explore", "--map", "{tmp}/tiny.npy", "--n", "20"],
        "--n 20 is more cores than map 'tiny' has reachable free cells",
    ),
    ("explore-nodes-zero", ["explore", "--nodes", "0"], "argument --nodes"),
    (
        "explore-nodes-beyond-trees",
        ["explore", "--n", "1", "--nodes", "70000"],
        "--nodes 70000 over 1 cores needs more than 65536",
    ),
    ("explore-capacity-beyond-index", ["explore", "--capacity", "70000"], "argument --capacity"),
    ("explore-plot-is-folder", ["explore", "--plot", "{tmp}/adir"], "is a folder"),
    ("explore-plot-bad-suffix", ["explore", "--plot", "r.jpeg2"], "'r.jpeg2'"),
    ("explore-unknown-kinematics", ["explore", "--kinematics", "boat"], "'boat'"),
    (
        "explore-max-turn-quad",
        ["explore", "--kinematics", "quadcopter", "--max-turn", "0.3"],
        "--max-turn does not apply to quadcopter",
    ),
    ("explore-step-nan", ["explore", "--step", "nan"], "Step must be finite"),
    ("explore-3d-map-ground-robot", ["explore", "--map", "map1-3d"], "'map1-3d' is 3-D"),
    ("explore-unknown-starts", ["explore", "--starts", "grid"], "'grid'"),
    ("explore-unknown-regions", ["explore", "--regions", "cells"], "'cells'"),
    ("explore-seed-negative", ["explore", "--seed", "-1"], "argument --seed"),
    (
        "explore-levels-zero",
        ["explore", "--kinematics", "quadcopter", "--map", "map1-2d", "--levels", "0"],
        "argument --levels",
    ),
    ("explore-grid-text", ["explore", "--grid", "abc"], "'abc'"),
    # plan
    ("plan-without-n", ["plan", "--power-budget", "25"], "plan needs --n and --power-budget"),
    ("plan-n-beyond-planner", ["plan", "--n", "2000000", "--power-budget", "25"], "1048576"),
    ("plan-budget-negative", ["plan", "--n", "4", "--power-budget", "-1"], "'-1'"),
    ("plan-budget-nan", ["plan", "--n", "4", "--power-budget", "nan"], "'nan'"),
    (
        "plan-n-beyond-free-cells",
        ["plan", "--n", "40", "--power-budget", "25", "--map", "{tmp}/tiny3.npy"],
        "--n 40 is more cores than map 'tiny3'",
    ),
    (
        "plan-out-without-fit",
        ["plan", "--n", "4", "--power-budget", "25", "--out", "m.json"],
        "--out applies to --fit only",
    ),
    ("plan-fit-missing-file", ["plan", "--fit", "nosuch.csv"], "nosuch.csv"),
    ("plan-fit-out-is-folder", ["plan", "--fit", "data.csv", "--out", "{tmp}/adir"], "is a folder"),
    (
        "plan-starts-without-map",
        ["plan", "--n", "4", "--power-budget", "25", "--starts", "random"],
        "--starts needs --map",
    ),
    (
        "plan-models-missing-file",
        ["plan", "--n", "4", "--power-budget", "25", "--models", "nosuch.json"],
        "nosuch.json",
    ),
    ("plan-degree-text", ["plan", "--fit", "data.csv", "--degree", "two"], "'two'"),
    # generate
    (
        "generate-hybrid-without-m",
        ["generate", "--arch", "hybrid", "--n", "4", "--out", "o"],
        "--arch hybrid needs --m M or --m auto",
    ),
    (
        "generate-m-beyond-n",
        ["generate", "--arch", "hybrid", "--n", "4", "--m", "9", "--out", "o"],
        "--m must be between 0 and --n (4), not 9",
    ),
    (
        "generate-m-non-hybrid",
        ["generate", "--arch", "combinatorial", "--m", "2", "--out", "o"],
        "--m applies to --arch hybrid only",
    ),
    ("generate-m-text", ["generate", "--arch", "hybrid", "--m", "two", "--out", "o"], "'two'"),
    (
        "generate-budget-without-auto",
        [
            "generate",
            "--arch",
            "hybrid",
            "--n",
            "4",
            "--m",
            "1",
            "--power-budget",
            "10",
            "--out",
            "o",
        ],
        "--power-budget applies to --m auto only",
    ),
    (
        "generate-budget-non-hybrid",
        ["generate", "--arch", "hierarchical", "--power-budget", "10", "--out", "o"],
        "--power-budget applies to --arch",
    ),
    ("generate-out-is-file", ["generate", "--out", "{tmp}/afile"], "is not a folder"),
    ("generate-out-below-file", ["generate", "--out", "{tmp}/afile/sub"], "cannot be created"),
    ("generate-out-missing", ["generate"], "required: --out"),
    ("generate-n-beyond-core-ids", ["generate", "--n", "300", "--out", "o"], "'300'"),
    (
        "generate-system-nodes-beyond-16-bit",
        ["generate", "--arch", "hierarchical", "--n", "4", "--nodes", "70000", "--out", "o"],
        "--nodes 70000 is more than a system can count",
    ),
    (
        "generate-core-nodes-beyond-tree",
        ["generate", "--arch", "core", "--nodes", "70000", "--out", "o"],
        "--nodes 70000 over 1 cores",
    ),
    (
        "generate-capacity-beyond-index",
        ["generate", "--capacity", "100000", "--out", "o"],
        "argument --capacity",
    ),
    ("generate-unroll-3", ["generate", "--unroll", "3", "--out", "o"], "argument --unroll"),
    (
        "generate-cordic-share-65",
        ["generate", "--cordic-share", "65", "--out", "o"],
        "argument --cordic-share: expected an integer from 1 to 64",
    ),
    (
        "simulate-via-axi-cordic-share",
        ["simulate", "--m", "1", "--via-axi", "--cordic-share", "4"],
        "--cordic-share is fixed at 16 with --via-axi (the Zedboard design's for differential "
        "kinematics)",
    ),
    (
        "simulate-via-axi-cordic-share-3d",
        [
            "simulate",
            "--m",
            "1",
            "--via-axi",
            "--kinematics",
            "quadcopter",
            "--map",
            "map1-3d",
            "--cordic-share",
            "16",
        ],
        "--cordic-share is fixed at 8 with --via-axi (the Zedboard design's for quadcopter "
        "kinematics)",
    ),
    (
        "generate-collision-share-9",
        ["generate", "--collision-share", "9", "--out", "o"],
        "argument --collision-share: expected an integer from 1 to 8",
    ),
    (
        "simulate-via-axi-collision-share",
        ["simulate", "--m", "1", "--via-axi", "--collision-share", "1"],
        "--collision-share is fixed at 4 with --via-axi",
    ),
    ("generate-unknown-arch", ["generate", "--arch", "mesh", "--out", "o"], "'mesh'"),
    (
        "generate-empty-npy",
        ["generate", "--map", "{tmp}/empty.npy", "--out", "o"],
        "is not a readable .npy file",
    ),
    # simulate
    (
        "simulate-nodes-beyond-16-bit",
        ["simulate", "--m", "1", "--nodes", "65536"],
        "--nodes 65536 is more than a system can count",
    ),
    (
        "simulate-core-nodes-beyond-16-bit",
        ["simulate", "--arch", "core", "--nodes", "65536"],
        "--nodes 65536 is more than a system can count",
    ),
    (
        "simulate-infeasible-budget",
        ["simulate", "--n", "64", "--m", "auto", "--power-budget", "1"],
        "No M from 1 to 64 meets the power budget of 1 W",
    ),
    ("simulate-unknown-simulator", ["simulate", "--sim", "modelsim"], "'modelsim'"),
    ("simulate-n-beyond-core-ids", ["simulate", "--n", "1000", "--m", "1"], "'1000'"),
    ("simulate-hybrid-without-m", ["simulate"], "--arch hybrid needs --m"),
    (
        "simulate-via-axi-core",
        ["simulate", "--arch", "core", "--via-axi"],
        "--via-axi needs a system",
    ),
    (
        "simulate-via-axi-waves",
        ["simulate", "--m", "1", "--via-axi", "--waves"],
        "--waves is not available with --via-axi",
    ),
    # configure
    ("configure-without-out", ["configure", "--map", "map3"], "required: --out"),
    (
        "configure-map-too-large",
        ["configure", "--map", "map3", "--cells", "64", "--out", "{tmp}/run.bin"],
        "Map 'map3' is 128x128 cells, larger than the design's 64x64 grid",
    ),
    ("configure-out-is-folder", ["configure", "--out", "{tmp}/adir"], "is a folder"),
    (
        "configure-n-beyond-free-cells",
        [
            "configure",
            "--map",
            "{tmp}/tiny.npy",
            "--cells",
            "8",
            "--n",
            "20",
            "--out",
            "{tmp}/run.bin",
        ],
        "--n 20 is more cores than map",
    ),
    (
        "configure-nodes-zero",
        ["configure", "--nodes", "0", "--out", "{tmp}/run.bin"],
        "argument --nodes",
    ),
    (
        "configure-unknown-kinematics",
        ["configure", "--kinematics", "boat", "--out", "{tmp}/run.bin"],
        "'boat'",
    ),
    # resources
    (
        "resources-m-beyond-n",
        ["resources", "--arch", "hybrid", "--n", "2", "--m", "3"],
        "--m must be between 0 and --n (2), not 3",
    ),
    ("resources-unknown-kinematics", ["resources", "--kinematics", "boat"], "'boat'"),
    (
        "resources-budget-zero",
        ["resources", "--arch", "hybrid", "--m", "auto", "--power-budget", "0"],
        "'0'",
    ),
    # build
    ("build-unknown-board", ["build", "arty"], "'arty'"),
    (
        "build-arch-core",
        ["build", "zedboard", "--arch", "core", "--out", "o"],
        "--arch core is one core without a roadmap",
    ),
    (
        "build-nodes-beyond-target",
        ["build", "zedboard", "--nodes", "70000", "--out", "o"],
        "--nodes 70000 is more than a system can count",
    ),
    (
        "build-address-unaligned",
        ["build", "zedboard", "--base-address", "0x43C00010", "--out", "o"],
        "'0x43C00010'",
    ),
    (
        "build-address-out-of-range",
        ["build", "zedboard", "--base-address", "0x10000000", "--out", "o"],
        "'0x10000000'",
    ),
    ("build-out-is-file", ["build", "zedboard", "--out", "{tmp}/afile"], "is not a folder"),
    ("build-unknown-vadj", ["build", "zedboard", "--vadj", "5", "--out", "o"], "'5'"),
    # bench core
    ("bench-core-nodes-one", ["bench", "core", "--nodes", "1"], "argument --nodes"),
    ("bench-core-nodes-beyond-tree", ["bench", "core", "--nodes", "70000"], "'70000'"),
    ("bench-core-unknown-map", ["bench", "core", "--map", "nosuch"], "'nosuch'"),
    ("bench-core-n-zero", ["bench", "core", "--n", "0"], "'0'"),
    ("bench-core-cores-zero", ["bench", "core", "--n", "4", "--cores", "0"], "'0'"),
    ("bench-throughput-m-beyond-n", ["bench", "throughput", "--m", "9"], "--m: M must be"),
    ("bench-throughput-m-word", ["bench", "throughput", "--m", "some"], "'some'"),
    ("bench-throughput-n-zero", ["bench", "throughput", "--n", "0"], "'0'"),
    ("bench-throughput-unknown-map", ["bench", "throughput", "--map", "nosuch"], "'nosuch'"),
    (
        "bench-throughput-too-many-cores",
        ["bench", "throughput", "--map", "map1", "--grid", "4", "--n", "64"],
        "more cores than map",
    ),
    (
        "bench-core-cores-beyond-n",
        ["bench", "core", "--n", "4", "--cores", "5"],
        "--cores 5 exceeds --n 4",
    ),
    (
        "bench-core-share-too-small",
        ["bench", "core", "--n", "64", "--nodes", "64"],
        "leaves 1 node per core",
    ),
    ("bench-core-out-is-file", ["bench", "core", "--out", "{tmp}/afile"], "is not a folder"),
    (
        "bench-core-opt-icarus",
        ["bench", "core", "--sim", "icarus", "--opt", "fastest-run"],
        "--opt fastest-run is Verilator's C++ optimisation; --sim icarus has none",
    ),
    ("bench-core-opt-unknown", ["bench", "core", "--opt", "fast-build"], "'fast-build'"),
    (
        "bench-core-max-turn-quad",
        ["bench", "core", "--kinematics", "quadcopter", "--max-turn", "0.2"],
        "--max-turn does not apply to quadcopter",
    ),
    ("bench-core-3d-map-ground-robot", ["bench", "core", "--map", "map2-3d"], "'map2-3d' is 3-D"),
    # bench soak
    ("bench-soak-unknown-network", ["bench", "soak", "--network", "ring"], "'ring'"),
    (
        "bench-soak-network-repeated",
        ["bench", "soak", "--network", "hybrid,hybrid"],
        "argument --network",
    ),
    ("bench-soak-n-one", ["bench", "soak", "--n", "1"], "argument --n"),
    ("bench-soak-n-beyond-core-field", ["bench", "soak", "--n", "64"], "'64'"),
    ("bench-soak-m-zero", ["bench", "soak", "--m", "0"], "argument --m"),
    (
        "bench-soak-m-is-n",
        ["bench", "soak", "--n", "8", "--m", "8"],
        "--m 8 must be between 1 and --n 8 - 1",
    ),
    ("bench-soak-records-zero", ["bench", "soak", "--records", "0"], "argument --records"),
    ("bench-soak-records-beyond-seq", ["bench", "soak", "--records", "200000000"], "'200000000'"),
    (
        "bench-soak-fewer-records-than-cores",
        ["bench", "soak", "--records", "10"],
        "--records 10 is fewer than --n 16",
    ),
    ("bench-soak-stall-256", ["bench", "soak", "--stall", "256"], "argument --stall"),
    ("bench-soak-depth-small", ["bench", "soak", "--depth", "8"], "argument --depth"),
    ("bench-soak-unknown-sim", ["bench", "soak", "--sim", "xsim"], "argument --sim"),
    ("bench-soak-out-is-file", ["bench", "soak", "--out", "{tmp}/afile"], "is not a folder"),
    # bench soak-axi
    (
        "bench-soak-axi-transactions-zero",
        ["bench", "soak-axi", "--transactions", "0"],
        "argument --transactions",
    ),
    (
        "bench-soak-axi-transactions-huge",
        ["bench", "soak-axi", "--transactions", "1000000000"],
        "'1000000000'",
    ),
    ("bench-soak-axi-pause-256", ["bench", "soak-axi", "--pause", "256"], "argument --pause"),
    ("bench-soak-axi-seed-negative", ["bench", "soak-axi", "--seed", "-1"], "argument --seed"),
    ("bench-soak-axi-unknown-sim", ["bench", "soak-axi", "--sim", "xsim"], "argument --sim"),
    (
        "bench-soak-axi-out-is-file",
        ["bench", "soak-axi", "--out", "{tmp}/afile"],
        "is not a folder",
    ),
    # bench ompl
    ("bench-ompl-nodes-one", ["bench", "ompl", "--nodes", "1"], "argument --nodes"),
    ("bench-ompl-unknown-kinematics", ["bench", "ompl", "--kinematics", "boat"], "'boat'"),
    ("bench-ompl-unknown-space", ["bench", "ompl", "--space", "torus"], "'torus'"),
    (
        "bench-ompl-resolution-over-1",
        ["bench", "ompl", "--resolution", "2"],
        "argument --resolution",
    ),
    ("bench-ompl-unknown-map", ["bench", "ompl", "--map", "nosuch"], "'nosuch'"),
    (
        "bench-ompl-empty-npy",
        ["bench", "ompl", "--map", "{tmp}/empty.npy"],
        "is not a readable .npy file",
    ),
    ("bench-ompl-clock-zero", ["bench", "ompl", "--clock-hz", "0"], "argument --clock-hz"),
    # bench sweep
    ("sweep-without-map", ["bench", "sweep", "--out", "res"], "required: --map"),
    ("sweep-unknown-map", ["bench", "sweep", "--map", "nosuch", "--out", "res"], "'nosuch'"),
    (
        "sweep-empty-npy",
        ["bench", "sweep", "--map", "{tmp}/empty.npy", "--out", "res"],
        "is not a readable .npy file",
    ),
    (
        "sweep-3d-map-ground-robot",
        ["bench", "sweep", "--map", "map1-3d", "--out", "res"],
        "'map1-3d' is 3-D",
    ),
    (
        "sweep-unknown-arch",
        ["bench", "sweep", "--map", "map1", "--arch", "hybrid,mesh", "--out", "res"],
        "unknown architecture 'mesh'",
    ),
    (
        "sweep-arch-empty-item",
        ["bench", "sweep", "--map", "map1", "--arch", "hybrid,,combinatorial", "--out", "res"],
        "empty item",
    ),
    ("sweep-n-text", ["bench", "sweep", "--map", "map1", "--n", "4,x", "--out", "res"], "'x'"),
    (
        "sweep-n-empty",
        ["bench", "sweep", "--map", "map1", "--n", "", "--out", "res"],
        "argument --n",
    ),
    (
        "sweep-n-beyond-core-ids",
        ["bench", "sweep", "--map", "map1", "--n", "4,300", "--out", "res"],
        "'300'",
    ),
    (
        "sweep-n-beyond-free-cells",
        ["bench", "sweep", "--map", "{tmp}/tiny.npy", "--n", "20", "--out", "res"],
        "fewer than the 20 cores",
    ),
    (
        "sweep-m-beyond-n",
        ["bench", "sweep", "--map", "map1", "--n", "4,16", "--m", "8", "--out", "res"],
        "--m 8 is larger than --n 4",
    ),
    ("sweep-m-text", ["bench", "sweep", "--map", "map1", "--m", "two", "--out", "res"], "'two'"),
    (
        "sweep-m-repeated",
        ["bench", "sweep", "--map", "map1", "--m", "1,1", "--out", "res"],
        "'1' is repeated",
    ),
    (
        "sweep-unknown-kinematics",
        ["bench", "sweep", "--map", "map1", "--kinematics", "boat", "--out", "res"],
        "'boat'",
    ),
    (
        "sweep-out-is-file",
        ["bench", "sweep", "--map", "map1", "--out", "{tmp}/afile"],
        "is not a folder",
    ),
    (
        "sweep-nodes-beyond-16-bit",
        ["bench", "sweep", "--map", "map1", "--nodes", "65536", "--out", "res"],
        "argument --nodes",
    ),
    (
        "sweep-reps-zero",
        ["bench", "sweep", "--map", "map1", "--reps", "0", "--out", "res"],
        "argument --reps",
    ),
    ("sweep-without-out", ["bench", "sweep", "--map", "map1"], "required: --out"),
    # bench networks
    ("networks-n-zero", ["bench", "networks", "--n", "0,4", "--out", "res"], "'0'"),
    (
        "networks-m-beyond-n",
        ["bench", "networks", "--n", "4", "--m", "5", "--out", "res"],
        "--m 5 is larger than --n 4",
    ),
    ("networks-unknown-map", ["bench", "networks", "--map", "nosuch", "--out", "res"], "'nosuch'"),
    ("networks-jobs-zero", ["bench", "networks", "--jobs", "0", "--out", "res"], "argument --jobs"),
    # bench paper-table
    (
        "paper-table-unknown-map",
        ["bench", "paper-table", "--maps", "map1,nosuch", "--out", "res"],
        "'nosuch'",
    ),
    (
        "paper-table-unknown-kinematics",
        ["bench", "paper-table", "--kinematics", "differential,boat", "--out", "res"],
        "'boat'",
    ),
    (
        "paper-table-empty-maps",
        ["bench", "paper-table", "--maps", ",", "--out", "res"],
        "argument --maps",
    ),
    ("paper-table-n-text", ["bench", "paper-table", "--n", "four", "--out", "res"], "'four'"),
    (
        "paper-table-synth-timeout-zero",
        ["bench", "paper-table", "--synth-timeout", "0", "--out", "res"],
        "argument --synth-timeout",
    ),
]


def _work_started(*args, **kwargs):
    raise AssertionError("work started before the bad input was refused")


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """tmp_path as cwd, with the catalogue's files, and every long step replaced by a
    failure (a case that got past validation fails at once instead of running)."""
    (tmp_path / "afile").write_text("not a folder\n")
    (tmp_path / "adir").mkdir()
    (tmp_path / "empty.npy").write_bytes(b"")
    np.save(tmp_path / "tiny.npy", np.zeros((4, 4), dtype=bool))
    np.save(tmp_path / "tiny3.npy", np.zeros((4, 4, 2), dtype=bool))
    (tmp_path / "data.csv").write_text("arch,n,speedup,power\n")
    monkeypatch.chdir(tmp_path)
    import hybrid_rrt.bench.core
    import hybrid_rrt.bench.ompl_cli
    import hybrid_rrt.bench.soak
    import hybrid_rrt.bench.soak_axi
    import hybrid_rrt.bench.sweep
    import hybrid_rrt.cli.explore
    import hybrid_rrt.cli.generate
    import hybrid_rrt.cli.resources
    import hybrid_rrt.plot
    import hybrid_rrt.sim.system_run
    import hybrid_rrt.zedboard

    for mod, name in (
        (hybrid_rrt.sim.system_run, "system_build"),
        (hybrid_rrt.cli.resources, "synthesize"),
        (hybrid_rrt.cli.generate, "emit_verilog"),
        (hybrid_rrt.cli.explore, "explore"),
        (hybrid_rrt.bench.core, "core_cycles"),
        (hybrid_rrt.bench.sweep, "sweep"),
        (hybrid_rrt.bench.soak, "soak"),
        (hybrid_rrt.bench.soak_axi, "soak_axi"),
        (hybrid_rrt.bench.ompl_cli, "run"),
        (hybrid_rrt.plot, "draw_map"),
        (hybrid_rrt.zedboard, "write_tree"),
    ):
        monkeypatch.setattr(mod, name, _work_started)
    return tmp_path


def _tree(root):
    return sorted(
        os.path.relpath(os.path.join(d, f), root)
        for d, dirs, files in os.walk(root)
        for f in files + dirs
    )


def test_catalogue_is_large_and_covers_every_command():
    assert len(CATALOGUE) >= 60
    assert len({c[0] for c in CATALOGUE}) == len(CATALOGUE)
    commands = {tuple(a[:2]) if a[:1] == ["bench"] else tuple(a[:1]) for _, a, _ in CATALOGUE}
    for name in cli.COMMANDS:
        if name != "bench":
            assert (name,) in commands, name
    for name in ("core", "ompl", "sweep", "networks", "paper-table", "soak", "soak-axi"):
        assert ("bench", name) in commands, name


@pytest.mark.parametrize("argv,message", [pytest.param(a, m, id=i) for i, a, m in CATALOGUE])
def test_bad_input_exits_2_before_any_work(workdir, capsys, argv, message):
    before = _tree(workdir)
    argv = [a.replace("{tmp}", str(workdir)) for a in argv]
    t0 = time.perf_counter()
    code = main(argv)
    seconds = time.perf_counter() - t0
    out, err = capsys.readouterr()
    assert code == 2, (out, err)
    assert out == ""
    assert err.startswith("hybrid-rrt: error: ") and err.endswith("\n")
    assert err.count("\n") == 1 and "Traceback" not in err
    assert message in err, err
    assert _tree(workdir) == before  # no output folder, no file
    assert seconds < 10


def test_sweep_refuses_a_bad_spec_among_good_ones(workdir, capsys):
    """Every run spec is checked before the first one runs: the bad map is the second."""
    code = main(
        [
            "bench",
            "paper-table",
            "--maps",
            "map1,{}".format(workdir / "empty.npy"),
            "--kinematics",
            "differential",
            "--n",
            "4",
            "--out",
            "res",
        ]
    )
    assert code == 2 and "is not a readable .npy file" in capsys.readouterr().err
    assert not (workdir / "res").exists()


def test_sweep_keeps_hybrid_m_0_and_n(monkeypatch, tmp_path):
    """M = 0 and M = N are valid hybrids: they are run, not dropped."""
    seen = {}

    def fake_sweep(specs, out, **kw):
        seen["specs"] = specs
        raise KeyboardInterrupt

    import hybrid_rrt.bench.sweep

    monkeypatch.setattr(hybrid_rrt.bench.sweep, "sweep", fake_sweep)
    assert (
        main(
            [
                "bench",
                "sweep",
                "--map",
                "map1",
                "--arch",
                "hybrid",
                "--n",
                "4",
                "--m",
                "0,4,auto",
                "--out",
                str(tmp_path / "res"),
            ]
        )
        == 130
    )
    ms = [s.m for s in seen["specs"] if s.arch == "hybrid"]
    assert ms == [0, 4, "auto"]


def test_limits_match_the_design():
    """MAX_CORES is where core ids stop, MAX_SYSTEM_NODES the system's target width."""
    import dataclasses
    from hybrid_rrt.gateware.system import RrtSystem
    from hybrid_rrt.scenario import Scenario

    plan = Scenario(n=1, nodes=20).plan()
    cfg = plan.configs[0]
    dataclasses.replace(cfg, core_id=common.MAX_CORES - 1)
    with pytest.raises(ValueError, match="Core id"):
        dataclasses.replace(cfg, core_id=common.MAX_CORES)
    system = RrtSystem(plan, arch="hierarchical")
    from amaranth.hdl import Shape

    width = Shape.cast(system.signature.members["target"].shape).width
    assert common.MAX_SYSTEM_NODES == (1 << width) - 1
    assert Shape.cast(system.signature.members["count"].shape).width == width


def test_progress_lines_go_to_stderr(capsys):
    with common.progress("synthesising rrt_hybrid with Yosys (this takes minutes)"):
        print('{"ok": 1}')
    out, err = capsys.readouterr()
    assert out == '{"ok": 1}\n'
    lines = err.splitlines()
    assert lines[0] == "hybrid-rrt: synthesising rrt_hybrid with Yosys (this takes minutes)..."
    assert lines[1].startswith("hybrid-rrt: done in ") and lines[1].endswith(" s")
    assert len(lines) == 2


def test_yosys_progress_only_when_yosys_runs(tmp_path, monkeypatch, capsys):
    from hybrid_rrt import synth

    monkeypatch.setenv("HYBRID_RRT_SYNTH_CACHE", str(tmp_path))
    calls = []

    def fake_yosys(text, top, script, timeout):
        calls.append(top)
        return synth.Resources(lut=7)

    monkeypatch.setattr(synth, "_run_yosys", fake_yosys)
    r = synth.synthesize_verilog("module t(); endmodule\n", "t", progress=common.progress)
    assert r.lut == 7 and calls == ["t"]
    err = capsys.readouterr().err
    assert "hybrid-rrt: synthesising t with Yosys (this takes minutes)...\n" in err
    assert "hybrid-rrt: done in " in err
    r = synth.synthesize_verilog("module t(); endmodule\n", "t", progress=common.progress)
    assert r.lut == 7 and calls == ["t"]  # cached: no Yosys, no progress
    assert capsys.readouterr().err == ""


def test_simulate_json_stays_clean_with_progress(monkeypatch, capsys):
    """simulate --json: progress lines on stderr around the build and the run, one JSON
    object on stdout (the build and run are stand-ins; the real run is in
    test_cli_designs.py)."""
    import hybrid_rrt.sim.system_run as s
    from types import SimpleNamespace

    class System:
        record_widths = {"index_bits": 8, "core_bits": 2, "coord_bits": 15}
        comb_cores = (0,)
        search = "scan"
        cordic_share = 16

    monkeypatch.setattr(
        s, "system_build", lambda plan, arch, **kw: (SimpleNamespace(directory=None), System())
    )
    monkeypatch.setattr(
        s,
        "run",
        lambda b, tb, **kw: SimpleNamespace(
            output={"cycles": 100, "nodes": 30, "nodes_per_core": [10, 10, 5, 5]},
            log="x.log",
            directory=None,
        ),
    )
    assert (
        main(["simulate", "--arch", "hybrid", "--n", "4", "--m", "1", "--nodes", "30", "--json"])
        == 0
    )
    out, err = capsys.readouterr()
    assert json.loads(out)["cycles"] == 100 and out.count("\n") == 1
    lines = err.splitlines()
    assert lines[0].startswith("hybrid-rrt: building the hybrid system (N=4) in Verilator")
    assert lines[1].startswith("hybrid-rrt: done in ")
    assert lines[2] == "hybrid-rrt: simulating the hybrid system (N=4) to 30 roadmap nodes..."
    assert lines[3].startswith("hybrid-rrt: done in ") and len(lines) == 4


@pytest.mark.parametrize("given,written", [("pic", "pic.png"), ("pic.svg", "pic.svg")])
def test_maps_out_prints_the_file_it_writes(tmp_path, monkeypatch, capsys, given, written):
    monkeypatch.chdir(tmp_path)
    assert main(["maps", "--show", "map2", "--out", given, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["picture"] == written
    assert sorted(os.listdir(tmp_path)) == [written]
    assert main(["maps", "--show", "map2", "--out", given]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"picture: {written}"


def _parsers(parser, path=("hybrid-rrt",)):
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _parsers(sub, path + (name,))


def test_every_option_and_command_has_help():
    missing = []
    count = 0
    for path, parser in _parsers(cli.build_parser()):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                helped = {a.dest for a in action._choices_actions if a.help}
                missing += [" ".join(path + (n,)) for n in action.choices if n not in helped]
                continue
            count += 1
            if not action.help or action.help == argparse.SUPPRESS:
                missing.append(
                    " ".join(path) + " " + "/".join(action.option_strings or [action.dest])
                )
    assert count > 150
    assert missing == []


def test_top_level_help_lists_every_bench_command(capsys):
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.strip().startswith("bench"))
    bench = lines[at]  # argparse wraps it: add the continuation lines
    for line in lines[at + 1 :]:
        if not line.startswith(" " * 10):
            break
        bench += " " + line.strip()
    for name in ("core", "ompl", "sweep", "networks", "paper-table", "soak", "soak-axi"):
        assert name in bench, name
    for name in cli.COMMANDS:
        assert f"    {name}" in text


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--n", "2", "--m", "1", "--nodes", "20"],
        ["simulate", "--sim", "icarus", "--m", "1", "--nodes", "20"],
        ["bench", "core", "--nodes", "20"],
        ["bench", "soak", "--records", "100"],
        [
            "bench",
            "sweep",
            "--map",
            "map1",
            "--n",
            "4",
            "--reps",
            "1",
            "--nodes",
            "20",
            "--out",
            "OUT",
        ],
        ["bench", "networks", "--n", "4", "--reps", "1", "--nodes", "20", "--out", "OUT"],
        ["bench", "paper-table", "--n", "4", "--reps", "1", "--nodes", "20", "--out", "OUT"],
    ],
)
def test_a_missing_simulator_is_bad_input_before_any_work(monkeypatch, capsys, tmp_path, argv):
    """No simulator: one error line naming it and why, exit 2, and nothing built, run or
    written (a sweep's folder stays empty)."""
    import hybrid_rrt.bench.core as bench_core
    import hybrid_rrt.bench.soak as bench_soak
    import hybrid_rrt.bench.sweep as bench_sweep
    import hybrid_rrt.sim.system_run as s
    from hybrid_rrt import sim

    def no_work(*args, **kwargs):
        raise AssertionError("work started")

    monkeypatch.setattr(sim, "available", lambda name: (False, f"{name} is not installed"))
    monkeypatch.setattr(s, "system_build", no_work)
    monkeypatch.setattr(bench_core, "core_cycles", no_work)
    monkeypatch.setattr(bench_soak, "soak", no_work)
    monkeypatch.setattr(bench_sweep, "run_batch", no_work)
    out = tmp_path / "out"
    argv = [str(out) if a == "OUT" else a for a in argv]
    assert main(argv) == 2
    simulator = argv[argv.index("--sim") + 1] if "--sim" in argv else "verilator"
    what = f"the sweep's simulator {simulator}" if "--out" in argv else f"--sim {simulator}"
    assert capsys.readouterr().err == (
        f"hybrid-rrt: error: {what} cannot run here: {simulator} is not installed\n"
    )
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.parametrize(
    "argv, target",
    [
        (["bench", "soak", "--records", "100"], "hybrid_rrt.bench.soak.soak"),
        (["bench", "soak-axi", "--transactions", "10"], "hybrid_rrt.bench.soak_axi.soak_axi"),
    ],
)
def test_a_failed_simulation_is_one_line_and_exit_1(monkeypatch, capsys, argv, target):
    """A testbench that fails (a watchdog, an assertion: sim.runner.SimulationFailed) is a
    failed run, not bad input and not a traceback: one line naming the log, exit 1."""
    import importlib

    from hybrid_rrt import sim
    from hybrid_rrt.sim.runner import SimulationFailed

    def failing(*args, **kwargs):
        raise SimulationFailed("cocotb run of tb_soak failed; log /tmp/x/sim.log\nmore")

    module, name = target.rsplit(".", 1)
    monkeypatch.setattr(importlib.import_module(module), name, failing)
    monkeypatch.setattr(sim, "available", lambda name: (True, ""))
    assert main(argv) == 1
    assert capsys.readouterr().err.splitlines()[-1] == (
        "hybrid-rrt: simulation failed: cocotb run of tb_soak failed; log /tmp/x/sim.log"
    )


@pytest.mark.parametrize("error", ["RuntimeError", "ShareError"])
def test_other_runtime_errors_are_not_swallowed(monkeypatch, error):
    """An internal failure during the work is a traceback, not bad input (exit 2): a plain
    RuntimeError, and sim.share's refusal of the tools' own Verilog (once a ValueError)."""
    import hybrid_rrt.bench.soak as bench_soak
    from hybrid_rrt import sim
    from hybrid_rrt.sim.share import ShareError

    kind = {"RuntimeError": RuntimeError, "ShareError": ShareError}[error]

    def broken(*args, **kwargs):
        raise kind("a defect")

    monkeypatch.setattr(bench_soak, "soak", broken)
    monkeypatch.setattr(sim, "available", lambda name: (True, ""))
    with pytest.raises(kind, match="^a defect$"):
        main(["bench", "soak", "--records", "100"])
