"""Amaranth platform for the Digilent/Avnet ZedBoard (Zynq-7000 XC7Z020-CLG484-1).

amaranth-boards 0.0.21 has no ZedBoard, so it is defined here in the style of
``amaranth_boards/arty_a7.py`` / ``ebaz4205.py``.  (amaranth 0.5 no longer has a
separate ``Xilinx7SeriesPlatform``: 7-series parts go through
``amaranth.vendor.XilinxPlatform``, which finds the family from ``device``.)

Where the pins come from
------------------------
Every ``PACKAGE_PIN`` below comes from the ZedBoard master constraints file
Digilent publishes:

* **Primary source:** ``Zedboard-Master.xdc`` in the GitHub repository
  ``Digilent/digilent-xdc`` (commit 8f6665ba784023e05b8fb45354a6d392f68a9498),
  https://github.com/Digilent/digilent-xdc/blob/master/Zedboard-Master.xdc .
  It is Avnet's "ZedBoard Rev C.1 / Rev D" master UCF/XDC ("Created With Avnet
  UCF Generator V0.4.0, 30 June 2012"). Its revision notes run up to
  "6 June 2016: corrected signal name for package pin N19", so this is the
  file also distributed as ``zedboard_master_XDC_RevC_D_v3.xdc``; it includes
  the 17 April 2014 fix that moved SW7 to M15.
* Same file, named ``zedboard_master_XDC_RevC_D_v3.xdc``, in Digilent's own
  ``Digilent/ZedBoard-FMC-Pcam-Adapter-DEMO`` (``hw/src/constraints/`` and
  ``zed/src/constraints/``): pin for pin the same for everything used here.
  That file's VGA section also sets the bit order used below
  (``vga_pRed[0]`` = "VGA-R1" = V20 ... ``vga_pRed[3]`` = "VGA-R4" = V18).
* **Second, independent source (cross-check):** LiteX,
  ``litex-hub/litex-boards``, ``litex_boards/platforms/digilent_zedboard.py``
  (commit 059563245de64191ef709303964e152628a2ac21). Every package pin here
  (GCLK, LD0-LD7, SW0-SW7, BTNC/D/L/R/U, OLED, JA-JD) is the same there.

Where the sources disagree
--------------------------
1. **IOSTANDARD of the VADJ banks.** The Digilent XDC says bank 13 and bank 33
   are fixed at 3.3 V (``LVCMOS33``). Banks 34 and 35 run from VADJ, which the
   J18 jumper sets to 1.8 V, 2.5 V or 3.3 V. The XDC expects 1.8 V
   ("Set the bank voltage for IO Bank 34/35 to 1.8V by default",
   ``LVCMOS18``). LiteX uses ``LVCMOS25`` for the buttons (bank 34) but
   ``LVCMOS18`` for the switches (bank 35). That cannot both be right, since
   one jumper powers both banks. This module follows the Digilent XDC: by
   default ``LVCMOS18`` on banks 34/35. Pass ``vadj="2.5"`` or ``vadj="3.3"``
   if your J18 is set differently.
2. **Pmod JC/JD pin order.** The XDC gives only the net names (``JC1_P``,
   ``JC1_N``, ...), not which header pin each one is on. LiteX lists them N
   first (``pmodc`` = "AB6 AB7 ..."), which looks like the XDC's alphabetical
   listing order. Analog Devices' ``analogdevicesinc/hdl``
   ``projects/cftl_std/zed/system_constr.xdc`` wires a Pmod SPI chip select
   (Pmod pin 1) to AB7 = ``JC1_P`` and MOSI (pin 2) to AB6 = ``JC1_N``, which
   fits Digilent's usual convention (pin 1 = ``x1_P``, pin 2 = ``x1_N``,
   pin 3 = ``x2_P``, ..., pin 10 = ``x4_N``). This module uses P first. Check
   against the ZedBoard schematic before relying on a JC/JD pin's exact
   position.

Board summary (bank: VCCO, IOSTANDARD used here)
------------------------------------------------
* GCLK 100 MHz oscillator: Y9 (bank 13, 3.3 V, LVCMOS33) -> ``clk100``
* LD0..LD7: T22 T21 U22 U21 V22 W22 U19 U14 (bank 33, 3.3 V, LVCMOS33)
  -> ``led`` 0..7
* SW0..SW7: F22 G22 H22 F21 H19 H18 H17 M15 (bank 35, VADJ) -> ``switch`` 0..7
* BTNC P16, BTND R16, BTNL N15, BTNR R18, BTNU T18 (bank 34, VADJ)
  -> ``button_center/down/left/right/up``
* OLED (bank 13, LVCMOS33): DC U10, RES U9, SCLK AB12, SDIN AA12, VBAT U11,
  VDD U12 -> ``oled``. These are the raw net levels: the XDC does not give the
  polarity of RES/VBAT/VDD, so none is inverted here. (LiteX treats all three
  as active low.)
* VGA (bank 33, LVCMOS33): R1..R4 V20 U20 V19 V18, G1..G4 AB22 AA22 AB21 AA21,
  B1..B4 Y21 Y20 AB20 AB19, HS AA19, VS Y19 -> ``vga``
* Pmod JA (bank 13): 1-4 Y11 AA11 Y10 AA9, 7-10 AB11 AB10 AB9 AA8
* Pmod JB (bank 13): 1-4 W12 W11 V10 W8, 7-10 V12 W10 V9 V8
* Pmod JC (bank 13): 1-4 AB7 AB6 Y4 AA4, 7-10 R6 T6 T4 U4   (JCn_P, JCn_N)
* Pmod JD (bank 13): 1-4 V7 W7 V5 V4, 7-10 W6 W5 U6 U5      (JDn_P, JDn_N)

The Pmods are ``Connector("pmod", n, ...)`` in amaranth-boards' 12-entry form
(pins 5/6 = GND, 11/12 = VCC shown as ``-``). Bank 13 is 3.3 V, so give
resources on them ``Attrs(IOSTANDARD="LVCMOS33")``.
"""

