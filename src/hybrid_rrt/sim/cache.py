"""Simulation builds, cached by content: one directory per (top, simulator, hash of the Verilog
and the options) under :func:`~hybrid_rrt.sim.env.build_root`, reused until the Verilog changes,
guarded by a file lock so parallel processes never build the same one twice.

Amaranth's Verilog trips Verilator lint warnings that are fatal by default, so builds pass
``-Wno-fatal``; Icarus builds use a 1 ns / 1 ps timescale and get :func:`~.verilog.fix_time0`.
Verilator builds without waveforms compile the copies of a module (a system's cores) once:
:func:`~.share.share_modules` and ``--hierarchical``. Memory contents (read by ``$readmemh``
when a model starts) and hierarchical blocks go to the shared folders ``data`` and ``blocks``
of the build root, under names of their content, so the same block is the same C++ in every
build (a ccache hit): clear the build root as a whole, not those folders alone.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from ..util import file_lock, write_atomic
from .env import (
    SimulatorMissing,
    _clang,
    _sim_env,
    _verilator_root,
    available,
    build_root,
    usage,
)
from .runner import SimulationFailed
from . import share as _share
from .share import HIER_BLOCK, share_modules, split_blocks
from .verilog import compact_inits, fix_time0

__all__ = ["Build", "build", "TIMESCALE", "OPT_LEVELS"]

TIMESCALE = ("1ns", "1ps")


@dataclass(frozen=True)
class Build:
    """A compiled simulation model."""

    sim: str
    toplevel: str
    directory: Path
    sources: tuple
    waves: bool


def _runner(sim):
    """cocotb's runner for ``sim``; for Verilator one that makes only the top's ports public.

    cocotb's Verilator runner always passes ``--public-flat-rw``, which makes every internal
    signal public and keeps Verilator from inlining and removing logic: a 64-core system then
    simulates at about 200 cycles per second. The testbenches touch top-level ports only, so
    ``--public-depth 1`` is enough.
    """
    from cocotb_tools.runner import Verilator, get_runner

    if sim != "verilator":
        return get_runner(sim)

    class PortsOnlyVerilator(Verilator):
        def _build_command(self):
            cmds = super()._build_command()
            first = [a for a in cmds[0] if a != "--public-flat-rw"]
            at = first.index("--vpi") + 1
            cmds[0] = first[:at] + ["--public-depth", "1"] + first[at:]
            return cmds

    return PortsOnlyVerilator()


def _toolchain(sim):
    """Where the libraries a ``sim`` model binds to live, and their versions: part of the key.

    A Verilator model is an executable linked (by rpath) to cocotb's ``libcocotbvpi_verilator.so``
    in the environment that built it, and it is compiled against that Verilator's runtime; a
    model built in one virtual environment does not load once that environment is gone. The
    build cache is shared between environments (``~/.cache``), so a model is reused only by the
    same cocotb and Verilator installation.
    """
    import cocotb
    import cocotb_tools.config

    key = [cocotb.__version__, str(Path(cocotb_tools.config.libs_dir).resolve())]
    if sim == "verilator":
        key.append(str(_verilator_root()))
    return key


#: Verilator's C++ optimisation for each ``opt`` of :func:`build` (make variables added to
#: ``MAKEFLAGS``; ``None`` leaves the makefile's own ``-Os``). Measured on one differential core
#: growing 10,000 nodes (530,166 cycles, ``bench core``, the other core busy, ccache off):
#: ``fast-run`` builds in 79 s and simulates 221,000 cycles/s (227,000 to 289,000 over other
#: runs), ``fastest-run`` builds in 83 s and simulates 460,000 (400,000 to 475,000);
#: ``fast-build`` builds about 2.5x quicker than ``fast-run`` and runs about 2x slower. Icarus
#: ignores it.
OPT_LEVELS: dict[str, str | None] = {
    "fast-build": "OPT_FAST=-O0 OPT_SLOW=-O0 OPT_GLOBAL=-O0",
    "fast-run": None,
    "fastest-run": "OPT_FAST=-O3 OPT_GLOBAL=-O3",
}


def _build_args(sim, timing=False):
    if sim == "verilator":
        return (["--timing"] if timing else []) + [
            "-Wno-fatal",
            "-Wno-lint",
            "-Wno-style",
            "-O3",
            "--x-assign",
            "fast",
            "--x-initial",
            "fast",
        ]
    return []


@functools.cache
def _share_digest():
    """The rewrite's own source, so a changed :mod:`~.share` builds again (the Verilog it is
    given may be the same)."""
    return hashlib.sha256(Path(_share.__file__).read_bytes()).hexdigest()[:16]


def _coroutine_flags():
    """The C++ flag that turns on coroutines, which Verilator's ``--timing`` runtime needs.

    The PyPI Verilator was configured on another machine, so its ``verilated.mk`` leaves
    ``CFG_CXXFLAGS_COROUTINES`` empty. GCC (10 and later) gets ``-fcoroutines``, Clang
    ``-std=c++20``.
    """
    return "-std=c++20" if _clang() else "-fcoroutines"


def build(
    verilog_text: str,
    toplevel: str,
    *,
    sim: str,
    waves: bool = False,
    extra_sources: Iterable[str | os.PathLike] = (),
    tag: str = "",
    time0_fix: bool = True,
    opt: str = "fast-build",
    timing: bool = False,
    share: bool | None = None,
) -> Build:
    """Compile ``verilog_text`` (module ``toplevel``) for ``sim``, cached by content.

    ``extra_sources`` are Verilog file paths added to the build (their contents are hashed).
    For Icarus the text goes through :func:`fix_time0` unless ``time0_fix`` is false. Memory
    initialisers become ``$readmemh`` files (:func:`compact_inits`). ``opt`` picks Verilator's
    C++ optimisation (:data:`OPT_LEVELS`): ``"fast-build"`` (-O0: tests), ``"fast-run"`` (the
    makefile's -Os: benchmarks) or ``"fastest-run"`` (-O3: about the same build time for about
    1.6 to 2x the simulation speed, for a design that runs long). ``timing``: the Verilog has delay
    controls (a :func:`~.verilog.free_running` clock), so Verilator builds with ``--timing``
    (and C++ coroutines); Icarus needs nothing. ``share`` (default: Verilator builds without
    ``waves``) makes the copies of each module one module (:func:`~.share.share_modules`), so
    Verilator compiles a system's core once instead of N times; waveforms keep the original
    modules and names. Returns a :class:`Build`.
    """
    if share is None:
        share = sim == "verilator" and not waves
    if opt not in OPT_LEVELS:
        raise ValueError(f"Optimisation must be one of {', '.join(OPT_LEVELS)}, not {opt!r}")
    usage["builds"] += 1
    require_ok, reason = available(sim)
    if not require_ok:
        raise SimulatorMissing(f"{sim}: {reason}")
    if sim == "icarus" and time0_fix:
        verilog_text = fix_time0(verilog_text)
    h = hashlib.sha256()
    h.update(verilog_text.encode())
    for src in extra_sources:
        h.update(Path(src).read_bytes())
    h.update(
        json.dumps(
            [
                sim,
                toplevel,
                bool(waves),
                _build_args(sim, timing),
                TIMESCALE,
                sys.version_info[:2],
                opt,
                "ports-public",
                _toolchain(sim),
                _share_digest() if share else "",
            ]
        ).encode()
    )
    digest = h.hexdigest()[:16]
    label = f"{toplevel}{'-' + tag if tag else ''}-{sim}{'-waves' if waves else ''}-{digest}"
    directory = build_root() / label
    directory.mkdir(parents=True, exist_ok=True)
    src = directory / f"{toplevel}.v"
    stamp = directory / "built.stamp"
    listing = directory / "blocks.txt"  # the files of the hierarchical blocks, one per line
    with file_lock(directory / ".lock"):
        if not stamp.exists():
            # memory contents and blocks live in shared folders under names of their content:
            # their paths are in the C++ that Verilator writes, so the same block in another
            # system compiles to the same C++, a ccache hit (sim.share.split_blocks)
            text = compact_inits(verilog_text, _shared_dir("data"))
            if share:
                text = share_modules(text)
            hierarchical = sim == "verilator" and HIER_BLOCK in text
            blocks = []
            if hierarchical:
                text, texts = split_blocks(text)
                for block in texts:
                    path = _shared_dir("blocks") / (
                        hashlib.sha256(block.encode()).hexdigest()[:24] + ".v"
                    )
                    if not path.exists():
                        write_atomic(path, block)
                    blocks.append(path)
            listing.write_text("".join(f"{p}\n" for p in blocks))
            src.write_text(text)
            args = _build_args(sim, timing)
            runner = _runner(sim)
            runner.env = _sim_env()
            saved = os.environ.get("MAKEFLAGS")
            flags = []
            level = OPT_LEVELS[opt]
            if sim == "verilator" and level:
                flags.append(level)
            if sim == "verilator" and timing:
                flags.append(f"CFG_CXXFLAGS_COROUTINES={_coroutine_flags()}")
            if hierarchical:  # the precompiled header's flags: env._sim_env
                args = [*args, "--hierarchical"]
            if flags:
                os.environ["MAKEFLAGS"] = " ".join(
                    [os.environ.get("MAKEFLAGS", ""), *flags]
                ).strip()
            log = directory / "build.log"
            try:
                runner.build(
                    sources=[src, *blocks, *map(Path, extra_sources)],
                    hdl_toplevel=toplevel,
                    build_dir=directory / "sim_build",
                    build_args=args,
                    timescale=TIMESCALE,
                    waves=waves,
                    always=True,
                    log_file=log,
                )
            except (RuntimeError, SystemExit) as exc:
                tail = log.read_text(errors="replace")[-2000:] if log.exists() else ""
                why = (str(exc).splitlines() or [type(exc).__name__])[0]
                raise SimulationFailed(  # its first line names the log (the CLI prints it)
                    f"{sim} build of {toplevel} failed; log {log} ({why})\n{tail}"
                ) from None
            finally:
                if saved is None:
                    os.environ.pop("MAKEFLAGS", None)
                else:
                    os.environ["MAKEFLAGS"] = saved
            stamp.write_text(digest)
            # the precompiled headers are only for the compile and are most of a build's disk
            # (one to two hundred MB each): a full test run's cache once filled the disk
            for pch in (directory / "sim_build").rglob("*.gch"):
                pch.unlink()
    blocks = [Path(p) for p in listing.read_text().split("\n") if p] if listing.exists() else []
    return Build(sim, toplevel, directory, (src, *blocks, *map(Path, extra_sources)), waves)


def _shared_dir(name):
    """A folder under :func:`~.env.build_root` for files named by their content."""
    path = build_root() / name
    path.mkdir(parents=True, exist_ok=True)
    return path
