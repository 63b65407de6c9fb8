"""armtraj.limits.types: Limits, a robot's joint limits as one validated value."""

import numpy as np
import pytest

import armtraj


def test_limits_validate_and_feed_the_checks():
    Limits = armtraj.Limits

    lim = Limits(q_min=[-1.0, -2.0], q_max=[1.0, 2.0], vmax=[1.0, 2.0], amax=None)
    assert lim.n_axes == 2 and lim.amax is None and repr(lim) == "Limits(n_axes=2, q_min, q_max, vmax)"
    with pytest.raises(ValueError, match="q_min\\[0\\] = 2 is above q_max\\[0\\] = 1"):
        Limits(q_min=[2.0, 0.0], q_max=[1.0, 1.0])
    with pytest.raises(ValueError, match="vmax has 3 entries but the others have 2"):
        Limits(q_min=[0.0, 0.0], vmax=[1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="vmax must be > 0"):
        Limits(vmax=[1.0, -1.0])
    with pytest.raises(ValueError, match="give n_axes"):
        Limits(vmax=1.0)
    with pytest.raises(ValueError, match="unknown field"):
        lim.replace(speed=1.0)
    with pytest.raises(ValueError, match="limits must be an armtraj.Limits"):
        armtraj.check_limits(armtraj.cubic([0.0], [1.0], 1.0), limits={"vmax": 1.0})
    # separate arguments take precedence over limits=
    traj = armtraj.trapezoid([0.0, 0.0], [1.0, 1.0], vmax=1.0, amax=1.0)
    assert armtraj.check_limits(traj, limits=lim).ok
    assert not armtraj.check_limits(traj, limits=lim, vmax=0.5).ok
    with pytest.raises(ValueError, match="q_min / q_max need the positions"):
        armtraj.check_limits([0.0, 1.0], [[0.0], [1.0]], None, vmax=2.0, q_max=1.0)


@pytest.mark.parametrize("seed", range(3))
def test_limits_broadcast_scalars_and_are_read_only(seed):
    Limits = armtraj.Limits
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    q_max = rng.uniform(0.5, 3.0, n)
    lim = Limits(q_min=-q_max, q_max=q_max, vmax=2.5, jmax=np.inf)
    assert lim.n_axes == n
    np.testing.assert_array_equal(lim.vmax, np.full(n, 2.5))
    np.testing.assert_array_equal(lim.jmax, np.full(n, np.inf))  # inf: no limit on that joint
    assert lim.amax is None and lim.effort is None
    with pytest.raises(ValueError):
        lim.q_max[0] = 0.0  # the arrays of a frozen value cannot be changed behind its back
    changed = lim.replace(amax=7.0, vmax=None)
    np.testing.assert_array_equal(changed.amax, np.full(n, 7.0))
    assert changed.vmax is None and changed.n_axes == n
    np.testing.assert_array_equal(changed.q_max, q_max)
    np.testing.assert_array_equal(lim.vmax, np.full(n, 2.5))  # replace made a copy: the original is unchanged


def test_from_limits_takes_each_missing_argument_from_the_limits():
    from armtraj.limits.types import from_limits

    lim = armtraj.Limits(vmax=[1.0, 2.0], amax=[3.0, 4.0])
    got = from_limits(lim, vmax=None, amax=[9.0, 9.0], jmax=None)
    np.testing.assert_array_equal(got["vmax"], [1.0, 2.0])
    assert got["amax"] == [9.0, 9.0] and got["jmax"] is None
    assert from_limits(None, vmax=5.0) == {"vmax": 5.0}
    with pytest.raises(ValueError, match="limits must be an armtraj.Limits"):
        from_limits({"vmax": 1.0}, vmax=None)


def test_position_bounds_fill_the_missing_side_with_infinity():
    from armtraj.limits.types import position_bounds

    assert position_bounds(None, None, 3) is None
    lo, hi = position_bounds([-1.0, -2.0, -3.0], None, 3)
    np.testing.assert_array_equal(lo, [-1.0, -2.0, -3.0])
    np.testing.assert_array_equal(hi, np.full(3, np.inf))
    lo, hi = position_bounds(None, 0.5, 2)
    np.testing.assert_array_equal(lo, np.full(2, -np.inf))
    np.testing.assert_array_equal(hi, [0.5, 0.5])
    with pytest.raises(ValueError, match=r"q_min\[1\] = 2 above q_max\[1\] = 1"):
        position_bounds([0.0, 2.0], [1.0, 1.0], 2)
