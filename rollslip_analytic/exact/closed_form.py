"""Exact solution of one regime from a start state, in segment-local time.

Every regime obeys ``y'' + p y' + q y = A sin(omega t) + C`` with ``y = x - L``
(``docs/model.md``, section 5; coefficients in
:mod:`rollslip_analytic.model.regimes`).  With ``sigma = t - t_s`` measured from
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

Accuracy (``docs/model.md``, section 5): relative to the size of the state
(the largest ``|x - L|``, resp. ``|x'|``, of the segment), the error of ``x`` and
``x'`` is at most ``64 max(1, min(1/rho, 1/RESONANCE_SWITCH))`` ulps with
``rho = |Z| / max(q, omega^2)``, and never more than ``1e3`` ulps, in every
damping case including within ``1e-8`` of critical damping and of resonance.
Measured against a 60-digit reference (``tests/exact/test_closed_form.py``): at
most 37 ulps where the bound is 64 (overdamped, near-critical), 183 ulps at
``1/rho = 227`` (the thesis rolling case), 10 ulps next to resonance.

The class also provides rigorous upper bounds on ``|y^(k)|`` over an interval
(:meth:`ClosedForm.derivative_bound`, from :mod:`rollslip_analytic.exact.bounds`),
which the event scan uses to *prove* steps free of crossings.  The compensated
phases live in :mod:`rollslip_analytic.exact.phases`, the per-regime constants
in :mod:`rollslip_analytic.exact.constants`.
"""

from __future__ import annotations

import functools
import math
from types import ModuleType
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..dense import DenseOutput
from ..model.forces import contact_velocity
from ..model.params import DiskParams
from ..model.regimes import Regime
from .bounds import BoundsMixin
from .constants import CRITICAL as _CRITICAL, RESONANCE_SWITCH, UNDER as _UNDER, regime_constants
from .phases import PHASE_EXACT_ABOVE, product_error as _product_error, reduced_phase

if TYPE_CHECKING:
    from ..model.regimes import LinearCoefficients
    from .constants import SigPowers

__all__ = ["ClosedForm", "RESONANCE_SWITCH", "reduced_phase"]


