"""Write docs/loads/gait.toml: the gait-like load of the gallery example as a load file.

Run from the repository root, with the package importable::

    python docs/loads/make_gait_load.py

The illustrative curves of ``gait_like_curves`` (shaped like a knee simulator's gait
cycle, not a standard's tables), fitted with 6 shear and 6 axial harmonics on the
thesis's disk at omega = 0.815 rad/s: shear peak 0.004 N, axial mean m g.  Use it as
``rollslip simulate --omega 0.815 --mu-s 0.004 --load docs/loads/gait.toml``.
"""

from __future__ import annotations

import os

import numpy as np

from rollslip_analytic import DiskParams, gait_like_curves, loading_from_waveforms

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gait.toml")


def main() -> None:
    base = DiskParams.thesis(omega=0.815, mu_s=0.004)
    _, axial, shear = gait_like_curves(128)
    load = loading_from_waveforms(0.004 * shear / np.max(np.abs(shear)),
                                  base.m * base.g * axial / axial.mean(), period=base.period,
                                  n_shear=6, n_axial=6)
    f = load.params_fields()
    lines = ["# made by: python docs/loads/make_gait_load.py",
             "# a gait-like load (illustrative) fitted with 6 shear and 6 axial harmonics",
             f"# fit errors (RMS / range): shear {load.shear.rms_error:.4f}, "
             f"axial {load.axial.rms_error:.4f}; for omega = 0.815 rad/s and F = 0",
             f"F = {f.get('F', 0.0)!r}",
             f"F_mean = {f['F_mean']!r}",
             "harmonics = [" + ", ".join(f"[{j}, {a!r}, {ph!r}]" for j, a, ph in f["harmonics"])
             + "]",
             f"N_mean = {f['N_mean']!r}",
             "normal_harmonics = [" + ", ".join(f"[{j}, {b!r}, {ps!r}]"
                                                for j, b, ps in f["normal_harmonics"]) + "]"]
    with open(OUT, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
