"""DH rows as data (armtraj.dh_rows): their checks, cache keys, position limits and what SymPy derives from them.

Seeded random rows: the key tells apart rows that differ in any entry by one ulp and not equal ones;
the chain joints of a table multiply to the product of its DH transforms (standard and modified),
against the independent numpy chain of armtraj.reference; position limits replaced, kept and
refused as the Limits say; and every refusal names the argument and what would be valid.
"""

import math

import numpy as np
import pytest
import sympy as sp

from armtraj import Limits
from armtraj.dh_rows import (
    AxisJoint,
    Prismatic,
    Revolute,
    _split_limits,
    chain_joints,
    check_convention,
    check_params,
    check_rows,
    row_key,
    row_length,
    symbolic_rows,
)
from armtraj.reference import chained_pose
from armtraj.robot import from_dh


def random_rows(seed: int, n: int = 4):
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(n):
        a, alpha, off = rng.uniform(-1, 1), rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1)
        rows.append(Prismatic(theta=rng.uniform(-np.pi, np.pi), a=a, alpha=alpha, offset=off) if i == 1
                    else Revolute(d=rng.uniform(-1, 1), a=a, alpha=alpha, offset=off))
    return rows


@pytest.mark.parametrize("seed", range(3))
def test_a_rows_key_changes_with_every_entry_by_one_ulp(seed):
    import dataclasses

    for r in random_rows(seed):
        key = row_key(r)
        assert row_key(dataclasses.replace(r)) == key
        assert row_key(dataclasses.replace(r, qlim=(-1.0, 1.0))) == key  # limits are not kinematics
        for f in (("theta", "a", "alpha", "offset") if r.joint == "P" else ("d", "a", "alpha", "offset")):
            other = dataclasses.replace(r, **{f: math.nextafter(getattr(r, f), math.inf)})
            assert row_key(other) != key, f
    assert row_key(Revolute(a=1.0)) != row_key(Prismatic(a=1.0))
    assert row_key(Revolute(a=sp.Symbol("l"))) != row_key(Revolute(a=sp.Symbol("m")))


@pytest.mark.parametrize("seed", range(3))
def test_the_chain_joints_multiply_to_the_tables_pose(seed):
    """Standard rows: the chain of dh_joint rows equals the numpy chain of the same table (armtraj.reference)."""
    rows = random_rows(seed)
    q = sp.symbols("q1:5", real=True)
    T = sp.eye(4)
    for j in chain_joints(rows, q):
        T = T * j.transform
    f = sp.lambdify(q, T, "numpy")
    arm = from_dh(rows)
    for qv in np.random.default_rng(10 + seed).uniform(-2, 2, (5, 4)):
        np.testing.assert_allclose(np.array(f(*qv), dtype=float), chained_pose(arm, qv), rtol=0, atol=1e-12)


def test_modified_rows_act_before_their_joint():
    """Craig: row i's a and alpha come before joint i: frame 2's origin is Tx(1) Rz(q1) Tx(2), whatever q2."""
    q = sp.symbols("q1:3", real=True)
    joints = chain_joints([Revolute(a=1.0), Revolute(a=2.0)], q, convention="modified")
    T = joints[0].transform * joints[1].transform
    at = {q[0]: 0.4, q[1]: -0.3}
    p = np.array(T[:3, 3].subs(at).evalf(), dtype=float).ravel()
    np.testing.assert_allclose(p, [1.0 + 2.0 * math.cos(0.4), 2.0 * math.sin(0.4), 0.0], rtol=1e-14)


def test_quarter_turns_are_exact_in_the_derivation():
    (r,) = symbolic_rows([Revolute(alpha=np.pi / 2 + 1e-14, offset=-np.pi)], [sp.Symbol("q")])
    assert r.alpha == sp.pi / 2 and r.theta == sp.Symbol("q") - sp.pi
    (r,) = symbolic_rows([Revolute(alpha=0.3)], [sp.Symbol("q")])
    assert r.alpha == sp.Float(0.3)


def test_position_limits_are_replaced_kept_or_refused():
    rows = (Revolute(a=1.0, qlim=(-1.0, 1.0)), Revolute(a=1.0))
    new, rates = _split_limits(rows, Limits(q_min=[-2.0, -0.5], q_max=[2.0, 0.5], vmax=[1.0, 2.0], n_axes=2))
    assert [r.qlim for r in new] == [(-2.0, 2.0), (-0.5, 0.5)]
    np.testing.assert_array_equal(rates.vmax, [1.0, 2.0])
    assert rates.q_min is None and rates.q_max is None  # the positions went into the rows
    kept, none = _split_limits(rows, {"effort": 3.0})
    assert kept == rows and none.effort.tolist() == [3.0, 3.0]
    opened, _ = _split_limits(rows, Limits(q_min=[-np.inf, -np.inf], q_max=[np.inf, np.inf], n_axes=2))
    assert [r.qlim for r in opened] == [None, None]
    with pytest.raises(ValueError, match="joint 2 would have q_min = -1 and q_max = inf.*not one-sided"):
        _split_limits(rows, Limits(q_min=[-1.0, -1.0], n_axes=2))
    with pytest.raises(ValueError, match="limits has 3 joints but the rows have 2"):
        _split_limits(rows, Limits(vmax=[1.0, 1.0, 1.0], n_axes=3))
    with pytest.raises(ValueError, match=r"unknown field\(s\) \['speed'\]"):
        _split_limits(rows, {"speed": 1.0})


def test_a_rows_length_counts_its_lengths_and_its_stroke():
    assert row_length(Revolute(d=-0.3, a=0.4), float) == pytest.approx(0.7, rel=1e-15)
    assert row_length(Prismatic(a=0.2, offset=0.1, qlim=(0.0, 0.5)), float) == pytest.approx(0.8, rel=1e-15)
    T = np.eye(4)
    T[:3, 3] = [0.3, 0.0, 0.4]
    assert row_length(AxisJoint(T, (0.0, 0.0, 1.0)), float) == pytest.approx(0.5, rel=1e-15)


@pytest.mark.parametrize("make, match", [
    (lambda: Revolute(a=float("nan")), "Revolute.a must be finite"),
    (lambda: Revolute(d="0.3"), "Revolute.d must be a number"),
    (lambda: Prismatic(qlim=(0.5, 0.1)), r"Prismatic.qlim must be None or \(lower, upper\) with finite lower < upper"),
    (lambda: Revolute(alpha=sp.I), "Revolute.alpha must be real"),
    (lambda: check_rows([]), "at least one joint"),
    (lambda: check_rows([Revolute(), "row"]), r"rows\[1\] must be an armtraj.Revolute"),
    (lambda: check_rows([Revolute(), AxisJoint(np.eye(4), (0.0, 0.0, 1.0))]), "not a mix"),
    (lambda: check_convention("craig", (Revolute(),)), r"convention must be one of \['standard', 'modified'\]"),
    (lambda: check_params([Revolute(a=sp.Symbol("l"))], {}), r"missing \['l'\]"),
    (lambda: check_params([Revolute(a=sp.Symbol("l"))], {"l": 1.0, "m": 2.0}), "names 'm', which no row uses"),
])
def test_refusals_name_the_argument(make, match):
    with pytest.raises(ValueError, match=match):
        make()
