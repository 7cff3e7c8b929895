"""Resumable storage of sweep points in an embedded SQLite file.

A :class:`SweepStore` holds one row per computed point of a frequency sweep
(:func:`rollslip_analytic.studies.sweep.sweep`).  A point is identified by
:func:`point_key`, a SHA-256 hash of the *full* parameter set of that point
(all eleven :class:`~rollslip_analytic.model.params.DiskParams` fields, with the
point's ``omega`` and ``mu_s``), the run length ``periods``, the discarded
transient ``discard`` and :data:`METRICS_VERSION`.  Two sweeps that share
points therefore share rows, whatever grids they were started with, and a
change of any parameter is a different point.

Design
------
* **One transaction per point.**  :meth:`SweepStore.put_result` and
  :meth:`SweepStore.put_error` commit before they return, so a sweep that is
  interrupted (Ctrl-C, ``SIGKILL``, a crash) loses at most the points that
  were still being computed.
* **WAL journal** (``PRAGMA journal_mode=WAL``) with ``synchronous=NORMAL``:
  a commit survives the death of the writing process; only an operating-system
  crash or power loss can drop the last few commits (never corrupt the file).
  Readers (e.g. a progress monitor in another process) never block the writer.
* **Only the parent process writes.**  Sweep workers return plain data; the
  process that runs :func:`~rollslip_analytic.studies.sweep.sweep` is the only one
  that opens the store.  Several such processes may share a file (SQLite locks
  it; ``timeout`` is the busy wait), but nothing else coordinates them.
* **Exact floats.**  Metrics are stored as SQLite ``REAL`` (IEEE double, bit
  exact) and the parameters as JSON written with ``repr`` precision, so a
  resumed sweep returns exactly the numbers of an uninterrupted one.  SQLite
  has no NaN: a NaN metric is stored as ``NULL`` and read back as NaN.
* A point whose computation raised is stored with ``status = 'error'`` and the
  error text (and traceback); it counts as finished on resume.  Call
  :meth:`SweepStore.clear_errors` to have such points retried.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import os
import sqlite3
from dataclasses import dataclass, field
from types import TracebackType
from typing import Iterable, Iterator, Literal, Mapping

from .metrics import METRIC_NAMES
from .points_csv import PARAM_NAMES, write_points_csv

__all__ = ["METRICS_VERSION", "SweepStore", "StoreError", "PointRecord",
           "point_key"]


#: Part of every point key: bump it when the definition or the numerical method of
#: the metrics changes, so that old rows are not silently reused.
METRICS_VERSION = 1

_SCHEMA_VERSION = 1


def _canonical_params(params: Mapping) -> dict:
    missing = [name for name in PARAM_NAMES if name not in params]
    if missing:
        raise ValueError(f"params is missing {missing}; pass DiskParams.to_dict() (I resolved)")
    out = {}
    for name in PARAM_NAMES:
        value = float(params[name])
        if not math.isfinite(value):
            raise ValueError(f"params[{name!r}] must be finite, got {params[name]!r}")
        out[name] = value
    return out


def point_key(params: Mapping, periods: int, discard: int) -> str:
    """The store key of one sweep point.

    Parameters
    ----------
    params : mapping
        All eleven parameter fields of the point (``DiskParams.to_dict()``),
        including its ``omega`` and ``mu_s``.
    periods, discard : int
        Run length and discarded transient, in forcing periods.

    Returns
    -------
    str
        Hex SHA-256 of a canonical JSON document of the parameters (floats at
        ``repr`` precision, so bit-different values give different keys),
        ``periods``, ``discard`` and :data:`METRICS_VERSION`.
    """
    doc = {"params": _canonical_params(params), "periods": int(periods),
           "discard": int(discard), "metrics_version": METRICS_VERSION}
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("ascii")).hexdigest()


@dataclass(frozen=True)
class PointRecord:
    """One stored point.

    Attributes
    ----------
    key : str
        :func:`point_key` of the point.
    params : dict
        The eleven parameter fields.
    periods, discard : int
    status : {"ok", "error"}
    metrics : dict
        ``METRIC_NAMES -> float`` (NaN for an error row).
    error : str or None
        ``"ExceptionType: message"`` of a failed point.
    traceback : str or None
    elapsed : float
        Worker wall time [s] (informative only; not part of the result).
    created : str
        ISO time of the commit.
    """

    key: str
    params: dict
    periods: int
    discard: int
    status: str
    metrics: dict = field(default_factory=dict)
    error: str | None = None
    traceback: str | None = None
    elapsed: float = math.nan
    created: str = ""

    @property
    def ok(self) -> bool:
        """Whether the point finished (``status == "ok"``)."""
        return self.status == "ok"


def _nan_to_none(value: float) -> float | None:
    value = float(value)
    return None if math.isnan(value) else value


def _none_to_nan(value: float | None) -> float:
    return math.nan if value is None else float(value)


class StoreError(ValueError):
    """A file that cannot be used as a :class:`SweepStore`: not an SQLite
    database, an SQLite database of another schema, or a store of an
    unsupported schema version.  The message names the file and the fault."""


#: The columns of the ``points`` table, in order.
_POINT_COLUMNS = ("key", "params", "omega", "mu_s", "periods", "discard", "status",
                  *METRIC_NAMES, "error", "traceback", "elapsed", "created")


class SweepStore:
    """An SQLite file of finished sweep points (see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        The database file; created if missing (its directory must exist).  An
        existing file must be an empty SQLite database or a sweep store; any
        other file is refused before anything is written to it.
    timeout : float
        Seconds to wait for a lock held by another connection.

    Raises
    ------
    FileNotFoundError
        When the directory of ``path`` does not exist.
    StoreError
        When ``path`` is a directory, not an SQLite database, an SQLite
        database with other tables, or a store of another schema version.

    Notes
    -----
    The store is a context manager; :meth:`close` it when done.  It is not
    meant to be shared between threads or pickled to worker processes.
    """

    def __init__(self, path: str | os.PathLike, *, timeout: float = 30.0) -> None:
        self.path = os.fspath(path)
        self._conn: sqlite3.Connection | None = None
        directory = os.path.dirname(os.path.abspath(self.path))
        if not os.path.isdir(directory):
            raise FileNotFoundError(f"{self.path}: the directory {directory} does not exist")
        if os.path.isdir(self.path):
            raise StoreError(f"{self.path}: is a directory, not a sweep store file")
        try:
            # isolation_level=None: autocommit; every write below is its own explicit transaction.
            conn = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path}: cannot be opened as an SQLite database ({exc})") from None
        try:
            self._conn = conn
            self._open()
        except BaseException:
            conn.close()
            self._conn = None
            raise

    # ------------------------------------------------------------------ schema
    def _open(self) -> None:
        """Check the file is empty or a store (reading only), then set it up."""
        try:
            tables = self._tables()
        except sqlite3.OperationalError as exc:
            # a real database that cannot be read now (locked by another writer, no
            # read permission): say so, don't call it a non-database
            raise StoreError(f"{self.path}: cannot be read ({exc})") from None
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: not an SQLite database ({exc})") from None
        self._check_tables(tables)
        try:
            conn = self._check_open()
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=NORMAL")
            self._create()
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: cannot be set up as a sweep store ({exc})") from None

    def _tables(self) -> set:
        rows = self._check_open().execute(
            "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'")
        return {name for (name,) in rows}

    def _check_tables(self, tables: set) -> None:
        """Refuse an SQLite file that holds anything but (possibly) this schema."""
        if not tables:
            return
        if tables != {"meta", "points"}:
            raise StoreError(f"{self.path}: an SQLite database but not a sweep store "
                             f"(its tables are {', '.join(sorted(tables))}; a store has meta "
                             f"and points)")
        columns = tuple(row[1] for row in self._check_open().execute("PRAGMA table_info(points)"))
        if columns != _POINT_COLUMNS:
            raise StoreError(f"{self.path}: its points table is not a sweep store's (columns "
                             f"{', '.join(columns)})")

    def _create(self) -> None:
        metric_cols = ",\n".join(f"    {name} REAL" for name in METRIC_NAMES)
        with self._transaction() as cur:
            cur.execute("CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT NOT NULL)")
            cur.execute(
                f"""CREATE TABLE IF NOT EXISTS points (
    key TEXT PRIMARY KEY,
    params TEXT NOT NULL,
    omega REAL NOT NULL,
    mu_s REAL NOT NULL,
    periods INTEGER NOT NULL,
    discard INTEGER NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('ok', 'error')),
{metric_cols},
    error TEXT,
    traceback TEXT,
    elapsed REAL,
    created TEXT NOT NULL
)""")
            cur.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)",
                        (str(_SCHEMA_VERSION),))
            row = cur.execute("SELECT value FROM meta WHERE name = 'schema_version'").fetchone()
        if row[0] != str(_SCHEMA_VERSION):
            raise StoreError(f"{self.path}: store schema version {row[0]} is not supported "
                             f"(this code reads and writes version {_SCHEMA_VERSION})")

    class _Tx:
        def __init__(self, conn: sqlite3.Connection) -> None:
            self.conn = conn

        def __enter__(self) -> sqlite3.Cursor:
            self.cur = self.conn.cursor()
            self.cur.execute("BEGIN IMMEDIATE")
            return self.cur

        def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                     tb: TracebackType | None) -> Literal[False]:
            if exc_type is None:
                self.cur.execute("COMMIT")
            else:
                self.cur.execute("ROLLBACK")
            self.cur.close()
            return False

    def _transaction(self) -> SweepStore._Tx:
        return SweepStore._Tx(self._check_open())

    # ------------------------------------------------------------------ writing
    def _put(self, key: str, params: Mapping, periods: int, discard: int, status: str,
             metrics: Mapping | None, error: str | None, traceback: str | None,
             elapsed: float | None) -> None:
        params = _canonical_params(params)
        if key != point_key(params, periods, discard):
            raise ValueError("key does not match point_key(params, periods, discard)")
        values = [None if metrics is None else _nan_to_none(metrics[name]) for name in METRIC_NAMES]
        created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds")
        placeholders = ", ".join("?" * (11 + len(METRIC_NAMES)))
        with self._transaction() as cur:
            cur.execute(
                f"INSERT OR REPLACE INTO points (key, params, omega, mu_s, periods, discard, status, "
                f"{', '.join(METRIC_NAMES)}, error, traceback, elapsed, created) "
                f"VALUES ({placeholders})",
                [key, json.dumps(params), params["omega"], params["mu_s"], int(periods),
                 int(discard), status, *values, error, traceback,
                 None if elapsed is None else _nan_to_none(elapsed), created])

    def put_result(self, key: str, params: Mapping, periods: int, discard: int,
                   metrics: Mapping, elapsed: float | None = None) -> None:
        """Record (and commit) a finished point.

        Parameters
        ----------
        key : str
            :func:`point_key` of ``params``, ``periods``, ``discard``.
        params : mapping
            The point's eleven parameter fields.
        periods, discard : int
        metrics : mapping
            Every name of :data:`METRIC_NAMES` to a float.
        elapsed : float, optional
            Worker wall time [s].

        Raises
        ------
        ValueError
            When ``key`` does not match the point.
        """
        self._put(key, params, periods, discard, "ok", metrics, None, None, elapsed)

    def put_error(self, key: str, params: Mapping, periods: int, discard: int, error: str,
                  traceback: str | None = None, elapsed: float | None = None) -> None:
        """Record (and commit) a point whose computation raised.

        Parameters
        ----------
        key, params, periods, discard
            As for :meth:`put_result`.
        error : str
            ``"ExceptionType: message"``.
        traceback : str, optional
        elapsed : float, optional
        """
        self._put(key, params, periods, discard, "error", None, str(error), traceback, elapsed)

    def clear_errors(self) -> int:
        """Delete every error row, so that a resumed sweep retries those points.

        Returns
        -------
        int
            The number of rows deleted.
        """
        with self._transaction() as cur:
            cur.execute("DELETE FROM points WHERE status = 'error'")
            return cur.rowcount

    # ------------------------------------------------------------------ reading
    def _record(self, row: tuple) -> PointRecord:
        key, params, periods, discard, status = row[:5]
        metrics = {name: _none_to_nan(v) for name, v in zip(METRIC_NAMES, row[5:5 + len(METRIC_NAMES)])}
        error, traceback, elapsed, created = row[5 + len(METRIC_NAMES):]
        return PointRecord(key=key, params=json.loads(params), periods=int(periods),
                           discard=int(discard), status=status, metrics=metrics, error=error,
                           traceback=traceback, elapsed=_none_to_nan(elapsed), created=created)

    _SELECT = ("SELECT key, params, periods, discard, status, " + ", ".join(METRIC_NAMES)
               + ", error, traceback, elapsed, created FROM points")

    def get(self, keys: Iterable[str]) -> dict:
        """The stored records among ``keys``.

        Parameters
        ----------
        keys : iterable of str

        Returns
        -------
        dict
            ``{key: PointRecord}`` of the keys found.
        """
        conn = self._check_open()
        keys = list(dict.fromkeys(keys))
        out = {}
        chunk = 500                      # stay below SQLite's bound-parameter limit
        for i in range(0, len(keys), chunk):
            part = keys[i:i + chunk]
            q = f"{self._SELECT} WHERE key IN ({', '.join('?' * len(part))})"
            for row in conn.execute(q, part):
                out[row[0]] = self._record(row)
        return out

    def records(self) -> Iterator[PointRecord]:
        """Every stored point, ordered by ``mu_s``, ``omega``, then key.

        Yields
        ------
        PointRecord
        """
        conn = self._check_open()
        for row in conn.execute(self._SELECT + " ORDER BY mu_s, omega, key").fetchall():
            yield self._record(row)

    def _check_open(self) -> sqlite3.Connection:
        """The open connection; RuntimeError once the store is closed."""
        if self._conn is None:
            raise RuntimeError(f"store {self.path} is closed")
        return self._conn

    def __len__(self) -> int:
        return int(self._check_open().execute("SELECT COUNT(*) FROM points").fetchone()[0])

    def counts(self) -> dict:
        """Rows per status.

        Returns
        -------
        dict
            ``{"ok": n_ok, "error": n_error}``.
        """
        conn = self._check_open()
        out = {"ok": 0, "error": 0}
        for status, n in conn.execute("SELECT status, COUNT(*) FROM points GROUP BY status"):
            out[status] = int(n)
        return out

    def to_csv(self, path: str | os.PathLike) -> str:
        """Write every stored point as CSV.

        Parameters
        ----------
        path : str or os.PathLike
            The file (its directory must exist).

        Returns
        -------
        str
            The path (format of :func:`write_points_csv`).
        """
        rows = []
        for rec in self.records():
            rows.append({**rec.params, "periods": rec.periods, "discard": rec.discard,
                         "status": rec.status, **rec.metrics, "error": rec.error})
        return write_points_csv(path, rows)

    # ------------------------------------------------------------------ lifetime
    def close(self) -> None:
        """Close the connection (idempotent); every point is already committed."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> "SweepStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._conn is None else f"{len(self)} points"
        return f"SweepStore({self.path!r}, {state})"
