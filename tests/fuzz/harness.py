"""The fuzzing harness: random problems drawn as Ruckig draws its own, each motion checked whole.

``make fuzz`` runs it (``python tests/fuzz/harness.py``); ``tests/fuzz/test_fuzz.py``
runs a seeded sample of every kind in ``make test`` and replays the stored
failures. For every kind of problem it draws ``n`` problems from a seeded
generator, plans each, and checks the motion itself, not a summary of it:

- the end state (position, velocity, acceleration at ``tf``) and the start
  state, relative to the problem's scale (the checks of
  :func:`armtraj.check_motion`; on pieces of degree <= 3 the fuzz's own
  :func:`motion_failures` in ``tests/fuzz/checks.py``, the same checks
  vectorised over every piece and axis, held to check_motion's verdicts word
  for word by ``test_fuzz.py``);
- the limits everywhere, between samples too (the closed-form extrema of every
  polynomial piece; a time-optimal motion along a polynomial path, which is
  not polynomial in time, by the closed-form extrema in ``s`` between grid
  points and path knots, :func:`exact_ratios`, which bound what any number of
  samples can find; a timed blend, whose arcs are not polynomial, on 41
  samples across every grid interval, equally spaced in ``s``, its ends read
  one-sided, :func:`interval_ratios`, and at every grid time);
- continuity of position, velocity and (where the method promises it)
  acceleration at every segment joint;
- against the reference where one exists: Ruckig's duration for every S-curve
  problem (equal within 1e-9 relative), toppra's at a fine grid for every
  time-optimal problem (within 0.5 %).

Torque- and tool-speed-limited time-optimal problems (issue 20; 1e3, ``time_optimal/torque``, on the UR5 and the
Panda from their URDFs): ``tests/fuzz/dynamic.py`` draws and checks them (the torques and the tool's speed from the
robot's dynamics on 41 samples across every grid interval, toppra's duration on the same grid).

Blended paths through waypoints (issue 21; 1e4 problems per blend kind,
``blend_through/circular`` and ``/smooth``, 2-7 joints, 3-50 waypoints with
U-turns, collinear and repeated points, steps of 1e-6 and 3 rad, scaled
10^U(-3, 3)): on every problem the path's ends are the first and last waypoint
(1e-12 of the scale), its waypoints are the input's rows without the repeats
it dropped (each within ``REPEAT_RTOL`` of a kept one), and every kept waypoint
lies within ``max_deviation`` (1e-9 relative) of the path, measured on 257
samples across its blend (a sampled distance is at least the true one). Every
one of them is also timed by ``time_optimal`` on a uniform grid of its own size
(``n_grid`` U{60..250}: the limit guarantee holds on any grid, the coarse ones
hold it with the widest margins, and such a grid costs 0.01-0.06 s a problem) and checked for its velocity and acceleration limits
(1e-9 relative) on 41 samples across every grid interval (its ends one-sided) and at every grid time, at rest
at both ends and ending at the last waypoint; a share of them
(:data:`BLEND_TIMED`: 1 % of the circular, 2 % of the smooth ones, 100 and 200
in ``make fuzz``) is timed and checked again at the automatic grid, which
tests the grid's choice: time_optimal on a blended path at its automatic grid
is the library's cost (0.01 s to 23 s a problem), not the checks'.

The draws follow Ruckig's ``test/test_target.cpp``: positions N(0, 4),
velocities and accelerations N(0, 0.8) (each non-zero with the probability
Ruckig uses), limits U(0.08, 16) raised to at least the target's magnitude, and
a slice with limits U(10, 1e6). A problem Ruckig itself refuses as infeasible
(a target state that must leave the limits) is drawn again, as Ruckig does.

Tolerances are Ruckig's (1e-8 of the problem's scale for states) except where
a method documents and enforces a looser one: the paper's single polynomial
through every point (``polynomial_through``) is ill-conditioned in the number
of points, and promises ``armtraj.via.POLY_RTOL`` (refusing, with the remedy,
beyond it); such a documented refusal is counted apart, not as a failure.

Every problem is a JSON-serialisable dict, so a failure can be written to a
file and replayed exactly: ``--write FILE`` stores the failing problems,
``--replay FILE`` re-runs them. The problems come from ``tests/fuzz/draws.py``
(the blends' from :func:`_blend_draw` on its waypoints); every kind's chunks go
into one queue on every CPU (``--jobs``; the costliest kinds' chunks first), and
each kind reports the CPU seconds its problems took, the one-time start-up
(imports, the lambdified functions) done once before the processes fork and not
counted, and their estimate at the kind's default count (:func:`estimate`). A
sample of 1-2 % (``--fraction 0.02``) steadies every kind's but the blends',
whose automatic-grid share is heavy-tailed: measure them apart on a larger
share of it (``--fraction 0.1 --kinds blend_through --share-scale 5``), which
the estimate weighs back by the default share, with its standard error. CPU
seconds on a shared machine grow with its load (two logical CPUs busy with
other work: up to 1.5x here), so compare runs made side by side.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import re
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

import armtraj


def _sibling(stem):
    """tests/fuzz/<stem>.py, loaded by path once per process (this file runs as a script and is loaded by path)."""
    name = f"armtraj_fuzz_{stem}"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, Path(__file__).with_name(f"{stem}.py"))
        sys.modules[name] = module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return sys.modules[name]


draws, checks, dynamic = _sibling("draws"), _sibling("checks"), _sibling("dynamic")
#: The checks of a motion (tests/fuzz/checks.py).
motion_failures, exact_ratios, _dense_ratios = checks.motion_failures, checks.exact_ratios, checks.dense_ratios
own_pieces, interval_ratios = checks.own_pieces, checks.interval_ratios

#: Ruckig's draws (test/test_target.cpp), in tests/fuzz/draws.py.
POSITION_SD, DYNAMIC_SD, LIMITS = draws.POSITION_SD, draws.DYNAMIC_SD, draws.LIMITS  # (the other kinds draw with them too)
#: Ruckig's own tolerances of the end state, and the limit tolerance of the issue (tests/fuzz/checks.py).
STATE_RTOL, LIMIT_RTOL = checks.STATE_RTOL, checks.LIMIT_RTOL
#: Durations equal to Ruckig's within this (relative), toppra's within 0.5 %.
DURATION_RTOL, TOPPRA_RTOL = 1e-9, 5e-3
#: Time-optimal motions: limits within 1e-9 relative; a timed blend sampled this many times (plus one) across every
#: grid interval (:func:`interval_ratios`), toppra's motion 1000 times this in time.
TOPP_LIMIT_RTOL, TOPP_SAMPLES = 1e-9, 40


class Refused(Exception):
    """A documented refusal of an ill-posed problem: counted apart from the failures."""


# --- the S-curve kinds ---


def _scurve_draw(kind):
    return lambda rng: draws.scurve_problem(rng, kind)


def _ruckig(problem, min_duration=None):
    """Ruckig's duration for the problem; None where Ruckig gives none (as its own tests skip
    ``ErrorTrajectoryDuration``: a duration beyond its numerical range)."""
    from armtraj.scurve import ruckig_duration

    kwargs = {k: problem[k] for k in ("v0", "vf", "a0", "af") if any(problem[k])}
    if min_duration is not None:
        kwargs["min_duration"] = min_duration
    try:
        return ruckig_duration(problem["p0"], problem["pf"], problem["vmax"], problem["amax"], problem["jmax"],
                               synchronization=problem["sync"], **kwargs)
    except ValueError as exc:
        if "Ruckig found no trajectory" in str(exc):  # Ruckig's own error (e.g. -101, or its step 1 failing)
            return None
        raise


def _scurve_run(problem):
    p = dict(problem)
    stretch = p.pop("stretch", None)
    if stretch is not None:  # a minimum duration longer than the optimum
        optimum = _ruckig({**p, "min_duration": None})
        if optimum is None:
            raise Refused("Ruckig gives no duration to stretch (ErrorTrajectoryDuration)")
        p["min_duration"] = optimum * stretch
    kwargs = {k: p[k] for k in ("t0", "v0", "vf", "a0", "af", "sync")}
    if p.get("min_duration") is not None:
        kwargs["min_duration"] = p["min_duration"]
    try:
        traj = armtraj.scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], **kwargs)
    except ValueError as exc:
        # the issue asks for every problem Ruckig solves: where Ruckig finds no trajectory either (a brake from an
        # acceleration far beyond amax at a tiny jerk that leaves the velocity hundreds of times beyond vmax: ours
        # says "not covered", or that its arithmetic leaves the float range), the refusal is both planners', counted
        # apart; where Ruckig solves it, a failure
        if _ruckig(p, p.get("min_duration")) is None:
            raise Refused(f"Ruckig finds no trajectory either; ours: {str(exc)[:160]}") from None
        raise
    target = (p["pf"], p["vf"], p["af"])
    failures = []
    if p["sync"] == "none":
        # each axis ends its own profile at t0 + t_i in its target state, then goes on at vf (as Ruckig's trajectory)
        own = np.asarray(traj.info["axis_durations"])
        at = traj.evaluate(np.minimum(traj.t0 + own, traj.tf))
        for k, (got, want) in enumerate(zip(at, target)):
            miss = np.abs(np.diagonal(np.atleast_2d(got)) - np.asarray(want)) if got.ndim == 2 else np.abs(got - want)
            if miss.max() > STATE_RTOL * max(np.abs(want).max(), 1.0):
                failures.append(f"axis {int(np.argmax(miss))} misses its target {('position', 'velocity', 'acceleration')[k]} "
                                f"at the end of its own profile by {miss.max():.3g}")
        target = (np.asarray(p["pf"]) + np.asarray(p["vf"]) * (traj.duration - own), p["vf"], p["af"])
    failures += _scurve_motion_failures(traj, p, target)
    if abs(traj.t0 - p["t0"]) > 0:
        failures.append(f"starts at t0 = {traj.t0!r}, not {p['t0']!r}")
    ref = _ruckig(p, p.get("min_duration"))
    result = {"duration": traj.duration, "reference": ref}
    if ref is not None:
        rel = (traj.duration - ref) / max(ref, 1e-300)
        result["duration_rel"] = rel
        if rel > DURATION_RTOL and not (ref == 0.0 and traj.duration == 0.0):
            failures.append(f"duration {traj.duration!r} s is longer than Ruckig's {ref!r} s (relative {rel:.3g})")
        elif rel < -DURATION_RTOL:
            result["shorter_than_reference"] = True
    return failures, result


def _scurve_motion_failures(traj, p, target):
    """The motion checked whole; a start beyond the limits (or bound to pass vmax) is braked into them first, as
    Ruckig does: the limits hold from ``info["brake_duration"]`` on, and the brake is checked apart."""
    braked = float(traj.info.get("brake_duration", 0.0)) > 0.0
    outside = np.any(np.abs(p["v0"]) > p["vmax"]) or np.any(np.abs(p["a0"]) > p["amax"])
    pp = own_pieces(traj)
    failures, _ = motion_failures(traj, start=(p["p0"], p["v0"], p["a0"]), target=target,
                                  vmax=None if braked else p["vmax"], amax=None if braked else p["amax"],
                                  jmax=p["jmax"], continuity=3, pieces=pp, state_rtol=checks.SCURVE_RTOL,
                                  time_ulps=checks.TIME_ULPS)
    if braked:
        failures += _braked_limits(traj, p, pp)
    elif outside:
        failures.append("a start beyond the limits gives no brake (info['brake_duration'] is 0)")
    return failures


def _scaled_draw(rng):
    """A boundary-velocity problem and a scale in space ``k`` and in time ``c``, each 10^U(-3, 3)."""
    problem = _scurve_draw("acceleration")(rng)
    problem["space"], problem["time"] = (float(10.0 ** rng.uniform(-3, 3)) for _ in range(2))
    return problem


def _scaled_run(problem):
    """The problem planned as drawn and in other units: the motion must be the same motion, scaled."""
    p = dict(problem)
    k, c = p.pop("space"), p.pop("time")
    base = armtraj.scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], v0=p["v0"], vf=p["vf"], a0=p["a0"],
                          af=p["af"])
    sc = lambda name, power: (np.asarray(p[name]) * k / c**power).tolist()  # noqa: E731
    q = {"p0": sc("p0", 0), "pf": sc("pf", 0), "vmax": sc("vmax", 1), "amax": sc("amax", 2), "jmax": sc("jmax", 3),
         "v0": sc("v0", 1), "vf": sc("vf", 1), "a0": sc("a0", 2), "af": sc("af", 2)}
    other = armtraj.scurve(q["p0"], q["pf"], q["vmax"], q["amax"], q["jmax"], v0=q["v0"], vf=q["vf"], a0=q["a0"],
                           af=q["af"])
    failures = []
    rel = abs(other.duration - base.duration * c) / (base.duration * c) if base.duration else abs(other.duration)
    if rel > DURATION_RTOL:
        failures.append(f"scaled by {k:.3g} in space and {c:.3g} in time, the duration is {other.duration!r} s, "
                        f"not {base.duration * c!r} s (relative {rel:.3g})")
    t = base.t0 + np.linspace(0.0, base.duration, 101)
    got = other(other.t0 + (t - base.t0) * c) if base.duration else other(np.full(101, other.t0))
    want = base(t)
    scale = max(np.abs(want).max(), 1e-300)
    miss = np.abs(got / k - want).max()
    if miss > STATE_RTOL * scale:
        failures.append(f"scaled by {k:.3g} in space and {c:.3g} in time, positions differ by {miss:.3g} of "
                        f"scale {scale:.3g} from the scaled motion")
    failures += [f"scaled problem: {f}" for f in _scurve_motion_failures(other, q, (q["pf"], q["vf"], q["af"]))]
    return failures, {"duration": other.duration}


def _braked_limits(traj, p, pp):
    """After the brake (``info['brake_duration']``), the motion keeps the limits; before it, it approaches them.
    ``pp``: the motion's own pieces ``(c, x)`` (:func:`own_pieces`), checked from the first one after the brake on."""
    brake = float(traj.info.get("brake_duration", np.nan)) if isinstance(traj.info, dict) else np.nan
    if not np.isfinite(brake):
        return ["a start beyond the limits gives no info['brake_duration'] (where the brake into the limits ends)"]
    t = traj.t0 + brake
    starts = traj.breakpoints[:-1]
    # the pieces that start where the brake ends, to the float resolution of the times (a few ulp): a slack in
    # absolute seconds reached back over the brake's own last piece, its margin of 2.2e-14 s (Ruckig's)
    after = np.flatnonzero(starts >= t - 16 * np.spacing(max(abs(t), abs(traj.t0), np.finfo(float).tiny)))
    if not len(after):
        return []
    k = int(after[0])  # the pieces from there on, their own coefficients (a PPoly is exact: no fit)
    rest, _ = motion_failures(None, vmax=p["vmax"], amax=p["amax"], jmax=p["jmax"], continuity=0,
                              pieces=(pp[0][:, k:], pp[1][k:]))
    return [f"after the brake: {f}" for f in rest]


