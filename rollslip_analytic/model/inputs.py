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

import enum
import math
import numbers
import sys
from collections.abc import Mapping, Set
from typing import Any, TypeVar

import numpy as np

from .params import DiskParams, finite_real, is_real

__all__ = ["check_params", "check_count", "check_time_span", "check_state", "state_tuple", "check_times",
           "check_max_segments", "default_max_segments", "check_member"]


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


def check_count(name: str, value: Any, least: int) -> int:
    """``value`` as an ``int >= least``, or ``ValueError`` naming ``name``: any integer
    (Python or NumPy), never a boolean.

    Parameters
    ----------
    name : str
    value : object
    least : int

    Returns
    -------
    int
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral) \
            or value < least:
        raise ValueError(f"{name} must be an integer >= {least}, got {value!r}")
    return int(value)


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
    return ValueError(f"{name} must be four finite real numbers (x, x_dot, theta, theta_dot), "
                      f"got {_short_repr(y0, 160)}: {why}")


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
    return state_tuple(y0, name)


def state_tuple(y: Any, name: str) -> tuple[float, float, float, float]:
    """``y`` as four finite floats (:func:`check_state` without the default)."""
    if isinstance(y, np.ndarray):
        if y.dtype.kind not in "iuf":
            raise _state_error(name, y, f"an array of dtype {y.dtype} (need integer or float)")
        if y.shape != (4,):
            raise _state_error(name, y, f"an array of shape {y.shape}")
        items = [y[i] for i in range(4)]
    elif isinstance(y, (str, bytes, Mapping, Set)):
        raise _state_error(name, y, f"a {type(y).__name__}")
    else:
        try:
            items = list(y)
        except TypeError:
            raise _state_error(name, y, f"a {type(y).__name__}, not a sequence") from None
        if len(items) != 4:
            raise _state_error(name, y, f"{len(items)} elements")
    out = []
    for i, item in enumerate(items):
        try:
            out.append(finite_real(f"{name}[{i}]", item))
        except ValueError as exc:
            raise _state_error(name, y, str(exc)) from None
    return (out[0], out[1], out[2], out[3])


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


def _short_repr(value: Any, limit: int = 120) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 10] + " ... " + text[-5:]


def check_times(t: Any, name: str = "t") -> np.ndarray:
    """``t`` as a float64 array (0-d for a scalar), or ``ValueError`` naming ``name``.

    The contract for every method of :class:`~rollslip_analytic.solution.Solution`
    and :class:`~rollslip_analytic.solution.Segment` that takes times.

    Parameters
    ----------
    t : real number, real NumPy array or (nested) sequence of real numbers
        NumPy arrays must have an integer or floating dtype.
    name : str
        The argument's name in error messages.

    Returns
    -------
    numpy.ndarray
        Of dtype float64; ``t`` itself when it already is such an array.  NaN
        and range are not checked here (the caller knows its span).

    Raises
    ------
    ValueError
        For strings, booleans, ``None``, complex numbers, objects, arrays of
        other dtypes and integers beyond the float64 range.
    """
    if type(t) is float:
        return np.asarray(t)
    if isinstance(t, np.ndarray):
        if t.dtype.kind not in "iuf":
            raise ValueError(f"{name} must be real numbers, got an array of dtype {t.dtype}: "
                             f"{_short_repr(t)}")
        return t if t.dtype == np.float64 else t.astype(float)
    if not is_real(t):
        if isinstance(t, (str, bytes, bool, np.bool_, complex, np.complexfloating)) or t is None \
                or not hasattr(t, "__iter__"):
            raise ValueError(f"{name} must be a real number or an array of them, got "
                             f"{_short_repr(t)} ({type(t).__name__})")
        obj = np.asarray(t, dtype=object)
        bad = [v for v in obj.flat if not is_real(v)][:1]
        if bad:
            bad = bad[0]
            raise ValueError(f"{name} must be real numbers, got {_short_repr(bad)} "
                             f"({type(bad).__name__}) in {_short_repr(t)}")
    else:
        obj = t
    try:
        return np.asarray(obj, dtype=float)
    except OverflowError:   # a Python int beyond the float64 range
        raise ValueError(f"{name} overflows float64: {_short_repr(t)}") from None


_E = TypeVar("_E", bound=enum.Enum)


def check_member(name: str, kind: type[_E], value: Any) -> _E:
    """``kind(value)`` (a member or its value), else ``ValueError`` naming ``name``."""
    try:
        return kind(value)
    except ValueError:
        choices = ", ".join(repr(m.value) for m in kind)
        raise ValueError(f"{name} must be one of {choices}, got {value!r}") from None
