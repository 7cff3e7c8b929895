"""Shared cases and finite-difference tools of the dynamics tests."""

from __future__ import annotations

import functools

import numpy as np

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.dynamics import full_state, poincare_map, reduce_state
from rollslip_analytic.model.switching import run_start

#: The thesis's periodic roll-slip case (one slip per period after a transient).
ROLLSLIP = DiskParams.thesis(omega=0.815, mu_s=0.004)
#: The thesis's irregular case.
CHAOS = DiskParams.thesis(omega=0.815, mu_s=0.01)
#: Pure rolling (mu_s = 10 never slips).
ROLLING = DiskParams.thesis(omega=0.83, mu_s=10.0)
#: Pure slip with two reversals per period (mu_s = mu_k and strong forcing; found
#: by a run from rest: no roll after the first periods).
PURE_SLIP = DiskParams.thesis(omega=0.815, mu_s=0.003, F=0.1)


@functools.lru_cache(maxsize=None)
def attractor_state(params: DiskParams, transient: int, phase: float) -> tuple:
    """The full state at the section ``(transient + phase) T`` of a run from rest."""
    T = params.period
    sol = solve(params, (transient + phase) * T, keep=1)
    return tuple(sol.table.y_end[-1].tolist())


def section_point(params: DiskParams, transient: int, phase: float):
    """``(pm, z, n)``: the map with that phase and the attractor point at section ``n``."""
    pm = poincare_map(params, phase=phase)
    return pm, reduce_state(attractor_state(params, transient, phase)), transient


def manifold_basis(params: DiskParams, manifold: str) -> np.ndarray:
    """Columns: the coordinate directions of the map's domain in ``(x, v, W)``."""
    if manifold == "roll":
        return np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0 / params.R]])
    return np.eye(3)


def perturbed(params: DiskParams, z: np.ndarray, dz: np.ndarray, manifold: str) -> np.ndarray:
    """``z + dz``, kept on the rolling manifold (``W = v/R`` exactly) when asked."""
    out = z + dz
    if manifold == "roll":
        out[2] = out[1] / params.R
    return out


def fd_jacobian(pm, z, n: int, h: float, manifold: str) -> np.ndarray:
    """Central differences of the map along the manifold's coordinates, step ``h``;
    ``(2, 2)`` on the rolling manifold (the ``(x, v)`` rows), else ``(3, 3)``."""
    E = manifold_basis(pm.params, manifold)
    cols = []
    for j in range(E.shape[1]):
        zp = pm(perturbed(pm.params, z, h * E[:, j], manifold), n)
        zm = pm(perturbed(pm.params, z, -h * E[:, j], manifold), n)
        cols.append((zp - zm) / (2.0 * h))
    fd = np.column_stack(cols)
    return fd[:2] if manifold == "roll" else fd


def fd_errors(pm, z, n, J, manifold, steps):
    """Largest entry of ``|FD(h) - J|`` for each step ``h``."""
    return [float(np.abs(fd_jacobian(pm, z, n, h, manifold) - J).max()) for h in steps]


def two_trajectory_exponent(params: DiskParams, y0, t0: float, periods: int,
                            d0: float = 1e-9) -> tuple[float, np.ndarray]:
    """The largest Lyapunov exponent from a reference and a perturbed exact run
    (Benettin's two-trajectory method): the perturbed state is put back at distance
    ``d0`` from the reference (in ``(x, v, W)``) along their difference after every
    period.  A perturbed point next to a rolling reference point is kept on the
    rolling manifold (``W = v/R``), since any ``vc != 0`` there starts a slip.

    Returns the exponent [1/s] and the per-period logs of the growth."""
    T = params.period
    yr = np.array(y0, dtype=float)
    u = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
    logs = np.empty(periods)
    t = t0
    for i in range(periods):
        zr = reduce_state(yr)
        rolling = run_start(params, t, yr)[0].value == "roll"
        zp = zr + d0 * u
        if rolling:
            zp[2] = zp[1] / params.R
        d_start = np.linalg.norm(zp - zr)
        ref = solve(params, t + T, y0=yr, t0=t, keep=1).table.y_end[-1]
        per = solve(params, t + T, y0=full_state(zp), t0=t, keep=1).table.y_end[-1]
        diff = reduce_state(per) - reduce_state(ref)
        d = np.linalg.norm(diff)
        logs[i] = np.log(d / d_start)
        u = diff / d
        yr = ref
        t += T
    return float(logs.sum() / (periods * T)), logs
