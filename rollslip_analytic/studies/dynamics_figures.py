"""Figures of the dynamics tools: a periodic orbit in the phase plane, and the
convergence of a Lyapunov spectrum.

matplotlib is optional (``pip install rollslip_analytic[figures]``): imported where
it is used (:func:`~rollslip_analytic.studies.figures.require_matplotlib`), through its
object-oriented API on an Agg canvas (no ``pyplot`` state).
"""

from __future__ import annotations

import math

import numpy as np

from ..dynamics import LyapunovResult, PeriodicOrbit
from ..model.regimes import REGIME_BY_CODE
from .figures import require_matplotlib

__all__ = ["REGIME_COLOURS", "orbit_curves", "plot_orbit", "plot_lyapunov"]

#: Colour of each regime in the phase-plane figure.
REGIME_COLOURS = {"roll": "C0", "slip+": "C3", "slip-": "C2"}
#: Samples per forcing period along the orbit (each segment gets at least 8): enough
#: for a smooth curve at print size.
_SAMPLES_PER_PERIOD = 400


def orbit_curves(orbit: PeriodicOrbit) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """The orbit in the phase plane, one piece per segment.

    Parameters
    ----------
    orbit : PeriodicOrbit

    Returns
    -------
    list of (regime, x - L, x')
        One entry per segment of ``orbit.solution`` in time order; the regime is
        ``"roll"``, ``"slip+"`` or ``"slip-"``, the arrays the samples [m], [m/s].
    """
    sol = orbit.solution
    tab = sol.table
    L, T = orbit.params.L, orbit.params.period
    out = []
    for ts, te, code in zip(tab.t_start.tolist(), tab.t_end.tolist(), tab.regime.tolist()):
        n = max(8, int(math.ceil(_SAMPLES_PER_PERIOD * (te - ts) / T)))
        t = np.linspace(ts, te, n)
        y = sol(t)              # x and x' are continuous at every switch (no jumps)
        out.append((REGIME_BY_CODE[int(code)].value, y[0] - L, y[1]))
    return out


def plot_orbit(orbit: PeriodicOrbit, png_path: str, title: str = "") -> str:
    """The orbit's phase plane ``x - L`` against ``x'`` over one orbit period, every
    segment coloured by its regime, the section points marked; saved as PNG.

    Parameters
    ----------
    orbit : PeriodicOrbit
    png_path : str
    title : str
        Default: the parameters, the period and the largest multiplier.

    Returns
    -------
    str
        ``png_path``.

    Raises
    ------
    ImportError
        When matplotlib is not installed.
    """
    Figure, Canvas = require_matplotlib()
    fig = Figure(figsize=(6.4, 5.2), dpi=110)
    Canvas(fig)
    ax = fig.subplots()
    seen = set()
    for regime, dx, v in orbit_curves(orbit):
        ax.plot(dx, v, color=REGIME_COLOURS.get(regime, "k"), lw=1.2,
                label=None if regime in seen else regime)
        seen.add(regime)
    pts = np.asarray(orbit.points)
    ax.plot(pts[:, 0] - orbit.params.L, pts[:, 1], "ko", ms=4, label="section points")
    ax.set_xlabel("x - L [m]")
    ax.set_ylabel("x' [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if not title:
        p = orbit.params
        top = float(np.max(np.abs(orbit.multipliers))) if len(orbit.multipliers) else 0.0
        title = (f"omega={p.omega:g}, mu_s={p.mu_s:g}: period {orbit.periods}, "
                 f"{'stable' if orbit.stable else 'unstable'}, max |mu| = {top:.4g}")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path)
    return png_path


def plot_lyapunov(result: LyapunovResult, png_path: str, title: str = "") -> str:
    """The running estimate of every finite exponent against the measured periods
    (logarithmic), with the final value's ``stderr`` band: the largest alone above (its
    own scale), all finite ones below; saved as PNG.

    Parameters
    ----------
    result : LyapunovResult
    png_path : str
    title : str
        Default: the parameters and the largest exponent with its ``stderr``.

    Returns
    -------
    str
        ``png_path``.

    Raises
    ------
    ImportError
        When matplotlib is not installed.
    """
    Figure, Canvas = require_matplotlib()
    fig = Figure(figsize=(7.0, 6.4), dpi=110)
    Canvas(fig)
    top, ax = fig.subplots(2, 1, sharex=True)
    n = np.arange(1, result.running.shape[0] + 1)
    final = result.running[-1]
    finite = [c for c in range(final.size) if np.isfinite(final[c])]
    for col in sorted(finite, key=lambda c: -final[c]):
        run = result.running[:, col]
        i = int(np.argmin(np.abs(result.exponents - run[-1])))    # its place in the spectrum
        band = (run[-1] - result.stderr[i], run[-1] + result.stderr[i])
        for a in ((top, ax) if i == 0 else (ax,)):
            a.semilogx(n, run, lw=1.0, color=f"C{i}", label=f"exponent {i + 1}")
            a.axhspan(*band, color=f"C{i}", alpha=0.2, lw=0)
    top.set_ylabel("largest [1/s]")
    ax.axhline(0.0, color="k", lw=0.6)
    top.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("measured forcing periods")
    ax.set_ylabel("finite exponents [1/s]")
    for a in (top, ax):
        a.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if not title:
        p = result.params
        title = (f"omega={p.omega:g}, mu_s={p.mu_s:g}: largest {result.largest:.4g} "
                 f"+- {result.stderr[0]:.2g} /s over {result.periods} periods")
    top.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path)
    return png_path
