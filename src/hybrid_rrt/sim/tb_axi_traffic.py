"""Random AXI4-Lite traffic against :class:`~hybrid_rrt.gateware.axi.RrtAxiLite`, every response
checked against a register model (cocotb; the bus, clock and reset of :class:`.tb_axi.AxiBus`).

cocotbext-axi's ``AxiLiteMaster`` issues ``transactions`` accesses one after another, reads and
writes mixed, to addresses drawn over the whole aperture: the fixed registers, every core's
configuration words, the holes between registers and past a core's last field, configuration
blocks of cores that do not exist, roadmap window slots below and at or beyond DEPTH, record words
past the last field. A share of them are misaligned (address bits 1:0 not zero, 1 to 4 - offset
bytes: the master sends the unaligned address with the strobes of those bytes, the slave ignores
bits 1:0) or partial (fewer bytes). CONTROL writes start runs (and, rarely, soft-reset the
accelerator), so configuration and TARGET writes are refused while a run is in progress. Every
channel has a pause generator: AW, W and AR idle (VALID low), B and R backpressure (READY low),
in random bursts; there are also random idle gaps between accesses.

The model (:class:`Model`) predicts, for every access:

* the response, OKAY or SLVERR: SLVERR for unmapped words, writes to read-only registers and the
  window, and configuration/TARGET writes while the accelerator is busy;
* the read data (the bytes the master returns, so misaligned reads are checked byte for byte): ID,
  INFO, ARCH, DEPTH, CFG_BASE, CFG_STRIDE, RM_BASE, RM_STRIDE, MAP_BASE, MAP_WORDS, MAP_SHAPE
  exactly; CONTROL (START and SOFT_RESET read 0, IRQ_EN as last written with byte 0 strobed);
  TARGET and every configuration word as the model holds them (reset value, then merged under the
  byte strobes, kept to the field's width and sign- or zero-extended on reads); STATUS bits
  REFUSED and BUS_ERROR (sticky, write-1-to-clear) exactly and bits 31:6 zero, BUSY when the
  ``busy`` port did not change during the access, DONE/INCOMPLETE/IRQ zero while no run started
  since the last reset; COUNT and CYCLES_LO zero while no run started since the last reset, COUNT
  at most DEPTH otherwise; CYCLES_HI zero (runs here are far shorter than 2^32 cycles); window
  words below DEPTH: OKAY and a value of the field's form (zero-extended below 2^width, or
  sign-extended); unmapped reads: SLVERR and data 0.

Busy: the accelerator's ``busy`` output port is sampled every cycle. A configuration or TARGET
write during which ``busy`` stayed high must be refused, one during which it stayed low must be
taken; one during which ``busy`` changed (a run starting or ending around it) may be either, and
the model follows the response it got (value kept and REFUSED set, or value written): these are
counted as ``ambiguous``.

Watchdog: every access must complete within ``tx_timeout_cycles`` and the whole traffic within
``transactions * 400`` cycles (cocotb ``with_timeout``); a timeout fails the test.

Arguments: ``regs`` (``RegisterMap.as_dict()``), ``info`` (``RrtAxiLite.info_words()``),
``builtin`` (the Scenario dict the design was built from: the configuration's reset values),
``target_builtin`` (TARGET's reset value), ``transactions``, ``seed``; optional ``pause`` (in
how many of 256 cycles a pause burst of 1-8 cycles starts on each channel, default 48),
``settle`` (default 20), ``tx_timeout_cycles`` (default 5,000) and ``mutant``: ``""`` (none),
``"refusal"`` (the model never expects a refusal) or ``"misaligned"`` (the model expects
SLVERR for every misaligned address): a wrong model, to show that the comparison catches it.

Output: ``transactions``, ``reads``, ``writes``, ``slverr``, ``refused`` (writes refused while
busy), ``misaligned``, ``unmapped``, ``ambiguous``, ``runs`` (START writes that found the
accelerator idle), ``soft_resets``, ``cycles``, ``mismatches``, ``examples`` (the first 10) and
``hang`` (the watchdog fired: the test then fails, after writing the output).
"""

import random

