"""armtraj.tool_blend: Pilz-style blended tool paths, against the blend-sphere definition, scipy's SLERP and an arm.

Seeded random Cartesian waypoint problems (3-10 waypoints, random orientations,
random radii that fit: some 0, some touching their neighbour's sphere, some
collinear waypoints). The references are built here from the definition, not
read from the path: the sphere points ``w_j -+ r_j y`` from the waypoints, the
arc's centre and radius from the corner's angle, the orientation on the lines
from ``scipy.spatial.transform.Slerp``, the twist from finite differences of the
poses, the tool pose from the robot's forward kinematics and twist ``J q'``.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import armtraj
from armtraj.blend import KINDS
from armtraj.tool_blend import ToolBlendPath, tool_blend

EPS = np.finfo(float).eps


# --- seeded problems ------------------------------------------------------------------------------


def radii_that_fit(rng, seg):
    """Per interior waypoint a radius within its segments and its neighbour's sphere: some 0, some touching."""
    r = np.zeros(seg.size - 1)
    for j in range(r.size):
        room = min(seg[j] - (r[j - 1] if j else 0.0), seg[j + 1])
        u = rng.uniform()
        r[j] = 0.0 if u < 0.1 else room if u < 0.2 else rng.uniform(0.05, 0.9) * room
    return r


def problem(rng, scale=1.0, m=None):
    """Waypoint positions ``(m, 3)`` (m), orientations ``(m, 3, 3)`` and radii ``(m - 2,)`` (m)."""
    m = int(rng.integers(3, 11)) if m is None else m
    p = rng.uniform(-1.0, 1.0, (m, 3))
    if m > 3 and rng.uniform() < 0.3:  # a collinear waypoint
        j = int(rng.integers(1, m - 1))
        p[j] = p[j - 1] + rng.uniform(0.3, 0.7) * (p[j + 1] - p[j - 1])
    steps = Rotation.from_rotvec(rng.uniform(-1.0, 1.0, (m - 1, 3)) * rng.uniform(0.0, 2.5, (m - 1, 1)))
    rot = [Rotation.random(random_state=int(rng.integers(1 << 31)))]
    for k in range(m - 1):
        rot.append(steps[k] * rot[-1])
    R = np.stack([q.as_matrix() for q in rot])
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    return scale * p, R, scale * radii_that_fit(rng, seg)


def problems(seed, count, scale=1.0):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield problem(rng, scale)


