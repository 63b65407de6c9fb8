"""Rest to rest on the straight line (armtraj.scurve.straight_line): the closed-form double-S against Ruckig."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve import scurve

ruckig = pytest.importorskip("ruckig")

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws
RTOL = checks.RTOL
ruckig_duration = checks.ruckig_duration
check_profile = checks.check_profile


def test_rest_to_rest_single_axis_equals_ruckig():
    rng = np.random.default_rng(11)
    for _ in range(150):
        p0, pf, vmax, amax, jmax, _, _ = draws.uniform_problem(rng, 1)
        traj = scurve(p0, pf, vmax, amax, jmax)
        expected = ruckig_duration(p0, pf, vmax, amax, jmax)
        assert traj.tf == pytest.approx(expected, rel=RTOL)
        check_profile(traj, p0, pf, vmax, amax, jmax)


def test_rest_to_rest_multi_axis_equals_ruckig_time_sync():
    """Rest to rest on several axes: Ruckig's time-synchronised duration; where the plan is the straight line
    (one S-curve s in [0, 1] with limits min_i limit_i / |d_i|) it is also the scaled one-axis problem's."""
    rng = np.random.default_rng(12)
    kinds = set()
    for _ in range(100):
        p0, pf, vmax, amax, jmax, _, _ = draws.uniform_problem(rng, 3)
        traj = scurve(p0, pf, vmax, amax, jmax)
        assert traj.tf == pytest.approx(ruckig_duration(p0, pf, vmax, amax, jmax), rel=RTOL)
        check_profile(traj, p0, pf, vmax, amax, jmax)
        kinds.add(traj.info["synchronization"])
        if traj.info["synchronization"] == "straight line":
            d = np.abs(pf - p0)
            scaled = [float(np.min(lim / d)) for lim in (vmax, amax, jmax)]
            assert traj.tf == pytest.approx(ruckig_duration([0.0], [1.0], *scaled), rel=RTOL)
            t = np.linspace(traj.t0, traj.tf, 50)
            i = int(np.argmax(d))
            s = (traj(t)[:, i] - p0[i]) / (pf[i] - p0[i])
            scale = (np.abs(p0) + np.abs(pf)).max()
            np.testing.assert_allclose(traj(t), p0 + np.outer(s, pf - p0), rtol=0, atol=1e-12 * scale)
    assert kinds == {"straight line", "time"}


def test_rest_to_rest_one_binding_axis_equals_ruckig_time_sync():
    """When one axis binds every limit, the straight line is also Ruckig's (synchronised) optimum."""
    rng = np.random.default_rng(13)
    for _ in range(50):
        p0 = rng.uniform(-1, 1, 3)
        d = rng.uniform(0.1, 1, 3) * rng.choice([-1, 1], 3)
        d[0] = 2.0  # axis 0 is the longest and gets the smallest limits: it binds all three
        vmax, amax, jmax = (np.full(3, x) for x in rng.uniform(0.2, 2, 3))
        traj = scurve(p0, p0 + d, vmax, amax, jmax)
        assert traj.info["limiting_axes"] == {"velocity": 0, "acceleration": 0, "jerk": 0}
        assert traj.tf == pytest.approx(ruckig_duration(p0, p0 + d, vmax, amax, jmax), rel=RTOL)
        phase = ruckig_duration(p0, p0 + d, vmax, amax, jmax, sync=ruckig.Synchronization.Phase)
        assert traj.tf == pytest.approx(phase, rel=RTOL)


@pytest.mark.parametrize(
    "D, expected_case",
    [(100.0, "va"), (0.5, "a"), (1e-3, "none")],
)
def test_rest_to_rest_cases(D, expected_case):
    """Each case of the closed form is reached (V = A = 1, J = 2: V J >= A^2)."""
    traj = scurve([0.0], [D], 1.0, 1.0, 2.0)
    assert traj.info["profile"] == expected_case
    assert traj.tf == pytest.approx(ruckig_duration([0.0], [D], 1.0, 1.0, 2.0), rel=RTOL)


def test_rest_to_rest_velocity_only_case():
    traj = scurve([0.0], [100.0], 1.0, 10.0, 1.0)  # V J < A^2: the acceleration limit is never reached
    assert traj.info["profile"] == "v"
    assert traj.tf == pytest.approx(ruckig_duration([0.0], [100.0], 1.0, 10.0, 1.0), rel=RTOL)


def test_a_vmax_far_beyond_the_motion_is_refused_with_what_to_do():
    # a hostile-input sweep: vmax = 1e300 against amax = jmax = 1 on a move of 1 was refused as "a move of length
    # zero" (every limit over its distance overflowed in the plan's units)
    import armtraj

    with pytest.raises(ValueError, match="cannot bind; give one nearer it"):
        armtraj.scurve([0.0], [1.0], 1e300, 1.0, 1.0)
    assert armtraj.scurve([0.0], [1.0], 1e100, 1.0, 1.0).duration == pytest.approx(32 ** (1 / 3), rel=1e-12)
