"""Origins of the DH frames, lambdified from the symbolic transforms (paper Sec. II).

The stick models of the book (paper Figs. 14, 15) draw the links as segments
between consecutive frame origins ``o_0^0, o_1^0, ..., o_n^0``: the fourth
column of each ``T_i^0`` in :attr:`armtraj.Manipulator.transforms_sym`
(Spong et al. 2006, Sec. 3.2; Craig 2005, Sec. 3.6). The last origin is the
end effector, so it equals :meth:`armtraj.Manipulator.fk`.
"""

from __future__ import annotations

import numpy as np

from . import _validate
from ._codegen import lambdify_entries
from .kinematics import Manipulator

__all__ = ["joint_origins"]


#: one lambdified function per DH structure (robot.kind), built on first use
_ORIGINS: dict = {}


def _origins_num(robot: Manipulator):
    """Numeric ``f(q1, q2, q3, l1, l2, l3) -> (..., n + 1, 3)`` for the robot's DH table."""
    if robot.kind not in _ORIGINS:
        q, _, _, l = robot.symbols
        frames = robot.transforms_sym
        entries = [T[i, 3] for T in frames for i in range(3)]  # o_i^0 = T_i^0[:3, 3]
        _ORIGINS[robot.kind] = lambdify_entries((*q, *l), entries, (len(frames), 3))
    return _ORIGINS[robot.kind]


def joint_origins(robot: Manipulator, q) -> np.ndarray:
    """Positions (m) of the frame origins ``o_0, o_1, o_2, o_3`` for joint vectors ``q``.

    Parameters
    ----------
    robot : Manipulator
        The arm (:func:`armtraj.articulated` or :func:`armtraj.cartesian`).
    q : array_like, shape (..., 3)
        Joint vectors, rad for revolute joints and m for prismatic ones.

    Returns
    -------
    ndarray, shape (..., 4, 3)
        ``out[..., i, :]`` is the origin of frame ``i`` in the base frame,
        ``(x, y, z)`` in m; ``out[..., 0, :]`` is the base and
        ``out[..., -1, :]`` the end effector (equal to ``robot.fk(q)``).

    Examples
    --------
    >>> import armtraj
    >>> arm = armtraj.articulated(0.3, 0.3, 0.3)
    >>> np.round(joint_origins(arm, [0.0, 0.0, 0.0]), 4)
    array([[0. , 0. , 0. ],
           [0. , 0. , 0.3],
           [0.3, 0. , 0.3],
           [0.6, 0. , 0.3]])
    """
    if not isinstance(robot, Manipulator):
        raise ValueError(f"robot must be a Manipulator (armtraj.articulated() or armtraj.cartesian()), "
                         f"got {type(robot).__name__}")
    q = _validate.as_vectors(q, "q")
    return _origins_num(robot)(q[..., 0], q[..., 1], q[..., 2], *robot.lengths)
