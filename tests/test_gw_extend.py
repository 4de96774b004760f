"""Gateware extension unit against the model kinematics, three robots (amaranth.sim).

Stimulus seeds are fixed per robot and unroll factor (:data:`SEEDS`) and printed; the ``slow``
sweep checks ``400 * HYBRID_RRT_SCALE`` more cases per robot and unroll factor.
"""

import pytest

from hybrid_rrt.fixed import PI
from hybrid_rrt.gateware.extend import Extender
from hybrid_rrt.model import make_kinematics
from hybrid_rrt.sim import scale, stimulus_rng
from hybrid_rrt.sim.amsim import simulate, wait_for

ROBOTS = ["differential", "quadcopter", "fixedwing"]
SEEDS = {name: 1000 + 10 * k for k, name in enumerate(ROBOTS)}  # + unroll; + 5 for the sweep


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("unroll", [1, 2])
def test_extender_matches_model(name, unroll):
    _check(name, unroll, 60, SEEDS[name] + unroll)


@pytest.mark.slow
@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("unroll", [1, 2])
def test_extender_sweep(name, unroll):
    _check(name, unroll, 400 * scale(), SEEDS[name] + unroll + 5)


@pytest.mark.parametrize("name", ROBOTS)
def test_extender_with_a_constant_step_matches_model(name):
    # the step fixed at elaboration (a system's built-in configuration): no prescale
    # multiplier, and the step member is ignored (driven with 0 here)
    _check(name, 2, 60, SEEDS[name] + 7, const_step=True)


def test_extender_refuses_a_step_out_of_range():
    kin = make_kinematics("differential")
    with pytest.raises(ValueError) as exc:
        Extender(kin, step=1 << 14)
    assert str(exc.value) == "Step must be an integer from 0 to 16383, not 16384"


def _check(name, unroll, count, seed, *, const_step=False):
    kin = make_kinematics(name)
    step = kin.params["step"] if const_step else None
    dut = Extender(kin, input_bits=17, unroll=unroll, step=step)
    rng = stimulus_rng(seed, f"{name} unroll {unroll}")
    cases = []
    for k in range(count):
        pos = tuple(rng.randrange(0, 60 * 256) for _ in range(kin.dims))
        angles = []
        for f in kin.angle_fields:
            bound = kin.max_gamma if f == "gamma" else PI
            angles.append(rng.randrange(-bound, bound + 1))
        node = pos + tuple(angles)
        sample = tuple(v + rng.randrange(-20 * 256, 20 * 256) for v in pos)
        if k == 0:
            sample = pos  # atan2(0, 0)
        cases.append((node, sample))

    async def tb(ctx):
        params = kin.params
        ctx.set(dut.step, 0 if const_step else params["step"])
        for p in ("max_turn", "max_climb", "max_gamma"):
            if p in params:
                ctx.set(getattr(dut, p), params[p])
        ctx.set(dut.init, 1)
        await ctx.tick()
        ctx.set(dut.init, 0)
        await wait_for(ctx, dut.ready)
        for node, sample in cases:
            ctx.set(dut.node, dict(zip(kin.fields, node)))
            ctx.set(dut.sample, list(sample))
            ctx.set(dut.op.start, 1)
            await ctx.tick()
            ctx.set(dut.op.start, 0)
            for _ in range(1000):  # the handshake: busy from the cycle after start until done
                if ctx.get(dut.op.done):
                    break
                assert ctx.get(dut.op.busy), (node, sample)
                await ctx.tick()
            assert ctx.get(dut.op.done) and not ctx.get(dut.op.busy), (node, sample)
            got = ctx.get(dut.new)
            assert tuple(getattr(got, f) for f in kin.fields) == kin.extend(node, sample), (
                node,
                sample,
            )

    simulate(dut, tb)
