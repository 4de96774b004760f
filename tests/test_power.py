"""Power estimate, VCD switching activity, Vivado report_power parsing, efficiency."""

import math

import pytest
from vcd import VCDWriter

from hybrid_rrt.power import (
    CALIBRATION,
    COEFFICIENTS,
    PS7_DYNAMIC_W,
    STATIC_W_PL,
    STATIC_W_PS,
    activity_from_vcd,
    efficiency,
    estimate_power,
    parse_vivado_power,
    read_vivado_power,
)
from hybrid_rrt.synth import Resources


# ------------------------------------------------------------------------- coefficients


def test_coefficients_are_the_calibration_report_rows_per_unit_per_mhz():
    assert COEFFICIENTS["lut"] == pytest.approx(0.074 / 19349 / 100)
    assert COEFFICIENTS["ff"] == pytest.approx(0.004 / 15010 / 100)
    assert COEFFICIENTS["carry4"] == pytest.approx(0.007 / 2920 / 100)
    assert COEFFICIENTS["lutram"] == pytest.approx(0.003 / 1149 / 100)
    assert COEFFICIENTS["signals"] == pytest.approx(0.088 / 38428 / 100)
    assert COEFFICIENTS["clocks"] == pytest.approx(0.055 / 15010 / 100)
    assert COEFFICIENTS["bram36"] == pytest.approx(0.007 / 9 / 100)
    assert COEFFICIENTS["bram18"] == pytest.approx(COEFFICIENTS["bram36"] / 2)
    assert COEFFICIENTS["dsp"] == pytest.approx(0.038 / 58 / 100)
    assert CALIBRATION["clock_mhz"] == 100.0


def test_calibration_design_reproduces_its_report():
    # The calibration design's counts at its 100 MHz give back its reported 0.276 W dynamic.
    r = Resources(lut=19349 + 517 + 632, lutram=517 + 632, ff=15010, carry4=2920, dsp=58, bram36=9)
    e = estimate_power(r, 100e6)
    assert e["dynamic_total_w"] == pytest.approx(0.276)
    assert e["dynamic_w"]["logic"] == pytest.approx(0.074)
    assert e["dynamic_w"]["signals"] == pytest.approx(0.088)
    assert e["dynamic_w"]["clocks"] == pytest.approx(0.055)


def test_hand_computed_small_cases():
    # 1000 logic LUTs at 100 MHz and 12.5 %: LUT power plus their share of the routing.
    e = estimate_power(Resources(lut=1000), 100e6)
    assert e["dynamic_w"]["logic"] == pytest.approx(1000 * 0.074 / 19349)
    assert e["dynamic_w"]["signals"] == pytest.approx(1000 * 0.088 / 38428)
    assert e["dynamic_w"]["clocks"] == 0.0
    assert e["dynamic_total_w"] == pytest.approx(1000 * (0.074 / 19349 + 0.088 / 38428))
    assert e["static_w"] == STATIC_W_PL == 0.108
    assert e["total_w"] == pytest.approx(e["dynamic_total_w"] + 0.108)
    # 10 DSPs at 50 MHz, toggle 25 %: 10 * 6.55 uW/MHz * 50 MHz * 2
    e = estimate_power({"dsp": 10}, 50e6, toggle_rate=0.25)
    assert e["dynamic_w"]["dsp"] == pytest.approx(10 * 0.038 / 58 / 100 * 50 * 2)
    assert e["dynamic_total_w"] == pytest.approx(e["dynamic_w"]["dsp"])
    # One RAMB18 and one RAMB36 at 100 MHz, enable 25 % (half the reference 50 %)
    e = estimate_power({"bram18": 1, "bram36": 1}, 100e6, bram_enable=0.25)
    assert e["dynamic_w"]["bram"] == pytest.approx(1.5 * 0.007 / 9 * 0.5)
    # 100 flip-flops: register + clock tree + routing
    e = estimate_power({"ff": 100}, 100e6)
    assert e["dynamic_w"]["registers"] == pytest.approx(100 * 0.004 / 15010)
    assert e["dynamic_w"]["clocks"] == pytest.approx(100 * 0.055 / 15010)
    # LUT-RAM is part of lut: 10 LUTs of which 4 LUT-RAM
    e = estimate_power({"lut": 10, "lutram": 4}, 100e6)
    assert e["dynamic_w"]["logic"] == pytest.approx(6 * 0.074 / 19349)
    assert e["dynamic_w"]["lutram"] == pytest.approx(4 * 0.003 / 1149)


