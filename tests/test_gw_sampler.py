"""Gateware sampler and serial multiplier against the model (amaranth.sim)."""

import pytest

from hybrid_rrt.gateware.sampler import Sampler
from hybrid_rrt.gateware.serial_mul import PacedMultiplier, SerialMultiplier
from hybrid_rrt.model.sampler import Region, Sampler as ModelSampler
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, stream_get, wait_for


@pytest.mark.parametrize("kind", [SerialMultiplier, PacedMultiplier])
@pytest.mark.parametrize("a_width,b_width", [(16, 18), (7, 5), (1, 1), (14, 17), (25, 18)])
def test_serial_multiplier(kind, a_width, b_width):
    """Both multipliers: the product of named edge cases and random operands, ``done`` exactly
    the serial multiplier's ``cycles`` after ``start`` (the paced one keeps its timing)."""
    dut = kind(a_width, b_width)
    assert dut.cycles == (a_width + 1) // 2 + 1
    rng = stimulus_rng(a_width * 100 + b_width)
    cases = [(0, 0), ((1 << a_width) - 1, (1 << b_width) - 1), (1, (1 << b_width) - 1)]
    cases += [(rng.getrandbits(a_width), rng.getrandbits(b_width)) for _ in range(40)]

    async def tb(ctx):
        for a, b in cases:
            ctx.set(dut.a, a)
            ctx.set(dut.b, b)
            ctx.set(dut.op.start, 1)
            await ctx.tick()
            ctx.set(dut.op.start, 0)
            n = await wait_for(ctx, dut.op.done)
            assert n + 1 == dut.cycles
            assert ctx.get(dut.p) == a * b, (a, b)

    simulate(dut, tb)


@pytest.mark.parametrize(
    "a_width,b_width,message",
    [
        (26, 10, "A 26 x 10-bit product does not fit one DSP48E1 (25 x 18 bits)"),
        (19, 19, "A 19 x 19-bit product does not fit one DSP48E1 (25 x 18 bits)"),
    ],
)
def test_paced_multiplier_refuses_what_one_dsp_cannot_take(a_width, b_width, message):
    with pytest.raises(ValueError) as exc:
        PacedMultiplier(a_width, b_width)
    assert str(exc.value) == message
    PacedMultiplier(18, 25)  # either way round


@pytest.mark.parametrize(
    "dims,seed,bias", [(2, 1, 0), (2, 0xDEADBEEF, 20000), (3, 12345, 0), (3, 0xFFFFFFFF, 65535)]
)
def test_sampler_matches_model(dims, seed, bias):
    rng = stimulus_rng(seed, "region and backpressure")
    lo = tuple(rng.randrange(0, 40 * 256) for _ in range(dims))
    hi = tuple(a + rng.randrange(1, (1 << 17) - a + 1) for a in lo)
    goal = tuple(rng.randrange(0, 1 << 16) for _ in range(dims)) if bias else None
    model = ModelSampler(seed, Region(lo, hi), goal=goal, goal_bias=bias)
    want = [model.next() for _ in range(60)]
    dut = Sampler(dims)

    async def tb(ctx):
        ctx.set(dut.seed, seed)
        ctx.set(dut.lo, list(lo))
        ctx.set(dut.hi, list(hi))
        ctx.set(dut.goal, list(goal or (0,) * dims))
        ctx.set(dut.goal_bias, bias)
        ctx.set(dut.load, 1)
        await ctx.tick()
        ctx.set(dut.load, 0)
        got = []
        for k in range(60):
            p = await stream_get(ctx, dut.sample, ready_prob=0.3 if k % 2 else 1.0, rng=rng)
            got.append(tuple(p[a] for a in range(dims)))
        assert got == want
        # reload restarts the same sequence
        ctx.set(dut.load, 1)
        await ctx.tick()
        ctx.set(dut.load, 0)
        p = await stream_get(ctx, dut.sample)
        assert tuple(p[a] for a in range(dims)) == want[0]

    (rules,) = simulate(dut, tb, watch=[(dut.sample, "sample", dut.load)])
    assert rules.transfers == 61 and rules.stalls > 0
