"""armtraj.limits.peaks: exact extrema of polynomial pieces, profile peaks, position ranges."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj.limits import profile_peaks


@pytest.mark.parametrize("seed", range(5))
def test_profile_peaks_match_the_closed_forms(seed):
    rng = np.random.default_rng(seed)
    p0, pf = rng.uniform(-2, 2, size=(2, 3))
    T = float(rng.uniform(1, 10))
    d = np.abs(pf - p0)
    cub = profile_peaks(armtraj.cubic(p0, pf, T))
    # Spong eq. 5.4, rest to rest: v peak 3d/(2T) at T/2, |a| = 6d/T^2 at the ends, |j| = 12 d / T^3
    np.testing.assert_allclose(cub.velocity, 1.5 * d / T, rtol=1e-12)  # exact: at T/2, between samples
    np.testing.assert_allclose(cub.acceleration, 6 * d / T**2, rtol=1e-12)
    np.testing.assert_allclose(cub.jerk, 12 * d / T**3, rtol=1e-12)
    np.testing.assert_allclose(cub.acceleration_jump, 6 * d / T**2, rtol=1e-12)
    quin = profile_peaks(armtraj.quintic(p0, pf, T))
    # 10 s^3 - 15 s^4 + 6 s^5: v peak 15d/(8T), |a| peak 10 d / (sqrt(3) T^2), |j| peak 60 d / T^3
    np.testing.assert_allclose(quin.velocity, 15 * d / (8 * T), rtol=1e-12)
    np.testing.assert_allclose(quin.acceleration, 10 * d / (np.sqrt(3) * T**2), rtol=1e-12)
    np.testing.assert_allclose(quin.jerk, 60 * d / T**3, rtol=1e-12)
    assert np.all(quin.jerk_bounded) and np.all(quin.acceleration_jump == 0)


def test_profile_peaks_of_lspb_jump_at_every_blend_joint():
    lspb = armtraj.lspb([0.0, 1.0], [1.0, 3.0], tf=4.0, vmax=[0.4, 0.8])
    pk = profile_peaks(lspb)
    accel = np.abs(lspb.info["velocity"]) / lspb.info["blend_time"]
    np.testing.assert_allclose(pk.acceleration, accel, rtol=1e-12)
    np.testing.assert_allclose(pk.acceleration_jump, accel, rtol=1e-12)
    np.testing.assert_allclose(pk.velocity, np.abs(lspb.info["velocity"]), rtol=1e-12)
    np.testing.assert_array_equal(pk.jerk, 0.0)
    assert pk.duration == 4.0 and pk.method == "lspb"
    assert "largest acceleration jump" in str(pk)


@pytest.mark.parametrize(
    "args, kwargs, match",
    [
        (("not a trajectory",), {}, "must be an armtraj Trajectory"),
        ((None,), {}, "must be an armtraj Trajectory"),
        (("cubic",), dict(jump_tol=float("nan")), "jump_tol must be finite"),
        (("cubic",), dict(jump_tol=-1.0), "jump_tol must be >= 0"),
        (("cubic",), dict(jump_tol=np.inf), "jump_tol must be finite"),
    ],
)
def test_profile_peaks_rejects_bad_input(args, kwargs, match):
    args = tuple(armtraj.cubic([0.0], [1.0], 1.0) if a == "cubic" else a for a in args)
    with pytest.raises(ValueError, match=match):
        profile_peaks(*args, **kwargs)


def _dense_peaks(traj, per_segment=20001):
    """Peaks of |v|, |a|, |j| from a very dense sampling of every segment (a lower bound of the exact ones)."""
    out = np.zeros((3, traj.n_axes))
    for seg in traj.segments:
        tau = np.linspace(0.0, seg.t_end - seg.t_start, per_segment)
        for k in range(3):
            vals = np.array([np.polyval(np.polyder(c, k + 1), tau) for c in seg.local])
            out[k] = np.maximum(out[k], np.abs(vals).max(axis=1))
    return out


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_points=st.integers(3, 7), scale=st.sampled_from([1e-3, 1.0, 1e3]),
       stretch=st.sampled_from([1e-2, 1.0, 1e2]))
def test_profile_peaks_are_exact_between_samples(seed, n_points, scale, stretch):
    # splines (cubic pieces), quintic via polynomials and LSPB: the closed-form peaks are at least the densely
    # sampled ones and exceed them by no more than the sampling can miss; they scale as space / time^k
    rng = np.random.default_rng(seed)
    pts = rng.normal(0.0, 1.0, size=(n_points, 2)) * scale
    times = np.cumsum(rng.uniform(0.5, 2.0, size=n_points)) * stretch
    for traj in (armtraj.spline_through(times, pts), armtraj.polynomial_through(times, pts),
                 armtraj.quintic(pts[0], pts[1], float(times[1] - times[0]))):
        pk = profile_peaks(traj)
        exact = np.array([pk.velocity, pk.acceleration, pk.jerk])
        dense = _dense_peaks(traj)
        assert np.all(exact >= dense * (1 - 1e-12))
        # a sampling step h misses at most |f''| h^2 / 8 at a smooth interior peak: tiny at 20001 samples
        assert np.all(exact <= dense * (1 + 1e-6) + 1e-300)


def test_profile_peaks_scale_with_space_and_time():
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(5, 3))
    times = np.cumsum(rng.uniform(0.5, 2.0, size=5))
    base = profile_peaks(armtraj.spline_through(times, pts))
    for space, time in ((1e-6, 1.0), (1e6, 1.0), (1.0, 1e-4), (1e3, 1e3)):
        other = profile_peaks(armtraj.spline_through(times * time, pts * space))
        np.testing.assert_allclose(other.velocity, base.velocity * space / time, rtol=1e-9)
        np.testing.assert_allclose(other.acceleration, base.acceleration * space / time**2, rtol=1e-9)
        np.testing.assert_allclose(other.jerk, base.jerk * space / time**3, rtol=1e-9)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), space=st.sampled_from([1e-6, 1.0, 1e6]))
def test_position_range_is_exact_and_unit_free(seed, space):
    check_motion = armtraj.check_motion

    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(6, 2)) * space
    times = np.cumsum(rng.uniform(0.5, 2.0, size=6))
    traj = armtraj.spline_through(times, pts)
    dense = traj(np.linspace(traj.t0, traj.tf, 200001))
    lo, hi = dense.min(axis=0), dense.max(axis=0)
    report = armtraj.check_limits(traj, q_min=lo.min() - space, q_max=hi.max() + space)
    for p in report.positions:
        assert p.lowest <= lo[p.axis] + 1e-12 * abs(lo[p.axis])
        assert p.highest >= hi[p.axis] - 1e-12 * abs(hi[p.axis])
        # and no further than the sampling can miss
        assert p.highest - hi[p.axis] <= 1e-6 * space and lo[p.axis] - p.lowest <= 1e-6 * space
    # a bound just inside the exact extreme fails, one just outside passes
    top = max(p.highest for p in report.positions)
    assert not check_motion(traj, q_max=top * (1 - 1e-9) if top > 0 else top - 1e-9 * space, continuity=2).ok
    assert check_motion(traj, q_max=top + 1e-9 * space, continuity=2).ok


# --- the exact extrema of polynomial rows, directly ---


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), degree=st.integers(0, 7), scale=st.sampled_from([1e-6, 1.0, 1e6]))
def test_critical_points_hold_the_maximum_of_every_row(seed, degree, scale):
    # the largest |q| over the candidates is never below numpy's polynomial maximum over a dense grid of the
    # interval, and never above it by more than the grid can miss; leading zeros (a lower degree) included
    from armtraj.limits.peaks import critical_points, horner

    rng = np.random.default_rng(seed)
    M = 8
    coef = rng.normal(size=(M, degree + 1)) * scale
    coef[: M // 4, : min(2, degree)] = 0.0  # some rows of lower degree
    widths = rng.uniform(0.1, 3.0, M)
    tau = critical_points(coef, widths)
    assert tau.shape[0] == M and np.all(tau >= 0.0) and np.all(tau <= widths[:, None])
    exact = np.abs(horner(coef, tau)).max(axis=1)
    grid = np.linspace(0.0, 1.0, 20001)[None, :] * widths[:, None]
    dense = np.abs(np.array([np.polyval(c, g) for c, g in zip(coef, grid)])).max(axis=1)
    assert np.all(exact >= dense * (1 - 1e-12))
    assert np.all(exact <= dense * (1 + 1e-6) + 1e-300)


def test_horner_equals_numpy_polyval_row_by_row():
    from armtraj.limits.peaks import horner

    rng = np.random.default_rng(3)
    coef, tau = rng.normal(size=(5, 6)), rng.uniform(-2.0, 2.0, size=(5, 4))
    expected = np.array([np.polyval(c, x) for c, x in zip(coef, tau)])
    np.testing.assert_allclose(horner(coef, tau), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


@pytest.mark.parametrize("seed", range(3))
def test_abs_peaks_are_the_signed_samples_of_largest_magnitude(seed):
    from armtraj.limits import abs_peaks

    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.01, 0.1, 200))
    values = rng.normal(size=(200, 3)) * [1e-3, 1.0, 1e3]
    peaks = abs_peaks(t, values)
    assert len(peaks) == 3
    for k, pk in enumerate(peaks):
        i = int(np.argmax(np.abs(values[:, k])))
        assert (pk.index, pk.t, pk.value) == (i, t[i], values[i, k])
    with pytest.raises(ValueError, match="N >= 2"):
        abs_peaks([0.0], [[1.0]])
    with pytest.raises(ValueError, match=r"t must have shape \(3,\)"):
        abs_peaks([0.0, 1.0], [[1.0], [2.0], [3.0]])
