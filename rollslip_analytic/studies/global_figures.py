"""Figures of the global dynamics tools: bifurcation diagrams, attractor maps and
continued branches of periodic orbits.

matplotlib is optional (``pip install rollslip_analytic[figures]``): imported where it is
used (:func:`~rollslip_analytic.studies.figures.require_matplotlib`), through its
object-oriented API on an Agg canvas (no ``pyplot`` state).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ..dynamics.continuation import Branch
from ..dynamics.orbits import ShootingError
from ..model.errors import SolverError
from .attractor import AttractorMap
from .bifurcation import BifurcationDiagram
from .figures import require_matplotlib
from .metrics import steady_state_metrics

__all__ = ["MODE_STYLES", "EVENT_MARKERS", "branch_rms", "plot_bifurcation",
           "plot_attractor_map", "plot_branches"]

#: Colour and marker of each mode of a bifurcation diagram.
MODE_STYLES = {"rest": ("k", "o"), "up": ("C0", "^"), "down": ("C3", "v")}
#: Marker of each kind of branch event (``end`` is not marked: it is the branch's end).
EVENT_MARKERS = {"fold": "s", "period_doubling": "D", "branch_point": "X", "torus": "P",
                 "grazing": "*"}
_UNITS = {"m": "kg", "R": "m", "k": "N/m", "c": "N s/m", "L": "m", "F": "N",
          "omega": "rad/s", "I": "kg m^2", "g": "m/s^2"}


def _label(name: str) -> str:
    unit = _UNITS.get(name)
    return f"{name} [{unit}]" if unit else name


def _canvas(size: tuple[float, float]) -> Any:
    Figure, Canvas = require_matplotlib()
    fig = Figure(figsize=size, dpi=110)
    Canvas(fig)
    return fig


def branch_rms(branch: Branch) -> np.ndarray:
    """The RMS of ``x - L`` over one orbit period at every point of a branch.

    Parameters
    ----------
    branch : Branch
        From :func:`~rollslip_analytic.dynamics.continuation.continue_orbit`.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(branch),)`` [m]; NaN at a point whose orbit could not be shot again
        from its section point (:meth:`Branch.orbit`).
    """
    out = np.full(len(branch), np.nan)
    for i in range(len(branch)):
        try:
            orbit = branch.orbit(i)
        except (ShootingError, SolverError, ValueError):
            continue
        t0 = float(orbit.t0)
        met = steady_state_metrics(orbit.solution, t0, t0 + orbit.period)
        out[i] = met.rms_displacement
    return out


def plot_bifurcation(diagrams: Sequence[BifurcationDiagram], png_path: str,
                     title: str = "") -> str:
    """The stroboscopic samples of ``x - L`` against the parameter, one colour per mode
    (several diagrams of the same parameter overlaid: up and down show hysteresis), with
    their RMS of ``x - L`` below; saved as PNG.

    Parameters
    ----------
    diagrams : sequence of BifurcationDiagram
        From :func:`~rollslip_analytic.studies.bifurcation.bifurcation_diagram`, all of
        the same ``param``.
    png_path : str
    title : str
        Default: the parameter and the modes.

    Returns
    -------
    str
        ``png_path``.

    Raises
    ------
    ImportError
        When matplotlib is not installed.
    ValueError
        For an empty ``diagrams`` or diagrams of different parameters.
    """
    if not diagrams or len({d.param for d in diagrams}) != 1:
        raise ValueError("diagrams must be one or more diagrams of the same parameter")
    fig = _canvas((7.2, 6.4))
    top, bot = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": (2, 1)})
    for d in diagrams:
        colour, marker = MODE_STYLES.get(d.mode, ("C2", "."))
        L = d.base_params.L if d.param != "L" else d.values[:, None]
        dx = d.samples[:, :, 0] - L
        xs = np.repeat(d.values[:, None], dx.shape[1], axis=1)
        top.plot(xs.ravel(), dx.ravel(), linestyle="none", marker=marker, ms=1.6,
                 color=colour, alpha=0.6, label=f"{d.mode}")
        bot.plot(d.values, d.rms_displacement, marker=marker, ms=3, lw=0.8, color=colour,
                 label=d.mode)
    top.set_ylabel("x - L at t = n T [m]")
    bot.set_ylabel("RMS of x - L [m]")
    bot.set_xlabel(_label(diagrams[0].param))
    for a in (top, bot):
        a.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="best", markerscale=3)
    if not title:
        p, d0 = diagrams[0].base_params, diagrams[0]
        fixed = ", ".join(f"{n}={getattr(p, n):g}" for n in ("omega", "mu_s")
                          if n != d0.param)
        title = (f"bifurcation diagram in {d0.param} ({fixed}): last {d0.samples.shape[1]} "
                 f"of {d0.periods} periods, modes {', '.join(d.mode for d in diagrams)}")
    top.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path)
    return png_path


def _edges(v: np.ndarray) -> np.ndarray:
    """Cell edges around the (sorted or not) axis values, for ``pcolormesh``."""
    v = np.asarray(v, float)
    if v.size == 1:
        h = 0.5 * max(abs(v[0]), 1.0) * 1e-3
        return np.array([v[0] - h, v[0] + h])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate(([2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]))


def plot_attractor_map(amap: AttractorMap, png_path: str, title: str = "") -> str:
    """Three images of an attractor map over its two axes: the least period (0: none up
    to ``max_period``), the largest Lyapunov exponent (diverging colours, positive red)
    and the slips per period; saved as PNG.

    Parameters
    ----------
    amap : AttractorMap
        From :func:`~rollslip_analytic.studies.attractor.attractor_map`.
    png_path : str
    title : str
        Default: the run lengths.

    Returns
    -------
    str
        ``png_path``.

    Raises
    ------
    ImportError
        When matplotlib is not installed.
    """
    from matplotlib.colors import BoundaryNorm, TwoSlopeNorm
    import matplotlib as mpl
    fig = _canvas((7.4, 8.6))
    axes = fig.subplots(3, 1, sharex=True)
    X, Y = _edges(amap.values[0]), _edges(amap.values[1])
    per = np.asarray(amap.period)
    top = amap.max_period + 1
    levels = [v for v in (1, 2, 3, 5, 9, 17, 33) if v < top] + [top]
    cmap = mpl.colormaps["viridis"].resampled(len(levels) - 1).with_extremes(under="0.85")
    shown = np.where(per == 0, 0.5, per)    # "no period" in grey (below the lowest level)
    im = axes[0].pcolormesh(X, Y, shown, cmap=cmap, norm=BoundaryNorm(levels, cmap.N),
                            shading="flat")
    bar = fig.colorbar(im, ax=axes[0], label="period [T] (grey: none found)", extend="min")
    bar.set_ticks([0.5 * (a + b) for a, b in zip(levels[:-1], levels[1:])])
    bar.set_ticklabels([str(a) if b == a + 1 else f"{a}-{b - 1}"
                        for a, b in zip(levels[:-1], levels[1:])])
    lyap = np.asarray(amap.lyapunov, float)
    finite = lyap[np.isfinite(lyap)]
    span = float(np.max(np.abs(finite))) if finite.size and np.max(np.abs(finite)) > 0 else 1.0
    im = axes[1].pcolormesh(X, Y, lyap, cmap="RdBu_r",
                            norm=TwoSlopeNorm(0.0, -span, span), shading="flat")
    fig.colorbar(im, ax=axes[1], label="largest Lyapunov exponent [1/s]")
    im = axes[2].pcolormesh(X, Y, np.asarray(amap.slips_per_period, float), cmap="magma_r",
                            shading="flat")
    fig.colorbar(im, ax=axes[2], label="slips per period")
    for a, name in zip(axes, ("period", "largest exponent", "slips per period")):
        a.set_ylabel(_label(amap.names[1]))
        a.set_title(name, fontsize=9)
    axes[-1].set_xlabel(_label(amap.names[0]))
    if not title:
        title = (f"attractor map: {amap.transient_periods} periods of transient from rest, "
                 f"{amap.periods} measured")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path)
    return png_path


def plot_branches(branches: Sequence[Branch], png_path: str, *,
                  rms: Sequence[np.ndarray] | None = None,
                  diagrams: Sequence[BifurcationDiagram] = (), title: str = "",
                  xlim: tuple[float, float] | None = None) -> str:
    """Branches of periodic orbits, RMS of ``x - L`` against the parameter: stable
    solid, unstable dashed, events marked; optionally over the RMS response curves of
    bifurcation diagrams of the same parameter; saved as PNG.

    Parameters
    ----------
    branches : sequence of Branch
        From :func:`~rollslip_analytic.dynamics.continuation.continue_orbit`, all in the
        same parameter.
    png_path : str
    rms : sequence of numpy.ndarray, optional
        :func:`branch_rms` of each branch (computed here when not given).
    diagrams : sequence of BifurcationDiagram
        Drawn first, as markers, one colour per mode.
    title : str
        Default: the parameter and the events.
    xlim : (float, float), optional
        The parameter range shown (the RMS axis fitted to what is in it); default all.

    Returns
    -------
    str
        ``png_path``.

    Raises
    ------
    ImportError
        When matplotlib is not installed.
    ValueError
        For no branches and no diagrams, or ``rms`` of the wrong length.
    """
    if not branches and not diagrams:
        raise ValueError("nothing to plot: give branches or diagrams")
    amps = [branch_rms(b) for b in branches] if rms is None else list(rms)
    if len(amps) != len(branches) or any(len(a) != len(b) for a, b in zip(amps, branches)):
        raise ValueError("rms must hold one array per branch, one value per branch point")
    fig = _canvas((7.2, 4.8))
    ax = fig.subplots()
    for d in diagrams:
        colour, marker = MODE_STYLES.get(d.mode, ("C2", "."))
        ax.plot(d.values, d.rms_displacement, linestyle="none", marker=marker, ms=3.5,
                color=colour, alpha=0.7, label=f"sweep {d.mode}")
    labelled: set = set()
    for n, (b, a) in enumerate(zip(branches, amps)):
        colour = f"C{(n + 4) % 10}"
        v = np.asarray(b.values)
        for i in range(len(v) - 1):
            if b.pieces[i] != b.pieces[i + 1]:
                continue
            stable = bool(b.stable[i] and b.stable[i + 1])
            key = (n, stable)
            ax.plot(v[i:i + 2], a[i:i + 2], color=colour, lw=1.8 if stable else 1.2,
                    linestyle="-" if stable else "--",
                    label=(f"branch {n + 1} {'stable' if stable else 'unstable'}"
                           if key not in labelled else None))
            labelled.add(key)
        for value, kind in b.events:
            if kind not in EVENT_MARKERS:
                continue
            y = _at(v, a, value)
            ax.plot([value], [y], marker=EVENT_MARKERS[kind], ms=8, color="k",
                    linestyle="none", mfc="none" if kind == "grazing" else "k",
                    label=kind if ("ev", kind) not in labelled else None)
            labelled.add(("ev", kind))
    name = branches[0].param if branches else diagrams[0].param
    if xlim is not None:
        ax.set_xlim(*xlim)
        ys = [a[(b.values >= xlim[0]) & (b.values <= xlim[1])] for b, a in zip(branches, amps)]
        ys += [d.rms_displacement[(d.values >= xlim[0]) & (d.values <= xlim[1])]
               for d in diagrams]
        yy = np.concatenate([np.asarray(v, float) for v in ys]) if ys else np.array([])
        yy = yy[np.isfinite(yy)]
        if yy.size:
            pad = 0.05 * (yy.max() - yy.min() or 1.0)
            ax.set_ylim(yy.min() - pad, yy.max() + pad)
    ax.set_xlabel(_label(name))
    ax.set_ylabel("RMS of x - L [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if not title:
        evs = [f"{k} {v:.6g}" for b in branches for v, k in b.events if k != "end"]
        title = f"branches in {name}" + (f": {', '.join(evs[:4])}" if evs else "")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path)
    return png_path


def _at(v: np.ndarray, a: np.ndarray, value: float) -> float:
    """``a`` at the parameter ``value``: interpolated on a monotone branch, else the
    nearest point's (a branch through a fold)."""
    d = np.diff(v)
    if np.all(d > 0):
        return float(np.interp(value, v, a))
    if np.all(d < 0):
        return float(np.interp(value, v[::-1], a[::-1]))
    return float(a[int(np.argmin(np.abs(v - value)))])
