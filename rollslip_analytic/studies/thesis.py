"""The thesis's study design, defined once (see ``docs/model.md``, section 8).

Every default of the sweeps, the metrics window, the figures and the command
line that reproduces the thesis's Chapter 3 reads these names; nothing else in
the package repeats the numbers.  The physical parameters themselves are
:meth:`rollslip_analytic.DiskParams.thesis`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["THESIS_MU_S", "THESIS_OMEGA_RANGE", "THESIS_N_OMEGA", "THESIS_OMEGAS",
           "THESIS_PERIODS", "THESIS_DISCARD"]

#: The static friction coefficients of the thesis's Figs. 3-3 to 3-6.
THESIS_MU_S: tuple[float, ...] = (0.004, 0.006, 0.008, 0.01, 10.0)

#: The frequency band of the figures [rad/s].
THESIS_OMEGA_RANGE: tuple[float, float] = (0.78, 0.86)

#: Points of the default frequency grid (uniform on :data:`THESIS_OMEGA_RANGE`).
THESIS_N_OMEGA: int = 201

#: The default frequency grid: :data:`THESIS_N_OMEGA` points on :data:`THESIS_OMEGA_RANGE`.
THESIS_OMEGAS: tuple[float, ...] = tuple(
    float(w) for w in np.linspace(*THESIS_OMEGA_RANGE, THESIS_N_OMEGA))

#: Length of every run, in forcing periods from rest.
THESIS_PERIODS: int = 1400

#: Leading periods left out of the steady-state averages (the transient).
THESIS_DISCARD: int = 1000
