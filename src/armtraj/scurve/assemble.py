"""The motion from the axes' phases: the common breakpoints, each piece's cubic, and the check of the
coefficients as written (start and end state, continuity, the exact extrema of every piece). A motion that fails
is a :class:`NotCovered` error, never returned."""

from __future__ import annotations

import math

import numpy as np


#: The contract's jerk order: phase k has jerk ``JERK_ORDER[k] * j``.
JERK_ORDER = (1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0)


#: Relative tolerances of the profile checks: boundary conditions, and limits.
BC_RTOL, LIMIT_RTOL = 1e-10, 1e-12


INF = math.inf


EPS = 2.0**-52


def jerk_order(j):
    """The contract's jerk order with signed jerk ``j``: ``+j, 0, -j, 0, -j, 0, +j`` (:data:`JERK_ORDER`)."""
    return (j, 0.0, -j, 0.0, -j, 0.0, j)


class NotCovered(ValueError):
    """A problem the planners found no checked motion for: ``axis`` (None: every axis, the straight line) and why
    (in words and relative numbers: the planners work in :class:`PlanUnits`); :func:`scurve` says it in the
    user's terms."""

    def __init__(self, axis, reason):
        super().__init__(reason)
        self.axis, self.reason = axis, reason


class DriftsPastVmax(ValueError):
    """``sync="none"``: ``axis`` ends its profile at ``own`` and goes on at ``af`` until ``total`` (plan units), past
    ``vmax``; :func:`scurve` says it in the user's terms."""

    def __init__(self, axis, own, total):
        super().__init__(f"axis {axis} passes vmax after its own profile")
        self.axis, self.own, self.total = axis, own, total


def assemble(specs, T, t0):
    """Assemble and check the motion (:func:`_assemble`), its last pieces written back from the target state; where
    that motion fails its check, the motion with every piece written forward from its phase (the check decides)."""
    specs = [_split_landings(spec) for spec in specs]
    try:
        return _assemble(specs, T, t0, True)
    except NotCovered:
        return _assemble(specs, T, t0, False)


def _split_landings(spec):
    """``spec`` with, on an axis that brakes first (``spec[12] > 0``), every jerk phase that lands on a cruise at the
    velocity limit (within 1e-9 of it) cut in two phases of its jerk where it is longer than its last
    ``sqrt(2 V / |j|)`` (from velocity 0 to the limit), which :func:`_integrated_phases` writes back from the
    cruise. A piece that comes back from ``|v| >> V`` (a brake far beyond the limit) knows its end velocity only to
    a few ulp of that ``|v|``, in its written coefficients too: beyond :data:`LIMIT_RTOL` of ``V`` once ``|v|`` is
    thousands of times ``V`` (issue 18). The last part's piece starts near velocity 0 and ends on the limit to the
    rounding of ``V``; the rounding of the large velocities is left at its start, a jump well within the continuity
    check's ``BC_RTOL V``."""
    phases, jerks, _, v0, _, _, V = spec[:7]
    if not (len(spec) > 12 and spec[12] > 0.0):
        return spec
    ph = _integrated_phases(phases, jerks, v0, spec[10], V)
    positive = [k for k, dt in enumerate(phases) if dt > 0.0]
    cuts = {}
    for m in range(1, len(ph)):
        jl, dl = ph[m - 1][2], ph[m - 1][6]
        if jl != 0.0 and _cruise_at_limit(ph[m], V):
            last = math.sqrt(2.0 * V / abs(jl))
            if last < dl:
                cuts[positive[m - 1]] = last
    if not cuts:
        return spec
    dts, js = [], []
    for k, (dt, jk) in enumerate(zip(phases, jerks)):
        if k in cuts:
            dts += [dt - cuts[k], cuts[k]]
            js += [jk, jk]
        else:
            dts.append(dt)
            js.append(jk)
    return (dts, js) + tuple(spec[2:])


def _cruise_at_limit(phase, V):
    """True for a phase of :func:`_integrated_phases` that is a cruise (no jerk, zero acceleration) at the velocity
    limit ``V`` (within 1e-9 of it)."""
    _, _, jk, _, v, a, _ = phase
    return jk == 0.0 and a == 0.0 and abs(abs(v) - V) <= 1e-9 * V


