"""Real arms: the paper's Experiment I asked of Franka's Panda loaded from its URDF (issue 20 item 6).

The paper (Sec. V) moves its 3-joint arms point to point, in joint space and along a straight tool
line, and notes the high joint rates of the task-space plan near a singularity (Fig. 15). Here the
same question is asked of a real 7-joint arm under the limits its maker publishes: which is faster,
joint space or task space, what binds, and what the motions demand of the motors and of the tool
speed beside people.

- The arm: :func:`panda`, ``tests/data/urdf/panda.urdf`` read by :func:`armtraj.from_urdf` up to
  the hand's tool centre point (``panda_hand_tcp``), its links' inertials included (the hand's
  mass folded into the last link); the URDF's position, velocity and effort limits, with the
  acceleration and jerk limits Franka publishes (:func:`armtraj.models.panda`'s, which the URDF
  cannot hold).
- Two problems (:data:`PROBLEMS`): straight tool lines with the tool pointing down, one across the
  front of the arm and one out toward the edge of its reach, where the Jacobian's smallest singular
  value falls (the nearest a straight line inside the Panda's joint limits comes to a singularity:
  its elbow cannot stretch, ``q4 <= -0.0698`` rad).
- The motions (:data:`METHODS`): in joint space between the two end postures of the task-space path
  (the paper's cubic at the shortest duration the joint limits allow, the synchronised LSPB at the
  limits, and :func:`armtraj.time_optimal` along the straight joint line), and in task space along
  the tool line through the redundant IK (:func:`armtraj.joint_path`): the paper's cubic time law,
  stretched to the joint limits, and :func:`armtraj.time_optimal`; both lines timed under Franka's
  jerk limits too (:data:`JERK_LIMITED`) and under the torque and tool-speed limits too
  (:data:`ALL_LIMITS`).
- Every motion is measured on samples (:class:`Measured`): joint rates against the velocity and
  acceleration limits, torques from :meth:`armtraj.Robot.inverse_dynamics` against the effort
  limits, and the tool's speed against :data:`TOOL_SPEED`; :meth:`Measured.binding` says which
  limit binds where.

The chapter ``book/real_arms.ipynb`` prints and draws these; ``tests/paper/test_real_arms.py``
checks them.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize_scalar

import armtraj
from armtraj.interfaces import GeometricPath, TrajectoryLike

__all__ = [
    "URDF",
    "TIP",
    "TOOL_SPEED",
    "BIND_RTOL",
    "TOOL_DOWN",
    "PROBLEMS",
    "METHODS",
    "METHOD_LABELS",
    "ALL_LIMITS",
    "JERK_LIMITED",
    "LIMIT_KINDS",
    "Problem",
    "Measured",
    "panda",
    "tool_pose",
    "task_path",
    "plan",
    "measure",
    "dense_times",
    "motions",
    "compare",
    "smallest_singular_value",
    "format_table",
    "format_binding",
    "solver_binding",
    "toppra_differences",
    "format_solver_binding",
    "summary",
]

#: The Panda's URDF (Franka's, from example-robot-data; see tests/data/urdf/README.md).
URDF = Path(__file__).resolve().parents[3] / "tests" / "data" / "urdf" / "panda.urdf"
#: The link the chain ends at: the hand's tool centre point.
TIP = "panda_hand_tcp"
#: The collaborative tool-speed limit (m/s): ISO 10218-1's reduced speed (250 mm/s, a person beside the robot).
TOOL_SPEED = 0.25
#: A limit "binds" at a sample where its ratio is within this fraction of 1.
BIND_RTOL = 0.01
#: The tool's orientation on both lines: its z axis down, its x axis along the base's x.
TOOL_DOWN = np.diag([1.0, -1.0, -1.0])

METHODS = ("joint_cubic", "joint_lspb", "joint_optimal", "task_cubic", "task_optimal", "joint_jerk", "task_jerk",
           "joint_limited", "task_limited")
METHOD_LABELS = {
    "joint_cubic": "joint space, cubic",
    "joint_lspb": "joint space, LSPB",
    "joint_optimal": "joint line, time-optimal",
    "task_cubic": "tool line, cubic",
    "task_optimal": "tool line, time-optimal",
    "joint_jerk": "joint line, jerk-limited",
    "task_jerk": "tool line, jerk-limited",
    "joint_limited": "joint line, all limits",
    "task_limited": "tool line, all limits",
}
#: The methods timed under Franka's jerk limits too (``time_optimal(..., jmax=)``, rest to rest).
JERK_LIMITED = ("joint_jerk", "task_jerk")
#: The methods timed under the torque and tool-speed limits too (time-optimal, ``effort=``, ``tool_speed=``).
ALL_LIMITS = ("joint_limited", "task_limited")
#: The limits every motion is measured against, in the order of :meth:`Measured.ratios`.
LIMIT_KINDS = ("velocity", "acceleration", "torque", "tool speed")

_N_SAMPLES = 2001  # samples in time of every motion (plus its breakpoints)


@dataclass(frozen=True)
class Problem:
    """A straight tool line (m, in the base frame), the tool pointing down (:data:`TOOL_DOWN`)."""

    name: str
    start: tuple[float, float, float]
    goal: tuple[float, float, float]

    @property
    def length(self) -> float:
        """The line's length (m).

        >>> Problem("a line", (0.5, -0.3, 0.3), (0.5, 0.3, 0.3)).length
        0.6
        """
        return float(np.linalg.norm(np.subtract(self.goal, self.start)))


PROBLEMS = (
    Problem("across the front", (0.5, -0.3, 0.3), (0.5, 0.3, 0.3)),
    Problem("toward the reach", (0.35, 0.0, 0.4), (0.74, 0.0, 0.4)),
)


@lru_cache(maxsize=1)
def panda() -> armtraj.Robot:
    """The Panda from its URDF up to :data:`TIP`, with Franka's acceleration and jerk limits added.

    The URDF carries position, velocity and effort limits (URDF has no field for the others); the
    acceleration and jerk limits are those Franka publishes, as :func:`armtraj.models.panda` has them.
    """
    robot = armtraj.from_urdf(URDF, tip=TIP)
    franka = armtraj.models.panda().limits
    return robot.with_limits(amax=franka.amax, jmax=franka.jmax)


def tool_pose(point: npt.ArrayLike) -> np.ndarray:
    """The ``4 x 4`` tool pose at ``point`` (m) with the tool pointing down.

    >>> T = tool_pose([0.5, 0.0, 0.3])
    >>> T[:3, 2].tolist(), T[:3, 3].tolist()
    ([0.0, 0.0, -1.0], [0.5, 0.0, 0.3])
    """
    T = np.eye(4)
    T[:3, :3] = TOOL_DOWN
    T[:3, 3] = np.asarray(point, dtype=float)
    return T


def task_path(robot: armtraj.Robot, problem: Problem) -> GeometricPath:
    """The tool line as a joint path ``q(s)``, ``s`` in [0, 1]: :func:`armtraj.joint_path` of the pose path.

    The orientation is fixed, so the pose path is the straight line; the 7-joint arm follows it
    through its redundant IK (null-space pull toward a rest posture and away from the position limits).
    """
    line = armtraj.straight_path([0.0], [1.0])
    return armtraj.joint_path(robot, armtraj.pose_path(tool_pose(problem.start), tool_pose(problem.goal), line))


def _cubic_at_limits(q0, qf, lim):
    """The paper's joint cubic (Sec. IV) at the shortest duration the joint limits allow.

    A rest-to-rest cubic over ``T`` peaks at ``|qd| = 3 D / (2 T)`` (mid-way) and ``|qdd| = 6 D / T^2``
    (at the ends), so ``T = max_j max(1.5 D_j / v_j, sqrt(6 D_j / a_j))``.
    """
    d = np.abs(np.asarray(qf) - np.asarray(q0))
    tf = float(np.max(np.maximum(1.5 * d / lim.vmax, np.sqrt(6.0 * d / lim.amax))))
    return armtraj.cubic(q0, qf, tf)


class _Memo:
    """``path.evaluate`` remembered for the last parameters (the three curves of a composition share it)."""

    def __init__(self, path):
        self.path, self.key, self.value = path, None, None

    def __call__(self, s):
        s = np.asarray(s, dtype=float)
        key = s.tobytes()
        if key != self.key:
            self.key, self.value = key, self.path.evaluate(s)
        return self.value


def _peak(f, tau, values):
    """The largest of ``f`` near the largest sample of ``values`` on ``tau`` (bounded search between neighbours)."""
    k = int(np.argmax(values))
    a, b = tau[max(k - 1, 0)], tau[min(k + 1, tau.size - 1)]
    res = minimize_scalar(lambda x: -f(x), bounds=(a, b), method="bounded", options={"xatol": 1e-12})
    return max(float(values[k]), -float(res.fun))


def _task_cubic_at_limits(path, lim, n=_N_SAMPLES):
    """The paper's cubic time law ``s(t)`` along the joint path of the tool line, stretched to the joint limits.

    The joint path does not depend on the timing, so over a duration ``T`` the joint rates are
    ``q' sigma' / T`` and ``(q' sigma'' + q'' sigma'^2) / T^2`` of the unit cubic ``sigma(tau)``;
    ``T`` is the smallest that keeps both within the limits, their peaks found on ``n`` samples
    and refined between the neighbours of the largest.
    """
    unit = armtraj.cubic([0.0], [1.0], 1.0)
    tau = np.linspace(0.0, 1.0, n)

    def rates(tt):
        sig, dsig, ddsig = (x[:, 0] for x in unit.evaluate(np.atleast_1d(tt)))
        _, dq, ddq = path.evaluate(sig)
        return np.abs(dq * dsig[:, None]) / lim.vmax, np.abs(dq * ddsig[:, None] + ddq * dsig[:, None] ** 2) / lim.amax

    v, a = (np.max(x, axis=1) for x in rates(tau))
    tv = _peak(lambda x: float(np.max(rates(x)[0])), tau, v)
    ta = np.sqrt(_peak(lambda x: float(np.max(rates(x)[1])), tau, a))
    tf = max(tv, ta)
    memo = _Memo(path)
    return armtraj.path_trajectory(lambda s: memo(s)[0], lambda s: memo(s)[1], lambda s: memo(s)[2],
                                   armtraj.cubic([0.0], [1.0], tf), method="task_cubic")


def plan(method: str, path: GeometricPath, robot: armtraj.Robot) -> TrajectoryLike:
    """One of :data:`METHODS` between the ends of ``path`` (the tool line's joint path), under ``robot.limits``."""
    lim = robot.limits
    q0, qf = path.evaluate(np.array([0.0, 1.0]))[0]
    if method == "joint_cubic":
        return _cubic_at_limits(q0, qf, lim)
    if method == "joint_lspb":
        return armtraj.trapezoid(q0, qf, lim.vmax, lim.amax)
    if method == "joint_optimal":
        return armtraj.time_optimal(armtraj.straight_path(q0, qf), limits=lim)
    if method == "task_cubic":
        return _task_cubic_at_limits(path, lim)
    if method == "task_optimal":
        return armtraj.time_optimal(path, limits=lim)
    if method in JERK_LIMITED:
        along = armtraj.straight_path(q0, qf) if method == "joint_jerk" else path
        return armtraj.time_optimal(along, limits=lim, jmax=lim.jmax)
    if method in ALL_LIMITS:
        along = armtraj.straight_path(q0, qf) if method == "joint_limited" else path
        return armtraj.time_optimal(along, limits=lim, robot=robot, effort=lim.effort, tool_speed=(TOOL_SPEED, None))
    raise ValueError(f"method must be one of {METHODS}, got {method!r}")


@dataclass(frozen=True, eq=False)
class Measured:
    """One motion of the Panda, sampled and measured against every limit.

    ``t`` (N,) s from 0; ``q``, ``qd``, ``qdd`` (N, 7) rad, rad/s, rad/s^2; ``tau`` (N, 7) N m, the
    torques :meth:`armtraj.Robot.inverse_dynamics` gives along the motion, ``tau_gravity`` (N, 7) N m
    the part that holds the arm against gravity (:meth:`armtraj.Robot.gravity`); ``tool_speed`` (N,) m/s,
    ``|J_v(q) qd|`` of the tool centre point at ``tool`` (N, 3) m; ``smallest_sv`` (N,) the
    smallest singular value of the ``6 x 7`` geometric Jacobian (a measure of the distance from a
    singularity; its rows mix m/rad and rad/rad). ``imposed``: the limit kinds the motion was
    planned under (the others it may exceed).
    """

    method: str
    label: str
    motion: object
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    tau_gravity: np.ndarray
    tool: np.ndarray
    tool_speed: np.ndarray
    smallest_sv: np.ndarray
    limits: armtraj.Limits
    imposed: tuple[str, ...] = ("velocity", "acceleration")

    @property
    def duration(self) -> float:
        return float(self.motion.tf - self.motion.t0)

    def ratios(self) -> np.ndarray:
        """``(4, N)``: per sample, the largest ratio over the joints of each of :data:`LIMIT_KINDS` to its limit."""
        L = self.limits
        return np.stack([np.max(np.abs(self.qd) / L.vmax, axis=1), np.max(np.abs(self.qdd) / L.amax, axis=1),
                         np.max(np.abs(self.tau) / L.effort, axis=1), self.tool_speed / TOOL_SPEED])

    def peaks(self) -> dict:
        """``{kind: largest ratio}`` over the samples."""
        return dict(zip(LIMIT_KINDS, np.max(self.ratios(), axis=1).tolist()))

    def binding(self, rtol: float = BIND_RTOL) -> np.ndarray:
        """``(4, N)`` booleans: where each limit kind binds (its ratio within ``rtol`` of 1, or above)."""
        return self.ratios() >= 1.0 - rtol

    def exceeded(self, rtol: float = BIND_RTOL) -> np.ndarray:
        """``(4, N)`` booleans: where each limit kind is exceeded by more than ``rtol``."""
        return self.ratios() > 1.0 + rtol

    def _share(self, mask) -> float:
        mask = np.asarray(mask, dtype=float)
        return float(np.sum(np.diff(self.t) * 0.5 * (mask[1:] + mask[:-1])) / self.duration)

    def time_shares(self, rtol: float = BIND_RTOL) -> dict:
        """``{kind: fraction of the duration}``: for an imposed limit where it binds, for another where
        it is exceeded (trapezoidal in ``t``)."""
        bind, over = self.binding(rtol), self.exceeded(rtol)
        return {k: self._share(bind[i] if k in self.imposed else over[i]) for i, k in enumerate(LIMIT_KINDS)}

    @property
    def tool_path_length(self) -> float:
        """Length (m) of the tool's path (the polyline through the samples)."""
        return float(np.sum(np.linalg.norm(np.diff(self.tool, axis=0), axis=1)))

    def joint_rate_per_tool_speed(self) -> float:
        """The largest ``max_j |qd_j| / |v_tool|`` (rad/m) where the tool moves (faster than 1e-3 of its peak)."""
        moving = self.tool_speed > 1e-3 * np.max(self.tool_speed)
        return float(np.max(np.max(np.abs(self.qd[moving]), axis=1) / self.tool_speed[moving]))

    def distance_from_line(self) -> np.ndarray:
        """``(N,)`` m: each tool position's distance from the straight segment between the first and last."""
        a, b = self.tool[0], self.tool[-1]
        ab = b - a
        u = np.clip((self.tool - a) @ ab / (ab @ ab), 0.0, 1.0)
        return np.linalg.norm(self.tool - (a + u[:, None] * ab), axis=1)


def dense_times(motion: TrajectoryLike, n: int = _N_SAMPLES) -> np.ndarray:
    """``n`` times evenly over the motion, with its breakpoints, from its ``t0`` (s)."""
    t = np.linspace(motion.t0, motion.tf, n)
    bp = np.asarray(getattr(motion, "breakpoints", []), dtype=float)
    return np.unique(np.concatenate([t, bp[(bp >= motion.t0) & (bp <= motion.tf)]]))


def smallest_singular_value(robot: armtraj.Robot, q: npt.ArrayLike) -> np.ndarray:
    """The smallest singular value of the geometric Jacobian at each posture ``q`` (N, n)."""
    return np.linalg.svd(robot.geometric_jacobian(np.asarray(q, dtype=float)), compute_uv=False)[:, -1]


def measure(method: str, motion: TrajectoryLike, robot: armtraj.Robot, t: npt.ArrayLike | None = None,
            imposed: tuple[str, ...] = ("velocity", "acceleration")) -> Measured:
    """Sample ``motion`` (at ``t``, default :func:`dense_times`) and measure it against ``robot.limits``."""
    t = dense_times(motion) if t is None else np.asarray(t, dtype=float)
    q, qd, qdd = motion.evaluate(t)
    tau = robot.inverse_dynamics(q, qd, qdd)
    J = robot.geometric_jacobian(q)
    v = np.einsum("nij,nj->ni", J[:, :3], qd)
    return Measured(method, METHOD_LABELS.get(method, method), motion, t - motion.t0, q, qd, qdd, tau,
                    robot.gravity(q), robot.pose(q)[:, :3, 3], np.linalg.norm(v, axis=1),
                    np.linalg.svd(J, compute_uv=False)[:, -1], robot.limits, tuple(imposed))


def compare(problem: Problem, robot: armtraj.Robot | None = None) -> dict:
    """``{method: Measured}`` of every one of :data:`METHODS` on one problem; ``"path"``: the tool line's joint path."""
    robot = panda() if robot is None else robot
    path = task_path(robot, problem)
    out = {m: measure(m, plan(m, path, robot), robot, imposed=LIMIT_KINDS if m in ALL_LIMITS else LIMIT_KINDS[:2])
           for m in METHODS}
    return {"path": path, **out}


def motions(results: dict) -> dict:
    """The :class:`Measured` entries of a :func:`compare` result (without its ``"path"``)."""
    return {k: v for k, v in results.items() if isinstance(v, Measured)}


def toppra_differences(results: dict, robot: armtraj.Robot | None = None, n_grid: int = 1000) -> dict:
    """``{method: ours / toppra's duration - 1}`` of the time-optimal motions of one :func:`compare` result.

    toppra 0.6.10 on the same path (:func:`armtraj.timing.peers.toppra_reference`: its joint velocity,
    acceleration and torque constraints, the tool speed written in its own form) on ``n_grid`` points.
    """
    from armtraj.timing.peers import toppra_reference

    robot = panda() if robot is None else robot
    lim = robot.limits
    q_ends = results["path"].evaluate(np.array([0.0, 1.0]))[0]
    out = {}
    for method in ("joint_optimal", "task_optimal", *ALL_LIMITS):
        path = results["path"] if method.startswith("task") else armtraj.straight_path(*q_ends)
        extra = {}
        if method in ALL_LIMITS:
            extra = dict(robot=robot, effort=lim.effort, tool_speed=(TOOL_SPEED, None))
        ref = toppra_reference(path, lim.vmax, lim.amax, n_grid=n_grid, **extra)
        out[method] = results[method].duration / ref.duration - 1.0
    return out


def solver_binding(timed: armtraj.TimeOptimal) -> dict:
    """``{kind: fraction of the duration}`` over the grid intervals by the solver's own account
    (``timed.info["binding"]`` of :func:`armtraj.time_optimal` with torque or tool-speed limits)."""
    kinds, dt = np.asarray(timed.info["binding"]), np.diff(np.asarray(timed.times, dtype=float))
    return {k: float(np.sum(dt[kinds == k]) / timed.tf) for k in ("velocity", "acceleration", "torque", "tool", "none")}


def format_solver_binding(results: dict) -> str:
    """Per motion timed under every limit: the share of its duration (%) each limit binds, by the solver."""
    kinds = ("velocity", "acceleration", "torque", "tool", "none")
    heads = {"acceleration": "accel.", "tool": "tool speed", "none": "between"}
    lines = [f"{'motion':<26} " + " ".join(f"{heads.get(k, k):>11}" for k in kinds)]
    for m in ALL_LIMITS:
        if m in results:
            shares = solver_binding(results[m].motion)
            lines.append(f"{results[m].label:<26} " + " ".join(f"{100 * shares[k]:>10.0f}%" for k in kinds))
    return "\n".join(lines)


def format_table(results: dict) -> str:
    """Side by side: duration, and each limit's peak ratio (1 is at the limit), the tool's peak speed.

    Durations to 4 significant digits, ratios to 3; lines fit the book's text column.
    """
    lines = [f"{'motion':<26} {'duration':>8} {'|qd|/':>6} {'|qdd|/':>6} {'|tau|/':>7} {'tool':>6} {'tool':>6} "
             f"{'off':>6}",
             f"{'':<26} {'(s)':>8} {'vmax':>6} {'amax':>6} {'effort':>7} {'(m/s)':>6} {'path':>6} {'line':>6}",
             f"{'':<26} {'':>8} {'':>6} {'':>6} {'':>7} {'':>6} {'(m)':>6} {'(mm)':>6}"]
    for r in motions(results).values():
        p = r.peaks()
        off = np.max(r.distance_from_line()) * 1e3
        lines.append(f"{r.label:<26} {r.duration:>8.4g} {p['velocity']:>6.3f} {p['acceleration']:>6.3f} "
                     f"{p['torque']:>7.3f} {np.max(r.tool_speed):>6.3f} {r.tool_path_length:>6.3f} "
                     f"{'< 1e-3' if off < 1e-3 else format(off, '.1f'):>6}")
    return "\n".join(lines)


def format_binding(results: dict, rtol: float = BIND_RTOL) -> str:
    """Per motion, the share of its duration (%) where each imposed limit binds (within ``rtol``), and
    where each limit it was not planned under is exceeded (marked ``over``)."""
    head = " ".join(f"{k:>13}" for k in LIMIT_KINDS)
    lines = [f"{'motion':<26} {head}"]
    for r in motions(results).values():
        shares = r.time_shares(rtol)
        cells = [f"{100 * shares[k]:>3.0f}% " + ("binds" if k in r.imposed else " over") for k in LIMIT_KINDS]
        lines.append(f"{r.label:<26} " + " ".join(f"{c:>13}" for c in cells))
    return "\n".join(lines)


def summary(by_problem: dict, width: int = 100) -> str:
    """The chapter's conclusions (a Markdown list), every number read from ``{problem name: compare(...)}``."""
    out = []
    for name, res in by_problem.items():
        m = motions(res)
        jo, to, jc, tc, jl, tl = (m[k] for k in ("joint_optimal", "task_optimal", "joint_cubic", "task_cubic",
                                                  "joint_limited", "task_limited"))
        jerk = (m["joint_jerk"].duration / jo.duration - 1, m["task_jerk"].duration / to.duration - 1)
        torque = max(r.peaks()["torque"] for r in m.values())
        held = max(float(np.max(np.abs(r.tau_gravity) / r.limits.effort)) for r in m.values())
        solver = solver_binding(tl.motion)
        joint_speed = (f" Near the end of this line the joint velocity limit takes over from the tool's "
                       f"({solver['velocity']:.0%} of the tool line's time under every limit): the smallest "
                       f"singular value of the Jacobian falls to {np.min(tl.smallest_sv):.2g} there, and a "
                       f"joint turns at up to {tl.joint_rate_per_tool_speed():.3g} rad/s per m/s of tool speed "
                       f"(so 0.25 m/s asks {TOOL_SPEED * tl.joint_rate_per_tool_speed():.3g} rad/s)."
                       if solver["velocity"] > 0 else
                       f" Along this line a joint turns at up to {tl.joint_rate_per_tool_speed():.3g} rad/s "
                       f"per m/s of tool speed, the Jacobian's smallest singular value staying above "
                       f"{np.min(tl.smallest_sv):.2g}.")
        out.append(
            f"- **{name}**: at the joint limits alone joint space is faster: the time-optimal joint line "
            f"takes {jo.duration:.3g} s, the tool line {to.duration / jo.duration - 1:.0%} longer "
            f"({tc.duration / jc.duration - 1:.0%} with the paper's cubic); Franka's jerk limits add "
            f"{jerk[0]:.1%} (joint line) and {jerk[1]:.1%} (tool line). Every one of these motions "
            f"drives the tool faster than {TOOL_SPEED:g} m/s, at peaks of "
            f"{min(np.max(r.tool_speed) for r in (jo, to, jc, tc)):.2f} to "
            f"{max(np.max(r.tool_speed) for r in (jo, to, jc, tc)):.2f} m/s. Under the {TOOL_SPEED:g} m/s tool "
            f"limit (and the torque limits) the answer turns: the tool line takes {tl.duration:.3g} s, the "
            f"joint line {jl.duration / tl.duration - 1:.1%} more, its tool path being "
            f"{jl.tool_path_length / tl.tool_path_length - 1:.0%} longer than the {tl.tool_path_length:.2f} m "
            f"line; the tool speed binds on {solver['tool']:.0%} of the time. The torques never reach their "
            f"limits: at most {torque:.0%} of the effort, where holding the arm against gravity alone takes up to "
            f"{held:.0%}.{joint_speed}")
    return "\n".join(textwrap.fill(line, width, subsequent_indent="  ", break_on_hyphens=False) for line in out)
