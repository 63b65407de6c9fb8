"""The boundary checks (armtraj._validate): what they accept comes back as numbers, what they refuse is a
ValueError that names the argument and says what is wrong."""

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from armtraj import _validate

finite = st.floats(-1e300, 1e300, allow_nan=False, allow_infinity=False)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(values=st.lists(finite, min_size=2, max_size=30, unique=True))
def test_increasing_accepts_every_strictly_increasing_sequence_and_says_where_another_is_not(values):
    up = sorted(values)
    np.testing.assert_array_equal(_validate.increasing(up, "t"), up)
    down = up[::-1]
    with pytest.raises(ValueError, match=re.escape(f"t must strictly increase, got t[0] = {down[0]:g} s")):
        _validate.increasing(down, "t")


@pytest.mark.parametrize(
    "value, match",
    [
        ([0.0, np.nan, 2.0], r"times must be finite, got nan at index \(1,\)"),
        ([[0.0, 1.0]], "times must be 1-D"),
        ([0.0], "times must hold at least 2 path points, got 1"),
        ([0.0, 1.0, 1.0], r"times must strictly increase, got times\[1\] = 1 s and times\[2\] = 1 s"),
        (["0", "1"], "times must be numeric"),
        ([0.0, np.inf], "times must be finite"),
    ],
)
def test_increasing_names_what_is_wrong(value, match):
    with pytest.raises(ValueError, match=match):
        _validate.increasing(value, "times", 2, "path points")


@settings(max_examples=60, deadline=None, derandomize=True)
@given(m=st.integers(2, 8), n=st.integers(1, 4), seed=st.integers(0, 2**31))
def test_times_and_points_copy_the_points_and_take_one_axis_as_a_column(m, n, seed):
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.uniform(0.1, 1.0, m))
    pts = rng.normal(size=(m, n))
    t, p = _validate.times_and_points(times, pts)
    np.testing.assert_array_equal(p, pts)
    assert p is not pts and np.shares_memory(t, times)
    assert _validate.times_and_points(times, pts[:, 0])[1].shape == (m, 1)
    with pytest.raises(ValueError, match=rf"points must have shape \({m}, n_axes\) \(one row per time\)"):
        _validate.times_and_points(times, pts[:-1])


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: _validate.nonnegative(-1e-300, "rtol"), "rtol must be >= 0"),
        (lambda: _validate.nonnegative(np.inf, "rtol"), "rtol must be finite"),
        (lambda: _validate.flag(1, "fake"), "fake must be True or False, got 1"),
        (lambda: _validate.flag("yes", "fake"), "fake must be True or False"),
        (lambda: _validate.rows([[1.0], [2.0]], "vel", 3), r"vel must have shape \(3, n_axes\) to match t"),
        (lambda: _validate.rows([[1.0], [np.nan]], "vel", 2), "vel must be finite"),
        (lambda: _validate.axis_names(["a"], 2), "names must have 2 entries"),
        (lambda: _validate.axis_names("ab", 2), "names must be a sequence of 2 strings"),
        (lambda: _validate.endpoints([0.0, 1.0], [1.0]), "p0 and pf must be 1-D of the same length"),
        (lambda: _validate.endpoints([], []), "p0 and pf must be 1-D of the same length >= 1"),
        (lambda: _validate.time_span(1.0, 1.0), "tf must be greater than t0"),
        (lambda: _validate.time_span(-1e308, 1e308), "tf - t0 overflows"),
        (lambda: _validate.bounds([0.0, np.nan], "q_min", 2), "q_min must not be NaN"),
        (lambda: _validate.bounds([0.0, 1.0, 2.0], "q_min", 2), r"q_min must be a scalar or have shape \(2,\)"),
        (lambda: _validate.per_axis([1.0, 0.0], "vmax", 2), "vmax must be > 0 on every axis"),
        (lambda: _validate.per_axis(np.inf, "amax", 2), "amax must be finite"),
        (lambda: _validate.integer(2.5, "n", 2), "n must be an integer >= 2"),
        (lambda: _validate.scalar(True, "tf"), "tf must be a number"),
        (lambda: _validate.array([[1.0, 2.0], [3.0]], "x"), r"x must be a rectangular array.*x\[1\] has 1 entries"),
    ],
)
def test_every_refusal_names_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@settings(max_examples=60, deadline=None, derandomize=True)
@given(n=st.integers(1, 6), lo=st.floats(-1e6, 1e6), width=st.floats(0.0, 1e6))
def test_accepted_values_come_back_as_floats_of_one_per_axis(n, lo, width):
    assert _validate.bounds(lo, "q_min", n).tolist() == [lo] * n
    assert _validate.bounds(-np.inf, "q_min", n).tolist() == [-np.inf] * n  # an open side
    assert _validate.per_axis(width + 1.0, "vmax", n).tolist() == [width + 1.0] * n
    assert _validate.per_axis(np.inf, "vmax", n, allow_inf=True).tolist() == [np.inf] * n
    p0, pf = _validate.endpoints(lo, lo + width)
    assert p0.shape == pf.shape == (1,)
    assert _validate.axis_names(None, n) == tuple(f"q{i + 1}" for i in range(n))
    assert _validate.time_span(lo, lo + width + 1.0) == (lo, lo + width + 1.0)


