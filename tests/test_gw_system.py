"""Whole systems in amaranth.sim: N cores, each architecture, roadmap checked with the model."""

import re

import pytest

from hybrid_rrt.gateware.records import record_from_const
from hybrid_rrt.gateware.system import RrtSystem, split_cores
from hybrid_rrt.model import check_roadmap
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.amsim import simulate, wait_for


@pytest.mark.parametrize("arch,m", [("hierarchical", None), ("combinatorial", None), ("hybrid", 2)])
def test_system_roadmap_passes_check(arch, m):
    sc = Scenario(map="map1", kinematics="differential", n=4, seed=2, nodes=120, capacity=64)
    plan = sc.plan()
    dut = RrtSystem(plan, arch=arch, m=m)
    target = 120

    async def tb(ctx):
        ctx.set(dut.target, target)
        for k, cfg in enumerate(plan.configs):
            ctx.set(dut.seeds[k], cfg.seed)
        await ctx.tick().repeat(300)  # cores clear their box tables after reset
        ctx.set(dut.start, 1)
        await ctx.tick()
        ctx.set(dut.start, 0)
        await wait_for(ctx, dut.done, timeout=200_000)
        assert not ctx.get(dut.incomplete)
        n = ctx.get(dut.count)
        assert n == target
        cycles = ctx.get(dut.cycles)
        assert cycles > 0
        recs = []
        for a in range(n):
            ctx.set(dut.r_addr, a)
            await ctx.tick()
            recs.append(record_from_const(ctx.get(dut.r_data), plan.kinematics))
        res = check_roadmap(recs, plan)
        assert res.ok, res.errors
        assert sum(res.nodes_per_core) == target and min(res.nodes_per_core) >= 1

    simulate(dut, tb)


def test_runtime_config_all():
    """Every field from the config inputs: the same roadmap as the built-in configuration."""
    from hybrid_rrt.gateware.core import config_value

    sc = Scenario(map="map1", kinematics="differential", n=2, seed=9, nodes=60, capacity=64)
    plan = sc.plan()
    dut = RrtSystem(plan, arch="combinatorial", runtime_config="all")

    async def tb(ctx):
        ctx.set(dut.target, 60)
        for k, cfg in enumerate(plan.configs):
            ctx.set(dut.config[k], config_value(cfg))
        await ctx.tick().repeat(100)
        ctx.set(dut.start, 1)
        await ctx.tick()
        ctx.set(dut.start, 0)
        await wait_for(ctx, dut.done, timeout=100_000)
        recs = []
        for a in range(ctx.get(dut.count)):
            ctx.set(dut.r_addr, a)
            await ctx.tick()
            recs.append(record_from_const(ctx.get(dut.r_data), plan.kinematics))
        assert len(recs) == 60 and check_roadmap(recs, plan).ok

    simulate(dut, tb)
    with pytest.raises(ValueError, match="Runtime config must be seeds or all, not 'some'"):
        RrtSystem(plan, arch="combinatorial", runtime_config="some")


def test_split_cores():
    assert split_cores("hierarchical", 5) == ()
    assert split_cores("combinatorial", 3) == (0, 1, 2)
    assert split_cores("hybrid", 6, 0) == () and split_cores("hybrid", 6, 6) == tuple(range(6))
    assert split_cores("hybrid", 6, comb_cores=[4, 1]) == (1, 4)
    with pytest.raises(
        ValueError,
        match=re.escape(
            "A hybrid with M = 2 of N = 6 needs its combinatorial cores (comb_cores; "
            "hybrid_rrt.planning.combinatorial_cores picks them)"
        ),
    ):
        split_cores("hybrid", 6, 2)
    with pytest.raises(ValueError, match="A hybrid system needs M"):
        split_cores("hybrid", 4)
    with pytest.raises(ValueError, match="2 combinatorial cores given for M = 3"):
        split_cores("hybrid", 4, 3, comb_cores=[0, 1])
    with pytest.raises(ValueError, match="A combinatorial system has M = N = 4, not 2"):
        split_cores("combinatorial", 4, 2)


def test_units_module():
    """The units a simulation build converts apart are the submodules the system otherwise
    has (the same names), and the parameter is checked."""
    from amaranth.hdl import Fragment

    from hybrid_rrt.gateware.unused import mark_used

    plan = Scenario(map="map1", kinematics="differential", n=8, nodes=100).plan()
    inline = RrtSystem(plan, arch="hybrid", m=2, cordic_share=4, collision_share=2)
    names = {name for _, name, _ in Fragment.get(inline, None).subfragments}
    assert set(inline.units) == names - {"network"}
    assert {n.rstrip("0123456789") for n in inline.units} == {"core", "cordic", "collision", "map"}
    bundled = RrtSystem(plan, arch="hybrid", m=2, units_module="rrt_units")
    names = {name for _, name, _ in Fragment.get(bundled, None).subfragments}
    assert names == {"network", "units"}
    mark_used(bundled.units)  # converted apart in a simulation build, not here
    with pytest.raises(TypeError, match=r"^Units module must be a module name or None, not 3$"):
        RrtSystem(plan, arch="hierarchical", units_module=3)
    with pytest.raises(ValueError, match=r"^Units module must be a non-empty module name$"):
        RrtSystem(plan, arch="hierarchical", units_module="")
