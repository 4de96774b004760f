"""The contract of :class:`~hybrid_rrt.gateware.arbiter.WriteArbiter` and of its table.

:class:`GroupTableSpec` (combinational, every request pattern): the literal 2^k-case table of
:func:`~hybrid_rrt.gateware.arbiter.group_table` gives each requester the number of requests
below it in the group (its offset) and the group's number of requests (its count), for
k = 1 .. 6, every pattern (the inputs are free).

:class:`ArbiterSpec` (k-induction closes at a depth above the wait bound, with the proof
invariants at the end, which pin the design's room, mode and walk registers to the ports'
history): ``m`` requesters that obey the stream rule (a request stays up until
granted, new ones come at will), any ``limit`` (constant, ``AnyConst``), ``clear`` at will.
Asserted in every cycle:

1. *grants*: only requests are granted, nothing in a ``clear`` cycle;
2. *count*: ``writes`` is the previous cycle's number of grants, ``count`` the grants up to two
   cycles ago (since the last ``clear``), ``full`` is ``count >= limit``;
3. *never past the target*: the grants since the last ``clear`` never exceed ``limit``;
4. *a tight round is the reference*: when the arbiter walks the groups (the last records before
   the limit), the room it starts the walk with is the exact room (``limit`` minus every grant),
   its snapshot holds only pending requests, and the requesters it grants over the walk are
   exactly :func:`~hybrid_rrt.gateware.arbiter.arbiter_reference`'s for that request vector and
   room: each requester whose number of requests below it (over all groups, so the cascade of
   group tables is the 2^m-case table) is below the room;
5. *no refusal while there is room*: a pending request is granted within ``2 * groups + 4``
   cycles unless the limit is reached.

The walk's snapshot and room are the design's registers (probes); 4 checks them against the
ports before relying on them. Covers: a walk that clips (grants fewer than its requests), a walk
over every group, every request granted at once, the limit reached, a request waiting its
longest.
"""

from amaranth import Cat, Elaboratable, Module, Mux, Signal
from amaranth.asserts import AnyConst, AnySeq, Initial
from amaranth.hdl import Assert, Cover

from ..gateware.arbiter import TABLE_INPUTS, WriteArbiter, group_table
from .probe import elaborate

__all__ = ["ArbiterSpec", "GroupTableSpec", "popcount", "reference_grants"]


def popcount(bits):
    """The number of set bits of a list of 1-bit values (an adder chain: the arithmetic
    reference, not a table)."""
    total = 0
    for b in bits:
        total = total + b
    return total


def reference_grants(requests, room):
    """:func:`arbiter_reference` in gateware arithmetic: ``(grants, offsets)``."""
    n = len(requests)
    offsets = [popcount([requests[j] for j in range(i)]) for i in range(n)]
    grants = Cat(*(requests[i] & (offsets[i] < room) for i in range(n)))
    return grants, offsets


class GroupTableSpec(Elaboratable):
    """The tables of ``ks`` requesters (default 1 to 6), each on its own free inputs."""

    def __init__(self, ks=range(1, TABLE_INPUTS + 1)):
        ks = tuple(ks)
        for k in ks:
            if not 1 <= k <= TABLE_INPUTS:
                raise ValueError(f"A table group has 1 to {TABLE_INPUTS} requesters, not {k}")
        self.ks = ks

    def elaborate(self, platform):
        m = Module()
        for k in self.ks:
            req = Signal(k, name=f"req{k}")
            m.d.comb += req.eq(AnySeq(k))
            bits = [req[i] for i in range(k)]
            offs, cnt = group_table(m, bits, f"t{k}")
            _, ref = reference_grants(bits, 0)
            for i in range(k):
                m.d.comb += Assert(offs[i] == ref[i], "offset: the requests below")
            m.d.comb += [Assert(cnt == popcount(bits), "count: the requests"), Cover(cnt == k)]
        return m