def _assemble(specs, T, t0, anchor):
    """Assemble common breakpoints and local cubic coefficients ``(K, n, 4)``, and check the motion they describe.

    ``specs``: per axis ``(phases, jerks, p0, v0, vf, D, V, A, J, T_axis, a0, af)``: phase durations and their
    jerks (the last phase runs to ``T``), the start state, the end velocity and distance, the limits, and the
    boundary accelerations. The
    breakpoints are the union of every axis' phase starts (pieces shorter than
    the resolution of the absolute time are merged into their neighbour), each
    rounded one float away from a jerk piece beside one without jerk
    (:func:`_round_towards_jerk`; the last one down). Each
    piece of an axis takes the cubic of the phase that holds the piece's
    midpoint, expanded exactly (Taylor) from the phase's start state; the
    phases are integrated exactly; a jerk piece ends at the next piece's
    acceleration (:func:`_join_accelerations`), and the last piece is written
    back from the target state (:func:`_anchored_last`): the end state is
    exact whatever the rounding of the breakpoints. So is the last piece of a
    jerk phase that lands on a cruise at the velocity limit, from the cruise's
    start (:func:`_cruise_at_limit`; a piece of its phase's width only to that
    rounding would, at its acceleration, end past the limit). ``anchor=False``:
    none of these (each piece forward from its phase, the breakpoints rounded to
    nearest), the fallback of :func:`assemble`. Then :func:`check_axis` checks the
    *written* coefficients (end state, limits between breakpoints, continuity):
    a motion that fails is a ``ValueError``, never returned.
    Plain floats: faster than numpy at these sizes.
    """
    cuts, breaks, widths, mids = _breakpoints(specs, T, t0, anchor)
    K = len(cuts)
    K1 = K - 1
    out = []
    for i, spec in enumerate(specs):
        phases, jerks, p0, v0, vf, D, V, A, J, Ta, a0, af = spec[:12]
        tb = spec[12] if len(spec) > 12 else 0.0  # a braking pre-phase: no limit clamps there
        if min(phases) < 0.0 or not abs(sum(phases) - Ta) <= 1e-12 * Ta:
            raise NotCovered(i, "its phase durations are invalid")
        ph = _integrated_phases(phases, jerks, v0, a0, V)
        last_k = len(ph) - 1
        pi = 0
        ts, te, jk, pp, vv, aa, dp = ph[0]
        for k in range(K):
            mid = mids[k]
            while pi < last_k and mid >= te:
                pi += 1
                ts, te, jk, pp, vv, aa, dp = ph[pi]
            c = None
            if anchor and k == K1 and k and abs(Ta - T) <= 4.0 * EPS * T:
                # the last piece ends the motion: written backwards from the target state itself
                c = _anchored_last(out[-4:], widths[k - 1], widths[k], jk if pi == last_k else 0.0, J, p0 + D, vf, af)
            elif (anchor and k and jk != 0.0 and k < K1 and pi < last_k and cuts[k + 1] == te
                  and _cruise_at_limit(ph[pi + 1], V)):
                # the piece that lands on a cruise at the velocity limit: written back from the cruise's start (its
                # width is its phase's to the rounding of the breakpoints, which at its acceleration would carry it
                # past the limit by up to A tres / 2)
                _, _, _, pc, vc, _, _ = ph[pi + 1]
                c = _anchored_last(out[-4:], widths[k - 1], widths[k], jk, J, p0 + pc, vc, 0.0)
            out += c or _piece(k, k == K1, cuts[k], widths[k], ph[pi], pi == last_k, vv, v0, a0, p0, A, tb)
        if anchor:
            _join_accelerations(out, 4 * K * i, widths)
    if not math.isfinite(sum(out)):
        raise ValueError(
            "scurve: the polynomial coefficients overflow for these inputs (a value beyond the float range); "
            "rescale the problem (other length or time units)"
        )
    _check_axes(out, specs, cuts, widths, T, t0)
    local = np.fromiter(out, float, len(out)).reshape(len(specs), K, 4).transpose(1, 0, 2)
    return breaks, local


