"""The CORDIC model's accuracy, against float references, with fixed and printed seeds.

Two kinds of bound (LSB), each a measured maximum rounded up to 0.01:

* the default runs (100,000 random vectors and rotations) assert the maximum of exactly their
  own stimulus, so any change to the CORDIC that makes them worse fails;
* the ``slow`` runs assert the documented figures (the README's), measured over far more
  inputs: atan2 5.03 (exhaustive over every integer vector of length 1 to 4 units, where the
  error is largest: 5.0298 at (-310, 24); random vectors up to the input limit stay below),
  magnitude 1.28 (1.2726, the largest seen, over 10,000,000 vectors near the input limit, where it
  is largest: this file's sweep at ``HYBRID_RRT_SCALE=10``),
  rotation 2.46 (exhaustive over every step of 0 to 16 units and every angle: 2.4565 at
  r = 4071, theta = -14555).

The CORDIC is 12 iterations with 7 guard bits (it was 16 and 10, with bounds 0.81, 1.28 and
0.63): the atan2 error is the residual angle of the last micro-rotation, atan(2**-11) = 4.0
LSB, plus rounding. Their random sweeps take 1,000,000 times ``HYBRID_RRT_SCALE``
  inputs.
"""

import math
import re

import numpy as np
import pytest

from hybrid_rrt.fixed import ANGLE, HALF_PI, PI
from hybrid_rrt.model.cordic import Cordic
from hybrid_rrt.sim import scale, stimulus_rng

C = Cordic()

# (the 100,000-input default run's measured maximum, the documented bound), rounded up
ATAN2_LSB = (4.76, 5.03)  # Q3.13, vectors of length 1 to 1024 units (4.7508; 5.0298)
MAGNITUDE_LSB = (1.24, 1.28)  # Q24.8, the same vectors (1.2364; 1.2726)
ROTATION_LSB = (2.35, 2.46)  # Q24.8, steps up to 16 units (2.3497; 2.4565)


def _angle_error_lsb(raw, ref_rad):
    e = raw / ANGLE.scale - ref_rad
    e = (e + math.pi) % (2 * math.pi) - math.pi
    return np.abs(e) * ANGLE.scale


def _vectors(rng, n):
    """``n`` random vectors, uniform in angle, log-uniform in length from 1 unit (256) to the
    vectoring input limit (2**18, exclusive), rounded to integers."""
    ang = rng.uniform(-math.pi, math.pi, n)
    length = np.exp(rng.uniform(math.log(256), math.log(2**18), n))
    x = np.round(length * np.cos(ang)).astype(np.int64)
    y = np.round(length * np.sin(ang)).astype(np.int64)
    keep = (np.hypot(x, y) >= 256) & (np.abs(x) < 2**18) & (np.abs(y) < 2**18)
    return x[keep], y[keep]


def _vector_errors(x, y):
    a, mag = C.vector(x, y)
    return _angle_error_lsb(a, np.arctan2(y, x)).max(), np.abs(mag - np.hypot(x, y)).max()


def _rotation_error(rng, n):
    r = rng.integers(0, 16 * 256 + 1, n)
    th = rng.integers(-PI, PI + 1, n)
    ox, oy = C.rotate(r, th)
    t = th / ANGLE.scale
    return np.maximum(np.abs(ox - r * np.cos(t)), np.abs(oy - r * np.sin(t))).max()


def test_atan2_and_magnitude_over_100k_vectors():
    x, y = _vectors(stimulus_rng(20261214, numpy=True), 100_000)
    assert len(x) > 99_000
    angle, magnitude = _vector_errors(x, y)
    print(f"atan2 max error {angle:.4f} LSB, magnitude {magnitude:.4f} LSB")
    assert angle <= ATAN2_LSB[0], f"atan2 max error {angle:.4f} LSB"
    assert magnitude <= MAGNITUDE_LSB[0], f"magnitude max error {magnitude:.4f} LSB"


@pytest.mark.slow
def test_atan2_exhaustive_for_short_vectors():
    """Every integer vector of length 1 to 4 units: where the angle error is largest."""
    g = np.arange(-1024, 1025)
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    keep = (np.hypot(x, y) >= 256) & (np.hypot(x, y) < 1024)
    x, y = x[keep], y[keep]
    a, _ = C.vector(x, y)
    err = _angle_error_lsb(a, np.arctan2(y, x))
    worst = int(err.argmax())
    print(f"{len(x)} vectors: atan2 max error {err[worst]:.4f} LSB at ({x[worst]}, {y[worst]})")
    assert err[worst] <= ATAN2_LSB[1]
    assert err[worst] > ATAN2_LSB[1] - 0.01  # the bound is tight


@pytest.mark.slow
def test_magnitude_near_the_input_limit():
    """Magnitude errors grow with the length: 1,000,000 times HYBRID_RRT_SCALE vectors of
    length 0.93 to 1 times the vectoring limit."""
    rng = stimulus_rng(5, numpy=True)
    n = 1_000_000 * scale()
    ang = rng.uniform(-math.pi, math.pi, n)
    length = rng.uniform(2**18 * 0.93, 2**18 - 2, n)
    x = np.round(length * np.cos(ang)).astype(np.int64)
    y = np.round(length * np.sin(ang)).astype(np.int64)
    keep = (np.abs(x) < 2**18) & (np.abs(y) < 2**18)
    _, magnitude = _vector_errors(x[keep], y[keep])
    print(f"{keep.sum()} vectors: magnitude max error {magnitude:.4f} LSB")
    assert magnitude <= MAGNITUDE_LSB[1], f"magnitude max error {magnitude:.4f} LSB"


