"""Step 1 with boundary accelerations (armtraj.scurve.accel_step1): its batched scans give the scalar profiles'
floats."""

from __future__ import annotations

import numpy as np


def test_scans_batched_give_the_scalar_profiles_floats():
    """The scans of armtraj.scurve.accel_step1 and accel_step2 integrate their grids in numpy batches; those must be the scalar profiles'
    floats exactly (the same brackets, so the same roots), at seeded random knots and cruise velocities."""
    from armtraj.scurve.accel_profiles import fastest_state_change, integrate, positions_after
    from armtraj.scurve.accel_step1 import three_ramps, three_ramps_np
    from armtraj.scurve.accel_step2 import cruise_scans

    rng = np.random.default_rng(211)
    for _ in range(100):
        A, J, V = 10.0 ** rng.uniform(-2, 2, 3)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-A, A, 2)
        D, T = rng.normal(0, V * 3), rng.uniform(0, 10)
        C = J * (vf - v0) + 0.5 * (a0 * a0 - af * af)
        fam, sgn, x = rng.integers(0, 3, 40).astype(float), rng.choice([-1.0, 1.0], 40), rng.uniform(-A, A, 40)
        p, none = positions_after(v0, a0, three_ramps_np(fam, x, sgn, C, v0, a0, vf, af, A, J))
        want = [integrate(0.0, v0, a0, three_ramps(int(f), float(xk), float(s), C, v0, a0, vf, af, A, J))[0]
                for f, xk, s in zip(fam, x, sgn)]
        assert not none.any() and p.tolist() == want
        xs, fs, _ = cruise_scans([(D, v0, a0, vf, af, V, A, J, T, [])])[0]
        for vc, f in zip(xs, fs):
            c1, c2 = fastest_state_change(v0, a0, vc, 0.0, A, J), fastest_state_change(vc, 0.0, vf, af, A, J)
            t4 = None if c1 is None or c2 is None else T - sum(t for _, t in c1) - sum(t for _, t in c2)
            if t4 is None or t4 < 0.0:
                assert f == 0.0
            else:
                assert f == integrate(0.0, v0, a0, c1 + [(0.0, t4)] + c2)[0] - D


def test_step1_profiles_reach_the_target_and_the_fastest_is_ruckigs():
    # every profile step 1 keeps ends in (D, vf, af) within the limits, sorted by duration; the fastest is Ruckig's
    # minimum time for the axis alone
    import pytest
    import ruckig

    from armtraj.scurve.accel_profiles import integrate
    from armtraj.scurve.accel_step1 import step1

    rng = np.random.default_rng(371)
    compared = 0
    for _ in range(90):
        V, A, J = 10.0 ** rng.uniform(-1, 1, 3)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-A, A, 2) * (rng.random(2) < 0.8)
        if abs(v0 + a0 * abs(a0) / (2 * J)) > V or abs(vf - af * abs(af) / (2 * J)) > V:
            continue  # (a start bound to pass vmax brakes first; a target so is refused)
        D = float(rng.normal(0, 4))
        profiles = step1(D, v0, a0, vf, af, V, A, J)
        assert profiles and [T for T, _ in profiles] == sorted(T for T, _ in profiles)
        for T, ph in profiles:
            p, v, a, vpk, apk = integrate(0.0, v0, a0, ph)
            assert sum(t for _, t in ph) == T and all(t >= 0.0 for _, t in ph)
            assert abs(p - D) <= 1e-10 * (abs(D) + abs(v0) + abs(vf) + V * T)
            assert abs(v - vf) <= 1e-10 * V and abs(a - af) <= 1e-11 * A
            assert vpk <= V * (1 + 1e-12) and apk <= A * (1 + 1e-12)
        inp, out, otg = ruckig.InputParameter(1), ruckig.Trajectory(1), ruckig.Ruckig(1)
        inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [v0], [a0]
        inp.target_position, inp.target_velocity, inp.target_acceleration = [D], [vf], [af]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [V], [A], [J]
        if otg.calculate(inp, out) == ruckig.Result.Working:
            compared += 1
            assert profiles[0][0] == pytest.approx(out.duration, rel=1e-9)
    assert compared >= 40


