"""Step 1 with zero boundary accelerations (armtraj.scurve.step1): each axis' extremal profiles, its blocked
intervals and the common duration, against Ruckig."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve import scurve

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws
RTOL = checks.RTOL
check_profile = checks.check_profile
compare_moving = checks.compare_moving
ruckig_or_none = checks.ruckig_or_none


def test_boundary_velocities_single_axis_equals_ruckig():
    """One axis: Ruckig's step 1 (its fastest profile, or the end of a blocked interval), to 1e-11 relative.

    Measured on 1e4 problems (benchmarks/bench_scurve.py): about 2e-13; the tolerance
    is tighter than the 1e-9 goal so that losing digits on small velocity changes fails.
    """
    compare_moving(21, 1, 200, rtol=1e-11)


def test_min_duration_is_ruckigs_minimum_duration():
    """The motion takes at least min_duration: the earliest duration from it on that no axis has blocked."""
    rng = np.random.default_rng(184)
    longer = 0
    for _ in range(80):
        n = int(rng.integers(1, 7))
        p0, pf, vmax, amax, jmax, v0, vf, t0 = draws.ruckig_like(rng, n, rest=rng.random() < 0.3)
        md = float(rng.uniform(0, 20))
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, min_duration=md)
        assert traj.duration >= md * (1 - 1e-12)
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, min_duration=md)
        if expected is not None:
            assert traj.duration == pytest.approx(expected, rel=RTOL)
        longer += traj.duration > scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf).duration * (1 + 1e-9)
    assert longer > 40  # min_duration mostly matters
    # a still start at the target with a minimum duration: it stays there that long
    traj = scurve([1.0], [1.0], 1.0, 1.0, 1.0, min_duration=2.0)
    assert traj.duration == 2.0 and np.all(traj(np.linspace(0, 2, 9)) == 1.0)
