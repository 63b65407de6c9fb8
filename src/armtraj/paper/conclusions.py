"""The paper's conclusions (Sec. VIII) beside the evidence the book computes for them.

Each ``*_evidence`` function recomputes, from the experiments' parameters and
armtraj's generators, the numbers behind one group of claims (nothing is
read from another chapter); :func:`evidence` turns them into
:class:`Evidence` rows: the claim (the paper's words), where the book shows it,
what was measured, and whether it holds by a stated criterion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import experiment1 as ex1
from . import experiment2 as ex2
from .data import EXPERIMENT_1, EXPERIMENT_2
from armtraj.trajectory import Trajectory
from armtraj.metrics import acceleration_jumps, oscillation
from armtraj.via import lspb_via, polynomial_through, spline_through

from .experiment2 import zigzag_waypoints

__all__ = [
    "Evidence",
    "singularity_evidence",
    "characteristic_curve_evidence",
    "cartesian_evidence",
    "waypoint_evidence",
    "growth_evidence",
    "smoothness_evidence",
    "evidence",
]

HOLDS, PARTLY, FAILS, UNTESTED = "holds", "holds in part", "does not hold", "not tested"


@dataclass(frozen=True)
class Evidence:
    """One conclusion of the paper and the book's evidence for it."""

    claim: str
    where: str
    measured: str
    verdict: str


def _grid(t0, tf, n=10001):
    return np.linspace(t0, tf, n)


def singularity_evidence() -> dict[str, dict[str, float]]:
    """Experiment I, articulated arm: peak ``|q1'|`` of the task-space and joint-space plans (rad/s).

    Returns ``{method: {"task": peak, "joint": peak, "accel_task": ..., "accel_joint": ...}}``
    for the cubic and the LSPB, sampled every 1 ms.
    """
    arm = ex1.robots()["articulated"]
    t = _grid(EXPERIMENT_1.t0, EXPERIMENT_1.tf)
    out = {}
    for method in ex1.METHODS:
        _, jt = ex1.both_spaces(arm, ex1.plan(arm, "task", method), "task", t)
        _, jj = ex1.both_spaces(arm, ex1.plan(arm, "joint", method), "joint", t)
        out[method] = {
            "task": float(np.abs(jt.vel[:, 0]).max()),
            "joint": float(np.abs(jj.vel[:, 0]).max()),
            "accel_task": float(np.abs(jt.acc).max()),
            "accel_joint": float(np.abs(jj.acc).max()),
        }
    return out


def characteristic_curve_evidence() -> dict[str, dict[str, float]]:
    """How far each plan's *other* space departs from the planned curve type (Experiment I, articulated arm).

    For a task-space plan: the largest difference (rad) between its joint
    motion and the same-method plan made in joint space between the same end
    joints (the "characteristic curve" the joints would follow if planned
    there). For a joint-space plan: the largest difference (m) between its
    end-effector motion and the task-space plan between the same end points.
    Both are zero in the planned space by construction.
    """
    arm = ex1.robots()["articulated"]
    t = _grid(EXPERIMENT_1.t0, EXPERIMENT_1.tf)
    out = {}
    for method in ex1.METHODS:
        task_plan, joint_plan = ex1.plan(arm, "task", method), ex1.plan(arm, "joint", method)
        _, q_of_task = ex1.both_spaces(arm, task_plan, "task", t)
        x_of_joint, _ = ex1.both_spaces(arm, joint_plan, "joint", t)
        out[method] = {
            "joint_departure_rad": float(np.abs(q_of_task.pos - joint_plan(t)).max()),
            "task_departure_m": float(np.abs(x_of_joint.pos - task_plan(t)).max()),
        }
    return out


def cartesian_evidence() -> dict[str, float]:
    """Experiment I and II, cartesian arm: ``max |FK(q_joint plan(t)) - x_task plan(t)|`` (m), per method.

    For LSPB in Experiment I both spaces use 0.05 (the paper's limits); in
    Experiment II the joint-space plan is made with the task-space limit
    0.025 m/s^2 so that the comparison is like for like.
    """
    cart = ex1.robots()["cartesian"]
    t = _grid(EXPERIMENT_1.t0, EXPERIMENT_1.tf)
    out = {}
    for method in ex1.METHODS:
        x_joint, _ = ex1.both_spaces(cart, ex1.plan(cart, "joint", method), "joint", t)
        x_task = ex1.plan(cart, "task", method)(t)
        out[f"experiment I, {method}"] = float(np.abs(x_joint.pos - x_task).max())
    t2 = _grid(EXPERIMENT_2.times[0], EXPERIMENT_2.times[-1], 3001)
    times, q = ex2.path_points(cart, "joint")
    for method, build in (("polynomial", polynomial_through), ("lspb", lambda a, b: lspb_via(a, b, EXPERIMENT_2.amax_task))):
        x_joint = cart.fk(build(times, q)(t2))
        x_task = ex2.plan(cart, "task", method)(t2)
        out[f"experiment II, {method}"] = float(np.abs(x_joint - x_task).max())
    return out


