"""The S-curve tests' shared checks: every motion checked whole (armtraj.limits.check_motion, and the exact peaks of
every cubic piece here), durations against Ruckig. Imported by name by tests/lib/test_scurve*.py (tests/lib and
tests/fuzz are on pytest's pythonpath, pyproject.toml); the random problems come from tests/fuzz/draws.py."""

from __future__ import annotations

import numpy as np
import pytest

import draws  # tests/fuzz/draws.py, the one home of the random problems (on pytest's pythonpath)
from armtraj.limits import check_motion
from armtraj.scurve import ruckig_duration as library_ruckig_duration
from armtraj.scurve import scurve

#: Durations equal to Ruckig's within this (relative).
RTOL = 1e-9


def ruckig_duration(p0, pf, vmax, amax, jmax, v0=None, vf=None, sync=None):
    """Ruckig's duration, called directly (not through armtraj.scurve.ruckig_duration)."""
    import ruckig

    n = len(p0)
    otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
    inp.current_position, inp.target_position = list(map(float, p0)), list(map(float, pf))
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (list(map(float, np.broadcast_to(x, n))) for x in (vmax, amax, jmax))
    if v0 is not None:
        inp.current_velocity = list(map(float, v0))
    if vf is not None:
        inp.target_velocity = list(map(float, vf))
    if sync is not None:
        inp.synchronization = sync
    assert otg.calculate(inp, out) == ruckig.Result.Working
    return out.duration


def piece_extrema(traj):
    """Per axis: max |v|, |a|, |j| over every piece, exact (closed form from the local coefficients)."""
    breaks = traj.breakpoints
    peaks = np.zeros((3, traj.n_axes))
    for k, seg in enumerate(traj.segments):
        c = np.zeros((traj.n_axes, 4))
        c[:, 4 - seg.local.shape[1]:] = seg.local  # c3 tau^3 + c2 tau^2 + c1 tau + c0
        T = breaks[k + 1] - breaks[k]
        c3, c2, c1 = c[:, 0], c[:, 1], c[:, 2]
        taus = [np.zeros_like(c3), np.full_like(c3, T)]
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = np.where(c3 != 0, -c2 / (3 * c3), 0.0)
        taus.append(np.clip(vertex, 0, T))
        v = np.max([np.abs(3 * c3 * t**2 + 2 * c2 * t + c1) for t in taus], axis=0)
        a = np.max([np.abs(6 * c3 * t + 2 * c2) for t in taus[:2]], axis=0)
        peaks = np.maximum(peaks, [v, a, np.abs(6 * c3)])
    return peaks


def check_profile(traj, p0, pf, vmax, amax, jmax, v0=0.0, vf=0.0):
    """The motion itself, exactly (armtraj.limits.check_motion: closed-form peaks of every cubic piece): start and
    end state within Ruckig's tolerances (p, v 1e-8, a 1e-10 of their scale), continuity of p, v, a at every joint,
    |v|, |a|, |jerk| within 1e-12 of their limits; and the exact peaks here agree with the library's."""
    check = check_motion(traj, start=(p0, v0, 0.0), target=(pf, vf, 0.0), vmax=vmax, amax=amax, jmax=jmax,
                         state_rtol=1e-8, limit_rtol=1e-12)
    assert check.ok, str(check)
    assert check.end_error[2] <= 1e-10 * check.scale[2], (check.end_error, check.scale)
    n = traj.n_axes
    np.testing.assert_allclose(piece_extrema(traj), check.peaks, rtol=1e-12,
                               atol=1e-15 * np.broadcast_to(np.asarray(vmax, float), n).max())


def compare_moving(seed, n, count, rtol=RTOL):
    """Durations equal to Ruckig's, every profile checked; returns how many problems needed a held-off axis."""
    rng = np.random.default_rng(seed)
    slowed = 0
    for _ in range(count):
        p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, n, moving=True)
        expected = ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)  # every case covered: no ValueError
        assert traj.tf == pytest.approx(expected, rel=rtol)
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        slowed += any(t < traj.tf * (1 - 1e-9) for t in traj.info["axis_min_durations"])
    return slowed


