"""Gateware box tree against the model BoxTree: results and every read count (amaranth.sim)."""

import pytest

from hybrid_rrt.gateware.boxtree import BoxTreeUnit
from hybrid_rrt.model import make_kinematics
from hybrid_rrt.model.nearest import BoxGrid, BoxTree
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, wait_for


async def _op(ctx, dut, name, **inputs):
    """Operation ``name`` ("ins", "q" or "c": the port group) with its inputs, until ready."""
    port = getattr(dut, name)
    for k, v in inputs.items():
        ctx.set(getattr(port, k), v)
    ctx.set(port.start, 1)
    await ctx.tick()
    ctx.set(port.start, 0)
    return await wait_for(ctx, dut.ready)


async def offer_candidate(ctx, dut, index, state):
    """Offer a candidate to a tree whose query may still run (a box or a scan tree: the same
    contract): held with ``c.start`` until ``c.taken`` or the query's end; if the query ended
    first, considered after it. Returns whether the query took it."""
    ctx.set(dut.c.index, index)
    ctx.set(dut.c.state, state)
    was_taken = False
    if not ctx.get(dut.ready):
        ctx.set(dut.c.start, 1)
        while not ctx.get(dut.c.taken) and not ctx.get(dut.ready):
            await ctx.tick()
        was_taken = bool(ctx.get(dut.c.taken))
        await ctx.tick()
        ctx.set(dut.c.start, 0)
        await wait_for(ctx, dut.ready)
    if not was_taken:  # the query had ended: consider after it
        await _op(ctx, dut, "c", index=index)
    return was_taken


async def query_with_candidate(ctx, dut, model, sample, p, index, delay):
    """Query ``sample``, offer node ``p`` (already in ``model``) as the candidate ``index``
    after ``delay`` cycles of the query, check the result against the model's nearest and
    insert ``p`` into the tree (a box or a scan tree). Returns whether the query took it."""
    ctx.set(dut.q.sample, list(sample))
    ctx.set(dut.q.start, 1)
    await ctx.tick()
    ctx.set(dut.q.start, 0)
    for _ in range(delay):
        await ctx.tick()
    state = {"x": p[0], "y": p[1], "theta": 0}
    taken = await offer_candidate(ctx, dut, index, state)
    i, d2, _ = model.nearest(sample)
    assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (i, d2), index
    await _op(ctx, dut, "ins", state=state)
    return taken


_COUNTERS = ("considered", "box_reads", "node_reads", "rings")


def _check_query(ctx, dut, model, found, cost, where):
    """The query's result equals the model's ``found`` (index, d2, SearchCost): index, squared
    distance, the node's position, and each read counter advanced by the model's count
    (``cost`` keeps the running totals)."""
    i, d2, c = found
    assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (i, d2), where
    got = ctx.get(dut.r.state)
    positions = list(dut.r.state.shape().members)[: len(model.position(i))]
    assert tuple(getattr(got, f) for f in positions) == model.position(i), where
    for n, field in enumerate(_COUNTERS):
        cost[n] += getattr(c, field)
        assert ctx.get(getattr(dut, field)) == cost[n], (field, where)


