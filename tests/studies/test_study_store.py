"""Resumable global-dynamics studies: a bifurcation diagram or an attractor map
interrupted after k points (a raising step, a failing executor, Ctrl-C, a SIGKILL) and
resumed from its :class:`StudyStore` is bit-identical to an uninterrupted run; a resume
with other settings is refused, naming what differs.

Runtime: a few seconds (runs of 30-60 periods); the SIGKILL test (a subprocess) is
marked ``slow``.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import rollslip_analytic.studies.attractor as attractor_mod
import rollslip_analytic.studies.bifurcation as bif_mod
from rollslip_analytic import DiskParams
from rollslip_analytic.studies.attractor import MAP_FIELDS, attractor_map
from rollslip_analytic.studies.bifurcation import bifurcation_diagram
from rollslip_analytic.studies.steps import KNEE_METRICS
from rollslip_analytic.studies.store import StoreError, SweepStore
from rollslip_analytic.studies.study_store import StudyStore, open_study_store

from studies_helpers import planted_failure, subprocess_env

BASE = DiskParams.thesis(mu_s=0.01)
#: Across the upper edge of the slipping band (slipping, coexistence, rolling).
VALUES = [0.815, 0.82, 0.824, 0.828]
BIF = dict(periods=40, samples=6, window=10)
AXES = {"omega": [0.80, 0.815, 0.83], "mu_s": [0.004, 0.01]}
MAP = dict(transient_periods=20, periods=30, samples=10, max_period=3)


class Interrupted(Exception):
    """Raised by the test's hooks to interrupt a study."""


def _assert_same_diagram(a, b) -> None:
    # identical, bit for bit: each step is a deterministic computation from the same
    # start and the store keeps every float64 exactly
    for name in ("values", "samples", "rms_displacement", "slips_per_period", "period",
                 "final_states") + KNEE_METRICS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.mode == b.mode


def _assert_same_map(a, b) -> None:
    for name in MAP_FIELDS:     # NaN (failed points) compares equal here
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.errors == b.errors


def _fail_after(monkeypatch, module, name, k, exc=Interrupted):
    """Replace ``module.name`` by a wrapper that raises ``exc`` on call ``k + 1``."""
    real = getattr(module, name)
    calls = []

    def wrapper(*args, **kwargs):
        if len(calls) >= k:
            raise exc(f"interrupted after {k}")
        calls.append(1)
        return real(*args, **kwargs)
    monkeypatch.setattr(module, name, wrapper)
    return calls


class FailingExecutor(cf.Executor):
    """Runs each task inline; the submission after the first ``k`` raises (a lost
    cluster)."""

    def __init__(self, k: int) -> None:
        self.k, self.n = k, 0

    def submit(self, fn, /, *args, **kwargs):
        if self.n >= self.k:
            raise RuntimeError("the cluster went away")
        self.n += 1
        fut: cf.Future = cf.Future()
        fut.set_result(fn(*args, **kwargs))
        return fut


# ---------------------------------------------------------------------- bifurcation
@pytest.mark.parametrize("mode, k", [("rest", 2), ("up", 2), ("down", 1), ("down", 3)])
def test_interrupted_diagram_resumes_bit_identically(tmp_path, monkeypatch, mode, k):
    path = tmp_path / "bif.sqlite"
    reference = bifurcation_diagram(BASE, "omega", VALUES, mode, **BIF)
    with monkeypatch.context() as m:
        _fail_after(m, bif_mod, "run_step", k)
        with pytest.raises(Interrupted):
            bifurcation_diagram(BASE, "omega", VALUES, mode, store=path, **BIF)
    with StudyStore(path) as st:
        assert len(st) == k                   # the steps finished before the fault
    resumed = bifurcation_diagram(BASE, "omega", VALUES, mode, store=path, **BIF)
    assert resumed.stats == {"n_steps": 4, "n_computed": 4 - k, "n_reused": k}
    _assert_same_diagram(resumed, reference)
    again = bifurcation_diagram(BASE, "omega", VALUES, mode, store=path, **BIF)
    assert again.stats["n_computed"] == 0
    _assert_same_diagram(again, reference)


