"""armtraj.blend: deviation-bounded blends through joint waypoints, against their geometry, toppra and splines.

Seeded random problems of 2-7 joints and 3-50 waypoints with U-turns, collinear and
repeated points, steps of 1e-6 and of 3 rad; every path checked for its deviation, its
continuity, its tangents and its derivatives, and timed paths for their limits (dense
samples and every knot), their durations against toppra on the same path and against a
spline through the same waypoints.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import armtraj
from armtraj.blend import COLLINEAR_ANGLE, KINDS, MIN_RADIUS_RTOL, MIN_RUN_RTOL, REPEAT_RTOL, BlendedPath, blend_through
from draws import waypoints  # tests/fuzz/draws.py, on pytest's pythonpath (pyproject.toml)


def time_blended(path, vmax, amax):
    """The blended path timed as every path is: time_optimal, which comes to rest at the path's cusps."""
    return armtraj.time_optimal(path, vmax, amax)


def stops(motion):
    """The interior grid times where the time-optimal motion rests (its path speed is 0)."""
    return motion.times[1:-1][motion.x[1:-1] == 0.0].tolist()

RTOL = 1e-9  # the promised relative accuracy of deviations and limits
EPS = np.finfo(float).eps


# --- seeded problems ------------------------------------------------------------------------


def problems(seed, count, m_max=50, deviations=(1e-3, 0.05, 0.2)):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        pts = waypoints(rng, m=int(rng.integers(3, m_max + 1)))
        n = pts.shape[1]
        yield pts, float(rng.choice(deviations)), rng.uniform(0.5, 3.0, n), rng.uniform(1.0, 10.0, n)


def scale(path):
    return max(float(np.abs(path.waypoints).max()), float(np.ptp(path.waypoints, axis=0).max()))


def sides(path, s):
    """``(q, q', q'')`` just left of ``s`` (the previous float) and at ``s`` (the later piece)."""
    return path.evaluate(np.nextafter(s, -np.inf)), path.evaluate(s)


def corner_geometry(path):
    """Turning angle and neighbouring segment lengths of every interior waypoint, from the waypoints."""
    d = np.diff(path.waypoints, axis=0)
    seg = np.linalg.norm(d, axis=1)
    y = d / seg[:, None]
    alpha = 2 * np.arctan2(np.linalg.norm(y[1:] - y[:-1], axis=1), np.linalg.norm(y[1:] + y[:-1], axis=1))
    return alpha, seg, y


# --- geometry --------------------------------------------------------------------------------


def rooms(path):
    """Per interior waypoint: the straight runs left on the segment before and after its blend (to the blend at
    the segment's other end, or to its waypoint), and those segments' lengths."""
    _, seg, _ = corner_geometry(path)
    ell = np.concatenate([[0.0], path.tangent_length, [0.0]])
    runs = seg - ell[:-1] - ell[1:]  # per segment
    return runs[:-1], runs[1:], seg[:-1], seg[1:]


@pytest.mark.parametrize("kind", KINDS)
def test_random_paths_bound_the_deviation_and_are_as_large_as_allowed(kind):
    for pts, delta, _, _ in problems(1, 60):
        path = blend_through(pts, delta, kind=kind)
        assert np.all(path.deviation <= delta * (1 + RTOL))
        alpha, seg, _ = corner_geometry(path)
        ell = path.tangent_length
        before, after, seg_b, seg_a = rooms(path)
        # blends never overlap: on every segment the two blends reach at most its length together
        runs = seg - np.concatenate([[0.0], ell]) - np.concatenate([ell, [0.0]])
        assert np.all(runs >= -4 * EPS * seg)
        # the straight runs between two blends: none (where they meet, up to an ulp of overlap), or not a sliver
        inner = runs[1:-1]
        assert np.all((inner <= 0) | (inner >= MIN_RUN_RTOL * seg[1:-1] * (1 - 1e-9)))
        blended = ell > 0
        # a blend is as large as allowed: at its deviation, or it meets the blend beyond one of its segments, or it
        # reaches to within 2 MIN_RUN_RTOL (and the rounding of a sliver's repair) of a straight pass there, or to
        # half of a segment that ends at a cusp or at the first or last waypoint
        near = 4.5 * MIN_RUN_RTOL * np.maximum(seg_b, seg_a)
        stop = np.concatenate([[True], ~blended & (alpha > COLLINEAR_ANGLE), [True]])  # ends and cusps
        at_half_b = stop[:-2] & (ell >= 0.5 * seg_b * (1 - 1e-12))
        at_half_a = stop[2:] & (ell >= 0.5 * seg_a * (1 - 1e-12))
        free = blended & (before > near) & (after > near) & ~at_half_b & ~at_half_a
        slack = MIN_RUN_RTOL * np.maximum(seg_b, seg_a)[free]
        assert np.all(np.abs(path.deviation[free] - delta) <= RTOL * delta + slack)
        # unblended corners are straight passes or cusps, and the path goes through them
        assert np.all(path.deviation[~blended] <= 1e-12 * scale(path))
        cusp_s = path.waypoint_s[1:-1][~blended & (alpha > 1e-13)]
        assert np.array_equal(cusp_s, path.cusps)
        # the deviation is the distance to the nearest point of the waypoint's own blend (dense samples)
        for i in np.flatnonzero(blended):
            mid, knots = path.waypoint_s[i + 1], path.breakpoints
            s = np.linspace(knots[knots < mid].max(), knots[knots > mid].min(), 401)  # the blend's pieces
            dist = np.linalg.norm(path(s) - path.waypoints[i + 1], axis=1)
            assert dist.min() >= path.deviation[i] * (1 - RTOL) - 4 * EPS * scale(path)


def test_a_blend_takes_what_its_neighbours_leave_of_a_segment():
    # beyond Kunz & Stilman's half segment where the neighbour needs less; half beside an end and a cusp
    corner = blend_through([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.5)  # wants 0.5 / tan(pi / 8) = 1.21
    assert corner.tangent_length.tolist() == [0.5]
    cusp = blend_through([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 2.0], [3.0, 2.0]], 0.5)  # a reversal at (2, 0)
    # (the reversal's blend, planned ROUND_ULPS inside 0.5, leaves its neighbour a sliver to close: half to 1e-14)
    assert cusp.cusps.size == 1 and cusp.tangent_length[0] == 0.0
    assert cusp.tangent_length[1] == pytest.approx(0.5, rel=1e-14)
    # a gentle corner (0.1 rad) after a long segment, then a right angle within 0.1, which needs about 0.24 of
    # the unit segment between them (0.34 smooth): the gentle one, wanting far more, gets the rest of that segment
    turn = 0.1
    a, b = [4.0, 0.0], [4.0 + np.cos(turn), np.sin(turn)]
    pts = [[0.0, 0.0], a, b, [b[0] - np.sin(turn), b[1] + np.cos(turn)]]
    # a straight pass in the middle of the last segment: the right angle takes all of it but 2 MIN_RUN_RTOL
    line = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [1.0, 1.5]]
    for kind in KINDS:
        path = blend_through(pts, 0.1, kind=kind)
        gentle, sharp = path.tangent_length
        assert path.deviation[1] == pytest.approx(0.1, rel=1e-9) and sharp < 0.5
        run = corner_geometry(path)[1][1] - gentle - sharp  # on the unit segment between them: they meet
        assert gentle > 0.6 and -4 * EPS <= run <= 0.0  # beyond the half segment TOTG would cap it at
        assert path.deviation[0] < 0.1 * (1 + RTOL)
        t = np.linspace(0, path.tf, 2001)
        assert np.abs(np.linalg.norm(path.evaluate(t)[1], axis=1) - 1).max() <= 1e-12  # still arc length
        passing = blend_through(line, 1.0, kind=kind)
        assert passing.tangent_length[0] == pytest.approx(0.5 * (1 - 2 * MIN_RUN_RTOL), rel=1e-15)
        assert passing.tangent_length[1] == 0.0 and passing.cusps.size == 0
        # timed, the wider blends keep every limit
        for p in (path, passing):
            motion = time_blended(p, [1.0, 1.5], [2.0, 1.0])
            t = dense_times(motion)
            _, qd, qdd = motion.evaluate(t)
            assert armtraj.check_limits(t, qd, qdd, vmax=[1.0, 1.5], amax=[2.0, 1.0], rtol=RTOL).ok


