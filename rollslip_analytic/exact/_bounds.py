"""Compiled rigorous bounds of a segment's derivatives, for the proven event scan.

The event scan (:mod:`rollslip_analytic.exact.events`, ``docs/model.md``
section 7) proves steps free of crossings with Taylor bounds; the bounds of the
second and third derivatives of the exit function on a window come from here,
built from the segment's own closed-form coefficients.  Every bound carries
the relative safety factor :data:`BOUND_SAFETY`.

Two families (chosen once per segment by :func:`bound_constants`):

* underdamped with ``W >= p/2`` (damping ratio up to ``1/sqrt 2``), in the
  particular+homogeneous form: the analytic-signal bound
  ``|y^(k)| <= |F_k + B_k e^{-a1 s}| + |B_k| |a1| E H`` on ``[s, s + H]`` (tight:
  it keeps the cancellation between the transient and the forced response);
* every other case: ``|y^(k)| <= |h^(k)(0)| max|Phi0| + |h^(k+1)(0)| max|Phi1| +
  forced_k`` (``h`` the homogeneous part), with the divided-difference terms
  when that form is used.  (Next to critical damping the analytic-signal form
  carries ``1/W`` and its transient coefficient makes the Lipschitz term
  useless; the generic bounds, built on ``|sin(W s)/W| <= s``, stay tight.)
"""

from __future__ import annotations

import math

import numpy as np

from ..model.jit import kernel
from ._inline import inline_kernel
from ._core import core, higher
from ._harm import core_x, higher_x, start_x
from ._harm_bounds import dd_window_bounds, harm_derivative_bound
from ._variants import plain_instances
from .layout import (BOUND_GENERIC, BOUND_NONE, BOUND_SIGNAL, CF_AL0, CF_AL1, CF_BAI, CF_BAR,
                     CF_BBI, CF_BBR, CF_BKIND, CF_CAP0, CF_CPHI, CF_DDA0, CF_DDA1, CF_DDB0,
                     CF_DDB1, CF_EA1I, CF_EA1R, CF_EAI, CF_EAR, CF_EBI, CF_EBR, CF_ENV, CF_FA,
                     CF_FAI, CF_FAR, CF_FB, CF_FBI, CF_FBR, CF_HA0, CF_HA1, CF_HB0, CF_HB1,
                     CF_LA, CF_LB, CF_LIMINF, CF_M0CAP, CF_RA, CF_RB, CF_SBEAT, CF_SPHI, CF_V0,
                     CF_VC0, CF_WI, CF_WR, CF_Y0, KIND_CRITICAL, KIND_UNDER, RC_A, RC_A1I,
                     RC_A1R, RC_A2I, RC_A2R, RC_BEAT, RC_DD, RC_FMAG0, RC_FMAG1, RC_HP,
                     RC_INVDI, RC_INVDR, RC_IR2, RC_KAPPA, RC_KEXIT, RC_KIND, RC_LIP0, RC_LIP1,
                     RC_LSLOW, RC_OM, RC_P, RC_PR0I, RC_PR0R, RC_PR1I, RC_PR1R, RC_PW0I,
                     RC_PW0R, RC_PW1I, RC_PW1R, RC_Q, RC_RMAG0, RC_RMAG1, RC_S, RC_TAR, RC_W,
                     CF_HH0, CF_HH1, RC_HDD, RC_HFA, RC_HFB, RC_NH, RC_R, RC_XM2,
                     RC_XM3)

__all__ = ["BOUND_SAFETY", "bound_constants", "probe", "probe_x", "derivative_bound",
           "global_exit_bound", "envelope", "PLAIN"]

HARM = True     # the extra harmonics' branches compiled in (False: plain, :mod:`._variants`)

#: Relative safety factor applied to every rigorous bound, covering the rounding
#: of the bound's own arithmetic (a few ulps) with a wide margin.
BOUND_SAFETY = 1.0 + 1e-9


@kernel
def _comb(n: int, k: int) -> float:
    """The binomial coefficient ``C(n, k)`` as a float (exact for the small ``n`` here)."""
    c = 1
    for j in range(k):
        c = c * (n - j) // (j + 1)
    return float(c)


@kernel
def _hom0(rc: np.ndarray, cf: np.ndarray) -> tuple[float, float]:
    """``(h(0), h'(0))`` of the homogeneous part of the representation: ``(al0, al1)``,
    plus ``(hh0, hh1)`` of the extra harmonics (:mod:`._harm`) when there are any."""
    if rc[RC_NH] == 0.0:
        return cf[CF_AL0], cf[CF_AL1]
    return cf[CF_AL0] + cf[CF_HH0], cf[CF_AL1] + cf[CF_HH1]


