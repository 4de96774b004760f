"""Fixed-point CORDIC: vectoring (atan2 and magnitude) and rotation, bit-exact definition.

Both modes work on raw integers: coordinates in Q24.8 raw units, angles in Q3.13 raw units
(:mod:`hybrid_rrt.fixed`). Parameters: ``iterations`` (n), ``guard`` (g, extra fraction bits) and
``norm_bits`` (T, the vectoring normalisation target). Constants derived from them:

* ``atan_table[i] = round(atan(2**-i) * 2**(13 + g))`` for ``i = 0 .. n-1`` (z is Q4.(13+g));
* ``pi_internal = round(pi * 2**(13 + g))``;
* ``inv_gain = round(2**17 / K)``, ``K = prod(sqrt(1 + 2**(-2 i)), i < n)``: an 18-bit constant, so
  each gain correction is one DSP48E1 multiply (25 x 18).

``>>`` is an arithmetic (flooring) right shift and ``round_shift(v, k) = (v + 2**(k-1)) >> k``
(round half up, identity for k = 0). One iteration is one clock cycle of the iterative gateware.
Every intermediate value fits a signed register of ``T + 3`` bits (x, y) and ``17 + g`` bits (z).

**Vectoring** ``vector(x, y) -> (angle, magnitude)``, inputs ``|x|, |y| < 2**T``::

    neg = x < 0                                   # rotate by pi into the right half plane
    z   = (pi_internal if y >= 0 else -pi_internal) if neg else 0
    if neg: x, y = -x, -y
    m   = x | (y if y >= 0 else ~y)               # ones' complement magnitude of y
    s   = max(0, T - m.bit_length())              # normalise: MSB of m to bit T-1
    x, y = x << s, y << s
    for i in range(n):
        if y >= 0: x, y, z = x + (y >> i), y - (x >> i), z + atan_table[i]
        else:      x, y, z = x - (y >> i), y + (x >> i), z - atan_table[i]
    angle = round_shift(z, g); angle -= TWO_PI if angle > PI; angle += TWO_PI if angle < -PI
    magnitude = round_shift(x * inv_gain, 17 + s)

Normalisation gives every input the same relative precision, so the angle error does not grow for
short vectors (a 1-unit vector gets the precision of a 2**T one). atan2(0, 0) is whatever the
iterations produce from (0, 0) (every step takes the ``y >= 0`` branch), about 1.74 rad.

**Rotation** ``rotate(r, theta) -> (x, y)``, ``|r| < 2**(T - g)``, theta raw Q3.13 in [-PI, PI]::

    if theta > HALF_PI:    x0, z = -r, (theta << g) - pi_internal
    elif theta < -HALF_PI: x0, z = -r, (theta << g) + pi_internal
    else:                  x0, z =  r,  theta << g
    x, y = x0 << g, 0
    for i in range(n):
        if z >= 0: x, y, z = x - (y >> i), y + (x >> i), z - atan_table[i]
        else:      x, y, z = x + (y >> i), y - (x >> i), z + atan_table[i]
    out = (round_shift(x * inv_gain, 17 + g), round_shift(y * inv_gain, 17 + g))

Every method accepts Python ints or NumPy int64 arrays (elementwise), with one implementation.
"""

import math

import numpy as np

from ..fixed import ANGLE, HALF_PI, PI, TWO_PI

__all__ = ["Cordic", "INV_GAIN_BITS"]

INV_GAIN_BITS = 17


def _is_array(*values):
    return any(isinstance(v, np.ndarray) for v in values)


def _lt0(v):
    """1 where v < 0 else 0, for ints and int arrays alike."""
    return (v < 0).astype(np.int64) if isinstance(v, np.ndarray) else int(v < 0)