import cocotb
from cocotb.triggers import ClockCycles, RisingEdge, SimTimeoutError, with_timeout

from ..gateware import CLOCK_PERIOD_NS
from ..gateware.axi import (
    CFG_BASE,
    CONTROL_BITS,
    ID_VALUE,
    OKAY,
    REGISTERS,
    SLVERR,
    STATUS_BITS,
    RegisterMap,
)
from ..gateware.core import config_value
from ..scenario import Scenario
from . import tb_args, tb_output
from .tb_axi import AxiBus

REQUIRED = ("regs", "info", "builtin", "target_builtin", "transactions", "seed")
OPTIONAL = {"pause": 48, "settle": 20, "tx_timeout_cycles": 5_000, "mutant": ""}
MUTANTS = ("", "refusal", "misaligned")

START = 1 << CONTROL_BITS["START"]
SOFT_RESET = 1 << CONTROL_BITS["SOFT_RESET"]
IRQ_EN = 1 << CONTROL_BITS["IRQ_EN"]
BUSY = 1 << STATUS_BITS["BUSY"]
RUN_BITS = (1 << STATUS_BITS["DONE"]) | (1 << STATUS_BITS["INCOMPLETE"]) | (1 << STATUS_BITS["IRQ"])
REFUSED = 1 << STATUS_BITS["REFUSED"]
BUS_ERROR = 1 << STATUS_BITS["BUS_ERROR"]
W1C = (1 << STATUS_BITS["IRQ"]) | REFUSED | BUS_ERROR
MASK32 = 0xFFFFFFFF


def _extend(value, width, signed):
    value &= (1 << width) - 1
    if signed and value >> (width - 1):
        value |= MASK32 ^ ((1 << width) - 1)
    return value


def pauses(rng, rate):
    """A pause generator: runs of False, and in ``rate`` of 256 cycles a burst of 1-8 True."""
    while True:
        if rng.randrange(256) < rate:
            for _ in range(rng.randint(1, 8)):
                yield True
        else:
            yield False


