"""The corrector of :mod:`~rollslip_analytic.dynamics.continuation`: the branch equations
``G(u, lam) = P^k(u; lam) - u`` on one manifold in scaled units, their Newton solution
(with or without the pseudo-arclength condition), and the helpers that judge a change of
the segment sequence (onset rates, cyclic sequences, mirror points).

See the module docstring of :mod:`~rollslip_analytic.dynamics.continuation` for the
method, the scaled units and the tolerances.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..model.errors import SolverError
from ..model.forces import normal_load, rolling_force_and_rate
from ..model.params import DiskParams
from ..model.switching import END_REASON_CODE, EndReason
from .orbits import PeriodicOrbit, _multipliers
from .periodicity import mirror_point
from .poincare import MapJacobian, poincare_map

__all__ = ["TOL"]

#: Corrector convergence: scaled max-norm residual ``|P^k(z) - z|``.  Above the rounding
#: of an exact map evaluation (~1e-15) times the orbit's conditioning ``1/|1 - mu|``
#: (~1e2 for the thesis's weakly damped rolling orbits); a last Newton step is kept when it
#: lowers the residual further.
TOL = 1e-12
_MAX_NEWTON = 10
_FD_REL = 1e-6          # parameter difference step, relative to the parameter scale
#: An onset whose rate ``|dP_r/dt|`` is below this fraction of ``(1 - gamma) F omega``
#: is close to tangential: the graze is then placed where that rate, a smooth function
#: of the parameter along the branch, extrapolates to zero from the two closest points.
_TANGENT_RATE = 1e-2
_SECANT_REACH = 1e3     # the secant is trusted this many point spacings ahead at most
_ONSET = END_REASON_CODE[EndReason.SLIP_ONSET]


class _Fail(Exception):
    """A map evaluation left the piece's manifold or could not be done."""


@dataclass
class _Point:
    """One converged branch point (internal)."""

    lam: float
    u: np.ndarray
    z: np.ndarray
    mj: MapJacobian
    Jt: np.ndarray          # scaled dG/du
    Gl: np.ndarray          # scaled dG/dlam
    seq: tuple[str, ...]
    tau: np.ndarray = field(default_factory=lambda: np.zeros(0))


class _Problem:
    """``G(u, lam)`` on one manifold, in scaled units."""

    def __init__(self, base: DiskParams, param: str, periods: int, phase: float,
                 manifold: str, scales: np.ndarray, lscale: float) -> None:
        self.base, self.param, self.k, self.phase = base, param, periods, phase
        self.manifold = manifold
        self.n = 2 if manifold == "roll" else 3
        self.s = scales
        self.ls = lscale
        self.h = _FD_REL * lscale

    def params(self, lam: float) -> DiskParams:
        try:
            return self.base.replace(**{self.param: lam})
        except ValueError as exc:
            raise _Fail(str(exc)) from None

    def embed(self, u: np.ndarray, p: DiskParams) -> np.ndarray:
        return np.array([u[0], u[1], u[1] / p.R]) if self.n == 2 else np.array(u, float)

    def _map(self, u: np.ndarray, lam: float) -> tuple[np.ndarray, MapJacobian]:
        p = self.params(lam)
        z = self.embed(u, p)
        try:
            mj = poincare_map(p, self.k, self.phase).jacobian(z)
        except (FloatingPointError, SolverError, ValueError) as exc:
            raise _Fail(str(exc)) from None
        if mj.manifold != self.manifold:
            raise _Fail("the section point changed regime")
        return z, mj

    def point(self, X: np.ndarray) -> tuple[_Point, float]:
        """The branch data at scaled ``X`` and its scaled 3-D residual."""
        u, lam = X[:self.n] * self.s[:self.n], float(X[-1] * self.ls)
        z, mj = self._map(u, lam)
        seq = tuple(mj.regimes)
        n = self.n
        Jt = (mj.J - np.eye(n)) * self.s[:n][None, :] / self.s[:n][:, None]
        sides = []
        for sgn in (1.0, -1.0):
            try:
                zs, ms = self._map(u, lam + sgn * self.h)
            except _Fail:
                continue
            if tuple(ms.regimes) == seq:
                sides.append((sgn, (ms.z_next - zs)[:n]))
        G = (mj.z_next - z)[:n]
        if len(sides) == 2:
            Gl = (sides[0][1] - sides[1][1]) / (2.0 * self.h)
        elif len(sides) == 1:
            Gl = sides[0][0] * (sides[0][1] - G) / self.h
        else:
            raise _Fail("no parameter derivative with the same segment sequence")
        Gl = Gl * self.ls / self.s[:n]
        res = float(np.max(np.abs(mj.z_next - z) / self.s))
        return _Point(lam, u, z, mj, Jt, Gl, seq), res

    def scaled(self, pt: _Point) -> np.ndarray:
        return np.append(pt.u / self.s[:self.n], pt.lam / self.ls)

    def correct(self, Xp: np.ndarray, tau: np.ndarray | None) -> _Point | None:
        """Newton from ``Xp`` with the arclength condition along ``tau`` (or at fixed
        parameter when ``tau`` is None); None if it does not converge."""
        X = Xp.copy()
        n = self.n
        row = np.zeros(n + 1)
        row[-1] = 1.0
        best: _Point | None = None
        best_res = math.inf
        for _ in range(_MAX_NEWTON + 1):
            try:
                pt, res = self.point(X)
            except _Fail:
                return best
            if best is not None and not res < best_res:
                return best if best_res <= TOL else None
            if res <= TOL and best is not None and best_res <= TOL:
                return pt
            best, best_res = pt, res
            G = (pt.mj.z_next - pt.z)[:n] / self.s[:n]
            A = np.zeros((n + 1, n + 1))
            A[:n, :n], A[:n, n] = pt.Jt, pt.Gl
            if tau is None:
                A[n] = row
                rhs = np.append(-G, 0.0)
            else:
                A[n] = tau
                rhs = np.append(-G, -float(tau @ (X - Xp)))
            try:
                dX = np.linalg.solve(A, rhs)
            except np.linalg.LinAlgError:
                return best if best_res <= TOL else None
            if not np.all(np.isfinite(dX)):
                return best if best_res <= TOL else None
            X = X + dX
        return best if best_res <= TOL else None

    def tangent(self, pt: _Point, prev: np.ndarray | None, direction: float) -> np.ndarray:
        n = self.n
        A = np.hstack([pt.Jt, pt.Gl[:, None]])
        if prev is None:
            t = np.linalg.svd(A)[2][-1]
            if t[-1] * direction < 0:
                t = -t
        else:
            B = np.vstack([A, prev])
            t = np.linalg.solve(B, np.append(np.zeros(n), 1.0))
        return t / np.linalg.norm(t)


