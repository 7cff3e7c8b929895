"""The compiled kernel's first use: whether its machine code is cached, and compiling it.

numba compiles the kernel the first time it runs in an environment and caches the
machine code next to the sources (``__pycache__``, or ``NUMBA_CACHE_DIR``); later
processes load it in well under a second.  The kernel is two compiled run loops from
one source (:mod:`._variants`): the single-harmonic, constant-load model's (a first
compile of about 15-25 s on a 2-core machine, import included;
``benchmarks/results/kernel``), and the harmonic-capable one, compiled only when a model
with shear harmonics or a varying normal load is first solved (about 30 s more).
:func:`kernel_cached` says which case a run is in (so a command line can say once that
it is compiling), :func:`compile_kernel` does the compiling up front (e.g. before a
process pool forks its workers, which then inherit it).
"""

from __future__ import annotations

import time
from typing import Any

from ..model.jit import JIT_ENABLED
from ..model.params import DiskParams

__all__ = ["kernel_cached", "compile_kernel"]

#: The extra loading of :func:`compile_kernel`'s harmonic run (3 shear, 3 normal-load
#: harmonics and a mean force: every harmonic branch of the kernel's run).
_HARMONIC_LOAD = {"F_mean": 0.0002,
                  "harmonics": ((2, 0.0006, 0.3), (3, 0.0004, -1.0), (5, 0.0002, 0.1)),
                  "normal_harmonics": ((1, 1.0, 0.0), (2, 0.8, 0.5), (4, 0.3, 0.0))}


def kernel_cached(harmonics: bool = False) -> bool:
    """Whether the kernel's machine code is compiled in this process or cached on disk
    (always ``True`` with ``NUMBA_DISABLE_JIT=1``, where nothing is compiled): the
    single-harmonic, constant-load model's run loop and dense evaluation, and with
    ``harmonics`` also the harmonic-capable ones."""
    if not JIT_ENABLED:
        return True
    from . import _core, _harm, _run
    funcs: list[Any] = [_run.run_chunk_plain, _core.evaluate]
    if harmonics:
        funcs += [_run.run_chunk, _harm.evaluate_x]
    try:
        for func in funcs:
            if func.signatures:                     # compiled in this process
                continue
            # numba's cache index (a private API: any surprise counts as "not cached")
            if not func._cache._cache_file._load_index():
                return False
        return True
    except Exception:   # noqa: BLE001 - numba internals changed: assume a compile
        return False


def compile_kernel(harmonics: bool = False) -> float:
    """Compile (or load) the kernel by running a short roll-slip run and evaluating it:
    the single-harmonic, constant-load model's run loop; with ``harmonics`` also the
    harmonic-capable one (a run with shear harmonics and a varying normal load).

    Returns
    -------
    float
        The wall time it took [s].
    """
    from .solver import solve
    wall = time.perf_counter()
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    runs = [p, p.replace(**_HARMONIC_LOAD)] if harmonics else [p]
    for q in runs:
        sol = solve(q, 3.0 * q.period)
        sol([0.0, 0.5 * sol.t_end])
    return time.perf_counter() - wall
