"""The work-precision plot of a benchmark result (``work_precision.png``).

One panel per scenario (error against wall time for every competitor family,
the exact solver as a star, red numbers counting missed switches) and a
scaling panel (wall time against horizon).  Drawn on a bare
:class:`matplotlib.figure.Figure`, so the caller's pyplot state and backend
are left alone; the PNG carries the result's provenance line in its
``Description`` text chunk.
"""

from __future__ import annotations

import math

from .report import provenance_line

__all__ = ["plot_work_precision"]


def plot_work_precision(out: dict, path: str) -> bool:
    """Draw the work-precision plot of a benchmark result.

    Parameters
    ----------
    out : dict
        A result of :func:`~rollslip_analytic.bench.run.run_benchmark`.
    path : str
        The PNG to write.

    Returns
    -------
    bool
        ``False`` (and nothing written) when matplotlib is not installed.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError:
        return False
    scs = out["scenarios"]
    n = len(scs) + (1 if out.get("scaling") else 0)
    ncol = min(4, n)
    nrow = math.ceil(n / ncol)
    fig = Figure(figsize=(4.2 * ncol, 3.6 * nrow))
    axes = fig.subplots(nrow, ncol, squeeze=False)
    styles = {"RK45": ("C0", "o"), "DOP853": ("C1", "s"), "LSODA": ("C2", "^"),
              "Radau": ("C4", "v"), "RK45 default": ("C0", "D"), "naive": ("C3", "x")}
    for ax, sc in zip(axes.flat, scs):
        floor = 1e-17
        for fam, (col, sty) in styles.items():
            rs = [r for r in sc["runs"] if r["family"] == fam and "failed" not in r]
            if not rs:
                continue
            if fam != "naive":
                rs.sort(key=lambda r: r["rtol"])
            ax.plot([r["wall_best"] for r in rs], [max(r["error"], floor) for r in rs],
                    marker=sty, color=col, ms=5, label=fam if fam != "naive" else "naive loop",
                    linestyle="none" if fam in ("naive", "RK45 default") else "-")
            for r in rs:   # how many switches the configuration missed
                if r["missed"]:
                    ax.annotate(f"{r['missed']}", (r["wall_best"], max(r["error"], floor)),
                                textcoords="offset points", xytext=(4, 2), fontsize=6,
                                color="C3")
        a = sc["analytic"]
        ax.plot([a["wall_best"]], [a["error_estimate"]], "*", color="k", ms=13, label="analytic")
        if a.get("error_bound"):
            ax.plot([a["wall_best"]] * 2, [a["error_estimate"], a["error_bound"]], "k:", lw=1,
                    label="analytic vs tightest DOP853")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(sc["name"] + f" ({sc['periods']:g} T)", fontsize=9)
        ax.set_xlabel("wall time [s]", fontsize=8)
        ax.set_ylabel("per-segment error [m]" if sc["sensitive"] else "final-state error [m]",
                      fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", alpha=0.3)
    axes.flat[0].legend(fontsize=7, loc="best")
    if out.get("scaling"):
        s = out["scaling"]
        ax = axes.flat[len(scs)]
        h = [r["periods"] for r in s["rows"]]
        ax.loglog(h, [r["analytic_wall"] for r in s["rows"]], "k*-",
                  label=f"analytic (slope {s['slope_analytic']:.2f})")
        ax.loglog(h, [r["ode_wall"] for r in s["rows"]], "s-", color="C1",
                  label=f"{s['ode_config']} (slope {s['slope_ode']:.2f})")
        ax.set_title(f"scaling, {s['scenario']}", fontsize=9)
        ax.set_xlabel("horizon [periods]", fontsize=8)
        ax.set_ylabel("wall time [s]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle("rollslip_analytic: exact solver vs solve_ivp with regime switching "
                 f"({out['meta']['date']}); red numbers: switches missed", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Description": provenance_line(out)})
    return True
