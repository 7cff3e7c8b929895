"""Physics of the method's solutions: continuity, the rolling constraint, the
friction cone and the slip direction (``docs/model.md``, sections 3 and 6).

The rolling force and its rate come from :mod:`rollslip_analytic.model.forces`.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
from scipy.optimize import brentq

from ...model import forces
from ...model.params import DiskParams
from ...model.regimes import Regime
from ...model.switching import EPS, TIE_BAND
from ...solution import Segment
from .cases import Case, Method
from ..scales import forcing_size
from .measures import ULP_DISCOUNT, acc, panels, sol_scales, state_err, t_allow, theta_acc
from .outcomes import Outcome, fail
from .tolerances import TOL_PHYSICS

__all__ = ["check_continuity", "check_rolling_constraint", "check_friction_bound",
           "check_slip_sign"]


def _sample(p: DiskParams, seg: Segment) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes plus panel edges of a segment, sorted: ``(t, Y)``."""
    nodes, _w, edges = panels(p, seg.t_start, seg.t_end)
    t = np.unique(np.concatenate([nodes, edges]))
    return t, seg.dense(t)


def _refine_extrema(fun_d: Callable[[float], float], t: np.ndarray, d: np.ndarray,
                    want: str) -> np.ndarray:
    """Times of the local maxima (``want="max"``: ``d`` goes + to -) or minima of a
    function whose derivative ``d`` is sampled at ``t``; ``fun_d(t)`` evaluates the
    derivative.  Located with brentq inside each sign-change bracket."""
    if want == "max":
        idx = np.nonzero((d[:-1] > 0.0) & (d[1:] < 0.0))[0]
    else:
        idx = np.nonzero((d[:-1] < 0.0) & (d[1:] > 0.0))[0]
    out = []
    for i in idx:
        try:
            out.append(brentq(fun_d, t[i], t[i + 1], xtol=1e-15 * max(1.0, abs(t[i])), rtol=4 * EPS))
        except ValueError:
            continue
    return np.array(out)


def check_continuity(case: Case, method: Method) -> Outcome:
    """Continuity at switches: consecutive segments share the switch time exactly and
    the state ``(x, x', theta, theta')`` to ``TOL_PHYSICS`` of the run's scales
    (``theta'`` may change by the located ``vc`` residue only), each segment's dense
    output reproduces its recorded end points, the first segment starts from ``y0``
    (``theta'`` aside for a rolling start, where the solver sets ``x'/R``) at ``t0``,
    and the last ends at ``t_end``.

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
    prop = "continuity"
    p = case.params
    sol = method.run(case)
    S = sol_scales(sol)
    worst = 0.0
    first, last = sol.segments[0], sol.segments[-1]
    if first.t_start != case.t0 or last.t_end != case.t_end:
        fail(prop, f"run covers [{first.t_start!r}, {last.t_end!r}], asked [{case.t0!r}, {case.t_end!r}]")
    y0 = np.array(case.y0_or_default())
    ys = np.array(first.y_start)
    if first.regime is Regime.ROLL:
        y0[3] = ys[3]
        rc = abs(ys[3] - ys[1] / p.R) / S[3]
        worst = max(worst, rc)
        if rc > TOL_PHYSICS:
            fail(prop, f"rolling start with theta_dot={ys[3]!r} != x_dot/R={ys[1] / p.R!r}", rc, TOL_PHYSICS)
    e = state_err(y0, ys, S, t_allow(p, case.t0))
    worst = max(worst, e)
    if e > TOL_PHYSICS:
        fail(prop, f"first segment starts at {tuple(ys)}, y0 = {tuple(y0)} ({e:.3e})", e, TOL_PHYSICS)
    for i, seg in enumerate(sol.segments):
        ends = seg.dense(np.array([seg.t_start, seg.t_end]))
        for j, (rec, name) in enumerate(((seg.y_start, "start"), (seg.y_end, "end"))):
            e = state_err(ends[:, j], rec, S, t_allow(p, seg.t_end))
            worst = max(worst, e)
            if e > TOL_PHYSICS:
                fail(prop, f"segment {i} ({seg.regime.value}): dense output at its {name} "
                            f"{tuple(ends[:, j])} != recorded {rec} ({e:.3e})", e, TOL_PHYSICS)
    for i, (a, b) in enumerate(zip(sol.segments[:-1], sol.segments[1:])):
        if a.t_end != b.t_start:
            fail(prop, f"gap between segments {i} and {i + 1}: {a.t_end!r} != {b.t_start!r}")
        e = state_err(a.y_end, b.y_start, S, t_allow(p, a.t_end))
        worst = max(worst, e)
        if e > TOL_PHYSICS:
            fail(prop, f"state jumps at switch {i + 1} (t={a.t_end!r}, {a.regime.value} -> "
                        f"{b.regime.value}): {a.y_end} -> {b.y_start} ({e:.3e})", e, TOL_PHYSICS)
    return Outcome(worst, TOL_PHYSICS, {"switches": len(sol.segments) - 1})


def check_rolling_constraint(case: Case, method: Method) -> Outcome:
    """On every rolling segment, at its Gauss-Legendre nodes and ends:
    ``|vc| = |x' - R theta'| <= TOL_PHYSICS S_v`` and
    ``|theta - theta_s - (x - x_s)/R| <= TOL_PHYSICS S_theta`` (after discounting
    ``ULP_DISCOUNT`` ulps of the stored numbers).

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
    prop = "rolling_constraint"
    p = case.params
    sol = method.run(case)
    S = sol_scales(sol)
    worst = 0.0
    n = 0
    for i, seg in enumerate(sol.segments):
        if seg.regime is not Regime.ROLL:
            continue
        n += 1
        t, Y = _sample(p, seg)
        vc = Y[1] - p.R * Y[3]
        allow = ULP_DISCOUNT * EPS * (np.abs(Y[1]) + p.R * np.abs(Y[3]))
        e1 = float(np.max(np.maximum(np.abs(vc) - allow, 0.0))) / S[1]
        x_s, th_s = seg.y_start[0], seg.y_start[2]
        dth = Y[2] - th_s - (Y[0] - x_s) / p.R
        allow = ULP_DISCOUNT * EPS * (np.abs(Y[2]) + abs(th_s) + (np.abs(Y[0]) + abs(x_s)) / p.R)
        e2 = float(np.max(np.maximum(np.abs(dth) - allow, 0.0))) / S[2]
        e = max(e1, e2)
        worst = max(worst, e)
        if e > TOL_PHYSICS:
            j = int(np.argmax(np.abs(vc))) if e1 >= e2 else int(np.argmax(np.abs(dth)))
            fail(prop, f"rolling segment {i} (t={seg.t_start!r}..{seg.t_end!r}) violates the rolling "
                        f"constraint at t={t[j]!r}: vc={vc[j]:.3e}, theta drift {dth[j]:.3e} "
                        f"(relative {e:.3e})", e, TOL_PHYSICS)
    return Outcome(worst, TOL_PHYSICS, {"rolling_segments": n})


