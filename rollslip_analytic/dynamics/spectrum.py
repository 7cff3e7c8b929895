"""Frequency content of the response: Fourier coefficients of periodic orbits, spectra
of long runs.

**Periodic orbits.**  For a periodic orbit of period ``P = k T`` (``T = 2 pi / omega``,
:class:`~rollslip_analytic.dynamics.orbits.PeriodicOrbit`), the displacement has the
Fourier series ``x(t) - L = sum_j c_j exp(i j w0 t)`` with ``w0 = omega / k`` and

    ``c_j = (1/P) int_{t0}^{t0 + P} (x(t) - L) exp(-i j w0 t) dt``,

``c_{-j} = conj(c_j)``, in absolute time (the forcing is ``F sin(omega t)``), so the
phases are relative to the forcing.  :func:`fourier_coefficients` evaluates these
integrals segment by segment from the orbit's exact solution, never across a switch.
Inside a segment ``x`` is a closed form (decaying sinusoids of the forcing and of the
regime's natural frequency plus a constant; ``docs/model.md`` section 5) and the
integrand is analytic and entire; each segment is cut into pieces no longer than
``max_piece`` of the shortest period in play (the harmonic's, the forcing's, the free
oscillation's) and each piece gets an ``nodes``-point Gauss-Legendre rule.  The error
of that rule on an entire function whose frequencies are at most ``W`` over a piece of
length ``h`` is of the order of ``(W h / 2)^(2 n) / (2 n)!``: with the defaults
(``h W <= 2 pi / 8``, ``n = 16``) below ``1e-30`` relative, so the coefficients are
exact to rounding (the tests check that doubling the nodes changes nothing beyond
rounding).

**Long runs.**  :func:`response_spectrum` samples ``x - L`` uniformly over a long run
and returns its one-sided amplitude spectrum by FFT (for irregular motions, whose
frequency content is continuous).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exact.solver import solve
from ..model.inputs import check_count, check_params, check_state
from ..model.params import DiskParams, finite_real
from .orbits import PeriodicOrbit

__all__ = ["FourierCoefficients", "fourier_coefficients", "Spectrum", "response_spectrum",
           "WINDOWS"]

#: The accepted ``window`` values of :func:`response_spectrum`.
WINDOWS = ("hann", "none")


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class FourierCoefficients:
    """Fourier coefficients of ``x - L`` over one period of a periodic orbit.

    Attributes
    ----------
    harmonics : numpy.ndarray
        ``j = 0, 1, ..., J``.
    frequencies : numpy.ndarray
        ``j w0`` [rad/s], ``w0 = omega / k`` for a period-``k`` orbit.
    coefficients : numpy.ndarray
        Complex ``c_j`` [m] (module docstring); ``x - L = c_0 + 2 Re sum_{j>=1} c_j
        exp(i j w0 t)``.
    amplitudes : numpy.ndarray
        ``|c_0|`` and ``2 |c_j|`` for ``j >= 1``: the amplitude of each harmonic [m].
    fundamental : float
        ``w0`` [rad/s].
    t0, period : float
        The integration window ``[t0, t0 + period]`` [s].
    """

    harmonics: np.ndarray
    frequencies: np.ndarray
    coefficients: np.ndarray
    amplitudes: np.ndarray
    fundamental: float
    t0: float
    period: float


def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def fourier_coefficients(orbit: PeriodicOrbit, harmonics: int = 10, *, nodes: int = 16,
                         max_piece: float = 0.125) -> FourierCoefficients:
    """The Fourier coefficients ``c_0`` to ``c_J`` of ``x - L`` over one orbit period.

    Parameters
    ----------
    orbit : PeriodicOrbit
        From :func:`~rollslip_analytic.dynamics.orbits.find_periodic_orbit`; its
        ``solution`` spans exactly one orbit period.
    harmonics : int
        ``J >= 0``, the highest harmonic of ``w0 = omega / periods``.
    nodes : int
        Gauss-Legendre nodes per piece, ``>= 2`` (module docstring).
    max_piece : float
        Longest piece, as a fraction of the shortest period in play, ``0 < max_piece <= 1``.

    Returns
    -------
    FourierCoefficients

    Raises
    ------
    ValueError
        Naming the argument, before any work.

    Examples
    --------
    A rolling orbit is the linear response: only the first harmonic.

    >>> from rollslip_analytic import DiskParams
    >>> from rollslip_analytic.dynamics import find_periodic_orbit
    >>> orb = find_periodic_orbit(DiskParams.thesis(omega=0.83, mu_s=10.0))
    >>> fc = fourier_coefficients(orb, harmonics=3)
    >>> [round(float(a), 6) for a in fc.amplitudes]
    [0.0, 0.089705, 0.0, 0.0]
    """
    if not isinstance(orbit, PeriodicOrbit):
        raise ValueError(f"orbit must be a PeriodicOrbit, got {type(orbit).__name__}")
    J = check_count("harmonics", harmonics, 0)
    n = check_count("nodes", nodes, 2)
    mp = finite_real("max_piece", max_piece)
    if not 0.0 < mp <= 1.0:
        raise ValueError(f"max_piece must be in (0, 1], got {max_piece!r}")
    p = orbit.params
    sol = orbit.solution
    P = orbit.period
    a, b = orbit.t0, orbit.t0 + P
    w0 = p.omega / orbit.periods
    w_fast = max(J * w0, p.omega, p.w_n, p.w_roll)
    h_max = mp * 2.0 * math.pi / w_fast
    xi, wi = _gauss_legendre(n)
    tab = sol.table
    lo = np.maximum(tab.t_start, a)
    hi = np.minimum(tab.t_end, b)
    live = hi > lo
    lo, hi = lo[live], hi[live]
    pieces = np.maximum(1, np.ceil((hi - lo) / h_max)).astype(np.int64)
    h = (hi - lo) / pieces
    seg = np.repeat(np.arange(lo.size), pieces)
    k = np.arange(seg.size) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    starts = lo[seg] + h[seg] * k
    t = (starts[:, None] + h[seg][:, None] * xi[None, :]).ravel()
    wts = (h[seg][:, None] * wi[None, :]).ravel()
    # Nodes are interior to their segment, where x is its segment's closed form.
    disp = sol(t)[0] - p.L
    j = np.arange(J + 1)
    # exp(-i j w0 t) with the phase reduced modulo 2 pi first (t is up to ~1e4 s)
    phase = np.mod(np.outer(j, w0 * (t - a)), 2.0 * math.pi)
    integrand = (wts * disp)[None, :] * np.exp(-1j * phase)
    c = np.array([math.fsum(row.real) + 1j * math.fsum(row.imag) for row in integrand]) / P
    c = c * np.exp(-1j * np.mod(j * w0 * a, 2.0 * math.pi))
    amp = np.abs(c)
    amp[1:] *= 2.0
    return FourierCoefficients(harmonics=_frozen(j), frequencies=_frozen(j * w0),
                               coefficients=_frozen(c), amplitudes=_frozen(amp),
                               fundamental=w0, t0=a, period=P)


@dataclass(frozen=True, eq=False)
class Spectrum:
    """The one-sided amplitude spectrum of ``x - L`` over a window of a run.

    Attributes
    ----------
    frequencies : numpy.ndarray
        ``2 pi m / (N dt)`` [rad/s], ``m = 0 .. N/2``.
    amplitude : numpy.ndarray
        Amplitude of ``x - L`` at each frequency [m]: a pure tone ``A sin(w t)`` on a
        bin shows as ``A`` (window-corrected).
    dt : float
        Sampling interval [s], ``T / samples_per_period``.
    t_start : float
        Time of the first sample [s].
    n_samples : int
    window : str
    """

    frequencies: np.ndarray
    amplitude: np.ndarray
    dt: float
    t_start: float
    n_samples: int
    window: str


def response_spectrum(params: DiskParams, periods: int = 4096, transient_periods: int = 1000,
                      samples_per_period: int = 32, y0: Any = None,
                      window: str = "hann") -> Spectrum:
    """The amplitude spectrum of ``x - L`` over a long run (FFT of uniform samples).

    Parameters
    ----------
    params : DiskParams
        ``omega > 0``.
    periods : int
        Forcing periods sampled, ``>= 2``: the resolution is ``omega / periods``.
    transient_periods : int
        Forcing periods run first and not sampled, ``>= 0``.
    samples_per_period : int
        Samples per forcing period, ``>= 4`` (Nyquist at ``samples_per_period/2``
        times ``omega``).
    y0 : sequence of 4 floats, optional
        Start at ``t = 0``; default rest at ``x = L``.
    window : {"hann", "none"}
        Taper before the FFT.  ``"none"``: the harmonics of ``omega`` fall exactly on
        bins (the window is a whole number of periods), best for periodic motions and
        for splitting the power between the harmonics and the rest; ``"hann"``: less
        far leakage for irregular ones, but each strong harmonic is spread over its two
        neighbouring bins (at the thesis's irregular case that puts a third of the power
        beside the harmonics, against 1% untapered).

    Returns
    -------
    Spectrum

    Raises
    ------
    ValueError
        Naming the argument, before any work.
    """
    check_params(params)
    if not params.omega > 0.0:
        raise ValueError(f"params.omega must be > 0, got {params.omega!r}")
    n_per = check_count("periods", periods, 2)
    n_tr = check_count("transient_periods", transient_periods, 0)
    sps = check_count("samples_per_period", samples_per_period, 4)
    y0 = check_state(params, y0)
    if not isinstance(window, str) or window not in WINDOWS:
        raise ValueError(f"window must be one of {WINDOWS}, got {window!r}")
    T = params.period
    sol = solve(params, (n_tr + n_per) * T, y0=y0, keep=float(n_per + 1))
    N = n_per * sps
    dt = T / sps
    t = n_tr * T + dt * np.arange(N)
    x = sol(t)[0] - params.L
    w = np.hanning(N + 1)[:N] if window == "hann" else np.ones(N)   # periodic Hann
    X = np.fft.rfft(x * w)
    amp = np.abs(X) / math.fsum(w)
    amp[1:] *= 2.0
    if N % 2 == 0:
        amp[-1] *= 0.5          # the Nyquist bin has no mirror
    freqs = 2.0 * math.pi * np.fft.rfftfreq(N, dt)
    return Spectrum(frequencies=_frozen(freqs), amplitude=_frozen(amp), dt=dt,
                    t_start=float(t[0]), n_samples=N, window=window)