def test_circular_blends_have_the_closed_form_radius_and_deviation():
    # Kunz & Stilman eq. 3: deviation l tan(alpha / 4), radius l / tan(alpha / 2), arc length alpha * radius
    for pts, delta, _, _ in problems(2, 40):
        path = blend_through(pts, delta)
        alpha, _, _ = corner_geometry(path)
        ell = path.tangent_length
        b = ell > 0
        assert np.allclose(path.deviation[b], ell[b] * np.tan(alpha[b] / 4), rtol=1e-9, atol=4 * EPS * scale(path))
        curvature = np.linalg.norm(path.evaluate(path.waypoint_s[1:-1][b])[2], axis=1)
        assert np.allclose(curvature, np.tan(alpha[b] / 2) / ell[b], rtol=1e-9)
        radius = ell[b] / np.tan(alpha[b] / 2)
        assert np.all(radius >= MIN_RADIUS_RTOL * np.linalg.norm(np.diff(path.waypoints, axis=0), axis=1).sum())


def test_smooth_blends_are_clothoid_pairs_with_the_deviation_of_their_integrals():
    # deviation l I_s / (cos(alpha/2) I_c + sin(alpha/2) I_s), the integrals by quadrature (not Fresnel's);
    # curvature growing linearly with arc length from 0 at the segments to alpha / L at the middle
    from scipy.integrate import quad

    for pts, delta, _, _ in problems(11, 20):
        path = blend_through(pts, delta, kind="smooth")
        alpha, _, _ = corner_geometry(path)
        knots = path.breakpoints
        for i in np.flatnonzero(path.tangent_length > 0):
            a, ell = alpha[i], path.tangent_length[i]
            ic = quad(lambda u: np.cos(a * u * u / 2), 0, 1, epsabs=0, epsrel=1e-13)[0]
            is_ = quad(lambda u: np.sin(a * u * u / 2), 0, 1, epsabs=0, epsrel=1e-13)[0]
            expected = ell * is_ / (np.cos(a / 2) * ic + np.sin(a / 2) * is_)
            assert path.deviation[i] == pytest.approx(expected, rel=1e-9, abs=4 * EPS * scale(path))
            mid = path.waypoint_s[i + 1]
            start, end = knots[knots < mid].max(), knots[knots > mid].min()
            half = mid - start
            assert end - mid == pytest.approx(half, rel=16 * EPS * path.tf / half)
            u = np.linspace(0.0, 1.0, 11)
            rtol = 1e-9 + 16 * EPS * path.tf / half  # half is a difference of knots: their rounding
            for side in (start + u * half, end - u * half):
                curv = np.linalg.norm(path.evaluate(side)[2], axis=1)
                assert np.allclose(curv, a / half * u, rtol=rtol, atol=rtol * a / half)


@pytest.mark.parametrize("kind", KINDS)
def test_random_paths_are_continuous_with_unit_tangents_tangent_to_the_segments(kind):
    for pts, delta, _, _ in problems(3, 40):
        path = blend_through(pts, delta, kind=kind)
        size = scale(path)
        knots = path.breakpoints
        assert knots[0] == 0 and np.all(np.diff(knots) > 0) and knots[-1] == path.tf
        # exact through the first and last waypoint
        assert np.array_equal(path(np.array([path.t0, path.tf])), path.waypoints[[0, -1]])
        assert np.array_equal(path.waypoints[[0, -1]], pts[[0, -1]])
        # |q'| = 1 everywhere (arc length)
        s = np.concatenate([np.linspace(path.t0, path.tf, 4001), knots])
        q, dq, ddq = path.evaluate(s)
        assert np.allclose(np.linalg.norm(dq, axis=1), 1.0, rtol=0, atol=1e-12)
        # continuous in position at every knot, in tangent except at the cusps, where it flips along its segments
        (ql, dql, ddql), (qr, dqr, ddqr) = sides(path, knots[1:-1])
        assert np.abs(ql - qr).max(initial=0) <= 1e-12 * size
        cusp = np.isin(knots[1:-1], path.cusps)
        assert np.abs(dql - dqr)[~cusp].max(initial=0) <= 1e-9
        _, _, y = corner_geometry(path)
        at = np.searchsorted(path.waypoint_s, path.cusps)  # the cusps' waypoints: in along one segment, out the next
        assert np.abs(dql[cusp] - y[at - 1]).max(initial=0) <= 1e-12
        assert np.abs(dqr[cusp] - y[at]).max(initial=0) <= 1e-12
        # every straight piece runs along one of the segments: the blends are tangent to both of theirs
        mids = 0.5 * (knots[:-1] + knots[1:])
        _, dqm, ddqm = path.evaluate(mids)
        line = np.all(ddqm == 0, axis=1)
        assert line.any()
        assert np.abs(dqm[line][:, None, :] - y[None]).max(axis=2).min(axis=1).max() <= 1e-12
        if kind == "smooth":  # curvature continuous: q'' has no jump at any knot but a cusp
            curv = np.linalg.norm(ddq, axis=1).max()
            assert np.abs(ddql - ddqr)[~cusp].max(initial=0) <= 1e-9 * max(curv, 1 / size)


@pytest.mark.parametrize("kind", KINDS)
def test_evaluate_agrees_with_finite_differences(kind):
    rng = np.random.default_rng(4)
    for pts, delta, _, _ in problems(4, 30):
        path = blend_through(pts, delta, kind=kind)
        knots = path.breakpoints
        piece = rng.integers(0, knots.size - 1, 50)
        a, b = knots[piece], knots[piece + 1]
        s = a + (b - a) * rng.uniform(0.2, 0.8, piece.size)
        h = 1e-4 * (b - a)
        q, dq, ddq = path.evaluate(s)
        (qm, dqm, _), (qp, dqp, _) = path.evaluate(s - h), path.evaluate(s + h)
        curv = np.linalg.norm(ddq, axis=1)
        round_off = 8 * EPS * scale(path) / h
        err1 = np.linalg.norm((qp - qm) / (2 * h)[:, None] - dq, axis=1)
        assert np.all(err1 <= 1e-7 + round_off + (h * curv) ** 2)
        err2 = np.linalg.norm((dqp - dqm) / (2 * h)[:, None] - ddq, axis=1)
        assert np.all(err2 <= 1e-7 * curv + 8 * EPS / h + h * curv**2 * (1 + curv * h))