def test_chain_continues_from_the_stored_final_state(tmp_path, monkeypatch):
    # the resumed part of an "up" chain starts from the last stored final state, not
    # from rest: it differs from the "rest" diagram past the interruption
    path = tmp_path / "chain.sqlite"
    with monkeypatch.context() as m:
        _fail_after(m, bif_mod, "run_step", 1, KeyboardInterrupt)
        with pytest.raises(KeyboardInterrupt):
            bifurcation_diagram(BASE, "omega", VALUES, "up", store=path, **BIF)
    up = bifurcation_diagram(BASE, "omega", VALUES, "up", store=path, **BIF)
    rest = bifurcation_diagram(BASE, "omega", VALUES, "rest", store=path, **BIF)
    assert not np.array_equal(up.samples[1], rest.samples[1])
    # one store holds the diagrams of every mode of the same settings
    with StudyStore(path) as st:
        assert sorted(st.records()) == [f"{m}:{i}" for m in ("rest", "up") for i in range(4)]


def test_diagram_on_a_failing_executor_resumes(tmp_path):
    path = tmp_path / "ex.sqlite"
    reference = bifurcation_diagram(BASE, "omega", VALUES, "down", **BIF)
    with pytest.raises(RuntimeError, match="went away"):
        bifurcation_diagram(BASE, "omega", VALUES, "down", executor=FailingExecutor(2),
                            store=path, **BIF)
    with cf.ThreadPoolExecutor(2) as ex:
        resumed = bifurcation_diagram(BASE, "omega", VALUES, "down", executor=ex,
                                      store=path, **BIF)
    assert resumed.stats["n_reused"] == 2
    _assert_same_diagram(resumed, reference)


def test_rest_steps_on_a_pool_are_committed_as_they_arrive(tmp_path):
    path = tmp_path / "pool.sqlite"
    with cf.ThreadPoolExecutor(2) as ex:
        first = bifurcation_diagram(BASE, "omega", VALUES, "rest", executor=ex, store=path,
                                    **BIF)
    assert first.stats["n_computed"] == 4
    # the values in another order are the same diagram (the store keeps them sorted)
    resumed = bifurcation_diagram(BASE, "omega", VALUES[::-1], "rest", store=path, **BIF)
    assert resumed.stats["n_reused"] == 4
    _assert_same_diagram(resumed, first)


@pytest.mark.parametrize("change, named", [
    (dict(base_params=BASE.replace(c=0.004)), "base_params.c"),
    (dict(param="c", values=[0.003, 0.004]), "param"),
    (dict(values=VALUES[:3]), "values: 4 entries in the store, 3 now"),
    (dict(values=[0.815, 0.82, 0.8241, 0.828]), "values[2]: 0.824 in the store, 0.8241 now"),
    (dict(periods=41), "periods: 40 in the store, 41 now"),
    (dict(samples=7), "samples"), (dict(window=11), "window"),
    (dict(max_period=2), "max_period"), (dict(tol=1e-9), "tol"),
])
def test_diagram_resume_with_other_settings_is_refused(tmp_path, change, named):
    path = tmp_path / "bif.sqlite"
    args = dict(base_params=BASE, param="omega", values=VALUES, mode="rest", **BIF)
    bifurcation_diagram(**args, store=path)
    with pytest.raises(StoreError, match=named.replace("[", r"\[").replace("]", r"\]")):
        bifurcation_diagram(**{**args, **change}, store=path)
    # refused before any work: nothing added
    with StudyStore(path) as st:
        assert len(st) == 4


def test_the_base_value_of_a_varied_field_is_not_a_setting(tmp_path):
    # the values replace it: a diagram in omega (a map in omega x mu_s) from another base
    # omega is the same study
    path = tmp_path / "bif.sqlite"
    first = bifurcation_diagram(BASE, "omega", VALUES[:2], store=path, **BIF)
    again = bifurcation_diagram(BASE.replace(omega=0.5), "omega", VALUES[:2], store=path,
                                **BIF)
    assert again.stats["n_reused"] == 2
    _assert_same_diagram(again, first)
    attractor_map(BASE, AXES, store=tmp_path / "map.sqlite", **MAP)
    amap = attractor_map(BASE.replace(omega=0.5, mu_s=0.02), AXES,
                         store=tmp_path / "map.sqlite", **MAP)
    assert amap.stats["n_reused"] == 6


