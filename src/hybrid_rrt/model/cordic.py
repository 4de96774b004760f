"""Fixed-point CORDIC: vectoring (atan2 and magnitude) and rotation, bit-exact definition.

Both modes work on raw integers: coordinates in Q24.8 raw units, angles in Q3.13 raw units
(:mod:`hybrid_rrt.fixed`). Parameters: ``iterations`` (n) and ``guard`` (g): x, y and z carry
``g`` extra fraction bits. Constants derived from them:

* ``atan_table[i] = round(atan(2**-i) * 2**(13 + g))`` for ``i = 0 .. n-1`` (z is Q4.(13+g));
* ``pi_internal = round(pi * 2**(13 + g))``;
* ``inv_gain = round(2**17 / K)``, ``K = prod(sqrt(1 + 2**(-2 i)), i < n)``: an 18-bit constant,
  so each gain correction is one DSP48E1 multiply (25 x 18).

``>>`` is an arithmetic (flooring) right shift and ``round_shift(v, k) = (v + 2**(k-1)) >> k``
(round half up). One iteration is one clock cycle of the iterative gateware (two with
``unroll=2``).

**Vectoring** ``vector(x, y) -> (angle, magnitude)``, inputs ``|x|, |y| < 2**input_bits``::

    neg = x < 0                                   # rotate by pi into the right half plane
    z   = (pi_internal if y >= 0 else -pi_internal) if neg else 0
    if neg: x, y = -x, -y
    x, y = x << g, y << g
    for i in range(n):
        if y >= 0: x, y, z = x + (y >> i), y - (x >> i), z + atan_table[i]
        else:      x, y, z = x - (y >> i), y + (x >> i), z - atan_table[i]
    angle = round_shift(z, g); angle -= TWO_PI if angle > PI; angle += TWO_PI if angle < -PI
    magnitude = round_shift(round_shift(x, g) * inv_gain, 17)

atan2(0, 0) is whatever the iterations produce from (0, 0) (every step takes the ``y >= 0``
branch): about 1.74 rad.

**Rotation** ``rotate(r, theta) -> (x, y)``, ``|r| < 2**14``, theta raw Q3.13 in [-PI, PI]. The
gain is removed *before* the iterations (``prescale``), so a constant step length needs no
multiplier in the loop::

    x0 = prescale(r) = round_shift(r * inv_gain, 17 - g)        # r / K with g guard bits
    if theta > HALF_PI:    x, z = -x0, (theta << g) - pi_internal
    elif theta < -HALF_PI: x, z = -x0, (theta << g) + pi_internal
    else:                  x, z =  x0,  theta << g
    y = 0
    for i in range(n):
        if z >= 0: x, y, z = x - (y >> i), y + (x >> i), z - atan_table[i]
        else:      x, y, z = x + (y >> i), y - (x >> i), z + atan_table[i]
    out = (round_shift(x, g), round_shift(y, g))

Register widths that hold every intermediate value: :meth:`Cordic.xy_width` (depends on the
input bound) and :attr:`Cordic.z_width`. Every method accepts Python ints or NumPy int64 arrays
(elementwise), with one implementation.
"""

import math

import numpy as np

from ..checks import check_int
from ..fixed import ANGLE, HALF_PI, PI, TWO_PI

__all__ = ["Cordic", "INV_GAIN_BITS", "ROTATE_INPUT_BITS"]

INV_GAIN_BITS = 17
#: Rotation inputs (step lengths) are below 2**14 raw units: 64 cells.
ROTATE_INPUT_BITS = 14


def _is_array(*values):
    return any(isinstance(v, np.ndarray) for v in values)


def _lt0(v):
    """1 where v < 0 else 0, for ints and int arrays alike."""
    return (v < 0).astype(np.int64) if isinstance(v, np.ndarray) else int(v < 0)


def _round_shift(v, bits):
    return (v + (1 << (bits - 1))) >> bits


