"""The dynamics' generated code (armtraj._dynamics_codegen) against independent arithmetic and SymPy itself.

Seeded random links for the standard parameters (parallel-axis theorem written out in numpy);
seeded random points for the straight-line lambdify of a named program (against SymPy's own
``subs``), whose every intermediate is freed once, after its last use; the chunked assembly across its chunk boundaries against sample-by-sample calls; a chain
whose link transforms are not the robot's frames refused before anything is derived from it.
"""

import ast
import inspect
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from armtraj import models
from armtraj import _dynamics_codegen as gen
from armtraj import dynamics
from armtraj.urdf import from_urdf
from armtraj.models import puma560
from armtraj.robot import Revolute, Robot
from test_codegen import live_codegen  # tests/lib: a shared helper

URDF = Path(__file__).parent.parent / "data" / "urdf"


@pytest.mark.parametrize("seed", range(5))
def test_link_parameters_are_the_parallel_axis_theorem(seed):
    rng = np.random.default_rng(seed)
    m, c = rng.uniform(0.1, 5.0), rng.normal(size=3)
    A = rng.normal(size=(3, 3))
    I_c = A @ A.T
    Jm, G = rng.uniform(0.0, 1e-3), rng.uniform(-100.0, 100.0)
    got = np.asarray(gen.link_parameters()(m, *c, I_c[0, 0], I_c[0, 1], I_c[0, 2], I_c[1, 1], I_c[1, 2], I_c[2, 2], Jm, G),
                     dtype=float).ravel()
    I_o = I_c + m * (c @ c * np.eye(3) - np.outer(c, c))
    want = [m, *(m * c), I_o[0, 0], I_o[0, 1], I_o[0, 2], I_o[1, 1], I_o[1, 2], I_o[2, 2], G**2 * Jm]
    np.testing.assert_allclose(got, want, rtol=1e-12)


def test_a_named_program_lambdifies_to_what_sympy_substitutes():
    """Intermediate names used by later ones and by the outputs, some shared: the straight-line code computes them."""
    x, y, z = args = sp.symbols("x y z", real=True)
    t1, t2, t3 = sp.symbols("dyn_t1 dyn_t2 dyn_t3", real=True)
    assignments = [(t1, sp.sin(x) * y + z**2), (t2, t1 * sp.cos(y) + t1**2), (t3, sp.exp(-t2**2) + t1 * x)]
    entries = [t3 * t2 + sp.sin(x) * y, t1 + t3, sp.Integer(2) * t2]
    f = gen.lambdify_program(args, entries, assignments)
    flat = [e.subs(t3, assignments[2][1]).subs(t2, assignments[1][1]).subs(t1, assignments[0][1]) for e in entries]
    for point in np.random.default_rng(3).uniform(-1.5, 1.5, (10, 3)):
        got = np.array(f(*point), dtype=float)
        want = np.array([float(e.subs(dict(zip(args, point)))) for e in flat])
        np.testing.assert_allclose(got, want, rtol=1e-12)


def _freed_after_last_use(source):
    """``(assigned, freed, outputs)`` names of a generated function, checking that each ``del`` follows the last read."""
    body = ast.parse(source).body[0].body
    assigned, freed = set(), set()
    for k, statement in enumerate(body):
        if isinstance(statement, ast.Delete):
            (name,) = (t.id for t in statement.targets)
            later = {node.id for s in body[k + 1:] for node in ast.walk(s) if isinstance(node, ast.Name)}
            assert name in assigned and name not in freed and name not in later, name
            freed.add(name)
        elif isinstance(statement, ast.Assign):
            assigned.add(statement.targets[0].id)
    outputs = {node.id for node in ast.walk(body[-1]) if isinstance(node, ast.Name)}
    return assigned, freed, outputs


def test_every_intermediate_is_freed_once_after_its_last_use():
    x, y, z = args = sp.symbols("x y z", real=True)
    t1, t2, t3 = sp.symbols("dyn_t1 dyn_t2 dyn_t3", real=True)
    assignments = [(t1, sp.sin(x) * y + z**2), (t2, t1 * sp.cos(y) + t1**2), (t3, sp.exp(-t2**2) + t1 * x)]
    f = gen.lambdify_program(args, [t3 * t2 + sp.sin(x) * y, sp.Integer(2) * t3], assignments)
    assigned, freed, outputs = _freed_after_last_use(inspect.getsource(f))
    assert {"dyn_t1", "dyn_t3"} <= assigned and "dyn_t1" in freed and "dyn_t3" in outputs
    assert freed == assigned - outputs