@kernel
def _hom_ic(rc: np.ndarray, cf: np.ndarray, k: int) -> tuple[float, float]:
    """``(h^(k)(0), h^(k+1)(0))`` of the homogeneous part of the representation."""
    h0, h1 = _hom0(rc, cf)
    p, q = rc[RC_P], rc[RC_Q]
    for _ in range(k):
        h0, h1 = h1, -p * h1 - q * h0
    return h0, h1


@kernel
def bound_constants(rc: np.ndarray, cf: np.ndarray) -> None:
    """The per-segment constants of the bounds in :func:`probe`, into ``cf`` (once)."""
    ka = 4 if rc[RC_S] == 0.0 else 3
    kb = ka + 1
    dd = rc[RC_DD] != 0.0
    if rc[RC_KIND] == KIND_UNDER and not dd and rc[RC_OM] >= rc[RC_HP]:
        # y - yc = Re(Fc e^{i w s} + beta e^{r1 s})
        A = rc[RC_A]
        Fc = complex(A * cf[CF_WI], -A * cf[CF_WR])           # -i A W
        al0, al1 = _hom0(rc, cf)
        beta = complex(al0, -(rc[RC_HP] * al0 + al1) / rc[RC_OM])
        ab = abs(beta)
        Fa = complex(rc[RC_PW0R], rc[RC_PW0I]) * Fc
        Ba = complex(rc[RC_PR0R], rc[RC_PR0I]) * beta
        Fb = complex(rc[RC_PW1R], rc[RC_PW1I]) * Fc
        Bb = complex(rc[RC_PR1R], rc[RC_PR1I]) * beta
        cf[CF_SBEAT] = rc[RC_BEAT]
        cf[CF_FAR], cf[CF_FAI], cf[CF_BAR], cf[CF_BAI] = Fa.real, Fa.imag, Ba.real, Ba.imag
        cf[CF_FBR], cf[CF_FBI], cf[CF_BBR], cf[CF_BBI] = Fb.real, Fb.imag, Bb.real, Bb.imag
        cf[CF_LA] = rc[RC_LIP0] * ab
        cf[CF_LB] = rc[RC_LIP1] * ab
        # the rounding terms cover a few ulps of the parts' sizes in the complex sums
        cf[CF_RA] = 1e-14 * (rc[RC_FMAG0] + rc[RC_RMAG0] * ab)
        cf[CF_RB] = 1e-14 * (rc[RC_FMAG1] + rc[RC_RMAG1] * ab)
        if rc[RC_NH] != 0.0:
            # the extra harmonics' particular parts, by the triangle inequality
            cf[CF_RA] += rc[RC_HFA]
            cf[CF_RB] += rc[RC_HFB]
        cf[CF_BKIND] = BOUND_SIGNAL
        return
    if rc[RC_KIND] == KIND_UNDER:
        lim_inf = 1.0 / rc[RC_OM]
        m0_cap = math.sqrt(rc[RC_Q]) / rc[RC_OM]
    elif rc[RC_KIND] == KIND_CRITICAL:
        lim_inf = math.inf
        m0_cap = math.inf
    else:
        lim_inf = 0.5 / rc[RC_KAPPA]
        m0_cap = math.inf
    ha0, ha1 = _hom_ic(rc, cf, ka)
    hb0, hb1 = _hom_ic(rc, cf, kb)
    A, w = abs(rc[RC_A]), rc[RC_W]
    if dd:
        fa = fb = 0.0
    else:
        aw = A * math.hypot(cf[CF_WR], cf[CF_WI])
        fa, fb = aw * math.pow(w, float(ka)), aw * math.pow(w, float(kb))
    cf[CF_LIMINF], cf[CF_M0CAP] = lim_inf, m0_cap
    cf[CF_HA0], cf[CF_HA1], cf[CF_FA] = abs(ha0), abs(ha1), fa
    cf[CF_HB0], cf[CF_HB1], cf[CF_FB] = abs(hb0), abs(hb1), fb
    if rc[RC_NH] != 0.0:
        cf[CF_FA] += rc[RC_HFA]
        cf[CF_FB] += rc[RC_HFB]
    cf[CF_CAP0] = cf[CF_DDA0] = cf[CF_DDA1] = cf[CF_DDB0] = cf[CF_DDB1] = 0.0
    if dd:
        # |G^(k)| <= |invd| sum_j C(k,j) w^(k-j) (|phi1^(j)| + |phi2^(j)|), with
        # |phi^(0)| <= min(s2, 2/|a|) and |phi^(j)| <= |a|^(j-1) E for j >= 1
        n1 = abs(complex(rc[RC_A1R], rc[RC_A1I]))
        n2 = abs(complex(rc[RC_A2R], rc[RC_A2I]))
        cf[CF_CAP0] = (2.0 / n1 if n1 > 0 else math.inf) + 2.0 / n2
        ainvd = abs(complex(rc[RC_INVDR], rc[RC_INVDI]))
        for which in range(2):
            k = ka if which == 0 else kb
            c0 = A * ainvd * math.pow(w, float(k))
            rest = 0.0
            for j in range(1, k + 1):
                rest += _comb(k, j) * math.pow(w, float(k - j)) * (
                    math.pow(n1, float(j - 1)) + math.pow(n2, float(j - 1)))
            if which == 0:
                cf[CF_DDA0], cf[CF_DDA1] = c0, A * ainvd * rest
            else:
                cf[CF_DDB0], cf[CF_DDB1] = c0, A * ainvd * rest
    cf[CF_BKIND] = BOUND_GENERIC


