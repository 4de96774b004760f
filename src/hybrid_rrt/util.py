"""Small integer helpers shared by every layer (this module imports nothing from :mod:`hybrid_rrt`).

They sit at the bottom of the layer order with :mod:`hybrid_rrt.checks`, so a map, a model and
a gateware unit can all size things the same way without importing each other.
"""

__all__ = ["bits_for", "pow2_ceil"]


def pow2_ceil(n: int) -> int:
    """The smallest power of two that is at least ``n`` (1 for ``n <= 1``)."""
    return 1 << max(0, int(n - 1).bit_length())


def bits_for(n: int) -> int:
    """Unsigned bits needed for values 0 .. n - 1 (at least 1)."""
    return max(1, (int(n) - 1).bit_length())
