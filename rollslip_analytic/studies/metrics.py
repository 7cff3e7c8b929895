"""Steady-state metrics of a solution: the numbers behind the thesis's Figs. 3-3 to 3-6.

:func:`steady_state_metrics` reduces a :class:`~rollslip_analytic.solution.Solution`
to the numbers of the thesis's Figs. 3-3 to 3-6 over a window ``[t0, t1]``
(by default forcing periods 1000 to 1400, the thesis's retained window; see
``docs/model.md``, section 8):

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

and the knee's wear and friction quantities (``docs/model.md`` section 1 for the
loading ``F(t)``, ``N(t)``):

``sliding_rolling_ratio``
    ``int |vc| dt / int |R theta'| dt``: the distance slid over the distance rolled
    (the femoral surface passing the contact, ``R`` times the total variation of
    ``theta``); 0 when nothing slides, ``inf`` when something slides and nothing rolls
``frictional_work``
    ``int mu_k N(t) |vc| dt`` per forcing period [J]: the heat of friction per cycle
    (``mean_power`` times the period)
``wear_index``
    ``int N(t) |vc| dt`` per forcing period [N m]: Archard's sliding-wear integral
    (the wear volume per cycle is a wear coefficient times it)
``peak_contact_force``
    ``max |P(t)|`` over the window [N]: ``|P_r|`` while rolling, ``mu_k N(t)`` while
    slipping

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
frequencies, so the result is converged to rounding (``tests/studies/test_metrics.py``
checks that doubling the nodes or halving the pieces changes it by less than
1e-10 relative).  All the nodes of the window are evaluated in one call of the solution's
table evaluator (the compiled kernel, for the exact solver; each segment's
``dense`` output otherwise); the integrand is summed per segment and the
per-segment sums are added with :func:`math.fsum`.
Sums avoid BLAS (whose rounding depends on its thread count), so a point gives
bit-identical metrics in any process: serial, a process pool or a Dask worker.
``slip_fraction`` and ``slips_per_period`` are exact (sums of segment
durations and a count).  The distance rolled is not a quadrature (``|theta'|`` has a
corner wherever ``theta'`` changes sign, which Gauss-Legendre integrates poorly) but
``R`` times the total variation of ``theta``: ``sum |theta(z_{k+1}) - theta(z_k)|``
over the window's segment ends and the zeros ``z_k`` of ``theta'`` inside them, each
zero bracketed by a sign change on the quadrature nodes and located by regula falsi
(``theta(z)`` is stationary there, so an error ``d`` in ``z`` moves it by
``theta'' d^2 / 2``; two zeros closer than the node spacing, a near-tangency, add a
variation of the order of their distance cubed and are not resolved).
``peak_contact_force`` is the largest ``|P|`` over the
quadrature nodes and the segment ends inside the window, refined by Brent's method
on the node's piece (``|P|`` is smooth inside a segment) to ``xtol = 1e-12`` of the
period: a lower bound of the true maximum, equal to it to rounding where the
maximum is interior to a piece.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..model.jit import kernel
from ..model.regimes import REGIME_BY_CODE
from ..model.switching import EPS
from ..solution import Solution
from . import knee
from .thesis import THESIS_DISCARD, THESIS_PERIODS

__all__ = ["SteadyStateMetrics", "steady_state_metrics", "METRIC_NAMES"]

#: The steady-state metrics of :class:`SteadyStateMetrics` (every field but the
#: window), in the column order of the store and the CSV files.
METRIC_NAMES = ("rms_displacement", "rms_slip_velocity", "rms_power", "mean_power",
                "slip_fraction", "slips_per_period", "theta_drift", "sliding_rolling_ratio",
                "frictional_work", "wear_index", "peak_contact_force")

_GL_CACHE: dict = {}


def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes on [0, 1] and weights summing to 1 of the ``n``-point rule (cached)."""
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
    sliding_rolling_ratio : float
        Distance slid ``int |vc| dt`` over distance rolled ``int |R theta'| dt``
        (0 when nothing slides, ``inf`` when nothing rolls).
    frictional_work : float
        ``int mu_k N(t) |vc| dt`` per forcing period [J] (per window for
        ``omega = 0``).
    wear_index : float
        ``int N(t) |vc| dt`` per forcing period [N m] (Archard; per window for
        ``omega = 0``).
    peak_contact_force : float
        ``max |P(t)|`` over the window [N].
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
    sliding_rolling_ratio: float
    frictional_work: float
    wear_index: float
    peak_contact_force: float
    t_start: float
    t_end: float

    def to_dict(self) -> dict:
        """The metrics (not the window).

        Returns
        -------
        dict
            ``{name: float}`` for every name of :data:`METRIC_NAMES`.
        """
        return {name: getattr(self, name) for name in METRIC_NAMES}


@kernel(allocates=True)
def _run_sums(values: np.ndarray, cuts: np.ndarray) -> np.ndarray:
    """The sums of ``values`` over the runs starting at ``cuts``, each in index order
    (compiled, no fastmath: the same bits in every process, whatever the alignment of
    the arrays, which NumPy's vectorised reductions depend on)."""
    out = np.zeros(cuts.size)
    for r in range(cuts.size):
        end = cuts[r + 1] if r + 1 < cuts.size else values.size
        acc = 0.0
        for j in range(cuts[r], end):
            acc += values[j]
        out[r] = acc
    return out


