"""Write-network blocks in amaranth.sim: arbiter (exhaustive), POLL, FIFO, hierarchy, roadmap."""

import re

import pytest
from amaranth import unsigned

from hybrid_rrt.gateware.hierarchy import HierarchicalNetwork, tree_shape
from hybrid_rrt.gateware.poll import Poll
from hybrid_rrt.gateware import roadmap
from hybrid_rrt.gateware.roadmap import BankedMemory, Roadmap, paper_memory_bits
from hybrid_rrt.gateware.stream_fifo import StreamFifo
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, wait_for


def test_tree_shape():
    assert tree_shape(1) == []
    # the paper's binary tree
    assert tree_shape(4, 2) == [[(0, 1), (2, 3)], [(4, 5)]]
    assert tree_shape(5, 2) == [[(0, 1), (2, 3)], [(5, 6)], [(7, 4)]]
    # the default: 4-way POLLs, a short last group, a lone stream passed up
    assert tree_shape(4) == [[(0, 1, 2, 3)]]
    assert tree_shape(6) == [[(0, 1, 2, 3), (4, 5)], [(6, 7)]]
    assert tree_shape(9) == [[(0, 1, 2, 3), (4, 5, 6, 7)], [(9, 10, 8)]]
    for n in range(1, 70):
        binary = tree_shape(n, 2)
        assert sum(len(lv) for lv in binary) == n - 1  # a binary tree: N - 1 POLLs
        quad = tree_shape(n)
        assert sum(len(g) - 1 for lv in quad for g in lv) == n - 1  # every stream merged once
        assert all(2 <= len(g) <= 4 for lv in quad for g in lv)
    assert [len(lv) for lv in tree_shape(64)] == [16, 4, 1]  # 21 nodes, 5 of them FIFOs
    net = HierarchicalNetwork(unsigned(8), 64)
    assert (net.polls, net.fifos, net.capacity) == (21, 5, 1 + 2 * 16)
    net = HierarchicalNetwork(unsigned(8), 64, radix=2, fifo_depth=4)
    assert (net.polls, net.fifos, net.capacity) == (63, 31, 1 + 5 * 4)
    assert HierarchicalNetwork(unsigned(8), 1).capacity == 0
    with pytest.raises(ValueError, match="Number of inputs must be a positive integer, not 0"):
        tree_shape(0)
    with pytest.raises(ValueError, match="Tree radix must be an integer from 2 to 16, not 1"):
        tree_shape(4, 1)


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


@pytest.mark.parametrize(
    "n,radix", [(1, 4), (2, 4), (3, 4), (5, 4), (8, 4), (17, 4), (3, 2), (5, 2), (8, 2)]
)
def test_hierarchy_delivers_everything_in_order(n, radix):
    shape = unsigned(16)
    dut = HierarchicalNetwork(shape, n, fifo_depth=4, radix=radix)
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


@pytest.mark.parametrize("registered", [True, False])
def test_four_way_poll_visits_each_child_in_turn(registered):
    """Children 0, 1, 3 always valid, child 2 never: the turn still visits child 2 (isochronal
    polling), so the output runs 0, 1, -, 3, 0, 1, -, 3; a stall keeps the turn."""
    dut = Poll(unsigned(8), 4, registered=registered)

    async def tb(ctx):
        for k in (0, 1, 3):
            ctx.set(dut.i[k].valid, 1)
            ctx.set(dut.i[k].payload, 10 + k)
        ctx.set(dut.o.ready, 1)
        seen = []
        for cycle in range(12):
            if cycle == 5:
                ctx.set(dut.o.ready, 0)
            if cycle == 7:
                ctx.set(dut.o.ready, 1)
            await ctx.delay(1e-10)
            if ctx.get(dut.o.valid) and ctx.get(dut.o.ready):
                seen.append(ctx.get(dut.o.payload))
            await ctx.tick()
        return seen

    async def check(ctx):
        seen = await tb(ctx)
        assert seen.count(10) >= 2 and seen.count(11) >= 2 and seen.count(13) >= 2
        # in polling order, never two records of one child in a row while the others wait
        assert all(a != b for a, b in zip(seen, seen[1:]))

    simulate(dut, check, watch=[(dut.o, "o")])
    with pytest.raises(ValueError, match="POLL ways must be an integer from 2 to 16, not 1"):
        Poll(unsigned(8), 1)


@pytest.mark.parametrize("ports,target", [(1, 50), (3, 70), (4, 33), (7, 100)])
def test_roadmap_all_ports_at_once_and_target(ports, target):
    _roadmap_run(Roadmap(unsigned(16), ports=ports, depth=128), ports, target)


@pytest.mark.parametrize("ports,target", [(1, 50), (3, 70), (3, 120)])
def test_roadmap_banks_of_rows(monkeypatch, ports, target):
    # rows of at most 8 records: deep banks are built of rows (60 = 7 x 8 + 4, 13 = 8 + 5,
    # a row that is no power of two)
    monkeypatch.setattr(roadmap, "MAX_ROW_BITS", 3)
    monkeypatch.setattr(roadmap, "MIN_ROW_BITS", 1)
    assert roadmap.bank_rows(13) == [(0, 8), (8, 5)]
    depths = [60, 13, 64][:ports] if ports > 1 else [60]
    dut = Roadmap(unsigned(16), ports=ports, depth=128, port_depths=depths)
    _roadmap_run(dut, ports, target)


def _roadmap_run(dut, ports, target):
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
        assert n == min(target, sum(min(60, d) for d in dut.memory.depths))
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
