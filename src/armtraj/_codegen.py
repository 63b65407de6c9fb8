"""Numeric code from SymPy expressions: the one place that calls ``sympy.lambdify``.

Every numeric function of armtraj comes from here (STYLE: symbolic once,
numeric from it). Entries are lambdified one by one and assembled into an
array here, so constant entries broadcast over samples (a lambdified
``Matrix`` with constant entries does not, under numpy 2).

A disk cache keeps the generated source of every cached function, so a new
Python process reuses it instead of deriving and lambdifying again (deriving a
6-7 joint arm's kinematics takes a few tenths of a second of CPU, after SymPy's import;
loading its code takes milliseconds):

- :func:`lambdify_entries` with ``cache=True`` keys the entry by the
  expressions themselves (``srepr``);
- :func:`cached_entries` keys it by a caller's description of what the
  expressions are (e.g. a DH table), so the SymPy derivation, and even
  ``import sympy``, only happen on a miss;
- :func:`cached_lambdify` is the cached counterpart of plain ``sympy.lambdify``;
- :func:`keyed_lambdify`, under all of them, keys the generated function by a name and
  ``build() -> (args, expr)`` derives it only on a miss;
- :func:`scalar_function` runs a generated function on plain Python floats (``math.sqrt``,
  small integer powers as products), for the scalar arithmetic of small problems;
- :func:`float_rows` is the one rule by which a few samples (at most :data:`FLOAT_MAX`) of the
  kinematics' and the dynamics' generated code run on plain floats instead of arrays.

The cache lives in ``$ARMTRAJ_CACHE_DIR``, else ``$XDG_CACHE_HOME/armtraj``,
else ``~/.cache/armtraj``; ``ARMTRAJ_CACHE=0`` turns it off. Every entry is
one Python module named by a SHA-256 of its key together with the armtraj,
SymPy and NumPy versions, a hash of the package's own source (so an edited derivation
is never served stale) and :data:`CODEGEN_VERSION`; it is written atomically
(temporary file, then ``os.replace``) and carries a checksum of its body, so a
truncated or edited entry is regenerated, never executed half-written. When the
directory cannot be written, the code is used from memory only.
"""

from __future__ import annotations

import ast
import hashlib
from functools import lru_cache
import importlib.util
import inspect
import math
import os
import tempfile
import textwrap
import types
from importlib import metadata
from pathlib import Path
from typing import Callable

import numpy as np

__all__ = ["keyed_lambdify", "lambdify_entries", "cached_entries", "cached_lambdify", "scalar_function", "cache_dir", "CODEGEN_VERSION"]

#: Bumped whenever the generated code or a derivation feeding the cache changes meaning.
CODEGEN_VERSION = "2"

#: What every generated module starts with: the namespace ``lambdify(..., "numpy")`` gives its code.
_PRELUDE = (
    "import numpy\n"
    "from numpy import *\n"
    "from numpy.linalg import *\n"
    "from functools import reduce\n"
    "I = 1j\n"
)

_MEMO: dict[str, Callable] = {}


