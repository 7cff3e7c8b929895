"""Exact tangent dynamics of the roll-slip disk: segment and saltation matrices.

The reduced state is ``z = (x, v, W)`` with ``v = x'`` and ``W = theta'`` (``theta``
is cyclic and never enters the dynamics).  Inside every regime the motion is linear
with constant coefficients, so a perturbation ``dz`` is carried over a segment of
duration ``D`` by an exact state-transition matrix; at a switch it is mapped by a
saltation matrix (there is no state jump, only the vector field jumps).

* **Segment matrices** (:func:`segment_matrix`) are built from the closed form's own
  2x2 transition matrix of ``(x - L, x')``
  (:meth:`~rollslip_analytic.exact.closed_form.ClosedForm.transition_matrix`, every
  damping case):

  - slip: ``[[Phi2, 0], [0, 1]]`` (``W`` changes at the constant rate
    ``s mu_k m g R / I``, whatever ``z``);
  - roll: ``[[Phi2, 0], [(row_v(Phi2) - (0, 1)) / R, 1]]`` (``W = W0 + (v - v0)/R``).
    This keeps an off-manifold component ``dvc = dv - R dW`` unchanged.

* **Saltation matrices** ``S = I + (f+ - f-) grad(h)^T / hdot-`` with
  ``det S = hdot+ / hdot-``.  With the friction-impulse direction
  ``n = (0, 1/m, -R/I)`` and ``grad vc = (0, 1, -R)`` (``grad vc . n = 1/(m (1 - gamma))``),
  and ``f_s - f_R = (P_r - s mu_k m g) n`` at any state:

  - roll -> slip ``s`` (:func:`saltation_roll_slip`):
    ``I - [(1 - gamma)(mu_s m g - mu_k m g) / (s dP_r/dt)] n (k, c, 0)``, the rate
    ``dP_r/dt`` taken along the roll; it grows without bound at a graze;
  - slip -> roll (:func:`saltation_slip_roll`): ``I - n grad(vc)^T / (grad vc . n)``,
    the oblique projection onto the rolling manifold ``vc = 0`` along ``n`` (rank 2,
    independent of state, time and friction);
  - reversal ``s -> -s`` (:func:`saltation_reversal`):
    ``I + [2 s mu_k m g / (P_r - s mu_k m g)] n grad(vc)^T / (grad vc . n)``, whose
    eigenvalue along ``n`` is ``(|P_r| - mu_k m g) / (|P_r| + mu_k m g)``.

:func:`flow_matrix` multiplies them along an exact run (a
:class:`~rollslip_analytic.solution.Solution`): ``Phi_N S_{N-1} ... S_1 Phi_1``.
The forces (``P_r`` and its rate) come from :mod:`rollslip_analytic.model.forces`
and the slip direction at an onset from the rulebook
(:mod:`rollslip_analytic.model.switching`); see ``docs/model.md``, sections 3, 5
and 6.
"""

from __future__ import annotations

from typing import Any, cast

import numpy as np

from ..exact.closed_form import ClosedForm
from ..model.forces import normal_load, rolling_force, rolling_force_and_rate
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE, REGIME_CODE, Regime
from ..model.switching import END_REASON_CODE, EndReason, slip_onset_regime
from ..solution import Solution

__all__ = ["SegmentMatrices", "segment_matrices", "impulse_direction", "contact_gradient",
           "roll_embedding", "saltation_roll_slip", "saltation_slip_roll", "saltation_reversal",
           "switch_saltation", "flow_matrix"]

_ONSET = END_REASON_CODE[EndReason.SLIP_ONSET]
_STICK = END_REASON_CODE[EndReason.STICK]
_REVERSAL = END_REASON_CODE[EndReason.REVERSAL]
_T_END = END_REASON_CODE[EndReason.T_END]
_SIGN = (0, 1, -1)   # slip direction by regime code (0 roll, 1 slip+, 2 slip-)


def impulse_direction(params: DiskParams) -> np.ndarray:
    """``n = (0, 1/m, -R/I)``: how a friction impulse moves ``(x, v, W)``.

    At any state the slip field minus the rolling field is ``(P_r - s mu_k m g) n``.

    Returns
    -------
    numpy.ndarray
        Shape ``(3,)``.
    """
    return np.array([0.0, 1.0 / params.m, -params.R / cast(float, params.I)])


def contact_gradient(params: DiskParams) -> np.ndarray:
    """``grad vc = (0, 1, -R)``, the gradient of ``vc = v - R W`` in ``(x, v, W)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(3,)``.
    """
    return np.array([0.0, 1.0, -params.R])


def roll_embedding(params: DiskParams) -> np.ndarray:
    """The tangent of the rolling manifold ``W = v/R`` in coordinates ``(x, v)``:
    ``[[1, 0], [0, 1], [0, 1/R]]``, shape ``(3, 2)``."""
    return np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0 / params.R]])


