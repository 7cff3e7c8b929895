"""Pseudo-arclength continuation of periodic orbits in one parameter, through regime changes.

:func:`continue_orbit` follows a :class:`~rollslip_analytic.dynamics.orbits.PeriodicOrbit`
of the stroboscopic map ``P^k`` as one :class:`~rollslip_analytic.model.params.DiskParams`
field ``lam`` varies.  The unknowns are the section point ``u`` on the manifold of its
regime (``(x, x')`` on the rolling manifold, ``theta' = x'/R``; ``(x, x', theta')`` for a
slipping section point; :mod:`~rollslip_analytic.dynamics.poincare`) and ``lam``.  The
equations are ``G(u, lam) = P^k(u; lam) - u = 0`` plus the pseudo-arclength condition
``tau . (X - X_pred) = 0`` (``X = (u, lam)`` in scaled units, ``tau`` the unit tangent of
the branch).  Newton's method uses the exact Jacobian ``dG/du = J - I`` of the map
(segment transition and saltation matrices) and the parameter derivative ``dG/dlam`` by a
**central difference** of exact map evaluations with step ``h = 1e-6 |stop - lam0|``.  Its
truncation error, ``~(h / w)^2`` relative for orbits that change over a parameter width
``w`` (``w ~ 1e-3`` in omega at the thesis's rolling resonance), only turns Newton's
quadratic convergence into a fast linear one: the converged points solve ``G = 0`` to the
residual tolerance :data:`TOL` whatever the derivative's error.  When ``lam +- h`` run
through a different segment sequence than ``lam``, the one-sided difference on the side
with the same sequence is used.

Scaled units: the state is divided by the scales ``(L, omega L, omega L / R)`` of
:func:`~rollslip_analytic.dynamics.periodicity.state_scales` (of the start), the parameter
by ``|stop - lam0|``; arclength is measured in those units.  Steps grow by 1.5 after a
converged step (up to ``max_step``) and halve after a failed one.

**Events** (``Branch.events``, a list of ``(value, kind)``, in the order met):

* ``fold``: the tangent's parameter component changes sign (a real multiplier through
  ``+1`` and the branch turns back);
* ``branch_point``: ``det(J - I)`` changes sign (a real multiplier through ``+1``) while
  the tangent's parameter component keeps its sign: the branch goes on through the
  point and another branch crosses it (a symmetry-breaking pitchfork of a symmetric
  orbit, or a transcritical point); :func:`~rollslip_analytic.dynamics.branching.switch_branch`
  starts the other branch;
* ``period_doubling``: ``det(J + I)`` changes sign (a real multiplier through ``-1``);
  :func:`~rollslip_analytic.dynamics.branching.switch_branch` starts the period-``2k``
  branch;
* ``torus``: the number of non-real multipliers outside the unit circle changes.
  These four are placed by regula falsi on their test function along the branch, each
  trial a corrected branch point, to an arclength bracket of ``1e-11`` scaled units
  (the multipliers on both sides are in the branch);
* ``grazing``: the segment sequence of the orbit changes (a maximum of ``|P_r|`` in a
  roll reaches ``mu_s N(t)`` tangentially, a slip onset becomes tangential, or a segment
  shrinks to zero length).  It is located by bisection in ``lam`` between the last point
  with the old sequence and a value where Newton at fixed ``lam`` no longer finds it, to
  a bracket of width :data:`LOCATE_TOL`; the event's value is the bracket's midpoint.
  Near a tangential slip onset the orbit's map is singular (the onset's saltation matrix
  grows like the inverse of the onset rate ``dP_r/dt``, and so does a multiplier), Newton
  fails before the graze and the branch creeps up to it; there the value is the zero of
  the onset rate, a smooth function of ``lam`` along the branch, by a secant through the
  two points closest to it.  If shooting just past the change finds an orbit with the new
  sequence next to the old one (the tangent prediction) the branch goes on; otherwise the
  orbit does not persist (a finite slip starts at once: ``docs/model.md``, section 7) and,
  with ``jump=True``, the motion started from the last orbit is run for
  ``transient_periods`` periods past the graze and shot for a period-``k`` orbit; the
  branch goes on from that orbit as a new ``piece``, or ends.  A change that only moves a
  switch across the section (the same cyclic sequence seen from another instant, the
  section point going from rolling to slipping) is crossed the same way, without event;
* ``end``: the branch stops: ``stop`` reached, the branch turned back past its start,
  ``max_points``, or an orbit that does not persist (the reason is in ``Branch.notes``,
  aligned with ``events``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..exact.solver import solve
from ..model.errors import SolverError
from ..model.inputs import check_count
from ..model.params import PARAM_FIELDS, DiskParams, finite_real
from ._arclength import (TOL, _bp_test, _Fail, _mirror_point, _pd_test, _Point, _Problem,
                         _refine, _restartable, _same_cycle, _tangent_onset, _torus_test)
from .orbits import PeriodicOrbit, ShootingError, _multipliers, _slips_per_period, \
    find_periodic_orbit
from .periodicity import state_scales
from .poincare import full_state, reduce_state

__all__ = ["Branch", "continue_orbit", "EVENT_KINDS", "LOCATE_TOL", "TOL"]

#: The event kinds of :attr:`Branch.events`.
EVENT_KINDS = ("fold", "branch_point", "period_doubling", "torus", "grazing", "end")
#: Width of the parameter bracket a grazing point is located in (absolute, in the
#: parameter's unit): the event value is within half of it of the sequence change.
LOCATE_TOL = 1e-10
_GROW, _SHRINK = 1.5, 0.5
_MIN_STEP = 1e-9        # smallest arclength step before a failure is a boundary
_NEAR = 1e-6            # scaled distance: "the same orbit" across a continuous change
#: Past a change the orbit is shot at ``b + offset |stop - start|`` for these offsets in
#: turn (clear of the rulebook's tie band at a switch first, then closer).
_CROSS_OFFSETS = (1e-8, 1e-6, 0.0)
#: ...and it is the same orbit only if the time it spends in each regime moved by less
#: than this fraction of its period (a finite slip born at a graze moves it by more)
_NEAR_TIME = 1e-3
_JUMP_OFFSET = 1e-6     # a jump is shot from b + this * |stop - start|
_SAME = 1e-3            # a shot past a graze this close to the old orbit found no new one
_CRAWL, _CRAWL_STEPS = 1e-4, 20   # this many steps below this fraction of max_step: a boundary


@dataclass(frozen=True, eq=False)
class Branch:
    """A branch of periodic orbits computed by :func:`continue_orbit`.

    Attributes
    ----------
    param : str
        The continued :class:`DiskParams` field.
    base : DiskParams
        The start orbit's parameters (the others stay fixed).
    periods : int
        Forcing periods per orbit period ``k``.
    phase : float
        Section phase (fraction of the forcing period).
    values : numpy.ndarray
        Parameter value at every branch point, shape ``(n,)``.
    z : numpy.ndarray
        Section point ``(x, x', theta')``, shape ``(n, 3)``.
    multipliers : tuple of numpy.ndarray
        The non-trivial Floquet multipliers at every point, largest modulus first
        (two on a rolling section, two or three on a slipping one).
    stable : numpy.ndarray
        Bool, shape ``(n,)``: every multiplier inside the unit circle.
    slips_per_period : numpy.ndarray
        Shape ``(n,)``.
    sequences : tuple of tuple of str
        The segment sequence over one orbit period at every point.
    pieces : numpy.ndarray
        Int, shape ``(n,)``: the continuous piece each point belongs to (a new piece
        starts after a jump at a grazing point).
    events : list of (float, str)
        ``(value, kind)``, kinds in :data:`EVENT_KINDS` (``fold``, ``branch_point``,
        ``period_doubling``, ``torus``, ``grazing``, ``end``: the module docstring), in
        the order met.
    notes : tuple of str
        What happened at every event (aligned with ``events``): the sequences on
        either side of a graze, the reason of the ``end``.
    """

    param: str
    base: DiskParams
    periods: int
    phase: float
    values: np.ndarray
    z: np.ndarray
    multipliers: tuple[np.ndarray, ...]
    stable: np.ndarray
    slips_per_period: np.ndarray
    sequences: tuple[tuple[str, ...], ...]
    pieces: np.ndarray
    events: list[tuple[float, str]] = field(default_factory=list)
    notes: tuple[str, ...] = ()

    def __len__(self) -> int:
        return len(self.values)

    def params_at(self, i: int) -> DiskParams:
        """The parameters of branch point ``i``."""
        return self.base.replace(**{self.param: float(self.values[i])})

    def orbit(self, i: int) -> PeriodicOrbit:
        """The periodic orbit at branch point ``i``, shot again from its section point."""
        return find_periodic_orbit(self.params_at(i), self.periods, z0=self.z[i],
                                   phase=self.phase)


# ---------------------------------------------------------------------- bookkeeping
class _Recorder:
    def __init__(self, k: int) -> None:
        self.k = k
        self.rows: list[tuple] = []
        self.events: list[tuple[float, str]] = []
        self.notes: list[str] = []
        self.piece = 0

    def add(self, pt: _Point) -> None:
        mult, _ = _multipliers(pt.mj)
        mult.setflags(write=False)
        self.rows.append((pt.lam, pt.z, mult, bool(np.all(np.abs(mult) < 1.0)),
                          _slips_per_period(pt.mj.solution, self.k), pt.seq, self.piece))

    def event(self, value: float, kind: str, note: str) -> None:
        self.events.append((float(value), kind))
        self.notes.append(note)


def _stability_events(rec: _Recorder, prob: _Problem, a: _Point, b: _Point) -> None:
    """Folds, branch points, period doublings and tori between two points of one piece,
    each placed by :func:`_refine` (the multipliers on both sides are those of ``a``
    and ``b``)."""
    where = f"between the branch points at {float(a.lam)!r} and {float(b.lam)!r}"
    fold = bool(a.tau.size and b.tau.size and a.tau[-1] * b.tau[-1] < 0)
    if fold:
        lam, *_ = _refine(prob, a, b, lambda p: float(p.tau[-1]))
        rec.event(lam, "fold", f"fold: the branch turns back {where}")
    if a.mj.J.shape != b.mj.J.shape:
        return
    fa, fb = _bp_test(a), _bp_test(b)
    if not fold and fa != 0.0 and fb != 0.0 and (fa < 0.0) != (fb < 0.0):
        lam, _, _, width = _refine(prob, a, b, _bp_test)
        rec.event(lam, "branch_point", f"a real multiplier crosses +1 without a fold {where} "
                  f"(placed within {width:.1e} of it)")
    if _pd_test(a) * _pd_test(b) < 0:
        lam, *_ = _refine(prob, a, b, _pd_test)
        rec.event(lam, "period_doubling", f"a real multiplier crosses -1 {where}")
    ta, tb = _torus_test(a), _torus_test(b)
    if ta * tb < 0:
        lam, *_ = _refine(prob, a, b, _torus_test)
        rec.event(lam, "torus", f"a complex pair of multipliers crosses the unit circle "
                  f"{where}")


def _regime_times(sol: Any, period: float) -> np.ndarray:
    """Fractions of ``period`` a run spends rolling, in slip+ and in slip-."""
    tb = sol.table
    d = np.asarray(tb.t_end) - np.asarray(tb.t_start)
    return np.array([d[np.asarray(tb.regime) == c].sum() for c in (0, 1, 2)]) / period


def _check_args(orbit: Any, param: Any, stop: Any, max_step: Any, max_points: Any,
                transient_periods: Any) -> tuple[str, float, float, int, int]:
    if not isinstance(orbit, PeriodicOrbit):
        raise ValueError(f"orbit must be a PeriodicOrbit, got {type(orbit).__name__}")
    if not isinstance(param, str) or param not in PARAM_FIELDS:
        raise ValueError(f"param must be one of the DiskParams fields {PARAM_FIELDS}, got "
                         f"{param!r}")
    lam0 = float(getattr(orbit.params, param))
    stopf = finite_real("stop", stop)
    if stopf == lam0:
        raise ValueError(f"stop must differ from the orbit's {param}={lam0!r}, got {stop!r}")
    try:
        orbit.params.replace(**{param: stopf})
    except ValueError as exc:
        raise ValueError(f"stop={stop!r} is not a valid {param}: {exc}") from None
    span = abs(stopf - lam0)
    if max_step is None:
        step = span / 50.0
    else:
        step = finite_real("max_step", max_step)
        if not step > 0.0:
            raise ValueError(f"max_step must be > 0, got {max_step!r}")
    return (param, stopf, step, check_count("max_points", max_points, 2),
            check_count("transient_periods", transient_periods, 1))


# ---------------------------------------------------------------------- the driver
def continue_orbit(orbit: PeriodicOrbit, param: str, stop: float, max_step: float | None = None,
                   *, max_points: int = 2000, jump: bool = True,
                   transient_periods: int = 1000) -> Branch:
    """Follow a periodic orbit by pseudo-arclength continuation in one parameter.

    Parameters
    ----------
    orbit : PeriodicOrbit
        The start (:func:`~rollslip_analytic.dynamics.orbits.find_periodic_orbit`).
    param : str
        The :class:`DiskParams` field continued (one of ``PARAM_FIELDS``).
    stop : float
        The parameter value to continue to; the branch ends there (an ``end`` event).
    max_step : float, optional
        Largest step along the branch, in parameter units (the state part counts in
        the scaled units of the module docstring); default ``|stop - start| / 50``.
    max_points : int
        Largest number of branch points.
    jump : bool
        At a graze where the orbit does not persist: run past it and go on from the
        orbit the motion settles on (a new piece), instead of ending there.
    transient_periods : int
        Forcing periods of that run before shooting.

    Returns
    -------
    Branch

    Raises
    ------
    ValueError
        Naming the argument, for an ``orbit`` that is not a :class:`PeriodicOrbit`, a
        ``param`` not in ``PARAM_FIELDS``, a ``stop`` that is not a valid value of it or
        equals the start, a ``max_step <= 0``, bad ``max_points`` or
        ``transient_periods``; before any work.

    Examples
    --------
    The rolling orbit at ``mu_s = 0.01`` continued toward the rolling resonance ends
    where ``max |P_r|`` reaches ``mu_s m g`` (a finite slip starts there):

    >>> from rollslip_analytic import DiskParams
    >>> from rollslip_analytic.dynamics import find_periodic_orbit
    >>> orbit = find_periodic_orbit(DiskParams.thesis(omega=0.78, mu_s=0.01))
    >>> branch = continue_orbit(orbit, "omega", 0.86)
    >>> [(round(v, 9), kind) for v, kind in branch.events]
    [(0.812487903, 'grazing'), (0.812487903, 'end')]
    """
    param, stop, step, max_points, n_tr = _check_args(orbit, param, stop, max_step,
                                                      max_points, transient_periods)
    lam0 = float(getattr(orbit.params, param))
    ls = abs(stop - lam0)
    direction = math.copysign(1.0, stop - lam0)
    scales = state_scales(orbit.params)
    base, k, ph = orbit.params, orbit.periods, orbit.phase
    rec = _Recorder(k)
    current: PeriodicOrbit | None = orbit
    while current is not None and len(rec.rows) < max_points:
        current = _run_piece(current, base, param, k, ph, scales, ls, stop, direction,
                             step / ls, max_points, rec, jump, n_tr)
    if len(rec.rows) >= max_points and (not rec.events or rec.events[-1][1] != "end"):
        rec.event(rec.rows[-1][0], "end", f"max_points={max_points} reached")
    vals, zs, mults, stab, slips, seqs, pcs = zip(*rec.rows)
    arrs = [np.array(vals, float), np.array(zs, float), np.array(stab, bool),
            np.array(slips, float), np.array(pcs, int)]
    for a in arrs:
        a.setflags(write=False)
    return Branch(param=param, base=base, periods=k, phase=ph, values=arrs[0], z=arrs[1],
                  multipliers=tuple(mults), stable=arrs[2], slips_per_period=arrs[3],
                  sequences=tuple(seqs), pieces=arrs[4], events=list(rec.events),
                  notes=tuple(rec.notes))


def _run_piece(orbit: PeriodicOrbit, base: DiskParams, param: str, k: int, ph: float,
               scales: np.ndarray, ls: float, stop: float, direction: float, smax: float,
               max_points: int, rec: _Recorder, jump: bool, n_tr: int
               ) -> PeriodicOrbit | None:
    """Continue one piece; return the orbit a next piece starts from, or None."""
    prob = _Problem(base, param, k, ph, orbit.manifold, scales, ls)
    lo, hi = sorted((float(getattr(base, param)), stop))
    X0 = np.append(orbit.z[:prob.n] / scales[:prob.n], float(getattr(orbit.params, param)) / ls)
    start = prob.correct(X0, None)
    if start is None:
        rec.event(X0[-1] * ls, "end", "the start orbit did not converge again")
        return None
    cur: _Point = start
    cur.tau = prob.tangent(cur, None, direction)
    rec.add(cur)
    ds = 0.25 * smax
    ds_fail, crawl = smax, 0
    prev: _Point | None = None
    while len(rec.rows) < max_points:
        Xc = prob.scaled(cur)
        Xp = Xc + ds * cur.tau
        lam_p = Xp[-1] * ls
        if (lam_p - stop) * direction >= 0.0:          # the last step: land on stop
            Xp = Xc + cur.tau * (stop - cur.lam) / (cur.tau[-1] * ls)
            Xp[-1] = stop / ls
            new = prob.correct(Xp, None)
            if new is not None and new.seq == cur.seq:
                new.tau = prob.tangent(new, cur.tau, direction)
                _stability_events(rec, prob, cur, new)
                rec.add(new)
                rec.event(stop, "end", f"reached stop={stop!r}")
                return None
            if ds > _MIN_STEP:
                ds *= _SHRINK
                continue
            return _boundary(prob, cur, new, stop, rec, jump, n_tr, direction, prev)
        new = prob.correct(Xp, cur.tau)
        ok = new is not None and float(np.max(np.abs(prob.scaled(new) - Xp))) <= ds
        if new is not None and ok and new.seq == cur.seq:
            new.tau = prob.tangent(new, cur.tau, direction)
            _stability_events(rec, prob, cur, new)
            rec.add(new)
            prev, cur = cur, new
            if not lo - 1e-12 * ls <= cur.lam <= hi + 1e-12 * ls:
                rec.event(cur.lam, "end", "the branch left the range between its start and "
                          "stop (it turned back past the start)")
                return None
            crawl = crawl + 1 if ds < _CRAWL * smax else 0
            if crawl > _CRAWL_STEPS:      # creeping up to a boundary (a grazing singularity)
                lam_out = float(prob.scaled(cur)[-1] + ds_fail * cur.tau[-1]) * ls
                return _boundary(prob, cur, None, lam_out, rec, jump, n_tr, direction, prev)
            ds = min(ds * _GROW, smax)
            continue
        if ok or ds <= _MIN_STEP:
            return _boundary(prob, cur, new if ok else None, lam_p, rec, jump, n_tr, direction,
                             prev)
        ds_fail = ds
        ds *= _SHRINK
    return None


def _boundary(prob: _Problem, cur: _Point, new: _Point | None, lam_out: float,
              rec: _Recorder, jump: bool, n_tr: int, direction: float,
              prev: _Point | None = None) -> PeriodicOrbit | None:
    """Locate a segment-sequence change after ``cur`` and cross it (or end)."""
    b = new.lam if new is not None else lam_out
    a, edge = cur.lam, cur
    dudl = cur.tau[:prob.n] / cur.tau[-1] if cur.tau[-1] != 0.0 else np.zeros(prob.n)
    while abs(b - a) > LOCATE_TOL:
        m = 0.5 * (a + b)
        Xm = np.append(edge.u / prob.s[:prob.n] + dudl * (m - edge.lam) / prob.ls, m / prob.ls)
        q = prob.correct(Xm, None)
        if q is not None and q.seq == cur.seq:
            a, edge = m, q
        else:
            b = m
    lam_star = 0.5 * (a + b)
    pair = (cur, edge) if edge is not cur else (prev, cur)
    if pair[0] is not None:
        lam_t = _tangent_onset(prob, pair[0], pair[1])
        if lam_t is not None:
            lam_star = lam_t
            if (lam_t - b) * (b - a) > 0.0:   # the singular end fooled the bisection
                b = lam_t
    if edge is not cur:
        edge.tau = cur.tau
        rec.add(edge)
    dzdl = prob.embed(dudl, prob.params(edge.lam)) if prob.n == 2 else dudl
    dzdl = dzdl * prob.s / prob.ls          # d z / d lam (unscaled)
    travel = math.copysign(1.0, b - a) if b != a else direction
    nxt: PeriodicOrbit | None
    for off in _CROSS_OFFSETS:                # shoot just past the change
        lam_b = b + travel * off * prob.ls
        try:
            nxt = find_periodic_orbit(
                prob.params(lam_b), prob.k, z0=edge.z + dzdl * (lam_b - edge.lam),
                phase=prob.phase)
        except (ShootingError, FloatingPointError, SolverError, _Fail):
            continue
        pred = edge.z + dzdl * (lam_b - edge.lam)
        moved = np.abs(_regime_times(nxt.solution, nxt.period)
                       - _regime_times(edge.mj.solution, nxt.period))
        if nxt.regime_sequence != cur.seq and nxt.periods == prob.k and \
                float(np.max(np.abs(nxt.z - pred) / prob.s)) <= _NEAR and \
                float(np.max(moved)) <= _NEAR_TIME and _restartable(prob, nxt):
            if not _same_cycle(cur.seq, nxt.regime_sequence):
                rec.event(lam_star, "grazing", f"segment sequence {cur.seq} -> "
                          f"{nxt.regime_sequence}: the orbit continues")
            return nxt
    what = f"segment sequence {cur.seq} ends: the orbit does not persist past it"
    if not jump:
        rec.event(lam_star, "grazing", what)
        rec.event(lam_star, "end", what)
        return None
    lam_j = b + travel * _JUMP_OFFSET * prob.ls
    try:
        p_j = prob.params(lam_j)
        T = p_j.period
        t0 = ph_t = prob.phase * T
        sol = solve(p_j, t0 + n_tr * T, y0=full_state(edge.z), t0=ph_t, keep=1.0)
        nxt = find_periodic_orbit(p_j, prob.k, z0=reduce_state(sol.table.y_end[-1]),
                                  phase=prob.phase)
    except (ShootingError, FloatingPointError, SolverError, _Fail):
        nxt = None
    if nxt is not None and min(float(np.max(np.abs(nxt.z - w) / prob.s))
                               for w in (edge.z, _mirror_point(prob, edge))
                               if w is not None) <= _SAME:
        rec.event(lam_star, "grazing", what)
        rec.event(lam_star, "end", f"{what}; shooting past it returns to the same orbit family "
                  f"(or its mirror image)")
        return None
    if nxt is None or nxt.periods != prob.k:
        rec.event(lam_star, "grazing", what)
        rec.event(lam_star, "end", f"{what}; no period-{prob.k} orbit found after "
                  f"{n_tr} periods past it")
        return None
    rec.event(lam_star, "grazing", f"{what}; the motion jumps to an orbit with sequence "
              f"{nxt.regime_sequence} (a new piece from {float(lam_j)!r})")
    rec.piece += 1
    return nxt