# --- the point-to-point generators ---


def _p2p_run(kind):
    def run(p):
        v0, vf, a0, af = (p.get(k, 0.0) for k in ("v0", "vf", "a0", "af"))
        if kind == "cubic":
            traj = armtraj.cubic(p["p0"], p["pf"], p["tf"], t0=p["t0"], v0=v0, vf=vf)
            lim, cont, target = {}, 2, (p["pf"], vf)
        elif kind == "quintic":
            traj = armtraj.quintic(p["p0"], p["pf"], p["tf"], t0=p["t0"], v0=v0, vf=vf, a0=a0, af=af)
            lim, cont, target = {}, 3, (p["pf"], vf, af)
        elif kind == "lspb":
            traj = armtraj.lspb(p["p0"], p["pf"], p["tf"], p["vmax"], t0=p["t0"])
            lim, cont, target = {"vmax": p["vmax"]}, 2, (p["pf"], 0.0)
        else:
            traj = armtraj.trapezoid(p["p0"], p["pf"], p["vmax"], p["amax"], t0=p["t0"])
            lim, cont, target = {"vmax": p["vmax"], "amax": p["amax"]}, 2, (p["pf"], 0.0)
        start = (p["p0"], v0, a0) if kind == "quintic" else (p["p0"], v0)
        failures, _ = motion_failures(traj, start=start, target=target, continuity=cont, **lim)
        if "tf" in p and abs(traj.tf - p["tf"]) > 4 * np.finfo(float).eps * max(1.0, abs(p["tf"])):
            failures.append(f"ends at tf = {traj.tf!r}, not {p['tf']!r}")
        if kind == "trapezoid":
            # the minimum time of the slowest axis (Spong eq. 5.29/5.30), on the common straight line
            d = np.abs(np.subtract(p["pf"], p["p0"]))
            v, a = np.asarray(p["vmax"]), np.asarray(p["amax"])
            tmin = np.where(d >= v * v / a, d / v + v / a, 2 * np.sqrt(d / a))
            # the common profile is at least the slowest axis' own minimum time
            if traj.duration < tmin.max() * (1 - 1e-12):
                failures.append(f"duration {traj.duration!r} s is below the slowest axis' minimum {tmin.max()!r} s")
        return failures, {"duration": traj.duration}

    return run


