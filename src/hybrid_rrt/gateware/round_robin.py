"""Clusters of cores that share a unit, and the round-robin grant among their requests.

The units a cluster of consecutive cores shares (:class:`~.cordic_pipe.PipelinedCordic`,
:class:`~.collision_port.CollisionServer`) grant the requester after the last granted first:
no requester waits more than ``k - 1`` grants.
"""

from __future__ import annotations

from amaranth import Cat, Const, Module, Mux, Signal
from amaranth.hdl import Value

from ..checks import check_int

__all__ = ["round_robin", "granted", "clusters"]


def clusters(n: int, share: int, what: str = "Share") -> tuple[tuple[int, ...], ...]:
    """``n`` cores in consecutive groups of ``share`` (the last one smaller): a tuple of
    tuples of core indices. ``what`` names ``share`` in the error of a bad value."""
    n = check_int(n, "Number of cores", lo=1)
    share = check_int(share, what, lo=1, hi=64)
    return tuple(tuple(range(i, min(i + share, n))) for i in range(0, n, share))


def round_robin(m: Module, valid: Value, take: Value) -> tuple[Signal, Signal]:
    """``(grant, tag)`` for the ``k = len(valid)`` request bits ``valid``: ``grant`` one-hot
    (the first requester at or after the turn, else the lowest), ``tag`` its index. The turn
    moves past the granted requester in every cycle ``take`` is high (a grant is used)."""
    k = len(valid)
    turn = Signal(range(k), name="rr_turn")
    at_or_after = Signal(k, name="rr_at_or_after")
    m.d.comb += at_or_after.eq(valid & Cat(Const(i, range(k)) >= turn for i in range(k)))
    pick = Signal(k, name="rr_pick")
    m.d.comb += pick.eq(Mux(at_or_after.any(), at_or_after, valid))
    grant = Signal(k, name="rr_grant")
    m.d.comb += grant.eq(pick & (~pick + 1))  # its lowest set bit
    tag = Signal(max(1, (k - 1).bit_length()), name="rr_tag")
    for i in range(1, k):
        with m.If(grant[i]):
            m.d.comb += tag.eq(i)
    with m.If(take):
        m.d.sync += turn.eq(Mux(tag == k - 1, 0, tag + 1))
    return grant, tag


def granted(grant: Value, payloads) -> Value:
    """The payload of the requester ``grant`` (one-hot, or zero) picks: the AND-OR of
    ``payloads`` (values of one width), no priority chain."""
    payloads = list(payloads)
    bits = Const(0, len(payloads[0]))
    for i, p in enumerate(payloads):
        bits = bits | Mux(grant[i], p, 0)
    return bits