def test_double_hold_profiles_in_closed_form_reach_the_target():
    # the profiles a0 -> A -> -A -> af with holds at A and -A (the position quadratic in the second hold, in closed
    # form): every one integrates to (D, vf, af) with holds >= 0, and where the integrated position at the shortest
    # holds falls short of D (one root beyond them: the position grows as A t6^2) exactly one profile is returned
    from armtraj.scurve.accel_profiles import integrate, ramps_position
    from armtraj.scurve.accel_step1 import _double_holds

    rng = np.random.default_rng(212)
    found = 0
    for _ in range(300):
        A, J = 10.0 ** rng.uniform(-1, 1, 2)
        v0, vf = rng.normal(0, 2, 2)
        a0, af = rng.uniform(-A, A, 2)
        D = float(rng.normal(0, 5))
        profiles = _double_holds(D, v0, a0, vf, af, A, J)
        for ph in profiles:
            p, v, a, _, _ = integrate(0.0, v0, a0, ph)
            T = sum(t for _, t in ph)
            assert min(t for _, t in ph) >= 0.0
            assert abs(p - D) <= 1e-12 * (abs(D) + abs(v0) + abs(vf) + A * T * T + abs(v0) * T)
            assert abs(v - vf) <= 1e-12 * (abs(v0) + abs(vf) + A * T) and abs(a - af) <= 1e-12 * A
        c = (vf - v0 - (af * af - a0 * a0) / (2 * J)) / A
        lo = max(0.0, -c)
        g = lambda t6: ramps_position(v0, a0, [a0, A, -A, af], [t6 + c, t6], J) - D  # noqa: E731
        if g(lo) < 0.0:
            assert len(profiles) == 1
            found += 1
    assert found > 30


def test_an_acceleration_limit_far_beyond_reach_changes_no_profile():
    # with |a0|, |af| <= r = sqrt(vmax jmax) no profile within vmax reaches an acceleration of 4 r
    # (accel_step1._knot_bound): step 1's profiles with amax = 1e6 r are those with amax = 4 r (their durations
    # within 1e-12, blocked intervals among them), the fastest Ruckig's; fuzz seed 7's axis (stored in the
    # regressions: its knot scan spread over [a0, amax] missed both ends of a blocked interval) plans at Ruckig's
    # duration
    import draws  # tests/fuzz/draws.py (on pytest's pythonpath)
    import pytest

    from armtraj import scurve
    from armtraj.scurve import ruckig_duration
    from armtraj.scurve.accel_step1 import step1

    rng = np.random.default_rng(707)
    blocked = 0
    for _ in range(400):
        V, J = 10.0 ** rng.uniform(-1, 1, 2)
        r = np.sqrt(V * J)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-r, r, 2)
        if abs(v0 + a0 * abs(a0) / (2 * J)) > V or abs(vf - af * abs(af) / (2 * J)) > V:
            continue  # (a start bound to pass vmax brakes first; a target so is refused)
        D = float(rng.normal(0, 1) * V * np.sqrt(V / J))
        far, near = (step1(D, v0, a0, vf, af, V, k * r, J) for k in (1e6, 4.0))
        assert far and [T for T, _ in far] == pytest.approx([T for T, _ in near], rel=1e-12)
        assert far[0][0] == pytest.approx(ruckig_duration([0.0], [D], V, 1e6 * r, J, v0, vf, a0, af), rel=1e-9)
        blocked += len(far) > 1
    assert blocked >= 10
    entry, = draws.regressions(note="_knot_bound")
    p = dict(entry["problem"])
    traj = scurve(**p)
    p.pop("t0")
    assert traj.info["duration"] == pytest.approx(ruckig_duration(**p), rel=1e-12)
