"""Jerk-limited ("S-curve", double-S) minimum-time profiles, beside Ruckig: :func:`scurve`.

Beyond the paper. The paper's LSPB (Sec. IV-1) and the minimum-time
:func:`armtraj.trapezoid` jump in acceleration at every blend; :func:`scurve`
also bounds the jerk. Every axis follows seven phases with jerk
``+j, 0, -j, 0, -j, 0, +j`` (``|j|`` the axis' jerk limit, some phases of
length zero), derived in :mod:`armtraj.symbolic.scurve` and lambdified once
(``cse=True``) through the disk cache of :mod:`armtraj._codegen`: importing
this module does not import SymPy, and a plan runs plain float math only
(:func:`armtraj._codegen.scalar_function`: small integer powers as products).

- **Rest to rest** (``v0 = vf = 0``): one scalar double-S ``s(t)`` from 0 to 1
  moves every axis on the straight line ``p0 + (pf - p0) s``, with the
  tightest of the axis limits scaled by the axis distances (as
  :func:`armtraj.trapezoid` does), in closed form (Biagiotti & Melchiorri 2008,
  Sec. 3.4), whenever that is as fast as the slowest axis alone (one axis
  binds; then it is Ruckig's time- and phase-synchronised duration); otherwise
  rest to rest is synchronised like any other problem (below).
- **Boundary velocities**: time synchronisation as Ruckig (Berscheid &
  Kroeger, RSS 2021). *Step 1*, per axis: the time-optimal-type profiles
  ``v0 -> x -> vf`` through a peak ``x >= max(v0, vf)`` (jerk ``+J`` first)
  or a valley ``x <= min(v0, vf)`` (jerk ``-J`` first) with the fastest
  velocity changes and a cruise only at ``+-vmax``
  (:func:`armtraj.symbolic.scurve.peak_family`). Their durations are the ends
  of the axis' feasible durations: the fastest, and *blocked* intervals it
  cannot make. The common duration is the earliest every axis can make.
  *Step 2*, per held-back axis: a profile of exactly that duration, in the
  same seven phases. The distances an axis can cover in a duration ``T`` form
  one interval (the constraints are convex in the jerk), swept continuously by
  four families: a peak ``x`` with a cruise at ``x``; one change
  ``v0 -> vf`` slowed to a lower acceleration plateau, with a cruise at the
  higher of ``v0, vf``; the same with the cruise at the lower one; a valley
  with a cruise. The farthest distance in ``T`` is the peak with the fastest
  changes (the ends of the sweep are the two extremal distances), so every
  duration step 1 leaves open is reached. Each family is one monotone
  equation in one unknown, closed form or a bracketed Newton iteration on a
  SymPy-derived function (no polynomial companion matrix). Ruckig's step 2
  reaches the same durations with other profiles too (UDUD, jerk
  ``+j, 0, -j, 0, +j, 0, -j``, and reduced jerk); the slowed change keeps the
  order above instead.
- **Synchronisation** as Ruckig's (``sync``): ``"time"`` as above;
  ``"phase"`` the limiting axis' profile scaled on every axis where the
  boundary states are collinear and the scaled profiles keep the limits, else
  time; ``"none"`` each axis its own minimum, then on at its final velocity.
  ``min_duration`` joins the candidate durations of the synchronisation, as
  Ruckig's ``minimum_duration``. A start state that is the target state is a
  motion of length zero.
- **Checked as written**: the common breakpoints are the union of the axes'
  phase starts; each piece takes the cubic of the phase at its midpoint, and
  the coefficients as written are checked (start and end state, continuity,
  the exact extrema of velocity, acceleration and jerk on every piece,
  relative tolerances; the first and last pieces are anchored to the boundary
  states so that the rounding of the absolute breakpoints, ~ulp(t0 + T), does
  not reach them). A motion that fails is a ``ValueError``, never returned.
- **Boundary accelerations** (``a0, af`` not all 0): each axis' steps 1 and 2
  in :mod:`armtraj.scurve.accel_step1` and :mod:`armtraj.scurve.accel_step2` (ramps between acceleration knots, Ruckig's
  UDDU and UDUD shapes), synchronised as above (``"phase"`` as ``"time"``);
  an axis that itself starts and ends at zero acceleration (no brake) takes
  the closed-form steps above. About a millisecond a plan of a few axes.
- **Starts outside the limits** (``|v0| > vmax``, ``|a0| > amax``, or a
  state bound to pass ``vmax`` whatever the jerk): Ruckig's braking
  pre-trajectory first (:func:`armtraj.scurve.accel_profiles.brake`), then the plan from
  its end; the limits hold from the first breakpoint after the brake where the
  motion is inside them (``info["brake_durations"]``), and until then each
  piece is no farther out than where it starts. Targets outside the limits are
  a ``ValueError`` (as Ruckig's).

The steps, one module each, as Ruckig's ``position_third_step1.cpp`` and
``step2``: :mod:`.inputs` (the boundary checks), :mod:`.units` (the plan's
units), :mod:`.functions` (the lambdified SymPy layer), :mod:`.peak_family`
(one velocity change and the peak family), :mod:`.step1` and :mod:`.step2`
(zero boundary accelerations), :mod:`.straight_line` (rest to rest),
:mod:`.synchronise` and :mod:`.synchronise_accel` (the common duration and
every axis' profile), :mod:`.assemble` (the breakpoints, the coefficients
and their check); with boundary accelerations :mod:`.accel_profiles`
(ramps, integration, the brake), :mod:`.accel_scans` (grids and roots),
:mod:`.accel_step1` and :mod:`.accel_step2`.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .. import _validate
from ..limits.hold import check_on_limit, document, held_between, rates_from
from ..limits.types import Limits
from ..trajectory import Trajectory
from .functions import profile_functions
from .inputs import (SYNC, as_floats, as_min_duration, as_points, as_start_time, check_reach, check_targets,
                     out_of_range_message)
from .units import PlanUnits
from .straight_line import straight_line
from .synchronise import synchronised
from .synchronise_accel import synchronised_with_accelerations
from .accel_profiles import BRAKE_EPS
from .assemble import BC_RTOL, DriftsPastVmax, NotCovered


__all__ = ["scurve", "ruckig_duration"]


@document
def scurve(
    p0: ArrayLike, pf: ArrayLike, vmax: ArrayLike | None = None, amax: ArrayLike | None = None,
    jmax: ArrayLike | None = None, t0: float = 0.0,
    v0: ArrayLike = 0.0, vf: ArrayLike = 0.0, a0: ArrayLike = 0.0, af: ArrayLike = 0.0,
    min_duration: float | None = None, sync: Literal["time", "phase", "none"] = "time", *,
    limits: Limits | None = None, on_limit: Literal["raise", "report"] = "raise",
) -> Trajectory:
    """The minimum-time jerk-limited (S-curve) motion from ``(p0, v0)`` to ``(pf, vf)``, as Ruckig's.

    Piecewise cubic, seven phases per axis with jerk ``+j, 0, -j, 0, -j, 0, +j``
    (``|j|`` the axis' jerk limit; some phases of length zero) when both
    boundary accelerations are zero; with ``a0``, ``af`` the phases are ramps
    with jerk ``+-jmax`` and holds (``info["phase_jerks"]``). Beyond the paper: the jerk-bounded sibling of
    :func:`armtraj.trapezoid`. The arguments are those of Ruckig's
    state-to-state interface (Berscheid & Kroeger, RSS 2021; community
    edition 0.19), and the durations are Ruckig's.

    **Time synchronisation** (``sync="time"``, the default): each axis has its
    own profile and all end together at the earliest time every axis can make
    (Ruckig's ``Synchronization.Time``). **Rest to rest** (``v0 = vf = 0``)
    the axes then move on the straight line ``p0 + (pf - p0) s(t)`` with one
    double-S ``s`` whenever that is as fast: the limits of ``s`` are
    ``min_i vmax_i / |d_i|``, ``min_i amax_i / |d_i|``, ``min_i jmax_i / |d_i|``
    (``d = pf - p0``, closed forms of :func:`armtraj.symbolic.scurve.rest_to_rest`),
    and its duration equals the slowest axis' own whenever one axis binds all
    three (``info["synchronization"] == "straight line"``); otherwise the axes
    are synchronised in time like any other problem (not a straight line).

    **Phase synchronisation** (``sync="phase"``): as Ruckig's
    ``Synchronization.Phase``, every axis follows the limiting axis' profile
    scaled (a straight line in joint space) where the boundary states are
    collinear (``pf - p0``, ``v0`` and ``vf`` proportional) and the scaled
    profiles keep every axis' limits; otherwise time synchronisation. The
    duration is the same either way.

    **No synchronisation** (``sync="none"``): each axis takes its own minimum
    time; the motion lasts as long as the slowest axis, and an axis that is done
    earlier goes on at its final velocity ``vf`` with zero acceleration, as
    Ruckig's trajectory does (so its position at ``tf`` is ``pf + vf (tf -
    t_i)``, ``t_i = info["axis_durations"][i]``; with ``vf = 0`` it holds ``pf``).

    **Floating-point times.** The breakpoints are absolute times, floats: a
    piece's local time is known only to the resolution of the times, a few
    ulp of ``max(|t0|, |tf|)`` (2.3e-13 s at 1000 s). The motion starts in the
    start state and ends in the target state within 1e-10 of each quantity's
    scale whatever that rounding (every axis' last piece is written back from
    its target state, its breakpoint rounded so its jerk stays within
    ``jmax``), and ``|jerk| <= jmax`` on every piece. At an interior joint the
    acceleration is continuous within 1e-10 of its scale plus ``jmax`` times
    that resolution, the velocity and position within the same plus ``amax``
    and ``vmax`` times it: at 1000 s, with ``jmax = 1e6`` and ``amax = 1``,
    the acceleration may jump by up to about 1e-6 there, a bound of float times, not of the
    plan (the fuzz checks this term, ``tests/fuzz/checks.py`` ``TIME_ULPS``).

    Parameters
    ----------
    p0, pf : array_like, shape (n_axes,)
        Start and end points (rad or m).
    vmax, amax, jmax : float or array_like, shape (n_axes,), optional
        Velocity (per s), acceleration (per s^2) and jerk (per s^3) limits, > 0;
        ``None``: the same field of ``limits``.
    t0 : float
        Start time (s).
    v0, vf : float or array_like, shape (n_axes,)
        Start and end velocities (per s); ``|vf| <= vmax`` on each axis. A
        start beyond ``vmax`` (or ``amax``) brakes first, as Ruckig's.
    a0, af : float or array_like, shape (n_axes,)
        Start and end accelerations (per s^2); ``|af| <= amax`` and
        ``|vf - af |af| / (2 jmax)| <= vmax`` (else the end could be reached only
        from beyond ``vmax``). With ``sync="none"`` an axis done early goes on
        at ``af`` (its velocity then changes).
    min_duration : float, optional
        The motion takes at least this long (s, finite, >= 0), as Ruckig's
        ``minimum_duration``: the earliest duration from it on that every axis
        can make.
    sync : {"time", "phase", "none"}
        The synchronisation, as above.
    {rate_limits}

    Returns
    -------
    Trajectory
        ``method="scurve"``. ``info["duration"]`` (s), ``info["synchronization"]``
        (``"straight line"``, ``"time"``, ``"phase"`` or ``"none"``) and
        ``info["axis_jerk"]`` (per axis, the signed jerk ``j`` of the order
        above). For a straight line also ``profile`` (``"va"``: velocity and
        acceleration limits reached, ``"v"``, ``"a"``, ``"none"``),
        ``phase_durations`` (the seven phase durations of ``s``, s),
        ``limiting_axes`` and ``path_limits``; otherwise ``limiting_axis``,
        per-axis ``phase_durations`` (seven each, s), ``axis_profiles``
        (``"time-optimal"``, ``"peak"`` or ``"valley"`` with a cruise, ``"slowed
        change, cruise at v0"`` or ``"... at vf"``, ``"cruise"``, ``"still"``,
        ``"scaled"`` for phase synchronisation, ``"synchronised"`` with boundary
        accelerations), ``axis_durations`` (when each axis' profile ends),
        ``axis_min_durations``, ``blocked_intervals`` and (with boundary accelerations or a
        start outside the limits) ``brake_durations`` (each axis' brake, s),
        ``limits_hold_from`` (per axis, s after ``t0``: the first breakpoint
        after its brake inside its limits) and ``brake_duration`` (the latest
        of those: from ``t0 + brake_duration`` on every axis keeps its limits); with boundary
        accelerations ``phase_durations`` and ``phase_jerks`` list each axis'
        phases (any number) and their jerks.
        When the start state is the target state (``p0 = pf`` and ``v0 = vf``
        on every axis, or so nearly that the motion between them is shorter
        than the resolution of ``t0`` and the start state meets the target
        within the checks' tolerances) and no ``min_duration`` asks for more,
        the motion has length zero: ``tf == t0``, no segments,
        ``info["duration"] == 0``.

    Raises
    ------
    ValueError
        On malformed or non-finite input, limits <= 0, ``|vf|`` above
        ``vmax``, ``|af|`` above ``amax`` or a target bound to be reached from
        beyond ``vmax``, a negative
        ``min_duration``, an unknown ``sync``, ``sync="none"`` where an axis
        going on at ``af`` would pass ``vmax``, or a boundary case this
        implementation does not cover (never a motion that misses its target
        or breaks a limit: every motion is checked).

    Examples
    --------
    >>> traj = scurve([0.0], [1.0], vmax=1.0, amax=1.0, jmax=1.0)
    >>> traj.info["profile"], round(traj.tf, 6)        # 4 (D / 2J)^(1/3)
    ('none', 3.174802)
    >>> long = scurve([0.0, 0.0], [10.0, -5.0], vmax=1.0, amax=1.0, jmax=2.0)
    >>> long.info["profile"], long.tf                   # D/V + V/A + A/J
    ('va', 11.5)
    >>> moving = scurve([0.0], [1.0], vmax=1.0, amax=1.0, jmax=1.0, v0=0.5)
    >>> moving.info["synchronization"], round(moving.tf, 6)
    ('time', 2.424581)
    >>> scurve([0.0], [1.0], vmax=1.0, amax=1.0, jmax=1.0, min_duration=5.0).tf
    5.0

    With a robot's limits (Franka's ``vmax``, ``amax``, ``jmax``), the
    position range is checked too: the Panda's joint 4, 0.03 rad below its
    upper limit of -0.0698 rad and moving towards it at 1 rad/s, brakes beyond it.

    >>> from armtraj.models import panda
    >>> q0, v0 = np.array([0.0, 0.0, 0.0, -0.1, 0.0, 1.5, 0.0]), np.zeros(7)
    >>> v0[3] = 1.0
    >>> scurve(q0, q0 - 0.1, v0=v0, limits=panda().limits)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: scurve: ... q4 (axis 3) reaches -0.0590021 at t = 0.081 s, above q_max = -0.0698 by 0.0108 ...
    """
    if limits is not None or on_limit != "raise" or vmax is None or amax is None or jmax is None:
        check_on_limit(on_limit, limits)
        vmax, amax, jmax = rates_from(limits, "scurve", vmax=vmax, amax=amax, jmax=jmax)
        traj = scurve(p0, pf, vmax, amax, jmax, t0, v0, vf, a0, af, min_duration, sync)
        return held_between(traj, limits, on_limit, "scurve", rates=False)
    p0, pf = as_points(p0, pf)
    n = len(p0)
    vmax = _validate.per_axis_list(vmax, "vmax", n)
    amax = _validate.per_axis_list(amax, "amax", n)
    jmax = _validate.per_axis_list(jmax, "jmax", n)
    t0 = as_start_time(t0)
    v0 = as_floats(v0, "v0", n)
    vf = as_floats(vf, "vf", n)
    a0 = as_floats(a0, "a0", n)
    af = as_floats(af, "af", n)
    min_duration = as_min_duration(min_duration)
    sync = _validate.choice(sync, "sync", SYNC, " (Ruckig's Synchronization Time, Phase, No)")
    check_targets(vf, af, vmax, amax, jmax)
    check_reach(v0, a0, vf, af, amax, jmax)
    try:
        got = _plan(PlanUnits(vmax, amax, jmax), p0, pf, vmax, amax, jmax, t0, v0, vf, a0, af, min_duration, sync)
    except (OverflowError, ZeroDivisionError):  # a float power or quotient beyond the float range
        raise ValueError(out_of_range_message(p0, pf, vmax, amax, jmax, v0, a0)) from None
    except NotCovered as exc:
        where = "the straight line" if exc.axis is None else f"axis {exc.axis} " + _axis_state(exc.axis, p0, pf, v0, vf,
                                                                                             a0, af, vmax, amax, jmax)
        raise ValueError(f"scurve: this boundary case is not covered: {where}: {exc.reason}; no motion is returned") from None
    except DriftsPastVmax as exc:
        raise ValueError(_drift_message(exc, vf, af, vmax)) from None
    if got is None:
        return _zero_length(p0, v0, t0, a0)
    breaks, local, info, checked = got
    if not breaks[-1] > breaks[0]:
        if all(abs(b - a) <= BC_RTOL * (abs(a) + abs(b) + V * info["duration"]) and abs(w - u) <= BC_RTOL * V
               for a, b, u, w, V in zip(p0, pf, v0, vf, vmax)):
            return _zero_length(p0, v0, t0, a0)  # the start state is the target state to within the checks' tolerances
        raise ValueError(
            f"the move is too short to resolve in time: its minimum duration {info['duration']:.3g} s vanishes next "
            f"to t0 = {t0:g} s in floating point; give a longer move or t0 nearer 0"
        )
    return Trajectory._from_local(breaks, local, "scurve", info, finite=checked)


def _plan(units, p0, pf, vmax, amax, jmax, t0, v0, vf, a0, af, min_duration, sync):
    """``(breaks, local, info, finite)`` in the user's units, planned in ``units``; None for a motion of length zero.
    ``finite``: the coefficients are known to be finite (checked as built, in the user's units)."""
    margin = BRAKE_EPS  # Ruckig's brake margin, in seconds: in plan units below (the brake is Ruckig's)
    if not units.identity:
        try:
            p0, pf, vmax, amax, jmax, v0, vf, a0, af = (
                units.to_plan(x, order) if any(x) else x
                for x, order in ((p0, 0), (pf, 0), (vmax, 1), (amax, 2), (jmax, 3), (v0, 1), (vf, 1), (a0, 2), (af, 2)))
            t0 = math.ldexp(t0, -units.time)
            min_duration = None if min_duration is None else math.ldexp(min_duration, -units.time)
            margin = math.ldexp(BRAKE_EPS, -units.time)
        except OverflowError:  # a value beyond the float range in those units: plan in the user's
            units = PlanUnits.none(len(p0))
    F = profile_functions()
    accelerating = any(a0) or any(af) or any(not -V <= v <= V for v, V in zip(v0, vmax))  # (a brake first)
    moving = any(v0) or any(vf)
    got = None
    line = not moving and not accelerating and min_duration is None and sync != "none" and p0 != pf
    if accelerating:
        try:
            got = synchronised_with_accelerations(p0, pf, vmax, amax, jmax, t0, v0, vf, a0, af, min_duration, sync,
                                                  margin)
        except DriftsPastVmax as exc:  # its times in the user's units
            raise DriftsPastVmax(exc.axis, *units.times([exc.own, exc.total])) from None
        if got is None:
            return None
    elif line:
        got = straight_line(p0, pf, vmax, amax, jmax, t0, F, optimal_only=True)
        line = got is not None  # its coefficients are checked finite in Trajectory._from_local
    if got is None and not accelerating:  # the coefficients are checked finite in assemble
        got = synchronised(p0, pf, vmax, amax, jmax, t0, v0, vf, F, min_duration, sync)
    if got is None:
        return None
    breaks, local, info = got
    if units.identity:
        return breaks, local, info, not line
    return units.times(breaks), units.coefficients(local), units.info(info), False  # (finite: checked when built)


def _axis_state(i, p0, pf, v0, vf, a0, af, vmax, amax, jmax):
    return (f"(p0={p0[i]!r}, pf={pf[i]!r}, v0={v0[i]!r}, vf={vf[i]!r}, a0={a0[i]!r}, af={af[i]!r}, vmax={vmax[i]!r}, "
            f"amax={amax[i]!r}, jmax={jmax[i]!r})")


def _drift_message(exc, vf, af, vmax):
    i, own, total = exc.axis, exc.own, exc.total
    return (f"sync='none': axis {i} reaches its target at {own:.6g} s and then goes on at its final acceleration "
            f"af[{i}] = {af[i]!r} (as Ruckig's trajectory does) until the slowest axis ends at {total:.6g} s, which "
            f"takes its velocity to {vf[i] + af[i] * (total - own):.6g}, beyond vmax[{i}] = {vmax[i]!r}; give af[{i}] = 0 "
            f"or sync='time'")


def _zero_length(p0, v0, t0, a0=None):
    """The motion of length zero at ``t0``: the start state, which is the target state (no segments)."""
    local = np.zeros((1, len(p0), 4))
    if a0 is not None:
        local[0, :, 1] = 0.5 * np.asarray(a0)
    local[0, :, 2] = v0
    local[0, :, 3] = p0
    traj = Trajectory.__new__(Trajectory)
    info = {"duration": 0.0, "synchronization": "none needed", "axis_durations": [0.0] * len(p0)}
    traj._init(np.array([t0, t0]), local, "scurve", info, segments=())
    return traj


def ruckig_duration(
    p0: ArrayLike, pf: ArrayLike, vmax: ArrayLike, amax: ArrayLike, jmax: ArrayLike, v0: ArrayLike = 0.0,
    vf: ArrayLike = 0.0, a0: ArrayLike = 0.0, af: ArrayLike = 0.0, min_duration: float | None = None,
    sync: Literal["time", "phase", "none"] = "time", synchronization: Literal["time", "phase", "none"] | None = None,
) -> float:
    """Ruckig's duration (s) for the same problem as :func:`scurve`, for comparisons (needs the ``ruckig`` package).

    Parameters
    ----------
    p0, pf, vmax, amax, jmax, v0, vf, a0, af, min_duration : float or array_like, shape (n_axes,)
        As :func:`scurve` (here ``a0``, ``af`` may be non-zero and ``|v0|``
        above ``vmax``: Ruckig brakes into the limits first).
    sync : {"time", "phase", "none"}
        Ruckig's ``Synchronization.Time`` (its default: all axes end together),
        ``Phase`` (collinear profiles where it can) or ``No`` (the slowest axis'
        own minimum).
    synchronization : {"time", "phase", "none"}, optional
        The same as ``sync`` (the earlier name); given, it wins.

    Returns
    -------
    float
        ``Trajectory.duration`` of ``ruckig.Ruckig(n).calculate``.

    Raises
    ------
    ValueError
        On malformed input, or when Ruckig finds no trajectory (its result or error message is quoted).

    >>> round(ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0), 6)
    3.174802
    >>> ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, min_duration=5.0)
    5.0
    """
    try:
        import ruckig
    except ImportError as exc:  # pragma: no cover - ruckig is in requirements.txt
        raise ValueError("ruckig_duration needs the ruckig package (pip install ruckig)") from exc
    modes = {"time": ruckig.Synchronization.Time, "phase": ruckig.Synchronization.Phase, "none": ruckig.Synchronization.No}
    mode = _validate.choice(*((sync, "sync") if synchronization is None else (synchronization, "synchronization")),
                            SYNC, " (Ruckig's Synchronization Time, Phase, No)")
    p0, pf = as_points(p0, pf)
    n = len(p0)
    (otg, out), inp = _ruckig_solver(n), ruckig.InputParameter(n)
    inp.current_position, inp.target_position = p0, pf
    inp.max_velocity = _validate.per_axis_list(vmax, "vmax", n)
    inp.max_acceleration = _validate.per_axis_list(amax, "amax", n)
    inp.max_jerk = _validate.per_axis_list(jmax, "jmax", n)
    inp.current_velocity = as_floats(v0, "v0", n, f"a number or a sequence of {n} numbers")
    inp.target_velocity = as_floats(vf, "vf", n, f"a number or a sequence of {n} numbers")
    inp.current_acceleration = as_floats(a0, "a0", n, f"a number or a sequence of {n} numbers")
    inp.target_acceleration = as_floats(af, "af", n, f"a number or a sequence of {n} numbers")
    md = as_min_duration(min_duration)
    if md is not None:
        inp.minimum_duration = md
    inp.synchronization = modes[mode]
    try:
        result = otg.calculate(inp, out)
    except Exception as exc:  # ruckig.RuckigError: invalid input or a failed step
        raise ValueError(f"Ruckig found no trajectory for this problem: {str(exc).strip().splitlines()[0]}") from None
    if result != ruckig.Result.Working:
        raise ValueError(f"Ruckig found no trajectory for this problem (result {result})")
    return float(out.duration)


@lru_cache(maxsize=16)
def _ruckig_solver(n: int):
    """A ``ruckig.Ruckig(n)`` and its output trajectory, kept for the next problem of ``n`` axes (``calculate``
    depends on its input only; building one costs ~35 us)."""
    import ruckig

    return ruckig.Ruckig(n), ruckig.Trajectory(n)
