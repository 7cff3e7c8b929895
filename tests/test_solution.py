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


# ---------------------------------------------------------------------- the table-backed Solution
from rollslip_analytic import Solution, solve_ode  # noqa: E402
from rollslip_analytic.dense import TableDense, table_dense  # noqa: E402
from rollslip_analytic.solution import SegmentTable, SegmentViews  # noqa: E402

#: Times that hit every kind of point: random ones (unsorted), every breakpoint, the ends.
RNG_T = np.random.default_rng(10).uniform(0.0, SOL.t_end, 3000)
BPS = SOL.breakpoints
QUANTITIES = ("__call__", "contact_velocity", "contact_force", "power", "regime_at",
              "slip_sign", "segment_index")


def _same_everywhere(a, b):
    """Every time method of ``a`` and ``b`` agrees bit for bit, both sides of every breakpoint."""
    for name in QUANTITIES:
        for side in ("right", "left"):
            for t in (RNG_T, BPS, float(BPS[5]), SOL.t0, SOL.t_end):
                ra, rb = getattr(a, name)(t, side=side), getattr(b, name)(t, side=side)
                assert np.array_equal(ra, rb), (name, side)


def test_exact_solution_is_table_backed():
    assert isinstance(SOL.table, SegmentTable) and SOL.dense is table_dense("closed-form")
    assert isinstance(SOL.segments, SegmentViews) and len(SOL.segments) == SOL.n_segments
    tab = SOL.table
    assert tab.t_start.dtype == np.float64 and tab.regime.dtype == np.int8
    assert tab.y_start.shape == (SOL.n_segments, 4) and tab.coef.shape == (SOL.n_segments, 7)
    with pytest.raises(ValueError):
        tab.t_start[0] = 1.0                    # frozen arrays
    with pytest.raises(AttributeError, match="frozen"):
        SOL.method = "other"
    # the structure through the arrays equals the structure read from the segments
    segs = tuple(SOL.segments)
    assert SOL.regimes == tuple(s.regime for s in segs)
    counts = {r.value: sum(s.regime is r for s in segs) for r in Regime}
    assert SOL.regime_counts() == counts and sum(counts.values()) == SOL.n_segments
    assert np.array_equal(SOL.breakpoints, [s.t_start for s in segs] + [segs[-1].t_end])
    assert np.array_equal(SOL.y_end, segs[-1].y_end)


def test_segment_views_behave_as_a_tuple_of_segments():
    views = SOL.segments
    segs = tuple(views)
    assert views == segs and segs == views and list(segs) == views   # both directions
    assert views[-1] == segs[-1] and views[SOL.n_segments - 1] == segs[-1]
    assert views[np.int64(3)] == segs[3]
    assert views[2:7] == segs[2:7] and isinstance(views[2:7], tuple)
    assert views[::-500] == segs[::-500]
    assert views != segs[:-1] and views != segs[:-1] + (segs[0],)
    for bad in (SOL.n_segments, -SOL.n_segments - 1):
        with pytest.raises(IndexError):
            views[bad]
    with pytest.raises(TypeError):
        views[1.0]
    v = views[4]
    assert type(v) is Segment and type(v.t_start) is float and type(v.y_end[0]) is float
    assert v.end_reason.value == SOL.to_records()[4]["end_reason"]
    assert hash(views) == hash(segs)


