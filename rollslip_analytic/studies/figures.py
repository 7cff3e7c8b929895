"""The thesis's Figs. 3-1 to 3-6 as PNG files, with their data as CSV beside them.

matplotlib is optional (``pip install rollslip_analytic[figures]``): imported
inside the plotting functions (an explained :class:`ImportError` without it),
used through its object-oriented API on an Agg canvas (no ``pyplot`` state).

========  ==============================================================  ==================
file      content                                                          data
========  ==============================================================  ==================
fig3_1    rolling time series, omega = 0.83, mu_s = 0.01: theta, vc, x       ``fig3_1.csv``
fig3_2    roll-slip time series, omega = 0.815, mu_s = 0.01                 ``fig3_2.csv``
fig3_3    RMS of ``x - L`` against omega, mu_s = 0.004 ... 0.01 and 10       ``fig3_3.csv``
fig3_4    the same near resonance, with the slip caps                       ``fig3_4.csv``
fig3_5    RMS contact (slip) velocity against omega                         ``fig3_5.csv``
fig3_6    RMS contact power ``P vc`` against omega                          ``fig3_6.csv``
sweep     every metric of every point of the sweep                           ``sweep.csv``
========  ==============================================================  ==================

Provenance: every file states the package version, the commit of the checkout
(``"unknown"`` outside one; "dirty" with the modified tracked files), the command
and the date (UTC): PNGs in their metadata and a footer line, CSVs in a first
``#`` line (skipped by :func:`~rollslip_analytic.studies.points_csv.read_points_csv`;
pandas: ``skiprows=1``), and ``PROVENANCE.md`` lists every file.

Time series cover the retained window, forcing periods 1000 to 1400 of a
1400-period run from rest.  Their CSV columns are ``t, x, x_dot, theta,
theta_dot, vc, P, power, slip_sign``, sampled at ``samples_per_period`` points
per period plus every switching time (both sides) and extra points inside each
slip so that the short ``vc`` excursions are resolved.  The frequency-response
CSVs are wide: ``omega`` and one column per ``mu_s``.
"""

from __future__ import annotations

import csv
import math
import os
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike

from . import provenance as prov_mod
from .outputs import make_output_dir as _make_out_dir
from .result import SweepResult
from .sweep import ExecutorArg, StoreArg, sweep
from .thesis import (THESIS_DISCARD, THESIS_MU_S, THESIS_N_OMEGA, THESIS_OMEGA_RANGE,
                     THESIS_PERIODS)
from ..model.params import DiskParams
from ..solution import Solution

if TYPE_CHECKING:  # matplotlib is optional: imported where it is used
    from matplotlib.figure import Figure

__all__ = ["make_figures", "time_series_data", "plot_time_series", "plot_response",
           "slip_cap", "TIME_SERIES_CASES", "FIGURE_FILES", "require_matplotlib"]

#: (name, omega, mu_s, title) of the two time-series figures.
TIME_SERIES_CASES = (
    ("fig3_1", 0.83, 0.01, "Fig. 3-1: rolling response, omega = 0.83 rad/s, mu_s = 0.01"),
    ("fig3_2", 0.815, 0.01, "Fig. 3-2: roll-slip response, omega = 0.815 rad/s, mu_s = 0.01"),
)

#: What each file of :func:`make_figures` shows (also the PNGs' ``Description``).
FIGURE_FILES = {
    "fig3_1": "thesis Fig. 3-1: rolling time series (theta, vc, x), omega = 0.83 rad/s, "
              "mu_s = 0.01, forcing periods 1000-1400",
    "fig3_2": "thesis Fig. 3-2: roll-slip time series (theta, vc, x), omega = 0.815 rad/s, "
              "mu_s = 0.01, forcing periods 1000-1400, slips shaded",
    "fig3_3": "thesis Fig. 3-3: steady-state RMS of x - L against omega, one curve per mu_s",
    "fig3_4": "thesis Fig. 3-4: the RMS of x - L near the rolling resonance, with the slip caps",
    "fig3_5": "thesis Fig. 3-5: RMS contact (slip) velocity vc against omega",
    "fig3_6": "thesis Fig. 3-6: RMS contact power P vc against omega",
    "sweep": "every metric of every (mu_s, omega) point of the sweep behind Figs. 3-3 to 3-6",
}

