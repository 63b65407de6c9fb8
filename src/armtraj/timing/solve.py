"""The entry point, :func:`time_optimal`: the grid chosen or given, the problem built and solved."""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..limits import Limits
from ..robot import Robot
from .dynamic import check_dynamic
from .grid import GRID_MAX, GRID_RTOL, GRID_START, distinct, halved, knot_grid, on_grid, snapped
from .inputs import grid_size, path_speed
from .knots import path_knots
from .path_limits import check_on_limit, in_time, position_message, position_report, resolve_limits, still_axes
from .path_geometry import check_path
from .problem import build_problem
from .refine import solve_and_tighten
from .result import TimeOptimal, make_result
from .scale import in_caller_units, time_unit
from .rows import SAFETY


def _timed_on_grid(path, grid, vmax, amax, x0, xf, info=None, knots=None, P=None, dyn=None):
    """:func:`time_optimal` on a given grid (uniform, unless ``knots`` are given: they are then the path's)."""
    P = build_problem(path, grid, vmax, amax, knots, dyn) if P is None else P
    split = _between_stops(P, x0, xf)
    if split is not None:  # an interval whose ends both must be at rest: a grid point in it
        grid = split
        P = build_problem(path, grid, vmax, amax, P.knots if knots is None else knots, dyn)
    for rests in range(REST_ROUNDS + 1):
        x, u, lo, hi, cap, rounds, peak, added = solve_and_tighten(P, x0, xf)
        sel = _rest_to_rest(x, hi)
        if sel is None or rests == REST_ROUNDS:
            break
        grid = _divided(grid, sel, DIP_SPLIT)
        P = build_problem(path, grid, vmax, amax, P.knots if knots is None else knots, dyn)
    out = {"rounds": rounds, "peak_ratio": peak, "n_grid": int(grid.size), "prior_points": added,
           "rests_refined": rests,
           "knots_found": 0 if P.knots is None else int(P.knots.size),
           "tightened": int(np.sum(np.any([tau < 1 - SAFETY for _, tau, _ in P.kinds()], axis=0)))}
    if dyn is not None:
        out.update(_binding(P))
    out.update(info or {})
    return make_result(path, grid, x, u, lo, hi, cap, vmax, amax, "time_optimal", out, dyn), P


def _between_stops(P, x0, xf):
    """The grid with the midpoint of every interval whose two ends are both stops added (cusps of the path, where
    ``q'`` jumps and the motion must be at rest, or an end with ``sd0`` / ``sdf`` zero), or None if there is none.

    With one constant ``s''`` per interval, an interval from rest to rest cannot move at all (two cusps of a
    blended path within one grid spacing, or a cusp next to the path's end, both snapped onto grid points):
    with a grid point between them it accelerates, then brakes."""
    stop = P.xv == 0.0
    stop[0] |= x0 == 0.0
    stop[-1] |= xf == 0.0
    both = (stop[:-1] & stop[1:]).nonzero()[0]
    if not both.size:
        return None
    return distinct(np.sort(np.concatenate([P.grid, 0.5 * (P.grid[both] + P.grid[both + 1])])))


#: Solves at most of :func:`_timed_on_grid` with the intervals around a rest-to-rest interval divided (:func:`_rest_to_rest`).
REST_ROUNDS = 4

#: ... and a grid point whose ``x`` is at most this fraction of the largest controllable one there is at rest for it
#: (a speed 1e-6 of the one allowed at both ends of an interval all but stalls the motion).
REST_RTOL = 1e-12


def _rest_to_rest(x, hi):
    """The intervals to divide (bools ``(N - 1,)``) around every interval the solve leaves from rest to rest (or
    within ``REST_RTOL`` of it) where a speed was controllable at one of its ends (``hi > 0``), or None if there is
    none.

    Such an interval takes infinite time (one constant ``s''`` from rest stays at rest). It arises beside a stop
    (a cusp, or the path's end at ``sdf = 0``) after a tightly curved blend that fills about one grid interval:
    there the acceleration rows' bounds on the next speed fall with the interval's start speed (``1 - 2 Delta
    beta < 0``), so the largest controllable speed before the blend is the one from which only rest is reachable
    after it, and the greedy forward pass takes it (3 % of random circular blends at 100 to 1000 uniform grid
    points). Divided into ``DIP_SPLIT``, the blend's intervals are short enough (``2 Delta beta`` four times
    smaller) for the rows to allow a speed there; the intervals within ``DIP_REACH`` of the stop are divided."""
    # at rest, or so near it that the interval all but stalls (x = 3e-24 took 3.3e8 s)
    still = (x == 0.0) | ((x <= REST_RTOL * hi) & np.isfinite(hi))
    rest = still[:-1] & still[1:] & ((hi[:-1] > 0.0) | (hi[1:] > 0.0))
    if not rest.any():
        return None
    sel = np.zeros(rest.size, dtype=bool)
    j = rest.nonzero()[0]
    for k in range(-DIP_REACH, DIP_REACH):
        sel[np.clip(j + k, 0, rest.size - 1)] = True
    return sel


