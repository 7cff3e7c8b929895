"""``rollslip bifurcation``, ``rollslip map`` and ``rollslip continue``: the reports against
the library's own numbers, the figures written, and the faults (one line on stderr, exit
code 2, no traceback), those on arguments answered before any work.

Runtime: a few seconds (tiny grids, short runs; one map on a two-process pool).
"""

from __future__ import annotations

import numpy as np
import pytest

import rollslip_analytic.cli.global_dynamics as cli_glob
import rollslip_analytic.studies.figures as figures
from rollslip_analytic import DiskParams, attractor_map, bifurcation_diagram
from rollslip_analytic.cli.main import main
from rollslip_analytic.dynamics import find_periodic_orbit
from rollslip_analytic.dynamics.continuation import continue_orbit

from cli_helpers import one_line_fault

try:
    import matplotlib  # noqa: F401
    HAVE_MPL = True
except ImportError:
    HAVE_MPL = False
needs_mpl = pytest.mark.skipif(not HAVE_MPL, reason="matplotlib (the figures extra) missing")

#: A tiny diagram across the upper edge of the slipping band at mu_s = 0.01.
BIF = ["bifurcation", "--mu-s", "0.01", "--values", "0.815", "0.825", "3", "--periods", "120",
       "--samples", "10", "--window", "20"]
MAP = ["map", "--x", "omega", "0.81", "0.83", "2", "--y", "mu_s", "0.004", "0.01", "2",
       "--transient", "20", "--periods", "40", "--samples", "12", "--max-period", "5"]
#: The rolling orbit at 0.78 continued up to its graze at 0.8125 (a fraction of a second).
CONT = ["continue", "--omega", "0.78", "--mu-s", "0.01", "--stop", "0.82", "--no-jump"]


