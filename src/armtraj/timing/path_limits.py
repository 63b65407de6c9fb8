"""A robot's limits for time-optimal timing: ``limits=`` read, and the path's positions held to ``[q_min, q_max]``.

:func:`resolve_limits` takes the velocity and acceleration limits from the
explicit ``vmax`` / ``amax`` or else from ``limits`` (an :class:`armtraj.Limits`,
typically ``robot.limits``). The positions along a path do not depend on its
timing, so :func:`position_report` checks the path ``q(s)`` itself: exactly
(the closed-form extrema of every piece, :func:`armtraj.check_limits`) for a
piecewise polynomial path, on dense samples otherwise. A path that leaves its
range is refused with where (``s``) and by how much (:func:`position_message`),
or, with ``on_limit="report"``, timed anyway with the report in ``info``
(the convention of :func:`armtraj.spline_through`'s ``limits=``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..interfaces import TrajectoryLike
from ..limits import LimitReport, Limits, check_limits, hold
from ..limits.peaks import position_range
from ..trajectory import Trajectory
from .inputs import limit_vector

#: Samples per unit of the path's range for the position check of a path that is not piecewise polynomial.
POSITION_SAMPLES = 4097


def resolve_limits(limits: Limits | None, vmax: Any, amax: Any, n: int,
                   still=None) -> tuple[np.ndarray, np.ndarray, tuple | None]:
    """``(vmax, amax, bounds)``: the rate limits ``(n,)`` (explicit first, else from ``limits``, whose ``inf``, no
    limit, becomes the largest float), and the position range ``(q_min, q_max)`` from ``limits`` where it bounds
    some joint (else None). ``still``: :func:`armtraj.timing.inputs.limit_vector`'s (a 0 on a joint the path holds
    still is no limit)."""
    if limits is not None and not isinstance(limits, Limits):
        raise ValueError(f"limits must be an armtraj.Limits (e.g. robot.limits) or None, got {type(limits).__name__}")
    if limits is not None and limits.n_axes != n:
        raise ValueError(f"limits has {limits.n_axes} joints but the path has {n} axes; give limits with one entry "
                         f"per axis (e.g. robot.limits of a {n}-joint robot)")
    out = []
    for value, name in ((vmax, "vmax"), (amax, "amax")):
        if value is None and limits is not None and getattr(limits, name) is not None:
            given = np.asarray(getattr(limits, name), dtype=float)  # inf (no limit) as the largest float, as via does
            out.append(limit_vector(np.where(np.isinf(given), np.finfo(float).max, given), f"limits.{name}", n,
                                    still))
            continue
        if value is None:
            where = "and limits is None" if limits is None else f"and limits.{name} is None (not known for this robot)"
            raise ValueError(f"time_optimal needs joint {'velocity' if name == 'vmax' else 'acceleration'} limits: "
                             f"{name} is None {where}; give {name}= (a scalar or one value per joint), or limits= "
                             f"with {name} set (e.g. robot.limits.replace({name}=...))")
        out.append(limit_vector(value, name, n, still))
    bounds = None
    if limits is not None and (limits.q_min is not None or limits.q_max is not None):
        lo = np.full(n, -np.inf) if limits.q_min is None else np.asarray(limits.q_min, dtype=float)
        hi = np.full(n, np.inf) if limits.q_max is None else np.asarray(limits.q_max, dtype=float)
        if np.isfinite(lo).any() or np.isfinite(hi).any():
            bounds = (lo, hi)
    return out[0], out[1], bounds


def check_on_limit(on_limit: Any, limits: Limits | None) -> str:
    """:func:`armtraj.limits.hold.check_on_limit` as the timing words it (it refuses a path, and times it anyway)."""
    return hold.check_on_limit(on_limit, limits, "a path that leaves [q_min, q_max]",
                               "time it and report in timed.info['limit_report']")


def position_report(path: Any, s0: float, sf: float, bounds: tuple) -> LimitReport:
    """The path's positions against ``bounds`` ``(q_min, q_max)``, as a :class:`armtraj.LimitReport` in ``s``.

    Exact (``report.exact``) for an :class:`armtraj.Trajectory` and for a path
    whose ``to_ppoly()`` is exact; else on ``POSITION_SAMPLES`` equally spaced
    samples and the path's breakpoints.
    """
    q_min, q_max = bounds
    traj = _polynomial(path)
    if traj is not None:
        return check_limits(traj, q_min=q_min, q_max=q_max)
    s = _samples(path, s0, sf)
    return check_limits(s, q_min=q_min, q_max=q_max, pos=np.asarray(path(s), dtype=float))


def _samples(path: Any, s0: float, sf: float) -> np.ndarray:
    """``POSITION_SAMPLES`` equally spaced points of ``[s0, sf]`` and the path's breakpoints there, sorted."""
    s = np.linspace(s0, sf, POSITION_SAMPLES)
    if path.breakpoints is not None:
        s = np.unique(np.concatenate([s, np.clip(np.asarray(path.breakpoints, dtype=float), s0, sf)]))
    return s


def still_axes(path: Any, s0: float, sf: float) -> np.ndarray:
    """``(n,)`` bools: the axes the path holds still on ``[s0, sf]``: exactly (its extrema equal) for a piecewise
    polynomial path, else where ``q`` is the same and ``q'`` zero on ``POSITION_SAMPLES`` samples and the
    breakpoints."""
    traj = _polynomial(path)
    if traj is not None:
        lowest, _, highest, _ = position_range(traj)
        return np.asarray(lowest == highest)
    q, dq, _ = path.evaluate(_samples(path, s0, sf))
    return (q.max(axis=0) == q.min(axis=0)) & np.all(dq == 0, axis=0)


def _polynomial(path: Any) -> Trajectory | None:
    if isinstance(path, Trajectory):
        return path
    if isinstance(path, TrajectoryLike):
        pp = path.to_ppoly()
        if getattr(pp, "exact", False):
            return Trajectory.from_ppoly(pp)
    return None


def position_message(report: LimitReport) -> str:
    """Which joint leaves its range, where along the path (``s``) and by how much, and what to do."""
    parts = []
    for c in report.violations:
        value, at, bound, side = c.furthest
        spans = ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in c.intervals)
        parts.append(f"{c.name} (axis {c.axis}) reaches {value:.6g} at s = {at:.6g}, {side} = {bound:.6g} by "
                     f"{c.excess:.4g} (outside [{c.q_min:.6g}, {c.q_max:.6g}] for s in {spans})")
    return ("time_optimal: the path leaves the position limits (limits=): " + "; ".join(parts)
            + ". The timing only chooses the speed along the path, so the path itself must change: move its points "
              "inside [q_min, q_max] or add points where it overshoots; or pass on_limit='report' to time it anyway "
              "with this report in timed.info['limit_report']")


def in_time(report: LimitReport, time_at) -> LimitReport:
    """``report`` (positions in ``s``) with every ``s`` turned into the motion's time by ``time_at(s)``.

    ``time_at`` maps an array of path parameters elementwise; it is called once, on all axes' ``s`` together.
    """
    s = [[c.t_lowest, c.t_highest, *(v for iv in c.intervals for v in iv)] for c in report.positions]
    t = iter(time_at(np.array([v for row in s for v in row], dtype=float)).tolist())
    positions = []
    for c in report.positions:
        lowest, highest = next(t), next(t)
        spans = tuple((next(t), next(t)) for _ in c.intervals)
        positions.append(c._retimed(lowest, highest, spans))
    return LimitReport(report.checks, report.exact, tuple(positions))
