"""The kernel's first use: the cache check and the warm-up."""

from rollslip_analytic.exact import warmup
from rollslip_analytic.model.jit import JIT_ENABLED


def test_compile_kernel_leaves_it_compiled():
    wall = warmup.compile_kernel()
    assert wall >= 0.0
    # compiled in this process now (or interpreted, where there is nothing to compile)
    assert warmup.kernel_cached()
    if JIT_ENABLED:
        from rollslip_analytic.exact import _core, _run
        assert _run.run_chunk_plain.signatures and _core.evaluate.signatures


def test_compile_kernel_with_harmonics_compiles_the_harmonic_run_loop():
    assert warmup.compile_kernel(harmonics=True) >= 0.0
    assert warmup.kernel_cached(harmonics=True)
    if JIT_ENABLED:
        from rollslip_analytic.exact import _harm, _run
        assert _run.run_chunk.signatures and _harm.evaluate_x.signatures


def test_a_numba_surprise_counts_as_not_cached(monkeypatch):
    if not JIT_ENABLED:
        return                                    # nothing is compiled: always "cached"
    from rollslip_analytic.exact import _run

    class Broken:
        signatures = ()

        @property
        def _cache(self):
            raise AttributeError("numba internals changed")

    monkeypatch.setattr(_run, "run_chunk_plain", Broken())
    assert warmup.kernel_cached() is False
    monkeypatch.undo()
    monkeypatch.setattr(_run, "run_chunk", Broken())
    assert warmup.kernel_cached(harmonics=True) is False
