"""timing.jerk_cusps: jerk-limited timing along paths with cusps, split there and joined (issue 21, item 2).

Seeded waypoints with full reversals: the blended path (smooth and, split at its cusps, also a
piecewise linear PPoly and a path that names only its breakpoints) timed with jmax stops at every
cusp at the cusp's waypoint, keeps every limit on dense samples and at both sides of every
breakpoint, is continuous in q, qd, qdd, and takes exactly as long as its pieces timed one by one.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pytest
from scipy.interpolate import PPoly

import armtraj
from armtraj.blend import blend_through
from armtraj.interfaces import GeometricPath
from armtraj.timing.jerk import JerkLimited, time_optimal_jerk
from armtraj.timing.jerk_cusps import JerkJoined, cusp_pieces

RTOL = 1e-9


def _reversing(rng, n: int, m: int = 6) -> np.ndarray:
    """``m`` waypoints of random steps, the fourth step reversing the third (a cusp at waypoint 3)."""
    steps = rng.normal(size=(m - 1, n))
    steps[3] = -steps[2]
    return np.vstack([np.zeros(n), np.cumsum(steps, axis=0)]) + rng.normal(size=n)


def _check(traj, vmax, amax, jmax, q0, qf):
    """Rest at both ends and at every cusp, limits on dense samples and both sides of every breakpoint,
    continuity of q, qd, qdd at every breakpoint."""
    size = max(float(np.abs(np.stack([q0, qf])).max()), 1.0)
    for t, q_end in ((0.0, q0), (traj.tf, qf)):
        q, qd, qdd = traj.evaluate(t)
        np.testing.assert_allclose(q, q_end, rtol=0, atol=RTOL * size)
    stops = np.r_[0.0, traj.info["cusps"], traj.tf]
    _, qd, qdd = traj.evaluate(stops)
    assert np.all(np.abs(qd) <= RTOL * vmax) and np.all(np.abs(qdd) <= RTOL * amax)
    bp = traj.breakpoints
    t = np.concatenate([np.linspace(0.0, traj.tf, 20001), bp, np.nextafter(bp[1:], -np.inf)])
    _, qd, qdd = traj.evaluate(t)
    ratios = [np.abs(v / lim).max() for v, lim in ((qd, vmax), (qdd, amax), (traj.jerk(t), jmax))]
    assert max(ratios) <= 1 + RTOL, ratios
    assert np.all(np.array(ratios) <= traj.peak_bounds() * (1 + RTOL)) and np.all(traj.peak_bounds() <= 1 + RTOL)
    a, b = traj.evaluate(np.nextafter(bp[1:-1], -np.inf)), traj.evaluate(bp[1:-1])
    for va, vb, scale in zip(a, b, (size, vmax, amax)):
        assert np.all(np.abs(va - vb) <= 1e-7 * scale)


@pytest.mark.parametrize("seed", [1, 2])
def test_a_smooth_blend_with_cusps_stops_at_each_and_keeps_every_limit(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 8))
    pts = _reversing(rng, n)
    path = blend_through(pts, 0.1, kind="smooth")
    assert path.cusps.size >= 1
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(1.0, 4.0, n)
    jmax = rng.uniform(5.0, 50.0, n)
    traj = armtraj.time_optimal(path, vmax, amax, jmax=jmax)
    assert isinstance(traj, JerkJoined) and traj.info["parts"] == path.cusps.size + 1
    _check(traj, vmax, amax, jmax, pts[0], pts[-1])
    # it stops at the cusp's waypoint (the reversal): exactly where the path turns back
    np.testing.assert_allclose(traj.evaluate(traj.info["cusps"])[0], path.evaluate(path.cusps)[0],
                               rtol=0, atol=RTOL * np.abs(pts).max())
    # the parts are the pieces timed one by one, run one after the other
    alone = [time_optimal_jerk(p, vmax, amax, jmax) for p in path.pieces()]
    np.testing.assert_allclose(traj.duration, sum(p.duration for p in alone), rtol=1e-12)
    u = np.linspace(0.0, alone[1].tf, 101)
    np.testing.assert_allclose(traj.evaluate(traj.offsets[1] + u)[0], alone[1].evaluate(u)[0], rtol=0,
                               atol=1e-12 * np.abs(pts).max())  # the same motion (the shift in time rounds)
    unlimited = sum(armtraj.time_optimal(p, vmax, amax).duration for p in path.pieces())
    assert traj.info["jerk_unlimited_duration"] == pytest.approx(unlimited, rel=1e-3)
    assert traj.duration >= unlimited * (1 - 1e-3)


class _Named(GeometricPath):
    """A path that names its knots but no exact pieces (read through evaluate only)."""

    def __init__(self, pp: PPoly):
        self._pp = pp

    t0 = property(lambda self: float(self._pp.x[0]))
    tf = property(lambda self: float(self._pp.x[-1]))
    n_axes = property(lambda self: int(self._pp.c.shape[2]))
    breakpoints = property(lambda self: np.asarray(self._pp.x, dtype=float))

    def evaluate(self, s: npt.ArrayLike):
        s = np.asarray(s, dtype=float)
        return self._pp(s), self._pp(s, 1), self._pp(s, 2)


def _there_and_back(rng, n):
    """A straight line out and back (a cusp at s = 1: q' reverses), as one PPoly of degree 1."""
    p0, p1 = rng.normal(size=n), rng.normal(size=n)
    c = np.stack([np.stack([p1 - p0, p0 - p1]), np.stack([p0, p1])])  # (2, 2 pieces, n)
    return PPoly(c, [0.0, 1.0, 2.0]), p0


@pytest.mark.parametrize("wrap", [False, True])
def test_a_cusp_at_a_knot_is_found_exact_or_by_its_sides(wrap):
    rng = np.random.default_rng(8)
    n = 3
    pp, p0 = _there_and_back(rng, n)
    path = _Named(pp) if wrap else pp
    pieces = [armtraj.as_path(p) for p in cusp_pieces(path)]
    assert len(pieces) == 2 and pieces[0].tf == 1.0 and pieces[1].t0 == 1.0
    vmax, amax, jmax = np.full(n, 1.0), np.full(n, 2.0), np.full(n, 20.0)
    traj = time_optimal_jerk(path, vmax, amax, jmax)
    assert isinstance(traj, JerkJoined)
    _check(traj, vmax, amax, jmax, p0, p0)
    # there and back along one line: the same S-curve twice, the straight-line optimum
    ref = armtraj.scurve(p0, pp(1.0), vmax, amax, jmax, sync="phase")
    for part in traj.parts:
        assert ref.duration * (1 - 1e-6) <= part.duration <= 1.01 * ref.duration


def test_a_path_without_cusps_gives_one_motion_on_the_path_given():
    path = armtraj.spline_through([0.0, 1.0, 2.5], [[0.0, 1.0], [1.0, -0.5], [0.2, 0.3]])
    assert cusp_pieces(path) == [path]
    traj = time_optimal_jerk(path, 1.0, 2.0, 20.0)
    assert isinstance(traj, JerkLimited) and traj.path is path


def test_units_scale_through_cusps():
    """Space scaled by c and time stretched by k (limits scaled to match): the same motion, k times longer."""
    rng = np.random.default_rng(3)
    n = 3
    pts = _reversing(rng, n)
    vmax, amax, jmax = np.full(n, 1.0), np.full(n, 2.0), np.full(n, 20.0)
    base = time_optimal_jerk(blend_through(pts, 0.1, kind="smooth"), vmax, amax, jmax)
    c, k = 2.5, 3.0
    scaled = time_optimal_jerk(blend_through(c * pts, c * 0.1, kind="smooth"), c * vmax / k, c * amax / k**2,
                               c * jmax / k**3)
    assert scaled.duration == pytest.approx(k * base.duration, rel=1e-6)
    np.testing.assert_allclose(scaled.info["cusps"], k * base.info["cusps"], rtol=1e-6)
    t = np.linspace(0.0, base.tf, 201)
    np.testing.assert_allclose(scaled(k * t * scaled.tf / (k * base.tf)), c * base(t), rtol=0,
                               atol=1e-5 * c * np.abs(pts).max())
