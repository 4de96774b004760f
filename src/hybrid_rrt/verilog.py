"""Verilog text of an Amaranth component: the one conversion the simulators and Yosys share.

It imports nothing from :mod:`hybrid_rrt`, so :mod:`hybrid_rrt.sim` and :mod:`hybrid_rrt.synth`
use it without importing each other.
"""

__all__ = ["emit_verilog"]


def emit_verilog(top, name: str) -> str:
    """Verilog text of Amaranth component ``top`` as module ``name`` (no source attributes, so
    the text does not depend on where the code lives)."""
    from amaranth.back import verilog

    return verilog.convert(top, name=name, emit_src=False)
