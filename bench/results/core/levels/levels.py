"""Research on the early single tree (issue 12: its first 1,000 nodes cost about 3 times the
last 1,000): does another grid-level policy or skipping the boxes outside the tree's bounding
box help? The model's search is exact at every level and the skipped boxes are empty, so the
tree, its samples and every result stay the same (checked: the last record is compared); only
the reads change. One JSON line per variant, reads per query for each 1,000 nodes.

    python3 bench/results/core/levels/levels.py > bench/results/core/levels/levels.jsonl

Variants: the level for ``k * n`` nodes instead of ``n`` (k = 1 is the model's policy; k > 1
finer boxes, k < 1 coarser), and with ``bbox`` the search starts at the first ring that meets
the tree's bounding box (in boxes of the current level) and skips boxes outside it.
"""

import contextlib
import json

from hybrid_rrt.model import nearest
from hybrid_rrt.model.core import RrtCore
from hybrid_rrt.scenario import Scenario

NODES = 10_000


def _insert(k):
    def insert(self, p):
        if self.full:
            raise OverflowError(f"Tree is full ({self.capacity} nodes)")
        i = len(self._pos)
        self._pos.append(tuple(p))
        self._next.append(nearest.NULL)
        self._link(i)
        lo = getattr(self, "_bb_lo", list(p))
        hi = getattr(self, "_bb_hi", list(p))
        self._bb_lo = [min(a, b) for a, b in zip(lo, p)]
        self._bb_hi = [max(a, b) for a, b in zip(hi, p)]
        level = self._finest.level_for(max(1, int(k * len(self._pos))))
        if level < self._level:
            self._level = level
            self._grid = self._finest.level(level)
            self._head = [nearest.NULL] * self._grid.count
            for j in range(len(self._pos)):
                self._link(j)
            self.rebuilds += 1
            self.rebuild_reads += len(self._pos)
        return i

    return insert


def _nearest_bbox(self, s):
    """The model's search, starting at the first ring that meets the tree's bounding box and
    skipping the boxes outside it (they are empty)."""
    grid = self._grid
    head, nxt, pos = self._head, self._next, self._pos
    centre = grid.box_of(s)
    lo, hi = grid.box_of(self._bb_lo), grid.box_of(self._bb_hi)
    r = max(max(lo[a] - centre[a], centre[a] - hi[a], 0) for a in range(grid.ndim))
    best_i, best_d2 = nearest.NULL, None
    cost = nearest.SearchCost()
    while True:
        ring_best = best_d2
        for box in grid.ring(centre, r):
            cost.considered += 1
            if any(not lo[a] <= box[a] <= hi[a] for a in range(grid.ndim)):
                continue
            if ring_best is not None and ring_best < grid.lower_bound(s, box):
                continue
            cost.box_reads += 1
            i = head[grid.address(box)]
            while i != nearest.NULL:
                cost.node_reads += 1
                d2 = sum((a - b) * (a - b) for a, b in zip(s, pos[i]))
                if best_d2 is None or d2 < best_d2 or (d2 == best_d2 and i < best_i):
                    best_i, best_d2 = i, d2
                i = nxt[i]
        cost.rings += 1
        bound = grid.bound(s, centre, r)
        if bound is None or (best_d2 is not None and best_d2 < bound * bound):
            break
        r += 1
    return best_i, best_d2, cost


@contextlib.contextmanager
def policy(k, bbox):
    saved = nearest.BoxTree.insert, nearest.BoxTree.nearest
    nearest.BoxTree.insert = _insert(k)
    if bbox:
        nearest.BoxTree.nearest = _nearest_bbox
    try:
        yield
    finally:
        nearest.BoxTree.insert, nearest.BoxTree.nearest = saved


def run(k, bbox):
    cfg = Scenario(map="map1", kinematics="differential", n=1, nodes=NODES).plan().configs[0]
    with policy(k, bbox):
        core = RrtCore(cfg)
        trace = core.enable_trace()
        core.grow(NODES)
    windows = [[0, 0, 0] for _ in range(NODES // 1000)]
    for size, _ok, cost, _map_reads in trace:
        w = windows[min(size // 1000, len(windows) - 1)]
        w[0] += 1
        w[1] += cost.box_reads + cost.node_reads
        w[2] += cost.considered
    reads = [r / s for s, r, _ in windows]
    return {
        "k": k,
        "bbox": bbox,
        "finest": list(core.tree.finest.dims),
        "samples": core.stats.samples,
        "reads_per_query": [round(x, 1) for x in reads],
        "boxes_considered_per_query": [round(c / s, 1) for s, _, c in windows],
        "first_over_last": round(reads[0] / reads[-1], 2),
        "rebuild_reads": core.stats.rebuild_reads,
        "last_record": list(core.records[-1][3]),
    }


if __name__ == "__main__":
    for k, bbox in ((1, False), (4, False), (16, False), (0.25, False), (1, True), (4, True)):
        print(json.dumps(run(k, bbox)), flush=True)
