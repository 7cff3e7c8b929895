"""Bifurcation diagrams: stroboscopic samples of the long-time motion against one parameter.

:func:`bifurcation_diagram` steps one :class:`~rollslip_analytic.model.params.DiskParams`
field through a list of values.  At each value a run of ``periods`` forcing periods
keeps the last ``samples`` stroboscopic states ``z = (x, x', theta')`` at ``t = n T``
(``T = 2 pi / omega``), the RMS of ``x - L`` and the slips per period over the last
``window`` periods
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

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.params import DiskParams, finite_real
from .pool import is_executor, is_serial
from .steps import (PERIOD_TOL, check_count, check_param_name, check_values, run_step,
                    step_params)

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
    period : numpy.ndarray
        Shape ``(n,)``, int: the least period of the samples, 0 if none up to
        ``max_period``.
    final_states : numpy.ndarray
        Shape ``(n, 3)``: the state at the end of each step (``samples[:, -1]``).
    periods, window, max_period : int
        The run length, metrics window and longest period looked for.
    """

    base_params: DiskParams
    param: str
    mode: str
    values: np.ndarray
    samples: np.ndarray
    rms_displacement: np.ndarray
    slips_per_period: np.ndarray
    period: np.ndarray
    final_states: np.ndarray
    periods: int
    window: int
    max_period: int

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


def _frozen(a: Any, dtype: Any = float) -> np.ndarray:
    arr = np.array(a, dtype=dtype)
    arr.setflags(write=False)
    return arr


def bifurcation_diagram(base_params: DiskParams, param: str, values: Any, mode: str = "rest",
                        periods: int = 1000, samples: int = 50, window: int = 100,
                        executor: Any = None, *, max_period: int | None = None,
                        tol: float = PERIOD_TOL) -> BifurcationDiagram:
    """Stroboscopic samples, RMS displacement, slips and period against one parameter.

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
        Periods at the end of each step averaged for the RMS displacement and the slips
        per period, ``1 <= window <= periods``.
    executor : concurrent.futures.Executor, None, False or "serial"
        ``None``, ``False`` or ``"serial"``: in this process.  Any ``Executor`` (a
        process pool, a Dask ``client.get_executor()``): the values of ``"rest"`` are
        spread over it one task per value; an ``"up"``/``"down"`` chain is one task.
    max_period : int, optional
        Longest period looked for in the samples, ``1 <= max_period < samples``;
        default ``samples // 2`` (two repeats at least).
    tol : float
        Scaled distance for the period (:data:`~rollslip_analytic.studies.steps.PERIOD_TOL`).

    Returns
    -------
    BifurcationDiagram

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
        For an ``executor`` that is not one.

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

    run_order = vals[::-1] if mode == "down" else vals
    args = (periods, ns, nw, kmax, tolf)
    serial = executor is None or is_serial(executor)
    if mode == "rest":
        if serial:
            res = diagram_chain(base, param, run_order.tolist(), None, *args, False)
        else:
            futs = [executor.submit(diagram_chain, base, param, [float(v)], None, *args, False)
                    for v in run_order]
            res = [f.result()[0] for f in futs]
    else:
        if serial:
            res = diagram_chain(base, param, run_order.tolist(), None, *args, True)
        else:
            res = executor.submit(diagram_chain, base, param, run_order.tolist(), None, *args,
                                  True).result()
    if mode == "down":
        res = res[::-1]
    S = np.array([r["samples"] for r in res], dtype=float)
    return BifurcationDiagram(
        base_params=base_params, param=param, mode=mode, values=_frozen(vals),
        samples=_frozen(S), rms_displacement=_frozen([r["rms_displacement"] for r in res]),
        slips_per_period=_frozen([r["slips_per_period"] for r in res]),
        period=_frozen([r["period"] for r in res], int),
        final_states=_frozen([r["z_end"] for r in res]), periods=n, window=nw,
        max_period=kmax)
