"""
Lyapunov exponents and their convergence
========================================

:func:`rollslip_analytic.lyapunov_exponents` measures the Lyapunov spectrum of the
reduced flow ``(x, x', theta')`` from the exact tangent dynamics (the segment
transition matrices and the saltation matrices at the switches, QR re-orthonormalised
every period).  At ``omega = 0.815 rad/s``, ``mu_s = 0.01`` the thesis's roll-slip
motion has no period and a positive largest exponent (chaos); at ``mu_s = 0.004`` it
is the stable period-1 orbit, and the largest exponent is ``log|mu| / T`` of its
leading multiplier.  The running estimates show how the finite-time averages settle;
the run here is short (3000 periods), so its value carries the printed standard error.
"""

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import DiskParams, lyapunov_exponents

fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
for mu_s, colour in [(0.01, "tab:red"), (0.004, "tab:blue")]:
    p = DiskParams.thesis(omega=0.815, mu_s=mu_s)
    res = lyapunov_exponents(p, periods=3000, transient_periods=500)
    print(f"mu_s = {mu_s}: exponents {np.round(res.exponents, 5)} 1/s, "
          f"stderr {np.round(res.stderr, 5)}, {res.wall_time:.1f} s")
    largest = res.running[:, 0]
    n = np.arange(1, len(largest) + 1)
    ax.plot(n, largest, color=colour, label=f"mu_s = {mu_s}: {res.exponents[0]:+.4f} 1/s")
ax.axhline(0, color="k", lw=0.6)
ax.set_xscale("log")
ax.set_xlabel("measured forcing periods")
ax.set_ylabel("running estimate of the largest exponent [1/s]")
ax.set_title("omega = 0.815 rad/s")
ax.legend()
plt.show()
