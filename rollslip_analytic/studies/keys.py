"""The store key of a sweep point: a hash of everything that determines its metrics.

:func:`point_key` hashes a canonical JSON document of the point's full parameter set,
its run length, :data:`METRICS_VERSION` and, for ``sweep(method="shooting")``, the
shooting options (:mod:`rollslip_analytic.studies.store`).
"""

from __future__ import annotations

import hashlib
import json
import math
from typing import Any, Mapping

from ..model.params import LOAD_FIELDS
from .points_csv import PARAM_NAMES

__all__ = ["METRICS_VERSION", "point_key"]

#: Part of every point key: bump it when the definition or the numerical method of
#: the metrics changes, so that old rows are not silently reused.  Version 2 added
#: the knee metrics (sliding-rolling ratio, frictional work, wear index, peak contact
#: force): a point stored by version 1 lacks them and is computed again.
METRICS_VERSION = 2


def _canonical_params(params: Mapping) -> dict:
    missing = [name for name in PARAM_NAMES if name not in params]
    if missing:
        raise ValueError(f"params is missing {missing}; pass DiskParams.to_dict() (I resolved)")
    out: dict[str, Any] = {}
    for name in PARAM_NAMES:
        value = float(params[name])
        if not math.isfinite(value):
            raise ValueError(f"params[{name!r}] must be finite, got {params[name]!r}")
        out[name] = value
    # the loading beyond the single sinusoid, only where it is set (DiskParams.to_dict
    # leaves it out otherwise), so a single-harmonic point keeps its key
    for name in LOAD_FIELDS:
        if name in params:
            value = params[name]
            if name in ("harmonics", "normal_harmonics"):
                out[name] = [[int(j), float(a), float(ph)] for j, a, ph in value]
            else:
                out[name] = float(value)
    return out


def _canonical_method(method: Mapping | None) -> dict | None:
    if method is None:
        return None
    out = {str(k): method[k] for k in method}
    if out.get("method") != "shooting":
        raise ValueError(f"method must be None or the options of a shooting sweep, got {method!r}")
    return out


def _method_text(method: Mapping | None) -> str | None:
    doc = _canonical_method(method)
    return None if doc is None else json.dumps(doc, sort_keys=True, separators=(",", ":"))


def point_key(params: Mapping, periods: int, discard: int,
              method: Mapping | None = None) -> str:
    """The store key of one sweep point.

    Parameters
    ----------
    params : mapping
        All eleven parameter fields of the point (``DiskParams.to_dict()``),
        including its ``omega`` and ``mu_s``.
    periods, discard : int
        Run length and discarded transient, in forcing periods.
    method : mapping, optional
        ``None`` for a default (long-run) point; for ``sweep(method="shooting")``
        the options ``{"method": "shooting", "max_period": ..., "transient_periods":
        ...}`` (:func:`~rollslip_analytic.studies.sweep.sweep`).

    Returns
    -------
    str
        Hex SHA-256 of a canonical JSON document of the parameters (floats at
        ``repr`` precision, so bit-different values give different keys),
        ``periods``, ``discard``, :data:`METRICS_VERSION` and ``method`` when it is
        not ``None`` (so a default point keeps the key of schema version 1).
    """
    doc = {"params": _canonical_params(params), "periods": int(periods),
           "discard": int(discard), "metrics_version": METRICS_VERSION}
    steady = _canonical_method(method)
    if steady is not None:
        doc["steady"] = steady
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("ascii")).hexdigest()
