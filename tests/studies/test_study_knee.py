"""The knee metrics in the global-dynamics studies: ``attractor_map`` and
``bifurcation_diagram`` report ``sliding_rolling_ratio``, ``frictional_work``,
``wear_index`` and ``peak_contact_force`` of the same run and window as their
``slips_per_period`` and ``rms_displacement``, through the resumable store; a store
written before they were added (study version 1) is refused.

Runtime: a few seconds (runs of 30-60 periods).
"""

from __future__ import annotations

import numpy as np
import pytest

import rollslip_analytic.studies.attractor as attractor_mod
from rollslip_analytic import DiskParams, solve, steady_state_metrics
from rollslip_analytic.dynamics.poincare import full_state
from rollslip_analytic.studies.attractor import MAP_FIELDS, attractor_map
from rollslip_analytic.studies.bifurcation import bifurcation_diagram
from rollslip_analytic.studies.steps import KNEE_METRICS
from rollslip_analytic.studies.store import StoreError
from rollslip_analytic.studies.study_store import STUDY_VERSION, StudyStore

from studies_helpers import planted_failure

#: A normal load varying over the cycle (the knee's case: the wear index is then not the
#: frictional work over mu_k); the thesis otherwise.
M_G = DiskParams.thesis().m * DiskParams.thesis().g
KNEE = DiskParams.thesis(mu_s=0.004, normal_harmonics=((2, 0.3 * M_G, 0.5),))
AXES = {"omega": [0.805, 0.815], "mu_s": [0.004, 10.0]}
MAP = dict(transient_periods=20, periods=30, samples=10, max_period=3)
VALUES = [0.815, 0.82, 0.824]
BIF = dict(periods=40, samples=6, window=10)
#: Everything a step reports from steady_state_metrics.
STEP_METRICS = ("rms_displacement", "slips_per_period") + KNEE_METRICS


def _window_metrics(p: DiskParams, periods: int, window: int, y0=None):
    """steady_state_metrics of an independent run of ``periods`` periods from ``y0`` (rest
    by default) over its last ``window`` periods: the whole run kept, not just its tail."""
    T = p.period
    sol = solve(p, periods * T, y0=y0)
    return steady_state_metrics(sol, (periods - window) * T, periods * T)


@pytest.fixture(scope="module")
def knee_map():
    return attractor_map(KNEE, AXES, **MAP)


def test_map_reports_the_knee_metrics_of_its_window(knee_map):
    m = knee_map
    assert set(KNEE_METRICS) < set(MAP_FIELDS)
    for name in MAP_FIELDS:
        arr = getattr(m, name)
        assert arr.shape == (2, 2) and not arr.flags.writeable
    assert not m.errors
    total = MAP["transient_periods"] + MAP["periods"]
    for i, mu in enumerate(AXES["mu_s"]):
        for j, om in enumerate(AXES["omega"]):
            ref = _window_metrics(KNEE.replace(omega=om, mu_s=mu), total, MAP["periods"])
            for name in STEP_METRICS:
                # bit-identical: the same run (the solver's segments do not depend on how
                # many it keeps) and the same window, summed in the same order
                assert getattr(m, name)[i, j] == getattr(ref, name), (name, i, j)
    # slips at mu_s = 0.004 and none at mu_s = 10 (pure rolling: nothing slides)
    assert np.all(m.frictional_work[0] > 0) and np.all(m.wear_index[0] > 0)
    assert m.sliding_rolling_ratio[1].tolist() == [0.0, 0.0]
    assert m.wear_index[1].tolist() == [0.0, 0.0]
    assert np.all(m.peak_contact_force > 0)


