"""Tuned hand-written numpy for the formulas armtraj lambdifies: the benchmark's reference.

Each function computes exactly what the armtraj call it is timed against
computes (bench.py checks that the outputs agree before timing), written
the way one would by hand for speed: closed forms with shared
subexpressions, component arrays instead of stacked matrices, in-place
``out=`` arithmetic into axis-major buffers returned as ``(N, ...)`` views
(so every ufunc runs over N contiguous samples), no input validation.
"""

from __future__ import annotations

import numpy as np


# --- trajectories -----------------------------------------------------------------------


def horner_into(out, coeffs, tau):
    """``out[i, :] = sum_j coeffs[i, j] tau^(deg - j)``, in place; ``out`` (n_axes, N), ``coeffs`` (n_axes, deg+1).

    Axis-major layout: every ufunc runs over N contiguous samples with the
    coefficient column broadcast, instead of over (N, 3) rows of three.
    """
    if coeffs.shape[1] == 1:
        out[...] = coeffs[:, :1]
        return out
    np.multiply(tau, coeffs[:, :1], out=out)
    out += coeffs[:, 1:2]
    for j in range(2, coeffs.shape[1]):
        out *= tau
        out += coeffs[:, j : j + 1]
    return out


def derivative(coeffs):
    """Coefficients of d/dtau (highest power first), one fewer column."""
    deg = coeffs.shape[1] - 1
    return coeffs[:, :-1] * np.arange(deg, 0, -1, dtype=float)


def _trim(c):
    """Drop leading all-zero columns (keep at least one)."""
    nz = np.flatnonzero(np.any(c != 0, axis=0))
    return c[:, nz[0]:] if nz.size else c[:, -1:]


def piecewise_plan(starts, local):
    """Precompute ``(starts, [(c, c', c'') per segment])`` from local coefficients, true degrees."""
    out = []
    for c in local:
        c = _trim(c)
        d1 = derivative(c) if c.shape[1] > 1 else np.zeros_like(c)
        d2 = derivative(d1) if d1.shape[1] > 1 else np.zeros_like(d1)
        out.append((c, d1, d2))
    return np.asarray(starts, dtype=float), out


def piecewise_evaluate(t, plan):
    """Positions, velocities, accelerations at sorted times ``t``: ``(N, n_axes)`` views of axis-major buffers."""
    starts, coeffs = plan
    n_axes = coeffs[0][0].shape[0]
    p = np.empty((n_axes, t.size))
    v = np.empty_like(p)
    a = np.empty_like(p)
    if len(starts) == 1:
        bounds = (0, t.size)
    else:
        bounds = np.concatenate([[0], np.searchsorted(t, starts[1:], side="left"), [t.size]])
    for k, (c, d1, d2) in enumerate(coeffs):
        lo, hi = bounds[k], bounds[k + 1]
        if hi <= lo:
            continue
        tau = t[lo:hi] - starts[k] if starts[k] != 0 else t[lo:hi]
        horner_into(p[:, lo:hi], c, tau)
        horner_into(v[:, lo:hi], d1, tau)
        horner_into(a[:, lo:hi], d2, tau)
    return p.T, v.T, a.T


def cubic_coeffs(p0, pf, T):
    """Rest-to-rest cubic in tau = t - t0 (Spong eq. 5.4 with v0 = vf = 0), highest power first."""
    d = pf - p0
    return np.stack([-2 * d / T**3, 3 * d / T**2, np.zeros_like(d), p0], axis=1)


def cubic_positions(p0, pf, T, t):
    """Plan + sample positions of a rest-to-rest cubic (what Modern Robotics JointTrajectory gives)."""
    c = cubic_coeffs(p0, pf, T)
    out = np.empty((p0.size, t.size))
    return horner_into(out, c, t).T


# --- the articulated arm (paper Sec. II, Fig. 3 DH table) ---------------------------------------


def fk(q, l1, l2, l3):
    q1, q2, q3 = q[:, 0], q[:, 1], q[:, 2]
    q23 = q2 + q3
    r = l2 * np.cos(q2) + l3 * np.cos(q23)
    out = np.empty((3, q.shape[0]))  # axis-major, returned as an (N, 3) view
    np.multiply(np.cos(q1), r, out=out[0])
    np.multiply(np.sin(q1), r, out=out[1])
    out[2] = l1 - l2 * np.sin(q2) - l3 * np.sin(q23)
    return out.T


