"""Through waypoints with the tool: the paper's Experiment II asked again in task space of a real arm (issue 21).

The paper (Sec. VI) sends its 3-joint arm's end effector through two waypoints with Craig's LSPB
through via points at fixed times. Here a UR5 (:func:`armtraj.models.ur5`) carries its tool
through the same four points (:func:`waypoints`: the paper's points moved by :data:`OFFSET` into
the UR5's workspace, the tool tilted from pointing down and turning a quarter turn about the
vertical on the way), under the UR5's published joint velocity limits, an acceleration limit of our choice
(:data:`AMAX`: UR publishes none) and, where said, a collaborative tool-speed limit
(:data:`TOOL_SPEED`, issue 20). Two ways through them (:data:`METHODS`):

- ``"lspb"``: the paper's way: the IK of the waypoints, Craig's LSPB through those joint via
  points at the paper's times with the paper's joint blend acceleration (Sec. VI-B), then scaled
  uniformly in time until the tightest limit binds (the exact factor of
  :meth:`armtraj.limits.LimitReport.time_scale`; for the tool speed, which scales as ``1/k``, the
  largest on dense samples);
- ``"blend"``: straight tool lines joined inside blend spheres of radius ``r``
  (:func:`armtraj.tool_blend`, Pilz's ``blend_radius``), through the arm's IK
  (:func:`armtraj.joint_path`) and timed by :func:`armtraj.time_optimal`; ``r = 0`` stops at every
  waypoint (Pilz without blending).

:func:`compare` plans and measures every case (:class:`Case`); the chapter
``book/tool_waypoints.ipynb`` prints and draws them, ``tests/paper/test_tool_waypoints.py`` checks them.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

import armtraj
from armtraj.poses import rotation_from_rotvec

from .data import EXPERIMENT_2

__all__ = [
    "AMAX",
    "TOOL_SPEED",
    "OFFSET",
    "YAW_DEG",
    "TILT_DEG",
    "RADII",
    "METHODS",
    "arm",
    "waypoints",
    "Case",
    "plan_lspb",
    "plan_blend",
    "compare",
    "dense_times",
    "tool_speed",
    "polyline_distance",
    "format_table",
    "summary",
    "tool_curves",
    "speed_curves",
]

#: Joint acceleration limit (rad/s^2), every joint: our choice (Universal Robots publishes none).
AMAX = 4.0
#: The tool's translational speed limit (m/s) where it applies: a collaborative cap (issue 20), no angular cap.
TOOL_SPEED = (0.25, None)
#: Where the paper's end-effector points (m) are moved to lie in front of the UR5 (its base at the origin).
OFFSET = (0.0, 0.25, -0.3)
#: The tool's turn about the vertical (deg) at the four waypoints.
YAW_DEG = (0.0, 30.0, 60.0, 90.0)
#: The tool's tilt from pointing straight down (deg) at the four waypoints: every wrist joint moves. (With the
#: tool kept vertical the UR5's fifth joint stands still, its rate rounding-level noise about 0, and
#: :func:`armtraj.time_optimal` gives erratic durations on such paths: see the chapter.)
TILT_DEG = (10.0, 25.0, 25.0, 10.0)
#: Blend radii (m) of the blended paths: 0 stops at every waypoint.
RADII = (0.0, 0.05, 0.1)
#: The ways through the waypoints.
METHODS = ("lspb", "blend")

_N_DENSE = 20001  # samples in time for peaks and tool speeds (plus the motion's breakpoints)


def arm() -> armtraj.Robot:
    """The UR5 (:func:`armtraj.models.ur5`): its published joint position and velocity limits."""
    return armtraj.models.ur5()


def waypoints() -> tuple[np.ndarray, np.ndarray]:
    """``(times (4,), poses (4, 4, 4))``: the paper's Experiment II times (s) and its points moved by
    :data:`OFFSET`; the tool tilted by :data:`TILT_DEG` from pointing down (``R_x(pi - tilt)``) and turned by
    :data:`YAW_DEG` about the vertical."""
    p = np.asarray(EXPERIMENT_2.points, dtype=float) + np.asarray(OFFSET)
    T = np.zeros((p.shape[0], 4, 4))
    T[:, :3, 3], T[:, 3, 3] = p, 1.0
    yaw = rotation_from_rotvec(np.radians(YAW_DEG)[:, None] * [0.0, 0.0, 1.0])
    tilt = rotation_from_rotvec((np.pi - np.radians(TILT_DEG))[:, None] * [1.0, 0.0, 0.0])
    T[:, :3, :3] = yaw @ tilt
    return np.asarray(EXPERIMENT_2.times, dtype=float), T


@dataclass(frozen=True)
class Case:
    """One way through the waypoints under one set of limits, measured.

    ``distances`` (m): per waypoint, the tool point's closest approach (for a blended path its
    geometric deviation; for LSPB the closest tool position on dense samples, refined).
    ``turn_distances`` (rad): the same for the orientation (the angle at that closest point).
    ``peak_velocity_ratio``, ``peak_acceleration_ratio``: largest ``|qd| / vmax``, ``|qdd| / amax``;
    ``peak_tool_speed`` (m/s): largest ``|J_v qd|``; ``line_distance`` (m): the tool point's largest
    distance from the straight lines between the waypoints (:func:`polyline_distance`), all on
    :func:`dense_times`.
    """

    method: str
    label: str
    tool_limited: bool
    motion: object
    duration: float
    distances: np.ndarray
    turn_distances: np.ndarray
    peak_velocity_ratio: float
    peak_acceleration_ratio: float
    peak_tool_speed: float
    line_distance: float
    extra: dict = field(default_factory=dict)


def dense_times(motion, n: int = _N_DENSE) -> np.ndarray:
    """``n`` times evenly over the motion and its breakpoints (s), sorted, unique."""
    return np.unique(np.concatenate([np.linspace(motion.t0, motion.tf, n), np.asarray(motion.breakpoints)]))


def tool_speed(robot, q, qd) -> np.ndarray:
    """``|J_v(q) qd|`` (m/s) at joint samples ``q``, ``qd`` ``(N, n)``: the tool point's speed."""
    J = robot.geometric_jacobian(q)
    return np.linalg.norm(np.einsum("nij,nj->ni", J[:, :3], qd), axis=1)


