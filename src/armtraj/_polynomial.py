"""Polynomial pieces as numbers: Taylor shifts, coefficients in local time, the power rule, evaluation.

The arithmetic under :class:`armtraj.Trajectory`, apart from the type: a
trajectory holds its pieces as one array of local coefficients ``coef``
``(K, n_axes, width)`` (highest power first, in ``tau = t - t_start``) and
the breakpoints ``(K + 1,)``; the functions here take those arrays.

- :func:`shift_coeffs`: a Taylor shift (local <-> absolute time);
  :func:`stretched`: coefficients in unit time written in local time, or the
  durations that can be;
- :func:`power_rule`: ``d^r/dtau^r tau^p = p!/(p - r)! tau^(p - r)``, the one
  table both evaluations below read;
- :func:`power_sum`: few samples, every order at once as one matrix product
  with the powers of ``tau`` (the per-call cost is what counts);
- :func:`derivative_tables` and :func:`horner_pieces`: many samples, Horner's
  rule in place piece by piece (the per-sample cost is what counts).

The two evaluations agree to rounding (a few ulps of the values' size).
"""

from __future__ import annotations

import math
from functools import lru_cache
from math import comb

import numpy as np
import numpy.typing as npt

from . import _validate

__all__ = ["ORDERS", "shift_coeffs", "stretched", "power_rule", "power_sum", "derivative_tables", "horner_pieces",
           "pad"]

#: Orders every evaluation gives: position, velocity, acceleration, jerk (one product shape for every call).
ORDERS = 4
_TINY = float(np.finfo(float).tiny)
#: Smallest highest-power coefficient (relative to the motion) :func:`stretched` writes: a subnormal float of this
#: size still holds it to ~2.5e-12.
_RESOLVABLE = 2e-312


def shift_coeffs(coeffs: npt.ArrayLike, delta: float) -> np.ndarray:
    """Coefficients (highest power first, last axis) of ``s -> p(s + delta)``.

    A Taylor shift by one matrix product: with coefficients lowest power first,
    ``a'_k = sum_{j >= k} C(j, k) delta^(j - k) a_j``.

    Parameters
    ----------
    coeffs : ndarray, shape (..., degree + 1)
        Polynomial coefficients, highest power first.
    delta : float
        The shift, in the polynomial's variable.

    Returns
    -------
    ndarray, shape (..., degree + 1)

    >>> shift_coeffs(np.array([1.0, 0.0, 0.0]), 2.0)   # (s + 2)^2
    array([1., 4., 4.])
    """
    c = _validate.array(coeffs, "coeffs")
    if c.ndim == 0 or c.shape[-1] == 0:
        raise ValueError(f"coeffs must have shape (..., degree + 1) with degree + 1 >= 1, got shape {c.shape}")
    delta = _validate.scalar(delta, "delta")
    if delta == 0:
        return c.copy()
    binom, power = _shift_tables(c.shape[-1])
    with np.errstate(over="ignore", invalid="ignore"):
        shift = np.where(power >= 0, binom * float(delta) ** np.maximum(power, 0), 0.0)
        return (c[..., ::-1] @ shift)[..., ::-1]  # a' = a @ M, lowest power first


@lru_cache(maxsize=None)
def _shift_tables(n):
    """``C(j, k)`` and ``j - k`` for ``j, k < n`` (negative where ``j < k``)."""
    j, k = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    binom = np.array([[float(comb(a, b)) if a >= b else 0.0 for b in range(n)] for a in range(n)])
    return binom, j - k


