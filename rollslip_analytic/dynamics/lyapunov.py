"""Lyapunov exponents of the reduced flow from the exact tangent dynamics.

The reduced state ``z = (x, x', theta')`` is carried by one exact run
(:func:`~rollslip_analytic.exact.solver.solve`, streamed chunk by chunk, so a run
of any length takes constant memory) and a basis of three tangent vectors by the
exact segment transition matrices and the saltation matrices of every switch
(:mod:`rollslip_analytic.dynamics.tangent`).  Once per forcing period the basis is
renormalised by a QR decomposition (Benettin's method); the logs of the diagonal
of ``R`` are the period's stretching factors.

* **Alignment.**  The basis is propagated (and renormalised) through the transient
  too, so that by the start of the measured window it is aligned with the
  Oseledets directions: on a periodic orbit the exponents then come out as
  ``log|mu| / (k T)`` up to the orbit's own convergence.
* **Rolling sections.**  The rolling transition matrix keeps an off-manifold
  component (``vc = x' - R theta'``) with multiplier 1, so rounding would feed a
  spurious neutral direction over long rolling stretches.  At every section that
  falls inside a roll the basis is projected onto the rolling manifold with the
  stick's saltation matrix.
* **Collapse.**  A stick maps the 3-D tangent space onto the 2-D rolling manifold
  (rank 2), and so does the projection at a rolling section: the tangent map of
  any window with a roll phase has determinant 0, and its smallest exponent is
  reported as ``-inf`` (exactly; not the large negative number rounding leaves).
* **Uncertainty.**  ``stderr`` is the standard error of batch means: the measured
  window is cut into ``batches`` equal batches of periods, each batch gives an
  estimate, and ``stderr = std(batch estimates) / sqrt(batches)``.

See ``docs/model.md`` sections 3, 5 and 6 for the model and its switching rules.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..exact.solver import solve
from ..model.inputs import check_params, check_state
from ..model.params import DiskParams, finite_real
from ..model.switching import END_REASON_CODE, EndReason
from .poincare import _check_int
from .tangent import saltation_slip_roll, segment_matrices, switch_saltation

__all__ = ["LyapunovResult", "lyapunov_exponents"]

_STICK = END_REASON_CODE[EndReason.STICK]
#: Renormalise inside a period when an entry of the basis grows beyond this (a run
#: of near-grazing slip onsets could otherwise overflow within one period).
_GROWTH_LIMIT = 1e100


@dataclass(frozen=True, eq=False)
class LyapunovResult:
    """The Lyapunov spectrum of the reduced flow, with its uncertainty.

    Attributes
    ----------
    exponents : numpy.ndarray
        Shape ``(3,)``, largest first [1/s].  ``-inf`` for the direction a stick (or
        a rolling section) collapses when the measured window has a roll phase.
    stderr : numpy.ndarray
        Shape ``(3,)``: standard errors from batch means [1/s]; ``0.0`` for a
        ``-inf`` exponent (the collapse is exact).
    running : numpy.ndarray
        Shape ``(periods, 3)``: the estimate after each measured period, in the
        order of the QR columns (for a convergence plot).
    periods : int
        Measured forcing periods.
    transient_periods : int
        Periods run (and used to align the tangent basis) before measuring.
    period : float
        The forcing period ``T`` [s].
    batches : int
        Number of batches behind ``stderr``.
    collapsed_periods : int
        Measured periods with a stick or a rolling section (a collapse).
    n_segments : int
        Segments of the whole run (transient included).
    y_end : tuple of 4 floats
        The full state at the end of the run.
    t_end : float
        The end time of the run [s].
    wall_time : float
        Seconds of wall time taken.
    params : DiskParams

    Notes
    -----
    Frozen: the arrays are read-only.  Compared by identity (arrays have no single
    truth value).
    """

    exponents: np.ndarray
    stderr: np.ndarray
    running: np.ndarray = field(repr=False)
    periods: int
    transient_periods: int
    period: float
    batches: int
    collapsed_periods: int
    n_segments: int
    y_end: tuple
    t_end: float
    wall_time: float
    params: DiskParams = field(repr=False)

    def __post_init__(self) -> None:
        for name in ("exponents", "stderr", "running"):
            getattr(self, name).flags.writeable = False

    @property
    def largest(self) -> float:
        """The largest exponent [1/s]."""
        return float(self.exponents[0])

    @property
    def sum_finite(self) -> float:
        """The sum of the finite exponents [1/s]."""
        e = self.exponents
        return float(e[np.isfinite(e)].sum())


class _Tangent:
    """The tangent basis carried along a streamed exact run (one chunk at a time)."""

    def __init__(self, params: DiskParams, t0: float, T: float, transient: int,
                 periods: int) -> None:
        self.params = params
        self.sm = segment_matrices(params)
        self.S_SR = saltation_slip_roll(params)
        self.Q = np.eye(3)
        self.t = t0
        self.t0, self.T = t0, T
        self.k = 1                      # index of the next section (time t0 + k T)
        self.transient, self.total = transient, transient + periods
        self.logs = np.zeros((periods, 3))
        self.collapsed = np.zeros(periods, dtype=bool)
        self.pending = np.zeros(3)      # logs of renormalisations inside the period
        self.collapse_now = False
        self.n_segments = 0

    def _propagate(self, code: int, t_to: float) -> None:
        if t_to > self.t:
            self.Q = self.sm.matrix(code, t_to - self.t) @ self.Q
            self.t = t_to

    def _qr(self) -> np.ndarray:
        q, r = np.linalg.qr(self.Q)
        d = np.diag(r).copy()
        sign = np.where(d < 0.0, -1.0, 1.0)
        self.Q = q * sign
        with np.errstate(divide="ignore"):
            return np.log(np.abs(d))

    def _section(self, code: int) -> None:
        if code == 0:               # a rolling section: project onto the manifold
            self.Q = self.S_SR @ self.Q
            self.collapse_now = True
        logs = self._qr() + self.pending
        j = self.k - self.transient - 1
        if j >= 0:
            self.logs[j] = logs
            self.collapsed[j] = self.collapse_now
        self.pending[:] = 0.0
        self.collapse_now = False
        self.k += 1

    def feed(self, chunk: dict[str, np.ndarray]) -> None:
        """Carry the basis through one chunk of segments of :func:`solve`."""
        ts, te = chunk["t_start"], chunk["t_end"]
        regimes, reasons, y_end = chunk["regime"], chunk["end_reason"], chunk["y_end"]
        params = self.params
        for i in range(ts.size):
            code, t1 = int(regimes[i]), float(te[i])
            t_sec = self.t0 + self.k * self.T
            while self.k <= self.total and t_sec <= t1:
                self._propagate(code, t_sec)
                self._section(code)
                t_sec = self.t0 + self.k * self.T
            self._propagate(code, t1)
            why = int(reasons[i])
            S = switch_saltation(params, code, why, t1, y_end[i])
            if S is not None:
                self.Q = S @ self.Q
                self.collapse_now |= why == _STICK
                if np.abs(self.Q).max() > _GROWTH_LIMIT:
                    self.pending += self._qr()
            self.n_segments += 1


def _finish(tg: _Tangent, batches: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    logs, collapsed, T = tg.logs, tg.collapsed, tg.T
    n = logs.shape[0]
    finite_logs = np.where(np.isfinite(logs), logs, 0.0)
    cum = np.cumsum(finite_logs, axis=0)
    elapsed = T * np.arange(1, n + 1)[:, None]
    running = cum / elapsed
    hit = np.flatnonzero(collapsed)
    if hit.size:
        running[hit[0]:, 2] = -np.inf
    exps = running[-1].copy()
    size = n // batches
    means = finite_logs[:size * batches].reshape(batches, size, 3).sum(axis=1) / (size * T)
    err = means.std(axis=0, ddof=1) / math.sqrt(batches)
    if hit.size:
        err[2] = 0.0
    order = np.argsort(-exps, kind="stable")
    return exps[order], err[order], running, int(collapsed.sum())


def lyapunov_exponents(params: DiskParams, periods: int = 2000, transient_periods: int = 500,
                       y0: Any = None, *, phase: float = 0.0,
                       batches: int | None = None) -> LyapunovResult:
    """The Lyapunov spectrum of the reduced flow ``(x, x', theta')``.

    Parameters
    ----------
    params : DiskParams
        Needs ``omega > 0`` (the renormalisation is once per forcing period).
    periods : int
        Forcing periods measured, ``>= 2``.
    transient_periods : int
        Forcing periods run first, ``>= 0``: they carry the state onto the attractor
        and align the tangent basis, and are not measured.
    y0 : sequence of 4 floats, optional
        ``(x, x', theta, theta')`` at the start; default rest at ``x = L``.
    phase : float
        The run starts at ``t = phase T`` (a fraction of the period in ``[0, 1)``);
        the renormalisations are at ``(n + phase) T``.
    batches : int, optional
        Batches for ``stderr``, ``2 <= batches <= periods``; default
        ``min(20, periods)``.

    Returns
    -------
    LyapunovResult
        Exponents largest first [1/s], ``-inf`` where a stick collapses a direction.

    Raises
    ------
    ValueError
        For bad arguments (named, with the value), before any work.
    FloatingPointError
        When the run crosses an exactly tangential switch (no derivative there).

    Notes
    -----
    A time-average over a finite run: on a chaotic attractor the estimate converges
    like ``1/sqrt(periods)`` (see ``stderr`` and ``running``); on a periodic orbit it
    reaches ``log|mu| / (k T)`` once the transient has converged onto the orbit.

    Examples
    --------
    The thesis's periodic roll-slip case: two finite exponents (``log|mu| / T`` of
    the orbit's multipliers) and the stick's ``-inf``.

    >>> from rollslip_analytic import DiskParams
    >>> res = lyapunov_exponents(DiskParams.thesis(omega=0.815, mu_s=0.004), periods=200,
    ...                          transient_periods=1000)
    >>> [round(float(e), 4) for e in res.exponents]
    [-0.0133, -0.2927, -inf]
    """
    check_params(params)
    if not params.omega > 0.0:
        raise ValueError(f"lyapunov_exponents needs a forcing frequency omega > 0, got "
                         f"omega={params.omega!r}")
    periods = _check_int("periods", periods, 2)
    transient_periods = _check_int("transient_periods", transient_periods, 0)
    ph = finite_real("phase", phase)
    if not 0.0 <= ph < 1.0:
        raise ValueError(f"phase must be a fraction of the period in [0, 1), got {phase!r}")
    if batches is None:
        batches = min(20, periods)
    batches = _check_int("batches", batches, 2)
    if batches > periods:
        raise ValueError(f"batches must be at most periods={periods}, got {batches!r}")
    y = check_state(params, y0)
    wall = time.perf_counter()
    T = 2.0 * math.pi / params.omega
    t0 = ph * T
    total = transient_periods + periods
    tg = _Tangent(params, t0, T, transient_periods, periods)
    sol = solve(params, t0 + total * T, y0=y, t0=t0, keep=tg.feed)
    if tg.k <= tg.total:   # the last section sits at the run's end (rounding of its time)
        tg._section(int(sol.table.regime[-1]))
    exps, err, running, n_coll = _finish(tg, batches)
    return LyapunovResult(exps, err, running, periods, transient_periods, T, batches, n_coll,
                          tg.n_segments, tuple(float(v) for v in sol.table.y_end[-1]),
                          float(sol.table.t_end[-1]), time.perf_counter() - wall, params)