def polyline_distance(x, points) -> np.ndarray:
    """Distance (m) of each of the positions ``x`` ``(N, 3)`` from the polyline through ``points`` ``(m, 3)``."""
    a, b = points[:-1], points[1:]
    d = b - a
    u = np.clip(np.einsum("nkj,kj->nk", x[:, None, :] - a, d) / np.sum(d * d, axis=1), 0.0, 1.0)
    return np.linalg.norm(x[:, None, :] - (a + u[..., None] * d), axis=2).min(axis=1)


def plan_lspb(robot, times, poses, tool_limited: bool):
    """``(motion, extra)``: Craig's LSPB through the IK of ``poses`` at ``times`` with the paper's joint blend
    acceleration (Sec. VI-B), scaled uniformly in time until the tightest limit binds.

    The joint waypoints are the IK on the branch the blended paths' IK follows (the tool path with radius 0,
    through :func:`armtraj.joint_path`, at its waypoints), so both ways move the same arm posture.
    """
    path = armtraj.tool_blend(poses, 0.0)  # the IK branch the tool path's follows, read at the waypoints
    q = armtraj.joint_path(robot, path)(path.waypoint_s)
    plan = armtraj.lspb_via(times, q, EXPERIMENT_2.amax_joint)
    k = armtraj.check_limits(plan, vmax=robot.limits.vmax, amax=AMAX).time_scale()
    scaled = armtraj.lspb_via(k * times, q, EXPERIMENT_2.amax_joint / k**2)
    extra = {"time_scale": k, "joint_waypoints": q, "times": k * times}
    if tool_limited:  # the tool's speed scales as 1 / k too: the factor that brings its peak to the cap
        t = dense_times(scaled)
        qs, qds = scaled.evaluate(t)[:2]
        k_tool = max(1.0, float(tool_speed(robot, qs, qds).max()) / TOOL_SPEED[0])
        scaled = armtraj.lspb_via(k * k_tool * times, q, EXPERIMENT_2.amax_joint / (k * k_tool) ** 2)
        extra.update(time_scale=k * k_tool, times=k * k_tool * times)
    return scaled, extra


