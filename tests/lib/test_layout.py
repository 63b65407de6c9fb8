"""The layout issue 19 asks for, held: a test module per library module, no module over 800 lines, no function over 120.

The rule for the test module's name: ``src/armtraj/<a>/<b>.py`` is tested in
``tests/lib/test_<a>_<b>.py`` (a leading underscore dropped: ``_polynomial.py`` ->
``test_polynomial.py``; a package's ``__init__.py`` -> ``test_<package>.py``), and
``src/armtraj/paper/<x>.py`` in ``tests/paper/test_<x>.py`` (``paper/plots/<x>.py`` ->
``tests/paper/test_plots_<x>.py``). The test module must name the module it tests (imports
it, or names its dotted path), so an empty file does not count. A package ``__init__.py`` that
defines nothing (it only re-exports its submodules' names) needs none of its own.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src" / "armtraj"
MODULES = sorted(p for p in SRC.rglob("*.py") if p.name != "_version.py" and p.relative_to(SRC).as_posix() != "__init__.py")

#: the source lines a module may hold (comments and docstrings included) and the code lines a function may hold
MODULE_LINES, FUNCTION_LINES = 800, 120


def expected_test(module: Path) -> Path:
    """The test module the rule names for ``module`` (a path under src/armtraj)."""
    parts = list(module.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    parts = [p.lstrip("_") for p in parts]
    if parts[0] == "paper" and len(parts) > 1:
        return ROOT / "tests" / "paper" / f"test_{'_'.join(parts[1:])}.py"
    return ROOT / "tests" / "lib" / f"test_{'_'.join(parts)}.py"


def dotted(module: Path) -> str:
    parts = list(module.relative_to(SRC.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _names_module(text: str, name: str) -> bool:
    """Whether a test module's source imports ``name`` or names its dotted path."""
    package, _, leaf = name.rpartition(".")
    tree = ast.parse(text)
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == name or node.module.startswith(name + "."):
                return True
            if node.module == package and any(a.name == leaf for a in node.names):
                return True
        if isinstance(node, ast.Import) and any(a.name == name or a.name.startswith(name + ".") for a in node.names):
            return True
    return name in text


def defines_code(module: Path) -> bool:
    """Whether a module defines a function or class (a package ``__init__`` that only re-exports does not)."""
    tree = ast.parse(module.read_text())
    return any(isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)) for node in tree.body)


TESTED = [p for p in MODULES if p.name != "__init__.py" or defines_code(p)]


@pytest.mark.parametrize("module", TESTED, ids=lambda p: p.relative_to(SRC).as_posix())
def test_every_module_has_its_test_module_and_it_names_the_module(module):
    test = expected_test(module)
    assert test.exists(), f"{module.relative_to(ROOT)} has no test module: expected {test.relative_to(ROOT)}"
    assert _names_module(test.read_text(), dotted(module)), (
        f"{test.relative_to(ROOT)} does not import or name {dotted(module)}")


def _code_lines(node: ast.AST, lines: list[str]) -> int:
    """Lines of a function that hold code: its span without blank lines, comments and its docstring."""
    body = node.body
    start = body[0].end_lineno if (body and isinstance(body[0], ast.Expr)
                                   and isinstance(getattr(body[0], "value", None), ast.Constant)
                                   and isinstance(body[0].value.value, str)) else node.lineno
    span = lines[start:node.end_lineno]
    return sum(1 for s in span if s.strip() and not s.strip().startswith("#"))


@pytest.mark.parametrize("module", MODULES, ids=lambda p: p.relative_to(SRC).as_posix())
def test_no_module_over_800_lines_and_no_function_over_120(module):
    text = module.read_text()
    lines = text.splitlines()
    assert len(lines) <= MODULE_LINES, f"{module.relative_to(ROOT)} has {len(lines)} lines (at most {MODULE_LINES})"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = _code_lines(node, lines)
            assert n <= FUNCTION_LINES, f"{module.relative_to(ROOT)}:{node.lineno} {node.name}() has {n} code lines"


def test_the_rule_maps_known_modules_as_the_docstring_says():
    assert expected_test(SRC / "_polynomial.py") == ROOT / "tests/lib/test_polynomial.py"
    assert expected_test(SRC / "timing" / "__init__.py") == ROOT / "tests/lib/test_timing.py"
    assert expected_test(SRC / "timing" / "passes.py") == ROOT / "tests/lib/test_timing_passes.py"
    assert expected_test(SRC / "paper" / "plots" / "beyond.py") == ROOT / "tests/paper/test_plots_beyond.py"
    assert expected_test(SRC / "paper" / "data.py") == ROOT / "tests/paper/test_data.py"
    assert dotted(SRC / "timing" / "__init__.py") == "armtraj.timing"
    assert not defines_code(SRC / "symbolic" / "__init__.py") and defines_code(SRC / "scurve" / "__init__.py")
    assert not _names_module("import numpy\n", "armtraj.frames")
    assert _names_module("from armtraj import frames\n", "armtraj.frames")
