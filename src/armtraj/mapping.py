"""Mapping trajectories between task space and joint space, analytically (paper Secs. III-IV).

Task -> joint: ``q = IK(x)``, ``qd = J_v^-1 xd``, ``qdd = J_v^-1 (xdd - Jd_v qd)``.
Joint -> task: ``x = FK(q)``, ``xd = J_v qd``, ``xdd = J_v qdd + Jd_v qd``.
No finite differences: every derivative comes from the trajectory's
polynomials and the lambdified Jacobian and its time derivative.

For a 6-joint arm and a pose path (:func:`armtraj.poses.pose_path`) the same
holds with the geometric Jacobian and twists: ``q`` by numeric IK seeded along
the path, ``qd = J^-1 V``, ``qdd = J^-1 (A - Jd qd)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import Cramer, Manipulator
from .poses import PosePath
from .robot import Robot
from .trajectory import Trajectory

__all__ = ["Motion", "task_to_joint", "joint_to_task", "sample"]


@dataclass(frozen=True, eq=False)
class Motion:
    """Sampled motion in one space: ``t`` ``(N,)`` s and ``pos``, ``vel``, ``acc`` ``(N, k)``.

    ``space`` is ``"joint"`` (rad or m, ``k`` joints) or ``"task"`` (m, ``k = 3``).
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
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be an armtraj Robot (armtraj.articulated(), armtraj.from_dh(...)), "
                         f"got {type(robot).__name__}")
    if not (hasattr(traj, "evaluate") and hasattr(traj, "n_axes")):
        raise ValueError(f"traj must be an armtraj trajectory (with evaluate(t) and n_axes), got {type(traj).__name__}")
    if isinstance(robot, Manipulator) and traj.n_axes != 3:
        raise ValueError(f"the trajectory must have 3 axes to drive a 3-DoF arm, got {traj.n_axes}")


def _unwrap(robot, t, q):
    if t.ndim == 1 and t.size > 1 and np.all(np.diff(t) > 0):
        for i, joint in enumerate(robot.joint_types):
            # unwrap only where atan2 jumped (|step| > pi): a cheap test, rarely true
            if joint == "R" and np.any(np.abs(np.diff(q[:, i])) > np.pi):
                q[:, i] = np.unwrap(q[:, i])
    return q


def task_to_joint(robot: Robot, traj, t, elbow: str = "down", q0=None) -> Motion:
    """Joint positions, velocities and accelerations of a task-space trajectory at times ``t``.

    Parameters
    ----------
    robot : Robot
        The paper's arms (closed-form IK, ``elbow`` chooses the branch), or
        any arm from :func:`armtraj.from_dh`.
    traj : Trajectory or PosePath
        A 3-axis trajectory of the tool point (m): for the paper's arms, or a
        3-joint arm. A :class:`armtraj.poses.PosePath`: for a 6-joint arm.
    t : array_like, shape (N,)
        Times (s), increasing for the arms solved numerically.
    elbow : {"down", "up"}
        Branch of the paper's articulated arm.
    q0 : array_like, shape (n,), optional
        Numeric IK only: first guess for the first sample (the later samples
        are seeded with the previous solution, so the branch is kept along the
        path); the nearest configuration of the seed library when ``None``.

    Returns
    -------
    Motion
        ``pos``, ``vel``, ``acc`` ``(N, n)`` in rad, rad/s, rad/s^2 (m for prismatic joints).

    Raises
    ------
    ValueError
        Where a sample is out of reach, at a singular configuration, or where
        the numeric IK loses the branch (the path passes through a singularity).

    Notes
    -----
    Revolute angles are unwrapped along ``t`` (when ``t`` is increasing), so a
    joint that passes +-pi stays continuous.

    Examples
    --------
    >>> import armtraj
    >>> arm = armtraj.articulated()
    >>> plan = armtraj.cubic([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5], tf=10)
    >>> m = task_to_joint(arm, plan, [0.0, 5.0, 10.0])
    >>> np.round(m.pos[:, 0], 4).tolist()
    [0.05, 1.5708, 3.0916]
    """
    if isinstance(traj, PosePath):
        return _pose_to_joint(robot, traj, t, q0)
    _check(robot, traj)
    if traj.n_axes != 3:
        raise ValueError(f"a task-space trajectory of the tool point must have 3 axes (x, y, z), got {traj.n_axes}")
    t = np.asarray(t, dtype=float)
    x, xd, xdd = traj.evaluate(t)
    if isinstance(robot, Manipulator):
        q = robot.ik(x, elbow=elbow)
        q = _unwrap(robot, t, q)
        inverse = Cramer(robot.jacobian(q))  # checked for singularity once, used twice
        qd = inverse.solve(xd)
        qdd = inverse.solve(xdd - robot.velocity_bias(q, qd))
        return Motion(t, q, qd, qdd, "joint")
    if robot.n != 3:
        raise ValueError(f"a 3-axis tool-point trajectory drives a 3-joint arm; {robot.name!r} has {robot.n} joints "
                         f"(give a 6-joint arm a pose path, armtraj.pose_path)")
    q = _unwrap(robot, t, _ik_along(robot, np.atleast_2d(x), None, t, q0).reshape(np.shape(x)))
    inverse = Cramer(robot.jacobian(q))
    qd = inverse.solve(xd)
    qdd = inverse.solve(xdd - robot.velocity_bias(q, qd))
    return Motion(t, q, qd, qdd, "joint")