def _png(path) -> bool:
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _no_work(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the arguments were checked")
    for name in ("bifurcation_diagram", "attractor_map", "find_periodic_orbit",
                 "continue_orbit"):
        monkeypatch.setattr(cli_glob, name, refuse)


# ---------------------------------------------------------------------- reports
def test_bifurcation_both_reports_up_and_down(capsys):
    assert main([*BIF, "--mode", "both"]) == 0
    out = capsys.readouterr().out
    base, vals = DiskParams.thesis(mu_s=0.01), np.linspace(0.815, 0.825, 3)
    for mode in ("up", "down"):
        d = bifurcation_diagram(base, "omega", vals, mode, 120, 10, 20)
        for rms in d.rms_displacement:          # printed to 6 significant digits
            assert f"{rms:>13.6g}" in out
    assert "|   up: period" in out and "| down: period" in out
    assert "up and down differ (RMS by > 2 %) at omega = " in out
    assert "120 periods per value, last 10 sampled" in out


def test_bifurcation_of_another_field_from_rest(capsys):
    assert main(["bifurcation", "--param", "c", "--values", "0.003", "0.03", "2",
                 "--omega", "0.80", "--periods", "50", "--samples", "5", "--window",
                 "10"]) == 0
    out = capsys.readouterr().out
    d = bifurcation_diagram(DiskParams.thesis(omega=0.80), "c", [0.003, 0.03], "rest", 50, 5,
                            10)
    assert "bifurcation diagram in c:" in out and "| rest: period" in out
    assert f"{d.rms_displacement[1]:>13.6g}" in out and "differ" not in out


def test_map_reports_every_point(capsys):
    assert main(MAP) == 0
    out = capsys.readouterr().out
    amap = attractor_map(DiskParams.thesis(), {"omega": [0.81, 0.83], "mu_s": [0.004, 0.01]},
                         20, 40, samples=12, max_period=5)
    for i in range(2):
        for j in range(2):
            assert (f"{amap.lyapunov[i, j]:>+14.4e} {amap.slips_per_period[i, j]:>8.4g} "
                    f"{amap.rms_displacement[i, j]:>13.6g}") in out
    assert "points: 4;" in out and "failed: 0" in out
    assert "attractor map over omega x mu_s: 20 periods of transient" in out


def test_continue_prints_the_branch_events(capsys):
    assert main(CONT) == 0
    out = capsys.readouterr().out
    branch = continue_orbit(find_periodic_orbit(DiskParams.thesis(omega=0.78, mu_s=0.01),
                                                transient_periods=200), "omega", 0.82,
                            jump=False)
    assert [k for _, k in branch.events] == ["grazing", "end"]
    for value, kind in branch.events:
        assert f"{kind:<16} omega = {value:.12g}" in out
    assert f"branch in omega: {len(branch)} points from 0.78 to" in out
    assert "start: omega=0.78, period 1 T, stable, slips per period 0" in out
    assert "segment sequences in order: roll" in out


def test_map_on_two_workers_matches_serial(capsys):
    assert main([*MAP, "--workers", "2"]) == 0
    pooled = capsys.readouterr().out
    assert main(MAP) == 0
    serial = capsys.readouterr().out
    # the same points to the printed digits (each point is a deterministic computation)
    table = [line for line in pooled.splitlines() if line[:1] == " "]
    assert table == [line for line in serial.splitlines() if line[:1] == " "]


# ---------------------------------------------------------------------- figures
@needs_mpl
def test_figures_are_written(tmp_path, capsys):
    paths = [tmp_path / f"{n}.png" for n in ("bif", "map", "cont")]
    assert main([*BIF, "--mode", "both", "--figure", str(paths[0])]) == 0
    assert main([*MAP, "--figure", str(paths[1])]) == 0
    assert main([*CONT, "--figure", str(paths[2])]) == 0
    out = capsys.readouterr().out
    for p in paths:
        assert f"wrote {p}" in out and _png(p)


@needs_mpl
def test_branch_rms_is_the_linear_response_on_the_rolling_branch():
    from rollslip_analytic.studies.global_figures import branch_rms
    branch = continue_orbit(find_periodic_orbit(DiskParams.thesis(omega=0.78, mu_s=0.01)),
                            "omega", 0.80, max_step=0.005)
    p = branch.base
    m_eff = p.m + p.I / p.R ** 2            # the rolling disk's mass (docs/model.md, 5)
    w = branch.values
    amp = p.F / np.sqrt((p.k - m_eff * w ** 2) ** 2 + (p.c * w) ** 2)
    # quadrature of a sinusoid over whole periods: exact to rounding (1e-12 is 10^4 ulps)
    np.testing.assert_allclose(branch_rms(branch), amp / np.sqrt(2.0), rtol=1e-12)


@needs_mpl
def test_plot_functions_refuse_nothing_to_plot(tmp_path):
    from rollslip_analytic.studies.global_figures import plot_bifurcation, plot_branches
    with pytest.raises(ValueError, match="nothing to plot"):
        plot_branches([], str(tmp_path / "x.png"))
    with pytest.raises(ValueError, match="same parameter"):
        plot_bifurcation([], str(tmp_path / "x.png"))


# ---------------------------------------------------------------------- faults
@pytest.mark.parametrize("argv,needles", [
    (["bifurcation", "--param", "spin"], ["--param", "'spin' is not a DiskParams field"]),
    (["bifurcation", "--values", "0.8", "0.9", "x"], ["--values", "expected an integer"]),
    (["bifurcation", "--values", "0.8", "nan", "3"], ["--values", "finite"]),
    (["bifurcation", "--values", "0.8", "0.9", "1"], ["--values", "START == STOP"]),
    (["bifurcation", "--periods", "10", "--samples", "20"], ["--samples must be <= --periods"]),
    (["bifurcation", "--periods", "10", "--samples", "5", "--window", "20"],
     ["--window must be <= --periods"]),
    (["bifurcation", "--mu-s", "0.001"], ["mu_s", "mu_k"]),
    (["bifurcation", "--figure", "/no/such/dir/b.png"], ["--figure", "does not exist"]),
    (["map", "--x", "omega", "0.8", "0.9", "2", "--y", "omega", "0.8", "0.9", "2"],
     ["--x and --y must name different fields"]),
    (["map", "--y", "spin", "0", "1", "2"], ["--y", "'spin' is not a DiskParams field"]),
    (["map", "--periods", "10", "--samples", "20"], ["--samples must be <= --periods"]),
    (["map", "--samples", "20", "--max-period", "20"], ["--max-period must be < --samples"]),
    (["map", "--figure", "/no/such/dir/m.png"], ["--figure", "does not exist"]),
    (["continue"], ["--stop VALUE is required"]),
    (["continue", "--omega", "0.83", "--stop", "0.83"],
     ["--stop must differ from the start omega=0.83"]),
    (["continue", "--stop", "0.9", "--max-step", "0"], ["--max-step must be > 0"]),
    (["continue", "--stop", "-0.5"], ["--stop must be > 0 for omega"]),
    (["continue", "--param", "mu_s", "--stop", "0.001"], ["mu_s", "mu_k"]),
    (["continue", "--param", "spin", "--stop", "1"], ["--param", "not a DiskParams field"]),
    (["continue", "--stop", "0.9", "--omega", "0"], ["--omega must be > 0"]),
    (["continue", "--stop", "0.9", "--figure", "/no/such/dir/c.png"],
     ["--figure", "does not exist"]),
])
def test_argument_faults_before_any_work(argv, needles, capsys, monkeypatch):
    _no_work(monkeypatch)
    assert main(argv) == 2
    one_line_fault(capsys, argv[0], *needles)


def test_figure_without_matplotlib_is_one_line(capsys, monkeypatch, tmp_path):
    _no_work(monkeypatch)

    def missing():
        raise ImportError("the figures need matplotlib, an optional dependency: "
                          "pip install 'rollslip_analytic[figures]'")
    monkeypatch.setattr(figures, "require_matplotlib", missing)
    for argv in (["bifurcation"], ["map"], ["continue", "--stop", "0.9"]):
        assert main([*argv, "--figure", str(tmp_path / "f.png")]) == 2
        one_line_fault(capsys, argv[0], "need matplotlib", "rollslip_analytic[figures]")
    assert not (tmp_path / "f.png").exists()


def test_shooting_that_fails_is_one_line(capsys):
    # the irregular case: no period-1 orbit near the end of a 20-period transient
    assert main(["continue", "--omega", "0.815", "--mu-s", "0.01", "--transient", "20",
                 "--stop", "0.83"]) == 2
    one_line_fault(capsys, "continue", "ShootingError")


@pytest.mark.parametrize("argv", [["bifurcation", "--mode", "sideways"],
                                  ["bifurcation", "--values", "0.8", "0.9"],
                                  ["map", "--workers", "0"],
                                  ["continue", "--stop", "x"]])
def test_bad_option_values_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: rollslip {argv[0]} ") and "Traceback" not in err
