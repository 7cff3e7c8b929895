"""The registry of the property suite: one entry per property, shared by the
pytest suite and ``rollslip verify``.

A property is ``check(case, method) -> Outcome``: it runs the method under test
(a :class:`~.cases.Method`, never imported here) on the case, measures the
worst error of its kind and raises :class:`~.outcomes.PropertyFailure` when the
error exceeds the tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ...model.switching import TIE_BAND
from .agreement import check_segment_agreement, check_trajectory_agreement
from .energy import check_energy_run, check_energy_segment
from .exactness import check_exact_events, check_exact_ode
from .physics import (check_continuity, check_friction_bound, check_rolling_constraint,
                      check_slip_sign)
from .strategies import cases, numeric_cases
from .symmetry import check_mirror, check_scaling, check_time_shift
from .tolerances import (TOL_ENERGY, TOL_EVENT_TIME, TOL_NUMERIC, TOL_ODE_RESIDUAL,
                         TOL_PHYSICS, TOL_SYMMETRY)

__all__ = ["Property", "PROPERTIES", "property_names"]


@dataclass(frozen=True)
class Property:
    """A registered property.

    Attributes
    ----------
    name : str
    check : callable
        ``check(case, method) -> Outcome``; raises :class:`~.outcomes.PropertyFailure`.
    strategy : callable
        ``strategy() -> SearchStrategy`` of :class:`~.cases.Case`.
    tol : float
        Tolerance of the reported error.
    """

    name: str
    check: Callable
    strategy: Callable
    tol: float

    @property
    def doc(self) -> str:
        """The first paragraph of the check's docstring."""
        return (self.check.__doc__ or "").strip().split("\n\n")[0]


PROPERTIES = {pr.name: pr for pr in (
    Property("segment_agreement", check_segment_agreement, lambda: numeric_cases(), TOL_NUMERIC),
    Property("trajectory_agreement", check_trajectory_agreement, lambda: numeric_cases(),
             TOL_NUMERIC),
    Property("exact_events", check_exact_events, lambda: cases(), TOL_EVENT_TIME),
    Property("exact_ode", check_exact_ode, lambda: cases(), TOL_ODE_RESIDUAL),
    Property("continuity", check_continuity, lambda: cases(), TOL_PHYSICS),
    Property("rolling_constraint", check_rolling_constraint, lambda: cases(), TOL_PHYSICS),
    Property("friction_bound", check_friction_bound, lambda: cases(), TIE_BAND),
    Property("slip_sign", check_slip_sign, lambda: cases(), TOL_PHYSICS),
    Property("energy_segment", check_energy_segment, lambda: cases(), TOL_ENERGY),
    Property("energy_run", check_energy_run, lambda: cases(), TOL_ENERGY),
    Property("mirror", check_mirror, lambda: cases(), TOL_SYMMETRY),
    Property("time_shift", check_time_shift, lambda: cases(), TOL_SYMMETRY),
    Property("scaling", check_scaling, lambda: cases(), TOL_SYMMETRY),
)}


def property_names() -> list:
    """Names of the registered properties, in order.

    Returns
    -------
    list of str
    """
    return list(PROPERTIES)
