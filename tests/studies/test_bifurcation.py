"""Bifurcation diagrams: from rest they reproduce the sweep; up and down they show the
coexistence of a rolling and a roll-slip orbit at the upper edge of the slipping band."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.dynamics import find_periodic_orbit
from rollslip_analytic.studies.bifurcation import bifurcation_diagram
from rollslip_analytic.studies.steps import sample_period
from rollslip_analytic.studies.sweep import sweep

BASE = DiskParams.thesis(mu_s=0.01)
#: The upper edge of the slipping band at mu_s = 0.01 (from rest the band ends
#: between 0.823 and 0.8235), with a step of 5e-4.
EDGE = np.round(np.arange(0.819, 0.8281, 0.0005), 5)


def test_rest_reproduces_sweep():
    omegas = [0.80, 0.815, 0.8225, 0.83]
    d = bifurcation_diagram(BASE, "omega", omegas, periods=300, samples=20, window=100)
    s = sweep(BASE, omegas, [0.01], periods=300, discard=200, executor="serial")
    # the same runs from rest, averaged over the same window [200 T, 300 T] by the same
    # quadrature; the diagram keeps only the window's segments, which changes nothing
    # but may reorder no sum: agreement to a few ulps
    np.testing.assert_allclose(d.rms_displacement, s.rms_displacement[0], rtol=1e-13)
    np.testing.assert_allclose(d.slips_per_period, s.slips_per_period[0], rtol=0, atol=0)
    assert d.samples.shape == (4, 20, 3)
    np.testing.assert_array_equal(d.samples[:, -1], d.final_states)


def test_rest_on_an_executor_is_the_serial_result():
    omegas = [0.812, 0.83]
    serial = bifurcation_diagram(BASE, "omega", omegas, periods=200, samples=10, window=50)
    with cf.ThreadPoolExecutor(2) as ex:
        par = bifurcation_diagram(BASE, "omega", omegas, periods=200, samples=10, window=50,
                                  executor=ex)
    # the same computation in another thread: bit-identical
    np.testing.assert_array_equal(serial.samples, par.samples)
    np.testing.assert_array_equal(serial.rms_displacement, par.rms_displacement)


def test_any_field_and_period_detection():
    # stepping the damping c of a rolling disk: a settled linear response has period 1
    # (strong damping c = 0.3 settles to rounding in 300 periods: decay exp(-c t / 2 m_eff))
    base = DiskParams.thesis(omega=0.83, mu_s=10.0, c=0.3)
    d = bifurcation_diagram(base, "c", [0.2, 0.3], periods=300, samples=10, window=50)
    assert d.period.tolist() == [1, 1]
    assert d.slips_per_period.tolist() == [0.0, 0.0]
    # larger damping, smaller response
    assert d.rms_displacement[1] < d.rms_displacement[0]
    assert d.params_at(1).c == 0.3


def test_sample_period_finds_a_planted_period():
    p = BASE
    rng = np.random.default_rng(1)
    cycle = rng.normal(size=(3, 3))
    Z = np.tile(cycle, (6, 1))
    assert sample_period(p, Z, 5) == 3
    # a perturbation far above the 1e-8 tolerance breaks it
    Z[-1, 0] += 1e-4
    assert sample_period(p, Z, 5) == 0


def test_coexistence_band_up_and_down():
    up = bifurcation_diagram(BASE, "omega", EDGE, mode="up")
    down = bifurcation_diagram(BASE, "omega", EDGE, mode="down")
    rest = bifurcation_diagram(BASE, "omega", EDGE, mode="rest")
    np.testing.assert_array_equal(up.values, down.values)
    slipping_up = up.slips_per_period > 0
    rolling_down = down.slips_per_period == 0
    band = EDGE[slipping_up & rolling_down]
    # the band measured on this grid: [0.821, 0.826]; its edges are where each branch
    # loses its attractor, so allow a grid step either way
    assert band.min() == pytest.approx(0.821, abs=6e-4)
    assert band.max() == pytest.approx(0.826, abs=6e-4)
    assert np.all(np.diff(np.flatnonzero(slipping_up & rolling_down)) == 1)   # one interval
    # the two attractors differ strongly: roll-slip at rms ~0.198, rolling at <= 0.19
    inside = slipping_up & rolling_down
    assert np.all(up.rms_displacement[inside] - down.rms_displacement[inside] > 0.005)
    # outside the band the three modes agree in kind
    assert np.array_equal(up.slips_per_period[~inside] > 0, down.slips_per_period[~inside] > 0)
    assert rest.slips_per_period[-1] == 0 and rest.slips_per_period[0] > 0


def test_coexisting_orbits_are_both_stable():
    w = EDGE[EDGE <= 0.8241]
    up = bifurcation_diagram(BASE, "omega", w, mode="up")
    down = bifurcation_diagram(BASE, "omega", EDGE[EDGE >= 0.8239], mode="down")
    assert down.values[0] == 0.824
    i = len(w) - 1
    p = up.params_at(i)
    assert p.omega == 0.824
    assert up.period[i] == 11         # the roll-slip attractor the up sweep reached
    rs = find_periodic_orbit(p, periods=11, z0=up.final_states[i])
    roll = find_periodic_orbit(p, periods=1, z0=down.final_states[0])
    assert rs.periods == 11 and rs.stable and rs.slips_per_period == pytest.approx(2 / 11)
    assert roll.periods == 1 and roll.stable and roll.slips_per_period == 0.0
    assert roll.regime_sequence == ("roll",)
    # distinct orbits: the rolling one's point is none of the roll-slip orbit's points
    assert not rs.contains(roll.z, tol=1e-3)
    # a sample of the diagram lies on the shot orbit (the run had settled: 1e-6 scaled)
    assert rs.contains(up.samples[i, -1], tol=1e-6)


@pytest.mark.parametrize("kwargs, name", [
    (dict(param="spring"), "param"), (dict(values=[]), "values"),
    (dict(values=[0.8, 0.8]), "values"), (dict(mode="sideways"), "mode"),
    (dict(periods=1), "periods"), (dict(samples=1), "samples"),
    (dict(samples=20, periods=10), "samples"), (dict(window=0), "window"),
    (dict(max_period=10, samples=10), "max_period"), (dict(tol=-1.0), "tol"),
    (dict(values=[float("nan")]), "values"),
])
def test_bad_arguments_are_named(kwargs, name):
    args = dict(base_params=BASE, param="omega", values=[0.8, 0.81])
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        bifurcation_diagram(**args)


def test_a_value_the_parameters_reject_is_named_before_work():
    with pytest.raises(ValueError, match="mu_k|mu_s"):
        bifurcation_diagram(BASE, "mu_s", [0.01, 0.001])       # mu_s < mu_k
    with pytest.raises(ValueError, match="base_params"):
        bifurcation_diagram({"omega": 1.0}, "omega", [0.8])


def test_up_carries_the_final_state_at_forcing_phase_zero():
    from rollslip_analytic.studies.steps import run_step
    vals = [0.815, 0.818]
    up = bifurcation_diagram(BASE, "omega", vals, mode="up", periods=100, samples=5, window=20)
    rest = bifurcation_diagram(BASE, "omega", vals, mode="rest", periods=100, samples=5,
                               window=20)
    # the first step of a chain starts from rest like mode="rest": identical
    np.testing.assert_array_equal(up.samples[0], rest.samples[0])
    # the second starts at t = 0 (forcing phase 0) from the first step's final state
    # (taken at t = 100 T, phase 0 of the old forcing): the same computation, identical
    nxt = run_step(BASE.to_dict(), {"omega": 0.818}, up.final_states[0].tolist(), 100, 5, 20,
                   2)
    np.testing.assert_array_equal(up.samples[1], np.array(nxt["samples"]))
    assert up.rms_displacement[1] == nxt["rms_displacement"]
    # and it is not the run from rest
    assert not np.array_equal(up.samples[1], rest.samples[1])
