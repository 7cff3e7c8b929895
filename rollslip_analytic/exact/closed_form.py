"""Exact solution of one regime from a start state, in segment-local time.

Every regime obeys ``y'' + p y' + q y = A sin(omega t) + C`` with ``y = x - L``
(see :mod:`rollslip_analytic.regimes`).  With ``sigma = t - t_s`` measured from
the segment start and ``phi = omega t_s``, the solution is written as::

    y(sigma) = C/q + u0 Phi0(sigma) + u1 Phi1(sigma) + A Im(e^{i phi} G(sigma))

* ``Phi0``, ``Phi1`` are the homogeneous solutions with ``(Phi0, Phi0') = (1, 0)``
  and ``(Phi1, Phi1') = (0, 1)`` at ``sigma = 0``:
  ``Phi1 = e^{-p sigma/2} S(sigma)``, ``Phi0 = e^{-p sigma/2} (C(sigma) + p/2 S(sigma))``
  with ``(C, S) = (cos W s, sin(W s)/W)``, ``(1, s)`` or ``(cosh K s, sinh(K s)/K)``
  for the under-, critically and over-damped cases (``W^2 = -K^2 = q - p^2/4``).
  ``sin(W s)/W`` and ``sinh(K s)/K`` are continuous through critical damping,
  and the overdamped products are formed from ``exp((K - p/2) s)`` (computed
  as ``exp(-q s/(K + p/2))``) and ``expm1`` so that nothing overflows and
  nothing cancels.
* ``G`` is the zero-initial-state response to ``e^{i omega sigma}``.  Away from
  resonance it is ``(e^{i omega sigma} - Phi0 - i omega Phi1) / Z`` with
  ``Z = q - omega^2 + i p omega`` (the classical particular-plus-homogeneous
  form of thesis eqs. 29-48).  Near the undamped resonance that form cancels
  catastrophically (terms of size ``1/|Z|`` sum to something small), so when
  ``|Z| < RESONANCE_SWITCH * max(q, omega^2)`` we use the divided-difference
  form ``G = e^{i omega s} (phi(a1) - phi(a2)) / (a2 - a1)`` with
  ``phi(a) = (1 - e^{-a s}) / a`` and ``a1,2 = i omega - r1,2`` (``r`` the
  characteristic roots).  ``phi`` is evaluated through a complex ``expm1``,
  so it stays accurate as ``a1 -> 0``; at exact resonance (``c = 0``,
  ``omega^2 = q``) ``phi(a1) = sigma`` and the secular growth
  ``-(A/2 omega) sigma cos(...)`` comes out of the same formula.

All exponentials have segment-local arguments ``-p sigma / 2 <= 0``, so a
horizon of any length cannot overflow (thesis eqs. 29-48 use
``exp(p tau_s/2) exp(-p tau/2)``, which overflows after ``p tau_s/2 > 709``).

Accuracy: relative to the size of the state, the error is a few units of
roundoff times ``max(1, min(1/rho, 1/RESONANCE_SWITCH))`` with
``rho = |Z| / max(q, omega^2)``, i.e. at most about ``1e3`` ulps anywhere.

The class also provides rigorous upper bounds on ``|y^(k)|`` over an interval
(:meth:`ClosedForm.derivative_bound`), which the event scan uses to *prove*
steps free of crossings.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..model.params import DiskParams
from ..model.regimes import Regime, linear_coefficients

__all__ = ["ClosedForm", "RESONANCE_SWITCH"]

#: Below this value of ``|Z| / max(q, omega^2)`` the divided-difference form of
#: the forced response is used (see the module docstring).
RESONANCE_SWITCH = 1e-3

_UNDER, _CRITICAL, _OVER = "underdamped", "critical", "overdamped"

# relative safety factor applied to every rigorous bound, covering the rounding
# of the bound's own arithmetic (a few ulps) with a wide margin.
_BOUND_SAFETY = 1.0 + 1e-9

# ---------------------------------------------------------------- exact phases
# A phase omega*sigma rounded to float64 is off by up to half an ulp of the
# product, i.e. eps/2 of the phase: at t = 1e4 s of forcing that is ~1e-12 rad,
# which would be the largest error of a long segment.  The rounding error of the
# product is recovered exactly (Dekker's two-product with Veltkamp splitting; no
# fma in Python 3.11) and applied to first order: sin(hi + lo) = sin hi + lo cos hi
# with |lo| <= ulp(hi)/2, whose neglected term lo^2/2 is below 1e-24.
_SPLIT = 134217729.0                     # 2^27 + 1
_TWO_PI = 2.0 * math.pi
_TWO_PI_LO = 2.4492935982947064e-16     # 2 pi - fl(2 pi)
#: below this phase [rad] the product's rounding (<= 9e-16 rad) is left alone
PHASE_EXACT_ABOVE = 8.0


def _split(a):
    """Veltkamp split ``a = hi + lo``, each with at most 26 significant bits."""
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def _product_error(a, ah, al, b):
    """``a*b - fl(a*b)`` exactly (``ah + al = a`` split); floats or numpy arrays."""
    c = _SPLIT * b
    bh = c - (c - b)
    bl = b - bh
    p = a * b
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


def reduced_phase(w: float, t: float, w_split=None) -> float:
    """``w t`` reduced modulo ``2 pi`` with the product's rounding and the error
    of ``fl(2 pi)`` taken into account (absolute error ~1e-16 for ``w t`` up to
    ``1e15``); ``w_split`` is ``_split(w)`` if known."""
    x = w * t
    r = math.fmod(x, _TWO_PI)              # exact: x - k fl(2 pi)
    if not abs(x) > PHASE_EXACT_ABOVE:
        return r
    wh, wl = _split(w) if w_split is None else w_split
    lo = _product_error(w, wh, wl, t)
    k = round((x - r) / _TWO_PI)
    return r + (lo - k * _TWO_PI_LO)


class _RegimeConstants:
    """Everything about a regime that does not depend on the start state."""

    def __init__(self, params: DiskParams, regime: Regime) -> None:
        regime = Regime(regime)
        self.regime = regime
        self.s = regime.sign
        self.inv_R = 1.0 / params.R
        self.I_R2 = params.I / (params.R * params.R)
        co = linear_coefficients(params, regime)
        self.coeffs = co
        p, q, A, C, w = co.p, co.q, co.A, co.C, co.omega
        self.p, self.q, self.A, self.C, self.omega = p, q, A, C, w
        self.theta_acc = co.theta_acc
        self.R = params.R
        self.taR = co.theta_acc * params.R        # R theta'' in slip (0 while rolling)
        self.k_exit = self.I_R2 if self.s == 0 else 1.0
        hp = 0.5 * p
        self.hp = hp
        om2 = q - hp * hp
        self.Om = self.kappa = 0.0
        if om2 > 0.0:
            self.kind = _UNDER
            self.Om = math.sqrt(om2)
            self.lam_slow = self.lam_fast = hp
        elif om2 == 0.0:
            self.kind = _CRITICAL
            self.lam_slow = self.lam_fast = hp
        else:
            self.kind = _OVER
            kappa = math.sqrt(-om2)
            self.kappa = kappa
            self.lam_slow = q / (hp + kappa)      # = p/2 - kappa without cancellation
            self.lam_fast = hp + kappa
        self.yc = C / q
        Z = complex(q - w * w, p * w)
        self.dd = self.kind == _UNDER and abs(Z) < RESONANCE_SWITCH * max(q, w * w)
        self.a1 = self.a2 = self.invd = 0j
        self.om_minus = self.om_plus = 0.0
        self.invZr = self.invZi = 0.0
        if self.dd:
            self.om_minus = w - self.Om
            self.om_plus = w + self.Om
            self.a1 = complex(hp, self.om_minus)
            self.a2 = complex(hp, self.om_plus)
            self.invd = 1.0 / (self.a2 - self.a1)
        else:
            iz = 1.0 / Z
            self.invZr, self.invZi = iz.real, iz.imag
        self._powers = None
        self.beat = w - self.Om
        self.w_split = _split(w)
        self.Om_split = _split(self.Om)
        #: the event scan's largest step: 0.15 of the shortest period in the problem (tuned:
        #: longer windows loosen the bounds, shorter ones cost more probes)
        self.step_cap = 0.15 * 2.0 * math.pi / max(math.sqrt(q), w)

    def sig_powers(self, ka: int, kb: int):
        """Regime constants of the analytic-signal bounds for derivative orders
        ``ka``, ``kb``: ``(i w)^k``, ``r1^k``, ``|r1|^k |a1|``, ``|A/Z| w^k``, ``|r1|^k``."""
        if self._powers is None:
            w, hp, Om = self.omega, self.hp, self.Om
            r1 = complex(-hp, Om)
            a1 = abs(complex(hp, w - Om))
            amp = abs(self.A) * math.hypot(self.invZr, self.invZi)
            ks = (ka, kb)
            self._powers = (tuple((1j * w) ** k for k in ks), tuple(r1 ** k for k in ks),
                            tuple(abs(r1) ** k * a1 for k in ks), tuple(amp * w ** k for k in ks),
                            tuple(abs(r1) ** k for k in ks))
        return self._powers


def _regime_constants(params: DiskParams, regime) -> _RegimeConstants:
    cache = params._derived.setdefault("_regime_constants", {})
    rc = cache.get(regime)
    if rc is None:
        rc = cache[regime] = _RegimeConstants(params, regime)
    return rc


class ClosedForm:
    """The exact motion in one regime from a start state.

    Parameters
    ----------
    params : DiskParams
    regime : Regime
    t_start : float
        Segment start time [s].
    y_start : sequence of 4 floats
        ``(x, x_dot, theta, theta_dot)`` at ``t_start``.
    vc_start : float, optional
        Contact velocity at the start, for slip regimes.  The default is
        ``x_dot - R theta_dot``.  The solver passes ``0.0`` for a slip that
        starts at a switch, so that the exit function ``s vc`` is exactly zero
        at the start instead of a rounding residue of either sign.

    Calling the object with an array of absolute times returns the state,
    shape ``(4, n)``; :meth:`state_scalar` and :meth:`exit_scalar` are the fast
    scalar paths used by the event scan.
    """

    __slots__ = (
        "params", "regime", "t_start", "y_start", "vc_start", "u0", "u1", "al0", "al1",
        "Wr", "Wi", "sphi", "cphi", "theta0", "thetad0", "x0", "v0",
        "_env", "_bc", "_sigrep", "_rc", "_cs", "_kc", "_pk",
    )

    def __getattr__(self, name):
        # regime-level constants (p, q, A, C, omega, hp, kind, Om, kappa, dd, s,
        # theta_acc, I_R2, ...) live in the regime's shared constants object
        if name == "_rc":
            raise AttributeError(name)
        return getattr(self._rc, name)

    def __init__(self, params: DiskParams, regime: Regime, t_start: float, y_start,
                 vc_start: float | None = None) -> None:
        rc = _regime_constants(params, regime)
        x0, v0, th0, thd0 = y_start
        x0, v0, th0, thd0 = float(x0), float(v0), float(th0), float(thd0)
        self._rc = rc
        self.params = params
        self.regime = rc.regime
        self.t_start = t_start = float(t_start)
        self.y_start = (x0, v0, th0, thd0)
        self.x0, self.v0 = x0, v0
        self.theta0, self.thetad0 = th0, thd0
        if rc.s == 0:
            vc0 = 0.0
        else:
            vc0 = (v0 - params.R * thd0) if vc_start is None else float(vc_start)
        self.vc_start = vc0
        A, w = rc.A, rc.omega
        phi = reduced_phase(w, t_start, rc.w_split)
        self.sphi, self.cphi = sphi, cphi = math.sin(phi), math.cos(phi)
        yc = rc.yc
        y0 = x0 - params.L
        self.u0 = u0 = y0 - yc
        self.u1 = v0
        if rc.dd:
            self.Wr = self.Wi = Wr = Wi = 0.0
            self.al0, self.al1 = al0, al1 = u0, v0
        else:
            zr, zi = rc.invZr, rc.invZi           # W = e^{i phi} / Z
            self.Wr = Wr = cphi * zr - sphi * zi
            self.Wi = Wi = cphi * zi + sphi * zr
            self.al0 = al0 = u0 - A * Wi
            self.al1 = al1 = v0 - A * w * Wr
        self._env = None
        self._bc = None
        self._sigrep = None
        # packed constants of the scalar hot paths
        self._pk = (A, rc.p, rc.q, w, rc.C, rc.k_exit, rc.s, rc.taR, vc0, v0, y0, sphi, cphi)
        if rc.kind == _UNDER and not rc.dd:
            self._kc = (rc.hp, rc.Om, w, sphi, cphi, yc, al0, al1, A, Wr, Wi, rc.q, rc.p)
            self._cs = self._core_under
        else:
            self._kc = None
            self._cs = functools.partial(self._core, M=math)

    # ------------------------------------------------------------------ evaluation core
    def _core(self, sig, M):
        """``(y, y', sin(omega t), cos(omega t), E)`` at local time ``sig`` using the
        function module ``M`` (``math`` for floats, ``numpy`` for arrays); ``E`` is
        the slowest homogeneous decay factor at ``sig`` (used by the bounds)."""
        rc = self._rc                      # regime constants: read once, not per use
        hp, q, w, p, A, yc = rc.hp, rc.q, rc.omega, rc.p, rc.A, rc.yc
        kind, dd = rc.kind, rc.dd
        if kind == _UNDER:
            if dd:
                em1 = M.expm1(-hp * sig)
                E = em1 + 1.0
            else:
                E = M.exp(-hp * sig)
            Om = rc.Om
            x = Om * sig
            cO, sO = M.cos(x), M.sin(x)
            if M is not math or abs(x) > PHASE_EXACT_ABOVE:
                lo = _product_error(Om, *rc.Om_split, sig)
                cO, sO = cO - lo * sO, sO + lo * cO
            phi1 = E * (sO / Om)
            phi0 = E * cO + hp * phi1
        elif kind == _CRITICAL:
            E = M.exp(-hp * sig)
            phi1 = E * sig
            phi0 = E + hp * phi1
        else:
            e1 = M.exp(-rc.lam_slow * sig)
            phi1 = e1 * (-M.expm1(-2.0 * rc.kappa * sig)) / (2.0 * rc.kappa)
            e2 = M.exp(-rc.lam_fast * sig)
            phi0 = 0.5 * (e1 + e2) + hp * phi1
            E = e1
        xw = w * sig
        cw, sw = M.cos(xw), M.sin(xw)
        if M is not math or abs(xw) > PHASE_EXACT_ABOVE:
            lo = _product_error(w, *rc.w_split, sig)
            cw, sw = cw - lo * sw, sw + lo * cw
        sphi, cphi = self.sphi, self.cphi
        s_abs = sphi * cw + cphi * sw          # sin(omega t)
        c_abs = cphi * cw - sphi * sw          # cos(omega t)
        if dd:
            # divided-difference form of the forced response (near resonance)
            ym = -rc.om_minus * sig
            cy, sy, s2 = M.cos(ym), M.sin(ym), M.sin(0.5 * ym)
            ex1 = (em1 * cy - 2.0 * s2 * s2) + 1j * (E * sy)      # expm1(-a1 sigma)
            a1 = rc.a1
            if a1 == 0:
                f1 = sig + 0j
            else:
                f1 = -ex1 / a1
            cpl = cw * cO - sw * sO
            spl = sw * cO + cw * sO
            f2 = (1.0 - E * (cpl - 1j * spl)) / rc.a2
            eG = (c_abs + 1j * s_abs) * (f1 - f2) * rc.invd
            y = yc + self.u0 * phi0 + self.u1 * phi1 + A * eG.imag
            yd = (-q * self.u0 * phi1 + self.u1 * (phi0 - p * phi1)
                  + A * (w * eG.real + sphi * phi1))
        else:
            Wr, Wi = self.Wr, self.Wi
            al0, al1 = self.al0, self.al1
            y = yc + al0 * phi0 + al1 * phi1 + A * (Wr * sw + Wi * cw)
            yd = -q * al0 * phi1 + al1 * (phi0 - p * phi1) + A * w * (Wr * cw - Wi * sw)
        return y, yd, s_abs, c_abs, E

    def _core_under(self, sig, exp=math.exp, cos=math.cos, sin=math.sin):
        """Scalar fast path of :meth:`_core` for the underdamped particular+homogeneous
        form (the common case); same arithmetic, fewer lookups."""
        hp, Om, w, sphi, cphi, yc, al0, al1, A, Wr, Wi, q, p = self._kc
        E = exp(-hp * sig)
        x = Om * sig
        cO, sO = cos(x), sin(x)
        if x > PHASE_EXACT_ABOVE:
            lo = _product_error(Om, *self._rc.Om_split, sig)
            cO, sO = cO - lo * sO, sO + lo * cO
        phi1 = E * (sO / Om)
        phi0 = E * cO + hp * phi1
        xw = w * sig
        cw, sw = cos(xw), sin(xw)
        if xw > PHASE_EXACT_ABOVE:
            lo = _product_error(w, *self._rc.w_split, sig)
            cw, sw = cw - lo * sw, sw + lo * cw
        y = yc + al0 * phi0 + al1 * phi1 + A * (Wr * sw + Wi * cw)
        yd = -q * al0 * phi1 + al1 * (phi0 - p * phi1) + A * w * (Wr * cw - Wi * sw)
        return y, yd, sphi * cw + cphi * sw, cphi * cw - sphi * sw, E

    def _theta(self, sig, y, yd):
        rc = self._rc
        if rc.s == 0:
            inv_R = rc.inv_R
            return self.theta0 + (y - self._pk[10]) * inv_R, yd * inv_R
        ta = rc.theta_acc
        return (self.theta0 + sig * (self.thetad0 + 0.5 * ta * sig), self.thetad0 + ta * sig)

    def __call__(self, t) -> np.ndarray:
        """State at absolute times ``t`` (array): shape ``(4, n)``."""
        sig = np.asarray(t, dtype=float) - self.t_start
        y, yd, _, _, _ = self._core(sig, np)
        th, thd = self._theta(sig, y, yd)
        out = np.empty((4,) + sig.shape)
        out[0] = y + self.params.L
        out[1] = yd
        out[2] = th
        out[3] = thd
        return out

    @property
    def coefficients(self) -> dict:
        """The closed-form coefficients of this segment (for inspection and export)."""
        d = {
            "regime": self.regime.value, "t_start": self.t_start, "damping": self.kind,
            "p": self.p, "q": self.q, "A": self.A, "C": self.C, "omega": self.omega,
            "phase": math.atan2(self.sphi, self.cphi), "u0": self.u0, "u1": self.u1,
            "theta0": self.theta0, "theta_dot0": self.thetad0, "theta_acc": self.theta_acc,
            "form": "divided-difference" if self.dd else "particular+homogeneous",
        }
        if not self.dd:
            d["particular_W"] = (self.Wr, self.Wi)
            d["homogeneous_alpha"] = (self.al0, self.al1)
        return d

    # ------------------------------------------------------------------ scalar fast paths
    def state_scalar(self, sig: float):
        """``(x, x_dot, theta, theta_dot)`` at local time ``sig`` (floats)."""
        y, yd, _, _, _ = self._cs(sig)
        th, thd = self._theta(sig, y, yd)
        return (y + self.params.L, yd, th, thd)

    def derivatives_scalar(self, sig: float):
        """``(y, y', y'', y''', y'''')`` at local time ``sig`` (``y = x - L``)."""
        y, yd, s_abs, c_abs, _ = self._cs(sig)
        A, p, q, w = self.A, self.p, self.q, self.omega
        ydd = A * s_abs - p * yd - q * y + self.C
        yddd = A * w * c_abs - p * ydd - q * yd
        y4 = -A * w * w * s_abs - p * yddd - q * ydd
        return y, yd, ydd, yddd, y4

    def exit_scalar(self, sig: float):
        """The regime's exit quantity and its time derivative at ``sig``.

        Rolling: ``(P_r, dP_r/dt)``, the rolling contact force [N].
        Slip ``s``: ``(s vc, s dvc/dt)``, which is positive during the slip.
        """
        v, v1, _ = self.exit3(sig)
        return v, v1

    def exit3(self, sig: float):
        """Exit quantity with its first and second time derivatives at ``sig``."""
        y, yd, s_abs, c_abs, _ = self._cs(sig)
        A, p, q, w, C, k, s, taR, vc0, v0 = self._pk[:10]
        ydd = A * s_abs - p * yd - q * y + C
        yddd = A * w * c_abs - p * ydd - q * yd
        if s == 0:
            return k * ydd, k * yddd, k * (-A * w * w * s_abs - p * yddd - q * ydd)
        vc = vc0 + (yd - v0) - taR * sig
        return s * vc, s * (ydd - taR), s * yddd

    def probe(self, sig: float, H: float):
        """Exit quantity ``f`` and its first two derivatives at ``sig``, with
        rigorous bounds ``M2``, ``M3`` of the second and third derivatives'
        magnitudes on ``[sig, sig + H]`` (one evaluation of the closed form; none at
        ``sig = 0``, where the start state is known exactly)."""
        A, p, q, w, C, k, s, taR, vc0, v0, y0, sphi, cphi = self._pk
        if sig == 0.0:
            y, yd, s_abs, c_abs, E = y0, v0, sphi, cphi, 1.0
        else:
            y, yd, s_abs, c_abs, E = self._cs(sig)
        ydd = A * s_abs - p * yd - q * y + C
        yddd = A * w * c_abs - p * ydd - q * yd
        sr = self._sigrep
        if sr is None:
            bc = self._bc
            if bc is None:
                bc = self._bound_constants()
            sr = self._sigrep
        if sr is not None:
            # analytic-signal bound: y^(k) = Re(e^{i w s} (F_k + B_k e^{-a1 s})), so on
            # [sig, sig+H]: |y^(k)| <= |F_k + B_k z| + |B_k| |a1| E H, z = e^{-a1 sig}
            if sig == 0.0:
                z = 1.0
            else:
                bs = sr[0] * sig
                z = complex(E * math.cos(bs), -E * math.sin(bs))
            EH = E * H
            Ma = abs(sr[1] + sr[2] * z) + sr[3] * EH + sr[7]
            Mb = abs(sr[4] + sr[5] * z) + sr[6] * EH + sr[8]
        else:
            Ma, Mb = self._generic_bounds(bc, sig, H, E)
        ks = k * _BOUND_SAFETY
        if s == 0:
            y4 = -A * w * w * s_abs - p * yddd - q * ydd
            return k * ydd, k * yddd, k * y4, ks * Ma, ks * Mb
        vc = vc0 + (yd - v0) - taR * sig
        return s * vc, s * (ydd - taR), s * yddd, ks * Ma, ks * Mb

    def _generic_bounds(self, bc, sig, H, E):
        """Bounds valid in every damping case (sum of the parts' magnitudes)."""
        s2 = sig + H
        lim = bc[0] if s2 > bc[0] else s2
        m1 = E * lim
        m0 = E * (1.0 + self._rc.hp * lim)
        if E * bc[1] < m0:
            m0 = E * bc[1]
        Ma = bc[2] * m0 + bc[3] * m1 + bc[4]
        Mb = bc[5] * m0 + bc[6] * m1 + bc[7]
        if self._rc.dd:
            j0 = 2.0 * s2 if 2.0 * s2 < bc[8] else bc[8]
            Ma += bc[9] * j0 + bc[10] * E
            Mb += bc[11] * j0 + bc[12] * E
        return Ma, Mb

    def _bound_constants(self):
        """Per-segment constants of the bounds in :meth:`probe` (computed once).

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
        if rc.kind == _UNDER and not rc.dd and rc.Om >= rc.hp:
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
            # [beat, F_a, B_a, |B_a| |a1|, F_b, B_b, |B_b| |a1|, round_a, round_b]; the
            # rounding terms cover a few ulps of the parts' sizes in the complex sums
            self._sigrep = (rc.beat, pw[0] * Fc, pr[0] * beta, lip[0] * ab,
                            pw[1] * Fc, pr[1] * beta, lip[1] * ab,
                            1e-14 * (fmag[0] + rmag[0] * ab), 1e-14 * (fmag[1] + rmag[1] * ab))
            self._bc = ()
            return self._bc
        if self.kind == _UNDER:
            lim_inf = 1.0 / self.Om
            m0_cap = math.sqrt(self.q) / self.Om
        elif self.kind == _CRITICAL:
            lim_inf = math.inf
            m0_cap = math.inf
        else:
            lim_inf = 0.5 / self.kappa
            m0_cap = math.inf
        ha0, ha1 = self._hom_ic(ka)
        hb0, hb1 = self._hom_ic(kb)
        A, w = abs(self.A), self.omega
        if self.dd:
            fa = fb = 0.0
        else:
            aw = A * math.hypot(self.Wr, self.Wi)
            fa, fb = aw * w ** ka, aw * w ** kb
        bc = [lim_inf, m0_cap, abs(ha0), abs(ha1), fa, abs(hb0), abs(hb1), fb]
        if self.dd:
            # divided-difference form: |G^(k)| <= |invd| sum_j C(k,j) w^(k-j) (|phi1^(j)| + |phi2^(j)|)
            # with |phi^(0)| <= min(s2, 2/|a|) and |phi^(j)| <= |a|^(j-1) E for j >= 1
            n1, n2 = abs(self.a1), abs(self.a2)
            cap0 = (2.0 / n1 if n1 > 0 else math.inf) + 2.0 / n2
            bc.append(cap0)
            for k in (ka, kb):
                c0 = A * abs(self.invd) * w ** k
                rest = sum(math.comb(k, j) * w ** (k - j) * (n1 ** (j - 1) + n2 ** (j - 1))
                           for j in range(1, k + 1))
                bc += [c0, A * abs(self.invd) * rest]
        self._bc = bc
        return bc

    # ------------------------------------------------------------------ rigorous bounds
    def _hom_ic(self, k: int):
        """``(h^(k)(0), h^(k+1)(0))`` of the homogeneous part of the representation."""
        h0, h1 = self.al0, self.al1
        p, q = self.p, self.q
        for _ in range(k):
            h0, h1 = h1, -p * h1 - q * h0
        return h0, h1

    def _phi_max(self, s1: float, s2: float):
        """Upper bounds of ``|Phi0|`` and ``|Phi1|`` on ``[s1, s2]``."""
        hp = self.hp
        if self.kind == _UNDER:
            E1 = math.exp(-hp * s1)
            m1 = E1 * min(s2, 1.0 / self.Om)
            m0 = E1 * min(1.0 + hp * min(s2, 1.0 / self.Om), math.sqrt(self.q) / self.Om)
        elif self.kind == _CRITICAL:
            E1 = math.exp(-hp * s1)
            m1 = E1 * s2
            if hp > 0.0:
                m1 = min(m1, 1.0 / (math.e * hp))
            m0 = min(1.0, E1 * (1.0 + hp * s2))
        else:
            E1 = math.exp(-self.lam_slow * s1)
            lim = min(s2, 0.5 / self.kappa)
            m1 = E1 * lim
            m0 = E1 * (1.0 + hp * lim)
        return m0, m1

    def derivative_bound(self, k: int, s1: float, s2: float) -> float:
        """A rigorous upper bound of ``|y^(k)(sigma)|`` for ``sigma`` in ``[s1, s2]``
        (``k >= 1``; local times, ``0 <= s1 <= s2``)."""
        m0, m1 = self._phi_max(s1, s2)
        h0, h1 = self._hom_ic(k)
        b = abs(h0) * m0 + abs(h1) * m1
        A, w = abs(self.A), self.omega
        if not self.dd:
            b += A * math.hypot(self.Wr, self.Wi) * w ** k
        else:
            # |G^(k)| <= |invd| sum_j C(k,j) w^(k-j) (|phi_1^(j)| + |phi_2^(j)|)
            E1 = math.exp(-self.hp * s1)
            n1, n2 = abs(self.a1), abs(self.a2)
            tot = 0.0
            for j in range(k + 1):
                if j == 0:
                    b1 = s2 if n1 == 0 else min(s2, 2.0 / n1)
                    b2 = min(s2, 2.0 / n2)
                else:
                    b1 = n1 ** (j - 1) * E1
                    b2 = n2 ** (j - 1) * E1
                tot += math.comb(k, j) * w ** (k - j) * (b1 + b2)
            b += A * abs(self.invd) * tot
        return b * _BOUND_SAFETY

    def exit_second_derivative_bound(self, s1: float, s2: float) -> float:
        """Bound of ``|d^2/dt^2|`` of the exit quantity on ``[s1, s2]``."""
        if self.s == 0:
            return self.I_R2 * self.derivative_bound(4, s1, s2)
        return self.derivative_bound(3, s1, s2)

    def exit_third_derivative_bound(self, s1: float, s2: float) -> float:
        """Bound of ``|d^3/dt^3|`` of the exit quantity on ``[s1, s2]``."""
        if self.s == 0:
            return self.I_R2 * self.derivative_bound(5, s1, s2)
        return self.derivative_bound(4, s1, s2)

    def rolling_envelope(self):
        """For an underdamped rolling segment in the particular+homogeneous form,
        complex ``(a, b, a1)`` with ``P_r(sigma) = Re(e^{i omega sigma} (a + b e^{-a1 sigma}))``;
        otherwise ``None``.  ``|a + b e^{-a1 sigma}|`` is the slowly varying
        amplitude of the rolling force (it changes at the beat frequency
        ``|omega - W|`` and decays at ``p/2``)."""
        rc = self._rc
        if self._env is not None or rc.s != 0 or rc.kind != _UNDER or rc.dd:
            return self._env or None
        k = rc.I_R2
        Om, hp, w = rc.Om, rc.hp, rc.omega
        beta = complex(self.al0, -(hp * self.al0 + self.al1) / Om)
        r1 = complex(-hp, Om)
        a = k * 1j * rc.A * w * w * complex(self.Wr, self.Wi)
        b = k * r1 * r1 * beta
        a1 = complex(hp, w - Om)
        self._env = (a, b, a1)
        return self._env

    def global_exit_bound(self, s1: float) -> float:
        """Bound of ``|P_r|`` (rolling) for all ``sigma >= s1``."""
        return self.I_R2 * self.derivative_bound(2, s1, math.inf)
