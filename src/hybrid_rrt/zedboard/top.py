"""The ZedBoard top level: the Zynq block design, the accelerator, LEDs and the start button.

Both big parts are black boxes here, so this module's Verilog (``zedboard_top.v``) is small:

* ``system_wrapper``: the Vivado block design ``system`` (``system_bd.tcl``; ``make_wrapper``
  writes the module). Its DDR and FIXED_IO ports go straight to top-level ports (the PS's own
  pins, placed by the ``processing_system7`` IP); it gives ``FCLK_CLK0`` (100 MHz),
  ``peripheral_reset`` (from a ``proc_sys_reset``, synchronous to FCLK_CLK0) and the
  AXI4-Lite master ``M_AXI_*`` (M_AXI_GP0 through an AXI interconnect), and takes ``IRQ_F2P``.
* ``rrt_axi``: the accelerator, :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` (``rrt_axi.v``),
  clocked by FCLK_CLK0, reset by ``peripheral_reset``; its ``irq`` drives IRQ_F2P[0].

Board I/O (pins from ``boards/zedboard.py``):

=========  =================================================================================
LD0        BUSY (a run is in progress)
LD1        DONE (the last run reached the target, or every core was full)
LD2        INCOMPLETE (the last run ended with every core full before the target)
LD3        the interrupt line (STATUS.IRQ and CONTROL.IRQ_EN)
LD4        an error flag (STATUS.REFUSED or STATUS.BUS_ERROR)
LD5        FCLK_CLK0 heartbeat (the PS has configured the fabric clock: ~0.75 Hz)
LD6        the accelerator is held in reset (``peripheral_reset``)
LD7        GCLK heartbeat (the 100 MHz board oscillator, Y9: the bitstream is loaded)
BTNC       starts a run (``ext_start``): synchronised, debounced (2**20 cycles, about 10 ms),
           one pulse per press. After power-on the configuration registers hold the built-in
           configuration, so BTNC runs it with no software at all.
=========  =================================================================================
"""

from amaranth import (
    ClockDomain,
    ClockSignal,
    Const,
    Elaboratable,
    Instance,
    Module,
    ResetSignal,
    Signal,
)
from amaranth.hdl import IOPort
from amaranth.lib import io
from amaranth.lib.cdc import FFSynchronizer

from ..checks import check_int

__all__ = [
    "ZedboardTop",
    "PS_PORTS",
    "AXI_MASTER_OUT",
    "AXI_MASTER_IN",
    "TOP_NAME",
    "ACCELERATOR_NAME",
    "BD_WRAPPER_NAME",
    "LEDS",
]

TOP_NAME = "zedboard_top"
ACCELERATOR_NAME = "rrt_axi"
BD_WRAPPER_NAME = "system_wrapper"

#: The PS pins of the block design wrapper (``make_external "FIXED_IO, DDR"``): name, width.
PS_PORTS = (
    ("DDR_addr", 15),
    ("DDR_ba", 3),
    ("DDR_cas_n", 1),
    ("DDR_ck_n", 1),
    ("DDR_ck_p", 1),
    ("DDR_cke", 1),
    ("DDR_cs_n", 1),
    ("DDR_dm", 4),
    ("DDR_dq", 32),
    ("DDR_dqs_n", 4),
    ("DDR_dqs_p", 4),
    ("DDR_odt", 1),
    ("DDR_ras_n", 1),
    ("DDR_reset_n", 1),
    ("DDR_we_n", 1),
    ("FIXED_IO_ddr_vrn", 1),
    ("FIXED_IO_ddr_vrp", 1),
    ("FIXED_IO_mio", 54),
    ("FIXED_IO_ps_clk", 1),
    ("FIXED_IO_ps_porb", 1),
    ("FIXED_IO_ps_srstb", 1),
)
#: The wrapper's AXI4-Lite master (interface port ``M_AXI``): signals it drives, and reads.
AXI_MASTER_OUT = (
    ("awaddr", 32),
    ("awvalid", 1),
    ("wdata", 32),
    ("wstrb", 4),
    ("wvalid", 1),
    ("bready", 1),
    ("araddr", 32),
    ("arvalid", 1),
    ("rready", 1),
)
AXI_MASTER_IN = (
    ("awready", 1),
    ("wready", 1),
    ("bresp", 2),
    ("bvalid", 1),
    ("arready", 1),
    ("rdata", 32),
    ("rresp", 2),
    ("rvalid", 1),
)
#: What each LED shows (LD0 .. LD7).
LEDS = ("busy", "done", "incomplete", "irq", "error", "fclk heartbeat", "reset", "gclk heartbeat")


