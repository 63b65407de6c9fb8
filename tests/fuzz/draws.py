"""The one home of the random problems: the fuzz harness, ``tests/lib/test_scurve.py``,
``tests/lib/test_blend.py`` and ``benchmarks/bench_scurve.py`` draw from here (S-curves as
Ruckig's tests draw them, the point-to-point generators', the through-waypoints ones', the
time-optimal paths', joint waypoints for blended paths, and the real arms the torque-limited
problems scatter around: :data:`ARMS`).

Ruckig's own tests (``test/test_target.cpp``) fix the distributions: positions
N(0, 4), velocities and accelerations N(0, 0.8), each non-zero with a stated
probability (its ``fill_or_zero``), limits U(0.08, 16) and a slice with limits
up to 1e6. Every function takes a seeded ``numpy.random.Generator`` and draws
from it in a fixed order, so a seed names a problem set.

Its users load it by path (the tests run with ``--import-mode=importlib``,
and ``tests/`` is no package), under the one name ``armtraj_fuzz_draws``:

>>> import numpy as np
>>> p0, pf, vmax, amax, jmax, v0, vf, t0 = ruckig_like(np.random.default_rng(0), 3)
>>> bool(np.all(np.abs(v0) <= vmax)), p0.shape
(True, (3,))
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from armtraj import min_amax, spline_through

#: Ruckig's draws (test/test_target.cpp): standard deviations of positions and of velocities and accelerations.
POSITION_SD, DYNAMIC_SD = 4.0, 0.8
#: Ruckig's limits, and its slice with high limits.
LIMITS, HIGH_LIMITS = (0.08, 16.0), (10.0, 1e6)
#: The share of ``"outside"`` problems in the slice with high limits (issue 18): each of their limits (vmax, amax,
#: jmax) from :data:`LIMITS` or :data:`HIGH_LIMITS` with even odds, so that a jerk up to 1e6 meets an acceleration
#: near 1 (short jerk phases at long times: the rounding of the breakpoints that the joints' tolerance names).
OUTSIDE_HIGH_SHARE = 0.4
#: The real arms of the torque- and tool-speed-limited problems (``tests/fuzz/dynamic.py``,
#: ``tests/lib/test_timing_dynamic.py``, ``benchmarks/bench_timing.py``): name: (URDF file in ``tests/data/urdf``, tip
#: link, a nominal posture away from the singularities that the waypoints scatter around).
ARMS = {"ur5": ("ur5_robot.urdf", "tool0", (0.0, -1.2, 1.2, -1.4, -1.6, 0.0)),
        "panda": ("panda.urdf", "panda_link8", (0.0, -0.4, 0.0, -2.0, 0.0, 1.6, 0.8))}
#: The S-curve kinds :func:`scurve_problem` draws.
SCURVE_KINDS = ("rest", "velocity", "acceleration", "outside", "min_duration", "phase", "none", "high")


def chord_spline(points) -> object:
    """A clamped cubic spline through ``points`` ``(m, n)`` at evenly spaced ``s`` on ``[0, 1]``, its end slopes the
    end chords (so ``q' != 0`` at the ends): the torque-limited problems' paths."""
    pts = np.asarray(points, dtype=float)
    h = 1.0 / (pts.shape[0] - 1)
    return spline_through(np.linspace(0.0, 1.0, pts.shape[0]), pts, v0=(pts[1] - pts[0]) / h,
                          vf=(pts[-1] - pts[-2]) / h)


def binding_effort(robot, path, fraction: float = 0.5) -> np.ndarray:
    """A torque limit that binds along ``path`` and that the gravity load leaves room in: the larger of ``fraction``
    of the maker's effort and 1.3 times the largest gravity load on 2001 samples of the path."""
    q = path.evaluate(np.linspace(path.t0, path.tf, 2001))[0]
    return np.maximum(fraction * robot.limits.effort, 1.3 * np.abs(robot.gravity(q)).max(axis=0))


def regressions(kind: str | None = None, note: str | None = None) -> list[dict]:
    """The stored regressions (``regressions.json`` beside this file: problems ``make fuzz`` found failing, fixed,
    each with a note) of ``kind`` whose note holds ``note`` (None: any), in their stored order."""
    entries = json.loads(Path(__file__).with_name("regressions.json").read_text())
    return [e for e in entries if kind in (None, e["kind"]) and (note is None or note in e["note"])]


def fill_or_zero(rng: np.random.Generator, n: int, sd: float, p_nonzero: float = 1.0) -> np.ndarray:
    """``n`` draws of N(0, sd), each kept with probability ``p_nonzero`` (else 0), as Ruckig's ``fill_or_zero``."""
    x = rng.normal(0.0, sd, size=n)
    return np.where(rng.random(n) < p_nonzero, x, 0.0)


def limit(rng: np.random.Generator, n: int, lo_hi: tuple[float, float], at_least=None) -> np.ndarray:
    """U(lo, hi) per axis, raised to at least ``|at_least|`` (Ruckig's ``fill(limit, target)``)."""
    lim = rng.uniform(*lo_hi, size=n)
    return lim if at_least is None else np.maximum(lim, np.abs(at_least))


def target_reachable(vf, af, vmax, amax, jmax) -> bool:
    """Ruckig's input validation of a target state: it can be reached without leaving the velocity limit."""
    # arriving with acceleration af at velocity vf, the velocity before the last jerk phase was vf - af |af| / (2 jmax)
    return bool(np.all(np.abs(vf - af * np.abs(af) / (2 * jmax)) <= vmax) and np.all(np.abs(af) <= amax))


def scurve_problem(rng: np.random.Generator, kind: str) -> dict:
    """One problem of a fuzz kind (:data:`SCURVE_KINDS`) as a JSON-serialisable dict, redrawn until Ruckig accepts
    its target state. ``"outside"`` starts one axis beyond its velocity or acceleration limit; ``"min_duration"``
    carries a ``stretch`` U(1, 3) of Ruckig's optimum; ``"high"`` has limits U(10, 1e6), as a share
    :data:`OUTSIDE_HIGH_SHARE` of ``"outside"`` has some of its limits."""
    n = int(rng.integers(1, 7))
    high = kind == "high"
    mixed = kind == "outside" and rng.random() < OUTSIDE_HIGH_SHARE
    while True:
        p0 = rng.normal(0.0, POSITION_SD, size=n)
        pf = rng.normal(0.0, POSITION_SD, size=n)
        v0 = vf = a0 = af = np.zeros(n)
        if kind in ("velocity", "phase", "none", "min_duration", "high"):
            v0 = fill_or_zero(rng, n, DYNAMIC_SD, 0.1 if high else 0.9)
            vf = fill_or_zero(rng, n, DYNAMIC_SD, 0.1 if high else 0.7)
        if kind in ("acceleration", "outside", "high"):
            v0, vf = fill_or_zero(rng, n, DYNAMIC_SD, 0.9), fill_or_zero(rng, n, DYNAMIC_SD, 0.7)
            a0 = fill_or_zero(rng, n, DYNAMIC_SD, 0.1 if high else 0.8)
            af = fill_or_zero(rng, n, DYNAMIC_SD, 0.1 if high else 0.6)
        lims = HIGH_LIMITS if high else LIMITS
        vmax, amax, jmax = limit(rng, n, lims, vf), limit(rng, n, lims, af), limit(rng, n, lims)
        if mixed:  # the slice with high limits: each limit low or high
            vmax, amax, jmax = (limit(rng, n, HIGH_LIMITS if rng.random() < 0.5 else LIMITS, at) for at in (vf, af, None))
        if kind == "outside":  # start beyond the limits: |v0| > vmax or |a0| > amax on some axis
            axis = int(rng.integers(n))
            if rng.random() < 0.5:
                v0[axis] = np.sign(v0[axis] or 1.0) * vmax[axis] * rng.uniform(1.05, 3.0)
            else:
                a0[axis] = np.sign(a0[axis] or 1.0) * amax[axis] * rng.uniform(1.05, 3.0)
        if target_reachable(vf, af, vmax, amax, jmax):
            break
    arrays = {"p0": p0, "pf": pf, "vmax": vmax, "amax": amax, "jmax": jmax, "v0": v0, "vf": vf, "a0": a0, "af": af}
    problem = {k: v.tolist() for k, v in arrays.items()}
    problem["t0"] = float(rng.uniform(-50.0, 50.0)) if rng.random() < 0.3 else 0.0
    problem["sync"] = {"phase": "phase", "none": "none"}.get(kind, "time")
    if kind == "min_duration":
        problem["min_duration"] = None  # set from Ruckig's own duration when run (at least as long)
        problem["stretch"] = float(rng.uniform(1.0, 3.0))
    return problem


def _lists(**arrays):
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in arrays.items()}


