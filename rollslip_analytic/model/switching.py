"""The switching rulebook: which regime follows a state, written once.

Every solver of the package (the exact one and the numerical cross-check) and
the property suite's referee decide regimes through these functions; they
differ in how they integrate and locate events, never in the rules.  The rules
(``docs/model.md``, "Switching rules"):

* **Roll -> slip** when ``|P_r|`` reaches ``mu_s m g``; the slip direction is
  ``s = sign(P_r)``; the slip starts with ``vc = 0`` exactly.
* **End of slip ``s``** when ``s vc`` decreases through 0.  With ``P_r`` the
  rolling force at that instant and ``band = TIE_BAND * mu_s m g``:
  ``|P_r| <= mu_s m g - band`` rolls (stick); ``|P_r| >= mu_s m g + band``
  reverses (slip ``-s``); in between the **tie rule** decides.
* **Tie rule** (at ``vc = 0`` inside the band): slip in direction
  ``sign(P_r)`` if ``|P_r|`` is moving outward under the rolling dynamics
  (``sign(P_r) dP_r/dt > 0``), roll otherwise.
* **Initial state**: ``vc0`` not zero (beyond :data:`VC_ZERO_ULPS` ulps of its
  terms) starts a slip in direction ``sign(vc0)``; ``vc0 = 0`` rolls below the
  band, slips in direction ``sign(P_r)`` above it and uses the tie rule inside.
"""

from __future__ import annotations

import enum

from .forces import rolling_force_and_rate
from .params import DiskParams
from .regimes import Regime

__all__ = ["TIE_BAND", "VC_ZERO_ULPS", "EPS", "EndReason", "vc_is_zero", "tie_decision",
           "initial_regime", "next_regime"]

#: float64 machine epsilon, the unit of every rounding-level tolerance of the package.
EPS = 2.220446049250313e-16

#: Relative width of the boundary tie band: at ``vc = 0`` a rolling force with
#: ``| |P_r| - mu_s m g | <= TIE_BAND * mu_s m g`` is "on the boundary" and the
#: tie rule decides.  Far wider than the float64 error of an analytic event
#: (~1e-15 relative), narrower than any physical margin.
TIE_BAND = 1e-9

#: ``vc = x' - R theta'`` counts as zero within this many ulps of its terms,
#: ``|vc| <= VC_ZERO_ULPS * EPS * max(|x'|, R |theta'|)``.
VC_ZERO_ULPS = 4.0


class EndReason(str, enum.Enum):
    """Why a segment ended."""

    SLIP_ONSET = "slip_onset"  #: rolling force reached mu_s m g: rolling -> slip
    STICK = "stick"            #: vc returned to 0 with |P_r| <= mu_s m g: slip -> rolling
    REVERSAL = "reversal"      #: vc returned to 0 with |P_r| > mu_s m g: slip s -> slip -s
    T_END = "t_end"            #: the end of the requested time span

    def __str__(self) -> str:
        return self.value


def vc_is_zero(params: DiskParams, x_dot: float, theta_dot: float) -> bool:
    """Whether ``vc = x' - R theta'`` is zero to within :data:`VC_ZERO_ULPS` ulps."""
    rt = params.R * theta_dot
    return abs(x_dot - rt) <= VC_ZERO_ULPS * EPS * max(abs(x_dot), abs(rt))


def tie_decision(P: float, dP: float) -> Regime:
    """The tie rule from ``P_r`` and ``dP_r/dt``: slip ``sign(P_r)`` when moving
    outward, roll otherwise (signs compared, never products)."""
    if (P > 0.0 and dP > 0.0) or (P < 0.0 and dP < 0.0):
        return Regime.slip(1 if P > 0.0 else -1)
    return Regime.ROLL


def initial_regime(params: DiskParams, t: float, y) -> Regime:
    """The regime a run starting at time ``t`` in state ``y = (x, x', theta, theta')``
    begins in."""
    x, xd, _, thd = y
    if not vc_is_zero(params, xd, thd):
        return Regime.slip(1 if xd - params.R * thd > 0.0 else -1)
    P, dP = rolling_force_and_rate(params, t, x, xd)
    thr = params.static_limit
    band = TIE_BAND * thr
    aP = abs(P)
    if aP <= thr - band:
        return Regime.ROLL
    if aP >= thr + band:
        return Regime.slip(1 if P > 0.0 else -1)
    return tie_decision(P, dP)


def next_regime(params: DiskParams, regime: Regime, t: float, y
                ) -> tuple[Regime, EndReason | None]:
    """The regime after an exit event of ``regime`` at time ``t`` and state ``y``,
    and the segment's end reason.

    Returns ``(regime, None)`` when the event is no real end: a slip whose ``vc``
    touched 0 at rounding level while ``|P_r|`` sits in the tie band moving
    outward (rolling would leave the friction cone at once), so the same slip
    goes on."""
    P, dP = rolling_force_and_rate(params, t, y[0], y[1])
    if regime is Regime.ROLL:
        return Regime.slip(1 if P >= 0.0 else -1), EndReason.SLIP_ONSET
    thr = params.static_limit
    band = TIE_BAND * thr
    aP = abs(P)
    if aP <= thr - band:
        return Regime.ROLL, EndReason.STICK
    if aP >= thr + band:
        return Regime.slip(-regime.sign), EndReason.REVERSAL
    new = tie_decision(P, dP)
    if new is Regime.ROLL:
        return Regime.ROLL, EndReason.STICK
    if new is regime:
        return regime, None
    return new, EndReason.REVERSAL
