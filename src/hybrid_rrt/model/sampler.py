"""Sampling: LFSR draws mapped into a core's sampling region, with an optional goal bias.

A sample is made from ``1 + dims`` 16-bit draws of the core's :class:`~.lfsr.Lfsr`, always in
this order, whether or not the goal is taken (so the LFSR advances by the same amount per sample):

1. ``u``: compared with ``goal_bias`` (0 to 65535): if ``u < goal_bias`` the sample is the goal;
2. one draw ``r_a`` per axis a (x, y[, z]): ``s_a = lo_a + ((r_a * span_a) >> 16)`` with
   ``span_a = hi_a - lo_a`` raw Q24.8 units.

So with probability ``goal_bias / 65536`` the sample is the goal, else it is uniform over the
2**16 points ``lo + k * span / 2**16`` (floored) of ``[lo, hi)``: a 16 x 17-bit product, one
DSP48E1. The region restricts where a core samples, which is how the paper's exploratory
decomposition gives each core its own part of the map.
"""

from dataclasses import dataclass

from ..checks import check_int
from ..fixed import COORD
from .lfsr import Lfsr

__all__ = ["Region", "Sampler", "DRAW_BITS", "MAX_SPAN"]

DRAW_BITS = 16
#: Largest region span per axis (raw units): 2**17 = 512 cells, the gateware's coordinate range.
MAX_SPAN = 1 << 17


@dataclass(frozen=True)
class Region:
    """An axis-aligned box ``[lo, hi)`` in raw Q24.8 units."""

    lo: tuple
    hi: tuple

    def __post_init__(self):
        if len(self.lo) != len(self.hi) or len(self.lo) not in (2, 3):
            raise ValueError(
                f"Region needs 2 or 3 axes with lo and hi each, not lo {self.lo!r} "
                f"and hi {self.hi!r}"
            )
        lo = tuple(COORD.check(v, "region lower bound") for v in self.lo)
        hi = tuple(COORD.check(v, "region upper bound") for v in self.hi)
        for a, (low, high) in enumerate(zip(lo, hi)):
            if high <= low:
                raise ValueError(
                    f"Region is empty on axis {'xyz'[a]}: "
                    f"{COORD.to_float(low):g} to {COORD.to_float(high):g} cells"
                )
            if high - low > MAX_SPAN:
                raise ValueError(
                    f"Region spans {COORD.to_float(high - low):g} cells on axis "
                    f"{'xyz'[a]}; at most {COORD.to_float(MAX_SPAN):g}"
                )
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @property
    def ndim(self):
        return len(self.lo)

    @property
    def span(self):
        return tuple(high - low for low, high in zip(self.lo, self.hi))

    def contains(self, p):
        return all(low <= v < high for v, low, high in zip(p, self.lo, self.hi))

    @classmethod
    def cells(cls, lo, hi):
        """A region from integer cell bounds ``[lo, hi)``."""
        return cls(tuple(int(v) << 8 for v in lo), tuple(int(v) << 8 for v in hi))


class Sampler:
    """Draws samples for one core (see the module docstring for the exact mapping)."""

    def __init__(self, seed, region, *, goal=None, goal_bias=0):
        if not isinstance(region, Region):
            raise TypeError(f"Region must be a Region, not {region!r}")
        goal_bias = check_int(goal_bias, "Goal bias", lo=0, hi=(1 << DRAW_BITS) - 1)
        if goal is not None:
            goal = tuple(COORD.check(v, "goal coordinate") for v in goal)
            if len(goal) != region.ndim:
                raise ValueError(f"Goal needs {region.ndim} coordinates, not {len(goal)}")
        elif goal_bias:
            raise ValueError("A goal bias needs a goal")
        self._lfsr = Lfsr(seed)
        self._region = region
        self._goal = goal
        self._goal_bias = goal_bias

    @property
    def lfsr(self):
        return self._lfsr

    def next(self):
        u = self._lfsr.draw(DRAW_BITS)
        s = tuple(
            lo + ((self._lfsr.draw(DRAW_BITS) * span) >> DRAW_BITS)
            for lo, span in zip(self._region.lo, self._region.span)
        )
        if self._goal is not None and u < self._goal_bias:
            return self._goal
        return s