def p2p_problem(rng: np.random.Generator, kind: str) -> dict:
    """One problem of a point-to-point generator's fuzz kind (``cubic``, ``quintic``, ``lspb``, ``trapezoid``), a
    JSON-serialisable dict: 1-6 axes, positions N(0, 4), durations and limits U(0.08, 16), boundary velocities and
    accelerations N(0, 0.8) half the time, ``t0`` U(-50, 50) three times in ten."""
    n = int(rng.integers(1, 7))
    p0, pf = rng.normal(0.0, POSITION_SD, size=(2, n))
    problem = _lists(p0=p0, pf=pf)
    problem["t0"] = float(rng.uniform(-50.0, 50.0)) if rng.random() < 0.3 else 0.0
    tf = float(rng.uniform(*LIMITS))
    if kind == "cubic":
        problem.update(_lists(tf=problem["t0"] + tf, v0=fill_or_zero(rng, n, DYNAMIC_SD, 0.5), vf=fill_or_zero(rng, n, DYNAMIC_SD, 0.5)))
    elif kind == "quintic":
        problem.update(_lists(tf=problem["t0"] + tf, v0=fill_or_zero(rng, n, DYNAMIC_SD, 0.5), vf=fill_or_zero(rng, n, DYNAMIC_SD, 0.5),
                              a0=fill_or_zero(rng, n, DYNAMIC_SD, 0.5), af=fill_or_zero(rng, n, DYNAMIC_SD, 0.5)))
    elif kind == "lspb":
        # a feasible cruise speed: between the average speed and twice it, per axis (Spong eq. 5.21)
        d = np.abs(pf - p0) / tf
        problem.update(_lists(tf=problem["t0"] + tf, vmax=np.maximum(d * rng.uniform(1.0 + 1e-6, 2.0, size=n), 1e-3)))
    elif kind == "trapezoid":
        problem.update(_lists(vmax=limit(rng, n, LIMITS), amax=limit(rng, n, LIMITS)))
    return problem


