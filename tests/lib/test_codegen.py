"""The one lambdify (armtraj._codegen): keyed cache in memory and on disk, back ends that agree at seeded points."""

import math

import numpy as np
import pytest
import sympy as sp

from armtraj import _codegen

x, y = sp.symbols("x y", real=True)


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A fresh cache directory and an empty memory, as in a new process with a cold disk cache."""
    monkeypatch.setenv("ARMTRAJ_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(_codegen, "_MEMO", {})
    return tmp_path


def _key(name):
    return f"test_codegen.{name}.{np.random.default_rng().integers(1 << 60)}"


def test_keyed_lambdify_derives_once_then_serves_memory_then_disk(cache):
    calls = []

    def build():
        calls.append(1)
        return (x, y), [sp.sin(x) * y, x**3 - y]

    key = _key("once")
    f = _codegen.keyed_lambdify(key, build)
    assert _codegen.keyed_lambdify(key, build) is f and len(calls) == 1  # memory
    assert len(list(cache.glob("*.py"))) == 1
    _codegen._MEMO.clear()  # a new process: from disk, no derivation
    g = _codegen.keyed_lambdify(key, build)
    assert len(calls) == 1
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(2, 20))
    np.testing.assert_array_equal(np.array(g(a, b)), np.array(f(a, b)))
    np.testing.assert_allclose(np.array(f(a, b)), [np.sin(a) * b, a**3 - b], rtol=1e-15)


def test_keyed_lambdify_uses_the_callers_lambdify_and_keeps_its_cache(cache):
    made = []

    def own(args, expr):
        made.append(1)
        return sp.lambdify(args, expr, "numpy")  # no CSE: another elimination than the default

    key = _key("own")
    f = _codegen.keyed_lambdify(key, lambda: ((x,), [x**2 + 1]), lambdify=own)
    assert made == [1] and f(3.0) == [10.0]
    _codegen._MEMO.clear()
    assert _codegen.keyed_lambdify(key, lambda: ((x,), [x**2 + 1]), lambdify=own)(3.0) == [10.0]
    assert made == [1]  # from the disk cache


def test_an_unwritable_cache_directory_leaves_the_code_in_memory(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("ARMTRAJ_CACHE_DIR", str(blocker / "cache"))
    monkeypatch.setattr(_codegen, "_MEMO", {})
    f = _codegen.keyed_lambdify(_key("memory"), lambda: ((x,), 2 * x))
    assert f(4.0) == 8.0


@pytest.mark.parametrize("seed", range(4))
def test_cached_and_uncached_entries_agree_with_sympy_subs_at_seeded_points(cache, seed):
    rng = np.random.default_rng(seed)
    exprs = [sp.cos(x) * y**2, sp.sqrt(x**2 + y**2), sp.Integer(3), x / (1 + y**2)]
    plain = _codegen.lambdify_entries((x, y), exprs, (2, 2))
    cached = _codegen.lambdify_entries((x, y), exprs, (2, 2), cache=True)
    a, b = rng.normal(size=(2, 7))
    got = plain(a, b)
    np.testing.assert_array_equal(cached(a, b), got)
    assert got.shape == (7, 2, 2)
    for k in range(7):
        want = np.array([float(e.subs({x: a[k], y: b[k]})) for e in exprs]).reshape(2, 2)
        np.testing.assert_allclose(got[k], want, rtol=1e-14)


@pytest.mark.parametrize("seed", range(4))
def test_scalar_function_gives_the_numpy_code_s_values_on_floats(seed):
    rng = np.random.default_rng(seed)
    expr = [x**2 * y + x**3 - y**4 / x + sp.sqrt(x**2 + y**2), 1 / x + y**-1]
    numeric = sp.lambdify((x, y), expr, "numpy", cse=True)
    scalar = _codegen.scalar_function(numeric)
    for a, b in rng.uniform(0.1, 10.0, size=(20, 2)):
        got, want = scalar(float(a), float(b)), numeric(a, b)
        assert all(type(v) is float for v in got)
        np.testing.assert_allclose(got, want, rtol=1e-14)


def test_scalar_function_refuses_code_that_needs_more_than_sqrt():
    with pytest.raises(RuntimeError, match=r"owner: generated code uses \['sin'\]; only sqrt is provided"):
        _codegen.scalar_function(sp.lambdify((x,), sp.sin(x), "numpy"), "owner")
    assert _codegen.scalar_function(sp.lambdify((x,), sp.sqrt(x), "numpy"))(4.0) == math.sqrt(4.0)


def test_the_cache_lives_where_the_readme_says(tmp_path, monkeypatch):
    # ~/.cache/armtraj, or $XDG_CACHE_HOME/armtraj; ARMTRAJ_CACHE_DIR moves it; ARMTRAJ_CACHE=0 turns it off
    for name in ("ARMTRAJ_CACHE_DIR", "XDG_CACHE_HOME", "ARMTRAJ_CACHE"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert _codegen.cache_dir() == tmp_path / "home" / ".cache" / "armtraj"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert _codegen.cache_dir() == tmp_path / "xdg" / "armtraj"
    monkeypatch.setattr(_codegen, "_MEMO", {})
    f = _codegen.keyed_lambdify(_key("xdg"), lambda: ((x,), 5 * x - 1))
    assert f(2.0) == 9.0 and any(p.is_file() for p in (tmp_path / "xdg" / "armtraj").rglob("*"))
    monkeypatch.setenv("ARMTRAJ_CACHE_DIR", str(tmp_path / "moved"))
    assert _codegen.cache_dir() == tmp_path / "moved"
    monkeypatch.setenv("ARMTRAJ_CACHE", "0")
    assert _codegen.cache_dir() is None
    monkeypatch.setattr(_codegen, "_MEMO", {})
    assert _codegen.keyed_lambdify(_key("off"), lambda: ((x,), 2 * x))(3.0) == 6.0
    assert not (tmp_path / "moved").exists()  # nothing written with the cache off
