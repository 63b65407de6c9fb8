"""Step 2 with zero boundary accelerations (armtraj.scurve.step2): a held-back axis' profile of the common duration,
in the seven phases of the contract."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve import scurve

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws
ruckig_duration = checks.ruckig_duration
check_profile = checks.check_profile
compare_moving = checks.compare_moving
check_seven_phases = checks.check_seven_phases


def test_boundary_velocities_three_axes_equals_ruckig():
    """Three axes, time synchronised: the faster axes are slowed to the common duration (step 2)."""
    slowed = compare_moving(22, 3, 200, rtol=1e-11)
    assert slowed > 100  # most problems hold some axis back: step 2 is exercised


def test_held_back_axis_with_a_single_velocity_change():
    """A short slow axis beside a long one: it cannot cruise at a peak velocity, it must wait around one change.

    (Ruckig's step 2 solves it with a held acceleration and a UDUD profile; here the change
    v0 -> vf is slowed to a lower acceleration plateau and a cruise fills the rest, in the
    seven-phase order.)
    """
    p0, pf = [0.0, 0.0], [0.5097771532595066, 3.0]
    v0, vf = [-0.7884575360200013, 0.0], [1.1068457764538142, 0.0]
    vmax, amax, jmax = [1.255, 1.0], [1.635, 1.0], [1.584, 1.0]
    traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
    assert traj.info["limiting_axis"] == 1
    assert traj.info["axis_profiles"][0].startswith("slowed change")
    assert traj.tf == pytest.approx(ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf), rel=1e-11)
    check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)


def test_held_back_axis_whose_large_change_reaches_the_acceleration_limit():
    """Step 2 with the peak where the two fastest changes fill the duration, when even the smallest peak has a
    trapezoidal large change (no triangular-triangular piece): found once in the 1e4-problem sweep."""
    p0, pf = [0.5359003068204493, 0.012869055704923804, 0.18106709510141972], [-0.012101349484416213, 0.5398975237404169, -0.13568989715191648]
    vmax, amax = [0.27448795750946886, 0.8916512001890539, 1.0940194770145053], [1.9269497729035314, 0.2257217460057979, 1.250101123623163]
    jmax = [0.3211713280198525, 0.6403848566037563, 0.3301751709065174]
    v0, vf = [-0.16957130325447878, 0.5358474423037187, -0.5790722384378758], [0.23334485386728038, -0.5414481543594408, 1.0350263757557805]
    traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
    assert traj.tf == pytest.approx(ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf), rel=1e-11)
    check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
    check_seven_phases(traj, jmax)


def test_every_axis_has_seven_phases_in_the_contract_order():
    """Rest to rest and time synchronised, on seeded problems: at most seven phases per axis, jerk +j, 0, -j, 0, -j, 0, +j."""
    rng = np.random.default_rng(41)
    seen = set()
    for k in range(240):
        p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, 3, moving=k % 4 != 0)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
        check_seven_phases(traj, jmax)
        seen.update(traj.info.get("axis_profiles", ["straight line"]))
    # every family of a held-back axis is exercised (step 2)
    assert {"time-optimal", "peak", "valley", "slowed change, cruise at v0", "slowed change, cruise at vf",
            "straight line"} <= seen, seen
