"""Periodic orbits of the stroboscopic map by Newton shooting, with their Floquet multipliers.

A period-``k`` orbit is a fixed point of ``P^k``, the stroboscopic map over ``k`` forcing
periods (:func:`~rollslip_analytic.dynamics.poincare.poincare_map`) on the reduced state
``z = (x, x', theta')`` (``theta`` is cyclic and dropped).  :func:`find_periodic_orbit`
solves ``P^k(z) = z`` by Newton's method with the map's exact Jacobian (segment
transition matrices and saltation matrices), on the manifold of the section point's
regime:

* a **rolling** section point (``vc = 0``) stays on the rolling manifold ``vc = 0``:
  the unknowns are ``(x, x')``, with ``theta' = x'/R``, and the Jacobian is 2 x 2.  Off
  that manifold the 3-D map has a kink or a jump (a perturbation off it starts a slip),
  so no 3-D Newton step is taken there;
* a **slipping** section point: the unknowns are ``z`` and the Jacobian is 3 x 3.

Steps are damped by backtracking (halving the step until the residual drops by a
sufficient amount, Armijo's rule), so a start outside Newton's basin still moves
downhill; a run that does not converge raises :class:`ShootingError` with the
residual history.

**Multipliers.**  The non-trivial Floquet multipliers are the eigenvalues of the
Jacobian of ``P^k`` at the orbit, largest modulus first.  Two multipliers are
structural and left out: the exact ``0`` of the 3-D map of any period that contains a
stick (the slip -> roll saltation matrix is a projection of rank 2; on a rolling
section it is the direction off the rolling manifold, which the 2-D map has already
removed), and the exact ``1`` of the full 4-D state (``theta`` is cyclic).  The forced
system is not autonomous: there is no time-translation multiplier.  ``stable`` means
every non-trivial multiplier lies strictly inside the unit circle (linear stability:
the map is smooth near an orbit that does not graze a switching surface).

**Symmetry.**  The model is invariant under the mirror ``sigma: (x - L, x', theta') ->
-(x - L, x', theta')`` combined with a half-period shift of the forcing: if ``y(t)``
is a motion, so is ``sigma y(t + T/2)`` (:mod:`~rollslip_analytic.dynamics.periodicity`).
The mirror partner of an orbit through ``z`` at the section ``t0`` therefore passes
through ``sigma z(t0 + T/2)`` at the same section.  An orbit is **symmetric** when that point lies on the orbit itself (it is
one of the orbit's ``k`` section points); otherwise the partner is a distinct orbit
with the same multipliers (:meth:`PeriodicOrbit.mirror_partner`).

Residuals and distances between states are measured in the scaled max-norm
``max_i |dz_i| / s_i`` with the scales ``s = (L, omega L, omega L / R)`` (a length, a
velocity and an angular velocity of the model; ``docs/model.md`` section 4;
:func:`~rollslip_analytic.dynamics.periodicity.state_scales`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..exact.solver import solve
from ..model.errors import SolverError
from ..model.inputs import check_count, check_params
from ..model.params import DiskParams, finite_real
from ..solution import Solution
from .periodicity import SAME_POINT, minimal_period, mirror_point, state_scales
from .poincare import MapJacobian, PoincareMap, full_state, poincare_map, reduce_state

__all__ = ["ShootingError", "PeriodicOrbit", "find_periodic_orbit"]

#: Default convergence tolerance on the scaled residual ``|P^k(z) - z|``: about
#: 5e3 ulps of a state of size 1, above the rounding of one exact map evaluation
#: (~1e-15) amplified by long or near-grazing orbits, and far below any distance
#: between distinct section points.
DEFAULT_TOL = 1e-11
#: Default Newton iteration limit: Newton converges quadratically in a handful of
#: iterations from a transient's end; the rest is room for damped steps.
DEFAULT_MAX_ITER = 40
#: Backtracking: the step is halved at most this many times (a factor 2^-30 ~ 1e-9)...
_MAX_HALVINGS = 30
#: ...until the scaled residual drops by the fraction ``_ARMIJO * lambda`` (Armijo's
#: sufficient decrease for the squared-residual merit function is ``1 - 2 c lambda``;
#: a small ``c`` accepts any clear decrease).
_ARMIJO = 1e-4
#: Extra Newton steps once the tolerance is met, each kept only if it lowers the
#: residual by the factor ``_POLISH_GAIN`` at least: they take the orbit down to the
#: rounding floor of the map (~1e-16) and stop there.
_POLISH_STEPS = 2
_POLISH_GAIN = 0.5


class ShootingError(SolverError):
    """Newton shooting for a periodic orbit did not converge.

    Attributes
    ----------
    residuals : tuple of float
        The scaled residual ``|P^k(z) - z|`` at every iterate, the start first.
    at_discontinuity : bool
        True when Newton converged onto the map's discontinuity at the rolling
        manifold (:func:`find_periodic_orbit`, Notes): a point that is not a periodic
        motion.
    """

    def __init__(self, message: str, residuals: Sequence[float],
                 at_discontinuity: bool = False) -> None:
        super().__init__(message)
        self.residuals: tuple[float, ...] = tuple(float(r) for r in residuals)
        self.at_discontinuity = bool(at_discontinuity)


@dataclass(frozen=True, eq=False)
class PeriodicOrbit:
    """A periodic orbit of the stroboscopic map, found by :func:`find_periodic_orbit`.

    Attributes
    ----------
    params : DiskParams
    z : numpy.ndarray
        ``(x, x', theta')`` at the section, shape ``(3,)``; ``theta' = x'/R`` when
        the section point rolls.
    y0 : tuple of 4 floats
        The full state ``(x, x', theta, theta')`` at the section, ``theta = 0``.
    t0 : float
        The section time [s], ``phase * T``.
    periods : int
        The minimal period, in forcing periods ``T = 2 pi / omega``.
    requested_periods : int
        The period asked for; a multiple of ``periods`` (larger when the orbit found
        for ``P^requested_periods`` turned out to repeat sooner).
    phase : float
        The section phase, a fraction of ``T``.
    points : numpy.ndarray
        The ``periods`` section points of the orbit, shape ``(periods, 3)``, ``z`` first.
    multipliers : numpy.ndarray
        The non-trivial Floquet multipliers (complex), largest modulus first: the
        eigenvalues of the Jacobian of ``P^periods`` at ``z``, without the structural
        ones (module docstring).
    structural : tuple of complex
        The eigenvalues left out as structural zeros (a stick in a period of a slipping
        section point), as computed.
    stable : bool
        Every multiplier strictly inside the unit circle.
    manifold : {"roll", "slip"}
        The section point's regime manifold (2-D rolling or 3-D slipping).
    slips_per_period : float
        Slip segments per forcing period (a slip cut by the section counts once; a
        reversal starts a new slip segment, as in
        :func:`~rollslip_analytic.studies.metrics.steady_state_metrics`).
    regime_sequence : tuple of str
        The regimes of the segments over one orbit period, from the section on.
    solution : Solution
        The exact motion over one orbit period ``[t0, t0 + periods T]``: the orbit's knee
        metrics per forcing period are ``steady_state_metrics(solution, periods=(0, periods))``
        (its slip count is ``slips_per_period``: that one counts a slip cut by t0 twice).
    symmetric : bool
        Whether the orbit is its own mirror image (module docstring).
    mirror : numpy.ndarray or None
        The mirror partner's section point ``sigma z(t0 + T/2)``; one of ``points``
        when the orbit is symmetric; ``None`` when the loading has no mirror symmetry
        (:func:`~rollslip_analytic.dynamics.periodicity.has_mirror_symmetry`).
    residual : float
        The scaled residual ``|P^periods(z) - z|`` at ``z``.
    residuals : tuple of float
        The residual at every Newton iterate, the start first.
    iterations : int
        Newton steps taken (each one Jacobian evaluation), including at most two polishing
        steps after the tolerance was met, kept when they halved the residual.
    """

    params: DiskParams
    z: np.ndarray
    y0: tuple[float, float, float, float]
    t0: float
    periods: int
    requested_periods: int
    phase: float
    points: np.ndarray
    multipliers: np.ndarray
    structural: tuple[complex, ...]
    stable: bool
    manifold: str
    slips_per_period: float
    regime_sequence: tuple[str, ...]
    solution: Solution
    symmetric: bool
    mirror: np.ndarray | None
    residual: float
    residuals: tuple[float, ...]
    iterations: int

    @property
    def period(self) -> float:
        """The orbit's period [s], ``periods * T``."""
        return self.periods * self.params.period

    def contains(self, z: Any, tol: float = SAME_POINT) -> bool:
        """Whether ``z`` is one of the orbit's section points (within the scaled
        distance ``tol``; :mod:`~rollslip_analytic.dynamics.periodicity`).

        Parameters
        ----------
        z : array_like, shape (3,)
            ``(x, x', theta')`` at the section.
        tol : float

        Returns
        -------
        bool
        """
        d = np.abs(np.asarray(z, dtype=float)[None, :] - self.points)
        return bool(np.min(np.max(d / state_scales(self.params), axis=1)) <= tol)

    def mirror_partner(self, **kwargs: Any) -> "PeriodicOrbit":
        """The mirror image of this orbit (itself when it is symmetric).

        Parameters
        ----------
        **kwargs
            Passed to :func:`find_periodic_orbit` (``tol``, ``max_iter``).

        Returns
        -------
        PeriodicOrbit
            Shot from :attr:`mirror` with the same period and phase.
        """
        if self.symmetric:
            return self
        if self.mirror is None:
            raise ValueError("this loading has no mirror symmetry (a preload, an even shear "
                             "harmonic or an odd normal-load one), so the orbit has no mirror "
                             "partner")
        return find_periodic_orbit(self.params, self.periods, z0=self.mirror,
                                   phase=self.phase, **kwargs)


