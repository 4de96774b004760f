"""Vivado's own figures: :func:`read_vivado_power` parses a ``report_power`` text report.

:func:`read_vivado_power` parses a ``report_power`` text file
("Total On-Chip Power (W)", "Dynamic (W)", "Device Static (W)" and the "On-Chip Components"
table); its ``total_w`` is the authoritative figure and :func:`hybrid_rrt.power.efficiency`
takes either dict.
"""

from __future__ import annotations

import os
import re
from typing import Any

__all__ = ["read_vivado_power", "parse_vivado_power"]


_SUMMARY_KEYS = {
    "Total On-Chip Power (W)": "total_w",
    "Dynamic (W)": "dynamic_w",
    "Device Static (W)": "static_w",
    "Effective TJA (C/W)": "effective_tja_c_per_w",
    "Max Ambient (C)": "max_ambient_c",
    "Junction Temperature (C)": "junction_c",
    "Confidence Level": "confidence",
    "Simulation Activity File": "simulation_activity_file",
}
_HEADER_KEYS = {
    "Tool Version": "tool_version",
    "Design": "design",
    "Device": "device",
    "Design State": "design_state",
    "Command": "command",
}


def _number(text):
    """(value, upper bound) of a report cell: '0.074' -> (0.074, None), '<0.001' -> (None,
    0.001), '---' or '' -> (None, None)."""
    t = text.strip().replace(",", "")
    if t.startswith("<"):
        try:
            return None, float(t[1:])
        except ValueError:
            return None, None
    try:
        return float(t), None
    except ValueError:
        return None, None


def parse_vivado_power(text: str, *, name: str = "report") -> dict:
    """Parse the text of a Vivado ``report_power`` report (see :func:`read_vivado_power`)."""
    if not isinstance(text, str):
        raise ValueError(f"{name}: the report must be text, not {type(text).__name__}")
    lines = text.splitlines()
    out: dict[str, Any] = {"components": {}}
    for line in lines:
        m = re.match(r"^\|\s*([A-Za-z][A-Za-z ]*?)\s*:\s*(.*?)\s*$", line)
        if m and m.group(1) in _HEADER_KEYS and _HEADER_KEYS[m.group(1)] not in out:
            out[_HEADER_KEYS[m.group(1)]] = m.group(2)
    for line in lines:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 2 and cells[0] in _SUMMARY_KEYS:
            key = _SUMMARY_KEYS[cells[0]]
            if key in out:
                continue
            if key.endswith(("_w", "_c", "_c_per_w")):
                value, _ = _number(cells[1])
                out[key] = value
            else:
                out[key] = cells[1]
    if out.get("total_w") is None:
        raise ValueError(
            f"{name}: not a Vivado report_power text report (no "
            "'Total On-Chip Power (W)' line with a number)"
        )
    # "1.1 On-Chip Components": the section header followed by a dashed underline
    start = next(
        (
            i
            for i, line in enumerate(lines[:-1])
            if line.strip() == "1.1 On-Chip Components" and lines[i + 1].strip().startswith("---")
        ),
        None,
    )
    if start is not None:
        parent = None
        seen_header = False
        for line in lines[start + 2 :]:
            s = line.rstrip()
            if not s:
                if seen_header and out["components"]:
                    break
                continue
            if s.startswith("+"):
                continue
            if not s.startswith("|"):
                break
            raw = s.strip("|").split("|")
            label = raw[0]
            cells = [c.strip() for c in raw]
            if cells[0] == "On-Chip":
                seen_header = True
                continue
            indent = len(label) - len(label.lstrip())
            comp = cells[0]
            power, upper = _number(cells[1]) if len(cells) > 1 else (None, None)
            used, _ = _number(cells[2]) if len(cells) > 2 else (None, None)
            avail, _ = _number(cells[3]) if len(cells) > 3 else (None, None)
            util, _ = _number(cells[4]) if len(cells) > 4 else (None, None)
            row = {
                "power_w": power,
                "power_below_w": upper,
                "used": used,
                "available": avail,
                "utilization_pct": util,
                "power_text": cells[1] if len(cells) > 1 else "",
            }
            if indent > 1 and parent is not None:
                row["parent"] = parent
            else:
                parent = comp
            key = comp if comp not in out["components"] else f"{parent}/{comp}"
            out["components"][key] = row
    if out.get("dynamic_w") is None or out.get("static_w") is None:
        raise ValueError(
            f"{name}: the report has no 'Dynamic (W)' or 'Device Static (W)' line with a number"
        )
    return out


def read_vivado_power(path: str | os.PathLike) -> dict:
    """The figures of a Vivado ``report_power`` text report file.

    Returns a dict: ``total_w``, ``dynamic_w``, ``static_w`` (the "Total On-Chip Power (W)",
    "Dynamic (W)" and "Device Static (W)" lines), ``junction_c``, ``confidence``,
    ``effective_tja_c_per_w``, ``max_ambient_c``, ``simulation_activity_file``, header fields
    (``device``, ``design``, ``tool_version``, ``design_state``, ``command``) where present, and
    ``components``: the "On-Chip Components" rows by name, each ``power_w`` (``None`` for
    "<0.001", whose bound is ``power_below_w``), ``used``, ``available``, ``utilization_pct``,
    and ``parent`` for indented rows (e.g. "LUT as Logic" under "Slice Logic").
    """
    if not isinstance(path, (str, os.PathLike)) or not os.path.isfile(path):
        raise ValueError(f"No report_power file at {path!r}")
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    return parse_vivado_power(text, name=os.fspath(path))
