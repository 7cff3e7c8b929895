"""The documentation's shell command lines are checked.

Every command of every ```` ```bash ```` block of ``README.md`` and ``docs/*.md`` (the
blocks :func:`test_docs.extract` finds; continuation lines joined, ``#`` comments
dropped, ``a && b`` taken as two commands) is checked as its kind allows, each as its
own test with the id ``FILE:LINE#N``:

* ``rollslip ...`` and ``python -m rollslip_analytic ...``: parsed by the real
  parser (``rollslip_analytic.cli.main.build_parser``), so a renamed or removed
  option, a bad value type or an unknown subcommand fails; the cheap ones
  (:data:`RUN`: ``--version`` and ``simulate``) are also run for real in a
  subprocess, in a temporary directory, and must exit 0.  The others (sweeps, maps,
  the benchmark, the property suite: minutes of work) are parsed only.
* ``python -m pip install <spec>``: the spec is ``.`` with extras that
  ``pyproject.toml`` defines.
* ``python -m pytest ...``: the paths exist, and a ``-m`` expression names only
  registered markers.
* ``python -m sphinx ...``: the documentation build, exactly the command that
  ``tests/test_docs_site.py`` runs (which is where it is checked).
* ``python <script>.py ...``: the script exists and compiles (running them is what
  they document: minutes each).
* ``NAME=value`` before a command: ``HYPOTHESIS_PROFILE`` must name a registered
  profile; any other variable fails (add a rule for it).

A command of any other form fails the test: there is no silent pass.
"""

from __future__ import annotations

import os
import py_compile
import re
import shlex
import subprocess
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import settings

from test_docs import DOC_FILES, ROOT, extract
from rollslip_analytic.cli.main import build_parser

#: Subcommands cheap enough to run for real (seconds): the first word after
#: ``rollslip``; "--version" stands for ``rollslip --version``.
RUN = ("--version", "simulate")


@dataclass(frozen=True)
class Command:
    """One command line of a bash block."""

    id: str
    env: tuple[tuple[str, str], ...]
    argv: tuple[str, ...]


def commands_of(block_source: str) -> list[list[str]]:
    """The commands of a bash block's source, each as its argv (with leading
    ``NAME=value`` words kept)."""
    out = []
    for line in block_source.replace("\\\n", " ").splitlines():
        words = shlex.split(line, comments=True)
        current: list[str] = []
        for w in words:
            if w == "&&":
                if current:
                    out.append(current)
                current = []
            else:
                current.append(w)
        if current:
            out.append(current)
    return out


def _commands() -> list[Command]:
    found = []
    for path in DOC_FILES:
        for block in extract(path, languages=("bash", "sh", "shell", "console")):
            for n, argv in enumerate(commands_of(block.source), 1):
                env = []
                while argv and re.match(r"^[A-Z_][A-Z0-9_]*=", argv[0]):
                    name, _, value = argv.pop(0).partition("=")
                    env.append((name, value))
                found.append(Command(f"{block.id}#{n}", tuple(env), tuple(argv)))
    return found


COMMANDS = _commands()


def _extras() -> set[str]:
    with open(ROOT / "pyproject.toml", "rb") as fh:
        return set(tomllib.load(fh)["project"]["optional-dependencies"])


def _markers() -> set[str]:
    with open(ROOT / "pyproject.toml", "rb") as fh:
        lines = tomllib.load(fh)["tool"]["pytest"]["ini_options"]["markers"]
    return {line.split(":", 1)[0].strip() for line in lines}


def _check_rollslip(args: list[str], tmp_path: Path) -> None:
    try:
        build_parser().parse_args(args)
    except SystemExit as exc:          # --version and --help exit 0; a bad line exits 2
        assert exc.code == 0, f"rollslip {shlex.join(args)}: the parser rejects it"
    if args and (args[0] in RUN):
        env = {**os.environ, "MPLBACKEND": "Agg",
               "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
        # run in a scratch folder (outputs land there); the repository's own input files
        # (a --load file of docs/) are copied in at the same relative path
        for a in args:
            src = ROOT / a
            if a.startswith("docs/") and src.is_file():
                (tmp_path / a).parent.mkdir(parents=True, exist_ok=True)
                (tmp_path / a).write_bytes(src.read_bytes())
        done = subprocess.run([sys.executable, "-m", "rollslip_analytic", *args], cwd=tmp_path,
                              env=env, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, (args, done.stderr[-2000:])


def _check_pip(args: list[str]) -> None:
    assert args[:2] == ["install", args[1]] and len(args) == 2, args
    m = re.fullmatch(r"\.(?:\[([\w,-]+)\])?", args[1])
    assert m, f"pip install {args[1]}: not the project ('.' with extras)"
    wanted = set(m[1].split(",")) if m[1] else set()
    assert wanted <= _extras(), (wanted - _extras(), "extras not in pyproject.toml")


def _check_pytest(args: list[str]) -> None:
    it = iter(args)
    for a in it:
        if a == "-m":
            expr = next(it)
            names = set(re.findall(r"[A-Za-z_]\w*", expr)) - {"not", "and", "or"}
            assert names <= _markers(), (expr, names - _markers())
        elif not a.startswith("-"):
            assert (ROOT / a.split("::")[0]).exists(), f"pytest path {a} does not exist"


@pytest.mark.parametrize("cmd", [pytest.param(c, id=c.id) for c in COMMANDS])
def test_command_line(cmd: Command, tmp_path):
    for name, value in cmd.env:
        assert name == "HYPOTHESIS_PROFILE", f"{cmd.id}: no rule for the variable {name}"
        settings.get_profile(value)     # raises InvalidArgument for an unknown profile
    argv = list(cmd.argv)
    assert argv, cmd.id
    if argv[0] == "rollslip":
        _check_rollslip(argv[1:], tmp_path)
    elif argv[:3] == ["python", "-m", "rollslip_analytic"]:
        _check_rollslip(argv[3:], tmp_path)
    elif argv[:3] == ["python", "-m", "pip"]:
        _check_pip(argv[3:])
    elif argv[:3] == ["python", "-m", "pytest"]:
        _check_pytest(argv[3:])
    elif argv[:3] == ["python", "-m", "sphinx"]:
        from test_docs_site import BUILD
        assert shlex.join(argv) == BUILD, (shlex.join(argv), BUILD)
    elif argv[0] == "python" and argv[1].endswith(".py"):
        script = ROOT / argv[1]
        assert script.is_file(), f"{cmd.id}: {argv[1]} does not exist"
        py_compile.compile(str(script), cfile=str(tmp_path / "x.pyc"), doraise=True)
    else:
        pytest.fail(f"{cmd.id}: no rule checks a command of this form: {shlex.join(argv)}")


def test_there_are_commands_to_check():
    """The README's install, test and command-line blocks are found (at least the
    quick start, the test command and the dozen ``rollslip`` lines)."""
    readme = [c for c in COMMANDS if c.id.startswith("README.md")]
    assert len(readme) >= 15, [c.id for c in COMMANDS]
    assert any(c.argv[:2] == ("rollslip", "simulate") for c in readme)


def test_splitting():
    """Continuations join, comments drop, ``&&`` splits, quotes hold."""
    src = ('python -m pip install ".[a,b]" && rollslip x --y 1   # c && d\n'
           "rollslip map --x omega 1 2 3 \\\n    --figure m.png\n# only a comment\n")
    assert commands_of(src) == [["python", "-m", "pip", "install", ".[a,b]"],
                                ["rollslip", "x", "--y", "1"],
                                ["rollslip", "map", "--x", "omega", "1", "2", "3",
                                 "--figure", "m.png"]]
