"""armtraj.timing.passes: the forward pass's two-interval look-ahead, tested directly on seeded random rows.

Property: where the greedy choice is not optimal, ``_lookahead`` returns the ``x_{i+1}`` that minimises the two
intervals' time ``Delta_i / (sqrt(x_i) + sqrt(v)) + Delta_{i+1} / (sqrt(v) + sqrt(z(v)))`` over the speeds interval
``i`` allows, ``z(v)`` the greedy next choice, as a brute-force search over the same range finds it (within the
accuracy of its few root-finding steps, and never slower than the greedy choice): with unequal
interval lengths (beside a knot of the automatic grid) and where the greedy choice leaves a stop at ``i + 2``.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from armtraj.timing import passes
from armtraj.timing.passes import _lookahead, _reach


def two_interval_time(xi, v, lines, hi2, lo2, d0, d1):
    z = _reach(lines, hi2, lo2, v)[0]
    return d0 / (np.sqrt(xi) + np.sqrt(v)) + d1 / (np.sqrt(v) + np.sqrt(z))


def problem(rng, stop):
    """``(xi, y, low, lines, hi2, lo2, d0, d1, owner)``: the greedy ``y`` interval ``i`` allows from ``xi``, its lower
    bound ``low``, and interval ``i + 1``'s rows: one falling with ``v`` (it binds at ``y``), one rising."""
    xi, y = float(rng.uniform(0.5, 2.0)), float(rng.uniform(0.5, 2.0))  # floats, as the pass reads them
    d0, d1 = (float(d) for d in 10.0 ** rng.uniform(-1, 1, 2))  # unequal lengths
    a = float(rng.uniform(0.2, 0.9)) * xi / (2 * d0)  # interval i's strongest braking: low = xi - 2 d0 a
    low = max(xi - 2 * d0 * a, 0.05 * y)
    fall = float(rng.uniform(1.5, 6.0))  # z <= c - fall v: zero at v = y where a stop is drawn
    c = fall * y if stop else fall * y + float(rng.uniform(0.05, 0.5)) * y
    lines = [(c, -fall), (float(rng.uniform(0.0, 0.2)) * y, float(rng.uniform(0.5, 2.0)))]
    hi2, lo2 = 3.0 * y, 0.0
    # interval i's one lower row x_{i+1} >= (1 - 2 d0 beta) x_i - 2 d0 a, beta = 0 (and a velocity row's slope beside
    # it, as forward_pass computes the slopes: the look-ahead reads the lower rows' only)
    rows = SimpleNamespace(alpha_lo=np.array([[a]]), beta=np.array([[0.0]]))
    owner = (passes._LowerRows(rows, np.array([[1.0 - 2 * d0 * 0.0, -3.0]]), np.array([[d0]])), 0)
    return xi, y, low, lines, hi2, lo2, d0, d1, owner


@pytest.mark.parametrize("stop", [False, True])
@pytest.mark.parametrize("seed", range(8))
def test_the_look_ahead_minimises_the_two_intervals_time_with_their_own_lengths(seed, stop):
    rng = np.random.default_rng(seed)
    xi, y, low, lines, hi2, lo2, d0, d1, owner = problem(rng, stop)
    z = _reach(lines, hi2, lo2, y)[0]
    lo_l = [0.0, low, 0.0]
    v, w = _lookahead(0, xi, y, z, owner, (d0, d1), lo_l, (lines, hi2, lo2))
    assert low * (1 - 1e-12) <= v <= y * (1 + 1e-12)
    assert w == pytest.approx(_reach(lines, hi2, lo2, v)[0], rel=1e-12, abs=1e-15)
    vs = np.linspace(low, y, 4001)
    times = np.array([two_interval_time(xi, s, lines, hi2, lo2, d0, d1) for s in vs])
    best = times.min()
    got = two_interval_time(xi, v, lines, hi2, lo2, d0, d1)
    # LOOKAHEAD_STEPS root-finding steps: near the best, and never slower than the greedy choice
    assert got <= best * (1 + 1e-3) and got <= two_interval_time(xi, y, lines, hi2, lo2, d0, d1), (got, best)
    if stop:  # the greedy choice leaves z = 0: a smaller v is always faster
        assert v < y and w > 0


