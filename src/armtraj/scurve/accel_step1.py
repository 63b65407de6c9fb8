"""Step 1 with boundary accelerations (:func:`step1`, :func:`step1_axes`): every time-optimal-type profile of one
axis, in knots:

- *cruise*: the fastest change ``(v0, a0) -> (V, 0)``, a cruise at ``V``, the
  fastest change ``(V, 0) -> (vf, af)`` (Ruckig's UDDU with VEL, closed form);
- *three ramps* ``a0 -> a1 -> a2 -> af`` (jerk ``+J, -J, +J``) with a hold at
  ``a1 = A``, at ``a2 = -A``, at both or at none (ACC0, ACC1, ACC0_ACC1,
  NONE): the velocity equation fixes one unknown in closed form, and the
  position equation is one equation in the other, whose roots are bracketed
  on a grid (denser at the ends, where the branches of the velocity equation
  meet) and refined (regula falsi, Illinois rule) until the position
  misses the distance by at most 1e-14 of it, or to the last bit.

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
1e-12); :func:`armtraj.scurve` checks the assembled motion again.

Plain Python floats for each profile (the equations are the ramp formulas
above, so no SymPy layer is needed here); the scans' grids are integrated in
numpy batches, every axis of a plan at once (:func:`step1_axes`,
:func:`step2_axes`), with the same operations in the same order as
:func:`integrate`, so the same floats and the same brackets.
"""

from __future__ import annotations

import math

import numpy as np

from .accel_profiles import (fastest_state_change, is_valid_profile, position_after, positions_after, ramps_position,
                             ramps_through)
from .accel_scans import ENDS, cosine_spacing, real_quadratic_roots, refine_root


def _where_square_between(lo, hi, qlo, qhi):
    """Sub-intervals of ``[lo, hi]`` where ``qlo <= x^2 <= qhi``."""
    qlo = max(qlo, 0.0)
    if qhi < qlo:
        return []
    r0, r1 = math.sqrt(qlo), math.sqrt(qhi)
    out = []
    for a, b in ((-r1, -r0), (r0, r1)):
        a, b = max(a, lo), min(b, hi)
        if b > a:
            out.append((a, b))
    return out


def three_ramps(fam, x, sgn, C, v0, a0, vf, af, A, J):
    """Phases of the three ramps ``a0 -> a1 -> a2 -> af`` at the scanned knot ``x``: no hold (``fam`` 0; ``a1 = x``,
    ``a1^2 - a2^2 = C``, ``a2`` of sign ``sgn``), a hold at ``a1 = A`` (1; ``a2 = x``) or at ``a2 = -A`` (2; ``a1 = x``),
    the hold from the velocity equation."""
    return ramps_through(*three_ramps_knots(fam, x, sgn, C, v0, a0, vf, af, A, J), J)


def three_ramps_knots(fam, x, sgn, C, v0, a0, vf, af, A, J):
    """:func:`three_ramps` as its acceleration knots and holds (the arguments of ``ramps_through``)."""
    if fam == 0:
        a2 = min(max(sgn * math.sqrt(max(x * x - C, 0.0)), -A), x, af)
        return [a0, max(x, a0), a2, af], [0.0, 0.0]
    if fam == 1:
        a2 = min(max(x, -A), A, af)
        t2 = (vf - v0 - (2 * A * A - a0 * a0 - 2 * a2 * a2 + af * af) / (2 * J)) / A
        return [a0, A, a2, af], [max(t2, 0.0), 0.0]
    a1 = min(max(x, a0, -A), A)
    t6 = -(vf - v0 - (2 * a1 * a1 - a0 * a0 - 2 * A * A + af * af) / (2 * J)) / A
    return [a0, a1, -A, af], [0.0, max(t6, 0.0)]