def cache_dir() -> Path | None:
    """The cache directory, or ``None`` when ``ARMTRAJ_CACHE=0`` turns the cache off.

    ``$ARMTRAJ_CACHE_DIR``, else ``$XDG_CACHE_HOME/armtraj``, else ``~/.cache/armtraj``.
    """
    if os.environ.get("ARMTRAJ_CACHE", "1").strip().lower() in ("0", "false", "no", "off"):
        return None
    explicit = os.environ.get("ARMTRAJ_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "armtraj"


@lru_cache(maxsize=None)
def _source_hash() -> str:
    """SHA-256 of the package's own source (the library, not ``armtraj.paper``), read once per process.

    A derivation that changes (a SymPy expression edited in ``armtraj.symbolic``, a key's ``derive``
    rewritten) changes this hash, so a stale cache entry is never served: no version to bump by hand.
    """
    return _tree_hash(Path(__file__).resolve().parent)


def _tree_hash(root: Path) -> str:
    """SHA-256 (16 hex digits) of every ``*.py`` under ``root``, names and contents, but those under ``paper/``."""
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        if "paper" in path.relative_to(root).parts:
            continue
        h.update(path.relative_to(root).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


@lru_cache(maxsize=None)
def _versions() -> str:
    out = [f"source={_source_hash()}"]
    for dist in ("armtraj", "sympy", "numpy"):
        try:
            out.append(f"{dist}={metadata.version(dist)}")
        except metadata.PackageNotFoundError:  # pragma: no cover - source checkout without metadata
            out.append(f"{dist}=?")
    return ";".join(out)


def _digest(key: str) -> str:
    return hashlib.sha256(f"{CODEGEN_VERSION}|{_versions()}|{key}".encode()).hexdigest()[:40]


def _body_checksum(body: str) -> str:
    return hashlib.sha256(body.encode()).hexdigest()


def _load(path: Path, digest: str) -> Callable | None:
    """The generated function stored at ``path``, or ``None`` if it is missing or corrupt."""
    try:
        text = path.read_text()
        header, body = text.split("\n", 1)
        tag, stored_digest, checksum = header.split()
        if tag != "#armtraj-codegen" or stored_digest != digest or checksum != _body_checksum(body):
            return None
        spec = importlib.util.spec_from_file_location(f"armtraj_codegen_{digest}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)  # byte-compiled once into __pycache__ beside it
        return module._lambdifygenerated
    except Exception:  # any damage (unreadable, truncated, bad syntax): regenerate
        return None


def _store(directory: Path, digest: str, source: str) -> Path | None:
    """Write ``source`` atomically as ``<digest>.py``; ``None`` if the directory is not writable."""
    body = _PRELUDE + source
    text = f"#armtraj-codegen {digest} {_body_checksum(body)}\n{body}"
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{digest}.", suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        path = directory / f"{digest}.py"
        os.replace(tmp, path)
        return path
    except OSError:
        return None


def keyed_lambdify(key: str, build: Callable[[], tuple], lambdify: Callable | None = None) -> Callable:
    """The generated function for ``key``: from memory, else from the disk cache, else built and stored.

    Parameters
    ----------
    key : str
        A description that determines the function completely (two different
        functions must never share a key); with the versions of the module
        docstring it names the cache entry.
    build : callable
        ``build() -> (args, expr)``, called only on a miss: where the SymPy
        derivation happens.
    lambdify : callable, optional
        ``lambdify(args, expr) -> function`` on a miss; default
        ``sympy.lambdify(args, expr, "numpy", cse=True)``. A caller with its
        own common-subexpression elimination passes it here and keeps the
        same cache (and a key of its own).

    Returns
    -------
    callable
        What ``lambdify(*build())`` returns, or the same code loaded from the
        cache (the loaded copy, when its code names only what the prelude
        provides).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> f = keyed_lambdify("doctest: 3 x + 1", lambda: ((x,), 3 * x + 1))
    >>> f(2.0)
    7.0
    """
    digest = _digest(key)
    if digest in _MEMO:
        return _MEMO[digest]
    directory = cache_dir()
    path = directory / f"{digest}.py" if directory is not None else None
    fn = _load(path, digest) if path is not None else None
    if fn is None:
        fn = (lambdify or _lambdify)(*build())
        if directory is not None:
            stored = _store(directory, digest, inspect.getsource(fn))
            loaded = _load(stored, digest) if stored is not None else None
            # the stored code must name only what the prelude provides: use the loaded copy,
            # the one every later process runs, when it is complete
            if loaded is not None and set(fn.__code__.co_names) <= set(loaded.__globals__):
                fn = loaded
    _MEMO[digest] = fn
    return fn


def _lambdify(args, expr):
    import sympy as sp

    return sp.lambdify(args, expr, "numpy", cse=True)


#: The numpy functions a generated function may call to run on plain floats (:func:`float_code`): ``math``'s,
#: which give numpy's float64 results here (libm's; tests/lib/test_codegen.py compares the two paths).
_MATH = {"sin": math.sin, "cos": math.cos, "sqrt": math.sqrt}

#: The float path's one threshold (:func:`float_rows`), for the kinematics (:func:`_assemble`: poses, Jacobians) and
#: the dynamics (:func:`armtraj._dynamics_codegen.robot_function`) alike: at most this many samples run on plain
#: Python floats, one sample at a time, instead of on arrays. Each numpy operation costs about 0.5 us whatever its
#: size below a few hundred samples, a float operation some 30-50 ns per sample, so the float path's time grows with
#: the samples and the arrays' hardly does. Chosen where the two cross on the arms' code: CPU time of floats over
#: arrays (medians of paired, alternating repeats) for ``fk``, ``jacobian``, ``inverse_dynamics`` and
#: ``path_torque_coefficients`` of the UR5 and Panda URDFs and the Puma 560 crosses 1 between 22 and 36 samples,
#: the kinematics no lower than the dynamics; at 24 the worst of them (the UR5's torque coefficients) is about 1.09
#: times the arrays' time, and at 4 samples every one 0.2-0.5. (The paper's 3-joint arms, a few dozen operations,
#: cross lower: 8-14 samples for the articulated arm; the Cartesian arm's trivial code never gains: a few us.)
FLOAT_MAX = 24

_F64 = np.dtype(np.float64)


def float_code(fn: Callable) -> Callable | None:
    """The generated function ``fn`` on plain floats (``math``'s ``sin``, ``cos`` and ``sqrt`` for numpy's), or None
    when its code names any other function: the same arithmetic, operation by operation, on Python floats."""
    names = set(fn.__code__.co_names)
    if not names <= _MATH.keys():
        return None
    return types.FunctionType(fn.__code__, {**{k: _MATH[k] for k in names}, "__builtins__": {}}, fn.__name__,
                              fn.__defaults__)


def _float_columns(values, lead, size):
    """Each value as a list of ``size`` floats (:func:`float_rows`), or None unless every value is a float (a 0-d
    float64 array counts) or a float64 array of shape ``lead``."""
    cols = []
    flat = len(lead) == 1  # the common case: its tolist is already flat (a reshape costs as much again)
    for v in values:
        if type(v) is float:
            cols.append([v] * size)
        elif type(v) is np.ndarray and v.shape == lead and (v.dtype is _F64 or v.dtype == _F64):
            cols.append(v.tolist() if flat else v.reshape(size).tolist())
        elif isinstance(v, float) or (isinstance(v, np.ndarray) and v.dtype == _F64 and not v.shape):
            cols.append([float(v)] * size)
        else:
            return None
    return cols


def float_rows(scalar: Callable | None, values: tuple, lead: tuple, size: int, tail: tuple = ()) -> np.ndarray | None:
    """The float path of generated code: ``(size, entries)``, ``scalar`` called on each sample of ``values``.

    The one rule by which the kinematics (:func:`_assemble`) and the dynamics
    (:func:`armtraj._dynamics_codegen.robot_function`) run on plain floats: ``None`` (take the arrays' path) unless
    there is float code, ``0 < size <= FLOAT_MAX``, and every value is a float or a float64 array of shape ``lead``;
    ``None`` too when a float operation raises where numpy would return a NaN or an inf (``math.sqrt(-1.0)``).

    Parameters
    ----------
    scalar : callable or None
        The generated code on floats (:func:`float_code`), or None when it has none.
    values : sequence
        The generated code's arguments: floats, or float64 arrays of shape ``lead``.
    lead : tuple of int
        The samples' shape.
    size : int
        ``prod(lead)``: the number of samples.
    tail : tuple of float
        Arguments after ``values`` that every sample shares (Python floats: a robot's constants), passed as they are
        (no column of ``size`` copies each: the dynamics take ~80 of them).

    Returns
    -------
    ndarray, shape (size, entries), or None
        Row ``i``: the entries of sample ``i`` (``lead`` in C order).

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> f = float_code(sp.lambdify((x, y), [x * y, sp.sqrt(x)], "numpy"))
    >>> float_rows(f, (np.array([1.0, 4.0]), 2.0), (2,), 2).tolist()
    [[2.0, 1.0], [8.0, 2.0]]
    >>> float_rows(f, (np.array([1.0, -4.0]), 2.0), (2,), 2) is None  # math.sqrt(-4.0) raises: numpy's NaN instead
    True
    """
    if scalar is None or not 0 < size <= FLOAT_MAX:
        return None
    if tail and not set(map(type, tail)) <= {float}:  # anything else takes the columns' rule
        values, tail = (*values, *tail), ()
    cols = _float_columns(values, lead, size)
    if cols is None:
        return None
    try:
        return np.array([scalar(*row, *tail) for row in zip(*cols)], dtype=float)
    except (ValueError, ZeroDivisionError, OverflowError):  # a NaN or inf numpy would return
        return None


def sample_major(out: np.ndarray, shape: tuple, lead: tuple) -> np.ndarray:
    """The ``(*lead, *shape)`` view of an entry-major buffer ``out`` (``(prod(shape), prod(lead))``, C order): each
    entry one contiguous run over the samples, as both paths of generated code fill it."""
    k, m = len(shape), len(lead)
    return out.reshape(shape + lead).transpose(tuple(range(k, k + m)) + tuple(range(k)))


def _assemble(f, shape) -> Callable:
    """``numeric(*values) -> array (..., *shape)`` from ``f`` returning a flat list of entries: the float path
    (:func:`float_rows`) for a few samples, else numpy's."""
    shape = tuple(shape)
    scalar = float_code(f)

    def numeric(*values):
        # the samples' shape (the values' shapes broadcast; floats are ()): read without np.shape's dispatch on the
        # arrays and floats the callers pass (a dozen values per call: a tenth of a few-sample call's time)
        shapes = {v.shape if type(v) is np.ndarray else () if type(v) is float else np.shape(v) for v in values}
        shapes.discard(())
        lead = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)
        size = math.prod(lead)
        rows = float_rows(scalar, values, lead, size)
        if rows is not None:
            out = np.empty((rows.shape[1], size))
            out[...] = rows.T
            return sample_major(out, shape, lead)
        entries = f(*values)
        # entry-major buffer: every entry is one contiguous run over the samples
        out = np.empty((len(entries),) + lead)
        for i, e in enumerate(entries):
            out[i] = e
        return sample_major(out, shape, lead)

    return numeric


def _srepr_key(args, expr) -> str:
    import sympy as sp

    return f"{sp.srepr(tuple(args))}|{sp.srepr(expr)}"


def lambdify_entries(args, exprs, shape, cache: bool = False):
    """Numeric ``f(*args) -> array (..., *shape)`` from a flat list of SymPy entries.

    Each entry is lambdified (``cse=True``) and the array is assembled here, so
    constant entries broadcast over the samples (a lambdified ``Matrix`` with
    constant entries does not, under numpy 2).

    Parameters
    ----------
    args : sequence of sympy.Symbol
        The arguments, in call order.
    exprs : iterable of sympy.Expr
        ``prod(shape)`` entries, row-major.
    shape : tuple of int
        Shape of one result.
    cache : bool
        Reuse the generated code across processes (module docstring), keyed by
        ``srepr`` of ``args`` and ``exprs``.

    Returns
    -------
    callable
        ``f(*values)``: each value a scalar or an array, all broadcast together
        to ``lead``; returns an array of shape ``lead + shape``.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> f = lambdify_entries((x,), [x, 2 * x, 1, 0], (2, 2))
    >>> f(np.array([1.0, 3.0])).shape
    (2, 2, 2)
    >>> f(np.array([1.0, 3.0]))[1].tolist()
    [[3.0, 6.0], [1.0, 0.0]]
    """
    exprs = list(exprs)
    if cache:
        f = keyed_lambdify("entries|" + _srepr_key(args, exprs), lambda: (args, exprs))
    else:
        f = _lambdify(args, exprs)
    return _assemble(f, shape)


def cached_entries(key: str, build: Callable[[], tuple], shape, lambdify: Callable | None = None) -> Callable:
    """:func:`lambdify_entries` with the disk cache, keyed by ``key`` instead of the expressions.

    Parameters
    ----------
    key : str
        A description that determines the expressions completely (e.g. the DH
        table and what is derived from it, with the derivation's version). Two
        different expressions must never share a key.
    build : callable
        ``build() -> (args, exprs)``, called only on a cache miss: this is
        where the SymPy derivation happens.
    shape : tuple of int
        Shape of one result.
    lambdify : callable, optional
        As for :func:`keyed_lambdify`: ``lambdify(*build())``. With it ``build`` may return more than
        ``(args, exprs)`` (``armtraj._dynamics_codegen.lambdify_program`` takes ``(args, exprs,
        assignments)``: straight-line code instead of expanded expressions).

    Returns
    -------
    callable
        As :func:`lambdify_entries`.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> f = cached_entries("doctest: x, x^2", lambda: ((x,), [x, x**2]), (2,))
    >>> f(np.array([2.0, 3.0])).tolist()
    [[2.0, 4.0], [3.0, 9.0]]
    """
    return _assemble(keyed_lambdify("keyed|" + str(key), lambda: _as_list(build()), lambdify), shape)


def _as_list(built):
    args, exprs, *rest = built
    return (args, list(exprs), *rest)


def cached_lambdify(args, expr) -> Callable:
    """``sympy.lambdify(args, expr, "numpy", cse=True)``, its code reused across processes.

    Parameters
    ----------
    args : sequence of sympy.Symbol or nested sequences of them
        As for ``sympy.lambdify``.
    expr : sympy.Expr or (nested) list of them
        As for ``sympy.lambdify``; the result has the same nesting.

    Returns
    -------
    callable
        The same function ``sympy.lambdify`` returns (same results, same
        nesting), loaded from the cache when this ``(args, expr)`` was seen before.

    Examples
    --------
    >>> import sympy as sp
    >>> a, b = sp.symbols("a b")
    >>> f = cached_lambdify((a, b), [a + b, a * b])
    >>> f(2.0, 3.0)
    [5.0, 6.0]
    """
    return keyed_lambdify("plain|" + _srepr_key(args, expr), lambda: (args, expr))


# --- plain-float execution of generated code ------------------------------------------------------


class _Products(ast.NodeTransformer):
    """``x**2``, ``x**3``, ``x**4`` as products and ``x**(-1.0)`` as ``1.0 / x``, for a plain name ``x``.

    A float ``**`` is a call of C ``pow`` (about four multiplications' time in CPython);
    code that ``lambdify(..., cse=True)`` generates is mostly such powers of its arguments
    and ``cse`` temporaries. The values agree to within an ulp or two.
    """

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if not (isinstance(node.op, ast.Pow) and isinstance(node.left, ast.Name)):
            return node
        e = node.right
        if isinstance(e, ast.UnaryOp) and isinstance(e.op, ast.USub) and isinstance(e.operand, ast.Constant):
            k = -e.operand.value
        elif isinstance(e, ast.Constant):
            k = e.value
        else:
            return node
        if type(k) not in (int, float) or k not in (2, 3, 4, -1):
            return node
        name = node.left.id

        def x():
            return ast.Name(name, ast.Load())

        def mul(a, b):
            return ast.BinOp(a, ast.Mult(), b)

        if k == -1:
            return ast.copy_location(ast.BinOp(ast.Constant(1.0), ast.Div(), x()), node)
        if k == 4:
            return ast.copy_location(mul(mul(x(), x()), mul(x(), x())), node)
        out = mul(x(), x())
        return ast.copy_location(out if k == 2 else mul(out, x()), node)


def _products(fn):
    """The code of ``fn`` with :class:`_Products` applied (its own code if its source is not available)."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(fn)))
    except (OSError, TypeError, SyntaxError):  # pragma: no cover - generated code keeps its source
        return fn.__code__
    module = compile(ast.fix_missing_locations(_Products().visit(tree)), fn.__code__.co_filename, "exec")
    for const in module.co_consts:
        if isinstance(const, types.CodeType) and const.co_name == fn.__name__:
            return const
    return fn.__code__  # pragma: no cover


def scalar_function(fn: Callable, owner: str = "armtraj") -> Callable:
    """A generated function ``fn`` (made for numpy) as plain-float code.

    Its only global is ``sqrt`` (``math.sqrt``); small integer powers of names
    are products (:class:`_Products`). For callers that plan a few axes with
    Python floats, where numpy's per-call overhead would dominate.

    Parameters
    ----------
    fn : callable
        From :func:`keyed_lambdify` or ``sympy.lambdify(..., "numpy")``, using no numpy function but ``sqrt``.
    owner : str
        Named in the error when ``fn`` needs more than ``sqrt``.

    Returns
    -------
    callable
        The same signature and results, on floats.
    """
    names = set(fn.__code__.co_names)
    if not names <= {"sqrt"}:
        raise RuntimeError(f"{owner}: generated code uses {sorted(names)}; only sqrt is provided")
    return types.FunctionType(_products(fn), {"sqrt": math.sqrt, "__builtins__": {}}, fn.__name__, fn.__defaults__)