def as_poses(p, R):
    T = np.zeros((p.shape[0], 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, p, 1.0
    return T


def reference(p, r):
    """From the definition: segment lengths, directions, turning angles, the sphere points and the lines' spans."""
    d = np.diff(p, axis=0)
    seg = np.linalg.norm(d, axis=1)
    y = d / seg[:, None]
    alpha = np.arccos(np.clip(np.sum(y[:-1] * y[1:], axis=1), -1.0, 1.0))
    enter, leave = p[1:-1] - r[:, None] * y[:-1], p[1:-1] + r[:, None] * y[1:]
    return seg, y, alpha, enter, leave


def sides(path, s):
    """``(T, V, A)`` just left of ``s`` (the previous float) and at ``s``."""
    return path.evaluate(np.nextafter(s, -np.inf)), path.evaluate(s)


def rotation_angle(Ra, Rb):
    return np.linalg.norm(Rotation.from_matrix(np.einsum("nij,nkj->nik", Ra, Rb)).as_rotvec(), axis=1)


# --- geometry -------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
def test_the_path_leaves_and_rejoins_each_line_on_its_blend_sphere_and_stays_inside(kind):
    for p, R, r in problems(1, 40):
        path = tool_blend(p, r, orientation=R, kind=kind)
        size = float(np.ptp(p, axis=0).max())
        seg, y, alpha, enter, leave = reference(p, r)
        tol = 1e-12 * size
        # exact through the first and last pose
        T = path(np.array([0.0, path.length]))
        assert np.abs(T - as_poses(p, R)[[0, -1]]).max() <= 4 * EPS * max(size, 1.0)
        # the sphere points, where the path leaves the incoming line and rejoins the outgoing one
        Te, Ve, _ = path.evaluate(path.sphere_s[:, 0])
        Tl, Vl, _ = path.evaluate(np.nextafter(path.sphere_s[:, 1], -np.inf))  # the blend's end
        assert np.abs(Te[:, :3, 3] - enter).max(initial=0) <= tol
        assert np.abs(Tl[:, :3, 3] - leave).max(initial=0) <= tol + 4 * EPS * path.length
        b = r > 0  # tangent there to the incoming line, and to the outgoing one (a radius 0: a stop)
        assert np.abs(Ve[b, :3] - y[:-1][b]).max(initial=0) <= 1e-9
        assert np.abs(Vl[b, :3] - y[1:][b]).max(initial=0) <= 1e-9
        # between spheres: the line, its length that of the segment less both radii
        lines = np.diff(np.concatenate([[0.0], path.sphere_s.ravel(), [path.length]]))[::2]
        assert np.allclose(lines, seg - np.r_[0.0, r] - np.r_[r, 0.0], rtol=0, atol=tol)
        s = np.linspace(0.0, path.length, 20001)
        x = path(s)[:, :3, 3]
        cross = np.zeros(s.size - 1, dtype=bool)  # the sample intervals across a stop, where the path turns
        cross[np.searchsorted(s, path.stops) - 1] = True
        k = np.searchsorted(path.sphere_s.ravel(), s, side="right")  # even: on line k / 2; odd: in blend k // 2
        on_line = k % 2 == 0
        j = k[on_line] // 2
        rel = x[on_line] - p[j]
        along = np.sum(rel * y[j], axis=1)
        assert np.abs(rel - along[:, None] * y[j]).max() <= tol  # on the line through waypoints j, j + 1
        assert np.all(along >= np.r_[0.0, r][j] - tol) and np.all(along <= seg[j] - np.r_[r, 0.0][j] + tol)
        i = k[~on_line] // 2
        assert np.all(np.linalg.norm(x[~on_line] - p[i + 1], axis=1) <= r[i] + tol)  # inside sphere i + 1
        # arc length: |p'| = 1, and the samples' chords add up to the length
        assert np.allclose(np.linalg.norm(path.evaluate(s)[1][:, :3], axis=1), 1.0, rtol=0, atol=1e-12)
        chords, h = np.linalg.norm(np.diff(x, axis=0), axis=1), s[1] - s[0]
        kappa = float(np.linalg.norm(path.evaluate(s)[2][:, :3], axis=1).max())
        assert np.all(chords <= h + tol) and np.all(chords[~cross] >= h * (1 - (h * kappa) ** 2 / 12) - tol)


def test_circular_blends_are_the_arcs_tangent_to_both_lines_at_the_sphere():
    for p, R, r in problems(2, 40):
        path = tool_blend(p, r, orientation=R)
        seg, y, alpha, enter, leave = reference(p, r)
        size = float(np.ptp(p, axis=0).max())
        for j in np.flatnonzero((r > 0) & (alpha > 1e-6)):
            radius = r[j] / np.tan(alpha[j] / 2)
            normal = y[j + 1] - np.dot(y[j + 1], y[j]) * y[j]
            centre = enter[j] + radius * normal / np.linalg.norm(normal)
            s = np.linspace(path.sphere_s[j, 0], np.nextafter(path.sphere_s[j, 1], -np.inf), 201)
            T, V, A = path.evaluate(s)
            assert np.allclose(np.linalg.norm(T[:, :3, 3] - centre, axis=1), radius, rtol=1e-9, atol=1e-12 * size)
            assert np.allclose(np.linalg.norm(A[:, :3], axis=1), 1 / radius, rtol=1e-9)  # curvature 1 / radius
            assert np.diff(path.sphere_s[j])[0] == pytest.approx(alpha[j] * radius, rel=1e-9)  # arc length
            assert path.deviation[j] == pytest.approx(r[j] * np.tan(alpha[j] / 4), rel=1e-9, abs=1e-12 * size)


@pytest.mark.parametrize("kind", KINDS)
def test_position_tangent_orientation_and_turning_rate_are_continuous(kind):
    for p, R, r in problems(3, 40):
        path = tool_blend(p, r, orientation=R, kind=kind)
        knots = path.breakpoints
        assert knots[0] == 0.0 and knots[-1] == path.length and np.all(np.diff(knots) > 0)
        (Tl, Vl, Al), (Tr, Vr, Ar) = sides(path, knots[1:-1])
        stop = np.isin(knots[1:-1], path.stops)
        assert np.abs(Tl - Tr).max(initial=0) <= 1e-12 * max(1.0, float(np.abs(p).max()))
        w = max(float(np.abs(path.evaluate(np.linspace(0, path.length, 2001))[1][:, 3:]).max()), 1.0)
        assert np.abs(Vl - Vr)[~stop][:, :3].max(initial=0) <= 1e-9
        assert np.abs(Vl - Vr)[~stop][:, 3:].max(initial=0) <= 1e-9 * w
        # the stops are the radius-0 waypoints where the line turns or the turning rate changes
        seg, y, alpha, _, _ = reference(p, r)
        g = Rotation.from_matrix(np.einsum("nij,nkj->nik", R[1:], R[:-1])).as_rotvec() / seg[:, None]
        jumps = (r == 0) & ((alpha > 1e-12) | (np.linalg.norm(g[1:] - g[:-1], axis=1) > 1e-12 * np.abs(g).max()))
        assert np.allclose(path.stops, path.waypoint_s[1:-1][jumps], rtol=0, atol=0)
        if kind == "smooth":  # curvature continuous too, and the turning rate's rate (quintic mixing)
            scale = float(np.abs(path.evaluate(np.linspace(0, path.length, 2001))[2]).max())
            assert np.abs(Al - Ar)[~stop].max(initial=0) <= 1e-8 * scale


def test_orientation_is_scipys_slerp_by_distance_on_the_lines():
    for p, R, r in problems(4, 30):
        path = tool_blend(p, r, orientation=R)
        seg, y, _, _, _ = reference(p, r)
        edges = np.concatenate([[0.0], path.sphere_s.ravel(), [path.length]])
        for j in range(seg.size):
            a, b = edges[2 * j], edges[2 * j + 1]
            if b <= a:
                continue
            s = np.linspace(a, np.nextafter(b, -np.inf), 51)  # b: the next blend's (or stop's) piece
            T, V, A = path.evaluate(s)
            u = np.sum((T[:, :3, 3] - p[j]) * y[j], axis=1) / seg[j]  # distance along the line over its length
            expected = Slerp([0.0, 1.0], Rotation.from_matrix(R[j : j + 2]))(np.clip(u, 0, 1)).as_matrix()
            assert rotation_angle(T[:, :3, :3], expected).max() <= 1e-12
            rate = Rotation.from_matrix(R[j + 1] @ R[j].T).as_rotvec() / seg[j]
            assert np.abs(V[:, 3:] - rate).max() <= 1e-12 * max(1.0, float(np.linalg.norm(rate)))
            assert np.abs(A[:, 3:]).max() <= 1e-12 * max(1.0, float(np.linalg.norm(rate))) / seg[j]


@pytest.mark.parametrize("kind", KINDS)
def test_the_twist_and_its_rate_are_the_finite_differences_of_the_poses(kind):
    rng = np.random.default_rng(5)
    for p, R, r in problems(5, 20):
        path = tool_blend(p, r, orientation=R, kind=kind)
        knots = path.breakpoints
        piece = rng.integers(0, knots.size - 1, 40)
        a, b = knots[piece], knots[piece + 1]
        s = a + (b - a) * rng.uniform(0.2, 0.8, piece.size)
        h = 1e-4 * (b - a)[:, None]
        T, V, A = path.evaluate(s)
        (Tm, Vm, _), (Tp, Vp, _) = path.evaluate(s - h[:, 0]), path.evaluate(s + h[:, 0])
        dR = Rotation.from_matrix(np.einsum("nij,nkj->nik", Tp[:, :3, :3], Tm[:, :3, :3])).as_rotvec()
        fd = np.concatenate([(Tp[:, :3, 3] - Tm[:, :3, 3]), dR], axis=1) / (2 * h)
        big = max(1.0, float(np.abs(V).max()), float(np.abs(A).max()))
        assert np.abs(fd - V).max() <= 1e-6 * big
        assert np.abs((Vp - Vm) / (2 * h) - A).max() <= 1e-5 * big


def test_a_collinear_waypoint_keeps_the_line_and_blends_only_the_orientation():
    p = np.array([[0.0, 0.0, 0.0], [0.4, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    R = Rotation.from_rotvec([[0, 0, 0], [0, 0, 0.8], [0.5, 0, 0.8], [0.5, 0.3, 0.8]]).as_matrix()
    path = tool_blend(p, [0.2, 0.3], orientation=R)
    s = np.linspace(0.0, path.sphere_s[1, 0], 2001)
    T, V, _ = path.evaluate(s)
    assert np.abs(T[:, 1:3, 3]).max() <= 1e-15 and np.all(np.diff(T[:, 0, 3]) > 0)  # on the x axis throughout
    assert np.allclose(path.sphere_s[0], [0.2, 0.6], rtol=0, atol=1e-15)  # the sphere along the line
    assert path.stops.size == 0
    (Tl, Vl, _), (Tr, Vr, _) = sides(path, path.breakpoints[1:-1])
    assert np.abs(Vl - Vr).max() <= 1e-9
    assert path.turn_deviation[0] > 0  # the orientation does not pass through the waypoint's: it is blended


def test_a_reversal_with_radius_zero_is_a_stop_and_with_a_radius_is_refused():
    p = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.0, 0.0]])
    path = tool_blend(p, 0.0, orientation=np.eye(3))
    assert path.stops.tolist() == [1.0]
    assert np.array_equal(path(1.0)[:3, 3], p[1])
    with pytest.raises(ValueError, match=r"waypoint 1 .*turns by 180 deg.*give radius 0 there"):
        tool_blend(p, 0.1, orientation=np.eye(3))


def test_unit_invariance_positions_and_radii_scaled_by_k_scale_the_path_by_k():
    for k in (1e-3, 7.0, 1e3):
        for p, R, r in problems(6, 10):
            a, b = tool_blend(p, r, orientation=R), tool_blend(k * p, k * r, orientation=R)
            assert b.length == pytest.approx(k * a.length, rel=1e-12)
            assert np.allclose(b.sphere_s, k * a.sphere_s, rtol=1e-12, atol=1e-12 * k * a.length)
            knots = a.breakpoints
            s = np.concatenate([knots[:-1] + f * np.diff(knots) for f in (0.25, 0.5, 0.75)])  # off the knots
            (Ta, Va, Aa), (Tb, Vb, Ab) = a.evaluate(s), b.evaluate(np.minimum(k * s, b.length))
            assert np.allclose(Tb[:, :3, 3], k * Ta[:, :3, 3], rtol=0, atol=1e-11 * k)
            assert rotation_angle(Tb[:, :3, :3], Ta[:, :3, :3]).max() <= 1e-11
            assert np.allclose(Vb[:, :3], Va[:, :3], rtol=0, atol=1e-9)
            assert np.allclose(k * Vb[:, 3:], Va[:, 3:], rtol=1e-9, atol=1e-9 * np.abs(Va[:, 3:]).max())
            assert np.allclose(k * Ab[:, :3], Aa[:, :3], rtol=1e-9, atol=1e-9 * np.abs(Aa[:, :3]).max())  # curvature
            assert np.allclose(k * k * Ab[:, 3:], Aa[:, 3:], rtol=1e-6, atol=1e-9 * np.abs(Aa[:, 3:]).max())


def test_poses_and_positions_with_orientation_give_the_same_path():
    p, R, r = problem(np.random.default_rng(7), m=6)
    a, b = tool_blend(as_poses(p, R), r), tool_blend(p, r, orientation=R)
    s = np.linspace(0.0, a.length, 101)
    assert np.array_equal(a(s), b(s))
    one = tool_blend(p, r, orientation=R[0])  # one orientation kept: no turning anywhere
    assert np.abs(one.evaluate(s)[1][:, 3:]).max() == 0.0
    assert isinstance(a, armtraj.PosePath) and isinstance(a, ToolBlendPath)
    assert armtraj.tool_blend is tool_blend


# --- refusals -------------------------------------------------------------------------------------


def square():
    return np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])


