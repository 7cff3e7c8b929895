"""
The thesis's figures from a small sweep
=======================================

:func:`rollslip_analytic.studies.figures.make_figures` reproduces the thesis's
Figs. 3-1 to 3-6 (what ``rollslip figures`` writes): two time series (rolling at
``omega = 0.83 rad/s``, roll-slip at ``0.815``, both ``mu_s = 0.01``) and the
steady-state RMS response, slip velocity and contact power against the forcing
frequency for five ``mu_s``.  The committed figures use the thesis's 201 frequencies;
here 21 of them, computed in this process, show the same picture in a few seconds.
"""

import tempfile
import time

import matplotlib.pyplot as plt

from rollslip_analytic.studies.figures import make_figures

out = tempfile.mkdtemp()
t0 = time.perf_counter()
paths = make_figures(out, n_omega=21, executor="serial", progress=False)
print(f"{len(paths)} files in {time.perf_counter() - t0:.1f} s")

pngs = [p for p in paths if p.endswith(".png")]
fig, axes = plt.subplots(3, 2, figsize=(10, 12), layout="constrained")
for ax, png in zip(axes.flat, pngs):
    ax.imshow(plt.imread(png))
    ax.set_axis_off()
plt.show()

# %%
# The sweep behind Figs. 3-3 to 3-6 is also written as a CSV, one row per frequency:
sweep_csv = [p for p in paths if p.endswith("sweep.csv")][0]
with open(sweep_csv, encoding="utf-8") as fh:
    for line in fh.readlines()[:5]:
        print(line.rstrip()[:110])