def _scenario(
    kin, grid, capacity, nodes, queries_per_insert, rng, extent, cluster=None, lattice=None
):
    model = BoxTree(grid, capacity)
    dut = BoxTreeUnit(kin, boxes=grid, capacity=capacity, coord_bits=extent.bit_length())
    ndim = kin.dims

    def point(clustered, step=1):
        if clustered:
            return tuple(rng.randrange(0, cluster, step) for _ in range(ndim))
        return tuple(rng.randrange(0, extent, step) for _ in range(ndim))

    async def tb(ctx):
        await wait_for(ctx, dut.ready, timeout=grid.count + 10)  # the reset-time clear
        cost = [0, 0, 0, 0]
        for k in range(nodes):
            pos = point(cluster is not None, lattice or 1)
            state = pos + tuple(rng.randrange(-25736, 25737) for _ in kin.angle_fields)
            model.insert(pos)
            await _op(ctx, dut, "ins", state=dict(zip(kin.fields, state)))
            assert ctx.get(dut.count) == k + 1
            assert ctx.get(dut.level) == model.level, k
            assert ctx.get(dut.rebuild_nodes) == model.rebuild_reads
            for _ in range(queries_per_insert):
                if lattice:  # on or between lattice points: many exact ties
                    s = point(False, lattice // 2)
                else:
                    s = (
                        point(False)
                        if rng.random() < 0.7
                        else tuple(rng.randrange(-300, extent + 300) for _ in range(ndim))
                    )
                found = model.nearest(s)
                await _op(ctx, dut, "q", sample=list(s))
                _check_query(ctx, dut, model, found, cost, (k, s))

    return dut, tb


@pytest.mark.parametrize("seed", [1, 2])
def test_boxtree_2d_against_model(seed):
    rng = stimulus_rng(seed)
    kin = make_kinematics("differential")
    grid = BoxGrid((256 * 3, 256 * 5), 8, (16, 8))  # offset origin, non-square grid
    dut, tb = _scenario(kin, grid, 200, 140, 2, rng, extent=40 * 256)
    simulate(dut, tb)


def test_boxtree_2d_clustered_sparse():
    rng = stimulus_rng(7)
    kin = make_kinematics("differential")
    grid = BoxGrid((0, 0), 8, (32, 32))
    dut, tb = _scenario(kin, grid, 1024, 60, 3, rng, extent=32 * 256, cluster=3 * 256)
    simulate(dut, tb)


def test_boxtree_3d_against_model():
    rng = stimulus_rng(3)
    kin = make_kinematics("fixedwing")
    grid = BoxGrid((0, 0, 0), 8, (8, 8, 4))
    dut, tb = _scenario(kin, grid, 128, 90, 2, rng, extent=16 * 256)
    simulate(dut, tb)


@pytest.mark.parametrize("kin_name,dims", [("differential", (8, 8)), ("quadcopter", (4, 4, 4))])
def test_boxtree_exact_ties_on_a_lattice(kin_name, dims):
    """Nodes on a 128-unit lattice, samples on a 64-unit one: equal distances (ties to the
    lowest index) and box bounds equal to the best distance (which must not be skipped)."""
    rng = stimulus_rng(11)
    kin = make_kinematics(kin_name)
    grid = BoxGrid((0,) * len(dims), 8, dims)
    dut, tb = _scenario(kin, grid, 64, 60, 4, rng, extent=8 * 256, lattice=128)
    simulate(dut, tb)


@pytest.mark.parametrize("kin_name,dims", [("differential", (32, 32)), ("quadcopter", (8, 8, 8))])
def test_boxtree_samples_inside_at_the_exact_width(kin_name, dims):
    """``samples_inside``: samples and nodes over the whole of [0, 2**coord_bits), corners
    first (the largest distances, at the top of the exact d2 width, and ring bounds whose
    squares saturate), then random ones; results and every read count equal the model's."""
    rng = stimulus_rng(31, kin_name)
    kin = make_kinematics(kin_name)
    ndim = len(dims)
    extent = dims[0] * 256
    cb = (extent - 1).bit_length()
    grid = BoxGrid((0,) * ndim, 8, dims)
    model = BoxTree(grid, 128)
    dut = BoxTreeUnit(kin, boxes=grid, capacity=128, coord_bits=cb, samples_inside=True)
    top = (1 << cb) - 1
    assert len(dut.r.d2) == (ndim * top**2).bit_length()
    corners = [tuple(top * ((k >> a) & 1) for a in range(ndim)) for k in range(1 << ndim)]

    async def tb(ctx):
        await wait_for(ctx, dut.ready, timeout=grid.count + 10)
        cost = [0, 0, 0, 0]
        for k in range(60):
            pos = corners[-1 - k] if k < len(corners) else None
            pos = pos or tuple(rng.randrange(0, top + 1) for _ in range(ndim))
            state = pos + (0,) * len(kin.angle_fields)
            model.insert(pos)
            await _op(ctx, dut, "ins", state=dict(zip(kin.fields, state)))
            samples = corners if k < 2 else []
            samples = samples + [tuple(rng.randrange(0, top + 1) for _ in range(ndim))]
            for s in samples:
                found = model.nearest(s)
                await _op(ctx, dut, "q", sample=list(s))
                _check_query(ctx, dut, model, found, cost, (k, s))

    simulate(dut, tb)


def test_consider_adds_a_node_to_the_last_result():
    """Query over n nodes, insert node n, consider it: the result of a query over n + 1."""
    rng = stimulus_rng(21)
    kin = make_kinematics("differential")
    grid = BoxGrid((0, 0), 8, (8, 8))
    model = BoxTree(grid, 256)
    dut = BoxTreeUnit(kin, boxes=grid, capacity=256, coord_bits=12)

    async def tb(ctx):
        await wait_for(ctx, dut.ready, timeout=100)
        for k in range(120):
            s = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            if k:
                await _op(ctx, dut, "q", sample=list(s))
            p = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            if k % 5 == 0:
                p = s  # the new node sits on the sample
            model.insert(p)
            await _op(ctx, dut, "ins", state={"x": p[0], "y": p[1], "theta": 0})
            if k:
                await _op(ctx, dut, "c", index=k, state={"x": p[0], "y": p[1], "theta": 0})
                i, d2, _ = model.nearest(s)
                assert (ctx.get(dut.r.index), ctx.get(dut.r.d2)) == (i, d2), k

    simulate(dut, tb)


@pytest.mark.parametrize("late", [False, True])
def test_consider_during_a_query(late):
    """A candidate taken while a query runs: the result is the search over tree + candidate.

    ``late``: ``c.start`` rises only after the query may already have ended, so some requests
    are not taken during the query (``c.taken`` low) and are done afterwards instead."""
    rng = stimulus_rng(22 + late, "consider during a query")
    kin = make_kinematics("differential")
    grid = BoxGrid((0, 0), 8, (8, 8))
    model = BoxTree(grid, 256)
    dut = BoxTreeUnit(kin, boxes=grid, capacity=256, coord_bits=12)
    taken = []

    async def tb(ctx):
        await wait_for(ctx, dut.ready, timeout=100)
        p0 = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
        model.insert(p0)
        await _op(ctx, dut, "ins", state={"x": p0[0], "y": p0[1], "theta": 0})
        for k in range(1, 100):
            s = (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            p = s if k % 7 == 0 else (rng.randrange(0, 8 * 256), rng.randrange(0, 8 * 256))
            model.insert(p)
            delay = rng.randrange(20, 60) if late else rng.randrange(0, 12)
            taken.append(await query_with_candidate(ctx, dut, model, s, p, k, delay))

    simulate(dut, tb)
    if late:
        assert not all(taken)
    assert any(taken)


@pytest.mark.parametrize(
    "kin_name,seed", [("differential", 1), ("differential", 2), ("quadcopter", 3)]
)
def test_query_in_an_inserts_last_cycle(kin_name, seed):
    """A query started in the last cycle of an insert (``q.ready`` before ``ready``), often in the
    new node's own box: the centre box's head is read as the query starts, so the head the insert
    writes in that cycle must be forwarded. Results and every read count equal the model's."""
    kin = make_kinematics(kin_name)
    ndim = kin.dims
    extent = 1024
    grid = BoxGrid((0,) * 2, 7, (8, 8)) if ndim == 2 else BoxGrid((0,) * 3, 8, (4, 4, 4))
    model = BoxTree(grid, 200)
    dut = BoxTreeUnit(kin, boxes=grid, capacity=200, coord_bits=extent.bit_length())
    rng = stimulus_rng(seed, "query-in-insert")
    in_link = []

    async def tb(ctx):
        await wait_for(ctx, dut.ready, timeout=grid.count + 10)
        cost = [0, 0, 0, 0]
        for k in range(150):
            pos = tuple(rng.randrange(0, extent) for _ in range(ndim))
            state = pos + tuple(rng.randrange(-25736, 25737) for _ in kin.angle_fields)
            model.insert(pos)
            if rng.random() < 0.6:  # near the new node: often in its box
                s = tuple(min(extent + 100, max(-100, p + rng.randrange(-40, 41))) for p in pos)
            else:
                s = tuple(rng.randrange(-300, extent + 300) for _ in range(ndim))
            found = model.nearest(s)
            for f, v in zip(kin.fields, state):
                ctx.set(getattr(dut.ins.state, f), v)
            ctx.set(dut.ins.start, 1)
            await ctx.tick()
            ctx.set(dut.ins.start, 0)
            ctx.set(dut.q.sample, list(s))
            early = bool(ctx.get(dut.q.ready)) and not ctx.get(dut.ready)
            in_link.append(early)
            if not ctx.get(dut.q.ready):
                await wait_for(ctx, dut.ready)
            ctx.set(dut.q.start, 1)
            await ctx.tick()
            ctx.set(dut.q.start, 0)
            await wait_for(ctx, dut.ready)
            _check_query(ctx, dut, model, found, cost, (k, s))

    simulate(dut, tb)
    assert sum(in_link) > 100  # most queries did start in the insert's last cycle


@pytest.mark.parametrize(
    "kin_name,seed,dims,nodes,cluster",
    [
        ("differential", 1, (8, 8), 80, [(300, 300), (1500, 700)]),
        ("differential", 2, (16, 8), 100, [(2000, 1000), (700, 1800), (3500, 300)]),
        ("quadcopter", 3, (4, 4, 4), 70, [(300, 300, 300), (800, 200, 700)]),
    ],
)
def test_rebuild_of_consecutive_nodes_in_one_box(kin_name, seed, dims, nodes, cluster):
    """Clustered trees: at each rebuild many consecutive nodes fall in the same box, so node
    i + 1 must link to the head written for node i (a pipelined rebuild has to forward it). The
    level, the rebuild reads and queries near and far from each new node equal the model's."""
    kin = make_kinematics(kin_name)
    ndim = kin.dims
    grid = BoxGrid((0,) * ndim, 8, dims)
    extent = 256 * max(dims)
    model = BoxTree(grid, 128)
    dut = BoxTreeUnit(kin, boxes=grid, capacity=128, coord_bits=extent.bit_length())
    rng = stimulus_rng(seed, "rebuild-same-box")
    same_box_pairs = []

    async def tb(ctx):
        await wait_for(ctx, dut.ready, timeout=grid.count + 10)
        cost = [0, 0, 0, 0]
        for k in range(nodes):
            centre = rng.choice(cluster)
            pos = tuple(min(extent - 1, max(0, c + rng.randrange(-300, 300))) for c in centre)
            state = pos + tuple(rng.randrange(-25736, 25737) for _ in kin.angle_fields)
            before = model.rebuilds
            model.insert(pos)
            if model.rebuilds != before:
                g = model.grid
                addrs = [g.address(g.box_of(model.position(i))) for i in range(len(model))]
                same_box_pairs.append(sum(a == b for a, b in zip(addrs, addrs[1:])))
            await _op(ctx, dut, "ins", state=dict(zip(kin.fields, state)))
            assert ctx.get(dut.rebuild_nodes) == model.rebuild_reads, k
            assert ctx.get(dut.level) == model.level, k
            near = tuple(min(extent - 1, max(0, p + rng.randrange(-200, 200))) for p in pos)
            far = [tuple(rng.randrange(0, extent) for _ in range(ndim)) for _ in range(2)]
            for s in [near, *far]:
                found = model.nearest(s)
                await _op(ctx, dut, "q", sample=list(s))
                _check_query(ctx, dut, model, found, cost, (k, s))

    simulate(dut, tb)
    assert len(same_box_pairs) >= 2 and sum(same_box_pairs) >= 5, same_box_pairs
