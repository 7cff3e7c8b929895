"""The steady state of one point by shooting, with the long run as the fallback.

:func:`steady_state` is the per-point computation of ``sweep(..., method="shooting")``
(:func:`~rollslip_analytic.studies.sweep.sweep`):

1. a short transient from rest, ``transient_periods`` forcing periods
   (:func:`~rollslip_analytic.exact.solver.solve`), ends at a section point ``z``;
2. Newton shooting from ``z`` for a periodic orbit of period ``k = 1, 2, ...,
   max_period`` forcing periods, in that order
   (:func:`~rollslip_analytic.dynamics.orbits.find_periodic_orbit`); the first orbit
   that converges, is stable (every non-trivial Floquet multiplier inside the unit
   circle) **and** is the one the transient is settling on (below) is the steady
   state.  An unstable orbit (say the period-1 orbit a period-2 attractor bifurcated
   from) is passed over and the next ``k`` tried;
3. the metrics of :func:`~rollslip_analytic.studies.metrics.steady_state_metrics` are
   taken **exactly over one orbit period** of the orbit's own solution;
4. where no stable orbit of period up to ``max_period`` is found (a chaotic motion,
   a longer period, Newton's failure), the point falls back to the long run of the
   default sweep, bit for bit: ``solve`` for ``periods`` forcing periods from rest
   and the metrics over periods ``discard`` to ``periods``.

**The attractor check.**  Stable motions coexist in this model: near the edges of
the slipping band a stable rolling orbit coexists with a roll-slip motion (at
``omega = 0.8225, mu_s = 0.01`` the run from rest settles on a period-6 roll-slip
orbit while Newton from its 200th period converges to the stable period-1 rolling
orbit).  So an orbit is accepted only when the transient's last ``W`` periods have
exactly the orbit's number of slip onsets over ``W`` periods, ``W`` the least
multiple of the orbit's period not below :data:`CHECK_PERIODS` (and at most the
transient's length; a transient shorter than the orbit's period is not checked).  A
rejection only costs the long run; an orbit accepted wrongly would need a transient
that has not yet begun the slips of the motion it is heading for.

Which of the two gave the point is recorded (``"shooting"`` or ``"long-run"``), with
the orbit's period (0 for the long run).

**Shooting computes the true steady state.**  The long run averages periods 1000 to
1400 from rest (the thesis's window, ``docs/model.md`` section 8): it still carries
what is left of the transient, and for a period-``k`` orbit with ``k`` not dividing
400 it averages over a fraction of an orbit period too many.  The shot orbit has
neither, so the two differ slightly: by the transient left after 1000 periods (a
factor ``|mu|^(1000/k)`` of the initial distance, for the largest multiplier
``mu``), far below the metrics' own digits for a strongly damped orbit, visible for
one whose largest multiplier is close to 1 (the thesis's rolling response at
``omega = 0.815``, ``|mu| = 0.992``: the RMS of ``x - L`` over periods 1000-1400 is
8e-5 below the orbit's).  Where several stable motions coexist, the attractor check
above keeps an orbit with another pattern of slips than the transient's.  An asymmetric orbit
and its mirror partner (:mod:`rollslip_analytic.dynamics.periodicity`) have the same
metrics but for the sign of ``theta_drift``; of the two, the one with a section point
nearer the transient's end is taken.

``slips_per_period`` of a shot orbit is the orbit's own count
(:attr:`~rollslip_analytic.dynamics.orbits.PeriodicOrbit.slips_per_period`): a slip
cut by the section counts once, where the window count of ``steady_state_metrics``
over exactly one orbit period would count both of its pieces.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics import PeriodicOrbit, ShootingError, find_periodic_orbit, reduce_state
from ..dynamics.periodicity import scaled_distance
from ..exact.solver import solve
from ..model.errors import SolverError
from ..model.inputs import check_count
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE
from ..solution import Solution
from .metrics import SteadyStateMetrics, steady_state_metrics
from .thesis import THESIS_DISCARD, THESIS_PERIODS

__all__ = ["SHOOTING_MAX_PERIOD", "SHOOTING_TRANSIENT", "CHECK_PERIODS", "STEADY_METHODS",
           "SteadyState",
           "steady_state", "shooting_point", "check_shooting_options"]

#: Default longest orbit period tried, in forcing periods: the thesis's regular
#: responses are period 1 (and 2 near the band edges); each extra ``k`` costs one
#: more Newton run on a point that will fall back anyway.
SHOOTING_MAX_PERIOD = 4
#: Default transient from rest before shooting, in forcing periods (a seventh of the
#: thesis's long run): long enough for the motion to have settled into the pattern
#: of switches of the attractor it approaches, so that Newton starts in that orbit's
#: basin.  It is not meant to converge: the thesis's rolling decay rate
#: ``c / (2 m_eff) = 1e-3 /s`` shrinks a deviation only by ``exp(-1.5)`` over 200
#: periods; Newton does the rest.
SHOOTING_TRANSIENT = 200
#: Periods of the transient's end compared with the orbit's slip onsets (the
#: attractor check of the module docstring): long enough to hold a few slips of the
#: sparsest roll-slip motions of the thesis's band (one slip in 6 to 15 periods).
CHECK_PERIODS = 20
#: The values of the per-point record of which method gave the steady state.
STEADY_METHODS = ("shooting", "long-run")


@dataclass(frozen=True, eq=False)
class SteadyState:
    """The steady state of one point (:func:`steady_state`).

    Attributes
    ----------
    metrics : SteadyStateMetrics
        Over one orbit period (``method == "shooting"``) or over periods
        ``discard`` to ``periods`` of the long run.
    method : {"shooting", "long-run"}
        Which computation gave ``metrics``.
    orbit_periods : int
        The orbit's period in forcing periods; 0 for the long run.
    orbit : PeriodicOrbit or None
        The stable orbit found, or ``None``.
    reason : str
        Why the long run was used (``""`` when shooting succeeded).
    """

    metrics: SteadyStateMetrics
    method: str
    orbit_periods: int
    orbit: PeriodicOrbit | None
    reason: str = ""

    def to_dict(self) -> dict:
        """The metrics, ``steady_method`` and ``orbit_periods`` (a sweep point's record).

        Returns
        -------
        dict
        """
        return {**self.metrics.to_dict(), "steady_method": self.method,
                "orbit_periods": self.orbit_periods}


def check_shooting_options(max_period: Any, transient_periods: Any) -> tuple[int, int]:
    """``(max_period, transient_periods)`` checked: integers ``>= 1`` and ``>= 0``.

    Parameters
    ----------
    max_period, transient_periods : int

    Returns
    -------
    tuple of int

    Raises
    ------
    ValueError
        Naming the argument and its value.
    """
    return check_count("max_period", max_period, 1), check_count("transient_periods",
                                                       transient_periods, 0)


def _orbit_metrics(orbit: PeriodicOrbit) -> SteadyStateMetrics:
    """The metrics over exactly one period of the orbit's own solution."""
    m = steady_state_metrics(orbit.solution, periods=(0, orbit.periods))
    return dataclasses.replace(m, slips_per_period=float(orbit.slips_per_period))


def _onsets(sol: Solution, periods: int) -> int:
    """Slip segments of ``sol`` starting in its last ``periods`` forcing periods."""
    tab = sol.table
    slip = np.array([r.sign != 0 for r in REGIME_BY_CODE])[tab.regime]
    t_from = sol.t_end - periods * sol.params.period
    return int(np.count_nonzero(slip & (tab.t_start >= t_from)))


def _settling_on(orbit: PeriodicOrbit, sol: Solution | None, transient: int) -> str:
    """``""`` when the transient's end has the orbit's slip onsets, else why not."""
    k = orbit.periods
    w = min(k * -(-CHECK_PERIODS // k), k * (transient // k))
    if sol is None or w == 0:
        return ""
    expected = int(round(orbit.slips_per_period * w))
    seen = _onsets(sol, w)
    if seen == expected:
        return ""
    return (f"period {k}: not the transient's attractor ({expected} slip onsets per {w} "
            f"periods, the transient's last {w} had {seen})")


def _nearer_partner(params: DiskParams, orbit: PeriodicOrbit, z: np.ndarray | None
                    ) -> PeriodicOrbit:
    """``orbit`` or its mirror partner, whichever has a section point nearer ``z`` (they
    differ in the sign of ``theta_drift`` only)."""
    if orbit.symmetric or z is None:
        return orbit
    try:
        partner = orbit.mirror_partner()
    except (ShootingError, SolverError, FloatingPointError):
        return orbit
    def near(o: PeriodicOrbit) -> float:
        return min(scaled_distance(params, z, pt) for pt in o.points)
    return partner if near(partner) < near(orbit) else orbit


def _shoot(params: DiskParams, max_period: int, transient_periods: int
           ) -> tuple[PeriodicOrbit | None, str]:
    """The first stable orbit of period 1..max_period from the transient's end that the
    transient is settling on."""
    sol = None
    z = None
    if transient_periods:
        keep = float(min(transient_periods, CHECK_PERIODS + max_period))
        sol = solve(params, transient_periods * params.period, keep=keep)
        z = reduce_state(sol.y_end)
    why = []
    tried: set[int] = set()
    for k in range(1, max_period + 1):
        try:
            orbit = find_periodic_orbit(params, k, z0=z, transient_periods=0)
        except (ShootingError, SolverError, FloatingPointError) as exc:
            why.append(f"period {k}: {type(exc).__name__}")
            continue
        if orbit.periods in tried:
            continue                         # a shorter orbit already judged
        tried.add(orbit.periods)
        if orbit.stable:
            other = _settling_on(orbit, sol, transient_periods)
            if not other:
                return _nearer_partner(params, orbit, z), ""
            why.append(other)
            continue
        top = max(abs(complex(mu)) for mu in orbit.multipliers)
        why.append(f"period {orbit.periods}: unstable (|mu| = {top:.6g})")
    return None, "; ".join(why) or "no orbit"


def steady_state(params: DiskParams, periods: int = THESIS_PERIODS,
                 discard: int = THESIS_DISCARD, *, max_period: int = SHOOTING_MAX_PERIOD,
                 transient_periods: int = SHOOTING_TRANSIENT) -> SteadyState:
    """The steady state of one point: a stable orbit by shooting, else the long run.

    Parameters
    ----------
    params : DiskParams
        ``omega > 0``.
    periods, discard : int
        The fallback long run: ``periods`` forcing periods from rest, metrics over
        periods ``discard`` to ``periods`` (``0 <= discard < periods``).
    max_period : int
        Orbit periods ``1..max_period`` are tried, in order (default
        :data:`SHOOTING_MAX_PERIOD`).
    transient_periods : int
        Forcing periods from rest before shooting (default
        :data:`SHOOTING_TRANSIENT`; 0 shoots from rest).

    Returns
    -------
    SteadyState

    Raises
    ------
    ValueError
        For bad arguments (``omega = 0`` included), before any work.
    """
    max_period, transient_periods = check_shooting_options(max_period, transient_periods)
    if not params.omega > 0.0:
        raise ValueError(f"shooting needs a forcing frequency omega > 0, got {params.omega!r}")
    orbit, reason = _shoot(params, max_period, transient_periods)
    if orbit is not None:
        return SteadyState(_orbit_metrics(orbit), "shooting", orbit.periods, orbit)
    sol = solve(params, periods * params.period)
    return SteadyState(steady_state_metrics(sol, periods=(discard, periods)), "long-run", 0,
                       None, reason)


def shooting_point(params: dict, omega: float, mu_s: float, periods: int, discard: int, *,
                   max_period: int = SHOOTING_MAX_PERIOD,
                   transient_periods: int = SHOOTING_TRANSIENT) -> dict:
    """One point of ``sweep(..., method="shooting")``: the worker of the sweep.

    A top-level function of plain data (with its options bound by
    :func:`functools.partial`), so that it pickles to any executor.

    Parameters
    ----------
    params : dict
        ``DiskParams.to_dict()`` of the base parameters.
    omega, mu_s : float
        The point's values (they replace the base ones).
    periods, discard : int
        The fallback long run.
    max_period, transient_periods : int
        As for :func:`steady_state`.

    Returns
    -------
    dict
        The seven metrics, ``steady_method`` and ``orbit_periods``
        (:meth:`SteadyState.to_dict`).
    """
    p = DiskParams.from_dict(params).replace(omega=omega, mu_s=mu_s)
    return steady_state(p, periods, discard, max_period=max_period,
                        transient_periods=transient_periods).to_dict()
