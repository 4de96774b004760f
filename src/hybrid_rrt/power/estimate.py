"""The power estimate: :func:`estimate_power` from synthesized resources, the clock and the
switching activity.

Dynamic power is linear in the resource count, the clock and the activity, as in
Xilinx's XPE (UG440: "Signal Rate (Mtr/s) = Clock Frequency (MHz) * Toggle rate (%)")::

    P_class = k_class [W/MHz per unit] * count * f_MHz * a / a_ref

with ``a = toggle_rate`` and ``a_ref = 0.125`` for logic, registers, carry chains, LUT-RAM,
routing ("signals") and DSPs; ``a = bram_enable`` and ``a_ref = 0.5`` for block RAM; and no
activity factor for the clock tree (it toggles every cycle). ``0.125`` is Vivado's and XPE's
default toggle rate (UG907 "Default toggle rate ... The default value is 12.5", UG440 "The
default setting for Toggle Rate (12.5%)"); the block-RAM reference enable rate of 0.5 is an
**assumption** (the calibration report does not state the enable rate Vivado propagated).

**Coefficients** (:data:`CALIBRATION`, :data:`COEFFICIENTS`) are the "On-Chip Components" rows
of a public routed ``report_power`` of a PL-only Vitis HLS design at a single 100 MHz clock
(``ap_clk`` 10.0 ns), vector-less (no SAIF), Vivado 2020.2, on a Zynq-7000 (xc7z030sbg485-3):
repository ``Crinstaniev/ParticleCoverHLS``, file
``impl/verilog/project.runs/impl_1/bd_0_wrapper_power_routed.rpt``. Per unit at 100 MHz:

================  ==========  ========  =============  ================================
class             report (W)  used      uW per unit    k (uW/MHz per unit)
================  ==========  ========  =============  ================================
LUT as logic      0.074       19349     3.82           0.0382
LUT as RAM + SRL  0.003       1149      2.61           0.0261
register (FF)     0.004       15010     0.266          0.00266
CARRY4            0.007       2920      2.40           0.0240
signals           0.088       38428*    2.29           0.0229 per LUT+FF+CARRY4 cell
clocks            0.055       15010**   3.66           0.0366 per FF
block RAM         0.007       9 RAMB36  778            7.78 per RAMB36, half per RAMB18
DSP48E1           0.038       58        655            6.55
================  ==========  ========  =============  ================================

\\* The report gives 34654 nets; the model needs a count it can get from synthesis, so routing
is spread over the LUT + FF + CARRY4 cells (19349 + 517 + 632 + 15010 + 2920 = 38428).
\\*\\* Clock-tree power (3 clock nets) is spread over the flip-flops it clocks.
The report rounds to 1 mW, so small rows carry up to +-25 % (LUT-RAM, block RAM +-7 %).
The xc7z030's PL is Kintex-7 fabric, the xc7z020's Artix-7 fabric, both TSMC 28 nm HPL at
VCCINT 1.0 V (WP389). A cross-check on Artix-7 fabric (xc7a200t, ``diamondIPP/TriggerLogic``
``project_1.runs/impl_1/design_1_wrapper_power_routed.rpt``, clocks 100-400 MHz mixed) gives
2.56 uW per logic LUT, 0.19 uW per register and 2.30 uW per net: within 1.5x. Treat the
estimate as +-50 %, a stand-in for Vivado, not a measurement.

**Static power** of the xc7z020 (Vivado's "Device Static", the whole die, typical process,
25 C ambient, ThetaJA 11.5 C/W): 0.108 W with the PS idle (Tj 27.6 C; repository
``Shivang-UHM/vivado_ex``, ``project_1.runs/impl_1/design_1_wrapper_power_routed.rpt``,
xc7z020clg400-1, Vivado 2020.2), and 0.158 W with the PS running (Tj 44.5 C; repository
``vipinkizheppatt/aes_test``, same path, xc7z020clg484-1, the ZedBoard's part, Vivado 2015.4).

**The PS.** That last report also gives the PS7's dynamic power at its default configuration:
1.529 W. The paper does not say whether its figures include the PS; here the default is the
PL only (``include_ps=False``: static 0.108 W, no PS7 power), which is what the accelerator
adds and what can be compared across boards; ``include_ps=True`` adds the PS7's 1.529 W and
uses the 0.158 W static figure, for a whole-chip number like a Vivado report of a design with
the processing system.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..checks import check_int
from ..gateware import CLOCK_HZ

__all__ = [
    "CALIBRATION",
    "COEFFICIENTS",
    "REFERENCE_TOGGLE_RATE",
    "REFERENCE_BRAM_ENABLE",
    "STATIC_W_PL",
    "STATIC_W_PS",
    "PS7_DYNAMIC_W",
    "SOURCES",
    "estimate_power",
]

#: Vivado's and XPE's default toggle rate (UG907, UG440): the activity the coefficients hold at.
REFERENCE_TOGGLE_RATE = 0.125
#: The block-RAM enable rate the coefficients are taken to hold at (an assumption).
REFERENCE_BRAM_ENABLE = 0.5

#: The public report the dynamic coefficients come from: (watts, units used) per class at
#: ``clock_mhz``. See the module docstring.
CALIBRATION = {
    "source": (
        "Crinstaniev/ParticleCoverHLS: impl/verilog/project.runs/impl_1/"
        "bd_0_wrapper_power_routed.rpt (Vivado 2020.2 report_power, vector-less, "
        "xc7z030sbg485-3, ap_clk 10.0 ns)"
    ),
    "clock_mhz": 100.0,
    "lut": (0.074, 19349),  # LUT as Logic
    "lutram": (0.002 + 0.001, 517 + 632),  # LUT as Distributed RAM + LUT as Shift Register
    "ff": (0.004, 15010),  # Register
    "carry4": (0.007, 2920),  # CARRY4
    "signals": (0.088, 19349 + 517 + 632 + 15010 + 2920),  # per LUT + FF + CARRY4 cell
    "clocks": (0.055, 15010),  # per flip-flop
    "bram36": (0.007, 9),  # Block RAM, in RAMB36 tiles
    "dsp": (0.038, 58),  # DSPs
}


def _coefficients(cal):
    mhz = cal["clock_mhz"]
    k = {name: v[0] / v[1] / mhz for name, v in cal.items() if name not in ("source", "clock_mhz")}
    k["bram18"] = k["bram36"] / 2
    return k


#: Dynamic power per unit per MHz (W/MHz) at the reference activity, from :data:`CALIBRATION`.
COEFFICIENTS = _coefficients(CALIBRATION)

#: xc7z020 device static power (W), PS idle / PS running (see the module docstring).
STATIC_W_PL = 0.108
STATIC_W_PS = 0.158
#: The PS7's dynamic power at its default configuration (W).
PS7_DYNAMIC_W = 1.529

SOURCES = {
    "coefficients": CALIBRATION["source"],
    "cross_check": (
        "diamondIPP/TriggerLogic: project_1.runs/impl_1/"
        "design_1_wrapper_power_routed.rpt (xc7a200t, Vivado 2015.2)"
    ),
    "static_pl": (
        "Shivang-UHM/vivado_ex: project_1.runs/impl_1/"
        "design_1_wrapper_power_routed.rpt (xc7z020clg400-1, Vivado 2020.2, "
        "Device Static 0.108 W at Tj 27.6 C)"
    ),
    "static_ps_and_ps7": (
        "vipinkizheppatt/aes_test: project_1.runs/impl_1/"
        "design_1_wrapper_power_routed.rpt (xc7z020clg484-1, Vivado 2015.4, "
        "Device Static 0.158 W at Tj 44.5 C, PS7 1.529 W)"
    ),
    "default_toggle_rate": "UG907 (Default toggle rate 12.5), UG440 (Toggle Rate 12.5%)",
}

_COUNTS = ("lut", "ff", "carry4", "dsp", "bram18", "bram36", "lutram")


def _count(res, name):
    if isinstance(res, Mapping):
        v = res.get(name, 0)
    else:
        v = getattr(res, name, 0)
    return check_int(v, f"Resource count {name!r}", lo=0)


def _fraction(value, what, hi=1.0):
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or not 0 <= value <= hi
    ):
        raise ValueError(f"{what} must be a number between 0 and {hi:g}, not {value!r}")
    return float(value)


def estimate_power(
    resources,
    clock_hz: float = CLOCK_HZ,
    toggle_rate: float = REFERENCE_TOGGLE_RATE,
    bram_enable: float = REFERENCE_BRAM_ENABLE,
    *,
    include_ps: bool = False,
    static_w: float | None = None,
    coefficients: Mapping[str, float] | None = None,
) -> dict:
    """Estimated power (W) of a design with ``resources`` at ``clock_hz`` on the xc7z020.

    ``resources``: a :class:`hybrid_rrt.synth.Resources` or a mapping with its counts
    (``lut`` includes ``lutram``, as Resources counts them). ``toggle_rate``: transitions per
    signal per cycle (0 to 1), or the dict :func:`activity_from_vcd` returns. ``bram_enable``:
    the fraction of cycles the block-RAM ports are enabled. ``include_ps``: add the PS7 (see
    the module docstring). ``static_w`` overrides the device static power, ``coefficients``
    (W/MHz per unit, keys as :data:`COEFFICIENTS`) the dynamic ones.

    Returns a dict: ``dynamic_w`` (per class: ``logic``, ``lutram``, ``registers``,
    ``carry4``, ``signals``, ``clocks``, ``bram``, ``dsp``, ``ps7``), ``dynamic_total_w``,
    ``static_w``, ``total_w`` and the inputs and sources used.
    """
    if isinstance(toggle_rate, Mapping):
        if "toggle_rate" not in toggle_rate:
            raise ValueError(
                "toggle_rate must be a number or the dict activity_from_vcd "
                "returns (with a 'toggle_rate' key)"
            )
        toggle_rate = toggle_rate["toggle_rate"]
    toggle_rate = _fraction(toggle_rate, "Toggle rate")
    bram_enable = _fraction(bram_enable, "Block RAM enable rate")
    if (
        isinstance(clock_hz, bool)
        or not isinstance(clock_hz, (int, float))
        or not math.isfinite(clock_hz)
        or clock_hz <= 0
    ):
        raise ValueError(f"Clock must be a positive frequency in Hz, not {clock_hz!r}")
    n = {name: _count(resources, name) for name in _COUNTS}
    if n["lutram"] > n["lut"]:
        raise ValueError(
            f"lutram ({n['lutram']}) cannot exceed lut ({n['lut']}): lut counts the LUT-RAM too"
        )
    k = dict(COEFFICIENTS)
    if coefficients is not None:
        unknown = set(coefficients) - set(k)
        if unknown:
            raise ValueError(
                f"Unknown coefficient(s) {', '.join(sorted(unknown))}; known: "
                f"{', '.join(sorted(k))}"
            )
        for name, v in coefficients.items():
            if (
                isinstance(v, bool)
                or not isinstance(v, (int, float))
                or not v >= 0
                or not math.isfinite(v)
            ):
                raise ValueError(f"Coefficient {name!r} must be a non-negative number, not {v!r}")
        k.update(coefficients)
    if static_w is None:
        static = STATIC_W_PS if include_ps else STATIC_W_PL
    else:
        static = _fraction(static_w, "Static power (W)", hi=100.0)
    mhz = clock_hz / 1e6
    act = toggle_rate / REFERENCE_TOGGLE_RATE
    ben = bram_enable / REFERENCE_BRAM_ENABLE
    logic_luts = n["lut"] - n["lutram"]
    cells = n["lut"] + n["ff"] + n["carry4"]
    dyn = {
        "logic": k["lut"] * logic_luts * mhz * act,
        "lutram": k["lutram"] * n["lutram"] * mhz * act,
        "registers": k["ff"] * n["ff"] * mhz * act,
        "carry4": k["carry4"] * n["carry4"] * mhz * act,
        "signals": k["signals"] * cells * mhz * act,
        "clocks": k["clocks"] * n["ff"] * mhz,
        "bram": (k["bram36"] * n["bram36"] + k["bram18"] * n["bram18"]) * mhz * ben,
        "dsp": k["dsp"] * n["dsp"] * mhz * act,
        "ps7": PS7_DYNAMIC_W if include_ps else 0.0,
    }
    dyn_total = sum(dyn.values())
    return {
        "device": "xc7z020",
        "clock_hz": float(clock_hz),
        "toggle_rate": toggle_rate,
        "bram_enable": bram_enable,
        "include_ps": bool(include_ps),
        "resources": n,
        "dynamic_w": dyn,
        "dynamic_total_w": dyn_total,
        "static_w": static,
        "total_w": dyn_total + static,
        "coefficients_w_per_mhz": k,
        "model": "linear in count, clock and activity; Vivado vector-less calibration",
        "sources": dict(SOURCES),
    }
