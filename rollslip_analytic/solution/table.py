"""The segments of a solution as plain arrays: :class:`SegmentTable`.

One row per segment, one frozen NumPy array per column.  Regimes and end
reasons are stored as ``int8`` codes (:data:`~rollslip_analytic.model.regimes.REGIME_CODE`,
:data:`~rollslip_analytic.model.switching.END_REASON_CODE`); ``coef`` holds the
per-segment coefficients a table dense output
(:class:`~rollslip_analytic.dense.TableDense`) evaluates from, with zero columns
for a solver that has none.  Validation is done once, on construction, over whole
columns.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..model.params import finite_real
from ..model.regimes import REGIME_BY_CODE, REGIME_CODE
from ..model.switching import END_REASON_BY_CODE, END_REASON_CODE
from .segment import Segment

__all__ = ["SegmentTable", "tiling_error"]

_COLUMNS = ("t_start", "t_end", "regime", "end_reason", "y_start", "y_end", "coef")


def tiling_error(starts: np.ndarray, ends: np.ndarray, t0: float | None = None,
                 t_end: float | None = None) -> str | None:
    """Why segments with these start and end times do not tile ``[t0, t_end]``, or ``None``.

    Gaps and overlaps between neighbours are reported first (the first one);
    then, if ``t0`` and ``t_end`` are given, a span that is not ``[t0, t_end]``.

    Parameters
    ----------
    starts, ends : numpy.ndarray of float, shape (n,)
    t0, t_end : float, optional

    Returns
    -------
    str or None
        The complete ``ValueError`` message, or ``None`` if they tile.
    """
    bad = np.flatnonzero(starts[1:] != ends[:-1])
    if bad.size:
        i = int(bad[0])
        kind = "a gap" if ends[i] < starts[i + 1] else "an overlap"
        where = (f"segment {i} ends at {float(ends[i])!r} but segment {i + 1} starts at "
                 f"{float(starts[i + 1])!r} ({kind})")
    elif t0 is not None and t_end is not None and (starts[0] != t0 or ends[-1] != t_end):
        where = (f"segments span [{float(starts[0])!r}, {float(ends[-1])!r}], not [t0, t_end] = "
                 f"[{t0!r}, {t_end!r}]")
    else:
        return None
    return f"segments must tile [t0, t_end] without gaps or overlaps: {where}"


def _column(name: str, value: Any, dtype: type, shape: tuple[int | None, ...]) -> np.ndarray:
    """``value`` as a frozen C-contiguous copy of ``dtype`` and ``shape`` (``None``: any)."""
    try:
        arr: np.ndarray = np.array(value, dtype=dtype, order="C")
    except (TypeError, ValueError) as exc:
        raise ValueError(f"SegmentTable column {name} must be an array of {np.dtype(dtype).name}, "
                         f"got {type(value).__name__} ({exc})") from None
    if arr.ndim != len(shape) or any(want is not None and got != want
                                     for got, want in zip(arr.shape, shape)):
        dims = ", ".join("n" if w is None else str(w) for w in shape)
        want_s = f"({dims},)" if len(shape) == 1 else f"({dims})"
        raise ValueError(f"SegmentTable column {name} must have shape {want_s}, got {arr.shape}")
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False)
class SegmentTable:
    """The segments of a solution, column by column (frozen arrays, validated once).

    Parameters
    ----------
    t_start, t_end : array_like of float, shape (n,)
        Segment start and end times [s], finite, ``t_start <= t_end``, each
        segment starting where the previous one ends.
    regime : array_like of int, shape (n,)
        Regime codes: ``0`` roll, ``1`` slip+, ``2`` slip-.
    end_reason : array_like of int, shape (n,)
        End-reason codes: ``0`` slip_onset, ``1`` stick, ``2`` reversal, ``3`` t_end.
    y_start, y_end : array_like of float, shape (n, 4)
        States ``(x, x_dot, theta, theta_dot)`` at the segment ends, finite.
    coef : array_like of float, shape (n, k), optional
        Per-segment coefficients of the dense output, finite; default ``k = 0``.

    Raises
    ------
    ValueError
        Naming the column: wrong shape or type, no rows, non-finite values,
        unknown codes, ``t_end < t_start``, or segments that do not tile.
    """

    # (annotated Any: array_like on input, a frozen ndarray once constructed)
    t_start: Any
    t_end: Any
    regime: Any
    end_reason: Any
    y_start: Any
    y_end: Any
    coef: Any = None   # default: shape (n, 0), set in __post_init__

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        ts = _column("t_start", self.t_start, np.float64, (None,))
        n = ts.shape[0]
        if n == 0:
            raise ValueError("a Solution needs at least one segment")
        set_(self, "t_start", ts)
        set_(self, "t_end", _column("t_end", self.t_end, np.float64, (n,)))
        set_(self, "y_start", _column("y_start", self.y_start, np.float64, (n, 4)))
        set_(self, "y_end", _column("y_end", self.y_end, np.float64, (n, 4)))
        coef = np.empty((n, 0)) if self.coef is None else self.coef
        set_(self, "coef", _column("coef", coef, np.float64, (n, None)))
        for name, codes in (("regime", REGIME_BY_CODE), ("end_reason", END_REASON_BY_CODE)):
            arr = _column(name, getattr(self, name), np.int8, (n,))
            bad = np.flatnonzero((arr < 0) | (arr >= len(codes)))
            if bad.size:
                raise ValueError(f"SegmentTable column {name}: row {int(bad[0])} has code "
                                 f"{int(arr[bad[0]])}, not one of 0..{len(codes) - 1} "
                                 f"({', '.join(str(c) for c in codes)})")
            set_(self, name, arr)
        for name in ("t_start", "t_end", "y_start", "y_end", "coef"):
            arr = getattr(self, name)
            fin = np.isfinite(arr)
            if not fin.all():
                row = int(np.flatnonzero(~fin.reshape(n, -1).all(axis=1))[0])
                raise ValueError(f"SegmentTable column {name}: row {row} is not finite "
                                 f"({arr[row].tolist()!r})")
        back = np.flatnonzero(self.t_end < self.t_start)
        if back.size:
            i = int(back[0])
            raise ValueError(f"segment times must satisfy t_start <= t_end, got "
                             f"t_start={float(self.t_start[i])!r}, t_end={float(self.t_end[i])!r} "
                             f"(segment {i})")
        msg = tiling_error(self.t_start, self.t_end)
        if msg:
            raise ValueError(msg)

    @classmethod
    def from_segments(cls, segments: Sequence[Segment],
                      coef: Any = None) -> "SegmentTable":
        """The table of a sequence of :class:`Segment` objects (their ``dense`` is not kept).

        Parameters
        ----------
        segments : sequence of Segment
        coef : array_like of float, shape (n, k), optional
            Coefficient columns to store alongside.

        Returns
        -------
        SegmentTable
        """
        rc, ec = REGIME_CODE, END_REASON_CODE
        return cls(t_start=[s.t_start for s in segments], t_end=[s.t_end for s in segments],
                   regime=[rc[s.regime] for s in segments],
                   end_reason=[ec[s.end_reason] for s in segments],
                   y_start=[s.y_start for s in segments], y_end=[s.y_end for s in segments],
                   coef=coef)

    @classmethod
    def _trusted(cls, **columns: np.ndarray) -> "SegmentTable":
        """A table of columns a solver produced and guarantees (right dtypes, shapes,
        finite, tiling): frozen in place, not copied, not checked again."""
        self = object.__new__(cls)
        for name in _COLUMNS:
            arr = columns[name]
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        return self

    def __len__(self) -> int:
        return int(self.t_start.shape[0])

    @property
    def nbytes(self) -> int:
        """Bytes held by the arrays."""
        return sum(getattr(self, c).nbytes for c in _COLUMNS)

    def same_segments(self, other: "SegmentTable") -> bool:
        """Whether both tables hold the same segments (all columns but ``coef``), as
        :class:`Segment` equality (which ignores the dense output) would say."""
        return all(np.array_equal(getattr(self, c), getattr(other, c)) for c in _COLUMNS[:-1])

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SegmentTable):
            return NotImplemented
        return self.same_segments(other) and np.array_equal(self.coef, other.coef)

    __hash__ = None  # type: ignore[assignment]  # arrays: mutable-looking, compared by value

    def __reduce__(self) -> tuple[Any, ...]:
        # the arrays, not views; re-validated (and frozen again) on unpickling
        return (SegmentTable, tuple(getattr(self, c) for c in _COLUMNS))

    def __repr__(self) -> str:
        return f"SegmentTable({len(self)} segments, {self.coef.shape[1]} coef columns)"


def check_span(method: Any, t0: Any, t_end: Any) -> tuple[float, float]:
    """The checked ``method`` and span, in the order (and with the messages) of the
    constructor's checks."""
    if not isinstance(method, str):
        raise ValueError(f"method must be a str, got {method!r}")
    t0f = finite_real("t0", t0)
    tef = finite_real("t_end", t_end)
    if not tef > t0f:
        raise ValueError(f"t_end must be greater than t0, got t_end={tef!r} <= t0={t0f!r}")
    return t0f, tef
