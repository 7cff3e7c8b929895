"""The dense-output interface every solver's segments implement.

A :class:`~rollslip_analytic.Segment` holds one object of this type as its
``dense`` member: the exact solver's closed form
(:class:`~rollslip_analytic.exact.closed_form.ClosedForm`) or the numerical
check's wrapper of scipy's dense output.  :class:`~rollslip_analytic.Segment`
and :class:`~rollslip_analytic.Solution` rely on this interface, not on duck
typing.

A solution stored as arrays (a
:class:`~rollslip_analytic.solution.SegmentTable`) has no per-segment objects;
it evaluates through a :class:`TableDense`, one object per *kind* of dense
output, registered by name (:func:`register_table_dense`,
:func:`table_dense`) so that a solution read back from JSON or a pickle finds
its evaluator again.
"""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .model.params import DiskParams

__all__ = ["DenseOutput", "TableDense", "register_table_dense", "table_dense",
           "resolve_table_dense"]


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


@runtime_checkable
class TableDense(Protocol):
    """Dense output of every segment of a segment table, from its arrays.

    Attributes
    ----------
    name : str
        The registry name (:func:`register_table_dense`), stored with a
        solution when it is exported.
    coef_names : tuple of str
        The names of the columns of the table's ``coef`` array this dense
        output reads (and its solver writes), in order.

    Notes
    -----
    ``table`` is a :class:`~rollslip_analytic.solution.SegmentTable`: plain
    arrays ``t_start``, ``t_end``, ``regime`` (codes of
    :data:`~rollslip_analytic.model.regimes.REGIME_CODE`), ``end_reason``,
    ``y_start``, ``y_end`` and ``coef``.  Nothing else is passed, so an
    implementation can hand the arrays to compiled code.
    """

    name: str
    coef_names: tuple[str, ...]

    def evaluate(self, params: "DiskParams", table: Any, idx: np.ndarray,
                 t: np.ndarray) -> np.ndarray:
        """States at times ``t`` of segments ``idx``.

        Parameters
        ----------
        params : DiskParams
        table : SegmentTable
        idx : numpy.ndarray of int64, shape (m,)
            The segment of every time; non-decreasing (times grouped by
            segment, in any order inside a group).
        t : numpy.ndarray of float64, shape (m,)
            Absolute times [s], each inside its segment.

        Returns
        -------
        numpy.ndarray
            Shape ``(4, m)``: rows ``x, x_dot, theta, theta_dot``.
        """

    def segment_dense(self, params: "DiskParams", table: Any, i: int) -> DenseOutput:
        """A :class:`DenseOutput` of segment ``i`` alone (for a segment view).

        Parameters
        ----------
        params : DiskParams
        table : SegmentTable
        i : int
            Segment index, ``0 <= i < len(table)``.

        Returns
        -------
        DenseOutput
            Whose values equal :meth:`evaluate`'s on that segment, bit for bit.
        """


_REGISTRY: dict[str, TableDense] = {}


def register_table_dense(obj: TableDense) -> TableDense:
    """Register a table dense output under its ``name`` (re-registering replaces it).

    Parameters
    ----------
    obj : TableDense

    Returns
    -------
    TableDense
        ``obj``, so the call can decorate or wrap a module-level instance.

    Raises
    ------
    ValueError
        If ``obj`` lacks the protocol's members or its name is not a non-empty str.
    """
    if not isinstance(obj, TableDense):
        raise ValueError(f"a table dense output needs name, coef_names, evaluate and "
                         f"segment_dense, got {type(obj).__name__}")
    if not isinstance(obj.name, str) or not obj.name:
        raise ValueError(f"a table dense output's name must be a non-empty str, got {obj.name!r}")
    _REGISTRY[obj.name] = obj
    return obj


def table_dense(name: str) -> TableDense:
    """The table dense output registered under ``name``.

    Parameters
    ----------
    name : str

    Returns
    -------
    TableDense

    Raises
    ------
    ValueError
        For a name nothing is registered under (the message lists the known ones).
    """
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        known = ", ".join(repr(k) for k in sorted(_REGISTRY)) or "none"
        raise ValueError(f"no table dense output is registered as {name!r} (known: {known}); "
                         "import the module that provides it (rollslip_analytic does for "
                         "its own)") from None


def resolve_table_dense(dense: Any, n_coef: int) -> TableDense:
    """``dense`` (a :class:`TableDense` or a registered name) checked against a table
    with ``n_coef`` coefficient columns.

    Raises
    ------
    ValueError
        For an unknown name, an object that is not a table dense output, or a
        ``coef_names`` of another width.
    """
    obj = table_dense(dense) if isinstance(dense, str) else dense
    if not isinstance(obj, TableDense):
        raise ValueError(f"dense must be a TableDense or a registered name, got {dense!r}")
    if n_coef != len(obj.coef_names):
        raise ValueError(f"the table has {n_coef} coef columns but the {obj.name!r} dense "
                         f"output reads {len(obj.coef_names)} ({', '.join(obj.coef_names)})")
    return obj
