"""The model: what the disk is and which rules it obeys, independent of any method.

:mod:`.params` (``DiskParams``), :mod:`.regimes` (the three regimes and their linear
coefficients), :mod:`.forces` (the applied and rolling forces, their rates, the
contact velocity and energy, written once), :mod:`.switching` (the one switching
rulebook every solver follows), :mod:`.inputs` (the argument checks both solvers
share) and :mod:`.errors` (the exceptions both raise).  Nothing here imports the
rest of the package (``docs/model.md``).
"""
