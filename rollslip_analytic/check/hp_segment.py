"""The mpmath twin's segment: the parameters in mpf, the regime coefficients and
forcing terms, and :class:`HPSegment`, the exact solution of one regime evaluated in
mpmath.  The formulas are stated in :mod:`.highprec`, which re-exports everything
here; independent of :mod:`rollslip_analytic.exact` (it imports nothing of it).
"""

from __future__ import annotations

from collections import namedtuple
from typing import Any, Sequence, cast

import mpmath

from ..model import forces
from ..model.params import DiskParams
from ..model.regimes import Regime

__all__ = ["DEFAULT_DPS", "MIN_DPS", "MPNumber", "HPSegment", "MPFields", "mp_fields",
           "hp_coefficients", "hp_forcing_terms"]

#: Default working precision [significant decimal digits].
DEFAULT_DPS = 40
#: Smallest precision accepted.
MIN_DPS = 30

mpf = mpmath.mpf
#: An mpmath number (or a float taken as exact); mpmath has no type information.
MPNumber = Any


def _check_dps(dps: Any) -> int:
    dps = int(dps)
    if dps < MIN_DPS:
        raise ValueError(f"dps must be >= {MIN_DPS}, got {dps}")
    return dps


# ---------------------------------------------------------------------------- parameters in mpf
#: The parameter fields of :class:`~rollslip_analytic.model.params.DiskParams` and the
#: derived quantities :mod:`rollslip_analytic.model.forces` reads, as mpf numbers (the
#: float64 inputs taken as exact), so the force functions evaluate in mpmath without
#: the float64 rounding of ``m_eff`` or ``1 - gamma``.
MPFields = namedtuple("MPFields", "m R I k c L F omega g mu_s mu_k m_eff one_minus_gamma "
                                  "kinetic_force static_limit F_mean harmonics normal_load "
                                  "normal_harmonics single_harmonic")


def mp_fields(params: DiskParams, dps: int = DEFAULT_DPS) -> MPFields:
    """The parameters as mpf numbers at ``dps`` digits (derived quantities rounded there).

    Parameters
    ----------
    params : DiskParams
    dps : int

    Returns
    -------
    MPFields
    """
    with mpmath.workdps(int(dps)):
        m, R, I, g = (mpf(v) for v in (params.m, params.R, params.I, params.g))
        mu_s, mu_k = mpf(params.mu_s), mpf(params.mu_k)
        n_mean = m * g if params.N_mean is None else mpf(params.N_mean)
        harm = tuple((j, mpf(a), mpf(ph)) for j, a, ph in params.harmonics)
        normal = tuple((j, mpf(b), mpf(ps)) for j, b, ps in params.normal_harmonics)
        return MPFields(m, R, I, mpf(params.k), mpf(params.c), mpf(params.L), mpf(params.F),
                        mpf(params.omega), g, mu_s, mu_k, m + I / (R * R), I / (I + m * R * R),
                        mu_k * n_mean, mu_s * n_mean, mpf(params.F_mean), harm, n_mean,
                        normal, params.single_harmonic)


# ---------------------------------------------------------------------------- coefficients
_HPCoeffs = namedtuple("_HPCoeffs", "p q A C w theta_acc")


def hp_coefficients(params: DiskParams, regime: Regime | str, dps: int = DEFAULT_DPS) -> _HPCoeffs:
    """``(p, q, A, C, omega, theta_acc)`` of a regime, in mpmath at ``dps`` digits.

    Formed from the float64 parameter fields taken as exact (``docs/model.md``, section 3):
    rolling ``(c, k, F, 0)/m_eff`` with ``m_eff = m + I/R^2``, ``theta_acc = 0``;
    slip ``s``: ``(c/m, k/m, F/m, -s mu_k g)``, ``theta_acc = s mu_k m g R / I`` (with
    ``N_mean`` set, ``m g`` reads ``N_mean``: ``C = -s mu_k N_mean / m``).  The
    single-harmonic part only: the preload and the harmonics are the forcing terms
    of :func:`hp_forcing_terms`.

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str
    dps : int

    Returns
    -------
    namedtuple ``(p, q, A, C, w, theta_acc)`` of mpf
    """
    regime = Regime(regime)
    dps = _check_dps(dps)
    mq = mp_fields(params, dps)
    with mpmath.workdps(dps):
        if regime is Regime.ROLL:
            me = mq.m_eff
            return _HPCoeffs(mq.c / me, mq.k / me, mq.F / me, mpf(0), mq.omega, mpf(0))
        s, m = regime.sign, mq.m
        C = -s * mq.mu_k * mq.g if params.N_mean is None else -s * mq.kinetic_force / m
        return _HPCoeffs(mq.c / m, mq.k / m, mq.F / m, C, mq.omega,
                         s * mq.kinetic_force * mq.R / mq.I)


