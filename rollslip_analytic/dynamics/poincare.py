"""The stroboscopic (Poincaré) map of the forced disk and its exact Jacobian.

The section is ``t = (n + phase) T`` with ``T = 2 pi / omega``; the map takes the
reduced state ``z = (x, x', theta')`` there (``theta`` is cyclic and dropped) to the
reduced state ``periods`` forcing periods later, by an exact run
(:func:`~rollslip_analytic.exact.solver.solve`).  Its Jacobian is the product of the
exact segment transition matrices and the saltation matrices of the switches the
run crosses (:mod:`rollslip_analytic.dynamics.tangent`):
``DP = Phi_N S_{N-1} ... S_1 Phi_1``.

**Rolling section points are special.**  At a point with ``vc = x' - R theta' = 0``
where the rulebook rolls (``docs/model.md``, section 6), a perturbation off the
rolling manifold ``M = {vc = 0}`` starts a slip: one that dies at once when
``|P_r| < mu_k m g`` (the map has a kink on ``M``), one that lasts a finite time
even as ``vc -> 0`` when ``mu_k m g < |P_r| <= mu_s m g`` and ``sign(vc) = sign(P_r)``
(the map is discontinuous across ``M``).  So the map is differentiated on the
manifold of the section point's regime: in coordinates ``(x, x')`` on ``M``
(``theta' = x'/R``) for a rolling point, a 2x2 Jacobian; in ``(x, x', theta')`` for a
slipping point, a 3x3 one.  Naive differences in all three coordinates at a rolling
point do not converge.

Multipliers: a period with a stick has an exact eigenvalue 0 in the 3-D map (the
stick's saltation matrix has rank 2), which the 2-D map on ``M`` leaves out; the
full state ``(x, x', theta, theta')`` adds an exact 1 (``theta`` cyclic).
"""

from __future__ import annotations

import math
import numbers
from typing import Any, NamedTuple

import numpy as np

from ..exact.solver import solve
from ..model.inputs import check_params
from ..model.params import DiskParams, finite_real
from ..model.regimes import REGIME_BY_CODE, Regime
from ..model.switching import run_start
from ..solution import Solution
from .tangent import flow_matrix, roll_embedding, saltation_slip_roll

__all__ = ["reduce_state", "full_state", "MapJacobian", "PoincareMap", "poincare_map",
           "check_reduced"]


def reduce_state(y: Any) -> np.ndarray:
    """The reduced state ``z = (x, x', theta')`` of a full state.

    Parameters
    ----------
    y : array_like, shape (..., 4)
        ``(x, x', theta, theta')`` (the last axis).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3)``: ``theta`` dropped.

    Raises
    ------
    ValueError
        If the last axis does not have length 4.
    """
    arr = np.asarray(y, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(f"y must have 4 components (x, x_dot, theta, theta_dot) on its last "
                         f"axis, got shape {arr.shape}")
    return arr[..., [0, 1, 3]].copy()


def full_state(z: Any, theta: float = 0.0) -> tuple[float, float, float, float]:
    """The full state ``(x, x', theta, theta')`` of a reduced state ``z = (x, x', theta')``.

    Parameters
    ----------
    z : sequence of 3 floats
    theta : float
        The rotation angle to put back [rad] (it never enters the dynamics).

    Returns
    -------
    tuple of 4 floats

    Raises
    ------
    ValueError
        If ``z`` is not three finite reals or ``theta`` not a finite real.
    """
    x, v, w = check_reduced(z)
    return (x, v, finite_real("theta", theta), w)


def check_reduced(z: Any, name: str = "z") -> np.ndarray:
    """``z`` as a float array of shape ``(3,)``, or ``ValueError`` naming ``name``.

    Parameters
    ----------
    z : sequence of 3 real numbers
    name : str
        The argument's name for the message.

    Returns
    -------
    numpy.ndarray
    """
    if isinstance(z, (str, bytes)):
        raise ValueError(f"{name} must be 3 finite reals (x, x_dot, theta_dot), got {z!r}")
    try:
        vals = [finite_real(name, v) for v in z]
    except TypeError:
        raise ValueError(f"{name} must be 3 finite reals (x, x_dot, theta_dot), got "
                         f"{z!r}") from None
    except ValueError as exc:
        raise ValueError(f"{name} must be 3 finite reals (x, x_dot, theta_dot), got {z!r} "
                         f"({exc})") from None
    if len(vals) != 3:
        raise ValueError(f"{name} must be 3 finite reals (x, x_dot, theta_dot), got "
                         f"{len(vals)} values: {z!r}")
    return np.array(vals)


def _check_int(name: str, value: Any, least: int) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r} ({type(value).__name__})")
    if int(value) < least:
        raise ValueError(f"{name} must be at least {least}, got {value!r}")
    return int(value)


