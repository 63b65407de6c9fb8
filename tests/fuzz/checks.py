"""The fuzz's checks of a motion, each measured on the motion itself: :func:`motion_failures` (what
:func:`armtraj.check_motion` checks, vectorised over every piece and axis), :func:`exact_ratios` (the exact limit
ratios of a time-optimal motion along a polynomial path), :func:`interval_ratios` (on samples across every grid
interval, for a path that is not polynomial in ``s``) and :func:`dense_ratios` (on samples in time, for toppra's
motion). ``tests/fuzz/harness.py`` loads it by path (as it loads draws.py),
under the one name ``armtraj_fuzz_checks``; ``tests/fuzz/test_fuzz.py`` holds each to its reference.
"""

from __future__ import annotations

import math

import numpy as np

from armtraj.limits import check_motion
from armtraj.trajectory import Trajectory

#: Ruckig's own tolerances of the end state, and the limit tolerance of the issue.
STATE_RTOL, LIMIT_RTOL = 1e-8, 1e-12

#: The S-curve's states (start, end, every joint) within this of each quantity's scale (issue 18: 1e-10).
SCURVE_RTOL = 1e-10

#: The float resolution of a motion's absolute times, in units of ``eps * max(|t0|, |tf|)``: a piece's local time
#: is known only to it (its breakpoints are rounded to floats), so a quantity at an interior joint is known only to
#: its derivative's scale times this resolution (``jmax * 4 eps |t|`` for the acceleration). ``time_ulps`` of
#: :func:`motion_failures` adds that term to the joints' tolerance (the start and end states get none).
TIME_ULPS = 4.0


_QUANTITIES = ("position", "velocity", "acceleration", "jerk")
_TINY = np.finfo(float).tiny


def own_pieces(traj):
    """The motion's own polynomial pieces ``(c, x)``, exactly :meth:`armtraj.Trajectory.to_ppoly`'s ``(pp.c, pp.x)``
    (``c`` ``(degree + 1, pieces, axes)``, highest power first, local to each breakpoint ``x``): for an armtraj
    Trajectory read from it (views of its arrays, not to be written) without building scipy's ``PPoly``, whose own
    checks cost more than the fuzz's of a small motion; for any other motion, its ``to_ppoly()``.
    ``tests/fuzz/test_fuzz.py`` holds the two equal."""
    if type(traj) is Trajectory:
        return traj._coef.transpose(2, 0, 1), traj._breaks
    pp = traj.to_ppoly()
    return pp.c, pp.x


