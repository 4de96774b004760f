"""cocotb testbench of one RRT core (run by :func:`hybrid_rrt.sim.run`).

The :class:`CoreTB` owns the clock, reset, the config driver, the record monitor (with random
backpressure on ``nodes``), the golden model and the scoreboard: every record is compared with
the model's record of the same index as it arrives. Arguments (``tb_args()``):

* ``scenario`` (a :class:`~hybrid_rrt.scenario.Scenario` dict), ``core`` (which of its cores),
  ``core_bits``, ``unroll``;
* ``mode``: ``"records"`` (the first ``nodes`` records), ``"full"`` (run until the tree is full
  and check the status), ``"reset"`` (reset in the middle of a run, then rerun from scratch) or
  ``"cycles"`` (no backpressure; report the cycle of every record);
* ``nodes``, ``ready_prob`` (backpressure: probability that ``ready`` is high), ``seed`` (of
  the backpressure pattern).

Only ``scenario`` is required; an unknown key is an error (:func:`~hybrid_rrt.sim.tb_args`).
The ``nodes`` stream is checked against the stream rule for the whole run
(:func:`~hybrid_rrt.sim.streams.cocotb_monitor`): once the core raises ``valid`` it must hold it
and the record until ``ready``.
"""

import random

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge

from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.core import RrtCore, config_layout, config_value
from ..gateware.records import record_from_int
from ..model import RrtCore as ModelCore
from ..scenario import Scenario
from . import tb_args, tb_output
from .hdl import pack
from .streams import StreamRules, cocotb_monitor

ARGS = {
    "core": 0,
    "core_bits": None,
    "unroll": DEFAULT_UNROLL,
    "mode": "records",
    "nodes": 64,
    "ready_prob": 1.0,
    "seed": 1,
}

PERIOD_NS = 10


class CoreTB:
    def __init__(self, dut, args):
        self.dut = dut
        self.args = args
        plan = Scenario.from_dict(args["scenario"]).plan()
        self.cfg = plan.configs[args["core"]]
        self.kin = self.cfg.kinematics
        self.core = RrtCore.from_config(
            self.cfg, core_bits=args["core_bits"], unroll=args["unroll"]
        )
        self.model = ModelCore(self.cfg)
        dut._log.info(f"backpressure seed: {args['seed']}")
        self.rng = random.Random(args["seed"])
        self.rules = StreamRules("nodes")
        self.cycle = 0
        self.records = []

    async def _count(self):
        while True:
            await RisingEdge(self.dut.clk)
            self.cycle += 1

    async def setup(self):
        dut = self.dut
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
        cocotb.start_soon(self._count())
        cocotb.start_soon(
            cocotb_monitor(
                dut.clk,
                dut.nodes__valid,
                dut.nodes__ready,
                dut.nodes__payload,
                "nodes",
                rst=dut.rst,
                rules=self.rules,
            )
        )
        dut.start.value = 0
        dut.stop.value = 0
        dut.nodes__ready.value = 0
        dut.config.value = pack(config_layout(self.kin), config_value(self.cfg))
        await self.reset()

    async def reset(self, cycles=3):
        self.dut.rst.value = 1
        await ClockCycles(self.dut.clk, cycles)
        self.dut.rst.value = 0
        await RisingEdge(self.dut.clk)

    async def start(self):
        self.dut.start.value = 1
        await RisingEdge(self.dut.clk)
        self.dut.start.value = 0
        return self.cycle

    def decode(self, value):
        return record_from_int(
            value,
            self.kin,
            index_bits=self.core.index_bits,
            core_bits=self.core.core_bits,
            coord_bits=self.core.coord_bits,
        )

    def score(self, rec):
        """The scoreboard: the record must be the model's record of the same index."""
        want_n = len(self.records) + 1
        self.model.grow(want_n)
        want = self.model.records[len(self.records)]
        assert rec == want, f"record {len(self.records)}: got {rec}, the model says {want}"
        self.records.append(rec)

    async def collect(self, count, ready_prob=1.0, timeout_cycles=None):
        """Take ``count`` records, scoring each; returns the cycle of each transfer."""
        dut = self.dut
        stamps = []
        limit = self.cycle + (timeout_cycles or 400 * count + 100_000)
        if ready_prob >= 1.0:
            dut.nodes__ready.value = 1
            while len(stamps) < count:
                await RisingEdge(dut.clk)
                await ReadOnly()
                if dut.nodes__valid.value == 1:
                    self.score(self.decode(int(dut.nodes__payload.value)))
                    stamps.append(self.cycle)
                assert self.cycle < limit, f"only {len(stamps)} of {count} records"
            await RisingEdge(dut.clk)
            return stamps
        while len(stamps) < count:
            ready = self.rng.random() < ready_prob
            dut.nodes__ready.value = int(ready)
            await ReadOnly()  # this cycle's handshake, before the edge
            if ready and dut.nodes__valid.value == 1:
                self.score(self.decode(int(dut.nodes__payload.value)))
                stamps.append(self.cycle + 1)
            await RisingEdge(dut.clk)
            assert self.cycle < limit, f"only {len(stamps)} of {count} records"
        dut.nodes__ready.value = 0
        return stamps


@cocotb.test()
async def core(dut):
    args = tb_args(required=("scenario",), optional=ARGS)
    tb = CoreTB(dut, args)
    await tb.setup()
    mode = args["mode"]
    if mode not in ("records", "full", "reset", "cycles"):
        raise ValueError(f"unknown mode {mode!r}")
    nodes = args["nodes"]
    ready_prob = args["ready_prob"]
    t0 = await tb.start()
    if mode == "records":
        stamps = await tb.collect(nodes, ready_prob)
        tb_output(
            nodes=len(tb.records),
            start_cycle=t0,
            stamps=stamps,
            transfers=tb.rules.transfers,
            stalls=tb.rules.stalls,
        )
    elif mode == "full":
        cap = tb.cfg.capacity
        await tb.collect(cap, ready_prob)
        for _ in range(200_000):
            await RisingEdge(dut.clk)
            if dut.done.value == 1:
                break
        await ReadOnly()
        assert dut.done.value == 1 and dut.full.value == 1 and dut.busy.value == 0
        assert dut.nodes__valid.value == 0, "a record beyond the capacity"
        tb.model.grow(cap)
        assert int(dut.samples.value) == tb.model.stats.samples
        assert int(dut.rejections.value) == tb.model.stats.rejections
        tb_output(
            nodes=len(tb.records),
            samples=int(dut.samples.value),
            transfers=tb.rules.transfers,
            stalls=tb.rules.stalls,
        )
    elif mode == "reset":
        half = max(1, nodes // 2)
        await tb.collect(half, ready_prob)
        await tb.reset(cycles=5)  # in the middle of a run
        assert dut.busy.value == 0 and dut.done.value == 0
        tb.records = []
        tb.model = ModelCore(tb.cfg)
        await tb.start()
        await tb.collect(nodes, ready_prob)  # the sequence starts over, from the root
        tb_output(nodes=len(tb.records))
    elif mode == "cycles":
        stamps = await tb.collect(nodes, 1.0, timeout_cycles=2000 * nodes + 200_000)
        tb_output(
            nodes=len(tb.records),
            start_cycle=t0,
            stamps=stamps,
            samples=int(dut.samples.value),
            rejections=int(dut.rejections.value),
        )
