"""The scans of the boundary-acceleration steps (armtraj.scurve.accel_scans): grids, brackets and roots."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.limits import check_motion
from armtraj.scurve import scurve


@pytest.mark.parametrize("T", [*np.linspace(2.3, 2.7, 41), 2.4959903121676073])
def test_a_synchronised_duration_next_to_a_familys_feasible_edge(T):
    # make fuzz (scurve/scaled, axis 1 of a 4-axis problem): ending at af = -amax, some durations in [2.3, 2.7] s
    # (Ruckig's 2.49599 s among them) had step 2's root between the edge of a family's feasible range and the first
    # grid point inside it; every duration there now gets its profile, which ends in its target state
    P = dict(p0=[-5.006983715197776], pf=[-6.120918333001686], vmax=7.601856763790147, amax=1.627463874228414,
             jmax=3.611592162531275, v0=[-1.6866353493194852], vf=[0.06781878079973616], a0=[0.0],
             af=[-1.627463874228414])
    traj = scurve(**P, min_duration=T)
    assert traj.tf == pytest.approx(T, rel=1e-12)
    check = check_motion(traj, start=(P["p0"], P["v0"], P["a0"]), target=(P["pf"], P["vf"], P["af"]),
                         vmax=P["vmax"], amax=P["amax"], jmax=P["jmax"], state_rtol=1e-8, limit_rtol=1e-12)
    assert check.ok, str(check)


def test_roots_of_finds_every_sign_change_to_the_last_bit():
    # a seeded cubic with three known roots in the interval (and one with a root at a grid point): every root,
    # refined to adjacent floats (the residual's sign changes across it), against numpy's roots
    from armtraj.scurve.accel_scans import real_quadratic_roots, refine_root, roots_of, scan_grid

    rng = np.random.default_rng(331)
    for _ in range(40):
        r = np.sort(rng.uniform(-1.0, 1.0, 3))
        if np.min(np.diff(r)) < 0.1:  # (roots closer than the grid spacing, ~0.05 mid-interval, may pair up)
            continue
        c = np.poly(r) * rng.uniform(0.5, 2.0)

        def f(x, c=c):
            return float(np.polyval(c, x))

        got = roots_of(f, -1.0, 1.0)
        assert len(got) == 3
        for x, want in zip(got, r):
            assert x == pytest.approx(want, abs=1e-12)
            lo, hi = np.nextafter(x, -2.0), np.nextafter(x, 2.0)
            assert f(x) == 0.0 or f(lo) * f(hi) <= 0.0 or abs(f(x)) <= 8 * np.spacing(np.abs(c).sum())
        a, b = r[0] - 0.3, 0.5 * (r[0] + r[1])  # a bracket of the first root alone
        if f(a) * f(b) < 0:
            assert refine_root(f, a, b, f(a), f(b)) == pytest.approx(r[0], abs=1e-12)
        q = rng.normal(0, 1, 3)
        want = np.sort(np.roots(q).real[np.abs(np.roots(q).imag) < 1e-12])
        assert np.allclose(np.sort(real_quadratic_roots(*q)), want, rtol=1e-10, atol=1e-12)
    xs = scan_grid(-2.0, 3.0, 64, anchors=[0.5, 7.0])
    assert xs[0] == -2.0 and xs[-1] == 3.0 and np.all(np.diff(xs) > 0) and 0.5 in xs
    assert roots_of(lambda x: x - 0.25, 0.0, 1.0, anchors=[0.25]) == [0.25]  # on a grid point: exactly


def test_the_batched_grids_are_the_grids_of_each_interval():
    # scan_grids (the cruise scans of every held axis at once) gives each interval the points scan_grid gives it, in
    # order and without repeats: random intervals at scales 1e-3 to 1e3, anchors inside, outside, on the ends,
    # repeated, and none at all
    from armtraj.scurve.accel_scans import scan_grid, scan_grids

    rng = np.random.default_rng(41)
    for _ in range(30):
        R = int(rng.integers(1, 6))
        V = 10.0 ** rng.uniform(-3, 3, R)
        anchors = []
        for r in range(R):
            inside = list(rng.uniform(-V[r], V[r], int(rng.integers(0, 7))))
            extra = [V[r], -V[r], 3.0 * V[r]] + inside[:1]  # the ends, one outside, one repeated
            anchors.append(inside + (extra if rng.random() < 0.7 else []))
        xs, lens = scan_grids(-V, V, 96, anchors)
        want = [scan_grid(-v, v, 96, a) for v, a in zip(V, anchors)]
        assert lens.tolist() == [len(g) for g in want]
        assert xs.tolist() == np.concatenate(want).tolist()
        for r, g in enumerate(np.split(xs, np.cumsum(lens)[:-1])):
            assert g[0] == -V[r] and g[-1] == V[r] and np.all(np.diff(g) > 0)