def jacobian(q, l1, l2, l3):
    q1, q2, q3 = q[:, 0], q[:, 1], q[:, 2]
    c1, s1 = np.cos(q1), np.sin(q1)
    c2, s2 = np.cos(q2), np.sin(q2)
    q23 = q2 + q3
    c23, s23 = np.cos(q23), np.sin(q23)
    r = l2 * c2 + l3 * c23
    h = l2 * s2 + l3 * s23
    J = np.empty((3, 3, q.shape[0]))  # entry-major, returned as an (N, 3, 3) view
    np.multiply(-s1, r, out=J[0, 0])
    np.multiply(-c1, h, out=J[0, 1])
    np.multiply(-l3 * c1, s23, out=J[0, 2])
    np.multiply(c1, r, out=J[1, 0])
    np.multiply(-s1, h, out=J[1, 1])
    np.multiply(-l3 * s1, s23, out=J[1, 2])
    J[2, 0] = 0.0
    np.negative(r, out=J[2, 1])
    np.multiply(-l3, c23, out=J[2, 2])
    return J.transpose(2, 0, 1)


def ik(x, l1, l2, l3):
    """Elbow-down geometric IK (paper Sec. II-B), no reach check."""
    X, Y, Z = x[:, 0], x[:, 1], x[:, 2]
    q = np.empty((3, x.shape[0]))  # axis-major, returned as an (N, 3) view
    np.arctan2(Y, X, out=q[0])
    r2 = X * X + Y * Y
    s = l1 - Z
    D = (r2 + s * s - (l2 * l2 + l3 * l3)) / (2 * l2 * l3)
    sin3 = -np.sqrt(np.maximum(0.0, 1.0 - D * D))  # elbow down: q3 <= 0
    np.arctan2(sin3, D, out=q[2])
    q[1] = np.arctan2(s, np.sqrt(r2)) - np.arctan2(l3 * sin3, l2 + l3 * D)
    return q.T


def task_to_joint(x, xd, xdd, l1, l2, l3):
    """IK, qd = J^-1 xd, qdd = J^-1 (xdd - dJ/dt qd), by Cramer's rule on the closed-form J.

    For the articulated arm J^-1 has a closed form: with r = l2 c2 + l3 c23,
    h = l2 s2 + l3 s23, det J = -l2 l3 r s3 (singular at r = 0 and s3 = 0).
    """
    q = ik(x, l1, l2, l3)
    q[:, 0] = np.unwrap(q[:, 0])  # q1 = atan2(y, x) and q2 (a difference of atan2s) can wrap;
    q[:, 1] = np.unwrap(q[:, 1])  # q3 = atan2(-sqrt(1 - D^2), D) lies in [-pi, 0] and cannot
    q1, q2, q3 = q[:, 0], q[:, 1], q[:, 2]
    c1, s1 = np.cos(q1), np.sin(q1)
    c2, s2 = np.cos(q2), np.sin(q2)
    q23 = q2 + q3
    c23, s23 = np.cos(q23), np.sin(q23)
    s3 = np.sin(q3)
    r = l2 * c2 + l3 * c23
    h = l2 * s2 + l3 * s23

    def solve(bx, by, bz):
        # J = [[-s1 r, -c1 h, -c1 l3 s23], [c1 r, -s1 h, -s1 l3 s23], [0, -r, -l3 c23]]
        u = c1 * bx + s1 * by  # radial component
        w = c1 * by - s1 * bx  # tangential component: r w1 = w
        w1 = w / r
        # [-h, -l3 s23; -r, -l3 c23] [w2; w3] = [u; bz], det = l3 (h c23 - r s23) = -l2 l3 s3
        det = -l2 * l3 * s3
        w2 = (-l3 * c23 * u + l3 * s23 * bz) / det
        w3 = (-h * bz + r * u) / det
        return w1, w2, w3

    qd1, qd2, qd3 = solve(xd[:, 0], xd[:, 1], xd[:, 2])
    # dJ/dt qd, written out from d/dt of the J entries
    w23 = qd2 + qd3
    dr = -l2 * s2 * qd2 - l3 * s23 * w23
    dh = l2 * c2 * qd2 + l3 * c23 * w23
    a1 = -c1 * qd1 * r - s1 * dr
    a2 = s1 * qd1 * h - c1 * dh
    a3 = s1 * qd1 * l3 * s23 - c1 * l3 * c23 * w23
    b1 = -s1 * qd1 * r + c1 * dr
    b2 = -c1 * qd1 * h - s1 * dh
    b3 = -c1 * qd1 * l3 * s23 - s1 * l3 * c23 * w23
    jdx = a1 * qd1 + a2 * qd2 + a3 * qd3
    jdy = b1 * qd1 + b2 * qd2 + b3 * qd3
    jdz = -dr * qd2 + l3 * s23 * w23 * qd3
    qdd1, qdd2, qdd3 = solve(xdd[:, 0] - jdx, xdd[:, 1] - jdy, xdd[:, 2] - jdz)
    return q, np.stack([qd1, qd2, qd3]).T, np.stack([qdd1, qdd2, qdd3]).T