def via_problem(rng: np.random.Generator, kind: str) -> dict:
    """One problem of a through-waypoints fuzz kind (``polynomial_through``, ``spline_through``, ``lspb_via``): 1-6
    axes through 3-8 (the single polynomial) or 3-12 points N(0, 4) at times U(0.08, 16) apart; ``lspb_via``'s amax
    U(1.01, 3) times :func:`armtraj.min_amax`."""
    n = int(rng.integers(1, 7))
    m = int(rng.integers(3, 9 if kind == "polynomial_through" else 13))
    pts = rng.normal(0.0, POSITION_SD, size=(m, n))
    times = np.cumsum(np.concatenate([[0.0], rng.uniform(*LIMITS, size=m - 1)]))
    times += float(rng.uniform(-50.0, 50.0)) if rng.random() < 0.3 else 0.0
    problem = _lists(times=times, points=pts)
    if kind == "lspb_via":  # above the smallest feasible blend acceleration, by up to 3x
        floor = min_amax(times, pts)
        problem["amax"] = np.maximum(floor * rng.uniform(1.01, 3.0, size=n), 1e-3).tolist()
    return problem


def topp_problem(rng: np.random.Generator, kind: str) -> dict:
    """One time-optimal fuzz problem along a ``kind`` of path (``spline``, ``scipy``, ``hermite``, ``lspb_via``):
    2-7 joints through 3-8 points N(0, 1) at knots U(0.2, 1) apart, limits U(0.08, 16), all times a scale
    10^U(-3, 3); toppra's fine grid of 1000 points, or (one in ten) time_optimal's own (``n_grid`` None)."""
    n = int(rng.integers(2, 8))
    m = int(rng.integers(3, 9))
    scale = float(10.0 ** rng.uniform(-3, 3))
    pts = rng.normal(0.0, 1.0, size=(m, n)) * scale
    knots = np.cumsum(np.concatenate([[0.0], rng.uniform(0.2, 1.0, size=m - 1)]))
    problem = _lists(points=pts, knots=knots, vmax=limit(rng, n, LIMITS) * scale, amax=limit(rng, n, LIMITS) * scale)
    problem["path"] = kind
    # most problems on toppra's fine grid (the same grid for both), one in ten on time_optimal's own choice
    problem["n_grid"] = None if rng.random() < 0.1 else 1000
    if kind == "hermite":
        problem["slopes"] = (rng.normal(0.0, 1.0, size=(m, n)) * scale).tolist()
    if kind == "lspb_via":
        problem["path_amax"] = (min_amax(knots, pts) * 2.0 + 1e-3 * scale).tolist()
    return problem