def _per_segment(values: np.ndarray, cuts: Any) -> list[float]:
    """The sums of ``values`` over the runs starting at ``cuts`` (one per segment)."""
    if not len(cuts):
        return []
    return _run_sums(np.ascontiguousarray(values),
                     np.asarray(cuts, dtype=np.int64)).tolist()


def _window(solution: Solution, t_start: float | None, t_end: float | None,
            periods: Sequence[float]) -> tuple[float, float]:
    """The window ``[a, b]`` of :func:`steady_state_metrics`, checked against the solution."""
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
    slack = 8 * EPS * max(abs(solution.t0), abs(solution.t_end), 1.0)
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
                         t_end: float | None = None, *,
                         periods: Sequence[float] = (THESIS_DISCARD, THESIS_PERIODS),
                         nodes: int = 12,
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
    L, R = p.L, p.R

    tab = solution.table
    ts, te, code = tab.t_start, tab.t_end, tab.regime
    first = int(np.searchsorted(te, a, side="right"))      # the first segment ending after a
    last = int(np.searchsorted(ts, b, side="left"))         # segments starting before b
    sl = slice(first, max(first, last))
    lo, hi = np.maximum(ts[sl], a), np.minimum(te[sl], b)
    sign = np.array([r.sign for r in REGIME_BY_CODE])[code[sl]]
    slip = sign != 0
    n_slips = int(np.count_nonzero(slip & (ts[sl] >= a)))
    live = hi > lo
    slip_time = (hi - lo)[slip & live].tolist()
    seg = np.flatnonzero(live) + first                     # segments with a quadrature
    lo, hi, sign = lo[live], hi[live], sign[live]
    n_pieces = np.maximum(1, np.ceil((hi - lo) / h_max)).astype(np.int64)
    h = (hi - lo) / n_pieces
    # every piece of every segment, as in a loop over segments: lo + h k, then its nodes
    piece_seg = np.repeat(np.arange(seg.size), n_pieces)
    k = np.arange(piece_seg.size) - np.repeat(np.cumsum(n_pieces) - n_pieces, n_pieces)
    hp = h[piece_seg]
    starts = lo[piece_seg] + hp * k
    tt = (starts[:, None] + hp[:, None] * xi[None, :]).ravel()
    weights = (wi[None, :] * hp[:, None]).ravel()
    node_seg = np.repeat(piece_seg, xi.size)
    y = solution.states_in(seg[node_seg], tt)
    disp = y[0] - L
    slipping = sign[node_seg] != 0
    vc = np.where(slipping, y[1] - R * y[3], 0.0)
    normal = knee.normal_at(p, tt)
    fk = p.kinetic_force if normal is None else p.mu_k * normal
    pw = (sign[node_seg] * fk) * vc
    avc = np.abs(vc)
    wear = avc * (p.normal_load if normal is None else normal)
    cuts: Any = np.concatenate(([0], np.cumsum(n_pieces * xi.size)[:-1])) if seg.size else []
    # one sum per segment in index order (never a BLAS dot, nor a vectorised reduction:
    # their rounding depends on thread counts and alignment), then an exact sum over them
    int_y2 = _per_segment(weights * (disp * disp), cuts)
    int_vc2 = _per_segment(weights * (vc * vc), cuts)
    int_pw = _per_segment(weights * pw, cuts)
    int_pw2 = _per_segment(weights * (pw * pw), cuts)
    slid = math.fsum(_per_segment(weights * avc, cuts))
    ends = knee.segment_ends(solution, seg, lo, hi)
    rolled_d = R * knee.theta_variation(solution, seg, sign, ends, n_pieces * xi.size, tt, y[3])
    int_wear = math.fsum(_per_segment(weights * wear, cuts))

    span = b - a
    cycles = span / T if math.isfinite(T) else 1.0
    th = solution(np.array([a, b]))[2]
    peak = knee.peak_contact_force(solution, seg, sign, ends, piece_seg, starts, hp, xi.size,
                                   tt, y, slipping, fk)
    return SteadyStateMetrics(
        rms_displacement=math.sqrt(math.fsum(int_y2) / span),
        rms_slip_velocity=math.sqrt(math.fsum(int_vc2) / span),
        rms_power=math.sqrt(math.fsum(int_pw2) / span),
        mean_power=math.fsum(int_pw) / span,
        slip_fraction=math.fsum(slip_time) / span,
        slips_per_period=(n_slips * T / span) if math.isfinite(T) else math.nan,
        theta_drift=float(th[1] - th[0]) / span,
        sliding_rolling_ratio=(0.0 if slid == 0.0 else
                               (slid / rolled_d if rolled_d > 0.0 else math.inf)),
        frictional_work=math.fsum(int_pw) / cycles,
        wear_index=int_wear / cycles,
        peak_contact_force=peak,
        t_start=a,
        t_end=b,
    )
