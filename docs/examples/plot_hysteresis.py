"""
Hysteresis: the response swept up and down
===========================================

:func:`rollslip_analytic.bifurcation_diagram` with ``mode="up"`` carries the final
state of each frequency step into the next, going up; ``"down"`` does the same going
down.  Where the two disagree, two attractors coexist and which one the disk is on
depends on its history.  At ``mu_s = 0.004`` the thesis's roll-slip band shows it:
the stroboscopic samples of ``x - L`` (top) and the RMS displacement of each step
(bottom), up in blue, down in orange.  The steps are short (300 periods, a coarse
grid of 25 frequencies); ``docs/global_dynamics.md`` has the full study.
"""

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import DiskParams, bifurcation_diagram

base = DiskParams.thesis(mu_s=0.004)
values = np.linspace(0.79, 0.85, 25)
diagrams = {mode: bifurcation_diagram(base, "omega", values, mode=mode, periods=300,
                                      samples=30, window=50, executor="serial")
            for mode in ("up", "down")}

fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, layout="constrained")
for (mode, d), colour in zip(diagrams.items(), ("tab:blue", "tab:orange")):
    order = np.argsort(d.values)
    v = np.asarray(d.values)
    samples = np.asarray(d.samples)          # (values, samples, state)
    for i in range(len(v)):
        top.plot(np.full(samples.shape[1], v[i]), samples[i, :, 0] - base.L, ".",
                 color=colour, ms=2)
    bottom.plot(v[order], np.asarray(d.rms_displacement)[order], "o-", color=colour,
                ms=3, label=mode)
    print(f"{mode:>4}: period per step (0 = none found) ",
          " ".join(str(int(k)) for k in np.asarray(d.period)[order]))
top.set_ylabel("x - L at t = n T [m]")
bottom.set_ylabel("RMS of x - L [m]")
bottom.set_xlabel("omega [rad/s]")
bottom.legend()
plt.show()
