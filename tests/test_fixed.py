import math
import re

import numpy as np
import pytest

from hybrid_rrt.fixed import ANGLE, COORD, HALF_PI, PI, TWO_PI, QFormat, angle, coord, wrap_angle


def test_formats_match_the_paper():
    assert (COORD.width, COORD.int_bits, COORD.frac_bits) == (32, 24, 8)
    assert (ANGLE.width, ANGLE.int_bits, ANGLE.frac_bits) == (16, 3, 13)
    assert COORD.lsb == 0.00390625
    assert abs(ANGLE.lsb - 0.00012207) < 1e-8
    assert (COORD.min_raw, COORD.max_raw) == (-(2**31), 2**31 - 1)
    assert (ANGLE.min_raw, ANGLE.max_raw) == (-(2**15), 2**15 - 1)
    assert PI == 25736 and HALF_PI == 12868 and TWO_PI == 51472
    assert ANGLE.fits(PI) and ANGLE.fits(-PI) and not ANGLE.fits(TWO_PI)


@pytest.mark.parametrize(
    "value,rounding,raw",
    [
        (1.0, "nearest", 256),
        (0.001953125, "nearest", 0),
        (0.005859375, "nearest", 2),
        (-0.001953125, "nearest", 0),
        (1.999, "floor", 511),
        (-1.999, "floor", -512),
        (-1.999, "trunc", -511),
        (1.999, "trunc", 511),
    ],
)
def test_rounding(value, rounding, raw):
    assert COORD.to_raw(value, rounding=rounding) == raw


def test_round_trip_and_arrays():
    x = np.array([0.0, 1.5, -3.25, 100.00390625])
    raw = COORD.to_raw(x)
    assert raw.dtype == np.int64 and raw.tolist() == [0, 384, -832, 25601]
    assert np.array_equal(COORD.to_float(raw), x)
    assert angle(math.pi) == PI and angle(-math.pi / 2) == -HALF_PI


def test_overflow_modes():
    with pytest.raises(
        ValueError,
        match=re.escape(
            "Coordinate 8388608.0 does not fit Q24.8 (range -8388608.0 to 8388607.99609375)"
        ),
    ):
        coord(8388608.0)
    assert COORD.to_raw(1e12, overflow="saturate") == 2**31 - 1
    assert COORD.to_raw(-1e12, overflow="saturate") == -(2**31)
    assert ANGLE.to_raw(4.0, overflow="wrap") == -32768
    assert ANGLE.wrap(32768) == -32768 and ANGLE.wrap(-32769) == 32767
    assert ANGLE.saturate(40000) == 32767
    with pytest.raises(ValueError, match="Overflow must be one of error, saturate, wrap"):
        COORD.to_raw(1.0, overflow="clip")
    with pytest.raises(ValueError, match="must be finite"):
        coord(float("nan"))


def test_check_and_validation_messages():
    assert COORD.check(5, "step") == 5
    with pytest.raises(
        ValueError,
        match=re.escape(
            "Start x 2147483648 does not fit Q24.8 (raw range -2147483648 to 2147483647)"
        ),
    ):
        COORD.check(2**31, "start x")
    with pytest.raises(TypeError, match=re.escape("Step must be a raw integer, not 1.5")):
        COORD.check(1.5, "step")
    with pytest.raises(
        ValueError, match=re.escape("Integer bits must be a non-negative integer, not -1")
    ):
        QFormat(-1, 8)
    with pytest.raises(ValueError, match="Signed format needs at least 1 integer bit"):
        QFormat(0, 8)
    assert repr(QFormat(0, 8, signed=False)) == "UQ0.8"


def test_wrap_angle_is_one_conditional_add():
    for a in range(-PI, PI + 1, 997):
        for b in (-PI, -1, 0, 1, PI):
            s = wrap_angle(a + b)
            assert -PI <= s <= PI
            assert (s - (a + b)) % TWO_PI == 0
    arr = wrap_angle(np.array([TWO_PI - 1, -TWO_PI + 1, 0]))
    assert arr.tolist() == [-1, 1, 0]
