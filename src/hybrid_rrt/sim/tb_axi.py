"""cocotb testbench of :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` through cocotbext-axi's
``AxiLiteMaster`` (and, for the handshake orders, by driving the channels directly).

Arguments (:func:`~hybrid_rrt.sim.tb_args`): ``builtin`` (the Scenario dict the design was built
from: its configuration is the registers' reset value), ``runtime`` (a Scenario dict whose
configuration the test writes over the bus), ``target_builtin`` (TARGET's reset value),
``target`` (the K the test writes), ``regs`` (``RegisterMap.as_dict()``), ``info`` (the design
registers' values), ``addresses`` (the documented register map as literal offsets, from the
table in docs/zedboard.md and the generated C header: ``registers`` name -> offset,
``cfg_base``, ``cfg_stride``, ``cfg_fields`` name -> offset in a core's block, ``rm_base``,
``rm_stride``, ``rm_fields`` name -> offset in a record); optional ``settle`` (cycles to wait
after a reset, default 100) and ``max_cycles`` (the simulated-time limit of a run, default
2,000,000). A missing or unknown key is an error (:func:`~hybrid_rrt.sim.tb_args`).

Every bus access goes to an address from ``addresses``, never one computed by the design's
:class:`~hybrid_rrt.gateware.axi.RegisterMap` (which only packs configuration values and decodes
record words): the decoder is checked against the documented table. The B and R channels are
checked against the stream rule for the whole of every test
(:func:`~hybrid_rrt.sim.streams.cocotb_monitor`).

Tests, each from a hardware reset:

* ``configure_and_run``: the design registers, the reset values (the built-in configuration),
  every core configured from the runtime scenario and read back, TARGET, START, the interrupt,
  the 64-bit cycle counter against the cycles BUSY was seen high, COUNT, the whole roadmap
  through the window checked with the golden model, the interrupt cleared.
* ``bus_errors``: SLVERR for unmapped reads and writes, writes to read-only registers and the
  window, roadmap slots at or beyond DEPTH, record and configuration words past the last field;
  sticky BUS_ERROR and its clear; byte strobes; OKAY accesses leave BUS_ERROR clear.
* ``handshakes``: AW before W, W before AW, both together, BVALID and RVALID held until ready.
* ``busy_refusal_soft_reset``: a run started by ``ext_start`` with the built-in configuration
  (the Zedboard button) checked with the golden model; configuration writes refused while busy
  (SLVERR, REFUSED, value kept), START ignored while busy; a soft reset mid-run (the bus answers
  at once, BUSY/COUNT/IRQ cleared, REFUSED kept until cleared), then a run after it checked with
  the model; IRQ_EN masking the interrupt line but not STATUS.IRQ.

Output: ``cycles`` (test 1's CYCLES), ``button_cycles``, ``after_reset_cycles`` and each test's
``*_ok`` flag.
"""

import logging

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge, ReadOnly, RisingEdge, with_timeout
from cocotbext.axi import AxiLiteBus, AxiLiteMaster

from ..gateware import CLOCK_PERIOD_NS
from ..gateware.axi import CONTROL_BITS, ID_VALUE, OKAY, SLVERR, STATUS_BITS, RegisterMap
from ..gateware.core import config_value
from ..model import check_roadmap
from ..scenario import Scenario
from . import tb_args, tb_output
from .streams import cocotb_monitor

REQUIRED = ("builtin", "runtime", "target_builtin", "target", "regs", "info", "addresses")
OPTIONAL = {"settle": 100, "max_cycles": 2_000_000}


class Documented:
    """The register map as documented: literal offsets (argument ``addresses``)."""

    def __init__(self, table):
        self.R = {name: int(v) for name, v in table["registers"].items()}
        self.cfg_base, self.cfg_stride = table["cfg_base"], table["cfg_stride"]
        self.rm_base, self.rm_stride = table["rm_base"], table["rm_stride"]
        self.cfg_fields = dict(table["cfg_fields"])
        self.rm_fields = dict(table["rm_fields"])
        self.last_cfg_field = max(self.cfg_fields, key=self.cfg_fields.get)
        self.last_rm_field = max(self.rm_fields, key=self.rm_fields.get)

    def config_address(self, core, field):
        return self.cfg_base + core * self.cfg_stride + self.cfg_fields[field]

    def record_address(self, index, field):
        return self.rm_base + index * self.rm_stride + self.rm_fields[field]


