"""Branch switching: the periodic orbit that starts a new branch at a bifurcation point
of a :class:`~rollslip_analytic.dynamics.continuation.Branch`.

:func:`switch_branch` takes a ``period_doubling`` or a ``branch_point`` event of a branch
computed by :func:`~rollslip_analytic.dynamics.continuation.continue_orbit`, locates the
bifurcation point again on the branch (regula falsi on the event's test function, each
trial a corrected branch point, to an arclength bracket of ``1e-11`` scaled units, as the
continuation places its events), and steps off it onto the other branch:

* **period doubling** (a real multiplier ``-1`` of the period-``k`` map ``P^k``): at that
  point the doubled map ``P^{2k}`` has the multiplier ``(-1)^2 = +1``, and the
  period-``2k`` orbits branch off the period-``k`` branch (a pitchfork of ``P^{2k}``).
  The direction is the eigenvector ``v`` of the multiplier ``-1`` (a state direction at
  fixed parameter), made orthogonal to the period-``k`` branch's tangent;
* **branch point** (a real multiplier ``+1`` without a fold): the Jacobian ``[J - I,
  dG/dlam]`` of the branch equations (:mod:`~rollslip_analytic.dynamics.continuation`) has a two-dimensional null space
  there, spanned by the branch's tangent and the direction of the crossing branch.  The
  direction is the null vector orthogonal to the tangent (from the two smallest singular
  values of that matrix).

The first point of the new branch solves ``P^m(u; lam) = u`` (``m = 2k`` or ``k``) with
the condition ``w . (X - X_b - step w) = 0`` (``X = (u, lam)`` in the scaled units of the
continuation, ``X_b`` the bifurcation point, ``w`` the unit direction): the new
branch's point at a distance ``step`` along ``w``, whichever side of the bifurcation in
the parameter it lies on (the corrector finds the parameter: a supercritical and a
subcritical bifurcation are treated alike).  The old branch meets that hyperplane only
at a distance ``~ sqrt(step)``, so Newton from ``X_b + step w`` does not fall back on
it.  The point is then shot again with
:func:`~rollslip_analytic.dynamics.orbits.find_periodic_orbit`, which confirms the
minimal period.  The point found at half the step checks that it lies on a branch through
the bifurcation: its parameter offset must shrink as a pitchfork's (by 4) or a transcritical
branch's (by 2); a step that reaches beyond the local branch (a fold or a graze close to
the bifurcation) is retried shorter.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from ..model.params import finite_real
from ._arclength import _bp_test, _pd_test, _Point, _Problem, _refine
from .continuation import Branch
from .orbits import PeriodicOrbit, ShootingError, find_periodic_orbit
from .periodicity import scaled_distance, state_scales

__all__ = ["switch_branch", "SWITCH_STEP"]

#: Default distance stepped off the bifurcation point along the new branch's direction
#: (scaled units of the continuation: the state over ``(L, omega L, omega L / R)``): far
#: above the corrector's tolerance (1e-12) and the bifurcation point's placement
#: (1e-11), small enough that the new orbit keeps the old one's segment sequence.
SWITCH_STEP = 1e-3
#: Tried in turn if the step fails (a graze within ``step`` of the bifurcation):
#: these fractions of ``step``.
_RETRY = (1.0, 0.25, 0.0625)
#: The new orbit differs from the old one by at least this fraction of the step (the
#: old branch is ``O(step^2)`` away from the hyperplane only near ``X_b``).
_APART = 0.1
#: A point is on the branch through the bifurcation when its parameter offset from it
#: shrinks as a power of the step: halving the step divides the offset by 4 on a
#: pitchfork-like branch (the period-2k branch, a symmetry-breaking pair), by 2 on a
#: transcritical one; this range holds both, with room for the next order.
_LOCAL = (0.15, 0.65)


def _sign_changes(branch: Branch, kind: str) -> list[int]:
    """Indices ``i`` where the event's test function changes sign between branch points
    ``i`` and ``i + 1`` of one piece (from the recorded multipliers: ``det(J -+ I)`` is
    the product of ``mu -+ 1`` over all eigenvalues, the structural zeros a constant
    factor on a piece with one segment sequence)."""
    shift = 1.0 if kind == "period_doubling" else -1.0
    out = []
    for i in range(len(branch) - 1):
        ma, mb = branch.multipliers[i], branch.multipliers[i + 1]
        if branch.pieces[i] != branch.pieces[i + 1] or ma.size != mb.size \
                or branch.sequences[i] != branch.sequences[i + 1]:
            continue
        fa, fb = np.prod(ma + shift).real, np.prod(mb + shift).real
        if (fa < 0.0) != (fb < 0.0) and fa != 0.0 and fb != 0.0:
            out.append(i)
    return out


def _check(branch: Any, event: Any, step: Any, side: Any) -> tuple[float, str, float, int]:
    if not isinstance(branch, Branch):
        raise ValueError(f"branch must be a Branch, got {type(branch).__name__}")
    if isinstance(event, numbers.Integral) and not isinstance(event, bool):
        if not 0 <= int(event) < len(branch.events):
            raise ValueError(f"event must index branch.events (0..{len(branch.events) - 1}), "
                             f"got {event!r}")
        event = branch.events[int(event)]
    if not isinstance(event, tuple) or event not in branch.events:
        raise ValueError(f"event must be one of branch.events or its index, got {event!r}")
    value, kind = event
    if kind not in ("period_doubling", "branch_point"):
        raise ValueError(f"event must be a 'period_doubling' or a 'branch_point', got "
                         f"{kind!r}")
    st = finite_real("step", step)
    if not st > 0.0:
        raise ValueError(f"step must be > 0, got {step!r}")
    if isinstance(side, bool) or side not in (1, -1):
        raise ValueError(f"side must be 1 or -1, got {side!r}")
    return float(value), kind, st, int(side)


def _locate(branch: Branch, value: float, kind: str) -> tuple[_Problem, _Point, np.ndarray]:
    """The bifurcation point on ``branch``, placed again as the continuation placed it."""
    where = _sign_changes(branch, kind)
    if not where:
        raise ShootingError(f"no sign change of the {kind} test function between two "
                            f"points of the branch (the event at {value!r} is not on it)", ())
    v = branch.values
    i = min(where, key=lambda j: max(0.0, min(v[j], v[j + 1]) - value,
                                     value - max(v[j], v[j + 1])))
    span = float(np.ptp(v)) or abs(value) or 1.0
    manifold = "roll" if branch.sequences[i][0] == "roll" else "slip"
    prob = _Problem(branch.base, branch.param, branch.periods, branch.phase, manifold,
                    state_scales(branch.params_at(0)), span)
    pts = []
    for j in (i, i + 1):
        X = np.append(branch.z[j][:prob.n] / prob.s[:prob.n], v[j] / prob.ls)
        pt = prob.correct(X, None)
        if pt is None:
            raise ShootingError(f"the branch point at {branch.param}={v[j]!r} did not "
                                f"converge again", ())
        pts.append(pt)
    a, b = pts
    a.tau = prob.tangent(a, None, math.copysign(1.0, v[i + 1] - v[i]))
    b.tau = prob.tangent(b, a.tau, 1.0)
    test = _pd_test if kind == "period_doubling" else _bp_test
    _, _, pt, _ = _refine(prob, a, b, test)
    if pt is None:
        raise ShootingError(f"the {kind} between {branch.param}={v[i]!r} and {v[i + 1]!r} "
                            f"could not be placed on the branch", ())
    return prob, pt, a.tau


def _direction(prob: _Problem, pt: _Point, kind: str, prior: np.ndarray) -> np.ndarray:
    """The unit direction (scaled ``(u, lam)``) of the new branch at ``pt`` (``prior``:
    the old branch's tangent at a regular point before it)."""
    n, t1 = prob.n, pt.tau
    if kind == "period_doubling":
        eig, vec = np.linalg.eig(np.asarray(pt.mj.J, dtype=float))
        j = int(np.argmin(np.abs(eig + 1.0)))
        w = np.append(np.real(vec[:, j]) / prob.s[:n], 0.0)
        w = w - (w @ t1) * t1
    else:
        # the two smallest singular directions span the null space; the old branch's
        # tangent there is the part of the tangent before the point in it (the tangent
        # computed at the point itself is not reliable: the bordered matrix that gives it
        # is singular at a branch point), the new direction the rest
        A = np.hstack([pt.Jt, pt.Gl[:, None]])
        N = np.linalg.svd(A)[2][-2:]
        t1 = N.T @ (N @ prior)
        t1 = t1 / np.linalg.norm(t1)
        w = N[0] - (N[0] @ t1) * t1
        w2 = N[1] - (N[1] @ t1) * t1
        w = w if np.linalg.norm(w) >= np.linalg.norm(w2) else w2
    w = w / np.linalg.norm(w)
    lead = int(np.argmax(np.abs(w[:n])))
    return w if w[lead] > 0.0 else -w


def switch_branch(branch: Branch, event: int | tuple[float, str], step: float = SWITCH_STEP,
                  side: int = 1) -> PeriodicOrbit:
    """The first orbit of the branch that bifurcates at a period doubling or a branch point.

    Parameters
    ----------
    branch : Branch
        From :func:`~rollslip_analytic.dynamics.continuation.continue_orbit`.
    event : int or (float, str)
        One of ``branch.events`` (or its index), of kind ``"period_doubling"`` or
        ``"branch_point"``.
    step : float
        Distance from the bifurcation point along the new branch's direction, in the
        scaled units of the continuation (module docstring); default
        :data:`SWITCH_STEP`.  Smaller fractions of it are tried if it fails.
    side : {1, -1}
        Which way along that direction: at a period doubling both give the same
        period-``2k`` orbit (its two halves); at a branch point the two halves of the
        crossing branch (at a symmetry-breaking pitchfork, the two mirror-image orbits).

    Returns
    -------
    PeriodicOrbit
        Of ``2 * branch.periods`` forcing periods at a period doubling (its minimal
        period, confirmed by shooting), ``branch.periods`` at a branch point; its
        parameter lies on the side of the bifurcation where the new branch exists.
        Continue it with :func:`~rollslip_analytic.dynamics.continuation.continue_orbit`.

    Raises
    ------
    ValueError
        Naming the argument, for a ``branch`` that is not a :class:`Branch`, an
        ``event`` not in ``branch.events`` or of another kind, ``step <= 0`` or a
        ``side`` other than 1 or -1; before any work.
    ShootingError
        The bifurcation point could not be placed again, or no step found an orbit of
        the new branch (every step crossed a graze, or fell back on the old branch or
        on a shorter period).

    Examples
    --------
    The stick-slip orbit at ``mu_s = 0.004`` period-doubles near ``omega = 0.81254``;
    the period-2 orbit exists above that value, where the period-1 orbit is still
    stable (a subcritical period doubling), and it is unstable:

    >>> from rollslip_analytic import DiskParams
    >>> from rollslip_analytic.dynamics import continue_orbit, find_periodic_orbit
    >>> o = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004))
    >>> br = continue_orbit(o, "omega", 0.8124)
    >>> pd = [e for e in br.events if e[1] == "period_doubling"][0]
    >>> o2 = switch_branch(br, pd)
    >>> o2.periods, o2.params.omega > pd[0], o2.stable
    (2, True, False)
    """
    value, kind, st, sgn = _check(branch, event, step, side)
    prob, pt, prior = _locate(branch, value, kind)
    w = sgn * _direction(prob, pt, kind, prior)
    m = 2 * branch.periods if kind == "period_doubling" else branch.periods
    new = _Problem(prob.base, prob.param, m, prob.phase, prob.manifold, prob.s, prob.ls)
    Xb = prob.scaled(pt)
    why = "no step converged"
    for frac in _RETRY:
        ds = st * frac
        q, half = new.correct(Xb + ds * w, w), new.correct(Xb + 0.5 * ds * w, w)
        if q is None or half is None:
            continue
        if q.lam == pt.lam or not _LOCAL[0] <= (half.lam - pt.lam) / (q.lam - pt.lam) \
                <= _LOCAL[1]:
            why = "the point found is not on a branch through the bifurcation"
            continue
        try:
            orbit = find_periodic_orbit(new.params(q.lam), m, z0=q.z, phase=prob.phase)
        except (ShootingError, FloatingPointError, ValueError) as exc:
            why = f"shooting again failed: {str(exc)[:120]}"
            continue
        if orbit.periods != m:
            why = f"the orbit found repeats after {orbit.periods} periods"
            continue
        if kind == "branch_point":
            Xo = Xb + _t_at(prior, q.lam / prob.ls - Xb[-1])
            old = prob.correct(Xo, None)
            if old is None or scaled_distance(orbit.params, orbit.z, old.z) < _APART * ds:
                why = "the step fell back on the old branch"
                continue
        return orbit
    raise ShootingError(f"switching branches at the {kind} at {branch.param}={pt.lam!r} "
                        f"found no orbit of the new branch ({why}; steps "
                        f"{[st * f for f in _RETRY]})", ())


def _t_at(tau: np.ndarray, dlam: float) -> np.ndarray:
    """The old branch's tangent predictor for a scaled parameter change ``dlam``."""
    return tau * (dlam / tau[-1]) if tau[-1] != 0.0 else np.zeros_like(tau)
