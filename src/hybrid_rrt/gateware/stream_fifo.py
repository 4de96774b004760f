"""A first-word-fall-through FIFO with stream interfaces.

amaranth 0.5's FIFOs are plain Elaboratables with ``w_*``/``r_*`` signals; this wraps
:class:`amaranth.lib.fifo.SyncFIFO` as a component with ``i`` and ``o`` streams, so it composes
with ``wiring.connect``. It is first-word-fall-through: the head record is on ``o.payload``
straight from the storage's asynchronous read (distributed LUT-RAM, RAM32M: 6 bits of 32
words per 4 LUTs), with no output register. The reader of a FIFO in the hierarchical network
is a POLL, which has its own register (or is the next FIFO's write port), so an output
register here would store every record twice: the earlier
:class:`~amaranth.lib.fifo.SyncFIFOBuffered` cost one flip-flop per record bit and a clock
enable per FIFO more, and a cycle of latency. A record written in one cycle can be read in the
next; ``level`` counts every record held.
"""

from __future__ import annotations

from amaranth.hdl import ShapeLike

from amaranth import Module
from amaranth.hdl import Shape
from amaranth.lib import stream, wiring
from amaranth.lib.fifo import SyncFIFO
from amaranth.lib.wiring import In, Out

from ..checks import check_int

__all__ = ["StreamFifo"]


class StreamFifo(wiring.Component):
    """FIFO of ``depth`` payloads of ``shape``.

    Members
    -------
    i : In(stream.Signature(shape))
    o : Out(stream.Signature(shape))
    level : Out(range(depth + 1))
    """

    def __init__(self, shape: ShapeLike, depth: int) -> None:
        depth = check_int(depth, "Depth", lo=1)
        self._shape = shape
        self._depth = depth
        super().__init__(
            {
                "i": In(stream.Signature(shape)),
                "o": Out(stream.Signature(shape)),
                "level": Out(range(depth + 1)),
            }
        )

    @property
    def depth(self):
        return self._depth

    def elaborate(self, platform):
        m = Module()
        width = Shape.cast(self._shape).width
        m.submodules.fifo = fifo = SyncFIFO(width=width, depth=self._depth)
        m.d.comb += [
            fifo.w_data.eq(self.i.payload),
            fifo.w_en.eq(self.i.valid),
            self.i.ready.eq(fifo.w_rdy),
            self.o.payload.eq(fifo.r_data),
            self.o.valid.eq(fifo.r_rdy),
            fifo.r_en.eq(self.o.ready),
            self.level.eq(fifo.level),
        ]
        return m
