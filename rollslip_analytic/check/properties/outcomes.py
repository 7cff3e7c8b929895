"""What a property check returns (:class:`Outcome`) or raises (:class:`PropertyFailure`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NoReturn

__all__ = ["PropertyFailure", "Outcome", "fail"]


class PropertyFailure(AssertionError):
    """A property does not hold for an example.

    Parameters
    ----------
    prop : str
        Property name.
    message : str
        What was compared and the offending values.
    error : float
        The offending error (in the property's own relative unit).
    tol : float
        The tolerance it exceeded.
    """

    def __init__(self, prop: str, message: str, error: float = float("nan"),
                 tol: float = float("nan")) -> None:
        super().__init__(f"[{prop}] {message}")
        self.prop = prop
        self.error = error
        self.tol = tol


def fail(prop: str, message: str, error: float = float("nan"),
         tol: float = float("nan")) -> NoReturn:
    """Raise :class:`PropertyFailure` (parameters as its constructor's).

    Raises
    ------
    PropertyFailure
        Always.
    """
    raise PropertyFailure(prop, message, error, tol)


@dataclass
class Outcome:
    """Result of one property check on one example.

    Attributes
    ----------
    error : float
        Worst relative error of the property's kind seen in the example.
    tol : float
        The property's tolerance for ``error``.
    notes : dict
        Counters (e.g. segments compared, ties allowed), summed in reports.
    maxima : dict
        Worst values of secondary errors (e.g. the end-state error of
        ``exact_events``), maximised in reports.
    """

    error: float
    tol: float
    notes: dict = field(default_factory=dict)
    maxima: dict = field(default_factory=dict)
