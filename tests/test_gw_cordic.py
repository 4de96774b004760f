"""Gateware CORDIC against the model, both modes, both unroll factors (amaranth.sim).

Random vectors and rotations come from fixed, printed seeds; the ``slow`` sweep checks
``1500 * HYBRID_RRT_SCALE`` of each per unroll factor.
"""

import pytest

from hybrid_rrt.fixed import HALF_PI, PI
from hybrid_rrt.gateware.cordic import ROTATE, VECTOR, CordicUnit, add_carry
from hybrid_rrt.model.cordic import Cordic
from hybrid_rrt.sim import scale, stimulus_rng
from hybrid_rrt.sim.amsim import simulate, wait_for

NAMED_VECTORS = [
    (256, 0),
    (0, 256),
    (-256, 0),
    (0, -256),
    (-256, 1),
    (-256, -1),
    (0, 0),
    (1, 0),
    (-1, 0),
    (2**15, -(2**15)),
    (-(2**15), 2**15 - 1),
    (181, 181),
]
NAMED_ROTATIONS = [
    (256, 0),
    (256, PI),
    (256, -PI),
    (4096, HALF_PI),
    (4096, HALF_PI + 1),
    (4096, -HALF_PI),
    (4096, -HALF_PI - 1),
    (0, 1234),
    (2**14 - 1, 7),
]


@pytest.mark.parametrize("unroll", [1, 2])
def test_cordic_unit_matches_model(unroll):
    _check(unroll, 150, unroll, named=True)


@pytest.mark.slow
@pytest.mark.parametrize("unroll", [1, 2])
def test_cordic_unit_sweep(unroll):
    _check(unroll, 1500 * scale(), 100 + unroll)


def _check(unroll, count, seed, named=False):
    model = Cordic()
    dut = CordicUnit(model, input_bits=17, unroll=unroll)
    rng = stimulus_rng(seed, f"unroll {unroll}")
    vecs = (NAMED_VECTORS if named else []) + [
        (rng.randrange(-(2**16), 2**16), rng.randrange(-(2**16), 2**16)) for _ in range(count)
    ]
    rots = (NAMED_ROTATIONS if named else []) + [
        (rng.randrange(0, 2**14), rng.randrange(-PI, PI + 1)) for _ in range(count)
    ]

    async def run(ctx, mode, **inputs):
        ctx.set(dut.mode, mode)
        for k, v in inputs.items():
            ctx.set(getattr(dut, k), v)
        ctx.set(dut.op.start, 1)
        await ctx.tick()
        ctx.set(dut.op.start, 0)
        n = await wait_for(ctx, dut.op.done)
        assert n + 1 == dut.latency

    async def tb(ctx):
        for x, y in vecs:
            await run(ctx, VECTOR, x_in=x, y_in=y)
            assert (ctx.get(dut.angle), ctx.get(dut.x_out)) == model.vector_raw(x, y), (x, y)
        for r, th in rots:
            await run(ctx, ROTATE, x0_in=model.prescale(r), theta_in=th)
            assert (ctx.get(dut.x_out), ctx.get(dut.y_out)) == model.rotate(r, th), (r, th)

    simulate(dut, tb)


def test_cordic_unit_parameters():
    with pytest.raises(ValueError, match="Unroll must be 1 or 2, not 3"):
        CordicUnit(Cordic(), unroll=3)
    with pytest.raises(
        ValueError,
        match=r"Iterations \(15\) must be a multiple of the unroll "
        r"factor \(2\)",
    ):
        CordicUnit(Cordic(15), unroll=2)
    assert CordicUnit(Cordic(), unroll=2).latency == 7


def test_add_carry_is_the_wrapped_sum():
    """``add_carry(a, b, c)`` is ``a + b + c`` wrapped into ``len(a)`` signed bits: named edge
    cases (both signs' extremes, each carry, the wrap) and random operands."""
    from amaranth import Elaboratable, Module, Signal, signed

    w = 9
    lo, hi = -(2 ** (w - 1)), 2 ** (w - 1) - 1

    class Adder(Elaboratable):
        def __init__(self):
            self.a, self.b = Signal(signed(w)), Signal(signed(w))
            self.c, self.s = Signal(), Signal(signed(w))

        def elaborate(self, platform):
            m = Module()
            m.d.comb += self.s.eq(add_carry(self.a, self.b, self.c))
            return m

    def wrap(v):
        return (v - lo) % 2**w + lo

    named = [(a, b, c) for a in (lo, -1, 0, 1, hi) for b in (lo, -1, 0, 1, hi) for c in (0, 1)]
    rng = stimulus_rng(7, "add_carry")
    cases = named + [
        (rng.randint(lo, hi), rng.randint(lo, hi), rng.randint(0, 1)) for _ in range(300)
    ]
    dut = Adder()

    async def tb(ctx):
        for a, b, c in cases:
            ctx.set(dut.a, a)
            ctx.set(dut.b, b)
            ctx.set(dut.c, c)
            await ctx.delay(1e-9)
            assert ctx.get(dut.s) == wrap(a + b + c), (a, b, c)

    simulate(dut, tb)


def test_add_carry_widths():
    from amaranth import Const, Signal, signed

    with pytest.raises(
        ValueError, match=r"^Operands must be 8 bits and a 1-bit carry, not 7 and 1$"
    ):
        add_carry(Signal(signed(8)), Signal(signed(7)), Const(1, 1))
    with pytest.raises(
        ValueError, match=r"^Operands must be 8 bits and a 1-bit carry, not 8 and 2$"
    ):
        add_carry(Signal(signed(8)), Signal(signed(8)), Signal(2))
