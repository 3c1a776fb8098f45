"""Sparse direct solves of the Newton tangent: PARDISO when installed, SuperLU otherwise.

The tangent is symmetric (the Hessian of a potential).  At and near a stable
equilibrium it is positive definite, so PARDISO first factors it by Cholesky
(``mtype = 2``, about 1.5 times faster than the indefinite factorisation on a
cell tangent); when a pivot is not positive (PARDISO error -4: the tangent is
indefinite, e.g. far from equilibrium or near an instability) that tangent and
every later one of the sequence are factored as real symmetric indefinite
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
import glob
import os
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def _name_mkl_for_pypardiso() -> None:
    """Point pypardiso at ``sys.prefix/lib/libmkl_rt.so*`` (where pip's ``mkl`` wheel puts it) unless
    ``PYPARDISO_MKL_RT`` is set: on import it otherwise runs ``ctypes.util.find_library`` (``ldconfig``) and a
    recursive glob of all of ``sys.prefix``, about 0.25 s of every FE job's start."""
    if "PYPARDISO_MKL_RT" not in os.environ:
        found = sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*")), key=len)
        if found:
            os.environ["PYPARDISO_MKL_RT"] = found[0]


try:  # pragma: no cover - depends on the platform
    _name_mkl_for_pypardiso()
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


def _mkl_pardiso():
    """MKL's ``pardiso``, as found by the solver pypardiso makes when it is imported (its ``spsolve``'s):
    a second ``PyPardisoSolver()`` would search for the library again, about 0.3 s."""
    return pypardiso.scipy_aliases.pypardiso_solver._mkl_pardiso


class NotPositiveDefinite(RuntimeError):
    """A Cholesky factorisation met a pivot that is not positive (PARDISO error -4 with ``mtype = 2``)."""


class Pardiso:
    """MKL PARDISO on one sparsity pattern, upper triangle: real symmetric indefinite (``mtype = -2``,
    the default) or symmetric positive definite (``mtype = 2``, Cholesky).

    ``iparm`` as set here: METIS nested dissection, OpenMP-parallel (``iparm[2] = 3``), pivot
    perturbation ``1e-8`` (``iparm[10] = 8``), Bunch-Kaufman pivoting
    (``iparm[21] = 1``), and no iterative refinement unless pivots were perturbed
    (``iparm[8] = 0``): Newton checks its own residual, and the default two
    refinement steps cost three times the triangular solves.  ``analyse`` once
    per pattern (phase 11), then ``factor`` (22) and ``solve`` (33).
    """

    INDEFINITE, POSITIVE_DEFINITE = -2, 2

    def __init__(self, indptr: np.ndarray, indices: np.ndarray, mtype: int = INDEFINITE):
        if mtype not in (self.INDEFINITE, self.POSITIVE_DEFINITE):
            raise ValueError(f"mtype = {mtype}: allowed are -2 (symmetric indefinite) and 2 (positive definite)")
        self.mtype = mtype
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
                       ctypes.byref(ctypes.c_int32(self.mtype)), ctypes.byref(ctypes.c_int32(phase)),
                       ctypes.byref(ctypes.c_int32(self.n)), data.ctypes.data_as(f64), self.ia.ctypes.data_as(i32),
                       self.ja.ctypes.data_as(i32), np.zeros(0, dtype=np.int32).ctypes.data_as(i32), one,
                       self.iparm.ctypes.data_as(i32), ctypes.byref(ctypes.c_int32(0)), b.ctypes.data_as(f64),
                       x.ctypes.data_as(f64), ctypes.byref(error))
        if error.value == -4 and self.mtype == self.POSITIVE_DEFINITE:
            raise NotPositiveDefinite(f"PARDISO phase {phase}: a pivot is not positive (error -4)")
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

    @property
    def factored(self) -> bool:
        return self._data is not None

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
    numerical factorisations and the triangular solves, how many factorisations
    (SuperLU does all three in one call, booked as factorisation), how many
    of them were Cholesky (PARDISO, ``cholesky``; a failed Cholesky attempt's
    time is booked as factorisation too) and how many solves reused the last
    factorisation (``reuses``: :meth:`resolve`, Newton's chord steps).
    """

    def __init__(self, method: str = "auto"):
        self.method = resolve(method)
        self._pattern = None  # (indptr, indices) of the last K
        self._pardiso: Pardiso | None = None
        self._mtype = Pardiso.POSITIVE_DEFINITE  # until a tangent of the sequence is indefinite
        self._lu = None  # SuperLU's last factorisation
        self.timing = {"analyse_s": 0.0, "factor_s": 0.0, "triangular_s": 0.0, "factorisations": 0, "cholesky": 0,
                       "reuses": 0}

    def __call__(self, K, b: np.ndarray) -> np.ndarray:
        """``K``: a :class:`kirigami.fem.assembly.SymmetricMatrix` (upper triangle) or a full scipy matrix."""
        self.timing["factorisations"] += 1
        if self.method == "superlu":
            full = K.full() if hasattr(K, "upper") else K
            t0 = time.perf_counter()
            self._lu = spla.splu(full.tocsc(), permc_spec="MMD_AT_PLUS_A")
            x = self._lu.solve(b)
            self.timing["factor_s"] += time.perf_counter() - t0
            return x
        U = K.upper if hasattr(K, "upper") else sp.triu(K, format="csr")
        return self._solve_pardiso(U, b)

    def resolve(self, b: np.ndarray) -> np.ndarray:
        """``x = K^-1 b`` with the last factored ``K`` (triangular solves only): a chord step of Newton's."""
        factor = self._lu if self.method == "superlu" else self._pardiso
        if factor is None or (factor is self._pardiso and not factor.factored):
            raise RuntimeError("resolve before any factorisation")
        t0 = time.perf_counter()
        x = factor.solve(b)
        self.timing["reuses"] += 1
        self.timing["triangular_s"] += time.perf_counter() - t0
        return x

    def _same_pattern(self, U) -> bool:
        if self._pattern is None:
            return False
        indptr, indices = self._pattern
        return indptr is U.indptr or (np.array_equal(indptr, U.indptr) and np.array_equal(indices, U.indices))

    def _analyse(self, U: sp.csr_matrix) -> float:
        """A new PARDISO of this solver's ``mtype`` on ``U``'s pattern, and its symbolic analysis (seconds)."""
        if self._pardiso is not None:
            self._pardiso.release()
        self._pattern = (U.indptr, U.indices)
        self._pardiso = Pardiso(U.indptr, U.indices, self._mtype)
        t0 = time.perf_counter()
        self._pardiso.analyse(U.data)
        seconds = time.perf_counter() - t0
        self.timing["analyse_s"] += seconds
        return seconds

    def _solve_pardiso(self, U: sp.csr_matrix, b: np.ndarray) -> np.ndarray:
        """``U``: the upper triangle, sorted indices, one pattern for the whole sequence.

        Cholesky while the tangents are positive definite; from the first that is not, Bunch-Kaufman.
        """
        if not self._same_pattern(U):
            U.sort_indices()
            self._analyse(U)
        t0, analysed = time.perf_counter(), 0.0
        try:
            self._pardiso.factor(U.data)
        except NotPositiveDefinite:
            self._mtype = Pardiso.INDEFINITE
            analysed = self._analyse(U)
            self._pardiso.factor(U.data)
        if self._pardiso.mtype == Pardiso.POSITIVE_DEFINITE:
            self.timing["cholesky"] += 1
        t1 = time.perf_counter()
        x = self._pardiso.solve(b)
        self.timing["factor_s"] += t1 - t0 - analysed
        self.timing["triangular_s"] += time.perf_counter() - t1
        return x
