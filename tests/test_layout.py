"""The package's layout rules, read from the source (no module is imported).

Data flow: ``model`` (parameters, forces, the switching rulebook) -> ``exact``
(the closed-form method) and ``check`` (the evidence that checks it, written
without the method) -> ``studies``, ``bench`` -> ``cli``.  ``solution`` is the
shared result type and sits just above ``model``.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

import rollslip_analytic

PKG = pathlib.Path(rollslip_analytic.__file__).parent

#: What each layer may import from the package (besides itself).  The rules of
#: the architecture: ``model`` imports nothing above it; ``check`` never imports
#: ``exact`` (and ``exact`` never ``check``), so the cross-check stays independent;
#: ``exact`` never imports ``studies`` or ``cli``; ``dynamics`` (maps, tangent dynamics)
#: sits on ``exact`` and never imports ``check``.
ALLOWED = {
    "model": set(),
    "dense": {"model"},
    "solution": {"model", "dense"},
    "exact": {"model", "dense", "solution"},
    "check": {"model", "dense", "solution"},
    "dynamics": {"model", "dense", "solution", "exact"},
    "studies": {"model", "dense", "solution", "exact", "dynamics"},
    "bench": {"model", "dense", "solution", "exact", "check", "studies", "dynamics"},
    "cli": {"model", "dense", "solution", "exact", "check", "studies", "bench", "dynamics",
            "__init__"},
    "__init__": {"model", "dense", "solution", "exact", "check", "studies", "dynamics"},
    "__main__": {"cli"},
    "_version": set(),
}
for _allowed in ALLOWED.values():
    _allowed.add("_version")

#: Longest module, in lines (the brief's ~500, with a little slack for docstrings).
MAX_LINES = 520


#: Modules still being split or rewired (issue 9); each entry is removed when fixed.
#: ``xfail(strict=True)``: an entry that already passes fails the suite, so the list
#: cannot go stale.
PENDING_IMPORTS: set = set()
PENDING_SIZE: set = set()


def _modules():
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG)
        yield path, rel.parts


def _params(pending):
    for path, parts in _modules():
        name = "/".join(parts)
        marks = [pytest.mark.xfail(strict=True, reason="issue 9: pending")] if name in pending else []
        yield pytest.param(path, parts, id=name, marks=marks)


def _layer(parts: tuple[str, ...]) -> str:
    head = parts[0]
    return head[:-3] if head.endswith(".py") else head


def _internal_imports(path: pathlib.Path, parts: tuple[str, ...]):
    """Package-internal imports of one file, as the top-level layer they land in."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = parts[:-1]  # the folders the file sits in, below the package root
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0:
                mod = node.module or ""
                if mod == "rollslip_analytic":
                    yield node.lineno, "__init__"
                elif mod.startswith("rollslip_analytic."):
                    yield node.lineno, mod.split(".")[1]
                continue
            up = node.level - 1
            if up > len(package):
                raise AssertionError(f"{path}:{node.lineno} imports above the package")
            base = list(package[:len(package) - up])
            target = base + (node.module.split(".") if node.module else [])
            if target:
                yield node.lineno, target[0]
            else:  # "from .. import x" at the root: x is a layer or a root name
                for alias in node.names:
                    yield node.lineno, alias.name if (PKG / alias.name).exists() or \
                        (PKG / f"{alias.name}.py").exists() else "__init__"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("rollslip_analytic."):
                    yield node.lineno, alias.name.split(".")[1]
                elif alias.name == "rollslip_analytic":
                    yield node.lineno, "__init__"


def test_every_module_belongs_to_a_known_layer():
    unknown = {_layer(parts) for _, parts in _modules()} - set(ALLOWED)
    assert not unknown, f"modules outside the documented layers: {sorted(unknown)}"


@pytest.mark.parametrize("path,parts", list(_params(PENDING_IMPORTS)))
def test_imports_follow_the_data_flow(path, parts):
    layer = _layer(parts)
    bad = [(line, target) for line, target in _internal_imports(path, parts)
           if target != layer and target not in ALLOWED[layer]]
    assert not bad, f"{'/'.join(parts)} ({layer}) imports {bad}"


def test_no_dynamic_imports_dodge_the_rules():
    for path, parts in _modules():
        src = path.read_text()
        assert "importlib.import_module" not in src and "__import__(" not in src, "/".join(parts)


def test_the_rule_checker_sees_a_violation(tmp_path):
    """The checker itself can fail: a check/ module importing exact/ is reported."""
    fake = tmp_path / "check" / "x.py"
    fake.parent.mkdir()
    fake.write_text("from ..exact.solver import solve\nfrom ..model import params\n")
    found = list(_internal_imports(fake, ("check", "x.py")))
    assert [t for _, t in found] == ["exact", "model"]


@pytest.mark.parametrize("path,parts", list(_params(PENDING_SIZE)))
def test_modules_stay_small(path, parts):
    n = len(path.read_text().splitlines())
    assert n <= MAX_LINES, f"{'/'.join(parts)} has {n} lines (at most {MAX_LINES})"


# ---------------------------------------------------------------- kernel reference counting
#: numpy calls that create an array (inside a compiled kernel function).
_ALLOCATING = {"empty", "zeros", "ones", "full", "array", "empty_like", "zeros_like", "copy"}


def _kernel_functions():
    """``(module, name, allocates, creates an array, returns arrays, called names)`` of
    every ``@kernel`` function of the package."""
    for path, parts in _modules():
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in tree.body:
            if not isinstance(node, ast.FunctionDef):
                continue
            kind = None
            for dec in node.decorator_list:
                if isinstance(dec, ast.Name) and dec.id == "kernel":
                    kind = False
                elif (isinstance(dec, ast.Call) and isinstance(dec.func, ast.Name)
                      and dec.func.id == "kernel"):
                    kind = any(k.arg == "allocates" and isinstance(k.value, ast.Constant)
                               and k.value.value is True for k in dec.keywords)
            if kind is None:
                continue
            creates = any(isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)
                          and isinstance(n.func.value, ast.Name) and n.func.value.id == "np"
                          and n.func.attr in _ALLOCATING for n in ast.walk(node))
            returns = node.returns is not None and "ndarray" in ast.unparse(node.returns)
            called = {n.func.id for n in ast.walk(node)
                      if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
            yield "/".join(parts), node.name, kind, creates, returns, called


def test_kernel_functions_that_allocate_say_so():
    """A kernel function compiled without reference counting (``model/jit.py``) must not
    create an array, nor take one returned by another function (it would never free it):
    such a function is declared ``@kernel(allocates=True)``; and the declaration is not
    spent where nothing is allocated (it costs a third of a segment)."""
    funcs = list(_kernel_functions())
    returning = {name for _, name, _, _, ret, _ in funcs if ret}
    assert {"_slip_rates", "_run_sums"} <= returning        # the checker sees them
    for module, name, allocates, creates, _, called in funcs:
        takes = sorted(called & returning)
        needed = creates or bool(takes)
        assert allocates == needed, (
            f"{module}: {name} {'creates an array' if creates else ''}"
            f"{' takes arrays from ' + ', '.join(takes) if takes else ''}"
            f"{'' if needed else 'allocates nothing'} but is declared "
            f"@kernel{'(allocates=True)' if allocates else ''}")
