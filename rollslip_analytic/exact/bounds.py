"""Rigorous derivative bounds of a closed-form segment, for the proven event scan.

The event scan (:mod:`rollslip_analytic.exact.events`, ``docs/model.md``
section 7) proves steps free of crossings with Taylor bounds; the bounds of
the second and third derivatives of the exit function on a window come from
here, built from the segment's own closed-form coefficients.  Every bound
carries the relative safety factor :data:`BOUND_SAFETY`.

These methods are mixed into :class:`~rollslip_analytic.exact.closed_form.ClosedForm`
(:class:`BoundsMixin`); they read the segment's coefficients (``al0, al1, Wr,
Wi``) and its regime constants.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Callable

from .constants import CRITICAL, UNDER

if TYPE_CHECKING:
    from .constants import RegimeConstants

__all__ = ["BOUND_SAFETY", "BoundsMixin"]

#: Relative safety factor applied to every rigorous bound, covering the rounding
#: of the bound's own arithmetic (a few ulps) with a wide margin.
BOUND_SAFETY = 1.0 + 1e-9


class SignalBound:
    """Per-segment constants of the analytic-signal bound (underdamped,
    particular+homogeneous form, ``W >= p/2``), for derivative orders ``a`` and
    ``b = a + 1`` of ``y``: ``y^(k) = Re(e^{i w s} (F_k + B_k e^{-a1 s}))``, so on
    ``[sig, sig + H]``, ``|y^(k)| <= |F_k + B_k z| + L_k E H + r_k`` with
    ``z = e^{-a1 sig}``, ``L_k = |B_k| |a1|`` and ``r_k`` the rounding of the sums."""

    __slots__ = ("beat", "Fa", "Ba", "La", "Fb", "Bb", "Lb", "ra", "rb")

    def __init__(self, beat: float, Fa: complex, Ba: complex, La: float, Fb: complex,
                 Bb: complex, Lb: float, ra: float, rb: float) -> None:
        self.beat = beat
        self.Fa, self.Ba, self.La, self.ra = Fa, Ba, La, ra
        self.Fb, self.Bb, self.Lb, self.rb = Fb, Bb, Lb, rb


class GenericBound:
    """Per-segment constants of the bounds valid in every damping case:
    ``|y^(k)| <= |h^(k)(0)| max|Phi0| + |h^(k+1)(0)| max|Phi1| + forced_k``
    (orders ``a`` and ``b = a + 1``), plus the divided-difference terms
    ``dd_*`` (``c0`` and ``rest``) when that form is used."""

    __slots__ = ("lim_inf", "m0_cap", "ha0", "ha1", "fa", "hb0", "hb1", "fb",
                 "cap0", "dd_a0", "dd_a1", "dd_b0", "dd_b1")

    def __init__(self, lim_inf: float, m0_cap: float, ha0: float, ha1: float, fa: float,
                 hb0: float, hb1: float, fb: float) -> None:
        self.lim_inf, self.m0_cap = lim_inf, m0_cap
        self.ha0, self.ha1, self.fa = ha0, ha1, fa
        self.hb0, self.hb1, self.fb = hb0, hb1, fb
        self.cap0 = self.dd_a0 = self.dd_a1 = self.dd_b0 = self.dd_b1 = 0.0


class BoundsMixin:
    """Bounds of ``|y^(k)|`` and of the exit quantity's derivatives (mixed into ClosedForm)."""

    __slots__ = ()

    if TYPE_CHECKING:
        # The host class's slots (ClosedForm's), declared for the type checker only.
        _rc: RegimeConstants
        _cs: Callable[[float], tuple[float, float, float, float, float]]
        _env: tuple[complex, complex, complex] | None
        _bc: GenericBound | None
        _sigrep: SignalBound | None
        y0: float
        v0: float
        vc_start: float
        sphi: float
        cphi: float
        Wr: float
        Wi: float
        al0: float
        al1: float

    def probe(self, sig: float, H: float) -> tuple[float, float, float, float, float]:
        """Exit quantity with rigorous bounds of its derivatives on a window.

        One evaluation of the closed form; none at ``sig = 0``, where the start
        state is known exactly (``docs/model.md``, section 7).

        Parameters
        ----------
        sig : float
            Local time [s].
        H : float
            Window length [s].

        Returns
        -------
        (f, f', f'', M2, M3) : floats
            The exit quantity and its first two time derivatives at ``sig``, and
            upper bounds ``M2``, ``M3`` of ``|f''|`` and ``|f'''|`` on ``[sig, sig + H]``.
        """
        rc = self._rc
        A, p, q, w, C = rc.A, rc.p, rc.q, rc.omega, rc.C
        if sig == 0.0:
            y, yd, s_abs, c_abs, E = self.y0, self.v0, self.sphi, self.cphi, 1.0
        else:
            y, yd, s_abs, c_abs, E = self._cs(sig)
        ydd = A * s_abs - p * yd - q * y + C
        yddd = A * w * c_abs - p * ydd - q * yd
        sr = self._sigrep
        if sr is None:
            bc = self._bc
            if bc is None:
                self._bound_constants()
                sr, bc = self._sigrep, self._bc
        if sr is not None:
            # analytic-signal bound: y^(k) = Re(e^{i w s} (F_k + B_k e^{-a1 s})), so on
            # [sig, sig+H]: |y^(k)| <= |F_k + B_k z| + |B_k| |a1| E H, z = e^{-a1 sig}
            if sig == 0.0:
                z: complex = 1.0
            else:
                bs = sr.beat * sig
                z = complex(E * math.cos(bs), -E * math.sin(bs))
            EH = E * H
            Ma = abs(sr.Fa + sr.Ba * z) + sr.La * EH + sr.ra
            Mb = abs(sr.Fb + sr.Bb * z) + sr.Lb * EH + sr.rb
        else:
            # bc is not None here: _bound_constants sets _bc whenever it leaves _sigrep None
            Ma, Mb = self._generic_bounds(bc, sig, H, E)  # type: ignore[arg-type]
        k = rc.k_exit
        ks = k * BOUND_SAFETY
        s = rc.s
        if s == 0:
            y4 = -A * w * w * s_abs - p * yddd - q * ydd
            return k * ydd, k * yddd, k * y4, ks * Ma, ks * Mb
        vc = self.vc_start + (yd - self.v0) - rc.taR * sig
        return s * vc, s * (ydd - rc.taR), s * yddd, ks * Ma, ks * Mb

    def _generic_bounds(self, bc: GenericBound, sig: float, H: float,
                        E: float) -> tuple[float, float]:
        """Bounds valid in every damping case (sum of the parts' magnitudes)."""
        s2 = sig + H
        lim = bc.lim_inf if s2 > bc.lim_inf else s2
        m1 = E * lim
        m0 = E * (1.0 + self._rc.hp * lim)
        if E * bc.m0_cap < m0:
            m0 = E * bc.m0_cap
        Ma = bc.ha0 * m0 + bc.ha1 * m1 + bc.fa
        Mb = bc.hb0 * m0 + bc.hb1 * m1 + bc.fb
        if self._rc.dd:
            j0 = 2.0 * s2 if 2.0 * s2 < bc.cap0 else bc.cap0
            Ma += bc.dd_a0 * j0 + bc.dd_a1 * E
            Mb += bc.dd_b0 * j0 + bc.dd_b1 * E
        return Ma, Mb

    def _bound_constants(self) -> None:
        """Per-segment constants of the bounds in :meth:`probe` (computed once):
        sets ``_sigrep`` (a :class:`SignalBound`) or ``_bc`` (a :class:`GenericBound`).

        Underdamped with ``W >= p/2`` (damping ratio up to ``1/sqrt 2``),
        particular+homogeneous form: the analytic-signal bound
        ``|y^(k)| <= |F_k + B_k e^{-a1 s}|`` with its Lipschitz constant (tight:
        it keeps the cancellation between transient and forced response).
        Otherwise: ``|y^(k)| <= |h^(k)(0)| max|Phi0| + |h^(k+1)(0)| max|Phi1| + forced_k``,
        where ``h`` is the homogeneous part and ``forced_k`` bounds the k-th
        derivative of the forced part.
        """
        rc = self._rc
        ka = 4 if rc.s == 0 else 3
        kb = ka + 1
        if rc.kind == UNDER and not rc.dd and rc.Om >= rc.hp:
            # (only at damping ratios up to 1/sqrt(2): the representation carries
            # 1/W, and next to critical damping its transient coefficient B ~ 1/W
            # makes the Lipschitz term useless; the generic bounds, built on
            # |sin(W s)/W| <= s, stay tight there)
            # y - yc = Re(Fc e^{i w s} + beta e^{r1 s})
            A = rc.A
            Fc = complex(A * self.Wi, -A * self.Wr)       # -i A W
            beta = complex(self.al0, -(rc.hp * self.al0 + self.al1) / rc.Om)
            pw, pr, lip, fmag, rmag = rc.sig_powers(ka, kb)
            ab = abs(beta)
            # the rounding terms cover a few ulps of the parts' sizes in the complex sums
            # (type: ignore: _sigrep is a slot of the host class, ClosedForm)
            self._sigrep = SignalBound(rc.beat, pw[0] * Fc, pr[0] * beta,  # type: ignore[misc]
                                       lip[0] * ab,
                                       pw[1] * Fc, pr[1] * beta, lip[1] * ab,
                                       1e-14 * (fmag[0] + rmag[0] * ab),
                                       1e-14 * (fmag[1] + rmag[1] * ab))
            return
        if rc.kind == UNDER:
            lim_inf = 1.0 / rc.Om
            m0_cap = math.sqrt(rc.q) / rc.Om
        elif rc.kind == CRITICAL:
            lim_inf = math.inf
            m0_cap = math.inf
        else:
            lim_inf = 0.5 / rc.kappa
            m0_cap = math.inf
        ha0, ha1 = self._hom_ic(ka)
        hb0, hb1 = self._hom_ic(kb)
        A, w = abs(rc.A), rc.omega
        if rc.dd:
            fa = fb = 0.0
        else:
            aw = A * math.hypot(self.Wr, self.Wi)
            fa, fb = aw * w ** ka, aw * w ** kb
        bc = GenericBound(lim_inf, m0_cap, abs(ha0), abs(ha1), fa, abs(hb0), abs(hb1), fb)
        if rc.dd:
            # divided-difference form: |G^(k)| <= |invd| sum_j C(k,j) w^(k-j) (|phi1^(j)| + |phi2^(j)|)
            # with |phi^(0)| <= min(s2, 2/|a|) and |phi^(j)| <= |a|^(j-1) E for j >= 1
            n1, n2 = abs(rc.a1), abs(rc.a2)
            bc.cap0 = (2.0 / n1 if n1 > 0 else math.inf) + 2.0 / n2
            dd = []
            for k in (ka, kb):
                c0 = A * abs(rc.invd) * w ** k
                rest = sum(math.comb(k, j) * w ** (k - j) * (n1 ** (j - 1) + n2 ** (j - 1))
                           for j in range(1, k + 1))
                dd += [c0, A * abs(rc.invd) * rest]
            bc.dd_a0, bc.dd_a1, bc.dd_b0, bc.dd_b1 = dd
        self._bc = bc  # type: ignore[misc]  # a slot of the host class (ClosedForm)

    # ------------------------------------------------------------------ rigorous bounds
    def _hom_ic(self, k: int) -> tuple[float, float]:
        """``(h^(k)(0), h^(k+1)(0))`` of the homogeneous part of the representation."""
        h0, h1 = self.al0, self.al1
        p, q = self._rc.p, self._rc.q
        for _ in range(k):
            h0, h1 = h1, -p * h1 - q * h0
        return h0, h1

    def _phi_max(self, s1: float, s2: float) -> tuple[float, float]:
        """Upper bounds of ``|Phi0|`` and ``|Phi1|`` on ``[s1, s2]``."""
        rc = self._rc
        hp = rc.hp
        if rc.kind == UNDER:
            E1 = math.exp(-hp * s1)
            m1 = E1 * min(s2, 1.0 / rc.Om)
            m0 = E1 * min(1.0 + hp * min(s2, 1.0 / rc.Om), math.sqrt(rc.q) / rc.Om)
        elif rc.kind == CRITICAL:
            E1 = math.exp(-hp * s1)
            m1 = E1 * s2
            if hp > 0.0:
                m1 = min(m1, 1.0 / (math.e * hp))
            m0 = min(1.0, E1 * (1.0 + hp * s2))
        else:
            E1 = math.exp(-rc.lam_slow * s1)
            lim = min(s2, 0.5 / rc.kappa)
            m1 = E1 * lim
            m0 = E1 * (1.0 + hp * lim)
        return m0, m1

    def derivative_bound(self, k: int, s1: float, s2: float) -> float:
        """A rigorous upper bound of ``|y^(k)(sigma)|`` for ``sigma`` in ``[s1, s2]``.

        Parameters
        ----------
        k : int
            Derivative order, ``k >= 1``.
        s1, s2 : float
            Local times, ``0 <= s1 <= s2`` (``s2`` may be ``inf``).

        Returns
        -------
        float
            The bound (``docs/model.md``, section 7), with the safety factor
            :data:`BOUND_SAFETY`.
        """
        rc = self._rc
        m0, m1 = self._phi_max(s1, s2)
        h0, h1 = self._hom_ic(k)
        b = abs(h0) * m0 + abs(h1) * m1
        A, w = abs(rc.A), rc.omega
        if not rc.dd:
            b += A * math.hypot(self.Wr, self.Wi) * w ** k
        else:
            # |G^(k)| <= |invd| sum_j C(k,j) w^(k-j) (|phi_1^(j)| + |phi_2^(j)|)
            E1 = math.exp(-rc.hp * s1)
            n1, n2 = abs(rc.a1), abs(rc.a2)
            tot = 0.0
            for j in range(k + 1):
                if j == 0:
                    b1 = s2 if n1 == 0 else min(s2, 2.0 / n1)
                    b2 = min(s2, 2.0 / n2)
                else:
                    b1 = n1 ** (j - 1) * E1
                    b2 = n2 ** (j - 1) * E1
                tot += math.comb(k, j) * w ** (k - j) * (b1 + b2)
            b += A * abs(rc.invd) * tot
        return b * BOUND_SAFETY

    def exit_second_derivative_bound(self, s1: float, s2: float) -> float:
        """Bound of the exit quantity's ``|d^2/dt^2|`` on ``[s1, s2]`` (local times)."""
        if self._rc.s == 0:
            return self._rc.I_R2 * self.derivative_bound(4, s1, s2)
        return self.derivative_bound(3, s1, s2)

    def exit_third_derivative_bound(self, s1: float, s2: float) -> float:
        """Bound of the exit quantity's ``|d^3/dt^3|`` on ``[s1, s2]`` (local times)."""
        if self._rc.s == 0:
            return self._rc.I_R2 * self.derivative_bound(5, s1, s2)
        return self.derivative_bound(4, s1, s2)

    def rolling_envelope(self) -> tuple[complex, complex, complex] | None:
        """The rolling force's slowly varying amplitude, if it has a simple form.

        Returns
        -------
        (a, b, a1) : complex, or None
            For an underdamped rolling segment in the particular+homogeneous form,
            ``P_r(sigma) = Re(e^{i omega sigma} (a + b e^{-a1 sigma}))``; ``None``
            otherwise.  ``|a + b e^{-a1 sigma}|`` changes at the beat frequency
            ``|omega - W|`` and decays at ``p/2`` (``docs/model.md``, section 7).
        """
        rc = self._rc
        if self._env is not None or rc.s != 0 or rc.kind != UNDER or rc.dd:
            return self._env or None
        k = rc.I_R2
        Om, hp, w = rc.Om, rc.hp, rc.omega
        beta = complex(self.al0, -(hp * self.al0 + self.al1) / Om)
        r1 = complex(-hp, Om)
        a = k * 1j * rc.A * w * w * complex(self.Wr, self.Wi)
        b = k * r1 * r1 * beta
        a1 = complex(hp, w - Om)
        self._env = (a, b, a1)  # type: ignore[misc]  # a slot of the host class (ClosedForm)
        return self._env

    def global_exit_bound(self, s1: float) -> float:
        """Bound of ``|P_r|`` (rolling) for all local times ``sigma >= s1``."""
        return self._rc.I_R2 * self.derivative_bound(2, s1, math.inf)
