"""Piecewise solutions: a list of regime segments, callable like scipy's ``OdeSolution``.

Both solvers of the package, the exact one (:func:`rollslip_analytic.solve`)
and the numerical cross-check (:func:`rollslip_analytic.numeric.solve_ode`),
return a :class:`Solution`; they differ only in what a segment's ``dense``
member is (closed-form coefficients, or scipy's dense output).

Rule at breakpoints
-------------------
The state ``(x, x', theta, theta')`` is continuous at every switch, so
``Solution(t)`` does not depend on which side of a breakpoint is taken (up to
the rounding of two closed forms at the same instant).  Quantities that jump,
the contact force, the power and the regime, take the **right limit** by
default (the segment that *starts* at ``t``), and the left limit with
``side="left"``.  At ``t0`` only the right limit and at ``t_end`` only the
left limit exist; they are used whatever ``side`` says.  Times outside
``[t0, t_end]`` raise ``ValueError``.
"""

from __future__ import annotations


import abc
import json
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from .model.params import DiskParams
from .model.switching import EndReason
from .model.regimes import Regime, contact_velocity as _vc, rolling_force as _rolling_force

__all__ = ["EndReason", "DenseOutput", "Segment", "Solution"]


class DenseOutput(abc.ABC):
    """The dense output of one segment: the state at any time inside it.

    Both solvers' segment objects implement it (the exact closed form, the ODE
    solver's wrapper of scipy's dense output), so :class:`Segment` and
    :class:`Solution` rely on this interface rather than on duck typing.

    Attributes
    ----------
    t_start, t_end : float
        The segment's time span [s]; ``__call__`` accepts times in it.
    """

    t_start: float
    t_end: float

    @abc.abstractmethod
    def __call__(self, t) -> np.ndarray:
        """State ``(x, x_dot, theta, theta_dot)`` at time(s) ``t`` in
        ``[t_start, t_end]``: shape ``(4,)`` for a scalar ``t``, ``(4, n)`` for a
        1-D array of ``n`` times."""


def _state_tuple(name: str, value) -> tuple[float, float, float, float]:
    if type(value) is tuple and len(value) == 4 and all(type(v) is float for v in value):
        return value
    arr = np.asarray(value, dtype=float)
    if arr.shape != (4,):
        raise ValueError(f"{name} must hold four numbers (x, x_dot, theta, theta_dot), got {value!r}")
    return tuple(float(v) for v in arr)


@dataclass(frozen=True)
class Segment:
    """One stretch of motion in a single regime.

    Attributes
    ----------
    regime : Regime
    t_start, t_end : float
        Start and end times [s], ``t_start < t_end`` (equality only for a
        degenerate zero-length run, which the solvers never produce).
    y_start, y_end : tuple of 4 floats
        State ``(x, x_dot, theta, theta_dot)`` at the two ends.
    end_reason : EndReason
    dense : callable
        ``dense(t)`` maps an array of times in ``[t_start, t_end]`` to an array
        of shape ``(4, n)``.  For the exact solver it is a
        :class:`~rollslip_analytic.closed_form.ClosedForm` holding the
        segment's closed-form coefficients; for ``solve_ode`` it wraps scipy's
        dense output.
    """

    regime: Regime
    t_start: float
    t_end: float
    y_start: tuple
    y_end: tuple
    end_reason: EndReason
    dense: Callable[[np.ndarray], np.ndarray] = field(repr=False, compare=False)

    def __post_init__(self) -> None:
        setattr_ = object.__setattr__
        if type(self.regime) is not Regime:
            setattr_(self, "regime", Regime(self.regime))
        if type(self.end_reason) is not EndReason:
            setattr_(self, "end_reason", EndReason(self.end_reason))
        setattr_(self, "y_start", _state_tuple("y_start", self.y_start))
        setattr_(self, "y_end", _state_tuple("y_end", self.y_end))
        if not (math.isfinite(self.t_start) and math.isfinite(self.t_end)) or self.t_end < self.t_start:
            raise ValueError(f"segment times must satisfy t_start <= t_end, got "
                             f"t_start={self.t_start!r}, t_end={self.t_end!r}")

    @classmethod
    def _trusted(cls, regime, t_start, t_end, y_start, y_end, end_reason, dense) -> "Segment":
        """Construct without validation (for the solvers, which pass checked floats)."""
        seg = object.__new__(cls)
        seg.__dict__.update(regime=regime, t_start=t_start, t_end=t_end, y_start=y_start,
                            y_end=y_end, end_reason=end_reason, dense=dense)
        return seg

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    @property
    def coefficients(self):
        """The closed-form coefficients (analytic segments), else ``None``."""
        return getattr(self.dense, "coefficients", None)

    def __call__(self, t):
        """State at time(s) ``t`` inside the segment: ``(4,)`` or ``(4, n)``."""
        t_arr = np.asarray(t, dtype=float)
        out = self.dense(np.atleast_1d(t_arr).ravel())
        return out[:, 0] if t_arr.ndim == 0 else out.reshape((4,) + t_arr.shape)

    def to_record(self) -> dict:
        """A JSON-friendly description (no dense output)."""
        return {
            "regime": self.regime.value,
            "t_start": self.t_start,
            "t_end": self.t_end,
            "y_start": list(self.y_start),
            "y_end": list(self.y_end),
            "end_reason": self.end_reason.value,
        }


