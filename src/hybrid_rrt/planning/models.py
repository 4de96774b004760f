"""Speed-up and power models of the two architectures, and the hybrid's cost function.

A :class:`ModelSet` holds four polynomials in a number of modules ``N`` (the paper's Eqs. 1-4):

* ``S_hier(N)``, ``P_hier(N)``: speed-up and power (W) of a hierarchical architecture of N modules;
* ``S_comb(N)``, ``P_comb(N)``: the same for a combinatorial architecture of N modules.

:data:`PAPER_MODELS` are the paper's fits::

    S_hier(N) = 0.0019 N^2 + 0.41 N + 2.8        P_hier(N) = 0.17 N + 1.8
    S_comb(N) = 0.021 N^3 + 5.7 N + 3.3          P_comb(N) = 1.6e-5 N^3 - 0.0048 N^2 + 0.79 N + 1

A hybrid of N modules puts M of them on the combinatorial side and N - M on the hierarchical side;
the two explorations are merged by one more combinatorial block, so the combinatorial side has
M + 1 blocks (Eq. "Total_Combi(M) = M + 1"). Its cost function, exactly as the paper writes it::

    S_total(M) = S_hier(N - M) + S_comb(M)
    P_total(M) = P_hier(N - M) + P_comb(M + 1)
    J(M)       = S_total(M) + 1 / P_total(M)

:func:`total_speedup`, :func:`total_power` and :func:`objective` evaluate these for one M or an
array of M (integers from 0 to N). All evaluations, here and in :mod:`.solver`, go through the
same NumPy Horner evaluation (:meth:`ModelSet.evaluate`), so two searches over the same models
compare bit-identical values.

Model sets are saved as JSON objects::

    {"format": "hybrid_rrt.planning.models/1", "source": "paper",
     "S_hier": [2.8, 0.41, 0.0019], "P_hier": [1.8, 0.17],
     "S_comb": [3.3, 5.7, 0.0, 0.021], "P_comb": [1.0, 0.79, -0.0048, 1.6e-05]}

with coefficients lowest degree first (``numpy.polynomial.Polynomial`` order). ``source`` is an
optional label; other keys are refused.

Measured rows ``(arch, n, speedup, power)`` are read by :mod:`.measurements`
(:func:`~.measurements.read_measurements`, the paper's Table as
:func:`~.measurements.paper_measurements`); :mod:`.fitting` least-squares fits the four
polynomials to them (:func:`~.fitting.fit_models`, :meth:`ModelSet.fit`).
"""

from __future__ import annotations

import json
import os

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial import polynomial as _poly

from ..checks import check_int

__all__ = [
    "SERIES",
    "ARCHS",
    "ModelSet",
    "PAPER_MODELS",
    "paper_models",
    "total_speedup",
    "total_power",
    "objective",
    "cost",
]

#: Names of the four series, in constructor order.
SERIES = ("S_hier", "P_hier", "S_comb", "P_comb")
_WHAT = {
    "S_hier": "Speed-up model S_hier",
    "P_hier": "Power model P_hier",
    "S_comb": "Speed-up model S_comb",
    "P_comb": "Power model P_comb",
}
_FORMAT = "hybrid_rrt.planning.models/1"
#: The three write-network architectures of a system (the one list: the gateware, the command
#: line and the benchmarks use it).
ARCHS = ("hierarchical", "combinatorial", "hybrid")


def _check_polynomial(name, poly):
    """Coefficients (read-only float64 array, power basis, trailing zeros trimmed) of ``poly``."""
    what = _WHAT[name]
    if not isinstance(poly, Polynomial):
        raise ValueError(f"{what} must be a polynomial, not {poly!r}")
    coef = np.asarray(poly.coef)
    if coef.size == 0:
        raise ValueError(f"{what} must have at least one coefficient")
    if np.iscomplexobj(coef):
        raise ValueError(f"{what} must have real coefficients, not {coef.tolist()!r}")
    if coef.dtype == object or not np.all(np.isfinite(coef.astype(np.float64))):
        raise ValueError(f"{what} must have finite coefficients, not {coef.tolist()!r}")
    # Default domain and window: plain powers of N.
    coef = np.asarray(poly.convert().coef, dtype=np.float64)
    if not np.all(np.isfinite(coef)):
        raise ValueError(f"{what} has a domain or window that makes its coefficients infinite")
    nz = np.flatnonzero(coef)
    coef = coef[: nz[-1] + 1] if nz.size else coef[:1]
    coef = np.array(coef, dtype=np.float64)
    coef.setflags(write=False)
    return coef