def _breakpoints(specs, T, t0, anchor=True):
    """``(cuts, breaks, widths, mids)``: the union of the axes' phase starts (from ``t0``), the absolute breakpoints
    (pieces shorter than the resolution of the absolute time dropped), the pieces' widths and their midpoints."""
    starts, ramps = set(), set()  # ramps: the starts of jerk phases
    for spec in specs:
        t = 0.0
        for dt, jk in zip(spec[0], spec[1]):
            if dt > 0.0:
                starts.add(t)
                if jk != 0.0:
                    ramps.add(t)
                t += dt
    cuts, last, tf = [], -INF, t0 + T
    for c in sorted(starts):  # pieces shorter than the resolution of the absolute time are dropped
        tc = t0 + c
        if last < tc < tf:
            cuts.append(c)
            last = tc
        elif anchor and cuts and tc >= tf and c in ramps and last < math.nextafter(tf, -INF):
            # a last jerk phase shorter than the resolution of tf (it ends at af): a last piece of its own, one float
            # wide (rounded down below), so that its jerk, no larger than the phase's, ends the motion at af
            cuts.append(c)
            break
    K = len(cuts)
    if K == 0:
        cuts.append(0.0)
        K = 1
    breaks = [t0 + c for c in cuts] + [tf]
    mids = [c + 0.5 * (e - c) for c, e in zip(cuts, cuts[1:] + [T])]
    if anchor:
        _round_towards_jerk(breaks, cuts, mids, specs)
    if anchor and K > 1:  # the last piece no shorter than planned (rounded down, not to nearest): its jerk then ends it at af
        want, b = T - cuts[-1], breaks[-2]
        for _ in range(4):
            low = math.nextafter(b, -INF)
            if tf - b > want or not low > breaks[-3]:
                break
            b = low
        breaks[-2] = b
    widths = [breaks[k + 1] - breaks[k] for k in range(K)]
    return cuts, breaks, widths, mids


def _round_towards_jerk(breaks, cuts, mids, specs):
    """Move each interior breakpoint one float away from a jerk piece beside a piece without jerk (down where the
    piece after it has jerk on some axis and the one before has none there, up for the reverse; left where axes
    disagree or the order of the breakpoints would change): the jerk piece is then no shorter than its phase, so
    that :func:`_join_accelerations` ends it at the next piece's acceleration with a jerk no larger than its own."""
    K = len(cuts)
    if K < 3:
        return
    jerky = [[False] * K for _ in specs]
    for i, spec in enumerate(specs):
        ends, t, k = [], 0.0, 0
        for dt, jk in zip(spec[0], spec[1]):
            if dt > 0.0:
                t += dt
                ends.append((t, jk != 0.0))
        row, e = jerky[i], 0
        for k in range(K):
            while e < len(ends) - 1 and mids[k] >= ends[e][0]:
                e += 1
            row[k] = bool(ends) and ends[e][1]
    for k in range(1, K):
        down = any(not r[k - 1] and r[k] for r in jerky)
        up = any(r[k - 1] and not r[k] for r in jerky)
        if down != up:
            b = math.nextafter(breaks[k], -INF if down else INF)
            if breaks[k - 1] < b < breaks[k + 1]:
                breaks[k] = b