# ---------------------------------------------------------------------- helpers
def _norm(dz: np.ndarray, scales: np.ndarray) -> float:
    return float(np.max(np.abs(dz) / scales))


def _check_z0(z0: Any) -> np.ndarray | None:
    if z0 is None:
        return None
    try:
        arr = np.asarray(z0)
    except Exception:  # noqa: BLE001 - anything that is not array-like
        arr = None
    if arr is None or arr.shape != (3,) or arr.dtype.kind not in "iuf" \
            or not np.all(np.isfinite(arr)):
        raise ValueError(f"z0 must be three finite real numbers (x, x_dot, theta_dot), "
                         f"got {z0!r}")
    return arr.astype(float)


def _on_roll(z: np.ndarray, R: float) -> np.ndarray:
    return np.array([z[0], z[1], z[1] / R])


def _from_rest(params: DiskParams, transient_periods: int, phase: float) -> np.ndarray:
    """The reduced state at the section after ``transient_periods`` periods from rest."""
    t_end = (transient_periods + phase) * params.period
    if not t_end > 0.0:
        return np.array([params.L, 0.0, 0.0])
    return reduce_state(solve(params, t_end, keep=1.0).y_end)


# ---------------------------------------------------------------------- Newton
class _Shooter:
    """Damped Newton iteration on ``P^k(z) - z`` for one map."""

    def __init__(self, pm: PoincareMap, params: DiskParams, tol: float, max_iter: int
                 ) -> None:
        self.pm, self.params, self.tol, self.max_iter = pm, params, tol, max_iter
        self.scales = state_scales(params)
        self.history: list[float] = []

    def _fail(self, why: str) -> ShootingError:
        hist = ", ".join(f"{r:.3e}" for r in self.history)
        return ShootingError(
            f"Newton shooting for a period-{self.pm.periods} orbit (omega={self.params.omega!r}, "
            f"mu_s={self.params.mu_s!r}, phase={self.pm.phase!r}) {why}; scaled residuals "
            f"|P^k(z) - z| per iterate: [{hist}]", self.history)

    def _residual(self, z: np.ndarray) -> float:
        return _norm(self.pm(z) - z, self.scales)

    def _step(self, z: np.ndarray, mj: MapJacobian) -> np.ndarray:
        """The full Newton step at ``z`` on the manifold of ``mj``."""
        r = mj.z_next - z
        J = np.asarray(mj.J, dtype=float)
        n = J.shape[0]
        try:
            d = np.linalg.solve(J - np.eye(n), -r[:n])
        except np.linalg.LinAlgError:
            raise self._fail(f"met a singular J - I at z={z.tolist()!r} (a multiplier 1: "
                             f"a fold or a continuum of orbits)") from None
        if not np.all(np.isfinite(d)):
            raise self._fail(f"produced a non-finite step at z={z.tolist()!r}")
        return np.array([d[0], d[1], d[1] / self.params.R]) if n == 2 else d

    def _project(self, z: np.ndarray, manifold: str) -> np.ndarray:
        return _on_roll(z, self.params.R) if manifold == "roll" else z

    def run(self, z: np.ndarray) -> tuple[np.ndarray, MapJacobian, int]:
        """Iterate from ``z``; return the orbit point, its map Jacobian and the iteration
        count, or raise :class:`ShootingError`."""
        mj = self.pm.jacobian(z)
        z = self._project(z, mj.manifold)
        res = _norm(mj.z_next - z, self.scales)
        self.history.append(res)
        it = 0
        while res > self.tol:
            if it >= self.max_iter:
                raise self._fail(f"did not converge in max_iter={self.max_iter} iterations "
                                 f"(tol={self.tol!r})")
            z, res = self._damped(z, mj, res)
            it += 1
            self.history.append(res)
            mj = self.pm.jacobian(z)
            z = self._project(z, mj.manifold)
        for _ in range(_POLISH_STEPS):
            try:
                step = self._step(z, mj)
            except ShootingError:
                break
            zt = self._project(z + step, mj.manifold)
            rt = self._residual(zt)
            if not rt < _POLISH_GAIN * res:
                break
            mt = self.pm.jacobian(zt)
            if mt.manifold != mj.manifold:
                break
            z, res, mj = zt, rt, mt
            it += 1
            self.history.append(res)
        return z, mj, it

    def _damped(self, z: np.ndarray, mj: MapJacobian, res: float) -> tuple[np.ndarray, float]:
        step = self._step(z, mj)
        lam = 1.0
        for _ in range(_MAX_HALVINGS + 1):
            zt = self._project(z + lam * step, mj.manifold)
            rt = self._residual(zt)
            if rt < (1.0 - _ARMIJO * lam) * res:
                return zt, rt
            lam *= 0.5
        raise self._fail(f"found no decrease along the Newton direction at z={z.tolist()!r} "
                         f"(step halved {_MAX_HALVINGS} times)")


