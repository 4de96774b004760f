"""An AXI4-Lite slave for the Zynq PS: control, status, counters, configuration and a window
onto the global roadmap of an :class:`~.system.RrtSystem` (``runtime_config="all"``).

Bus
---
AXI4-Lite, 32-bit data, byte addresses (``s_axi_*`` ports, so ``cocotbext-axi``'s
``AxiLiteBus.from_prefix(dut, "s_axi")`` and Vivado's interface inference both find them).
Accesses are word-wide; address bits 1:0 are ignored and ``WSTRB`` selects the bytes written.
``AWPROT``/``ARPROT`` are ignored. One write and one read are handled at a time, independently:

* **write**: AW and W are taken in either order or together (each is held in its own register
  until the other arrives), the write takes effect one cycle after both are held, then ``BVALID``
  rises and stays up, with ``BRESP``, until ``BREADY``; no new AW or W is taken meanwhile.
* **read**: AR is taken when no read is in progress; the roadmap's read port is synchronous, so
  every read spends one wait cycle (the port reads the address while the data is selected), then
  ``RVALID`` rises and stays up, with ``RDATA``/``RRESP``, until ``RREADY``.

Every access is answered: nothing waits on the accelerator, so a soft reset or a run never stalls
the bus. Responses are OKAY (0b00) or SLVERR (0b10):

* **unmapped** addresses (holes between registers, configuration words past a core's last field,
  roadmap slots at or beyond DEPTH, record words past the last field) answer SLVERR on reads and
  writes, and so do writes to read-only registers and to the roadmap window; each sets the sticky
  STATUS.BUS_ERROR;
* **writes to the configuration while busy** (TARGET and every CFG word, while STATUS.BUSY or in
  the cycle a start is taken) are refused: the register keeps its value, the response is SLVERR
  and the sticky STATUS.REFUSED is set. (On the Zynq an SLVERR is a bus fault for the CPU: check
  BUSY before configuring.) CONTROL and STATUS can always be written.

Run control
-----------
CONTROL.START starts a run (ignored while busy, as :class:`~.system.RrtSystem` ignores it) and
so does a one-cycle pulse on ``ext_start`` (the Zedboard top's button). CONTROL.SOFT_RESET resets
the whole accelerator for one cycle (the system through a ``ResetInserter``, the cycle counter and
the interrupt): a run in progress ends, COUNT reads 0, the cores clear their trees again. It does
not touch the bus interface, the configuration registers, TARGET, IRQ_EN or the sticky error bits,
so the bus never hangs; a START in the same write as SOFT_RESET is ignored.

Interrupt (``irq``): STATUS.IRQ is set when DONE rises (the end of a run) and stays set until
software writes 1 to it, a run starts, or a soft reset; ``irq`` is STATUS.IRQ and CONTROL.IRQ_EN
(level-high, for the PS's IRQ_F2P). The cycle counter is 64 bits wide: it is cleared when a run
starts and counts every cycle the system is busy, so its low word equals the system's own 32-bit
``cycles``. Reading CYCLES_LO copies the high word into CYCLES_HI, so read LO first and then HI
for a consistent 64-bit value during a run.

Default configuration: the configuration registers and TARGET reset (hardware reset) to the
plan's values the design was built for, so a START (or ``ext_start``) with no software at all
runs the built-in exploration.

Configuration and records: one 32-bit word per field of :func:`~.core.config_layout` and of the
node record (:func:`~hybrid_rrt.design.layout_fields` order), each field in the low bits of its
word; reads sign-extend signed fields (coordinates Q24.8, angles Q3.13, the step) and
zero-extend unsigned ones, writes keep the field's low bits. Strides are powers of two; RM_BASE
is the power of two above both the configuration block and the window, so the slave's address
space is ``2 * RM_BASE`` bytes. The window holds the roadmap bank by bank (each write port's
records in write order, so every core's in its own order); slots at or beyond COUNT hold stale
data.

Register map (differential drive, :func:`register_table`; other robots have other fields, and
:class:`RegisterMap` gives any design's map):

| Offset | Name | Access | Reset | Description |
|---|---|---|---|---|
| 0x0000 | ID | R | 0x52525401 | "RRT" (0x525254) and register-map version 1 in bits 7:0 |
| 0x0004 | INFO | R | design | N cores [7:0], configuration words per core [15:8], record words [23:16], kinematics [31:24] (0 differential, 1 quadcopter, 2 fixedwing) |
| 0x0008 | ARCH | R | design | write network [1:0] (0 hierarchical, 1 combinatorial, 2 hybrid), M combinatorial cores [15:8] |
| 0x000C | DEPTH | R | design | roadmap capacity in records: window slots 0 to DEPTH - 1 |
| 0x0010 | CFG_BASE | R | 0x1000 | offset of core 0's configuration |
| 0x0014 | CFG_STRIDE | R | 0x40 | bytes from one core's configuration to the next |
| 0x0018 | RM_BASE | R | design | offset of the roadmap window (a power of two; the slave decodes 2 * RM_BASE bytes) |
| 0x001C | RM_STRIDE | R | 0x20 | bytes from one roadmap record to the next |
| 0x0020 | CONTROL | RW | 0x4 | bit 0 START (write 1: start a run; reads 0), bit 1 SOFT_RESET (write 1: reset the accelerator; reads 0), bit 2 IRQ_EN (interrupt enable) |
| 0x0024 | STATUS | R/W1C | 0x0 | bit 0 BUSY, bit 1 DONE, bit 2 INCOMPLETE (every core full before the target), bit 3 IRQ (pending; write 1 to clear), bit 4 REFUSED (a configuration write while busy; W1C), bit 5 BUS_ERROR (an unmapped or read-only access; W1C) |
| 0x0028 | TARGET | RW, refused while busy | plan | K: the run ends when the roadmap holds K records [15:0] (K above DEPTH acts as DEPTH) |
| 0x002C | COUNT | R | 0x0 | records in the roadmap (the node counter) |
| 0x0030 | CYCLES_LO | R | 0x0 | cycle counter bits 31:0 (cycles busy in the last or current run); reading it latches CYCLES_HI |
| 0x0034 | CYCLES_HI | R | 0x0 | cycle counter bits 63:32, as latched by the last CYCLES_LO read |
| 0x1000 + 0x40*k + 0x00 | CFG[k].seed | RW, refused while busy | plan | core k: LFSR seed (unsigned 32-bit) |
| 0x1000 + 0x40*k + 0x04 | CFG[k].start.x | RW, refused while busy | plan | core k: start state x (signed 32-bit) |
| 0x1000 + 0x40*k + 0x08 | CFG[k].start.y | RW, refused while busy | plan | core k: start state y (signed 32-bit) |
| 0x1000 + 0x40*k + 0x0C | CFG[k].start.theta | RW, refused while busy | plan | core k: start state theta (signed 16-bit) |
| 0x1000 + 0x40*k + 0x10 | CFG[k].lo[0] | RW, refused while busy | plan | core k: sampling region low corner, axis 0 (signed 32-bit) |
| 0x1000 + 0x40*k + 0x14 | CFG[k].lo[1] | RW, refused while busy | plan | core k: sampling region low corner, axis 1 (signed 32-bit) |
| 0x1000 + 0x40*k + 0x18 | CFG[k].hi[0] | RW, refused while busy | plan | core k: sampling region high corner, axis 0 (signed 32-bit) |
| 0x1000 + 0x40*k + 0x1C | CFG[k].hi[1] | RW, refused while busy | plan | core k: sampling region high corner, axis 1 (signed 32-bit) |
| 0x1000 + 0x40*k + 0x20 | CFG[k].goal[0] | RW, refused while busy | plan | core k: goal position, axis 0 (signed 32-bit) |
| 0x1000 + 0x40*k + 0x24 | CFG[k].goal[1] | RW, refused while busy | plan | core k: goal position, axis 1 (signed 32-bit) |
| 0x1000 + 0x40*k + 0x28 | CFG[k].goal_bias | RW, refused while busy | plan | core k: goal bias, in 1/65536 (unsigned 16-bit) |
| 0x1000 + 0x40*k + 0x2C | CFG[k].step | RW, refused while busy | plan | core k: step length (signed 32-bit) |
| 0x1000 + 0x40*k + 0x30 | CFG[k].max_turn | RW, refused while busy | plan | core k: turn bound per step (signed 16-bit) |
| 0x1000 + 0x40*k + 0x34 | CFG[k].max_climb | RW, refused while busy | plan | core k: flight-path change bound per step (signed 16-bit) |
| 0x1000 + 0x40*k + 0x38 | CFG[k].max_gamma | RW, refused while busy | plan | core k: flight-path angle bound (signed 16-bit) |
| RM_BASE + 0x20*i + 0x00 | RM[i].core | R | - | roadmap record i: core (unsigned, design width) |
| RM_BASE + 0x20*i + 0x04 | RM[i].index | R | - | roadmap record i: node index in its core's tree (unsigned, design width) |
| RM_BASE + 0x20*i + 0x08 | RM[i].parent | R | - | roadmap record i: parent's node index (unsigned, design width) |
| RM_BASE + 0x20*i + 0x0C | RM[i].state.x | R | - | roadmap record i: state x (unsigned, design width) |
| RM_BASE + 0x20*i + 0x10 | RM[i].state.y | R | - | roadmap record i: state y (unsigned, design width) |
| RM_BASE + 0x20*i + 0x14 | RM[i].state.theta | R | - | roadmap record i: state theta (signed 16-bit) |
"""

