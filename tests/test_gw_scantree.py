"""Gateware scan tree against the model's exact nearest node (amaranth.sim): index, squared
distance and the node's state, for 1 and 2 lanes, with ties, corners and candidates."""

import pytest
from test_gw_boxtree import query_with_candidate

from hybrid_rrt.gateware.scantree import ScanTreeUnit
from hybrid_rrt.model import make_kinematics
from hybrid_rrt.model.nearest import BoxGrid, BoxTree
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate


async def _op(ctx, dut, name, **inputs):
    """Operation ``name`` ("ins", "q" or "c") with its inputs; returns its cycles to ready."""
    port = getattr(dut, name)
    for k, v in inputs.items():
        ctx.set(getattr(port, k), v)
    ctx.set(port.start, 1)
    await ctx.tick()
    ctx.set(port.start, 0)
    cycles = 1
    while not ctx.get(dut.ready):
        await ctx.tick()
        cycles += 1
    return cycles


def _model(kin, extent):
    """A model tree (the exact nearest: least squared distance, ties to the lowest index)."""
    grid = BoxGrid((0,) * kin.dims, 8, tuple(max(1, extent >> 8) for _ in range(kin.dims)))
    return BoxTree(grid, 1024)


def _check(ctx, dut, kin, model, states, s, where):
    i, d2, _ = model.nearest(s)
    assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (i, d2), where
    got = ctx.get(dut.r.state)
    assert tuple(getattr(got, f) for f in kin.fields) == states[i], where


def _state(kin, pos, rng):
    return tuple(pos) + tuple(rng.randrange(-25736, 25737) for _ in kin.angle_fields)


