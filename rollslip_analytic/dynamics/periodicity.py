"""Periods and mirror symmetry of stroboscopic samples: which points are the same.

Distances between reduced states ``z = (x, x', theta')`` are measured in the scaled
max-norm ``max_i |dz_i| / s_i`` with the scales ``s = (L, omega L, omega L / R)`` of
:func:`state_scales` (a length, a velocity and an angular velocity of the model;
``docs/model.md`` section 4).

**Mirror symmetry.**  The model is invariant under the mirror ``sigma: (x - L, x',
theta') -> -(x - L, x', theta')`` combined with a half-period shift of the forcing
(``F sin(omega (t + T/2)) = -F sin(omega t)``, and the friction law is odd in the
contact velocity): if ``y(t)`` is a motion, so is ``sigma y(t + T/2)``
(:func:`mirror_state`).  That needs a loading that the half-period shift flips
(:func:`has_mirror_symmetry`): no preload, odd shear harmonics only, and a normal
load with even harmonics only; the thesis's loading has it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..exact.solver import solve
from ..model.inputs import check_count, check_params
from ..model.params import DiskParams, finite_real
from .poincare import reduce_state

__all__ = ["SAME_POINT", "state_scales", "scaled_distance", "has_mirror_symmetry",
           "mirror_state", "mirror_point", "minimal_period", "detect_period"]

#: Two section points closer than this (scaled) are the same point, for the minimal
#: period and for symmetry.  Far above the residual of a converged orbit (~1e-15) and
#: far below the separation of distinct points of the orbits met (> 1e-3).
SAME_POINT = 1e-7


def state_scales(params: DiskParams) -> np.ndarray:
    """The scales ``(L, omega L, omega L / R)`` of ``(x, x', theta')``.

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    numpy.ndarray
        Shape ``(3,)``.
    """
    v = params.omega * params.L
    return np.array([params.L, v, v / params.R])


def scaled_distance(params: DiskParams, a: Any, b: Any) -> float:
    """``max_i |a_i - b_i| / s_i`` with the scales of :func:`state_scales`.

    Parameters
    ----------
    params : DiskParams
    a, b : array_like, shape (3,)
        Reduced states.

    Returns
    -------
    float
    """
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return float(np.max(np.abs(d) / state_scales(params)))


def has_mirror_symmetry(params: DiskParams) -> bool:
    """Whether the loading changes sign under the half-period shift, so that the mirror
    image of a motion is a motion (module docstring): ``F_mean = 0``, shear harmonics
    of odd ``j`` only (``sin(j omega (t + T/2) + phi) = -sin(j omega t + phi)``), and
    normal-load harmonics of even ``j`` only (``N(t + T/2) = N(t)``).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    bool
    """
    return (params.F_mean == 0.0 and all(j % 2 == 1 for j, _, _ in params.harmonics)
            and all(j % 2 == 0 for j, _, _ in params.normal_harmonics))


def mirror_state(params: DiskParams, z: Any) -> np.ndarray:
    """The mirror image ``sigma z = (2 L - x, -x', -theta')`` of a reduced state.

    Parameters
    ----------
    params : DiskParams
    z : array_like, shape (3,)
        ``(x, x', theta')``.

    Returns
    -------
    numpy.ndarray
        Shape ``(3,)``.
    """
    z = np.asarray(z, dtype=float)
    return np.array([2.0 * params.L - z[0], -z[1], -z[2]])


def mirror_point(params: DiskParams, solution: Any, t_half: float) -> np.ndarray | None:
    """The section point of the mirror partner of a motion: ``sigma z(t_half)`` from its
    solution at half a period past the section, or ``None`` when the loading has no
    mirror symmetry (:func:`has_mirror_symmetry`).

    Parameters
    ----------
    params : DiskParams
    solution : Solution
        The motion, evaluable at ``t_half``.
    t_half : float
        The section time plus half a forcing period.

    Returns
    -------
    numpy.ndarray or None
        Shape ``(3,)``.
    """
    if not has_mirror_symmetry(params):
        return None
    return mirror_state(params, reduce_state(solution(t_half)))


def minimal_period(params: DiskParams, points: np.ndarray, tol: float = SAME_POINT) -> int:
    """The least ``j`` dividing ``k = len(points)`` with ``points[j]`` the same as
    ``points[0]`` (``k`` if there is none).

    Parameters
    ----------
    params : DiskParams
    points : numpy.ndarray, shape (k, 3)
        The successive section points of a fixed point of ``P^k``.
    tol : float
        Scaled distance below which two points are the same.

    Returns
    -------
    int
    """
    k = len(points)
    for j in range(1, k):
        if k % j == 0 and scaled_distance(params, points[j], points[0]) <= tol:
            return j
    return k


def detect_period(params: DiskParams, periods: int = 4000, window: int = 200,
                  max_period: int = 20, phase: float = 0.0, tol: float = 1e-8
                  ) -> tuple[int | None, np.ndarray]:
    """The period of the stroboscopic samples at the end of a long run from rest.

    Runs :func:`~rollslip_analytic.exact.solver.solve` from rest over ``periods``
    forcing periods, samples the state at the section ``t = (n + phase) T`` over the
    last ``window`` periods, and returns the least ``k <= max_period`` with every
    sample within ``tol`` (scaled) of the one ``k`` periods later.

    Parameters
    ----------
    params : DiskParams
        ``omega > 0``.
    periods : int
        Length of the run, in forcing periods.
    window : int
        Samples compared, ``max_period < window < periods``.
    max_period : int
        Largest period looked for.
    phase : float
        Section phase, ``0 <= phase < 1``.
    tol : float
        Largest scaled distance between samples ``k`` apart.  The default, 1e-8, is
        far above the rounding of a settled run (~1e-12) and below any transient still
        visible.

    Returns
    -------
    k : int or None
        The period, or ``None`` when the samples do not repeat with a period up to
        ``max_period`` (an irregular motion, a longer period or an unfinished
        transient).
    z : numpy.ndarray
        The last sample, ``(x, x', theta')`` at ``t = (periods - 1 + phase) T``: a
        start for :func:`~rollslip_analytic.dynamics.orbits.find_periodic_orbit`.

    Raises
    ------
    ValueError
        For bad arguments, naming them, before any work.
    """
    check_params(params)
    if not params.omega > 0.0:
        raise ValueError(f"params.omega must be > 0, got {params.omega!r}")
    n = check_count("periods", periods, 2)
    kmax = check_count("max_period", max_period, 1)
    w = check_count("window", window, kmax + 1)
    if w >= n:
        raise ValueError(f"window must be < periods={n}, got {window!r}")
    ph = finite_real("phase", phase)
    if not 0.0 <= ph < 1.0:
        raise ValueError(f"phase must be in [0, 1), got {phase!r}")
    tolf = finite_real("tol", tol)
    if not tolf > 0.0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
    T = params.period
    sol = solve(params, (n + ph) * T, keep=w + 1.0)
    ts = (np.arange(n - w, n) + ph) * T
    Y = sol(ts)
    Z = Y[[0, 1, 3]].T
    scales = state_scales(params)
    for k in range(1, kmax + 1):
        if float(np.max(np.abs(Z[k:] - Z[:-k]) / scales)) <= tolf:
            return k, Z[-1].copy()
    return None, Z[-1].copy()
