"""
A sweep on a local Dask cluster
===============================

:func:`rollslip_analytic.sweep` runs its points through any
:class:`concurrent.futures.Executor`; a Dask cluster provides one with
``client.get_executor()``.  Here a local cluster of two workers (threads of this
process, ``processes=False``: quick to start, and the compiled kernel runs without
Python's lock, so the threads compute in parallel; a real cluster has worker
processes or machines, and the call is the same) computes a small frequency sweep
at two ``mu_s`` (one that slips, one that never does).  The result is checked
against the same sweep run in this process: the points are computed the same way
wherever they run.
"""

import matplotlib.pyplot as plt
import numpy as np
from distributed import Client, LocalCluster

from rollslip_analytic import DiskParams, sweep

omegas = np.linspace(0.78, 0.86, 17)
mu_s_values = [0.004, 10.0]

if __name__ == "__main__":
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        print(client)
        res = sweep(DiskParams.thesis(), omegas, mu_s_values, periods=600, discard=400,
                    executor=client.get_executor(), progress=False)
    serial = sweep(DiskParams.thesis(), omegas, mu_s_values, periods=600, discard=400,
                   executor="serial", progress=False)
    print("identical to the serial sweep:",
          np.array_equal(res.rms_displacement, serial.rms_displacement))
    print(res.stats)

    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    for i, mu_s in enumerate(mu_s_values):
        ax.plot(omegas, res.rms_displacement[i], "o-", ms=3, label=f"mu_s = {mu_s}")
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("RMS of x - L [m], periods 400-600")
    ax.legend()
    plt.show()
