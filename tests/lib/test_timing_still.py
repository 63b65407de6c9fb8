"""Joints that stand still while their derivatives are rounding noise, and problems stretched in time.

A joint held still by an IK (the UR5's wrist along a tool line with the tool kept vertical) has
``|q'| ~ 1e-17``: its acceleration row divided by ``q'`` has ``alpha ~ 1e17`` and a ``beta`` of noise.
References from elsewhere: toppra 0.6.10 on the same paths and grids; the same path with its still
joints exactly still (``q' = q'' = 0``), which the noise must not change; a brute-force Fourier-Motzkin
projection of the rows (every pair formed); the limits on 20001 samples in time.
"""

import numpy as np
import pytest

import armtraj
from armtraj.interfaces import GeometricPath
from armtraj.timing import straight_path, time_optimal, tool_speeds, toppra_reference, velocity_limit_curve
from armtraj.timing.rows import STILL_RTOL, abs_rows, pair_caps

#: Issue 18: durations within 0.5 % of toppra's on the same grid.
TOPPRA_RTOL = 5e-3
#: Relative excess over a limit allowed anywhere on the motion, between grid points too (issue 18: 1e-9).
BETWEEN_RTOL = 1e-9
#: The noise injected into the still joints' derivatives, relative to the largest joint's at the same s.
NOISE_LEVELS = (1e-17, 1e-13)


class NoisyPath(GeometricPath):
    """``inner`` with joints ``still`` held still, their ``q'`` and ``q''`` replaced by ``level`` times the
    largest joint's at the same ``s`` times an erratic function of ``s`` in ``[-1, 1]`` (noise, but the same at
    the same ``s``); ``level = 0``: exactly still. ``knots``: whether it names the inner path's knots."""

    def __init__(self, inner, still, level, seed, knots=True):
        self.inner, self.still, self.level, self.knots = inner, np.asarray(still), float(level), knots
        self.phase = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, (2, inner.n_axes))

    t0 = property(lambda self: self.inner.t0)
    tf = property(lambda self: self.inner.tf)
    n_axes = property(lambda self: self.inner.n_axes)

    @property
    def breakpoints(self):
        return self.inner.breakpoints if self.knots else None

    def evaluate(self, s):
        q, dq, ddq = (np.array(v, dtype=float) for v in self.inner.evaluate(s))
        s1 = np.atleast_1d(np.asarray(s, dtype=float))
        dq, ddq = np.atleast_2d(dq), np.atleast_2d(ddq)
        for k, d in enumerate((dq, ddq)):
            scale = np.abs(d).max(axis=1, keepdims=True)
            noise = np.sin((1e7, 3.3e7)[k] * (s1[:, None] - self.inner.t0) / (self.inner.tf - self.inner.t0)
                           + self.phase[k])
            d[:, self.still] = (self.level * scale * noise)[:, self.still]
        if np.ndim(s) == 0:
            return q, dq[0], ddq[0]
        return q, dq, ddq


def still_spline(rng, n, still, m=5):
    """A clamped cubic spline through ``m`` random points with joints ``still`` at 0.3 throughout."""
    pts = rng.uniform(-1.0, 1.0, (m, n))
    pts[:, still] = 0.3
    h = 1.0 / (m - 1)
    return armtraj.spline_through(np.linspace(0.0, 1.0, m), pts, v0=(pts[1] - pts[0]) / h, vf=(pts[-1] - pts[-2]) / h)


def peak_ratio(timed, n=20001):
    rv, ra = timed.limit_ratios(timed.sample(n))
    return max(float(rv.max()), float(ra.max()))


@pytest.fixture(scope="module")
def ur5_vertical():
    """The issue's repro: a UR5 tool line with the tool kept vertical (yawing 30 degrees); joint 5 does not move."""
    ur5 = armtraj.models.ur5()
    down = np.diag([1.0, -1.0, -1.0])

    def pose(p, yaw):
        c, s = np.cos(yaw), np.sin(yaw)
        T = np.eye(4)
        T[:3, :3] = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ down
        T[:3, 3] = p
        return T

    path = armtraj.joint_path(ur5, armtraj.pose_path(pose([0.2, 0.26, 0.4], 0.0), pose([0.4, 0.45, 0.2], np.pi / 6),
                                                     straight_path([0.0], [1.0])))
    return ur5, path


def test_the_still_joint_of_the_repro_is_rounding_noise(ur5_vertical):
    # the premise: joint 5's q' and q'' are at rounding level beside the others' (else this file tests nothing)
    _, path = ur5_vertical
    _, dq, ddq = path.evaluate(np.linspace(0.0, 1.0, 2001))
    assert 0 < np.abs(dq[:, 4]).max() <= 1e-14 * np.abs(dq).max()
    assert 0 < np.abs(ddq[:, 4]).max() <= 1e-14 * np.abs(ddq).max()