#: A limit kind binds in a grid interval where its largest ratio there is at least ``1 - BINDING_RTOL``.
BINDING_RTOL = 1e-3


def _binding(P):
    """``info["binding"]`` (the limit kind binding in each grid interval) and ``info["peak_ratios"]``."""
    pk = P.cache["peaks"]
    names = [name for name, _, _ in P.kinds()]
    best = np.argmax(pk, axis=0)
    label = np.array(names + ["none"])[np.where(pk.max(axis=0) >= 1 - BINDING_RTOL, best, len(names))]
    return {"binding": label, "peak_ratios": dict(zip(names, pk))}


#: A local minimum of the path speed at an inner grid point below this fraction of the speed feasible there and at
#: its neighbours, and of the speeds at its neighbours, is a dip (:func:`_dips`) ...
DIP_RATIO = 0.8


#: ... the intervals within ``DIP_REACH`` of it are divided into ``DIP_SPLIT`` ...
DIP_REACH = 2
DIP_SPLIT = 4


#: ... at most this many times per solve.
DIP_ROUNDS = 3


#: The automatic grid aims at an estimated error this many times below ``grid_rtol`` (the halvings' ratio is below
#: 2 before the asymptotic regime: the error of the finer grid a little above the difference).
GRID_MARGIN = 1.5


#: ... and accepts an estimate this many times below it.
GRID_ACCEPT = 1.2


#: Refinements of the automatic grid at most after its first halving.
GRID_ROUNDS = 3


def _dips(timed, P):
    """Inner grid points where the path speed has a local minimum below ``DIP_RATIO`` of the speed feasible there
    and at both neighbours and of the neighbours' speeds, not at a cusp: ``(k,)`` indices.

    The time-optimal speed has its local minima on the velocity limit curve (the acceleration limits can hold no
    more there); on a grid, one constant ``s''`` per interval can do worse: braking into a tightly curved blend
    whose first interval's rows fall with its start speed (``1 - 2 Delta beta < 0``) the passes leave the speed
    near zero at one grid point, which a finer grid there removes (a 1 % longer duration on coarse blend grids,
    non-monotone in the grid: the two-grid estimate cannot see it)."""
    sd, f = np.sqrt(timed.x), timed.feasible
    i = np.arange(1, sd.size - 1)
    low = (sd[i] <= sd[i - 1]) & (sd[i] <= sd[i + 1]) & (P.xv[i] > 0)
    low &= sd[i] < DIP_RATIO * np.minimum(np.minimum(f[i - 1], f[i]), f[i + 1])
    low &= sd[i] < DIP_RATIO * np.minimum(sd[i - 1], sd[i + 1])  # a sharp one (not a slow stretch off the limits)
    return i[low]


def _divided(grid, sel, k):
    """``grid`` with the intervals ``sel`` (bools ``(N - 1,)``) each divided into ``k`` equal ones."""
    frac = np.arange(1, k) / k
    inner = (grid[:-1, None] + frac[None, :] * np.diff(grid)[:, None])[sel].ravel()
    return distinct(np.sort(np.concatenate([grid, inner])))


def _timed_without_dips(path, grid, vmax, amax, x0, xf, knots, dyn):
    """:func:`_timed_on_grid`, the grid divided around every dip (:func:`_dips`) and solved again until none is left
    (``DIP_ROUNDS`` at most); returns the result, its grid and the dips refined."""
    refined = 0
    for rounds in range(DIP_ROUNDS + 1):
        timed, P = _timed_on_grid(path, grid, vmax, amax, x0, xf, knots=knots, dyn=dyn)
        grid = timed.grid
        dips = _dips(timed, P)
        if not dips.size or rounds == DIP_ROUNDS or grid.size >= GRID_MAX:
            break
        sel = np.zeros(grid.size - 1, dtype=bool)
        for k in range(-DIP_REACH, DIP_REACH):
            sel[np.clip(dips + k, 0, grid.size - 2)] = True
        grid = _divided(grid, sel, DIP_SPLIT)
        refined += int(dips.size)
    return timed, grid, refined


