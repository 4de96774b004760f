"""cocotb testbench: run-time maps and configuration through the AXI4-Lite slave (issue 17).

The design is an :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` built with ``map_load=True``.
For each run file in ``runs`` (:mod:`hybrid_rrt.zedboard.runfile`, as ``hybrid-rrt configure``
writes them), one after the other in the same build and without a reset in between, exactly as
the C driver's ``rrt_load_run`` and the example do on the board: the file is checked against the
design registers (N, configuration words, MAP_WORDS, MAP_SHAPE), the accelerator is soft-reset
(as ``rrt_load_run`` does: a run in progress ends), every map word is written
to the map window, every core's configuration words and TARGET to their registers, then START with
IRQ_EN; the bench waits for the interrupt, reads CYCLES, COUNT and the whole roadmap through the
window, clears the interrupt, and checks the roadmap against the golden model of the file's
plan (:func:`~hybrid_rrt.zedboard.runfile.runtime_plan` of the run's scenario).

A design without a map window (the ROM design, its map built in: the same bench measures its
cycles for comparison) gets the configuration and TARGET only. During the first run of a design
with the window a map write is made while BUSY: it must answer SLVERR and set
STATUS.REFUSED (cleared afterwards); a read of the map window must answer SLVERR.

Arguments: ``regs`` (``RegisterMap.as_dict()``), ``runs`` (a list of ``{"words": run file
words, "scenario": Scenario dict, "shape": the design grid's cells}``); optional ``settle``
(default 100), ``max_cycles`` (default 4,000,000: one run's limit) and ``assert_match`` (default
True: fail on a roadmap that differs from the model; False to report it).

Output: ``via_axi`` (true), ``runs``: per run ``cycles`` (CYCLES), ``load_cycles`` (bus clock
cycles from the first map write to the TARGET write's response), ``map_cycles``,
``config_cycles`` (configuration and TARGET), ``map_words``, ``config_words``, ``count``,
``nodes_per_core``, ``match``, ``errors`` (the first 5); ``refused_map_write_ok``.
"""

import cocotb
from cocotb.triggers import RisingEdge

from ..gateware.regmap import OKAY, SLVERR
from ..model import check_roadmap
from ..scenario import Scenario
from ..zedboard.runfile import parse_run, runtime_plan
from . import clock_cycle, tb_args, tb_output
from .tb_axi import BUS_ERROR, BUSY, DONE, IRQ, IRQ_EN, REFUSED, SOFT_RESET, START, AxiBus

REQUIRED = ("regs", "runs")
OPTIONAL = {"settle": 100, "max_cycles": 4_000_000, "assert_match": True}


class LoadBench(AxiBus):
    def __init__(self, dut, args):
        self.dut = dut
        self.args = args
        self.regs = args["regs"]
        self.R = self.regs["registers"]

    async def write_ok(self, addr, value):
        resp = await self.write(addr, value)
        assert resp == OKAY, f"write of 0x{addr:X} answered {resp:#04b}"

    def now(self):
        return clock_cycle()

    async def check_design(self, run):
        """What ``rrt_load_run`` checks before writing anything."""
        regs = self.regs
        info = await self.read_ok(self.R["INFO"])
        assert info & 0xFF == run["n"], f"INFO says {info & 0xFF} cores, the file {run['n']}"
        assert info >> 8 & 0xFF == run["cfg_words"], "configuration words differ"
        if not regs["map_words"]:  # the ROM design: the map is built in
            assert await self.read_ok(self.R["MAP_WORDS"]) == 0
            return
        assert await self.read_ok(self.R["MAP_WORDS"]) == run["map_words"], "MAP_WORDS differs"
        shape = await self.read_ok(self.R["MAP_SHAPE"])
        assert shape == regs["map_shape_word"], f"MAP_SHAPE {shape:#x}"
        assert await self.read_ok(self.R["MAP_BASE"]) == regs["map_base"]

    async def load(self, run):
        regs = self.regs
        s = await self.read_ok(self.R["STATUS"])
        assert not s & BUSY, f"STATUS {s:#x}: busy before loading"
        await self.write_ok(self.R["CONTROL"], SOFT_RESET | IRQ_EN)  # a new exploration
        t0 = self.now()
        for w, word in enumerate(run["map"] if regs["map_words"] else ()):
            await self.write_ok(regs["map_base"] + 4 * w, word)
        t1 = self.now()
        offsets = [4 * f["word"] for f in regs["config_fields"]]
        for k, words in enumerate(run["configs"]):
            base = regs["cfg_base"] + k * regs["cfg_stride"]
            for off, word in zip(offsets, words):
                await self.write_ok(base + off, word)
        await self.write_ok(self.R["TARGET"], run["target"])
        t2 = self.now()
        return t1 - t0, t2 - t1

    async def roadmap(self, count):
        fields = self.regs["record_fields"]
        out = []
        for i in range(count):
            base = self.regs["rm_base"] + i * self.regs["rm_stride"]
            words = [await self.read_ok(base + 4 * f["word"]) for f in fields]
            out.append(words)
        return out


def _decode(regs, words):
    values = {}
    for f in regs["record_fields"]:
        v = words[f["word"]] & ((1 << f["width"]) - 1)
        if f["signed"] and v >> (f["width"] - 1):
            v -= 1 << f["width"]
        values[f["name"]] = v
    state = tuple(
        values[n] for n in (f["name"] for f in regs["record_fields"]) if n.startswith("state.")
    )
    return values["core"], values["index"], values["parent"], state


