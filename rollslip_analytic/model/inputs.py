"""Argument checks shared by every solver: one contract, one set of messages.

Each check raises ``ValueError`` naming the argument and the value it got,
before any work is done.  Both solvers (``solve`` and ``solve_ode``) call these,
so the same bad input gives the same error whichever method is asked.

Numbers are real numbers only: Python ``int`` and ``float``, NumPy integer and
floating scalars (and other :class:`numbers.Real`).  Strings (``"1.0"``),
booleans, ``None``, complex numbers and object arrays are refused, as are NaN,
infinities and values outside the float64 range.  The state convention
``(x, x_dot, theta, theta_dot)`` is that of ``docs/model.md`` section 2.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Set
from typing import Any

import numpy as np

from .params import DiskParams, finite_real

__all__ = ["check_params", "check_time_span", "check_state", "check_max_segments",
           "default_max_segments"]


def check_params(params: Any) -> DiskParams:
    """``params`` itself, or ``ValueError`` if it is not a :class:`DiskParams`.

    Parameters
    ----------
    params : object
        The value passed as the solver's ``params``.

    Returns
    -------
    DiskParams
    """
    if not isinstance(params, DiskParams):
        raise ValueError(f"params must be a DiskParams, got {type(params).__name__}")
    return params


def check_time_span(t0: Any, t_end: Any) -> tuple[float, float]:
    """``(t0, t_end)`` as floats, finite, with ``t_end > t0`` and a finite length.

    Parameters
    ----------
    t0, t_end : real number
        Start and end of the time span [s].

    Returns
    -------
    tuple of float
        ``(t0, t_end)``.

    Raises
    ------
    ValueError
        Naming ``t0`` or ``t_end`` for a value that is not a finite real number
        (see :func:`~rollslip_analytic.model.params.finite_real`), when
        ``t_end <= t0``, and when ``t_end - t0`` overflows float64.
    """
    t0f = finite_real("t0", t0)
    tef = finite_real("t_end", t_end)
    if not tef > t0f:
        raise ValueError(f"t_end must be greater than t0, got t_end={t_end!r} <= t0={t0!r}")
    if not math.isfinite(tef - t0f):
        raise ValueError(f"t_end - t0 overflows float64 (t0={t0!r}, t_end={t_end!r})")
    return t0f, tef


def _state_error(name: str, y0: Any, why: str) -> ValueError:
    shown = repr(y0)
    if len(shown) > 160:
        shown = shown[:150] + " ... " + shown[-5:]
    return ValueError(f"{name} must be four finite real numbers (x, x_dot, theta, theta_dot), "
                      f"got {shown}: {why}")


def check_state(params: DiskParams, y0: Any, name: str = "y0") -> tuple[float, float, float, float]:
    """``y0 = (x, x_dot, theta, theta_dot)`` as four floats; ``None`` is rest at ``x = L``.

    Parameters
    ----------
    params : DiskParams
        Gives ``L`` for the default state.
    y0 : sequence of 4 real numbers, 1-d real NumPy array of length 4, or None
        The state.  Array dtypes must be integer or floating; sequence
        elements must be real numbers (not strings, booleans, ``None`` or
        complex).
    name : str
        The argument's name in error messages.

    Returns
    -------
    tuple of 4 floats

    Raises
    ------
    ValueError
        Naming ``name``, the value and which element is wrong.
    """
    if y0 is None:
        return (params.L, 0.0, 0.0, 0.0)
    if isinstance(y0, np.ndarray):
        if y0.dtype.kind not in "iuf":
            raise _state_error(name, y0, f"an array of dtype {y0.dtype} (need integer or float)")
        if y0.shape != (4,):
            raise _state_error(name, y0, f"an array of shape {y0.shape}")
        items = [y0[i] for i in range(4)]
    elif isinstance(y0, (str, bytes, Mapping, Set)):
        raise _state_error(name, y0, f"a {type(y0).__name__}")
    else:
        try:
            items = list(y0)
        except TypeError:
            raise _state_error(name, y0, f"a {type(y0).__name__}, not a sequence") from None
        if len(items) != 4:
            raise _state_error(name, y0, f"{len(items)} elements")
    out = []
    for i, item in enumerate(items):
        try:
            out.append(finite_real(f"{name}[{i}]", item))
        except ValueError as exc:
            raise _state_error(name, y0, str(exc)) from None
    return tuple(out)


def check_max_segments(max_segments: Any) -> int:
    """A positive integer segment guard.

    Parameters
    ----------
    max_segments : int or NumPy integer
        At least 1; booleans are refused.

    Returns
    -------
    int
    """
    if isinstance(max_segments, (bool, np.bool_)) or \
            not (isinstance(max_segments, (int, np.integer)) and max_segments >= 1):
        raise ValueError(f"max_segments must be a positive integer, got {max_segments!r}")
    return int(max_segments)


def default_max_segments(params: DiskParams, span: float) -> int:
    """The default segment guard for a run of ``span`` seconds.

    ``10000`` plus 100 per period of the fastest time scale (rolling, slip or
    forcing) in the span.

    Parameters
    ----------
    params : DiskParams
    span : float
        ``t_end - t0`` [s], positive.

    Returns
    -------
    int
        At most ``sys.maxsize``.

    Raises
    ------
    ValueError
        When ``span`` times the fastest frequency is too large to give a segment
        count (it overflows float64 or exceeds ``sys.maxsize``); pass
        ``max_segments`` explicitly then.  Never ``OverflowError``.
    """
    freqs = [params.w_roll, math.sqrt(params.k / params.m)]
    if params.omega > 0.0:
        freqs.append(params.omega)
    fastest = max(freqs)
    periods = span * fastest / (2.0 * math.pi)
    count = 10_000 + 100 * periods
    if not count <= sys.maxsize:      # also catches inf and nan
        raise ValueError(
            f"the default max_segments is not representable as a segment count: a span of "
            f"{span!r} s at the fastest frequency {fastest!r} rad/s holds {periods!r} periods "
            f"(10000 + 100 per period > sys.maxsize = {sys.maxsize}); pass max_segments "
            f"explicitly")
    return int(count)
