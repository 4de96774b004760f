"""The hierarchical write network: a binary tree of POLLs and FIFOs for any number of inputs.

Level by level the streams are paired: each pair goes through a :class:`~.poll.Poll` into a
first-word-fall-through :class:`~.stream_fifo.StreamFifo` (the paper's P and F blocks); an odd
stream out passes up to the next level unchanged. With 4 inputs: P0(0, 1) -> F00,
P1(2, 3) -> F01, then P(F00, F01) -> F10, the root. The root's output writes the roadmap.
"""

from amaranth import Module
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .poll import Poll
from .stream_fifo import StreamFifo

__all__ = ["HierarchicalNetwork", "tree_shape"]


def tree_shape(n):
    """The pairing, level by level: a list of levels, each a list of (left, right) node ids,
    where ids 0..n-1 are inputs and n, n+1, ... the FIFOs in creation order."""
    n = check_int(n, "Number of inputs", lo=1)
    nodes = list(range(n))
    nxt = n
    levels = []
    while len(nodes) > 1:
        pairs, up = [], []
        for k in range(0, len(nodes) - 1, 2):
            pairs.append((nodes[k], nodes[k + 1]))
            up.append(nxt)
            nxt += 1
        if len(nodes) % 2:
            up.append(nodes[-1])
        levels.append(pairs)
        nodes = up
    return levels


class HierarchicalNetwork(wiring.Component):
    """``n`` input streams merged into ``o``.

    Parameters
    ----------
    shape : ShapeLike
        Record shape.
    n : int
        Inputs (1 or more).
    fifo_depth : int
        Depth of every FIFO (default 16).

    Members
    -------
    i : In(stream.Signature(shape)).array(n)
    o : Out(stream.Signature(shape))
    """

    def __init__(self, shape, n, *, fifo_depth=16):
        n = check_int(n, "Number of inputs", lo=1)
        fifo_depth = check_int(fifo_depth, "FIFO depth", lo=1)
        self._levels = tree_shape(n)
        self._shape = shape
        self._n = n
        self._depth = fifo_depth
        super().__init__(
            {
                "i": In(stream.Signature(shape)).array(n),
                "o": Out(stream.Signature(shape)),
            }
        )

    @property
    def levels(self):
        return self._levels

    @property
    def polls(self):
        return sum(len(lv) for lv in self._levels)

    def elaborate(self, platform):
        m = Module()
        # Each entry is a stream *source* as seen from inside this module.
        streams = {k: wiring.flipped(self.i[k]) for k in range(self._n)}
        nxt = self._n
        for lv, pairs in enumerate(self._levels):
            for k, (left, right) in enumerate(pairs):
                poll = Poll(self._shape)
                fifo = StreamFifo(self._shape, self._depth)
                m.submodules[f"p{lv}_{k}"] = poll
                m.submodules[f"f{lv}_{k}"] = fifo
                wiring.connect(m, streams.pop(left), poll.a)
                wiring.connect(m, streams.pop(right), poll.b)
                wiring.connect(m, poll.o, fifo.i)
                streams[nxt] = fifo.o
                nxt += 1
        (root,) = streams.values()
        wiring.connect(m, root, wiring.flipped(self.o))
        return m
