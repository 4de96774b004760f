"""Iterative CORDIC unit (gateware of :mod:`hybrid_rrt.model.cordic`).

One unit does both modes. It performs ``unroll`` micro-rotations per clock (1 or 2), so an
operation takes ``1 + iterations / unroll`` cycles from ``op.start`` to ``op.done`` (the
:mod:`.handshake`). (Registering the rounded outputs in a cycle of their own was measured: at
unroll 2 the longest path is the two chained micro-rotations, 27 cells either way, and the
extra cycle per operation cost the N = 64 core 1.9 cycles per node and 57 LUT.) The iteration
shifts ``x >> i`` and ``y >> i`` are barrel shifters; the arctangent table is a ROM of
``iterations`` constants. Iterative rather than pipelined: an RRT core needs one operation at a
time (its next operation depends on this one's result), and a 16-stage pipeline would cost
about 16 times the adders for a throughput nothing uses. ``unroll=2`` halves the cycles for
about twice the adders and shifters.

Rotation takes the *prescaled* start value ``x0 = prescale(r)`` (``r / K`` with the guard bits,
see the model); the 2-D core computes it once per run for its constant step length. Vectoring
outputs the angle and ``round_shift(x_n, guard)``; a 3-D core multiplies that by ``inv_gain``
for the magnitude.
"""

from __future__ import annotations

from amaranth.hdl import Value, ValueLike

from amaranth import Array, Cat, Const, Module, Mux, Signal, signed
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..fixed import ANGLE, HALF_PI, PI, TWO_PI
from ..model.cordic import Cordic
from .handshake import Handshake

__all__ = ["CordicUnit", "VECTOR", "ROTATE", "DEFAULT_UNROLL", "micro_rotation", "wrap_angle"]

VECTOR = 0
ROTATE = 1


def wrap_angle(v: Value) -> Value:
    """The model's wrap into [-pi, pi] of a sum of two angles (raw Q3.13): one conditional add
    or subtract of 2*pi."""
    return Mux(v > PI, v - TWO_PI, Mux(v < -PI, v + TWO_PI, v))


def micro_rotation(
    mode: ValueLike,
    x: Value,
    y: Value,
    z: Value,
    x_shifted: ValueLike,
    y_shifted: ValueLike,
    atan: ValueLike,
) -> tuple[Value, Value, Value]:
    """One CORDIC micro-rotation ``(x', y', z')`` of the model, as expressions:
    ``sigma = +1`` when (vector and y >= 0) or (rotate and z < 0), then
    ``x' = x + sigma (y >> i)``, ``y' = y - sigma (x >> i)``, ``z' = z + sigma atan[i]`` with
    the shifted values and ``atan[i]`` given (a barrel shifter's output or fixed wiring). One
    adder-subtractor each: a - b = a + ~b + 1, the 1 a carry-in (:func:`add_carry`)."""
    sigma = Mux(mode == VECTOR, y >= 0, z < 0)
    return (
        add_carry(x, Mux(sigma, y_shifted, ~y_shifted), ~sigma),
        add_carry(y, Mux(sigma, ~x_shifted, x_shifted), sigma),
        add_carry(z, Mux(sigma, atan, ~atan), ~sigma),
    )


def add_carry(a: Value, b: ValueLike, carry: ValueLike) -> Value:
    """``a + b + carry`` modulo ``2**len(a)``, signed, for ``b`` as wide as ``a`` and a
    one-bit ``carry``: one adder with ``carry`` as its carry-in, since ``(2a + 1) + (2b +
    carry)`` has ``a + b + carry`` above its bit 0. Written as ``a + b + carry``, Yosys makes a
    three-operand ``$macc`` with LUT levels in front of the carry chain: the shared CORDIC
    measured 1,814 LUT that way and 1,573 this way (8 ports, README, "Core v2")."""
    a, b, carry = Value.cast(a), Value.cast(b), Value.cast(carry)
    if len(b) != len(a) or len(carry) != 1:
        raise ValueError(
            f"Operands must be {len(a)} bits and a 1-bit carry, not {len(b)} and {len(carry)}"
        )
    total = Cat(Const(1, 1), a) + Cat(carry, b)
    return total[1 : len(a) + 1].as_signed()


#: Micro-rotations per clock of every design unless chosen otherwise. 2: at 1 a 2-D extension
#: (about 40 cycles) is the core's bottleneck, at 2 the search side (about 30 cycles per sample)
#: is, and unroll 2 measured the smaller area-time product (N = 64 core on Map 1: 3,186 LUT x
#: 47.78 cycles per node against 2,906 x 59.36 at unroll 1; README, "Core v2").
DEFAULT_UNROLL = 2


