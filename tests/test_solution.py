"""Solution: OdeSolution-like evaluation, the breakpoint rule, derived quantities."""

import json

import numpy as np
import pytest

from rollslip_analytic import DiskParams, Regime, Segment, solve

P = DiskParams.thesis(omega=0.815, mu_s=0.004)
SOL = solve(P, 150 * P.period)


def test_shapes():
    assert SOL(10.0).shape == (4,)
    assert SOL(np.linspace(0, 100, 7)).shape == (4, 7)
    assert SOL(np.zeros((3, 5))).shape == (4, 3, 5)
    assert SOL.contact_velocity(np.linspace(0, 100, 7)).shape == (7,)
    assert np.ndim(SOL.contact_force(3.0)) == 0
    assert isinstance(SOL.regime_at(3.0), Regime)
    assert SOL.regime_at(np.array([3.0, 4.0])).shape == (2,)


def test_vectorised_equals_pointwise_and_unsorted_input():
    rng = np.random.default_rng(3)
    t = rng.uniform(0, SOL.t_end, 500)
    vec = SOL(t)
    for i in (0, 17, 499):
        assert np.array_equal(vec[:, i], SOL(t[i]))
    seg = SOL.segments[SOL.segment_index(t[5])]
    assert np.array_equal(vec[:, 5], seg(t[5]))


def test_breakpoint_rule():
    k = 3
    tb = SOL.segments[k].t_start           # a switch: segment k-1 ends, k starts
    assert SOL.segment_index(tb) == k      # right limit by default
    assert SOL.segment_index(tb, side="left") == k - 1
    left, right = SOL(tb, side="left"), SOL(tb)
    # the state is continuous: both closed forms agree at the switch to roundoff
    assert np.allclose(left, right, rtol=1e-12, atol=1e-14)
    # the contact force jumps there: slip force on one side, rolling force on the other
    s_prev, s_next = SOL.segments[k - 1], SOL.segments[k]
    f_left, f_right = SOL.contact_force(tb, side="left"), SOL.contact_force(tb)
    for seg, f in ((s_prev, f_left), (s_next, f_right)):
        if seg.regime.is_slip:
            assert f == seg.regime.sign * P.kinetic_force
    assert SOL.regime_at(tb) is s_next.regime and SOL.regime_at(tb, side="left") is s_prev.regime
    # the ends use the only side there is
    assert SOL.segment_index(SOL.t0, side="left") == 0
    assert SOL.segment_index(SOL.t_end) == SOL.n_segments - 1


def test_outside_span_raises():
    for bad in (-1e-9, SOL.t_end * (1 + 1e-12), np.nan):
        with pytest.raises(ValueError, match="t"):
            SOL(bad)
    with pytest.raises(ValueError, match="outside"):
        SOL.contact_force(np.array([1.0, SOL.t_end + 1]))
    with pytest.raises(ValueError, match="side"):
        SOL(1.0, side="middle")


def test_derived_quantities():
    t = np.linspace(0, SOL.t_end, 20001)
    y = SOL(t)
    vc = SOL.contact_velocity(t)
    sgn = SOL.slip_sign(t)
    assert np.all(vc[sgn == 0] == 0.0)
    assert np.allclose(vc[sgn != 0], (y[1] - P.R * y[3])[sgn != 0], rtol=0, atol=1e-15)
    pw = SOL.power(t)
    # while slipping P = s mu_k m g and P vc = mu_k m g |vc| >= 0
    assert np.all(pw >= 0) and np.allclose(pw, P.kinetic_force * np.abs(vc), rtol=1e-15, atol=0)


def test_structure_and_export():
    bp = SOL.breakpoints
    assert bp[0] == 0.0 and bp[-1] == SOL.t_end and np.all(np.diff(bp) > 0)
    assert len(SOL.switch_times) == SOL.n_segments - 1
    doc = json.loads(SOL.to_json())
    assert doc["method"] == "analytic" and len(doc["segments"]) == SOL.n_segments
    assert doc["segments"][1]["regime"] in ("roll", "slip+", "slip-")
    assert DiskParams.from_dict(doc["params"]) == P
    seg = SOL.segments[1]
    assert isinstance(seg, Segment) and seg.coefficients["regime"] == seg.regime.value
    assert "segments" in repr(SOL)


def test_segment_validates_its_state():
    seg = SOL.segments[0]
    with pytest.raises(ValueError, match="y_start"):
        Segment(seg.regime, 0.0, 1.0, (1.0, 2.0), seg.y_end, seg.end_reason, seg.dense)
    with pytest.raises(ValueError, match="t_start"):
        Segment(seg.regime, 2.0, 1.0, seg.y_start, seg.y_end, seg.end_reason, seg.dense)


def test_solution_checks_tiling():
    from rollslip_analytic import Solution
    segs = SOL.segments[:3]
    with pytest.raises(ValueError, match="tile"):
        Solution(P, (segs[0], segs[2]), SOL.t0, segs[2].t_end)      # a gap
    with pytest.raises(ValueError, match="tile"):
        Solution(P, segs, SOL.t0 + 1.0, segs[2].t_end)              # wrong t0
    assert Solution(P, segs, SOL.t0, segs[2].t_end).n_segments == 3


TIME_METHODS = ("__call__", "segment_index", "regime_at", "slip_sign", "contact_velocity",
                "contact_force", "power")


