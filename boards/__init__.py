"""Amaranth board platforms used by this project (not shipped by amaranth-boards).

This folder stays at the repository root (the design card) and ships inside the distribution as
:mod:`hybrid_rrt.boards` (``package-dir`` in ``pyproject.toml``): ``from hybrid_rrt.boards import
ZedBoardPlatform`` works from a wheel and from an editable install alike.
"""

from .zedboard import ZedBoardPlatform

__all__ = ["ZedBoardPlatform"]
