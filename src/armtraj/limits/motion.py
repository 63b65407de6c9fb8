"""A whole motion checked exactly before a controller gets it: :func:`check_motion`.

Its end states against the given ones, its limits between samples (the exact
extrema of every polynomial piece, :mod:`armtraj.limits.peaks`) and its
continuity at every segment joint, each with a tolerance relative to the
problem's own scale.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..interfaces import TrajectoryLike
from ..trajectory import Trajectory, as_pieces
from .peaks import critical_points, derivative_tables, horner, position_range
from .types import Limits, from_limits, position_bounds

__all__ = ["MotionCheck", "check_motion"]

_QUANTITIES = ("position", "velocity", "acceleration", "jerk")


@dataclass(frozen=True, eq=False)
class MotionCheck:
    """Result of :func:`check_motion`: what a controller would be handed, measured exactly.

    Every measure is exact for the piecewise polynomial (no sampling): the
    extrema of each piece come from the roots of its derivative, the jumps
    from both sides of every segment joint. Relative measures divide by the
    problem's ``scale`` of that quantity.

    Attributes
    ----------
    scale : numpy.ndarray, shape (4,)
        Scale of position, velocity, acceleration and jerk: the largest
        magnitude among the given boundary states, limits and the motion's own
        peaks (units, units/s, units/s^2, units/s^3; at least the smallest
        normal float).
    start_error, end_error : numpy.ndarray, shape (3,)
        Largest ``|p|, |v|, |a|`` difference over the axes between the
        motion's first (last) state and the given ``start`` (``target``);
        NaN where that state was not given.
    jumps : numpy.ndarray, shape (3,)
        Largest jump of position, velocity and acceleration at a segment
        joint (0 for a single segment).
    peaks : numpy.ndarray, shape (3, n_axes)
        Exact peak ``|v|``, ``|a|``, ``|jerk|`` per axis.
    limits : numpy.ndarray, shape (3, n_axes)
        ``vmax``, ``amax``, ``jmax`` per axis; inf where not given.
    failures : tuple of str
        One line per failed check, in the user's terms; empty when all hold.
    """

    scale: np.ndarray
    start_error: np.ndarray
    end_error: np.ndarray
    jumps: np.ndarray
    peaks: np.ndarray
    limits: np.ndarray
    failures: tuple[str, ...]

    @property
    def ok(self) -> bool:
        """True when every check holds."""
        return not self.failures

    @property
    def limit_ratio(self) -> np.ndarray:
        """``peak / limit`` of velocity, acceleration and jerk ``(3,)``, the largest over the axes (0 without a limit)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(np.isfinite(self.limits), self.peaks / self.limits, 0.0)
        return r.max(axis=1)

    def __str__(self) -> str:
        if self.ok:
            return "motion check: end state, limits and continuity all hold"
        return "\n".join([f"motion check: {len(self.failures)} failure(s)"] + [f"  {f}" for f in self.failures])


def _state(value, name: str, n: int) -> list[np.ndarray] | None:
    """A boundary state ``(p, v, a)``: each a number or ``(n_axes,)``; missing entries are not checked."""
    if value is None:
        return None
    if not isinstance(value, (tuple, list)) or not 1 <= len(value) <= 3:
        raise ValueError(f"{name} must be a tuple (p,), (p, v) or (p, v, a) of numbers or ({n},) arrays, got {value!r:.80}")
    return [_validate.vector(x, f"{name}[{k}]", n) for k, x in enumerate(value)]


