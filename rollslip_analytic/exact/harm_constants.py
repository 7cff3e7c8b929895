"""Per-regime constants of the extra harmonics: the loading beyond ``F sin(omega t)``.

With shear harmonics ``A_j sin(j omega t + phi_j)`` and a normal load ``N(t) = N_mean +
sum_j B_j sin(j omega t + psi_j)`` (``docs/model.md`` sections 1 and 3) every regime's
equation stays linear with constant coefficients,

    y'' + p y' + q y = A sin(omega t) + C + sum_j Im(c_j e^{i j omega t}),

with one complex amplitude ``c_j`` per distinct harmonic number ``j`` (shear and
normal-load terms of the same ``j`` merged):

* rolling: ``c_j = A_j e^{i phi_j} / m_eff``; the normal load does not move the
  centre, it moves the friction limit ``mu_s N(t)``, whose harmonic part is
  ``sum_j Im(X_j e^{i j omega t})`` with ``X_j = mu_s B_j e^{i psi_j}``;
* slip ``s``: ``m x'' = Q - s mu_k N(t)`` gives ``c_j = (A_j e^{i phi_j} - s mu_k B_j
  e^{i psi_j}) / m``, and ``I theta'' = s mu_k N(t) R`` the extra angular acceleration
  ``sum_j Im(X_j e^{i j omega t})`` with ``X_j = s mu_k B_j R e^{i psi_j} / I``.

Each harmonic has its own response: ``Z_j = q - (j omega)^2 + i p j omega``, and the
divided-difference form of ``exact/closed_form.py`` when ``|Z_j| <
RESONANCE_SWITCH max(q, (j omega)^2)`` (underdamped), so each can resonate on its own
(rolling at ``j omega = w_roll``, slip at ``j omega = w_n``).  This module computes the
constants once per parameter set (:func:`harmonic_columns`); :mod:`.layout` appends
them to the regime table, :mod:`._harm` and :mod:`._harm_bounds` use them.
"""

from __future__ import annotations

import cmath
import math
from typing import cast

import numpy as np

from ..model.params import DiskParams
from .constants import RESONANCE_SWITCH, UNDER, RegimeConstants
from .layout import (HB_A1I, HB_A1R, HB_A2I, HB_A2R, HB_CAP0, HB_DA0, HB_DA1, HB_DB0, HB_DB1,
                     HB_DD, HB_INU, HB_INVDI, HB_INVDR, HB_IZI, HB_IZR, HB_J, HB_KI, HB_KMAG, HB_KR,
                     HB_N, HB_NU, HB_OMM, HB_XI, HB_XR, LBIN_WIDEN, MAX_BLOCKS, N_LBIN, N_RC,
                     RC_ENVX,
                     RC_FTERMS, RC_HDD, RC_HFA, RC_HFB, RC_NH, RC_NUMAX, RC_SFACT, RC_XLIP, RC_THRMIN,
                     RC_XM2, RC_XM3, RC_XNOISE)

__all__ = ["harmonic_numbers", "harmonic_columns", "limit_table"]

#: Sample intervals per bin of :func:`limit_table`.
_LBIN_SAMPLES = 16


def harmonic_numbers(params: DiskParams) -> tuple[int, ...]:
    """The distinct harmonic numbers ``j`` of ``harmonics`` and ``normal_harmonics``,
    sorted (one block of constants each)."""
    js = sorted({j for j, _, _ in params.harmonics} | {j for j, _, _ in params.normal_harmonics})
    if len(js) > MAX_BLOCKS:      # cannot happen with load_terms.MAX_HARMONICS = 16
        raise ValueError(f"at most {MAX_BLOCKS} distinct harmonics, got {len(js)}")
    return tuple(js)


def limit_table(js: tuple[int, ...], X: list[complex]) -> np.ndarray:
    """Rigorous lower bounds of ``h(theta) = sum_j Im(X_j e^{i j theta})`` (the rolling
    friction limit's harmonic part at the forcing phase ``theta = omega t``) on the
    ``N_LBIN`` bins ``[k, k + 1] 2 pi / N_LBIN`` of ``[0, 2 pi)``, each widened by
    ``LBIN_WIDEN`` of its width on both sides.

    On a sample interval of width ``d`` a function with ``|h''| <= M`` stays above the
    smaller end value less ``M d^2 / 8`` (its chord less the largest deviation of a
    parabola of curvature ``M``); here ``M = sum |X_j| j^2``, and the evaluation's own
    rounding (``|h| <= sum |X_j|``, arguments below ``2 pi j``) is covered by taking off
    ``1e-12 sum |X_j| max(1, j)`` more."""
    width = 2.0 * math.pi / N_LBIN
    widen = LBIN_WIDEN * width
    edges = np.arange(N_LBIN) * width
    th = np.linspace(edges - widen, edges + width + widen, _LBIN_SAMPLES + 1, axis=1)
    h = np.zeros_like(th)
    curv = mag = 0.0
    for j, x in zip(js, X):
        if x != 0:
            h += (x * np.exp(1j * j * th)).imag
            curv += abs(x) * j * j
            mag += abs(x) * max(1, j)
    d = (width + 2.0 * widen) / _LBIN_SAMPLES
    return np.minimum(h[:, :-1], h[:, 1:]).min(axis=1) - curv * d * d / 8.0 - 1e-12 * mag


