"""One axis with boundary accelerations: profiles as ramps between acceleration knots (jerk ``+-J``) and holds,
integrated exactly; the fastest change between two states; Ruckig's brake into the limits.

Beyond the paper. A profile is a sequence of *ramps* between acceleration
knots (jerk ``+-J``) with *holds* (zero jerk) at some knots: the acceleration
is piecewise linear, so the velocity gained on a ramp from ``x`` to ``y`` is
``|y - x| (x + y) / (2 J)`` and the whole motion is integrated exactly
(Taylor steps of the cubic). Berscheid & Kroeger (RSS 2021, Sec. IV) list the
time-optimal profiles; in knots (for motion "up", the mirror image
``p, v, a -> -p, -v, -a`` gives the other direction):
"""

from __future__ import annotations

import functools
import math

import numpy as np


def integrate(p, v, a, phases):
    """``(p, v, a, max|v|, max|a|)`` after constant-jerk ``phases`` ``[(jerk, dt), ...]``, exactly (Taylor); None if a
    duration is negative. ``max|v|`` includes the extrema inside phases (where the acceleration crosses zero). A
    zero-jerk phase whose acceleration is zero to 1e-12 of the largest so far is a cruise at exactly zero
    acceleration (the ramps' rounding would otherwise drift the velocity over a long cruise)."""
    vpk, apk = abs(v), abs(a)
    for j, dt in phases:
        if dt < 0.0:
            return None
        if dt == 0.0:
            continue
        if j == 0.0 and abs(a) <= 1e-12 * apk:  # a cruise: its acceleration is zero, not the ramps' rounding
            a = 0.0
        a1 = a + j * dt
        if a * a1 < 0.0:
            ve = v - a * a / (2 * j)
            if abs(ve) > vpk:
                vpk = abs(ve)
        p, v, a = p + dt * (v + dt * (0.5 * a + dt * j / 6)), v + dt * (a + 0.5 * j * dt), a1
        if abs(v) > vpk:
            vpk = abs(v)
        if abs(a) > apk:
            apk = abs(a)
    return p, v, a, vpk, apk


def position_after(v, a, phases):
    """:func:`integrate`'s position alone, from ``p = 0`` (None if a duration is negative): the same operations (a
    hold's ``a + 0 dt`` left out: the same float but for the sign of a zero)."""
    p, apk = 0.0, abs(a)
    for j, dt in phases:
        if not dt > 0.0:
            if dt < 0.0:
                return None
            if dt == 0.0:
                continue
        if j == 0.0:
            if abs(a) <= 1e-12 * apk:  # a cruise (see integrate)
                a = 0.0
            p, v = p + dt * (v + dt * (0.5 * a + dt * j / 6)), v + dt * (a + 0.5 * j * dt)
            continue
        p, v, a = p + dt * (v + dt * (0.5 * a + dt * j / 6)), v + dt * (a + 0.5 * j * dt), a + j * dt
        if abs(a) > apk:
            apk = abs(a)
    return p


def ramps_position(v, a, knots, holds, J):
    """``position_after(v, a, ramps_through(knots, holds, J))`` without building the phases: the same operations in
    the same order (a hold's terms in its zero jerk kept), so the same float; None if a duration is negative. The
    scans' root refinement evaluates it many times."""
    p, apk = 0.0, abs(a)
    lo = knots[0]
    for i in range(1, len(knots)):
        if i > 1:
            dt = holds[i - 2]
            if not dt > 0.0:
                if dt < 0.0:
                    return None
            if dt != 0.0:  # a hold (see position_after)
                if abs(a) <= 1e-12 * apk:
                    a = 0.0
                j = 0.0
                p, v = p + dt * (v + dt * (0.5 * a + dt * j / 6)), v + dt * (a + 0.5 * j * dt)
        hi = knots[i]
        d = hi - lo
        lo = hi
        j = J if d >= 0.0 else -J
        dt = abs(d) / J
        if not dt > 0.0:
            if dt < 0.0:
                return None
            if dt == 0.0:
                continue
        p, v, a = p + dt * (v + dt * (0.5 * a + dt * j / 6)), v + dt * (a + 0.5 * j * dt), a + j * dt
        if abs(a) > apk:
            apk = abs(a)
    return p


