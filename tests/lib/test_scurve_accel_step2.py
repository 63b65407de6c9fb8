"""Step 2 with boundary accelerations (armtraj.scurve.accel_step2): one axis' profile of exactly a given duration,
wherever Ruckig has one (its minimum_duration), checked to reach the target state within the limits."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve.accel_profiles import integrate, is_valid_profile
from armtraj.scurve.accel_step1 import step1
from armtraj.scurve.accel_step2 import step2
from armtraj.scurve.step1 import blocked_intervals

ruckig = pytest.importorskip("ruckig")


def _ruckig_duration(D, v0, a0, vf, af, V, A, J, T):
    inp, out, otg = ruckig.InputParameter(1), ruckig.Trajectory(1), ruckig.Ruckig(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [v0], [a0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [D], [vf], [af]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [V], [A], [J]
    inp.minimum_duration = T
    return out.duration if otg.calculate(inp, out) == ruckig.Result.Working else None


def test_a_profile_of_every_duration_ruckig_reaches():
    # durations from the axis' minimum to three times it, outside its blocked intervals: a profile of exactly that
    # duration that ends in (D, vf, af) within the limits, where Ruckig (minimum_duration) takes that long too
    rng = np.random.default_rng(361)
    found = 0
    for _ in range(40):
        V, A, J = 10.0 ** rng.uniform(-0.5, 0.5, 3)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-A, A, 2) * (rng.random(2) < 0.8)
        if abs(v0 + a0 * abs(a0) / (2 * J)) > V or abs(vf - af * abs(af) / (2 * J)) > V:
            continue  # (a start bound to pass vmax brakes first; a target so is refused)
        D = float(rng.normal(0, 3))
        cands = step1(D, v0, a0, vf, af, V, A, J)
        Ts, blocked = blocked_intervals([c[0] for c in cands], 0)
        for T in Ts[0] * rng.uniform(1.0, 3.0, 4):
            if any(lo <= T <= hi for lo, hi in blocked):
                continue
            if _ruckig_duration(D, v0, a0, vf, af, V, A, J, T) != pytest.approx(T, rel=1e-9):
                continue
            ph = step2(D, v0, a0, vf, af, V, A, J, T, [c for c in cands if c[1]])
            assert ph is not None, (D, v0, a0, vf, af, V, A, J, T)
            assert sum(t for _, t in ph) == pytest.approx(T, rel=1e-12)
            assert is_valid_profile(ph, D, v0, a0, vf, af, V, A)
            p, v, a, vpk, apk = integrate(0.0, v0, a0, ph)
            assert abs(p - D) <= 1e-10 * (abs(D) + abs(v0) + abs(vf) + V * T) and vpk <= V * (1 + 1e-12)
            found += 1
    assert found >= 50


def test_coarse_cruise_is_a_valid_profile_and_step2_axes_falls_back():
    # step2_axes tries a cruise from a coarse scan first (coarse_cruise) and the fine scans only where it finds none:
    # every profile either returns takes exactly T and ends in (D, vf, af) within the limits (integrated here), the
    # coarse scan finds one wherever it is asked on nearly every axis, and an axis it misses is still solved by the
    # fine scan (step2) when there is a profile of that duration
    from armtraj.scurve.accel_step2 import coarse_cruise, step2_axes

    rng = np.random.default_rng(362)
    asked = coarse = 0
    for _ in range(60):
        V, A, J = 10.0 ** rng.uniform(-1, 1, 3)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-A, A, 2) * (rng.random(2) < 0.8)
        if abs(v0 + a0 * abs(a0) / (2 * J)) > V or abs(vf - af * abs(af) / (2 * J)) > V:
            continue
        D = float(rng.normal(0, 3))
        cands = step1(D, v0, a0, vf, af, V, A, J)
        Ts, blocked = blocked_intervals([c[0] for c in cands], 0)
        ext = [c for c in cands if c[1]]
        for T in Ts[0] * rng.uniform(1.0, 3.0, 3):
            if any(lo <= T <= hi for lo, hi in blocked):
                continue
            pr = (D, v0, a0, vf, af, V, A, J, T, ext)
            fine = step2(*pr)
            quick = coarse_cruise(*pr)
            (batched,) = step2_axes([pr])
            asked += 1
            coarse += quick is not None
            assert (batched is None) == (fine is None)
            for ph in (quick, batched):
                if ph is None:
                    continue
                p, v, a, vpk, apk = integrate(0.0, v0, a0, ph)
                assert sum(t for _, t in ph) == pytest.approx(T, rel=1e-12) and min(t for _, t in ph) >= 0.0
                assert abs(p - D) <= 1e-10 * (abs(D) + abs(v0) + abs(vf) + V * T)
                assert abs(v - vf) <= 1e-10 * V and abs(a - af) <= 1e-11 * A
                assert vpk <= V * (1 + 1e-12) and apk <= A * (1 + 1e-12)
    assert asked >= 100 and coarse >= 0.9 * asked