_METRIC_LABELS = {
    "rms_displacement": "RMS of x - L [m]",
    "rms_slip_velocity": "RMS contact velocity vc [m/s]",
    "rms_power": "RMS contact power P vc [W]",
}


def require_matplotlib() -> tuple:
    """matplotlib's ``Figure`` and ``FigureCanvasAgg`` classes.

    Returns
    -------
    tuple
        ``(Figure, FigureCanvasAgg)``.

    Raises
    ------
    ImportError
        When matplotlib (the ``figures`` extra) is not installed, with the
        command that installs it.
    """
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:
        raise ImportError(
            "the figures need matplotlib, an optional dependency: "
            "pip install 'rollslip_analytic[figures]' (or pip install matplotlib)") from exc
    return Figure, FigureCanvasAgg


def slip_cap(params: DiskParams, omega: ArrayLike) -> np.ndarray:
    """The slip cap of the RMS of ``x - L``: ``mu_s g (m R^2/I) / omega^2 / sqrt(2)``.

    Parameters
    ----------
    params : DiskParams
    omega : float or array_like
        Forcing frequencies [rad/s].

    Returns
    -------
    ndarray
        The cap [m] at each ``omega``.

    Notes
    -----

    Rolling in harmonic steady state needs the contact force
    ``|P_r| = (I/R^2) omega^2 X`` at amplitude ``X``; rolling is possible only
    while ``|P_r| <= mu_s m g``, so a rolling orbit has
    ``X <= mu_s m g R^2 / (I omega^2)`` and RMS ``X / sqrt(2)``.
    """
    w = np.asarray(omega, dtype=float)
    I = cast(float, params.I)  # DiskParams resolves I=None (a uniform disk) to m R^2 / 2
    return params.mu_s * params.g * (params.m * params.R ** 2 / I) / w ** 2 / math.sqrt(2.0)


def time_series_data(solution: Solution, t_start: float, t_end: float,
                     samples_per_period: int = 40, samples_per_slip: int = 24) -> dict:
    """Sampled state and contact quantities of ``solution`` on ``[t_start, t_end]``.

    Parameters
    ----------
    solution : Solution
    t_start, t_end : float
        The sampled interval [s], inside the solution's span.
    samples_per_period : int
        Uniform samples per forcing period.
    samples_per_slip : int
        Extra samples inside every slip segment.

    Returns
    -------
    dict of ndarray
        ``t, x, x_dot, theta, theta_dot, vc, P, power, slip_sign``.  The grid
        is uniform (``samples_per_period`` per forcing period) plus every
        switching time inside the window and ``samples_per_slip`` points inside
        every slip segment.  At a switching time both the left and the right
        values of the jumping quantities are listed (two rows with equal ``t``).
    """
    p = solution.params
    n = max(2, int(math.ceil((t_end - t_start) / p.period * samples_per_period)) + 1)
    grid = [np.linspace(t_start, t_end, n)]
    switches = solution.switch_times
    switches = switches[(switches > t_start) & (switches < t_end)]
    for seg in solution.segments:
        if seg.regime.is_slip and seg.t_end > t_start and seg.t_start < t_end:
            lo, hi = max(seg.t_start, t_start), min(seg.t_end, t_end)
            grid.append(np.linspace(lo, hi, samples_per_slip + 2)[1:-1])
    t = np.unique(np.concatenate(grid))
    t = t[~np.isin(t, switches)]
    # switching times twice: left limit then right limit
    t_all = np.concatenate([t, switches, switches])
    side_left = np.concatenate([np.zeros(t.size, bool), np.ones(switches.size, bool),
                                np.zeros(switches.size, bool)])
    order = np.lexsort((~side_left, t_all))
    t_all, side_left = t_all[order], side_left[order]

    out = {name: np.empty(t_all.size) for name in ("x", "x_dot", "theta", "theta_dot", "vc",
                                                    "P", "power")}
    sign = np.empty(t_all.size, dtype=int)
    for side, mask in (("left", side_left), ("right", ~side_left)):
        tt = t_all[mask]
        if not tt.size:
            continue
        y = solution(tt, side=side)
        out["x"][mask], out["x_dot"][mask] = y[0], y[1]
        out["theta"][mask], out["theta_dot"][mask] = y[2], y[3]
        out["vc"][mask] = solution.contact_velocity(tt, side=side)
        out["P"][mask] = solution.contact_force(tt, side=side)
        out["power"][mask] = solution.power(tt, side=side)
        sign[mask] = solution.slip_sign(tt, side=side)
    out["t"] = t_all
    out["slip_sign"] = sign
    return out