class SegmentMatrices:
    """The exact segment transition matrices of one parameter set.

    Holds one :class:`~rollslip_analytic.exact.closed_form.ClosedForm` per regime (the
    homogeneous part, hence the transition matrix, does not depend on the start
    state) and assembles the 3x3 matrices of ``(x, v, W)``.

    Parameters
    ----------
    params : DiskParams
    """

    __slots__ = ("params", "_cf", "_R")

    def __init__(self, params: DiskParams) -> None:
        self.params = params
        y = (params.L, 0.0, 0.0, 0.0)
        self._cf = tuple(ClosedForm(params, r, 0.0, y, vc_start=0.0) for r in REGIME_BY_CODE)
        self._R = params.R

    def phi2(self, code: int, duration: float) -> np.ndarray:
        """The 2x2 transition matrix of ``(x - L, x')`` over ``duration`` [s] in the
        regime of integer code ``code`` (0 roll, 1 slip+, 2 slip-)."""
        return self._cf[code].transition_matrix(duration)

    def matrix(self, code: int, duration: float) -> np.ndarray:
        """The 3x3 transition matrix of ``(x, v, W)`` over ``duration`` [s].

        Parameters
        ----------
        code : int
            Regime code: 0 roll, 1 slip+, 2 slip-.
        duration : float
            Segment-local time [s], ``>= 0``.

        Returns
        -------
        numpy.ndarray
            Shape ``(3, 3)``: roll ``[[Phi2, 0], [(row_v(Phi2) - (0, 1))/R, 1]]``,
            slip ``[[Phi2, 0], [0, 1]]``.
        """
        p2 = self.phi2(code, duration)
        out = np.zeros((3, 3))
        out[:2, :2] = p2
        out[2, 2] = 1.0
        if code == 0:
            out[2, 0] = p2[1, 0] / self._R
            out[2, 1] = (p2[1, 1] - 1.0) / self._R
        return out


_CACHE: dict[DiskParams, SegmentMatrices] = {}


def segment_matrices(params: DiskParams) -> SegmentMatrices:
    """The (cached) :class:`SegmentMatrices` of ``params``."""
    sm = _CACHE.get(params)
    if sm is None:
        if len(_CACHE) > 64:
            _CACHE.clear()
        sm = _CACHE[params] = SegmentMatrices(params)
    return sm


def _limits(params: DiskParams, t: float) -> tuple[float, float, float]:
    """``(mu_s N(t), mu_k N(t), mu_s dN/dt)``: the constants ``static_limit``,
    ``kinetic_force`` and 0 for a constant normal load."""
    if not params.varying_load:
        return params.static_limit, params.kinetic_force, 0.0
    n, nd, _ = normal_load(params, t)
    return params.mu_s * n, params.mu_k * n, params.mu_s * nd


def _projector_term(params: DiskParams) -> np.ndarray:
    """``n grad(vc)^T / (grad vc . n)``."""
    n, g = impulse_direction(params), contact_gradient(params)
    return np.outer(n, g) / float(g @ n)


def saltation_roll_slip(params: DiskParams, t: float, x: float, v: float, s: int) -> np.ndarray:
    """Saltation matrix of a roll -> slip ``s`` switch at time ``t`` and state ``(x, v)``.

    ``S = I - [(1 - gamma)(mu_s - mu_k) N(t) / (s dP_r/dt - mu_s dN/dt)] n (k, c, 0)``,
    with ``dP_r/dt`` the rolling force's rate along the roll
    (:func:`~rollslip_analytic.model.forces.rolling_force_and_rate`) and ``N(t)`` the
    normal load (``m g`` by default, ``dN/dt = 0``): the denominator is the rate at
    which the gap ``s P_r - mu_s N(t)`` crosses zero.

    Parameters
    ----------
    params : DiskParams
    t, x, v : float
        Switch time [s], position [m] and velocity [m/s].
    s : int
        Slip direction, ``+1`` or ``-1``.

    Returns
    -------
    numpy.ndarray
        Shape ``(3, 3)``.

    Raises
    ------
    FloatingPointError
        When the gap's rate is exactly zero (a tangential onset: the switch is not
        transversal and the flow has no derivative there).
    """
    _, dP = rolling_force_and_rate(params, t, x, v)
    thr, fk, dthr = _limits(params, t)
    rate = s * dP - dthr
    if rate == 0.0:
        raise FloatingPointError(
            f"roll -> slip switch at t={t!r}, x={x!r}, x_dot={v!r} is tangential "
            f"(s dP_r/dt - mu_s dN/dt = 0): the saltation matrix does not exist")
    coef = params.one_minus_gamma * (thr - fk) / rate
    return np.eye(3) - coef * np.outer(impulse_direction(params),
                                       np.array([params.k, params.c, 0.0]))


def saltation_slip_roll(params: DiskParams) -> np.ndarray:
    """Saltation matrix of a slip -> roll switch (a stick):
    ``[[1, 0, 0], [0, gamma, (1 - gamma) R], [0, gamma/R, 1 - gamma]]``.

    The oblique projection onto the rolling manifold along ``n``: independent of
    state, time, slip direction and friction, rank 2, and it conserves
    ``m R v + I W`` (the angular momentum about the contact point).

    Returns
    -------
    numpy.ndarray
        Shape ``(3, 3)``.
    """
    return np.eye(3) - _projector_term(params)


