"""A first-word-fall-through FIFO with stream interfaces.

amaranth 0.5's FIFOs are plain Elaboratables with ``w_*``/``r_*`` signals; this wraps
:class:`amaranth.lib.fifo.SyncFIFOBuffered` (first-word-fall-through, output registered, block
RAM or LUT-RAM storage) as a component with ``i`` and ``o`` streams, so it composes with
``wiring.connect``.
"""

from amaranth import Module, unsigned
from amaranth.hdl import Shape
from amaranth.lib import data, stream, wiring
from amaranth.lib.fifo import SyncFIFOBuffered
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

    def __init__(self, shape, depth):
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
        m.submodules.fifo = fifo = SyncFIFOBuffered(width=width, depth=self._depth)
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