def three_ramps_np(fam, x, sgn, C, v0, a0, vf, af, A, J):
    """:func:`three_ramps` elementwise (every argument but ``A, J`` an array): its phases ``[(jerk, dt)]``, a hold's
    jerk the float 0.0. The same operations in the same order, so the same floats."""
    k1 = up = np.maximum(x, a0)  # no hold
    k2 = np.minimum(np.minimum(np.maximum(sgn * np.sqrt(np.maximum(x * x - C, 0.0)), -A), x), af)
    b, c = fam == 1.0, fam == 2.0
    if b.any():  # a hold at a1 = A
        a2 = np.minimum(np.minimum(np.maximum(x, -A), A), af)
        t2 = (vf - v0 - (2 * A * A - a0 * a0 - 2 * a2 * a2 + af * af) / (2 * J)) / A
        k1, k2, h1 = np.where(b, A, k1), np.where(b, a2, k2), np.where(b, np.maximum(t2, 0.0), 0.0)
    else:
        h1 = 0.0
    if c.any():  # a hold at a2 = -A
        a1 = np.minimum(np.maximum(up, -A), A)
        t6 = -(vf - v0 - (2 * a1 * a1 - a0 * a0 - 2 * A * A + af * af) / (2 * J)) / A
        k1, k2, h2 = np.where(c, a1, k1), np.where(c, -A, k2), np.where(c, np.maximum(t6, 0.0), 0.0)
    else:
        h2 = 0.0
    return _ramp_phases(a0, k1, k2, af, h1, h2, J)


def _ramp_phases(a0, k1, k2, af, h1, h2, J):
    """The phases of the ramps ``a0 -> k1 -> k2 -> af`` with the holds ``h1``, ``h2`` at ``k1``, ``k2`` (as
    :func:`armtraj.scurve.accel_profiles.ramps_through`)."""
    ph = []
    for i, (lo, hi) in enumerate(((a0, k1), (k1, k2), (k2, af))):
        if i:
            ph.append((0.0, h1 if i == 1 else h2))
        d = hi - lo
        # (+J where d >= 0, else -J: only a ramp of length zero, d = -0.0, takes -J here, the same floats after it)
        ph.append((np.copysign(J, d), np.abs(d) / J))
    return ph


def _up_candidates(D, v0, a0, vf, af, V, A, J):
    """Step 1 of the "up" direction, unchecked: ``(head, scans, tail)``. ``head``: the cruise at ``+V`` (phases);
    ``scans``: the three-ramp families' intervals ``(fam, sgn, lo, hi, C)`` of the scanned knot (see
    :func:`three_ramps`), scanned by :func:`_scan_three_ramps`; ``tail``: the profiles with holds at ``A`` and ``-A``."""
    head, scans, tail = [], [], []
    c1, c2 = fastest_state_change(v0, a0, V, 0.0, A, J), fastest_state_change(V, 0.0, vf, af, A, J)
    # the cruise at +V (a change of length zero has either direction)
    if c1 and c2 and (c1[0][0] > 0.0 or sum(t for _, t in c1) == 0.0) and (c2[0][0] < 0.0 or sum(t for _, t in c2) == 0.0):
        r1, r2 = position_after(v0, a0, c1), position_after(V, 0.0, c2)
        if r1 is not None and r2 is not None:
            t4 = (D - r1 - r2) / V
            if t4 >= 0.0:
                head.append(c1 + [(0.0, t4)] + c2)

    C = J * (vf - v0) + 0.5 * (a0 * a0 - af * af)
    top = min(A, _knot_bound(V, J, a0, af))
    for sgn in (1.0, -1.0):  # no hold: a1^2 - a2^2 = C
        if sgn > 0:
            m = min(af, A)
            ivs = _where_square_between(max(a0, 0.0), top, C, C + m * m) if m >= 0.0 else []
        else:
            ivs = _where_square_between(max(a0, -A), top, C + (af * af if af < 0.0 else 0.0), C + A * A)
        scans += [(0, sgn, lo, hi, C) for lo, hi in ivs]
    if a0 <= A:  # hold at a1 = A
        qb = (2 * A * A - a0 * a0 + af * af - 2 * J * (vf - v0)) / 2
        scans += [(1, 0.0, lo, hi, C) for lo, hi in _where_square_between(-A, min(A, af), qb, A * A)]
    if af >= -A:  # hold at a2 = -A
        qc = (2 * J * (vf - v0) + a0 * a0 + 2 * A * A - af * af) / 2
        scans += [(2, 0.0, lo, hi, C) for lo, hi in _where_square_between(max(a0, -A), A, qc, A * A)]

    if a0 <= A and af >= -A:  # holds at A and -A: t2 = t6 + r / A, the position quadratic in t6
        tail += _double_holds(D, v0, a0, vf, af, A, J)
    return head, scans, tail