def ruckig_like(rng: np.random.Generator, n: int, rest: bool = False) -> tuple:
    """``(p0, pf, vmax, amax, jmax, v0, vf, t0)`` as Ruckig's test_target.cpp: positions N(0, 4), velocities
    N(0, 0.8) (some zero, some at the limit, some equal at both ends, ``rest``: all zero), limits U(0.08, 16), one
    problem in ten U(10, 1e6); ``t0`` U(0, 500) half the time."""
    high = rng.random() < 0.1
    lims = HIGH_LIMITS if high else LIMITS
    vmax, amax, jmax = (rng.uniform(*lims, n) for _ in range(3))
    p0, pf = rng.normal(0, POSITION_SD, n), rng.normal(0, POSITION_SD, n)
    v0 = rng.normal(0, DYNAMIC_SD, n) * (rng.random(n) < 0.8)
    vf = rng.normal(0, DYNAMIC_SD, n) * (rng.random(n) < 0.8)
    if rest:
        v0[:] = vf[:] = 0.0
    same = rng.random(n) < 0.1
    pf[same] = p0[same]
    same = rng.random(n) < 0.1
    vf[same] = v0[same]
    v0, vf = np.clip(v0, -vmax, vmax), np.clip(vf, -vmax, vmax)
    if rng.random() < 0.1:
        v0 = np.sign(v0) * vmax
    t0 = float(rng.uniform(0, 500)) if rng.random() < 0.5 else 0.0
    return p0, pf, vmax, amax, jmax, v0, vf, t0


def ruckig_like_accelerations(rng: np.random.Generator, n: int) -> tuple:
    """``(p0, pf, vmax, amax, jmax, v0, vf, a0, af, t0)``: :func:`ruckig_like` with accelerations N(0, 0.8) (some
    zero) within amax, none bound to pass vmax whatever the jerk (redrawn until so)."""
    while True:
        p0, pf, vmax, amax, jmax, v0, vf, t0 = ruckig_like(rng, n)
        a0 = np.clip(rng.normal(0, DYNAMIC_SD, n) * (rng.random(n) < 0.8), -amax, amax)
        af = np.clip(rng.normal(0, DYNAMIC_SD, n) * (rng.random(n) < 0.8), -amax, amax)
        if (np.all(np.abs(v0 + a0 * np.abs(a0) / (2 * jmax)) <= vmax)
                and np.all(np.abs(vf - af * np.abs(af) / (2 * jmax)) <= vmax)):
            return p0, pf, vmax, amax, jmax, v0, vf, a0, af, t0


