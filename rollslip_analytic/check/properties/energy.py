"""The energy ledger of the method's solutions, per segment and over a run.

Kinetic plus spring energy (:func:`rollslip_analytic.model.forces.mechanical_energy`)
changes by the work of the shear forcing ``F(t)`` minus the viscous and contact
dissipation, the latter ``mu_k N(t) |vc|`` while slipping (``docs/model.md``,
sections 1 and 3); the integrals are Gauss-Legendre quadratures of
the dense output (:func:`.measures.panels`).
"""

from __future__ import annotations

import numpy as np

from ...model import forces
from ...model.params import DiskParams
from ...model.regimes import Regime
from ...solution import Segment
from .cases import Case, Method
from ...model.switching import EPS
from .measures import ULP_DISCOUNT, acc, energy, panels, sol_scales, theta_acc
from .outcomes import Outcome, fail
from .tolerances import TOL_ENERGY

__all__ = ["ledger", "check_energy_segment", "check_energy_run"]


def ledger(p: DiskParams, seg: Segment, scale: np.ndarray | None = None
           ) -> tuple[float, float, float, float, float, float, float]:
    """Energy ledger of one segment by Gauss-Legendre quadrature of its dense output.

    Returns ``(dE, work, visc, fric, gross, tres, abs_work)``: the change of kinetic
    plus spring energy between the recorded end states, the forcing work
    ``int F(t) x'`` (``F sin(omega t)``, or the whole shear forcing with its preload
    and harmonics, :func:`rollslip_analytic.model.forces.shear_forcing`), the viscous
    dissipation ``int c x'^2``, the contact dissipation ``int P vc`` (while slipping
    ``P = s mu_k N(t)``, so ``int mu_k N(t) |vc|`` under a varying normal load), the
    gross size ``max(E_start, E_end, int|F(t) x'|, int c x'^2, int|P vc|)``, the
    resolution allowance ``tres`` and ``int|F(t) x'|``.

    The quadrature nodes are absolute times, each rounded to float64 (half an ulp of
    ``t``), so every integrand is sampled up to that far from its node: ``tres`` is
    the quadrature of the integrands' rates times one ulp of the node times.  It
    matters for short segments late in a run (a 7e-4 s slip at t = 9e3 s: 2.7e-9 of
    its friction work, with ``vc'`` ~ 11 m/s^2); no dense output evaluated at float64
    absolute times can resolve the integrals better.

    With ``scale``, the run's state scales (:func:`.measures.sol_scales`), ``tres`` also
    holds the ledger's error from states known to ``ULP_DISCOUNT`` ulps of those scales
    (a closed form's terms have the size of the run's motion, not of the segment's:
    a slip of 1.5e-4 s with a velocity of 1.6e-9 m/s in a run moving at 0.5 m/s has
    its velocity to ~1e-7 relative): the integrals of ``|F(t)|``, ``2 c |x'|`` and
    ``|P|`` times those errors, and the end energies' error, the positions' error at
    least ``ULP_DISCOUNT`` ulps of ``|x|`` itself (with ``L = 43.7`` and a motion of
    5e-6 m, 1.8e-20 J of a 1.5e-11 J ledger)."""
    nodes, w, _ = panels(p, seg.t_start, seg.t_end)
    E0 = float(energy(p, np.array(seg.y_start)))
    E1 = float(energy(p, np.array(seg.y_end)))
    if nodes.size == 0:
        return E1 - E0, 0.0, 0.0, 0.0, max(E0, E1), 0.0, 0.0
    Y = seg.dense(nodes)
    xdd = acc(p, seg.regime, nodes, Y[0], Y[1])
    if p.single_harmonic:
        wt = p.omega * nodes
        sn = np.sin(wt)
        fs = p.F * sn
        fw = fs * Y[1]
        f_rate = np.abs(p.F * (p.omega * np.cos(wt) * Y[1] + sn * xdd))
    else:
        # the work of the whole shear forcing F(t) = F_mean + F sin + sum A_j sin(...)
        fs, fd, _, _ = forces.shear_forcing(p, nodes, np)
        fw = fs * Y[1]
        f_rate = np.abs(fd * Y[1] + fs * xdd)
    cv = p.c * Y[1] ** 2
    vc = Y[1] - p.R * Y[3]
    vcd = xdd - p.R * theta_acc(p, seg.regime, xdd, nodes)
    Pd: float | np.ndarray
    if seg.regime is Regime.ROLL:
        P = forces.rolling_force_array(p, nodes, Y[0], Y[1])
        Pd = forces.rolling_force_rate_array(p, nodes, Y[0], Y[1])
    elif p.varying_load:
        # the friction force s mu_k N(t) and its rate s mu_k N'(t)
        n, nd, _ = forces.normal_load(p, nodes, np)
        P = seg.regime.sign * p.mu_k * n
        Pd = seg.regime.sign * p.mu_k * nd
    else:
        P = np.full(nodes.shape, seg.regime.sign * p.kinetic_force)
        Pd = 0.0
    pv = P * vc
    rates = (f_rate + np.abs(2.0 * p.c * Y[1] * xdd) + np.abs(Pd * vc + P * vcd))
    tres = float(w @ (rates * np.spacing(np.abs(nodes))))
    if scale is not None:
        ex, ev, eth = (ULP_DISCOUNT * EPS * float(scale[i]) for i in (0, 1, 3))
        # a position is stored as x itself, near L: its ulps are those of |x|, however
        # small the motion x - L is (the spring energy k (x - L)^2 / 2 carries them)
        xmag = max(abs(seg.y_start[0]), abs(seg.y_end[0]), float(np.max(np.abs(Y[0]))))
        ex = max(ex, ULP_DISCOUNT * EPS * xmag)
        tres += float(w @ (np.abs(fs) * ev + 2.0 * p.c * np.abs(Y[1]) * ev
                           + np.abs(P) * (ev + p.R * eth)))
        for y in (seg.y_start, seg.y_end):
            tres += (p.m * abs(y[1]) * ev + p.I * abs(y[3]) * eth + p.k * abs(y[0] - p.L) * ex)
    work, visc, fric = float(w @ fw), float(w @ cv), float(w @ pv)
    abs_work = float(w @ np.abs(fw))
    gross = max(E0, E1, abs_work, visc, float(w @ np.abs(pv)))
    return E1 - E0, work, visc, fric, gross, tres, abs_work


