"""Attractor maps: period, largest Lyapunov exponent, slips, response and knee metrics over
two parameters.

:func:`attractor_map` runs one independent point per pair of values of two
:class:`~rollslip_analytic.model.params.DiskParams` fields.  Each point is a run from rest
of ``transient_periods + periods`` forcing periods; over the last ``periods`` it measures

``period``
    the least period of the stroboscopic samples ``z = (x, x', theta')`` at ``t = n T``
    (the last ``samples`` of them; 0 when none up to ``max_period``:
    :func:`~rollslip_analytic.studies.steps.sample_period`);
``lyapunov``
    the largest Lyapunov exponent [1/s]
    (:func:`~rollslip_analytic.dynamics.lyapunov.lyapunov_exponents`, whose own run from
    rest aligns its tangent basis over the same transient): positive on a chaotic
    attractor, ``log|mu| / (k T)`` on a period-``k`` orbit;
``slips_per_period``, ``rms_displacement``
    from :func:`~rollslip_analytic.studies.metrics.steady_state_metrics` over the
    measured window;
``sliding_rolling_ratio``, ``frictional_work``, ``wear_index``, ``peak_contact_force``
    the knee metrics of the same call (the work and the wear index per forcing period).

The per-point worker :func:`attractor_point` is a top-level function of plain data, so
the points run on any executor: a process pool, a Dask ``client.get_executor()``.
See ``docs/model.md`` sections 3, 5 and 6 for the model.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..dynamics.lyapunov import lyapunov_exponents
from ..model.params import DiskParams, finite_real
from .pool import is_executor, is_serial
from .steps import (KNEE_METRICS, PERIOD_TOL, check_count, check_param_name, check_values,
                    run_step, step_params)
from .study_store import STUDY_VERSION, StoreError, StudyStore, open_study_store

__all__ = ["AttractorMap", "attractor_map", "attractor_point", "MAP_FIELDS"]

#: The arrays of an :class:`AttractorMap`.
MAP_FIELDS = ("period", "lyapunov", "slips_per_period", "rms_displacement") + KNEE_METRICS

#: The float fields of a point, in the order of :data:`_LAYOUT`.
_FLOATS = MAP_FIELDS[1:]

#: Tasks per executor worker the points are cut into (balance against round trips).
_CHUNKS_PER_WORKER = 8


@dataclass(frozen=True, eq=False)
class AttractorMap:
    """The result of :func:`attractor_map`; arrays are read-only, shape
    ``(len(values[1]), len(values[0]))`` (second axis down, first across).

    Attributes
    ----------
    base_params : DiskParams
    names : tuple of 2 str
        The two fields, first axis first.
    values : tuple of 2 numpy.ndarray
        The axis values, as given.
    period : numpy.ndarray
        int: least period of the samples, 0 when none up to ``max_period`` (or on error).
    lyapunov : numpy.ndarray
        Largest Lyapunov exponent [1/s] (NaN on error).
    slips_per_period, rms_displacement : numpy.ndarray
        Over the measured window (NaN on error).
    sliding_rolling_ratio, frictional_work, wear_index, peak_contact_force : numpy.ndarray
        The knee metrics of
        :func:`~rollslip_analytic.studies.metrics.steady_state_metrics` over the same
        window (work and wear index per forcing period; NaN on error).
    transient_periods, periods, samples, max_period : int
    errors : dict
        ``{(i, j): "ExceptionType: message"}`` for points whose computation raised.
    stats : dict
        ``wall_time`` and ``cpu_time`` (sum of the computed points' own times) [s],
        ``n_points``, ``n_computed`` (by this call) and ``n_reused`` (from the store).
    """

    base_params: DiskParams
    names: tuple
    values: tuple
    period: np.ndarray
    lyapunov: np.ndarray
    slips_per_period: np.ndarray
    rms_displacement: np.ndarray
    sliding_rolling_ratio: np.ndarray
    frictional_work: np.ndarray
    wear_index: np.ndarray
    peak_contact_force: np.ndarray
    transient_periods: int
    periods: int
    samples: int
    max_period: int
    errors: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)


def attractor_point(base: dict, changes: dict, transient_periods: int, periods: int,
                    samples: int, max_period: int, tol: float = PERIOD_TOL) -> dict:
    """One point of :func:`attractor_map`: plain data in, plain data out.

    Parameters
    ----------
    base : dict
        ``DiskParams.to_dict()`` of the base parameters.
    changes : dict
        ``{field: value}`` of the point.
    transient_periods, periods : int
        Discarded and measured forcing periods.
    samples, max_period, tol
        Stroboscopic samples searched for a period up to ``max_period``
        (:func:`~rollslip_analytic.studies.steps.sample_period`).

    Returns
    -------
    dict
        ``{name: value}`` for every name of :data:`MAP_FIELDS`.
    """
    total = transient_periods + periods
    step = run_step(base, changes, None, total, samples, periods, max_period, tol)
    lyap = lyapunov_exponents(step_params(base, changes), periods=periods,
                              transient_periods=transient_periods)
    return {"period": int(step["period"]), "lyapunov": float(lyap.exponents[0]),
            **{name: float(step[name]) for name in _FLOATS[1:]}}


def _guarded_chunk(base: dict, chunk: list, args: tuple) -> list:
    """:func:`attractor_point` for each ``(index, changes)`` of ``chunk``; an exception
    becomes ``(index, False, text, elapsed)`` so that one bad point does not stop a map."""
    out: list[tuple[Any, bool, Any, float]] = []
    for idx, changes in chunk:
        t0 = time.perf_counter()
        try:
            res = attractor_point(base, changes, *args)
        except Exception as exc:  # noqa: BLE001 - recorded per point, by design
            text = f"{type(exc).__name__}: {exc}"
            out.append((idx, False, text + "\n" + traceback.format_exc(),
                        time.perf_counter() - t0))
            continue
        out.append((idx, True, res, time.perf_counter() - t0))
    return out


def _workers(ex: object) -> int:
    n = getattr(ex, "_max_workers", None)
    return n if isinstance(n, int) and n > 0 else 2


#: The layout of a stored point's floats (in a
#: :class:`~rollslip_analytic.studies.study_store.StudyStore`).
_LAYOUT = ", ".join(_FLOATS)


def _key(idx: tuple) -> str:
    return f"{idx[0]},{idx[1]}"


def _stored_outcomes(store: StudyStore, indices: list) -> dict:
    """``{index: outcome}`` (as :func:`_guarded_chunk` gives them) of the stored points."""
    recs = store.records()
    out = {}
    for idx in indices:
        rec = recs.get(_key(idx))
        if rec is None:
            continue
        if not rec.ok:
            text = (rec.error or "") + ("\n" + rec.traceback if rec.traceback else "")
            out[idx] = (idx, False, text, rec.elapsed)
            continue
        if rec.floats.size != len(_FLOATS):
            raise StoreError(f"stored point {rec.key} holds {rec.floats.size} floats, "
                             f"expected {len(_FLOATS)}: the store is damaged")
        out[idx] = (idx, True, {"period": rec.period,
                                **{name: float(x) for name, x in zip(_FLOATS, rec.floats)}},
                    rec.elapsed)
    return out


def _commit(store: StudyStore | None, outcome: tuple) -> None:
    """Record one outcome of :func:`_guarded_chunk` in ``store`` (if any)."""
    if store is None:
        return
    idx, ok, payload, elapsed = outcome
    if ok:
        store.put_result(_key(idx), payload["period"], [payload[name] for name in _FLOATS],
                         elapsed)
    else:
        text, _, tb = payload.partition("\n")
        store.put_error(_key(idx), text, tb or None, elapsed)


def _compute(todo: list, base: dict, args: tuple, executor: Any, store: StudyStore | None,
             outcomes: list) -> None:
    """Compute the points of ``todo``, appending each outcome to ``outcomes`` and
    committing it to ``store`` as soon as it is known (a chunk at a time on an
    executor); on any exception the pending chunks are cancelled."""
    if executor is None or is_serial(executor):
        for item in todo:
            for outcome in _guarded_chunk(base, [item], args):
                _commit(store, outcome)
                outcomes.append(outcome)
        return
    size = max(1, -(-len(todo) // (_workers(executor) * _CHUNKS_PER_WORKER)))
    futs: list = []
    handled: set = set()

    def take(fut: cf.Future) -> None:
        handled.add(fut)
        for outcome in fut.result():
            _commit(store, outcome)
            outcomes.append(outcome)
    try:
        for k in range(0, len(todo), size):
            futs.append(executor.submit(_guarded_chunk, base, todo[k:k + size], args))
        for fut in cf.as_completed(futs):
            take(fut)
    except BaseException:
        for fut in futs:
            fut.cancel()
        for fut in futs:            # keep whatever finished meanwhile
            if fut not in handled and fut.done() and not fut.cancelled() \
                    and fut.exception() is None:
                take(fut)
        raise


def _check_axes(axes: Any) -> tuple[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    if not isinstance(axes, dict) or len(axes) != 2:
        raise ValueError(f"axes must be a dict of two DiskParams fields to value lists, "
                         f"e.g. {{'omega': [...], 'mu_s': [...]}}, got {axes!r}")
    names = tuple(check_param_name(k, "axes") for k in axes)
    if names[0] == names[1]:
        raise ValueError(f"axes must name two different fields, got {names!r}")
    vals = tuple(check_values(f"axes[{k!r}]", axes[k]) for k in names)
    return (names[0], names[1]), (vals[0], vals[1])


def attractor_map(base_params: DiskParams, axes: dict, transient_periods: int = 3000,
                  periods: int = 10000, executor: Any = None, *, samples: int = 200,
                  max_period: int = 50, tol: float = PERIOD_TOL,
                  store: StudyStore | str | os.PathLike | None = None) -> AttractorMap:
    """Period, largest Lyapunov exponent, slips per period, RMS response and knee metrics
    over two parameters.

    Parameters
    ----------
    base_params : DiskParams
        Everything but the two axes' fields.
    axes : dict
        Two :data:`~rollslip_analytic.model.params.PARAM_FIELDS` names to their values,
        first axis first: ``{"omega": [...], "mu_s": [...]}``.
    transient_periods : int
        Forcing periods discarded, ``>= 0``.
    periods : int
        Forcing periods measured, ``>= 2``.
    executor : concurrent.futures.Executor, None, False or "serial"
        ``None``, ``False`` or ``"serial"``: in this process.  Any ``Executor`` (e.g.
        ``ProcessPoolExecutor(2)``, a Dask ``client.get_executor()``) runs chunks of
        points; it is left running.
    samples : int
        Stroboscopic samples at the end searched for a period,
        ``max_period < samples <= periods``.
    max_period : int
        Longest period looked for, ``>= 1``.
    tol : float
        Scaled distance for the period (:data:`~rollslip_analytic.studies.steps.PERIOD_TOL`).
    store : StudyStore, str or os.PathLike, optional
        A :class:`~rollslip_analytic.studies.study_store.StudyStore` (or the path of one,
        opened and closed here) that makes the map resumable.  Every point is committed
        as soon as its result arrives (a chunk at a time on an executor), its numbers bit
        for bit, a failed point with its error and traceback; a call with the same
        arguments and store computes only the missing points and returns a map
        bit-identical to an uninterrupted run (failed points are not retried:
        :meth:`~rollslip_analytic.studies.study_store.StudyStore.clear_errors`).  The
        first call records the settings (``base_params`` but the axes' fields, both
        axes' fields and values in order, ``transient_periods``, ``periods``,
        ``samples``, ``max_period``, ``tol`` and the code's
        :data:`~rollslip_analytic.studies.study_store.STUDY_VERSION`); a call with other
        settings is refused.

    Returns
    -------
    AttractorMap
        A point whose computation raised holds NaN (``period`` 0) and its message in
        ``errors``.  ``stats`` holds ``n_computed`` (by this call) and ``n_reused``
        (read from the store); ``cpu_time`` counts the computed points only.

    Raises
    ------
    ValueError
        Naming the argument, before any work: bad ``base_params``, ``axes`` (not two
        distinct fields, empty or non-finite values, a value the parameters reject, one
        leaving ``omega <= 0``), counts or ``tol``.
    TypeError
        For an ``executor`` that is not one, or a ``store`` that is not a study store
        or a path.
    StoreError
        (A ``ValueError``), before any work: ``store`` is not a study store, holds a
        bifurcation diagram, or holds a map of other settings (the message names each
        setting that differs).
    KeyboardInterrupt
        After cancelling the pending chunks; the points that finished are in the store.

    Examples
    --------
    >>> from rollslip_analytic import DiskParams
    >>> amap = attractor_map(DiskParams.thesis(), {"omega": [0.80, 0.83], "mu_s": [10.0]},
    ...                      transient_periods=100, periods=100, samples=20, max_period=5)
    >>> amap.period.shape, amap.slips_per_period.tolist()
    ((1, 2), [[0.0, 0.0]])
    """
    if not isinstance(base_params, DiskParams):
        raise ValueError(f"base_params must be a DiskParams, got {type(base_params).__name__}")
    names, vals = _check_axes(axes)
    n_tr = check_count("transient_periods", transient_periods, 0)
    n = check_count("periods", periods, 2)
    kmax = check_count("max_period", max_period, 1)
    ns = check_count("samples", samples, kmax + 1)
    if ns > n:
        raise ValueError(f"samples must be <= periods={n}, got {samples!r}")
    tolf = finite_real("tol", tol)
    if not tolf > 0.0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
    if not is_executor(executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor, None, False or "
                        f"'serial', got {executor!r}")
    base = base_params.to_dict()
    todo = []
    for i, v2 in enumerate(vals[1]):
        for j, v1 in enumerate(vals[0]):
            changes = {names[0]: float(v1), names[1]: float(v2)}
            p = step_params(base, changes)      # DiskParams raises, naming the field
            if not (p.omega > 0.0 and math.isfinite(p.period)):
                raise ValueError(f"axes: {changes!r} leaves omega={p.omega!r}; need omega > 0")
            todo.append(((i, j), changes))

    args = (n_tr, n, ns, kmax, tolf)
    # the settings of a store: the base parameters but the two axes' fields
    settings = {"base_params": {k: v for k, v in base.items() if k not in names},
                "first_axis": {"name": names[0], "values": vals[0].tolist()},
                "second_axis": {"name": names[1], "values": vals[1].tolist()},
                "transient_periods": n_tr, "periods": n, "samples": ns, "max_period": kmax,
                "tol": tolf, "study_version": STUDY_VERSION}
    t_wall = time.perf_counter()
    st, owned = open_study_store(store)
    try:
        reused = {}
        if st is not None:
            st.bind("attractor", settings, _LAYOUT)
            reused = _stored_outcomes(st, [idx for idx, _ in todo])
        outcomes = list(reused.values())
        _compute([item for item in todo if item[0] not in reused], base, args, executor, st,
                 outcomes)
    finally:
        if owned and st is not None:
            st.close()
    wall = time.perf_counter() - t_wall

    shape = (len(vals[1]), len(vals[0]))
    arrays = {name: np.full(shape, np.nan) for name in MAP_FIELDS}
    arrays["period"] = np.zeros(shape, dtype=int)
    errors = {}
    cpu = 0.0
    for idx, ok, payload, elapsed in sorted(outcomes, key=lambda o: o[0]):
        if idx not in reused:
            cpu += elapsed
        if ok:
            for name in MAP_FIELDS:
                arrays[name][idx] = payload[name]
        else:
            errors[idx] = payload.splitlines()[0]
    for a in arrays.values():
        a.setflags(write=False)
    for v in vals:
        v.setflags(write=False)
    return AttractorMap(base_params=base_params, names=names, values=vals,
                        transient_periods=n_tr, periods=n, samples=ns, max_period=kmax,
                        errors=errors, stats={"wall_time": wall, "cpu_time": cpu,
                                              "n_points": len(todo),
                                              "n_computed": len(todo) - len(reused),
                                              "n_reused": len(reused)}, **arrays)
