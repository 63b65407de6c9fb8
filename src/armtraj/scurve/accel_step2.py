"""Step 2 with boundary accelerations (:func:`step2`, :func:`step2_axes`): a profile of one axis of a given
duration.

Step 1 (:func:`step1`) keeps every profile that reaches the target state within
the limits; their durations are the axis' minimum and the ends of its blocked
intervals. Step 2 (:func:`step2`) finds a profile of a given duration ``T``:
a cruise at any velocity ``vc`` between the two fastest changes; else three
ramps with one hold of any length ``h`` (per sign pattern of the ramps the
duration equation is linear and the velocity equation quadratic in the
knots: closed form), or with two holds, one knot at a limit. Near an
extremal duration a family's feasible range shrinks to a point: the scans add
points at geometric distances from the step-1 profiles' knots and holds.
Every profile returned is integrated and checked (end state, limits at
1e-12); :func:`armtraj.scurve` checks the assembled motion again. A plan's
held-back axes (:func:`step2_axes`) first try a cruise from a coarse scan,
one point at a time (:func:`coarse_cruise`: the cruise's position is monotone
enough in its velocity that a few points and the anchors bracket its root on
all but about 1 axis in 500 of the fuzz draws); only the axes it misses get
the fine scans, in one batch. The step does not set the duration (step 1
does), so this changes no duration, only which valid profile an axis takes
where several have it.

Plain Python floats for each profile (the equations are the ramp formulas
above, so no SymPy layer is needed here); the scans' grids are integrated in
numpy batches, every axis of a plan at once (:func:`step1_axes`,
:func:`step2_axes`), with the same operations in the same order as
:func:`integrate`, so the same floats and the same brackets.
"""

from __future__ import annotations

import numpy as np

from .accel_profiles import (cruise_position, extremes, fastest_state_change, fastest_state_change_np, is_valid_profile,
                             position_after, positions_after, ramps_position, ramps_through)
from .accel_scans import bracketed_roots, real_quadratic_roots, refine_root, roots_of, scan_grids


def _hold_knots(v0, a0, vf, af, A, J, T, h, at):
    """``{(pattern, k): (a1, a2)}``: three ramps ``a0 -> a1 -> a2 -> af`` and a hold ``h`` at ``a1`` (``at == 0``) or
    ``a2`` taking ``T`` and ending at ``vf``; per sign pattern of the ramps the duration is linear in the knots and
    the velocity quadratic (fitted exactly from three evaluations)."""
    R = J * (T - h)
    out = {}
    if R < 0.0:
        return out
    tol = 1e-12 * (A + abs(a0) + abs(af))
    for s1 in (1.0, -1.0):
        for s2 in (1.0, -1.0):
            for s3 in (1.0, -1.0):
                if s1 == s2 == s3:
                    continue
                rhs = R + s1 * a0 - s3 * af  # (s1 - s2) a1 + (s2 - s3) a2 = rhs
                if s2 != s3:
                    def knots(x, s1=s1, s2=s2, s3=s3, rhs=rhs):
                        return x, (rhs - (s1 - s2) * x) / (s2 - s3)
                else:
                    def knots(x, s1=s1, s2=s2, s3=s3, rhs=rhs):
                        return (rhs - (s2 - s3) * x) / (s1 - s2), x
                ys = []
                for x in (-1.0, 0.0, 1.0):
                    a1, a2 = knots(x)
                    dv = (s1 * (a1 * a1 - a0 * a0) + s2 * (a2 * a2 - a1 * a1) + s3 * (af * af - a2 * a2)) / (2 * J)
                    ys.append(dv + (a1 if at == 0 else a2) * h - (vf - v0))
                c2, c1 = (ys[2] - 2 * ys[1] + ys[0]) / 2, (ys[2] - ys[0]) / 2
                k = 0
                for x in sorted(real_quadratic_roots(c2, c1, ys[1])):  # branch k: the k-th valid root in this pattern
                    a1, a2 = knots(x)
                    if (s1 * (a1 - a0) >= -tol and s2 * (a2 - a1) >= -tol and s3 * (af - a2) >= -tol
                            and abs(a1) <= A * (1 + 1e-12) and abs(a2) <= A * (1 + 1e-12)):
                        out[(s1, s2, s3, k)] = (min(max(a1, -A), A), min(max(a2, -A), A))
                        k += 1
    return out