def _write_columns(path: str, columns: dict, comment: str | None = None) -> str:
    names = list(columns)
    arrays = [np.asarray(columns[k]) for k in names]
    with open(path, "w", newline="", encoding="utf-8") as fh:
        if comment is not None:
            fh.write(comment + "\n")
        w = csv.writer(fh)
        w.writerow(names)
        for row in zip(*arrays):
            w.writerow(["" if (isinstance(v, float) and math.isnan(v)) else repr(v.item())
                        if isinstance(v, np.generic) else repr(v) for v in row])
    return path


def _save(fig: Figure, png_path: str, provenance: dict | None, title: str, description: str) -> None:
    """Footer line, layout above it, PNG metadata; then write ``png_path``."""
    if provenance is None:
        fig.tight_layout()
        fig.savefig(png_path)
        return
    import matplotlib

    foot = fig.text(0.5, 0.004, prov_mod.stamp_line(provenance), ha="center", va="bottom",
                    fontsize=6.5, color="0.35")
    # keep the axes (and their tick labels) above the footer: reserve its height
    fig.canvas.draw()
    h = foot.get_window_extent().height / fig.bbox.height
    fig.tight_layout(rect=(0, min(0.1, h + 0.012), 1, 1))
    meta = {"Title": title.replace("\n", "; ") or os.path.basename(png_path),
            "Software": f"rollslip_analytic {provenance['version']} "
                        f"(matplotlib {matplotlib.__version__})",
            "Source": f"commit {prov_mod.commit_text(provenance)}",
            "Description": description,
            "Comment": prov_mod.csv_comment(provenance).lstrip("# ")}
    fig.savefig(png_path, metadata=meta)


def plot_time_series(data: dict, png_path: str, title: str = "",
                     params: DiskParams | None = None, *, provenance: dict | None = None,
                     description: str = "") -> str:
    """Three stacked panels, ``theta``, ``vc`` and ``x`` against ``t``, saved as PNG.

    Parameters
    ----------
    data : dict
        Output of :func:`time_series_data`; slips are shaded.
    png_path : str
    title : str
    params : DiskParams, optional
        When given, the ``vc`` panel notes the number of slip onsets.
    provenance : dict, optional
        From :func:`rollslip_analytic.studies.provenance.provenance`: written
        as a footer line and into the PNG metadata.
    description : str
        The PNG's ``Description`` (with ``provenance``).

    Returns
    -------
    str
        ``png_path``.
    """
    Figure, Canvas = require_matplotlib()
    fig = Figure(figsize=(9, 8), dpi=110)
    Canvas(fig)
    axes = fig.subplots(3, 1, sharex=True)
    t = data["t"]
    for ax, key, label in zip(axes, ("theta", "vc", "x"),
                              ("theta [rad]", "vc = x' - R theta' [m/s]", "x [m]")):
        ax.plot(t, data[key], lw=0.7, color="C0")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        slipping = data["slip_sign"] != 0
        if slipping.any():
            ax.fill_between(t, 0, 1, where=slipping, transform=ax.get_xaxis_transform(),
                            color="C3", alpha=0.15, lw=0, step="mid")
    axes[-1].set_xlabel("t [s]")
    if title:
        axes[0].set_title(title, fontsize=10)
    if params is not None:
        n_slip = int(np.count_nonzero(np.diff((data["slip_sign"] != 0).astype(int)) == 1))
        axes[1].text(0.01, 0.95, f"shaded: slipping ({n_slip} slip onsets sampled)"
                     if n_slip else "no slipping: vc = 0", transform=axes[1].transAxes,
                     va="top", fontsize=8)
    _save(fig, png_path, provenance, title, description)
    return png_path


