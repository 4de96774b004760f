"""The stream rule, checked from the consumer's side: one definition for every testbench.

A valid/ready stream transfers a payload in each clock cycle in which ``valid`` and ``ready``
are both high. Once a producer raises ``valid`` it must keep ``valid`` high and the payload
unchanged until that transfer; only after it may ``valid`` fall or the payload change.
:class:`StreamRules` applies the rule to one stream, one clock cycle at a time; the two
simulators' consumers feed it:

* :func:`amaranth_monitor` (amaranth.sim): a background process that samples the stream at
  every active clock edge (:func:`hybrid_rrt.sim.amsim.simulate` adds one per ``watch`` stream);
* :func:`cocotb_monitor` (cocotb): a coroutine to ``cocotb.start_soon`` that samples the stream
  in the read-only phase after every falling clock edge, when what the testbench drove for the
  coming rising edge has settled (testbenches drive on the rising edge or at the falling edge).

A cycle with the reset high abandons any pending payload (the producer restarts).
"""

__all__ = ["StreamRuleError", "StreamRules", "amaranth_monitor", "cocotb_monitor"]


class StreamRuleError(AssertionError):
    """A producer dropped ``valid`` or changed the payload before the transfer."""


class StreamRules:
    """Consumer-side checker of the stream rule for the stream called ``name``.

    Call :meth:`step` once per clock cycle with the values that the active edge ending the
    cycle sees. ``transfers`` counts the transfers seen; ``stalls`` the cycles in which a
    payload waited for ``ready``.
    """

    def __init__(self, name):
        self.name = name
        self.cycle = 0
        self.transfers = 0
        self.stalls = 0
        self._pending = None  # (payload, cycle offered) while valid waits for ready

    def reset(self):
        """A reset: the producer may drop what it offered."""
        self._pending = None
        self.cycle += 1

    def step(self, valid, ready, payload, when=None):
        """One clock cycle: ``valid``, ``ready`` (truthy) and ``payload`` (comparable);
        ``when`` names the cycle in messages (default: the count of cycles stepped)."""
        cycle = self.cycle if when is None else when
        self.cycle += 1
        valid, ready = bool(valid), bool(ready)
        if self._pending is not None:
            held, since = self._pending
            if not valid:
                raise StreamRuleError(
                    f"{self.name}: valid fell in cycle {cycle} before the transfer of the "
                    f"payload {_show(held)} offered since cycle {since}"
                )
            if payload != held:
                raise StreamRuleError(
                    f"{self.name}: payload changed from {_show(held)} to {_show(payload)} in "
                    f"cycle {cycle} while valid waited for ready (since cycle {since})"
                )
        if valid and ready:
            self.transfers += 1
            self._pending = None
        elif valid:
            self.stalls += 1
            if self._pending is None:
                self._pending = (payload, cycle)
        else:
            self._pending = None

    @property
    def idle(self):
        """No payload waits for ``ready``: the next cycle may have ``valid`` low."""
        return self._pending is None


def _show(payload):
    return f"{payload:#x}" if isinstance(payload, int) else repr(payload)


def amaranth_monitor(stream, name=None, *, restart=None, rules=None):
    """An amaranth.sim process checking ``stream`` (valid, ready, payload) at every clock edge.

    ``restart`` (a signal, optional) acts like the reset: a design input that restarts the
    producer (a sampler's ``load``), in whose cycles a pending payload may be dropped. Add the
    process with ``Simulator.add_process`` (it runs in the background for the whole
    simulation); a violation raises :class:`StreamRuleError` out of ``Simulator.run``. Returns
    ``(process, rules)``.
    """
    from amaranth.hdl import Const, Value

    rules = rules or StreamRules(name or repr(stream))
    payload = Value.cast(stream.payload)
    restart = Const(0) if restart is None else restart

    async def process(ctx):
        async for _, rst, valid, ready, value, again in ctx.tick().sample(
            stream.valid, stream.ready, payload, restart
        ):
            if rst or again:
                rules.reset()
            else:
                rules.step(valid, ready, value)

    return process, rules


def cocotb_monitor(clk, valid, ready, payload, name, *, rst=None, rules=None):
    """A cocotb coroutine checking one stream of the DUT: ``valid``, ``ready`` and ``payload``
    are handles (``payload`` may be a list of handles, compared together), ``rst`` an optional
    active-high reset handle. Start it with ``cocotb.start_soon``; a violation fails the test.
    Returns the coroutine; its :class:`StreamRules` is ``rules`` or a new one (pass your own to
    read its counts). Messages name the cycle by its simulated time (ns).

    While ``valid`` is low it sleeps until ``valid`` rises (nothing can break the rule then),
    so a mostly idle stream costs little simulation time.
    """
    from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge
    from cocotb.utils import get_sim_time

    rules = rules or StreamRules(name)
    handles = list(payload) if isinstance(payload, (list, tuple)) else [payload]

    def value(h):
        v = h.value
        return int(v) if v.is_resolvable else str(v)

    async def monitor():
        while True:
            await FallingEdge(clk)
            await ReadOnly()
            if rst is not None and str(rst.value) != "0":
                rules.reset()
                continue
            v = valid.value
            if not v.is_resolvable:
                rules.reset()  # X before the design's reset: nothing offered
                continue
            rules.step(
                int(v),
                int(ready.value) if ready.value.is_resolvable else 0,
                tuple(value(h) for h in handles),
                when=f"{get_sim_time('ns'):g} ns",
            )
            if not int(v) and rules.idle and (rst is None or str(rst.value) == "0"):
                await RisingEdge(valid)

    return monitor()
