"""Verilog of this project's designs for simulation, built once per configuration."""

from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.core import RrtCore
from ..gateware.records import pack
from . import build, emit_verilog

__all__ = ["core_build", "network_build", "system_build", "pack", "CORE_TOP"]

CORE_TOP = "rrt_core"


def core_build(cfg, *, sim, unroll=DEFAULT_UNROLL, core_bits=None, waves=False,
               opt="fast-build"):
    """Build the core of model config ``cfg`` for ``sim``; returns ``(Build, RrtCore)``."""
    core = RrtCore.from_config(cfg, unroll=unroll, core_bits=core_bits)
    text = emit_verilog(core, CORE_TOP)
    return build(text, CORE_TOP, sim=sim, waves=waves, opt=opt), core


def network_build(n, comb, *, sim, depth, fifo_depth=16, payload_bits=32):
    """Build a :class:`~hybrid_rrt.gateware.system.WriteNetwork` of ``payload_bits`` records."""
    from amaranth import unsigned

    from ..gateware.system import WriteNetwork
    net = WriteNetwork(unsigned(payload_bits), n, comb=comb, depth=depth,
                       fifo_depth=fifo_depth)
    name = "write_network"
    return build(emit_verilog(net, name), name, sim=sim), net


def system_build(plan, arch, *, sim, m=None, comb_cores=None, unroll=DEFAULT_UNROLL, depth=None,
                 opt="fast-build", waves=False):
    """Build an :class:`~hybrid_rrt.gateware.system.RrtSystem`; returns ``(Build, system)``."""
    from ..gateware.system import RrtSystem
    system = RrtSystem(plan, arch=arch, m=m, comb_cores=comb_cores, unroll=unroll, depth=depth)
    name = f"rrt_{arch}"
    return build(emit_verilog(system, name), name, sim=sim, opt=opt, waves=waves), system
