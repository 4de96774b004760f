"""A wheel install does what an editable one does: the wheel holds every package and data file
of the checkout (``boards/`` as :mod:`hybrid_rrt.boards`), and installed from it into a fresh
venv, outside the checkout, the README's main job writes the committed hdl/zedboard tree (which
tests/test_hdl_regen.py shows is the editable install's build).

The wheel is built without build isolation (no network: the running environment's setuptools,
from the ``test`` extra) and installed with ``--no-deps --no-index``; the venv sees the running
environment's dependencies through a ``.pth`` file listing its site-packages (their ``.pth``
files, such as an editable install's hook, are not run), so ``hybrid_rrt`` itself comes from
the wheel, which the test checks.
"""

import os
import re
import shutil
import subprocess
import sys
import sysconfig
import textwrap
import venv
import zipfile
from pathlib import Path

import pytest

from conftest import REPO
from hybrid_rrt import __version__, sim
from test_hdl_regen import compare_with_hdl

pytestmark = pytest.mark.slow

# Where each package's files come from in the checkout (pyproject.toml's package-dir).
BUILD_INPUTS = ("pyproject.toml", "README.md", "LICENSE", "src", "boards")
SOURCES = {"hybrid_rrt": REPO / "src" / "hybrid_rrt", "hybrid_rrt/boards": REPO / "boards"}


def _run(cmd, **kw):
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert done.returncode == 0, (
        f"{' '.join(map(str, cmd))} exited {done.returncode}\n{done.stdout}\n{done.stderr}"
    )
    return done


def _files(folder):
    """The files of ``folder``: the tracked ones (``git ls-files``: a file someone is still
    writing is not part of the project yet), or all of them without git; no bytecode."""
    try:
        listed = subprocess.run(
            ["git", "ls-files", "-z", "."], cwd=folder, check=True, capture_output=True, text=True
        ).stdout.split("\0")
        files = [folder / name for name in listed if name and (folder / name).is_file()]
    except (OSError, subprocess.CalledProcessError):
        files = [p for p in folder.rglob("*") if p.is_file()]
    return [p for p in files if "__pycache__" not in p.parts and p.suffix != ".pyc"]


