"""Load curves: the loading of :class:`~rollslip_analytic.model.params.DiskParams` from a
sampled periodic waveform (e.g. a shear or axial load curve over one gait cycle).

The package writes a periodic load as a mean plus harmonics in the convention of
``docs/model.md`` section 1, ``v(t) = mean + sum_j A_j sin(j omega t + phi_j)`` with
``A_j >= 0``, ``t`` measured from the start of the cycle and ``omega = 2 pi / period``.
:func:`fit_harmonics` fits that form to samples of one cycle and reports the fit
error; :func:`loading_from_waveforms` turns a shear and an axial curve into the
fields of ``DiskParams`` (:class:`GaitLoading`); :func:`gait_like_curves` makes an
illustrative gait-like pair of curves (a double-hump axial load and an
anterior-posterior shear, shaped like the knee-simulator curves of ISO 14243, but
*not* that standard's tables).

Pure numpy; every bad input is a ``ValueError`` naming the argument.

Examples
--------
A gait-like cycle of 1.1 s on the thesis disk (``m g = 9.81 N``): the illustrative
curves scaled so that the axial load swings between 0.6 and 1.6 ``m g`` and the
shear peaks at 0.01 N, fitted with 4 shear and 3 axial harmonics:

>>> from rollslip_analytic import DiskParams, gait_like_curves, loading_from_waveforms
>>> phase, axial, shear = gait_like_curves(128, axial_peak=1.6, axial_swing=0.6,
...                                        shear_peak=1.0)
>>> load = loading_from_waveforms(0.01 * shear, 9.81 * axial, period=1.1,
...                               n_shear=4, n_axial=3)
>>> round(load.axial.rms_error, 3), round(load.shear.rms_error, 3)
(0.055, 0.039)
>>> params = DiskParams.thesis(mu_s=0.01, **load.params_fields())
>>> len(params.harmonics), len(params.normal_harmonics)
(4, 3)

(The fitted normal load must stay positive over the cycle, ``N(t) > 0``, as
:class:`~rollslip_analytic.DiskParams` requires; a fit with too few harmonics of a
curve whose swing level is far below its peaks can dip below zero where the curve
itself does not, and is refused, naming ``axial``.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .load_terms import check_positive_load
from numpy.typing import ArrayLike

__all__ = ["HarmonicFit", "GaitLoading", "fit_harmonics", "loading_from_waveforms",
           "gait_like_curves"]


@dataclass(frozen=True)
class HarmonicFit:
    """A mean plus harmonics fitted to one cycle of a waveform.

    Attributes
    ----------
    mean : float
        The constant term.
    terms : tuple of (int, float, float)
        ``(j, A_j, phi_j)`` for ``j = 1..n_harmonics``: ``A_j sin(j omega t + phi_j)``
        with ``A_j >= 0`` and ``phi_j`` in ``(-pi, pi]``.
    period : float
        The cycle's length (in the time unit of the samples; 1 when the samples
        carry no times).
    rms_error, max_error : float
        Root-mean-square and largest absolute residual over the samples, relative
        to the samples' range ``max - min`` (absolute if the range is 0).
    value_range : float
        ``max - min`` of the samples.
    method : str
        ``"fft"`` (uniform samples) or ``"lstsq"`` (samples at given times).
    """

    mean: float
    terms: tuple[tuple[int, float, float], ...]
    period: float
    rms_error: float
    max_error: float
    value_range: float
    method: str

    @property
    def omega(self) -> float:
        """``2 pi / period``."""
        return 2.0 * math.pi / self.period

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The fitted waveform at times ``t`` (same unit as ``period``).

        Parameters
        ----------
        t : array_like

        Returns
        -------
        ndarray
        """
        tt = np.asarray(t, dtype=float)
        out = np.full(tt.shape, self.mean)
        w = self.omega
        for j, a, ph in self.terms:
            out = out + a * np.sin(j * w * tt + ph)
        return out


def _samples(name: str, values: Any) -> np.ndarray:
    try:
        y = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 1-D sequence of real numbers, got {values!r}") \
            from None
    if y.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {y.shape}")
    if not np.all(np.isfinite(y)):
        raise ValueError(f"{name} must be finite; sample {int(np.argmin(np.isfinite(y)))} "
                         f"is {y[np.argmin(np.isfinite(y))]!r}")
    return y


