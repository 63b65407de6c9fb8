"""The motion from the axes' phases (armtraj.scurve.assemble): the common breakpoints, each piece's cubic, and the
check of the coefficients as written, which refuses a motion that misses its target or breaks a limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

import checks  # tests/fuzz/checks.py (on pytest's pythonpath): the fuzz's own checks of a motion and its tolerances
import draws  # tests/fuzz/draws.py (on pytest's pythonpath): the stored regressions among the problems
from armtraj import scurve
from armtraj.scurve import ruckig_duration as library_ruckig_duration
from armtraj.scurve.accel_profiles import integrate
from armtraj.scurve.assemble import JERK_ORDER, NotCovered, assemble, check_axis, jerk_order
from scurve_checks import RTOL, check_braked  # tests/lib/scurve_checks.py (on pytest's pythonpath)


def _rest_to_rest(rng):
    """One axis' seven phases rest to rest (jerk +-J, holds at +-A and a cruise at V), and its distance, exactly."""
    V, A, J = 10.0 ** rng.uniform(-1, 1, 3)
    tj = min(A / J, np.sqrt(V / J))  # the jerk phases end at A, or at V without a hold
    tc = max(V / (J * tj) - tj, 0.0)
    phases = [tj, tc, tj, float(rng.uniform(0.0, 3.0)), tj, tc, tj]
    D = integrate(0.0, 0.0, 0.0, list(zip(jerk_order(J), phases)))[0]
    return phases, D, V, A, J


def _spec(phases, D, V, A, J, p0=0.0):
    return (phases, jerk_order(J), p0, 0.0, 0.0, D, V, A, J, sum(phases), 0.0, 0.0)


def test_pieces_are_the_phases_and_end_in_the_target_state():
    # several axes of one duration: the breakpoints are the union of their phase starts (from t0), every piece of
    # every axis has the jerk of the phase it lies in, and the motion ends in (p0 + D, 0, 0) within the check's
    # tolerance, evaluated from the coefficients as written
    rng = np.random.default_rng(311)
    for _ in range(30):
        n = int(rng.integers(1, 4))
        axes = [_rest_to_rest(rng) for _ in range(n)]
        T = max(sum(ph) for ph, *_ in axes)
        specs = []
        for ph, D, V, A, J in axes:
            ph = list(ph)
            ph[3] += T - sum(ph)  # every axis as long: a longer cruise (the same distance plus V times it)
            specs.append(_spec(ph, integrate(0.0, 0.0, 0.0, list(zip(jerk_order(J), ph)))[0], V, A, J, p0=1.5))
        t0 = float(rng.uniform(-10, 10))
        breaks, local = assemble(specs, T, t0)
        starts = sorted({float(t) for spec in specs for t in np.cumsum([0.0] + spec[0][:-1])[np.array(spec[0]) > 0]})
        kept = []  # pieces shorter than the resolution of the absolute time merge into their neighbour
        for t in starts:
            if t0 + t < t0 + T and (not kept or t0 + t > t0 + kept[-1]):
                kept.append(t)
        starts = kept
        assert len(breaks) - 1 == len(starts) and breaks[0] == t0 and breaks[-1] == t0 + T
        np.testing.assert_allclose(np.array(breaks[:-1]) - t0, starts, rtol=0, atol=1e-9 * T)
        mids = 0.5 * (np.array(breaks[1:]) + breaks[:-1]) - t0
        for i, spec in enumerate(specs):
            ends = np.cumsum(spec[0])
            phase = np.minimum(np.searchsorted(ends, mids, side="right"), 6)
            wide = np.diff(breaks) > 1e-9 * T  # (a piece within rounding of a phase end may take either phase)
            np.testing.assert_allclose(6 * local[wide, i, 0], (np.array(JERK_ORDER)[phase] * spec[8])[wide], rtol=1e-9)
            w = np.diff(breaks)[-1]
            c3, c2, c1, c0 = local[-1, i]
            end = (c0 + w * (c1 + w * (c2 + w * c3)), c1 + w * (2 * c2 + 3 * w * c3), 2 * c2 + 6 * w * c3)
            assert end == pytest.approx((1.5 + spec[5], 0.0, 0.0), abs=1e-9 * (abs(spec[5]) + 1.5 + spec[6] * T))


def test_a_motion_that_misses_or_breaks_a_limit_is_refused():
    # the check reads the coefficients as written: a distance the phases do not cover, or a limit below the peak
    # they reach, is a NotCovered error (never a returned motion); check_axis names what fails
    rng = np.random.default_rng(312)
    for _ in range(20):
        ph, D, V, A, J = _rest_to_rest(rng)
        T = sum(ph)
        breaks, local = assemble([_spec(ph, D, V, A, J)], T, 0.0)
        out = local[:, 0, :].ravel().tolist()
        widths = np.diff(breaks).tolist()
        assert check_axis(out, 0, widths, 0.0, 0.0, 0.0, D, 0.0, 0.0, V, A, J, abs(D) + V * T) is None
        with pytest.raises(NotCovered, match="fails its check"):
            assemble([_spec(ph, D * (1 + 1e-6), V, A, J)], T, 0.0)
        with pytest.raises(NotCovered, match="fails its check"):
            assemble([_spec(ph, D, V * (1 - 1e-6), A, J)], T, 0.0)
        assert "end state misses" in check_axis(out, 0, widths, 0.0, 0.0, 0.0, D * 1.01, 0.0, 0.0, V, A, J, abs(D))
        assert "jerk" in check_axis(out, 0, widths, 0.0, 0.0, 0.0, D, 0.0, 0.0, V, A, J * 0.99, abs(D))


