"""Sweep points as CSV: one row per point, floats exact (``repr``), read back exactly.

Columns: the eleven :class:`~rollslip_analytic.DiskParams` fields, ``periods``,
``discard``, ``status`` (``ok``/``error``), the metrics of
:data:`~rollslip_analytic.studies.metrics.METRIC_NAMES` and ``error``; the points of a
``sweep(method="shooting")`` add :data:`SHOOTING_COLUMNS` (``steady_method``:
``shooting``/``long-run``, empty for a failed point, and ``orbit_periods``).  Lines before
the header that begin with ``#`` are comments (the provenance line of
:mod:`rollslip_analytic.studies.provenance`); :func:`read_points_csv` skips
them.  Used by
:meth:`~rollslip_analytic.studies.result.SweepResult.to_csv` and
:meth:`~rollslip_analytic.studies.store.SweepStore.to_csv`.
"""

from __future__ import annotations

import csv
import itertools
import math
import os
from typing import Iterable, Mapping

from ..model.params import PARAM_FIELDS
from .metrics import METRIC_NAMES

__all__ = ["PARAM_NAMES", "CSV_COLUMNS", "SHOOTING_COLUMNS", "write_points_csv",
           "read_points_csv", "skip_comment_lines"]

#: The :class:`~rollslip_analytic.model.params.DiskParams` fields, in column order
#: (:data:`~rollslip_analytic.model.params.PARAM_FIELDS`, never listed twice).
PARAM_NAMES: tuple[str, ...] = PARAM_FIELDS

#: The columns of a points CSV file, in order.
CSV_COLUMNS: tuple[str, ...] = PARAM_NAMES + ("periods", "discard", "status") + METRIC_NAMES \
    + ("error",)

#: The columns a shooting sweep's points add after :data:`CSV_COLUMNS`: which method gave
#: each point's metrics and the orbit's period (0 for the long run).
SHOOTING_COLUMNS: tuple[str, ...] = ("steady_method", "orbit_periods")


def _fmt(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return str(value)


def skip_comment_lines(lines: Iterable[str]) -> Iterable[str]:
    """The lines of a CSV file from its header on: leading ``#`` lines dropped.

    Parameters
    ----------
    lines : iterable of str
        E.g. an open text file.

    Returns
    -------
    iterator of str
        For :func:`csv.reader`; only comment lines *before* the header are
        dropped, so a quoted field spanning lines is never cut.
    """
    return itertools.dropwhile(lambda line: line.startswith("#"), lines)


def write_points_csv(path: str | os.PathLike, rows: Iterable[Mapping],
                     comment: str | None = None, *, shooting: bool = False) -> str:
    """Write sweep points as CSV, one row per point.

    Columns: the eleven parameter fields, ``periods``, ``discard``, ``status``
    (``ok``/``error``), the metrics of :data:`METRIC_NAMES` and ``error``.
    Floats are written with ``repr`` precision (exact round trip); a missing or
    NaN metric is an empty field.

    Parameters
    ----------
    path : str or os.PathLike
        The file (its directory must exist; nothing is created above it).
    rows : iterable of mapping
        One mapping per point with the keys above (missing ones are empty).
    comment : str, optional
        A first line before the header (e.g. the provenance), written with a
        leading ``"# "`` unless it already begins with ``#``; one line only.
    shooting : bool
        Add the :data:`SHOOTING_COLUMNS` (the points of a shooting sweep).

    Returns
    -------
    str
        The path.
    """
    path = os.fspath(path)
    if comment is not None and ("\n" in comment or "\r" in comment):
        raise ValueError(f"comment must be one line, got {comment!r}")
    with open(path, "w", newline="", encoding="utf-8") as fh:
        if comment is not None:
            fh.write((comment if comment.startswith("#") else "# " + comment) + "\n")
        writer = csv.writer(fh)
        columns = CSV_COLUMNS + (SHOOTING_COLUMNS if shooting else ())
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_fmt(row.get(name)) for name in columns])
    return path


def read_points_csv(path: str | os.PathLike) -> list:
    """Read a file written by :func:`write_points_csv`.

    Lines before the header that begin with ``#`` (provenance comments) are
    skipped.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    list of dict
        One dict per row: floats for parameters and metrics, NaN for empty
        metrics, ints for ``periods``/``discard``, ``None`` for an empty
        ``error``; for a file with the :data:`SHOOTING_COLUMNS`, also
        ``steady_method`` (str, ``""`` for a failed point) and ``orbit_periods``
        (int, 0 when empty).

    Raises
    ------
    ValueError
        When columns of the format are missing.
    """
    out = []
    with open(os.fspath(path), newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(skip_comment_lines(fh))
        missing = [c for c in CSV_COLUMNS if c not in (reader.fieldnames or ())]
        if missing:
            raise ValueError(f"{path}: not a sweep CSV (missing columns {missing})")
        present = [c for c in SHOOTING_COLUMNS if c in (reader.fieldnames or ())]
        if present and len(present) != len(SHOOTING_COLUMNS):
            raise ValueError(f"{path}: has {present[0]!r} but not all of {SHOOTING_COLUMNS}")
        for raw in reader:
            row: dict[str, object] = {name: float(raw[name]) for name in PARAM_NAMES}
            row["periods"] = int(raw["periods"])
            row["discard"] = int(raw["discard"])
            row["status"] = raw["status"]
            for name in METRIC_NAMES:
                row[name] = float(raw[name]) if raw[name] != "" else math.nan
            row["error"] = raw["error"] or None
            if present:
                row["steady_method"] = raw["steady_method"] or ""
                row["orbit_periods"] = int(raw["orbit_periods"] or 0)
            out.append(row)
    return out
