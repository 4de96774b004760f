"""Static checks CI runs through pytest: the import layers (import-linter), ruff check,
ruff format --check and mypy.

Each takes seconds. The layer test also runs a contract this code base must break, so a
linter that analysed nothing (a wrong root package, an empty graph) cannot pass unnoticed.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hybrid_rrt.sim import unavailable

ROOT = Path(__file__).resolve().parent.parent


def _tool(name):
    path = shutil.which(name) or shutil.which(name, path=str(Path(sys.executable).parent))
    if path is None:
        unavailable(name, f"{name} is not installed (pip install -e '.[lint]')")
    return path


def _run(*argv, cwd=ROOT):
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=300, check=False)


def test_import_layers():
    """pyproject.toml's [tool.importlinter] contracts hold (fixed point and maps < model <
    gateware < sim < bench < cli, and the others)."""
    out = _run(_tool("lint-imports"), "--no-logo", "--no-cache")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "0 broken" in out.stdout


def test_import_layers_catch_a_broken_contract(tmp_path):
    """The same tool on a contract that is false here (cli below checks: every command
    imports the argument checks) reports it broken, naming an import."""
    cfg = tmp_path / "contracts.toml"
    cfg.write_text(
        '[tool.importlinter]\nroot_package = "hybrid_rrt"\n\n'
        '[[tool.importlinter.contracts]]\nname = "upside down"\ntype = "layers"\n'
        'containers = ["hybrid_rrt"]\nlayers = ["checks", "cli"]\n'
    )
    out = _run(_tool("lint-imports"), "--no-logo", "--no-cache", str(cfg))
    assert out.returncode == 1, out.stdout + out.stderr
    assert "hybrid_rrt.cli is not allowed to import hybrid_rrt.checks" in out.stdout


def test_ruff_check():
    """ruff check with pyproject.toml's [tool.ruff] configuration finds nothing in the code,
    the tests, the board files, the Sphinx configuration and the benchmark scripts."""
    out = _run(_tool("ruff"), "check", "--no-cache", "src", "tests", "boards", "docs", "bench")
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("rule", ["F401"])
def test_ruff_reports_a_finding(tmp_path, rule):
    """ruff with the project's configuration does flag a violation (an unused import), so the
    clean check above is not clean because nothing was checked."""
    bad = tmp_path / "bad.py"
    bad.write_text("import os\n")
    out = _run(
        _tool("ruff"), "check", "--no-cache", "--config", str(ROOT / "pyproject.toml"), str(bad)
    )
    assert out.returncode == 1 and rule in out.stdout, out.stdout + out.stderr


def test_ruff_format_check():
    """The code is as ``ruff format`` (pyproject.toml's [tool.ruff.format]) writes it."""
    out = _run(
        _tool("ruff"), "format", "--check", "--no-cache", "src", "tests", "boards", "docs", "bench"
    )
    assert out.returncode == 0, out.stdout + out.stderr


def test_ruff_format_check_reports_a_difference(tmp_path):
    """... and the check does fail on code it would reformat."""
    bad = tmp_path / "bad.py"
    bad.write_text("x = [1,2,\n  3]\n")
    out = _run(
        _tool("ruff"),
        "format",
        "--check",
        "--no-cache",
        "--config",
        str(ROOT / "pyproject.toml"),
        str(bad),
    )
    assert out.returncode == 1 and "bad.py" in out.stdout, out.stdout + out.stderr


def test_mypy():
    """mypy with pyproject.toml's [tool.mypy] configuration (the package, annotated functions,
    untyped dependencies skipped) finds nothing."""
    out = _run(_tool("mypy"), "--no-incremental")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Success: no issues found" in out.stdout


def test_mypy_reports_an_error(tmp_path):
    """... and the same configuration does report a wrong type, so the clean run above checked
    something."""
    bad = tmp_path / "bad.py"
    bad.write_text('def f(n: int) -> int:\n    return n\n\n\nf("one")\n')
    out = _run(
        _tool("mypy"),
        "--no-incremental",
        "--config-file",
        str(ROOT / "pyproject.toml"),
        str(bad),
    )
    assert out.returncode == 1 and "arg-type" in out.stdout, out.stdout + out.stderr
