"""The CORDIC port's servers against the model (amaranth.sim): the shared
:class:`PipelinedCordic` with 1 to 8 requesters and the core's own :class:`IterativeCordic`.

Every requester obeys the stream rules (random idle gaps before ``valid``, then ``valid`` and
the payload held until ``ready``), has one request in flight and checks its own response: the
model's bits, exactly one per request, at the server's latency after the transfer. Random
operands come from fixed, printed seeds.
"""

import re

import pytest
from amaranth import Module
from amaranth.lib import wiring

from hybrid_rrt.fixed import HALF_PI, PI
from hybrid_rrt.gateware.cordic import ROTATE, VECTOR
from hybrid_rrt.gateware.cordic_pipe import (
    CLUSTER_OPERATIONS,
    PipelinedCordic,
    default_cordic_share,
)
from hybrid_rrt.gateware.cordic_port import CordicPort, IterativeCordic
from hybrid_rrt.model.cordic import Cordic
from hybrid_rrt.sim import stimulus_rng
from hybrid_rrt.sim.amsim import simulate, stream_put

MODEL = Cordic()
NAMED = [
    (VECTOR, 256, 0),
    (VECTOR, -256, 0),
    (VECTOR, -256, -1),
    (VECTOR, 0, 0),
    (VECTOR, 2**15, -(2**15)),
    (VECTOR, -(2**16) + 1, 2**16 - 1),
    (ROTATE, 256, PI),
    (ROTATE, 256, -PI),
    (ROTATE, 4096, HALF_PI + 1),
    (ROTATE, 4096, -HALF_PI - 1),
    (ROTATE, 2**14 - 1, 7),
    (ROTATE, 0, 1234),
]


def _ops(rng, count):
    ops = []
    for _ in range(count):
        if rng.random() < 0.5:
            ops.append(
                (VECTOR, rng.randrange(-(2**16) + 1, 2**16), rng.randrange(-(2**16) + 1, 2**16))
            )
        else:
            ops.append((ROTATE, rng.randrange(0, 2**14), rng.randrange(-PI, PI + 1)))
    return ops


def _want(model, op):
    mode, a, b = op
    if mode == VECTOR:
        angle, x = model.vector_raw(a, b)
        return {"angle": angle, "x": x}
    x, y = model.rotate(a, b)
    return {"x": x, "y": y}


def _run(dut, ports, latency, op_lists, *, model=MODEL, idle=0.5, seed=1):
    """Drive ``op_lists[k]`` on ``ports[k]``; returns every port's (op, got) pairs."""
    rng = stimulus_rng(seed, f"{len(ports)} ports")
    results = [[] for _ in ports]
    cycle = [0]

    async def clock(ctx):
        async for _ in ctx.tick():
            cycle[0] += 1

    def requester(k):
        port = ports[k]

        async def tb(ctx):
            for op in op_lists[k]:
                mode, a, b = op
                payload = {"mode": mode, "b": b, "a": model.prescale(a) if mode == ROTATE else a}
                await stream_put(ctx, port.req, payload, valid_prob=1 - idle, rng=rng)
                sent = cycle[0]
                for _ in range(200):
                    if ctx.get(port.resp.valid):
                        break
                    await ctx.tick()
                else:
                    raise AssertionError(f"port {k}: no response to {op}")
                got = ctx.get(port.resp.payload)
                assert cycle[0] - sent == latency - 1, (k, op, cycle[0] - sent)
                results[k].append((op, {"angle": got.angle, "x": got.x, "y": got.y}))
                await ctx.tick()
                # exactly one response per request
                assert not ctx.get(port.resp.valid), f"port {k}: a second response to {op}"

        return tb

    simulate(dut, *[requester(k) for k in range(len(ports))], processes=[clock])
    return results


def _check(results, model=MODEL):
    for k, pairs in enumerate(results):
        for op, got in pairs:
            want = _want(model, op)
            assert {f: got[f] for f in want} == want, (k, op)


@pytest.mark.parametrize("ports,per_stage", [(1, 2), (3, 1), (8, 2)])
def test_pipelined_cordic_matches_model(ports, per_stage):
    dut = PipelinedCordic(MODEL, input_bits=16, ports=ports, per_stage=per_stage)
    rng = stimulus_rng(10 + ports, "ops")
    lists = [(NAMED if k == 0 else []) + _ops(rng, 40) for k in range(ports)]
    results = _run(dut, dut.port, dut.latency, lists, idle=0.3 if ports > 1 else 0.5)
    assert [len(r) for r in results] == [len(x) for x in lists]
    _check(results)


def test_pipelined_cordic_contention_is_fair():
    """Eight requesters that never idle: each waits at most 7 grants, and the unit starts an
    operation in every cycle one is offered."""
    dut = PipelinedCordic(MODEL, input_bits=16, ports=8)
    rng = stimulus_rng(33, "ops")
    lists = [_ops(rng, 12) for _ in range(8)]
    waits = []

    async def tb(ctx):
        pending = [list(x) for x in lists]
        busy_cycles = 0
        for _ in range(400):
            for k, port in enumerate(dut.port):
                if pending[k]:
                    mode, a, b = pending[k][0]
                    ctx.set(port.req.valid, 1)
                    ctx.set(
                        port.req.payload,
                        {"mode": mode, "b": b, "a": a if mode == VECTOR else MODEL.prescale(a)},
                    )
                else:
                    ctx.set(port.req.valid, 0)
            await ctx.delay(1e-10)
            ready = [ctx.get(p.req.ready) for p in dut.port]
            offered = [bool(x) for x in pending]
            assert sum(ready) == (1 if any(offered) else 0)
            busy_cycles += any(offered)
            for k in range(8):
                if ready[k]:
                    pending[k].pop(0)
            waits.append(ready)
            await ctx.tick()
            if not any(pending):
                break
        assert busy_cycles == sum(len(x) for x in lists)  # a start in every offered cycle

    simulate(dut, tb)
    # round robin: between two grants of a port that keeps asking, every other asking port
    # gets at most one
    last = {}
    for t, ready in enumerate(waits):
        for k, r in enumerate(ready):
            if r:
                if k in last:
                    assert t - last[k] <= 8
                last[k] = t