def _integrated_phases(phases, jerks, v0, a0, V):
    """The phases of positive duration ``(start, end, jerk, p, v, a, duration)``, each with its start state
    (integrated exactly from ``(0, v0, a0)``); a still axis over no time at all is one endless phase. A cruise a
    rounding (up to 1e-9) beyond the velocity limit ``V`` (reached from far beyond it, after a brake) is on it, and
    the jerk phase that lands on it starts where it must to end there (written back from the cruise's start state,
    :func:`_split_landings`); the phases after it go on from there."""
    ph = []
    p = t = 0.0
    v, a = v0, a0
    amax_seen = abs(a0)
    for k in range(len(phases)):
        dt = phases[k]
        if dt <= 0.0:
            continue
        jk = jerks[k]
        if jk == 0.0 and abs(a) <= 1e-12 * amax_seen:  # a cruise (as accel_profiles.integrate): at zero acceleration
            a = 0.0
        if jk == 0.0 and a == 0.0 and V < abs(v) <= V * (1 + 1e-9):
            v = math.copysign(V, v)  # a cruise at the limit, reached from far beyond it (after a brake): on it
            if ph and ph[-1][2] != 0.0:  # the jerk phase that lands on it, backwards from (p, v, 0)
                ts, te, jl, _, _, _, dl = ph[-1]
                al = -jl * dl
                vl = v - dl * (al + 0.5 * jl * dl)
                ph[-1] = (ts, te, jl, p - dl * (vl + dl * (0.5 * al + dl * jl / 6)), vl, al, dl)
        amax_seen = max(amax_seen, abs(a + jk * dt))
        ph.append((t, t + dt, jk, p, v, a, dt))
        p, v, a, t = p + dt * (v + dt * (0.5 * a + dt * jk / 6)), v + dt * (a + 0.5 * jk * dt), a + jk * dt, t + dt
    if not ph:  # a still axis over no time at all
        ph.append((0.0, INF, 0.0, 0.0, v0, a0, INF))
    return ph


def _join_accelerations(out, base, widths):
    """Each jerk piece of the axis at ``out[base:]`` ends at the acceleration the next piece starts at, where a jerk
    no larger than its own does it (the acceleration is linear: its slope changes by the rounding of the
    breakpoints relative to the width, the piece's end velocity by that rounding times the jump). A jump is left
    where a jerk piece is shorter than its phase (two jerk pieces side by side, or axes that disagree on the
    rounding, :func:`_round_towards_jerk`): at most ``jmax`` times the rounding of the breakpoints."""
    for k in range(len(widths) - 1):
        i = base + 4 * k
        c3 = out[i]
        if c3 != 0.0:
            c3n = (out[i + 5] - out[i + 1]) / (3.0 * widths[k])
            if c3n * c3 >= 0.0 and abs(c3n) <= abs(c3):
                out[i] = c3n


def _anchored_last(prev, w_prev, w, jk, J, pf, vf, af):
    """``[c3, c2, c1, c0]`` of the last piece (``w`` wide, in a phase of jerk ``jk``; ``J`` the jerk limit) written
    from its end: it ends in the target state ``(pf, vf, af)`` exactly, whatever the rounding of the absolute
    breakpoints (or in the start state of a cruise at the velocity limit: :func:`_assemble`). Its jerk takes the
    acceleration from where the piece before it (coefficients ``prev``, ``w_prev`` wide) ends to ``af`` (no jump)
    where that needs no more than ``|jk|`` (a jerk phase), or than ``J`` (a final jerk phase shorter than the
    resolution of the times, merged into the piece); else, in a jerk phase, the jerk is ``jk`` and the acceleration
    jumps at the piece's start by at most ``|jk|`` times the rounding of the breakpoints (:func:`_breakpoints` rounds
    the last one down so that, on the axis whose phase starts there, it does not). ``None`` where neither holds."""
    a_s = 2.0 * prev[1] + 6.0 * prev[0] * w_prev
    j = (af - a_s) / w
    if not (j * jk >= 0.0 and abs(j) <= (abs(jk) if jk != 0.0 else J)):
        if jk == 0.0:
            return None
        j = jk
    j6 = j / 6.0
    return [j6, 0.5 * af - 3.0 * j6 * w, vf - w * (af - 0.5 * j * w), pf - w * (vf - w * (0.5 * af - j6 * w))]


