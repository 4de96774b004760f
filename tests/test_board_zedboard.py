"""Smoke tests for ZedBoardPlatform of boards/zedboard.py, installed as hybrid_rrt.boards (no
Vivado needed: do_build=False).

The expected pins below were copied by hand from Digilent's ZedBoard master XDC
(Digilent/digilent-xdc, Zedboard-Master.xdc, commit 8f6665ba784023e05b8fb45354a6d392f68a9498,
the Avnet "Rev C.1 / Rev D" master file). They are deliberately NOT imported from the
module under test, so a typo in either place makes a test fail.
"""

import re
from pathlib import Path

import pytest
from amaranth import Elaboratable, Module, Signal
from amaranth.build import Attrs, Pins, Resource
from amaranth.lib import io

from conftest import REPO
from hybrid_rrt.boards.zedboard import ZedBoardPlatform


# ---- Independent table, from Zedboard-Master.xdc ----------------------------------------
XDC_GCLK = "Y9"  # "GCLK", bank 13
XDC_LD = ["T22", "T21", "U22", "U21", "V22", "W22", "U19", "U14"]  # "LD0".."LD7", bank 33
XDC_SW = ["F22", "G22", "H22", "F21", "H19", "H18", "H17", "M15"]  # "SW0".."SW7", bank 35
XDC_BTN = {
    "center": "P16",
    "down": "R16",
    "left": "N15",  # BTNC/D/L/R/U, bank 34
    "right": "R18",
    "up": "T18",
}
XDC_OLED = {
    "dc": "U10",
    "res": "U9",
    "sclk": "AB12",  # "OLED-*", bank 13
    "sdin": "AA12",
    "vbat": "U11",
    "vdd": "U12",
}
XDC_VGA = {
    "r": ["V20", "U20", "V19", "V18"],  # "VGA-R1".."R4", bank 33
    "g": ["AB22", "AA22", "AB21", "AA21"],
    "b": ["Y21", "Y20", "AB20", "AB19"],
    "hs": ["AA19"],
    "vs": ["Y19"],
}
# Pmod header pins 1 2 3 4 7 8 9 10 (JA/JB: "JA1".."JA10"; JC/JD: x1_P x1_N x2_P x2_N ...).
XDC_PMOD = {
    0: ["Y11", "AA11", "Y10", "AA9", "AB11", "AB10", "AB9", "AA8"],  # JA
    1: ["W12", "W11", "V10", "W8", "V12", "W10", "V9", "V8"],  # JB
    2: ["AB7", "AB6", "Y4", "AA4", "R6", "T6", "T4", "U4"],  # JC
    3: ["V7", "W7", "V5", "V4", "W6", "W5", "U6", "U5"],  # JD
}
# Bank voltages per the XDC's IOSTANDARD section: 13 and 33 fixed 3.3 V; 34/35 = VADJ
# (1.8 V default).
FIXED_IOSTD = "LVCMOS33"
VADJ_DEFAULT_IOSTD = "LVCMOS18"


# ---- Helpers --------------------------------------------------------------------------


class Blinky(Elaboratable):
    """LED0 blinks from the default clock; SW0 drives LED1."""

    def elaborate(self, platform):
        m = Module()
        m.submodules.led0 = led0 = io.Buffer("o", platform.request("led", 0, dir="-"))
        m.submodules.led1 = led1 = io.Buffer("o", platform.request("led", 1, dir="-"))
        m.submodules.sw0 = sw0 = io.Buffer("i", platform.request("switch", 0, dir="-"))
        counter = Signal(27)
        m.d.sync += counter.eq(counter + 1)
        m.d.comb += [
            led0.o.eq(counter[-1]),
            led1.o.eq(sw0.i),
        ]
        return m


