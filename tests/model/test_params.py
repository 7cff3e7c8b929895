import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rollslip_analytic import DiskParams
from rollslip_analytic.model.inputs import default_max_segments
from rollslip_analytic.model.params import LOAD_FIELDS, PARAM_FIELDS, finite_real
from rollslip_analytic.model.regimes import Regime, linear_coefficients

BASE = dict(m=1.0, R=0.5, k=1.0, c=0.003, L=1.0, F=0.003, omega=0.815, mu_s=0.01, mu_k=0.003)


def test_thesis_values_and_groups():
    p = DiskParams.thesis(omega=0.83, mu_s=0.004)
    assert (p.m, p.R, p.k, p.c, p.L, p.F, p.mu_k, p.g) == (1, 0.5, 1, 0.003, 1, 0.003, 0.003, 9.81)
    assert p.omega == 0.83 and p.mu_s == 0.004
    assert p.I == pytest.approx(0.125, rel=0, abs=0)          # uniform disk m R^2 / 2, exact
    assert p.gamma == pytest.approx(2 / 3, rel=1e-15)          # m R^2 / (I + m R^2)
    assert p.gamma + p.one_minus_gamma == pytest.approx(1.0, rel=1e-15)
    # rolling natural frequency (docs/model.md section 1): sqrt(2/3) = 0.8165 rad/s
    assert p.w_roll == pytest.approx(math.sqrt(2 / 3), rel=1e-15)
    assert p.m_eff == pytest.approx(1.5, rel=1e-15)
    g = p.nondimensional()
    assert g["alpha"] == pytest.approx(9.81, rel=1e-15)      # m g / (k L)
    assert g["beta"] == pytest.approx(1 * 9.81 * 0.5 / 0.125, rel=1e-15)
    assert g["a"] == pytest.approx(0.003, rel=1e-15)
    assert g["d"] == pytest.approx(0.002, rel=1e-14)
    assert g["l"] == 2.0 and g["f_m"] == pytest.approx(0.003) and g["w_f"] == pytest.approx(0.83)
    assert p.static_limit == pytest.approx(0.004 * 9.81, rel=1e-15)
    assert p.period == pytest.approx(2 * math.pi / 0.83, rel=1e-15)


def test_keyword_only_and_frozen():
    with pytest.raises(TypeError):
        DiskParams(1.0, 0.5, 1.0, 0.003, 1.0, 0.003, 0.8, 0.01, 0.003)   # positional
    p = DiskParams(**BASE)
    with pytest.raises(Exception):
        p.m = 2.0
    assert p == DiskParams(**BASE) and hash(p) == hash(DiskParams(**BASE))


@pytest.mark.parametrize("field,value", [
    ("m", 0.0), ("m", -1.0), ("R", 0.0), ("k", -2.0), ("L", 0.0), ("I", 0.0), ("I", -1.0),
    ("g", 0.0), ("c", -1e-9), ("omega", -0.1), ("mu_k", -0.001),
    ("m", math.nan), ("c", math.inf), ("F", math.nan), ("omega", -math.inf), ("mu_s", math.nan),
    ("k", "stiff"), ("F", None), ("m", True),
    # strings that float() would accept were numbers before this check
    ("m", "1.0"), ("R", "0.5"), ("omega", " 0.8 "), ("mu_s", "1e-2"), ("I", "0.125"),
    ("g", b"9.81"),
    ("c", 0.003 + 0j), ("F", np.complex128(1.0)), ("L", np.bool_(True)), ("k", [1.0]),
    ("k", np.array([1.0])), ("m", 10 ** 400),
])
def test_bad_values_name_the_field(field, value):
    kwargs = dict(BASE, **{field: value})
    with pytest.raises(ValueError, match=field):
        DiskParams(**kwargs)


def test_mu_s_below_mu_k_is_ill_posed():
    with pytest.raises(ValueError, match="mu_s.*mu_k.*ill-posed"):
        DiskParams(**dict(BASE, mu_s=0.002, mu_k=0.003))


def test_edge_values_allowed():
    DiskParams(**dict(BASE, mu_s=0.003, mu_k=0.003))   # mu_s == mu_k is allowed
    DiskParams(**dict(BASE, c=0.0, F=0.0, omega=0.0, mu_k=0.0, mu_s=0.0))
    DiskParams(**dict(BASE, F=-0.5))                   # negative forcing: the mirror case
    assert DiskParams(**dict(BASE, I=0.3)).I == 0.3


def test_replace_and_dict_round_trip():
    p = DiskParams.thesis()
    q = p.replace(omega=0.9)
    assert q.omega == 0.9 and q.mu_s == p.mu_s and p.omega == 0.815
    assert DiskParams.from_dict(p.to_dict()) == p
    with pytest.raises(ValueError, match="mu_s"):
        p.replace(mu_s=0.0)


def test_param_fields_is_the_field_list():
    p = DiskParams.thesis()
    assert PARAM_FIELDS == tuple(p.to_dict())      # unset loading fields are left out
    assert set(PARAM_FIELDS) | set(LOAD_FIELDS) == {
        f for f in p.__dataclass_fields__ if not f.startswith("_")}


def test_finite_real_accepts_real_numbers_only():
    for value in (1, 1.5, np.int8(3), np.uint64(7), np.float32(0.25), np.float64(2.0),
                  Fraction(1, 8), np.array(4.0), np.array(5)):
        out = finite_real("x", value)
        assert type(out) is float and out == float(value)
    for value in ("1.0", b"1", None, True, np.bool_(False), 1j, [1.0], np.array([1.0]),
                  np.array("1.0"), object()):
        with pytest.raises(ValueError, match="x must be a real number"):
            finite_real("x", value)


