"""MapMemory's load port (issue 17): cells written through port 0 are read back by both ports,
the core's port 0 is untouched while the load port is idle, and bad parameters are refused."""

import numpy as np
import pytest
from amaranth.lib import wiring

from hybrid_rrt.gateware.mapmem import MapMemory
from hybrid_rrt.maps import OccupancyGrid
from hybrid_rrt.maps.builtin import builtin_map
from hybrid_rrt.sim.amsim import simulate


def test_load_port_writes_every_copy_cell_and_ports_read_it():
    grid = OccupancyGrid(np.zeros((8, 16), dtype=bool))  # 128 cells, all free
    dut = MapMemory(grid, ports=2, writable=True)
    rng = np.random.default_rng(17)
    new = rng.integers(0, 2, size=dut.depth).tolist()
    seen = {}

    async def tb(ctx):
        for addr, bit in enumerate(new):
            ctx.set(dut.load.addr, addr)
            ctx.set(dut.load.data, bit)
            ctx.set(dut.load.en, 1)
            ctx.set(dut.port0.addr, (addr + 5) % dut.depth)  # ignored while loading
            await ctx.tick()
        ctx.set(dut.load.en, 0)
        for addr in range(dut.depth):
            ctx.set(dut.port0.addr, addr)
            ctx.set(dut.port0.en, 1)
            ctx.set(dut.port1.addr, dut.depth - 1 - addr)
            ctx.set(dut.port1.en, 1)
            await ctx.tick()
            seen[addr, 0] = ctx.get(dut.port0.data)
            seen[dut.depth - 1 - addr, 1] = ctx.get(dut.port1.data)

    simulate(dut, tb)
    assert [seen[a, 0] for a in range(dut.depth)] == new
    assert [seen[a, 1] for a in range(dut.depth)] == new
    assert any(new) and not all(new)


def test_without_load_port_the_memory_holds_the_grid():
    grid = builtin_map("map3")
    dut = MapMemory(grid, ports=1)
    assert "load" not in dut.signature.members
    want = grid.storage_words()
    got = []

    async def tb(ctx):
        for addr in range(0, len(want), 97):
            ctx.set(dut.port0.addr, addr)
            ctx.set(dut.port0.en, 1)
            await ctx.tick()
            got.append((addr, ctx.get(dut.port0.data)))

    simulate(dut, tb)
    assert got == [(a, want[a]) for a in range(0, len(want), 97)]


def test_load_port_signature_and_errors():
    grid = builtin_map("map1")
    mem = MapMemory(grid, ports=2, writable=True)
    assert mem.addr_bits == 14 and mem.depth == 128 * 128 and mem.writable
    assert set(mem.signature.members) == {"port0", "port1", "load"}
    assert isinstance(mem.load, wiring.PureInterface) or hasattr(mem.load, "en")
    with pytest.raises(TypeError, match=r"^Writable must be a bool, not 1$"):
        MapMemory(grid, writable=1)
    with pytest.raises(
        ValueError,
        match=r"^Ports must be 1 or 2 \(a block RAM has two\), "
        r"not 3$",
    ):
        MapMemory(grid, ports=3, writable=True)
