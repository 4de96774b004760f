"""The maps and explore commands: output, JSON, pictures and exit codes."""

import json

import pytest

from hybrid_rrt.cli import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_maps_lists_builtins(capsys):
    out = _json(capsys, ["maps", "--json"])
    names = [m["name"] for m in out["maps"]]
    assert names == ["map1", "map1-3d", "map2", "map2-3d", "map3", "map3-3d"]
    assert all(m["ramb18"] == 1 for m in out["maps"] if m["dims"] == 2)
    assert main(["maps"]) == 0
    assert "narrow passages" in capsys.readouterr().out


def test_maps_show_draws_a_png(tmp_path, capsys):
    out = _json(capsys, ["maps", "--show", "map2", "--out", str(tmp_path / "m.png"), "--json"])
    data = (tmp_path / "m.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000
    assert out["shape"] == [128, 128] and out["bram"]["ramb18"] == 1


def test_explore_json_and_plot(tmp_path, capsys):
    out = _json(
        capsys,
        [
            "explore",
            "--map",
            "map1",
            "--kinematics",
            "differential",
            "--n",
            "4",
            "--nodes",
            "300",
            "--seed",
            "1",
            "--json",
            "--plot",
            str(tmp_path / "r.png"),
        ],
    )
    assert out["nodes"] == 300 and sum(out["nodes_per_core"]) == 300
    assert len(out["nodes_per_core"]) == 4 and min(out["nodes_per_core"]) > 1
    assert out["samples"] >= 296 and out["rejections"] == out["samples"] - 296
    assert out["memory_reads"]["node"] > 0 and out["memory_reads"]["map"] > 0
    assert (tmp_path / "r.png").stat().st_size > 5000
    again = _json(capsys, ["explore", "--n", "4", "--nodes", "300", "--seed", "1", "--json"])
    assert again["nodes_per_core"] == out["nodes_per_core"]


def test_explore_aerial_uses_the_3d_map(capsys):
    out = _json(
        capsys, ["explore", "--kinematics", "quadcopter", "--n", "2", "--nodes", "80", "--json"]
    )
    assert out["map"] == "map1-3d" and out["nodes"] == 80


@pytest.mark.parametrize(
    "argv,message",
    [
        (["explore", "--map", "nosuch"], "is neither a built-in map"),
        (["explore", "--n", "0"], "argument --n: expected a positive integer, not '0'"),
        (
            ["explore", "--kinematics", "quadcopter", "--max-turn", "0.3"],
            "--max-turn does not apply to quadcopter kinematics",
        ),
        (["explore", "--step", "-1"], "Step must be between 0.00390625 and 63.9961"),
        (["explore", "--map", "map1-3d"], "Map 'map1-3d' is 3-D, but a 2-D map is needed"),
        (["maps", "--out", "x.png"], "--out needs --show MAP"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err
