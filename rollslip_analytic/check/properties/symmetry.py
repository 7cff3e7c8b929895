"""Symmetries of the model, checked on the method's runs over the reproducible
prefix (:mod:`.horizon`): mirror, time shift and dimensional scaling
(``docs/model.md``, sections 2 and 4).
"""

from __future__ import annotations

from typing import cast

import numpy as np

from ...model.params import DiskParams
from ...model.regimes import Regime
from .cases import Case, Method
from .horizon import compare_over_prefix
from .measures import time_scale
from .outcomes import Outcome
from .referee import Frame
from .tolerances import TOL_SYMMETRY

__all__ = ["check_mirror", "check_time_shift", "check_scaling", "scaled_case", "SCALE_FACTORS"]


_MIRROR = {Regime.ROLL: Regime.ROLL, Regime.SLIP_POS: Regime.SLIP_NEG,
           Regime.SLIP_NEG: Regime.SLIP_POS}


def _symmetry(prop: str, case: Case, method: Method, other_case: Case, frame: Frame,
              name: str) -> Outcome:
    return compare_over_prefix(prop, case, method, lambda _sol, _n: method.run(other_case), frame,
                               TOL_SYMMETRY, ("original", name))


def check_mirror(case: Case, method: Method) -> Outcome:
    """Mirror symmetry: ``x - L -> -(x - L)``, ``theta -> -theta``, ``F -> -F`` gives the
    mirrored motion with slip+ and slip- swapped: same switch times and mirrored
    states to ``TOL_SYMMETRY`` over the reproducible prefix.

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    p = case.params
    L = p.L
    flip: dict = {"F": -p.F}
    if p.F_mean != 0.0 or p.harmonics:
        # the whole shear forcing changes sign; the normal load does not
        flip.update(F_mean=-p.F_mean, harmonics=tuple((j, -a, ph) for j, a, ph in p.harmonics))
    q = p.replace(**flip)
    y0 = None if case.y0 is None else (2.0 * L - case.y0[0], -case.y0[1], -case.y0[2], -case.y0[3])
    other = Case(q, case.t_end, y0, case.t0, case.label)
    frame = Frame(q, regime=lambda r: _MIRROR[r],
                   state=lambda y: np.array([2.0 * L - y[0], -y[1], -y[2], -y[3]]))
    return _symmetry("mirror", case, method, other, frame, "mirrored")


def check_time_shift(case: Case, method: Method) -> Outcome:
    """Time-shift symmetry: starting one forcing period later (``t0 + T``, same state,
    ``t_end + T``) gives the same motion shifted by ``T`` (``omega = 0``: any shift,
    ``T = T_c``), to ``TOL_SYMMETRY`` over the reproducible prefix.

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    p = case.params
    T = p.period if p.omega > 0 else time_scale(p)
    other = Case(p, case.t_end + T, case.y0, case.t0 + T, case.label)
    frame = Frame(p, time=lambda t: t - T)
    return _symmetry("time_shift", case, method, other, frame, "shifted")


#: Factors (mass, length, time) of the dimensional-scaling symmetry.
SCALE_FACTORS = ((3.7, 0.29, 1.9), (0.41, 5.3, 0.23))


def scaled_case(case: Case, lam_m: float, lam_L: float, lam_T: float) -> Case:
    """The case in other units: mass x ``lam_m``, length x ``lam_L``, time x ``lam_T``.

    All nondimensional groups (``alpha, beta, gamma, a, d, l, f_m, w_f``, ``mu_s``,
    ``mu_k``) are unchanged, so the nondimensional trajectory ``u = x/L - 1``,
    ``theta`` versus ``tau = w_n t`` is the same.

    Parameters
    ----------
    case : Case
    lam_m, lam_L, lam_T : float
        Mass, length and time factors.

    Returns
    -------
    Case
    """
    p = case.params
    lm, lL, lT = lam_m, lam_L, lam_T
    inertia = cast(float, p.I)   # resolved by DiskParams (a uniform disk's I when given None)
    q = DiskParams(m=p.m * lm, R=p.R * lL, I=inertia * lm * lL * lL, k=p.k * lm / (lT * lT),
                   c=p.c * lm / lT, L=p.L * lL, F=p.F * lm * lL / (lT * lT), omega=p.omega / lT,
                   g=p.g * lL / (lT * lT), mu_s=p.mu_s, mu_k=p.mu_k)
    if not p.single_harmonic or p.N_mean is not None:
        # every force of the loading scales as F; phases and harmonic numbers do not
        fs = lm * lL / (lT * lT)
        q = q.replace(F_mean=p.F_mean * fs,
                      harmonics=tuple((j, a * fs, ph) for j, a, ph in p.harmonics),
                      N_mean=None if p.N_mean is None else p.N_mean * fs,
                      normal_harmonics=tuple((j, b * fs, ps) for j, b, ps in
                                             p.normal_harmonics))
    y0 = None if case.y0 is None else (case.y0[0] * lL, case.y0[1] * lL / lT, case.y0[2],
                                       case.y0[3] / lT)
    return Case(q, case.t_end * lT, y0, case.t0 * lT, case.label)


def check_scaling(case: Case, method: Method) -> Outcome:
    """Dimensional scaling: the case in other units (:func:`scaled_case`, factors
    :data:`SCALE_FACTORS`) has the same nondimensional trajectory: switch times
    ``t/lam_T`` and states ``(x/lam_L, x' lam_T/lam_L, theta, theta' lam_T)`` equal to
    ``TOL_SYMMETRY`` over the reproducible prefix.

    Parameters
    ----------
    case : Case
        The example.
    method : Method
        The solver under test.

    Returns
    -------
    Outcome

    Raises
    ------
    PropertyFailure
        When the property does not hold for ``case``.
    """
    worst: Outcome | None = None
    for lm, lL, lT in SCALE_FACTORS:
        other = scaled_case(case, lm, lL, lT)
        frame = Frame(other.params, time=lambda t, lT=lT: t / lT,
                       state=lambda y, lL=lL, lT=lT: np.array([y[0] / lL, y[1] * lT / lL, y[2],
                                                                y[3] * lT]))
        out = _symmetry("scaling", case, method, other, frame, "scaled")
        if worst is None or out.error > worst.error:
            worst = out
    return cast(Outcome, worst)   # SCALE_FACTORS is not empty
