"""TimeOptimal as a motion in time (armtraj.timing.result): the trajectory interface, and its exact PPoly.

References: the motion's own evaluate (s(t) then q(s), Pham & Pham eq. 1) on seeded random problems.
"""

import json
import numpy as np
import pytest

import armtraj
from armtraj.interfaces import GeometricPath, TrajectoryLike
from armtraj.timing import TimeOptimal, joint_path, straight_path, time_optimal, toppra_reference


def random_path(rng, n, kind):
    m = int(rng.integers(3, 7))
    s = np.cumsum(np.concatenate([[0.0], rng.uniform(0.3, 1.0, m - 1)]))
    pts = rng.uniform(-1.0, 1.0, (m, n))
    if kind == "spline":
        return armtraj.spline_through(s, pts, v0=(pts[1] - pts[0]) / (s[1] - s[0]),
                                      vf=(pts[-1] - pts[-2]) / (s[-1] - s[-2]))
    return armtraj.lspb_via(s, pts, amax=2.0 * armtraj.min_amax(s, pts) + 1e-3)


def assert_equal_motion(pp, timed, rng, k=2001):
    t = np.sort(np.concatenate([rng.uniform(0.0, timed.tf, k), timed.times[1:-1]]))
    q, qd, qdd = timed.evaluate(t)
    for order, want in enumerate((q, qd, qdd)):
        got = pp.derivative(order)(t) if order else pp(t)
        scale = max(np.abs(want).max(), 1e-300)
        assert np.abs(got - want).max() <= 1e-9 * scale, order


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("kind", ["spline", "lspb_via"])
def test_to_ppoly_is_exact_on_piecewise_polynomial_paths(seed, kind):
    rng = np.random.default_rng(seed)
    path = random_path(rng, int(rng.integers(2, 7)), kind)
    timed = time_optimal(path, rng.uniform(0.5, 2.0), rng.uniform(0.5, 3.0), n_grid=int(rng.integers(20, 200)))
    pp = timed.to_ppoly()
    assert pp.exact and pp.fit_error == 0.0
    assert pp.c.shape[0] - 1 == 2 * path.degree  # q(s(t)), s quadratic in t
    assert np.all(np.isin(timed.times, pp.x))
    assert pp.x[0] == 0.0 and pp.x[-1] == timed.tf
    assert_equal_motion(pp, timed, rng)


@pytest.mark.parametrize("seed", range(3))
def test_to_ppoly_breaks_where_s_crosses_a_knot_inside_a_grid_interval(seed):
    # toppra's uniform grid does not hold the path's knots: s(t) crosses them inside grid intervals
    rng = np.random.default_rng(20 + seed)
    path = random_path(rng, 3, "spline")
    timed = toppra_reference(path, 1.0, 2.0, n_grid=37)
    knots = path.breakpoints[1:-1]
    inside = ~np.isin(knots, timed.grid)
    assert inside.any()
    pp = timed.to_ppoly()
    assert pp.exact and pp.x.size == timed.times.size + int(inside.sum())
    np.testing.assert_allclose(timed.s(pp.x[1:-1])[0][~np.isin(pp.x[1:-1], timed.times)], knots[inside], rtol=1e-12)
    assert_equal_motion(pp, timed, rng)


def test_a_path_through_ik_gets_a_fit_that_states_its_error():
    arm = armtraj.articulated()
    timed = time_optimal(joint_path(arm, straight_path([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5])), 0.5, 0.5, n_grid=50)
    pp = timed.to_ppoly(rtol=1e-8)
    assert not pp.exact
    t = np.linspace(0.0, timed.tf, 5001)
    q = timed(t)
    assert np.abs(pp(t) - q).max() <= 1e-7 * np.abs(q).max()  # the fit is checked between its nodes too
    assert pp.fit_error <= 1e-8 * np.abs(q).max()


def test_time_optimal_is_a_trajectory_with_the_interface():
    rng = np.random.default_rng(7)
    path = random_path(rng, 3, "spline")
    timed = time_optimal(path, 1.0, 2.0, n_grid=100)
    assert isinstance(timed, TrajectoryLike) and timed.duration == timed.tf and timed.t0 == 0.0
    samples = timed.at_rate(500)
    assert samples.t[0] == 0.0 and samples.t[-1] == timed.tf and np.all(np.diff(samples.t) <= 1 / 500 + 1e-15)
    q, qd, qdd = timed.evaluate(samples.t)
    assert np.array_equal(samples.q, q) and np.array_equal(samples.qd, qd) and np.array_equal(samples.qdd, qdd)
    text = repr(timed)
    assert text.startswith("TimeOptimal(n_axes=3, duration=") and len(text) < 120 and "array" not in text
    # time_at inverts s(t)
    t = rng.uniform(0.0, timed.tf, 200)
    np.testing.assert_allclose(timed.time_at(timed.s(t)[0]), t, rtol=1e-9, atol=1e-12 * timed.tf)
    assert isinstance(timed, TimeOptimal)


def test_plot_draws_every_axis_in_each_panel():
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    timed = time_optimal(straight_path([0.0, 0.0], [1.0, 2.0]), 1.0, 1.0, n_grid=20)
    fig = timed.plot(names=["shoulder_pan_joint", "elbow_joint"], unit="rad")
    panels = [ax for ax in fig.axes if ax.lines]
    assert len(panels) == 3 and all(len(ax.lines) >= 2 for ax in panels)
    top = panels[0].lines[1].get_ydata()
    assert top[-1] == pytest.approx(2.0, rel=1e-9)
    plt.close(fig)


