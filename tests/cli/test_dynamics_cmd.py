"""``rollslip orbit`` and ``rollslip lyapunov``: the reports against the library's own
numbers, the figures written, and the faults (one line on stderr, exit code 2, no
traceback), those on arguments answered before any work.

Runtime: a few seconds (short transients and runs).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollslip_analytic.cli.dynamics as cli_dyn
import rollslip_analytic.studies.figures as figures
from rollslip_analytic import DiskParams
from rollslip_analytic.cli.main import main
from rollslip_analytic.dynamics import find_periodic_orbit, lyapunov_exponents

from cli_helpers import one_line_fault

try:
    import matplotlib  # noqa: F401
    HAVE_MPL = True
except ImportError:
    HAVE_MPL = False
needs_mpl = pytest.mark.skipif(not HAVE_MPL, reason="matplotlib (the figures extra) missing")

STICK_SLIP = ["--omega", "0.815", "--mu-s", "0.004", "--transient", "50"]


def _no_work(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the arguments were checked")
    monkeypatch.setattr(cli_dyn, "find_periodic_orbit", refuse)
    monkeypatch.setattr(cli_dyn, "lyapunov_exponents", refuse)


def _png(path) -> bool:
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_orbit_reports_the_libraries_orbit(capsys):
    assert main(["orbit", *STICK_SLIP]) == 0
    out = capsys.readouterr().out
    orbit = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004), 1,
                                transient_periods=50)
    assert "period 1 T" in out and "stable: yes" in out and "slips per period: 1" in out
    for mu in orbit.multipliers:                     # printed to 12 significant digits
        assert f"|mu| = {abs(mu):.12g}" in out
    assert f"x={orbit.z[0]:.15g} m" in out and "t0=0 s" in out
    assert "regime sequence (3 segments): " + " ".join(orbit.regime_sequence) in out
    assert "residual |P^k(z) - z| (scaled):" in out and "Newton iterations:" in out


def test_orbit_of_a_longer_requested_period_and_a_phase(capsys):
    # a period-1 orbit is a fixed point of P^2 too: reported with its own period
    assert main(["orbit", *STICK_SLIP, "--periods-k", "2", "--phase", "0.25"]) == 0
    out = capsys.readouterr().out
    assert "period 1 T" in out and "asked for 2" in out and "section phase 0.25" in out


def test_lyapunov_reports_the_spectrum(capsys):
    assert main(["lyapunov", "--omega", "0.815", "--mu-s", "0.004", "--periods", "40",
                 "--transient", "20"]) == 0
    out = capsys.readouterr().out
    res = lyapunov_exponents(DiskParams.thesis(omega=0.815, mu_s=0.004), 40, 20)
    assert f"{res.exponents[0]:+.6e}" in out and f"+- {res.stderr[0]:.2e}" in out
    assert math.isinf(res.exponents[2]) and "-inf" in out and "collapses" in out
    assert "40 periods measured after 20" in out


@needs_mpl
def test_figures_are_written(tmp_path, capsys):
    orbit_png, lyap_png = tmp_path / "orbit.png", tmp_path / "lyap.png"
    assert main(["orbit", *STICK_SLIP, "--figure", str(orbit_png)]) == 0
    assert main(["lyapunov", "--omega", "0.815", "--mu-s", "0.01", "--periods", "30",
                 "--transient", "10", "--figure", str(lyap_png)]) == 0
    out = capsys.readouterr().out
    assert f"wrote {orbit_png}" in out and f"wrote {lyap_png}" in out
    assert _png(orbit_png) and _png(lyap_png)


@needs_mpl
def test_orbit_curves_follow_the_segments():
    from rollslip_analytic.studies.dynamics_figures import orbit_curves
    orbit = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=0.004), 1,
                                transient_periods=50)
    curves = orbit_curves(orbit)
    assert [c[0] for c in curves] == list(orbit.regime_sequence)
    # the pieces join (x and x' are continuous at switches), and close up after one period:
    # 1e-12 m is far above the rounding of the closed forms and the orbit's residual
    for (_, x0, v0), (_, x1, v1) in zip(curves, curves[1:] + curves[:1]):
        assert abs(x0[-1] - x1[0]) < 1e-12 and abs(v0[-1] - v1[0]) < 1e-12


@pytest.mark.parametrize("argv,needles", [
    (["orbit", "--mu-s", "0.001"], ["mu_s", "mu_k"]),
    (["orbit", "--omega", "0"], ["--omega must be > 0"]),
    (["lyapunov", "--omega", "0"], ["--omega must be > 0"]),
    (["orbit", "--figure", "/no/such/dir/o.png"], ["--figure", "does not exist"]),
    (["lyapunov", "--figure", "/no/such/dir/l.png"], ["--figure", "does not exist"]),
])
def test_argument_faults_before_any_work(argv, needles, capsys, monkeypatch, tmp_path):
    _no_work(monkeypatch)
    assert main(argv) == 2
    one_line_fault(capsys, argv[0], *needles)


def test_figure_without_matplotlib_is_one_line(capsys, monkeypatch, tmp_path):
    _no_work(monkeypatch)

    def missing():
        raise ImportError("the figures need matplotlib, an optional dependency: "
                          "pip install 'rollslip_analytic[figures]'")
    monkeypatch.setattr(figures, "require_matplotlib", missing)
    for command in ("orbit", "lyapunov"):
        assert main([command, "--figure", str(tmp_path / "f.png")]) == 2
        one_line_fault(capsys, command, "need matplotlib", "rollslip_analytic[figures]")
    assert not (tmp_path / "f.png").exists()


def test_shooting_that_fails_is_one_line(capsys):
    # the irregular case: no period-1 orbit near the end of a 20-period transient
    assert main(["orbit", "--omega", "0.815", "--mu-s", "0.01", "--transient", "20"]) == 2
    line = one_line_fault(capsys, "orbit", "ShootingError", "residuals")
    assert "period-1 orbit" in line


@pytest.mark.parametrize("argv", [["orbit", "--phase", "1.0"], ["orbit", "--periods-k", "0"],
                                  ["lyapunov", "--periods", "1"],
                                  ["lyapunov", "--transient", "-1"]])
def test_bad_option_values_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: rollslip {argv[0]} ") and "Traceback" not in err


def test_reports_format_complex_multipliers():
    # pure rolling: a complex pair exp((-c/(2 m_eff) +- i Omega_d) T)
    orbit = find_periodic_orbit(DiskParams.thesis(omega=0.815, mu_s=10.0), 1,
                                transient_periods=0)
    text = cli_dyn.orbit_report(orbit)
    assert text.count("i   |mu| = ") == 2 and "slips per period: 0" in text
    assert np.iscomplexobj(orbit.multipliers)
