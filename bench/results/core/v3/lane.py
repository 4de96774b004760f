"""A research prototype for core v3 (issue 12; not part of the library): what the list walk of
the box method costs when several trees take turns on one node memory, one read per cycle.

    python3 bench/results/core/v3/lane.py > bench/results/core/v3/lane.json

checks it in Amaranth's simulator (random and all-tie lists against brute force), then
synthesises it with Yosys for 2 and 4 contexts (the JSON; about 15 s in all).

``ListLane(contexts, index_bits, coord_bits)``: ``contexts`` trees share one node memory
(``contexts * 2**index_bits`` words: x, y and the next node of the same box). Context ``c``
reads only in the cycles ``t`` with ``t % contexts == c``, so the next-pointer read of one
tree is back before its next turn, and the port reads every cycle while every context walks a
list. A walk starts at ``head[c]`` (``start[c]``; ``new[c]`` also clears the best: a new query
for sample ``(sx[c], sy[c])``) and ends at the all-ones index; the best ``(d2, index)`` is kept
with the model's tie rule (lower index wins a tie). ``busy[c]`` is high until the walk's last
node has left the three-stage distance pipeline (differences, DSP48E1 squares, sum and
compare).

What it leaves out of a core's search, on purpose: the box iterator, the skip and stop
bounds, the heads and inserts. It measures the per-read datapath that budget.py's second
table asks to be shared by two trees.
"""

import json
import random
import sys

from amaranth import Cat, Const, Module, Signal, signed
from amaranth.lib import wiring
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from prototype import figures, simulate  # beside this script


class ListLane(wiring.Component):
    def __init__(self, contexts=2, index_bits=8, coord_bits=15):
        if contexts < 2 or contexts & (contexts - 1):
            raise ValueError(f"Contexts must be a power of two of at least 2, not {contexts!r}")
        self.contexts, self.index_bits, self.coord_bits = contexts, index_bits, coord_bits
        self.d2_bits = 2 * coord_bits + 1
        self.ctx_bits = (contexts - 1).bit_length()
        word = 2 * coord_bits + index_bits
        super().__init__(
            {
                "start": In(1).array(contexts),
                "new": In(1).array(contexts),
                "head": In(index_bits).array(contexts),
                "sx": In(coord_bits).array(contexts),
                "sy": In(coord_bits).array(contexts),
                "busy": Out(1).array(contexts),
                "best_d2": Out(self.d2_bits).array(contexts),
                "best_idx": Out(index_bits).array(contexts),
                "w_en": In(1),
                "w_addr": In(index_bits + self.ctx_bits),
                "w_data": In(word),
            }
        )

    def elaborate(self, platform):
        m = Module()
        C, ib, cb = self.contexts, self.index_bits, self.coord_bits
        null = (1 << ib) - 1
        m.submodules.mem = mem = Memory(shape=2 * cb + ib, depth=C << ib, init=[])  # x | y | next
        rd, wr = mem.read_port(), mem.write_port()
        m.d.comb += [wr.en.eq(self.w_en), wr.addr.eq(self.w_addr), wr.data.eq(self.w_data)]

        slot = Signal(self.ctx_bits)
        m.d.sync += slot.eq(slot + 1)
        ptr = [Signal(ib, name=f"ptr{c}", init=null) for c in range(C)]
        walking = [Signal(name=f"walking{c}") for c in range(C)]  # a read is due or in flight
        # stage 0: issue; stage 1: data back (next pointer, differences); 2: squares; 3: update
        s1_v, s1_c, s1_i = Signal(), Signal(self.ctx_bits), Signal(ib)
        s2_v, s2_c, s2_i = Signal(), Signal(self.ctx_bits), Signal(ib)
        s3_v, s3_c, s3_i = Signal(), Signal(self.ctx_bits), Signal(ib)
        dx, dy = Signal(signed(cb + 1)), Signal(signed(cb + 1))
        px, py = Signal(2 * cb), Signal(2 * cb)

        cur, issue = Signal(ib), Signal()  # the pointer of the context whose turn it is
        for c in range(C):
            with m.If(slot == c):
                m.d.comb += [cur.eq(ptr[c]), issue.eq(walking[c] & (ptr[c] != null))]
        m.d.comb += [rd.addr.eq(Cat(cur, slot)), rd.en.eq(1)]
        m.d.sync += [s1_v.eq(issue), s1_c.eq(slot), s1_i.eq(cur)]

        x = rd.data[:cb]
        y = rd.data[cb : 2 * cb]
        nxt = rd.data[2 * cb :]
        sx = Signal(cb)
        sy = Signal(cb)
        for c in range(C):
            with m.If(s1_c == c):
                m.d.comb += [sx.eq(self.sx[c]), sy.eq(self.sy[c])]
        m.d.sync += [
            dx.eq(sx - x),
            dy.eq(sy - y),
            s2_v.eq(s1_v),
            s2_c.eq(s1_c),
            s2_i.eq(s1_i),
            px.eq(dx * dx),
            py.eq(dy * dy),
            s3_v.eq(s2_v),
            s3_c.eq(s2_c),
            s3_i.eq(s2_i),
        ]
        d2 = Signal(self.d2_bits)
        m.d.comb += d2.eq(px + py)

        for c in range(C):
            starts = self.start[c]
            with m.If(starts):
                m.d.sync += [ptr[c].eq(self.head[c]), walking[c].eq(1)]
                with m.If(self.new[c]):
                    m.d.sync += [
                        self.best_d2[c].eq(Const((1 << self.d2_bits) - 1)),
                        self.best_idx[c].eq(null),
                    ]
            with m.Elif(s1_v & (s1_c == c)):
                m.d.sync += ptr[c].eq(nxt)
                with m.If(nxt == null):
                    m.d.sync += walking[c].eq(0)
            inflight = Cat(*(v & (k == c) for v, k in ((s1_v, s1_c), (s2_v, s2_c), (s3_v, s3_c))))
            m.d.comb += self.busy[c].eq(walking[c] | inflight.any())
            with m.If(s3_v & (s3_c == c) & ~(starts & self.new[c])):
                better = (d2 < self.best_d2[c]) | (
                    (d2 == self.best_d2[c]) & (s3_i < self.best_idx[c])
                )
                with m.If(better):
                    m.d.sync += [self.best_d2[c].eq(d2), self.best_idx[c].eq(s3_i)]
        return m