@pytest.mark.parametrize(
    "radius, message",
    [
        ([0.6, 0.5], r"spheres of waypoints 1 and 2 overlap by 0.1 m .*make the sum at most 1 m"),
        ([1.5, 0.1], r"blend_radius at waypoint 1 \(1.5 m\) is longer than the segment from waypoint 0 to waypoint 1 "
                     r"\(1 m\) by 0.5 m"),
        ([0.1, 1.2], r"blend_radius at waypoint 2 \(1.2 m\) is longer than the segment .* by 0.2 m"),
        ([-0.1, 0.1], r"blend_radius must be >= 0 .*got -0.1 at waypoint 1"),
        ([0.1, 0.2, 0.3], r"blend_radius must be one radius .* \(2,\) for 4 waypoints, got shape \(3,\)"),
        ([0.5, 0.5 - 1e-8], r"leave a line of 1e-08 m between them.*make the radii meet"),
        (np.nan, r"blend_radius"),
    ],
)
def test_radii_that_do_not_fit_are_refused_naming_the_waypoint_and_by_how_much(radius, message):
    with pytest.raises(ValueError, match=message):
        tool_blend(square(), radius, orientation=np.eye(3))


def test_touching_spheres_are_accepted_and_meet_exactly():
    path = tool_blend(square(), [0.5, 0.5], orientation=np.eye(3))
    seg, y, alpha, enter, leave = reference(square(), np.array([0.5, 0.5]))
    assert path.sphere_s[0, 1] == path.sphere_s[1, 0]  # no line between: the arcs meet on the sphere points
    assert np.abs(path(path.sphere_s[0, 1])[:3, 3] - leave[0]).max() <= 1e-15
    reach = tool_blend(square(), [1.0, 0.0], orientation=np.eye(3))  # the first sphere reaches both neighbours
    assert reach.sphere_s[0].tolist() == [0.0, reach.waypoint_s[2]] and reach.stops.size == 1
    assert reach.stops[0] == pytest.approx(np.pi / 2, rel=4 * np.finfo(float).eps)  # from arctan2: an ulp on AVX-512