def check_motion(
    traj: Trajectory,
    start: tuple | None = None,
    target: tuple | None = None,
    vmax: npt.ArrayLike | None = None,
    amax: npt.ArrayLike | None = None,
    jmax: npt.ArrayLike | None = None,
    state_rtol: float = 1e-8,
    limit_rtol: float = 1e-12,
    continuity: int = 3,
    *,
    q_min: npt.ArrayLike | None = None,
    q_max: npt.ArrayLike | None = None,
    limits: Limits | None = None,
) -> MotionCheck:
    """Check a whole motion exactly: its boundary states, its limits everywhere and its continuity.

    What a controller needs from a planned motion, measured on the piecewise
    polynomial itself, not on samples: the first and last states against the
    given ``start`` and ``target``, the peaks of ``|v|``, ``|a|``, ``|jerk|``
    between any two samples (the extrema of each polynomial piece, closed
    form) against the limits, and the jumps of position, velocity and
    acceleration at the segment joints. The tolerances are relative to the
    problem's scale, so a problem scaled in space or stretched in time gives
    the same verdict (Ruckig's own checks use 1e-8 for positions and
    velocities).

    Parameters
    ----------
    traj : Trajectory or TrajectoryLike
        The motion: an armtraj :class:`Trajectory`, or any motion whose
        ``to_ppoly()`` is exact (a time-optimal motion along a polynomial
        path); a fitted one (along an IK path) is refused.
    start, target : tuple, optional
        ``(p,)``, ``(p, v)`` or ``(p, v, a)``, each a number or ``(n_axes,)``
        (units, units/s, units/s^2); ``None`` does not check that end.
    vmax, amax, jmax : float or array_like (n_axes,), optional
        Limits (> 0; ``inf`` allowed) of ``|v|``, ``|a|``, ``|jerk|``.
    state_rtol : float
        Boundary-state and continuity tolerance, relative to the scale of
        each quantity (finite, >= 0).
    limit_rtol : float
        A peak fails when it exceeds ``limit (1 + limit_rtol)`` (finite, >= 0).
    continuity : int
        How many of position, velocity and acceleration must be continuous at
        the joints (0-3): 3 for S-curves and quintics, 2 for LSPB and cubic
        splines (their acceleration jumps).
    q_min, q_max : float or array_like (n_axes,), optional
        Position limits (rad or m), checked on the exact range of every piece
        (a position fails beyond the limit by more than ``limit_rtol`` of the
        position scale).
    limits : Limits, optional
        A robot's limits (``robot.limits``): each of ``vmax``, ``amax``,
        ``jmax``, ``q_min``, ``q_max`` not given separately is taken from it.

    Returns
    -------
    MotionCheck
        The measures and ``failures`` (empty when everything holds).

    Raises
    ------
    ValueError
        If ``traj`` is neither a :class:`Trajectory` nor a motion with exact
        polynomial pieces (a fitted one: check its samples with
        :func:`check_limits` instead), a state or limit has the
        wrong shape or is not finite, a tolerance is negative or not finite,
        or ``continuity`` is not 0-3.

    Examples
    --------
    >>> import armtraj
    >>> traj = armtraj.trapezoid([0.0, 1.0], [1.0, -1.0], vmax=1.0, amax=2.0)
    >>> check = check_motion(traj, start=([0.0, 1.0], 0.0), target=([1.0, -1.0], 0.0), vmax=1.0, amax=2.0,
    ...                      continuity=2)
    >>> check.ok
    True
    >>> check_motion(traj, target=([1.0, -1.0],), vmax=0.5, continuity=2).failures[0]
    'velocity limit exceeded on axis 1: peak 1 against 0.5 (ratio 2)'
    """
    if isinstance(traj, TrajectoryLike) and not isinstance(traj, Trajectory):
        traj, fit_error = as_pieces(traj)  # exact pieces where the motion has them (time-optimal along a spline)
        if fit_error != 0.0:
            raise ValueError(f"traj is not piecewise polynomial in time (its to_ppoly() is a fit, within "
                             f"{fit_error:.2g}), so its limits cannot be checked exactly; check its samples "
                             f"instead: check_limits(traj.at_rate(hz), ...)")
    if not isinstance(traj, Trajectory):
        raise ValueError(f"traj must be an armtraj Trajectory or a motion with exact polynomial pieces "
                         f"(TrajectoryLike), got {type(traj).__name__}")
    n = traj.n_axes
    chosen = from_limits(limits, vmax=vmax, amax=amax, jmax=jmax, q_min=q_min, q_max=q_max)
    bounds = position_bounds(chosen["q_min"], chosen["q_max"], n)
    start, target = _state(start, "start", n), _state(target, "target", n)
    state_rtol = _validate.nonnegative(state_rtol, "state_rtol")
    limit_rtol = _validate.nonnegative(limit_rtol, "limit_rtol")
    continuity = _validate.choice(continuity, "continuity", (0, 1, 2, 3), " (how many of p, v, a must be continuous)")
    rate_limits = np.array([np.full(n, np.inf) if chosen[name] is None
                            else _validate.per_axis(chosen[name], name, n, allow_inf=True)
                            for name in ("vmax", "amax", "jmax")])
    sides, peaks = _sides_and_peaks(traj)
    scale = _scales(peaks, [s for s in (start, target) if s is not None], rate_limits)
    failures = []
    ends = [np.stack([left[0], right[-1]]) for left, right in sides]  # 3 x (2, n): first and last state
    start_error = _boundary_failures(start, [e[0] for e in ends], "start", scale, state_rtol, failures)
    end_error = _boundary_failures(target, [e[1] for e in ends], "end", scale, state_rtol, failures)
    jumps = _jump_failures(traj, sides, continuity, scale, state_rtol, failures)
    for k in range(3):
        with np.errstate(over="ignore"):  # a bound beyond the float range is inf: nothing exceeds it
            over = peaks[k + 1] > rate_limits[k] * (1 + limit_rtol)
            ratios = peaks[k + 1] / rate_limits[k]  # (for the message: a tiny limit's ratio may be inf)
        for axis in np.flatnonzero(over):
            failures.append(
                f"{_QUANTITIES[k + 1]} limit exceeded on axis {axis}: peak {peaks[k + 1][axis]:.6g} against "
                f"{rate_limits[k][axis]:.6g} (ratio {ratios[axis]:.6g})"
            )
    if bounds is not None:
        failures += _position_failures(traj, bounds, limit_rtol * float(scale[0]))  # (Python: an overflow is inf)
    return MotionCheck(scale, start_error, end_error, jumps, peaks[1:], rate_limits, tuple(failures))


