"""The symbolic dynamics (armtraj.symbolic.dynamics): the composite-rigid-body mass matrix against Newton-Euler.

- exactly, symbolic in every inertial parameter, for a spatial two-joint arm (SymPyBotics' way:
  the difference simplifies to zero);
- at seeded random points for random chains of URDF-like joints (origins with a random rotation
  and offset, random axes, revolute and prismatic, a constant transform after the joint as a
  DH row has), random bodies: ``composite_rigid_body`` against the columns of ``newton_euler``
  with ``qd = 0``, no gravity and ``qdd = e_j``;
- :func:`parent_screw` is the moving-frame screw carried into the parent frame, at any ``q``.
"""

import numpy as np
import pytest
import sympy as sp

from armtraj.symbolic.chain import ChainJoint, origin_transform
from armtraj.symbolic.dynamics import (
    LinkInertia,
    composite_rigid_body,
    joint_screw,
    link_symbols,
    newton_euler,
    parent_screw,
    standard_parameters,
)


def newton_euler_columns(links, qs, inertias):
    """``M`` column by column: the torques of unit joint acceleration at rest, without gravity."""
    n = len(links)
    screws = [joint_screw(A, q) for A, q in zip(links, qs)]
    zeros = [sp.Integer(0)] * n
    columns = [newton_euler(links, screws, zeros, [sp.Integer(int(k == j)) for k in range(n)], sp.zeros(3, 1), inertias)
               for j in range(n)]
    return sp.Matrix(n, n, lambda i, j: columns[j][i])


def crba(links, qs, inertias):
    return sp.Matrix(composite_rigid_body(links, [parent_screw(A, q) for A, q in zip(links, qs)], inertias))


def random_joint(rng, k, q):
    """A joint whose origin is a random rotation and offset, about or along a random unit axis, then a random post."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)

    def transform():
        return origin_transform([sp.Float(x) for x in rng.uniform(-0.5, 0.5, 3)],
                                [sp.Float(x) for x in rng.uniform(-np.pi, np.pi, 3)])

    return ChainJoint(transform(), tuple(sp.Float(a) for a in axis), "P" if k == 2 else "R", q, post=transform())


def random_body(rng):
    A = rng.normal(size=(3, 3))
    I_c = A @ A.T / 10
    m, h, I_o, Ja = standard_parameters(sp.Float(rng.uniform(0.2, 5.0)), sp.Matrix(rng.uniform(-0.3, 0.3, 3)),
                                        sp.Matrix(I_c), sp.Float(rng.uniform(0, 1e-3)), sp.Float(rng.uniform(-50, 50)))
    return LinkInertia(m, h, I_o, Ja)


def test_crba_equals_newton_euler_exactly_in_every_inertial_parameter():
    q1, q2, a, d = sp.symbols("q1 q2 a d", real=True)
    twist = sp.Matrix([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # Rx(pi/2), exact
    joints = (ChainJoint(sp.eye(4), (0, 0, 1), "R", q1, post=origin_transform((a, 0, d), (0, 0, 0)) * twist),
              ChainJoint(sp.eye(4), (0, 0, 1), "R", q2, post=origin_transform((a, 0, 0), (0, 0, 0))))
    links = [j.transform for j in joints]
    inertias = link_symbols(2)
    difference = crba(links, (q1, q2), inertias) - newton_euler_columns(links, (q1, q2), inertias)
    assert difference.applyfunc(lambda e: sp.simplify(sp.expand(e))) == sp.zeros(2, 2)


@pytest.mark.parametrize("seed", range(3))
def test_crba_equals_newton_euler_on_random_chains(seed):
    rng = np.random.default_rng(seed)
    n = 4
    qs = sp.symbols(f"q1:{n + 1}", real=True)
    joints = [random_joint(rng, k, q) for k, q in enumerate(qs)]
    inertias = [random_body(rng) for _ in range(n)]
    symbolic = [j.transform for j in joints]
    screws = [parent_screw(A, q) for A, q in zip(symbolic, qs)]  # constant: taken from the symbolic transforms
    for point in rng.uniform(-np.pi, np.pi, (3, n)):
        at = dict(zip(qs, (sp.Float(x) for x in point)))
        links = [A.xreplace(at).evalf() for A in symbolic]
        ours = np.array(sp.Matrix(composite_rigid_body(links, screws, inertias)).evalf(), dtype=float)
        moving = [joint_screw(A, q) for A, q in zip(symbolic, qs)]
        columns = [newton_euler(links, moving, [0] * n, [int(k == j) for k in range(n)], sp.zeros(3, 1), inertias)
                   for j in range(n)]
        theirs = np.array([[float(columns[j][i]) for j in range(n)] for i in range(n)])
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12 * np.abs(theirs).max())
        assert np.array_equal(ours, ours.T)
        assert np.linalg.eigvalsh(ours).min() > 0


@pytest.mark.parametrize("seed", range(3))
def test_parent_screw_is_the_moving_screw_carried_into_the_parent_frame(seed):
    rng = np.random.default_rng(seed)
    q = sp.Symbol("q", real=True)
    for k in (0, 2):  # revolute, prismatic
        A = random_joint(rng, k, q).transform
        s, u = (np.array(v, dtype=float).ravel() for v in parent_screw(A, q))
        s_b, u_b = (np.array(v, dtype=float).ravel() for v in joint_screw(A, q))
        for value in rng.uniform(-np.pi, np.pi, 3):
            T = np.array(A.xreplace({q: sp.Float(value)}).evalf(), dtype=float)
            R, p = T[:3, :3], T[:3, 3]
            np.testing.assert_allclose(s, R @ s_b, atol=1e-12)
            np.testing.assert_allclose(u, R @ u_b + np.cross(p, R @ s_b), atol=1e-12)
        assert np.isclose(np.linalg.norm(s if k == 0 else u), 1.0, rtol=1e-12)