def test_a_collinear_point_is_passed_straight():
    path = blend_through([[0.0, 0.0], [1.0, 1.0], [3.0, 3.0]], 0.1)
    assert path.tangent_length.tolist() == [0.0] and path.cusps.size == 0
    assert path.length == pytest.approx(3 * np.sqrt(2), rel=1e-15)
    assert path.breakpoints.tolist() == [0.0, path.length]  # nothing jumps at a straight pass: not a knot
    assert path.deviation[0] <= 4 * EPS
    _, dq, ddq = path.evaluate(np.linspace(0, path.tf, 7))
    assert np.allclose(dq, np.sqrt(0.5), rtol=1e-15) and not ddq.any()


def test_a_nearly_collinear_corner_is_blended_not_kinked():
    # a turn of 1e-9 rad: MoveIt gives turns below acos(0.999999) no blend; here the tangent stays continuous
    turn = 1e-9
    path = blend_through([[0.0, 0.0], [1.0, 0.0], [1.0 + np.cos(turn), np.sin(turn)]], 0.05)
    assert path.tangent_length[0] == 0.5  # the deviation 0.5 tan(turn / 4) is far below 0.05: half a segment
    (_, dql, _), (_, dqr, _) = sides(path, path.breakpoints[1:-1])
    assert np.abs(dql - dqr).max() <= 1e-15
    assert path.deviation[0] == pytest.approx(0.5 * np.tan(turn / 4), rel=1e-6)


def test_repeated_points_are_dropped_and_said():
    pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 1.0 + 1e-14]]
    path = blend_through(pts, 0.1)
    assert path.dropped == (2, 3)  # the repeat of the last point replaces the one it repeats: exact at the end
    assert np.array_equal(path.waypoints, np.array(pts)[[0, 1, 4]])
    assert np.array_equal(path(path.tf), np.array(pts[-1]))
    assert "dropped=2" in repr(path)


def test_a_full_reversal_is_a_cusp_where_the_timing_stops():
    path = blend_through([[0.0, 0.0], [1.0, 0.5], [0.2, 0.1], [0.5, 1.0]], 0.1)
    assert path.cusps.tolist() == [pytest.approx(np.hypot(1.0, 0.5), rel=1e-15)]
    assert path.deviation[0] == 0.0 and path.tangent_length[0] == 0.0
    assert len(path.pieces()) == 2 and all(p.cusps.size == 0 for p in path.pieces())
    motion = time_blended(path, 1.0, 2.0)
    (stop,) = stops(motion)
    q, qd, qdd = motion.evaluate(np.array([np.nextafter(stop, 0), stop]))
    assert np.allclose(q, [[1.0, 0.5]], rtol=0, atol=1e-12) and np.abs(qd).max() <= 1e-9
    # the motion passes the cusp at its stop (from rest, s - s_c = u tau^2 / 2: a few ulps of s are ~1e-8 s)
    assert abs(motion.time_at(path.cusps[0]) - stop) <= 1e-6 * motion.tf
    # the velocity is continuous through the cusp (it reverses through zero), the acceleration bounded
    t = np.linspace(0.0, motion.tf, 40001)
    _, qd, qdd = motion.evaluate(t)
    assert np.abs(np.diff(qd, axis=0)).max() <= 2.0 * (t[1] - t[0]) * (1 + 1e-9)


def test_max_deviation_zero_stops_at_every_corner():
    pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.5]]
    path = blend_through(pts, 0.0)
    assert path.cusps.tolist() == [2.0, 3.0]  # the collinear point (s = 1) is passed straight
    assert path.deviation.max() <= 4 * EPS * 2.0  # through every waypoint (up to the rounding of the segments)
    assert path.length == pytest.approx(3 + np.hypot(2.0, 0.5), rel=1e-15)


def test_steps_of_a_micro_radian_and_of_three_radians_in_one_path():
    pts = np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.0, 1e-6, 0.0], [0.0, 1e-6, 3.0], [0.0, 3.0, 3.0]])
    for kind in KINDS:
        path = blend_through(pts, 0.05, kind=kind)
        alpha, seg, _ = corner_geometry(path)
        # the 1e-6 step caps both its corners' blends at 5e-7: a radius of 5e-7, below MIN_RADIUS_RTOL (1e-5)
        # of the path's length (12): the two right angles beside it are cusps, the corner between 3 rad steps a blend
        assert path.tangent_length[:2].tolist() == [0.0, 0.0] and path.cusps.size == 2
        assert path.tangent_length[2] > 0.1 and 0 < path.deviation[2] <= 0.05 * (1 + RTOL)
        motion = time_blended(path, 1.0, 1.0)
        assert len(stops(motion)) == 2 and motion.tf > 9.0
        assert np.allclose(motion(np.array(stops(motion))), pts[1:3], rtol=0, atol=1e-12)
        # the same problem a million times smaller is the same path, scaled
        small = blend_through(pts * 1e-6, 0.05e-6, kind=kind)
        assert np.allclose(small.tangent_length, 1e-6 * path.tangent_length, rtol=1e-12, atol=0)


def test_equal_segments_leave_no_sliver_between_their_blends():
    # a zigzag of equal steps blended with a large deviation: every blend wants half of its segments, whose
    # lengths differ in the last bits, so half of one and half of the next leave runs of an ulp between
    # blends, two knots closer than time_optimal can put grid points between (it fails on them)
    k = np.arange(12)
    pts = np.stack([0.1 * k, 0.1 * (k % 2)], axis=1) * 0.7 + 0.3
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    cap = 0.5 * np.minimum(seg[:-1], seg[1:])
    slivers = seg[1:-1] - cap[:-1] - cap[1:]
    assert np.any((slivers > 0) & (slivers < 1e-15))  # the case arises
    for kind in KINDS:
        path = blend_through(pts, 1.0, kind=kind)
        runs = seg[1:-1] - path.tangent_length[:-1] - path.tangent_length[1:]
        assert np.all(runs == 0)  # the blends meet exactly
        assert np.diff(path.breakpoints).min() >= 0.01 * path.length
        motion = time_blended(path, 1.0, 2.0)
        t = dense_times(motion)
        _, qd, qdd = motion.evaluate(t)
        assert armtraj.check_limits(t, qd, qdd, vmax=1.0, amax=2.0, rtol=RTOL).ok