def check_energy_segment(case: Case, method: Method) -> Outcome:
    """Energy ledger per segment: ``dE = W_F - D_c - D_f`` (kinetic
    ``m x'^2/2 + I theta'^2/2`` plus spring ``k (x-L)^2/2``; forcing work, viscous and
    contact dissipation by Gauss-Legendre quadrature of the dense output, see
    :func:`ledger`) to ``TOL_ENERGY`` relative to the largest term of the ledger.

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
    prop = "energy_segment"
    p = case.params
    sol = method.run(case)
    worst = 0.0
    S = sol_scales(sol)
    for i, seg in enumerate(sol.segments):
        dE, W, Dc, Df, gross, tres, _ = ledger(p, seg, S)
        if gross == 0.0:
            continue
        e = max(abs(dE - (W - Dc - Df)) - tres, 0.0) / gross
        worst = max(worst, e)
        if e > TOL_ENERGY:
            fail(prop, f"segment {i} ({seg.regime.value}, t={seg.t_start!r}..{seg.t_end!r}): "
                        f"dE={dE:.12g} but W_F - D_c - D_f = {W:.12g} - {Dc:.12g} - {Df:.12g} = "
                        f"{W - Dc - Df:.12g} (relative {e:.3e}, beyond the resolution "
                        f"allowance {tres:.3e})", e, TOL_ENERGY)
    return Outcome(worst, TOL_ENERGY, {"segments": len(sol.segments)})


def check_energy_run(case: Case, method: Method) -> Outcome:
    """Energy ledger over the whole run: ``E(t_end) - E(t0)`` equals the summed forcing
    work minus viscous and contact dissipation of all segments, to ``TOL_ENERGY``
    relative to the largest term (energies at the breakpoints, gross flows); the
    switches must not create or destroy energy.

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
    prop = "energy_run"
    p = case.params
    sol = method.run(case)
    W = Dc = Df = 0.0
    gross = 0.0
    gw = 0.0
    tres = 0.0
    S = sol_scales(sol)
    for seg in sol.segments:
        _dE, w, dc, df, g, tr, aw = ledger(p, seg, S)
        tres += tr
        W += w
        Dc += dc
        Df += df
        gross = max(gross, g)
        gw += aw
    gross = max(gross, gw, Dc, abs(Df))
    E0 = float(energy(p, np.array(sol.segments[0].y_start)))
    E1 = float(energy(p, np.array(sol.segments[-1].y_end)))
    if gross == 0.0:
        return Outcome(0.0, TOL_ENERGY, {})
    e = max(abs((E1 - E0) - (W - Dc - Df)) - tres, 0.0) / gross
    if e > TOL_ENERGY:
        fail(prop, f"E(t_end) - E(t0) = {E1 - E0:.12g} but W_F - D_c - D_f = {W - Dc - Df:.12g} "
                    f"(relative {e:.3e}, beyond the resolution allowance {tres:.3e}) over "
                    f"{len(sol.segments)} segments", e, TOL_ENERGY)
    return Outcome(e, TOL_ENERGY, {"segments": len(sol.segments)})
