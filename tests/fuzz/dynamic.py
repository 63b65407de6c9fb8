"""Torque- and tool-speed-limited time-optimal problems for the fuzzing harness (issue 20), each motion checked whole.

A problem: a clamped cubic spline through 3-6 random waypoints near the UR5's or the Panda's nominal posture (from
their URDFs in ``tests/data/urdf``), the maker's joint velocity limits, accelerations U(5, 40) rad/s^2 per joint,
the torques limited to U(0.3, 1) of the maker's effort (at least 1.3 times the path's largest gravity load) and, on
half of them, the tool's speed to U(0.2, 2) m/s; a uniform grid of U{60..400} points, or (one in ten) the automatic
one. The checks: the start and end on the path's ends at rest; position and velocity continuous across every grid
time; the joint velocity and acceleration limits from the closed-form extrema in ``s`` between grid points and knots (the harness's ``exact_ratios``); the torques and the
tool's speed (1e-9 relative) from the robot's inverse dynamics and Jacobian on ``SAMPLES + 1`` samples equally
spaced in ``s`` across every grid interval (its ends read one-sided); the duration within 0.5 % of toppra's
``JointTorqueConstraint`` (and a tool-speed bound in its own form) on the same grid (1000 points for the automatic
one), unless toppra's own motion exceeds a limit by more than ``HOLDS`` there.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

import armtraj
from draws import ARMS, binding_effort, chord_spline  # name: (file, tip, nominal posture); tests/fuzz is on the path (the script's folder, pytest's pythonpath)

URDF = Path(__file__).resolve().parents[1] / "data" / "urdf"
#: Samples per grid interval of the torque and tool-speed checks (both ends too).
SAMPLES = 40
#: The limits' tolerance (relative), and how far toppra's motion may exceed a limit to count as a reference.
LIMIT_RTOL, HOLDS, TOPPRA_RTOL = 1e-9, 1e-3, 5e-3


@lru_cache(maxsize=None)
def robot(name: str):
    file, tip, _ = ARMS[name]
    return armtraj.from_urdf(URDF / file, tip=tip)


def problem(rng: np.random.Generator) -> dict:
    """One torque- (and tool-speed-) limited problem (module docstring), as JSON-ready lists."""
    name = "ur5" if rng.random() < 0.5 else "panda"
    arm, home = robot(name), np.asarray(ARMS[name][2])
    m, spread = int(rng.integers(3, 7)), float(rng.uniform(0.2, 0.7))
    pts = home + rng.uniform(-spread, spread, (m, arm.n))
    p = {"arm": name, "points": pts.tolist(), "amax": rng.uniform(5.0, 40.0, arm.n).tolist()}
    p["effort"] = binding_effort(arm, chord_spline(pts), rng.uniform(0.3, 1.0)).tolist()
    p["tool_speed"] = float(rng.uniform(0.2, 2.0)) if rng.random() < 0.5 else None
    p["n_grid"] = None if rng.random() < 0.1 else int(rng.integers(60, 401))
    return p


def _dynamic_excess(arm, q, qd, qdd, effort, tool):
    """The largest ratios to the torque and tool-speed limits at the states: ``(torque, tool or None)``."""
    torque = float((np.abs(arm.inverse_dynamics(q, qd, qdd)) / effort).max())
    if tool is None:
        return torque, None
    v = np.einsum("kij,kj->ki", arm.geometric_jacobian(q)[:, :3], qd)
    return torque, float(np.sqrt((v * v).sum(axis=1)).max() / tool)


def run(p, exact_ratios, interval_states, path_pieces, state_rtol):
    """Plan and check one problem: ``(failures, measures)``."""
    from armtraj.timing import toppra_reference

    arm, path = robot(p["arm"]), chord_spline(p["points"])
    vmax, amax, effort = arm.limits.vmax, np.asarray(p["amax"]), np.asarray(p["effort"])
    tool = None if p["tool_speed"] is None else (p["tool_speed"], None)
    kw = dict(robot=arm, effort=effort, tool_speed=tool)
    timed = armtraj.time_optimal(path, vmax, amax, n_grid=p["n_grid"], **kw)
    failures = []
    for name, (ratio, at) in zip(("velocity", "acceleration"), exact_ratios(timed, path_pieces(path), vmax, amax)):
        if ratio.max() > 1 + LIMIT_RTOL:
            failures.append(f"{name} limit exceeded on axis {int(np.argmax(ratio))}: ratio {ratio.max():.9g}")
    # continuity: the motion's position and velocity either side of every grid time (1e-12 of the duration
    # apart), the same to 1e-9 of the path's size and of vmax (s' is continuous; the spline's q' is)
    tg = timed.times[1:-1]
    eps = 1e-12 * timed.tf
    (ql, vl, _), (qr, vr, _) = timed.evaluate(tg - eps), timed.evaluate(tg + eps)
    jump_q, jump_v = np.abs(qr - ql).max(initial=0.0), np.abs(vr - vl).max(initial=0.0)
    # (beyond what the rates allow over the 2 eps between the two readings)
    q_tol = 1e-9 * np.abs(ql).max(initial=1.0) + 4 * eps * vmax.max()
    if jump_q > q_tol or jump_v > 1e-9 * vmax.max() + 4 * eps * amax.max():
        failures.append(f"the motion jumps at a grid time: position by {jump_q:.3g}, velocity by {jump_v:.3g}")
    q, qd, qdd = (v.reshape(-1, v.shape[-1]) for v in interval_states(timed, SAMPLES)[1:])
    torque, speed = _dynamic_excess(arm, q, qd, qdd, effort, p["tool_speed"])
    for name, r in (("torque", torque), ("tool speed", speed)):
        if r is not None and r > 1 + LIMIT_RTOL:
            failures.append(f"{name} limit exceeded between grid points: ratio {r:.9g} ({timed.grid.size} grid points)")
    q, qd, _ = timed.evaluate(np.array([timed.t0, timed.tf]))
    ends = path.evaluate(np.array([path.t0, path.tf]))[0]
    scale = np.abs(ends).max()
    if np.abs(q - ends).max() > state_rtol * scale:
        failures.append(f"an end misses the path's by {np.abs(q - ends).max():.3g} (scale {scale:.3g})")
    if np.abs(qd).max() > state_rtol * vmax.max():
        failures.append(f"not at rest at an end: velocity {np.abs(qd).max():.3g}")
    result = {"duration": timed.tf}
    ref = toppra_reference(path, vmax, amax, n_grid=p["n_grid"] or 1000, **kw)  # the same grid, or a fine one
    rel = timed.tf / ref.tf - 1
    result["duration_rel"] = rel
    if rel > TOPPRA_RTOL:
        t = np.linspace(ref.t0, ref.tf, 20001)
        rq, rqd, rqdd = ref.evaluate(t)
        worst = max(r for r in _dynamic_excess(arm, rq, rqd, rqdd, effort, p["tool_speed"]) if r is not None)
        worst = max(worst, float((np.abs(rqd) / vmax).max()), float((np.abs(rqdd) / amax).max()))
        if worst <= 1 + HOLDS:
            failures.append(f"duration {timed.tf:.9g} s is longer than toppra's {ref.tf:.9g} s on {ref.grid.size} grid "
                            f"points by {rel:.3%} (toppra's motion within {worst - 1:.2g} of its limits)")
        else:
            result["reference_breaks_limits"] = worst
    elif rel < -TOPPRA_RTOL:
        result["shorter_than_reference"] = True
    return failures, result
