"""toppra, the reference implementation: the same path as a toppra path, the same problem solved by toppra."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..robot import Robot
from .dynamic import DynamicLimits, check_dynamic
from .inputs import grid_size, limit_vector, path_speed
from .path_geometry import check_path
from .result import TimeOptimal, make_result


class _ToppraPath:
    """The same geometry as a toppra path: ``__call__(s, order)``, ``dof``, ``path_interval``."""

    def __init__(self, path):
        self._path = path
        self.dof = int(path.n_axes)
        self.path_interval = np.array([float(path.t0), float(path.tf)])

    def __call__(self, s, order=0):
        return np.asarray(self._path.evaluate(s)[order], dtype=float)

    def eval(self, s):  # toppra's older names, read by its JointTorqueConstraint
        return self(s, 0)

    def evald(self, s):
        return self(s, 1)

    def evaldd(self, s):
        return self(s, 2)


def toppra_path(path: Any) -> "_ToppraPath":
    """``path`` as a toppra geometric path (``__call__(s, order)``, ``dof``, ``path_interval``), same geometry.

    >>> from armtraj.timing import straight_path
    >>> tp = toppra_path(straight_path([0.0], [2.0]))
    >>> tp.dof, tp.path_interval.tolist(), tp(np.array([0.5]), 1).tolist()
    (1, [0.0, 1.0], [[2.0]])
    """
    return _ToppraPath(check_path(path)[0])


def toppra_reference(path: Any, vmax: npt.ArrayLike, amax: npt.ArrayLike, n_grid: int = 200, sd0: float = 0.0,
                     sdf: float = 0.0, *, robot: Robot | None = None, effort: npt.ArrayLike | None = None,
                     tool_speed: tuple[float | None, float | None] | None = None) -> TimeOptimal:
    """The same problem solved by ``toppra`` (0.6.10, seidel solver), as a :class:`TimeOptimal`.

    toppra's ``JointVelocityConstraint`` and ``JointAccelerationConstraint``
    (its default "interpolation" discretisation) on the same uniform grid; its
    path speeds ``sd_vec`` with constant ``s''`` between grid points (toppra's
    ``ParametrizeConstAccel``), so durations and limit excesses compare with
    :func:`time_optimal` one to one. ``controllable`` is toppra's ``K``;
    ``feasible`` is left as ``inf``. Needs the optional package ``toppra``.

    With ``effort`` (and ``robot``, as for :func:`time_optimal`): toppra's
    ``JointTorqueConstraint`` with ``robot.inverse_dynamics`` (no friction, the
    "interpolation" discretisation). With ``tool_speed``: toppra has no such
    constraint, so it is written in toppra's own form (:func:`tool_speed_constraint`):
    a bound on the squared path speed at each grid point, ``x <= (v_max / |J_v q'|)^2``
    (and the angular one), as toppra's own ``JointVelocityConstraint`` bounds it.

    Parameters
    ----------
    path : GeometricPath
        The path, as :func:`time_optimal` takes it.
    vmax, amax : array_like, shape (n,) or scalar
        Joint velocity and acceleration limits (positive).
    n_grid : int
        Points of the uniform grid from the path's start to its end.
    sd0, sdf : float
        Path speeds ``s'`` at the start and the end.
    robot, effort, tool_speed
        The torque and tool-speed limits, as for :func:`time_optimal`.

    Returns
    -------
    TimeOptimal
        toppra's path speeds on the grid as armtraj's result type (``method == "toppra"``).

    Raises
    ------
    ValueError
        Bad inputs, or toppra finds no parameterisation.
    """
    path, s0, sf, n = check_path(path)
    vmax = limit_vector(vmax, "vmax", n)
    amax = limit_vector(amax, "amax", n)
    N = grid_size(n_grid)
    v0, vf = path_speed(sd0, "sd0"), path_speed(sdf, "sdf")
    import toppra as ta  # optional: only the comparison needs it

    dyn = check_dynamic(robot, effort, tool_speed, n)
    grid = np.linspace(s0, sf, N)
    grid[-1] = sf
    cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
            ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]
    if dyn is not None and dyn.effort is not None:
        cons.append(ta.constraint.JointTorqueConstraint(
            lambda q, qd, qdd: dyn.robot.inverse_dynamics(q, qd, qdd), np.stack([-dyn.effort, dyn.effort], axis=1),
            np.zeros(n), discretization_scheme=ta.constraint.DiscretizationType.Interpolation))
    if dyn is not None and dyn.tool.size:
        cons.append(tool_speed_constraint(dyn))
    algo = ta.algorithm.TOPPRA(cons, _ToppraPath(path), gridpoints=grid, solver_wrapper="seidel",
                               parametrizer="ParametrizeConstAccel")
    _, sd, _, K = algo.compute_parameterization(v0, vf, return_data=True)  # (sdd, sd, v, K)
    if sd is None:
        raise ValueError(f"toppra finds no parameterisation ({algo.problem_data.return_code})")
    x = np.asarray(sd, dtype=float) ** 2
    u = np.diff(x) / (2 * np.diff(grid))
    K = np.maximum(np.asarray(K, dtype=float), 0.0)
    return make_result(path, grid, x, u, K[:, 0], K[:, 1], np.full(N - 1, np.inf), vmax, amax, "toppra",
                       {"n_grid": N}, dyn)


def tool_speed_constraint(dyn: DynamicLimits) -> Any:
    """A toppra constraint (a ``LinearConstraint`` with only an ``xbound``, as toppra's ``JointVelocityConstraint``)
    holding the tool's speeds of ``dyn`` (:class:`armtraj.timing.dynamic.DynamicLimits`) at the grid points:
    ``0 <= x <= min_k (lim_k / |J_k(q) q'|)^2``."""
    import toppra as ta

    class ToolSpeedConstraint(ta.constraint.LinearConstraint):
        def __init__(self):
            super().__init__()
            self.dof = dyn.n

        def compute_constraint_params(self, path, gridpoints):
            q, dq = np.atleast_2d(path(gridpoints, 0)), np.atleast_2d(path(gridpoints, 1))
            J = dyn.robot.geometric_jacobian(q)
            cap = np.full(len(gridpoints), np.inf)
            for kind, lim in zip(dyn.tool_kinds, dyn.tool):
                rows = J[:, :3] if kind == "tool speed" else J[:, 3:]
                rate = np.linalg.norm(np.einsum("kij,kj->ki", rows, dq), axis=1)
                with np.errstate(divide="ignore"):
                    cap = np.minimum(cap, (lim / rate) ** 2)
            xbound = np.stack([np.zeros(cap.size), np.minimum(cap, 1e12)], axis=1)  # toppra needs finite bounds
            return None, None, None, None, None, None, xbound

    return ToolSpeedConstraint()
