"""Where a written result comes from: the package's commit, its modified files, the command.

Every file a study writes (figures, their CSV data, tables) states the commit of
the package's checkout (``git rev-parse HEAD``, or ``"unknown"`` when the
package does not sit at the top of a git checkout or git is missing), whether
tracked files differ from that commit ("dirty", with their list), the command
that wrote it and the date, so that a committed result can be traced and
regenerated.  :func:`provenance` gathers this once per run;
:func:`stamp_line` and :func:`csv_comment` render it for a figure footer and
for the first line of a CSV file (readers of the package skip lines that
begin with ``#`` before the header).
"""

from __future__ import annotations

import datetime
import os
import shlex
import subprocess
import sys
from typing import Sequence

__all__ = ["git_commit", "modified_files", "command_line", "is_rollslip_command", "provenance",
           "stamp_line", "csv_comment", "prepend_line", "CSV_COMMENT_PREFIX"]

#: The checkout the package sits in (the folder above the package).
_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

#: A line of a CSV file that begins with this is a comment (provenance), not data.
CSV_COMMENT_PREFIX = "#"


def _git(*args: str) -> str | None:
    try:
        return subprocess.run(["git", "-C", _ROOT, *args], capture_output=True, text=True,
                              timeout=10, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return None


def _is_checkout_root() -> bool:
    """Whether the folder above the package is the top of a git work tree (not some
    unrelated repository that happens to contain an installed copy)."""
    top = _git("rev-parse", "--show-toplevel")
    return top is not None and bool(top.strip()) and \
        os.path.realpath(top.strip()) == os.path.realpath(_ROOT)


def git_commit() -> str:
    """The commit of the package's checkout.

    Returns
    -------
    str
        ``git rev-parse HEAD`` in the folder above the package, or
        ``"unknown"`` when that folder is not the top of a git checkout or git
        is not installed.
    """
    if not _is_checkout_root():
        return "unknown"
    out = _git("rev-parse", "HEAD")
    return out.strip() if out and out.strip() else "unknown"


def modified_files(paths: Sequence[str] = ("rollslip_analytic", "benchmarks/*.py"),
                   exclude: Sequence[str] = (), untracked: bool = True) -> list[str] | None:
    """Files of the checkout that differ from its commit.

    Parameters
    ----------
    paths : sequence of str
        Git pathspecs relative to the checkout (default: the package and the
        benchmark scripts); empty means the whole checkout.
    exclude : sequence of str
        Paths (relative to the checkout, or absolute inside it) left out, e.g.
        the output folder being rewritten; paths outside the checkout are ignored.
    untracked : bool
        Also list untracked files (``??`` lines).

    Returns
    -------
    list of str or None
        ``git status --porcelain`` lines (empty: a clean checkout), ``None``
        when git cannot tell.
    """
    if not _is_checkout_root():
        return None
    spec = list(paths) or ["."]
    root = os.path.realpath(_ROOT)
    for ex in exclude:
        full = os.path.realpath(ex if os.path.isabs(ex) else os.path.join(root, ex))
        if full == root:
            return []
        if full.startswith(root + os.sep):
            spec.append(f":(exclude){os.path.relpath(full, root)}")
    args = ["status", "--porcelain"] + ([] if untracked else ["--untracked-files=no"])
    out = _git(*args, "--", *spec)
    return None if out is None else [ln.strip() for ln in out.splitlines() if ln.strip()]


def command_line(argv: Sequence[str] | None = None) -> str:
    """The shell command that started this process, as a user would type it.

    Parameters
    ----------
    argv : sequence of str, optional
        Default ``sys.argv``.

    Returns
    -------
    str
        ``rollslip ...`` for the installed entry point, ``python -m
        rollslip_analytic ...`` for the module, otherwise ``python <script> ...``
        (the script relative to the current folder when inside it); shell-quoted.
    """
    argv = list(sys.argv if argv is None else argv)
    if not argv:
        return "python"
    prog, rest = argv[0], argv[1:]
    base = os.path.basename(prog)
    if base in ("rollslip", "rollslip.exe"):
        head = ["rollslip"]
    elif base == "__main__.py" and os.path.basename(os.path.dirname(prog)) == "rollslip_analytic":
        head = ["python", "-m", "rollslip_analytic"]
    elif base in ("-c", ""):
        head = ["python", "-c"]
    else:
        rel = os.path.relpath(prog) if os.path.isabs(prog) else prog
        head = ["python", prog if rel.startswith("..") else rel]
    return shlex.join(head + rest)


def is_rollslip_command(argv: Sequence[str] | None = None) -> bool:
    """Whether this process is the ``rollslip`` command line (entry point or ``-m``).

    Parameters
    ----------
    argv : sequence of str, optional
        Default ``sys.argv``.

    Returns
    -------
    bool
    """
    return command_line(argv).startswith(("rollslip ", "python -m rollslip_analytic"))


def provenance(command: str, exclude: Sequence[str] = ()) -> dict:
    """The provenance of one run, gathered once and stamped on every file it writes.

    Parameters
    ----------
    command : str
        The command (or call) that makes the files.
    exclude : sequence of str
        Paths left out of the dirty check (the output folder being rewritten).

    Returns
    -------
    dict
        ``version``, ``commit`` (full hash or ``"unknown"``), ``short`` (12
        characters), ``dirty`` (bool, or ``None`` when git cannot tell),
        ``modified`` (tracked files that differ from the commit, outside
        ``exclude``), ``command``, ``date`` (UTC, ISO 8601 to the second).
    """
    from .._version import __version__

    commit = git_commit()
    modified = modified_files(paths=(), exclude=exclude, untracked=False) \
        if commit != "unknown" else None
    return {"version": __version__, "commit": commit,
            "short": commit[:12] if commit != "unknown" else commit,
            "dirty": None if modified is None else bool(modified),
            "modified": [ln.split(None, 1)[-1] for ln in modified or ()], "command": command,
            "date": datetime.datetime.now(datetime.timezone.utc)
            .strftime("%Y-%m-%dT%H:%M:%SZ")}


def _commit_text(prov: dict, short: bool) -> str:
    text = prov["short"] if short else prov["commit"]
    if prov["dirty"]:
        n = len(prov["modified"])
        text += f" (dirty: {n} modified file{'s' if n != 1 else ''})"
    return text


def stamp_line(prov: dict) -> str:
    """One line for a figure footer.

    Parameters
    ----------
    prov : dict
        From :func:`provenance`.

    Returns
    -------
    str
        ``rollslip_analytic <version> @ <short commit>[ (dirty: n modified
        files)] — <command> — <date>``.
    """
    return (f"rollslip_analytic {prov['version']} @ {_commit_text(prov, True)} \u2014 "
            f"{prov['command']} \u2014 {prov['date']}")


def commit_text(prov: dict) -> str:
    """The commit of :func:`provenance`, with `` (dirty: <files>)`` when the tree was."""
    commit = prov["commit"]
    if prov["dirty"]:
        commit += " (dirty: " + ", ".join(prov["modified"]) + ")"
    return commit


def csv_comment(prov: dict) -> str:
    """The first line of a CSV file (without the newline).

    Parameters
    ----------
    prov : dict
        From :func:`provenance`.

    Returns
    -------
    str
        ``# made by <command> at commit <sha>[ (dirty: ...: files)] (<date>),
        rollslip_analytic <version>``.
    """
    return (f"{CSV_COMMENT_PREFIX} made by {prov['command']} at commit {commit_text(prov)} "
            f"({prov['date']}), rollslip_analytic {prov['version']}")


def prepend_line(path: str, line: str) -> str:
    """Insert ``line`` as the first line of the text file ``path`` (e.g. a CSV comment).

    Parameters
    ----------
    path : str
    line : str
        One line, without its newline.

    Returns
    -------
    str
        ``path``.

    Raises
    ------
    ValueError
        When ``line`` holds a line break.
    """
    if "\n" in line or "\r" in line:
        raise ValueError(f"line must be one line, got {line!r}")
    with open(path, encoding="utf-8", newline="") as fh:
        text = fh.read()
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(line + "\n" + text)
    return path