class ZedboardTop(Elaboratable):
    """The top level of the ZedBoard design (see the module docstring).

    Parameters
    ----------
    addr_bits : int
        The accelerator's AXI address width (``RegisterMap.addr_bits``): the low bits of the
        32-bit ``M_AXI`` addresses (the interconnect only forwards the slave's aperture).
    debounce_bits : int
        The button must be stable for ``2**debounce_bits`` cycles.
    heartbeat_bits : int
        LD5/LD7 show bit ``heartbeat_bits - 1`` of a free-running counter.
    """

    def __init__(self, addr_bits, *, debounce_bits=20, heartbeat_bits=27):
        self.addr_bits = check_int(addr_bits, "Address bits", lo=12, hi=32)
        self.debounce_bits = check_int(debounce_bits, "Debounce bits", lo=1, hi=32)
        self.heartbeat_bits = check_int(heartbeat_bits, "Heartbeat bits", lo=1, hi=64)

    def elaborate(self, platform):
        m = Module()
        fclk = Signal()
        periph_reset = Signal()
        irq = Signal()
        axi = {
            name: Signal(width, name=f"axi_{name}")
            for name, width in AXI_MASTER_OUT + AXI_MASTER_IN
        }
        ps = {f"io_{name}": IOPort(width, name=name) for name, width in PS_PORTS}
        ps.update({f"o_M_AXI_{name}": axi[name] for name, _ in AXI_MASTER_OUT})
        ps.update({f"i_M_AXI_{name}": axi[name] for name, _ in AXI_MASTER_IN})
        m.submodules.ps = Instance(
            BD_WRAPPER_NAME, o_FCLK_CLK0=fclk, o_peripheral_reset=periph_reset, i_IRQ_F2P=irq, **ps
        )

        m.domains.sync = ClockDomain("sync")
        m.d.comb += [ClockSignal("sync").eq(fclk), ResetSignal("sync").eq(periph_reset)]

        # the start button: synchronised, debounced, one pulse per press
        m.submodules.btn = btn = io.Buffer("i", platform.request("button_center", 0, dir="-"))
        btn_sync = Signal()
        m.submodules.btn_sync = FFSynchronizer(btn.i, btn_sync)
        stable = Signal()
        bounce = Signal(self.debounce_bits)
        ext_start = Signal()
        m.d.sync += ext_start.eq(0)
        with m.If(btn_sync == stable):
            m.d.sync += bounce.eq(0)
        with m.Elif(bounce == (1 << self.debounce_bits) - 1):
            m.d.sync += [stable.eq(btn_sync), bounce.eq(0), ext_start.eq(btn_sync)]
        with m.Else():
            m.d.sync += bounce.eq(bounce + 1)

        busy, done, incomplete, irq_out, error = (
            Signal(name=n) for n in ("busy", "done", "incomplete", "irq_out", "error")
        )
        a = self.addr_bits
        m.submodules.rrt = Instance(
            ACCELERATOR_NAME,
            i_clk=ClockSignal("sync"),
            i_rst=ResetSignal("sync"),
            i_s_axi_awaddr=axi["awaddr"][:a],
            i_s_axi_awprot=Const(0, 3),
            i_s_axi_awvalid=axi["awvalid"],
            o_s_axi_awready=axi["awready"],
            i_s_axi_wdata=axi["wdata"],
            i_s_axi_wstrb=axi["wstrb"],
            i_s_axi_wvalid=axi["wvalid"],
            o_s_axi_wready=axi["wready"],
            o_s_axi_bresp=axi["bresp"],
            o_s_axi_bvalid=axi["bvalid"],
            i_s_axi_bready=axi["bready"],
            i_s_axi_araddr=axi["araddr"][:a],
            i_s_axi_arprot=Const(0, 3),
            i_s_axi_arvalid=axi["arvalid"],
            o_s_axi_arready=axi["arready"],
            o_s_axi_rdata=axi["rdata"],
            o_s_axi_rresp=axi["rresp"],
            o_s_axi_rvalid=axi["rvalid"],
            i_s_axi_rready=axi["rready"],
            o_irq=irq_out,
            i_ext_start=ext_start,
            o_busy=busy,
            o_done=done,
            o_incomplete=incomplete,
            o_error=error,
        )
        m.d.comb += irq.eq(irq_out)

        # heartbeats: the fabric clock from the PS, and the board's own oscillator
        fclk_beat = Signal(self.heartbeat_bits)
        m.d.sync += fclk_beat.eq(fclk_beat + 1)
        m.submodules.clk100 = clk100 = io.Buffer("i", platform.request("clk100", 0, dir="-"))
        m.domains.gclk = ClockDomain("gclk", reset_less=True)
        m.d.comb += ClockSignal("gclk").eq(clk100.i)
        gclk_beat = Signal(self.heartbeat_bits)
        m.d.gclk += gclk_beat.eq(gclk_beat + 1)

        shown = (busy, done, incomplete, irq_out, error, fclk_beat[-1], periph_reset, gclk_beat[-1])
        for k, value in enumerate(shown):
            m.submodules[f"led{k}"] = led = io.Buffer("o", platform.request("led", k, dir="-"))
            m.d.comb += led.o.eq(value)
        return m
