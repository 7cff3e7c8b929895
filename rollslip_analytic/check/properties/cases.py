"""The examples of the property suite and the method they are run on.

A :class:`Case` is one example (parameters, initial state, time span).  The
method under test (the exact solver) is never imported by the suite: it is handed
in as a :class:`Method`, so the cross-check stays independent of the code it
checks (``tests`` and ``rollslip verify`` pass ``rollslip_analytic.solve``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from ...model.params import DiskParams
from ...solution import Solution

__all__ = ["Case", "Method", "as_method"]


def _fmt(v: Any) -> str:
    return repr(float(v))


@dataclass(frozen=True)
class Method:
    """The solver under test.

    Attributes
    ----------
    solve : callable
        ``solve(params, t_end, y0=None, t0=0.0) -> Solution`` (the signature of
        ``rollslip_analytic.solve``).  Must be picklable (a module-level function)
        for ``verify(..., jobs > 1)``.
    name : str
        How reports name it.
    """

    solve: Callable
    name: str = "analytic"

    def run(self, case: "Case") -> Solution:
        """Solve ``case`` with this method.

        Parameters
        ----------
        case : Case

        Returns
        -------
        Solution
        """
        return self.solve(case.params, case.t_end, y0=case.y0, t0=case.t0)

    def run_from(self, case: "Case", y0: Any) -> Solution:
        """Solve ``case`` from another initial state ``y0`` (same span).

        Parameters
        ----------
        case : Case
        y0 : tuple of 4 floats

        Returns
        -------
        Solution
        """
        return self.solve(case.params, case.t_end, y0=y0, t0=case.t0)


def as_method(method: Any) -> Method:
    """A :class:`Method` from a ``Method`` or a bare ``solve`` callable.

    Parameters
    ----------
    method : Method or callable

    Returns
    -------
    Method

    Raises
    ------
    TypeError
        When ``method`` is neither.
    """
    if isinstance(method, Method):
        return method
    if callable(method):
        return Method(method, getattr(method, "__name__", "analytic"))
    raise TypeError(f"method must be a Method or a solve callable, got {method!r}")


@dataclass(frozen=True)
class Case:
    """One example: a parameter set, an initial state and a time span.

    Attributes
    ----------
    params : DiskParams
    t_end : float
    y0 : tuple of 4 floats or None
        ``None``: rest at ``x = L`` (the solver's default).
    t0 : float
    label : str
        Which corners of the strategy produced it (for reports).
    """

    params: DiskParams
    t_end: float
    y0: tuple | None = None
    t0: float = 0.0
    label: str = field(default="", compare=False)

    def y0_or_default(self) -> tuple:
        """The initial state, with ``None`` read as rest at ``x = L``.

        Returns
        -------
        tuple of 4 floats
        """
        return (self.params.L, 0.0, 0.0, 0.0) if self.y0 is None else tuple(self.y0)

    def solve_call(self) -> str:
        """A ready-to-run Python snippet reproducing the case with ``solve``.

        Returns
        -------
        str
        """
        p = self.params
        fields = ", ".join(f"{n}={_fmt(getattr(p, n))}" for n in
                           ("m", "R", "k", "c", "L", "F", "omega", "mu_s", "mu_k", "I", "g"))
        for name in ("F_mean", "harmonics", "N_mean", "normal_harmonics"):
            val = getattr(p, name)
            if val not in (0.0, (), None):
                fields += f", {name}={val!r}"
        y0 = "None" if self.y0 is None else "(" + ", ".join(_fmt(v) for v in self.y0) + ")"
        return ("from rollslip_analytic import DiskParams, solve\n"
                f"sol = solve(DiskParams({fields}), t_end={_fmt(self.t_end)}, y0={y0}, "
                f"t0={_fmt(self.t0)})")

    def __repr__(self) -> str:
        p = self.params
        return (f"Case({self.label}: m={p.m:.4g} R={p.R:.4g} I={p.I:.4g} k={p.k:.4g} c={p.c:.4g} "
                f"L={p.L:.4g} F={p.F:.4g} omega={p.omega:.6g} mu_s={p.mu_s:.4g} "
                f"mu_k={p.mu_k:.4g} g={p.g:.4g}{_loading_repr(p)}; t0={self.t0:.6g} "
                f"t_end={self.t_end:.6g} y0={self.y0})")


def _loading_repr(p: DiskParams) -> str:
    """The loading fields that are set, for :meth:`Case.__repr__`."""
    out = ""
    if p.F_mean != 0.0:
        out += f" F_mean={p.F_mean:.4g}"
    if p.harmonics:
        out += f" harmonics={p.harmonics!r}"
    if p.N_mean is not None:
        out += f" N_mean={p.N_mean:.6g}"
    if p.normal_harmonics:
        out += f" normal_harmonics={p.normal_harmonics!r}"
    return out