def test_scaled_problems_give_scaled_paths():
    rng = np.random.default_rng(5)
    pts = waypoints(rng, n=3, m=12)
    for kind in KINDS:
        base = blend_through(pts, 0.1, kind=kind)
        for c in (1e-6, 1e3):
            scaled = blend_through(c * pts + 7 * c, 0.1 * c, kind=kind)
            assert scaled.length == pytest.approx(c * base.length, rel=1e-12)
            assert np.allclose(scaled.deviation, c * base.deviation, rtol=1e-9, atol=1e-12 * c)
            assert np.allclose(scaled.breakpoints, c * base.breakpoints, rtol=1e-12, atol=1e-12 * c * base.length)
            s = np.linspace(0, base.tf, 101)
            q, dq, ddq = scaled.evaluate(c * s)
            q0, dq0, ddq0 = base.evaluate(s)
            assert np.allclose(q, c * q0 + 7 * c, rtol=1e-12, atol=1e-12 * c * scale(base))
            assert np.allclose(dq, dq0, rtol=0, atol=1e-9)
            assert np.allclose(ddq * c, ddq0, rtol=1e-9, atol=1e-9 * np.abs(ddq0).max())


def test_pieces_are_the_path_between_its_cusps():
    for pts, delta, _, _ in problems(6, 10):
        path = blend_through(pts, delta)
        parts = path.pieces()
        assert len(parts) == path.cusps.size + 1
        assert [p.t0 for p in parts[1:]] == path.cusps.tolist() and parts[-1].tf == path.tf
        for p in parts:
            assert isinstance(p, BlendedPath) and p.cusps.size == 0
            s = np.linspace(p.t0, p.tf, 51)
            assert np.array_equal(p(s[:-1]), path(s[:-1]))
            assert np.allclose(p.waypoints[[0, -1]], path(np.array([p.t0, p.tf])), rtol=0, atol=1e-12 * scale(path))


def test_bad_inputs_name_the_argument():
    good = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
    with pytest.raises(ValueError, match=r"points must have shape \(m, n\).*np.reshape"):
        blend_through([0.0, 1.0, 2.0], 0.1)
    with pytest.raises(ValueError, match=r"points must have shape \(m, n\) with m >= 2"):
        blend_through([[0.0, 1.0]], 0.1)
    with pytest.raises(ValueError, match="points must be finite"):
        blend_through([[0.0, 0.0], [np.nan, 1.0]], 0.1)
    with pytest.raises(ValueError, match="points must not all be the same waypoint"):
        blend_through([[1.0, 2.0]] * 3, 0.1)
    with pytest.raises(ValueError, match="max_deviation must be >= 0"):
        blend_through(good, -0.1)
    with pytest.raises(ValueError, match="max_deviation must be finite"):
        blend_through(good, np.inf)
    with pytest.raises(ValueError, match="kind must be one of"):
        blend_through(good, 0.1, kind="parabolic")
    path = blend_through(good, 0.1)
    with pytest.raises(ValueError, match=r"s must lie in \[t0, tf\]"):
        path.evaluate(path.tf * 1.01)
    with pytest.raises(ValueError, match="s must be finite"):
        path.evaluate([0.0, np.nan])
    with pytest.raises(ValueError, match=r"t must lie in \[t0, tf\]"):
        time_blended(path, 1.0, 1.0).evaluate(-1.0)


def test_repr_is_short_and_says_what_the_path_is():
    path = blend_through([[0.0], [1.0], [0.0]], 0.1, kind="smooth")
    assert repr(path) == (
        "BlendedPath(kind='smooth', n_axes=1, waypoints=3, length=2, max_deviation=0.1, cusps=1, dropped=0)"
    )


# --- timed ----------------------------------------------------------------------------------


def dense_times(motion, per=16):
    """``per`` samples in every interval between the breakpoints of every part, the breakpoints and the floats either
    side of them included (where the path's knots are: each side reads its own piece)."""
    b = motion.breakpoints
    near = np.clip(np.concatenate([np.nextafter(b, -np.inf), np.nextafter(b, np.inf)]), b[0], b[-1])
    return np.unique(np.concatenate([np.linspace(a, c, per + 1) for a, c in zip(b[:-1], b[1:])] + [near]))


@pytest.mark.parametrize("kind", KINDS)
def test_timed_blends_keep_every_limit_everywhere_and_stop_at_the_cusps(kind):
    for pts, delta, vmax, amax in problems(7 if kind == "circular" else 8, 3):
        path = blend_through(pts, delta, kind=kind)
        motion = time_blended(path, vmax, amax)
        assert isinstance(motion, armtraj.TimeOptimal) and len(stops(motion)) == path.cusps.size
        t = dense_times(motion)
        q, qd, qdd = motion.evaluate(t)
        report = armtraj.check_limits(t, qd, qdd, vmax=vmax, amax=amax, rtol=RTOL)
        assert report.ok, report
        assert np.array_equal(q[[0, -1]], path.waypoints[[0, -1]])
        assert np.abs(qd[[0, -1]]).max() <= 1e-12 * vmax.max()
        # at rest at every stop, and at the cusp's waypoint
        if stops(motion):
            qs, qds, _ = motion.evaluate(np.array(stops(motion)))
            assert np.abs(qds).max() <= 1e-9 * vmax.max()
            assert np.allclose(qs, path(path.cusps), rtol=0, atol=1e-9 * scale(path))


def test_timed_durations_do_not_depend_on_the_units():
    # the problem scaled in space (positions, deviation and limits by c) is the same motion in time
    rng = np.random.default_rng(12)
    pts = waypoints(rng, n=3, m=8)
    for kind in KINDS:
        base = time_blended(blend_through(pts, 0.1, kind=kind), [1.0, 2.0, 1.5], [3.0, 2.0, 4.0])
        for c in (1e-6, 1e3):
            path = blend_through(c * pts, 0.1 * c, kind=kind)
            scaled = time_blended(path, [c, 2 * c, 1.5 * c], [3 * c, 2 * c, 4 * c])
            # the geometry scales to 1e-12 (test_scaled_problems_give_scaled_paths); time_optimal's tightening
            # rounds to the limits it lowers, 8e-9 of the duration here
            assert scaled.tf == pytest.approx(base.tf, rel=1e-7)
            assert np.allclose(stops(scaled), stops(base), rtol=1e-7, atol=0)


def test_the_reported_totg_failures_keep_their_limits():
    # MoveIt's reports: a 10-waypoint U-shaped path of one joint at 1000x its acceleration limit (moveit2 #2600),
    # accelerations of 1e10 where two samples get nearly the same time (moveit #1665: waypoints 1e-13 apart),
    # high accelerations on densely sampled curves (moveit2 #3565: corners of a few mrad)
    u = [[0.0], [0.1], [0.3], [0.6], [1.0], [1.0], [0.7], [0.4], [0.2], [0.0]]
    theta = np.linspace(0.0, np.pi, 200)
    arc = np.stack([np.cos(theta), np.sin(theta), 0.1 * theta], axis=1)
    near = np.array([[0.0, 0.0], [0.5, 0.2], [0.5 + 1e-13, 0.2], [1.0, 1.0]])
    for pts, vmax, amax in ((u, [0.3], [0.2]), (arc, [1.0, 1.0, 0.5], [2.0, 2.0, 1.0]), (near, [1.0, 1.0], [1.0, 1.0])):
        for kind in KINDS:
            path = blend_through(pts, 0.01, kind=kind)
            motion = time_blended(path, vmax, amax)
            t = dense_times(motion)
            q, qd, qdd = motion.evaluate(t)
            assert armtraj.check_limits(t, qd, qdd, vmax=vmax, amax=amax, rtol=RTOL).ok
            assert np.array_equal(q[-1], np.asarray(pts, dtype=float)[-1])
    assert blend_through(u, 0.01).dropped == (5,) and blend_through(near, 0.01).dropped == (2,)
    assert blend_through(u, 0.01).cusps.tolist() == [1.0]


