import math
import re

import numpy as np
import pytest

from hybrid_rrt.fixed import ANGLE, HALF_PI, PI
from hybrid_rrt.model.cordic import Cordic

C = Cordic()


def _angle_error_lsb(raw, ref_rad):
    e = raw / ANGLE.scale - ref_rad
    e = (e + math.pi) % (2 * math.pi) - math.pi
    return np.abs(e) * ANGLE.scale


def test_atan2_within_one_lsb_over_100k_vectors():
    rng = np.random.default_rng(20261214)
    n = 100_000
    ang = rng.uniform(-math.pi, math.pi, n)
    length = np.exp(rng.uniform(math.log(256), math.log(2 ** 18), n))   # >= 1 unit
    x = np.round(length * np.cos(ang)).astype(np.int64)
    y = np.round(length * np.sin(ang)).astype(np.int64)
    keep = np.hypot(x, y) >= 256
    x, y = x[keep], y[keep]
    assert len(x) > 99_000
    a, mag = C.vector(x, y)
    err = _angle_error_lsb(a, np.arctan2(y, x))
    assert err.max() <= 1.0, f"atan2 max error {err.max():.3f} LSB"
    assert np.abs(mag - np.hypot(x, y)).max() <= 1.5


@pytest.mark.parametrize("x,y", [(256, 0), (0, 256), (-256, 0), (0, -256), (256, 256),
                                 (-181, -181), (2 ** 18 - 1, 1), (-(2 ** 18) + 1, 0), (1, 255)])
def test_atan2_named_cases(x, y):
    a, mag = C.vector(x, y)
    assert _angle_error_lsb(a, math.atan2(y, x)) <= 1.0
    assert -PI <= a <= PI
    assert abs(mag - math.hypot(x, y)) <= 1.5


def test_rotation_within_one_lsb_for_steps_up_to_16_units():
    rng = np.random.default_rng(7)
    n = 100_000
    r = rng.integers(0, 16 * 256 + 1, n)
    th = rng.integers(-PI, PI + 1, n)
    ox, oy = C.rotate(r, th)
    t = th / ANGLE.scale
    err = np.maximum(np.abs(ox - r * np.cos(t)), np.abs(oy - r * np.sin(t)))
    assert err.max() <= 1.0, f"rotation max error {err.max():.3f} LSB"


@pytest.mark.parametrize("theta", [0, PI, -PI, HALF_PI, -HALF_PI, HALF_PI + 1, -HALF_PI - 1, 1])
def test_rotation_named_angles(theta):
    x, y = C.rotate(4096, theta)
    t = theta / ANGLE.scale
    assert abs(x - 4096 * math.cos(t)) <= 1 and abs(y - 4096 * math.sin(t)) <= 1


def test_scalar_and_array_paths_are_one_definition():
    rng = np.random.default_rng(3)
    x = rng.integers(-40000, 40000, 300)
    y = rng.integers(-40000, 40000, 300)
    a, m = C.vector(x, y)
    r = rng.integers(0, 4097, 300)
    th = rng.integers(-PI, PI + 1, 300)
    ox, oy = C.rotate(r, th)
    for i in range(300):
        assert C.vector(int(x[i]), int(y[i])) == (a[i], m[i])
        assert C.rotate(int(r[i]), int(th[i])) == (ox[i], oy[i])


def test_constants():
    assert C.atan_table[0] == round(math.pi / 4 * 2 ** 23)
    assert len(C.atan_table) == 16
    assert abs(C.gain - 1.6467602581) < 1e-9
    assert C.inv_gain == round(2 ** 17 / C.gain) and C.inv_gain < 2 ** 17   # 18-bit signed
    assert C.xy_width() == 31 and C.xy_width(17) == 30 and C.z_width == 27
    for r in (1, 256, 4096, 2 ** 14 - 1):          # r / K in guard units, constant rounded
        bound = 0.5 + r * 2 ** 10 * 0.5 / 2 ** 17
        assert abs(C.prescale(r) - r / C.gain * 2 ** 10) <= bound
    assert Cordic(12, 2) != C and Cordic() == C


def test_validation_messages():
    with pytest.raises(ValueError, match=re.escape(
            "Iterations must be an integer from 1 to 30, not 0")):
        Cordic(0)
    with pytest.raises(ValueError, match=re.escape(
            "Guard bits must be an integer from 1 to 16, not 0")):
        Cordic(16, 0)
    with pytest.raises(ValueError, match=re.escape(
            "CORDIC vectoring input magnitude must be below 262144")):
        C.vector(1 << 18, 0)
    with pytest.raises(ValueError, match=re.escape(
            "CORDIC rotation input magnitude must be below 16384")):
        C.rotate(1 << 14, 0)
    with pytest.raises(ValueError, match=re.escape(
            "CORDIC rotation angle must lie in [-PI, PI] (raw Q3.13)")):
        C.rotate(256, PI + 1)