# --- through waypoints ---


def _via_run(kind):
    def run(p):
        times, pts = np.asarray(p["times"]), np.asarray(p["points"])
        tol = STATE_RTOL
        if kind == "polynomial_through":
            # the paper's single polynomial (Sec. VI-A) is ill-conditioned in the number of points; its contract is
            # to miss its constraints by at most POLY_RTOL of the points' size on each axis, else to refuse and name
            # spline_through (check_motion's scale of the end states alone would hold it to more than it promises)
            from armtraj.via import POLY_RTOL

            tol = POLY_RTOL
            try:
                traj, cont = armtraj.polynomial_through(times, pts), 3
            except ValueError as exc:
                if "use spline_through" in str(exc):
                    raise Refused(str(exc)) from None
                raise
        elif kind == "spline_through":
            traj, cont = armtraj.spline_through(times, pts), 3
        else:
            traj, cont = armtraj.lspb_via(times, pts, p["amax"]), 2
        if kind == "polynomial_through":  # its promise: every constraint within POLY_RTOL of the points' size on its axis
            failures, _ = motion_failures(traj, continuity=cont)
            size = np.abs(pts).max(axis=0)
            _, v, _ = traj.evaluate(times[[0, -1]])
            miss = np.maximum(np.abs(traj(times) - pts).max(axis=0), np.abs(v).max(axis=0) * (times[-1] - times[0]))
            for i in np.flatnonzero(miss > tol * size):
                failures.append(f"misses a constraint on axis {i} by {miss[i]:.3g} (positions, or end velocities times "
                                f"the duration), beyond POLY_RTOL of the points' size {size[i]:.3g} there")
            return failures, {"duration": traj.duration}
        failures, scale = motion_failures(traj, start=(pts[0], 0.0), target=(pts[-1], 0.0), state_rtol=tol,
                                          amax=p.get("amax"), continuity=cont)
        if kind != "lspb_via":  # exact through every waypoint at its time (Craig's blends miss them by design)
            miss = np.abs(traj(times) - pts).max()
            if miss > tol * scale[0]:
                failures.append(f"misses a waypoint by {miss:.3g} (scale {scale[0]:.3g})")
        return failures, {"duration": traj.duration}

    return run


