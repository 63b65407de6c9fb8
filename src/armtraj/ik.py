"""Numeric inverse kinematics of any arm: damped least squares on a batch of targets, with restarts.

:func:`solve` returns an :class:`IKResult` (one entry per target, as the
Robotics Toolbox's ``IKSolution`` for one): the solutions, which targets were
solved, the iterations and first guesses each took, the residuals, and why a
target failed, naming the joint and the amount when the only solutions found
lie outside the position limits. :class:`RobotIK` gives every
:class:`armtraj.Robot` its IK methods on top of it: :meth:`~RobotIK.ik_solve`
returns the result, :meth:`~RobotIK.ik`, ``ik_numeric`` and ``ik_pose`` its
solutions as arrays (or the error naming the failed targets).

The method (Wampler 1986; Nakamura & Hanafusa 1986): with ``e`` the pose error
(position error over the arm's size; orientation error the rotation vector of
``R_target R^T``) and ``J_s`` the correspondingly scaled geometric Jacobian,
each step solves ``(J_s^T J_s + lambda I) du = J_s^T e`` for every target at
once, with ``lambda = mu |e|^2`` (Yamashita & Fukushima 2001). The layers, each
in its own module: what the solver knows of one arm (:class:`ArmTables`,
:mod:`armtraj._ik_arm`, built once per robot), the steps and the batch with its
first guesses and restarts (:func:`damped_step`, :mod:`armtraj._ik_batch`), and
here the call, its result and the robot's methods. :class:`Redundancy` and
:class:`RedundantMap` resolve an arm with more than six joints at the velocity
level, for :func:`armtraj.mapping.redundant_path`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:  # annotations only: armtraj.robot imports this module
    from .robot import Robot

from . import _validate
from ._ik_arm import LIBRARY_SEED, LIBRARY_SIZE, POSITION_WEIGHT, ArmTables  # noqa: F401 (the solver's tables)
from ._ik_batch import CHOLESKY_MIN, cholesky_solve, damped_step, solve_batch, solve_spd  # noqa: F401 (its step)
from .poses import _rotvec, check_transform

__all__ = ["IK_TOL", "IKResult", "IKError", "ArmTables", "RobotIK", "Redundancy", "RedundantMap", "solve"]

#: Default IK tolerance: position error relative to the arm's size (:attr:`armtraj.Robot.scale`), orientation
#: error in rad.
IK_TOL = 1e-9

#: The options of :meth:`RobotIK.ik` (those of :meth:`RobotIK.ik_numeric`).
_IK_OPTIONS = ("tol", "max_iter", "restarts", "seed", "return_mask")


@dataclass(frozen=True, eq=False)
class IKError:
    """Which targets an IK call could not solve (attached to the ``ValueError`` as ``.ik_error``)."""

    failed: np.ndarray  # indices into the flattened leading axes of the targets
    position_residual: np.ndarray  # m, best found per failed target
    angle_residual: np.ndarray  # rad (zeros for position-only IK)


@dataclass(frozen=True, eq=False)
class IKResult:
    """The outcome of a numeric IK call, one entry per target (leading shape ``(...)`` of the targets).

    Attributes
    ----------
    q : ndarray, shape (..., n)
        Solutions where ``success``; elsewhere the attempt with the smallest
        residual (brought inside the position limits), which is *not* a solution.
    success : ndarray of bool, shape (...)
        Verified by a final forward kinematics: position error ``<= tol * scale``,
        orientation error ``<= tol`` rad, and ``q`` inside the position limits.
    iterations : ndarray of int, shape (...)
        Evaluations of the residual and Jacobian spent on the target over all its
        attempts (one per Levenberg-Marquardt iteration; an attempt from the seed
        library counts its tabled first evaluation).
    searches : ndarray of int, shape (...)
        First guesses started for the target (at most ``restarts + 1``; when few
        targets are left, several start at once, so a solved target may show more
        than the one that solved it).
    position_error : ndarray, shape (...)
        ``|p(q) - p_target|``, m.
    orientation_error : ndarray, shape (...)
        Angle of ``R_target R(q)^T``, rad (0 for position-only IK).
    reason : ndarray of str, shape (...)
        ``""`` where solved; else why not, e.g. which joint the solutions found
        leave its limits by how much.
    """

    q: np.ndarray
    success: np.ndarray
    iterations: np.ndarray
    searches: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    reason: np.ndarray

    def __repr__(self) -> str:
        return f"IKResult({self.success.size} targets, {int(self.success.sum())} solved)"

    @property
    def all_solved(self) -> bool:
        """Whether every target was solved."""
        return bool(np.all(self.success))



# --- the public call --------------------------------------------------------------------------------


def _checked_options(tol, max_iter, restarts, seed):
    tol = _validate.positive(tol, "tol")
    if not tol < 1:
        raise ValueError(f"tol must be below 1 (a fraction of the arm's size, and rad), got {tol:g}")
    if not isinstance(seed, np.random.Generator):
        seed = _validate.integer(seed, "seed", 0)
    for v, name, least in ((max_iter, "max_iter", 1), (restarts, "restarts", 0)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < least:
            raise ValueError(f"{name} must be an integer >= {least}, got {v!r}")
    return tol, int(max_iter), int(restarts), seed


def _first_guesses(q0, n, lead):
    """``q0`` as one row per target ``(m, n)``, or ``None``."""
    if q0 is None:
        return None
    q0 = _validate.as_vectors(q0, "q0", width=n)
    m = int(np.prod(lead, dtype=int))
    try:
        return np.array(np.broadcast_to(q0, lead + (n,)), dtype=float).reshape(m, n)
    except ValueError as exc:
        raise ValueError(f"q0 must have shape ({n},) or {lead + (n,)}, got {q0.shape}") from exc


def _reasons(tables, ok, limit, units):
    """Why each target failed (``""`` where solved): the joint limits when only solutions outside them were found."""
    joint, angle, excess = limit
    out = np.full(ok.shape, "", dtype=object)
    lo, hi = tables.qlim.T
    for i in np.flatnonzero(~ok):
        if np.isfinite(excess[i]):
            j, u = int(joint[i]), units[int(joint[i])]
            side, bound = ("above q_max", hi[j]) if excess[i] > 0 else ("below q_min", lo[j])
            out[i] = (f"solutions found only outside the position limits: joint {j + 1} near {angle[i]:.3g} {u}, "
                      f"about {abs(excess[i]):.2g} {u} {side} = {bound:.6g} {u}")
        else:
            out[i] = "no solution within the tolerance found: out of reach, or too close to a singularity"
    return out.astype(str)


def solve(robot: Robot, p: npt.ArrayLike, R: npt.ArrayLike | None = None, q0: npt.ArrayLike | None = None, *,
          tol: float = IK_TOL, max_iter: int = 30, restarts: int = 100,
          seed: int | np.random.Generator = 0) -> IKResult:
    """Numeric IK of a robot for tool positions ``p`` ``(..., 3)`` and, optionally, orientations ``R`` ``(..., 3, 3)``.

    Parameters
    ----------
    robot : Robot
        Any :class:`armtraj.Robot`; its position limits (``robot.qlim``) are kept.
    p : array_like, shape (..., 3)
        Target tool positions, m (checked finite).
    R : array_like, shape (..., 3, 3), optional
        Target tool orientations (rotation matrices); position-only IK when ``None``.
    q0 : array_like, shape (n,) or (..., n), optional
        First guesses (rad / m), clipped into the limits; without them, and for the
        restarts, the configurations of a seeded library nearest the target, then
        seeded random ones.
    tol : float
        Position tolerance relative to ``robot.scale``; also the orientation tolerance in rad.
    max_iter : int
        Iterations per attempt (>= 1).
    restarts : int
        Attempts from further first guesses per target after the first one (>= 0).
    seed : int or numpy.random.Generator
        Seed of the random first guesses (the result is deterministic).

    Returns
    -------
    IKResult

    Examples
    --------
    >>> from armtraj.models import planar2
    >>> arm = planar2()
    >>> res = solve(arm, [[1.0, 1.0, 0.0], [3.0, 0.0, 0.0]])
    >>> res.success.tolist(), res.searches.tolist()
    ([True, False], [64, 101])
    >>> np.allclose(arm.fk(res.q[0]), [1.0, 1.0, 0.0])
    True
    """
    tol, max_iter, restarts, seed = _checked_options(tol, max_iter, restarts, seed)
    tables = robot._ik_tables
    p = np.asarray(p, dtype=float)
    lead = p.shape[:-1]
    P = np.ascontiguousarray(p.reshape(-1, 3))
    Rt = None if R is None else np.ascontiguousarray(np.asarray(R, dtype=float).reshape(-1, 3, 3))
    first = _first_guesses(q0, tables.n, lead)
    if first is not None:
        first = np.clip(first, *tables.qlim.T)
    out = solve_batch(tables, P, Rt, first, tol, max_iter, restarts + 1, np.random.default_rng(seed))
    q, inside = tables.into_limits(out.q)
    ep, ea = tables.errors(q, P, Rt)  # the final, independent check: FK of what is returned
    ok = (ep <= tol * tables.scale) & (ea <= tol) & inside
    units = ["rad" if j == "R" else "m" for j in tables.joint_types]
    reason = _reasons(tables, ok, out.limit, units)
    return IKResult(q.reshape(lead + (tables.n,)), ok.reshape(lead), out.iterations.reshape(lead),
                    out.searches.reshape(lead), ep.reshape(lead), ea.reshape(lead), reason.reshape(lead))


def failure(result: IKResult, name: str, scale: float, tol: float, restarts: int, pose: bool) -> ValueError:
    """The ``ValueError`` for the failed targets of ``result`` (with ``.ik_error``), as ``Robot.ik`` raises it."""
    ok = result.success.reshape(-1)
    lead = result.success.shape
    ep, ea = result.position_error.reshape(-1), result.orientation_error.reshape(-1)
    reason = result.reason.reshape(-1)
    bad = np.flatnonzero(~ok)
    where = [tuple(int(k) for k in np.unravel_index(i, lead)) if lead else () for i in bad[:5]]
    details = ", ".join(
        f"{w}: position {ep[i]:.3g} m ({ep[i] / scale:.2g} of the arm's size)"
        + (f", orientation {ea[i]:.3g} rad" if pose else "")
        + (f" ({reason[i]})" if reason[i].startswith("solutions found only outside") else "")
        for w, i in zip(where, bad[:5])
    )
    err = ValueError(
        f"IK failed for {bad.size} of {ok.size} targets of {name!r} after {restarts} restarts "
        f"(tolerance {tol:g} relative to the arm's size {scale:.4g} m{f' and {tol:g} rad' if pose else ''}); "
        f"smallest residuals found at {details}{' ...' if bad.size > 5 else ''}: out of reach, outside the joint "
        f"limits, or too close to a singularity; use return_mask=True to get the solvable ones"
    )
    err.ik_error = IKError(bad, ep[bad], ea[bad])
    return err


# --- the IK methods of every robot ------------------------------------------------------------------------


class RobotIK:
    """The inverse kinematics methods of :class:`armtraj.Robot` (``ik``, ``ik_numeric``, ``ik_pose``, ``ik_solve``).

    A mixin: :class:`armtraj.Robot` inherits it, and is the class to use. It holds the
    calls from targets to joint vectors and leaves the solving to :func:`solve`, which
    reads the arm through its :class:`ArmTables` (``_ik_tables``, built on first use
    and dropped by :meth:`armtraj.Robot.with_limits`). A subclass with closed forms (the
    paper's :class:`armtraj.Manipulator`) overrides :meth:`ik` and keeps its contract,
    ``ik(x, q0=None, **options)``.

    >>> from armtraj import Revolute, from_dh
    >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
    >>> arm.ik_solve([[1.0, 1.0, 0.0], [3.0, 0.0, 0.0]])  # the second target is out of reach
    IKResult(2 targets, 1 solved)
    """

    #: Whether :meth:`ik` solves each target on its own in closed form, continuous along a continuous path (the
    #: paper's :class:`armtraj.Manipulator`); a numeric IK (``False``) is followed along a path from ``q0`` instead.
    closed_form_ik: ClassVar[bool] = False

    def _on_singular_surface(self, x: np.ndarray) -> np.ndarray:
        """Mask ``(...)`` of tool points known to be singular to within rounding although the Jacobian's measure may
        not show it (a closed form's reach boundary: :class:`armtraj.Manipulator`); none for a numeric IK."""
        return np.zeros(np.shape(x)[:-1], dtype=bool)

    def _path_rates(self, q: np.ndarray, dx: np.ndarray, ddx: np.ndarray) -> tuple | None:
        """``(J, det J, q', q'')`` of a tool path ``x(s)`` at ``q`` ``(N, 3)`` in closed form, where the arm has one (the
        paper's :class:`armtraj.Manipulator`: one generated call instead of the Jacobian, its checked inverse and the
        rate term); None here: the caller inverts the Jacobian (:class:`armtraj._linalg.CheckedInverse`)."""
        return None

    @cached_property
    def _ik_tables(self) -> ArmTables:
        """What the numeric IK needs of this arm (:class:`ArmTables`), built on first use."""
        return ArmTables(self)

    def ik(self, x: npt.ArrayLike, q0: npt.ArrayLike | None = None,
           **options: Any) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Joint vectors ``(..., n)`` that put the tool point at ``x`` ``(..., 3)`` (m): :meth:`ik_numeric`.

        Every robot's ``ik`` takes ``(x, q0=None, **options)``; the options are the
        robot's own (:class:`armtraj.Manipulator` solves in closed form and adds ``elbow``).

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Target tool positions, m.
        q0 : array_like, shape (n,) or (..., n), optional
            First guesses (rad / m).
        **options
            ``tol``, ``max_iter``, ``restarts``, ``seed``, ``return_mask``: as :meth:`ik_numeric`.

        Returns
        -------
        q : ndarray, shape (..., n)
        ok : ndarray of bool, shape (...), only with ``return_mask=True``

        Raises
        ------
        ValueError
            For an option this robot does not take, and as :meth:`ik_numeric`.

        Examples
        --------
        >>> from armtraj import Revolute, from_dh
        >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
        >>> q = arm.ik([1.0, 1.0, 0.0])
        >>> np.allclose(arm.fk(q), [1.0, 1.0, 0.0])
        True
        """
        unknown = sorted(set(options) - set(_IK_OPTIONS))
        if unknown:
            raise ValueError(f"{type(self).__name__}.ik of {self.name!r} takes the options {list(_IK_OPTIONS)}, got "
                             f"{unknown}" + (" (elbow chooses a closed-form branch of the paper's arms; a numeric IK "
                                             "follows q0 instead)" if "elbow" in unknown else ""))
        return self.ik_numeric(x, q0, **options)

    def ik_numeric(self, x: npt.ArrayLike, q0: npt.ArrayLike | None = None, *, tol: float = IK_TOL,
                   max_iter: int = 30, restarts: int = 100, seed: int = 0,
                   return_mask: bool = False) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Joint vectors ``(..., n)`` that put the tool point at ``x`` ``(..., 3)`` (m), numerically.

        :func:`solve`, position only: for an arm with more than 3
        joints the solution is one of many. Each returned ``q`` satisfies
        ``|fk(q) - x| <= tol * scale`` and lies inside the position limits
        (:attr:`qlim`); targets that fail after all restarts raise
        ``ValueError`` naming them (and, where the only solutions found lie
        outside the limits, the joint and by how much), or, with
        ``return_mask=True``, come back as NaN rows with ``False`` in the mask
        (:meth:`ik_solve` gives the whole :class:`IKResult`).

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Target tool positions, m.
        q0, tol, max_iter, restarts, seed
            As :func:`solve`: first guesses (rad / m; without them the
            seed library's configurations nearest the target), the position
            tolerance relative to :attr:`scale`, iterations per attempt, further
            attempts per target (as the Robotics Toolbox's ``slimit``, which
            counts the first), and the seed of the random first guesses.
        return_mask : bool
            Return ``(q, ok)`` instead of raising for failed targets.

        Returns
        -------
        q : ndarray, shape (..., n)
        ok : ndarray of bool, shape (...), only with ``return_mask=True``

        Examples
        --------
        >>> from armtraj import Revolute, from_dh
        >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
        >>> q = arm.ik_numeric([0.0, 1.5, 0.0])
        >>> np.allclose(arm.fk(q), [0.0, 1.5, 0.0])
        True
        """
        x = _validate.as_vectors(x, "x")
        return self._ik_arrays(x, None, q0, tol, max_iter, restarts, seed, return_mask)

    def ik_pose(self, T: npt.ArrayLike, q0: npt.ArrayLike | None = None, *, tol: float = IK_TOL,
                max_iter: int = 30, restarts: int = 100, seed: int = 0,
                return_mask: bool = False) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Joint vectors ``(..., n)`` that give tool poses ``T`` ``(..., 4, 4)``, numerically (:func:`solve`).

        Damped least squares with Levenberg-Marquardt damping on all targets
        together; an attempt that stalls, heads for a solution outside
        ``qlim`` or reaches ``max_iter`` iterations gives its place to another
        first guess, up to ``restarts`` more per target. Every returned
        solution satisfies ``|p(q) - p_target| <= tol * scale``, an orientation
        error ``<= tol`` rad and the position limits, checked by a final FK.

        Parameters
        ----------
        T : array_like, shape (..., 4, 4)
            Target tool poses (rigid transforms, m).
        q0, tol, max_iter, restarts, seed, return_mask
            As :meth:`ik_numeric`; ``tol`` also bounds the orientation error in rad.

        Returns
        -------
        q : ndarray, shape (..., n)
        ok : ndarray of bool, shape (...), only with ``return_mask=True``

        Examples
        --------
        >>> from armtraj.models import puma560
        >>> robot = puma560()
        >>> T = robot.pose([0.1, 0.7, -0.8, 0.2, 0.5, 0.3])
        >>> q = robot.ik_pose(T)
        >>> np.allclose(robot.pose(q), T)
        True
        """
        T = check_transform(T, "T")
        return self._ik_arrays(T[..., :3, 3], T[..., :3, :3], q0, tol, max_iter, restarts, seed, return_mask)

    def ik_solve(self, target: npt.ArrayLike, q0: npt.ArrayLike | None = None, *, tol: float = IK_TOL,
                 max_iter: int = 30, restarts: int = 100, seed: int = 0) -> IKResult:
        """The numeric IK's whole result for tool positions ``(..., 3)`` or poses ``(..., 4, 4)``: never raises for
        a target it cannot solve.

        Parameters
        ----------
        target : array_like, shape (..., 3) or (..., 4, 4)
            Tool positions (m) for position-only IK, or tool poses (rigid transforms).
        q0, tol, max_iter, restarts, seed
            As :meth:`ik_numeric`.

        Returns
        -------
        IKResult
            ``q``, ``success``, ``iterations``, ``searches``, ``position_error``,
            ``orientation_error`` and ``reason``, one entry per target.

        Examples
        --------
        >>> from armtraj import Revolute, from_dh
        >>> arm = from_dh([Revolute(a=1.0, qlim=(-1.0, 1.0)), Revolute(a=1.0, qlim=(0.0, 1.0))])
        >>> res = arm.ik_solve([[1.1451, 1.443, 0.0], [-0.1533, 1.9317, 0.0]])
        >>> res.success.tolist()
        [True, False]
        >>> str(res.reason[1])
        'solutions found only outside the position limits: joint 1 near 1.39 rad, about 0.39 rad above q_max = 1 rad'
        """
        arr = np.asarray(target) if not isinstance(target, np.ndarray) else target
        if arr.ndim >= 2 and arr.shape[-2:] == (4, 4):
            T = check_transform(arr, "target")
            p, R = T[..., :3, 3], T[..., :3, :3]
        else:
            p, R = _validate.as_vectors(target, "target"), None
        return solve(self, p, R, q0, tol=tol, max_iter=max_iter, restarts=restarts, seed=seed)

    def _ik_arrays(self, p, R, q0, tol, max_iter, restarts, seed, return_mask):
        """:func:`solve` as arrays: ``q`` (NaN rows where failed) and the mask, or the error."""
        result = solve(self, p, R, q0, tol=tol, max_iter=max_iter, restarts=restarts, seed=seed)
        if not return_mask and not result.all_solved:
            raise failure(result, self.name, self.scale, float(tol), restarts, R is not None)
        q = result.q.copy()
        q[~result.success] = np.nan
        return (q, result.success) if return_mask else q


# --- arms with more than six joints: the redundancy at the velocity level ----------------------------------------


@dataclass(frozen=True)
class Redundancy:
    """The null-space preference of an arm with more than six joints along a pose path.

    The joint rates are ``q' = J^+ x' + (I - J^+ J) z`` with the weighted pseudo-inverse
    ``J^+ = M J^T (J M J^T)^-1`` (``M = diag(rho^2)``, the joint ranges squared: a joint moves
    in proportion to its range) and the null-space motion ``z = -gain * sigma * M grad h``
    descending the preference

    .. math::

        h(q) = \\frac{w_{rest}}{2} \\sum_i \\left(\\frac{q_i - r_i}{\\rho_i}\\right)^2
             + w_{lim} \\sum_i \\left(\\frac{2 q_i - q_{min,i} - q_{max,i}}{\\rho_i}\\right)^8

    (``rho`` the joint ranges, the unit scale for a joint without limits; the second sum, flat
    near mid-range and 1 per joint at a limit, only over joints with both limits: a steep wall
    whose gradient stays bounded, so the integration stays smooth; a limit is not promised by
    it but checked, and a path that still reaches one is refused), scaled by
    ``sigma = |x'|`` (the tool's unit-free speed: the linear part over the arm's size, plus the
    angular part), so the null-space motion is per unit of path travelled: the joint path does
    not depend on the timing and the arm rests where the tool rests.

    Parameters
    ----------
    rest : array_like, shape (n,), optional
        The preferred posture ``r`` (rad or m); ``None``: the middle of the position limits
        (0 for a joint without them).
    gain : float
        ``>= 0``; 0 gives the plain pseudo-inverse (minimum-norm joint rates).
    rest_weight, limit_weight : float
        ``>= 0``: the weights ``w_rest`` and ``w_lim`` of the two terms of ``h``.
    """

    rest: npt.ArrayLike | None = None
    gain: float = 1.0
    rest_weight: float = 1.0
    limit_weight: float = 0.2

    def checked(self, robot: Robot) -> "_Preference":
        """The preference's arrays for ``robot``, each value checked (a ValueError naming it otherwise)."""
        for name in ("gain", "rest_weight", "limit_weight"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v >= 0):
                raise ValueError(f"redundancy.{name} must be a finite number >= 0, got {v!r}")
        lo, hi = np.asarray(robot.qlim, dtype=float).T
        both = np.isfinite(lo) & np.isfinite(hi)
        rho = np.where(both, hi - lo, robot._unit_scales())
        if self.rest is None:
            rest = np.where(both, 0.5 * (lo + hi), 0.0)
        else:
            rest = _validate.vector(self.rest, "redundancy.rest", robot.n)
        return _Preference(rest, rho, np.where(both, lo, 0.0), np.where(both, hi, 0.0), both,
                           float(self.gain), float(self.rest_weight), float(self.limit_weight))


@dataclass(frozen=True)
class _Preference:
    """:class:`Redundancy` as arrays for one robot: ``h``, its scaled gradient and second derivative."""

    rest: np.ndarray
    rho: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    bounded: np.ndarray
    gain: float
    w_rest: float
    w_lim: float

    def h(self, q: np.ndarray) -> np.ndarray:
        """The preference ``h(q)`` ``(...)`` (dimensionless)."""
        x = np.where(self.bounded, (2 * q - self.lo - self.hi) / self.rho, 0.0)
        rest = 0.5 * self.w_rest * np.sum(((q - self.rest) / self.rho) ** 2, axis=-1)
        return rest + self.w_lim * np.sum(x ** 8, axis=-1)

    def descent(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(u, du)``: ``u = rho^2 grad h`` ``(..., n)`` and its derivative ``du/dq`` (diagonal, ``(..., n)``)."""
        x = np.where(self.bounded, (2 * q - self.lo - self.hi) / self.rho, 0.0)
        u = self.w_rest * (q - self.rest) + 16 * self.w_lim * self.rho * x ** 7
        du = self.w_rest + np.where(self.bounded, 224 * self.w_lim * x ** 6, 0.0)
        return u, du


class RedundantMap:
    """The velocity-level IK of a redundant arm: ``q' = J^+ x' + N z``, its exact derivative, and poses reached by
    minimum-norm Newton steps (:class:`Redundancy`; :func:`armtraj.mapping.redundant_path` integrates it)."""

    def __init__(self, robot: Robot, pref: _Preference):
        self.robot, self.pref = robot, pref
        self.M = pref.rho ** 2  # the metric of J^+ and of the descent, so N M is symmetric and z descends h
        self.task_scale = np.r_[np.full(3, 1.0 / robot.scale), np.ones(3)]

    def pinv(self, J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(J^+, G^-1)`` ``(N, n, 6)``, ``(N, 6, 6)`` with ``G = J M J^T``; singular samples are NaN rows."""
        MJt = self.M[:, None] * np.swapaxes(J, -1, -2)
        Ginv = np.linalg.inv(J @ MJt)
        return MJt @ Ginv, Ginv

    def speed(self, V: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(sigma, sigma')``: the tool's unit-free speed and its rate (its one-sided limit where the tool rests)."""
        v, a = V * self.task_scale, A * self.task_scale
        sigma = np.linalg.norm(v, axis=-1)
        moving = sigma > 0
        dsigma = np.where(moving, np.sum(v * a, axis=-1) / np.where(moving, sigma, 1.0), np.linalg.norm(a, axis=-1))
        return sigma, dsigma

    def rates(self, q: np.ndarray, V: np.ndarray) -> np.ndarray:
        """``q'`` ``(N, n)`` at joint vectors ``q`` ``(N, n)`` for twists ``V`` ``(N, 6)``."""
        J = self.robot.geometric_jacobian(q)
        return self._combine(self.pinv(J)[0], J, q, V)[0]

    def _combine(self, P, J, q, V):
        sigma, _ = self.speed(V, V)
        u, _ = self.pref.descent(q)
        z = -self.pref.gain * sigma[:, None] * u
        Nz = z - np.einsum("nij,njk,nk->ni", P, J, z)
        return np.einsum("nij,nj->ni", P, V) + Nz, z

    def evaluate(self, q: np.ndarray, V: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(q', q'')`` ``(N, n)``: ``q''`` the exact derivative of ``q'`` along the path (module notes)."""
        J = self.robot.geometric_jacobian(q)
        P, Ginv = self.pinv(J)
        dq, z = self._combine(P, J, q, V)
        dJ = self.robot.geometric_jacobian_rate(q, dq)
        MdJt = self.M[:, None] * np.swapaxes(dJ, -1, -2)
        dG = dJ @ (self.M[:, None] * np.swapaxes(J, -1, -2)) + J @ MdJt
        dP = MdJt @ Ginv - P @ dG @ Ginv  # d/ds of M J^T G^-1
        dN = -(dP @ J + P @ dJ)  # d/ds of I - J^+ J
        sigma, dsigma = self.speed(V, A)
        u, du = self.pref.descent(q)
        dz = -self.pref.gain * (dsigma[:, None] * u + sigma[:, None] * du * dq)
        ddq = (np.einsum("nij,nj->ni", dP, V) + np.einsum("nij,nj->ni", P, A) + np.einsum("nij,nj->ni", dN, z)
               + dz - np.einsum("nij,njk,nk->ni", P, J, dz))
        return dq, ddq

    def project(self, q: np.ndarray, T: np.ndarray, iters: int = 12) -> tuple[np.ndarray, np.ndarray]:
        """``(q, err)``: ``q`` ``(N, n)`` moved onto the poses ``T`` by minimum-norm Newton steps ``J^+ e``.

        The steps lie in the row space of ``J``, so the null-space posture of the seeds is kept;
        ``err`` is the remaining unit-free pose error ``(N,)``.
        """
        q = np.array(q, dtype=float)
        for _ in range(iters):
            e = self.pose_error(q, T)
            err = np.linalg.norm(e * self.task_scale, axis=-1)
            if np.all(err <= 1e-14):
                break
            P, _ = self.pinv(self.robot.geometric_jacobian(q))
            q = q + np.einsum("nij,nj->ni", P, e)
        return q, np.linalg.norm(self.pose_error(q, T) * self.task_scale, axis=-1)

    def pose_error(self, q: np.ndarray, T: np.ndarray) -> np.ndarray:
        """The twist ``(N, 6)`` from the tool pose at ``q`` to ``T``: ``(p_T - p; rotvec(R_T R^T))``, base frame."""
        Tq = self.robot.pose(q)
        dR = T[:, :3, :3] @ np.swapaxes(Tq[:, :3, :3], -1, -2)
        return np.concatenate([T[:, :3, 3] - Tq[:, :3, 3], _rotvec(dR)], axis=-1)