def saltation_reversal(params: DiskParams, t: float, x: float, v: float, s: int) -> np.ndarray:
    """Saltation matrix of a slip reversal ``s -> -s`` at time ``t`` and state ``(x, v)``.

    ``S = I + [2 s mu_k N(t) / (P_r - s mu_k N(t))] n grad(vc)^T / (grad vc . n)``, with
    ``P_r`` from :func:`~rollslip_analytic.model.forces.rolling_force` and the normal
    load ``N(t)`` (``m g`` by default).

    Parameters
    ----------
    params : DiskParams
    t, x, v : float
        Switch time [s], position [m] and velocity [m/s].
    s : int
        Direction of the slip that ends, ``+1`` or ``-1``.

    Returns
    -------
    numpy.ndarray
        Shape ``(3, 3)``.

    Raises
    ------
    FloatingPointError
        When ``P_r = s mu_k m g`` (``vc`` stationary at the switch: not transversal).
    """
    fk = _limits(params, t)[1]
    den = rolling_force(params, t, x, v) - s * fk
    if den == 0.0:
        raise FloatingPointError(
            f"reversal at t={t!r}, x={x!r}, x_dot={v!r} is tangential (P_r = s mu_k m g): "
            f"the saltation matrix does not exist")
    return np.eye(3) + (2.0 * s * fk / den) * _projector_term(params)


def switch_saltation(params: DiskParams, regime: Regime | int, end_reason: EndReason | int,
                     t: float, y_end: Any) -> np.ndarray | None:
    """The saltation matrix at the end of a segment, or ``None`` for the end of a run.

    Parameters
    ----------
    params : DiskParams
    regime : Regime or int
        The regime of the segment that ends (or its code: 0 roll, 1 slip+, 2 slip-).
    end_reason : EndReason or int
        Why it ends (or its code, :data:`~rollslip_analytic.model.switching.END_REASON_CODE`).
    t : float
        The switch time [s].
    y_end : sequence of float
        The state ``(x, x', theta, theta')`` (or ``(x, x', ...)``) at the switch.

    Returns
    -------
    numpy.ndarray or None
        Shape ``(3, 3)``; ``None`` when ``end_reason`` is ``t_end``.
    """
    code = regime if isinstance(regime, (int, np.integer)) else REGIME_CODE[Regime(regime)]
    why = end_reason if isinstance(end_reason, (int, np.integer)) else \
        END_REASON_CODE[EndReason(end_reason)]
    x, v = float(y_end[0]), float(y_end[1])
    if why == _T_END:
        return None
    if why == _ONSET:
        s = slip_onset_regime(params, t, x, v).sign
        return saltation_roll_slip(params, t, x, v, s)
    if why == _STICK:
        return saltation_slip_roll(params)
    if why == _REVERSAL:
        return saltation_reversal(params, t, x, v, _SIGN[int(code)])
    raise ValueError(f"end_reason must be an EndReason or its code, got {end_reason!r}")


def flow_matrix(solution: Solution, t_from: float | None = None,
                t_to: float | None = None) -> tuple[np.ndarray, int]:
    """The exact derivative of the reduced flow along a run: ``Phi_N S_{N-1} ... S_1 Phi_1``.

    Parameters
    ----------
    solution : Solution
        An exact run (:func:`~rollslip_analytic.exact.solver.solve`).
    t_from, t_to : float, optional
        The span ``[t_from, t_to]`` inside the run (default: the whole run).  A switch
        exactly at ``t_to`` is not crossed; one exactly at ``t_from`` is.

    Returns
    -------
    M : numpy.ndarray
        Shape ``(3, 3)``: ``dz(t_to) = M dz(t_from)`` in ``(x, v, W)``.  Without the
        leading projection a rolling start needs (see
        :class:`~rollslip_analytic.dynamics.poincare.PoincareMap`).
    n_sticks : int
        How many slip -> roll switches (rank-2 projections) the span crossed.
    """
    params = solution.params
    sm = segment_matrices(params)
    tb = solution.table
    a = float(tb.t_start[0]) if t_from is None else float(t_from)
    b = float(tb.t_end[-1]) if t_to is None else float(t_to)
    M = np.eye(3)
    sticks = 0
    n = len(tb)
    for i in range(n):
        t0, t1 = float(tb.t_start[i]), float(tb.t_end[i])
        if t1 < a:
            continue
        lo, hi = max(t0, a), min(t1, b)
        code = int(tb.regime[i])
        M = sm.matrix(code, hi - lo) @ M
        if t1 >= b:
            break
        S = switch_saltation(params, code, int(tb.end_reason[i]), t1, tb.y_end[i])
        if S is not None:
            M = S @ M
            sticks += int(tb.end_reason[i]) == _STICK
    return M, sticks
