"""The parameters as a flat float64 vector, for compiled code.

Compiled functions (the rulebook :mod:`.rules`, the exact kernel) take the
parameters as one ``float64`` array instead of a :class:`DiskParams` object.
The vector holds the fields and the derived values exactly as the object
computes them (``m_eff``, ``1 - gamma``, ``mu_s m g``, ``mu_k m g``), so the
compiled and the interpreted rules see the same numbers.  Regimes and end
reasons are small integers there: :data:`REGIME_CODES` and :data:`REASON_CODES`
are the one place they are defined.
"""

from __future__ import annotations

import math

import numpy as np

from .params import DiskParams

__all__ = ["M", "K", "C", "R", "I", "L", "F", "W", "MU_S", "MU_K", "G", "M_EFF", "OMG",
           "THR", "FK", "RESUME", "N_PARAMS", "ROLL", "SLIP_POS", "SLIP_NEG", "SLIP_ONSET",
           "STICK", "REVERSAL", "T_END", "NO_END", "params_vector"]

# indices into the vector
M, K, C, R, I, L, F, W, MU_S, MU_K, G = range(11)
M_EFF, OMG, THR, FK, RESUME = range(11, 16)
N_PARAMS = 16

#: Regime codes: rolling, positive slip, negative slip (``Regime`` in this order).
ROLL, SLIP_POS, SLIP_NEG = 0, 1, 2
#: End-reason codes (``EndReason`` in this order), and "the event is no end".
SLIP_ONSET, STICK, REVERSAL, T_END = 0, 1, 2, 3
NO_END = -1


def params_vector(params: DiskParams) -> np.ndarray:
    """The vector of ``params`` (cached on the object: it is immutable).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    numpy.ndarray
        Shape ``(N_PARAMS,)``; shared, not to be modified.
    """
    vec = params._derived.get("_vector")
    if vec is None:
        p = params
        vec = np.array([p.m, p.k, p.c, p.R, p.I, p.L, p.F, p.omega, p.mu_s, p.mu_k, p.g,
                        p.m_eff, p.one_minus_gamma, p.static_limit, p.kinetic_force,
                        2.0 * math.pi / max(p.omega, math.sqrt(p.k / p.m)) / 16.0],
                       dtype=np.float64)
        p._derived["_vector"] = vec
    return vec
