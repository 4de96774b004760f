"""Power of an accelerator on the Zynq-7020 (xc7z020): a documented estimate, or Vivado's own.

The paper reports Vivado's vector-less power estimate, which needs Vivado. This package gives

* :func:`estimate_power` (:mod:`.estimate`): an estimate from synthesized resources
  (:class:`hybrid_rrt.synth.Resources`) and the clock, with per-resource coefficients calibrated
  on a public Vivado vector-less report, optionally scaled by a switching activity measured in
  simulation (:func:`activity_from_vcd`, :mod:`.vcd`);
* :func:`read_vivado_power` (:mod:`.vivado`): the authoritative figures from a Vivado
  ``report_power`` text report, for a user who has Vivado;
* :func:`efficiency`: speed-up per watt, of either.

The model, its coefficients and their sources are documented in :mod:`.estimate` and in
``docs/power.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from .estimate import (
    CALIBRATION,
    COEFFICIENTS,
    PS7_DYNAMIC_W,
    REFERENCE_BRAM_ENABLE,
    REFERENCE_TOGGLE_RATE,
    SOURCES,
    STATIC_W_PL,
    STATIC_W_PS,
    estimate_power,
)
from .vcd import activity_from_vcd
from .vivado import parse_vivado_power, read_vivado_power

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
    "activity_from_vcd",
    "read_vivado_power",
    "parse_vivado_power",
    "efficiency",
]


def efficiency(speedup: float, power_w: float | Mapping) -> float:
    """Speed-up per watt: ``speedup / power_w``. ``power_w`` may be a number of watts or a
    dict from :func:`estimate_power` or :func:`read_vivado_power` (its ``total_w``)."""
    if isinstance(power_w, Mapping):
        if "total_w" not in power_w:
            raise ValueError("power_w must be a number of watts or a dict with 'total_w'")
        watts = power_w["total_w"]
    else:
        watts = power_w
    for what, v in (("Speed-up", speedup), ("Power", watts)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{what} must be a positive finite number, not {v!r}")
    return speedup / watts
