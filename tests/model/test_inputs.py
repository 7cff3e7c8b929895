"""model.inputs: the one argument contract of both solvers (strings, bools, overflow)."""

import math
import sys
from fractions import Fraction

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.model.inputs import (check_max_segments, check_state, check_time_span,
                                            check_times, default_max_segments)

P = DiskParams.thesis()


@pytest.mark.parametrize("t0,t_end,name", [
    (0.0, "3", "t_end"), ("0", 3.0, "t0"), (0.0, b"3", "t_end"), (None, 3.0, "t0"),
    (0.0, True, "t_end"), (np.bool_(False), 3.0, "t0"), (0.0, 3 + 0j, "t_end"),
    (0.0, [3.0], "t_end"), (0.0, np.array(["3"]), "t_end"), (0.0, math.nan, "t_end"),
    (0.0, math.inf, "t_end"), (0.0, 10 ** 400, "t_end"),
])
def test_time_span_refuses_non_reals(t0, t_end, name):
    with pytest.raises(ValueError, match=name):
        check_time_span(t0, t_end)


def test_time_span_accepts_reals_and_checks_the_length():
    assert check_time_span(0, 3) == (0.0, 3.0)
    assert check_time_span(np.int32(1), np.float32(2.5)) == (1.0, 2.5)
    assert check_time_span(Fraction(1, 4), np.array(2.0)) == (0.25, 2.0)
    with pytest.raises(ValueError, match="greater"):
        check_time_span(1.0, 1.0)
    # both ends finite but the span is not: before, default_max_segments raised OverflowError
    with pytest.raises(ValueError, match="t_end - t0 overflows"):
        check_time_span(-1e308, 1e308)


@pytest.mark.parametrize("y0,why", [
    ([True, False, False, False], r"y0\[0\].*bool"),
    ((1.0, 0.0, np.bool_(True), 0.0), r"y0\[2\].*bool"),
    (["1.0", 0, 0, 0], r"y0\[0\].*str"),
    ([1.0, None, 0, 0], r"y0\[1\].*NoneType"),
    ([1.0, 0j, 0, 0], r"y0\[1\].*complex"),
    (np.array([1, 0, 0, 0], dtype=object), "dtype object"),
    (np.array([1 + 0j, 0, 0, 0]), "dtype complex128"),
    (np.array([True, False, False, False]), "dtype bool"),
    (np.array(["1", "0", "0", "0"]), "dtype <U1"),
    ("1000", "a str"),
    ({"x": 1.0}, "a dict"),
    (1.0, "not a sequence"),
    ([1.0, 0.0, 0.0], "3 elements"),
    (np.zeros((2, 2)), "shape"),
    ([1.0, [0.0], 0.0, 0.0], r"y0\[1\].*list"),
    ([1.0, math.nan, 0.0, 0.0], r"y0\[1\] must be finite"),
    ([1.0, 10 ** 400, 0.0, 0.0], r"y0\[1\].*overflows"),
])
def test_state_refuses_non_reals(y0, why):
    with pytest.raises(ValueError, match="y0 must be four finite real numbers") as info:
        check_state(P, y0)
    assert info.match(why)


def test_state_accepts_real_sequences_and_arrays():
    assert check_state(P, None) == (P.L, 0.0, 0.0, 0.0)
    for y0 in ([1, 0, 0, 0], (1.0, 0.0, 0.0, 0.0), np.array([1, 0, 0, 0]),
               np.array([1.0, 0.0, 0.0, 0.0], dtype=np.float32), (np.int64(1), 0.0, Fraction(0), 0),
               (v for v in (1.0, 0.0, 0.0, 0.0))):
        out = check_state(P, y0)
        assert out == (1.0, 0.0, 0.0, 0.0) and all(type(v) is float for v in out)


def test_solve_follows_the_contract():
    # before: "1.0" and True passed float(); now the solver refuses them up front
    with pytest.raises(ValueError, match="t_end must be a real number"):
        solve(P, "3")
    with pytest.raises(ValueError, match="t0 must be a real number"):
        solve(P, 3.0, t0="0")
    with pytest.raises(ValueError, match=r"y0\[0\]"):
        solve(P, 3.0, y0=[True, False, False, False])


def test_default_max_segments_never_overflows():
    assert default_max_segments(P, 100.0) == int(10_000 + 100 * 100.0 / (2 * math.pi))
    # t_end = 1e308: 100 * periods overflows to inf (before: OverflowError from int(inf))
    with pytest.raises(ValueError, match="not representable as a segment count.*pass max_segments"):
        default_max_segments(P, 1e308)
    with pytest.raises(ValueError, match="max_segments"):
        solve(P, 1e308)
    # finite but beyond any list of segments: 1e200 s at omega = 1e150 rad/s
    fast = DiskParams.thesis(omega=1e150)
    with pytest.raises(ValueError, match="sys.maxsize"):
        default_max_segments(fast, 1e200)
    # just below the limit an int comes back
    span = (sys.maxsize / 2 - 10_000) / 100 * 2 * math.pi / P.w_n
    assert 0 < default_max_segments(P, span) <= sys.maxsize


def test_max_segments_check():
    assert check_max_segments(np.int64(5)) == 5
    for bad in (0, True, 2.0, "10", None):
        with pytest.raises(ValueError, match="max_segments"):
            check_max_segments(bad)


@pytest.mark.parametrize("t", [3, 3.0, np.int64(3), np.float32(3.0), [1, 2.5], ((1.0,), (2,)),
                               np.arange(3), np.array([1.5], dtype=np.float16), Fraction(1, 2)])
def test_times_accepts_reals(t):
    out = check_times(t)
    assert out.dtype == np.float64 and out.shape == np.shape(t)
    assert np.array_equal(out, np.asarray(t, dtype=float))


@pytest.mark.parametrize("t,what", [
    ("3", "str"), (None, "NoneType"), (True, "bool"), (np.bool_(True), "bool"), (1j, "complex"),
    ([1.0, True], "bool"), ([1.0, "2"], "str"), ([1.0, None], "NoneType"), ([1.0, 2j], "complex"),
    (np.array([1, 2], dtype=object), "dtype object"), (np.array([True]), "dtype bool"),
    (np.array([1j]), "dtype complex128"), (np.array(["1"]), "dtype <U1"), ({1.0}, "set"),
    (object(), "object"), ([1.0, [2.0, 3.0]], "list"), (10 ** 400, "overflows"),
])
def test_times_refuses_non_reals(t, what):
    with pytest.raises(ValueError, match="^t ") as info:
        check_times(t)
    assert info.match(what)