#: Helper D's failing inputs (report A.1: a start outside the limits at a high jerk, pieces of ~1e-7 s at absolute
#: times of hundreds of seconds) and a final jerk phase merged at 9.5e5 s, stored once, in the fuzz's regressions.
_D_CASES = [e["problem"] for e in draws.regressions("scurve/outside")
            if e["failures"] == ["end acceleration misses (see note)"]]


def _outside_at_high_jerk(rng):
    """A problem of D's class: one axis or a few, vmax and amax U(0.08, 1), jmax U(1e4, 1e6), the start beyond the
    velocity limit (N(0, 2) or 1.05-3 vmax) on one axis, a boundary acceleration, t0 0 or U(0, 300)."""
    n = int(rng.integers(1, 4))
    vmax, amax = rng.uniform(0.08, 1.0, (2, n))
    jmax = rng.uniform(1e4, 1e6, n)
    v0, a0 = rng.normal(0.0, 0.5, (2, n)) * [vmax, amax]
    k = int(rng.integers(n))
    v0[k] = math.copysign(rng.uniform(1.05, 30.0), rng.normal()) * vmax[k]
    vf = rng.uniform(-0.9, 0.9, n) * vmax * (rng.random(n) < 0.8)
    af = rng.uniform(-0.5, 0.5, n) * amax * (rng.random(n) < 0.5)
    t0 = float(rng.uniform(0.0, 300.0)) if rng.random() < 0.5 else 0.0
    arrays = dict(p0=rng.normal(0.0, 4.0, n), pf=rng.normal(0.0, 4.0, n), vmax=vmax, amax=amax, jmax=jmax, v0=v0,
                  vf=vf, a0=a0, af=af)
    return dict({k: v.tolist() for k, v in arrays.items()}, t0=t0, sync="time")


def _failures(p):
    traj = scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], t0=p["t0"], v0=p["v0"], vf=p["vf"], a0=p["a0"],
                  af=p["af"], sync=p["sync"])
    pieces = checks.own_pieces(traj)
    failures, scale = checks.motion_failures(traj, start=(p["p0"], p["v0"], p["a0"]), target=(p["pf"], p["vf"], p["af"]),
                                             jmax=p["jmax"], state_rtol=checks.SCURVE_RTOL, time_ulps=checks.TIME_ULPS,
                                             pieces=pieces)
    return traj, pieces, failures, scale


def test_a_start_outside_at_a_high_jerk_ends_in_its_target_state():
    # helper D's inputs (the end acceleration missed af by up to 6e-7 of its scale) and seeded problems of their
    # class: the end state within 1e-10 of each quantity's scale (no allowance for rounding: the last piece is
    # written back from the target state), the start state too, |jerk| <= jmax (1e-12), and at every joint each
    # quantity within 1e-10 of its scale plus its derivative's scale times the float resolution of the times
    rng = np.random.default_rng(1818)
    problems = _D_CASES + [_outside_at_high_jerk(rng) for _ in range(12)]
    assert len(_D_CASES) == 5
    for p in problems:
        traj, _, failures, scale = _failures(p)
        assert failures == [], (failures, p)
        p_end, v_end, a_end = traj.evaluate(traj.tf)
        assert np.abs(a_end - p["af"]).max() <= 1e-10 * scale[2]
        assert np.abs(v_end - p["vf"]).max() <= 1e-10 * scale[1]


