"""The generated code of :mod:`armtraj.dynamics`: the derivations per robot, lambdified and cached.

For each robot (keyed by its table: :attr:`armtraj.Robot._key`) and each of the four
functions (``tau``, ``M``, ``g``, ``h``), SymPy runs a recursion on the robot's own link
transforms (the transforms are checked to multiply to the robot's frames first): the
recursive Newton-Euler algorithm for ``tau``, ``g`` and ``h``
(:func:`armtraj.symbolic.dynamics.newton_euler`), the composite-rigid-body algorithm for
``M`` (:func:`armtraj.symbolic.dynamics.composite_rigid_body`: about half the arithmetic of
one Newton-Euler pass per column, 1,450 operations instead of 2,900 for a 7-joint arm).
The result is lambdified with the recursion's own straight-line code as its common
subexpressions (:func:`lambdify_program`: plain ``cse=True`` takes minutes on 7 joints),
each intermediate freed after its last use, and the code is kept in the disk cache of
:mod:`armtraj._codegen`, so a later process loads it without importing SymPy.
:func:`robot_function` assembles the generated entries into arrays over the samples'
leading axes, a chunk of samples at a time (a few samples on plain floats, by the one rule of
:func:`armtraj._codegen.float_rows`); :func:`link_parameters` turns each link's
mass, centre of mass, inertia and motor into the standard parameters the generated code
takes.

The link inertials are arguments of the generated code, not part of it: one
derivation serves every set of inertials of an arm.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import TYPE_CHECKING, Callable

import numpy as np

from . import _codegen
from ._codegen import cached_entries, float_code, sample_major

if TYPE_CHECKING:  # annotations only: armtraj.robot imports armtraj.dynamics, which imports this module
    from .robot import Robot

__all__ = ["link_parameters", "robot_function", "lambdify_program"]

#: Version of the derivation: part of every cache key.
_DERIVATION = "dynamics-rnea-crba-3"

#: Samples per call of the generated code: a few thousand keep its live intermediates (at most ~140 arrays for
#: 7 joints, each freed after its last use: :func:`_freeing`) in the CPU's cache.
_CHUNK = 2048



@lru_cache(maxsize=None)
def link_parameters() -> Callable:
    """``f(m, cx, cy, cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz, Jm, G) -> (..., 11)`` from :func:`armtraj.symbolic.dynamics.standard_parameters`."""

    def build():
        import sympy as sp

        from .symbolic.dynamics import standard_parameters

        args = sp.symbols("m cx cy cz Ixx Ixy Ixz Iyy Iyz Izz Jm G", real=True)
        m, cx, cy, cz, xx, xy, xz, yy, yz, zz, Jm, G = args
        I_c = sp.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        m, h, I_o, Ja = standard_parameters(m, sp.Matrix([cx, cy, cz]), I_c, Jm, G)
        return args, [m, *h, I_o[0, 0], I_o[0, 1], I_o[0, 2], I_o[1, 1], I_o[1, 2], I_o[2, 2], Ja]

    return cached_entries(f"{_DERIVATION}|standard-parameters", build, (11,))



# --- the derivation, per robot --------------------------------------------------------------------


def _link_transforms(robot: Robot) -> list:
    """``[A_1, ..., A_n]``: each link frame's pose in the previous one (SymPy, in ``q_i``).

    The robot's own ``link_transforms_sym``: its chain's joints
    (:func:`armtraj.symbolic.chain.link_transforms`; the paper's arms give their DH forms in
    ``l_i``). Their product must be the robot's frames (checked by :func:`_check_chain`).

    Numbers of the rotations within ``SNAP_TOL`` of an integer are that integer (:func:`_snapped`): a URDF's
    ``rpy`` of ``pi / 2`` leaves ``cos(pi / 2) = 6.1e-17`` in its rotations and ``1.0`` in its axes, which
    would otherwise each cost an array operation in every generated function (about a tenth of the Panda's).
    The translations (lengths) are kept as they are, as :func:`armtraj.dh_rows.snapped` keeps them.
    """
    out = []
    for A in robot.link_transforms_sym:  # the rotations only: a length of 1e-250 m is the arm's size in its unit
        A = A.copy()
        A[:3, :3] = _snapped(A[:3, :3])
        out.append(A)
    return out


#: Numbers in the link transforms this close to an integer are taken for it (:func:`_link_transforms`): far
#: below the 1e-10 to which the links must multiply to the robot's frames, and to which the dynamics agree with
#: pinocchio's.
SNAP_TOL = 1e-14


def _snapped(A):
    """``A`` with every number within ``SNAP_TOL`` of an integer replaced by that integer (exactly)."""
    import sympy as sp

    reps = {}
    for f in A.atoms(sp.Float):
        r = round(float(f))
        if abs(float(f) - r) <= SNAP_TOL:
            reps[f] = sp.Integer(r)
    return A.xreplace(reps) if reps else A


def _check_chain(robot: Robot, links: list) -> None:
    """The links multiply to the robot's own frames (at a seeded random configuration), or ``ValueError``.

    Checked against the robot's numeric kinematics: the origins of frames ``1..n`` and the
    orientation of frame ``n``.
    """
    import sympy as sp

    q, _, psyms = robot.symbols
    # prismatic travel on the arm's own scale (a travel of ~1 on an arm of 1e-20 m would swamp its lengths)
    values = np.random.default_rng(0).uniform(-1.0, 1.0, robot.n) * np.where(
        np.array(list(robot.joint_types)) == "P", robot.scale, 1.0)
    at = {qi: sp.Float(float(v)) for qi, v in zip(q, values)}
    at.update({s: sp.Float(robot.params[s.name]) for s in psyms})
    T = robot.base
    origins = []
    for A in links:
        T = T @ np.array(A.xreplace(at).evalf(), dtype=float)
        origins.append(T[:3, 3])
    theirs = robot.joint_origins(values)[1 : robot.n + 1]
    flange = robot.pose(values) @ np.linalg.inv(robot.tool)
    if not (np.allclose(origins, theirs, rtol=0, atol=1e-10 * robot.scale) and np.allclose(T[:3, :3], flange[:3, :3], rtol=0, atol=1e-10)):
        raise ValueError(
            f"robot {robot.name!r}: its link transforms do not multiply to its frames; this chain is not supported "
            f"by armtraj.dynamics (give the robot link_transforms_sym)"
        )


def _symbols(robot: Robot):
    import sympy as sp

    from .symbolic.dynamics import link_symbols

    q, qd, params = robot.symbols
    n = robot.n
    qdd = sp.symbols(f"qdd1:{n + 1}", real=True)
    g = sp.symbols("dyn_gx dyn_gy dyn_gz", real=True)
    inertias = link_symbols(n)
    P = [s for link in inertias for s in link.symbols]
    return q, qd, qdd, g, tuple(params), inertias, P


@lru_cache(maxsize=8)
def _derivation(robot: Robot):
    """The robot's links, screws (in each link's frame and in its parent's) and symbols, and gravity in frame 0
    (SymPy): shared by the four derivations."""
    import sympy as sp

    from .symbolic.dynamics import joint_screw, parent_screw

    q, qd, qdd, g, params, inertias, P = _symbols(robot)
    links = _link_transforms(robot)
    _check_chain(robot, links)
    screws = {"moving": [joint_screw(A, qi) for A, qi in zip(links, q)],
              "parent": [parent_screw(A, qi) for A, qi in zip(links, q)]}
    R_base = robot.transforms_sym[0][:3, :3]
    g0 = R_base.T * sp.Matrix(g)  # world -> frame 0
    return links, screws, g0, (q, qd, qdd, g, params, inertias, P)


def _build(robot: Robot, what: str):
    """``(args, entries, assignments)`` of one generated function: ``tau``, ``M`` (n x n), ``g``, ``h`` or
    ``path`` (3 x n: a path's torque coefficients ``M q'``, ``M q'' + C(q, q') q'`` and ``g(q)``, with ``q'`` and
    ``q''`` in the places of ``qd`` and ``qdd``).

    The entries are expressions in the names of a :class:`armtraj.symbolic.dynamics.Program`
    whose ``assignments`` compute them (the link transforms' entries, then every vector of
    the recursion).
    """
    from .symbolic.dynamics import Program

    links, screws, g0, symbols = _derivation(robot)
    program = Program()
    links = [program.vector(A) for A in links]  # each transform's entries computed once
    args, entries = _entries(what, robot.n, links, screws, g0, symbols, program)
    return args, entries, program.needed(entries)


def _entries(what, n, links, screws, g0, symbols, program):
    """``(args, entries)`` of ``what``: :func:`armtraj.symbolic.dynamics.newton_euler` passes, or for ``M``
    :func:`armtraj.symbolic.dynamics.composite_rigid_body`."""
    import sympy as sp

    from .symbolic.dynamics import composite_rigid_body, newton_euler

    q, qd, qdd, g, params, inertias, P = symbols

    def rnea(qd, qdd, g0):
        return newton_euler(links, screws["moving"], qd, qdd, g0, inertias, program=program)

    zeros, none = [sp.Integer(0)] * n, sp.zeros(3, 1)
    if what == "tau":
        return (*q, *qd, *qdd, *g, *params, *P), rnea(qd, qdd, g0)
    if what == "g":
        return (*q, *g, *params, *P), rnea(zeros, zeros, g0)
    if what == "h":
        return (*q, *qd, *params, *P), rnea(qd, zeros, none)
    if what == "path":  # a = M q', b = M q'' + C(q, q') q', c = g(q): three passes sharing the link transforms
        return (*q, *qd, *qdd, *g, *params, *P), (rnea(zeros, qd, none) + rnea(qd, qdd, none)
                                                   + rnea(zeros, zeros, g0))
    if what == "M":  # the composite-rigid-body recursion: about half the arithmetic of n Newton-Euler passes
        M = composite_rigid_body(links, screws["parent"], inertias, program=program)
        return (*q, *params, *P), [e for row in M for e in row]
    raise AssertionError(what)


def fold_zeros(built: tuple, zero: tuple) -> tuple:
    """``(args, entries, assignments)`` (:func:`_build`) with the arguments at the positions ``zero`` set to 0.

    Each assignment in turn: a product with a zero factor vanishes, a zero term leaves its sum, and an
    assignment that becomes a number or a copy of a name is substituted where it is used; the assignments no
    entry needs any more are dropped. The same function of the other arguments (up to the order of a sum's
    remaining terms), with less arithmetic: a URDF's links carry their centres of mass on one axis and diagonal
    inertias, the arms no armature (the UR5's torque coefficients: about half the operations).
    """
    if not zero:
        return built
    import sympy as sp

    args, entries, assignments = built
    reps = {args[i]: sp.Integer(0) for i in zero}
    code = []
    for sym, expr in assignments:
        e = sp.sympify(expr).xreplace(reps)
        if e.is_Number or e.is_Symbol:
            reps[sym] = e
        else:
            code.append((sym, e))
    entries = [sp.sympify(e).xreplace(reps) for e in entries]
    need = set().union(*(_free(e) for e in entries))
    kept = []
    for sym, e in reversed(code):
        if sym in need:
            kept.append((sym, e))
            need |= e.free_symbols
    return args, entries, kept[::-1]


def lambdify_program(args: tuple, entries: list, assignments: list) -> Callable:
    """``sympy.lambdify(args, entries, "numpy", cse=...)`` with the recursion's own straight-line code as the CSE.

    The recursion's expressions share their subexpressions as a graph, which as a tree grows
    exponentially along the chain: ``sympy.cse`` (its canonical order sorts by tree size) and
    ``lambdify`` (it walks the tree first) take minutes for 7 joints, and ``cse(order="none")``
    gave wrong results on such a graph here (SymPy 1.14). The derivation names its
    intermediate vectors instead (:class:`armtraj.symbolic.dynamics.Program`); ``sympy.cse``
    then shares what is common within them (small trees: the canonical order is cheap), and
    ``lambdify`` prints the two as one straight-line function.
    """
    import sympy as sp

    exprs = [e for _, e in assignments] + list(entries)
    common, reduced = sp.cse(exprs)
    # cse's names placed just before the first expression that needs them (they may use program names)
    defs, code, placed = dict(common), [], set()

    def place(symbols):
        for x in sorted(symbols & defs.keys() - placed, key=lambda t: t.name):
            if x not in placed:
                place(defs[x].free_symbols)
                placed.add(x)
                code.append((x, defs[x]))

    k = len(assignments)
    for (sym, _), expr in zip(assignments, reduced[:k]):
        place(expr.free_symbols)
        code.append((sym, expr))
    outputs = reduced[k:]
    for expr in outputs:
        place(expr.free_symbols)
    return sp.lambdify(args, outputs, "numpy", cse=lambda _: (_freeing(code, outputs), outputs), printer=_printer())


def _printer():
    """lambdify's NumPy printer, but a sum starts with a term that needs no negation of an array.

    SymPy prints ``-a*b + c*d`` as written, and Python computes ``(-a)*b``: one more array
    operation. A positive term first (else one with a numeric coefficient, which Python
    folds into the constant: ``-0.5*a``) gives ``c*d - a*b``: the same sum, reordered.
    """
    from sympy.printing.numpy import NumPyPrinter

    class _Printer(NumPyPrinter):
        def _as_ordered_terms(self, expr, order=None):
            terms = super()._as_ordered_terms(expr, order)
            for test in (lambda t: not t.could_extract_minus_sign(),
                         lambda t: t.is_Number or (t.is_Mul and t.args[0].is_Number and t.args[0] != -1)):
                k = next((k for k, t in enumerate(terms) if test(t)), None)
                if k is not None:
                    return [terms[k], *terms[:k], *terms[k + 1:]]
            return terms

    # the settings lambdify gives its own printer for the "numpy" namespace
    return _Printer({"fully_qualified_modules": False, "inline": True, "allow_unknown_functions": True,
                     "user_functions": {}})


def _freeing(code: list, outputs: list) -> list:
    """``code`` with ``(name, None)`` (lambdify's ``del name``) after each intermediate's last use.

    An array freed as soon as it is dead is the one the next operation's result reuses, so
    the function's working set is what is live at once (a few dozen arrays) instead of every
    intermediate it ever computed (about a thousand for 7 joints): it stays in the CPU's
    cache, and each operation costs about half as much.
    """
    kept = set().union(*(_free(e) for e in outputs))
    last = {}
    for k, (_, expr) in enumerate(code):
        for x in _free(expr):
            last[x] = k
    dead = {}
    for x, k in last.items():
        if x not in kept:
            dead.setdefault(k, []).append(x)
    assigned, out = set(), []
    for k, (sym, expr) in enumerate(code):
        out.append((sym, expr))
        assigned.add(sym)
        out.extend((x, None) for x in sorted(dead.get(k, ()), key=lambda t: t.name) if x in assigned)
    return out


def _free(expr) -> set:
    """The free symbols of ``expr`` (a SymPy expression, or a number)."""
    return getattr(expr, "free_symbols", set())


def _generated(key: str, build: Callable) -> Callable:
    """The generated code of ``build() -> (args, entries, assignments)``: :func:`armtraj._codegen.keyed_lambdify`
    (its memory and disk cache, key digest, atomic write and checksum) with :func:`lambdify_program` as the
    lambdify, the recursion's own straight-line code instead of ``cse=True``."""
    return _codegen.keyed_lambdify("dynamics|" + key, build, lambdify=lambdify_program)


def _zero_d(consts: tuple, last: dict) -> list:
    """The constants (gravity, parameters, inertials: Python floats) as 0-d arrays: numpy multiplies an array by one
    in about 0.9 of the time it takes with a Python float (no weak-scalar promotion to resolve; the same float64
    arithmetic). ``last`` holds the previous call's: the same constants are converted once."""
    got = last.get(consts)
    if got is None:
        last.clear()
        got = last[consts] = [np.array(a, dtype=float) for a in consts]
    return got


@lru_cache(maxsize=64)
def robot_function(robot: Robot, what: str, zero: tuple = ()) -> Callable:
    """``f(lead, *args) -> (*lead, n)`` or ``(*lead, n, n)``: the generated code of ``_build(robot, what)``.

    ``zero``: positions in ``args`` of constants (gravity, parameters, inertials) that the caller passes as exactly
    zero: they are folded into the code (:func:`fold_zeros`), which then ignores those arguments.

    Assembled here for arguments whose leading shape is known (the generic assembly of
    :func:`armtraj._codegen.cached_entries` asks every one of the ~10 n scalar parameters
    for its shape on every call); at most :data:`armtraj._codegen.FLOAT_MAX` samples run on plain floats by the
    kinematics' rule (:func:`armtraj._codegen.float_rows`), more on arrays, a chunk at a time.
    """
    n = robot.n
    shape = (n, n) if what == "M" else (3, n) if what == "path" else (n,)
    key = f"{_DERIVATION}|{what}|{robot._key}" + (f"|zero {','.join(map(str, zero))}" if zero else "")
    raw = _generated(key, lambda: fold_zeros(_build(robot, what), zero))
    # M's strict lower triangle is a copy of its upper one (the same expressions), made once after the chunks
    below, above = np.tril_indices(n, -1) if what == "M" else (np.array([], dtype=int),) * 2
    below, above = below * n + above, above * n + below
    written = np.setdiff1d(np.arange(math.prod(shape)), below).tolist()

    scalar = float_code(raw)
    last = {}  # the last call's constants as 0-d arrays (_zero_d)
    ncols = n * {"tau": 3, "path": 3, "h": 2}.get(what, 1)  # the joint columns come first, then the constants
    mirror = below.size > 0

    def numeric(lead, *args):
        size = math.prod(lead)
        out = np.empty((math.prod(shape), size))
        # a few samples: plain floats, by the kinematics' rule (looked up in _codegen: one rule, one place)
        rows = _codegen.float_rows(scalar, args[:ncols], lead, size, args[ncols:])
        if rows is not None:
            out[written] = rows[:, written].T
        else:
            cols = [a.reshape(size) if isinstance(a, np.ndarray) else np.full(size, float(a)) for a in args[:ncols]]
            consts = _zero_d(args[ncols:], last)
            for start in range(0, max(size, 1), _CHUNK):  # chunks whose temporaries stay in the CPU's cache
                part = slice(start, start + _CHUNK)
                entries = raw(*(cols if size <= _CHUNK else [a[part] for a in cols]), *consts)
                for i in written:
                    out[i, part] = entries[i]
        if mirror:
            out[below] = out[above]
        return sample_major(out, shape, lead)

    return numeric
