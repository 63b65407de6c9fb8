"""The public API a user reads: every exported name documented (numpydoc), typed, and nothing paper-only in it."""

import inspect

import pytest

import armtraj

PUBLIC = sorted(n for n in armtraj.__all__ if n != "__version__")
PAPER_ONLY = {"format_poly", "parse_poly", "format_trajectory", "compare_printed", "format_comparison",
              "printed_trajectory", "EXPERIMENT_1", "FIGURES", "use_book_style"}


def _callables():
    for name in PUBLIC:
        obj = getattr(armtraj, name)
        if inspect.isclass(obj):
            yield name, obj
            for meth, fn in vars(obj).items():
                if not meth.startswith("_") and inspect.isfunction(fn):
                    yield f"{name}.{meth}", fn
                elif isinstance(fn, classmethod) and not meth.startswith("_"):
                    yield f"{name}.{meth}", fn.__func__
        elif callable(obj):
            yield name, obj


CALLABLES = dict(_callables())


def test_the_top_level_holds_the_library_only():
    assert not PAPER_ONLY & set(armtraj.__all__)
    assert not any(name.startswith("paper") for name in armtraj.__all__)
    for name in armtraj.__all__:
        assert hasattr(armtraj, name), name
    # what used to hide in submodules is exported where a user looks for it
    for name in ("PathTrajectory", "profile_peaks", "min_amax", "Samples", "concatenate", "scurve"):
        assert name in armtraj.__all__
    assert armtraj.Motion is armtraj.Samples  # the older name still imports, as an alias (not exported twice)


def test_the_library_does_not_import_the_paper():
    import subprocess
    import sys

    code = "import sys, armtraj; print(any(m.startswith('armtraj.paper') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


@pytest.mark.parametrize("name", sorted(CALLABLES))
def test_every_public_callable_has_a_numpydoc_docstring(name):
    obj = CALLABLES[name]
    doc = inspect.getdoc(obj) or ""
    assert len(doc.splitlines()[0]) > 10 if doc else False, f"{name} has no summary line"
    if inspect.isclass(obj):
        return  # the class docstring describes the object; its methods are checked one by one
    params = [p for p in inspect.signature(obj).parameters.values() if p.name not in ("self", "cls")]
    if params:
        assert "Parameters\n----------" in doc, f"{name}: no numpydoc Parameters section"
        for p in params:
            if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
                continue
            assert p.name in doc.split("Parameters\n----------", 1)[1], f"{name}: parameter {p.name} undocumented"
    ret = inspect.signature(obj).return_annotation
    if ret not in (None, "None", inspect.Signature.empty) or "return " in inspect.getsource(obj):
        assert "Returns\n-------" in doc or "Yields\n------" in doc, f"{name}: no numpydoc Returns section"


@pytest.mark.parametrize("name", sorted(n for n, o in CALLABLES.items() if inspect.isfunction(o)))
def test_every_public_function_has_type_hints(name):
    fn = CALLABLES[name]
    sig = inspect.signature(fn)
    assert sig.return_annotation is not inspect.Signature.empty, f"{name}: no return annotation"


@pytest.mark.parametrize("name", sorted(n for n, o in CALLABLES.items() if inspect.isfunction(o) or inspect.isclass(o)))
def test_every_public_parameter_has_a_type_hint(name):
    """Issue 19: type hints on every parameter of the public API, not only on returns."""
    obj = CALLABLES[name]
    fn = obj.__init__ if inspect.isclass(obj) else obj
    if inspect.isclass(obj) and fn is object.__init__:
        return  # no constructor of its own (a protocol, or built by a function)
    missing = [p.name for p in inspect.signature(fn).parameters.values()
               if p.name not in ("self", "cls") and p.annotation is inspect.Parameter.empty]
    assert not missing, f"{name}: parameters without a type hint: {missing}"


def _imported_names(code):
    """``(module, name)`` of every ``from armtraj... import name`` in ``code`` (the paper's package left out)."""
    import ast

    try:
        tree = ast.parse(code)
    except SyntaxError:  # a doctest's continuation or a notebook's magic: nothing imported there
        return []
    return [(node.module, alias.name) for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "armtraj"
            and not node.module.startswith("armtraj.paper") for alias in node.names]


def _example_imports():
    """Every name a docstring example of the library or a chapter of the book imports from armtraj, and where."""
    import doctest
    import importlib
    import json
    import pkgutil
    from pathlib import Path

    found = []
    finder = doctest.DocTestFinder()
    for info in pkgutil.walk_packages(armtraj.__path__, "armtraj."):
        if info.name.startswith("armtraj.paper"):
            continue
        for test in finder.find(importlib.import_module(info.name)):
            found += [(test.name, *imp) for ex in test.examples for imp in _imported_names(ex.source)]
    book = Path(__file__).resolve().parents[2] / "book"
    for nb in sorted(book.glob("*.ipynb")):
        for cell in json.loads(nb.read_text())["cells"]:
            if cell["cell_type"] == "code":
                found += [(nb.name, *imp) for imp in _imported_names("".join(cell["source"]))]
    return found


def test_every_name_an_example_or_chapter_imports_is_found_where_a_user_looks():
    found = _example_imports()
    assert len(found) > 50  # the walk reaches the docstrings and the chapters
    assert any(where.endswith(".ipynb") for where, _, _ in found)
    # the top level, or the models' module the top level exports (armtraj.models.ur5)
    missing = sorted({(name, module, where) for where, module, name in found
                      if not hasattr(armtraj, name) and not hasattr(armtraj.models, name)})
    assert not missing, f"imported in examples but not from armtraj: {missing}"
    assert not [name for _, _, name in found if name.startswith("_")], "an example imports a private name"
