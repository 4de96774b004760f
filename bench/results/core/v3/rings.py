"""A research prototype for core v3 (issue 12; not part of the library): the box method's ring
iterator, skip test and stop test for several trees on one shared datapath.

    python3 bench/results/core/v3/rings.py > bench/results/core/v3/rings.json

checks it in Amaranth's simulator against :class:`hybrid_rrt.model.nearest.BoxTree` (the
testbench plays the list walker: it takes each box the iterator emits, walks the model's list
and hands back the best), then synthesises it with Yosys for 2 and 4 contexts, each with a
box shift per tree (an input) and with one shift fixed at elaboration (the JSON; about 30 s).

``RingIterator(contexts, grid_bits, coord_bits, shift_bits)``: each context searches one tree
on a ``2**grid_bits`` square box grid with its own origin and box shift. Context ``c`` owns
the cycles ``t`` with ``t % contexts == c``: in its cycle it steps through the boxes of its
current ring in the model's order (rows of y, then x); the shared skip pipeline (each axis'
gap from shifts of the sample's offset in its box, the larger gap squared on a DSP48E1,
compared with the best at the ring's start) sends the boxes not skipped to the context's box
queue (``box`` stream, a 4-deep FIFO per context). After a ring, once the context's queue is
empty and its walker idle (``walk_busy``), the ring bound is squared and compared with the
walker's best: the search ends (``done``) or the next ring starts.

Simplifications against the model, on purpose: one grid level (the model refines its level
as the tree grows; here the tree is given at the finest level), and the sample inside the
grid (the model clamps points outside it to the edge boxes). Positions of a ring that fall
outside the grid cost a cycle each. It measures the control a search lane needs beside the
list walk of ``lane.py``.
"""

import json
import random
import sys

from amaranth import Cat, Const, Module, Mux, Signal, signed, unsigned
from amaranth.lib import data, stream, wiring
from amaranth.lib.fifo import SyncFIFO
from amaranth.lib.wiring import In, Out

from hybrid_rrt.model.nearest import BoxGrid, BoxTree
from prototype import figures, simulate  # beside this script

_IDLE, _RING, _DRAIN, _DECIDE = range(4)
_QUEUE = 4


