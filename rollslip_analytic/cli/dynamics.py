"""``rollslip orbit`` and ``rollslip lyapunov``: periodic orbits with their Floquet
multipliers, and the Lyapunov spectrum, from the exact map and tangent dynamics.

Both take the disk parameters of ``rollslip simulate`` (the thesis's by default) and an
optional ``--figure PATH`` (PNG, needs matplotlib: the ``figures`` extra), checked with
the output path before any work.

Examples
--------
::

    rollslip orbit --omega 0.815 --mu-s 0.004 --figure orbit.png
    rollslip orbit --omega 0.815 --mu-s 0.01 --periods-k 3 --transient 1000
    rollslip lyapunov --omega 0.815 --mu-s 0.01 --periods 20000 --figure lyap.png
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from ..model.params import DiskParams
from ..dynamics import LyapunovResult, PeriodicOrbit, find_periodic_orbit, lyapunov_exponents
from .common import (CommandError, add_param_options, check_output_path, figure_option,
                     finite_float, int_at_least, non_negative_int, params_from_args,
                     positive_int)

__all__ = ["add_orbit_parser", "add_lyapunov_parser", "cmd_orbit", "cmd_lyapunov",
           "orbit_report", "lyapunov_report"]

#: Regimes of the sequence printed in full; a longer one is shortened in the middle.
_SHOW_REGIMES = 24


def _phase(text: str) -> float:
    value = finite_float(text)
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"expected a fraction of the period in [0, 1), "
                                         f"got {text!r}")
    return value


def add_orbit_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``orbit`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_orbit``).
    """
    ap = subparsers.add_parser(
        "orbit", help="a periodic orbit by Newton shooting, with its Floquet multipliers",
        description="Find a periodic orbit of the stroboscopic map by Newton shooting with "
                    "its exact Jacobian, from the end of a transient from rest; print it with "
                    "its Floquet multipliers and stability.")
    add_param_options(ap)
    g = ap.add_argument_group("shooting")
    g.add_argument("--periods-k", type=positive_int, default=1, metavar="K",
                   help="the period sought, in forcing periods (a fixed point of P^K; an orbit "
                        "of a shorter period dividing K is reported with that period; default 1)")
    g.add_argument("--transient", type=non_negative_int, default=200, metavar="N",
                   help="forcing periods from rest before shooting, >= 0 (default 200)")
    g.add_argument("--phase", type=_phase, default=0.0,
                   help="the section t = (n + phase) T, a fraction of the period in [0, 1) "
                        "(default 0)")
    figure_option(ap, "the orbit in the phase plane (x - L, x'), coloured by regime")
    ap.set_defaults(func=cmd_orbit)
    return ap


