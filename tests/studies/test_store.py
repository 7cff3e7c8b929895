"""The SQLite sweep store: keys, exact round trips, failures recorded per point, and
resuming after a real SIGKILL (and a real Ctrl-C) of a sweep running in a subprocess.

Runtime: about 10-15 s on 2 cores (mostly the subprocess sweeps and their references,
marked ``slow``; the rest takes a few seconds).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import shlex
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.studies.metrics import METRIC_NAMES
from rollslip_analytic.studies.result import SweepResult
from rollslip_analytic.studies.sweep import sweep, sweep_point
from rollslip_analytic.studies.points_csv import PARAM_NAMES, read_points_csv, write_points_csv
from rollslip_analytic.studies.store import StoreError, SweepStore, point_key

from studies_helpers import subprocess_env

BASE = DiskParams.thesis()


def _count_rows(path) -> int:
    """Rows committed so far, read through a separate read-only connection (WAL lets a
    reader look while the writer works)."""
    if not os.path.exists(path):
        return 0
    try:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM points").fetchone()[0])
    except sqlite3.OperationalError:      # the writer has not created the table yet
        return 0


def _wait_for_rows(path, n, proc, timeout=60.0) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        count = _count_rows(path)
        if count >= n:
            return count
        if proc.poll() is not None:
            raise AssertionError(f"the sweep subprocess ended early (rc={proc.returncode}): "
                                 f"{proc.stderr.read() if proc.stderr else ''}")
        time.sleep(0.005)
    raise AssertionError(f"fewer than {n} points committed after {timeout} s")


def _assert_same(a: SweepResult, b: SweepResult) -> None:
    np.testing.assert_array_equal(a.omegas, b.omegas)
    np.testing.assert_array_equal(a.mu_s_values, b.mu_s_values)
    for name in METRIC_NAMES:
        # identical, bit for bit: every point is a deterministic computation and the store
        # keeps IEEE doubles exactly; NaN (failed points) compares equal here.
        np.testing.assert_array_equal(a.metric(name), b.metric(name), err_msg=name)
    assert dict(a.errors) == dict(b.errors)


# ====================================================================== keys and rows
def test_point_key_covers_every_parameter_and_the_run_length():
    d = BASE.to_dict()
    key = point_key(d, 1400, 1000)
    assert key == point_key(dict(reversed(list(d.items()))), 1400, 1000)   # order-free
    keys = {key}
    for name in PARAM_NAMES:
        keys.add(point_key({**d, name: d[name] * 1.5 + 0.1}, 1400, 1000))
    keys.add(point_key(d, 1401, 1000))
    keys.add(point_key(d, 1400, 999))
    keys.add(point_key({**d, "omega": 0.1 + 0.2}, 1400, 1000))
    keys.add(point_key({**d, "omega": 0.3}, 1400, 1000))                    # differs by 1 ulp
    assert len(keys) == len(PARAM_NAMES) + 5
    with pytest.raises(ValueError, match="missing"):
        point_key({k: v for k, v in d.items() if k != "I"}, 1400, 1000)


def test_point_key_is_the_same_in_another_process():
    code = ("from rollslip_analytic import DiskParams; from rollslip_analytic.studies.store import point_key;"
            "print(point_key(DiskParams.thesis(omega=0.8165, mu_s=0.004).to_dict(), 1400, 1000))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=subprocess_env(), check=True).stdout.strip()
    assert out == point_key(DiskParams.thesis(omega=0.8165, mu_s=0.004).to_dict(), 1400, 1000)


def test_store_rows_round_trip_exactly(tmp_path):
    path = tmp_path / "s.sqlite"
    d = BASE.replace(omega=0.8165, mu_s=0.004).to_dict()
    key = point_key(d, 1400, 1000)
    metrics = {name: math.pi * (i + 1) / 7 for i, name in enumerate(METRIC_NAMES)}
    metrics["theta_drift"] = math.nan        # SQLite has no NaN: stored as NULL, read as NaN
    with SweepStore(path) as st:
        mode = st._conn.execute("PRAGMA journal_mode").fetchone()[0]
        assert mode == "wal"
        st.put_result(key, d, 1400, 1000, metrics, elapsed=0.25)
        bad = {**d, "mu_s": 0.001}
        kbad = point_key(bad, 1400, 1000)
        st.put_error(kbad, bad, 1400, 1000, "ValueError: nope", "Traceback ...")
        with pytest.raises(ValueError, match="key does not match"):
            st.put_result(kbad, d, 1400, 1000, metrics)
        assert len(st) == 2 and st.counts() == {"ok": 1, "error": 1}
    with SweepStore(path) as st:                      # reopened: committed
        got = st.get([key, kbad, "missing"])
        assert set(got) == {key, kbad}
        rec = got[key]
        assert rec.ok and rec.params == d and (rec.periods, rec.discard) == (1400, 1000)
        for name in METRIC_NAMES:
            if name != "theta_drift":
                assert rec.metrics[name] == metrics[name]  # bit-exact
        assert math.isnan(rec.metrics["theta_drift"]) and rec.elapsed == 0.25
        err = got[kbad]
        assert not err.ok and err.error == "ValueError: nope" and err.traceback == "Traceback ..."
        assert all(math.isnan(v) for v in err.metrics.values())
        rows = read_points_csv(st.to_csv(tmp_path / "store.csv"))
        assert st.clear_errors() == 1 and len(st) == 1
    by_status = {r["status"]: r for r in rows}
    assert by_status["ok"]["rms_displacement"] == metrics["rms_displacement"]
    assert math.isnan(by_status["ok"]["theta_drift"])
    assert by_status["error"]["error"] == "ValueError: nope" and by_status["error"]["mu_s"] == 0.001
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"


def test_points_csv_round_trip(tmp_path):
    rows = [{**BASE.to_dict(), "periods": 10, "discard": 2, "status": "ok", "error": None,
             **{name: 1.0 / (i + 3) for i, name in enumerate(METRIC_NAMES)}}]
    back = read_points_csv(write_points_csv(tmp_path / "p.csv", rows))
    assert back == rows
    with pytest.raises(ValueError, match="not a sweep CSV"):
        (tmp_path / "other.csv").write_text("a,b\n1,2\n")
        read_points_csv(tmp_path / "other.csv")


# ====================================================================== failures and resumption
def _fail_at_0_82(params, omega, mu_s, periods, discard):
    """A worker (top-level, so it pickles to process pools) that raises at omega = 0.82."""
    if omega == 0.82:
        raise RuntimeError(f"injected failure at omega={omega}")
    return sweep_point(params, omega, mu_s, periods, discard)


def _must_not_run(params, omega, mu_s, periods, discard):
    raise AssertionError("a stored point was recomputed")


_CALLS = {"n": 0}


def _interrupt_on_fourth(params, omega, mu_s, periods, discard):
    _CALLS["n"] += 1
    if _CALLS["n"] == 4:
        raise KeyboardInterrupt
    return sweep_point(params, omega, mu_s, periods, discard)


def test_failing_point_is_recorded_and_the_sweep_goes_on(tmp_path):
    path = tmp_path / "f.sqlite"
    omegas, mus = [0.81, 0.82, 0.83], [0.004, 0.01]
    with cf.ProcessPoolExecutor(2) as ex:
        r = sweep(BASE, omegas, mus, periods=100, discard=50, executor=ex, store=path,
                  worker=_fail_at_0_82)
    assert set(r.errors) == {(0, 1), (1, 1)}
    assert r.errors[(0, 1)] == "RuntimeError: injected failure at omega=0.82"
    assert np.isnan(r.rms_displacement[:, 1]).all()
    assert np.isfinite(r.rms_displacement[:, [0, 2]]).all()
    with SweepStore(path) as st:
        assert st.counts() == {"ok": 4, "error": 2}
        errs = [rec for rec in st.records() if not rec.ok]
        assert all("injected failure" in rec.traceback for rec in errs)
    # resuming reuses finished *and* failed points: nothing is recomputed
    again = sweep(BASE, omegas, mus, periods=100, discard=50, executor="serial", store=path,
                  worker=_must_not_run)
    _assert_same(again, r)
    assert again.stats["n_reused"] == 6 and again.stats["n_computed"] == 0
    # after clear_errors the failed points are retried (here with the real worker)
    with SweepStore(path) as st:
        st.clear_errors()
    fixed = sweep(BASE, omegas, mus, periods=100, discard=50, executor="serial", store=path)
    assert not fixed.errors and fixed.stats["n_computed"] == 2
    _assert_same(fixed, sweep(BASE, omegas, mus, periods=100, discard=50, executor="serial"))


def test_keyboard_interrupt_keeps_finished_points(tmp_path):
    path = tmp_path / "k.sqlite"
    omegas, mus = [0.80, 0.81, 0.82, 0.83, 0.84], [0.01]
    _CALLS["n"] = 0
    with pytest.raises(KeyboardInterrupt):
        sweep(BASE, omegas, mus, periods=200, discard=100, executor="serial", store=path,
              worker=_interrupt_on_fourth)
    assert _count_rows(path) == 3
    resumed = sweep(BASE, omegas, mus, periods=200, discard=100, executor="serial", store=path)
    assert resumed.stats["n_reused"] == 3 and resumed.stats["n_computed"] == 2
    _assert_same(resumed, sweep(BASE, omegas, mus, periods=200, discard=100, executor="serial"))


# The killed sweep: 24 failing points (mu_s < mu_k; instant) then 48 real points at the
# slip-heavy low mu_s, run in-process by a real Python subprocess.  Resumability does not
# depend on the run length; the run is long enough per point that the sweep is still going
# when the test interrupts it (600 periods took ~1 ms a point with the compiled kernel, and a
# whole sweep could finish between two 5 ms polls).
KILL_OMEGAS = np.linspace(0.805, 0.83, 24)
KILL_MUS = [0.001, 0.004, 0.006]
# 6000 periods (~10 ms a point), averaged over the last 200 (cheap metrics)
KILL_RUN = dict(periods=6000, discard=5800)

_KILL_SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from rollslip_analytic import DiskParams
    from rollslip_analytic.studies.sweep import sweep
    sweep(DiskParams.thesis(), np.linspace(0.805, 0.83, 24), [0.001, 0.004, 0.006],
          periods=6000, discard=5800, executor="serial", store=sys.argv[1], progress=False)
    print("finished")
""")