def _sides_and_peaks(traj: Trajectory) -> tuple[list, np.ndarray]:
    """Both ends of every piece of ``p, v, a`` (3 pairs of ``(K, n)``), and the peaks ``(4, n)``.

    The peaks of ``|v|``, ``|a|``, ``|jerk|`` are exact (the extrema of every piece, in one pass over
    the three derivatives); the first row, a magnitude for the position scale, is the largest
    ``|p|`` at the joints.
    """
    n = traj.n_axes
    coefs = np.stack(derivative_tables(traj, 4))  # (4, K, n, w): p, v, a, jerk, local time
    K, w = coefs.shape[1], coefs.shape[3]
    widths = np.tile(np.repeat(np.diff(traj._breaks), n), 3)
    left = coefs[:3, :, :, -1]
    right = horner(coefs[:3].reshape(3 * K * n, w), widths[:, None])[:, 0].reshape(3, K, n)
    flat = coefs[1:].reshape(3 * K * n, w)
    tau = critical_points(flat, widths)
    rate_peaks = np.abs(horner(flat, tau)).max(axis=1).reshape(3, K, n).max(axis=1)
    peaks = np.vstack([np.maximum(np.abs(left[0]).max(axis=0), np.abs(right[0, -1]))[None, :], rate_peaks])
    return [(left[k], right[k]) for k in range(3)], peaks


def _scales(peaks: np.ndarray, states: list, rate_limits: np.ndarray) -> np.ndarray:
    """Scale ``(4,)`` of p, v, a, jerk: the largest of the motion's peaks, the given states and the finite limits."""
    scale = np.empty(4)
    for k in range(4):
        cands = [peaks[k].max()]
        cands += [np.abs(s[k]).max() for s in states if len(s) > k]
        if k > 0 and np.isfinite(rate_limits[k - 1]).any():
            cands.append(rate_limits[k - 1][np.isfinite(rate_limits[k - 1])].max())
        scale[k] = max(max(cands), np.finfo(float).tiny)
    return scale


def _boundary_failures(state, have, label: str, scale, rtol: float, failures: list) -> np.ndarray:
    """Largest ``|p|, |v|, |a|`` miss ``(3,)`` of the motion's end ``have`` against ``state``; NaN where not given."""
    err = np.full(3, np.nan)
    if state is None:
        return err
    for k, want in enumerate(state):
        diff = np.abs(have[k] - want)
        err[k] = diff.max()
        if err[k] > rtol * float(scale[k]):  # (Python floats: a tolerance beyond the range is inf)
            axis = int(np.argmax(diff))
            failures.append(
                f"{label} {_QUANTITIES[k]} misses by {err[k]:.3g} on axis {axis} "
                f"({err[k] / scale[k]:.3g} of its scale {scale[k]:.3g}; tolerance {rtol:g})"
            )
    return err


def _jump_failures(traj: Trajectory, sides: list, continuity: int, scale, rtol: float, failures: list) -> np.ndarray:
    """Largest jump ``(3,)`` of p, v, a at the segment joints; the first ``continuity`` of them must stay within ``rtol``."""
    jumps = np.zeros(3)
    for k, (left, right) in enumerate(sides):
        jump = np.abs(right[:-1] - left[1:])
        if jump.size:
            jumps[k] = jump.max()
            if k < continuity and jumps[k] > rtol * float(scale[k]):
                j, axis = np.unravel_index(int(np.argmax(jump)), jump.shape)
                failures.append(
                    f"{_QUANTITIES[k]} jumps by {jumps[k]:.3g} at t = {traj._breaks[j + 1]:.6g} s on axis {axis} "
                    f"({jumps[k] / scale[k]:.3g} of its scale; tolerance {rtol:g})"
                )
    return jumps


def _position_failures(traj: Trajectory, bounds, slack: float) -> list[str]:
    """One line per axis side whose exact position range leaves ``bounds`` by more than ``slack``."""
    lowest, t_lowest, highest, t_highest = position_range(traj)
    out = []
    for axis, (lo, hi) in enumerate(zip(*bounds)):
        if highest[axis] > hi + slack:
            out.append(f"position above q_max on axis {axis}: reaches {highest[axis]:.6g} at t = "
                       f"{t_highest[axis]:.6g} s against {hi:.6g} (by {highest[axis] - hi:.3g})")
        if lowest[axis] < lo - slack:
            out.append(f"position below q_min on axis {axis}: reaches {lowest[axis]:.6g} at t = "
                       f"{t_lowest[axis]:.6g} s against {lo:.6g} (by {lo - lowest[axis]:.3g})")
    return out
