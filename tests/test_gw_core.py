"""The whole RRT core in amaranth.sim against the model: records bit for bit, full, rerun."""

import pytest

from hybrid_rrt.gateware.core import RrtCore, config_value
from hybrid_rrt.gateware.records import record_from_const
from hybrid_rrt.maps import builtin_map
from hybrid_rrt.model import RrtCore as ModelCore, make_kinematics, plan_exploration
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, stream_get, wait_for


def _config(kin_name, mp, n=4, core=1, capacity=64, seed=3):
    kin = make_kinematics(kin_name)
    grid = builtin_map(mp, dims=kin.dims)
    plan = plan_exploration(grid, kin, n, seed=seed, capacity=capacity, nodes=n * capacity)
    return plan.configs[core]


@pytest.mark.parametrize(
    "kin_name,mp", [("differential", "map1"), ("quadcopter", "map2"), ("fixedwing", "map3")]
)
def test_core_matches_model_until_full(kin_name, mp):
    cfg = _config(kin_name, mp, capacity=48)
    want = ModelCore(cfg).grow(cfg.capacity)
    assert len(want) == cfg.capacity
    dut = RrtCore.from_config(cfg, core_bits=2)
    rng = stimulus_rng(5, "backpressure")

    async def tb(ctx):
        ctx.set(dut.config, config_value(cfg))
        for run in range(2):  # a second run repeats the sequence from scratch
            ctx.set(dut.start, 1)
            await ctx.tick()
            ctx.set(dut.start, 0)
            got = []
            for _ in range(cfg.capacity):
                rec = await stream_get(
                    ctx, dut.nodes, ready_prob=0.4 if run else 1.0, rng=rng, timeout=200_000
                )
                got.append(record_from_const(rec, cfg.kinematics))
            assert got == want
            await wait_for(ctx, dut.done)
            assert ctx.get(dut.full) and not ctx.get(dut.busy)
            model = ModelCore(cfg)
            model.grow(cfg.capacity)
            assert ctx.get(dut.samples) == model.stats.samples
            assert ctx.get(dut.rejections) == model.stats.rejections

    (rules,) = simulate(dut, tb, watch=[(dut.nodes, "nodes")])
    assert rules.transfers == 2 * cfg.capacity and rules.stalls > 0


def test_core_stop_between_samples():
    cfg = _config("differential", "map1", capacity=64)
    want = ModelCore(cfg).grow(20)
    dut = RrtCore.from_config(cfg, core_bits=2)

    async def tb(ctx):
        ctx.set(dut.config, config_value(cfg))
        ctx.set(dut.start, 1)
        await ctx.tick()
        ctx.set(dut.start, 0)
        got = []
        for _ in range(20):
            got.append(record_from_const(await stream_get(ctx, dut.nodes), cfg.kinematics))
        ctx.set(dut.stop, 1)
        await wait_for(ctx, dut.done, timeout=5000)
        ctx.set(dut.stop, 0)
        assert got == want and not ctx.get(dut.full)

    simulate(dut, tb, watch=[(dut.nodes, "nodes")])