def test_the_joint_tolerance_is_the_resolution_of_the_times_and_still_fails():
    # the named term is jmax times a few ulps of the motion's absolute times: an acceleration jump of ten times it
    # at one joint of D's first problem is reported, as is an end acceleration off by 1e-9 of its scale
    p = _D_CASES[0]
    traj, (c, x), failures, scale = _failures(p)
    assert failures == []
    resolution = checks.TIME_ULPS * np.finfo(float).eps * max(abs(x[0]), abs(x[-1]))
    assert resolution <= 8.0 * np.spacing(x[-1])  # a few ulps of the latest time, not a blanket tolerance
    jump = 10.0 * (checks.SCURVE_RTOL * scale[2] + resolution * scale[3])
    bad = c.copy()
    bad[1, len(x) // 2] += 0.5 * jump  # the acceleration 2 c2 at the start of a middle piece
    found, _ = checks.motion_failures(None, jmax=p["jmax"], state_rtol=checks.SCURVE_RTOL, time_ulps=checks.TIME_ULPS,
                                      pieces=(bad, x))
    assert any(f.startswith("acceleration jumps by") for f in found), found
    off = c.copy()
    off[1, -1] += 0.5e-9 * scale[2]  # the last piece's acceleration, and so the end state's
    found, _ = checks.motion_failures(None, target=(p["pf"], p["vf"], p["af"]), state_rtol=checks.SCURVE_RTOL,
                                      time_ulps=checks.TIME_ULPS, pieces=(off, x))
    assert any(f.startswith("end acceleration misses") for f in found), found


#: Issue 18's a0 = 1.38 amax whose brake takes the velocity to 12000 vmax, and one of its class from the fuzz: the
#: ramp back from thousands of vmax landed on the cruise at vmax 1e-12 to 6e-12 of it beyond (the rounding of the
#: large velocity), and the motion was refused; stored in the fuzz's regressions.
_FAR_BEYOND = [e["problem"] for e in draws.regressions("scurve/outside", "_split_landings")]


def test_a_brake_far_beyond_vmax_comes_back_onto_it_within_the_limits():
    # Ruckig's duration, and the motion: start and end state, continuity, |jerk| <= jmax, and from the first
    # breakpoint after the brake inside the limits on, |v| <= vmax and |a| <= amax (1e-12) between breakpoints too
    # (the exact extrema of every piece); the way back starts thousands of times beyond vmax
    assert len(_FAR_BEYOND) == 2
    for p in _FAR_BEYOND:
        traj = scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], t0=p["t0"], v0=p["v0"], vf=p["vf"],
                      a0=p["a0"], af=p["af"], sync=p["sync"])
        ref = library_ruckig_duration(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], v0=p["v0"], vf=p["vf"],
                                      a0=p["a0"], af=p["af"])
        assert traj.duration == pytest.approx(ref, rel=RTOL)
        check_braked(traj, p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], p["v0"], p["vf"], p["a0"], p["af"])
        k = int(np.argmax(np.abs(p["a0"]) / np.asarray(p["amax"])))  # the axis that brakes
        starts = traj.breakpoints[:-1] - traj.t0
        back = [seg.local[k, 2] for seg, t in zip(traj.segments, starts) if t < traj.info["limits_hold_from"][k]]
        assert max(abs(v) for v in back) > 1000 * p["vmax"][k]


def _stored_outside_problem_passes(marker):
    """The stored scurve/outside regression whose note holds ``marker``, planned: the fuzz's checks pass and the end
    acceleration is af within 1e-10 of its scale. ``(problem, trajectory, its own pieces (c, x))``."""
    entry, = draws.regressions("scurve/outside", marker)
    p = entry["problem"]
    traj, pieces, failures, scale = _failures(p)
    assert failures == []
    assert np.abs(traj.evaluate(traj.tf)[2] - p["af"]).max() <= 1e-10 * scale[2]
    return p, traj, pieces


def test_a_late_landing_on_vmax_ends_on_it_and_the_motion_in_its_target_state():
    # a ramp onto the cruise at -vmax after a brake, ending at t = 77 s (fuzz seed 18, stored in the regressions):
    # the piece's width is its phase's only to the rounding of the breakpoints, which at its acceleration carried it
    # past vmax, and the motion fell back to pieces written forward (the end acceleration 6.5e-10 of its scale off).
    # The fuzz's checks (end state within 1e-10 of each scale, the joints with the times' resolution), and from the
    # first breakpoint after the brakes inside the limits on |v| <= vmax, |a| <= amax (1e-12, exact extrema)
    p, traj, (c, x) = _stored_outside_problem_passes("_cruise_at_limit")
    hold = traj.t0 + traj.info["brake_duration"]
    k = int(np.searchsorted(x, hold - 1e-12 * abs(hold)))
    after, _ = checks.motion_failures(None, vmax=p["vmax"], amax=p["amax"], jmax=p["jmax"], continuity=0,
                                      pieces=(c[:, k:], x[k:]))
    assert after == [] and k < len(x) - 1


def test_a_last_jerk_phase_shorter_than_the_times_resolution_still_ends_at_af():
    # fuzz seed 7 (stored in the regressions): an axis without boundary accelerations beside one that brakes, its
    # jerk phases 1.9e-11 plan seconds long in a motion of 4.3e5 s (jmax 2.4e5, amax 14): its last one started
    # within the resolution of tf and was dropped, so the motion ended on its plateau's acceleration (2.2e-6, not
    # af = 0). The last piece is now one float wide: the fuzz's checks hold, the end acceleration is af within 1e-10
    # of its scale, and that piece's jerk within the axis' jmax
    p, traj, (c, x) = _stored_outside_problem_passes("one float wide")
    assert x[-2] == math.nextafter(x[-1], -math.inf)
    assert np.all(np.abs(6.0 * c[0, -1]) <= np.asarray(p["jmax"]) * (1 + 1e-12))
