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


def _records_by_cycle(dut, cfg, count, identity=None):
    """``(cycle, record)`` of the first ``count`` records of a run with ``nodes.ready`` high,
    the identity inputs (``identity="port"``) holding ``identity`` (default: the core's own)."""
    got = []

    async def tb(ctx):
        ctx.set(dut.config, config_value(cfg))
        for name, value in (identity or dut.identity_values()).items():
            ctx.set(getattr(dut, name), value)
        ctx.set(dut.nodes.ready, 1)
        ctx.set(dut.start, 1)
        await ctx.tick()
        ctx.set(dut.start, 0)
        cycle = 0
        while len(got) < count:
            if ctx.get(dut.nodes.valid):
                got.append((cycle, record_from_const(ctx.get(dut.nodes.payload), cfg.kinematics)))
            await ctx.tick()
            cycle += 1
            assert cycle < 100_000

    simulate(dut, tb)
    return got


@pytest.mark.parametrize("search", ["box", "scan"])
def test_identity_ports_give_the_built_in_cores_records_in_the_same_cycles(search):
    """A core with ``identity="port"`` whose inputs hold its number and box origin is the
    core with them built in, cycle for cycle (the simulation builds' cores,
    sim.hdl.system_build); inputs of another core give other records (they are used)."""
    cfg = _config("differential", "map1", core=2, capacity=64)
    other = _config("differential", "map1", core=0, capacity=64)
    assert cfg.boxes.origin != other.boxes.origin and cfg.boxes.dims == other.boxes.dims
    built_in = RrtCore.from_config(cfg, core_bits=2, search=search)
    port = RrtCore.from_config(cfg, core_bits=2, search=search, identity="port")
    assert built_in.identity_values() == {}
    want = _records_by_cycle(built_in, cfg, 40)
    assert [r for _, r in want] == ModelCore(cfg).grow(40)
    assert _records_by_cycle(port, cfg, 40) == want
    # the same design for the other core, so the same key; built in, two designs
    port_other = RrtCore.from_config(other, core_bits=2, search=search, identity="port")
    assert port_other.design_key == port.design_key
    built_other = RrtCore.from_config(other, core_bits=2, search=search)
    assert built_other.design_key != built_in.design_key
    wrong = _records_by_cycle(port, cfg, 40, identity=port_other.identity_values())
    assert {r.core for _, r in wrong} == {0}
    if search == "box":
        assert set(port.identity_values()) == {"core_id", "box_origin"}
        # core 0's origin under core 2's configuration: the boxes lie elsewhere, so the
        # searches read other boxes and take other cycles (the search stays exact: clamped to
        # the grid, every node is in some box)
        mixed = {**port.identity_values(), "box_origin": port_other.identity_values()["box_origin"]}
        moved = _records_by_cycle(port, cfg, 40, identity=mixed)
        assert [r for _, r in moved] == [r for _, r in want]
        assert [c for c, _ in moved] != [c for c, _ in want]
    else:
        assert set(port.identity_values()) == {"core_id"}


def test_design_key_names_every_parameter():
    """The key that decides which cores share one Verilog module names every constructor
    parameter, so a parameter added later cannot be left out of it (two cores that differ
    only in it would otherwise be built as one); and the parameters changed below each move
    it (the map, robot and box grid are compared whole; identity, tested above, moves it
    through the core number and box origin it leaves out)."""
    import inspect

    cfg = _config("differential", "map1", core=2, capacity=64)
    base = {
        "capacity": cfg.capacity,
        "boxes": cfg.boxes,
        "core_id": cfg.core_id,
        "core_bits": 2,
        "search": "box",
    }
    core = RrtCore(cfg.kinematics, cfg.grid, **base)
    params = set(inspect.signature(RrtCore.__init__).parameters) - {"self"}
    assert {name for name, _ in core.design_key} == params
    for change in [
        {"unroll": 1},
        {"instrument": True},
        {"step": 64},
        {"core_bits": 3},
        {"search": "scan"},
        {"core_id": 1},
        {"capacity": 128},
        {"map_port": "external"},
        {"cordic": "external"},
        {"collision": "external", "map_port": "external"},
    ]:
        other = RrtCore(cfg.kinematics, cfg.grid, **{**base, **change})
        assert other.design_key != core.design_key, change


def test_identity_must_be_built_in_or_port():
    cfg = _config("differential", "map1")
    with pytest.raises(ValueError, match=r"^Identity must be built-in or port, not 'ports'$"):
        RrtCore.from_config(cfg, identity="ports")