def _cruise_anchors(v0, a0, vf, V, extremals):
    """The cruise scan's anchors: the limits, the boundary velocities and the extremal profiles' peak velocities
    (near them the feasible cruises lie)."""
    peaks = [V, -V, v0, vf]
    for _, ph in extremals:
        lo, hi = extremes(v0, a0, ph)[:2]
        peaks += (lo, hi)
    return peaks


def cruise_scans(problems):
    """Step 2's cruise scans of several problems ``(D, v0, a0, vf, af, V, A, J, T, extremals)`` in one batch: per
    problem ``(xs, fs, hits)``, the grid of cruise velocities (:func:`scan_grids`, 96 points and the anchors of
    :func:`_cruise_anchors`), the position residuals there (0.0 where undefined) and :func:`bracketed_roots`' brackets."""
    V = np.array([pr[5] for pr in problems])
    X, lens = scan_grids(-V, V, 96, [_cruise_anchors(v0, a0, vf, V, ext) for D, v0, a0, vf, af, V, A, J, T, ext in problems])
    D, v0, a0, vf, af, A, J, T = np.repeat(np.array([[pr[k] for pr in problems] for k in (0, 1, 2, 3, 4, 6, 7, 8)]),
                                           lens, axis=1)  # (one repeat of every column)
    f1, s1, t11, th1, t13 = fastest_state_change_np(v0, a0, X, 0.0, A, J)
    f2, s2, t21, th2, t23 = fastest_state_change_np(X, 0.0, vf, af, A, J)
    t4 = T - (t11 + th1 + t13) - (t21 + th2 + t23)
    p, none = positions_after(v0, a0, [(s1 * J, t11), (0.0, th1), (-s1 * J, t13), (0.0, t4), (s2 * J, t21), (0.0, th2),
                                  (-s2 * J, t23)])
    none = none | ~(f1 & f2) | (t4 < 0.0)
    fs = np.where(none, 0.0, p - D)
    ends = np.cumsum(lens)
    last = np.zeros(len(X), dtype=bool)
    last[ends - 1] = True
    hits = bracketed_roots(fs, none, last)
    xl, fl = X.tolist(), fs.tolist()
    out, h, start = [], 0, 0
    for end in ends.tolist():
        mine = []
        while h < len(hits) and hits[h][0] < end:
            mine.append((hits[h][0] - start, hits[h][1]))
            h += 1
        out.append((xl[start:end], fl[start:end], mine))
        start = end
    return out


def step2_axes(problems):
    """:func:`step2` of each axis ``(D, v0, a0, vf, af, V, A, J, T, extremals)`` in ``problems``: first a cruise from
    a coarse scan (:func:`coarse_cruise`, which finds one on nearly every axis), else every family on the fine
    cruise scans of the axes left (:func:`cruise_scans`, in one batch)."""
    out, retry = [], []
    for i, pr in enumerate(problems):
        out.append(coarse_cruise(*pr))
        if out[-1] is None:
            retry.append(i)
    if retry:
        for i, sc in zip(retry, cruise_scans([problems[i] for i in retry])):
            out[i] = step2(*problems[i], scan=sc)
    return out


def coarse_cruise(D, v0, a0, vf, af, V, A, J, T, extremals):
    """A cruise profile of one axis that takes ``T`` and covers ``D`` (step 2's first family), from a coarse scan, or
    None (then :func:`step2` on the fine scan).

    The cruise velocities scanned in increasing order are 0 and the anchors
    of the fine scan (the limits, the boundary velocities, the extremal
    profiles' peaks): the position reached is evaluated one point at a time,
    and the first sign change (or exact zero) whose root is a valid profile
    is returned (the root refined until the position misses ``D`` by at most
    1e-14 of ``|D|``, or to the last bit). The fine scan adds points near the
    anchors and the ends for the rare axis whose feasible cruises lie in a
    sliver that these points straddle (4 axes in 2287 of the fuzz draws; with
    six Chebyshev points more, 13, and more evaluations).
    """
    def res(vc):
        r = cruise_position(v0, a0, vc, vf, af, A, J, T)
        return None if r is None else r - D

    ftol = 1e-14 * abs(D)  # (of the distance alone: the motion's own checks are relative to more, V T too)
    xs = sorted({x for x in [0.0] + _cruise_anchors(v0, a0, vf, V, extremals) if -V <= x <= V})
    px = pf = None
    for x in xs:
        f = res(x)
        if f is None:
            px = pf = None
            continue
        if f == 0.0:
            root = x
        elif pf is not None and pf != 0.0 and (pf < 0.0) != (f < 0.0):
            root = refine_root(res, px, x, pf, f, ftol)
        else:
            root = None
        if root is not None:
            c1, c2 = fastest_state_change(v0, a0, root, 0.0, A, J), fastest_state_change(root, 0.0, vf, af, A, J)
            if c1 is not None and c2 is not None:
                t4 = T - sum(t for _, t in c1) - sum(t for _, t in c2)
                ph = c1 + [(0.0, t4)] + c2
                if t4 >= 0.0 and is_valid_profile(ph, D, v0, a0, vf, af, V, A):
                    return ph
        px, pf = x, f
    return None


