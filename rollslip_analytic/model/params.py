"""Physical parameters of the roll-slip disk and their nondimensional groups.

All quantities are SI.  The model is the one of ``docs/model.md`` (section 1,
"The system"; section 4, "Nondimensional form"): a disk of mass ``m``, moment
of inertia ``I`` and radius ``R`` rolls (or slips) on a flat surface; its
centre is tied to a wall by a spring ``k`` of unstretched length ``L`` and a
damper ``c`` and is driven by ``F sin(omega t)``.  Friction is Coulomb with
static coefficient ``mu_s`` and kinetic coefficient ``mu_k``.

Construction validates every field (``ValueError`` naming it) and every
derived scale the solvers compute from the fields (``m R^2``, ``m_eff``, the
natural frequencies, the friction limits, the force and displacement scales,
the nondimensional groups): a scale that overflows float64, underflows to
zero where it must be positive, or is not a number is refused up front, with
the parameters involved in the message, so no solver meets an ``inf`` later.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, cast


from . import load_terms as _loading
from .realnum import checked_scale, finite_real, is_real

__all__ = ["DiskParams", "PARAM_FIELDS", "LOAD_FIELDS", "finite_real", "is_real"]

#: The eleven scalar fields of :class:`DiskParams`, in order; the one list of them.
PARAM_FIELDS: tuple[str, ...] = ("m", "R", "k", "c", "L", "F", "omega", "mu_s", "mu_k", "I", "g")

#: The loading fields beyond the single sinusoid (``docs/model.md`` section 1): a mean shear
#: force, further shear harmonics, a mean normal load and its harmonics.  Unset (their
#: defaults), the model is the single-harmonic one with normal force ``m g``.
LOAD_FIELDS: tuple[str, ...] = ("F_mean", "harmonics", "N_mean", "normal_harmonics")


#: The thesis parameter set except the two swept values ``omega`` and ``mu_s``
#: (``docs/model.md`` section 8); :meth:`DiskParams.thesis` is its one user.
_THESIS_BASE: Mapping[str, float | None] = {
    "m": 1.0, "R": 0.5, "k": 1.0, "c": 0.003, "L": 1.0, "F": 0.003, "mu_k": 0.003,
    "I": None, "g": 9.81,
}


@dataclass(frozen=True, kw_only=True)
class DiskParams:
    """Parameters of the forced, spring-tensioned, damped rolling disk.

    The system and its conventions are those of ``docs/model.md`` sections 1-3;
    the derived groups are those of section 4.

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
        Gravitational acceleration [m/s^2]; the normal force is ``m g`` unless
        ``N_mean`` or ``normal_harmonics`` say otherwise.
    F_mean : float
        A constant shear force [N] (a preload) added to the forcing; 0 by default.
    harmonics : sequence of (j, A_j, phi_j)
        Further shear harmonics: the forcing is ``F(t) = F_mean + F sin(omega t)
        + sum_j A_j sin(j omega t + phi_j)`` with integers ``j >= 1``, each once
        (``j = 1`` only with ``F = 0``: it then takes the place of ``F``).
        Stored as a tuple sorted by ``j``.  Empty by default.
    N_mean : float or None
        Mean normal load [N]; ``None`` (the default) means ``m g``.
    normal_harmonics : sequence of (j, B_j, psi_j)
        The normal load is ``N(t) = N_mean + sum_j B_j sin(j omega t + psi_j)``;
        it must stay positive over the cycle (proved on construction: at once when
        ``N_mean > sum_j |B_j|``, else on a grid with a slope bound).  Empty by
        default.

    Raises
    ------
    ValueError
        On construction, naming the field and its value, for anything that is
        not a real number (strings, booleans, ``None``, complex), non-finite
        numbers, ``m, R, k, L, I, g <= 0``, ``c < 0``, ``omega < 0``,
        ``mu_k < 0`` and ``mu_s < mu_k``; for harmonics that are not
        ``(j, amplitude, phase)`` triples with integer ``j >= 1`` given once, a
        ``j = 1`` shear harmonic beside a non-zero ``F``, harmonics with
        ``omega = 0``, ``N_mean <= 0`` and a normal load ``N(t)`` that does
        not stay positive; and, naming the parameters involved,
        when a derived scale (``m R^2``, ``m_eff``, ``k/m``, the friction
        limits, ``F/k``, ``mu_s g/omega^2``, a nondimensional group...)
        overflows float64, underflows to zero or is NaN.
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
    F_mean: float = 0.0
    harmonics: tuple[tuple[int, float, float], ...] = ()
    N_mean: float | None = None
    normal_harmonics: tuple[tuple[int, float, float], ...] = ()
    # set in __post_init__ (the class-level default stays None); holds the derived
    # floats and, under "_regime_constants", the cache of rollslip_analytic.exact.constants
    _derived: dict[str, Any] = field(default=cast("dict[str, Any]", None), init=False,
                                       repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        values: dict[str, float] = {}
        for name in PARAM_FIELDS:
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
        derived = self._derived_scales(values)
        for name, val in values.items():
            object.__setattr__(self, name, val)
        _loading.check_loading(self, values, derived)
        object.__setattr__(self, "_derived", derived)
        self._check_groups(values)

    @staticmethod
    def _derived_scales(values: dict[str, float]) -> dict[str, float]:
        """Resolve a uniform disk's ``I`` into ``values`` and check every derived scale.

        Each scale is computed with the expression the package uses for it, in an
        order where every divisor has been checked non-zero before, so no
        arithmetic exception can occur; a scale that is not a usable float64
        raises ``ValueError`` (see :func:`_checked_scale`)."""
        v = values

        def chk(label: str, value: float, names: tuple[str, ...], nonzero: bool = True) -> float:
            return checked_scale(label, value, {n: v[n] for n in names}, nonzero)

        m, R, k, c, L, F, om = v["m"], v["R"], v["k"], v["c"], v["L"], v["F"], v["omega"]
        mu_s, mu_k, g = v["mu_s"], v["mu_k"], v["g"]
        mr2 = chk("m R^2", m * R * R, ("m", "R"))
        r2 = chk("R^2", R * R, ("R",))
        if "I" not in v:
            try:
                r2_pow = R ** 2           # the uniform disk's I as it was always computed
            except OverflowError:         # only possible within an ulp of the float64 limit
                r2_pow = math.inf
            chk("R^2", r2_pow, ("R",))
            v["I"] = chk("I = m R^2 / 2", 0.5 * m * r2_pow, ("m", "R"))
        I = v["I"]
        total = chk("I + m R^2", I + mr2, ("I", "m", "R"))
        gamma = chk("gamma = m R^2 / (I + m R^2)", mr2 / total, ("m", "R", "I"))
        one_minus_gamma = chk("1 - gamma = I / (I + m R^2)", I / total, ("I", "m", "R"))
        chk("I / R^2", I / r2, ("I", "R"))
        m_eff = chk("m_eff = m + I / R^2", m + I / (R * R), ("m", "I", "R"))
        # natural frequencies and damping rates of the two linear regimes (section 5)
        chk("w_n^2 = k / m", k / m, ("k", "m"))
        chk("w_roll^2 = k / m_eff", k / m_eff, ("k", "m", "I", "R"))
        for tag, mass, who in (("m", m, ("c", "m")), ("m_eff", m_eff, ("c", "m", "I", "R"))):
            rate = chk(f"c / {tag}", c / mass, who, nonzero=c > 0.0)
            chk(f"(c / 2 {tag})^2", (0.5 * rate) * (0.5 * rate), who, nonzero=False)
            chk(f"F / {tag}", F / mass, ("F",) + who[1:], nonzero=F != 0.0)
            if om > 0.0:
                chk(f"(c / {tag}) omega", rate * om, who + ("omega",), nonzero=False)
        # friction limits and the slip accelerations
        chk("m g", m * g, ("m", "g"))
        chk("static limit mu_s m g", mu_s * m * g, ("mu_s", "m", "g"), nonzero=mu_s > 0.0)
        chk("kinetic force mu_k m g", mu_k * m * g, ("mu_k", "m", "g"), nonzero=mu_k > 0.0)
        chk("mu_k g", mu_k * g, ("mu_k", "g"), nonzero=mu_k > 0.0)
        chk("slip angular acceleration mu_k m g R / I", mu_k * m * g * R / I,
            ("mu_k", "m", "g", "R", "I"), nonzero=False)
        # force and displacement scales
        chk("spring force scale k L", k * L, ("k", "L"))
        chk("displacement scale F / k", F / k, ("F", "k"), nonzero=F != 0.0)
        chk("slip offset mu_k g / (k / m)", mu_k * g / (k / m), ("mu_k", "g", "k", "m"),
            nonzero=False)
        if om > 0.0:
            chk("forcing rate F omega", F * om, ("F", "omega"), nonzero=F != 0.0)
            om2 = chk("omega^2", om * om, ("omega",))
            chk("displacement scale mu_s g / omega^2", mu_s * g / om2, ("mu_s", "g", "omega"),
                nonzero=False)
            chk("period 2 pi / omega", 2.0 * math.pi / om, ("omega",))
        chk("k m", k * m, ("k", "m"))           # divisor of the group a
        chk("k I", k * I, ("k", "I"))           # divisor of the group beta
        return {"gamma": gamma, "one_minus_gamma": one_minus_gamma, "m_eff": m_eff}

    def _check_groups(self, values: Mapping[str, float]) -> None:
        """Check the frequencies and nondimensional groups as the properties compute them."""
        groups: tuple[tuple[str, tuple[str, ...], bool], ...] = (
            ("w_n", ("k", "m"), True), ("w_roll", ("k", "m", "I", "R"), True),
            ("w_f", ("omega", "k", "m"), values["omega"] > 0.0),
            ("f_m", ("F", "k", "L"), values["F"] != 0.0), ("alpha", ("m", "g", "k", "L"), True),
            ("beta", ("m", "g", "R", "k", "I"), True), ("a", ("c", "k", "m"), values["c"] > 0.0),
            ("d", ("m", "R", "I", "c", "k"), values["c"] > 0.0), ("l", ("L", "R"), True),
        )
        for name, who, nonzero in groups:
            checked_scale(name, getattr(self, name), {n: values[n] for n in who}, nonzero)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def thesis(cls, omega: float = 0.815, mu_s: float = 0.01, **overrides: Any) -> "DiskParams":
        """The thesis parameter set (``docs/model.md`` section 8), the one definition of it.

        Parameters
        ----------
        omega : float
            Forcing frequency [rad/s] (the thesis sweeps it; 0.815 by default).
        mu_s : float
            Static friction coefficient (0.01 by default; the thesis's figures
            also use 0.004, 0.006, 0.008 and 10).
        **overrides
            Any other field, replacing its thesis value.

        Returns
        -------
        DiskParams
            ``m=1, R=0.5, k=1, c=0.003, L=1, F=0.003, mu_k=0.003``, a uniform
            disk (``I = m R^2 / 2``) and ``g=9.81``, with ``omega``, ``mu_s``
            and ``overrides`` applied.
        """
        base: dict[str, Any] = dict(_THESIS_BASE, omega=omega, mu_s=mu_s)
        base.update(overrides)
        return cls(**base)

    def replace(self, **changes: Any) -> "DiskParams":
        """A copy with some fields changed (validated again).

        Changing ``m`` or ``R`` of a uniform disk keeps ``I`` at its old value
        unless ``I=None`` is passed too.

        Parameters
        ----------
        **changes
            New values of fields of :data:`PARAM_FIELDS`.

        Returns
        -------
        DiskParams
        """
        current = {name: getattr(self, name) for name in PARAM_FIELDS + LOAD_FIELDS}
        current.update(changes)
        return DiskParams(**current)

    def to_dict(self) -> dict[str, Any]:
        """The fields of :data:`PARAM_FIELDS` as a plain dict (``I`` resolved to a number),
        and those of :data:`LOAD_FIELDS` that are set (harmonics as lists of
        ``[j, amplitude, phase]``), so a single-harmonic model's dict is unchanged."""
        out: dict[str, Any] = {name: getattr(self, name) for name in PARAM_FIELDS}
        if self.F_mean != 0.0:
            out["F_mean"] = self.F_mean
        if self.harmonics:
            out["harmonics"] = [list(t) for t in self.harmonics]
        if self.N_mean is not None:
            out["N_mean"] = self.N_mean
        if self.normal_harmonics:
            out["normal_harmonics"] = [list(t) for t in self.normal_harmonics]
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "DiskParams":
        """The parameters in ``data`` (keys of :data:`PARAM_FIELDS`; others are ignored).

        Parameters
        ----------
        data : mapping
            Field values, e.g. the output of :meth:`to_dict`; missing ``I``,
            ``g`` and loading fields take their defaults.

        Returns
        -------
        DiskParams
        """
        return cls(**{name: data[name] for name in PARAM_FIELDS + LOAD_FIELDS if name in data})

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
        return self.m * self.m * self.g * self.R / (self.k * cast(float, self.I))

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
        """``mu_s N_mean`` [N] (``mu_s m g`` by default): the largest contact force rolling
        can sustain under the mean normal load."""
        return self._derived["static_limit"]

    @property
    def kinetic_force(self) -> float:
        """``mu_k N_mean`` [N] (``mu_k m g`` by default): the friction force while slipping
        under the mean normal load."""
        return self._derived["kinetic_force"]

    @property
    def normal_load(self) -> float:
        """The mean normal load ``N_mean`` [N], resolved (``m g`` when unset)."""
        return self._derived["N_mean"]

    @property
    def single_harmonic(self) -> bool:
        """Whether the loading is the thesis's: ``F sin(omega t)`` alone, constant normal
        load (``F_mean = 0``, no ``harmonics``, no ``normal_harmonics``)."""
        return self.F_mean == 0.0 and not self.harmonics and not self.normal_harmonics

    @property
    def varying_load(self) -> bool:
        """Whether the normal load varies in time (``normal_harmonics`` given)."""
        return bool(self.normal_harmonics)

    @property
    def period(self) -> float:
        """Forcing period ``2 pi / omega`` [s] (``inf`` for ``omega = 0``)."""
        return math.inf if self.omega == 0.0 else 2.0 * math.pi / self.omega

    def nondimensional(self) -> dict[str, float]:
        """All nondimensional groups of ``docs/model.md`` section 4 as a dict."""
        return {name: getattr(self, name)
                for name in ("alpha", "beta", "gamma", "a", "d", "l", "f_m", "w_f")}