@inline_kernel
def _window_bounds(rc: np.ndarray, cf: np.ndarray, sig: float, H: float, E: float
                   ) -> tuple[float, float]:
    """Bounds of ``|y^(ka)|`` and ``|y^(kb)|`` (the scan's two orders) on ``[sig, sig +
    H]``, ``E`` the decay factor at ``sig``, before the safety factor."""
    if cf[CF_BKIND] == BOUND_NONE:
        bound_constants(rc, cf)
    if cf[CF_BKIND] == BOUND_SIGNAL:
        if sig == 0.0:
            z = complex(1.0, 0.0)
        else:
            bs = cf[CF_SBEAT] * sig
            z = complex(E * math.cos(bs), -E * math.sin(bs))
        EH = E * H
        Ma = (abs(complex(cf[CF_FAR], cf[CF_FAI]) + complex(cf[CF_BAR], cf[CF_BAI]) * z)
              + cf[CF_LA] * EH + cf[CF_RA])
        Mb = (abs(complex(cf[CF_FBR], cf[CF_FBI]) + complex(cf[CF_BBR], cf[CF_BBI]) * z)
              + cf[CF_LB] * EH + cf[CF_RB])
    else:
        s2 = sig + H
        lim = cf[CF_LIMINF] if s2 > cf[CF_LIMINF] else s2
        m1 = E * lim
        m0 = E * (1.0 + rc[RC_HP] * lim)
        if E * cf[CF_M0CAP] < m0:
            m0 = E * cf[CF_M0CAP]
        Ma = cf[CF_HA0] * m0 + cf[CF_HA1] * m1 + cf[CF_FA]
        Mb = cf[CF_HB0] * m0 + cf[CF_HB1] * m1 + cf[CF_FB]
        if rc[RC_DD] != 0.0:
            j0 = 2.0 * s2 if 2.0 * s2 < cf[CF_CAP0] else cf[CF_CAP0]
            Ma += cf[CF_DDA0] * j0 + cf[CF_DDA1] * E
            Mb += cf[CF_DDB0] * j0 + cf[CF_DDB1] * E
    return Ma, Mb


