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

**No reference counting.**  Kernel functions take float arrays, index them and
return numbers; they never keep an array beyond the call, and only a few create
one.  So they are compiled without numba's reference counting of arrays
(``_nrt=False``): with it every call between compiled functions increments and
decrements the counts of its array arguments with atomic instructions, which
cost about a third of a segment.  A function that allocates an array (or
returns one) is declared ``@kernel(allocates=True)`` and keeps the counting
(numba refuses to compile an allocation without it, so a missing declaration
fails loudly; ``tests/test_layout.py`` also checks the declarations against the
sources).  Calls between the two kinds are safe: an allocating function frees
what it creates before it returns numbers, and a borrowed array stays alive in
its caller.

**Stale caches.**  numba keys a function's cached machine code on its own source
file only, but a kernel function inlines callees and constants from other
modules: after an edit of ``exact/_scan.py`` alone, the cached ``exact/_run.py``
code would still run the old scan.  So the kernel's cache files carry a digest
of every source the kernel is built from (:data:`KERNEL_SOURCES`); where the
digest stored next to a cache differs, that folder's kernel cache files are
deleted before numba reads them, and the kernel is compiled afresh.
"""

from __future__ import annotations

import glob
import hashlib
import os
import pathlib
from typing import Any, Callable, TypeVar

import numba

__all__ = ["kernel", "allocates", "JIT_ENABLED", "KERNEL_SOURCES", "kernel_digest"]

F = TypeVar("F", bound=Callable[..., Any])

#: Whether the kernel is compiled (``False`` under ``NUMBA_DISABLE_JIT=1``).
JIT_ENABLED = os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0")

_PKG = pathlib.Path(__file__).resolve().parent.parent
#: The sources the compiled kernel is built from (its functions, and the modules whose
#: constants it freezes at compile time), relative to the package.
KERNEL_SOURCES = ("model/*.py", "exact/*.py", "studies/metrics.py")

_DIGEST_FILE = "rollslip_kernel.digest"
_digest: str | None = None
_checked: set[str] = set()


def kernel_digest() -> str:
    """The SHA-256 of the kernel's sources (:data:`KERNEL_SOURCES`), computed once."""
    global _digest
    if _digest is None:
        h = hashlib.sha256()
        for pattern in KERNEL_SOURCES:
            for path in sorted(_PKG.glob(pattern)):
                h.update(path.relative_to(_PKG).as_posix().encode())
                h.update(path.read_bytes())
        _digest = h.hexdigest()
    return _digest


def _refresh(cache_dir: str, stem: str) -> None:
    """Delete ``stem``'s cache files in ``cache_dir`` if they were made from other
    kernel sources than these (once per folder and module)."""
    key = os.path.join(cache_dir, stem)
    if key in _checked:
        return
    _checked.add(key)
    stamp = os.path.join(cache_dir, f"{stem}.{_DIGEST_FILE}")
    digest = kernel_digest()
    try:
        with open(stamp, encoding="ascii") as fh:
            if fh.read().strip() == digest:
                return
    except OSError:
        pass
    try:
        for old in glob.glob(os.path.join(glob.escape(cache_dir), f"{glob.escape(stem)}.*.nb[ic]")):
            os.remove(old)
        os.makedirs(cache_dir, exist_ok=True)
        with open(stamp, "w", encoding="ascii") as fh:
            fh.write(digest + "\n")
    except OSError:     # a read-only or vanished folder: numba copes (or recompiles)
        pass


def kernel(func: F | None = None, *, allocates: bool = False) -> Any:
    """Compile ``func`` for the kernel (numba ``njit``, cached, no fastmath, without
    reference counting unless it ``allocates`` arrays; module docstring); the function
    itself when the JIT is disabled.  Use as ``@kernel`` or ``@kernel(allocates=True)``."""
    if func is None:
        return lambda f: kernel(f, allocates=allocates)
    disp = numba.njit(cache=True, nogil=True, _nrt=allocates)(func)
    if JIT_ENABLED:
        try:
            cache_dir = getattr(disp, "_cache")._cache_path
            stem = pathlib.Path(func.__code__.co_filename).stem
        except AttributeError:      # numba internals changed: no stale-cache guard
            pass
        else:
            _refresh(cache_dir, stem)
    return disp  # type: ignore[return-value]


def allocates(disp: Any) -> bool:
    """Whether the compiled kernel function ``disp`` was declared ``allocates=True``
    (it keeps numba's reference counting)."""
    return bool(getattr(disp, "targetoptions", {}).get("_nrt", True))