def _checkout_files():
    """The files the wheel must hold, as paths inside it."""
    want = set()
    for prefix, folder in SOURCES.items():
        for path in _files(folder):
            rel = path.relative_to(folder)
            if prefix == "hybrid_rrt" and rel.parts[0] == "boards":
                continue
            want.add(f"{prefix}/{rel.as_posix()}")
    return want


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    try:
        import setuptools
    except ImportError:
        sim.unavailable("setuptools", "not installed (pip install -e '.[test]')")
    if int(setuptools.__version__.split(".")[0]) < 77:
        sim.unavailable(
            "setuptools>=77",
            f"setuptools {setuptools.__version__} is installed (pip install -e '.[test]')",
        )
    # Built from a copy of what the build reads, so that setuptools' build/ and egg-info never
    # land in the checkout (where build/zedboard is the main job's output).
    source = tmp_path_factory.mktemp("source")
    for name in BUILD_INPUTS:
        for path in _files(REPO / name) if (REPO / name).is_dir() else [REPO / name]:
            copy = source / path.relative_to(REPO)
            copy.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, copy)
    out = tmp_path_factory.mktemp("wheel")
    _run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "--wheel-dir",
            str(out),
            str(source),
        ],
        cwd=out,
    )
    (path,) = out.glob("hybrid_rrt-*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """``(python, bin folder, environment)`` of a fresh venv with the wheel installed."""
    root = tmp_path_factory.mktemp("venv")
    try:
        venv.EnvBuilder(with_pip=True).create(root)
    except (OSError, subprocess.CalledProcessError) as err:
        sim.unavailable("venv with pip", str(err))
    bindir = root / ("Scripts" if os.name == "nt" else "bin")
    python = bindir / ("python.exe" if os.name == "nt" else "python")
    purelib = Path(
        _run(
            [python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"]
        ).stdout.strip()
    )
    outer = {sysconfig.get_path("purelib"), sysconfig.get_path("platlib")}
    outer |= {p for p in sys.path if Path(p).name in ("site-packages", "dist-packages")}
    outer = sorted(p for p in outer if Path(p).is_dir() and Path(p) != purelib)
    (purelib / "zz_outer_environment.pth").write_text("".join(p + "\n" for p in outer))
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "VIRTUAL_ENV")
    }
    env["PATH"] = str(bindir) + os.pathsep + env.get("PATH", "")
    env["VIRTUAL_ENV"] = str(root)
    _run([python, "-m", "pip", "install", "--no-deps", "--no-index", str(wheel)], env=env)
    return python, bindir, env


def test_wheel_holds_every_package_and_data_file(wheel):
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
    info = f"hybrid_rrt-{__version__}.dist-info"
    assert f"{info}/licenses/LICENSE" in names
    assert (REPO / "LICENSE").read_bytes() == zipfile.ZipFile(wheel).read(
        f"{info}/licenses/LICENSE"
    )
    shipped = {n for n in names if not n.startswith(info)}
    want = _checkout_files()
    assert not want - shipped, (
        "missing from the wheel (a new package goes into "
        "pyproject.toml's packages, a data file into package-data): "
        f"{sorted(want - shipped)}"
    )
    assert not shipped - want, f"in the wheel but not in the checkout: {sorted(shipped - want)}"


def test_main_job_from_the_wheel_writes_the_committed_tree(installed, tmp_path):
    python, bindir, env = installed
    where = _run(
        [
            python,
            "-c",
            "import hybrid_rrt, hybrid_rrt.boards as b; "
            "print(hybrid_rrt.__file__); print(b.__file__); print(hybrid_rrt.__version__)",
        ],
        cwd=tmp_path,
        env=env,
    ).stdout.split()
    venv_root = bindir.parent.resolve()
    for path in where[:2]:
        assert Path(path).resolve().is_relative_to(venv_root), (
            f"{path} is not from the wheel installed in {venv_root}"
        )
    assert where[2] == __version__

    # The README's main job, by the console script the wheel installed, outside the checkout.
    cli = shutil.which("hybrid-rrt", path=str(bindir))
    assert cli is not None and Path(cli).resolve().is_relative_to(venv_root)
    # Another process, working directory and hash seed than tests/test_hdl_regen.py's build:
    # the same bytes as hdl/zedboard, which that test shows is the editable install's build.
    job = subprocess.run(
        [cli, "build", "zedboard", "--out", "build/zedboard"],
        cwd=tmp_path,
        env=dict(env, PYTHONHASHSEED="12345"),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert job.returncode == 0, f"{job.stdout}\n{job.stderr}"
    assert "build it with build/zedboard/build.sh" in job.stdout
    compare_with_hdl(tmp_path / "build" / "zedboard")
    assert os.access(tmp_path / "build" / "zedboard" / "build.sh", os.X_OK)


def test_library_from_the_wheel(installed, tmp_path):
    """The README's library example and every public name, imported from the wheel."""
    python, bindir, env = installed
    text = (REPO / "README.md").read_text()
    (example,) = [
        b for b in re.findall(r"```python\n(.*?)```", text, flags=re.S) if "RrtSystem" in b
    ]
    probe = example + textwrap.dedent("""
        import hybrid_rrt
        for name in hybrid_rrt.__all__:
            getattr(hybrid_rrt, name)
        assert hybrid_rrt.builtin_map("map2-3d").shape == (64, 64, 8)
        print(hybrid_rrt.__file__)
        """)
    (tmp_path / "example.py").write_text(probe)
    done = _run([python, "example.py"], cwd=tmp_path, env=env)
    assert Path(done.stdout.split()[-1]).resolve().is_relative_to(bindir.parent.resolve())


@pytest.mark.parametrize(
    "args, expect",
    [
        (["maps"], "map3-3d"),  # the built-in maps' data
        (["maps", "--show", "map2", "--out", "m.png"], "picture: m.png"),
        (["explore", "--n", "2", "--nodes", "100", "--plot", "e.png"], "100 of 100 nodes"),
        (["generate", "--n", "2", "--nodes", "50", "--out", "g"], "manifest g/rrt_core.json"),
    ],
)
def test_commands_from_the_wheel(installed, tmp_path, args, expect):
    python, bindir, env = installed
    done = _run([bindir / "hybrid-rrt", *args], cwd=tmp_path, env=env)
    assert expect in done.stdout


def test_bad_input_from_the_wheel_is_one_error_line(installed, tmp_path):
    python, bindir, env = installed
    done = subprocess.run(
        [bindir / "hybrid-rrt", "build", "zedboard", "--n", "0"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hybrid-rrt: error: "), done.stderr