def test_the_fuzz_failure_of_a_tight_circular_blend_is_timed():
    # make fuzz (seed 0, blend_through/circular, 1 of 1e4): a 136 degree corner blended with a radius of 1.8 mm
    # between a 6 cm and an 81 cm segment; time_optimal's automatic grid found an empty controllable set there
    # (fixed in the timing, 97c633a); three of the problem's 21 waypoints reproduce it
    w = [[-2.8322537658294804, 1.3430344266121468, -4.282698774638851, -8.653027558462945, 14.669509899992823],
         [-2.832955372247234, 1.3448636976712245, -4.287088308530047, -8.70116417986519, 14.631116311444258],
         [-2.860835918356517, 1.7446541174984223, -4.502449206724718, -8.382163348198839, 15.218604427003106]]
    vmax = np.array([8.403852206382659, 8.711001745578667, 4.6120362969347966, 6.331054532713512, 6.558656282411776])
    amax = np.array([11.533898120832276, 5.081957770145991, 20.41454997767766, 13.167406835456756, 23.351300119309357])
    path = blend_through(w, 0.0030161596982539625)
    assert path.cusps.size == 0 and path.tangent_length[0] > 0
    motion = time_blended(path, vmax, amax)
    t = dense_times(motion)
    q, qd, qdd = motion.evaluate(t)
    assert armtraj.check_limits(t, qd, qdd, vmax=vmax, amax=amax, rtol=RTOL).ok
    assert np.array_equal(q[-1], np.array(w[-1]))
    assert motion.tf == pytest.approx(toppra_duration(path, vmax, amax), rel=5e-3)


def toppra_duration(path, vmax, amax, n_grid=8000, scheme="interpolation"):
    """toppra 0.6 (seidel) on the same path, rest to rest, on a uniform grid with the path's knots added.

    Given to toppra in units of the path's length (``s / L`` from 0 to 1, positions and limits divided
    by ``L``: the same durations), so that a 1e-6 rad piece is as well conditioned as a long one.
    """
    import toppra as ta
    from toppra.interpolator import AbstractGeometricPath

    s0, L = path.t0, path.length

    class Unit(AbstractGeometricPath):
        def __call__(self, sigma, order=0):
            return path.evaluate(s0 + L * np.atleast_1d(sigma))[order] * L ** (order - 1)

        dof = property(lambda self: path.n_axes)
        path_interval = property(lambda self: np.array([0.0, 1.0]))

    grid = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_grid), (path.breakpoints - s0) / L]))
    grid = grid[(grid >= 0) & (grid <= 1)]
    kind = getattr(ta.constraint.DiscretizationType, scheme.capitalize())
    cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1) / L),
            ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1) / L, discretization_scheme=kind)]
    algo = ta.algorithm.TOPPRA(cons, Unit(), gridpoints=grid, solver_wrapper="seidel")
    _, sd, _, _ = algo.compute_parameterization(0.0, 0.0, return_data=True)
    assert sd is not None, "toppra finds no parameterisation"
    sd = np.asarray(sd, dtype=float)
    return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))  # constant s'' between grid points


def test_durations_match_toppra_on_the_same_paths():
    gaps = []
    for k, (pts, delta, vmax, amax) in enumerate(problems(9, 4, m_max=15)):
        path = blend_through(pts, delta, kind=KINDS[k % 2])
        for piece in path.pieces():
            ours = armtraj.time_optimal(piece, vmax, amax)
            gaps.append(ours.tf / toppra_duration(piece, vmax, amax) - 1)
    gaps = np.array(gaps)
    assert np.all(np.abs(gaps) <= 5e-3), gaps


def bench_blend():
    """benchmarks/bench_blend.py, the one home of the share comparison (loaded by path: benchmarks/ is no package)."""
    name = "armtraj_bench_blend"
    if name not in sys.modules:
        path = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_blend.py"
        spec = importlib.util.spec_from_file_location(name, path)
        sys.modules[name] = module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return sys.modules[name]


def test_shorter_than_a_spline_and_no_longer_than_toppra_on_a_sample_of_the_share_problems():
    # issue 21's share goal (benchmarks/bench_blend.py --share: 200 problems of 3-50 waypoints), the same
    # comparison on a seeded sample of 12 problems of 3-8 waypoints: blend_through + time_optimal shorter than
    # spline_through + time_optimal on at least 90 %, and no longer than toppra on the same path and grid unless
    # toppra's own motion leaves the limits between its grid points (and then by at most the auto grid's accuracy)
    from armtraj.timing.grid import GRID_RTOL

    bench = bench_blend()
    rows = bench.share_rows(bench.share_cases(12, seed=2123, m_max=8))
    for kind in KINDS:
        summary = bench.share_summary(rows, kind)
        assert summary["failed"] == 0 and summary["toppra_failed"] == 0
        assert summary["shorter"] >= 0.9 * summary["problems"], summary
        for r in rows:
            ours, toppra, peak = r[kind]["ours_s"], r[kind]["toppra_s"], r[kind]["toppra_peak"]
            assert ours <= toppra or (peak > 1 + RTOL and ours <= toppra * (1 + GRID_RTOL)), (kind, r)



def test_the_share_benchmark_draws_random_walks_as_it_says():
    """bench_blend --share --draw walk: 2-7 joints, 3 to m_max points, every step a new random direction (no repeat,
    no collinear continuation), the same seed the same problems; an unknown draw is refused naming the choices."""
    bench = bench_blend()
    cases = bench.share_cases(30, seed=5, m_max=9, draw="walk")
    again = bench.share_cases(30, seed=5, m_max=9, draw="walk")
    for c, d in zip(cases, again):
        assert np.array_equal(c["points"], d["points"])
        m, n = c["points"].shape
        assert 3 <= m <= 9 and 2 <= n <= 7
        steps = np.diff(c["points"], axis=0)
        size = np.linalg.norm(steps, axis=1)
        assert np.all(size > 0)
        cos = np.sum(steps[1:] * steps[:-1], axis=1) / (size[1:] * size[:-1])
        assert np.all(np.abs(cos) < 1 - 1e-9)
        assert np.any(np.isclose(c["max_deviation"] / c["scale"], bench.SHARE_DEVIATIONS, rtol=1e-12, atol=0))
    assert {c["points"].shape[1] for c in cases} != {cases[0]["points"].shape[1]}  # joints vary
    with pytest.raises(ValueError, match=r"draw must be one of \('fuzz', 'walk'\)"):
        bench.share_cases(1, draw="grid")