@pytest.mark.parametrize("n_grid", [100, 400, 1000, None])
def test_ur5_vertical_tool_line_matches_toppra_and_holds_the_limits(ur5_vertical, n_grid):
    ur5, path = ur5_vertical
    ours = time_optimal(path, ur5.limits.vmax, 4.0, n_grid=n_grid)
    ref = toppra_reference(path, ur5.limits.vmax, 4.0, n_grid=n_grid or 1000)
    assert ours.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)
    assert peak_ratio(ours) <= 1 + BETWEEN_RTOL


def test_velocity_limit_curve_of_the_repro_is_finite_and_ignores_the_noise(ur5_vertical):
    ur5, path = ur5_vertical
    s = np.linspace(0.0, 1.0, 2001)
    with np.errstate(all="raise"):
        sd_v, sd_a = velocity_limit_curve(path, ur5.limits.vmax, 4.0, s)
    assert np.all(np.isfinite(sd_v)) and np.all(np.isfinite(sd_a)) and np.all(sd_a > 0)
    exact = NoisyPath(path, [4], 0.0, 0)  # joint 5 exactly still
    ev, ea = velocity_limit_curve(exact, ur5.limits.vmax, 4.0, s)
    np.testing.assert_allclose(sd_v, ev, rtol=1e-12)
    np.testing.assert_allclose(sd_a, ea, rtol=1e-9)


@pytest.mark.parametrize("seed", range(6))
def test_noise_on_still_joints_changes_nothing_and_matches_toppra(seed):
    # one or two joints held still, noise of 1e-17 .. 1e-13 (relative) in their q' and q''; the path naming its
    # knots or not (then found on the samples, where the noise must not make knots nor steer the search)
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 7))
    still = rng.choice(n, int(rng.integers(1, 3)), replace=False)
    inner = still_spline(rng, n, still)
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 3.0, n)
    level = 10 ** rng.uniform(np.log10(NOISE_LEVELS[0]), np.log10(NOISE_LEVELS[1]))
    knots = bool(seed % 2)
    noisy, exact = NoisyPath(inner, still, level, seed, knots), NoisyPath(inner, still, 0.0, seed, knots)
    for n_grid in (100, 1000, None):
        ours, held = time_optimal(noisy, vmax, amax, n_grid=n_grid), time_optimal(exact, vmax, amax, n_grid=n_grid)
        assert ours.tf == pytest.approx(held.tf, rel=1e-9)
        assert ours.info["knots_found"] == held.info["knots_found"]
        assert ours.grid.size == held.grid.size
        assert peak_ratio(ours) <= 1 + BETWEEN_RTOL
        ref = toppra_reference(noisy, vmax, amax, n_grid=ours.grid.size if n_grid is None else n_grid)
        assert ours.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)


def test_torque_and_tool_speed_limits_on_the_vertical_tool_line(ur5_vertical):
    from pathlib import Path

    ur5, path = ur5_vertical
    arm = armtraj.from_urdf(Path(__file__).parent.parent / "data" / "urdf" / "ur5_robot.urdf", tip="tool0")
    q = path.evaluate(np.linspace(0.0, 1.0, 2001))[0]
    effort = np.maximum(0.5 * arm.limits.effort, 1.3 * np.abs(arm.gravity(q)).max(axis=0))
    amax = 30.0  # high, so that the torques bind
    for kw in (dict(effort=effort), dict(tool_speed=(0.25, None))):
        ours = time_optimal(path, ur5.limits.vmax, amax, n_grid=100, robot=arm, **kw)
        ref = toppra_reference(path, ur5.limits.vmax, amax, n_grid=100, robot=arm, **kw)
        assert ours.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)
        t = np.linspace(0.0, ours.tf, 20001)
        qq, qd, qdd = ours.evaluate(t)
        assert np.all(np.abs(qd) <= ur5.limits.vmax * (1 + BETWEEN_RTOL)) and np.all(np.abs(qdd) <= amax * (1 + BETWEEN_RTOL))
        if "effort" in kw:
            assert np.all(np.abs(arm.inverse_dynamics(qq, qd, qdd)) <= effort * (1 + BETWEEN_RTOL))
        else:
            assert tool_speeds(ours, t)[:, 0].max() <= 0.25 * (1 + BETWEEN_RTOL)


def brute_caps(alpha, beta, au, bu, alpha_lo):
    """The projection by forming every pair: ``min (alpha_up_k + alpha_lo_j) / (beta_k - beta_j)`` over pairs with
    ``beta_k > beta_j`` (upper rows: the acceleration rows and the extra rows; lower: the acceleration rows)."""
    out = np.full(alpha.shape[0], np.inf)
    up_a, up_b = np.concatenate([alpha, au], axis=1), np.concatenate([beta, bu], axis=1)
    for i in range(alpha.shape[0]):
        for ak, bk in zip(up_a[i], up_b[i]):
            for aj, bj in zip(alpha_lo[i], beta[i]):
                if bk > bj and np.isfinite(ak) and np.isfinite(aj):
                    out[i] = min(out[i], (ak + aj) / (bk - bj))
    return out


