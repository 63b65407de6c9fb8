"""SymPy rigid-body dynamics of a serial chain: the recursive Newton-Euler algorithm in link coordinates.

Nothing here is numeric; :mod:`armtraj.dynamics` lambdifies what these return.

The chain is given as its link transforms ``A_i = T_{i-1}^i(q_i)`` (the pose of link
frame ``i`` in frame ``i - 1``, a SymPy 4x4 matrix in the one joint variable ``q_i``),
so any convention that builds such transforms (standard DH today) is derived the
same way. Each joint's motion is read off its transform as a constant screw in
the link's own frame (:func:`joint_screw`), and every quantity of the recursion
is expressed in the link's own frame, where the link's inertia is constant.

The recursion is Lynch & Park, *Modern Robotics* (2017), Sec. 8.3.2 (the
Newton-Euler inverse dynamics algorithm in body twists and wrenches; Featherstone,
*Rigid Body Dynamics Algorithms* (2008), Table 5.1 is the same algorithm in
spatial vectors), written out in 3-vectors:

- forward, base to tip, with ``(R, p)`` the rotation and translation of ``A_i``
  and ``(s, u)`` the angular and linear parts of joint ``i``'s screw:
  ``w_i = R^T w_{i-1} + s qd_i``,
  ``v_i = R^T (v_{i-1} + w_{i-1} x p) + u qd_i``,
  ``dw_i = R^T dw_{i-1} + s qdd_i + (w_i x s) qd_i``,
  ``dv_i = R^T (dv_{i-1} + dw_{i-1} x p) + u qdd_i + (v_i x s + w_i x u) qd_i``,
  from ``w_0 = v_0 = dw_0 = 0`` and ``dv_0 = -g`` (gravity as an upward acceleration
  of the base: MR Sec. 8.3.2, "Newton-Euler inverse dynamics algorithm");
- backward, tip to base: the link's wrench about its origin ``G_i dV_i - ad_{V_i}^T (G_i V_i)``
  plus the child's wrench carried over by ``A_{i+1}``; ``tau_i = s . n_i + u . f_i``.

The link's spatial inertia ``G_i`` is written in the standard (barycentric)
parameters ``m``, ``h = m c`` and ``I_o`` (the inertia about the link frame's
origin), in which the dynamics are linear (Atkeson, An & Hollerbach 1986;
Khalil & Dombre 2002, Sec. 9.5); :func:`standard_parameters` converts a centre of
mass and an inertia about it by the parallel-axis theorem. A motor behind a gear
adds ``G^2 J_m qdd_i`` to joint ``i``'s torque (the Robotics Toolbox's
armature model: rotor inertia reflected through the gear ratio, its gyroscopic
coupling neglected).

The mass matrix has its own, cheaper recursion, :func:`composite_rigid_body`
(Featherstone 2008, Sec. 6.2, Table 6.2; Walker & Orin 1982, method 3): the
inertia of the links beyond each joint, accumulated tip to base, gives that
joint's column as the force its unit acceleration needs, carried down the chain.
It works in each joint's *parent* frame, where a DH joint's screw is the z-axis
(:func:`parent_screw`), so a diagonal entry is one entry of an inertia.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.core.parameters import distribute

__all__ = [
    "LinkInertia",
    "link_symbols",
    "standard_parameters",
    "joint_screw",
    "newton_euler",
    "parent_screw",
    "composite_rigid_body",
    "Program",
    "PARAMETERS_PER_LINK",
]

#: The order of one link's parameters in every generated function: ``m, h (3), I_o (6), armature``.
PARAMETERS_PER_LINK = ("m", "hx", "hy", "hz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz", "Ja")


@dataclass(frozen=True)
class LinkInertia:
    """One link's inertial parameters, in its own frame (SymPy).

    ``m`` the mass, ``h = m c`` the first moment (3x1), ``I`` the inertia about the
    link frame's origin (3x3, symmetric), ``Ja = G^2 J_m`` the armature (the motor's
    rotor inertia seen at the joint).
    """

    m: sp.Expr
    h: sp.Matrix
    I: sp.Matrix  # noqa: E741  (the inertia tensor's name in every textbook)
    Ja: sp.Expr

    @property
    def symbols(self) -> tuple:
        """The entries in :data:`PARAMETERS_PER_LINK` order."""
        I = self.I  # noqa: E741
        return (self.m, *self.h, I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2], self.Ja)


def link_symbols(n: int, prefix: str = "dyn") -> tuple[LinkInertia, ...]:
    """Symbols for the standard parameters of ``n`` links (:data:`PARAMETERS_PER_LINK`, indexed from 1).

    >>> links = link_symbols(2)
    >>> links[1].symbols[:4]
    (dyn_m2, dyn_hx2, dyn_hy2, dyn_hz2)
    """
    out = []
    for i in range(1, n + 1):
        m, hx, hy, hz, xx, xy, xz, yy, yz, zz, ja = sp.symbols(
            " ".join(f"{prefix}_{name}{i}" for name in PARAMETERS_PER_LINK), real=True
        )
        out.append(LinkInertia(m, sp.Matrix([hx, hy, hz]), sp.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]), ja))
    return tuple(out)


def standard_parameters(m, c, I_c, Jm=0, G=1) -> tuple:
    """``(m, h, I_o, Ja)`` from a mass, a centre of mass ``c`` and the inertia ``I_c`` about it.

    Parallel-axis theorem: ``h = m c``, ``I_o = I_c + m (c^T c 1 - c c^T)``; ``Ja = G^2 Jm``.

    >>> m, x = sp.symbols("m x")
    >>> _, h, I_o, _ = standard_parameters(m, sp.Matrix([x, 0, 0]), sp.zeros(3, 3))
    >>> I_o.diagonal()
    Matrix([[0, m*x**2, m*x**2]])
    """
    c = sp.Matrix(c)
    I_o = sp.Matrix(I_c) + m * ((c.T * c)[0, 0] * sp.eye(3) - c * c.T)
    return m, m * c, I_o, G**2 * Jm


def _vee(W: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])


def joint_screw(A: sp.Matrix, q: sp.Symbol) -> tuple[sp.Matrix, sp.Matrix]:
    """The screw ``(s, u)`` of a one-joint transform ``A(q)`` in the moving frame's coordinates.

    ``A^{-1} dA/dq = [[hat(s), u], [0, 0]]`` (the body twist of unit joint rate, Lynch &
    Park Sec. 3.3.2), taken at ``q = 0``. For a joint ``A = X exp([S] q) Y`` (every
    revolute and prismatic joint of DH tables and URDF) it is the same at every ``q``.

    >>> q, a = sp.symbols("q a")
    >>> A = sp.Matrix([[sp.cos(q), -sp.sin(q), 0, a * sp.cos(q)], [sp.sin(q), sp.cos(q), 0, a * sp.sin(q)],
    ...                [0, 0, 1, 0], [0, 0, 0, 1]])
    >>> s, u = joint_screw(A, q)
    >>> s.T, u.T
    (Matrix([[0, 0, 1]]), Matrix([[0, a, 0]]))
    """
    R, p = A[:3, :3], A[:3, 3]
    at0 = {q: 0}
    Rt = R.T
    W = (Rt * R.diff(q)).xreplace(at0)
    u = (Rt * p.diff(q)).xreplace(at0)
    return _vee(W).applyfunc(sp.simplify), u.applyfunc(sp.simplify)


def parent_screw(A: sp.Matrix, q: sp.Symbol) -> tuple[sp.Matrix, sp.Matrix]:
    """The screw ``(s, u)`` of a one-joint transform ``A(q)`` in the fixed (parent) frame's coordinates.

    ``dA/dq A^{-1} = [[hat(s), u], [0, 0]]`` (the space twist of unit joint rate, Lynch &
    Park Sec. 3.3.1), taken at ``q = 0``: for a joint ``A = X exp([S] q) Y`` it is
    ``Ad_X S`` at every ``q``, the axis of a standard DH row's joint, ``z``.

    >>> q, a, d = sp.symbols("q a d")
    >>> A = sp.Matrix([[sp.cos(q), -sp.sin(q), 0, a * sp.cos(q)], [sp.sin(q), sp.cos(q), 0, a * sp.sin(q)],
    ...                [0, 0, 1, d], [0, 0, 0, 1]])
    >>> s, u = parent_screw(A, q)
    >>> s.T, u.T
    (Matrix([[0, 0, 1]]), Matrix([[0, 0, 0]]))
    """
    R, p = A[:3, :3], A[:3, 3]
    at0 = {q: 0}
    W = (R.diff(q) * R.T).xreplace(at0)
    u = (p.diff(q) - W * p).xreplace(at0)
    return _vee(W).applyfunc(sp.simplify), u.applyfunc(sp.simplify)


class Program:
    """Straight-line code: named intermediate results, in the order they are computed.

    :func:`newton_euler` given a program names every vector it computes (its non-trivial
    entries become symbols ``dyn_t0, dyn_t1, ...``) and returns torques in those names, so
    the expressions stay as small as the recursion's steps instead of growing along the
    chain as trees; ``assignments`` is then the code that computes them, for
    ``lambdify(..., cse=...)``. Entries that are numbers or single symbols stay as they are
    (a zero stays a zero, and drops out of what follows).

    >>> x, y = sp.symbols("x y")
    >>> prog = Program()
    >>> prog.vector(sp.Matrix([x * y + 1, 0, x])).T
    Matrix([[dyn_t0, 0, x]])
    >>> prog.assignments
    [(dyn_t0, x*y + 1)]
    """

    def __init__(self, prefix: str = "dyn_t"):
        self.prefix = prefix
        self.assignments: list[tuple[sp.Symbol, sp.Expr]] = []

    def name(self, expr):
        """A symbol for ``expr`` (recorded), or ``expr`` itself when it is a number or a symbol."""
        expr = sp.sympify(expr)
        if expr.is_Number or expr.is_Symbol or (expr.is_Mul and len(expr.args) == 2 and expr.args[0].is_Number and expr.args[1].is_Symbol):
            return expr
        sym = sp.Symbol(f"{self.prefix}{len(self.assignments)}", real=True)
        self.assignments.append((sym, expr))
        return sym

    def vector(self, v: sp.Matrix) -> sp.Matrix:
        """``v`` (any matrix) with every non-trivial entry named."""
        return v.applyfunc(self.name)

    def needed(self, outputs) -> list[tuple[sp.Symbol, sp.Expr]]:
        """The assignments that ``outputs`` depend on, in order (the others are dropped)."""
        need = set().union(*(sp.sympify(e).free_symbols for e in outputs))
        kept = []
        for sym, expr in reversed(self.assignments):
            if sym in need:
                kept.append((sym, expr))
                need |= expr.free_symbols
        return kept[::-1]


def _named(program, v):
    return v if program is None else program.vector(v)


def _cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def newton_euler(links, screws, qd, qdd, g0, inertias, program: Program | None = None) -> list:
    """Joint torques ``[tau_1, ..., tau_n]`` of a serial chain by the recursive Newton-Euler algorithm.

    The recursion is the module docstring's (Lynch & Park 2017, Sec. 8.3.2), every
    vector in the link's own frame. Entries that are zero (a joint at rest, no
    gravity) drop out of the expressions as SymPy builds them, so the same function
    gives the gravity load and the velocity terms (and the mass matrix's columns,
    ``qd = 0``, ``g0 = 0``, ``qdd = e_j``, which :func:`composite_rigid_body` computes
    with less arithmetic).

    Parameters
    ----------
    links : sequence of sympy.Matrix, each 4x4
        ``A_i`` (the pose of frame ``i`` in frame ``i - 1``), ``i = 1..n``.
    screws : sequence of (sympy.Matrix, sympy.Matrix)
        ``(s_i, u_i)`` of each joint (:func:`joint_screw`).
    qd, qdd : sequence of sympy.Expr, length n
        Joint rates and accelerations (symbols, or 0 and 1 for a particular pass).
    g0 : sympy.Matrix, 3x1
        Gravity's acceleration in frame 0 (``(0, 0, -9.81)`` for a base z-axis up).
    inertias : sequence of LinkInertia, length n
        Each link's standard parameters in its own frame (:func:`link_symbols`).
    program : Program, optional
        Name every intermediate vector in it (for code generation); the torques are then
        expressions in those names.

    Returns
    -------
    list of sympy.Expr, length n
        N m for revolute joints, N for prismatic.

    Examples
    --------
    A pendulum of mass ``m`` at the end of a massless rod of length ``l`` about a horizontal axis:

    >>> q, qd, qdd, m, l, g = sp.symbols("q qd qdd m l g")
    >>> A = sp.Matrix([[sp.cos(q), 0, sp.sin(q), 0], [0, 1, 0, 0], [-sp.sin(q), 0, sp.cos(q), 0], [0, 0, 0, 1]])
    >>> _, h, I_o, _ = standard_parameters(m, sp.Matrix([0, 0, -l]), sp.zeros(3, 3))
    >>> link = LinkInertia(m, h, I_o, 0)
    >>> tau = newton_euler([A], [joint_screw(A, q)], [qd], [qdd], sp.Matrix([0, 0, -g]), [link])
    >>> sp.simplify(tau[0])
    l*m*(g*sin(q) + l*qdd)
    """
    # a number times a sum stays a product (SymPy would distribute it, and the recursion's
    # sums of sums of floats would grow exponentially along the chain)
    with distribute(False):
        return _newton_euler(links, screws, qd, qdd, g0, inertias, program)


def _newton_euler(links, screws, qd, qdd, g0, inertias, program):
    n = len(links)
    zero = sp.zeros(3, 1)
    w, v, dw, dv = zero, zero, zero, -sp.Matrix(g0)
    twists = []
    for i in range(n):
        A = links[i]
        R, p = A[:3, :3], A[:3, 3]
        Rt = R.T
        s, u = screws[i]
        w_new = Rt * w + s * qd[i]
        v_new = Rt * (v + _cross(w, p)) + u * qd[i]
        dw_new = Rt * dw + s * qdd[i] + _cross(w_new, s) * qd[i]
        dv_new = Rt * (dv + _cross(dw, p)) + u * qdd[i] + (_cross(v_new, s) + _cross(w_new, u)) * qd[i]
        w, v, dw, dv = (_named(program, x) for x in (w_new, v_new, dw_new, dv_new))
        twists.append((w, v, dw, dv))

    tau = [None] * n
    n_c, f_c = zero, zero  # the child's moment about its origin and force, in the child's frame
    for i in range(n - 1, -1, -1):
        w, v, dw, dv = twists[i]
        link = inertias[i]
        m, h, I = link.m, link.h, link.I  # noqa: E741
        # momentum about the origin (G V): angular I w + h x v, linear m v + w x h
        k_ang = _named(program, I * w + _cross(h, v))
        k_lin = _named(program, m * v + _cross(w, h))
        # G dV - ad_V^T (G V): (I dw + h x dv + w x k_ang + v x k_lin, m dv + dw x h + w x k_lin)
        n_i = I * dw + _cross(h, dv) + _cross(w, k_ang) + _cross(v, k_lin)
        f_i = m * dv + _cross(dw, h) + _cross(w, k_lin)
        if i + 1 < n:
            Ac = links[i + 1]
            Rc, pc = Ac[:3, :3], Ac[:3, 3]
            f_carried = _named(program, Rc * f_c)
            n_i = n_i + Rc * n_c + _cross(pc, f_carried)
            f_i = f_i + f_carried
        n_i, f_i = _named(program, n_i), _named(program, f_i)
        s, u = screws[i]
        tau[i] = (s.T * n_i)[0, 0] + (u.T * f_i)[0, 0] + link.Ja * qdd[i]
        n_c, f_c = n_i, f_i
    return tau


def _dot(a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _moved_inertia(A: sp.Matrix, body: LinkInertia, program: Program | None) -> LinkInertia:
    """``body`` (its parameters in the frame of ``A``'s child) in the parent frame: the parallel-axis theorem moved.

    With ``(R, p)`` the rotation and translation of ``A`` and ``r = R h``:
    ``h' = r + m p`` and ``I' = R I R^T + (p . (r + h')) 1 - p h'^T - r p^T``
    (``I' = R I R^T - [r][p] - [p][r] - m [p][p]`` with ``[a][b] = b a^T - (a . b) 1``).
    """
    R, p = A[:3, :3], A[:3, 3]
    m, h, I = body.m, body.h, body.I  # noqa: E741
    r = _named(program, R * h)
    h_moved = _named(program, r + m * p)
    RI = _named(program, R * I)
    sigma = _named(program, sp.Matrix([_dot(p, r + h_moved)]))[0]
    entries = {}
    for a in range(3):
        for b in range(a, 3):
            e = sum((RI[a, k] * R[b, k] for k in range(3)), sp.Integer(0)) - p[a] * h_moved[b] - r[a] * p[b]
            entries[a, b] = e + sigma if a == b else e
    upper = _named(program, sp.Matrix([entries[key] for key in sorted(entries)]))
    value = dict(zip(sorted(entries), upper))
    I_moved = sp.Matrix(3, 3, lambda a, b: value[min(a, b), max(a, b)])
    return LinkInertia(m, h_moved, I_moved, 0)


def _sum_inertia(a: LinkInertia, b: LinkInertia, program: Program | None) -> LinkInertia:
    """Two bodies' parameters in one frame, added (one rigid body: their composite)."""
    m = _named(program, sp.Matrix([a.m + b.m]))[0]
    h = _named(program, a.h + b.h)
    upper = _named(program, sp.Matrix([a.I[i, j] + b.I[i, j] for i in range(3) for j in range(i, 3)]))
    value = dict(zip([(i, j) for i in range(3) for j in range(i, 3)], upper))
    return LinkInertia(m, h, sp.Matrix(3, 3, lambda i, j: value[min(i, j), max(i, j)]), 0)


def composite_rigid_body(links, screws, inertias, program: Program | None = None) -> list:
    """The joint-space mass matrix ``M(q)`` of a serial chain by the composite-rigid-body algorithm.

    Featherstone, *Rigid Body Dynamics Algorithms* (2008), Sec. 6.2 and Table 6.2, in the
    3-vectors of :func:`newton_euler`, every quantity in the *parent* frame of a joint
    (frame ``i - 1`` for joint ``i``), where its screw ``S_i`` (:func:`parent_screw`) is
    constant and, for a DH row, the z-axis:

    - tip to base, the composite body ``B_i`` of links ``i..n`` in frame ``i - 1``: link
      ``n``'s parameters, then ``B_i = A_i (link i + B_{i+1})``, each inertia carried into
      the parent frame by the parallel-axis theorem (``I' = R I R^T + ...``);
    - column ``i``: the momentum of unit joint rate ``F = B_i S_i`` (angular ``I s + h x u``,
      linear ``m u + s x h``); ``M_ii = S_i . F + Ja_i``, then ``F`` is carried down the
      chain as a wrench (``f' = R f``, ``n' = R n + p x f'``) and ``M_ji = S_j . F`` for
      ``j < i``; the upper triangle mirrors the lower (exactly symmetric).

    The same matrix as :func:`newton_euler`'s columns (``qd = 0``, no gravity,
    ``qdd = e_j``) at about half the arithmetic, since the inertia beyond each joint is
    accumulated once instead of once per column.

    Parameters
    ----------
    links : sequence of sympy.Matrix, each 4x4
        ``A_i`` (the pose of frame ``i`` in frame ``i - 1``), ``i = 1..n``.
    screws : sequence of (sympy.Matrix, sympy.Matrix)
        ``(s_i, u_i)`` of each joint in its parent frame (:func:`parent_screw`).
    inertias : sequence of LinkInertia, length n
        Each link's standard parameters in its own frame (:func:`link_symbols`).
    program : Program, optional
        Name every intermediate quantity in it (for code generation).

    Returns
    -------
    list of list of sympy.Expr, n x n
        ``M[i][j]``, kg m^2 between revolute joints, kg between prismatic ones.

    Examples
    --------
    Two links of mass ``m`` at the ends of massless rods of length ``l`` (a planar arm;
    Spong, Hutchinson & Vidyasagar 2006, Sec. 7.4.1: ``M_11 = m l^2 + m (2 l^2 + 2 l^2 cos q2)``):

    >>> q1, q2, m, l = sp.symbols("q1 q2 m l")
    >>> def rz(q):
    ...     return sp.Matrix([[sp.cos(q), -sp.sin(q), 0, l * sp.cos(q)], [sp.sin(q), sp.cos(q), 0, l * sp.sin(q)],
    ...                       [0, 0, 1, 0], [0, 0, 0, 1]])
    >>> links = [rz(q1), rz(q2)]
    >>> bodies = [LinkInertia(*standard_parameters(m, sp.zeros(3, 1), sp.zeros(3, 3))) for _ in links]
    >>> M = composite_rigid_body(links, [parent_screw(A, q) for A, q in zip(links, (q1, q2))], bodies)
    >>> sp.Matrix(M).applyfunc(sp.trigsimp)
    Matrix([
    [l**2*m*(2*cos(q2) + 3), l**2*m*(cos(q2) + 1)],
    [  l**2*m*(cos(q2) + 1),               l**2*m]])
    """
    with distribute(False):
        return _composite_rigid_body(links, screws, inertias, program)


def _composite_rigid_body(links, screws, inertias, program):
    n = len(links)
    M = [[None] * n for _ in range(n)]
    body = inertias[n - 1]
    for i in range(n - 1, -1, -1):
        composite = _moved_inertia(links[i], body, program)  # links i..n-1 in frame i (joint i's parent)
        if i > 0:
            body = _sum_inertia(inertias[i - 1], composite, program)
        s, u = screws[i]
        m, h, I = composite.m, composite.h, composite.I  # noqa: E741
        n_f = _named(program, I * s + _cross(h, u))
        f_f = _named(program, m * u + _cross(s, h))
        M[i][i] = _dot(s, n_f) + _dot(u, f_f) + inertias[i].Ja
        for j in range(i - 1, -1, -1):  # carried into frame j, the parent of joint j
            R, p = links[j][:3, :3], links[j][:3, 3]
            f_f = _named(program, R * f_f)
            n_f = _named(program, R * n_f + _cross(p, f_f))
            sj, uj = screws[j]
            M[i][j] = M[j][i] = _dot(sj, n_f) + _dot(uj, f_f)
    return M
