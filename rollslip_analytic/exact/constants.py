"""Per-regime constants of the closed forms: everything that does not depend on the start state.

For one parameter set and one regime (``docs/model.md``, sections 3 and 5) this
holds the ODE coefficients ``p, q, A, C, omega``, the damping case with its
characteristic rates, the choice between the particular+homogeneous and the
divided-difference form of the forced response, and the constants of the
event scan.  One object per ``(params, regime)`` is cached on the parameters,
so that building a segment's :class:`~rollslip_analytic.exact.closed_form.ClosedForm`
costs only its state-dependent part.
"""

from __future__ import annotations

import math
from typing import cast

from ..model.params import DiskParams
from ..model.regimes import Regime, linear_coefficients
from .phases import split

#: :meth:`RegimeConstants.sig_powers`: ``(i w)^k``, ``r1^k`` (complex), then three real families.
SigPowers = tuple[tuple[complex, ...], tuple[complex, ...], tuple[float, ...], tuple[float, ...],
                  tuple[float, ...]]

__all__ = ["RESONANCE_SWITCH", "UNDER", "CRITICAL", "OVER", "RegimeConstants", "regime_constants"]

#: Below this value of ``|Z| / max(q, omega^2)`` the divided-difference form of
#: the forced response is used (see :mod:`rollslip_analytic.exact.closed_form`).
RESONANCE_SWITCH = 1e-3

#: The damping cases of the homogeneous solution.
UNDER, CRITICAL, OVER = "underdamped", "critical", "overdamped"


class RegimeConstants:
    """Everything about a regime that does not depend on the start state.

    Parameters
    ----------
    params : DiskParams
    regime : Regime

    Notes
    -----
    Attributes: ``regime``, ``s`` (slip sign, 0 rolling), ``p, q, A, C, omega``
    (``y'' + p y' + q y = A sin(omega t) + C``, ``docs/model.md`` section 5),
    ``theta_acc``, ``taR = R theta_acc``, ``k_exit`` (``I/R^2`` rolling, the
    factor from ``y''`` to ``P_r``; 1 in slip), ``hp = p/2``, ``kind`` (damping
    case), ``Om`` / ``kappa`` (``sqrt(|q - p^2/4|)``), ``lam_slow``,
    ``lam_fast`` (decay rates), ``yc = C/q``, ``dd`` (divided-difference form
    used), ``a1, a2, invd, om_minus, om_plus`` (its constants), ``invZr, invZi``
    (``1/Z``), ``beat = omega - Om``, ``w_split, Om_split`` (Veltkamp splits)
    ``step_cap`` (the event scan's largest step [s]) and ``force_terms``,
    ``scan_factor`` (its scale check).
    """

    def __init__(self, params: DiskParams, regime: Regime) -> None:
        regime = Regime(regime)
        self.regime = regime
        self.s = regime.sign
        self.inv_R = 1.0 / params.R
        self.I_R2 = cast(float, params.I) / (params.R * params.R)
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
            self.kind = UNDER
            self.Om = math.sqrt(om2)
            self.lam_slow = self.lam_fast = hp
        elif om2 == 0.0:
            self.kind = CRITICAL
            self.lam_slow = self.lam_fast = hp
        else:
            self.kind = OVER
            kappa = math.sqrt(-om2)
            self.kappa = kappa
            self.lam_slow = q / (hp + kappa)      # = p/2 - kappa without cancellation
            self.lam_fast = hp + kappa
        self.yc = C / q
        Z = complex(q - w * w, p * w)
        self.dd = self.kind == UNDER and abs(Z) < RESONANCE_SWITCH * max(q, w * w)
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
        self._powers: SigPowers | None = None
        self.beat = w - self.Om
        self.w_split = split(w)
        self.Om_split = split(self.Om)
        #: the event scan's largest step: 0.15 of the shortest period in the problem (tuned:
        #: longer windows loosen the bounds, shorter ones cost more probes)
        self.step_cap = 0.15 * 2.0 * math.pi / max(math.sqrt(q), w)
        #: the regime's parts of the event scan's scale check (rollslip_analytic.exact.events)
        self.force_terms = abs(A) + abs(C) + abs(self.taR)
        self.scan_factor = max(1.0, self.k_exit) * max(1.0, w, math.sqrt(q), p) ** 3

    def sig_powers(self, ka: int, kb: int) -> SigPowers:
        """Regime constants of the analytic-signal bounds for derivative orders
        ``ka``, ``kb``: ``(i w)^k``, ``r1^k``, ``|r1|^k |a1|``, ``|A/Z| w^k``, ``|r1|^k``.

        Parameters
        ----------
        ka, kb : int
            The derivative orders (the same on every call for one regime).

        Returns
        -------
        tuple of five pairs
            Each pair holds the constant for ``ka`` and for ``kb``.
        """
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


def regime_constants(params: DiskParams, regime: Regime) -> RegimeConstants:
    """The cached :class:`RegimeConstants` of ``(params, regime)``.

    Parameters
    ----------
    params : DiskParams
    regime : Regime

    Returns
    -------
    RegimeConstants
        One object per parameter set and regime, kept in ``params._derived``.
    """
    cache: dict[Regime, RegimeConstants] = params._derived.setdefault("_regime_constants", {})
    rc = cache.get(regime)
    if rc is None:
        rc = cache[regime] = RegimeConstants(params, regime)
    return rc
