"""Joint-space paths for time-optimal timing: a straight line, a task path through a robot's IK.

:func:`straight_path` gives the line ``q(s) = p0 + (pf - p0) s / s_end``;
:func:`joint_path` reads a task-space path through a robot's IK as a joint path
``q(s)`` (:class:`JointPath`) with analytic derivatives (paper Sec. III, the
path parameter for time):

.. math::

    q' = J^{-1} x', \\qquad q'' = J^{-1} (x'' - J' q')

for a 3-axis position path ``x(s)`` on a 3-joint arm (``J`` the linear
Jacobian), or for a pose path (:func:`armtraj.pose_path`) on a 6-joint arm
(``J`` the geometric Jacobian, ``x'`` the twist). :func:`check_path` reads any
path through the path protocol (:func:`armtraj.interfaces.as_path`) and
:func:`path_derivatives` is how the solver reads it: ``(q', q'')``, checked
finite, the failing ``s`` named (:class:`PathError`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from .. import _validate
from .._ik_batch import BatchLU, solved_at
from .._linalg import (SINGULAR_TOL, CheckedInverse, SingularJacobianError, _ratio_of, inverse_condition,
                       joint_rates, nearest_turn)
from ..ik import IK_TOL
from ..interfaces import MAX_SAMPLES, GeometricPath, as_path
from ..poses import PosePath, rotvec
from ..robot import Robot
from ..trajectory import Segment, Trajectory

class PathError(ValueError):
    """A path that cannot be evaluated at some parameter values (out of reach, singular).

    ``index`` is the first bad sample (into the array that was evaluated) and
    ``s`` its path parameter.
    """

    def __init__(self, message: str, index: int, s: float):
        super().__init__(message)
        self.index = index
        self.s = s


@runtime_checkable
class _UndeclaredPath(Protocol):
    """A path that has the protocol's members without declaring it (not a :class:`GeometricPath` subclass).

    Kept for callers written before :mod:`armtraj.interfaces` (the fuzz harness's scipy wrapper); new
    paths subclass :class:`GeometricPath`.
    """

    t0: float
    tf: float
    n_axes: int

    def evaluate(self, s: Any) -> Any: ...


class _DeclaredPath(GeometricPath):
    """An undeclared path (:class:`_UndeclaredPath`) read as a :class:`GeometricPath` that names no knots."""

    def __init__(self, path: Any):
        self.undeclared = path

    t0 = property(lambda self: float(self.undeclared.t0))
    tf = property(lambda self: float(self.undeclared.tf))
    n_axes = property(lambda self: int(self.undeclared.n_axes))

    def evaluate(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.undeclared.evaluate(s)


def check_path(path: Any, name: str = "path") -> tuple[GeometricPath, float, float, int]:
    """``(path, s0, sf, n_axes)``: ``path`` read through the path protocol, its range checked.

    Any :class:`armtraj.interfaces.GeometricPath` (an armtraj trajectory, its
    time axis read as ``s``; a :class:`JointPath`), a scipy piecewise
    polynomial or a toppra path (:func:`armtraj.interfaces.as_path`).
    """
    if not isinstance(path, GeometricPath) and isinstance(path, _UndeclaredPath):
        path = _DeclaredPath(path)
    path = as_path(path, name)
    return path, float(path.t0), float(path.tf), int(path.n_axes)


def path_derivatives(path: GeometricPath, s: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    """``(q', q'')`` of ``path`` at ``s``, checked finite; ``what`` names the samples for messages."""
    return path_states(path, s, what)[1:]


def path_states(path: GeometricPath, s: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(q, q', q'')`` of ``path`` at ``s``, the derivatives checked finite (:func:`path_derivatives`)."""
    q, dq, ddq = path.evaluate(s)
    dq, ddq = np.asarray(dq, dtype=float), np.asarray(ddq, dtype=float)
    for arr, name in ((dq, "q'"), (ddq, "q''")):
        if not np.logical_and.reduce(np.isfinite(arr), axis=None):
            k = int(np.argwhere(~np.isfinite(arr))[0][0])
            raise PathError(f"{name}(s) is not finite at s = {s[k]:.6g} ({what} {k}): the joint rates are unbounded there",
                            k, float(s[k]))
    return np.asarray(q, dtype=float), dq, ddq


def straight_path(p0: npt.ArrayLike, pf: npt.ArrayLike, s_end: float = 1.0) -> Trajectory:
    """The straight line from ``p0`` (at ``s = 0``) to ``pf`` (at ``s = s_end``) as a path.

    A one-segment degree-1 :class:`armtraj.Trajectory`, its time axis read as
    the path parameter: ``q(s) = p0 + (pf - p0) s / s_end``, ``q' = (pf - p0) / s_end``,
    ``q'' = 0``.

    Parameters
    ----------
    p0, pf : array_like, shape (n_axes,)
        End points (rad, m, any unit).
    s_end : float
        Length of the parameter range, > 0.

    Returns
    -------
    Trajectory
        ``method="line"``, on ``[0, s_end]``.

    >>> line = straight_path([0.0, 1.0], [2.0, 1.0])
    >>> q, dq, ddq = line.evaluate(0.5)
    >>> q.tolist(), dq.tolist(), ddq.tolist()
    ([1.0, 1.0], [2.0, 0.0], [0.0, 0.0])
    """
    p0 = np.atleast_1d(_validate.as_vectors(p0, "p0", width=None))
    pf = np.atleast_1d(_validate.as_vectors(pf, "pf", width=None))
    if p0.ndim != 1 or p0.shape != pf.shape or p0.size == 0:
        raise ValueError(f"p0 and pf must be 1-D of the same length >= 1 (one entry per axis), got shapes {p0.shape} "
                         f"and {pf.shape}")
    L = _validate.positive(s_end, "s_end")
    with np.errstate(over="ignore"):
        slope = (pf - p0) / L
    if not np.isfinite(slope).all():
        i = int(np.flatnonzero(~np.isfinite(slope))[0])
        raise ValueError(f"pf - p0 overflows on axis {i} (p0[{i}] = {p0[i]:g}, pf[{i}] = {pf[i]:g}) or over s_end = "
                         f"{L:g}: give end points and s_end on a common scale (e.g. in other units)")
    coeffs = np.stack([slope, p0], axis=1)  # highest power first: slope, offset
    return Trajectory((Segment(0.0, L, coeffs),), "line", {})


# --- task space to joint space ----------------------------------------------------------------


@dataclass(frozen=True)
class TaskMap:
    """How one kind of task path goes through a robot: its IK, its square Jacobian and the rate term.

    ``name`` says what the path gives (``"position"``: points ``(N, 3)`` in m;
    ``"pose"``: poses ``(N, 4, 4)`` with twists ``(N, 6)``), ``n_joints`` how
    many joints it drives (a square Jacobian).
    """

    name: str
    n_joints: int
    ik: Callable[..., np.ndarray]  # ik(robot, x, q0, elbow) -> q (N, n)
    jacobian: Callable[[Any, np.ndarray], np.ndarray]  # (N, n, n)
    bias: Callable[[Any, np.ndarray, np.ndarray], np.ndarray]  # J' q' (N, n)
    measure_name: str  # the singularity measure: for a pose, _pose_measure (from the LU factors, _pose_rates); for a
    # position, the volume ratio (armtraj._linalg.volume_ratio), which CheckedInverse computes with the inverse


def _position_ik(robot, x, q0, elbow):
    options = {} if elbow is None else {"elbow": elbow}
    return robot.ik(x, **options) if q0 is None else robot.ik(x, q0=q0, **options)


def _pose_ik(robot, T, q0, elbow):
    return robot.ik_pose(T, q0=q0)


def _pose_measure(robot, J, q, det=None, F2=None):
    """``robot.singularity_measure(q)`` where it can decide the threshold, from ``J`` (the geometric Jacobian at ``q``).

    The measure is only compared with ``SINGULAR_TOL`` (and printed where it is below). With ``Js`` the scaled
    Jacobian (:meth:`armtraj.Robot.singularity_measure`), ``F`` its Frobenius norm and ``n = 6``,
    ``sigma_n / sigma_1 = |det Js| / (sigma_1 * sigma_1 ... sigma_(n-1)) >= (n-1)^((n-1)/2) |det Js| / F^n``
    (``sigma_1 <= F``, and the product of the first ``n - 1`` by the mean of their squares, ``<= F^2 / (n - 1)``).
    Where that bound is at least ``2 SINGULAR_TOL`` the measure is above the threshold (the rounding of ``det``,
    relative ``~ n eps / measure``, is far below the factor 2) and the bound stands for it; elsewhere the SVD gives
    the measure itself. A batched ``det`` costs a tenth of the SVDs: the same decisions, the same messages.
    ``det`` and ``F2``, when given: the scaled Jacobians' determinants (from their LU factors, :func:`_pose_rates`)
    and squared Frobenius norms.
    """
    n = J.shape[-1]
    if det is None:
        Js = robot._unit_free_jacobian(J)
        F2, det = np.einsum("...ij,...ij->...", Js, Js), np.linalg.det(Js)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        bound = (n - 1) ** ((n - 1) / 2) * np.abs(det) / F2 ** (n / 2)
    unsure = ~(bound >= 2 * SINGULAR_TOL)  # NaN (a zero Jacobian) too
    if unsure.any():
        bound[unsure] = inverse_condition(robot._unit_free_jacobian(J[unsure]))
    return bound


POSITION = TaskMap("position", 3, _position_ik, lambda r, q: r.jacobian(q), lambda r, q, dq: r.velocity_bias(q, dq),
                   "volume ratio of J_v")
POSE = TaskMap("pose", 6, _pose_ik, lambda r, q: r.geometric_jacobian(q), lambda r, q, dq: r.twist_bias(q, dq),
               "scaled inverse condition number of J")


@dataclass(frozen=True, eq=False)
class JointPath(GeometricPath):
    """A task-space path mapped through a robot's IK: ``q(s) = IK(x(s))``, with analytic ``q'``, ``q''``.

    ``q' = J^-1 x'`` and ``q'' = J^-1 (x'' - J' q')`` (the mapping of
    :func:`armtraj.task_to_joint`, with the path parameter for time; for a pose
    path ``x'`` is the twist and ``J`` the geometric Jacobian). Build it with
    :func:`joint_path`. A :class:`armtraj.interfaces.GeometricPath` on the task
    path's parameter range ``[t0, tf]``.
    """

    robot: Robot
    task: Any
    elbow: str | None = None
    _ref: tuple | None = field(default=None, repr=False)  # (s_ref, q_ref, revolute columns): the 2 pi branch
    _seed: _Branch | None = field(default=None, repr=False)  # a numeric IK's branch: its first guesses
    kind: TaskMap = field(default=POSITION, repr=False)

    @property
    def t0(self) -> float:
        return float(self.task.t0)

    @property
    def tf(self) -> float:
        return float(self.task.tf)

    @property
    def n_axes(self) -> int:
        return int(self.robot.n)

    @property
    def breakpoints(self) -> np.ndarray:
        """The task path's breakpoints (where its derivatives may jump), or its ends."""
        b = _task_breakpoints(self.task)
        return np.asarray([self.t0, self.tf] if b is None else b, dtype=float)

    def _ik(self, x, s):
        """``(q, J)``: joint vectors at task samples ``x`` (parameters ``s``) and the task Jacobian there where the IK
        gave it (None: compute it); a refusal names the first ``s`` refused, and so does a numeric IK's solution on
        another branch than the one followed (:func:`_check_branch`).

        A numeric IK followed along the path (``_seed``, a :class:`_Branch`) first tries the branch's prediction at
        every sample: where it already solves its target (:func:`armtraj._ik_batch.solved_at`, the IK's own test
        of convergence) it is the answer, its Jacobian from the same generated call; only the others are solved,
        seeded with it. Every answer is then polished by one Newton step from that call
        (:func:`armtraj._ik_batch.polish_scaled`): positions exact to rounding, not to the IK's tolerance, so that
        they agree with the analytic ``q'``, ``q''`` between closely spaced samples (a fit through them,
        :meth:`armtraj.interfaces.TrajectoryLike.to_ppoly`, would otherwise turn that noise into ``q''`` error
        ``~ tol / h^2``).
        """
        if self._seed is None:
            return self._solved(x, s, None), None
        q0 = self._seed.predict(s)
        P, R = (x[:, :3, 3], x[:, :3, :3]) if self.kind is POSE else (x, None)
        tables = self.robot._ik_tables
        ok, jac, q = solved_at(tables, q0, P, R, IK_TOL, polish=True)
        if ok.all():
            return q, jac
        rest = np.flatnonzero(~ok)
        try:
            q0[rest] = self._solved(x[rest], s[rest], q0[rest])
        except PathError as exc:  # named in the whole array
            raise PathError(str(exc), int(rest[exc.index]), exc.s) from exc
        # the IK's solutions are within its tolerance: polished, and their Jacobians, from one call
        _, jac[rest], q[rest] = solved_at(tables, q0[rest], P[rest], None if R is None else R[rest], IK_TOL,
                                          polish=True)
        return q, jac

    def _solved(self, x, s, q0):
        """The IK's joint vectors at task samples ``x`` (first guesses ``q0`` on the branch followed, or None)."""
        def ik(k):
            q = np.asarray(self.kind.ik(self.robot, x[k], None if q0 is None else q0[k], self.elbow), dtype=float)
            if q0 is not None:  # within a step of the reference (the prediction's error) and BRANCH_JUMP of it
                _check_branch(self.robot, q - q0[k], q0[k], s[k], "the branch followed from the start",
                              self._seed.step)
            return q

        try:
            return ik(slice(None))
        except PathError:  # a jump to another branch, named where it is
            raise
        except ValueError as exc:  # locate the first sample the IK refuses
            for k in range(len(x)):
                try:
                    ik(slice(k, k + 1))
                except ValueError:
                    raise PathError(f"the IK fails at s = {s[k]:.6g}: {exc}", k, float(s[k])) from exc
            raise

    def _branch(self, s, q):
        """Put revolute angles on the branch continuous along the path (see :func:`joint_path`)."""
        if self._ref is None:
            return q
        s_ref, q_ref, cols = self._ref
        for j in cols:
            q[:, j] = nearest_turn(q[:, j], np.interp(s, s_ref, q_ref[:, j]))
        return q

    def _positions(self, s1):
        """``(q, x', x'', J)`` at ``s1``: ``J`` the task Jacobian where the IK gave it, else None."""
        x, dx, ddx = _task_samples(self.task, self.kind, s1)
        q, jac = self._ik(x, s1)
        return self._branch(s1, q), dx, ddx, jac  # (whole turns of revolute joints leave J as it is)

    def __call__(self, s: npt.ArrayLike) -> np.ndarray:
        """Joint positions ``(len(s), n)`` (``(n,)`` for scalar ``s``) at path parameters ``s``.

        Parameters
        ----------
        s : float or array_like, shape (N,)
            Path parameters in ``[t0, tf]``.

        Returns
        -------
        ndarray
            Joint positions, rad or m.
        """
        s = np.asarray(s, dtype=float)
        q = self._positions(np.atleast_1d(s))[0]
        return q[0] if s.ndim == 0 else q

    def evaluate(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, q', q'')`` at path parameters ``s``, each ``(len(s), n)``: derivatives with respect to ``s``.

        Parameters
        ----------
        s : float or array_like, shape (N,)
            Path parameters in ``[t0, tf]``.

        Returns
        -------
        (q, dq, ddq) : ndarray, shape (N, n), or (n,) for scalar ``s``
            Joint positions and their first and second derivatives along the path.

        Raises
        ------
        PathError
            Where the IK fails or the path meets a singular configuration (naming ``s``).
        """
        s = np.asarray(s, dtype=float)
        s1 = np.atleast_1d(s)
        q, dx, ddx, jac = self._positions(s1)
        rates = self.robot._path_rates(q, dx, ddx) if self.kind is POSITION and jac is None else None
        if rates is not None:  # the arm's closed form: J, det J, q', q'' from one generated call
            J, det, dq, ddq = rates
            measure = _ratio_of(J, det)  # the volume ratio, as CheckedInverse computes it
            bad = ~(measure >= SINGULAR_TOL)
            if bad.any():
                k = int(np.argmax(bad))
                raise _singular(s1, q, k, self.kind.measure_name, float(measure[k]))
            return (q[0], dq[0], ddq[0]) if s.ndim == 0 else (q, dq, ddq)
        if jac is None:
            jac = np.asarray(self.kind.jacobian(self.robot, q), dtype=float)
        bias = lambda qd: np.asarray(self.kind.bias(self.robot, q, qd), dtype=float)  # noqa: E731
        if self.kind is POSE:
            dq, ddq = _pose_rates(self.robot, q, jac, dx, ddx, bias, s1)
        else:
            try:
                inverse = CheckedInverse(jac, None, SINGULAR_TOL, measure_name=self.kind.measure_name)
            except SingularJacobianError as exc:
                raise _singular(s1, q, exc.index[0], self.kind.measure_name, exc.measure) from exc
            dq, ddq = joint_rates(inverse, dx, ddx, bias)
        out = (q, dq, ddq)
        return tuple(o[0] for o in out) if s.ndim == 0 else out

    def sample(self, n: int = 501) -> np.ndarray:
        """``n`` equally spaced path parameters from ``t0`` to ``tf``.

        Parameters
        ----------
        n : int
            How many, >= 2.

        Returns
        -------
        ndarray, shape (n,)

        Raises
        ------
        ValueError
            For ``n`` beyond :data:`armtraj.interfaces.MAX_SAMPLES` (the array alone would take ``8 n`` bytes, and
            every evaluation of the path far more): naming ``n`` and the bound.

        >>> import armtraj
        >>> path = joint_path(armtraj.articulated(), straight_path([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5]))
        >>> path.sample(3).tolist()
        [0.0, 0.5, 1.0]
        """
        n = _validate.integer(n, "n", 2)
        if n > MAX_SAMPLES:
            raise ValueError(f"n = {n} samples is more than {MAX_SAMPLES:.0e} (n * 8 bytes per parameter, and each "
                             f"evaluated through the IK); ask for fewer, or evaluate the path piece by piece with "
                             f"evaluate(s)")
        return np.linspace(self.t0, self.tf, n)


def _singular(s, q, k, measure_name, value):
    """The :class:`PathError` of a singular configuration at sample ``k`` (measure ``value``)."""
    return PathError(
        f"the path meets a singular configuration at s = {s[k]:.6g} (q = {np.round(q[k], 6).tolist()}, "
        f"{measure_name} = {value:.2e} < {SINGULAR_TOL:g}): the joint rates q'(s) are unbounded there", k, float(s[k]))


def _pose_rates(robot, q, jac, dx, ddx, bias, s):
    """``(q', q'')`` of a pose path from the geometric Jacobians ``jac`` ``(N, 6, 6)``: ``J^-1 x'`` and
    ``J^-1 (x'' - J' q')`` (paper Sec. III), refused where the scaled inverse condition number is below
    ``SINGULAR_TOL`` (:func:`_pose_measure`). The unit-free Jacobian ``Js = Dr J Dc`` (rows over the arm's size,
    prismatic columns times it) is factored once over the batch (:class:`armtraj._ik_batch.BatchLU`: its
    determinant serves the measure) and ``J^-1 b = Dc Js^-1 Dr b``."""
    Js = robot._unit_free_jacobian(jac)  # our own array: factored in place
    F2 = np.einsum("...ij,...ij->...", Js, Js)
    lu = BatchLU(Js, overwrite=True)
    measure = _pose_measure(robot, jac, q, lu.det, F2)
    bad = ~(measure >= SINGULAR_TOL)
    if bad.any():
        k = int(np.argmax(bad))
        raise _singular(s, q, k, POSE.measure_name, float(measure[k]))
    dr = np.ones(6)
    dr[:3] = 1.0 / robot.scale
    dc = robot._unit_scales()
    dq = lu.solve(dx * dr) * dc
    ddq = lu.solve((ddx - bias(dq)) * dr) * dc
    return dq, ddq


def _task_breakpoints(task):
    if isinstance(task, PosePath):
        return task.timing.breakpoints
    return task.breakpoints


def _task_samples(task, kind, s):
    """``(x, x', x'')`` of the task path at ``s``: points ``(N, 3)`` or poses ``(N, 4, 4)``, and their rates."""
    x, dx, ddx = (np.asarray(v, dtype=float) for v in task.evaluate(s))
    point_shape = (4, 4) if kind is POSE else (3,)
    return x.reshape((s.size, *point_shape)), dx.reshape(s.size, kind.n_joints), ddx.reshape(s.size, kind.n_joints)


#: Samples used once by :func:`joint_path` to fix the branch of revolute angles.
_BRANCH_SAMPLES = 2049


def _task_kind(robot, task_path):
    """``(task path, TaskMap)``: which map drives ``robot`` along ``task_path``, or a ValueError saying why none."""
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be an armtraj robot (armtraj.Robot: e.g. armtraj.articulated(), "
                         f"armtraj.from_dh(...) or armtraj.models.ur5()), got {type(robot).__name__}")
    n = int(robot.n)
    kinds = "a 3-axis position path x(s) in m (e.g. straight_path(p0, pf)) for a 3-joint robot, or a pose path " \
            "(armtraj.pose_path(T0, Tf, timing)) for a 6-joint robot or one with more joints (its redundancy " \
            "resolved in the null space, e.g. armtraj.models.panda())"
    if isinstance(task_path, PosePath):
        if n < POSE.n_joints:
            raise ValueError(f"task_path is a pose path, which drives a 6-joint robot or one with more joints (6 "
                             f"task coordinates), but robot has {n} joints; task_path must be {kinds}")
        return task_path, POSE
    task_path, _, _, n_task = check_path(task_path, "task_path")
    if n_task != 3 or n != POSITION.n_joints:
        raise ValueError(f"task_path has {n_task} axes and robot has {n} joints; task_path must be {kinds}")
    return task_path, POSITION


def joint_path(robot: Robot, task_path: Any, elbow: str | None = None, redundancy: Any = None,
               q0: npt.ArrayLike | None = None) -> JointPath:
    """A task-space path read through the robot's IK as a joint-space path ``q(s)``.

    Parameters
    ----------
    robot : Robot
        An armtraj robot (:func:`armtraj.articulated`, :func:`armtraj.from_dh`,
        :func:`armtraj.models.ur5`, ...): 3 joints for a position path, 6 or
        more for a pose path (more: :func:`armtraj.mapping.redundant_path`, the
        redundancy resolved in the null space, a :class:`armtraj.mapping.RedundantPath`).
    task_path : GeometricPath or PosePath
        A 3-axis position path ``x(s)`` (m; e.g. :func:`straight_path`, a
        circle through :func:`armtraj.path.path_trajectory`), its time axis read
        as the path parameter ``s``; or a pose path (:func:`armtraj.pose_path`)
        through :meth:`armtraj.Robot.ik_pose`.
    elbow : str or None
        IK branch passed to ``robot.ik`` (``"down"``, the paper's choice, or
        ``"up"``) for robots whose IK has closed-form branches
        (``robot.closed_form_ik``: the paper's arms, :func:`armtraj.articulated`);
        None (the default): the robot's own IK, for a numeric IK the branch
        through the start followed continuously along the path.
    redundancy : armtraj.mapping.Redundancy or None
        The null-space preference of an arm with more than 6 joints along a
        pose path (``None``: ``Redundancy()``); refused for any other.
    q0 : array_like, shape (n,), optional
        The configuration the robot starts from (rad or m), e.g. where it
        stands or where the previous segment ends: it must put the tool on the
        task path's first point or pose to the IK's tolerance
        (:data:`armtraj.ik.IK_TOL` of the arm's size; ``q0 = ...`` and
        ``task_path`` starting at ``robot.pose(q0)`` do). The path then starts
        at ``q0``, on its ``2 pi`` turns, and follows the IK branch through it:
        for a numeric IK the branch integrated from ``q0``; for a closed-form
        IK the elbow branch ``q0`` is on (``elbow``, if also given, must name
        that branch). ``None``: the IK's own start (a numeric IK's first
        solution, which may lie on any branch; the closed-form ``elbow``).

    Returns
    -------
    JointPath
        ``evaluate(s)`` gives ``(q, q', q'')`` ``(len(s), n)`` in rad or m per
        unit of ``s``. Revolute angles are kept on the branch continuous along
        the path: the path is sampled once at 2049 parameters, the angles are
        unwrapped there, and every evaluation picks the ``2 pi`` multiple
        nearest that reference.

    Raises
    ------
    ValueError
        A robot or task path that do not fit each other (saying what would);
        a ``q0`` off the path's start (saying how far) or on another branch
        than ``elbow``;
        a path point the IK cannot reach (a :class:`PathError` naming ``s``); for
        a numeric IK, a path whose branch through the start ends inside it (its IK
        then finds only another branch, or the branch runs into a position limit:
        the joint path would jump; a :class:`PathError` naming ``s`` and the joint).

    >>> import armtraj
    >>> arm = armtraj.articulated()
    >>> path = joint_path(arm, straight_path([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5]))
    >>> np.round(path(0.0), 4).tolist()
    [0.05, -0.3772, -1.4589]
    """
    if isinstance(task_path, PosePath) and isinstance(robot, Robot) and robot.n > POSE.n_joints:
        if elbow is not None:
            raise ValueError(f"elbow = {elbow!r} was given, but a redundant arm along a pose path has no IK branches "
                             f"to choose from: pass elbow=None (the posture is set by redundancy)")
        from ..mapping import redundant_path  # the 7-joint map lives beside task_to_joint's

        start = None if q0 is None else _start(robot, task_path, POSE, q0)
        path = redundant_path(robot, task_path, q0=start, redundancy=redundancy)
        if start is not None:
            _check_start(robot, path(float(task_path.t0)), start)
        return path
    if redundancy is not None:
        raise ValueError("redundancy resolves an arm with more than 6 joints along a pose path; leave it out")
    task_path, kind = _task_kind(robot, task_path)
    if elbow is not None and not isinstance(elbow, str):
        raise ValueError(f"elbow must be a string such as 'down' or 'up', or None, got {elbow!r}")
    closed_form = kind is POSITION and robot.closed_form_ik
    if elbow is not None and not closed_form:
        raise ValueError(f"elbow = {elbow!r} was given, but {type(robot).__name__}'s IK has no closed-form branches to "
                         f"choose from: pass elbow=None to use its own IK")
    start = None if q0 is None else _start(robot, task_path, kind, q0)
    if start is not None and closed_form:
        elbow = _elbow_through(robot, task_path, start, elbow)
    s0, sf = float(task_path.t0), float(task_path.tf)
    path = JointPath(robot, task_path, elbow, kind=kind)
    if not closed_form:  # a numeric IK: the branch through the start, followed along the path
        path = JointPath(robot, task_path, None, None, _continuation(robot, task_path, kind, s0, sf, start), kind)
    cols = tuple(j for j, t in enumerate(str(robot.joint_types)) if t == "R")
    if cols:
        s_ref = np.linspace(s0, sf, _BRANCH_SAMPLES)
        q_ref = path(s_ref)
        turned = np.any(np.abs(np.diff(q_ref[:, list(cols)], axis=0)) > np.pi)
        if turned:
            q_ref[:, list(cols)] = np.unwrap(q_ref[:, list(cols)], axis=0)
        if start is not None:  # the whole turns that put the start on q0's
            shift = nearest_turn(q_ref[0, list(cols)], start[list(cols)]) - q_ref[0, list(cols)]
            turned = turned or bool(np.any(shift))
            q_ref[:, list(cols)] += shift
        if turned:
            path = JointPath(robot, task_path, elbow, (s_ref, q_ref, cols), path._seed, kind)
    if start is not None:
        _check_start(robot, path(s0), start)
    return path


def _start(robot, task_path, kind, q0):
    """``q0`` as a joint vector ``(n,)``, checked to put the tool on the task path's first point or pose to the
    IK's tolerance (:data:`armtraj.ik.IK_TOL` of the arm's size in position, rad in orientation); else a ValueError
    saying how far it is."""
    q0 = _validate.vector(q0, "q0", int(robot.n))
    lo, hi = np.asarray(robot.qlim, dtype=float).T
    out = np.flatnonzero((q0 < lo) | (q0 > hi))
    if out.size:
        j = int(out[0])
        raise ValueError(f"q0[{j}] = {q0[j]:.6g} is outside joint {j + 1}'s position limits [{lo[j]:.6g}, {hi[j]:.6g}]: "
                         f"give a start configuration inside the limits (a revolute joint: a whole turn may bring it "
                         f"there)")
    x0 = _task_samples(task_path, kind, np.array([float(task_path.t0)]))[0][0]
    at = np.asarray(robot.pose(q0), dtype=float)
    scale = float(robot.scale)
    if kind is POSE:
        dist = float(np.linalg.norm(at[:3, 3] - x0[:3, 3]))
        turn = float(np.linalg.norm(rotvec(x0[:3, :3] @ at[:3, :3].T)))  # (not arccos: sqrt(eps) near 0)
    else:
        dist, turn = float(np.linalg.norm(at[:3, 3] - x0)), 0.0
    if not (dist <= IK_TOL * scale and turn <= IK_TOL):
        what = f"{dist:.3g} m" + (f" and {turn:.3g} rad" if kind is POSE else "")
        raise ValueError(f"q0 = {np.round(q0, 6).tolist()} puts the tool {what} from the task path's first "
                         f"{'pose' if kind is POSE else 'point'} (the IK's tolerance: {IK_TOL:g} of the arm's size "
                         f"{scale:.3g} m{', and rad' if kind is POSE else ''}): give the configuration the path starts "
                         f"from (e.g. where the previous segment ends), or start the task path at robot.pose(q0)")
    return q0


def _elbow_through(robot, task_path, q0, elbow):
    """The closed-form IK branch (``"down"`` or ``"up"``) whose solution at the path's first point is ``q0`` (after
    whole turns, within :data:`BRANCH_JUMP`); ``elbow``, if given, must be it: else a ValueError naming the branches'
    solutions."""
    from ..kinematics import ELBOWS

    x0 = _task_samples(task_path, POSITION, np.array([float(task_path.t0)]))[0][0]
    rev = np.array([t == "R" for t in str(robot.joint_types)])
    found = {}
    for e in ELBOWS:
        try:
            q = np.asarray(robot.ik(x0, elbow=e), dtype=float)
        except ValueError:  # this branch leaves the limits there
            continue
        q = np.where(rev, nearest_turn(q, q0), q)
        found[e] = (float(np.abs((q - q0) / robot._unit_scales()).max()), q)
    near = [e for e in ELBOWS if e in found and found[e][0] <= BRANCH_JUMP]
    if elbow is not None and elbow not in near:
        raise ValueError(f"elbow = {elbow!r} was given, but q0 = {np.round(q0, 6).tolist()} is not on that branch"
                         f"{f' (its start: {np.round(found[elbow][1], 6).tolist()})' if elbow in found else ''}: "
                         f"leave elbow out (q0 picks the branch) or give a q0 on the {elbow!r} branch")
    if not near:
        sols = "; ".join(f"{e!r}: {np.round(q, 6).tolist()}" for e, (_, q) in found.items()) or "none inside the limits"
        raise ValueError(f"q0 = {np.round(q0, 6).tolist()} is on no closed-form IK branch at the path's start (the "
                         f"branches there, {sols}): the arm cannot follow the path from q0 (another shoulder posture); "
                         f"start from one of them")
    return elbow if elbow is not None else min(near, key=lambda e: found[e][0])


def _check_start(robot, q_start, q0):
    """Refuse a joint path whose start is not ``q0`` (another branch: beyond :data:`BRANCH_JUMP`, unit-free)."""
    d = float(np.abs((np.asarray(q_start, dtype=float) - q0) / robot._unit_scales()).max())
    if d > BRANCH_JUMP:
        raise ValueError(f"the IK branch through q0 = {np.round(q0, 6).tolist()} starts at "
                         f"{np.round(q_start, 6).tolist()}, {d:.3g} away: q0 is at or near a singular configuration, "
                         f"where the IK cannot tell its branches apart; start from a configuration away from it")


#: Steps of the continuation that fixes the branch of a numeric IK along the path.
_SEED_STEPS = 256


def _continuation(robot, task_path, kind, s0, sf, q0=None):
    """``(s_ref, q_ref)``: the IK branch through the path's start followed continuously along it.

    A numeric IK solves every point on its own and may land on another branch from one sample to
    the next. Here the start is solved once (or is ``q0``, checked to be on it: :func:`_start`),
    ``q' = J^-1 x'`` is integrated along the path (midpoint steps), and the predicted joint vectors
    are polished by one batch IK seeded with them.
    """
    s_ref = np.linspace(s0, sf, _SEED_STEPS + 1)
    x, dx, ddx = _task_samples(task_path, kind, s_ref)
    try:
        q = (np.asarray(kind.ik(robot, x[:1], None, None), dtype=float).reshape(-1) if q0 is None else
             np.array(q0, dtype=float))
    except ValueError as exc:
        raise PathError(f"the IK fails at s = {s0:.6g}: {exc}", 0, s0) from exc
    h = s_ref[1] - s_ref[0]
    dx_mid = _task_samples(task_path, kind, s_ref[:-1] + 0.5 * h)[1]
    pred = np.empty((s_ref.size, q.size))
    pred[0] = q
    for k in range(_SEED_STEPS):
        try:
            q_mid = q + 0.5 * h * np.linalg.solve(np.asarray(kind.jacobian(robot, q), dtype=float), dx[k])
            q = q + h * np.linalg.solve(np.asarray(kind.jacobian(robot, q_mid), dtype=float), dx_mid[k])
        except np.linalg.LinAlgError as exc:
            raise PathError(f"the path meets a singular configuration near s = {s_ref[k]:.6g} (q = "
                            f"{np.round(q, 6).tolist()}): the joint rates q'(s) are unbounded there", k,
                            float(s_ref[k])) from exc
        pred[k + 1] = q
    try:
        q_ref = np.asarray(kind.ik(robot, x, pred, None), dtype=float)
    except ValueError as exc:
        raise PathError(f"the IK fails along the path between s = {s0:.6g} and {sf:.6g}: {exc}", 0, s0) from exc
    # each step of the polished branch against the integrated one's (their drift apart is smooth; a jump is not)
    _check_branch(robot, np.diff(q_ref, axis=0) - np.diff(pred, axis=0), pred[1:], s_ref[1:],
                  "the branch integrated from the start")
    return _Branch.through(robot, kind, s_ref, q_ref, dx, ddx)


@dataclass(frozen=True, eq=False)
class _Branch:
    """A numeric IK's branch along the path: the continuation's joint vectors ``q`` ``(K, n)`` at the uniform ``s``
    ``(K,)`` and the quintic Hermite pieces through them and their rates ``q'``, ``q''`` that predict ``q``
    between them (:meth:`predict`: error ``~ h^6 |q^(6)| / 46080`` in the spacing ``h``, below the IK's tolerance on
    a smooth path, so the prediction is most often the IK's answer: :meth:`JointPath._ik`).

    ``coeffs`` ``(K - 1, 6, n)``: piece ``k``'s coefficients of ``t^0 .. t^5``, ``t = (s - s_k) / h``; ``step`` the
    largest unit-free step between neighbouring ``q`` (the slack of the branch check, :func:`_check_branch`).
    """

    s: np.ndarray
    q: np.ndarray
    coeffs: np.ndarray
    step: float

    @classmethod
    def through(cls, robot, kind, s, q, dx, ddx):
        """The branch through ``q`` at ``s`` with the task rates ``dx``, ``ddx`` there; where the rates are not
        finite (a singular reference point) the pieces are the chords (a first guess, not a prediction)."""
        h = s[1] - s[0]
        with np.errstate(all="ignore"):
            try:
                J = np.asarray(kind.jacobian(robot, q), dtype=float)
                dq = np.linalg.solve(J, dx[..., None])[..., 0]
                ddq = np.linalg.solve(J, (ddx - np.asarray(kind.bias(robot, q, dq), dtype=float))[..., None])[..., 0]
            except np.linalg.LinAlgError:
                dq = ddq = np.full_like(q, np.nan)
            p0, p1 = q[:-1], q[1:]
            m0, m1, a0, a1 = h * dq[:-1], h * dq[1:], h * h * ddq[:-1], h * h * ddq[1:]
            d = p1 - p0
            c = np.stack([p0, m0, 0.5 * a0, 10 * d - 6 * m0 - 4 * m1 - 1.5 * a0 + 0.5 * a1,
                          -15 * d + 8 * m0 + 7 * m1 + 1.5 * a0 - a1, 6 * d - 3 * m0 - 3 * m1 - 0.5 * a0 + 0.5 * a1],
                         axis=1)
        bad = ~np.isfinite(c).all(axis=(1, 2))
        if bad.any():
            c[bad] = 0.0
            c[bad, 0], c[bad, 1] = p0[bad], d[bad]
        step = float(np.abs(np.diff(q, axis=0) / robot._unit_scales()).max())
        return cls(s, q, c, step)

    def predict(self, s: np.ndarray) -> np.ndarray:
        """The branch's joint vectors ``(N, n)`` at ``s`` ``(N,)`` (beyond the ends: the end pieces continued)."""
        h = self.s[1] - self.s[0]
        u = (s - self.s[0]) / h
        k = np.clip(np.floor(u).astype(np.intp), 0, self.coeffs.shape[0] - 1)
        t = (u - k)[:, None]
        c = self.coeffs[k]  # (N, 6, n)
        out = c[:, 5] * t
        for p in (4, 3, 2, 1):
            out += c[:, p]
            out *= t
        out += c[:, 0]
        return out


#: A numeric IK's solution farther than this from the branch followed (rad; prismatic joints in units of the arm's
#: size) is on another branch, or a whole turn away (moved into the position limits): the joint path would jump there.
#: Along the continuation each step is compared with the integrated step; an evaluation's solution with its seed,
#: allowing also the reference's largest step (the seed's interpolation error is below it).
BRANCH_JUMP = 0.1


def _check_branch(robot, d, guess, s, what, slack=0.0):
    """Refuse IK solutions that left the branch followed: ``d`` ``(N, n)``, their deviations from it (unit-free
    beyond ``BRANCH_JUMP + slack``: a jump of the joint path), ``guess`` ``(N, n)`` the branch followed there; names
    the first ``s`` and says why the branch was given up where it can tell (a position limit)."""
    far = np.abs(d / robot._unit_scales()).max(axis=1) > BRANCH_JUMP + slack
    if not far.any():
        return
    k = int(far.argmax())
    lo, hi = np.asarray(robot.qlim, dtype=float).T
    near = np.minimum(guess[k] - lo, hi - guess[k]) / robot._unit_scales()  # the followed branch's room to its limits
    j = int(np.argmin(near))
    why = (f"the branch followed reaches joint {j + 1}'s position limit there (q = {guess[k, j]:.4g}, limits "
           f"[{lo[j]:.4g}, {hi[j]:.4g}])" if near[j] < BRANCH_JUMP else "the IK found only another solution there")
    raise PathError(
        f"the path cannot be followed on one IK branch: at s = {s[k]:.6g} the IK's solution is "
        f"{np.abs(d[k]).max():.3g} from {what} (another branch: the joint path would jump); {why}. Start from another "
        f"posture (a different first pose or the robot's other branch), shorten the path, or widen the limits", k,
        float(s[k]))