# --- what numpy would convert without a word, wherever it sits (issue 18, the hostile battery) ---

@pytest.mark.parametrize(
    "value, match",
    [
        ([0.0, True], r"x must be numeric \(numbers, not booleans\)"),
        ([[0.0, 1.0], [2.0, np.True_]], r"x must be numeric \(numbers, not booleans\)"),
        ([[0.0, 1.0], [1.0, "2"]], r"x must be numeric \(real numbers\), got strings"),
        ([[[1.0, 1j]]], r"x must be numeric \(real numbers\), got complex numbers"),
        ([0.0, None], "x must be numeric, got None inside"),
        ([np.array([1.0]), np.array([True])], r"x must be numeric \(numbers, not booleans\)"),
        (np.array(["1.0", 2.0], dtype=object), r"x must be numeric \(real numbers\), got strings"),
        (np.array([1.0, True], dtype=object), r"x must be numeric \(numbers, not booleans\)"),
        (np.array([1.0, None], dtype=object), "x must be numeric, got None inside"),
        (np.ma.masked_array([0.0, 1.0], mask=[False, True]), r"x has masked entries; give the values to use"),
    ],
)
def test_array_refuses_a_bool_text_none_or_mask_anywhere(value, match):
    # the first entry alone was looked at: [0.0, True] became [0.0, 1.0] and [0.0, None] a NaN
    with pytest.raises(ValueError, match=match):
        _validate.array(value, "x")


@settings(max_examples=60, deadline=None, derandomize=True)
@given(rows=st.lists(st.lists(st.one_of(finite, st.integers(-10**6, 10**6)), min_size=3, max_size=3), min_size=1,
                     max_size=6))
def test_array_takes_lists_of_plain_numbers_and_numpy_scalars_as_they_are(rows):
    got = _validate.array(rows, "x")
    np.testing.assert_array_equal(got, np.array(rows, dtype=float))
    as_numpy = [[np.float32(v) if isinstance(v, float) and abs(v) < 1e30 else np.int64(v) if isinstance(v, int) else v
                 for v in r] for r in rows]
    np.testing.assert_array_equal(_validate.array(as_numpy, "x"), np.array(as_numpy, dtype=float))
    unmasked = np.ma.masked_array(np.array(rows, dtype=float))  # a masked array with nothing masked: its values
    np.testing.assert_array_equal(_validate.array(unmasked, "x"), np.array(rows, dtype=float))
    assert type(_validate.array(unmasked, "x")) is np.ndarray


@pytest.mark.parametrize("lower, bad", [(True, np.inf), (False, -np.inf)])
def test_bounds_refuse_the_infinity_that_allows_no_position(lower, bad):
    name = "q_min" if lower else "q_max"
    with pytest.raises(ValueError, match=rf"{name}\[1\] = {bad} leaves no position allowed; an open .* side is {-bad}"):
        _validate.bounds([0.0, bad], name, 2, lower=lower)
    assert _validate.bounds([0.0, -bad], name, 2, lower=lower).tolist() == [0.0, -bad]  # the open side
    assert _validate.bounds(bad, name, 2).tolist() == [bad, bad]  # lower=None: either, as before


@pytest.mark.parametrize("value", [np.array(["up"]), np.array([]), np.zeros((2, 2)), True, 1, None, b"up", "Up"])
def test_choice_refuses_anything_but_one_of_its_strings_naming_the_argument(value):
    # an array went into `value in options` and numpy raised "The truth value of an array ... is ambiguous"
    with pytest.raises(ValueError, match=r"elbow must be one of \('down', 'up'\), got "):
        _validate.choice(value, "elbow", ("down", "up"))


@pytest.mark.parametrize("value", [True, np.True_, 1.0, 1 + 0j, np.array(1), "1", np.array([1, 2])])
def test_choice_of_integers_takes_integers_only(value):
    with pytest.raises(ValueError, match=r"continuity must be one of \(0, 1, 2, 3\) \(p, v, a\), got "):
        _validate.choice(value, "continuity", (0, 1, 2, 3), " (p, v, a)")


def test_choice_gives_back_plain_python_values():
    assert type(_validate.choice(np.str_("up"), "elbow", ("down", "up"))) is str
    assert _validate.choice(np.int64(2), "continuity", (0, 1, 2, 3)) == 2
    assert type(_validate.choice(np.int64(2), "continuity", (0, 1, 2, 3))) is int
