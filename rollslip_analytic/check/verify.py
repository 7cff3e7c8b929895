"""The property suite, run through hypothesis outside pytest (``rollslip verify``).

The properties and strategies are those of :mod:`rollslip_analytic.check.properties`
(the pytest suite runs the very same functions).  The method under test is handed
in (``method=``: a :class:`~rollslip_analytic.check.properties.Method` or a
``solve`` callable such as ``rollslip_analytic.solve``); this module never imports
it.  :func:`verify` runs each selected
property on ``examples`` hypothesis examples (random, reproducible from ``seed``),
within an optional wall-clock budget, shows progress (tqdm if installed, else a
plain status line on stderr) and returns a :class:`VerifyReport`: examples tried
and the worst error seen per property, and for a failure the shrunk
counterexample as a ready-to-run ``solve(...)`` call.

The command line (``rollslip verify``) lives in :mod:`rollslip_analytic.cli.verify`.
Without hypothesis installed, :func:`verify` raises
:class:`~rollslip_analytic.check.properties.HypothesisMissing` (an ``ImportError``)
naming the package and the extra to install.
"""

from __future__ import annotations

import sys
import time
import warnings
from dataclasses import asdict, dataclass, field
from typing import Any, Callable, Sequence

from ..solution import Solution
from .properties import PROPERTIES, Case, Method, PropertyFailure, as_method
from .properties.registry import properties_for
from .properties.strategies import HypothesisMissing, require_hypothesis

__all__ = ["PropertyStats", "VerifyReport", "verify", "run_property", "HypothesisMissing"]

#: Extra wall time allowed for shrinking once a failure is found [s].
SHRINK_ALLOWANCE = 120.0


class _BudgetExhausted(BaseException):
    """Raised inside a hypothesis test to stop it at the time budget (a
    BaseException, so hypothesis does not treat it as a test failure)."""


