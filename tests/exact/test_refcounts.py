"""The kernel runs without numba's reference counting (``model/jit.py``): the functions
that allocate keep it, and nothing may leak an array or free one early.

numba counts its allocations only with ``NUMBA_NRT_STATS=1`` set before it starts, so
the check runs in a fresh interpreter: every path that allocates (the run loop's buffer,
the dense output's segment record, the slip-start rates of ``exact/_start``) is run, and
the counts of allocations and frees must balance.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from rollslip_analytic.model.jit import JIT_ENABLED

SCRIPT = r"""
import numpy as np
from numba.core.runtime import rtsys
from rollslip_analytic import DiskParams, solve
T = DiskParams.thesis(omega=0.815, mu_s=0.004)
G = T.replace(F_mean=0.0002, harmonics=[(2, 0.0006, 0.3)], normal_harmonics=[(2, 0.8, 0.5)])
# the slow frictionless reversal: the Taylor start, whose rates are arrays
R = DiskParams(m=1.0, R=1.0, k=1.5, c=0.0, L=0.1962, F=0.2943, omega=1.0, mu_s=0.0,
               mu_k=0.0, I=0.5)
RY = (0.1962, 0.1962, 0.0, 0.19619999999999957)
def run():
    for p, y0 in ((T, None), (G, None), (R, RY)):
        sol = solve(p, 40.0 * p.period, y0=y0)
        sol(np.linspace(0.0, sol.t_end, 500))
run()                                   # compile or load, and the caches
a = rtsys.get_allocation_stats()
for _ in range(3):
    run()
b = rtsys.get_allocation_stats()
print(b.alloc - a.alloc, b.free - a.free, b.mi_alloc - a.mi_alloc, b.mi_free - a.mi_free)
"""


@pytest.mark.skipif(not JIT_ENABLED, reason="interpreted: nothing is reference counted")
def test_allocations_and_frees_balance():
    env = dict(os.environ, NUMBA_NRT_STATS="1")
    out = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    alloc, free, mi_alloc, mi_free = map(int, out.stdout.split())
    assert alloc > 0                    # the allocating paths ran
    assert (alloc, mi_alloc) == (free, mi_free)
