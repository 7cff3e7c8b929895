"""The exact method: closed forms per regime and damping case, the proven event
scan and its refinement, and the solver that joins segments (:func:`.solver.solve`).
It never imports :mod:`rollslip_analytic.check`.
"""