from amaranth import Cat, Const, Module, Mux, ResetInserter, Signal, Value
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..design import layout_fields
from ..maps.grid import pow2_ceil
from ..model.explore import ExplorationPlan
from .cordic import DEFAULT_UNROLL
from .core import config_layout, config_value
from .records import record_layout
from .system import ARCHS, RrtSystem

__all__ = ["RrtAxiLite", "RegisterMap", "register_map", "register_table", "ID_VALUE",
           "KINEMATICS_CODES", "REGISTERS", "CONTROL_BITS", "STATUS_BITS", "CFG_BASE",
           "OKAY", "SLVERR"]

#: ``"RRT"`` and the register-map version.
ID_VALUE = 0x52525401
#: INFO[31:24] for each robot.
KINEMATICS_CODES = ("differential", "quadcopter", "fixedwing")
#: Offset of core 0's configuration words.
CFG_BASE = 0x1000
#: AXI responses.
OKAY, SLVERR = 0b00, 0b10

#: Fixed registers: name -> byte offset.
REGISTERS = {
    "ID": 0x000, "INFO": 0x004, "ARCH": 0x008, "DEPTH": 0x00C,
    "CFG_BASE": 0x010, "CFG_STRIDE": 0x014, "RM_BASE": 0x018, "RM_STRIDE": 0x01C,
    "CONTROL": 0x020, "STATUS": 0x024, "TARGET": 0x028, "COUNT": 0x02C,
    "CYCLES_LO": 0x030, "CYCLES_HI": 0x034,
}
#: Bit numbers in CONTROL and STATUS.
CONTROL_BITS = {"START": 0, "SOFT_RESET": 1, "IRQ_EN": 2}
STATUS_BITS = {"BUSY": 0, "DONE": 1, "INCOMPLETE": 2, "IRQ": 3, "REFUSED": 4, "BUS_ERROR": 5}

