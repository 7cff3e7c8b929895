"""Argument checks shared by every solver: one contract, one set of messages.

Each check raises ``ValueError`` naming the argument and the value it got,
before any work is done.  Both solvers (``solve`` and ``solve_ode``) call these,
so the same bad input gives the same error whichever method is asked.
"""

from __future__ import annotations

import math

import numpy as np

from .params import DiskParams, finite_real

__all__ = ["check_params", "check_time_span", "check_state", "check_max_segments",
           "default_max_segments"]


def check_params(params) -> DiskParams:
    """``params`` itself, or ``ValueError`` if it is not a :class:`DiskParams`."""
    if not isinstance(params, DiskParams):
        raise ValueError(f"params must be a DiskParams, got {type(params).__name__}")
    return params


def check_time_span(t0, t_end) -> tuple[float, float]:
    """``(t0, t_end)`` as floats, finite, with ``t_end > t0``."""
    t0f = finite_real("t0", t0)
    tef = finite_real("t_end", t_end)
    if not tef > t0f:
        raise ValueError(f"t_end must be greater than t0, got t_end={t_end!r} <= t0={t0!r}")
    return t0f, tef


def check_state(params: DiskParams, y0, name: str = "y0") -> tuple[float, float, float, float]:
    """``y0 = (x, x_dot, theta, theta_dot)`` as four floats; ``None`` is rest at ``x = L``."""
    if y0 is None:
        return (params.L, 0.0, 0.0, 0.0)
    try:
        arr = np.asarray(y0, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be four finite numbers (x, x_dot, theta, theta_dot), "
                         f"got {y0!r}") from None
    if arr.shape != (4,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be four finite numbers (x, x_dot, theta, theta_dot), "
                         f"got {y0!r}")
    return tuple(float(v) for v in arr)


def check_max_segments(max_segments) -> int:
    """A positive integer segment guard."""
    if isinstance(max_segments, (bool, np.bool_)) or \
            not (isinstance(max_segments, (int, np.integer)) and max_segments >= 1):
        raise ValueError(f"max_segments must be a positive integer, got {max_segments!r}")
    return int(max_segments)


def default_max_segments(params: DiskParams, span: float) -> int:
    """The default segment guard: ``10000`` plus 100 per period of the fastest
    time scale (rolling, slip or forcing) in a span of ``span`` seconds."""
    freqs = [params.w_roll, math.sqrt(params.k / params.m)]
    if params.omega > 0.0:
        freqs.append(params.omega)
    periods = span * max(freqs) / (2.0 * math.pi)
    return int(10_000 + 100 * periods)