def _onset_rate(p: DiskParams, pt: _Point) -> float:
    """The smallest normalised outward rate of the gap, ``(s dP_r/dt - mu_s dN/dt) /
    scale``, at a slip onset of the orbit (``s`` the new slip's direction; ``inf``
    without onsets); the scale is ``(1 - gamma) |F| omega`` for the thesis's loading,
    the loading's largest possible rates in general."""
    tb = pt.mj.solution.table
    if p.single_harmonic:
        scale = p.one_minus_gamma * abs(p.F) * p.omega
    else:
        scale = p.omega * (p.one_minus_gamma * (abs(p.F) + sum(j * abs(a) for j, a, _ in
                                                               p.harmonics))
                           + p.mu_s * sum(j * abs(b) for j, b, _ in p.normal_harmonics))
    rates = []
    for i in range(len(tb) - 1):
        if int(tb.end_reason[i]) == _ONSET:
            s = 1.0 if int(tb.regime[i + 1]) == 1 else -1.0
            t = float(tb.t_end[i])
            rate = rolling_force_and_rate(p, t, float(tb.y_end[i][0]),
                                          float(tb.y_end[i][1]))[1]
            dthr = p.mu_s * normal_load(p, t)[1] if p.varying_load else 0.0
            rates.append((s * rate - dthr) / scale)
    return min(rates) if rates and scale > 0.0 else math.inf


def _tangent_onset(prob: "_Problem", p1: _Point, p2: _Point) -> float | None:
    """Where the orbit's slowest slip onset becomes tangential: the zero of its outward
    rate ``r(lam)`` (smooth along the branch, zero at the graze), by a secant through
    ``p1`` and ``p2``, the two points closest to it; None when that onset is not close
    to tangential or the secant does not point ahead."""
    r1, r2 = _onset_rate(prob.params(p1.lam), p1), _onset_rate(prob.params(p2.lam), p2)
    if not (0.0 < r2 < _TANGENT_RATE and 0.0 < r1 < 2 * _TANGENT_RATE) or r1 == r2 \
            or p1.lam == p2.lam:
        return None
    lam = p2.lam + (p2.lam - p1.lam) * r2 / (r1 - r2)
    ahead = (lam - p2.lam) * math.copysign(1.0, p2.lam - p1.lam)
    return lam if 0.0 <= ahead <= _SECANT_REACH * abs(p2.lam - p1.lam) else None