# --- MoveIt's own TOTG failure cases, each from the thread or test that reported it ------------------------------
#
# Waypoints and limits as MoveIt's reports and regression tests give them (moveit/moveit2,
# moveit_core/trajectory_processing/test/test_time_optimal_trajectory_generation.cpp, where each case's test
# names the issue or pull request it came from); MoveIt's path_tolerance is max_deviation.

#: moveit/moveit#1665 ("totg timing algorithm sometimes gives invalid accelerations", 1e10 where two samples get
#: nearly the same time), its regression test testLargeAccel (moveit/moveit#1729): the first two waypoints 5.7 mrad
#: apart, path_tolerance 0.1.
LARGE_ACCEL = (
    [[1.6113056281076339, -0.21400163389235427, -1.974502599739185, 9.9653618690354051e-12, -1.3810916877429624,
      1.5293902838041467],
     [1.6088016187976597, -0.21792862470933924, -1.9758628799742952, 0.00010424017303217738, -1.3835690515335755,
      1.5279972853269816],
     [1.5887695443178671, -0.24934455124521923, -1.9867451218551782, 0.00093816147756670078, -1.4033879618584812,
      1.5168532975096607],
     [1.1647412393815282, -0.91434018564402375, -2.2170946337498498, 0.018590164397622583, -1.8229041212673529,
      1.2809632867583278]],
    [0.89535390627300004, 0.89535390627300004, 0.79587013890930003, 0.92022484811399996, 0.82074108075029995,
     1.3927727430915],
    [0.82673490883799994, 0.78539816339699997, 0.60883578557700002, 3.2074759432319997, 1.4398966328939999,
     4.7292792634680003],
    0.1,
)
#: MoveIt's test2/test3: large coordinates, four corners, path_tolerance 100, amax 0.002 (MoveIt reports 1919.56 s
#: at its default time step, 1922.14 s at a step of 10).
CORNERS_AT_SCALE = (
    [[1427.0, 368.0, 690.0, 90.0], [1427.0, 368.0, 790.0, 90.0], [952.499938964844, 433.0, 1051.0, 90.0],
     [452.5, 533.0, 1051.0, 90.0], [452.5, 533.0, 951.0, 90.0]],
    [1.3, 0.67, 0.67, 0.5], [0.002] * 4, 100.0,
)
#: MoveIt's testPluginAPI (moveit/moveit#2957, "Add API stress tests for TOTG"): a Panda path with a repeated
#: waypoint and three full reversals, timed repeatedly.
PANDA_A = [-0.5, -3.52, 1.35, -2.51, -0.88, 0.63, 0.0]
PANDA_B = [0.0, -3.5, 1.4, -1.2, -1.0, -0.2, 0.0]
#: MoveIt's testLastWaypoint: seven collinear Panda waypoints in steps of 2 to 10 mrad, the last one repeated.
LAST_WAYPOINT = [[v, v, 0.0, 0.0, 0.0, 0.0, 0.0] for v in
                 (0.0, 0.009521808, 0.011902261, 0.016663165, 0.026184973, 0.034516555, 0.034516555)]


def check_timed_blend(path, motion, vmax, amax, delta):
    """Every waypoint within ``delta`` of the motion (where it passes the waypoint's blend), every limit on dense
    samples (16 per grid interval and both sides of every breakpoint), exact ends, at rest there."""
    t = dense_times(motion)
    q, qd, qdd = motion.evaluate(t)
    report = armtraj.check_limits(t, qd, qdd, vmax=vmax, amax=amax, rtol=RTOL)
    assert report.ok, report
    inner = path.waypoints[1:-1]
    at = motion.evaluate(motion.time_at(path.waypoint_s[1:-1]))[0]  # the motion where s is the blend's middle
    assert np.all(np.linalg.norm(at - inner, axis=1) <= delta * (1 + RTOL) + 4 * EPS * scale(path))
    assert np.array_equal(q[0], path.waypoints[0]) and np.array_equal(q[-1], path.waypoints[-1])
    assert np.abs(qd[[0, -1]]).max() <= 1e-12 * np.max(vmax)
    return t, q, qd, qdd


@pytest.mark.parametrize("kind", KINDS)
def test_moveits_large_acceleration_case_keeps_its_limits_everywhere(kind):
    pts, vmax, amax, delta = (np.asarray(v, dtype=float) for v in LARGE_ACCEL)
    path = blend_through(pts, float(delta), kind=kind)
    motion = time_blended(path, vmax, amax)
    _, _, _, qdd = check_timed_blend(path, motion, vmax, amax, float(delta))
    assert np.abs(qdd).max() <= amax.max()  # nowhere near MoveIt's 1e10 (its own test allows 100)
    assert motion.tf == pytest.approx(toppra_duration(path, vmax, amax), rel=5e-3)


def test_moveits_large_acceleration_case_jerk_limited_along_a_smooth_blend():
    # its first segment is 5.7 mrad long: the jerk-limited timing's quintic fit has pieces 2e-4 wide at |q| ~ 1.6,
    # whose q'' the fit once lost to rounding (Bernstein to powers: -4.1e-6 against 1.2e-7 at a fit node, refused as
    # a jump of q''); built from each piece's rise it keeps it (interfaces.quintic_hermite_power)
    pts, vmax, amax, delta = (np.asarray(v, dtype=float) for v in LARGE_ACCEL)
    path = blend_through(pts, float(delta), kind="smooth")
    jmax = 10 * amax
    motion = armtraj.time_optimal(path, vmax, amax, jmax=jmax)
    t = np.linspace(motion.t0, motion.tf, 40001)
    _, qd, qdd = motion.evaluate(t)
    assert np.all(np.abs(qd) <= vmax * (1 + RTOL)) and np.all(np.abs(qdd) <= amax * (1 + RTOL))
    assert np.all(np.abs(motion.jerk(t)) <= jmax * (1 + RTOL))


def test_moveits_single_joint_switch_is_the_closed_form_bang_bang():
    # moveit/moveit#3394 and moveit/moveit2#2084 ("TOTG can return vels/accels greater than the limits"), their test
    # testSingleDofDiscontinuity: one joint from 1.881943 to 2.600542 rad, vmax 4.54 rad/s, amax 28 rad/s^2; MoveIt
    # returned 32 and 0 where 28 and -28 hold. The triangular profile: T = 2 sqrt(d / amax), the switch at T / 2.
    p0, pf, vmax, amax = 1.881943, 2.600542, 4.54, 28.0
    path = blend_through([[p0], [pf]], 0.1)
    motion = time_blended(path, [vmax], [amax])
    d = pf - p0
    assert np.sqrt(d * amax) < vmax  # the peak speed stays under vmax: no cruise
    T = 2 * np.sqrt(d / amax)
    assert motion.tf == pytest.approx(T, rel=1e-6)
    t = dense_times(motion)
    _, qd, qdd = motion.evaluate(t)
    away = np.abs(t - T / 2) > 1e-3 * T  # the switch itself is resolved to the grid's accuracy
    assert np.all(np.abs(qdd[away, 0] - np.where(t[away] < T / 2, amax, -amax)) <= 1e-6 * amax)
    assert np.abs(qd).max() <= np.sqrt(d * amax) * (1 + RTOL)
    assert motion(0.0)[0] == p0 and motion(motion.tf)[0] == pf


