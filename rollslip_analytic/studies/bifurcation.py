"""Bifurcation diagrams: stroboscopic samples of the long-time motion against one parameter.

:func:`bifurcation_diagram` steps one :class:`~rollslip_analytic.model.params.DiskParams`
field through a list of values.  At each value a run of ``periods`` forcing periods
keeps the last ``samples`` stroboscopic states ``z = (x, x', theta')`` at ``t = n T``
(``T = 2 pi / omega``), the RMS of ``x - L``, the slips per period and the knee metrics
(sliding-rolling ratio, frictional work and Archard wear index per forcing period, peak
contact force) over the last ``window`` periods
(:func:`~rollslip_analytic.studies.metrics.steady_state_metrics`), and the least period
of the samples (:func:`~rollslip_analytic.studies.steps.sample_period`).

Three modes:

``"rest"``
    every value starts from rest at ``x = L`` (the thesis's design, and what
    :func:`~rollslip_analytic.studies.sweep.sweep` does); the values are independent
    and run on any executor.
``"up"`` / ``"down"``
    the values are taken in increasing / decreasing order and each step starts from
    the final state of the previous one (the first from rest).  Each step starts at
    ``t = 0``, forcing phase 0, from the previous step's last section state (which is
    at forcing phase 0 of the previous forcing): the phase of the forcing is
    continuous across the change of parameter.  Sweeping up and down shows coexisting
    attractors (hysteresis), which runs from rest cannot.  Sequential by nature: the
    whole chain is one task.

See ``docs/model.md`` sections 3, 5 and 6 for the model.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.params import DiskParams, finite_real
from .pool import is_executor, is_serial
from .steps import (KNEE_METRICS, PERIOD_TOL, check_count, check_param_name, check_values,
                    run_step, step_params)
from .study_store import STUDY_VERSION, StoreError, StudyRecord, StudyStore, open_study_store

__all__ = ["BifurcationDiagram", "bifurcation_diagram", "MODES"]

#: The accepted ``mode`` values.
MODES = ("rest", "up", "down")


@dataclass(frozen=True, eq=False)
class BifurcationDiagram:
    """The result of :func:`bifurcation_diagram`; arrays are read-only.

    Attributes
    ----------
    base_params : DiskParams
    param : str
        The field stepped.
    mode : {"rest", "up", "down"}
    values : numpy.ndarray
        Shape ``(n,)``, in increasing order whatever the mode (so that diagrams of
        different modes compare index by index).
    samples : numpy.ndarray
        Shape ``(n, samples, 3)``: the last stroboscopic states ``(x, x', theta')`` of
        each step, the final state last.
    rms_displacement : numpy.ndarray
        Shape ``(n,)``: RMS of ``x - L`` over the last ``window`` periods [m].
    slips_per_period : numpy.ndarray
        Shape ``(n,)``: slip segments starting in that window per forcing period.
    sliding_rolling_ratio, frictional_work, wear_index, peak_contact_force : numpy.ndarray
        Shape ``(n,)``: the knee metrics of
        :func:`~rollslip_analytic.studies.metrics.steady_state_metrics` over the same
        window (work and wear index per forcing period).
    period : numpy.ndarray
        Shape ``(n,)``, int: the least period of the samples, 0 if none up to
        ``max_period``.
    final_states : numpy.ndarray
        Shape ``(n, 3)``: the state at the end of each step (``samples[:, -1]``).
    periods, window, max_period : int
        The run length, metrics window and longest period looked for.
    stats : dict
        ``n_steps``, ``n_computed`` (by this call) and ``n_reused`` (read from the
        store).
    """

    base_params: DiskParams
    param: str
    mode: str
    values: np.ndarray
    samples: np.ndarray
    rms_displacement: np.ndarray
    slips_per_period: np.ndarray
    sliding_rolling_ratio: np.ndarray
    frictional_work: np.ndarray
    wear_index: np.ndarray
    peak_contact_force: np.ndarray
    period: np.ndarray
    final_states: np.ndarray
    periods: int
    window: int
    max_period: int
    stats: dict = field(default_factory=dict)

    def params_at(self, i: int) -> DiskParams:
        """The parameters of step ``i``.

        Parameters
        ----------
        i : int
            Index into :attr:`values`.

        Returns
        -------
        DiskParams
        """
        return self.base_params.replace(**{self.param: float(self.values[i])})


def diagram_chain(base: dict, param: str, values: list, z0: list | None, periods: int,
                  samples: int, window: int, max_period: int, tol: float,
                  carry: bool) -> list:
    """Steps over ``values`` in the given order; each from the previous final state when
    ``carry`` (else from rest).  A top-level function of plain data (an executor task).

    Parameters
    ----------
    base : dict
        ``DiskParams.to_dict()`` of the base parameters.
    param : str
        The field stepped.
    values : list of float
    z0 : list of 3 floats or None
        Start of the first step (``None``: rest).
    periods, samples, window, max_period, tol
        As :func:`~rollslip_analytic.studies.steps.run_step`.
    carry : bool
        Carry the final state of each step into the next.

    Returns
    -------
    list of dict
        One :func:`~rollslip_analytic.studies.steps.run_step` result per value.
    """
    out = []
    z = z0
    for v in values:
        res = run_step(base, {param: v}, z if carry else None, periods, samples, window,
                       max_period, tol)
        out.append(res)
        z = res["z_end"]
    return out


#: The layout of a stored step's floats (in a
#: :class:`~rollslip_analytic.studies.study_store.StudyStore`).
_LAYOUT = ("rms_displacement, slips_per_period, " + ", ".join(KNEE_METRICS)
           + ", z_end[3], samples[samples, 3] (row major)")

#: The step's metrics, in the order of :data:`_LAYOUT`.
_METRICS = ("rms_displacement", "slips_per_period") + KNEE_METRICS
_NM = len(_METRICS)


def _encode(res: dict) -> np.ndarray:
    """A :func:`~rollslip_analytic.studies.steps.run_step` result's floats, for the store."""
    return np.concatenate([[res[name] for name in _METRICS], res["z_end"],
                           np.ravel(res["samples"])]).astype(np.float64)


