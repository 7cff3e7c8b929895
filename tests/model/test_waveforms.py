"""Load curves (``model/waveforms.py``): harmonic fits of a sampled cycle and the
``DiskParams`` fields they give."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollslip_analytic import (DiskParams, GaitLoading, fit_harmonics, gait_like_curves,
                               loading_from_waveforms)
from rollslip_analytic.model import forces

TERMS = ((1, 0.8, 0.3), (2, 0.25, -2.0), (3, 0.1, 1.2), (5, 0.04, 3.0))


def _signal(t, mean=1.5, terms=TERMS, T=1.0):
    w = 2 * math.pi / T
    return mean + sum(a * np.sin(j * w * t + ph) for j, a, ph in terms)


def _as_dict(fit):
    return {j: (a, ph) for j, a, ph in fit.terms}


def test_fft_recovers_a_synthetic_multi_harmonic_signal():
    N = 64
    T = 1.3
    t = T * np.arange(N) / N
    fit = fit_harmonics(_signal(t, T=T), 5, period=T)
    assert fit.method == "fft" and fit.period == T
    got = _as_dict(fit)
    # a signal with 5 harmonics sampled 64 times: the DFT is exact to rounding
    # (~1e-15 relative to the amplitudes, 64 terms summed)
    assert fit.mean == pytest.approx(1.5, abs=1e-14)
    for j, a, ph in TERMS:
        assert got[j][0] == pytest.approx(a, abs=1e-14)
        assert got[j][1] == pytest.approx(ph, abs=1e-12)     # phase: error / amplitude
    assert got[4][0] <= 1e-14
    assert fit.rms_error <= 1e-14 and fit.max_error <= 1e-14


def test_endpoint_sample_is_dropped_and_still_reported():
    N = 40
    t = np.arange(N + 1) / N                   # the cycle's end repeated
    fit = fit_harmonics(_signal(t), 5, endpoint=True)
    assert _as_dict(fit)[2][0] == pytest.approx(0.25, abs=1e-14)
    assert fit.max_error <= 1e-14


def test_least_squares_on_non_uniform_times():
    rng = np.random.default_rng(5)
    T = 2.0
    t = np.sort(rng.uniform(0.0, T, 50))
    fit = fit_harmonics(_signal(t, T=T), 5, t=t, period=T)
    assert fit.method == "lstsq"
    got = _as_dict(fit)
    # an exactly representable signal: least squares recovers it to the conditioning
    # of the random design (~1e-13 for 11 columns, 50 rows)
    for j, a, ph in TERMS:
        assert got[j][0] == pytest.approx(a, abs=1e-11)
        assert got[j][1] == pytest.approx(ph, abs=1e-10)
    assert fit.max_error <= 1e-11


def test_error_report_with_more_harmonics_than_fitted():
    N = 128
    t = np.arange(N) / N
    y = _signal(t)
    fit = fit_harmonics(y, 3)
    # the 5th harmonic (amplitude 0.04) is left out: the residual is that sinusoid
    rng_ = float(np.ptp(y))
    assert fit.rms_error == pytest.approx(0.04 / math.sqrt(2) / rng_, rel=1e-10)
    assert fit.max_error == pytest.approx(0.04 / rng_, rel=1e-3)   # sampled peak of a sine
    assert fit.value_range == pytest.approx(rng_)
    assert np.max(np.abs(fit(t) - y)) / rng_ == pytest.approx(fit.max_error)


def test_phase_convention_matches_shear_forcing():
    """The fitted terms go into DiskParams as ``harmonics``: the package's F(t) then
    reproduces the sampled curve (``A sin(j omega t + phi)``, t from the cycle start)."""
    T = 1.7
    N = 48
    t = T * np.arange(N) / N
    y = _signal(t, mean=0.02, terms=((1, 0.01, 0.7), (2, 0.004, -1.3), (4, 0.002, 2.5)), T=T)
    load = loading_from_waveforms(y, period=T, n_shear=4)
    p = DiskParams.thesis(**load.params_fields())
    assert p.omega == pytest.approx(2 * math.pi / T)
    F = np.array([forces.shear_forcing(p, tt)[0] for tt in t])
    # the DFT is exact to rounding: F(t) equals the samples to ~1e-17 N
    assert np.max(np.abs(F - y)) <= 1e-15


def test_gait_loading_fields_and_axial_curve():
    u, axial, shear = gait_like_curves(96, axial_swing=1.3)
    T = 1.0
    load = loading_from_waveforms(shear, axial, period=T, n_shear=5, n_axial=3)
    assert isinstance(load, GaitLoading) and load.axial is not None
    f = load.params_fields()
    assert set(f) == {"omega", "F", "F_mean", "harmonics", "N_mean", "normal_harmonics"}
    assert f["F"] == 0.0 and f["N_mean"] == pytest.approx(np.mean(axial), rel=1e-14)
    p = DiskParams.thesis(**f)
    N = np.array([forces.normal_load(p, tt)[0] for tt in u * T])
    # a 3-harmonic fit of the illustrative double hump: within its reported error
    assert np.max(np.abs(N - axial)) <= load.axial.max_error * load.axial.value_range * (1 + 1e-9)
    assert 0.0 < load.axial.rms_error < 0.1 and load.shear.rms_error < 0.05
    only_shear = loading_from_waveforms(shear, period=T).params_fields()
    assert "N_mean" not in only_shear and "normal_harmonics" not in only_shear


def test_gait_like_curves_shape():
    u, axial, shear = gait_like_curves(200)
    assert u[0] == 0.0 and u.size == 200 and np.all(np.diff(u) > 0)
    assert axial.max() == pytest.approx(2.6) and axial.min() == pytest.approx(0.17, rel=1e-3)
    # two humps in stance: the largest samples near 13 % and near 50 % of the cycle
    first = int(np.argmax(axial * (u < 0.3)))
    second = int(np.argmax(axial * (u > 0.35) * (u < 0.6)))
    assert abs(u[first] - 0.13) < 0.03 and abs(u[second] - 0.48) < 0.04
    assert axial[second] < axial[first]
    assert np.max(np.abs(shear)) == pytest.approx(0.27)
    assert shear.min() < 0.0 < shear.max()


def test_a_fit_that_dips_below_zero_is_refused_and_more_harmonics_pass():
    """A swing load far below the peaks (0.17 of 2.6): with three axial harmonics the fit
    dips below zero (about -0.008 of the peak) where the curve does not, and the helper
    says so, naming ``axial``; with four or more the fitted load stays positive
    (``sum |B_j| > N_mean`` there, so only the grid proof accepts it)."""
    _, axial, shear = gait_like_curves(96)
    with pytest.raises(ValueError, match="axial: as fitted, the normal load N.t. .* must "
                                         "stay positive"):
        loading_from_waveforms(shear, axial, period=1.0, n_axial=3)
    load = loading_from_waveforms(shear, axial, period=1.0, n_axial=6)
    assert sum(abs(b) for _, b, _ in load.axial.terms) > load.axial.mean
    assert load.axial.rms_error < 0.01


@pytest.mark.parametrize("call, words", [
    (lambda: fit_harmonics([1.0, np.nan, 2.0, 3.0], 1), "samples must be finite"),
    (lambda: fit_harmonics([[1.0, 2.0]], 0), "samples must be 1-D"),
    (lambda: fit_harmonics("abc", 0), "samples must be"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0, 4.0], 2), "Nyquist"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], -1), "n_harmonics must be an integer >= 0"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], 1.0), "n_harmonics must be an integer"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], True), "n_harmonics must be an integer"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], 1, period=0.0), "period must be a positive"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], 1, t=[0.0, 0.1]), "t has 2 times"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], 1, t=[0.0, 0.1, 0.2]), "period is required"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], 1, t=[0.0, 1.0, 2.0], period=1.0),
     "distinct sample times"),
    (lambda: fit_harmonics([1.0, 2.0, 3.0], 1, t=[0, .1, .2], period=1.0, endpoint=True),
     "endpoint applies to uniform samples only"),
    (lambda: loading_from_waveforms([1.0, 2.0, 3.0], [1.0, 2.0], period=1.0, n_shear=1,
                                    n_axial=0), "axial has 2 samples"),
    (lambda: loading_from_waveforms([1.0, 2.0, 3.0], period=-1.0), "period must be"),
    (lambda: gait_like_curves(4), "n_samples must be an integer >= 8"),
    (lambda: gait_like_curves(axial_swing=3.0), "axial_swing=3.0 must be below"),
    (lambda: gait_like_curves(shear_peak=0.0), "shear_peak must be a positive"),
])
def test_bad_inputs_name_the_argument(call, words):
    with pytest.raises(ValueError, match=words):
        call()


def test_module_example_runs_as_written():
    """The module docstring's example (doctest format) gives the values it shows."""
    import doctest

    from rollslip_analytic.model import waveforms
    res = doctest.testmod(waveforms)
    assert res.attempted >= 5 and res.failed == 0