def plan_blend(robot, poses, radius: float, tool_limited: bool):
    """``(motion, extra)``: the tool path through ``poses`` blended with ``radius`` (m), through the IK,
    timed by :func:`armtraj.time_optimal` under the joint limits (and :data:`TOOL_SPEED`)."""
    path = armtraj.tool_blend(poses, radius)
    jp = armtraj.joint_path(robot, path)
    options = {"robot": robot, "tool_speed": TOOL_SPEED} if tool_limited else {}
    timed = armtraj.time_optimal(jp, robot.limits.vmax, AMAX, limits=robot.limits, **options)
    return timed, {"path": path, "joint_path": jp}


def _closest(robot, motion, point, t):
    """Smallest distance (m) of the tool point from ``point`` on the samples ``t``, refined between two."""
    x = robot.pose(motion.evaluate(t)[0])[:, :3, 3]
    d = np.linalg.norm(x - point, axis=1)
    k = int(np.argmin(d))
    a, b = t[max(k - 1, 0)], t[min(k + 1, t.size - 1)]
    res = minimize_scalar(lambda s: float(np.linalg.norm(robot.pose(motion.evaluate([s])[0])[0, :3, 3] - point)),
                          bounds=(a, b), method="bounded", options={"xatol": 1e-12 * max(1.0, motion.tf)})
    best = float(t[k]) if d[k] <= res.fun else float(res.x)
    return min(float(d[k]), float(res.fun)), best


def _distances(robot, method, motion, extra, poses, t):
    """Per waypoint: the tool's distance (m) and the orientation's angle (rad) at its closest point."""
    if method == "blend":
        path = extra["path"]
        at = path.waypoint_s
        T = path(at)
        d = np.linalg.norm(T[:, :3, 3] - poses[:, :3, 3], axis=1)
        turn = np.r_[0.0, path.turn_deviation, 0.0]
        return d, turn
    d, turn = np.empty(poses.shape[0]), np.empty(poses.shape[0])
    for i, T in enumerate(poses):
        d[i], ti = _closest(robot, motion, T[:3, 3], t)
        R = robot.pose(motion.evaluate([ti])[0])[0, :3, :3]
        turn[i] = float(np.linalg.norm(armtraj.poses.rotvec(R @ T[:3, :3].T)))
    return d, turn


def _label(method, radius, tool_limited):
    base = "LSPB via points" if method == "lspb" else f"blend r = {radius * 1000:g} mm"
    return base + (", tool cap" if tool_limited else "")


def compare(robot=None) -> dict:
    """``{label: Case}``: LSPB and every blend radius of :data:`RADII`, under the joint limits and under the
    joint limits with :data:`TOOL_SPEED`."""
    robot = arm() if robot is None else robot
    times, poses = waypoints()
    out = {}
    for tool_limited in (False, True):
        plans = [("lspb", None, plan_lspb(robot, times, poses, tool_limited))]
        plans += [("blend", r, plan_blend(robot, poses, r, tool_limited)) for r in RADII]
        for method, radius, (motion, extra) in plans:
            t = dense_times(motion)
            q, qd, qdd = motion.evaluate(t)
            d, turn = _distances(robot, method, motion, extra, poses, t)
            label = _label(method, radius, tool_limited)
            extra = dict(extra, radius=radius)
            off = float(polyline_distance(robot.pose(q)[:, :3, 3], poses[:, :3, 3]).max())
            out[label] = Case(method, label, tool_limited, motion, float(motion.tf - motion.t0), d, turn,
                              float(np.max(np.abs(qd) / robot.limits.vmax)), float(np.max(np.abs(qdd)) / AMAX),
                              float(tool_speed(robot, q, qd).max()), off, extra)
    return out


