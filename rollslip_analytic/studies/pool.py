"""Process pools for sweeps whose workers never outlive the process that started them.

A :class:`concurrent.futures.ProcessPoolExecutor` worker waits for work on a
pipe whose other end every sibling worker also holds, so when the parent is
killed outright (``SIGKILL``, the out-of-memory killer) the workers never see
end-of-file and sleep for ever.  :func:`process_pool` gives each worker an
initializer, :func:`worker_init`, that

* ignores ``SIGINT``: Ctrl-C is handled by the parent alone (it cancels the
  pending points and shuts the pool down), not by every worker at once;
* starts a daemon thread that checks every :data:`WATCH_INTERVAL` seconds
  whether the worker's parent process is still the one it started with, and
  whether the process that created the pool still exists, and ends the worker
  with ``os._exit`` when either is gone.

The watchdog is portable (it needs only ``os.getppid`` and ``os.kill(pid, 0)``)
and works with every start method: with ``fork`` and ``spawn`` the parent is
the sweeping process itself; with ``forkserver`` it is the fork server, which
exits when the sweeping process dies.  A worker busy with a point notices
within :data:`WATCH_INTERVAL` plus the time the running computation holds the
interpreter lock (milliseconds for the exact solver).
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import threading
import time
from typing import cast

from ..exact.warmup import compile_kernel


__all__ = ["WATCH_INTERVAL", "worker_init", "process_pool", "make_executor", "is_serial",
           "is_executor"]

#: Seconds between two checks of a worker's watchdog.
WATCH_INTERVAL = 0.25


def _alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (a zombie counts as existing)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:           # exists, owned by someone else
        return True
    return True


def _watch(owner: int, parent: int, interval: float) -> None:
    """Loop of the watchdog thread: exit the process when its parent changes or
    ``owner`` disappears."""
    while True:
        time.sleep(interval)
        if os.getppid() != parent or not _alive(owner):
            os._exit(1)


def worker_init(owner: int | None = None, interval: float = WATCH_INTERVAL) -> None:
    """Initializer of every sweep worker process.

    Parameters
    ----------
    owner : int, optional
        Process id of the process that created the pool (``os.getpid()`` there);
        ``None`` watches only the worker's own parent.
    interval : float
        Seconds between two checks.

    Notes
    -----
    Ignores ``SIGINT`` and starts the daemon watchdog thread described in the
    module docstring.  Safe to call in the main process too (it is a no-op
    there beyond the signal disposition, since a main process's parent rarely
    changes), but meant for workers.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = os.getppid()
    owner = parent if owner is None else int(owner)
    thread = threading.Thread(target=_watch, args=(owner, parent, float(interval)),
                              name="rollslip-parent-watchdog", daemon=True)
    thread.start()


def process_pool(workers: int) -> cf.ProcessPoolExecutor:
    """A process pool of ``workers`` processes initialised by :func:`worker_init`.

    Parameters
    ----------
    workers : int
        Number of worker processes, ``>= 1``.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        The caller shuts it down.

    Raises
    ------
    ValueError
        For ``workers < 1``.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be a positive integer, got {workers!r}")
    return cf.ProcessPoolExecutor(max_workers=workers, initializer=worker_init,
                                  initargs=(os.getpid(),))


def is_serial(executor: object) -> bool:
    """Whether ``executor`` asks for in-process evaluation.

    Parameters
    ----------
    executor : object
        A value of ``sweep(executor=...)``.

    Returns
    -------
    bool
        True for ``False`` and ``"serial"``.
    """
    return executor is False or (isinstance(executor, str) and executor == "serial")


def is_executor(executor: object) -> bool:
    """Whether ``executor`` is an accepted value of ``sweep(executor=...)``.

    Parameters
    ----------
    executor : object

    Returns
    -------
    bool
        True for ``None``, ``False``, ``"serial"``, a
        :class:`concurrent.futures.Executor` or any object with ``submit``
        (e.g. a Dask ``client.get_executor()``).
    """
    return (executor is None or is_serial(executor) or isinstance(executor, cf.Executor)
            or (not isinstance(executor, str) and hasattr(executor, "submit")))


def make_executor(executor: object, n_todo: int, harmonics: bool = False
                  ) -> tuple[cf.Executor | None, bool, str]:
    """Resolve the ``executor`` argument of :func:`rollslip_analytic.sweep`.

    Parameters
    ----------
    executor : concurrent.futures.Executor, None, False or "serial"
        ``None``: a :func:`process_pool` over ``min(os.cpu_count(), n_todo)``
        workers (in-process when at most one point is to be computed).
    n_todo : int
        Points still to be computed.
    harmonics : bool
        Whether the points have shear harmonics or a varying normal load: the pool's
        kernel compile (before the workers fork) then includes the harmonic run loop.

    Returns
    -------
    tuple
        ``(executor or None, owned, description)``: ``None`` means in-process;
        ``owned`` tells whether the caller must shut the executor down.

    Raises
    ------
    TypeError
        For anything else.
    """
    if not is_executor(executor):
        raise TypeError(f"executor must be a concurrent.futures.Executor, None, False or "
                        f"'serial', got {executor!r}")
    if is_serial(executor):
        return None, False, "serial"
    if executor is None:
        if n_todo <= 1:
            return None, False, "serial"
        workers = max(1, min(os.cpu_count() or 1, n_todo))
        # compiled (or loaded from the cache) once here: forked workers inherit it, and a
        # fresh cache is on disk for any other start method
        compile_kernel(harmonics=harmonics)
        return process_pool(workers), True, f"ProcessPoolExecutor({workers})"
    # is_executor accepted it: a cf.Executor or a duck-typed one with submit (e.g. Dask's).
    return cast(cf.Executor, executor), False, type(executor).__name__
