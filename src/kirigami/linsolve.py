"""Sparse direct solves of the Newton tangent: PARDISO when installed, SuperLU otherwise.

The tangent is symmetric (the Hessian of a potential) and may be indefinite
near an instability, so PARDISO runs as a real symmetric indefinite solver
(``mtype = -2``, Bunch-Kaufman pivoting on the upper triangle).  Every Newton
step of a solve has the same sparsity pattern, so the symbolic analysis (the
fill-reducing ordering, about as costly as a factorisation) is done once per
pattern and each step pays only the numerical factorisation and the solve.
scipy's SuperLU with the ``MMD_AT_PLUS_A`` ordering (much faster than its
default ``COLAMD`` on these systems) is the pure-scipy fallback.  Timings on
this project's meshes are in the README and ``benchmarks/``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

try:  # pragma: no cover - depends on the platform
    import pypardiso

    HAVE_PARDISO = True
except Exception:  # pragma: no cover
    pypardiso = None
    HAVE_PARDISO = False


def resolve(method: str) -> str:
    """The solver ``auto`` stands for here, or ``method`` after checking it is available."""
    if method == "auto":
        return "pardiso" if HAVE_PARDISO else "superlu"
    if method == "pardiso" and not HAVE_PARDISO:
        raise ValueError("solver.linear_solver = 'pardiso' but pypardiso is not installed; allowed here: auto, superlu")
    if method not in ("pardiso", "superlu"):
        raise ValueError(f"solver.linear_solver = {method!r}: allowed are auto, pardiso, superlu")
    return method


class DirectSolver:
    """``x = K^-1 b`` for a sequence of symmetric tangents sharing one sparsity pattern."""

    def __init__(self, method: str = "auto"):
        self.method = resolve(method)
        self._pattern = None  # (indptr, indices) of the last K
        self._upper = None  # (mask into K.data, indptr, indices) of its upper triangle
        self._pardiso = None

    def __call__(self, K: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        if self.method == "superlu":
            return spla.splu(K.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b)
        return self._solve_pardiso(K, b)

    def _same_pattern(self, K) -> bool:
        if self._pattern is None:
            return False
        indptr, indices = self._pattern
        return indptr is K.indptr or (np.array_equal(indptr, K.indptr) and np.array_equal(indices, K.indices))

    def _solve_pardiso(self, K: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        if not self._same_pattern(K):
            K.sort_indices()
            rows = np.repeat(np.arange(K.shape[0]), np.diff(K.indptr))
            mask = K.indices >= rows
            indptr = np.concatenate([[0], np.cumsum(np.bincount(rows[mask], minlength=K.shape[0]))])
            self._upper = (mask, indptr, K.indices[mask])
            self._pattern = (K.indptr, K.indices)
            self._pardiso = pypardiso.PyPardisoSolver(mtype=-2)
            self._analysed = False
        mask, indptr, indices = self._upper
        A = sp.csr_matrix((K.data[mask], indices, indptr), shape=K.shape)
        ps = self._pardiso
        ps._check_A(A)
        rhs = ps._check_b(A, b)
        if not self._analysed:
            ps.set_phase(11)
            ps._call_pardiso(A, rhs)
            self._analysed = True
        ps.set_phase(23)
        return ps._call_pardiso(A, rhs)
