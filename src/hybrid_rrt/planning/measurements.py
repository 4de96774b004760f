"""Measured rows ``(arch, n, speedup, power)`` for fitting the planner's models.

:func:`read_measurements` reads them from CSV, JSON or JSON-lines files (one-line errors naming
the file and line); :func:`paper_measurements` gives the paper's Table, its only measured data,
in the same form. The rows feed :func:`hybrid_rrt.planning.fitting.fit_models`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from typing import Any

from .models import ARCHS

__all__ = ["Measurement", "read_measurements", "read_design_points", "paper_measurements"]


class Measurement(tuple):
    """One measured row ``(arch, n, speedup, power)``; ``arch`` is ``"hierarchical"``,
    ``"combinatorial"`` or ``"hybrid"``."""

    __slots__ = ()

    def __new__(cls, arch: str, n: int, speedup: float, power: float) -> Measurement:
        return super().__new__(cls, (arch, n, speedup, power))

    arch = property(lambda self: self[0])
    n = property(lambda self: self[1])
    speedup = property(lambda self: self[2])
    power = property(lambda self: self[3])


def _row(where, arch, n, speedup, power):
    """A validated :class:`Measurement`; ``where`` prefixes messages ("results.csv line 3")."""
    if not isinstance(arch, str) or arch.strip().lower() not in ARCHS:
        raise ValueError(
            f"{where}: architecture must be hierarchical, combinatorial or hybrid, not {arch!r}"
        )
    arch = arch.strip().lower()
    try:
        nv = float(n) if not isinstance(n, bool) else math.nan
    except (TypeError, ValueError):
        nv = math.nan
    if not (math.isfinite(nv) and nv == int(nv) and nv >= 1):
        raise ValueError(f"{where}: n must be a positive integer, not {n!r}")
    vals = []
    for what, v in (("speedup", speedup), ("power", power)):
        try:
            fv = float(v) if not isinstance(v, bool) else math.nan
        except (TypeError, ValueError):
            fv = math.nan
        if not (math.isfinite(fv) and fv > 0):
            raise ValueError(f"{where}: {what} must be a positive number, not {v!r}")
        vals.append(fv)
    return Measurement(arch, int(nv), vals[0], vals[1])


_COLUMNS = ("arch", "n", "speedup", "power")


def _from_mapping(where, obj):
    if not isinstance(obj, dict):
        raise ValueError(f"{where}: a measurement must be an object, not {obj!r}")
    missing = [c for c in _COLUMNS if c not in obj]
    if missing:
        raise ValueError(f"{where}: missing field {missing[0]!r}")
    return _row(where, *(obj[c] for c in _COLUMNS))


def _records(path):
    """``(where, mapping)`` for every row of a CSV, JSON-list or JSON-lines file (see
    :func:`read_measurements`); CSV keys are the header's names, stripped and lower-cased."""
    name = os.fspath(path)
    with open(path, encoding="utf-8", newline="") as f:
        text = f.read()
    stripped = text.lstrip()
    out = []
    if stripped.startswith("["):
        try:
            items = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{name}: not valid JSON: {exc.msg} at line {exc.lineno}") from None
        if not isinstance(items, list):
            raise ValueError(f"{name}: expected a JSON list of measurements")
        out = [(f"{name} item {i}", obj) for i, obj in enumerate(items)]
    elif stripped.startswith("{"):
        for lineno, line in enumerate(text.splitlines(), 1):
            if not line.strip():
                continue
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as exc:
                raise ValueError(f"{name} line {lineno}: not valid JSON: {exc.msg}") from None
            out.append((f"{name} line {lineno}", obj))
    else:
        reader = csv.reader(io.StringIO(text))
        try:
            header = next(reader)
        except StopIteration:
            raise ValueError(
                f"{name}: empty file, expected a CSV header with columns {', '.join(_COLUMNS)}"
            ) from None
        cols = [h.strip().lower() for h in header]
        missing = [c for c in _COLUMNS if c not in cols]
        if missing:
            raise ValueError(
                f"{name}: CSV header has no {missing[0]!r} column (needs {', '.join(_COLUMNS)})"
            )
        for lineno, rec in enumerate(reader, 2):
            if not rec or all(not v.strip() for v in rec):
                continue
            if len(rec) < len(cols):
                raise ValueError(
                    f"{name} line {lineno}: {len(rec)} fields, the header has {len(cols)}"
                )
            out.append((f"{name} line {lineno}", {c: v.strip() for c, v in zip(cols, rec)}))
    if not out:
        raise ValueError(f"{name}: no measurements")
    return out


def read_measurements(path: str | os.PathLike) -> list[Measurement]:
    """Measured rows of a CSV, JSON-list or JSON-lines file, as :class:`Measurement` tuples.

    * **CSV**: a header naming at least the columns ``arch``, ``n``, ``speedup`` and ``power``
      (any order, case-insensitive; other columns are ignored), one measurement per row.
    * **JSON**: a list of objects with those keys, or one such object per line (JSON lines).
      Files whose first non-blank character is ``[`` or ``{`` are read as JSON, others as CSV.

    ``arch`` is ``hierarchical``, ``combinatorial`` or ``hybrid`` (case-insensitive), ``n`` a
    positive integer, ``speedup`` and ``power`` positive numbers. Any problem raises a one-line
    :class:`ValueError` naming the file and line (or list item).
    """
    return [_from_mapping(where, obj) for where, obj in _records(path)]