def test_the_mass_matrix_code_keeps_few_arrays_alive():
    """The Puma 560's generated M: every intermediate that is not an output freed, so at most a fraction live at once."""
    robot = puma560()
    raw = gen._generated(f"{gen._DERIVATION}|M|{robot._key}", lambda: gen._build(robot, "M"))
    source = inspect.getsource(raw)
    assigned, freed, outputs = _freed_after_last_use(source)
    assert freed == assigned - outputs
    live, peak = set(), 0
    for statement in ast.parse(source).body[0].body:
        if isinstance(statement, ast.Assign):
            live.add(statement.targets[0].id)
        elif isinstance(statement, ast.Delete):
            live -= {t.id for t in statement.targets}
        peak = max(peak, len(live))
    assert peak < len(assigned) / 3, (peak, len(assigned))


def test_chunked_assembly_agrees_with_one_sample_at_a_time_across_chunk_boundaries():
    robot = puma560()
    links = robot.inertials
    n, size = robot.n, 2 * gen._CHUNK + 3  # three chunks, the last one short
    rng = np.random.default_rng(9)
    q, qd, qdd = (rng.uniform(-2.0, 2.0, (size, n)) for _ in range(3))
    tau = dynamics.inverse_dynamics(robot, links, q, qd, qdd)
    Q = q[:15].reshape(3, 5, n)
    M = dynamics.mass_matrix(robot, links, Q)
    for k in (0, gen._CHUNK - 1, gen._CHUNK, 2 * gen._CHUNK, size - 1):
        np.testing.assert_allclose(tau[k], dynamics.inverse_dynamics(robot, links, q[k], qd[k], qdd[k]), rtol=1e-12,
                                   atol=1e-12 * np.abs(tau[k]).max())
    assert M.shape == (3, 5, n, n)
    np.testing.assert_allclose(M[1, 2], dynamics.mass_matrix(robot, links, Q[1, 2]), rtol=1e-12)


def _random_inertials(robot, rng):
    """Seeded random links: each a few point masses about its centre of mass (so its inertia is a body's)."""
    n = robot.n
    mass = rng.uniform(0.5, 5.0, n)
    r = rng.normal(size=(n, 4, 3)) * 0.1 * robot.scale  # four equal point masses per link, about the centre
    r -= r.mean(axis=1, keepdims=True)
    inertia = (mass[:, None, None] / 4) * (np.einsum("lki,lki->l", r, r)[:, None, None] * np.eye(3)
                                           - np.einsum("lki,lkj->lij", r, r))
    return dynamics.Inertials(mass=mass, com=rng.uniform(-0.2, 0.2, (n, 3)) * robot.scale, inertia=inertia)


#: The arms whose dynamics are checked on both paths: the URDFs (zeros folded into their code), the Puma 560 (the
#: Toolbox's inertials) and the paper's two arms (seeded random links: they carry none).
DYNAMIC_ARMS = ["ur5", "panda", "puma560", "articulated", "cartesian"]


@lru_cache(maxsize=None)
def _dynamic_arm(name):
    if name in ("ur5", "panda"):
        file, tip = {"ur5": ("ur5_robot.urdf", "tool0"), "panda": ("panda.urdf", "panda_link8")}[name]
        robot = from_urdf(URDF / file, tip=tip)
        return robot, robot.inertials
    robot = getattr(models, name)()
    return robot, robot.inertials or _random_inertials(robot, np.random.default_rng(len(name)))


def _every_dynamic(robot, links, q, qd, qdd):
    return (dynamics.inverse_dynamics(robot, links, q, qd, qdd), dynamics.mass_matrix(robot, links, q),
            dynamics.gravity(robot, links, q), dynamics.coriolis(robot, links, q, qd),
            dynamics.path_torque_coefficients(robot, links, q, qd, qdd))


