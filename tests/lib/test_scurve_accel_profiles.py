"""One axis with boundary accelerations (armtraj.scurve.accel_profiles): ramps between acceleration knots integrated
exactly, the fastest change between two states against Ruckig's velocity interface, and Ruckig's brake."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve.accel_profiles import (brake, cruise_position, fastest_state_change, integrate, position_after,
                                          positions_after, ramps_position, ramps_through)

ruckig = pytest.importorskip("ruckig")


def _phases(rng, k):
    """``k`` seeded constant-jerk phases ``[(jerk, dt)]``, some of them holds, some of length zero."""
    jerks = rng.choice([-1.0, 0.0, 1.0], k) * 10.0 ** rng.uniform(-1, 1, k)
    dts = rng.uniform(0.0, 2.0, k) * (rng.random(k) < 0.85)
    return [(float(j), float(t)) for j, t in zip(jerks, dts)]


def test_integrate_is_the_motion_and_its_peaks_are_exact():
    # the end state against the cubic pieces sampled finely (Taylor steps: exact to rounding), the position alone
    # (position_after, positions_after in a batch) the same float, and max |v|, |a| at least every sample's and
    # reached (a vertex inside a phase included)
    rng = np.random.default_rng(301)
    for _ in range(60):
        v0, a0 = rng.normal(0, 1, 2)
        ph = _phases(rng, int(rng.integers(1, 8)))
        p, v, a, vpk, apk = integrate(0.0, v0, a0, ph)
        assert position_after(v0, a0, ph) == p
        batch, none = positions_after(np.array([v0]), np.array([a0]), [(j, np.array([t])) for j, t in ph])
        assert not none.any() and batch[0] == p
        x, dx, ddx, seen_v, seen_a = 0.0, v0, a0, abs(v0), abs(a0)
        for j, dt in ph:
            tau = np.linspace(0.0, dt, 2001)
            vel = dx + ddx * tau + 0.5 * j * tau**2
            seen_v, seen_a = max(seen_v, np.abs(vel).max()), max(seen_a, abs(ddx + j * dt))
            x, dx, ddx = x + dx * dt + 0.5 * ddx * dt**2 + j * dt**3 / 6, vel[-1], ddx + j * dt
        scale = 1.0 + abs(v0) + abs(a0) + sum(abs(j) * t**3 + t for j, t in ph)
        assert (p, v, a) == pytest.approx((x, dx, ddx), abs=1e-12 * scale**3)
        assert seen_v <= vpk * (1 + 1e-12) and vpk == pytest.approx(seen_v, rel=1e-6)
        assert apk == pytest.approx(seen_a, rel=1e-12)
    assert integrate(0.0, 1.0, 0.0, [(1.0, -0.5)]) is None  # a negative duration


def test_fused_positions_are_the_built_profiles_floats():
    # ramps_position and cruise_position (the scans' root refinement, without building the phases) give the very
    # float integrate gives on the phases ramps_through and fastest_state_change build, and None where those are no
    # profile (a negative hold, no change, no time left to cruise), at seeded knots, holds and cruise velocities
    rng = np.random.default_rng(305)
    cruised = refused = 0
    for _ in range(300):
        A, J = 10.0 ** rng.uniform(-2, 2, 2)
        v0, vf = rng.normal(0, 2, 2)
        a0, af = rng.uniform(-A, A, 2)
        knots = [a0, *rng.uniform(-A, A, int(rng.integers(0, 3))), af]
        holds = (rng.uniform(-0.2, 2.0, len(knots) - 2) * (rng.random(len(knots) - 2) < 0.7)).tolist()
        want = integrate(0.0, v0, a0, ramps_through(knots, holds, J))
        got = ramps_position(v0, a0, knots, holds, J)
        assert got is None if want is None else got == want[0]
        vc, T = rng.normal(0, 2), rng.uniform(0.0, 8.0)
        c1, c2 = fastest_state_change(v0, a0, vc, 0.0, A, J), fastest_state_change(vc, 0.0, vf, af, A, J)
        t4 = None if c1 is None or c2 is None else T - sum(t for _, t in c1) - sum(t for _, t in c2)
        got = cruise_position(v0, a0, vc, vf, af, A, J, T)
        if t4 is None or t4 < 0.0:
            assert got is None
            refused += 1
        else:
            assert got == integrate(0.0, v0, a0, c1 + [(0.0, t4)] + c2)[0]
            cruised += 1
    assert cruised > 30 and refused > 30  # (both branches exercised)


def test_fastest_state_change_is_ruckigs_velocity_interface():
    # (va, aa) -> (vb, ab) with |a| <= A, jerk +-J: the state is reached; through a peak of the acceleration (jerk +J
    # first) where one exists, else a valley (what step 1's "up" profiles need), and the faster of the two (the
    # mirror image's first choice is the other) in Ruckig's time (its velocity interface, no velocity limit)
    rng = np.random.default_rng(302)
    compared = both = 0
    for _ in range(80):
        A, J = 10.0 ** rng.uniform(-1, 1, 2)
        va, vb = rng.normal(0, 2, 2)
        aa, ab = rng.uniform(-A, A, 2)
        ph = fastest_state_change(va, aa, vb, ab, A, J)
        assert ph is not None and all(t >= 0.0 for _, t in ph)
        _, v, a, _, apk = integrate(0.0, va, aa, ph)
        assert v == pytest.approx(vb, abs=1e-10 * (abs(va) + abs(vb) + A * A / J))
        assert a == pytest.approx(ab, abs=1e-10 * A) and apk <= A * (1 + 1e-12)
        other = fastest_state_change(-va, -aa, -vb, -ab, A, J)  # the mirror image: jerk -J first, if it exists
        durations = [sum(t for _, t in x) for x in (ph, other) if x is not None]
        both += len(durations) == 2 and ph[0][0] > 0.0 and other[0][0] > 0.0
        inp, out, otg = ruckig.InputParameter(1), ruckig.Trajectory(1), ruckig.Ruckig(1)
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [va], [aa]
        inp.target_velocity, inp.target_acceleration = [vb], [ab]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [1e9], [A], [J]
        if otg.calculate(inp, out) == ruckig.Result.Working:
            compared += 1
            assert min(durations) == pytest.approx(out.duration, rel=1e-9)
    assert compared >= 70 and both >= 2  # (both shapes exist, the peak the slower: the mirror image is Ruckig's)


def test_brake_ends_where_the_motion_can_come_back():
    # a start beyond vmax or amax (or bound to pass vmax whatever the jerk): the brake ends with |a| <= amax, and
    # either inside vmax and no longer bound to pass it, or beyond it with the acceleration pointing back (the profile
    # then finishes the return, as Ruckig's); a start inside the limits needs no brake
    rng = np.random.default_rng(303)
    braked = outside = 0
    for _ in range(300):
        V, A, J = 10.0 ** rng.uniform(-1, 1, 3)
        v0, a0 = rng.normal(0, 1.5) * V, rng.normal(0, 1.5) * A
        ph = brake(v0, a0, V, A, J)
        inside = abs(v0) <= V and abs(a0) <= A and abs(v0 + a0 * abs(a0) / (2 * J)) <= V
        assert (ph == []) == inside
        if inside:
            continue
        braked += 1
        _, v, a, _, _ = integrate(0.0, v0, a0, ph)
        tol = 1e-9 * (V + abs(v0) + A * A / J)
        assert abs(a) <= A * (1 + 1e-9)
        if abs(v) > V + tol:
            outside += 1
            assert a * v < 0.0
        else:
            assert abs(v + a * abs(a) / (2 * J)) <= V + tol
    assert braked > 100 and 0 < outside < braked
