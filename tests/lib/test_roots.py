"""The shared Illinois root finder: it brackets the crossing of increasing functions to the asked relative
width, on any scale, and bisects where the low end's value is -inf."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from armtraj._roots import illinois


@settings(max_examples=200, deadline=None, derandomize=True)
@given(
    root=st.floats(0.05, 0.95),
    curvature=st.floats(0.0, 50.0),
    skew=st.floats(-0.9, 0.9),
    scale=st.sampled_from([1e-9, 1e-3, 1.0, 1e4, 1e9]),
)
def test_bracket_holds_the_crossing_to_the_asked_width_on_every_scale(root, curvature, skew, scale):
    def f(x):  # increasing on [0, 1]: (y - r) (1 + c (y - r)^2) + skew (y - r)|y - r|, y = x / scale
        d = x / scale - root
        return d * (1 + curvature * d * d) + skew * d * abs(d)

    lo, hi = 0.0, scale
    for rtol in (1e-6, 1e-12):
        a, b, x = illinois(f, lo, hi, f(lo), f(hi), rtol, 200)
        assert a <= root * scale <= b or math.isclose(x, root * scale, rel_tol=1e-14)
        assert b - a <= rtol * b * (1 + 1e-12) or a == b
        assert a <= x <= b


def test_minus_infinity_at_the_low_end_bisects_until_finite():
    calls = []

    def f(x):
        calls.append(x)
        return -math.inf if x < 0.3 else x - 0.5

    a, b, x = illinois(f, 0.0, 1.0, -math.inf, 0.5, 1e-10, 200)
    assert calls[0] == 0.5  # the secant needs a finite low value: the first point is the midpoint
    assert a <= 0.5 <= b and b - a <= 1e-10


def test_an_exact_zero_stops_at_once():
    a, b, x = illinois(lambda x: x - 0.5, 0.0, 1.0, -0.5, 0.5, 1e-15, 100)
    assert a == b == x == 0.5


def test_it_converges_faster_than_bisection():
    """The Illinois rule keeps regula falsi superlinear where the plain method stalls on one end."""
    n = [0]

    def f(x):
        n[0] += 1
        return np.expm1(8 * (x - 0.2))

    illinois(f, 0.0, 1.0, f(0.0), f(1.0), 1e-12, 200)
    assert n[0] - 2 < 20  # bisection needs 40 halvings for 1e-12