def test_empty_design_is_static_only():
    e = estimate_power(Resources())
    assert e["dynamic_total_w"] == 0.0
    assert e["total_w"] == STATIC_W_PL


def test_include_ps_adds_ps7_and_uses_the_running_static_figure():
    e = estimate_power(Resources(lut=100), include_ps=True)
    assert e["dynamic_w"]["ps7"] == PS7_DYNAMIC_W == 1.529
    assert e["static_w"] == STATIC_W_PS == 0.158
    pl = estimate_power(Resources(lut=100))
    assert e["total_w"] - pl["total_w"] == pytest.approx(1.529 + 0.158 - 0.108)
    assert estimate_power(Resources(), static_w=0.2)["total_w"] == 0.2


@pytest.mark.parametrize("name", ["lut", "ff", "carry4", "dsp", "bram18", "bram36", "lutram"])
def test_monotonic_in_each_resource(name):
    base = {"lut": 500, "ff": 500, "carry4": 50, "dsp": 2, "bram18": 2, "bram36": 1, "lutram": 20}
    lo = estimate_power(base)["total_w"]
    more = dict(base, **{name: base[name] + 10})
    if name == "lutram":  # LUT-RAM costs less than logic, so add LUTs with it
        more["lut"] += 10
    assert estimate_power(more)["total_w"] > lo


def test_monotonic_and_linear_in_clock_and_activity():
    r = Resources(lut=2000, lutram=100, ff=1500, carry4=100, dsp=4, bram18=2, bram36=1)
    p = [estimate_power(r, f)["dynamic_total_w"] for f in (50e6, 100e6, 200e6)]
    assert p[0] < p[1] < p[2]
    assert p[2] == pytest.approx(2 * p[1]) and p[1] == pytest.approx(2 * p[0])
    t = [estimate_power(r, 100e6, toggle_rate=a)["dynamic_total_w"] for a in (0.0, 0.125, 0.5)]
    assert t[0] < t[1] < t[2]
    # at zero activity only the clock tree and the block RAM remain
    z = estimate_power(r, 100e6, toggle_rate=0.0)
    assert z["dynamic_total_w"] == pytest.approx(z["dynamic_w"]["clocks"] + z["dynamic_w"]["bram"])
    b = [estimate_power(r, 100e6, bram_enable=x)["dynamic_w"]["bram"] for x in (0.0, 0.5, 1.0)]
    assert b[0] == 0.0 and b[2] == pytest.approx(2 * b[1])


# ------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"clock_hz": 0}, "Clock must be a positive frequency in Hz, not 0"),
        ({"clock_hz": float("nan")}, "Clock must be a positive frequency in Hz, not nan"),
        ({"toggle_rate": 1.5}, "Toggle rate must be a number between 0 and 1, not 1.5"),
        ({"toggle_rate": -0.1}, "Toggle rate must be a number between 0 and 1, not -0.1"),
        ({"bram_enable": 2}, "Block RAM enable rate must be a number between 0 and 1, not 2"),
        (
            {"toggle_rate": {"rate": 0.1}},
            "toggle_rate must be a number or the dict activity_from_vcd returns (with a "
            "'toggle_rate' key)",
        ),
        (
            {"coefficients": {"lut": -1.0}},
            "Coefficient 'lut' must be a non-negative number, not -1.0",
        ),
        (
            {"coefficients": {"luts": 1e-8}},
            "Unknown coefficient(s) luts; known: bram18, bram36, carry4, clocks, dsp, ff, lut, lutram, "
            "signals",
        ),
    ],
)
def test_bad_arguments(kwargs, message):
    with pytest.raises(ValueError) as exc:
        estimate_power(Resources(lut=10), **kwargs)
    assert str(exc.value) == message


