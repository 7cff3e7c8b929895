"""Resumable storage of sweep points in an embedded SQLite file.

A :class:`SweepStore` holds one row per computed point of a frequency sweep
(:func:`rollslip_analytic.studies.sweep.sweep`).  A point is identified by
:func:`point_key`, a SHA-256 hash of the *full* parameter set of that point
(all eleven :class:`~rollslip_analytic.model.params.DiskParams` fields, with the
point's ``omega`` and ``mu_s``), the run length ``periods``, the discarded
transient ``discard``, :data:`METRICS_VERSION` and, for a sweep with
``method="shooting"``, the shooting options (a shot point is a different point from a
long-run one; a default point's key is the one it always had).  Two sweeps that share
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
* **Schema version 2** adds three columns to version 1: ``method`` (the shooting
  options as JSON, NULL for a default point), ``steady_method`` (``"shooting"`` or
  ``"long-run"``, which computation gave a shot point's metrics) and
  ``orbit_periods`` (the orbit's period, 0 for the long run).  A version-1 store is
  upgraded in place when opened (its rows are default points: NULL in the three).
* **Schema version 3** adds the knee metrics' columns (``sliding_rolling_ratio``,
  ``frictional_work``, ``wear_index``, ``peak_contact_force``); a version-1 or -2
  store is upgraded in place.  Its old rows stay (empty in the new columns) but are
  not reused: their keys carry :data:`METRICS_VERSION` 1, so those points are
  computed again.
* A point whose computation raised is stored with ``status = 'error'`` and the
  error text (and traceback); it counts as finished on resume.  Call
  :meth:`SweepStore.clear_errors` to have such points retried.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import sqlite3
from dataclasses import dataclass, field
from types import TracebackType
from typing import Iterable, Iterator, Literal, Mapping

from .keys import METRICS_VERSION, _canonical_params, _method_text, point_key
from .metrics import METRIC_NAMES
from .points_csv import write_points_csv

__all__ = ["METRICS_VERSION", "SweepStore", "StoreError", "PointRecord",
           "point_key"]


_SCHEMA_VERSION = 3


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
    method : dict or None
        The shooting options of a ``method="shooting"`` point; ``None`` for a
        default point.
    steady_method : str or None
        ``"shooting"`` or ``"long-run"`` for a shot point that finished.
    orbit_periods : int or None
        The orbit's period of a shot point (0 for the long run).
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
    method: dict | None = None
    steady_method: str | None = None
    orbit_periods: int | None = None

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


#: The metrics of schema version 1 (the seven sweep metrics).
_V1_METRICS = METRIC_NAMES[:7]
#: The columns of the ``points`` table, in order.
_V1_COLUMNS = ("key", "params", "omega", "mu_s", "periods", "discard", "status",
               *_V1_METRICS, "error", "traceback", "elapsed", "created")
#: The columns schema version 2 adds (see the module docstring), with their types.
_V2_ADDED = (("method", "TEXT"), ("steady_method", "TEXT"), ("orbit_periods", "INTEGER"))
#: The columns schema version 3 adds: the knee metrics.
_V3_ADDED = tuple((name, "REAL") for name in METRIC_NAMES[7:])
_POINT_COLUMNS = _V1_COLUMNS + tuple(name for name, _ in _V2_ADDED + _V3_ADDED)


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
        v2 = _V1_COLUMNS + tuple(name for name, _ in _V2_ADDED)
        if columns not in (_POINT_COLUMNS, v2, _V1_COLUMNS):
            raise StoreError(f"{self.path}: its points table is not a sweep store's (columns "
                             f"{', '.join(columns)})")

    def _create(self) -> None:
        metric_cols = ",\n".join(f"    {name} REAL" for name in _V1_METRICS)
        knee_cols = ",\n".join(f"    {name} {kind}" for name, kind in _V3_ADDED)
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
    created TEXT NOT NULL,
    method TEXT,
    steady_method TEXT,
    orbit_periods INTEGER,
{knee_cols}
)""")
            cur.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)",
                        (str(_SCHEMA_VERSION),))
            row = cur.execute("SELECT value FROM meta WHERE name = 'schema_version'").fetchone()
            if row[0] in ("1", "2"):    # upgrade in place: the columns versions 2, 3 add
                columns = [r[1] for r in cur.execute("PRAGMA table_info(points)")]
                for name, kind in _V2_ADDED + _V3_ADDED:
                    if name not in columns:
                        cur.execute(f"ALTER TABLE points ADD COLUMN {name} {kind}")
                cur.execute("UPDATE meta SET value = ? WHERE name = 'schema_version'",
                            (str(_SCHEMA_VERSION),))
                row = (str(_SCHEMA_VERSION),)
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
             elapsed: float | None, method: Mapping | None) -> None:
        params = _canonical_params(params)
        if key != point_key(params, periods, discard, method):
            raise ValueError("key does not match point_key(params, periods, discard, method)")
        both = [None if metrics is None else _nan_to_none(metrics[name]) for name in METRIC_NAMES]
        values, knee = both[:len(_V1_METRICS)], both[len(_V1_METRICS):]
        steady = None if metrics is None else metrics.get("steady_method")
        orbit = None if metrics is None else metrics.get("orbit_periods")
        created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds")
        placeholders = ", ".join("?" * len(_POINT_COLUMNS))
        with self._transaction() as cur:
            cur.execute(
                f"INSERT OR REPLACE INTO points ({', '.join(_POINT_COLUMNS)}) "
                f"VALUES ({placeholders})",
                [key, json.dumps(params), params["omega"], params["mu_s"], int(periods),
                 int(discard), status, *values, error, traceback,
                 None if elapsed is None else _nan_to_none(elapsed), created,
                 _method_text(method), None if steady is None else str(steady),
                 None if orbit is None else int(orbit), *knee])

    def put_result(self, key: str, params: Mapping, periods: int, discard: int,
                   metrics: Mapping, elapsed: float | None = None, *,
                   method: Mapping | None = None) -> None:
        """Record (and commit) a finished point.

        Parameters
        ----------
        key : str
            :func:`point_key` of ``params``, ``periods``, ``discard``, ``method``.
        params : mapping
            The point's eleven parameter fields.
        periods, discard : int
        metrics : mapping
            Every name of :data:`METRIC_NAMES` to a float; for a shot point also
            ``steady_method`` and ``orbit_periods`` (stored when present).
        elapsed : float, optional
            Worker wall time [s].
        method : mapping, optional
            The shooting options of the point (as for :func:`point_key`).

        Raises
        ------
        ValueError
            When ``key`` does not match the point.
        """
        self._put(key, params, periods, discard, "ok", metrics, None, None, elapsed, method)

    def put_error(self, key: str, params: Mapping, periods: int, discard: int, error: str,
                  traceback: str | None = None, elapsed: float | None = None, *,
                  method: Mapping | None = None) -> None:
        """Record (and commit) a point whose computation raised.

        Parameters
        ----------
        key, params, periods, discard, method
            As for :meth:`put_result`.
        error : str
            ``"ExceptionType: message"``.
        traceback : str, optional
        elapsed : float, optional
        """
        self._put(key, params, periods, discard, "error", None, str(error), traceback, elapsed,
                  method)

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
        error, traceback, elapsed, created, method, steady, orbit = row[5 + len(METRIC_NAMES):]
        return PointRecord(key=key, params=json.loads(params), periods=int(periods),
                           discard=int(discard), status=status, metrics=metrics, error=error,
                           traceback=traceback, elapsed=_none_to_nan(elapsed), created=created,
                           method=None if method is None else json.loads(method),
                           steady_method=steady,
                           orbit_periods=None if orbit is None else int(orbit))

    _SELECT = ("SELECT key, params, periods, discard, status, " + ", ".join(METRIC_NAMES)
               + ", error, traceback, elapsed, created, method, steady_method, orbit_periods "
                 "FROM points")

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
            The path (format of :func:`write_points_csv`; with its
            ``steady_method`` and ``orbit_periods`` columns when the store holds
            points of a shooting sweep; a default point is ``long-run``, 0).
        """
        rows = []
        shooting = False
        for rec in self.records():
            shooting = shooting or rec.method is not None
            # a default point that finished is a long run
            steady = rec.steady_method or ("long-run" if rec.ok and rec.method is None else "")
            rows.append({**rec.params, "periods": rec.periods, "discard": rec.discard,
                         "status": rec.status, **rec.metrics, "error": rec.error,
                         "steady_method": steady, "orbit_periods": rec.orbit_periods or 0})
        return write_points_csv(path, rows, shooting=shooting)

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
