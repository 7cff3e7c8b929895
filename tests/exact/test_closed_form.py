"""The per-regime closed forms: ODE, initial values, every damping case, resonance, bounds."""

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rollslip_analytic import ClosedForm, DiskParams, Regime
from rollslip_analytic.exact.closed_form import RESONANCE_SWITCH
from rollslip_analytic.model.regimes import linear_coefficients
from rollslip_analytic.model.switching import EPS

THESIS = DiskParams.thesis(omega=0.815, mu_s=0.01)
Y0 = (1.013, 0.021, 0.3, 0.017)


def mp_reference(co, t_s, y0, v0, sig, dps=60):
    """Textbook solution of y'' + p y' + q y = A sin(w t) + C at high precision:
    particular A Im(e^{i w t}/Z) + C/q plus c1 e^{r1 s} + c2 e^{r2 s}.  Valid for
    distinct roots and Z != 0; 60 digits absorb the cancellation near either."""
    with mp.workdps(dps):
        p, q, A, C, w = (mp.mpf(v) for v in (co.p, co.q, co.A, co.C, co.omega))
        ts, y0, v0 = mp.mpf(t_s), mp.mpf(y0), mp.mpf(v0)
        Z = q - w * w + 1j * p * w
        disc = mp.sqrt(mp.mpc(p * p - 4 * q))
        r1, r2 = (-p + disc) / 2, (-p - disc) / 2

        def part(t):
            e = mp.expjpi(w * t / mp.pi)
            return (A * e / Z).imag + C / q, (A * 1j * w * e / Z).imag

        yp0, vp0 = part(ts)
        h0, h1 = y0 - yp0, v0 - vp0
        c2 = (h1 - r1 * h0) / (r2 - r1)
        c1 = h0 - c2
        out = []
        for s in sig:
            s = mp.mpf(s)
            yp, vp = part(ts + s)
            y = yp + (c1 * mp.exp(r1 * s) + c2 * mp.exp(r2 * s)).real
            v = vp + (c1 * r1 * mp.exp(r1 * s) + c2 * r2 * mp.exp(r2 * s)).real
            out.append((float(y), float(v)))
        return np.array(out).T


def cases():
    p = THESIS
    yield "thesis roll", p, Regime.ROLL
    yield "thesis slip+", p, Regime.SLIP_POS
    yield "thesis slip-", p, Regime.SLIP_NEG
    # rolling critical damping is c = 2 sqrt(k m_eff); slip critical is 2 sqrt(k m)
    crit_roll = 2 * math.sqrt(p.k * p.m_eff)
    yield "near-critical roll (1e-8 above)", p.replace(c=crit_roll * (1 + 1e-8)), Regime.ROLL
    yield "near-critical roll (1e-8 below)", p.replace(c=crit_roll * (1 - 1e-8)), Regime.ROLL
    yield "overdamped slip", p.replace(c=7.0), Regime.SLIP_POS
    yield "overdamped roll", p.replace(c=50.0), Regime.ROLL
    yield "near resonance slip (c=0, 1e-8 detuned)", p.replace(c=0.0, omega=1 + 1e-8), Regime.SLIP_NEG
    yield "near resonance roll (c=1e-9, 1e-8 detuned)", \
        p.replace(c=1e-9, omega=math.sqrt(2 / 3) * (1 - 1e-8)), Regime.ROLL
    yield "light damping exactly tuned slip", p.replace(c=1e-8, omega=1.0), Regime.SLIP_POS
    yield "static (omega=0)", p.replace(omega=0.0), Regime.SLIP_POS


def guarantee_ulps(co):
    """The documented accuracy of the closed forms (rollslip_analytic.exact.closed_form):
    ``64 max(1, min(1/rho, 1/RESONANCE_SWITCH))`` ulps of the state scale, at most 1e3,
    with ``rho = |Z| / max(q, omega^2)``."""
    rho = abs(complex(co.q - co.omega ** 2, co.p * co.omega)) / max(co.q, co.omega ** 2)
    amp = 1.0 / RESONANCE_SWITCH if rho == 0 else max(1.0, min(1.0 / rho, 1.0 / RESONANCE_SWITCH))
    return min(1e3, 64.0 * amp)