def hp_forcing_terms(params: DiskParams, regime: Regime | str, dps: int = DEFAULT_DPS
                     ) -> tuple[MPNumber, tuple[tuple[MPNumber, MPNumber, MPNumber], ...],
                                MPNumber, tuple[tuple[MPNumber, MPNumber, MPNumber], ...]]:
    """The right-hand side of a regime under the general loading, in mpmath.

    ``y'' + p y' + q y = C + sum_i a_i sin(w_i t + phi_i)`` (``y = x - L``) and, for a
    slip, ``theta'' = th_mean + sum_i b_i sin(w_i t + phi_i)`` (``docs/model.md``
    sections 1 and 3): rolling divides the shear forcing by ``m_eff``; slip ``s``
    divides it by ``m`` and adds the friction ``-s mu_k N(t) / m``, whose harmonics
    are forcing terms of their own (``theta''`` has ``s mu_k N(t) R / I``).  The
    single-harmonic model gives ``C = 0`` or ``-s mu_k g`` and the one term
    ``(F/mass, omega, 0)``, as :func:`hp_coefficients`.

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str
    dps : int

    Returns
    -------
    C : mpf
    terms : tuple of (a_i, w_i, phi_i)
    th_mean : mpf
        The constant part of ``theta''`` (0 rolling).
    th_terms : tuple of (b_i, w_i, phi_i)
        The harmonics of ``theta''`` (empty unless slipping under a varying load).
    """
    regime = Regime(regime)
    dps = _check_dps(dps)
    mq = mp_fields(params, dps)
    co = hp_coefficients(params, regime, dps)
    with mpmath.workdps(dps):
        mass = mq.m_eff if regime is Regime.ROLL else mq.m
        w = mq.omega
        terms = [(co.A, w, mpf(0))]
        terms += [(a / mass, j * w, ph) for j, a, ph in mq.harmonics]
        C = co.C + mq.F_mean / mass
        th_terms: list[tuple[MPNumber, MPNumber, MPNumber]] = []
        th_mean = co.theta_acc
        if regime is not Regime.ROLL:
            s = regime.sign
            for j, b, ps in mq.normal_harmonics:
                terms.append((-s * mq.mu_k * b / mq.m, j * w, ps))
                th_terms.append((s * mq.mu_k * b * mq.R / mq.I, j * w, ps))
        return C, tuple(terms), th_mean, tuple(th_terms)