class MapJacobian(NamedTuple):
    """The image of a section point and the map's exact Jacobian there.

    Attributes
    ----------
    z_next : numpy.ndarray
        Shape ``(3,)``: the image ``(x, x', theta')``.
    J : numpy.ndarray
        The Jacobian on the manifold of ``z``'s regime: shape ``(2, 2)`` in
        coordinates ``(x, x')`` on the rolling manifold (``theta' = x'/R``) when ``z``
        is a rolling point (``vc = 0`` and the rulebook rolls there), else ``(3, 3)``
        in ``(x, x', theta')``.  For a rolling ``z`` whose image is rolling too (a
        rolling section of a periodic orbit) this is the whole map ``M -> M``; if the
        image slips, it is the ``(x, x')`` part (the full tangent is
        :meth:`PoincareMap.tangent`).
    manifold : str
        ``"roll"`` or ``"slip"``.
    regimes : tuple of str
        The regimes the run went through, in order (``"roll"``, ``"slip+"``, ``"slip-"``).
    solution : Solution
        The exact run over the span.
    """

    z_next: np.ndarray
    J: np.ndarray
    manifold: str
    regimes: tuple
    solution: Solution


class PoincareMap:
    """The stroboscopic map ``P^periods`` at the section ``t = (n + phase) T``.

    Build it with :func:`poincare_map`.

    Attributes
    ----------
    params : DiskParams
    periods : int
        Forcing periods per application of the map.
    phase : float
        Section phase, a fraction of the forcing period in ``[0, 1)``.
    period : float
        The forcing period ``T = 2 pi / omega`` [s].
    """

    __slots__ = ("params", "periods", "phase", "period")

    def __init__(self, params: DiskParams, periods: int, phase: float) -> None:
        self.params = params
        self.periods = periods
        self.phase = phase
        self.period = 2.0 * math.pi / params.omega

    def __repr__(self) -> str:
        return (f"PoincareMap(omega={self.params.omega!r}, mu_s={self.params.mu_s!r}, "
                f"periods={self.periods}, phase={self.phase!r})")

    def t_section(self, n: int = 0) -> float:
        """The time of the ``n``-th section, ``(n + phase) T`` [s].

        Parameters
        ----------
        n : int
            Section index (any integer).

        Returns
        -------
        float
        """
        n = _check_int("n", n, -(1 << 62))
        return (n + self.phase) * self.period

    def run(self, z: Any, n: int = 0) -> Solution:
        """The exact run from ``z`` at ``t_section(n)`` over ``periods`` periods.

        Parameters
        ----------
        z : sequence of 3 floats
            ``(x, x', theta')`` at the section (``theta = 0`` is put back).
        n : int
            Section index.

        Returns
        -------
        Solution
        """
        y0 = full_state(z)
        t0 = self.t_section(n)
        return solve(self.params, t0 + self.periods * self.period, y0=y0, t0=t0)

    def __call__(self, z: Any, n: int = 0) -> np.ndarray:
        """The image of ``z`` under ``P^periods``, starting at ``t_section(n)``.

        Parameters
        ----------
        z : sequence of 3 floats
            ``(x, x', theta')`` [m, m/s, rad/s].
        n : int
            Section index.

        Returns
        -------
        numpy.ndarray
            Shape ``(3,)``.

        Raises
        ------
        ValueError
            If ``z`` is not three finite reals or ``n`` not an integer.
        """
        sol = self.run(z, n)
        return reduce_state(sol.table.y_end[-1])

    def is_rolling(self, z: Any, n: int = 0) -> bool:
        """Whether ``z`` is a rolling point of the section ``n``: ``vc = 0`` (within the
        rulebook's rounding allowance) and the rulebook rolls there."""
        y0 = full_state(z)
        regime, _, _ = run_start(self.params, self.t_section(n), y0)
        return regime is Regime.ROLL

    def tangent(self, z: Any, n: int = 0) -> tuple[np.ndarray, Solution, bool]:
        """The 3x3 derivative of the map in ``(x, x', theta')`` along the run from ``z``.

        For a rolling ``z`` it starts with the stick projection (the slip -> roll
        saltation matrix), so it is the derivative along the rolling manifold
        extended off it by that projection: ``DP3 = J3 S_SR``, whose eigenvalues are
        those of the 2-D map and 0.

        Parameters
        ----------
        z : sequence of 3 floats
        n : int

        Returns
        -------
        M : numpy.ndarray
            Shape ``(3, 3)``.
        solution : Solution
            The exact run.
        rolling : bool
            Whether ``z`` is a rolling point.
        """
        rolling = self.is_rolling(z, n)
        sol = self.run(z, n)
        M, _ = flow_matrix(sol)
        if rolling:
            M = M @ saltation_slip_roll(self.params)
        return M, sol, rolling

    def jacobian(self, z: Any, n: int = 0) -> MapJacobian:
        """The image of ``z`` and the map's exact Jacobian on ``z``'s manifold.

        Parameters
        ----------
        z : sequence of 3 floats
            ``(x, x', theta')`` at the section.
        n : int
            Section index.

        Returns
        -------
        MapJacobian
            ``J`` is ``(2, 2)`` in ``(x, x')`` on the rolling manifold for a rolling
            ``z``, else ``(3, 3)`` in ``(x, x', theta')`` (see :class:`MapJacobian`).

        Raises
        ------
        ValueError
            If ``z`` is not three finite reals or ``n`` not an integer.
        FloatingPointError
            If the run crosses a switch that is exactly tangential (no derivative).

        Notes
        -----
        A point with ``vc = 0`` where the rulebook slips (``|P_r|`` beyond the static
        limit) is a slipping point: ``J`` is then the derivative for perturbations
        that keep the slip direction the rulebook chose.
        """
        M, sol, rolling = self.tangent(z, n)
        if rolling:
            J = (M @ roll_embedding(self.params))[:2, :]
        else:
            J = M
        regimes = tuple(REGIME_BY_CODE[c].value for c in sol.table.regime)
        return MapJacobian(reduce_state(sol.table.y_end[-1]), J,
                           "roll" if rolling else "slip", regimes, sol)


