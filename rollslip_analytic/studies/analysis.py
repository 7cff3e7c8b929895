"""Steady-state metrics of a solution and parallel, resumable frequency sweeps.

Metrics
-------
:func:`steady_state_metrics` reduces a :class:`~rollslip_analytic.solution.Solution`
to the numbers of the thesis's Figs. 3-3 to 3-6 over a window ``[t0, t1]``
(by default forcing periods 1000 to 1400, the thesis's retained window):

``rms_displacement``
    ``sqrt(<(x - L)^2>)``
``rms_slip_velocity``
    ``sqrt(<vc^2>)``, ``vc = x' - R theta'`` (0 while rolling)
``rms_power``, ``mean_power``
    ``sqrt(<(P vc)^2>)`` and ``<P vc>`` of the contact power ``P vc`` (0 while
    rolling, ``mu_k m g |vc| >= 0`` while slipping)
``slip_fraction``
    the fraction of the window spent slipping
``slips_per_period``
    slip segments *starting* in ``[t0, t1)`` per forcing period.  A reversal
    (slip+ straight into slip-) starts a new slip segment and counts again.
``theta_drift``
    ``(theta(t1) - theta(t0)) / (t1 - t0)``, the mean angular velocity

where ``<f> = (1/(t1 - t0)) int_{t0}^{t1} f dt``.

Numerical method
----------------
The integrals are exact time averages evaluated by composite Gauss-Legendre
quadrature on the segments of the solution, never across a switch: every
segment's overlap with the window is cut into equal pieces no longer than
``max_piece`` forcing periods (default 1/8) and each piece gets an
``nodes``-point Gauss-Legendre rule (default 12).  Inside a segment the
integrands are analytic (sums of decaying sinusoids of the forcing and the
regime's natural frequency, their squares, and polynomials in ``t`` for
``theta``); a 12-point rule over an eighth of a period integrates their
Taylor content up to degree 23 exactly and leaves a relative error of the
order of ``(pi/4 * 2 omega_max/omega)^24 / 24!``, below 1e-15 for the thesis's
frequencies, so the result is converged to rounding (``tests/test_analysis.py``
checks that doubling the nodes or halving the pieces changes it by less than
1e-10 relative).  Each segment is evaluated with one vectorised call of its
``dense`` output; the per-segment sums are added with :func:`math.fsum`.
Sums avoid BLAS (whose rounding depends on its thread count), so a point gives
bit-identical metrics in any process: serial, a process pool or a Dask worker.
``slip_fraction`` and ``slips_per_period`` are exact (sums of segment
durations and a count).

Sweeps
------
:func:`sweep` runs one solution per ``(mu_s, omega)`` point of a grid through
any :class:`concurrent.futures.Executor` (default a process pool), optionally
recording every finished point in a :class:`~rollslip_analytic.store.SweepStore`
so that an interrupted sweep resumes where it stopped.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import sys
import time
import traceback as _traceback
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Callable, Mapping

import numpy as np

from ..model.params import DiskParams
from ..model.regimes import Regime
from ..solution import Solution
from .store import METRIC_NAMES, SweepStore, point_key, read_points_csv, write_points_csv

__all__ = ["SteadyStateMetrics", "steady_state_metrics", "SweepResult", "sweep", "sweep_point",
           "METRIC_NAMES", "THESIS_MU_S", "THESIS_OMEGAS"]

#: The static friction coefficients of the thesis's Figs. 3-3 to 3-6.
THESIS_MU_S = (0.004, 0.006, 0.008, 0.01, 10.0)

#: The default frequency grid of the figures: 201 points, 0.78 to 0.86 rad/s.
THESIS_OMEGAS = tuple(float(w) for w in np.linspace(0.78, 0.86, 201))

_GL_CACHE: dict = {}


def _gauss_legendre(n: int):
    """Nodes on [0, 1] and weights summing to 1 of the ``n``-point rule."""
    rule = _GL_CACHE.get(n)
    if rule is None:
        x, w = np.polynomial.legendre.leggauss(n)
        rule = (0.5 * (x + 1.0), 0.5 * w)
        _GL_CACHE[n] = rule
    return rule


@dataclass(frozen=True)
class SteadyStateMetrics:
    """Time-averaged steady-state quantities of a solution over a window.

    Attributes
    ----------
    rms_displacement : float
        RMS of ``x - L`` [m].
    rms_slip_velocity : float
        RMS of the contact velocity ``vc`` [m/s].
    rms_power, mean_power : float
        RMS and mean of the contact power ``P vc`` [W].
    slip_fraction : float
        Fraction of the window's time spent slipping, in ``[0, 1]``.
    slips_per_period : float
        Number of slip segments starting in ``[t_start, t_end)`` per forcing
        period (NaN when ``omega = 0``).
    theta_drift : float
        ``(theta(t_end) - theta(t_start)) / (t_end - t_start)`` [rad/s].
    t_start, t_end : float
        The window [s].
    """

    rms_displacement: float
    rms_slip_velocity: float
    rms_power: float
    mean_power: float
    slip_fraction: float
    slips_per_period: float
    theta_drift: float
    t_start: float
    t_end: float

    def to_dict(self) -> dict:
        """The seven metrics (not the window) as ``{name: float}``."""
        return {name: getattr(self, name) for name in METRIC_NAMES}


def _window(solution: Solution, t_start, t_end, periods) -> tuple[float, float]:
    T = solution.params.period
    if t_start is None or t_end is None:
        try:
            p0, p1 = periods
        except (TypeError, ValueError):
            raise ValueError(f"periods must be a pair (first, last), got {periods!r}") from None
        if not math.isfinite(T):
            raise ValueError("omega = 0 has no forcing period: give t_start and t_end explicitly")
    a = float(solution.t0 + float(p0) * T) if t_start is None else float(t_start)
    b = float(solution.t0 + float(p1) * T) if t_end is None else float(t_end)
    # Forgive the rounding of t0 + n T against the solver's own t_end.
    slack = 8 * np.finfo(float).eps * max(abs(solution.t0), abs(solution.t_end), 1.0)
    if solution.t0 - slack <= a < solution.t0:
        a = solution.t0
    if solution.t_end < b <= solution.t_end + slack:
        b = solution.t_end
    if not (math.isfinite(a) and math.isfinite(b)) or not a < b:
        raise ValueError(f"the window needs t_start < t_end, got [{a!r}, {b!r}]")
    if a < solution.t0 or b > solution.t_end:
        raise ValueError(f"the window [{a!r}, {b!r}] is outside the solution's time span "
                         f"[{solution.t0!r}, {solution.t_end!r}]")
    return a, b


def steady_state_metrics(solution: Solution, t_start: float | None = None,
                         t_end: float | None = None, *, periods=(1000, 1400), nodes: int = 12,
                         max_piece: float = 0.125) -> SteadyStateMetrics:
    """Steady-state metrics of ``solution`` over a window.

    Parameters
    ----------
    solution : Solution
        From :func:`rollslip_analytic.solve` (or any solver returning a
        :class:`Solution` with vectorised ``dense`` segments).
    t_start, t_end : float, optional
        The window [s].  Each one not given is taken from ``periods``.
    periods : pair of float
        ``(first, last)``: the default window is ``t0 + first*T`` to
        ``t0 + last*T`` with ``T = 2 pi / omega``; the default ``(1000, 1400)``
        is the thesis's (a run of ``solve(p, 1400 * p.period)`` with the first
        1000 periods discarded).  A window end that misses the solution's span
        by a few ulps (the rounding of ``n T``) is clipped to it.
    nodes : int
        Gauss-Legendre nodes per piece (see the module docstring).
    max_piece : float
        Longest quadrature piece, in forcing periods (or in seconds of
        ``(t_end - t_start)/8`` when ``omega = 0``).

    Returns
    -------
    SteadyStateMetrics

    Raises
    ------
    ValueError
        For a window outside the solution or empty, bad ``periods``, ``nodes``
        or ``max_piece``, or ``omega = 0`` without explicit times.
    """
    nodes = int(nodes)
    if nodes < 1:
        raise ValueError(f"nodes must be >= 1, got {nodes!r}")
    if not (max_piece > 0 and math.isfinite(max_piece)):
        raise ValueError(f"max_piece must be a positive number of periods, got {max_piece!r}")
    a, b = _window(solution, t_start, t_end, periods)
    p = solution.params
    T = p.period
    h_max = max_piece * (T if math.isfinite(T) else (b - a))
    xi, wi = _gauss_legendre(nodes)
    L, R, fk = p.L, p.R, p.kinetic_force

    int_y2, int_vc2, int_pw, int_pw2 = [], [], [], []
    slip_time = []
    n_slips = 0
    for seg in solution.segments:
        if seg.t_start >= b:
            break
        if seg.regime.is_slip and seg.t_start >= a:
            n_slips += 1
        lo, hi = max(seg.t_start, a), min(seg.t_end, b)
        if hi <= lo:
            continue
        if seg.regime.is_slip:
            slip_time.append(hi - lo)
        n_pieces = max(1, math.ceil((hi - lo) / h_max))
        h = (hi - lo) / n_pieces
        starts = lo + h * np.arange(n_pieces)
        tt = (starts[:, None] + h * xi[None, :]).ravel()
        weights = np.tile(wi * h, n_pieces)
        y = seg.dense(tt)
        disp = y[0] - L
        # np.sum (numpy's fixed pairwise order), never np.dot: BLAS splits long dot
        # products over threads, so its rounding would depend on the thread count of the
        # process (Dask workers run with one BLAS thread, a plain process with several).
        int_y2.append(float(np.sum(weights * (disp * disp))))
        if seg.regime is not Regime.ROLL:
            vc = y[1] - R * y[3]
            pw = seg.regime.sign * fk * vc
            int_vc2.append(float(np.sum(weights * (vc * vc))))
            int_pw.append(float(np.sum(weights * pw)))
            int_pw2.append(float(np.sum(weights * (pw * pw))))

    span = b - a
    th = solution(np.array([a, b]))[2]
    return SteadyStateMetrics(
        rms_displacement=math.sqrt(math.fsum(int_y2) / span),
        rms_slip_velocity=math.sqrt(math.fsum(int_vc2) / span),
        rms_power=math.sqrt(math.fsum(int_pw2) / span),
        mean_power=math.fsum(int_pw) / span,
        slip_fraction=math.fsum(slip_time) / span,
        slips_per_period=(n_slips * T / span) if math.isfinite(T) else math.nan,
        theta_drift=float(th[1] - th[0]) / span,
        t_start=a,
        t_end=b,
    )


# ====================================================================== sweeps
def _check_run_length(periods, discard) -> tuple[int, int]:
    try:
        periods_i, discard_i = int(periods), int(discard)
    except (TypeError, ValueError):
        raise ValueError(f"periods and discard must be integers, got {periods!r}, {discard!r}") from None
    if periods_i != periods or discard_i != discard:
        raise ValueError(f"periods and discard must be integers, got {periods!r}, {discard!r}")
    if not 0 <= discard_i < periods_i:
        raise ValueError(f"need 0 <= discard < periods, got discard={discard!r}, periods={periods!r}")
    return periods_i, discard_i


def sweep_point(params: dict, omega: float, mu_s: float, periods: int, discard: int) -> dict:
    """Compute one sweep point; the default worker of :func:`sweep`.

    A top-level function of plain data, so that it pickles to any executor.

    Parameters
    ----------
    params : dict
        ``DiskParams.to_dict()`` of the base parameters.
    omega, mu_s : float
        The point's forcing frequency and static friction coefficient (they
        replace the base values).
    periods, discard : int
        Solve for ``periods`` forcing periods from rest; average over the last
        ``periods - discard``.

    Returns
    -------
    dict
        ``{metric name: float}`` for every name in :data:`METRIC_NAMES`.
    """
    from ..exact.solver import solve

    p = DiskParams.from_dict(params).replace(omega=omega, mu_s=mu_s)
    sol = solve(p, periods * p.period)
    return steady_state_metrics(sol, periods=(discard, periods)).to_dict()


def _guarded_point(worker: Callable, params: dict, omega: float, mu_s: float, periods: int,
                   discard: int):
    """Run ``worker`` and return ``(ok, payload, elapsed)``; exceptions raised by the
    computation become ``(False, (error text, traceback), elapsed)`` so that only
    infrastructure failures (a dead worker process, a lost cluster) reach the parent
    as exceptions."""
    t0 = time.perf_counter()
    try:
        out = worker(params, omega, mu_s, periods, discard)
        metrics = {name: float(out[name]) for name in METRIC_NAMES}
    except Exception as exc:  # noqa: BLE001 - recorded per point, by design
        text = f"{type(exc).__name__}: {exc}"
        return False, (text, _traceback.format_exc()), time.perf_counter() - t0
    return True, metrics, time.perf_counter() - t0


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Metrics of a ``(mu_s, omega)`` grid.

    Attributes
    ----------
    base_params : DiskParams
        The parameters of every point except ``omega`` and ``mu_s``.
    omegas, mu_s_values : ndarray
        The grid axes (read-only float arrays).
    periods, discard : int
        Each point is a run of ``periods`` forcing periods from rest, averaged
        over the last ``periods - discard``.
    rms_displacement, rms_slip_velocity, rms_power, mean_power, slip_fraction, \
slips_per_period, theta_drift : ndarray
        Read-only arrays of shape ``(len(mu_s_values), len(omegas))``; see
        :class:`SteadyStateMetrics`.  **A failed point holds NaN** in every
        array; its error is in ``errors``.
    errors : mapping
        ``{(i_mu, j_omega): "ExceptionType: message"}`` of the failed points.
    stats : mapping
        ``n_points``, ``n_computed`` (this call), ``n_reused`` (from the store),
        ``n_errors``, ``wall_time`` [s], ``cpu_time`` (sum of the workers' wall
        times of the computed points) and ``executor`` (a description).
    """

    base_params: DiskParams
    omegas: np.ndarray
    mu_s_values: np.ndarray
    periods: int
    discard: int
    rms_displacement: np.ndarray
    rms_slip_velocity: np.ndarray
    rms_power: np.ndarray
    mean_power: np.ndarray
    slip_fraction: np.ndarray
    slips_per_period: np.ndarray
    theta_drift: np.ndarray
    errors: Mapping = field(default_factory=dict)
    stats: Mapping = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, int]:
        return (len(self.mu_s_values), len(self.omegas))

    def metric(self, name: str) -> np.ndarray:
        """The array of one metric by name."""
        if name not in METRIC_NAMES:
            raise KeyError(f"unknown metric {name!r}; known: {METRIC_NAMES}")
        return getattr(self, name)

    def point_params(self, i_mu: int, j_omega: int) -> DiskParams:
        """The full parameters of grid point ``(i_mu, j_omega)``."""
        return self.base_params.replace(omega=float(self.omegas[j_omega]),
                                        mu_s=float(self.mu_s_values[i_mu]))

    def _rows(self):
        base = self.base_params.to_dict()
        for i, mu in enumerate(self.mu_s_values):
            for j, w in enumerate(self.omegas):
                err = self.errors.get((i, j))
                row = {**base, "omega": float(w), "mu_s": float(mu), "periods": self.periods,
                       "discard": self.discard, "status": "error" if err else "ok", "error": err}
                for name in METRIC_NAMES:
                    row[name] = float(getattr(self, name)[i, j])
                yield row

    def to_csv(self, path) -> str:
        """Write the grid as CSV, one row per point, ``mu_s`` major and ``omega``
        minor (format of :func:`rollslip_analytic.store.write_points_csv`:
        every parameter field, ``periods``, ``discard``, ``status``, the seven
        metrics, ``error``; floats exact).  Returns the path."""
        return write_points_csv(path, self._rows())

    @classmethod
    def from_csv(cls, path) -> "SweepResult":
        """Read a file written by :meth:`to_csv` (exact round trip of the grid,
        the metrics and the errors; ``stats`` is empty)."""
        rows = read_points_csv(path)
        if not rows:
            raise ValueError(f"{path}: no points")
        mus = list(dict.fromkeys(r["mu_s"] for r in rows))
        omegas = list(dict.fromkeys(r["omega"] for r in rows))
        if len(rows) != len(mus) * len(omegas):
            raise ValueError(f"{path}: the rows do not form a full (mu_s, omega) grid")
        first = rows[0]
        arrays = {name: np.full((len(mus), len(omegas)), np.nan) for name in METRIC_NAMES}
        errors = {}
        for n, r in enumerate(rows):
            i, j = divmod(n, len(omegas))
            if r["mu_s"] != mus[i] or r["omega"] != omegas[j]:
                raise ValueError(f"{path}: row {n + 2} is out of grid order")
            for name in METRIC_NAMES:
                arrays[name][i, j] = r[name]
            if r["status"] == "error":
                errors[(i, j)] = r["error"] or ""
        base = _base_from_row(first)
        return cls(base_params=base, omegas=_readonly(np.array(omegas)),
                   mu_s_values=_readonly(np.array(mus)), periods=first["periods"],
                   discard=first["discard"], errors=MappingProxyType(errors),
                   stats=MappingProxyType({}),
                   **{k: _readonly(v) for k, v in arrays.items()})

    def summary_rows(self) -> list:
        """Per ``mu_s``: peak RMS displacement and its ``omega``, the slipping band
        (lowest and highest ``omega`` with ``slip_fraction > 0``), the largest RMS
        slip velocity and RMS power, and the number of failed points."""
        out = []
        for i, mu in enumerate(self.mu_s_values):
            rd = self.rms_displacement[i]
            finite = np.isfinite(rd)
            if finite.any():
                j = int(np.nanargmax(rd))
                peak, w_peak = float(rd[j]), float(self.omegas[j])
            else:
                peak = w_peak = math.nan
            slipping = np.flatnonzero(np.nan_to_num(self.slip_fraction[i]) > 0)
            band = ((float(self.omegas[slipping[0]]), float(self.omegas[slipping[-1]]))
                    if slipping.size else (math.nan, math.nan))
            out.append({
                "mu_s": float(mu), "peak_rms_displacement": peak, "omega_at_peak": w_peak,
                "slip_band_low": band[0], "slip_band_high": band[1],
                "n_slipping": int(slipping.size),
                "max_rms_slip_velocity": float(np.nanmax(self.rms_slip_velocity[i]))
                if finite.any() else math.nan,
                "max_rms_power": float(np.nanmax(self.rms_power[i])) if finite.any() else math.nan,
                "n_errors": sum(1 for (ii, _) in self.errors if ii == i),
            })
        return out

    def __repr__(self) -> str:
        return (f"SweepResult({len(self.mu_s_values)} mu_s x {len(self.omegas)} omegas, "
                f"periods={self.periods}, discard={self.discard}, {len(self.errors)} errors)")


