"""Amaranth board platforms used by this project (not shipped by amaranth-boards)."""

from .zedboard import ZedBoardPlatform

__all__ = ["ZedBoardPlatform"]