def cruise_position(v0, a0, vc, vf, af, A, J, T):
    """The position reached from ``p = 0`` by the fastest change ``(v0, a0) -> (vc, 0)``, a cruise at ``vc`` and the
    fastest change ``(vc, 0) -> (vf, af)`` (:func:`fastest_state_change`) in ``T`` in all, or None where there is no
    such profile (no change, or no time left to cruise): ``position_after`` of those phases, without building the
    phase lists of :func:`fastest_state_change`."""
    c1 = _change_times(v0, a0, vc, 0.0, A, J)
    if c1 is None:
        return None
    c2 = _change_times(vc, 0.0, vf, af, A, J)
    if c2 is None:
        return None
    s1, t1, h1, t3 = c1
    s2, u1, h2, u3 = c2
    t4 = T - (t1 + h1 + t3) - (u1 + h2 + u3)
    if t4 < 0.0:
        return None
    return position_after(v0, a0, ((s1 * J, t1), (0.0, h1), (-s1 * J, t3), (0.0, t4), (s2 * J, u1), (0.0, h2),
                                   (-s2 * J, u3)))


def extremes(v0, a0, ph):
    """``(vmin, vmax, amin, amax)`` over the phases from ``(v0, a0)`` (vertices inside phases included)."""
    v, a = v0, a0
    vs, acc = [v], [a]
    for j, dt in ph:
        if dt <= 0.0:
            continue
        a1 = a + j * dt
        if a * a1 < 0.0:
            vs.append(v - a * a / (2 * j))
        v, a = v + dt * (a + 0.5 * j * dt), a1
        vs.append(v)
        acc.append(a)
    return min(vs), max(vs), min(acc), max(acc)


def envelope(v0, a0, V, A):
    """``(vlo, vhi, alo, ahi)``: where a motion from ``(v0, a0)`` beyond the limits may be until it is first inside
    them: only on the start's side, no farther than the start (Ruckig lets the profile's first phases finish what
    its brake started; a swing past the other limit is never allowed)."""
    return (min(-V, v0), max(V, v0), min(-A, a0), max(A, a0))


def _within_after_entry(v0, a0, ph, V, A):
    """True if the motion comes back into the limits (each phase no farther out than its start, the
    start's side only) until it is first inside them at a phase end, and keeps them from there on (vertices inside
    phases included)."""
    # (the rounding of a velocity brought back from |v0| >> V is relative to |v0|; a cruise at the limit is
    # then snapped onto it by armtraj.scurve._build)
    tv, ta = 1e-12 * V + 8e-16 * abs(v0) * len(ph), 1e-12 * A + 8e-16 * abs(a0) * len(ph)
    v, a = v0, a0
    inside = False
    amax_seen = abs(a0)
    for j, dt in ph:
        if dt <= 0.0:
            continue
        if j == 0.0 and abs(a) <= 1e-12 * amax_seen:  # a cruise (see integrate)
            a = 0.0
        amax_seen = max(amax_seen, abs(a + j * dt))
        if not inside:  # coming back: no farther out than where this phase starts
            vlo, vhi, alo, ahi = min(-V, v) - tv, max(V, v) + tv, min(-A, a) - ta, max(A, a) + ta
        a1 = a + j * dt
        v1 = v + dt * (a + 0.5 * j * dt)
        vs = [v1] + ([v - a * a / (2 * j)] if a * a1 < 0.0 else [])
        if not all(vlo <= x <= vhi for x in vs) or not alo <= a1 <= ahi:
            return False
        if not inside and abs(v1) <= V + tv and abs(a1) <= A + ta:
            inside = True
            vlo, vhi, alo, ahi = -V - tv, V + tv, -A - ta, A + ta
        v, a = v1, a1
    return inside or not ph


def is_valid_profile(ph, D, v0, a0, vf, af, V, A):
    r = integrate(0.0, v0, a0, ph)
    if r is None:
        return False
    p, v, a, vpk, apk = r
    if abs(v0) > V or abs(a0) > A:  # after a brake: the limits hold from where the motion is inside them
        if not _within_after_entry(v0, a0, ph, V, A):
            return False
        vpk, apk = 0.0, 0.0
    T = sum(t for _, t in ph)
    scale = abs(D) + abs(v0) + abs(vf) + V * T
    return (abs(p - D) <= 1e-10 * scale and abs(v - vf) <= 1e-10 * V and abs(a - af) <= 1e-11 * A
            and vpk <= V * (1 + 1e-12) and apk <= A * (1 + 1e-12))