@pytest.mark.parametrize("name,params,regime", list(cases()), ids=[c[0] for c in cases()])
def test_matches_high_precision_reference(name, params, regime):
    # the documented guarantee (guarantee_ulps: 64 ulps of the state scale, times the
    # resonance amplification, at most 1e3), within 1e-8 of the critical-damping and
    # resonance boundaries; the reference is the textbook form at 60 digits.  Measured
    # (array and scalar paths): at most 195 ulps (thesis roll, 1/rho = 227: bound 1e3),
    # 37 ulps where the bound is 64 (overdamped roll), 10 ulps next to resonance
    t_s = 123.4
    cf = ClosedForm(params, regime, t_s, Y0)
    co = linear_coefficients(params, regime)
    sig = np.concatenate([[0.0, 1e-6, 0.37, 1.9, 7.3, 25.0, 61.0], np.linspace(0.5, 20.5, 21)])
    sig = (t_s + sig) - t_s        # the local times the absolute times t_s + sig stand for
    ref = mp_reference(co, t_s, Y0[0] - params.L, Y0[1], sig)
    scale_y = max(np.max(np.abs(ref[0])), 1e-300)
    scale_v = max(np.max(np.abs(ref[1])), 1e-300)
    tol = guarantee_ulps(co) * EPS
    for got in (cf(t_s + sig), np.array([cf.state_scalar(s) for s in sig]).T):
        assert np.max(np.abs(got[0] - params.L - ref[0])) <= tol * scale_y
        assert np.max(np.abs(got[1] - ref[1])) <= tol * scale_v


@pytest.mark.parametrize("name,params,regime", list(cases()), ids=[c[0] for c in cases()])
def test_ode_residual_in_integral_form(name, params, regime):
    """y' integrates to y and (A sin + C - p y' - q y) integrates to y': together the
    closed form satisfies its ODE.  Gauss-Legendre with 20 nodes on pieces of at
    most 0.1 s (the fastest time scale here is 1/33 s) is exact to roundoff for
    these smooth integrands.  Tolerance: the closed forms' documented 1e3 ulps of
    the scale (the state's, plus the integrated size of the integrand's terms),
    plus the rounding of the nodes t_s + sigma (half an ulp of t, 7e-15 s at
    t = 70 s) times the integrated derivative of the integrand.  Measured: at most
    0.42 of the tolerance (near critical damping, where the node rounding is 3/4 of it;
    elsewhere below 0.06)."""
    t_s = 50.0
    cf = ClosedForm(params, regime, t_s, Y0)
    co = linear_coefficients(params, regime)
    rng = np.random.default_rng(7)
    nodes, weights = np.polynomial.legendre.leggauss(20)
    for a, b in np.sort(rng.uniform(0, 20, size=(6, 2)), axis=1):
        n = max(1, int(math.ceil((b - a) / 0.1)))
        edges = np.linspace(a, b, n + 1)
        mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
        tt = t_s + (mid[:, None] + half[:, None] * nodes[None, :]).ravel()
        st = cf(tt)
        y, v = st[0] - params.L, st[1]
        acc = co.A * np.sin(co.omega * tt) + co.C - co.p * v - co.q * y
        jerk = co.A * co.omega * np.cos(co.omega * tt) - co.p * acc - co.q * v
        terms = np.abs(co.A * np.sin(co.omega * tt)) + abs(co.C) + np.abs(co.p * v) + np.abs(co.q * y)
        w = (half[:, None] * weights[None, :]).ravel()
        ends = cf(np.array([t_s + a, t_s + b]))       # rows x, x_dot at a and b
        dt = 0.5 * np.spacing(t_s + b)                # rounding of the absolute node times
        scale_y = max(np.max(np.abs(y)), abs(co.C / co.q)) + np.dot(w, np.abs(v))
        scale_v = np.max(np.abs(v)) + np.dot(w, terms)
        tol_y = 1e3 * EPS * scale_y + dt * np.dot(w, np.abs(acc))
        tol_v = 1e3 * EPS * scale_v + dt * np.dot(w, np.abs(jerk))
        assert abs(np.dot(w, v) - (ends[0, 1] - ends[0, 0])) <= tol_y
        assert abs(np.dot(w, acc) - (ends[1, 1] - ends[1, 0])) <= tol_v