def test_lengths_change_the_choice():
    # the same rows with the lengths swapped: a long interval i weighs its own time more, so it keeps more speed
    rng = np.random.default_rng(3)
    xi, y, low, lines, hi2, lo2, _, _, owner = problem(rng, False)
    z = _reach(lines, hi2, lo2, y)[0]
    lo_l = [0.0, low, 0.0]
    v_long, _ = _lookahead(0, xi, y, z, owner, (10.0, 0.1), lo_l, (lines, hi2, lo2))
    v_short, _ = _lookahead(0, xi, y, z, owner, (0.1, 10.0), lo_l, (lines, hi2, lo2))
    assert v_long > v_short


def _envelopes(R, k, z):
    """The smallest upper bound ``alpha - beta x`` and the largest lower bound ``-alpha_lo - beta x`` of interval
    ``k``'s rows at ``x = z``."""
    up = (R.alpha[k][None, :] - R.beta[k][None, :] * z[:, None]).min(axis=1)
    lo = (-R.alpha_lo[k][None, :] - R.beta[k][None, :] * z[:, None]).max(axis=1)
    return up, lo


@pytest.mark.parametrize("seed", range(6))
def test_binding_rows_keep_both_envelopes_on_every_intervals_range(seed, monkeypatch):
    # seeded random offset rows (upper and lower bounds differ), some that cannot bind, some rows with no bound
    from armtraj.timing.passes import binding_rows
    from armtraj.timing.rows import IntervalRows, offset_rows

    rng = np.random.default_rng(seed)
    m, R_ = 40, 60
    a = rng.normal(size=(m, R_)) * 10.0 ** rng.uniform(-2, 1, (m, R_))
    b, c = rng.normal(size=(m, R_)), rng.uniform(-0.5, 0.5, (m, R_))
    e = rng.uniform(0.6, 3.0, (m, R_))
    alpha, alpha_lo, beta, _ = offset_rows(a, b, c, e)
    alpha[:, :3] = np.inf  # padding
    beta[:, :3] = 0.0
    cap = 10.0 ** rng.uniform(-2, 1, m)
    rows = IntervalRows(np.arange(m), alpha, beta, np.full((m, 1), 0.5), np.full((m, 1), np.inf), cap, alpha_lo)
    assert binding_rows(rows) == [rows]  # few rows: all of them
    monkeypatch.setattr(passes, "BINDING_MIN", 0)
    groups = binding_rows(rows)
    assert sorted(np.concatenate([g.idx for g in groups]).tolist()) == list(range(m))  # every interval once
    assert sum(g.alpha.size for g in groups) < alpha.size / 2  # most rows go
    for g in groups:
        for pos, k in enumerate(g.idx.tolist()):
            z = np.linspace(0.0, cap[k], 2001)
            for got, want in zip(_envelopes(g, pos, z), _envelopes(rows, k, z)):
                np.testing.assert_array_equal(got, want)
            assert g.cap[pos] == cap[k] and g.fv[pos].tolist() == rows.fv[k].tolist()