def _piece(k, final, cut, w, phase, final_phase, vv, v0, a0, p0, A, tb):
    """``[c3, c2, c1, c0]`` of piece ``k`` of one axis (``final``: the last piece), starting ``cut`` after ``t0``
    and ``w`` wide: the cubic of ``phase`` (``final_phase``: the axis' last), Taylor-expanded from the phase's start
    state (its velocity ``vv``) to the piece's start."""
    ts, _, jk, pp, _, aa, dp = phase
    tau = cut - ts
    j6 = jk / 6
    if final and jk != 0.0:  # the last piece: its width in the plan, from the phase's own duration
        wl = dp - tau if final_phase else w
        last = w != wl
    else:
        last = False
    stretch = last and w > wl and k == 0  # one piece, longer than planned: a smaller jerk ends it at af
    if last and not stretch:
        # the last piece, shorter or longer in absolute time than in the axis' plan (its widths and T are
        # known only to ~ulp(t0 + T)): the plan's last w seconds, so that the motion ends in the planned end
        # state at tf (the piece's start moves by the rounding)
        tau = tau + (wl - w)
    if tau == 0.0:
        a2 = 0.5 * aa
        c = [j6, a2, vv, p0 + pp]
    elif k == 0:  # a first phase shorter than the time resolution, merged: the piece starts in the start state
        a2 = 0.5 * a0
        c = [j6, a2, v0, p0]
    else:
        ja = jk * tau
        h = 0.5 * ja
        a2 = 0.5 * aa + h
        c = [j6, a2, vv + tau * (aa + h), p0 + pp + tau * (vv + tau * (0.5 * aa + ja / 6))]
    if tau < 0.0 and not -A <= 2 * a2 <= A and cut >= tb:
        # a piece that starts a rounding before its phase (a merged breakpoint) and would start past the
        # acceleration limit by that rounding times the jerk: it starts at the limit (a jump of that size)
        a2 = 0.5 * (A if a2 > 0.0 else -A)
        c[1] = a2
    if stretch:
        c3 = (aa + jk * dp - 2 * a2) / (6 * w)
        if abs(c3) <= abs(j6):
            c[0] = c3
    elif jk != 0.0 and cut >= tb:
        # the absolute breakpoints round the piece's width by ~ulp(t0 + T): where that would carry the
        # acceleration past its limit at the piece's end, the jerk ends it at the limit instead
        # (|jerk| smaller by that rounding, relative to the width)
        ae = 2 * a2 + jk * w
        if ae > A or ae < -A:
            c3 = ((A if ae > 0.0 else -A) - 2 * a2) / (6 * w)
            if abs(c3) <= abs(j6):
                c[0] = c3
    return c


def _check_axes(out, specs, cuts, widths, T, t0):
    """Raise :class:`NotCovered` for the first axis whose coefficients in ``out`` fail :func:`check_axis`."""
    K = len(cuts)
    tres = 4.0 * EPS * (abs(t0) + T)
    for i, spec in enumerate(specs):
        _, _, p0, v0, vf, D, V, A, J, Ta, a0, af = spec[:12]
        tb, env = spec[12:] if len(spec) > 12 else (0.0, None)
        kb = sum(1 for c in cuts[:K] if c < tb)  # the pieces of a braking pre-phase: limits (Vb, Ab) there
        pf = p0 + D
        pscale = abs(D) + abs(p0) + abs(pf) + (abs(v0) + abs(vf) + V) * T
        bad = check_axis(out, 4 * K * i, widths, p0, v0, a0, pf, vf, af, V, A, J, pscale, tres, kb, env)
        if bad is not None:
            raise NotCovered(i, f"its motion fails its check ({bad})")