@pytest.mark.parametrize(
    "poses, kwargs, message",
    [
        (square()[[0, 1, 1, 2]], {"orientation": np.eye(3)}, r"waypoint 2 repeats the position of waypoint 1"),
        (square(), {}, r"poses are positions \(m, 3\): give orientation"),
        (as_poses(square(), np.stack([np.eye(3)] * 4)), {"orientation": np.eye(3)}, r"orientation is given with poses"),
        (square()[:1], {"orientation": np.eye(3)}, r"at least 2 waypoints"),
        (square()[:, :2], {"orientation": np.eye(3)}, r"poses must be tool poses \(m, 4, 4\) or positions \(m, 3\)"),
        (square(), {"orientation": np.stack([np.eye(3)] * 3)}, r"orientation must be one rotation \(3, 3\) or one per"),
        (square(), {"orientation": 2 * np.eye(3)}, r"orientation .*from a rotation"),
        (square(), {"orientation": np.eye(3), "kind": "spline"}, r"kind must be one of"),
    ],
)
def test_bad_waypoints_are_refused_saying_what_would_do(poses, kwargs, message):
    with pytest.raises(ValueError, match=message):
        tool_blend(poses, 0.1, **kwargs)


def test_the_path_refuses_arc_lengths_outside_it_and_coordinates():
    path = tool_blend(square(), 0.2, orientation=np.eye(3))
    with pytest.raises(ValueError, match=r"s must lie in \[t0, tf\]"):
        path.evaluate(path.length * 1.01)
    with pytest.raises(ValueError, match=r"not a motion in time.*joint_path"):
        path.coordinates([0.0])
    with pytest.raises(ValueError, match=r"joint_path"):
        armtraj.time_optimal(path, 1.0, 1.0)


