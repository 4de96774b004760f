"""Verilog of this project's designs for simulation, built once per configuration."""

import dataclasses
import hashlib
import pickle

from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.collision_port import DEFAULT_COLLISION_SHARE
from ..gateware.core import RrtCore
from ..gateware.records import pack
from . import build
from .verilog import cached_verilog, with_modules
from .verilog import free_running as _free_running

__all__ = [
    "core_build",
    "network_build",
    "system_build",
    "axi_build",
    "design_key",
    "pack",
    "CORE_TOP",
    "FREE_SUFFIX",
    "AXI_TOP",
]

CORE_TOP = "rrt_core"
UNITS_TOP = "rrt_units"  # a system's units in simulation builds (:func:`system_build`)
CORE_MODULE = "rrt_core_unit"  # a system's core designs in them: this, "_" and a digest
AXI_TOP = "rrt_axi"
FREE_SUFFIX = "_free"  # the top of a free-running build: the design's name plus this


def design_key(plan):
    """What the Verilog of a system of ``plan`` (its configuration built in except the seeds,
    the default) depends on: ``plan`` with every seed 1 (0 locks an LFSR up). The seeds are
    inputs of the design, so runs that differ only in their seed convert it once, not once per
    seed (an N = 64 system takes minutes to convert)."""
    return dataclasses.replace(
        plan, seed=1, configs=tuple(dataclasses.replace(c, seed=1) for c in plan.configs)
    )


def _build(text, top, *, sim, waves, opt, free_running, capture=None, readout_rows=None):
    if not free_running:
        return build(text, top, sim=sim, waves=waves, opt=opt)
    name = top + FREE_SUFFIX
    text = _free_running(text, top, name=name, capture=capture, readout_rows=readout_rows)
    return build(text, name, sim=sim, waves=waves, opt=opt, timing=True)


def core_build(
    cfg,
    *,
    sim,
    unroll=DEFAULT_UNROLL,
    core_bits=None,
    waves=False,
    opt="fast-build",
    free_running=False,
    search=None,
):
    """Build the core of model config ``cfg`` for ``sim``; returns ``(Build, RrtCore)``.

    ``free_running``: the top is the :func:`~hybrid_rrt.sim.verilog.free_running` wrapper (the
    clock runs in the simulator; the ``nodes`` stream is captured to a file), for
    :mod:`~hybrid_rrt.sim.tb_core`'s ``"free"`` mode."""
    text, core = cached_verilog(
        lambda: RrtCore.from_config(cfg, unroll=unroll, core_bits=core_bits, search=search),
        CORE_TOP,
        # a core's configuration is its input: only what from_config builds in is the key
        (
            "core",
            cfg.kinematics,
            cfg.grid,
            cfg.capacity,
            cfg.boxes,
            cfg.core_id,
            unroll,
            core_bits,
            search,
        ),
    )
    b = _build(
        text, CORE_TOP, sim=sim, waves=waves, opt=opt, free_running=free_running, capture="nodes"
    )
    return b, core


def network_build(n, comb, *, sim, depth, fifo_depth=16, payload_bits=32):
    """Build a :class:`~hybrid_rrt.gateware.system.WriteNetwork` of ``payload_bits`` records,
    its ports unchanged plus taps of the roadmap's inputs (the network's output streams, inside
    the design): ``tap{p}_valid``, ``tap{p}_ready``, ``tap{p}_payload`` for port ``p``, which a
    testbench's stream-rule monitor reads. Returns ``(Build, WriteNetwork)``."""
    from amaranth import unsigned

    from ..gateware.system import WriteNetwork

    name = "write_network"
    comb = tuple(comb)
    text, tapped = cached_verilog(
        lambda: _Tapped(
            WriteNetwork(unsigned(payload_bits), n, comb=comb, depth=depth, fifo_depth=fifo_depth),
            payload_bits,
        ),
        name,
        ("tapped network", n, comb, depth, fifo_depth, payload_bits),
    )
    return build(text, name, sim=sim), tapped.net


class _Tapped:
    """A component with ``net``'s members plus the taps (see :func:`network_build`)."""

    def __new__(cls, net, payload_bits):
        from amaranth import Module
        from amaranth.lib import wiring
        from amaranth.lib.wiring import Out

        class Tapped(wiring.Component):
            def __init__(self):
                self.net = net
                members = dict(net.signature.members)
                for p in range(net.ports):
                    members[f"tap{p}_valid"] = Out(1)
                    members[f"tap{p}_ready"] = Out(1)
                    members[f"tap{p}_payload"] = Out(payload_bits)
                super().__init__(members)

            def elaborate(self, platform):
                m = Module()
                m.submodules.net = net
                for k in range(len(net.i)):
                    m.d.comb += [
                        net.i[k].valid.eq(self.i[k].valid),
                        net.i[k].payload.eq(self.i[k].payload),
                        self.i[k].ready.eq(net.i[k].ready),
                    ]
                for name in ("target", "clear", "r_addr"):
                    m.d.comb += getattr(net, name).eq(getattr(self, name))
                for name in ("count", "full", "r_data", "settled", "writes"):
                    m.d.comb += getattr(self, name).eq(getattr(net, name))
                for p in range(net.ports):
                    s = net.roadmap.i[p]
                    m.d.comb += [
                        getattr(self, f"tap{p}_valid").eq(s.valid),
                        getattr(self, f"tap{p}_ready").eq(s.ready),
                        getattr(self, f"tap{p}_payload").eq(s.payload),
                    ]
                return m

        return Tapped()


