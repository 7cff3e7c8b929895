"""An independent reference for the kernel's extra harmonics: each segment of an exact run
integrated again from its start state with scipy's DOP853 (``rtol = 1e-12``), the loading
and the regime equations written out here from ``docs/model.md`` sections 1 and 3 (not from
the package's force functions), with the switching events located by ``solve_ivp``.

Time: each segment is integrated in its own local time ``u = t - t_start`` and each
sinusoid ``sin(j omega t + phi)`` evaluated as ``sin(j omega u + theta_j)`` with
``theta_j = j omega t_start + phi`` reduced modulo ``2 pi`` in 40-digit arithmetic
(mpmath), so that the reference stays accurate at large times (at ``t ~ 1e5`` s a
float64 ``j omega t`` is off by ~1e-11 rad, and the integrator's own steps ``t + h``
would be rounded to ~1e-11 s).
"""

from __future__ import annotations

import mpmath
import numpy as np
from scipy.integrate import solve_ivp

from rollslip_analytic import DiskParams

RTOL = 1e-12


class Loading:
    """``F`` and ``N`` of ``params`` as functions of the local time ``u = t - t_ref``."""

    def __init__(self, p: DiskParams, t_ref: float = 0.0) -> None:
        self.p, self.t_ref = p, float(t_ref)
        with mpmath.workdps(40):
            def ph(j: int, phase: float) -> float:
                x = mpmath.mpf(j) * mpmath.mpf(p.omega) * mpmath.mpf(t_ref) + mpmath.mpf(phase)
                return float(mpmath.fmod(x, 2 * mpmath.pi))
            self.shear = [(j * p.omega, a, ph(j, f)) for j, a, f in p.harmonics]
            if p.F != 0.0:
                self.shear.append((p.omega, p.F, ph(1, 0.0)))
            self.normal = [(j * p.omega, b, ph(j, s)) for j, b, s in p.normal_harmonics]
        self.n_mean = p.m * p.g if p.N_mean is None else p.N_mean

    def F(self, t):
        """``F(t) = F_mean + F sin(omega t) + sum_j A_j sin(j omega t + phi_j)``."""
        u = np.asarray(t, dtype=float)
        f = self.p.F_mean + 0.0 * u
        for nu, a, th in self.shear:
            f = f + a * np.sin(nu * u + th)
        return f

    def N(self, t):
        """``N(t) = N_mean + sum_j B_j sin(j omega t + psi_j)``."""
        u = np.asarray(t, dtype=float)
        n = self.n_mean + 0.0 * u
        for nu, b, th in self.normal:
            n = n + b * np.sin(nu * u + th)
        return n

    def rhs(self, s: int):
        """The regime's equations for ``(x, x', theta, theta')``: rolling (``s = 0``)
        ``(m + I/R^2) x'' = Q``, ``theta' = x'/R``; slip ``m x'' = Q - s mu_k N(t)``,
        ``I theta'' = s mu_k N(t) R``; ``Q = F(t) - c x' - k (x - L)``."""
        p = self.p
        m, c, k, L, R, I = p.m, p.c, p.k, p.L, p.R, p.I
        me = m + I / R ** 2

        def f(t, y):
            Q = self.F(t) - c * y[1] - k * (y[0] - L)
            if s == 0:
                a = Q / me
                return [y[1], a, y[3], a / R]
            fk = s * p.mu_k * self.N(t)
            return [y[1], (Q - fk) / m, y[3], fk * R / I]
        return f

    def rolling_force(self, t, x, v):
        """``P_r = I/(I + m R^2) Q``."""
        p = self.p
        return p.I / (p.I + p.m * p.R ** 2) * (self.F(t) - p.c * v - p.k * (x - p.L))

    def gap(self, t, y):
        """Rolling: ``|P_r| - mu_s N(t)``."""
        return abs(self.rolling_force(t, y[0], y[1])) - self.p.mu_s * self.N(t)

    def events(self, s: int):
        """The exit events of regime ``s`` for ``solve_ivp`` (terminal, directional):
        rolling ``+-P_r - mu_s N(t)`` rising through 0, slip ``vc`` falling through 0
        (``s = 1``) or rising (``s = -1``)."""
        p = self.p
        if s == 0:
            def up(t, y):
                return self.rolling_force(t, y[0], y[1]) - p.mu_s * self.N(t)

            def down(t, y):
                return -self.rolling_force(t, y[0], y[1]) - p.mu_s * self.N(t)
            evs = [up, down]
        else:
            def vc(t, y):
                return y[1] - p.R * y[3]
            vc.direction = -float(s)
            evs = [vc]
        for e in evs:
            e.terminal = True
            if s == 0:
                e.direction = 1.0
        return evs

    def integrate(self, seg, u_stop: float | None = None, u_eval=None,
                  events: bool = False):
        """One segment integrated in its local time from its start state to ``u_stop``
        (default its end); ``t_ref`` must be the segment's start."""
        assert self.t_ref == seg.t_start
        s = seg.regime.sign
        scale = max(1e-3, float(np.max(np.abs(seg.y_start))))
        # with events, steps of at most 1/400 period: solve_ivp looks for sign changes only
        # between its steps, and with a varying normal load an excursion of |P_r| - mu_s N(t)
        # above 0 can be shorter than a DOP853 step (a 2 omega case has one of ~0.3 s)
        kw = {"max_step": 2.0 * np.pi / self.p.omega / 400.0} if events else {}
        r = solve_ivp(self.rhs(s), (0.0, seg.t_end - seg.t_start if u_stop is None else u_stop),
                      list(seg.y_start), method="DOP853", rtol=RTOL, atol=RTOL * 1e-3 * scale,
                      t_eval=u_eval, events=self.events(s) if events else None, **kw)
        assert r.status >= 0, r.message
        return r


def chained(p: DiskParams, seg, times) -> np.ndarray:
    """The reference state at absolute ``times`` inside the segment, each reached by a
    fresh integration from the previous one (no dense-output interpolation: DOP853's
    interpolant is less accurate than its steps)."""
    ref = Loading(p, seg.t_start)
    out = []
    u0, y0 = 0.0, np.asarray(seg.y_start, dtype=float)
    s = seg.regime.sign
    for t in times:
        u = t - seg.t_start
        if u > u0:
            scale = max(1e-3, float(np.max(np.abs(y0))))
            r = solve_ivp(ref.rhs(s), (u0, u), list(y0), method="DOP853", rtol=RTOL,
                          atol=RTOL * 1e-3 * scale)
            u0, y0 = u, r.y[:, -1]
        out.append(y0)
    return np.array(out).T
