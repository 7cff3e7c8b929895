"""The plain-loop competitors and how their switches are counted against the reference.

The competitor itself, :func:`rollslip_analytic.check.plain_ivp.plain_solve_ivp`,
is the ``solve_ivp`` event loop a user would write without the package's care
(no grazing scan, no tie band, the obvious switching decision); a
:class:`PlainConfig` is one method and tolerance of it.

Counting switches
-----------------
A switch is a change of regime with its kind (``"roll>slip+"``...).  A run's
switches are matched to the reference's by
:func:`~rollslip_analytic.bench.compare.match_switches` (order-preserving,
equal kinds, times within ``tol``); :func:`count_switches` reports reference
switches without a partner as *missed* and run switches without one as
*spurious*.  :func:`match_tolerance` picks ``tol`` as the smaller of a quarter
forcing period (the tolerance of the main benchmark) and half the shortest
time between two consecutive reference switches of the same kind: then a run
switch lies within ``tol`` of at most one reference switch of its kind, so a
switch cannot be credited to the wrong partner, while the event-time error of
a switch that was detected (below a millisecond at the tolerances benchmarked,
unless the run has drifted off the reference trajectory) stays far inside it.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .compare import match_switches

__all__ = ["PlainConfig", "plain_configs", "match_tolerance", "count_switches"]


@dataclasses.dataclass(frozen=True)
class PlainConfig:
    """One plain-loop competitor.

    Attributes
    ----------
    method : str
        ``solve_ivp`` method (``"DOP853"``, ``"RK45"``).
    rtol : float
        Relative tolerance; the absolute tolerances are ``rtol`` times a scale
        per state component (:func:`~rollslip_analytic.check.numeric.default_atol`,
        the same scales as the package's own ODE check).
    """

    method: str
    rtol: float

    @property
    def name(self) -> str:
        """Label in tables, e.g. ``"plain DOP853 1e-08"``."""
        return f"plain {self.method} {self.rtol:.0e}"

    def to_dict(self) -> dict:
        """``name``, ``method``, ``rtol`` as a JSON-ready dict."""
        return {"name": self.name, "method": self.method, "rtol": self.rtol}


def plain_configs(rtols: Sequence[float] = (1e-6, 1e-8, 1e-10),
                  methods: Sequence[str] = ("DOP853", "RK45")) -> list[PlainConfig]:
    """Every method at every relative tolerance.

    Parameters
    ----------
    rtols : sequence of float
    methods : sequence of str

    Returns
    -------
    list of PlainConfig
        Method-major order.
    """
    return [PlainConfig(m, float(r)) for m in methods for r in rtols]


def match_tolerance(t_ref: ArrayLike, k_ref: Sequence[str], period: float) -> float:
    """The matching tolerance of the module docstring.

    Parameters
    ----------
    t_ref : array_like
        Reference switch times, increasing.
    k_ref : sequence of str
        Their kinds.
    period : float
        Forcing period [s].

    Returns
    -------
    float
        ``min(period / 4, gap / 2)`` [s], ``gap`` the shortest time between
        two consecutive reference switches of the same kind (``period / 4``
        when no kind occurs twice).
    """
    t_ref = np.asarray(t_ref, dtype=float)
    last: dict[str, float] = {}
    gap = math.inf
    for t, k in zip(t_ref.tolist(), k_ref):
        if k in last:
            gap = min(gap, t - last[k])
        last[k] = t
    return min(0.25 * period, 0.5 * gap)


def count_switches(t_ref: ArrayLike, k_ref: Sequence[str], t_run: ArrayLike,
                   k_run: Sequence[str], tol: float) -> dict:
    """Missed and spurious switches of a run against the reference.

    Parameters
    ----------
    t_ref, t_run : array_like
        Switch times, increasing [s].
    k_ref, k_run : sequence of str
        Switch kinds.
    tol : float
        Largest time difference of a matched pair [s].

    Returns
    -------
    dict
        ``n_ref``, ``n_run``, ``n_matched``, ``missed`` (reference switches
        without a partner), ``spurious`` (run switches without one), ``dt_max``
        and ``dt_median`` (over matched pairs, ``None`` without any),
        ``n_agree`` (leading switches matched one to one, in order, before the
        first miss or spurious switch) and ``t_diverge`` (reference time of the
        first that is not; ``None`` if all agree).
    """
    t_ref = np.asarray(t_ref, dtype=float)
    t_run = np.asarray(t_run, dtype=float)
    pairs = match_switches(t_ref, k_ref, t_run, k_run, tol)
    dts = np.array([abs(t_run[j] - t_ref[i]) for i, j in pairs], dtype=float)
    n_agree = 0
    for n, (i, j) in enumerate(pairs):
        if i != n or j != n:
            break
        n_agree += 1
    return {"n_ref": int(t_ref.size), "n_run": int(t_run.size), "n_matched": len(pairs),
            "missed": int(t_ref.size - len(pairs)), "spurious": int(t_run.size - len(pairs)),
            "dt_max": float(dts.max()) if dts.size else None,
            "dt_median": float(np.median(dts)) if dts.size else None,
            "n_agree": n_agree,
            "t_diverge": float(t_ref[n_agree]) if n_agree < t_ref.size else None}