def test_moveits_line_at_large_coordinates_is_the_closed_form_and_its_corners_no_slower_than_toppra():
    # MoveIt's test1: one straight step of 1 (and 5.5e-4) at coordinates of 1e3 with amax 0.00249: joint 1 binds,
    # T = 2 sqrt(1 / 0.00249) (the peak speed 0.0499 stays under vmax)
    line = [[1424.0, 984.999694824219, 2126.0, 0.0], [1423.0, 985.000244140625, 2126.0, 0.0]]
    vmax, amax = np.array([1.3, 0.67, 0.67, 0.5]), np.full(4, 0.00249)
    path = blend_through(line, 100.0)
    motion = time_blended(path, vmax, amax)
    check_timed_blend(path, motion, vmax, amax, 100.0)
    assert motion.tf == pytest.approx(2 * np.sqrt(1.0 / 0.00249), rel=1e-6)
    # test2 / test3: four corners blended within 100; no longer than toppra on the same path, and than MoveIt's
    # 1919.56 s up to the grid's accuracy (both time the circular blends of Kunz and Stilman)
    from armtraj.timing.grid import GRID_RTOL

    pts, vmax, amax, delta = (np.asarray(v, dtype=float) for v in CORNERS_AT_SCALE)
    for kind in KINDS:
        path = blend_through(pts, float(delta), kind=kind)
        motion = time_blended(path, vmax, amax)
        check_timed_blend(path, motion, vmax, amax, float(delta))
        assert motion.tf <= toppra_duration(path, vmax, amax) * (1 + GRID_RTOL)
        if kind == "circular":
            assert motion.tf <= 1919.5597888812974 * (1 + GRID_RTOL)


def test_moveits_repeated_and_reversing_panda_path_stops_at_each_reversal_and_repeats_itself():
    # testPluginAPI (moveit/moveit#2957): A, A, B, A, B, A; the repeat dropped, a cusp at each of the three
    # reversals, where the motion rests; timed twice (and from a copy of the points), the same floats
    pts = [PANDA_A, PANDA_A, PANDA_B, PANDA_A, PANDA_B, PANDA_A]
    vmax, amax = np.full(7, 1.0), np.full(7, 1.0)
    for kind in KINDS:
        path = blend_through(pts, 0.1, kind=kind)
        assert path.dropped == (1,) and path.cusps.size == 3
        motion = time_blended(path, vmax, amax)
        _, q, _, _ = check_timed_blend(path, motion, vmax, amax, 0.1)
        rest = np.array(stops(motion))
        assert rest.size == 3 and np.abs(motion.evaluate(rest)[1]).max() <= 1e-9
        assert np.allclose(motion(rest), np.array([PANDA_B, PANDA_A, PANDA_B]), rtol=0, atol=1e-9)
        again = time_blended(blend_through(np.array(pts).copy(), 0.1, kind=kind), vmax, amax)
        assert again.tf == motion.tf and np.array_equal(again(dense_times(motion)), motion(dense_times(motion)))


def test_moveits_last_waypoint_is_reached_exactly():
    # testLastWaypoint: collinear steps of a few mrad on two Panda joints, the last waypoint repeated; the motion ends
    # on that waypoint to the last bit (MoveIt checks to one epsilon)
    vmax, amax = np.full(7, 1.0), np.full(7, 1.0)
    for kind in KINDS:
        path = blend_through(LAST_WAYPOINT, 0.1, kind=kind)
        assert path.cusps.size == 0 and path.dropped == (5,)
        motion = time_blended(path, vmax, amax)
        check_timed_blend(path, motion, vmax, amax, 0.1)
        assert np.array_equal(motion(motion.tf), np.array(LAST_WAYPOINT[-1]))
        # collinear: the path is the straight line along (1, 1) / sqrt 2, of length d; each joint's amax = 1 lets
        # the path accelerate at sqrt 2, the peak joint speed stays under vmax: T = 2 sqrt(d / sqrt 2)
        d = np.sqrt(2) * LAST_WAYPOINT[-1][0]
        assert path.length == pytest.approx(d, rel=1e-12) and np.sqrt(d * np.sqrt(2)) / np.sqrt(2) < 1.0
        assert motion.tf == pytest.approx(2 * np.sqrt(d / np.sqrt(2)), rel=1e-6)


@pytest.mark.parametrize("amax", [[0.0, 1.0], [1.0, 0.0]])
def test_moveits_zero_acceleration_limit_on_a_moving_joint_is_refused(amax):
    # testRelevantZeroMaxAccelerationsInvalidateTrajectory: MoveIt returns an invalid trajectory; here a ValueError
    with pytest.raises(ValueError, match=r"amax"):
        time_blended(blend_through([[0.0, 0.0], [1.0, 1.0]], 0.1), [1.0, 1.0], amax)


def test_steps_of_a_few_1e_12_between_reversals_are_repeats_and_the_path_is_timed():
    # found trying random waypoint problems beyond the project's (steps of 1e-12 to 1e-8 of the extent): with
    # REPEAT_RTOL = 1e-12 such steps were kept, and three cusps 3e-12 apart made time_optimal find no motion between
    # them ("the path speed must be zero on the whole interval"); they are repeats now, dropped and said
    for e in (3e-12, 1.6e-11, 4e-11):  # the last point within sqrt(5) e < REPEAT_RTOL of (1, 0)
        pts = [[0.0, 0.0], [1.0, 0.0], [1.0, e], [1.0 - e, e], [1.0 - e, 2 * e]]
        for kind in KINDS:
            path = blend_through(pts, 0.05, kind=kind)
            # the last point repeats the corner (1, 0): it replaces it, and the path ends on it exactly
            assert path.dropped == (1, 2, 3) and np.array_equal(path.waypoints, np.array(pts)[[0, 4]])
            motion = time_blended(path, [1.0, 1.0], [2.0, 2.0])
            check_timed_blend(path, motion, np.ones(2), 2 * np.ones(2), 0.05)
            # every waypoint given, dropped ones too, within max_deviation of the motion (up to the repeat tolerance)
            near = np.min(np.linalg.norm(motion(dense_times(motion))[:, None, :] - np.array(pts)[None], axis=2), axis=0)
            assert np.all(near <= 0.05 + 2 * REPEAT_RTOL * 1.0)
    # a step above the tolerance is kept: three cusps, each a rest
    e = 1e-8
    path = blend_through([[0.0, 0.0], [1.0, 0.0], [1.0, e], [1.0 - e, e], [1.0 - e, 2 * e]], 0.05)
    assert path.dropped == () and path.cusps.size == 3
    assert len(stops(time_blended(path, [1.0, 1.0], [2.0, 2.0]))) == 3