@pytest.mark.parametrize("size", [1, 2, 19, 20, 21, 24, 25, 100])
@pytest.mark.parametrize("name", DYNAMIC_ARMS)
def test_the_dynamics_on_floats_and_on_arrays_agree_around_the_threshold(name, size, monkeypatch):
    # at most FLOAT_MAX samples the generated code runs on Python floats, sample by sample: the same IEEE operations
    # as numpy's on arrays (sin and cos from math rather than numpy); every function forced onto each path in turn
    robot, links = _dynamic_arm(name)
    rng = np.random.default_rng([size, DYNAMIC_ARMS.index(name)])
    q, qd, qdd = (rng.uniform(-2.0, 2.0, (size, robot.n)) for _ in range(3))
    live = live_codegen(robot)  # the _codegen the robot runs (not a copy pytest's doctests imported)
    monkeypatch.setitem(live, "FLOAT_MAX", 10**6)  # floats at any count
    floats = _every_dynamic(robot, links, q, qd, qdd)
    monkeypatch.setitem(live, "FLOAT_MAX", 0)  # arrays at any count
    for got, want in zip(floats, _every_dynamic(robot, links, q, qd, qdd)):
        assert got.shape == want.shape and got.strides == want.strides
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14 * np.abs(want).max())
    assert np.array_equal(floats[1], np.swapaxes(floats[1], -1, -2))  # M exactly symmetric on floats too
    # and the float path's torque coefficients give its own torques: tau = a s'' + b s'^2 + c, at s' = 1, s'' = 0
    _, b, c = np.moveaxis(floats[4], -2, 0)
    np.testing.assert_allclose(b + c, floats[0], rtol=1e-12, atol=1e-12 * np.abs(floats[0]).max())


def test_no_samples_give_empty_results():
    robot = puma560()
    z = np.zeros((0, robot.n))
    links = robot.inertials
    assert dynamics.inverse_dynamics(robot, links, z, z, z).shape == (0, robot.n)
    assert dynamics.mass_matrix(robot, links, z).shape == (0, robot.n, robot.n)
    assert dynamics.path_torque_coefficients(robot, links, z, z, z).shape == (0, 3, robot.n)


class _Reordered(Robot):
    """A robot whose link transforms are its own, in the wrong order: they do not multiply to its frames."""

    @property
    def link_transforms_sym(self) -> list:
        return list(reversed(super().link_transforms_sym))


def test_link_transforms_that_are_not_the_robots_frames_are_refused():
    arm = _Reordered([Revolute(a=1.0, alpha=np.pi / 2), Revolute(a=0.5, d=0.2)], name="reordered")
    links = dynamics.Inertials(mass=[1.0, 1.0], com=np.zeros((2, 3)), inertia=np.array([np.eye(3)] * 2))
    with pytest.raises(ValueError, match="'reordered': its link transforms do not multiply to its frames"):
        dynamics.gravity(arm, links, [0.1, 0.2])


@pytest.mark.parametrize("what", ["tau", "path", "M"])
def test_constants_folded_at_zero_give_the_generic_codes_results(what):
    # inertials with exact zeros (a URDF's centres of mass on an axis, diagonal inertias, no armature) and gravity
    # along z: the code with those zeros folded in (dynamics._function) against the generic code given the zeros
    robot = puma560()
    rng = np.random.default_rng(3)
    n = robot.n
    com = np.zeros((n, 3))
    com[:, 2] = rng.uniform(-0.2, 0.2, n)
    inertia = np.zeros((n, 3, 3))
    inertia[:, [0, 1, 2], [0, 1, 2]] = rng.uniform(0.2, 0.3, (n, 3))  # the triangle inequality holds
    links = dynamics.Inertials(mass=rng.uniform(0.5, 5.0, n), com=com, inertia=inertia)
    q, qd, qdd = (rng.uniform(-2.0, 2.0, (40, n)) for _ in range(3))
    arrays = {"tau": (q, qd, qdd), "path": (q, qd, qdd), "M": (q,)}[what]
    cols = [np.ascontiguousarray(c) for a in arrays for c in a.T]
    consts = ([] if what == "M" else [0.0, 0.0, -9.81]) + [*robot.params.values(), *links._parameters]
    zero = tuple(len(cols) + i for i, v in enumerate(consts) if v == 0)
    assert len(zero) > len(consts) // 3  # the zeros are there to fold
    folded = gen.robot_function(robot, what, zero)((40,), *cols, *consts)
    generic = gen.robot_function(robot, what)((40,), *cols, *consts)
    np.testing.assert_allclose(folded, generic, rtol=1e-13, atol=1e-13 * np.abs(generic).max())
    # fewer operations: the folded code is shorter
    assert len(inspect.getsource(gen._generated(f"{gen._DERIVATION}|{what}|{robot._key}|zero "
                                                f"{','.join(map(str, zero))}", None))) < \
        len(inspect.getsource(gen._generated(f"{gen._DERIVATION}|{what}|{robot._key}", None)))