def _knot_bound(V, J, a0, af):
    """A bound (with a margin of 2 sqrt(2)) on the first knot ``a1`` of the three ramps ``a0 -> a1 -> a2 -> af``
    without holds (jerk ``+J, -J, +J``) of a profile that keeps ``|v| <= V``.

    While ``a > 0`` the velocity rises: up from ``max(a0, 0)`` to ``a1`` and down to ``max(a2, 0)`` it gains
    ``(2 a1^2 - max(a0, 0)^2 - max(a2, 0)^2) / (2 J)``, and ``a2 <= af`` where ``a2 > 0``: at least
    ``(2 a1^2 - a0^2 - af^2) / (2 J)``, at most ``2 V``, so ``a1^2 <= 2 V J + (a0^2 + af^2) / 2`` (a knot
    ``a1 < 0`` lies between ``a0`` and 0). The scan of ``a1`` ends at this bound where it is below ``A``: with ``A``
    far beyond what ``V`` and ``J`` allow (``amax`` 1e6 times ``jmax``) its grid spread over ``[a0, A]`` put the two
    roots of a blocked interval's ends between two of its points (issue 18).
    """
    return 2.0 * math.sqrt(4.0 * V * J + a0 * a0 + af * af)


def _double_holds(D, v0, a0, vf, af, A, J):
    """The profiles ``a0 -> A -> -A -> af`` with a hold ``t2`` at ``A`` and ``t6`` at ``-A`` (Ruckig's ACC0_ACC1)
    that reach ``vf`` and cover ``D``: the velocity equation gives ``t2 = t6 + c`` (the ramp from ``A`` to ``-A``
    gains no velocity), and the position is the quadratic ``A t6^2 + (2 w + A d3) t6 + k`` (``w`` the velocity at the
    end of the first hold less ``A t6``, ``d3 = 2 A / J`` the middle ramp): its roots ``t6 >= max(0, -c)``."""
    c = (vf - v0 - (af * af - a0 * a0) / (2 * J)) / A
    d1, d3, d5 = (A - a0) / J, 2 * A / J, (af + A) / J
    v1 = v0 + (A * A - a0 * a0) / (2 * J)
    p1 = d1 * (v0 + d1 * (0.5 * a0 + d1 * J / 6))
    w = v1 + A * c
    k = (p1 + c * (v1 + 0.5 * A * c) + w * (d3 + d5) + d3 * d3 * (0.5 * A - d3 * J / 6)
         + d5 * d5 * (d5 * J / 6 - 0.5 * A) - D)
    lo = max(0.0, -c)
    return [ramps_through([a0, A, -A, af], [t6 + c, t6], J)
            for t6 in real_quadratic_roots(A, 2 * w + A * d3, k) if t6 >= lo]


