"""armtraj.poses: rotation vectors against scipy, SLERP pose paths against scipy's ``Slerp``, twists against
finite differences, scale and time invariance, and the rigidity checks at the boundary."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import armtraj
from armtraj.poses import check_transform, nearest_rotation, pose_path, rotation_from_rotvec, rotvec, slerp

SEEDS = range(6)


def random_pose(rng, size=1.0):
    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
    T[:3, 3] = rng.uniform(-size, size, 3)
    return T


def timing(tf, kind):
    if kind == "cubic":
        return armtraj.cubic([0.0], [1.0], tf)
    if kind == "quintic":
        return armtraj.quintic([0.0], [1.0], tf)
    return armtraj.lspb([0.0], [1.0], tf, vmax=1.5 / tf)


@pytest.mark.parametrize("seed", SEEDS)
def test_rotvec_inverts_rodrigues_at_every_angle(seed):
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=(50, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = np.concatenate([rng.uniform(0, np.pi, 46), [0.0, 1e-9, np.pi - 1e-9, np.pi - 1e-4]])
    w = axis * angle[:, None]
    R = rotation_from_rotvec(w)
    np.testing.assert_allclose(R, Rotation.from_rotvec(w).as_matrix(), atol=1e-14)
    back = rotvec(R)
    np.testing.assert_allclose(rotation_from_rotvec(back), R, atol=1e-12)
    np.testing.assert_allclose(back[:-2], w[:-2], atol=1e-9)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind", ["cubic", "quintic", "lspb"])
def test_pose_path_equals_scipy_slerp(seed, kind):
    rng = np.random.default_rng(seed)
    T0, Tf = random_pose(rng), random_pose(rng)
    tf = float(rng.uniform(0.5, 10))
    path = pose_path(T0, Tf, timing(tf, kind))
    t = np.linspace(0, tf, 41)
    T, V, A = path.evaluate(t)
    s = timing(tf, kind)(t)[:, 0]
    assert np.all((s > -1e-12) & (s < 1 + 1e-12))
    s = np.clip(s, 0.0, 1.0)  # scipy rejects 1 + 1e-16 from round-off
    ref = Slerp([0.0, 1.0], Rotation.from_matrix([T0[:3, :3], Tf[:3, :3]]))(s).as_matrix()
    np.testing.assert_allclose(T[:, :3, :3], ref, atol=1e-12)
    np.testing.assert_allclose(T[:, :3, 3], T0[:3, 3] + s[:, None] * (Tf[:3, 3] - T0[:3, 3]), atol=1e-14)
    np.testing.assert_allclose(T[[0, -1]], [T0, Tf], atol=1e-12)
    np.testing.assert_allclose(slerp(T0[:3, :3], Tf[:3, :3], s), ref, atol=1e-12)


@pytest.mark.parametrize("angle", [0.0, 1e-300, 1e-170, 1e-9, 1.0, 3.0])
def test_pose_path_turns_by_s_times_its_rotation_at_any_angle(angle):
    rng = np.random.default_rng(int(angle * 1e3) % 97)
    axis = rng.normal(size=3)
    w = angle * axis / np.linalg.norm(axis)
    t = np.linspace(0.0, 2.0, 9)
    s = timing(2.0, "cubic")(t)[:, 0]
    for T0 in (random_pose(rng), np.eye(4)):  # from the identity, the turn is the off-diagonal entries alone
        Tf = T0.copy()
        Tf[:3, :3] = rotation_from_rotvec(w) @ T0[:3, :3]
        path = pose_path(T0, Tf, timing(2.0, "cubic"))
        T = path.evaluate(t)[0]
        ref = rotation_from_rotvec(s[:, None] * path.axis_angle) @ T0[:3, :3]
        np.testing.assert_allclose(T[:, :3, :3], ref, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (t.size, 4)))
        assert np.all(np.isfinite(T))
    off = ~np.eye(3, dtype=bool)  # to their own digits, even at 1e-300 rad
    np.testing.assert_allclose(T[:, :3, :3][:, off], ref[:, off], rtol=1e-14, atol=1e-16 * angle)


@pytest.mark.parametrize("seed", SEEDS)
def test_twist_and_its_rate_equal_finite_differences(seed):
    rng = np.random.default_rng(seed)
    tf = float(rng.uniform(1, 5))
    path = pose_path(random_pose(rng), random_pose(rng), armtraj.quintic([0.0], [1.0], tf))
    t = np.linspace(0.1, tf - 0.1, 9)
    h = 1e-5 * tf
    T, V, A = path.evaluate(t)
    Tp, Vp, _ = path.evaluate(t + h)
    Tm, Vm, _ = path.evaluate(t - h)
    v_fd = (Tp[:, :3, 3] - Tm[:, :3, 3]) / (2 * h)
    W = (Tp[:, :3, :3] - Tm[:, :3, :3]) / (2 * h) @ np.swapaxes(T[:, :3, :3], 1, 2)
    w_fd = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=1)
    scale = np.abs(V).max()
    np.testing.assert_allclose(V, np.concatenate([v_fd, w_fd], axis=1), atol=1e-7 * scale)
    np.testing.assert_allclose(A, (Vp - Vm) / (2 * h), atol=1e-6 * np.abs(A).max())


@pytest.mark.parametrize("seed", SEEDS)
def test_scaled_in_space_and_stretched_in_time(seed):
    rng = np.random.default_rng(seed)
    T0, Tf = random_pose(rng), random_pose(rng)
    tf = float(rng.uniform(1, 5))
    base = pose_path(T0, Tf, armtraj.cubic([0.0], [1.0], tf))
    t = np.linspace(0, tf, 17)
    T, V, A = base.evaluate(t)
    for k, c in ((1e-4, 1e3), (1e4, 1e-3), (3.0, 7.0)):
        S0, Sf = T0.copy(), Tf.copy()
        S0[:3, 3] *= k
        Sf[:3, 3] *= k
        Ts, Vs, As = pose_path(S0, Sf, armtraj.cubic([0.0], [1.0], c * tf)).evaluate(c * t)
        np.testing.assert_allclose(Ts[:, :3, 3], k * T[:, :3, 3], rtol=1e-12, atol=1e-14 * k)
        np.testing.assert_allclose(Ts[:, :3, :3], T[:, :3, :3], atol=1e-13)
        np.testing.assert_allclose(Vs[:, :3], k / c * V[:, :3], rtol=1e-10, atol=1e-13 * k / c * np.abs(V).max())
        np.testing.assert_allclose(Vs[:, 3:], V[:, 3:] / c, rtol=1e-10, atol=1e-13 / c * np.abs(V).max())
        np.testing.assert_allclose(As[:, 3:], A[:, 3:] / c**2, rtol=1e-9, atol=1e-12 / c**2 * np.abs(A).max())


@pytest.mark.parametrize(
    "args, match",
    [
        ((None, np.eye(4), "cubic"), "T0 must be a 4x4"),
        ((np.eye(4), np.ones((4, 4)), "cubic"), "Tf is not a rigid transform"),
        ((np.eye(3), np.eye(4), "cubic"), r"T0 must have shape \(\.\.\., 4, 4\)"),
        ((np.full((4, 4), np.nan), np.eye(4), "cubic"), "T0 must be finite"),
        ((np.eye(4), np.eye(4), None), "timing must be an armtraj Trajectory"),
        ((np.eye(4), np.eye(4), "two-axes"), "timing must have 1 axis"),
        ((np.eye(4), np.eye(4), "not-0-to-1"), "timing must run from s = 0"),
        ((np.stack([np.eye(4)] * 2), np.eye(4), "cubic"), "each be one 4x4"),
    ],
)
def test_bad_pose_paths(args, match):
    T0, Tf, kind = args
    timings = {"cubic": armtraj.cubic([0.0], [1.0], 2.0), "two-axes": armtraj.cubic([0.0, 0.0], [1.0, 1.0], 2.0),
               "not-0-to-1": armtraj.cubic([0.0], [2.0], 2.0), None: None}
    with pytest.raises(ValueError, match=match):
        pose_path(T0, Tf, timings[kind])


def _pose(w=(0.3, -0.2, 0.5), p=(0.1, 0.2, 0.3)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rotation_from_rotvec(list(w)), p
    return T


def test_a_float32_pose_is_taken_as_rigid_and_made_rigid():
    # issue 18: a float32 pose (rotation error ~1e-7) was refused by the 1e-9 test
    T32 = _pose().astype(np.float32)
    path = pose_path(T32, _pose((0.0, 0.0, 1.0)), armtraj.cubic([0.0], [1.0], 1.0))
    R = path.T0[:3, :3]
    assert np.abs(R.T @ R - np.eye(3)).max() < 1e-14
    np.testing.assert_allclose(path.T0, _pose(), atol=1e-6)  # the nearest rotation: what float32 rounded
    stack = check_transform(np.stack([_pose(), T32.astype(float)]), "T")
    assert np.array_equal(stack[0], _pose())  # an exact pose is left as it is


def test_a_pose_far_from_rigid_says_how_far_and_what_to_do():
    T4 = np.round(_pose(), 4)  # four decimals: ~6e-5 from a rotation
    with pytest.raises(ValueError, match=r"T0 is not a rigid transform: its 3x3 block is .*e-05 from a rotation .*nearest_rotation"):
        pose_path(T4, _pose(), armtraj.cubic([0.0], [1.0], 1.0))
    fixed = T4.copy()
    fixed[:3, :3] = nearest_rotation(T4[:3, :3])
    assert np.array_equal(check_transform(fixed, "T0"), fixed)
    mirror = _pose()
    mirror[:3, 0] *= -1
    with pytest.raises(ValueError, match=r"Tf is not a rigid transform: .*det = -1, a reflection"):
        pose_path(_pose(), mirror, armtraj.cubic([0.0], [1.0], 1.0))
    bottom = _pose()
    bottom[3, 0] = 1e-3
    with pytest.raises(ValueError, match=r"T at index \(1,\) is not a rigid transform: its last row is 1.0e-03 from"):
        check_transform(np.stack([_pose(), bottom]), "T")


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind", ["cubic", "quintic", "lspb"])
def test_the_six_coordinates_are_position_and_rotation_vector_with_the_twist_as_rate(seed, kind):
    rng = np.random.default_rng(seed)
    T0, Tf = random_pose(rng), random_pose(rng)
    path = pose_path(T0, Tf, timing(rng.uniform(0.5, 5.0), kind))
    t = np.linspace(path.t0, path.tf, 41)
    x, V, A = path.coordinates(t)
    T, V_pose, A_pose = path.evaluate(t)
    np.testing.assert_array_equal(V, V_pose)  # the axis is fixed: the rates are the twist and its rate exactly
    np.testing.assert_array_equal(A, A_pose)
    np.testing.assert_allclose(x[:, :3], T[:, :3, 3], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(rotation_from_rotvec(x[:, 3:]) @ T0[:3, :3], T[:, :3, :3], atol=1e-12)
    s = path.at_rate(20.0)
    assert s.space == "task" and s.n_axes == 6 and s.t[-1] == path.tf
    pp = path.to_ppoly()
    assert pp.exact and pp.fit_error == 0.0
    np.testing.assert_allclose(pp(t), x, rtol=1e-12, atol=1e-12 * np.abs(x).max())
    np.testing.assert_allclose(pp.derivative()(t), V, rtol=1e-10, atol=1e-10 * (np.abs(V).max() + 1))
    np.testing.assert_array_equal(path.breakpoints, path.timing.breakpoints)
    assert repr(path).startswith("PosePath(method='pose', n_axes=6") and len(repr(path)) < 200


@pytest.mark.parametrize("seed", range(3))
def test_nearest_rotation_is_scipys_polar_factor_and_leaves_rotations_alone(seed):
    from scipy.linalg import polar

    rng = np.random.default_rng(seed)
    R = Rotation.random(20, random_state=seed).as_matrix()
    noisy = R + rng.normal(scale=10.0 ** rng.uniform(-8, -2), size=R.shape)
    got = nearest_rotation(noisy)
    np.testing.assert_allclose(got, [polar(m)[0] for m in noisy], atol=1e-12)
    np.testing.assert_allclose(np.swapaxes(got, 1, 2) @ got, np.broadcast_to(np.eye(3), got.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(got), 1.0, rtol=1e-14)
    np.testing.assert_allclose(nearest_rotation(R), R, atol=1e-14)
    with pytest.raises(ValueError, match="det R > 0"):
        nearest_rotation(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match=r"R must have shape \(\.\.\., 3, 3\)"):
        nearest_rotation(np.eye(4))
