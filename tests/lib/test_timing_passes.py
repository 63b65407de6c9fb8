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
    owner = (SimpleNamespace(alpha_lo=np.array([[a]]), beta=np.array([[0.0]])), 0)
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
