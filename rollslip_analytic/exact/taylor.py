"""Proven scan steps from Taylor bounds (the arithmetic of the event scan).

From a point where an exit function has value ``f < 0``, slope ``f'`` and
curvature ``f''``, with rigorous bounds ``M2 >= |f''|`` and ``M3 >= |f^(3)|`` on
a window ``[0, H]``, Taylor's theorem bounds the function from above and below
by quadratics; their first roots give a step proven free of crossings and a
distance at which a crossing is proven (``docs/model.md``, section 7; the scan
itself is :mod:`rollslip_analytic.exact.events`).  Compiled (:mod:`rollslip_analytic.model.jit`).
"""

from __future__ import annotations

import math

from ..model.jit import kernel

__all__ = ["SAFE", "first_root", "steps", "start_step"]

#: Proven steps are shrunk by this factor (the rounding of the step itself).
SAFE = 1.0 - 1e-9


@kernel
def first_root(f: float, d1: float, c2: float) -> float:
    """First ``h > 0`` where ``f + d1 h + c2 h^2`` reaches 0 (``f < 0``), or inf."""
    af = -f
    if c2 == 0.0:
        return af / d1 if d1 > 0.0 else math.inf
    disc = d1 * d1 + 4.0 * c2 * af
    if disc < 0.0:
        return math.inf            # c2 < 0 and the parabola stays below 0
    root = math.sqrt(disc)
    if d1 > 0.0:
        return 2.0 * af / (d1 + root)
    if c2 < 0.0:
        return math.inf            # decreasing at 0 and concave: never reaches 0
    return (root - d1) / (2.0 * c2)


@kernel
def steps(f: float, d1: float, d2: float, M2: float, M3: float, H: float) -> tuple[float, float]:
    """Proven step and proven-crossing distance for ``f < 0`` on a window ``H``.

    Returns ``(h_safe, h_sure)``: ``f < 0`` on ``[0, h_safe)``, and ``f`` has
    reached 0 somewhere in ``(0, h_sure]`` (``h_sure = inf`` if not proven).
    The Taylor bounds used are rigorous for ``h <= w <= H``:
    ``f + d1 h +/- M2 h^2/2`` and ``f + d1 h + (d2/2 +/- M3 w/6) h^2``; the
    first root of an upper bound below ``w`` is a proven step.
    """
    # first root of f + d1 h + (M2/2) h^2 (inlined first_root: this is the hot path)
    af = -f
    if M2 > 0.0:
        root = math.sqrt(d1 * d1 + 2.0 * M2 * af)
        safe = 2.0 * af / (d1 + root) if d1 > 0.0 else (root - d1) / M2
    else:
        safe = af / d1 if d1 > 0.0 else math.inf
    if safe >= H:
        return H, math.inf            # proven free on the whole window: no crossing in it
    c3 = M3 * H / 6.0
    r = first_root(f, d1, 0.5 * d2 + c3)
    if r >= H:
        return H, math.inf
    if r > safe:
        safe = r
    w = 2.0 * safe
    if w < H and first_root(f, d1, 0.5 * d2 + M3 * w / 6.0) >= w:
        safe = w
    if d1 <= 0.0:
        return safe, math.inf         # not rising: the lower bounds cannot reach 0 first
    sure = first_root(f, d1, -0.5 * M2)
    rl = first_root(f, d1, 0.5 * d2 - c3)
    if rl < sure:
        sure = rl
    return safe, (sure if sure <= H else math.inf)


@kernel
def start_step(d1: float, d2: float, M2: float, M3: float, H: float, noise: float) -> float:
    """Length of a first interval ``(0, h]`` on which an exit function that is 0
    at the start (a segment starting on the boundary) is proven negative; 0 if
    none is proven.

    Two bounds, the better one is used: ``f(h) <= d1 h + M2 h^2/2`` (needs
    ``d1 < 0``) and ``f(h) <= h (d1 + d2 h/2 + M3 h^2/6)`` (needs ``d2 < 0``).
    The second also admits a slope ``d1 > 0`` of rounding size, as at a slip
    onset with ``mu_s == mu_k`` (where ``f'`` vanishes): it then leaves a first
    stretch ``(0, r]`` unproven, which is accepted only if the bound's largest
    value on it, at most ``d1 r``, does not exceed ``noise`` (the evaluation
    error of the exit function: a crossing that small is a tie).  A larger
    positive slope means the regime exits at once (returns 0).
    """
    h1 = 0.0
    if d1 < 0.0:
        h1 = H if M2 <= 0.0 else min(H, 2.0 * (-d1) / M2 * SAFE)
    h2 = 0.0
    if d2 < 0.0:
        c2, c1, c0 = M3 / 6.0, 0.5 * d2, max(d1, 0.0)
        if c2 <= 0.0:
            # the bound is c0 + c1 h: negative beyond -c0/c1
            if c0 * (c0 / -c1) <= noise:
                h2 = H
        else:
            disc = c1 * c1 - 4.0 * c2 * c0
            if disc > 0.0:
                root = math.sqrt(disc)
                small = 2.0 * c0 / (-c1 + root)      # first root: the unproven stretch
                if c0 * small <= noise:
                    h2 = min(H, (-c1 + root) / (2.0 * c2) * SAFE)
    return max(h1, h2)
