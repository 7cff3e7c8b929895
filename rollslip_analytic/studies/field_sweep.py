"""Steady-state sweeps over any one or two parameters, from rest or from a given state.

:func:`sweep_fields` generalises :func:`~rollslip_analytic.studies.sweep.sweep` (a grid
over ``omega`` and ``mu_s`` from rest) to a grid over any one or two
:class:`~rollslip_analytic.model.params.DiskParams` fields, with an optional start state
``y0`` shared by every point.  Each point is a run of ``periods`` forcing periods from
``t = 0`` reduced to
:func:`~rollslip_analytic.studies.metrics.steady_state_metrics` over periods ``discard``
to ``periods``; from rest the numbers are exactly those of ``sweep``.  The points run on
any executor and, from rest, are recorded in a
:class:`~rollslip_analytic.studies.store.SweepStore` (whose keys are the eleven
parameter fields and the run length, so a store serves ``sweep`` and ``sweep_fields``
alike and an interrupted sweep resumes where it stopped).
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import time
import traceback as _traceback
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.inputs import check_state
from ..model.params import DiskParams
from .metrics import METRIC_NAMES, steady_state_metrics
from .pool import make_executor
from .steps import check_param_name, check_values, step_params
from .store import SweepStore, point_key
from .sweep import _check_run_length
from .thesis import THESIS_DISCARD, THESIS_PERIODS

__all__ = ["FieldSweepResult", "sweep_fields", "field_point"]

#: Tasks per executor worker the points are cut into.
_CHUNKS_PER_WORKER = 8


@dataclass(frozen=True, eq=False)
class FieldSweepResult:
    """The result of :func:`sweep_fields`; arrays are read-only.

    Attributes
    ----------
    base_params : DiskParams
    names : tuple of str
        The one or two fields swept, first axis first.
    values : tuple of numpy.ndarray
        Their values, as given.
    periods, discard : int
    y0 : tuple of 4 floats or None
        The common start state (``None``: rest).
    metrics : dict
        ``{name: array}`` for every name of
        :data:`~rollslip_analytic.studies.metrics.METRIC_NAMES`: shape
        ``(len(values[0]),)`` for one axis, ``(len(values[1]), len(values[0]))`` for two
        (second axis down, as :func:`~rollslip_analytic.studies.sweep.sweep`'s
        ``(mu_s, omega)``).  NaN at a failed point.
    errors : dict
        ``{index: "ExceptionType: message"}`` of the failed points.
    stats : dict
        ``n_points``, ``n_computed``, ``n_reused`` (from the store), ``wall_time``,
        ``cpu_time`` [s] and ``executor``.
    """

    base_params: DiskParams
    names: tuple
    values: tuple
    periods: int
    discard: int
    y0: tuple | None
    metrics: dict
    errors: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)

    def __getattr__(self, name: str) -> np.ndarray:
        if name in METRIC_NAMES:
            return self.metrics[name]
        raise AttributeError(name)


def field_point(base: dict, changes: dict, periods: int, discard: int,
                y0: tuple | None) -> dict:
    """One point of :func:`sweep_fields` (plain data in and out, for any executor).

    Parameters
    ----------
    base : dict
        ``DiskParams.to_dict()`` of the base parameters.
    changes : dict
        ``{field: value}`` of the point.
    periods, discard : int
        Run length; the metrics average over periods ``discard`` to ``periods``.
    y0 : tuple of 4 floats or None
        Start at ``t = 0`` (``None``: rest).

    Returns
    -------
    dict
        ``{metric name: float}``.
    """
    from ..exact.solver import solve

    p = step_params(base, changes)
    sol = solve(p, periods * p.period, y0=y0)
    return steady_state_metrics(sol, periods=(discard, periods)).to_dict()


def _chunk(base: dict, chunk: list, periods: int, discard: int, y0: tuple | None) -> list:
    """``(index, ok, payload, elapsed)`` per ``(index, changes)`` of ``chunk``; an
    exception is recorded, not raised."""
    out: list[tuple[Any, bool, Any, float]] = []
    for idx, changes in chunk:
        t0 = time.perf_counter()
        try:
            res = field_point(base, changes, periods, discard, y0)
            out.append((idx, True, {k: float(res[k]) for k in METRIC_NAMES},
                        time.perf_counter() - t0))
        except Exception as exc:  # noqa: BLE001 - recorded per point, by design
            out.append((idx, False, (f"{type(exc).__name__}: {exc}", _traceback.format_exc()),
                        time.perf_counter() - t0))
    return out


def _workers(ex: object) -> int:
    n = getattr(ex, "_max_workers", None)
    return n if isinstance(n, int) and n > 0 else 2


def sweep_fields(base_params: DiskParams, axes: dict, periods: int = THESIS_PERIODS,
                 discard: int = THESIS_DISCARD, y0: Any = None, executor: Any = None,
                 store: SweepStore | str | os.PathLike | None = None) -> FieldSweepResult:
    """Steady-state metrics over a grid of any one or two ``DiskParams`` fields.

    Parameters
    ----------
    base_params : DiskParams
        Everything but the swept fields.
    axes : dict
        One or two :data:`~rollslip_analytic.model.params.PARAM_FIELDS` names to their
        values, e.g. ``{"k": [...]}`` or ``{"omega": [...], "c": [...]}``.
    periods, discard : int
        Run length and discarded transient in forcing periods, ``0 <= discard < periods``.
    y0 : sequence of 4 floats, optional
        ``(x, x', theta, theta')`` at ``t = 0`` for every point; default rest at ``x = L``.
    executor : concurrent.futures.Executor, None, False or "serial"
        As for :func:`~rollslip_analytic.studies.sweep.sweep`: ``None`` a process pool
        made (and shut down) here, ``False``/``"serial"`` in this process, any other
        executor used as given.
    store : SweepStore, str or os.PathLike, optional
        Points already stored are reused, new ones committed as they finish.  Only for
        runs from rest: the store's keys do not hold a start state.

    Returns
    -------
    FieldSweepResult

    Raises
    ------
    ValueError
        Naming the argument, before any work: bad ``base_params``, ``axes`` (not one or
        two distinct fields, empty or non-finite values, a value the parameters reject,
        one leaving ``omega <= 0``), run lengths, ``y0``, or a ``store`` with ``y0``.
    TypeError
        For an ``executor`` that is not one.
    """
    if not isinstance(base_params, DiskParams):
        raise ValueError(f"base_params must be a DiskParams, got {type(base_params).__name__}")
    if not isinstance(axes, dict) or len(axes) not in (1, 2):
        raise ValueError(f"axes must be a dict of one or two DiskParams fields to value "
                         f"lists, got {axes!r}")
    names = tuple(check_param_name(k, "axes") for k in axes)
    if len(set(names)) != len(names):
        raise ValueError(f"axes must name distinct fields, got {names!r}")
    vals = tuple(check_values(f"axes[{k!r}]", axes[k]) for k in names)
    periods, discard = _check_run_length(periods, discard)
    y0t = None if y0 is None else check_state(base_params, y0)
    if y0t is not None and store is not None:
        raise ValueError("store records runs from rest only (its keys hold no start state); "
                         "pass store=None with y0")
    base = base_params.to_dict()
    shape = tuple(len(v) for v in vals[::-1])
    points = []
    for idx in np.ndindex(*shape):
        changes = {names[a]: float(vals[a][idx[len(names) - 1 - a]]) for a in range(len(names))}
        p = step_params(base, changes)              # DiskParams raises, naming the field
        if not p.omega > 0.0:
            raise ValueError(f"axes: {changes!r} leaves omega={p.omega!r}; need omega > 0")
        points.append((idx, changes))

    owned_store = False
    st: SweepStore | None = None
    if isinstance(store, SweepStore):
        st = store
    elif store is not None:
        st, owned_store = SweepStore(store), True
    arrays = {name: np.full(shape, np.nan) for name in METRIC_NAMES}
    errors: dict = {}
    cpu, n_reused = 0.0, 0
    t_wall = time.perf_counter()
    try:
        keys = {idx: point_key({**base, **ch}, periods, discard) for idx, ch in points}
        todo = points
        if isinstance(st, SweepStore):
            found = st.get(keys.values())
            todo = []
            for idx, ch in points:
                rec = found.get(keys[idx])
                if rec is None:
                    todo.append((idx, ch))
                elif rec.ok:
                    for name in METRIC_NAMES:
                        arrays[name][idx] = rec.metrics[name]
                else:
                    errors[idx] = rec.error
            n_reused = len(points) - len(todo)
        harm = bool(base_params.harmonics or base_params.normal_harmonics)
        ex, owned_ex, desc = make_executor(executor, len(todo), harmonics=harm)
        changes_of = dict(points)
        try:
            if ex is None:
                outcomes = iter(_chunk(base, todo, periods, discard, y0t))
            else:
                size = max(1, -(-len(todo) // (_workers(ex) * _CHUNKS_PER_WORKER)))
                futs = [ex.submit(_chunk, base, todo[k:k + size], periods, discard, y0t)
                        for k in range(0, len(todo), size)]
                outcomes = (o for f in cf.as_completed(futs) for o in f.result())
            for idx, ok, payload, elapsed in outcomes:
                cpu += elapsed
                pdict = {**base, **changes_of[idx]}
                if ok:
                    for name in METRIC_NAMES:
                        arrays[name][idx] = payload[name]
                    if isinstance(st, SweepStore):
                        st.put_result(keys[idx], pdict, periods, discard, payload, elapsed)
                else:
                    errors[idx] = payload[0]
                    if isinstance(st, SweepStore):
                        st.put_error(keys[idx], pdict, periods, discard, payload[0],
                                     payload[1], elapsed)
        finally:
            if owned_ex and ex is not None:
                ex.shutdown(wait=True, cancel_futures=True)
    finally:
        if owned_store and isinstance(st, SweepStore):
            st.close()
    for a in (*arrays.values(), *vals):
        a.setflags(write=False)
    if len(names) == 1:
        errors = {k[0]: v for k, v in errors.items()}
    stats = {"n_points": len(points), "n_computed": len(points) - n_reused,
             "n_reused": n_reused, "wall_time": time.perf_counter() - t_wall,
             "cpu_time": cpu, "executor": desc}
    return FieldSweepResult(base_params=base_params, names=names, values=vals,
                            periods=periods, discard=discard, y0=y0t, metrics=arrays,
                            errors=errors, stats=stats)
