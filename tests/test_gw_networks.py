"""Write-network blocks in amaranth.sim: arbiter (exhaustive), POLL, FIFO, hierarchy, roadmap."""

import random

import pytest
from amaranth import unsigned

from hybrid_rrt.gateware.arbiter import WriteArbiter, arbiter_reference
from hybrid_rrt.gateware.hierarchy import HierarchicalNetwork, tree_shape
from hybrid_rrt.gateware.poll import Poll
from hybrid_rrt.gateware.roadmap import BankedMemory, Roadmap, paper_memory_bits
from hybrid_rrt.gateware.stream_fifo import StreamFifo
from hybrid_rrt.sim.amsim import simulate


@pytest.mark.parametrize("m", list(range(1, 11)))
def test_arbiter_exhaustive(m):
    dut = WriteArbiter(m, count_bits=8)

    async def tb(ctx):
        for remaining in sorted({0, 1, m // 2, m, m + 3}):
            ctx.set(dut.remaining, remaining)
            for req in range(1 << m):
                ctx.set(dut.request, req)
                await ctx.delay(1e-9)
                bits = [(req >> i) & 1 for i in range(m)]
                grants, offsets, count = arbiter_reference(bits, remaining)
                g = ctx.get(dut.grant)
                assert [(g >> i) & 1 for i in range(m)] == [int(x) for x in grants], (req,)
                got_off = ctx.get(dut.offset)
                for i in range(m):
                    if bits[i]:
                        assert got_off[i] == offsets[i], (req, i)
                assert ctx.get(dut.count) == count
    simulate(dut, tb)


@pytest.mark.parametrize("m", [13, 32, 64])
def test_arbiter_random_large(m):
    dut = WriteArbiter(m, count_bits=8)
    rng = random.Random(m)
    assert dut.groups == -(-m // 6)

    async def tb(ctx):
        for k in range(400):
            density = rng.choice([0.05, 0.5, 0.95, 1.0])
            bits = [int(rng.random() < density) for _ in range(m)]
            remaining = rng.choice([0, 3, m // 3, m, 200])
            ctx.set(dut.request, sum(b << i for i, b in enumerate(bits)))
            ctx.set(dut.remaining, remaining)
            await ctx.delay(1e-9)
            grants, offsets, count = arbiter_reference(bits, remaining)
            g = ctx.get(dut.grant)
            assert [(g >> i) & 1 for i in range(m)] == [int(x) for x in grants]
            off = ctx.get(dut.offset)
            assert all(off[i] == offsets[i] for i in range(m) if bits[i])
            assert ctx.get(dut.count) == count
    simulate(dut, tb)


def test_tree_shape():
    assert tree_shape(1) == []
    assert tree_shape(4) == [[(0, 1), (2, 3)], [(4, 5)]]
    assert tree_shape(5) == [[(0, 1), (2, 3)], [(5, 6)], [(7, 4)]]
    for n in range(1, 70):
        polls = sum(len(lv) for lv in tree_shape(n))
        assert polls == n - 1                      # a binary tree: N - 1 POLLs and FIFOs
    with pytest.raises(ValueError, match="Number of inputs must be a positive integer, not 0"):
        tree_shape(0)


async def _produce(ctx, s, items, rng, p_valid, stop=None):
    for item in items:
        while True:
            if stop is not None and ctx.get(stop):       # the consumer is full: give up
                ctx.set(s.valid, 0)
                return
            valid = rng.random() < p_valid
            ctx.set(s.valid, valid)
            ctx.set(s.payload, item)
            await ctx.delay(1e-10)
            ready = ctx.get(s.ready)
            await ctx.tick()
            if valid and ready:
                break
    ctx.set(s.valid, 0)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_hierarchy_delivers_everything_in_order(n):
    shape = unsigned(16)
    dut = HierarchicalNetwork(shape, n, fifo_depth=4)
    rng = random.Random(n)
    per = 40
    items = {k: [(k << 8) | j for j in range(per)] for k in range(n)}
    got = []

    def producer(k):
        async def tb(ctx):
            await _produce(ctx, dut.i[k], items[k], random.Random(k), 0.6 if k % 2 else 1.0)
        return tb

    async def consumer(ctx):
        cycles = 0
        while len(got) < n * per and cycles < 20000:
            ready = rng.random() < 0.5                 # backpressure: FIFOs fill up
            ctx.set(dut.o.ready, ready)
            await ctx.delay(1e-10)
            if ready and ctx.get(dut.o.valid):
                got.append(ctx.get(dut.o.payload))
            await ctx.tick()
            cycles += 1
        assert len(got) == n * per
        for k in range(n):
            assert [v for v in got if v >> 8 == k] == items[k]      # each producer's order
        assert sorted(got) == sorted(sum(items.values(), []))     # exactly once
    simulate(dut, consumer, *[producer(k) for k in range(n)])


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
        assert seen[:6] == [1, 2, 1, 2, 1, 2]           # one child per cycle, cyclically
    simulate(dut, tb)
    with pytest.raises(ValueError, match="Depth must be a positive integer, not 0"):
        StreamFifo(unsigned(8), 0)


@pytest.mark.parametrize("ports,target", [(1, 50), (3, 70), (4, 33), (7, 100)])
def test_roadmap_all_ports_at_once_and_target(ports, target):
    dut = Roadmap(unsigned(16), ports=ports, depth=128)
    rng = random.Random(ports)
    items = {p: [(p << 8) | j for j in range(60)] for p in range(ports)}

    def producer(p):
        async def tb(ctx):
            await _produce(ctx, dut.i[p], items[p], random.Random(p), 1.0 if p < 2 else 0.7,
                           stop=dut.full)
        return tb

    async def reader(ctx):
        ctx.set(dut.target, target)
        for _ in range(2000):
            await ctx.tick()
            if ctx.get(dut.full):
                break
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
            assert mine == items[p][:len(mine)]          # prefixes, in order
    simulate(dut, reader, *[producer(p) for p in range(ports)])


def test_banked_memory_validation_and_paper_size():
    with pytest.raises(ValueError, match="Banks must be a power of two of at least 3"):
        BankedMemory(unsigned(8), depth=16, ports=3, banks=2)
    # 400 * F KB for F = 3 is 9.8 Mbit: twice the xc7z020's 4.9 Mbit of block RAM
    assert paper_memory_bits(3) == 9_830_400 and paper_memory_bits(3) > 140 * 36 * 1024
