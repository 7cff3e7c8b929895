"""Compiled rigorous bounds of the extra harmonics' parts, for the proven event scan.

:mod:`._bounds` bounds a segment's derivatives from its closed form; with extra
harmonics (:mod:`._harm`) the solution is the single-harmonic form with the total
homogeneous part (its own plus ``hh0 Phi0 + hh1 Phi1``) plus one forced part per
harmonic, and the exit functions carry the moving friction limit (rolling) or the
slip's extra angular acceleration.  By the triangle inequality each part is bounded
on its own and the bounds add:

* a harmonic in the particular form: ``|d^k/dt^k Im(W_j e^{i nu sig})| <= |W_j| nu^k``,
  ``|W_j| = |c_j| / |Z_j|`` a regime constant (``RC_HFA``, ``RC_HFB`` for the two
  orders the scan uses);
* a harmonic in the divided-difference form: the bound of ``_bounds.derivative_bound``
  for the single harmonic, ``|c_j| |invd_j| sum_i C(k,i) nu^(k-i) (|phi_1^(i)| +
  |phi_2^(i)|)`` (it grows linearly in time at exact undamped resonance);
* rolling, ``|d^k/dt^k mu_s N(t)| <= mu_s sum |B_j| nu^k``; slip, ``|R theta^(k+1)|``'s
  harmonic part ``<= R sum |X_j| nu^(k-1)`` (``RC_XM2``, ``RC_XM3``).

Every bound carries the safety factor ``_bounds.BOUND_SAFETY`` where it is used.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from .layout import (HB_A1I, HB_A1R, HB_A2I, HB_A2R, HB_CAP0, HB_DA0, HB_DA1, HB_DB0, HB_DB1,
                     HB_DD, HB_INVDI, HB_INVDR, HB_IZI, HB_IZR, HB_KMAG, HB_N, HB_NU, HB_XI,
                     HB_XR, N_RC, RC_HDD, RC_HP, RC_NH, RC_R)

__all__ = ["dd_window_bounds", "harm_derivative_bound", "aux_bound"]


@kernel
def dd_window_bounds(rc: np.ndarray, s2: float, E: float) -> tuple[float, float]:
    """Bounds of the two scan orders' derivatives of the divided-difference harmonics
    on a window ending at local time ``s2``, ``E`` the decay factor at its start."""
    if rc[RC_HDD] == 0.0:
        return 0.0, 0.0
    ma = mb = 0.0
    for b in range(int(rc[RC_NH])):
        o = N_RC + HB_N * b
        if rc[o + HB_DD] == 0.0:
            continue
        cap = rc[o + HB_CAP0]
        j0 = 2.0 * s2 if 2.0 * s2 < cap else cap
        ma += rc[o + HB_DA0] * j0 + rc[o + HB_DA1] * E
        mb += rc[o + HB_DB0] * j0 + rc[o + HB_DB1] * E
    return ma, mb


@kernel
def _comb(n: int, k: int) -> float:
    c = 1
    for j in range(k):
        c = c * (n - j) // (j + 1)
    return float(c)


@kernel
def harm_derivative_bound(rc: np.ndarray, k: int, s1: float, s2: float) -> float:
    """A bound of the ``k``-th derivative of the harmonics' forced parts on local times
    ``[s1, s2]`` (``s2`` may be ``inf``), without the safety factor."""
    tot = 0.0
    E1 = math.exp(-rc[RC_HP] * s1)
    for b in range(int(rc[RC_NH])):
        o = N_RC + HB_N * b
        nu = rc[o + HB_NU]
        if rc[o + HB_DD] == 0.0:
            tot += (rc[o + HB_KMAG] * math.hypot(rc[o + HB_IZR], rc[o + HB_IZI])
                    * math.pow(nu, float(k)))
            continue
        n1 = abs(complex(rc[o + HB_A1R], rc[o + HB_A1I]))
        n2 = abs(complex(rc[o + HB_A2R], rc[o + HB_A2I]))
        part = 0.0
        for i in range(k + 1):
            if i == 0:
                b1 = s2 if n1 == 0 else min(s2, 2.0 / n1)
                b2 = min(s2, 2.0 / n2)
            else:
                b1 = math.pow(n1, float(i - 1)) * E1
                b2 = math.pow(n2, float(i - 1)) * E1
            part += _comb(k, i) * math.pow(nu, float(k - i)) * (b1 + b2)
        tot += rc[o + HB_KMAG] * abs(complex(rc[o + HB_INVDR], rc[o + HB_INVDI])) * part
    return tot


@kernel
def aux_bound(rc: np.ndarray, k: int, slip: bool) -> float:
    """``sum |X_j| nu^k`` (rolling: a bound of the ``k``-th derivative of the friction
    limit's harmonic part), times ``R`` in slip (of ``R`` times the ``(k+1)``-th
    derivative of theta's harmonic part), without the safety factor."""
    tot = 0.0
    for b in range(int(rc[RC_NH])):
        o = N_RC + HB_N * b
        tot += abs(complex(rc[o + HB_XR], rc[o + HB_XI])) * math.pow(rc[o + HB_NU], float(k))
    return tot * rc[RC_R] if slip else tot
