"""The documentation's Python snippets run.

Every fenced code block opened with ```` ```python ```` (or ```` ```py ````) in
``README.md`` and in ``docs/*.md`` is executed as written, each in a fresh
namespace and in its own temporary working directory (so a snippet that writes
files leaves nothing in the repository), as its own test with the id
``FILE:LINE`` (the line of the opening fence).  The convention for a block that
is *not* meant to run (pseudo-code, an excerpt, something that needs a network
or a long run): put a line ``<!-- no-run -->`` just before its opening fence
(blank lines between them are allowed); it is then skipped and named in the skip
reason.

Only the code runs: the outputs written in comments (``# 95 95``) are for the
reader and are not compared (they were checked by hand when this file was
written: all matched).  A snippet that takes more than about 5 s is marked
``slow`` (``SLOW``); one that fails is a strict xfail with its error as the
reason (``BROKEN``) until the documentation is fixed, so a fix shows.  Both
tables are keyed by a piece of the snippet's source, not by its line, so that
editing the text above a snippet does not move a mark onto another one; a key
that matches no snippet fails ``test_marks_name_existing_snippets``.

The ```` ```bash ```` blocks are checked by ``tests/test_docs_commands.py``, the
documentation site (its build, the gallery, the reference, the docstrings' examples)
by ``tests/test_docs_site.py``.
"""

from __future__ import annotations

import re
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOC_FILES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
NO_RUN = "<!-- no-run -->"

_OPEN = re.compile(r"^(?P<indent>\s*)(?P<fence>`{3,}|~{3,})\s*(?P<info>[^\s`]*)[^`]*$")

#: a piece of a snippet's source -> why it is slow (measured on 2 shared cores)
SLOW: dict[str, str] = {}
#: a piece of a snippet's source -> the error it raises (strict xfail until fixed)
BROKEN: dict[str, str] = {}


@dataclass(frozen=True)
class Snippet:
    """One fenced Python block: where it is, its source, and whether it may run."""

    path: Path
    line: int           # 1-based line of the opening fence
    source: str
    no_run: bool

    @property
    def id(self) -> str:
        return f"{self.path.relative_to(ROOT).as_posix()}:{self.line}"


def extract(path: Path, languages: tuple[str, ...] = ("python", "py")) -> list[Snippet]:
    """The fenced blocks of ``languages`` (default ``python``/``py``) of a Markdown
    file, in order.

    A fence closes on a line of the same character, at least as long, and nothing
    else (CommonMark); blocks of other languages are passed over whole, so a
    ```` ```python ```` inside them is not taken for a snippet.
    """
    lines = path.read_text(encoding="utf-8").splitlines()
    out: list[Snippet] = []
    i = 0
    while i < len(lines):
        m = _OPEN.match(lines[i])
        if not m:
            i += 1
            continue
        fence, info, indent = m["fence"], m["info"].lower(), len(m["indent"])
        close = re.compile(rf"^\s*{re.escape(fence[0])}{{{len(fence)},}}\s*$")
        j = i + 1
        while j < len(lines) and not close.match(lines[j]):
            j += 1
        if info in languages:
            pad = " " * indent                 # a fence indented under a list item
            body = [ln[indent:] if ln.startswith(pad) else ln.lstrip() for ln in lines[i + 1:j]]
            k = i - 1
            while k >= 0 and not lines[k].strip():
                k -= 1
            no_run = k >= 0 and lines[k].strip() == NO_RUN
            out.append(Snippet(path, i + 1, "\n".join(body) + "\n", no_run))
        i = j + 1
    return out


SNIPPETS = [s for f in DOC_FILES for s in extract(f)]


def _marks(snippet: Snippet) -> list:
    marks = []
    if snippet.no_run:
        marks.append(pytest.mark.skip(reason=f"{snippet.id} is marked {NO_RUN}"))
    for key, why in SLOW.items():
        if key in snippet.source:
            marks.append(pytest.mark.slow)
    for key, error in BROKEN.items():
        if key in snippet.source:
            marks.append(pytest.mark.xfail(strict=True, reason=error))
    return marks


@pytest.mark.parametrize("snippet", [pytest.param(s, id=s.id, marks=_marks(s)) for s in SNIPPETS])
def test_snippet_runs(snippet: Snippet, tmp_path, monkeypatch):
    """Run one snippet as a script would: ``__name__ == "__main__"``, its own
    globals, the temporary directory as the working directory and as
    ``tempfile``'s default directory (``tempfile.mkdtemp()`` in a snippet lands
    there too), no display for matplotlib."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    code = compile(snippet.source, snippet.id, "exec")
    namespace = {"__name__": "__main__", "__file__": str(snippet.path)}
    t0 = time.perf_counter()
    exec(code, namespace)
    # no timing assertion: the duration is printed for whoever maintains SLOW
    print(f"{snippet.id}: {time.perf_counter() - t0:.2f} s", file=sys.stderr)


def test_there_are_snippets_to_run():
    """The README's API tour is in ```python blocks; finding none means the
    extraction broke, not that there is nothing to check."""
    readme = [s for s in SNIPPETS if s.path.name == "README.md" and not s.no_run]
    assert len(readme) >= 5, [s.id for s in SNIPPETS]


def test_marks_name_existing_snippets():
    """Each key of SLOW and BROKEN matches exactly one snippet (a stale or
    ambiguous key would mark nothing, or the wrong thing)."""
    for table in (SLOW, BROKEN):
        for key in table:
            hits = [s.id for s in SNIPPETS if key in s.source]
            assert len(hits) == 1, (key, hits)


def test_extraction_rules(tmp_path):
    """Fences of other languages are skipped whole, longer fences nest, the
    no-run comment applies to the next block only, and ids are file:line."""
    doc = tmp_path / "x.md"
    doc.write_text(
        "# t\n"                                   # 1
        "```bash\n"                               # 2
        "```python\n"                             # 3  inside a bash block: not a snippet
        "```\n"                                   # 4
        "<!-- no-run -->\n"                       # 5
        "\n"                                      # 6
        "```python\n"                             # 7  skipped
        "raise SystemExit\n"                      # 8
        "```\n"                                   # 9
        "````py\n"                                # 10
        "a = 1\n"                                 # 11
        "```\n"                                   # 12 too short to close a 4-backtick fence
        "````\n"                                  # 13
        "```python\n"                             # 14
        "b = 2\n"                                 # 15
        "```\n", encoding="utf-8")                # 16
    got = extract(doc)
    assert [(s.line, s.no_run) for s in got] == [(7, True), (10, False), (14, False)]
    assert got[1].source == "a = 1\n```\n" and got[2].source == "b = 2\n"