def test_the_reported_totg_failures_jerk_limited_along_smooth_blends():
    # MoveIt's U-shaped path of one joint (moveit2#2600, at 1000x its 0.2 rad/s^2 there) and a densely sampled curve
    # (moveit2#3565), now with a jerk limit as well (MoveIt has none): the smooth blends timed by the jerk-limited
    # timing, which rests at the U's reversal; velocity, acceleration and jerk on dense samples, every waypoint
    # within max_deviation of the motion, and the ends reached
    u = [[0.0], [0.1], [0.3], [0.6], [1.0], [1.0], [0.7], [0.4], [0.2], [0.0]]
    theta = np.linspace(0.0, np.pi, 200)
    arc = np.stack([np.cos(theta), np.sin(theta), 0.1 * theta], axis=1)
    for pts, vmax, amax, jmax in ((u, [0.3], [0.2], [0.5]), (arc, [1.0, 1.0, 0.5], [2.0, 2.0, 1.0], [20.0, 20.0, 10.0])):
        vmax, amax, jmax = (np.asarray(v, dtype=float) for v in (vmax, amax, jmax))
        path = blend_through(pts, 0.01, kind="smooth")
        motion = armtraj.time_optimal(path, vmax, amax, jmax=jmax)
        t = np.linspace(motion.t0, motion.tf, 40001)
        q, qd, qdd = motion.evaluate(t)
        assert np.all(np.abs(qd) <= vmax * (1 + RTOL)) and np.all(np.abs(qdd) <= amax * (1 + RTOL))
        assert np.all(np.abs(motion.jerk(t)) <= jmax * (1 + RTOL))
        assert np.all(np.abs(np.diff(qdd, axis=0)) <= jmax * np.diff(t)[:, None] * (1 + 1e-6))  # no jump between
        w = np.asarray(pts, dtype=float)
        near = np.min(np.linalg.norm(q[:, None, :] - w[None], axis=2), axis=0)
        h = float(np.abs(qd).max()) * (t[1] - t[0])  # the samples' spacing along the path
        assert np.all(near <= 0.01 + h)
        assert np.abs(q[[0, -1]] - w[[0, -1]]).max() <= 1e-12 * scale(path)  # the ends (exactly: the test below)
        assert np.abs(qd[[0, -1]]).max() <= 1e-9 * vmax.max()
    assert path.cusps.size == 0 and blend_through(u, 0.01, kind="smooth").cusps.size == 1


def test_the_jerk_limited_motion_ends_on_the_last_waypoint_exactly():
    # (it ended 7e-15 (U) to 3e-14 (arc) from it: the time law's polynomial at tf, and the fit's last piece at its
    # right end, rounded; it now ends at the path's own end)
    # MoveIt's testLastWaypoint asks the end to one epsilon; time_optimal without a jerk limit ends on it exactly
    u = [[0.0], [0.1], [0.3], [0.6], [1.0], [1.0], [0.7], [0.4], [0.2], [0.0]]
    path = blend_through(u, 0.01, kind="smooth")
    plain = time_blended(path, [0.3], [0.2])
    assert np.array_equal(plain(plain.tf), np.array(u[-1]))
    jerky = armtraj.time_optimal(path, [0.3], [0.2], jmax=[0.5])
    assert np.array_equal(jerky(jerky.tf), np.array(u[-1]))


# --- any scale the floats hold ---


@pytest.mark.filterwarnings("error")  # no overflow or underflow on the way
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("seed", range(3))
def test_a_problem_scaled_by_k_gives_the_scaled_path_for_k_from_1e_300_to_1e300(kind, seed):
    """Waypoints and max_deviation times k (1e-300 .. 1e300, and the TOTG corner of 4 points): every waypoint kept,
    the deviations k times those at k = 1 and within k max_deviation, the path k times as long and at k s the
    position k times, the tangent the same and the curvature 1/k times (np.linalg.norm's squares underflowed to 0
    at 1e-300, dropping 3 of 4 waypoints, and overflowed at 1e300)."""
    rng = np.random.default_rng(300 + seed)
    cases = [(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0]]), 0.1)]
    cases += [(np.cumsum(rng.normal(size=(6, 3)), axis=0), float(rng.uniform(0.01, 0.3)))]
    exponents = np.r_[-300, 300, rng.integers(-300, 301, 6)]
    for pts, delta in cases:
        unit = blend_through(pts, delta, kind=kind)
        s = np.sort(np.r_[unit.t0, unit.tf, unit.waypoint_s, rng.uniform(unit.t0, unit.tf, 40)])
        q, dq, ddq = unit.evaluate(s)
        for e in exponents:
            k = 10.0 ** float(e)
            path = blend_through(k * pts, k * delta, kind=kind)
            assert path.dropped == () and path.waypoints.shape == pts.shape
            assert np.all(path.deviation <= k * delta * (1 + RTOL))
            np.testing.assert_allclose(path.deviation, k * unit.deviation, rtol=1e-12, atol=1e-12 * k * delta)
            assert path.length == pytest.approx(k * unit.length, rel=1e-12)
            kq, kdq, kddq = path.evaluate(np.clip(k * s, path.t0, path.tf))
            np.testing.assert_allclose(kq / k, q, rtol=1e-12, atol=1e-12 * float(np.abs(q).max()))
            np.testing.assert_allclose(kdq, dq, rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(kddq * k, ddq, rtol=1e-9, atol=1e-9 * float(np.abs(ddq).max()))


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("kind", KINDS)
def test_scales_the_floats_cannot_hold_are_refused(kind):
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0]])
    with pytest.raises(ValueError, match=r"curve beyond the float range \(curvature 1/radius.*smaller units"):
        blend_through(1e-310 * pts, 1e-311, kind=kind)  # radii of 1e-310: curvatures beyond 1.8e308
    with pytest.raises(ValueError, match=r"longer than the float range holds.*larger units"):
        blend_through(8e307 * pts, 8e306, kind=kind)
    with pytest.raises(ValueError, match=r"points span .* beyond the float range"):
        blend_through(np.array([[-1.5e308, 0.0], [1.5e308, 0.0]]), 0.0, kind=kind)
    near = blend_through(1e-307 * pts, 1e-308, kind=kind)  # just inside: held, every waypoint kept
    assert near.dropped == () and np.all(near.deviation <= 1e-308 * (1 + 1e-6))


@pytest.mark.parametrize("kind", ["circular", "smooth"])
def test_a_deviation_far_below_the_coordinates_is_kept_to_the_last_ulp(kind):
    # helper D: a zigzag at |q| ~ 3.25 with max_deviation 1e-7 deviated by 1.0000000045 of it (one ulp of 3.25):
    # blends are now planned a few float spacings inside the bound
    rng = np.random.default_rng(31)
    for offset in (3.25, 1e3, 1e6):
        for delta in (1e-7, 1e-9, 1e-11):
            n = int(rng.integers(2, 8))
            zig = offset + np.cumsum(rng.normal(0.0, 1.0, (12, n)) * np.array([1.0, -1.0] * 6)[:, None], axis=0)
            path = armtraj.blend_through(zig, delta, kind=kind)
            assert np.all(path.deviation <= delta), (offset, delta, path.deviation.max() / delta)
            q = path(path.waypoint_s)  # the path evaluated where it comes nearest each waypoint
            assert np.all(np.linalg.norm(q[1:-1] - zig[1:-1], axis=1) <= delta)