def stretched(u: np.ndarray, powers: npt.ArrayLike, T: float, method: str, span: str = "the duration") -> np.ndarray:
    """Coefficients in ``tau`` of ``sum_j u_j (tau / T)^j``: row ``j`` of ``u`` divided by ``T^powers[j]``.

    Each row is divided by ``T`` one factor at a time, so a coefficient is as
    exact as the float range allows for any ``T`` (``T^5`` may overflow where
    ``u / T^5`` does not). Raises ``ValueError`` (naming ``span``, the duration
    in the caller's terms, and the durations that would work) where the
    polynomial cannot be written in local time: a coefficient beyond the float
    range, or the highest-power one so far below the normal range that
    rounding loses more than ``1e-12`` of it (``max |u| / T^degree < 2e-312``:
    the end state would be lost; a motion given in subnormal numbers keeps
    the precision it has).

    Parameters
    ----------
    u : ndarray, shape (rows, n_axes)
        Coefficients in unit time ``tau / T``, finite.
    powers : array_like of int, shape (rows,)
        The power of ``tau`` of each row.
    T : float
        The duration (s), > 0.
    method : str
        The caller's name, for the message.
    span : str
        What ``T`` is called in the caller's terms (``"tf - t0"``).

    Returns
    -------
    ndarray, shape (rows, n_axes)
    """
    powers = np.asarray(powers)
    deg = int(powers.max())
    size = float(np.abs(u).max())
    with np.errstate(over="ignore", under="ignore"):
        coef = np.array(u, dtype=float)
        resolved = size
        for k in range(deg):
            coef[powers > k] /= T
            resolved /= T
    if not np.isfinite(coef).all():
        shortest = (size / 1.7e308) ** (1 / deg)
        raise ValueError(
            f"{method}: over {span} = {T:.3g} s the polynomial coefficients overflow the float range (beyond "
            f"1.8e308); for this motion durations down to about {shortest:.1g} s work: give the times in a smaller "
            f"unit (e.g. ms) or the positions in a larger one"
        )
    if size >= _TINY and resolved < _RESOLVABLE:  # (a motion given in subnormal numbers keeps their precision)
        log_u = math.log10(size)
        longest = 10 ** ((log_u - math.log10(_RESOLVABLE)) / deg)
        raise ValueError(
            f"{method}: over {span} = {T:.3g} s a motion of about {size:.1g} (units of the points) has a t^{deg} "
            f"coefficient of about 1e{round(log_u - deg * math.log10(T))}, so far below the float range (2.2e-308) "
            f"that rounding would lose its end state; for this motion durations up to about {longest:.1g} s work: "
            f"give the times in a larger unit (e.g. hours) or the positions in a smaller one"
        )
    return coef


# --- the power rule, and evaluation --------------------------------------------------------------


