"""Newton's method with a diagonal shift where the tangent is not positive definite (a modified Newton).

Each iteration solves

    (K + tau D) p = -r,   D = diag(|K_ii|),

by a Cholesky factorisation, then takes Armijo's backtracking line search on ``Pi``
along ``p``: :func:`kirigami.fem.newton.newton` with :class:`ShiftedSolver` as its
linear solver.  ``tau = 0`` (plain Newton) is tried first at every iteration; when
that factorisation is not positive definite, or ``p`` is not a descent direction
(``r . p >= 0``), ``tau`` starts at a tenth of the last shift of the Newton solve
(``first_shift`` at least) and is raised tenfold until ``K + tau D`` is positive
definite (Nocedal and Wright, *Numerical Optimization*, 2nd ed., section 3.4,
Algorithm 3.3, with a diagonal scaling).  ``K + tau D`` positive definite makes ``p`` a descent
direction of ``Pi``, so near a stable equilibrium (``K`` positive definite) this is
plain Newton with its quadratic convergence, and from a state where ``K`` is
indefinite (past a loss of stability) it descends to a state of lower energy instead of
failing or being drawn to the saddle.

:func:`positive_definite` says whether a converged state's tangent is positive
definite: a stable equilibrium (with the rigid motions fixed) or not.

Cholesky: PARDISO (``mtype = 2``, :class:`kirigami.fem.linsolve.Pardiso`, which
raises :class:`kirigami.fem.linsolve.NotPositiveDefinite`), the symbolic analysis
once per sparsity pattern; without PARDISO, SuperLU with diagonal pivots in
symmetric mode, positive definite when it pivots on the diagonal only and every
pivot is positive.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from kirigami.fem import linsolve

log = logging.getLogger("kirigami")


@dataclass(frozen=True)
class ShiftSettings:
    """The shift ``tau`` (relative to ``diag(|K|)``): its smallest nonzero value, the largest tried before
    the iteration fails, and the factor it is raised by (and a shifted iteration's start lowered by)."""

    first_shift: float = 1e-4
    max_shift: float = 1e6
    factor: float = 10.0

    def __post_init__(self) -> None:
        if not (0 < self.first_shift <= self.max_shift and self.factor > 1):
            raise ValueError(f"shift settings: 0 < first_shift {self.first_shift} <= max_shift {self.max_shift} "
                             f"and factor {self.factor} > 1 are required")


def upper_triangle(K) -> sp.csr_matrix:
    """The upper triangle (sorted CSR) of ``K``: a :class:`kirigami.fem.assembly.SymmetricMatrix`, sparse or dense."""
    U = K.upper if hasattr(K, "upper") else sp.triu(sp.csr_matrix(K), format="csr")
    U.sort_indices()
    return U


def _diagonal_positions(U: sp.csr_matrix) -> np.ndarray:
    """Positions of the diagonal entries in ``U.data`` (``U`` the upper triangle, sorted CSR)."""
    rows = np.repeat(np.arange(U.shape[0]), np.diff(U.indptr))
    pos = np.flatnonzero(U.indices == rows)
    if pos.size != U.shape[0]:
        raise ValueError("the tangent has a structurally zero diagonal entry")
    return pos


class Cholesky(linsolve.DirectSolver):
    """``(K + tau D)^-1 b`` by Cholesky for a sequence of tangents of one sparsity pattern; ``factor`` raises
    :class:`kirigami.fem.linsolve.NotPositiveDefinite` when ``K + tau D`` is not positive definite.

    The pattern's bookkeeping and PARDISO's symbolic analysis are
    :class:`kirigami.fem.linsolve.DirectSolver`'s, in its Cholesky mode (``mtype = 2``, which this class
    never switches); ``factor`` and ``solve`` stand for its one-call solve.
    """

    def __init__(self, method: str = "auto"):
        super().__init__(method)
        self._lu = None
        self.timing["not_positive_definite"] = 0

    def factor(self, U: sp.csr_matrix, tau: float = 0.0) -> None:
        """Factor ``U + tau diag(|U_ii|)`` (``U`` the upper triangle, sorted; a zero ``U_ii`` takes the largest)."""
        if not self._same_pattern(U):
            self._diag = _diagonal_positions(U)
            if self.method == "pardiso":
                self._analyse(U)
            self._pattern = (U.indptr, U.indices)
        data = U.data.copy()
        d = np.abs(data[self._diag])
        data[self._diag] += tau * np.where(d > 0, d, max(float(d.max(initial=0.0)), 1.0))
        self.timing["factorisations"] += 1
        t0 = time.perf_counter()
        try:
            if self.method == "pardiso":
                self._pardiso.factor(data)
            else:
                self._lu = _superlu_cholesky(sp.csr_matrix((data, U.indices, U.indptr), shape=U.shape))
        except linsolve.NotPositiveDefinite:
            self.timing["not_positive_definite"] += 1
            raise
        else:
            self.timing["cholesky"] += 1
        finally:
            self.timing["factor_s"] += time.perf_counter() - t0

    def solve(self, b: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        x = self._pardiso.solve(b) if self.method == "pardiso" else self._lu.solve(b)
        self.timing["triangular_s"] += time.perf_counter() - t0
        return x

    def release(self) -> None:
        if self._pardiso is not None:
            self._pardiso.release()


def _superlu_cholesky(U: sp.csr_matrix):
    """SuperLU of the symmetric matrix with upper triangle ``U``, diagonal pivots only; raises
    :class:`kirigami.fem.linsolve.NotPositiveDefinite` unless it is an ``L D L^T`` with ``D > 0``."""
    full = (U + sp.triu(U, k=1).T).tocsc()
    try:
        lu = spla.splu(full, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    except RuntimeError as e:  # an exactly singular pivot
        raise linsolve.NotPositiveDefinite(f"SuperLU: {e}") from e
    if not (np.array_equal(lu.perm_r, lu.perm_c) and np.all(lu.U.diagonal() > 0)):
        raise linsolve.NotPositiveDefinite("SuperLU: a pivot is not positive or off the diagonal")
    return lu


def positive_definite(K, method: str = "auto") -> bool:
    """Whether the symmetric ``K`` is positive definite (its Cholesky factorisation exists)."""
    chol = Cholesky(method)
    try:
        chol.factor(upper_triangle(K))
        return True
    except linsolve.NotPositiveDefinite:
        return False
    finally:
        chol.release()


class ShiftedSolver:
    """The Newton direction ``p = -(K + tau D)^-1 r`` as the linear solver of :func:`kirigami.fem.newton.newton`
    (called with ``b = -r``): the smallest ``tau`` of the sequence (module docstring) for which
    ``K + tau D`` is positive definite and ``p`` descends.

    ``start_step()`` before each Newton solve resets ``tau`` to 0; ``shifted`` counts the
    calls (iterations) since then that needed ``tau > 0``, ``shifted_total`` all of them.
    Raises :class:`kirigami.fem.linsolve.NotPositiveDefinite` when no ``tau <= max_shift`` does
    (``newton`` then fails the step).
    """

    def __init__(self, method: str = "auto", c: ShiftSettings = ShiftSettings()):
        self.cholesky, self.c = Cholesky(method), c
        self.timing = self.cholesky.timing
        self.tau, self.shifted, self.shifted_total, self.largest_shift = 0.0, 0, 0, 0.0

    def start_step(self) -> None:
        self.tau, self.shifted = 0.0, 0

    def _direction(self, U, b: np.ndarray, tau: float) -> np.ndarray | None:
        """``(K + tau D)^-1 b`` when ``K + tau D`` is positive definite and it descends, else None."""
        try:
            self.cholesky.factor(U, tau)
        except linsolve.NotPositiveDefinite:
            return None
        p = self.cholesky.solve(b)
        return p if np.all(np.isfinite(p)) and float(b @ p) > 0.0 else None  # r . p < 0 with r = -b

    def __call__(self, K, b: np.ndarray) -> np.ndarray:
        c, U = self.c, upper_triangle(K)
        p = self._direction(U, b, 0.0)
        if p is not None:
            return p
        tau = max(c.first_shift, self.tau / c.factor)
        while (p := self._direction(U, b, tau)) is None:
            tau *= c.factor
            if tau > c.max_shift:
                raise linsolve.NotPositiveDefinite(f"no positive definite shift up to {c.max_shift:g} diag(K)")
        self.shifted += 1
        self.shifted_total += 1
        self.tau, self.largest_shift = tau, max(self.largest_shift, tau)
        log.info("  shifted Newton direction: tau = %.2g", tau)
        return p

    def release(self) -> None:
        self.cholesky.release()
