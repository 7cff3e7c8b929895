"""The result of a sweep: metric arrays over a ``(mu_s, omega)`` grid, and their CSV form."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Iterator, Mapping, cast

import numpy as np

from ..model.params import DiskParams
from .metrics import METRIC_NAMES
from .points_csv import PARAM_NAMES, read_points_csv, write_points_csv

__all__ = ["SweepResult"]


def _readonly(arr: np.ndarray) -> np.ndarray:
    """``arr`` itself, made read-only."""
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Metrics of a ``(mu_s, omega)`` grid.

    Attributes
    ----------
    base_params : DiskParams
        The parameters of every point except ``omega`` and ``mu_s``.
    omegas, mu_s_values : ndarray
        The grid axes (read-only float arrays).
    periods, discard : int
        Each point is a run of ``periods`` forcing periods from rest, averaged
        over the last ``periods - discard``.
    rms_displacement, rms_slip_velocity, rms_power, mean_power, slip_fraction, \
slips_per_period, theta_drift, sliding_rolling_ratio, frictional_work, wear_index, \
peak_contact_force : ndarray
        Read-only arrays of shape ``(len(mu_s_values), len(omegas))``; see
        :class:`SteadyStateMetrics`.  **A failed point holds NaN** in every
        array; its error is in ``errors``.
    errors : mapping
        ``{(i_mu, j_omega): "ExceptionType: message"}`` of the failed points.
    stats : mapping
        ``n_points``, ``n_computed`` (this call), ``n_reused`` (from the store),
        ``n_errors``, ``wall_time`` [s], ``cpu_time`` (sum of the workers' wall
        times of the computed points) and ``executor`` (a description).
    method : {"long-run", "shooting"}
        How the sweep computed its steady states (``sweep(method=...)``).  The CSV
        of :meth:`to_csv` records it (a shooting sweep's file has the
        ``steady_method`` and ``orbit_periods`` columns) and :meth:`from_csv` reads
        it back.
    steady_method : ndarray or None
        For ``method="shooting"``: per point (shape :attr:`shape`, read-only, of
        str) ``"shooting"`` where a stable orbit gave the metrics, ``"long-run"``
        where the point fell back to the long run, ``""`` for a failed point.
        ``None`` for a long-run sweep (every point is a long run).  Written and
        read back by :meth:`to_csv` and :meth:`from_csv`.
    orbit_periods : ndarray or None
        For ``method="shooting"``: the orbit's period in forcing periods per point
        (int, 0 where the long run was used or the point failed); else ``None``.
    """

    base_params: DiskParams
    omegas: np.ndarray
    mu_s_values: np.ndarray
    periods: int
    discard: int
    rms_displacement: np.ndarray
    rms_slip_velocity: np.ndarray
    rms_power: np.ndarray
    mean_power: np.ndarray
    slip_fraction: np.ndarray
    slips_per_period: np.ndarray
    theta_drift: np.ndarray
    sliding_rolling_ratio: np.ndarray
    frictional_work: np.ndarray
    wear_index: np.ndarray
    peak_contact_force: np.ndarray
    errors: Mapping = field(default_factory=dict)
    stats: Mapping = field(default_factory=dict)
    method: str = "long-run"
    steady_method: np.ndarray | None = field(default=None, repr=False)
    orbit_periods: np.ndarray | None = field(default=None, repr=False)

    @property
    def shape(self) -> tuple[int, int]:
        """``(len(mu_s_values), len(omegas))``, the shape of every metric array."""
        return (len(self.mu_s_values), len(self.omegas))

    def metric(self, name: str) -> np.ndarray:
        """The array of one metric.

        Parameters
        ----------
        name : str
            One of :data:`~rollslip_analytic.studies.metrics.METRIC_NAMES`.

        Returns
        -------
        ndarray
            Read-only, shape :attr:`shape`.

        Raises
        ------
        KeyError
            For an unknown name.
        """
        if name not in METRIC_NAMES:
            raise KeyError(f"unknown metric {name!r}; known: {METRIC_NAMES}")
        return getattr(self, name)

    def point_params(self, i_mu: int, j_omega: int) -> DiskParams:
        """The full parameters of one grid point.

        Parameters
        ----------
        i_mu, j_omega : int
            Indices into :attr:`mu_s_values` and :attr:`omegas`.

        Returns
        -------
        DiskParams
        """
        return self.base_params.replace(omega=float(self.omegas[j_omega]),
                                        mu_s=float(self.mu_s_values[i_mu]))

    def _rows(self) -> Iterator[dict]:
        base = self.base_params.to_dict()
        for i, mu in enumerate(self.mu_s_values):
            for j, w in enumerate(self.omegas):
                err = self.errors.get((i, j))
                row = {**base, "omega": float(w), "mu_s": float(mu), "periods": self.periods,
                       "discard": self.discard, "status": "error" if err else "ok", "error": err}
                for name in METRIC_NAMES:
                    row[name] = float(getattr(self, name)[i, j])
                if self.steady_method is not None:
                    row["steady_method"] = str(self.steady_method[i, j])
                if self.orbit_periods is not None:
                    row["orbit_periods"] = int(self.orbit_periods[i, j])
                yield row

    def to_csv(self, path: str | os.PathLike, comment: str | None = None) -> str:
        """Write the grid as CSV, one row per point, ``mu_s`` major and ``omega`` minor.

        Parameters
        ----------
        path : str or os.PathLike
            The file; its directory must exist.
        comment : str, optional
            A first line (e.g. a provenance stamp), written as a ``#`` comment.

        Returns
        -------
        str
            The path.

        Notes
        -----
        The format of :func:`rollslip_analytic.studies.points_csv.write_points_csv`:
        every parameter field, ``periods``, ``discard``, ``status``, the seven
        metrics, ``error``; floats exact.  A shooting sweep (``method="shooting"``)
        adds the columns ``steady_method`` and ``orbit_periods`` per point.
        """
        return write_points_csv(path, self._rows(), comment,
                                shooting=self.method == "shooting")

    @classmethod
    def from_csv(cls, path: str | os.PathLike) -> "SweepResult":
        """Read a file written by :meth:`to_csv`.

        Parameters
        ----------
        path : str or os.PathLike

        Returns
        -------
        SweepResult
            Exact round trip of the grid, the metrics and the errors; ``stats``
            is empty.  A file with the ``steady_method`` and ``orbit_periods``
            columns gives ``method="shooting"`` and those arrays; any other
            ``method="long-run"``.

        Raises
        ------
        ValueError
            For a file that is not a full grid in the order :meth:`to_csv` writes.
        """
        rows = read_points_csv(path)
        if not rows:
            raise ValueError(f"{path}: no points")
        mus = list(dict.fromkeys(r["mu_s"] for r in rows))
        omegas = list(dict.fromkeys(r["omega"] for r in rows))
        if len(rows) != len(mus) * len(omegas):
            raise ValueError(f"{path}: the rows do not form a full (mu_s, omega) grid")
        first = rows[0]
        shape = (len(mus), len(omegas))
        arrays = {name: np.full(shape, np.nan) for name in METRIC_NAMES}
        shot = "steady_method" in first
        steady: Any = np.full(shape, "", dtype=object) if shot else None
        orbit: Any = np.zeros(shape, dtype=np.int64) if shot else None
        errors = {}
        for n, r in enumerate(rows):
            i, j = divmod(n, len(omegas))
            if r["mu_s"] != mus[i] or r["omega"] != omegas[j]:
                raise ValueError(f"{path}: row {n + 2} is out of grid order")
            for name in METRIC_NAMES:
                arrays[name][i, j] = r[name]
            if shot:
                steady[i, j] = r["steady_method"]
                orbit[i, j] = r["orbit_periods"]
            if r["status"] == "error":
                errors[(i, j)] = r["error"] or ""
        base = _base_from_row(first)
        shooting: dict[str, Any] = {} if not shot else {
            "method": "shooting", "steady_method": _readonly(steady),
            "orbit_periods": _readonly(orbit)}
        return cls(base_params=base, omegas=_readonly(np.array(omegas)),
                   mu_s_values=_readonly(np.array(mus)), periods=first["periods"],
                   discard=first["discard"], errors=MappingProxyType(errors),
                   stats=MappingProxyType({}),
                   **shooting,
                   **cast("dict[str, Any]", {k: _readonly(v) for k, v in arrays.items()}))

    def summary_rows(self) -> list[dict]:
        """One summary per ``mu_s``.

        Returns
        -------
        list of dict
            Per ``mu_s``: ``peak_rms_displacement`` and its ``omega_at_peak``, the
            slipping band ``slip_band_low``/``slip_band_high`` (lowest and highest
            ``omega`` with ``slip_fraction > 0``; NaN when none slips) and its
            ``n_slipping`` points, ``max_rms_slip_velocity``, ``max_rms_power`` and
            ``n_errors``.
        """
        out = []
        for i, mu in enumerate(self.mu_s_values):
            rd = self.rms_displacement[i]
            finite = np.isfinite(rd)
            if finite.any():
                j = int(np.nanargmax(rd))
                peak, w_peak = float(rd[j]), float(self.omegas[j])
            else:
                peak = w_peak = math.nan
            slipping = np.flatnonzero(np.nan_to_num(self.slip_fraction[i]) > 0)
            band = ((float(self.omegas[slipping[0]]), float(self.omegas[slipping[-1]]))
                    if slipping.size else (math.nan, math.nan))
            out.append({
                "mu_s": float(mu), "peak_rms_displacement": peak, "omega_at_peak": w_peak,
                "slip_band_low": band[0], "slip_band_high": band[1],
                "n_slipping": int(slipping.size),
                "max_rms_slip_velocity": float(np.nanmax(self.rms_slip_velocity[i]))
                if finite.any() else math.nan,
                "max_rms_power": float(np.nanmax(self.rms_power[i])) if finite.any() else math.nan,
                "n_errors": sum(1 for (ii, _) in self.errors if ii == i),
            })
        return out

    def __repr__(self) -> str:
        shot = "" if self.method == "long-run" else f", method={self.method!r}"
        return (f"SweepResult({len(self.mu_s_values)} mu_s x {len(self.omegas)} omegas, "
                f"periods={self.periods}, discard={self.discard}{shot}, "
                f"{len(self.errors)} errors)")


def _base_from_row(row: Mapping) -> DiskParams:
    """Base parameters from a CSV row; the row's own ``mu_s`` may be invalid
    (an error point), so it is replaced by the valid ``max(mu_s, mu_k)``."""
    fields = {k: row[k] for k in PARAM_NAMES}
    fields["mu_s"] = max(fields["mu_s"], fields["mu_k"])
    return DiskParams.from_dict(fields)