@kernel
def probe(rc: np.ndarray, cf: np.ndarray, sig: float, H: float
          ) -> tuple[float, float, float, float, float]:
    """``(f, f', f'', M2, M3)``: the exit quantity and its first two time derivatives
    at local time ``sig``, and rigorous bounds of the second and third derivatives'
    magnitudes on ``[sig, sig + H]``.  One closed-form evaluation; none at ``sig = 0``.
    The single-harmonic model only (:func:`probe_x` with extra harmonics).  Its window
    bounds are :func:`_window_bounds`'s statements written out (a call costs ~5 % of a
    single-harmonic run; ``tests/exact/test_harmonic_kernel.py`` checks that the two
    agree bit for bit)."""
    if sig == 0.0:
        y, yd, s_abs, c_abs, E = cf[CF_Y0], cf[CF_V0], cf[CF_SPHI], cf[CF_CPHI], 1.0
    else:
        y, yd, s_abs, c_abs, E = core(rc, cf, sig, False)
    ydd, yddd, y4 = higher(rc, y, yd, s_abs, c_abs)
    if cf[CF_BKIND] == BOUND_NONE:
        bound_constants(rc, cf)
    if cf[CF_BKIND] == BOUND_SIGNAL:
        if sig == 0.0:
            z = complex(1.0, 0.0)
        else:
            bs = cf[CF_SBEAT] * sig
            z = complex(E * math.cos(bs), -E * math.sin(bs))
        EH = E * H
        Ma = (abs(complex(cf[CF_FAR], cf[CF_FAI]) + complex(cf[CF_BAR], cf[CF_BAI]) * z)
              + cf[CF_LA] * EH + cf[CF_RA])
        Mb = (abs(complex(cf[CF_FBR], cf[CF_FBI]) + complex(cf[CF_BBR], cf[CF_BBI]) * z)
              + cf[CF_LB] * EH + cf[CF_RB])
    else:
        s2 = sig + H
        lim = cf[CF_LIMINF] if s2 > cf[CF_LIMINF] else s2
        m1 = E * lim
        m0 = E * (1.0 + rc[RC_HP] * lim)
        if E * cf[CF_M0CAP] < m0:
            m0 = E * cf[CF_M0CAP]
        Ma = cf[CF_HA0] * m0 + cf[CF_HA1] * m1 + cf[CF_FA]
        Mb = cf[CF_HB0] * m0 + cf[CF_HB1] * m1 + cf[CF_FB]
        if rc[RC_DD] != 0.0:
            j0 = 2.0 * s2 if 2.0 * s2 < cf[CF_CAP0] else cf[CF_CAP0]
            Ma += cf[CF_DDA0] * j0 + cf[CF_DDA1] * E
            Mb += cf[CF_DDB0] * j0 + cf[CF_DDB1] * E
    k = rc[RC_KEXIT]
    ks = k * BOUND_SAFETY
    s = rc[RC_S]
    if s == 0.0:
        return k * ydd, k * yddd, k * y4, ks * Ma, ks * Mb
    vc = cf[CF_VC0] + (yd - cf[CF_V0]) - rc[RC_TAR] * sig
    return s * vc, s * (ydd - rc[RC_TAR]), s * yddd, ks * Ma, ks * Mb


@kernel
def probe_x(rc: np.ndarray, cf: np.ndarray, sig: float, H: float
            ) -> tuple[float, float, float, float, float, float, float, float]:
    """:func:`probe` with extra harmonics: ``(f, f', f'', M2, M3, l0, l1, l2)``, and,
    rolling, the moving friction limit's harmonic part ``mu_s N(t) - mu_s N_mean`` and
    its first two rates at ``sig`` (zeros without a varying normal load).  Rolling,
    ``M2`` and ``M3`` bound the second and third derivatives of both exit functions
    ``+-P_r - mu_s N(t)`` (those of ``P_r`` plus those of the moving limit); in slip
    those of ``s vc``.  Without extra harmonics it is :func:`probe` with zeros."""
    if rc[RC_NH] == 0.0:
        v, v1, v2, M2, M3 = probe(rc, cf, sig, H)
        return v, v1, v2, M2, M3, 0.0, 0.0, 0.0
    if sig == 0.0:
        y, yd, s_abs, c_abs, E, g0, g1, g2, _, a0, a1, a2, _, am1, _ = start_x(rc, cf)
    else:
        y, yd, s_abs, c_abs, E, g0, g1, g2, _, a0, a1, a2, _, am1, _ = core_x(
            rc, cf, sig, False)
    ydd, yddd, y4 = higher_x(rc, y, yd, s_abs, c_abs, g0, g1, g2)
    Ma, Mb = _window_bounds(rc, cf, sig, H, E)
    if rc[RC_HDD] != 0.0:
        da, db = dd_window_bounds(rc, sig + H, E)
        Ma += da
        Mb += db
    k = rc[RC_KEXIT]
    ks = k * BOUND_SAFETY
    M2 = ks * Ma + BOUND_SAFETY * rc[RC_XM2]
    M3 = ks * Mb + BOUND_SAFETY * rc[RC_XM3]
    s = rc[RC_S]
    if s == 0.0:
        return k * ydd, k * yddd, k * y4, M2, M3, a0, a1, a2
    R = rc[RC_R]
    vc = cf[CF_VC0] + (yd - cf[CF_V0]) - rc[RC_TAR] * sig - R * am1
    return (s * vc, s * (ydd - rc[RC_TAR] - R * a0), s * (yddd - R * a1), M2, M3,
            0.0, 0.0, 0.0)