#: The interval before every cusp of the automatic grid is divided geometrically towards it this many times
#: (:func:`_graded`).
CUSP_GRADING = 12


def _graded(timed):
    """The grid of ``timed`` with the interval before each cusp (an inner grid point where no speed is feasible)
    divided geometrically towards it (``CUSP_GRADING`` points at ``h / 2, h / 4, ...`` from it), or None if it has
    no cusp.

    The last interval before a cusp brakes to rest with one constant ``s''``. While the cusp's grid point lay
    16 ulps beyond the knot, that ``s''`` had to hold the limits with the next piece's ``q'`` too: its time, of
    order ``sqrt(h)``, was longer than the ideal braking's by a multiple of it, and the duration converged as
    ``h ** 0.5`` there (halvings' ratios of 1.37 measured on a blended path). The knot is now the grid point
    itself (:func:`armtraj.timing.grid.on_grid`); graded, that interval is ``h / 2 ** CUSP_GRADING`` long on
    every grid all the same (``bench_timing.py --grid`` measured with it)."""
    g = timed.grid
    cusp = (timed.feasible[1:-1] == 0.0).nonzero()[0] + 1
    if not cusp.size:
        return None
    h = g[cusp] - g[cusp - 1]
    pts = g[cusp, None] - h[:, None] * 0.5 ** np.arange(1, CUSP_GRADING + 1)[None, :]
    return np.unique(np.concatenate([g, pts.ravel()]))


