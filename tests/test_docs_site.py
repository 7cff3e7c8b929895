"""The documentation site builds warning-free, and what it must show is there.

One build per test session (``python -m sphinx -W --keep-going -b html docs <tmp>``,
the command of the README, in a subprocess: it runs the example gallery, so it is
``slow``), then checks on its output: every public name has an entry in the object
inventory (``objects.inv``, what the reference renders), every page carries the
version and the commit, the gallery ran every example, the page of committed files
lists every file git tracks under ``benchmarks/results/`` and ``docs/figures/``.
The docstrings' own examples (``>>>``) are run here too, by doctest, with their
outputs compared.
"""

from __future__ import annotations

import doctest
import importlib
import os
import re
import shlex
import subprocess
import sys
import time
import zlib
from pathlib import Path

import pytest

import rollslip_analytic

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
sys.path.insert(0, str(DOCS / "_ext"))
import apigen  # noqa: E402
import provenance  # noqa: E402

#: The build command, as the README gives it (the output folder is replaced).
BUILD = "python -m sphinx -W --keep-going -b html docs docs/_build/html"


@pytest.fixture(scope="session")
def site(tmp_path_factory) -> Path:
    """The built site (the build must succeed with warnings as errors)."""
    pytest.importorskip("sphinx", reason="the docs extra is not installed")
    out = tmp_path_factory.mktemp("site")
    argv = [sys.executable, *shlex.split(BUILD)[1:-1], str(out)]
    env = {**os.environ, "MPLBACKEND": "Agg",
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    t0 = time.perf_counter()
    done = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=900)
    # no timing assertion: printed for whoever watches CI's budget
    print(f"docs build: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-6000:]
    return out


def test_readme_gives_the_build_command():
    """The README's docs command is the one this test runs."""
    assert BUILD in (ROOT / "README.md").read_text(encoding="utf-8")


def test_commit_without_git(tmp_path):
    """Outside a repository (a source archive) the pages say so instead of failing."""
    assert provenance.git_commit(tmp_path) == "unknown commit"
    assert re.fullmatch(r"[0-9a-f]{7,}(\+dirty)?|unknown commit", provenance.git_commit(ROOT))


def _inventory(site: Path) -> set[str]:
    raw = (site / "objects.inv").read_bytes()
    body = raw.split(b"\n", 4)[4]          # four header lines, then zlib
    names = set()
    for line in zlib.decompress(body).decode("utf-8").splitlines():
        name, domain_role = line.split(" ", 2)[:2]
        if domain_role.startswith("py:"):
            names.add(name)
    return names


@pytest.mark.slow
def test_every_public_name_has_an_entry(site):
    """Each name of ``__all__`` (and of the subpackages' documented ``__all__``) is a
    Python object of the inventory, documented under its public dotted path, and its
    page exists."""
    documented = _inventory(site)
    wanted = apigen.reference_names(rollslip_analytic)
    assert {f"rollslip_analytic.{n}" for n in rollslip_analytic.__all__} <= set(wanted)
    missing = [q for q in wanted if q not in documented]
    assert not missing, missing
    for q in wanted:
        assert (site / "generated" / "api" / f"{q}.html").is_file(), q


@pytest.mark.slow
def test_every_page_has_version_and_commit(site):
    """The navbar of every HTML page says the package version and a commit (the
    short hash, or the stated fallback without git)."""
    pages = sorted(p for p in site.rglob("*.html") if "_static" not in p.parts)
    assert len(pages) > 20
    mark = re.compile(r"version " + re.escape(rollslip_analytic.__version__)
                      + r" &middot; commit&nbsp;<code>"
                      + r"([0-9a-f]{7,}(\+dirty)?|unknown commit)</code>")
    bare = [p.relative_to(site).as_posix() for p in pages
            if not mark.search(p.read_text(encoding="utf-8"))]
    assert not bare, bare


@pytest.mark.slow
def test_gallery_ran_every_example(site):
    """One rendered page with at least one figure per ``docs/examples/plot_*.py``."""
    examples = sorted((DOCS / "examples").glob("plot_*.py"))
    assert len(examples) >= 7
    for ex in examples:
        page = site / "auto_examples" / f"{ex.stem}.html"
        assert page.is_file(), ex.name
        assert f"sphx_glr_{ex.stem}_001.png" in page.read_text(encoding="utf-8"), ex.name


@pytest.mark.slow
def test_files_page_lists_every_committed_result(site):
    """Every tracked file under the result folders is on the files page, with a
    command."""
    html = (site / "generated" / "files.html").read_text(encoding="utf-8")
    rows = provenance.rows(ROOT)
    assert len(rows) >= 40
    for row in rows:
        assert f"<code class=\"docutils literal notranslate\"><span class=\"pre\">" \
               f"{row['path'].rsplit('/', 1)[1]}</span></code>" in html, row["path"]
        assert row["command"]


@pytest.mark.slow
def test_cli_page_has_every_subcommand(site):
    """The command-line page shows the help of every subcommand of the parser."""
    import argparse

    from rollslip_analytic.cli.main import build_parser
    html = (site / "generated" / "cli.html").read_text(encoding="utf-8")
    subs = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert len(subs.choices) >= 10
    for name in subs.choices:
        assert f"usage: rollslip {name}" in html, name


def _doctest_modules() -> list[str]:
    pkg = ROOT / "rollslip_analytic"
    return sorted(".".join(p.relative_to(ROOT).with_suffix("").parts)
                  for p in pkg.rglob("*.py") if ">>> " in p.read_text(encoding="utf-8"))


@pytest.mark.parametrize("module", _doctest_modules())
def test_docstring_examples(module: str):
    """The ``Examples`` sections of the docstrings run and print what they show."""
    mod = importlib.import_module(module)
    result = doctest.testmod(mod, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             report=True, verbose=False)
    assert result.attempted > 0, module
    assert result.failed == 0, f"{module}: {result.failed} of {result.attempted} failed"
