"""The exceptions every solver of the package raises, defined once.

Both solvers raise the same types with the same kind of message for the same
fault, so a caller can switch methods without changing its error handling.
Each message says where (time, regime, state) and why.
"""

from __future__ import annotations

__all__ = ["SolverError", "SegmentLimitError", "EventSearchError", "IntegrationError",
           "RunTooLargeError"]


class SolverError(RuntimeError):
    """A run that cannot continue (base class of the errors below)."""


class SegmentLimitError(SolverError):
    """More segments than ``max_segments``: a runaway switching loop."""


class EventSearchError(SolverError):
    """The event search could not make progress (reported with time and state)."""


class IntegrationError(SolverError):
    """The numerical integrator of the cross-check failed (reported with time and regime)."""


class RunTooLargeError(SolverError, MemoryError):
    """A run whose kept segments would not fit in memory (estimated early in the run,
    before most of the work; keep fewer segments with ``keep=``)."""