def motion_failures(traj, start=None, target=None, vmax=None, amax=None, jmax=None, state_rtol=STATE_RTOL,
                    limit_rtol=LIMIT_RTOL, continuity=3, pieces=None, time_ulps=0.0):
    """What :func:`armtraj.check_motion` checks, with its verdicts and messages, on pieces of degree <= 3 in one
    vectorised pass over every piece and axis (a motion of higher degree goes to ``check_motion`` itself);
    ``(failures, scale)``, the scale ``(4,)`` of p, v, a, jerk.

    The pieces are the motion's own (:func:`own_pieces`, exact; or ``pieces``, a PPoly ``(c, x)`` pair): the
    start and end states against ``start`` and ``target``, the jumps of the first ``continuity`` of p, v, a at
    every joint, and the exact peaks of ``|v|`` (both ends and the vertex of the quadratic on every piece),
    ``|a|`` (both ends: it is linear) and ``|jerk|`` (constant) against the limits, each tolerance relative to
    the quantity's scale (the largest of the motion's peak, the given states and the limits), as check_motion.
    ``time_ulps`` (e.g. :data:`TIME_ULPS`): at the joints, each quantity's tolerance is ``state_rtol`` of its scale
    plus its derivative's scale times the resolution of the times, ``time_ulps * eps * max(|t0|, |tf|)`` (0: none).
    Every measure is one array operation over all pieces, axes and quantities; the messages are written only for
    the checks that fail. ``tests/fuzz/test_fuzz.py`` holds the two to the same verdicts on right and wrong motions.
    """
    c, x = pieces if pieces is not None else own_pieces(traj)
    if c.shape[0] > 4:
        check = check_motion(traj, start=start, target=target, vmax=vmax, amax=amax, jmax=jmax,
                             state_rtol=state_rtol, limit_rtol=limit_rtol, continuity=continuity)
        return list(check.failures), check.scale
    m, n = c.shape[1:]
    # NaN compares False: it would pass every check below (one sum first: finite unless something is not, or overflows)
    if not math.isfinite(c.sum() + x.sum()) and not (np.isfinite(c).all() and np.isfinite(x).all()):
        return [f"the motion is not finite: {int(np.sum(~np.isfinite(c)))} of its coefficients"], np.full(4, np.nan)
    if c.shape[0] < 4:
        c = np.concatenate([np.zeros((4 - c.shape[0], m, n)), c])
    a3, a2, a1, a0 = c
    h = (x[1:] - x[:-1])[:, None]
    # (p, v, a) at the start and the end of every piece: (3, m, n) each (the same expressions as check_motion's)
    ends = np.empty((2, 3, m, n))
    ends[0, 0], ends[0, 1], ends[0, 2] = a0, a1, 2.0 * a2
    ends[1, 0] = ((a3 * h + a2) * h + a1) * h + a0
    ends[1, 1] = (3.0 * a3 * h + 2.0 * a2) * h + a1
    ends[1, 2] = 6.0 * a3 * h + 2.0 * a2
    vertex = np.divide(-a2, 3.0 * a3, out=np.zeros((m, n)), where=a3 != 0.0)  # where |v| peaks inside the piece
    vertex = np.minimum(np.maximum(vertex, 0.0), h)
    mags = np.abs(ends)
    peaks = np.empty((4, n))
    peaks[0] = np.maximum(mags[0, 0].max(axis=0), mags[1, 0, -1])
    peaks[1] = np.maximum(mags[:, 1].max(axis=(0, 1)), np.abs((3.0 * a3 * vertex + 2.0 * a2) * vertex + a1).max(axis=0))
    peaks[2] = mags[:, 2].max(axis=(0, 1))
    peaks[3] = np.abs(a3).max(axis=0) * 6.0
    limits = np.full((3, n), np.inf)
    for k, lim in enumerate((vmax, amax, jmax)):
        if lim is not None:
            limits[k] = lim
    # the scale of each quantity: the largest of its peak, its given states and (v, a, jerk) its finite limits
    cands = np.zeros((4, 4))  # (the peaks are >= 0: a zero candidate changes no scale)
    cands[0] = peaks.max(axis=1)
    cands[1, 1:] = np.where(np.isfinite(limits), limits, -np.inf).max(axis=1)
    want, given = np.zeros((2, 3, n)), np.zeros((2, 3, 1))  # the start and end states given, and which
    for row, state in enumerate((start, target)):
        for k, v in enumerate(state or ()):
            want[row, k] = v
            given[row, k] = 1.0
    cands[2:, :3] = np.abs(want).max(axis=2)
    scale = np.maximum(cands.max(axis=0), _TINY)
    diff = np.abs(ends[[0, 1], :, [0, -1]] - want) * given  # (2, 3, n): the first piece's start, the last one's end
    worst = diff.max(axis=2)
    missed = worst > state_rtol * scale[:3]
    cont = min(continuity, 3) if m > 1 else 0
    if cont:
        jump = np.abs(ends[1, :cont, :-1] - ends[0, :cont, 1:])
        jumped = jump.max(axis=(1, 2))
        resolution = time_ulps * np.finfo(float).eps * max(abs(float(x[0])), abs(float(x[-1])))
        jump_tol = state_rtol * scale[:cont] + resolution * scale[1:cont + 1]
        broken = jumped > jump_tol
    over = peaks[1:] > limits * (1 + limit_rtol)
    failures = []
    if not (missed.any() or (cont and broken.any()) or over.any()):
        return failures, scale
    for row, k in zip(*np.nonzero(missed)):  # the messages, in check_motion's order
        failures.append(f"{('start', 'end')[row]} {_QUANTITIES[k]} misses by {worst[row, k]:.3g} on axis "
                        f"{int(np.argmax(diff[row, k]))} ({worst[row, k] / scale[k]:.3g} of its scale {scale[k]:.3g}; "
                        f"tolerance {state_rtol:g})")
    for k in np.flatnonzero(broken) if cont else ():
        j, axis = np.unravel_index(int(np.argmax(jump[k])), jump[k].shape)
        failures.append(f"{_QUANTITIES[k]} jumps by {jumped[k]:.3g} at t = {x[j + 1]:.6g} s on axis {axis} "
                        f"({jumped[k] / scale[k]:.3g} of its scale; tolerance {jump_tol[k] / scale[k]:.3g})")
    for k, axis in zip(*np.nonzero(over)):
        failures.append(f"{_QUANTITIES[k + 1]} limit exceeded on axis {axis}: peak {peaks[k + 1][axis]:.6g} against "
                        f"{limits[k][axis]:.6g} (ratio {peaks[k + 1][axis] / limits[k][axis]:.6g})")
    return failures, scale