@kernel
def _phi_max(rc: np.ndarray, s1: float, s2: float) -> tuple[float, float]:
    """Upper bounds of ``|Phi0|`` and ``|Phi1|`` on ``[s1, s2]``."""
    hp = rc[RC_HP]
    if rc[RC_KIND] == KIND_UNDER:
        E1 = math.exp(-hp * s1)
        io = 1.0 / rc[RC_OM]
        m1 = E1 * min(s2, io)
        m0 = E1 * min(1.0 + hp * min(s2, io), math.sqrt(rc[RC_Q]) / rc[RC_OM])
    elif rc[RC_KIND] == KIND_CRITICAL:
        E1 = math.exp(-hp * s1)
        m1 = E1 * s2
        if hp > 0.0:
            m1 = min(m1, 1.0 / (math.e * hp))
        m0 = min(1.0, E1 * (1.0 + hp * s2))
    else:
        E1 = math.exp(-rc[RC_LSLOW] * s1)
        lim = min(s2, 0.5 / rc[RC_KAPPA])
        m1 = E1 * lim
        m0 = E1 * (1.0 + hp * lim)
    return m0, m1


@kernel
def derivative_bound(rc: np.ndarray, cf: np.ndarray, k: int, s1: float, s2: float) -> float:
    """A rigorous upper bound of ``|y^(k)|`` on local times ``[s1, s2]`` (``s2`` may be
    ``inf``), with the safety factor :data:`BOUND_SAFETY`."""
    m0, m1 = _phi_max(rc, s1, s2)
    h0, h1 = _hom_ic(rc, cf, k)
    b = abs(h0) * m0 + abs(h1) * m1
    A, w = abs(rc[RC_A]), rc[RC_W]
    if rc[RC_DD] == 0.0:
        b += A * math.hypot(cf[CF_WR], cf[CF_WI]) * math.pow(w, float(k))
    else:
        # |G^(k)| <= |invd| sum_j C(k,j) w^(k-j) (|phi_1^(j)| + |phi_2^(j)|)
        E1 = math.exp(-rc[RC_HP] * s1)
        n1 = abs(complex(rc[RC_A1R], rc[RC_A1I]))
        n2 = abs(complex(rc[RC_A2R], rc[RC_A2I]))
        tot = 0.0
        for j in range(k + 1):
            if j == 0:
                b1 = s2 if n1 == 0 else min(s2, 2.0 / n1)
                b2 = min(s2, 2.0 / n2)
            else:
                b1 = math.pow(n1, float(j - 1)) * E1
                b2 = math.pow(n2, float(j - 1)) * E1
            tot += _comb(k, j) * math.pow(w, float(k - j)) * (b1 + b2)
        b += A * abs(complex(rc[RC_INVDR], rc[RC_INVDI])) * tot
    if HARM and rc[RC_NH] != 0.0:
        b += harm_derivative_bound(rc, k, s1, s2)
    return b * BOUND_SAFETY


@kernel
def global_exit_bound(rc: np.ndarray, cf: np.ndarray, s1: float) -> float:
    """Bound of ``|P_r|`` (rolling) for all local times ``sigma >= s1``."""
    return rc[RC_IR2] * derivative_bound(rc, cf, 2, s1, math.inf)


@kernel
def envelope(rc: np.ndarray, cf: np.ndarray) -> bool:
    """Whether the rolling force has the simple form
    ``P_r(sigma) = Re(e^{i omega sigma} (a + b e^{-a1 sigma}))`` (underdamped rolling,
    particular+homogeneous form); if so ``(a, b, a1)`` are stored in ``cf``.
    ``|a + b e^{-a1 sigma}|`` varies at the beat ``|omega - W|`` and decays at ``p/2``.
    With extra harmonics (none in the divided-difference form) ``b`` holds the whole
    homogeneous part and ``|P_r|`` exceeds the envelope by at most ``RC_ENVX`` (their
    particular parts, ``(I/R^2) sum |W_j| nu^2``)."""
    if cf[CF_ENV] != 0.0:
        return cf[CF_ENV] > 0.0
    if (rc[RC_S] != 0.0 or rc[RC_KIND] != KIND_UNDER or rc[RC_DD] != 0.0
            or rc[RC_HDD] != 0.0):
        cf[CF_ENV] = -1.0
        return False
    k = rc[RC_IR2]
    Om, hp, w = rc[RC_OM], rc[RC_HP], rc[RC_W]
    al0, al1 = _hom0(rc, cf)
    beta = complex(al0, -(hp * al0 + al1) / Om)
    r1 = complex(-hp, Om)
    a = k * 1j * rc[RC_A] * w * w * complex(cf[CF_WR], cf[CF_WI])
    b = k * r1 * r1 * beta
    cf[CF_EAR], cf[CF_EAI] = a.real, a.imag
    cf[CF_EBR], cf[CF_EBI] = b.real, b.imag
    cf[CF_EA1R], cf[CF_EA1I] = hp, w - Om
    cf[CF_ENV] = 1.0
    return True


#: The plain instances (no extra harmonics compiled in, :mod:`._variants`).
PLAIN = plain_instances(globals(), ("derivative_bound", "global_exit_bound"))