def test_a_new_code_version_is_refused(tmp_path, monkeypatch):
    path = tmp_path / "bif.sqlite"
    bifurcation_diagram(BASE, "omega", VALUES[:1], store=path, **BIF)
    monkeypatch.setattr(bif_mod, "STUDY_VERSION", bif_mod.STUDY_VERSION + 1)
    with pytest.raises(StoreError, match="study_version"):
        bifurcation_diagram(BASE, "omega", VALUES[:1], store=path, **BIF)


# ---------------------------------------------------------------------- attractor map
def test_interrupted_map_resumes_bit_identically(tmp_path, monkeypatch):
    path = tmp_path / "map.sqlite"
    reference = attractor_map(BASE, AXES, **MAP)
    with monkeypatch.context() as m:
        # Ctrl-C (a BaseException: not recorded as a failed point) at the fifth point
        _fail_after(m, attractor_mod, "attractor_point", 4, KeyboardInterrupt)
        with pytest.raises(KeyboardInterrupt):
            attractor_map(BASE, AXES, store=path, **MAP)
    resumed = attractor_map(BASE, AXES, store=path, **MAP)
    assert (resumed.stats["n_reused"], resumed.stats["n_computed"]) == (4, 2)
    _assert_same_map(resumed, reference)


def test_map_on_a_failing_executor_resumes_on_a_pool(tmp_path):
    path = tmp_path / "map.sqlite"
    reference = attractor_map(BASE, AXES, **MAP)
    with pytest.raises(RuntimeError, match="went away"):
        # a chunk per point here (6 points, 2 workers x 8 chunks): 3 chunks run
        attractor_map(BASE, AXES, executor=FailingExecutor(3), store=path, **MAP)
    with cf.ThreadPoolExecutor(2) as ex:
        resumed = attractor_map(BASE, AXES, executor=ex, store=path, **MAP)
    assert resumed.stats["n_reused"] == 3
    _assert_same_map(resumed, reference)


def test_failed_points_are_kept_until_cleared(tmp_path, monkeypatch):
    path = tmp_path / "map.sqlite"
    with planted_failure(monkeypatch, attractor_mod, "attractor_point",
                         {"omega": 0.815, "mu_s": 0.01}, "planted\nsecond line"):
        first = attractor_map(BASE, AXES, store=path, **MAP)
    assert first.errors == {(1, 1): "ArithmeticError: planted"}
    resumed = attractor_map(BASE, AXES, store=path, **MAP)      # the error is reused
    assert resumed.stats["n_computed"] == 0
    _assert_same_map(resumed, first)
    with StudyStore(path) as st:
        rec = st.records()["1,1"]
        assert rec.error == "ArithmeticError: planted" and "Traceback" in rec.traceback
        assert st.clear_errors() == 1
    retried = attractor_map(BASE, AXES, store=path, **MAP)
    assert retried.stats["n_computed"] == 1 and not retried.errors
    _assert_same_map(retried, attractor_map(BASE, AXES, **MAP))


@pytest.mark.parametrize("change, named", [
    (dict(axes={"omega": AXES["omega"], "c": [0.003, 0.004]}), "second_axis.name"),
    (dict(axes={"mu_s": AXES["mu_s"], "omega": AXES["omega"]}), "first_axis.name"),
    (dict(axes={"omega": [0.80, 0.815], "mu_s": [0.004, 0.01]}), "first_axis.values: 3"),
    (dict(transient_periods=21), "transient_periods"), (dict(periods=31), "periods"),
    (dict(samples=11), "samples"), (dict(max_period=4), "max_period"),
    (dict(base_params=DiskParams.thesis(m=2.0)), "base_params.m"),
])
def test_map_resume_with_other_settings_is_refused(tmp_path, change, named):
    path = tmp_path / "map.sqlite"
    args = dict(base_params=BASE, axes=AXES, **MAP)
    attractor_map(**args, store=path)
    with pytest.raises(StoreError, match=named):
        attractor_map(**{**args, **change}, store=path)


# ---------------------------------------------------------------------- the store itself
def test_floats_round_trip_bit_for_bit(tmp_path):
    odd = [float("nan"), -0.0, 5e-324, float("inf"), 1 / 3, -1.7976931348623157e308]
    with StudyStore(tmp_path / "s.sqlite") as st:
        st.bind("attractor", {"x": 1})
        st.put_result("0,0", 7, odd, 0.5)
        rec = st.records()["0,0"]
    assert rec.ok and rec.period == 7 and rec.elapsed == 0.5
    assert np.array(odd).tobytes() == rec.floats.tobytes()
    assert not rec.floats.flags.writeable


