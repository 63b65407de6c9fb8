"""The one lambdify (armtraj._codegen): keyed cache in memory and on disk, back ends that agree at seeded points, and
the one float path of generated code (kinematics and dynamics alike) against the arrays' results around its threshold."""

import inspect
import math
import shutil
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from armtraj import _codegen, models
from armtraj.kinematics import Manipulator
from armtraj.urdf import from_urdf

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


# --- the float path: one rule for every generated function --------------------------------------------------------

URDF = Path(__file__).parent.parent / "data" / "urdf"
#: The arms whose kinematics are checked on both paths: DH tables (standard and modified), URDFs, the paper's arms.
KINEMATIC_ARMS = ["ur5", "ur5_urdf", "panda_urdf", "puma560", "articulated", "cartesian"]


@lru_cache(maxsize=None)
def _arm(name):
    if name == "ur5_urdf":
        return from_urdf(URDF / "ur5_robot.urdf", tip="tool0")
    if name == "panda_urdf":
        return from_urdf(URDF / "panda.urdf", tip="panda_link8")
    return getattr(models, name)()


def _kinematics(robot, q, qd):
    out = [robot.fk(q), robot.jacobian(q), robot.pose(q)]
    if isinstance(robot, Manipulator):  # the paper's closed forms
        out.append(robot.jacobian_rate(q, qd))
    else:
        out.append(robot.geometric_jacobian(q))
    return out


def live_codegen(robot) -> dict:
    """The namespace of the ``armtraj._codegen`` that ``robot``'s kinematics and dynamics run, to patch.

    Found through the robot's own methods: pytest's doctest collection can import a second copy of a module, and
    patching a copy that nothing runs would change nothing (a test that cannot fail). One namespace for all: the
    kinematics (armtraj.robot, and armtraj.kinematics for the paper's arms) and the dynamics share one module.
    """
    cls = type(robot)
    spaces = [cls._generated.__globals__["cached_entries"].__globals__,
              inspect.unwrap(cls.inverse_dynamics.__globals__["robot_function"]).__globals__["_codegen"].__dict__]
    if isinstance(robot, Manipulator):
        spaces.append(cls.fk.__globals__["cached_entries"].__globals__)
    assert all(space is spaces[0] for space in spaces)
    return spaces[0]


@pytest.mark.parametrize("size", [1, 2, 19, 20, 21, 24, 25, 100])
@pytest.mark.parametrize("name", KINEMATIC_ARMS)
def test_the_kinematics_on_floats_and_on_arrays_agree_around_the_threshold(name, size, monkeypatch):
    # the same IEEE operations sample by sample on Python floats as on arrays (math's sin and cos for numpy's)
    robot = _arm(name)
    rng = np.random.default_rng([size, KINEMATIC_ARMS.index(name)])
    q, qd = rng.uniform(-3.0, 3.0, (2, size, robot.n))
    live = live_codegen(robot)
    monkeypatch.setitem(live, "FLOAT_MAX", 10**6)  # floats at any count
    floats = _kinematics(robot, q, qd)
    monkeypatch.setitem(live, "FLOAT_MAX", 0)  # arrays at any count
    for got, want in zip(floats, _kinematics(robot, q, qd)):
        assert got.shape == want.shape and got.strides == want.strides
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14 * np.abs(want).max())
    # and the float path's poses are rigid motions: orthonormal rotations, the tool point as fk (the paper's arms:
    # their closed forms)
    R = floats[2][..., :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape), rtol=0, atol=1e-12)
    np.testing.assert_allclose(floats[2][..., :3, 3], floats[0], rtol=0, atol=1e-13 * robot.scale)


@pytest.mark.parametrize("name", ["ur5_urdf", "panda_urdf", "puma560"])
def test_kinematics_and_dynamics_take_the_float_path_by_one_rule(name, monkeypatch):
    robot = _arm(name)
    live = live_codegen(robot)
    taken = []
    real = live["float_rows"]

    def spy(scalar, values, lead, size, tail=()):
        rows = real(scalar, values, lead, size, tail)
        taken.append(rows is not None)
        return rows

    monkeypatch.setitem(live, "float_rows", spy)
    rng = np.random.default_rng(5)
    for limit in (4, live["FLOAT_MAX"]):
        monkeypatch.setitem(live, "FLOAT_MAX", limit)
        for size in (1, limit, limit + 1, 100):
            q, qd, qdd = rng.uniform(-2.0, 2.0, (3, size, robot.n))
            for call in (lambda: robot.fk(q), lambda: robot.jacobian(q), lambda: robot.inverse_dynamics(q, qd, qdd),
                         lambda: robot.mass_matrix(q), lambda: robot.path_torque_coefficients(q, qd, qdd)):
                call()  # the first call may evaluate cached constants (the links' parameters) too
                taken.clear()
                call()
                assert taken and set(taken) == {size <= limit}, (limit, size, taken)


