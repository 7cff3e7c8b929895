"""The compiled kernel against the same source run as Python (``NUMBA_DISABLE_JIT=1``).

The exact solver's hot path is written once, in the subset of Python numba compiles
(``rollslip_analytic.model.jit``).  Two checks, each in a subprocess with the JIT
disabled (the variable must be set before numba is imported):

* the segment lists of ``tests/kernel_cases.py`` (every damping form, resonance, the
  thesis cases, frictionless and equal friction) are bit-identical, compiled or not;
* the kernel's own tests and the fault-injection tests (``-m nojit``, which replace
  functions of the kernel and so need it interpreted) pass interpreted.  This is also
  how the kernel's lines are seen by coverage: run that subset under ``--cov`` with
  ``NUMBA_DISABLE_JIT=1``.
"""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from kernel_cases import CASES, FIELDS, segment_arrays

TESTS = pathlib.Path(__file__).parent
ROOT = TESTS.parent


def _nojit_env() -> dict:
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    env["PYTHONPATH"] = os.pathsep.join([str(TESTS), env.get("PYTHONPATH", "")])
    return env


@pytest.fixture(scope="module")
def interpreted(tmp_path_factory):
    out = tmp_path_factory.mktemp("nojit") / "cases.npz"
    subprocess.run([sys.executable, str(TESTS / "kernel_cases.py"), str(out)], check=True,
                   env=_nojit_env(), cwd=ROOT, timeout=600)
    with np.load(out) as data:
        return {k: data[k] for k in data.files}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_compiled_and_interpreted_kernels_are_bit_identical(interpreted, name):
    params, periods = CASES[name]
    compiled = segment_arrays(params, periods)
    assert compiled["t_start"].size >= 1
    for field in FIELDS:
        # bit-identical: the same IEEE operations in the same order (no fastmath)
        np.testing.assert_array_equal(compiled[field], interpreted[f"{name}/{field}"],
                                      err_msg=f"{name}: {field}")


@pytest.mark.slow
def test_kernel_tests_pass_interpreted():
    # the kernel's tests, interpreted; the fault-injection ones run only this way
    # (not the grazing sweeps of test_slip_end_grazing: 60-80 s each interpreted)
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-x",
           "-m", "not slow", "-k", "not slip_end_grazing", "tests/exact/test_faults_nojit.py",
           "tests/exact/test_closed_form.py", "tests/exact/test_events.py",
           "tests/exact/test_solver.py"]
    run = subprocess.run(cmd, env=_nojit_env(), cwd=ROOT, capture_output=True, text=True,
                         timeout=900)
    tail = (run.stdout + run.stderr)[-3000:]
    assert run.returncode == 0, tail
    assert " passed" in tail and " failed" not in tail and "skipped" not in tail
