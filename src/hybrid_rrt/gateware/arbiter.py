"""The combinatorial write arbiter: every requester writes in the same cycle.

For M requesters the request vector (bit i: requester i has a node) selects one of 2^M cases;
each case fixes the memory's write controls: requester i, if it requests, writes at
``write pointer + offset[i]`` where ``offset[i]`` is the number of requests below it, and the
pointer advances by the number of requests. Near the end of a run the grants are clipped so the
roadmap never exceeds its target: requester i is granted only if ``offset[i] < remaining``.

* M <= 6 (``TABLE_INPUTS``): literally a 2^M-entry table (a case per request pattern), each
  output bit a function of at most 6 inputs, one LUT6.
* M > 6: cascaded 6-input tables, as the paper says: the vector is cut into groups of 6; each
  group's table gives local offsets and its count; the counts are summed in prefix (group
  ``g`` adds the counts of groups below it) and added to the local offsets. This scales to
  M = 64 (11 groups).

:func:`arbiter_reference` is the same function in Python; the tests compare them exhaustively up
to M = 10 and randomly above.
"""

from amaranth import Cat, Const, Module, Mux, Signal, unsigned
from amaranth.lib import data, wiring
from amaranth.lib.wiring import In, Out

from .records import bits_for

__all__ = ["WriteArbiter", "arbiter_reference", "TABLE_INPUTS"]

TABLE_INPUTS = 6


def arbiter_reference(requests, remaining):
    """``(grants, offsets, count)`` for a list of request booleans and the room left."""
    grants, offsets = [], []
    below = 0
    for r in requests:
        offsets.append(below)
        grants.append(bool(r) and below < remaining)
        below += bool(r)
    return grants, offsets, sum(grants)


class WriteArbiter(wiring.Component):
    """Grants and write offsets for ``m`` requesters (combinational).

    Members
    -------
    request : In(m)
    remaining : In(count_bits)
        Room left in the roadmap (clip the grants to it).
    grant : Out(m)
    offset : Out(ArrayLayout(unsigned(bits_for(m)), m))
        ``offset[i]``: requests below requester i.
    count : Out(range(m + 1))
        Number of grants (the write pointer's advance).
    """

    def __init__(self, m, *, count_bits=16):
        if isinstance(m, bool) or not isinstance(m, int) or not 1 <= m <= 256:
            raise ValueError(f"Requesters must be an integer from 1 to 256, not {m!r}")
        self._m = m
        self._ob = bits_for(m)
        super().__init__({
            "request": In(m), "remaining": In(count_bits),
            "grant": Out(m),
            "offset": Out(data.ArrayLayout(unsigned(self._ob), m)),
            "count": Out(range(m + 1)),
        })

    @property
    def m(self):
        return self._m

    @property
    def groups(self):
        return -(-self._m // TABLE_INPUTS)

    def _table(self, mod, bits, name):
        """A 2^k-case table for a k <= 6 bit group: local offsets and the group's count."""
        k = len(bits)
        ob = max(1, (k - 1).bit_length()) if k > 1 else 1
        offs = [Signal(ob, name=f"{name}_off{i}") for i in range(k)]
        cnt = Signal(range(k + 1), name=f"{name}_cnt")
        with mod.Switch(Cat(*bits)):
            for pattern in range(1 << k):
                with mod.Case(pattern):
                    below = 0
                    for i in range(k):
                        mod.d.comb += offs[i].eq(below)
                        below += (pattern >> i) & 1
                    mod.d.comb += cnt.eq(below)
        return offs, cnt

    def elaborate(self, platform):
        mod = Module()
        m = self._m
        req = [self.request[i] for i in range(m)]
        offsets = []
        prefix = Const(0, self._ob + 1)
        for g in range(self.groups):
            bits = req[g * TABLE_INPUTS:(g + 1) * TABLE_INPUTS]
            offs, cnt = self._table(mod, bits, f"g{g}")
            base = Signal(self._ob + 1, name=f"g{g}_base")
            mod.d.comb += base.eq(prefix)
            for o in offs:
                offsets.append(base + o)
            nxt = Signal(self._ob + 1, name=f"g{g}_prefix")
            mod.d.comb += nxt.eq(base + cnt)
            prefix = nxt
        total = prefix
        for i in range(m):
            mod.d.comb += [self.offset[i].eq(offsets[i]),
                           self.grant[i].eq(req[i] & (offsets[i] < self.remaining))]
        mod.d.comb += self.count.eq(Mux(total < self.remaining, total, self.remaining))
        return mod
