"""The property suite that checks the exact method: one copy of every property.

The pytest suite (``tests/check/test_properties.py``, strategies re-exported by
``tests/strategies.py``) and ``rollslip verify`` (:mod:`rollslip_analytic.check.verify`)
both run the functions registered in :data:`PROPERTIES` on examples drawn from
the strategies of :mod:`.strategies`.  The method under test is handed in (a
:class:`Method` wrapping ``rollslip_analytic.solve``), never imported: the
cross-check stays independent of the code it checks.

Modules: :mod:`.cases` (examples, the method), :mod:`.strategies` (hypothesis),
:mod:`.loading` (opt-in strategies over harmonics and normal loads),
:mod:`.outcomes`, :mod:`.measures` (scales and relative errors),
:mod:`.tolerances`, :mod:`.horizon` (the reproducible prefix), :mod:`.referee`
(which disagreements are excused), and the properties: :mod:`.agreement`,
:mod:`.exactness`, :mod:`.physics`, :mod:`.energy`, :mod:`.symmetry`, collected
in :mod:`.registry`.  The physics is that of ``docs/model.md``.
"""

from .agreement import check_segment_agreement, check_trajectory_agreement
from .cases import Case, Method, as_method
from .energy import check_energy_run, check_energy_segment
from .exactness import check_exact_events, check_exact_ode
from .horizon import reproducible_prefix
from .outcomes import Outcome, PropertyFailure
from .physics import (check_continuity, check_friction_bound, check_rolling_constraint,
                      check_slip_sign)
from .referee import compare_runs, switch_is_tie
from .loading import loading_cases, loading_numeric_cases, loadings
from .registry import LOADING_PROPERTIES, PROPERTIES, Property, properties_for, property_names
from .strategies import HypothesisMissing, cases, disk_params, initial_states, numeric_cases
from .symmetry import check_mirror, check_scaling, check_time_shift, scaled_case
from .tolerances import AMP_MAX, PERTURBATIONS

__all__ = [
    "Case", "Method", "as_method", "Outcome", "PropertyFailure", "Property", "PROPERTIES",
    "property_names", "LOADING_PROPERTIES", "properties_for", "loadings", "loading_cases",
    "loading_numeric_cases", "HypothesisMissing", "disk_params", "initial_states", "cases",
    "numeric_cases", "reproducible_prefix", "compare_runs", "switch_is_tie", "scaled_case",
    "AMP_MAX", "PERTURBATIONS",
    "check_segment_agreement", "check_trajectory_agreement", "check_exact_events",
    "check_exact_ode", "check_continuity", "check_rolling_constraint", "check_friction_bound",
    "check_slip_sign", "check_energy_segment", "check_energy_run", "check_mirror",
    "check_time_shift", "check_scaling",
]
