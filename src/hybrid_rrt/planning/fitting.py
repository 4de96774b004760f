"""Fitting the four model polynomials to measurements: :func:`fit_models`.

Least squares per series, with an automatic degree rule (leave-one-N-out prediction error);
the result is a :class:`FitReport` holding the fitted :class:`~.models.ModelSet` and a
:class:`SeriesFit` per series.
"""

from __future__ import annotations

import os

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial import polynomial as _poly

from ..checks import check_int
from .measurements import _from_mapping, _row, read_measurements
from .models import ARCHS, SERIES, ModelSet

__all__ = [
    "SeriesFit",
    "FitReport",
    "fit_models",
    "MAX_AUTO_DEGREE",
    "LOO_TOLERANCE",
    "ARCHITECTURES",
]

#: Architecture names of measured rows that are fitted; ``hybrid`` rows are read but not fitted.
ARCHITECTURES = ARCHS[:2]
_ARCH_SERIES = {"hierarchical": ("S_hier", "P_hier"), "combinatorial": ("S_comb", "P_comb")}
#: Highest degree the automatic rule of :func:`fit_models` tries.
MAX_AUTO_DEGREE = 3
#: Relative slack of the automatic degree rule (see :func:`fit_models`).
LOO_TOLERANCE = 0.05


class SeriesFit:
    """How one series was fitted: chosen ``degree``, number of ``points`` and of ``distinct`` N
    values, root-mean-square residual ``rms``, and ``loo`` (a dict ``degree -> leave-one-N-out
    RMS error`` of the degrees the automatic rule compared; empty when the degree was given or
    too few N values allow no comparison)."""

    def __init__(self, name, degree, points, distinct, rms, loo):
        self._name = name
        self._degree = degree
        self._points = points
        self._distinct = distinct
        self._rms = rms
        self._loo = dict(loo)

    name = property(lambda self: self._name)
    degree = property(lambda self: self._degree)
    points = property(lambda self: self._points)
    distinct = property(lambda self: self._distinct)
    rms = property(lambda self: self._rms)

    @property
    def loo(self):
        return dict(self._loo)

    def as_dict(self):
        return {
            "degree": self._degree,
            "points": self._points,
            "distinct_n": self._distinct,
            "rms": self._rms,
            "loo_rms": {str(k): v for k, v in self._loo.items()},
        }

    def __repr__(self):
        return (
            f"SeriesFit({self._name}, degree {self._degree}, {self._points} points, "
            f"rms {self._rms:.4g})"
        )


class FitReport:
    """The result of :func:`fit_models`: the fitted :attr:`models`, a :class:`SeriesFit` per
    series (:attr:`series`), the number of rows used and of ``hybrid`` rows skipped."""

    def __init__(self, models, series, used, skipped):
        self._models = models
        self._series = dict(series)
        self._used = used
        self._skipped = skipped

    models = property(lambda self: self._models)
    used = property(lambda self: self._used)
    skipped = property(lambda self: self._skipped)

    @property
    def series(self):
        return dict(self._series)

    def as_dict(self):
        out = self._models.as_dict()
        out["fit"] = {k: v.as_dict() for k, v in self._series.items()}
        out["rows_used"] = self._used
        out["hybrid_rows_skipped"] = self._skipped
        return out


def _lsq(x, y, degree):
    """Power-basis coefficients of the least-squares polynomial of ``degree``."""
    if degree == 0:
        return np.array([float(np.mean(y))])
    return Polynomial.fit(x, y, degree).convert().coef


def _loo_rms(x, y, degree):
    """Leave-one-N-out RMS prediction error: each distinct N value in turn is held out."""
    err = []
    for v in np.unique(x):
        out = x == v
        coef = _lsq(x[~out], y[~out], degree)
        err.append((_poly.polyval(x[out], coef) - y[out]) ** 2)
    return float(np.sqrt(np.mean(np.concatenate(err))))


