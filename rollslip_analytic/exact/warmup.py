"""The compiled kernel's first use: whether its machine code is cached, and compiling it.

numba compiles the kernel the first time it runs in an environment (tens of
seconds) and caches the machine code next to the sources (``__pycache__``, or
``NUMBA_CACHE_DIR``); later processes load it in well under a second.
:func:`kernel_cached` says which case a run is in (so a command line can say
once that it is compiling), :func:`compile_kernel` does the compiling up front
(e.g. before a process pool forks its workers, which then inherit it).
"""

from __future__ import annotations

import time
from typing import Any

from ..model.jit import JIT_ENABLED
from ..model.params import DiskParams

__all__ = ["kernel_cached", "compile_kernel"]


def kernel_cached() -> bool:
    """Whether the kernel's machine code is compiled in this process or cached on disk
    (always ``True`` with ``NUMBA_DISABLE_JIT=1``, where nothing is compiled)."""
    if not JIT_ENABLED:
        return True
    from . import _core, _run
    try:
        func: Any
        for func in (_run.run_chunk, _core.evaluate):
            if func.signatures:                     # compiled in this process
                continue
            # numba's cache index (a private API: any surprise counts as "not cached")
            if not func._cache._cache_file._load_index():
                return False
        return True
    except Exception:   # noqa: BLE001 - numba internals changed: assume a compile
        return False


def compile_kernel() -> float:
    """Compile (or load) the kernel by running a short roll-slip run and evaluating it.

    Returns
    -------
    float
        The wall time it took [s].
    """
    from .solver import solve
    wall = time.perf_counter()
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    sol = solve(p, 3.0 * p.period)
    sol([0.0, 0.5 * sol.t_end])
    return time.perf_counter() - wall