START = 1 << CONTROL_BITS["START"]
SOFT_RESET = 1 << CONTROL_BITS["SOFT_RESET"]
IRQ_EN = 1 << CONTROL_BITS["IRQ_EN"]
BUSY = 1 << STATUS_BITS["BUSY"]
DONE = 1 << STATUS_BITS["DONE"]
INCOMPLETE = 1 << STATUS_BITS["INCOMPLETE"]
IRQ = 1 << STATUS_BITS["IRQ"]
REFUSED = 1 << STATUS_BITS["REFUSED"]
BUS_ERROR = 1 << STATUS_BITS["BUS_ERROR"]


class AxiBus:
    """The slave's clock, reset and AxiLiteMaster, with B and R monitored for the stream rule
    (for a bench with ``dut`` and ``args["settle"]``; the C-driver bench uses it too)."""

    async def reset(self, *, master=True):
        dut = self.dut
        cocotb.start_soon(Clock(dut.clk, CLOCK_PERIOD_NS, unit="ns").start())
        dut.rst.value = 1
        dut.ext_start.value = 0
        for name in ("awvalid", "wvalid", "bready", "arvalid", "rready"):
            getattr(dut, f"s_axi_{name}").value = 0
        cocotb.start_soon(
            cocotb_monitor(
                dut.clk, dut.s_axi_bvalid, dut.s_axi_bready, dut.s_axi_bresp, "B", rst=dut.rst
            )
        )
        cocotb.start_soon(
            cocotb_monitor(
                dut.clk,
                dut.s_axi_rvalid,
                dut.s_axi_rready,
                [dut.s_axi_rdata, dut.s_axi_rresp],
                "R",
                rst=dut.rst,
            )
        )
        await ClockCycles(dut.clk, 3)
        dut.rst.value = 0
        if master:
            self.master = AxiLiteMaster(AxiLiteBus.from_prefix(dut, "s_axi"), dut.clk, dut.rst)
            for iface in (self.master.write_if, self.master.read_if):
                iface.log.setLevel(logging.WARNING)
        await ClockCycles(dut.clk, self.args["settle"])

    async def read(self, addr):
        r = await self.master.read(addr, 4)
        return int.from_bytes(r.data, "little"), int(r.resp)

    async def write(self, addr, value):
        r = await self.master.write(addr, (value & 0xFFFFFFFF).to_bytes(4, "little"))
        return int(r.resp)

    async def read_ok(self, addr):
        value, resp = await self.read(addr)
        assert resp == OKAY, f"read of 0x{addr:X} answered {resp:#04b}"
        return value


class Bench(AxiBus):
    """The DUT, its clock and reset, an AxiLiteMaster and the register map."""

    def __init__(self, dut, args):
        self.dut = dut
        self.args = args
        self.builtin = Scenario.from_dict(args["builtin"]).plan()
        self.runtime = Scenario.from_dict(args["runtime"]).plan()
        d = args["regs"]
        self.regs = RegisterMap(
            self.builtin.kinematics,
            n=d["n"],
            depth=d["depth"],
            index_bits=d["index_bits"],
            core_bits=d["core_bits"],
            coord_bits=d["coord_bits"],
            map_shape=d.get("map_shape"),
        )
        self.addr = Documented(args["addresses"])
        self.R = self.addr.R
        names = [f["name"] for f in self.regs.config_fields]
        assert sorted(names) == sorted(self.addr.cfg_fields), (
            f"configuration fields {names} are not the documented {sorted(self.addr.cfg_fields)}"
        )
        names = [f["name"] for f in self.regs.record_fields]
        assert sorted(names) == sorted(self.addr.rm_fields), (
            f"record fields {names} are not the documented {sorted(self.addr.rm_fields)}"
        )
        self.master = None

    async def write_ok(self, addr, value):
        resp = await self.write(addr, value)
        assert resp == OKAY, f"write of 0x{addr:X} answered {resp:#04b}"

    async def status(self):
        return await self.read_ok(self.R["STATUS"])

    async def configure(self, plan):
        for k, cfg in enumerate(plan.configs):
            for f, word in zip(self.regs.config_fields, self.regs.config_words(config_value(cfg))):
                await self.write_ok(self.addr.config_address(k, f["name"]), word)

    async def read_config(self, k):
        return [
            await self.read_ok(self.addr.config_address(k, f["name"]))
            for f in self.regs.config_fields
        ]

    def expected_config(self, plan, k):
        """Config words as a read returns them: sign- or zero-extended to 32 bits."""
        out = []
        for f, w in zip(
            self.regs.config_fields, self.regs.config_words(config_value(plan.configs[k]))
        ):
            v = w & ((1 << f["width"]) - 1)
            if f["signed"] and v >> (f["width"] - 1):
                v |= 0xFFFFFFFF ^ ((1 << f["width"]) - 1)
            out.append(v)
        return out

    async def read_roadmap(self, count):
        records = []
        for i in range(count):
            words = [
                await self.read_ok(self.addr.record_address(i, f["name"]))
                for f in self.regs.record_fields
            ]
            records.append(self.regs.decode_record(words))
        return records

    async def wait_irq(self):
        timeout_ns = CLOCK_PERIOD_NS * self.args["max_cycles"]
        if not int(self.dut.irq.value):
            await with_timeout(RisingEdge(self.dut.irq), timeout_ns, "ns")

    async def wait_status(self, mask, value, limit=200_000):
        for _ in range(limit):
            s = await self.status()
            if s & mask == value:
                return s
        raise AssertionError(f"STATUS never had {value:#x} under mask {mask:#x}")

    async def cycles(self):
        lo = await self.read_ok(self.R["CYCLES_LO"])
        hi = await self.read_ok(self.R["CYCLES_HI"])
        return hi << 32 | lo