# ---------------------------------------------------------------------------- segment
class HPSegment:
    """Exact solution of one regime from ``(t_start, y_start)``, evaluated in mpmath.

    Parameters
    ----------
    params : DiskParams
    regime : Regime or str
    t_start : float
        Start time [s] (taken as an exact binary number).
    y_start : sequence of 4 numbers
        ``(x, x_dot, theta, theta_dot)`` at ``t_start`` (floats or mpf, exact).
        For rolling, ``theta_dot`` is ignored: ``theta' = x'/R`` throughout.
    dps : int
        Requested significant digits (``>= 30``).  Internally the precision is
        raised near resonance (see the module docstring).

    Notes
    -----
    Methods take times as floats or mpf and return mpf values at the working
    precision.  The forcing is the sum of sinusoids of :func:`hp_forcing_terms`
    (one for the single-harmonic model); each term has its own particular part
    (secular at its own exact undamped resonance).
    """

    def __init__(self, params: DiskParams, regime: Regime | str, t_start: MPNumber,
                 y_start: Sequence[MPNumber], dps: int = DEFAULT_DPS) -> None:
        self.params = params
        self.regime = Regime(regime)
        self.dps = _check_dps(dps)
        co0 = hp_coefficients(params, self.regime, self.dps + 10)
        _, terms0, _, _ = hp_forcing_terms(params, self.regime, self.dps + 10)
        extra = 0
        with mpmath.workdps(self.dps + 10):
            for _, w0, _ in terms0:
                z2 = (co0.q - w0 ** 2) ** 2 + (co0.p * w0) ** 2
                big = max(co0.q, w0 ** 2)
                if z2 != 0:
                    extra = max(extra, int(mpmath.ceil(mpmath.log10(big / mpmath.sqrt(z2)))))
        self.work_dps = self.dps + 10 + extra
        self.co = co = hp_coefficients(params, self.regime, self.work_dps)
        self.mq = mp_fields(params, self.work_dps)
        self.C, terms, self.th_mean, self.th_terms = hp_forcing_terms(params, self.regime,
                                                                      self.work_dps)
        with mpmath.workdps(self.work_dps):
            self.t0 = mpf(t_start)
            x0, v0, th0, thd0 = (mpf(v) for v in y_start)
            self.x0, self.v0, self.th0 = x0, v0, th0
            self.thd0 = v0 / self.mq.R if self.regime is Regime.ROLL else thd0
            p, q = co.p, co.q
            # per term (a_s, a_c, a_sec, w, phi): y_p = a_s sin + a_c cos (+ a_sec sigma cos)
            self.terms = []
            for A, w, ph in terms:
                D = (q - w * w) ** 2 + (p * w) ** 2
                if D == 0:
                    self.terms.append((mpf(0), mpf(0), -A / (2 * w), w, ph))
                else:
                    self.terms.append((A * (q - w * w) / D, -A * p * w / D, mpf(0), w, ph))
            self.resonant = any(tm[2] != 0 for tm in self.terms)
            self.a_s, self.a_c, self.a_sec = self.terms[0][:3]
            # the angle's harmonics at the start: sin and cos of (w t0 + psi)
            self.th_start = [(b, w, ps, mpmath.sin(w * self.t0 + ps), mpmath.cos(w * self.t0 + ps))
                             for b, w, ps in self.th_terms]
            yp0, ypd0 = self._particular(mpf(0))
            self.h0 = h0 = (x0 - self.mq.L) - yp0
            self.B = (v0 - ypd0) + p / 2 * h0
            self.Om2 = q - p * p / 4
            self.kind = ("underdamped" if self.Om2 > 0 else
                         "overdamped" if self.Om2 < 0 else "critical")
            self.W = mpmath.sqrt(abs(self.Om2))   # 0 when critical

    # -- pieces (all at the working precision, sigma an mpf) --
    def _particular(self, sigma: MPNumber) -> tuple[MPNumber, MPNumber]:
        t = self.t0 + sigma
        y = self.C / self.co.q
        yd = mpf(0)
        for a_s, a_c, a_sec, w, ph in self.terms:
            wt = w * t + ph
            sn, cs = mpmath.sin(wt), mpmath.cos(wt)
            y += a_s * sn + a_c * cs
            yd += w * (a_s * cs - a_c * sn)
            if a_sec != 0:
                y += a_sec * sigma * cs
                yd += a_sec * (cs - sigma * w * sn)
        return y, yd

    def _CS(self, sigma: MPNumber) -> tuple[MPNumber, MPNumber]:
        if self.kind == "underdamped":
            return mpmath.cos(self.W * sigma), mpmath.sin(self.W * sigma) / self.W
        if self.kind == "overdamped":
            return mpmath.cosh(self.W * sigma), mpmath.sinh(self.W * sigma) / self.W
        return mpf(1), sigma

    def _y(self, sigma: MPNumber) -> tuple[MPNumber, MPNumber]:
        p = self.co.p
        e = mpmath.exp(-p * sigma / 2)
        Cc, S = self._CS(sigma)
        h = e * (self.h0 * Cc + self.B * S)
        hd = e * ((self.B - p / 2 * self.h0) * Cc - (p / 2 * self.B + self.Om2 * self.h0) * S)
        yp, ypd = self._particular(sigma)
        return h + yp, hd + ypd

    # -- public evaluation --
    def sigma(self, t: MPNumber) -> MPNumber:
        """Local time ``t - t_start`` as an mpf at the working precision."""
        with mpmath.workdps(self.work_dps):
            return mpf(t) - self.t0

    def state(self, t: MPNumber) -> tuple[MPNumber, MPNumber, MPNumber, MPNumber]:
        """``(x, x_dot, theta, theta_dot)`` at time ``t`` (mpf tuple)."""
        with mpmath.workdps(self.work_dps):
            s = mpf(t) - self.t0
            y, yd = self._y(s)
            x = y + self.mq.L
            if self.regime is Regime.ROLL:
                return x, yd, self.th0 + (x - self.x0) / self.mq.R, yd / self.mq.R
            a = self.th_mean
            th, thd = self.th0 + self.thd0 * s + a * s * s / 2, self.thd0 + a * s
            for b, w, ps, sn0, cs0 in self.th_start:
                # twice integrated b sin(w t + psi) from the start, zero value and rate there
                arg = w * (self.t0 + s) + ps
                th += b * ((sn0 - mpmath.sin(arg)) / (w * w) + cs0 * s / w)
                thd += b * (cs0 - mpmath.cos(arg)) / w
            return x, yd, th, thd

    def residual(self, t: MPNumber) -> tuple[MPNumber, MPNumber]:
        """ODE residual ``y'' + p y' + q y - A sin(omega t) - C`` of this twin at
        ``t``, with ``y''`` from numerical differentiation (mpmath ``diff``) of
        the closed form: a self-check of the twin, ~``10^-(dps-10)`` of the
        terms."""
        with mpmath.workdps(self.work_dps):
            s0 = mpf(t) - self.t0
            ydd = mpmath.diff(lambda s: self._y(s)[0], s0, 2)
            y, yd = self._y(s0)
            co = self.co
            tt = mpf(t)
            force = self.C + mpmath.fsum(A * mpmath.sin(w * tt + ph) for A, w, ph in
                                         hp_forcing_terms(self.params, self.regime,
                                                          self.work_dps)[1])
            size = abs(self.C) + mpmath.fsum(abs(A) for A, _, _ in
                                             hp_forcing_terms(self.params, self.regime,
                                                              self.work_dps)[1])
            r = ydd + co.p * yd + co.q * y - force
            scale = abs(ydd) + abs(co.p * yd) + abs(co.q * y) + size
            return r, scale

    def rolling_force(self, t: MPNumber) -> MPNumber:
        """``P_r`` at ``t`` under this segment's motion (as if rolling)."""
        with mpmath.workdps(self.work_dps):
            t = mpf(t)
            y, yd = self._y(t - self.t0)
            return forces.rolling_force(cast(DiskParams, self.mq), t, y + self.mq.L, yd, mpmath)

    # -- exit functions --
    def exit_function(self, t: MPNumber, direction: int = 0
                      ) -> tuple[MPNumber, MPNumber, MPNumber]:
        """Exit function and its time derivative at ``t``: ``(f, f', S_f)``.

        Rolling: ``f = direction * P_r - mu_s N(t)`` (``mu_s m g`` for a constant
        load; ``direction = +-1``, the slip direction that would follow; ``0`` means
        ``sign(P_r)`` at ``t``).
        Slip ``s``: ``f = -s vc`` (the slip ends when ``f`` rises to 0).  ``S_f``
        is the size of the terms of ``f`` (for relative residuals).
        """
        with mpmath.workdps(self.work_dps):
            t = mpf(t)
            y, yd = self._y(t - self.t0)
            mq = self.mq
            fp = cast(DiskParams, mq)   # forces reads only fields that MPFields carries
            x = y + mq.L
            if self.regime is Regime.ROLL:
                Pr, dPr = forces.rolling_force_and_rate(fp, t, x, yd, mpmath)
                sgn = direction if direction else (1 if Pr >= 0 else -1)
                if mq.normal_harmonics:
                    # the moving limit mu_s N(t): the exit function is the gap to it
                    n, nd, _ = forces.normal_load(fp, t, mpmath)
                    lim, dlim = mq.mu_s * n, mq.mu_s * nd
                else:
                    lim, dlim = mq.static_limit, 0
                fs = forces.shear_forcing(fp, t, mpmath)[0]
                scale = lim + mq.one_minus_gamma * (
                    abs(fs) + abs(mq.c * yd) + abs(mq.k * y))
                return sgn * Pr - lim, sgn * dPr - dlim, scale
            s = self.regime.sign
            thd = self.state(t)[3]
            vc = forces.contact_velocity(fp, yd, thd)
            dvc = forces.slip_velocity_rate(fp, s, t, x, yd, mpmath)
            return -s * vc, -s * dvc, abs(yd) + abs(mq.R * thd)
