"""Polynomial pieces as numbers (armtraj._polynomial): the power rule, both evaluations against scipy's PPoly,
the one-piece product against the stacked one, and stretched coefficients."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PPoly

from armtraj._polynomial import (
    ORDERS,
    derivative_tables,
    horner_pieces,
    power_rule,
    power_sum,
    shift_coeffs,
    stretched,
)

SEEDS = st.integers(0, 2**31 - 1)


def random_pieces(rng, K=None, width=None, n=None):
    """Seeded pieces ``coef (K, n, width)`` on breakpoints from a random start, in a random unit of time and length."""
    K = int(rng.integers(1, 6)) if K is None else K
    width = int(rng.integers(1, 8)) if width is None else width
    n = int(rng.integers(1, 5)) if n is None else n
    unit_t, unit_x = 10.0 ** rng.uniform(-3, 3), 10.0 ** rng.uniform(-3, 3)
    breaks = unit_t * np.cumsum(np.r_[rng.uniform(-50, 50), rng.uniform(0.1, 3, K)])
    powers = np.arange(width - 1, -1, -1)
    coef = unit_x * rng.normal(size=(K, n, width)) / unit_t**powers  # each term about unit_x over a piece
    return coef, breaks


def reference(coef, breaks, t, order):
    """scipy's PPoly of the same local coefficients: ``(N, n)``, order ``order``, the later piece on a joint."""
    pp = PPoly(np.moveaxis(coef, 2, 0), breaks, extrapolate=False)
    return (pp.derivative(order) if order else pp)(t)


def scale(coef, breaks, order):
    """The size of the order-``order`` terms over the pieces: what rounding is relative to."""
    h = np.diff(breaks).max()
    width = coef.shape[2]
    return max(
        float(np.abs(coef[:, :, j]).max()) * math.perm(p, order) * h ** max(p - order, 0)
        for j, p in enumerate(range(width - 1, -1, -1))
    ) + np.finfo(float).tiny


def test_power_rule_is_the_derivative_of_each_power_exactly():
    for width in range(1, 9):
        powers, spread, factor = power_rule(width)
        assert powers.tolist() == list(range(width))
        for r in range(ORDERS):
            for j, p in enumerate(range(width - 1, -1, -1)):
                assert factor[r, j] == math.perm(p, r)
                column = spread[:, r * width + j]
                # one nonzero entry: the factor, on the power p - r (none where the derivative vanishes)
                expected = np.zeros(width)
                if p >= r:
                    expected[p - r] = math.perm(p, r)
                np.testing.assert_array_equal(column, expected)
        assert not spread.flags.writeable  # shared by every call


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=SEEDS)
def test_power_sum_is_scipys_ppoly_and_its_derivatives(seed):
    rng = np.random.default_rng(seed)
    coef, breaks = random_pieces(rng)
    t = rng.uniform(breaks[0], breaks[-1], int(rng.integers(1, 60)))
    t[: min(t.size, breaks.size)] = breaks[: t.size]  # every joint: the later piece's value
    out = power_sum(coef, breaks, t)
    assert out.shape == (t.size, ORDERS, coef.shape[1])
    for r in range(ORDERS):
        np.testing.assert_allclose(out[:, r], reference(coef, breaks, t, r), rtol=0,
                                   atol=1e-13 * scale(coef, breaks, r))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=SEEDS)