def test_iterative_cordic_port_matches_model():
    dut = IterativeCordic(MODEL, input_bits=16, unroll=2)
    rng = stimulus_rng(7, "ops")
    lists = [NAMED + _ops(rng, 60)]
    results = _run(dut, [dut.port], dut.latency, lists)
    _check(results)


def test_a_wrong_model_is_caught():
    """The comparison can fail: the 12-iteration hardware against the old 16-iteration model."""
    dut = PipelinedCordic(MODEL, input_bits=16, ports=2)
    rng = stimulus_rng(5, "ops")
    lists = [_ops(rng, 10), _ops(rng, 10)]
    results = _run(dut, dut.port, dut.latency, lists)
    with pytest.raises(AssertionError):
        _check(results, Cordic(16, 10))


def test_served_by_either_the_same_extension():
    """An extender with an external port on a pipelined CORDIC is the extender with its own."""
    from hybrid_rrt.gateware.extend import Extender
    from hybrid_rrt.model.kinematics import make_kinematics

    kin = make_kinematics("differential")

    class Top(wiring.Component):
        def __init__(self):
            self.ext = Extender(kin, input_bits=16, cordic="external")
            self.pipe = PipelinedCordic(kin.cordic, input_bits=16, ports=1)
            super().__init__({})

        def elaborate(self, platform):
            m = Module()
            m.submodules.ext, m.submodules.pipe = self.ext, self.pipe
            wiring.connect(m, self.ext.cordic, self.pipe.port[0])
            return m

    top = Top()
    ext = top.ext
    rng = stimulus_rng(9, "extend")
    cases = [
        (
            (rng.randrange(0, 2**15), rng.randrange(0, 2**15), rng.randrange(-PI, PI + 1)),
            (rng.randrange(0, 2**15), rng.randrange(0, 2**15)),
        )
        for _ in range(25)
    ]
    step, turn = kin.params["step"], kin.params["max_turn"]

    async def tb(ctx):
        ctx.set(ext.step, step)
        ctx.set(ext.max_turn, turn)
        ctx.set(ext.init, 1)
        await ctx.tick()
        ctx.set(ext.init, 0)
        while not ctx.get(ext.ready):
            await ctx.tick()
        for node, sample in cases:
            ctx.set(ext.node, dict(zip(kin.fields, node)))
            ctx.set(ext.sample, list(sample))
            ctx.set(ext.op.start, 1)
            await ctx.tick()
            ctx.set(ext.op.start, 0)
            while not ctx.get(ext.op.done):
                await ctx.tick()
            new = ctx.get(ext.new)
            assert tuple(getattr(new, f) for f in kin.fields) == kin.extend(node, sample), (
                node,
                sample,
            )

    simulate(top, tb)


def test_validation_messages():
    with pytest.raises(ValueError, match=re.escape("Ports must be an integer from 1 to 64, not 0")):
        PipelinedCordic(ports=0)
    with pytest.raises(
        ValueError, match=re.escape("Micro-rotations per stage must be 1 or 2, not 3")
    ):
        PipelinedCordic(ports=2, per_stage=3)
    with pytest.raises(
        ValueError,
        match=re.escape("Iterations (15) must be a multiple of the micro-rotations per stage (2)"),
    ):
        PipelinedCordic(Cordic(15), ports=2)
    with pytest.raises(TypeError, match=re.escape("CORDIC must be a Cordic, not 12")):
        CordicPort.Signature(12, 16)
    # grant, load, 12 micro-rotations two per stage, round
    assert PipelinedCordic(ports=2).latency == 3 + 6
    assert PipelinedCordic(ports=2, per_stage=1).latency == 3 + 12
    assert CordicPort.Signature(MODEL, 16) == CordicPort.Signature(Cordic(), 16)
    assert CordicPort.Signature(MODEL, 16) != CordicPort.Signature(MODEL, 17)


@pytest.mark.parametrize(
    "kinematics,map_name,share", [("differential", "map1", 16), ("quadcopter", "map1-3d", 8)]
)
def test_default_share_follows_the_robots_cordic_operations(kinematics, map_name, share):
    """32 operations per extension per cluster: 2 per differential extension, 4 per 3-D one;
    a system built without ``cordic_share`` clusters its cores by that number."""
    from hybrid_rrt.gateware.system import RrtSystem
    from hybrid_rrt.model.kinematics import make_kinematics
    from hybrid_rrt.scenario import Scenario

    kin = make_kinematics(kinematics)
    assert default_cordic_share(kin) == CLUSTER_OPERATIONS // kin.cordic_ops == share
    plan = Scenario(map=map_name, kinematics=kinematics, n=share + 3, nodes=2000).plan()
    system = RrtSystem(plan, arch="hierarchical")
    assert system.cordic_share == share
    assert system.cordic_clusters == (
        tuple(range(share)),
        tuple(range(share, share + 3)),
    )
    assert RrtSystem(plan, arch="hierarchical", cordic_share=5).cordic_clusters[0] == (
        0,
        1,
        2,
        3,
        4,
    )
