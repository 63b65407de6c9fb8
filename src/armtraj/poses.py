"""Rigid-body poses: rotation vectors, SLERP and straight-line pose paths in task space.

A pose path moves the tool point along the straight line from ``T0`` to ``Tf``
and turns the tool about one fixed axis (spherical linear interpolation,
SLERP; Shoemake 1985), both under one scalar time scaling ``s(t)`` from 0 to 1
given by any armtraj generator (Spong et al. 2006, Sec. 5.6; paper Sec. III,
Experiment I: a straight-line path in task space):

.. math::

    p(t) = p_0 + s(t) (p_f - p_0), \\qquad R(t) = \\exp(s(t) [w]_\\times) R_0,
    \\qquad \\exp([w]_\\times) = R_f R_0^T,

so the twist is ``V = (dot s (p_f - p_0); dot s w)`` and its rate
``A = (ddot s (p_f - p_0); ddot s w)``, both in the base frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from . import _validate
from .interfaces import FIT_RTOL, TrajectoryLike
from .trajectory import Trajectory

if TYPE_CHECKING:  # pragma: no cover
    from scipy.interpolate import PPoly

__all__ = [
    "rotvec", "rotation_from_rotvec", "check_transform", "check_rotation", "nearest_rotation", "PosePath", "pose_path",
    "slerp",
]

#: Rigidity taken as exact: ``max |R^T R - I|`` of the 3x3 block and ``max |last row - (0, 0, 0, 1)|``.
RIGID_TOL = 1e-9
#: Rigidity taken as meant (rounding: a float32 pose, ~1e-7): between ``RIGID_TOL`` and this, the block is
#: replaced by its nearest rotation (:func:`nearest_rotation`) and the last row by ``(0, 0, 0, 1)``.
NEAR_RIGID_TOL = 1e-6


def nearest_rotation(R: npt.ArrayLike) -> np.ndarray:
    """The rotation nearest ``R`` (Frobenius norm): ``U V^T`` of the SVD ``R = U S V^T`` (polar factor).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Matrices with ``det R > 0`` (a rotation perturbed by rounding, e.g.
        printed to 4 decimals).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Rotations (``R^T R = I`` to rounding, ``det = +1``).

    Examples
    --------
    >>> R = np.round(rotation_from_rotvec([0.1, 0.2, 0.3]), 4)   # 4 decimals: 5e-5 from a rotation
    >>> Q = nearest_rotation(R)
    >>> bool(np.abs(Q.T @ Q - np.eye(3)).max() < 1e-12), bool(np.abs(Q - R).max() < 1e-4)
    (True, True)
    """
    R = _validate.finite(_validate.array(R, "R"), "R")
    if R.ndim < 2 or R.shape[-2:] != (3, 3):
        raise ValueError(f"R must have shape (..., 3, 3), got shape {R.shape}")
    size = np.abs(R).max(axis=(-2, -1), keepdims=True)  # k R has the nearest rotation of R (k > 0): scaled to
    R = R / np.where(size > 0, size, 1.0)  # entries of at most 1, its determinant neither overflows nor underflows
    if np.any(np.linalg.det(R) <= 0):
        raise ValueError("R must have det R > 0 (a reflection or a singular matrix has no nearest rotation)")
    U, _, Vt = np.linalg.svd(R)
    return U @ Vt


def _rigidity(R):
    """``max |R^T R - I|`` ``(...)`` and ``det R`` ``(...)`` of blocks ``(..., 3, 3)``."""
    gram = np.einsum("...ki,...kj->...ij", R, R) - np.eye(3)
    return np.abs(gram).max(axis=(-1, -2)), np.linalg.det(R)


def _at(name, mask):
    i = tuple(int(k) for k in np.argwhere(mask)[0]) if mask.ndim else ()
    return i, f"{name}{f' at index {i}' if i else ''}"


def _refuse_rotation(name, err, det, what):
    """Raise for the first block that is a reflection or beyond ``NEAR_RIGID_TOL`` from a rotation."""
    if np.any(det <= 0):
        i, where = _at(name, det <= 0)
        raise ValueError(
            f"{where} is not {what}: its 3x3 block has det = {float(det[i]):.3g}, a reflection or singular, not a "
            f"rotation (det = +1); check the sign of one axis (a left-handed frame)"
        )
    i, where = _at(name, err > NEAR_RIGID_TOL)
    raise ValueError(
        f"{where} is not {what}: its 3x3 block is {float(err[i]):.1e} from a rotation (max |R^T R - I|; up to "
        f"{NEAR_RIGID_TOL:g} is taken as rounding and re-orthonormalised); give more digits, or replace the block "
        f"by armtraj.poses.nearest_rotation(R) if that is what you meant"
    )


def check_rotation(R: npt.ArrayLike, name: str) -> np.ndarray:
    """``R`` as a float array ``(..., 3, 3)`` of rotations, else ``ValueError`` naming ``name``.

    As :func:`check_transform` for the 3x3 block: within ``RIGID_TOL`` of a
    rotation ``R`` is taken as it is, within ``NEAR_RIGID_TOL`` a copy is
    re-orthonormalised (:func:`nearest_rotation`), beyond that (or with
    ``det R < 0``) the message says how far it is.

    >>> check_rotation(np.eye(3, dtype=np.float32), "R").dtype
    dtype('float64')
    """
    R = _validate.array(R, name)
    if R.ndim < 2 or R.shape[-2:] != (3, 3):
        raise ValueError(f"{name} must be rotation matrices of shape (..., 3, 3), got shape {R.shape}")
    _validate.finite(R, name)
    err, det = _rigidity(R)
    if np.all(err <= RIGID_TOL) and np.all(det > 0):
        return R
    if np.any(det <= 0) or np.any(err > NEAR_RIGID_TOL):
        _refuse_rotation(name, err, det, "a rotation")
    R = R.copy()
    fix = err > RIGID_TOL
    if R.ndim > 2:
        R[fix] = nearest_rotation(R[fix])
    else:
        R = nearest_rotation(R)
    return R


def check_transform(T: npt.ArrayLike, name: str) -> np.ndarray:
    """``T`` as a float array ``(..., 4, 4)`` of rigid transforms, else ``ValueError`` naming ``name``.

    Rigidity is measured by ``max |R^T R - I|`` of the 3x3 block (relative:
    rotation entries are at most 1) and the last row's distance from
    ``(0, 0, 0, 1)``. Up to ``RIGID_TOL`` the transform is taken as it is; up to
    ``NEAR_RIGID_TOL`` (rounding, as of a float32 pose) a copy is returned with
    the block replaced by its nearest rotation and the row by ``(0, 0, 0, 1)``;
    beyond, or with ``det R < 0``, the message says how far it is and what to do.
    """
    if T is None:
        raise ValueError(f"{name} must be a 4x4 homogeneous transform (array_like, shape (..., 4, 4)), got None")
    arr = _validate.array(T, name)
    if arr.ndim < 2 or arr.shape[-2:] != (4, 4):
        raise ValueError(f"{name} must have shape (..., 4, 4), got shape {arr.shape}")
    _validate.finite(arr, name)
    err, det = _rigidity(arr[..., :3, :3])
    row = np.abs(arr[..., 3, :] - [0.0, 0.0, 0.0, 1.0]).max(axis=-1)
    if np.all(np.maximum(err, row) <= RIGID_TOL) and np.all(det > 0):
        return arr
    if np.any(det <= 0) or np.any(err > NEAR_RIGID_TOL):
        _refuse_rotation(name, err, det, "a rigid transform")
    if np.any(row > NEAR_RIGID_TOL):
        i, where = _at(name, row > NEAR_RIGID_TOL)
        raise ValueError(
            f"{where} is not a rigid transform: its last row is {float(row[i]):.1e} from (0, 0, 0, 1) (up to "
            f"{NEAR_RIGID_TOL:g} is taken as rounding); give a homogeneous transform with last row (0, 0, 0, 1)"
        )
    arr = arr.copy()  # near-rigid: meant as rigid, so made rigid
    arr[..., :3, :3] = check_rotation(arr[..., :3, :3], name)
    arr[..., 3, :] = [0.0, 0.0, 0.0, 1.0]
    return arr


def rotvec(R: npt.ArrayLike) -> np.ndarray:
    """Rotation vectors ``w`` ``(..., 3)`` (rad) with ``exp([w]_x) = R``, ``|w|`` in ``[0, pi]``.

    The inverse of :func:`rotation_from_rotvec`, accurate at every angle: near
    ``pi`` the axis comes from the symmetric part ``(R + R^T)/2 = c I + (1 - c) a a^T``.

    ``R`` must be rotations (:func:`check_rotation`: within rounding of one is
    re-orthonormalised, anything else a ``ValueError`` saying how far it is).

    >>> w = np.array([0.1, -0.2, 0.3])
    >>> np.allclose(rotvec(rotation_from_rotvec(w)), w)
    True
    """
    return _rotvec(check_rotation(R, "R"))


def _rotvec(R) -> np.ndarray:
    """:func:`rotvec` of float rotations ``(..., 3, 3)``, unchecked (the library's own products of rotations)."""
    vee = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    c = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    s = np.linalg.norm(vee, axis=-1) / 2.0
    theta = np.arctan2(s, c)
    small = s < 1e-6
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(small, 0.5 * (1.0 + theta**2 / 6.0), theta / np.where(small, 1.0, 2.0 * s))
    w = vee * factor[..., None]
    wide = c < 0.0  # theta > pi/2: the axis from the symmetric part, then its sign from vee
    if np.any(wide):
        Rw, cw, tw, vw = R[wide], c[wide], theta[wide], vee[wide]
        S = (Rw + np.swapaxes(Rw, -1, -2)) / 2.0 - cw[:, None, None] * np.eye(3)
        k = np.argmax(np.diagonal(S, axis1=-2, axis2=-1), axis=-1)
        col = np.take_along_axis(S, k[:, None, None], axis=-1)[..., 0]
        axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
        sign = np.where(np.einsum("...i,...i->...", axis, vw) < 0, -1.0, 1.0)
        w[wide] = axis * (sign * tw)[:, None]
    return w


def rotation_from_rotvec(w: npt.ArrayLike) -> np.ndarray:
    """Rotation matrices ``exp([w]_x)`` ``(..., 3, 3)`` of rotation vectors ``w`` ``(..., 3)`` (Rodrigues).

    Parameters
    ----------
    w : array_like, shape (..., 3)
        Rotation vectors: axis times angle (rad), each entry at most :data:`MAX_ANGLE` in magnitude.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        The rotation matrices, orthonormal to rounding.

    Raises
    ------
    ValueError
        ``w`` not of shape ``(..., 3)``, not finite, or an entry beyond :data:`MAX_ANGLE`.

    Examples
    --------
    >>> np.round(rotation_from_rotvec([0.0, 0.0, np.pi / 2]), 12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    w = _validate.as_vectors(w, "w")
    big = np.abs(w).max(axis=-1) > MAX_ANGLE
    if np.any(big):
        i, where = _at("w", big)
        raise ValueError(
            f"{where} is a rotation of about {float(np.abs(w[i]).max()):.3g} rad, beyond {MAX_ANGLE:g} rad, where "
            f"the angle modulo 2 pi is lost to rounding; give w reduced modulo 2 pi"
        )
    return _rotation_from_rotvec(w)


#: Largest rotation-vector entry (rad) :func:`rotation_from_rotvec` takes: beyond, ``|w| mod 2 pi`` has no digit left.
MAX_ANGLE = 1e15


def _rotation_from_rotvec(w) -> np.ndarray:
    """:func:`rotation_from_rotvec` of float vectors ``(..., 3)``, unchecked."""
    theta = np.linalg.norm(w, axis=-1)
    small = theta < 1e-6
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta**2 / 6.0, np.sin(theta) / safe)
    b = np.where(small, 0.5 - theta**2 / 24.0, (1.0 - np.cos(theta)) / safe**2)
    K = _skew(w)
    return np.eye(3) + a[..., None, None] * K + b[..., None, None] * (K @ K)


def _skew(w) -> np.ndarray:
    """``[w]_x`` ``(..., 3, 3)`` of vectors ``(..., 3)``: ``[w]_x v = w x v``."""
    K = np.zeros(w.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return K


def slerp(R0: npt.ArrayLike, Rf: npt.ArrayLike, s: npt.ArrayLike) -> np.ndarray:
    """Spherical linear interpolation ``exp(s [w]_x) R0`` with ``exp([w]_x) = Rf R0^T`` (Shoemake 1985).

    Parameters
    ----------
    R0, Rf : array_like, shape (3, 3)
        Rotations at ``s = 0`` and ``s = 1``.
    s : array_like, shape (N,) or scalar
        Path parameters (dimensionless).

    Returns
    -------
    ndarray, shape (N, 3, 3) (or (3, 3) for scalar ``s``)

    Examples
    --------
    >>> Rz = rotation_from_rotvec([0.0, 0.0, 1.0])
    >>> np.allclose(slerp(np.eye(3), Rz, 0.5), rotation_from_rotvec([0.0, 0.0, 0.5]))
    True
    """
    R0 = check_rotation(R0, "R0")
    Rf = check_rotation(Rf, "Rf")
    if R0.shape != (3, 3) or Rf.shape != (3, 3):
        raise ValueError(f"R0 and Rf must each be one 3x3 rotation, got shapes {R0.shape} and {Rf.shape}")
    w = _rotvec(Rf @ R0.T)
    s = _validate.finite(_validate.array(s, "s"), "s")
    if s.ndim > 1:
        raise ValueError(f"s must be a scalar or 1-D (path parameters), got shape {s.shape}")
    if s.size and float(np.abs(s).max()) * float(np.abs(w).max()) > MAX_ANGLE:
        raise ValueError(f"s must keep s * angle below {MAX_ANGLE:g} rad (beyond, the angle modulo 2 pi is lost), "
                         f"got |s| up to {float(np.abs(s).max()):.3g}")
    return _rotation_from_rotvec(s[..., None] * w) @ R0


@dataclass(frozen=True, eq=False, repr=False)
class PosePath(TrajectoryLike):
    """A straight-line tool path with SLERP orientation under one time scaling (module docstring).

    Built by :func:`pose_path`. ``path(t)`` gives poses; :meth:`evaluate`
    gives ``(T, V, A)``: poses ``(N, 4, 4)``, twists ``(N, 6)`` ordered
    ``(v; omega)`` in m/s and rad/s, and their rates ``(N, 6)`` in m/s^2 and
    rad/s^2, all in the base frame (what :func:`armtraj.task_to_joint` and
    :func:`armtraj.joint_path` read).

    A :class:`armtraj.interfaces.TrajectoryLike` through six coordinates
    (:meth:`coordinates`): the tool position ``p(t)`` (m) and the rotation
    vector ``s(t) w`` (rad) that turns the start orientation into ``R(t)``
    (``R(t) = exp([s w]_x) R0``). The axis ``w`` is fixed, so the coordinates'
    derivatives are exactly the twist ``V`` and its rate ``A``; ``at_rate``
    (space ``"task"``), ``plot`` and :func:`armtraj.concatenate` read them, and
    :meth:`to_ppoly` is exact (both are the timing's polynomials times
    constant vectors). Its knots are the timing's breakpoints. As a path for
    :func:`armtraj.time_optimal` it is refused (its ``evaluate`` gives poses):
    time it in joint space through :func:`armtraj.joint_path`.
    """

    T0: np.ndarray
    Tf: np.ndarray
    timing: Trajectory
    axis_angle: np.ndarray  # w with exp([w]_x) = Rf R0^T, rad

    method = "pose"
    space = "task"
    evaluates_coordinates = False
    #: Default labels of the six coordinates (:meth:`plot`).
    axis_names = ("x", "y", "z", "rx", "ry", "rz")

    @property
    def t0(self) -> float:
        """Start time (s), the timing's."""
        return self.timing.t0

    @property
    def tf(self) -> float:
        """End time (s), the timing's."""
        return self.timing.tf

    @property
    def n_axes(self) -> int:
        """6: the coordinates (position; rotation vector from the start orientation)."""
        return 6

    @property
    def breakpoints(self) -> np.ndarray:
        """The timing's segment joints (s): where the twist's rate may jump."""
        return self.timing.breakpoints

    def _gains(self) -> tuple[np.ndarray, np.ndarray]:
        """``(offset, gain)`` ``(6,)``: the coordinates are ``offset + s(t) gain``."""
        return np.r_[self.T0[:3, 3], 0.0, 0.0, 0.0], np.r_[self.Tf[:3, 3] - self.T0[:3, 3], self.axis_angle]

    def coordinates(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x, V, A)`` at ``t``: ``x = (p; s w)`` ``(N, 6)`` (m; rad), its rate the twist ``V``, then ``A``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[t0, tf]``.

        Returns
        -------
        x, V, A : ndarray, shape (N, 6) (``(6,)`` for scalar ``t``)
            Position (m) and rotation vector from the start orientation (rad);
            twist ``(v; omega)`` (m/s, rad/s); its rate (m/s^2, rad/s^2).

        Examples
        --------
        >>> import armtraj
        >>> Tf = np.eye(4); Tf[:3, :3] = rotation_from_rotvec([0.0, 0.0, 1.0]); Tf[:3, 3] = [1.0, 0.0, 0.0]
        >>> x, V, A = pose_path(np.eye(4), Tf, armtraj.cubic([0.0], [1.0], tf=2.0)).coordinates([1.0])
        >>> x.round(6).tolist(), V.round(6).tolist()
        ([[0.5, 0.0, 0.0, 0.0, 0.0, 0.5]], [[0.75, 0.0, 0.0, 0.0, 0.0, 0.75]])
        """
        offset, gain = self._gains()
        s, sd, sdd = self.timing.evaluate(t)  # (..., 1) each
        return offset + s * gain, sd * gain, sdd * gain

    def _motion(self, t):
        return self.coordinates(t)

    def to_ppoly(self, rtol: float = FIT_RTOL) -> "PPoly":
        """The six coordinates (:meth:`coordinates`) as a :class:`scipy.interpolate.PPoly`: exact, not a fit.

        Parameters
        ----------
        rtol : float
            Accepted for the interface (> 0) and not needed.

        Returns
        -------
        scipy.interpolate.PPoly
            ``c`` of shape ``(degree + 1, n_segments, 6)``: the timing's
            pieces times ``(p_f - p_0; w)``, ``p_0`` added to the constant
            term; ``pp.exact`` is ``True``, ``pp.fit_error`` ``0.0``.
        """
        from scipy.interpolate import PPoly

        _validate.positive(rtol, "rtol")
        offset, gain = self._gains()
        timing = self.timing.to_ppoly()
        c = timing.c[:, :, :1] * gain  # (d + 1, K, 6)
        c[-1] += offset
        pp = PPoly(c, timing.x, extrapolate=False)
        pp.exact, pp.fit_error = True, 0.0
        return pp

    def _parts(self, t):
        s, sd, sdd = (np.asarray(v)[..., 0] for v in self.timing.evaluate(t))
        return s, sd, sdd

    def evaluate(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(T, V, A)`` at times ``t`` (s): ``(N, 4, 4)``, ``(N, 6)``, ``(N, 6)`` (no ``N`` for scalar ``t``).

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times, s, within ``[t0, tf]``.

        Returns
        -------
        T : ndarray, shape (N, 4, 4)
            Tool poses, base frame, m.
        V : ndarray, shape (N, 6)
            Twists ``(v; omega)``, m/s and rad/s, base frame.
        A : ndarray, shape (N, 6)
            Their rates, m/s^2 and rad/s^2.
        """
        s, sd, sdd = self._parts(t)
        dp = self.Tf[:3, 3] - self.T0[:3, 3]
        w = self.axis_angle
        theta = math.hypot(*w)  # (no square to underflow: a rotation of 1e-300 rad is one)
        th = theta if theta > 0 else 1.0  # (no rotation: K = 0, R = R0 whatever the factors)
        # exp([s w]_x) R0 = R0 + sin(s theta) / theta K R0 + 2 (sin(s theta / 2) / theta)^2 K^2 R0 (K = [w]_x, a fixed
        # axis): two constant matrices times a factor per sample, no product of 3 x 3 matrices per sample (the half
        # angle's sine keeps 1 - cos(s theta) to its digits at small angles)
        K = _skew(w)
        R0 = self.T0[:3, :3]
        KR0 = K @ R0
        half = np.sin(0.5 * th * s) / th
        T = np.empty(np.shape(s) + (4, 4))
        T[..., :3, :3] = R0 + np.multiply.outer(np.sin(th * s) / th, KR0) + np.multiply.outer(2.0 * half * half, K @ KR0)
        T[..., :3, 3] = self.T0[:3, 3] + s[..., None] * dp
        T[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
        rates = np.concatenate([dp, w])
        V, A = np.multiply.outer(sd, rates), np.multiply.outer(sdd, rates)
        return T, V, A

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Poses ``(N, 4, 4)`` at times ``t`` (s)."""
        return self.evaluate(t)[0]


def pose_path(T0: npt.ArrayLike, Tf: npt.ArrayLike, timing: Trajectory) -> PosePath:
    """A straight-line pose path from ``T0`` to ``Tf`` timed by ``timing`` (module docstring).

    Parameters
    ----------
    T0, Tf : array_like, shape (4, 4)
        Start and end tool poses (rigid transforms, translations in m).
    timing : Trajectory
        A 1-axis trajectory ``s(t)`` from 0 at ``timing.t0`` to 1 at
        ``timing.tf`` (e.g. ``armtraj.cubic([0], [1], tf)``, ``armtraj.lspb``,
        ``armtraj.trapezoid``); its derivatives give the twist and its rate.

    Returns
    -------
    PosePath

    Examples
    --------
    >>> import armtraj
    >>> T0 = np.eye(4)
    >>> Tf = np.eye(4); Tf[:3, :3] = rotation_from_rotvec([0.0, 0.0, np.pi / 2]); Tf[:3, 3] = [1.0, 0.0, 0.0]
    >>> path = pose_path(T0, Tf, armtraj.cubic([0.0], [1.0], tf=2.0))
    >>> T, V, A = path.evaluate([0.0, 1.0, 2.0])
    >>> np.round(T[1, :3, 3], 6).tolist(), np.round(V[1], 6).tolist()
    ([0.5, 0.0, 0.0], [0.75, 0.0, 0.0, 0.0, 0.0, 1.178097])
    """
    T0 = check_transform(T0, "T0")
    Tf = check_transform(Tf, "Tf")
    if T0.shape != (4, 4) or Tf.shape != (4, 4):
        raise ValueError(f"T0 and Tf must each be one 4x4 transform, got shapes {T0.shape} and {Tf.shape}")
    if not isinstance(timing, Trajectory):
        raise ValueError(
            f"timing must be an armtraj Trajectory s(t) from 0 to 1 (e.g. armtraj.cubic([0], [1], tf)), "
            f"got {type(timing).__name__}"
        )
    if timing.n_axes != 1:
        raise ValueError(f"timing must have 1 axis (the path parameter s), got {timing.n_axes}")
    s0, sf = float(timing(timing.t0)[0]), float(timing(timing.tf)[0])
    if abs(s0) > 1e-9 or abs(sf - 1.0) > 1e-9:
        raise ValueError(f"timing must run from s = 0 at t0 to s = 1 at tf, got s(t0) = {s0:g}, s(tf) = {sf:g}")
    w = _rotvec(Tf[:3, :3] @ T0[:3, :3].T)
    return PosePath(T0.copy(), Tf.copy(), timing, w)