def plot_response(result: SweepResult, metric: str, png_path: str, title: str = "", *,
                  omega_range: tuple[float, float] | None = None, y_max: float | None = None,
                  caps: bool = False, logy: bool = False,
                  provenance: dict | None = None, description: str = "") -> str:
    """One metric of a sweep against ``omega``, one line per ``mu_s``, saved as PNG.

    Parameters
    ----------
    result : SweepResult
    metric : str
        A name of :data:`~rollslip_analytic.studies.metrics.METRIC_NAMES`.
    png_path : str
    title : str
    omega_range : (float, float), optional
        Horizontal limits (a zoom).
    y_max : float, optional
        Upper vertical limit.
    caps : bool
        Also draw :func:`slip_cap` for every finite-slip ``mu_s`` (dotted).
    logy : bool
        Logarithmic vertical axis.
    provenance : dict, optional
        Footer line and PNG metadata, as in :func:`plot_time_series`.
    description : str
        The PNG's ``Description`` (with ``provenance``).

    Returns
    -------
    str
        ``png_path``.
    """
    Figure, Canvas = require_matplotlib()
    fig = Figure(figsize=(8, 5.5), dpi=110)
    Canvas(fig)
    ax = fig.subplots()
    w = result.omegas
    order = np.argsort(w)
    for i, mu in enumerate(result.mu_s_values):
        line, = ax.plot(w[order], result.metric(metric)[i][order], marker=".", ms=3, lw=1.0,
                        label=f"mu_s = {mu:g}")
        if caps and mu < 1.0:
            wc = np.linspace(w.min(), w.max(), 400)
            ax.plot(wc, slip_cap(result.point_params(i, 0), wc), ls=":", lw=1.0,
                    color=line.get_color())
    if caps:
        ax.plot([], [], ls=":", color="k", label="cap mu_s g (mR^2/I)/w^2/sqrt2")
    if omega_range is not None:
        ax.set_xlim(*omega_range)
    if logy:
        ax.set_yscale("log")
    if y_max is not None:
        ax.set_ylim(0 if not logy else None, y_max)
    ax.set_xlabel("forcing frequency omega [rad/s]")
    ax.set_ylabel(_METRIC_LABELS.get(metric, metric))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)
    _save(fig, png_path, provenance, title, description)
    return png_path


def _response_columns(result: SweepResult, metric: str, mask: np.ndarray | None = None) -> dict:
    order = np.argsort(result.omegas)
    if mask is not None:
        order = order[mask[order]]
    cols = {"omega": result.omegas[order]}
    for i, mu in enumerate(result.mu_s_values):
        cols[f"mu_s={mu:g}"] = result.metric(metric)[i][order]
    return cols


