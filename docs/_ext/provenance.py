"""Write the page that lists the committed result files with the command that made each.

Run by ``docs/conf.py`` at every build over the files git tracks under
:data:`FOLDERS`.  The command of a file is read, in this order, from

1. the file itself: a JSON file's ``meta.command`` (and ``meta.commit``), a PNG's text
   chunks (``Comment: made by ...`` or ``Description: Produced by `...` ``), a CSV's first
   line (``# made by ...``), a Markdown report's first line (``Produced by `...` ``);
2. a JSON file of the same name next to it (a Markdown report of a run);
3. a command line in a ```` ```bash ```` block of ``README.md`` or ``docs/*.md`` that
   names the file's path;
4. a Python script in the same folder whose source names the file, or says it
   ``Writes into <the folder>/`` (``python <script>``);
5. the single JSON file of the same folder (a plot written by that run).

A committed file none of these explains stops the build with an error naming it, so
the page cannot silently omit a file.  Scripts and ``.gitignore`` files are listed as
what they are.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

FOLDERS = ("benchmarks/results", "docs/figures")
_SHA = re.compile(r"\b([0-9a-f]{7,40})\b")


class ProvenanceError(RuntimeError):
    """A committed result file whose command cannot be found."""


def _git(root: Path, *args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True,
                             timeout=30, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout


def git_commit(root: Path) -> str:
    """The short commit of the checkout at ``root``, with ``+dirty`` if tracked files
    have uncommitted changes, or ``"unknown commit"`` when git or the repository is not
    available (a source archive); shown on every page of the site."""
    short = _git(root, "rev-parse", "--short", "HEAD")
    dirty = _git(root, "status", "--porcelain", "--untracked-files=no")
    if not short or not short.strip() or dirty is None:
        return "unknown commit"
    return short.strip() + ("+dirty" if dirty.strip() else "")


def tracked_files(root: Path) -> list[str]:
    """The files git tracks under :data:`FOLDERS` (a source archive without git: the
    files on disk)."""
    out = _git(root, "ls-files", *FOLDERS)
    if out is not None:
        return sorted(out.split())
    return sorted(p.relative_to(root).as_posix() for f in FOLDERS
                  for p in (root / f).rglob("*") if p.is_file() and "__pycache__" not in p.parts)


def _short(commit: str | None) -> str:
    return commit[:7] if commit else ""


def _clean(cmd: str) -> str:
    cmd = cmd.strip().strip("`").strip()
    if re.match(r"^[\w./-]+\.py\b", cmd):
        cmd = "python " + cmd
    return cmd


def _from_self(path: Path) -> tuple[str, str] | None:
    """(command, commit) embedded in the file, or None."""
    suffix = path.suffix.lower()
    if suffix == ".json":
        try:
            meta = json.loads(path.read_text(encoding="utf-8")).get("meta", {})
        except (ValueError, AttributeError):
            return None
        if isinstance(meta, dict) and meta.get("command"):
            return _clean(meta["command"]), _short(meta.get("commit"))
    elif suffix == ".png":
        try:
            from PIL import Image
            text = dict(Image.open(path).text)
        except Exception:       # no Pillow, or not a PNG it can read: no embedded text
            return None
        for key in ("Comment", "Description"):
            m = re.match(r"(?:made|produced) by `?(.+?)`? at commit `?([0-9a-f]{7,40})",
                         text.get(key, ""), re.I)
            if m:
                return _clean(m[1]), _short(m[2])
    elif suffix in (".csv", ".md"):
        with path.open(encoding="utf-8") as fh:
            first = fh.readline()
        m = re.match(r"#?\s*(?:made|produced) by `?(.+?)`?"
                     r"(?: at commit `?([0-9a-f]{7,40})|$|\s*\()", first.strip(), re.I)
        if m:
            return _clean(m[1]), _short(m[2])
        if path.name == "PROVENANCE.md":
            text = path.read_text(encoding="utf-8")
            cmd = re.search(r"^- command: `(.+?)`", text, re.M)
            sha = re.search(r"^- commit: ([0-9a-f]{7,40})", text, re.M)
            if cmd:
                return _clean(cmd[1]), _short(sha[1] if sha else None)
    return None


def _bash_commands(root: Path) -> list[str]:
    """Every command line of the ```bash blocks of the README and docs pages
    (continuation lines joined, comments dropped)."""
    out = []
    for page in [root / "README.md", *sorted((root / "docs").glob("*.md"))]:
        if not page.exists():
            continue
        body = re.findall(r"^```bash\n(.*?)^```", page.read_text(encoding="utf-8"), re.M | re.S)
        for block in body:
            for line in block.replace("\\\n", " ").splitlines():
                line = re.sub(r"\s+#.*$", "", line).strip()
                if line and not line.startswith("#"):
                    out.append(re.sub(r"\s+", " ", line))
    return out


def command_of(rel: str, root: Path, bash: list[str]) -> tuple[str, str, str]:
    """(command, commit it records or "", how it was found) of the file ``rel``."""
    path = root / rel
    if path.name == ".gitignore":
        return "(not a result: which generated files are not committed)", "", "git"
    if path.suffix == ".py":
        return f"(a script: python {rel})", "", "script"
    found = _from_self(path)
    if found:
        return found[0], found[1], "the file"
    twin = path.with_suffix(".json")
    if twin != path and twin.exists():
        found = _from_self(twin)
        if found:
            return found[0], found[1], f"{twin.name}"
    for cmd in bash:
        if rel in cmd.split():
            return cmd, "", "the docs"
    for script in sorted(path.parent.glob("*.py")):
        source = script.read_text(encoding="utf-8")
        folder = path.parent.relative_to(root).as_posix()
        if path.name in source or f"Writes into {folder}/" in source:
            return f"python {script.relative_to(root).as_posix()}", "", script.name
    jsons = sorted(path.parent.glob("*.json"))
    if len(jsons) == 1:
        found = _from_self(jsons[0])
        if found:
            return found[0], found[1], jsons[0].name
    raise ProvenanceError(f"{rel}: no command found for this committed file (embed it in "
                          "the file, or name the file in a ```bash block of the docs, or in "
                          "the script that writes it); see docs/_ext/provenance.py")