def _format_poly(coef):
    terms = []
    for k in range(len(coef) - 1, -1, -1):
        c = float(coef[k])
        if c == 0 and len(coef) > 1:
            continue
        mono = "" if k == 0 else ("N" if k == 1 else f"N^{k}")
        mag = f"{abs(c):g}"
        body = mag if mono == "" else (mono if mag == "1" else f"{mag}*{mono}")
        if not terms:
            terms.append(("-" if c < 0 else "") + body)
        else:
            terms.append(("- " if c < 0 else "+ ") + body)
    return " ".join(terms)


def _check_n(n):
    return check_int(n, "Number of modules", lo=1)


class ModelSet:
    """Speed-up and power polynomials of the hierarchical and combinatorial architectures.

    Parameters
    ----------
    s_hier, p_hier, s_comb, p_comb : numpy.polynomial.Polynomial
        The four series (any domain and window: they are converted to plain powers of N, and
        trailing zero coefficients dropped). Coefficients must be real and finite.
    source : str or None
        A label saying where the models come from (``"paper"``, a fitted file's name, ...).

    A model set is immutable: the properties return fresh copies.
    """

    def __init__(
        self,
        s_hier: Polynomial,
        p_hier: Polynomial,
        s_comb: Polynomial,
        p_comb: Polynomial,
        *,
        source: str | None = None,
    ) -> None:
        coefs = {}
        for name, poly in zip(SERIES, (s_hier, p_hier, s_comb, p_comb)):
            coefs[name] = _check_polynomial(name, poly)
        if source is not None and not isinstance(source, str):
            raise ValueError(f"Model source must be a string or None, not {source!r}")
        self._coef = coefs
        self._source = source

    # -- properties -------------------------------------------------------------------------
    @property
    def s_hier(self):
        """Speed-up of N hierarchical modules, ``S_hier(N)``."""
        return Polynomial(self._coef["S_hier"])

    @property
    def p_hier(self):
        """Power (W) of N hierarchical modules, ``P_hier(N)``."""
        return Polynomial(self._coef["P_hier"])

    @property
    def s_comb(self):
        """Speed-up of N combinatorial modules, ``S_comb(N)``."""
        return Polynomial(self._coef["S_comb"])

    @property
    def p_comb(self):
        """Power (W) of N combinatorial blocks, ``P_comb(N)``."""
        return Polynomial(self._coef["P_comb"])

    @property
    def source(self):
        return self._source

    def series(self, name):
        """The polynomial called ``name`` (one of :data:`SERIES`)."""
        if name not in SERIES:
            raise ValueError(f"Series must be one of {', '.join(SERIES)}, not {name!r}")
        return Polynomial(self._coef[name])

    def coefficients(self, name):
        """Coefficients of series ``name``, lowest degree first, as a tuple of floats."""
        self.series(name)
        return tuple(float(c) for c in self._coef[name])

    # -- evaluation -------------------------------------------------------------------------
    def evaluate(self, n, m):
        """``(S_total, P_total, J)`` at ``m`` (float64 array of M values) for ``n`` modules.

        No validation and no check of the sign of ``P_total``: this is the one evaluation every
        search uses. ``J`` is ``S_total + 1 / P_total`` as IEEE arithmetic gives it.
        """
        m = np.asarray(m, dtype=np.float64)
        h = float(n) - m
        s = _poly.polyval(h, self._coef["S_hier"]) + _poly.polyval(m, self._coef["S_comb"])
        p = _poly.polyval(h, self._coef["P_hier"]) + _poly.polyval(m + 1.0, self._coef["P_comb"])
        return s, p, cost(s, p)

    # -- persistence ------------------------------------------------------------------------
    def as_dict(self):
        """The JSON object of this model set (see the module docstring)."""
        out = {"format": _FORMAT, "source": self._source}
        for name in SERIES:
            out[name] = [float(c) for c in self._coef[name]]
        return out

    def to_json(self):
        """The model set as JSON text."""
        return json.dumps(self.as_dict(), indent=2) + "\n"

    @classmethod
    def from_dict(cls, obj, *, where="Model set"):
        """A model set from the JSON object :meth:`as_dict` gives."""
        if not isinstance(obj, dict):
            raise ValueError(f"{where} must be a JSON object, not {type(obj).__name__}")
        unknown = sorted(set(obj) - set(SERIES) - {"format", "source"})
        if unknown:
            raise ValueError(f"{where} has unknown key {unknown[0]!r}")
        fmt = obj.get("format", _FORMAT)
        if fmt != _FORMAT:
            raise ValueError(f"{where} has format {fmt!r}, expected {_FORMAT!r}")
        polys = []
        for name in SERIES:
            if name not in obj:
                raise ValueError(f"{where} has no {name} coefficients")
            coef = obj[name]
            if (
                not isinstance(coef, list)
                or not coef
                or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in coef)
            ):
                raise ValueError(
                    f"{where}: {name} must be a non-empty list of numbers, not {coef!r}"
                )
            polys.append(Polynomial([float(c) for c in coef]))
        source = obj.get("source")
        if source is not None and not isinstance(source, str):
            raise ValueError(f"{where}: source must be a string or null, not {source!r}")
        return cls(*polys, source=source)

    @classmethod
    def from_json(cls, text, *, where="Model set"):
        """A model set from JSON text."""
        try:
            obj = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{where} is not valid JSON: {exc.msg} at line {exc.lineno}") from None
        return cls.from_dict(obj, where=where)

    def save(self, path):
        """Write :meth:`to_json` to ``path``."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.to_json())
        return path

    @classmethod
    def load(cls, path):
        """Read a model set saved by :meth:`save`."""
        with open(path, encoding="utf-8") as f:
            text = f.read()
        return cls.from_json(text, where=f"Model file {os.fspath(path)!r}")

    @classmethod
    def fit(cls, data, *, degree=None, source=None):
        """Least-squares fit of the four series to measurements; see
        :func:`~.fitting.fit_models`."""
        from .fitting import fit_models  # fitting builds ModelSets: imported when used

        return fit_models(data, degree=degree, source=source).models

    # -- comparison -------------------------------------------------------------------------
    def __eq__(self, other):
        if not isinstance(other, ModelSet):
            return NotImplemented
        return all(np.array_equal(self._coef[k], other._coef[k]) for k in SERIES)

    def __hash__(self):
        return hash(tuple(tuple(self._coef[k].tolist()) for k in SERIES))

    def __repr__(self):
        body = ", ".join(f"{k}={_format_poly(self._coef[k])}" for k in SERIES)
        src = f"{self._source!r}, " if self._source is not None else ""
        return f"ModelSet({src}{body})"


#: The paper's four polynomials (Eqs. 1-4).
PAPER_MODELS = ModelSet(
    Polynomial([2.8, 0.41, 0.0019]),
    Polynomial([1.8, 0.17]),
    Polynomial([3.3, 5.7, 0.0, 0.021]),
    Polynomial([1.0, 0.79, -0.0048, 1.6e-5]),
    source="paper",
)


def paper_models() -> ModelSet:
    """The paper's model set, :data:`PAPER_MODELS`."""
    return PAPER_MODELS


