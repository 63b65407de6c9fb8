"""A planned motion held to a robot's limits (``limits=``, ``on_limit=``): refused, or returned with its report."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .. import _validate
from .check import LimitReport, check_limits
from .types import Limits, from_limits
from ..trajectory import Trajectory


#: What a planner does with a motion that leaves its ``limits=``: refuse it, or return it with the report.
ON_LIMIT = ("raise", "report")


def check_on_limit(on_limit, limits, refuses: str = "a motion that leaves the limits",
                   reports: str = "return it with traj.info['limit_report']") -> str:
    """``on_limit`` of every planner and of the timing, checked (one of :data:`ON_LIMIT`; ``"report"`` only with
    ``limits`` to report against) and returned; ``refuses`` and ``reports`` say what the caller does with each."""
    if not isinstance(on_limit, str) or on_limit not in ON_LIMIT:
        raise ValueError(f"on_limit must be 'raise' (refuse {refuses}) or 'report' ({reports}), got {on_limit!r}")
    if limits is None and on_limit == "report":
        raise ValueError("on_limit='report' reports against limits=, which is None; pass limits (e.g. robot.limits)")
    return on_limit


def limit_report(traj: Trajectory, limits, rates: bool = True) -> LimitReport:
    """Exact check of ``traj`` against the positions, velocities, accelerations and jerks of ``limits`` (a Limits);
    its positions only without ``rates`` (a planner that holds its own rate limits by construction)."""
    if not isinstance(limits, Limits):
        raise ValueError(f"limits must be an armtraj.Limits (e.g. robot.limits) or None, got {type(limits).__name__}")
    if limits.n_axes != traj.n_axes:
        raise ValueError(f"limits has {limits.n_axes} joints but the points have {traj.n_axes} axes; give limits "
                         f"with one entry per axis (e.g. robot.limits of a {traj.n_axes}-joint robot)")
    names = ("q_min", "q_max", "vmax", "amax", "jmax") if rates else ("q_min", "q_max")
    given = {name: getattr(limits, name) for name in names if getattr(limits, name) is not None}
    if not given:
        return LimitReport((), True, ())
    return check_limits(traj, **given)


def limit_message(planner, report, times, points) -> str:
    """Which joint leaves which limit, where (t) and by how much, and what to do."""
    lines = []
    outside_points = []
    for c in report.violations:
        who = f"{c.name} (axis {c.axis})"
        if c.quantity == "position":
            value, at, bound, side = c.furthest
            spans = ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in c.intervals)
            lines.append(f"{who} reaches {value:.6g} at t = {at:.6g} s, {side} = {bound:.6g} by {c.excess:.4g} "
                         f"(outside [{c.q_min:.6g}, {c.q_max:.6g}] on {spans} s)")
            try:
                t, pts = _validate.times_and_points(times, points)
            except ValueError:  # pragma: no cover - the planner has taken them already
                continue
            off = np.flatnonzero((pts[:, c.axis] > c.q_max) | (pts[:, c.axis] < c.q_min))
            outside_points += [f"{c.name} of point {k} (t = {t[k]:g} s) is {pts[k, c.axis]:.6g}" for k in off]
        else:
            limit = {"velocity": "vmax", "acceleration": "amax", "jerk": "jmax"}[c.quantity]
            lines.append(f"{who} {c.quantity} peaks at {c.peak:.6g} at t = {c.t_peak:.6g} s against {limit} = "
                         f"{c.limit:.6g} (ratio {c.ratio:.4g})")
    todo = []
    if outside_points:
        todo.append("move the path points inside [q_min, q_max] (" + "; ".join(outside_points) + ")")
    if any(c.quantity == "position" for c in report.violations):
        todo.append("add waypoints where the motion overshoots, or plan a smaller step between the points")
    rates = [c for c in report.checks if c.exceeded]
    if rates:
        todo.append(f"slow down: stretch the times by at least {report.time_scale():.4g} (report.time_scale())")
    todo.append("or pass on_limit='report' to get the motion with this report in traj.info['limit_report']")
    return (f"{planner}: the planned motion leaves the limits (limits=): " + "; ".join(lines) + ". To fix it: "
            + "; ".join(todo))


def held_to(traj: Trajectory, limits, on_limit, planner, times, points, rates: bool = True) -> Trajectory:
    """``traj``, checked exactly against ``limits`` (its report in ``info["limit_report"]``), or a ValueError."""
    if limits is None:
        return traj
    report = limit_report(traj, limits, rates)
    if not report.ok and on_limit == "raise":
        raise ValueError(limit_message(planner, report, times, points))
    traj.info["limit_report"] = report
    return traj


def held_between(traj: Trajectory, limits, on_limit, planner: str, rates: bool = True) -> Trajectory:
    """:func:`held_to` for a point-to-point planner (the points are the motion's two ends); at once when no
    ``limits=`` is given."""
    if limits is None and on_limit == "raise":
        return traj
    check_on_limit(on_limit, limits)
    ends = np.array([traj.t0, traj.tf])
    return held_to(traj, limits, on_limit, planner, ends, traj(ends), rates)


def rates_from(limits, planner: str, **given):
    """``given`` rate limits (``vmax=..., amax=...``), each from ``limits`` where None; a ValueError if one is neither."""
    chosen = from_limits(limits, **given)
    for name, value in chosen.items():
        if value is None:
            where = "limits carries none" if limits is not None else "no limits= is given"
            raise ValueError(f"{planner}: {name} is None and {where}; give {name}= (per axis or one value) or "
                             f"limits= with a {name} (e.g. robot.limits)")
    return tuple(chosen.values())


LIMITS_DOC = """limits : Limits, optional
        Joint limits to hold the motion to, typically ``robot.limits``
        (:class:`armtraj.Limits`). Its positions ``[q_min, q_max]``, and its
        ``vmax``, ``amax`` and ``jmax`` where given, are checked on the planned
        motion exactly (:func:`armtraj.check_limits`: the closed-form extrema of
        every piece, between the points too). ``effort`` is not checked here
        (torques need the robot's dynamics). ``None`` checks nothing.
    on_limit : {"raise", "report"}
        What to do with a motion that leaves ``limits``: ``"raise"`` refuses
        it (``ValueError`` saying which joint, where and by how much, and what
        to do); ``"report"`` returns it. Either way a motion checked against
        ``limits`` carries the :class:`armtraj.LimitReport` in
        ``info["limit_report"]``."""


LIMITS_RAISES = """If ``limits`` is given and the motion leaves it (with
        ``on_limit="raise"``), or ``limits`` is not a :class:`armtraj.Limits`
        with one entry per axis, or ``on_limit`` is not ``"raise"`` or
        ``"report"``."""


RATE_LIMITS_DOC = """limits : Limits, optional
        Joint limits, typically ``robot.limits`` (:class:`armtraj.Limits`):
        each rate limit left ``None`` above is taken from it, and the planned
        motion's positions are checked against its ``[q_min, q_max]`` exactly
        (the closed-form extrema of every piece; the rates are this planner's
        own limits, held by construction). ``None`` checks nothing.
    on_limit : {"raise", "report"}
        What to do with a motion that leaves ``[q_min, q_max]``: ``"raise"``
        refuses it (``ValueError`` saying which joint, when and by how much);
        ``"report"`` returns it. Either way a motion checked against ``limits``
        carries the :class:`armtraj.LimitReport` in ``info["limit_report"]``."""


def document(planner: Callable) -> Callable:
    """``planner`` with ``{limits}`` and ``{raises}`` of its docstring filled in (its ``limits=`` and ``on_limit=``)."""
    planner.__doc__ = (planner.__doc__.replace("{limits}", LIMITS_DOC).replace("{rate_limits}", RATE_LIMITS_DOC)
                       .replace("{raises}", LIMITS_RAISES))
    return planner