async def count_busy(dut, box):
    """Count the clock periods ``busy`` is high (what the cycle counter must equal)."""
    while True:
        await RisingEdge(dut.clk)
        await ReadOnly()
        if int(dut.busy.value):
            box[0] += 1


@cocotb.test()
async def configure_and_run(dut):
    b = Bench(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset()
    regs = b.regs
    for name, value in b.args["info"].items():
        got = await b.read_ok(b.R[name])
        assert got == value, f"{name} reads {got:#x}, not {value:#x}"
    assert await b.read_ok(b.R["ID"]) == ID_VALUE
    for name, want in (
        ("CFG_BASE", b.addr.cfg_base),
        ("CFG_STRIDE", b.addr.cfg_stride),
        ("RM_BASE", b.addr.rm_base),
        ("RM_STRIDE", b.addr.rm_stride),
    ):
        got = await b.read_ok(b.R[name])
        assert got == want, f"{name} reads {got:#x}; the documented value is {want:#x}"
    assert await b.read_ok(b.R["CONTROL"]) == IRQ_EN  # reset value: interrupts enabled
    assert await b.status() == 0
    assert await b.read_ok(b.R["TARGET"]) == b.args["target_builtin"]
    for k in range(regs.n):  # reset: the built-in plan
        assert await b.read_config(k) == b.expected_config(b.builtin, k), f"core {k} reset"

    await b.configure(b.runtime)
    differs = 0
    for k in range(regs.n):
        got = await b.read_config(k)
        assert got == b.expected_config(b.runtime, k), f"core {k} read back"
        differs += got != b.expected_config(b.builtin, k)
    assert differs == regs.n, "the runtime configuration must differ from the built-in one"
    target = b.args["target"]
    await b.write_ok(b.R["TARGET"], target)
    assert await b.read_ok(b.R["TARGET"]) == target

    busy = [0]
    monitor = cocotb.start_soon(count_busy(dut, busy))
    await b.write_ok(b.R["CONTROL"], START | IRQ_EN)
    assert await b.read_ok(b.R["CONTROL"]) == IRQ_EN  # START reads 0
    await b.wait_irq()
    await RisingEdge(dut.clk)
    monitor.cancel()
    s = await b.status()
    assert s == DONE | IRQ, f"STATUS {s:#x} after the run"
    assert int(dut.done.value) == 1 and int(dut.busy.value) == 0
    cycles = await b.cycles()
    assert cycles == busy[0] and cycles > 0, f"CYCLES {cycles}, BUSY seen {busy[0]} cycles"
    count = await b.read_ok(b.R["COUNT"])
    assert count == target, f"COUNT {count}, target {target}"
    records = await b.read_roadmap(count)
    res = check_roadmap(records, b.runtime)
    assert res.ok, f"roadmap differs from the model: {res.errors[:3]}"
    per_core = [sum(1 for r in records if r[0] == k) for k in range(regs.n)]
    assert min(per_core) > 0, per_core
    # the interrupt: write 1 to clear
    assert int(dut.irq.value) == 1
    await b.write_ok(b.R["STATUS"], IRQ)
    assert await b.status() == DONE
    await RisingEdge(dut.clk)
    assert int(dut.irq.value) == 0
    tb_output(cycles=cycles, nodes_per_core=per_core, configure_and_run_ok=True)


@cocotb.test()
async def bus_errors(dut):
    b = Bench(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset()
    regs = b.regs
    last_cfg = b.addr.config_address(regs.n - 1, b.addr.last_cfg_field)
    unmapped = [
        0x044,  # after MAP_SHAPE
        0xFFC,  # below CFG_BASE
        b.addr.config_address(0, b.addr.last_cfg_field) + 4,  # past core 0's fields
        last_cfg + 4 if b.addr.cfg_fields[b.addr.last_cfg_field] + 4 < b.addr.cfg_stride else None,
        b.addr.cfg_base + regs.n * b.addr.cfg_stride,  # past the last core
        b.addr.rm_base - 4,  # just below the window
        b.addr.rm_base + b.addr.rm_fields[b.addr.last_rm_field] + 4,  # record 0, past its last
    ]
    slots = b.addr.rm_base // b.addr.rm_stride
    if regs.depth < slots:  # slots at or beyond DEPTH exist
        unmapped.append(b.addr.rm_base + regs.depth * b.addr.rm_stride)
        unmapped.append(b.addr.rm_base + (slots - 1) * b.addr.rm_stride)
    unmapped = [u for u in unmapped if u is not None]
    read_only = [
        b.R[k]
        for k in (
            "ID",
            "INFO",
            "ARCH",
            "DEPTH",
            "CFG_BASE",
            "CFG_STRIDE",
            "RM_BASE",
            "RM_STRIDE",
            "COUNT",
            "CYCLES_LO",
            "CYCLES_HI",
            "MAP_BASE",
            "MAP_WORDS",
            "MAP_SHAPE",
        )
    ]
    window = [b.addr.record_address(0, "core"), b.addr.record_address(regs.depth - 1, "state.x")]
    # valid accesses leave BUS_ERROR clear
    await b.write_ok(b.R["TARGET"], 7)
    assert await b.read_ok(b.R["TARGET"]) == 7
    await b.read_ok(window[0])
    await b.read_ok(window[1])
    assert await b.status() == 0 and int(dut.error.value) == 0
    for addr in unmapped:
        value, resp = await b.read(addr)
        assert resp == SLVERR and value == 0, f"read of unmapped 0x{addr:X}: {resp}, {value:#x}"
        assert await b.status() & BUS_ERROR, f"BUS_ERROR after reading 0x{addr:X}"
        await b.write_ok(b.R["STATUS"], BUS_ERROR)
        assert await b.status() & BUS_ERROR == 0
        assert await b.write(addr, 0x12345678) == SLVERR, f"write of unmapped 0x{addr:X}"
        assert await b.status() & BUS_ERROR
        assert int(dut.error.value) == 1
        await b.write_ok(b.R["STATUS"], BUS_ERROR)
    for addr in read_only + window:
        before = await b.read_ok(addr)
        assert await b.write(addr, ~before) == SLVERR, f"write of read-only 0x{addr:X}"
        assert await b.read_ok(addr) == before
        s = await b.status()
        assert s & BUS_ERROR and not s & REFUSED, f"STATUS {s:#x} after writing 0x{addr:X}"
        await b.write_ok(b.R["STATUS"], BUS_ERROR)
    assert await b.status() == 0 and int(dut.error.value) == 0
    # the bus still works
    assert await b.read_ok(b.R["ID"]) == ID_VALUE
    # byte strobes: one byte of a configuration word, then two bytes of TARGET
    addr = b.addr.config_address(0, "seed")
    seed = await b.read_ok(addr)
    r = await b.master.write(addr + 1, b"\xa5")
    assert int(r.resp) == OKAY
    want = (seed & ~0xFF00) | 0xA500
    assert await b.read_ok(addr) == want
    await b.write_ok(b.R["TARGET"], 0x1234)
    r = await b.master.write(b.R["TARGET"] + 1, b"\x56")
    assert int(r.resp) == OKAY
    assert await b.read_ok(b.R["TARGET"]) == 0x5634
    # a 16-bit signed field keeps 16 bits and reads sign-extended
    addr = b.addr.config_address(0, "start.theta")
    await b.write_ok(addr, 0x0001_8001)
    assert await b.read_ok(addr) == 0xFFFF_8001
    await b.write_ok(addr, 0x7FFF)
    assert await b.read_ok(addr) == 0x7FFF
    assert await b.status() == 0
    tb_output(bus_errors_ok=True)


async def _handshake(clk, valid, ready, signals, delay, taken):
    """From a falling edge: wait ``delay`` cycles, drive ``signals`` and ``valid`` until
    ``ready`` is seen; ``taken`` is set after the rising edge that took the transfer."""
    for _ in range(delay):
        await FallingEdge(clk)
    for sig, value in signals:
        sig.value = value
    valid.value = 1
    while True:
        await ReadOnly()
        ready_now = int(ready.value)
        await RisingEdge(clk)
        await FallingEdge(clk)
        if ready_now:
            break
    taken.append(True)
    valid.value = 0


async def _wait_high(clk, sig, limit=50):
    """From a falling edge: wait (at falling edges) until ``sig`` is high; returns in the
    read-only phase."""
    for _ in range(limit):
        await ReadOnly()
        if int(sig.value):
            return
        await FallingEdge(clk)
    raise AssertionError(f"{sig._name} never rose")


async def _hold_then_take(clk, valid, ready, held):
    """From a falling edge with ``valid`` high: keep ``ready`` low 5 cycles (``valid`` and the
    ``held`` signals must not change), then take the response."""
    await ReadOnly()
    values = [int(s.value) for s in held]
    for _ in range(5):
        await RisingEdge(clk)
        await FallingEdge(clk)
        await ReadOnly()
        assert int(valid.value) == 1, f"{valid._name} dropped before {ready._name}"
        assert [int(s.value) for s in held] == values, "response changed while held"
    await FallingEdge(clk)
    ready.value = 1
    await RisingEdge(clk)
    await FallingEdge(clk)
    ready.value = 0
    await ReadOnly()
    assert int(valid.value) == 0, f"{valid._name} still high after the handshake"
    await FallingEdge(clk)
    return values


async def _raw_write(dut, addr, data, *, order):
    """Drive one write by hand (from a falling edge); returns BRESP. ``order``: "aw" first,
    "w" first, or "both" together."""
    clk = dut.clk
    d_aw, d_w = {"aw": (0, 4), "w": (4, 0), "both": (0, 0)}[order]
    aw_taken, w_taken = [], []
    aw = cocotb.start_soon(
        _handshake(
            clk,
            dut.s_axi_awvalid,
            dut.s_axi_awready,
            [(dut.s_axi_awaddr, addr), (dut.s_axi_awprot, 0)],
            d_aw,
            aw_taken,
        )
    )
    w = cocotb.start_soon(
        _handshake(
            clk,
            dut.s_axi_wvalid,
            dut.s_axi_wready,
            [(dut.s_axi_wdata, data), (dut.s_axi_wstrb, 0xF)],
            d_w,
            w_taken,
        )
    )
    for _ in range(8 + max(d_aw, d_w)):  # BVALID only once both were taken
        await FallingEdge(clk)
        await ReadOnly()
        if int(dut.s_axi_bvalid.value):
            assert aw_taken and w_taken, f"BVALID before both AW and W were taken ({order})"
            break
    await aw
    await w
    await FallingEdge(clk)
    await _wait_high(clk, dut.s_axi_bvalid)
    assert int(dut.s_axi_awready.value) == 0 and int(dut.s_axi_wready.value) == 0
    await FallingEdge(clk)
    (resp,) = await _hold_then_take(clk, dut.s_axi_bvalid, dut.s_axi_bready, [dut.s_axi_bresp])
    return resp


async def _raw_read(dut, addr):
    """Drive one read by hand (from a falling edge); returns ``(RDATA, RRESP)``."""
    clk = dut.clk
    taken = []
    await _handshake(
        clk,
        dut.s_axi_arvalid,
        dut.s_axi_arready,
        [(dut.s_axi_araddr, addr), (dut.s_axi_arprot, 0)],
        0,
        taken,
    )
    await _wait_high(clk, dut.s_axi_rvalid)
    assert int(dut.s_axi_arready.value) == 0
    await FallingEdge(clk)
    data, resp = await _hold_then_take(
        clk, dut.s_axi_rvalid, dut.s_axi_rready, [dut.s_axi_rdata, dut.s_axi_rresp]
    )
    return data, resp


@cocotb.test()
async def handshakes(dut):
    b = Bench(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset(master=False)
    await FallingEdge(dut.clk)
    t = b.R["TARGET"]
    for order, value in (("aw", 11), ("w", 22), ("both", 33)):
        assert await _raw_write(dut, t, value, order=order) == OKAY
        assert await _raw_read(dut, t) == (value, OKAY), order
    assert await _raw_write(dut, 0x044, 1, order="w") == SLVERR
    assert await _raw_read(dut, 0x044) == (0, SLVERR)
    data, resp = await _raw_read(dut, b.R["STATUS"])
    assert resp == OKAY and data & BUS_ERROR
    tb_output(handshakes_ok=True)


@cocotb.test()
async def busy_refusal_soft_reset(dut):
    b = Bench(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset()
    regs = b.regs
    target = b.args["target_builtin"]
    # the button: a one-cycle pulse on ext_start runs the built-in configuration
    await FallingEdge(dut.clk)
    dut.ext_start.value = 1
    await RisingEdge(dut.clk)
    dut.ext_start.value = 0
    s = await b.status()
    assert s & BUSY, f"STATUS {s:#x}: ext_start did not start a run"
    # configuration writes while busy are refused
    addr = b.addr.config_address(regs.n - 1, "seed")
    seed = await b.read_ok(addr)
    assert await b.write(addr, seed ^ 0x5A5A) == SLVERR
    assert await b.read_ok(addr) == seed
    s = await b.status()
    assert s & REFUSED and not s & BUS_ERROR and int(dut.error.value) == 1, f"STATUS {s:#x}"
    assert await b.write(b.R["TARGET"], target + 1) == SLVERR
    assert await b.read_ok(b.R["TARGET"]) == target
    await b.write_ok(b.R["CONTROL"], START | IRQ_EN)  # ignored: a run is in progress
    await b.wait_irq()
    s = await b.status()
    assert s == DONE | IRQ | REFUSED, f"STATUS {s:#x}"
    button_cycles = await b.cycles()
    count = await b.read_ok(b.R["COUNT"])
    assert count == target
    res = check_roadmap(await b.read_roadmap(count), b.builtin)
    assert res.ok, f"button run differs from the model: {res.errors[:3]}"

    # a soft reset in the middle of a run
    await b.write_ok(b.R["CONTROL"], START | IRQ_EN)
    assert await b.status() & (BUSY | IRQ) == BUSY  # START clears IRQ
    await ClockCycles(dut.clk, 500)
    assert await b.read_ok(b.R["COUNT"]) > 0
    await b.write_ok(b.R["CONTROL"], SOFT_RESET | IRQ_EN)
    s = await b.status()
    assert s == REFUSED, f"STATUS {s:#x} after the soft reset"  # REFUSED is sticky
    assert await b.read_ok(b.R["COUNT"]) == 0
    assert await b.cycles() == 0
    assert await b.read_ok(b.R["ID"]) == ID_VALUE
    assert await b.read_ok(addr) == seed  # configuration kept
    await b.write_ok(b.R["STATUS"], REFUSED)
    assert await b.status() == 0 and int(dut.error.value) == 0
    # a run after the soft reset, with the interrupt line masked
    await b.write_ok(b.R["CONTROL"], START)
    s = await b.wait_status(DONE, DONE)
    assert s == DONE | IRQ, f"STATUS {s:#x}"
    assert int(dut.irq.value) == 0  # masked by IRQ_EN = 0
    await b.write_ok(b.R["CONTROL"], IRQ_EN)
    await RisingEdge(dut.clk)
    assert int(dut.irq.value) == 1
    await b.write_ok(b.R["STATUS"], IRQ)
    await RisingEdge(dut.clk)
    assert int(dut.irq.value) == 0
    after_cycles = await b.cycles()
    count = await b.read_ok(b.R["COUNT"])
    assert count == target
    res = check_roadmap(await b.read_roadmap(count), b.builtin)
    assert res.ok, f"run after the soft reset differs from the model: {res.errors[:3]}"
    tb_output(
        button_cycles=button_cycles,
        after_reset_cycles=after_cycles,
        busy_refusal_soft_reset_ok=True,
    )
