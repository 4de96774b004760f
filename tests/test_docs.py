"""The Sphinx site builds from docs/ with warnings as errors, as CI builds it."""

import subprocess
import sys
from pathlib import Path

import pytest

from hybrid_rrt.cli import COMMANDS

ROOT = Path(__file__).resolve().parent.parent


def _sphinx(src, out):
    pytest.importorskip("sphinx")
    pytest.importorskip("myst_parser")
    pytest.importorskip("furo")
    return subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "-b", "html", str(src), str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_docs_build_without_warnings(tmp_path):
    """``python -m sphinx -W -b html docs OUT``: the guide, the command line rendered from the
    parsers and the autodoc API reference of the public components."""
    out = _sphinx(ROOT / "docs", tmp_path / "html")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    html = tmp_path / "html"
    cli = (html / "cli.html").read_text()
    for name in COMMANDS:
        assert f"hybrid-rrt {name}" in cli, name
    api = {
        p: (html / "api" / f"{p}.html").read_text()
        for p in ("gateware", "model", "maps", "planning", "sim")
    }
    assert 'id="hybrid_rrt.gateware.system.RrtSystem"' in api["gateware"]
    assert 'id="hybrid_rrt.model.core.RrtCore"' in api["model"]
    assert 'id="hybrid_rrt.maps.grid.OccupancyGrid"' in api["maps"]
    assert 'id="hybrid_rrt.planning.solver.solve_m"' in api["planning"]
    assert 'id="hybrid_rrt.sim.runner.run"' in api["sim"]


def test_docs_build_fails_on_a_warning(tmp_path):
    """The same command on a page with a dangling toctree entry fails: -W makes a warning an
    error, so the build above is clean, not lenient."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "conf.py").write_text('extensions = ["myst_parser"]\n')
    (src / "index.md").write_text("# Title\n\n```{toctree}\nno_such_page\n```\n")
    out = _sphinx(src, tmp_path / "html")
    assert out.returncode != 0
    assert "no_such_page" in out.stdout + out.stderr
