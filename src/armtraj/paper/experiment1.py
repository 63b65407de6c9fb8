"""Experiment I of the paper (Sec. V): the point-to-point plans of both robots in both spaces.

One place that turns :data:`armtraj.paper.EXPERIMENT_1` into trajectories,
so the book chapter and the tests build exactly the same cases:
``plan(robot, space, method)`` gives the cubic or LSPB plan in joint or task
space, ``both_spaces`` samples a plan in its own space and maps it to the
other one analytically.
"""

from __future__ import annotations

from armtraj import _validate
from armtraj.kinematics import Manipulator, articulated, cartesian
from armtraj.mapping import Motion, joint_to_task, sample, task_to_joint
from .data import EXPERIMENT_1, LINK_LENGTHS, PRINTED_EXPERIMENT_1, Experiment1, PrintedEquations
from armtraj import Trajectory, cubic, lspb

__all__ = ["AXIS_NAMES", "SPACES", "METHODS", "robots", "plan", "both_spaces", "printed_for"]

#: Axis names the paper uses in each space.
AXIS_NAMES = {"task": ("x", "y", "z"), "joint": ("q1", "q2", "q3")}
SPACES = ("joint", "task")
METHODS = ("cubic", "lspb")


def robots(lengths=LINK_LENGTHS) -> dict[str, Manipulator]:
    """``{"articulated": ..., "cartesian": ...}`` with the paper's link lengths (Sec. V: 0.3 m each)."""
    return {"articulated": articulated(*lengths), "cartesian": cartesian(*lengths)}


def plan(robot: Manipulator, space: str, method: str, exp: Experiment1 = EXPERIMENT_1,
         x_start=None, x_end=None) -> Trajectory:
    """The Sec. V plan of ``robot`` in ``space`` (``"joint"``/``"task"``) with ``method`` (``"cubic"``/``"lspb"``).

    Start and end are the end-effector points of ``exp`` (or ``x_start``,
    ``x_end`` in m, e.g. for the paper's Fig. 14, which used other points); in
    joint space they are converted by the paper's IK (articulated arm elbow
    down, Sec. V assumptions). End velocities are zero. LSPB uses the paper's
    maximum velocities (Sec. V-B): 0.05 m/s in task space; 0.5 rad/s
    (articulated) or 0.05 m/s (cartesian) in joint space.
    """
    if not isinstance(robot, Manipulator):
        raise ValueError(f"robot must be a Manipulator, got {type(robot).__name__}")
    if space not in SPACES:
        raise ValueError(f"space must be one of {SPACES}, got {space!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    xs = _validate.as_vectors(exp.x_start if x_start is None else x_start, "x_start")
    xf = _validate.as_vectors(exp.x_end if x_end is None else x_end, "x_end")
    if xs.ndim != 1 or xf.ndim != 1:
        raise ValueError(f"x_start and x_end must be single points of shape (3,), got {xs.shape} and {xf.shape}")
    if space == "joint":
        p0, pf = robot.ik(xs, elbow="down"), robot.ik(xf, elbow="down")
        vmax = exp.joint_vmax(robot.kind)
    else:
        p0, pf, vmax = xs, xf, exp.vmax_task
    if method == "cubic":
        return cubic(p0, pf, tf=exp.tf, t0=exp.t0)
    return lspb(p0, pf, tf=exp.tf, vmax=vmax, t0=exp.t0)


def both_spaces(robot: Manipulator, traj: Trajectory, space: str, t) -> tuple[Motion, Motion]:
    """``(task_motion, joint_motion)`` of a plan made in ``space``, sampled at ``t`` (s).

    The planned space is the trajectory itself; the other comes from the
    analytic mapping (:func:`armtraj.task_to_joint` or :func:`armtraj.joint_to_task`).
    """
    if space not in SPACES:
        raise ValueError(f"space must be one of {SPACES}, got {space!r}")
    own = sample(traj, t, space)
    if space == "task":
        return own, task_to_joint(robot, traj, own.t)
    return joint_to_task(robot, traj, own.t), own


def printed_for(robot_kind: str, space: str, method: str) -> PrintedEquations:
    """The paper's printed equations (:data:`armtraj.paper.PRINTED_EXPERIMENT_1`) of one case."""
    hits = [p for p in PRINTED_EXPERIMENT_1 if (p.robot, p.space, p.method) == (robot_kind, space, method)]
    if len(hits) != 1:
        cases = sorted({(p.robot, p.space, p.method) for p in PRINTED_EXPERIMENT_1})
        raise ValueError(f"no printed equations for {(robot_kind, space, method)!r}; the paper prints {cases}")
    return hits[0]