def _same_cycle(a: tuple[str, ...], b: tuple[str, ...]) -> bool:
    """Whether two segment sequences are one cycle seen from different sections (the
    section crossed a switch: not a change of the orbit)."""
    def cyc(s: tuple[str, ...]) -> tuple[str, ...]:
        return s[:-1] if len(s) > 1 and s[0] == s[-1] else s
    ca, cb = cyc(a), cyc(b)
    return len(ca) == len(cb) and any(ca == cb[i:] + cb[:i] for i in range(len(cb)))


def _restartable(prob: "_Problem", orbit: PeriodicOrbit) -> bool:
    """Whether the corrector converges at ``orbit`` on its own manifold (a piece can
    start there)."""
    q = _Problem(prob.base, prob.param, prob.k, prob.phase, orbit.manifold, prob.s, prob.ls)
    lam = float(getattr(orbit.params, prob.param))
    X = np.append(orbit.z[:q.n] / q.s[:q.n], lam / q.ls)
    return q.correct(X, None) is not None


def _mirror_point(prob: "_Problem", pt: _Point) -> np.ndarray | None:
    """The section point of the mirror image of ``pt``'s orbit (``None`` when the loading
    has no mirror symmetry)."""
    p = prob.params(pt.lam)
    return mirror_point(p, pt.mj.solution, (prob.phase + 0.5) * p.period)



# ---------------------------------------------------------------------- test functions
_REFINE_ITER = 40       # regula falsi iterations placing a fold, PD, torus or branch point...
_REFINE_TOL = 1e-11     # ...until the arclength bracket is this narrow (scaled units)


def _pd_test(pt: _Point) -> float:
    """``det(J + I)``: changes sign where a real multiplier crosses ``-1``."""
    n = pt.mj.J.shape[0]
    return float(np.linalg.det(pt.mj.J + np.eye(n)))


def _bp_test(pt: _Point) -> float:
    """``det(J - I)``: changes sign where a real multiplier crosses ``+1`` (at a fold
    and at a branch point alike; the tangent tells them apart)."""
    n = pt.mj.J.shape[0]
    return float(np.linalg.det(pt.mj.J - np.eye(n)))


def _torus_test(pt: _Point) -> float:
    m, _ = _multipliers(pt.mj)
    c = [abs(v) for v in m if abs(v.imag) > 1e-12 * max(1.0, abs(v))]
    return max(c) - 1.0 if c else math.nan


def _refine(prob: _Problem, a: _Point, b: _Point, test: Callable[[_Point], float]
            ) -> tuple[float, bool, _Point | None, float]:
    """The parameter where ``test`` changes sign between ``a`` and ``b``, by regula falsi
    (Illinois) in the arclength ``sigma`` along ``a``'s tangent, each trial a corrected
    branch point (so it works through a fold).

    Returns ``(value, refined, point, width)``: ``point`` the last corrected trial (with
    its tangent; None if none converged), ``value`` its parameter (the linear
    interpolation in ``lam`` between ``a`` and ``b`` without one), ``width`` the
    parameter width of the last bracket of trials around the sign change, and
    ``refined`` False when a trial failed before the arclength bracket reached
    ``_REFINE_TOL`` (next to a branch point the corrector's matrix is singular: there
    it stops a little short, ``width`` says how far).
    """
    Xa = prob.scaled(a)
    s0, s1 = 0.0, float(a.tau @ (prob.scaled(b) - Xa))
    f0, f1 = test(a), test(b)
    l0, l1 = a.lam, b.lam
    lam = a.lam + (b.lam - a.lam) * f0 / (f0 - f1)
    side = 0
    last: _Point | None = None
    for _ in range(_REFINE_ITER):
        s = s1 - f1 * (s1 - s0) / (f1 - f0)
        pt = prob.correct(Xa + s * a.tau, a.tau)
        if pt is None or pt.seq != a.seq:
            return lam, False, last, abs(l1 - l0)
        pt.tau = prob.tangent(pt, a.tau, 1.0)
        fs = test(pt)
        if not math.isfinite(fs):
            return lam, False, last, abs(l1 - l0)
        lam, last = pt.lam, pt
        if abs(s1 - s0) <= _REFINE_TOL or fs == 0.0:
            return lam, True, last, abs(l1 - l0)
        if (fs < 0.0) == (f1 < 0.0):
            s1, f1, l1 = s, fs, pt.lam
            f0 = f0 * 0.5 if side == 1 else f0
            side = 1
        else:
            s0, f0, l0 = s, fs, pt.lam
            f1 = f1 * 0.5 if side == -1 else f1
            side = -1
    return lam, True, last, abs(l1 - l0)