def test_bad_resources():
    with pytest.raises(ValueError) as exc:
        estimate_power({"lut": -1})
    assert str(exc.value) == "Resource count 'lut' must be a non-negative integer, not -1"
    with pytest.raises(TypeError) as exc:
        estimate_power({"ff": 1.5})
    assert str(exc.value) == "Resource count 'ff' must be an integer, not 1.5"
    with pytest.raises(ValueError) as exc:
        estimate_power({"lut": 2, "lutram": 3})
    assert str(exc.value) == "lutram (3) cannot exceed lut (2): lut counts the LUT-RAM too"


# ------------------------------------------------------------------------- VCD activity


def _write_vcd(path, cycles=8, clock_name="clk"):
    with open(path, "w") as f:
        with VCDWriter(f, timescale="1 ns", date="today") as w:
            clk = w.register_var("top", clock_name, "wire", size=1, init=0)
            a = w.register_var("top", "a", "wire", size=1, init=0)
            b = w.register_var("top.sub", "b", "reg", size=4, init=0)
            idle = w.register_var("top.sub", "idle", "reg", size=8, init=0)
            for c in range(cycles):
                w.change(clk, 10 * c, 0)
                w.change(clk, 10 * c + 5, 1)
                w.change(a, 10 * c + 5, c % 2)  # toggles every cycle
                w.change(b, 10 * c + 5, 0b1111 if c % 4 == 1 else 0)  # 4 bits, twice per 4
            del idle


def test_vcd_activity_counts_bit_toggles_per_cycle(tmp_path):
    p = tmp_path / "t.vcd"
    _write_vcd(p)
    act = activity_from_vcd(str(p))
    # a: 7 toggles (c = 1..7); b: 4 bits x 4 changes = 16; idle: 0. 13 bits, 8 rising edges.
    assert act["cycles"] == 8
    assert act["bits"] == 1 + 4 + 8
    assert act["signals"] == 3
    assert act["toggles"] == 7 + 16
    assert act["toggle_rate"] == pytest.approx(23 / (13 * 8))
    assert act["clock"] == "top.clk"
    e = estimate_power(Resources(lut=100), toggle_rate=act)
    assert e["toggle_rate"] == pytest.approx(23 / 104)
    assert activity_from_vcd(p, clock="top.clk") == act


def test_vcd_of_verilator_with_rootio_and_dollar_names(tmp_path):
    """Verilator 5 writes a ``$rootio`` scope repeating the top's ports, and Amaranth's names
    contain ``$``: both parse, and the ports count once."""
    p = tmp_path / "v.vcd"
    lines = [
        "$version Generated by VerilatedVcd $end",
        "$timescale 1ps $end",
        " $scope module $rootio $end",
        "  $var wire 1 # clk $end",
        "  $var wire 2 $ q [1:0] $end",
        " $upscope $end",
        " $scope module top $end",
        "  $var wire 1 % clk $end",
        "  $var wire 2 & q [1:0] $end",
        "  $var wire 1 ' $auto$verilog_backend.cc:2542:dump_module$1 $end",
        " $upscope $end",
        "$enddefinitions $end",
        "#0",
        "0#",
        "b00 $",
        "0%",
        "b00 &",
        "0'",
    ]
    for c in range(4):
        v = "b11" if c % 2 == 0 else "b00"
        lines += [f"#{10 * c + 5}", "1#", f"{v} $", "1%", f"{v} &", f"#{10 * c + 10}", "0#", "0%"]
    p.write_text("\n".join(lines) + "\n")
    act = activity_from_vcd(p)
    assert act["clock"] == "top.clk" and act["cycles"] == 4
    assert act["bits"] == 3 and act["signals"] == 2  # q and the $auto kick, once each
    assert act["toggles"] == 2 * 4  # q: both bits change every cycle


