"""Numbers that quantify a motion: peaks of sampled profiles, path length, straightness, waypoint misses.

The peaks themselves (:class:`Peak`, :func:`abs_peaks`, and the exact ones of a
trajectory) live in :mod:`armtraj.limits.peaks`; they are named here too.

These work on sampled curves or trajectories in either space: task-space
points in m, or joint vectors (rad for revolute joints, m for prismatic
ones). They put numbers on what the paper only states (Secs. V-VI).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from . import _validate
from .limits.peaks import Peak, abs_peaks, joint_jumps
from .interfaces import TrajectoryLike
from .trajectory import Trajectory

__all__ = [
    "Peak",
    "abs_peaks",
    "path_length",
    "chord_deviation",
    "max_step",
    "waypoint_miss",
    "waypoint_chord_deviation",
    "acceleration_jumps",
    "oscillation",
]


def _sampled_curve(points, name="points"):
    p = _validate.as_vectors(points, name, width=None)
    if p.ndim != 2 or p.shape[0] < 2:
        raise ValueError(f"{name} must have shape (N, d) with N >= 2 samples, got shape {p.shape}")
    return p


def _require_trajectory(traj) -> None:
    """``traj`` must be a motion in time whose ``evaluate`` gives coordinates (an :class:`armtraj.TrajectoryLike`)."""
    if not (isinstance(traj, TrajectoryLike) and traj.evaluates_coordinates):
        raise ValueError(f"traj must be an armtraj Trajectory or another TrajectoryLike with coordinates "
                         f"(PathTrajectory, TimeOptimal), got {type(traj).__name__}")


def _rescaled(p):
    """``(p / k, k)``: points whose squares neither underflow nor overflow (``k = 1`` in the usual range).

    Distances are norms of sums of squares: points of size 1e-300 (or 1e300) would give
    0 (or inf) without the rescaling, which leaves every result exact up to rounding.
    """
    k = float(np.abs(p).max())
    if k == 0 or 1e-150 < k < 1e150:
        return p, 1.0
    return p / k, k


def path_length(points: npt.ArrayLike) -> float:
    """Length of the polyline through ``points`` ``(N, n_axes)``: sum of ``|p_{k+1} - p_k|``.

    A straight line sampled anywhere gives the distance between its ends.

    Parameters
    ----------
    points : array_like, shape (N, n_axes)
        Sampled curve, ``N >= 2`` (m, or rad for joint vectors).

    Returns
    -------
    float
        Euclidean length of the polyline (units of ``points``).

    Raises
    ------
    ValueError
        If ``points`` is not a finite ``(N, n_axes)`` array with ``N >= 2``.

    Examples
    --------
    >>> path_length([[0.0, 0.0], [3.0, 4.0], [6.0, 8.0]])
    10.0
    """
    p, k = _rescaled(_sampled_curve(points))
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))) * k


def chord_deviation(points: npt.ArrayLike) -> float:
    """Largest distance of ``points`` ``(N, n_axes)`` from the straight segment between the first and last.

    Zero for a straight path; same unit as the points.

    Parameters
    ----------
    points : array_like, shape (N, n_axes)
        Sampled curve, ``N >= 2`` (m, or rad for joint vectors).

    Returns
    -------
    float
        Largest Euclidean distance of a sample from the segment
        ``points[0]``-``points[-1]`` (units of ``points``); if the two ends
        coincide, the largest distance from that point.

    Raises
    ------
    ValueError
        If ``points`` is not a finite ``(N, n_axes)`` array with ``N >= 2``.

    Examples
    --------
    >>> chord_deviation([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    1.0
    """
    p, k = _rescaled(_sampled_curve(points))
    a, b = p[0], p[-1]
    ab = b - a
    denom = float(ab @ ab)
    s = np.zeros(len(p)) if denom == 0 else np.clip((p - a) @ ab / denom, 0.0, 1.0)
    return float(np.max(np.linalg.norm(p - (a + s[:, None] * ab), axis=1))) * k


def max_step(points: npt.ArrayLike) -> float:
    """Largest distance between consecutive samples of ``points`` ``(N, n_axes)``.

    For poses sampled at equal time steps this is the largest distance moved
    in one step: the sparsest place of a stick model (paper Sec. V-C).

    Parameters
    ----------
    points : array_like, shape (N, n_axes)
        Sampled curve, ``N >= 2`` (m, or rad for joint vectors).

    Returns
    -------
    float
        ``max_k |p_{k+1} - p_k|`` (units of ``points``).

    Raises
    ------
    ValueError
        If ``points`` is not a finite ``(N, n_axes)`` array with ``N >= 2``.

    Examples
    --------
    >>> max_step([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]])
    2.0
    """
    p, k = _rescaled(_sampled_curve(points))
    return float(np.max(np.linalg.norm(np.diff(p, axis=0), axis=1))) * k


# --- trajectories through path points (what paper Sec. VI-C infers) -------------------------


def waypoint_miss(traj: TrajectoryLike, times: npt.ArrayLike, points: npt.ArrayLike) -> np.ndarray:
    """``traj(times) - points``, ``(m, n_axes)``: how far the trajectory passes from each path point at its time.

    Parameters
    ----------
    traj : TrajectoryLike
        The trajectory to measure, with ``n_axes`` axes.
    times : array_like, shape (m,)
        Strictly increasing times (s) of the path points, ``m >= 2``.
    points : array_like, shape (m, n_axes) or (m,)
        The path points (m or rad).

    Returns
    -------
    numpy.ndarray, shape (m, n_axes)
        Signed miss ``traj(times[k]) - points[k]`` per point and axis
        (units of ``points``).

    Raises
    ------
    ValueError
        If ``times`` do not strictly increase, ``points`` is not one row per
        time, or the number of axes differs from the trajectory's.

    Examples
    --------
    An LSPB blend misses its via point by ``dv |dv| / (8 amax)``, ``dv``
    the change of the linear velocity there (Craig Sec. 7.3):

    >>> import armtraj
    >>> traj = armtraj.lspb_via([0, 1, 2], [[0.0], [1.0], [0.0]], 10.0)
    >>> miss = waypoint_miss(traj, [0, 1, 2], [[0.0], [1.0], [0.0]])
    >>> dv = float(np.diff(traj.info["velocities"][:, 0])[0])
    >>> miss.shape, bool(np.isclose(miss[1, 0], dv * abs(dv) / (8 * 10.0)))
    ((3, 1), True)
    """
    _require_trajectory(traj)
    times, pts = _validate.times_and_points(times, points)
    if traj.n_axes != pts.shape[1]:
        raise ValueError(f"points have {pts.shape[1]} axes but the trajectory has {traj.n_axes}")
    return traj(times) - pts


def waypoint_chord_deviation(
    traj: TrajectoryLike,
    times: npt.ArrayLike,
    points: npt.ArrayLike,
    n: int = 201,
    linear_only: bool = False,
    transform: Callable[[np.ndarray], npt.ArrayLike] | None = None,
) -> np.ndarray:
    """Largest distance of the path from the chord between consecutive path points, per interval ``(m-1,)``.

    For each interval ``[times[k], times[k+1]]``, ``n`` samples of the
    trajectory are compared with the straight segment from ``points[k]`` to
    ``points[k+1]`` (Euclidean distance to the segment, units of the points).
    ``transform`` (e.g. ``robot.fk``) maps the samples ``(N, n_axes)`` first,
    so a joint-space plan can be measured in task space against task-space
    ``points``. With ``linear_only`` only the samples on segments where every
    axis is linear (no blend in progress) count; an interval without such a
    sample gives NaN (documented, not an error: it has no linear part to measure).

    Parameters
    ----------
    traj : TrajectoryLike
        The trajectory to measure (a :class:`Trajectory` when ``linear_only``).
    times : array_like, shape (m,)
        Strictly increasing times (s) of the path points, ``m >= 2``.
    points : array_like, shape (m, n_axes) or (m,)
        The path points (m or rad), in the space ``transform`` maps to.
    n : int
        Samples per interval, including both ends.
    linear_only : bool
        Count only samples on segments where every axis is linear.
    transform : callable, optional
        ``(N, n_axes) -> (N, d)`` applied to the samples before measuring
        (e.g. ``robot.fk``: rad -> m); ``None`` measures the samples as they are.

    Returns
    -------
    numpy.ndarray, shape (m - 1,)
        Per interval, the largest Euclidean distance of a sample from the
        chord (units of ``points``); NaN where ``linear_only`` leaves no sample.

    Raises
    ------
    ValueError
        If ``times`` do not strictly increase, ``points`` is not one row per
        time, ``transform`` is not callable, or (without ``transform``) the
        number of axes differs from the trajectory's.

    Examples
    --------
    A straight line has no deviation from its chord:

    >>> import armtraj
    >>> traj = armtraj.spline_through([0, 1], [[0.0, 0.0], [1.0, 2.0]])
    >>> np.round(waypoint_chord_deviation(traj, [0, 1], [[0.0, 0.0], [1.0, 2.0]]), 12).tolist()
    [0.0]
    """
    _require_trajectory(traj)
    times, pts = _validate.times_and_points(times, points)
    n = _validate.integer(n, "n", 2)
    if linear_only and not isinstance(traj, Trajectory):
        raise ValueError(f"linear_only=True needs a Trajectory (its segments tell where it is linear), got {type(traj).__name__}")
    if transform is None and traj.n_axes != pts.shape[1]:
        raise ValueError(f"points have {pts.shape[1]} axes but the trajectory has {traj.n_axes}")
    if transform is not None and not callable(transform):
        raise ValueError(f"transform must be callable (samples -> points), got {type(transform).__name__}")
    out = np.zeros(times.size - 1)
    for k in range(times.size - 1):
        t = np.linspace(times[k], times[k + 1], n)
        if linear_only:
            lin = [s for s in traj.segments if np.all(s.coeffs[:, :-2] == 0)]
            keep = np.zeros(t.size, bool)
            for s in lin:
                keep |= (t >= s.t_start) & (t <= s.t_end)
            t = t[keep]
            if t.size == 0:
                out[k] = np.nan
                continue
        x = traj(t) if transform is None else _validate.array(transform(traj(t)), "transform(samples)")
        if x.shape != (t.size, pts.shape[1]):
            raise ValueError(f"transform must map samples to points of {pts.shape[1]} axes (as points), got shape {x.shape}")
        both, scale = _rescaled(np.concatenate([pts[k : k + 2], x]))  # no underflow of the squares
        a, b, x = both[0], both[1], both[2:]
        d = b - a
        L2 = float(d @ d)
        u = np.clip((x - a) @ d / L2, 0.0, 1.0) if L2 > 0 else np.zeros(t.size)
        out[k] = float(np.max(np.linalg.norm(x - (a + u[:, None] * d), axis=-1))) * scale
    return out


def acceleration_jumps(traj: Trajectory) -> np.ndarray:
    """``|a(t_k+) - a(t_k-)|`` at every joint between segments, ``(n_segments - 1, n_axes)``.

    Exact, from the segment polynomials at their ends (units/s^2); zero rows
    for a trajectory with continuous acceleration. The two ends (from and to
    rest) are not joints: :func:`armtraj.profile_peaks` counts those too.

    Parameters
    ----------
    traj : Trajectory
        A piecewise polynomial trajectory.

    Returns
    -------
    numpy.ndarray, shape (n_segments - 1, n_axes)
        Magnitude of the acceleration jump at each interior breakpoint, per
        axis (units/s^2).

    Raises
    ------
    ValueError
        If ``traj`` is not an armtraj :class:`Trajectory`.

    Examples
    --------
    Each blend of an LSPB starts and ends with a jump of ``amax`` (from or to
    a linear part):

    >>> import armtraj
    >>> acceleration_jumps(armtraj.lspb_via([0, 1, 2], [[0.0], [1.0], [0.0]], 10.0))[:, 0].tolist()
    [10.0, 10.0, 10.0, 10.0]
    """
    if not isinstance(traj, Trajectory):
        raise ValueError(f"traj must be an armtraj Trajectory, got {type(traj).__name__}")
    return joint_jumps(traj, 2)


#: Velocity samples within this fraction of the axis' peak count as zero in :func:`oscillation`'s sign changes: an
#: ill-conditioned solve (the 8-waypoint polynomial of experiment2, condition number 6.4e8) ends at rest to 1e-10 of
#: its peak on this machine and 1.3e-9 with OpenBLAS's Nehalem kernels; 1e-9 counted that noise as a reversal there.
SIGN_RTOL = 1e-6


def oscillation(
    traj: TrajectoryLike, times: npt.ArrayLike, points: npt.ArrayLike, n: int = 4001
) -> dict[str, np.ndarray]:
    """Measures of oscillation and peak rates of a trajectory through path points, sampled at ``n`` times.

    Parameters
    ----------
    traj : TrajectoryLike
        The trajectory through the path points, with ``n_axes`` axes.
    times : array_like, shape (m,)
        Strictly increasing times (s) of the path points, ``m >= 2``; the
        samples span ``times[0]`` to ``times[-1]``.
    points : array_like, shape (m, n_axes) or (m,)
        The path points (m or rad).
    n : int
        Number of equally spaced samples from ``times[0]`` to ``times[-1]``.

    Returns
    -------
    dict of str to numpy.ndarray
        Per-axis arrays, each of shape ``(n_axes,)``:

        - ``"sign_changes"`` (int): number of sign changes of the velocity
          (samples with ``|v| <= SIGN_RTOL`` (1e-6) of the peak are skipped:
          the rounding of a rest end, not a reversal);
        - ``"reversals"`` (int): the number of direction reversals in the
          point sequence itself, the fewest sign changes any path through the
          points needs;
        - ``"overshoot"``: how far the path leaves the range ``[min, max]`` of
          the points (units of the points, 0 if it stays inside);
        - ``"peak_velocity"``, ``"peak_acceleration"``: ``max |v|`` (units/s),
          ``max |a|`` (units/s^2) over the samples.

    Raises
    ------
    ValueError
        If ``times`` do not strictly increase or ``points`` is not one row
        per time.

    Examples
    --------
    A rest-to-rest move never reverses and stays inside its end points:

    >>> import armtraj
    >>> o = oscillation(armtraj.spline_through([0, 1], [[0.0], [1.0]]), [0, 1], [[0.0], [1.0]])
    >>> o["sign_changes"].tolist(), o["reversals"].tolist(), o["overshoot"].tolist()
    ([0], [0], [0.0])
    """
    _require_trajectory(traj)
    times, pts = _validate.times_and_points(times, points)
    n = _validate.integer(n, "n", 2)
    if traj.n_axes != pts.shape[1]:
        raise ValueError(f"points have {pts.shape[1]} axes but the trajectory has {traj.n_axes}")
    t = np.linspace(times[0], times[-1], n)
    p, v, a = traj.evaluate(t)
    peak_v = np.max(np.abs(v), axis=0)
    changes = np.zeros(pts.shape[1], int)
    reversals = np.zeros(pts.shape[1], int)
    for i in range(pts.shape[1]):
        sv = np.sign(v[np.abs(v[:, i]) > SIGN_RTOL * max(peak_v[i], 1e-300), i])
        changes[i] = int(np.count_nonzero(sv[1:] != sv[:-1]))
        sd = np.sign(np.diff(pts[:, i]))
        sd = sd[sd != 0]
        reversals[i] = int(np.count_nonzero(sd[1:] != sd[:-1]))
    over = np.maximum(p.max(axis=0) - pts.max(axis=0), pts.min(axis=0) - p.min(axis=0))
    return {
        "sign_changes": changes,
        "reversals": reversals,
        "overshoot": np.maximum(over, 0.0),
        "peak_velocity": peak_v,
        "peak_acceleration": np.max(np.abs(a), axis=0),
    }