from amaranth.build import Attrs, Clock, Connector, Pins, Resource, Subsignal
from amaranth.vendor import XilinxPlatform
from amaranth_boards.resources import (
    LEDResources,
    SwitchResources,
    VGAResource,
)

__all__ = ["ZedBoardPlatform", "ZEDBOARD_PART", "VADJ_IOSTANDARDS"]


#: Full Vivado part name (device + package + speed grade).
ZEDBOARD_PART = "xc7z020clg484-1"

#: The J18 (VADJ) settings the master XDC allows for banks 34/35, and their IOSTANDARDs.
VADJ_IOSTANDARDS = {
    "1.8": "LVCMOS18",  # master XDC default
    "2.5": "LVCMOS25",
    "3.3": "LVCMOS33",
}


def _resources(vadj_iostandard):
    bank13 = Attrs(IOSTANDARD="LVCMOS33")  # fixed 3.3 V on ZedBoard
    bank33 = Attrs(IOSTANDARD="LVCMOS33")  # fixed 3.3 V on ZedBoard
    vadj = Attrs(IOSTANDARD=vadj_iostandard)  # banks 34/35, set by J18

    return [
        # "Clock Source - Bank 13": GCLK, 100 MHz oscillator.
        Resource("clk100", 0, Pins("Y9", dir="i"), Clock(100e6), bank13),
        # "User LEDs - Bank 33": LD0..LD7.
        *LEDResources(pins="T22 T21 U22 U21 V22 W22 U19 U14", attrs=bank33),
        # "User DIP Switches - Bank 35": SW0..SW7.
        *SwitchResources(pins="F22 G22 H22 F21 H19 H18 H17 M15", attrs=vadj),
        # "User Push Buttons - Bank 34".
        Resource("button_center", 0, Pins("P16", dir="i"), vadj),  # BTNC
        Resource("button_down", 0, Pins("R16", dir="i"), vadj),  # BTND
        Resource("button_left", 0, Pins("N15", dir="i"), vadj),  # BTNL
        Resource("button_right", 0, Pins("R18", dir="i"), vadj),  # BTNR
        Resource("button_up", 0, Pins("T18", dir="i"), vadj),  # BTNU
        # "OLED Display - Bank 13" (raw net levels, see module docstring).
        Resource(
            "oled",
            0,
            Subsignal("dc", Pins("U10", dir="o")),  # OLED-DC
            Subsignal("res", Pins("U9", dir="o")),  # OLED-RES
            Subsignal("sclk", Pins("AB12", dir="o")),  # OLED-SCLK
            Subsignal("sdin", Pins("AA12", dir="o")),  # OLED-SDIN
            Subsignal("vbat", Pins("U11", dir="o")),  # OLED-VBAT
            Subsignal("vdd", Pins("U12", dir="o")),  # OLED-VDD
            bank13,
        ),
        # "VGA Output - Bank 33": bit 0 = VGA-x1 (as in Digilent's Pcam demo XDC).
        VGAResource(
            0,
            r="V20 U20 V19 V18",
            g="AB22 AA22 AB21 AA21",
            b="Y21 Y20 AB20 AB19",
            hs="AA19",
            vs="Y19",
            attrs=bank33,
        ),
    ]


class ZedBoardPlatform(XilinxPlatform):
    """Digilent ZedBoard (Rev C.1 / Rev D), XC7Z020-CLG484-1.

    Parameters
    ----------
    toolchain : str
        ``"Vivado"`` by default (passed on to :class:`XilinxPlatform`).
    vadj : str
        J18 (VADJ) setting for banks 34/35, which hold the push buttons and
        slide switches: ``"1.8"`` (the master XDC default), ``"2.5"`` or ``"3.3"``.
    """

    device = "xc7z020"
    package = "clg484"
    speed = "1"
    default_clk = "clk100"
    resources = _resources(VADJ_IOSTANDARDS["1.8"])
    connectors = [
        Connector("pmod", 0, "Y11 AA11 Y10 AA9 - - AB11 AB10 AB9 AA8 - -"),  # JA
        Connector("pmod", 1, "W12 W11  V10 W8  - - V12  W10  V9  V8  - -"),  # JB
        Connector("pmod", 2, "AB7 AB6  Y4  AA4 - - R6   T6   T4  U4  - -"),  # JC
        Connector("pmod", 3, "V7  W7   V5  V4  - - W6   W5   U6  U5  - -"),  # JD
    ]

    def __init__(self, *, toolchain="Vivado", vadj="1.8"):
        vadj = str(vadj)
        if vadj not in VADJ_IOSTANDARDS:
            raise ValueError(
                f"vadj must be one of {sorted(VADJ_IOSTANDARDS)} (ZedBoard J18 settings), "
                f"not {vadj!r}"
            )
        self.vadj = vadj
        if vadj != "1.8":
            # Shadow the class-level list before Platform.__init__ registers resources.
            self.resources = _resources(VADJ_IOSTANDARDS[vadj])
        super().__init__(toolchain=toolchain)

    @property
    def part(self):
        """Full part name for Tcl/XDC use, e.g. ``create_project -part``: ``"xc7z020clg484-1"``.

        This is the same string amaranth puts in the generated Vivado script
        (``XilinxPlatform._part`` = device + package + ``-`` + speed for 7-series).
        """
        return self._part
