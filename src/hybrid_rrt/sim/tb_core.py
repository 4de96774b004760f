"""cocotb testbench of one RRT core (run by :func:`hybrid_rrt.sim.run`).

The :class:`CoreTB` owns the clock, reset, the config driver, the record monitor (with random
backpressure on ``nodes``), the golden model and the scoreboard: every record is compared with
the model's record of the same index as it arrives. Arguments (``tb_args()``):

* ``scenario`` (a :class:`~hybrid_rrt.scenario.Scenario` dict), ``core`` (which of its cores),
  ``core_bits``, ``unroll``;
* ``mode``: ``"records"`` (the first ``nodes`` records), ``"full"`` (run until the tree is full
  and check the status), ``"reset"`` (reset in the middle of a run, then rerun from scratch),
  ``"cycles"`` (no backpressure; report the cycle of every record) or ``"free"`` (the same
  report as ``"cycles"`` from a free-running build: see below);
* ``nodes``, ``ready_prob`` (backpressure: probability that ``ready`` is high), ``seed`` (of
  the backpressure pattern).

Only ``scenario`` is required; an unknown key is an error (:func:`~hybrid_rrt.sim.tb_args`).
The ``nodes`` stream is checked against the stream rule for the whole run
(:func:`~hybrid_rrt.sim.streams.cocotb_monitor`): once the core raises ``valid`` it must hold it
and the record until ``ready``.

``"free"`` mode runs on a ``core_build(..., free_running=True)`` build (the
:func:`~hybrid_rrt.sim.verilog.free_running` wrapper): the clock runs inside the simulator,
``ready`` is high throughout, and the wrapper writes every transfer with its cycle to a file.
Python wakes for reset and start, then once when the wrapper has captured ``nodes`` records;
every record is then scored against the model as in the other modes, and the stamps equal
``"cycles"`` mode's (a test compares them). What it does not do: no backpressure and no
per-cycle stream-rule monitor (with ``ready`` always high a transfer happens in every cycle
``valid`` is high, so the rule cannot be broken in a way the capture would not show as a
missing or repeated record). The output of both adds ``run_wall_seconds`` (start to the last
record; in ``"cycles"`` mode it includes the scoring) and ``check_wall_seconds`` (the scoring
after the run; 0 in ``"cycles"`` mode).
"""

import random
import time
from pathlib import Path

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, First, ReadOnly, RisingEdge, Timer

from ..gateware import CLOCK_PERIOD_NS
from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.core import RrtCore, config_layout, config_value
from ..gateware.records import record_from_int
from ..model import RrtCore as ModelCore
from ..scenario import Scenario
from . import clock_cycle, tb_args, tb_output
from .hdl import pack
from .streams import StreamRules, cocotb_monitor
from .verilog import CAPTURE_FILE

ARGS = {
    "core": 0,
    "core_bits": None,
    "unroll": DEFAULT_UNROLL,
    "mode": "records",
    "nodes": 64,
    "ready_prob": 1.0,
    "seed": 1,
}

PERIOD_NS = CLOCK_PERIOD_NS  # the design's clock (gateware.CLOCK_HZ)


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
        self.records = []
        self.free = args["mode"] == "free"

    @property
    def cycle(self):
        """The number of the clock's last rising edge (:func:`~hybrid_rrt.sim.clock_cycle`).
        Per-cycle mode only."""
        return clock_cycle()

    async def setup(self):
        dut = self.dut
        dut.start.value = 0
        dut.stop.value = 0
        dut.config.value = pack(config_layout(self.kin), config_value(self.cfg))
        if self.free:  # the wrapper's clock; the capture takes every record
            dut.nodes__ready.value = 1
            dut.tb_want.value = self.args["nodes"]
            await self.reset()
            return
        dut.nodes__ready.value = 0
        cocotb.start_soon(Clock(dut.clk, PERIOD_NS, unit="ns").start())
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
        if self.free:
            await ReadOnly()
            return int(self.dut.tb_cycle.value)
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

    async def collect_free(self, count, timeout_cycles):
        """Wait until the wrapper has captured ``count`` records (at most ``timeout_cycles``),
        then score the captured records; returns their cycles (the number of the rising edge
        of each transfer, as ``tb_cycle`` counts) and the wall-clock seconds of the wait."""
        dut = self.dut
        t = time.perf_counter()
        await First(RisingEdge(dut.tb_enough), Timer(PERIOD_NS * timeout_cycles, "ns"))
        await ReadOnly()
        wall = time.perf_counter() - t
        captured = Path(CAPTURE_FILE).read_text().split()  # flushed at the count-th record
        assert dut.tb_enough.value == 1, f"only about {len(captured) // 2} of {count} records"
        assert len(captured) == 2 * count, f"{len(captured) // 2} records captured, not {count}"
        stamps = [int(c) for c in captured[0::2]]
        for word in captured[1::2]:
            self.score(self.decode(int(word, 16)))
        return stamps, wall

    async def collect(self, count, ready_prob=1.0, timeout_cycles=None):
        """Take ``count`` records, scoring each; returns the cycle of each transfer (the number
        of the edge that takes it, as :attr:`cycle` counts)."""
        dut = self.dut
        stamps = []
        limit = self.cycle + (timeout_cycles or 400 * count + 100_000)
        if ready_prob >= 1.0:
            dut.nodes__ready.value = 1
            while len(stamps) < count:
                await RisingEdge(dut.clk)
                await ReadOnly()
                if dut.nodes__valid.value == 1:  # taken at the next edge
                    self.score(self.decode(int(dut.nodes__payload.value)))
                    stamps.append(self.cycle + 1)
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
    if mode not in ("records", "full", "reset", "cycles", "free"):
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
    elif mode in ("cycles", "free"):
        timeout = 2000 * nodes + 200_000
        t = time.perf_counter()
        if mode == "free":
            stamps, run = await tb.collect_free(nodes, timeout_cycles=timeout)
        else:
            stamps = await tb.collect(nodes, 1.0, timeout_cycles=timeout)
            run = time.perf_counter() - t  # the model scores each record on the way
        tb_output(
            run_wall_seconds=round(run, 3),
            check_wall_seconds=round(time.perf_counter() - t - run, 3),
            nodes=len(tb.records),
            start_cycle=t0,
            stamps=stamps,
            samples=int(dut.samples.value),
            rejections=int(dut.rejections.value),
        )