class Cordic:
    """A CORDIC definition (see the module docstring for the exact algorithm).

    Parameters
    ----------
    iterations : int
        Micro-rotations per operation, 1 to 30 (default 16).
    guard : int
        Extra fraction bits of z, and of x/y in rotation mode, 0 to 12 (default 5).
    norm_bits : int
        Vectoring normalisation target T, 8 to 24 (default 19): vectoring inputs must satisfy
        ``|x|, |y| < 2**T`` and rotation inputs ``|r| < 2**(T - guard)``.
    """

    def __init__(self, iterations=16, guard=5, *, norm_bits=19):
        if isinstance(iterations, bool) or not isinstance(iterations, int) \
                or not 1 <= iterations <= 30:
            raise ValueError(f"Iterations must be an integer from 1 to 30, not {iterations!r}")
        if isinstance(guard, bool) or not isinstance(guard, int) or not 0 <= guard <= 12:
            raise ValueError(f"Guard bits must be an integer from 0 to 12, not {guard!r}")
        if isinstance(norm_bits, bool) or not isinstance(norm_bits, int) \
                or not 8 <= norm_bits <= 24:
            raise ValueError(f"Normalisation bits must be an integer from 8 to 24, "
                             f"not {norm_bits!r}")
        if guard >= norm_bits:
            raise ValueError(f"Guard bits ({guard}) must be fewer than normalisation bits "
                             f"({norm_bits})")
        self._iterations = iterations
        self._guard = guard
        self._norm_bits = norm_bits
        zscale = 1 << (ANGLE.frac_bits + guard)
        self._atan = tuple(round(math.atan(2.0 ** -i) * zscale) for i in range(iterations))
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
    def norm_bits(self):
        return self._norm_bits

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
        return 1 << self._norm_bits

    @property
    def rotate_limit(self):
        """Exclusive bound on ``|r|`` of :meth:`rotate`."""
        return 1 << (self._norm_bits - self._guard)

    @property
    def xy_width(self):
        """Signed width that holds every x/y intermediate."""
        return self._norm_bits + 3

    @property
    def z_width(self):
        """Signed width that holds every z intermediate (|z| < 2*pi + sum(atan) < 16)."""
        return ANGLE.width + 1 + self._guard

    def __repr__(self):
        return (f"Cordic(iterations={self._iterations}, guard={self._guard}, "
                f"norm_bits={self._norm_bits})")

    def __eq__(self, other):
        return (isinstance(other, Cordic) and other.iterations == self.iterations
                and other.guard == self.guard and other.norm_bits == self.norm_bits)

    def __hash__(self):
        return hash((self._iterations, self._guard, self._norm_bits))

    # -- operations -----------------------------------------------------------------------------
    @staticmethod
    def _round_shift(v, bits):
        if isinstance(bits, int) and bits == 0:
            return v
        return (v + (1 << (bits - 1))) >> bits

    @staticmethod
    def _check(values, limit, what):
        for v in values:
            if np.any(np.abs(v) >= limit):
                raise ValueError(f"CORDIC {what} magnitude must be below {limit}")

    def vector(self, x, y):
        """atan2(y, x) as raw Q3.13 and ``|(x, y)|`` in the inputs' raw units."""
        arr = _is_array(x, y)
        if arr:
            x = np.asarray(x, dtype=np.int64)
            y = np.asarray(y, dtype=np.int64)
        else:
            x, y = int(x), int(y)
        self._check((x, y), self.vector_limit, "vectoring input")
        neg = _lt0(x)
        z = neg * self._pi * (1 - 2 * _lt0(y))
        sign = 1 - 2 * neg
        x, y = x * sign, y * sign
        m = x | (y ^ -_lt0(y))                  # y ^ -1 == ~y for negative y
        if arr:
            s = np.maximum(0, self._norm_bits - _bit_length(m))
        else:
            s = max(0, self._norm_bits - m.bit_length())
        x, y = x << s, y << s
        for i, a in enumerate(self._atan):
            d = 1 - 2 * _lt0(y)                 # +1 when y >= 0
            x, y, z = x + d * (y >> i), y - d * (x >> i), z + d * a
        ang = self._round_shift(z, self._guard)
        ang = ang - TWO_PI * (ang > PI) + TWO_PI * (ang < -PI)
        mag = self._round_shift(x * self._inv_gain, INV_GAIN_BITS + s)
        if not arr:
            return int(ang), int(mag)
        return np.asarray(ang, dtype=np.int64), mag

    def rotate(self, r, theta):
        """``(r cos theta, r sin theta)`` in r's raw units, theta raw Q3.13 in [-PI, PI]."""
        arr = _is_array(r, theta)
        if arr:
            r = np.asarray(r, dtype=np.int64)
            theta = np.asarray(theta, dtype=np.int64)
        else:
            r, theta = int(r), int(theta)
        self._check((r,), self.rotate_limit, "rotation input")
        if np.any(theta > PI) or np.any(theta < -PI):
            raise ValueError("CORDIC rotation angle must lie in [-PI, PI] (raw Q3.13)")
        hi = (theta > HALF_PI) * 1
        lo = (theta < -HALF_PI) * 1
        x = (r * (1 - 2 * (hi + lo))) << self._guard
        z = (theta << self._guard) - hi * self._pi + lo * self._pi
        y = x * 0
        for i, a in enumerate(self._atan):
            d = 1 - 2 * _lt0(z)                 # +1 when z >= 0
            x, y, z = x - d * (y >> i), y + d * (x >> i), z - d * a
        shift = INV_GAIN_BITS + self._guard
        return (self._round_shift(x * self._inv_gain, shift),
                self._round_shift(y * self._inv_gain, shift))


def _bit_length(v):
    """Elementwise int.bit_length of a non-negative int64 array."""
    v = np.asarray(v, dtype=np.int64)
    out = np.zeros(v.shape, dtype=np.int64)
    for b in range(63):
        out += (v >> b) != 0
    return out
