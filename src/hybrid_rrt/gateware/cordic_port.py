"""The CORDIC port: how an extender asks a CORDIC for one operation, and the iterative server.

A :class:`CordicPort.Signature` is two streams seen from the requester (the extender):

* ``req`` (out): ``mode`` (``VECTOR`` or ``ROTATE``), ``a`` and ``b``. Vectoring: ``a = x``,
  ``b = y`` (``|x|, |y| < 2**input_bits``). Rotation: ``a = x0 = prescale(r)`` and
  ``b = theta`` (raw Q3.13 in [-pi, pi]). The stream rules hold: ``valid`` and the payload
  stay until ``ready``.
* ``resp`` (in: ``valid`` and ``payload``, no ``ready``): ``angle`` (vectoring), ``x`` and ``y``
  (``round_shift(x_n, guard)``, ``round_shift(y_n, guard)``), valid for one cycle per
  accepted request, in request order. A requester has one request in flight at a time and
  waits for its response, so it never needs to refuse one.

A server answers one port (:class:`IterativeCordic`, the core's own CORDIC) or many
(:class:`~.cordic_pipe.PipelinedCordic`, shared by a cluster of cores); the extender does not
know which, and the results are the same bits (both are :class:`hybrid_rrt.model.Cordic`).
"""

from __future__ import annotations

from amaranth import Module, Signal, signed
from amaranth.lib import data, stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..fixed import ANGLE
from ..model.cordic import Cordic
from .cordic import DEFAULT_UNROLL, CordicUnit

__all__ = ["CordicPort", "IterativeCordic"]


class CordicPort:
    """Layouts and the signature of a CORDIC port (see the module docstring)."""

    @staticmethod
    def request_layout(cordic, input_bits):
        """``mode``, ``a`` (``x`` or ``x0``), ``b`` (``y`` or ``theta``)."""
        return data.StructLayout(
            {
                "mode": 1,
                "a": signed(cordic.xy_width(input_bits)),
                "b": signed(max(input_bits + 1, ANGLE.width)),
            }
        )

    @staticmethod
    def response_layout(cordic, input_bits):
        """``angle``, ``x``, ``y``."""
        out = cordic.xy_width(input_bits) - cordic.guard + 1
        return data.StructLayout({"angle": signed(ANGLE.width), "x": signed(out), "y": signed(out)})

    class Signature(wiring.Signature):
        """A CORDIC port, seen from the requester.

        Parameters
        ----------
        cordic : Cordic
            The definition (its widths size the payloads).
        input_bits : int
            Vectoring inputs satisfy ``|x|, |y| < 2**input_bits``.
        """

        def __init__(self, cordic: Cordic, input_bits: int) -> None:
            if not isinstance(cordic, Cordic):
                raise TypeError(f"CORDIC must be a Cordic, not {cordic!r}")
            input_bits = check_int(input_bits, "Input bits", lo=1, hi=cordic.input_bits)
            self._cordic = cordic
            self._input_bits = input_bits
            super().__init__(
                {
                    "req": Out(stream.Signature(CordicPort.request_layout(cordic, input_bits))),
                    # no ready: a stream.Signature(always_ready=True) would make a constant port
                    "resp": In(
                        wiring.Signature(
                            {
                                "valid": Out(1),
                                "payload": Out(CordicPort.response_layout(cordic, input_bits)),
                            }
                        )
                    ),
                }
            )

        @property
        def cordic(self):
            return self._cordic

        @property
        def input_bits(self):
            return self._input_bits

        def __eq__(self, other):
            return (
                type(other) is type(self)
                and other.cordic == self.cordic
                and other.input_bits == self.input_bits
            )

        def __hash__(self):
            return hash((self._cordic, self._input_bits))

        def __repr__(self):
            return f"CordicPort.Signature({self._cordic!r}, input_bits={self._input_bits})"


class IterativeCordic(wiring.Component):
    """One port served by an iterative :class:`~.cordic.CordicUnit` (a core's own CORDIC).

    A request is taken when the unit is idle; its response follows
    :attr:`~.cordic.CordicUnit.latency` cycles later (the unit's :mod:`.handshake`: ``done`` is
    the response's ``valid`` while a request is pending).

    Parameters
    ----------
    cordic : Cordic
    input_bits : int
    unroll : int
        Micro-rotations per cycle (1 or 2).

    Members
    -------
    port : In(CordicPort.Signature)
    """

    def __init__(
        self, cordic: Cordic | None = None, *, input_bits: int = 17, unroll: int = DEFAULT_UNROLL
    ) -> None:
        cordic = cordic if cordic is not None else Cordic()
        self._unit = CordicUnit(cordic, input_bits=input_bits, unroll=unroll)
        super().__init__({"port": In(CordicPort.Signature(cordic, input_bits))})

    @property
    def unit(self):
        return self._unit

    @property
    def latency(self):
        """Cycles from the request's transfer to its response."""
        return self._unit.latency

    def elaborate(self, platform):
        m = Module()
        m.submodules.unit = cu = self._unit
        req, resp = self.port.req, self.port.resp
        width = len(cu.x_in)
        pending = Signal()  # a request was taken and is not answered yet
        m.d.comb += [
            req.ready.eq(~cu.op.busy & ~pending),
            cu.op.start.eq(req.valid & req.ready),
            cu.mode.eq(req.payload.mode),
            cu.x_in.eq(req.payload.a[:width]),
            cu.y_in.eq(req.payload.b[:width]),
            cu.x0_in.eq(req.payload.a),
            cu.theta_in.eq(req.payload.b[: ANGLE.width]),
            resp.valid.eq(pending & cu.op.done),
            resp.payload.angle.eq(cu.angle),
            resp.payload.x.eq(cu.x_out),
            resp.payload.y.eq(cu.y_out),
        ]
        with m.If(resp.valid):
            m.d.sync += pending.eq(0)
        with m.If(cu.op.start):
            m.d.sync += pending.eq(1)
        return m
