"""One step of a parameter study: a run from a given state, its stroboscopic samples,
steady-state metrics and period.

The building block of :func:`~rollslip_analytic.studies.bifurcation.bifurcation_diagram`
and :func:`~rollslip_analytic.studies.attractor.attractor_map`: every function here takes
and returns plain data (dicts, lists, floats), so a step pickles to any executor.

Stroboscopic samples are the reduced states ``z = (x, x', theta')`` at the sections
``t = n T`` (``T = 2 pi / omega``, forcing phase 0); ``theta`` is cyclic and dropped
(``docs/model.md`` sections 3 and 5).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ..dynamics.periodicity import state_scales
from ..dynamics.poincare import full_state, reduce_state
from ..exact.solver import solve
from ..model.inputs import check_count
from ..model.params import PARAM_FIELDS, DiskParams, finite_real
from .metrics import steady_state_metrics

__all__ = ["PERIOD_TOL", "KNEE_METRICS", "check_param_name", "check_count", "check_values",
           "sample_period", "run_step"]

#: The knee metrics of :func:`~rollslip_analytic.studies.metrics.steady_state_metrics`
#: that a step reports besides ``rms_displacement`` and ``slips_per_period``.
KNEE_METRICS = ("sliding_rolling_ratio", "frictional_work", "wear_index",
                "peak_contact_force")

#: Largest scaled distance (max-norm with the scales of
#: :func:`~rollslip_analytic.dynamics.periodicity.state_scales`) between samples ``k``
#: periods apart for the samples to count as period ``k``: far above the rounding of a
#: settled run (~1e-12), below any transient still visible after the runs used.
PERIOD_TOL = 1e-8


def check_param_name(name: Any, argname: str = "param") -> str:
    """``name`` if it is a field of :class:`~rollslip_analytic.model.params.DiskParams`.

    Parameters
    ----------
    name : object
        The candidate field name.
    argname : str
        The argument's name, for the message.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        Naming ``argname`` and the value, with the valid fields.
    """
    if not isinstance(name, str) or name not in PARAM_FIELDS:
        raise ValueError(f"{argname} must be one of the DiskParams fields {PARAM_FIELDS}, "
                         f"got {name!r}")
    return name


def check_values(name: str, values: Any) -> np.ndarray:
    """A non-empty flat array of finite reals, or ``ValueError`` naming ``name``.

    Parameters
    ----------
    name : str
    values : sequence of float

    Returns
    -------
    numpy.ndarray
    """
    if isinstance(values, (str, bytes)):
        raise ValueError(f"{name} must be a sequence of finite reals, got {values!r}")
    try:
        arr = np.array([finite_real(name, v) for v in np.ravel(np.asarray(values, dtype=object))])
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a sequence of finite reals, got {values!r} "
                         f"({exc})") from None
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    return arr


def sample_period(params: DiskParams, samples: np.ndarray, max_period: int,
                  tol: float = PERIOD_TOL) -> int:
    """The least ``k <= max_period`` with every sample within ``tol`` of the one ``k``
    periods later, or 0.

    Parameters
    ----------
    params : DiskParams
        For the distance scales.
    samples : numpy.ndarray, shape (n, 3)
        Successive stroboscopic states, ``n > max_period``.
    max_period : int
        Largest period looked for.
    tol : float
        Scaled distance (see :data:`PERIOD_TOL`).

    Returns
    -------
    int
        The period, or ``0`` when the samples do not repeat with a period up to
        ``max_period`` (an irregular motion, a longer period or an unsettled transient).
    """
    Z = np.asarray(samples, dtype=float)
    scales = state_scales(params)
    for k in range(1, min(max_period, len(Z) - 1) + 1):
        if float(np.max(np.abs(Z[k:] - Z[:-k]) / scales)) <= tol:
            return k
    return 0


def step_params(base: dict, changes: dict) -> DiskParams:
    """``DiskParams`` of the plain dict ``base`` with the fields ``changes`` replaced."""
    return DiskParams.from_dict({**base, **changes})


def run_step(base: dict, changes: dict, z0: Sequence[float] | None, periods: int,
             samples: int, window: int, max_period: int, tol: float = PERIOD_TOL) -> dict:
    """One run of ``periods`` forcing periods from ``z0`` at ``t = 0``, reduced.

    A top-level function of plain data (a worker for any executor).

    Parameters
    ----------
    base : dict
        ``DiskParams.to_dict()`` of the base parameters.
    changes : dict
        ``{field: value}`` replacing base fields.
    z0 : sequence of 3 floats or None
        ``(x, x', theta')`` at ``t = 0`` (forcing phase 0; ``theta = 0``); ``None``:
        rest at ``x = L``.
    periods : int
        Run length in forcing periods.
    samples : int
        Stroboscopic samples kept: the states at ``t = n T`` for the last ``samples``
        values of ``n`` up to ``periods`` (the final state last).
    window : int
        The metrics average over the last ``window`` periods.
    max_period, tol
        For :func:`sample_period`.

    Returns
    -------
    dict
        ``samples`` (list of ``samples`` lists of 3 floats), ``z_end`` (the final
        state, 3 floats), ``rms_displacement``, ``slips_per_period``, the
        :data:`KNEE_METRICS` (floats: the
        :func:`~rollslip_analytic.studies.metrics.steady_state_metrics` of the run over
        the last ``window`` periods) and ``period`` (int, 0 if none found).
    """
    p = step_params(base, changes)
    T = p.period
    y0 = None if z0 is None else full_state(z0)
    keep = float(max(samples, window) + 1)
    sol = solve(p, periods * T, y0=y0, keep=keep)
    ts = np.arange(periods - samples + 1, periods + 1) * T
    Z = reduce_state(sol(ts).T)
    Z[-1] = reduce_state(sol.table.y_end[-1])   # the final state itself, as carried on
    met = steady_state_metrics(sol, (periods - window) * T, periods * T)
    return {"samples": Z.tolist(), "z_end": Z[-1].tolist(),
            "rms_displacement": met.rms_displacement,
            "slips_per_period": met.slips_per_period,
            **{name: float(getattr(met, name)) for name in KNEE_METRICS},
            "period": sample_period(p, Z, max_period, tol)}
