"""The exact solver's table dense output, ``"closed-form"``: closed forms from arrays.

A :class:`~rollslip_analytic.solution.SegmentTable` of the exact solver stores,
per segment, the coefficients of its :class:`~.closed_form.ClosedForm`
(:data:`COEF_NAMES`, the slot names).  :data:`CLOSED_FORM` evaluates them: it
rebuilds each segment's closed form from ``(regime, t_start, y_start,
vc_start)``, which reproduces the solver's own closed form bit for bit (the
construction is deterministic), and calls it on the segment's times.  The other
columns (``sphi, cphi, al0, al1, Wr, Wi``) are stored for array-level
evaluators; the rebuilt closed form recomputes them.
"""

from __future__ import annotations

import weakref
from typing import Any, Sequence, cast

import numpy as np

from ..dense import DenseOutput, register_table_dense
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE
from ..solution import Segment, SegmentTable
from .closed_form import ClosedForm

__all__ = ["COEF_NAMES", "ClosedFormTable", "CLOSED_FORM", "closed_form_table"]

#: The ``coef`` columns of an exact solver's table: :class:`ClosedForm` slots.
COEF_NAMES = ("vc_start", "sphi", "cphi", "al0", "al1", "Wr", "Wi")


class ClosedFormTable:
    """:class:`~rollslip_analytic.dense.TableDense` of the exact solver (module docstring).

    The last closed form built is kept (one, for the last table used), so that
    repeated calls inside one segment, e.g. a scalar ``sol(t)`` in a loop, do not
    rebuild it.
    """

    name: str = "closed-form"
    coef_names: tuple[str, ...] = COEF_NAMES

    def __init__(self) -> None:
        self._last: tuple[Any, ...] = (None, None, -1, None)   # (table ref, params, i, cf)

    def closed_form(self, params: DiskParams, table: SegmentTable, i: int) -> ClosedForm:
        """The closed form of segment ``i`` of ``table``.

        Parameters
        ----------
        params : DiskParams
        table : SegmentTable
        i : int

        Returns
        -------
        ClosedForm
        """
        ref, p_last, i_last, cf = self._last       # one read: consistent across threads
        if i_last == i and p_last is params and ref is not None and ref() is table:
            return cf  # type: ignore[no-any-return]
        cf = _build(params, table, i)
        self._last = (weakref.ref(table), params, i, cf)
        return cf

    def evaluate(self, params: DiskParams, table: Any, idx: np.ndarray,
                 t: np.ndarray) -> np.ndarray:
        """States ``(4, m)`` at times ``t`` of segments ``idx`` (grouped by segment);
        see :meth:`rollslip_analytic.dense.TableDense.evaluate`."""
        m = t.shape[0]
        out = np.empty((4, m))
        if m == 0:
            return out
        if m == 1:   # a NumPy scalar: 6x faster than a 1-array, same ufunc loops, same bits
            out[:, 0] = self.closed_form(params, table, int(idx[0]))(t[0])
            return out
        cuts = (np.flatnonzero(idx[1:] != idx[:-1]) + 1).tolist()
        for a, b in zip([0] + cuts, cuts + [m]):
            out[:, a:b] = self.closed_form(params, table, int(idx[a]))(t[a:b])
        return out

    def segment_dense(self, params: DiskParams, table: Any, i: int) -> DenseOutput:
        """The :class:`ClosedForm` of segment ``i`` (a fresh one, not the cached one)."""
        return cast(DenseOutput, _build(params, table, i))  # a registered DenseOutput


def _build(params: DiskParams, table: SegmentTable, i: int) -> ClosedForm:
    """Segment ``i``'s closed form from its row (``coef[i, 0]`` is ``vc_start``)."""
    return ClosedForm(params, REGIME_BY_CODE[table.regime[i]], float(table.t_start[i]),
                      tuple(table.y_start[i].tolist()), vc_start=float(table.coef[i, 0]))


def closed_form_table(segments: Sequence[Segment]) -> SegmentTable:
    """The table of the exact solver's segments, with their closed forms' coefficients.

    Parameters
    ----------
    segments : sequence of Segment
        Each with a :class:`ClosedForm` as its ``dense``.

    Returns
    -------
    SegmentTable
        ``coef`` columns :data:`COEF_NAMES`.
    """
    coef = [[getattr(s.dense, name) for name in COEF_NAMES] for s in segments]
    return SegmentTable.from_segments(segments, coef=np.array(coef, dtype=float).reshape(-1, 7))


#: The registered instance (``Solution.from_json`` finds it by name).
CLOSED_FORM = register_table_dense(ClosedFormTable())