def rows(root: Path) -> list[dict]:
    """One row per committed file: path, size, command, recorded and last commits."""
    bash = _bash_commands(root)
    out = []
    for rel in tracked_files(root):
        path = root / rel
        if not path.is_file():
            continue
        cmd, commit, how = command_of(rel, root, bash)
        last = _git(root, "log", "-1", "--format=%h", "--", rel)
        out.append({"path": rel, "size": path.stat().st_size, "command": cmd,
                    "commit": commit, "source": how, "last": (last or "").strip()})
    return out


def _size(n: int) -> str:
    return f"{n / 1024:.0f} kB" if n >= 1024 else f"{n} B"


def write_page(target: Path, root: Path) -> list[dict]:
    """Write the Markdown page ``target`` (the folder is created); return its rows."""
    table = rows(root)
    lines = ["# Committed results and figures", "",
             "Every file committed under " + " and ".join(f"`{f}/`" for f in FOLDERS)
             + ", with the command that made it. *Made at* is the commit the file "
             "records it was made at; *last changed* is the last commit that changed the "
             "file; *from* says where the "
             "command was read: the file's own provenance, a companion file, a command "
             "line of the docs, or the script that writes it. This page is generated at "
             "every build from the files themselves (`docs/_ext/provenance.py`).", ""]
    by_folder: dict[str, list[dict]] = {}
    for row in table:
        by_folder.setdefault(row["path"].rsplit("/", 1)[0], []).append(row)
    for folder in sorted(by_folder):
        lines += ["", f"## `{folder}/`", "",
                  "| file | command | made at / last changed / from |", "|---|---|---|"]
        for row in by_folder[folder]:
            name = row["path"].rsplit("/", 1)[1]
            cmd = row["command"].replace("|", "\\|")
            made = row["commit"] or "(not recorded)"
            lines.append(f"| `{name}` ({_size(row['size'])}) | `{cmd}` | {made} / "
                         f"{row['last'] or '?'} / {row['source']} |")
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return table