def _scan_three_ramps(problems):
    """The three-ramp families of :func:`_up_candidates`'s scans for several problems ``(D, v0, a0, vf, af, A, J, scans)`` at
    once: per problem the phases at each root, in the order of its scans and along each. Every interval's grid (64
    points, :func:`scan_grid`; a row of one array, repeated points kept) is integrated in one batch
    (:func:`three_ramps_np`, :func:`positions_after`); a root is a grid point where the position is exactly reached, or
    between neighbours of opposite signs, refined on the scalar profile (:func:`refine_root`)."""
    rows = [(fam, sgn, lo, hi, C, D, v0, a0, vf, af, A, J) for D, v0, a0, vf, af, A, J, scans in problems
            for fam, sgn, lo, hi, C in scans]
    found = [[] for _ in problems]
    if not rows:
        return found
    owner = [i for i, pr in enumerate(problems) for _ in pr[7]]
    fam, sgn, LO, HI, C, D, v0, a0, vf, af, A, J = np.array(rows).T[:, :, None]
    W = HI - LO
    X = np.concatenate([LO + (W * 0.5) * cosine_spacing(64), LO + W * ENDS, HI - W * ENDS], axis=1)
    X = np.sort(np.minimum(np.maximum(X, LO), HI), axis=1)
    # each row's constants repeated along its grid (one array op): contiguous operands are twice as fast as a
    # broadcast column here, and elementwise the floats are the same
    fam, sgn, C, D, v0, a0, vf, af, A, J = np.repeat(
        np.array([fam, sgn, C, D, v0, a0, vf, af, A, J]), X.shape[1], axis=2)
    F = positions_after(v0, a0, three_ramps_np(fam, X, sgn, C, v0, a0, vf, af, A, J))[0] - D
    zero = F == 0.0
    zero[:, 1:] &= X[:, 1:] != X[:, :-1]  # (a repeated point once)
    fa, fb = F[:, :-1], F[:, 1:]
    hit = zero.copy()
    hit[:, :-1] |= (fa != 0.0) & (fb != 0.0) & ((fa < 0.0) != (fb < 0.0))
    r, k = np.nonzero(hit)
    for r, k in zip(r.tolist(), k.tolist()):
        fm, sg, _, _, Cs, Ds, v0s, a0s, vfs, afs, As, Js = rows[r]
        if zero[r, k]:
            x = float(X[r, k])
        else:
            def f(x, a=(sg, Cs, v0s, a0s, vfs, afs, As, Js), fm=fm, D=Ds, v0=v0s, a0=a0s, J=Js):
                e = ramps_position(v0, a0, *three_ramps_knots(fm, x, *a), J)
                return None if e is None else e - D
            x = refine_root(f, float(X[r, k]), float(X[r, k + 1]), float(F[r, k]), float(F[r, k + 1]), 1e-14 * abs(Ds))
        found[owner[r]].append(three_ramps(fm, x, sg, Cs, v0s, a0s, vfs, afs, As, Js))
    return found


def step1(D, v0, a0, vf, af, V, A, J):
    """Every time-optimal-type profile of one axis: sorted ``[(T, phases), ...]`` (phases ``[(jerk, dt)]``).

    Both directions (the "down" profiles are the "up" ones of the mirrored
    problem, their jerks negated back); each checked to reach ``(D, vf, af)``
    within the limits. :func:`step1_axes` does several axes at once.
    """
    return step1_axes([(D, v0, a0, vf, af, V, A, J)])[0]


def step1_axes(axes):
    """:func:`step1` of each axis ``(D, v0, a0, vf, af, V, A, J)`` in ``axes``, their scans in one batch."""
    ds = (1.0, -1.0)
    parts = [[_up_candidates(d * D, d * v0, d * a0, d * vf, d * af, V, A, J) for d in ds] for D, v0, a0, vf, af, V, A, J in axes]
    found = _scan_three_ramps([(d * D, d * v0, d * a0, d * vf, d * af, A, J, pt[1])
                      for (D, v0, a0, vf, af, V, A, J), pts in zip(axes, parts) for d, pt in zip(ds, pts)])
    res = []
    for i, ((D, v0, a0, vf, af, V, A, J), pts) in enumerate(zip(axes, parts)):
        out = []
        for d, (head, _, tail), mid in zip(ds, pts, found[2 * i:2 * i + 2]):
            for ph in head + mid + tail:
                ph = [(d * j, t) for j, t in ph]
                if is_valid_profile(ph, D, v0, a0, vf, af, V, A):
                    out.append((sum(t for _, t in ph), ph))
        out.sort(key=lambda x: x[0])
        res.append(out)
    return res
