"""Write the API reference pages from the package's ``__all__`` lists.

Run by ``docs/conf.py`` at every build, so a name added to ``rollslip_analytic.__all__``
(or to the ``__all__`` of a subpackage listed in :data:`SUBPACKAGES`) appears in the
reference without editing the docs.  Writes ``<out>/api.rst`` (the grouped summary
tables) and one page per name, ``<out>/api/<dotted name>.rst``; the folder is rewritten
from scratch each time, so a removed name leaves no stale page.
"""

from __future__ import annotations

import importlib
import inspect
import shutil
import typing
from pathlib import Path
from types import ModuleType

#: The groups of the top-level names, in page order: (title, blurb, test on the
#: defining module's path below the package).  An object goes to the first group
#: whose test accepts it; an exception class always goes to "Exceptions".
GROUPS: list[tuple[str, str, tuple[str, ...]]] = [
    ("Parameters and regimes", "The model's inputs: the disk, its forcing, the regimes.",
     ("model",)),
    ("Solvers", "The exact solver, its closed forms, and the independent numerical check.",
     ("exact", "check")),
    ("Solutions", "What every solver returns: a struct of arrays of segments.",
     ("solution", "dense")),
    ("Nonlinear dynamics", "The stroboscopic map and its exact Jacobian, periodic orbits and "
     "their multipliers, Lyapunov exponents, continuation, spectra.", ("dynamics",)),
    ("The sweep store", "Sweeps committed point by point to SQLite, resumable.",
     ("studies.store",)),
    ("Studies", "Steady states, sweeps, bifurcation diagrams, attractor maps.", ("studies",)),
]
EXCEPTIONS = ("Exceptions", "What a run that cannot continue raises (bad input raises "
              "``ValueError`` before any work).")
OTHER = ("Other names", "Public names not in one of the groups above.")

#: Subpackages whose own ``__all__`` is documented too (the names not already on the
#: top level), under their full dotted path.
SUBPACKAGES = ("solution", "dense", "dynamics")


def _kind(obj: object) -> str:
    if typing.get_origin(obj) is not None:       # a type alias such as tuple[float, ...]
        return "data"
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if callable(obj):
        return "function"
    return "data"


def _page(qualname: str, obj: object) -> str:
    module, _, name = qualname.rpartition(".")
    kind = _kind(obj)
    lines = [name, "=" * len(name), "", f".. currentmodule:: {module}", ""]
    if kind == "class":
        lines.append(f".. autoclass:: {name}")
        lines.append("   :members:")
        lines.append("   :special-members: __call__")
    elif kind == "exception":
        lines += [f".. autoexception:: {name}", "   :show-inheritance:"]
    elif kind == "function":
        lines.append(f".. autofunction:: {name}")
    else:                       # a type alias or a constant: its value, written out
        value = repr(obj).replace("typing.", "")
        lines += [f".. py:data:: {name}", f"   :value: {value}", "",
                  f"   A type alias or constant: ``{value}``."]
    return "\n".join(lines) + "\n"


def _group_of(obj: object, package: str) -> tuple[str, str]:
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return EXCEPTIONS[:2]
    where = getattr(obj, "__module__", "") or ""
    rel = where[len(package) + 1:] if where.startswith(package + ".") else where
    for title, blurb, prefixes in GROUPS:
        if any(rel == p or rel.startswith(p + ".") for p in prefixes):
            return title, blurb
    return OTHER


def reference_names(package: ModuleType) -> list[str]:
    """Every dotted name the reference documents: ``package.<name>`` for each name of
    ``package.__all__``, then ``package.<sub>.<name>`` for the names of each
    :data:`SUBPACKAGES` ``__all__`` that is not documented already (the same object
    exported twice is documented once, at its first path)."""
    names = [f"{package.__name__}.{n}" for n in package.__all__]
    seen = {id(getattr(package, n)) for n in package.__all__}
    for sub in SUBPACKAGES:
        mod = importlib.import_module(f"{package.__name__}.{sub}")
        for n in getattr(mod, "__all__", ()):
            obj = getattr(mod, n)
            if id(obj) not in seen:          # one entry per object, at its first path
                seen.add(id(obj))
                names.append(f"{mod.__name__}.{n}")
    return names


def write_reference(out: Path, package: ModuleType) -> list[str]:
    """Write ``out/api.rst`` and ``out/api/*.rst``; return the documented dotted names."""
    pages = out / "api"
    if pages.exists():
        shutil.rmtree(pages)
    pages.mkdir(parents=True)
    groups: dict[tuple[str, str], list[str]] = {}
    order = [(t, b) for t, b, _ in GROUPS] + [EXCEPTIONS[:2], OTHER]
    names = reference_names(package)
    kinds: dict[str, str] = {}
    for qual in names:
        module, _, name = qual.rpartition(".")
        obj = getattr(importlib.import_module(module), name)
        kinds[qual] = _kind(obj)
        (pages / f"{qual}.rst").write_text(_page(qual, obj), encoding="utf-8")
        key = _group_of(obj, package.__name__) if module == package.__name__ else \
            (f"``{module}``", f"The rest of ``{module}.__all__``.")
        if key not in order:
            order.append(key)
        groups.setdefault(key, []).append(qual)
    head = "API reference"
    text = [head, "=" * len(head), "",
            f"Every name of ``{package.__name__}.__all__``, grouped by what it is for, then "
            "the further public names of the subpackages "
            + ", ".join(f"``{package.__name__}.{s}``" for s in SUBPACKAGES)
            + ". This page and the pages it links are generated from the ``__all__`` "
            "lists and the docstrings at every build.", ""]
    for key in order:
        if key not in groups:
            continue
        title, blurb = key
        text += [title, "-" * len(title), "", blurb, ""]
        members = groups[key]
        summarised = [q for q in members if not kinds[q] == "data"]
        if summarised:
            text += [".. autosummary::", "   :nosignatures:", ""]
            text += [f"   ~{q}" for q in summarised]
            text.append("")
        text += [f"* :py:data:`~{q}`: a type alias or constant" for q in members
                 if kinds[q] == "data"]
        text.append("")
    text += [".. toctree::", "   :hidden:", ""]
    text += [f"   api/{q}" for q in names]
    (out / "api.rst").write_text("\n".join(text) + "\n", encoding="utf-8")
    return names


def write_cli(target: Path) -> list[str]:
    """Write the command-line reference (``rollslip --help`` and every subcommand's
    ``--help``, from the real parser) as the MyST page ``target``; return the
    subcommand names."""
    import argparse
    import os

    from rollslip_analytic.cli.main import build_parser

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "90"                 # argparse wraps to the terminal width
    try:
        parser = build_parser()
        subs = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        lines = ["# Command line", "",
                 "The `rollslip` command (also `python -m rollslip_analytic`): its help and "
                 "each subcommand's, as this version's parser prints them (generated at every "
                 "build). Faults are one line on stderr with exit code 2; `--debug` shows the "
                 "traceback.", "", "```text", parser.format_help().rstrip(), "```"]
        for name, sub in subs.choices.items():
            lines += ["", f"## `rollslip {name}`", "", "```text", sub.format_help().rstrip(),
                      "```"]
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return list(subs.choices)
