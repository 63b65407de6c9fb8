"""Craig's via-point LSPB of every axis at once (Craig Sec. 7.3): line velocities, blends, and where they fail.

Every function below plans all axes at once: positions ``P`` are ``(m, n)``, the blend
accelerations ``A`` are ``(n,)``, and each axis's plan is Craig's, elementwise. Where an axis
does not fit, the functions do not raise: they report, per axis, the first segment that fails
(``fail``, -1 where none) and why (``why``, one of the codes below), so the caller can name the
axis and segment, and min_amax can check (with fake waypoints: bisect) all axes in one pass.
"""

from __future__ import annotations

import numpy as np

from .derived import derived


#: Relative tolerance (of the total duration, or of a segment duration) for blend fits and time merging.
FIT_TOL = 1e-10


TWO_POINT, END_BLEND, BLENDS_OVERLAP, STALLED, NO_CONVERGENCE = 1, 2, 3, 4, 5


def record_failure(failure, mask, segment, code):
    """Record failure ``code`` at ``segment`` (an int, or ``(n,)``) for the axes of ``mask`` without one yet.

    ``failure`` is ``None`` (no axis has failed) or ``(fail (n,), why (n,))``; returns the updated pair.
    """
    if failure is None:
        failure = (np.full(mask.size, -1), np.zeros(mask.size, dtype=np.int8))
    fail, why = failure
    new = mask & (fail < 0)
    fail[new] = segment if np.ndim(segment) == 0 else segment[new]
    why[new] = code
    return failure


def line_velocities(times, td, P, A):
    """Craig's linear velocities ``(m-1, n)`` and end-blend durations of every axis, without the fit check.

    Returns ``(vel, t_ends, failure)``: ``t_ends`` ``(2, n)`` are the durations of the
    first and last blends; ``failure`` (see :func:`record_failure`) marks the axes whose end blend is not
    real (``|a| < 2 |dp| / T_d^2``, Craig eq. 7.25; two points: ``4 |dp| / T^2``, eq. 7.19).
    """
    m = P.shape[0]
    dist = P[1:] - P[:-1]
    failure = None
    if m == 2:
        D, T = np.abs(dist[0]), td[0]
        att = A * T**2
        disc = att - 4 * D  # Craig eq. 7.19: a real blend needs A >= 4 D / T^2
        if np.minimum.reduce(disc) > 0:  # the usual case: every blend real, none at the limit
            tb = derived("two_point")(D, T, A)
        else:  # where the radicand is 0 (or, infeasible, below) the blends meet in the middle
            bad = disc < -FIT_TOL * att
            if bad.any():
                failure = record_failure(None, bad, 0, TWO_POINT)
            real = disc > 0
            tb = np.where(real, derived("two_point")(np.where(real, D, 0.0), T, A), T / 2)
        return (np.sign(dist[0]) * A * tb)[None], np.stack([tb, tb]), failure
    vel = dist / td[:, None]  # interior segments: the line joins the two via points (Craig eq. 7.20)
    ends = slice(None, None, m - 2)  # rows 0 and m - 2: the special first and last segments (Craig
    D, T = np.abs(dist[ends]), td[ends][:, None]  # eqs. 7.24-7.31), both at once
    att = A * T**2
    disc = att - 2 * D  # the radicand exactly as the lambdified expressions compute it
    if np.minimum.reduce(disc, axis=None) > 0:  # the usual case: every end blend real, none filling its segment
        t1, v1 = derived("end_blend")(D, T, A)
    else:
        bad = disc < -FIT_TOL * att
        if bad.any():
            failure = record_failure(record_failure(None, bad[0], 0, END_BLEND), bad[1], m - 2, END_BLEND)
        real = disc > 0  # else the blend takes the whole segment
        t1, v1 = derived("end_blend")(np.where(real, D, 0.0), T, A)
        t1, v1 = np.where(real, t1, T), np.where(real, v1, A * T)
    vel[ends] = np.sign(dist[ends]) * v1
    return vel, t1, failure


def plan_blends(times, td, P, A):
    """Craig's via-point LSPB of every axis through positions ``P`` ``(m, n)`` with blend accelerations ``A`` ``(n,)``.

    Returns ``(vel (m-1, n), tb (m, n), acc (m, n), half (m, n), failure)``: linear velocity of
    every segment, blend duration at every point (the end blends lie inside the first and last
    segments, the interior ones are centred on the via times), the signed blend acceleration,
    the part of each blend that lies in each of its segments (``tb / 2``; the whole ``tb`` for the
    end blends), and the axes that do not fit (:func:`record_failure`: the first segment that fails and
    why; ``None`` when every axis fits).
    """
    vel, t_ends, failure = line_velocities(times, td, P, A)
    m, n = P.shape
    tb = np.empty((m, n))
    tb[0], tb[-1] = t_ends[0], t_ends[1]
    if m == 2:  # Craig eq. 7.19: accelerate towards the end point, then brake; the blends always fit
        acc = np.sign(P[1] - P[0]) * A
        return vel, tb, np.stack([acc, -acc]), tb, failure
    dv = vel[1:] - vel[:-1]
    tb[1:-1] = np.abs(dv) / A  # Craig eq. 7.22: t_k = (v_kl - v_jk) / a_k, a_k = sgn(v_kl - v_jk) |a|
    acc = np.sign(np.concatenate([vel[:1], dv, vel[-1:]])) * A
    acc[-1] = -acc[-1]  # the arm brakes to rest at the end point
    # the blends must fit inside each segment (Craig eqs. 7.23, 7.27, 7.31: linear durations >= 0)
    half = tb * 0.5
    half[0], half[-1] = tb[0], tb[-1]
    tdc = td[:, None]
    bad = tdc - half[:-1] - half[1:] < -FIT_TOL * tdc
    if np.logical_or.reduce(bad, axis=None):
        failure = record_failure(failure, bad.any(axis=0), np.argmax(bad, axis=0), BLENDS_OVERLAP)
    return vel, tb, acc, half, failure


def failure_reason(why, s, times, p, tb):
    """The words for failure ``why`` at segment ``s`` of one axis (positions ``p``, blend durations ``tb``)."""
    D, T = abs(float(p[s + 1] - p[s])), float(times[s + 1] - times[s])
    if why == TWO_POINT:
        return f"the two blends need |a| >= 4 |dp| / T^2 = {4 * D / T / T:.6g}"
    if why == END_BLEND:
        return f"the end blend needs |a| >= 2 |dp| / T_d^2 = {2 * D / T / T:.6g}"
    if why == BLENDS_OVERLAP:
        m = p.size
        left = tb[s] if s == 0 else tb[s] / 2
        right = tb[s + 1] if s + 1 == m - 1 else tb[s + 1] / 2
        return f"its blends last {left + right:.6g} s, longer than the segment ({T:.6g} s)"
    if why == STALLED:
        return "no pseudo via points exist with a real end blend (Newton's method stalled)"
    return "no pseudo via points found (Newton's method did not converge)"
