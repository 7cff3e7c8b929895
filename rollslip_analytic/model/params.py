"""Physical parameters of the roll-slip disk and their nondimensional groups.

All quantities are SI.  The model is specified in ``shared/MODEL.md``: a disk
of mass ``m``, moment of inertia ``I`` and radius ``R`` rolls (or slips) on a
flat surface; its centre is tied to a wall by a spring ``k`` of unstretched
length ``L`` and a damper ``c`` and is driven by ``F sin(omega t)``.  Friction
is Coulomb with static coefficient ``mu_s`` and kinetic coefficient ``mu_k``.
"""

from __future__ import annotations

import math

import numpy as np
from dataclasses import dataclass, field

__all__ = ["DiskParams", "finite_real"]

_FIELDS = ("m", "R", "k", "c", "L", "F", "omega", "mu_s", "mu_k", "I", "g")


def finite_real(name: str, value) -> float:
    """``value`` as a finite float, or ``ValueError`` naming ``name`` and the value.
    Booleans are refused (``True`` is not a length)."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


@dataclass(frozen=True, kw_only=True)
class DiskParams:
    """Parameters of the forced, spring-tensioned, damped rolling disk.

    Parameters
    ----------
    m, R, k, c, L : float
        Mass [kg], radius [m], spring stiffness [N/m], viscous damping
        [N s/m] and unstretched spring length [m].
    F, omega : float
        Forcing amplitude [N] and angular frequency [rad/s] of
        ``F sin(omega t)``.  ``F`` may be negative or zero.
    mu_s, mu_k : float
        Static and kinetic friction coefficients, ``mu_s >= mu_k >= 0``.
    I : float or None
        Moment of inertia about the axle [kg m^2]; ``None`` means a uniform
        disk, ``m R**2 / 2``.
    g : float
        Gravitational acceleration [m/s^2]; the normal force is ``m g``.

    Raises
    ------
    ValueError
        On construction, naming the field and its value, for non-finite
        numbers, ``m, R, k, L, I, g <= 0``, ``c < 0``, ``omega < 0``,
        ``mu_k < 0`` and ``mu_s < mu_k``.
    """

    m: float
    R: float
    k: float
    c: float
    L: float
    F: float
    omega: float
    mu_s: float
    mu_k: float
    I: float | None = None
    g: float = 9.81
    _derived: dict = field(default=None, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        values = {}
        for name in _FIELDS:
            raw = getattr(self, name)
            if name == "I" and raw is None:
                continue
            values[name] = finite_real(name, raw)
        for name in ("m", "R", "k", "L", "g"):
            if values[name] <= 0.0:
                raise ValueError(f"{name} must be > 0, got {values[name]!r}")
        if "I" in values and values["I"] <= 0.0:
            raise ValueError(f"I must be > 0 (or None for a uniform disk), got {values['I']!r}")
        if values["c"] < 0.0:
            raise ValueError(f"c must be >= 0, got {values['c']!r}")
        if values["omega"] < 0.0:
            raise ValueError(f"omega must be >= 0, got {values['omega']!r}")
        if values["mu_k"] < 0.0:
            raise ValueError(f"mu_k must be >= 0, got {values['mu_k']!r}")
        if values["mu_s"] < values["mu_k"]:
            raise ValueError(
                f"mu_s must be >= mu_k, got mu_s={values['mu_s']!r} < mu_k={values['mu_k']!r}: "
                "the model is ill-posed there (for mu_s*m*g < |P| < mu_k*m*g neither rolling "
                "nor slipping is consistent, so an event loop would chatter forever)"
            )
        if "I" not in values:
            values["I"] = 0.5 * values["m"] * values["R"] ** 2
        for name, val in values.items():
            object.__setattr__(self, name, val)
        m, R, k, c, I = values["m"], values["R"], values["k"], values["c"], values["I"]
        mr2 = m * R * R
        object.__setattr__(
            self,
            "_derived",
            {
                "gamma": mr2 / (I + mr2),
                "one_minus_gamma": I / (I + mr2),
                "m_eff": m + I / (R * R),
            },
        )

    # ------------------------------------------------------------------ constructors
    @classmethod
    def thesis(cls, omega: float = 0.815, mu_s: float = 0.01, **overrides) -> "DiskParams":
        """The thesis parameter set: m=1, c=0.003, k=1, F=0.003, L=1, R=0.5,
        mu_k=0.003, uniform disk, g=9.81.  Any field may be overridden."""
        base = dict(m=1.0, R=0.5, k=1.0, c=0.003, L=1.0, F=0.003, omega=omega,
                    mu_s=mu_s, mu_k=0.003, I=None, g=9.81)
        base.update(overrides)
        return cls(**base)

    def replace(self, **changes) -> "DiskParams":
        """A copy with some fields changed (validated again).  Changing ``m`` or
        ``R`` of a uniform disk keeps ``I`` at its old value unless ``I=None``
        is passed too."""
        current = {name: getattr(self, name) for name in _FIELDS}
        current.update(changes)
        return DiskParams(**current)

    def to_dict(self) -> dict:
        """The eleven fields as a plain dict (``I`` resolved to a number)."""
        return {name: getattr(self, name) for name in _FIELDS}

    @classmethod
    def from_dict(cls, data: dict) -> "DiskParams":
        return cls(**{name: data[name] for name in _FIELDS if name in data})

    # ------------------------------------------------------------------ derived
    @property
    def gamma(self) -> float:
        """``m R^2 / (I + m R^2)``."""
        return self._derived["gamma"]

    @property
    def one_minus_gamma(self) -> float:
        """``I / (I + m R^2)``, computed without cancellation."""
        return self._derived["one_minus_gamma"]

    @property
    def m_eff(self) -> float:
        """Rolling effective mass ``m + I/R^2 = m / gamma``."""
        return self._derived["m_eff"]

    @property
    def w_n(self) -> float:
        """``sqrt(k/m)`` [rad/s], the time scale of the nondimensional form."""
        return math.sqrt(self.k / self.m)

    @property
    def w_roll(self) -> float:
        """Undamped rolling natural frequency ``sqrt(k/m_eff)`` [rad/s]."""
        return math.sqrt(self.k / self.m_eff)

    @property
    def w_f(self) -> float:
        """Nondimensional forcing frequency ``omega / w_n``."""
        return self.omega / self.w_n

    @property
    def f_m(self) -> float:
        """``F / (k L)``."""
        return self.F / (self.k * self.L)

    @property
    def alpha(self) -> float:
        """``m g / (k L)``."""
        return self.m * self.g / (self.k * self.L)

    @property
    def beta(self) -> float:
        """``m^2 g R / (k I)``."""
        return self.m * self.m * self.g * self.R / (self.k * self.I)

    @property
    def a(self) -> float:
        """``c / sqrt(k m)``."""
        return self.c / math.sqrt(self.k * self.m)

    @property
    def d(self) -> float:
        """``gamma a``, the rolling damping group."""
        return self.gamma * self.a

    @property
    def l(self) -> float:  # noqa: E743 - the thesis's name
        """``L / R``."""
        return self.L / self.R

    @property
    def static_limit(self) -> float:
        """``mu_s m g`` [N]: the largest contact force rolling can sustain."""
        return self.mu_s * self.m * self.g

    @property
    def kinetic_force(self) -> float:
        """``mu_k m g`` [N]: the friction force while slipping."""
        return self.mu_k * self.m * self.g

    @property
    def period(self) -> float:
        """Forcing period ``2 pi / omega`` [s] (``inf`` for ``omega = 0``)."""
        return math.inf if self.omega == 0.0 else 2.0 * math.pi / self.omega

    def nondimensional(self) -> dict:
        """All nondimensional groups of MODEL.md section 4 as a dict."""
        return {name: getattr(self, name)
                for name in ("alpha", "beta", "gamma", "a", "d", "l", "f_m", "w_f")}