@pytest.mark.slow
def test_atan2_and_magnitude_sweep():
    n = 1_000_000 * scale()
    x, y = _vectors(stimulus_rng(20261215, numpy=True), n)
    assert len(x) > 0.999 * n
    angle, magnitude = _vector_errors(x, y)
    print(f"{len(x)} vectors: atan2 max error {angle:.4f} LSB, magnitude {magnitude:.4f} LSB")
    assert angle <= ATAN2_LSB[1], f"atan2 max error {angle:.4f} LSB"
    assert magnitude <= MAGNITUDE_LSB[1], f"magnitude max error {magnitude:.4f} LSB"


@pytest.mark.parametrize(
    "x,y",
    [
        (256, 0),
        (0, 256),
        (-256, 0),
        (0, -256),
        (256, 256),
        (-181, -181),
        (2**18 - 1, 1),
        (-(2**18) + 1, 0),
        (1, 255),
    ],
)
def test_atan2_named_cases(x, y):
    a, mag = C.vector(x, y)
    assert _angle_error_lsb(a, math.atan2(y, x)) <= ATAN2_LSB[0]
    assert -PI <= a <= PI
    assert abs(mag - math.hypot(x, y)) <= MAGNITUDE_LSB[0]


def test_rotation_for_steps_up_to_16_units():
    err = _rotation_error(stimulus_rng(7, numpy=True), 100_000)
    print(f"rotation max error {err:.4f} LSB")
    assert err <= ROTATION_LSB[0], f"rotation max error {err:.4f} LSB"


@pytest.mark.slow
def test_rotation_sweep():
    n = 1_000_000 * scale()
    err = _rotation_error(stimulus_rng(8, numpy=True), n)
    print(f"{n} rotations: max error {err:.4f} LSB")
    assert err <= ROTATION_LSB[1], f"rotation max error {err:.4f} LSB"


@pytest.mark.parametrize("theta", [0, PI, -PI, HALF_PI, -HALF_PI, HALF_PI + 1, -HALF_PI - 1, 1])
def test_rotation_named_angles(theta):
    x, y = C.rotate(4096, theta)
    t = theta / ANGLE.scale
    assert abs(x - 4096 * math.cos(t)) <= ROTATION_LSB[0]
    assert abs(y - 4096 * math.sin(t)) <= ROTATION_LSB[0]


def test_scalar_and_array_paths_are_one_definition():
    rng = stimulus_rng(3, numpy=True)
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
    assert C.atan_table[0] == round(math.pi / 4 * 2**20)
    assert len(C.atan_table) == 12
    assert abs(C.gain - 1.6467601927) < 1e-9
    assert C.inv_gain == round(2**17 / C.gain) and C.inv_gain < 2**17  # 18-bit signed
    assert C.xy_width() == 28 and C.xy_width(17) == 27 and C.z_width == 24
    for r in (1, 256, 4096, 2**14 - 1):  # r / K in guard units, constant rounded
        bound = 0.5 + r * 2**7 * 0.5 / 2**17
        assert abs(C.prescale(r) - r / C.gain * 2**7) <= bound
    assert Cordic(12, 2) != C and Cordic(16, 7) != C and Cordic() == C


def test_validation_messages():
    with pytest.raises(
        ValueError, match=re.escape("Iterations must be an integer from 1 to 30, not 0")
    ):
        Cordic(0)
    with pytest.raises(
        ValueError, match=re.escape("Guard bits must be an integer from 1 to 16, not 0")
    ):
        Cordic(16, 0)
    with pytest.raises(
        ValueError, match=re.escape("CORDIC vectoring input magnitude must be below 262144")
    ):
        C.vector(1 << 18, 0)
    with pytest.raises(
        ValueError, match=re.escape("CORDIC rotation input magnitude must be below 16384")
    ):
        C.rotate(1 << 14, 0)
    with pytest.raises(
        ValueError, match=re.escape("CORDIC rotation angle must lie in [-PI, PI] (raw Q3.13)")
    ):
        C.rotate(256, PI + 1)
    for bad in (
        lambda: C.vector(np.array([0, -(1 << 18)]), np.array([0, 0])),
        lambda: C.rotate(np.array([1, 1 << 14]), np.array([0, 0])),
        lambda: C.rotate(256, -PI - 1),
        lambda: C.rotate(np.array([256, 256]), np.array([0, -PI - 1])),
    ):
        with pytest.raises(ValueError, match="^CORDIC "):
            bad()


@pytest.mark.parametrize("cordic", [Cordic(), Cordic(16, 10)], ids=["12-7", "16-10"])
def test_scalar_and_array_paths_agree(cordic):
    """Scalars take a loop on Python ints (the golden model's speed), arrays the NumPy one: the
    same micro-rotations, so the same integers, on edge and random inputs."""
    rng = np.random.default_rng(11)
    lim = cordic.vector_limit
    x = np.concatenate([[0, 0, -1, 1, lim - 1, -(lim - 1)], rng.integers(1 - lim, lim, 5000)])
    y = np.concatenate([[0, -1, 0, 0, -(lim - 1), lim - 1], rng.integers(1 - lim, lim, 5000)])
    ang, mag = cordic.vector_raw(x, y)
    for i in range(len(x)):
        assert cordic.vector_raw(int(x[i]), int(y[i])) == (int(ang[i]), int(mag[i]))
    r = np.concatenate([[0, cordic.rotate_limit - 1], rng.integers(0, cordic.rotate_limit, 5000)])
    th = np.concatenate([[-PI, PI], rng.integers(-PI, PI + 1, 5000)])
    cx, cy = cordic.rotate(r, th)
    for i in range(len(r)):
        assert cordic.rotate(int(r[i]), int(th[i])) == (int(cx[i]), int(cy[i]))
