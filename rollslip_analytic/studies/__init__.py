"""Studies on top of the solvers: steady-state metrics, parameter sweeps on any
executor with an SQLite store, and the thesis figures.
"""
