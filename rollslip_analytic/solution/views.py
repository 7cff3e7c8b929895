"""The segments of a table-backed solution as a sequence of :class:`Segment` views.

Nothing per segment is stored: a :class:`Segment` (with its dense output from
the table's :class:`~rollslip_analytic.dense.TableDense`) is built from row
``i`` of the :class:`SegmentTable` each time it is asked for.
"""

from __future__ import annotations

import operator
from typing import Any, Iterator, Sequence, overload

from ..dense import TableDense
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE
from ..model.switching import END_REASON_BY_CODE
from .segment import Segment
from .table import SegmentTable

__all__ = ["SegmentViews", "segment_view"]


def segment_view(params: DiskParams, table: SegmentTable, dense: TableDense, i: int) -> Segment:
    """Segment ``i`` of ``table`` as a :class:`Segment` (plain floats, a fresh dense output).

    Parameters
    ----------
    params : DiskParams
    table : SegmentTable
    dense : TableDense
    i : int
        ``0 <= i < len(table)``.

    Returns
    -------
    Segment
    """
    return Segment._trusted(
        REGIME_BY_CODE[table.regime[i]], float(table.t_start[i]), float(table.t_end[i]),
        tuple(table.y_start[i].tolist()),  # type: ignore[arg-type]  # four floats
        tuple(table.y_end[i].tolist()),  # type: ignore[arg-type]
        END_REASON_BY_CODE[table.end_reason[i]], dense.segment_dense(params, table, i))


class SegmentViews(Sequence[Segment]):
    """A read-only sequence of the segments of a table (see the module docstring).

    Supports ``len``, indexing (negative too), slicing (a ``tuple`` of
    segments), iteration, and equality with any sequence of segments (a
    ``tuple`` of :class:`Segment` among them), segment by segment.
    """

    __slots__ = ("_params", "_table", "_dense")

    def __init__(self, params: DiskParams, table: SegmentTable, dense: TableDense) -> None:
        self._params = params
        self._table = table
        self._dense = dense

    def __len__(self) -> int:
        return len(self._table)

    @overload
    def __getitem__(self, i: int) -> Segment: ...

    @overload
    def __getitem__(self, i: slice) -> tuple[Segment, ...]: ...

    def __getitem__(self, i: Any) -> Any:
        n = len(self._table)
        if isinstance(i, slice):
            return tuple(self._view(j) for j in range(*i.indices(n)))
        try:
            j = operator.index(i)
        except TypeError:
            raise TypeError(f"segment indices must be integers or slices, not "
                            f"{type(i).__name__}") from None
        if j < 0:
            j += n
        if not 0 <= j < n:
            raise IndexError(f"segment index {i} out of range for {n} segments")
        return self._view(j)

    def _view(self, j: int) -> Segment:
        return segment_view(self._params, self._table, self._dense, j)

    def __iter__(self) -> Iterator[Segment]:
        for j in range(len(self._table)):
            yield self._view(j)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, SegmentViews):
            return other._table is self._table or self._table.same_segments(other._table)
        if not isinstance(other, Sequence) or isinstance(other, (str, bytes)):
            return NotImplemented
        return len(other) == len(self) and all(a == b for a, b in zip(self, other))

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        return f"<{len(self)} segment views of a {self._dense.name} table>"
