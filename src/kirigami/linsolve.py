"""Sparse direct solves of the Newton tangent: PARDISO when installed, SuperLU otherwise.

Measured on this project's default cell mesh (see README, benchmarks/): MKL
PARDISO through ``pypardiso`` factorises the tangent in a small fraction of a
second; scipy's SuperLU with the ``MMD_AT_PLUS_A`` ordering (far better than its
default ``COLAMD`` on these symmetric-pattern systems) is the pure-scipy fallback.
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


def solve(K: sp.csr_matrix, b: np.ndarray, method: str = "auto") -> np.ndarray:
    """``x`` with ``K x = b`` by a sparse direct factorisation."""
    method = resolve(method)
    if method == "pardiso":
        return pypardiso.spsolve(K.tocsr(), b)
    lu = spla.splu(K.tocsc(), permc_spec="MMD_AT_PLUS_A")
    return lu.solve(b)
