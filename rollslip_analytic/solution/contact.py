"""Quantities of a solution that jump at switches: the contact velocity, force and power.

:func:`contact_quantity` evaluates them for :class:`~rollslip_analytic.solution.Solution`
(its ``contact_velocity``, ``contact_force`` and ``power``), computing states only
where the quantity needs them: rolling segments for the force, slipping ones for
``vc`` and the power (``docs/model.md``, section 3).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..model.forces import (contact_velocity_array as _vc, kinetic_friction as _kinetic,
                            rolling_force_array as _rolling_force)
from ..model.regimes import REGIME_BY_CODE

if TYPE_CHECKING:
    from .core import Solution

__all__ = ["SIGN_OF_CODE", "contact_quantity"]

#: The slip sign of each regime code.
SIGN_OF_CODE = np.array([r.sign for r in REGIME_BY_CODE], dtype=int)


def contact_quantity(sol: "Solution", t: Any, side: str, what: str) -> Any:
    """``vc`` (``what="vc"``), the contact force ``P`` (``"force"``) or the power ``P vc``
    (``"power"``) of ``sol`` at times ``t``, with the breakpoint rule ``side``."""
    shape, ts, idx, order = sol._sorted(t, side)
    p = sol.params
    codes = sol._table.regime[idx]
    roll = codes == 0
    if what == "force":
        out = SIGN_OF_CODE[codes] * _kinetic(p, ts, np)
        if roll.any():
            tr = ts[roll]
            y = sol.states_in(idx[roll], tr)
            out[roll] = _rolling_force(p, tr, y[0], y[1])
    else:
        out = np.zeros(ts.size)
        slip = ~roll
        if slip.any():
            y = sol.states_in(idx[slip], ts[slip])
            vc = _vc(p, y[1], y[3])
            out[slip] = vc if what == "vc" else (
                (_kinetic(p, ts[slip], np) * SIGN_OF_CODE[codes[slip]]) * vc)
    return sol._unsorted(out, order, shape)
