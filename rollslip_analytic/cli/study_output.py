"""What ``rollslip bifurcation`` and ``rollslip map`` write besides their tables: the
``--csv`` file of every step or point (the knee metrics included), the ``--store``
option, and the message of an interruption.

The CSV files have a ``#`` provenance line
(:func:`~rollslip_analytic.studies.provenance.csv_comment`), a header and one row per
step or point; floats are written at ``repr`` precision (read back exactly; ``nan`` for
a failed point of a map).
"""

from __future__ import annotations

import csv
import sys
from typing import Any, Iterable

from ..studies.attractor import MAP_FIELDS, AttractorMap
from ..studies.bifurcation import BifurcationDiagram
from ..studies.provenance import command_line, csv_comment, provenance
from ..studies.steps import KNEE_METRICS
from ..studies.study_store import StudyStore
from .common import CommandError

__all__ = ["DIAGRAM_COLUMNS", "csv_option", "store_option", "interrupted", "write_map_csv",
           "write_diagram_csv"]

#: The columns of a diagram's CSV file after ``mode`` and the stepped field.
DIAGRAM_COLUMNS = ("period", "rms_displacement", "slips_per_period") + KNEE_METRICS + (
    "x_end", "x_dot_end", "theta_dot_end")


def csv_option(ap: Any, what: str) -> None:
    """Add ``--csv PATH``: write one row per ``what`` with every metric.

    Parameters
    ----------
    ap : argparse.ArgumentParser or argument group
    what : str
        What a row is, for the help.
    """
    ap.add_argument("--csv", metavar="PATH", default=None,
                    help=f"write one row per {what} as CSV: the period, slips per period, "
                         f"RMS of x - L and the knee metrics ({', '.join(KNEE_METRICS)})")


def store_option(ap: Any, what: str) -> None:
    """Add ``--store PATH`` (a resumable :class:`StudyStore`) for ``what``."""
    ap.add_argument("--store", metavar="PATH", default=None,
                    help=f"SQLite file recording every finished {what}; run the same command "
                         f"again with it to resume (its directory must exist; a file made "
                         f"with other settings is refused)")


def interrupted(command: str, path: str | None, what: str) -> int:
    """Say what an interruption saved (on stderr); the exit code of an interruption."""
    if path is None:
        saved = "nothing was saved (no --store was given)"
    else:
        with StudyStore(path) as st:
            saved = (f"{len(st)} {what} are saved in {path}; run the same command again to "
                     f"resume")
    print(f"\nrollslip {command}: interrupted; {saved}", file=sys.stderr)
    return 130


def _write(path: str, header: Iterable[str], rows: Iterable[list]) -> str:
    try:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            fh.write(csv_comment(provenance(command_line())) + "\n")
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(rows)
    except OSError as exc:
        raise CommandError(f"cannot write --csv {path}: {exc.strerror}") from exc
    return path


def write_map_csv(amap: AttractorMap, path: str) -> str:
    """Write an attractor map, one row per point (second axis outer, as its table).

    Columns: the two fields, :data:`~rollslip_analytic.studies.attractor.MAP_FIELDS`
    and ``error`` (empty for a finished point).

    Returns
    -------
    str
        ``path``.
    """
    rows = []
    for i, v2 in enumerate(amap.values[1]):
        for j, v1 in enumerate(amap.values[0]):
            rows.append([repr(float(v1)), repr(float(v2)), int(amap.period[i, j])]
                        + [repr(float(getattr(amap, n)[i, j])) for n in MAP_FIELDS[1:]]
                        + [amap.errors.get((i, j), "")])
    return _write(path, list(amap.names) + list(MAP_FIELDS) + ["error"], rows)


def write_diagram_csv(diagrams: list[BifurcationDiagram], path: str) -> str:
    """Write one or more diagrams (e.g. up and down), one row per mode and value.

    Columns: ``mode``, the stepped field and :data:`DIAGRAM_COLUMNS` (the final state
    ``(x, x', theta')`` of each step last).

    Returns
    -------
    str
        ``path``.
    """
    rows = []
    for d in diagrams:
        for i, v in enumerate(d.values):
            rows.append([d.mode, repr(float(v)), int(d.period[i])]
                        + [repr(float(getattr(d, n)[i])) for n in DIAGRAM_COLUMNS[1:-3]]
                        + [repr(float(z)) for z in d.final_states[i]])
    return _write(path, ["mode", diagrams[0].param] + list(DIAGRAM_COLUMNS), rows)
