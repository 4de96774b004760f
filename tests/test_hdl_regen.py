"""hdl/zedboard/ is exactly what ``hybrid-rrt build zedboard`` (no design options) writes."""

import os
import subprocess
import sys
from pathlib import Path

from hybrid_rrt.cli import main
from hybrid_rrt.zedboard import TREE_FILES, default_design

HDL = Path(__file__).resolve().parents[1] / "hdl" / "zedboard"
REGENERATE = "regenerate it with: hybrid-rrt build zedboard --out hdl/zedboard"


def _compare(tree):
    names = sorted(p.name for p in HDL.iterdir())
    assert names == sorted(p.name for p in tree.iterdir()), (
        f"hdl/zedboard's files differ; {REGENERATE}"
    )
    for name in names:
        assert (HDL / name).read_bytes() == (tree / name).read_bytes(), (
            f"hdl/zedboard/{name} differs from a fresh build; {REGENERATE}"
        )


def test_hdl_tree_is_the_default_build(tmp_path, capsys):
    assert sorted(p.name for p in HDL.iterdir()) == sorted(name for name, _ in TREE_FILES)
    out = tmp_path / "zedboard"
    assert main(["build", "zedboard", "--out", str(out)]) == 0
    capsys.readouterr()
    _compare(out)
    assert os.access(HDL / "build.sh", os.X_OK)


def test_hdl_tree_regenerates_in_another_process(tmp_path):
    """Another interpreter, another hash seed, another working directory: the same bytes."""
    out = tmp_path / "again"
    env = dict(os.environ, PYTHONHASHSEED="12345")
    subprocess.run(
        [sys.executable, "-m", "hybrid_rrt.cli", "build", "zedboard", "--out", str(out)],
        check=True,
        cwd=tmp_path,
        env=env,
        capture_output=True,
    )
    _compare(out)


def test_default_design_is_the_readme_main_job():
    design = default_design()
    sc = design.scenario
    assert (sc.map, sc.kinematics, sc.n, sc.nodes, sc.seed) == ("map1", "differential", 4, 1000, 1)
    assert (design.arch, design.m) == ("hybrid", 1)
    assert "hybrid N=4, M=1, differential on map1, 1000 nodes" in (HDL / "README.md").read_text()
