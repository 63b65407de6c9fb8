"""Quantities the book reports about a robot or a plan (paper Sec. III): singularities, cost.

Numbers only; the figures are drawn by :mod:`armtraj.paper.plots`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from armtraj.kinematics import Manipulator

__all__ = ["WorkspaceGrid", "manipulability_grid", "OperationCount", "operation_counts"]


@dataclass(frozen=True, eq=False)
class WorkspaceGrid:
    """``|det J_v|`` over a vertical section of the workspace.

    ``r`` ``(nr,)`` and ``z`` ``(nz,)`` in m span the section through the z
    axis (``r`` is the signed horizontal distance along the x axis); ``value``
    ``(nz, nr)`` is a masked array, masked where the point is out of reach.
    """

    r: np.ndarray
    z: np.ndarray
    value: np.ma.MaskedArray
    measure: str


def manipulability_grid(robot: Manipulator, r, z, elbow="down", measure="det") -> WorkspaceGrid:
    """Singularity measure of ``robot`` over the x-z section at ``y = 0``.

    ``measure="det"`` gives ``|det J_v|`` (m^3 for the articulated arm);
    ``"ratio"`` the scale-free volume ratio of
    :meth:`Manipulator.singularity_measure`. Unreachable points are masked, not
    NaN: the mask says which they are.
    """
    if measure not in ("det", "ratio"):
        raise ValueError(f"measure must be 'det' or 'ratio', got {measure!r}")
    r, z = np.asarray(r, dtype=float), np.asarray(z, dtype=float)
    if r.ndim != 1 or z.ndim != 1:
        raise ValueError(f"r and z must be 1-D, got shapes {r.shape} and {z.shape}")
    R, Z = np.meshgrid(r, z)
    x = np.stack([R, np.zeros_like(R), Z], axis=-1)
    reach = robot.reachable(x)
    value = np.zeros(R.shape)
    q = robot.ik(x[reach], elbow=elbow)
    value[reach] = robot.manipulability(q) if measure == "det" else robot.singularity_measure(q)
    return WorkspaceGrid(r, z, np.ma.masked_array(value, ~reach), measure)


@dataclass(frozen=True)
class OperationCount:
    """Arithmetic and function operations per sample (SymPy ``count_ops`` of the expressions)."""

    joint_plan: int
    task_plan: int
    parts: tuple

    @property
    def ratio(self) -> float:
        return self.task_plan / self.joint_plan


def operation_counts(robot: Manipulator, degree: int = 3) -> OperationCount:
    """Operations per sample to feed a controller joint positions, velocities and accelerations.

    Joint-space plan: evaluate three polynomials of ``degree`` and their two
    derivatives (Horner: ``2 * degree`` operations each). Task-space plan: the
    same in x, y, z, plus IK, ``J_v`` and ``dJ_v/dt`` (counted on the SymPy
    expressions) and two 3x3 solves (counted as 2 * 28 flops, LU without
    pivoting) and one matrix-vector product (15; two mat-vec products when
    ``J_v`` is constant): paper Sec. IV, "we need to
    perform an additional activity of converting x, y, z to q1, q2, q3 using IK
    at every time-step".
    """
    poly = 3 * sum(2 * d for d in (degree, degree - 1, degree - 2))
    ik = int(sp.count_ops(robot.ik_sym()))
    jac = int(sp.count_ops(robot.jacobian_sym))
    rate = int(sp.count_ops(robot.jacobian_rate_sym))
    q = set(robot.symbols[0])
    constant_jacobian = not (robot.jacobian_sym.free_symbols & q)
    # a constant J_v (cartesian arm) is a fixed linear map: two mat-vec products
    solve = 2 * 15 if constant_jacobian else 2 * 28 + 15
    parts = (("polynomials", poly), ("IK", ik), ("J_v", jac), ("dJ_v/dt", rate), ("solves", solve))
    return OperationCount(poly, sum(v for _, v in parts), parts)


def singular_curves(robot: Manipulator, n: int = 361) -> dict:
    """Where ``det J_v = 0`` crosses the x-z section at ``y = 0``, as ``{label: (r, z)}`` (m).

    Articulated arm (``det J_v = l2 l3 sin q3 (l2 cos q2 + l3 cos(q2 + q3))``):
    the z axis (``r = 0``, wrist point above the base) and the stretched /
    folded elbow (``sin q3 = 0``: the spheres of radius ``l2 + l3`` and
    ``|l2 - l3|`` around the shoulder). The cartesian arm has none.
    """
    if robot.kind != "articulated":
        return {}
    l1, l2, l3 = robot.lengths
    a = np.linspace(0, 2 * np.pi, n)
    curves = {"z axis (x = y = 0)": (np.zeros(2), np.array([l1 - (l2 + l3), l1 + (l2 + l3)]))}
    curves["elbow stretched (|o3 - o1| = l2 + l3)"] = ((l2 + l3) * np.cos(a), l1 + (l2 + l3) * np.sin(a))
    if abs(l2 - l3) > 0:
        curves["elbow folded (|o3 - o1| = |l2 - l3|)"] = (abs(l2 - l3) * np.cos(a), l1 + abs(l2 - l3) * np.sin(a))
    return curves