@pytest.mark.parametrize("seed", range(5))
def test_pair_caps_equals_every_pair_and_is_never_negative(seed):
    # rows of a moving joint, rows of a joint whose q' is noise (alpha ~ 1e17, beta noise of either sign, any
    # size), velocity rows, offset rows; the caps are the brute-force projection, >= 0, never NaN
    rng = np.random.default_rng(seed)
    M, R, V = 200, 7, 3
    alpha = rng.uniform(0.1, 10.0, (M, R))
    beta = rng.normal(0.0, 3.0, (M, R))
    noise = rng.random((M, R)) < 0.2
    alpha[noise] = 10 ** rng.uniform(12, 18, noise.sum())
    beta[noise] = rng.normal(0.0, 1.0, noise.sum()) * 10 ** rng.uniform(-2, 4, noise.sum())
    alpha_lo = alpha * np.where(rng.random((M, R)) < 0.3, rng.uniform(0.0, 2.0, (M, R)), 1.0)
    au, bu = rng.uniform(0.1, 10.0, (M, V)), rng.uniform(0.1, 5.0, (M, V))
    x = pair_caps(alpha, beta, au, bu, alpha_lo)
    assert np.all(x >= 0) and not np.isnan(x).any()
    np.testing.assert_allclose(x, brute_caps(alpha, beta, au, bu, alpha_lo), rtol=1e-12)


def test_still_rows_bound_the_path_speed_alone_and_are_unit_invariant():
    # a point where joint 2's q' is noise: its row bounds x alone, by |q''| x <= amax; the same in other units
    dq = np.array([[0.8, 3e-17, -0.5]])
    ddq = np.array([[0.2, 1.5, 0.1]])
    amax = np.array([[2.0, 3.0, 1.0]])
    alpha, beta, xcap = abs_rows(dq, ddq, amax)
    assert np.isinf(alpha[0, 1]) and beta[0, 1] == 0 and xcap[0] == pytest.approx(3.0 / 1.5, rel=1e-15)
    unit = np.array([[1.0, 1e3, 1.0]])  # joint 2 in other units (milli-), its limit with it
    a2, b2, x2 = abs_rows(dq * unit, ddq * unit, amax * unit)
    assert np.isinf(a2[0, 1]) and x2[0] == pytest.approx(xcap[0], rel=1e-15)
    # a joint just above the threshold keeps its coupling to u
    moving = np.array([[0.8, 10 * STILL_RTOL * 0.8 * 3.0 / 2.0, -0.5]])
    assert np.isfinite(abs_rows(moving, ddq, amax)[0][0, 1])


# --- the time slack of a result, relative to its own span (item 2) ---------------------------------------------


@pytest.mark.parametrize("stretch", [1e-6, 1.0, 1e6])
def test_time_slack_is_relative_to_the_motions_span(stretch):
    # the same problem stretched in time (limits for a motion `stretch` times slower): the same duration scaled, the
    # same motion at scaled times, and the same relative overshoot refused or accepted at every scale
    rng = np.random.default_rng(7)
    path = still_spline(rng, 3, [])
    vmax, amax = rng.uniform(0.5, 2.0, 3), rng.uniform(0.5, 3.0, 3)
    base = time_optimal(path, vmax, amax, n_grid=100)
    timed = time_optimal(path, vmax / stretch, amax / stretch**2, n_grid=100)
    assert timed.tf == pytest.approx(base.tf * stretch, rel=1e-12)
    tb = base.sample(51)
    np.testing.assert_allclose(timed(tb * stretch), base(tb), rtol=1e-9, atol=1e-12)
    tf = timed.tf
    timed(tf * (1 + 1e-12))  # rounding of the end time: accepted
    for bad in (tf * (1 + 1e-6), -1e-6 * tf):
        with pytest.raises(ValueError, match=r"t must lie in \[t0, tf\]"):
            timed(bad)
        with pytest.raises(ValueError, match=r"t must lie in \[t0, tf\]"):
            timed.s(bad)


@pytest.mark.parametrize("stretch", [1e-6, 1e6])
def test_velocity_limit_curve_refuses_s_outside_a_stretched_range(stretch):
    line = straight_path([0.0, 0.0], [1.0, 2.0], s_end=stretch)
    sd_v, _ = velocity_limit_curve(line, 1.0, 1.0, [0.0, stretch * (1 + 1e-12)])
    assert sd_v.tolist() == pytest.approx([0.5 * stretch, 0.5 * stretch], rel=1e-12)
    with pytest.raises(ValueError, match="s must lie in the path's range"):
        velocity_limit_curve(line, 1.0, 1.0, [0.0, stretch * (1 + 1e-6)])
