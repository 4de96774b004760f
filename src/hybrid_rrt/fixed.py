"""Fixed-point formats of the accelerator: the one place that defines them.

The paper's FPGA section fixes two formats, both two's complement:

* **coordinates**: Q24.8 in 32 bits (24 integer bits including the sign, 8 fraction bits), so one
  LSB is 1/256 = 0.00390625 of a unit. In this library the unit is one map cell (see
  :mod:`hybrid_rrt.maps`), so the integer part of a coordinate is a cell index.
* **angles**: Q3.13 in 16 bits (3 integer bits including the sign, 13 fraction bits), one LSB is
  1/8192 rad = 0.00012207 rad, range [-4, 4) rad, which holds [-pi, pi].

A value is carried as its *raw* integer (``round(value * 2**frac_bits)``). Conversion from floats
happens only in software (configuration, plots); the golden model and the gateware work on raw
integers exclusively.

Rounding (float to raw) is one of:

* ``"nearest"``: round half to even (IEEE default, ``numpy.rint``);
* ``"floor"``: towards minus infinity;
* ``"trunc"``: towards zero.

Overflow (a value outside the format's range) is one of:

* ``"error"`` (default): raise :class:`ValueError` naming the value and the range;
* ``"saturate"``: clamp to the most negative / most positive raw value;
* ``"wrap"``: keep the low ``width`` bits, as a two's complement register does.
"""

import math

import numpy as np

from .checks import check_int

__all__ = [
    "QFormat",
    "COORD",
    "ANGLE",
    "PI",
    "HALF_PI",
    "TWO_PI",
    "wrap_angle",
    "coord",
    "angle",
]

_ROUNDINGS = ("nearest", "floor", "trunc")
_OVERFLOWS = ("error", "saturate", "wrap")