@pytest.mark.parametrize("method", TIME_METHODS)
@pytest.mark.parametrize("bad,what", [
    ("3", "str"), (None, "NoneType"), (True, "bool"), (np.bool_(False), "bool"),
    (3 + 0j, "complex"),
    ([1.0, "2"], "str"), ([1.0, True], "bool"), (np.array([1.0, 2.0], dtype=object), "object"),
    (np.array([1j]), "complex"), (np.array(["3"]), "<U1"),
])
def test_times_must_be_real_numbers(method, bad, what):
    # before: sol("3") evaluated at t=3, sol(True) at t=1, sol(None) said "t contains NaN"
    with pytest.raises(ValueError, match="^t ") as info:
        getattr(SOL, method)(bad)
    assert info.match(what)


@pytest.mark.parametrize("method", TIME_METHODS)
def test_times_of_every_real_kind_agree(method):
    f = getattr(SOL, method)
    ref = f(np.array([3.0, 7.0]))
    for t in ([3, 7], (3.0, 7.0), [np.int64(3), np.float32(7.0)], np.array([3, 7], dtype=np.int32),
              np.array([3.0, 7.0], dtype=np.float32)):
        assert np.array_equal(f(t), ref)
    assert np.array_equal(f(3), f(3.0)) and np.array_equal(f(np.int16(7)), f(7.0))
    assert np.shape(f([[3.0], [7.0]]))[-2:] == (2, 1)


def test_segment_call_takes_real_times_only():
    seg = SOL.segments[0]
    assert np.array_equal(seg(1), seg(1.0)) and seg([0.5, 1]).shape == (4, 2)
    for bad in ("1", None, True, [1.0, None]):
        with pytest.raises(ValueError, match="^t "):
            seg(bad)


def test_segment_validates_its_types():
    seg = SOL.segments[0]
    with pytest.raises(ValueError, match="t_start must be a real number"):
        Segment(seg.regime, "0", 1.0, seg.y_start, seg.y_end, seg.end_reason, seg.dense)
    with pytest.raises(ValueError, match=r"y_end\[1\].*bool"):
        Segment(seg.regime, 0.0, 1.0, seg.y_start, (1.0, True, 0.0, 0.0), seg.end_reason,
                seg.dense)
    with pytest.raises(ValueError,
                       match=r"regime must be one of 'roll', 'slip\+', 'slip-', got 'sideways'"):
        Segment("sideways", 0.0, 1.0, seg.y_start, seg.y_end, seg.end_reason, seg.dense)
    with pytest.raises(ValueError, match="end_reason must be one of .*got .bored."):
        Segment(seg.regime, 0.0, 1.0, seg.y_start, seg.y_end, "bored", seg.dense)
    ok = Segment("roll", 0, 1, [1, 0, 0, 0], np.array([1.0, 0, 0, 0]), "t_end", seg.dense)
    assert ok.regime is Regime.ROLL and ok.t_end == 1.0 and type(ok.t_end) is float
    assert ok.y_end == (1.0, 0.0, 0.0, 0.0)


def test_solution_names_what_is_wrong():
    from rollslip_analytic import Solution
    segs = SOL.segments[:3]
    end = segs[2].t_end
    with pytest.raises(ValueError, match="params must be a DiskParams"):
        Solution(P.to_dict(), segs, SOL.t0, end)
    with pytest.raises(ValueError, match=r"segments\[1\] must be a Segment, got dict"):
        Solution(P, (segs[0], segs[1].to_record()), SOL.t0, segs[1].t_end)
    with pytest.raises(ValueError, match="at least one segment"):
        Solution(P, (), 0.0, 1.0)
    with pytest.raises(ValueError, match="t0 must be a real number"):
        Solution(P, segs, "0", end)
    with pytest.raises(ValueError, match="t_end must be greater than t0"):
        Solution(P, segs, end, end)
    with pytest.raises(ValueError, match=r"tile.*segment 0 ends at [0-9.e+-]+ but segment 1 "
                                         r"starts at 0\.0 \(an overlap\)"):
        Solution(P, (segs[0], segs[0], segs[1]), SOL.t0, segs[1].t_end)
    with pytest.raises(ValueError, match="tile.*a gap"):
        Solution(P, (segs[0], segs[2]), SOL.t0, end)
    with pytest.raises(ValueError, match="method must be a str"):
        Solution(P, segs, SOL.t0, end, method=None)
    sol = Solution(P, list(segs), 0, end)          # a list and an int are fine
    assert isinstance(sol.segments, tuple) and type(sol.t0) is float
    with pytest.raises(Exception):
        sol.t0 = 1.0                                # frozen


def test_solution_names_a_span_that_is_not_t0_to_t_end():
    """Segments that tile among themselves but do not start at ``t0`` or do not
    end at ``t_end``: the message gives both spans."""
    from rollslip_analytic import Solution
    segs = SOL.segments[:3]
    end = segs[2].t_end
    with pytest.raises(ValueError, match=r"tile.*segments span \[0\.0, [0-9.e+-]+\], not \[t0, "
                                         r"t_end\] = \[0\.0, [0-9.e+-]+\]") as info:
        Solution(P, segs, SOL.t0, end + 1.0)                         # ends early
    assert repr(end) in str(info.value) and repr(end + 1.0) in str(info.value)
    with pytest.raises(ValueError, match=r"segments span \[0\.0, .*not \[t0, t_end\] = \[-1\.0, "):
        Solution(P, segs, -1.0, end)                                 # starts late
    with pytest.raises(ValueError, match="segments span"):
        Solution(P, segs, SOL.t0, segs[1].t_end)                     # last segment runs past t_end