def test_a_failed_point_has_nan_knee_metrics_and_resumes(tmp_path, monkeypatch):
    path = tmp_path / "map.sqlite"
    with planted_failure(monkeypatch, attractor_mod, "run_step", {"omega": 0.815, "mu_s": 0.004}):
        first = attractor_map(KNEE, AXES, store=path, **MAP)
    assert first.errors == {(0, 1): "ArithmeticError: planted"}
    for name in MAP_FIELDS[1:]:
        arr = getattr(first, name)
        assert np.isnan(arr[0, 1]) and np.isfinite(np.delete(arr.ravel(), 1)).all(), name
    assert first.period[0, 1] == 0
    # the store round trip: every float of the points, bit for bit, the error reused
    resumed = attractor_map(KNEE, AXES, store=path, **MAP)
    assert resumed.stats["n_computed"] == 0 and resumed.errors == first.errors
    for name in MAP_FIELDS:
        np.testing.assert_array_equal(getattr(resumed, name), getattr(first, name), name)
    with StudyStore(path) as st:
        rec = st.records()["1,0"]
        assert rec.floats.size == len(MAP_FIELDS) - 1
        assert st._meta("layout") == ", ".join(MAP_FIELDS[1:])


@pytest.mark.parametrize("mode", ["rest", "up", "down"])
def test_diagram_reports_the_knee_metrics_of_its_window(tmp_path, mode):
    path = tmp_path / "bif.sqlite"
    d = bifurcation_diagram(KNEE, "omega", VALUES, mode, store=path, **BIF)
    for name in STEP_METRICS:
        arr = getattr(d, name)
        assert arr.shape == (3,) and arr.dtype == float and not arr.flags.writeable
    order = range(3) if mode != "down" else range(2, -1, -1)
    y0 = None
    for i in order:
        ref = _window_metrics(d.params_at(i), BIF["periods"], BIF["window"], y0)
        for name in STEP_METRICS:
            # bit-identical, as for the map; a chained step starts from the previous
            # step's final state, as the diagram's did
            assert getattr(d, name)[i] == getattr(ref, name), (name, i)
        if mode != "rest":
            y0 = full_state(d.final_states[i])
    assert np.all(d.frictional_work > 0) and np.all(d.peak_contact_force > 0)
    # the store round trip, bit for bit
    again = bifurcation_diagram(KNEE, "omega", VALUES, mode, store=path, **BIF)
    assert again.stats["n_reused"] == 3
    for name in STEP_METRICS + ("samples", "final_states", "period"):
        np.testing.assert_array_equal(getattr(again, name), getattr(d, name), name)


def _as_old_code(new_path, old_path, n_floats):
    """A store as study version 1 wrote it: the settings of the store at ``new_path``
    with ``study_version`` 1, its points cut to ``n_floats`` floats (the old count)."""
    with StudyStore(new_path) as new:
        kind, settings, recs = new.kind, new.settings, new.records()
    assert settings["study_version"] == STUDY_VERSION == 2
    with StudyStore(old_path) as old:
        old.bind(kind, {**settings, "study_version": 1})
        for key, rec in recs.items():
            old.put_result(key, rec.period, rec.floats[:n_floats])


def test_a_store_of_the_old_code_is_refused(tmp_path):
    attractor_map(KNEE, AXES, store=tmp_path / "map.sqlite", **MAP)
    # version 1: lyapunov, slips_per_period, rms_displacement
    _as_old_code(tmp_path / "map.sqlite", tmp_path / "old_map.sqlite", 3)
    with pytest.raises(StoreError, match=r"an attractor map computed by another version of "
                                         r"the code \(study_version: 1 in the store, 2 now\)"):
        attractor_map(KNEE, AXES, store=tmp_path / "old_map.sqlite", **MAP)
    bifurcation_diagram(KNEE, "omega", VALUES[:1], store=tmp_path / "bif.sqlite", **BIF)
    # version 1: rms_displacement, slips_per_period, z_end[3], samples
    _as_old_code(tmp_path / "bif.sqlite", tmp_path / "old_bif.sqlite", 5 + 3 * 6)
    with pytest.raises(StoreError, match=r"a bifurcation diagram computed by another "
                                         r"version of the code \(study_version: 1"):
        bifurcation_diagram(KNEE, "omega", VALUES[:1], store=tmp_path / "old_bif.sqlite",
                            **BIF)
    with StudyStore(tmp_path / "old_bif.sqlite") as st:
        assert len(st) == 1         # refused before any work: nothing added