def cost(speedup, power):
    """The paper's cost ``J = S + 1 / P`` of a speed-up and a power in watts (floats or
    arrays, IEEE arithmetic: no check of the sign of ``power``). Both the models' ``J(M)``
    (:meth:`ModelSet.evaluate`) and a measured design's J
    (:func:`~.solver.best_measured`) are this."""
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        return speedup + 1.0 / np.asarray(power, dtype=np.float64)


def _check_models(models):
    if models is None:
        return PAPER_MODELS
    if not isinstance(models, ModelSet):
        raise ValueError(f"Models must be a ModelSet, not {models!r}")
    return models


def _check_m(n, m):
    arr = np.asarray(m)
    if arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.integer):
        raise TypeError(f"M must be an integer or an array of integers, not {m!r}")
    if arr.size and (arr.min() < 0 or arr.max() > n):
        bad = arr.min() if arr.min() < 0 else arr.max()
        raise ValueError(f"M must be between 0 and N={n}, not {int(bad)}")
    return arr


def _scalar(x, m):
    return float(x) if np.ndim(m) == 0 else x


def total_speedup(n: int, m, *, models: ModelSet | None = None):
    """``S_total(M) = S_hier(N - M) + S_comb(M)`` for integer ``m`` (scalar or array)."""
    n = _check_n(n)
    models = _check_models(models)
    arr = _check_m(n, m)
    return _scalar(models.evaluate(n, arr)[0], m)


def _check_power(p, arr):
    bad = np.flatnonzero(~(np.atleast_1d(p) > 0))
    if bad.size:
        k = int(bad[0])
        mm = int(np.atleast_1d(arr)[k])
        raise ValueError(
            f"Total power P_total({mm}) = {float(np.atleast_1d(p)[k]):.6g} W is "
            f"not positive; the models are not physical there"
        )


def total_power(n: int, m, *, models: ModelSet | None = None):
    """``P_total(M) = P_hier(N - M) + P_comb(M + 1)`` (W) for integer ``m`` (scalar or array)."""
    n = _check_n(n)
    models = _check_models(models)
    arr = _check_m(n, m)
    return _scalar(models.evaluate(n, arr)[1], m)


def objective(n: int, m, *, models: ModelSet | None = None):
    """The paper's cost function ``J(M) = S_total(M) + 1 / P_total(M)``.

    Raises :class:`ValueError` if ``P_total`` is not positive at some requested M.
    """
    n = _check_n(n)
    models = _check_models(models)
    arr = _check_m(n, m)
    _, p, j = models.evaluate(n, arr)
    _check_power(p, arr)
    return _scalar(j, m)
