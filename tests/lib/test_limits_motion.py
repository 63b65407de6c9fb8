"""armtraj.limits.motion: check_motion, a whole motion checked exactly (end states, limits, continuity)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj


def test_check_motion_finds_each_kind_of_defect():
    check_motion = armtraj.check_motion

    traj = armtraj.trapezoid([0.0, 1.0], [1.0, -1.0], vmax=1.0, amax=2.0)
    good = check_motion(traj, start=([0.0, 1.0], 0.0), target=([1.0, -1.0], 0.0), vmax=1.0, amax=2.0, continuity=2)
    assert good.ok and str(good).endswith("all hold")
    # a wrong target, a limit exceeded and an acceleration jump each show, named by quantity and axis
    bad = check_motion(traj, target=([1.0, -1.0 + 1e-6], 0.0), vmax=[1.0, 0.9], continuity=3)
    text = "\n".join(bad.failures)
    assert "end position misses by 1e-06 on axis 1" in text
    assert "velocity limit exceeded on axis 1" in text
    assert "acceleration jumps by" in text
    assert bad.limit_ratio[0] == pytest.approx(1.0 / 0.9)
    # a position jump between two pieces that do not meet
    from armtraj import Segment, Trajectory

    broken = Trajectory([Segment.from_relative(0.0, 1.0, [[1.0, 0.0]], 0.0),
                         Segment.from_relative(1.0, 2.0, [[1.0, 0.5]], 1.0)])
    assert any(f.startswith("position jumps by 0.5 at t = 1 s") for f in check_motion(broken).failures)
    with pytest.raises(ValueError, match="continuity must be"):
        check_motion(traj, continuity=4)
    with pytest.raises(ValueError, match=r"target\[0\] must"):
        check_motion(traj, target=([1.0, 2.0, 3.0],))


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), space=st.sampled_from([1e-6, 1.0, 1e6]), time=st.sampled_from([1e-3, 1.0, 1e3]))
def test_check_motion_verdict_does_not_depend_on_units(seed, space, time):
    check_motion = armtraj.check_motion

    rng = np.random.default_rng(seed)
    p0, pf = rng.normal(size=(2, 3))
    vmax, amax = rng.uniform(0.5, 2.0, size=(2, 3))
    traj = armtraj.trapezoid(p0 * space, pf * space, vmax * space / time, amax * space / time**2)
    check = check_motion(traj, start=(p0 * space, 0.0), target=(pf * space, 0.0), vmax=vmax * space / time,
                         amax=amax * space / time**2, continuity=2, limit_rtol=1e-12)
    assert check.ok, check.failures
    np.testing.assert_allclose(check.scale[:3] / [space, space / time, space / time**2],
                               check_motion(armtraj.trapezoid(p0, pf, vmax, amax), start=(p0, 0.0), target=(pf, 0.0),
                                            vmax=vmax, amax=amax, continuity=2).scale[:3], rtol=1e-9)


def test_a_motion_with_exact_pieces_is_checked_and_a_fitted_one_refused():
    # the README: check_motion takes a motion with exact polynomial pieces (a generator's; time_optimal's along a
    # polynomial path), and refuses one whose to_ppoly() is only a fit (time_optimal along an IK path)
    rng = np.random.default_rng(41)
    vmax, amax = rng.uniform(0.5, 2.0, size=(2, 2))
    points = rng.normal(size=(3, 2))
    timed = armtraj.time_optimal(armtraj.spline_through([0.0, 1.0, 2.0], points), vmax, amax, n_grid=60)
    check = armtraj.check_motion(timed, start=(points[0], 0.0), target=(points[-1], 0.0), vmax=vmax, amax=amax,
                                 continuity=1, limit_rtol=1e-9)
    assert check.ok, check.failures
    # a time-optimal motion runs at a limit somewhere: that limit just below its peak is broken
    k = int(np.argmax(check.limit_ratio[:2]))  # 0: velocity, 1: acceleration (the largest over the axes)
    ratio = check.limit_ratio[k]
    assert ratio > 1 - 1e-6
    tighter = armtraj.check_motion(timed, **{("vmax", "amax")[k]: (vmax, amax)[k] * ratio * (1 - 1e-6)}, continuity=1)
    assert any(f.startswith(("velocity", "acceleration")[k] + " limit exceeded") for f in tighter.failures)
    arm = armtraj.articulated(0.3, 0.3, 0.3)
    along = armtraj.time_optimal(armtraj.joint_path(arm, armtraj.straight_path([0.2, 0.01, 0.7], [0.2, 0.1, 0.6])),
                                 1.0, 1.0, n_grid=60)
    with pytest.raises(ValueError, match=r"traj is not piecewise polynomial in time \(its to_ppoly\(\) is a fit"):
        armtraj.check_motion(along, vmax=1.0)