class AllUserIO(Elaboratable):
    """Requests every on-board user I/O resource plus one resource per Pmod connector."""

    def elaborate(self, platform):
        m = Module()
        counter = Signal(8)
        m.d.sync += counter.eq(counter + 1)
        outputs, inputs = [], []
        for i in range(8):
            outputs.append(platform.request("led", i, dir="-"))
            inputs.append(platform.request("switch", i, dir="-"))
        for name in XDC_BTN:
            inputs.append(platform.request(f"button_{name}", 0, dir="-"))
        oled = platform.request("oled", 0, dir="-")
        outputs += [getattr(oled, name) for name in XDC_OLED]
        vga = platform.request("vga", 0, dir="-")
        outputs += [getattr(vga, name) for name in XDC_VGA]
        for n in XDC_PMOD:
            outputs.append(platform.request(f"test_pmod{n}", 0, dir="-"))
        for k, port in enumerate(outputs):
            m.submodules[f"out{k}"] = buf = io.Buffer("o", port)
            m.d.comb += buf.o.eq(counter)
        for k, port in enumerate(inputs):
            m.submodules[f"in{k}"] = io.Buffer("i", port)
        return m


def _add_pmod_test_resources(platform):
    platform.add_resources(
        [
            Resource(
                f"test_pmod{n}",
                0,
                Pins("1 2 3 4 7 8 9 10", dir="o", conn=("pmod", n)),
                Attrs(IOSTANDARD="LVCMOS33"),
            )
            for n in XDC_PMOD
        ]
    )


_LOC_RE = re.compile(r'^set_property LOC (\S+) \[get_ports "(.+)"\]$')
_ATTR_RE = re.compile(r'^set_property (\w+) "([^"]*)" \[get_ports "(.+)"\]$')
_CLOCK_RE = re.compile(r'^create_clock -name (\S+) -period (\S+) \[get_nets "(.+)"\]$')


def _unquote(name):
    # amaranth's tcl_quote escapes '[', '$' and '\' with a backslash.
    return re.sub(r"\\(.)", r"\1", name)


def parse_xdc(text):
    """Return ({port: {"LOC": pin, <attr>: value}}, [(clock_name, period_ns, net)])."""
    ports, clocks = {}, []
    for line in text.splitlines():
        line = line.strip()
        if m := _LOC_RE.match(line):
            ports.setdefault(_unquote(m[2]), {})["LOC"] = m[1]
        elif m := _ATTR_RE.match(line):
            ports.setdefault(_unquote(m[3]), {})[m[1]] = m[2]
        elif m := _CLOCK_RE.match(line):
            clocks.append((m[1], float(m[2]), _unquote(m[3])))
    return ports, clocks


def _build(top, platform=None, name="top"):
    platform = platform or ZedBoardPlatform()
    plan = platform.build(top, name=name, do_build=False)
    return platform, plan, parse_xdc(plan.files[f"{name}.xdc"])


def _check_port(ports, port, pin, iostd):
    assert port in ports, f"{port} missing from XDC; have {sorted(ports)}"
    assert ports[port]["LOC"] == pin, f"{port}: LOC {ports[port]['LOC']} != XDC {pin}"
    assert ports[port].get("IOSTANDARD") == iostd, f"{port}: {ports[port]} want {iostd}"


# ---- Tests ----------------------------------------------------------------------------


def test_import_from_package_root():
    import hybrid_rrt.boards as boards

    assert boards.ZedBoardPlatform is ZedBoardPlatform


def test_the_installed_platform_is_the_design_card():
    """hybrid_rrt.boards is boards/ at the repository root, shipped (pyproject's package-dir)."""
    import hybrid_rrt.boards.zedboard as module
    from hybrid_rrt.zedboard.platform import ps_platform, zedboard_platform_class

    assert Path(module.__file__).read_bytes() == (REPO / "boards" / "zedboard.py").read_bytes()
    assert zedboard_platform_class() is ZedBoardPlatform
    assert isinstance(ps_platform(), ZedBoardPlatform)


def test_part_and_toolchain():
    platform = ZedBoardPlatform()
    assert platform.toolchain == "Vivado"
    assert (platform.device, platform.package, platform.speed) == ("xc7z020", "clg484", "1")
    assert platform.part == "xc7z020clg484-1"
    assert platform.default_clk == "clk100"


