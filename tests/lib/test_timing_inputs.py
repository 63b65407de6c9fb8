"""armtraj.timing.inputs: the timing's input checks, tested directly.

Each bad value is refused with a ValueError that names the argument and says what is wanted; good values come
back as the solver reads them (limits as one positive value per joint, path speeds and grid sizes as numbers).
"""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.timing.inputs import grid_size, limit_vector, path_speed


@pytest.mark.parametrize("seed", range(3))
def test_limit_vector_broadcasts_a_scalar_and_keeps_a_vector(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    v = rng.uniform(1e-3, 1e3, n)
    np.testing.assert_array_equal(limit_vector(v, "vmax", n), v)
    np.testing.assert_array_equal(limit_vector(float(v[0]), "vmax", n), np.full(n, v[0]))
    np.testing.assert_array_equal(limit_vector(list(v), "amax", n), v)


@pytest.mark.parametrize("value, says", [
    (None, "vmax must be a positive scalar or a vector of 3"),
    ("fast", "vmax"),
    ([1.0, 2.0], "vmax"),  # the wrong number of joints
    ([1.0, -2.0, 3.0], "vmax must be > 0 on every axis"),
    ([1.0, 0.0, 3.0], "vmax must be > 0 on every axis"),
    ([1.0, np.nan, 3.0], "vmax must not be NaN"),
    ([1.0, np.inf, 3.0], "vmax must be finite"),
])
def test_limit_vector_refuses_bad_limits_naming_them(value, says):
    with pytest.raises(ValueError, match=says.replace("(", r"\(")):
        limit_vector(value, "vmax", 3)


@pytest.mark.parametrize("value", [0.0, 0.25, 3, np.float32(2.5), 1e300])
def test_path_speed_accepts_finite_non_negative_scalars(value):
    out = path_speed(value, "sd0")
    assert isinstance(out, float) and out == float(value)


@pytest.mark.parametrize("value", [None, -1e-12, np.nan, np.inf, [0.1], "0.1", np.array([0.0, 1.0])])
def test_path_speed_refuses_anything_else_naming_the_argument(value):
    with pytest.raises(ValueError, match="sdf must be a finite scalar path speed >= 0"):
        path_speed(value, "sdf")


@pytest.mark.parametrize("value", [2, 100, np.int64(1000)])
def test_grid_size_accepts_integers_from_two(value):
    out = grid_size(value)
    assert type(out) is int and out == int(value)


@pytest.mark.parametrize("value, says", [
    (1, "n_grid must be an integer >= 2"),
    (-5, "n_grid must be an integer >= 2"),
    (100.0, "or None for a grid chosen automatically"),
    (True, "n_grid must be an integer >= 2"),
    ("100", "n_grid must be an integer >= 2"),
])
def test_grid_size_refuses_non_integers_and_too_few_points(value, says):
    with pytest.raises(ValueError, match=says):
        grid_size(value)