def test_initial_values_are_reproduced():
    for _, params, regime in cases():
        cf = ClosedForm(params, regime, 10.0, Y0)
        st = cf.state_scalar(0.0)
        # 8 ulps: the start value is a sum of the parts of the representation, each
        # rounded (measured: x exact, x' and theta' at most 2.2 ulps, thesis roll)
        assert abs(st[0] - Y0[0]) <= 8 * EPS * abs(Y0[0])
        assert abs(st[1] - Y0[1]) <= 8 * EPS * abs(Y0[1])
        assert st[2] == Y0[2]
        if regime is Regime.ROLL:
            assert abs(st[3] - Y0[1] / params.R) <= 8 * EPS * abs(Y0[1] / params.R)
        else:
            assert st[3] == Y0[3]


def test_free_decay_matches_characteristic_roots():
    # F = 0: y = Re(c e^{r t}) with r the roots of r^2 + p r + q (numpy.roots)
    p = THESIS.replace(F=0.0, c=0.4)
    for regime in Regime:
        co = linear_coefficients(p, regime)
        r1, r2 = np.roots([1.0, co.p, co.q])
        y0, v0 = 0.05 - co.C / co.q, -0.02
        c2 = (v0 - r1 * y0) / (r2 - r1)
        c1 = y0 - c2
        t = np.linspace(0, 30, 301)
        exact = (c1 * np.exp(r1 * t) + c2 * np.exp(r2 * t)).real + co.C / co.q
        cf = ClosedForm(p, regime, 0.0, (p.L + 0.05, -0.02, 0.0, 0.0))
        # 64 ulps of the amplitude 0.05 (documented: 64 ulps away from resonance; the
        # reference's own error, |r| t eps with |r| t <= 30, is inside it); measured 14 ulps
        assert np.max(np.abs(cf(t)[0] - p.L - exact)) <= 64 * EPS * 0.05


def test_exact_resonance_secular_growth():
    # c = 0 and omega^2 = q: D = 0; particular part -(A/(2w)) t cos(w t)
    p = THESIS.replace(c=0.0, omega=1.0)                 # slip: q = k/m = 1
    co = linear_coefficients(p, Regime.SLIP_POS)
    w, A, C = co.omega, co.A, co.C
    t = np.linspace(0.0, 200.0, 2001)
    # from y(0) = C/q (= C), y'(0) = 0: y = C + A/(2 w^2) sin(w t) - A/(2 w) t cos(w t)
    exact = C + A / (2 * w * w) * np.sin(w * t) - A / (2 * w) * t * np.cos(w * t)
    cf = ClosedForm(p, Regime.SLIP_POS, 0.0, (p.L + C, 0.0, 0.0, 0.0))
    assert cf.dd
    # 64 ulps of the scale: exactly tuned and undamped, a1 = 0 and phi(a1) = sigma exactly,
    # so the divided-difference form has no cancellation to amplify (the 1e3 ulps of the
    # guarantee are for a1 -> 0 nearby); measured 2.3 ulps
    assert np.max(np.abs(cf(t)[0] - p.L - exact)) <= 64 * EPS * np.max(np.abs(exact))
    # and it keeps growing linearly: amplitude ~ A t / (2 w)
    assert np.max(np.abs(exact[-200:] - C)) > 0.9 * A * 200 / (2 * w)