_REFUSABLE = "RW, refused while busy"

_FIELD_TEXT = {
    "seed": "LFSR seed", "goal_bias": "goal bias, in 1/65536", "step": "step length",
    "max_turn": "turn bound per step", "max_climb": "flight-path change bound per step",
    "max_gamma": "flight-path angle bound", "core": "core",
    "index": "node index in its core's tree", "parent": "parent's node index",
}
_ARRAY_TEXT = {"lo": "sampling region low corner", "hi": "sampling region high corner",
               "goal": "goal position"}


def _field_text(name, width, signed, design_width=False):
    head, _, rest = name.partition(".")
    if head in ("start", "state"):
        what = f"{head} state {rest}" if head == "start" else f"state {rest}"
    elif "[" in head:
        base, axis = head[:-1].split("[")
        what = f"{_ARRAY_TEXT[base]}, axis {axis}"
    else:
        what = _FIELD_TEXT[head]
    kind = "signed" if signed else "unsigned"
    return f"{what} ({kind}, design width)" if design_width else f"{what} ({kind} {width}-bit)"


def _hex(v, digits=4):
    return f"0x{v:0{digits}X}"


class RegisterMap:
    """The address map of an :class:`RrtAxiLite` (pure data: the gateware, the testbench, the
    C header and the documentation all come from it).

    Parameters
    ----------
    kinematics : Kinematics
    n : int
        Cores (1 to 255).
    depth : int
        Roadmap capacity in records (1 to 65536).
    index_bits, core_bits, coord_bits : int
        Widths of the record's index/parent, core and position fields.
    """

    def __init__(self, kinematics, *, n, depth, index_bits, core_bits, coord_bits):
        n = check_int(n, "Cores", lo=1, hi=255)
        depth = check_int(depth, "Depth", lo=1, hi=1 << 16)
        index_bits = check_int(index_bits, "Index bits", lo=1)
        core_bits = check_int(core_bits, "Core bits", lo=1)
        coord_bits = check_int(coord_bits, "Coordinate bits", lo=1, hi=32)
        if kinematics.name not in KINEMATICS_CODES:
            raise ValueError(f"Kinematics must be one of {', '.join(KINEMATICS_CODES)}, "
                             f"not {kinematics.name!r}")
        self.kinematics = kinematics
        self.n = n
        self.depth = depth
        self.index_bits = index_bits
        self.core_bits = core_bits
        self.coord_bits = coord_bits
        self.config_fields = _with_words(layout_fields(config_layout(kinematics)))
        self.record_fields = _with_words(layout_fields(record_layout(
            kinematics, index_bits=index_bits, core_bits=core_bits, coord_bits=coord_bits)))
        self.cfg_stride = 4 * pow2_ceil(len(self.config_fields))
        self.rm_stride = 4 * pow2_ceil(len(self.record_fields))
        self.window_slots = pow2_ceil(depth)
        cfg_end = CFG_BASE + n * self.cfg_stride
        self.rm_base = max(pow2_ceil(cfg_end), self.window_slots * self.rm_stride)
        #: Byte-address bits the slave decodes (its ``s_axi_awaddr``/``araddr`` width).
        self.addr_bits = self.rm_base.bit_length()

    @property
    def aperture(self):
        """Bytes of address space the slave decodes: ``2 * rm_base``."""
        return 1 << self.addr_bits

    def config_address(self, core, field):
        """Byte offset of ``field`` (a :func:`layout_fields` name) of ``core``'s configuration."""
        core = check_int(core, "Core")
        if not 0 <= core < self.n:
            raise ValueError(f"Core must be from 0 to {self.n - 1}, not {core!r}")
        return CFG_BASE + core * self.cfg_stride + 4 * _word_of(self.config_fields, field)

    def record_address(self, index, field):
        """Byte offset of ``field`` of roadmap record ``index``."""
        index = check_int(index, "Record index")
        if not 0 <= index < self.depth:
            raise ValueError(f"Record index must be from 0 to {self.depth - 1}, not {index!r}")
        return self.rm_base + index * self.rm_stride + 4 * _word_of(self.record_fields, field)

    def rows(self):
        """The register map as rows ``{offset, name, access, reset, description}``."""
        return register_map(self.kinematics)

    def table(self):
        """The register map as a Markdown table."""
        return register_table(self.kinematics)

    def as_dict(self):
        """A JSON-able description (what software needs to drive the slave)."""
        return {
            "kinematics": self.kinematics.name, "n": self.n, "depth": self.depth,
            "index_bits": self.index_bits, "core_bits": self.core_bits,
            "coord_bits": self.coord_bits,
            "registers": dict(REGISTERS), "control_bits": dict(CONTROL_BITS),
            "status_bits": dict(STATUS_BITS), "id": ID_VALUE,
            "cfg_base": CFG_BASE, "cfg_stride": self.cfg_stride,
            "rm_base": self.rm_base, "rm_stride": self.rm_stride,
            "addr_bits": self.addr_bits, "aperture": self.aperture,
            "config_fields": [dict(f) for f in self.config_fields],
            "record_fields": [dict(f) for f in self.record_fields],
        }

    def decode_record(self, words):
        """``(core, index, parent, state)`` from a record's window words (ints, as read)."""
        values = {}
        for f in self.record_fields:
            v = words[f["word"]] & ((1 << f["width"]) - 1)
            if f["signed"] and v >> (f["width"] - 1):
                v -= 1 << f["width"]
            values[f["name"]] = v
        state = tuple(values[f"state.{k}"] for k in self.kinematics.fields)
        return values["core"], values["index"], values["parent"], state

    def config_words(self, value):
        """The register words (ints, 32-bit two's complement) of a ``config_value`` dict."""
        flat = _flatten(value)
        return [flat[f["name"]] & 0xFFFFFFFF for f in self.config_fields]