class Model:
    """What the slave must answer (see the module docstring)."""

    def __init__(self, regs, info, builtin, target, mutant=""):
        self.regs = regs
        self.fixed = {
            REGISTERS["ID"]: ID_VALUE,
            REGISTERS["CFG_BASE"]: CFG_BASE,
            REGISTERS["CFG_STRIDE"]: regs.cfg_stride,
            REGISTERS["RM_BASE"]: regs.rm_base,
            REGISTERS["RM_STRIDE"]: regs.rm_stride,
            REGISTERS["DEPTH"]: regs.depth,
            REGISTERS["MAP_BASE"]: regs.map_base,
            REGISTERS["MAP_WORDS"]: regs.map_words,
            REGISTERS["MAP_SHAPE"]: regs.map_shape_word,
        }
        if regs.map_words:
            raise ValueError(
                "The traffic model does not model a map window: build the "
                "design without map_load (tb_axi_load tests the window)"
            )
        for name in ("INFO", "ARCH"):
            self.fixed[REGISTERS[name]] = info[name]
        self.cfg = {}  # word address -> (field, raw value)
        for k, c in enumerate(builtin.configs):
            for f, w in zip(regs.config_fields, regs.config_words(config_value(c))):
                self.cfg[regs.config_address(k, f["name"])] = [f, w & ((1 << f["width"]) - 1)]
        self.target = target & 0xFFFF
        self.irq_en = 1
        self.refused = self.bus_error = 0
        self.fresh = True  # no run started since the last reset
        self.mutant = mutant

    def kind(self, word):
        """``"fixed"``, ``"control"``, ``"status"``, ``"target"``, ``"count"``, ``"cycles_lo"``,
        ``"cycles_hi"``, ``"cfg"``, ``"window"`` or ``"unmapped"`` for a word address."""
        regs = self.regs
        if word >= regs.rm_base:
            index, off = divmod(word - regs.rm_base, regs.rm_stride)
            return (
                "window"
                if index < regs.depth and off // 4 < len(regs.record_fields)
                else "unmapped"
            )
        if word in self.fixed:
            return "fixed"
        if word in self.cfg:
            return "cfg"
        for name in ("CONTROL", "STATUS", "TARGET", "COUNT", "CYCLES_LO", "CYCLES_HI"):
            if word == REGISTERS[name]:
                return name.lower()
        return "unmapped"

    def window_field(self, word):
        off = (word - self.regs.rm_base) % self.regs.rm_stride
        return self.regs.record_fields[off // 4]

    def write(self, word, data, strb, busy):
        """The response a write must get; ``busy``: True, False or None (it changed). Returns
        ``(allowed responses, apply)``: ``apply(resp)`` updates the model with the response
        the slave gave."""
        kind = self.kind(word)
        mask = sum(0xFF << (8 * i) for i in range(4) if strb >> i & 1)
        if kind in ("cfg", "target"):
            if self.mutant == "refusal":
                busy = False
            allowed = {None: (OKAY, SLVERR), True: (SLVERR,), False: (OKAY,)}[busy]

            def apply(resp):
                if resp == SLVERR:
                    self.refused = 1
                elif kind == "target":
                    self.target = ((self.target & ~mask) | (data & mask)) & 0xFFFF
                else:
                    entry = self.cfg[word]
                    f = entry[0]
                    cur = _extend(entry[1], f["width"], f["signed"])
                    entry[1] = ((cur & ~mask) | (data & mask)) & ((1 << f["width"]) - 1)

            return allowed, apply
        if kind == "control":

            def apply(resp):
                if strb & 1:
                    self.irq_en = data >> CONTROL_BITS["IRQ_EN"] & 1
                    if data & SOFT_RESET:
                        self.fresh = True
                    elif data & START:
                        self.fresh = False

            return (OKAY,), apply
        if kind == "status":

            def apply(resp):
                if strb & 1:
                    if data & REFUSED:
                        self.refused = 0
                    if data & BUS_ERROR:
                        self.bus_error = 0

            return (OKAY,), apply

        def apply(resp):
            self.bus_error = 1

        return (SLVERR,), apply

    def read(self, word, busy):
        """``(response, check)``: ``check(value, keep)`` returns None or what is wrong with the
        word read, of which the bits in ``keep`` were read (the bytes the master returned)."""
        kind = self.kind(word)

        def exact(expected):
            return lambda v, keep: (
                None if (v ^ expected) & keep == 0 else f"expected 0x{expected & keep:08X}"
            )

        if kind == "unmapped":
            self.bus_error = 1
            return SLVERR, exact(0)
        if kind == "fixed":
            return OKAY, exact(self.fixed[word])
        if kind == "cfg":
            f, raw = self.cfg[word]
            return OKAY, exact(_extend(raw, f["width"], f["signed"]))
        if kind == "target":
            return OKAY, exact(self.target)
        if kind == "control":
            return OKAY, exact(self.irq_en << CONTROL_BITS["IRQ_EN"])
        if kind == "window":
            f = self.window_field(word)

            def form(v, keep):
                if keep == MASK32 and _extend(v, f["width"], f["signed"]) != v:
                    return (
                        f"not a {f['width']}-bit {'signed' if f['signed'] else 'unsigned'} "
                        f"field {f['name']}"
                    )

            return OKAY, form
        if kind == "cycles_hi":
            return OKAY, exact(0)
        if kind in ("count", "cycles_lo"):
            if self.fresh:
                return OKAY, exact(0)
            depth = self.regs.depth
            if kind == "count":
                return (
                    OKAY,
                    lambda v, keep: (
                        None if keep != MASK32 or v <= depth else f"COUNT above DEPTH {depth}"
                    ),
                )
            return OKAY, lambda v, keep: None
        # STATUS
        sticky = self.refused * REFUSED | self.bus_error * BUS_ERROR
        fresh = self.fresh

        def status(v, keep):
            v &= keep
            if v >> 6:
                return "bits 31:6 set"
            if v & (REFUSED | BUS_ERROR) != sticky & keep:
                return (
                    f"REFUSED/BUS_ERROR 0x{v & (REFUSED | BUS_ERROR):02X}, expected "
                    f"0x{sticky & keep:02X}"
                )
            if busy is not None and keep & BUSY and bool(v & BUSY) != busy:
                return f"BUSY {v & BUSY}, but the busy port was {int(busy)}"
            if fresh and v & (RUN_BITS | BUSY):
                return "BUSY/DONE/INCOMPLETE/IRQ set with no run since the reset"

        return OKAY, status


class Traffic(AxiBus):
    """The bench: the bus of :class:`AxiBus`, pause generators on every channel, the busy
    monitor, the address generator and the model."""

    def __init__(self, dut, args):
        self.dut = dut
        self.args = args
        if args["mutant"] not in MUTANTS:
            raise ValueError(f"Mutant must be one of {MUTANTS}, not {args['mutant']!r}")
        builtin = Scenario.from_dict(args["builtin"]).plan()
        d = args["regs"]
        self.regs = RegisterMap(
            builtin.kinematics,
            n=d["n"],
            depth=d["depth"],
            index_bits=d["index_bits"],
            core_bits=d["core_bits"],
            coord_bits=d["coord_bits"],
            map_shape=d.get("map_shape"),
        )
        assert self.regs.as_dict() == d, "the register map differs from the design's"
        self.model = Model(self.regs, args["info"], builtin, args["target_builtin"], args["mutant"])
        self.rng = random.Random(args["seed"])
        self.cycle = 0
        self.busy_changed = 0  # cycle of the last change of busy
        self.busy_now = 0

    async def monitor_busy(self):
        dut = self.dut
        while True:
            await RisingEdge(dut.clk)
            self.cycle += 1
            b = int(dut.busy.value)
            if b != self.busy_now:
                self.busy_now, self.busy_changed = b, self.cycle

    def set_pauses(self):
        m = self.master
        chans = (
            m.write_if.aw_channel,
            m.write_if.w_channel,
            m.write_if.b_channel,
            m.read_if.ar_channel,
            m.read_if.r_channel,
        )
        for i, ch in enumerate(chans):
            ch.set_pause_generator(
                pauses(random.Random(self.args["seed"] * 8 + i), self.args["pause"])
            )

    def address(self):
        """A word address from the whole aperture, weighted towards the interesting ones."""
        rng, regs, model = self.rng, self.regs, self.model
        r = rng.random()
        if r < 0.08:  # runs and soft resets
            return REGISTERS["CONTROL"]
        if r < 0.30:
            return REGISTERS[rng.choice(list(REGISTERS))]
        if r < 0.55:
            return rng.choice(list(model.cfg))
        if r < 0.62:  # holes and past the fixed registers
            return 4 * rng.randrange(len(REGISTERS), CFG_BASE // 4)
        if r < 0.70:  # configuration words past the fields
            k = rng.randrange(regs.n)
            return (
                CFG_BASE
                + k * regs.cfg_stride
                + 4 * rng.randrange(len(regs.config_fields), regs.cfg_stride // 4)
            )
        if r < 0.75:  # blocks of cores that do not exist
            return 4 * rng.randrange((CFG_BASE + regs.n * regs.cfg_stride) // 4, regs.rm_base // 4)
        if r < 0.90:  # window slots below DEPTH
            return (
                regs.rm_base
                + rng.randrange(regs.depth) * regs.rm_stride
                + 4 * rng.randrange(regs.rm_stride // 4)
            )
        return regs.rm_base + 4 * rng.randrange(regs.depth * regs.rm_stride // 4, regs.rm_base // 4)

    def write_value(self, word):
        rng = self.rng
        if word == REGISTERS["CONTROL"]:
            r = rng.random()
            v = rng.getrandbits(32) & ~(START | SOFT_RESET)
            if r < 0.15:
                v |= SOFT_RESET | (START if rng.random() < 0.5 else 0)
            elif r < 0.7:
                v |= START
            return v
        if word == REGISTERS["STATUS"]:
            return rng.getrandbits(32) if rng.random() < 0.5 else 0
        return rng.getrandbits(32)

    async def one(self, out):
        rng, model, dut = self.rng, self.model, self.dut
        word = self.address()
        offset, length = 0, 4
        r = rng.random()
        if r < 0.15:  # misaligned
            offset = rng.randint(1, 3)
            length = rng.randint(1, 4 - offset)
        elif r < 0.22:  # aligned, partial
            length = rng.randint(1, 3)
        addr = word + offset
        strb = ((1 << length) - 1) << offset
        misaligned = offset != 0
        out["misaligned"] += misaligned
        if model.kind(word) == "unmapped":
            out["unmapped"] += 1
        timeout = (self.args["tx_timeout_cycles"] * CLOCK_PERIOD_NS, "ns")
        c0 = self.cycle
        if rng.random() < 0.5:
            out["writes"] += 1
            data = self.write_value(word)
            busy_idle = (
                model.kind(word) == "control"
                and strb & 1
                and data & START
                and not data & SOFT_RESET
                and not self.busy_now
            )
            payload = (data >> (8 * offset) & ((1 << (8 * length)) - 1)).to_bytes(length, "little")
            r = await with_timeout(self.master.write(addr, payload), *timeout)
            resp = int(r.resp)
            busy = None if self.busy_changed >= c0 else bool(self.busy_now)
            allowed, apply = model.write(word, data, strb, busy)
            if model.mutant == "misaligned" and misaligned:
                allowed = (SLVERR,)
            if resp not in allowed:
                self.mismatch(
                    out,
                    f"write 0x{addr:X} [{length}] = 0x{data:08X} answered "
                    f"{resp:#04b}, expected {' or '.join(map(str, allowed))}",
                )
            apply(resp)
            if model.kind(word) in ("cfg", "target"):
                out["ambiguous"] += busy is None
                out["refused"] += resp == SLVERR
            out["runs"] += bool(busy_idle)
            out["soft_resets"] += bool(
                model.kind(word) == "control" and strb & 1 and data & SOFT_RESET
            )
        else:
            out["reads"] += 1
            r = await with_timeout(self.master.read(addr, length), *timeout)
            resp = int(r.resp)
            busy = None if self.busy_changed >= c0 else bool(self.busy_now)
            expected, check = model.read(word, busy)
            if model.mutant == "misaligned" and misaligned:
                expected = SLVERR
            got = bytes(r.data)
            if resp != expected:
                self.mismatch(
                    out,
                    f"read 0x{addr:X} [{length}] answered {resp:#04b}, expected {expected:#04b}",
                )
            elif len(got) != length:
                self.mismatch(out, f"read 0x{addr:X} returned {len(got)} bytes, not {length}")
            else:
                # the slave ignores bits 1:0: the bytes read are those lanes of the word
                value = int.from_bytes(got, "little") << (8 * offset)
                problem = check(value, ((1 << (8 * length)) - 1) << (8 * offset))
                if problem:
                    self.mismatch(out, f"read 0x{addr:X} [{length}] = 0x{value:08X}: {problem}")
        out["slverr"] += resp == SLVERR
        if rng.random() < 0.1:
            await ClockCycles(dut.clk, rng.randint(1, 10))

    def mismatch(self, out, text):
        out["mismatches"] += 1
        if len(out["examples"]) < 10:
            out["examples"].append(f"@{self.cycle}: {text}")

    async def traffic(self, out):
        for _ in range(self.args["transactions"]):
            await self.one(out)
            out["transactions"] += 1


@cocotb.test()
async def random_traffic(dut):
    b = Traffic(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset()
    cocotb.start_soon(b.monitor_busy())
    b.set_pauses()
    out = dict.fromkeys(
        (
            "transactions",
            "reads",
            "writes",
            "slverr",
            "refused",
            "misaligned",
            "unmapped",
            "ambiguous",
            "runs",
            "soft_resets",
            "mismatches",
        ),
        0,
    )
    out["examples"] = []
    limit = max(100_000, 400 * b.args["transactions"]) * CLOCK_PERIOD_NS
    out["hang"] = False
    try:
        await with_timeout(b.traffic(out), limit, "ns")
    except SimTimeoutError:
        out["hang"] = True  # the watchdog: report, then fail the test
        raise
    finally:
        out["cycles"] = b.cycle
        tb_output(**out)
