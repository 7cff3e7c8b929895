"""The compiler of the package's hot paths: one decorator, one policy.

The exact kernel (:mod:`rollslip_analytic.exact`) and the switching rulebook
are written once, in the subset of Python that numba compiles (functions of
floats, integers and float arrays; status codes instead of exceptions).
:func:`kernel` compiles such a function with numba's ``njit`` and an on-disk
cache (``cache=True``: a fresh process loads the machine code instead of
compiling it again).  With the environment variable ``NUMBA_DISABLE_JIT=1``
numba returns the function itself, so exactly the same source runs as plain
Python: the test suite checks that both give bit-identical segment lists.

No ``fastmath``: every operation is IEEE-754 double precision as written, so the
compiled code and the interpreter round identically (no contraction into
fused multiply-adds, no reassociation).  Integer powers are written as
products or ``math.pow`` (the interpreter and the compiler call the same
``pow``), never ``**`` on floats.
"""

from __future__ import annotations

import os
from typing import Any, Callable, TypeVar

import numba

__all__ = ["kernel", "JIT_ENABLED"]

F = TypeVar("F", bound=Callable[..., Any])

#: Whether the kernel is compiled (``False`` under ``NUMBA_DISABLE_JIT=1``).
JIT_ENABLED = os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0")


def kernel(func: F) -> F:
    """Compile ``func`` for the kernel (numba ``njit``, cached, no fastmath);
    the function itself when the JIT is disabled."""
    return numba.njit(cache=True, nogil=True)(func)  # type: ignore[return-value]