class RingIterator(wiring.Component):
    def __init__(self, contexts=2, grid_bits=3, coord_bits=15, shift_bits=4, fixed_shift=None):
        if contexts < 2 or contexts & (contexts - 1):
            raise ValueError(f"Contexts must be a power of two of at least 2, not {contexts!r}")
        self.contexts, self.gb, self.cb, self.sb = contexts, grid_bits, coord_bits, shift_bits
        self.ctx_bits = (contexts - 1).bit_length()
        self.d2_bits = 2 * coord_bits + 1
        self.fixed_shift = fixed_shift  # a variant for the figures: one box size, no levels
        shift = {} if fixed_shift is not None else {"shift": In(shift_bits).array(contexts)}
        super().__init__(
            {
                "start": In(1).array(contexts),
                "sx": In(coord_bits).array(contexts),  # the sample, relative to the origin
                "sy": In(coord_bits).array(contexts),
                **shift,
                "best_d2": In(self.d2_bits).array(contexts),  # the walker's best (all ones: none)
                "walk_busy": In(1).array(contexts),
                "box": Out(stream.Signature(2 * grid_bits)).array(contexts),
                "done": Out(1).array(contexts),
                "rings": Out(grid_bits + 1).array(contexts),
                "considered": Out(16).array(contexts),
            }
        )

    def elaborate(self, platform):
        m = Module()
        C, gb, cb, sb = self.contexts, self.gb, self.cb, self.sb
        G = 1 << gb
        top = G - 1
        rb = gb + 1  # ring radius and signed box coordinates
        slot = Signal(self.ctx_bits)
        m.d.sync += slot.eq(slot + 1)
        if self.fixed_shift is None:
            shift_in = list(self.shift)
        else:
            shift_in = [Const(self.fixed_shift, sb)] * C

        ctx = [
            Signal(
                data.StructLayout(
                    {
                        "state": unsigned(2),
                        "cx": unsigned(gb),
                        "cy": unsigned(gb),
                        "fx": unsigned(cb),  # the sample's offset in its box
                        "fy": unsigned(cb),
                        "shift": unsigned(sb),
                        "r": unsigned(rb),
                        "x": signed(rb + 1),
                        "y": signed(rb + 1),
                        "ring_best": unsigned(self.d2_bits),
                    }
                ),
                name=f"ctx{i}",
            )
            for i in range(C)
        ]
        queues = []
        for i in range(C):
            q = SyncFIFO(width=2 * gb, depth=_QUEUE)
            m.submodules[f"queue{i}"] = q
            queues.append(q)
            m.d.comb += [
                self.box[i].valid.eq(q.r_rdy),
                self.box[i].payload.eq(q.r_data),
                q.r_en.eq(self.box[i].ready),
                self.done[i].eq(ctx[i].state == _IDLE),
            ]

        # the context whose turn it is, and one step of its ring
        cur = Signal.like(ctx[0])
        room = Signal()
        for i in range(C):
            with m.If(slot == i):
                m.d.comb += [cur.eq(ctx[i]), room.eq(queues[i].level < _QUEUE - 2)]
        # box coordinates and the radius as signed values (assignment widens them)
        cx, cy, r = Signal(signed(rb + 2)), Signal(signed(rb + 2)), Signal(signed(rb + 2))
        m.d.comb += [cx.eq(cur.cx), cy.eq(cur.cy), r.eq(cur.r)]
        y_hi = Mux(cy + r > top, top, cy + r)
        x_lo = Mux(cx - r < 0, 0, cx - r)
        x_hi = Mux(cx + r > top, top, cx + r)
        full = (cur.y == cy - r) | (cur.y == cy + r)
        in_grid = (cur.x >= 0) & (cur.x <= top)
        step = Signal()  # this cycle steps the current context's ring
        m.d.comb += step.eq((cur.state == _RING) & room)
        nx, ny, last = Signal.like(cur.x), Signal.like(cur.y), Signal()
        with m.If(full & (cur.x < x_hi)):
            m.d.comb += [nx.eq(cur.x + 1), ny.eq(cur.y)]
        with m.Elif(~full & (cur.x == cx - r) & (r != 0)):
            m.d.comb += [nx.eq(cx + r), ny.eq(cur.y)]
        with m.Else():
            m.d.comb += ny.eq(cur.y + 1)
            with m.If((cur.y + 1 == cy - r) | (cur.y + 1 == cy + r)):
                m.d.comb += nx.eq(x_lo)
            with m.Else():
                m.d.comb += nx.eq(cx - r)
            m.d.comb += last.eq(cur.y >= y_hi)

        # the skip pipeline: A (gaps), B (the larger squared), C (compare, into the queue)
        def gap(d, frac, shift):
            mag = Mux(d < 0, -d - 1, d).as_unsigned()[:rb]
            shifted = (mag << shift)[: cb + 1]
            return Mux(d == 0, 0, Mux(d < 0, shifted + frac + 1, shifted - frac))

        a_v, a_c, a_addr = Signal(), Signal(self.ctx_bits), Signal(2 * gb)
        a_g, a_rb = Signal(cb + 1), Signal(self.d2_bits)
        gx, gy = gap(cur.x - cx, cur.fx, cur.shift), gap(cur.y - cy, cur.fy, cur.shift)
        m.d.sync += [
            a_v.eq(step & in_grid),
            a_c.eq(slot),
            a_addr.eq(Cat(cur.x[:gb], cur.y[:gb])),
            a_g.eq(Mux(gx > gy, gx, gy)),
            a_rb.eq(cur.ring_best),
        ]
        b_v, b_c, b_addr = Signal(), Signal(self.ctx_bits), Signal(2 * gb)
        b_sq, b_rb = Signal(2 * (cb + 1)), Signal(self.d2_bits)
        m.d.sync += [
            b_v.eq(a_v),
            b_c.eq(a_c),
            b_addr.eq(a_addr),
            b_sq.eq(a_g * a_g),
            b_rb.eq(a_rb),
        ]
        keep = b_v & ~(b_rb < b_sq)
        for i in range(C):
            m.d.comb += [queues[i].w_en.eq(keep & (b_c == i)), queues[i].w_data.eq(b_addr)]
        pipe = [Cat(a_v & (a_c == i), b_v & (b_c == i)).any() for i in range(C)]

        # the ring bound of the context whose turn it is: min over the bounded sides
        big = (1 << (cb + 2)) - 1
        rs = (cur.r << cur.shift)[: cb + 2]
        r1s = ((cur.r + 1) << cur.shift)[: cb + 2]
        sides = [
            Mux(cx - r > 0, rs + cur.fx, big),
            Mux(cx + r < top, r1s - cur.fx, big),
            Mux(cy - r > 0, rs + cur.fy, big),
            Mux(cy + r < top, r1s - cur.fy, big),
        ]
        lo1 = Mux(sides[0] < sides[1], sides[0], sides[1])
        lo2 = Mux(sides[2] < sides[3], sides[2], sides[3])
        bound = Signal(cb + 2)
        unbounded = Signal()
        m.d.comb += [bound.eq(Mux(lo1 < lo2, lo1, lo2)), unbounded.eq(bound == big)]
        bound_sq = Signal(2 * (cb + 2))
        d_go, d_c, d_unb = Signal(), Signal(self.ctx_bits), Signal()
        m.d.sync += [
            bound_sq.eq(bound * bound),
            d_go.eq(cur.state == _DECIDE),
            d_c.eq(slot),
            d_unb.eq(unbounded),
        ]

        for i in range(C):
            s = ctx[i]
            mine = slot == i
            with m.If(self.start[i] & (s.state == _IDLE)):
                rel_x, rel_y, sh = self.sx[i], self.sy[i], shift_in[i]
                m.d.sync += [
                    s.state.eq(_RING),
                    s.cx.eq(rel_x >> sh),
                    s.cy.eq(rel_y >> sh),
                    s.fx.eq(rel_x - ((rel_x >> sh) << sh)),
                    s.fy.eq(rel_y - ((rel_y >> sh) << sh)),
                    s.shift.eq(sh),
                    s.r.eq(0),
                    s.x.eq(rel_x >> sh),
                    s.y.eq(rel_y >> sh),
                    s.ring_best.eq(self.best_d2[i]),
                    self.rings[i].eq(0),
                    self.considered[i].eq(0),
                ]
            with m.If(mine & step):
                with m.If(in_grid):
                    m.d.sync += self.considered[i].eq(self.considered[i] + 1)
                with m.If(last):
                    m.d.sync += s.state.eq(_DRAIN)
                with m.Else():
                    m.d.sync += [s.x.eq(nx), s.y.eq(ny)]
            idle = ~pipe[i] & ~queues[i].r_rdy & ~self.walk_busy[i] & ~self.box[i].valid
            with m.If(mine & (s.state == _DRAIN) & idle):
                m.d.sync += [s.state.eq(_DECIDE), self.rings[i].eq(self.rings[i] + 1)]
            # the ring bound squared in the context's DECIDE turn, decided in the cycle after
            with m.If(d_go & (d_c == i)):
                with m.If(d_unb | (self.best_d2[i] < bound_sq)):
                    m.d.sync += s.state.eq(_IDLE)
                with m.Else():
                    scx, scy, nr = (Signal(signed(rb + 2), name=f"{n}{i}") for n in "xyr")
                    m.d.comb += [scx.eq(s.cx), scy.eq(s.cy), nr.eq(s.r + 1)]
                    row_full = scy - nr >= 0  # the first row is the ring's low edge
                    m.d.sync += [
                        s.state.eq(_RING),
                        s.r.eq(nr),
                        s.y.eq(Mux(row_full, scy - nr, 0)),
                        s.x.eq(Mux(row_full & (scx - nr < 0), 0, scx - nr)),
                        s.ring_best.eq(self.best_d2[i]),
                    ]
        return m