def dense_ratios(timed, vmax, amax, n):
    """``(t, q, qd, qdd, ratios)`` on ``n`` samples in time; ratios: the largest ``|qd| / vmax`` and ``|qdd| / amax`` per axis."""
    t = np.linspace(timed.t0, timed.tf, n)
    q, qd, qdd = timed.evaluate(t)
    return t, q, qd, qdd, ((np.abs(qd) / vmax).max(axis=0), (np.abs(qdd) / amax).max(axis=0))


def interval_states(timed, per):
    """``(s, q, qd, qdd)`` of a time-optimal motion on ``per + 1`` samples across every grid interval, its two ends
    included and read one-sided (the interval's own ``s''`` with the path's piece on the interval's side of a knot
    there), all in one evaluation of the path: ``s`` ``(N - 1, per + 1)``, the states ``(N - 1, per + 1, n)``.

    On ``[s_i, s_{i+1}]`` the motion is ``qd = q'(s) sqrt(x(s))``, ``qdd = q''(s) x(s) + q'(s) u_i`` with
    ``x(s) = x_i + 2 u_i (s - s_i)``: :meth:`armtraj.timing.result.TimeOptimal.evaluate`'s own expressions, read at
    samples equally spaced in ``s`` inside each interval instead of at times (so every interval, however short in
    time, is sampled as densely as the longest; ``tests/fuzz/test_fuzz.py`` holds the samples to ``evaluate`` at
    the same points of the motion).
    """
    grid, x, u = timed.grid, timed.x, timed.u
    lo, hi = grid[:-1], grid[1:]
    s = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, per + 1)
    s[:, 0] = np.minimum(np.nextafter(lo, np.inf), hi)  # one float inside: the interval's own side of a knot
    s[:, -1] = np.maximum(np.nextafter(hi, -np.inf), lo)
    xs = np.maximum(x[:-1, None] + 2.0 * u[:, None] * (s - lo[:, None]), 0.0)[..., None]
    q, dq, ddq = (np.asarray(v, dtype=float).reshape(s.shape + (-1,)) for v in timed.path.evaluate(s.ravel()))
    return s, q, dq * np.sqrt(xs), ddq * xs + dq * u[:, None, None]


def interval_ratios(timed, vmax, amax, per):
    """The largest ``|qd| / vmax`` and ``|qdd| / amax`` per axis of a time-optimal motion on :func:`interval_states`'
    samples: ``((v_ratio, v_at), (a_ratio, a_at))``, each ``(n,)``, ``at`` the path parameter ``s`` of the peak. For a
    path that is not polynomial (a blend's arcs), where :func:`exact_ratios` does not apply."""
    s, _, qd, qdd = interval_states(timed, per)
    out = []
    for motion, lim in ((qd, vmax), (qdd, amax)):
        ratio = (np.abs(motion) / lim).reshape(-1, motion.shape[-1])
        k = np.argmax(ratio, axis=0)
        out.append((ratio[k, np.arange(ratio.shape[1])], s.ravel()[k]))
    return tuple(out)


