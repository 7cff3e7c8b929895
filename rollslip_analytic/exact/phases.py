"""Compensated phases: ``omega t`` and ``W sigma`` to about an ulp of the reduced angle.

A phase ``omega * sigma`` rounded to float64 is off by up to half an ulp of the
product, i.e. ``EPS/2`` of the phase: at ``t = 1e4`` s of forcing that is
``~1e-12`` rad, which would be the largest error of a long segment
(``docs/model.md``, section 5).  The rounding error of the product is recovered
exactly (Dekker's two-product with Veltkamp splitting; no fma in Python 3.11)
and applied to first order, ``sin(hi + lo) = sin hi + lo cos hi`` with
``|lo| <= ulp(hi)/2``, whose neglected term ``lo^2/2`` is below ``1e-24``.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

from ..model.jit import kernel

#: ``float`` or ``numpy.ndarray``, the same type in and out.
FloatOrArray = TypeVar("FloatOrArray", float, "np.ndarray")

__all__ = ["PHASE_EXACT_ABOVE", "reduced_phase", "reduced_phase_parts", "split", "product_error"]

_SPLIT = 134217729.0                     # 2^27 + 1
_TWO_PI = 2.0 * math.pi
_TWO_PI_LO = 2.4492935982947064e-16     # 2 pi - fl(2 pi)
#: Below this phase [rad] the product's rounding (<= 9e-16 rad) is left alone.
PHASE_EXACT_ABOVE = 8.0


@kernel
def split(a: float) -> tuple[float, float]:
    """Veltkamp split ``a = hi + lo``, each part with at most 26 significant bits.

    Parameters
    ----------
    a : float

    Returns
    -------
    (float, float)
        ``(hi, lo)`` with ``hi + lo == a`` exactly.
    """
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


@kernel
def product_error(a: float, ah: float, al: float, b: FloatOrArray) -> FloatOrArray:
    """The rounding error ``a*b - fl(a*b)``, exactly.

    Parameters
    ----------
    a : float
    ah, al : float
        ``split(a)``.
    b : float or numpy.ndarray

    Returns
    -------
    float or numpy.ndarray
        ``a*b - fl(a*b)`` (elementwise for an array ``b``).
    """
    c = _SPLIT * b
    bh = c - (c - b)
    bl = b - bh
    p = a * b
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


def reduced_phase(w: float, t: float, w_split: tuple[float, float] | None = None) -> float:
    """``w t`` reduced modulo ``2 pi``, with the product's rounding and the error
    of ``fl(2 pi)`` taken into account (``docs/model.md``, section 5).

    Parameters
    ----------
    w : float
        Angular frequency [rad/s].
    t : float
        Time [s].
    w_split : (float, float), optional
        ``split(w)`` if already known.

    Returns
    -------
    float
        The phase in ``(-2 pi, 2 pi)`` up to rounding, with an absolute error of
        about ``1e-16`` rad for ``|w t|`` up to ``1e15``.
    """
    wh, wl = split(w) if w_split is None else w_split
    return reduced_phase_parts(w, wh, wl, t)


@kernel
def reduced_phase_parts(w: float, wh: float, wl: float, t: float) -> float:
    """:func:`reduced_phase` with the split ``(wh, wl)`` of ``w`` given (compiled)."""
    x = w * t
    r = float(np.fmod(x, _TWO_PI))         # exact: x - k fl(2 pi) (C fmod)
    if not abs(x) > PHASE_EXACT_ABOVE:
        return r
    lo = product_error(w, wh, wl, t)
    k = math.floor((x - r) / _TWO_PI + 0.5)     # (x - r) / 2 pi is an integer up to rounding
    return r + (lo - k * _TWO_PI_LO)
