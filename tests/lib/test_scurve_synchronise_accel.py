"""Synchronisation with boundary accelerations and starts outside the limits (armtraj.scurve.synchronise_accel):
every motion checked, Ruckig's durations and motions, the brake first."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve import scurve

ruckig = pytest.importorskip("ruckig")

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws
RTOL = checks.RTOL
check_accelerated = checks.check_accelerated
check_braked = checks.check_braked
ruckig_or_none = checks.ruckig_or_none


@pytest.mark.parametrize("seed, sync, with_md", [(191, "time", False), (192, "time", True), (193, "phase", False)])
def test_boundary_accelerations_equal_ruckig(seed, sync, with_md):
    """a0, af != 0 on 1-6 axes (Ruckig-like, t0 up to 500 s, 1e6 limits): every motion checked, Ruckig's duration."""
    rng = np.random.default_rng(seed)
    compared = 0
    for _ in range(40):
        n = int(rng.integers(1, 7))
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, t0 = draws.ruckig_like_accelerations(rng, n)
        md = float(rng.uniform(0, 20)) if with_md else None
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, a0=a0, af=af, min_duration=md, sync=sync)
        T = traj.info["duration"]
        assert md is None or T >= md * (1 - 1e-12)
        check_accelerated(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, a0, af, min_duration=md, sync=sync)
        if expected is not None:
            compared += 1
            assert T == pytest.approx(expected, rel=RTOL)
    assert compared >= 35


def test_boundary_accelerations_single_axis_is_ruckigs_motion():
    """One axis: the time-optimal profile, sample for sample Ruckig's."""
    rng = np.random.default_rng(194)
    for _ in range(40):
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, _ = draws.ruckig_like_accelerations(rng, 1)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, a0=a0, af=af)
        otg, inp, out = ruckig.Ruckig(1), ruckig.InputParameter(1), ruckig.Trajectory(1)
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        inp.current_acceleration, inp.target_acceleration = a0.tolist(), af.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        assert otg.calculate(inp, out) == ruckig.Result.Working
        assert traj.info["duration"] == pytest.approx(out.duration, rel=RTOL)
        t = np.linspace(0, out.duration, 30)
        theirs = np.array([out.at_time(x)[0] for x in t])
        scale = (np.abs(p0) + np.abs(pf) + vmax * out.duration).max()
        np.testing.assert_allclose(traj(t), theirs, rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("seed, sync", [(196, "time"), (197, "none")])
def test_starts_outside_the_limits_brake_first_as_ruckig(seed, sync):
    """|v0| > vmax, |a0| > amax, or a start bound to pass vmax: Ruckig's brake, then the plan; Ruckig's duration."""
    rng = np.random.default_rng(seed)
    braked = 0
    for _ in range(40):
        n = int(rng.integers(1, 6))
        p0, pf, vmax, amax, jmax, _, vf, _, af, t0 = draws.ruckig_like_accelerations(rng, n)
        v0 = rng.normal(0, 0.8, n) * (1 + 3 * (rng.random(n) < 0.5))
        a0 = rng.normal(0, 0.8, n) * (1 + 3 * (rng.random(n) < 0.5))
        if sync == "none":
            af = np.zeros(n)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, a0=a0, af=af, sync=sync)
        braked += any(traj.info["brake_durations"])
        target = pf
        if sync == "none":
            target = pf + vf * (traj.info["duration"] - np.array(traj.info["axis_durations"]))
        check_braked(traj, p0, target, vmax, amax, jmax, v0, vf, a0, af)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, a0, af, sync=sync)
        if expected is not None and (sync != "none" or min(traj.info["axis_durations"]) > 0):
            assert traj.info["duration"] == pytest.approx(expected, rel=RTOL)
    assert braked >= 10


def test_sync_none_with_final_acceleration_goes_on_accelerating_or_says_why():
    """sync='none' with af != 0: after its own minimum an axis goes on at constant af (Ruckig's trajectory); where
    that would pass vmax before the slowest axis ends, a ValueError says so instead."""
    p0, pf, v0, vf = [0.0, 0.0], [0.1, 3.0], [0.0, 0.0], [0.2, 0.0]
    traj = scurve(p0, pf, 1.0, 1.0, 1.0, v0=v0, vf=vf, af=[0.05, 0.0], sync="none")
    own = traj.info["axis_durations"]
    h = traj.info["duration"] - own[0]
    p, v, a = traj.evaluate(traj.tf)
    assert h > 0 and v[0] == pytest.approx(0.2 + 0.05 * h, rel=1e-9) and a[0] == pytest.approx(0.05, rel=1e-9)
    assert p[0] == pytest.approx(0.1 + 0.2 * h + 0.025 * h * h, rel=1e-9)
    with pytest.raises(ValueError, match="sync='none': axis 0 reaches its target"):
        scurve(p0, pf, 1.0, 1.0, 1.0, v0=v0, vf=[0.9, 0.0], af=[0.3, 0.0], sync="none")


@pytest.mark.parametrize("sync", ["time", "none"])
def test_axes_without_accelerations_take_the_closed_form_steps(sync):
    """In a plan with boundary accelerations, an axis that starts and ends at zero acceleration (no brake) takes the
    steps of zero boundary accelerations (closed form): its step-1 profiles are the scans' (the same minimum and
    blocked intervals, to rounding), and the plan mixing both kinds of axes is Ruckig's, every motion checked."""
    from armtraj.scurve.accel_step1 import step1
    from armtraj.scurve.step1 import blocked_intervals
    from armtraj.scurve.synchronise_accel import _zero_step1

    rng = np.random.default_rng(196)
    compared = plain = 0
    for _ in range(40):
        n = int(rng.integers(2, 7))
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, t0 = draws.ruckig_like_accelerations(rng, n)
        keep = rng.random(n) < 0.3
        keep[0] = True  # axis 0 keeps its accelerations (the plan is one with boundary accelerations)
        a0, af = np.where(keep, a0, 0.0), np.where(keep & (sync == "time"), af, 0.0)  # ("none": an axis done early
        if not a0.any():  # goes on at af, which may be refused past vmax, as documented)
            a0[0] = 0.5 * amax[0]
            if abs(v0[0] + a0[0] * abs(a0[0]) / (2 * jmax[0])) > vmax[0]:
                a0[0] = -a0[0] if abs(v0[0] - a0[0] * abs(a0[0]) / (2 * jmax[0])) <= vmax[0] else 0.0
        if not (a0.any() or af.any()):
            continue
        for i in np.flatnonzero((a0 == 0.0) & (af == 0.0)):
            D = pf[i] - p0[i]
            cands, _ = _zero_step1(i, D, v0[i], vf[i], vmax[i], amax[i], jmax[i])
            scans = step1(D, v0[i], 0.0, vf[i], 0.0, vmax[i], amax[i], jmax[i])
            (t_zero, *_), b_zero = blocked_intervals([c[0] for c in cands], i)
            (t_scan, *_), b_scan = blocked_intervals([c[0] for c in scans], i)
            assert t_zero == pytest.approx(t_scan, rel=1e-12)
            assert np.allclose(np.ravel(b_zero), np.ravel(b_scan), rtol=1e-12) and len(b_zero) == len(b_scan)
            plain += 1
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, a0=a0, af=af, sync=sync)
        if sync == "time":
            check_accelerated(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, a0, af, sync=sync)
        if expected is not None:
            compared += 1
            assert traj.info["duration"] == pytest.approx(expected, rel=RTOL)
    assert compared >= 30 and plain >= 50