class Cordic:
    """A CORDIC definition (see the module docstring for the exact algorithm).

    The default (12, 7) was 16 iterations and 10 guard bits until the core v2 work: 12
    iterations leave a residual angle of atan(2**-11) = 4 LSB, measured atan2 within 5.03 LSB
    of Q3.13 (0.035 degrees), rotation within 2.46 LSB of Q24.8 for steps up to 16 units,
    magnitude within 1.28 LSB (``tests/test_cordic.py``; 16/10 measured 0.81, 0.63, 1.28),
    and save 2 cycles per operation at unroll 2 and 3 bits of every x, y, z register.

    Parameters
    ----------
    iterations : int
        Micro-rotations per operation, 1 to 30 (default 12).
    guard : int
        Extra fraction bits of x, y and z, 1 to 16 (default 7).
    input_bits : int
        Vectoring inputs must satisfy ``|x|, |y| < 2**input_bits`` (default 18: coordinate
        differences within a 512-cell map).
    """

    def __init__(self, iterations=12, guard=7, *, input_bits=18):
        iterations = check_int(iterations, "Iterations", lo=1, hi=30)
        guard = check_int(guard, "Guard bits", lo=1, hi=16)
        input_bits = check_int(input_bits, "Input bits", lo=ROTATE_INPUT_BITS, hi=24)
        self._iterations = iterations
        self._guard = guard
        self._input_bits = input_bits
        zscale = 1 << (ANGLE.frac_bits + guard)
        self._atan = tuple(round(math.atan(2.0**-i) * zscale) for i in range(iterations))
        self._pi = round(math.pi * zscale)
        gain = 1.0
        for i in range(iterations):
            gain *= math.sqrt(1.0 + 2.0 ** (-2 * i))
        self._gain = gain
        self._inv_gain = round((1 << INV_GAIN_BITS) / gain)

    # -- read-only parameters -------------------------------------------------------------------
    @property
    def iterations(self):
        return self._iterations

    @property
    def guard(self):
        return self._guard

    @property
    def input_bits(self):
        return self._input_bits

    @property
    def atan_table(self):
        return self._atan

    @property
    def pi_internal(self):
        return self._pi

    @property
    def gain(self):
        return self._gain

    @property
    def inv_gain(self):
        return self._inv_gain

    @property
    def vector_limit(self):
        """Exclusive bound on ``|x|`` and ``|y|`` of :meth:`vector`."""
        return 1 << self._input_bits

    @property
    def rotate_limit(self):
        """Exclusive bound on ``|r|`` of :meth:`rotate`."""
        return 1 << ROTATE_INPUT_BITS

    def xy_width(self, input_bits=None):
        """Signed width holding every x/y intermediate for inputs below ``2**input_bits``
        (default: this CORDIC's bound). Growth: the gain K < 1.65 times sqrt(2) < 2.33."""
        b = self._input_bits if input_bits is None else input_bits
        return max(b, ROTATE_INPUT_BITS) + self._guard + 3

    @property
    def z_width(self):
        """Signed width holding every z intermediate (``|z| < pi + sum(atan) < 8``)."""
        return ANGLE.width + 1 + self._guard

    def __repr__(self):
        return f"Cordic(iterations={self._iterations}, guard={self._guard})"

    def __eq__(self, other):
        return (
            isinstance(other, Cordic)
            and other.iterations == self.iterations
            and other.guard == self.guard
            and other.input_bits == self.input_bits
        )

    def __hash__(self):
        return hash((self._iterations, self._guard, self._input_bits))

    # -- operations -----------------------------------------------------------------------------
    @staticmethod
    def _check(values, limit, what):
        for v in values:
            big = np.any(np.abs(v) >= limit) if isinstance(v, np.ndarray) else abs(v) >= limit
            if big:
                raise ValueError(f"CORDIC {what} magnitude must be below {limit}")

    def prescale(self, r):
        """``r / K`` with ``guard`` fraction bits: the rotation's start value."""
        self._check((r,), self.rotate_limit, "rotation input")
        return _round_shift(r * self._inv_gain, INV_GAIN_BITS - self._guard)

    def vector(self, x, y):
        """atan2(y, x) as raw Q3.13 and ``|(x, y)|`` in the inputs' raw units."""
        ang, xg = self.vector_raw(x, y)
        return ang, self.gain_correct(xg)

    def gain_correct(self, xg):
        """``round_shift(xg * inv_gain, 17)``: a vectoring result's magnitude (one DSP48E1)."""
        return _round_shift(xg * self._inv_gain, INV_GAIN_BITS)

    def vector_raw(self, x, y):
        """atan2(y, x) and ``round_shift(x_n, guard)``, the magnitude before gain correction
        (what the CORDIC unit itself outputs)."""
        arr = _is_array(x, y)
        if arr:
            x = np.asarray(x, dtype=np.int64)
            y = np.asarray(y, dtype=np.int64)
        else:
            x, y = int(x), int(y)
        self._check((x, y), self.vector_limit, "vectoring input")
        g = self._guard
        neg = _lt0(x)
        z = neg * self._pi * (1 - 2 * _lt0(y))
        sign = 1 - 2 * neg
        x = (x * sign) << g
        y = (y * sign) << g
        if arr:
            for i, a in enumerate(self._atan):
                d = 1 - 2 * _lt0(y)  # +1 when y >= 0
                x, y, z = x + d * (y >> i), y - d * (x >> i), z + d * a
        else:  # the same micro-rotations on Python ints, without the array helpers
            for i, a in enumerate(self._atan):
                if y >= 0:
                    x, y, z = x + (y >> i), y - (x >> i), z + a
                else:
                    x, y, z = x - (y >> i), y + (x >> i), z - a
        ang = _round_shift(z, g)
        ang = ang - TWO_PI * (ang > PI) + TWO_PI * (ang < -PI)
        xg = _round_shift(x, g)
        if not arr:
            return int(ang), int(xg)
        return np.asarray(ang, dtype=np.int64), xg

    def rotate(self, r, theta):
        """``(r cos theta, r sin theta)`` in r's raw units, theta raw Q3.13 in [-PI, PI]."""
        arr = _is_array(r, theta)
        if arr:
            r = np.asarray(r, dtype=np.int64)
            theta = np.asarray(theta, dtype=np.int64)
        else:
            r, theta = int(r), int(theta)
        if (np.any(theta > PI) or np.any(theta < -PI)) if arr else not -PI <= theta <= PI:
            raise ValueError("CORDIC rotation angle must lie in [-PI, PI] (raw Q3.13)")
        return self.rotate_prescaled(self.prescale(r), theta)

    def rotate_prescaled(self, x0, theta):
        """:meth:`rotate` from an already prescaled start value ``x0 = prescale(r)``."""
        g = self._guard
        hi = (theta > HALF_PI) * 1
        lo = (theta < -HALF_PI) * 1
        x = x0 * (1 - 2 * (hi + lo))
        z = (theta << g) - hi * self._pi + lo * self._pi
        y = x * 0
        if isinstance(x, np.ndarray) or isinstance(z, np.ndarray):
            for i, a in enumerate(self._atan):
                d = 1 - 2 * _lt0(z)  # +1 when z >= 0
                x, y, z = x - d * (y >> i), y + d * (x >> i), z - d * a
        else:  # the same micro-rotations on Python ints, without the array helpers
            for i, a in enumerate(self._atan):
                if z >= 0:
                    x, y, z = x - (y >> i), y + (x >> i), z - a
                else:
                    x, y, z = x + (y >> i), y - (x >> i), z + a
        if isinstance(x, np.ndarray):
            return _round_shift(x, g), _round_shift(y, g)
        return int(_round_shift(x, g)), int(_round_shift(y, g))