def system_build(
    plan,
    arch,
    *,
    sim,
    m=None,
    comb_cores=None,
    unroll=DEFAULT_UNROLL,
    depth=None,
    opt="fast-build",
    waves=False,
    cordic_share=None,
    free_running=False,
    collision_share=DEFAULT_COLLISION_SHARE,
    search=None,
):
    """Build an :class:`~hybrid_rrt.gateware.system.RrtSystem`; returns ``(Build, system)``.

    ``free_running``: the top is the :func:`~hybrid_rrt.sim.verilog.free_running` wrapper (the
    clock runs in the simulator; the roadmap is read out to a file from its memory rows,
    :meth:`~hybrid_rrt.gateware.system.RrtSystem.roadmap_rows`, in no simulated cycle), for
    :mod:`~hybrid_rrt.sim.tb_system_fast`.

    The system's units (its cores and the CORDICs, collision checkers and map memories they
    share: :attr:`~hybrid_rrt.gateware.system.RrtSystem.units`) are converted apart, as module
    :data:`UNITS_TOP`, and instantiated by the system's Verilog: they are the same for every
    architecture of a plan, so the three convert them once (an N = 64 system's conversion
    took about two minutes, most of it these units)."""
    from ..gateware.bundle import ComponentBundle
    from ..gateware.system import RrtSystem

    name = f"rrt_{arch}"
    text, system = cached_verilog(
        lambda: RrtSystem(
            plan,
            arch=arch,
            m=m,
            comb_cores=comb_cores,
            unroll=unroll,
            depth=depth,
            cordic_share=cordic_share,
            collision_share=collision_share,
            search=search,
            units_module=UNITS_TOP,
        ),
        name,
        (
            "system",
            design_key(plan),
            arch,
            m,
            comb_cores,
            unroll,
            depth,
            cordic_share,
            collision_share,
            search,
        ),
    )
    # the cores and the units they share are the same for every architecture of a plan
    # (RrtSystem's units_module): their Verilog, most of a system's conversion (about two
    # minutes at N = 64), is kept apart and made once for all three; and the cores, which
    # take their number and box origin as inputs there, are converted once per design
    modules, cores = _core_modules(system)
    units_text, _ = cached_verilog(
        lambda: ComponentBundle(system.units, modules=modules),
        UNITS_TOP,
        (
            "units",
            design_key(plan),
            unroll,
            system.cordic_share,
            collision_share,
            system.search,
            tuple((name, repr(u.signature)) for name, u in system.units.items()),
            tuple(sorted(modules.items())),
        ),
    )
    for module, core in cores.items():
        core_text, _ = cached_verilog(
            lambda core=core: core, module, ("core unit", core.design_key)
        )
        units_text = with_modules(units_text, core_text)
    text = with_modules(text, units_text)
    b = _build(
        text,
        name,
        sim=sim,
        waves=waves,
        opt=opt,
        free_running=free_running,
        readout_rows=system.roadmap_rows(),
    )
    return b, system


def _core_modules(system):
    """``(modules, cores)``: the Verilog module of each of ``system``'s cores by unit name
    (``rrt_core_<digest of its design_key>``), and one core of each module."""
    modules, cores = {}, {}
    for name, core in system.units.items():
        if not isinstance(core, RrtCore):
            continue
        digest = hashlib.sha256(pickle.dumps(core.design_key, protocol=4)).hexdigest()
        module = f"{CORE_MODULE}_{digest[:16]}"
        modules[name] = module
        cores.setdefault(module, core)
    return modules, cores


def axi_build(plan, *, sim, opt="fast-build", **params):
    """Build an :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` of ``plan`` (its keyword
    ``params``: ``arch``, ``m``, ``depth``, ``target``, ``map_load`` ...) as module
    :data:`AXI_TOP`; returns ``(Build, RrtAxiLite)``."""
    from ..gateware.axi import RrtAxiLite

    if "comb_cores" in params and params["comb_cores"] is not None:
        params["comb_cores"] = tuple(params["comb_cores"])
    text, acc = cached_verilog(
        lambda: RrtAxiLite(plan, **params), AXI_TOP, ("axi", plan, sorted(params.items()))
    )
    return build(text, AXI_TOP, sim=sim, opt=opt), acc