def _auto_grid(path, s0, sf, vmax, amax, x0, xf, rtol, dyn=None):
    """The automatic grid: the path's knots among the grid points, refined until the duration's estimated
    distance from the grid-converged one is below ``rtol``.

    TOPP-RA's discretisation error is first order in the grid spacing (a constant ``s''`` per interval
    must hold the limits over the whole interval): with ``T(h) = T* + c h``, the solutions on a grid
    and on the same grid halved differ by ``T(h) - T(h / 2) = c h / 2``, the error of the finer one.
    When that exceeds ``rtol / GRID_MARGIN``, every interval is divided by the factor ``k`` the model asks
    for (at most ``GRID_MAX`` points) and the problem solved again; the error of that solution is then
    estimated from the last two, ``|T(h / 2) - T(h / 2k)| / (k - 1)``, and the grid refined again while it
    exceeds ``rtol / GRID_MARGIN`` (``GRID_ROUNDS`` at most): an estimate from the solutions themselves, not
    from the model's prediction. ``info["grid_error"]`` is the last estimate (above ``rtol`` only where
    ``GRID_MAX`` points or the rounds ran out).

    Every solve first removes its dips (:func:`_dips`: a near stop that one constant ``s''`` per interval
    leaves where a long interval brakes into a tightly curved blend, refined locally), which would make the
    duration non-monotone in the grid. Drake's ``Toppra::CalcGridPoints`` likewise puts the path's breakpoints on
    the grid and refines it.
    """
    knots = path_knots(path, s0, sf)
    if knots is None:  # knots the path does not name: look for them on a uniform probe grid
        probe = np.linspace(s0, sf, GRID_START)
        probe[-1] = sf
        P = build_problem(path, probe, vmax, amax)  # the knots only: no dynamics needed
        knots = P.knots if P.knots is not None else np.zeros(0)
    coarse, grid, dips = _timed_without_dips(path, knot_grid(s0, sf, knots, GRID_START), vmax, amax, x0, xf, knots,
                                             dyn)
    graded = _graded(coarse)
    if graded is not None:  # cusps: the intervals before them graded on every grid from here
        coarse, grid, more = _timed_without_dips(path, graded, vmax, amax, x0, xf, knots, dyn)
        dips += more
    fine, grid, more = _timed_without_dips(path, halved(grid), vmax, amax, x0, xf, knots, dyn)
    dips += more
    err, solves = abs(coarse.tf - fine.tf) / fine.tf, 2  # the error of the finer: c h / 2
    for _ in range(GRID_ROUNDS):
        if err * GRID_ACCEPT <= rtol or grid.size >= GRID_MAX:
            break
        k = min(math.ceil(GRID_MARGIN * err / rtol), max(1, (GRID_MAX - 1) // (grid.size - 1)))
        if k < 2:
            break
        prev = fine
        fine, grid, more = _timed_without_dips(path, _divided(grid, np.ones(grid.size - 1, dtype=bool), k), vmax,
                                               amax, x0, xf, knots, dyn)
        dips, solves = dips + more, solves + 1
        err = abs(prev.tf - fine.tf) / fine.tf / (k - 1)
    fine.info.update({"grid": "auto", "grid_error": err, "grid_rtol": rtol, "grid_solves": solves,
                      "knots_on_grid": int(knots.size), "dips_refined": dips})
    return fine


def time_optimal(path: Any, vmax: npt.ArrayLike | None = None, amax: npt.ArrayLike | None = None,
                 n_grid: int | None = None, sd0: float = 0.0, sdf: float = 0.0, grid_rtol: float = GRID_RTOL, *,
                 limits: Limits | None = None, on_limit: Literal["raise", "report"] = "raise",
                 jmax: npt.ArrayLike | None = None, robot: Robot | None = None, effort: npt.ArrayLike | None = None,
                 tool_speed: tuple[float | None, float | None] | None = None) -> "TimeOptimal | JerkLimited":  # noqa: F821
    """The fastest traversal of a path under joint velocity and acceleration limits (TOPP-RA), and torque, tool-speed
    or jerk limits if given.

    Pham and Pham, IEEE T-RO 2018: controllable sets by a backward pass, then a
    forward pass (greedy, with a one-interval look-ahead where greedy is not
    optimal), on a grid over the path's parameter range; the 2-variable LPs in
    closed form (see the module docstring). The limits hold at every time, between
    grid points too: the true peaks between constraint points are found on the path
    and the limits tightened where they exceed (module docstring).

    Parameters
    ----------
    path : Trajectory, PathTrajectory, JointPath, scipy spline or toppra-style path
        The joint-space path ``q(s)``: any object with ``evaluate(s) -> (q,
        q', q'')`` ``(len(s), n)``, ``t0``, ``tf`` and ``n_axes`` (an
        :class:`armtraj.Trajectory`'s time axis is read as ``s``); a scipy
        piecewise polynomial (``CubicSpline``, ``CubicHermiteSpline``: ``pp(s,
        nu)``, knots ``pp.x``); or a toppra-style path (``path(s, order)``,
        ``dof``, ``path_interval``). For a task-space path use :func:`joint_path`.
        Knots (where ``q''`` may jump) are read from ``breakpoints`` or found.
    vmax, amax : float or array_like, shape (n,), optional
        Joint velocity (units per s) and acceleration (units per s^2) limits, > 0; where
        None, taken from ``limits`` (both must be known one way or the other). 0 on a
        joint the path holds still (its positions all equal: exactly for a piecewise
        polynomial path, else on dense samples) is no limit on it (``timed.vmax``,
        ``timed.amax`` hold the largest float there); 0 on a joint that moves is refused.
    n_grid : int or None
        Number of points of a uniform grid, from 2 to ``MAX_GRID`` = 1e6 (:mod:`armtraj.timing.inputs`;
        more is refused: the automatic grid needs at most ``GRID_MAX``) (the path's knots are put on it: the
        point within 0.3 spacings of a knot moved there, or the knot added; ``info["n_grid"]`` counts them all);
        None (the default): a grid with
        the path's knots on it, refined until the duration is estimated within
        ``grid_rtol`` of the grid-converged one (two to five grids, the last of up to
        ``GRID_MAX`` points, each solved again where it dips; ``info["grid_error"]`` is the estimate,
        ``info["dips_refined"]`` counts the dips).
    sd0, sdf : float
        Path speed ``s'`` at the start and end (units of ``s`` per s), >= 0.
    grid_rtol : float
        Relative accuracy of the automatic grid, > 0 (used with ``n_grid=None``).
    limits : Limits, optional
        A robot's limits (``robot.limits``, :class:`armtraj.Limits`): its ``vmax``
        and ``amax`` where the explicit ones are None, and its position range
        ``[q_min, q_max]``, which the path must keep (checked on the path itself,
        exactly for a piecewise polynomial path, on 4097 samples otherwise).
    on_limit : {"raise", "report"}
        A path that leaves ``[q_min, q_max]``: ``"raise"`` refuses it (saying which
        joint, where along the path and by how much); ``"report"`` times it anyway
        (it needs ``limits``, or a robot that carries them, to report against).
        Either way a checked result carries the :class:`armtraj.LimitReport` of its
        positions (in time) in ``info["limit_report"]``.
    jmax : float or array_like (n,), optional
        Joint jerk limits (units/s^3): given, the motion is the jerk-limited one of
        :func:`armtraj.timing.jerk.time_optimal_jerk` (from rest to rest, every
        joint's velocity, acceleration and jerk within their limits everywhere; it
        approaches the jerk-unlimited duration as ``jmax`` grows; a path whose
        ``q''`` jumps is refused). ``limits.jmax`` is not used unless passed here
        (``jmax=robot.limits.jmax``). Not combinable with ``effort`` or ``tool_speed``.
    robot : Robot, optional
        The arm whose joints the path moves; needed by ``effort`` and ``tool_speed``.
        Without ``limits=`` its :attr:`~armtraj.Robot.limits` serve as ``limits``
        (its ``vmax`` and ``amax`` where not given, and its position range, which the
        path must keep).
    effort : float or array_like (n,), optional
        Joint torque limits ``|tau_j| <= effort_j`` (N m for a revolute joint, N for a
        prismatic one), > 0 (``inf``: no limit on that joint), with ``tau = M(q) qdd + C(q, qd) qd + g(q)`` of
        ``robot``'s dynamics (it needs link inertials): along the path
        ``tau = M q' s'' + (M q'' + C(q, q') q') s'^2 + g(q)``, affine in ``(s'', s'^2)``
        with the gravity load as an offset (:mod:`armtraj.timing.dynamic`). Explicit only:
        ``limits.effort`` is not used unless passed here (``effort=robot.limits.effort``).
        A path along which the gravity load alone reaches ``effort`` is refused.
    tool_speed : (v_max, w_max), optional
        The tool's translational speed ``|J_v(q) qd|`` (m/s) and angular speed
        ``|J_w(q) qd|`` (rad/s) limits of ``robot``'s geometric Jacobian (base frame,
        tool point), each > 0 or None (no limit); first-order caps on ``s'^2``, like
        the joint velocity limits.

        Torques and tool speeds hold as the joint limits do, at every time, between
        grid points too (the check after each solve reads them with the joint rates:
        every ratio to its limit at most ``1 - SAFETY / 2`` at every sample, climbed
        peak and parabola's peak; the tests find no excess above 1e-9 on 20001 samples in
        time). :func:`armtraj.timing.dynamic.torques` and
        :func:`~armtraj.timing.dynamic.tool_speeds` read them along the result.

    Returns
    -------
    TimeOptimal, JerkLimited or JerkJoined
        ``tf`` is the duration (s): the minimum on the grid, within ``grid_rtol``
        of the grid-converged one on the automatic grid; ``timed(t)``, ``timed.evaluate(t)``,
        ``timed.s(t)`` evaluate it; ``timed.info`` says how it was found
        (:class:`TimeOptimal`). With ``effort`` or ``tool_speed`` also
        ``info["binding"]`` ``(N - 1,)``: per grid interval the limit kind with the
        largest ratio to its limit there, if at least ``1 - BINDING_RTOL`` (0.1 %):
        ``"velocity"``, ``"acceleration"``, ``"torque"``, ``"tool"`` (translational or
        angular tool speed), else ``"none"`` (between limits); and
        ``info["peak_ratios"]``, a dict from those kinds to the largest ratio per
        interval ``(N - 1,)``. With ``jmax``: a
        :class:`armtraj.timing.jerk.JerkLimited`, or on a path with cusps (where ``q'`` jumps: the motion
        stops there) a :class:`armtraj.timing.jerk_cusps.JerkJoined` of its pieces, the same interface.

    Raises
    ------
    ValueError
        Bad inputs (naming the argument); an infeasible problem (``sd0`` that
        cannot be brought to ``sdf``, ``sdf`` beyond the velocity limits, a path
        through a singularity), saying where along the path (``s`` and grid
        index).

    Examples
    --------
    A straight line of length 1 at ``vmax = 0.5``, ``amax = 1``: the
    minimum-time trapezoid takes ``1 / 0.5 + 0.5 / 1 = 2.5`` s; with the switch
    points ``s = 0.125`` and ``0.875`` on the grid the discrete optimum is exact.

    >>> from armtraj.timing import straight_path
    >>> timed = time_optimal(straight_path([0.0], [1.0]), vmax=0.5, amax=1.0, n_grid=9)
    >>> round(timed.tf, 6)
    2.5
    >>> s, sd, sdd = timed.s(1.25)
    >>> round(s, 6), round(sd, 6), sdd
    (0.5, 0.5, 0.0)

    A tool-speed limit needs the robot: the Puma 560 along a joint line, its tool held to 0.1 m/s
    (the limit then binds in every grid interval):

    >>> import armtraj
    >>> puma = armtraj.models.puma560()
    >>> line = straight_path([0, 0.3, -0.5, 0, 0.4, 0], [0.5, 0.6, -0.2, 0.3, 0.1, 0.5])
    >>> held = time_optimal(line, vmax=1.0, amax=2.0, n_grid=50, robot=puma, tool_speed=(0.1, None))
    >>> held.tf > time_optimal(line, vmax=1.0, amax=2.0, n_grid=50).tf, sorted(set(held.info["binding"].tolist()))
    (True, ['tool'])
    """
    if limits is None and isinstance(getattr(robot, "limits", None), Limits):  # the robot's own limits
        limits = robot.limits
    x0, xf = path_speed(sd0, "sd0") ** 2, path_speed(sdf, "sdf") ** 2
    grid_rtol = _validate.positive(grid_rtol, "grid_rtol")  # checked with any n_grid: a wrong one is no default
    if jmax is not None:  # imported here: the jerk-limited timing starts from this function's result
        from .jerk import time_optimal_jerk

        if effort is not None or tool_speed is not None:
            raise ValueError("effort and tool_speed are not supported with jmax (jerk-limited timing holds the joint "
                             "velocity, acceleration and jerk limits only): leave them None, or drop jmax")

        _validate.ndim(jmax, "jmax")  # a ragged jmax named here (time_optimal_jerk checks the rest)
        if x0 != 0.0 or xf != 0.0:
            raise ValueError(f"with jmax the motion starts and ends at rest: leave sd0 and sdf at 0 (got {sd0}, {sdf})")
        return time_optimal_jerk(path, vmax, amax, jmax, n_grid=n_grid, grid_rtol=grid_rtol, limits=limits,
                                 on_limit=on_limit)
    path, s0, sf, n = check_path(path)
    dyn = check_dynamic(robot, effort, tool_speed, n)
    vmax, amax, bounds = resolve_limits(limits, vmax, amax, n, still=lambda: still_axes(path, s0, sf))
    on_limit = check_on_limit(on_limit, limits)
    if n_grid is not None:
        n_grid = grid_size(n_grid)
    report = None if bounds is None else position_report(path, s0, sf, bounds)
    if report is not None and not report.ok and on_limit == "raise":
        raise ValueError(position_message(report))
    # a problem far from the scale of 1 (a line of length 1e-300, vmax = 1e300) solved in its own time unit T
    # (a power of 2, exact); torque limits hold a gravity load that does not scale with time: solved as given
    T, vs, as_, xs0, xsf = (1.0, vmax, amax, x0, xf) if dyn is not None else time_unit(path, s0, sf, vmax, amax, x0, xf)
    # a limit far beyond what the path can reach (vmax = 1e300 where amax binds) gives caps of s'^2 that overflow
    # to inf: no cap, as the passes read it; the result is checked against the limits whatever they are
    with np.errstate(over="ignore"):
        if n_grid is None:
            timed = _auto_grid(path, s0, sf, vs, as_, xs0, xsf, grid_rtol, dyn)
        else:
            timed = _uniform_grid(path, s0, sf, n_grid, vs, as_, xs0, xsf, dyn)
    timed = in_caller_units(timed, T, vmax, amax)
    if report is not None:
        timed.info["limit_report"] = in_time(report, timed.time_at)
    return timed


def _uniform_grid(path, s0, sf, N, vmax, amax, x0, xf, dyn=None):
    """:func:`time_optimal` on ``N`` equally spaced grid points with the path's knots put on them (:func:`snapped`)."""
    grid = np.linspace(s0, sf, N)
    grid[-1] = sf
    knots, P, found = path_knots(path, s0, sf), None, 0
    if knots is None:  # knots the path does not name: look for them on the uniform grid
        P = build_problem(path, grid, vmax, amax, dyn=dyn)
        knots = P.knots if P.knots is not None else np.zeros(0)
        found = int(knots.size)
    on_knots = snapped(grid, knots)
    moved = on_knots is not grid
    info = {"grid": "uniform, knots on it" if moved else "uniform", "knots_found": found,
            "knots_on_grid": int(on_grid(on_knots, knots)[0].size) if knots.size else 0}
    return _timed_on_grid(path, on_knots, vmax, amax, x0, xf, info, knots, None if moved else P, dyn)[0]
