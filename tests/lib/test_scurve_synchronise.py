"""Time, phase and no synchronisation with zero boundary accelerations (armtraj.scurve.synchronise), against
Ruckig's durations and Ruckig's own motions."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve import scurve

ruckig = pytest.importorskip("ruckig")

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws
RTOL = checks.RTOL
check_profile = checks.check_profile
ruckig_or_none = checks.ruckig_or_none


def test_sync_none_each_axis_its_own_minimum_then_on_at_vf():
    """Each axis ends its profile at its own minimum time, then goes on at vf with zero acceleration, as Ruckig's
    trajectory does; the motion lasts as long as the slowest axis (Ruckig's duration)."""
    rng = np.random.default_rng(185)
    for _ in range(60):
        n = int(rng.integers(2, 7))
        p0, pf, vmax, amax, jmax, v0, vf, t0 = draws.ruckig_like(rng, n, rest=rng.random() < 0.3)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, sync="none")
        if traj.duration == 0.0:
            continue
        own = np.array(traj.info["axis_durations"])
        np.testing.assert_allclose(own, traj.info["axis_min_durations"], rtol=1e-12)
        assert traj.duration == pytest.approx(own.max(), rel=1e-12)
        for i in range(n):  # alone, each axis takes its own minimum time
            if own[i] > 0:
                alone = scurve(p0[i:i + 1], pf[i:i + 1], vmax[i], amax[i], jmax[i], v0=v0[i], vf=vf[i])
                assert own[i] == pytest.approx(alone.duration, rel=1e-12)
        check_profile(traj, p0, pf + vf * (traj.duration - own), vmax, amax, jmax, v0, vf)
        p_own = np.array([traj.evaluate(t0 + own[i])[0][i] for i in range(n)])
        scale = np.abs(p0) + np.abs(pf) + vmax * traj.duration
        assert np.all(np.abs(p_own - pf) <= 1e-8 * scale)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, sync="none")
        if expected is not None and own.min() > 0:  # (Ruckig plans a loop for an axis already at its target)
            assert traj.duration == pytest.approx(expected, rel=RTOL)


def test_sync_phase_is_a_straight_line_where_ruckig_has_one():
    """Collinear boundary states: the limiting axis' profile scaled on every axis where it keeps the limits (a
    straight line through p0 and pf), else time synchronisation; the duration is Ruckig's either way."""
    rng = np.random.default_rng(186)
    seen = set()
    for _ in range(80):
        n = int(rng.integers(2, 7))
        p0, pf, vmax, amax, jmax, _, _, t0 = draws.ruckig_like(rng, n)
        d = pf - p0
        reach = float(np.min(vmax / np.maximum(np.abs(d), 1e-300)))
        v0 = d * reach * rng.uniform(-0.9, 0.9) * (rng.random() < 0.7)
        vf = d * reach * rng.uniform(-0.9, 0.9) * (rng.random() < 0.7)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, sync="phase")
        kind = traj.info["synchronization"]
        seen.add(kind)
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, sync="phase")
        if expected is not None:
            assert traj.duration == pytest.approx(expected, rel=RTOL)
        if kind in ("phase", "straight line"):
            t = np.linspace(traj.t0, traj.tf, 31)
            i = int(np.argmax(np.abs(d)))
            s = (traj(t)[:, i] - p0[i]) / d[i]
            scale = (np.abs(p0) + np.abs(pf) + vmax * traj.duration).max()
            np.testing.assert_allclose(traj(t), p0 + np.outer(s, d), rtol=0, atol=1e-9 * scale)
    assert {"phase", "time"} <= seen, seen
    # not collinear: time synchronisation, as Ruckig
    traj = scurve([0.0, 0.0], [1.0, 1.0], 1.0, 1.0, 1.0, v0=[0.5, 0.0], sync="phase")
    assert traj.info["synchronization"] == "time"


def test_sync_phase_is_ruckigs_own_motion():
    """Where Ruckig keeps the straight line (phase synchronisation) so do we, and our motion is its motion, sample
    for sample. Where it falls back to time synchronisation we may still keep the line, at the same duration: where
    rounding alone breaks its collinearity test (2.2e-16 absolute; ours is 1e-12 relative), or where the limiting
    axis' profile it scales is another of the same duration (it may scale a UDUD profile)."""
    rng = np.random.default_rng(188)
    eps = np.finfo(float).eps
    agree = 0
    for _ in range(60):
        n = 3
        p0, d = rng.normal(0, 2, n), rng.normal(0, 2, n)
        pf = p0 + d
        vmax, amax, jmax = (rng.uniform(0.5, 4, n) for _ in range(3))
        reach = np.min(vmax / np.abs(d))
        v0, vf = d * reach * rng.uniform(-0.9, 0.9), d * reach * rng.uniform(-0.9, 0.9)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, sync="phase")
        otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        inp.synchronization = ruckig.Synchronization.Phase
        assert otg.calculate(inp, out) == ruckig.Result.Working
        assert traj.info["duration"] == pytest.approx(out.duration, rel=RTOL)
        t = np.linspace(0, out.duration, 40)
        theirs = np.array([out.at_time(x)[0] for x in t])
        s = (theirs - p0) / d
        their_line = np.allclose(s, s[:, :1], rtol=0, atol=1e-9)
        our_line = traj.info["synchronization"] in ("phase", "straight line")
        ruckig_collinear = all(np.all(np.abs(x - x[0] / d[0] * d) <= eps) for x in (v0, vf))
        if their_line:
            assert our_line and ruckig_collinear
            agree += 1
            scale = (np.abs(p0) + np.abs(pf) + vmax * out.duration).max()
            np.testing.assert_allclose(traj(t), theirs, rtol=0, atol=1e-12 * scale)
    assert agree >= 20


def test_sync_none_is_ruckigs_own_motion():
    """Without synchronisation each axis' motion is Ruckig's, sample for sample, including the constant-velocity
    motion at vf after an axis' own minimum time."""
    rng = np.random.default_rng(189)
    for _ in range(40):
        n = 3
        p0, pf = rng.normal(0, 2, n), rng.normal(0, 2, n)
        vmax, amax, jmax = (rng.uniform(0.5, 4, n) for _ in range(3))
        v0, vf = rng.uniform(-1, 1, n) * vmax, rng.uniform(-1, 1, n) * vmax
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, sync="none")
        otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        inp.synchronization = ruckig.Synchronization.No
        assert otg.calculate(inp, out) == ruckig.Result.Working
        t = np.linspace(0, out.duration, 50)
        theirs = np.array([out.at_time(x)[:2] for x in t])  # (50, 2, n): p and v
        p, v, _ = traj.evaluate(t)
        scale = (np.abs(p0) + np.abs(pf) + vmax * out.duration).max()
        np.testing.assert_allclose(p, theirs[:, 0], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(v, theirs[:, 1], rtol=0, atol=1e-12 * vmax.max())