def add_lyapunov_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``lyapunov`` to ``subparsers``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand's parser (``func=cmd_lyapunov``).
    """
    ap = subparsers.add_parser(
        "lyapunov", help="the Lyapunov spectrum from the exact tangent dynamics",
        description="Lyapunov exponents of the reduced flow (x, x', theta') from the exact "
                    "segment transition and saltation matrices (QR renormalisation once per "
                    "forcing period), with standard errors from batch means.")
    add_param_options(ap)
    g = ap.add_argument_group("run")
    g.add_argument("--periods", type=int_at_least(2), default=2000, metavar="N",
                   help="forcing periods measured, >= 2 (default 2000)")
    g.add_argument("--transient", type=non_negative_int, default=500, metavar="N",
                   help="forcing periods run first (aligning the tangent basis), >= 0 "
                        "(default 500)")
    figure_option(ap, "the running estimates against the measured periods")
    ap.set_defaults(func=cmd_lyapunov)
    return ap


def _before_work(args: argparse.Namespace) -> DiskParams:
    """The parameters and the figure path, checked (and matplotlib found) before any work."""
    check_output_path("--figure", args.figure)
    if args.figure:
        from ..studies.figures import require_matplotlib
        require_matplotlib()
    params = params_from_args(args)
    if not params.omega > 0.0:
        raise CommandError(f"--omega must be > 0 (a forcing period), got {params.omega:g}")
    return params


def _sequence(regimes: tuple[str, ...]) -> str:
    if len(regimes) <= _SHOW_REGIMES:
        return " ".join(regimes)
    half = _SHOW_REGIMES // 2
    return (" ".join(regimes[:half]) + f" ... ({len(regimes) - 2 * half} more) ... "
            + " ".join(regimes[-half:]))


def _complex(mu: complex) -> str:
    mu = complex(mu)
    if mu.imag == 0.0:
        return f"{mu.real:+.10f}"
    return f"{mu.real:+.10f} {'+' if mu.imag >= 0 else '-'} {abs(mu.imag):.10f}i"


def orbit_report(orbit: PeriodicOrbit) -> str:
    """A text report of a periodic orbit.

    Parameters
    ----------
    orbit : PeriodicOrbit

    Returns
    -------
    str
        The section point ``z`` and ``t0``, the period, the multipliers with their
        moduli, stability, slips per period, the regime sequence, the residual and the
        Newton iterations.
    """
    p = orbit.params
    x, v, w = (float(c) for c in orbit.z)
    lines = [
        f"periodic orbit: omega={p.omega:g} mu_s={p.mu_s:g} (period {orbit.periods} T = "
        f"{orbit.period:.9g} s; asked for {orbit.requested_periods}; section phase "
        f"{orbit.phase:g})",
        f"section point: t0={orbit.t0:.12g} s, z = (x={x:.15g} m, x_dot={v:.15g} m/s, "
        f"theta_dot={w:.15g} rad/s), on the {orbit.manifold} manifold",
        "multipliers (non-trivial, largest modulus first):",
    ]
    for mu in orbit.multipliers:
        lines.append(f"  {_complex(mu):>34}   |mu| = {abs(complex(mu)):.12g}")
    if orbit.structural:
        lines.append(f"  (left out as structural: {len(orbit.structural)} exact 0 of the stick)")
    lines += [
        f"stable: {'yes' if orbit.stable else 'no'}; symmetric: "
        f"{'yes' if orbit.symmetric else 'no (a mirror partner exists)'}",
        f"slips per period: {orbit.slips_per_period:g}",
        f"regime sequence ({len(orbit.regime_sequence)} segments): "
        f"{_sequence(orbit.regime_sequence)}",
        f"residual |P^k(z) - z| (scaled): {orbit.residual:.3e}; Newton iterations: "
        f"{orbit.iterations}",
    ]
    return "\n".join(lines)


def cmd_orbit(args: argparse.Namespace) -> int:
    """Run ``rollslip orbit``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_orbit_parser`.

    Returns
    -------
    int
        0.  Faults (bad parameters, an unwritable ``--figure``, a missing matplotlib,
        shooting that does not converge) are raised for the common handler; the first
        three before any work.
    """
    params = _before_work(args)
    wall = time.perf_counter()
    orbit = find_periodic_orbit(params, args.periods_k, transient_periods=args.transient,
                                phase=args.phase)
    wall = time.perf_counter() - wall
    print(orbit_report(orbit))
    print(f"wall time {wall:.3f} s")
    if args.figure:
        from ..studies.dynamics_figures import plot_orbit
        print(f"wrote {plot_orbit(orbit, args.figure)}")
    return 0


def _exponent(value: float, err: float) -> str:
    if math.isinf(value):
        return f"{value:>14}  (a stick collapses this direction exactly)"
    return f"{value:>+14.6e}  +- {err:.2e}"


def lyapunov_report(result: LyapunovResult) -> str:
    """A text report of a Lyapunov spectrum.

    Parameters
    ----------
    result : LyapunovResult

    Returns
    -------
    str
        The exponents with their standard errors [1/s] (and per forcing period), the
        run, the collapsed periods and the segment count.
    """
    p = result.params
    lines = [f"Lyapunov exponents: omega={p.omega:g} mu_s={p.mu_s:g}, {result.periods} periods "
             f"measured after {result.transient_periods} (T = {result.period:.9g} s; stderr "
             f"from {result.batches} batch means)",
             f"{'':>3} {'exponent [1/s]':>14}  {'stderr':>10}   per period (x T)"]
    for i, (e, s) in enumerate(zip(result.exponents, result.stderr)):
        per = "" if math.isinf(e) else f"   {e * result.period:+.6e}"
        lines.append(f"{i + 1:>3} {_exponent(float(e), float(s))}{per}")
    lines += [f"sum of the finite exponents: {result.sum_finite:+.6e} /s",
              f"periods with a stick or a rolling section: {result.collapsed_periods} of "
              f"{result.periods}; {result.n_segments} segments; wall time "
              f"{result.wall_time:.2f} s"]
    return "\n".join(lines)


def cmd_lyapunov(args: argparse.Namespace) -> int:
    """Run ``rollslip lyapunov``.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser of :func:`add_lyapunov_parser`.

    Returns
    -------
    int
        0.  Faults are raised for the common handler, the argument faults before any
        work.
    """
    params = _before_work(args)
    result = lyapunov_exponents(params, periods=args.periods,
                                transient_periods=args.transient)
    if not np.all(np.isfinite(result.exponents) | np.isneginf(result.exponents)):
        raise CommandError("the tangent dynamics overflowed (a non-finite exponent)")
    print(lyapunov_report(result))
    if args.figure:
        from ..studies.dynamics_figures import plot_lyapunov
        print(f"wrote {plot_lyapunov(result, args.figure)}")
    return 0
