"""Real-number checks shared by the parameter classes: one message style for bad input."""

from __future__ import annotations

import math
import numbers
from typing import Any, Mapping

import numpy as np

__all__ = ["is_real", "finite_real", "checked_scale"]


def _type_name(value: object) -> str:
    return type(value).__name__


def is_real(value: Any) -> bool:
    """Whether ``value`` is a real number: a :class:`numbers.Real` that is not a boolean."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def finite_real(name: str, value: Any) -> float:
    """``value`` as a finite float, or ``ValueError`` naming ``name`` and the value.

    Parameters
    ----------
    name : str
        The argument's name, used in the error message.
    value : int, float, numpy integer or floating scalar, 0-d real array
        Any real number (:class:`numbers.Real`, e.g. also ``fractions.Fraction``).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For strings (``"1.0"`` is not a number here), booleans (``True`` is
        not a length), ``None``, complex numbers and other objects, for NaN and
        infinities, and for integers too large for a float64.
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value[()]
    if not is_real(value):
        raise ValueError(f"{name} must be a real number, got {value!r} ({_type_name(value)})")
    try:
        out = float(value)
    except OverflowError:  # an int (or Fraction) beyond the float64 range
        text = repr(value)
        shown = text if len(text) <= 40 else f"{text[:12]}... ({len(text)} characters)"
        raise ValueError(f"{name}={shown} overflows float64") from None
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out



def _extremeness(value: float) -> float:
    """How far ``value`` is from 1 in decades (0 for 0): the likelier culprit first."""
    return abs(math.log10(abs(value))) if value != 0.0 and math.isfinite(value) else 0.0


def checked_scale(label: str, value: float, involved: Mapping[str, float],
                   nonzero: bool = True) -> float:
    """``value`` if it is a usable float64, else ``ValueError`` naming the scale and the
    parameters it is computed from (the most extreme first).

    ``nonzero`` says that the exact value is not zero, so a computed ``0.0`` is an
    underflow."""
    if math.isnan(value):
        what = "is not a number (nan)"
    elif math.isinf(value):
        what = f"overflows float64 ({value!r})"
    elif nonzero and value == 0.0:
        what = "underflows float64 (0.0)"
    else:
        return value
    names = sorted(involved, key=lambda n: -_extremeness(involved[n]))
    who = ", ".join(f"{n}={involved[n]!r}" for n in names)
    raise ValueError(f"{who}: {label} {what}; rescale the units")
