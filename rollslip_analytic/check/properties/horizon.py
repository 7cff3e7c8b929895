"""The horizon rule: how far two runs of a sensitive motion can be compared.

Roll-slip motion can be sensitive: perturbations grow several-fold per slip, so
two correct solvers (or one solver and a transformed copy of the problem) part
ways after a while.  Comparisons of whole runs therefore only cover the
*reproducible prefix* (:func:`reproducible_prefix`): the segments over which the
method under test, started from states perturbed by ``PERTURBATIONS = (1e-9,
1e-12)`` (relative to the state scales), keeps the same regime sequence and an
amplification of either perturbation of at most ``AMP_MAX = 100``.  Inside the
prefix the other solver's errors (``<~ 1e-11``) stay below ``1e-9``, well inside
the tolerances.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from ...solution import EndReason, Solution
from . import tolerances as _tol
from .cases import Case, Method, as_method
from .measures import shift_state, sol_scales, state_err, time_err
from .outcomes import Outcome
from .referee import Frame, compare_runs

__all__ = ["perturbed_y0", "reproducible_prefix", "compare_over_prefix"]


def perturbed_y0(case: Case, sol: Solution, delta: float) -> tuple[float, float, float, float]:
    """The initial state moved by ``delta`` (relative to the state scales) in ``x``
    and ``x'``, keeping the contact velocity ``vc0`` (so the initial regime is kept).

    Parameters
    ----------
    case : Case
    sol : Solution
        The run of ``case`` (for its start state and scales).
    delta : float

    Returns
    -------
    tuple of 4 floats
    """
    y = np.array(sol.segments[0].y_start, dtype=float)
    S = sol_scales(sol)
    p = case.params
    dx, dv = delta * S[0], -0.6 * delta * S[1]
    return (y[0] + dx, y[1] + dv, y[2], y[3] + dv / p.R)


def reproducible_prefix(case: Case, method: Method | Callable[..., Solution],
                        sol: Solution | None = None, deltas: Sequence[float] | None = None,
                        amp_max: float | None = None) -> tuple[int, list[float]]:
    """Number of leading segments of the run over which the motion is reproducible.

    The method is run again from the initial state moved by each ``delta``
    (:func:`perturbed_y0`).  Segment ``i`` is in the prefix if every segment up to
    it has the same regime in all runs and the difference at its end (state over
    the run's scales, switch time over ``max(|t|, T_c)``) is at most
    ``amp_max * delta`` for every ``delta``.

    Parameters
    ----------
    case : Case
    method : Method or callable
        The solver under test.
    sol : Solution, optional
        ``method``'s run of ``case`` (solved here if not given).
    deltas : sequence of float, optional
        Default :data:`~.tolerances.PERTURBATIONS`.
    amp_max : float, optional
        Default :data:`~.tolerances.AMP_MAX`.

    Returns
    -------
    n : int
        Length of the prefix (0..n_segments); 0 when a perturbed run fails.
    amp : list of float
        Largest amplification of the perturbations at the end of each segment of
        the prefix.
    """
    method = as_method(method)
    deltas = _tol.PERTURBATIONS if deltas is None else deltas
    amp_max = _tol.AMP_MAX if amp_max is None else amp_max
    if sol is None:
        sol = method.run(case)
    p = case.params
    S = sol_scales(sol)
    n = len(sol.segments)
    amps = [0.0] * n
    for delta in deltas:
        try:
            pert = method.run_from(case, perturbed_y0(case, sol, delta))
        except Exception:  # noqa: BLE001 - a failure here is found by the other checks
            return 0, []
        k = 0
        for a, b in zip(sol.segments[:n], pert.segments):
            if a.regime is not b.regime:
                break
            yb = shift_state(p, b.regime, b.t_end, b.y_end, a.t_end)
            err = max(state_err(a.y_end, yb, S, discount=False), time_err(p, a.t_end, b.t_end))
            amp = err / delta
            if amp > amp_max:
                break
            if (a.end_reason is EndReason.T_END) != (b.end_reason is EndReason.T_END):
                break
            amps[k] = max(amps[k], amp)
            k += 1
        n = k
    return n, amps[:n]


def compare_over_prefix(prop: str, case: Case, method: Method,
                        other_run: Callable[[Solution, int], Solution], frame: Frame, tol: float,
                        names: tuple[str, str], with_maxima: bool = False) -> Outcome:
    """Compare the method's run of ``case`` with a second run over its reproducible prefix.

    The method runs ``case``; :func:`reproducible_prefix` gives the ``n`` segments
    that can be compared; ``other_run(sol, n)`` makes the second run, which
    :func:`~.referee.compare_runs` reads through ``frame`` and compares segment by
    segment (switch times and end states to ``tol``).  With an empty prefix nothing
    is compared and the error is 0.

    Parameters
    ----------
    prop : str
        The property's name (for failure messages).
    case : Case
    method : Method
        The solver under test.
    other_run : callable
        ``other_run(sol, n) -> Solution``: the run to compare with, from the method's
        run ``sol`` of ``case`` and the prefix length ``n >= 1``.
    frame : Frame
        How to read the other run in the frame of ``sol``.
    tol : float
        Tolerance of the switch times and of the end states.
    names : (str, str)
        What the two runs are called in messages.
    with_maxima : bool
        Also report the worst time and state errors as :attr:`Outcome.maxima`.

    Returns
    -------
    Outcome
        Error: the larger of the worst time and state errors; notes: the prefix,
        the segments of ``sol``, the segments compared and why the comparison
        stopped early, if it did.

    Raises
    ------
    PropertyFailure
        From :func:`~.referee.compare_runs`, when the runs disagree beyond a tie.
    """
    sol = method.run(case)
    n, _amps = reproducible_prefix(case, method, sol)
    notes = {"prefix": n, "segments": len(sol.segments)}
    if n == 0:
        return Outcome(0.0, tol, notes)
    res = compare_runs(prop, sol, other_run(sol, n), n, frame, tol, tol, names=names)
    notes["compared"] = res["compared"]
    if res["stop"]:
        notes["stop:" + res["stop"].split(" ")[0]] = 1
    maxima = {"time": res["time_error"], "state": res["state_error"]} if with_maxima else {}
    return Outcome(max(res["state_error"], res["time_error"]), tol, notes, maxima)