@pytest.mark.parametrize(
    "kin_name,lanes,seed",
    [
        ("differential", 4, 1),
        ("differential", 2, 5),
        ("differential", 1, 2),
        ("quadcopter", 4, 3),
        ("fixedwing", 2, 4),
    ],
)
def test_scantree_against_model(kin_name, lanes, seed):
    """Random trees grown to capacity (odd and even counts), several queries after each
    insert, some samples outside the nodes' range; the query's cycles as documented."""
    rng = stimulus_rng(seed, "scan tree")
    kin = make_kinematics(kin_name)
    extent = 16 * 256
    capacity = 75
    dut = ScanTreeUnit(kin, capacity=capacity, coord_bits=12, lanes=lanes)
    model = _model(kin, extent)
    states = []

    async def tb(ctx):
        assert ctx.get(dut.ready)
        for k in range(capacity):
            pos = tuple(rng.randrange(0, extent) for _ in range(kin.dims))
            states.append(_state(kin, pos, rng))
            model.insert(pos)
            await _op(ctx, dut, "ins", state=dict(zip(kin.fields, states[-1])))
            assert ctx.get(dut.count) == k + 1
            assert ctx.get(dut.full) == (k + 1 == capacity)
            for _ in range(2):
                if rng.random() < 0.8:
                    s = tuple(rng.randrange(0, extent) for _ in range(kin.dims))
                else:
                    s = tuple(rng.randrange(-extent, 2 * extent) for _ in range(kin.dims))
                cycles = await _op(ctx, dut, "q", sample=list(s))
                _check(ctx, dut, kin, model, states, s, (k, s))
                reads = -(-(k + 1) // lanes)
                assert reads + 2 <= cycles <= lanes * reads + 5, (k, cycles)

    simulate(dut, tb)


@pytest.mark.parametrize("lanes", [1, 2, 4])
def test_scantree_ties_on_a_lattice(lanes):
    """Nodes on a 128-unit lattice (repeated positions too), samples on a 64-unit one: equal
    distances everywhere, which go to the lowest index."""
    rng = stimulus_rng(11, "scan tree ties")
    kin = make_kinematics("differential")
    extent = 8 * 256
    dut = ScanTreeUnit(kin, capacity=64, coord_bits=11, lanes=lanes)
    model = _model(kin, extent)
    states = []

    async def tb(ctx):
        for k in range(64):
            pos = tuple(rng.randrange(0, extent, 128) for _ in range(2))
            states.append(_state(kin, pos, rng))
            model.insert(pos)
            await _op(ctx, dut, "ins", state=dict(zip(kin.fields, states[-1])))
            for _ in range(3):
                s = tuple(rng.randrange(0, extent, 64) for _ in range(2))
                await _op(ctx, dut, "q", sample=list(s))
                _check(ctx, dut, kin, model, states, s, (k, s))

    simulate(dut, tb)


@pytest.mark.parametrize("kin_name", ["differential", "quadcopter"])
def test_scantree_samples_inside_at_the_exact_width(kin_name):
    """``samples_inside``: nodes and samples at the corners of [0, 2**coord_bits) (the largest
    distances, at the top of the exact width), then random ones."""
    rng = stimulus_rng(31, f"scan tree corners {kin_name}")
    kin = make_kinematics(kin_name)
    ndim = kin.dims
    cb = 13
    top = (1 << cb) - 1
    dut = ScanTreeUnit(kin, capacity=40, coord_bits=cb, samples_inside=True)
    assert len(dut.r.d2) == (ndim * top**2).bit_length()
    model = _model(kin, 1 << cb)
    corners = [tuple(top * ((k >> a) & 1) for a in range(ndim)) for k in range(1 << ndim)]
    states = []

    async def tb(ctx):
        for k in range(40):
            pos = corners[-1 - k] if k < len(corners) else None
            pos = pos or tuple(rng.randrange(0, top + 1) for _ in range(ndim))
            states.append(_state(kin, pos, rng))
            model.insert(pos)
            await _op(ctx, dut, "ins", state=dict(zip(kin.fields, states[-1])))
            samples = corners if k < 2 else []
            for s in samples + [tuple(rng.randrange(0, top + 1) for _ in range(ndim))]:
                await _op(ctx, dut, "q", sample=list(s))
                _check(ctx, dut, kin, model, states, s, (k, s))

    simulate(dut, tb)


def test_scantree_consider_after_a_query():
    """Query over n nodes, insert node n, consider it: the result of a query over n + 1 (the
    candidate on the sample itself every fifth time, so it wins)."""
    rng = stimulus_rng(21, "scan tree consider")
    kin = make_kinematics("differential")
    dut = ScanTreeUnit(kin, capacity=128, coord_bits=12)
    model = _model(kin, 8 * 256)

    async def tb(ctx):
        wins = 0
        for k in range(120):
            s = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            if k:
                await _op(ctx, dut, "q", sample=list(s))
            p = s if k % 5 == 0 else (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            model.insert(p)
            await _op(ctx, dut, "ins", state={"x": p[0], "y": p[1], "theta": 0})
            if k:
                cycles = await _op(ctx, dut, "c", index=k, state={"x": p[0], "y": p[1]})
                assert cycles == 4
                i, d2, _ = model.nearest(s)
                assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (i, d2), k
                wins += i == k
        assert wins >= 20

    simulate(dut, tb)


@pytest.mark.parametrize("late", [False, True])
def test_scantree_consider_during_a_query(late):
    """A candidate taken while a query runs (``c.taken``): the result is the search over the
    tree and the candidate; ``late``: some requests come after the query ended and are
    considered after it. Candidates on the sample and ties with tree nodes included."""
    rng = stimulus_rng(22 + late, "scan tree consider during a query")
    kin = make_kinematics("differential")
    dut = ScanTreeUnit(kin, capacity=128, coord_bits=12)
    model = _model(kin, 8 * 256)
    taken = []

    async def tb(ctx):
        p0 = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
        model.insert(p0)
        await _op(ctx, dut, "ins", state={"x": p0[0], "y": p0[1], "theta": 0})
        for k in range(1, 100):
            s = (rng.randrange(0, 8 * 256, 64), rng.randrange(0, 8 * 256, 64))
            if k % 7 == 0:
                p = s
            elif k % 7 == 3:  # the mirror of an earlier node about the sample: a tie
                q = model.position(rng.randrange(k))
                p = tuple(min(8 * 256 - 1, max(0, 2 * a - b)) for a, b in zip(s, q))
            else:
                p = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            model.insert(p)
            delay = rng.randrange(k // 8, k // 4 + 10) if late else rng.randrange(0, 4)
            taken.append(await query_with_candidate(ctx, dut, model, s, p, k, delay))

    simulate(dut, tb)
    if late:
        assert not all(taken)
    assert any(taken)


def test_scantree_clear_and_empty_query():
    """Clear empties the tree; a query of an empty tree finds nothing (the largest d2)."""
    kin = make_kinematics("differential")
    dut = ScanTreeUnit(kin, capacity=8, coord_bits=10, samples_inside=True)

    async def tb(ctx):
        await _op(ctx, dut, "q", sample=[5, 5])
        assert ctx.get(dut.r.d2) == (1 << len(dut.r.d2)) - 1
        for k in range(3):
            await _op(ctx, dut, "ins", state={"x": 100 * k, "y": 7, "theta": 0})
        await _op(ctx, dut, "q", sample=[190, 7])
        assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (2, 100)
        ctx.set(dut.clear, 1)
        await ctx.tick()
        ctx.set(dut.clear, 0)
        assert ctx.get(dut.count) == 0
        await _op(ctx, dut, "ins", state={"x": 1, "y": 1, "theta": 0})
        await _op(ctx, dut, "q", sample=[190, 7])
        assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (0, 189**2 + 36)

    simulate(dut, tb)


@pytest.mark.parametrize(
    "kwargs,error,message",
    [
        ({"lanes": 3}, ValueError, "Lanes must be 1, 2 or 4, not 3"),
        ({"lanes": "2"}, TypeError, "Lanes must be an integer, not '2'"),
        ({"capacity": 0}, ValueError, None),
        ({"coord_bits": 7}, ValueError, None),
    ],
)
def test_scantree_parameters(kwargs, error, message):
    args = {"capacity": 16, "coord_bits": 10, **kwargs}
    with pytest.raises(error) as e:
        ScanTreeUnit(make_kinematics("differential"), **args)
    if message:
        assert str(e.value) == message
    with pytest.raises(TypeError, match="Kinematics must be a Kinematics, not 'x'"):
        ScanTreeUnit("x", capacity=16, coord_bits=10)


def test_default_search_by_capacity():
    """The one decision: a scan up to SCAN_MAX_CAPACITY nodes, the box method above; a core
    takes it unless told, and an instrumented core (box read counters) searches by boxes."""
    from hybrid_rrt.gateware.core import RrtCore
    from hybrid_rrt.gateware.scantree import SCAN_MAX_CAPACITY, default_search
    from hybrid_rrt.scenario import Scenario

    assert default_search(SCAN_MAX_CAPACITY) == "scan"
    assert default_search(SCAN_MAX_CAPACITY + 1) == "box"
    cfg = Scenario(map="map1", n=4, capacity=64).plan().configs[0]
    assert RrtCore.from_config(cfg).search == "scan"
    assert RrtCore.from_config(cfg, search="box").search == "box"
    assert RrtCore.from_config(cfg, instrument=True).search == "box"
    big = Scenario(map="map1", n=4, capacity=512).plan().configs[0]
    assert RrtCore.from_config(big).search == "box"
    with pytest.raises(ValueError) as e:
        RrtCore.from_config(cfg, search="tree")
    assert str(e.value) == "Search must be box or scan, not 'tree'"
    with pytest.raises(ValueError) as e:
        RrtCore.from_config(cfg, search="scan", instrument=True)
    assert str(e.value) == "Only a box search has read counters (instrument)"
