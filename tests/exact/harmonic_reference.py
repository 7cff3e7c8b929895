"""An independent reference for the kernel's extra harmonics: each segment of an exact run
integrated again from its start state with scipy's DOP853 (``rtol = 1e-12``), the loading
and the regime equations written out here from ``docs/model.md`` sections 1 and 3 (not from
the package's force functions), and the switching conditions checked on that integration."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from rollslip_analytic import DiskParams

RTOL = 1e-12


def shear(p: DiskParams, t):
    """``F(t) = F_mean + F sin(omega t) + sum_j A_j sin(j omega t + phi_j)``."""
    w = p.omega
    f = p.F_mean + p.F * np.sin(w * t)
    for j, a, ph in p.harmonics:
        f = f + a * np.sin(j * w * t + ph)
    return f


def normal(p: DiskParams, t):
    """``N(t) = N_mean + sum_j B_j sin(j omega t + psi_j)`` (``N_mean = m g`` by default)."""
    n = (p.m * p.g if p.N_mean is None else p.N_mean) + 0.0 * np.asarray(t, dtype=float)
    for j, b, ps in p.normal_harmonics:
        n = n + b * np.sin(j * p.omega * t + ps)
    return n


def rhs(p: DiskParams, s: int):
    """The regime's equations for ``(x, x', theta, theta')``: rolling (``s = 0``)
    ``(m + I/R^2) x'' = Q``, ``theta = x/R``; slip ``m x'' = Q - s mu_k N(t)``,
    ``I theta'' = s mu_k N(t) R``; ``Q = F(t) - c x' - k (x - L)``."""
    m, c, k, L, R, I = p.m, p.c, p.k, p.L, p.R, p.I
    me = m + I / R ** 2

    def f(t, y):
        Q = shear(p, t) - c * y[1] - k * (y[0] - L)
        if s == 0:
            a = Q / me
            return [y[1], a, y[3], a / R]
        fk = s * p.mu_k * normal(p, t)
        return [y[1], (Q - fk) / m, y[3], fk * R / I]
    return f


def rolling_force(p: DiskParams, t, x, v):
    """``P_r = I/(I + m R^2) Q``."""
    Q = shear(p, t) - p.c * v - p.k * (x - p.L)
    return p.I / (p.I + p.m * p.R ** 2) * Q


def integrate(p: DiskParams, seg, n_dense: int = 0):
    """One segment integrated from its start state: ``(end state, dense times, dense
    states)``."""
    s = seg.regime.sign
    ts = np.linspace(seg.t_start, seg.t_end, n_dense) if n_dense else None
    scale = max(1e-3, float(np.max(np.abs(seg.y_start))))
    r = solve_ivp(rhs(p, s), (seg.t_start, seg.t_end), list(seg.y_start), method="DOP853",
                  rtol=RTOL, atol=RTOL * 1e-3 * scale, t_eval=ts, dense_output=False)
    assert r.success, r.message
    return r.y[:, -1], r.t, r.y


def segment_errors(p: DiskParams, sol, n_dense: int = 200):
    """Per segment: the end-state difference (exact - reference), the largest
    difference over ``n_dense`` interior times, and the worst interior margins of the
    exit conditions on the reference (rolling ``|P_r| - mu_s N``, must stay < 0; slip
    ``s vc``, must stay > 0) with where it is."""
    rows = []
    for seg in sol.segments:
        if seg.t_end == seg.t_start:
            continue
        y_ref, t, Y = integrate(p, seg, n_dense)
        y_ex = seg.dense(t)
        end = np.asarray(seg.y_end) - y_ref
        inner = np.max(np.abs(y_ex - Y), axis=1)
        s = seg.regime.sign
        if s == 0:
            g = np.abs(rolling_force(p, t, Y[0], Y[1])) - p.mu_s * normal(p, t)
        else:
            g = s * (Y[1] - p.R * Y[3])
        rows.append((seg, end, inner, t, g))
    return rows


def exit_gap(p: DiskParams, seg) -> float:
    """The exit condition at the segment's end from its end state: rolling ``|P_r| -
    mu_s N(t)``, slip ``vc``."""
    x, v, _, thd = seg.y_end
    if seg.regime.sign == 0:
        return abs(float(rolling_force(p, seg.t_end, x, v))) - p.mu_s * float(normal(p, seg.t_end))
    return v - p.R * thd


__all__ = ["shear", "normal", "rhs", "rolling_force", "integrate", "segment_errors",
           "exit_gap", "math"]
