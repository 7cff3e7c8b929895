"""The dense-output interface every solver's segments implement.

A :class:`~rollslip_analytic.Segment` holds one object of this type as its
``dense`` member: the exact solver's closed form
(:class:`~rollslip_analytic.exact.closed_form.ClosedForm`) or the numerical
check's wrapper of scipy's dense output.  :class:`~rollslip_analytic.Segment`
and :class:`~rollslip_analytic.Solution` rely on this interface, not on duck
typing.
"""

from __future__ import annotations

import abc

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["DenseOutput"]


class DenseOutput(abc.ABC):
    """The state of one segment at any time inside it.

    Attributes
    ----------
    t_start : float
        The segment's start time [s], the origin of its local time.  The
        segment's end is the owning :class:`~rollslip_analytic.Segment`'s
        ``t_end``; a closed form is valid beyond it, a numerical dense output
        is not.
    """

    t_start: float

    @abc.abstractmethod
    def __call__(self, t: ArrayLike) -> np.ndarray:
        """State ``(x, x_dot, theta, theta_dot)`` at time(s) ``t``.

        Parameters
        ----------
        t : float or 1-D array of float
            Absolute times in the segment [s].

        Returns
        -------
        ndarray
            Shape ``(4,)`` for a scalar ``t``, ``(4, n)`` for ``n`` times.
        """