# ---------------------------------------------------------------------- the orbit
def _multipliers(mj: MapJacobian) -> tuple[np.ndarray, tuple[complex, ...]]:
    """Non-trivial multipliers (largest modulus first) and the structural zeros."""
    eig = np.linalg.eigvals(np.asarray(mj.J, dtype=float)).astype(complex)
    eig = eig[np.argsort(-np.abs(eig), kind="stable")]
    stick = mj.manifold == "slip" and "roll" in tuple(str(r) for r in mj.regimes)
    if stick:   # S_SR has rank 2: the smallest eigenvalue is the structural zero
        return eig[:-1], (complex(eig[-1]),)
    return eig, ()


def _slips_per_period(sol: Solution, periods: int) -> float:
    signs = [r.sign for r in sol.regimes]
    n = sum(1 for s in signs if s != 0)
    if len(signs) > 1 and signs[0] != 0 and signs[0] == signs[-1]:
        n -= 1      # one slip, cut in two by the section
    return n / periods


def _section_points(sol: Solution, t0: float, T: float, k: int) -> np.ndarray:
    if k == 1:
        return reduce_state(sol(t0))[None, :]
    ts = t0 + T * np.arange(k)
    Y = sol(ts)
    return np.stack([reduce_state(Y[:, i]) for i in range(k)])


