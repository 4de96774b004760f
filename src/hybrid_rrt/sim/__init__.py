"""Running cocotb on this project's Verilog, in Verilator and in Icarus: the one place that knows
how.

The package re-exports the public names of its modules, one job each:

* :mod:`~hybrid_rrt.sim.env` -- the environment: which simulators work (:func:`available`,
  :func:`require`; a missing one fails under CI, :func:`in_ci`, and skips a test elsewhere,
  :func:`unavailable`), the test scale (:func:`scale`), seeded stimulus (:func:`stimulus_rng`)
  and the build cache's folder (:func:`build_root`);
* :mod:`~hybrid_rrt.sim.verilog` -- Verilog emission (:func:`emit_verilog`), the Icarus time-0
  fix (:func:`fix_time0`) and memory initialisers as data files;
* :mod:`~hybrid_rrt.sim.cache` -- the build cache (:func:`build`, :class:`Build`);
* :mod:`~hybrid_rrt.sim.runner` -- cocotb runs (:func:`run`, :class:`RunResult`, wall-clock
  timeouts) and the testbench side (:func:`tb_args`, :func:`tb_output`, :func:`read_roadmap`).

The testbenches (``tb_*``), the Amaranth simulator helpers (:mod:`~hybrid_rrt.sim.amsim`), the
stream monitors (:mod:`~hybrid_rrt.sim.streams`), the soak harness (:mod:`~hybrid_rrt.sim.soak`),
the design builds (:mod:`~hybrid_rrt.sim.hdl`) and a system run to K roadmap nodes
(:mod:`~hybrid_rrt.sim.system_run`, what ``hybrid-rrt simulate`` and the sweep run) are modules
of their own.
"""

from . import runner as _runner_module  # noqa: F401  (arms the watchdog in a simulator process)
from .cache import OPT_LEVELS, TIMESCALE, Build, build
from .env import (
    SIMULATORS,
    SimulatorMissing,
    ToolMissing,
    available,
    build_root,
    in_ci,
    require,
    scale,
    stimulus_rng,
    unavailable,
    usage,
)
from .runner import (
    RunResult,
    SimulationFailed,
    TestbenchArgumentError,
    clock_cycle,
    read_roadmap,
    run,
    tb_args,
    tb_output,
)
from .verilog import compact_inits, emit_verilog, fix_time0

__all__ = [
    "SIMULATORS",
    "OPT_LEVELS",
    "ToolMissing",
    "SimulatorMissing",
    "SimulationFailed",
    "TestbenchArgumentError",
    "available",
    "require",
    "unavailable",
    "in_ci",
    "scale",
    "stimulus_rng",
    "read_roadmap",
    "clock_cycle",
    "emit_verilog",
    "fix_time0",
    "build",
    "Build",
    "run",
    "RunResult",
    "build_root",
    "tb_args",
    "tb_output",
    "TIMESCALE",
    "usage",
    "compact_inits",
]