@lru_cache(maxsize=None)
def power_rule(width: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``d^r/dtau^r tau^p = p!/(p - r)! tau^(p - r)`` for coefficients of ``width`` (powers ``width - 1, ..., 0``).

    The orders are ``r = 0, ..., ORDERS - 1``; a power below the order has
    factor 0. Computed once per width (``math.perm``), read by both
    evaluations (:func:`power_sum`, :func:`derivative_tables`).

    Parameters
    ----------
    width : int
        Number of coefficients, degree + 1, >= 1.

    Returns
    -------
    powers : ndarray, shape (width,)
        ``0.0, 1.0, ..., width - 1``: the powers of ``tau`` to raise.
    spread : ndarray, shape (width, ORDERS * width)
        ``tau^powers @ spread`` is, per order ``r`` and coefficient column
        ``j`` (power ``p``), ``p!/(p - r)! tau^(p - r)``: one nonzero per
        column, so each entry is that single product, exactly.
    factor : ndarray, shape (ORDERS, width)
        Per order and column: ``p!/(p - r)!``, 0 where ``p < r``.

    Examples
    --------
    >>> powers, spread, factor = power_rule(3)        # a quadratic: tau^2, tau, 1
    >>> factor.tolist()
    [[1.0, 1.0, 1.0], [2.0, 1.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    >>> (np.array([1.0, 3.0, 9.0]) @ spread).reshape(ORDERS, 3).tolist()   # at tau = 3
    [[9.0, 3.0, 1.0], [6.0, 1.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    cols = range(width - 1, -1, -1)
    factor = np.array([[math.perm(p, r) for p in cols] for r in range(ORDERS)], dtype=float)
    spread = np.zeros((width, ORDERS, width))
    for r in range(ORDERS):
        for j, p in enumerate(cols):
            spread[max(p - r, 0), r, j] = factor[r, j]
    spread = spread.reshape(width, ORDERS * width)
    powers = np.arange(width, dtype=float)
    for a in (powers, spread, factor):
        a.flags.writeable = False  # shared by every call (lru_cache)
    return powers, spread, factor


def power_sum(coef: np.ndarray, breaks: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Every order of the pieces ``coef`` at the times ``t``, as matrix products: ``(N, ORDERS, n_axes)``.

    For few samples the per-call cost is what counts: the powers of ``tau``
    are raised once (``(N, width)``), spread over the orders with the power
    rule's factors (:func:`power_rule`, one product) and multiplied with the
    coefficients of the sample's piece; no derivative tables are built. One
    piece (a point-to-point motion) is then a single matrix product; several
    are a stacked product over the samples, each with its own piece (the later
    one on a joint). Both compute ``sum_p (p!/(p - r)! tau^(p - r)) c_p``.

    Parameters
    ----------
    coef : ndarray, shape (K, n_axes, width)
        Local coefficients, highest power first, finite.
    breaks : ndarray, shape (K + 1,)
        Strictly increasing breakpoints (s); for one piece any pair ``(t0, tf)``
        of floats does (only ``t0`` is read).
    t : ndarray, shape (N,)
        Times (s) within ``[breaks[0], breaks[-1]]`` (checked by the caller).

    Returns
    -------
    ndarray, shape (N, ORDERS, n_axes)
        ``out[:, r]`` is the order-``r`` derivative.

    Examples
    --------
    >>> coef = np.array([[[1.0, 0.0, 0.0]]])           # tau^2 on [1, 3]
    >>> power_sum(coef, np.array([1.0, 3.0]), np.array([2.0, 3.0]))[:, :, 0].tolist()
    [[1.0, 2.0, 2.0, 0.0], [4.0, 4.0, 2.0, 0.0]]
    """
    K, n, width = coef.shape
    N = t.size
    # the powers tau ** powers, (N, width): one flat pow of each entry (no broadcast: a quarter less per call)
    tiled, spread = _power_tables(width, N)
    if K == 1:
        t0 = breaks[0]
        tau = t if t0 == 0 else t - t0
        V = np.power(tau.repeat(width), tiled).reshape(N, width).dot(spread).reshape(N * ORDERS, width)
        return V.dot(coef[0].T).reshape(N, ORDERS, n)  # rows of V: (sample, order)
    k = breaks[1:-1].searchsorted(t, "right")  # t on a joint: the later piece
    V = np.power((t - breaks[k]).repeat(width), tiled).reshape(N, width).dot(spread).reshape(N, ORDERS, width)
    return np.matmul(V, coef.transpose(0, 2, 1).take(k, axis=0))  # (N, ORDERS, w) @ (N, w, n)


@lru_cache(maxsize=256)
def _power_tables(width: int, N: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`power_rule`'s powers repeated for ``N`` samples ``(N * width,)`` (read-only: shared by calls) and its
    ``spread``."""
    powers, spread, _ = power_rule(width)
    tiled = np.tile(powers, N)
    tiled.flags.writeable = False
    return tiled, spread


def derivative_tables(coef: np.ndarray) -> tuple[np.ndarray, ...]:
    """Per order (position and its first three derivatives): the pieces' local coefficients ``(K, n_axes, w_r)``.

    Order ``r`` of pieces of width ``w`` has width ``max(w - r, 1)`` (its
    leading zeros dropped): each order from the previous one by the power
    rule of one derivative (:func:`power_rule`'s order-1 factors, ``p``), one
    array operation per order. What :func:`horner_pieces` reads.

    Parameters
    ----------
    coef : ndarray, shape (K, n_axes, width)
        Local coefficients, highest power first.

    Returns
    -------
    tuple of ndarray
        ``ORDERS`` arrays, order ``r`` of shape ``(K, n_axes, max(width - r, 1))``.

    Examples
    --------
    >>> tables = derivative_tables(np.array([[[1.0, 2.0, 3.0]]]))   # tau^2 + 2 tau + 3
    >>> [t[0, 0].tolist() for t in tables]
    [[1.0, 2.0, 3.0], [2.0, 2.0], [2.0], [0.0]]
    """
    width = coef.shape[2]
    step = power_rule(width)[2][1]  # d/dtau tau^p = p tau^(p - 1): p per column, highest first
    tables = [coef]
    for r in range(1, ORDERS):
        w = width - r
        tables.append(tables[-1][:, :, :w] * step[r - 1 : width - 1] if w > 0 else np.zeros_like(coef[:, :, :1]))
    return tuple(tables)


def horner_pieces(tables: tuple, starts: np.ndarray, t: np.ndarray, is_sorted: bool) -> list[np.ndarray]:
    """Orders ``tables`` (from :func:`derivative_tables`) at ``t``: Horner's rule in place, piece by piece.

    Each piece's samples are a contiguous slice when ``t`` is sorted (the
    usual case), else gathered; the rule runs over ``(n_axes, N)`` arrays,
    order by order, the layout a hand-tuned numpy loop would use.

    Parameters
    ----------
    tables : sequence of ndarray
        Per order, ``(K, n_axes, w_r)`` local coefficients, highest power first.
    starts : ndarray, shape (K,)
        Start times of the pieces (s), increasing.
    t : ndarray, shape (N,)
        Times (s), within the pieces (checked by the caller).
    is_sorted : bool
        Whether ``t`` is non-decreasing.

    Returns
    -------
    list of ndarray
        Per order, ``(n_axes, N)``; at a joint, the later piece's value.

    Examples
    --------
    >>> tables = derivative_tables(np.array([[[1.0, 0.0]], [[-1.0, 1.0]]]))   # tau, then 1 - tau
    >>> horner_pieces(tables[:2], np.array([0.0, 1.0]), np.array([0.5, 1.0, 1.5]), True)[0].tolist()
    [[0.5, 1.0, 0.5]]
    """
    """``[(n_axes, N)]`` per order of ``tables`` (per order, per piece ``(n_axes, w_r)``): Horner in place per piece."""
    n = tables[0][0].shape[0]
    out = [np.empty((n, t.size)) for _ in tables]
    if len(starts) == 1:
        pieces = [(slice(None), 0)]
    elif t.size < 2 or is_sorted:
        cuts = np.searchsorted(t, starts[1:], side="left")
        bounds = np.concatenate([[0], cuts, [t.size]])
        pieces = [(slice(bounds[k], bounds[k + 1]), k) for k in range(len(starts)) if bounds[k + 1] > bounds[k]]
    else:
        idx = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
        pieces = [(np.flatnonzero(idx == k), k) for k in np.unique(idx)]
    for sel, k in pieces:
        tau = t[sel] - starts[k] if starts[k] != 0 else t[sel]
        for order, o in zip(tables, out):
            if isinstance(sel, slice):
                horner_into(o[:, sel], order[k], tau)
            else:
                o[:, sel] = horner_into(np.empty((n, tau.size)), order[k], tau)
    return out


def horner_into(out: np.ndarray, coeffs: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``out[i] = sum_j coeffs[i, j] tau^(deg - j)`` in place, by Horner's rule; ``out`` ``(n_axes, N)``.

    Parameters
    ----------
    out : ndarray, shape (n_axes, N)
        Written in place.
    coeffs : ndarray, shape (n_axes, deg + 1)
        Highest power first.
    tau : ndarray, shape (N,)
        Local times (s).

    Returns
    -------
    ndarray
        ``out``.

    Examples
    --------
    >>> horner_into(np.empty((1, 2)), np.array([[2.0, 1.0]]), np.array([0.0, 3.0])).tolist()
    [[1.0, 7.0]]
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


def pad(local_list: list) -> np.ndarray:
    """Per-segment ``(n_axes, d_k + 1)`` arrays -> one ``(K, n_axes, max d + 1)`` array (leading zeros).

    Parameters
    ----------
    local_list : list of ndarray
        One ``(n_axes, d_k + 1)`` array per piece, highest power first, all with the same ``n_axes``.

    Returns
    -------
    ndarray, shape (K, n_axes, max d + 1)

    Examples
    --------
    >>> pad([np.array([[1.0, 2.0]]), np.array([[3.0]])]).tolist()
    [[[1.0, 2.0]], [[0.0, 3.0]]]
    """
    width = max(c.shape[1] for c in local_list)
    out = np.zeros((len(local_list), local_list[0].shape[0], width))
    for k, c in enumerate(local_list):
        out[k, :, width - c.shape[1] :] = c
    return out