def _build(params: DiskParams, pm: PoincareMap, z: np.ndarray, mj: MapJacobian, it: int,
           history: list[float], requested: int) -> PeriodicOrbit:
    k, T = pm.periods, params.period
    t0 = float(pm.t_section(0))
    sol = mj.solution
    scales = state_scales(params)
    points = _section_points(sol, t0, T, k)
    points[0] = z
    mirror = mirror_point(params, sol, t0 + 0.5 * T)      # None without the symmetry
    symmetric = mirror is not None and \
        bool(min(_norm(mirror - pt, scales) for pt in points) <= SAME_POINT)
    mult, structural = _multipliers(mj)
    for a in (z, points, mult) + (() if mirror is None else (mirror,)):
        a.setflags(write=False)
    return PeriodicOrbit(
        params=params, z=z, y0=full_state(z), t0=t0, periods=k, requested_periods=requested,
        phase=pm.phase, points=points, multipliers=mult, structural=structural,
        stable=bool(np.all(np.abs(mult) < 1.0)), manifold=str(mj.manifold),
        slips_per_period=_slips_per_period(sol, k),
        regime_sequence=tuple(str(getattr(r, "value", r)) for r in mj.regimes),
        solution=sol, symmetric=symmetric, mirror=mirror,
        residual=history[-1], residuals=tuple(history), iterations=it)