def make_figures(out_dir: str | os.PathLike, n_omega: int = THESIS_N_OMEGA,
                 executor: ExecutorArg = None, store: StoreArg = None, progress: bool | None = None,
                 *, omega_range: tuple[float, float] = THESIS_OMEGA_RANGE,
                 mu_s_values: ArrayLike = THESIS_MU_S, periods: int = THESIS_PERIODS,
                 discard: int = THESIS_DISCARD, base_params: DiskParams | None = None,
                 command: str | None = None) -> list:
    """Reproduce the thesis's Figs. 3-1 to 3-6 in ``out_dir``.

    Parameters
    ----------
    out_dir : str or os.PathLike
        Created if missing (its parent must exist: nothing above it is
        created); the files of the module docstring's table are (over)written
        there.
    n_omega : int
        Points of the frequency grid, uniform on ``omega_range`` (the thesis
        resolution is the default 201; use e.g. 21 for a quick look).
    executor, store, progress
        Passed to :func:`rollslip_analytic.studies.sweep.sweep`.
    omega_range, mu_s_values, periods, discard, base_params
        The sweep (defaults: the thesis's, ``DiskParams.thesis()``).
    command : str, optional
        The command recorded in every file (module docstring, "Provenance").
        Default: this process's command line when it is the ``rollslip``
        command, otherwise the call with its non-default arguments.

    Returns
    -------
    list of str
        The paths written: for each figure its PNG then its CSV, then
        ``sweep.csv``, then ``PROVENANCE.md``.

    Raises
    ------
    ImportError
        When matplotlib is not installed (before any computation).
    FileNotFoundError
        When the parent of ``out_dir`` does not exist (before any computation).
    NotADirectoryError
        When ``out_dir`` exists and is not a directory.
    """
    require_matplotlib()
    from ..exact.solver import solve

    if int(n_omega) < 2:
        raise ValueError(f"n_omega must be >= 2, got {n_omega!r}")
    out_dir = os.fspath(out_dir)
    _make_out_dir(out_dir)
    if command is None:
        command = _call_text(out_dir, n_omega, omega_range, mu_s_values, periods, discard,
                             base_params)
    # the output folder itself is left out of the dirty check: it is being rewritten
    prov = prov_mod.provenance(command, exclude=[out_dir])
    comment = prov_mod.csv_comment(prov)
    base = DiskParams.thesis() if base_params is None else base_params
    paths = []

    for name, omega, mu_s, title in TIME_SERIES_CASES:
        p = base.replace(omega=omega, mu_s=mu_s)
        sol = solve(p, periods * p.period)
        data = time_series_data(sol, discard * p.period, sol.t_end)
        png = plot_time_series(data, os.path.join(out_dir, f"{name}.png"), title, params=p,
                               provenance=prov, description=FIGURE_FILES[name])
        cols = {k: data[k] for k in ("t", "x", "x_dot", "theta", "theta_dot", "vc", "P", "power",
                                     "slip_sign")}
        paths += [png, _write_columns(os.path.join(out_dir, f"{name}.csv"), cols, comment)]

    omegas = np.linspace(omega_range[0], omega_range[1], int(n_omega))
    result = sweep(base, omegas, mu_s_values, periods=periods, discard=discard,
                   executor=executor, store=store, progress=progress)
    finite_mu = np.asarray(result.mu_s_values) < 1.0
    sub = (f"{periods} forcing periods from rest, RMS over periods {discard}-{periods}")

    def response(name: str, metric: str, title: str, mask: np.ndarray | None = None,
                 **kw: Any) -> None:
        png = plot_response(result, metric, os.path.join(out_dir, f"{name}.png"),
                            f"{title}\n{sub}", provenance=prov, description=FIGURE_FILES[name],
                            **kw)
        csv_path = _write_columns(os.path.join(out_dir, f"{name}.csv"),
                                  _response_columns(result, metric, mask), comment)
        paths.extend([png, csv_path])

    response("fig3_3", "rms_displacement", "Fig. 3-3: steady-state RMS response")
    # Zoom: the band around the rolling resonance where the finite-mu_s curves slip,
    # with the vertical range set by the capped curves (the mu_s = 10 peak runs off the top).
    w_res = base.w_roll
    zoom = (max(omega_range[0], w_res - 0.015), min(omega_range[1], w_res + 0.015))
    in_zoom = (result.omegas >= zoom[0]) & (result.omegas <= zoom[1])
    capped = result.rms_displacement[finite_mu][:, in_zoom] if finite_mu.any() else np.array([])
    y_max = 1.3 * float(np.nanmax(capped)) if np.isfinite(capped).any() else None
    response("fig3_4", "rms_displacement", "Fig. 3-4: RMS response near resonance",
             mask=in_zoom, omega_range=zoom, y_max=y_max, caps=True)
    response("fig3_5", "rms_slip_velocity", "Fig. 3-5: RMS slip velocity")
    response("fig3_6", "rms_power", "Fig. 3-6: RMS contact power")
    paths.append(result.to_csv(os.path.join(out_dir, "sweep.csv"), comment=comment))
    paths.append(_write_provenance_md(out_dir, prov, paths, result))
    return paths


