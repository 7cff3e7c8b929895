"""What the tests of the studies share: long runs with their linear answers, and the
environment of a subprocess that must import the package under test."""

from __future__ import annotations

import contextlib
import math
import os

import rollslip_analytic
from rollslip_analytic import solve

#: RMS of a sinusoid over its amplitude is 1/sqrt(2).
SQRT2 = math.sqrt(2.0)

_PKG_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(rollslip_analytic.__file__)))


def run(params, periods=1400):
    """The exact solver over ``periods`` forcing periods from rest (the thesis's run length)."""
    return solve(params, periods * params.period)


def rolling_amplitude(p):
    """Steady amplitude of m_eff y'' + c y' + k y = F sin(omega t)."""
    return p.F / math.hypot(p.k - p.m_eff * p.omega ** 2, p.c * p.omega)


def subprocess_env() -> dict:
    """The environment for a subprocess that imports the very package under test
    (installed or from the tree)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = _PKG_ROOT + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


@contextlib.contextmanager
def planted_failure(monkeypatch, module, name, changes, message="planted"):
    """Within the block ``module.name(base, changes, *args)`` raises
    ``ArithmeticError(message)`` for the point ``changes`` and is itself elsewhere."""
    real = getattr(module, name)

    def flaky(base, point, *args):
        if point == changes:
            raise ArithmeticError(message)
        return real(base, point, *args)
    with monkeypatch.context() as m:
        m.setattr(module, name, flaky)
        yield