def _decode(rec: StudyRecord, samples: int) -> dict | None:
    """The step result a stored record holds (the inverse of :func:`_encode`, bit for bit)."""
    if not rec.ok:
        return None
    f = rec.floats
    if f.size != _NM + 3 + 3 * samples:
        raise StoreError(f"stored step {rec.key} holds {f.size} floats, expected "
                         f"{_NM + 3 + 3 * samples}: the store is damaged")
    return {"samples": f[_NM + 3:].reshape(samples, 3).tolist(),
            "z_end": f[_NM:_NM + 3].tolist(),
            **{name: float(x) for name, x in zip(_METRICS, f[:_NM])}, "period": rec.period}


def _timed_step(base: dict, changes: dict, z0: list | None, args: tuple) -> tuple:
    """:func:`~rollslip_analytic.studies.steps.run_step` ``(base, changes, z0, *args)``
    and its wall time: ``(result, seconds)``.  A top-level function (an executor task).

    Parameters
    ----------
    base, changes, z0
        As :func:`~rollslip_analytic.studies.steps.run_step`.
    args : tuple
        ``(periods, samples, window, max_period, tol)``.

    Returns
    -------
    (dict, float)
    """
    t0 = time.perf_counter()
    res = run_step(base, changes, z0, *args)
    return res, time.perf_counter() - t0


def _run_steps(base: dict, param: str, vals: np.ndarray, mode: str, args: tuple,
               executor: Any, store: StudyStore | None, found: dict) -> tuple[list, int]:
    """Every step of a diagram, in increasing-value order, and how many came from the
    store.  ``found`` maps stored keys to decoded results; each step computed here is
    committed to ``store`` as soon as it is known.  A chain reuses only its stored
    prefix (in run order) and continues from the last reused step's final state."""
    n = len(vals)
    out: list = [None] * n
    order = list(range(n))[::-1] if mode == "down" else list(range(n))
    serial = executor is None or is_serial(executor)

    def key(i: int) -> str:
        return f"{mode}:{i}"

    def commit(i: int, res: dict, elapsed: float) -> None:
        out[i] = res
        if store is not None:
            store.put_result(key(i), res["period"], _encode(res), elapsed)

    def step(i: int, z0: list | None) -> tuple:
        changes = {param: float(vals[i])}
        if serial:
            return _timed_step(base, changes, z0, args)
        return executor.submit(_timed_step, base, changes, z0, args).result()

    n_reused = 0
    if mode == "rest":
        for i in order:
            out[i] = found.get(key(i))
        n_reused = sum(r is not None for r in out)
        todo = [i for i in order if out[i] is None]
        if serial:
            for i in todo:
                commit(i, *step(i, None))
            return out, n_reused
        futs: dict = {}
        try:
            for i in todo:
                futs[executor.submit(_timed_step, base, {param: float(vals[i])}, None,
                                     args)] = i
            for fut in cf.as_completed(futs):
                commit(futs[fut], *fut.result())
        except BaseException:
            for fut in futs:
                fut.cancel()
            for fut, i in futs.items():       # keep whatever finished meanwhile
                if out[i] is None and fut.done() and not fut.cancelled() \
                        and fut.exception() is None:
                    commit(i, *fut.result())
            raise
        return out, n_reused
    z = None
    reusing = True
    for i in order:
        res = found.get(key(i)) if reusing else None
        if res is not None:
            out[i] = res
            n_reused += 1
        else:
            reusing = False         # past the stored prefix every step is recomputed
            commit(i, *step(i, z))
        z = out[i]["z_end"]
    return out, n_reused