def check_seven_phases(traj, jmax):
    """Every axis: seven phases with jerk j, 0, -j, 0, -j, 0, j (|j| <= jmax), durations >= 0 summing to the
    duration, and the trajectory's own jerk on every piece equal to the jerk of the phase it lies in."""
    n = traj.n_axes
    jmax = np.broadcast_to(np.asarray(jmax, float), n)
    T = traj.tf - traj.t0
    info = traj.info
    per_axis = info["phase_durations"] if info["synchronization"] == "time" else [info["phase_durations"]] * n
    breaks = traj.breakpoints
    mids = 0.5 * (breaks[1:] + breaks[:-1]) - traj.t0
    jerk = np.array([6 * seg.local[:, 0] if seg.local.shape[1] == 4 else np.zeros(n) for seg in traj.segments])
    for i in range(n):
        durations, j = np.asarray(per_axis[i], float), info["axis_jerk"][i]
        assert durations.shape == (7,) and np.all(durations >= 0)
        assert durations.sum() == pytest.approx(T, rel=1e-12)
        assert abs(j) <= jmax[i] * (1 + 1e-12)
        order = j * np.array([1, 0, -1, 0, -1, 0, 1])
        ends = np.cumsum(durations)
        phase = np.minimum(np.searchsorted(ends, mids, side="right"), 6)
        np.testing.assert_allclose(jerk[:, i], order[phase], rtol=1e-9, atol=1e-9 * jmax[i])


def check_accelerated(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af):
    check = check_motion(traj, start=(p0, v0, a0), target=(pf, vf, af), vmax=vmax, amax=amax, jmax=jmax,
                         state_rtol=1e-8, limit_rtol=1e-12)
    assert check.ok, str(check)
    assert check.end_error[2] <= 1e-10 * check.scale[2], (check.end_error, check.scale)


def check_braked(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af):
    """A motion from a start outside the limits: start and end states and continuity (check_motion without limits),
    the jerk limit everywhere, and velocity and acceleration limits from the first breakpoint after each axis'
    brake where the motion is inside them (exact piece extrema)."""
    check = check_motion(traj, start=(p0, v0, a0), target=(pf, vf, af), jmax=jmax, state_rtol=1.0)
    assert check.ok, str(check)  # the jerk limit
    n = traj.n_axes
    vmax, amax = (np.broadcast_to(np.asarray(x, float), n) for x in (vmax, amax))
    # states and joints relative to the scales with the limits in them (check_motion's, had it been given them)
    scale = np.maximum(check.scale[:3], [0.0, vmax.max(), amax.max()])
    for err in (check.start_error, check.end_error, check.jumps):
        assert np.all(err <= [1e-8, 1e-8, 1e-10] * scale), (err, scale)
    b = traj.breakpoints
    C = np.array([seg.local for seg in traj.segments])
    w = np.diff(b)[:, None]
    c3, c2, c1 = C[..., 0], C[..., 1], C[..., 2]
    ve, ae = c1 + w * (2 * c2 + 3 * w * c3), 2 * c2 + 6 * w * c3
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = np.where(c3 != 0, -c2 / (3 * c3), 0.0)
    vx = np.where((tv > 0) & (tv < w), c1 + tv * (2 * c2 + 3 * tv * c3), 0.0)
    vpk = np.maximum.reduce([np.abs(c1), np.abs(ve), np.abs(vx)])
    apk = np.maximum(np.abs(2 * c2), np.abs(ae))
    starts = b[:-1, None] - traj.t0
    brake = np.asarray(traj.info["brake_durations"])[None, :]
    inside = (np.abs(c1) <= vmax * (1 + 1e-12)) & (np.abs(2 * c2) <= amax * (1 + 1e-12)) & (starts >= brake - 1e-12)
    assert inside.any(axis=0).all()
    first = inside.argmax(axis=0)
    after = np.arange(len(C))[:, None] >= first[None, :]
    assert np.all(vpk[after] <= np.broadcast_to(vmax, vpk.shape)[after] * (1 + 1e-12))
    assert np.all(apk[after] <= np.broadcast_to(amax, apk.shape)[after] * (1 + 1e-12))


def ruckig_or_none(*args, **kwargs):
    try:
        return library_ruckig_duration(*args, **kwargs)
    except ValueError:  # Ruckig's own step 1 fails on a few of the 1e6-limit problems
        return None
