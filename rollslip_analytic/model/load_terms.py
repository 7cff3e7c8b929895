"""The loading beyond the single sinusoid: validation of ``DiskParams``'s loading fields.

:class:`~rollslip_analytic.model.params.DiskParams` takes a mean shear force
``F_mean``, shear harmonics ``harmonics = ((j, A_j, phi_j), ...)``, a mean normal
load ``N_mean`` and its harmonics ``normal_harmonics = ((j, B_j, psi_j), ...)``
(``docs/model.md`` section 1):

    F(t) = F_mean + F sin(omega t) + sum_j A_j sin(j omega t + phi_j)
    N(t) = N_mean + sum_j B_j sin(j omega t + psi_j)

This module checks them (``ValueError`` naming the field, the term and the
value) and normalises them (tuples of ``(int, float, float)`` sorted by ``j``);
``DiskParams`` calls :func:`check_loading` on construction.
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Mapping

import numpy as np

from .realnum import checked_scale, finite_real

__all__ = ["MAX_HARMONICS", "harmonic_terms", "check_positive_load", "check_loading"]

#: The largest number of harmonics in ``harmonics`` and in ``normal_harmonics`` (each).
MAX_HARMONICS = 16


def harmonic_terms(name: str, value: Any, omega: float) -> tuple[tuple[int, float, float], ...]:
    """``value`` as a tuple of ``(j, amplitude, phase)`` sorted by ``j``, or ``ValueError``
    naming ``name``: ``j`` an integer ``>= 1`` (not a boolean), each ``j`` once, amplitude
    and phase finite, ``j omega`` finite, at most :data:`MAX_HARMONICS` terms."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise ValueError(f"{name} must be a sequence of (j, amplitude, phase) triples, "
                         f"got {value!r}")
    terms = []
    for pos, item in enumerate(value):
        where = f"{name}[{pos}]"
        try:
            j, amp, phase = item
        except (TypeError, ValueError):
            raise ValueError(f"{where} must be a triple (j, amplitude, phase), got {item!r}") \
                from None
        if isinstance(j, (bool, np.bool_)) or not isinstance(j, numbers.Integral):
            raise ValueError(f"{where}: the harmonic number j must be an integer >= 1, "
                             f"got {j!r} ({type(j).__name__})")
        if int(j) < 1:
            raise ValueError(f"{where}: the harmonic number j must be >= 1, got {j!r}")
        terms.append((int(j), finite_real(f"{where} amplitude", amp),
                      finite_real(f"{where} phase", phase)))
    if len(terms) > MAX_HARMONICS:
        raise ValueError(f"{name} has {len(terms)} terms; at most {MAX_HARMONICS} are supported")
    seen: set[int] = set()
    for j, _, _ in terms:
        if j in seen:
            raise ValueError(f"{name}: harmonic j={j} is given twice")
        seen.add(j)
        if not math.isfinite(j * omega * j * omega):
            raise ValueError(f"{name}: (j omega)^2 overflows float64 for j={j}, "
                             f"omega={omega!r}")
    return tuple(sorted(terms))


def check_positive_load(n_mean: float, normal: tuple[tuple[int, float, float], ...]) -> None:
    """``ValueError`` unless ``N(t) = n_mean + sum_j B_j sin(j u + psi_j)`` is positive for
    every phase ``u = omega t``: at once when ``n_mean > sum |B_j|``, else by a proof on a
    grid (the minimum on ``M`` phases less ``D h / 2``, ``D = sum j |B_j|`` bounding
    ``|dN/du|``, ``h = 2 pi / M``, less the rounding of the sums; ``M`` doubled until the
    bound is positive or a sample is not)."""
    swing = math.fsum(abs(b) for _, b, _ in normal)
    if n_mean > swing:
        return
    j = np.array([t[0] for t in normal], dtype=float)
    b = np.array([t[1] for t in normal])
    psi = np.array([t[2] for t in normal])
    slope = float(np.sum(j * np.abs(b)))
    noise = 8.0 * 2.220446049250313e-16 * (n_mean + swing) * (1 + len(normal))
    m = 64 * int(j.max())
    while m <= 1 << 22:
        u = np.arange(m) * (2.0 * math.pi / m)
        n = n_mean + np.sin(np.outer(u, j) + psi) @ b
        k = int(np.argmin(n))
        if not n[k] > 0.0:
            raise ValueError(
                f"the normal load N(t) = N_mean + sum_j B_j sin(j omega t + psi_j) must stay "
                f"positive; with N_mean={n_mean!r} and normal_harmonics={normal!r} it is "
                f"{float(n[k])!r} at omega t = {float(u[k])!r}")
        if n[k] - slope * math.pi / m - noise > 0.0:
            return
        m *= 2
    raise ValueError(f"the normal load N(t) comes within rounding of zero (N_mean={n_mean!r}, "
                     f"normal_harmonics={normal!r}): it must stay positive")


def check_loading(params: Any, values: Mapping[str, float], derived: dict[str, Any]) -> None:
    """Validate and normalise the loading fields of ``params`` (a ``DiskParams`` under
    construction, its scalar fields checked into ``values``) in place, and record the
    resolved normal load and the friction limits in ``derived``."""
    om = values["omega"]
    f_mean = finite_real("F_mean", params.F_mean)
    harm = harmonic_terms("harmonics", params.harmonics, om)
    normal = harmonic_terms("normal_harmonics", params.normal_harmonics, om)
    if any(j == 1 for j, _, _ in harm) and values["F"] != 0.0:
        raise ValueError(f"harmonics has a j=1 term and F={values['F']!r}: the j=1 "
                         "harmonic takes the place of F, so set F=0")
    if (harm or normal) and om == 0.0:
        raise ValueError("harmonics and normal_harmonics need omega > 0, got omega=0.0")
    m, g = values["m"], values["g"]
    if params.N_mean is None:
        n_mean = m * g
    else:
        n_mean = finite_real("N_mean", params.N_mean)
        if n_mean <= 0.0:
            raise ValueError(f"N_mean must be > 0, got {n_mean!r}")
    check_positive_load(n_mean, normal)
    for name, val in (("F_mean", f_mean), ("harmonics", harm), ("normal_harmonics", normal)):
        object.__setattr__(params, name, val)
    if params.N_mean is not None:
        object.__setattr__(params, "N_mean", n_mean)
    mu_s, mu_k = values["mu_s"], values["mu_k"]
    if params.N_mean is None:                 # as always computed: bit for bit
        derived["static_limit"] = mu_s * m * g
        derived["kinetic_force"] = mu_k * m * g
    else:
        derived["static_limit"] = checked_scale("mu_s N_mean", mu_s * n_mean,
                                                 {"mu_s": mu_s, "N_mean": n_mean},
                                                 nonzero=mu_s > 0.0)
        derived["kinetic_force"] = checked_scale("mu_k N_mean", mu_k * n_mean,
                                                  {"mu_k": mu_k, "N_mean": n_mean},
                                                  nonzero=mu_k > 0.0)
    derived["N_mean"] = n_mean