@dataclass(frozen=True)
class Solution:
    """A piecewise solution on ``[t0, t_end]``.

    ``sol(t)`` returns the state: shape ``(4,)`` for a scalar ``t`` and
    ``(4,) + t.shape`` for an array, rows ``x, x_dot, theta, theta_dot``.
    See the module docstring for the rule at breakpoints.
    """

    params: DiskParams
    segments: tuple
    t0: float
    t_end: float
    method: str = "analytic"
    stats: Mapping[str, Any] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        segs = tuple(self.segments)
        if not segs:
            raise ValueError("a Solution needs at least one segment")
        object.__setattr__(self, "segments", segs)
        starts = np.array([s.t_start for s in segs], dtype=float)
        ends = np.array([s.t_end for s in segs], dtype=float)
        if starts[0] != self.t0 or ends[-1] != self.t_end or np.any(starts[1:] != ends[:-1]):
            bad = np.flatnonzero(starts[1:] != ends[:-1])
            where = (f"segment {bad[0]} ends at {ends[bad[0]]!r} but segment {bad[0] + 1} starts "
                     f"at {starts[bad[0] + 1]!r}") if bad.size else (
                f"segments span [{starts[0]!r}, {ends[-1]!r}], not [t0, t_end] = "
                f"[{self.t0!r}, {self.t_end!r}]")
            raise ValueError(f"segments must tile [t0, t_end] without gaps: {where}")
        object.__setattr__(self, "_starts", starts)
        object.__setattr__(self, "_ends", ends)

    # ------------------------------------------------------------------ structure
    @property
    def breakpoints(self) -> np.ndarray:
        """``t0``, every switching time, and ``t_end`` (length ``n_segments + 1``)."""
        return np.append(self._starts, self.t_end)

    @property
    def switch_times(self) -> np.ndarray:
        """The interior breakpoints (times of regime switches)."""
        return self._starts[1:].copy()

    @property
    def n_segments(self) -> int:
        return len(self.segments)

    @property
    def regimes(self) -> tuple:
        """The regime of every segment, in order."""
        return tuple(s.regime for s in self.segments)

    def regime_counts(self) -> dict:
        """Number of segments per regime value, e.g. ``{"roll": 3, "slip+": 2, "slip-": 1}``."""
        out = {r.value: 0 for r in Regime}
        for s in self.segments:
            out[s.regime.value] += 1
        return out

    @property
    def y_end(self) -> np.ndarray:
        """The final state."""
        return np.array(self.segments[-1].y_end)

    # ------------------------------------------------------------------ lookup
    def _as_times(self, t) -> np.ndarray:
        t_arr = np.asarray(t, dtype=float)
        if t_arr.size:
            if np.isnan(t_arr).any():
                raise ValueError("t contains NaN")
            lo, hi = np.min(t_arr), np.max(t_arr)
            if lo < self.t0 or hi > self.t_end:
                bad = lo if lo < self.t0 else hi
                raise ValueError(f"t={bad!r} is outside the solution's time span "
                                 f"[t0, t_end] = [{self.t0!r}, {self.t_end!r}]")
        return t_arr

    def segment_index(self, t, side: str = "right"):
        """Index of the segment used at time(s) ``t`` (see the breakpoint rule)."""
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        t_arr = self._as_times(t)
        if side == "right":
            idx = np.searchsorted(self._starts, t_arr, side="right") - 1
        else:
            idx = np.searchsorted(self._starts, t_arr, side="left") - 1
        idx = np.clip(idx, 0, len(self.segments) - 1)
        return int(idx) if t_arr.ndim == 0 else idx

    def _grouped(self, t, side, func, rows):
        """Apply ``func(segment, t_sub) -> (rows, n)`` per segment, vectorised.

        Times are sorted by segment once (no sort at all when they already are),
        so each segment is evaluated on one contiguous slice."""
        t_arr = self._as_times(t)
        flat = np.atleast_1d(t_arr).ravel()
        idx = np.atleast_1d(self.segment_index(flat, side=side))
        out = np.empty((rows, flat.size), dtype=float)
        if flat.size:
            ordered = bool(np.all(idx[1:] >= idx[:-1]))
            if ordered:
                ts, si = flat, idx
            else:
                order = np.argsort(idx, kind="stable")
                ts, si = flat[order], idx[order]
            cuts = np.flatnonzero(si[1:] != si[:-1]) + 1
            bounds = np.concatenate(([0], cuts, [si.size]))
            res = out if ordered else np.empty_like(out)
            segs = self.segments
            for a, b in zip(bounds[:-1].tolist(), bounds[1:].tolist()):
                res[:, a:b] = func(segs[si[a]], ts[a:b])
            if not ordered:
                out[:, order] = res
        if t_arr.ndim == 0:
            return out[:, 0]
        return out.reshape((rows,) + t_arr.shape)

    # ------------------------------------------------------------------ evaluation
    def __call__(self, t, side: str = "right") -> np.ndarray:
        return self._grouped(t, side, lambda seg, tt: seg.dense(tt), 4)

    def regime_at(self, t, side: str = "right"):
        """The regime at ``t``: a :class:`Regime` for scalar ``t``, an object array otherwise."""
        idx = self.segment_index(t, side=side)
        if np.ndim(idx) == 0:
            return self.segments[idx].regime
        table = np.array([s.regime for s in self.segments], dtype=object)
        return table[idx]

    def slip_sign(self, t, side: str = "right"):
        """``0`` while rolling, ``+1``/``-1`` while slipping, at time(s) ``t``."""
        idx = self.segment_index(t, side=side)
        table = np.array([s.regime.sign for s in self.segments], dtype=int)
        return int(table[idx]) if np.ndim(idx) == 0 else table[idx]

    def contact_velocity(self, t, side: str = "right"):
        """``vc = x' - R theta'`` (continuous; exactly 0 on rolling segments)."""
        p = self.params

        def f(seg, tt):
            if seg.regime is Regime.ROLL:
                return np.zeros((1, tt.size))
            y = seg.dense(tt)
            return _vc(p, y[1], y[3])[None, :]

        out = self._grouped(t, side, f, 1)
        return out[0]

    def contact_force(self, t, side: str = "right"):
        """The contact force ``P`` [N], positive toward -x: ``P_r`` while rolling,
        ``s mu_k m g`` while slipping.  It jumps at switches (see ``side``)."""
        p = self.params

        def f(seg, tt):
            if seg.regime is Regime.ROLL:
                y = seg.dense(tt)
                return _rolling_force(p, tt, y[0], y[1])[None, :]
            return np.full((1, tt.size), seg.regime.sign * p.kinetic_force)

        return self._grouped(t, side, f, 1)[0]

    def power(self, t, side: str = "right"):
        """Power dissipated at the contact, ``P vc`` [W]: ``mu_k m g |vc|`` while
        slipping (``P = s mu_k m g``, ``sign(vc) = s``), 0 while rolling."""
        return (self.params.kinetic_force * self.slip_sign(t, side=side)
                * self.contact_velocity(t, side=side))

    # ------------------------------------------------------------------ export
    def to_records(self) -> list:
        return [s.to_record() for s in self.segments]

    def to_json(self, **kwargs) -> str:
        doc = {
            "method": self.method,
            "params": self.params.to_dict(),
            "t0": self.t0,
            "t_end": self.t_end,
            "segments": self.to_records(),
        }
        return json.dumps(doc, **kwargs)

    def __repr__(self) -> str:
        counts = ", ".join(f"{k}: {v}" for k, v in self.regime_counts().items())
        return (f"Solution(method={self.method!r}, t=[{self.t0!r}, {self.t_end!r}], "
                f"{self.n_segments} segments ({counts}))")