def test_active_limits_names_the_first_of_tied_limits():
    # two joints moving alike under equal limits: their ratios tie everywhere, and the first joint is named
    rng = np.random.default_rng(5)
    p0, pf = rng.uniform(-1.0, 1.0), rng.uniform(1.5, 2.0)
    timed = time_optimal(straight_path([p0, p0], [pf, pf]), vmax=0.7, amax=1.3, n_grid=64)
    labels = {label for _, _, label in timed.active_limits()}
    assert labels <= {"velocity q1", "acceleration q1", "none"} and {"velocity q1", "acceleration q1"} <= labels


class _LeftAtKnots(GeometricPath):
    """A cubic spline path, its knots named, that reads the piece *left* of a knot at the knot itself (scipy reads
    the right one)."""

    def __init__(self, spl):
        self.spl = spl

    t0 = property(lambda self: float(self.spl.x[0]))
    tf = property(lambda self: float(self.spl.x[-1]))
    n_axes = property(lambda self: int(self.spl.c.shape[2]))
    breakpoints = property(lambda self: self.spl.x)

    def evaluate(self, s):
        s = np.asarray(s, dtype=float)
        r = np.where(np.isin(s, self.spl.x[1:-1]), np.nextafter(s, -np.inf), s)
        return self.spl(r), self.spl(r, 1), self.spl(r, 2)


@pytest.mark.parametrize("seed", range(3))
def test_evaluate_at_a_knot_time_reads_the_interval_and_the_piece_to_its_right(seed):
    from scipy.interpolate import CubicSpline

    rng = np.random.default_rng(seed)
    s = np.cumsum(np.concatenate([[0.0], rng.uniform(0.3, 1.0, 4)]))
    spl = CubicSpline(s, rng.uniform(-1.0, 1.0, (5, 3)), bc_type="natural")
    vmax, amax = rng.uniform(0.5, 2.0, 3), rng.uniform(1.0, 4.0, 3)
    for path in (spl, _LeftAtKnots(spl)):  # whichever side the path itself takes at its knots
        timed = time_optimal(path, vmax, amax, n_grid=40)
        i = np.flatnonzero(np.isin(timed.grid, s[1:-1]))
        assert i.size == s.size - 2  # every knot a grid point
        t = timed.times[i]
        _, qd, qdd = timed.evaluate(t)
        b = timed.grid[i]
        right = spl(b, 1) * timed.u[i][:, None] + spl(b, 2) * timed.x[i][:, None]  # Pham & Pham eq. 1, right side
        np.testing.assert_allclose(qdd, right, rtol=1e-9, atol=1e-9 * float(amax.max()))
        np.testing.assert_allclose(qd, spl(b, 1) * np.sqrt(timed.x[i])[:, None], rtol=1e-9,
                                   atol=1e-9 * float(vmax.max()))
        # one float before: the interval to the left, on the left piece
        _, _, before = timed.evaluate(np.nextafter(t, -np.inf))
        left = spl(np.nextafter(b, -np.inf), 1) * timed.u[i - 1][:, None] + spl(np.nextafter(b, -np.inf), 2) * \
            timed.x[i][:, None]
        np.testing.assert_allclose(before, left, rtol=1e-6, atol=1e-9 * float(amax.max()))
        assert max((np.abs(qdd) / amax).max(), (np.abs(before) / amax).max()) <= 1 + 1e-9


@pytest.mark.parametrize("n_grid", [60, 121, 200])
def test_the_end_state_is_exact(n_grid):
    # make fuzz (seed 0): a circular blend at the 1e-3 scale that stalled at n_grid 121 (tf = 3.3e8 s, fixed in
    # solve._rest_to_rest); its last interval's duration read from absolute times (resolved to 6e-8 s there) left
    # s'(tf) = u * 6e-8, a joint velocity of 2e-8 vmax at tf. At tf the end state itself: at rest, at the path's end
    # (the last interval's law, sd_i + u tau, is zero only to rounding on any motion).
    from pathlib import Path

    from armtraj.blend import blend_through

    p = json.loads((Path(__file__).parent / "data" / "blend_long_motion.json").read_text())
    path = blend_through(np.asarray(p["points"]), p["max_deviation"], kind=p["kind"])
    timed = time_optimal(path, np.asarray(p["vmax"]), np.asarray(p["amax"]), n_grid=n_grid)
    q, qd, _ = timed.evaluate(np.array([timed.tf]))
    assert np.all(qd == 0.0)
    assert np.array_equal(q[0], path.evaluate(np.array([path.tf]))[0][0])
    s, sd, _ = timed.s(timed.tf)
    assert s == timed.grid[-1] and sd == 0.0


@pytest.mark.parametrize("seed", range(4))
def test_the_end_state_is_the_requested_end_speed(seed):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(4, 3))
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 4), pts)
    sdf = float(rng.uniform(0.005, 0.02))  # within what the limits can reach at the end
    timed = time_optimal(path, 2.0, 5.0, n_grid=80, sdf=sdf)
    s, sd, _ = timed.s(timed.tf)
    assert s == path.tf and sd == pytest.approx(sdf, rel=1e-12)
