"""The SymPy kinematics of a DH table (armtraj.symbolic.kinematics), checked against numpy and finite differences.

At seeded random joint values: a DH row's transform is numpy's product Rz(theta) Tz(d) Tx(a) Rx(alpha);
``transforms`` chains the rows and ``chain`` (unsimplified) gives the same poses; ``position`` is the fourth
column of the last transform; ``linear_jacobian`` and ``geometric_jacobian`` equal central finite differences
of the lambdified position (and, for the angular rows, of the lambdified rotation: omega^ = dR/dt R^T);
``jacobian_rate`` equals the finite-difference rate of J along a straight motion q + t qd. And the refusal.
"""

import functools

import numpy as np
import pytest
import sympy as sp

from armtraj.symbolic import kinematics as symbolic_kinematics
from armtraj.symbolic.kinematics import DHRow

q1, q2, q3 = QS = sp.symbols("q1 q2 q3", real=True)
QD = sp.symbols("qd1 qd2 qd3", real=True)

# an RPR arm with offsets and twists, lengths in metres: every DH parameter non-trivial somewhere
DH = (
    DHRow(q1, sp.Rational(3, 10), sp.Rational(1, 10), sp.pi / 2, "R"),
    DHRow(sp.Rational(1, 5), q2, sp.Rational(1, 4), -sp.pi / 2, "P"),
    DHRow(q3, sp.Rational(1, 20), sp.Rational(2, 5), 0, "R"),
)