def edge_of(rng, boxes, shift):
    """A coordinate on a box's low or high edge."""
    b = rng.randrange(boxes)
    return (b << shift) + rng.choice((0, (1 << shift) - 1))


def tie_case(rng, boxes, shift):
    """A tree where the next box's bound equals the best after ring 0, and that box holds a
    node at the same distance with a lower index: only the strict skip test finds it."""
    B = 1 << shift
    b = rng.randrange(boxes - 1)
    y = rng.randrange(boxes << shift)
    d = rng.randrange(1, B // 2 + 1)
    tree = BoxTree(BoxGrid((0, 0), shift, (boxes, boxes)), 512)
    tree.insert(((b + 1) << shift, y))  # node 0, in box b + 1, at distance d
    tree.insert(((b << shift) + B - 2 * d, y))  # node 1, in the sample's box, at distance d
    far = 0 if b >= boxes // 2 else boxes - 1  # fillers two or more boxes away in x
    while len(tree) < boxes * boxes:
        tree.insert(((far << shift) + rng.randrange(B), rng.randrange(boxes << shift)))
    return tree, ((b << shift) + B - d, y)


def check(trials=42, seed=1):
    """Random trees and samples in every context against the model (result and counts)."""
    rng = random.Random(seed)
    it = RingIterator()
    C, gb = it.contexts, it.gb
    G = 1 << gb
    none = (1 << it.d2_bits) - 1
    failures, stats = [], []

    async def bench(ctx):
        for t in range(trials):
            trees, samples, shifts = [], [], []
            for _c in range(C):
                shift = rng.randrange(3, 9)
                grid = BoxGrid((0, 0), shift, (G, G))
                tree = BoxTree(grid, 512)
                span = G << shift
                if t % 7 == 6:
                    tree, sample = tie_case(rng, G, shift)
                    trees.append(tree)
                    samples.append(sample)
                    shifts.append(shift)
                    continue
                far = t % 3 == 0  # every node in one corner box: the search crosses the grid
                for _ in range(rng.randrange(G * G, 3 * G * G)):  # at the finest level
                    if far:
                        hi = 1 << shift
                        p = (span - 1 - rng.randrange(hi), span - 1 - rng.randrange(hi))
                    elif t % 5 == 4:  # on box edges: bounds and distances tie often
                        p = (edge_of(rng, G, shift), edge_of(rng, G, shift))
                    elif rng.random() < 0.5:  # a cluster
                        p = (rng.randrange(span // 4), rng.randrange(span // 4))
                    else:
                        p = (rng.randrange(span), rng.randrange(span))
                    tree.insert(p)
                assert tree.level == 0
                trees.append(tree)
                edge = [0, span - 1, rng.randrange(span)]  # samples on the grid's edges too
                if t % 5 == 4:
                    samples.append((edge_of(rng, G, shift), edge_of(rng, G, shift)))
                elif t % 2:
                    samples.append((rng.choice(edge), rng.choice(edge)))
                else:
                    samples.append((rng.randrange(span), rng.randrange(span)))
                shifts.append(shift)
            best = [none] * C
            # the walker's state: boxes waiting, cycles left of the current walk
            waiting = [[] for _ in range(C)]
            left = [0] * C
            reads = [0] * C
            best_i = [None] * C
            for c in range(C):
                ctx.set(it.sx[c], samples[c][0])
                ctx.set(it.sy[c], samples[c][1])
                ctx.set(it.shift[c], shifts[c])
                ctx.set(it.best_d2[c], none)
                ctx.set(it.start[c], 1)
                ctx.set(it.box[c].ready, 1)
            await ctx.tick()
            for c in range(C):
                ctx.set(it.start[c], 0)
            cycles = 0
            while not all(ctx.get(it.done[c]) for c in range(C)) or cycles < 2:
                for c in range(C):
                    if ctx.get(it.box[c].valid):  # taken this cycle (ready is held high)
                        waiting[c].append(ctx.get(it.box[c].payload))
                    if left[c] == 0 and waiting[c]:
                        addr = waiting[c].pop(0)
                        reads[c] += 1
                        nodes = trees[c].box_list(addr)
                        for i in nodes:
                            p = trees[c].position(i)
                            s = samples[c]
                            d2 = (p[0] - s[0]) ** 2 + (p[1] - s[1]) ** 2
                            if best_i[c] is None or (d2, i) < (best[c], best_i[c]):
                                best[c], best_i[c] = d2, i
                        left[c] = 2 * len(nodes) + 4  # two contexts share the port
                    if left[c]:
                        left[c] -= 1
                        if left[c] == 0:
                            ctx.set(it.best_d2[c], best[c])
                    ctx.set(it.walk_busy[c], bool(left[c] or waiting[c]))
                await ctx.tick()
                cycles += 1
                if cycles > 20000:
                    raise AssertionError("the iterator does not finish")
            for c in range(C):
                i, d2, cost = trees[c].nearest(samples[c])
                got = (best_i[c], best[c], reads[c], ctx.get(it.considered[c]))
                got += (ctx.get(it.rings[c]),)
                want = (i, d2, cost.box_reads, cost.considered, cost.rings)
                if got != want:
                    failures.append((t, c, got, want))
                stats.append((cost.box_reads, cycles))

    simulate(it, bench, failures)
    return stats


def main():
    stats = check()
    print(
        f"pysim: {len(stats)} searches exact (result, boxes read, considered, rings)",
        file=sys.stderr,
    )
    out = {"searches": len(stats)}
    for name, it in (
        ("contexts_2", RingIterator(contexts=2)),
        ("contexts_4", RingIterator(contexts=4)),
        ("contexts_2_fixed_shift", RingIterator(contexts=2, fixed_shift=6)),
        ("contexts_4_fixed_shift", RingIterator(contexts=4, fixed_shift=6)),
    ):
        out[name] = figures(it, f"v3_rings_{name}")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