# --- time-optimal timing against toppra ---


class _ScipyPath:
    """A scipy spline as a path that does not say where its knots are (no ``breakpoints``)."""

    def __init__(self, spline, s0, sf, n):
        self._spl, self._s0, self._sf, self._n = spline, s0, sf, n
        self._d1, self._d2 = spline.derivative(1), spline.derivative(2)

    t0 = property(lambda self: self._s0)
    tf = property(lambda self: self._sf)
    n_axes = property(lambda self: self._n)

    def evaluate(self, s):
        s = np.asarray(s, dtype=float)
        return self._spl(s), self._d1(s), self._d2(s)

    def __call__(self, s):
        return self._spl(np.asarray(s, dtype=float))


def topp_path(p):
    """The path of a time-optimal problem (also used by the tests)."""
    pts, knots = np.asarray(p["points"]), np.asarray(p["knots"])
    n = pts.shape[1]
    if p["path"] == "spline":
        return armtraj.spline_through(knots, pts)
    if p["path"] == "lspb_via":
        return armtraj.lspb_via(knots, pts, p["path_amax"])
    from scipy.interpolate import CubicHermiteSpline, CubicSpline

    if p["path"] == "scipy":
        spl = CubicSpline(knots, pts, bc_type="clamped")
    else:
        spl = CubicHermiteSpline(knots, pts, np.asarray(p["slopes"]))
    return _ScipyPath(spl, float(knots[0]), float(knots[-1]), n)


#: toppra's motion counts as a reference duration only where it holds the limits within this (relative): between
#: its grid points it may exceed them by a few percent near jumps of q'' (TOOLING.md), a duration no motion that
#: holds the limits can match
TOPPRA_HOLDS = 1e-3


def path_pieces(path):
    """The polynomial pieces ``(c, x)`` of a time-optimal problem's path in ``s`` (:func:`topp_path`): ``c`` of shape
    ``(4, m, n)`` (highest power first, local to each knot, zeros above the path's degree), the knots ``x``; exact
    (the path's own coefficients: scipy's spline, or the armtraj path's ``to_ppoly()``)."""
    pp = path._spl if isinstance(path, _ScipyPath) else path.to_ppoly()
    c, x = np.asarray(pp.c, dtype=float), np.asarray(pp.x, dtype=float)
    if c.shape[0] < 4:
        c = np.concatenate([np.zeros((4 - c.shape[0],) + c.shape[1:]), c])
    return c, x


def _topp_run(p):
    from armtraj.timing import toppra_reference

    path = topp_path(p)
    vmax, amax = np.asarray(p["vmax"]), np.asarray(p["amax"])
    timed = armtraj.time_optimal(path, vmax, amax, n_grid=p.get("n_grid"))
    pieces = path_pieces(path)
    failures = []
    for name, (ratio, at) in zip(("velocity", "acceleration"), exact_ratios(timed, pieces, vmax, amax)):
        axis = int(np.argmax(ratio))
        if ratio[axis] > 1 + TOPP_LIMIT_RTOL:
            failures.append(f"{name} limit exceeded on axis {axis} at t = {float(timed.time_at(at[axis])):.6g} s: "
                            f"ratio {ratio[axis]:.9g}")
    q, qd, _ = timed.evaluate(np.array([timed.t0, timed.tf]))
    s0, sf = path.t0, path.tf
    ends = path.evaluate(np.array([s0, sf]))[0]
    scale = np.abs(p["points"]).max()
    for label, got, want in (("start", q[0], ends[0]), ("end", q[-1], ends[1])):
        miss = np.abs(got - want).max()
        if miss > STATE_RTOL * scale:
            failures.append(f"{label} position misses the path's by {miss:.3g} (scale {scale:.3g})")
    for label, v in (("start", qd[0]), ("end", qd[-1])):
        if np.abs(v).max() > STATE_RTOL * vmax.max():
            failures.append(f"{label} velocity {np.abs(v).max():.3g} is not at rest")
    result = {"duration": timed.duration if hasattr(timed, "duration") else timed.tf - timed.t0}
    try:
        ref = toppra_reference(path, vmax, amax, n_grid=1000)
    except ValueError as exc:
        result["reference_error"] = str(exc)
        return failures, result
    ref_d = ref.tf - ref.t0
    result["reference"] = ref_d
    rel = (result["duration"] - ref_d) / ref_d
    result["duration_rel"] = rel
    if rel > TOPPRA_RTOL:
        # longer than toppra: a failure where toppra's own motion holds the limits; where it breaks them by more
        # than TOPPRA_HOLDS its duration is no bound, and the comparison is counted apart
        # (sampled, as toppra's own check would: a lower bound on its true peak, so the verdict errs towards a failure)
        worst = max(r.max() for r in _dense_ratios(ref, vmax, amax, TOPP_SAMPLES * 1000 + 1)[4])
        if worst <= 1 + TOPPRA_HOLDS:
            failures.append(f"duration {result['duration']:.9g} s is longer than toppra's {ref_d:.9g} s at 1000 grid "
                            f"points by {rel:.3%} (toppra's motion within {worst - 1:.2g} of its limits)")
        else:
            result["reference_breaks_limits"] = worst
    elif rel < -TOPPRA_RTOL:  # shorter: the limits are checked above, between grid points too
        result["shorter_than_reference"] = True
    return failures, result


