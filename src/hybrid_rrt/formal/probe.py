"""White-box probes: a design's internal signal, by name, for a spec's proof invariants.

k-induction closes only if the assertions pin down every state the design can be in; state that
the ports do not show (a POLL's turn, a FIFO's level) needs an invariant that names it. A spec
elaborates the design with :func:`elaborate` and reads its registers with :meth:`Probed.signal`;
the contract itself stays on the ports, the probes only strengthen the induction.
"""

from amaranth.hdl import Fragment

__all__ = ["Probed", "elaborate"]


def _driven(fragment):
    out = {}
    for stmts in fragment.statements.values():
        for stmt in stmts:
            for sig in stmt._lhs_signals():
                out.setdefault(sig.name, sig)
    return out


class Probed:
    """An elaborated design: add ``fragment`` as a submodule, read signals with
    :meth:`signal`."""

    def __init__(self, fragment):
        self.fragment = fragment

    def _sub(self, path):
        frag = self.fragment
        for part in path:
            subs = {name: sub for sub, name, *_ in frag.subfragments}
            if part not in subs:
                raise KeyError(f"No submodule {part!r}; there are {sorted(map(str, subs))}")
            frag = subs[part]
        return frag

    def signal(self, path):
        """The signal ``path`` (``"turn"``, or ``"fifo.unbuffered.level"`` through submodules)
        that the design drives."""
        *subs, name = path.split(".")
        driven = _driven(self._sub(subs))
        if name not in driven:
            raise KeyError(f"{path!r} is not driven there; it drives {sorted(driven)}")
        return driven[name]

    def in_state(self, fsm, name):
        """A 1-bit value: FSM ``fsm`` (its ``name=``, or a dotted path to it) is in state
        ``name`` (the encoding read from the state signal's decoder)."""
        state = self.signal(f"{fsm}_state")
        for value in range(1 << len(state)):
            if state.decoder(value).split("/")[0] == name:
                return state == value
        raise KeyError(f"FSM {fsm!r} has no state {name!r}")


def elaborate(dut, platform=None):
    """``dut`` elaborated once, as a :class:`Probed`."""
    return Probed(Fragment.get(dut, platform))
