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

import ctypes
import time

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


_LIBRARY = None  # MKL's pardiso, found once per process (pypardiso's search costs about 0.3 s)


def _mkl_pardiso():
    global _LIBRARY
    if _LIBRARY is None:
        _LIBRARY = pypardiso.PyPardisoSolver()._mkl_pardiso
    return _LIBRARY


class Pardiso:
    """MKL PARDISO on one sparsity pattern: real symmetric indefinite (``mtype = -2``), upper triangle.

    ``iparm`` as set here: METIS nested dissection, OpenMP-parallel (``iparm[2] = 3``), pivot
    perturbation ``1e-8`` (``iparm[10] = 8``), Bunch-Kaufman pivoting
    (``iparm[21] = 1``), and no iterative refinement unless pivots were perturbed
    (``iparm[8] = 0``): Newton checks its own residual, and the default two
    refinement steps cost three times the triangular solves.  ``analyse`` once
    per pattern (phase 11), then ``factor`` (22) and ``solve`` (33).
    """

    MTYPE = -2

    def __init__(self, indptr: np.ndarray, indices: np.ndarray):
        self.n = indptr.size - 1
        self.ia = (indptr + 1).astype(np.int32)  # one-based
        self.ja = (indices + 1).astype(np.int32)
        self.pt = np.zeros(64, dtype=np.int64)
        self.iparm = np.zeros(64, dtype=np.int32)
        self.iparm[[0, 1, 7, 9, 20]] = [1, 3, 0, 8, 1]
        self._data = None

    def _call(self, phase: int, data: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
        b = np.zeros(self.n) if b is None else np.ascontiguousarray(b, dtype=float)
        x = np.zeros_like(b)
        error = ctypes.c_int32(0)
        i32 = ctypes.POINTER(ctypes.c_int32)
        f64 = ctypes.POINTER(ctypes.c_double)
        one = ctypes.byref(ctypes.c_int32(1))
        _mkl_pardiso()(self.pt.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)), one, one,
                       ctypes.byref(ctypes.c_int32(self.MTYPE)), ctypes.byref(ctypes.c_int32(phase)),
                       ctypes.byref(ctypes.c_int32(self.n)), data.ctypes.data_as(f64), self.ia.ctypes.data_as(i32),
                       self.ja.ctypes.data_as(i32), np.zeros(0, dtype=np.int32).ctypes.data_as(i32), one,
                       self.iparm.ctypes.data_as(i32), ctypes.byref(ctypes.c_int32(0)), b.ctypes.data_as(f64),
                       x.ctypes.data_as(f64), ctypes.byref(error))
        if error.value != 0:
            raise RuntimeError(f"PARDISO phase {phase} failed with error {error.value}")
        return x

    def analyse(self, data: np.ndarray) -> None:
        self._call(11, data)

    def factor(self, data: np.ndarray) -> None:
        self._data = np.ascontiguousarray(data, dtype=float)
        self._call(22, self._data)

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self._call(33, self._data, b)

    def release(self) -> None:
        """Free PARDISO's internal memory (phase -1)."""
        if self.pt.any():
            self._call(-1, np.zeros(max(self.ja.size, 1)))
            self.pt[:] = 0

    def __del__(self):  # pragma: no cover - interpreter shutdown order
        try:
            self.release()
        except Exception:
            pass


class DirectSolver:
    """``x = K^-1 b`` for a sequence of symmetric tangents sharing one sparsity pattern.

    ``timing``: seconds in the symbolic analysis (once per pattern), the
    numerical factorisations and the triangular solves, and how many
    factorisations (SuperLU does all three in one call, booked as factorisation).
    """

    def __init__(self, method: str = "auto"):
        self.method = resolve(method)
        self._pattern = None  # (indptr, indices) of the last K
        self._pardiso: Pardiso | None = None
        self.timing = {"analyse_s": 0.0, "factor_s": 0.0, "triangular_s": 0.0, "factorisations": 0}

    def __call__(self, K, b: np.ndarray) -> np.ndarray:
        """``K``: a :class:`kirigami.fem.assembly.SymmetricMatrix` (upper triangle) or a full scipy matrix."""
        self.timing["factorisations"] += 1
        if self.method == "superlu":
            full = K.full() if hasattr(K, "upper") else K
            t0 = time.perf_counter()
            x = spla.splu(full.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b)
            self.timing["factor_s"] += time.perf_counter() - t0
            return x
        U = K.upper if hasattr(K, "upper") else sp.triu(K, format="csr")
        return self._solve_pardiso(U, b)

    def _same_pattern(self, U) -> bool:
        if self._pattern is None:
            return False
        indptr, indices = self._pattern
        return indptr is U.indptr or (np.array_equal(indptr, U.indptr) and np.array_equal(indices, U.indices))

    def _solve_pardiso(self, U: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        """``U``: the upper triangle, sorted indices, one pattern for the whole sequence."""
        if not self._same_pattern(U):
            U.sort_indices()
            if self._pardiso is not None:
                self._pardiso.release()
            self._pattern = (U.indptr, U.indices)
            self._pardiso = Pardiso(U.indptr, U.indices)
            t0 = time.perf_counter()
            self._pardiso.analyse(U.data)
            self.timing["analyse_s"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        self._pardiso.factor(U.data)
        t1 = time.perf_counter()
        x = self._pardiso.solve(b)
        self.timing["factor_s"] += t1 - t0
        self.timing["triangular_s"] += time.perf_counter() - t1
        return x
