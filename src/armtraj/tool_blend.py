"""Blended tool paths: straight tool lines through Cartesian waypoints joined inside a blend sphere.

The path the Pilz industrial motion planner (MoveIt's
``pilz_industrial_motion_planner``) runs for a sequence of ``LIN`` commands
with a ``blend_radius``: the tool point moves on the straight line between
consecutive waypoints, and around every interior waypoint ``w_j`` a *blend
sphere* of radius ``r_j`` is cut out of the polyline. The blended path leaves
the incoming line exactly where that line enters the sphere (``w_j - r_j
y_in``), stays inside the sphere, and rejoins the outgoing line exactly where
that line leaves it (``w_j + r_j y_out``); ``r_j = 0`` stops at the waypoint.
As Pilz does, neighbouring spheres must not overlap (``r_j + r_{j+1} <=
|w_{j+1} - w_j|``) and a radius may not be longer than the segment to the first
or last pose: both are refused (:func:`tool_blend` says which waypoint and by
how much).

Position. The blend is :mod:`armtraj.blend`'s geometry with its *tangent
length* set to the radius: for a corner that turns by ``alpha`` a circular
arc (``kind="circular"``, radius ``r / tan(alpha / 2)``, nearest the
waypoint at ``r tan(alpha / 4)``) or two mirrored clothoids
(``kind="smooth"``, curvature continuous). Both lie in the triangle of the two
sphere points and the waypoint, so inside the sphere. The path parameter
``s`` is the tool point's arc length (m), ``|p'(s)| = 1``.

Orientation. Pilz ``LIN`` turns the tool along each segment by spherical
linear interpolation (SLERP) in the segment's own parameter; here that
parameter is the distance along the line over its length, ``u = d / L_j``, so
on the lines ``R(s) = exp(u [w_j]_x) R_j`` with ``exp([w_j]_x) = R_{j+1}
R_j^T`` (the shorter way, at most pi). Through a blend the two SLERPs are
continued by arc length and mixed in the tangent space at the waypoint's
orientation ``R_j``:

.. math::

    R(s) = \\exp([\\phi(s)]_\\times) R_j, \\qquad
    \\phi = (1 - \\beta(\\sigma))\\, \\phi_{in}(s) + \\beta(\\sigma)\\, \\phi_{out}(s),

with ``phi_in(s) = -(r_j - (s - s_a)) w_{j-1} / L_{j-1}`` (the incoming
SLERP run on past the sphere), ``phi_out(s) = (r_j - (s_b - s)) w_j / L_j``,
``sigma = (s - s_a) / (s_b - s_a)`` over the blend ``[s_a, s_b]`` and the
quintic ``beta = 10 sigma^3 - 15 sigma^4 + 6 sigma^5`` of Pilz's transition
window (Lloyd and Hayward 1993; Pilz mixes in time, this mixes in arc
length). ``beta`` and its first two derivatives are 0 and 1, 0, 0 at the ends,
so orientation, angular rate and its derivative are continuous where the blend
meets the lines. Where the position passes a waypoint straight (collinear),
the orientation is blended over ``[s_w - r_j, s_w + r_j]`` the same way.

The result is a :class:`ToolBlendPath`: a :class:`armtraj.PosePath` (what
:func:`armtraj.joint_path` and :func:`armtraj.task_to_joint` take) whose
``evaluate(s)`` gives poses, twists ``(p'; omega)`` per metre of tool travel
and their rates, all in the base frame. The angular rate is ``omega = J_l(phi)
phi'`` (``J_l`` the left Jacobian of SO(3)) and its rate is analytic too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from . import _validate
from .blend import (
    COLLINEAR_ANGLE,
    KINDS,
    MIN_PIECE_RTOL,
    MIN_RADIUS_RTOL,
    MIN_RUN_RTOL,
    BlendedPath,
    _blend_length,
    _build,
    _corners,
    _deviation_per_length,
    _min_radius,
    _subset,
)
from .poses import PosePath, _rotation_from_rotvec, _rotvec, check_rotation, check_transform
from .trajectory import Segment, Trajectory

if TYPE_CHECKING:  # pragma: no cover
    from scipy.interpolate import PPoly

__all__ = ["ToolBlendPath", "tool_blend", "REPEAT_RTOL", "TOUCH_RTOL"]

#: Two consecutive waypoints closer than this times the waypoints' extent repeat a position: refused.
REPEAT_RTOL = 1e-12
#: Two spheres whose gap (or overlap) is within this times their segment touch: rounding of radii meant to meet.
TOUCH_RTOL = 64 * np.finfo(float).eps
#: Below this angle (rad) the series of the left Jacobian's coefficients are used (no cancellation).
_SERIES_ANGLE = 0.5


@dataclass(frozen=True)
class _Turns:
    """The orientation as a table of pieces ``R(s) = exp([phi(s)]_x) anchor`` (see the module docstring).

    On piece ``i`` over ``[knots[i], knots[i+1]]``: ``phi_in = a[i] + (s - ref[i]) ga[i]``,
    ``phi_out = b[i] + (s - ref[i]) gb[i]``, ``phi = phi_in + beta(sigma) (phi_out - phi_in)``;
    on a line ``phi_out = phi_in``.
    """

    knots: np.ndarray  # (P + 1,)
    anchor: np.ndarray  # (P, 3, 3)
    ref: np.ndarray  # (P,)
    a: np.ndarray  # (P, 3)
    ga: np.ndarray  # (P, 3)
    b: np.ndarray  # (P, 3)
    gb: np.ndarray  # (P, 3)


@dataclass(frozen=True, eq=False, repr=False)
class ToolBlendPath(PosePath):
    """A tool path through Cartesian waypoints: straight lines joined inside blend spheres (:func:`tool_blend`).

    ``T, V, A = path.evaluate(s)`` with ``s`` the tool point's arc length (m)
    in ``[0, path.length]``: poses ``(N, 4, 4)``, twists ``(N, 6)`` ``(p';
    omega)`` per metre (unit tangent; rad/m) and their rates ``(N, 6)`` (1/m;
    rad/m^2), base frame. A :class:`armtraj.PosePath`, so
    :func:`armtraj.joint_path` maps it through a robot's IK (6 joints, or more
    with the redundancy resolved); its parameter is arc length, not time:
    time the joint path with :func:`armtraj.time_optimal`. ``timing`` is the
    identity ``s -> s`` with the path's knots as breakpoints.

    Attributes
    ----------
    waypoints : ndarray, shape (m, 4, 4)
        The tool poses the path was built through.
    kind : str
        ``"circular"`` or ``"smooth"`` (the position blend, :func:`armtraj.blend_through`'s kinds).
    geometry : BlendedPath
        The tool point's path (3 coordinates, m), arc-length parameterised.
    sphere_s : ndarray, shape (m - 2, 2)
        Per interior waypoint: the arc lengths where the path enters and leaves
        its sphere (where it leaves the incoming line and rejoins the outgoing
        one; both ``waypoint_s`` for a radius 0).
    stops : ndarray
        Arc lengths where the twist jumps (a radius 0 where the line turns or
        the turning rate changes): any motion along the path stops there.

    The properties ``blend_radius``, ``length``, ``waypoint_s``, ``deviation`` and
    ``turn_deviation`` are documented below.
    """

    radii: np.ndarray = None
    kind: str = "circular"
    geometry: BlendedPath = None
    turns: _Turns = None
    sphere_s: np.ndarray = None
    stops: np.ndarray = None
    waypoints: np.ndarray = None

    method = "tool_blend"

    @property
    def blend_radius(self) -> np.ndarray:
        """Per interior waypoint: the radius of its blend sphere (m)."""
        return self.radii.copy()

    @property
    def length(self) -> float:
        """Arc length of the tool point's path (m)."""
        return self.geometry.length

    @property
    def waypoint_s(self) -> np.ndarray:
        """Arc length nearest each waypoint (the middle of its blend; 0 and ``length`` at the ends)."""
        return self.geometry.waypoint_s.copy()

    @property
    def deviation(self) -> np.ndarray:
        """Distance (m) from each interior waypoint to the path (at ``waypoint_s``)."""
        return self.geometry.deviation.copy()

    @property
    def turn_deviation(self) -> np.ndarray:
        """Angle (rad) between each interior waypoint's orientation and the path's nearest it."""
        R = self.evaluate(self.waypoint_s[1:-1])[0][..., :3, :3] if self.radii.size else np.zeros((0, 3, 3))
        rel = np.einsum("nij,nkj->nik", R, self.waypoints[1:-1, :3, :3])
        return np.linalg.norm(_rotvec(rel), axis=-1)

    def evaluate(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(T, V, A)`` at arc lengths ``s`` (m).

        Parameters
        ----------
        s : float or array_like, shape (N,)
            Arc lengths in ``[0, length]`` (a ``ValueError`` outside, as
            :meth:`armtraj.BlendedPath.evaluate`).

        Returns
        -------
        T : ndarray, shape (N, 4, 4)
            Tool poses (m), base frame.
        V : ndarray, shape (N, 6)
            ``(p'; omega)``: the unit tangent and the angular rate (rad/m).
        A : ndarray, shape (N, 6)
            Their rates ``(p''; omega')`` (1/m, rad/m^2).

        No ``N`` for a scalar ``s``.

        Examples
        --------
        Two lines of 1 m, the tool turning by 0.5 rad about z along the second:
        on it the tangent is ``y`` and the angular rate 0.5 rad per metre.

        >>> import numpy as np
        >>> from armtraj.poses import rotation_from_rotvec
        >>> R = rotation_from_rotvec([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.5]])
        >>> path = tool_blend([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]], 0.2, orientation=R)
        >>> T, V, A = path.evaluate(path.length - 0.5)
        >>> (np.round(T[:3, 3], 12) + 0.0).tolist(), (np.round(V, 12) + 0.0).tolist()
        ([1.0, 0.5, 0.0], [0.0, 1.0, 0.0, 0.0, 0.0, 0.5])
        """
        p, dp, ddp = self.geometry.evaluate(s)
        scalar = np.ndim(p) == 1
        s1 = np.atleast_1d(np.asarray(s, dtype=float))
        R, w, dw = _orientation(self.turns, s1)
        T = np.zeros((s1.size, 4, 4))
        T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, np.atleast_2d(p), 1.0
        V = np.concatenate([np.atleast_2d(dp), w], axis=1)
        A = np.concatenate([np.atleast_2d(ddp), dw], axis=1)
        return (T[0], V[0], A[0]) if scalar else (T, V, A)

    def __call__(self, s: npt.ArrayLike) -> np.ndarray:
        """Poses ``(N, 4, 4)`` (``(4, 4)`` for a scalar) at arc lengths ``s`` (m)."""
        return self.evaluate(s)[0]

    def coordinates(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Refused: the orientation turns about changing axes, so no six coordinates have the twist as rate.

        Parameters
        ----------
        t : float or array_like
            Not used.

        Returns
        -------
        tuple of ndarray
            Never: a ``ValueError`` always; sample poses with :meth:`evaluate`,
            or a motion in time through :func:`armtraj.joint_path` and
            :func:`armtraj.time_optimal`.
        """
        raise ValueError("a ToolBlendPath is a path along the tool's arc length (m), not a motion in time, and its "
                         "orientation turns about changing axes: sample its poses with path.evaluate(s), or time it "
                         "with armtraj.time_optimal(armtraj.joint_path(robot, path), ...)")

    def to_ppoly(self, rtol: float = 1e-9) -> "PPoly":
        """Refused, as :meth:`coordinates` (a pose path along arc length has no coordinate polynomial).

        Parameters
        ----------
        rtol : float
            Not used.

        Returns
        -------
        scipy.interpolate.PPoly
            Never: a ``ValueError`` always.
        """
        return self.coordinates(None)

    def __repr__(self) -> str:
        return (f"ToolBlendPath(kind={self.kind!r}, waypoints={self.waypoints.shape[0]}, length={self.length:.6g} m, "
                f"max_radius={float(self.radii.max(initial=0.0)):g} m, stops={self.stops.size})")


# --- orientation -------------------------------------------------------------------------------------------


def _quintic(sigma):
    """Pilz's blend function ``10 x^3 - 15 x^4 + 6 x^5`` and its first two derivatives."""
    u = 1.0 - sigma
    return sigma**3 * (10.0 - 15.0 * sigma + 6.0 * sigma**2), 30.0 * sigma**2 * u**2, 60.0 * sigma * u * (u - sigma)


def _series(x, coefficients):
    return sum(c * x**k for k, c in enumerate(coefficients))


def _jacobian_coefficients(theta):
    """``a, c, a_1, c_1`` of ``J_l = I + a K + c K^2`` and ``da/dtheta / theta``, ``dc/dtheta / theta``."""
    t2 = theta**2
    small = theta < _SERIES_ANGLE
    safe = np.where(small, 1.0, theta)
    sn, cs = np.sin(safe), np.cos(safe)
    direct = (
        2.0 * np.sin(safe / 2) ** 2 / safe**2,
        (safe - sn) / safe**3,
        (safe * sn - 2.0 + 2.0 * cs) / safe**4,
        ((1.0 - cs) * safe - 3.0 * safe + 3.0 * sn) / safe**5,
    )
    series = (  # Taylor series at 0 (SymPy), to t^10: truncation below 1e-16 for theta < 0.5
        _series(t2, (1 / 2, -1 / 24, 1 / 720, -1 / 40320, 1 / 3628800, -1 / 479001600)),
        _series(t2, (1 / 6, -1 / 120, 1 / 5040, -1 / 362880, 1 / 39916800, -1 / 6227020800)),
        _series(t2, (-1 / 12, 1 / 180, -1 / 6720, 1 / 453600, -1 / 47900160, 1 / 7264857600)),
        _series(t2, (-1 / 60, 1 / 1260, -1 / 60480, 1 / 4989600, -1 / 622702080, 1 / 108972864000)),
    )
    return tuple(np.where(small, ser, d) for ser, d in zip(series, direct))


def _orientation(table: _Turns, s):
    """``R (N, 3, 3)``, ``omega (N, 3)``, ``omega' (N, 3)`` at arc lengths ``s`` ``(N,)``."""
    i = np.clip(np.searchsorted(table.knots, s, side="right") - 1, 0, table.ref.size - 1)
    span = table.knots[i + 1] - table.knots[i]
    sigma = np.clip((s - table.knots[i]) / span, 0.0, 1.0)[:, None]
    beta, dbeta, ddbeta = _quintic(sigma)
    x = (s - table.ref[i])[:, None]
    phi_in, phi_out = table.a[i] + x * table.ga[i], table.b[i] + x * table.gb[i]
    gap, dgap = phi_out - phi_in, table.gb[i] - table.ga[i]
    h = span[:, None]
    phi = phi_in + beta * gap
    d1 = table.ga[i] + dbeta * gap / h + beta * dgap
    d2 = ddbeta * gap / h**2 + 2.0 * dbeta * dgap / h
    a, c, a1, c1 = (v[:, None] for v in _jacobian_coefficients(np.linalg.norm(phi, axis=1)))
    k1 = np.cross(phi, d1)
    omega = d1 + a * k1 + c * np.cross(phi, k1)  # J_l(phi) phi'
    rate = np.sum(phi * d1, axis=1)[:, None]  # theta theta'
    k2 = np.cross(phi, d2)
    domega = (d2 + a * k2 + c * np.cross(phi, k2)  # J_l(phi) phi''
              + a1 * rate * k1 + c1 * rate * np.cross(phi, k1) + c * np.cross(d1, k1))  # (d/ds J_l) phi'
    R = _rotation_from_rotvec(phi) @ table.anchor[i]
    return R, omega, domega


def _turn_table(Rw, seg, radii, sphere, length):
    """The orientation pieces: a line per segment (SLERP by distance), a blend per sphere of radius > 0."""
    m = Rw.shape[0]
    w = _rotvec(np.einsum("nij,nkj->nik", Rw[1:], Rw[:-1]))  # exp([w_j]_x) = R_{j+1} R_j^T
    g = w / seg[:, None]  # turning per metre along segment j
    rows = []  # (start, end, anchor, ref, a, ga, b, gb)
    for j in range(m - 1):
        start = 0.0 if j == 0 else sphere[j - 1, 1]
        end = length if j == m - 2 else sphere[j, 0]
        if j == m - 2:  # the last line from the last pose backward: exact there
            rows.append((start, end, Rw[m - 1], end, np.zeros(3), g[j], np.zeros(3), g[j]))
        else:
            lead = 0.0 if j == 0 else radii[j - 1]
            a0 = lead / seg[j] * w[j]
            rows.append((start, end, Rw[j], start, a0, g[j], a0, g[j]))
        if j < m - 2 and radii[j] > 0:  # the blend at waypoint j + 1
            sa, sb = sphere[j]
            r = radii[j]
            rows.append((sa, sb, Rw[j + 1], sa, -r / seg[j] * w[j], g[j], (r - (sb - sa)) / seg[j + 1] * w[j + 1],
                         g[j + 1]))
    rows = [row for row in rows if row[1] > row[0]]  # lines of length 0 between touching spheres
    knots = np.array([rows[0][0]] + [row[1] for row in rows])
    knots[-1] = length
    return _Turns(knots, *(np.array([row[k] for row in rows]) for k in range(2, 8)))


# --- construction ------------------------------------------------------------------------------------------


def _poses(poses, orientation) -> np.ndarray:
    """The waypoints as rigid transforms ``(m, 4, 4)``: poses, or positions with one or ``m`` orientations."""
    arr = _validate.finite(_validate.array(poses, "poses"), "poses")
    if arr.ndim == 3 and arr.shape[1:] == (4, 4):
        if orientation is not None:
            raise ValueError("orientation is given with poses (m, 4, 4), which carry their own; give poses (m, 3) "
                             "positions with orientation, or the 4x4 poses alone")
        T = check_transform(arr, "poses")
    elif arr.ndim == 2 and arr.shape[1] == 3:
        if orientation is None:
            raise ValueError("poses are positions (m, 3): give orientation, one rotation (3, 3) kept along the path "
                             "or one per waypoint (m, 3, 3)")
        R = check_rotation(orientation, "orientation")
        if R.shape not in ((3, 3), (arr.shape[0], 3, 3)):
            raise ValueError(f"orientation must be one rotation (3, 3) or one per waypoint ({arr.shape[0]}, 3, 3), "
                             f"got shape {R.shape}")
        T = np.zeros((arr.shape[0], 4, 4))
        T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, arr, 1.0
    else:
        raise ValueError(f"poses must be tool poses (m, 4, 4) or positions (m, 3) with orientation=..., "
                         f"got shape {arr.shape}")
    if T.shape[0] < 2:
        raise ValueError(f"poses must hold at least 2 waypoints (the first and last pose), got {T.shape[0]}")
    return np.array(T, dtype=float)


def _radii(blend_radius, m) -> np.ndarray:
    r = _validate.finite(_validate.array(blend_radius, "blend_radius"), "blend_radius")
    if r.ndim == 0:
        r = np.full(m - 2, float(r))
    elif r.shape != (m - 2,):
        raise ValueError(f"blend_radius must be one radius (m) or one per interior waypoint ({m - 2},) for {m} "
                         f"waypoints, got shape {r.shape}")
    if np.any(r < 0):
        k = int(np.argmax(r < 0))
        raise ValueError(f"blend_radius must be >= 0 (m; 0 stops at the waypoint), got {r[k]:g} at waypoint {k + 1}")
    return np.array(r, dtype=float)


def _segments(p):
    """Segment lengths and unit directions, repeated positions refused."""
    steps = np.diff(p, axis=0)
    seg = np.linalg.norm(steps, axis=1)
    extent = float(np.ptp(p, axis=0).max())
    tiny = seg <= REPEAT_RTOL * extent
    if np.any(tiny):
        k = int(np.argmax(tiny))
        raise ValueError(
            f"poses: waypoint {k + 1} repeats the position of waypoint {k} (distance {seg[k]:.3g} m, at most "
            f"{REPEAT_RTOL:g} of the waypoints' extent {extent:.3g} m): a tool line needs a length; drop one of them "
            f"(a turn on the spot is not a line)"
        )
    return seg, steps / seg[:, None]


def _fit(seg, r):
    """Refuse radii longer than their segments and overlapping spheres; snap spheres that touch up to rounding."""
    r = r.copy()
    m = seg.size + 1
    for j, (name, L) in enumerate((("waypoint 0 to waypoint 1", seg[0]), (f"waypoint {m - 2} to {m - 1}", seg[-1]))):
        k = 0 if j == 0 else m - 3
        if m > 2 and r[k] > L * (1 + TOUCH_RTOL):
            raise ValueError(
                f"blend_radius at waypoint {k + 1} ({r[k]:g} m) is longer than the segment from {name} ({L:g} m) by "
                f"{r[k] - L:.3g} m: the sphere would swallow the {'first' if j == 0 else 'last'} pose; give at most "
                f"{L:g} m")
        if m > 2:
            r[k] = min(r[k], L)
    for j in range(1, m - 2):  # segment j between waypoints j and j + 1, both interior
        gap = seg[j] - r[j - 1] - r[j]
        if gap < -TOUCH_RTOL * seg[j]:
            raise ValueError(
                f"blend_radius: the spheres of waypoints {j} and {j + 1} overlap by {-gap:.3g} m (radii {r[j - 1]:g} + "
                f"{r[j]:g} m > their distance {seg[j]:g} m); Pilz refuses overlapping blend radii too: make the sum at "
                f"most {seg[j]:g} m")
        if abs(gap) <= TOUCH_RTOL * seg[j] and r[j] > 0:
            r[j] = seg[j] - r[j - 1]  # they touch: meet exactly (the run between is then exactly 0)
        elif 0 < gap < MIN_RUN_RTOL * seg[j]:
            raise ValueError(
                f"blend_radius: the spheres of waypoints {j} and {j + 1} leave a line of {gap:.3g} m between them, "
                f"below {MIN_RUN_RTOL:g} of their distance {seg[j]:g} m (too short to time): make the radii meet "
                f"(sum {seg[j]:g} m) or leave a longer line")
    return r


def _refuse_tight(kind, corners, r, seg):
    """Refuse blends too tight to run (a near reversal) or too short to time; 0 radii stop instead."""
    total = float(seg.sum())
    blended = ~corners.straight & (r > 0)
    if not blended.any():
        return
    sub = _subset(corners, blended)
    radius, length = _min_radius(kind, sub, r[blended]), _blend_length(kind, sub, r[blended])
    bad = (radius < MIN_RADIUS_RTOL * total) | (length < MIN_PIECE_RTOL * total)
    if bad.any():
        k = int(np.flatnonzero(blended)[np.argmax(bad)])
        turn = float(np.degrees(corners.alpha[k]))
        raise ValueError(
            f"blend_radius at waypoint {k + 1} ({r[k]:g} m): the path turns by {turn:.6g} deg there, and a blend "
            f"inside that sphere would bend with a radius of {float(radius[np.argmax(bad)]):.3g} m, below "
            f"{MIN_RADIUS_RTOL:g} of the path's length {total:.3g} m (where any motion stops); give radius 0 there "
            f"(a stop at the waypoint) or a larger one")


def _stops(corners, r, g, waypoint_s):
    """Arc lengths of the radius-0 waypoints where the tangent or the turning rate jumps."""
    jump = np.linalg.norm(g[1:] - g[:-1], axis=1) > TOUCH_RTOL * np.abs(g).max(initial=0.0)
    return waypoint_s[1:-1][(r == 0) & (~corners.straight | jump)]


def tool_blend(poses: npt.ArrayLike, blend_radius: npt.ArrayLike, *, orientation: npt.ArrayLike | None = None,
               kind: str = "circular") -> ToolBlendPath:
    """Straight tool lines through Cartesian waypoints, joined inside blend spheres of radius ``blend_radius``.

    Pilz's ``LIN`` sequence with ``blend_radius`` (see :mod:`armtraj.tool_blend`):
    exact through the first and last pose; around each interior waypoint the
    path leaves the incoming line where it enters the sphere, stays inside,
    and rejoins the outgoing line where it leaves it; the orientation is SLERP
    by distance along each line and mixed smoothly through each blend.

    Parameters
    ----------
    poses : array_like, shape (m, 4, 4) or (m, 3)
        Tool poses (rigid transforms, m), ``m >= 2``; or tool positions (m)
        with ``orientation``. Consecutive positions must differ.
    blend_radius : float or array_like, shape (m - 2,)
        Radius (m) of the blend sphere around each interior waypoint, >= 0
        (one for all, or one each); 0 stops at that waypoint. Neighbouring
        spheres may touch but not overlap, and the first and last radius may
        not be longer than the segment to the first or last pose.
    orientation : array_like, shape (3, 3) or (m, 3, 3), optional
        With positions ``(m, 3)``: the tool's orientation, one kept along the
        path or one per waypoint. Not with poses.
    kind : {"circular", "smooth"}
        The position blend: a circular arc (curvature jumps where it meets the
        lines), or two clothoids (curvature continuous, for jerk-limited timing).

    Returns
    -------
    ToolBlendPath
        Arc-length parameterised, ``s`` in ``[0, length]`` (m); map it with
        :func:`armtraj.joint_path` and time it with :func:`armtraj.time_optimal`.

    Raises
    ------
    ValueError
        Poses not rigid or of the wrong shape; a repeated position; a radius
        negative, longer than its end segment, or overlapping its neighbour's
        sphere (naming the waypoints and by how much); a blend so tight (a
        near reversal) that it could not be run; ``kind`` unknown.

    Examples
    --------
    A right-angle corner with a blend sphere of 0.1 m: the path leaves the first
    line 0.1 m before the corner and passes it at ``0.1 tan(pi / 8)``:

    >>> import numpy as np
    >>> path = tool_blend([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]], 0.1, orientation=np.eye(3))
    >>> bool(abs(path.deviation[0] - 0.1 * np.tan(np.pi / 8)) < 1e-12)
    True
    >>> T = path(path.sphere_s[0])
    >>> np.round(T[:, :3, 3], 12).tolist()
    [[0.9, 0.0, 0.0], [1.0, 0.1, 0.0]]
    """
    T = _poses(poses, orientation)
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    m = T.shape[0]
    r = _radii(blend_radius, m)
    p = T[:, :3, 3]
    seg, dirs = _segments(p)
    r = _fit(seg, r)
    corners = _corners(dirs)
    _refuse_tight(kind, corners, r, seg)
    tangent = np.where(corners.straight, 0.0, r)  # Pilz: the blend leaves each line on the sphere
    pieces, mid = _build(kind, p, dirs, seg, corners, tangent)
    implied = np.zeros(m - 2)
    if np.any(tangent > 0):
        sel = tangent > 0
        implied[sel] = tangent[sel] * _deviation_per_length(kind, _subset(corners, sel))
    cusps = mid[1:-1][~corners.straight & (tangent == 0)]
    geometry = BlendedPath(p, (), kind, float(implied.max(initial=0.0)), pieces, tangent, mid, cusps,
                           mid[1:-1][_passes(corners, tangent, seg)])
    sphere = _sphere(geometry, corners, r, mid)
    w = _rotvec(np.einsum("nij,nkj->nik", T[1:, :3, :3], T[:-1, :3, :3]))
    turns = _turn_table(T[:, :3, :3], seg, r, sphere, geometry.length)
    knots = np.unique(np.concatenate([geometry.breakpoints, turns.knots, mid]))
    knots = _merged(knots[(knots >= 0.0) & (knots <= geometry.length)], MIN_PIECE_RTOL * geometry.length)
    timing = Trajectory(tuple(Segment(a, b, [[1.0, 0.0]]) for a, b in zip(knots[:-1], knots[1:])), "arc_length", {})
    stops = _stops(corners, r, w / seg[:, None], mid)
    return ToolBlendPath(T[0].copy(), T[-1].copy(), timing, _rotvec(T[-1, :3, :3] @ T[0, :3, :3].T), r, kind,
                         geometry, turns, sphere, stops, T)


def _passes(corners, tangent, seg):
    """The straight corners whose waypoint is no knot of the position: not where a neighbour's blend ends."""
    reached = np.zeros(corners.straight.size, dtype=bool)
    reached[1:] |= tangent[:-1] >= seg[1:-1]  # the blend before ends on the waypoint
    reached[:-1] |= tangent[1:] >= seg[1:-1]  # the blend after starts on it
    return corners.straight & ~reached


def _merged(knots, tol):
    """Increasing knots with those within ``tol`` of the one before dropped (one knot computed two ways), the
    ends kept."""
    keep = [knots[0]]
    for k in knots[1:-1]:
        if k - keep[-1] > tol and knots[-1] - k > tol:
            keep.append(k)
    return np.array(keep + [knots[-1]])


def _sphere(geometry, corners, r, mid):
    """Per interior waypoint, the arc lengths ``(enter, leave)`` of its sphere: the blend's ends, read from the
    geometry's knots (a straight pass: ``mid -+ r``; radius 0: ``mid`` twice)."""
    knots = geometry.breakpoints
    out = np.repeat(mid[1:-1, None], 2, axis=1)
    for k in range(r.size):
        if r[k] == 0:
            continue
        if corners.straight[k]:
            out[k] = mid[k + 1] - r[k], mid[k + 1] + r[k]
        else:
            out[k] = knots[knots < mid[k + 1]].max(), knots[knots > mid[k + 1]].min()
    return out