def poincare_map(params: DiskParams, periods: int = 1, phase: float = 0.0) -> PoincareMap:
    """The stroboscopic map ``P^periods`` at the section ``t = (n + phase) T``.

    Parameters
    ----------
    params : DiskParams
        Needs ``omega > 0``.
    periods : int
        Forcing periods per application, ``>= 1``.
    phase : float
        The section's phase as a fraction of the period, ``0 <= phase < 1``.

    Returns
    -------
    PoincareMap

    Raises
    ------
    ValueError
        For ``params`` not a :class:`DiskParams`, ``omega = 0``, ``periods`` not an
        integer ``>= 1``, ``phase`` not a real in ``[0, 1)``.

    Examples
    --------
    >>> from rollslip_analytic import DiskParams
    >>> pm = poincare_map(DiskParams.thesis(omega=0.83, mu_s=10.0))
    >>> res = pm.jacobian([1.0, 0.0, 0.0])
    >>> res.manifold, res.J.shape
    ('roll', (2, 2))
    """
    check_params(params)
    if not params.omega > 0.0:
        raise ValueError(f"poincare_map needs a forcing frequency omega > 0, got "
                         f"omega={params.omega!r}")
    periods = _check_int("periods", periods, 1)
    ph = finite_real("phase", phase)
    if not 0.0 <= ph < 1.0:
        raise ValueError(f"phase must be a fraction of the period in [0, 1), got {phase!r}")
    return PoincareMap(params, periods, ph)
