"""Gateware collision checker against check_edge on random maps (amaranth.sim)."""

import numpy as np
import pytest
from amaranth import Module
from amaranth.lib import wiring

from hybrid_rrt.gateware.collision import CollisionChecker
from hybrid_rrt.gateware.mapmem import MapMemory
from hybrid_rrt.maps import OccupancyGrid
from hybrid_rrt.model.collision import check_edge
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, wait_for


class Harness(wiring.Component):
    def __init__(self, grid):
        self.checker = CollisionChecker(grid.shape)
        self.mapmem = MapMemory(grid)
        super().__init__({})

    def elaborate(self, platform):
        m = Module()
        m.submodules.checker = self.checker
        m.submodules.mapmem = self.mapmem
        wiring.connect(m, self.checker.map, self.mapmem.port0)
        return m


@pytest.mark.parametrize("shape,seed", [((24, 20), 1), ((16, 16, 5), 2), ((5, 7), 3)])
def test_checker_matches_model(shape, seed):
    rng = stimulus_rng(seed)
    blocked = np.random.default_rng(seed).random(shape[::-1]) < 0.2
    grid = OccupancyGrid(blocked)
    h = Harness(grid)
    free_cells = [tuple(int(v) for v in c[::-1]) for c in np.argwhere(~blocked)]
    cases = []
    for k in range(220):
        cell = rng.choice(free_cells)
        p0 = tuple(cc * 256 + rng.randrange(256) for cc in cell)
        if k % 11 == 0:
            p0 = tuple(cc * 256 for cc in cell)  # on a cell corner
        step = rng.choice([64, 256, 700, 1500])
        p1 = tuple(v + rng.randrange(-step, step + 1) for v in p0)
        if k % 13 == 0:
            p1 = tuple(v + 256 * rng.choice([-2, 0, 2]) for v in p0)  # through corners
        cases.append((p0, p1))

    async def tb(ctx):
        total = 0
        for p0, p1 in cases:
            free, reads = check_edge(blocked, shape, p0, p1)
            ctx.set(h.checker.p0, list(p0))
            ctx.set(h.checker.p1, list(p1))
            ctx.set(h.checker.op.start, 1)
            await ctx.tick()
            ctx.set(h.checker.op.start, 0)
            await wait_for(ctx, h.checker.op.done)
            total += reads
            assert ctx.get(h.checker.free) == free, (p0, p1)
            assert ctx.get(h.checker.reads) == total, (p0, p1)

    simulate(h, tb)
