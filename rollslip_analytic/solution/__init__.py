"""Piecewise solutions: regime segments, callable like scipy's ``OdeSolution``.

Both solvers of the package, the exact one (:func:`rollslip_analytic.solve`)
and the numerical cross-check (:func:`rollslip_analytic.numeric.solve_ode`),
return a :class:`Solution`.  The exact solver's is stored as arrays, a
:class:`SegmentTable` (times, regime and end-reason codes, end states and the
closed-form coefficients of every segment), evaluated by a registered
:class:`~rollslip_analytic.dense.TableDense`; its ``segments`` are views built
on access.  The numerical check's holds :class:`Segment` objects, each with
scipy's dense output.  The state
``(x, x_dot, theta, theta_dot)`` and the sign of the contact force are those
of ``docs/model.md`` section 2; the regimes and their switches are sections 5
and 6.

Rule at breakpoints
-------------------
The state ``(x, x', theta, theta')`` is continuous at every switch, so
``Solution(t)`` does not depend on which side of a breakpoint is taken (up to
the rounding of two closed forms at the same instant).  Quantities that jump,
the contact force, the power and the regime, take the **right limit** by
default (the segment that *starts* at ``t``), and the left limit with
``side="left"``.  At ``t0`` only the right limit and at ``t_end`` only the
left limit exist; they are used whatever ``side`` says.  Times outside
``[t0, t_end]`` raise ``ValueError``.

Times
-----
Methods taking times accept real numbers, real NumPy arrays and (nested)
lists of real numbers; strings, booleans, ``None``, complex numbers and
object arrays raise ``ValueError`` naming ``t``
(:func:`~rollslip_analytic.model.inputs.check_times`).
"""

from __future__ import annotations

from ..dense import DenseOutput
from ..model.switching import EndReason, State4 as State
from .core import Solution
from .segment import Segment
from .table import SegmentTable
from .views import SegmentViews

__all__ = ["EndReason", "DenseOutput", "Segment", "Solution", "SegmentTable", "SegmentViews",
           "State"]