def waypoint_evidence() -> dict[str, float]:
    """Experiment II: largest end-effector miss (m) of the waypoints, plain LSPB and with fake waypoints, all plans."""
    robots = ex2.robots()
    out = {}
    for method in ("lspb", "lspb_fake", "polynomial", "spline"):
        out[method] = max(m.end_effector for k, r in robots.items() for s in ex2.SPACES
                          for m in ex2.waypoint_misses(r, s, method))
    return out


def growth_evidence(ns=(2, 8), amax: float = EXPERIMENT_2.amax_task) -> dict[str, dict[int, dict[str, float]]]:
    """Zigzag waypoints (:func:`armtraj.paper.experiment2.zigzag_waypoints`): overshoot (m), peak ``|v|`` (m/s) and ``|a|`` (m/s^2).

    For the single polynomial, the clamped spline and LSPB through the via
    points (with ``amax``), at each ``n`` in ``ns``.
    """
    out = {"polynomial": {}, "spline": {}, "lspb": {}}
    for n in ns:
        times, pts = zigzag_waypoints(n)
        for method, traj in (("polynomial", polynomial_through(times, pts)), ("spline", spline_through(times, pts)),
                             ("lspb", lspb_via(times, pts, amax))):
            o = oscillation(traj, times, pts)
            out[method][int(n)] = {"overshoot": float(o["overshoot"].max()),
                                   "peak_velocity": float(o["peak_velocity"].max()),
                                   "peak_acceleration": float(o["peak_acceleration"].max())}
    return out


def _linear_share(traj: Trajectory) -> float:
    """Fraction of the duration on segments where every axis moves at constant velocity."""
    lin = sum(s.t_end - s.t_start for s in traj.segments if np.all(s.coeffs[:, :-2] == 0))
    return float(lin / (traj.tf - traj.t0))


def smoothness_evidence() -> dict[str, dict[str, float]]:
    """Experiment II task-space plans: segments, acceleration jumps at segment joints (m/s^2), constant-velocity share."""
    arm = ex2.robots()["articulated"]
    out = {}
    for method in ex2.METHODS:
        traj = ex2.plan(arm, "task", method)
        jumps = acceleration_jumps(traj)
        out[method] = {"segments": len(traj.segments), "largest_jump": float(jumps.max(initial=0.0)),
                       "constant_velocity_share": _linear_share(traj)}
    return out


