"""The units a plan runs in (armtraj.scurve.units): powers of two of the user's, exact in floating point."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve import scurve
from armtraj.scurve.accel_profiles import BRAKE_EPS

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws


@pytest.mark.parametrize("space, time", [(2.0**-20, 2.0**12), (2.0**30, 2.0**-8), (2.0**9, 2.0**-3)])
def test_power_of_two_units_plan_the_same_motion_bit_for_bit(space, time):
    """Every plan runs in power-of-two units where its limits are near 1 (scaling by 2**k is exact): the same
    problem in other power-of-two units is the same plan, every breakpoint and coefficient scaled exactly; with
    boundary accelerations too (the problems are first moved out of the range planned as given, limits in
    [1/16, 16], so that both are planned in their own units). A start outside the limits brakes first, as Ruckig,
    whose brake ends a margin of 2.2e-14 s (in the user's seconds, whatever the units) before its limits: there the
    plans differ by that margin in each problem's seconds, and by no more."""
    rng = np.random.default_rng(34)
    braked = 0
    for k in range(12):
        n = int(rng.integers(1, 5))
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, _ = draws.ruckig_like_accelerations(rng, n)
        if k % 3 == 0:
            v0 = v0 * 4.0  # (some start beyond vmax: a brake first)
        out = 2.0**-10  # out of the range planned as given
        problem = [x * out for x in (p0, pf, vmax, amax, jmax, v0, vf, a0, af)]
        base = scurve(*problem[:5], v0=problem[5], vf=problem[6], a0=problem[7], af=problem[8])
        powers = (0, 0, 1, 2, 3, 1, 1, 2, 2)
        scaled = [x * space / time**m for x, m in zip(problem, powers)]
        other = scurve(*scaled[:5], v0=scaled[5], vf=scaled[6], a0=scaled[7], af=scaled[8])
        if max(base.info.get("brake_durations", [0.0])) > 0.0:
            braked += 1
            margin = BRAKE_EPS * (1.0 + 1.0 / time)  # the two margins, in the first problem's seconds
            assert np.abs(other.breakpoints / time - base.breakpoints).max() <= margin
            assert other.info["duration"] == pytest.approx(base.info["duration"] * time, rel=1e-15, abs=margin * time)
            continue
        assert np.array_equal(other.breakpoints, base.breakpoints * time)
        for a, b in zip(base.segments, other.segments):
            assert np.array_equal(b.local, a.local * space / time ** np.arange(a.local.shape[1] - 1, -1, -1))
        assert other.info["duration"] == base.info["duration"] * time
    assert 0 < braked < 12


def test_plan_units_are_powers_of_two_that_bring_the_limits_near_one():
    # limits all in [1/16, 16]: the user's units; else a time unit 2**b and per axis a length unit 2**e with amax in
    # [1/2, 2] in plan units and e - b even (so square roots of velocities and jerks are exact), every conversion a
    # power of two (exact: there and back bit for bit)
    from armtraj.scurve.units import PlanUnits

    rng = np.random.default_rng(321)
    assert PlanUnits([1.0, 16.0], [0.0625, 2.0], [3.0, 9.0]).identity
    for _ in range(100):
        n = int(rng.integers(1, 7))
        vmax, amax, jmax = (10.0 ** rng.uniform(-8, 8, n) for _ in range(3))
        units = PlanUnits(vmax.tolist(), amax.tolist(), jmax.tolist())
        b, e = units.time, np.array(units.length)
        assert np.all((e - b) % 2 == 0)
        plan_a = np.array(units.to_plan(amax.tolist(), 2))
        assert np.all((plan_a >= 0.5) & (plan_a <= 2.0)) and np.array_equal(plan_a, np.ldexp(amax, 2 * b - e))
        for order, x in enumerate((rng.normal(0, 3, n), vmax, amax, jmax)):
            assert units.from_plan(units.to_plan(x.tolist(), order), order) == x.tolist()
        # the time unit: the geometric mean over the axes of sqrt(vmax / jmax), to a power of two
        assert abs(b - np.mean(np.log2(vmax / jmax)) / 2) <= 0.5
        assert units.times([1.0, 3.0]) == [2.0**b, 3.0 * 2.0**b]
        info = units.info({"duration": 1.5, "axis_durations": [1.0] * n, "axis_jerk": [1.0] * n})
        assert info["duration"] == 1.5 * 2.0**b and info["axis_jerk"] == units.from_plan([1.0] * n, 3)


def test_a_brake_planned_in_other_units_is_ruckigs_and_so_is_the_duration():
    # two starts outside the limits at a high jerk, planned in 2**-8 and 2**-9 s (fuzz seed 7, in the regressions):
    # Ruckig's brake ends its margin, 2.2e-14 s, before the acceleration limit; taken in plan units (1e-16 s) the
    # brake ended on it and the motion was 1.5e-9 and 6e-9 longer than Ruckig's. Now the brake's phases are
    # Ruckig's to a few ulp, and the duration Ruckig's within 1e-12 (its profile after that brake, too)
    import ruckig

    entries = draws.regressions(note="BRAKE_EPS")
    assert len(entries) == 2
    for e in entries:
        p = e["problem"]
        n = len(p["p0"])
        otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
        inp.current_position, inp.target_position = p["p0"], p["pf"]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = p["vmax"], p["amax"], p["jmax"]
        inp.current_velocity, inp.target_velocity = p["v0"], p["vf"]
        inp.current_acceleration, inp.target_acceleration = p["a0"], p["af"]
        assert otg.calculate(inp, out) == ruckig.Result.Working
        traj = scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], t0=p["t0"], v0=p["v0"], vf=p["vf"],
                      a0=p["a0"], af=p["af"])
        assert traj.duration == pytest.approx(out.duration, rel=1e-12)
        braked = [i for i, tb in enumerate(traj.info["brake_durations"]) if tb > 0.0]
        assert braked
        for i in braked:
            theirs = [t for t in out.profiles[0][i].brake.t if t > 0.0]
            ours = traj.info["phase_durations"][i][:len(theirs)]
            np.testing.assert_allclose(ours, theirs, rtol=4 * np.finfo(float).eps, atol=0.0)