def _comb(n: int, k: int) -> float:
    return float(math.comb(n, k))


def harmonic_columns(params: DiskParams, rc: RegimeConstants, row: np.ndarray) -> None:
    """Fill the harmonic columns of one regime-table row ``row`` (its fixed part already
    filled from ``rc``): the summary columns ``RC_NH ... RC_ENVX`` and one block of
    ``HB_N`` columns per harmonic from column ``N_RC``; and widen the scan's step cap
    scale check to the highest harmonic (the scan's step cap stays the single
    harmonic's: the harmonics' bounds hold on any window)."""
    js = harmonic_numbers(params)
    shear = {j: a * cmath.exp(1j * ph) for j, a, ph in params.harmonics}
    normal = {j: b * cmath.exp(1j * ps) for j, b, ps in params.normal_harmonics}
    s = rc.s
    w, p, q, hp = rc.omega, rc.p, rc.q, rc.hp
    ka = 4 if s == 0 else 3
    kb = ka + 1
    I = cast(float, params.I)
    hfa = hfb = xm2 = xm3 = envx = kmag = xmag = 0.0
    any_dd = False
    nu_max = w
    xs = []
    for b, j in enumerate(js):
        o = N_RC + HB_N * b
        nu = j * w
        nu_max = max(nu_max, nu)
        if s == 0:
            c = shear.get(j, 0j) / params.m_eff
            X = params.mu_s * normal.get(j, 0j)
            xs.append(X)
        else:
            c = (shear.get(j, 0j) - s * params.mu_k * normal.get(j, 0j)) / params.m
            X = s * params.mu_k * params.R * normal.get(j, 0j) / I
        Z = complex(q - nu * nu, p * nu)
        dd = rc.kind == UNDER and c != 0 and abs(Z) < RESONANCE_SWITCH * max(q, nu * nu)
        vals = {HB_J: float(j), HB_NU: nu, HB_INU: 1.0 / nu, HB_KR: c.real, HB_KI: c.imag, HB_XR: X.real,
                HB_XI: X.imag, HB_DD: float(dd), HB_KMAG: abs(c)}
        if dd:
            a1 = complex(hp, nu - rc.Om)
            a2 = complex(hp, nu + rc.Om)
            invd = 1.0 / (a2 - a1)
            vals.update({HB_A1R: a1.real, HB_A1I: a1.imag, HB_A2R: a2.real, HB_A2I: a2.imag,
                         HB_INVDR: invd.real, HB_INVDI: invd.imag, HB_OMM: nu - rc.Om})
            n1, n2 = abs(a1), abs(a2)
            vals[HB_CAP0] = (2.0 / n1 if n1 > 0 else math.inf) + 2.0 / n2
            amp = abs(c) * abs(invd)
            for k, c0col, c1col in ((ka, HB_DA0, HB_DA1), (kb, HB_DB0, HB_DB1)):
                rest = sum(_comb(k, i) * nu ** (k - i) * (n1 ** (i - 1) + n2 ** (i - 1))
                           for i in range(1, k + 1))
                vals[c0col] = amp * nu ** k
                vals[c1col] = amp * rest
            any_dd = True
        elif c != 0:
            iz = 1.0 / Z
            vals.update({HB_IZR: iz.real, HB_IZI: iz.imag})
            wmag = abs(c) * abs(iz)
            hfa += wmag * nu ** ka
            hfb += wmag * nu ** kb
            envx += wmag * nu * nu
        for col, v in vals.items():
            row[o + col] = v
        kmag += abs(c)
        xmag += abs(X)
        if s == 0:
            xm2 += abs(X) * nu ** 2
            xm3 += abs(X) * nu ** 3
        else:
            xm2 += params.R * abs(X) * nu
            xm3 += params.R * abs(X) * nu ** 2
    row[RC_NH] = float(len(js))
    row[RC_HDD] = float(any_dd)
    row[RC_XM2], row[RC_XM3] = xm2, xm3
    row[RC_HFA], row[RC_HFB] = hfa, hfb
    row[RC_ENVX] = rc.k_exit * envx
    if s == 0:
        # the lowest friction limit, rounded down (used only as a bound)
        row[RC_THRMIN] = (params.static_limit - xmag) * (1.0 - 1e-12)
        # the fastest fall of the limit, sum |X_j| nu, rounded up
        row[RC_XLIP] = sum(abs(complex(row[N_RC + HB_N * b + HB_XR],
                                       row[N_RC + HB_N * b + HB_XI])) * row[N_RC + HB_N * b + HB_NU]
                           for b in range(len(js))) * (1.0 + 1e-12)
        row[RC_XNOISE] = rc.k_exit * kmag + xmag
        o = N_RC + HB_N * len(js)
        row[o:o + N_LBIN] = limit_table(js, xs)
    else:
        row[RC_THRMIN] = 0.0
        row[RC_XNOISE] = kmag + params.R * xmag
    row[RC_NUMAX] = nu_max
    row[RC_FTERMS] = rc.force_terms + kmag + params.R * xmag
    row[RC_SFACT] = max(1.0, rc.k_exit) * max(1.0, nu_max, math.sqrt(q), p) ** 3
