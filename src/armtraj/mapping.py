"""Mapping trajectories between task space and joint space, analytically (paper Secs. III-IV).

Task -> joint: ``q = IK(x)``, ``qd = J_v^-1 xd``, ``qdd = J_v^-1 (xdd - Jd_v qd)``.
Joint -> task: ``x = FK(q)``, ``xd = J_v qd``, ``xdd = J_v qdd + Jd_v qd``.
No finite differences: every derivative comes from the trajectory's
polynomials and the lambdified Jacobian and its time derivative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import Cramer, Manipulator
from .trajectory import Trajectory

__all__ = ["Motion", "task_to_joint", "joint_to_task", "sample"]


@dataclass(frozen=True, eq=False)
class Motion:
    """Sampled motion in one space: ``t`` ``(N,)`` s and ``pos``, ``vel``, ``acc`` ``(N, 3)``.

    ``space`` is ``"joint"`` (rad or m) or ``"task"`` (m).
    """

    t: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    space: str


def sample(traj: Trajectory, t, space: str) -> Motion:
    """The trajectory itself, sampled at ``t``, labelled with the ``space`` it was planned in."""
    if space not in ("joint", "task"):
        raise ValueError(f"space must be 'joint' or 'task', got {space!r}")
    t = np.asarray(t, dtype=float)
    return Motion(t, *traj.evaluate(t), space)


def _check(robot, traj):
    if not isinstance(robot, Manipulator):
        raise ValueError(f"robot must be a Manipulator, got {type(robot).__name__}")
    if traj.n_axes != 3:
        raise ValueError(f"the trajectory must have 3 axes to drive a 3-DoF arm, got {traj.n_axes}")


def task_to_joint(robot: Manipulator, traj: Trajectory, t, elbow: str = "down") -> Motion:
    """Joint positions, velocities and accelerations of a task-space trajectory at times ``t``.

    Revolute angles are unwrapped along ``t`` (when ``t`` is increasing), so a
    joint that passes +-pi stays continuous. Raises ``ValueError`` where a
    sample is out of reach or at a singular configuration.

    >>> import armtraj
    >>> arm = armtraj.articulated()
    >>> plan = armtraj.cubic([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5], tf=10)
    >>> m = task_to_joint(arm, plan, [0.0, 5.0, 10.0])
    >>> np.round(m.pos[:, 0], 4).tolist()
    [0.05, 1.5708, 3.0916]
    """
    _check(robot, traj)
    t = np.asarray(t, dtype=float)
    x, xd, xdd = traj.evaluate(t)
    q = robot.ik(x, elbow=elbow)
    if t.ndim == 1 and t.size > 1 and np.all(np.diff(t) > 0):
        for i, joint in enumerate(robot.joint_types):
            # unwrap only where atan2 jumped (|step| > pi): a cheap test, rarely true
            if joint == "R" and np.any(np.abs(np.diff(q[:, i])) > np.pi):
                q[:, i] = np.unwrap(q[:, i])
    inverse = Cramer(robot.jacobian(q))  # checked for singularity once, used twice
    qd = inverse.solve(xd)
    qdd = inverse.solve(xdd - robot.velocity_bias(q, qd))
    return Motion(t, q, qd, qdd, "joint")


def joint_to_task(robot: Manipulator, traj: Trajectory, t) -> Motion:
    """End-effector positions, velocities and accelerations of a joint-space trajectory at ``t``."""
    _check(robot, traj)
    t = np.asarray(t, dtype=float)
    q, qd, qdd = traj.evaluate(t)
    jac = robot.jacobian(q)
    x = robot.fk(q)
    xd = np.einsum("...ij,...j->...i", jac, qd)
    xdd = np.einsum("...ij,...j->...i", jac, qdd) + robot.velocity_bias(q, qd)
    return Motion(t, x, xd, xdd, "task")
