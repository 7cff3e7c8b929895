"""Hypothesis strategies over the general loading (``docs/model.md`` section 1): shear
harmonics and a preload, a mean normal load and its harmonics.

Opt-in: the registered properties draw from :mod:`.strategies` (the single-harmonic
model); :data:`~.registry.LOADING_PROPERTIES` runs the same checks on
:func:`loading_cases` / :func:`loading_numeric_cases` (``rollslip verify --loading``).
Each example is one of :func:`.strategies.cases` with a loading drawn for its
parameters by :func:`loadings`:

* shear: 0-3 harmonics ``j`` in ``2..6`` (or ``j = 1`` replacing ``F``, one
  example in five), amplitudes ``1e-3..0.5`` of the forcing scale
  ``max(|F|, 0.1 mu_s m g / (1 - gamma))``, phases in ``[-pi, pi]``; a preload
  ``F_mean`` (either sign, ``1e-3..0.5`` of that scale) half of the time;
* normal load: ``N_mean`` unset (``m g``) or ``0.5..2`` times ``m g``; 0-3 harmonics
  ``j`` in ``1..4`` with ``sum |B_j|`` up to ``0.9 N_mean``, phases in ``[-pi, pi]``;
* no harmonics when ``omega = 0`` (``DiskParams`` refuses them there);
* a start drawn on the friction limit (``tie``, ``limit``) is moved onto the moving
  limit ``mu_s N(t0)`` under the whole shear forcing (:func:`on_moving_limit`), within
  ``0..1e-6`` relative, the tie rule's domain.
"""

from __future__ import annotations

import math
from typing import Any, Callable

from ...model import forces
from ...model.params import DiskParams
from .cases import Case
from .strategies import _composite, _logu, _signed, cases, st

__all__ = ["loadings", "loading_cases", "loading_numeric_cases", "on_moving_limit"]

#: Largest ``sum |B_j| / N_mean`` drawn: ``N(t) >= 0.1 N_mean``.
NORMAL_SWING_MAX = 0.9


@_composite
def loadings(draw: Callable[..., Any], params: DiskParams) -> tuple[dict[str, Any], str]:
    """The loading fields for ``params`` (see the module docstring) and a label.

    Parameters
    ----------
    params : DiskParams
        The single-harmonic parameters the loading is drawn for.

    Returns
    -------
    SearchStrategy of (dict, str)
        Keyword arguments for ``params.replace`` and a label of what was drawn.
    """
    p = params
    fields: dict[str, Any] = {}
    label = []
    mu_ref = p.mu_s if p.mu_s > 0.0 else 0.01
    scale = max(abs(p.F), 0.1 * mu_ref * p.m * p.g / p.one_minus_gamma)
    phase = st.floats(-math.pi, math.pi)
    if p.omega > 0.0:
        n_sh = draw(st.integers(0, 3))
        if n_sh:
            replace_f = draw(st.integers(0, 4)) == 0
            js = draw(st.lists(st.integers(2, 6), min_size=n_sh, max_size=n_sh, unique=True))
            if replace_f:
                js = [1] + js[:-1]
                fields["F"] = 0.0
            amps = [draw(_signed(_logu(1e-3, 0.5))) * scale for _ in js]
            fields["harmonics"] = tuple((j, a, draw(phase)) for j, a in zip(js, amps))
            label.append(f"shear:{','.join(str(j) for j in sorted(js))}")
    if draw(st.booleans()):
        fields["F_mean"] = draw(_signed(_logu(1e-3, 0.5))) * scale
        label.append("preload")
    if draw(st.booleans()):
        n_mean = draw(st.floats(0.5, 2.0)) * p.m * p.g
        fields["N_mean"] = n_mean
        label.append("N_mean")
    else:
        n_mean = p.m * p.g
    if p.omega > 0.0:
        n_nh = draw(st.integers(0, 3))
        if n_nh:
            js = draw(st.lists(st.integers(1, 4), min_size=n_nh, max_size=n_nh, unique=True))
            swing = draw(st.floats(1e-3, NORMAL_SWING_MAX)) * n_mean
            weights = [draw(st.floats(0.05, 1.0)) for _ in js]
            total = math.fsum(weights)
            fields["normal_harmonics"] = tuple(
                (j, draw(st.sampled_from((1.0, -1.0))) * swing * wgt / total, draw(phase))
                for j, wgt in zip(js, weights))
            label.append(f"normal:{','.join(str(j) for j in sorted(js))}")
    return fields, "+".join(label) or "plain"


