"""A system run to K roadmap nodes in Verilator or Icarus, the library side of
``hybrid-rrt simulate`` (:mod:`hybrid_rrt.cli.simulate` parses the arguments and prints) and
of ``hybrid-rrt bench sweep`` (:mod:`hybrid_rrt.bench.sweep` runs one per spec).

:func:`simulate` builds the system (:func:`hybrid_rrt.sim.hdl.system_build`, cached) and runs
the system testbench (:mod:`hybrid_rrt.sim.tb_system`, or the fast path
:mod:`hybrid_rrt.sim.tb_system_fast`); :func:`simulate_via_axi` runs it behind the AXI4-Lite
slave as on the board (:mod:`hybrid_rrt.sim.tb_axi_load`). Both return a dict, the JSON
object ``hybrid-rrt simulate --json`` prints.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager
from typing import TYPE_CHECKING, Any

from ..gateware import CLOCK_HZ
from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.collision_port import DEFAULT_COLLISION_SHARE
from ..gateware.system import settle_cycles
from .hdl import system_build
from .runner import SimulationFailed, run

if TYPE_CHECKING:
    from ..scenario import Scenario

__all__ = ["simulate", "simulate_batch", "simulate_via_axi", "SIMULATOR_NAMES", "Progress"]

#: A context-manager factory taking a message, wrapped around a long step (e.g.
#: :func:`hybrid_rrt.cli.common.progress`).
Progress = Callable[[str], AbstractContextManager[object]]

#: The simulators' names in progress messages.
SIMULATOR_NAMES = {"verilator": "Verilator", "icarus": "Icarus Verilog"}


def simulate(
    scenario: Scenario,
    arch: str,
    *,
    m: int | None = None,
    comb_cores: Sequence[int] | None = None,
    simulator: str = "verilator",
    check: bool = False,
    unroll: int = DEFAULT_UNROLL,
    waves: bool = False,
    opt: str = "fast-run",
    progress: Progress | None = None,
    cordic_share: int | None = None,
    fast: bool = False,
    check_scenario: Scenario | None = None,
    collision_share: int = DEFAULT_COLLISION_SHARE,
    search: str | None = None,
) -> dict[str, Any]:
    """Run ``scenario`` (its ``nodes`` is the target) on architecture ``arch``; returns a dict.

    ``fast``: the fast path (:mod:`hybrid_rrt.sim.tb_system_fast`, Verilator only; a batch of
    one, :func:`simulate_batch`) instead of :mod:`hybrid_rrt.sim.tb_system`;
    ``check_scenario`` (fast path only, default the run's own): the scenario the checker
    compares with. ``simulated_cycles_per_second`` in the result is the counter's cycles over
    the simulator run's wall time (``run_seconds``: the process, reset, the run, the read-back
    and the check).

    ``progress``: a context-manager factory taking a message (e.g.
    :func:`hybrid_rrt.cli.common.progress`) wrapped around the build and the run."""
    if fast:
        return simulate_batch(
            [scenario],
            arch,
            m=m,
            comb_cores=comb_cores,
            check=check,
            unroll=unroll,
            opt=opt,
            progress=progress,
            cordic_share=cordic_share,
            collision_share=collision_share,
            search=search,
            check_scenarios=None if check_scenario is None else [check_scenario],
            simulator=simulator,
            waves=waves,
        )[0]
    if check_scenario is not None:
        raise ValueError("check_scenario is for the fast path")
    plan = scenario.plan()
    arch, m, comb_cores = _system_arch(arch, m, comb_cores)
    step = progress or (lambda message: contextlib.nullcontext())
    b, system, build_s = _build_system(
        plan,
        arch,
        simulator=simulator,
        step=step,
        m=m,
        comb_cores=comb_cores,
        unroll=unroll,
        opt=opt,
        waves=waves,
        cordic_share=cordic_share,
        fast=False,
        collision_share=collision_share,
        search=search,
    )
    t0 = time.perf_counter()
    with step(f"simulating {_what(arch, plan)} to {scenario.nodes} roadmap nodes"):
        tb_args = {
            "scenario": scenario.to_dict(),
            **_tb_common(arch, m, scenario, system, plan, check),
        }
        res = run(b, "hybrid_rrt.sim.tb_system", check=False, args=tb_args)
    run_s = time.perf_counter() - t0
    out = dict(res.output)
    if not out:
        raise SimulationFailed(f"the simulation produced no result; log {res.log}")
    if waves:
        found = (
            list(res.directory.glob("*.vcd"))
            + list(res.directory.glob("*.fst"))
            + list((b.directory / "sim_build").glob("*.fst"))
        )
        out["waves"] = str(found[0]) if found else None
    out.update(_describe(arch, plan, scenario, system.comb_cores, simulator))
    out.update(
        cordic_share=system.cordic_share,
        collision_share=collision_share,
        search=system.search,
        fast=False,
    )
    out.update(_timing(out["cycles"], build_s, run_s))
    out["log"] = str(res.log)
    return out


def simulate_batch(
    scenarios: Sequence[Scenario],
    arch: str,
    *,
    m: int | None = None,
    comb_cores: Sequence[int] | None = None,
    check: bool = False,
    unroll: int = DEFAULT_UNROLL,
    opt: str = "fast-run",
    progress: Progress | None = None,
    cordic_share: int | None = None,
    check_scenarios: Sequence[Scenario] | None = None,
    simulator: str = "verilator",
    waves: bool = False,
    collision_share: int = DEFAULT_COLLISION_SHARE,
    search: str | None = None,
) -> list[dict[str, Any]]:
    """Run ``scenarios`` one after the other in one Verilator process on the fast path
    (:mod:`hybrid_rrt.sim.tb_system_fast`): one build and one simulator start for all of them.
    They must differ only in their seeds (the same :func:`~hybrid_rrt.sim.hdl.design_key` and
    target; the seeds are inputs of the design). Returns one dict per scenario, as
    :func:`simulate`'s; ``run_seconds`` is the batch's process time shared out in proportion to
    each run's phases, ``batch`` the number of runs in the process.

    ``check_scenarios`` (one per scenario, default their own): the scenarios the checker
    compares with."""
    from .hdl import design_key

    if simulator != "verilator":
        raise ValueError("The fast path runs in Verilator only")
    if waves:
        raise ValueError("The fast path writes no waveforms")
    scenarios = list(scenarios)
    if not scenarios:
        raise ValueError("A batch needs at least one scenario")
    if check_scenarios is not None and len(check_scenarios) != len(scenarios):
        raise ValueError(
            f"{len(check_scenarios)} check scenarios given for {len(scenarios)} scenarios"
        )
    plans = [sc.plan() for sc in scenarios]
    key = design_key(plans[0])
    for sc, plan in zip(scenarios[1:], plans[1:]):
        if design_key(plan) != key or sc.nodes != scenarios[0].nodes:
            raise ValueError(
                f"A batch's scenarios may differ only in their seeds: seed {sc.seed} needs "
                "another design or target than the first"
            )
    plan, scenario = plans[0], scenarios[0]
    arch, m, comb_cores = _system_arch(arch, m, comb_cores)
    step = progress or (lambda message: contextlib.nullcontext())
    b, system, build_s = _build_system(
        plan,
        arch,
        simulator=simulator,
        step=step,
        m=m,
        comb_cores=comb_cores,
        unroll=unroll,
        opt=opt,
        waves=False,
        cordic_share=cordic_share,
        fast=True,
        collision_share=collision_share,
        search=search,
    )
    t0 = time.perf_counter()
    runs = f"{len(scenarios)} runs of " if len(scenarios) > 1 else ""
    with step(f"simulating {runs}{_what(arch, plan)} to {scenario.nodes} roadmap nodes"):
        tb_args = {
            "scenarios": [sc.to_dict() for sc in scenarios],
            **_tb_common(arch, m, scenario, system, plan, check),
        }
        if check_scenarios is not None:
            tb_args["check_scenarios"] = [sc.to_dict() for sc in check_scenarios]
        res = run(b, "hybrid_rrt.sim.tb_system_fast", check=False, args=tb_args)
    run_s = time.perf_counter() - t0
    outs = list(res.output.get("runs", []))
    if len(outs) != len(scenarios):
        raise SimulationFailed(
            f"the simulation produced {len(outs)} of {len(scenarios)} results; log {res.log}"
        )
    phases = [sum(o["wall_seconds"].values()) for o in outs]
    results = []
    for sc, out, spent in zip(scenarios, outs, phases):
        share = run_s * spent / sum(phases) if sum(phases) > 0 else run_s / len(outs)
        out = dict(out)
        out.update(_describe(arch, plan, sc, system.comb_cores, simulator))
        out.update(
            cordic_share=system.cordic_share,
            collision_share=collision_share,
            search=system.search,
            fast=True,
        )
        out.update(_timing(out["cycles"], build_s, share))
        out["batch"] = len(scenarios)
        out["log"] = str(res.log)
        results.append(out)
    return results


def _system_arch(arch, m, comb_cores):
    if arch == "core":
        return "hierarchical", None, None  # one core into the roadmap
    return arch, m, comb_cores


def _what(arch, plan):
    return f"the {arch} system (N={plan.n})"


def _build_system(
    plan,
    arch,
    *,
    simulator,
    step,
    m,
    comb_cores,
    unroll,
    opt,
    waves,
    cordic_share,
    fast,
    collision_share,
    search,
):
    t0 = time.perf_counter()
    with step(
        f"building {_what(arch, plan)} in {SIMULATOR_NAMES.get(simulator, simulator)} (a first "
        "build takes a minute or more; later ones are cached)"
    ):
        b, system = system_build(
            plan,
            arch,
            sim=simulator,
            m=m,
            comb_cores=comb_cores,
            unroll=unroll,
            opt=opt,
            waves=waves,
            cordic_share=cordic_share,
            free_running=fast,
            collision_share=collision_share,
            search=search,
        )
    return b, system, time.perf_counter() - t0


def _tb_common(arch, m, scenario, system, plan, check):
    return {
        "arch": arch,
        "m": m,
        "target": scenario.nodes,
        "record_widths": system.record_widths,
        "settle": settle_cycles(plan),
        "check": check,
        "assert_match": False,
        "assert_complete": False,
    }


def _describe(arch, plan, scenario, comb_cores, simulator):
    """The keys that say which run a result is, shared by every system simulation."""
    return {
        "arch": arch,
        "n": plan.n,
        "m": len(comb_cores),
        "combinatorial_cores": list(comb_cores),
        "map": plan.grid.name,
        "kinematics": plan.kinematics.name,
        "seed": scenario.seed,
        "sim": simulator,
        "target": scenario.nodes,
        "capacity": plan.configs[0].capacity,
    }


def _timing(cycles, build_s, run_s):
    return {
        "seconds_at_100mhz": cycles / CLOCK_HZ,  # the key names the clock of gateware.CLOCK_HZ
        "build_seconds": round(build_s, 1),
        "run_seconds": round(run_s, 1),
        "simulated_cycles_per_second": round(cycles / run_s) if run_s > 0 else None,
    }


def simulate_via_axi(
    scenario: Scenario,
    arch: str,
    *,
    m: int | None = None,
    comb_cores: Sequence[int] | None = None,
    simulator: str = "verilator",
    unroll: int = DEFAULT_UNROLL,
    progress: Progress | None = None,
) -> dict[str, Any]:
    """``scenario`` through the AXI slave (``--via-axi``); returns a dict with ``via_axi``,
    ``match``, ``cycles``, ``load_cycles`` (bus cycles to write the map, the configuration and
    TARGET), ``map_cycles``, ``config_cycles`` and the run's counts."""
    from .tb_axi_load import simulate_via_axi as via_axi

    step = progress or (lambda message: contextlib.nullcontext())
    plan = scenario.plan()
    t0 = time.perf_counter()
    with step(
        f"building the {arch} system (N={plan.n}) behind the AXI slave in "
        f"{SIMULATOR_NAMES.get(simulator, simulator)}, loading {plan.grid.name} and running it "
        f"to {scenario.nodes} nodes through the bus"
    ):
        res, acc = via_axi(
            scenario,
            [scenario],
            arch=arch,
            m=m,
            comb_cores=comb_cores,
            simulator=simulator,
            unroll=unroll,
        )
    r = res["runs"][0]
    return {
        "via_axi": True,
        "match": r["match"],
        "errors": r["errors"],
        "cycles": r["cycles"],
        "load_cycles": r["load_cycles"],
        "map_cycles": r["map_cycles"],
        "config_cycles": r["config_cycles"],
        "map_words": r["map_words"],
        "config_words": r["config_words"],
        "nodes": r["count"],
        "nodes_per_core": r["nodes_per_core"],
        "incomplete": r["count"] < scenario.nodes,
        **_describe(arch, plan, scenario, acc.comb_cores, simulator),
        "seconds_at_100mhz": r["cycles"] / CLOCK_HZ,
        "load_seconds_at_100mhz": r["load_cycles"] / CLOCK_HZ,
        "wall_seconds": round(time.perf_counter() - t0, 1),
        "log": res["log"],
    }
