"""The evidence: the independent ODE solver (:func:`.numeric.solve_ode`), the mpmath
twin (:mod:`.highprec`), the property suite (:mod:`.properties`) and its runner
(:mod:`.verify`).  It never imports :mod:`rollslip_analytic.exact`: the method
under test is passed in (``docs/verification.md``).
"""
