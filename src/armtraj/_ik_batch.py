"""The batch of :mod:`armtraj.ik`: Levenberg-Marquardt on every target at once, restarting failed attempts in it.

One working set of rows ``(target, first guess)`` iterates together (:class:`Rows`):
each iteration is one generated pose + Jacobian call and one batched solve for all
rows (structure of arrays: ``(entries, rows)``). Each step solves ``(J_s^T J_s + mu
|e|^2 I) du = J_s^T e`` (damping proportional to ``|e|^2``: Yamashita & Fukushima
2001, quadratic convergence near a solution), at most :data:`MAX_STEP` long; a step
that does not lower ``|e|`` is rejected and ``mu`` grows, one that does is taken and
``mu`` shrinks.

A row leaves when it converges (its target is then solved and every other row of
that target leaves too), stalls (:data:`STALL_AGE`), heads for a solution outside
the limits (:data:`NEAR_E`) or reaches ``max_iter``; a target left without rows gets
:data:`RESTART_SEEDS` new first guesses at once (``q0``, then the library
configurations nearest its pose, nearest first, then seeded random ones), up to
``budget`` per target; when few targets are left, each gets several rows at once
(topped up in batches: :data:`REFILL_FRACTION`). A row that starts from a library
configuration takes its first residual and Jacobian from a table
(:attr:`armtraj._ik_arm.ArmTables.library_posejac`), so its first step comes one
iteration sooner. Without ``q0`` every target starts from its
:data:`LOOKAHEAD_SEEDS` nearest library configurations and after
:data:`LOOKAHEAD_AGE` iterations keeps the most promising (smallest ``|e|`` + 10 x
distance outside the limits): a look ahead that finds the branch that converges
inside the limits more often than the nearest seed alone.

The iteration is unconstrained (projecting every step onto the limits stalls it on
their faces); a converged row is moved into the limits by whole turns of its
revolute joints, or onto a twin under the arm's discrete symmetries
(:attr:`armtraj._ik_arm.ArmTables.flips`), and solves its target only if it then lies
inside them, as the Robotics Toolbox's ``ik_LM`` does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._ik_arm import ArmTables

#: Most first guesses iterated at once per target (when few targets are left).
PARALLEL_SEEDS = 64

#: First guesses per target for a restart after all its attempts failed.
RESTART_SEEDS = 8

#: Rows the solver keeps busy once few targets are left: each unsolved target then iterates
#: ``min(PARALLEL_SEEDS, BUSY_ROWS // unsolved)`` seeds at once (a batch of a few rows costs what one row does).
BUSY_ROWS = 512

#: Without ``q0``: first guesses per target in the first round, and the iteration at which each target keeps
#: only its most promising one.
LOOKAHEAD_SEEDS = 2
LOOKAHEAD_AGE = 3

#: An attempt whose ``|e|^2`` fell less than ``1 / STALL_DROP``-fold in ``STALL_AGE`` iterations has stalled
#: (a local minimum, or too far): its place goes to a new first guess.
STALL_AGE = 10
STALL_DROP = 0.1

#: Damping ``lambda = mu |e|^2`` starts at ``mu = MU0``; the step is at most ``MAX_STEP`` long (rad, or scaled length).
MU0 = 0.03
MAX_STEP = 1.0

#: Rows count as converged at this fraction of the tolerance of the final FK check.
TOL_MARGIN = 0.1

#: Nearest library configurations tried per target before random ones.
RANKED_SEEDS = 64

#: Rows for targets that still have some (the top-ups to ``BUSY_ROWS``) are added only once they make this
#: fraction of the working set, or with a target that has none left: a refill costs about as much for a few
#: rows as for many.
REFILL_FRACTION = 0.25

#: An attempt whose ``|e|^2`` is below this and that lies outside the limits by more than ``NEAR_MARGIN |e|``
#: (rad, or scaled length) is abandoned before it converges there.
NEAR_E = 1e-5
NEAR_MARGIN = 10.0

#: With ``q0``: a target gets no top-up rows (:data:`BUSY_ROWS`) while its only attempt, from ``q0``, is younger than
#: this many iterations. A first guess near its solution (a path followed point by point) converges in two; library
#: rows beside it would only cost (a few targets got ``BUSY_ROWS`` rows each), or, converging in the same iteration,
#: replace its solution with another branch's. A target whose ``q0`` attempt fails restarts at once, as before.
Q0_GRACE = 3

#: Batch size from which :func:`solve_spd` factorises over the batch instead of calling LAPACK per matrix.
CHOLESKY_MIN = 300


# --- the linear algebra of a step -------------------------------------------------------------------


def cholesky_solve(A: np.ndarray, b: np.ndarray, overwrite: bool = False) -> np.ndarray:
    """``A^-1 b`` for symmetric positive definite ``A`` ``(d, d, w)``, ``b`` ``(d, w)``, over the batch.

    A Cholesky factorisation written out over the batch (one vector operation per
    entry, ~d^3/6 of them, on contiguous rows); reads only the lower triangle of
    ``A``. ``overwrite=True`` lets it work in ``A``'s lower triangle (a scratch
    matrix of the caller).
    """
    d, w = b.shape
    own = (lambda v: v) if overwrite else np.copy
    L = [[None] * d for _ in range(d)]
    inv = [None] * d
    for j in range(d):
        s = own(A[j, j])
        for k in range(j):
            s -= L[j][k] * L[j][k]
        inv[j] = 1.0 / np.sqrt(s)
        for i in range(j + 1, d):
            t = own(A[i, j])
            for k in range(j):
                t -= L[i][k] * L[j][k]
            L[i][j] = t * inv[j]
    y = [None] * d
    for i in range(d):
        t = own(b[i])
        for k in range(i):
            t -= L[i][k] * y[k]
        y[i] = t * inv[i]
    x = np.empty((d, w))
    for i in reversed(range(d)):
        t = y[i]
        for k in range(i + 1, d):
            t = t - L[k][i] * x[k]
        np.multiply(t, inv[i], out=x[i])
    return x


class BatchLU:
    """LU factors with partial pivoting of square matrices ``A`` ``(w, n, n)``, over the batch: ``PA = LU``.

    Gaussian elimination written out over the batch (structure of arrays ``(n, n, w)``: one vector operation per
    row of a step, ~n^2 / 2 steps), for the stacks of small Jacobians that ``numpy.linalg`` would factor one LAPACK
    call at a time (a 6 x 6 ``inv`` over 8000 matrices cost 10 ms, this 2-3 ms). The rows are exchanged where a
    column's largest magnitude is below the diagonal (partial pivoting, as LAPACK's ``getrf``: backward stable).
    A singular matrix gives non-finite solutions: check a measure first (:func:`armtraj._linalg.volume_ratio`).

    Parameters
    ----------
    A : ndarray, shape (w, n, n)
    overwrite : bool
        Whether ``A`` may be factored in place (a scratch array of the caller's, entry-major: ``moveaxis(A, 0, -1)``
        C-contiguous; otherwise it is copied anyway). By default ``A`` is left as it is.

    Attributes
    ----------
    det : ndarray, shape (w,)
        The determinants (the product of the pivots, with the exchanges' sign); ``inf`` or 0 where a determinant
        leaves the float range (entries of 1e120 or 1e-150 in a 6 x 6): the solutions do not.

    Examples
    --------
    >>> A = np.array([[[0.0, 2.0], [1.0, 1.0]]])  # needs a row exchange
    >>> lu = BatchLU(A)
    >>> lu.solve(np.array([[2.0, 2.0]])).tolist(), lu.det.tolist()
    ([[1.0, 1.0]], [-2.0])
    """

    def __init__(self, A: np.ndarray, overwrite: bool = False):
        w, n = A.shape[0], A.shape[-1]
        M = np.moveaxis(np.asarray(A, dtype=float), 0, -1)  # (n, n, w)
        if not (overwrite and M.flags.c_contiguous):  # our own copy, unless A is the caller's scratch in our layout
            M = M.copy(order="C")
        perm = np.repeat(np.arange(n)[:, None], w, axis=1)
        sign = np.ones(w)
        for k in range(n - 1):
            p = np.abs(M[k:, k]).argmax(axis=0) + k
            i = int(p[0])
            if (p == i).all():  # the same exchange for the whole batch (the usual case along a path): copies
                if i != k:
                    M[[k, i]] = M[[i, k]]
                    perm[[k, i]] = perm[[i, k]]
                    sign = -sign
            elif (p != k).any():  # exchange rows k and p (whole rows: the multipliers too), by selection
                top, ptop = M[k].copy(), perm[k].copy()
                for i in range(k + 1, n):
                    here = p == i
                    if here.any():
                        M[k] = np.where(here, M[i], M[k])
                        M[i] = np.where(here, top, M[i])
                        perm[k] = np.where(here, perm[i], perm[k])
                        perm[i] = np.where(here, ptop, perm[i])
                sign[p != k] *= -1.0
            f = M[k + 1:, k] / M[k, k]  # (n - k - 1, w): the multipliers, kept where the zeros would be
            M[k + 1:, k] = f
            M[k + 1:, k + 1:] -= f[:, None, :] * M[k, None, k + 1:]
        self.M, self.perm, self.n, self.w = M, perm, n, w
        with np.errstate(over="ignore", under="ignore"):  # beyond the float range: inf or 0 (see det)
            self.det = sign * np.prod(M[np.arange(n), np.arange(n)], axis=0)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``A^-1 b`` for right-hand sides ``b`` ``(w, n)``."""
        M, n = self.M, self.n
        y = np.asarray(b, dtype=float).T[self.perm, np.arange(self.w)]  # (n, w): P b
        for i in range(1, n):  # L y = P b (unit diagonal)
            y[i] -= (M[i, :i] * y[:i]).sum(axis=0)
        for i in reversed(range(n)):  # U x = y
            if i < n - 1:
                y[i] -= (M[i, i + 1:] * y[i + 1:]).sum(axis=0)
            y[i] /= M[i, i]
        return y.T


def solve_spd(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A^-1 b`` for symmetric positive definite ``A`` ``(d, d, w)``, ``b`` ``(d, w)`` (structure of arrays).

    Large batches: :func:`cholesky_solve`, which beats LAPACK's per-matrix calls of
    ``np.linalg.solve`` there; small batches: ``np.linalg.solve``.
    """
    if b.shape[1] < CHOLESKY_MIN:
        return np.linalg.solve(np.moveaxis(A, -1, 0), b.T[..., None])[..., 0].T
    return cholesky_solve(A, b)


def damped_step(J: np.ndarray, e: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Damped least-squares step ``(J^T J + lam I)^-1 J^T e`` ``(n, w)`` (scaled units, structure of arrays).

    ``J`` is ``(k, n, w)``, ``e`` ``(k, w)``, ``lam`` ``(w,)``. With more joints than
    task rows (``n > k``), the same step from the smaller system,
    ``J^T (J J^T + lam I)^-1 e`` (push-through identity).
    """
    k, n, w = J.shape
    if n <= k:
        if w < CHOLESKY_MIN:
            A = np.einsum("kiw,kjw->ijw", J, J)
            A.reshape(n * n, w)[:: n + 1] += lam
            return solve_spd(A, np.einsum("kiw,kw->iw", J, e))
        # the factorisation reads only the lower triangle: form just that (half the products)
        A = np.empty((n, n, w))
        for i in range(n):
            np.einsum("kw,kjw->jw", J[:, i], J[:, : i + 1], out=A[i, : i + 1])
        A.reshape(n * n, w)[:: n + 1] += lam
        return cholesky_solve(A, np.einsum("kiw,kw->iw", J, e), overwrite=True)
    B = np.einsum("iaw,jaw->ijw", J, J)
    B.reshape(k * k, w)[:: k + 1] += lam
    return np.einsum("kiw,kw->iw", J, solve_spd(B, e))


# --- convergence -----------------------------------------------------------------------------------------


def within(e2: np.ndarray, cos: np.ndarray | None, tol2: float, pose: bool) -> np.ndarray:
    """Rows ``(w,)`` whose squared scaled errors ``e2`` ``(k, w)`` are within ``tol2`` in position and, for a pose,
    in orientation with ``cos`` of the angle error > 0: the batch's test of convergence."""
    ok = e2[:3].sum(axis=0) <= tol2
    if pose:
        ok &= (e2[3:].sum(axis=0) <= tol2) & (cos > 0.0)
    return ok


def solved_at(tables: ArmTables, q: np.ndarray, P: np.ndarray, Rt: np.ndarray | None,
              tol: float, polish: bool = False) -> tuple[np.ndarray, ...]:
    """Which first guesses ``q`` ``(w, n)`` already solve their targets ``P`` ``(w, 3)`` (``Rt`` ``(w, 3, 3)``), and the
    geometric Jacobian there ``(w, k, n)`` (``k = 3`` rows for a position, 6 for a pose), from one generated pose
    and Jacobian call.

    Solved: within the margin of the batch's convergence test (:func:`within`, ``TOL_MARGIN * tol``: the test an
    iteration's result passes before it is returned) and inside the position limits as they are (no turn, no clip).
    A guess that passes is what :func:`armtraj.ik.solve` would return after its next step, to the rounding of that
    step: a path followed point by point from an accurate prediction (:class:`armtraj.timing.path_geometry.JointPath`)
    takes it as it is, with its Jacobian, and solves only the others.

    With ``polish``, a third array ``(w, n)``: every ``q`` moved by one Newton step toward its target from the same
    call (:func:`polish_scaled`, from the Jacobian scaled in that call's own buffer: only the step reads it), so that
    positions are exact to rounding, not only to ``tol``; the Jacobian is then the one at the polished joints (a
    second generated call: at the first, ``q' = J^-1 x'`` would carry the unpolished error, ``~ tol``, into the rates).
    """
    k = 3 if Rt is None else 6
    Pt = np.ascontiguousarray(P.T)
    Rtt = None if Rt is None else np.ascontiguousarray(np.moveaxis(Rt, 0, -1))
    if polish:
        e, Js, cos = tables.residual(np.ascontiguousarray(q.T), Pt, Rtt)
    else:
        B, J = _posejac(tables, q, k)
        e, cos = tables.pose_error(B[:12].reshape(3, 4, -1), Pt, Rtt)
    ok = within(e * e, cos, (TOL_MARGIN * tol) ** 2, Rt is not None)
    lo, hi = tables.qlim.T
    ok &= np.all((q >= lo) & (q <= hi), axis=1)
    if not polish:
        return ok, J
    qp = polish_scaled(tables, q, e, Js)
    return ok, _posejac(tables, qp, k)[1], qp  # the Jacobian where the joints are (q' = J^-1 x' consistent with q)


def _posejac(tables, q, k):
    """``(B, J)``: the generated pose rows and geometric Jacobian ``(12 + 6 n, w)`` of ``q`` ``(w, n)`` in one call,
    and the first ``k`` rows of that Jacobian ``(w, k, n)`` (a view)."""
    w = q.shape[0]
    flat = tables.posejac_rows(*np.ascontiguousarray(q.T), *tables.params)
    B = np.ascontiguousarray(np.asarray(flat, dtype=float).T)  # (12 + 6 n, w)
    return B, np.moveaxis(B[12:12 + k * tables.n].reshape(k, tables.n, w), -1, 0)


#: The largest unit-free Newton step :func:`polish_scaled` takes (a polish of a solution within the IK's tolerance,
#: ``~1e-10``, not a step of the solver: a larger one, near a singularity, is not taken).
POLISH_STEP = 1e-6


def polish_scaled(tables: ArmTables, q: np.ndarray, e: np.ndarray, Js: np.ndarray) -> np.ndarray:
    """``q`` ``(w, n)`` moved by one Newton step ``J^+ e`` toward its targets: from a solution within the IK's
    tolerance (``|e| ~ 1e-10``) to one within rounding (the error after the step is ``~ |e|^2``).

    ``e`` ``(k, w)`` the scaled residuals (:meth:`ArmTables.pose_error`) and ``Js`` ``(k, n, w)`` the scaled Jacobian
    at ``q`` (structure of arrays, :meth:`ArmTables.residual`: position rows over the arm's size, prismatic columns
    times it). The step is taken in that unit-free form (least squares of least norm for ``n > k``), damped by
    ``1e-14`` of ``|Js|^2`` so that a singular row stays finite. A row keeps its ``q`` where the step is not finite,
    longer than :data:`POLISH_STEP` or would take a row inside the position limits out of them (a polish never
    moves a solution out of them, nor clips it).
    """
    lam = 1e-14 * np.einsum("knw,knw->w", Js, Js) + np.finfo(float).tiny
    with np.errstate(all="ignore"):
        du = damped_step(Js, e, lam).T  # (w, n), unit-free
        out = q + du * tables.unit_scales
    lo, hi = tables.qlim.T
    inside = lambda a: np.all((a >= lo) & (a <= hi), axis=1)  # noqa: E731
    keep = (np.all(np.isfinite(du), axis=1) & (np.abs(du).max(axis=1, initial=0.0) <= POLISH_STEP)
            & (inside(out) | ~inside(q)))  # (one outside as it is: the solver turns or flips it after)
    return np.where(keep[:, None], out, q)


# --- the batch ----------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class BatchOutcome:
    """What :func:`solve_batch` found, per target ``(m,)``.

    ``q`` ``(m, n)``: solutions, or for unsolved targets the attempt with the smallest
    residual; ``iterations`` and ``searches``; ``limit``: ``(joint, angle, excess)`` of
    the attempt nearest the limits among those that converged (or nearly) only outside
    them, ``excess`` ``inf`` where there was none (:meth:`ArmTables.limit_excess`).
    """

    q: np.ndarray
    iterations: np.ndarray
    searches: np.ndarray
    limit: tuple[np.ndarray, np.ndarray, np.ndarray]


class SeedRanks:
    """Each target's library configurations by distance, found lazily: ``rank[t, a]`` is the ``a``-th nearest.

    ``D`` ``(m, L)`` are the distances (:meth:`ArmTables.seed_distances`), or a callable that
    gives them, called when the first rank is wanted; a rank found is marked used there
    (``inf``). ``near0`` ``(m, k0)``: the first ``k0`` ranks, already found; ``m``: the
    number of targets.
    """

    def __init__(self, D, n_lib: int, near0: np.ndarray | None, m: int):
        self._D, self.n_lib = D, n_lib
        self.rank = np.empty((m, n_lib), dtype=np.intp)
        self.known = np.zeros(m, dtype=int)  # how many leading ranks of each target are found
        if near0 is not None:
            self.rank[:, :near0.shape[1]], self.known[:] = near0, near0.shape[1]

    @property
    def D(self) -> np.ndarray:
        """The distances ``(m, L)``, computed on first use if they were given as a callable."""
        if callable(self._D):
            self._D = self._D()
        return self._D

    def find(self, t: np.ndarray, upto: np.ndarray) -> None:
        """Find the ranks ``< upto`` of targets ``t`` (distinct, ascending) not known yet.

        Nearest first, ties to the lower index: by rounds of argmin when a few more are
        wanted (the first round of all targets), else all the remaining ranks of a target
        at once (one partition, instead of one per restart).
        """
        need = upto - self.known[t]
        short = need > 0
        t, need = t[short], need[short]
        if not t.size:
            return
        if need.max() <= 4:
            self._by_rounds(t, need)
        else:
            self._all_remaining(t)

    def _by_rounds(self, t, need):
        D, rank, known = self.D, self.rank, self.known
        for r in range(int(need.max())):
            tr = t[need > r]
            j = np.argmin(D if tr.size == D.shape[0] else D[tr], axis=1)
            rank[tr, known[tr]] = j
            D[tr, j] = np.inf
            known[tr] += 1

    def _all_remaining(self, t):
        have = self.known[t]
        c = self.n_lib - int(have.min())  # the most ranks any of them still needs
        Dt = self.D[t]
        near = np.argpartition(Dt, c - 1, axis=1)[:, :c] if c < Dt.shape[1] else np.argsort(Dt, axis=1)
        near = np.sort(near, axis=1)
        near = np.take_along_axis(near, np.argsort(np.take_along_axis(Dt, near, axis=1), axis=1, kind="stable"), axis=1)
        pos = np.arange(c)
        fill = pos < (self.n_lib - have)[:, None]  # the used ranks are marked: the rest come in order
        rows = np.broadcast_to(t[:, None], fill.shape)[fill]
        self.rank[rows, (have[:, None] + pos)[fill]] = near[fill]
        self.known[t] = self.n_lib


class FirstGuesses:
    """First guesses of attempts: ``q0``, then the library by rank (:class:`SeedRanks`), then seeded random ones."""

    def __init__(self, tables: ArmTables, ranks: SeedRanks, q0: np.ndarray | None, rng: np.random.Generator):
        self.tables, self.ranks, self.q0, self.rng = tables, ranks, q0, rng
        self.lib_q = tables.library[0]
        self.n_q0 = 0 if q0 is None else 1

    def __call__(self, tids: np.ndarray, att: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """First guesses ``(n, rows)`` for targets ``tids`` at attempt numbers ``att``, and their library index (or -1).

        Attempt ``a`` (after ``q0``) of a target starts from its ``a``-th nearest library
        configuration while there are :data:`RANKED_SEEDS` of them, then from seeded random
        ones. The rows of one target are consecutive, attempt numbers ascending.
        """
        n_lib = self.ranks.n_lib
        out = np.empty((tids.size, self.tables.n))
        src = np.full(tids.size, -1)
        a = att - self.n_q0
        if self.n_q0:
            use = a < 0
            out[use] = self.q0[tids[use]]
        lib = (a >= 0) & (a < n_lib)
        if lib.any():
            sel = np.flatnonzero(lib)
            t, al = tids[sel], a[sel]
            last = np.ones(t.size, dtype=bool)  # each target's last (highest) attempt
            np.not_equal(t[1:], t[:-1], out=last[:-1])
            last = np.flatnonzero(last)
            self.ranks.find(t[last], al[last] + 1)
            src[sel] = self.ranks.rank[t, al]
            out[sel] = self.lib_q[src[sel]]
        rnd = a >= n_lib
        if rnd.any():
            out[rnd] = self.tables.random_q(self.rng, int(rnd.sum()))
        return np.ascontiguousarray(out.T), src


@dataclass(eq=False)
class Rows:
    """The working set, structure of arrays: per row its target ``tid``, joints ``q`` ``(n, w)``, scaled residual
    ``e`` ``(k, w)`` and Jacobian ``J`` ``(k, n, w)``, ``E = |e|^2``, ``Eref`` (for the stall test), damping ``mu``,
    ``age`` (iterations), ``lookahead`` (still to be compared with its target's other first guesses) and its
    targets ``Pw`` ``(3, w)``, ``Rw`` ``(3, 3, w)`` or ``None``."""

    tid: np.ndarray
    q: np.ndarray
    e: np.ndarray
    J: np.ndarray
    E: np.ndarray
    Eref: np.ndarray
    mu: np.ndarray
    age: np.ndarray
    lookahead: np.ndarray
    Pw: np.ndarray
    Rw: np.ndarray | None

    _PER_ROW = ("tid", "E", "mu", "Eref", "age", "lookahead")
    _LAST_AXIS = ("q", "e", "J", "Pw", "Rw")

    def keep(self, ki: np.ndarray) -> None:
        """Only rows ``ki``; ``np.take`` keeps them contiguous (indexing the last axis would lay them out per sample)."""
        for name in self._PER_ROW:
            setattr(self, name, getattr(self, name)[ki])
        for name in self._LAST_AXIS:
            v = getattr(self, name)
            setattr(self, name, None if v is None else np.take(v, ki, axis=-1))

    def extend(self, new: Rows) -> None:
        """Append the rows of ``new``."""
        for name in self._PER_ROW + self._LAST_AXIS:
            v = getattr(self, name)
            if v is not None:
                setattr(self, name, np.concatenate([v, getattr(new, name)], axis=-1))


class Batch:
    """One call's targets, their state and the rules that start, judge and retire rows."""

    def __init__(self, tables: ArmTables, P, Rt, q0, tol, max_iter, budget, rng):
        m = P.shape[0]
        self.tables, self.m, self.n, self.max_iter, self.budget = tables, m, tables.n, max_iter, budget
        self.pose = Rt is not None
        self.k_rows = 6 if self.pose else 3
        self.scales = tables.unit_scales[:, None]
        self.unit = bool(np.all(self.scales == 1.0))  # a revolute arm: steps are already in joint units
        n_lib = min(RANKED_SEEDS, tables.library[0].shape[0])
        self.k0 = 1 if q0 is not None else min(LOOKAHEAD_SEEDS, budget, n_lib)
        if q0 is not None:  # the distances only once a target needs a library seed (following a path, none does)
            D, near0 = (lambda: tables.seed_distances(P, Rt)), None
        else:  # every target's first k0 library ranks come with the distances
            D, near0 = tables.seed_distances(P, Rt, nearest=self.k0)
        self.guesses = FirstGuesses(tables, SeedRanks(D, n_lib, near0, m), q0, rng)
        self.tol2 = (TOL_MARGIN * tol) ** 2  # a margin below the tolerance of the final FK check
        self.PT = np.ascontiguousarray(P.T)
        self.RT = None if Rt is None else np.ascontiguousarray(np.moveaxis(Rt, 0, -1))
        self.sol, self.solved = np.zeros((m, self.n)), np.zeros(m, dtype=bool)
        self.best = np.full(m, np.inf)
        self.attempts, self.iterations = np.zeros(m, dtype=int), np.zeros(m, dtype=int)
        self.limit = (np.zeros(m, dtype=int), np.zeros(m), np.full(m, np.inf))
        # a library seed's pose and Jacobian are in a table: such a row starts as if its first
        # evaluation were done (its first step comes in the next evaluation, not one later)
        self.primed = max_iter > 1
        self.lib_B = tables.library_posejac if self.primed else None
        self.mu_1 = max(MU0 * 0.5, 1e-6)  # mu after a first evaluation (an accepted one)
        self.rounds, self.grace = 0, (Q0_GRACE if q0 is not None else 0)  # iterations done; Q0_GRACE with q0

    def converged(self, e2: np.ndarray, cos: np.ndarray | None) -> np.ndarray:
        """Rows whose squared errors ``e2`` are within the margin (a pose also needs ``cos`` of its angle > 0)."""
        return within(e2, cos, self.tol2, self.pose)

    def new_rows(self, tids: np.ndarray, att: np.ndarray) -> Rows:
        """Rows for targets ``tids`` at attempts ``att``, from their first guesses (:meth:`start`)."""
        q, src = self.guesses(tids, att)
        Pn = np.take(self.PT, tids, axis=1)
        Rn = None if self.RT is None else np.take(self.RT, tids, axis=2)
        e, J, E, Eref, mu, age = self.start(src, Pn, Rn)
        return Rows(tids, q, e, J, E, Eref, mu, age, np.zeros(tids.size, dtype=bool), Pn, Rn)

    def start(self, src, Pn, Rn):
        """``e, J, E, Eref, mu, age`` of new rows with library seeds ``src`` (or -1) and targets ``Pn``, ``Rn``.

        A row whose seed is a library configuration takes the values its first evaluation
        would give (from the table, age 1); the others, and a seed that is already close
        to its target (:data:`NEAR_E`, or converged), are evaluated in the loop (age 0).
        """
        k, n, k_rows = src.size, self.n, self.k_rows
        li = np.flatnonzero(src >= 0) if self.primed else np.zeros(0, dtype=int)
        if li.size:
            every = li.size == k
            Bl = np.take(self.lib_B, src if every else src[li], axis=1)
            el, cl = self.tables.pose_error(Bl[:12].reshape(3, 4, -1), Pn if every else Pn[:, li],
                                            None if Rn is None else (Rn if every else Rn[:, :, li]))
            e2 = el * el
            El = e2.sum(axis=0)
            far = (El >= NEAR_E) & ~self.converged(e2, cl)
            if every and far.all():  # the usual case: every new row is primed
                return (el, Bl[12:12 + k_rows * n].reshape(k_rows, n, k), El, El.copy(), np.full(k, self.mu_1),
                        np.ones(k, dtype=int))
        e_n, J_n = np.zeros((k_rows, k)), np.zeros((k_rows, n, k))
        E_n, Eref_n, mu_n, age_n = np.full(k, np.inf), np.full(k, np.inf), np.full(k, MU0), np.zeros(k, dtype=int)
        if li.size:
            li, El = li[far], El[far]
            e_n[:, li] = el[:, far]
            J_n[:, :, li] = Bl[12:12 + k_rows * n, far].reshape(k_rows, n, -1)
            E_n[li], Eref_n[li], mu_n[li], age_n[li] = El, El, self.mu_1, 1
        return e_n, J_n, E_n, Eref_n, mu_n, age_n

    def iterate(self, rows: Rows, fresh: np.ndarray, any_fresh: bool):
        """One damped step of every row (a fresh row is only evaluated): ``(better, conv, fail)`` per row."""
        if fresh.all():
            trial = rows.q
        else:
            du = damped_step(rows.J, rows.e, rows.mu * rows.E + 1e-12)
            nrm2 = (du * du).sum(axis=0)
            long = nrm2 > MAX_STEP**2
            if long.any():
                du[:, long] *= MAX_STEP / np.sqrt(nrm2[long])
            trial = rows.q + du if self.unit else rows.q + du * self.scales
            if any_fresh:
                trial[:, fresh] = rows.q[:, fresh]
        e_new, J_new, cos = self.tables.residual(trial, rows.Pw, rows.Rw)
        e2 = e_new * e_new
        E_new = e2.sum(axis=0)
        better = E_new < rows.E
        if not better.all():
            # a rejected step keeps its row where it was: patch those few rows of the new arrays
            ri = np.flatnonzero(~better)
            trial[:, ri], e_new[:, ri], J_new[:, :, ri], E_new[ri] = rows.q[:, ri], rows.e[:, ri], rows.J[:, :, ri], rows.E[ri]
        rows.q, rows.e, rows.J, rows.E = trial, e_new, J_new, E_new
        rows.mu = np.where(better, np.maximum(rows.mu * 0.5, 1e-6), rows.mu * 3.0)
        if any_fresh:
            rows.Eref = np.where(fresh, rows.E, rows.Eref)
        rows.age += 1
        self.rounds += 1
        conv = better & self.converged(e2, cos)  # (a rejected row's e2 is of its trial: conv is False there)
        fail = ~conv & ((~better & (rows.mu > 1e8)) | (rows.age >= self.max_iter))
        check = (rows.age % STALL_AGE == 0) & ~conv
        if check.any():
            fail |= check & (rows.E > STALL_DROP * rows.Eref)
            rows.Eref = np.where(check, rows.E, rows.Eref)
        self.abandon_outside(rows, ~conv & ~fail & (rows.E < NEAR_E), fail)
        return conv, fail

    def abandon_outside(self, rows: Rows, near: np.ndarray, fail: np.ndarray) -> None:
        """Rows about to converge outside the limits (and their twins) will not come back: they fail (in ``fail``)."""
        if not near.any():
            return
        ni = np.flatnonzero(near)
        qn = rows.q[:, ni].T
        out = self.tables.outside_limits(qn) > NEAR_MARGIN * np.sqrt(rows.E[ni])
        fail[ni[out]] = True
        self.note_outside(rows.tid[ni[out]], qn[out])

    def note_outside(self, tids: np.ndarray, q: np.ndarray) -> None:
        """Keep, per target, the (nearly) converged attempt least outside the limits (for the failure's reason)."""
        if not tids.size:
            return
        joint, angle, excess = self.tables.limit_excess(q)
        order = np.argsort(-np.abs(excess))  # so that the least excess of a target is written last
        tids, joint, angle, excess = tids[order], joint[order], angle[order], excess[order]
        less = np.abs(excess) < np.abs(self.limit[2][tids])
        t = tids[less]
        self.limit[0][t], self.limit[1][t], self.limit[2][t] = joint[less], angle[less], excess[less]

    def retire(self, rows: Rows, conv: np.ndarray, fail: np.ndarray) -> np.ndarray:
        """Record converged rows (inside the limits: their targets solved) and failed ones; the mask of rows kept."""
        if conv.any():
            ci = np.flatnonzero(conv)
            # polished by one Newton step from the call that found them converged: exact to rounding, not to tol
            qp = polish_scaled(self.tables, rows.q[:, ci].T, rows.e[:, ci], rows.J[:, :, ci])
            qc, inside = self.tables.flip_inside(qp)
            good = ci[inside]
            self.sol[rows.tid[good]] = qc[inside]  # several rows of one target may converge together
            self.solved[rows.tid[good]] = True
            fail[ci[~inside]] = True
            self.note_outside(rows.tid[ci[~inside]], rows.q[:, ci[~inside]].T)
        if fail.any():
            fi = np.flatnonzero(fail & ~self.solved[rows.tid])  # a sibling row may have solved the target
            bad = np.sqrt(rows.E[fi])
            order = np.argsort(-bad)  # so that the smallest residual of a target is written last
            fi, bad = fi[order], bad[order]
            imp = bad < self.best[rows.tid[fi]]
            self.best[rows.tid[fi[imp]]] = bad[imp]
            self.sol[rows.tid[fi[imp]]] = rows.q[:, fi[imp]].T
        keep = ~(fail | self.solved[rows.tid])
        self.judge_lookahead(rows, keep)
        return keep

    def judge_lookahead(self, rows: Rows, keep: np.ndarray) -> None:
        """At :data:`LOOKAHEAD_AGE`, each target keeps its most promising first guess (``keep`` updated)."""
        judge = rows.lookahead & (rows.age == LOOKAHEAD_AGE) & keep
        if not judge.any():
            return
        ji = np.flatnonzero(judge)
        score = np.sqrt(rows.E[ji]) + 10.0 * self.tables.violation(rows.q[:, ji].T)
        ji = ji[np.lexsort((score, rows.tid[ji]))]
        first = np.r_[True, rows.tid[ji][1:] != rows.tid[ji][:-1]]
        keep[ji[~first]] = False
        rows.lookahead[ji] = False

    def refill(self, rows: Rows, width: int) -> None:
        """New first guesses: a target whose attempts all failed restarts from several at once (a second attempt
        fails as often as a first one did); when few targets are left, each gets rows up to :data:`BUSY_ROWS`.

        ``width``: the working set's size at the start of the iteration (what a top-up is weighed against).
        """
        open_t = np.flatnonzero(~self.solved & (self.attempts < self.budget))
        if not open_t.size:
            return
        active = np.bincount(rows.tid, minlength=self.m)[open_t]
        fill = min(PARALLEL_SEEDS, BUSY_ROWS // open_t.size)
        add = np.where(active == 0, max(RESTART_SEEDS, fill), np.maximum(fill - active, 0))
        if self.rounds < self.grace:  # still on the q0 attempt: no top-ups yet (Q0_GRACE)
            add[(active > 0) & (self.attempts[open_t] == 1)] = 0
        add = np.minimum(add, self.budget - self.attempts[open_t])
        if not (active == 0).any() and add.sum() < REFILL_FRACTION * width:
            return  # top-ups alone wait until they are worth a refill
        if not add.any():
            return
        new_t = np.repeat(open_t, add)
        att0 = np.repeat(self.attempts[open_t], add)
        offs = np.arange(new_t.size) - np.repeat(np.cumsum(add) - add, add)
        self.attempts[open_t] += add
        rows.extend(self.new_rows(new_t, att0 + offs))

    def first_rows(self) -> Rows:
        """Every target's first ``k0`` attempts (with look ahead when ``k0 > 1``)."""
        tid = np.repeat(np.arange(self.m), self.k0)
        rows = self.new_rows(tid, np.tile(np.arange(self.k0), self.m))
        self.attempts[:] = self.k0
        rows.lookahead[:] = self.k0 > 1
        return rows


def solve_batch(tables: ArmTables, P: np.ndarray, Rt: np.ndarray | None, q0: np.ndarray | None, tol: float,
                max_iter: int, budget: int, rng: np.random.Generator) -> BatchOutcome:
    """Levenberg-Marquardt on targets ``P`` ``(m, 3)`` (and ``Rt`` ``(m, 3, 3)``) at once (module docstring).

    ``q0`` ``(m, n)`` or ``None``; ``budget``: attempts per target at most.
    """
    batch = Batch(tables, P, Rt, q0, tol, max_iter, budget, rng)
    rows = batch.first_rows()
    fresh = rows.age == 0
    any_fresh = bool(fresh.any())
    while rows.tid.size:
        width = rows.tid.size
        conv, fail = batch.iterate(rows, fresh, any_fresh)
        keep = batch.retire(rows, conv, fail)
        if not keep.all():
            gone = ~keep  # a row's iterations are counted when it leaves (every row leaves in the end)
            batch.iterations += np.bincount(rows.tid[gone], weights=rows.age[gone], minlength=batch.m).astype(int)
            rows.keep(np.flatnonzero(keep))
        batch.refill(rows, width)
        fresh = rows.age == 0
        any_fresh = bool(fresh.any())
    return BatchOutcome(batch.sol, batch.iterations, batch.attempts, batch.limit)