def _call_text(out_dir: str | os.PathLike, n_omega: int, omega_range: tuple[float, float],
               mu_s_values: ArrayLike, periods: int, discard: int, base_params: DiskParams | None) -> str:
    """The command of a run: the ``rollslip`` command line, or the Python call."""
    if prov_mod.is_rollslip_command():
        return prov_mod.command_line()
    args = [repr(out_dir), f"n_omega={int(n_omega)}"]
    for name, value, default in (("omega_range", omega_range, THESIS_OMEGA_RANGE),
                                 ("mu_s_values", mu_s_values, THESIS_MU_S),
                                 ("periods", periods, THESIS_PERIODS),
                                 ("discard", discard, THESIS_DISCARD)):
        if tuple(np.atleast_1d(value)) != tuple(np.atleast_1d(default)):
            args.append(f"{name}={value!r}")
    if base_params is not None:
        args.append(f"base_params={base_params!r}")
    return f"make_figures({', '.join(args)}) in: {prov_mod.command_line()}"


def _write_provenance_md(out_dir: str, prov: dict, paths: list, result: SweepResult) -> str:
    """``PROVENANCE.md``: every file written, what it shows, the command, commit and date."""
    commit = prov["commit"]
    if prov["dirty"]:
        commit += " — dirty, modified tracked files: " + ", ".join(
            f"`{f}`" for f in prov["modified"])
    lines = ["# Provenance of these files", "",
             "Written by `rollslip_analytic.studies.figures.make_figures`; regenerate with the "
             "command below from a clean checkout of the commit.", "",
             f"- command: `{prov['command']}`", f"- commit: {commit}",
             f"- package: rollslip_analytic {prov['version']}", f"- date (UTC): {prov['date']}",
             f"- sweep: {len(result.mu_s_values)} mu_s "
             f"({', '.join(f'{m:g}' for m in result.mu_s_values)}) x {result.omegas.size} omega "
             f"on {result.omegas.min():g}..{result.omegas.max():g} rad/s, {result.periods} "
             f"forcing periods from rest, RMS over periods {result.discard}-{result.periods}; "
             f"{len(result.errors)} failed points", "",
             "Each PNG carries the same in its metadata (`Software`, `Source`, `Description`, "
             "`Comment`) and in a footer line; each CSV in its first line, which begins with "
             "`#`.", "", "| file | size | shows |", "|---|---:|---|"]
    for path in paths:
        name = os.path.basename(path)
        lines.append(f"| `{name}` | {os.path.getsize(path) / 1e3:.0f} kB | "
                     f"{FIGURE_FILES[os.path.splitext(name)[0]]}"
                     f"{' (data)' if name.endswith('.csv') and name != 'sweep.csv' else ''} |")
    path = os.path.join(out_dir, "PROVENANCE.md")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    return path
