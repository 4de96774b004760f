"""Write-network blocks in amaranth.sim: arbiter (exhaustive), POLL, FIFO, hierarchy, roadmap."""

import re

import pytest
from amaranth import unsigned

from hybrid_rrt.gateware.hierarchy import HierarchicalNetwork, tree_shape
from hybrid_rrt.gateware.poll import Poll
from hybrid_rrt.gateware.roadmap import BankedMemory, Roadmap, paper_memory_bits
from hybrid_rrt.gateware.stream_fifo import StreamFifo
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, wait_for


def test_tree_shape():
    assert tree_shape(1) == []
    assert tree_shape(4) == [[(0, 1), (2, 3)], [(4, 5)]]
    assert tree_shape(5) == [[(0, 1), (2, 3)], [(5, 6)], [(7, 4)]]
    for n in range(1, 70):
        polls = sum(len(lv) for lv in tree_shape(n))
        assert polls == n - 1  # a binary tree: N - 1 POLLs and FIFOs
    with pytest.raises(ValueError, match="Number of inputs must be a positive integer, not 0"):
        tree_shape(0)


async def _produce(ctx, s, items, rng, p_valid, stop=None):
    """Offer ``items`` in order on stream ``s`` under the stream rule: before each item a random
    number of idle cycles (``valid`` is raised with probability ``p_valid`` per cycle), then
    ``valid`` and the payload held until the transfer. ``stop`` (the consumer is full and takes
    nothing more) ends the producer, which leaves its offer standing."""
    for item in items:
        while rng.random() >= p_valid:  # idle before raising valid
            if stop is not None and ctx.get(stop):
                return
            await ctx.tick()
        ctx.set(s.payload, item)
        ctx.set(s.valid, 1)
        while True:
            if stop is not None and ctx.get(stop):  # never taken: keep valid, give up
                return
            await ctx.delay(1e-10)
            ready = ctx.get(s.ready)
            await ctx.tick()
            if ready:
                break
        ctx.set(s.valid, 0)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_hierarchy_delivers_everything_in_order(n):
    shape = unsigned(16)
    dut = HierarchicalNetwork(shape, n, fifo_depth=4)
    rng = stimulus_rng(n)
    per = 40
    items = {k: [(k << 8) | j for j in range(per)] for k in range(n)}
    got = []

    def producer(k):
        async def tb(ctx):
            await _produce(
                ctx, dut.i[k], items[k], stimulus_rng(k, f"producer {k}"), 0.6 if k % 2 else 1.0
            )

        return tb

    async def consumer(ctx):
        cycles = 0
        while len(got) < n * per and cycles < 20000:
            ready = rng.random() < 0.5  # backpressure: FIFOs fill up
            ctx.set(dut.o.ready, ready)
            await ctx.delay(1e-10)
            if ready and ctx.get(dut.o.valid):
                got.append(ctx.get(dut.o.payload))
            await ctx.tick()
            cycles += 1
        assert len(got) == n * per
        for k in range(n):
            assert [v for v in got if v >> 8 == k] == items[k]  # each producer's order
        assert sorted(got) == sorted(sum(items.values(), []))  # exactly once

    (rules,) = simulate(dut, consumer, *[producer(k) for k in range(n)], watch=[(dut.o, "o")])
    assert rules.transfers == n * per and rules.stalls > 0  # backpressure was exercised


def test_poll_alternates_and_fifo_depth_validation():
    dut = Poll(unsigned(8))

    async def tb(ctx):
        ctx.set(dut.a.valid, 1)
        ctx.set(dut.b.valid, 1)
        ctx.set(dut.a.payload, 1)
        ctx.set(dut.b.payload, 2)
        ctx.set(dut.o.ready, 1)
        seen = []
        for _ in range(8):
            await ctx.tick()
            if ctx.get(dut.o.valid):
                seen.append(ctx.get(dut.o.payload))
        assert seen[:6] == [1, 2, 1, 2, 1, 2]  # one child per cycle, cyclically

    simulate(dut, tb, watch=[(dut.o, "o")])
    with pytest.raises(ValueError, match="Depth must be a positive integer, not 0"):
        StreamFifo(unsigned(8), 0)


@pytest.mark.parametrize("ports,target", [(1, 50), (3, 70), (4, 33), (7, 100)])
def test_roadmap_all_ports_at_once_and_target(ports, target):
    dut = Roadmap(unsigned(16), ports=ports, depth=128)
    rng = stimulus_rng(ports)
    items = {p: [(p << 8) | j for j in range(60)] for p in range(ports)}

    def producer(p):
        async def tb(ctx):
            await _produce(
                ctx,
                dut.i[p],
                items[p],
                stimulus_rng(p, f"producer {p}"),
                1.0 if p < 2 else 0.7,
                stop=dut.full,
            )

        return tb

    async def reader(ctx):
        ctx.set(dut.target, target)
        for _ in range(2000):
            await ctx.tick()
            if ctx.get(dut.full):
                break
        await wait_for(ctx, dut.settled, timeout=4 * ports + 8)
        n = ctx.get(dut.count)
        assert n == min(target, ports * 60)
        got = []
        for a in range(n):
            ctx.set(dut.r_addr, a)
            await ctx.tick()
            got.append(ctx.get(dut.r_data))
        assert len(set(got)) == n
        for p in range(ports):
            mine = [v for v in got if v >> 8 == p]
            assert mine == items[p][: len(mine)]  # prefixes, in order
        assert got == sorted(got)  # bank-major: port 0's records first

    simulate(dut, reader, *[producer(p) for p in range(ports)])


def test_banked_memory_validation_and_paper_size():
    with pytest.raises(
        ValueError, match=re.escape("Bank depths must name at least one bank, not ()")
    ):
        BankedMemory(unsigned(8), depths=())
    with pytest.raises(ValueError, match=re.escape("4 port depths given for 3 ports")):
        Roadmap(unsigned(8), ports=3, depth=16, port_depths=[4, 4, 4, 4])
    mem = BankedMemory(unsigned(8), depths=[3, 5, 8])
    assert (mem.depth, mem.storage, mem.ports) == (16, 16, 3)
    # each port's bank holds at most the roadmap's depth
    assert Roadmap(unsigned(8), ports=2, depth=10, port_depths=[64, 4]).memory.depths == (10, 4)
    # 400 * F KB for F = 3 is 9.8 Mbit: twice the xc7z020's 4.9 Mbit of block RAM
    assert paper_memory_bits(3) == 9_830_400 and paper_memory_bits(3) > 140 * 36 * 1024