def test_views_evaluate_as_the_table():
    """A solution rebuilt from the segment views (the old, object-backed kind) evaluates
    bit for bit as the table-backed one, at the breakpoints on both sides too."""
    obj = Solution(P, tuple(SOL.segments), SOL.t0, SOL.t_end, method="analytic")
    assert obj.dense is None and isinstance(obj.segments, tuple)
    assert obj == SOL and SOL == obj and hash(obj) == hash(SOL)
    _same_everywhere(SOL, obj)
    for i in (0, 1, SOL.n_segments // 2, SOL.n_segments - 1):
        seg = SOL.segments[i]
        tt = np.linspace(seg.t_start, seg.t_end, 7)
        assert np.array_equal(SOL(tt[1:-1]), seg(tt[1:-1]))      # interior: one segment


def test_json_round_trip_is_bit_identical():
    text = SOL.to_json()
    back = Solution.from_json(text)
    assert back == SOL and back.table == SOL.table          # coefficients included
    assert back.dense is SOL.dense and back.stats == {} and back.method == "analytic"
    _same_everywhere(SOL, back)
    assert back.to_json() == text                           # a fixed point
    doc = json.loads(SOL.to_json(indent=1))
    assert doc["dense"] == "closed-form" and doc["table"]["coef_names"][0] == "vc_start"
    assert doc["table"]["regime"][:3] == [{"roll": 0, "slip+": 1, "slip-": 2}[s["regime"]]
                                          for s in doc["segments"][:3]]


def test_from_json_names_what_is_wrong():
    with pytest.raises(ValueError, match="JSON document"):
        Solution.from_json("{not json")
    with pytest.raises(ValueError, match="no .*table"):
        Solution.from_json(json.dumps({"method": "analytic"}))
    doc = json.loads(SOL.to_json())
    doc["dense"] = "no-such-dense"
    with pytest.raises(ValueError, match="no table dense output is registered as 'no-such-dense'"
                                         ".*closed-form"):
        Solution.from_json(json.dumps(doc))
    doc = json.loads(SOL.to_json())
    doc["table"]["coef_names"] = ["vc_start"]
    with pytest.raises(ValueError, match="coef_names"):
        Solution.from_json(json.dumps(doc))
    doc = json.loads(SOL.to_json())
    doc["table"]["t_end"][2] += 1.0                           # breaks the tiling
    with pytest.raises(ValueError, match="tile.*segment 2 ends at"):
        Solution.from_json(json.dumps(doc))


def test_a_solution_of_segments_exports_but_cannot_be_rebuilt():
    ode = solve_ode(P, 3 * P.period)
    assert ode.dense is None and ode.table.coef.shape == (ode.n_segments, 0)
    doc = json.loads(ode.to_json())
    assert doc["dense"] is None and len(doc["segments"]) == ode.n_segments
    with pytest.raises(ValueError, match="without a table dense output"):
        Solution.from_json(ode.to_json())


def test_pickle_round_trip_and_size():
    import pickle
    blob = pickle.dumps(LONG)
    back = pickle.loads(blob)
    assert back == LONG and back.table == LONG.table and back.stats == LONG.stats
    t = np.random.default_rng(1).uniform(LONG.t0, LONG.t_end, 2000)
    assert np.array_equal(back(t), LONG(t))
    assert np.array_equal(back(LONG.breakpoints, side="left"), LONG(LONG.breakpoints, side="left"))
    # the arrays are pickled, not the views: 7 floats of table columns + 8 of states + 2 codes
    # is 138 B per segment; 200 B leaves room for the pickle framing
    assert LONG.n_segments > 2700 and len(blob) / LONG.n_segments < 200
    small = pickle.loads(pickle.dumps(SOL, protocol=2))
    assert small == SOL and small.table.t_start.flags.writeable is False


def test_memory_per_segment():
    """The retained size of a long exact run (tracemalloc: every Python object and NumPy
    buffer it keeps).  The table is 138 B per segment; 200 B is the issue's budget."""
    import gc
    import tracemalloc
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        sol = solve(P, 1400 * P.period)
        gc.collect()
        kept = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert sol.n_segments > 2700
    assert kept / sol.n_segments < 200, kept / sol.n_segments


def test_to_dataframe():
    pd = pytest.importorskip("pandas")
    df = SOL.to_dataframe()
    assert isinstance(df, pd.DataFrame) and len(df) == SOL.n_segments
    assert list(df.columns[:5]) == ["regime", "end_reason", "t_start", "t_end", "duration"]
    assert list(df.columns[-7:]) == list(SOL.dense.coef_names)
    seg = SOL.segments[3]
    row = df.iloc[3]
    assert row["regime"] == seg.regime.value and row["end_reason"] == seg.end_reason.value
    assert row["t_start"] == seg.t_start and row["theta_dot_end"] == seg.y_end[3]
    assert row["vc_start"] == seg.dense.vc_start


def test_to_dataframe_without_pandas(monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "pandas", None)          # "import pandas" fails
    with pytest.raises(ImportError, match=r"pandas.*'dataframe' extra"):
        SOL.to_dataframe()


def test_segment_table_validates_its_columns():
    tab = SOL.table
    cols = {c: getattr(tab, c) for c in ("t_start", "t_end", "regime", "end_reason",
                                         "y_start", "y_end", "coef")}

    def bad(match, **change):
        with pytest.raises(ValueError, match=match):
            SegmentTable(**{**cols, **change})

    assert SegmentTable(**cols) == tab
    ts = tab.t_start.copy()
    ts[3] = np.nan
    bad(r"t_start: row 3 is not finite", t_start=ts)
    ys = tab.y_end.copy()
    ys[5, 2] = np.inf
    bad(r"y_end: row 5 is not finite", y_end=ys)
    reg = tab.regime.copy()
    reg[1] = 3
    bad(r"regime: row 1 has code 3, not one of 0..2 \(roll, slip\+, slip-\)", regime=reg)
    n = len(tab)
    bad(rf"end_reason must have shape \({n},\), got \({n - 1},\)", end_reason=tab.end_reason[:-1])
    bad(rf"y_start must have shape \({n}, 4\), got \({n}, 3\)", y_start=tab.y_start[:, :3])
    bad("t_start must be an array of float64", t_start=["a"] * len(tab))
    bad("at least one segment", **{c: v[:0] for c, v in cols.items()})
    te = tab.t_end.copy()
    te[0] = tab.t_start[0] - 1.0
    bad(r"t_start <= t_end.*\(segment 0\)", t_end=te)
    te = tab.t_end.copy()
    te[4] -= 1e-3
    bad(r"tile.*segment 4 ends at [0-9.e+-]+ but segment 5 starts at [0-9.e+-]+ \(a gap\)",
        t_end=te)
    assert SegmentTable(**{**cols, "coef": None}).coef.shape == (len(tab), 0)


def test_from_table_names_what_is_wrong():
    tab = SOL.table
    ok = Solution.from_table(P, tab, SOL.t0, SOL.t_end, dense="closed-form")
    assert ok == SOL
    with pytest.raises(ValueError, match="table must be a SegmentTable"):
        Solution.from_table(P, tuple(SOL.segments), SOL.t0, SOL.t_end)
    with pytest.raises(ValueError, match="params must be a DiskParams"):
        Solution.from_table(P.to_dict(), tab, SOL.t0, SOL.t_end)
    with pytest.raises(ValueError, match="registered"):
        Solution.from_table(P, tab, SOL.t0, SOL.t_end, dense="nope")
    with pytest.raises(ValueError, match="dense must be a TableDense"):
        Solution.from_table(P, tab, SOL.t0, SOL.t_end, dense=42)
    narrow = SegmentTable(tab.t_start, tab.t_end, tab.regime, tab.end_reason, tab.y_start,
                          tab.y_end, tab.coef[:, :1])
    with pytest.raises(ValueError, match="1 coef columns but the 'closed-form' dense output "
                                         "reads 7"):
        Solution.from_table(P, narrow, SOL.t0, SOL.t_end)
    with pytest.raises(ValueError, match=r"tile.*segments span \[0\.0, .*not \[t0, t_end\]"):
        Solution.from_table(P, tab, SOL.t0, SOL.t_end + 1.0)
    with pytest.raises(ValueError, match="t_end must be greater than t0"):
        Solution.from_table(P, tab, SOL.t_end, SOL.t0)
    assert isinstance(SOL.dense, TableDense)


def test_scalar_short_path_equals_the_array_path():
    for t in (0.0, float(BPS[7]), float(RNG_T[0]), SOL.t_end):
        for side in ("right", "left"):
            ref = SOL(np.array([t]), side=side)[:, 0]
            assert np.array_equal(SOL(t, side=side), ref)
            assert np.array_equal(SOL(np.float64(t), side=side), ref)
            assert np.array_equal(SOL(np.array(t), side=side), ref)
            assert SOL.segment_index(t, side=side) == SOL.segment_index([t], side=side)[0]
            assert type(SOL.segment_index(t, side=side)) is int
            assert type(SOL.slip_sign(t, side=side)) is int
            assert np.ndim(SOL.power(t, side=side)) == 0
    with pytest.raises(ValueError, match="side"):
        SOL.segment_index(1.0, side="up")
    with pytest.raises(ValueError, match="outside"):
        SOL(-1.0)
    with pytest.raises(ValueError, match="NaN"):
        SOL(float("nan"))


def test_empty_times():
    assert SOL(np.array([])).shape == (4, 0) and SOL.power([]).shape == (0,)
    assert SOL.segment_index(np.zeros((0, 3))).shape == (0, 3)


LONG = solve(P, 1400 * P.period)


def test_odds_and_ends_of_the_table_backed_solution():
    import pickle
    obj = Solution(P, SOL.segments[:5], SOL.t0, SOL.segments[4].t_end)   # object-backed
    back = pickle.loads(pickle.dumps(obj))                               # pickles its segments
    assert back == obj and back.dense is None and isinstance(back.segments, tuple)
    assert np.array_equal(back(obj.breakpoints), obj(obj.breakpoints))
    with pytest.raises(AttributeError, match="frozen"):
        del SOL.t0
    with pytest.raises(ValueError, match="NaN"):
        SOL(np.array([1.0, np.nan]))
    again = solve(P, 150 * P.period)                                     # another table
    assert again.segments == SOL.segments and again.table == SOL.table
    assert SOL.table != "a table" and SOL != "a solution"
    assert SOL.table.nbytes == 138 * SOL.n_segments     # 2 x 8 + 2 x 1 + 2 x 32 + 7 x 8
    assert repr(SOL.table) == f"SegmentTable({SOL.n_segments} segments, 7 coef columns)"
    assert "closed-form" in repr(SOL.segments) and (SOL.segments == 3) is False
