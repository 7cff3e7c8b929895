"""Benchmark: the exact solver against scipy's ODE integrators.

``rollslip bench`` (or ``python benchmarks/bench_vs_ode.py``; the command line
is :mod:`rollslip_analytic.cli.bench`) runs the exact piecewise solver
(:func:`rollslip_analytic.solve`) and the library's independent numerical
solver (:func:`rollslip_analytic.check.numeric.solve_ode`, one ``solve_ivp``
call per regime with terminal events and the same switching rules,
``docs/model.md`` section 6) on the same scenarios, and reports, side by side:

* wall time (best of several repeats) and CPU time, time per segment;
* the error of the final state against the reference;
* the error of every event (switch) time, max and median over matched events;
* missed and spurious switches;
* for the sensitive scenarios, per-segment errors and steady-state statistics;
* how the wall time scales with the horizon (10 to 10,000 periods);
* the configurations that failed, and why.

Output: a table on stdout, ``bench_vs_ode.json`` and ``bench_vs_ode.md``
(markdown tables) in the output folder, and ``work_precision.png`` when
matplotlib is installed; each states the commit and the command that produced
it.

Two thesis cases are *sensitive*: ``omega = 0.815, mu_s = 0.01`` amplifies
perturbations several-fold per slip for the whole run, and ``omega = 0.83,
mu_s = 0.004`` does so (about 5x per slip cycle) during its roll-slip
transient, whose slip onsets near ``t = 520 s`` are nearly tangent to the
threshold.  In both, no two double-precision runs agree on the regime sequence
after some point.  There each ODE configuration is judged (1) segment by
segment, started from every exact segment's start state; (2) by the number of
leading switches on which the full runs agree before they diverge; and (3) by
the RMS of ``x - L`` over the last 400 periods (the last 40 % of the horizon in
the small run) against the exact run's.  With ``segmentwise_all`` (the default
of the full run) every scenario is also judged segment by segment, which
separates switches an ODE run misses *locally* (event detection) from switches
that differ because the run has drifted onto a different trajectory.

Modules
-------
:mod:`~rollslip_analytic.bench.config`
    Scenarios and ODE configurations.
:mod:`~rollslip_analytic.bench.compare`
    Error measures, switch matching, segment-wise comparisons.
:mod:`~rollslip_analytic.bench.reference`
    The reference and its high-precision confirmation.
:mod:`~rollslip_analytic.bench.provenance`
    Timing, machine, commit and command; the output-folder rule.
:mod:`~rollslip_analytic.bench.run`
    :func:`run_benchmark`.
:mod:`~rollslip_analytic.bench.report`, :mod:`~rollslip_analytic.bench.plot`
    Tables, markdown and the work-precision plot.
:mod:`~rollslip_analytic.bench.plain`, :mod:`~rollslip_analytic.bench.plain_run`
    The second benchmark (``python benchmarks/plain_ivp.py``): the exact solver
    against the plain ``solve_ivp`` loop a user would write
    (:mod:`rollslip_analytic.check.plain_ivp`: terminal events, restart at each
    event, no grazing scan, no tie band), on the thesis cases; its switch
    counting and its report (``benchmarks/results/plain_ivp``).
"""

from .compare import compare_switches, match_switches, switch_list
from .config import SCENARIOS, Config, Scenario, full_configs, mini_configs, small_configs
from .plot import plot_work_precision
from .report import format_markdown, format_tables
from .run import run_benchmark

__all__ = ["run_benchmark", "match_switches", "compare_switches", "switch_list",
           "format_tables", "format_markdown", "plot_work_precision", "Scenario", "Config",
           "SCENARIOS", "full_configs", "small_configs", "mini_configs"]
