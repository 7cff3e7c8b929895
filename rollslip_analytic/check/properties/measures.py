"""How the property suite measures errors: scales, relative errors, quadrature.

Scales used by the relative errors
----------------------------------
* States: component-wise, over the scales of
  :func:`rollslip_analytic.check.highprec.state_scales` of the stretch of motion
  being compared (a segment or a run, ends plus dense samples).  The error of a
  state is the largest component error over its scale, after discounting
  ``ULP_DISCOUNT = 16`` ulps of the stored numbers and the resolution of the
  absolute time (``16 eps |t| rate_max``, :func:`t_allow`): below those no float64
  computation can go, at any ``L`` or ``t``.
* Two solutions that switch at slightly different times are compared at the same
  instant (:func:`shift_state`); the switch times themselves are compared as
  ``|dt| / max(|t|, T_c)`` with ``T_c = 2 pi / max(omega, sqrt(k/m_eff))``.

The forces (``Q``, ``P_r``, ``dP_r/dt``, ``vc``, the energy) come from
:mod:`rollslip_analytic.model.forces` (``docs/model.md``, section 3).
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from ...model import forces
from ...model.params import DiskParams
from ...model.regimes import Regime
from ...model.switching import EPS
from ...solution import Segment, Solution
from ..scales import fastest_rate, state_scales, time_scale

__all__ = ["ULP_DISCOUNT", "GL_N", "rate_max", "time_err", "t_allow", "state_err", "scales",
           "dense_samples", "sol_scales", "segment_scales", "panels", "friction_at", "acc",
           "theta_acc",
           "shift_state", "energy", "pick_segments", "time_scale"]

#: Differences below this many ulps of the stored numbers are representation, not error.
ULP_DISCOUNT = 16


def rate_max(p: DiskParams) -> float:
    """Fastest rate of any regime: forcing (its highest harmonic, shear or normal), slip
    natural frequency, viscous decay ``c/m``.

    Parameters
    ----------
    p : DiskParams

    Returns
    -------
    float
        [1/s]
    """
    return max(fastest_rate(p, p.w_n), p.c / p.m)


def time_err(p: DiskParams, ta: float, tb: float) -> float:
    """``|ta - tb| / max(|ta|, |tb|, T_c)``: the relative time error.

    Parameters
    ----------
    p : DiskParams
    ta, tb : float
        Two times [s].

    Returns
    -------
    float
    """
    return abs(ta - tb) / max(abs(ta), abs(tb), time_scale(p))


def t_allow(p: DiskParams, t: float) -> float:
    """Relative state change over ``ULP_DISCOUNT`` ulps of the absolute time ``t``,
    ``ULP_DISCOUNT eps |t| rate_max``: the float64 resolution of a state evaluated
    at a large absolute time (the forcing phase ``omega t`` carries that rounding).

    Parameters
    ----------
    p : DiskParams
    t : float

    Returns
    -------
    float
    """
    return ULP_DISCOUNT * EPS * abs(t) * rate_max(p)


def state_err(ya: ArrayLike, yb: ArrayLike, S: ArrayLike, allow: float = 0.0,
              discount: bool = True) -> float:
    """The relative state error ``max_i (|ya_i - yb_i| - 16 ulp - allow S_i) / S_i``.

    Parameters
    ----------
    ya, yb : array_like, shape (4,)
        Two states.
    S : array_like, shape (4,)
        Component scales.
    allow : float
        Relative allowance (e.g. :func:`t_allow`).
    discount : bool
        Discount ``ULP_DISCOUNT`` ulps of the stored numbers (``x`` is a number
        near ``L``, whose ulps may exceed a motion-relative tolerance at large ``L``).

    Returns
    -------
    float
        At least 0.
    """
    a = np.asarray(ya, dtype=float)
    b = np.asarray(yb, dtype=float)
    S = np.asarray(S, dtype=float)
    d = np.abs(a - b) - allow * S
    if discount:
        d -= ULP_DISCOUNT * EPS * np.maximum(np.abs(a), np.abs(b))
    return float(np.max(np.maximum(d, 0.0) / S))


def scales(p: DiskParams, *state_sets: ArrayLike) -> np.ndarray:
    """State scales (:func:`~rollslip_analytic.check.highprec.state_scales`) over
    several sets of states, each of shape ``(4,)`` or ``(4, n)``.

    Returns
    -------
    ndarray, shape (4,)
    """
    cols = [np.asarray(s, dtype=float).reshape(4, -1) for s in state_sets]
    return state_scales(p, np.concatenate(cols, axis=1))


def dense_samples(seg: Segment, n: int = 64) -> np.ndarray:
    """The segment's dense output at ``n + 1`` equally spaced times, ends included.

    Returns
    -------
    ndarray, shape (4, n + 1)
    """
    tt = seg.t_start + (seg.t_end - seg.t_start) * (np.arange(n + 1) / n)
    tt[-1] = seg.t_end
    return seg.dense(tt)


def sol_scales(sol: Solution) -> np.ndarray:
    """State scales over a whole run (every segment's ends and dense samples).

    Returns
    -------
    ndarray, shape (4,)
    """
    cols = [np.array(s.y_start)[:, None] for s in sol.segments]
    cols += [np.array(s.y_end)[:, None] for s in sol.segments]
    cols += [dense_samples(s) for s in sol.segments]
    return scales(sol.params, np.concatenate(cols, axis=1))


def segment_scales(p: DiskParams, seg: Segment, n: int = 64) -> np.ndarray:
    """State scales of one segment (its ends and ``n + 1`` dense samples).

    Returns
    -------
    ndarray, shape (4,)
    """
    return scales(p, np.array(seg.y_start), np.array(seg.y_end), dense_samples(seg, n))


def pick_segments(sol: Solution, n: int) -> list[int]:
    """At most ``n`` segment indices, evenly spread, first and last included.

    Returns
    -------
    list of int
    """
    segs = sol.segments
    if len(segs) <= n:
        return list(range(len(segs)))
    return sorted(set(int(round(v)) for v in np.linspace(0, len(segs) - 1, n)))


#: Gauss-Legendre nodes per panel of the quadratures.
GL_N = 10
GL_X, GL_W = np.polynomial.legendre.leggauss(GL_N)


def panels(p: DiskParams, t_a: float, t_b: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on ``[t_a, t_b]``, split into panels of length
    at most ``1 / rate_max`` (``GL_N`` nodes each): exact to roundoff for the
    exponential-trigonometric integrands of the ledger.

    Returns
    -------
    nodes, weights, edges : ndarray
    """
    dur = t_b - t_a
    if dur <= 0.0:
        return np.empty(0), np.empty(0), np.array([t_a, t_b])
    n = max(1, int(math.ceil(dur * rate_max(p))))
    edges = t_a + dur * np.arange(n + 1) / n
    edges[-1] = t_b
    h = np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    nodes = (mid[:, None] + 0.5 * h[:, None] * GL_X[None, :]).ravel()
    weights = (0.5 * h[:, None] * GL_W[None, :]).ravel()
    return nodes, weights, edges


def friction_at(p: DiskParams, t: ArrayLike) -> float | np.ndarray:
    """``mu_k N(t)`` at times ``t``: the constant ``mu_k m g`` (``kinetic_force``) for a
    constant normal load, else :func:`rollslip_analytic.model.forces.kinetic_friction`
    elementwise.

    Returns
    -------
    float or ndarray
    """
    if not p.varying_load:
        return p.kinetic_force
    return forces.kinetic_friction(p, np.asarray(t, dtype=float), np)


def acc(p: DiskParams, regime: Regime, t: ArrayLike, x: ArrayLike, v: ArrayLike) -> np.ndarray:
    """``x''`` of a regime (``docs/model.md``, section 3), elementwise: ``Q/m_eff``
    rolling, ``(Q - s mu_k N(t))/m`` slipping in direction ``s``.

    Returns
    -------
    ndarray or float
    """
    Q = forces.applied_force_array(p, t, x, v)
    if regime is Regime.ROLL:
        return Q / p.m_eff
    return (Q - regime.sign * friction_at(p, t)) / p.m


def theta_acc(p: DiskParams, regime: Regime, xdd: float | np.ndarray,
              t: ArrayLike | None = None) -> float | np.ndarray:
    """``theta''`` of a regime given its ``x''`` (``x''/R`` rolling, ``s mu_k N(t) R/I``
    slipping; the times ``t`` are needed only for a varying normal load).

    Returns
    -------
    ndarray or float
    """
    if regime is Regime.ROLL:
        return xdd / p.R
    if p.varying_load:
        if t is None:
            raise ValueError("theta_acc of a slip under a varying normal load needs t")
        return np.broadcast_to(regime.sign * friction_at(p, t) * p.R / cast(float, p.I),
                               np.shape(xdd)).copy()
    return np.full(np.shape(xdd), regime.sign * p.kinetic_force * p.R / cast(float, p.I))


def shift_state(p: DiskParams, regime: Regime, t_from: float, y: ArrayLike,
                t_to: float) -> np.ndarray:
    """State ``y`` at ``t_from`` moved to ``t_to`` to first order along the regime's
    vector field, ``y + f(t, y) (t_to - t_from)``.

    Two solutions that switch at slightly different times (within the time
    tolerance) are compared at the same instant this way; the second-order
    remainder is ``~|y''| dt^2``, negligible.

    Returns
    -------
    ndarray, shape (4,)
    """
    y = np.asarray(y, dtype=float)
    dt = t_to - t_from
    if dt == 0.0:
        return y
    xdd = float(acc(p, regime, t_from, y[0], y[1]))
    thdd = float(theta_acc(p, regime, xdd, t_from))
    return y + dt * np.array([y[1], xdd, y[3], thdd])


def energy(p: DiskParams, Y: ArrayLike) -> np.ndarray:
    """Kinetic plus spring energy of states ``Y`` (rows ``x, x', theta, theta'``),
    :func:`rollslip_analytic.model.forces.mechanical_energy_array`.

    Returns
    -------
    ndarray or float
    """
    Y = np.asarray(Y, dtype=float)
    return forces.mechanical_energy_array(p, Y[0], Y[1], Y[3])
