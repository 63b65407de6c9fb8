"""armtraj.timing.rows: the interval rows' margins, projections and speed columns, tested directly.

The margins (:func:`bump_margins`) are what let the first solve hold the limits between constraint points
(issue 18): exact for a quadratic (a joint's acceleration along a cubic spline), a bound a smooth function
keeps between the constraint points. The projection (:func:`pair_caps`) against a brute force over every pair
of rows, with and without the bound its caller knows beforehand.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.timing.rows import abs_rows, bump_margins, pair_caps, speed_columns


def _dense(coef, s):
    """Values of the polynomials ``coef`` ``(k, d + 1)`` (highest power first) at ``s``: ``(len(s), k)``."""
    return np.stack([np.polyval(c, s) for c in coef], axis=1)


@pytest.mark.parametrize("seed", range(5))
def test_margins_are_exact_for_quadratics_and_bound_them_between_points(seed):
    rng = np.random.default_rng(seed)
    scale, stretch = 10.0 ** rng.uniform(-3, 3), 10.0 ** rng.uniform(-2, 2)  # any units, any interval length
    coef = scale * rng.normal(size=(4, 3))  # 4 quadratics on [0, stretch]
    s9 = np.linspace(0.0, stretch, 9)
    vals = _dense(coef, s9)
    margin = bump_margins(vals[None])[0]  # (5, 4), per constraint point (every other sample)
    curv = np.abs(2 * coef[:, 0]) * (stretch / 8) ** 2 / 2  # |g''| h^2 / 2, h the sample spacing
    np.testing.assert_allclose(margin, np.broadcast_to(curv, margin.shape), rtol=1e-9, atol=1e-12 * scale)
    for j in range(4):  # between constraint points 2j and 2j + 2 the quadratic stays within the larger end + margin
        s = np.linspace(s9[2 * j], s9[2 * j + 2], 401)
        g = _dense(coef, s)
        ends = np.maximum(vals[2 * j], vals[2 * j + 2])
        bound = ends + np.minimum(margin[j], margin[j + 1])
        assert np.all(g.max(axis=0) <= bound + 1e-12 * scale * (1 + stretch) ** 2)
        low = np.minimum(vals[2 * j], vals[2 * j + 2]) - np.minimum(margin[j], margin[j + 1])  # and below
        assert np.all(g.min(axis=0) >= low - 1e-12 * scale * (1 + stretch) ** 2)


def test_margin_is_tight_for_a_symmetric_concave_bump():
    s9 = np.linspace(0.0, 1.0, 9)
    g = 1.0 - (s9 - 0.125) ** 2  # peaks at the first odd sample, between the constraint points 0 and 0.25
    m = bump_margins(g[None, :, None])[0, 0, 0]
    assert g[1] == pytest.approx(g[0] + m, rel=1e-12)  # g(0) = g(0.25): the peak is the end value plus the margin


def test_margins_leave_out_second_differences_across_a_knot():
    s9 = np.linspace(0.0, 1.0, 9)
    g = np.where(s9 < 0.3, 0.0, s9 - 0.3)[None, :, None]  # a kink between samples 2 and 3
    plain = bump_margins(g)[0, :, 0]
    cut = bump_margins(g, (np.array([0, 0]), np.array([1, 2])))[0, :, 0]  # triples centred on samples 2 and 3
    assert plain.max() > 0 and np.all(cut == 0.0)  # a piecewise linear g has no bump away from its kink


def _brute_caps(alpha, beta, au, bu):
    """Largest x in [0, 1e6] with max_j L_j(x) <= min_k U_k(x), on a fine x grid refined by bisection."""
    out = np.empty(alpha.shape[0])
    for i in range(alpha.shape[0]):
        A = np.concatenate([alpha[i], au[i]])
        Bu = np.concatenate([beta[i], bu[i]])

        def ok(x):
            return np.max(-alpha[i] - beta[i] * x) <= np.min(A - Bu * x)

        lo, hi = 0.0, 1e6
        if ok(hi):
            out[i] = np.inf
            continue
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        out[i] = lo
    return out


@pytest.mark.parametrize("seed", range(4))
def test_pair_caps_is_the_projection_with_or_without_a_known_bound(seed):
    rng = np.random.default_rng(seed)
    m, n = 12, 4
    A, B = rng.normal(size=(m, 5 * n)), rng.normal(size=(m, 5 * n))
    alpha, beta, xcap = abs_rows(A, B, np.full((m, 5 * n), rng.uniform(0.5, 2.0)), n)
    fd2 = rng.uniform(0.1, 1.0, (m, 3))
    au, bu = rng.uniform(0.5, 5.0, (m, 3)) / fd2, 1.0 / fd2
    caps = pair_caps(alpha, beta, au, bu)
    np.testing.assert_allclose(caps, _brute_caps(alpha, beta, au, bu), rtol=1e-9)
    upper = caps * rng.uniform(0.5, 2.0, m)  # a bound below the projection in some rows, above it in others
    np.testing.assert_array_equal(np.minimum(upper, pair_caps(alpha, beta, au, bu, upper=upper)),
                                  np.minimum(upper, caps))


def test_speed_columns_place_each_point_in_its_interval_and_pad_the_rest():
    rng = np.random.default_rng(0)
    ek = np.array([2, 0, 2, 2])
    ef = rng.uniform(0.1, 0.9, 4)
    edq = rng.normal(size=(4, 3))
    fv, dqv, fw = speed_columns(4, ek, ef, edq, width=5)
    assert fv.shape == (4, 5) and dqv.shape == (4, 5, 3) and fw is None
    for i in range(4):
        mine = np.flatnonzero(ek == i)
        np.testing.assert_array_equal(np.sort(fv[i, :mine.size]), np.sort(ef[mine]))
        assert np.all(fv[i, mine.size:] == 0.5) and np.all(dqv[i, mine.size:] == 0.0)  # padding: q' = 0, no bound


@pytest.mark.parametrize("seed", range(6))
def test_first_solve_holds_the_limits_of_a_cubic_spline_between_points(seed):
    # the margins are exact for a cubic spline's accelerations: no tightening round, and no excess anywhere
    rng = np.random.default_rng(100 + seed)
    n, m = int(rng.integers(2, 7)), int(rng.integers(3, 8))
    path = armtraj.spline_through(np.linspace(0.0, 1.0, m), rng.uniform(-1.0, 1.0, (m, n)))
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 3.0, n)
    timed = armtraj.time_optimal(path, vmax, amax, n_grid=int(rng.integers(40, 200)))
    assert timed.info["rounds"] == 0
    rv, ra = timed.limit_ratios(timed.sample(20001))
    assert max(rv.max(), ra.max()) <= 1 + 1e-9


@pytest.mark.parametrize("seed", range(4))
def test_row_functions_give_the_same_rows_a_block_of_intervals_at_a_time(seed, monkeypatch):
    # abs_rows, offset_rows, pair_caps and bump_margins cut many intervals into blocks of at most BLOCK entries
    # (small temporaries): every interval's rows and cap are its own, so blocks change no bit of the result
    from armtraj.timing import rows as R
    rng = np.random.default_rng(seed)
    m, n = 257, 3  # 257 intervals of 30 rows: several blocks of BLOCK = 64 entries, the last one short
    A, B = rng.normal(size=(m, 10 * n)), rng.normal(size=(m, 10 * n))
    A[rng.random(A.shape) < 0.05] = 0.0  # rows that bound x alone
    C, E = rng.uniform(-0.5, 0.5, (m, 10 * n)), rng.uniform(0.6, 2.0, (m, 10 * n))
    L = np.broadcast_to(rng.uniform(0.5, 2.0, 10 * n), (m, 10 * n))
    vals = rng.normal(size=(m, 9, n))
    straddle = (np.array([0, 5, 256]), np.array([2, 0, 6]))
    au, bu = rng.uniform(0.5, 5.0, (m, 3)), rng.uniform(0.1, 2.0, (m, 3))

    def run():
        ab = R.abs_rows(A, B, L, n)
        off = R.offset_rows(A, B, C, E)
        return (*ab, *off, R.pair_caps(off[0], off[2], au, bu, off[1]), R.pair_caps(ab[0], ab[1], au, bu),
                R.bump_margins(vals, straddle))

    whole = run()
    monkeypatch.setattr(R, "BLOCK", 64)
    assert len(R.blocks(m, 30)) > 100
    for got, want in zip(run(), whole):
        np.testing.assert_array_equal(got, want)