def check_axis(out, base, widths, p0, v0, a0, pf, vf, af, V, A, J, pscale, tres=0.0, kb=0, env=None):
    """``None`` if the axis at ``out[base:]`` (flat coefficients, 4 per piece) is a valid motion, else why.

    The motion is the cubic pieces as written (local time, the given absolute
    ``widths``): its start state ``(p0, v0, a0)`` and end state ``(pf, vf, af)``
    within :data:`BC_RTOL` (positions relative to ``pscale``, velocities to
    ``V``, accelerations to ``A``), continuous in position, velocity and
    acceleration at every breakpoint (the same tolerances), and ``|v| <= V``,
    ``|a| <= A``, ``|j| <= J`` within :data:`LIMIT_RTOL` on every piece: the
    extrema of a cubic piece are closed form (the velocity's at its vertex).
    ``tres``: the resolution of the absolute breakpoints (a few ulp of
    ``t0 + T``); a piece's width is known only to it, so the state at a
    breakpoint only to ``V tres``, ``A tres``, ``J tres`` more. A start
    outside the limits (``kb`` pieces of a braking pre-phase) is held to
    ``env = (vlo, vhi, alo, ahi)`` (the start's side and the brake's own
    extremes, to ``A tres`` and ``J tres``: where a brake's ramp ends at a
    limit, the rounding of its end); after the brake, until the motion is first
    inside the limits at a breakpoint (the end of one piece and the start of
    the next), each piece no farther out than where it starts (Ruckig lets its
    profile's first phases finish what the brake started); from there on to
    ``V``, ``A``.
    """
    ptol, vtol, atol = BC_RTOL * pscale + V * tres, BC_RTOL * V + A * tres, BC_RTOL * A + J * tres
    vlim, alim, jlim = V * (1 + LIMIT_RTOL), A * (1 + LIMIT_RTOL), J * (1 + LIMIT_RTOL) / 6
    c = out[base:base + 4 * len(widths)]
    pe, ve, ae = p0, v0, a0  # the start state: checked as the end of a piece before the first
    k = 0
    vlo, vhi, alo, ahi = -vlim, vlim, -alim, alim
    relaxed = bool(kb)
    if relaxed:  # the brake's own extremes, its ends known to the breakpoints' resolution (a jerk phase's end a, J tres)
        r = 1 + LIMIT_RTOL
        vlo, vhi, alo, ahi = env[0] * r - A * tres, env[1] * r + A * tres, env[2] * r - J * tres, env[3] * r + J * tres
    for w, c3, c2, c1, c0 in zip(widths, c[0::4], c[1::4], c[2::4], c[3::4]):
        a = c2 + c2
        if relaxed and k >= kb:
            # (where the piece starts: the previous one's end and its own start, which differ by the rounding of the
            # breakpoints, ~A tres: a brake that ends at vmax may leave the next piece a rounding beyond it)
            if -vlim <= ve <= vlim and -alim <= ae <= alim and -vlim <= c1 <= vlim and -alim <= a <= alim:
                relaxed = False  # inside the limits (after the brake and the profile's first phases): they hold from here
                vlo, vhi, alo, ahi = -vlim, vlim, -alim, alim
            else:  # coming back after the brake: no farther out than where this piece starts
                r = 1 + LIMIT_RTOL
                vlo, vhi = min(-vlim, ve * r, c1 * r), max(vlim, ve * r, c1 * r)
                alo, ahi = min(-alim, ae * r, a * r), max(alim, ae * r, a * r)
        if not (-ptol <= c0 - pe <= ptol and -vtol <= c1 - ve <= vtol and -atol <= a - ae <= atol):
            if not k:
                return "start state"
            return (f"state jumps at piece {k} by ({(c0 - pe) / pscale:.3g}, {(c1 - ve) / V:.3g}, {(a - ae) / A:.3g}) "
                    f"relative to the position scale, vmax, amax")
        if not -jlim <= c3 <= jlim:
            return f"jerk {6 * c3 / J:.6g} times jmax"
        pe = c0 + w * (c1 + w * (c2 + w * c3))
        ve = c1 + w * (a + 3 * w * c3)
        ae = a + 6 * w * c3
        if not (vlo <= c1 <= vhi and vlo <= ve <= vhi and alo <= a <= ahi and alo <= ae <= ahi):
            return f"velocity {max(abs(c1), abs(ve)) / V:.6g} times vmax or acceleration {max(abs(a), abs(ae)) / A:.6g} times amax"
        if c3 != 0.0:
            tv = -c2 / (3 * c3)
            if 0.0 < tv < w:
                vx = c1 + tv * (a + 3 * tv * c3)
                if not vlo <= vx <= vhi:
                    return f"velocity {vx / V:.6g} times vmax inside piece {k}"
        k += 1
    if not (-ptol <= pe - pf <= ptol and -vtol <= ve - vf <= vtol and -atol <= ae - af <= atol):
        return (f"end state misses by ({(pe - pf) / pscale:.3g}, {(ve - vf) / V:.3g}, {(ae - af) / A:.3g}) relative to "
                f"the position scale, vmax, amax")
    return None
