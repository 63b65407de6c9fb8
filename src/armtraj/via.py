"""Trajectories through via points (paper Sec. VI): one polynomial, LSPB with blends, cubic spline.

Three generators, all returning :class:`armtraj.Trajectory`; ``times`` are
the times of all path points (start, waypoints, end), ``points`` the
positions ``(m, n_axes)`` (joint vectors or task-space points, any number of
axes):

- :func:`polynomial_through`: the paper's single polynomial of degree
  ``n + 3`` through ``n`` waypoints plus start and end, with the two end
  velocities (Sec. VI-A).
- :func:`lspb_via`: linear segments with parabolic blends at the via points,
  blend accelerations ``|a| = amax`` per axis (the paper's Sec. VI-B refers
  to [2]; the standard formulation is Craig, *Introduction to Robotics*, 3rd
  ed., Sec. 7.3). The blends miss the via points; ``fake_waypoints=True``
  places pseudo via points so the path passes through the real ones.
- :func:`spline_through`: the clamped cubic spline, the remedy the paper
  recommends against the oscillation of a high-degree polynomial (Sec. VI-C).

What Sec. VI-C infers about them is measured by :mod:`armtraj.metrics`
(:func:`~armtraj.metrics.waypoint_miss`, :func:`~armtraj.metrics.oscillation`, ...).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import numpy.typing as npt
import sympy as sp

from . import _validate
from . import symbolic as S
from .symbolic import via as SV
from ._codegen import lambdify_entries
from .trajectory import Segment, Trajectory, shift_coeffs

__all__ = ["polynomial_through", "lspb_via", "spline_through", "min_amax"]

#: Relative tolerance (of the total duration, or of a segment duration) for blend fits and time merging.
FIT_TOL = 1e-10
#: Relative accuracy of the bisection for the smallest feasible amax.
BISECT_RTOL = 1e-8


# --- input checks ---------------------------------------------------------------------


def _times_points(times, points, min_points=2):
    times = np.asarray(_validate.as_vectors(times, "times", width=None), dtype=float)
    if times.ndim != 1:
        raise ValueError(f"times must be 1-D (one time per path point, s), got shape {times.shape}")
    if times.size < min_points:
        raise ValueError(f"need at least {min_points} path points (start and end), got {times.size}")
    dt = np.diff(times)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0])
        raise ValueError(
            f"times must strictly increase, got times[{i}] = {times[i]:g} s and times[{i + 1}] = "
            f"{times[i + 1]:g} s"
        )
    pts = _validate.as_vectors(points, "points", width=None)
    if pts.ndim == 1:
        pts = pts[:, None]
    if pts.ndim != 2 or pts.shape[0] != times.size or pts.shape[1] < 1:
        raise ValueError(
            f"points must have shape ({times.size}, n_axes) (one row per time), got shape {np.shape(points)}"
        )
    return times, np.array(pts, dtype=float)


# --- the single polynomial (paper Sec. VI-A) -----------------------------------------------


@lru_cache(maxsize=None)
def _polynomial_system(n_way: int):
    """Lambdified ``A(s)`` and ``b(p, T, v_s, v_f)`` of :func:`armtraj.symbolic.polynomial_through_constraints`."""
    A, b, sw, pw, T, vs, ve = S.polynomial_through_constraints(n_way)
    a_num = lambdify_entries(tuple(sw), list(A), A.shape)
    b_num = lambdify_entries((*pw, T, vs, ve), list(b), (b.shape[0],))
    return a_num, b_num


#: polynomial_through refuses when it misses a path point by more than this, relative to the points' size,
POLY_RTOL = 1e-6
#: or when the rounding error bound of evaluating it between the points exceeds this (relative).
POLY_EVAL_RTOL = 1e-4


def polynomial_through(
    times: npt.ArrayLike, points: npt.ArrayLike, v0: npt.ArrayLike = 0.0, vf: npt.ArrayLike = 0.0
) -> Trajectory:
    """The single polynomial of degree ``n + 3`` through ``n`` waypoints plus start and end (paper Sec. VI-A).

    Constraints: position at every path point, velocity ``v0`` at the start
    and ``vf`` at the end (the waypoint velocities are free). The system is
    :func:`armtraj.symbolic.polynomial_through_constraints`, lambdified and
    solved in normalised time ``s = (t - t_0) / (t_f - t_0)``, so that the
    result does not depend on the time unit.

    The monomial form is ill conditioned for many or clustered waypoints: the
    solve loses about ``log10(cond)`` digits, and evaluating the polynomial
    loses ``log10(sum_k |c_k| / max |p|)`` more. Rather than return a
    polynomial that misses its waypoints, the function checks the result: it
    evaluates the polynomial at its own constraints (positions at the path
    points, end velocities times the duration) and refuses (``ValueError``,
    with the numbers) when the miss exceeds ``POLY_RTOL`` or the bound of the
    evaluation error between the points exceeds ``POLY_EVAL_RTOL``, both
    relative to the size of the points. The remedy the paper recommends,
    and the message names, is the piecewise cubic :func:`spline_through`.

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing times (s) of start, waypoints and end, ``m >= 2``.
    points : array_like, shape (m, n_axes) or (m,)
        Positions at those times (m or rad).
    v0, vf : float or array_like, shape (n_axes,)
        End velocities (units/s).

    Returns
    -------
    Trajectory
        One segment of degree ``m + 1``; ``info["degree"]``,
        ``info["condition_number"]`` (2-norm condition number of the normalised
        constraint matrix) and ``info["miss"]`` (largest residual of the
        constraints after the solve: ``|p(t_k) - p_k|`` at the path points and
        the end-velocity misses times the duration, units of the points).

    Raises
    ------
    ValueError
        For bad input (``times`` not strictly increasing or fewer than 2,
        ``points`` not one row per time, ``v0``/``vf`` not scalar or
        ``(n_axes,)``, non-finite values), and where the conditioning makes
        the polynomial meaningless (the message gives the condition number
        and the miss).

    Examples
    --------
    >>> traj = polynomial_through([0, 10, 20, 30], [[0.2], [0.4], [-0.2], [-0.2]])
    >>> traj.segments[0].degree
    5
    >>> np.round(traj([0, 10, 20, 30])[:, 0], 12).tolist()
    [0.2, 0.4, -0.2, -0.2]
    """
    times, pts = _times_points(times, points)
    m, n = pts.shape
    v0, vf = _validate.vector(v0, "v0", n), _validate.vector(vf, "vf", n)
    t0, T = times[0], times[-1] - times[0]
    s = (times[1:-1] - t0) / T
    a_num, b_num = _polynomial_system(m - 2)
    A = a_num(*s)
    b = b_num(*pts, T, v0, vf)  # (n, m + 2)
    cond = float(np.linalg.cond(A))
    deg = m + 1
    size = max(float(np.abs(pts).max()), float(np.abs(np.concatenate([v0, vf])).max()) * T)
    hint = (
        f"the single polynomial of degree {deg} through these {m} points is too ill-conditioned to be "
        f"meaningful in floating point (condition number {cond:.3g})"
    )
    if not np.isfinite(cond) or cond * np.finfo(float).eps > 0.1:  # numerically singular: no digit left
        raise ValueError(f"{hint}; use spline_through (one cubic per interval) instead")
    c = np.linalg.solve(A, b.T)  # (deg + 1, n), lowest power of s first
    # predicted rounding of evaluating sum c_k s^k on [0, 1] (Higham: ~ deg * eps * sum |c_k|)
    amplification = float(np.abs(c).sum(axis=0).max()) / max(size, np.finfo(float).tiny)
    if deg * amplification * np.finfo(float).eps > POLY_EVAL_RTOL:
        raise ValueError(
            f"{hint}: its coefficients are {amplification:.3g} times larger than the points, so evaluating it "
            f"loses the points' precision; use spline_through (one cubic per interval) instead"
        )
    # c_k s^k = (c_k / T^k) (t - t0)^k: coefficients in t - t0, highest power first
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        local = np.stack([c[k] / T**k for k in range(deg, -1, -1)], axis=-1)
    # the polynomial at its own constraints (positions, and end velocities times T), evaluated in
    # floating point: a backward-stable solve leaves only the rounding of evaluating it
    resid = np.abs(A @ c - b.T)
    miss = float(resid.max())
    if miss > POLY_RTOL * size:
        raise ValueError(
            f"{hint}: it misses its constraints by {miss:.3g} (positions, or end velocities times the duration), "
            f"more than {POLY_RTOL:g} of the points' size {size:.3g}; use spline_through instead"
        )
    traj = Trajectory._from_local([float(times[0]), float(times[-1])], local[None], "polynomial", {})
    traj.info.update({"degree": deg, "condition_number": cond, "miss": miss})
    return traj


# --- LSPB through via points (Craig Sec. 7.3) ---------------------------------------------


@lru_cache(maxsize=None)
def _craig_numeric():
    eb = SV.craig_end_blend()
    pp = SV.craig_point_to_point()
    miss = SV.blend_miss()
    args = (SV.D, SV.Td, SV.A)
    dv = sp.Symbol("dv", real=True)
    return {
        "t1": sp.lambdify(args, eb["t_blend"], cse=True),
        "v1": sp.lambdify(args, eb["velocity"], cse=True),
        "dv1": sp.lambdify(args, eb["velocity_rate"], cse=True),
        "tb2": sp.lambdify(args, pp["t_blend"], cse=True),
        "miss": sp.lambdify((dv, SV.A), miss["miss_of_acceleration"], cse=True),
    }


class _Infeasible(Exception):
    """A plan of one axis that does not fit: ``segment`` is the first segment that fails."""

    def __init__(self, segment, reason):
        super().__init__(reason)
        self.segment = segment
        self.reason = reason


def _axis_plan(times, p, A, check_fit=True):
    """Craig's via-point LSPB of one axis through positions ``p`` ``(m,)`` with blend acceleration ``A``.

    Returns ``(vel (m-1,), tb (m,), acc (m,))``: linear velocity of every
    segment, blend duration at every point (the end blends lie inside the first
    and last segments, the interior ones are centred on the via times) and the
    signed blend acceleration. Raises :class:`_Infeasible` where an end blend
    is not real, and (``check_fit``) where the blends do not fit.
    """
    f = _craig_numeric()
    m = p.size
    td = np.diff(times)
    dist = np.diff(p)
    tb = np.zeros(m)
    if m == 2:
        D, T = abs(dist[0]), td[0]
        # Craig eq. 7.19: a real blend needs A >= 4 D / T^2
        disc = A * T**2 - 4 * D
        if disc < -FIT_TOL * A * T**2:
            raise _Infeasible(0, f"the two blends need |a| >= 4 |dp| / T^2 = {4 * D / T**2:.6g}")
        tb[:] = f["tb2"](D, T, A) if disc > 0 else T / 2
        vel = np.array([np.sign(dist[0]) * A * tb[0]])
        acc = np.array([np.sign(dist[0]) * A, -np.sign(dist[0]) * A])
        return vel, tb, acc
    vel = dist / td  # interior segments: the line joins the two via points (Craig eq. 7.20)
    for s, end in ((0, 0), (m - 2, m - 1)):  # the special first and last segments (Craig eqs. 7.24-7.31)
        D, T = abs(dist[s]), td[s]
        disc = A * T**2 - 2 * D  # the radicand exactly as the lambdified expressions compute it
        if disc < -FIT_TOL * A * T**2:
            raise _Infeasible(s, f"the end blend needs |a| >= 2 |dp| / T_d^2 = {2 * D / T**2:.6g}")
        if disc > 0:
            tb[end] = f["t1"](D, T, A)
            vel[s] = np.sign(dist[s]) * f["v1"](D, T, A)
        else:  # the blend takes the whole segment
            tb[end] = T
            vel[s] = np.sign(dist[s]) * A * T
    dv = np.diff(vel)
    tb[1:-1] = np.abs(dv) / A  # Craig eq. 7.22: t_k = (v_kl - v_jk) / a_k, a_k = sgn(v_kl - v_jk) |a|
    acc = np.zeros(m)
    acc[0] = np.sign(vel[0]) * A
    acc[-1] = -np.sign(vel[-1]) * A
    acc[1:-1] = np.sign(dv) * A
    if not check_fit:
        return vel, tb, acc
    # the blends must fit inside each segment (Craig eqs. 7.23, 7.27, 7.31: linear durations >= 0)
    half = tb[1:-1] / 2
    left = np.concatenate(([tb[0]], half))
    right = np.concatenate((half, [tb[-1]]))
    linear = td - left - right
    bad = linear < -FIT_TOL * td
    if np.any(bad):
        s = int(np.flatnonzero(bad)[0])
        raise _Infeasible(
            s, f"its blends last {left[s] + right[s]:.6g} s, longer than the segment ({td[s]:.6g} s)"
        )
    return vel, tb, acc


def _fake_points(times, theta, A, max_iter=60):
    """Pseudo via points of one axis so the blended path passes through ``theta`` at ``times``.

    Newton's method on ``r(phi) = phi + dv |dv| / (8 A) - theta`` at the
    interior points (the blend at a via point passes ``dv |dv| / (8 A)``
    beyond the point its lines aim at, :func:`armtraj.symbolic.via.blend_miss`),
    with the analytic Jacobian and a backtracking line search; the start and
    end stay at the real points. Raises :class:`_Infeasible` if it does not
    converge or the result does not fit.
    """
    m = theta.size
    if m == 2:
        return theta.copy()
    f = _craig_numeric()
    td = np.diff(times)
    scale = max(float(np.max(np.abs(theta))), np.finfo(float).tiny)  # the positions' own scale: no absolute floor
    tol = 1e-13 * scale

    def rate(D, T):
        # d|vel|/dD of an end segment; it is infinite where the end blend fills the segment
        # (radicand A T^2 - 2 D = 0), so there the slope is taken just inside; only Newton's
        # step uses it, convergence is judged on the residual
        return f["dv1"](min(D, A * T**2 * (1 - 1e-9) / 2), T, A)

    def residual(phi):
        vel, tb, _ = _axis_plan(times, phi, A, check_fit=False)
        dv = np.diff(vel)
        return phi[1:-1] + f["miss"](dv, A) - theta[1:-1], vel, dv

    phi = theta.copy()
    r, _, dv = residual(phi)
    blocked = 0
    for _ in range(max_iter):
        norm = float(np.max(np.abs(r)))
        if norm <= tol:
            _axis_plan(times, phi, A)  # the blends around the pseudo via points must fit
            return phi
        # d vel / d phi (full index), then d dv / d phi at the interior points
        G = np.zeros((m - 1, m))
        for s in range(1, m - 2):
            G[s, s], G[s, s + 1] = -1 / td[s], 1 / td[s]
        G[0, 1] = rate(abs(phi[1] - phi[0]), td[0])
        G[m - 2, m - 2] = -rate(abs(phi[m - 1] - phi[m - 2]), td[m - 2])
        ddv = (G[1:] - G[:-1])[:, 1:-1]
        J = np.eye(m - 2) + (np.abs(dv) / (4 * A))[:, None] * ddv
        step = np.linalg.solve(J, -r)
        lam = 1.0
        while lam > 1e-6:
            trial = phi.copy()
            trial[1:-1] += lam * step
            try:
                r_t, _, dv_t = residual(trial)
            except _Infeasible as err:  # an end blend would not be real
                blocked = err.segment
                lam /= 2
                continue
            if np.max(np.abs(r_t)) < (1 - 1e-4 * lam) * norm or np.max(np.abs(r_t)) <= tol:
                phi, r, dv = trial, r_t, dv_t
                break
            lam /= 2
        else:
            raise _Infeasible(blocked, "no pseudo via points exist with a real end blend (Newton's method stalled)")
    if float(np.max(np.abs(r))) <= tol:
        _axis_plan(times, phi, A)
        return phi
    raise _Infeasible(blocked, "no pseudo via points found (Newton's method did not converge)")


def _axis_feasible(times, p, A, fake):
    try:
        phi = _fake_points(times, p, A) if fake else p
        _axis_plan(times, phi, A)
        return True
    except _Infeasible:
        return False


def _smallest_amax(times, p, A, fake):
    """Smallest feasible blend acceleration of one axis, by bisection between an infeasible and a feasible value."""
    if np.all(p == p[0]):
        return 0.0  # an axis that does not move: every amax > 0 works
    lo, hi = 0.0, A
    while not _axis_feasible(times, p, hi, fake):
        lo, hi = hi, hi * 2
        if hi > 1e12 * A:
            raise ValueError("no feasible amax found below 1e12 times the given one")
    while hi - lo > BISECT_RTOL * hi:
        mid = (lo + hi) / 2
        if _axis_feasible(times, p, mid, fake):
            hi = mid
        else:
            lo = mid
    return hi


def min_amax(times: npt.ArrayLike, points: npt.ArrayLike, fake_waypoints: bool = False) -> np.ndarray:
    """Smallest blend acceleration per axis for which :func:`lspb_via` works, ``(n_axes,)``.

    Feasibility (the blends fit: every first/last-segment blend is real,
    ``|a| >= 2 |dp| / T_d^2``, and no segment's blends together last longer
    than the segment; with ``fake_waypoints`` also: the pseudo via points
    exist) is decided per axis, since the axes are planned independently. The
    threshold is found by bisection between an infeasible value (0) and a
    feasible one (doubling from Craig's two-point bound ``4 max |dp| / min T_d^2``
    of the steepest segment, in the problem's own units), to a relative accuracy of
    ``BISECT_RTOL``; the value returned is on the feasible side. For two
    points it equals Craig's closed form ``4 |dp| / T^2`` (eq. 7.19). An axis
    that does not move gives 0 (every ``amax > 0`` works).

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing times (s) of start, via points and end, ``m >= 2``.
    points : array_like, shape (m, n_axes) or (m,)
        Positions at those times (m or rad).
    fake_waypoints : bool
        Decide feasibility for :func:`lspb_via` with ``fake_waypoints=True``.

    Returns
    -------
    numpy.ndarray, shape (n_axes,)
        Smallest feasible blend acceleration per axis (units/s^2), on the
        feasible side to relative accuracy ``BISECT_RTOL``; 0 for an axis
        that does not move.

    Raises
    ------
    ValueError
        If ``times`` do not strictly increase, ``points`` is not one row per
        time, ``fake_waypoints`` is not a bool, or no feasible value exists
        below ``1e12`` times Craig's bound.

    Examples
    --------
    >>> round(float(min_amax([0, 2], [[0.0], [1.0]])[0]), 6)   # 4 * 1 / 2**2
    1.0
    """
    times, pts = _times_points(times, points)
    if not isinstance(fake_waypoints, (bool, np.bool_)):
        raise ValueError(f"fake_waypoints must be True or False, got {fake_waypoints!r}")
    td = np.diff(times)
    out = []
    for i in range(pts.shape[1]):
        start = 4 * float(np.max(np.abs(np.diff(pts[:, i])) / td**2))  # Craig eq. 7.19 on the steepest segment
        out.append(_smallest_amax(times, pts[:, i], start, fake_waypoints) if start > 0 else 0.0)
    return np.array(out)


def _round_up(x, digits=4):
    if x <= 0:
        return x
    e = np.floor(np.log10(x)) - (digits - 1)
    return float(np.ceil(x / 10**e) * 10**e)


def _pieces(times, phi, vel, tb, acc):
    """Polynomial pieces ``[(start, end, (3,) coeffs in t - start, highest first)]`` of one axis."""
    m = phi.size
    out = []

    def line_at(s, t):  # linear part of segment s, anchored where Craig aims it
        if s == m - 2 and m > 2:
            return phi[s] + vel[s] * (t - times[s])
        if m == 2:
            return phi[0] + acc[0] * tb[0] ** 2 / 2 + vel[0] * (t - times[0] - tb[0])
        return phi[s + 1] + vel[s] * (t - times[s + 1])

    # first blend, from rest at the start point
    out.append((times[0], times[0] + tb[0], np.array([acc[0] / 2, 0.0, phi[0]])))
    for s in range(m - 1):
        a = times[s] + (tb[s] if s == 0 else tb[s] / 2)
        b = times[s + 1] - (tb[s + 1] if s + 1 == m - 1 else tb[s + 1] / 2)
        out.append((a, b, np.array([0.0, vel[s], line_at(s, a)])))
        if s + 1 < m - 1:  # blend centred on via point s + 1
            k = s + 1
            start = times[k] - tb[k] / 2
            out.append((start, times[k] + tb[k] / 2, np.array([acc[k] / 2, vel[s], line_at(s, start)])))
    start = times[-1] - tb[-1]
    out.append((start, times[-1], np.array([acc[-1] / 2, vel[-1], line_at(m - 2, start)])))
    return out


def _join_equal(pieces, eps, size, span):
    """Drop pieces of zero length and join neighbours that are one polynomial (a via point the axis passes
    without changing velocity, so it has no blend and no breakpoint).

    Coefficients of ``tau^k`` are compared to ``1e-12 size / span^k`` (``size``: the positions' scale,
    ``span``: the duration), a tolerance in the coefficient's own units, so the verdict does not depend
    on the units of the problem."""
    out = []
    tol = None
    for p in pieces:
        if p[1] - p[0] <= eps:
            continue
        if tol is None:
            tol = 1e-12 * size / span ** np.arange(p[2].size - 1, -1, -1.0)
        if out:
            start, _, c = out[-1]
            ahead = shift_coeffs(c, p[0] - start)
            if np.all(np.abs(ahead - p[2]) <= tol + 1e-12 * np.abs(p[2])):
                out[-1] = (start, p[1], c)
                continue
        out.append(p)
    return out


def _merge(times, axis_pieces):
    """One Segment per interval between the breakpoints of any axis."""
    span = times[-1] - times[0]
    eps = FIT_TOL * span
    size = max(max(float(np.abs(c).max()) * span ** (c.size - 1 - np.argmax(np.abs(c))) for _, _, c in pieces)
               for pieces in axis_pieces) or 1.0
    axis_pieces = [_join_equal(pieces, eps, size, span) for pieces in axis_pieces]
    cuts = np.sort(np.concatenate([[p[0], p[1]] for pieces in axis_pieces for p in pieces]))
    cuts = cuts[(cuts > times[0] + eps) & (cuts < times[-1] - eps)]
    kept = [times[0]]
    for c in cuts:
        if c - kept[-1] > eps:
            kept.append(float(c))
    if times[-1] - kept[-1] <= eps:
        kept.pop()
    kept.append(times[-1])
    segments = []
    for a, b in zip(kept[:-1], kept[1:]):
        mid = (a + b) / 2
        rel = []
        for pieces in axis_pieces:
            start, _, c = next((p for p in pieces if p[0] <= mid <= p[1]), pieces[-1])
            rel.append(shift_coeffs(c, a - start))
        segments.append(Segment.from_relative(a, b, np.stack(rel), a))
    return tuple(segments)


def lspb_via(
    times: npt.ArrayLike, points: npt.ArrayLike, amax: npt.ArrayLike, fake_waypoints: bool = False
) -> Trajectory:
    """Linear segments with parabolic blends through via points (Craig Sec. 7.3; paper Sec. VI-B).

    Every axis is planned on its own (Craig): between two via points the
    motion is linear; at every interior via point a parabolic blend of
    acceleration ``+-amax`` (the sign of the velocity change) and duration
    ``|dv| / amax`` is centred on the via time, so it passes the via point at a
    distance ``dv |dv| / (8 amax)`` (:func:`armtraj.symbolic.via.blend_miss`)
    instead of through it - the miss the paper notes (Sec. VI-C). The first
    and last segments are Craig's special ones: the arm starts (ends) at rest
    at the first (last) point with a blend of ``|a| = amax``, and the linear
    part is aimed at the next (previous) via point. With two points it is the
    rest-to-rest LSPB of Craig eq. 7.19.

    With ``fake_waypoints=True`` pseudo via points replace the interior ones
    (solved per axis by Newton's method so that the blend passes through the
    real point at its time); the trajectory then passes through every real via
    point at its given time, still with ``|a| <= amax``, starting and ending
    at rest.

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing times (s) of start, via points and end, ``m >= 2``.
    points : array_like, shape (m, n_axes) or (m,)
        Positions at those times (m or rad).
    amax : float or array_like, shape (n_axes,)
        Blend acceleration magnitude per axis (units/s^2), > 0.
    fake_waypoints : bool
        Place pseudo via points so the real ones are hit (True or False).

    Returns
    -------
    Trajectory
        Piecewise quadratic; ``segments`` split at every breakpoint of any
        axis, so each Segment is one polynomial for all axes. ``info`` holds
        ``"amax"`` ``(n_axes,)``, ``"velocities"`` ``(m-1, n_axes)`` (linear
        velocity of each segment), ``"blend_durations"`` ``(m, n_axes)``,
        ``"via_points"`` ``(m, n_axes)`` (the points the lines aim at: the
        pseudo via points when ``fake_waypoints``), ``"predicted_miss"``
        ``(m, n_axes)`` (trajectory minus real point at each time, from the
        closed form) and ``"fake_waypoints"``.

    Raises
    ------
    ValueError
        If times do not strictly increase, shapes disagree, ``amax`` is not
        > 0 per axis, ``fake_waypoints`` is not a bool, or ``amax`` is too
        small on some axis for some segment; the message names the segment and
        axis and gives the smallest ``amax`` that works for that axis
        (:func:`min_amax`, bisection on the feasibility condition).

    Examples
    --------
    The x axis of Experiment II: the blend at 0.4 m (t = 10 s) has
    ``dv = -0.06 - 0.2 / (10 - t_1 / 2)`` with ``t_1 = 10 - sqrt(84)`` s, so it
    passes ``dv |dv| / (8 amax) = -0.0327`` m from the point; the one at
    -0.2 m has ``dv = 0.06`` m/s and passes 0.018 m beside it:

    >>> traj = lspb_via([0, 10, 20, 30], [[0.2], [0.4], [-0.2], [-0.2]], amax=0.025)
    >>> p, v, a = traj.evaluate([0, 10, 20, 30])
    >>> np.round(p[:, 0], 4).tolist(), np.round(v[[0, -1], 0], 12).tolist()
    ([0.2, 0.3673, -0.182, -0.2], [0.0, 0.0])
    >>> fake = lspb_via([0, 10, 20, 30], [[0.2], [0.4], [-0.2], [-0.2]], amax=0.025, fake_waypoints=True)
    >>> np.round(fake([0, 10, 20, 30])[:, 0], 12).tolist()
    [0.2, 0.4, -0.2, -0.2]
    """
    times, pts = _times_points(times, points)
    m, n = pts.shape
    amax = _validate.per_axis(amax, "amax", n)
    if not isinstance(fake_waypoints, (bool, np.bool_)):
        raise ValueError(f"fake_waypoints must be True or False, got {fake_waypoints!r}")
    vel, tb, acc, phi = (np.zeros((m - 1, n)), np.zeros((m, n)), np.zeros((m, n)), pts.copy())
    for i in range(n):
        try:
            phi[:, i] = _fake_points(times, pts[:, i], amax[i]) if fake_waypoints else pts[:, i]
            vel[:, i], tb[:, i], acc[:, i] = _axis_plan(times, phi[:, i], amax[i])
        except _Infeasible as err:
            need = _round_up(_smallest_amax(times, pts[:, i], amax[i], bool(fake_waypoints)))
            s = err.segment
            what = " with fake waypoints" if fake_waypoints else ""
            raise ValueError(
                f"amax = {amax[i]:g} is too small on axis {i} for segment {s} (t = {times[s]:g} to "
                f"{times[s + 1]:g} s){what}: {err.reason}; the smallest amax that works on axis {i} "
                f"is {need:.4g} (found by bisection on the feasibility condition)"
            ) from None
    f = _craig_numeric()
    predicted = phi - pts
    if m > 2:
        predicted[1:-1] += f["miss"](np.diff(vel, axis=0), amax[None, :])
    segments = _merge(times, [_pieces(times, phi[:, i], vel[:, i], tb[:, i], acc[:, i]) for i in range(n)])
    info = {
        "amax": amax,
        "velocities": vel,
        "blend_durations": tb,
        "blend_accelerations": acc,
        "via_points": phi,
        "predicted_miss": predicted,
        "fake_waypoints": bool(fake_waypoints),
        "times": times,
        "points": pts,
    }
    return Trajectory(segments, "lspb_via", info)


# --- the clamped cubic spline -------------------------------------------------------------


@lru_cache(maxsize=None)
def _spline_numeric():
    """The knot condition's row and right-hand side, and the cubic's boundary map, lambdified."""
    sol = SV.spline_knot_condition()
    h0, h1, pp, pk, pn = sol["symbols"][:5]
    row = sp.lambdify((h0, h1), list(sol["coefficients"]), cse=True)
    rhs = sp.lambdify((h0, h1, pp, pk, pn), sol["rhs"], cse=True)
    M, _ = S.interpolation.boundary_map("cubic")
    cubic_map = sp.lambdify((S.interpolation.T,), list(M), cse=True)
    return row, rhs, cubic_map


#: Below this many unknown knot velocities a dense solve is cheaper than the banded one (measured
#: in benchmarks/bench.py's planning rows: 6 waypoints, dense 9 us against banded 35 us of overhead;
#: at 1000 knots the banded solve is 30x faster).
_DENSE_BELOW = 32


def spline_through(
    times: npt.ArrayLike, points: npt.ArrayLike, v0: npt.ArrayLike = 0.0, vf: npt.ArrayLike = 0.0
) -> Trajectory:
    """The clamped cubic spline through every path point (the remedy of paper Sec. VI-C).

    One cubic per interval (the paper's cubic, :func:`armtraj.cubic`, between
    two knots with their positions and velocities); the interior knot
    velocities solve the tridiagonal system of continuous acceleration
    (:func:`armtraj.symbolic.via.spline_knot_condition`; Craig Sec. 7.3,
    Spong Sec. 5.5), the end velocities are ``v0`` and ``vf`` (zero: from
    rest to rest). The result is C2.

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing knot times (s), ``m >= 2``.
    points : array_like, shape (m, n_axes) or (m,)
        Positions at the knots (m or rad).
    v0, vf : float or array_like, shape (n_axes,)
        End velocities (units/s).

    Returns
    -------
    Trajectory
        ``m - 1`` cubic segments, ``method="spline"``;
        ``info["knot_velocities"]`` ``(m, n_axes)`` (units/s).

    Raises
    ------
    ValueError
        If ``times`` do not strictly increase or are fewer than 2, ``points``
        is not one row per time, ``v0``/``vf`` are not scalar or
        ``(n_axes,)``, or a value is not finite.

    Examples
    --------
    >>> traj = spline_through([0, 1, 2], [[0.0], [1.0], [0.0]])
    >>> np.round(traj.info["knot_velocities"][:, 0], 12).tolist()
    [0.0, 0.0, 0.0]
    >>> float(traj(1.0)[0])
    1.0
    """
    times, pts = _times_points(times, points)
    m, n = pts.shape
    v0, vf = _validate.vector(v0, "v0", n), _validate.vector(vf, "vf", n)
    row, rhs, cubic_map = _spline_numeric()
    h = np.diff(times)
    vel = np.empty((m, n))
    vel[0], vel[-1] = v0, vf
    if m > 2:
        h0, h1 = h[:-1], h[1:]
        lower, diag, upper = (np.broadcast_to(np.asarray(c, dtype=float), h0.shape) for c in row(h0, h1))
        b = np.asarray(rhs(h0[:, None], h1[:, None], pts[:-2], pts[1:-1], pts[2:]), dtype=float)
        b = np.broadcast_to(b, (m - 2, n)).copy()
        b[0] -= lower[0] * v0
        b[-1] -= upper[-1] * vf
        if m - 2 < _DENSE_BELOW:
            A = np.diag(diag) + np.diag(lower[1:], -1) + np.diag(upper[:-1], 1)
            vel[1:-1] = np.linalg.solve(A, b)
        else:  # tridiagonal: LAPACK's banded solver
            from scipy.linalg import solve_banded

            ab = np.zeros((3, m - 2))
            ab[0, 1:], ab[1], ab[2, :-1] = upper[:-1], diag, lower[1:]
            vel[1:-1] = solve_banded((1, 1), ab, b)
    # one cubic per interval: the paper's cubic between the knots, all intervals in one product
    M = np.array([np.broadcast_to(np.asarray(e, dtype=float), h.shape) for e in cubic_map(h)])  # (16, m - 1)
    M = M.reshape(4, 4, m - 1)
    bnd = np.stack([pts[:-1], pts[1:], vel[:-1], vel[1:]])  # (4, m - 1, n)
    local = np.einsum("ijk,jkn->kni", M, bnd)  # (m - 1, n, 4)
    return Trajectory._from_local(times.copy(), np.ascontiguousarray(local), "spline", {"knot_velocities": vel})
