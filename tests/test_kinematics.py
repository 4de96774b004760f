import math
import re

import numpy as np
import pytest

from hybrid_rrt.fixed import ANGLE, PI, angle, coord, wrap_angle
from hybrid_rrt.model.kinematics import Differential, FixedWing, Quadcopter, make_kinematics


def _rng_states(rng, n, dims, angles=0):
    pos = rng.integers(20 * 256, 100 * 256, size=(n, dims))
    ang = rng.integers(-PI, PI + 1, size=(n, angles))
    return [tuple(int(v) for v in np.concatenate([p, a])) for p, a in zip(pos, ang)]


def test_state_vectors_and_dof():
    d, q, f = (
        make_kinematics("differential"),
        make_kinematics("quadcopter"),
        make_kinematics("fixedwing"),
    )
    assert (d.fields, d.dof, d.dims) == (("x", "y", "theta"), 3, 2)
    assert (q.fields, q.dof, q.dims) == (("x", "y", "z"), 3, 3)
    assert (f.fields, f.dof, f.dims) == (("x", "y", "z", "psi", "gamma"), 5, 3)
    assert (d.cordic_ops, q.cordic_ops, f.cordic_ops) == (2, 4, 4)


def test_differential_turn_bound_and_step():
    k = Differential(coord(2.0), angle(0.4))
    rng = np.random.default_rng(1)
    for node, s in zip(_rng_states(rng, 3000, 2, 1), _rng_states(rng, 3000, 2)):
        x, y, th = k.extend(node, s)
        turn = wrap_angle(th - node[2])
        assert abs(turn) <= k.max_turn
        assert abs(math.hypot(x - node[0], y - node[1]) - 512) <= 1.5
        assert (
            abs(math.atan2(y - node[1], x - node[0]) - th / ANGLE.scale) < 0.005
            or abs(abs(th) - PI) < 50
        )
        want = math.atan2(s[1] - node[1], s[0] - node[0])
        dev = (want - node[2] / ANGLE.scale + math.pi) % (2 * math.pi) - math.pi
        if abs(dev) < 0.39 and math.hypot(s[0] - node[0], s[1] - node[1]) > 256:
            # within the turn bound the robot heads straight at the sample, within the
            # CORDIC's atan2 bound (5.03 LSB, tests/test_cordic.py)
            assert abs(wrap_angle(th - round(want * ANGLE.scale))) <= 5


def test_quadcopter_steps_towards_the_sample():
    k = Quadcopter(coord(1.5))
    rng = np.random.default_rng(2)
    for node, s in zip(_rng_states(rng, 3000, 3), _rng_states(rng, 3000, 3)):
        new = k.extend(node, s)
        d = np.subtract(new, node).astype(float)
        want = np.subtract(s, node).astype(float)
        assert abs(np.linalg.norm(d) - 384) <= 2.5
        if np.linalg.norm(want) > 256:
            cos = d @ want / (np.linalg.norm(d) * np.linalg.norm(want))
            assert cos > 0.99995


def test_fixed_wing_bounds():
    k = FixedWing(coord(1.0), angle(0.3), angle(0.1), angle(0.4))
    rng = np.random.default_rng(3)
    nodes = _rng_states(rng, 3000, 3, 1)
    gam = rng.integers(-k.max_gamma, k.max_gamma + 1, size=3000)
    for node, g, s in zip(nodes, gam, _rng_states(rng, 3000, 3)):
        node = node + (int(g),)
        x, y, z, psi, gamma = k.extend(node, s)
        assert abs(wrap_angle(psi - node[3])) <= k.max_turn
        assert abs(gamma - node[4]) <= k.max_climb
        assert abs(gamma) <= k.max_gamma
        assert (
            abs(math.sqrt((x - node[0]) ** 2 + (y - node[1]) ** 2 + (z - node[2]) ** 2) - 256)
            <= 2.5
        )
        climb = math.atan2(z - node[2], math.hypot(x - node[0], y - node[1]))
        assert abs(climb - gamma / ANGLE.scale) < 0.01


def test_parameter_validation():
    with pytest.raises(
        ValueError,
        match=re.escape(
            "Step must be between 0.00390625 and 63.9961 (1 to 16383 raw Q24.8), not 0"
        ),
    ):
        Differential(0, angle(0.5))
    with pytest.raises(ValueError, match=re.escape("Max turn must be between 0 and 3.1416")):
        Differential(256, PI + 1)
    with pytest.raises(
        ValueError,
        match=re.escape(
            "Unknown kinematics 'boat'; choose from differential, quadcopter, fixedwing"
        ),
    ):
        make_kinematics("boat")
    with pytest.raises(
        ValueError,
        match=re.escape("quadcopter kinematics has no parameter 'max_turn' (it has step)"),
    ):
        make_kinematics("quadcopter", max_turn=0.3)
    f = make_kinematics("fixedwing")
    with pytest.raises(ValueError, match="exceeds the flight-path bound"):
        f.check_state((256, 256, 256, 0, f.max_gamma + 1))
    with pytest.raises(
        ValueError, match=re.escape("A differential state has 3 components (x, y, theta), not 2")
    ):
        make_kinematics("differential").check_state((1, 2))
