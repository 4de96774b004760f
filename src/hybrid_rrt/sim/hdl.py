"""Verilog of this project's designs for simulation, built once per configuration."""

from ..gateware.core import RrtCore
from . import build, emit_verilog

__all__ = ["core_build", "pack", "CORE_TOP"]

CORE_TOP = "rrt_core"


def pack(layout, value):
    """The bit pattern (an int) of ``value`` in ``layout``, as a cocotb handle takes it."""
    return layout.const(value).as_value().value & ((1 << layout.size) - 1)


def core_build(cfg, *, sim, unroll=1, core_bits=None, waves=False):
    """Build the core of model config ``cfg`` for ``sim``; returns ``(Build, RrtCore)``."""
    core = RrtCore.from_config(cfg, unroll=unroll, core_bits=core_bits)
    text = emit_verilog(core, CORE_TOP)
    return build(text, CORE_TOP, sim=sim, waves=waves), core
