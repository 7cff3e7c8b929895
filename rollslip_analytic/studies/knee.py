"""The knee metrics' parts that are not quadratures: the distance rolled and the peak
contact force (:func:`~rollslip_analytic.studies.metrics.steady_state_metrics`).

Both work on the arrays :func:`steady_state_metrics` builds: the window's segments
``seg`` (indices into the solution's table) with their overlap ``[lo, hi]`` with the
window, cut into quadrature pieces with their nodes ``tt`` (grouped by segment, in
time order) and the states there.  The methods and their accuracy are stated in
:mod:`rollslip_analytic.studies.metrics`.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..model import forces
from ..solution import Solution

__all__ = ["SegmentEnds", "segment_ends", "normal_at", "theta_variation",
           "peak_contact_force"]


class SegmentEnds(NamedTuple):
    """Each window segment's first and last instant (``lo``, ``hi``) and the states there
    (``y_lo``, ``y_hi``, shape ``(4, n)``)."""

    lo: np.ndarray
    hi: np.ndarray
    y_lo: np.ndarray
    y_hi: np.ndarray


def segment_ends(solution: Solution, seg: np.ndarray, lo: np.ndarray,
                 hi: np.ndarray) -> SegmentEnds:
    """The states at both ends of every window segment, in one evaluation."""
    if seg.size == 0:
        empty = np.empty((4, 0))
        return SegmentEnds(lo, hi, empty, empty)
    y = solution.states_in(np.repeat(seg, 2), np.column_stack((lo, hi)).ravel())
    return SegmentEnds(lo, hi, y[:, 0::2], y[:, 1::2])


def normal_at(p: Any, t: np.ndarray) -> np.ndarray | None:
    """``N(t)`` at the times ``t``, or ``None`` for a constant normal load."""
    if not p.varying_load:
        return None
    return np.asarray(forces.normal_load(p, t, np)[0], dtype=float)


def _theta_accel(p: Any, slip: np.ndarray, s: np.ndarray, t: np.ndarray, y: np.ndarray
                 ) -> np.ndarray:
    """``theta''`` at states ``y`` at times ``t``: ``Q / (m_eff R)`` rolling, ``s mu_k N(t)
    R / I`` slipping in direction ``s``."""
    roll = forces.applied_force_array(p, t, y[0], y[1]) / (p.m_eff * p.R)
    return np.where(slip, s * forces.kinetic_friction(p, t, np) * p.R / p.I, roll)


def theta_variation(solution: Solution, seg: np.ndarray, sign: np.ndarray, ends: SegmentEnds,
                    counts: np.ndarray, tt: np.ndarray, thd: np.ndarray) -> float:
    """The total variation of ``theta`` over the window segments (``sign`` their slip
    directions, 0 rolling): ``sum |theta(z_{k+1}) -
    theta(z_k)|`` over each segment's ends and the zeros of ``theta'`` between them
    (``counts`` nodes ``tt`` per segment, ``thd`` = ``theta'`` there)."""
    n = seg.size
    if n == 0:
        return 0.0
    counts = np.asarray(counts, dtype=np.int64)
    # every segment's samples in time order: lo, its nodes, hi (placed in O(n))
    width = counts + 2
    off = np.cumsum(width) - width
    total = int(width.sum())
    times = np.empty(total)
    vals = np.empty(total)
    owner = np.repeat(np.arange(n), width)
    node_owner = np.repeat(np.arange(n), counts)
    node_pos = off[node_owner] + 1 + (np.arange(tt.size) - (np.cumsum(counts) - counts)[node_owner])
    times[off], vals[off] = ends.lo, ends.y_lo[3]
    times[off + width - 1], vals[off + width - 1] = ends.hi, ends.y_hi[3]
    times[node_pos], vals[node_pos] = tt, thd
    # sign changes between consecutive samples of one segment (signs compared)
    same = owner[1:] == owner[:-1]
    change = same & (((vals[:-1] > 0.0) & (vals[1:] < 0.0)) |
                     ((vals[:-1] < 0.0) & (vals[1:] > 0.0)))
    k = np.flatnonzero(change)
    th_ends = np.abs(ends.y_hi[2] - ends.y_lo[2])
    if k.size == 0:
        return math.fsum(th_ends.tolist())
    ta, tb, fa, fb = times[k], times[k + 1], vals[k], vals[k + 1]
    zs = owner[k]
    idx = seg[zs]
    slip = sign[zs] != 0
    # Newton on theta' with theta'' from the regime's equations (rolling: x''/R with
    # m_eff x'' = Q; slip s: s mu_k N(t) R / I), from the linear interpolation of the
    # bracket (error ~ h^2): quadratic convergence reaches rounding in about three steps
    z = ta - fa * (tb - ta) / (fb - fa)
    p = solution.params
    yz = solution.states_in(idx, z)
    for _ in range(8):
        acc = _theta_accel(p, slip, sign[zs], z, yz)
        step = np.where(acc != 0.0, yz[3] / np.where(acc != 0.0, acc, 1.0), 0.0)
        z_new = np.clip(z - step, ta, tb)
        moved = np.abs(z_new - z)
        z = z_new
        yz = solution.states_in(idx, z)
        if bool(np.all(moved <= 4.0 * 2.220446049250313e-16 * np.maximum(np.abs(z), 1.0))):
            break
    th_z = yz[2]
    # per segment: |theta(z1) - theta(lo)| + sum |theta(z_{i+1}) - theta(z_i)| + |theta(hi) - theta(z_m)|
    has = np.zeros(n, dtype=bool)
    has[zs] = True
    steps = [th_ends[~has]]
    first = np.r_[True, zs[1:] != zs[:-1]]
    last = np.r_[zs[1:] != zs[:-1], True]
    steps.append(np.abs(th_z[first] - ends.y_lo[2][zs[first]]))
    steps.append(np.abs(ends.y_hi[2][zs[last]] - th_z[last]))
    inner = ~first
    steps.append(np.abs(th_z[inner] - th_z[np.flatnonzero(inner) - 1]))
    return math.fsum(np.concatenate(steps).tolist())


def _contact_abs(p: Any, slip: np.ndarray, t: np.ndarray, y: np.ndarray, fk: Any
                 ) -> np.ndarray:
    """``|P|`` at states ``y`` (shape ``(4, m)``) at times ``t``: ``|P_r|`` where rolling,
    ``mu_k N(t)`` (``fk``, a scalar or per-time array) where slipping."""
    roll = np.abs(forces.rolling_force_array(p, t, y[0], y[1]))
    return np.where(slip, fk, roll)


def peak_contact_force(solution: Solution, seg: np.ndarray, sign: np.ndarray,
                       ends: SegmentEnds, piece_seg: np.ndarray, starts: np.ndarray,
                       hp: np.ndarray, nodes: int, tt: np.ndarray, y: np.ndarray,
                       slipping: np.ndarray, fk: Any) -> float:
    """``max |P|`` over the window: the nodes, the segment ends, then Brent's method on
    the best node's piece."""
    from scipy.optimize import minimize_scalar

    p = solution.params
    if tt.size == 0:
        return 0.0
    mag = _contact_abs(p, slipping, tt, y, fk)
    slip_s = sign != 0
    best = float(mag.max())
    for t_end, y_end in ((ends.lo, ends.y_lo), (ends.hi, ends.y_hi)):
        fk_end = forces.kinetic_friction(p, t_end, np)
        best = max(best, float(_contact_abs(p, slip_s, t_end, y_end, fk_end).max()))
    piece = int(np.argmax(mag)) // nodes
    k_seg = int(piece_seg[piece])
    a0 = float(starts[piece])
    b0 = min(a0 + float(hp[piece]), float(ends.hi[k_seg]))
    i_seg = np.array([seg[k_seg]])
    slip_k = np.array([bool(slip_s[k_seg])])

    def neg(t: float) -> float:
        tv = np.array([t])
        ys = solution.states_in(i_seg, tv)
        return -float(_contact_abs(p, slip_k, tv, ys, forces.kinetic_friction(p, tv, np))[0])

    if b0 > a0:
        T = p.period if math.isfinite(p.period) else (b0 - a0)
        res = minimize_scalar(neg, bounds=(a0, b0), method="bounded",
                              options={"xatol": 1e-12 * T})
        best = max(best, -float(res.fun))
    return best
