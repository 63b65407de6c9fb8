"""armtraj.timing.refine: constraint points where the velocity excess is large, and the tightened solve.

Properties: ``_halvings`` gives the fewest halvings of the constraint spacing that bring a predicted excess
(falling by 4 with each) to ``PRIOR_RTOL / PRIOR_MARGIN``; ``solve_and_tighten`` returns speeds inside the
controllable sets it returns, the ends at rest, ``u`` consistent with them, and a peak within the limits,
on seeded random splines and grids.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.timing.dynamic import check_dynamic
from armtraj.timing.problem import build_problem
from armtraj.timing.refine import MAX_PRIOR_STEPS, PRIOR_MARGIN, PRIOR_RTOL, _halvings, _prior_points, solve_and_tighten


def test_halvings_are_the_fewest_that_bring_the_excess_down():
    rng = np.random.default_rng(0)
    excess = np.concatenate([10.0 ** rng.uniform(-8, 0, 400), [0.0, PRIOR_RTOL, PRIOR_RTOL * (1 + 1e-9)]])
    k = _halvings(excess)
    target = PRIOR_RTOL / PRIOR_MARGIN
    big = excess > PRIOR_RTOL
    assert np.all(k[~big] == 0) and np.all(k == np.round(k))
    assert np.all(excess[big] / 4.0 ** k[big] <= target * (1 + 1e-12))
    assert np.all(excess[big] / 4.0 ** (k[big] - 1) > target)


@pytest.mark.parametrize("seed", range(4))
def test_solve_and_tighten_keeps_the_speeds_in_the_controllable_sets_and_the_limits(seed):
    rng = np.random.default_rng(10 + seed)
    n, m = int(rng.integers(2, 7)), int(rng.integers(3, 7))
    path = armtraj.spline_through(np.linspace(0.0, 1.0, m), rng.uniform(-2, 2, (m, n)))
    vmax, amax = rng.uniform(0.5, 3.0, n), rng.uniform(1.0, 10.0, n)
    grid = np.linspace(0.0, 1.0, int(rng.integers(20, 200)))
    P = build_problem(path, grid, vmax, amax, np.linspace(0.0, 1.0, m)[1:-1])
    x0 = xf = 0.0
    x, u, lo, hi, cap, rounds, peak, prior = solve_and_tighten(P, x0, xf)
    assert x[0] == x0 and x[-1] == xf
    assert np.all(x >= lo * (1 - 1e-9)) and np.all(x <= hi * (1 + 1e-9))
    np.testing.assert_allclose(u, np.diff(x) / (2 * np.diff(grid)), rtol=1e-12)
    assert peak <= 1.0 and 0 <= rounds and prior >= 0
    assert np.all(P.tau_v <= 1.0) and np.all(P.tau_a <= 1.0)


class _Counted:
    """A path that records the parameters it is evaluated at."""

    def __init__(self, path):
        self.path, self.seen = path, []

    def __getattr__(self, name):
        return getattr(self.path, name)

    def evaluate(self, s):
        self.seen.append(np.array(s, dtype=float))
        return self.path.evaluate(s)


@pytest.mark.parametrize("seed, tool", [(0, False), (1, False), (2, False), (3, True)])
def test_prior_points_on_the_groups_samples_are_read_from_them_and_the_others_evaluated(seed, tool):
    rng = np.random.default_rng(40 + seed)
    n, m = 6 if tool else int(rng.integers(2, 7)), int(rng.integers(3, 7))
    spline = armtraj.spline_through(np.linspace(0.0, 1.0, m), rng.uniform(-2, 2, (m, n)))
    grid = np.linspace(0.0, 1.0, int(rng.integers(20, 80)))
    path = _Counted(spline)
    # with a tool-speed limit the features too (the tool rates |J q'| the speed rows read)
    dyn = check_dynamic(armtraj.models.ur5(), None, (0.5, 1.0), n) if tool else None
    P = build_problem(path, grid, rng.uniform(0.5, 3.0, n), rng.uniform(1.0, 10.0, n),
                      np.linspace(0.0, 1.0, m)[1:-1], dyn)
    (G,) = P.groups
    steps = rng.integers(0, MAX_PRIOR_STEPS + 2, P.delta.size)
    steps[:2] = 1, 3  # a first halving (all on the samples) and a finer one
    path.seen.clear()
    count = _prior_points(P, G, steps)
    i, f, dq, feat = P.prior
    assert count == i.size and np.all(steps[i] > 0)
    k = np.minimum(steps, MAX_PRIOR_STEPS)[i]
    L = G.level - 1  # the constraint points are at multiples of 1 / 2**L: the prior points at the finer spacing only
    assert np.all((f * 2.0 ** (L + k)) % 1 == 0) and np.all((f * 2.0**L) % 1 != 0)
    s = grid[i] + f * P.delta[i]
    own = (f * 2**G.level) % 1 == 0
    evaluated = np.concatenate(path.seen) if path.seen else np.zeros(0)
    np.testing.assert_array_equal(evaluated, s[~own])  # the path evaluated off the samples alone
    assert own[i == 0].all() and (~own[i == 1]).any()
    q, ref, ddq = spline.evaluate(s)
    np.testing.assert_allclose(dq, ref, rtol=1e-13, atol=1e-13 * np.abs(ref).max())
    np.testing.assert_array_equal(dq[own], G.dq[i[own], (f[own] * 2**G.level).astype(int)])
    if tool:
        rates, want = dyn.tool_rates(feat), dyn.tool_rates(dyn.features(q, ref, ddq))
        np.testing.assert_allclose(rates, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
    else:
        assert feat is None