def test_agrees_with_scipy_every_damping_case():
    # limited by the reference: DOP853 at rtol 1e-13 over 40 s is accurate to ~1e-13 of
    # the scale (measured: at most 1.7e-13); 1e-12 leaves a margin of 6
    for _, params, regime in cases():
        co = linear_coefficients(params, regime)
        t_s = 3.0

        def rhs(t, z):
            return [z[1], co.A * math.sin(co.omega * t) + co.C - co.p * z[1] - co.q * z[0]]
        sol = solve_ivp(rhs, (t_s, t_s + 40), [Y0[0] - params.L, Y0[1]], method="DOP853",
                        rtol=1e-13, atol=1e-16, dense_output=True)
        tt = np.linspace(t_s, t_s + 40, 97)
        ref = sol.sol(tt)
        got = ClosedForm(params, regime, t_s, Y0)(tt)
        assert np.max(np.abs(got[0] - params.L - ref[0])) <= 1e-12 * np.max(np.abs(ref[0]))


def test_forms_agree_across_the_resonance_switch():
    # the two representations of the forced response are the same function: on either
    # side of the switch |Z| = RESONANCE_SWITCH * q the solutions must be continuous
    p = THESIS.replace(c=0.0)
    q = 1.0                                              # slip: k/m
    w_switch = math.sqrt(q / (1 - RESONANCE_SWITCH))     # |Z| = w^2 - q = 1e-3 w^2 there
    a = ClosedForm(p.replace(omega=w_switch * (1 - 1e-12)), Regime.SLIP_POS, 7.0, Y0)
    b = ClosedForm(p.replace(omega=w_switch * (1 + 1e-12)), Regime.SLIP_POS, 7.0, Y0)
    assert a.dd != b.dd
    sig = np.linspace(0, 50, 101)
    t = 7.0 + sig
    refs = []
    for cf in (a, b):
        # each form meets the guarantee at its own frequency (1e3 ulps here, |Z|/q = 1e-3);
        # measured: 4.8 ulps (divided-difference side), 199 ulps (particular+homogeneous)
        co = linear_coefficients(cf.params, Regime.SLIP_POS)
        ref = mp_reference(co, 7.0, Y0[0] - p.L, Y0[1], sig)
        assert np.max(np.abs(cf(t)[0] - p.L - ref[0])) <= 1e3 * EPS * np.max(np.abs(ref[0]))
        refs.append(ref[0])
    # and they are continuous across the switch: they differ by the true change of the
    # motion with the frequency (4.4e-11 of the scale over 50 s) and their two errors
    scale = np.max(np.abs(refs[0]))
    true = np.max(np.abs(refs[0] - refs[1]))
    assert np.max(np.abs(a(t)[0] - b(t)[0])) <= true + 2e3 * EPS * scale


def test_long_horizon_local_time_no_overflow():
    # thesis eqs. 29-48 in absolute time overflow once p t_s / 2 > 709; local time cannot
    p = THESIS.replace(c=3.0)
    cf = ClosedForm(p, Regime.SLIP_POS, 1e5, Y0)
    st = cf(1e5 + np.linspace(0, 1000, 11))
    assert np.all(np.isfinite(st))


@pytest.mark.parametrize("name,params,regime", list(cases()), ids=[c[0] for c in cases()])
def test_derivative_bounds_hold(name, params, regime):
    """probe()'s M2, M3 bound |f''|, |f'''| of the exit function on the window; the
    event guarantee rests on this.  Checked densely, f''' by differencing f''."""
    cf = ClosedForm(params, regime, 17.0, Y0)
    H = 1.7
    for s0 in (0.0, 0.9, 13.0):
        _, _, _, M2, M3 = cf.probe(s0, H)
        ss = np.linspace(s0, s0 + H, 4001)
        d2 = np.array([cf.exit3(s)[2] for s in ss])
        assert np.max(np.abs(d2)) <= M2
        d3 = np.diff(d2) / np.diff(ss)       # mean-value points: each is a value of f'''
        assert np.max(np.abs(d3)) <= M3