def _base_from_row(row: Mapping) -> DiskParams:
    """Base parameters from a CSV row; the row's own ``mu_s`` may be invalid
    (an error point), so it is replaced by the valid ``max(mu_s, mu_k)``."""
    fields = {k: row[k] for k in ("m", "R", "k", "c", "L", "F", "omega", "mu_s", "mu_k", "I", "g")}
    fields["mu_s"] = max(fields["mu_s"], fields["mu_k"])
    return DiskParams.from_dict(fields)


def _as_axis(name: str, values) -> np.ndarray:
    arr = np.array(values, dtype=float).ravel()
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {values!r}")
    return arr


class _Progress:
    """tqdm when available and wanted, else a silent stand-in."""

    def __init__(self, enabled, total: int, initial: int, n_todo: int) -> None:
        if enabled is None:
            enabled = n_todo > 20 and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
        self.bar = None
        if enabled:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=total, initial=initial, unit="pt", desc="sweep",
                                dynamic_ncols=True, smoothing=0.05)

    def update(self, n: int = 1) -> None:
        if self.bar is not None:
            self.bar.update(n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _ignore_sigint() -> None:
    """Pool initializer: Ctrl-C is handled by the parent alone (it cancels the
    pending points and shuts the pool down), not by every worker at once."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _make_executor(executor, n_todo: int):
    """``(executor or None, owned, description)``; ``None`` means in-process."""
    if executor is False or (isinstance(executor, str) and executor == "serial"):
        return None, False, "serial"
    if executor is None:
        workers = max(1, min(os.cpu_count() or 1, n_todo))
        if n_todo <= 1:
            return None, False, "serial"
        pool = cf.ProcessPoolExecutor(max_workers=workers, initializer=_ignore_sigint)
        return pool, True, f"ProcessPoolExecutor({workers})"
    if isinstance(executor, cf.Executor) or hasattr(executor, "submit"):
        return executor, False, type(executor).__name__
    raise TypeError(f"executor must be a concurrent.futures.Executor, None, False or 'serial', "
                    f"got {executor!r}")


def sweep(base_params: DiskParams, omegas, mu_s_values, periods: int = 1400, discard: int = 1000,
          executor=None, store=None, progress=None, *, worker: Callable | None = None) -> SweepResult:
    """Steady-state metrics over a grid of forcing frequencies and static friction.

    Every point ``(mu_s_values[i], omegas[j])`` is an independent run of
    ``periods`` forcing periods from rest (``solve(p, periods * p.period)``),
    reduced by :func:`steady_state_metrics` over periods ``discard`` to
    ``periods``.

    Parameters
    ----------
    base_params : DiskParams
        Everything but ``omega`` and ``mu_s``, which each point replaces.
    omegas, mu_s_values : sequence of float
        The grid axes (any order; duplicates are computed once).
    periods, discard : int
        Run length and discarded transient in forcing periods,
        ``0 <= discard < periods``.
    executor : concurrent.futures.Executor, None, False or "serial"
        Where the points run.  ``None`` (default): a
        :class:`~concurrent.futures.ProcessPoolExecutor` over ``os.cpu_count()``
        workers, created and shut down here.  ``False`` or ``"serial"``: in this
        process, one after the other.  Any other ``Executor`` is used as given
        and left running, e.g. ``ProcessPoolExecutor(2)`` or a Dask cluster's
        ``client.get_executor()``.
    store : str, os.PathLike or SweepStore, optional
        A :class:`~rollslip_analytic.store.SweepStore` (or the path of one,
        opened and closed here).  Points already in it, finished or failed,
        are **not** recomputed; every point computed now is committed as soon
        as its result arrives.  An interrupted sweep is resumed by calling
        ``sweep`` again with the same arguments and store; the result is
        identical to that of an uninterrupted run.
    progress : bool or None
        Show a tqdm progress bar (silently none when tqdm is not installed).
        ``None``: only when stderr is a terminal and more than 20 points are
        to be computed.
    worker : callable, optional
        Replaces :func:`sweep_point` (same signature and return value).  It must
        be a picklable top-level function for process or distributed executors.
        A hook for tests and for alternative models; the store does not know
        about it, so do not mix workers in one store.

    Returns
    -------
    SweepResult
        A point whose computation raised holds NaN in every metric array and
        its ``"ExceptionType: message"`` in ``errors`` (the sweep goes on; the
        store keeps the traceback).  Invalid points, such as ``mu_s < mu_k``,
        fail this way rather than aborting the sweep.

    Raises
    ------
    ValueError, TypeError
        For bad arguments, before any work.
    KeyboardInterrupt
        After cancelling the pending points; the points that finished are in
        the store.
    Exception
        An infrastructure failure (e.g. ``BrokenProcessPool``) is re-raised
        after the finished points are committed.
    """
    if not isinstance(base_params, DiskParams):
        raise TypeError(f"base_params must be a DiskParams, got {type(base_params).__name__}")
    periods, discard = _check_run_length(periods, discard)
    omegas = _as_axis("omegas", omegas)
    mus = _as_axis("mu_s_values", mu_s_values)
    if (omegas < 0).any():
        raise ValueError("omegas must be >= 0")
    if not (executor is None or executor is False or executor == "serial"
            or isinstance(executor, cf.Executor) or hasattr(executor, "submit")):
        raise TypeError(f"executor must be a concurrent.futures.Executor, None, False or "
                        f"'serial', got {executor!r}")
    worker = sweep_point if worker is None else worker
    if not callable(worker):
        raise TypeError(f"worker must be callable, got {worker!r}")
    base_dict = base_params.to_dict()

    # Unique points, cheapest-last (low mu_s slips more and costs more): longest jobs first.
    points = {}
    for i in np.argsort(mus, kind="stable"):
        for j in range(len(omegas)):
            pt = (float(mus[i]), float(omegas[j]))
            if pt not in points:
                pdict = {**base_dict, "mu_s": pt[0], "omega": pt[1]}
                points[pt] = point_key(pdict, periods, discard)

    owned_store = False
    if store is not None and not isinstance(store, SweepStore):
        store = SweepStore(store)
        owned_store = True

    results: dict = {}          # point -> ("ok", metrics) | ("error", text)
    n_reused = 0
    cpu_time = 0.0
    t_wall = time.perf_counter()
    try:
        if store is not None:
            found = store.get(points.values())
            for pt, key in points.items():
                rec = found.get(key)
                if rec is not None:
                    results[pt] = ("ok", rec.metrics) if rec.ok else ("error", rec.error)
            n_reused = len(results)
        todo = [pt for pt in points if pt not in results]
        ex, owned_ex, ex_desc = _make_executor(executor, len(todo))
        bar = _Progress(progress, len(points), n_reused, len(todo))

        def record(pt, outcome):
            nonlocal cpu_time
            ok, payload, elapsed = outcome
            cpu_time += elapsed
            pdict = {**base_dict, "mu_s": pt[0], "omega": pt[1]}
            if ok:
                results[pt] = ("ok", payload)
                if store is not None:
                    store.put_result(points[pt], pdict, periods, discard, payload, elapsed)
            else:
                text, tb = payload
                results[pt] = ("error", text)
                if store is not None:
                    store.put_error(points[pt], pdict, periods, discard, text, tb, elapsed)
            bar.update()

        try:
            if ex is None:
                for pt in todo:
                    record(pt, _guarded_point(worker, base_dict, pt[1], pt[0], periods, discard))
            else:
                futures = {ex.submit(_guarded_point, worker, base_dict, pt[1], pt[0], periods,
                                     discard): pt for pt in todo}
                pending = set(futures)
                try:
                    for fut in cf.as_completed(futures):
                        pending.discard(fut)
                        record(futures[fut], fut.result())
                except BaseException:
                    for fut in pending:
                        fut.cancel()
                    if owned_ex:
                        ex.shutdown(wait=True, cancel_futures=True)
                        owned_ex = False
                    # keep whatever finished meanwhile
                    for fut in list(pending):
                        if fut.done() and not fut.cancelled() and fut.exception() is None:
                            record(futures[fut], fut.result())
                    raise
        finally:
            bar.close()
            if owned_ex:
                ex.shutdown(wait=True)
    finally:
        if owned_store:
            store.close()
    wall = time.perf_counter() - t_wall

    shape = (len(mus), len(omegas))
    arrays = {name: np.full(shape, np.nan) for name in METRIC_NAMES}
    errors = {}
    for i, mu in enumerate(mus):
        for j, w in enumerate(omegas):
            status, payload = results[(float(mu), float(w))]
            if status == "ok":
                for name in METRIC_NAMES:
                    arrays[name][i, j] = payload[name]
            else:
                errors[(i, j)] = payload
    stats = {"n_points": len(points), "n_computed": len(points) - n_reused, "n_reused": n_reused,
             "n_errors": len(errors), "wall_time": wall, "cpu_time": cpu_time,
             "executor": ex_desc}
    return SweepResult(base_params=base_params, omegas=_readonly(omegas), mu_s_values=_readonly(mus),
                       periods=periods, discard=discard, errors=MappingProxyType(errors),
                       stats=MappingProxyType(stats),
                       **{k: _readonly(v) for k, v in arrays.items()})
