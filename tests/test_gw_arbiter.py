"""The write arbiter (the 2^M-case table) in amaranth.sim.

* a tight round (room below the margin) from a held request vector grants exactly what
  :func:`arbiter_reference` grants: every request vector for M = 1 to 10, each with several
  amounts of room (exhaustive), and random vectors for M up to 65;
* with room, every request is granted in its cycle (M records per cycle: the combinatorial
  path's saturation throughput), and the count follows two cycles behind;
* under random requesters that hold ``valid`` until granted, the count never exceeds the limit,
  every grant answers a request, and the run ends with exactly ``min(offered, limit)`` records.
"""

import pytest

from hybrid_rrt.gateware.arbiter import TABLE_INPUTS, WriteArbiter, arbiter_reference
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate


async def _clear(ctx, dut, limit):
    ctx.set(dut.limit, limit)
    ctx.set(dut.clear, 1)
    await ctx.tick()
    ctx.set(dut.clear, 0)


async def _round(ctx, dut, m, vector, limit, cycles):
    """Hold ``vector``'s requests (each until granted) for ``cycles``; the granted set."""
    await _clear(ctx, dut, limit)
    pending, granted = vector, 0
    for _ in range(cycles):
        ctx.set(dut.request, pending)
        g = ctx.get(dut.grant)
        assert g & ~pending == 0, "a grant without a request"
        assert g & granted == 0, "a record granted twice"
        granted |= g
        pending &= ~g
        await ctx.tick()
    ctx.set(dut.request, 0)
    await ctx.tick().repeat(3)
    return granted


def _reference(m, vector, room):
    grants, _, count = arbiter_reference([(vector >> i) & 1 for i in range(m)], room)
    return sum(int(g) << i for i, g in enumerate(grants)), count


def _round_cycles(m):
    """Clear, the mode change and the count's lag, a walk over every group, slack."""
    return 8 + 2 * -(-m // TABLE_INPUTS)


@pytest.mark.parametrize("m", list(range(1, 11)))
def test_tight_round_is_the_table_exhaustive(m):
    dut = WriteArbiter(m, count_bits=10)
    rooms = sorted({0, 1, m // 2, m - 1, m, m + 1})

    async def tb(ctx):
        for room in rooms:
            for vector in range(1 << m):
                want, count = _reference(m, vector, room)
                got = await _round(ctx, dut, m, vector, room, _round_cycles(m))
                assert got == want, (vector, room)
                assert ctx.get(dut.count) == count and ctx.get(dut.full) == (count >= room)

    simulate(dut, tb)


@pytest.mark.parametrize("m", [13, 32, 64, 65])
def test_tight_round_random_large(m):
    dut = WriteArbiter(m, count_bits=10)
    rng = stimulus_rng(m, "arbiter-round")

    async def tb(ctx):
        for _ in range(60):
            density = rng.choice([0.05, 0.5, 0.95, 1.0])
            vector = sum(int(rng.random() < density) << i for i in range(m))
            room = rng.choice([0, 1, 3, m // 3, m - 1, m, 2 * m])
            want, count = _reference(m, vector, room)
            got = await _round(ctx, dut, m, vector, room, _round_cycles(m))
            assert got == want and ctx.get(dut.count) == count

    simulate(dut, tb)


@pytest.mark.parametrize("m", [1, 6, 24, 65])
def test_saturation_every_request_every_cycle(m):
    """All M requesters offer a record every cycle: M records per cycle while there is room,
    then exactly the limit."""
    dut = WriteArbiter(m, count_bits=16)
    limit = 40 * m + 7

    async def tb(ctx):
        await _clear(ctx, dut, limit)
        ctx.set(dut.request, (1 << m) - 1)
        granted, full_rate = 0, 0
        for _ in range(60 + 2 * limit // m):
            g = ctx.get(dut.grant)
            n = bin(g).count("1")
            granted += n
            full_rate += n == m
            await ctx.tick()
        assert granted == limit and ctx.get(dut.count) == limit and ctx.get(dut.full)
        assert full_rate >= limit // m - 4  # M per cycle but the last few rounds

    simulate(dut, tb)


@pytest.mark.parametrize("m,seed", [(3, 1), (8, 2), (24, 3), (65, 4)])
def test_random_requesters_hold_valid_and_limit_holds(m, seed):
    dut = WriteArbiter(m, count_bits=16)
    rng = stimulus_rng(seed, "arbiter-requesters")
    per = 30
    limit = rng.randrange(1, m * per)

    async def tb(ctx):
        await _clear(ctx, dut, limit)
        left = [per] * m
        pending = 0
        total = 0
        for _ in range(m * per * 4 + 200):
            for i in range(m):  # raise valid at random; hold it once raised
                if not pending >> i & 1 and left[i] and rng.random() < 0.3:
                    pending |= 1 << i
            ctx.set(dut.request, pending)
            g = ctx.get(dut.grant)
            assert g & ~pending == 0
            for i in range(m):
                if g >> i & 1:
                    left[i] -= 1
            total += bin(g).count("1")
            pending &= ~g
            assert ctx.get(dut.count) <= total <= limit
            await ctx.tick()
        assert total == min(limit, m * per) == ctx.get(dut.count)

    simulate(dut, tb)