# --- blended paths through waypoints (issue 21) ---

#: Share of the blended problems also timed at the automatic grid, per blend kind (every one is timed on its uniform
#: grid): their cost is the library's, time_optimal choosing and refining its grid on a blended path: 1.21 s on
#: average on a circular blend and 1.42 s on a smooth one (heavy-tailed: 0.01 s to 23 s a problem, grids up to 2e4
#: points; 108 and 179 problems, ``--fraction 0.1 --share-scale 5``, the machine under load), where the path, its
#: deviation check and its uniform-grid timing and check take about 0.04 s.
BLEND_TIMED = {"circular": 0.01, "smooth": 0.02}
#: Every blended problem is timed on a uniform grid of ``n_grid`` points drawn from this range (its upper end
#: excluded): 0.01-0.1 s a problem (the limits hold between grid points whatever the grid).
BLEND_UNIFORM_GRID = (60, 251)


def _blend_draw(kind):
    def draw(rng):
        pts = draws.waypoints(rng)
        n = pts.shape[1]
        scale = float(10.0 ** rng.uniform(-3, 3))
        problem = draws._lists(points=pts * scale, vmax=rng.uniform(0.5, 3.0, n) * scale, amax=rng.uniform(1.0, 10.0, n) * scale)
        problem.update(kind=kind, max_deviation=float(rng.choice([0.0, 1e-3, 0.05, 0.2])) * scale,
                       timed=bool(rng.random() < BLEND_TIMED[kind]), n_grid=int(rng.integers(*BLEND_UNIFORM_GRID)))
        return problem

    return draw


#: Samples per blend window in the deviation check (a sampled distance is at least the true one).
BLEND_SAMPLES = 257


def _blend_geometry_failures(path, pts, dev):
    """End points exact, the kept waypoints the input's rows, every input waypoint within ``dev`` of the path.

    Every interior kept waypoint is measured on ``BLEND_SAMPLES`` samples across its blend (twice the reach of its
    tangents each side): a sampled distance is at least the true one, so passing bounds it. All windows in one
    evaluation. A dropped repeat must lie within ``REPEAT_RTOL`` of the extent of the kept waypoint it repeats (the
    rule it was dropped by), so its own distance is within that of the kept one's.
    """
    from armtraj.blend import REPEAT_RTOL

    scale = max(float(np.abs(pts).max()), float(np.ptp(pts, axis=0).max()))
    failures = []
    ends = path.evaluate(np.array([path.t0, path.tf]))[0]
    for label, got, want in (("start", ends[0], pts[0]), ("end", ends[1], pts[-1])):
        if np.abs(got - want).max() > 1e-12 * scale:
            failures.append(f"path {label} misses the waypoint by {np.abs(got - want).max():.3g} (scale {scale:.3g})")
    w, ws, reach = path.waypoints, path.waypoint_s, path.tangent_length
    kept = np.setdiff1d(np.arange(pts.shape[0]), np.asarray(path.dropped, dtype=int))
    if w.shape != pts[kept].shape or not np.array_equal(w, pts[kept]):
        failures.append(f"the path's waypoints are not the input's rows without the {len(path.dropped)} dropped repeats")
        return failures
    extent = float(np.ptp(pts, axis=0).max())
    for i in path.dropped:
        near = float(np.linalg.norm(w - pts[i], axis=1).min())
        if near > REPEAT_RTOL * extent * (1 + 1e-9):
            failures.append(f"dropped waypoint {i} lies {near:.3g} from every kept one, beyond REPEAT_RTOL of the "
                            f"extent {extent:.3g}")
    if w.shape[0] > 2:
        half = np.minimum(2.0 * reach[: w.shape[0] - 2] + 1e-12 * scale, float(path.tf - path.t0))
        s = np.clip(ws[1:-1, None] + half[:, None] * np.linspace(-1.0, 1.0, BLEND_SAMPLES), path.t0, path.tf)
        q = path.evaluate(s.ravel())[0].reshape(s.shape + (w.shape[1],))
        dist = np.linalg.norm(q - w[1:-1, None, :], axis=2).min(axis=1)
        for j in np.flatnonzero(dist > dev * (1 + 1e-9) + 1e-12 * scale):
            failures.append(f"waypoint {j + 1} lies {dist[j]:.9g} from the path, beyond max_deviation {dev:.9g}")
    return failures


