"""Experiment II of the paper (Sec. VI): point-to-point with waypoints, both robots, both spaces.

One place that turns :data:`armtraj.paper.EXPERIMENT_2` into trajectories
and into the numbers the chapter reports, so the book and the tests build the
same cases:

- :func:`path_points` and :func:`plan`: the paper's path points in joint or
  task space and the plan of one method through them (the single polynomial,
  LSPB through via points with or without fake waypoints, the clamped spline);
- :func:`waypoint_misses`: how far a plan passes from each path point at its
  time, in the planning space and at the end effector;
- :func:`growth_study`: oscillation and peak rates of the single polynomial and
  of the spline as waypoints are added.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .experiment1 import both_spaces, robots
from armtraj.kinematics import Manipulator
from .data import EXPERIMENT_2, Experiment2
from armtraj.trajectory import Trajectory
from armtraj import _validate
from armtraj.metrics import oscillation, waypoint_chord_deviation
from armtraj.via import lspb_via, polynomial_through, spline_through

__all__ = [
    "SPACES",
    "METHODS",
    "robots",
    "both_spaces",
    "path_points",
    "plan",
    "Miss",
    "waypoint_misses",
    "task_chord_deviation",
    "GrowthRow",
    "growth_study",
    "random_waypoints",
]

SPACES = ("joint", "task")
#: ``"lspb_fake"`` is LSPB through pseudo via points (Craig Sec. 7.3), which the paper suggests (Sec. VI-C).
METHODS = ("polynomial", "lspb", "lspb_fake", "spline")


def _check(robot, space, method=None):
    if not isinstance(robot, Manipulator):
        raise ValueError(f"robot must be a Manipulator, got {type(robot).__name__}")
    if space not in SPACES:
        raise ValueError(f"space must be one of {SPACES}, got {space!r}")
    if method is not None and method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")


def path_points(robot: Manipulator, space: str, exp: Experiment2 = EXPERIMENT_2):
    """``(times (m,), points (m, 3))`` of Sec. VI in ``space``: the end-effector points, or their IK (elbow down)."""
    _check(robot, space)
    times, x = np.asarray(exp.times, dtype=float), np.asarray(exp.points, dtype=float)
    return times, (x if space == "task" else robot.ik(x, elbow="down"))


def plan(robot: Manipulator, space: str, method: str, exp: Experiment2 = EXPERIMENT_2) -> Trajectory:
    """The Sec. VI plan of ``robot`` in ``space`` with ``method`` (one of :data:`METHODS`).

    LSPB uses the paper's acceleration limits (Sec. VI-B): 0.025 m/s^2 in task
    space, 0.05 in joint space (rad/s^2 for the articulated arm; for the
    cartesian arm's prismatic joints the same number in m/s^2). All plans
    start and end at rest.
    """
    _check(robot, space, method)
    times, pts = path_points(robot, space, exp)
    amax = exp.amax_task if space == "task" else exp.amax_joint
    if method == "polynomial":
        return polynomial_through(times, pts)
    if method == "spline":
        return spline_through(times, pts)
    return lspb_via(times, pts, amax, fake_waypoints=(method == "lspb_fake"))


@dataclass(frozen=True)
class Miss:
    """How far one plan passes from path point ``index`` at its time.

    ``planned`` is the miss vector in the planning space (m, or rad / m for
    joints), ``planned_norm`` its norm, ``end_effector`` the distance (m)
    between the end effector at that time and the point.
    """

    robot: str
    space: str
    method: str
    index: int
    time: float
    planned: np.ndarray
    planned_norm: float
    end_effector: float


def waypoint_misses(robot: Manipulator, space: str, method: str, exp: Experiment2 = EXPERIMENT_2) -> list[Miss]:
    """One :class:`Miss` per path point (start, waypoints, end) of one plan."""
    traj = plan(robot, space, method, exp)
    times, pts = path_points(robot, space, exp)
    at = traj(times)
    x_at = at if space == "task" else robot.fk(at)
    ee = np.linalg.norm(x_at - np.asarray(exp.points, dtype=float), axis=1)
    d = at - pts
    return [
        Miss(robot.kind, space, method, k, float(times[k]), d[k], float(np.linalg.norm(d[k])), float(ee[k]))
        for k in range(times.size)
    ]


def task_chord_deviation(robot: Manipulator, space: str, method: str, exp: Experiment2 = EXPERIMENT_2,
                         linear_only: bool = False, n: int = 401) -> np.ndarray:
    """Largest distance (m) of the end-effector path from the straight line between consecutive path points.

    One value per interval ``(m - 1,)``; joint-space plans are mapped by the FK.
    ``linear_only`` restricts the samples to the segments where every axis
    of the plan is linear (see :func:`armtraj.metrics.waypoint_chord_deviation`).
    """
    traj = plan(robot, space, method, exp)
    times = np.asarray(exp.times, dtype=float)
    fk = None if space == "task" else robot.fk
    return waypoint_chord_deviation(traj, times, np.asarray(exp.points, dtype=float), n=n,
                                    linear_only=linear_only, transform=fk)


@dataclass(frozen=True)
class GrowthRow:
    """Oscillation measures (:func:`armtraj.metrics.oscillation`) of one method through ``n_waypoints`` waypoints.

    ``overshoot`` (m) and the peaks are the largest over the three axes;
    ``excess_sign_changes`` is the number of velocity sign changes beyond the
    direction reversals the points themselves require, summed over the axes.
    """

    n_waypoints: int
    method: str
    overshoot: float
    excess_sign_changes: float
    peak_velocity: float
    peak_acceleration: float


def random_waypoints(n_waypoints: int, rng, exp: Experiment2 = EXPERIMENT_2, spacing: float = 10.0):
    """``n_waypoints`` waypoints drawn uniformly from the bounding box of the Sec. VI points, ``spacing`` s apart.

    Start and end are the paper's. Returns ``(times (n+2,), points (n+2, 3))``.
    """
    pts = np.asarray(exp.points, dtype=float)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    way = rng.uniform(lo, hi, size=(int(n_waypoints), 3))
    p = np.vstack([pts[0], way, pts[-1]])
    return spacing * np.arange(p.shape[0], dtype=float), p


def growth_study(ns=range(2, 9), rule: str = "zigzag", draws: int = 20, seed: int = 0) -> list[GrowthRow]:
    """The single polynomial vs the clamped spline as waypoints are added (paper Sec. VI-C).

    ``rule="zigzag"``: :func:`armtraj.paper.experiment2.zigzag_waypoints` (the paper's two
    waypoints repeated alternately, 10 s apart; ``n = 2`` is Experiment II).
    ``rule="random"``: ``draws`` sets of :func:`random_waypoints` per ``n``
    (``numpy.random.default_rng(seed + n)``), reported as medians over the draws.
    """
    if rule not in ("zigzag", "random"):
        raise ValueError(f"rule must be 'zigzag' or 'random', got {rule!r}")
    rows = []
    for n in ns:
        cases = [zigzag_waypoints(n)] if rule == "zigzag" else None
        if rule == "random":
            rng = np.random.default_rng(seed + n)
            cases = [random_waypoints(n, rng) for _ in range(int(draws))]
        for method, build in (("polynomial", polynomial_through), ("spline", spline_through)):
            vals = []
            for times, pts in cases:
                o = oscillation(build(times, pts), times, pts)
                vals.append([o["overshoot"].max(), (o["sign_changes"] - o["reversals"]).sum(),
                             o["peak_velocity"].max(), o["peak_acceleration"].max()])
            med = np.median(np.array(vals), axis=0)
            rows.append(GrowthRow(int(n), method, *(float(v) for v in med)))
    return rows


def zigzag_waypoints(n_waypoints, start=(0.2, 0.01, 0.7), end=(-0.2, 0.01, 0.5),
                     a=(0.4, 0.20, 0.5), b=(-0.2, 0.20, 0.5), spacing=10.0):
    """Experiment II extended to ``n_waypoints``: waypoints alternate ``a, b, a, ...`` every ``spacing`` s.

    The defaults are the paper's Sec. VI start, end and two waypoints (m), 10 s
    apart; with ``n_waypoints = 2`` this is exactly Experiment II.

    Returns ``(times (n+2,), points (n+2, 3))``.

    >>> t, p = zigzag_waypoints(2)
    >>> t.tolist()
    [0.0, 10.0, 20.0, 30.0]
    """
    if isinstance(n_waypoints, bool) or not isinstance(n_waypoints, (int, np.integer)) or n_waypoints < 0:
        raise ValueError(f"n_waypoints must be an integer >= 0, got {n_waypoints!r}")
    spacing = _validate.positive(spacing, "spacing")
    way = [a if k % 2 == 0 else b for k in range(int(n_waypoints))]
    pts = np.array([start, *way, end], dtype=float)
    return spacing * np.arange(pts.shape[0], dtype=float), pts