class ArbiterSpec(Elaboratable):
    """``dut``: a :class:`WriteArbiter` (default: one of ``m`` requesters, ``count_bits``)."""

    def __init__(self, dut=None, *, m=4, count_bits=16):
        self.dut = dut if dut is not None else WriteArbiter(m, count_bits=count_bits)
        self.m = self.dut.m

    @property
    def wait_bound(self):
        return 2 * self.dut.groups + 4

    def elaborate(self, platform):
        mod = Module()
        dut, n = self.dut, self.m
        probed = elaborate(dut, platform)
        mod.submodules.dut = probed.fragment
        cb = len(dut.count)

        # requesters: a request is held until granted, new ones at will
        req = Signal(n)
        free = AnySeq(n)
        mod.d.comb += dut.request.eq(req)
        mod.d.sync += req.eq((req & ~dut.grant) | (free & ~(req & ~dut.grant)))
        limit = AnyConst(cb)
        mod.d.comb += [dut.limit.eq(limit), dut.clear.eq(AnySeq(1))]
        clear = dut.clear

        # 1. grants
        ngrant = popcount([dut.grant[i] for i in range(n)])
        mod.d.comb += Assert((dut.grant & ~req) == 0, "only requests are granted")
        with mod.If(clear):
            mod.d.comb += Assert(dut.grant == 0, "nothing is granted in a clear cycle")

        # 2. the count, from the grants
        prev = Signal(range(n + 1))
        total = Signal(cb + 1)  # grants up to two cycles ago
        mod.d.sync += prev.eq(ngrant)
        with mod.If(clear):
            mod.d.sync += total.eq(0)
        with mod.Else():
            mod.d.sync += total.eq(total + prev)
        mod.d.comb += [
            Assert(dut.writes == prev, "writes: the previous cycle's grants"),
            Assert(dut.count == total, "count: the grants up to two cycles ago"),
            Assert(dut.full == (dut.count >= limit), "full"),
        ]

        # 3. never past the limit
        granted = Signal(cb + 2)  # every grant, this cycle's too
        mod.d.comb += granted.eq(total + prev + ngrant)
        mod.d.comb += Assert(granted <= limit, "the grants never exceed the limit")

        # 4. a tight round grants the reference's requesters
        walking = probed.signal("walking")
        snap, rem = probed.signal("snap"), probed.signal("rem_left")
        was_walking = Signal()
        in_round = Signal()
        ref = Signal(n)
        acc = Signal(n)
        asked = Signal(n)
        mod.d.sync += was_walking.eq(walking)
        start = walking & ~was_walking
        ref_now, _ = reference_grants([snap[i] for i in range(n)], rem)
        with mod.If(start):
            mod.d.comb += [
                Assert(rem == limit - (total + prev), "the walk's room is exact"),
                Assert((snap & ~req) == 0, "the walk's snapshot is pending requests"),
            ]
            mod.d.sync += [in_round.eq(~clear), ref.eq(ref_now), acc.eq(dut.grant), asked.eq(snap)]
        with mod.Elif(walking):
            mod.d.sync += acc.eq(acc | dut.grant)
        with mod.Elif(was_walking & in_round & ~clear):  # a clear ends a walk early
            mod.d.comb += Assert(acc == ref, "a walk grants the reference's requesters")
            mod.d.sync += in_round.eq(0)
        with mod.If(clear):
            mod.d.sync += in_round.eq(0)

        # 5. bounded wait while there is room
        bound = self.wait_bound
        waits = []
        for i in range(n):
            wait = Signal(range(bound + 2), name=f"wait{i}")
            with mod.If(clear | ~req[i] | dut.grant[i]):
                mod.d.sync += wait.eq(0)
            with mod.Elif(wait <= bound):
                mod.d.sync += wait.eq(wait + 1)
            mod.d.comb += Assert(
                (wait <= bound) | (granted == limit),
                "a request is granted in time while there is room",
            )
            waits.append(wait)

        # proof invariants (the design's room registers are the exact room)
        remaining = probed.signal("remaining")
        with mod.If(~Initial()):  # remaining is set in the first cycle
            mod.d.comb += Assert(
                remaining == Mux(dut.count < limit, limit - dut.count, 0), "invariant: remaining"
            )
        roomy = probed.signal("roomy")
        group = probed.signal("group")
        mod.d.comb += Assert(~roomy | (dut.count + 2 * n < limit), "invariant: roomy")
        mod.d.comb += Assert(~in_round | was_walking, "invariant: a round follows a walk")
        with mod.If(probed.in_state("mode", "GRANT")):
            mod.d.comb += Assert(prev == 0, "invariant: nothing in flight in GRANT")
        with mod.If(probed.in_state("mode", "WALK")):
            mod.d.comb += [
                Assert(rem == limit - (total + prev), "invariant: the walk's room"),
                Assert(group < dut.groups, "invariant: the walk's group"),
                Assert(rem != 0, "invariant: a walk has room"),
            ]
            for i in range(n):
                with mod.If(group <= i // TABLE_INPUTS):
                    mod.d.comb += Assert(~snap[i] | req[i], "invariant: snapshot pending")
            with mod.If(in_round):
                mod.d.comb += Assert(snap == asked, "invariant: the snapshot kept")
                for i in range(n):
                    g = i // TABLE_INPUTS
                    mod.d.comb += Assert(
                        acc[i] == ((group > g) & ref[i]), "invariant: the walk so far"
                    )

        # covers
        done_round = was_walking & ~walking & in_round
        mod.d.comb += [
            Cover(done_round & (acc != asked) & (acc != 0)),
            Cover(
                done_round
                & (popcount([asked[i] for i in range(n)]) > dut.groups)
                & (acc == asked)
                & asked[n - 1]
                & asked[0]
            ),
            Cover((dut.grant == req) & req.all()),
            Cover((granted == limit) & (limit > n)),
            Cover(waits[n - 1] >= bound - 2),
        ]
        return mod
