"""A memory of struct words stored as two memories: some fields in block RAM, the rest in LUT RAM.

A box tree's node word is its positions and its angles (2-D differential on Map 1 at the N = 64
tree size: 15 + 15 + 16 = 46 bits x 256 nodes). 46 bits are wider than a RAMB18's 36-bit simple
dual port, so Yosys maps the word to a RAMB36; the positions alone (30 bits) fit one RAMB18, and
the angle (16 x 256) costs 64 LUTs as distributed RAM. :class:`SplitMemory` keeps the caller's
view of one memory with one synchronous read port and one write port (the signatures of
:mod:`amaranth.lib.memory`'s ports), and stores the ``distributed`` fields in a second memory
marked ``ram_style = "distributed"`` (Yosys' attribute for LUT RAM). Both halves share the
address, enable and read latency, so the split is invisible to the caller and to simulation.
"""

from __future__ import annotations

from collections.abc import Iterable

from amaranth import Module
from amaranth.lib import data, wiring
from amaranth.lib.memory import Memory, ReadPort, WritePort
from amaranth.lib.wiring import Out

__all__ = ["SplitMemory", "DISTRIBUTED", "BLOCK"]

#: The attributes that ask Yosys for LUT RAM (``memory_libmap``'s ``ram_style``).
DISTRIBUTED = {"ram_style": "distributed"}
#: The attributes that ask Yosys for block RAM.
BLOCK = {"ram_style": "block"}


class SplitMemory(wiring.Component):
    """One logical memory of ``layout`` words, ``depth`` deep, uninitialised.

    Parameters
    ----------
    layout : StructLayout
        The word.
    depth : int
        Words.
    distributed : iterable of str
        Fields stored in LUT RAM; the others go to a memory the synthesis tool maps as it
        sees fit (block RAM for the sizes of a box tree). Empty: one memory.

    Members
    -------
    read : Out(ReadPort.Signature(addr_width, layout))
        Synchronous read (``data`` the cycle after ``en``).
    write : Out(WritePort.Signature(addr_width, layout))
    """

    def __init__(
        self, layout: data.StructLayout, depth: int, *, distributed: Iterable[str] = ()
    ) -> None:
        if not isinstance(layout, data.StructLayout):
            raise TypeError(f"Layout must be a StructLayout, not {layout!r}")
        if not isinstance(depth, int) or isinstance(depth, bool):
            raise TypeError(f"Depth must be an integer, not {depth!r}")
        if depth < 1:
            raise ValueError(f"Depth must be a positive integer, not {depth!r}")
        names = [name for name, _ in layout]
        distributed = tuple(distributed)
        for f in distributed:
            if f not in names:
                raise ValueError(
                    f"Distributed field {f!r} is not a field of the layout ({', '.join(names)})"
                )
        if len(distributed) == len(names):
            raise ValueError("At least one field must stay out of LUT RAM")
        self._layout = layout
        self._depth = depth
        self._lut = [f for f in names if f in distributed]
        self._block = [f for f in names if f not in distributed]
        addr = max(1, (depth - 1).bit_length())
        super().__init__(
            {
                "read": Out(ReadPort.Signature(addr_width=addr, shape=layout)),
                "write": Out(WritePort.Signature(addr_width=addr, shape=layout)),
            }
        )

    def _part(self, fields):
        return data.StructLayout({f: self._layout[f].shape for f in fields})

    def elaborate(self, platform):
        m = Module()
        parts = [("block", self._block, None)]
        if self._lut:
            parts.append(("lut", self._lut, DISTRIBUTED))
        for name, fields, attrs in parts:
            mem = Memory(shape=self._part(fields), depth=self._depth, init=[], attrs=attrs)
            m.submodules[name] = mem
            rd, wr = mem.read_port(), mem.write_port()
            m.d.comb += [
                rd.addr.eq(self.read.addr),
                rd.en.eq(self.read.en),
                wr.addr.eq(self.write.addr),
                wr.en.eq(self.write.en),
            ]
            for f in fields:
                m.d.comb += [self.read.data[f].eq(rd.data[f]), wr.data[f].eq(self.write.data[f])]
        return m
