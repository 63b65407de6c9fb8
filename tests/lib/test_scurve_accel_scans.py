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
