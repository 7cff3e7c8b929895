"""The tolerances of the property suite, each with its reason.

Every error is dimensionless: states over the motion's state scales, times over
``max(|t|, T_c)``, forces over ``mu_s m g`` plus the force terms, energies over
the largest term of the ledger (see :mod:`.measures`).
"""

from __future__ import annotations

from ...model.params import DiskParams
from ...model.switching import TIE_BAND
from .measures import rate_max

__all__ = ["TOL_NUMERIC", "NUMERIC_MAX_STEP", "numeric_max_step", "TOL_EVENT_TIME",
           "TOL_EVENT_RESIDUAL", "TOL_STATE_MP", "TOL_ODE_RESIDUAL", "TOL_PHYSICS",
           "TOL_ENERGY", "TOL_SYMMETRY", "MP_SEGMENTS", "TIE_BAND", "PERTURBATIONS", "AMP_MAX"]

#: Segment-wise and trajectory agreement with the numerical solver: relative 1e-8
#: (states over the motion's scales, times over max(|t|, T_c)) at rtol 1e-12.  The
#: numerical error is ~1e-11 per segment, so this leaves a factor of >100.
TOL_NUMERIC = 1e-8
#: Largest step of the numerical solver, as a fraction of ``1/rate_max`` (the fastest
#: rate of the problem, including the viscous decay ``c/m``).  Without a step cap DOP853
#: takes steps of ``h lambda ~ 2`` on overdamped slips, where its error estimate fails:
#: it then ends a 40 s slip 1e-7 (relative) off at rtol 1e-12.
NUMERIC_MAX_STEP = 0.25


def numeric_max_step(p: DiskParams) -> float:
    """The numerical solver's step cap ``NUMERIC_MAX_STEP / rate_max`` [s].

    Parameters
    ----------
    p : DiskParams

    Returns
    -------
    float
    """
    return NUMERIC_MAX_STEP / rate_max(p)


#: mpmath confirmation of float64 event times: relative 1e-12 (over max(|t|, T_c)).
TOL_EVENT_TIME = 1e-12
#: Backward error of an ill-conditioned (near-tangent) event: the exact exit function
#: at the float64 time, relative to the size of its terms.
TOL_EVENT_RESIDUAL = 1e-12
#: mpmath confirmation of float64 states (end states and interior points): relative
#: 1e-11 over the state scales (the closed form is accurate to ~1e3 ulps).
TOL_STATE_MP = 1e-11
#: Integral-form ODE residual of a segment's dense output, relative to the scales.
TOL_ODE_RESIDUAL = 1e-11
#: Physics checks: continuity and rolling constraint to 1e-12 of the scales (a few
#: thousand ulps); the friction cone and the slip sign to the tie band plus 1e-12.
TOL_PHYSICS = 1e-12
#: Energy ledger: 1e-9 relative to the largest term of the ledger.
TOL_ENERGY = 1e-9
#: Symmetries: relative 1e-9 (float rounding of the transformed inputs, amplified by at
#: most AMP_MAX inside the reproducible prefix, is ~1e-13).
TOL_SYMMETRY = 1e-9
#: The exactness properties confirm at most this many segments per example (evenly
#: spread over the run, first and last included) to bound the mpmath cost.
MP_SEGMENTS = 12

#: Relative sizes of the perturbations of the initial state that measure sensitivity.
#: Two sizes, because near a grazing switch the response is not linear (a slip of
#: length ~ sqrt(overshoot) appears or vanishes): a small perturbation is then
#: amplified far more than a large one.
PERTURBATIONS = (1e-9, 1e-12)
#: Largest amplification of that perturbation inside a reproducible prefix.
AMP_MAX = 100.0
