"""Building blocks of the 3D solid cell: quadratic tetrahedra, periodic DOF maps, the mean-dilatation term.

The same recipe as :mod:`kirigami.fem.assembly` with 3x3 gradients: the quadrature-point
strain is ``F = sum_k m_k E_k(X) + grad w`` (nine components, linear in the unknowns),
``Pi = int W(F) dV``.  The nearly incompressible elastomer adds, per element ``e``, the
mean-dilatation energy (the P2/P0 mixed ``u-p`` form with its constant pressure
condensed out; Simo, Taylor and Pister 1985)

    Pi_vol = sum_e V_e U(theta_e),   theta_e = (1/V_e) int_e J dV,

with residual ``U'(theta_e) b_e``, ``b_e,p = int_e dJ/dF : G_p dV`` and tangent
``U'(theta_e) int_e G_p : d^2J/dF^2 : G_s dV + U''(theta_e) b_e b_e^T / V_e``: a
minimisation (no saddle point), so the Newton line search and the Cholesky
factorisation of the sheet model apply unchanged.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import skfem

from kirigami.fem.assembly import OffsetTerm, hyperelastic_density, periodic_masters
from kirigami.fem.solid_materials import BulkEnergy, det3, jacobian_hessian


def solid_basis(mesh: skfem.MeshTet1, elements: np.ndarray | None = None, intorder: int = 2) -> skfem.CellBasis:
    """Quadratic (10-node) tetrahedra on ``elements`` of ``mesh``."""
    return skfem.CellBasis(mesh, skfem.ElementTetP2(), intorder=intorder, elements=elements)


def periodic_masters_3d(doflocs: np.ndarray, active: np.ndarray, width: float, height: float | None,
                        tol: float = 1e-8):
    """:func:`kirigami.fem.assembly.periodic_masters` level by level in ``X3`` (periodic in ``X1``, ``X2``).

    Returns ``(index, n)`` as there: DOFs at the same ``X3`` whose ``(X1, X2)``
    differ by a period share one index.
    """
    index = np.full(doflocs.shape[1], -1, dtype=np.int64)
    level = np.round(doflocs[2, active] / tol).astype(np.int64)
    n = 0
    for value in np.unique(level):
        dofs = active[level == value]
        sub, n_sub = periodic_masters(doflocs[:2], dofs, width, height, tol)
        index[dofs] = sub[dofs] + n
        n += n_sub
    return index, n


def vector_index_3d(scalar_index: np.ndarray, element_dofs: np.ndarray, offset: int) -> np.ndarray:
    """Raw unknowns ``offset + 3 s + b`` of a 3-vector field on each element, ``(3 n_b, n_el)``, order ``(i, b)``."""
    s = scalar_index[element_dofs]
    if np.any(s < 0):
        raise ValueError("an element DOF has no master: the region's DOFs are not all active")
    v = offset + 3 * s[:, None, :] + np.arange(3)[None, :, None]
    return v.reshape(-1, element_dofs.shape[1])


def gradient_operator_3d(basis: skfem.CellBasis, E: np.ndarray) -> np.ndarray:
    """``G`` of ``F = sum_k m_k E_k + grad w``: rows ``(i, b)`` give ``delta_ab dphi_i,d``, rows ``k`` give ``E_k``.

    ``E`` (n_m, 3, 3, n_el, n_qp); returns (3 n_b + n_m, 9, n_el, n_qp).
    """
    dphi = np.array([b[0].grad for b in basis.basis])  # (nb, 3, e, q)
    nb, _, ne, nq = dphi.shape
    Gw = np.zeros((nb, 3, 3, 3, ne, nq))
    for b in range(3):
        Gw[:, b, b] = dphi
    return np.concatenate([Gw.reshape(3 * nb, 9, ne, nq), E.reshape(E.shape[0], 9, ne, nq)], axis=0)


def solid_density(material) -> Callable:
    """``f(eps)`` of a 3D material on ``eps = F`` flattened to nine components (row-major)."""
    return hyperelastic_density(material, 3)


class MeanDilatationTerm(OffsetTerm):
    """``Pi = int W_iso(F) dV + sum_e V_e U(theta_e)``: a pointwise isochoric density plus the mean dilatation.

    See the module docstring.  ``bulk`` is a :class:`BulkEnergy`.  The tangent's
    data (what :meth:`gradient` hands to :meth:`element_tangents`) is the pair
    ``(f'' dV + U' d^2J dV, (b_e, U''/V_e))``.  ``eps0`` is the strain at zero unknowns
    (:class:`kirigami.fem.assembly.OffsetTerm`: ``F33 = 1`` of the macro part, or all of ``Fbar``).
    """

    def __init__(self, idx, G, dx, eps0, density: Callable, bulk: BulkEnergy, name: str = ""):
        super().__init__(idx, G, dx, eps0, density, name)
        self.bulk = bulk
        self.volume = dx.sum(axis=1)

    def mean(self, J: np.ndarray) -> np.ndarray:
        """``theta_e = (1/V_e) int_e J dV`` of each element from ``J`` at the quadrature points."""
        return np.sum(J * self.dx, axis=1) / self.volume

    def dilatation(self, z_ext: np.ndarray) -> np.ndarray:
        """``theta_e`` of each element."""
        F = self.strain(z_ext)
        return self.mean(det3(F.reshape(3, 3, *F.shape[1:])))

    def energy(self, z_ext: np.ndarray) -> float:
        F = self.strain(z_ext)
        W = self.density(F, order=0)
        theta = self.mean(det3(F.reshape(3, 3, *F.shape[1:])))
        U = np.where(theta > 0, self.bulk(theta)[0], np.inf)
        return float(np.sum(W * self.dx) + np.sum(self.volume * U))

    def gradient(self, z_ext: np.ndarray):
        F = self.strain(z_ext)
        with np.errstate(invalid="ignore", divide="ignore"):
            f, df, ddf = self.density(F, order=2)
            J, dJ, ddJ = jacobian_hessian(F.reshape(3, 3, *F.shape[1:]))
        theta = self.mean(J)
        U, dU, ddU = self.bulk(theta)
        U = np.where(theta > 0, U, np.inf)
        r_iso = np.einsum("eqpc,ceq->ep", self.G, df * self.dx, optimize=True)
        b = np.einsum("eqpc,ceq->ep", self.G, dJ.reshape(9, *J.shape) * self.dx, optimize=True)
        Pi = float(np.sum(f * self.dx) + np.sum(self.volume * U))
        A = (ddf + dU[None, None, :, None] * ddJ.reshape(9, 9, *J.shape)) * self.dx
        return Pi, r_iso + dU[:, None] * b, (A, (b, ddU / self.volume))

    def element_tangents(self, data) -> np.ndarray:
        A, (b, c) = data
        K = super().element_tangents(A)
        return K + c[:, None, None] * b[:, :, None] * b[:, None, :]
