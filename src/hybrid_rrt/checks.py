"""Argument checks shared by every layer (this module imports nothing from :mod:`hybrid_rrt`).

The convention, as in Amaranth's own library: a wrong *type* raises :class:`TypeError`, a right
type with a wrong *value* raises :class:`ValueError` (or a subclass the caller names, such as
:class:`hybrid_rrt.maps.MapError`), and every message names the parameter and repeats what was
given::

    >>> check_int(4, "Depth", lo=1)
    4
    >>> check_int(1.5, "Depth", lo=1)
    Traceback (most recent call last):
    TypeError: Depth must be an integer, not 1.5
    >>> check_int(0, "Depth", lo=1)
    Traceback (most recent call last):
    ValueError: Depth must be a positive integer, not 0

An integer is any :class:`numbers.Integral` (Python ints and NumPy integer scalars) except
:class:`bool`: ``True`` is a flag, not a count. The value is returned as a Python ``int``, so
NumPy scalars never leak into Amaranth shapes.
"""

import numbers

__all__ = ["check_int", "int_range_text"]


def int_range_text(lo: int | None = None, hi: int | None = None) -> str:
    """What an integer from ``lo`` to ``hi`` (either may be None: unbounded) is called in a
    message: "an integer", "a non-negative integer", "a positive integer", "an integer of at
    least 2", "an integer of at most 7" or "an integer from 1 to 30"."""
    if lo is None and hi is None:
        return "an integer"
    if hi is None:
        if lo == 0:
            return "a non-negative integer"
        if lo == 1:
            return "a positive integer"
        return f"an integer of at least {lo}"
    if lo is None:
        return f"an integer of at most {hi}"
    return f"an integer from {lo} to {hi}"


def check_int(
    value: object,
    name: str,
    *,
    lo: int | None = None,
    hi: int | None = None,
    error: type[Exception] = ValueError,
) -> int:
    """Return ``value`` as an ``int`` if it is an integer with ``lo <= value <= hi``.

    Parameters
    ----------
    value : object
        What the caller was given.
    name : str
        The parameter as the message starts with it, e.g. "Depth" or "Number of cores".
    lo, hi : int or None
        Inclusive bounds; None leaves that side open.
    error : type
        The exception for an out-of-range value: :class:`ValueError` (default) or a subclass.

    Raises
    ------
    TypeError
        "<name> must be an integer, not <value!r>" when ``value`` is not an integer (a
        :class:`bool` is not).
    error
        "<name> must be a positive integer, not 0", "... an integer from 1 to 30, not 31" (see
        :func:`int_range_text`) when it is out of range.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, not {value!r}")
    value = int(value)
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise error(f"{name} must be {int_range_text(lo, hi)}, not {value!r}")
    return value