def test_vcd_named_clock_and_errors(tmp_path):
    p = tmp_path / "t.vcd"
    _write_vcd(p, clock_name="ap_clk")
    assert activity_from_vcd(str(p))["clock"] == "top.ap_clk"  # ends in clk
    assert activity_from_vcd(str(p), clock="ap_clk")["cycles"] == 8
    with pytest.raises(ValueError) as exc:
        activity_from_vcd(str(p), clock="sysclk")
    assert str(exc.value) == "No variable named 'sysclk' in the VCD"
    with pytest.raises(ValueError) as exc:
        activity_from_vcd(str(p), clock="b")
    assert str(exc.value) == "Clock 'b' must be a 1-bit variable, not 4 bits"
    missing = tmp_path / "none.vcd"
    with pytest.raises(ValueError) as exc:
        activity_from_vcd(str(missing))
    assert str(exc.value) == f"No VCD file at {str(missing)!r}"
    junk = tmp_path / "junk.vcd"
    junk.write_text("$var wire 1 ! a $end\n$enddefinitions $end\n#0\n0!\n")
    with pytest.raises(ValueError) as exc:
        activity_from_vcd(str(junk))
    assert str(exc.value) == (
        "No clock found in the VCD (no 1-bit variable named clk or *clk); name it with clock="
    )


# ------------------------------------------------------------------------- report_power

# The layout of a Vivado 2020.2 routed report_power text report (header, summary, on-chip
# components, supply and environment sections), with this project's own numbers.
SAMPLE_REPORT = """\
Copyright 1986-2020 Xilinx, Inc. All Rights Reserved.
----------------------------------------------------------------------------------------------------------------------------------------------------------
| Tool Version     : Vivado v.2020.2 (lin64) Build 3064766 Wed Nov 18 09:12:47 MST 2020
| Date             : Mon Dec 15 10:12:03 2025
| Host             : bench running 64-bit Ubuntu 22.04.3 LTS
| Command          : report_power -file rrt_top_power_routed.rpt -pb rrt_top_power_summary_routed.pb -rpx rrt_top_power_routed.rpx
| Design           : rrt_top
| Device           : xc7z020clg484-1
| Design State     : routed
| Grade            : commercial
| Process          : typical
| Characterization : Production
----------------------------------------------------------------------------------------------------------------------------------------------------------

Power Report

Table of Contents
-----------------
1. Summary
1.1 On-Chip Components
1.2 Power Supply Summary
1.3 Confidence Level
2. Settings
2.1 Environment
2.2 Clock Constraints
3. Detailed Reports
3.1 By Hierarchy

1. Summary
----------

+--------------------------+--------------+
| Total On-Chip Power (W)  | 0.245        |
| Design Power Budget (W)  | Unspecified* |
| Power Budget Margin (W)  | NA           |
| Dynamic (W)              | 0.137        |
| Device Static (W)        | 0.108        |
| Effective TJA (C/W)      | 11.5         |
| Max Ambient (C)          | 82.2         |
| Junction Temperature (C) | 27.8         |
| Confidence Level         | Medium       |
| Setting File             | ---          |
| Simulation Activity File | ---          |
| Design Nets Matched      | NA           |
+--------------------------+--------------+
* Specify Design Power Budget using, set_operating_conditions -design_power_budget <value in Watts>


1.1 On-Chip Components
----------------------

+--------------------------+-----------+----------+-----------+-----------------+
| On-Chip                  | Power (W) | Used     | Available | Utilization (%) |
+--------------------------+-----------+----------+-----------+-----------------+
| Clocks                   |     0.024 |        2 |       --- |             --- |
| Slice Logic              |     0.041 |    21034 |       --- |             --- |
|   LUT as Logic           |     0.035 |     9012 |     53200 |           16.94 |
|   CARRY4                 |     0.004 |     1188 |     13300 |            8.93 |
|   Register               |     0.002 |     8350 |    106400 |            7.85 |
|   LUT as Distributed RAM |    <0.001 |      128 |     17400 |            0.74 |
|   F7/F8 Muxes            |    <0.001 |       96 |     53200 |            0.18 |
|   Others                 |     0.000 |      260 |       --- |             --- |
| Signals                  |     0.044 |    17530 |       --- |             --- |
| Block RAM                |     0.012 |     16.5 |       140 |           11.79 |
| DSPs                     |     0.016 |       24 |       220 |           10.91 |
| I/O                      |    <0.001 |        3 |       200 |            1.50 |
| Static Power             |     0.108 |          |           |                 |
| Total                    |     0.245 |          |           |                 |
+--------------------------+-----------+----------+-----------+-----------------+


1.2 Power Supply Summary
------------------------

+-----------+-------------+-----------+-------------+------------+-------------+-------------+------------+
| Source    | Voltage (V) | Total (A) | Dynamic (A) | Static (A) | Powerup (A) | Budget (A)  | Margin (A) |
+-----------+-------------+-----------+-------------+------------+-------------+-------------+------------+
| Vccint    |       1.000 |     0.148 |       0.136 |      0.012 |       NA    | Unspecified | NA         |
| Vccaux    |       1.800 |     0.011 |       0.000 |      0.011 |       NA    | Unspecified | NA         |
| Vccbram   |       1.000 |     0.002 |       0.001 |      0.001 |       NA    | Unspecified | NA         |
+-----------+-------------+-----------+-------------+------------+-------------+-------------+------------+


2. Settings
-----------

2.1 Environment
---------------

+-----------------------+------------------------+
| Ambient Temp (C)      | 25.0                   |
| ThetaJA (C/W)         | 11.5                   |
+-----------------------+------------------------+
"""