class QFormat:
    """A two's complement (or unsigned) fixed-point format ``Q<int_bits>.<frac_bits>``.

    ``int_bits`` counts the sign bit of a signed format, as the paper does: Q24.8 is 32 bits wide.

    Parameters
    ----------
    int_bits : int
        Integer bits (including the sign bit when ``signed``). Non-negative.
    frac_bits : int
        Fraction bits. Non-negative.
    signed : bool
        Two's complement when true (default), unsigned otherwise.
    """

    def __init__(self, int_bits, frac_bits, *, signed=True):
        int_bits = check_int(int_bits, "Integer bits", lo=0)
        frac_bits = check_int(frac_bits, "Fraction bits", lo=0)
        if int_bits + frac_bits == 0:
            raise ValueError("Format must be at least 1 bit wide")
        if signed and int_bits == 0:
            raise ValueError("Signed format needs at least 1 integer bit for the sign")
        self._int_bits = int_bits
        self._frac_bits = frac_bits
        self._signed = bool(signed)

    @property
    def int_bits(self):
        return self._int_bits

    @property
    def frac_bits(self):
        return self._frac_bits

    @property
    def signed(self):
        return self._signed

    @property
    def width(self):
        """Total width in bits."""
        return self._int_bits + self._frac_bits

    @property
    def scale(self):
        """Raw units per 1.0 (``2**frac_bits``)."""
        return 1 << self._frac_bits

    @property
    def lsb(self):
        """Value of one LSB as a float."""
        return 1.0 / self.scale

    @property
    def min_raw(self):
        return -(1 << (self.width - 1)) if self._signed else 0

    @property
    def max_raw(self):
        return (1 << (self.width - 1)) - 1 if self._signed else (1 << self.width) - 1

    @property
    def min_value(self):
        return self.min_raw / self.scale

    @property
    def max_value(self):
        return self.max_raw / self.scale

    def __repr__(self):
        sign = "" if self._signed else "U"
        return f"{sign}Q{self._int_bits}.{self._frac_bits}"

    def __eq__(self, other):
        return (
            isinstance(other, QFormat)
            and other.int_bits == self.int_bits
            and other.frac_bits == self.frac_bits
            and other.signed == self.signed
        )

    def __hash__(self):
        return hash((self._int_bits, self._frac_bits, self._signed))

    # -- conversions --------------------------------------------------------------------------

    def to_raw(self, value, *, rounding="nearest", overflow="error", what="value"):
        """Convert a float (or array of floats) to raw integers.

        Returns a Python ``int`` for a scalar input and an ``int64`` array for an array input.
        """
        if rounding not in _ROUNDINGS:
            raise ValueError(f"Rounding must be one of {', '.join(_ROUNDINGS)}, not {rounding!r}")
        scalar = np.ndim(value) == 0
        x = np.asarray(value, dtype=np.float64) * self.scale
        if not np.all(np.isfinite(x)):
            raise ValueError(f"{what.capitalize()} must be finite, not {value!r}")
        if rounding == "nearest":
            r = np.rint(x)
        elif rounding == "floor":
            r = np.floor(x)
        else:
            r = np.trunc(x)
        # Range check on floats first so that huge values do not overflow int64.
        if overflow == "error":
            bad = (r < self.min_raw) | (r > self.max_raw)
            if np.any(bad):
                first = float(np.asarray(value, dtype=np.float64).ravel()[np.flatnonzero(bad)[0]])
                raise ValueError(
                    f"{what.capitalize()} {first!r} does not fit {self!r} "
                    f"(range {self.min_value!r} to {self.max_value!r})"
                )
            raw = r.astype(np.int64)
        elif overflow == "saturate":
            raw = np.clip(r, self.min_raw, self.max_raw).astype(np.int64)
        elif overflow == "wrap":
            raw = self.wrap(np.fmod(r, float(1 << 62)).astype(np.int64))
        else:
            raise ValueError(f"Overflow must be one of {', '.join(_OVERFLOWS)}, not {overflow!r}")
        return int(raw) if scalar else raw

    def to_float(self, raw):
        """Convert raw integer(s) to float(s)."""
        if np.ndim(raw) == 0:
            return int(raw) / self.scale
        return np.asarray(raw, dtype=np.float64) / self.scale

    def wrap(self, raw):
        """Keep the low ``width`` bits of raw integer(s), reinterpreted in this format."""
        mask = (1 << self.width) - 1
        if np.ndim(raw) == 0:
            v = int(raw) & mask
            if self._signed and v >> (self.width - 1):
                v -= 1 << self.width
            return v
        v = np.asarray(raw, dtype=np.int64) & mask
        if self._signed:
            v = np.where(v >> (self.width - 1) != 0, v - (1 << self.width), v)
        return v

    def saturate(self, raw):
        """Clamp raw integer(s) into this format's range."""
        if np.ndim(raw) == 0:
            return min(max(int(raw), self.min_raw), self.max_raw)
        return np.clip(np.asarray(raw, dtype=np.int64), self.min_raw, self.max_raw)

    def fits(self, raw):
        """Whether raw integer(s) lie in this format's range (elementwise for arrays)."""
        if np.ndim(raw) == 0:
            return self.min_raw <= int(raw) <= self.max_raw
        raw = np.asarray(raw)
        return (raw >= self.min_raw) & (raw <= self.max_raw)

    def check(self, raw, what="value"):
        """Return ``int(raw)`` if it fits, else raise :class:`ValueError` naming ``what``."""
        if isinstance(raw, bool) or not isinstance(raw, (int, np.integer)):
            raise TypeError(f"{what.capitalize()} must be a raw integer, not {raw!r}")
        raw = int(raw)
        if not self.fits(raw):
            raise ValueError(
                f"{what.capitalize()} {raw} does not fit {self!r} "
                f"(raw range {self.min_raw} to {self.max_raw})"
            )
        return raw

    def to_unsigned(self, raw):
        """Raw integer as the unsigned bit pattern a register of this width holds."""
        return int(raw) & ((1 << self.width) - 1)


#: Cartesian coordinates: Q24.8 in 32 bits.
COORD = QFormat(24, 8)
#: Angles in radians: Q3.13 in 16 bits.
ANGLE = QFormat(3, 13)

#: pi, pi/2 and 2*pi as raw Q3.13 (rounded to nearest). 2*pi does not fit Q3.13 itself; it is
#: used only in 17-bit intermediate sums (see :func:`wrap_angle`).
PI = round(math.pi * ANGLE.scale)  # 25736
HALF_PI = round(math.pi / 2 * ANGLE.scale)  # 12868
TWO_PI = 2 * PI  # 51472


def wrap_angle(raw):
    """Wrap a raw angle sum into [-PI, PI] (raw Q3.13 units).

    The input is a sum or difference of two angles in [-PI, PI], so it lies in [-2*PI, 2*PI]
    and needs 17 bits; one conditional add or subtract of ``TWO_PI`` brings it back, which is what
    the gateware does. Works elementwise on int arrays too.
    """
    if np.ndim(raw) == 0:
        raw = int(raw)
        if raw > PI:
            return raw - TWO_PI
        if raw < -PI:
            return raw + TWO_PI
        return raw
    raw = np.asarray(raw, dtype=np.int64)
    return np.where(raw > PI, raw - TWO_PI, np.where(raw < -PI, raw + TWO_PI, raw))


def coord(value, **kwargs):
    """Float coordinate (in cells) to raw Q24.8."""
    kwargs.setdefault("what", "coordinate")
    return COORD.to_raw(value, **kwargs)


def angle(value, **kwargs):
    """Float angle (radians) to raw Q3.13."""
    kwargs.setdefault("what", "angle")
    return ANGLE.to_raw(value, **kwargs)
