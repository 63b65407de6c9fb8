"""Step 1 with boundary accelerations (armtraj.scurve.accel_step1): its batched scans give the scalar profiles'
floats."""

from __future__ import annotations

import numpy as np


def test_scans_batched_give_the_scalar_profiles_floats():
    """The scans of armtraj.scurve.accel_step1 and accel_step2 integrate their grids in numpy batches; those must be the scalar profiles'
    floats exactly (the same brackets, so the same roots), at seeded random knots and cruise velocities."""
    from armtraj.scurve.accel_profiles import fastest_state_change, integrate, positions_after
    from armtraj.scurve.accel_step1 import three_ramps, three_ramps_np
    from armtraj.scurve.accel_step2 import cruise_scans

    rng = np.random.default_rng(211)
    for _ in range(100):
        A, J, V = 10.0 ** rng.uniform(-2, 2, 3)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-A, A, 2)
        D, T = rng.normal(0, V * 3), rng.uniform(0, 10)
        C = J * (vf - v0) + 0.5 * (a0 * a0 - af * af)
        fam, sgn, x = rng.integers(0, 3, 40).astype(float), rng.choice([-1.0, 1.0], 40), rng.uniform(-A, A, 40)
        p, none = positions_after(v0, a0, three_ramps_np(fam, x, sgn, C, v0, a0, vf, af, A, J))
        want = [integrate(0.0, v0, a0, three_ramps(int(f), float(xk), float(s), C, v0, a0, vf, af, A, J))[0]
                for f, xk, s in zip(fam, x, sgn)]
        assert not none.any() and p.tolist() == want
        xs, fs, _ = cruise_scans([(D, v0, a0, vf, af, V, A, J, T, [])])[0]
        for vc, f in zip(xs, fs):
            c1, c2 = fastest_state_change(v0, a0, vc, 0.0, A, J), fastest_state_change(vc, 0.0, vf, af, A, J)
            t4 = None if c1 is None or c2 is None else T - sum(t for _, t in c1) - sum(t for _, t in c2)
            if t4 is None or t4 < 0.0:
                assert f == 0.0
            else:
                assert f == integrate(0.0, v0, a0, c1 + [(0.0, t4)] + c2)[0] - D
