"""Make the Markdown pages' relative links work on the built site as they do on GitHub.

The pages link to files by their path in the repository (``../benchmarks/results/...``,
``../README.md``, ``docs/model.md`` from the README).  In the site, a link to a page
stays a link to that page; a link to a Markdown report under ``benchmarks/results/``
goes to its copy rendered on the site (``generated/results/...``); a link to any other
existing file of the repository becomes a download (MyST's ``path:`` scheme), an image
stays an image (Sphinx copies it from wherever it is); a link to
the README goes to the site's README page.  A link to nothing is left alone, so the
build warns about it (and ``-W`` fails).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

_LINK = re.compile(r"(!?\[[^\]]*\]\()([^)\s]+)(\))")


def copy_target(root: Path, docs: Path, path: Path) -> Path | None:
    """Where the site renders the repository file ``path`` (None: nowhere)."""
    if path == root / "README.md":
        return docs / "generated" / "readme.md"
    results = root / "benchmarks" / "results"
    if path.suffix == ".md" and results in path.parents:
        return docs / "generated" / "results" / path.relative_to(results)
    return None


def rewrite(text: str, source_dir: Path, out_dir: Path, root: Path, docs: Path) -> str:
    """``text`` (Markdown read from ``source_dir``, rendered as a page in ``out_dir``)
    with its relative links rewritten for the site."""
    def fix(m: re.Match) -> str:
        target = m[2]
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I) or target.startswith("#"):
            return m[0]                                  # a URL, a scheme, an anchor
        path_part, sep, anchor = target.partition("#")
        path = Path(os.path.normpath(source_dir / path_part))
        if not path.exists():
            return m[0]
        copy = copy_target(root, docs, path)
        if copy is not None:
            new = os.path.relpath(copy, out_dir) + sep + anchor
        elif m[1].startswith("!") or (docs in path.parents
                                       and (docs / "generated") not in path.parents):
            new = os.path.relpath(path, out_dir) + sep + anchor
        else:
            new = "path:" + os.path.relpath(path, out_dir)
        return m[1] + Path(new).as_posix() + m[3]
    return _LINK.sub(fix, text)


def write_copies(root: Path, docs: Path) -> list[Path]:
    """Write the README page and the copies of the Markdown reports; return them."""
    out = []
    readme = docs / "generated" / "readme.md"
    readme.parent.mkdir(parents=True, exist_ok=True)
    readme.write_text(rewrite((root / "README.md").read_text(encoding="utf-8"), root,
                              readme.parent, root, docs), encoding="utf-8")
    out.append(readme)
    for report in sorted((root / "benchmarks" / "results").rglob("*.md")):
        copy = copy_target(root, docs, report)
        copy.parent.mkdir(parents=True, exist_ok=True)
        text = rewrite(report.read_text(encoding="utf-8"), report.parent, copy.parent,
                       root, docs)
        rel = report.relative_to(root).as_posix()
        copy.write_text(f"---\norphan: true\n---\n\n# `{rel}`\n\n{text}", encoding="utf-8")
        out.append(copy)
    return out