def check_friction_bound(case: Case, method: Method) -> Outcome:
    """While rolling, ``|P_r| <= mu_s N(t)`` (``mu_s m g`` for a constant load): at every
    Gauss-Legendre node and every local maximum of the gap ``|P_r| - mu_s N(t)``
    (located with brentq on its rate from the dense output; on ``dP_r/dt`` for a
    constant load), ``|P_r| <= mu_s N(t) (1 + TIE_BAND) + TOL_PHYSICS S_P``, ``S_P`` the
    size of the force terms.  A skipped grazing slip onset shows up here.  The
    reported error is ``max(0, |P_r|/(mu_s N(t)) - 1)``.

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
    prop = "friction_bound"
    p = case.params
    sol = method.run(case)
    lim = p.static_limit
    # the largest limit: mu_s (N_mean + sum |B_j|) under a varying load
    lim_top = p.mu_s * p.normal_load + p.mu_s * sum(abs(b) for _, b, _ in p.normal_harmonics) \
        if p.varying_load else lim
    S = sol_scales(sol)
    worst = 0.0
    omg = p.one_minus_gamma
    for i, seg in enumerate(sol.segments):
        if seg.regime is not Regime.ROLL:
            continue
        t, Y = _sample(p, seg)
        Pr = forces.rolling_force_array(p, t, Y[0], Y[1])
        dP = forces.rolling_force_rate_array(p, t, Y[0], Y[1])

        def dfun(tt: float) -> float:
            y = seg.dense(np.array([tt]))[:, 0]
            return float(forces.rolling_force_rate_array(p, tt, y[0], y[1]))

        if p.varying_load:
            # the gap to the moving limit, P_r - mu_s N(t) and -P_r - mu_s N(t): its
            # maxima are where d/dt (P_r -+ mu_s N) changes sign, not where dP_r does
            def dlim(tt: Any) -> Any:
                return p.mu_s * forces.normal_load(p, tt, np)[1]

            tm = _refine_extrema(lambda tt: dfun(tt) - float(dlim(tt)), t, dP - dlim(t), "max")
            tn = _refine_extrema(lambda tt: dfun(tt) + float(dlim(tt)), t, dP + dlim(t), "min")
        else:
            tm = _refine_extrema(dfun, t, dP, "max")
            tn = _refine_extrema(dfun, t, dP, "min")
        te = np.concatenate([tm, tn])
        if te.size:
            Ye = seg.dense(te)
            Pr = np.concatenate([Pr, forces.rolling_force_array(p, te, Ye[0], Ye[1])])
            t = np.concatenate([t, te])
        lim_t = lim if not p.varying_load else p.mu_s * forces.normal_load(p, t, np)[0]
        S_P = lim_top + omg * (forcing_size(p) + p.c * S[1] + p.k * S[0])
        # P_r = (1 - gamma) (F(t) - c x' - k (x - L)) is evaluated from numbers of size
        # |x| and |L| (not |x - L|): ULP_DISCOUNT ulps of its terms, which is what is left
        # of P_r on a disk resting on its equilibrium with a frictionless (zero) limit
        Yd = seg.dense(t)
        ulps = ULP_DISCOUNT * EPS * omg * (forcing_size(p) + p.c * np.abs(Yd[1])
                                           + p.k * (np.abs(Yd[0]) + abs(p.L)))
        excess = (np.abs(Pr) - lim_t * (1.0 + TIE_BAND) - ulps
                  - (TOL_PHYSICS + t_allow(p, seg.t_end)) * S_P)
        ratio = np.abs(Pr) / lim_t if lim > 0 else np.zeros(1)
        j = int(np.argmax(ratio))
        rel = max(0.0, float(ratio[j]) - 1.0) if lim > 0 else 0.0
        worst = max(worst, rel)
        if np.max(excess) > 0.0:
            k = int(np.argmax(excess))
            lk = float(np.broadcast_to(lim_t, t.shape)[k])
            how = (f"relative excess {abs(Pr[k]) / lk - 1:.3e}" if lk > 0.0
                   else f"allowance {float(np.broadcast_to(ulps, t.shape)[k]):.3e}")
            fail(prop, f"rolling segment {i} (t={seg.t_start!r}..{seg.t_end!r}): |P_r| = "
                        f"{abs(Pr[k]):.12g} > mu_s N(t) = {lk:.12g} at t={float(t[k])!r} "
                        f"({how}): a slip onset was skipped", rel, TIE_BAND)
    return Outcome(worst, TIE_BAND, {})


def check_slip_sign(case: Case, method: Method) -> Outcome:
    """While slipping in direction ``s``, ``s vc >= 0``: at every Gauss-Legendre node and
    every local minimum of ``s vc`` (brentq on ``vc' = x'' - R theta''``),
    ``s vc >= -(TOL_PHYSICS S_v + ULP_DISCOUNT ulps)``.  The reported error is the
    most negative ``s vc`` over ``S_v``.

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
    prop = "slip_sign"
    p = case.params
    sol = method.run(case)
    S = sol_scales(sol)
    worst = 0.0
    for i, seg in enumerate(sol.segments):
        if not seg.regime.is_slip:
            continue
        s = seg.regime.sign
        t, Y = _sample(p, seg)

        def dvc(tt: Any, Yt: np.ndarray | None = None) -> Any:
            y = seg.dense(np.atleast_1d(tt)) if Yt is None else Yt
            xdd = acc(p, seg.regime, tt, y[0], y[1])
            return s * (xdd - p.R * theta_acc(p, seg.regime, xdd, tt))

        d = dvc(t, Y)
        tm = _refine_extrema(lambda tt: float(dvc(tt)[0]), t, d, "min")
        if tm.size:
            Ym = seg.dense(tm)
            t = np.concatenate([t, tm])
            Y = np.concatenate([Y, Ym], axis=1)
        svc = s * (Y[1] - p.R * Y[3])
        allow = ULP_DISCOUNT * EPS * (np.abs(Y[1]) + p.R * np.abs(Y[3]))
        bad = -svc - allow - t_allow(p, seg.t_end) * S[1]
        rel = max(0.0, float(np.max(bad)) / S[1])
        worst = max(worst, rel)
        if rel > TOL_PHYSICS:
            k = int(np.argmax(bad))
            fail(prop, f"slip segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): "
                        f"vc = {svc[k] * s:.3e} has the wrong sign at t={t[k]!r} "
                        f"(relative {rel:.3e})", rel, TOL_PHYSICS)
    return Outcome(worst, TOL_PHYSICS, {})