# --- through an arm, timed ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ur5():
    return armtraj.models.ur5()


def arm_problem(arm, seed, m=5):
    """Waypoints within 0.12 m and 0.35 rad of a well-conditioned posture of the arm."""
    rng = np.random.default_rng(seed)
    posture = [0.3, -1.2, 1.5, -1.8, -1.5, 0.2] if arm.n == 6 else [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]
    home = arm.pose(np.array(posture))
    p = home[:3, 3] + rng.uniform(-0.12, 0.12, (m, 3))
    R = Rotation.from_rotvec(rng.uniform(-0.35, 0.35, (m, 3))).as_matrix() @ home[:3, :3]
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    return p, R, radii_that_fit(rng, seg)


def check_arm_path(arm, path, jp, size):
    s = np.linspace(0.0, path.length, 2001)
    q, dq, _ = jp.evaluate(s)
    T, V, _ = path.evaluate(s)
    fk = arm.pose(q)
    assert np.abs(fk[:, :3, 3] - T[:, :3, 3]).max() <= 1e-9 * size  # the IK residual, position
    assert rotation_angle(fk[:, :3, :3], T[:, :3, :3]).max() <= 1e-9  # and orientation
    twist = np.einsum("nij,nj->ni", arm.geometric_jacobian(q), dq)  # J q' is the path's twist
    assert np.abs(twist - V).max() <= 1e-7 * max(1.0, float(np.abs(V).max()))