def check(trials=20, seed=1):
    """Random lists in both contexts against brute force; raises on a difference."""
    rng = random.Random(seed)
    lane = ListLane()
    cb, ib, C = lane.coord_bits, lane.index_bits, lane.contexts
    null = (1 << ib) - 1
    failures = []

    async def bench(ctx):
        for t in range(trials):
            lists, samples = [], []
            for c in range(C):
                n = rng.randrange(1, 40)
                idx = rng.sample(range(null), n)
                pts = {i: (rng.randrange(1 << cb), rng.randrange(1 << cb)) for i in idx}
                if t % 4 == 0:  # ties: every node at the same distance
                    pts = dict.fromkeys(idx, (100, 100))
                for k, i in enumerate(idx):
                    nxt = idx[k + 1] if k + 1 < n else null
                    x, y = pts[i]
                    ctx.set(lane.w_en, 1)
                    ctx.set(lane.w_addr, i | (c << ib))
                    ctx.set(lane.w_data, x | (y << cb) | (nxt << 2 * cb))
                    await ctx.tick()
                ctx.set(lane.w_en, 0)
                lists.append(pts)
                samples.append((rng.randrange(1 << cb), rng.randrange(1 << cb)))
            for c in range(C):
                ctx.set(lane.sx[c], samples[c][0])
                ctx.set(lane.sy[c], samples[c][1])
                ctx.set(lane.head[c], next(iter(lists[c])))
                ctx.set(lane.start[c], 1)
                ctx.set(lane.new[c], 1)
            await ctx.tick()
            for c in range(C):
                ctx.set(lane.start[c], 0)
                ctx.set(lane.new[c], 0)
            cycles = 0
            while any(ctx.get(lane.busy[c]) for c in range(C)):
                await ctx.tick()
                cycles += 1
            reads = sum(len(p) for p in lists)
            for c in range(C):
                sx, sy = samples[c]
                want = min(((x - sx) ** 2 + (y - sy) ** 2, i) for i, (x, y) in lists[c].items())
                got = (ctx.get(lane.best_d2[c]), ctx.get(lane.best_idx[c]))
                if got != want:
                    failures.append((t, c, got, want))
            stats.append((reads, cycles))

    stats = []
    simulate(lane, bench, failures)
    return stats


def main():
    stats = check()
    reads = sum(r for r, _ in stats)
    cycles = sum(c for _, c in stats)
    print(
        f"pysim: {len(stats)} pairs of walks exact; {reads} reads in {cycles} cycles",
        file=sys.stderr,
    )
    out = {"reads": reads, "cycles": cycles}
    for contexts in (2, 4):
        out[f"contexts_{contexts}"] = figures(ListLane(contexts=contexts), f"v3_lane{contexts}")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
