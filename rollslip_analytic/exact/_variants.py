"""The kernel's run loop compiled twice from one source: with and without extra harmonics.

The run loop (:mod:`._run`), the event scan (:mod:`._scan`) and the bounds
(:mod:`._bounds`) serve both models: where a segment has extra harmonics
(``rc[RC_NH] != 0``) they branch to the harmonic closed forms of :mod:`._harm`.
Compiled once, every such branch is typed and compiled into the loop, which
doubles the kernel's first compile for a user who never uses harmonics.  So each
of these modules has the compile-time constant ``HARM = True`` and writes its
harmonic branches as ``if HARM and rc[RC_NH] != 0.0`` (or ``harm = HARM and
...``); :func:`plain_instances` compiles the functions that reach those branches
a second time from the same code, with ``HARM = False`` and their calls among
themselves bound to each other's plain instances.  numba prunes a branch on a
constant global before typing, so the harmonic closed forms are neither typed nor
compiled into the plain instances: the single-harmonic, constant-load model is
compiled alone, and the harmonic one only on first use
(:func:`rollslip_analytic.exact.warmup.compile_kernel`).

The two instances run the same statements wherever ``rc[RC_NH] == 0`` (the pruned
branches are exactly the ones not taken there), so the plain instance's results
are bit for bit the harmonic-capable one's on a model without harmonics
(``tests/exact/test_variants.py``).  The Python-side callers choose by the regime
table (:func:`has_harmonics`).

Interpreted (``NUMBA_DISABLE_JIT=1``) there is nothing to compile: the plain
instances are the functions themselves (their harmonic branches are the runtime
tests on ``rc[RC_NH]``), so a test that replaces a module's function still reaches
every caller.
"""

from __future__ import annotations

import types
from typing import Any, Callable

import numpy as np

from ..model.jit import JIT_ENABLED, allocates, kernel
from .layout import RC_NH

__all__ = ["plain_instances", "has_harmonics", "PLAIN_SUFFIX"]

#: Appended to the qualified name of a plain instance (its own numba cache files).
PLAIN_SUFFIX = "__plain"


def has_harmonics(RC: np.ndarray) -> bool:
    """Whether the regime table ``RC`` (:func:`.layout.regime_table`) has extra harmonics
    (every row has the same harmonic blocks)."""
    return bool(RC[0, RC_NH] != 0.0)


def plain_instances(namespace: dict[str, Any], names: tuple[str, ...],
                    **bound: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
    """Plain instances of the kernel functions ``names`` of a module (its ``globals()``
    ``namespace``, after they are defined): the same code with ``HARM = False``, each
    name bound to its own plain instance and the names of ``bound`` to the given
    functions (other modules' plain instances).  Returns ``{name: instance}``; the
    functions themselves when the JIT is disabled (module docstring)."""
    if not JIT_ENABLED:
        return {name: namespace[name] for name in names}
    glob = dict(namespace)
    glob["HARM"] = False
    glob.update(bound)
    out: dict[str, Callable[..., Any]] = {}
    for name in names:
        func = namespace[name].py_func
        copy = types.FunctionType(func.__code__, glob, func.__name__, func.__defaults__,
                                  func.__closure__)
        copy.__qualname__ = func.__qualname__ + PLAIN_SUFFIX
        copy.__doc__ = func.__doc__
        copy.__annotations__ = dict(func.__annotations__)
        out[name] = kernel(copy, allocates=allocates(namespace[name]))
    glob.update(out)
    return out
