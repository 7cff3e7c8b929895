"""The kernel's two compiled run loops from one source (``exact/_variants.py``): the plain
instance (no extra harmonics compiled in) agrees bit for bit with the harmonic-capable
one on models without harmonics, the solver picks by the model, and solving the
single-harmonic model compiles none of the harmonic closed forms."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from kernel_cases import CASES, FIELDS, segment_arrays
from rollslip_analytic import DiskParams
from rollslip_analytic.exact import _run, _scan, _variants, solver
from rollslip_analytic.exact.events import find_exit
from rollslip_analytic.exact.closed_form import ClosedForm
from rollslip_analytic.exact.layout import regime_table
from rollslip_analytic.model.jit import JIT_ENABLED
from rollslip_analytic.model.regimes import REGIME_BY_CODE

ROOT = pathlib.Path(__file__).resolve().parents[2]
PLAIN_CASES = sorted(n for n, (p, _) in CASES.items()
                     if not (p.harmonics or p.normal_harmonics))


def test_the_model_chooses_the_instance():
    p = DiskParams.thesis()
    assert not _variants.has_harmonics(regime_table(p))
    assert not _variants.has_harmonics(regime_table(p.replace(F_mean=0.001)))
    assert _variants.has_harmonics(regime_table(p.replace(harmonics=[(2, 0.001, 0.0)])))
    assert _variants.has_harmonics(regime_table(p.replace(normal_harmonics=[(1, 1.0, 0.0)])))
    if not JIT_ENABLED:                 # interpreted, both are the functions themselves
        assert _run.run_chunk_plain is _run.run_chunk
        assert _scan.find_exit_plain is _scan.find_exit
    else:
        assert _run.run_chunk_plain is not _run.run_chunk


@pytest.mark.parametrize("name", PLAIN_CASES)
def test_plain_instance_is_bit_identical_to_the_harmonic_one(monkeypatch, name):
    params, periods = CASES[name]
    plain = segment_arrays(params, periods)
    # the harmonic-capable run loop on the same single-harmonic model
    monkeypatch.setattr(_run, "run_chunk_plain", _run.run_chunk)
    full = segment_arrays(params, periods)
    for field in FIELDS:
        np.testing.assert_array_equal(plain[field], full[field], err_msg=f"{name}: {field}")


def _segment_starts():
    p = DiskParams.thesis(omega=0.815, mu_s=0.004)
    tab = solver.solve(p, 20 * p.period).table
    for i in (5, 6):                    # a rolling and a slip segment of the run
        yield p, REGIME_BY_CODE[tab.regime[i]], float(tab.t_start[i]), \
            tuple(tab.y_start[i].tolist()), float(tab.coef[i, 0])


def test_the_scan_instances_agree_on_plain_segments(monkeypatch):
    for p, regime, t0, y0, vc in _segment_starts():
        plain = find_exit(ClosedForm(p, regime, t0, y0, vc), 100.0, p.static_limit)
        with monkeypatch.context() as m:
            m.setattr(_scan, "find_exit_plain", _scan.find_exit)
            full = find_exit(ClosedForm(p, regime, t0, y0, vc), 100.0, p.static_limit)
        assert plain == full and plain is not None


def test_single_segments_agree_between_the_instances(monkeypatch):
    for p, regime, t0, y0, vc in _segment_starts():
        plain = solver.advance_segment(p, regime, t0, y0, t0 + 100.0, vc_start=vc)
        with monkeypatch.context() as m:
            m.setattr(_run, "advance_plain", _run.advance)
            full = solver.advance_segment(p, regime, t0, y0, t0 + 100.0, vc_start=vc)
        assert (plain.t_end, plain.y_end, plain.end_reason) == (full.t_end, full.y_end,
                                                                full.end_reason)
        assert plain.t_end < t0 + 100.0


@pytest.mark.slow
@pytest.mark.skipif(not JIT_ENABLED, reason="interpreted, nothing is compiled")
def test_the_single_harmonic_model_compiles_no_harmonic_code():
    # a fresh process (the kernel loaded from the cache, or compiled): solving and
    # evaluating the thesis case must not type any of the harmonic closed forms
    code = (
        "import numba\n"
        "from rollslip_analytic.exact import warmup, _harm, _harm_bounds, _bounds, _run, _scan\n"
        "warmup.compile_kernel()\n"
        "bad = [m.__name__ + '.' + k for m in (_harm, _harm_bounds, _bounds, _run, _scan)\n"
        "       for k, f in vars(m).items()\n"
        "       if isinstance(f, numba.core.dispatcher.Dispatcher) and f.signatures\n"
        "       and f.__module__ == m.__name__\n"
        "       and (m in (_harm, _harm_bounds) or k in ('probe_x', 'run_chunk', 'advance',\n"
        "                                                'find_exit', 'derivative_bound'))]\n"
        "print(bad)\n")
    path = os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, PYTHONPATH=path)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True, timeout=900)
    assert out.stdout.strip().splitlines()[-1] == "[]"
