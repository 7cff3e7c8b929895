"""The piecewise solution: :class:`Solution`, callable like scipy's ``OdeSolution``.

Structure (breakpoints, regimes, end reasons, end states) always lives in a
:class:`~rollslip_analytic.solution.SegmentTable`; evaluation goes through the
table's :class:`~rollslip_analytic.dense.TableDense` (the exact solver) or,
for a solution built from :class:`Segment` objects (the numerical check),
through each segment's own ``dense`` callable.  The rule at breakpoints and the
accepted times are in the package docstring (:mod:`rollslip_analytic.solution`).
"""

from __future__ import annotations

import bisect
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from ..dense import TableDense, resolve_table_dense
from ..model.inputs import check_params, check_times as _real_times
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE, Regime
from . import export
from .segment import Segment
from .table import SegmentTable, check_span, tiling_error
from .contact import SIGN_OF_CODE, contact_quantity
from .views import SegmentViews

__all__ = ["Solution"]

#: The Regime of each regime code (``REGIME_BY_CODE``), for array lookups.
_REGIME_OBJ = np.array(REGIME_BY_CODE, dtype=object)
_SCALAR_TYPES = (float, np.float64)


class Solution:
    """A piecewise solution on ``[t0, t_end]``: frozen, validated on construction.

    ``sol(t)`` returns the state: shape ``(4,)`` for a scalar ``t`` and
    ``(4,) + t.shape`` for an array, rows ``x, x_dot, theta, theta_dot``.
    See :mod:`rollslip_analytic.solution` for the rule at breakpoints and the
    accepted times.

    Parameters
    ----------
    params : DiskParams
        The parameters the solution was computed for.
    segments : sequence of Segment
        The segments in time order (a lone :class:`Segment` is accepted too);
        each starts where the previous one ends, the first at ``t0`` and the
        last ends at ``t_end``.  (:meth:`from_table` builds a solution from
        arrays instead.)
    t0, t_end : float
        The time span [s], ``t0 < t_end``.
    method : str
        ``"analytic"`` for the exact solver, the scipy method name for
        ``solve_ode``.
    stats : mapping, optional
        Solver statistics (not compared, not exported).

    Attributes
    ----------
    params, t0, t_end, method, stats
        As given (times as floats).
    segments : sequence of Segment
        The given tuple; for a table-backed solution a
        :class:`~rollslip_analytic.solution.views.SegmentViews`, which builds
        each segment on access (it compares equal to the tuple of the same
        segments).
    table : SegmentTable
        The segments as arrays.

    Raises
    ------
    ValueError
        Naming what is wrong: on construction, bad ``params``, segments,
        ``t0``/``t_end`` or segments that do not tile ``[t0, t_end]``; in the
        methods, bad times ``t`` or ``side``.
    """

    __slots__ = ("params", "t0", "t_end", "method", "stats", "_table", "_dense", "_segs",
                 "_views", "_mv", "__weakref__")

    params: DiskParams
    t0: float
    t_end: float
    method: str
    stats: Mapping[str, Any]
    _table: SegmentTable
    _dense: TableDense | None
    _segs: tuple[Segment, ...] | None
    _views: SegmentViews | None
    _mv: memoryview

    def __init__(self, params: DiskParams, segments: Iterable[Segment] | Segment, t0: float,
                 t_end: float, method: str = "analytic",
                 stats: Mapping[str, Any] | None = None) -> None:
        check_params(params)
        segs: tuple[Any, ...] = (tuple(segments) if hasattr(segments, "__iter__")
                                 else (segments,))
        if not segs:
            raise ValueError("a Solution needs at least one segment")
        for i, seg in enumerate(segs):
            if not isinstance(seg, Segment):
                raise ValueError(f"segments[{i}] must be a Segment, got {type(seg).__name__}")
        t0f, tef = check_span(method, t0, t_end)
        table = SegmentTable.from_segments(segs)
        self._init(params, table, t0f, tef, method, stats, None, segs)

    @classmethod
    def from_table(cls, params: DiskParams, table: SegmentTable, t0: float, t_end: float,
                   method: str = "analytic", dense: TableDense | str = "closed-form",
                   stats: Mapping[str, Any] | None = None) -> "Solution":
        """A solution backed by arrays, evaluated by a table dense output.

        Parameters
        ----------
        params : DiskParams
        table : SegmentTable
            The segments; they must tile ``[t0, t_end]``.
        t0, t_end : float
            The time span [s].
        method : str
        dense : TableDense or str
            The evaluator, or its registered name
            (:func:`~rollslip_analytic.dense.table_dense`); its ``coef_names``
            must match the number of ``table.coef`` columns.
        stats : mapping, optional

        Returns
        -------
        Solution

        Raises
        ------
        ValueError
            As the constructor, and for an unknown ``dense`` or a ``coef`` of the
            wrong width.
        """
        check_params(params)
        if not isinstance(table, SegmentTable):
            raise ValueError(f"table must be a SegmentTable, got {type(table).__name__}")
        dense_obj = resolve_table_dense(dense, table.coef.shape[1])
        t0f, tef = check_span(method, t0, t_end)
        self = object.__new__(cls)
        self._init(params, table, t0f, tef, method, stats, dense_obj, None)
        return self

    @classmethod
    def _trusted_table(cls, params: DiskParams, table: SegmentTable, t0: float, t_end: float,
                       method: str, dense: TableDense, stats: Mapping[str, Any]) -> "Solution":
        """:meth:`from_table` without the checks, for a solver whose table tiles
        ``[t0, t_end]`` by construction (its parameters checked before the run)."""
        self = object.__new__(cls)
        self._init(params, table, t0, t_end, method, stats, dense, None, check=False)
        return self

    def _init(self, params: DiskParams, table: SegmentTable, t0: float, t_end: float,
              method: str, stats: Mapping[str, Any] | None, dense: TableDense | None,
              segs: tuple[Segment, ...] | None, check: bool = True) -> None:
        msg = tiling_error(table.t_start, table.t_end, t0, t_end) if check else None
        if msg:
            raise ValueError(msg)
        views = None if dense is None else SegmentViews(params, table, dense)
        starts: Any = table.t_start
        set_ = object.__setattr__
        for name, value in (("params", params), ("t0", t0), ("t_end", t_end), ("method", method),
                            ("stats", {} if stats is None else stats), ("_table", table),
                            ("_dense", dense), ("_segs", segs), ("_views", views),
                            ("_mv", memoryview(starts))):   # bisect-able, floats out
            set_(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Solution is frozen: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Solution is frozen: cannot delete {name!r}")

    # ------------------------------------------------------------------ structure
    @property
    def segments(self) -> Sequence[Segment]:
        """The segments in time order (module docstring of :class:`Solution`)."""
        return self._segs if self._segs is not None else self._views  # type: ignore[return-value]

    @property
    def table(self) -> SegmentTable:
        """The segments as frozen arrays."""
        return self._table

    @property
    def dense(self) -> TableDense | None:
        """The table dense output, or ``None`` for a solution built from segments."""
        return self._dense

    @property
    def breakpoints(self) -> np.ndarray:
        """``t0``, every switching time, and ``t_end`` (length ``n_segments + 1``)."""
        return np.append(self._table.t_start, self.t_end)

    @property
    def switch_times(self) -> np.ndarray:
        """The interior breakpoints (times of regime switches)."""
        return self._table.t_start[1:].copy()

    @property
    def n_segments(self) -> int:
        """The number of segments."""
        return len(self._table)

    @property
    def regimes(self) -> tuple[Regime, ...]:
        """The regime of every segment, in order."""
        return tuple(REGIME_BY_CODE[c] for c in self._table.regime.tolist())

    def regime_counts(self) -> dict[str, int]:
        """Number of segments per regime value, e.g. ``{"roll": 3, "slip+": 2, "slip-": 1}``."""
        counts = np.bincount(self._table.regime, minlength=len(REGIME_BY_CODE)).tolist()
        return {r.value: counts[c] for c, r in enumerate(REGIME_BY_CODE)}

    @property
    def y_end(self) -> np.ndarray:
        """The final state."""
        return np.array(self._table.y_end[-1])

    # ------------------------------------------------------------------ lookup
    def _as_times(self, t: Any) -> np.ndarray:
        """``t`` as a float array inside ``[t0, t_end]``, or ``ValueError`` naming ``t``."""
        t_arr = _real_times(t)
        if t_arr.size:
            if np.isnan(t_arr).any():
                raise ValueError("t contains NaN")
            lo, hi = np.min(t_arr), np.max(t_arr)
            if lo < self.t0 or hi > self.t_end:
                self._outside(lo if lo < self.t0 else hi)
        return t_arr

    def _outside(self, bad: Any) -> None:
        raise ValueError(f"t={bad!r} is outside the solution's time span "
                         f"[t0, t_end] = [{self.t0!r}, {self.t_end!r}]")

    def _scalar(self, t: Any, side: str) -> int:
        """Segment index of a float ``t`` (the short path: no arrays), checked."""
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        if t != t:
            raise ValueError("t contains NaN")
        if t < self.t0 or t > self.t_end:
            self._outside(t)
        mv = self._mv
        i = (bisect.bisect_right if side == "right" else bisect.bisect_left)(mv, t) - 1
        return 0 if i < 0 else min(i, len(mv) - 1)

    def _index(self, t_arr: np.ndarray, side: str) -> np.ndarray:
        """Segment indices of times already checked by :meth:`_as_times`."""
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        idx = np.searchsorted(self._table.t_start, t_arr,
                              side="right" if side == "right" else "left") - 1
        return np.clip(idx, 0, len(self._table) - 1)

    def segment_index(self, t: Any, side: str = "right") -> int | np.ndarray:
        """Index of the segment used at time(s) ``t`` (see the breakpoint rule).

        Parameters
        ----------
        t : real number or array_like of real numbers
            Time(s) [s] in ``[t0, t_end]``.
        side : {"right", "left"}
            The limit taken at a breakpoint.

        Returns
        -------
        int or numpy.ndarray of int
            An ``int`` for a scalar ``t``, else an array of ``t``'s shape.
        """
        if type(t) in _SCALAR_TYPES:
            return self._scalar(t, side)
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        t_arr = self._as_times(t)
        idx = self._index(t_arr, side)
        return int(idx) if t_arr.ndim == 0 else idx

    def _sorted(self, t: Any, side: str
                ) -> tuple[tuple[int, ...], np.ndarray, np.ndarray, np.ndarray | None]:
        """``(shape of t, times, segment indices, order)``: the times flattened and
        grouped by segment (``order`` the permutation applied, ``None`` if they were)."""
        if type(t) in _SCALAR_TYPES:
            return (), np.array([float(t)]), np.array([self._scalar(t, side)], dtype=np.intp), None
        t_arr = self._as_times(t)
        flat = np.atleast_1d(t_arr).ravel()
        idx = np.atleast_1d(self._index(flat, side))
        order = None
        if flat.size > 1 and not bool(np.all(idx[1:] >= idx[:-1])):
            # stable: a radix sort on 16-bit keys (10x faster than on intp) when they fit
            key = idx.astype(np.uint16) if len(self._table) <= 65536 else idx
            order = np.argsort(key, kind="stable")
            flat, idx = flat[order], idx[order]
        return t_arr.shape, flat, idx, order

    @staticmethod
    def _unsorted(res: np.ndarray, order: np.ndarray | None, shape: tuple[int, ...]) -> Any:
        """``res`` (last axis in grouped order) back in the order and shape of ``t``."""
        if order is not None:
            out = np.empty_like(res)
            out[..., order] = res
            res = out
        res = res.reshape(res.shape[:-1] + shape)
        return res[()] if res.ndim == 0 else res

    def states_in(self, idx: np.ndarray, ts: np.ndarray) -> np.ndarray:
        """States ``(4, m)`` at times ``ts`` inside the segments ``idx`` (grouped by segment;
        the times are not checked): one call of the table evaluator, where there is one."""
        if ts.size == 0:
            return np.empty((4, 0))
        if self._dense is not None:
            return self._dense.evaluate(self.params, self._table, idx, ts)
        out = np.empty((4, ts.size))
        cuts = (np.flatnonzero(idx[1:] != idx[:-1]) + 1).tolist()
        segs = self._segs
        assert segs is not None
        for a, b in zip([0] + cuts, cuts + [ts.size]):
            out[:, a:b] = segs[idx[a]].dense(ts[a:b])
        return out

    # ------------------------------------------------------------------ evaluation
    def __call__(self, t: Any, side: str = "right") -> np.ndarray:
        """The state ``(x, x_dot, theta, theta_dot)`` at time(s) ``t``.

        Parameters
        ----------
        t : real number or array_like of real numbers
            Time(s) [s] in ``[t0, t_end]``.
        side : {"right", "left"}
            The limit taken at a breakpoint; the state is continuous, so it
            matters only at rounding level.

        Returns
        -------
        numpy.ndarray
            Shape ``(4,)`` for a scalar ``t``, else ``(4,) + t.shape``.
        """
        if type(t) in _SCALAR_TYPES:        # the short path
            i = self._scalar(t, side)
            return self.states_in(np.array([i]), np.array([t], dtype=float))[:, 0]
        shape, ts, idx, order = self._sorted(t, side)
        return self._unsorted(self.states_in(idx, ts), order, shape)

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
        codes = self._table.regime[idx]
        return REGIME_BY_CODE[codes] if np.ndim(idx) == 0 else _REGIME_OBJ[codes]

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
        signs = SIGN_OF_CODE[self._table.regime[idx]]
        return int(signs) if np.ndim(idx) == 0 else signs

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
        return contact_quantity(self, t, side, "vc")  # type: ignore[no-any-return]

    def contact_force(self, t: Any, side: str = "right") -> float | np.ndarray:
        """The contact force ``P`` [N] at time(s) ``t``, positive toward ``-x``:
        ``P_r`` while rolling, ``s mu_k m g`` while slipping in direction ``s``
        (``docs/model.md`` section 3); it jumps at switches.  Arguments and return
        as for :meth:`contact_velocity`."""
        return contact_quantity(self, t, side, "force")  # type: ignore[no-any-return]

    def power(self, t: Any, side: str = "right") -> float | np.ndarray:
        """Power dissipated at the contact, ``P vc`` [W], at time(s) ``t``:
        ``mu_k m g |vc|`` while slipping (``P = s mu_k m g``, ``sign(vc) = s``), 0
        while rolling; it jumps at switches.  Arguments and return as for
        :meth:`contact_velocity`."""
        return contact_quantity(self, t, side, "power")  # type: ignore[no-any-return]

    # ------------------------------------------------------------------ export
    def to_records(self) -> list[dict[str, Any]]:
        """Every segment's :meth:`Segment.to_record`, in time order.

        Returns
        -------
        list of dict
            JSON-friendly; no dense output (:meth:`to_json` has the coefficients).
        """
        return export.records(self._table)

    def to_json(self, **kwargs: Any) -> str:
        """The solution as a JSON document, which :meth:`from_json` reads back.

        Parameters
        ----------
        **kwargs
            Passed to :func:`json.dumps` (e.g. ``indent=2``).

        Returns
        -------
        str
            ``method``, ``params`` (:meth:`DiskParams.to_dict`), ``t0``, ``t_end``,
            ``segments`` (:meth:`to_records`), ``dense`` (the table dense output's
            name; ``null`` for a solution built from segments) and ``table``
            (every column of :attr:`table`, codes for the regimes and end
            reasons, and ``coef_names``).
        """
        return export.to_json(self, **kwargs)

    @classmethod
    def from_json(cls, text: str) -> "Solution":
        """The solution of a :meth:`to_json` document, table-backed and evaluating bit
        for bit as the exported one (``stats`` are not exported: they come back empty).

        Raises ``ValueError`` for a document that is not a solution, one exported
        without a table dense output, or a dense name nothing is registered under.
        """
        return export.from_json(cls, text)

    def to_dataframe(self) -> Any:
        """One row per segment as a :class:`pandas.DataFrame` (the ``dataframe`` extra).

        Columns ``regime``, ``end_reason`` (categorical), ``t_start``, ``t_end``,
        ``duration``, the states ``x_start``, ..., ``theta_dot_end`` and one per
        coefficient (the dense output's ``coef_names``).  Raises ``ImportError``
        without pandas.
        """
        return export.to_dataframe(self)

    def __reduce__(self) -> tuple[Any, ...]:
        # the arrays (and the dense output's name), never the segment views
        return (export.rebuild, export.pickle_state(self))

    # ------------------------------------------------------------------ comparison
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Solution):
            return NotImplemented
        return (self.params == other.params and self.t0 == other.t0
                and self.t_end == other.t_end and self.method == other.method
                and self._table.same_segments(other._table))

    def __hash__(self) -> int:
        return hash((self.params, self.t0, self.t_end, self.method, len(self._table)))

    def __repr__(self) -> str:
        counts = ", ".join(f"{k}: {v}" for k, v in self.regime_counts().items())
        return (f"Solution(method={self.method!r}, t=[{self.t0!r}, {self.t_end!r}], "
                f"{self.n_segments} segments ({counts}))")

