"""The motion from the axes' phases (armtraj.scurve.assemble): the common breakpoints, each piece's cubic, and the
check of the coefficients as written, which refuses a motion that misses its target or breaks a limit."""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.scurve.accel_profiles import integrate
from armtraj.scurve.assemble import JERK_ORDER, NotCovered, assemble, check_axis, jerk_order


def _rest_to_rest(rng):
    """One axis' seven phases rest to rest (jerk +-J, holds at +-A and a cruise at V), and its distance, exactly."""
    V, A, J = 10.0 ** rng.uniform(-1, 1, 3)
    tj = min(A / J, np.sqrt(V / J))  # the jerk phases end at A, or at V without a hold
    tc = max(V / (J * tj) - tj, 0.0)
    phases = [tj, tc, tj, float(rng.uniform(0.0, 3.0)), tj, tc, tj]
    D = integrate(0.0, 0.0, 0.0, list(zip(jerk_order(J), phases)))[0]
    return phases, D, V, A, J


def _spec(phases, D, V, A, J, p0=0.0):
    return (phases, jerk_order(J), p0, 0.0, 0.0, D, V, A, J, sum(phases), 0.0, 0.0)


def test_pieces_are_the_phases_and_end_in_the_target_state():
    # several axes of one duration: the breakpoints are the union of their phase starts (from t0), every piece of
    # every axis has the jerk of the phase it lies in, and the motion ends in (p0 + D, 0, 0) within the check's
    # tolerance, evaluated from the coefficients as written
    rng = np.random.default_rng(311)
    for _ in range(30):
        n = int(rng.integers(1, 4))
        axes = [_rest_to_rest(rng) for _ in range(n)]
        T = max(sum(ph) for ph, *_ in axes)
        specs = []
        for ph, D, V, A, J in axes:
            ph = list(ph)
            ph[3] += T - sum(ph)  # every axis as long: a longer cruise (the same distance plus V times it)
            specs.append(_spec(ph, integrate(0.0, 0.0, 0.0, list(zip(jerk_order(J), ph)))[0], V, A, J, p0=1.5))
        t0 = float(rng.uniform(-10, 10))
        breaks, local = assemble(specs, T, t0)
        starts = sorted({float(t) for spec in specs for t in np.cumsum([0.0] + spec[0][:-1])[np.array(spec[0]) > 0]})
        kept = []  # pieces shorter than the resolution of the absolute time merge into their neighbour
        for t in starts:
            if t0 + t < t0 + T and (not kept or t0 + t > t0 + kept[-1]):
                kept.append(t)
        starts = kept
        assert len(breaks) - 1 == len(starts) and breaks[0] == t0 and breaks[-1] == t0 + T
        np.testing.assert_allclose(np.array(breaks[:-1]) - t0, starts, rtol=0, atol=1e-9 * T)
        mids = 0.5 * (np.array(breaks[1:]) + breaks[:-1]) - t0
        for i, spec in enumerate(specs):
            ends = np.cumsum(spec[0])
            phase = np.minimum(np.searchsorted(ends, mids, side="right"), 6)
            wide = np.diff(breaks) > 1e-9 * T  # (a piece within rounding of a phase end may take either phase)
            np.testing.assert_allclose(6 * local[wide, i, 0], (np.array(JERK_ORDER)[phase] * spec[8])[wide], rtol=1e-9)
            w = np.diff(breaks)[-1]
            c3, c2, c1, c0 = local[-1, i]
            end = (c0 + w * (c1 + w * (c2 + w * c3)), c1 + w * (2 * c2 + 3 * w * c3), 2 * c2 + 6 * w * c3)
            assert end == pytest.approx((1.5 + spec[5], 0.0, 0.0), abs=1e-9 * (abs(spec[5]) + 1.5 + spec[6] * T))


def test_a_motion_that_misses_or_breaks_a_limit_is_refused():
    # the check reads the coefficients as written: a distance the phases do not cover, or a limit below the peak
    # they reach, is a NotCovered error (never a returned motion); check_axis names what fails
    rng = np.random.default_rng(312)
    for _ in range(20):
        ph, D, V, A, J = _rest_to_rest(rng)
        T = sum(ph)
        breaks, local = assemble([_spec(ph, D, V, A, J)], T, 0.0)
        out = local[:, 0, :].ravel().tolist()
        widths = np.diff(breaks).tolist()
        assert check_axis(out, 0, widths, 0.0, 0.0, 0.0, D, 0.0, 0.0, V, A, J, abs(D) + V * T) is None
        with pytest.raises(NotCovered, match="fails its check"):
            assemble([_spec(ph, D * (1 + 1e-6), V, A, J)], T, 0.0)
        with pytest.raises(NotCovered, match="fails its check"):
            assemble([_spec(ph, D, V * (1 - 1e-6), A, J)], T, 0.0)
        assert "end state misses" in check_axis(out, 0, widths, 0.0, 0.0, 0.0, D * 1.01, 0.0, 0.0, V, A, J, abs(D))
        assert "jerk" in check_axis(out, 0, widths, 0.0, 0.0, 0.0, D, 0.0, 0.0, V, A, J * 0.99, abs(D))