def _frozen(a: Any, dtype: Any = float) -> np.ndarray:
    arr = np.array(a, dtype=dtype)
    arr.setflags(write=False)
    return arr


def bifurcation_diagram(base_params: DiskParams, param: str, values: Any, mode: str = "rest",
                        periods: int = 1000, samples: int = 50, window: int = 100,
                        executor: Any = None, *, max_period: int | None = None,
                        tol: float = PERIOD_TOL,
                        store: StudyStore | str | os.PathLike | None = None) -> BifurcationDiagram:
    """Stroboscopic samples, RMS displacement, slips, knee metrics and period against one
    parameter.

    Parameters
    ----------
    base_params : DiskParams
        Everything but ``param``.
    param : str
        Any field of :data:`~rollslip_analytic.model.params.PARAM_FIELDS`.
    values : sequence of float
        The values of ``param`` (distinct; taken in increasing order for ``"up"``,
        decreasing for ``"down"``).
    mode : {"rest", "up", "down"}
        Start every step from rest, or carry the final state of each step into the
        next going up or down (module docstring).
    periods : int
        Forcing periods per step, ``>= 2``.
    samples : int
        Stroboscopic states kept per step, ``2 <= samples <= periods``.
    window : int
        Periods at the end of each step averaged for the RMS displacement, the slips
        per period and the knee metrics, ``1 <= window <= periods``.
    executor : concurrent.futures.Executor, None, False or "serial"
        ``None``, ``False`` or ``"serial"``: in this process.  Any ``Executor`` (a
        process pool, a Dask ``client.get_executor()``): the values of ``"rest"`` are
        spread over it one task per value; the steps of an ``"up"``/``"down"`` chain
        are submitted one after the other (each needs the previous one's end).
    max_period : int, optional
        Longest period looked for in the samples, ``1 <= max_period < samples``;
        default ``samples // 2`` (two repeats at least).
    tol : float
        Scaled distance for the period (:data:`~rollslip_analytic.studies.steps.PERIOD_TOL`).
    store : StudyStore, str or os.PathLike, optional
        A :class:`~rollslip_analytic.studies.study_store.StudyStore` (or the path of one,
        opened and closed here) that makes the diagram resumable.  Every step is
        committed as soon as it is computed, with its samples, final state and metrics
        bit for bit; a call with the same arguments and store computes only the steps
        that are missing and returns a diagram bit-identical to an uninterrupted run.
        An ``"up"``/``"down"`` chain reuses its stored steps up to the first missing
        one and continues from the last stored final state.  The first call records
        the settings (``base_params`` but its ``param`` field, ``param``, ``values``
        in increasing order, ``periods``, ``samples``, ``window``, ``max_period``,
        ``tol`` and the code's
        :data:`~rollslip_analytic.studies.study_store.STUDY_VERSION`); a call with
        other settings is refused.  The mode is part of each step's key, so one store
        holds the ``"rest"``, ``"up"`` and ``"down"`` diagrams of the same settings.

    Returns
    -------
    BifurcationDiagram
        ``stats`` says how many steps were computed and how many read from the store.

    Notes
    -----
    A rolling transient decays like ``exp(-c t / (2 m_eff))``: with the thesis's
    damping (time constant 1000 s, about 130 periods) 1000 periods leave about 5e-4 of
    it, far above the period tolerance, so ``period`` is 0 there although the motion is
    tending to a period-1 orbit; the RMS and slips are barely affected.  Longer runs or
    :func:`~rollslip_analytic.dynamics.orbits.find_periodic_orbit` from
    :attr:`BifurcationDiagram.final_states` settle it.

    Raises
    ------
    ValueError
        Naming the argument, before any work: ``base_params`` not a ``DiskParams``,
        ``param`` not a field, bad or duplicate ``values`` (or a value the parameters
        reject), unknown ``mode``, bad counts, a field whose change leaves ``omega <= 0``.
    TypeError
        For an ``executor`` that is not one, or a ``store`` that is not a study store
        or a path.
    StoreError
        (A ``ValueError``), before any work: ``store`` is not a study store, holds an
        attractor map, or holds a diagram of other settings (the message names each
        setting that differs).
    Exception
        Whatever a step raises (e.g. a ``SolverError``) propagates; the steps finished
        before it are in the store.

    Examples
    --------
    A strongly damped rolling disk settles onto its period-1 linear response:

    >>> from rollslip_analytic import DiskParams
    >>> base = DiskParams.thesis(mu_s=10.0, c=0.3)
    >>> d = bifurcation_diagram(base, "omega", [0.80, 0.83],
    ...                         periods=200, samples=10, window=50)
    >>> d.samples.shape, d.period.tolist(), d.slips_per_period.tolist()
    ((2, 10, 3), [1, 1], [0.0, 0.0])
    """
    if not isinstance(base_params, DiskParams):
        raise ValueError(f"base_params must be a DiskParams, got {type(base_params).__name__}")
    param = check_param_name(param)
    vals = check_values("values", values)
    if len(np.unique(vals)) != len(vals):
        raise ValueError(f"values must be distinct, got {values!r}")
    if not isinstance(mode, str) or mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    n = check_count("periods", periods, 2)
    ns = check_count("samples", samples, 2)
    if ns > n:
        raise ValueError(f"samples must be <= periods={n}, got {samples!r}")
    nw = check_count("window", window, 1)
    if nw > n:
        raise ValueError(f"window must be <= periods={n}, got {window!r}")
    kmax = ns // 2 if max_period is None else check_count("max_period", max_period, 1)
    if kmax >= ns:
        raise ValueError(f"max_period must be < samples={ns}, got {max_period!r}")
    tolf = finite_real("tol", tol)
    if not tolf > 0.0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
    if not is_executor(executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor, None, False or "
                        f"'serial', got {executor!r}")
    base = base_params.to_dict()
    order = np.argsort(vals, kind="stable")
    vals = vals[order]
    for v in vals:      # every step's parameters valid (DiskParams raises, naming the field)
        p = step_params(base, {param: float(v)})
        if not (p.omega > 0.0 and math.isfinite(p.period)):
            raise ValueError(f"values: {param}={v!r} leaves omega={p.omega!r}; need omega > 0")

    args = (n, ns, nw, kmax, tolf)
    # the settings of a store: the base parameters without the stepped field (which the
    # values replace), so a diagram made from another base value of it is the same
    settings = {"base_params": {k: v for k, v in base.items() if k != param}, "param": param,
                "values": vals.tolist(), "periods": n,
                "samples": ns, "window": nw, "max_period": kmax, "tol": tolf,
                "study_version": STUDY_VERSION}
    st, owned = open_study_store(store)
    try:
        found = {}
        if st is not None:
            st.bind("bifurcation", settings, _LAYOUT)
            found = {k: _decode(r, ns) for k, r in st.records().items()}
        res, n_reused = _run_steps(base, param, vals, mode, args, executor, st, found)
    finally:
        if owned and st is not None:
            st.close()
    S = np.array([r["samples"] for r in res], dtype=float)
    return BifurcationDiagram(
        base_params=base_params, param=param, mode=mode, values=_frozen(vals),
        samples=_frozen(S), **{name: _frozen([r[name] for r in res]) for name in _METRICS},
        period=_frozen([r["period"] for r in res], int),
        final_states=_frozen([r["z_end"] for r in res]), periods=n, window=nw,
        max_period=kmax, stats={"n_steps": len(res), "n_computed": len(res) - n_reused,
                                "n_reused": n_reused})
