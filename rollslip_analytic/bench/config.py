"""What the benchmark runs: its scenarios and its ODE competitors.

A :class:`Scenario` is a parameter set (a thesis case or a stress case) with a
horizon for the full and the small run; a :class:`Config` is one
:func:`~rollslip_analytic.check.numeric.solve_ode` configuration.  The
matrices of competitors are :func:`full_configs` (``rollslip bench --full``),
:func:`small_configs` (the default run) and :func:`mini_configs` (the test
suite's miniature).  The thesis cases are those of ``docs/model.md``, section 8.
"""

from __future__ import annotations

import dataclasses

from ..model.params import DiskParams

__all__ = ["Scenario", "Config", "SCENARIOS", "HEADLINE", "RK45_DEFAULT", "full_configs",
           "small_configs", "mini_configs", "scenario"]


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One benchmark scenario.

    Attributes
    ----------
    name : str
        Short identifier (JSON key).
    label : str
        Human-readable description.
    overrides : dict
        Arguments of :meth:`DiskParams.thesis` (``omega``, ``mu_s`` and any
        field override).
    periods_full, periods_small : float
        Horizon in forcing periods for the full and the small run.
    thesis : bool
        One of the four thesis cases (the issue's speed/accuracy targets apply).
    sensitive : bool
        Final state not reproducible: judged segment by segment and by statistics.
    """

    name: str
    label: str
    overrides: dict
    periods_full: float
    periods_small: float
    thesis: bool = False
    sensitive: bool = False

    def params(self) -> DiskParams:
        """The parameters of the scenario.

        Returns
        -------
        DiskParams
            ``DiskParams.thesis(**overrides)``.
        """
        return DiskParams.thesis(**self.overrides)


#: Every scenario, in report order: the four thesis cases, then three stress cases.
SCENARIOS = (
    Scenario("thesis_w0.83_mu0.01", "thesis omega=0.83, mu_s=0.01 (pure rolling)",
             dict(omega=0.83, mu_s=0.01), 1400, 100, thesis=True),
    # sensitive too: its roll-slip transient amplifies perturbations about 5x per slip (the
    # slip onsets near t = 520 s are nearly tangent), so the regime sequence after that is
    # decided by rounding; the final state, after 1300 periods of damped rolling, is not
    Scenario("thesis_w0.83_mu0.004", "thesis omega=0.83, mu_s=0.004 (roll-slip transient, "
             "sensitive, then rolling)", dict(omega=0.83, mu_s=0.004), 1400, 100, thesis=True,
             sensitive=True),
    Scenario("thesis_w0.815_mu0.004", "thesis omega=0.815, mu_s=0.004 (periodic roll-slip)",
             dict(omega=0.815, mu_s=0.004), 1400, 100, thesis=True),
    Scenario("thesis_w0.815_mu0.01", "thesis omega=0.815, mu_s=0.01 (irregular roll-slip, "
             "sensitive)", dict(omega=0.815, mu_s=0.01), 1400, 100, thesis=True,
             sensitive=True),
    Scenario("overdamped_c3", "overdamped c=3 (both regimes), F=1, omega=0.815, mu_s=0.01",
             dict(omega=0.815, mu_s=0.01, c=3.0, F=1.0), 400, 50),
    Scenario("undamped_c0", "undamped c=0, omega=0.815, mu_s=0.004",
             dict(omega=0.815, mu_s=0.004, c=0.0), 400, 50),
    Scenario("strong_F0.15", "strong forcing F=0.15 (50x), omega=0.815, mu_s=0.01: "
             "slip reversals", dict(omega=0.815, mu_s=0.01, F=0.15), 400, 50),
)


def scenario(name: str) -> Scenario:
    """The scenario called ``name``.

    Parameters
    ----------
    name : str
        One of the names in :data:`SCENARIOS`.

    Returns
    -------
    Scenario

    Raises
    ------
    ValueError
        If no scenario has that name (the message lists the known ones).
    """
    for sc in SCENARIOS:
        if sc.name == name:
            return sc
    raise ValueError(f"unknown scenario {name!r}; known: {[s.name for s in SCENARIOS]}")


@dataclasses.dataclass(frozen=True)
class Config:
    """One ODE competitor (arguments of :func:`~rollslip_analytic.check.numeric.solve_ode`).

    Attributes
    ----------
    family : str
        Curve of the work-precision plot: ``"RK45"``, ``"DOP853"``, ``"LSODA"``,
        ``"Radau"``, ``"RK45 default"`` or ``"naive"``.
    method : str
        ``solve_ivp`` method.
    rtol : float
        Relative tolerance.
    atol : float or None
        Absolute tolerance; ``None``: :func:`~rollslip_analytic.check.numeric.default_atol`.
    detect_grazing : bool
        ``False`` is the naive loop (step-end sign changes only).
    """

    family: str
    method: str
    rtol: float
    atol: float | None = None
    detect_grazing: bool = True

    @property
    def name(self) -> str:
        """Label of the configuration in tables, e.g. ``"DOP853 1e-10"`` or
        ``"naive RK45 default"``."""
        tol = "default" if self.atol is not None else f"{self.rtol:.0e}"
        return ("naive " if not self.detect_grazing else "") + f"{self.method} {tol}"

    def solver_options(self) -> dict:
        """The keyword arguments of the numerical solver for this configuration.

        Returns
        -------
        dict
            ``method``, ``rtol``, ``atol`` and ``detect_grazing``, as taken by
            :func:`~rollslip_analytic.check.numeric.solve_ode` and
            :func:`~rollslip_analytic.check.numeric.integrate_segment`.
        """
        return {"method": self.method, "rtol": self.rtol, "atol": self.atol,
                "detect_grazing": self.detect_grazing}

    @property
    def is_headline(self) -> bool:
        """The configuration the issue's targets compare against (DOP853, rtol 1e-10)."""
        return self.method == "DOP853" and self.rtol == 1e-10 and self.detect_grazing \
            and self.atol is None

    def to_dict(self) -> dict:
        """The configuration as a JSON-ready dict.

        Returns
        -------
        dict
            ``name``, ``family``, ``method``, ``rtol``, ``atol``,
            ``detect_grazing`` and ``headline`` (:attr:`is_headline`).
        """
        return {"name": self.name, "family": self.family, "method": self.method,
                "rtol": self.rtol, "atol": self.atol, "detect_grazing": self.detect_grazing,
                "headline": self.is_headline}


#: RK45 at scipy's default tolerances (rtol 1e-3, atol 1e-6).
RK45_DEFAULT = Config("RK45 default", "RK45", 1e-3, 1e-6)
#: The configuration the issue's targets compare against.
HEADLINE = Config("DOP853", "DOP853", 1e-10)


def full_configs() -> list[Config]:
    """The issue's full matrix of ODE competitors.

    RK45 at scipy's default tolerances; RK45 and DOP853 at every decade of
    rtol from 1e-4 to 1e-12; LSODA at 1e-6 and 1e-9; Radau at 1e-6 and 1e-8;
    the naive loop with RK45 at default tolerances and DOP853 at 1e-6 and 1e-10.
    All with grazing detection except the naive ones.

    Returns
    -------
    list of Config
    """
    rtols = [10.0 ** -e for e in range(4, 13)]
    cfgs = [RK45_DEFAULT]
    cfgs += [Config("RK45", "RK45", r) for r in rtols]
    cfgs += [Config("DOP853", "DOP853", r) for r in rtols]
    cfgs += [Config("LSODA", "LSODA", r) for r in (1e-6, 1e-9)]
    cfgs += [Config("Radau", "Radau", r) for r in (1e-6, 1e-8)]
    cfgs += [Config("naive", "RK45", 1e-3, 1e-6, False),
             Config("naive", "DOP853", 1e-6, None, False),
             Config("naive", "DOP853", 1e-10, None, False)]
    return cfgs


def small_configs() -> list[Config]:
    """The subset of :func:`full_configs` used by the default (small) run.

    Returns
    -------
    list of Config
    """
    cfgs = [RK45_DEFAULT]
    cfgs += [Config("RK45", "RK45", r) for r in (1e-6, 1e-8)]
    cfgs += [Config("DOP853", "DOP853", r) for r in (1e-6, 1e-8, 1e-10, 1e-12)]
    cfgs += [Config("LSODA", "LSODA", 1e-6), Config("Radau", "Radau", 1e-6)]
    cfgs += [Config("naive", "RK45", 1e-3, 1e-6, False),
             Config("naive", "DOP853", 1e-10, None, False)]
    return cfgs


def mini_configs() -> list[Config]:
    """The three competitors of the miniature run (the test suite's smoke test).

    Returns
    -------
    list of Config
        DOP853 at rtol 1e-8 and 1e-10 (the headline) and the naive DOP853 loop at 1e-6.
    """
    return [Config("DOP853", "DOP853", 1e-8), HEADLINE,
            Config("naive", "DOP853", 1e-6, None, False)]
