"""
Hysteresis: the response swept up and down
===========================================

:func:`rollslip_analytic.bifurcation_diagram` with ``mode="up"`` carries the final
state of each frequency step into the next, going up; ``"down"`` does the same going
down.  Where the two disagree, two attractors coexist and which one the disk is on
depends on its history.  At ``mu_s = 0.01``, from about 0.821 to 0.826 rad/s, the
up sweep stays on a slipping attractor while the down sweep stays on the rolling
orbit: the stroboscopic samples of ``x - L`` (top) and the RMS displacement of each
step (bottom), up in blue, down in orange.  The steps here are shorter (800 periods)
and the grid coarser (0.001 rad/s) than in ``docs/global_dynamics.md`` section 2,
which has the full study with the continued branches.
"""

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import DiskParams, bifurcation_diagram

base = DiskParams.thesis(mu_s=0.01)
values = np.round(np.linspace(0.805, 0.835, 31), 4)
diagrams = {mode: bifurcation_diagram(base, "omega", values, mode=mode, periods=800,
                                      samples=30, window=100, executor="serial")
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
print("omega    RMS up   RMS down")
up, down = diagrams["up"], diagrams["down"]
for i, v in enumerate(up.values):
    j = int(np.flatnonzero(np.asarray(down.values) == v)[0])
    if 0.818 <= v <= 0.828:
        print(f"{v:.3f}   {up.rms_displacement[i]:.4f}   {down.rms_displacement[j]:.4f}")
top.set_ylabel("x - L at t = n T [m]")
bottom.set_ylabel("RMS of x - L [m]")
bottom.set_xlabel("omega [rad/s]")
bottom.legend()
plt.show()