def evidence() -> list[Evidence]:
    """The table of the conclusions chapter: every conclusion of Sec. VIII with the book's evidence."""
    sing = singularity_evidence()
    curves = characteristic_curve_evidence()
    cart = cartesian_evidence()
    miss = waypoint_evidence()
    grow = growth_evidence()
    smooth = smoothness_evidence()
    ratio = {m: sing[m]["task"] / sing[m]["joint"] for m in sing}
    rows = []
    dep_q = min(curves[m]["joint_departure_rad"] for m in curves)
    dep_x = min(curves[m]["task_departure_m"] for m in curves)
    rows.append(Evidence(
        "task-space plans: the joint trajectories follow no characteristic curve, the end effector does "
        "(and the same for LSPB)",
        "Experiment I, Figs. 7, 11",
        f"joints of the task plans depart from the joint-space cubic/LSPB by >= {dep_q:.3f} rad; "
        f"end effector of the joint plans from the task-space plan by >= {dep_x:.3f} m",
        HOLDS if dep_q > 1e-2 and dep_x > 1e-3 else FAILS))
    rows.append(Evidence(
        "a trade-off between a smooth end-effector trajectory and smooth joint trajectories",
        "Experiment I, Fig. 15",
        "peak |q1'| task plan / joint plan: " + ", ".join(f"{m} x{ratio[m]:.1f}" for m in ratio)
        + "; peak |q''| " + ", ".join(f"{m} {sing[m]['accel_task']:.2f} vs {sing[m]['accel_joint']:.2f} rad/s^2"
                                      for m in sing),
        HOLDS if min(ratio.values()) > 2 else FAILS))
    rows.append(Evidence(
        "heavy joint loading: joint space is better; smooth manoeuvring: task space",
        "Experiment I",
        "a recommendation; the joint rates above support the first half, the straight task paths the second",
        UNTESTED))
    worst_cart = max(cart.values())
    rows.append(Evidence(
        "cartesian arm: joint space and task space are identical",
        "Experiments I-II, Figs. 14, 18, 21",
        f"max |FK(q_joint plan) - x_task plan| over cubic, LSPB, polynomial below 1e-12 m: {worst_cart < 1e-12}",
        HOLDS if worst_cart < 1e-12 else FAILS))
    rows.append(Evidence(
        "cartesian arms suit precision work (CNC); articulated arms have a high workspace-to-robot volume ratio",
        "-",
        "the paper gives no joint strokes or robot volumes to compare",
        UNTESTED))
    p2, p8 = grow["polynomial"][2], grow["polynomial"][8]
    s8, l8 = grow["spline"][8], grow["lspb"][8]
    rows.append(Evidence(
        "with more waypoints LSPB performs better; a high-degree polynomial oscillates",
        "Experiment II, growth study",
        f"zigzag 2 -> 8 waypoints: polynomial overshoot {p2['overshoot']:.3f} -> {p8['overshoot']:.3f} m, "
        f"peak |a| {p2['peak_acceleration']:.3f} -> {p8['peak_acceleration']:.3f} m/s^2; "
        f"LSPB at 8: overshoot {l8['overshoot']:.3f} m, peak |a| {l8['peak_acceleration']:.3f} m/s^2",
        HOLDS if p8["overshoot"] > 5 * p2["overshoot"] and l8["overshoot"] < p8["overshoot"] / 10 else FAILS))
    rows.append(Evidence(
        "LSPB trajectories do not pass through the waypoints exactly",
        "Experiment II, miss table",
        f"largest end-effector miss of plain LSPB {miss['lspb']:.4f} m (polynomial and spline below "
        f"1e-12 m: {max(miss['polynomial'], miss['spline']) < 1e-12})",
        HOLDS if miss["lspb"] > 1e-3 else FAILS))
    rows.append(Evidence(
        "fake waypoints make LSPB pass through the actual waypoints",
        "Experiment II, fake waypoints",
        f"largest miss with fake waypoints below 1e-12 m: {miss['lspb_fake'] < 1e-12}",
        HOLDS if miss["lspb_fake"] < 1e-12 else FAILS))
    rows.append(Evidence(
        "splines reduce the oscillations of the polynomial",
        "Experiment II, growth study",
        f"8 zigzag waypoints: spline overshoot {s8['overshoot']:.3f} m vs polynomial {p8['overshoot']:.3f} m, "
        f"peak |a| {s8['peak_acceleration']:.3f} vs {p8['peak_acceleration']:.3f} m/s^2",
        HOLDS if s8["overshoot"] < p8["overshoot"] / 5 else FAILS))
    rows.append(Evidence(
        "polynomial trajectories are mathematically easier to calculate",
        "Experiment II",
        f"one linear solve and {smooth['polynomial']['segments']} segment vs {smooth['lspb']['segments']} "
        f"segments of per-axis case logic (plus a Newton solve for fake waypoints)",
        HOLDS if smooth["polynomial"]["segments"] == 1 < smooth["lspb"]["segments"] else FAILS))
    rows.append(Evidence(
        "LSPB is the choice where a constant velocity is required",
        "Experiment II, Fig. 20",
        f"share of the time with every axis at constant velocity: LSPB {smooth['lspb']['constant_velocity_share']:.2f}, "
        f"polynomial {smooth['polynomial']['constant_velocity_share']:.2f}, "
        f"spline {smooth['spline']['constant_velocity_share']:.2f}",
        HOLDS if smooth["lspb"]["constant_velocity_share"] > 0.3 and smooth["polynomial"]["constant_velocity_share"] == 0
        else FAILS))
    rows.append(Evidence(
        "for smooth trajectories use polynomials or preferably splines",
        "Experiment II, Figs. 17, 20",
        f"largest acceleration jump at a segment joint: LSPB {smooth['lspb']['largest_jump']:.3f} m/s^2, "
        f"spline {smooth['spline']['largest_jump']:.3f}, polynomial {smooth['polynomial']['largest_jump']:.3f}",
        HOLDS if smooth["spline"]["largest_jump"] < 1e-9 < smooth["lspb"]["largest_jump"] else FAILS))
    return rows