def exact_ratios(timed, pieces, vmax, amax):
    """The largest ``|qd| / vmax`` and ``|qdd| / amax`` per axis anywhere on a time-optimal motion, exactly, and the
    path parameter ``s`` where each is reached: ``((v_ratio, v_at), (a_ratio, a_at))``, each ``(n,)``.

    Between grid points ``s'' = u`` is constant, so ``x = s'^2`` is linear in ``s``; on a cubic path piece
    ``qdd(s) = q''(s) x(s) + q'(s) u`` is then a quadratic in ``s`` (its extrema: the ends and the vertex), and
    ``d(qd^2)/ds = 2 q'(s) qdd(s)``, so ``|qd|`` peaks at the ends or where ``qdd = 0`` (the quadratic's roots).
    Every interval between grid points and path knots (``pieces``, :func:`path_pieces`: a knot inside a grid
    interval, where ``q''`` may jump, splits it, however close to a grid point), in one pass: what any number of
    samples could find, bounded. Each interval reads the piece that starts at or before its start, the grid
    interval that holds it, as the motion does (:meth:`armtraj.timing.result.TimeOptimal.evaluate`).
    """
    c, xk = pieces
    grid, x, u = timed.grid, timed.x, timed.u
    inner = xk[(xk > grid[0]) & (xk < grid[-1])]
    s = np.union1d(grid, inner)
    a = s[:-1]
    w = (s[1:] - a)[:, None]
    i = np.clip(np.searchsorted(grid, a, side="right") - 1, 0, u.size - 1)
    j = np.clip(np.searchsorted(xk, a, side="right") - 1, 0, c.shape[1] - 1)
    r = (a - xk[j])[:, None]
    c3, c2, c1 = c[0, j], c[1, j], c[2, j]
    d1 = (3.0 * c3 * r + 2.0 * c2) * r + c1  # q' and q'' at the interval's start
    d2 = 6.0 * c3 * r + 2.0 * c2
    ui = u[i][:, None]
    xa = np.maximum(x[i] + 2.0 * u[i] * (a - grid[i]), 0.0)[:, None]
    b0, b1, b2 = d2 * xa + d1 * ui, 3.0 * ui * d2 + 6.0 * c3 * xa, 15.0 * c3 * ui  # qdd = b0 + b1 tau + b2 tau^2
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = b1 * b1 - 4.0 * b2 * b0  # the roots of qdd (stable formula; linear where b2 = 0), and its vertex
        q = -0.5 * (b1 + np.copysign(np.sqrt(np.maximum(disc, 0.0)), b1))
        real = (disc >= 0.0) & (b2 != 0.0)
        first = np.where(b2 != 0.0, q / b2, -b0 / b1)
        second = np.where(q != 0.0, b0 / q, 0.0)
        vertex = -b1 / (2.0 * b2)
    zero = np.zeros_like(b0)

    def inside(tau, ok=True):  # a point inside the interval, else its start (counted already)
        return np.where(ok & (tau > 0.0) & (tau < w), tau, 0.0)

    taus_a = [zero, zero + w, inside(vertex)]
    taus_v = [zero, zero + w, inside(first, real | ((b2 == 0.0) & (b1 != 0.0))), inside(second, real)]
    acc = np.stack([np.abs((b2 * t + b1) * t + b0) for t in taus_a]) / amax
    vel = np.stack([np.abs((3.0 * c3 * t + d2) * t + d1) * np.sqrt(np.maximum(xa + 2.0 * ui * t, 0.0))
                    for t in taus_v]) / vmax
    out = []
    for ratio, taus in ((vel, taus_v), (acc, taus_a)):
        flat = ratio.reshape(-1, ratio.shape[2])
        k = np.argmax(flat, axis=0)
        axes = np.arange(flat.shape[1])
        cand, piece = np.divmod(k, ratio.shape[1])
        at = a[piece] + np.stack(taus)[cand, piece, axes]
        out.append((flat[k, axes], at))
    return tuple(out)