@pytest.mark.parametrize("seed", [1, 2])
def test_a_ur5_follows_the_tool_path_and_is_timed_within_its_joint_limits(ur5, seed):
    p, R, r = arm_problem(ur5, seed)
    path = tool_blend(p, r, orientation=R)
    jp = armtraj.joint_path(ur5, path)
    check_arm_path(ur5, path, jp, 0.24)
    assert ur5.singularity_measure(jp(np.linspace(0.0, path.length, 501))).min() > 0.01  # a well-conditioned draw
    vmax, amax = ur5.limits.vmax, np.full(6, 6.0)
    timed = armtraj.time_optimal(jp, vmax, amax, limits=ur5.limits)
    t = np.linspace(timed.t0, timed.tf, 20001)
    q, qd, qdd = timed.evaluate(t)
    assert np.all(np.abs(qd) <= vmax * (1 + 1e-9)) and np.all(np.abs(qdd) <= amax * (1 + 1e-9))
    lo, hi = np.asarray(ur5.qlim, dtype=float).T
    assert np.all(q >= lo) and np.all(q <= hi)
    assert np.abs(qd[[0, -1]]).max() <= 1e-12 * vmax.max()  # from rest to rest
    ends = ur5.pose(q[[0, -1]])
    assert np.abs(ends - as_poses(p, R)[[0, -1]]).max() <= 1e-9  # through the first and last pose
    assert np.abs(np.diff(q, axis=0)).max() <= vmax.max() * (t[1] - t[0]) * (1 + 1e-9)  # continuous
    s = timed.s(t)[0]
    tool = ur5.pose(q)[:, :3, 3]
    assert np.abs(tool - path(s)[:, :3, 3]).max() <= 1e-8  # the timed motion runs the tool path
    # and a motion that stops at a radius-0 waypoint comes to rest there
    if path.stops.size:
        at = np.interp(path.stops, s, t)
        assert np.abs(timed.evaluate(at)[1]).max() <= 1e-6 * vmax.max()


