"""Exact solution of one regime from a start state, in segment-local time.

Every regime obeys ``y'' + p y' + q y = A sin(omega t) + C`` with ``y = x - L``
(``docs/model.md``, section 5; coefficients in
:mod:`rollslip_analytic.model.regimes`).  With ``sigma = t - t_s`` measured from
the segment start and ``phi = omega t_s``, the solution is written as::

    y(sigma) = C/q + u0 Phi0(sigma) + u1 Phi1(sigma) + A Im(e^{i phi} G(sigma))

* ``Phi0``, ``Phi1`` are the homogeneous solutions with ``(Phi0, Phi0') = (1, 0)``
  and ``(Phi1, Phi1') = (0, 1)`` at ``sigma = 0``:
  ``Phi1 = e^{-p sigma/2} S(sigma)``, ``Phi0 = e^{-p sigma/2} (C(sigma) + p/2 S(sigma))``
  with ``(C, S) = (cos W s, sin(W s)/W)``, ``(1, s)`` or ``(cosh K s, sinh(K s)/K)``
  for the under-, critically and over-damped cases (``W^2 = -K^2 = q - p^2/4``).
  ``sin(W s)/W`` and ``sinh(K s)/K`` are continuous through critical damping,
  and the overdamped products are formed from ``exp((K - p/2) s)`` (computed
  as ``exp(-q s/(K + p/2))``) and ``expm1`` so that nothing overflows and
  nothing cancels.
* ``G`` is the zero-initial-state response to ``e^{i omega sigma}``.  Away from
  resonance it is ``(e^{i omega sigma} - Phi0 - i omega Phi1) / Z`` with
  ``Z = q - omega^2 + i p omega`` (the classical particular-plus-homogeneous
  form of thesis eqs. 29-48).  Near the undamped resonance that form cancels
  catastrophically (terms of size ``1/|Z|`` sum to something small), so when
  ``|Z| < RESONANCE_SWITCH * max(q, omega^2)`` we use the divided-difference
  form ``G = e^{i omega s} (phi(a1) - phi(a2)) / (a2 - a1)`` with
  ``phi(a) = (1 - e^{-a s}) / a`` and ``a1,2 = i omega - r1,2`` (``r`` the
  characteristic roots).  ``phi`` is evaluated through a complex ``expm1``,
  so it stays accurate as ``a1 -> 0``; at exact resonance (``c = 0``,
  ``omega^2 = q``) ``phi(a1) = sigma`` and the secular growth
  ``-(A/2 omega) sigma cos(...)`` comes out of the same formula.

All exponentials have segment-local arguments ``-p sigma / 2 <= 0``, so a
horizon of any length cannot overflow (thesis eqs. 29-48 use
``exp(p tau_s/2) exp(-p tau/2)``, which overflows after ``p tau_s/2 > 709``).

Accuracy (``docs/model.md``, section 5): relative to the size of the state
(the largest ``|x - L|``, resp. ``|x'|``, of the segment), the error of ``x`` and
``x'`` is at most ``64 max(1, min(1/rho, 1/RESONANCE_SWITCH))`` ulps with
``rho = |Z| / max(q, omega^2)``, and never more than ``1e3`` ulps, in every
damping case including within ``1e-8`` of critical damping and of resonance.
Measured against a 60-digit reference (``tests/exact/test_closed_form.py``): at
most 37 ulps where the bound is 64 (overdamped, near-critical), 183 ulps at
``1/rho = 227`` (the thesis rolling case), 10 ulps next to resonance.

Shear harmonics and a varying normal load (``docs/model.md`` sections 1 and 3) add
one sinusoid of ``j omega`` per harmonic to the right-hand side, and in slip an
angular acceleration ``s mu_k (N(t) - N_mean) R / I``: each harmonic gets the same
treatment as the base one (its own ``Z_j``, its own divided-difference form near its
own resonance), in segment-local time, and theta integrates the friction harmonics
twice in closed form (:mod:`rollslip_analytic.exact._harm`,
:mod:`rollslip_analytic.exact.harm_constants`).  The transition matrix of ``(y, y')``
is the homogeneous one whatever the forcing.

The class also provides rigorous upper bounds on ``|y^(k)|`` over an interval
(:meth:`ClosedForm.derivative_bound`), which the event scan uses to *prove*
steps free of crossings.

Implementation: the formulas are compiled once (:mod:`rollslip_analytic.exact._core`
and ``_bounds``: plain float arrays, numba); :class:`ClosedForm` is the
interpreter's view of one segment record.  The compensated phases live in
:mod:`rollslip_analytic.exact.phases`, the per-regime constants in
:mod:`rollslip_analytic.exact.constants` (packed by :mod:`rollslip_analytic.exact.layout`).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..dense import DenseOutput
from ..model.packed import params_vector
from ..model.params import DiskParams
from ..model.regimes import Regime
from . import _bounds, _core, _harm, _harm_bounds
from . import layout as _L
from .constants import RESONANCE_SWITCH, RegimeConstants, regime_constants
from .phases import reduced_phase

__all__ = ["ClosedForm", "RESONANCE_SWITCH", "reduced_phase", "evaluate"]

_CODE = {Regime.ROLL: 0, Regime.SLIP_POS: 1, Regime.SLIP_NEG: 2}
#: The segment-record columns exposed as attributes (name -> column).
_COLUMNS = {"x0": _L.CF_X0, "v0": _L.CF_V0, "theta0": _L.CF_TH0, "thetad0": _L.CF_THD0,
            "vc_start": _L.CF_VC0, "sphi": _L.CF_SPHI, "cphi": _L.CF_CPHI, "y0": _L.CF_Y0,
            "u0": _L.CF_U0, "u1": _L.CF_U1, "al0": _L.CF_AL0, "al1": _L.CF_AL1,
            "Wr": _L.CF_WR, "Wi": _L.CF_WI}


def evaluate(P: np.ndarray, RC: np.ndarray, *args: np.ndarray) -> None:
    """The compiled dense evaluation (``_core.evaluate``'s arguments): the plain kernel
    for the single-harmonic model, :func:`._harm.evaluate_x` with extra harmonics."""
    if RC[0, _L.RC_NH] == 0.0:
        _core.evaluate(P, RC, *args)
    else:
        _harm.evaluate_x(P, RC, *args)


class ClosedForm:
    """The exact motion in one regime from a start state (``docs/model.md``, section 5).

    Parameters
    ----------
    params : DiskParams
    regime : Regime
    t_start : float
        Segment start time [s].
    y_start : sequence of 4 floats
        ``(x, x_dot, theta, theta_dot)`` at ``t_start``.
    vc_start : float, optional
        Contact velocity at the start, for slip regimes.  The default is
        ``x_dot - R theta_dot``.  The solver passes ``0.0`` for a slip that
        starts at a switch, so that the exit function ``s vc`` is exactly zero
        at the start instead of a rounding residue of either sign.

    Notes
    -----
    Calling the object with an array of absolute times returns the state,
    shape ``(4, n)``; :meth:`state_scalar` and :meth:`exit_scalar` are the
    scalar paths of the event scan, :meth:`probe` and :meth:`derivative_bound`
    its rigorous bounds (``docs/model.md``, section 7).  The regime-level
    constants (``p, q, A, C, omega, kind, dd, ...``) are read-only attributes
    (:class:`~rollslip_analytic.exact.constants.RegimeConstants`); so are the
    segment's coefficients (``u0, u1, al0, al1, Wr, Wi, sphi, cphi``).
    """

    __slots__ = ("params", "regime", "t_start", "y_start", "_rc", "_row", "_cf", "_P", "_RC")

    def __init__(self, params: DiskParams, regime: Regime, t_start: float,
                 y_start: Sequence[float] | np.ndarray,
                 vc_start: float | None = None) -> None:
        regime = Regime(regime)
        x0, v0, th0, thd0 = (float(v) for v in y_start)
        self._setup(params, regime, float(t_start), (x0, v0, th0, thd0))
        # (the harmonic closed forms only where there are harmonics: compiled on first use)
        init = _harm.cf_init_x if self._row[_L.RC_NH] != 0.0 else _core.cf_init
        init(self._P, self._RC, _CODE[regime], self.t_start, x0, v0, th0, thd0,
             0.0 if vc_start is None else float(vc_start), vc_start is not None, self._cf)

    def _setup(self, params: DiskParams, regime: Regime, t_start: float,
               y_start: tuple[float, float, float, float]) -> None:
        self.params = params
        self.regime = regime
        self.t_start = t_start
        self.y_start = y_start
        self._rc: RegimeConstants = regime_constants(params, regime)
        self._P = params_vector(params)
        self._RC = _L.regime_table(params)
        self._row = self._RC[_CODE[regime]]
        self._cf = np.empty(_L.N_CF)

    @classmethod
    def _from_record(cls, params: DiskParams, regime: Regime, cf: np.ndarray) -> "ClosedForm":
        """A view of (a copy of) a segment record the kernel filled."""
        self = object.__new__(cls)
        self._setup(params, regime, float(cf[_L.CF_T0]),
                    (float(cf[_L.CF_X0]), float(cf[_L.CF_V0]), float(cf[_L.CF_TH0]),
                     float(cf[_L.CF_THD0])))
        self._cf[:] = cf
        return self

    def __getattr__(self, name: str) -> Any:
        # segment coefficients from the record, regime constants from RegimeConstants
        col = _COLUMNS.get(name)
        if col is not None:
            return float(self._cf[col])
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._rc, name)

    # ------------------------------------------------------------------ evaluation
    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The state at absolute times.

        Parameters
        ----------
        t : array_like
            Absolute times [s].

        Returns
        -------
        numpy.ndarray
            ``(x, x_dot, theta, theta_dot)`` rows, shape ``(4,) + shape(t)``.
        """
        tt = np.asarray(t, dtype=float)
        flat = np.ascontiguousarray(tt.ravel())
        out = np.empty((4, flat.size))
        evaluate(self._P, self._RC, np.array([_CODE[self.regime]], dtype=np.int8),
                       np.array([self.t_start]), np.array([self.y_start]),
                       np.array([[self._cf[_L.CF_VC0]]]), np.zeros(flat.size, dtype=np.int64),
                       flat, out)
        return out.reshape((4,) + tt.shape)

    @property
    def coefficients(self) -> dict[str, Any]:
        """The closed-form coefficients of this segment, for inspection and export
        (names as in ``docs/model.md``, section 5): regime, damping case, ODE
        coefficients, the start phase, the representation used and its coefficients;
        with extra harmonics, ``"harmonics"``: one dict per distinct ``j``
        (:meth:`_harmonic_block`)."""
        rc = self._rc
        d: dict[str, Any] = {
            "regime": self.regime.value, "t_start": self.t_start, "damping": rc.kind,
            "p": rc.p, "q": rc.q, "A": rc.A, "C": rc.C, "omega": rc.omega,
            "phase": math.atan2(self.sphi, self.cphi), "u0": self.u0, "u1": self.u1,
            "theta0": self.theta0, "theta_dot0": self.thetad0, "theta_acc": rc.theta_acc,
            "form": "divided-difference" if rc.dd else "particular+homogeneous",
        }
        if not rc.dd:
            d["particular_W"] = (self.Wr, self.Wi)
            d["homogeneous_alpha"] = (self.al0, self.al1)
        nh = int(self._row[_L.RC_NH])
        if nh:
            d["harmonics"] = tuple(self._harmonic_block(b) for b in range(nh))
        return d

    def _harmonic_block(self, b: int) -> dict[str, Any]:
        """One extra harmonic's coefficients: its number ``j``, the regime's complex
        amplitude ``c_j`` (``y''`` forcing ``Im(c_j e^{i j omega t})``) and response
        ``Z_j``, the form used, and at the segment start the phased amplitudes ``K``
        (``c_j e^{i j omega t0}``), ``X`` (the friction limit's or theta's harmonic) and,
        outside the divided-difference form, the particular coefficient ``W = K / Z_j``."""
        o = _L.N_RC + _L.HB_N * b
        c = _L.CF_HARM + _L.CB_N * b
        row, cf = self._row, self._cf
        nu = float(row[o + _L.HB_NU])
        dd = bool(row[o + _L.HB_DD])
        out: dict[str, Any] = {
            "j": int(row[o + _L.HB_J]),
            "c": complex(row[o + _L.HB_KR], row[o + _L.HB_KI]),
            "Z": complex(self._rc.q - nu * nu, self._rc.p * nu),
            "form": "divided-difference" if dd else "particular+homogeneous",
            "K": complex(cf[c + _L.CB_KR], cf[c + _L.CB_KI]),
            "X": complex(cf[c + _L.CB_XR], cf[c + _L.CB_XI]),
        }
        if not dd:
            out["particular_W"] = complex(cf[c + _L.CB_WR], cf[c + _L.CB_WI])
        return out

    def state_scalar(self, sig: float) -> tuple[float, float, float, float]:
        """The state ``(x, x_dot, theta, theta_dot)`` at one local time
        ``sig = t - t_start`` [s]."""
        state = _harm.state_x if self._row[_L.RC_NH] != 0.0 else _core.state
        return state(self._row, self._cf, float(sig))

    def derivatives_scalar(self, sig: float) -> tuple[float, float, float, float, float]:
        """``y = x - L`` and its first four derivatives at local time ``sig`` [s] (the
        higher ones from the regime's ODE, ``docs/model.md`` section 5)."""
        der = _harm.derivatives_x if self._row[_L.RC_NH] != 0.0 else _core.derivatives
        return der(self._row, self._cf, float(sig))

    def exit_scalar(self, sig: float) -> tuple[float, float]:
        """The regime's exit quantity and its time derivative (``docs/model.md``,
        section 6): rolling ``(P_r, dP_r/dt)`` [N, N/s]; slip ``s``:
        ``(s vc, s dvc/dt)``, positive during the slip."""
        v, v1, _ = self.exit3(sig)
        return v, v1

    def exit3(self, sig: float) -> tuple[float, float, float]:
        """The exit quantity of :meth:`exit_scalar` with its first and second time
        derivatives at local time ``sig`` [s]."""
        exit3 = _harm.exit3_x if self._row[_L.RC_NH] != 0.0 else _core.exit3
        return exit3(self._row, self._cf, float(sig))

    def transition_matrix(self, sig: float) -> np.ndarray:
        """The state-transition matrix of ``(x - L, x')`` over local time ``sig`` [s]:
        ``[[Phi0, Phi1], [Phi0', Phi1']]`` of the regime's homogeneous solutions (exact,
        every damping case; ``docs/model.md``, section 5).  A perturbation
        ``(dx, dx')`` at the start becomes ``M @ (dx, dx')`` at ``t_start + sig``.

        Returns
        -------
        numpy.ndarray
            Shape ``(2, 2)``.
        """
        rc = self._rc
        phi0, phi1, _, _, _, _ = _core.homogeneous(self._row, float(sig), False)
        return np.array([[phi0, phi1], [-rc.q * phi1, phi0 - rc.p * phi1]])

    # ------------------------------------------------------------------ rigorous bounds
    def probe(self, sig: float, H: float) -> tuple[float, float, float, float, float]:
        """``(f, f', f'', M2, M3)``: the exit quantity and its first two time derivatives
        at local time ``sig``, and upper bounds ``M2``, ``M3`` of the second and third
        derivatives' magnitudes on ``[sig, sig + H]`` (``docs/model.md``, section 7).
        With a varying normal load, rolling, ``M2`` and ``M3`` bound the exit functions
        ``+-P_r - mu_s N(t)`` (:meth:`moving_limit` gives the limit's harmonic part)."""
        if self._row[_L.RC_NH] == 0.0:
            return _bounds.probe(self._row, self._cf, float(sig), float(H))
        return _bounds.probe_x(self._row, self._cf, float(sig), float(H))[:5]

    def moving_limit(self, sig: float) -> tuple[float, float, float]:
        """The friction limit's harmonic part ``mu_s N(t) - mu_s N_mean`` [N] and its
        first two time derivatives at local time ``sig`` (rolling; zeros in slip and for
        a constant normal load)."""
        if self._row[_L.RC_NH] == 0.0:
            return 0.0, 0.0, 0.0
        _, _, _, l0, l1, l2 = _harm.exit_level(self._row, self._cf, float(sig))
        return l0, l1, l2

    def derivative_bound(self, k: int, s1: float, s2: float) -> float:
        """A rigorous upper bound of ``|y^(k)(sigma)|`` for local times ``sigma`` in
        ``[s1, s2]`` (``k >= 1``; ``s2`` may be ``inf``), with the safety factor
        :data:`~rollslip_analytic.exact._bounds.BOUND_SAFETY`."""
        return _bounds.derivative_bound(self._row, self._cf, int(k), float(s1), float(s2))

    def exit_second_derivative_bound(self, s1: float, s2: float) -> float:
        """Bound of the exit quantity's second time derivative (magnitude) on ``[s1, s2]``
        (rolling: of ``P_r``; slip: of ``s vc``, with theta's harmonic part)."""
        if self._rc.s == 0:
            return self._rc.I_R2 * self.derivative_bound(4, s1, s2)
        return self.derivative_bound(3, s1, s2) + self._aux_bound(1)

    def exit_third_derivative_bound(self, s1: float, s2: float) -> float:
        """Bound of the exit quantity's third time derivative (magnitude) on ``[s1, s2]``
        (rolling: of ``P_r``; slip: of ``s vc``, with theta's harmonic part)."""
        if self._rc.s == 0:
            return self._rc.I_R2 * self.derivative_bound(5, s1, s2)
        return self.derivative_bound(4, s1, s2) + self._aux_bound(2)

    def _aux_bound(self, k: int) -> float:
        if self._row[_L.RC_NH] == 0.0:
            return 0.0
        return _harm_bounds.aux_bound(self._row, k, True) * _bounds.BOUND_SAFETY

    def rolling_envelope(self) -> tuple[complex, complex, complex] | None:
        """``(a, b, a1)`` with ``P_r(sigma) = Re(e^{i omega sigma} (a + b e^{-a1 sigma}))``
        for an underdamped rolling segment in the particular+homogeneous form, else
        ``None``; ``|a + b e^{-a1 sigma}|`` changes at the beat frequency ``|omega - W|``
        and decays at ``p/2`` (``docs/model.md``, section 7)."""
        if not _bounds.envelope(self._row, self._cf):
            return None
        c = self._cf
        return (complex(c[_L.CF_EAR], c[_L.CF_EAI]), complex(c[_L.CF_EBR], c[_L.CF_EBI]),
                complex(c[_L.CF_EA1R], c[_L.CF_EA1I]))

    def global_exit_bound(self, s1: float) -> float:
        """Bound of ``|P_r|`` (rolling) for all local times ``sigma >= s1``."""
        return _bounds.global_exit_bound(self._row, self._cf, float(s1))


# the closed form is the exact solver's dense output
DenseOutput.register(ClosedForm)