@pytest.mark.parametrize("name, n_grid", [("ur5", 100), ("panda", 300)])
def test_the_passes_on_the_binding_rows_are_the_passes_on_all_rows(name, n_grid, monkeypatch):
    # a torque-limited problem (rows with offsets, many of them never binding): the same controllable sets and
    # the same path speeds from the rows that can bind as from all of them
    from pathlib import Path

    import armtraj
    from armtraj.timing import problem
    from armtraj.timing.dynamic import check_dynamic
    from armtraj.timing.passes import backward_pass, binding_rows, forward_pass

    urdf = Path(__file__).parent.parent / "data" / "urdf"
    robot = {"ur5": lambda: armtraj.from_urdf(urdf / "ur5_robot.urdf", tip="tool0"),
             "panda": lambda: armtraj.from_urdf(urdf / "panda.urdf", tip="panda_link8")}[name]()
    rng = np.random.default_rng(7)
    pts = rng.uniform(-0.5, 0.5, (4, robot.n)) + np.linspace(-0.3, 0.3, robot.n)
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 4), pts)
    g = np.abs(robot.gravity(path.evaluate(np.linspace(0.0, 1.0, 501))[0])).max(axis=0)
    dyn = check_dynamic(robot, np.maximum(0.5 * robot.limits.effort, 1.3 * g), None, robot.n)
    P = problem.build_problem(path, np.linspace(0.0, 1.0, n_grid), robot.limits.vmax, np.full(robot.n, 30.0),
                              dyn=dyn)
    (G,) = P.groups
    G.rows = problem.group_rows(G, P)
    monkeypatch.setattr(passes, "BINDING_MIN", 0)  # pruned at any size
    kept = binding_rows(G.rows)
    assert sum(g.alpha.size for g in kept) < G.rows.alpha.size / 2
    for floors in (None, {n_grid // 2: 0.5}):  # both branches of the backward pass: lo' = 0, and lo' > 0
        lo, hi, cap = backward_pass([G.rows], P, 0.0, floors)
        lo2, hi2, cap2 = backward_pass(kept, P, 0.0, floors)
        for got, want in ((lo2, lo), (hi2, hi), (cap2, cap)):
            np.testing.assert_array_equal(got, want)
        np.testing.assert_array_equal(forward_pass(kept, lo, hi, P, 0.0), forward_pass([G.rows], lo, hi, P, 0.0))


def test_the_passes_a_block_of_intervals_at_a_time_are_the_passes_on_all_at_once(monkeypatch):
    # the lines of both passes and their pruning are computed a block of intervals at a time (small temporaries):
    # every interval's lines are its own, so the controllable sets and the speeds are the same to the bit
    import armtraj
    from armtraj.timing import problem, rows
    from armtraj.timing.passes import backward_pass, forward_pass

    rng = np.random.default_rng(3)
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 5), rng.uniform(-1, 1, (5, 4)))
    P = problem.build_problem(path, np.linspace(0.0, 1.0, 301), rng.uniform(0.5, 2, 4), rng.uniform(0.5, 3, 4))
    (G,) = P.groups
    G.rows = problem.group_rows(G, P)

    def solve(floors):
        lo, hi, cap = backward_pass([G.rows], P, 0.0, floors)
        return lo, hi, cap, forward_pass([G.rows], lo, hi, P, 0.0)

    for floors in (None, {150: 0.5}):
        whole = solve(floors)
        with monkeypatch.context() as mp:
            mp.setattr(rows, "BLOCK", 64)  # the passes block by armtraj.timing.rows.whole and blocks
            assert len(rows.blocks(300, G.rows.alpha.shape[1])) > 50
            for got, want in zip(solve(floors), whole):
                np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("n_grid", [40, 600])
def test_the_backward_pass_reads_only_what_its_case_needs(n_grid):
    # with lo' = 0 everywhere (sdf = 0, no floors) the backward pass builds only P, Q and each interval's smallest
    # Q2: the same numbers as the full lines' (a block at a time at 600 points, at once at 40)
    import armtraj
    from armtraj.timing import problem
    from armtraj.timing.passes import _backward_lines

    rng = np.random.default_rng(5)
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 5), rng.uniform(-1, 1, (5, 6)))
    P = problem.build_problem(path, np.linspace(0.0, 1.0, n_grid), rng.uniform(0.5, 2, 6), rng.uniform(0.5, 3, 6))
    (G,) = P.groups
    R = problem.group_rows(G, P)
    full, fast = _backward_lines(R, P, full=True), _backward_lines(R, P, full=False)
    np.testing.assert_array_equal(fast[0], full[0])
    np.testing.assert_array_equal(fast[1], full[1])
    np.testing.assert_array_equal(fast[3], full[3].min(axis=1))
    assert fast[2] is None and fast[4] is None
