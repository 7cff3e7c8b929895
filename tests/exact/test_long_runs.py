"""Long runs: what ``solve(..., keep=...)`` keeps, progress, the memory estimate, and
segments streamed to disk."""

import numpy as np
import pytest

from rollslip_analytic import DiskParams, solve
from rollslip_analytic.exact import solver as solver_mod
from rollslip_analytic.exact.streaming import SegmentSink, load_segments
from rollslip_analytic.model.errors import RunTooLargeError

P = DiskParams.thesis(omega=0.815, mu_s=0.004)      # periodic roll-slip: ~2 segments/period
T_END = 600 * P.period                               # ~1180 segments: two chunks at least


@pytest.fixture(scope="module")
def full():
    return solve(P, T_END)


def _same_segments(a, b):
    for name in ("t_start", "t_end", "regime", "end_reason", "y_start", "y_end", "coef"):
        np.testing.assert_array_equal(getattr(a.table, name), getattr(b.table, name), name)


def test_the_run_spans_several_chunks(full):
    assert full.n_segments > solver_mod._FIRST_CHUNK


def test_keep_last_periods_is_the_tail_of_the_full_run(full):
    tail = solve(P, T_END, keep=50)
    # every segment that reaches into the last 50 periods, and no other
    t_from = T_END - 50 * P.period
    first = int(np.searchsorted(full.table.t_end, t_from, side="right"))
    assert tail.n_segments == full.n_segments - first
    assert tail.t0 == full.table.t_start[first] <= t_from and tail.t_end == full.t_end
    for name in ("t_start", "y_end", "coef"):
        np.testing.assert_array_equal(getattr(tail.table, name),
                                      getattr(full.table, name)[first:], name)
    t = np.linspace(t_from, T_END, 101)
    np.testing.assert_array_equal(tail(t), full(t))       # the same closed forms, same bits


def test_keep_callable_streams_every_segment(full):
    chunks = []
    last = solve(P, T_END, keep=chunks.append)
    assert len(chunks) >= 2
    assert sum(c["t_start"].size for c in chunks) == full.n_segments
    np.testing.assert_array_equal(np.concatenate([c["t_end"] for c in chunks]),
                                  full.table.t_end)
    assert last.n_segments == 1 and last.table.t_start[0] == full.table.t_start[-1]
    np.testing.assert_array_equal(last.y_end, full.y_end)


def test_segments_streamed_to_disk_reload_bit_for_bit(full, tmp_path):
    sink = SegmentSink(tmp_path / "run")
    solve(P, T_END, keep=sink)
    assert sink.n_segments == full.n_segments and sink.n_chunks >= 2
    again = load_segments(tmp_path / "run", P)
    _same_segments(again, full)
    t = np.linspace(0.0, T_END, 333)
    np.testing.assert_array_equal(again(t), full(t))
    with pytest.raises(ValueError, match="already holds segment chunks"):
        SegmentSink(tmp_path / "run")
    with pytest.raises(ValueError, match="holds no segment chunks"):
        load_segments(tmp_path, P)


def test_progress_is_reported_up_to_the_end():
    seen = []
    solve(P, T_END, progress=seen.append)
    assert len(seen) >= 2 and seen == sorted(seen) and seen[-1] == 1.0
    assert 0.0 < seen[0] < 1.0


@pytest.mark.parametrize("bad", [0, -3, float("nan"), "some", True])
def test_bad_keep_is_named(bad):
    with pytest.raises(ValueError, match="keep"):
        solve(P, 10.0, keep=bad)


def test_keep_periods_needs_a_forcing_period():
    with pytest.raises(ValueError, match="omega > 0"):
        solve(P.replace(omega=0.0), 10.0, keep=5)


def test_a_run_that_would_not_fit_is_refused_early(monkeypatch):
    # the memory left is pretended to be 100 kB: the first chunk's extrapolation says no
    monkeypatch.setattr(solver_mod, "_available_memory", lambda: 1e5)
    with pytest.raises(RunTooLargeError, match=r"would keep about .* segments .* keep=") as info:
        solve(P, 20 * T_END)
    assert isinstance(info.value, MemoryError)
    # keeping a small window instead is fine; a window too large to fit is warned about
    assert solve(P, 3 * T_END, keep=10).n_segments < 40
    with pytest.warns(ResourceWarning, match="more than half"):
        solve(P, 3 * T_END, keep=1000)