def test_float_rows_runs_floats_and_declines_what_is_not_a_few_float_samples():
    f = _codegen.float_code(sp.lambdify((x, y), [sp.sin(x) * y, sp.sqrt(x**2 + y**2), x / y], "numpy"))
    rng = np.random.default_rng(11)
    a = rng.normal(size=(3, 4))
    b = rng.normal()
    want = np.stack([np.sin(a) * b, np.sqrt(a**2 + b**2), a / b], axis=-1).reshape(12, 3)
    for scalar_b in (b, np.float64(b), np.array(b)):  # a float in any of its forms
        rows = _codegen.float_rows(f, (a, scalar_b), (3, 4), 12)
        assert rows.shape == (12, 3)
        np.testing.assert_allclose(rows, want, rtol=1e-15)
    for tail in ((b,), (np.float64(b),), (np.array(b),)):  # shared constants after the columns, in any float form
        np.testing.assert_allclose(_codegen.float_rows(f, (a,), (3, 4), 12, tail), want, rtol=1e-15)
    assert _codegen.float_rows(f, (a, b), (3, 4), 0) is None
    assert _codegen.float_rows(f, (np.ones((_codegen.FLOAT_MAX + 1,)), b), (_codegen.FLOAT_MAX + 1,),
                               _codegen.FLOAT_MAX + 1) is None
    assert _codegen.float_rows(None, (a, b), (3, 4), 12) is None  # no float code
    assert _codegen.float_rows(f, (a.astype(np.float32), b), (3, 4), 12) is None  # not float64
    assert _codegen.float_rows(f, (a[:1], b), (3, 4), 12) is None  # broadcast, not of the samples' shape
    assert _codegen.float_rows(f, (a, 2), (3, 4), 12) is None  # an int: numpy's promotion, not Python's
    assert _codegen.float_rows(f, (a, 0.0), (3, 4), 12) is None  # x / 0.0 raises on floats: numpy's inf instead


def test_code_needing_more_than_sin_cos_and_sqrt_stays_on_arrays():
    assert _codegen.float_code(sp.lambdify((x,), [sp.exp(x)], "numpy")) is None
    f = _codegen.float_code(sp.lambdify((x,), [sp.sin(x) * sp.cos(x) + sp.sqrt(x)], "numpy"))
    assert f(0.5)[0] == pytest.approx(np.sin(0.5) * np.cos(0.5) + np.sqrt(0.5), rel=1e-15)
    exp = _codegen.lambdify_entries((x,), [sp.exp(x), x], (2,))
    np.testing.assert_allclose(exp(np.array([0.5, -1.0])), [[np.exp(0.5), 0.5], [np.exp(-1.0), -1.0]], rtol=1e-15)


def test_a_float_operation_that_raises_falls_back_to_numpys_nan():
    f = _codegen.lambdify_entries((x,), [sp.sqrt(x), 2 * x], (2,))
    with np.errstate(invalid="ignore"):
        got = f(np.array([4.0, -1.0]))  # math.sqrt(-1) raises; numpy's is NaN
    assert np.isnan(got[1, 0]) and got[0].tolist() == [2.0, 8.0] and got[1, 1] == -2.0


# --- the cache key ---------------------------------------------------------------------------------------------------


@pytest.fixture
def fresh_versions():
    """``_versions`` recomputed before and after the test (it is cached per process)."""
    _codegen._versions.cache_clear()
    yield
    _codegen._versions.cache_clear()


def test_an_edit_of_the_generating_code_changes_every_cache_key(tmp_path, monkeypatch, fresh_versions):
    # the key of every entry hashes the library's source: an edited _codegen.py or _dynamics_codegen.py (what is
    # generated, or how it is run) never loads code cached before the edit; the paper's modules do not count
    root = Path(_codegen.__file__).resolve().parent
    copy = tmp_path / "armtraj"
    shutil.copytree(root, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = _codegen._tree_hash(copy)
    assert _codegen._source_hash.__wrapped__() == _codegen._tree_hash(root)  # the package's own tree, read now
    for edited in ("_codegen.py", "_dynamics_codegen.py", "symbolic/dynamics.py"):
        path = copy / edited
        text = path.read_text()
        path.write_text(text + "\n# edited\n")
        assert _codegen._tree_hash(copy) != before, edited
        path.write_text(text)
    assert _codegen._tree_hash(copy) == before
    paper = next((copy / "paper").glob("*.py"))
    paper.write_text(paper.read_text() + "\n# edited\n")
    assert _codegen._tree_hash(copy) == before
    # and the digest of a key follows the source hash
    digest = _codegen._digest("k")
    monkeypatch.setattr(_codegen, "_source_hash", lambda: "edited")
    _codegen._versions.cache_clear()
    assert _codegen._digest("k") != digest


def test_cached_entries_take_a_program_and_its_lambdify_and_keep_their_cache(cache):
    """``cached_entries(..., lambdify=lambdify_program)``: ``build`` returns ``(args, entries, assignments)``, the
    straight-line code the kinematics are generated from; the values are those of the substituted expressions, and
    a new process (memory cleared) loads them from disk without building again."""
    from armtraj._dynamics_codegen import lambdify_program

    t0, t1 = sp.symbols("t0 t1", real=True)
    built = []

    def build():
        built.append(1)
        return (x, y), [t1 * t0, t1 + 2, sp.Integer(1)], [(t0, sp.cos(x) * y + 1), (t1, t0 * x - y)]

    key = _key("program")
    f = _codegen.cached_entries(key, build, (3,), lambdify=lambdify_program)
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=(2, 30))
    u = np.cos(a) * b + 1
    v = u * a - b
    want = np.stack([v * u, v + 2, np.ones_like(a)], axis=-1)
    np.testing.assert_allclose(f(a, b), want, rtol=1e-14)
    np.testing.assert_allclose(f(a[3], b[3]), want[3], rtol=1e-14)  # one sample: the float path
    _codegen._MEMO.clear()
    g = _codegen.cached_entries(key, build, (3,), lambdify=lambdify_program)
    np.testing.assert_array_equal(g(a, b), f(a, b))
    assert built == [1]
