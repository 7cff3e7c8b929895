"""The exact solver's table dense output, ``"closed-form"``: closed forms from arrays.

A :class:`~rollslip_analytic.solution.SegmentTable` of the exact solver stores,
per segment, its start and the coefficients of its closed form
(:data:`~rollslip_analytic.exact.layout.COEF_NAMES`).  :data:`CLOSED_FORM`
evaluates any number of times in any segments in one call of the compiled
kernel (:func:`rollslip_analytic.exact._core.evaluate`, or ``_harm.evaluate_x`` with
extra harmonics), which rebuilds each
segment's record from ``(regime, t_start, y_start, vc_start)``: bit for bit the
solver's own (the construction is deterministic).  The other coefficient columns
are kept for export and inspection.
"""

from __future__ import annotations

from typing import Any, cast

import numpy as np

from ..dense import DenseOutput, register_table_dense
from ..model.packed import params_vector
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE
from .closed_form import ClosedForm, evaluate
from .layout import COEF_NAMES, regime_table

__all__ = ["COEF_NAMES", "ClosedFormTable", "CLOSED_FORM"]


class ClosedFormTable:
    """:class:`~rollslip_analytic.dense.TableDense` of the exact solver (module docstring)."""

    name: str = "closed-form"
    coef_names: tuple[str, ...] = COEF_NAMES

    def evaluate(self, params: DiskParams, table: Any, idx: np.ndarray,
                 t: np.ndarray) -> np.ndarray:
        """States ``(4, m)`` at times ``t`` of segments ``idx``; see
        :meth:`rollslip_analytic.dense.TableDense.evaluate`."""
        t = np.ascontiguousarray(t, dtype=np.float64)
        idx = np.ascontiguousarray(idx, dtype=np.int64)
        out = np.empty((4, t.shape[0]))
        evaluate(params_vector(params), regime_table(params), table.regime,
                       table.t_start, table.y_start, table.coef, idx, t, out)
        return out

    def segment_dense(self, params: DiskParams, table: Any, i: int) -> DenseOutput:
        """The :class:`ClosedForm` of segment ``i``."""
        return cast(DenseOutput, ClosedForm(params, REGIME_BY_CODE[table.regime[i]],
                                            float(table.t_start[i]),
                                            tuple(table.y_start[i].tolist()),
                                            vc_start=float(table.coef[i, 0])))


#: The registered instance (``Solution.from_json`` finds it by name).
CLOSED_FORM = register_table_dense(ClosedFormTable())