def _blend_run(p):
    """The path's geometry (:func:`_blend_geometry_failures`), then its timing on the problem's uniform grid
    (``p["n_grid"]``; a problem stored before every problem was timed has none) and, for the automatic-grid share
    (``p["timed"]``), at the automatic grid: each motion checked by :func:`_timed_blend_failures`."""
    from armtraj.blend import blend_through

    pts, dev = np.asarray(p["points"]), float(p["max_deviation"])
    path = blend_through(pts, dev, kind=p["kind"])
    failures = _blend_geometry_failures(path, pts, dev)
    vmax, amax = np.asarray(p["vmax"]), np.asarray(p["amax"])
    result = {}
    for label, n_grid, wanted in (("uniform", p.get("n_grid"), p.get("n_grid") is not None),
                                  ("automatic", None, p["timed"])):
        if wanted:
            start = time.process_time()
            timed = armtraj.time_optimal(path, vmax, amax, n_grid=n_grid)
            failures += _timed_blend_failures(timed, pts, vmax, amax, f"the blend timed on the {label} grid")
            result[f"duration_{label}"] = timed.tf - timed.t0
            if label == "automatic":  # the share's own CPU seconds, for the estimate of the default run (Tally)
                result["share_seconds"] = time.process_time() - start
    return failures, result


def _timed_blend_failures(timed, pts, vmax, amax, where):
    """A timed blend's velocity and acceleration limits (:data:`TOPP_LIMIT_RTOL`) on ``TOPP_SAMPLES + 1`` samples across
    every grid interval (:func:`interval_ratios`: equally spaced in ``s``, both ends read one-sided, one evaluation of
    the path) and at every grid time (the motion's own ``evaluate``, where the pieces meet), at rest at both ends,
    ending at the last waypoint.
    ``where`` names the motion in the messages (a failure's class is its text up to the first colon)."""
    failures = []
    n_grid = int(timed.info["n_grid"])
    ratios = [r for r, _ in interval_ratios(timed, vmax, amax, TOPP_SAMPLES)]
    _, kd, kdd = timed.evaluate(timed.breakpoints)
    for name, ratio, at_knots in (("velocity", ratios[0], np.abs(kd) / vmax), ("acceleration", ratios[1], np.abs(kdd) / amax)):
        worst = max(float(ratio.max()), float(at_knots.max()))
        if worst > 1 + TOPP_LIMIT_RTOL:
            failures.append(f"{name} limit exceeded on {where}: ratio {worst:.12g} ({n_grid} grid points)")
    q, qd, _ = timed.evaluate(np.array([timed.t0, timed.tf]))
    for label, v in (("start", qd[0]), ("end", qd[-1])):
        if np.abs(v).max() > STATE_RTOL * vmax.max():
            failures.append(f"{label} velocity of {where} is not at rest: {np.abs(v).max():.3g} ({n_grid} grid points)")
    if np.abs(q[-1] - pts[-1]).max() > STATE_RTOL * np.abs(pts).max():
        failures.append(f"{where} does not end at the last waypoint: {np.abs(q[-1] - pts[-1]).max():.3g} away "
                        f"({n_grid} grid points)")
    return failures


# --- the kinds ---


@dataclass(frozen=True)
class Kind:
    name: str
    draw: Callable
    run: Callable
    #: default number of problems (FUZZ_N sets every kind's)
    n: int = 100_000
    #: problems per chunk: each chunk has its own seed, so results do not depend on how chunks are spread over
    #: processes; small enough that the last chunks of a kind keep every process busy
    chunk: int = 500
    #: in the default run (``make fuzz``); the others run when named (``--kinds``, or ``--all``)
    default: bool = True
    #: rough CPU seconds a chunk takes (the order in which the chunks are queued: costliest first)
    cost: float = 1.0
    #: the share of its problems that carry a costly, heavy-tailed part (the blend kinds' automatic grid,
    #: :data:`BLEND_TIMED`): the estimate of the default run weighs that part's mean cost by it (:func:`estimate`)
    share: float = 0.0


KINDS = {k.name: k for k in [
    # 1e5 of each of the kinds (rest, velocity, acceleration, outside, min_duration) and of the slice with
    # high limits; 2e4 of each synchronisation beside the default (phase, none: the interface's options)
    *(Kind(f"scurve/{name}", _scurve_draw(name), _scurve_run, n=20_000 if name in ("phase", "none") else 100_000)
      for name in draws.SCURVE_KINDS),
    # the change of units, a property check beyond the kinds (two plans of a boundary-acceleration problem
    # each, the costliest S-curve kind): 2e4 problems
    Kind("scurve/scaled", _scaled_draw, _scaled_run, n=20_000),
    *(Kind(name, partial(draws.p2p_problem, kind=name), _p2p_run(name)) for name in ("cubic", "quintic", "lspb", "trapezoid")),
    *(Kind(name, partial(draws.via_problem, kind=name), _via_run(name))
      for name in ("polynomial_through", "spline_through", "lspb_via")),
    # 1e4 time-optimal problems in all
    *(Kind(f"time_optimal/{name}", partial(draws.topp_problem, kind=name), _topp_run, n=2_500, chunk=50, cost=4.0)
      for name in ("spline", "scipy", "hermite", "lspb_via")),
    # 1e3 torque- and tool-speed-limited ones on the UR5 and the Panda from their URDFs (tests/fuzz/dynamic.py)
    Kind("time_optimal/torque", dynamic.problem,
         partial(dynamic.run, exact_ratios=exact_ratios, interval_states=checks.interval_states,
                 path_pieces=path_pieces, state_rtol=STATE_RTOL),
         n=1_000, chunk=25, cost=9.0),
    # 1e4 waypoint problems per blend kind, every path's deviation checked and every path timed on a uniform grid,
    # 1 % / 2 % of them at the automatic grid too (BLEND_TIMED)
    *(Kind(f"blend_through/{name}", _blend_draw(name), _blend_run, n=10_000, chunk=100, cost=8.0,
           share=BLEND_TIMED[name]) for name in ("circular", "smooth")),
]}


def run_one(kind: Kind, problem: dict) -> tuple[list[str], dict]:
    """Plan and check one problem: (failures, measures); an exception is a failure that names it."""
    try:
        return kind.run(problem)
    except Refused as exc:
        return [], {"refused": str(exc)}
    except Exception as exc:  # noqa: BLE001 - every exception is a finding, reported with its type
        where = traceback.extract_tb(exc.__traceback__)[-1]
        return [f"raised {type(exc).__name__}: {str(exc)[:300]} ({os.path.basename(where.filename)}:{where.lineno})"], {}


