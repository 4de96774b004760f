"""The combinatorial write arbiter: the paper's 2^M-case table, clipping to the room left.

For M requesters the request vector (bit i: requester i has a record) selects one of 2^M
cases; each case fixes the write enables: every requester is granted, except near the end of a
run, where only the first ``remaining`` requests (in requester order) are, so the roadmap never
exceeds its target; the global node count advances by the number of grants.
:func:`arbiter_reference` is that function in Python.

The table is cut into literal groups of ``TABLE_INPUTS`` = 6 requesters (:func:`group_table`: a
64-case table per group, each output a function of at most 6 inputs, one LUT6), cascaded as the
paper says. :class:`WriteArbiter` uses them in two modes, so that no path is longer than a few
LUTs for any M (a single-cycle cascade over 11 groups at M = 64 is a chain of adders):

* **Roomy** (more than ``3 M`` records of room, the whole run but its last records): every
  request is granted in its cycle (the case's enables are all the requests). The groups' counts
  are summed by an adder tree into ``writes`` (registered), which the node count adds one cycle
  later; the room is ``limit - count - writes``, registered too. ``3 M`` is enough margin for
  those two cycles of lag: a cycle still in roomy mode has at least ``M`` records of room.
* **Tight** (the last ``3 M`` records): the arbiter waits one cycle without grants, so the room
  is exact, then grants every request if the room is at least M; otherwise it walks the groups
  one per cycle over the requests as they stood when the walk began, granting those whose
  offset in the group (the table's output) is below the room left, and subtracting the group's
  grants (the table's count, clipped). After each round it waits a cycle again. Requesters keep
  ``valid`` until granted (the stream rule), so a request seen in one cycle is still there in
  the next (a grant also needs the request in its own cycle).

A round in tight mode takes 2 cycles (plus up to ``groups`` for the walk), and only the last
``3 M`` records are written that way: a few tens of cycles at the end of a 10,000-node run at
M = 64. The grants of a tight round from a held request vector are exactly
:func:`arbiter_reference`'s; the node count never exceeds ``limit``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from amaranth import Cat, Module, Mux, Signal, Value
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .records import bits_for

__all__ = ["WriteArbiter", "arbiter_reference", "group_table", "TABLE_INPUTS"]

TABLE_INPUTS = 6


def arbiter_reference(
    requests: Sequence[object], remaining: int
) -> tuple[list[bool], list[int], int]:
    """``(grants, offsets, count)`` for a list of request booleans and the room left."""
    grants, offsets = [], []
    below = 0
    for r in requests:
        offsets.append(below)
        grants.append(bool(r) and below < remaining)
        below += bool(r)
    return grants, offsets, sum(grants)


def group_table(mod: Module, bits: Sequence[Value], name: str) -> tuple[Any, Any]:
    """The literal 2^k-case table of a k <= 6 bit request group: ``(offsets, count)``, each
    requester's number of requests below it in the group, and the group's number of requests.
    """
    k = len(bits)
    if not 1 <= k <= TABLE_INPUTS:
        raise ValueError(f"A table group has 1 to {TABLE_INPUTS} requesters, not {k}")
    offs = [Signal(bits_for(k), name=f"{name}_off{i}") for i in range(k)]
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


def _tree_sum(values):
    """A balanced adder tree (log depth)."""
    values = list(values)
    while len(values) > 1:
        values = [
            values[i] + values[i + 1] if i + 1 < len(values) else values[i]
            for i in range(0, len(values), 2)
        ]
    return values[0]


class WriteArbiter(wiring.Component):
    """Grants and the global node count for ``m`` requesters (see the module docstring).

    Members
    -------
    request : In(m)
        Requester i offers a record (its ``valid``).
    limit : In(count_bits)
        Stop at this many records (the target, clipped to the roadmap's depth).
    clear : In(1)
        Restart: the count to 0, nothing granted in this cycle.
    grant : Out(m)
        Requester i's record is written in this cycle (its ``ready``).
    count : Out(count_bits)
        Records written up to two cycles ago (the global node count; exact two cycles after the
        last grant).
    writes : Out(range(m + 1))
        Grants of the previous cycle (what ``count`` adds next).
    full : Out(1)
        ``count >= limit``.
    """

    def __init__(self, m: int, *, count_bits: int = 16) -> None:
        m = check_int(m, "Requesters", lo=1, hi=256)
        count_bits = check_int(count_bits, "Counter bits", lo=1)
        self._m = m
        self._count_bits = count_bits
        super().__init__(
            {
                "request": In(m),
                "limit": In(count_bits),
                "clear": In(1),
                "grant": Out(m),
                "count": Out(count_bits),
                "writes": Out(range(m + 1)),
                "full": Out(1),
            }
        )

    @property
    def m(self):
        return self._m

    @property
    def groups(self):
        return -(-self._m // TABLE_INPUTS)

    @property
    def margin(self):
        """Room (records) above which the arbiter grants every request at once."""
        return 3 * self._m

    def elaborate(self, platform):
        mod = Module()
        m, cb, G = self._m, self._count_bits, self.groups
        req = self.request
        remaining = Signal(cb)  # limit - count - writes (registered)
        roomy = Signal()  # remaining > margin, a cycle ago
        rem_left = Signal(range(m + 1))  # tight walk: room left in this round
        group = Signal(range(G))
        snap = Signal(m)  # tight walk: the requests it walks
        grant_all = Signal()  # every request is granted in this cycle
        walking = Signal()

        # the node count and the room, from registers only
        mod.d.comb += self.full.eq(self.count >= self.limit)
        nxt = Signal(cb + 1)
        mod.d.comb += nxt.eq(self.count + self.writes)

        # the walk's group: its requests (as they were when the walk began), the table's
        # offsets, and what fits in the room left
        walk_bits = Signal(TABLE_INPUTS)
        with mod.Switch(group):
            for g in range(G):
                with mod.Case(g):
                    lo, hi = g * TABLE_INPUTS, min(m, (g + 1) * TABLE_INPUTS)
                    mod.d.comb += walk_bits[: hi - lo].eq(snap[lo:hi])
        offs, cnt = group_table(mod, [walk_bits[i] for i in range(TABLE_INPUTS)], "walk")
        walk_grant = Signal(TABLE_INPUTS)
        mod.d.comb += walk_grant.eq(
            Cat(*(walk_bits[i] & (offs[i] < rem_left) for i in range(TABLE_INPUTS)))
        )
        taken = Signal(range(TABLE_INPUTS + 1))
        mod.d.comb += taken.eq(Mux(cnt < rem_left, cnt, rem_left))

        # grants: all requests, or the walk's group
        walk_vec = Signal(m)
        with mod.Switch(group):
            for g in range(G):
                with mod.Case(g):
                    lo, hi = g * TABLE_INPUTS, min(m, (g + 1) * TABLE_INPUTS)
                    mod.d.comb += walk_vec[lo:hi].eq(walk_grant[: hi - lo])
        mod.d.comb += self.grant.eq(Mux(grant_all, req, 0) | Mux(walking, walk_vec & req, 0))

        # every grant is counted: the group tables' counts of the requests, summed by a tree
        # (when all are granted), or the walk's group count
        counts = []
        for g in range(G):
            bits = [req[i] for i in range(g * TABLE_INPUTS, min(m, (g + 1) * TABLE_INPUTS))]
            counts.append(group_table(mod, bits, f"cnt{g}")[1])
        with mod.If(self.clear):
            mod.d.sync += [
                self.count.eq(0),
                self.writes.eq(0),
                remaining.eq(self.limit),
                roomy.eq(0),
            ]
        with mod.Else():
            mod.d.sync += [
                self.count.eq(nxt),
                self.writes.eq(Mux(grant_all, _tree_sum(counts), Mux(walking, taken, 0))),
                remaining.eq(Mux(nxt < self.limit, self.limit - nxt, 0)),
                roomy.eq(remaining > self.margin),
            ]

        with mod.FSM(name="mode"):
            with mod.State("ROOMY"):
                with mod.If(self.clear):
                    pass
                with mod.Elif(roomy):
                    mod.d.comb += grant_all.eq(1)
                with mod.Else():
                    mod.next = "GRANT"
            with mod.State("GRANT"):  # the room is exact: nothing in flight
                with mod.If(self.clear | (remaining > self.margin)):
                    mod.next = "ROOMY"
                with mod.Elif(remaining >= m):
                    mod.d.comb += grant_all.eq(1)
                    mod.next = "WAIT"
                with mod.Elif(remaining != 0):
                    mod.d.sync += [rem_left.eq(remaining), group.eq(0), snap.eq(req)]
                    mod.next = "WALK"
            with mod.State("WALK"):
                with mod.If(self.clear):
                    mod.next = "ROOMY"
                with mod.Else():
                    mod.d.comb += walking.eq(1)
                    mod.d.sync += [rem_left.eq(rem_left - taken), group.eq(group + 1)]
                    with mod.If((group == G - 1) | (rem_left == taken)):
                        mod.next = "WAIT"
            with mod.State("WAIT"):  # let the last grants reach the count
                mod.next = "GRANT"
                with mod.If(self.clear):
                    mod.next = "ROOMY"
        return mod