def test_a_seven_joint_panda_follows_the_tool_path_with_its_redundancy_resolved():
    panda = armtraj.models.panda()
    p, R, r = arm_problem(panda, 3, m=4)
    path = tool_blend(p, r, orientation=R, kind="smooth")
    jp = armtraj.joint_path(panda, path)
    check_arm_path(panda, path, jp, 0.24)


def test_a_ur5_timed_under_a_collaborative_tool_speed_keeps_it_between_samples(ur5):
    p, R, r = arm_problem(ur5, 2)
    path = tool_blend(p, r, orientation=R)
    jp = armtraj.joint_path(ur5, path)
    vmax, amax, v_tool, w_tool = ur5.limits.vmax, np.full(6, 6.0), 0.25, 1.0
    timed = armtraj.time_optimal(jp, vmax, amax, limits=ur5.limits, robot=ur5, tool_speed=(v_tool, w_tool))
    t = np.linspace(timed.t0, timed.tf, 20001)
    q, qd, qdd = timed.evaluate(t)
    assert np.all(np.abs(qd) <= vmax * (1 + 1e-9)) and np.all(np.abs(qdd) <= amax * (1 + 1e-9))
    J = ur5.geometric_jacobian(q)
    v = np.linalg.norm(np.einsum("nij,nj->ni", J[:, :3], qd), axis=1)
    w = np.linalg.norm(np.einsum("nij,nj->ni", J[:, 3:], qd), axis=1)
    assert v.max() <= v_tool * (1 + 1e-9) and w.max() <= w_tool * (1 + 1e-9)
    # s is the tool's arc length, so the path speed is the tool's speed: the same bound, read without the arm
    s, sd, _ = timed.s(t)
    assert np.allclose(sd, v, rtol=1e-6, atol=1e-9 * v_tool)
    assert timed.tf >= path.length / v_tool  # no motion covers the length faster
    assert v.max() >= v_tool * (1 - 1e-3)  # and the limit binds somewhere


def test_a_smooth_tool_blend_through_a_ur5_takes_a_jerk_limit(ur5):
    # clothoid position blends and the quintic orientation mixing: q'' continuous along the joint path, so a
    # jerk-limited timing need not stop at the blends
    p, R, _ = arm_problem(ur5, 2)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    path = tool_blend(p, 0.3 * np.minimum(seg[:-1], seg[1:]), orientation=R, kind="smooth")
    jp = armtraj.joint_path(ur5, path)
    vmax, amax, jmax = ur5.limits.vmax, 6.0, 60.0
    timed = armtraj.time_optimal(jp, vmax, amax, jmax=jmax)
    t = np.linspace(0.0, timed.tf, 20001)
    q, qd, qdd = timed.evaluate(t)
    assert np.all(np.abs(qd) <= vmax * (1 + 1e-9)) and np.abs(qdd).max() <= amax * (1 + 1e-9)
    assert np.abs(timed.jerk(t)).max() <= jmax * (1 + 1e-9)
    assert np.abs(np.diff(qdd, axis=0)).max() <= jmax * (t[1] - t[0]) * (1 + 1e-6)  # no jump anywhere
    assert np.abs(ur5.pose(q[[0, -1]]) - as_poses(p, R)[[0, -1]]).max() <= 1e-9
