"""One stretch of motion in a single regime: :class:`Segment`.

A segment is the unit both solvers report; a table-backed
:class:`~rollslip_analytic.solution.Solution` builds them on access, as views
of its arrays (``docs/model.md`` sections 5 and 6 for the regimes and their
switches).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..model.inputs import (check_member as _member, check_times as _real_times,
                            state_tuple as _state)
from ..model.params import finite_real
from ..model.regimes import Regime
from ..model.switching import EndReason, State4 as State

__all__ = ["Segment", "Dense"]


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