class ClosedForm(BoundsMixin):
    """The exact motion in one regime from a start state (``docs/model.md``, section 5).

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

    Notes
    -----
    Calling the object with an array of absolute times returns the state,
    shape ``(4, n)``; :meth:`state_scalar` and :meth:`exit_scalar` are the fast
    scalar paths used by the event scan, :meth:`probe` and
    :meth:`derivative_bound` its rigorous bounds (``docs/model.md``, section 7).
    The regime-level constants (``p, q, A, C, omega, kind, dd, ...``) are
    read-only attributes.
    """

    __slots__ = (
        "params", "regime", "t_start", "y_start", "vc_start", "u0", "u1", "al0", "al1",
        "Wr", "Wi", "sphi", "cphi", "theta0", "thetad0", "x0", "v0", "y0",
        "_env", "_bc", "_sigrep", "_rc", "_cs",
    )

    if TYPE_CHECKING:
        # the regime constants forwarded as properties below (_FORWARDED), for the checker
        s: int
        inv_R: float
        I_R2: float
        coeffs: LinearCoefficients
        p: float
        q: float
        A: float
        C: float
        omega: float
        theta_acc: float
        R: float
        taR: float
        k_exit: float
        hp: float
        Om: float
        kappa: float
        kind: str
        lam_slow: float
        lam_fast: float
        yc: float
        dd: bool
        a1: complex
        a2: complex
        invd: complex
        om_minus: float
        om_plus: float
        invZr: float
        invZi: float
        beat: float
        w_split: tuple[float, float]
        Om_split: tuple[float, float]
        step_cap: float
        force_terms: float
        scan_factor: float
        sig_powers: Callable[[int, int], SigPowers]

    def __init__(self, params: DiskParams, regime: Regime, t_start: float,
                 y_start: Sequence[float] | np.ndarray,
                 vc_start: float | None = None) -> None:
        rc = regime_constants(params, regime)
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
            vc0 = contact_velocity(params, v0, thd0) if vc_start is None else float(vc_start)
        self.vc_start = vc0
        A, w = rc.A, rc.omega
        phi = reduced_phase(w, t_start, rc.w_split)
        self.sphi, self.cphi = sphi, cphi = math.sin(phi), math.cos(phi)
        yc = rc.yc
        self.y0 = y0 = x0 - params.L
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
        if rc.kind == _UNDER and not rc.dd:
            self._cs = self._core_under
        else:
            self._cs = functools.partial(self._core, M=math)

    # ------------------------------------------------------------------ evaluation core
    def _core(self, sig: Any, M: ModuleType) -> tuple[Any, Any, Any, Any, Any]:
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

    def _core_under(self, sig: float, exp: Callable[[float], float] = math.exp,
                    cos: Callable[[float], float] = math.cos,
                    sin: Callable[[float], float] = math.sin
                    ) -> tuple[float, float, float, float, float]:
        """Scalar fast path of :meth:`_core` for the underdamped particular+homogeneous
        form (the common case); same arithmetic, fewer lookups."""
        rc = self._rc
        hp, Om, w, A = rc.hp, rc.Om, rc.omega, rc.A
        E = exp(-hp * sig)
        x = Om * sig
        cO, sO = cos(x), sin(x)
        if x > PHASE_EXACT_ABOVE:
            lo = _product_error(Om, *rc.Om_split, sig)
            cO, sO = cO - lo * sO, sO + lo * cO
        phi1 = E * (sO / Om)
        phi0 = E * cO + hp * phi1
        xw = w * sig
        cw, sw = cos(xw), sin(xw)
        if xw > PHASE_EXACT_ABOVE:
            lo = _product_error(w, *rc.w_split, sig)
            cw, sw = cw - lo * sw, sw + lo * cw
        al0, al1, Wr, Wi = self.al0, self.al1, self.Wr, self.Wi
        y = rc.yc + al0 * phi0 + al1 * phi1 + A * (Wr * sw + Wi * cw)
        yd = -rc.q * al0 * phi1 + al1 * (phi0 - rc.p * phi1) + A * w * (Wr * cw - Wi * sw)
        sphi, cphi = self.sphi, self.cphi
        return y, yd, sphi * cw + cphi * sw, cphi * cw - sphi * sw, E

    def _theta(self, sig: Any, y: Any, yd: Any) -> tuple[Any, Any]:
        """``(theta, theta')`` at local time(s) ``sig`` from ``y`` and ``y'`` there."""
        rc = self._rc
        if rc.s == 0:
            inv_R = rc.inv_R
            return self.theta0 + (y - self.y0) * inv_R, yd * inv_R
        ta = rc.theta_acc
        return (self.theta0 + sig * (self.thetad0 + 0.5 * ta * sig), self.thetad0 + ta * sig)

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The state at absolute times.

        Parameters
        ----------
        t : array_like
            Absolute times [s].

        Returns
        -------
        numpy.ndarray
            ``(x, x_dot, theta, theta_dot)`` rows, shape ``(4,) + shape(t)``.
        """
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
    def coefficients(self) -> dict[str, Any]:
        """The closed-form coefficients of this segment, for inspection and export
        (names as in ``docs/model.md``, section 5): regime, damping case, ODE
        coefficients, the start phase, the representation used and its coefficients."""
        d: dict[str, Any] = {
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
    def state_scalar(self, sig: float) -> tuple[float, float, float, float]:
        """The state at one local time (the scalar fast path).

        Parameters
        ----------
        sig : float
            Local time ``t - t_start`` [s].

        Returns
        -------
        (x, x_dot, theta, theta_dot) : floats
        """
        y, yd, _, _, _ = self._cs(sig)
        th, thd = self._theta(sig, y, yd)
        return (y + self.params.L, yd, th, thd)

    def derivatives_scalar(self, sig: float) -> tuple[float, float, float, float, float]:
        """``y = x - L`` and its first four derivatives at local time ``sig`` [s] (the
        higher ones from the regime's ODE, ``docs/model.md`` section 5)."""
        y, yd, s_abs, c_abs, _ = self._cs(sig)
        A, p, q, w = self.A, self.p, self.q, self.omega
        ydd = A * s_abs - p * yd - q * y + self.C
        yddd = A * w * c_abs - p * ydd - q * yd
        y4 = -A * w * w * s_abs - p * yddd - q * ydd
        return y, yd, ydd, yddd, y4

    def exit_scalar(self, sig: float) -> tuple[float, float]:
        """The regime's exit quantity and its time derivative (``docs/model.md``, section 6).

        Parameters
        ----------
        sig : float
            Local time [s].

        Returns
        -------
        (float, float)
            Rolling: ``(P_r, dP_r/dt)``, the rolling contact force [N] and its rate.
            Slip ``s``: ``(s vc, s dvc/dt)``, which is positive during the slip.
        """
        v, v1, _ = self.exit3(sig)
        return v, v1

    def exit3(self, sig: float) -> tuple[float, float, float]:
        """The exit quantity of :meth:`exit_scalar` with its first and second time
        derivatives at local time ``sig`` [s]."""
        y, yd, s_abs, c_abs, _ = self._cs(sig)
        rc = self._rc
        A, p, q, w = rc.A, rc.p, rc.q, rc.omega
        ydd = A * s_abs - p * yd - q * y + rc.C
        yddd = A * w * c_abs - p * ydd - q * yd
        s = rc.s
        if s == 0:
            k = rc.k_exit
            return k * ydd, k * yddd, k * (-A * w * w * s_abs - p * yddd - q * ydd)
        # vc carried from its start value, not x' - R theta': a slip started at a
        # switch has vc = 0 exactly at sig = 0 (the exit function is not a residue)
        taR = rc.taR
        vc = self.vc_start + (yd - self.v0) - taR * sig
        return s * vc, s * (ydd - taR), s * yddd


# The regime-level constants (p, q, A, C, omega, hp, kind, Om, kappa, dd, s, theta_acc,
# I_R2, ...) live in the regime's shared RegimeConstants and are read through properties.
# (Not through __getattr__: a class with __getattr__ gets no specialised attribute
# loads in CPython 3.11, which made every slot read on the hot paths several times slower.)
_FORWARDED = ("s", "inv_R", "I_R2", "coeffs", "p", "q", "A", "C", "omega", "theta_acc", "R",
              "taR", "k_exit", "hp", "Om", "kappa", "kind", "lam_slow", "lam_fast", "yc", "dd",
              "a1", "a2", "invd", "om_minus", "om_plus", "invZr", "invZi", "beat", "w_split",
              "Om_split", "step_cap", "force_terms", "scan_factor", "sig_powers")


def _forward(name: str) -> property:
    def get(self: ClosedForm) -> Any:
        return getattr(self._rc, name)
    get.__doc__ = (f"The regime constant ``{name}`` (see "
                   ":class:`~rollslip_analytic.exact.constants.RegimeConstants`).")
    return property(get)


for _name in _FORWARDED:
    setattr(ClosedForm, _name, _forward(_name))
del _name

# the closed form is the exact solver's dense output (registered, so its __slots__ stay lean)
DenseOutput.register(ClosedForm)
