"""Parallel, resumable frequency sweeps of the steady-state metrics.

:func:`sweep` runs one solution per ``(mu_s, omega)`` point of a grid through
any :class:`concurrent.futures.Executor` (default a process pool of
:func:`~rollslip_analytic.studies.pool.process_pool`, whose workers exit when
the sweeping process dies), reduces each to
:func:`~rollslip_analytic.studies.metrics.steady_state_metrics`, and
optionally records every finished point in a
:class:`~rollslip_analytic.studies.store.SweepStore` so that an interrupted
sweep resumes where it stopped.  The defaults are the thesis's design
(:mod:`rollslip_analytic.studies.thesis`; ``docs/model.md``, section 8).

``sweep(..., method="shooting")`` computes each point's steady state by shooting for
a stable periodic orbit instead, falling back to the long run where there is none
(:mod:`rollslip_analytic.studies.steady`), and records which was used per point.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import sys
import time
import traceback as _traceback
from functools import partial
from types import MappingProxyType
from typing import Any, Callable, TypeAlias, cast

import numpy as np
from numpy.typing import ArrayLike

from ..model.params import DiskParams
from .metrics import METRIC_NAMES, steady_state_metrics
from .pool import is_executor, make_executor
from .result import SweepResult, _readonly
from .steady import (SHOOTING_MAX_PERIOD, SHOOTING_TRANSIENT, check_shooting_options,
                     shooting_point)
from .store import SweepStore, point_key
from .thesis import THESIS_DISCARD, THESIS_PERIODS

__all__ = ["SweepResult", "sweep", "sweep_point"]

#: What ``sweep(executor=...)`` accepts (see :func:`~rollslip_analytic.studies.pool.make_executor`).
ExecutorArg: TypeAlias = "cf.Executor | bool | str | None"
#: What ``sweep(store=...)`` accepts: a store, or the path of one.
StoreArg: TypeAlias = "SweepStore | str | os.PathLike | None"
#: The steady-state methods of :func:`sweep`.
METHODS = ("long-run", "shooting")
#: The per-point fields a shooting worker returns besides the metrics.
_EXTRAS = ("steady_method", "orbit_periods")


def _check_run_length(periods: int, discard: int) -> tuple[int, int]:
    """``(periods, discard)`` as integers with ``0 <= discard < periods``."""
    try:
        periods_i, discard_i = int(periods), int(discard)
    except (TypeError, ValueError):
        raise ValueError(f"periods and discard must be integers, got {periods!r}, {discard!r}") from None
    if periods_i != periods or discard_i != discard:
        raise ValueError(f"periods and discard must be integers, got {periods!r}, {discard!r}")
    if not 0 <= discard_i < periods_i:
        raise ValueError(f"need 0 <= discard < periods, got discard={discard!r}, periods={periods!r}")
    return periods_i, discard_i


def sweep_point(params: dict, omega: float, mu_s: float, periods: int, discard: int) -> dict:
    """Compute one sweep point; the default worker of :func:`sweep`.

    A top-level function of plain data, so that it pickles to any executor.

    Parameters
    ----------
    params : dict
        ``DiskParams.to_dict()`` of the base parameters.
    omega, mu_s : float
        The point's forcing frequency and static friction coefficient (they
        replace the base values).
    periods, discard : int
        Solve for ``periods`` forcing periods from rest; average over the last
        ``periods - discard``.

    Returns
    -------
    dict
        ``{metric name: float}`` for every name in :data:`METRIC_NAMES`.
    """
    from ..exact.solver import solve

    p = DiskParams.from_dict(params).replace(omega=omega, mu_s=mu_s)
    sol = solve(p, periods * p.period)
    return steady_state_metrics(sol, periods=(discard, periods)).to_dict()


def _guarded_point(worker: Callable, params: dict, omega: float, mu_s: float, periods: int,
                   discard: int) -> tuple:
    """Run ``worker`` and return ``(ok, payload, elapsed)``; exceptions raised by the
    computation become ``(False, (error text, traceback), elapsed)`` so that only
    infrastructure failures (a dead worker process, a lost cluster) reach the parent
    as exceptions."""
    t0 = time.perf_counter()
    try:
        out = worker(params, omega, mu_s, periods, discard)
        metrics = {name: float(out[name]) for name in METRIC_NAMES}
        metrics.update({name: out[name] for name in _EXTRAS if name in out})
    except Exception as exc:  # noqa: BLE001 - recorded per point, by design
        text = f"{type(exc).__name__}: {exc}"
        return False, (text, _traceback.format_exc()), time.perf_counter() - t0
    return True, metrics, time.perf_counter() - t0


def _workers(ex: object) -> int:
    """The number of workers of an executor, where it says (else 2)."""
    n = getattr(ex, "_max_workers", None)
    if isinstance(n, int) and n > 0:
        return n
    info = getattr(ex, "ncores", None)            # dask.distributed.Client
    try:
        return max(1, int(sum(info().values()))) if callable(info) else 2
    except Exception:   # noqa: BLE001 - a cluster that cannot say: assume two
        return 2


def _guarded_chunk(worker: Callable, params: dict, points: list, periods: int,
                   discard: int) -> list:
    """:func:`_guarded_point` for each ``(mu_s, omega)`` of ``points``, in one task (a
    worker loads the compiled kernel once and serves many points per round trip)."""
    return [_guarded_point(worker, params, w, mu, periods, discard) for mu, w in points]


#: Tasks per worker a sweep's points are cut into (many enough to balance the load and
#: show progress, few enough that a round trip per point does not cost).
_CHUNKS_PER_WORKER = 8


def _chunks(todo: list, workers: int) -> list:
    """``todo`` cut into consecutive chunks, about :data:`_CHUNKS_PER_WORKER` per worker."""
    size = max(1, -(-len(todo) // (max(1, workers) * _CHUNKS_PER_WORKER)))
    return [todo[i:i + size] for i in range(0, len(todo), size)]


def _as_axis(name: str, values: ArrayLike) -> np.ndarray:
    """A grid axis as a flat float array: non-empty and finite."""
    arr = np.array(values, dtype=float).ravel()
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {values!r}")
    return arr


class _Progress:
    """tqdm when available and wanted, else a silent stand-in."""

    def __init__(self, enabled: bool | None, total: int, initial: int, n_todo: int) -> None:
        if enabled is None:
            enabled = n_todo > 20 and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
        self.bar = None
        if enabled:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=total, initial=initial, unit="pt", desc="sweep",
                                dynamic_ncols=True, smoothing=0.05)

    def update(self, n: int = 1) -> None:
        """Advance the bar by ``n`` points."""
        if self.bar is not None:
            self.bar.update(n)

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()


def sweep(base_params: DiskParams, omegas: ArrayLike, mu_s_values: ArrayLike,
          periods: int = THESIS_PERIODS, discard: int = THESIS_DISCARD,
          executor: ExecutorArg = None, store: StoreArg = None, progress: bool | None = None,
          *, worker: Callable | None = None, method: str = "long-run",
          max_period: int = SHOOTING_MAX_PERIOD,
          transient_periods: int = SHOOTING_TRANSIENT) -> SweepResult:
    """Steady-state metrics over a grid of forcing frequencies and static friction.

    Every point ``(mu_s_values[i], omegas[j])`` is an independent run of
    ``periods`` forcing periods from rest (``solve(p, periods * p.period)``),
    reduced by :func:`steady_state_metrics` over periods ``discard`` to
    ``periods``.

    Parameters
    ----------
    base_params : DiskParams
        Everything but ``omega`` and ``mu_s``, which each point replaces.
    omegas, mu_s_values : sequence of float
        The grid axes (any order; duplicates are computed once).
    periods, discard : int
        Run length and discarded transient in forcing periods,
        ``0 <= discard < periods``.
    executor : concurrent.futures.Executor, None, False or "serial"
        Where the points run.  ``None`` (default): a
        :class:`~concurrent.futures.ProcessPoolExecutor` over ``os.cpu_count()``
        workers (:func:`~rollslip_analytic.studies.pool.process_pool`: they
        ignore Ctrl-C and exit when this process dies), created and shut down
        here.  ``False`` or ``"serial"``: in this
        process, one after the other.  Any other ``Executor`` is used as given
        and left running, e.g. ``ProcessPoolExecutor(2)`` or a Dask cluster's
        ``client.get_executor()``.
    store : str, os.PathLike or SweepStore, optional
        A :class:`~rollslip_analytic.studies.store.SweepStore` (or the path of one,
        opened and closed here).  Points already in it, finished or failed,
        are **not** recomputed; every point computed now is committed as soon
        as its result arrives.  An interrupted sweep is resumed by calling
        ``sweep`` again with the same arguments and store; the result is
        identical to that of an uninterrupted run.
    progress : bool or None
        Show a tqdm progress bar (silently none when tqdm is not installed).
        ``None``: only when stderr is a terminal and more than 20 points are
        to be computed.
    worker : callable, optional
        Replaces :func:`sweep_point` (same signature and return value).  It must
        be a picklable top-level function for process or distributed executors.
        A hook for tests and for alternative models; the store does not know
        about it, so do not mix workers in one store.
    method : {"long-run", "shooting"}
        ``"long-run"`` (default): the run of ``periods`` periods above.
        ``"shooting"``: per point, a stable periodic orbit of period
        ``1..max_period`` by Newton shooting from the end of a
        ``transient_periods`` transient from rest, its metrics exactly over one
        orbit period; the long run where shooting fails or the orbit found is
        unstable (:func:`~rollslip_analytic.studies.steady.steady_state`).  Shooting
        gives the true steady state, which differs slightly from the average over
        periods ``discard`` to ``periods`` from rest (the transient left, a part of
        an orbit period): see :mod:`rollslip_analytic.studies.steady`.  Shot points
        have their own store keys (the options are part of them).
    max_period, transient_periods : int
        The shooting options (only with ``method="shooting"``; defaults
        :data:`~rollslip_analytic.studies.steady.SHOOTING_MAX_PERIOD` and
        :data:`~rollslip_analytic.studies.steady.SHOOTING_TRANSIENT`).

    Returns
    -------
    SweepResult
        A point whose computation raised holds NaN in every metric array and
        its ``"ExceptionType: message"`` in ``errors`` (the sweep goes on; the
        store keeps the traceback).  Invalid points, such as ``mu_s < mu_k``,
        fail this way rather than aborting the sweep.  With ``method="shooting"``
        its ``steady_method`` and ``orbit_periods`` arrays say per point which
        method gave the metrics and the orbit's period.

    Raises
    ------
    ValueError, TypeError
        For bad arguments, before any work.
    KeyboardInterrupt
        After cancelling the pending points; the points that finished are in
        the store.
    Exception
        An infrastructure failure (e.g. ``BrokenProcessPool``) is re-raised
        after the finished points are committed.
    """
    if not isinstance(base_params, DiskParams):
        raise TypeError(f"base_params must be a DiskParams, got {type(base_params).__name__}")
    periods, discard = _check_run_length(periods, discard)
    omegas = _as_axis("omegas", omegas)
    mus = _as_axis("mu_s_values", mu_s_values)
    if (omegas < 0).any():
        raise ValueError("omegas must be >= 0")
    if not is_executor(executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor, None, False or "
                        f"'serial', got {executor!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    spec = None
    if method == "shooting":
        max_period, transient_periods = check_shooting_options(max_period, transient_periods)
        spec = {"method": "shooting", "max_period": max_period,
                "transient_periods": transient_periods}
        if (omegas <= 0).any():
            raise ValueError("method='shooting' needs omegas > 0 (a forcing period)")
        if worker is None:
            worker = partial(shooting_point, max_period=max_period,
                             transient_periods=transient_periods)
    worker = sweep_point if worker is None else worker
    if not callable(worker):
        raise TypeError(f"worker must be callable, got {worker!r}")
    base_dict = base_params.to_dict()

    # Unique points, cheapest-last (low mu_s slips more and costs more): longest jobs first.
    points = {}
    for i in np.argsort(mus, kind="stable"):
        for j in range(len(omegas)):
            pt = (float(mus[i]), float(omegas[j]))
            if pt not in points:
                pdict = {**base_dict, "mu_s": pt[0], "omega": pt[1]}
                points[pt] = point_key(pdict, periods, discard, spec)

    owned_store = False
    if store is not None and not isinstance(store, SweepStore):
        store = SweepStore(store)
        owned_store = True

    results: dict = {}          # point -> ("ok", metrics) | ("error", text)
    n_reused = 0
    cpu_time = 0.0
    t_wall = time.perf_counter()
    try:
        if store is not None:
            found = store.get(points.values())
            for pt, key in points.items():
                rec = found.get(key)
                if rec is not None:
                    extras = {"steady_method": rec.steady_method,
                              "orbit_periods": rec.orbit_periods}
                    results[pt] = (("ok", {**rec.metrics, **extras}) if rec.ok
                                   else ("error", rec.error))
            n_reused = len(results)
        todo = [pt for pt in points if pt not in results]
        harm = bool(base_params.harmonics or base_params.normal_harmonics)
        ex, owned_ex, ex_desc = make_executor(executor, len(todo), harmonics=harm)
        bar = _Progress(progress, len(points), n_reused, len(todo))

        def record(pt: tuple[float, float], outcome: tuple) -> None:
            nonlocal cpu_time
            ok, payload, elapsed = outcome
            cpu_time += elapsed
            pdict = {**base_dict, "mu_s": pt[0], "omega": pt[1]}
            if ok:
                results[pt] = ("ok", payload)
                if store is not None:
                    store.put_result(points[pt], pdict, periods, discard, payload, elapsed,
                                     method=spec)
            else:
                text, tb = payload
                results[pt] = ("error", text)
                if store is not None:
                    store.put_error(points[pt], pdict, periods, discard, text, tb, elapsed,
                                    method=spec)
            bar.update()

        try:
            if ex is None:
                for pt in todo:
                    record(pt, _guarded_point(worker, base_dict, pt[1], pt[0], periods, discard))
            else:
                futures = {ex.submit(_guarded_chunk, worker, base_dict, chunk, periods,
                                     discard): chunk
                           for chunk in _chunks(todo, _workers(ex))}
                pending = set(futures)
                try:
                    for fut in cf.as_completed(futures):
                        pending.discard(fut)
                        for pt, outcome in zip(futures[fut], fut.result()):
                            record(pt, outcome)
                except BaseException:
                    for fut in pending:
                        fut.cancel()
                    if owned_ex:
                        ex.shutdown(wait=True, cancel_futures=True)
                        owned_ex = False
                    # keep whatever finished meanwhile
                    for fut in list(pending):
                        if fut.done() and not fut.cancelled() and fut.exception() is None:
                            for pt, outcome in zip(futures[fut], fut.result()):
                                record(pt, outcome)
                    raise
        finally:
            bar.close()
            if owned_ex and ex is not None:    # owned implies made here, never None
                ex.shutdown(wait=True)
    finally:
        if owned_store and isinstance(store, SweepStore):    # owned: opened here from a path
            store.close()
    wall = time.perf_counter() - t_wall

    shape = (len(mus), len(omegas))
    arrays = {name: np.full(shape, np.nan) for name in METRIC_NAMES}
    steady: Any = np.full(shape, "", dtype=object) if spec is not None else None
    orbit_periods: Any = np.zeros(shape, dtype=np.int64) if spec is not None else None
    errors = {}
    for i, mu in enumerate(mus):
        for j, w in enumerate(omegas):
            status, payload = results[(float(mu), float(w))]
            if status == "ok":
                for name in METRIC_NAMES:
                    arrays[name][i, j] = payload[name]
                if spec is not None:
                    steady[i, j] = payload.get("steady_method") or ""
                    orbit_periods[i, j] = payload.get("orbit_periods") or 0
            else:
                errors[(i, j)] = payload
    shooting: dict[str, Any] = {} if spec is None else {
        "method": method, "steady_method": _readonly(steady),
        "orbit_periods": _readonly(orbit_periods)}
    stats = {"n_points": len(points), "n_computed": len(points) - n_reused, "n_reused": n_reused,
             "n_errors": len(errors), "wall_time": wall, "cpu_time": cpu_time,
             "executor": ex_desc}
    return SweepResult(base_params=base_params, omegas=_readonly(omegas), mu_s_values=_readonly(mus),
                       periods=periods, discard=discard, errors=MappingProxyType(errors),
                       stats=MappingProxyType(stats), **shooting,
                       **cast("dict[str, Any]", {k: _readonly(v) for k, v in arrays.items()}))