def test_the_one_piece_product_is_the_stacked_one_to_rounding(seed):
    # one piece takes a single matrix product; several a stacked one per sample: the same sum of `width` products
    # per entry, but BLAS sums it in an order of its own per call shape and CPU (OpenBLAS's Nehalem kernels, run
    # here with OPENBLAS_CORETYPE=Nehalem, differ in the last bit in about 1 of 4 such problems), so the two agree
    # to the rounding of that sum: 2 width eps times the sum of the terms' sizes (the same product of |coef|)
    rng = np.random.default_rng(seed)
    coef, breaks = random_pieces(rng, K=3)
    inside = rng.uniform(breaks[0], breaks[1], int(rng.integers(1, 49)))
    alone = power_sum(coef[:1], breaks[:2], inside)
    stacked = power_sum(coef, breaks, inside)
    bound = 2 * coef.shape[2] * np.finfo(float).eps * power_sum(np.abs(coef[:1]), breaks[:2], inside)
    assert np.all(np.abs(alone - stacked) <= bound), np.abs(alone - stacked).max()
    assert not np.all(np.abs(alone - stacked * (1 + 1e-12)) <= bound) or not alone.any()  # the bound can fail
    pair = power_sum(coef[:1], (float(breaks[0]), float(breaks[1])), inside)  # one piece: (t0, tf) floats do
    np.testing.assert_array_equal(alone, pair)  # the same call: the same floats on any CPU


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=SEEDS, is_sorted=st.booleans())
def test_horner_pieces_agree_with_the_power_sum_and_scipy(seed, is_sorted):
    rng = np.random.default_rng(seed)
    coef, breaks = random_pieces(rng)
    t = rng.uniform(breaks[0], breaks[-1], int(rng.integers(1, 300)))
    t = np.sort(t) if is_sorted else t
    tables = derivative_tables(coef)
    many = horner_pieces(tables, breaks[:-1], t, is_sorted)
    few = power_sum(coef, breaks, t)
    for r in range(ORDERS):
        size = scale(coef, breaks, r)
        np.testing.assert_allclose(many[r].T, few[:, r], rtol=0, atol=1e-13 * size)
        np.testing.assert_allclose(many[r].T, reference(coef, breaks, t, r), rtol=0, atol=1e-13 * size)


def test_derivative_tables_are_numpys_polyder():
    rng = np.random.default_rng(4)
    for width in range(1, 8):
        coef = rng.normal(size=(3, 2, width))
        tables = derivative_tables(coef)
        assert len(tables) == ORDERS
        for r, table in enumerate(tables):
            assert table.shape == (3, 2, max(width - r, 1))
            for k in range(3):
                for i in range(2):
                    want = np.atleast_1d(np.polyder(coef[k, i], r) if r else coef[k, i])
                    want = want if want.size else np.zeros(1)  # numpy's empty derivative is the zero polynomial
                    np.testing.assert_allclose(table[k, i], want, rtol=1e-15)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=SEEDS)
def test_stretched_writes_unit_time_coefficients_in_local_time(seed):
    rng = np.random.default_rng(seed)
    deg = int(rng.integers(1, 8))
    powers = np.arange(deg, -1, -1)
    u = rng.normal(size=(deg + 1, 2))
    T = 10.0 ** rng.uniform(-40, 40)
    c = stretched(u, powers, T, "test")
    s = rng.uniform(0, 1, 9)  # tau / T
    for axis in range(2):
        np.testing.assert_allclose(np.polyval(c[:, axis], s * T), np.polyval(u[:, axis], s), rtol=1e-12,
                                   atol=1e-12 * np.abs(u[:, axis]).sum())


def test_stretched_says_which_durations_work():
    u = np.array([[1.0], [0.0], [0.0], [0.0]])
    with pytest.raises(ValueError, match=r"test: over the duration = 1e-200 s .* overflow .* down to about"):
        stretched(u, np.arange(3, -1, -1), 1e-200, "test")
    with pytest.raises(ValueError, match=r"test: over T = 1e\+200 s .* below the float range .* up to about"):
        stretched(u, np.arange(3, -1, -1), 1e200, "test", span="T")


def test_shift_coeffs_moves_the_origin_and_refuses_no_coefficients():
    c = np.array([[2.0, -3.0, 1.0, 5.0]])
    d = 1.25
    s = np.linspace(-2, 2, 7)
    np.testing.assert_allclose(np.polyval(shift_coeffs(c, d)[0], s), np.polyval(c[0], s + d), rtol=1e-14)
    np.testing.assert_array_equal(shift_coeffs(c, 0.0), c)
    with pytest.raises(ValueError, match=r"coeffs must have shape \(\.\.\., degree \+ 1\)"):
        shift_coeffs(np.zeros((2, 0)), 1.0)