def _fit_series(name, x, y, degree):
    distinct = len(np.unique(x))
    loo = {}
    if degree is None:
        top = min(MAX_AUTO_DEGREE, distinct - 2)
        if top < 1:
            chosen = distinct - 1  # 1 or 2 N values: the interpolating polynomial
        else:
            loo = {d: _loo_rms(x, y, d) for d in range(top + 1)}
            floor = 1e-9 * float(np.max(np.abs(y)))
            best = min(loo.values())
            chosen = min(d for d, e in loo.items() if e <= (1 + LOO_TOLERANCE) * best + floor)
    else:
        degree = check_int(degree, f"Degree of {name}", lo=0)
        if degree > distinct - 1:
            raise ValueError(
                f"Degree {degree} of {name} needs at least {degree + 1} distinct N "
                f"values, the data has {distinct}"
            )
        chosen = int(degree)
    coef = _lsq(x, y, chosen)
    rms = float(np.sqrt(np.mean((_poly.polyval(x, coef) - y) ** 2)))
    return Polynomial(coef), SeriesFit(name, chosen, len(x), distinct, rms, loo)


def fit_models(data, *, degree: int | dict | None = None, source: str | None = None) -> FitReport:
    """Least-squares fit of ``S_hier``, ``P_hier``, ``S_comb`` and ``P_comb`` to measurements.

    Parameters
    ----------
    data : path or iterable
        A file for :func:`read_measurements`, or rows: :class:`Measurement` tuples, 4-tuples
        ``(arch, n, speedup, power)`` or mappings with those keys. ``hybrid`` rows are skipped
        (they are outcomes of a plan, not inputs of the models); every other row must be
        ``hierarchical`` or ``combinatorial``, and both must have rows.
    degree : None, int or dict
        The degree of every series, a dict ``{series name: degree or None}``, or None for the
        automatic rule. A given degree needs at least ``degree + 1`` distinct N values.
    source : str or None
        Label of the resulting :class:`ModelSet` (default: the file name, or ``"fit"``).

    Returns
    -------
    FitReport
        The fitted models and how each series was fitted.

    Notes
    -----
    Automatic degree rule, per series with k distinct N values: with k <= 2 the degree is
    k - 1 (the interpolating polynomial). Otherwise every degree d from 0 to
    ``min(MAX_AUTO_DEGREE, k - 2)`` is scored by its leave-one-N-out RMS prediction error
    e(d) (all rows of one N value held out at a time, so each held-out fit still determines d);
    the chosen degree is the lowest d with ``e(d) <= (1 + LOO_TOLERANCE) * min e + 1e-9 * max|y|``.
    The degree therefore never exceeds k - 1 (nor the number of points minus one).
    """
    if isinstance(data, (str, os.PathLike)):
        rows = read_measurements(data)
        default_source = os.path.basename(os.fspath(data))
    else:
        rows = []
        for i, r in enumerate(data):
            if isinstance(r, dict):
                rows.append(_from_mapping(f"Measurement {i}", r))
            else:
                try:
                    arch, n, speedup, power = r
                except (TypeError, ValueError):
                    raise ValueError(
                        f"Measurement {i} must be (arch, n, speedup, power), not {r!r}"
                    ) from None
                rows.append(_row(f"Measurement {i}", arch, n, speedup, power))
        default_source = "fit"
    if isinstance(degree, dict):
        unknown = sorted(set(degree) - set(SERIES))
        if unknown:
            raise ValueError(f"Degree given for unknown series {unknown[0]!r}")
        degrees = {k: degree.get(k) for k in SERIES}
    else:
        degrees = dict.fromkeys(SERIES, degree)
    used = [r for r in rows if r.arch != "hybrid"]
    skipped = len(rows) - len(used)
    polys, fits = {}, {}
    for arch in ARCHITECTURES:
        mine = [r for r in used if r.arch == arch]
        if not mine:
            raise ValueError(f"No {arch} measurements to fit")
        x = np.array([r.n for r in mine], dtype=np.float64)
        for name, col in zip(_ARCH_SERIES[arch], (2, 3)):
            y = np.array([r[col] for r in mine], dtype=np.float64)
            polys[name], fits[name] = _fit_series(name, x, y, degrees[name])
    models = ModelSet(
        *(polys[k] for k in SERIES), source=source if source is not None else default_source
    )
    return FitReport(models, {k: fits[k] for k in SERIES}, len(used), skipped)
