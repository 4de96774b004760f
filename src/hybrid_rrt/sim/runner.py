"""Running cocotb testbenches on a :class:`~hybrid_rrt.sim.cache.Build`, and the testbench side
of the protocol.

* **Testbench arguments**: :func:`run` hands a JSON dict to the cocotb module; the testbench
  reads it with :func:`tb_args`, which names the required and optional keys: a missing or an
  unknown key is an error (:class:`TestbenchArgumentError`), never a silent default; what the
  testbench passes to :func:`tb_output` comes back as ``RunResult.output``.
* **Timeouts**: ``run(timeout_s=...)`` bounds the wall-clock time of a cocotb run: a watchdog
  thread in the simulator process ends it, and :func:`run` raises :class:`SimulationFailed`.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import threading
import time
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any
from dataclasses import dataclass
from pathlib import Path

from .env import _sim_env, usage

if TYPE_CHECKING:
    from .cache import Build

__all__ = [
    "SimulationFailed",
    "TestbenchArgumentError",
    "RunResult",
    "run",
    "tb_args",
    "tb_output",
    "read_roadmap",
]


class SimulationFailed(RuntimeError):
    """A cocotb run failed; the message names the log."""


class TestbenchArgumentError(ValueError):
    """A testbench was given an argument it does not know, or not one it needs."""

    __test__ = False  # not a pytest test class


@dataclass
class RunResult:
    """What a cocotb run produced."""

    tests: int
    failed: int
    output: dict
    log: Path
    directory: Path

    @property
    def ok(self):
        return self.failed == 0 and self.tests > 0


def clock_cycle() -> int:
    """Inside a cocotb test whose clock starts high at time 0 with the design's period
    (:data:`hybrid_rrt.gateware.CLOCK_PERIOD_NS`): the number of its last rising edge, from the
    simulation time, so it does not depend on the order in which cocotb resumes the coroutines
    that wake at an edge."""
    from cocotb.utils import get_sim_time

    from ..gateware import CLOCK_PERIOD_NS

    return int(get_sim_time("ns")) // CLOCK_PERIOD_NS


async def read_roadmap(dut, count: int) -> list[int]:
    """The first ``count`` words of a roadmap through its synchronous read port (``r_addr``,
    ``r_data``; one address every two cycles: set, then read after the edge), for cocotb
    testbenches; returns a list of ints."""
    from cocotb.triggers import ReadOnly, RisingEdge

    await RisingEdge(dut.clk)
    words = []
    for a in range(count):
        dut.r_addr.value = a
        await RisingEdge(dut.clk)
        await ReadOnly()
        words.append(int(dut.r_data.value))
        await RisingEdge(dut.clk)
    return words


def tb_args(required: Iterable[str] = (), optional: Mapping[str, Any] | None = None) -> dict:
    """Inside a cocotb test: the arguments dict :func:`run` passed, checked.

    ``required`` names the keys that must be present; ``optional`` maps the other keys the
    testbench accepts to their defaults (filled in). A missing required key or a key in neither
    raises :class:`TestbenchArgumentError`, so a typo in a caller is an error rather than a
    default. Outside a run started by :func:`run` (no ``$HYBRID_RRT_TB_ARGS``) it raises too.
    """
    optional = dict(optional or {})
    both = set(required) & set(optional)
    if both:
        raise TestbenchArgumentError(f"Keys both required and optional: {', '.join(sorted(both))}")
    path = os.environ.get("HYBRID_RRT_TB_ARGS")
    if not path:
        raise TestbenchArgumentError(
            "No testbench arguments: HYBRID_RRT_TB_ARGS is unset "
            "(start cocotb runs with hybrid_rrt.sim.run)"
        )
    with open(path) as f:
        given = json.load(f)
    if not isinstance(given, dict):
        raise TestbenchArgumentError(f"Testbench arguments must be a JSON object, not {given!r}")
    missing = [k for k in required if k not in given]
    unknown = sorted(set(given) - set(required) - set(optional))
    problems = []
    if missing:
        problems.append(f"missing {', '.join(missing)}")
    if unknown:
        problems.append(f"unknown {', '.join(unknown)}")
    if problems:
        known = ", ".join(list(required) + list(optional)) or "none"
        raise TestbenchArgumentError(
            f"Testbench arguments: {'; '.join(problems)} (accepted: {known})"
        )
    return {**optional, **given}


def tb_output(**values: Any) -> None:
    """Inside a cocotb test: merge ``values`` into the output :func:`run` returns."""
    path = os.environ.get("HYBRID_RRT_TB_OUT")
    if not path:
        raise TestbenchArgumentError(
            "No testbench output file: HYBRID_RRT_TB_OUT is unset "
            "(start cocotb runs with hybrid_rrt.sim.run)"
        )
    data = {}
    if os.path.exists(path):
        with open(path) as f:
            data = json.load(f)
    data.update(values)
    with open(path, "w") as f:
        json.dump(data, f)


_TIMEOUT_EXIT = 124  # the exit status of timeout(1)


def _arm_watchdog():
    """In the simulator process: end it after ``$HYBRID_RRT_TB_TIMEOUT`` wall-clock seconds.

    A daemon thread, so it fires even when the simulation is stuck inside one time step; it
    notes the timeout in the log (stderr goes there) and exits at once: the results file is
    then missing, and :func:`run` reports the timeout.
    """
    text = os.environ.get("HYBRID_RRT_TB_TIMEOUT")
    if not text or getattr(_arm_watchdog, "armed", False):
        return
    _arm_watchdog.armed = True
    seconds = float(text)

    def fire():
        sys.stderr.write(
            f"\nhybrid_rrt.sim: wall-clock timeout of {seconds:g} s, ending the simulation\n"
        )
        sys.stderr.flush()
        os._exit(_TIMEOUT_EXIT)

    timer = threading.Timer(seconds, fire)
    timer.daemon = True
    timer.start()


_arm_watchdog()  # a no-op except in a simulator started by run()


def run(
    b: Build,
    test_module: str,
    *,
    testcase: str | None = None,
    args: Any = None,
    seed: int | None = None,
    waves: bool | None = None,
    check: bool = True,
    timeout_s: float | None = None,
) -> RunResult:
    """Run cocotb ``test_module`` (an importable module name) on build ``b``.

    ``args`` (JSON-serialisable) reaches the test through :func:`tb_args`; what the test passes
    to :func:`tb_output` comes back as ``RunResult.output``. With ``check`` (default) a failed
    cocotb test raises :class:`SimulationFailed` naming the log. ``waves`` (default: the build's
    setting, or ``$WAVES``) dumps a waveform into the run directory. ``timeout_s`` (seconds of
    wall-clock time, default none) ends a run that takes longer: :class:`SimulationFailed`,
    whatever ``check`` says.
    """
    if timeout_s is not None and not (
        isinstance(timeout_s, (int, float)) and not isinstance(timeout_s, bool) and timeout_s > 0
    ):
        raise ValueError(f"Timeout must be a positive number of seconds, not {timeout_s!r}")
    usage["runs"] += 1
    from cocotb_tools.runner import get_results, get_runner

    run_dir = Path(tempfile.mkdtemp(prefix="run-", dir=b.directory))
    args_path = run_dir / "args.json"
    out_path = run_dir / "out.json"
    args_path.write_text(json.dumps(args or {}))
    runner = get_runner(b.sim)
    runner.env = _sim_env()
    results = run_dir / "results.xml"
    log = run_dir / "sim.log"
    env = {
        "HYBRID_RRT_TB_ARGS": str(args_path),
        "HYBRID_RRT_TB_OUT": str(out_path),
        "PYTHONPATH": os.pathsep.join(p for p in sys.path if p),
    }
    if timeout_s is not None:
        env["HYBRID_RRT_TB_TIMEOUT"] = str(timeout_s)
    t0 = time.monotonic()
    try:
        runner.test(
            test_module=test_module,
            hdl_toplevel=b.toplevel,
            testcase=testcase,
            hdl_toplevel_lang="verilog",
            test_dir=run_dir,
            build_dir=b.directory / "sim_build",
            extra_env=env,
            seed=seed,
            results_xml=str(results),
            log_file=log,
            waves=b.waves if waves is None else waves,
        )
    except (SystemExit, RuntimeError):
        pass  # a failed test or a simulator that exits non-zero: the results and log say why
    try:
        tests, failed = get_results(results)
    except RuntimeError:
        tests, failed = 0, 1
    output = json.loads(out_path.read_text()) if out_path.exists() else {}
    result = RunResult(tests, failed, output, log, run_dir)
    if timeout_s is not None and "wall-clock timeout" in _tail(log, 400):
        raise SimulationFailed(
            f"{b.sim} run of {test_module} timed out after {timeout_s:g} s "
            f"({time.monotonic() - t0:.1f} s elapsed); log {log}"
        )
    if check and not result.ok:
        tail = _tail(log, 3000)
        raise SimulationFailed(
            f"{failed} of {tests} cocotb tests failed in {b.sim}; log {log}\n{tail}"
        )
    return result


def _tail(path, chars):
    return path.read_text(errors="replace")[-chars:] if path.exists() else ""
