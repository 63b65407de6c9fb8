"""SymPy kinematics of a DH table (paper Sec. II): transforms, positions, the linear Jacobian and its rate.

Nothing here is numeric; :mod:`armtraj.kinematics` lambdifies what these return.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = ["DHRow", "dh_transform", "transforms", "position", "linear_jacobian", "jacobian_rate", "chain", "geometric_jacobian"]


@dataclass(frozen=True)
class DHRow:
    """One row of a standard DH table: ``T = Rz(theta) Tz(d) Tx(a) Rx(alpha)``.

    ``theta`` and ``d`` may contain the joint variable; ``joint`` says which of
    them moves (``"R"``: revolute, theta is the joint; ``"P"``: prismatic, d is).
    """

    theta: sp.Expr
    d: sp.Expr
    a: sp.Expr
    alpha: sp.Expr
    joint: str

    def __post_init__(self):
        if self.joint not in ("R", "P"):
            raise ValueError(f"joint must be 'R' or 'P', got {self.joint!r}")


def dh_transform(row: DHRow) -> sp.Matrix:
    """Homogeneous transform of one DH row, ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``.

    >>> q = sp.Symbol("q")
    >>> dh_transform(DHRow(q, 0, 1, 0, "R"))[:3, 3].T
    Matrix([[cos(q), sin(q), 0]])
    """
    ct, st = sp.cos(row.theta), sp.sin(row.theta)
    ca, sa = sp.cos(row.alpha), sp.sin(row.alpha)
    return sp.Matrix(
        [
            [ct, -st * ca, st * sa, row.a * ct],
            [st, ct * ca, -ct * sa, row.a * st],
            [0, sa, ca, row.d],
            [0, 0, 0, 1],
        ]
    )


def _tidy(m: sp.Matrix) -> sp.Matrix:
    """Entry-wise ``factor(trigsimp(.))``: the compact forms the paper prints, at half the cost of ``simplify``."""
    return m.applyfunc(lambda e: sp.factor(sp.trigsimp(e)))


def transforms(dh: tuple[DHRow, ...]) -> list[sp.Matrix]:
    """``[T_0^0, T_0^1, ..., T_0^n]``, simplified (paper Sec. II, DH convention)."""
    out = [sp.eye(4)]
    for row in dh:
        out.append(_tidy(out[-1] * dh_transform(row)))
    return out


def position(dh: tuple[DHRow, ...]) -> sp.Matrix:
    """End-effector position ``o_n^0`` (3x1), the fourth column of ``T_0^n``."""
    return transforms(dh)[-1][:3, 3]


def linear_jacobian(dh: tuple[DHRow, ...]) -> sp.Matrix:
    """Linear geometric Jacobian ``J_v`` (3xn) by the paper's column rules.

    Paper Sec. II: prismatic ``J_vi = z_{i-1}``; revolute
    ``J_vi = z_{i-1} x (o_n - o_{i-1})``, both read off ``T_0^{i-1}``.
    """
    ts = transforms(dh)
    o_n = ts[-1][:3, 3]
    cols = []
    for i, row in enumerate(dh):
        z, o = ts[i][:3, 2], ts[i][:3, 3]
        cols.append(z if row.joint == "P" else z.cross(o_n - o))
    return _tidy(sp.Matrix.hstack(*cols))


def jacobian_rate(jac: sp.Matrix, q: tuple[sp.Symbol, ...], qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """Time derivative ``dJ/dt = sum_k dJ/dq_k * qd_k`` along a motion ``q(t)``.

    Not passed through ``simplify``: the derivative of an already simplified
    ``J`` is compact, and simplifying it would cost more than a second per robot.
    """
    return sum((jac.diff(qk) * qdk for qk, qdk in zip(q, qd)), sp.zeros(*jac.shape))




# --- Any DH table: the full pose and the 6 x n geometric Jacobian, unsimplified -------------
#
# For tables of 6-7 joints, simplification costs minutes; common-subexpression
# elimination at lambdify time (cse=True) gives code as fast as a hand-written
# chained-matrix product, so these are left as products.


def chain(dh: tuple[DHRow, ...], base: sp.Matrix | None = None, tool: sp.Matrix | None = None):
    """``([T_0^0, T_0^1, ..., T_0^n], T_tool)``: frame poses and the tool pose, unsimplified.

    ``T_0^0 = base`` (identity when ``None``), ``T_0^i = T_0^{i-1} A_i`` with
    ``A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` (:func:`dh_transform`; Spong et al.
    2006, Sec. 3.2), and ``T_tool = T_0^n tool``.

    >>> q = sp.Symbol("q")
    >>> frames, T = chain((DHRow(q, 0, 1, 0, "R"),), tool=sp.Matrix(sp.BlockMatrix([[sp.eye(3), sp.Matrix([1, 0, 0])], [sp.zeros(1, 3), sp.ones(1, 1)]])))
    >>> T[:3, 3].T
    Matrix([[2*cos(q), 2*sin(q), 0]])
    """
    out = [sp.eye(4) if base is None else sp.Matrix(base)]
    for row in dh:
        out.append(out[-1] * dh_transform(row))
    return out, out[-1] if tool is None else out[-1] * sp.Matrix(tool)


def geometric_jacobian(dh: tuple[DHRow, ...], frames, tool_pose) -> sp.Matrix:
    """The 6 x n geometric Jacobian at the tool point, rows ``(v; omega)`` in the base frame.

    Spong et al. 2006, Sec. 4.6: revolute ``J_i = (z_{i-1} x (p - o_{i-1}); z_{i-1})``,
    prismatic ``J_i = (z_{i-1}; 0)``, with ``z_{i-1}``, ``o_{i-1}`` read off
    ``T_0^{i-1}`` and ``p`` the tool point (the convention of the Robotics
    Toolbox's ``jacob0``).

    >>> q1, q2 = sp.symbols("q1 q2")
    >>> dh = (DHRow(q1, 0, 1, 0, "R"), DHRow(q2, 0, 1, 0, "R"))
    >>> frames, T = chain(dh)
    >>> sp.simplify(geometric_jacobian(dh, frames, T)[:2, 1].T)
    Matrix([[-sin(q1 + q2), cos(q1 + q2)]])
    """
    p = tool_pose[:3, 3]
    cols = []
    for i, row in enumerate(dh):
        z, o = frames[i][:3, 2], frames[i][:3, 3]
        if row.joint == "P":
            cols.append(sp.Matrix.vstack(z, sp.zeros(3, 1)))
        else:
            cols.append(sp.Matrix.vstack(z.cross(p - o), z))
    return sp.Matrix.hstack(*cols)