# Each example of the brief, and a few more: a derived scale that overflows, underflows
# to 0 or is NaN is refused in DiskParams with the parameters and the scale named
# (before: ZeroDivisionError / OverflowError, or silent inf).
@pytest.mark.parametrize("changes,message", [
    (dict(m=5e-324), r"m=5e-324, R=0.5: m R\^2 underflows"),        # was ZeroDivisionError
    (dict(R=1e308), r"R=1e\+308, m=1.0: m R\^2 overflows float64 \(inf\)"),  # was OverflowError
    (dict(R=1e200, m=1e-300), r"R\^2 overflows"),                     # m R^2 fine, R**2 not
    (dict(omega=1e308), r"omega=1e\+308: omega\^2 overflows"),
    (dict(omega=1e-170), r"omega\^2 underflows"),
    (dict(m=1e-300, k=1e10), r"w_n\^2 = k / m overflows"),
    (dict(k=1e-300, m=1e30), r"w_n\^2 = k / m underflows"),
    (dict(I=1e-320), r"mu_k m g R / I overflows"),
    (dict(I=1e300, m=1e-20, R=1e-5), r"gamma = m R\^2 / \(I \+ m R\^2\) underflows"),
    (dict(I=1e300, m=1e300, R=1e-10), r"I / R\^2 overflows"),
    (dict(c=1e200), r"\(c / 2 m\)\^2 overflows"),
    (dict(F=1e308, omega=10.0), r"F omega overflows"),
    (dict(F=1e300, k=1e-10), r"F / k overflows"),
    (dict(mu_s=1e308, mu_k=0.0), r"mu_s m g overflows"),
    (dict(mu_s=1e-320, mu_k=0.0, m=1e-10), r"static limit mu_s m g underflows"),
    (dict(k=1e200, L=1e200), r"k L overflows"),
    (dict(g=1e300, m=1e10), r"m g overflows"),
    (dict(mu_s=1e300, mu_k=0.0, omega=1e-100), r"mu_s g / omega\^2 overflows"),
    (dict(omega=5e-324, F=0.0), r"omega\^2 underflows"),
    (dict(L=1e300, R=1e-10), r"l overflows"),
    (dict(m=1e200, R=1e-150, k=1e-100), r"overflows"),
    (dict(k=1e-200, I=1e-200), r"k=1e-200, I=1e-200: k I underflows"),   # was ZeroDivisionError
    (dict(k=1e-200, m=1e-200, c=0.0), r"k m underflows"),                  # was ZeroDivisionError
])
def test_derived_scales_checked_up_front(changes, message):
    with pytest.raises(ValueError, match=message):
        DiskParams.thesis(**changes)


def _log_uniform(lo: int, hi: int):
    return st.tuples(st.floats(1.0, 9.99), st.integers(lo, hi)).map(
        lambda me: float(f"{me[0]}e{me[1]}"))


@st.composite
def _extreme_params(draw):
    # A few fields (0 to 3) anywhere in the float64 range, subnormals and hypothesis's own
    # float edge cases included; the others moderate, so that many examples construct.
    extreme = st.one_of(_log_uniform(-325, 308),
                        st.floats(min_value=0.0, allow_nan=False, allow_infinity=False))
    moderate = _log_uniform(-20, 20)
    names = ("m", "R", "k", "c", "L", "omega", "g", "F", "mu_k", "I")
    wild = draw(st.sets(st.sampled_from(names), max_size=3))
    kw = {name: draw(extreme if name in wild else moderate) for name in names}
    kw["F"] *= draw(st.sampled_from([1.0, -1.0, 0.0]))
    kw["mu_k"] *= draw(st.sampled_from([1.0, 0.0]))
    kw["mu_s"] = kw["mu_k"] * draw(st.sampled_from([1.0, 1.5, 10.0]))
    if draw(st.booleans()):
        kw["I"] = None
    return kw


# Pure float arithmetic (the cost is hypothesis's own, ~10 ms an example on a loaded
# machine): 300 derandomized examples reach the float64 edges in every field, and about
# two thirds of them construct, so both outcomes are exercised.
@settings(max_examples=300)
@given(_extreme_params(), st.sampled_from([1.0, 1e3, 1e30, 1e300]))
def test_extreme_exponents_either_succeed_cleanly_or_raise_value_error(kw, span):
    try:
        p = DiskParams(**kw)
    except ValueError:
        return
    assert all(math.isfinite(getattr(p, f)) for f in PARAM_FIELDS)
    assert 0.0 < p.gamma <= 1.0 and 0.0 < p.one_minus_gamma <= 1.0
    for name in ("I", "m_eff", "w_n", "w_roll", "alpha", "beta", "l", "period"):
        assert getattr(p, name) > 0.0, name
    assert p.period == math.inf if p.omega == 0.0 else math.isfinite(p.period)
    for name in ("static_limit", "kinetic_force", "a", "d"):
        value = getattr(p, name)
        assert math.isfinite(value) and value >= 0.0, name
    assert all(math.isfinite(v) for v in p.nondimensional().values())
    assert p.static_limit > 0.0 or p.mu_s == 0.0
    for regime in Regime:
        co = linear_coefficients(p, regime)
        assert all(math.isfinite(v) for v in co) and co.q > 0.0
    try:
        n = default_max_segments(p, span)
    except ValueError as exc:
        assert "max_segments" in str(exc)
    else:
        assert isinstance(n, int) and n >= 10_000
