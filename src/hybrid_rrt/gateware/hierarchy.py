"""The hierarchical write network: a tree of POLLs and FIFOs for any number of inputs.

The paper's hierarchy: "At the deepest level, P0 chronologically polls RRT0, RRT1. P1 polls
RRT2, RRT3 and so on. Going up, F00 polls P0, P1. F01 polls P2, P3 and so on. Going up a level,
F10 polls F00, F01 [...]". So the tree has two kinds of node:

* at the deepest level, **P** blocks: a registered :class:`~.poll.Poll` of the cores;
* above it, **F** blocks: a first-word-fall-through :class:`~.stream_fifo.StreamFifo` whose
  write port polls its children (an unregistered :class:`~.poll.Poll` in front of it: the FIFO
  is the node's only storage, no register between the POLL and the FIFO, none after it).

The root (a P block when the tree has a single level) writes the roadmap. Level by level the
streams are grouped ``radix`` at a time (:func:`tree_shape`); a last group of one stream passes
up to the next level unchanged, a shorter group gets a POLL of fewer ways.

**Deviation from the paper: 4-way POLLs.** The paper draws a binary tree (``radix=2``, which
this class builds on request). The default, ``radix=4``, merges four streams per node with
one 4-way cyclic POLL: the same polling (each child in turn, one per cycle), with the two
binary levels of the paper's tree folded into one. On xc7 that is the cheaper tree: a
4:1 multiplexer of a record bit is one LUT6, as is a 2:1 one, so the N - 1 record
multiplexers of a binary tree become about (N - 1) / 3, and a third of the nodes' registers,
FIFOs and control go with them (N = 64: 21 nodes instead of 63). The root still takes one
record per cycle when its children have records; a lone busy child of a node is served every
fourth cycle instead of every second.

With 16 inputs at ``radix=4``: P0(0..3), P1(4..7), P2(8..11), P3(12..15), then F(P0..P3), the
root. At ``radix=2`` with 4 inputs: P0(0, 1), P1(2, 3), then F(P0, P1), the root.
"""

from __future__ import annotations

from amaranth.hdl import ShapeLike

from amaranth import Module
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from .poll import Poll
from .stream_fifo import StreamFifo

__all__ = ["HierarchicalNetwork", "tree_shape", "DEFAULT_RADIX"]

#: children per POLL of the default tree (see the module docstring)
DEFAULT_RADIX = 4


def tree_shape(n: int, radix: int = DEFAULT_RADIX) -> list[list[tuple[int, ...]]]:
    """The grouping, level by level: a list of levels, each a list of tuples of node ids (the
    children of one POLL), where ids 0..n-1 are inputs and n, n+1, ... the nodes in creation
    order."""
    n = check_int(n, "Number of inputs", lo=1)
    radix = check_int(radix, "Tree radix", lo=2, hi=16)
    nodes = list(range(n))
    nxt = n
    levels = []
    while len(nodes) > 1:
        groups, up = [], []
        for k in range(0, len(nodes), radix):
            group = tuple(nodes[k : k + radix])
            if len(group) == 1:
                up.append(group[0])
                continue
            groups.append(group)
            up.append(nxt)
            nxt += 1
        levels.append(groups)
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
    radix : int
        Children per POLL (default :data:`DEFAULT_RADIX` = 4; 2: the paper's binary tree).

    Members
    -------
    i : In(stream.Signature(shape)).array(n)
    o : Out(stream.Signature(shape))
    """

    def __init__(
        self, shape: ShapeLike, n: int, *, fifo_depth: int = 16, radix: int = DEFAULT_RADIX
    ) -> None:
        n = check_int(n, "Number of inputs", lo=1)
        fifo_depth = check_int(fifo_depth, "FIFO depth", lo=1)
        self._levels = tree_shape(n, radix)
        self._shape = shape
        self._n = n
        self._depth = fifo_depth
        self._radix = radix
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
    def radix(self):
        return self._radix

    @property
    def polls(self):
        """POLLs in the tree (P and F blocks)."""
        return sum(len(lv) for lv in self._levels)

    @property
    def fifos(self):
        """FIFOs in the tree (the F blocks: every node above the deepest level)."""
        return sum(len(lv) for lv in self._levels[1:])

    @property
    def capacity(self):
        """The most records of one input the tree can hold: a P register and a FIFO per level
        above it on the input's longest path (0 for one input: no node)."""
        return 1 + (len(self._levels) - 1) * self._depth if self._levels else 0

    def elaborate(self, platform):
        m = Module()
        # Each entry is a stream *source* as seen from inside this module.
        streams = {k: wiring.flipped(self.i[k]) for k in range(self._n)}
        nxt = self._n
        for lv, groups in enumerate(self._levels):
            for k, group in enumerate(groups):
                if lv == 0:  # P block: the registered POLL of the cores
                    poll = Poll(self._shape, len(group))
                    m.submodules[f"p{lv}_{k}"] = poll
                    out = poll.o
                else:  # F block: a FIFO whose write port polls its children
                    poll = Poll(self._shape, len(group), registered=False)
                    fifo = StreamFifo(self._shape, self._depth)
                    m.submodules[f"p{lv}_{k}"] = poll
                    m.submodules[f"f{lv}_{k}"] = fifo
                    wiring.connect(m, poll.o, fifo.i)
                    out = fifo.o
                for j, child in enumerate(group):
                    wiring.connect(m, streams.pop(child), poll.i[j])
                streams[nxt] = out
                nxt += 1
        (root,) = streams.values()
        wiring.connect(m, root, wiring.flipped(self.o))
        return m
