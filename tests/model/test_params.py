import math

import pytest

from rollslip_analytic import DiskParams

BASE = dict(m=1.0, R=0.5, k=1.0, c=0.003, L=1.0, F=0.003, omega=0.815, mu_s=0.01, mu_k=0.003)


def test_thesis_values_and_groups():
    p = DiskParams.thesis(omega=0.83, mu_s=0.004)
    assert (p.m, p.R, p.k, p.c, p.L, p.F, p.mu_k, p.g) == (1, 0.5, 1, 0.003, 1, 0.003, 0.003, 9.81)
    assert p.omega == 0.83 and p.mu_s == 0.004
    assert p.I == pytest.approx(0.125, rel=0, abs=0)          # uniform disk m R^2 / 2, exact
    assert p.gamma == pytest.approx(2 / 3, rel=1e-15)          # m R^2 / (I + m R^2)
    assert p.gamma + p.one_minus_gamma == pytest.approx(1.0, rel=1e-15)
    # rolling natural frequency of MODEL.md section 1: sqrt(2/3) = 0.8165 rad/s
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