def ramps_through(knots, holds, J):
    """Phases ``[(j, dt)]``: ramps between the acceleration knots (jerk +-J), ``holds[i]`` at interior knot i + 1."""
    ph = []
    for i in range(len(knots) - 1):
        if i:
            ph.append((0.0, holds[i - 1]))
        d = knots[i + 1] - knots[i]
        ph.append((J if d >= 0.0 else -J, abs(d) / J))
    return ph


def fastest_state_change(va, aa, vb, ab, A, J):
    """The change ``(va, aa) -> (vb, ab)`` through a peak of the acceleration (jerk ``+J`` first) where one exists,
    else through a valley, held at the limit if reached; None if neither exists. Each is the fastest change of its
    shape; where both exist the peak is returned (what step 1's "up" profiles need), and the fastest change overall
    is the faster of it and the mirror image's (Ruckig's velocity interface)."""
    got = _change_times(va, aa, vb, ab, A, J)
    if got is None:
        return None
    s, t1, th, t3 = got
    return [(s * J, t1), (0.0, th), (-s * J, t3)]


def _change_times(va, aa, vb, ab, A, J):
    """:func:`fastest_state_change` as ``(s, t1, th, t3)``: its jerk's sign first and its three durations."""
    for s in (1.0, -1.0):
        xa, xb, dv = s * aa, s * ab, s * (vb - va)
        q = J * dv + 0.5 * (xa * xa + xb * xb)
        if q < 0.0:
            continue
        ap = math.sqrt(q)
        th = 0.0
        if ap > A:
            ap = A
            th = (dv - (2 * A * A - xa * xa - xb * xb) / (2 * J)) / A
            if th < 0.0:
                continue
        if ap < max(xa, xb) - 1e-15 * A:
            continue
        ap = max(ap, xa, xb)
        return s, (ap - xa) / J, th, (ap - xb) / J
    return None


def fastest_state_change_np(va, aa, vb, ab, A, J):
    """:func:`fastest_state_change` elementwise (arrays or floats): ``(found, s, t1, th, t3)``, the phases ``(s J, t1), (0, th),
    (-s J, t3)`` where ``found``. The same operations in the same order, so the same floats."""
    out = []
    # the terms both directions share, each the same float as there: s^2 = 1 and a negation is exact, so
    # (s x)^2 = x^2, J (s d) = s (J d) and s (J d) + h = h + s (J d)
    d = vb - va
    sq_a, sq_b = aa * aa, ab * ab
    half = 0.5 * (sq_a + sq_b)
    jd = J * d
    hold = (2 * A * A - sq_a - sq_b) / (2 * J)
    margin = 1e-15 * A
    for s in (1.0, -1.0):
        if s > 0.0:
            xa, xb, dv, q = aa, ab, d, jd + half
        else:
            xa, xb, dv, q = -aa, -ab, -d, half - jd
        ok = ~(q < 0.0)
        ap = np.sqrt(np.where(ok, q, 0.0))
        big = ap > A
        th = np.where(big, (dv - hold) / A, 0.0)
        ap = np.minimum(ap, A)  # (A where big)
        ok = ok & ~(big & (th < 0.0)) & ~(ap < np.maximum(xa, xb) - margin)
        ap = np.maximum(np.maximum(ap, xa), xb)
        out.append((ok, (ap - xa) / J, th, (ap - xb) / J))
    (ok1, *p1), (ok2, *p2) = out
    return (ok1 | ok2, np.where(ok1, 1.0, -1.0), *(np.where(ok1, x, y) for x, y in zip(p1, p2)))


def positions_after(v, a, phases):
    """:func:`integrate`'s positions elementwise from ``p = 0`` at velocities ``v`` and accelerations ``a`` (arrays):
    ``(p, none)``, ``none`` where a duration is negative (where integrate gives None). ``phases``: ``[(jerk, dt)]``, a
    hold's jerk the float 0.0 (its cruise snapped to zero acceleration as there).

    The same floats as integrate's (but for the sign of a zero): the same operations in the same order, where a
    phase of length zero (which integrate skips) adds exact zeros, a hold's terms in its zero jerk are exact zeros,
    and ``0.5 j dt = 0.5 (dt j)`` (a power of two) and ``j dt = dt j``.
    """
    p = 0.0
    apk = abs_a = np.abs(a)  # (abs_a: |a| while a is unchanged since, else None)
    last = len(phases) - 1
    durations = []
    for i, (j, dt) in enumerate(phases):
        if isinstance(dt, float) and dt == 0.0:  # (skipped, as by integrate)
            continue
        durations.append(dt)
        if isinstance(j, float) and j == 0.0:  # a hold
            a = np.where((dt != 0.0) & ((np.abs(a) if abs_a is None else abs_a) <= 1e-12 * apk), 0.0, a)
            abs_a = None
            p = p + dt * (v + dt * (0.5 * a))
            v = v + dt * a
            continue
        jd = dt * j
        p = p + dt * (v + dt * (0.5 * a + jd / 6))
        if i < last:
            v, a = v + dt * (a + 0.5 * jd), a + jd
            abs_a = np.abs(a)
            apk = np.maximum(apk, abs_a)
    # a duration is negative where the smallest is (one comparison, not one per phase)
    none = (functools.reduce(np.minimum, durations) < 0.0) if durations else False
    return p, none


