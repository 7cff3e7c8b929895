"""
A saved run, reloaded and evaluated
===================================

A :class:`~rollslip_analytic.Solution` is its segments' closed forms: saved as JSON
(``sol.to_json()``, what ``rollslip simulate --json`` writes) it reloads as a solution
that evaluates anywhere in its span, bit for bit as the original.  A long run can
instead stream its segments to a folder as they are computed
(:class:`~rollslip_analytic.exact.streaming.SegmentSink`) and be read back with
:func:`~rollslip_analytic.exact.streaming.load_segments`.
"""

import os
import tempfile

import matplotlib.pyplot as plt
import numpy as np

from rollslip_analytic import DiskParams, Solution, solve
from rollslip_analytic.exact.streaming import SegmentSink, load_segments

p = DiskParams.thesis(omega=0.815, mu_s=0.004)
sol = solve(p, 400 * p.period)
folder = tempfile.mkdtemp()
path = os.path.join(folder, "run.json")
with open(path, "w", encoding="utf-8") as fh:
    fh.write(sol.to_json())
print(f"{sol.n_segments} segments, {os.path.getsize(path) / 1024:.0f} kB of JSON")

with open(path, encoding="utf-8") as fh:
    again = Solution.from_json(fh.read())
t = np.linspace(300 * p.period, 305 * p.period, 2000)
print("reloaded == original on 2000 times:", np.array_equal(again(t), sol(t)))

# %%
# Streaming: the run keeps only its last segment in memory; the folder holds all.
stream = os.path.join(folder, "segments")
solve(p, 400 * p.period, keep=SegmentSink(stream))
loaded = load_segments(stream, p)
print(loaded)
print("streamed == original on 2000 times:", np.array_equal(loaded(t), sol(t)))

fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
ax.plot(t, again(t)[0] - p.L, label="x - L (reloaded)")
ax.plot(t, again.contact_velocity(t), label="vc = x' - R theta' (reloaded)")
for ts in again.switch_times[(again.switch_times > t[0]) & (again.switch_times < t[-1])]:
    ax.axvline(ts, color="0.7", lw=0.6)
ax.set_xlabel("t [s]")
ax.legend()
plt.show()