def find_periodic_orbit(params: DiskParams, periods: int = 1, z0: Any = None,
                        transient_periods: int = 200, phase: float = 0.0, *,
                        tol: float = DEFAULT_TOL, max_iter: int = DEFAULT_MAX_ITER
                        ) -> PeriodicOrbit:
    """A periodic orbit of the stroboscopic map by damped Newton shooting.

    Solves ``P^periods(z) = z`` with the map's exact Jacobian on the manifold of the
    section point's regime (2-D on the rolling manifold, 3-D in a slip; module
    docstring), started from ``z0`` or from the state at the section after
    ``transient_periods`` forcing periods from rest.

    Parameters
    ----------
    params : DiskParams
        ``omega > 0``.
    periods : int
        The period ``k >= 1`` sought, in forcing periods.  If the orbit found repeats
        after ``j`` periods (``j`` divides ``k``), it is reported with ``periods = j``
        (confirmed by shooting ``P^j``) and ``requested_periods = k``.
    z0 : sequence of 3 floats, optional
        Start ``(x, x', theta')`` at the section; default the end of a transient.
    transient_periods : int
        Forcing periods of the transient from rest (rolling at ``x = L``), used only
        without ``z0``; ``0`` starts Newton at rest.
    phase : float
        The section ``t = (n + phase) T``, ``0 <= phase < 1``.
    tol : float
        Convergence tolerance on the scaled residual ``|P^k(z) - z|`` (module
        docstring), default :data:`DEFAULT_TOL`.
    max_iter : int
        Newton iteration limit, default :data:`DEFAULT_MAX_ITER`.

    Returns
    -------
    PeriodicOrbit

    Raises
    ------
    ValueError
        Naming the argument, for bad ``params`` (or ``omega = 0``), ``periods``,
        ``z0``, ``transient_periods``, ``phase``, ``tol`` or ``max_iter``, before any work.
    ShootingError
        Newton did not converge (no decrease along a damped step, a singular
        ``J - I``, or ``max_iter`` reached); the message and ``residuals`` attribute
        hold the residual history.
        Also when Newton converged onto the map's discontinuity at the rolling manifold
        (Notes), with ``at_discontinuity = True``.
    FloatingPointError
        From the map's Jacobian, if an iterate's run crosses a switch exactly
        tangentially (the map has no derivative there).

    Notes
    -----
    The 3-D map is discontinuous across the rolling manifold where kinetic friction
    cannot hold a slip that static friction would not start (``mu_k m g < |P_r| <=
    mu_s m g``; ``docs/model.md`` section 7): a point a rounding error off the manifold
    starts a finite slip, a point on it rolls on.  Newton can converge there, onto a
    slipping section point whose orbit returns to the section rolling, a rounding
    error away: the residual is tiny, but the motion from the returned (rolling) state
    is not the orbit's.  Such a point is recognised exactly (the section point slips,
    its image rolls) and rejected with a :class:`ShootingError`.  A genuine orbit
    whose roll ends at the section with a slip onset passes (its image slips too).
    """
    check_params(params)
    if not params.omega > 0.0:
        raise ValueError(f"params.omega must be > 0 for a stroboscopic map, got "
                         f"{params.omega!r}")
    k = check_count("periods", periods, 1)
    start = _check_z0(z0)
    n_tr = check_count("transient_periods", transient_periods, 0)
    ph = finite_real("phase", phase)
    if not 0.0 <= ph < 1.0:
        raise ValueError(f"phase must be in [0, 1), got {phase!r}")
    tolf = finite_real("tol", tol)
    if not tolf > 0.0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
    n_it = check_count("max_iter", max_iter, 1)

    z = start if start is not None else _from_rest(params, n_tr, ph)
    return _shoot(params, k, z, ph, tolf, n_it)


def _shoot(params: DiskParams, k: int, z: np.ndarray, phase: float, tol: float,
           max_iter: int) -> PeriodicOrbit:
    pm = poincare_map(params, periods=k, phase=phase)
    shooter = _Shooter(pm, params, tol, max_iter)
    z, mj, it = shooter.run(np.array(z, dtype=float))
    if mj.manifold == "slip" and mj.regimes[-1] == "roll" \
            and pm.jacobian(mj.z_next).manifold == "roll":
        raise ShootingError(
            f"Newton shooting for a period-{k} orbit (omega={params.omega!r}, mu_s="
            f"{params.mu_s!r}, phase={phase!r}) converged onto the map's discontinuity at "
            f"the rolling manifold: z={z.tolist()!r} slips (contact velocity "
            f"{float(z[1] - params.R * z[2])!r}), its image rolls on; not a periodic motion",
            shooter.history, at_discontinuity=True)
    orbit = _build(params, pm, z, mj, it, shooter.history, k)
    j = minimal_period(params, orbit.points)
    if j == k:
        return orbit
    try:
        short = _shoot(params, j, z, phase, tol, max_iter)
    except ShootingError:
        return orbit        # not confirmed: keep the period-k orbit as found
    return PeriodicOrbit(**{**short.__dict__, "requested_periods": k,
                            "iterations": it + short.iterations,
                            "residuals": orbit.residuals + short.residuals})