@cocotb.test()
async def load_and_run(dut):
    args = tb_args(required=REQUIRED, optional=OPTIONAL)
    b = LoadBench(dut, args)
    args["regs"]["map_shape_word"] = _shape_word(args["regs"]["map_shape"])
    await b.reset()
    results = []
    refused_ok = False
    for j, spec in enumerate(args["runs"]):
        run = parse_run(spec["words"])
        plan = runtime_plan(Scenario.from_dict(spec["scenario"]), tuple(spec["shape"]))
        await b.check_design(run)
        map_cycles, config_cycles = await b.load(run)
        await b.write_ok(b.R["CONTROL"], START | IRQ_EN)
        if j == 0 and b.regs["map_words"]:
            resp = await b.write(b.regs["map_base"], 0)
            s = await b.read_ok(b.R["STATUS"])
            assert resp == SLVERR and s & REFUSED, (
                f"map write while busy: {resp:#04b}, STATUS {s:#x}"
            )
            value, resp = await b.read(b.regs["map_base"])
            assert resp == SLVERR and value == 0, f"map read: {resp:#04b}, {value:#x}"
            await b.write_ok(b.R["STATUS"], REFUSED | BUS_ERROR)
            refused_ok = True
        limit = args["max_cycles"]
        while not int(dut.irq.value):
            await RisingEdge(dut.clk)
            limit -= 1
            assert limit > 0, f"run {j}: no interrupt within {args['max_cycles']} cycles"
        s = await b.read_ok(b.R["STATUS"])
        assert s & (DONE | IRQ) == DONE | IRQ, f"run {j}: STATUS {s:#x}"
        lo = await b.read_ok(b.R["CYCLES_LO"])
        cycles = (await b.read_ok(b.R["CYCLES_HI"])) << 32 | lo
        count = await b.read_ok(b.R["COUNT"])
        records = [_decode(b.regs, w) for w in await b.roadmap(count)]
        res = check_roadmap(records, plan)
        await b.write_ok(b.R["STATUS"], IRQ)
        per_core = [sum(1 for r in records if r[0] == k) for k in range(run["n"])]
        ok = res.ok and count == min(run["target"], b.regs["depth"])
        results.append(
            {
                "map": plan.grid.name,
                "cycles": cycles,
                "load_cycles": map_cycles + config_cycles,
                "map_cycles": map_cycles,
                "config_cycles": config_cycles,
                "map_words": run["map_words"],
                "config_words": run["n"] * run["cfg_words"] + 1,
                "count": count,
                "nodes_per_core": per_core,
                "match": ok,
                "errors": list(res.errors[:5]),
            }
        )
        if args["assert_match"]:
            assert ok, f"run {j} ({plan.grid.name}): {count} records, {res.errors[:3]}"
    tb_output(via_axi=True, runs=results, refused_map_write_ok=refused_ok)


def _shape_word(shape):
    if not shape:
        return 0
    x, y, z = (tuple(shape) + (1,))[:3]
    return x | y << 10 | z << 20


# -- host side ----------------------------------------------------------------------------------


def blank_plan(plan):
    """``plan`` with its map replaced by one of the same shape with every cell blocked: the
    content of the map block RAMs of a build that must be loaded before it can run (so a run
    that matches the model proves the load)."""
    import dataclasses

    import numpy as np

    from ..maps.grid import OccupancyGrid

    g = plan.grid
    blank = OccupancyGrid(
        np.ones(g.blocked.shape, dtype=bool), resolution=g.resolution, origin=g.origin, name="blank"
    )
    return dataclasses.replace(plan, grid=blank)


def simulate_via_axi(
    build_scenario,
    run_scenarios,
    *,
    arch,
    m=None,
    comb_cores=None,
    simulator="verilator",
    unroll=None,
    opt="fast-run",
    assert_match=False,
):
    """Build ``build_scenario``'s system behind the AXI slave with a map window and a blank
    map (:func:`blank_plan`; its box grids and tree sizes are the scenario's), then load and run
    each of ``run_scenarios`` through the bus (:func:`load_and_run`). Returns ``(output of the
    bench, RrtAxiLite)``; the runs' maps are fitted to the build's grid
    (:func:`~hybrid_rrt.zedboard.runfile.runtime_plan`), their ``nodes`` is TARGET."""
    from .. import sim
    from ..gateware.cordic import DEFAULT_UNROLL
    from ..zedboard.runfile import run_words
    from .hdl import axi_build

    plan = build_scenario.plan()
    shape = tuple(plan.grid.shape)
    if arch == "hybrid" and comb_cores is None and m is not None:
        from ..planning import combinatorial_cores, resolve_m

        m = resolve_m(plan.n, m)
        if 0 < m < plan.n:  # picked on the build's real map, as a ROM build
            comb_cores = combinatorial_cores(plan, m)
    b, acc = axi_build(
        blank_plan(plan),
        sim=simulator,
        opt=opt,
        arch=arch,
        m=m,
        comb_cores=comb_cores,
        unroll=DEFAULT_UNROLL if unroll is None else unroll,
        map_load=True,
    )
    runs = [
        {
            "words": run_words(runtime_plan(sc, shape), sc.nodes),
            "scenario": sc.to_dict(),
            "shape": list(shape),
        }
        for sc in run_scenarios
    ]
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_axi_load",
        check=assert_match,
        args={"regs": acc.regs.as_dict(), "runs": runs, "assert_match": assert_match},
    )
    out = dict(res.output)
    if not out.get("runs"):
        raise sim.SimulationFailed(f"the AXI load bench produced no result; log {res.log}")
    out["log"] = str(res.log)
    return out, acc
