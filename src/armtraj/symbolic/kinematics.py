"""SymPy kinematics of a DH table (paper Sec. II): transforms, positions, the linear Jacobian and its rate.

Nothing here is numeric; :mod:`armtraj.kinematics` lambdifies what these return.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = ["DHRow", "dh_transform", "transforms", "position", "linear_jacobian", "jacobian_rate"]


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


