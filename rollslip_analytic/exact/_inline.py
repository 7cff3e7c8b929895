"""Kernel helpers inlined into their callers (numba ``inline="always"``).

The extra harmonics' closed forms (:mod:`._harm`) are built from small functions
returning many values; compiled as separate functions, the calls between them cost
about a third of a segment.  :func:`inline_kernel` compiles a helper the way
:func:`rollslip_analytic.model.jit.kernel` does (no fastmath, cached), but inlined at
numba's IR level into every compiled caller, so its statements are the caller's own
(called from the interpreter it is an ordinary compiled function).  Its cache files
sit next to its module's and are refreshed with them by the kernel's stale-cache guard
(every module using it also holds ``kernel`` functions); with ``NUMBA_DISABLE_JIT=1``
it is the Python function itself.
"""

from __future__ import annotations

from typing import Any, Callable, TypeVar

import numba

__all__ = ["inline_kernel"]

F = TypeVar("F", bound=Callable[..., Any])


def inline_kernel(func: F) -> F:
    """``func`` compiled for inlining into the kernel's functions (module docstring)."""
    return numba.njit(cache=True, nogil=True, inline="always")(func)  # type: ignore[return-value]