def uniform_problem(rng: np.random.Generator, n: int, moving: bool = False) -> tuple:
    """``(p0, pf, vmax, amax, jmax, v0, vf)`` on the unit scale: positions U(-1, 1) (one move in five short, 1e-2,
    so that an axis may overshoot and come back), limits U(0.1, 2) (jerk U(0.1, 5)); ``moving``: v0 U(-1, 1) vmax
    and, four times in five, vf too (else at rest at both ends)."""
    p0 = rng.uniform(-1, 1, n)
    pf = rng.uniform(-1, 1, n)
    if rng.random() < 0.2:
        pf = p0 + rng.uniform(-1, 1, n) * 1e-2
    vmax, amax, jmax = rng.uniform(0.1, 2, n), rng.uniform(0.1, 2, n), rng.uniform(0.1, 5, n)
    if not moving:
        return p0, pf, vmax, amax, jmax, np.zeros(n), np.zeros(n)
    v0 = rng.uniform(-1, 1, n) * vmax
    vf = rng.uniform(-1, 1, n) * vmax if rng.random() < 0.8 else np.zeros(n)
    return p0, pf, vmax, amax, jmax, v0, vf


def waypoints(rng: np.random.Generator, n: int | None = None, m: int | None = None) -> np.ndarray:
    """Random joint waypoints ``(m, n)`` (2-7 joints, 3-50 points unless given): steps of random direction, some
    of 1e-6 rad, most of 0.02-0.6 rad, some of 3 rad, and repeats, collinear continuations and full reversals of
    the step before (issue 21's problem set)."""
    n = int(rng.integers(2, 8)) if n is None else n
    m = int(rng.integers(3, 51)) if m is None else m
    steps, prev = [], None
    for _ in range(m - 1):
        r = rng.random()
        size = rng.choice([1e-6, rng.uniform(0.02, 0.6), 3.0], p=[0.1, 0.75, 0.15])
        if prev is not None and r < 0.1:
            step = np.zeros(n)  # a repeat
        elif prev is not None and r < 0.2:
            step = prev / np.linalg.norm(prev) * size  # collinear
        elif prev is not None and r < 0.3:
            step = -prev / np.linalg.norm(prev) * size  # a U-turn
        else:
            d = rng.normal(size=n)
            step = d / np.linalg.norm(d) * size
        steps.append(step)
        if np.any(step):
            prev = step
    return np.concatenate([rng.uniform(-2, 2, (1, n)), np.array(steps)]).cumsum(axis=0)


def grid_blend_problem(seed: int) -> tuple:
    """``(points, max_deviation, vmax, amax)`` of one blended-path problem for the automatic grid's claim
    (tests/lib/test_timing_auto.py and ``benchmarks/bench_timing.py --grid``): 3-11 of :func:`waypoints`' points at a
    scale of ``10^U(-3, 3)``, max_deviation 1e-3, 0.05 or 0.2 times it, vmax U(0.5, 3) and amax U(1, 10) per joint
    times it."""
    rng = np.random.default_rng(seed)
    pts = waypoints(rng, m=int(rng.integers(3, 12)))
    n = pts.shape[1]
    scale = float(10.0 ** rng.uniform(-3, 3))
    vmax, amax = rng.uniform(0.5, 3.0, n) * scale, rng.uniform(1.0, 10.0, n) * scale
    dev = float(rng.choice([1e-3, 0.05, 0.2])) * scale
    return pts * scale, dev, vmax, amax


def grid_spline_problem(seed: int) -> tuple:
    """``(times, points, vmax, amax)`` of one spline problem for the same claim: 2-7 joints through 3-8 waypoints
    U(-2, 2) times a scale of ``10^U(-3, 3)`` at equally spaced times in [0, 1], limits as in
    :func:`grid_blend_problem`."""
    rng = np.random.default_rng(1000 + seed)
    n, m = int(rng.integers(2, 8)), int(rng.integers(3, 9))
    scale = float(10.0 ** rng.uniform(-3, 3))
    points = rng.uniform(-2, 2, (m, n)) * scale
    return np.linspace(0.0, 1.0, m), points, rng.uniform(0.5, 3.0, n) * scale, rng.uniform(1.0, 10.0, n) * scale
