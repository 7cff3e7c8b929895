"""The parameters as a flat float64 vector, for compiled code.

Compiled functions (the rulebook :mod:`.rules`, the exact kernel) take the
parameters as one ``float64`` array instead of a :class:`DiskParams` object.
The vector holds the fields and the derived values exactly as the object
computes them (``m_eff``, ``1 - gamma``, ``mu_s m g``, ``mu_k m g``), so the
compiled and the interpreted rules see the same numbers.  Regimes and end
reasons are small integers there: :data:`REGIME_CODES` and :data:`REASON_CODES`
are the one place they are defined.

The loading beyond the single sinusoid (``DiskParams.F_mean``, ``harmonics``,
``N_mean``, ``normal_harmonics``) follows the fixed part: ``F_MEAN``, ``N_MEAN``,
the counts ``N_FH`` (shear harmonics) and ``N_NH`` (normal-load harmonics), then
from ``HARM`` one term of ``TERM`` values ``(j, A_j, phi_j, sin phi_j, cos phi_j)``
per shear harmonic and after them one ``(j, B_j, psi_j, sin psi_j, cos psi_j)`` per
normal-load harmonic (:func:`shear_term`, :func:`normal_term` give their offsets).  With the loading unset the counts are
zero and the fixed part is bit for bit what it always was.
"""

from __future__ import annotations

import math

import numpy as np

from .params import DiskParams

__all__ = ["M", "K", "C", "R", "I", "L", "F", "W", "MU_S", "MU_K", "G", "M_EFF", "OMG",
           "THR", "FK", "RESUME", "N_PARAMS", "ROLL", "SLIP_POS", "SLIP_NEG", "SLIP_ONSET",
           "STICK", "REVERSAL", "T_END", "NO_END", "F_MEAN", "N_MEAN", "N_FH", "N_NH", "HARM", "TERM",
           "shear_term", "normal_term", "params_vector"]

# indices into the vector
M, K, C, R, I, L, F, W, MU_S, MU_K, G = range(11)
M_EFF, OMG, THR, FK, RESUME = range(11, 16)
#: The fixed part's length (the single-harmonic model's whole vector before the loading).
N_PARAMS = 16
F_MEAN, N_MEAN, N_FH, N_NH = range(16, 20)
#: Offset of the first harmonic term, and the length of one.
HARM = 20
TERM = 5

#: Regime codes: rolling, positive slip, negative slip (``Regime`` in this order).
ROLL, SLIP_POS, SLIP_NEG = 0, 1, 2
#: End-reason codes (``EndReason`` in this order), and "the event is no end".
SLIP_ONSET, STICK, REVERSAL, T_END = 0, 1, 2, 3
NO_END = -1


def shear_term(i: int) -> int:
    """Offset of shear harmonic ``i`` (0-based): ``P[o:o+5] = j, A_j, phi_j, sin phi_j,
    cos phi_j``."""
    return HARM + TERM * i


def normal_term(P: np.ndarray, i: int) -> int:
    """Offset of normal-load harmonic ``i`` (0-based) in ``P``: ``j, B_j, psi_j, sin psi_j,
    cos psi_j``."""
    return HARM + TERM * (int(P[N_FH]) + i)


def params_vector(params: DiskParams) -> np.ndarray:
    """The vector of ``params`` (cached on the object: it is immutable).

    Parameters
    ----------
    params : DiskParams

    Returns
    -------
    numpy.ndarray
        Shape ``(HARM + TERM (len(harmonics) + len(normal_harmonics)),)``; shared, not to
        be modified.
    """
    vec = params._derived.get("_vector")
    if vec is None:
        p = params
        head = [p.m, p.k, p.c, p.R, p.I, p.L, p.F, p.omega, p.mu_s, p.mu_k, p.g,
                p.m_eff, p.one_minus_gamma, p.static_limit, p.kinetic_force,
                2.0 * math.pi / max(p.omega, math.sqrt(p.k / p.m)) / 16.0,
                p.F_mean, p.normal_load, float(len(p.harmonics)),
                float(len(p.normal_harmonics))]
        for j, amp, phase in p.harmonics + p.normal_harmonics:
            head += [float(j), amp, phase, math.sin(phase), math.cos(phase)]
        vec = np.array(head, dtype=np.float64)
        p._derived["_vector"] = vec
    return vec