def test_parse_report_power_summary_and_components(tmp_path):
    p = tmp_path / "rrt_top_power_routed.rpt"
    p.write_text(SAMPLE_REPORT)
    r = read_vivado_power(str(p))
    assert r["total_w"] == 0.245
    assert r["dynamic_w"] == 0.137
    assert r["static_w"] == 0.108
    assert r["junction_c"] == 27.8
    assert r["effective_tja_c_per_w"] == 11.5
    assert r["confidence"] == "Medium"
    assert r["simulation_activity_file"] == "---"
    assert r["device"] == "xc7z020clg484-1"
    assert r["design"] == "rrt_top"
    assert r["design_state"] == "routed"
    assert r["tool_version"].startswith("Vivado v.2020.2")
    c = r["components"]
    assert list(c)[:3] == ["Clocks", "Slice Logic", "LUT as Logic"]
    assert c["Clocks"]["power_w"] == 0.024 and c["Clocks"]["used"] == 2
    assert c["LUT as Logic"] == {
        "power_w": 0.035,
        "power_below_w": None,
        "used": 9012.0,
        "available": 53200.0,
        "utilization_pct": 16.94,
        "power_text": "0.035",
        "parent": "Slice Logic",
    }
    assert c["LUT as Distributed RAM"]["power_w"] is None
    assert c["LUT as Distributed RAM"]["power_below_w"] == 0.001
    assert c["Block RAM"]["used"] == 16.5
    assert "parent" not in c["Signals"]
    assert c["Static Power"]["power_w"] == 0.108
    assert c["Total"]["power_w"] == 0.245
    assert "Vccint" not in c  # the supply table is not part of the components
    assert efficiency(49.0, r) == pytest.approx(200.0)


def test_parse_report_errors(tmp_path):
    with pytest.raises(ValueError) as exc:
        parse_vivado_power("hello\nworld\n", name="x.rpt")
    assert str(exc.value) == (
        "x.rpt: not a Vivado report_power text report (no 'Total On-Chip "
        "Power (W)' line with a number)"
    )
    text = SAMPLE_REPORT.replace("| Dynamic (W)              | 0.137        |\n", "")
    with pytest.raises(ValueError) as exc:
        parse_vivado_power(text)
    assert str(exc.value) == (
        "report: the report has no 'Dynamic (W)' or 'Device Static (W)' line with a number"
    )
    missing = tmp_path / "none.rpt"
    with pytest.raises(ValueError) as exc:
        read_vivado_power(str(missing))
    assert str(exc.value) == f"No report_power file at {str(missing)!r}"


# ------------------------------------------------------------------------- efficiency


def test_efficiency():
    assert efficiency(10.0, 0.5) == 20.0
    e = estimate_power(Resources(lut=1000))
    assert efficiency(3.0, e) == pytest.approx(3.0 / e["total_w"])
    for args, message in [
        ((0, 1.0), "Speed-up must be a positive finite number, not 0"),
        ((1.0, -2), "Power must be a positive finite number, not -2"),
        ((1.0, math.inf), "Power must be a positive finite number, not inf"),
        ((1.0, {"watts": 1}), "power_w must be a number of watts or a dict with 'total_w'"),
    ]:
        with pytest.raises(ValueError) as exc:
            efficiency(*args)
        assert str(exc.value) == message
