"""Exactness of the method under test, confirmed in mpmath.

``exact_events`` confirms event times and end states with the mpmath twin
(:func:`~rollslip_analytic.check.highprec.confirm_segment`); ``exact_ode`` checks
that each segment's dense output satisfies its regime's ODE (``docs/model.md``,
section 3), in integral form, with the applied force ``Q`` of
:func:`rollslip_analytic.model.forces.applied_force` evaluated in mpmath.
"""

from __future__ import annotations

from typing import cast

import mpmath
import numpy as np

from ...model import forces
from ...model.params import DiskParams
from ...model.switching import EPS
from ..highprec import HPSegment, confirm_segment, mp_fields
from .cases import Case, Method
from .measures import GL_N, ULP_DISCOUNT, panels, pick_segments, segment_scales, t_allow
from .outcomes import Outcome, fail
from .tolerances import (MP_SEGMENTS, TOL_EVENT_RESIDUAL, TOL_EVENT_TIME, TOL_ODE_RESIDUAL,
                         TOL_STATE_MP)

__all__ = ["check_exact_events", "check_exact_ode"]


def check_exact_events(case: Case, method: Method) -> Outcome:
    """Float64 event times and end states confirmed in mpmath
    (:func:`~rollslip_analytic.check.highprec.confirm_segment`, 40 digits) for up to
    ``MP_SEGMENTS`` segments: event time within ``TOL_EVENT_TIME`` (relative to
    ``max(|t|, T_c)``) of the mpmath root, or, for an ill-conditioned near-tangent
    event, a backward error (exact exit function at the float64 time over the size of
    its terms) below ``TOL_EVENT_RESIDUAL``; end state (at the float64 time) within
    ``TOL_STATE_MP`` of the mpmath state.

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    prop = "exact_events"
    p = case.params
    sol = method.run(case)
    worst = 0.0
    notes = {"segments": 0}
    maxima = {"end_state": 0.0, "event_residual": 0.0}
    for i in pick_segments(sol, MP_SEGMENTS):
        seg = sol.segments[i]
        S = segment_scales(p, seg)
        rep = confirm_segment(p, seg, scales=S)
        notes["segments"] += 1
        e_state = max(0.0, rep.end_state_error - t_allow(p, seg.t_end))
        if e_state > TOL_STATE_MP:
            fail(prop, f"segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): float64 "
                        f"end state differs from mpmath by {rep.end_state_error:.3e} "
                        f"(per component {rep.end_state_errors})", e_state, TOL_STATE_MP)
        maxima["end_state"] = max(maxima["end_state"], e_state)
        if rep.event is None:
            continue
        # backward error net of the time resolution (|f'| times ulps of t)
        e_res = max(0.0, rep.event_residual - t_allow(p, seg.t_end))
        maxima["event_residual"] = max(maxima["event_residual"], e_res)
        if rep.event.converged and rep.event_time_error <= TOL_EVENT_TIME:
            worst = max(worst, rep.event_time_error)
            continue
        # ill-conditioned: the float64 time must be a root of the exact exit function
        if e_res <= TOL_EVENT_RESIDUAL:
            notes["ill-conditioned"] = notes.get("ill-conditioned", 0) + 1
            continue
        fail(prop, f"segment {i} ({seg.regime.value}) ends at t={seg.t_end!r} ({seg.end_reason.value}): "
                    f"mpmath event time {rep.event.t if rep.event.converged else 'not found'}, "
                    f"relative time error {rep.event_time_error:.3e}, exact exit function there "
                    f"{rep.event_residual:.3e} of its terms",
              rep.event_time_error, TOL_EVENT_TIME)
    return Outcome(worst, TOL_EVENT_TIME, notes, maxima)


def check_exact_ode(case: Case, method: Method) -> Outcome:
    """Each segment's float64 dense output satisfies its ODE (up to ``MP_SEGMENTS``
    segments).  The residual is checked in integral form, in mpmath, on every
    Gauss-Legendre panel ``[a, b]`` of the segment (:func:`.measures.panels`):
    ``x(b) - x(a) - int x'``, ``x'(b) - x'(a) - int x''(t, x, x')``,
    ``theta(b) - theta(a) - int theta'`` and ``theta'(b) - theta'(a) - int theta''``,
    with ``x''``, ``theta''`` from the regime's ODE evaluated exactly on the float64
    samples (the shear forcing ``F(t)`` and, slipping, the friction ``s mu_k N(t)`` at
    each node) and the sums in mpmath; each relative to the segment's state scales,
    tolerance ``TOL_ODE_RESIDUAL``.  Interior points are also compared with the
    mpmath twin (``TOL_STATE_MP``).

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    prop = "exact_ode"
    p = case.params
    sol = method.run(case)
    worst = 0.0
    notes = {"segments": 0, "panels": 0}
    maxima = {"pointwise_vs_mp": 0.0}
    mp = mpmath.mpf
    mq = mp_fields(p, 40)   # the parameters as exact mpf numbers, for model.forces
    fp = cast(DiskParams, mq)   # forces reads only fields that MPFields carries
    m, m_eff, R, fk = mq.m, mq.m_eff, mq.R, mq.kinetic_force
    with mpmath.workdps(40):
        th_acc_slip = fk * R / mq.I
    for i in pick_segments(sol, MP_SEGMENTS):
        seg = sol.segments[i]
        if seg.t_end <= seg.t_start:
            continue
        S = segment_scales(p, seg)
        nodes, weights, edges = panels(p, seg.t_start, seg.t_end)
        Yn = seg.dense(nodes)
        Ye = seg.dense(edges)
        s = seg.regime.sign
        with mpmath.workdps(40):
            npan = len(edges) - 1
            worst_seg = 0.0
            for j in range(npan):
                sl = slice(j * GL_N, (j + 1) * GL_N)
                ix = iv = ith = ithd = mp(0)
                for tt, ww, x, v, th, thd in zip(nodes[sl], weights[sl], Yn[0, sl], Yn[1, sl],
                                                 Yn[2, sl], Yn[3, sl]):
                    w_ = mp(ww)
                    Q = forces.applied_force(fp, mp(tt), mp(x), mp(v), mpmath)
                    if s == 0:
                        acc = Q / m_eff
                        tacc = acc / R
                    elif p.varying_load:
                        # the friction s mu_k N(t) at the node, in mpmath
                        fk_t = forces.kinetic_friction(fp, mp(tt), mpmath)
                        acc = (Q - s * fk_t) / m
                        tacc = s * fk_t * R / mq.I
                    else:
                        acc = (Q - s * fk) / m
                        tacc = s * th_acc_slip
                    ix += w_ * mp(v)
                    iv += w_ * acc
                    ith += w_ * mp(thd)
                    ithd += w_ * tacc
                d = [mp(Ye[r, j + 1]) - mp(Ye[r, j]) for r in range(4)]
                # discount the float64 resolution of the samples: ULP_DISCOUNT ulps of
                # the end values and the time-rounding allowance at both ends
                al = 2.0 * t_allow(p, seg.t_end)
                res = [max(0.0, float(abs(d[r] - ig)) - ULP_DISCOUNT * EPS *
                           (abs(Ye[r, j]) + abs(Ye[r, j + 1]))) / S[r] - al
                       for r, ig in enumerate((ix, iv, ith, ithd))]
                worst_seg = max(worst_seg, max(res))
            notes["panels"] += npan
        tol_res = TOL_ODE_RESIDUAL
        if worst_seg > tol_res:
            fail(prop, f"segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): ODE "
                        f"residual {worst_seg:.3e} of the state scales", worst_seg, tol_res)
        worst = max(worst, worst_seg)
        # interior points against the mpmath twin
        hp = HPSegment(p, seg.regime, seg.t_start, seg.y_start)
        tt = seg.t_start + (seg.t_end - seg.t_start) * np.array([0.13, 0.37, 0.61, 0.89])
        Yd = seg.dense(tt)
        for j, t in enumerate(tt):
            ym = hp.state(float(t))
            e = max(max(0.0, abs(float(mp(Yd[r, j]) - ym[r])) - ULP_DISCOUNT * EPS * abs(Yd[r, j]))
                    / S[r] for r in range(4)) - t_allow(p, float(t))
            tol_pt = TOL_STATE_MP
            if e > tol_pt:
                fail(prop, f"segment {i} ({seg.regime.value}): dense output at t={float(t)!r} differs "
                            f"from the mpmath twin by {e:.3e} of the scales", e, tol_pt)
            maxima["pointwise_vs_mp"] = max(maxima["pointwise_vs_mp"], e)
        notes["segments"] += 1
    return Outcome(worst, TOL_ODE_RESIDUAL, notes, maxima)
