"""The evidence: the independent ODE solver (:func:`.numeric.solve_ode`), the mpmath
twin (:mod:`.highprec`), the property suite (:mod:`.properties`) and its runner
(:mod:`.verify`); and the benchmark's plain competitor, the ``solve_ivp`` event loop a
user would write without the package's switching rules (:mod:`.plain_ivp`).  It never
imports :mod:`rollslip_analytic.exact`: the method
under test is passed in (``docs/verification.md``).
"""
