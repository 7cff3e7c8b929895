"""Resumable storage of one global-dynamics study in an embedded SQLite file.

A :class:`StudyStore` holds the finished points of one
:func:`~rollslip_analytic.studies.bifurcation.bifurcation_diagram` or one
:func:`~rollslip_analytic.studies.attractor.attractor_map`, so that a run that is
interrupted (an exception, Ctrl-C, a killed process) and started again with the same
store computes only the missing points and returns results bit-identical to an
uninterrupted run.  It is the sibling of
:class:`~rollslip_analytic.studies.store.SweepStore` and keeps its conventions; unlike
a sweep store, whose rows are addressed by a hash of each point's parameters, a study
store belongs to one study: the first run records the study's *settings* (its kind,
the base parameters, the varied fields and their values, the run lengths and counts,
the period tolerance and :data:`STUDY_VERSION`) and every later run must bring the
same settings, or it is refused with a :class:`~rollslip_analytic.studies.store.StoreError`
that names what differs.

Design
------
* **One transaction per point.**  :meth:`StudyStore.put_result` and
  :meth:`StudyStore.put_error` commit before they return; an interruption loses at
  most the points still being computed.
* **WAL journal** with ``synchronous=NORMAL``, as for the sweep store: a commit
  survives the death of the writing process; readers never block the writer.  Only
  the process that runs the study writes (workers return plain data).
* **Exact numbers.**  A point's floats are stored as the raw bytes of a little-endian
  float64 vector (a ``BLOB``: every bit, NaN included), its integer (the period) as
  an ``INTEGER``; the settings are JSON at ``repr`` precision, compared as text, so
  ``-0.0`` and ``0.0`` are different settings.
* **Rows.**  ``key`` (the point: ``"up:3"``, the mode and the index into the sorted
  values, for a bifurcation diagram; ``"i,j"`` for an attractor map), ``status``
  (``ok``/``error``), ``period``, ``floats`` (the layout is in the ``layout`` entry of
  ``meta``), ``error``, ``traceback``, ``elapsed`` and ``created``.  A failed point
  counts as finished on resume; :meth:`StudyStore.clear_errors` has such points
  retried.
* **Schema version 1** (``meta.schema_version``).
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import sqlite3
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from .store import StoreError, SweepStore

__all__ = ["StudyStore", "StudyRecord", "STUDY_VERSION", "STUDY_KINDS", "open_study_store",
           "settings_differences"]

#: Part of every study's settings: bump it when the computation of a study's points
#: changes, so that points computed by older code are refused rather than mixed in.
#: Version 2 adds the knee metrics (``sliding_rolling_ratio``, ``frictional_work``,
#: ``wear_index``, ``peak_contact_force``) to every point's floats.
STUDY_VERSION = 2

#: The kinds of study a store can hold, with the wording of its messages.
STUDY_KINDS = {"bifurcation": "a bifurcation diagram", "attractor": "an attractor map"}

_SCHEMA_VERSION = 1
_COLUMNS = ("key", "status", "period", "floats", "error", "traceback", "elapsed", "created")
_TABLES = {"meta", "study_points"}


@dataclass(frozen=True)
class StudyRecord:
    """One stored point of a study.

    Attributes
    ----------
    key : str
        The point (``"up:3"`` for a diagram, ``"i,j"`` for a map).
    status : {"ok", "error"}
    period : int
        The point's least period (0 for an error row).
    floats : numpy.ndarray
        The point's float64 values, read-only, in the study's layout (empty for an
        error row).
    error : str or None
        ``"ExceptionType: message"`` of a failed point.
    traceback : str or None
    elapsed : float
        Wall time of the point [s] (informative only, NaN when not recorded).
    created : str
        ISO time of the commit.
    """

    key: str
    status: str
    period: int
    floats: np.ndarray
    error: str | None
    traceback: str | None
    elapsed: float
    created: str

    @property
    def ok(self) -> bool:
        """Whether the point finished (``status == "ok"``)."""
        return self.status == "ok"


def _text(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def _describe_difference(name: str, old: Any, new: Any) -> str:
    """The clauses naming how setting ``name`` differs between the store and the call:
    per field of a dict, the length or the first differing entry of a list."""
    if isinstance(old, dict) and isinstance(new, dict):
        fields = [k for k in sorted(set(old) | set(new)) if _text(old.get(k)) != _text(new.get(k))]
        return "; ".join(_describe_difference(f"{name}.{k}", old.get(k), new.get(k))
                         for k in fields)
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return f"{name}: {len(old)} entries in the store, {len(new)} now"
        for i, (a, b) in enumerate(zip(old, new)):
            if _text(a) != _text(b):
                return _describe_difference(f"{name}[{i}]", a, b)
    return f"{name}: {old!r} in the store, {new!r} now"


def settings_differences(stored: Mapping, given: Mapping) -> list:
    """The settings that differ between a store and a call, each as a clause.

    Parameters
    ----------
    stored, given : mapping
        The settings recorded in the store and those of the call (JSON-able).

    Returns
    -------
    list of str
        One clause per differing setting (empty when they agree exactly), e.g.
        ``"periods: 50 in the store, 40 now"`` or ``"base_params.c: 0.3 in the store,
        0.2 now"``.
    """
    out = []
    for name in sorted(set(stored) | set(given)):
        old, new = stored.get(name), given.get(name)
        if _text(old) != _text(new):
            out.append(_describe_difference(name, old, new))
    return out


class StudyStore:
    """An SQLite file of the finished points of one study (see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        The database file; created if missing (its directory must exist).  An
        existing file must be an empty SQLite database or a study store; any other
        file (a sweep store included) is refused before anything is written to it.
    timeout : float
        Seconds to wait for a lock held by another connection.

    Raises
    ------
    FileNotFoundError
        When the directory of ``path`` does not exist.
    StoreError
        When ``path`` is a directory, not an SQLite database, an SQLite database
        with other tables (e.g. a sweep store), or a store of another schema version.

    Notes
    -----
    A context manager; :meth:`close` it when done.  Not meant to be shared between
    threads or pickled to worker processes.
    """

    def __init__(self, path: str | os.PathLike, *, timeout: float = 30.0) -> None:
        self.path = os.fspath(path)
        self._conn: sqlite3.Connection | None = None
        directory = os.path.dirname(os.path.abspath(self.path))
        if not os.path.isdir(directory):
            raise FileNotFoundError(f"{self.path}: the directory {directory} does not exist")
        if os.path.isdir(self.path):
            raise StoreError(f"{self.path}: is a directory, not a study store file")
        try:
            conn = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path}: cannot be opened as an SQLite database "
                             f"({exc})") from None
        self._conn = conn
        try:
            self._open()
        except BaseException:
            conn.close()
            self._conn = None
            raise

    # ------------------------------------------------------------------ schema
    def _open(self) -> None:
        conn = self._check_open()
        try:
            tables = {name for (name,) in conn.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")}
        except sqlite3.OperationalError as exc:
            raise StoreError(f"{self.path}: cannot be read ({exc})") from None
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: not an SQLite database ({exc})") from None
        if tables == {"meta", "points"}:
            raise StoreError(f"{self.path}: a sweep store (SweepStore), not a study store of a "
                             f"bifurcation diagram or an attractor map")
        if tables and tables != _TABLES:
            raise StoreError(f"{self.path}: an SQLite database but not a study store (its "
                             f"tables are {', '.join(sorted(tables))}; a study store has meta "
                             f"and study_points)")
        if tables:
            cols = tuple(r[1] for r in conn.execute("PRAGMA table_info(study_points)"))
            if cols != _COLUMNS:
                raise StoreError(f"{self.path}: its study_points table is not a study store's "
                                 f"(columns {', '.join(cols)})")
        try:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=NORMAL")
            with self._transaction() as cur:
                cur.execute("CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, "
                            "value TEXT NOT NULL)")
                cur.execute("""CREATE TABLE IF NOT EXISTS study_points (
    key TEXT PRIMARY KEY,
    status TEXT NOT NULL CHECK (status IN ('ok', 'error')),
    period INTEGER NOT NULL,
    floats BLOB NOT NULL,
    error TEXT,
    traceback TEXT,
    elapsed REAL,
    created TEXT NOT NULL
)""")
                cur.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)",
                            (str(_SCHEMA_VERSION),))
                version = cur.execute(
                    "SELECT value FROM meta WHERE name = 'schema_version'").fetchone()[0]
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: cannot be set up as a study store ({exc})") from None
        if version != str(_SCHEMA_VERSION):
            raise StoreError(f"{self.path}: study store schema version {version} is not "
                             f"supported (this code reads and writes version {_SCHEMA_VERSION})")

    def _transaction(self) -> SweepStore._Tx:
        # the sweep store's transaction (BEGIN IMMEDIATE, COMMIT or ROLLBACK): one writer
        return SweepStore._Tx(self._check_open())

    def _meta(self, name: str) -> str | None:
        row = self._check_open().execute("SELECT value FROM meta WHERE name = ?",
                                         (name,)).fetchone()
        return None if row is None else row[0]

    @property
    def kind(self) -> str | None:
        """The kind of study recorded (``"bifurcation"`` or ``"attractor"``), ``None``
        before the first :meth:`bind`."""
        return self._meta("kind")

    @property
    def settings(self) -> dict | None:
        """The study's recorded settings (a dict), ``None`` before the first :meth:`bind`."""
        text = self._meta("settings")
        return None if text is None else json.loads(text)

    def bind(self, kind: str, settings: Mapping, layout: str = "") -> None:
        """Record the study's kind and settings, or check them against those recorded.

        Parameters
        ----------
        kind : {"bifurcation", "attractor"}
        settings : mapping
            JSON-able settings that determine every point of the study.
        layout : str
            A description of a point's ``floats`` (recorded with the first bind).

        Raises
        ------
        StoreError
            When the store holds another kind of study, or the same kind with other
            settings: the message names every setting that differs.
        ValueError
            For an unknown ``kind``.
        """
        if kind not in STUDY_KINDS:
            raise ValueError(f"kind must be one of {tuple(STUDY_KINDS)}, got {kind!r}")
        given = json.loads(_text(dict(settings)))
        with self._transaction() as cur:
            row = cur.execute("SELECT value FROM meta WHERE name = 'kind'").fetchone()
            if row is None:
                cur.executemany("INSERT INTO meta VALUES (?, ?)",
                                [("kind", kind), ("settings", _text(given)), ("layout", layout)])
                return
            stored_kind = row[0]
            stored = json.loads(cur.execute(
                "SELECT value FROM meta WHERE name = 'settings'").fetchone()[0])
        if stored_kind != kind:
            raise StoreError(f"{self.path}: holds {STUDY_KINDS.get(stored_kind, stored_kind)}, "
                             f"not {STUDY_KINDS[kind]}; use another store file")
        old, new = stored.get("study_version"), given.get("study_version")
        if _text(old) != _text(new):
            raise StoreError(f"{self.path}: holds {STUDY_KINDS[kind]} computed by another "
                             f"version of the code (study_version: {old!r} in the store, "
                             f"{new!r} now), whose points cannot be mixed with this code's; "
                             f"use another store file")
        diffs = settings_differences(stored, given)
        if diffs:
            raise StoreError(f"{self.path}: holds {STUDY_KINDS[kind]} of other settings "
                             f"({'; '.join(diffs)}); resume with the settings it was made "
                             f"with, or use another store file")

    # ------------------------------------------------------------------ writing
    def _put(self, key: str, status: str, period: int, floats: Sequence[float] | np.ndarray,
             error: str | None, traceback: str | None, elapsed: float | None) -> None:
        blob = np.ascontiguousarray(floats, dtype="<f8").ravel().tobytes()
        created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds")
        el = None if elapsed is None or math.isnan(float(elapsed)) else float(elapsed)
        with self._transaction() as cur:
            cur.execute(f"INSERT OR REPLACE INTO study_points ({', '.join(_COLUMNS)}) "
                        f"VALUES ({', '.join('?' * len(_COLUMNS))})",
                        (str(key), status, int(period), blob, error, traceback, el, created))

    def put_result(self, key: str, period: int, floats: Sequence[float] | np.ndarray,
                   elapsed: float | None = None) -> None:
        """Record (and commit) a finished point.

        Parameters
        ----------
        key : str
            The point.
        period : int
            Its least period (0: none found).
        floats : sequence of float
            Its values in the study's layout, stored bit for bit.
        elapsed : float, optional
            Wall time [s].
        """
        self._put(key, "ok", period, floats, None, None, elapsed)

    def put_error(self, key: str, error: str, traceback: str | None = None,
                  elapsed: float | None = None) -> None:
        """Record (and commit) a point whose computation raised.

        Parameters
        ----------
        key : str
        error : str
            ``"ExceptionType: message"``.
        traceback : str, optional
        elapsed : float, optional
        """
        self._put(key, "error", 0, (), str(error), traceback, elapsed)

    def clear_errors(self) -> int:
        """Delete every error row, so that a resumed study retries those points.

        Returns
        -------
        int
            The number of rows deleted.
        """
        with self._transaction() as cur:
            cur.execute("DELETE FROM study_points WHERE status = 'error'")
            return cur.rowcount

    # ------------------------------------------------------------------ reading
    def records(self) -> dict:
        """Every stored point.

        Returns
        -------
        dict
            ``{key: StudyRecord}``.
        """
        out = {}
        rows = self._check_open().execute(
            f"SELECT {', '.join(_COLUMNS)} FROM study_points ORDER BY key").fetchall()
        for key, status, period, blob, error, tb, elapsed, created in rows:
            floats = np.frombuffer(blob, dtype="<f8").astype(np.float64)
            floats.setflags(write=False)
            out[key] = StudyRecord(key=key, status=status, period=int(period), floats=floats,
                                   error=error, traceback=tb,
                                   elapsed=math.nan if elapsed is None else float(elapsed),
                                   created=created)
        return out

    def _check_open(self) -> sqlite3.Connection:
        if self._conn is None:
            raise RuntimeError(f"store {self.path} is closed")
        return self._conn

    def __len__(self) -> int:
        return int(self._check_open().execute("SELECT COUNT(*) FROM study_points").fetchone()[0])

    # ------------------------------------------------------------------ lifetime
    def close(self) -> None:
        """Close the connection (idempotent); every point is already committed."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> "StudyStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        if self._conn is None:
            return f"StudyStore({self.path!r}, closed)"
        return f"StudyStore({self.path!r}, {self.kind or 'empty'}, {len(self)} points)"


def open_study_store(store: Any) -> tuple["StudyStore | None", bool]:
    """The store a study was given, and whether the study opened it (and must close it).

    Parameters
    ----------
    store : StudyStore, str, os.PathLike or None

    Returns
    -------
    (StudyStore or None, bool)

    Raises
    ------
    TypeError
        For anything else (a :class:`~rollslip_analytic.studies.store.SweepStore`
        included: a sweep's store cannot hold a study).
    StoreError, FileNotFoundError
        From :class:`StudyStore` for a path that cannot be a study store.
    """
    if store is None or isinstance(store, StudyStore):
        return store, False
    if isinstance(store, (str, os.PathLike)):
        return StudyStore(store), True
    raise TypeError(f"store must be a StudyStore, a path or None, got {type(store).__name__}")
