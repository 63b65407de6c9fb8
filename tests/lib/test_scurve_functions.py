"""The lambdified phase equations (armtraj.scurve.functions) against SymPy, and no SymPy at import."""

from __future__ import annotations

import numpy as np
import pytest


def test_lambdified_equals_sympy_at_seeded_points():
    """The plain-float functions (from the disk cache) against SymPy ``subs`` of armtraj.symbolic.scurve."""
    import sympy as sp

    from armtraj.symbolic import scurve as S

    from armtraj.scurve.functions import profile_functions

    F = profile_functions()
    fam = S.peak_family()
    rng = np.random.default_rng(44)
    for _ in range(8):
        s, m, dv, A, rJ, T = rng.uniform(0.1, 1), rng.uniform(-1, 1), rng.uniform(0, 1), *rng.uniform(0.2, 2, 2), rng.uniform(3, 6)
        Q = float(np.sqrt(s * s + dv))
        point = {S.s: s, S.Q: Q, S.R: s / Q, S.m: m, S.dv: dv, S.A: A, S.rJ: rJ, S.T: T, S.D: 0.3}
        for k, case in enumerate(S.CASES):
            expected = [float(sp.N(fam[case][name].subs(point))) for name in ("g", "dg", "tau", "dtau")]
            np.testing.assert_allclose(F.g[k](s, Q, s / Q, m, dv, A, rJ), expected, rtol=1e-12, atol=1e-14)
            expected = [float(sp.N(fam[case][name].subs(point))) for name in ("h", "dh", "tau", "dtau")]
            np.testing.assert_allclose(F.h[k](s, Q, s / Q, m, dv, A, rJ, T), expected, rtol=1e-12, atol=1e-14)
        for name, fn in (("g_y", F.g_y), ("h_y", F.h_y)):
            args = (m, dv, A, rJ, 0.3) if name == "g_y" else (m, dv, A, rJ, T, 0.3)
            expected = [float(sp.N(c.subs(point))) for c in fam[S.CASES[2]][name]]
            np.testing.assert_allclose(fn(*args), expected, rtol=1e-12, atol=1e-14)
        tau = T
        tj = F.slowed(tau, dv + 0.1, rJ)[0]  # t_j = alpha / J with tau = alpha / J + d_v / alpha
        alpha = tj * rJ**2
        assert alpha / rJ**2 + (dv + 0.1) / alpha == pytest.approx(tau, rel=1e-12)


def test_import_does_not_import_sympy():
    """SymPy runs only to fill the disk cache of generated code, never at import."""
    import subprocess
    import sys

    code = "import sys; import armtraj.scurve; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
