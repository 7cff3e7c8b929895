"""Fourier coefficients of periodic orbits against closed forms; spectra of long runs."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import find_periodic_orbit
from rollslip_analytic.dynamics.spectrum import fourier_coefficients, response_spectrum
from rollslip_analytic.studies.metrics import steady_state_metrics

ROLLING = DiskParams.thesis(omega=0.83, mu_s=10.0)
ROLLSLIP = DiskParams.thesis(omega=0.815, mu_s=0.004)


def linear_response(p: DiskParams) -> complex:
    """The complex amplitude ``X`` of the rolling response ``x - L = Im(X exp(i w t))`` of
    ``m_eff x'' + c x' + k (x - L) = F sin(w t)`` (``docs/model.md`` section 5)."""
    return p.F / (p.k - p.m_eff * p.omega ** 2 + 1j * p.c * p.omega)


@functools.lru_cache(maxsize=None)
def orbit(p: DiskParams, transient: int):
    return find_periodic_orbit(p, transient_periods=transient)


def test_rolling_orbit_has_only_the_first_harmonic():
    o = orbit(ROLLING, 200)
    fc = fourier_coefficients(o, harmonics=8)
    # x - L = Im(X e^{i w t}) = (X e^{i w t} - conj(X) e^{-i w t}) / (2i): c_1 = X / (2i)
    c1 = linear_response(ROLLING) / 2j
    # the quadrature is converged to rounding and the orbit is the exact fixed point of an
    # affine map: agreement to a few hundred ulps of |c_1|
    assert abs(fc.coefficients[1] - c1) <= 1e-13 * abs(c1)
    others = np.delete(np.abs(fc.coefficients), 1)
    # the other harmonics vanish: rounding only (the brief's 1e-12 relative)
    assert np.all(others < 1e-12 * abs(c1))
    assert fc.amplitudes[1] == pytest.approx(abs(linear_response(ROLLING)), rel=1e-13)
    np.testing.assert_allclose(fc.frequencies, ROLLING.omega * np.arange(9), rtol=1e-15)


def test_phase_refers_to_the_forcing_whatever_the_section():
    # the same orbit shot from a section at a quarter period: the same coefficients
    o = find_periodic_orbit(ROLLING, transient_periods=200, phase=0.25)
    fc = fourier_coefficients(o, harmonics=2)
    c1 = linear_response(ROLLING) / 2j
    assert abs(fc.coefficients[1] - c1) <= 1e-13 * abs(c1)    # as above


def test_roll_slip_orbit_mean_is_zero_and_quadrature_converged():
    o = orbit(ROLLSLIP, 1000)
    assert o.periods == 1 and "slip-" in o.regime_sequence
    fc = fourier_coefficients(o, harmonics=12)
    big = np.max(np.abs(fc.coefficients))
    # over a period the changes of x' and theta' vanish, so the friction force averages
    # to zero and so does Q = F sin - c x' - k (x - L): the mean of x - L is exactly 0
    assert abs(fc.coefficients[0]) < 1e-13 * big
    # the slip makes higher harmonics (a non-smooth response): the second is visible
    assert fc.amplitudes[2] > 1e-3 * fc.amplitudes[1]
    # doubling the nodes and halving the pieces changes nothing beyond rounding
    fine = fourier_coefficients(o, harmonics=12, nodes=32, max_piece=0.0625)
    assert np.max(np.abs(fine.coefficients - fc.coefficients)) < 1e-14 * big
    # Parseval: the harmonics carry the mean square of x - L over the period, which the
    # steady-state metrics compute by their own quadrature; x'' jumps at the switches, so
    # |c_j| ~ j^-3 and the tail beyond J holds ~J^-5 of it: measured 2e-12 for J = 60
    ms = steady_state_metrics(o.solution, o.t0, o.t0 + o.period).rms_displacement ** 2
    many = fourier_coefficients(o, harmonics=60)
    parseval = abs(many.coefficients[0]) ** 2 + 2 * np.sum(np.abs(many.coefficients[1:]) ** 2)
    assert parseval == pytest.approx(ms, rel=1e-10)


def test_spectrum_of_a_settled_rolling_run_is_one_line():
    # strong damping (c = 0.3) settles the rolling transient to rounding within 200 periods
    p = DiskParams.thesis(omega=0.83, mu_s=10.0, c=0.3)
    s = response_spectrum(p, periods=256, transient_periods=200, window="none")
    i = int(np.argmax(s.amplitude))
    assert i == 256                                   # the bin of omega: 256 periods sampled
    assert s.frequencies[i] == pytest.approx(p.omega, rel=1e-14)
    # an exact whole number of periods: the tone sits on its bin, no leakage; FFT rounding
    assert s.amplitude[i] == pytest.approx(abs(linear_response(p)), rel=1e-12)
    assert np.max(np.delete(s.amplitude, i)) < 1e-12 * s.amplitude[i]


def off_harmonic_fraction(p: DiskParams, periods: int) -> float:
    """The fraction of the sampled power of ``x - L`` off the bins of the harmonics of
    omega (no taper: a window of whole periods puts them exactly on bins; a taper would
    leak the strong forcing line into its neighbours and fake a broad band)."""
    s = response_spectrum(p, periods=periods, transient_periods=1000, window="none")
    on = np.arange(s.amplitude.size) % periods == 0
    assert s.n_samples == periods * 32 and s.window == "none"
    return float(np.sum(s.amplitude[~on] ** 2) / np.sum(s.amplitude ** 2))


def test_spectrum_of_the_irregular_case_is_broadband():
    # 0.815 / 0.01 (irregular): about 1% of the power lies off the harmonics (measured
    # 0.0099 over 1024 and over 4096 periods); the periodic 0.815 / 0.004 orbit, settled
    # (multipliers ~0.9 per period: 0.9^1000 ~ 1e-46 after the transient), leaves
    # rounding only there (measured 3e-25)
    assert off_harmonic_fraction(DiskParams.thesis(omega=0.815, mu_s=0.01), 1024) > 3e-3
    assert off_harmonic_fraction(ROLLSLIP, 1024) < 1e-20


@pytest.mark.parametrize("kwargs, name", [
    (dict(harmonics=-1), "harmonics"), (dict(nodes=1), "nodes"),
    (dict(max_piece=0.0), "max_piece"), (dict(harmonics=2.5), "harmonics"),
])
def test_fourier_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        fourier_coefficients(orbit(ROLLING, 200), **kwargs)
    with pytest.raises(ValueError, match="orbit"):
        fourier_coefficients(ROLLING)


@pytest.mark.parametrize("kwargs, name", [
    (dict(periods=1), "periods"), (dict(transient_periods=-1), "transient_periods"),
    (dict(samples_per_period=3), "samples_per_period"), (dict(window="box"), "window"),
    (dict(y0=[1.0, 0.0]), "y0"),
])
def test_spectrum_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        response_spectrum(ROLLING, **kwargs)
