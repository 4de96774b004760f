"""The collision port: how a core asks for an edge check, and the server behind it.

A :class:`CollisionPort.Signature` is seen from the requester (the core):

* ``req`` (out, a stream): the edge ``p0 -> p1`` (raw Q24.8 positions, ``p0`` in a free cell).
  The stream rules hold: ``valid`` and the payload stay until ``ready``.
* ``resp`` (in: ``valid`` and ``free``, no ``ready``): the outcome, valid for one cycle per
  accepted request. A requester has one request in flight and waits for its response, so it
  never needs to refuse one.

A :class:`CollisionServer` is one :class:`~.collision.CollisionChecker` behind ``ports`` such
ports (round robin, :func:`~.round_robin.round_robin`): a core's own (``ports=1``: the request
is taken in the cycle it is made and answered in the cycle the check ends, as the checker's
handshake would) or one shared by the cores of a cluster. A 2-D core at the N = 64 tree size
checks an edge in about 8 of its 38 cycles a sample, so two cores share one checker (and its
map port) for 350 LUTs saved per pair at the cost of the cycles one waits for the other. The
outcome is the checker's, so the results are the same bits.
"""

from __future__ import annotations

from amaranth import Cat, Module, Mux, Signal
from amaranth.lib import data, stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .collision import CollisionChecker
from .records import position_layout
from .round_robin import granted, round_robin

__all__ = ["CollisionPort", "CollisionServer", "DEFAULT_COLLISION_SHARE"]

#: Cores per shared collision checker in a system unless chosen otherwise: a 2-D core keeps a
#: checker busy about 0.19 of its cycles at the N = 64 tree size
#: (``bench/results/core/budget/``), so four keep it about 0.8 busy. Measured on the N = 64
#: hybrid (Map 1, ``bench/results/core/shares/``): 4 instead of 2 cost 2.0 % more cycles
#: (differential), 1.6 % (quad-copter) and 1.1 % (fixed-wing) for 5,296 LUT less
#: (differential).
DEFAULT_COLLISION_SHARE = 4
#: The most cores one checker serves.
MAX_COLLISION_SHARE = 8


class CollisionPort:
    """The layout and the signature of a collision port (see the module docstring)."""

    @staticmethod
    def request_layout(dims):
        """``p0`` and ``p1``, :func:`~.records.position_layout` each."""
        return data.StructLayout({"p0": position_layout(dims), "p1": position_layout(dims)})

    class Signature(wiring.Signature):
        """A collision port, seen from the requester.

        Parameters
        ----------
        dims : int
            2 or 3 spatial axes.
        """

        def __init__(self, dims: int) -> None:
            dims = check_int(dims, "Dims")
            if dims not in (2, 3):
                raise ValueError(f"Dims must be 2 or 3, not {dims!r}")
            self._dims = dims
            super().__init__(
                {
                    "req": Out(stream.Signature(CollisionPort.request_layout(dims))),
                    "resp": In(wiring.Signature({"valid": Out(1), "free": Out(1)})),
                }
            )

        @property
        def dims(self):
            return self._dims

        def __eq__(self, other):
            return type(other) is type(self) and other._dims == self._dims

        def __hash__(self):
            return hash((type(self), self._dims))

        def __repr__(self):
            return f"CollisionPort.Signature({self._dims})"


class CollisionServer(wiring.Component):
    """A :class:`~.collision.CollisionChecker` serving ``ports`` collision ports.

    Parameters
    ----------
    shape : tuple of int
        Map cells per axis (the checker's).
    ports : int
        Requesters, 1 to 8.

    Members
    -------
    port : In(CollisionPort.Signature(dims)).array(ports)
    map : Out(MapPort.Signature(addr_bits))
        The checker's map read port.
    """

    def __init__(self, shape: tuple[int, ...], *, ports: int) -> None:
        ports = check_int(ports, "Ports", lo=1, hi=MAX_COLLISION_SHARE)
        self._checker = CollisionChecker(shape)  # checks the shape
        self._ports = ports
        self._dims = dims = len(shape)
        super().__init__(
            {
                "port": In(CollisionPort.Signature(dims)).array(ports),
                "map": Out(self._checker.signature.members["map"].signature),
            }
        )

    @property
    def ports(self):
        return self._ports

    @property
    def checker(self):
        return self._checker

    def elaborate(self, platform):
        m = Module()
        m.submodules.checker = chk = self._checker
        wiring.connect(m, chk.map, wiring.flipped(self.map))
        k = self._ports
        busy = Signal()  # a check is in flight
        owner = Signal(max(1, (k - 1).bit_length()))
        valid = Signal(k)  # requests, taken only between checks
        m.d.comb += valid.eq(Mux(busy, 0, Cat(p.req.valid for p in self.port)))
        start = Signal()
        m.d.comb += start.eq(valid.any())
        grant, tag = round_robin(m, valid, start)
        # the granted request (AND-OR of the payloads); the checker latches it at its start
        req = Signal(CollisionPort.request_layout(self._dims))
        m.d.comb += [
            req.as_value().eq(granted(grant, (p.req.payload.as_value() for p in self.port))),
            chk.p0.eq(req.p0),
            chk.p1.eq(req.p1),
        ]
        m.d.comb += chk.op.start.eq(start)
        for i in range(k):
            m.d.comb += self.port[i].req.ready.eq(grant[i])
        with m.If(start):
            m.d.sync += [busy.eq(1), owner.eq(tag)]
        # the checker's done falls the cycle after its start: done while busy is the end
        finished = Signal()
        m.d.comb += finished.eq(busy & chk.op.done)
        with m.If(finished):
            m.d.sync += busy.eq(0)
        for i in range(k):
            m.d.comb += [
                self.port[i].resp.valid.eq(finished & (owner == i)),
                self.port[i].resp.free.eq(chk.free),
            ]
        return m
