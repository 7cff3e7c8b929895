"""Sweep workers never outlive the sweeping process: a real SIGKILL of the parent of a
running pool (the API's default pool and the CLI's ``--workers 2``) leaves no worker.

Linux only (the test reads process parents from /proc).  Runtime: a few seconds each.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from rollslip_analytic.studies.pool import WATCH_INTERVAL, is_executor, make_executor, process_pool

from studies_helpers import subprocess_env

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux /proc")


def _stat(pid: int):
    """``(state, ppid, starttime)`` of a process, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            text = fh.read()
    except OSError:
        return None
    rest = text[text.rindex(")") + 2:].split()
    return rest[0], int(rest[1]), rest[19]


def _descendants(pid: int) -> dict:
    """``{pid: starttime}`` of every live descendant of ``pid``."""
    table = {}
    for name in os.listdir("/proc"):
        if name.isdigit():
            st = _stat(int(name))
            if st is not None and st[0] not in "ZX":
                table[int(name)] = st
    found, frontier = {}, [pid]
    while frontier:
        parent = frontier.pop()
        for child, (_, ppid, start) in table.items():
            if ppid == parent and child not in found:
                found[child] = start
                frontier.append(child)
    return found


def _alive(pid: int, start: str) -> bool:
    st = _stat(pid)
    return st is not None and st[2] == start and st[0] not in "ZX"


_API_SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from rollslip_analytic import DiskParams, sweep
    sweep(DiskParams.thesis(), np.linspace(0.805, 0.83, 60), [0.004, 0.006], periods=600,
          discard=300, progress=False)
""")

_CLI_ARGS = ["-m", "rollslip_analytic", "sweep", "--omega-min", "0.805", "--omega-max", "0.83",
             "--n-omega", "60", "--mu-s", "0.004", "0.006", "--periods", "600", "--discard",
             "300", "--workers", "2", "--no-progress"]


@pytest.mark.parametrize("how", ["api-default-pool", "cli-workers-2"])
def test_sigkill_of_the_parent_leaves_no_worker(how, tmp_path):
    if how == "api-default-pool" and (os.cpu_count() or 1) < 2:
        pytest.skip("the default pool is in-process on one core")
    if how == "api-default-pool":
        script = tmp_path / "sweep.py"
        script.write_text(_API_SCRIPT)
        argv = [sys.executable, str(script)]
    else:
        argv = [sys.executable, *_CLI_ARGS]
    proc = subprocess.Popen(argv, env=subprocess_env(), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    workers: dict = {}
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and len(workers) < 2:
            assert proc.poll() is None, f"the sweep ended early (rc={proc.returncode})"
            workers = _descendants(proc.pid)
            time.sleep(0.05)
        assert len(workers) >= 2, f"no pool workers appeared: {workers}"
        time.sleep(0.5)                      # let them pick up points
        workers = _descendants(proc.pid)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        # The watchdog checks every WATCH_INTERVAL s; a worker in the middle of a point
        # notices at its next check (the point's computation releases the GIL
        # regularly), so a few seconds is a wide margin.
        deadline = time.monotonic() + 10
        left = workers
        while time.monotonic() < deadline:
            left = {pid: st for pid, st in workers.items() if _alive(pid, st)}
            if not left:
                break
            time.sleep(0.1)
        assert not left, f"orphaned workers still alive: {sorted(left)}"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pid, start in workers.items():        # never leave our own processes behind
            if _alive(pid, start):
                os.kill(pid, signal.SIGKILL)


def _pid_and_parent() -> tuple[int, int]:
    return os.getpid(), os.getppid()


def test_pool_workers_run_and_know_their_parent():
    with process_pool(2) as pool:
        pid, ppid = pool.submit(_pid_and_parent).result(timeout=60)
    assert pid != os.getpid()
    # fork/spawn: the parent is this process; forkserver: the fork server
    assert ppid == os.getpid() or _stat(ppid) is not None
    assert WATCH_INTERVAL > 0


def test_executor_arguments():
    with pytest.raises(ValueError, match="workers"):
        process_pool(0)
    with pytest.raises(TypeError, match="executor"):
        make_executor("threads", 3)
    assert not is_executor("threads") and is_executor("serial") and is_executor(None)
    assert make_executor(False, 10) == (None, False, "serial")
    assert make_executor(None, 1) == (None, False, "serial")
