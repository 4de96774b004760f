"""Data layouts shared by the gateware and the testbenches.

A coordinate is ``signed(32)`` (raw Q24.8) and an angle ``signed(16)`` (raw Q3.13), exactly the
formats of :mod:`hybrid_rrt.fixed`. A *position* is an array of ``dims`` coordinates, a *state*
a struct with one field per state component of the robot, and a *node record* what a core emits
and the roadmap stores: ``core``, ``index``, ``parent`` and ``state``.

A record is sized to its design: ``core`` and ``index``/``parent`` to the core count and the
capacity, and its state's positions to the map (:func:`coord_bits_for`): every accepted node lies
in a free cell of the grid, so a stored coordinate is an unsigned ``coord_bits``-bit Q24.8 value
(15 bits on a 128-cell map instead of 32). Angles keep their 16 bits. On Map 1 at N = 64 a 2-D
record is 68 bits instead of 102: every FIFO, multiplexer and memory word of the write network
shrinks with it.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

from amaranth.hdl import Shape

from amaranth import signed, unsigned
from amaranth.lib import data

from ..fixed import ANGLE, COORD
from ..model.core import NodeRecord
from ..util import bits_for

if TYPE_CHECKING:
    from ..maps.grid import OccupancyGrid
    from ..model.kinematics import Kinematics

__all__ = [
    "coord_shape",
    "angle_shape",
    "position_layout",
    "state_layout",
    "record_layout",
    "record_state_layout",
    "coord_bits_for",
    "state_fields",
    "record_from_const",
    "record_to_value",
    "record_to_int",
    "record_from_int",
    "pack",
    "bits_for",
]


def coord_shape() -> Shape:
    return signed(COORD.width)


def angle_shape() -> Shape:
    return signed(ANGLE.width)


def position_layout(dims: int) -> data.ArrayLayout:
    return data.ArrayLayout(coord_shape(), dims)


def state_fields(kinematics: Kinematics) -> list[tuple[str, Shape]]:
    """``(name, shape)`` of each state component."""
    return [
        (f, angle_shape() if f in kinematics.angle_fields else coord_shape())
        for f in kinematics.fields
    ]


def state_layout(kinematics: Kinematics) -> data.StructLayout:
    return data.StructLayout(dict(state_fields(kinematics)))


def coord_bits_for(grid: OccupancyGrid) -> int:
    """Bits of a stored coordinate for ``grid``: every position lies in [0, extent), extent the
    largest axis in raw Q24.8 units (at least 8 bits: one cell)."""
    extent = max(grid.shape) << 8
    return max(8, (extent - 1).bit_length())


def record_state_layout(kinematics: Kinematics, coord_bits: int) -> data.StructLayout:
    """A state as a record stores it: positions ``unsigned(coord_bits)``, angles 16-bit."""
    return data.StructLayout(
        {
            f: angle_shape() if f in kinematics.angle_fields else unsigned(coord_bits)
            for f in kinematics.fields
        }
    )


def record_layout(
    kinematics: Kinematics, *, index_bits: int, core_bits: int, coord_bits: int
) -> data.StructLayout:
    return data.StructLayout(
        {
            "core": unsigned(core_bits),
            "index": unsigned(index_bits),
            "parent": unsigned(index_bits),
            "state": record_state_layout(kinematics, coord_bits),
        }
    )


def record_from_const(const: Any, kinematics: Kinematics) -> NodeRecord:
    """A :class:`~hybrid_rrt.model.core.NodeRecord` from a simulator value of a record."""
    state = tuple(int(getattr(const.state, f)) for f in kinematics.fields)
    return NodeRecord(int(const.core), int(const.index), int(const.parent), state)


def record_to_value(rec: NodeRecord, kinematics: Kinematics) -> dict[str, Any]:
    """A dict for ``ctx.set`` / ``Layout.const`` from a NodeRecord."""
    return {
        "core": rec.core,
        "index": rec.index,
        "parent": rec.parent,
        "state": dict(zip(kinematics.fields, rec.state)),
    }


def pack(layout: data.Layout, value: Any) -> int:
    """The bit pattern (an unsigned int) of ``value`` in ``layout``, as a cocotb handle takes
    it and a host register reads it."""
    return layout.const(value).as_value().value & ((1 << layout.size) - 1)


def record_to_int(
    rec: NodeRecord, kinematics: Kinematics, *, index_bits: int, core_bits: int, coord_bits: int
) -> int:
    """The record's bit pattern as an integer (what a cocotb handle of the payload reads)."""
    layout = record_layout(
        kinematics, index_bits=index_bits, core_bits=core_bits, coord_bits=coord_bits
    )
    return pack(layout, record_to_value(rec, kinematics))


def record_from_int(
    value: int, kinematics: Kinematics, *, index_bits: int, core_bits: int, coord_bits: int
) -> NodeRecord:
    """The :class:`~hybrid_rrt.model.core.NodeRecord` of a record's bit pattern (what
    :func:`record_to_int` gives): the fields of :func:`record_layout` cut out with shifts and
    masks, signed ones sign-extended, the same values as ``layout.from_bits(value)`` at about a
    hundredth of its cost (a testbench decodes every record of a roadmap)."""
    fields = _field_slices(kinematics, index_bits, core_bits, coord_bits)
    out = []
    for offset, width, signed_ in fields:
        v = (value >> offset) & ((1 << width) - 1)
        if signed_ and v >> (width - 1):
            v -= 1 << width
        out.append(v)
    return NodeRecord(out[0], out[1], out[2], tuple(out[3:]))


@functools.cache
def _field_slices(kinematics, index_bits, core_bits, coord_bits):
    """``(offset, width, signed)`` of core, index, parent and each state field, in that order,
    read off :func:`record_layout` (so the two cannot disagree)."""
    layout = record_layout(
        kinematics, index_bits=index_bits, core_bits=core_bits, coord_bits=coord_bits
    )
    top = dict(layout)
    slices = [
        (top[k].offset, top[k].shape.width, top[k].shape.signed)
        for k in ("core", "index", "parent")
    ]
    state = dict(top["state"].shape)
    for name in kinematics.fields:
        f = state[name]
        slices.append((top["state"].offset + f.offset, f.shape.width, f.shape.signed))
    return tuple(slices)