def test_reduced_phase_is_exact_to_an_ulp():
    from rollslip_analytic.exact.closed_form import reduced_phase
    rng = np.random.default_rng(7)
    with mp.workdps(60):
        for _ in range(400):
            w = float(10.0 ** rng.uniform(-3, 3))
            t = float(10.0 ** rng.uniform(-3, 9)) * (1 if rng.random() < 0.8 else -1)
            r = reduced_phase(w, t)
            # compare on the circle: the difference must be a multiple of 2 pi plus error
            d = (mp.mpf(r) - mp.mpf(w) * mp.mpf(t)) / (2 * mp.pi)
            err = abs(d - mp.nint(d)) * 2 * mp.pi
            # 4 ulps of the reduced phase (|r| < 2 pi + 1e-15): the first-order
            # correction of the product's rounding leaves only the final additions
            assert err <= 4 * EPS * max(1.0, abs(r)), (w, t, r, float(err))


@pytest.mark.parametrize("periods", [1400, 14000])
def test_long_rolling_segment_is_exact_to_rounding(periods):
    # one rolling segment of 1.06e4 s (and 1.06e5 s) from rest, the thesis case that
    # never slips: without the compensated phase w*sigma the error was 6.9e-14 m
    # (4e-13 at 14000 periods), the rounding of the product; now it must be a few ulps
    # of x (~1.0067 m: ulp 2.2e-16) at the end and at interior times
    from rollslip_analytic import solve
    from rollslip_analytic.check.highprec import HPSegment
    p = DiskParams.thesis(omega=0.83, mu_s=0.01)
    T = periods * p.period
    sol = solve(p, T)
    assert sol.n_segments == 1
    hp = HPSegment(p, Regime.ROLL, 0.0, (p.L, 0.0, 0.0, 0.0))
    ts = np.concatenate([np.linspace(0.0, T, 9)[1:], [T / math.e]])
    Y = sol(ts)
    vs = np.max(np.abs(Y[1]))
    for i, t in enumerate(ts):
        ref = hp.state(float(t))
        assert abs(Y[0, i] - float(ref[0])) <= 4 * 2 * EPS            # 4 ulps of x ~ 1 (ulp 2 EPS)
        # x' is a sum of terms of ~0.075 m/s (transient and forced part beat); a few ulps
        # of each, with numpy's sin/cos (a few ulps), give ~5e-16; 1e-14 of |x'| still
        # fails the uncompensated phase (4.5e-15 at 1400 periods, 2.6e-14 at 14000)
        assert abs(Y[1, i] - float(ref[1])) <= 1e-14 * vs
    y = sol.segments[0].y_end
    assert abs(y[0] - float(hp.state(T)[0])) <= 4 * 2 * EPS


@pytest.mark.parametrize("name,params,regime", list(cases()), ids=[c[0] for c in cases()])
def test_exit_quantity_is_the_model_force(name, params, regime):
    """The exit quantity the scan watches, formed from the closed form's coefficient
    algebra (P_r = (I/R^2) y'' while rolling, s vc carried from its start value in slip),
    is the model's rolling force / contact velocity (model.forces) of the segment's state.
    Tolerance: 64 ulps of the largest term of each formula over the samples (the closed
    form's own error, 64 ulps of the state scale away from resonance, is inside it), plus
    the rounding of the uncompensated phase omega t in model.forces (half an ulp of
    omega t, times F).  Measured: at most 0.18 of it (thesis rolling)."""
    from rollslip_analytic.model.forces import contact_velocity, rolling_force
    t_s = 41.3
    cf = ClosedForm(params, regime, t_s, Y0)
    rows = []
    for sig in (0.0, 0.71, 3.9, 17.2):
        x, xd, _, thd = cf.state_scalar(sig)
        t = t_s + sig
        if regime is Regime.ROLL:
            ref = rolling_force(params, t, x, xd)
            terms = params.one_minus_gamma * (params.F + abs(params.c * xd)
                                              + abs(params.k * (x - params.L)))
            phase = params.one_minus_gamma * params.F * np.spacing(params.omega * t)
        else:
            ref = regime.sign * contact_velocity(params, xd, thd)
            terms, phase = abs(xd) + params.R * abs(thd), 0.0
        rows.append((cf.exit_scalar(sig)[0], ref, terms, phase))
    scale = max(r[2] for r in rows)
    for v, ref, _, phase in rows:
        assert abs(v - ref) <= 64 * EPS * scale + phase, (v, ref)
