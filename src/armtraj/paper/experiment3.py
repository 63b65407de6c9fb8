"""Experiment III of the paper (Sec. VII): the articulated arm draws a circle, timed by a cubic.

:func:`plan` builds the task-space trajectory ``x(t) = C(theta(t))`` of
:data:`armtraj.paper.EXPERIMENT_3`; :func:`margins` reports how far the path
stays inside the arm's reach and away from its singular configurations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from armtraj.kinematics import Manipulator, articulated
from armtraj.mapping import Motion
from .data import EXPERIMENT_3, LINK_LENGTHS, Experiment3
from armtraj.path import PathTrajectory, circle_trajectory

__all__ = ["robot", "plan", "Margins", "margins"]


def robot(lengths=LINK_LENGTHS) -> Manipulator:
    """The paper's articulated arm (Sec. V: l1 = l2 = l3 = 0.3 m)."""
    return articulated(*lengths)


def plan(exp: Experiment3 = EXPERIMENT_3) -> PathTrajectory:
    """The Sec. VII circle once round from rest to rest: ``theta(t)`` cubic from ``theta0`` to ``thetaf``."""
    return circle_trajectory(exp.radius, exp.center, exp.t0, exp.tf, exp.theta0, exp.thetaf)


@dataclass(frozen=True)
class Margins:
    """Where a task-space path lies relative to the articulated arm's workspace and singularities.

    ``shoulder_distance``: ``(min, max)`` distance (m) of the end effector from
    the shoulder ``(0, 0, l1)``, to compare with the reach ``[|l2 - l3|, l2 + l3]``;
    ``axis_distance``: smallest distance (m) from the base axis (``x = y = 0``,
    the shoulder singularity); ``q3_range``: ``(min, max)`` of the elbow angle
    (rad; ``q3 = 0`` or ``pi`` is the elbow singularity);
    ``singularity_measure``: smallest :meth:`armtraj.Manipulator.singularity_measure`
    along the path (0 singular).
    """

    shoulder_distance: tuple
    reach: tuple
    axis_distance: float
    q3_range: tuple
    singularity_measure: float


def margins(arm: Manipulator, joint: Motion) -> Margins:
    """:class:`Margins` of a sampled joint motion of the articulated ``arm`` (e.g. from :func:`armtraj.task_to_joint`)."""
    if not isinstance(arm, Manipulator) or arm.kind != "articulated":
        raise ValueError("margins needs the articulated arm (armtraj.articulated())")
    if not isinstance(joint, Motion) or joint.space != "joint":
        raise ValueError("joint must be a joint-space armtraj.Motion (from task_to_joint)")
    l1, l2, l3 = arm.lengths
    x = arm.fk(joint.pos)
    d = np.linalg.norm(x - np.array([0.0, 0.0, l1]), axis=1)
    return Margins(
        shoulder_distance=(float(d.min()), float(d.max())),
        reach=(abs(l2 - l3), l2 + l3),
        axis_distance=float(np.hypot(x[:, 0], x[:, 1]).min()),
        q3_range=(float(joint.pos[:, 2].min()), float(joint.pos[:, 2].max())),
        singularity_measure=float(arm.singularity_measure(joint.pos).min()),
    )