def _small(value: float, bound: float, fmt: str) -> str:
    return f"< {bound:g}" if value < bound else format(value, fmt)


def format_table(cases: dict) -> str:
    """The side-by-side table: duration, largest tool distance (mm) and turn (deg) from a waypoint, largest
    distance from the straight lines (mm), peak joint acceleration ratio and tool speed.

    Durations to 4 significant digits; a distance below 1e-6 mm or a turn below 1e-6 deg is printed as
    that bound (an exact pass: its digits would be rounding). Lines fit the book's text column.
    """
    lines = [f"{'method':<30} {'duration':>8} {'distance':>8} {'turn':>7} {'off line':>8} {'|qdd|/':>6} {'tool':>6}",
             f"{'':<30} {'(s)':>8} {'(mm)':>8} {'(deg)':>7} {'(mm)':>8} {'amax':>6} {'(m/s)':>6}"]
    for c in cases.values():
        lines.append(
            f"{c.label:<30} {c.duration:>8.4g} {_small(1e3 * float(c.distances.max()), 1e-6, '.3g'):>8} "
            f"{_small(float(np.degrees(c.turn_distances.max())), 1e-6, '.3g'):>7} "
            f"{_small(1e3 * c.line_distance, 1e-6, '.3g'):>8} {c.peak_acceleration_ratio:>6.3f} "
            f"{c.peak_tool_speed:>6.3f}")
    return "\n".join(lines)


def summary(cases: dict, width: int = 100) -> str:
    """The chapter's conclusions (a Markdown list, lines of ``width``), every number read from ``cases``."""
    out = []
    for tool_limited, what in ((False, "Under the joint limits alone"),
                               (True, f"With the tool capped at {TOOL_SPEED[0]:g} m/s")):
        group = {k: c for k, c in cases.items() if c.tool_limited == tool_limited}
        lspb = next(c for c in group.values() if c.method == "lspb")
        blends = sorted((c for c in group.values() if c.method == "blend"), key=lambda c: c.extra["radius"])
        stop, widest = blends[0], blends[-1]
        fastest = min(group.values(), key=lambda c: c.duration)
        out.append(
            f"- **{what}**: fastest is *{fastest.label}* ({fastest.duration:.4g} s). Stopping at every waypoint "
            f"(r = 0) takes {stop.duration:.4g} s; a blend radius of {widest.extra['radius'] * 1000:g} mm saves "
            f"{1 - widest.duration / stop.duration:.1%} of it and passes each waypoint within "
            f"{1e3 * float(widest.distances.max()):.3g} mm. The paper's LSPB, scaled to the same limits, takes "
            f"{lspb.duration:.4g} s; its tool passes within {1e3 * float(lspb.distances.max()):.3g} mm of every "
            f"waypoint but strays up to {1e3 * lspb.line_distance:.3g} mm from the straight lines between them "
            f"(its blends are in joint space), where the blended paths stray at most "
            f"{1e3 * max(c.line_distance for c in blends):.3g} mm, inside their spheres.")
    return "\n".join(textwrap.fill(line, width, subsequent_indent="  ", break_on_hyphens=False) for line in out)


def tool_curves(cases: dict, robot=None, n: int = 2001) -> dict:
    """``{label: x (N, 3)}``: each case's tool positions (m), sampled evenly in time (the figures' data)."""
    robot = arm() if robot is None else robot
    return {c.label: robot.pose(c.motion.evaluate(np.linspace(c.motion.t0, c.motion.tf, n))[0])[:, :3, 3]
            for c in cases.values()}


def speed_curves(cases: dict, robot=None, n: int = 2001) -> dict:
    """``{label: (t, tool speed, qd, qdd)}``: each case's tool speed (m/s) and joint rates on
    :func:`dense_times` of ``n`` (the figures' data)."""
    robot = arm() if robot is None else robot
    out = {}
    for c in cases.values():
        t = dense_times(c.motion, n)
        q, qd, qdd = c.motion.evaluate(t)
        out[c.label] = (t - c.motion.t0, tool_speed(robot, q, qd), qd, qdd)
    return out
