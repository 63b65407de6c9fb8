"""No input gives a wrong answer at the float range's edges: values near 1e300 and 1e-300, every call warning-free.

The second half of the hostile battery (``test_hostile.py`` holds the first):
each public function given values at the edges of float64 either returns a
correct, finite result without a numpy warning, or raises a ``ValueError`` that
names the argument and says what is wrong.
"""

import json
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj

SEEDS = st.integers(0, 2**31 - 1)

def _quiet(call):
    """``call()`` with every warning an error: a numpy RuntimeWarning from inside is a defect, never the answer."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return call()


def _ends_at(traj, p0, pf, rates=()):
    """The motion starts at ``p0`` and ends at ``pf`` at rest or with the given end rates, to rounding of its scale."""
    p, v, _ = traj.evaluate([traj.t0, traj.tf])
    scale = max(np.abs(p0).max(), np.abs(pf).max(), *(np.abs(r).max() * traj.duration for r in rates), 1e-300)
    np.testing.assert_allclose(p[0], p0, rtol=0, atol=8 * np.spacing(scale))
    np.testing.assert_allclose(p[1], pf, rtol=0, atol=16 * np.spacing(scale))
    assert all(np.isfinite(x).all() for x in traj.evaluate(traj.sample(33)))


@pytest.mark.parametrize("make", [armtraj.cubic, armtraj.quintic])
@pytest.mark.parametrize("p0, pf", [([1e300], [-1e300]), ([1e-300, 1e300], [2e-300, -1e300]), ([0.0], [1e300]),
                                    ([1.7e308, 0.0], [1.7e308, 1.0])])
def test_polynomials_of_values_near_the_float_range_are_right_without_a_warning(make, p0, pf):
    # the sum of squared coefficients (a check that none underflowed) overflowed with a RuntimeWarning
    _ends_at(_quiet(lambda: make(p0, pf, 1.0)), np.array(p0), np.array(pf))


@pytest.mark.parametrize("call, message", [
    (lambda: armtraj.cubic([np.inf], [1.0], 1.0), r"p0 must be finite, got inf at index \(0,\)"),
    (lambda: armtraj.quintic([0.0, 1.0], [1.0, np.nan], 1.0), r"pf must be finite, got nan at index \(1,\)"),
    (lambda: armtraj.cubic([-1.7e308], [1.7e308], 1.0), "cubic: over tf - t0 = 1 s the motion's values leave the float range"),
    (lambda: armtraj.quintic([0.0], [1.0], 10.0, v0=1e308), "quintic: over tf - t0 = 10 s the motion's values leave the float range "
                                                           r"\(its largest boundary value, v0 \(tf - t0\), is inf"),
    (lambda: armtraj.quintic([0.0], [1.0], 1.0, af=1e307), r"its largest boundary value, af \(tf - t0\)\^2, is 1e\+307"),
    (lambda: armtraj.cubic([0.0], [1.0], 1.0, vf=3e307), r"its largest boundary value, vf \(tf - t0\), is 3e\+307"),
    (lambda: armtraj.cubic([0.0], [1e300], 1e-10), "cubic: over tf - t0 = 1e-10 s the polynomial coefficients overflow"),
    (lambda: armtraj.lspb([-1.7e308], [1.7e308], 1.0, np.inf), r"pf - p0 overflows the float range on axis 0"),
    (lambda: armtraj.lspb([0.0, np.inf], [0.0, 0.0], 1.0, 1.0), "p0 must be finite, got inf at index 1"),
])
def test_values_beyond_the_float_range_are_a_value_error_without_a_warning(call, message):
    with pytest.raises(ValueError, match=message):
        _quiet(call)


@pytest.mark.parametrize("make, kw", [(armtraj.cubic, dict(vf=1e307)), (armtraj.quintic, dict(a0=1e306)),
                                      (armtraj.cubic, dict(v0=-5e306, vf=5e306))])
def test_rates_near_the_float_range_evaluate_finite_to_the_jerk(make, kw):
    # cubic(..., vf=1.7e308) had finite coefficients whose derivatives overflowed when evaluated (a warning, inf)
    traj = _quiet(lambda: make([0.0], [1.0], 1.0, **kw))
    t = traj.sample(201)
    p, v, a = _quiet(lambda: traj.evaluate(t))
    assert np.isfinite(p).all() and np.isfinite(v).all() and np.isfinite(a).all() and np.isfinite(traj.jerk(t)).all()
    _, v_end, _ = traj.evaluate([0.0, 1.0])
    # (a zero end rate is the difference of terms near 1e306: it rounds to a few eps of them, 1.6e290 with
    # OpenBLAS's Sandybridge kernels)
    big = max(abs(kw.get("v0", 0.0)), abs(kw.get("vf", 0.0)), abs(kw.get("a0", 0.0)), abs(kw.get("af", 0.0)), 1.0)
    np.testing.assert_allclose(v_end[:, 0], [kw.get("v0", 0.0), kw.get("vf", 0.0)], rtol=1e-12,
                               atol=8 * np.finfo(float).eps * big)


def test_lspb_of_a_move_near_the_float_range_is_right_without_a_warning():
    traj = _quiet(lambda: armtraj.lspb([-1e300], [1e300], 1.0, 3e300))
    _ends_at(traj, np.array([-1e300]), np.array([1e300]))
    _, v, _ = traj.evaluate(traj.sample(101))
    assert np.abs(v).max() <= 3e300 * (1 + 1e-12)


_SC = dict(p0=[0.0], pf=[1.0], vmax=1.0, amax=1.0, jmax=1.0)


@pytest.mark.parametrize("arg, value, message", [
    ("p0", np.array([1.0 + 0j]), r"p0 must be numeric \(real numbers\), got complex numbers"),
    ("p0", np.array([False]), r"p0 must be numeric \(numbers, not booleans\)"),
    ("pf", [1.0, True], r"pf must be numeric \(numbers, not booleans\)"),
    ("vmax", [True], r"vmax must be numeric \(numbers, not booleans\)"),
    ("jmax", np.array([2.0 + 0j]), r"jmax must be numeric \(real numbers\), got complex numbers"),
    ("v0", [np.True_], r"v0 must be numeric \(numbers, not booleans\)"),
    ("af", np.array([0j]), r"af must be numeric \(real numbers\), got complex numbers"),
    ("a0", np.array(["0.5"], dtype=object), r"a0 must be numeric \(real numbers\), got strings"),
    ("min_duration", np.complex128(2.0), "min_duration must be None or a finite number of seconds"),
    ("min_duration", np.True_, "min_duration must be None or a finite number of seconds"),
])
def test_scurve_refuses_booleans_text_and_complex_values_in_arrays_too(arg, value, message):
    # np.asarray(x, dtype=float) took array([False]) as 0.0, [True] as 1.0 and dropped imaginary parts (a warning)
    kw = dict(_SC, **{arg: value})
    if arg in ("p0", "pf") and np.size(value) == 2:
        kw["p0" if arg == "pf" else "pf"] = [0.0, 0.0]
    with pytest.raises(ValueError, match=message):
        _quiet(lambda: armtraj.scurve(**kw))


@settings(max_examples=20, deadline=None, derandomize=True)
@given(seed=SEEDS)
def test_scurve_takes_numpy_scalars_object_arrays_and_read_only_arrays_as_their_values(seed):
    rng = np.random.default_rng(seed)
    p0, pf = rng.normal(size=(2, 3))
    vmax, amax, jmax = rng.uniform(0.5, 3, size=(3, 3))
    base = armtraj.scurve(p0, pf, vmax, amax, jmax)
    frozen = [np.array(x) for x in (p0, pf, vmax, amax, jmax)]
    for x in frozen:
        x.flags.writeable = False
    odd = armtraj.scurve(frozen[0], p0.astype(object) * 0 + pf, list(map(np.float64, vmax)), amax.astype(object), jmax)
    same = armtraj.scurve(*frozen)
    for traj in (odd, same):
        assert traj.duration == base.duration
        t = base.sample(41)
        np.testing.assert_array_equal(traj(t), base(t))


@pytest.mark.parametrize("min_duration", [1e103, 1e200, 1e300])
def test_a_motion_longer_than_the_powers_of_its_span_allow_evaluates_finite_at_few_samples_too(min_duration):
    # scurve(..., min_duration=1e103) evaluated NaN at up to 48 samples: tau^3 overflowed to inf, times a zero coefficient
    traj = armtraj.scurve([0.0], [1.0], 1.0, 1.0, 1.0, min_duration=min_duration)
    assert traj.duration == pytest.approx(min_duration, rel=1e-12)
    few, many = traj.sample(11), traj.sample(201)
    for t in (few, many):
        p, v, a = _quiet(lambda: traj.evaluate(t))
        assert np.isfinite(p).all() and np.isfinite(v).all() and np.isfinite(a).all()
        assert p[0, 0] == 0.0 and p[-1, 0] == pytest.approx(1.0, rel=1e-12)
        assert np.all(np.diff(p[:, 0]) >= 0) and np.all(np.abs(v) <= 1.0)  # rest to rest, monotone, within vmax
    np.testing.assert_allclose(traj(few), traj(many)[::20], rtol=1e-12)  # the two evaluation paths agree
    assert traj(traj.tf)[0] == pytest.approx(1.0, rel=1e-12) and traj.jerk(traj.tf).shape == (1,)


_T3, _Q3 = np.array([0.0, 0.5, 1.0]), np.zeros((3, 2))


@pytest.mark.parametrize("call, error, message", [
    (lambda: armtraj.Samples(_T3, np.zeros((3, 0)), np.zeros((3, 0)), np.zeros((3, 0))), ValueError,
     r"q must have shape \(3, n_axes\), one row per time in t with n_axes >= 1, got shape \(3, 0\)"),
    (lambda: armtraj.Samples(_T3, [[0.0, 0.0], [0.0, "1"], [0.0, 0.0]], _Q3, _Q3), ValueError, "q must be numeric"),
    (lambda: armtraj.Samples(_T3, _Q3, _Q3, _Q3).to_csv(3), ValueError, "path must be a file name .* got int 3"),
    (lambda: armtraj.Samples(_T3, _Q3, _Q3, _Q3).to_csv(None), ValueError, "path must be a file name"),
    (lambda: armtraj.Samples([0.0, 1.0, 0.5], _Q3, _Q3, _Q3).to_ros(["a", "b"]), ValueError,
     r"the sample times do not increase at t\[1\] = 1\.0 s and t\[2\] = 0\.5 s"),
    (lambda: armtraj.Samples([0.0, 0.5e-9, 1.5e-9], _Q3, _Q3, _Q3).to_ros(["a", "b"]), ValueError,
     r"the sample times are less than 1 ns apart at t\[0\] = 0\.0 s and t\[1\] = 5e-10 s"),
])
def test_samples_refuse_what_they_cannot_write(call, error, message):
    # to_csv(3) wrote to file descriptor 3 and closed it; to_ros gave two points the same time_from_start
    with pytest.raises(error, match=message):
        call()


@settings(max_examples=20, deadline=None, derandomize=True)
@given(seed=SEEDS, hz=st.sampled_from([10.0, 250.0, 1000.0, 1e6]))
def test_to_ros_times_increase_and_names_are_plain_strings(seed, hz):
    import json

    rng = np.random.default_rng(seed)
    t0 = float(rng.uniform(0, 5))
    traj = armtraj.cubic(rng.normal(size=2), rng.normal(size=2), t0 + float(rng.uniform(0.001, 0.05)), t0=t0)
    msg = traj.at_rate(hz).to_ros(np.array(["shoulder", "elbow"]))
    assert all(type(n) is str for n in msg["joint_names"])
    ns = [p["time_from_start"]["sec"] * 10**9 + p["time_from_start"]["nanosec"] for p in msg["points"]]
    assert ns[0] == 0 and all(b > a for a, b in zip(ns, ns[1:]))
    assert abs(ns[-1] - round(traj.duration * 1e9)) <= 1
    assert json.loads(json.dumps(msg)) == msg


@pytest.mark.parametrize("kw, message", [
    (dict(n_axes=0), "n_axes must be an integer >= 1, got 0"),
    (dict(n_axes=2.5), "n_axes must be an integer >= 1, got 2.5"),
    (dict(vmax=1.0, n_axes=True), "n_axes must be an integer >= 1, got True"),
    (dict(vmax=1.0, n_axes="2"), "n_axes must be an integer >= 1, got '2'"),
    (dict(vmax=1.0, n_axes=np.nan), "n_axes must be an integer >= 1, got nan"),
    (dict(vmax=[]), "Limits: vmax has no entries"),
    (dict(vmax=[1.0, True]), r"vmax must be numeric \(numbers, not booleans\)"),
    (dict(q_min=[0.0, np.inf]), r"q_min\[1\] = inf leaves no position allowed"),
    (dict(q_max=-np.inf, n_axes=3), r"q_max\[0\] = -inf leaves no position allowed"),
])
def test_limits_refuse_axis_counts_and_bounds_that_mean_nothing(kw, message):
    # Limits(n_axes=0), Limits(n_axes=2.5) (2 axes) and Limits(n_axes="2") were accepted; Limits(vmax=[]) gave numpy's
    # "zero-size array to reduction" message
    with pytest.raises(ValueError, match=message):
        armtraj.Limits(**kw)


def test_check_limits_refuses_a_lower_bound_of_plus_infinity():
    with pytest.raises(ValueError, match=r"q_min\[0\] = inf leaves no position allowed"):
        armtraj.check_limits(armtraj.cubic([0.0], [1.0], 1.0), q_min=np.inf)
    lim = armtraj.Limits(q_min=-np.inf, q_max=np.inf, vmax=np.inf, n_axes=np.int64(2))
    assert lim.n_axes == 2 and armtraj.check_limits(armtraj.cubic([0.0, 1.0], [1.0, 0.0], 1.0), limits=lim).ok


@pytest.mark.parametrize("far", [1e200, 1e300, 1.7e308])
def test_the_paper_arm_refuses_or_masks_far_points_without_a_warning(far):
    # a point 1e300 m away: its squared distance overflowed (a RuntimeWarning) before the reach check refused it
    arm = armtraj.articulated()
    with pytest.raises(ValueError, match=r"point \[.*\] is out of reach: it is .*e\+\d+ m from the shoulder"):
        _quiet(lambda: arm.ik([far, 0.0, 0.0]))
    inside = np.array([0.2, 0.1, 0.4])
    q, ok = _quiet(lambda: arm.ik([[far, far, 0.0], inside], return_mask=True))
    assert ok.tolist() == [False, True] and np.isnan(q[0]).all()
    np.testing.assert_allclose(arm.fk(q[1]), inside, rtol=0, atol=1e-14)


@pytest.mark.parametrize("axis", [(0.0, 0.0, 1e-300), (0.0, 0.0, 1e300), (0.0, 3e-320, 0.0), (1e308, 1e308, 1e308),
                                  (0.0, -2.0, 0.0)])
def test_an_axis_joint_axis_is_a_direction_at_any_scale(axis):
    # (0, 0, 1e-300) was "not a non-zero 3-vector" (its norm underflowed), (0, 0, 1e300) warned (its norm overflowed)
    got = np.array(_quiet(lambda: armtraj.AxisJoint(np.eye(4), axis)).axis)
    want = np.array(axis) / np.abs(axis).max()
    np.testing.assert_allclose(got, want / np.linalg.norm(want), rtol=1e-15)


@pytest.mark.parametrize("make", [armtraj.Revolute, armtraj.Prismatic])
def test_dh_entries_take_zero_d_arrays_as_numbers_and_refuse_numpy_bools(make):
    field = "d" if make is armtraj.Revolute else "theta"
    row = make(a=np.array(0.5), alpha=np.array(1), **{field: np.float32(0.25)})
    assert (row.a, row.alpha, getattr(row, field)) == (0.5, 1.0, 0.25)
    assert all(type(x) is float for x in (row.a, row.alpha))
    for bad in (np.True_, np.array(True), np.array([0.5]), np.array(0.5j)):
        with pytest.raises(ValueError, match=rf"{make.__name__}\.a must be a number \(m or rad\) or a SymPy expression"):
            make(a=bad)


def test_jacobian_solves_name_what_is_wrong_and_solve_what_is_right():
    # J with a NaN gave LAPACK's "SVD did not converge", a short rhs numpy's broadcast message
    arm = armtraj.models.puma560()
    rng = np.random.default_rng(4)
    q = rng.uniform(-1, 1, size=(5, 6))
    J = arm.geometric_jacobian(q)
    twist = rng.normal(size=(5, 6))
    qd = arm.solve_jacobian(J, twist)
    np.testing.assert_allclose(np.einsum("kij,kj->ki", J, qd), twist, rtol=1e-9, atol=1e-9 * np.abs(twist).max())
    bad = [
        (lambda: arm.solve_jacobian(np.full((6, 6), np.nan), np.ones(6)), r"J must be finite, got nan at index \(0, 0\)"),
        (lambda: arm.solve_jacobian(J, np.ones(5)), r"rhs must have shape \(\.\.\., 6\), got shape \(5,\)"),
        (lambda: arm.solve_jacobian(J, np.ones((3, 6))), r"rhs must have shape \(5, 6\) \(one vector per Jacobian in J\)"),
        (lambda: arm.jacobian_inverse(J[:, :5]), r"J must be square Jacobians of shape \(\.\.\., n, n\), got shape \(5, 5, 6\)"),
        (lambda: arm.solve_jacobian(J, twist, where=3), "where must be a word for the error messages"),
        (lambda: arm.solve_jacobian(J, [[np.inf] * 6] * 5), "rhs must be finite"),
    ]
    for call, message in bad:
        with pytest.raises(ValueError, match=message):
            call()


@pytest.mark.parametrize("offset", [1e300, 1e-300])
def test_a_tool_offset_at_the_float_range_edges_sets_the_arm_scale_without_a_warning(offset):
    T = np.eye(4)
    T[:2, 3] = offset
    arm = _quiet(lambda: armtraj.models.ur5().with_tool(T))
    assert arm.scale == pytest.approx(armtraj.models.ur5().scale + np.sqrt(2) * offset, rel=1e-15)
    lone = _quiet(lambda: armtraj.from_dh([armtraj.Revolute()], tool=T))
    assert lone.scale == pytest.approx(np.sqrt(2) * offset, rel=1e-15)
    np.testing.assert_allclose(lone.fk([np.pi / 2]), [-offset, offset, 0.0], rtol=1e-15)


@pytest.mark.parametrize("k", [1e-300, 1e-150, 1e150, 1e300])
def test_nearest_rotation_of_a_scaled_rotation_is_the_rotation(k):
    # det(1e300 R) overflowed (a warning) and det(1e-300 R) underflowed to 0 ("a singular matrix"): k R is R, scaled
    R = armtraj.poses.rotation_from_rotvec(np.random.default_rng(5).normal(size=(4, 3)))
    Q = _quiet(lambda: armtraj.nearest_rotation(k * R))
    np.testing.assert_allclose(Q, R, rtol=0, atol=1e-15)


@pytest.mark.parametrize("kw, message", [
    (dict(theta0=np.nan), "theta0 must be finite, got nan"),
    (dict(thetaf=[1.0]), r"thetaf must be a scalar \(one number\)"),
    (dict(thetaf=True), "thetaf must be a number, got True"),
    (dict(thetaf=1e300), r"circle_trajectory: turning thetaf - theta0 = 1e\+300 rad in 1 s on a radius of 0\.1 m gives "
                         r"accelerations beyond the float range"),
    (dict(radius=1e306), "circle_trajectory: .* on a radius of 1e\\+306 m gives accelerations beyond the float range"),
])
def test_circle_trajectory_names_its_angles_and_refuses_accelerations_beyond_the_float_range(kw, message):
    # theta0=NaN was "p0 must be finite" (the cubic's name), thetaf=1e300 evaluated to an inf acceleration with a warning
    args = dict(radius=0.1, center=(0.0, 0.5, 0.2), t0=0.0, tf=1.0) | kw
    with pytest.raises(ValueError, match=message):
        _quiet(lambda: armtraj.circle_trajectory(**args))


@pytest.mark.parametrize("radius", [1e300, np.float32(0.5)])  # (a float32 radius overflowed in float32 in the check)
def test_a_circle_within_the_float_range_stays_on_its_circle(radius):
    traj = _quiet(lambda: armtraj.circle_trajectory(radius, (0.0, 0.5, 0.2), 0.0, 1.0))
    p, v, a = _quiet(lambda: traj.evaluate(traj.sample(51)))
    d = (p - [0.0, 0.5, 0.2]) / float(radius)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, rtol=1e-14)
    assert np.isfinite(a).all() and np.abs(np.einsum("ij,ij->i", d, v / float(radius))).max() < 1e-12  # v tangent


@pytest.mark.parametrize("call", [
    lambda: armtraj.lspb_with_blend([0.0], [1.0], 1.0, 0.3, method=3),
    lambda: armtraj.Trajectory.from_ppoly(armtraj.cubic([0.0], [1.0], 1.0).to_ppoly(), method=None),
    lambda: armtraj.trajectory.piecewise([(0.0, 1.0, [[1.0, 0.0]], 0.0)], method=b"line"),
])
def test_a_motion_label_must_be_a_string(call):
    # lspb_with_blend(..., method=3) made a Trajectory whose method was the int 3 (the generators' fast path skipped it)
    with pytest.raises(ValueError, match="method must be a string"):
        call()


def test_lspb_with_blend_info_must_be_a_dict_and_is_kept():
    with pytest.raises(ValueError, match="info must be a dict of extra entries or None, got list"):
        armtraj.lspb_with_blend([0.0], [1.0], 1.0, 0.3, info=[1])
    traj = armtraj.lspb_with_blend([0.0], [1.0], 1.0, 0.25, method="mine", info={"note": 1})
    assert traj.method == "mine" and traj.info["note"] == 1 and traj.info["blend_time"] == 0.25
    np.testing.assert_allclose(traj.evaluate([0.0, 1.0])[0][:, 0], [0.0, 1.0], rtol=0, atol=1e-15)


def test_joint_to_task_refuses_a_pose_path_naming_traj():
    # a PosePath of a 6-joint arm has 6 coordinates: it passed the axis count and failed as "q must have shape (..., 6)"
    arm = armtraj.models.puma560()
    T0 = arm.pose(np.full(6, 0.1))
    poses = armtraj.pose_path(T0, T0, armtraj.cubic([0.0], [1.0], 1.0))
    with pytest.raises(ValueError, match="traj must be a joint-space motion .* got a PosePath, whose evaluate gives tool poses"):
        armtraj.joint_to_task(arm, poses, [0.0, 1.0])


@pytest.mark.parametrize("kw, message", [
    (dict(t0=np.nan), "t0 must be finite, got nan"),
    (dict(t0="0"), "t0 must be numeric"),
    (dict(t0=1.5, tf=0.5), r"t0 and tf must satisfy pose_path\.t0 <= t0 < tf <= pose_path\.tf = \[0, 2\] s, got t0 = 1\.5 s"),
    (dict(tf=3.0), r"t0 and tf must satisfy .* got t0 = 0 s, tf = 3 s"),
])
def test_redundant_path_checks_its_parameter_interval(kw, message):
    # t0=NaN and tf < t0 were taken by float() as they were
    arm = armtraj.models.panda()
    path = armtraj.pose_path(arm.pose(np.full(7, 0.3)), arm.pose(np.full(7, 0.35)), armtraj.cubic([0.0], [1.0], 2.0))
    with pytest.raises(ValueError, match=message):
        armtraj.mapping.redundant_path(arm, path, **kw)


@pytest.mark.parametrize("bad, message", [
    (lambda s: [["a"] * 3] * np.size(s), r"curve must be numeric \(real numbers\), got strings"),
    (lambda s: [[None] * 3] * np.size(s), "curve must be numeric, got None inside"),
    (lambda s: np.ones((np.size(s), 3), dtype=bool), r"curve must be numeric \(numbers, not booleans\)"),
])
def test_path_trajectory_names_a_curve_that_gives_no_numbers(bad, message):
    # np.asarray(..., dtype=float) said "could not convert string to float: 'a'", without naming the curve
    zero = lambda s: np.zeros((np.size(s), 3))  # noqa: E731
    with pytest.raises(ValueError, match=message):
        armtraj.path_trajectory(bad, zero, zero, armtraj.cubic([0.0], [1.0], 1.0))
    with pytest.raises(ValueError, match="method must be a string"):
        armtraj.path_trajectory(zero, zero, zero, armtraj.cubic([0.0], [1.0], 1.0), method=3)


_TRAJ = armtraj.cubic([0.0], [1.0], 1.0)


@pytest.mark.parametrize("call, message", [
    (lambda: armtraj.check_motion(_TRAJ, continuity=np.True_), r"continuity must be one of \(0, 1, 2, 3\)"),
    (lambda: armtraj.check_motion(_TRAJ, continuity=1 + 0j), r"continuity must be one of \(0, 1, 2, 3\)"),
    (lambda: armtraj.check_motion(_TRAJ, continuity=np.array([1, 2])), r"continuity must be one of \(0, 1, 2, 3\)"),
    (lambda: armtraj.from_dh([armtraj.Revolute(a=1.0)], convention=np.array([1.0, 2.0])), "convention must be one of"),
    (lambda: armtraj.articulated().ik([0.2, 0.1, 0.4], elbow=np.array(["up"])), r"elbow must be one of \('down', 'up'\)"),
    (lambda: armtraj.Samples([0.0], [0.0], [0.0], [0.0], space=np.array([])), r"space must be one of \('joint', 'task'\)"),
])
def test_a_choice_given_an_array_or_a_lookalike_names_the_argument(call, message):
    # np.True_ and 1 + 0j passed `continuity in (0, 1, 2, 3)`; arrays raised numpy's "truth value ... is ambiguous"
    with pytest.raises(ValueError, match=message):
        call()


def test_numpy_strings_and_integers_are_choices_as_they_are():
    arm = armtraj.articulated()
    x = [0.2, 0.1, 0.4]
    np.testing.assert_array_equal(arm.ik(x, elbow=np.str_("up")), arm.ik(x, elbow="up"))
    assert armtraj.check_motion(_TRAJ, continuity=np.int64(2), vmax=2.0).failures == ()


@pytest.mark.parametrize("call, message", [
    (lambda: armtraj.from_dh(np.array(1.0)), r"rows must be a sequence of armtraj\.Revolute / armtraj\.Prismatic, got array\(1\.\)"),
    (lambda: armtraj.scurve([0.0], [1.0], 1.0, 1.0, 1.0, min_duration=10**400), "min_duration must be None or a finite number"),
    (lambda: armtraj.Limits(q_min=[0.0, 0.0], n_axes=1), "Limits: q_min has 2 entries but n_axes is 1"),
    (lambda: armtraj.lspb([0.0], [1.0], 5e-324, 1e300), r"\|pf - p0\| / \(tf - t0\) overflows the float range on axis 0"),
    (lambda: armtraj.circle_trajectory(0.1, (0, 0.5, 0.2), 0.0, 1.0, theta0=1.7e308, thetaf=-1.7e308),
     "circle_trajectory: turning thetaf - theta0 = -inf rad"),
])
def test_more_edges_of_the_float_range_say_what_is_wrong(call, message):
    # from_dh(np.array(1.0)): "iteration over a 0-d array" (TypeError); min_duration=10**400: int()'s OverflowError;
    # lspb over 5e-324 s: "pf - p0 overflows" for a move of 1; circle: the cubic's "p0"
    with pytest.raises(ValueError, match=message):
        _quiet(call)


def test_check_motion_at_tiny_limits_and_huge_tolerances_is_warning_free_and_right():
    traj = armtraj.spline_through([0.0, 1.0, 2.0], [[0.0], [10.0], [0.0]])
    tiny = _quiet(lambda: armtraj.check_motion(traj, vmax=5e-324))
    assert tiny.failures and "(ratio inf)" in tiny.failures[0]
    assert _quiet(lambda: armtraj.check_motion(traj, vmax=1.0, q_min=-1.0, q_max=1.0, limit_rtol=1.7e308)).failures == ()
    assert _quiet(lambda: armtraj.check_motion(traj, start=([1.0],), state_rtol=1.7e308)).failures == ()
    far = _quiet(lambda: armtraj.check_motion(traj, start=([1.7e308],)))
    assert far.start_error[0] == pytest.approx(1.7e308, rel=1e-12) and far.failures


def test_time_scale_of_a_motion_that_does_not_move_is_zero_and_of_one_that_does_holds_exactly():
    assert armtraj.check_limits(armtraj.cubic([0.0], [0.0], 1.0), vmax=1.0, amax=1.0).time_scale() == 0.0
    for vmax in (1e-300, 1.0, 1e300):  # k = 1.5 / vmax for a unit cubic over 1 s: its peak speed is 1.5
        assert armtraj.check_limits(armtraj.cubic([0.0], [1.0], 1.0), vmax=vmax).time_scale() == pytest.approx(1.5 / vmax)


# helper D's hostile battery (/tmp/s13/D/report.md, items 5 and 7-13), each call with warnings as errors
_LINE = armtraj.straight_path([0.0, 0.0], [1.0, 1.0])
_PTS = [[0.0, 0.0], [1.0, 0.5], [0.0, 2.0]]


@pytest.mark.parametrize("name", ["sd0", "sdf"])
@pytest.mark.parametrize("speed", [2e154, 1e160, 1e300])
def test_a_path_speed_whose_square_is_no_float_is_refused_saying_the_largest(name, speed):
    # sd0**2 raised OverflowError (34, 'Numerical result out of range') in time_optimal
    from armtraj.timing.inputs import SPEED_MAX

    with pytest.raises(ValueError, match=f"{name} = {speed:g} is too large: .* {name} must be at most {SPEED_MAX:.6g}"
                       .replace("+", r"\+")):
        _quiet(lambda: armtraj.time_optimal(_LINE, 1.0, 1.0, **{name: speed}))


@pytest.mark.parametrize("speed", [1e100, 1e150])
def test_a_path_speed_below_that_starts_and_ends_the_motion_at_it(speed):
    # limits at the scale of the speeds: a line of length 1 crossed at sd0 = sdf, on the grid given
    timed = _quiet(lambda: armtraj.time_optimal(_LINE, 1e300, 1e300, n_grid=20, sd0=speed, sdf=speed))
    (s0, sd0, _), (s1, sd1, _) = timed.s(0.0), timed.s(timed.tf)
    assert s0 == 0.0 and s1 == pytest.approx(1.0, rel=1e-12)
    assert sd0 == pytest.approx(speed, rel=1e-9) and sd1 == pytest.approx(speed, rel=1e-9)
    q, qd, _ = timed.evaluate(np.linspace(0.0, timed.tf, 101))
    assert np.all(np.abs(qd) <= 1e300 * (1 + 1e-9)) and np.all(np.diff(q[:, 0]) >= 0)


_BLEND = armtraj.blend_through(_PTS, 0.1, kind="smooth")


@pytest.mark.parametrize("call, name", [
    (lambda bad: armtraj.scurve([0.0, 1.0], [1.0, 2.0], 1.0, 1.0, 1.0, t0=bad), "t0"),
    (lambda bad: armtraj.scurve([0.0, 1.0], [1.0, 2.0], 1.0, 1.0, 1.0, min_duration=bad), "min_duration"),
    (lambda bad: armtraj.time_optimal(_LINE, 1.0, 1.0, sd0=bad), "sd0"),
    (lambda bad: armtraj.time_optimal(_LINE, 1.0, 1.0, sdf=bad), "sdf"),
    (lambda bad: armtraj.time_optimal(_BLEND, 1.0, 1.0, jmax=bad), "jmax"),
])
@pytest.mark.parametrize("bad", [[1.0, [2.0]], [[0.0, 1.0], [2.0]]])
def test_a_ragged_scalar_argument_is_named(call, name, bad):
    # numpy's "setting an array element with a sequence ... inhomogeneous shape", naming nothing
    with pytest.raises(ValueError, match=f"^{name} is a ragged sequence \\({name}\\[1\\] has 1 entries but {name}\\[0\\]"):
        _quiet(lambda: call(bad))


@pytest.mark.parametrize("kind", [np.array([1, "a"], dtype=object), np.array(["circular"]), ["smooth"]])
def test_blend_kind_given_an_array_or_a_list_is_named(kind):
    # an object array raised numpy's "truth value of an array ... is ambiguous"
    with pytest.raises(ValueError, match=r"kind must be one of \('circular', 'smooth'\), got "):
        armtraj.blend_through(_PTS, 0.1, kind=kind)


@pytest.mark.parametrize("rtol, says", [(np.nan, "grid_rtol must be finite"), ("x", "grid_rtol must be numeric"),
                                        ([1e-3], r"grid_rtol must be a scalar"), (np.inf, "grid_rtol must be finite"),
                                        (0.0, "grid_rtol must be > 0")])
@pytest.mark.parametrize("n_grid", [60, None])
def test_grid_rtol_is_checked_whatever_n_grid(rtol, says, n_grid):
    # with n_grid=60 every one of these was accepted without a word
    with pytest.raises(ValueError, match=says):
        armtraj.time_optimal(_LINE, 1.0, 1.0, n_grid=n_grid, grid_rtol=rtol)


_CLOSE = [(lambda t: armtraj.lspb_via(t, _PTS, 20.0), 2), (lambda t: armtraj.min_amax(t, _PTS), 2),
          (lambda t: armtraj.min_amax(t, _PTS, fake_waypoints=True), 2), (lambda t: armtraj.spline_through(t, _PTS), 3)]


@pytest.mark.parametrize("call, order", _CLOSE)
@pytest.mark.parametrize("dt", [1e-300, 1e-154])
def test_via_times_too_close_for_their_steps_are_refused_without_a_warning(call, order, dt):
    # lspb_via said "the smallest amax that works on axis 0 is nan", min_amax returned [inf, inf] (1e-154) or warned
    # (1e-300), spline_through warned before refusing
    with pytest.raises(ValueError, match=rf"times\[0\] = 0 s and times\[1\] = {dt:g} s are too close for the step of 1 "
                                         rf"in points between them: .* \(about \|dp\| / dt\^{order} = .* beyond the float"):
        _quiet(lambda: call([0.0, dt, 2.0]))


@settings(max_examples=12, deadline=None, derandomize=True)
@given(seed=SEEDS, log_dt=st.floats(-140.0, -1.0))
def test_via_times_just_inside_the_range_give_a_finite_amax_that_works(seed, log_dt):
    # the smallest amax of a fine first segment: finite, at least 2 |dp| / T^2 on it (where the square root of
    # Craig's first blend, t1 = T - sqrt(T^2 - 2 dp / a), is real), and feasible
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(3, 2))
    times = np.array([0.0, 10.0**log_dt, 1.0])
    need = _quiet(lambda: armtraj.min_amax(times, pts))
    assert np.all(np.isfinite(need))
    craig = 2 * np.abs(pts[1] - pts[0]) / times[1] ** 2
    assert np.all(need >= craig * (1 - 1e-9))
    try:
        traj = _quiet(lambda: armtraj.lspb_via(times, pts, need * (1 + 1e-6)))
    except ValueError as exc:  # a blend shorter than a few float steps of the motion's time: said so
        assert "too short to hold" in str(exc)
    else:
        p, _, a = traj.evaluate(traj.sample(201))
        assert np.all(np.abs(a) <= need * (1 + 1e-6) * (1 + 1e-9))
        np.testing.assert_allclose(traj.evaluate([traj.tf])[0][0], pts[-1], rtol=0, atol=1e-9 * np.abs(p).max())


@pytest.mark.parametrize("k, c", [(1.0, 1.0), (2.0**-20, 1.0), (1.0, 2.0**60), (2.0**200, 2.0**-50)])
def test_scurve_of_a_move_too_short_for_its_limits_says_so_in_any_units(k, c):
    # refused as "arithmetic overflows the float range ... rescale the problem": it is a tiny move, and rescaling
    # (lengths by k, times by c) leaves it as tiny against its limits
    D, V, A, J = 1e-300 * k, 1.0 * k / c, 1.0 * k / c**2, 1.0 * k / c**3
    with pytest.raises(ValueError, match=r"the move is too short for its limits to be planned \(a tiny move, not a "
                                         r"large one\): its largest distance .* is 1e-300 of the length"):
        _quiet(lambda: armtraj.scurve([0.0], [D], V, A, J))


def test_scurve_whose_brake_leaves_the_float_range_names_the_brake_not_a_tiny_move():
    # fuzz seed 8 (stored in the regressions; Ruckig finds no trajectory either): a0 = 2.1 amax at jmax 5.1, a brake
    # of about 3.4e5 s; the overflow was explained as "the move is too short for its limits" (a tiny move)
    import draws  # tests/fuzz/draws.py (on pytest's pythonpath)

    entry, = draws.regressions("scurve/outside", "says so for the brake")
    p = entry["problem"]
    with pytest.raises(ValueError, match=r"leaves the float range on this start outside the limits: axis 1 starts at "
                                         r"v0 = -2.12738, a0 = -1.73867e\+06 .* brake at jmax 5.09208 takes about") as info:
        armtraj.scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], v0=p["v0"], vf=p["vf"], a0=p["a0"],
                       af=p["af"])
    assert "tiny move" not in str(info.value)


@pytest.mark.parametrize("name", ["v0", "a0"])
@pytest.mark.parametrize("value", [1e160, 1e300, -1e300])
def test_scurve_start_rates_whose_change_leaves_the_float_range_are_refused_without_a_warning(name, value):
    # v0 = 1e300 warned "overflow encountered in multiply" (accel_profiles) before "not covered"; a0 = 1e160 likewise
    kw = {name: [value, 0.0]}
    with pytest.raises(ValueError, match=rf"scurve: on axis 0 the rates .* too far apart .* give a smaller \|{name}\|"):
        _quiet(lambda: armtraj.scurve([0.0, 1.0], [1.0, 2.0], 1.0, 1.0, 1.0, **kw))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=SEEDS, log_v=st.floats(-300.0, 300.0), log_l=st.floats(-300.0, 300.0))
def test_scurve_reach_check_refuses_only_rate_changes_beyond_the_float_range(seed, log_v, log_l):
    # the distance of braking from v0 to rest at amax, v0^2 / (2 amax) (a lower bound of any motion between them):
    # beyond 1.8e308 refused; a change of rates whose every bound is far inside the range (1e290) passed
    from armtraj.scurve.inputs import check_reach

    rng = np.random.default_rng(seed)
    v, A = 10.0**log_v * rng.uniform(0.5, 2.0), 10.0**log_l
    J = A * rng.uniform(0.1, 10.0)
    brake = float(v) * float(v) / (2 * A)  # (Python floats: inf beyond the range, without a warning)
    if brake > 1.8e308:
        with pytest.raises(ValueError, match=r"too far apart"):
            check_reach([v], [0.0], [0.0], [0.0], [A], [J])
    elif brake * 50 < 1e290 and v * 50 * A / J < 1e290:
        assert check_reach([v], [0.0], [0.0], [0.0], [A], [J]) is None
        assert check_reach([v], [0.0], [v], [0.0], [A], [J]) is None  # no change at all, however fast


@pytest.mark.parametrize("vmax, amax, tf", [(1e300, 1.0, 2.0), (1e200, 4.0, 1.0), (1e300, 1e300, 2e-150)])
def test_time_optimal_with_a_limit_far_beyond_reach_is_the_other_limits_motion_without_a_warning(vmax, amax, tf):
    # helper D: vmax = 1e300 gave a right motion but numpy overflow warnings (fatal under -W error); a joint line
    # of 1 at amax alone is bang-bang: 2 sqrt(1 / amax)
    timed = _quiet(lambda: armtraj.time_optimal(armtraj.straight_path([0.0, 0.0], [1.0, 1.0]), vmax, amax))
    assert timed.tf == pytest.approx(tf, rel=1e-9)
    _, qd, qdd = timed.evaluate(np.linspace(0.0, timed.tf, 2001))
    assert np.abs(qdd).max() <= amax * (1 + 1e-9) and np.abs(qd).max() <= vmax