def _rot(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    if axis == "z":
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    else:
        R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    T = np.eye(4)
    T[:3, :3] = R
    return T


def _trans(axis, dist):
    T = np.eye(4)
    T["xyz".index(axis), 3] = dist
    return T


def _numpy_row(theta, d, a, alpha):
    return _rot("z", theta) @ _trans("z", d) @ _trans("x", a) @ _rot("x", alpha)


@functools.lru_cache(maxsize=None)
def _transforms():
    return tuple(symbolic_kinematics.transforms(DH))


@functools.lru_cache(maxsize=None)
def _linear_jacobian():
    return symbolic_kinematics.linear_jacobian(DH)


def _numeric(expr, syms=QS):
    return sp.lambdify(syms, expr, "numpy")


def _points(n=5, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, size=(n, 3)) * np.array([1, 0.2, 1])  # q2 is a length, |q2| < 0.63 m


def _fd(f, q, h=1e-6):
    """Central difference of f (array-valued) in each coordinate of q: shape f(q).shape + (len(q),)."""
    cols = []
    for k in range(len(q)):
        e = np.zeros(len(q))
        e[k] = h
        cols.append((np.asarray(f(*(q + e)), float) - np.asarray(f(*(q - e)), float)) / (2 * h))
    return np.stack(cols, axis=-1)


def test_dh_transform_is_the_numpy_product_of_its_four_factors():
    rng = np.random.default_rng(1)
    th, d, a, al = sp.symbols("theta d a alpha", real=True)
    f = _numeric(symbolic_kinematics.dh_transform(DHRow(th, d, a, al, "R")), (th, d, a, al))
    for _ in range(10):
        p = rng.uniform(-3, 3, size=4)
        np.testing.assert_allclose(np.asarray(f(*p), float), _numpy_row(*p), rtol=1e-12, atol=1e-12)


def test_transforms_chain_the_rows_and_equal_the_unsimplified_chain():
    ts = _transforms()
    frames, tool = symbolic_kinematics.chain(DH)
    assert len(ts) == len(frames) == len(DH) + 1
    assert ts[0] == sp.eye(4)
    fs = [_numeric(t) for t in ts]
    gs = [_numeric(t) for t in frames]
    ft = _numeric(tool)
    for q in _points():
        expected = np.eye(4)
        rows = [(q[0], 0.3, 0.1, np.pi / 2), (0.2, q[1], 0.25, -np.pi / 2), (q[2], 0.05, 0.4, 0.0)]
        for i, row in enumerate(rows):
            expected = expected @ _numpy_row(*row)
            np.testing.assert_allclose(np.asarray(fs[i + 1](*q), float), expected, atol=1e-12)
            np.testing.assert_allclose(np.asarray(gs[i + 1](*q), float), expected, atol=1e-12)
        np.testing.assert_allclose(np.asarray(ft(*q), float), expected, atol=1e-12)


def test_chain_applies_base_before_and_tool_after():
    rng = np.random.default_rng(2)
    base_np = _rot("z", 0.7) @ _trans("x", 0.5) @ _rot("x", -0.4)
    tool_np = _trans("z", 0.12) @ _rot("z", 1.1)
    frames, tool = symbolic_kinematics.chain(DH, base=sp.Matrix(base_np), tool=sp.Matrix(tool_np))
    plain, plain_tool = symbolic_kinematics.chain(DH)
    f, g = _numeric(tool), _numeric(plain_tool)
    f0 = _numeric(frames[0], ())
    np.testing.assert_allclose(np.asarray(f0(), float), base_np, atol=1e-12)
    for q in rng.uniform(-1, 1, size=(4, 3)):
        np.testing.assert_allclose(np.asarray(f(*q), float), base_np @ np.asarray(g(*q), float) @ tool_np, atol=1e-12)


def test_position_is_the_last_transforms_translation():
    pos = symbolic_kinematics.position(DH)
    assert pos.shape == (3, 1)
    f, T = _numeric(pos), _numeric(_transforms()[-1])
    for q in _points(seed=3):
        np.testing.assert_allclose(np.asarray(f(*q), float).ravel(), np.asarray(T(*q), float)[:3, 3], atol=1e-12)


def test_linear_jacobian_is_the_derivative_of_the_position():
    J = _linear_jacobian()
    assert J.shape == (3, 3)
    fJ, fp = _numeric(J), _numeric(symbolic_kinematics.position(DH))
    for q in _points(seed=4):
        num = _fd(lambda *x: np.asarray(fp(*x), float).ravel(), q)
        Jq = np.asarray(fJ(*q), float)
        np.testing.assert_allclose(Jq, num, rtol=1e-7, atol=1e-8 * np.abs(Jq).max())


def test_linear_jacobian_prismatic_column_is_the_previous_z_axis():
    J = _linear_jacobian()
    z1 = _transforms()[1][:3, 2]
    assert (J[:, 1] - z1).applyfunc(sp.simplify) == sp.zeros(3, 1)


def test_geometric_jacobian_linear_rows_and_angular_rows():
    tool_np = _trans("x", 0.07) @ _trans("z", 0.1)
    frames, tool = symbolic_kinematics.chain(DH, tool=sp.Matrix(tool_np))
    J6 = symbolic_kinematics.geometric_jacobian(DH, frames, tool)
    assert J6.shape == (6, 3)
    fJ, fT = _numeric(J6), _numeric(tool)
    for q in _points(seed=5):
        Jq = np.asarray(fJ(*q), float)
        dT = _fd(lambda *x: np.asarray(fT(*x), float), q)  # 4 x 4 x n
        R = np.asarray(fT(*q), float)[:3, :3]
        np.testing.assert_allclose(Jq[:3], dT[:3, 3, :], rtol=1e-7, atol=1e-8)
        for k in range(3):
            W = dT[:3, :3, k] @ R.T  # skew(omega_k)
            np.testing.assert_allclose(W, -W.T, atol=1e-7)
            np.testing.assert_allclose(Jq[3:, k], [W[2, 1], W[0, 2], W[1, 0]], rtol=1e-7, atol=1e-8)
    # the prismatic joint adds no angular velocity
    assert J6[3:, 1] == sp.zeros(3, 1)


def test_geometric_jacobian_without_tool_has_the_linear_jacobians_rows():
    frames, tool = symbolic_kinematics.chain(DH)
    J6 = _numeric(symbolic_kinematics.geometric_jacobian(DH, frames, tool))
    Jv = _numeric(_linear_jacobian())
    for q in _points(seed=6):
        np.testing.assert_allclose(np.asarray(J6(*q), float)[:3], np.asarray(Jv(*q), float), atol=1e-12)


def test_jacobian_rate_is_the_time_derivative_along_a_straight_motion():
    J = _linear_jacobian()
    Jd = symbolic_kinematics.jacobian_rate(J, QS, QD)
    assert Jd.shape == J.shape
    fJ, fJd = _numeric(J), _numeric(Jd, QS + QD)
    rng = np.random.default_rng(7)
    h = 1e-6
    for q in _points(seed=7):
        qd = rng.uniform(-2, 2, size=3)
        num = (np.asarray(fJ(*(q + h * qd)), float) - np.asarray(fJ(*(q - h * qd)), float)) / (2 * h)
        got = np.asarray(fJd(*q, *qd), float)
        np.testing.assert_allclose(got, num, rtol=1e-6, atol=1e-7 * np.abs(got).max())
    # linear in qd: at rest the rate vanishes
    assert Jd.subs({s: 0 for s in QD}) == sp.zeros(*J.shape)


def test_dh_row_refuses_an_unknown_joint_kind():
    with pytest.raises(ValueError, match="joint must be 'R' or 'P'"):
        DHRow(q1, 0, 1, 0, "S")