def test_kinds_and_other_files_are_refused(tmp_path):
    path = tmp_path / "s.sqlite"
    bifurcation_diagram(BASE, "omega", VALUES[:1], store=path, **BIF)
    with pytest.raises(StoreError, match="holds a bifurcation diagram, not an attractor map"):
        attractor_map(BASE, AXES, store=path, **MAP)
    # a sweep store is not a study store, and the other way round
    with SweepStore(tmp_path / "sweep.sqlite"):
        pass
    with pytest.raises(StoreError, match="a sweep store"):
        attractor_map(BASE, AXES, store=tmp_path / "sweep.sqlite", **MAP)
    with pytest.raises(StoreError, match="not a sweep store"):
        SweepStore(path)
    text = tmp_path / "notes.txt"
    text.write_text("not a database, " * 100)
    with pytest.raises(StoreError, match="not an SQLite database"):
        StudyStore(text)
    assert text.read_text() == "not a database, " * 100      # untouched
    with pytest.raises(StoreError, match="directory"):
        StudyStore(tmp_path)
    with pytest.raises(FileNotFoundError):
        StudyStore(tmp_path / "missing" / "s.sqlite")
    with pytest.raises(TypeError, match="store"):
        open_study_store(SweepStore(tmp_path / "sweep.sqlite"))
    with pytest.raises(TypeError, match="store"):
        bifurcation_diagram(BASE, "omega", VALUES[:1], store=3, **BIF)


def test_an_unsupported_schema_version_is_refused(tmp_path):
    path = tmp_path / "s.sqlite"
    StudyStore(path).close()
    with sqlite3.connect(path) as conn:
        conn.execute("UPDATE meta SET value = '99' WHERE name = 'schema_version'")
    conn.close()
    with pytest.raises(StoreError, match="schema version 99"):
        StudyStore(path)


def test_a_store_object_is_left_open(tmp_path):
    with StudyStore(tmp_path / "s.sqlite") as st:
        d = bifurcation_diagram(BASE, "omega", VALUES[:2], store=st, **BIF)
        assert len(st) == 2 and st.kind == "bifurcation"
        assert st.settings["values"] == VALUES[:2]
        assert "2 points" in repr(st)
    assert d.stats["n_computed"] == 2
    assert "closed" in repr(st)


# ---------------------------------------------------------------------- a real SIGKILL
_KILL_SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from rollslip_analytic import DiskParams
    from rollslip_analytic.studies.bifurcation import bifurcation_diagram
    bifurcation_diagram(DiskParams.thesis(mu_s=0.01), "omega", np.linspace(0.815, 0.83, 40),
                        "up", periods=1500, samples=6, window=10, store=sys.argv[1])
    print("finished")
""")
KILL_VALUES = np.linspace(0.815, 0.83, 40)
KILL_RUN = dict(periods=1500, samples=6, window=10)


def _rows(path) -> int:
    if not os.path.exists(path):
        return 0
    try:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM study_points").fetchone()[0])
    except sqlite3.OperationalError:      # the writer has not created the table yet
        return 0


# a subprocess chain killed mid-way, resumed, and its reference: ~1 s idle, a few s loaded
@pytest.mark.slow
def test_sigkilled_chain_resumes_to_identical_results(tmp_path):
    path = str(tmp_path / "killed.sqlite")
    script = tmp_path / "run_chain.py"
    script.write_text(_KILL_SCRIPT)
    proc = subprocess.Popen([sys.executable, str(script), path], env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while _rows(path) < 3:
            assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
            assert time.monotonic() < deadline, "no steps committed"
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    done = _rows(path)
    assert 3 <= done < len(KILL_VALUES), done
    resumed = bifurcation_diagram(BASE, "omega", KILL_VALUES, "up", store=path, **KILL_RUN)
    assert resumed.stats["n_reused"] == done
    _assert_same_diagram(resumed, bifurcation_diagram(BASE, "omega", KILL_VALUES, "up",
                                                      **KILL_RUN))
