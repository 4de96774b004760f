"""cocotb testbench of a write network alone, with synthetic producers.

Each input gets a producer that offers tagged records ``(producer << 16) | sequence`` under the
stream rule: a random number of idle cycles before it raises ``valid`` (idle gaps, bursts, and a
phase in which every producer requests at once), then ``valid`` and the record held until the
network takes it. The roadmap is read back at the end; the scoreboard checks that every record
reached the roadmap exactly once, that each producer's records are a prefix of its sequence in
order, and that the node counter equals the records stored (``target`` caps it). Once the
roadmap holds ``target`` records the producers keep their offers standing for 40 cycles: a
network without a tree (``tree`` false: every input a combinatorial port) must take none (the
roadmap refuses them); a tree's FIFOs may still take some, which never reach the roadmap (the
counter stays at ``target``; ``late`` in the output names those producers).

Stream-rule monitors (:func:`hybrid_rrt.sim.streams.cocotb_monitor`) watch every producer's
stream and, through the taps :func:`hybrid_rrt.sim.hdl.network_build` adds, every stream the
network delivers to the roadmap (the tree's output and the combinatorial inputs): valid and
payload held until ready, on every cycle. The transfers they saw into the roadmap must equal
the node counter, so a monitor that watched nothing fails too.

Arguments (all required): ``n``, ``ports`` (the roadmap's inputs), ``tree`` (whether some
inputs go through the hierarchy's tree), ``target``,
``per_producer``, ``seed`` (of the valid patterns; producer ``k`` uses ``seed * 1000 + k``).
Output: ``count``, ``sent``, ``cycles``, ``per_producer``, ``seed``, ``monitored`` (transfers
the roadmap-side monitors saw, per port), ``standing`` (producers with an offer up when the
loop ended), ``late``.
"""

import random

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge

from ..gateware import CLOCK_PERIOD_NS
from . import read_roadmap, tb_args, tb_output
from .streams import StreamRules, cocotb_monitor


class Producer:
    def __init__(self, dut, k, count, rng):
        self.valid = getattr(dut, f"i__{k}__valid")
        self.ready = getattr(dut, f"i__{k}__ready")
        self.payload = getattr(dut, f"i__{k}__payload")
        self.k = k
        self.count = count
        self.rng = rng
        self.sent = 0
        self.holding = False  # valid is high with a record not yet taken

    def offer(self, cycle, all_at_once):
        """Drive this cycle's valid and payload (before the edge); returns valid."""
        if self.holding:
            return True  # the stream rule: keep valid and the record
        if self.sent >= self.count:
            self.valid.value = 0
            return False
        if all_at_once:
            want = True
        else:
            phase = (cycle // self.rng.choice((3, 7, 11))) % 3
            want = self.rng.random() < (0.15, 0.6, 1.0)[phase]
        if want:
            self.payload.value = (self.k << 16) | self.sent
            self.holding = True
        self.valid.value = int(want)
        return want

    def taken(self):
        """The edge took the record on offer."""
        self.sent += 1
        self.holding = False


@cocotb.test()
async def network(dut):
    args = tb_args(required=("n", "ports", "tree", "target", "per_producer", "seed"))
    n, target, per, seed = args["n"], args["target"], args["per_producer"], args["seed"]
    dut._log.info(f"producer seed: {seed}")
    cocotb.start_soon(Clock(dut.clk, CLOCK_PERIOD_NS, unit="ns").start())
    for k in range(n):
        cocotb.start_soon(
            cocotb_monitor(
                dut.clk,
                getattr(dut, f"i__{k}__valid"),
                getattr(dut, f"i__{k}__ready"),
                getattr(dut, f"i__{k}__payload"),
                f"producer {k}",
                rst=dut.rst,
            )
        )
    taps = [StreamRules(f"roadmap input {p}") for p in range(args["ports"])]
    for p, rules in enumerate(taps):
        cocotb.start_soon(
            cocotb_monitor(
                dut.clk,
                getattr(dut, f"tap{p}_valid"),
                getattr(dut, f"tap{p}_ready"),
                getattr(dut, f"tap{p}_payload"),
                rules.name,
                rst=dut.rst,
                rules=rules,
            )
        )
    dut.rst.value = 1
    dut.clear.value = 0
    dut.r_addr.value = 0
    dut.target.value = target
    producers = [Producer(dut, k, per, random.Random(seed * 1000 + k)) for k in range(n)]
    for p in producers:
        p.valid.value = 0
    await ClockCycles(dut.clk, 3)
    dut.rst.value = 0
    await RisingEdge(dut.clk)
    cycle = 0
    limit = 50 * n * per + 2000
    while cycle < limit:
        everyone = 200 <= cycle < 260  # all producers request at once
        offered = [p.offer(cycle, everyone) for p in producers]
        await ReadOnly()
        for p, o in zip(producers, offered):
            if o and p.ready.value == 1:
                p.taken()
        full = int(dut.full.value)
        await RisingEdge(dut.clk)
        cycle += 1
        if full or all(p.sent >= p.count for p in producers):
            break
    for p in producers:
        if not p.holding:  # an offer the full network never took stays up
            p.valid.value = 0
    standing = sorted(p.k for p in producers if p.holding)
    late = set()  # producers whose standing offer the network took after the loop
    for _ in range(40):  # let the tree drain into the roadmap
        await ReadOnly()
        late.update(p.k for p in producers if p.holding and p.ready.value == 1)
        await RisingEdge(dut.clk)
    if not args["tree"]:  # only the full roadmap's refusal holds the offers
        assert not late, f"the full roadmap took records from producers {sorted(late)}"
    await ReadOnly()
    count = int(dut.count.value)
    sent = sum(p.sent for p in producers)
    assert count == min(target, sent), f"counter {count}, sent {sent}, target {target}"
    got = await read_roadmap(dut, count)
    assert len(set(got)) == count, "a record was written twice"
    for p in producers:
        mine = [v & 0xFFFF for v in got if v >> 16 == p.k]
        assert mine == list(range(len(mine))), f"producer {p.k}: order or records lost"
        if count < target:
            assert len(mine) == p.sent, f"producer {p.k}: {p.sent} sent, {len(mine)} stored"
    monitored = [r.transfers for r in taps]
    assert sum(monitored) == count, f"the monitors saw {monitored} transfers, count {count}"
    tb_output(
        count=count,
        sent=sent,
        cycles=cycle,
        seed=seed,
        monitored=monitored,
        per_producer=[sum(1 for v in got if v >> 16 == p.k) for p in producers],
        standing=standing,
        late=sorted(late),
    )
