"""Torque and tool-speed limits for time-optimal timing: the path's dynamics and tool Jacobian as constraint rows.

Along a path ``q(s)`` timed by ``s(t)``, with ``u = s''`` and ``x = s'^2``, the joint
torques of the rigid-body dynamics ``tau = M(q) qdd + C(q, qd) qd + g(q)`` are, from
``qd = q' s'`` and ``qdd = q' u + q'' x`` (Pham & Pham 2018, eq. 1; toppra's
``JointTorqueConstraint``),

.. math::

    \\tau(s) = \\underbrace{M(q)\\, q'}_{a(s)}\\; u
             + \\underbrace{\\bigl(M(q)\\, q'' + C(q, q')\\, q'\\bigr)}_{b(s)}\\; x
             + \\underbrace{g(q)}_{c(s)},

affine in ``(u, x)`` with the gravity load as a constant offset (``C(q, q') q'`` is
quadratic in the rate, so :meth:`armtraj.Robot.coriolis` at ``q'`` is the coefficient of
``x``): the rows ``-effort <= a u + b x + c <= effort`` are one-sided about the gravity
load, not symmetric about zero. The tool's translational and angular speeds,
``|J_v(q) q'| sqrt(x)`` and ``|J_w(q) q'| sqrt(x)`` (the rows of
:meth:`armtraj.Robot.geometric_jacobian`), are first-order caps on ``x``, like a joint
velocity limit.

:func:`check_dynamic` reads ``robot``, ``effort`` and ``tool_speed`` into a
:class:`DynamicLimits`, which computes the coefficients at path samples (batched over
the samples) and the signed limit ratios the check between grid points reads;
:func:`torques` and :func:`tool_speeds` read them back along a timed motion.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..dynamics import _check, _path_rows
from ..robot import Robot
from .path_geometry import path_derivatives, path_states
from .rows import blocks


@dataclass(frozen=True, eq=False)
class DynamicLimits:
    """A robot's torque and tool-speed limits, as the timing reads them.

    Attributes
    ----------
    robot : Robot
        The arm whose joints the path moves.
    effort : ndarray (n,) or None
        Joint torque (force) limits, N m (N), or None (no torque limit).
    tool : ndarray (k,)
        Tool-speed limits, translational (m/s) then angular (rad/s), those given (``k`` of 0, 1, 2).
    tool_kinds : tuple of str
        Which rows of the geometric Jacobian each of ``tool`` limits: ``"tool speed"`` (``J_v``),
        ``"tool angular speed"`` (``J_w``).
    """

    robot: Robot
    effort: np.ndarray | None
    tool: np.ndarray
    tool_kinds: tuple

    @property
    def n(self) -> int:
        return int(self.robot.n)

    @property
    def n_torque(self) -> int:
        """Torque components (``n`` with an effort limit, else 0)."""
        return 0 if self.effort is None else self.n

    @property
    def width(self) -> int:
        """Columns of :meth:`features`: ``a, b, c`` (``3 n``) with an effort limit, then one per tool limit."""
        return 3 * self.n_torque + self.tool.size

    def features(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray, torque: bool = True,
                 tool: bool = True) -> np.ndarray:
        """The coefficients at samples ``(K, n)``: ``[a, b, c, |J_v q'|, |J_w q'|]`` (those limited), ``(K, width)``.

        ``torque`` / ``tool`` False: those columns are left zero (not computed; their rows would not bind)."""
        out = []
        if self.effort is not None and not torque:
            out.append(np.zeros((q.shape[0], 3 * self.n)))
        elif self.effort is not None:  # a = M q', b = M q'' + C(q, q') q', c = g(q): one generated function
            out.append(_path_rows(self.robot, q, dq, ddq))
        if self.tool.size and not tool:
            out.append(np.zeros((q.shape[0], self.tool.size)))
        elif self.tool.size:
            J = self.robot.geometric_jacobian(q)
            tw = np.einsum("kij,kj->ki", J, dq)
            for kind in self.tool_kinds:
                rows = tw[:, :3] if kind == "tool speed" else tw[:, 3:]
                out.append(np.sqrt(np.einsum("ki,ki->k", rows, rows))[:, None])
        return _side_by_side(out, (q.shape[0],))

    def torque_coefficients(self, feat: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(a, b, c)`` of the torque rows from :meth:`features` ``(..., width)``, each ``(..., n)``."""
        n = self.n
        return feat[..., :n], feat[..., n:2 * n], feat[..., 2 * n:3 * n]

    def tool_rates(self, feat: np.ndarray) -> np.ndarray:
        """``|J q'|`` per tool limit ``(..., k)`` from :meth:`features`."""
        return feat[..., 3 * self.n_torque:]

    def tool_cap(self, feat: np.ndarray, tau: Any = 1.0) -> np.ndarray:
        """``min_k (tau lim_k / |J_k q'|)^2`` ``(...)``: the tool-speed bound on ``x`` (inf where none binds)."""
        j = self.tool_rates(feat)
        if not j.shape[-1]:
            return np.full(feat.shape[:-1], np.inf)
        with np.errstate(divide="ignore"):
            r = (np.asarray(tau)[..., None] * self.tool) / j  # inf where J q' = 0
        return r.min(axis=-1) ** 2

    def ratios(self, feat: np.ndarray, xs: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Signed limit ratios ``(..., n_torque + k)``: ``(a u + b x + c) / effort``, then ``|J q'| sqrt(x) / lim``.

        ``feat`` ``(..., width)``; ``xs`` and ``u`` broadcast against ``feat[..., 0]``.
        """
        out = []
        if self.effort is not None:
            a, b, c = self.torque_coefficients(feat)
            out.append((a * u[..., None] + b * xs[..., None] + c) / self.effort)
        if self.tool.size:
            out.append(self.tool_rates(feat) * np.sqrt(np.maximum(xs, 0.0))[..., None] / self.tool)
        return _side_by_side(out, feat.shape[:-1])

    def labels(self) -> list[str]:
        """A label per ratio of :meth:`ratios`: ``"torque q<j>"`` (joints from 1), then the tool kinds."""
        return [f"torque q{j + 1}" for j in range(self.n_torque)] + list(self.tool_kinds)


def _side_by_side(parts: list, lead: tuple) -> np.ndarray:
    """The arrays ``parts`` ``(*lead, k_i)`` side by side on the last axis: the one part itself where there is one (a
    fresh array of the caller's: a copy of 1.3 MB cost a 1000-point torque-limited solve 2-3 ms in fresh memory
    pages), zeros ``(*lead, 0)`` for none."""
    if len(parts) == 1:
        return parts[0]
    return np.concatenate(parts, axis=-1) if parts else np.zeros(tuple(lead) + (0,))


def torque_rows(m: int, rows: tuple, torque: tuple, X: np.ndarray | None = None) -> tuple:
    """The torque rows beside the acceleration rows ``rows = (alpha, beta, xcap)`` of ``m`` intervals: ``(alpha,
    alpha_lo, beta, xcap)``, the acceleration rows first (``alpha_lo = alpha`` there), then the torque rows.

    ``torque``: ``((At, b, c, cAt), cB, cC, e, X0)`` (:func:`armtraj.timing.problem._torque_data`), each ``(m, R, n)``
    (``e`` ``(m, 1, n)``; ``X0`` and ``X`` are not read: the rows need no bound on ``x_i``). Between its constraint
    points the torque ``At u + b x_i + c`` rises at most ``cAt |u| + cB x_i + cC`` above its values there (the bump
    margins; ``x_i >= 0``), so each point and joint imposes

    .. math::

        (A_t \\pm c_{At})\\, u + (b + c_B)\\, x_i + c \\le e - c_C, \\qquad
        (A_t \\pm c_{At})\\, u + (b - c_B)\\, x_i + c \\ge -(e - c_C):

    the margin of ``b`` as a term of ``x_i`` itself, exact for every ``x_i``, not a constant folded at a bound of
    ``x_i``. (Folded at the interval's cap, it took up to half the limit where ``x`` is in fact small: at the end
    of a path ending at rest, where ``q' = 0`` and the gravity load leaves less than half of a joint's effort, the
    rows then held no motion at all, and with a little more room they held ``x`` at 2e-4 of toppra's.) The two
    sides have different coefficients of ``x_i``, so each is a row of its own, one-sided
    (:func:`one_sided_rows`): four rows per point and joint, upper sides first, ``+ cAt`` before ``- cAt``.
    Computed a block of intervals at a time (:func:`armtraj.timing.rows.blocks`: small temporaries) into the
    result."""
    alpha, beta, xcap = rows
    (At, b, c, cAt), cB, cC, e, _ = torque
    Ra, (R, n) = alpha.shape[1], At.shape[1:]
    Rt = 4 * R * n
    # one buffer for the three: from 4 MB (1000 grid points on the Panda: 5 MB) numpy asks Linux for huge pages, and
    # their first touch costs 3 page faults instead of 1,230 (2.8 ms of a 30 ms solve; three arrays of 1.7 MB each
    # are fresh pages on every solve, the allocator returning them to the system in between)
    out_a, out_l, out_b = np.empty((3, m, Ra + Rt))
    out_a[:, :Ra], out_l[:, :Ra], out_b[:, :Ra] = alpha, alpha, beta
    xct = np.empty(m)
    for sl in blocks(m, Rt):
        k = At[sl].shape[0]
        a2 = np.empty((k, 2, R, n))  # the two copies
        np.add(At[sl], cAt[sl], out=a2[:, 0])
        np.subtract(At[sl], cAt[sl], out=a2[:, 1])
        lim = e[sl] - cC[sl]
        views = [_shaped(out[sl, Ra:], (k, 2, 2, R, n)) for out in (out_a, out_l, out_b)]
        xct[sl] = _one_sided_into(a2, b[sl][:, None], cB[sl][:, None], c[sl][:, None], lim[:, None], *views)
    return out_a, out_l, out_b, np.minimum(xcap, xct)


def _shaped(view: np.ndarray, shape: tuple) -> np.ndarray:
    """``view`` (a block of an output's columns) as ``shape``, still a view of the output (never a copy)."""
    out = view.view()
    out.shape = shape  # raises where that needs a copy
    return out


def one_sided_rows(a: np.ndarray, b: np.ndarray, cb: np.ndarray, c: np.ndarray, e: np.ndarray) -> tuple:
    """``a u + (b + cb) x + c <= e`` and ``a u + (b - cb) x + c >= -e`` as rows ``-alpha_lo - beta x <= u <= alpha -
    beta x`` of their own, ``(alpha, alpha_lo, beta, xcap)``: ``(K, 2, ...)`` (the upper rows, then the lower ones;
    ``...`` the shape of ``a`` and of the others broadcast against it, intervals first: ``K``), ``xcap`` ``(K,)``.

    The upper side bounds ``u`` from above where ``a > 0`` (``alpha = (e - c) / a``, ``alpha_lo = inf``) and from
    below where ``a < 0`` (``alpha_lo = (e - c) / |a|``, ``alpha = inf``); the lower side the other way round, with
    ``e + c``. A bound whose offset exceeds its limit is held at 0 (as :func:`armtraj.timing.rows.offset_rows`).
    Rows with ``a = 0`` bound ``x`` alone: ``x <= (e - c) / (b + cb)`` where ``b + cb > 0``, ``x <= (e + c) / (cb -
    b)`` where ``b - cb < 0``; they get ``alpha = alpha_lo = inf``, ``beta = 0``.

    >>> al, lo, be, xc = one_sided_rows(np.array([[2.0, -2.0]]), 1.0, 0.5, 0.5, 1.5)
    >>> al[0].tolist(), lo[0].tolist(), be[0].tolist()  # upper: u <= 0.5 - 0.75 x; lower: u >= -1 - 0.25 x
    ([[0.5, inf], [inf, 1.0]], [[inf, 0.5], [1.0, inf]], [[0.75, -0.75], [0.25, -0.25]])
    """
    a = np.asarray(a, dtype=float)
    alpha, alpha_lo, beta = (np.empty((a.shape[0], 2) + a.shape[1:]) for _ in range(3))
    xcap = _one_sided_into(a, b, cb, c, e, alpha, alpha_lo, beta)
    return alpha, alpha_lo, beta, xcap


def _one_sided_into(a, b, cb, c, e, alpha, alpha_lo, beta):
    """:func:`one_sided_rows` into ``alpha``, ``alpha_lo``, ``beta`` ``(K, 2, ...)`` (views of the caller's rows:
    no copy after); returns ``xcap``. Each bound is written once where it binds, ``inf`` elsewhere."""
    shape = a.shape
    K = shape[0]
    pos, neg = a > 0, a < 0
    hi = np.maximum(e - c, 0.0)  # the upper side's room
    lo = np.maximum(e + c, 0.0)
    bu, bl = b + cb, b - cb
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.abs(a)
        np.divide(1.0, inv, out=inv)  # inf where a = 0: those rows get inf bounds below
        r = np.multiply(hi, inv)
        for out, side, where in ((alpha, 0, pos), (alpha_lo, 0, neg)):
            out[:, side] = np.inf
            np.copyto(out[:, side], r, where=where)
        np.multiply(lo, inv, out=r)
        for out, side, where in ((alpha, 1, neg), (alpha_lo, 1, pos)):
            out[:, side] = np.inf
            np.copyto(out[:, side], r, where=where)
        np.divide(bu, a, out=beta[:, 0])
        np.divide(bl, a, out=beta[:, 1])
    zero = ~(pos | neg)
    xcap = np.full(K, np.inf)
    if zero.any():
        beta[:, 0][zero], beta[:, 1][zero] = 0.0, 0.0
        hi, lo = np.broadcast_to(hi, shape), np.broadcast_to(lo, shape)
        bu, bl = np.broadcast_to(bu, shape), np.broadcast_to(bl, shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            up = np.where(zero & (bu > 0), hi / bu, np.inf)
            dn = np.where(zero & (bl < 0), lo / -bl, np.inf)
        xcap = np.minimum(up, dn).reshape(K, -1).min(axis=1)
    return xcap


def point_data(path: Any, dyn: DynamicLimits | None, s: np.ndarray, what: str) -> tuple:
    """``(q', q'', features)`` of the path at ``s``: features ``(K, F)`` of ``dyn``, or None without one."""
    if dyn is None:
        dq, ddq = path_derivatives(path, s, what)
        return dq, ddq, None
    q, dq, ddq = path_states(path, s, what)
    return dq, ddq, dyn.features(q, dq, ddq)


def add_extra(P: Any, ek: np.ndarray, ef: np.ndarray, s: np.ndarray) -> None:
    """Append constraint points ``(interval ek, fraction ef)`` at path parameters ``s`` to the problem's ``extra``,
    the path evaluated there (and the features, with torque or tool limits)."""
    dq, ddq, feat = point_data(P.path, P.dyn, s, "sample")
    ok, of, odq, oddq = P.extra
    P.extra = (np.concatenate([ok, ek]), np.concatenate([of, ef]), np.concatenate([odq, dq]),
               np.concatenate([oddq, ddq]))
    if P.dyn is not None:
        P.extra_feat = feat if P.extra_feat is None else np.concatenate([P.extra_feat, feat])


def check_dynamic(robot: Any, effort: Any, tool_speed: Any, n: int) -> DynamicLimits | None:
    """``robot``, ``effort`` and ``tool_speed`` of :func:`armtraj.time_optimal` checked: a :class:`DynamicLimits`,
    or None where neither limit is given (``robot`` alone then changes nothing)."""
    tool = _tool_speed(tool_speed)
    if effort is None and not tool:
        return None
    need = "effort" if effort is not None else "tool_speed"
    if robot is None:
        raise ValueError(f"{need} needs the robot whose joints the path moves: pass robot= (an armtraj.Robot, e.g. "
                         "armtraj.from_urdf(...)) with it")
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be an armtraj.Robot (e.g. armtraj.from_urdf(...)), got {type(robot).__name__}")
    if robot.n != n:
        raise ValueError(f"robot has {robot.n} joints but the path has {n} axes: give the robot whose joints the path "
                         "moves")
    eff = None
    if effort is not None:
        _check(robot, robot._checked_inertials())  # the dynamics' own refusals, before any work: none, or some missing
        eff = _validate.per_axis(effort, "effort", n, allow_inf=True)  # inf: no torque limit on that joint
    kinds = tuple(k for k, v in zip(("tool speed", "tool angular speed"), tool) if v is not None)
    lims = np.array([v for v in tool if v is not None], dtype=float)
    return DynamicLimits(robot, eff, lims, kinds)


def _tool_speed(tool_speed):
    """``(v_max, w_max)`` checked (each None or > 0); ``()`` for None."""
    if tool_speed is None:
        return ()
    msg = ("tool_speed must be a pair (v_max, w_max): the tool's translational speed limit (m/s) and its angular "
           "speed limit (rad/s), each > 0 or None (no limit)")
    if isinstance(tool_speed, (str, bytes)) or not hasattr(tool_speed, "__len__") or len(tool_speed) != 2:
        raise ValueError(f"{msg}, got {tool_speed!r}")
    out = []
    for v, name in zip(tool_speed, ("tool_speed[0] (v_max)", "tool_speed[1] (w_max)")):
        out.append(None if v is None else _validate.positive(v, name))
    return tuple(out) if any(v is not None for v in out) else ()


def _timed_robot(timed, robot, what):
    dyn = getattr(timed, "dynamic", None)
    robot = dyn.robot if robot is None and dyn is not None else robot
    if not isinstance(robot, Robot):
        raise ValueError(f"{what} needs the robot: pass robot= (an armtraj.Robot), or time the motion with "
                         "time_optimal(..., robot=robot, effort=... or tool_speed=...)")
    if robot.n != timed.n_axes:
        raise ValueError(f"robot has {robot.n} joints but the motion has {timed.n_axes} axes")
    return robot


def _times(timed, t):
    if t is None:
        return np.asarray(timed.breakpoints, dtype=float)
    return np.atleast_1d(np.asarray(t, dtype=float))


def torques(timed: Any, t: npt.ArrayLike | None = None, robot: Robot | None = None) -> np.ndarray:
    """Joint torques ``tau = M(q) qdd + C(q, qd) qd + g(q)`` along a timed motion, ``(len(t), n)``.

    Parameters
    ----------
    timed : TimeOptimal or any motion with ``evaluate(t) -> (q, qd, qdd)``
        The motion (e.g. the result of :func:`armtraj.time_optimal`).
    t : array_like, optional
        Times (s) in ``[0, tf]``; default the grid times (``timed.breakpoints``).
    robot : Robot, optional
        The arm (with link inertials); default the one ``timed`` was timed with (``robot=``).

    Returns
    -------
    ndarray, shape (len(t), n)
        N m (revolute joints), N (prismatic), under the robot's gravity.

    Examples
    --------
    >>> import numpy as np, armtraj
    >>> from armtraj.timing import straight_path, time_optimal
    >>> from armtraj.timing.dynamic import torques
    >>> arm = armtraj.models.puma560()
    >>> timed = time_optimal(straight_path([0, 0.3, -0.5, 0, 0.4, 0], [0.5, 0.6, -0.2, 0.3, 0.1, 0.5]),
    ...                      vmax=1.0, amax=2.0, n_grid=50, robot=arm, effort=[97.6, 186.4, 89.4, 24.2, 20.1, 21.3])
    >>> tau = torques(timed, np.linspace(0, timed.tf, 101))
    >>> tau.shape, bool(np.all(np.abs(tau) <= [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]))
    ((101, 6), True)
    """
    robot = _timed_robot(timed, robot, "torques")
    q, qd, qdd = timed.evaluate(_times(timed, t))
    return robot.inverse_dynamics(q, qd, qdd)


def tool_speeds(timed: Any, t: npt.ArrayLike | None = None, robot: Robot | None = None) -> np.ndarray:
    """The tool's translational (m/s) and angular (rad/s) speed along a timed motion, ``(len(t), 2)``.

    ``|J_v(q) qd|`` and ``|J_w(q) qd|`` from :meth:`armtraj.Robot.geometric_jacobian` (base frame, tool point).

    Parameters
    ----------
    timed : TimeOptimal or any motion with ``evaluate(t) -> (q, qd, qdd)``
        The motion.
    t : array_like, optional
        Times (s) in ``[0, tf]``; default the grid times (``timed.breakpoints``).
    robot : Robot, optional
        The arm; default the one ``timed`` was timed with.

    Returns
    -------
    ndarray, shape (len(t), 2)
        Columns: translational speed, angular speed.

    Examples
    --------
    >>> import numpy as np, armtraj
    >>> from armtraj.timing import straight_path, time_optimal
    >>> from armtraj.timing.dynamic import tool_speeds
    >>> arm = armtraj.models.puma560()
    >>> timed = time_optimal(straight_path([0, 0.3, -0.5, 0, 0.4, 0], [0.5, 0.6, -0.2, 0.3, 0.1, 0.5]),
    ...                      vmax=1.0, amax=2.0, n_grid=50, robot=arm, tool_speed=(0.25, None))
    >>> v = tool_speeds(timed, np.linspace(0, timed.tf, 101))
    >>> v.shape, bool(v[:, 0].max() <= 0.25)
    ((101, 2), True)
    """
    robot = _timed_robot(timed, robot, "tool_speeds")
    q, qd, _ = timed.evaluate(_times(timed, t))
    tw = np.einsum("kij,kj->ki", robot.geometric_jacobian(q), qd)
    return np.stack([np.linalg.norm(tw[:, :3], axis=1), np.linalg.norm(tw[:, 3:], axis=1)], axis=1)