def read_design_points(path: str | os.PathLike, n: int) -> list[tuple[int, float, float]]:
    """The measured designs of ``n`` modules in a :func:`read_measurements` file, as sorted
    ``(m, speedup, power)`` points of the hybrid family: a hybrid row's M is its ``m`` field
    (an integer from 0 to ``n``), a hierarchical row is M = 0 and a combinatorial one M = ``n``
    (the hybrid's two ends). Rows of other N are left out. Raises a one-line
    :class:`ValueError` for a bad row, a hybrid row without ``m``, two rows of one M, or no row
    of ``n`` modules."""
    name = os.fspath(path)
    points: dict[int, tuple[int, float, float]] = {}
    for where, obj in _records(path):
        row = _from_mapping(where, obj)
        if row.n != n:
            continue
        if row.arch == "hierarchical":
            m = 0
        elif row.arch == "combinatorial":
            m = n
        else:
            text = obj.get("m")
            try:
                m = int(str(text).strip()) if text not in (None, "") else -1
            except ValueError:
                m = -1
            if not 0 <= m <= n:
                raise ValueError(
                    f"{where}: a hybrid row needs m, an integer from 0 to {n}, not {text!r}"
                )
        if m in points:
            raise ValueError(
                f"{where}: a second design of N = {n} at M = {m} (filter the file to one "
                f"map and robot)"
            )
        points[m] = (m, row.speedup, row.power)
    if not points:
        raise ValueError(f"{name}: no measured design of N = {n} modules")
    return [points[m] for m in sorted(points)]


# The paper's Table: speed-up per map and kinematics (differential, quad-copter, fixed wing),
# power per kinematics, for N = 4, 16, 32, 64.
_TABLE_N = (4, 16, 32, 64)
_TABLE: dict[str, dict[str, Any]] = {
    "combinatorial": {
        "speedup": {
            1: ((27, 20.8, 20.4), (97.6, 82.0, 82.3), (189.6, 191.3, 190.5), (424.1, 441.3, 440.1)),
            2: (
                (28.9, 21.8, 22.3),
                (99.4, 85.9, 87.6),
                (213.7, 197.0, 198.2),
                (472.5, 455.6, 459.1),
            ),
            3: (
                (21.5, 18.8, 18.5),
                (79.0, 77.5, 77.2),
                (162.3, 182.1, 182.3),
                (423.2, 420.4, 421.3),
            ),
        },
        "power": ((6.2, 6.2, 6.3), (13.4, 13.5, 13.5), (22.7, 22.4, 22.4), (34.3, 33.1, 33.3)),
    },
    "hierarchical": {
        "speedup": {
            1: ((2.2, 3.4, 3.5), (9.7, 6.8, 6.9), (12.1, 8.5, 8.4), (17.0, 14.6, 14.5)),
            2: ((5.2, 3.7, 3.8), (11.9, 8.2, 8.5), (13.4, 9.8, 10.1), (21, 16.6, 17.3)),
            3: ((2.3, 3.1, 3.2), (8.6, 6.1, 6.0), (11.3, 6.8, 6.7), (14.2, 11.8, 12.0)),
        },
        "power": ((2.1, 2.4, 2.4), (3.0, 3.2, 3.3), (3.4, 3.2, 3.1), (4.4, 4.2, 4.3)),
    },
    "hybrid": {
        "speedup": {
            1: (
                (20.0, 15.6, 15.6),
                (65.2, 58.5, 58.4),
                (142.0, 122.7, 122.3),
                (323.6, 315.7, 315.6),
            ),
            2: (
                (21.3, 17.5, 17.8),
                (70.1, 62.0, 62.9),
                (144.6, 132.0, 131.8),
                (342.6, 322.8, 321.8),
            ),
            3: (
                (19.5, 12.7, 12.8),
                (61.7, 54.2, 54.0),
                (127.5, 111.0, 110.4),
                (317.4, 302.1, 302.4),
            ),
        },
        "power": ((2.8, 3.0, 3.0), (5.3, 5.7, 5.8), (8.9, 8.4, 8.5), (17.0, 17.4, 17.3)),
    },
}
_KINEMATICS = ("differential", "quadcopter", "fixedwing")


def paper_measurements(map_index: int = 1, kinematics: str = "differential") -> list[Measurement]:
    """The paper's Table for one map (1, 2 or 3) and kinematics (``differential``,
    ``quadcopter``, ``fixedwing``): rows for N = 4, 16, 32, 64 of the combinatorial,
    hierarchical and hybrid architectures, as :class:`Measurement` tuples."""
    if map_index not in (1, 2, 3) or isinstance(map_index, bool):
        raise ValueError(f"Map index must be 1, 2 or 3, not {map_index!r}")
    if kinematics not in _KINEMATICS:
        raise ValueError(f"Kinematics must be one of {', '.join(_KINEMATICS)}, not {kinematics!r}")
    k = _KINEMATICS.index(kinematics)
    rows = []
    for arch in ARCHS:
        for i, n in enumerate(_TABLE_N):
            rows.append(
                Measurement(
                    arch,
                    n,
                    float(_TABLE[arch]["speedup"][map_index][i][k]),
                    float(_TABLE[arch]["power"][i][k]),
                )
            )
    return rows
