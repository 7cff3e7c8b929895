"""The cases on which the compiled kernel and the same source run as Python must agree
bit for bit (``tests/test_nojit.py``): every damping form, resonance, the thesis cases,
frictionless contact, equal friction coefficients, and extra harmonics with a varying
normal load.

Run as a script (``python tests/kernel_cases.py OUT.npz``) it writes every case's
segment arrays to ``OUT.npz``; :func:`segment_arrays` computes them in-process.
"""

import math
import sys

import numpy as np

from rollslip_analytic import DiskParams, solve

_T = DiskParams.thesis()
_CRIT = 2.0 * math.sqrt(_T.k * _T.m)          # critical damping of the slip regimes

#: name -> (parameters, periods); the horizons keep the interpreted run short.
CASES = {
    "thesis_0815_0004": (DiskParams.thesis(omega=0.815, mu_s=0.004), 200),
    "thesis_0815_001": (DiskParams.thesis(omega=0.815, mu_s=0.01), 200),
    "thesis_083_0004": (DiskParams.thesis(omega=0.83, mu_s=0.004), 200),
    "thesis_05_001": (DiskParams.thesis(omega=0.5, mu_s=0.01), 50),
    "overdamped": (DiskParams.thesis(omega=0.815, mu_s=0.004, c=3.0 * _CRIT), 40),
    "critical_slip": (DiskParams.thesis(omega=0.815, mu_s=0.004, c=_CRIT), 40),
    "undamped_roll_resonance": (DiskParams.thesis(omega=_T.w_roll, mu_s=0.05, c=0.0), 40),
    "undamped_slip_resonance": (DiskParams.thesis(omega=_T.w_n, mu_s=0.004, c=0.0), 40),
    "near_resonance": (DiskParams.thesis(omega=_T.w_n * (1 + 1e-6), mu_s=0.004, c=1e-7), 40),
    "frictionless": (DiskParams.thesis(omega=0.815, mu_s=0.0, mu_k=0.0), 20),
    "equal_friction": (DiskParams.thesis(omega=0.815, mu_s=0.004, mu_k=0.004), 100),
    # issue 13: shear harmonics with a preload and a varying normal load (the harmonic
    # path of the kernel), and a harmonic alone at the rolling resonance 2 omega = w_roll
    "harmonics_3_3": (DiskParams.thesis(omega=0.815, mu_s=0.004).replace(
        F_mean=0.0003, harmonics=[(2, 0.001, 0.3), (3, 0.0005, -1.0), (5, 0.0002, 0.1)],
        N_mean=9.5, normal_harmonics=[(1, 2.0, 0.0), (2, 1.0, 0.5), (4, 0.3, 0.0)]), 20),
    "harmonic_resonance": (DiskParams.thesis(omega=_T.w_roll / 2, mu_s=0.004, c=0.0).replace(
        harmonics=[(2, 0.002, 0.4)], normal_harmonics=[(3, 1.5, -0.7)]), 20),
}

FIELDS = ("t_start", "t_end", "regime", "end_reason", "y_start", "y_end")


def segment_arrays(params: DiskParams, periods: float) -> dict:
    """The segment list of one run as arrays (regimes and end reasons as strings)."""
    sol = solve(params, periods * params.period)
    segs = sol.segments
    return {
        "t_start": np.array([s.t_start for s in segs]),
        "t_end": np.array([s.t_end for s in segs]),
        "regime": np.array([s.regime.value for s in segs]),
        "end_reason": np.array([s.end_reason.value for s in segs]),
        "y_start": np.array([s.y_start for s in segs]),
        "y_end": np.array([s.y_end for s in segs]),
    }


if __name__ == "__main__":
    out = {}
    for name, (p, n) in CASES.items():
        for field, arr in segment_arrays(p, n).items():
            out[f"{name}/{field}"] = arr
    np.savez(sys.argv[1], **out)