@dataclass
class PropertyStats:
    """What happened to one property.

    Attributes
    ----------
    name : str
    examples : int
        Examples tried before the run ended (shrinking calls not counted).
    requested : int
        Examples asked for.
    worst_error : float
        Worst error (the property's relative error) over the passing examples.
    tol : float
        The property's tolerance for that error.
    worst_case : str
        The label of the example with the worst error.
    worst_call : str
        Ready-to-run Python reproducing the example with the worst error.
    failure : str or None
        The failure message of the (shrunk) counterexample.
    counterexample : str or None
        Ready-to-run Python reproducing the counterexample.
    shrunk : bool
        Whether hypothesis finished shrinking the counterexample.
    budget_exhausted : bool
        The time budget ended the run before ``requested`` examples.
    elapsed : float
        Wall time [s].
    notes : dict
        Summed counters of the property (segments compared, ties, ...).
    maxima : dict
        Worst secondary errors of the property (e.g. ``end_state`` of
        ``exact_events``).
    """

    name: str
    examples: int = 0
    requested: int = 0
    worst_error: float = 0.0
    tol: float = float("nan")
    worst_case: str = ""
    worst_call: str = ""
    failure: str | None = None
    counterexample: str | None = None
    shrunk: bool = False
    budget_exhausted: bool = False
    elapsed: float = 0.0
    notes: dict = field(default_factory=dict)
    maxima: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when the property held on every example tried."""
        return self.failure is None


@dataclass
class VerifyReport:
    """Result of :func:`verify`: one :class:`PropertyStats` per property."""

    properties: dict
    seed: int
    examples: int
    time_budget: float | None
    elapsed: float = 0.0
    loading: bool = False

    @property
    def ok(self) -> bool:
        """True when no property failed."""
        return all(s.ok for s in self.properties.values())

    @property
    def exit_code(self) -> int:
        """0 when every property held, 1 otherwise."""
        return 0 if self.ok else 1

    def to_dict(self) -> dict:
        """The report as plain data (for JSON)."""
        return {"seed": self.seed, "examples": self.examples, "time_budget": self.time_budget,
                "elapsed": self.elapsed, "ok": self.ok, "loading": self.loading,
                "properties": {k: asdict(v) for k, v in self.properties.items()}}

    def format(self) -> str:
        """A plain-text report."""
        lines = [f"rollslip verify: seed {self.seed}, {self.examples} examples per property"
                 + (f", budget {self.time_budget:g} s" if self.time_budget else "")
                 + (", loading strategies" if self.loading else "")
                 + f", {self.elapsed:.1f} s",
                 "",
                 f"{'property':<22} {'examples':>9} {'worst error':>12} {'tolerance':>10} "
                 f"{'time [s]':>9}  status"]
        for s in self.properties.values():
            status = "ok" if s.ok else "FAILED"
            if s.ok and s.budget_exhausted:
                status = "ok (budget)"
            lines.append(f"{s.name:<22} {s.examples:>9d} {s.worst_error:>12.3e} {s.tol:>10.0e} "
                         f"{s.elapsed:>9.1f}  {status}")
        notes = [(s.name, s.notes, s.maxima) for s in self.properties.values()
                 if s.notes or s.maxima]
        if notes:
            lines += ["", "counters (summed) and secondary worst errors:"]
            for name, n, mx in notes:
                items = [f"{k}={v}" for k, v in sorted(n.items())]
                items += [f"worst {k}={v:.3e}" for k, v in sorted(mx.items())]
                lines.append(f"  {name}: " + ", ".join(items))
        for s in self.properties.values():
            if s.ok:
                continue
            lines += ["", f"FAILED {s.name}" + ("" if s.shrunk else " (shrinking cut short)"),
                      f"  {s.failure}", "  counterexample:"]
            lines += ["    " + ln for ln in (s.counterexample or "").splitlines()]
        lines += ["", "all properties held" if self.ok else "FAILURES: see above"]
        return "\n".join(lines)


def _repro(name: str, case: Case, loading: bool = False) -> str:
    call = case.solve_call()
    family = "LOADING_PROPERTIES" if loading else "PROPERTIES"
    return (call + "\n"
            "# re-check the property:\n"
            f"from rollslip_analytic.check.properties.registry import {family}\n"
            "from rollslip_analytic.check.properties import Case, Method\n"
            f"{family}[{name!r}].check(Case(sol.params, sol.t_end, "
            f"{None if case.y0 is None else tuple(case.y0)!r}, sol.t0), Method(solve))")


def run_property(name: str, examples: int, seed: int, time_budget: float | None = None,
                 on_example: Callable[[str, PropertyStats], None] | None = None, *,
                 method: Method | Callable[..., Solution], loading: bool = False,
                 extra_time: Callable[[], float] | None = None) -> PropertyStats:
    """Run one property through hypothesis.

    Parameters
    ----------
    name : str
        A key of :data:`rollslip_analytic.check.properties.PROPERTIES`.
    examples : int
        ``max_examples`` of the hypothesis run.
    seed : int
        Hypothesis seed (the run is reproducible for a given seed and budget).
    time_budget : float or None
        Wall-clock budget [s]; when it runs out no new example is started (a
        shrink already under way gets ``SHRINK_ALLOWANCE`` more seconds).
    on_example : callable, optional
        ``on_example(name, stats)`` after every example (progress display).
    method : Method or callable
        The solver under test (keyword only).
    loading : bool
        Draw the examples from the loading strategies
        (:data:`~rollslip_analytic.check.properties.registry.LOADING_PROPERTIES`:
        shear harmonics, a preload, a varying normal load; keyword only).
    extra_time : callable, optional
        ``extra_time()`` gives the seconds granted on top of ``time_budget`` since
        the start; it is asked when the budget has run out, before the run is
        stopped (keyword only; :func:`verify` passes it to a property running
        beside others, so that time one of them leaves goes to the rest).

    Returns
    -------
    PropertyStats

    Raises
    ------
    HypothesisMissing
        Without hypothesis.
    """
    require_hypothesis()
    method = as_method(method)
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import seed as hseed

    prop = properties_for(loading)[name]
    stats = PropertyStats(name=name, requested=int(examples), tol=prop.tol)
    start = time.monotonic()
    deadline = None if time_budget is None else start + float(time_budget)
    state: dict[str, Any] = {"failing": None, "failed": False, "message": None}

    def out_of_time(allowance: float) -> bool:
        nonlocal deadline
        now = time.monotonic()
        if deadline is None or now <= deadline + allowance:
            return False
        if extra_time is not None:
            deadline = start + float(time_budget or 0.0) + max(float(extra_time()), 0.0)
        return now > deadline + allowance

    @hseed(int(seed))
    @settings(max_examples=int(examples), deadline=None, database=None, derandomize=False,
              print_blob=False, report_multiple_bugs=False,
              phases=(Phase.explicit, Phase.generate, Phase.target, Phase.shrink),
              suppress_health_check=list(HealthCheck))
    @given(prop.strategy())
    def test(case: Case) -> None:
        if out_of_time(SHRINK_ALLOWANCE if state["failed"] else 0.0):
            raise _BudgetExhausted()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                out = prop.check(case, method)
        except Exception as exc:
            state["failing"] = case
            state["message"] = str(exc) if isinstance(exc, PropertyFailure) else \
                f"{type(exc).__name__}: {exc}"
            state["failed"] = True
            raise
        if not state["failed"]:
            stats.examples += 1
            if out.error > stats.worst_error or stats.examples == 1:
                stats.worst_error = float(out.error)
                stats.worst_case = case.label
                stats.worst_call = case.solve_call()
            for k, v in out.notes.items():
                stats.notes[k] = stats.notes.get(k, 0) + v
            for k, v in out.maxima.items():
                stats.maxima[k] = max(stats.maxima.get(k, 0.0), float(v))
            if on_example is not None:
                on_example(name, stats)

    try:
        test()
    except _BudgetExhausted:
        stats.budget_exhausted = not state["failed"]
    except Exception:  # noqa: BLE001 - hypothesis re-raises the shrunk failure
        stats.shrunk = True
    if state["failed"]:
        stats.failure = state["message"]
        stats.counterexample = _repro(name, state["failing"], loading)
        stats.examples += 1
    stats.elapsed = time.monotonic() - start
    return stats


# ---------------------------------------------------------------------------- progress
class _Progress:
    def __init__(self, total: int, enabled: bool) -> None:
        self.enabled = enabled
        self.bar: Any = None
        self.count = 0
        self.total = total
        self._last = 0.0
        if not enabled:
            return
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        if tqdm is not None:
            self.bar = tqdm(total=total, unit="ex", dynamic_ncols=True, file=sys.stderr)

    def update(self, name: str, n: int, worst: float, tol: float) -> None:
        if not self.enabled:
            return
        self.count += n
        if self.bar is not None:
            self.bar.set_description(name, refresh=False)
            self.bar.set_postfix_str(f"worst {worst:.2e}/{tol:.0e}", refresh=False)
            self.bar.update(n)
            return
        now = time.monotonic()
        if now - self._last >= 0.5:
            self._last = now
            print(f"\r{name:<22} {self.count}/{self.total} examples, worst {worst:.2e} "
                  f"(tol {tol:.0e})   ", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.close()
        else:
            print(file=sys.stderr)


def _worker(args: tuple[str, int, int, float | None, Method, bool, Any]) -> PropertyStats:
    name, examples, seed, budget, method, loading, granted = args
    extra = None if granted is None else (lambda: granted.get(name, 0.0))
    return run_property(name, examples, seed, budget, method=method, loading=loading,
                        extra_time=extra)


def _regrant(stops: dict[str, float], now: float, deadline: float, unfinished: int,
             workers: int) -> dict[str, float]:
    """The stop times of the running properties once one of them has finished: each
    is moved to ``now`` plus the fair share of the time left (``left x workers /
    unfinished``, the properties running or waiting counted, at most ``left``) when
    that is later than the stop time it has; never earlier."""
    left = max(deadline - now, 0.0)
    fair = now + min(left, left * workers / max(unfinished, 1))
    return {name: max(stop, fair) for name, stop in stops.items()}


def verify(examples: int = 100, seed: int = 0, time_budget: float | None = None,
           properties: Sequence[str] | None = None, progress: bool = True, jobs: int = 1, *,
           method: Method | Callable[..., Solution], loading: bool = False) -> VerifyReport:
    """Run the property suite through hypothesis.

    Parameters
    ----------
    examples : int
        Examples per property.
    seed : int
        Hypothesis seed: the same seed (and an unexhausted budget) tries the same
        examples.
    time_budget : float or None
        Total wall-clock budget [s].  Properties run one after the other (or
        ``jobs`` at a time); each is given the remaining budget divided by the
        number of properties still to run (times ``jobs``) when it starts, and with
        ``jobs > 1`` the properties still running are given more when one finishes
        (their share of what is then left, if later than their stop time), so time
        left over by a fast property goes to the others, whichever order they run
        in.  ``None``: no limit.
    properties : sequence of str or None
        Names (keys of :data:`~rollslip_analytic.check.properties.PROPERTIES`);
        ``None`` means all.
    progress : bool
        Show a progress bar (tqdm if installed, else a status line on stderr).
    jobs : int
        Properties run in parallel processes (``1``: in this process).
    method : Method or callable
        The solver under test, e.g. ``rollslip_analytic.solve`` (keyword only;
        picklable for ``jobs > 1``).
    loading : bool
        Run the properties on the loading strategies (shear harmonics, a preload, a
        varying normal load; :mod:`~rollslip_analytic.check.properties.loading`)
        instead of the single-harmonic ones (keyword only; off by default: it needs
        a method that solves such loadings).

    Returns
    -------
    VerifyReport

    Raises
    ------
    ValueError
        For an unknown property name or non-positive ``examples``/``jobs``/``time_budget``.
    TypeError
        When ``method`` is not a Method or a callable.
    HypothesisMissing
        Without hypothesis (an ``ImportError`` that says what to install).
    """
    method = as_method(method)
    names = list(PROPERTIES) if properties is None else list(properties)
    unknown = [n for n in names if n not in PROPERTIES]
    if unknown:
        raise ValueError(f"unknown properties {unknown}; known: {list(PROPERTIES)}")
    if int(examples) < 1:
        raise ValueError(f"examples must be >= 1, got {examples!r}")
    if int(jobs) < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs!r}")
    if time_budget is not None and not (float(time_budget) > 0):
        raise ValueError(f"time_budget must be positive, got {time_budget!r}")
    require_hypothesis()
    t_start = time.monotonic()
    deadline = None if time_budget is None else t_start + float(time_budget)
    bar = _Progress(len(names) * int(examples), progress)
    results: dict[str, PropertyStats] = {}

    def share(remaining_props: int, workers: int) -> float | None:
        if deadline is None:
            return None
        left = max(deadline - time.monotonic(), 0.0)
        return max(min(left, left * workers / max(remaining_props, 1)), 1e-3)

    if int(jobs) == 1:
        seen: dict[str, int] = {}

        def on_example(name: str, st: PropertyStats) -> None:
            n = st.examples - seen.get(name, 0)
            seen[name] = st.examples
            bar.update(name, n, st.worst_error, st.tol)

        for i, name in enumerate(names):
            results[name] = run_property(name, examples, seed, share(len(names) - i, 1), on_example,
                                         method=method, loading=loading)
            done = results[name].examples - seen.get(name, 0)
            if done > 0:
                bar.update(name, done, results[name].worst_error, results[name].tol)
    else:
        from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
        from contextlib import ExitStack
        from multiprocessing import Manager
        pending = list(names)
        running: dict[Future[PropertyStats], str] = {}
        first_stop: dict[str, float] = {}  # start + share, this process's clock
        stops: dict[str, float] = {}       # the running properties' stop times
        with ExitStack() as stack:
            ex = stack.enter_context(ProcessPoolExecutor(max_workers=int(jobs)))
            # seconds granted to each running property on top of its share
            granted = None if deadline is None else stack.enter_context(Manager()).dict()
            while pending or running:
                if granted is not None and deadline is not None and stops:
                    stops = _regrant(stops, time.monotonic(), deadline,
                                     len(pending) + len(running), int(jobs))
                    for name, stop in stops.items():
                        granted[name] = stop - first_stop[name]
                while pending and len(running) < int(jobs):
                    name = pending.pop(0)
                    budget = share(len(pending) + len(running) + 1, int(jobs))
                    if budget is not None:
                        first_stop[name] = stops[name] = time.monotonic() + budget
                    running[ex.submit(_worker, (name, examples, seed, budget, method,
                                                loading, granted))] = name
                finished, _ = wait(list(running), return_when=FIRST_COMPLETED)
                for fut in finished:
                    name = running.pop(fut)
                    stops.pop(name, None)
                    results[name] = fut.result()
                    bar.update(name, results[name].examples, results[name].worst_error,
                               results[name].tol)
        results = {n: results[n] for n in names}
    bar.close()
    return VerifyReport(results, int(seed), int(examples), time_budget,
                        time.monotonic() - t_start, bool(loading))
