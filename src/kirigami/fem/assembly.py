"""Finite-element building blocks: regions, periodic DOF maps, energy terms, assembly.

Every energy of the cell, ring and column models has the same shape: a
quadrature-point "strain" that is *linear* in the element's unknowns ``z_p``,

    eps(X) = sum_p z_p G_p(X),

and an energy density ``f(eps)``.  For a hyperelastic field ``eps = F`` (four
components): the fluctuation's gradient and the macro stretches,
``F = sum_k m_k E_k(X) + grad w``.  For the interface ``eps = d = w_e - w_p``
(two components).  So one term gives

    Pi = int f(eps) dA,  r_p = int f'(eps) . G_p dA,  K_pq = int G_p . f''(eps) . G_q dA,

evaluated with batched matrix products over elements and quadrature points, and
scattered into a sparsity pattern fixed once per mesh (FElupe's recipe).
scikit-fem supplies shape functions and quadrature.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.sparse as sp
import skfem
from scipy.sparse import _sparsetools  # the counting sort behind coo -> csr, without its summing


@dataclass
class Region:
    """Scalar Lagrange basis of order ``order`` on the elements ``elements`` of ``mesh``."""

    mesh: skfem.MeshTri1
    order: int
    elements: np.ndarray | None = None
    intorder: int = 2
    basis: skfem.CellBasis = field(init=False)

    def __post_init__(self) -> None:
        element = skfem.ElementTriP2() if self.order == 2 else skfem.ElementTriP1()
        self.basis = skfem.CellBasis(self.mesh, element, intorder=self.intorder, elements=self.elements)

    @property
    def dofs(self) -> np.ndarray:
        """Global scalar DOFs of each element, ``(n_basis, n_elements)``."""
        return self.basis.element_dofs

    @property
    def phi(self) -> np.ndarray:
        """Shape function values ``(n_basis, n_elements, n_qp)``."""
        return np.array([np.asarray(b[0]) for b in self.basis.basis])

    @property
    def dphi(self) -> np.ndarray:
        """Shape function gradients ``(n_basis, 2, n_elements, n_qp)``."""
        return np.array([b[0].grad for b in self.basis.basis])

    @property
    def dx(self) -> np.ndarray:
        """Quadrature weights times Jacobians ``(n_elements, n_qp)``."""
        return self.basis.dx

    @property
    def X(self) -> np.ndarray:
        """Reference coordinates of the quadrature points ``(2, n_elements, n_qp)``."""
        return np.asarray(self.basis.global_coordinates())


def periodic_masters(doflocs: np.ndarray, active: np.ndarray, width: float, height: float | None, tol: float = 1e-8):
    """Number the scalar DOFs ``active`` up to periodicity.

    DOFs whose locations differ by a multiple of ``width`` in ``x`` (and of
    ``height`` in ``y`` when ``height`` is given) share one index.  Returns
    ``(index, n)``: ``index[dof]`` in ``0..n-1`` for active DOFs, ``-1`` otherwise.
    """
    x = np.mod(doflocs[0, active], width)
    x[np.abs(x - width) < tol] = 0.0
    y = doflocs[1, active].copy()
    if height is not None:
        y = np.mod(y, height)
        y[np.abs(y - height) < tol] = 0.0
    key = np.round(np.stack([x, y], axis=1) / tol).astype(np.int64)
    _, inverse = np.unique(key, axis=0, return_inverse=True)
    # number masters in order of first appearance so the numbering follows the DOFs'
    order = np.unique(inverse, return_index=True)[1]
    rank = np.empty(order.size, dtype=np.int64)
    rank[np.argsort(order)] = np.arange(order.size)
    index = np.full(doflocs.shape[1], -1, dtype=np.int64)
    index[active] = rank[inverse.ravel()]
    return index, int(order.size)


class Term:
    """``Pi = int f(eps) dA`` with ``eps = sum_p z[idx_p] G_p`` on the elements of one region.

    ``idx`` (n_p, n_el): the unknowns of each element (``N``, one past the last
    unknown, for a fixed zero); ``G`` (n_p, c, n_el, n_qp); ``dx`` (n_el, n_qp);
    ``density(eps) -> (f, f', f'')`` on ``eps`` of shape (c, n_el, n_qp).
    Stored element-major, ``idx[e, p]`` and ``G[e, q, p, c]``, so the element
    matrices come out contiguous.  A density with ``constant_hessian = True``
    (a quadratic energy, e.g. the linear interface) has a constant tangent,
    which :class:`Assembler` builds once.
    """

    def __init__(self, idx: np.ndarray, G: np.ndarray, dx: np.ndarray, density: Callable, name: str = ""):
        self.idx = np.ascontiguousarray(idx.T)
        self.G = np.ascontiguousarray(np.moveaxis(G, (2, 3), (0, 1)))
        self.dx, self.density, self.name = dx, density, name
        self.constant_hessian = bool(getattr(density, "constant_hessian", False))

    def strain(self, z_ext: np.ndarray) -> np.ndarray:
        """``eps`` (c, n_el, n_qp) at the quadrature points."""
        return np.einsum("ep,eqpc->ceq", z_ext[self.idx], self.G, optimize=True)

    def energy(self, z_ext: np.ndarray) -> float:
        f = self.density(self.strain(z_ext), order=0)
        return float(np.sum(f * self.dx))

    def gradient(self, z_ext: np.ndarray):
        """``(Pi, r_e (n_el, n_p), f'' dA)``: the energy, element residuals and what the tangent needs."""
        with np.errstate(invalid="ignore", divide="ignore"):  # inadmissible states: Pi = inf, rejected by the caller
            f, df, ddf = self.density(self.strain(z_ext), order=2)
        r = np.einsum("eqpc,ceq->ep", self.G, df * self.dx, optimize=True)
        return float(np.sum(f * self.dx)), r, ddf * self.dx

    def element_tangents(self, ddf_dx: np.ndarray) -> np.ndarray:
        """``K_e[e, p, s] = sum_q G[e,q,p,:] . (f'' dA)[:, :, e, q] . G[e,q,s,:]``."""
        return np.einsum("eqpc,cdeq,eqsd->eps", self.G, ddf_dx, self.G, optimize=True)

    def assemble(self, z_ext: np.ndarray):
        """``(Pi, r_e (n_el, n_p), K_e (n_el, n_p, n_p))``."""
        Pi, r, ddf_dx = self.gradient(z_ext)
        return Pi, r, self.element_tangents(ddf_dx)


class Assembler:
    """Sums terms into a residual and a symmetric tangent of ``n`` unknowns (upper-triangle CSR, pattern built once).

    ``gradient(z)`` gives ``(Pi, r)`` and keeps each term's ``f'' dA`` so that
    ``tangent(z)`` at the same ``z`` (Newton's next step after an accepted line
    search) does not evaluate the materials again; ``key`` tells states apart
    whose terms depend on more than ``z`` (the column's load).  Terms with a
    constant Hessian are scattered once; terms with no free unknown add their
    energy only.
    """

    def __init__(self, terms: list[Term], n: int):
        self.terms, self.n = terms, n
        self._indptr, self._indices, self._pos, self._weights = sparsity_pattern([t.idx for t in terms], n)
        self._nnz = self._indices.size
        self._pairs = [upper_pairs(t.idx.shape[1]) for t in terms]
        self._free = [bool(np.any(t.idx < n)) for t in terms]
        self._constant_data = None  # CSR data of the constant-Hessian terms
        self._cache = None  # (key, z, [f'' dA of each term])

    def energy(self, z: np.ndarray) -> float:
        ze = np.append(z, 0.0)
        return sum(t.energy(ze) for t in self.terms)

    def gradient(self, z: np.ndarray, key=None):
        """``(Pi, r)`` of the sum of the terms at ``z``."""
        ze = np.append(z, 0.0)
        Pi, r, ddfs = 0.0, np.zeros(self.n + 1), []
        for t, free in zip(self.terms, self._free):
            if not free:
                Pi += t.energy(ze)
                ddfs.append(None)
                continue
            e, re, ddf = t.gradient(ze)
            Pi += e
            r += np.bincount(t.idx.ravel(), weights=re.ravel(), minlength=self.n + 1)
            ddfs.append(None if t.constant_hessian else ddf)
        self._cache = (key, z.copy(), ddfs)
        return Pi, r[: self.n]

    def tangent(self, z: np.ndarray, key=None) -> "SymmetricMatrix":
        """The tangent ``K = d r / d z`` at ``z`` (its upper triangle)."""
        if self._cache is None or self._cache[0] != key or not np.array_equal(self._cache[1], z):
            self.gradient(z, key)
        if self._constant_data is None:
            self._constant_data = np.zeros(self._nnz + 1)
            zero = np.zeros(self.n + 1)
            for k, (t, free) in enumerate(zip(self.terms, self._free)):
                if free and t.constant_hessian:
                    self._constant_data += self._scatter(k, t.element_tangents(t.gradient(zero)[2]))
        data = self._constant_data.copy()
        for k, (t, ddf) in enumerate(zip(self.terms, self._cache[2])):
            if ddf is not None:
                data += self._scatter(k, t.element_tangents(ddf))
        upper = sp.csr_matrix((data[: self._nnz], self._indices, self._indptr), shape=(self.n, self.n))
        return SymmetricMatrix(upper)

    def _scatter(self, k: int, K_e: np.ndarray) -> np.ndarray:
        """The upper triangle of ``sum_e K_e`` of term ``k`` as CSR data plus the trash slot."""
        lp, ls = self._pairs[k]
        K_pairs = K_e[:, lp, ls] if self._weights[k] is None else K_e[:, lp, ls] * self._weights[k]
        return np.bincount(self._pos[k], weights=K_pairs.ravel(), minlength=self._nnz + 1)

    def assemble(self, z: np.ndarray, key=None):
        """``(Pi, r, K)`` of the sum of the terms at ``z``."""
        Pi, r = self.gradient(z, key)
        return Pi, r, self.tangent(z, key)


class SymmetricMatrix:
    """A symmetric sparse matrix kept as its upper triangle ``U`` (CSR): ``K = U + U^T - diag U``.

    What PARDISO's symmetric mode reads as is; ``K @ v`` and :meth:`full` for
    everything else.
    """

    def __init__(self, upper: sp.csr_matrix):
        self.upper = upper

    @property
    def shape(self):
        return self.upper.shape

    @property
    def data(self) -> np.ndarray:
        return self.upper.data

    def position(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Positions in :attr:`data` of the entries ``(rows, cols)``, taken to the upper triangle."""
        a, b = np.minimum(rows, cols), np.maximum(rows, cols)
        U = self.upper
        return np.array([U.indptr[i] + np.searchsorted(U.indices[U.indptr[i]: U.indptr[i + 1]], j) for i, j in zip(a, b)],
                        dtype=np.int64)

    def __matmul__(self, v: np.ndarray) -> np.ndarray:
        U = self.upper
        return U @ v + U.T @ v - U.diagonal() * v

    def full(self) -> sp.csr_matrix:
        """``K`` itself, both triangles (CSR)."""
        U = self.upper
        return (U + sp.triu(U, k=1).T).tocsr()


def upper_pairs(n_p: int) -> tuple[np.ndarray, np.ndarray]:
    """Local index pairs ``(p, s)``, ``p <= s``, of an element matrix: what a symmetric one stores."""
    return np.triu_indices(n_p)


def sparsity_pattern(element_unknowns: list[np.ndarray], n: int):
    """CSR pattern of the upper triangle of ``sum_e K_e`` and the position of every stored entry.

    ``element_unknowns``: one ``idx (n_el, n_p)`` per term, entries ``>= n``
    fixed.  Element matrices are symmetric, so only their pairs ``p <= s``
    (:func:`upper_pairs`) are scattered, to the global entry
    ``(min, max)`` of their unknowns.  Returns ``(indptr, indices, positions)``,
    ``positions[k]`` of shape ``(n_el * n_pairs,)`` in the order of
    ``K_e[:, p, s].ravel()``, entries with a fixed unknown pointing at the trash
    slot ``nnz``, and ``weights``: per term ``None``, or (n_el, n_pairs) with 2
    where a pair ``p < s`` holds one unknown twice (the column's shared
    ``lam_k``), whose diagonal entry gets ``K_e[p, s] + K_e[s, p]``.  One counting sort: scipy's COO -> CSR bucketing carries each
    entry's number, a per-row sort brings equal ``(row, column)`` pairs
    together, and each run of equals is one nonzero.
    """
    rows, cols, weights = [], [], []
    for idx in element_unknowns:
        u = np.minimum(idx, n).astype(np.int32)
        lp, ls = upper_pairs(idx.shape[1])
        a, b = u[:, lp], u[:, ls]
        twice = (a == b) & (lp != ls)[None, :] & (a < n)
        weights.append(np.where(twice, 2.0, 1.0) if twice.any() else None)
        rows.append(np.minimum(a, b).ravel())
        cols.append(np.maximum(a, b).ravel())
    r, c = np.concatenate(rows), np.concatenate(cols)
    m, N = r.size, n + 1  # row/column n collects every entry with a fixed unknown
    indptr, indices, entry = np.empty(N + 1, np.int32), np.empty(m, np.int32), np.empty(m, np.int32)
    _sparsetools.coo_tocsr(N, N, m, r, c, np.arange(m, dtype=np.int32), indptr, indices, entry)
    del r, c
    _sparsetools.csr_sort_indices(N, indptr, indices, entry)
    new = np.ones(m, dtype=bool)
    new[1:] = indices[1:] != indices[:-1]
    new[indptr[:-1][np.diff(indptr) > 0]] = True  # a row's first entry
    first = np.flatnonzero(new)  # where each nonzero's run starts
    live = indices[first] < n
    nnz = int(live.sum())
    number = np.where(live, np.cumsum(live) - 1, nnz)  # nonzero -> CSR position, or trash
    pos = np.empty(m, dtype=np.int64)
    pos[entry] = number[np.cumsum(new) - 1]
    pattern_indptr = np.searchsorted(np.flatnonzero(live), np.searchsorted(first, indptr[:n + 1])).astype(np.int32)
    return pattern_indptr, indices[first[live]], np.split(pos, np.cumsum([x.size for x in rows])[:-1]), weights


def hyperelastic_density(material, dim: int = 2) -> Callable:
    """``f(eps)`` of a material on ``eps = F`` flattened row-major to ``dim^2`` components (2D: ``(F11, F12,
    F21, F22)``; 3D: nine)."""
    n = dim * dim

    def density(eps: np.ndarray, order: int = 2):
        F = eps.reshape(dim, dim, *eps.shape[1:])
        W = material.function(F)
        if order == 0:
            return W
        P = material.gradient(F).reshape(n, *eps.shape[1:])
        A = material.hessian(F).reshape(n, n, *eps.shape[1:])
        return W, P, A

    return density


def interface_density(law) -> Callable:
    """``f(d) = psi(|d|^2)``, ``f' = 2 psi' d``, ``f'' = 2 psi' I + 4 psi'' d d``."""

    def density(eps: np.ndarray, order: int = 2):
        s = np.einsum("c...,c...->...", eps, eps)
        psi, dpsi, ddpsi = law.psi(s)
        if order == 0:
            return psi
        df = 2.0 * dpsi * eps
        ddf = 2.0 * dpsi * np.eye(2).reshape(2, 2, *([1] * s.ndim)) + 4.0 * ddpsi * np.einsum("c...,d...->cd...", eps, eps)
        return psi, df, ddf

    density.constant_hessian = law.law == "linear"
    return density


def gradient_operator(region: Region, E: np.ndarray) -> np.ndarray:
    """``G`` of ``F = sum_k m_k E_k + grad w``: rows ``(i, b)`` give ``delta_ab dphi_i,d``, rows ``k`` give ``E_k``.

    ``E`` (n_m, 2, 2, n_el, n_qp).  Returns (2 n_b + n_m, 4, n_el, n_qp) with
    unknown order ``(i, b)`` row-major, then the macro unknowns.
    """
    dphi = region.dphi  # (nb, 2, e, q)
    nb, _, ne, nq = dphi.shape
    Gw = np.zeros((nb, 2, 2, 2, ne, nq))
    for b in range(2):
        Gw[:, b, b] = dphi
    Gw = Gw.reshape(2 * nb, 4, ne, nq)
    return np.concatenate([Gw, E.reshape(E.shape[0], 4, ne, nq)], axis=0)


def slip_operator(region: Region) -> np.ndarray:
    """``G`` of ``d = w_e - w_p``: rows ``(i, b)`` of ``w_p`` give ``-delta_ab phi_i``, of ``w_e`` ``+delta_ab phi_i``."""
    phi = region.phi  # (nb, e, q)
    nb, ne, nq = phi.shape
    Gp = np.zeros((nb, 2, 2, ne, nq))
    for b in range(2):
        Gp[:, b, b] = phi
    Gp = Gp.reshape(2 * nb, 2, ne, nq)
    return np.concatenate([-Gp, Gp], axis=0)


def vector_index(scalar_index: np.ndarray, element_dofs: np.ndarray, offset: int) -> np.ndarray:
    """Raw unknown numbers of a 2-vector field on each element, ``(2 n_b, n_el)``, order ``(i, b)``.

    ``scalar_index`` maps global scalar DOFs to master numbers; component ``b``
    of master ``s`` is raw unknown ``offset + 2 s + b``.
    """
    s = scalar_index[element_dofs]  # (nb, e)
    if np.any(s < 0):
        raise ValueError("an element DOF has no master: the region's DOFs are not all active")
    v = offset + 2 * s[:, None, :] + np.arange(2)[None, :, None]  # (nb, 2, e)
    return v.reshape(-1, element_dofs.shape[1])


def compact_numbering(n_raw: int, fixed: np.ndarray) -> tuple[np.ndarray, int]:
    """Map raw unknowns to ``0..n-1`` skipping ``fixed`` ones, which map to ``n`` (a zero slot).

    Returns ``(perm, n)`` with ``perm`` of length ``n_raw + 1`` (the last entry, a
    raw zero slot, also maps to ``n``).
    """
    free = np.ones(n_raw, dtype=bool)
    free[fixed] = False
    n = int(free.sum())
    perm = np.full(n_raw + 1, n, dtype=np.int64)
    perm[:n_raw][free] = np.arange(n)
    return perm, n


class OffsetTerm(Term):
    """``Pi = int f(eps) dA`` with ``eps = eps0 + sum_p z[idx_p] G_p``: a term with a constant strain part.

    ``eps0`` (c, n_el, n_qp) is what the strain is when every unknown is zero:
    for a field written as ``F = I + grad u`` (no macro stretch to carry the
    identity) it is ``I``; for a strip's arc length ``s' = 1 + w'`` it is 1.
    Otherwise the same as :class:`Term` (and assembled by :class:`Assembler`).
    """

    def __init__(self, idx: np.ndarray, G: np.ndarray, dx: np.ndarray, eps0: np.ndarray, density: Callable,
                 name: str = ""):
        super().__init__(idx, G, dx, density, name)
        self.eps0 = np.ascontiguousarray(np.broadcast_to(eps0, (G.shape[1], *dx.shape)))

    def strain(self, z_ext: np.ndarray) -> np.ndarray:
        return self.eps0 + super().strain(z_ext)