#: Ruckig's margin on the brake's phase durations (brake.hpp), so that the state after it is inside the limits: in
#: seconds (:func:`brake` takes it in the plan's units).
BRAKE_EPS = 2.2e-14


def brake(v0, a0, V, A, J, margin=BRAKE_EPS):
    """Ruckig's braking pre-trajectory of one axis: ``[(jerk, dt)]`` (at most two phases, none if not needed).

    A start outside the limits (``|v0| > V`` or ``|a0| > A``), or one whose
    velocity passes ``V`` even at the fastest return of the acceleration to
    zero, first brakes with jerk ``-+J`` (and a hold at the acceleration limit)
    until the velocity and acceleration are within the limits, as Ruckig's
    ``BrakeProfile::get_position_brake_trajectory`` (Berscheid & Kroeger,
    RSS 2021, Sec. VI); the motion is planned from the state it reaches.
    ``margin``: Ruckig's :data:`BRAKE_EPS` (2.2e-14 s) in the units of the
    times (a plan in other units than seconds takes it in those, so that its
    brake is Ruckig's: at a high jerk the margin leaves the acceleration
    ``J margin`` inside its limit, and a hold after it ends that times its
    length beyond ``V``, which the durations that follow depend on).
    """
    if a0 > A:
        return _acceleration_brake(v0, a0, V, A, J, margin)
    if a0 < -A:
        return [(-j, t) for j, t in _acceleration_brake(-v0, -a0, V, A, J, margin)]
    if (v0 > V and v0 - a0 * a0 / (2 * J) > -V) or (a0 > 0.0 and v0 + a0 * a0 / (2 * J) > V):
        return _velocity_brake(v0, a0, V, A, J, margin)
    if (v0 < -V and v0 + a0 * a0 / (2 * J) < V) or (a0 < 0.0 and v0 - a0 * a0 / (2 * J) < -V):
        return [(-j, t) for j, t in _velocity_brake(-v0, -a0, V, A, J, margin)]
    return []


def _velocity_brake(v0, a0, V, A, J, margin):
    """Jerk ``-J`` until the velocity is back at ``V`` (or at ``-V``), held at ``-A`` if that is reached first."""
    t_a = (a0 + A) / J  # to the acceleration limit -A
    t_v = a0 / J + math.sqrt(max(a0 * a0 + 2 * J * (v0 - V), 0.0)) / J  # to v = V
    t_vm = a0 / J + math.sqrt(max(0.5 * a0 * a0 + J * (v0 + V), 0.0)) / J  # to v = -V
    t_first = min(t_v, t_vm)
    if t_a < t_first:
        v_a = v0 + t_a * (a0 - 0.5 * J * t_a)
        hold = min((v_a - V) / A, -A / (2 * J) + (v_a + V) / A)
        return [(-J, max(t_a - margin, 0.0)), (0.0, max(hold, 0.0))]
    return [(-J, max(t_first - margin, 0.0))]


def _acceleration_brake(v0, a0, V, A, J, margin):
    """``a0 > A``: jerk ``-J`` down to the acceleration limit (on to a velocity brake if ``V`` would be passed)."""
    t_a = (a0 - A) / J
    v_zero = v0 + a0 * a0 / (2 * J)  # the velocity where the acceleration reaches zero at jerk -J
    if v_zero > V:
        return _velocity_brake(v0, a0, V, A, J, margin)
    v_a = v0 + t_a * (a0 - 0.5 * J * t_a)
    if v_a < -V:
        t_vm = -(v_a + V) / A
        t_v = -A / (2 * J) - (v_a - V) / A
        return [(-J, t_a + margin), (0.0, max(min(t_vm, t_v - margin), 0.0))]
    return [(-J, t_a + margin)]