def _positive(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def fit_harmonics(samples: ArrayLike, n_harmonics: int, *, t: ArrayLike | None = None,
                  period: float | None = None, endpoint: bool = False) -> HarmonicFit:
    """Fit ``mean + sum_{j=1..n} A_j sin(j omega t + phi_j)`` to one cycle of a waveform.

    Uniform samples (``t`` not given) are fitted by FFT: the samples are taken at
    ``t_i = i period / N``, ``i = 0..N-1`` (the cycle's end, equal to its start, left
    out; ``endpoint=True`` drops a last sample that repeats the first), and the
    fitted terms are the discrete Fourier coefficients, which for ``N > 2 n`` are the
    least-squares fit.  Samples at given times ``t`` (non-uniform, any order within
    one cycle or beyond: the fit is periodic) are fitted by linear least squares on
    ``1, cos(j omega t), sin(j omega t)`` (no resampling).

    Parameters
    ----------
    samples : array_like, shape (N,)
        The waveform's values over one cycle.
    n_harmonics : int
        Number of harmonics ``n >= 0``; ``2 n + 1 <= N`` (for uniform samples
        ``2 n < N``: the Nyquist limit).
    t : array_like, shape (N,), optional
        Sample times; then ``period`` is required.
    period : float, optional
        The cycle's length; default 1 for uniform samples (times in cycles).
    endpoint : bool
        Uniform samples only: the last sample is the cycle's end (a repeat of the
        first) and is dropped.

    Returns
    -------
    HarmonicFit
        ``terms`` in the package's convention, and the RMS and largest residual
        over the samples (the dropped endpoint included) relative to their range.

    Raises
    ------
    ValueError
        Naming the argument: non-finite or non-1-D samples, ``n_harmonics`` not an
        integer ``>= 0`` or too large for the samples, ``t`` of another length or
        without ``period``, a non-positive period, too few distinct times.
    """
    y_all = _samples("samples", samples)
    if isinstance(n_harmonics, bool) or not isinstance(n_harmonics, (int, np.integer)) \
            or n_harmonics < 0:
        raise ValueError(f"n_harmonics must be an integer >= 0, got {n_harmonics!r}")
    n = int(n_harmonics)
    if t is None:
        T = 1.0 if period is None else _positive("period", period)
        y = y_all[:-1] if endpoint else y_all
        N = y.size
        if N < 1 or not 2 * n < N:
            raise ValueError(f"n_harmonics={n} needs more than {2 * n} uniform samples per "
                             f"cycle (the Nyquist limit), got {N} samples")
        X = np.fft.rfft(y)
        mean = float(X[0].real / N)
        a = 2.0 * X[1:n + 1].real / N        # cosine coefficients
        b = -2.0 * X[1:n + 1].imag / N       # sine coefficients
        tt = T * np.arange(y_all.size) / N
        method = "fft"
    else:
        if endpoint:
            raise ValueError("endpoint applies to uniform samples only; drop the repeated "
                             "sample from t and samples instead")
        tt = _samples("t", t)
        if tt.size != y_all.size:
            raise ValueError(f"t has {tt.size} times but samples has {y_all.size} values")
        if period is None:
            raise ValueError("period is required with sample times t")
        T = _positive("period", period)
        w = 2.0 * math.pi / T
        phase = np.mod(tt, T)
        if np.unique(phase).size < 2 * n + 1:
            raise ValueError(f"n_harmonics={n} needs at least {2 * n + 1} distinct sample "
                             f"times within a cycle, got {np.unique(phase).size}")
        cols = [np.ones_like(tt)]
        for j in range(1, n + 1):
            cols += [np.cos(j * w * tt), np.sin(j * w * tt)]
        A = np.stack(cols, axis=1)
        coef, _, rank, _ = np.linalg.lstsq(A, y_all, rcond=None)
        if rank < A.shape[1]:
            raise ValueError(f"the sample times t do not determine {n} harmonics "
                             f"(rank {rank} of {A.shape[1]})")
        mean = float(coef[0])
        a, b = coef[1::2], coef[2::2]
        method = "lstsq"
    terms = tuple((j, float(math.hypot(aj, bj)), float(math.atan2(aj, bj)))
                  for j, aj, bj in zip(range(1, n + 1), a, b))
    fit = HarmonicFit(mean, terms, T, 0.0, 0.0, float(np.ptp(y_all)), method)
    res = fit(tt) - y_all
    scale = fit.value_range if fit.value_range > 0.0 else 1.0
    rms = float(np.sqrt(np.mean(res * res))) / scale
    return HarmonicFit(mean, terms, T, rms, float(np.max(np.abs(res))) / scale,
                       fit.value_range, method)


@dataclass(frozen=True)
class GaitLoading:
    """A shear and (optionally) an axial load curve as the loading of ``DiskParams``.

    Attributes
    ----------
    shear : HarmonicFit
        The shear force ``F(t)`` [N] over a cycle.
    axial : HarmonicFit or None
        The normal load ``N(t)`` [N] over a cycle; ``None`` keeps ``m g``.
    period : float
        The cycle's length [s].
    """

    shear: HarmonicFit
    axial: HarmonicFit | None
    period: float

    @property
    def omega(self) -> float:
        """``2 pi / period`` [rad/s], the ``omega`` of the parameters."""
        return 2.0 * math.pi / self.period

    def params_fields(self) -> dict[str, Any]:
        """The fields of ``DiskParams`` for this loading.

        ``omega``, ``F = 0`` (the first shear harmonic takes its place), ``F_mean``,
        ``harmonics`` and, with an axial curve, ``N_mean`` and ``normal_harmonics``;
        terms with a zero amplitude are left out.  Use as
        ``DiskParams.thesis(**loading.params_fields())`` or
        ``params.replace(**loading.params_fields())``.

        Returns
        -------
        dict
        """
        out: dict[str, Any] = {
            "omega": self.omega, "F": 0.0, "F_mean": self.shear.mean,
            "harmonics": tuple(tm for tm in self.shear.terms if tm[1] != 0.0)}
        if self.axial is not None:
            out["N_mean"] = self.axial.mean
            out["normal_harmonics"] = tuple(tm for tm in self.axial.terms if tm[1] != 0.0)
        return out


def loading_from_waveforms(shear: ArrayLike, axial: ArrayLike | None = None, *,
                           period: float, n_shear: int = 3, n_axial: int = 3,
                           t: ArrayLike | None = None, endpoint: bool = False) -> GaitLoading:
    """Fit a shear and an axial load curve of one cycle to the package's loading.

    Parameters
    ----------
    shear : array_like, shape (N,)
        Shear force samples [N] over one cycle (the curve ``F(t)``).
    axial : array_like, shape (N,), optional
        Normal (axial compressive) load samples [N] at the same instants; must
        stay positive.  ``None``: the normal load stays ``m g``.
    period : float
        The cycle's length [s] (``omega = 2 pi / period``).
    n_shear, n_axial : int
        Harmonics fitted to each curve.
    t : array_like, optional
        Sample times [s] (non-uniform samples, fitted by least squares); default
        uniform samples over the cycle (fitted by FFT).
    endpoint : bool
        Uniform samples whose last one repeats the first (dropped).

    Returns
    -------
    GaitLoading
        Its :meth:`~GaitLoading.params_fields` go into ``DiskParams``.

    Raises
    ------
    ValueError
        As :func:`fit_harmonics` (naming the argument), ``axial`` of another
        length than ``shear``, and a fitted normal load that does not stay
        positive over the cycle (named as ``axial``).
    """
    T = _positive("period", period)
    fs = fit_harmonics(shear, n_shear, t=t, period=T, endpoint=endpoint)
    fa = None
    if axial is not None:
        ax = _samples("axial", axial)
        if ax.size != np.asarray(shear).size:
            raise ValueError(f"axial has {ax.size} samples but shear has "
                             f"{np.asarray(shear).size}")
        fa = fit_harmonics(ax, n_axial, t=t, period=T, endpoint=endpoint)
        try:
            check_positive_load(fa.mean, tuple(fa.terms))
        except ValueError as err:
            raise ValueError(f"axial: as fitted, {err}") from None
    return GaitLoading(fs, fa, T)


def gait_like_curves(n_samples: int = 128, *, axial_peak: float = 2.6,
                     axial_swing: float = 0.17, shear_peak: float = 0.27
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An illustrative gait-like pair of load curves over one cycle.

    A double-hump axial load (peaks near 13 % and 50 % of the cycle, the second at
    about 85 % of the first, a low plateau ``axial_swing`` in swing) and an
    anterior-posterior shear (a posterior then an anterior lobe in stance, small in
    swing), each a sum of smooth bumps, so a few harmonics fit them closely but not
    exactly.  The shapes are *illustrative*, drawn after the knee-simulator load
    curves of ISO 14243; they are not that standard's tabulated values.  The unit is
    the caller's (e.g. kN, or multiples of a body weight).

    Parameters
    ----------
    n_samples : int
        Uniform samples over one cycle (the end left out), ``>= 8``.
    axial_peak, axial_swing, shear_peak : float
        The axial load's first peak and swing level, and the shear's largest
        magnitude (all ``> 0``; ``axial_swing < axial_peak``).

    Returns
    -------
    phase, axial, shear : ndarray, shape (n_samples,)
        The cycle fraction ``i / n_samples`` and the two curves.

    Raises
    ------
    ValueError
        Naming the argument.
    """
    if isinstance(n_samples, bool) or not isinstance(n_samples, (int, np.integer)) \
            or n_samples < 8:
        raise ValueError(f"n_samples must be an integer >= 8, got {n_samples!r}")
    peak = _positive("axial_peak", axial_peak)
    low = _positive("axial_swing", axial_swing)
    sp = _positive("shear_peak", shear_peak)
    if not low < peak:
        raise ValueError(f"axial_swing={low!r} must be below axial_peak={peak!r}")
    u = np.arange(int(n_samples)) / int(n_samples)

    def bump(centre: float, width: float) -> np.ndarray:
        d = (u - centre + 0.5) % 1.0 - 0.5          # periodic distance to the centre
        return np.exp(-0.5 * (d / width) ** 2)

    stance = bump(0.13, 0.06) + 0.85 * bump(0.48, 0.07) + 0.45 * bump(0.30, 0.08)
    axial = low + (peak - low) * stance / float(np.max(stance))
    shear = sp * (-bump(0.10, 0.05) + 0.7 * bump(0.45, 0.06) - 0.15 * bump(0.75, 0.08))
    shear = shear / float(np.max(np.abs(shear))) * sp
    return u, axial, shear
