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
from .loading import loading_cases, loading_numeric_cases
from .strategies import cases, numeric_cases
from .symmetry import check_mirror, check_scaling, check_time_shift
from .tolerances import (TOL_ENERGY, TOL_EVENT_TIME, TOL_NUMERIC, TOL_ODE_RESIDUAL,
                         TOL_PHYSICS, TOL_SYMMETRY)

__all__ = ["Property", "PROPERTIES", "LOADING_PROPERTIES", "property_names", "properties_for"]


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


#: The checks and their tolerances, each with the kind of example it draws:
#: ``numeric`` (``L`` within 30 natural lengths, for the comparisons with solve_ode)
#: or ``all``.
_CHECKS = (
    ("segment_agreement", check_segment_agreement, "numeric", TOL_NUMERIC),
    ("trajectory_agreement", check_trajectory_agreement, "numeric", TOL_NUMERIC),
    ("exact_events", check_exact_events, "all", TOL_EVENT_TIME),
    ("exact_ode", check_exact_ode, "all", TOL_ODE_RESIDUAL),
    ("continuity", check_continuity, "all", TOL_PHYSICS),
    ("rolling_constraint", check_rolling_constraint, "all", TOL_PHYSICS),
    ("friction_bound", check_friction_bound, "all", TIE_BAND),
    ("slip_sign", check_slip_sign, "all", TOL_PHYSICS),
    ("energy_segment", check_energy_segment, "all", TOL_ENERGY),
    ("energy_run", check_energy_run, "all", TOL_ENERGY),
    ("mirror", check_mirror, "all", TOL_SYMMETRY),
    ("time_shift", check_time_shift, "all", TOL_SYMMETRY),
    ("scaling", check_scaling, "all", TOL_SYMMETRY),
)

#: The registered properties on the single-harmonic model (the default family).
PROPERTIES = {name: Property(name, check, numeric_cases if kind == "numeric" else cases, tol)
              for name, check, kind, tol in _CHECKS}

#: The same properties on examples under the general loading (shear harmonics, a
#: preload, a varying normal load; :mod:`.loading`).  Opt-in (``rollslip verify
#: --loading``): they need an exact solver that takes harmonics and ``N(t)``.
LOADING_PROPERTIES = {
    name: Property(name, check,
                   loading_numeric_cases if kind == "numeric" else loading_cases, tol)
    for name, check, kind, tol in _CHECKS}


def properties_for(loading: bool = False) -> dict:
    """The property family: :data:`LOADING_PROPERTIES` if ``loading`` else
    :data:`PROPERTIES`.

    Parameters
    ----------
    loading : bool

    Returns
    -------
    dict of str to Property
    """
    return LOADING_PROPERTIES if loading else PROPERTIES


def property_names() -> list:
    """Names of the registered properties, in order.

    Returns
    -------
    list of str
    """
    return list(PROPERTIES)