def test_blinky_plan():
    _, plan, (ports, clocks) = _build(Blinky())
    xdc = plan.files["top.xdc"]
    tcl = plan.files["top.tcl"]

    # Clock: GCLK on Y9, 3.3 V bank 13, constrained to 100 MHz.
    assert 'set_property LOC Y9 [get_ports "clk100_0__io"]' in xdc
    assert 'set_property IOSTANDARD "LVCMOS33" [get_ports "clk100_0__io"]' in xdc
    _check_port(ports, "clk100_0__io", XDC_GCLK, FIXED_IOSTD)
    assert len(clocks) == 1
    clk_name, period, net = clocks[0]
    assert net == "clk100_0__io"
    assert period == pytest.approx(10.0)

    # LEDs and the switch.
    _check_port(ports, "led_0__io", XDC_LD[0], FIXED_IOSTD)
    _check_port(ports, "led_1__io", XDC_LD[1], FIXED_IOSTD)
    _check_port(ports, "switch_0__io", XDC_SW[0], VADJ_DEFAULT_IOSTD)
    assert len(ports) == 4, sorted(ports)  # clk, led0, led1, sw0 and nothing else

    # The Tcl script creates the project for the right part.
    assert "create_project -force -name top -part xc7z020clg484-1" in tcl

    # The design is really there.
    assert "module top" in plan.files["top.v"]


def test_all_user_io_pins_match_master_xdc():
    platform = ZedBoardPlatform()
    _add_pmod_test_resources(platform)
    _, _, (ports, _) = _build(AllUserIO(), platform)

    for i, pin in enumerate(XDC_LD):
        _check_port(ports, f"led_{i}__io", pin, FIXED_IOSTD)
    for i, pin in enumerate(XDC_SW):
        _check_port(ports, f"switch_{i}__io", pin, VADJ_DEFAULT_IOSTD)
    for name, pin in XDC_BTN.items():
        _check_port(ports, f"button_{name}_0__io", pin, VADJ_DEFAULT_IOSTD)
    for name, pin in XDC_OLED.items():
        _check_port(ports, f"oled_0__{name}__io", pin, FIXED_IOSTD)
    for name, pins in XDC_VGA.items():
        if len(pins) == 1:
            _check_port(ports, f"vga_0__{name}__io", pins[0], FIXED_IOSTD)
        else:
            for bit, pin in enumerate(pins):
                _check_port(ports, f"vga_0__{name}__io[{bit}]", pin, FIXED_IOSTD)
    for n, pins in XDC_PMOD.items():
        for bit, pin in enumerate(pins):
            _check_port(ports, f"test_pmod{n}_0__io[{bit}]", pin, "LVCMOS33")

    # No pin used twice.
    locs = [p["LOC"] for p in ports.values()]
    assert len(locs) == len(set(locs))


def test_pmod_connector_shape():
    platform = ZedBoardPlatform()
    for n, pins in XDC_PMOD.items():
        conn = platform.connectors["pmod", n]
        mapping = dict(conn.mapping)
        assert set(mapping) == {"1", "2", "3", "4", "7", "8", "9", "10"}  # 5/6/11/12 = GND/VCC
        assert [mapping[k] for k in ("1", "2", "3", "4", "7", "8", "9", "10")] == pins


@pytest.mark.parametrize(
    "vadj, iostd", [("1.8", "LVCMOS18"), ("2.5", "LVCMOS25"), ("3.3", "LVCMOS33")]
)
def test_vadj_selects_bank_34_35_iostandard(vadj, iostd):
    _, _, (ports, _) = _build(Blinky(), ZedBoardPlatform(vadj=vadj))
    _check_port(ports, "switch_0__io", XDC_SW[0], iostd)  # bank 35 follows VADJ
    _check_port(ports, "led_0__io", XDC_LD[0], FIXED_IOSTD)  # bank 33 does not
    _check_port(ports, "clk100_0__io", XDC_GCLK, FIXED_IOSTD)  # bank 13 does not


def test_vadj_does_not_leak_between_instances():
    ZedBoardPlatform(vadj="3.3")
    _, _, (ports, _) = _build(Blinky(), ZedBoardPlatform())
    _check_port(ports, "switch_0__io", XDC_SW[0], VADJ_DEFAULT_IOSTD)


def test_bad_vadj_rejected():
    with pytest.raises(ValueError):
        ZedBoardPlatform(vadj="5.0")
