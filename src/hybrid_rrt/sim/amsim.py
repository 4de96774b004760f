"""Helpers for Amaranth's own simulator (async testbenches), shared by all unit tests.

* :func:`simulate` runs testbenches on a design with a 100 MHz clock, optionally writing a VCD
  (``$HYBRID_RRT_VCD`` names a directory to write every run's waves into).
* :func:`stream_get` / :func:`stream_put` move one payload through a ``stream.Signature``
  interface with valid/ready handshakes: the consumer with optional random backpressure, the
  producer with optional random idle cycles *before* it raises ``valid``; once raised, ``valid``
  and the payload stay until the transfer (the stream rule).
* ``simulate(..., watch=[stream, ...])`` checks that the design obeys the stream rule on each
  of its output streams (:func:`hybrid_rrt.sim.streams.amaranth_monitor`), for the whole run.
"""

import os
import random

from amaranth.sim import Simulator

from ..gateware import CLOCK_HZ
from .streams import amaranth_monitor

__all__ = ["simulate", "stream_get", "stream_put", "wait_for"]


def simulate(dut, *testbenches, vcd=None, clock=1 / CLOCK_HZ, processes=(), watch=()):
    """Run async ``testbenches`` (``async def tb(ctx)``) on ``dut`` until all finish.

    ``watch`` lists the design's output streams (or ``(stream, name)`` or ``(stream, name,
    restart)`` tuples, ``restart`` a design input that restarts the producer) whose stream rule
    is checked at every clock edge; returns the list of their
    :class:`~hybrid_rrt.sim.streams.StreamRules`, in order.
    """
    sim = Simulator(dut)
    try:
        sim.add_clock(clock)
    except NameError:
        # A purely combinational design has no sync domain; give the testbench one to tick.
        from amaranth import ClockDomain, Module

        top = Module()
        top.submodules.dut = dut
        top.domains.sync = ClockDomain()
        sim = Simulator(top)
        sim.add_clock(clock)
    for tb in testbenches:
        sim.add_testbench(tb)
    for p in processes:
        sim.add_process(p)
    checkers = []
    for w in watch:
        stream, name, restart = (
            (tuple(w) + (None, None))[:3] if isinstance(w, tuple) else (w, None, None)
        )
        process, rules = amaranth_monitor(stream, name, restart=restart)
        sim.add_process(process)
        checkers.append(rules)
    if vcd is None and os.environ.get("HYBRID_RRT_VCD"):
        os.makedirs(os.environ["HYBRID_RRT_VCD"], exist_ok=True)
        name = os.environ.get("PYTEST_CURRENT_TEST", "sim").split(" ")[0]
        vcd = os.path.join(
            os.environ["HYBRID_RRT_VCD"], "".join(c if c.isalnum() else "_" for c in name) + ".vcd"
        )
    if vcd:
        with sim.write_vcd(vcd):
            sim.run()
    else:
        sim.run()
    return checkers


async def wait_for(ctx, signal, *, timeout=100_000):
    """Tick until ``signal`` is true (checked after each edge); returns the cycles waited."""
    for n in range(timeout):
        if ctx.get(signal):
            return n
        await ctx.tick()
    raise TimeoutError(f"{signal!r} stayed low for {timeout} cycles")


async def stream_get(ctx, stream, *, ready_prob=1.0, rng=None, timeout=100_000):
    """Take one payload from ``stream`` (we drive ready); returns the payload value."""
    rng = rng or random
    for _ in range(timeout):
        ready = ready_prob >= 1.0 or rng.random() < ready_prob
        ctx.set(stream.ready, ready)
        await ctx.delay(1e-10)  # let combinational valid/payload settle
        if ready and ctx.get(stream.valid):
            payload = ctx.get(stream.payload)
            await ctx.tick()
            ctx.set(stream.ready, 0)
            return payload
        await ctx.tick()
    raise TimeoutError(f"no payload on {stream!r} in {timeout} cycles")


async def stream_put(ctx, stream, payload, *, valid_prob=1.0, rng=None, timeout=100_000):
    """Offer ``payload`` on ``stream`` (we drive valid) until it is taken.

    With ``valid_prob`` below 1 the producer idles a random number of cycles first (each cycle
    it raises ``valid`` with that probability); once ``valid`` is high it and the payload stay
    until the transfer.
    """
    rng = rng or random
    for _ in range(timeout):
        if valid_prob >= 1.0 or rng.random() < valid_prob:
            break
        await ctx.tick()
    ctx.set(stream.payload, payload)
    ctx.set(stream.valid, 1)
    for _ in range(timeout):
        await ctx.delay(1e-10)
        ready = ctx.get(stream.ready)
        await ctx.tick()
        if ready:
            ctx.set(stream.valid, 0)
            return
    raise TimeoutError(f"{stream!r} never took the payload in {timeout} cycles")
