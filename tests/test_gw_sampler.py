"""Gateware sampler and serial multiplier against the model (amaranth.sim)."""

import pytest

from hybrid_rrt.gateware.sampler import Sampler
from hybrid_rrt.gateware.serial_mul import SerialMultiplier
from hybrid_rrt.model.sampler import Region, Sampler as ModelSampler
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, stream_get, wait_for


@pytest.mark.parametrize("a_width,b_width", [(16, 18), (7, 5), (1, 1), (14, 17)])
def test_serial_multiplier(a_width, b_width):
    dut = SerialMultiplier(a_width, b_width)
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