def step2(D, v0, a0, vf, af, V, A, J, T, extremals, scan=None):
    """A profile ``[(jerk, dt)]`` of one axis that takes exactly ``T`` and covers ``D``, or None.

    ``extremals``: :func:`step1`'s profiles (their knots and holds anchor the
    scans). Families in turn (module docstring): a cruise at ``vc``; three ramps
    with one hold ``h``; three ramps with two holds, one knot at a limit.
    ``scan``: the cruise scan if done already (:func:`cruise_scans`).
    """
    knots, holds = [0.0, A, -A], []
    for _, ph in extremals:
        a = a0
        for j, dt in ph:
            a += j * dt
            knots.append(a)
            if j == 0.0 and dt > 0.0:
                holds.append(dt)

    def cruise(vc):
        c1, c2 = fastest_state_change(v0, a0, vc, 0.0, A, J), fastest_state_change(vc, 0.0, vf, af, A, J)
        if c1 is None or c2 is None:
            return None
        t4 = T - sum(t for _, t in c1) - sum(t for _, t in c2)
        return None if t4 < 0.0 else c1 + [(0.0, t4)] + c2

    def res(ph):
        if ph is None:
            return None
        r = position_after(v0, a0, ph)
        return None if r is None else r - D

    if scan is None:
        scan = cruise_scans([(D, v0, a0, vf, af, V, A, J, T, extremals)])[0]
    xl, fl, hits = scan
    def cruise_res(vc):
        r = cruise_position(v0, a0, vc, vf, af, A, J, T)  # (res(cruise(vc)), the same float)
        return None if r is None else r - D

    for k, zero in hits:
        x = xl[k] if zero else refine_root(cruise_res, xl[k], xl[k + 1], fl[k], fl[k + 1])
        ph = cruise(x)
        if ph is not None and is_valid_profile(ph, D, v0, a0, vf, af, V, A):
            return ph
    for at in (0, 1):
        cache = {}

        def sols(h):
            if h not in cache:
                cache[h] = _hold_knots(v0, a0, vf, af, A, J, T, h, at)
            return cache[h]

        def prof(a1, a2, h):
            return ramps_through([a0, a1, a2, af], [h, 0.0] if at == 0 else [0.0, h], J)
        keys = [(s1, s2, s3, k) for s1 in (1.0, -1.0) for s2 in (1.0, -1.0) for s3 in (1.0, -1.0) for k in (0, 1)
                if not s1 == s2 == s3]
        for key in keys:
            def g(h, key=key):
                s = sols(h).get(key)
                return None if s is None else res(prof(s[0], s[1], h))
            for h in roots_of(g, 0.0, T, 64, holds):
                s = sols(h).get(key)
                if s is not None:
                    ph = prof(s[0], s[1], h)
                    if is_valid_profile(ph, D, v0, a0, vf, af, V, A):
                        return ph
    for fixed in (0, 1):
        for sig in (1.0, -1.0):
            def build(x, fixed=fixed, sig=sig):
                a1, a2 = (sig * A, x) if fixed == 0 else (x, sig * A)
                if a1 == a2:
                    return None
                ks = [a0, a1, a2, af]
                ramps = sum(abs(ks[i + 1] - ks[i]) for i in range(3)) / J
                dvr = sum(abs(ks[i + 1] - ks[i]) * (ks[i + 1] + ks[i]) for i in range(3)) / (2 * J)
                rest, need = T - ramps, (vf - v0) - dvr
                h2 = (need - a1 * rest) / (a2 - a1)
                h1 = rest - h2
                if h1 < -1e-15 * T or h2 < -1e-15 * T:
                    return None
                return ramps_through(ks, [max(h1, 0.0), max(h2, 0.0)], J)
            for x in roots_of(lambda x: res(build(x)), -A, A, 64, knots):
                ph = build(x)
                if ph is not None and is_valid_profile(ph, D, v0, a0, vf, af, V, A):
                    return ph
    return None
