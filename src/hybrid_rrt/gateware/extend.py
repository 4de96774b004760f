"""Kinematic extension (gateware of :mod:`hybrid_rrt.model.kinematics`).

One CORDIC does every trigonometric step in sequence, through a
:class:`~.cordic_port.CordicPort` (one request in flight at a time): the extender's own
:class:`~.cordic_port.IterativeCordic` (``cordic="internal"``), or a port to a
:class:`~.cordic_pipe.PipelinedCordic` shared with other cores (``cordic="external"``):

* differential: vector (heading to the sample), turn, rotate (the step) -- 2 CORDIC operations;
* quad-copter and fixed-wing: vector (azimuth, horizontal distance), gain correction, vector
  (elevation), [turn and climb], rotate (vertical step), prescale, rotate (horizontal step) --
  4 operations. Gain correction and prescale are one constant multiply (DSP48E1), used twice.

The step's prescaled start value ``prescale(step)`` is computed once at ``init`` by a
:class:`~.serial_mul.SerialMultiplier` (no DSP), so the 2-D core needs no multiplier here. When
the step is known at elaboration (``step=``: a system with its configuration built in), the value
is the model's :meth:`~hybrid_rrt.model.cordic.Cordic.prescale` as a constant and there is no
multiplier at all (60 LUT and 37 FF of the N = 64 core).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from amaranth import Const, Module, Mux, Signal, signed
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..fixed import ANGLE, COORD
from ..model.cordic import INV_GAIN_BITS, ROTATE_INPUT_BITS
from .cordic import DEFAULT_UNROLL, ROTATE, VECTOR, wrap_angle
from .cordic_port import CordicPort, IterativeCordic
from .handshake import Handshake
from .records import position_layout, state_layout
from .serial_mul import SerialMultiplier

if TYPE_CHECKING:
    from ..model.kinematics import Kinematics

__all__ = ["Extender"]


def _clamp(v, a):
    return Mux(v > a, a, Mux(v < -a, -a, v))


class Extender(wiring.Component):
    """Extends a node towards a sample, bit-exact with the model's ``kinematics.extend``.

    Parameters
    ----------
    kinematics : Kinematics
        The robot (its CORDIC definition is used).
    input_bits : int
        Coordinate differences satisfy ``|d| < 2**input_bits``.
    unroll : int
        CORDIC micro-rotations per cycle (1 or 2) of the internal CORDIC.
    cordic : str
        "internal": an :class:`~.cordic_port.IterativeCordic` of its own; "external": the
        member ``cordic`` (a :class:`~.cordic_port.CordicPort` requester) goes to a shared one.
    step : int or None
        The step (raw, ``0 <= step < 2**14``) if it is fixed at elaboration: ``prescale(step)``
        is then a constant and the member ``step`` is ignored. None: the member ``step``.

    Members
    -------
    init : In(1)
        Compute ``prescale(step)``; ``ready`` rises when done.
    step, max_turn, max_climb, max_gamma : In
        Raw parameters (held while running; unused ones ignored).
    op : In(Handshake.Signature())
        One extension (:mod:`.handshake`): ``start`` is taken while ``ready``; ``done`` is high
        from the end of an extension until the next ``start``.
    node : In(state), sample : In(position)
        The operands, held from ``op.start`` until ``op.done``.
    ready : Out(1)
        Idle and initialised.
    new : Out(state)
        The new state, valid while ``op.done``.
    cordic : Out(CordicPort.Signature) (only with ``cordic="external"``)
    """

    def __init__(
        self,
        kinematics: Kinematics,
        *,
        input_bits: int = 17,
        unroll: int = DEFAULT_UNROLL,
        cordic: str = "internal",
        step: int | None = None,
    ) -> None:
        if cordic not in ("internal", "external"):
            raise ValueError(f"CORDIC must be internal or external, not {cordic!r}")
        if step is not None:
            step = check_int(step, "Step", lo=0, hi=(1 << ROTATE_INPUT_BITS) - 1)
        self._x0 = None if step is None else kinematics.cordic.prescale(step)
        self._kin = kinematics
        self._server = (
            IterativeCordic(kinematics.cordic, input_bits=input_bits, unroll=unroll)
            if cordic == "internal"
            else None
        )
        self._input_bits = input_bits
        port = (
            {"cordic": Out(CordicPort.Signature(kinematics.cordic, input_bits))}
            if cordic == "external"
            else {}
        )
        super().__init__(
            {
                **port,
                "init": In(1),
                "step": In(signed(COORD.width)),
                "max_turn": In(signed(ANGLE.width)),
                "max_climb": In(signed(ANGLE.width)),
                "max_gamma": In(signed(ANGLE.width)),
                "op": In(Handshake.Signature()),
                "node": In(state_layout(kinematics)),
                "sample": In(position_layout(kinematics.dims)),
                "ready": Out(1),
                "new": Out(state_layout(kinematics)),
            }
        )

    @property
    def cordic_unit(self):
        """The internal :class:`~.cordic.CordicUnit` (None with an external CORDIC)."""
        return self._server.unit if self._server is not None else None

    def elaborate(self, platform):
        m = Module()
        kin = self._kin
        c = kin.cordic
        g = c.guard
        if self._server is not None:
            m.submodules.cordic = server = self._server
            port = wiring.flipped(server.port)
        else:
            port = self.cordic
        req, resp = port.req, port.resp
        initialised = Signal()
        if self._x0 is None:
            m.submodules.pre = pre = SerialMultiplier(ROTATE_INPUT_BITS, INV_GAIN_BITS)
            x0 = Signal(signed(c.xy_width(self._input_bits)))  # prescale(step)
            m.d.comb += [pre.a.eq(self.step[:ROTATE_INPUT_BITS]), pre.b.eq(c.inv_gain)]
        else:
            x0 = Const(self._x0, signed(c.xy_width(self._input_bits)))
        node = self.node
        smp = self.sample
        three_d = kin.dims == 3
        fixed_wing = kin.name == "fixedwing"

        pre_shift = INV_GAIN_BITS - g
        new = self.new
        angle = resp.payload.angle
        got = resp.valid  # the response to the request in flight

        # Registers between CORDIC operations.
        psi = Signal(signed(ANGLE.width))  # azimuth (fixed-wing: minus the heading) / new heading
        dth = Signal(signed(ANGLE.width))  # heading to the sample minus the heading (2-D)
        gam = Signal(signed(ANGLE.width))  # elevation / new flight-path angle
        h = Signal(signed(c.xy_width(self._input_bits)))
        v = Signal(signed(ROTATE_INPUT_BITS + 2))  # the vertical step, |v| <= step
        rxy = Signal(signed(self._input_bits + 1))
        gam_lo = Signal(signed(ANGLE.width + 1))  # fixed-wing: gamma -/+ max_climb
        gam_hi = Signal(signed(ANGLE.width + 1))

        if three_d:
            # One constant multiply: gain correction (17-bit shift) and prescale (7-bit shift).
            mul_in = Signal(signed(self._input_bits + 2))
            product = Signal(signed(len(mul_in) + INV_GAIN_BITS + 1))
            m.d.comb += product.eq(mul_in * c.inv_gain)

        # Differences and new positions, exact modulo 2**w: |sample - node| < 2**input_bits
        # and a new position is a map position plus a step below 2**14.
        w = self._input_bits + 1
        pw = max(self._input_bits, 15) + 2

        def diff(a, f):
            d = Signal(signed(w), name=f"d_{f}")
            m.d.comb += d.eq(smp[a][:w] - getattr(node, f)[:w])
            return d

        def moved(f, delta):
            v = Signal(signed(pw), name=f"new_{f}")
            m.d.comb += v.eq(getattr(node, f)[:pw] + delta)
            return v

        def go(mode, a, b, then):
            """Request an operation (held until taken), then wait in state ``then``."""
            m.d.comb += [
                req.valid.eq(1),
                req.payload.mode.eq(mode),
                req.payload.a.eq(a),
                req.payload.b.eq(b),
            ]
            with m.If(req.ready):
                m.next = then

        with m.FSM() as fsm:
            with m.State("IDLE"):
                m.d.comb += self.ready.eq(initialised & ~self.init)
                with m.If(self.init):
                    if self._x0 is None:
                        m.d.comb += pre.op.start.eq(1)
                        m.d.sync += initialised.eq(0)
                        m.next = "PRESCALE"
                    else:  # a constant: ready from the next cycle
                        m.d.sync += initialised.eq(1)
                with m.Elif(self.op.start & initialised):
                    m.d.sync += self.op.done.eq(0)
                    m.next = "VEC1_START"
                    go(VECTOR, diff(0, "x"), diff(1, "y"), "VEC1")
            with m.State("VEC1_START"):  # the request was not taken at once
                go(VECTOR, diff(0, "x"), diff(1, "y"), "VEC1")
            if self._x0 is None:
                with m.State("PRESCALE"):
                    with m.If(pre.op.done):
                        m.d.sync += [
                            x0.eq((pre.p + (1 << (pre_shift - 1))) >> pre_shift),
                            initialised.eq(1),
                        ]
                        m.next = "IDLE"
            if not three_d:
                with m.State("VEC1"):
                    # The heading change is split over two registered steps (wrap the
                    # difference; clamp, add, wrap) so no path chains four adders.
                    with m.If(got):
                        m.d.sync += dth.eq(wrap_angle(angle - node.theta))
                        m.next = "TURN"
                with m.State("TURN"):
                    m.d.sync += psi.eq(wrap_angle(node.theta + _clamp(dth, self.max_turn)))
                    m.next = "ROT_START"
                with m.State("ROT_START"):
                    go(ROTATE, x0, psi, "ROT")
                with m.State("ROT"):
                    with m.If(got):
                        m.d.sync += [
                            new.x.eq(moved("x", resp.payload.x)),
                            new.y.eq(moved("y", resp.payload.y)),
                            new.theta.eq(psi),
                            self.op.done.eq(1),
                        ]
                        m.next = "IDLE"
            else:
                with m.State("VEC1"):
                    with m.If(got):
                        m.d.comb += mul_in.eq(resp.payload.x)
                        m.d.sync += [
                            # fixed-wing: the azimuth minus the heading, wrapped (the first
                            # half of the turn; the second is in VEC2)
                            psi.eq(wrap_angle(angle - node.psi) if fixed_wing else angle),
                            rxy.eq((product + (1 << (INV_GAIN_BITS - 1))) >> INV_GAIN_BITS),
                        ]
                        m.next = "VEC2_START"
                with m.State("VEC2_START"):
                    if fixed_wing:  # the climb's bounds (node held: repeating is harmless)
                        m.d.sync += [
                            gam_lo.eq(node.gamma - self.max_climb),
                            gam_hi.eq(node.gamma + self.max_climb),
                        ]
                    go(VECTOR, rxy, diff(2, "z"), "VEC2")
                with m.State("VEC2"):
                    with m.If(got):
                        if fixed_wing:
                            # gamma + clamp(target - gamma, c) == clamp of target to
                            # [gamma - c, gamma + c] (c >= 0): two clamps, no adder, here.
                            target = _clamp(angle, self.max_gamma)
                            climbed = Mux(
                                target > gam_hi, gam_hi, Mux(target < gam_lo, gam_lo, target)
                            )
                            m.d.sync += [
                                psi.eq(wrap_angle(node.psi + _clamp(psi, self.max_turn))),
                                gam.eq(climbed),
                            ]
                        else:
                            m.d.sync += gam.eq(angle)
                        m.next = "ROT1_START"
                with m.State("ROT1_START"):
                    go(ROTATE, x0, gam, "ROT1")
                with m.State("ROT1"):
                    with m.If(got):
                        m.d.comb += mul_in.eq(resp.payload.x)
                        m.d.sync += [
                            h.eq((product + (1 << (pre_shift - 1))) >> pre_shift),
                            v.eq(resp.payload.y),
                        ]
                        m.next = "ROT2_START"
                with m.State("ROT2_START"):
                    go(ROTATE, h, psi, "ROT2")
                with m.State("ROT2"):
                    with m.If(got):
                        m.d.sync += [
                            new.x.eq(moved("x", resp.payload.x)),
                            new.y.eq(moved("y", resp.payload.y)),
                            new.z.eq(moved("z", v)),
                            self.op.done.eq(1),
                        ]
                        if fixed_wing:
                            m.d.sync += [new.psi.eq(psi), new.gamma.eq(gam)]
                        m.next = "IDLE"
        # An extension runs in every state but these two.
        idle = fsm.ongoing("IDLE") | (fsm.ongoing("PRESCALE") if self._x0 is None else 0)
        m.d.comb += self.op.busy.eq(~idle)
        return m
