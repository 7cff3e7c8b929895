"""Piecewise solutions: a list of regime segments, callable like scipy's ``OdeSolution``.

Both solvers of the package, the exact one (:func:`rollslip_analytic.solve`)
and the numerical cross-check (:func:`rollslip_analytic.numeric.solve_ode`),
return a :class:`Solution`; they differ only in what a segment's ``dense``
member is (closed-form coefficients, or scipy's dense output).  The state
``(x, x_dot, theta, theta_dot)`` and the sign of the contact force are those
of ``docs/model.md`` section 2; the regimes and their switches are sections 5
and 6.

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

Times
-----
Methods taking times accept real numbers, real NumPy arrays and (nested)
lists of real numbers; strings, booleans, ``None``, complex numbers and
object arrays raise ``ValueError`` naming ``t``
(:func:`~rollslip_analytic.model.inputs.check_times`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Mapping

import numpy as np

from .dense import DenseOutput
from .model.inputs import check_params, check_member as _member, check_times as _real_times, state_tuple as _state
from .model.params import DiskParams, finite_real
from .model.forces import contact_velocity_array as _vc, rolling_force_array as _rolling_force
from .model.regimes import Regime
from .model.switching import EndReason, State4 as State

__all__ = ["EndReason", "DenseOutput", "Segment", "Solution"]


Dense = Callable[[np.ndarray], np.ndarray]          # times (n,) -> states (4, n)


def _state_tuple(name: str, value: Any) -> State:
    if type(value) is tuple and len(value) == 4 and all(type(v) is float for v in value):
        return value
    return _state(value, name)


@dataclass(frozen=True)
class Segment:
    """One stretch of motion in a single regime.

    Attributes
    ----------
    regime : Regime
        The regime of motion throughout the segment (a string such as
        ``"slip+"`` is converted).
    t_start, t_end : float
        Start and end times [s], ``t_start < t_end`` (equality only for a
        degenerate zero-length run, which the solvers never produce).
    y_start, y_end : tuple of 4 floats
        State ``(x, x_dot, theta, theta_dot)`` at the two ends.
    end_reason : EndReason
        Why the segment ended (a switching event or the end of the span).
    dense : callable
        ``dense(t)`` maps an array of times in ``[t_start, t_end]`` to an array
        of shape ``(4, n)``.  For the exact solver it is a
        :class:`~rollslip_analytic.exact.closed_form.ClosedForm` holding the
        segment's closed-form coefficients; for ``solve_ode`` it wraps scipy's
        dense output.

    Raises
    ------
    ValueError
        On construction, for an unknown regime or end reason, states that are
        not four finite reals, and times that are not finite reals with
        ``t_start <= t_end``.
    """

    regime: Regime
    t_start: float
    t_end: float
    y_start: State
    y_end: State
    end_reason: EndReason
    dense: Dense = field(repr=False, compare=False)

    def __post_init__(self) -> None:
        setattr_ = object.__setattr__
        if type(self.regime) is not Regime:
            setattr_(self, "regime", _member("regime", Regime, self.regime))
        if type(self.end_reason) is not EndReason:
            setattr_(self, "end_reason", _member("end_reason", EndReason, self.end_reason))
        setattr_(self, "y_start", _state_tuple("y_start", self.y_start))
        setattr_(self, "y_end", _state_tuple("y_end", self.y_end))
        setattr_(self, "t_start", finite_real("t_start", self.t_start))
        setattr_(self, "t_end", finite_real("t_end", self.t_end))
        if self.t_end < self.t_start:
            raise ValueError(f"segment times must satisfy t_start <= t_end, got "
                             f"t_start={self.t_start!r}, t_end={self.t_end!r}")

    @classmethod
    def _trusted(cls, regime: Regime, t_start: float, t_end: float, y_start: State,
                 y_end: State, end_reason: EndReason, dense: Dense) -> "Segment":
        """Construct without validation (for the solvers, which pass checked floats)."""
        seg = object.__new__(cls)
        seg.__dict__.update(regime=regime, t_start=t_start, t_end=t_end, y_start=y_start,
                            y_end=y_end, end_reason=end_reason, dense=dense)
        return seg

    @property
    def duration(self) -> float:
        """``t_end - t_start`` [s]."""
        return self.t_end - self.t_start

    @property
    def coefficients(self) -> Any:
        """The closed-form coefficients (analytic segments), else ``None``."""
        return getattr(self.dense, "coefficients", None)

    def __call__(self, t: Any) -> np.ndarray:
        """State at time(s) ``t`` inside the segment.

        Parameters
        ----------
        t : real number or array_like of real numbers
            Times in ``[t_start, t_end]`` [s] (the span is not checked).

        Returns
        -------
        numpy.ndarray
            Shape ``(4,)`` for a scalar ``t``, else ``(4,) + t.shape``.
        """
        t_arr = _real_times(t)
        out = self.dense(np.atleast_1d(t_arr).ravel())
        return out[:, 0] if t_arr.ndim == 0 else out.reshape((4,) + t_arr.shape)

    def to_record(self) -> dict[str, Any]:
        """A JSON-friendly description of the segment (no dense output).

        Returns
        -------
        dict
            ``regime`` and ``end_reason`` as their string values, ``t_start``,
            ``t_end`` as floats and ``y_start``, ``y_end`` as lists of four
            floats.
        """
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
    """A piecewise solution on ``[t0, t_end]``: frozen, validated on construction.

    ``sol(t)`` returns the state: shape ``(4,)`` for a scalar ``t`` and
    ``(4,) + t.shape`` for an array, rows ``x, x_dot, theta, theta_dot``.
    See the module docstring for the rule at breakpoints and the accepted
    times.

    Attributes
    ----------
    params : DiskParams
        The parameters the solution was computed for.
    segments : tuple of Segment
        The segments in time order; each starts where the previous one ends,
        the first at ``t0`` and the last ends at ``t_end``.
    t0, t_end : float
        The time span [s], ``t0 < t_end``.
    method : str
        ``"analytic"`` for the exact solver, the scipy method name for
        ``solve_ode``.
    stats : mapping
        Solver statistics (not compared, not exported).

    Raises
    ------
    ValueError
        Naming what is wrong: on construction, bad ``params``, segments,
        ``t0``/``t_end`` or segments that do not tile ``[t0, t_end]``; in the
        methods, bad times ``t`` (module docstring, "Times") or ``side``.
    """

    params: DiskParams
    segments: tuple[Segment, ...]
    t0: float
    t_end: float
    method: str = "analytic"
    stats: Mapping[str, Any] = field(default_factory=dict, compare=False)
    if TYPE_CHECKING:   # set in __post_init__; declared (not as fields) for the checker only
        _starts: np.ndarray = field(init=False, repr=False, compare=False)
        _ends: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_params(self.params)
        segs: tuple[Any, ...] = (tuple(self.segments) if hasattr(self.segments, "__iter__")
                                 else (self.segments,))   # a lone Segment is accepted too
        if not segs:
            raise ValueError("a Solution needs at least one segment")
        for i, seg in enumerate(segs):
            if not isinstance(seg, Segment):
                raise ValueError(f"segments[{i}] must be a Segment, got {type(seg).__name__}")
        if not isinstance(self.method, str):
            raise ValueError(f"method must be a str, got {self.method!r}")
        t0 = finite_real("t0", self.t0)
        t_end = finite_real("t_end", self.t_end)
        if not t_end > t0:
            raise ValueError(f"t_end must be greater than t0, got t_end={t_end!r} <= t0={t0!r}")
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "t_end", t_end)
        object.__setattr__(self, "segments", segs)
        starts = np.array([s.t_start for s in segs], dtype=float)
        ends = np.array([s.t_end for s in segs], dtype=float)
        if starts[0] != self.t0 or ends[-1] != self.t_end or np.any(starts[1:] != ends[:-1]):
            bad = np.flatnonzero(starts[1:] != ends[:-1])
            where = (f"segment {bad[0]} ends at {float(ends[bad[0]])!r} but segment {bad[0] + 1} "
                     f"starts at {float(starts[bad[0] + 1])!r} "
                     f"({'a gap' if ends[bad[0]] < starts[bad[0] + 1] else 'an overlap'})"
                     ) if bad.size else (
                f"segments span [{float(starts[0])!r}, {float(ends[-1])!r}], not [t0, t_end] = "
                f"[{self.t0!r}, {self.t_end!r}]")
            raise ValueError(f"segments must tile [t0, t_end] without gaps or overlaps: {where}")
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
        """The number of segments."""
        return len(self.segments)

    @property
    def regimes(self) -> tuple[Regime, ...]:
        """The regime of every segment, in order."""
        return tuple(s.regime for s in self.segments)

    def regime_counts(self) -> dict[str, int]:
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
    def _as_times(self, t: Any) -> np.ndarray:
        """``t`` as a float array inside ``[t0, t_end]``, or ``ValueError`` naming ``t``."""
        t_arr = _real_times(t)
        if t_arr.size:
            if np.isnan(t_arr).any():
                raise ValueError("t contains NaN")
            lo, hi = np.min(t_arr), np.max(t_arr)
            if lo < self.t0 or hi > self.t_end:
                bad = lo if lo < self.t0 else hi
                raise ValueError(f"t={bad!r} is outside the solution's time span "
                                 f"[t0, t_end] = [{self.t0!r}, {self.t_end!r}]")
        return t_arr

    def segment_index(self, t: Any, side: str = "right") -> int | np.ndarray:
        """Index of the segment used at time(s) ``t`` (see the breakpoint rule).

        Parameters
        ----------
        t : real number or array_like of real numbers
            Time(s) [s] in ``[t0, t_end]`` (module docstring, "Times").
        side : {"right", "left"}
            The limit taken at a breakpoint (module docstring, breakpoint rule).

        Returns
        -------
        int or numpy.ndarray of int
            An ``int`` for a scalar ``t``, else an array of ``t``'s shape.
        """
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        t_arr = self._as_times(t)
        idx = self._index(t_arr, side)
        return int(idx) if t_arr.ndim == 0 else idx

    def _index(self, t_arr: np.ndarray, side: str) -> np.ndarray:
        """:meth:`segment_index` of times already checked by :meth:`_as_times`."""
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        idx = np.searchsorted(self._starts, t_arr, side="right" if side == "right" else "left") - 1
        return np.clip(idx, 0, len(self.segments) - 1)

    def _grouped(self, t: Any, side: str,
                 func: Callable[[Segment, np.ndarray], np.ndarray], rows: int) -> np.ndarray:
        """Apply ``func(segment, t_sub) -> (rows, n)`` per segment, vectorised.

        Times are sorted by segment once (no sort at all when they already are),
        so each segment is evaluated on one contiguous slice."""
        t_arr = self._as_times(t)
        flat = np.atleast_1d(t_arr).ravel()
        idx = np.atleast_1d(self._index(flat, side))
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
    def __call__(self, t: Any, side: str = "right") -> np.ndarray:
        """The state ``(x, x_dot, theta, theta_dot)`` at time(s) ``t``.

        Parameters
        ----------
        t : real number or array_like of real numbers
            Time(s) [s] in ``[t0, t_end]`` (module docstring, "Times").
        side : {"right", "left"}
            The limit taken at a breakpoint (module docstring, breakpoint rule);
            the state is continuous, so it matters only at rounding level.

        Returns
        -------
        numpy.ndarray
            Shape ``(4,)`` for a scalar ``t``, else ``(4,) + t.shape``.
        """
        return self._grouped(t, side, lambda seg, tt: seg.dense(tt), 4)

    def regime_at(self, t: Any, side: str = "right") -> Regime | np.ndarray:
        """The regime at time(s) ``t`` (it jumps at switches: see ``side``).

        Parameters
        ----------
        t, side
            Time(s) [s] in ``[t0, t_end]`` and the breakpoint side, as for :meth:`__call__`.

        Returns
        -------
        Regime or numpy.ndarray
            A :class:`Regime` for a scalar ``t``, else an object array of them.
        """
        idx = self.segment_index(t, side=side)
        if np.ndim(idx) == 0:
            return self.segments[idx].regime
        table = np.array([s.regime for s in self.segments], dtype=object)
        return table[idx]

    def slip_sign(self, t: Any, side: str = "right") -> int | np.ndarray:
        """``0`` while rolling, ``+1``/``-1`` while slipping, at time(s) ``t``.

        Parameters
        ----------
        t, side
            Time(s) [s] in ``[t0, t_end]`` and the breakpoint side, as for :meth:`__call__`.

        Returns
        -------
        int or numpy.ndarray of int
            An ``int`` for a scalar ``t``, else an array of ``t``'s shape.
        """
        idx = self.segment_index(t, side=side)
        table = np.array([s.regime.sign for s in self.segments], dtype=int)
        return int(table[idx]) if np.ndim(idx) == 0 else table[idx]

    def contact_velocity(self, t: Any, side: str = "right") -> float | np.ndarray:
        """The contact velocity ``vc = x' - R theta'`` [m/s] at time(s) ``t``.

        ``vc`` is continuous; it is exactly 0 on rolling segments.

        Parameters
        ----------
        t, side
            Time(s) [s] in ``[t0, t_end]`` and the breakpoint side, as for :meth:`__call__`.

        Returns
        -------
        numpy.ndarray
            A NumPy float for a scalar ``t``, else an array of ``t``'s shape.
        """
        p = self.params

        def f(seg: Segment, tt: np.ndarray) -> np.ndarray:
            if seg.regime is Regime.ROLL:
                return np.zeros((1, tt.size))
            y = seg.dense(tt)
            return _vc(p, y[1], y[3])[None, :]

        out = self._grouped(t, side, f, 1)
        return out[0]

    def contact_force(self, t: Any, side: str = "right") -> float | np.ndarray:
        """The contact force ``P`` [N] at time(s) ``t``, positive toward ``-x``:
        ``P_r`` while rolling, ``s mu_k m g`` while slipping in direction ``s``
        (``docs/model.md`` section 3); it jumps at switches.  Arguments and return
        as for :meth:`contact_velocity`."""
        p = self.params

        def f(seg: Segment, tt: np.ndarray) -> np.ndarray:
            if seg.regime is Regime.ROLL:
                y = seg.dense(tt)
                return _rolling_force(p, tt, y[0], y[1])[None, :]
            return np.full((1, tt.size), seg.regime.sign * p.kinetic_force)

        return self._grouped(t, side, f, 1)[0]

    def power(self, t: Any, side: str = "right") -> float | np.ndarray:
        """Power dissipated at the contact, ``P vc`` [W], at time(s) ``t``:
        ``mu_k m g |vc|`` while slipping (``P = s mu_k m g``, ``sign(vc) = s``), 0
        while rolling; it jumps at switches.  Arguments and return as for
        :meth:`contact_velocity`."""
        p = self.params

        def f(seg: Segment, tt: np.ndarray) -> np.ndarray:
            if seg.regime is Regime.ROLL:
                return np.zeros((1, tt.size))
            y = seg.dense(tt)
            return ((p.kinetic_force * seg.regime.sign) * _vc(p, y[1], y[3]))[None, :]

        return self._grouped(t, side, f, 1)[0]

    # ------------------------------------------------------------------ export
    def to_records(self) -> list[dict[str, Any]]:
        """Every segment's :meth:`Segment.to_record`, in time order.

        Returns
        -------
        list of dict
            JSON-friendly; no dense output, so a solution cannot be evaluated
            again from its records.
        """
        return [s.to_record() for s in self.segments]

    def to_json(self, **kwargs: Any) -> str:
        """The solution as a JSON document.

        Parameters
        ----------
        **kwargs
            Passed to :func:`json.dumps` (e.g. ``indent=2``).

        Returns
        -------
        str
            An object with ``method``, ``params`` (:meth:`DiskParams.to_dict`,
            so :meth:`DiskParams.from_dict` rebuilds them), ``t0``, ``t_end``
            and ``segments`` (:meth:`to_records`).
        """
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