@dataclass
class Tally:
    kind: str
    count: int = 0
    failures: dict = field(default_factory=dict)  # failure class -> count
    failed: list = field(default_factory=list)  # (problem, failures)
    worst_rel: float = 0.0
    shorter: int = 0
    refused: int = 0
    reference_breaks: int = 0
    seconds: float = 0.0
    #: the problems of the kind's costly share (:attr:`Kind.share`), their CPU seconds and the sum of their squares
    share_count: int = 0
    share_seconds: float = 0.0
    share_squares: float = 0.0
    index: int = 0  # the chunk's (its own seed), for merging in a fixed order

    def add(self, problem, failures, result):
        self.count += 1
        if failures:
            for f in failures:  # the failure's class: its text up to the first number
                key = re.split(r"\s[-+]?\d", f.split(":")[0], maxsplit=1)[0][:70]
                self.failures[key] = self.failures.get(key, 0) + 1
            self.failed.append({"kind": self.kind, "problem": problem, "failures": failures})
        rel = result.get("duration_rel")
        if rel is not None and math.isfinite(rel):
            self.worst_rel = max(self.worst_rel, abs(rel))
        self.shorter += bool(result.get("shorter_than_reference"))
        self.refused += "refused" in result
        self.reference_breaks += "reference_breaks_limits" in result
        if "share_seconds" in result:
            self.share_count += 1
            self.share_seconds += result["share_seconds"]
            self.share_squares += result["share_seconds"] ** 2


def _chunk(args):
    kind_name, seed, index, count, share_scale = args
    kind = KINDS[kind_name]
    rng = np.random.default_rng([seed, sum(map(ord, kind_name)), index])
    tally = Tally(kind_name, index=index)
    start = time.process_time()  # CPU time: the machine may be shared
    for _ in range(count):
        problem = kind.draw(rng)
        if kind.share and share_scale != 1.0 and not problem["timed"]:
            # in the share with probability share * share_scale in all (one more draw: only when asked for); the
            # estimate weighs the share's mean by the default share, so a larger sample of it steadies the estimate
            problem["timed"] = bool(rng.random() < kind.share * (share_scale - 1.0) / (1.0 - kind.share))
        failures, result = run_one(kind, problem)
        tally.add(problem, failures, result)
    tally.seconds = time.process_time() - start
    return tally


