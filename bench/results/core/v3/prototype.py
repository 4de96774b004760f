"""What the v3 prototypes (``lane.py``, ``rings.py``) share: running a testbench in Amaranth's
simulator, and a component's Yosys figures."""

from amaranth.sim import Simulator

from hybrid_rrt.synth import synthesize

FIGURES = ("lut", "ff", "carry4", "dsp", "bram18", "bram36", "lutram", "logic_levels")


def simulate(dut, bench, failures):
    """Run ``bench`` (an async testbench) on ``dut`` with a clock; raise if it noted
    ``failures`` (each a tuple whose first is shown)."""
    sim = Simulator(dut)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    if failures:
        raise AssertionError(f"{len(failures)} differences, first {failures[0]}")


def figures(component, name):
    """Yosys ``synth_xilinx`` figures of ``component`` (cached like any synthesis)."""
    r = synthesize(component, name)
    return {k: getattr(r, k) for k in FIGURES}