# a subprocess sweep, killed and resumed, plus its serial reference: ~5 s idle, 10-12 s loaded
@pytest.mark.slow
def test_sigkilled_sweep_resumes_to_identical_results(tmp_path):
    path = str(tmp_path / "killed.sqlite")
    script = tmp_path / "run_sweep.py"
    script.write_text(_KILL_SCRIPT)
    total = len(KILL_OMEGAS) * len(KILL_MUS)
    proc = subprocess.Popen([sys.executable, str(script), path], env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for_rows(path, 24 + 5, proc)           # the errors and a few real points
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    done = _count_rows(path)
    assert 29 <= done < total, done                   # really interrupted halfway
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"

    with cf.ProcessPoolExecutor(2) as ex:
        resumed = sweep(BASE, KILL_OMEGAS, KILL_MUS, executor=ex, store=path, **KILL_RUN)
    assert resumed.stats["n_reused"] == done
    assert resumed.stats["n_computed"] == total - done
    assert len(resumed.errors) == 24
    with cf.ProcessPoolExecutor(2) as ex:
        uninterrupted = sweep(BASE, KILL_OMEGAS, KILL_MUS, executor=ex, **KILL_RUN)
    _assert_same(resumed, uninterrupted)
    with SweepStore(path) as st:
        assert len(st) == total


# two CLI sweeps in subprocesses (interrupted, then resumed): ~8 s idle, 16-18 s loaded
@pytest.mark.slow
def test_ctrl_c_on_the_command_line_then_resume(tmp_path):
    store = str(tmp_path / "cli.sqlite")
    args = [sys.executable, "-m", "rollslip_analytic", "sweep", "--omega-min", "0.805",
            "--omega-max", "0.83", "--n-omega", "24", "--mu-s", "0.004", "0.006",
            "--periods", "6000", "--discard", "5800", "--workers", "2", "--store", store,
            "--no-progress"]
    # (SIGINT restored to its default in the child: a test run started in the background of a
    # non-interactive shell inherits SIGINT ignored, and Python then keeps ignoring it)
    proc = subprocess.Popen(args + ["--csv", str(tmp_path / "first.csv")], env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_rows(store, 5, proc)
        os.kill(proc.pid, signal.SIGINT)               # what Ctrl-C sends to the parent
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    done = _count_rows(store)
    assert 5 <= done < 48
    # the message counts the saved points and gives the exact command that resumes
    assert f"interrupted; {done} of 48 points are saved in {store}; resume with: " in err, err
    resume = shlex.split(err.split("resume with: ", 1)[1].strip())
    assert resume[:2] == ["rollslip", "sweep"] and "--resume" in resume
    assert resume[resume.index("--store") + 1] == store
    # without --resume an existing store is refused
    refused = subprocess.run(args, env=subprocess_env(), capture_output=True, text=True)
    assert refused.returncode == 2 and "--resume" in refused.stderr
    csv_path = tmp_path / "resumed.csv"
    resume[resume.index("--csv") + 1] = str(csv_path)
    ok = subprocess.run([sys.executable, "-m", "rollslip_analytic", *resume[1:]], env=subprocess_env(),
                        capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert f"{done} from the store" in ok.stdout
    resumed = SweepResult.from_csv(csv_path)
    reference = sweep(BASE, np.linspace(0.805, 0.83, 24), [0.004, 0.006], periods=6000,
                      discard=5800)
    _assert_same(resumed, reference)


def test_store_given_as_path_or_object(tmp_path):
    omegas, mus = [0.82, 0.83], [0.01]
    a = sweep(BASE, omegas, mus, periods=50, discard=10, executor="serial",
              store=str(tmp_path / "a.sqlite"))
    with SweepStore(tmp_path / "a.sqlite") as st:
        b = sweep(BASE, omegas, mus, periods=50, discard=10, executor="serial", store=st,
                  worker=_must_not_run)
        assert len(st) == 2                         # still open: the caller owns it
    _assert_same(a, b)
    # a different run length is a different point
    c = sweep(BASE, omegas, mus, periods=60, discard=10, executor="serial",
              store=tmp_path / "a.sqlite")
    assert c.stats["n_computed"] == 2


# ====================================================================== files that are not stores
def test_store_refuses_files_that_are_not_stores(tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("not a database\n" * 50)
    with pytest.raises(StoreError, match=r"notes\.txt: not an SQLite database"):
        SweepStore(text)
    assert text.read_text().startswith("not a database")            # untouched

    other = tmp_path / "other.sqlite"
    with sqlite3.connect(other) as conn:
        conn.execute("CREATE TABLE users (name TEXT)")
    with pytest.raises(StoreError, match=r"other\.sqlite: an SQLite database but not a sweep "
                                         r"store \(its tables are users"):
        SweepStore(other)
    with sqlite3.connect(other) as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] != "wal"   # not switched

    lookalike = tmp_path / "lookalike.sqlite"
    with sqlite3.connect(lookalike) as conn:
        conn.execute("CREATE TABLE meta (name TEXT, value TEXT)")
        conn.execute("CREATE TABLE points (a INTEGER)")
    with pytest.raises(StoreError, match="points table is not a sweep store's"):
        SweepStore(lookalike)

    future = tmp_path / "future.sqlite"
    SweepStore(future).close()
    with sqlite3.connect(future) as conn:
        conn.execute("UPDATE meta SET value = '99' WHERE name = 'schema_version'")
    with pytest.raises(StoreError, match="schema version 99 is not supported"):
        SweepStore(future)

    with pytest.raises(StoreError, match="is a directory"):
        SweepStore(tmp_path)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        SweepStore(tmp_path / "no" / "such.sqlite")
    assert not (tmp_path / "no").exists()
    assert issubclass(StoreError, ValueError)


def test_store_accepts_an_empty_file(tmp_path):
    empty = tmp_path / "empty.sqlite"
    empty.write_bytes(b"")                     # zero bytes: an empty SQLite database
    with SweepStore(empty) as st:
        assert len(st) == 0 and st.counts() == {"ok": 0, "error": 0}
        assert "0 points" in repr(st)
    assert "closed" in repr(st)
    with pytest.raises(RuntimeError, match="closed"):
        len(st)


def test_csv_writer_does_not_create_directories(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_points_csv(tmp_path / "no" / "p.csv", [])
    assert not (tmp_path / "no").exists()


def test_a_store_locked_by_another_writer_cannot_be_set_up(tmp_path):
    """An existing store (WAL) held in an exclusive transaction by another
    connection: it can be read, but not set up; the error names the file and
    the cause, after the busy timeout."""
    path = tmp_path / "busy.sqlite"
    SweepStore(path).close()
    other = sqlite3.connect(path, isolation_level=None)
    try:
        other.execute("BEGIN EXCLUSIVE")
        with pytest.raises(StoreError, match=r"busy\.sqlite: cannot be set up as a sweep store "
                                             r"\(database is locked\)"):
            SweepStore(path, timeout=0.05)
    finally:
        other.execute("ROLLBACK")
        other.close()
    with SweepStore(path) as st:                    # free again: opens as before
        assert len(st) == 0


def test_a_locked_database_is_not_called_a_non_database(tmp_path):
    path = tmp_path / "locked.sqlite"
    other = sqlite3.connect(path, isolation_level=None)
    try:
        other.execute("CREATE TABLE scratch (a INTEGER)")
        other.execute("BEGIN EXCLUSIVE")
        with pytest.raises(StoreError) as info:
            SweepStore(path, timeout=0.05)
    finally:
        other.execute("ROLLBACK")
        other.close()
    assert "locked" in str(info.value)
    assert "not an SQLite database" not in str(info.value)