def _jobs(kind_name: str, n: int, seed: int, share_scale: float = 1.0) -> list[tuple]:
    size = KINDS[kind_name].chunk
    return [(kind_name, seed, i, min(size, n - i * size), share_scale) for i in range((n + size - 1) // size)]


def _merge(kind_name: str, parts) -> Tally:
    total = Tally(kind_name)
    for part in parts:
        total.count += part.count
        total.failed += part.failed
        total.shorter += part.shorter
        total.refused += part.refused
        total.reference_breaks += part.reference_breaks
        total.seconds += part.seconds
        total.share_count += part.share_count
        total.share_seconds += part.share_seconds
        total.share_squares += part.share_squares
        total.worst_rel = max(total.worst_rel, part.worst_rel)
        for k, v in part.failures.items():
            total.failures[k] = total.failures.get(k, 0) + v
    return total


def fuzz(kind_name: str, n: int, seed: int, pool=None, share_scale: float = 1.0) -> Tally:
    """``n`` problems of one kind from ``seed``, checked; ``pool`` (a multiprocessing pool) spreads the chunks;
    ``share_scale`` multiplies the kind's costly share (:attr:`Kind.share`, at most 1 in all)."""
    jobs = _jobs(kind_name, n, seed, share_scale)
    return _merge(kind_name, (pool.map if pool is not None else map)(_chunk, jobs))


def fuzz_all(counts: dict, seed: int, pool=None, share_scale: float = 1.0):
    """Yield each kind's :class:`Tally` as its last chunk is done, ``counts[kind]`` problems each; with a ``pool``
    every kind's chunks go into one queue, the kinds with the costliest chunks first (time-optimal and blended paths:
    seconds a chunk, heavy-tailed; the S-curve and generator chunks after them fill the processes to the end), so
    no process waits at the end for another's long chunk. A chunk's problems depend on its kind, seed and index only."""
    order = sorted(counts, key=lambda name: -KINDS[name].cost)
    jobs = [job for name in order for job in _jobs(name, counts[name], seed, share_scale)]
    parts = pool.imap_unordered(_chunk, jobs) if pool is not None else map(_chunk, jobs)
    pending = {name: len(_jobs(name, counts[name], seed)) for name in order}
    done = {name: [] for name in order}
    for part in parts:
        done[part.kind].append(part)
        if len(done[part.kind]) == pending[part.kind]:
            yield _merge(part.kind, sorted(done.pop(part.kind), key=lambda t: t.index))


def estimate(tally: Tally) -> tuple[float, float]:
    """CPU seconds of the kind's default count (:attr:`Kind.n`) from a sample, and the standard error of that: the mean
    scaled, and for a kind with a costly share (:attr:`Kind.share`, heavy-tailed: the blends' automatic grid, 0.01 s
    to 23 s a problem) the rest of every problem's mean times ``n`` plus the share's mean times ``n * share``, with
    the standard error of the share's mean (inf with fewer than two sampled: sample more, ``--share-scale``)."""
    kind = KINDS[tally.kind]
    rest = (tally.seconds - tally.share_seconds) / tally.count * kind.n
    if not kind.share:
        return rest, 0.0
    if tally.share_count < 2:
        return rest + (tally.share_seconds * kind.n * kind.share if tally.share_count else 0.0), math.inf
    mean = tally.share_seconds / tally.share_count
    var = max(tally.share_squares / tally.share_count - mean * mean, 0.0) * tally.share_count / (tally.share_count - 1)
    weight = kind.n * kind.share
    return rest + mean * weight, math.sqrt(var / tally.share_count) * weight


def warm_up(names) -> None:
    """One problem of each kind, discarded: the lazy one-time work (the lambdified profile functions read from the
    disk cache, Ruckig's and toppra's imports) done in the parent before the processes fork, so that it is not
    counted in the first chunk's CPU seconds (which the estimate of the default run multiplies)."""
    rng = np.random.default_rng(0)
    for name in names:
        run_one(KINDS[name], KINDS[name].draw(rng))


def replay(path: str) -> list[dict]:
    """Re-run every stored failing problem; return those that still fail, with today's failures."""
    with open(path) as fh:
        stored = json.load(fh)
    still = []
    for entry in stored:
        failures, _ = run_one(KINDS[entry["kind"]], entry["problem"])
        if failures:
            still.append({**entry, "failures": failures})
    return still


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=float, default=float(os.environ.get("FUZZ_N", 0)) or None,
                    help="problems per kind (default: 1e5 per generator and kind, 2e4 of scurve phase, none and "
                         "scaled, 1e4 for time_optimal and per blend kind; FUZZ_N)")
    ap.add_argument("--seed", type=int, default=int(os.environ.get("FUZZ_SEED", 0)))
    ap.add_argument("--fraction", type=float, default=None,
                    help="each kind's default count times this (e.g. 0.1 for a tenth of make fuzz); not with --n")
    ap.add_argument("--kinds", default="", help="comma-separated kinds (prefixes match), default every default kind")
    ap.add_argument("--all", action="store_true", help="every kind, those not in the default run too (today every kind is in it)")
    ap.add_argument("--share-scale", type=float, default=1.0,
                    help="time this many times the blend kinds' automatic-grid share (BLEND_TIMED), to measure its "
                         "heavy-tailed cost on more problems: the estimate still weighs it by the default share")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes (default: every CPU)")
    ap.add_argument("--write", default="tests/fuzz/failures.json", help="where to write the failing problems")
    ap.add_argument("--replay", default=None, help="re-run the problems stored in this file")
    args = ap.parse_args(argv)
    if not 1.0 <= args.share_scale <= 1.0 / max(BLEND_TIMED.values()):
        ap.error(f"--share-scale must be in [1, {1.0 / max(BLEND_TIMED.values()):g}] (the share times it at most 1), "
                 f"got {args.share_scale:g}")
    if args.replay:
        still = replay(args.replay)
        print(f"replayed {args.replay}: {len(still)} still failing")
        for entry in still[:20]:
            print(f"  {entry['kind']}: {entry['failures'][0]}")
        return 1 if still else 0
    if args.kinds:
        wanted = [k for k in KINDS if any(k.startswith(w) for w in args.kinds.split(","))]
    else:
        wanted = [k for k in KINDS if args.all or KINDS[k].default]
    failed, total_fail = [], 0
    print(f"armtraj fuzz: seed {args.seed}, armtraj {armtraj.__version__}, {args.jobs} processes")
    import multiprocessing

    wall = time.perf_counter()  # (the warm-up's seconds too: a full run pays them once)
    warm_up(wanted)
    pool = multiprocessing.Pool(args.jobs) if args.jobs > 1 else None
    print(f"{'kind':<28}{'problems':>10}{'failed':>8}{'refused':>8}{'worst |dT|/T':>14}{'shorter':>9}{'cpu s':>8}"
          f"{'at n':>13}  failure classes")
    counts = {name: int(args.n) if args.n else max(1, round(KINDS[name].n * (args.fraction or 1.0))) for name in wanted}
    cpu = default_cpu = default_var = 0.0
    for tally in fuzz_all(counts, args.seed, pool, args.share_scale):
        name = tally.kind
        cpu += tally.seconds
        failed += tally.failed
        total_fail += len(tally.failed)
        classes = "; ".join(f"{k} x{v}" for k, v in sorted(tally.failures.items(), key=lambda kv: -kv[1])) or "-"
        at_n, se = estimate(tally)  # CPU s at the kind's default count, and its standard error
        default_cpu += at_n
        default_var += se * se
        at = f"{at_n:.0f}" + (f" +-{se:.0f}" if se else "")
        print(f"{name:<28}{tally.count:>10}{len(tally.failed):>8}{tally.refused:>8}{tally.worst_rel:>14.3g}{tally.shorter:>9}"
              f"{tally.seconds:>8.1f}{at:>13}  {classes}", flush=True)
        if KINDS[name].share:
            print(f"    {tally.share_count} of them in its costly share ({KINDS[name].share:.0%} at the default count: "
                  f"{tally.share_seconds:.1f} s CPU of the {tally.seconds:.1f}, mean {tally.share_seconds / max(tally.share_count, 1):.3g} s)")
        if tally.reference_breaks:
            print(f"    longer than the reference where the reference breaks its limits by > {TOPPRA_HOLDS:g}: "
                  f"{tally.reference_breaks}")
        if tally.failed:
            worst = tally.failed[0]
            print(f"    first failure: {worst['failures'][0]}\n    input: {json.dumps(worst['problem'])}")
            if args.write:  # the failures so far, kind by kind: a run stopped early keeps them
                with open(args.write, "w") as fh:
                    json.dump(failed, fh, indent=1)
    se = math.sqrt(default_var)
    print(f"{len(wanted)} kinds in {time.perf_counter() - wall:.0f} s wall time, {cpu:.0f} s CPU in the workers; "
          f"at every kind's default count about {default_cpu:.0f} s CPU (standard error {se:.0f} s): "
          f"{default_cpu / args.jobs / 60:.1f} min on {args.jobs} processes, {default_cpu / 2 / 60:.1f} min on 2")
    if args.write:
        with open(args.write, "w") as fh:
            json.dump(failed, fh, indent=1)
        print(f"{total_fail} failing problems written to {args.write}")
    return 1 if total_fail else 0


if __name__ == "__main__":
    sys.exit(main())