@_composite
def loading_cases(draw: Callable[..., Any], max_periods: float = 20.0,
                  max_natural_periods: float = 60.0,
                  L_ratio: tuple[float, float] = (0.3, 300.0)) -> Case:
    """Whole examples under a general loading: :func:`.strategies.cases` (same
    arguments) with :func:`loadings` applied to its parameters.  The initial state
    is the one drawn for the single-harmonic parameters (still a valid start; a
    ``tie`` or ``limit`` start is then near, not on, the moving limit).

    Parameters
    ----------
    max_periods, max_natural_periods : float
    L_ratio : tuple of 2 floats
        Passed to :func:`.strategies.cases`.

    Returns
    -------
    SearchStrategy of Case
    """
    case = draw(cases(max_periods, max_natural_periods, None, L_ratio))
    fields, label = draw(loadings(case.params))
    p = case.params.replace(**fields)
    y0 = case.y0
    if y0 is not None and ("/y0:tie" in case.label or "/y0:limit" in case.label) \
            and p.mu_s > 0.0:
        # a rolling start on the friction limit: move it onto the moving limit mu_s N(t0)
        sign = draw(st.sampled_from((1.0, -1.0)))
        eps = draw(st.one_of(st.just(0.0), _signed(_logu(1e-12, 1e-6))))
        y0 = on_moving_limit(p, case.t0, y0, sign, eps)
        label += "+on_limit"
    return Case(p, case.t_end, y0, case.t0, f"{case.label}/load:{label}")


def on_moving_limit(p: DiskParams, t0: float, y0: tuple, sign: float, eps: float = 0.0
                    ) -> tuple:
    """A rolling state at ``t0`` with ``P_r = sign mu_s N(t0) (1 + eps)`` as exactly as
    float64 allows: ``x0`` solved from ``Q = F(t0) - c x' - k (x0 - L)`` (the whole shear
    forcing, :func:`rollslip_analytic.model.forces.shear_forcing`) and then moved by
    ulps toward the float64 number whose rolling force is closest to the target;
    ``x'``, ``theta`` kept, ``theta' = x'/R``.

    Parameters
    ----------
    p : DiskParams
    t0 : float
    y0 : tuple of 4 floats
        The state whose velocity and angle are kept.
    sign : float
        ``+1`` or ``-1``: the side of the friction cone.
    eps : float
        Relative offset from the limit.

    Returns
    -------
    tuple of 4 floats
    """
    v0 = float(y0[1])
    target = sign * p.mu_s * forces.normal_load(p, t0)[0] * (1.0 + eps)
    x0 = p.L + (forces.shear_forcing(p, t0)[0] - p.c * v0 - target / p.one_minus_gamma) / p.k
    best, best_d = x0, abs(forces.rolling_force(p, t0, x0, v0) - target)
    for _ in range(64):
        d = forces.rolling_force(p, t0, x0, v0) - target
        if abs(d) < best_d:
            best, best_d = x0, abs(d)
        if d == 0.0:
            break
        x0 = math.nextafter(x0, math.inf if d > 0.0 else -math.inf)   # P_r falls as x grows
    return (best, v0, float(y0[2]), v0 / p.R)


def loading_numeric_cases() -> Any:
    """:func:`loading_cases` with ``L`` at most 30 times the natural length scale (as
    :func:`.strategies.numeric_cases`, for the comparisons with ``solve_ode``).

    Returns
    -------
    SearchStrategy of Case
    """
    return loading_cases(L_ratio=(0.3, 30.0))
