"""The collision server against check_edge: shared by two cores with random request gaps, and
alone with the bare checker's timing (amaranth.sim)."""

import random

import numpy as np
import pytest
from amaranth import Module
from amaranth.lib import wiring

from hybrid_rrt.gateware.collision import CollisionChecker
from hybrid_rrt.gateware.collision_port import CollisionPort, CollisionServer
from hybrid_rrt.gateware.mapmem import MapMemory
from hybrid_rrt.maps import OccupancyGrid
from hybrid_rrt.model.collision import check_edge
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, stream_put


class Shared(wiring.Component):
    """A server of ``ports`` ports on the map's memory."""

    def __init__(self, grid, ports):
        self.server = CollisionServer(grid.shape, ports=ports)
        self.mapmem = MapMemory(grid)
        super().__init__({})

    def elaborate(self, platform):
        m = Module()
        m.submodules.server = self.server
        m.submodules.mapmem = self.mapmem
        wiring.connect(m, self.server.map, self.mapmem.port0)
        return m


class Beside(wiring.Component):
    """A one-port server and a bare checker on two copies of the map, the same edges."""

    def __init__(self, grid):
        self.server = CollisionServer(grid.shape, ports=1)
        self.checker = CollisionChecker(grid.shape)
        self.mem0, self.mem1 = MapMemory(grid), MapMemory(grid)
        super().__init__({})

    def elaborate(self, platform):
        m = Module()
        m.submodules.server, m.submodules.checker = self.server, self.checker
        m.submodules.mem0, m.submodules.mem1 = self.mem0, self.mem1
        wiring.connect(m, self.server.map, self.mem0.port0)
        wiring.connect(m, self.checker.map, self.mem1.port0)
        return m


def _map_and_edges(shape, seed, count):
    rng = stimulus_rng(seed)
    blocked = np.random.default_rng(seed).random(shape[::-1]) < 0.2
    free_cells = [tuple(int(v) for v in c[::-1]) for c in np.argwhere(~blocked)]
    edges = []
    for k in range(count):
        cell = rng.choice(free_cells)
        p0 = tuple(cc * 256 + rng.randrange(256) for cc in cell)
        step = rng.choice([64, 256, 700, 1500])
        p1 = tuple(v + rng.randrange(-step, step + 1) for v in p0)
        if k % 13 == 0:
            p1 = tuple(v + 256 * rng.choice([-2, 0, 2]) for v in p0)  # through corners
        edges.append((p0, p1))
    return blocked, edges


@pytest.mark.parametrize("shape,seed", [((24, 20), 11), ((16, 16, 5), 12)])
def test_two_ports_share_one_checker(shape, seed):
    blocked, edges = _map_and_edges(shape, seed, 240)
    h = Shared(OccupancyGrid(blocked), 2)
    ports = h.server.port
    answers = [0, 0]

    def requester(j):
        mine = edges[j::2]
        rng = random.Random(seed * 10 + j)

        async def tb(ctx):
            for p0, p1 in mine:
                payload = {"p0": list(p0), "p1": list(p1)}
                await stream_put(ctx, ports[j].req, payload, valid_prob=0.4, rng=rng)
                for _ in range(1000):  # the answer, a pulse, after the transfer
                    if ctx.get(ports[j].resp.valid):
                        break
                    await ctx.tick()
                else:
                    raise AssertionError(f"port {j}: no answer for {(p0, p1)}")
                want, _ = check_edge(blocked, shape, p0, p1)
                assert ctx.get(ports[j].resp.free) == want, (j, p0, p1)
                await ctx.tick()

        return tb

    waited = [0]

    async def count(ctx):  # every pulse is an answer to a request in flight: one each
        signals = [ports[0].resp.valid, ports[1].resp.valid]
        signals += [ports[j].req.valid & ~ports[j].req.ready for j in (0, 1)]
        async for *_, v0, v1, w0, w1 in ctx.tick().sample(*signals):
            answers[0] += v0
            answers[1] += v1
            waited[0] += w0 | w1

    simulate(h, requester(0), requester(1), processes=[count])
    assert answers == [len(edges[0::2]), len(edges[1::2])]
    assert waited[0] > 100  # the ports did contend: requests waited for the other's check


def test_one_port_answers_when_the_bare_checker_is_done():
    shape = (24, 20)
    blocked, edges = _map_and_edges(shape, 13, 120)
    h = Beside(OccupancyGrid(blocked))
    port, chk = h.server.port[0], h.checker

    async def tb(ctx):
        for p0, p1 in edges:
            ctx.set(port.req.payload, {"p0": list(p0), "p1": list(p1)})
            ctx.set(port.req.valid, 1)
            ctx.set(chk.p0, list(p0))
            ctx.set(chk.p1, list(p1))
            ctx.set(chk.op.start, 1)
            await ctx.delay(1e-10)
            assert ctx.get(port.req.ready)  # taken at once, as the checker's start
            await ctx.tick()
            ctx.set(port.req.valid, 0)
            ctx.set(chk.op.start, 0)
            for _ in range(1000):
                await ctx.delay(1e-10)
                done = ctx.get(chk.op.done)
                assert ctx.get(port.resp.valid) == done, (p0, p1)
                if done:
                    break
                await ctx.tick()
            assert (
                ctx.get(port.resp.free)
                == ctx.get(chk.free)
                == check_edge(blocked, shape, p0, p1)[0]
            )
            await ctx.tick()

    simulate(h, tb)


def test_server_and_port_refuse_bad_parameters():
    with pytest.raises(ValueError) as exc:
        CollisionServer((16, 16), ports=9)
    assert str(exc.value) == "Ports must be an integer from 1 to 8, not 9"
    with pytest.raises(ValueError) as exc:
        CollisionPort.Signature(4)
    assert str(exc.value) == "Dims must be 2 or 3, not 4"
    assert CollisionPort.Signature(2) == CollisionPort.Signature(2) != CollisionPort.Signature(3)