def _with_words(fields):
    return [dict(f, word=j) for j, f in enumerate(fields)]


def _word_of(fields, name):
    for f in fields:
        if f["name"] == name:
            return f["word"]
    raise ValueError(f"No field {name!r}; fields are {', '.join(f['name'] for f in fields)}")


def _flatten(value, prefix=""):
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(_flatten(v, f"{prefix}.{k}" if prefix else k))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            out.update(_flatten(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = int(value)
    return out


def register_map(kinematics):
    """The register map of a slave for ``kinematics`` (an instance or a name) as rows
    ``{offset, name, access, reset, description}``; offsets of the per-core configuration and
    of the window are expressions in ``k`` (core) and ``i`` (record)."""
    if isinstance(kinematics, str):
        from ..model.kinematics import make_kinematics
        kinematics = make_kinematics(kinematics)
    cfg = _with_words(layout_fields(config_layout(kinematics)))
    # the record's field names and words do not depend on the design widths' values
    rec = _with_words(layout_fields(record_layout(kinematics, index_bits=1, core_bits=1,
                                                  coord_bits=1)))
    cfg_stride = 4 * pow2_ceil(len(cfg))
    rm_stride = 4 * pow2_ceil(len(rec))
    r = REGISTERS
    rows = [
        (r["ID"], "ID", "R", _hex(ID_VALUE, 8),
         '"RRT" (0x525254) and register-map version 1 in bits 7:0'),
        (r["INFO"], "INFO", "R", "design",
         "N cores [7:0], configuration words per core [15:8], record words [23:16], "
         "kinematics [31:24] (0 differential, 1 quadcopter, 2 fixedwing)"),
        (r["ARCH"], "ARCH", "R", "design",
         "write network [1:0] (0 hierarchical, 1 combinatorial, 2 hybrid), "
         "M combinatorial cores [15:8]"),
        (r["DEPTH"], "DEPTH", "R", "design",
         "roadmap capacity in records: window slots 0 to DEPTH - 1"),
        (r["CFG_BASE"], "CFG_BASE", "R", _hex(CFG_BASE), "offset of core 0's configuration"),
        (r["CFG_STRIDE"], "CFG_STRIDE", "R", f"0x{cfg_stride:X}",
         "bytes from one core's configuration to the next"),
        (r["RM_BASE"], "RM_BASE", "R", "design",
         "offset of the roadmap window (a power of two; the slave decodes 2 * RM_BASE bytes)"),
        (r["RM_STRIDE"], "RM_STRIDE", "R", f"0x{rm_stride:X}",
         "bytes from one roadmap record to the next"),
        (r["CONTROL"], "CONTROL", "RW", "0x4",
         "bit 0 START (write 1: start a run; reads 0), bit 1 SOFT_RESET (write 1: reset the "
         "accelerator; reads 0), bit 2 IRQ_EN (interrupt enable)"),
        (r["STATUS"], "STATUS", "R/W1C", "0x0",
         "bit 0 BUSY, bit 1 DONE, bit 2 INCOMPLETE (every core full before the target), "
         "bit 3 IRQ (pending; write 1 to clear), bit 4 REFUSED (a configuration write while "
         "busy; W1C), bit 5 BUS_ERROR (an unmapped or read-only access; W1C)"),
        (r["TARGET"], "TARGET", _REFUSABLE, "plan",
         "K: the run ends when the roadmap holds K records [15:0] (K above DEPTH acts as "
         "DEPTH)"),
        (r["COUNT"], "COUNT", "R", "0x0", "records in the roadmap (the node counter)"),
        (r["CYCLES_LO"], "CYCLES_LO", "R", "0x0",
         "cycle counter bits 31:0 (cycles busy in the last or current run); reading it "
         "latches CYCLES_HI"),
        (r["CYCLES_HI"], "CYCLES_HI", "R", "0x0",
         "cycle counter bits 63:32, as latched by the last CYCLES_LO read"),
    ]
    out = [{"offset": _hex(off), "name": name, "access": acc, "reset": reset,
            "description": desc} for off, name, acc, reset, desc in rows]
    for f in cfg:
        out.append({"offset": f"0x{CFG_BASE:X} + 0x{cfg_stride:X}*k + 0x{4 * f['word']:02X}",
                    "name": f"CFG[k].{f['name']}", "access": _REFUSABLE, "reset": "plan",
                    "description": "core k: " + _field_text(f["name"], f["width"],
                                                           f["signed"])})
    for f in rec:
        # sized to the design: core and index to N and the capacity, positions to the map
        design_width = f["name"].removeprefix("state.") not in kinematics.angle_fields
        out.append({"offset": f"RM_BASE + 0x{rm_stride:X}*i + 0x{4 * f['word']:02X}",
                    "name": f"RM[i].{f['name']}", "access": "R", "reset": "-",
                    "description": "roadmap record i: " + _field_text(
                        f["name"], f["width"], f["signed"], design_width)})
    return out


def register_table(kinematics):
    """:func:`register_map` as a Markdown table (the one in this module's docstring, for the
    differential drive)."""
    lines = ["| Offset | Name | Access | Reset | Description |", "|---|---|---|---|---|"]
    for row in register_map(kinematics):
        lines.append(f"| {row['offset']} | {row['name']} | {row['access']} | {row['reset']} | "
                     f"{row['description']} |")
    return "\n".join(lines)


class RrtAxiLite(wiring.Component):
    """An :class:`~.system.RrtSystem` behind an AXI4-Lite slave (see the module docstring).

    Parameters
    ----------
    plan : ExplorationPlan
        The cores; their configurations are the registers' reset values.
    arch, m, comb_cores, depth, unroll, fifo_depth :
        As :class:`~.system.RrtSystem` (``depth``: the roadmap capacity, default the sum of
        the cores' capacities).
    target : int
        TARGET's reset value (default: the roadmap depth, at most 65535).

    Members
    -------
    s_axi_* : the AXI4-Lite slave (``s_axi_awaddr``/``araddr`` are ``regs.addr_bits`` wide)
    irq : Out(1)
        STATUS.IRQ and CONTROL.IRQ_EN (level-high).
    ext_start : In(1)
        A one-cycle pulse starts a run, as CONTROL.START does.
    busy, done, incomplete : Out(1)
        The system's status (for LEDs).
    error : Out(1)
        STATUS.REFUSED or STATUS.BUS_ERROR.
    """

    def __init__(self, plan, *, arch, m=None, comb_cores=None, depth=None, unroll=DEFAULT_UNROLL,
                 fifo_depth=16, target=None):
        if not isinstance(plan, ExplorationPlan):
            raise TypeError(f"Plan must be an ExplorationPlan, not {plan!r}")
        if arch not in ARCHS:
            raise ValueError(f"Architecture must be one of {', '.join(ARCHS)}, not {arch!r}")
        self._system = RrtSystem(plan, arch=arch, m=m, comb_cores=comb_cores, depth=depth,
                                 unroll=unroll, fifo_depth=fifo_depth, runtime_config="all")
        self._plan = plan
        self._arch = arch
        depth = self._system.depth
        if target is None:
            target = min(depth, 65535)
        self._target = check_int(target, "Target", lo=0, hi=65535)
        self._regs = RegisterMap(plan.kinematics, n=plan.n, depth=depth,
                                 index_bits=self._system.index_bits,
                                 core_bits=self._system.core_bits,
                                 coord_bits=self._system.coord_bits)
        a = self._regs.addr_bits
        super().__init__({
            "s_axi_awaddr": In(a), "s_axi_awprot": In(3), "s_axi_awvalid": In(1),
            "s_axi_awready": Out(1),
            "s_axi_wdata": In(32), "s_axi_wstrb": In(4), "s_axi_wvalid": In(1),
            "s_axi_wready": Out(1),
            "s_axi_bresp": Out(2), "s_axi_bvalid": Out(1), "s_axi_bready": In(1),
            "s_axi_araddr": In(a), "s_axi_arprot": In(3), "s_axi_arvalid": In(1),
            "s_axi_arready": Out(1),
            "s_axi_rdata": Out(32), "s_axi_rresp": Out(2), "s_axi_rvalid": Out(1),
            "s_axi_rready": In(1),
            "irq": Out(1), "ext_start": In(1),
            "busy": Out(1), "done": Out(1), "incomplete": Out(1), "error": Out(1),
        })

    @property
    def regs(self):
        """The :class:`RegisterMap`."""
        return self._regs

    @property
    def system(self):
        return self._system

    @property
    def plan(self):
        return self._plan

    @property
    def target(self):
        return self._target

    @property
    def record_layout(self):
        return self._system.record_layout

    @property
    def comb_cores(self):
        return self._system.comb_cores

    def info_words(self):
        """The values of the read-only design registers (INFO, ARCH, DEPTH, ...)."""
        regs = self._regs
        return {
            "ID": ID_VALUE,
            "INFO": regs.n | len(regs.config_fields) << 8 | len(regs.record_fields) << 16 |
            KINEMATICS_CODES.index(regs.kinematics.name) << 24,
            "ARCH": ARCHS.index(self._arch) | len(self._system.comb_cores) << 8,
            "DEPTH": regs.depth, "CFG_BASE": CFG_BASE, "CFG_STRIDE": regs.cfg_stride,
            "RM_BASE": regs.rm_base, "RM_STRIDE": regs.rm_stride,
        }

    def elaborate(self, platform):
        m = Module()
        regs = self._regs
        plan = self._plan
        a = regs.addr_bits
        sysm = self._system
        soft = Signal()                       # one-cycle soft reset of the accelerator
        m.submodules.system = ResetInserter(soft)(sysm)

        # -- configuration registers (reset: the plan) -------------------------------------
        layout = config_layout(plan.kinematics)
        cfgs = [Signal(layout, init=config_value(c), name=f"cfg{k}")
                for k, c in enumerate(plan.configs)]
        for k, cfg in enumerate(cfgs):
            m.d.comb += sysm.config[k].eq(cfg)
        target = Signal(16, init=self._target)
        m.d.comb += sysm.target.eq(target)

        # -- run control, counters, interrupt ----------------------------------------------
        start_req = Signal()                  # CONTROL.START, one cycle
        irq_en = Signal(init=1)
        irq_pending = Signal()
        refused = Signal()
        bus_error = Signal()
        cycles = Signal(64)
        cycles_hi = Signal(32)                # latched by a CYCLES_LO read
        done_q = Signal()
        sys_start = Signal()
        start_accept = Signal()
        m.d.comb += [sys_start.eq(start_req | self.ext_start), sysm.start.eq(sys_start),
                     start_accept.eq(sys_start & ~sysm.busy & ~soft)]
        locked = Signal()                     # configuration writes are refused
        m.d.comb += locked.eq(sysm.busy | sys_start)
        with m.If(soft | start_accept):
            m.d.sync += cycles.eq(0)
        with m.Elif(sysm.busy):
            m.d.sync += cycles.eq(cycles + 1)

        w1c = Signal(3)                       # STATUS bits IRQ, REFUSED, BUS_ERROR written 1
        ctl_start = Signal()
        ctl_soft = Signal()
        wr_bus_err = Signal()
        wr_refused = Signal()
        rd_bus_err = Signal()
        m.d.sync += [start_req.eq(ctl_start), soft.eq(ctl_soft), done_q.eq(sysm.done)]
        done_rise = sysm.done & ~done_q
        with m.If(soft):
            m.d.sync += irq_pending.eq(0)
        with m.Else():
            m.d.sync += irq_pending.eq((irq_pending & ~(w1c[0] | start_accept)) | done_rise)
        m.d.sync += [refused.eq((refused & ~w1c[1]) | wr_refused),
                     bus_error.eq((bus_error & ~w1c[2]) | wr_bus_err | rd_bus_err)]
        # STATUS.IRQ (and the line) from the cycle DONE rises, so no read sees DONE without it
        irq_now = Signal()
        m.d.comb += irq_now.eq(irq_pending | (done_rise & ~soft))
        m.d.comb += [self.irq.eq(irq_now & irq_en), self.busy.eq(sysm.busy),
                     self.done.eq(sysm.done), self.incomplete.eq(sysm.incomplete),
                     self.error.eq(refused | bus_error)]
        status = Cat(sysm.busy, sysm.done, sysm.incomplete, irq_now, refused, bus_error)

        info = self.info_words()
        ro_words = {REGISTERS[k]: Const(v, 32) for k, v in info.items()}

        # -- write channel -----------------------------------------------------------------
        aw_full = Signal()
        aw_addr = Signal(a)
        w_full = Signal()
        w_data = Signal(32)
        w_strb = Signal(4)
        bvalid = self.s_axi_bvalid
        m.d.comb += [self.s_axi_awready.eq(~aw_full & ~bvalid),
                     self.s_axi_wready.eq(~w_full & ~bvalid)]
        with m.If(self.s_axi_awvalid & self.s_axi_awready):
            m.d.sync += [aw_full.eq(1), aw_addr.eq(self.s_axi_awaddr)]
        with m.If(self.s_axi_wvalid & self.s_axi_wready):
            m.d.sync += [w_full.eq(1), w_data.eq(self.s_axi_wdata), w_strb.eq(self.s_axi_wstrb)]
        with m.If(bvalid & self.s_axi_bready):
            m.d.sync += bvalid.eq(0)
        mask = Cat(*(w_strb[i].replicate(8) for i in range(4)))

        def merged(field_value, width, signed):
            cur = Signal(32)
            m.d.comb += cur.eq(field_value.as_signed() if signed else field_value)
            return ((cur & ~mask) | (w_data & mask))[:width]

        do_write = Signal()
        m.d.comb += do_write.eq(aw_full & w_full & ~bvalid)
        with m.If(do_write):
            m.d.sync += [bvalid.eq(1), aw_full.eq(0), w_full.eq(0),
                         self.s_axi_bresp.eq(Mux(wr_bus_err | wr_refused, SLVERR, OKAY))]
            with m.If(aw_addr[a - 1]):                      # the roadmap window: read-only
                m.d.comb += wr_bus_err.eq(1)
            with m.Else():
                with m.Switch(aw_addr[2:a - 1]):
                    with m.Case(REGISTERS["CONTROL"] >> 2):
                        with m.If(w_strb[0]):
                            m.d.comb += [ctl_start.eq(w_data[CONTROL_BITS["START"]] &
                                                      ~w_data[CONTROL_BITS["SOFT_RESET"]]),
                                         ctl_soft.eq(w_data[CONTROL_BITS["SOFT_RESET"]])]
                            m.d.sync += irq_en.eq(w_data[CONTROL_BITS["IRQ_EN"]])
                    with m.Case(REGISTERS["STATUS"] >> 2):
                        with m.If(w_strb[0]):
                            m.d.comb += w1c.eq(w_data[STATUS_BITS["IRQ"]:STATUS_BITS["BUS_ERROR"] + 1])
                    with m.Case(REGISTERS["TARGET"] >> 2):
                        with m.If(locked):
                            m.d.comb += wr_refused.eq(1)
                        with m.Else():
                            m.d.sync += target.eq(merged(target, 16, False))
                    for k, cfg in enumerate(cfgs):
                        raw = Value.cast(cfg)
                        for f in regs.config_fields:
                            with m.Case(regs.config_address(k, f["name"]) >> 2):
                                with m.If(locked):
                                    m.d.comb += wr_refused.eq(1)
                                with m.Else():
                                    sl = raw[f["offset"]:f["offset"] + f["width"]]
                                    m.d.sync += sl.eq(merged(sl, f["width"], f["signed"]))
                    with m.Default():                       # read-only or unmapped
                        m.d.comb += wr_bus_err.eq(1)

        # -- read channel ------------------------------------------------------------------
        rd_addr = Signal(a)
        rvalid = self.s_axi_rvalid
        sh = regs.rm_stride.bit_length() - 1                # record index starts at bit sh
        rb = len(sysm.r_addr)
        with m.FSM(name="read"):
            with m.State("IDLE"):
                m.d.comb += [self.s_axi_arready.eq(1),
                             sysm.r_addr.eq(self.s_axi_araddr[sh:sh + rb])]
                with m.If(self.s_axi_arvalid):
                    m.d.sync += rd_addr.eq(self.s_axi_araddr)
                    m.next = "DATA"
            with m.State("DATA"):                           # the roadmap port's data is here
                m.d.comb += sysm.r_addr.eq(rd_addr[sh:sh + rb])
                rdata = Signal(32)
                rd_err = Signal()
                with m.If(rd_addr[a - 1]):
                    index = rd_addr[sh:a - 1]
                    rec = Value.cast(sysm.r_data)
                    with m.If(index >= regs.depth):
                        m.d.comb += rd_err.eq(1)
                    with m.Else():
                        with m.Switch(rd_addr[2:sh]):
                            for f in regs.record_fields:
                                with m.Case(f["word"]):
                                    v = rec[f["offset"]:f["offset"] + f["width"]]
                                    m.d.comb += rdata.eq(v.as_signed() if f["signed"] else v)
                            with m.Default():
                                m.d.comb += rd_err.eq(1)
                with m.Else():
                    with m.Switch(rd_addr[2:a - 1]):
                        for off, value in ro_words.items():
                            with m.Case(off >> 2):
                                m.d.comb += rdata.eq(value)
                        with m.Case(REGISTERS["CONTROL"] >> 2):
                            m.d.comb += rdata[CONTROL_BITS["IRQ_EN"]].eq(irq_en)
                        with m.Case(REGISTERS["STATUS"] >> 2):
                            m.d.comb += rdata.eq(status)
                        with m.Case(REGISTERS["TARGET"] >> 2):
                            m.d.comb += rdata.eq(target)
                        with m.Case(REGISTERS["COUNT"] >> 2):
                            m.d.comb += rdata.eq(sysm.count)
                        with m.Case(REGISTERS["CYCLES_LO"] >> 2):
                            m.d.comb += rdata.eq(cycles[:32])
                            m.d.sync += cycles_hi.eq(cycles[32:])
                        with m.Case(REGISTERS["CYCLES_HI"] >> 2):
                            m.d.comb += rdata.eq(cycles_hi)
                        for k, cfg in enumerate(cfgs):
                            raw = Value.cast(cfg)
                            for f in regs.config_fields:
                                with m.Case(regs.config_address(k, f["name"]) >> 2):
                                    v = raw[f["offset"]:f["offset"] + f["width"]]
                                    m.d.comb += rdata.eq(v.as_signed() if f["signed"] else v)
                        with m.Default():
                            m.d.comb += rd_err.eq(1)
                m.d.comb += rd_bus_err.eq(rd_err)
                m.d.sync += [self.s_axi_rdata.eq(Mux(rd_err, 0, rdata)),
                             self.s_axi_rresp.eq(Mux(rd_err, SLVERR, OKAY)), rvalid.eq(1)]
                m.next = "RESP"
            with m.State("RESP"):
                m.d.comb += sysm.r_addr.eq(rd_addr[sh:sh + rb])
                with m.If(self.s_axi_rready):
                    m.d.sync += rvalid.eq(0)
                    m.next = "IDLE"
        return m
