"""Export and import of a :class:`~rollslip_analytic.solution.Solution`: records,
JSON (evaluable again), a pandas table, pickling by arrays."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np

from ..dense import table_dense
from ..model.params import DiskParams
from ..model.regimes import REGIME_BY_CODE
from ..model.switching import END_REASON_BY_CODE
from .table import SegmentTable

if TYPE_CHECKING:
    from .core import Solution

__all__ = ["records", "to_json", "from_json", "to_dataframe", "pickle_state", "rebuild"]

_STATE_NAMES = ("x", "x_dot", "theta", "theta_dot")
_TABLE_KEYS = ("t_start", "t_end", "regime", "end_reason", "y_start", "y_end", "coef")


def records(table: SegmentTable) -> list[dict[str, Any]]:
    """Every row of ``table`` as :meth:`Segment.to_record` would give it.

    Parameters
    ----------
    table : SegmentTable

    Returns
    -------
    list of dict
    """
    regimes = [REGIME_BY_CODE[c].value for c in table.regime.tolist()]
    reasons = [END_REASON_BY_CODE[c].value for c in table.end_reason.tolist()]
    return [{"regime": r, "t_start": a, "t_end": b, "y_start": ys, "y_end": ye, "end_reason": e}
            for r, a, b, ys, ye, e in zip(regimes, table.t_start.tolist(), table.t_end.tolist(),
                                          table.y_start.tolist(), table.y_end.tolist(), reasons)]


def to_json(sol: "Solution", **kwargs: Any) -> str:
    """:meth:`Solution.to_json <rollslip_analytic.solution.Solution.to_json>`."""
    table = sol.table
    dense = sol.dense
    cols: dict[str, Any] = {key: getattr(table, key).tolist() for key in _TABLE_KEYS}
    cols["coef_names"] = list(dense.coef_names) if dense is not None else []
    doc = {
        "method": sol.method,
        "params": sol.params.to_dict(),
        "t0": sol.t0,
        "t_end": sol.t_end,
        "segments": records(table),
        "dense": dense.name if dense is not None else None,
        "table": cols,
    }
    return json.dumps(doc, **kwargs)


def from_json(cls: type["Solution"], text: str) -> "Solution":
    """:meth:`Solution.from_json <rollslip_analytic.solution.Solution.from_json>`."""
    try:
        doc = json.loads(text)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"text must be a JSON document of a Solution ({exc})") from None
    missing = [k for k in ("method", "params", "t0", "t_end", "dense", "table")
               if not isinstance(doc, dict) or k not in doc]
    if missing:
        raise ValueError(f"text is not a Solution's JSON document: no {', '.join(missing)} "
                         "(written by an older version, or not by Solution.to_json)")
    if doc["dense"] is None:
        raise ValueError(f"this {doc['method']!r} solution was exported without a table dense "
                         "output (its segments carry their own dense callables, which are not "
                         "exported), so it cannot be evaluated again; its records are in "
                         "'segments'")
    dense = table_dense(doc["dense"])
    cols = doc["table"]
    names = tuple(cols.get("coef_names", ()))
    if names != tuple(dense.coef_names):
        raise ValueError(f"the document's coef_names {names} are not those of the "
                         f"{dense.name!r} dense output {tuple(dense.coef_names)}")
    n = len(cols["t_start"])
    coef = np.array(cols["coef"], dtype=float).reshape(n, len(names))
    table = SegmentTable(**{k: cols[k] for k in _TABLE_KEYS[:-1]}, coef=coef)
    return cls.from_table(DiskParams.from_dict(doc["params"]), table, doc["t0"], doc["t_end"],
                          method=doc["method"], dense=dense)


def to_dataframe(sol: "Solution") -> Any:
    """:meth:`Solution.to_dataframe <rollslip_analytic.solution.Solution.to_dataframe>`."""
    try:
        import pandas as pd
    except ImportError as exc:
        raise ImportError("Solution.to_dataframe needs pandas, which is not installed; install "
                          "the 'dataframe' extra: pip install 'rollslip_analytic[dataframe]'"
                          ) from exc
    table = sol.table
    data: dict[str, Any] = {
        "regime": pd.Categorical.from_codes(table.regime.astype(np.int64),
                                            [r.value for r in REGIME_BY_CODE]),
        "end_reason": pd.Categorical.from_codes(table.end_reason.astype(np.int64),
                                                [e.value for e in END_REASON_BY_CODE]),
        "t_start": table.t_start,
        "t_end": table.t_end,
        "duration": table.t_end - table.t_start,
    }
    for end, arr in (("start", table.y_start), ("end", table.y_end)):
        for j, name in enumerate(_STATE_NAMES):
            data[f"{name}_{end}"] = arr[:, j]
    names = sol.dense.coef_names if sol.dense is not None else ()
    for j, name in enumerate(names):
        data[name] = table.coef[:, j]
    return pd.DataFrame(data)


def pickle_state(sol: "Solution") -> tuple[Any, ...]:
    """The arguments of :func:`rebuild` for ``sol``: arrays and names, no views."""
    backing = (sol.table, sol.dense.name) if sol.dense is not None else tuple(sol.segments)
    return (type(sol), sol.params, backing, sol.t0, sol.t_end, sol.method, dict(sol.stats))


def rebuild(cls: type["Solution"], params: DiskParams, backing: Any, t0: float, t_end: float,
            method: str, stats: dict[str, Any]) -> "Solution":
    """A solution from :func:`pickle_state` (the unpickling constructor)."""
    if isinstance(backing, tuple) and len(backing) == 2 and isinstance(backing[0], SegmentTable):
        return cls.from_table(params, backing[0], t0, t_end, method=method,
                              dense=backing[1], stats=stats)
    return cls(params, backing, t0, t_end, method=method, stats=stats)
