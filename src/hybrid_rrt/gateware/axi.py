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
* **writes to the configuration or the map while busy** (TARGET, every CFG word and every MAP
  word, while STATUS.BUSY or in the cycle a start is taken) are refused: the register keeps its
  value, the response is SLVERR and the sticky STATUS.REFUSED is set. (On the Zynq an SLVERR is
  a bus fault for the CPU: check BUSY before configuring.) CONTROL and STATUS can always be
  written.

Map window (``map_load=True``)
------------------------------
MAP_WORDS words at MAP_BASE, write-only (reads answer SLVERR): bit j of word w is cell
``32 * w + j`` of the map in block-RAM storage order (``x + X * (y + Y * z)``, X and Y the
powers of two at or above the grid's size; 1 = blocked); WSTRB selects which bytes' cells are
written. A taken word is written into every map block RAM one cell per cycle, through the port
each shares with a core (no extra block RAM, :class:`~.mapmem.MapMemory`), so the slave takes
32 cycles per word: the write's response comes at once, but the next write (of any register) is
held until the 32 cycles are over, and START (or ``ext_start``) is ignored meanwhile, so a run
always sees a whole map. The plan's grid is the content after configuration and fixes the grid
size: any map of that shape can be loaded (``hybrid-rrt configure``).

Run control
-----------
CONTROL.START starts a run (ignored while busy, as :class:`~.system.RrtSystem` ignores it) and
so does a one-cycle pulse on ``ext_start`` (the Zedboard top's button); after a run the system
first flushes what that run left in its units and settles (:class:`~.system.RrtSystem`), so a
run started again gives the same roadmap. CONTROL.SOFT_RESET resets
the whole accelerator for one cycle (the system through a ``ResetInserter``, the cycle counter and
the interrupt): a run in progress ends, COUNT reads 0, the cores clear their trees again. It does
not touch the bus interface, the configuration registers, TARGET, IRQ_EN or the sticky error bits,
so the bus never hangs; a START in the same write as SOFT_RESET is ignored.

Interrupt (``irq``): STATUS.IRQ is set when DONE rises (the end of a run) and stays set until
software writes 1 to it, a run starts, or a soft reset; ``irq`` is STATUS.IRQ and CONTROL.IRQ_EN
(level-high, for the PS's IRQ_F2P). The cycle counter is 64 bits wide: it is cleared when a run
starts and counts every cycle the system is busy: the system's own 32-bit ``cycles`` plus the
M + 1 or M + 2 cycles its roadmap's read view takes to settle after the target, and for a run
started after a run (no soft reset between) the flush's ``settle_cycles + 1``. Reading CYCLES_LO
copies the high word into CYCLES_HI, so read LO first and then HI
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

The register map (offsets, fields, the documented table) is :mod:`.regmap`; this module
re-exports it, so ``from hybrid_rrt.gateware.axi import RegisterMap, REGISTERS, ...`` works.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, cast

from amaranth import Array, Cat, Const, Module, Mux, ResetInserter, Signal, Value
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..model.explore import ExplorationPlan
from .cordic import DEFAULT_UNROLL
from .collision_port import DEFAULT_COLLISION_SHARE
from .core import config_layout, config_value
from .regmap import (
    CFG_BASE,
    CONTROL_BITS,
    ID_VALUE,
    KINEMATICS_CODES,
    MAP_EDGE_MAX,
    OKAY,
    REGISTERS,
    SLVERR,
    STATUS_BITS,
    RegisterMap,
    layout_fields,
    register_map,
    register_table,
)
from .system import ARCHS, RrtSystem

if TYPE_CHECKING:
    from ..model.kinematics import Kinematics

__all__ = [
    "RrtAxiLite",
    "RegisterMap",
    "register_map",
    "register_table",
    "layout_fields",
    "ID_VALUE",
    "KINEMATICS_CODES",
    "REGISTERS",
    "CONTROL_BITS",
    "STATUS_BITS",
    "CFG_BASE",
    "MAP_EDGE_MAX",
    "OKAY",
    "SLVERR",
]


class RrtAxiLite(wiring.Component):
    """An :class:`~.system.RrtSystem` behind an AXI4-Lite slave (see the module docstring).

    Parameters
    ----------
    plan : ExplorationPlan
        The cores; their configurations are the registers' reset values.
    arch, m, comb_cores, depth, unroll, fifo_depth, cordic_share, collision_share :
        As :class:`~.system.RrtSystem` (``depth``: the roadmap capacity, default the sum of
        the cores' capacities).
    target : int
        TARGET's reset value (default: the roadmap depth, at most 65535).
    map_load : bool
        A map window (MAP_BASE, MAP_WORDS): the map block RAMs are written from the bus while
        idle, through the port each shares with a core (:class:`~.mapmem.MapMemory`); the plan's
        grid is their content after configuration and fixes the grid size. Default False.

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

    def __init__(
        self,
        plan: ExplorationPlan,
        *,
        arch: str,
        m: int | str | None = None,
        comb_cores: Iterable[int] | None = None,
        depth: int | None = None,
        unroll: int = DEFAULT_UNROLL,
        fifo_depth: int = 16,
        target: int | None = None,
        map_load: bool = False,
        cordic_share: int | None = None,
        collision_share: int = DEFAULT_COLLISION_SHARE,
    ) -> None:
        if not isinstance(plan, ExplorationPlan):
            raise TypeError(f"Plan must be an ExplorationPlan, not {plan!r}")
        if not isinstance(map_load, bool):
            raise TypeError(f"Map load must be a bool, not {map_load!r}")
        if map_load and max(plan.grid.storage_shape) > MAP_EDGE_MAX:
            raise ValueError(
                f"A loadable map's storage edges must be at most {MAP_EDGE_MAX}, "
                f"not {plan.grid.storage_shape!r}"
            )
        self._map_load = map_load
        if arch not in ARCHS:
            raise ValueError(f"Architecture must be one of {', '.join(ARCHS)}, not {arch!r}")
        self._system = RrtSystem(
            plan,
            arch=arch,
            m=m,
            comb_cores=comb_cores,
            depth=depth,
            unroll=unroll,
            fifo_depth=fifo_depth,
            runtime_config="all",
            map_load=map_load,
            cordic_share=cordic_share,
            collision_share=collision_share,
        )
        self._plan = plan
        self._arch = arch
        depth = self._system.depth
        if target is None:
            target = min(depth, 65535)
        self._target = check_int(target, "Target", lo=0, hi=65535)
        self._regs = RegisterMap(
            cast("Kinematics", plan.kinematics),  # ExplorationPlan types it as object
            n=plan.n,
            depth=depth,
            index_bits=self._system.index_bits,
            core_bits=self._system.core_bits,
            coord_bits=self._system.coord_bits,
            map_shape=plan.grid.storage_shape if map_load else None,
        )
        a = self._regs.addr_bits
        super().__init__(
            {
                "s_axi_awaddr": In(a),
                "s_axi_awprot": In(3),
                "s_axi_awvalid": In(1),
                "s_axi_awready": Out(1),
                "s_axi_wdata": In(32),
                "s_axi_wstrb": In(4),
                "s_axi_wvalid": In(1),
                "s_axi_wready": Out(1),
                "s_axi_bresp": Out(2),
                "s_axi_bvalid": Out(1),
                "s_axi_bready": In(1),
                "s_axi_araddr": In(a),
                "s_axi_arprot": In(3),
                "s_axi_arvalid": In(1),
                "s_axi_arready": Out(1),
                "s_axi_rdata": Out(32),
                "s_axi_rresp": Out(2),
                "s_axi_rvalid": Out(1),
                "s_axi_rready": In(1),
                "irq": Out(1),
                "ext_start": In(1),
                "busy": Out(1),
                "done": Out(1),
                "incomplete": Out(1),
                "error": Out(1),
            }
        )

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
    def map_load(self):
        return self._map_load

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
            "INFO": regs.n
            | len(regs.config_fields) << 8
            | len(regs.record_fields) << 16
            | KINEMATICS_CODES.index(regs.kinematics.name) << 24,
            "ARCH": ARCHS.index(self._arch) | len(self._system.comb_cores) << 8,
            "DEPTH": regs.depth,
            "CFG_BASE": CFG_BASE,
            "CFG_STRIDE": regs.cfg_stride,
            "RM_BASE": regs.rm_base,
            "RM_STRIDE": regs.rm_stride,
            "MAP_BASE": regs.map_base,
            "MAP_WORDS": regs.map_words,
            "MAP_SHAPE": regs.map_shape_word,
        }

    def elaborate(self, platform):
        m = Module()
        regs = self._regs
        plan = self._plan
        a = regs.addr_bits
        sysm = self._system
        soft = Signal()  # one-cycle soft reset of the accelerator
        m.submodules.system = ResetInserter(soft)(sysm)

        # -- configuration registers (reset: the plan) -------------------------------------
        layout = config_layout(plan.kinematics)
        cfgs = [
            Signal(layout, init=config_value(c), name=f"cfg{k}") for k, c in enumerate(plan.configs)
        ]
        for k, cfg in enumerate(cfgs):
            m.d.comb += sysm.config[k].eq(cfg)
        target = Signal(16, init=self._target)
        m.d.comb += sysm.target.eq(target)

        # -- run control, counters, interrupt ----------------------------------------------
        start_req = Signal()  # CONTROL.START, one cycle
        irq_en = Signal(init=1)
        irq_pending = Signal()
        refused = Signal()
        bus_error = Signal()
        cycles = Signal(64)
        cycles_hi = Signal(32)  # latched by a CYCLES_LO read
        done_q = Signal()
        sys_start = Signal()
        start_accept = Signal()
        loading = Signal()  # the map loader is writing a word's cells
        m.d.comb += [
            sys_start.eq((start_req | self.ext_start) & ~loading),
            sysm.start.eq(sys_start),
            start_accept.eq(sys_start & ~sysm.busy & ~soft),
        ]
        locked = Signal()  # configuration writes are refused
        m.d.comb += locked.eq(sysm.busy | sys_start)
        with m.If(soft | start_accept):
            m.d.sync += cycles.eq(0)
        with m.Elif(sysm.busy):
            m.d.sync += cycles.eq(cycles + 1)

        w1c = Signal(3)  # STATUS bits IRQ, REFUSED, BUS_ERROR written 1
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
        m.d.sync += [
            refused.eq((refused & ~w1c[1]) | wr_refused),
            bus_error.eq((bus_error & ~w1c[2]) | wr_bus_err | rd_bus_err),
        ]
        # STATUS.IRQ (and the line) from the cycle DONE rises, so no read sees DONE without it
        irq_now = Signal()
        m.d.comb += irq_now.eq(irq_pending | (done_rise & ~soft))
        m.d.comb += [
            self.irq.eq(irq_now & irq_en),
            self.busy.eq(sysm.busy),
            self.done.eq(sysm.done),
            self.incomplete.eq(sysm.incomplete),
            self.error.eq(refused | bus_error),
        ]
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
        m.d.comb += [
            self.s_axi_awready.eq(~aw_full & ~bvalid),
            self.s_axi_wready.eq(~w_full & ~bvalid),
        ]
        with m.If(self.s_axi_awvalid & self.s_axi_awready):
            m.d.sync += [aw_full.eq(1), aw_addr.eq(self.s_axi_awaddr)]
        with m.If(self.s_axi_wvalid & self.s_axi_wready):
            m.d.sync += [w_full.eq(1), w_data.eq(self.s_axi_wdata), w_strb.eq(self.s_axi_wstrb)]
        with m.If(bvalid & self.s_axi_bready):
            m.d.sync += bvalid.eq(0)
        mask = Cat(*(w_strb[i].replicate(8) for i in range(4)))

        def write_lanes(reg):
            """Write the register ``reg`` (at most 32 bits, at bit 0 of its word) from the
            bus, one byte lane per WSTRB bit: each lane's flip-flops take WDATA under their own
            clock enable, so a register costs no multiplexer of its own."""
            for lane in range(0, len(reg), 8):
                with m.If(w_strb[lane // 8]):
                    m.d.sync += reg[lane : lane + 8].eq(w_data[lane : lane + 8])

        fields = regs.config_fields
        stride_words = regs.cfg_stride // 4
        cfg_word_bits = (stride_words - 1).bit_length()

        def cfg_decode(word_address):
            """(hit, core, word) of a word address in the configuration window: the core and
            the field's word come from address bits (CFG_STRIDE is a power of 2), so the
            registers are decoded by core and by word, not by one comparator each."""
            hit = Signal()
            rel = Signal(len(word_address))
            m.d.comb += [
                rel.eq(word_address - (CFG_BASE >> 2)),
                hit.eq(
                    (word_address >= (CFG_BASE >> 2))
                    & (rel < plan.n * stride_words)
                    & (rel[:cfg_word_bits] < len(fields))
                ),
            ]
            return hit, rel[cfg_word_bits:], rel[:cfg_word_bits]

        # -- map loader: one word's 32 cells, one per cycle, into every map copy -----------
        map_start = Signal()  # a map word write taken this cycle
        if self._map_load:
            cells = regs.map_cells
            cell_bits = max(1, (cells - 1).bit_length())
            ld_data = Signal(32)
            ld_mask = Signal(32)
            ld_cell = Signal(cell_bits)
            ld_left = Signal(range(33))
            m.d.comb += loading.eq(ld_left != 0)
            m.d.comb += [
                sysm.map_load.addr.eq(ld_cell),
                sysm.map_load.data.eq(ld_data[0]),
                sysm.map_load.en.eq(loading & ld_mask[0]),
            ]
            with m.If(loading):
                m.d.sync += [
                    ld_data.eq(ld_data >> 1),
                    ld_mask.eq(ld_mask >> 1),
                    ld_cell.eq(ld_cell + 1),
                    ld_left.eq(ld_left - 1),
                ]
            word_bits = max(0, (regs.map_words - 1).bit_length())
            in_map = Signal()
            m.d.comb += in_map.eq(
                ~aw_addr[a - 1]
                & (aw_addr[2 : a - 1] >= (regs.map_base >> 2))
                & (aw_addr[2 : a - 1] < (regs.map_base >> 2) + regs.map_words)
            )
            valid_cells = (1 << min(cells, 32)) - 1  # a map under 32 cells: its bits only
            with m.If(map_start):
                m.d.sync += [
                    ld_data.eq(w_data),
                    ld_mask.eq(mask & valid_cells),
                    ld_cell.eq(Cat(Const(0, 5), aw_addr[2 : 2 + word_bits]) if word_bits else 0),
                    ld_left.eq(32),
                ]
        else:
            in_map = Const(0)

        wr_cfg = cfg_decode(aw_addr[2 : a - 1])
        do_write = Signal()
        m.d.comb += do_write.eq(aw_full & w_full & ~bvalid & ~loading)
        with m.If(do_write):
            m.d.sync += [
                bvalid.eq(1),
                aw_full.eq(0),
                w_full.eq(0),
                self.s_axi_bresp.eq(Mux(wr_bus_err | wr_refused, SLVERR, OKAY)),
            ]
            with m.If(aw_addr[a - 1]):  # the roadmap window: read-only
                m.d.comb += wr_bus_err.eq(1)
            with m.Elif(in_map):  # the map window: write-only
                with m.If(locked):
                    m.d.comb += wr_refused.eq(1)
                with m.Else():
                    m.d.comb += map_start.eq(1)
            with m.Elif(wr_cfg[0]):  # a core's configuration
                with m.If(locked):
                    m.d.comb += wr_refused.eq(1)
                with m.Else():
                    for k, cfg in enumerate(cfgs):
                        raw = Value.cast(cfg)
                        with m.If(wr_cfg[1] == k):
                            with m.Switch(wr_cfg[2]):
                                for f in fields:
                                    with m.Case(f["word"]):
                                        write_lanes(raw[f["offset"] : f["offset"] + f["width"]])
            with m.Else():
                with m.Switch(aw_addr[2 : a - 1]):
                    with m.Case(REGISTERS["CONTROL"] >> 2):
                        with m.If(w_strb[0]):
                            m.d.comb += [
                                ctl_start.eq(
                                    w_data[CONTROL_BITS["START"]]
                                    & ~w_data[CONTROL_BITS["SOFT_RESET"]]
                                ),
                                ctl_soft.eq(w_data[CONTROL_BITS["SOFT_RESET"]]),
                            ]
                            m.d.sync += irq_en.eq(w_data[CONTROL_BITS["IRQ_EN"]])
                    with m.Case(REGISTERS["STATUS"] >> 2):
                        with m.If(w_strb[0]):
                            m.d.comb += w1c.eq(
                                w_data[STATUS_BITS["IRQ"] : STATUS_BITS["BUS_ERROR"] + 1]
                            )
                    with m.Case(REGISTERS["TARGET"] >> 2):
                        with m.If(locked):
                            m.d.comb += wr_refused.eq(1)
                        with m.Else():
                            write_lanes(target)
                    with m.Default():  # read-only or unmapped
                        m.d.comb += wr_bus_err.eq(1)

        # -- read channel ------------------------------------------------------------------
        rd_addr = Signal(a)
        rd_cfg = cfg_decode(rd_addr[2 : a - 1])
        rvalid = self.s_axi_rvalid
        sh = regs.rm_stride.bit_length() - 1  # record index starts at bit sh
        rb = len(sysm.r_addr)
        with m.FSM(name="read"):
            with m.State("IDLE"):
                m.d.comb += [
                    self.s_axi_arready.eq(1),
                    sysm.r_addr.eq(self.s_axi_araddr[sh : sh + rb]),
                ]
                with m.If(self.s_axi_arvalid):
                    m.d.sync += rd_addr.eq(self.s_axi_araddr)
                    m.next = "DATA"
            with m.State("DATA"):  # the roadmap port's data is here
                m.d.comb += sysm.r_addr.eq(rd_addr[sh : sh + rb])
                rdata = Signal(32)
                rd_err = Signal()
                with m.If(rd_addr[a - 1]):
                    index = rd_addr[sh : a - 1]
                    rec = Value.cast(sysm.r_data)
                    with m.If(index >= regs.depth):
                        m.d.comb += rd_err.eq(1)
                    with m.Else():
                        with m.Switch(rd_addr[2:sh]):
                            for f in regs.record_fields:
                                with m.Case(f["word"]):
                                    v = rec[f["offset"] : f["offset"] + f["width"]]
                                    m.d.comb += rdata.eq(v.as_signed() if f["signed"] else v)
                            with m.Default():
                                m.d.comb += rd_err.eq(1)
                with m.Elif(rd_cfg[0]):  # a core's configuration: its fields, then the word
                    core_cfg = Array(Value.cast(c) for c in cfgs)[rd_cfg[1]]
                    with m.Switch(rd_cfg[2]):
                        for f in fields:
                            with m.Case(f["word"]):
                                v = core_cfg[f["offset"] : f["offset"] + f["width"]]
                                m.d.comb += rdata.eq(v.as_signed() if f["signed"] else v)
                with m.Else():
                    with m.Switch(rd_addr[2 : a - 1]):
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
                        with m.Default():
                            m.d.comb += rd_err.eq(1)
                m.d.comb += rd_bus_err.eq(rd_err)
                m.d.sync += [
                    self.s_axi_rdata.eq(Mux(rd_err, 0, rdata)),
                    self.s_axi_rresp.eq(Mux(rd_err, SLVERR, OKAY)),
                    rvalid.eq(1),
                ]
                m.next = "RESP"
            with m.State("RESP"):
                m.d.comb += sysm.r_addr.eq(rd_addr[sh : sh + rb])
                with m.If(self.s_axi_rready):
                    m.d.sync += rvalid.eq(0)
                    m.next = "IDLE"
        return m