class CordicUnit(wiring.Component):
    """A CORDIC, bit-exact with :class:`hybrid_rrt.model.Cordic`.

    Parameters
    ----------
    cordic : Cordic
        The model definition (iterations, guard bits).
    input_bits : int
        Vectoring inputs satisfy ``|x|, |y| < 2**input_bits``; sizes the datapath.
    unroll : int
        Micro-rotations per cycle, 1 or 2 (``iterations`` must be a multiple).

    Members
    -------
    op : In(Handshake.Signature())
        One operation (:mod:`.handshake`): ``start`` latches the operands and begins (ignored
        while ``busy``); ``done`` is high from the end of an operation until the next
        ``start``.
    mode : In(1)
        ``VECTOR`` (0) or ``ROTATE`` (1).
    x_in, y_in : In(signed(input_bits + 1))
        Vectoring operands.
    x0_in : In(signed)
        Rotation start value ``prescale(r)``.
    theta_in : In(signed(16))
        Rotation angle (raw Q3.13, in [-pi, pi]).
    angle : Out(signed(16))
        Vectoring result.
    x_out, y_out : Out(signed)
        ``round_shift(x_n, guard)``, ``round_shift(y_n, guard)``.
    """

    def __init__(
        self, cordic: Cordic | None = None, *, input_bits: int = 18, unroll: int = DEFAULT_UNROLL
    ) -> None:
        cordic = cordic if cordic is not None else Cordic()
        if not isinstance(cordic, Cordic):
            raise TypeError(f"CORDIC must be a Cordic, not {cordic!r}")
        unroll = check_int(unroll, "Unroll")
        if unroll not in (1, 2):
            raise ValueError(f"Unroll must be 1 or 2, not {unroll!r}")
        if cordic.iterations % unroll:
            raise ValueError(
                f"Iterations ({cordic.iterations}) must be a multiple of the "
                f"unroll factor ({unroll})"
            )
        input_bits = check_int(input_bits, "Input bits", lo=1, hi=cordic.input_bits)
        self._cordic = cordic
        self._input_bits = input_bits
        self._unroll = unroll
        xy = cordic.xy_width(input_bits)
        self._xy_width = xy
        super().__init__(
            {
                "op": In(Handshake.Signature()),
                "mode": In(1),
                "x_in": In(signed(input_bits + 1)),
                "y_in": In(signed(input_bits + 1)),
                "x0_in": In(signed(xy)),
                "theta_in": In(signed(ANGLE.width)),
                "angle": Out(signed(ANGLE.width)),
                "x_out": Out(signed(xy - cordic.guard + 1)),
                "y_out": Out(signed(xy - cordic.guard + 1)),
            }
        )

    @property
    def cordic(self):
        return self._cordic

    @property
    def unroll(self):
        return self._unroll

    @property
    def latency(self):
        """Cycles from ``op.start`` to ``op.done``."""
        return 1 + self._cordic.iterations // self._unroll

    def elaborate(self, platform):
        m = Module()
        c = self._cordic
        g = c.guard
        n = c.iterations
        xy_w, z_w = self._xy_width, c.z_width
        x = Signal(signed(xy_w))
        y = Signal(signed(xy_w))
        z = Signal(signed(z_w))
        mode = Signal()
        it = Signal(range(n + 1))
        atan = Array(Const(a, signed(z_w)) for a in c.atan_table)
        pi_g = Const(c.pi_internal, signed(z_w))

        # Load (on start): pre-rotation by pi for vectoring, quadrant fold for rotation.
        # One negator serves both modes: x starts as +-(x_in << g) or +-x0.
        neg = self.x_in < 0
        vz = Mux(neg, Mux(self.y_in >= 0, pi_g, -pi_g), 0)
        hi = self.theta_in > HALF_PI
        lo = self.theta_in < -HALF_PI
        x_src = Mux(self.mode == VECTOR, self.x_in << g, self.x0_in)
        flip = Mux(self.mode == VECTOR, neg, hi | lo)
        x_load = Signal(signed(xy_w))
        m.d.comb += x_load.eq(Mux(flip, -x_src, x_src))
        vy = Mux(neg, -self.y_in, self.y_in) << g
        rz = (self.theta_in << g) + Mux(hi, -pi_g, Mux(lo, pi_g, 0))

        # Micro-rotations (barrel-shifted operands)
        xs, ys, zs = x, y, z
        for u in range(self._unroll):
            i = it + u
            ysh = Signal(signed(xy_w), name=f"ysh{u}")
            xsh = Signal(signed(xy_w), name=f"xsh{u}")
            m.d.comb += [ysh.eq(ys >> i), xsh.eq(xs >> i)]
            nx = Signal(signed(xy_w), name=f"x{u}")
            ny = Signal(signed(xy_w), name=f"y{u}")
            nz = Signal(signed(z_w), name=f"z{u}")
            ex, ey, ez = micro_rotation(mode, xs, ys, zs, xsh, ysh, atan[i])
            m.d.comb += [nx.eq(ex), ny.eq(ey), nz.eq(ez)]
            xs, ys, zs = nx, ny, nz

        half = 1 << (g - 1)
        ang = Signal(signed(z_w - g + 1))
        m.d.comb += ang.eq((z + half) >> g)
        m.d.comb += [
            self.angle.eq(wrap_angle(ang)),
            self.x_out.eq((x + half) >> g),
            self.y_out.eq((y + half) >> g),
        ]

        with m.FSM():
            with m.State("IDLE"):
                with m.If(self.op.start):
                    m.d.sync += [mode.eq(self.mode), it.eq(0), self.op.done.eq(0), x.eq(x_load)]
                    with m.If(self.mode == VECTOR):
                        m.d.sync += [y.eq(vy), z.eq(vz)]
                    with m.Else():
                        m.d.sync += [y.eq(0), z.eq(rz)]
                    m.next = "RUN"
            with m.State("RUN"):
                m.d.comb += self.op.busy.eq(1)
                m.d.sync += [x.eq(xs), y.eq(ys), z.eq(zs), it.eq(it + self._unroll)]
                with m.If(it == n - self._unroll):
                    m.d.sync += self.op.done.eq(1)
                    m.next = "IDLE"
        return m