def _ik_along(robot, P, R, t, q0):
    """IK of every sample, each seeded with the previous sample's solution (continuation)."""
    n = robot.n
    N = P.shape[0]
    q = np.empty((N, n))

    def solve(k, seed, **options):
        if R is None:
            return robot.ik_numeric(P[k], seed, return_mask=True, **options)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R[k], P[k]
        return robot.ik_pose(T, seed, return_mask=True, **options)

    qk, ok = solve(0, q0)
    if not ok:
        raise ValueError(f"no IK solution for the first sample of the path (t = {float(np.ravel(t)[0]):g} s): "
                         f"out of reach or outside the joint limits")
    q[0] = qk
    for k in range(1, N):
        qk, ok = solve(k, q[k - 1], restarts=0)
        if not ok:
            tk = float(np.ravel(t)[k])
            raise ValueError(
                f"the IK lost the path at sample {k} (t = {tk:g} s): from the previous sample's solution it "
                f"does not converge, so the path leaves the reach or the joint limits there, or passes through "
                f"a singularity where the joint rates are unbounded"
            )
        # keep revolute joints continuous: the solver wraps into (-pi, pi] or into the limits
        step = qk - q[k - 1]
        for i, j in enumerate(robot.joint_types):
            if j == "R":
                step[i] = (step[i] + np.pi) % (2 * np.pi) - np.pi
        q[k] = q[k - 1] + step
    return q


def _pose_to_joint(robot, path, t, q0):
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be an armtraj Robot, got {type(robot).__name__}")
    if robot.n != 6:
        raise ValueError(f"a pose path drives a 6-joint arm (square geometric Jacobian); {robot.name!r} has "
                         f"{robot.n} joints")
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"t must be a non-empty 1-D array of times (s), got shape {t.shape}")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        raise ValueError("t must be increasing: the IK follows the path sample by sample")
    T, V, A = path.evaluate(t)
    q = _ik_along(robot, T[:, :3, 3], T[:, :3, :3], t, q0)
    J = robot.geometric_jacobian(q)
    qd = robot.solve_jacobian(J, V)  # paper Sec. III: qd = J^-1 V, checked for singularity
    qdd = robot.solve_jacobian(J, A - robot.twist_bias(q, qd))  # qdd = J^-1 (A - Jd qd)
    return Motion(t, q, qd, qdd, "joint")


def joint_to_task(robot: Robot, traj: Trajectory, t) -> Motion:
    """End-effector positions, velocities and accelerations of a joint-space trajectory at ``t``.

    ``traj`` has one axis per joint; the result is the tool point's motion, ``(N, 3)`` in m, m/s, m/s^2.
    """
    _check(robot, traj)
    if traj.n_axes != robot.n:
        raise ValueError(f"the trajectory must have one axis per joint ({robot.n}), got {traj.n_axes}")
    t = np.asarray(t, dtype=float)
    q, qd, qdd = traj.evaluate(t)
    jac = robot.jacobian(q)
    x = robot.fk(q)
    xd = np.einsum("...ij,...j->...i", jac, qd)
    xdd = np.einsum("...ij,...j->...i", jac, qdd) + robot.velocity_bias(q, qd)
    return Motion(t, x, xd, xdd, "task")
